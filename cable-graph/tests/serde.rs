//! The `serde` feature: round trips, and a bad file refused with the library's own error.
#![cfg(feature = "serde")]

use cable_graph::route::{ConfigField, RouteError, RouteMapConfig, RouteMapSettings};
use cable_graph::{Kernel, Solver, SolverConfig};

#[test]
fn route_map_configuration_round_trips_as_its_settings() {
    let config = RouteMapConfig::paper_trial()
        .with_kernel(Kernel::Huber { c: 1.5 })
        .unwrap();
    let text = serde_json::to_string(&config).unwrap();
    assert!(text.contains(r#""kernel":{"Huber":{"c":1.5}}"#), "{text}");
    assert_eq!(
        serde_json::from_str::<RouteMapConfig>(&text).unwrap(),
        config
    );
    assert_eq!(
        serde_json::from_str::<RouteMapSettings>(&text).unwrap(),
        config.settings()
    );
    // The same from TOML, as a mission file would hold it.
    let toml_text = toml::to_string(&config).unwrap();
    assert_eq!(
        toml::from_str::<RouteMapConfig>(&toml_text).unwrap(),
        config
    );
}

#[test]
fn a_bad_route_map_file_names_the_field() {
    let mut settings = RouteMapSettings::paper_trial();
    settings.n_obs = 1;
    let text = serde_json::to_string(&settings).unwrap();
    // The plain settings read back as they are; the configuration refuses them.
    assert_eq!(
        serde_json::from_str::<RouteMapSettings>(&text).unwrap(),
        settings
    );
    let message = serde_json::from_str::<RouteMapConfig>(&text)
        .unwrap_err()
        .to_string();
    let expected = RouteError::InvalidConfig(ConfigField::NObs).to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");
    // A misspelt field is refused rather than defaulted.
    let typo = text.replace("d_obs_m", "d_ob_m");
    assert!(serde_json::from_str::<RouteMapSettings>(&typo).is_err());
}

#[test]
fn solver_round_trips_and_a_bad_one_is_refused() {
    let solver = Solver::try_new(SolverConfig {
        max_iterations: 7,
        ..SolverConfig::default()
    })
    .unwrap();
    let text = serde_json::to_string(&solver).unwrap();
    assert_eq!(serde_json::from_str::<Solver>(&text).unwrap(), solver);
    let bad = text.replace(r#""max_iterations":7"#, r#""max_iterations":0"#);
    let message = serde_json::from_str::<Solver>(&bad)
        .unwrap_err()
        .to_string();
    let expected = Solver::try_new(SolverConfig {
        max_iterations: 0,
        ..SolverConfig::default()
    })
    .unwrap_err()
    .to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");
}
