//! `cable-survey`: the closed-loop survey simulator (see README.md).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context as _;
use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use cable_survey::cli::Cli;
use cable_survey::run::Setup;
use cable_survey::scenario::Scenario;
use cable_survey::{output, report, trial};

fn load(cli: &Cli) -> anyhow::Result<Scenario> {
    match &cli.scenario {
        None => Scenario::field_trial().context("embedded field trial"),
        Some(p) => Scenario::from_file(p).with_context(|| p.display().to_string()),
    }
}

fn real_main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    let scenario = load(&cli)?;
    let seed = cli.seed.unwrap_or(scenario.seed);
    let setup = Setup::new(scenario).map_err(anyhow::Error::msg)?;
    let runs = cli.runs;
    let bar = ProgressBar::new(runs);
    bar.set_style(ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} runs ({eta})",
    )?);
    let trials: Result<Vec<_>, String> = (0..runs)
        .into_par_iter()
        .map(|k| {
            let t = trial::run_trial(&setup, seed.wrapping_add(k));
            bar.inc(1);
            t
        })
        .collect();
    bar.finish_and_clear();
    let trials = trials.map_err(anyhow::Error::msg)?;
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
        println!("{}", report::json(&summary)?);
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
            // `:#` prints the context chain on one line: "cannot read x.toml: No such file".
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
