//! The improvement switches from a scenario file, the paper's method, the zig-zag's tie side
//! drawn per seed, and the command line's rule comparison and ablation.

use std::process::Command;

use cable_search::{Improvement, ImprovementSet};
use cable_survey::run::Setup;
use cable_survey::scenario::{FIELD_TRIAL_TOML, Scenario};
use cable_survey::trial::run_trial;

/// The field trial with `line` added to its `[tracker]` table.
fn with_tracker_line(line: &str) -> Result<Scenario, String> {
    let text = FIELD_TRIAL_TOML.replace("[tracker]\n", &format!("[tracker]\n{line}\n"));
    assert_ne!(text, FIELD_TRIAL_TOML);
    Scenario::from_toml(&text).map_err(|e| e.to_string())
}

#[test]
fn a_scenario_names_its_improvements() {
    let s = with_tracker_line(r#"improvements = ["bearing_fusion", "line_checks"]"#).unwrap();
    assert_eq!(
        s.tracker.improvement_set().unwrap(),
        ImprovementSet::NONE
            .with(Improvement::BearingFusion)
            .with(Improvement::LineChecks)
    );
    let s = with_tracker_line("").unwrap();
    assert_eq!(
        s.tracker.improvement_set().unwrap(),
        ImprovementSet::DEFAULT
    );
    let s = with_tracker_line(r#"method = "paper""#).unwrap();
    assert_eq!(s.tracker.improvement_set().unwrap(), ImprovementSet::NONE);
    let e = with_tracker_line(r#"improvements = ["bearing"]"#).unwrap_err();
    assert!(
        e.contains("'bearing'") && e.contains("bearing_fusion"),
        "{e}"
    );
    let e = with_tracker_line("method = \"paper\"\nimprovements = []").unwrap_err();
    assert!(e.contains("paper"), "{e}");
}

/// The tracker's metrics of a few seeds, bit for bit.
fn fingerprint(scenario: Scenario, seeds: std::ops::Range<u64>) -> Vec<[u64; 3]> {
    let setup = Setup::new(scenario).unwrap();
    seeds
        .map(|seed| {
            let m = run_trial(&setup, seed).unwrap().metrics(&setup);
            [
                m.inspection_initial,
                m.inspection_followup,
                m.survey_efficiency,
            ]
            .map(f64::to_bits)
        })
        .collect()
}

#[test]
#[cfg_attr(miri, ignore)]
fn an_empty_list_flies_the_paper_method() {
    let mut paper = with_tracker_line(r#"method = "paper""#).unwrap();
    let mut none = with_tracker_line("improvements = []").unwrap();
    let mut all = with_tracker_line("").unwrap();
    for s in [&mut paper, &mut none, &mut all] {
        s.lawnmower.enabled = false;
    }
    let paper = fingerprint(paper, 1..4);
    assert_eq!(paper, fingerprint(none, 1..4));
    assert_ne!(paper, fingerprint(all, 1..4));
}

#[test]
#[cfg_attr(miri, ignore)]
fn a_noise_free_start_turns_to_either_side_over_the_seeds() {
    // No navigation error: the vehicle starts exactly on the prior, where neither side is
    // more likely. The first leg's side is drawn per seed, so some runs turn north and
    // some south (a fixed tie-break would send every run the same way).
    let mut s = with_tracker_line("").unwrap();
    s.navigation.position_sigma_m = 0.0;
    s.navigation.heading_bias_deg = 0.0;
    s.lawnmower.enabled = false;
    s.survey.follow_up = false;
    let setup = Setup::new(s).unwrap();
    let sides: Vec<bool> = (1..9)
        .map(|seed| {
            let t = run_trial(&setup, seed).unwrap();
            let path = &t.initial.as_ref().unwrap().trajectory;
            let (start, later) = (path[0].truth.x, path[8].truth.x);
            assert!(
                (later - start).abs() > 0.5,
                "seed {seed}: {start} -> {later}"
            );
            later > start
        })
        .collect();
    assert!(sides.contains(&true) && sides.contains(&false), "{sides:?}");
}

fn cable_survey(args: &[&str]) -> String {
    let out = std::env::temp_dir().join(format!("cable-survey-cli-{}", std::process::id()));
    let output = Command::new(env!("CARGO_BIN_EXE_cable-survey"))
        .args(args)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&out);
    assert!(output.status.success(), "{output:?}");
    String::from_utf8(output.stdout).unwrap()
}

#[test]
#[cfg_attr(miri, ignore)]
fn the_ablation_flies_every_configuration_on_the_same_seeds() {
    let text = cable_survey(&["--ablation", "--runs", "2", "--json"]);
    let rows: serde_json::Value = serde_json::from_str(&text).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 2 + Improvement::ALL.len());
    let names = |row: &serde_json::Value| row["improvements"].as_array().unwrap().len();
    assert_eq!(rows[0]["configuration"], "paper's method");
    assert_eq!(names(&rows[0]), 0);
    assert_eq!(rows[1]["configuration"], "default improvements");
    let default = ImprovementSet::DEFAULT.iter().count();
    assert_eq!(names(&rows[1]), default);
    for (row, i) in rows[2..].iter().zip(Improvement::ALL) {
        let listed = row["improvements"]
            .as_array()
            .unwrap()
            .contains(&i.name().into());
        if ImprovementSet::DEFAULT.contains(i) {
            assert_eq!(row["configuration"], format!("all but {}", i.name()));
            assert_eq!((names(row), listed), (default - 1, false));
        } else {
            assert_eq!(row["configuration"], format!("all and {}", i.name()));
            assert_eq!((names(row), listed), (default + 1, true));
        }
    }
    for row in rows {
        assert_eq!(
            (row["runs"].as_u64(), row["seed"].as_u64()),
            (Some(2), Some(1))
        );
        for key in [
            "inspection_combined",
            "inspection_combined_p10",
            "survey_efficiency_worst",
        ] {
            assert!(
                row[key].as_f64().is_some_and(f64::is_finite),
                "{key}: {row}"
            );
        }
        // The worst run is no better than the tenth percentile, which is no better than the
        // mean.
        let get = |k: &str| row[k].as_f64().unwrap();
        assert!(get("inspection_combined_worst") <= get("inspection_combined_p10"));
        assert!(get("inspection_combined_p10") <= get("inspection_combined"));
    }
}

#[test]
#[cfg_attr(miri, ignore)]
fn the_default_table_compares_the_paper_rules_with_the_improved_rules() {
    let text = cable_survey(&["--runs", "2"]);
    for row in [
        "Paper dive 1",
        "Paper's rules, recall 13.3 %/image",
        "Improved rules, recall 13.3 %/image",
        "Simulated lawnmower",
        "Plots and CSVs of the median run",
    ] {
        assert!(text.contains(row), "{row} missing in\n{text}");
    }
}
