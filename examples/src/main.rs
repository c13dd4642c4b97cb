//! `cable-survey`: the closed-loop survey simulator (see README.md).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context as _;
use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use cable_search::{Improvement, ImprovementSet};
use cable_survey::cli::Cli;
use cable_survey::report::{self, RulesRow};
use cable_survey::run::{Setup, Trial};
use cable_survey::scenario::{Scenario, TrackerMethod};
use cable_survey::{output, step_times, trial};

fn load(cli: &Cli) -> anyhow::Result<Scenario> {
    match &cli.scenario {
        None => Scenario::field_trial().context("embedded field trial"),
        Some(p) => Scenario::from_file(p).with_context(|| p.display().to_string()),
    }
}

/// Flies `runs` trials of `setup` from `seed`, in parallel.
fn fly(setup: &Setup, seed: u64, runs: u64, bar: &ProgressBar) -> anyhow::Result<Vec<Trial>> {
    let trials: Result<Vec<_>, String> = (0..runs)
        .into_par_iter()
        .map(|k| {
            let t = trial::run_trial(setup, seed.wrapping_add(k));
            bar.inc(1);
            t
        })
        .collect();
    trials.map_err(anyhow::Error::msg)
}

/// The scenario flying the paper's method, or exactly the improvements of `set`, with no
/// lawnmower (its runs do not depend on the tracker's rules).
fn with_rules(scenario: &Scenario, set: Option<ImprovementSet>) -> anyhow::Result<Setup> {
    let mut s = scenario.clone();
    match set {
        None => {
            s.tracker.method = TrackerMethod::Paper;
            s.tracker.improvements = None;
        }
        Some(set) => {
            s.tracker.method = TrackerMethod::Improved;
            s.tracker.improvements = Some(set.iter().map(|i| i.name().to_owned()).collect());
        }
    }
    s.lawnmower.enabled = false;
    Setup::new(s).map_err(anyhow::Error::msg)
}

/// `--step-repeats`: keeps each tracker step's shorter time of `trials` and `again`, the
/// same seeds flown twice.
fn keep_faster_steps(trials: &mut [Trial], again: &[Trial]) -> anyhow::Result<()> {
    for (t, a) in trials.iter_mut().zip(again) {
        for (s, r) in [
            (&mut t.initial, &a.initial),
            (&mut t.follow_up, &a.follow_up),
        ] {
            let again = r
                .as_ref()
                .and_then(|r| r.step_times.as_deref())
                .unwrap_or_default();
            if let Some(first) = s.as_mut().and_then(|s| s.step_times.as_deref_mut()) {
                step_times::keep_faster(first, again).map_err(anyhow::Error::msg)?;
            }
        }
    }
    Ok(())
}

fn progress(total: u64) -> anyhow::Result<ProgressBar> {
    let bar = ProgressBar::new(total);
    bar.set_style(ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} runs ({eta})",
    )?);
    Ok(bar)
}

/// `--ablation`: the paper's method, the default improvements, all but each one of them,
/// and the default ones with each of the others.
fn ablation(cli: &Cli, scenario: &Scenario, seed: u64) -> anyhow::Result<()> {
    let default = ImprovementSet::DEFAULT;
    let mut configurations: Vec<(String, Option<ImprovementSet>)> = vec![
        ("paper's method".into(), None),
        ("default improvements".into(), Some(default)),
    ];
    for i in Improvement::ALL {
        let (label, set) = if default.contains(i) {
            ("all but", default.without(i))
        } else {
            ("all and", default.with(i))
        };
        configurations.push((format!("{label} {}", i.name()), Some(set)));
    }
    let bar = progress(cli.runs * configurations.len() as u64)?;
    let mut rows = Vec::new();
    for (label, set) in configurations {
        let setup = with_rules(scenario, set)?;
        let trials = fly(&setup, seed, cli.runs, &bar)?;
        let summary = report::summarise(&setup, &trials, seed);
        let names: Vec<&'static str> = set
            .unwrap_or(ImprovementSet::NONE)
            .iter()
            .map(Improvement::name)
            .collect();
        rows.push((RulesRow { label, summary }, names));
    }
    bar.finish_and_clear();
    if cli.json {
        println!("{}", report::rules_json(&rows)?);
    } else {
        println!(
            "Ablation on '{}': {} run(s) from seed {}, mean ± standard deviation, the 10th percentile and the worst run; detector {}",
            scenario.name,
            cli.runs,
            seed,
            report::detector_label(scenario)
        );
        let rows: Vec<RulesRow> = rows.into_iter().map(|(r, _)| r).collect();
        println!("{}", report::rules_table(&rows, false, None));
    }
    Ok(())
}

fn real_main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    let scenario = load(&cli)?;
    let seed = cli.seed.unwrap_or(scenario.seed);
    if cli.ablation {
        return ablation(&cli, &scenario, seed);
    }
    let mut setup = Setup::new(scenario).map_err(anyhow::Error::msg)?;
    setup.time_steps = cli.step_times;
    let runs = cli.runs;
    // The table compares the scenario's rules with the paper's on the same seeds.
    let set = setup
        .scenario
        .tracker
        .improvement_set()
        .map_err(anyhow::Error::msg)?;
    let paper = (!cli.json && set != ImprovementSet::NONE)
        .then(|| with_rules(&setup.scenario, None))
        .transpose()?;
    let flights = if setup.time_steps {
        cli.step_repeats
    } else {
        1
    };
    let bar = progress(runs * (flights + u64::from(paper.is_some())))?;
    let mut trials = fly(&setup, seed, runs, &bar)?;
    if setup.time_steps {
        for _ in 1..cli.step_repeats {
            let again = fly(&setup, seed, runs, &bar)?;
            keep_faster_steps(&mut trials, &again)?;
        }
    }
    let paper_trials = match &paper {
        Some(p) => Some(fly(p, seed, runs, &bar)?),
        None => None,
    };
    bar.finish_and_clear();
    let dir = cli
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&setup.scenario.name));
    let summary = report::summarise(&setup, &trials, seed);
    // The plots of the median run (by combined inspection) in the directory itself, then
    // those of the first runs if asked.
    let median = report::median_run(&summary);
    if let Some(t) = median.and_then(|k| trials.get(k)) {
        output::write_trial(&setup, t, &dir)?;
    }
    for (k, t) in trials.iter().enumerate().take(cli.max_plots as usize) {
        output::write_trial(
            &setup,
            t,
            &dir.join(format!("run-{:04}-seed-{}", k, t.seed)),
        )?;
    }
    if cli.json {
        println!("{}", report::json(&summary)?);
        return Ok(());
    }
    print!("{}", report::rates(&setup));
    println!();
    let detector = report::detector_label(&setup.scenario);
    let label = |set: ImprovementSet| {
        if set == ImprovementSet::DEFAULT {
            format!("Improved rules, {detector}")
        } else if set == ImprovementSet::NONE {
            format!("Paper's rules, {detector}")
        } else {
            let names: Vec<&str> = set.iter().map(Improvement::name).collect();
            format!("Improvements [{}], {detector}", names.join(", "))
        }
    };
    let mut rows = Vec::new();
    if let (Some(p), Some(t)) = (&paper, &paper_trials) {
        rows.push(RulesRow {
            label: label(ImprovementSet::NONE),
            summary: report::summarise(p, t, seed),
        });
    }
    rows.push(RulesRow {
        label: label(set),
        summary: summary.clone(),
    });
    println!(
        "Scenario '{}': {} run(s) from seed {}, mean ± standard deviation, the 10th percentile and the worst run",
        setup.scenario.name, summary.runs, seed
    );
    let mower = setup.scenario.lawnmower.enabled.then_some(&summary);
    println!("{}", report::rules_table(&rows, true, mower));
    print!("{}", report::table_notes(&setup, &summary, set));
    if let Some(t) = &summary.step_times {
        print!("{}", t.lines(summary.runs));
    }
    println!(
        "Plots and CSVs of the median run (seed {}) written to {}",
        median
            .and_then(|k| trials.get(k))
            .map_or_else(|| "-".into(), |t| t.seed.to_string()),
        dir.display()
    );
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
