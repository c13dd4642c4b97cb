//! Prints the friction catenary and the search envelope as CSV.
//!
//! ```text
//! cargo run --release -p catenary --example envelope -- [--step 0.1] [--max-x 120]
//!     [--wet-weight 12.7] [--mu-normal 1.0] [--mu-axial 0.1] [--lay-tension 1540]
//!     [--mbl 200000] [--sigma-min 0] [--sigma-max inf]
//! ```
//!
//! Output: the header `x_m,y_m,sigma_m`, then one row per step of `x` from 0 to `max-x`
//! inclusive. `y_m` is the profile's lateral displacement at that along-route distance
//! (`inf` beyond the end of the profile, where the catenary bounds nothing) and `sigma_m`
//! the clamped envelope. Defaults are the paper's cable.

use std::io::{BufWriter, Write};
use std::process::ExitCode;

use cable_catenary::{CableParams, ProfileIter, SigmaLimits};

/// The command line, with the paper's cable as defaults.
struct Args {
    step_m: f64,
    max_x_m: f64,
    wet_weight_n_per_m: f64,
    mu_normal: f64,
    mu_axial: f64,
    lay_tension_n: f64,
    mbl_n: f64,
    sigma_min_m: f64,
    sigma_max_m: f64,
}

const USAGE: &str = "usage: envelope [--step 0.1] [--max-x 120] [--wet-weight 12.7] \
[--mu-normal 1.0] [--mu-axial 0.1] [--lay-tension 1540] [--mbl 200000] [--sigma-min 0] \
[--sigma-max inf]";

fn parse(mut words: impl Iterator<Item = String>) -> Result<Args, String> {
    let mut args = Args {
        step_m: 0.1,
        max_x_m: 120.0,
        wet_weight_n_per_m: 12.7,
        mu_normal: 1.0,
        mu_axial: 0.1,
        lay_tension_n: 1540.0,
        mbl_n: 200_000.0,
        sigma_min_m: 0.0,
        sigma_max_m: f64::INFINITY,
    };
    while let Some(flag) = words.next() {
        let slot = match flag.as_str() {
            "--step" => &mut args.step_m,
            "--max-x" => &mut args.max_x_m,
            "--wet-weight" => &mut args.wet_weight_n_per_m,
            "--mu-normal" => &mut args.mu_normal,
            "--mu-axial" => &mut args.mu_axial,
            "--lay-tension" => &mut args.lay_tension_n,
            "--mbl" => &mut args.mbl_n,
            "--sigma-min" => &mut args.sigma_min_m,
            "--sigma-max" => &mut args.sigma_max_m,
            "-h" | "--help" => return Err(USAGE.to_string()),
            other => return Err(format!("unknown argument '{other}'\n{USAGE}")),
        };
        let value = words
            .next()
            .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))?;
        *slot = value
            .parse()
            .map_err(|_| format!("{flag}: '{value}' is not a number"))?;
    }
    if !args.max_x_m.is_finite() {
        return Err("--max-x must be finite".to_string());
    }
    Ok(args)
}

fn run(args: &Args) -> Result<(), String> {
    let params = CableParams::try_new(
        args.wet_weight_n_per_m,
        args.mu_normal,
        args.mu_axial,
        args.lay_tension_n,
        args.mbl_n,
    )
    .map_err(|e| format!("cable parameters: {e}"))?;
    let limits = SigmaLimits::try_new(args.sigma_min_m, args.sigma_max_m)
        .map_err(|e| format!("envelope limits: {e}"))?;
    let profile = ProfileIter::try_new(params, args.step_m, args.max_x_m)
        .map_err(|e| format!("profile: {e}"))?;
    // Rows are x = k * step for k = 0 ..= floor(max_x / step), the integrator's own nodes.
    let rows = (args.max_x_m / args.step_m * (1.0 + 1e-12)).floor() as u64 + 1;
    let mut out = BufWriter::new(std::io::stdout().lock());
    write_rows(&mut out, profile, rows, args.step_m, &limits)
        .and_then(|()| out.flush())
        .map_err(|e| format!("writing stdout: {e}"))
}

/// The CSV: the profile's own nodes, then `inf` rows past its end, where the cable is
/// unconstrained and the envelope is `sigma_max`.
fn write_rows(
    out: &mut impl Write,
    profile: ProfileIter,
    rows: u64,
    step_m: f64,
    limits: &SigmaLimits,
) -> std::io::Result<()> {
    writeln!(out, "x_m,y_m,sigma_m")?;
    let mut written = 0;
    for node in profile {
        writeln!(
            out,
            "{},{},{}",
            node.x_m,
            node.y_m,
            limits.clamp_m(node.y_m)
        )?;
        written += 1;
    }
    for k in written..rows {
        let y = f64::INFINITY;
        writeln!(out, "{},{y},{}", k as f64 * step_m, limits.clamp_m(y))?;
    }
    Ok(())
}

fn main() -> ExitCode {
    let result = parse(std::env::args().skip(1)).and_then(|args| run(&args));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("envelope: {message}");
            ExitCode::from(2)
        }
    }
}
