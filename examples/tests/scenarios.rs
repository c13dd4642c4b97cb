//! Scenario files: every shipped one parses, unknown fields and bad values are rejected with
//! a message that names the field.

use cable_survey::scenario::{FIELD_TRIAL_TOML, Scenario, ScenarioError};

const SHIPPED: [(&str, &str); 16] = [
    ("field-trial", include_str!("../scenarios/field-trial.toml")),
    (
        "field-trial-lwp6",
        include_str!("../scenarios/field-trial-lwp6.toml"),
    ),
    (
        "field-trial-gpu",
        include_str!("../scenarios/field-trial-gpu.toml"),
    ),
    (
        "sim-2fp-25fn",
        include_str!("../scenarios/sim-2fp-25fn.toml"),
    ),
    ("cable-100km", include_str!("../scenarios/cable-100km.toml")),
    (
        "cable-100km-dense",
        include_str!("../scenarios/cable-100km-dense.toml"),
    ),
    (
        "cable-1000km-100k-nodes",
        include_str!("../scenarios/cable-1000km-100k-nodes.toml"),
    ),
    (
        "cable-1000km-1m-nodes",
        include_str!("../scenarios/cable-1000km-1m-nodes.toml"),
    ),
    (
        "field-trial-faults",
        include_str!("../scenarios/field-trial-faults.toml"),
    ),
    ("meander", include_str!("../scenarios/meander.toml")),
    (
        "rotated-prior",
        include_str!("../scenarios/rotated-prior.toml"),
    ),
    ("anchor-drag", include_str!("../scenarios/anchor-drag.toml")),
    (
        "field-trial-calibrated",
        include_str!("../scenarios/field-trial-calibrated.toml"),
    ),
    (
        "sim-2fp-25fn-on-cable",
        include_str!("../scenarios/sim-2fp-25fn-on-cable.toml"),
    ),
    (
        "parallel-ridges",
        include_str!("../scenarios/parallel-ridges.toml"),
    ),
    (
        "parallel-ridges-strong",
        include_str!("../scenarios/parallel-ridges-strong.toml"),
    ),
];

/// The scenarios that name route files (relative to their folder): read with
/// `Scenario::from_file`.
const ROUTES: [&str; 8] = [
    "l-route",
    "l-route-straight",
    "dogleg",
    "dogleg-straight",
    "hairpin",
    "hairpin-straight",
    "route-100km",
    "route-100km-straight",
];

#[test]
fn every_route_scenario_loads_from_its_folder_and_builds() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    for name in ROUTES {
        let s = Scenario::from_file(&dir.join(format!("{name}.toml")))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name, name);
        let setup = cable_survey::run::Setup::new(s).unwrap_or_else(|e| panic!("{name}: {e}"));
        // The curved worlds fly in the prior's route frame, their twins in a cable frame.
        let curved = !name.ends_with("-straight");
        assert_eq!(
            matches!(setup.frame, cable_survey::frame::SurveyFrame::Route(_)),
            curved,
            "{name}"
        );
    }
}

#[test]
fn every_shipped_scenario_parses_and_builds() {
    for (name, text) in SHIPPED {
        let s = Scenario::from_toml(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name, name);
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let count = std::fs::read_dir(dir)
        .map(|d| {
            d.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "toml"))
            })
            .count()
        })
        .unwrap_or(0);
    assert_eq!(
        count,
        SHIPPED.len() + ROUTES.len(),
        "a scenario file is not covered by this test"
    );
}

fn shipped(name: &str) -> Scenario {
    let text = SHIPPED
        .iter()
        .find(|(n, _)| *n == name)
        .map_or("", |(_, t)| *t);
    Scenario::from_toml(text).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// `twin` with `base`'s name, description, node count and lawnmower, for comparing the rest.
fn with_base_identity(mut twin: Scenario, base: &Scenario) -> Scenario {
    twin.name.clone_from(&base.name);
    twin.description.clone_from(&base.description);
    twin.prior.nodes = base.prior.nodes;
    twin.lawnmower.enabled = base.lawnmower.enabled;
    twin
}

/// `cable-100km-dense` is `cable-100km` with 1,000,000 route nodes and no lawnmower, nothing
/// else (parsed and validated, not flown: a million nodes is for `--step-times` runs).
#[test]
fn the_dense_100km_route_differs_from_cable_100km_in_nodes_and_lawnmower_only() {
    let base = shipped("cable-100km");
    assert_eq!(base.prior.nodes, 10_001);
    assert!(base.lawnmower.enabled);
    let dense = shipped("cable-100km-dense");
    assert_eq!(dense.prior.nodes, 1_000_000);
    assert!(!dense.lawnmower.enabled);
    assert_eq!(
        format!("{:?}", with_base_identity(dense, &base)),
        format!("{base:?}")
    );
}

/// The 1,000 km routes are `cable-100km` ten times as long: its length, the buried sections',
/// substrate stretches' and trawl scars' distances along the route and the metric points
/// times ten (the sections' and scars' own lengths kept), at 100,001 and 1,000,000 nodes,
/// without the lawnmower; nothing else differs (parsed and validated, not flown).
#[test]
fn the_1000km_routes_are_cable_100km_stretched_ten_times() {
    let base = shipped("cable-100km");
    let mut stretched = base.clone();
    stretched.cable.length_m = base.cable.length_m.map(|l| 10.0 * l);
    for b in &mut stretched.cable.buried {
        let length_m = b.to_m - b.from_m;
        b.from_m *= 10.0;
        b.to_m = b.from_m + length_m;
    }
    for s in &mut stretched.substrate {
        s.along_m = s.along_m.map(|[a, b]| [10.0 * a, 10.0 * b]);
    }
    for f in &mut stretched.feature {
        let x0_m = f.points.first().map_or(0.0, |p| p[0]);
        for p in &mut f.points {
            p[0] += 9.0 * x0_m;
        }
    }
    stretched.metrics.inspection_points *= 10;
    for (name, nodes) in [
        ("cable-1000km-100k-nodes", 100_001),
        ("cable-1000km-1m-nodes", 1_000_000),
    ] {
        let long = shipped(name);
        assert_eq!(long.prior.nodes, nodes, "{name}");
        assert!(!long.lawnmower.enabled, "{name}");
        assert_eq!(
            format!("{:?}", with_base_identity(long, &base)),
            format!("{stretched:?}"),
            "{name}"
        );
    }
}

#[test]
fn the_embedded_default_is_the_field_trial_file() {
    assert_eq!(FIELD_TRIAL_TOML, SHIPPED[0].1);
    let s = Scenario::field_trial().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.tracker.look_ahead_m, 12.0);
    assert_eq!(s.prior.lateral_offset_m, 7.5);
    assert_eq!(s.camera.processing_period_s, 4.5);
    assert!(s.survey.follow_up);
}

fn parse_err(text: &str) -> String {
    match Scenario::from_toml(text) {
        Ok(_) => panic!("accepted a bad scenario"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn unknown_field_is_rejected_with_its_name() {
    let bad = FIELD_TRIAL_TOML.replace(
        "look_ahead_m = 12.0",
        "look_ahead_m = 12.0\nlook_ahaed_m = 6.0",
    );
    let msg = parse_err(&bad);
    assert!(msg.contains("look_ahaed_m"), "{msg}");
    // At the top level too.
    let bad = format!("colour = \"red\"\n{FIELD_TRIAL_TOML}");
    let msg = parse_err(&bad);
    assert!(msg.contains("colour"), "{msg}");
    // In an array of tables.
    let bad = FIELD_TRIAL_TOML.replace(
        "fp_per_image = 0.0121",
        "fp_per_image = 0.0121\nfp_per_imag = 0.1",
    );
    let msg = parse_err(&bad);
    assert!(msg.contains("fp_per_imag"), "{msg}");
}

#[test]
fn missing_and_mistyped_fields_are_named() {
    let bad = FIELD_TRIAL_TOML.replace("surge_m_s = 0.2", "");
    let msg = parse_err(&bad);
    assert!(msg.contains("surge_m_s"), "{msg}");
    let bad = FIELD_TRIAL_TOML.replace("n_obs = 3", "n_obs = \"three\"");
    let msg = parse_err(&bad);
    assert!(msg.contains("n_obs"), "{msg}");
}

#[test]
fn out_of_range_values_are_named() {
    for (from, to, field) in [
        ("surge_m_s = 0.2", "surge_m_s = -0.2", "surge_m_s"),
        ("dt_s = 0.2", "dt_s = 0.0", "dt_s"),
        ("fp_per_image = 0.0078", "fp_per_image = 1.5", "sediment"),
        ("nodes = 100", "nodes = 1", "prior.nodes"),
        ("speed_m_s = 0.03", "speed_m_s = 0.5", "current"),
    ] {
        let bad = FIELD_TRIAL_TOML.replace(from, to);
        assert_ne!(bad, FIELD_TRIAL_TOML, "{from} not in the file");
        let err = Scenario::from_toml(&bad).err();
        assert!(matches!(err, Some(ScenarioError::Invalid(_))), "{from}");
        let msg = err.map(|e| e.to_string()).unwrap_or_default();
        assert!(msg.contains(field), "{msg}");
    }
}

#[test]
fn syntax_error_is_reported_not_panicked() {
    let msg = parse_err("name = \n");
    assert!(msg.contains("parse"), "{msg}");
}

#[test]
fn the_tracker_method_defaults_to_improved_and_names_a_bad_value() {
    use cable_survey::scenario::TrackerMethod;
    let s = Scenario::field_trial().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.tracker.method, TrackerMethod::Improved);
    let paper = FIELD_TRIAL_TOML.replace("n_obs = 3", "n_obs = 3\nmethod = \"paper\"");
    let s = Scenario::from_toml(&paper).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.tracker.method, TrackerMethod::Paper);
    let bad = FIELD_TRIAL_TOML.replace("n_obs = 3", "n_obs = 3\nmethod = \"papper\"");
    let msg = parse_err(&bad);
    assert!(msg.contains("method") || msg.contains("papper"), "{msg}");
}

/// Tracker and cable values are checked by the libraries, once: a bad one gives the
/// library's error, which names the field (the library's name for it).
#[test]
fn tracker_and_cable_values_are_refused_by_the_libraries_naming_the_field() {
    for (from, to, field) in [
        (
            "look_ahead_m = 12.0",
            "look_ahead_m = 0.0",
            "guidance.waypoint_distance_m",
        ),
        (
            "beta_max_deg = 50.0",
            "beta_max_deg = 20.0",
            "guidance.zigzag.beta_min_rad",
        ),
        (
            "beta_max_deg = 50.0",
            "beta_max_deg = 90.0",
            "guidance.zigzag.beta_max_rad",
        ),
        (
            "return_threshold_m = 10.0",
            "return_threshold_m = -1.0",
            "guidance.ret.threshold_m",
        ),
        // The route map needs two observations in a run: one is refused by the route map
        // itself, not by a looser check of the simulator's.
        ("n_obs = 3", "n_obs = 1", "N_obs"),
        ("d_obs_m = 2.0", "d_obs_m = 0.0", "d_obs"),
        (
            "observation_sigma_m = 3.0",
            "observation_sigma_m = -3.0",
            "observation sigma",
        ),
        ("sigma_min_m = 3.0", "sigma_min_m = -3.0", "sigma_min"),
        ("mbl_n = 200000.0", "mbl_n = 0.0", "minimum breaking load"),
        (
            "wet_weight_n_per_m = 12.7",
            "wet_weight_n_per_m = -1.0",
            "wet weight",
        ),
    ] {
        let bad = FIELD_TRIAL_TOML.replace(from, to);
        assert_ne!(bad, FIELD_TRIAL_TOML, "{from} not in the file");
        let err = Scenario::from_toml(&bad).err();
        assert!(matches!(err, Some(ScenarioError::Invalid(_))), "{from}");
        let msg = err.map(|e| e.to_string()).unwrap_or_default();
        assert!(msg.contains(field), "{to}: {msg}");
    }
}
