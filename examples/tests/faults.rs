//! Fault injection: each kind happens at about its configured rate, jitter never reverses
//! time, duplicates and swaps are delivered as described, a refused step does not end the
//! survey, a scenario without faults flies as before, and bad `[faults]` keys are refused
//! with their names.

use cable_detect_tiles::TileGrid;
use cable_frame::Pose2;
use cable_survey::autopilot::{Autopilot, Frame, LinePilot, PilotInput, PilotOutput};
use cable_survey::faults::{Faults, MIN_TIME_STEP_FRACTION};
use cable_survey::run::{Setup, Streams, fly};
use cable_survey::scenario::{FIELD_TRIAL_TOML, FaultsConfig, Scenario, ScenarioError};
use cable_survey::trial::run_trial;
use cable_survey::vehicle::Vehicle;

const FAULTY_TOML: &str = include_str!("../scenarios/field-trial-faults.toml");
const DT: f64 = 0.2;

fn pose(x: f64) -> Pose2 {
    Pose2::try_new(x, 0.0, 0.0).unwrap_or_else(|e| panic!("{e}"))
}

/// A classifier result told apart by its pose's `x`.
fn frame(id: usize) -> (Frame, bool) {
    (
        Frame {
            pose_at_image: pose(id as f64),
            time_s: id as f64,
            tiles: TileGrid::empty(),
            nav_covariance_m2: None,
        },
        false,
    )
}

/// Whether `n` counted events are within `band` (a fraction) of `expected`.
fn about(n: usize, expected: f64, band: f64) -> bool {
    (n as f64 - expected).abs() <= band * expected
}

/// The position error handed over at each of `steps` steps, and the steps flagged as resets.
fn navigation(cfg: &FaultsConfig, steps: usize) -> (Vec<(f64, f64)>, Vec<bool>, Faults) {
    let mut f = Faults::new(3, 0);
    let truth = pose(0.0);
    let mut errors = Vec::with_capacity(steps);
    let mut flags = Vec::with_capacity(steps);
    for k in 0..steps {
        flags.push(f.navigation(cfg, k as f64 * DT));
        let p = f.pose(&truth).unwrap_or_else(|e| panic!("{e}"));
        errors.push((p.x_m(), p.y_m()));
    }
    (errors, flags, f)
}

#[test]
fn an_outlier_is_one_step_that_far_off_at_its_rate() {
    let cfg = FaultsConfig {
        nav_outlier_interval_s: Some(60.0),
        nav_outlier_m: Some(100.0),
        ..FaultsConfig::default()
    };
    let (errors, flags, f) = navigation(&cfg, 500_000); // 100,000 s
    assert!(flags.iter().all(|r| !r), "an outlier is not a reset");
    let mut outliers = 0;
    for e in &errors {
        let m = e.0.hypot(e.1);
        if m == 0.0 {
            continue;
        }
        // Any other step is good: the error is exactly zero or exactly the magnitude.
        assert!((m - 100.0).abs() < 1e-9, "an error of {m} m");
        outliers += 1;
    }
    assert_eq!(outliers, f.counts.nav_outlier);
    // Expected 1667: the band is about 8 standard deviations.
    assert!(
        about(outliers, 100_000.0 / 60.0, 0.2),
        "{outliers} outliers"
    );
    // Directions are spread round the circle: both signs of both axes occur.
    for q in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        assert!(errors.iter().any(|e| e.0 * q.0 > 10.0 && e.1 * q.1 > 10.0));
    }
}

#[test]
fn a_reset_is_a_persistent_jump_flagged_at_its_step() {
    let cfg = FaultsConfig {
        nav_reset_interval_s: Some(200.0),
        nav_reset_m: Some(5.0),
        ..FaultsConfig::default()
    };
    let (errors, flags, f) = navigation(&cfg, 500_000);
    let mut previous = (0.0, 0.0);
    let mut resets = 0;
    for (e, flag) in errors.iter().zip(&flags) {
        let jump = (e.0 - previous.0).hypot(e.1 - previous.1);
        if *flag {
            assert!((jump - 5.0).abs() < 1e-9, "a reset of {jump} m");
            resets += 1;
        } else {
            assert_eq!(*e, previous, "the error changed without a reset");
        }
        previous = *e;
    }
    assert_eq!(resets, f.counts.nav_reset);
    // Expected 500: about 4 standard deviations.
    assert!(about(resets, 100_000.0 / 200.0, 0.2), "{resets} resets");
    // The jumps accumulate (a random walk of 500 steps of 5 m).
    assert!(previous.0.hypot(previous.1) > 5.0);
}

#[test]
fn jitter_has_its_spread_and_never_reverses_time() {
    for sd in [0.05, 1.0] {
        let cfg = FaultsConfig {
            time_jitter_s: Some(sd),
            ..FaultsConfig::default()
        };
        let mut f = Faults::new(5, 0);
        let mut last = f64::NEG_INFINITY;
        let (mut s2, mut n) = (0.0, 0.0);
        for k in 0..100_000 {
            let t = k as f64 * DT;
            let given = f.time(&cfg, t, DT);
            assert!(
                given >= last + MIN_TIME_STEP_FRACTION * DT * (1.0 - 1e-9),
                "time went from {last} to {given} (sd {sd})"
            );
            last = given;
            s2 += (given - t).powi(2);
            n += 1.0;
        }
        let spread = (s2 / n).sqrt();
        if sd < DT / 4.0 {
            // The clamp is almost never active: the spread is the configured one.
            assert!((spread - sd).abs() < 0.05 * sd, "spread {spread} for {sd}");
        } else {
            assert!(spread > 0.1 * sd, "spread {spread} for {sd}");
        }
    }
    // Without jitter the time is the step time itself.
    let mut f = Faults::new(5, 0);
    assert_eq!(f.time(&FaultsConfig::default(), 1.4, DT), 1.4);
}

/// Feeds one result every `period` steps through `deliver` for `steps` steps and returns the
/// ids delivered, in order, with the step each arrived at.
fn deliveries(cfg: &FaultsConfig, period: usize, steps: usize) -> (Vec<(usize, usize)>, Faults) {
    let mut f = Faults::new(11, 0);
    let mut out = Vec::new();
    for k in 0..steps {
        let finished = (k % period == 0).then(|| frame(k / period));
        if let Some((fr, _)) = f.deliver(cfg, k as f64 * DT, finished) {
            out.push((fr.pose_at_image.x_m() as usize, k));
        }
    }
    (out, f)
}

#[test]
fn duplicates_come_again_at_the_next_step() {
    let cfg = FaultsConfig {
        duplicate_frame_fraction: Some(0.2),
        ..FaultsConfig::default()
    };
    let (out, f) = deliveries(&cfg, 20, 200_000);
    let sent = 10_000;
    assert_eq!(out.len(), sent + f.counts.duplicate_frame);
    assert!(about(f.counts.duplicate_frame, 0.2 * sent as f64, 0.15));
    let mut dups = 0;
    for w in out.windows(2) {
        if let [(a, ka), (b, kb)] = w {
            assert!(b >= a, "out of order without swaps");
            if a == b {
                dups += 1;
                assert_eq!(*kb, ka + 1, "a duplicate comes at the next step");
            }
        }
    }
    assert_eq!(dups, f.counts.duplicate_frame);
}

#[test]
fn a_swapped_result_comes_right_after_the_next_one() {
    let cfg = FaultsConfig {
        out_of_order_frame_fraction: Some(0.2),
        ..FaultsConfig::default()
    };
    let (out, f) = deliveries(&cfg, 20, 200_000);
    let sent = 10_000;
    // At most the last one is still held at the end.
    assert!(out.len() + 1 >= sent && out.len() <= sent, "{}", out.len());
    let mut swaps = 0;
    for w in out.windows(2) {
        if let [(a, ka), (b, kb)] = w
            && b < a
        {
            swaps += 1;
            assert_eq!(*a, b + 1, "only neighbours swap");
            assert_eq!(*kb, ka + 1, "the held one follows at the next step");
        }
    }
    let held_at_end = sent - out.len();
    assert_eq!(swaps + held_at_end, f.counts.out_of_order_frame);
    // Each swap needs a free hold, so the share is a little below the fraction.
    assert!(about(swaps, 0.2 * sent as f64, 0.3), "{swaps} swaps");
    let mut ids: Vec<usize> = out.iter().map(|o| o.0).collect();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(
        ids.len(),
        out.len(),
        "a swap neither loses nor repeats a result"
    );
}

#[test]
fn stalls_arrive_at_their_rate_and_drop_results_while_they_last() {
    let cfg = FaultsConfig {
        classifier_stall_interval_s: Some(300.0),
        classifier_stall_s: Some(30.0),
        ..FaultsConfig::default()
    };
    // One result per step for 200,000 s.
    let steps = 1_000_000;
    let (out, f) = deliveries(&cfg, 1, steps);
    assert!(
        about(f.counts.classifier_stall, 200_000.0 / 300.0, 0.2),
        "{} stalls",
        f.counts.classifier_stall
    );
    // Poisson stalls of fixed length cover 1 - exp(-30 / 300) of the time.
    let lost = 1.0 - out.len() as f64 / steps as f64;
    let expected = 1.0 - (-0.1f64).exp();
    assert!((lost - expected).abs() < 0.25 * expected, "lost {lost}");
    // A stall drops a contiguous run of at least 30 s of results.
    let gap = out
        .windows(2)
        .map(|w| match w {
            [(_, a), (_, b)] => b - a,
            _ => 0,
        })
        .max()
        .unwrap_or(0);
    assert!(gap as f64 * DT >= 30.0 - DT, "longest gap {gap} steps");
}

fn faulty_setup() -> Setup {
    let s = Scenario::from_toml(FAULTY_TOML).unwrap_or_else(|e| panic!("{e}"));
    Setup::new(s).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_faulty_field_trial_injects_at_the_configured_rates() {
    let setup = faulty_setup();
    let (mut time_s, mut results) = (0.0, 0usize);
    let mut counts = cable_survey::faults::FaultCounts::default();
    for seed in 1..=6 {
        let t = run_trial(&setup, seed).unwrap_or_else(|e| panic!("{e}"));
        for s in [&t.initial, &t.follow_up, &t.lawnmower]
            .into_iter()
            .flatten()
        {
            time_s += s.duration_s;
            counts.add(&s.faults);
            assert!(s.error.is_none(), "{:?}", s.error);
        }
        for s in [&t.initial, &t.follow_up].into_iter().flatten() {
            results += s.frames;
        }
    }
    assert!(
        about(counts.nav_outlier, time_s / 600.0, 0.35),
        "{counts:?} in {time_s} s"
    );
    assert!(
        about(counts.classifier_stall, time_s / 300.0, 0.35),
        "{counts:?} in {time_s} s"
    );
    assert_eq!(counts.nav_reset, 0);
    assert_eq!(counts.out_of_order_frame, 0);
    // 1 % of the results the tracker was given were second copies (the lawnmower's results
    // are counted too, so this is a lower bound on the tracker's share).
    assert!(counts.duplicate_frame > 0);
    assert!(
        counts.duplicate_frame as f64 >= 0.3 * 0.01 * results as f64,
        "{counts:?} for {results} results"
    );
}

#[test]
fn a_scenario_without_faults_flies_as_before() {
    // An empty `[faults]` table and one whose fractions are zero are the same as none.
    let plain = Setup::new(Scenario::field_trial().unwrap_or_else(|e| panic!("{e}")))
        .unwrap_or_else(|e| panic!("{e}"));
    let zero = format!(
        "{FIELD_TRIAL_TOML}\n[faults]\nduplicate_frame_fraction = 0.0\nout_of_order_frame_fraction = 0.0\ntime_jitter_s = 0.0\n"
    );
    let zero = Setup::new(Scenario::from_toml(&zero).unwrap_or_else(|e| panic!("{e}")))
        .unwrap_or_else(|e| panic!("{e}"));
    let print = |setup: &Setup, seed| {
        let t = run_trial(setup, seed).unwrap_or_else(|e| panic!("{e}"));
        let counts: usize = [&t.initial, &t.follow_up, &t.lawnmower]
            .into_iter()
            .flatten()
            .map(|s| s.faults.total() + s.refused)
            .sum();
        assert_eq!(counts, 0);
        [&t.initial, &t.follow_up, &t.lawnmower]
            .into_iter()
            .flatten()
            .flat_map(|s| s.trajectory.iter())
            .map(|r| {
                (
                    r.time_s.to_bits(),
                    r.truth.x.to_bits(),
                    r.estimate.y.to_bits(),
                )
            })
            .collect::<Vec<_>>()
    };
    for seed in [1, 2] {
        assert_eq!(print(&plain, seed), print(&zero, seed));
    }
}

#[test]
fn faults_draw_from_their_own_stream() {
    // Duplicated results change nothing for the lawnmower (it ignores results): its flight
    // is the fault-free one bit for bit, so the faults drew nothing from the navigation or
    // classifier streams.
    let plain = Setup::new(Scenario::field_trial().unwrap_or_else(|e| panic!("{e}")))
        .unwrap_or_else(|e| panic!("{e}"));
    let dup = format!("{FIELD_TRIAL_TOML}\n[faults]\nduplicate_frame_fraction = 0.5\n");
    let dup = Setup::new(Scenario::from_toml(&dup).unwrap_or_else(|e| panic!("{e}")))
        .unwrap_or_else(|e| panic!("{e}"));
    let fly = |setup: &Setup| {
        cable_survey::trial::fly_lawnmower(setup, 4).unwrap_or_else(|e| panic!("{e}"))
    };
    let (a, b) = (fly(&plain), fly(&dup));
    assert!(b.faults.duplicate_frame > 0);
    let path = |s: &cable_survey::run::SurveyOutcome| {
        s.trajectory
            .iter()
            .map(|r| (r.truth.x.to_bits(), r.estimate.y.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(path(&a), path(&b));
    assert_eq!(a.images, b.images);
}

/// A pilot that refuses every `every`-th step and otherwise flies a line.
struct Refusing {
    line: LinePilot,
    every: usize,
    steps: usize,
    saw_time: Vec<f64>,
}

impl Autopilot for Refusing {
    fn step(&mut self, input: &PilotInput<'_>) -> Result<PilotOutput, String> {
        self.steps += 1;
        self.saw_time.push(input.time_s);
        if self.steps.is_multiple_of(self.every) {
            return Err(format!("refused step {}", self.steps));
        }
        self.line.step(input)
    }
}

#[test]
fn a_refused_step_is_counted_and_the_survey_goes_on() {
    let setup = Setup::new(Scenario::field_trial().unwrap_or_else(|e| panic!("{e}")))
        .unwrap_or_else(|e| panic!("{e}"));
    let (p, q) = (
        setup.world.site.to_world(0.0, 0.0),
        setup.world.site.to_world(120.0, 0.0),
    );
    let mut pilot = Refusing {
        line: LinePilot::new(p, q, 3.0),
        every: 7,
        steps: 0,
        saw_time: Vec::new(),
    };
    let mut streams = Streams::new(1, 9);
    let mut v = Vehicle::new(
        setup.scenario.vehicle,
        setup.scenario.navigation,
        p.x,
        p.y,
        (q.y - p.y).atan2(q.x - p.x),
        &mut streams.nav,
    );
    let out = fly(&setup, &mut v, &mut pilot, &mut streams, 0.0, 1e5);
    assert!(out.error.is_none(), "{:?}", out.error);
    assert!(!out.timed_out);
    // It reached the end of the line (120 m at 0.2 m/s, about 600 s).
    assert!(out.duration_s > 550.0, "{}", out.duration_s);
    assert_eq!(out.refused, pilot.steps / 7);
    assert_eq!(out.first_refusal.as_deref(), Some("refused step 7"));
    assert!(out.trajectory.iter().any(|r| r.mode == "refused"));
    // No jitter configured: the pilot saw the step times.
    assert!(pilot.saw_time.windows(2).all(|w| w[1] > w[0]));
}

fn invalid(text: &str) -> String {
    match Scenario::from_toml(text) {
        Ok(_) => panic!("accepted a bad [faults] table"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_fault_keys_are_refused_with_their_names() {
    for (table, key) in [
        (
            "nav_outlier_interval_s = 600.0\nnav_outlier_m = -1.0",
            "nav_outlier_m",
        ),
        (
            "nav_outlier_interval_s = 600.0\nnav_outlier_m = nan",
            "nav_outlier_m",
        ),
        ("nav_outlier_interval_s = 600.0", "nav_outlier_m"),
        ("nav_outlier_m = 100.0", "nav_outlier_interval_s"),
        (
            "nav_outlier_interval_s = inf\nnav_outlier_m = 1.0",
            "nav_outlier_interval_s",
        ),
        (
            "nav_outlier_interval_s = 0.0\nnav_outlier_m = 1.0",
            "nav_outlier_interval_s",
        ),
        (
            "nav_reset_interval_s = 60.0\nnav_reset_m = -2.0",
            "nav_reset_m",
        ),
        (
            "nav_reset_interval_s = -60.0\nnav_reset_m = 2.0",
            "nav_reset_interval_s",
        ),
        ("nav_reset_m = 2.0", "nav_reset_interval_s"),
        ("classifier_stall_interval_s = 300.0", "classifier_stall_s"),
        (
            "classifier_stall_interval_s = 300.0\nclassifier_stall_s = inf",
            "classifier_stall_s",
        ),
        ("classifier_stall_s = 30.0", "classifier_stall_interval_s"),
        ("duplicate_frame_fraction = 1.5", "duplicate_frame_fraction"),
        (
            "duplicate_frame_fraction = -0.1",
            "duplicate_frame_fraction",
        ),
        (
            "out_of_order_frame_fraction = nan",
            "out_of_order_frame_fraction",
        ),
        ("time_jitter_s = -0.05", "time_jitter_s"),
        ("time_jitter_s = inf", "time_jitter_s"),
    ] {
        let text = format!("{FIELD_TRIAL_TOML}\n[faults]\n{table}\n");
        let err = Scenario::from_toml(&text).err();
        assert!(matches!(err, Some(ScenarioError::Invalid(_))), "{table}");
        let msg = invalid(&text);
        assert!(msg.contains(key), "{table}: {msg}");
    }
    // A misspelt key and a mistyped value are named by the parser.
    let msg = invalid(&format!(
        "{FIELD_TRIAL_TOML}\n[faults]\nnav_outlier_mm = 1.0\n"
    ));
    assert!(msg.contains("nav_outlier_mm"), "{msg}");
    let msg = invalid(&format!(
        "{FIELD_TRIAL_TOML}\n[faults]\ntime_jitter_s = \"fast\"\n"
    ));
    assert!(msg.contains("time_jitter_s"), "{msg}");
    // The edges are accepted.
    let ok = format!(
        "{FIELD_TRIAL_TOML}\n[faults]\nduplicate_frame_fraction = 1.0\nout_of_order_frame_fraction = 0.0\ntime_jitter_s = 0.0\nnav_reset_interval_s = 0.2\nnav_reset_m = 0.0\n"
    );
    assert!(Scenario::from_toml(&ok).is_ok());
}

/// A pilot that flies a line and records the times it is handed.
struct Recording {
    line: LinePilot,
    times: Vec<f64>,
}

impl Autopilot for Recording {
    fn step(&mut self, input: &PilotInput<'_>) -> Result<PilotOutput, String> {
        self.times.push(input.time_s);
        self.line.step(input)
    }
}

#[test]
fn jittered_time_strictly_increases_in_the_loop_and_across_surveys() {
    let text = format!("{FIELD_TRIAL_TOML}\n[faults]\ntime_jitter_s = 0.5\n");
    let setup = Setup::new(Scenario::from_toml(&text).unwrap_or_else(|e| panic!("{e}")))
        .unwrap_or_else(|e| panic!("{e}"));
    let (p, q) = (
        setup.world.site.to_world(0.0, 0.0),
        setup.world.site.to_world(30.0, 0.0),
    );
    let mut streams = Streams::new(2, 0);
    let mut v = Vehicle::new(
        setup.scenario.vehicle,
        setup.scenario.navigation,
        p.x,
        p.y,
        (q.y - p.y).atan2(q.x - p.x),
        &mut streams.nav,
    );
    let mut there = Recording {
        line: LinePilot::new(p, q, 3.0),
        times: Vec::new(),
    };
    let first = fly(&setup, &mut v, &mut there, &mut streams, 0.0, 1e4);
    // Back along the line, continuing the clock as the follow-up survey does: its first step
    // has the time of the first survey's last.
    let mut back = Recording {
        line: LinePilot::new(q, p, 3.0),
        times: Vec::new(),
    };
    fly(
        &setup,
        &mut v,
        &mut back,
        &mut streams,
        first.duration_s,
        1e4,
    );
    let times: Vec<f64> = there.times.iter().chain(&back.times).copied().collect();
    assert!(times.len() > 1000, "{}", times.len());
    let dt = setup.scenario.sim.dt_s;
    for w in times.windows(2) {
        if let [a, b] = w {
            assert!(*b > *a, "time went from {a} to {b}");
        }
    }
    // And it was jittered: most steps are not exactly one step apart.
    let off = times
        .windows(2)
        .filter(|w| matches!(w, [a, b] if (b - a - dt).abs() > 1e-6))
        .count();
    assert!(off > times.len() / 2, "{off}");
}
