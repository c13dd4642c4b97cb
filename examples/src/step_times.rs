//! Wall times of the tracker's steps (`--step-times`): how long each `Tracker::step` took on
//! this host, per survey kind, with the steps that re-solved the route map and the
//! end-of-survey exact solve (`RouteMap::solve_full`) apart.
//!
//! The tracker reports a re-solve as `StepReport::route_updated`; the exact solve is made in
//! the step that enters [`Mode::Done`] (the simulation stops at that step), so that step is
//! the one reported as the final solve and left out of the other figures. Wall times depend
//! on the machine and its load: they are only measured when asked, and never change what
//! the simulation does.

use std::fmt::Write as _;
use std::time::Instant;

use cable_search::{Mode, StepReport};

/// What a timed step did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepKind {
    /// Guidance only: no route solve.
    Guidance,
    /// The route map re-solved its window about new evidence (`route_updated`).
    ReSolve,
    /// The exact solve of the whole route at the end of the survey (the step into Done).
    FinalSolve,
}

/// One timed step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepSample {
    /// Wall time of `Tracker::step`, µs.
    pub time_us: f64,
    /// The tracker's mode after the step.
    pub mode: Mode,
    /// What the step did.
    pub kind: StepKind,
}

impl StepSample {
    /// The sample of a step that took `time_us` and reported `report` (or refused its input,
    /// leaving the tracker in `mode_after`).
    pub fn of(time_us: f64, report: Option<&StepReport>, mode_after: Mode) -> Self {
        let kind = match report {
            Some(r) if r.command.mode == Mode::Done => StepKind::FinalSolve,
            Some(r) if r.route_updated => StepKind::ReSolve,
            _ => StepKind::Guidance,
        };
        Self {
            time_us,
            mode: mode_after,
            kind,
        }
    }
}

/// Runs `step` (one tracker step, returning its result and the tracker's mode after it)
/// and, when `log` is given, appends its wall time to it.
///
/// # Errors
/// The step's error (the step is timed all the same).
pub fn timed<E>(
    log: Option<&mut Vec<StepSample>>,
    step: impl FnOnce() -> (Result<StepReport, E>, Mode),
) -> Result<StepReport, E> {
    let Some(log) = log else {
        return step().0;
    };
    let started = Instant::now();
    let (result, mode_after) = step();
    let time_us = started.elapsed().as_secs_f64() * 1e6;
    log.push(StepSample::of(time_us, result.as_ref().ok(), mode_after));
    result
}

/// Keeps, step by step, the shorter of two timings of the same flight (a survey flown again
/// with the same seed takes the same steps): a step the scheduler preempted in one flight is
/// timed by the other, so that what remains is the step's own cost.
///
/// # Errors
/// When the flights differ (another number of steps, or a step that did something else).
pub fn keep_faster(samples: &mut [StepSample], again: &[StepSample]) -> Result<(), String> {
    if samples.len() != again.len() {
        return Err(format!(
            "step times: a repeated flight took {} steps, the first {}",
            again.len(),
            samples.len()
        ));
    }
    for (k, (s, a)) in samples.iter_mut().zip(again).enumerate() {
        if (s.mode, s.kind) != (a.mode, a.kind) {
            return Err(format!("step times: step {k} differs in a repeated flight"));
        }
        s.time_us = s.time_us.min(a.time_us);
    }
    Ok(())
}

/// Median, 99th percentile and worst of a set of step times.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Distribution {
    /// Number of steps.
    pub steps: usize,
    /// Median (nearest rank), µs.
    pub median_us: f64,
    /// 99th percentile (nearest rank), µs.
    pub p99_us: f64,
    /// Worst, µs.
    pub worst_us: f64,
}

/// The `p`-th percentile of `sorted` (ascending) by nearest rank: the `ceil(p n / 100)`-th
/// smallest value (the smallest for `p = 0`); `None` when empty.
pub fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    let rank = (p / 100.0 * sorted.len() as f64).ceil() as usize;
    sorted.get(rank.max(1) - 1).copied()
}

impl Distribution {
    /// The distribution of `times_us`; `None` when there are none.
    pub fn of(times_us: impl Iterator<Item = f64>) -> Option<Self> {
        let mut xs: Vec<f64> = times_us.collect();
        xs.sort_by(f64::total_cmp);
        Some(Self {
            steps: xs.len(),
            median_us: percentile(&xs, 50.0)?,
            p99_us: percentile(&xs, 99.0)?,
            worst_us: *xs.last()?,
        })
    }
}

/// The step times of one survey kind, pooled over the runs.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SurveySteps {
    /// Every step but the final solve.
    #[serde(flatten)]
    pub steps: Distribution,
    /// The tracker's mode after the worst of them.
    pub worst_mode: &'static str,
    /// The steps that re-solved the route map (`route_updated`, the final solve apart).
    pub re_solve: Option<Distribution>,
    /// The end-of-survey exact solve, one per survey that reached Done.
    pub final_solve: Option<Distribution>,
}

impl SurveySteps {
    /// The statistics of the surveys' samples; `None` without any step but a final solve.
    pub fn of<'a>(surveys: impl Iterator<Item = &'a [StepSample]> + Clone) -> Option<Self> {
        let samples = || surveys.clone().flatten();
        let times = |kind: Option<StepKind>| {
            samples()
                .filter(move |s| match kind {
                    Some(k) => s.kind == k,
                    None => s.kind != StepKind::FinalSolve,
                })
                .map(|s| s.time_us)
        };
        let worst = times(None)
            .zip(samples().filter(|s| s.kind != StepKind::FinalSolve))
            .max_by(|a, b| a.0.total_cmp(&b.0))?
            .1;
        Some(Self {
            steps: Distribution::of(times(None))?,
            worst_mode: worst.mode.as_str(),
            re_solve: Distribution::of(times(Some(StepKind::ReSolve))),
            final_solve: Distribution::of(times(Some(StepKind::FinalSolve))),
        })
    }
}

/// The step times of the tracker's surveys, per kind (the `step_times` key of `--json`).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StepTimes {
    /// The initial surveys.
    pub initial: Option<SurveySteps>,
    /// The follow-up surveys (none when the scenario flies none).
    pub follow_up: Option<SurveySteps>,
}

impl StepTimes {
    /// The statistics of each kind's timed surveys.
    pub fn of<'a>(
        initial: impl Iterator<Item = &'a [StepSample]> + Clone,
        follow_up: impl Iterator<Item = &'a [StepSample]> + Clone,
    ) -> Self {
        Self {
            initial: SurveySteps::of(initial),
            follow_up: SurveySteps::of(follow_up),
        }
    }

    /// The table's lines: one per survey kind.
    pub fn lines(&self, runs: usize) -> String {
        let mut out = format!(
            "Tracker step wall times over {runs} run(s), µs (std::time::Instant; the final exact solve apart):\n"
        );
        for (label, s) in [("initial", &self.initial), ("follow-up", &self.follow_up)] {
            let Some(s) = s else { continue };
            let d = &s.steps;
            let _ = write!(
                out,
                "  {label:<9} {} steps: median {:.1}, p99 {:.1}, worst {:.1} ({})",
                d.steps, d.median_us, d.p99_us, d.worst_us, s.worst_mode
            );
            if let Some(r) = &s.re_solve {
                let _ = write!(
                    out,
                    "; {} re-solves: median {:.1}, worst {:.1}",
                    r.steps, r.median_us, r.worst_us
                );
            }
            if let Some(f) = &s.final_solve {
                let _ = write!(
                    out,
                    "; final solve ({}): median {:.1}, worst {:.1}",
                    f.steps, f.median_us, f.worst_us
                );
            }
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(time_us: f64, mode: Mode, kind: StepKind) -> StepSample {
        StepSample {
            time_us,
            mode,
            kind,
        }
    }

    #[test]
    fn nearest_rank_percentiles_of_one_to_a_hundred() {
        let xs: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(percentile(&xs, 50.0), Some(50.0));
        assert_eq!(percentile(&xs, 99.0), Some(99.0));
        assert_eq!(percentile(&xs, 99.5), Some(100.0));
        assert_eq!(percentile(&xs, 100.0), Some(100.0));
        assert_eq!(percentile(&xs, 0.0), Some(1.0));
        assert_eq!(percentile(&xs, 0.5), Some(1.0));
        assert_eq!(percentile(&[], 50.0), None);
    }

    #[test]
    fn the_distribution_sorts_its_input() {
        // 7 values: the median is the 4th smallest, the 99th percentile the 7th.
        let d = Distribution::of([5.0, 1.0, 7.0, 3.0, 2.0, 6.0, 4.0].into_iter());
        assert_eq!(
            d,
            Some(Distribution {
                steps: 7,
                median_us: 4.0,
                p99_us: 7.0,
                worst_us: 7.0
            })
        );
        // 200 values 1..=200: the 99th percentile is the 198th.
        let d = Distribution::of((1..=200).rev().map(f64::from));
        assert_eq!(d.map(|d| (d.median_us, d.p99_us)), Some((100.0, 198.0)));
        assert_eq!(Distribution::of(std::iter::empty()), None);
    }

    #[test]
    fn the_final_solve_is_reported_apart_and_re_solves_on_their_own() {
        let run_a = [
            sample(2.0, Mode::Search, StepKind::Guidance),
            sample(30.0, Mode::Follow, StepKind::ReSolve),
            sample(3.0, Mode::Follow, StepKind::Guidance),
            sample(900.0, Mode::Done, StepKind::FinalSolve),
        ];
        let run_b = [
            sample(50.0, Mode::Return, StepKind::Guidance),
            sample(10.0, Mode::Follow, StepKind::ReSolve),
            sample(700.0, Mode::Done, StepKind::FinalSolve),
        ];
        let surveys = [&run_a[..], &run_b[..]];
        let s = SurveySteps::of(surveys.iter().copied());
        let Some(s) = s else { panic!("no statistics") };
        // The worst step is run b's return, not either final solve.
        assert_eq!(s.steps.steps, 5);
        assert_eq!(s.steps.worst_us, 50.0);
        assert_eq!(s.worst_mode, "return");
        assert_eq!(s.steps.median_us, 10.0);
        assert_eq!(
            s.re_solve.map(|r| (r.steps, r.median_us, r.worst_us)),
            Some((2, 10.0, 30.0))
        );
        assert_eq!(
            s.final_solve.map(|f| (f.steps, f.median_us, f.worst_us)),
            Some((2, 700.0, 900.0))
        );
    }

    #[test]
    fn the_faster_timing_of_each_step_is_kept_and_other_flights_refused() {
        let mut first = [
            sample(2.0, Mode::Search, StepKind::Guidance),
            sample(4000.0, Mode::Follow, StepKind::ReSolve),
        ];
        let again = [
            sample(3.0, Mode::Search, StepKind::Guidance),
            sample(20.0, Mode::Follow, StepKind::ReSolve),
        ];
        assert_eq!(keep_faster(&mut first, &again), Ok(()));
        assert_eq!(first.map(|s| s.time_us), [2.0, 20.0]);
        assert!(keep_faster(&mut first, &again[..1]).is_err());
        let other = [again[0], sample(20.0, Mode::Follow, StepKind::Guidance)];
        assert!(keep_faster(&mut first, &other).is_err());
        assert_eq!(first.map(|s| s.time_us), [2.0, 20.0]);
    }

    /// A flight with its steps timed takes the same steps as one without: one sample per
    /// step, the survey's last step the final solve, and a re-solve for each observation
    /// that updated the route before it.
    #[test]
    fn a_timed_flight_is_the_same_flight_with_one_sample_per_step() {
        let scenario = crate::scenario::Scenario::field_trial().unwrap_or_else(|e| panic!("{e}"));
        let mut setup = crate::run::Setup::new(scenario).unwrap_or_else(|e| panic!("{e}"));
        let plain = crate::trial::run_trial(&setup, 3).unwrap_or_else(|e| panic!("{e}"));
        setup.time_steps = true;
        let timed = crate::trial::run_trial(&setup, 3).unwrap_or_else(|e| panic!("{e}"));
        let mut all_re_solves = 0;
        for (p, t) in [
            (&plain.initial, &timed.initial),
            (&plain.follow_up, &timed.follow_up),
        ] {
            let (Some(p), Some(t)) = (p, t) else {
                panic!("the field trial flies both surveys")
            };
            assert!(p.step_times.is_none());
            assert_eq!(format!("{:?}", p.trajectory), format!("{:?}", t.trajectory));
            assert_eq!(
                format!("{:?}", p.observations),
                format!("{:?}", t.observations)
            );
            let samples = t.step_times.as_deref().unwrap_or_default();
            let steps = (t.duration_s / setup.scenario.sim.dt_s).round() as usize + 1;
            assert_eq!(samples.len(), steps);
            assert!(!t.timed_out);
            assert_eq!(samples.last().map(|s| s.kind), Some(StepKind::FinalSolve));
            let finals = samples.iter().filter(|s| s.kind == StepKind::FinalSolve);
            assert_eq!(finals.count(), 1);
            let re_solves = samples
                .iter()
                .filter(|s| s.kind == StepKind::ReSolve)
                .count();
            let updated = t.observations.iter().filter(|o| o.route_updated).count();
            // The final solve's step may have made an observation that updated the route.
            assert!(
                re_solves == updated || re_solves + 1 == updated,
                "{re_solves} re-solves, {updated} observations updated the route"
            );
            all_re_solves += re_solves;
        }
        // Seed 3 accepts runs (in its follow-up at least): the re-solves were seen.
        assert!(all_re_solves > 0);
    }

    #[test]
    fn no_samples_no_statistics() {
        let none: [&[StepSample]; 0] = [];
        assert_eq!(SurveySteps::of(none.iter().copied()), None);
        let t = StepTimes::of(none.iter().copied(), none.iter().copied());
        assert_eq!(t.lines(0).lines().count(), 1);
    }
}
