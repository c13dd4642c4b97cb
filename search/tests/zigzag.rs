//! Zig-zag search: beta(sigma), leg geometry against closed forms on straight corridors,
//! invariants on random curved corridors, and edge cases.

use cable_catenary::SigmaLimits;
use cable_detect_tiles::SurveyDirection;
use cable_frame::CablePoint;
use cable_search::{
    Corridor, Error, LegEnd, SampledCorridor, Side, UniformCorridor, ZigZag, ZigZagConfig,
};
use proptest::prelude::*;

const PAPER: SigmaLimits = SigmaLimits::PAPER_TRIAL;

fn deg(d: f64) -> f64 {
    d.to_radians()
}

#[test]
fn beta_scales_linearly_between_the_limits() {
    let c = ZigZagConfig::paper_trial();
    assert!((c.beta_rad(3.0, PAPER) - deg(30.0)).abs() < 1e-15);
    assert!((c.beta_rad(14.14, PAPER) - deg(50.0)).abs() < 1e-15);
    // Half way in sigma is half way in beta.
    assert!((c.beta_rad(0.5 * (3.0 + 14.14), PAPER) - deg(40.0)).abs() < 1e-12);
    // Clamped outside the limits.
    assert_eq!(c.beta_rad(0.0, PAPER), c.beta_min_rad());
    assert_eq!(c.beta_rad(100.0, PAPER), c.beta_max_rad());
    assert_eq!(c.beta_rad(f64::INFINITY, PAPER), c.beta_max_rad());
    assert_eq!(c.beta_rad(f64::NAN, PAPER), c.beta_min_rad());
}

#[test]
fn equal_sigma_limits_give_beta_min() {
    let limits = SigmaLimits::try_new(5.0, 5.0).unwrap();
    let c = ZigZagConfig::try_new(deg(20.0), deg(60.0)).unwrap();
    for s in [0.0, 5.0, 10.0] {
        assert_eq!(c.beta_rad(s, limits), deg(20.0));
    }
    let unbounded = SigmaLimits::try_new(5.0, f64::INFINITY).unwrap();
    let c = ZigZagConfig::try_new(deg(20.0), deg(60.0)).unwrap();
    assert_eq!(c.beta_rad(1e6, unbounded), deg(20.0));
}

#[test]
fn invalid_angles_are_rejected() {
    assert_eq!(
        ZigZagConfig::try_new(deg(50.0), deg(30.0)),
        Err(Error::AngleOrder)
    );
    assert_eq!(
        ZigZagConfig::try_new(0.0, deg(30.0)),
        Err(Error::InvalidAngle)
    );
    assert_eq!(
        ZigZagConfig::try_new(-0.1, deg(30.0)),
        Err(Error::InvalidAngle)
    );
    assert_eq!(
        ZigZagConfig::try_new(deg(30.0), deg(90.0)),
        Err(Error::InvalidAngle)
    );
    assert_eq!(
        ZigZagConfig::try_new(deg(30.0), 2.0),
        Err(Error::InvalidAngle)
    );
    assert_eq!(
        ZigZagConfig::try_new(f64::NAN, deg(30.0)),
        Err(Error::NonFinite)
    );
    assert_eq!(
        ZigZagConfig::try_new(deg(30.0), f64::INFINITY),
        Err(Error::NonFinite)
    );
    assert!(ZigZagConfig::try_new(deg(40.0), deg(40.0)).is_ok());
}

#[test]
fn straight_corridor_legs_match_the_closed_form() {
    // sigma = 8 m everywhere: beta(8) from the paper's line, advance per full leg
    // 2 sigma / tan(beta), first leg from the centre sigma / tan(beta).
    let sigma = 8.0;
    let corridor = UniformCorridor::try_new(0.0, 1000.0, 2.0, sigma).unwrap();
    let config = ZigZagConfig::paper_trial();
    let beta = deg(30.0) + deg(20.0) * (sigma - 3.0) / (14.14 - 3.0);
    let mut zz = ZigZag::new(config);
    let mut vehicle = CablePoint::new(10.0, 2.0);
    let first = zz
        .next_leg(&corridor, PAPER, vehicle, SurveyDirection::Increasing)
        .unwrap();
    assert_eq!(first.side, Side::Positive);
    assert!((first.beta_rad - beta).abs() < 1e-15);
    assert!((first.heading_rad() - beta).abs() < 1e-12);
    assert!((first.end.along_m - 10.0 - sigma / beta.tan()).abs() < 1e-6);
    assert!((first.end.normal_m - (2.0 + sigma)).abs() < 1e-6);
    assert_eq!(first.end_kind, LegEnd::Edge);
    vehicle = first.end;
    for k in 0..6 {
        let leg = zz
            .next_leg(&corridor, PAPER, vehicle, SurveyDirection::Increasing)
            .unwrap();
        let expected_side = if k % 2 == 0 {
            Side::Negative
        } else {
            Side::Positive
        };
        assert_eq!(leg.side, expected_side);
        assert!((leg.heading_rad().abs() - beta).abs() < 1e-12);
        let advance = leg.end.along_m - leg.start.along_m;
        assert!(
            (advance - 2.0 * sigma / beta.tan()).abs() < 1e-6,
            "advance {advance}"
        );
        assert!((leg.length_m() - 2.0 * sigma / beta.sin()).abs() < 1e-6);
        vehicle = leg.end;
    }
}

#[test]
fn decreasing_survey_runs_towards_lower_x() {
    let corridor = UniformCorridor::try_new(-50.0, 50.0, 0.0, 3.0).unwrap();
    let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    let mut vehicle = CablePoint::new(50.0, 1.0);
    let mut legs = 0;
    loop {
        match zz.next_leg(&corridor, PAPER, vehicle, SurveyDirection::Decreasing) {
            Ok(leg) => {
                assert!(leg.end.along_m < leg.start.along_m);
                // Angle to the -x_c direction is beta.
                let angle = (leg.end.normal_m - leg.start.normal_m)
                    .abs()
                    .atan2(leg.start.along_m - leg.end.along_m);
                assert!((angle - deg(30.0)).abs() < 1e-12);
                vehicle = leg.end;
                legs += 1;
                if leg.end_kind == LegEnd::SurveyEnd {
                    assert_eq!(leg.end.along_m, -50.0);
                }
            }
            Err(e) => {
                assert_eq!(e, Error::CorridorEnd);
                break;
            }
        }
        assert!(legs < 100);
    }
    // 100 m at 6 / tan(30 deg) = 10.39 m per full leg: 10 legs incl. a short first one.
    assert_eq!(legs, 10);
}

#[test]
fn a_start_outside_heads_back_in() {
    let corridor = UniformCorridor::try_new(0.0, 500.0, 0.0, 5.0).unwrap();
    let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    // A fresh planner 4 m outside on the + side must head to "-".
    let leg = zz
        .next_leg(
            &corridor,
            PAPER,
            CablePoint::new(10.0, 9.0),
            SurveyDirection::Increasing,
        )
        .unwrap();
    assert_eq!(leg.side, Side::Negative);
    assert_eq!(leg.end_kind, LegEnd::Edge);
    assert!(
        (leg.end.normal_m + 5.0).abs() < 1e-6,
        "ends on the far edge"
    );
    // Outside on the - side while alternation says "-": heads "+" regardless.
    let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    let first = zz
        .next_leg(
            &corridor,
            PAPER,
            CablePoint::new(0.0, 0.0),
            SurveyDirection::Increasing,
        )
        .unwrap();
    assert_eq!(first.side, Side::Positive);
    assert_eq!(zz.next_side(), Some(Side::Negative));
    let leg = zz.next_leg(
        &corridor,
        PAPER,
        CablePoint::new(100.0, -7.0),
        SurveyDirection::Increasing,
    );
    let leg = leg.unwrap();
    assert_eq!(leg.side, Side::Positive);
    assert!((leg.end.normal_m - 5.0).abs() < 1e-6);
    assert!(leg.end.normal_m.abs() <= 5.0);
}

#[test]
fn a_start_that_cannot_reenter_is_clamped_inside() {
    // 40 m outside with only 10 m of corridor left: the ray cannot get back in.
    let corridor = UniformCorridor::try_new(0.0, 100.0, 0.0, 5.0).unwrap();
    let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    let leg = zz
        .next_leg(
            &corridor,
            PAPER,
            CablePoint::new(90.0, 45.0),
            SurveyDirection::Increasing,
        )
        .unwrap();
    assert_eq!(leg.end_kind, LegEnd::Clamped);
    assert!(leg.end.normal_m.abs() <= 5.0);
    assert!(leg.end.along_m <= 100.0 && leg.end.along_m > 90.0);
}

#[test]
fn a_vehicle_on_the_target_edge_sweeps_the_other_way() {
    let corridor = UniformCorridor::try_new(0.0, 500.0, 0.0, 5.0).unwrap();
    let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    let first = zz
        .next_leg(
            &corridor,
            PAPER,
            CablePoint::new(0.0, 0.0),
            SurveyDirection::Increasing,
        )
        .unwrap();
    assert_eq!(first.side, Side::Positive);
    // The next leg would head "-"; put the vehicle on the "-" edge instead.
    let leg = zz
        .next_leg(
            &corridor,
            PAPER,
            CablePoint::new(20.0, -5.0),
            SurveyDirection::Increasing,
        )
        .unwrap();
    assert_eq!(leg.side, Side::Positive);
    assert!(leg.end.along_m - 20.0 > 1.0);
}

#[test]
fn zero_width_corridor_gives_short_inside_legs() {
    let corridor = UniformCorridor::try_new(0.0, 10.0, 0.0, 0.0).unwrap();
    let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    let leg = zz
        .next_leg(
            &corridor,
            PAPER,
            CablePoint::new(1.0, 0.0),
            SurveyDirection::Increasing,
        )
        .unwrap();
    assert!(leg.end.normal_m.abs() <= 0.0 + 1e-300);
    assert!(leg.end.along_m >= 1.0);
}

struct Broken {
    centre: f64,
    half: f64,
    range: (f64, f64),
}

impl Corridor for Broken {
    fn centre_m(&self, _: f64) -> Option<f64> {
        Some(self.centre)
    }
    fn half_width_m(&self, _: f64) -> f64 {
        self.half
    }
    fn along_range(&self) -> (f64, f64) {
        self.range
    }
}

#[test]
fn errors_leave_the_planner_unchanged() {
    let corridor = UniformCorridor::try_new(0.0, 100.0, 0.0, 5.0).unwrap();
    let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    zz.next_leg(
        &corridor,
        PAPER,
        CablePoint::new(0.0, 0.0),
        SurveyDirection::Increasing,
    )
    .unwrap();
    let before = zz;
    let inc = SurveyDirection::Increasing;
    assert_eq!(
        zz.next_leg(&corridor, PAPER, CablePoint::new(f64::NAN, 0.0), inc),
        Err(Error::NonFinite)
    );
    assert_eq!(
        zz.next_leg(&corridor, PAPER, CablePoint::new(0.0, f64::INFINITY), inc),
        Err(Error::NonFinite)
    );
    assert_eq!(
        zz.next_leg(&corridor, PAPER, CablePoint::new(-1.0, 0.0), inc),
        Err(Error::OutsideCorridor)
    );
    assert_eq!(
        zz.next_leg(&corridor, PAPER, CablePoint::new(101.0, 0.0), inc),
        Err(Error::OutsideCorridor)
    );
    assert_eq!(
        zz.next_leg(&corridor, PAPER, CablePoint::new(100.0, 0.0), inc),
        Err(Error::CorridorEnd)
    );
    assert_eq!(
        zz.next_leg(
            &corridor,
            PAPER,
            CablePoint::new(0.0, 0.0),
            SurveyDirection::Decreasing
        ),
        Err(Error::CorridorEnd)
    );
    for broken in [
        Broken {
            centre: f64::NAN,
            half: 1.0,
            range: (0.0, 10.0),
        },
        Broken {
            centre: 0.0,
            half: -1.0,
            range: (0.0, 10.0),
        },
        Broken {
            centre: 0.0,
            half: f64::NAN,
            range: (0.0, 10.0),
        },
        Broken {
            centre: 0.0,
            half: 1.0,
            range: (10.0, 10.0),
        },
        Broken {
            centre: 0.0,
            half: 1.0,
            range: (0.0, f64::NAN),
        },
    ] {
        assert_eq!(
            zz.next_leg(&broken, PAPER, CablePoint::new(5.0, 0.0), inc),
            Err(Error::InvalidCorridor)
        );
    }
    assert_eq!(zz, before);
}

#[test]
fn sampled_corridor_validation() {
    let a = CablePoint::new(0.0, 0.0);
    let b = CablePoint::new(1.0, 0.0);
    assert_eq!(
        SampledCorridor::try_new(&[a], &[1.0]),
        Err(Error::InvalidCorridor)
    );
    assert_eq!(
        SampledCorridor::try_new(&[], &[]),
        Err(Error::InvalidCorridor)
    );
    assert_eq!(
        SampledCorridor::try_new(&[a, b], &[1.0]),
        Err(Error::InvalidCorridor)
    );
    assert_eq!(
        SampledCorridor::try_new(&[b, a], &[1.0, 1.0]),
        Err(Error::InvalidCorridor)
    );
    assert_eq!(
        SampledCorridor::try_new(&[a, a], &[1.0, 1.0]),
        Err(Error::InvalidCorridor)
    );
    assert_eq!(
        SampledCorridor::try_new(&[a, b], &[1.0, -1.0]),
        Err(Error::InvalidCorridor)
    );
    assert_eq!(
        SampledCorridor::try_new(&[a, b], &[1.0, f64::NAN]),
        Err(Error::NonFinite)
    );
    assert_eq!(
        SampledCorridor::try_new(&[a, CablePoint::new(f64::INFINITY, 0.0)], &[1.0, 1.0]),
        Err(Error::NonFinite)
    );
    let (pts, widths) = ([a, b], [1.0, 3.0]);
    let c = SampledCorridor::try_new(&pts, &widths).unwrap();
    assert_eq!(c.centre_m(-0.1), None);
    assert_eq!(c.centre_m(f64::NAN), None);
    assert_eq!(c.centre_m(1.0), Some(0.0));
    assert_eq!(c.half_width_m(-5.0), 1.0);
    assert_eq!(c.half_width_m(5.0), 3.0);
    assert_eq!(c.half_width_m(0.25), 1.5);
    assert_eq!(
        UniformCorridor::try_new(1.0, 1.0, 0.0, 1.0),
        Err(Error::InvalidCorridor)
    );
    assert_eq!(
        UniformCorridor::try_new(0.0, 1.0, 0.0, -1.0),
        Err(Error::InvalidCorridor)
    );
    assert_eq!(
        UniformCorridor::try_new(0.0, 1.0, f64::NAN, 1.0),
        Err(Error::NonFinite)
    );
}

/// A random curved corridor: a centre line and a half width, each a random walk with
/// bounded slope (route slope below tan(beta_min) / 2 so that a leg always climbs towards
/// its edge relative to the route, as on any real route where `beta >= 30 deg`).
fn corridor_data() -> impl Strategy<Value = (Vec<CablePoint>, Vec<f64>)> {
    (
        2usize..60,
        1.0f64..5.0,
        prop::collection::vec((-0.25f64..0.25, -0.3f64..0.3), 60),
        3.0f64..14.14,
        -20.0f64..20.0,
    )
        .prop_map(|(n, spacing, steps, sigma0, y0)| {
            let mut nodes = Vec::with_capacity(n);
            let mut sigma = Vec::with_capacity(n);
            let (mut y, mut s) = (y0, sigma0);
            for (i, (dy, ds)) in steps.iter().take(n).enumerate() {
                nodes.push(CablePoint::new(i as f64 * spacing - 30.0, y));
                sigma.push(s);
                y += dy * spacing;
                s = (s + ds * spacing).clamp(3.0, 14.14);
            }
            (nodes, sigma)
        })
}

proptest! {
    #[test]
    fn beta_is_monotone_in_sigma(
        lo in 0.0f64..10.0,
        width in 0.0f64..20.0,
        b0 in 0.01f64..1.5,
        db in 0.0f64..1.5,
        s1 in -5.0f64..40.0,
        s2 in -5.0f64..40.0,
    ) {
        let b1 = (b0 + db).min(1.56);
        let limits = SigmaLimits::try_new(lo, lo + width).unwrap();
        let c = ZigZagConfig::try_new(b0, b1).unwrap();
        let (a, b) = if s1 <= s2 { (s1, s2) } else { (s2, s1) };
        prop_assert!(c.beta_rad(a, limits) <= c.beta_rad(b, limits));
        prop_assert!(c.beta_rad(a, limits) >= b0 && c.beta_rad(b, limits) <= b1);
    }

    /// Constant sigma (any centre slope): every leg leaves at exactly beta(sigma) to x_c.
    #[test]
    fn constant_sigma_leg_angle_is_beta(
        sigma in 3.0f64..14.14,
        slope in -0.2f64..0.2,
        x0 in -20.0f64..20.0,
        frac in -1.0f64..1.0,
        up in any::<bool>(),
    ) {
        let nodes = [CablePoint::new(-30.0, -30.0 * slope), CablePoint::new(300.0, 300.0 * slope)];
        let widths = [sigma, sigma];
        let corridor = SampledCorridor::try_new(&nodes, &widths).unwrap();
        let direction = if up { SurveyDirection::Increasing } else { SurveyDirection::Decreasing };
        let centre = corridor.centre_m(x0).unwrap();
        let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
        let leg = zz.next_leg(&corridor, PAPER, CablePoint::new(x0, centre + frac * sigma), direction).unwrap();
        let beta = ZigZagConfig::paper_trial().beta_rad(sigma, PAPER);
        let angle = (leg.end.normal_m - leg.start.normal_m)
            .abs()
            .atan2((leg.end.along_m - leg.start.along_m).abs());
        prop_assert!((angle - beta).abs() < 1e-12, "angle {} beta {}", angle, beta);
    }

    /// On random curved corridors, a chain of legs (each starting where the last ended):
    /// every waypoint inside the envelope, sides alternate, each leg advances in the
    /// survey direction, edge legs end on their side's edge, and the chain reaches the
    /// end of the corridor.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn leg_chains_keep_the_invariants(
        (nodes, sigma) in corridor_data(),
        frac in -1.0f64..1.0,
        up in any::<bool>(),
    ) {
        let corridor = SampledCorridor::try_new(&nodes, &sigma).unwrap();
        let (first, last) = corridor.along_range();
        let direction = if up { SurveyDirection::Increasing } else { SurveyDirection::Decreasing };
        let x0 = if up { first } else { last };
        let c0 = corridor.centre_m(x0).unwrap();
        let mut vehicle = CablePoint::new(x0, c0 + frac * corridor.half_width_m(x0));
        let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
        let mut previous_side: Option<Side> = None;
        let mut reached_end = false;
        for _ in 0..500 {
            let leg = match zz.next_leg(&corridor, PAPER, vehicle, direction) {
                Ok(leg) => leg,
                Err(e) => {
                    prop_assert_eq!(e, Error::CorridorEnd);
                    reached_end = true;
                    break;
                }
            };
            let x = leg.end.along_m;
            let c = corridor.centre_m(x).unwrap();
            let s = corridor.half_width_m(x);
            prop_assert!((leg.end.normal_m - c).abs() <= s, "outside: {:?}", leg);
            prop_assert!(direction.sign() * (x - leg.start.along_m) > 0.0);
            if let Some(p) = previous_side {
                prop_assert_eq!(leg.side, p.opposite());
            }
            if leg.end_kind == LegEnd::Edge {
                prop_assert!(leg.side.sign() * (leg.end.normal_m - c) > s - 1e-6);
            }
            prop_assert!(leg.end_kind != LegEnd::MarchLimit && leg.end_kind != LegEnd::Clamped);
            previous_side = Some(leg.side);
            vehicle = leg.end;
        }
        prop_assert!(reached_end);
    }
}

/// f64 precision contract for the planner: the same corridor shifted 100 km along x_c
/// gives the same legs to well below a millimetre.
#[test]
fn legs_are_translation_invariant_at_100_km() {
    let plan = |x0: f64| {
        let corridor = UniformCorridor::try_new(x0, x0 + 200.0, 1.0, 6.0).unwrap();
        let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
        let mut v = CablePoint::new(x0 + 3.0, 0.0);
        let mut ends = Vec::new();
        while let Ok(leg) = zz.next_leg(&corridor, PAPER, v, SurveyDirection::Increasing) {
            ends.push(CablePoint::new(leg.end.along_m - x0, leg.end.normal_m));
            v = leg.end;
        }
        ends
    };
    let near = plan(0.0);
    let far = plan(100_000.0);
    assert_eq!(near.len(), far.len());
    for (a, b) in near.iter().zip(&far) {
        assert!((a.along_m - b.along_m).abs() < 1e-6);
        assert!((a.normal_m - b.normal_m).abs() < 1e-6);
    }
}

#[test]
fn fixed_angle_legs_match_the_closed_form_and_share_the_sides() {
    // sigma = 14 m: a steep leg from the centre advances sigma / tan(beta); the next one,
    // planned by `next_leg`, takes the other side at beta(sigma).
    let sigma = 14.0;
    let corridor = UniformCorridor::try_new(0.0, 1000.0, 0.0, sigma).unwrap();
    let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    let steep = deg(85.0);
    let inc = SurveyDirection::Increasing;
    let first = zz
        .next_leg_at_angle(&corridor, CablePoint::new(0.0, 0.0), inc, steep)
        .unwrap();
    assert_eq!(first.side, Side::Positive);
    assert!((first.beta_rad - steep).abs() < 1e-15);
    assert!((first.heading_rad() - steep).abs() < 1e-12);
    assert!((first.end.along_m - sigma / steep.tan()).abs() < 1e-6);
    assert!(first.end.normal_m <= sigma && first.end.normal_m > sigma - 1e-6);
    let across = zz
        .next_leg_at_angle(&corridor, first.end, inc, steep)
        .unwrap();
    assert_eq!(across.side, Side::Negative);
    assert!((across.end.along_m - first.end.along_m - 2.0 * sigma / steep.tan()).abs() < 1e-6);
    let normal = zz.next_leg(&corridor, PAPER, across.end, inc).unwrap();
    assert_eq!(normal.side, Side::Positive);
    let beta = ZigZagConfig::paper_trial().beta_rad(sigma, PAPER);
    assert!((normal.heading_rad() - beta).abs() < 1e-12);
}

#[test]
fn fixed_angles_outside_the_open_quarter_turn_are_refused_and_change_nothing() {
    let corridor = UniformCorridor::try_new(0.0, 100.0, 0.0, 5.0).unwrap();
    let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    let inc = SurveyDirection::Increasing;
    zz.next_leg(&corridor, PAPER, CablePoint::new(0.0, 0.0), inc)
        .unwrap();
    let before = zz;
    for bad in [
        0.0,
        -0.1,
        core::f64::consts::FRAC_PI_2,
        2.0,
        f64::NAN,
        f64::INFINITY,
    ] {
        assert_eq!(
            zz.next_leg_at_angle(&corridor, CablePoint::new(10.0, 0.0), inc, bad),
            Err(Error::InvalidAngle),
            "beta {bad}"
        );
        assert_eq!(zz, before);
    }
}

proptest! {
    /// On random curved corridors, a fixed-angle leg ends inside the envelope, advances in
    /// the survey direction, and leaves at exactly the given angle where sigma is constant.
    #[test]
    fn fixed_angle_legs_end_inside(
        (nodes, sigma) in corridor_data(),
        frac in -1.0f64..1.0,
        beta_deg in 1.0f64..89.9,
        up in any::<bool>(),
    ) {
        let corridor = SampledCorridor::try_new(&nodes, &sigma).unwrap();
        let (first, last) = corridor.along_range();
        let direction = if up { SurveyDirection::Increasing } else { SurveyDirection::Decreasing };
        let x0 = if up { first + 0.25 * (last - first) } else { last - 0.25 * (last - first) };
        let centre = corridor.centre_m(x0).unwrap();
        let half = corridor.half_width_m(x0);
        let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
        let leg = zz
            .next_leg_at_angle(&corridor, CablePoint::new(x0, centre + frac * half), direction, deg(beta_deg))
            .unwrap();
        let end_centre = corridor.centre_m(leg.end.along_m).unwrap();
        prop_assert!((leg.end.normal_m - end_centre).abs() <= corridor.half_width_m(leg.end.along_m));
        prop_assert!(direction.sign() * (leg.end.along_m - leg.start.along_m) > 0.0);
        prop_assert_eq!(leg.beta_rad, deg(beta_deg));
    }
}

#[test]
fn from_exactly_on_the_route_the_first_leg_takes_the_tie_side() {
    let corridor = UniformCorridor::try_new(0.0, 120.0, 0.0, 3.0).unwrap();
    let on_route = CablePoint::new(0.0, 0.0);
    for tie in [Side::Positive, Side::Negative] {
        let config = ZigZagConfig::paper_trial().with_tie_side(tie);
        assert_eq!(config.tie_side(), tie);
        let mut zz = ZigZag::new(config);
        let leg = zz
            .next_leg(&corridor, PAPER, on_route, SurveyDirection::Increasing)
            .unwrap();
        assert_eq!(leg.side, tie);
        assert!(tie.sign() * leg.end.normal_m > 2.9, "{leg:?}");
        // Then the sides alternate as usual.
        let next = zz
            .next_leg(&corridor, PAPER, leg.end, SurveyDirection::Increasing)
            .unwrap();
        assert_eq!(next.side, tie.opposite());
        // Off the route by any amount, the first leg crosses it whatever the tie side.
        for offset in [1e-9, -1e-9, 1.0, -1.0] {
            let mut zz = ZigZag::new(config);
            let leg = zz
                .next_leg(
                    &corridor,
                    PAPER,
                    CablePoint::new(0.0, offset),
                    SurveyDirection::Increasing,
                )
                .unwrap();
            let crossing = if offset > 0.0 {
                Side::Negative
            } else {
                Side::Positive
            };
            assert_eq!(leg.side, crossing, "offset {offset}");
        }
    }
    // Unset, the tie side is the positive one (the earlier fixed rule).
    assert_eq!(ZigZagConfig::paper_trial().tie_side(), Side::Positive);
}

/// A corridor that counts the points it is asked about.
struct Counting {
    inner: UniformCorridor,
    samples: core::cell::Cell<usize>,
}

impl Corridor for Counting {
    fn centre_m(&self, along_m: f64) -> Option<f64> {
        self.samples.set(self.samples.get() + 1);
        self.inner.centre_m(along_m)
    }
    fn half_width_m(&self, along_m: f64) -> f64 {
        self.inner.half_width_m(along_m)
    }
    fn along_range(&self) -> (f64, f64) {
        self.inner.along_range()
    }
}

#[test]
fn a_march_step_on_the_edge_ends_the_leg_there() {
    // From 7.5 m off the centre of the trial's prior envelope (sigma 14.14 m) the first leg
    // crosses 21.64 m, and the 16th march step lands on the edge to rounding. The refinement
    // stops at once (the inside end is within 1e-9 m of the edge) instead of creeping to it
    // by ulps: at most 18 samples in all. `previous` are the ends the same
    // legs had when the refinement went on until the bracket was 1e-9 m wide (49 samples for
    // the first leg, 18 for the others): they agree to 1e-9 m.
    let corridor = Counting {
        inner: UniformCorridor::try_new(0.0, 118.8, 7.5, 14.14).unwrap(),
        samples: core::cell::Cell::new(0),
    };
    let previous = [
        (18.458_116_018_676_34, 21.64),
        (42.187_853_588_369_82, -6.640_000_000_000_001),
        (65.917_591_158_063_3, 21.64),
        (89.647_328_727_756_79, -6.640_000_000_000_001),
    ];
    let mut zz = ZigZag::new(ZigZagConfig::paper_trial());
    let mut vehicle = CablePoint::new(0.3, 0.0);
    for (along_m, normal_m) in previous {
        corridor.samples.set(0);
        let leg = zz
            .next_leg(&corridor, PAPER, vehicle, SurveyDirection::Increasing)
            .unwrap();
        assert_eq!(leg.end_kind, LegEnd::Edge);
        assert!(
            corridor.samples.get() <= 18,
            "{} samples",
            corridor.samples.get()
        );
        let h = (leg.end.normal_m - 7.5).abs() - 14.14;
        assert!((-1e-9..=0.0).contains(&h), "h {h}");
        assert!((leg.end.along_m - along_m).abs() <= 1e-9);
        assert!((leg.end.normal_m - normal_m).abs() <= 1e-9);
        vehicle = leg.end;
    }
}
