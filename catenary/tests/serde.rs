//! The `serde` feature: round trips, and a bad file refused with the constructor's error.
#![cfg(feature = "serde")]

use cable_catenary::{CableParams, Error, Parameter, SigmaLimits};

#[test]
fn parameters_and_limits_round_trip() {
    let params = CableParams::try_new(12.7, 1.0, 0.1, 1540.0, 200_000.0).unwrap();
    let text = serde_json::to_string(&params).unwrap();
    assert_eq!(serde_json::from_str::<CableParams>(&text).unwrap(), params);
    let limits = SigmaLimits::try_new(3.0, 14.14).unwrap();
    let text = serde_json::to_string(&limits).unwrap();
    assert_eq!(text, r#"{"min_m":3.0,"max_m":14.14}"#);
    assert_eq!(serde_json::from_str::<SigmaLimits>(&text).unwrap(), limits);
}

#[test]
fn a_bad_file_gives_the_constructors_error() {
    let text = "wet_weight_n_per_m = 12.7\nmu_normal = 1.0\nmu_axial = 0.1\n\
                lay_tension_n = 250000.0\nmbl_n = 200000.0\n";
    let message = toml::from_str::<CableParams>(text).unwrap_err().to_string();
    let expected = CableParams::try_new(12.7, 1.0, 0.1, 250_000.0, 200_000.0)
        .unwrap_err()
        .to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");

    let text = "wet_weight_n_per_m = nan\nmu_normal = 1.0\nmu_axial = 0.1\n\
                lay_tension_n = 1540.0\nmbl_n = 200000.0\n";
    let message = toml::from_str::<CableParams>(text).unwrap_err().to_string();
    let expected = Error::NonFinite(Parameter::WetWeight).to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");

    let swapped = serde_json::from_str::<SigmaLimits>(r#"{"min_m":14.0,"max_m":3.0}"#);
    let message = swapped.unwrap_err().to_string();
    let expected = SigmaLimits::try_new(14.0, 3.0).unwrap_err().to_string();
    assert!(message.contains(&expected), "{message} vs {expected}");
}
