//! The same seed gives the same trial, bit for bit; another seed gives another one.

use cable_survey::run::Setup;
use cable_survey::scenario::Scenario;
use cable_survey::trial::run_trial;

fn setup() -> Setup {
    let s = Scenario::field_trial().unwrap_or_else(|e| panic!("{e}"));
    Setup::new(s).unwrap_or_else(|e| panic!("{e}"))
}

fn fingerprint(setup: &Setup, seed: u64) -> (Vec<u64>, Vec<(u64, u64)>) {
    let t = run_trial(setup, seed).unwrap_or_else(|e| panic!("{e}"));
    let m = t.metrics(setup);
    let metrics = [
        m.inspection_initial,
        m.inspection_followup,
        m.inspection_combined,
        m.distance_efficiency,
        m.lawnmower_inspection,
        m.lawnmower_distance_efficiency,
    ]
    .map(f64::to_bits)
    .to_vec();
    let path = t
        .initial
        .iter()
        .chain(t.follow_up.iter())
        .flat_map(|s| s.trajectory.iter())
        .map(|r| (r.truth.x.to_bits(), r.truth.y.to_bits()))
        .collect();
    (metrics, path)
}

#[test]
fn same_seed_same_trial_other_seed_other_trial() {
    let setup = setup();
    let a = fingerprint(&setup, 42);
    let b = fingerprint(&setup, 42);
    assert_eq!(a, b);
    let c = fingerprint(&setup, 43);
    assert_ne!(a.1, c.1, "a different seed must change the path");
}
