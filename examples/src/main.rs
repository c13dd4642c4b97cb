//! `cable-survey`: the closed-loop survey simulator (see README.md).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use cable_survey::cli::Cli;
use cable_survey::run::Setup;
use cable_survey::scenario::Scenario;
use cable_survey::{output, report, trial};

fn load(cli: &Cli) -> Result<Scenario, String> {
    match &cli.scenario {
        None => Scenario::field_trial().map_err(|e| format!("embedded field trial: {e}")),
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| format!("cannot read {}: {e}", p.display()))?;
            Scenario::from_toml(&text).map_err(|e| format!("{}: {e}", p.display()))
        }
    }
}

fn real_main() -> Result<(), String> {
    let cli = Cli::parse();
    let scenario = load(&cli)?;
    let seed = cli.seed.unwrap_or(scenario.seed);
    let setup = Setup::new(scenario)?;
    let runs = cli.runs;
    let bar = ProgressBar::new(runs);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} runs ({eta})",
        )
        .map_err(|e| e.to_string())?,
    );
    let trials: Result<Vec<_>, String> = (0..runs)
        .into_par_iter()
        .map(|k| {
            let t = trial::run_trial(&setup, seed.wrapping_add(k));
            bar.inc(1);
            t
        })
        .collect();
    bar.finish_and_clear();
    let trials = trials?;
    let dir = cli
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&setup.scenario.name));
    for (k, t) in trials.iter().enumerate().take(cli.max_plots as usize) {
        let sub = if runs == 1 {
            dir.clone()
        } else {
            dir.join(format!("run-{:04}-seed-{}", k, t.seed))
        };
        output::write_trial(&setup, t, &sub)?;
    }
    let summary = report::summarise(&setup, &trials, seed);
    if cli.json {
        println!("{}", report::json(&summary).map_err(|e| e.to_string())?);
    } else {
        print!("{}", report::rates(&setup));
        println!();
        print!("{}", report::table(&setup, &summary));
        println!(
            "Plots and CSVs written to {}{}",
            dir.display(),
            if runs == 1 { "" } else { "/run-*" }
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    match real_main() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
