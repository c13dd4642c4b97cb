//! Times the route map's re-solves during a survey: the windowed re-solve that every accepted
//! observation makes, against the full re-solve of the whole chain, on routes of 100 to
//! 1,000,000 nodes.
//!
//! ```text
//! cargo run --release -p cable-graph --example route_window -- \
//!     [--n N]... [--runs R] [--every-m D] [--full-samples S]
//! ```
//!
//! For each `N` (default 100, 10,000, 100,000 and 1,000,000) it builds a straight prior of `N`
//! nodes 10 m apart, 7.5 m off a cable that waves by 2 m, on heap-allocated storage, and
//! surveys a stretch about the middle of the route as the tracker would: `R` runs (default
//! 200, fewer if the route is shorter) of three observations 0.9 m apart on the cable, one run
//! every `D` metres (default 5). The third observation of each run is accepted and re-solves;
//! that `add_observation` call is timed (association, envelope bookkeeping and the windowed
//! solve). At `S` accepted runs spread over the survey (default 20) the full re-solve of the
//! whole chain (`solve_full`, what every accepted observation did before the window) is timed
//! as well, from the same state; at the end, the end-of-survey full solve. Prints one line per
//! `N`: `n=… runs=… window_median=… window_max=… windowed_median_ms=… windowed_p99_ms=…
//! windowed_worst_ms=…
//! full_median_ms=… full_worst_ms=… end_full_ms=… max_diff_m=…`, where `max_diff_m` is the
//! largest change the end-of-survey full solve made to any node (within the tolerance if the
//! windows were right).

use std::process::ExitCode;
use std::time::Instant;

use cable_catenary::{CableParams, Envelope, SigmaLimits};
use cable_frame::CablePoint;
use cable_graph::route::{BETWEEN_ZERO, UNARY_ZERO};
use cable_graph::{
    FactorSlot, FilterOutcome, NodeScratch, NodeSlot, ObservationSlot, RouteMap, RouteMapConfig,
    RouteSlices, RouteStorage,
};
use nalgebra::{Matrix2, Vector2};

const USAGE: &str = "usage: route_window [--n N]... [--runs R] [--every-m D] [--full-samples S]";
const SPACING_M: f64 = 10.0;
const PRIOR_OFFSET_M: f64 = 7.5;

struct Args {
    sizes: Vec<usize>,
    runs: usize,
    every_m: f64,
    full_samples: usize,
}

fn parse_args(mut args: impl Iterator<Item = String>) -> Result<Args, String> {
    let mut sizes = Vec::new();
    let mut parsed = Args {
        sizes: Vec::new(),
        runs: 200,
        every_m: 5.0,
        full_samples: 20,
    };
    while let Some(flag) = args.next() {
        let value = args.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let bad = |what: &str| format!("{flag}: '{value}' is not {what}");
        match flag.as_str() {
            "--n" => {
                let n: usize = value.parse().map_err(|_| bad("an integer"))?;
                if n < 2 {
                    return Err(format!("--n: a route needs at least 2 nodes, got {n}"));
                }
                sizes.push(n);
            }
            "--runs" => parsed.runs = value.parse().map_err(|_| bad("an integer"))?,
            "--every-m" => {
                parsed.every_m = value.parse().map_err(|_| bad("a number"))?;
                if !(parsed.every_m.is_finite() && parsed.every_m > 2.0) {
                    return Err("--every-m must exceed d_obs, 2 m".into());
                }
            }
            "--full-samples" => {
                parsed.full_samples = value.parse().map_err(|_| bad("an integer"))?;
            }
            _ => return Err(format!("unknown argument '{flag}'")),
        }
    }
    parsed.sizes = if sizes.is_empty() {
        vec![100, 10_000, 100_000, 1_000_000]
    } else {
        sizes
    };
    Ok(parsed)
}

/// Vec-backed storage for `n` nodes and `observations` observations.
struct Host {
    nodes: Vec<NodeSlot>,
    estimate: Vec<Vector2<f64>>,
    covariance: Vec<Matrix2<f64>>,
    between: Vec<cable_graph::Between>,
    factors: Vec<FactorSlot>,
    unary: Vec<cable_graph::Unary>,
    workspace: Vec<NodeScratch>,
    observations: Vec<ObservationSlot>,
}

impl Host {
    fn new(n: usize, observations: usize) -> Self {
        let factors = observations + 8;
        Self {
            nodes: vec![NodeSlot::ZERO; RouteStorage::node_len(n)],
            estimate: vec![Vector2::zeros(); RouteStorage::node_len(n)],
            covariance: vec![Matrix2::zeros(); RouteStorage::node_len(n)],
            between: vec![BETWEEN_ZERO; RouteStorage::between_len(n)],
            factors: vec![FactorSlot::ZERO; factors],
            unary: vec![UNARY_ZERO; RouteStorage::unary_len(n, factors)],
            workspace: vec![NodeScratch::ZERO; RouteStorage::node_len(n)],
            observations: vec![ObservationSlot::ZERO; observations],
        }
    }

    fn storage(&mut self) -> Result<RouteStorage<'_>, String> {
        RouteStorage::try_new(RouteSlices {
            nodes: &mut self.nodes,
            estimate: &mut self.estimate,
            covariance: &mut self.covariance,
            between: &mut self.between,
            factors: &mut self.factors,
            unary: &mut self.unary,
            workspace: &mut self.workspace,
            observations: &mut self.observations,
        })
        .map_err(|e| e.to_string())
    }
}

fn cable_m(along_m: f64) -> f64 {
    2.0 * (along_m / 400.0 * std::f64::consts::TAU).sin()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

/// The 99th percentile (nearest rank): the worst case without the odd scheduler preemption
/// of a busy host.
fn p99(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let rank = (0.99 * v.len() as f64).ceil() as usize;
    v.get(rank.saturating_sub(1)).copied().unwrap_or(f64::NAN)
}

fn worst(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NAN, f64::max)
}

fn survey(n: usize, args: &Args) -> Result<String, String> {
    let length_m = SPACING_M * (n - 1) as f64;
    let runs = args
        .runs
        .min(((length_m - 2.0) / args.every_m) as usize)
        .max(1);
    let first_m = (0.5 * length_m - 0.5 * args.every_m * runs as f64).max(0.0);
    let prior: Vec<CablePoint> = (0..n)
        .map(|i| CablePoint::new(SPACING_M * i as f64, PRIOR_OFFSET_M))
        .collect();
    let envelope =
        Envelope::<2048>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.1)
            .map_err(|e| e.to_string())?;
    let mut host = Host::new(n, 3 * runs + 3);
    let mut map = RouteMap::try_new(
        RouteMapConfig::paper_trial(),
        envelope,
        &prior,
        host.storage()?,
    )
    .map_err(|e| e.to_string())?;
    let sample_every = runs.div_ceil(args.full_samples.max(1));
    let (mut windowed, mut full, mut windows) = (Vec::new(), Vec::new(), Vec::new());
    let mut time_s = 0.0;
    for k in 0..runs {
        let start_m = first_m + args.every_m * k as f64;
        for j in 0..3 {
            let along = (start_m + 0.9 * j as f64).min(length_m);
            time_s += 1.0;
            let seen = CablePoint::new(along, cable_m(along));
            let t = Instant::now();
            let outcome = map
                .add_observation(seen, time_s)
                .map_err(|e| e.to_string())?;
            let elapsed = t.elapsed().as_secs_f64();
            if let FilterOutcome::Accepted { report, .. } = outcome {
                windowed.push(elapsed);
                windows.push(report.window_len as f64);
                if args.full_samples > 0 && k % sample_every == 0 {
                    let t = Instant::now();
                    map.solve_full().map_err(|e| e.to_string())?;
                    full.push(t.elapsed().as_secs_f64());
                }
            }
        }
        map.end_run();
    }
    let before: Vec<f64> = map.nodes().map(|node| node.estimate.normal_m).collect();
    let t = Instant::now();
    map.solve_full().map_err(|e| e.to_string())?;
    let end_full = t.elapsed().as_secs_f64();
    let max_diff = map
        .nodes()
        .zip(before)
        .map(|(node, y)| (node.estimate.normal_m - y).abs())
        .fold(0.0, f64::max);
    let ms = 1e3;
    Ok(format!(
        "n={n} runs={runs} window_median={} window_max={} windowed_median_ms={:.4} \
         windowed_p99_ms={:.4} windowed_worst_ms={:.4} full_median_ms={:.4} full_worst_ms={:.4} end_full_ms={:.4} \
         max_diff_m={max_diff:.2e}",
        median(&mut windows.clone()),
        worst(&windows),
        ms * median(&mut windowed.clone()),
        ms * p99(&mut windowed.clone()),
        ms * worst(&windowed),
        ms * median(&mut full.clone()),
        ms * worst(&full),
        ms * end_full,
    ))
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(args) => args,
        Err(e) => {
            eprintln!("{e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    for &n in &args.sizes {
        match survey(n, &args) {
            Ok(line) => println!("{line}"),
            Err(e) => {
                eprintln!("n={n}: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}
