//! The seeded headline test: the default scenario (the paper's field trial), mean over a
//! few seeds, must land in bands a few points wide about the improved tracker's own seeded
//! values, and the lawnmower within its plan's geometry, so that a regression in any crate
//! (detector, frame, route map, guidance, tracker) shows up here; the paper's rules, the
//! other row of the default table, likewise about their own seeded values. The paper's
//! figures are quoted for comparison only; they set none of the bands.

use cable_survey::run::Setup;
use cable_survey::scenario::{Scenario, TrackerMethod};
use cable_survey::trial::run_trial;

const SEEDS: std::ops::Range<u64> = 1..5;

#[test]
fn field_trial_headline_metrics() {
    let s = Scenario::field_trial().unwrap_or_else(|e| panic!("{e}"));
    let setup = Setup::new(s).unwrap_or_else(|e| panic!("{e}"));
    let n = SEEDS.count() as f64;
    let mut sum = [0.0; 7];
    for seed in SEEDS {
        let t = run_trial(&setup, seed).unwrap_or_else(|e| panic!("{e}"));
        for s in [&t.initial, &t.follow_up, &t.lawnmower]
            .into_iter()
            .flatten()
        {
            assert!(s.error.is_none(), "seed {seed}: {:?}", s.error);
            assert!(!s.timed_out, "seed {seed}: a survey timed out");
        }
        let m = t.metrics(&setup);
        for (acc, v) in sum.iter_mut().zip([
            m.inspection_initial,
            m.inspection_followup,
            m.inspection_combined,
            m.distance_efficiency,
            m.survey_efficiency,
            m.lawnmower_inspection,
            m.lawnmower_distance_efficiency,
        ]) {
            assert!(v.is_finite(), "seed {seed}");
            *acc += 100.0 * v / n;
        }
    }
    let [
        initial,
        follow,
        combined,
        distance,
        survey,
        mower_insp,
        mower_dist,
    ] = sum;
    eprintln!(
        "initial {initial:.1} follow-up {follow:.1} combined {combined:.1} distance {distance:.1} \
         survey {survey:.1} lawnmower {mower_insp:.1} / {mower_dist:.2}"
    );
    // Lawnmower: the nominal plan is n = ceil(2 * 14.14 / 2.309) = 13 tracks of 120 m joined
    // by 12 turns of one swath: 120 / (13 * 120 + 12 * 2.309) = 7.56 %; turning at a finite
    // rate and the current add a little distance. The paper: 100 % at 8 %.
    let nominal = 100.0 * 120.0 / (13.0 * 120.0 + 12.0 * 2.309);
    assert!(
        (mower_dist - nominal).abs() < 0.4,
        "lawnmower distance {mower_dist}"
    );
    assert!(mower_insp > 95.0, "lawnmower inspection {mower_insp}");
    // Tracker: seeded values (seeds 1-4, release and debug builds alike) with every
    // improvement: initial 73.6, follow-up 76.1, combined 95.7, distance 37.8, survey 36.1
    // (the paper's rules give about 23 / 25 / 41 / 32 / 13 over 20 seeds; the dives
    // 10-30 / 36-55 / 52-59 / 21-35 / 12-21). The bands are a few points wide: the closed
    // loop is chaotic, so a rounding change in a solver can move a 4-seed mean by a point
    // or two, but a regression towards the paper's figures fails.
    assert!((68.0..=79.0).contains(&initial), "initial {initial}");
    assert!((70.0..=82.0).contains(&follow), "follow-up {follow}");
    assert!((90.0..=100.0).contains(&combined), "combined {combined}");
    assert!(combined >= initial.max(follow), "combined below a part");
    assert!((35.0..=40.5).contains(&distance), "distance {distance}");
    assert!((33.0..=39.5).contains(&survey), "survey {survey}");
    // And the point of the method: well above the lawnmower's survey efficiency.
    assert!(
        survey > 1.5 * mower_insp * mower_dist / 100.0,
        "survey {survey}"
    );
}

#[test]
fn field_trial_paper_rules_headline_metrics() {
    let mut s = Scenario::field_trial().unwrap_or_else(|e| panic!("{e}"));
    s.tracker.method = TrackerMethod::Paper;
    s.lawnmower.enabled = false;
    let setup = Setup::new(s).unwrap_or_else(|e| panic!("{e}"));
    let n = SEEDS.count() as f64;
    let mut sum = [0.0; 4];
    for seed in SEEDS {
        let t = run_trial(&setup, seed).unwrap_or_else(|e| panic!("{e}"));
        let m = t.metrics(&setup);
        for (acc, v) in sum.iter_mut().zip([
            m.inspection_initial,
            m.inspection_followup,
            m.inspection_combined,
            m.survey_efficiency,
        ]) {
            assert!(v.is_finite(), "seed {seed}");
            *acc += 100.0 * v / n;
        }
    }
    let [initial, follow, combined, survey] = sum;
    eprintln!(
        "paper's rules: initial {initial:.1} follow-up {follow:.1} combined {combined:.1} survey {survey:.1}"
    );
    // The paper's method end to end (seeds 1-4): initial 23.1, follow-up 31.5, combined
    // 45.7, survey 15.2 (over 20 seeds 24.2 / 25.7 / 42.3 / 14.0; the dives' combined
    // 52-59). Bands as wide as the improved tracker's, relative to the larger spread.
    assert!((18.0..=28.0).contains(&initial), "initial {initial}");
    assert!((25.0..=38.0).contains(&follow), "follow-up {follow}");
    assert!((40.0..=52.0).contains(&combined), "combined {combined}");
    assert!((12.0..=18.5).contains(&survey), "survey {survey}");
}

#[test]
#[cfg_attr(miri, ignore)]
fn the_calibrated_detector_reproduces_the_dives_combined_inspection() {
    // The claim of field-trial-calibrated.toml: on the reported seeds 1-20 (it was tuned on
    // 1001-1020), the paper's rules give a combined inspection within the 20-seed noise of
    // the dives' range (52.27 to 59.09 %, the paper's table). The band is the dives' range
    // widened by two standard errors of this run's own mean.
    let text = include_str!("../scenarios/field-trial-calibrated.toml");
    let mut s = Scenario::from_toml(text).unwrap_or_else(|e| panic!("{e}"));
    s.tracker.method = TrackerMethod::Paper;
    s.lawnmower.enabled = false;
    let setup = Setup::new(s).unwrap_or_else(|e| panic!("{e}"));
    let combined: Vec<f64> = (1..=20)
        .map(|seed| {
            let t = run_trial(&setup, seed).unwrap_or_else(|e| panic!("{e}"));
            100.0 * t.metrics(&setup).inspection_combined
        })
        .collect();
    let n = combined.len() as f64;
    let mean = combined.iter().sum::<f64>() / n;
    let sd = (combined.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let se = sd / n.sqrt();
    eprintln!("calibrated, paper's rules: combined {mean:.1} ± {sd:.1} (se {se:.1})");
    assert!(
        (52.27 - 2.0 * se..=59.09 + 2.0 * se).contains(&mean),
        "combined {mean} (se {se})"
    );
}
