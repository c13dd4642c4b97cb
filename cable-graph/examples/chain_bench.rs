//! Solve the standard benchmark chain (defined in `cable_graph::bench_problem`) and time it.
//!
//! ```text
//! cargo run --release -p cable-graph --example chain_bench -- \
//!     --n N --variant linear|robust [--repeats R] [--general] [--bend] [--solution FILE]
//! ```
//!
//! Prints one line `n=N variant=V iterations=K cost=F median_s=T`: `T` is the median wall time
//! of one solve over `R` repeats (default 20). Building the graph, validating it
//! (`ChainProblem::try_new`) and re-initialising `x = x0` before each solve are outside the
//! timed region; the solve itself checks the node estimates (in its first sweep) and solves
//! them in place, and that is timed. `F` is the final cost `½ Σ eᵀ W e` (with `½ ρ(s)` for the robust
//! observation factors). With `--solution FILE` the solution is written as CSV `i,x,y`.
//!
//! `--general` gives every shape factor's information a correlation of 0.2 between `x` and
//! `y` (`Ω₁₂ = Ω₂₁ = 0.2 Ω₁₁`, still positive definite), so that the problem is no longer
//! diagonal ([`ChainProblem::is_diagonal`]) and the solver takes its general 2×2 block path.
//!
//! `--bend` solves the bent chain (`bench_problem::build_bend`: a bend factor on every interior
//! node, `σ = 0.01` m), whose normal equations are block pentadiagonal; the line then says
//! `bent`. With `--general` the bend informations are correlated the same way.

use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

use cable_graph::bench_problem::{self, Variant};
use cable_graph::{
    Bend, BendScratch, Between, ChainProblem, NodeScratch, Solver, SolverConfig, Unary, Workspace,
};
use nalgebra::Vector2;

const USAGE: &str = "usage: chain_bench --n N --variant linear|robust [--repeats R] [--general] [--bend] [--solution FILE]";

struct Args {
    n: usize,
    variant: Variant,
    repeats: usize,
    general: bool,
    bend: bool,
    solution: Option<String>,
}

fn parse_args(mut args: impl Iterator<Item = String>) -> Result<Args, String> {
    let mut n = None;
    let mut variant = None;
    let mut repeats = 20;
    let mut general = false;
    let mut bend = false;
    let mut solution = None;
    while let Some(flag) = args.next() {
        let mut value = |name: &str| args.next().ok_or_else(|| format!("{name} needs a value"));
        match flag.as_str() {
            "--n" => {
                let v = value("--n")?;
                let parsed: usize = v
                    .parse()
                    .map_err(|_| format!("--n: '{v}' is not a non-negative integer"))?;
                if parsed < 2 {
                    return Err(format!("--n: a chain needs at least 2 nodes, got {parsed}"));
                }
                n = Some(parsed);
            }
            "--variant" => {
                let v = value("--variant")?;
                variant =
                    Some(Variant::parse(&v).ok_or_else(|| {
                        format!("--variant: '{v}' is neither 'linear' nor 'robust'")
                    })?);
            }
            "--repeats" => {
                let v = value("--repeats")?;
                repeats = v
                    .parse()
                    .ok()
                    .filter(|&r: &usize| r >= 1)
                    .ok_or_else(|| format!("--repeats: '{v}' is not a positive integer"))?;
            }
            "--general" => general = true,
            "--bend" => bend = true,
            "--solution" => solution = Some(value("--solution")?),
            "-h" | "--help" => return Err(String::new()),
            other => return Err(format!("unknown argument '{other}'")),
        }
    }
    Ok(Args {
        n: n.ok_or("--n is required")?,
        variant: variant.ok_or("--variant is required")?,
        repeats,
        general,
        bend,
        solution,
    })
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(a) => a,
        Err(msg) => {
            if !msg.is_empty() {
                eprintln!("chain_bench: {msg}");
            }
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("chain_bench: {msg}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<(), String> {
    let n = args.n;
    let mut x0 = vec![Vector2::zeros(); n];
    let mut between = vec![Between::isotropic(Vector2::zeros(), 1.0); n - 1];
    let mut unary = vec![Unary::isotropic(0, Vector2::zeros(), 1.0); bench_problem::unary_len(n)];
    bench_problem::build(args.variant, &mut x0, &mut between, &mut unary)
        .map_err(|e| format!("building the problem: {e}"))?;
    let mut bend = Vec::new();
    if args.bend {
        bend = vec![Bend::isotropic(Vector2::zeros(), 1.0); bench_problem::bend_len(n)];
        bench_problem::build_bend(&x0, &mut bend).map_err(|e| format!("building: {e}"))?;
    }
    if args.general {
        let informations = between
            .iter_mut()
            .map(|f| &mut f.information)
            .chain(bend.iter_mut().map(|f| &mut f.information));
        for information in informations {
            let off = 0.2 * information.m11;
            information.m12 = off;
            information.m21 = off;
        }
    }
    let problem =
        ChainProblem::try_new_bent(n, &between, &bend, &unary).map_err(|e| e.to_string())?;
    let solver = Solver::try_new(SolverConfig::default()).map_err(|e| e.to_string())?;
    let mut storage = vec![NodeScratch::ZERO; n];
    // The bend storage only for a bent chain: an unbent solve never touches it.
    let mut bend_storage = vec![BendScratch::ZERO; if args.bend { n } else { 0 }];
    let mut workspace = Workspace::with_bend(&mut storage, &mut bend_storage);
    let mut nodes = x0.clone();

    let mut times = Vec::with_capacity(args.repeats);
    let mut report = None;
    for _ in 0..args.repeats {
        nodes.copy_from_slice(&x0);
        let start = Instant::now();
        let r = solver
            .solve(&problem, &mut nodes, &mut workspace)
            .map_err(|e| format!("solve: {e}"))?;
        times.push(start.elapsed().as_secs_f64());
        report = Some(r);
    }
    let report = report.ok_or("no repeat ran")?;
    if !report.termination.is_converged() {
        eprintln!(
            "chain_bench: warning: solve ended with {:?}",
            report.termination
        );
    }
    times.sort_by(f64::total_cmp);
    let median = match times.len() {
        0 => return Err("no repeat ran".into()),
        len if len % 2 == 1 => times[len / 2],
        len => 0.5 * (times[len / 2 - 1] + times[len / 2]),
    };
    // Recomputed independently of the solver's own bookkeeping.
    let cost = problem.cost(&nodes).map_err(|e| e.to_string())?;
    println!(
        "n={n} variant={}{}{} iterations={} cost={cost:.12e} median_s={median:.6e}",
        args.variant.name(),
        if problem.is_diagonal() {
            ""
        } else {
            " general"
        },
        if problem.is_bent() { " bent" } else { "" },
        report.iterations
    );
    if let Some(path) = &args.solution {
        write_solution(path, &nodes).map_err(|e| format!("writing {path}: {e}"))?;
    }
    Ok(())
}

fn write_solution(path: &str, nodes: &[Vector2<f64>]) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "i,x,y")?;
    for (i, x) in nodes.iter().enumerate() {
        // Display prints the shortest decimal that round-trips exactly.
        writeln!(out, "{i},{},{}", x.x, x.y)?;
    }
    out.flush()
}
