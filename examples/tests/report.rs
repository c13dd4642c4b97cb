//! The summary over seeds: its JSON form (flat `name` / `name_sd` keys, percent values) and
//! the printed table's layout.

use cable_survey::report::{json, summarise, table};
use cable_survey::run::{Setup, Trial};
use cable_survey::scenario::Scenario;
use cable_survey::trial::run_trial;

/// The keys `--json` has always printed, in serde_json's (alphabetical) order.
const KEYS: [&str; 26] = [
    "distance_efficiency",
    "distance_efficiency_initial",
    "distance_efficiency_initial_sd",
    "distance_efficiency_sd",
    "initial_surveys_with_accepted_run",
    "inspection_combined",
    "inspection_combined_sd",
    "inspection_followup",
    "inspection_followup_sd",
    "inspection_initial",
    "inspection_initial_sd",
    "lawnmower_distance_efficiency",
    "lawnmower_distance_efficiency_sd",
    "lawnmower_inspection",
    "lawnmower_inspection_sd",
    "lawnmower_survey_efficiency",
    "lawnmower_survey_efficiency_sd",
    "runs",
    "scenario",
    "seed",
    "survey_efficiency",
    "survey_efficiency_initial",
    "survey_efficiency_initial_sd",
    "survey_efficiency_sd",
    "timed_out",
    "wall_s_per_run",
];

/// The keys added for the route against the true cable (each with its `_sd`).
const ROUTE_KEYS: [&str; 10] = [
    "displaced_inspection",
    "displaced_inspection_initial",
    "envelope_containment",
    "envelope_containment_initial",
    "route_rms_error_initial_m",
    "route_rms_error_inspected_initial_m",
    "route_rms_error_inspected_kept_m",
    "route_rms_error_inspected_m",
    "route_rms_error_m",
    "route_rms_error_prior_m",
];

/// The keys added for fault injection, and the kinds counted.
const FAULT_KEYS: [&str; 2] = ["faults_injected", "faults_refused"];
const FAULT_KINDS: [&str; 5] = [
    "classifier_stall",
    "duplicate_frame",
    "nav_outlier",
    "nav_reset",
    "out_of_order_frame",
];

/// The keys added for the surveys a run set lost to the time limit or an error.
const WARNING_KEYS: [&str; 3] = ["first_error", "surveys_errored", "warnings"];

fn two_trials() -> (Setup, Vec<Trial>) {
    let setup = Setup::new(Scenario::field_trial().unwrap()).unwrap();
    let trials = (1..=2).map(|s| run_trial(&setup, s).unwrap()).collect();
    (setup, trials)
}

#[test]
fn json_summary_is_flat_in_percent() {
    let (setup, trials) = two_trials();
    let summary = summarise(&setup, &trials, 1);
    let v = json(&summary).unwrap();
    let obj = v.as_object().unwrap();
    // The keys it has always printed, unchanged, and the fault counts and the route metrics
    // beside them.
    let route = |k: &str| ROUTE_KEYS.contains(&k.strip_suffix("_sd").unwrap_or(k));
    let keys: Vec<&str> = obj
        .keys()
        .map(String::as_str)
        .filter(|k| !FAULT_KEYS.contains(k) && !WARNING_KEYS.contains(k) && !route(k))
        .collect();
    assert_eq!(keys, KEYS);
    assert_eq!(
        obj.len(),
        KEYS.len() + FAULT_KEYS.len() + WARNING_KEYS.len() + 2 * ROUTE_KEYS.len()
    );
    assert_eq!(obj["warnings"], 0);
    assert_eq!(obj["surveys_errored"], 0);
    assert!(obj["first_error"].is_null());
    for k in ROUTE_KEYS {
        assert!(
            obj.contains_key(k) && obj.contains_key(&format!("{k}_sd")),
            "{k}"
        );
    }
    let kinds: Vec<&str> = obj["faults_injected"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(kinds, FAULT_KINDS);
    assert!(
        obj["faults_injected"]
            .as_object()
            .unwrap()
            .values()
            .all(|v| v == 0)
    );
    assert_eq!(obj["faults_refused"], 0);
    assert_eq!(obj["runs"], 2);
    assert_eq!(obj["seed"], 1);
    assert_eq!(obj["scenario"], "field-trial");
    let [a, b] = [0, 1].map(|k| trials[k].metrics(&setup).inspection_combined);
    let mean = obj["inspection_combined"].as_f64().unwrap();
    let sd = obj["inspection_combined_sd"].as_f64().unwrap();
    assert!((mean - 50.0 * (a + b)).abs() < 1e-9, "{mean} vs {a}, {b}");
    assert!(
        (sd - 100.0 * (a - b).abs() / 2f64.sqrt()).abs() < 1e-9,
        "{sd}"
    );
}

#[test]
fn a_metric_no_run_has_is_null() {
    let (setup, mut trials) = two_trials();
    for t in &mut trials {
        t.follow_up = None;
    }
    let v = json(&summarise(&setup, &trials, 1)).unwrap();
    assert!(v["inspection_followup"].is_null());
    assert!(v["inspection_followup_sd"].is_null());
    assert!(v["inspection_initial"].is_f64());
}

#[test]
fn table_rows_line_up() {
    let (setup, trials) = two_trials();
    let text = table(&setup, &summarise(&setup, &trials, 1));
    let grid: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with('+') || l.starts_with('|'))
        .collect();
    // Top, under the header, between the paper's rows and ours, bottom.
    assert_eq!(grid.iter().filter(|l| l.starts_with('+')).count(), 4);
    assert_eq!(grid.len(), 4 + 2 + 4 + 2);
    let width = grid[0].chars().count();
    assert!(grid.iter().all(|l| l.chars().count() == width), "{text}");
    // The inspection heading spans three columns: two fewer separators on its row.
    let bars = |l: &str| l.matches('|').count();
    assert_eq!(bars(grid[1]) + 2, bars(grid[2]), "{text}");
    assert!(grid[1].contains("Inspection efficiency (%)"));
    assert!(text.contains(" ± "), "two runs show mean ± sd: {text}");
}

#[test]
fn injected_faults_are_summed_and_printed() {
    let text = include_str!("../scenarios/field-trial-faults.toml");
    let setup = Setup::new(Scenario::from_toml(text).unwrap()).unwrap();
    let trials: Vec<Trial> = (1..=2).map(|s| run_trial(&setup, s).unwrap()).collect();
    let summary = summarise(&setup, &trials, 1);
    let surveys = || {
        trials
            .iter()
            .flat_map(|t| [&t.initial, &t.follow_up])
            .flatten()
    };
    let stalls: usize = surveys().map(|s| s.faults.classifier_stall).sum();
    let refused: usize = surveys().map(|s| s.refused).sum();
    assert!(stalls > 0);
    let v = json(&summary).unwrap();
    assert_eq!(v["faults_injected"]["classifier_stall"], stalls);
    assert_eq!(v["faults_refused"], refused);
    let printed = table(&setup, &summary);
    assert!(
        printed.contains(&format!("{stalls} classifier stall(s)")),
        "{printed}"
    );
    // Without faults the line is not printed.
    let (setup, trials) = two_trials();
    assert!(!table(&setup, &summarise(&setup, &trials, 1)).contains("Faults injected"));
}

#[test]
fn warnings_and_errors_are_counted_in_the_json() {
    // A time limit far below what a survey needs: every survey stops at it.
    let text = include_str!("../scenarios/field-trial.toml")
        .replace("max_time_factor = 30.0", "max_time_factor = 0.5");
    let setup = Setup::new(Scenario::from_toml(&text).unwrap()).unwrap();
    let mut trials: Vec<Trial> = (1..=2).map(|s| run_trial(&setup, s).unwrap()).collect();
    let surveys = |trials: &[Trial]| {
        trials
            .iter()
            .flat_map(|t| [&t.initial, &t.follow_up, &t.lawnmower])
            .flatten()
            .filter(|s| s.timed_out)
            .count()
    };
    let timed_out = surveys(&trials);
    assert!(timed_out > 0);
    let v = json(&summarise(&setup, &trials, 1)).unwrap();
    assert_eq!(v["timed_out"], timed_out);
    assert_eq!(v["surveys_errored"], 0);
    assert_eq!(v["warnings"], timed_out);
    assert!(v["first_error"].is_null());
    // Two surveys stopped by an error: counted, the first message kept, and the table says so.
    let messages = ["first failure", "second failure"];
    for (t, m) in trials.iter_mut().zip(messages) {
        if let Some(s) = t.initial.as_mut() {
            s.error = Some(m.into());
        }
    }
    let summary = summarise(&setup, &trials, 1);
    let v = json(&summary).unwrap();
    assert_eq!(v["surveys_errored"], 2);
    assert_eq!(v["first_error"], "first failure");
    assert_eq!(v["warnings"], timed_out + 2);
    let printed = table(&setup, &summary);
    assert!(
        printed.contains("WARNING: 2 survey(s) stopped by an error, e.g.: first failure"),
        "{printed}"
    );
    assert!(
        printed.contains(&format!(
            "WARNING: {timed_out} survey(s) stopped at the time limit."
        )),
        "{printed}"
    );
}
