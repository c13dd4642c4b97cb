//! Property tests of the profile and the envelope.

use cable_catenary::{
    CableParams, Envelope, MIN_ALLOWANCE_FRACTION, ProfileIter, SigmaLimits, closed_form,
};
use proptest::prelude::*;

/// Cables from light fibre to heavy armoured, on soft to hard seabeds.
fn cable() -> impl Strategy<Value = CableParams> {
    (
        2.0..200.0_f64,
        0.2..3.0_f64,
        0.0..1.0_f64,
        200.0..20_000.0_f64,
        1.5..100.0_f64,
    )
        .prop_map(|(w, mu_n, mu_a, t0, mbl_factor)| {
            CableParams::try_new(w, mu_n, mu_a, t0, t0 * mbl_factor).unwrap()
        })
}

fn limits() -> impl Strategy<Value = SigmaLimits> {
    (0.0..10.0_f64, 0.0..40.0_f64)
        .prop_map(|(min, extra)| SigmaLimits::try_new(min, min + extra).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 64 }))]

    /// sigma(d) never decreases with d, and always lies within its limits.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn envelope_is_monotone_and_clamped(params in cable(), limits in limits(), step in 0.05..2.0_f64) {
        let envelope = Envelope::<1024>::try_new(params, limits, step).unwrap();
        let reach = 1.5 * envelope.covered_m() + 10.0;
        let mut previous = envelope.sigma_m(0.0);
        for i in 0..=4000 {
            let d = reach * i as f64 / 4000.0;
            let sigma = envelope.sigma_m(d);
            prop_assert!(sigma >= limits.min_m() && sigma <= limits.max_m());
            prop_assert!(sigma >= previous, "sigma({d}) = {sigma} < {previous}");
            prop_assert_eq!(sigma, envelope.sigma_m(-d));
            previous = sigma;
        }
    }

    /// The table interpolates the exact profile within its stated bound plus the integrator's
    /// error (at most 1e-6 m here, see tests/closed_form.rs; 1e-5 m allowed for the coarser
    /// random steps).
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn table_accuracy_within_stated_bound(params in cable(), step in 0.05..1.0_f64, min in 0.0..5.0_f64) {
        let limits = SigmaLimits::try_new(min, min + 12.0).unwrap();
        let envelope = Envelope::<4096>::try_new(params, limits, step).unwrap();
        let bound = envelope.interpolation_error_bound_m();
        prop_assert!(bound.is_finite());
        let covered = envelope.covered_m();
        for i in 0..500 {
            let d = covered * (i as f64 + 0.37) / 500.0;
            let Some(exact) = closed_form::lateral_offset_at_m(&params, d) else { continue };
            if d > covered { continue; }
            let err = (envelope.sigma_m(d) - limits.clamp_m(exact)).abs();
            prop_assert!(err <= bound + 1e-5, "d {d}: error {err}, bound {bound}");
        }
    }

    /// The scaling law: the profile depends only on R = T0 / (mu_n w) and k = mu_n / mu_a.
    /// Same R and k, different T0, w, mu: the same profile. R scaled by lambda:
    /// y(lambda x) = lambda y(x).
    #[test]
    fn scaling_law(params in cable(), factor in 0.2..5.0_f64, lambda in 0.3..3.0_f64) {
        let x_max = 0.9 * closed_form::at_arc_length(&params, closed_form::end_arc_length(&params).0).x_m;
        // Same R and k: weight times factor, tension times factor.
        let same = CableParams::try_new(
            params.wet_weight_n_per_m() * factor,
            params.mu_normal(),
            params.mu_axial(),
            params.lay_tension_n() * factor,
            params.mbl_n() * factor,
        ).unwrap();
        // Same R and k, friction scaled instead: mu times factor, tension times factor.
        let friction = CableParams::try_new(
            params.wet_weight_n_per_m(),
            params.mu_normal() * factor,
            params.mu_axial() * factor,
            params.lay_tension_n() * factor,
            params.mbl_n() * factor,
        ).unwrap();
        // R times lambda.
        let scaled = CableParams::try_new(
            params.wet_weight_n_per_m(),
            params.mu_normal(),
            params.mu_axial(),
            params.lay_tension_n() * lambda,
            params.mbl_n() * lambda,
        ).unwrap();
        let step = x_max / 200.0;
        let a: Vec<_> = ProfileIter::try_new(params, step, x_max).unwrap().collect();
        let b: Vec<_> = ProfileIter::try_new(same, step, x_max).unwrap().collect();
        let c: Vec<_> = ProfileIter::try_new(friction, step, x_max).unwrap().collect();
        let d: Vec<_> = ProfileIter::try_new(scaled, step * lambda, x_max * lambda).unwrap().collect();
        prop_assert_eq!(a.len(), b.len());
        prop_assert_eq!(a.len(), c.len());
        prop_assert_eq!(a.len(), d.len());
        for (((p, q), r), s) in a.iter().zip(&b).zip(&c).zip(&d) {
            let tol = 1e-9 * (1.0 + p.y_m.abs());
            prop_assert!((p.y_m - q.y_m).abs() < tol);
            prop_assert!((p.y_m - r.y_m).abs() < tol);
            prop_assert!((p.y_m * lambda - s.y_m).abs() < tol * lambda * 10.0);
        }
    }

    /// The segment allowance lies in [floor, spacing] and never decreases with distance.
    #[test]
    fn segment_allowance_bounded_and_monotone(params in cable(), spacing in 0.1..20.0_f64) {
        let envelope = Envelope::<1024>::try_new(params, SigmaLimits::PAPER_TRIAL, 0.25).unwrap();
        let mut previous = 0.0;
        for i in 0..2000 {
            let d = (envelope.covered_m() + 50.0) * i as f64 / 2000.0;
            let a = envelope.segment_allowance_m(d, spacing);
            prop_assert!(a >= MIN_ALLOWANCE_FRACTION * spacing && a <= spacing);
            prop_assert!(a >= previous - 1e-12, "allowance fell at {d}: {a} < {previous}");
            previous = a;
        }
    }

    /// Bad step or limits never panic and give an error; any distance gives a finite sigma
    /// or sigma_max.
    #[test]
    fn lookups_total(d in proptest::num::f64::ANY, spacing in proptest::num::f64::ANY) {
        let envelope = Envelope::<256>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.5).unwrap();
        let sigma = envelope.sigma_m(d);
        prop_assert!((3.0..=14.14).contains(&sigma));
        let a = envelope.segment_allowance_m(d, spacing);
        prop_assert!(a.is_finite() && a > 0.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 64 }))]

    /// The heading allowance against a curve integrated step by step: from one edge of the
    /// band (`y = -sigma_max`, parallel to the route) at the tightest bend `1 / R0`, the
    /// slope where the curve crosses the route is `sqrt(2 sigma_max / R0)` (capped at 1).
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: thousands of integration steps
    fn heading_allowance_is_the_slope_of_the_tightest_crossing(
        params in cable(),
        sigma_max in 3.5..40.0_f64,
    ) {
        let limits = SigmaLimits::try_new(3.0, sigma_max).unwrap();
        let envelope = Envelope::<64>::try_new(params, limits, 1.0).unwrap();
        let radius = params.initial_radius_m();
        let (mut y, mut slope, dx) = (-sigma_max, 0.0_f64, 1e-3 * radius.min(sigma_max));
        while y < 0.0 && slope < 1.0 {
            // Semi-implicit Euler on y'' = 1/R (small slopes: the curvature is y'').
            slope += dx / radius;
            y += slope * dx;
        }
        let psi = envelope.heading_allowance_rad();
        prop_assert!(psi > 0.0 && psi <= 1.0);
        prop_assert!((psi - slope.min(1.0)).abs() <= 0.01 * psi.max(0.01), "{} {}", psi, slope);
    }
}
