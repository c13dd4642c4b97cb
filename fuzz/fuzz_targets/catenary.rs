//! catenary from outside data: arbitrary cable parameters, envelope limits and steps, and
//! arbitrary along-route distances and segment spacings looked up in the envelope.
//!
//! Asserts: no panic; each constructor accepts exactly what its documentation allows; the
//! profile's nodes are finite, advance in `x` and keep `psi` in `[0, pi/2)` and `T` in
//! `[T0, T_MBL]`; every envelope value is in `[sigma_min, sigma_max]` (finite when
//! `sigma_max` is), non-decreasing in `|d|`, `sigma_max` for NaN; every segment allowance is
//! finite and within `[MIN_ALLOWANCE_FRACTION h, h]`.
#![no_main]

use arbitrary::Arbitrary;
use cable_catenary::{
    CableParams, Envelope, Error, MIN_ALLOWANCE_FRACTION, ProfileIter, SigmaLimits,
};
use fuzz_inputs::Real;
use libfuzzer_sys::fuzz_target;

/// Envelope table capacity: about the paper's cable at a 0.5 m step, so that both a
/// truncated table and a complete profile occur.
const TABLE: usize = 256;
/// Profile nodes checked per input.
const MAX_NODES: usize = 300;

#[derive(Arbitrary, Debug)]
enum ParamsChoice {
    Paper,
    Any([Real; 5]),
}

#[derive(Arbitrary, Debug)]
enum LimitsChoice {
    Paper,
    Any(Real, Real),
}

#[derive(Arbitrary, Debug)]
struct Input {
    params: ParamsChoice,
    limits: LimitsChoice,
    step: Real,
    max_x: Real,
    distances: Vec<Real>,
    spacing: Real,
    sigma_targets: Vec<Real>,
}

fuzz_target!(|input: Input| {
    let Some(params) = params(&input.params) else {
        return;
    };
    let Some(limits) = limits(&input.limits) else {
        return;
    };
    let step = input.step.get();
    profile(params, step, input.max_x.get());

    let envelope = match Envelope::<TABLE>::try_new(params, limits, step) {
        Ok(envelope) => envelope,
        Err(e) => {
            assert!(
                !(step.is_finite() && step > 0.0),
                "valid step {step} refused: {e}"
            );
            return;
        }
    };
    assert!(step.is_finite() && step > 0.0);
    let (lo, hi) = (limits.min_m(), limits.max_m());
    let table = envelope.table();
    assert!(!table.is_empty() && table.len() <= TABLE);
    assert!(
        table.iter().all(|y| y.is_finite()),
        "non-finite table {table:?}"
    );
    assert!(envelope.covered_m().is_finite() && envelope.covered_m() >= 0.0);
    let bound = envelope.interpolation_error_bound_m();
    assert!(bound >= 0.0, "interpolation error bound {bound}");

    let check_sigma = |d: f64| {
        let sigma = envelope.sigma_m(d);
        assert!(
            sigma >= lo && sigma <= hi,
            "sigma({d}) = {sigma} outside [{lo}, {hi}]"
        );
        assert!(sigma.is_finite() || hi.is_infinite());
        sigma
    };
    assert_eq!(check_sigma(f64::NAN).to_bits(), hi.to_bits());
    assert_eq!(check_sigma(f64::INFINITY).to_bits(), hi.to_bits());
    let mut distances: Vec<f64> = input.distances.iter().take(64).map(|d| d.get()).collect();
    distances.extend([0.0, -0.0, step, envelope.covered_m(), f64::MAX]);
    for &d in &distances {
        // The sign of d is ignored.
        assert_eq!(check_sigma(d).to_bits(), check_sigma(-d).to_bits());
    }
    let mut finite: Vec<f64> = distances
        .iter()
        .filter(|d| !d.is_nan())
        .map(|d| d.abs())
        .collect();
    finite.sort_by(f64::total_cmp);
    for w in finite.windows(2) {
        let (a, b) = (envelope.sigma_m(w[0]), envelope.sigma_m(w[1]));
        assert!(
            a <= b,
            "sigma not monotone: sigma({}) = {a} > sigma({}) = {b}",
            w[0],
            w[1]
        );
    }

    let spacing = input.spacing.get();
    let h = if spacing.is_finite() && spacing > 0.0 {
        spacing
    } else {
        1.0
    };
    for &d in &distances {
        let a = envelope.segment_allowance_m(d, spacing);
        assert!(a.is_finite(), "allowance({d}, {spacing}) = {a}");
        assert!(
            a >= MIN_ALLOWANCE_FRACTION * h && a <= h,
            "allowance({d}, {spacing}) = {a}"
        );
    }

    for target in input.sigma_targets.iter().take(16).map(|s| s.get()) {
        if let Some(d) = envelope.distance_to_reach_m(target) {
            assert!(
                d.is_finite() && d >= 0.0,
                "distance_to_reach({target}) = {d}"
            );
            assert!(d <= envelope.covered_m() * (1.0 + 1e-12) + 1e-12);
        }
    }
});

/// Validated parameters, checking that `try_new` refuses exactly what its docs say.
fn params(choice: &ParamsChoice) -> Option<CableParams> {
    let [w, mu_n, mu_a, t0, mbl] = match choice {
        ParamsChoice::Paper => return Some(CableParams::PAPER_TRIAL),
        ParamsChoice::Any(values) => values.map(Real::get),
    };
    let result = CableParams::try_new(w, mu_n, mu_a, t0, mbl);
    let valid = [w, mu_n, t0, mbl].iter().all(|v| v.is_finite() && *v > 0.0)
        && mu_a.is_finite()
        && mu_a >= 0.0
        && t0 < mbl;
    assert_eq!(
        result.is_ok(),
        valid,
        "CableParams::try_new{:?} = {result:?}",
        (w, mu_n, mu_a, t0, mbl)
    );
    if let Ok(p) = result {
        assert_eq!(
            (
                p.wet_weight_n_per_m(),
                p.mu_normal(),
                p.mu_axial(),
                p.lay_tension_n(),
                p.mbl_n()
            ),
            (w, mu_n, mu_a, t0, mbl)
        );
    }
    result.ok()
}

fn limits(choice: &LimitsChoice) -> Option<SigmaLimits> {
    let (min, max) = match choice {
        LimitsChoice::Paper => return Some(SigmaLimits::PAPER_TRIAL),
        LimitsChoice::Any(a, b) => (a.get(), b.get()),
    };
    let result = SigmaLimits::try_new(min, max);
    let valid = min.is_finite() && !max.is_nan() && min >= 0.0 && max >= 0.0 && min <= max;
    assert_eq!(
        result.is_ok(),
        valid,
        "SigmaLimits::try_new({min}, {max}) = {result:?}"
    );
    if let Err(e) = result {
        assert!(matches!(
            e,
            Error::NonFinite(_) | Error::Negative(_) | Error::SigmaMinAboveMax
        ));
    }
    let limits = result.ok()?;
    assert!(limits.clamp_m(f64::NAN) == limits.max_m());
    Some(limits)
}

fn profile(params: CableParams, step: f64, max_x: f64) {
    let Ok(nodes) = ProfileIter::try_new(params, step, max_x) else {
        assert!(!(step.is_finite() && step > 0.0) || max_x.is_nan() || max_x < 0.0);
        return;
    };
    let t0 = params.lay_tension_n();
    let mut previous_x = f64::NEG_INFINITY;
    for node in nodes.take(MAX_NODES) {
        assert!(
            node.x_m.is_finite() && node.y_m.is_finite() && node.arc_length_m.is_finite(),
            "non-finite profile node {node:?}"
        );
        assert!(node.x_m > previous_x, "x does not advance at {node:?}");
        assert!(node.x_m <= max_x + 1e-6 * step + 1e-9 * max_x.abs());
        assert!(node.psi_rad >= 0.0 && node.psi_rad < core::f64::consts::FRAC_PI_2);
        assert!(
            node.tension_n >= t0 && node.tension_n <= params.mbl_n(),
            "tension {node:?}"
        );
        previous_x = node.x_m;
    }
}
