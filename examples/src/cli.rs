//! The command line.

use std::path::PathBuf;

use clap::Parser;

/// Closed-loop simulator of the cable search-and-tracking method of Djauhari et al.:
/// runs the tracker (initial and follow-up surveys) and the lawnmower baseline in a
/// simulated world and reports the paper's efficiency metrics.
#[derive(Clone, Debug, Parser)]
#[command(name = "cable-survey", version)]
pub struct Cli {
    /// Scenario TOML file (default: the embedded field trial, scenarios/field-trial.toml).
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Number of runs (seeds seed, seed+1, ...), in parallel.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub runs: u64,
    /// First seed (default: the scenario's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Output directory for CSVs and SVG plots (default: `out/<scenario name>`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print a machine-readable JSON summary on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Besides the median run's files (written to the output directory itself), write
    /// those of the first runs, up to this many, to `run-*` subdirectories.
    #[arg(long, default_value_t = 0)]
    pub max_plots: u64,
    /// Fly the paper's method, the default improvements, all but each one of them and the
    /// default ones with each of the others, on the same seeds, and print one row per
    /// configuration (an array of objects with `--json`).
    #[arg(long)]
    pub ablation: bool,
    /// Time every tracker step (wall clock) and report, per survey kind, the median, the
    /// 99th percentile and the worst step, the re-solves and the final exact solve apart.
    #[arg(long)]
    pub step_times: bool,
    /// With `--step-times`: fly every seed this many times and keep each step's shortest
    /// time (the flights are identical), so that a step the scheduler preempted in one
    /// flight is timed by another.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=100))]
    pub step_repeats: u64,
}
