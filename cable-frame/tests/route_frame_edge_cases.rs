//! Edge cases of the route frame: every rejected prior (with storage untouched), repeated
//! points, reversals, very short legs, the outer wedge, a hairpin that turns 180 degrees
//! over 300 m, and a 100 km route at UTM coordinates.

use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use cable_frame::{
    BodyOffset, CableFrame, CablePoint, CablePose, Error, KpHint, Pose2, RouteFrame, RouteVertex,
    SurveyInterval,
};
use nalgebra::{Point2, Vector2};

const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn assert_untouched(storage: &[RouteVertex]) {
    assert!(
        storage.iter().all(|v| *v == RouteVertex::default()),
        "storage was written"
    );
}

fn close(a: CablePoint, along: f64, normal: f64, tolerance: f64) {
    assert!(
        (a.along_m - along).abs() < tolerance && (a.normal_m - normal).abs() < tolerance,
        "{a:?} is not ({along}, {normal})"
    );
}

#[test]
fn too_few_points() {
    let mut storage = [RouteVertex::default(); 4];
    assert_eq!(
        RouteFrame::build(&[], &mut storage).err(),
        Some(Error::TooFewPoints)
    );
    assert_eq!(
        RouteFrame::build(&[p(1.0, 2.0)], &mut storage).err(),
        Some(Error::TooFewPoints)
    );
    assert_untouched(&storage);
}

#[test]
fn non_finite_and_overflowing_coordinates() {
    let mut storage = [RouteVertex::default(); 4];
    for bad in BAD {
        for prior in [
            [p(bad, 0.0), p(10.0, 0.0), p(20.0, 0.0)],
            [p(0.0, 0.0), p(10.0, bad), p(20.0, 0.0)],
            [p(0.0, 0.0), p(10.0, 0.0), p(bad, bad)],
        ] {
            assert_eq!(
                RouteFrame::build(&prior, &mut storage).err(),
                Some(Error::NonFinite)
            );
        }
    }
    // Finite, but their difference overflows.
    let prior = [p(-1e308, 0.0), p(1e308, 0.0)];
    assert_eq!(
        RouteFrame::build(&prior, &mut storage).err(),
        Some(Error::NonFinite)
    );
    assert_untouched(&storage);
}

#[test]
fn coincident_points() {
    let mut storage = [RouteVertex::default(); 4];
    let prior = [p(5.0, 5.0); 3];
    assert_eq!(
        RouteFrame::build(&prior, &mut storage).err(),
        Some(Error::CoincidentPoints)
    );
    // Coincident up to rounding at UTM coordinates.
    let prior = [p(5.0e6, 5.0e5), p(5.0e6 + 1e-9, 5.0e5)];
    assert_eq!(
        RouteFrame::build(&prior, &mut storage).err(),
        Some(Error::CoincidentPoints)
    );
    assert_untouched(&storage);
}

#[test]
fn repeated_points_are_one_vertex() {
    let repeated = [
        p(0.0, 0.0),
        p(0.0, 0.0),
        p(10.0, 0.0),
        p(10.0, 0.0),
        p(10.0, 0.0),
        p(20.0, 5.0),
    ];
    let distinct = [p(0.0, 0.0), p(10.0, 0.0), p(20.0, 5.0)];
    // Storage for the distinct points is enough.
    let mut a = [RouteVertex::default(); 3];
    let mut b = [RouteVertex::default(); 3];
    let with = RouteFrame::build(&repeated, &mut a).unwrap();
    let without = RouteFrame::build(&distinct, &mut b).unwrap();
    assert_eq!(with.vertex_count(), 3);
    assert_eq!(with, without);
    let q = p(12.0, 3.0);
    assert_eq!(
        with.to_route(&q, None).unwrap(),
        without.to_route(&q, None).unwrap()
    );
}

#[test]
fn storage_too_small() {
    let prior = [p(0.0, 0.0), p(10.0, 0.0), p(20.0, 5.0)];
    let mut storage = [RouteVertex::default(); 2];
    assert_eq!(
        RouteFrame::build(&prior, &mut storage).err(),
        Some(Error::CapacityExceeded {
            requested: 3,
            capacity: 2
        })
    );
    assert_untouched(&storage);
}

#[test]
fn reversal_is_refused_and_a_sharp_turn_is_not() {
    let mut storage = [RouteVertex::default(); 4];
    // A leg that goes straight back.
    let prior = [p(0.0, 0.0), p(10.0, 0.0), p(5.0, 0.0)];
    assert_eq!(
        RouteFrame::build(&prior, &mut storage).err(),
        Some(Error::Reversal { index: 1 })
    );
    // The reversal is found at its prior index even after repeated points.
    let prior = [
        p(0.0, 0.0),
        p(10.0, 0.0),
        p(20.0, 0.0),
        p(20.0, 0.0),
        p(0.0, 0.0),
    ];
    assert_eq!(
        RouteFrame::build(&prior, &mut storage).err(),
        Some(Error::Reversal { index: 2 })
    );
    // 179.5 degrees is refused, 178 degrees accepted.
    let turn_back = |degrees: f64| {
        let h = degrees.to_radians();
        [
            p(0.0, 0.0),
            p(100.0, 0.0),
            p(100.0 + 100.0 * h.cos(), 100.0 * h.sin()),
        ]
    };
    assert_eq!(
        RouteFrame::build(&turn_back(179.5), &mut storage).err(),
        Some(Error::Reversal { index: 1 })
    );
    assert_untouched(&storage);
    let route = RouteFrame::build(&turn_back(178.0), &mut storage).unwrap();
    assert!((route.turn_rad(1).unwrap() - 178.0_f64.to_radians()).abs() < 1e-12);
    // Its reach is small but positive: 100 m / tan(89 degrees).
    let reach = route.inner_reach_m(1).unwrap();
    assert!((reach - 100.0 / 89.0_f64.to_radians().tan()).abs() < 1e-9);
    let c = CablePoint::new(99.0, 0.5 * reach);
    let back = route.to_route(&route.to_world(&c).unwrap(), None).unwrap();
    close(back, c.along_m, c.normal_m, 1e-9);
    assert!(
        format!("{}", Error::Reversal { index: 1 }).contains("point 1"),
        "the message names the point"
    );
}

#[test]
fn route_frame_rejects_non_finite_queries() {
    let prior = [p(0.0, 0.0), p(10.0, 0.0), p(20.0, 5.0)];
    let mut storage = [RouteVertex::default(); 3];
    let route = RouteFrame::build(&prior, &mut storage).unwrap();
    for bad in BAD {
        assert_eq!(route.to_route(&p(bad, 0.0), None), Err(Error::NonFinite));
        assert_eq!(route.to_route(&p(0.0, bad), None), Err(Error::NonFinite));
        assert_eq!(
            route.to_world(&CablePoint::new(bad, 0.0)),
            Err(Error::NonFinite)
        );
        assert_eq!(
            route.to_world(&CablePoint::new(0.0, bad)),
            Err(Error::NonFinite)
        );
        assert_eq!(route.heading_at_rad(bad), Err(Error::NonFinite));
        assert_eq!(route.heading_to_route_rad(1.0, bad), Err(Error::NonFinite));
        assert_eq!(route.heading_to_world_rad(bad, 1.0), Err(Error::NonFinite));
        assert_eq!(KpHint::try_new(bad, 1.0), Err(Error::NonFinite));
        assert_eq!(KpHint::try_new(1.0, bad), Err(Error::NonFinite));
        let pose = CablePose {
            position: CablePoint::new(1.0, 1.0),
            heading_rad: bad,
        };
        assert_eq!(route.route_pose_to_world(&pose), Err(Error::NonFinite));
    }
    assert_eq!(KpHint::try_new(1.0, -1.0), Err(Error::NegativeLength));
    // Finite, but the world point overflows.
    assert_eq!(
        route.to_world(&CablePoint::new(1.7e308, 1.7e308)),
        Err(Error::NonFinite)
    );
}

#[test]
fn resampling_errors_leave_storage_untouched() {
    let prior = [p(0.0, 0.0), p(60.0, 0.0), p(60.0, 60.0)];
    let mut storage = [RouteVertex::default(); 3];
    let route = RouteFrame::build(&prior, &mut storage).unwrap();
    let sentinel = CablePoint::new(-1.0, -2.0);
    let mut out = [sentinel; 4];
    let full = route.prior_interval().unwrap();
    assert_eq!(full, SurveyInterval::try_new(0.0, 120.0).unwrap());
    assert_eq!(
        route.resample_into(full, 1, &mut out).err(),
        Some(Error::TooFewNodes)
    );
    assert_eq!(
        route.resample_into(full, 5, &mut out).err(),
        Some(Error::CapacityExceeded {
            requested: 5,
            capacity: 4
        })
    );
    for interval in [(-1.0, 50.0), (10.0, 120.5)] {
        let interval = SurveyInterval::try_new(interval.0, interval.1).unwrap();
        assert_eq!(
            route.resample_into(interval, 4, &mut out).err(),
            Some(Error::IntervalOutsidePrior)
        );
    }
    assert!(out.iter().all(|c| *c == sentinel));
    let mut world = [p(-1.0, -1.0); 4];
    assert_eq!(
        route.resample_world_into(full, 5, &mut world).err(),
        Some(Error::CapacityExceeded {
            requested: 5,
            capacity: 4
        })
    );
    assert!(world.iter().all(|w| *w == p(-1.0, -1.0)));
    // A part of the route; the nodes land on the prior, on both legs.
    let part = SurveyInterval::try_new(30.0, 90.0).unwrap();
    let nodes = route.resample_world_into(part, 4, &mut world).unwrap();
    let expected = [p(30.0, 0.0), p(50.0, 0.0), p(60.0, 10.0), p(60.0, 30.0)];
    for (node, e) in nodes.iter().zip(expected) {
        assert!((node - e).norm() < 1e-12, "{node} != {e}");
    }
    let nodes = route.resample_into(part, 4, &mut out).unwrap();
    for (i, node) in nodes.iter().enumerate() {
        close(*node, 30.0 + 20.0 * i as f64, 0.0, 1e-12);
    }
}

/// North 100 m, then 45 degrees to starboard for 100 m, then 90 degrees to port for 100 m.
fn dogleg() -> Vec<Point2<f64>> {
    let d = 100.0 * FRAC_PI_4.cos();
    vec![
        p(0.0, 0.0),
        p(100.0, 0.0),
        p(100.0 + d, d),
        p(100.0 + 2.0 * d, 0.0),
    ]
}

#[test]
fn prior_points_lie_on_dcc_zero_where_the_straight_frame_is_far_off() {
    let prior = dogleg();
    let mut storage = [RouteVertex::default(); 4];
    let route = RouteFrame::build(&prior, &mut storage).unwrap();
    let frame = CableFrame::fit(&prior).unwrap();
    let worst_straight = prior
        .iter()
        .map(|q| frame.world_to_cable(q).normal_m.abs())
        .fold(0.0, f64::max);
    assert!(worst_straight > 20.0, "{worst_straight}");
    for (i, q) in prior.iter().enumerate() {
        let c = route.to_route(q, None).unwrap();
        close(c, 100.0 * i as f64, 0.0, 1e-9);
    }
}

#[test]
fn outer_wedge_maps_to_the_vertex_kp() {
    let prior = dogleg();
    let mut storage = [RouteVertex::default(); 4];
    let route = RouteFrame::build(&prior, &mut storage).unwrap();
    // The bend at (100, 0) turns to starboard: its outer side is to port (west, DCC < 0).
    // The wedge lies between west and north-west of the vertex.
    let q = p(100.0 + 2.0, -3.0);
    let c = route.to_route(&q, None).unwrap();
    close(c, 100.0, -(13.0_f64).sqrt(), 1e-12);
    // The inverse returns the wedge's first edge: the normal of the first leg.
    let back = route.to_world(&c).unwrap();
    assert!((back - p(100.0, -(13.0_f64).sqrt())).norm() < 1e-12);
    // A pose there is relative to the arc's tangent, square to the radius from the vertex.
    let pose = Pose2::try_new(q.x, q.y, 2.0_f64.atan2(3.0)).unwrap();
    let in_route = route.pose_to_route(&pose, None).unwrap();
    assert!((in_route.heading_rad - 0.0).abs() < 1e-12);
}

#[test]
fn inner_bend_is_continuous_where_the_nearest_point_jumps() {
    let prior = dogleg();
    let mut storage = [RouteVertex::default(); 4];
    let route = RouteFrame::build(&prior, &mut storage).unwrap();
    // On the inner side of the 45 degree bend, just either side of its bisector (which
    // points 22.5 degrees south of east from the vertex).
    let bisector = 0.5 * (FRAC_PI_2 + (FRAC_PI_4 + FRAC_PI_2));
    let direction = Vector2::new(bisector.cos(), bisector.sin());
    let across = Vector2::new(-direction.y, direction.x);
    let on = p(100.0, 0.0) + 5.0 * direction;
    let a = route.to_route(&(on + 1e-9 * across), None).unwrap();
    let b = route.to_route(&(on - 1e-9 * across), None).unwrap();
    assert!((a.along_m - 100.0).abs() < 1e-6 && (b.along_m - 100.0).abs() < 1e-6);
    assert!((a.normal_m - b.normal_m).abs() < 1e-6);
    // The nearest-point projections onto the two legs differ by 2 d tan(phi / 2).
    let d = a.normal_m;
    assert!((d - 5.0 * (3.0 * PI / 8.0).sin()).abs() < 1e-6);
}

#[test]
fn very_short_legs() {
    // A 1 mm leg between two 100 m legs, turning 30 degrees at each end.
    let h = 30.0_f64.to_radians();
    let a = p(100.0, 0.0);
    let b = a + 1e-3 * Vector2::new(h.cos(), h.sin());
    let c = b + 100.0 * Vector2::new((2.0 * h).cos(), (2.0 * h).sin());
    let prior = [p(0.0, 0.0), a, b, c];
    let mut storage = [RouteVertex::default(); 4];
    let route = RouteFrame::build(&prior, &mut storage).unwrap();
    assert_eq!(route.vertex_count(), 4);
    let reach = route.one_to_one_reach_m();
    assert!(reach > 0.0 && reach < 1e-2, "{reach}");
    // Within the reach, round trips hold on every leg; the outer side is unaffected.
    for kp in [50.0, 100.0, 100.0005, 100.001, 150.0] {
        for dcc in [0.4 * reach, -0.4 * reach, -5.0, -50.0] {
            let c = CablePoint::new(kp, dcc);
            let back = route.to_route(&route.to_world(&c).unwrap(), None).unwrap();
            close(back, kp, dcc, 1e-9);
        }
    }
    // Beyond the reach on the inner side the map still answers, finitely.
    let q = route.to_world(&CablePoint::new(100.0005, 10.0)).unwrap();
    assert!(route.to_route(&q, None).unwrap().is_finite());
}

/// North 300 m, a 180 degree turn to starboard over 300 m (six 50 m chords, 30 degrees per
/// alter course), then back south 300 m: 193 m between the straight legs.
fn hairpin() -> Vec<Point2<f64>> {
    let mut points = vec![p(0.0, 0.0), p(300.0, 0.0)];
    let mut h = 0.0_f64;
    for _ in 0..6 {
        h += 30.0_f64.to_radians();
        let last = *points.last().unwrap();
        let chord = h - 15.0_f64.to_radians();
        points.push(last + 50.0 * Vector2::new(chord.cos(), chord.sin()));
    }
    let last = *points.last().unwrap();
    points.push(last + Vector2::new(-300.0, 0.0));
    points
}

#[test]
fn hairpin_turning_180_degrees_over_300_m_works() {
    let prior = hairpin();
    let mut storage = [RouteVertex::default(); 16];
    let route = RouteFrame::build(&prior, &mut storage).unwrap();
    assert_eq!(route.vertex_count(), 9);
    let total: f64 = (1..8).map(|j| route.turn_rad(j).unwrap()).sum();
    assert!((total - PI).abs() < 1e-12, "{total}");
    assert!((route.length_m() - 900.0).abs() < 1e-9);
    let gap = prior[8].y - prior[0].y;
    let sines: f64 = [15.0_f64, 45.0, 75.0]
        .iter()
        .map(|a| a.to_radians().sin())
        .sum();
    assert!((gap - 100.0 * sines).abs() < 1e-9, "{gap}");

    // KP along the prior is its arc length, DCC zero, heading reversed at the end.
    for i in 0..=90 {
        let kp = 10.0 * f64::from(i);
        let q = route.to_world(&CablePoint::new(kp, 0.0)).unwrap();
        let c = route
            .to_route(&q, Some(KpHint::try_new(kp, 5.0).unwrap()))
            .unwrap();
        close(c, kp, 0.0, 1e-9);
    }
    assert!((route.heading_at_rad(850.0).unwrap().abs() - PI).abs() < 1e-12);

    // A point 10 m inside the first leg: without a hint it is the first leg's; a vehicle
    // on the return leg (hint) sees it across the hairpin.
    let q = p(150.0, 10.0);
    close(route.to_route(&q, None).unwrap(), 150.0, 10.0, 1e-9);
    let from_return = route
        .to_route(&q, Some(KpHint::try_new(750.0, 60.0).unwrap()))
        .unwrap();
    close(from_return, 750.0, gap - 10.0, 1e-9);

    // Round trips within the reach all the way round, both sides.
    let reach = route.one_to_one_reach_m();
    assert!(reach > 90.0, "{reach}");
    for i in 0..=90 {
        let kp = 10.0 * f64::from(i);
        for dcc in [-50.0, -5.0, 5.0, 0.45 * reach] {
            let c = CablePoint::new(kp, dcc);
            let hint = Some(KpHint::try_new(kp, 60.0).unwrap());
            let back = route.to_route(&route.to_world(&c).unwrap(), hint).unwrap();
            close(back, kp, dcc, 1e-9);
        }
    }

    // A detection seen across the hairpin from the return leg.
    let pose = Pose2::try_new(150.0, gap, PI).unwrap();
    let seen = route
        .project_detection(
            &pose,
            &BodyOffset::try_new(0.0, 4.0).unwrap(),
            Some(KpHint::try_new(750.0, 20.0).unwrap()),
        )
        .unwrap();
    close(seen, 750.0, 4.0, 1e-9);
}

#[test]
#[cfg_attr(miri, ignore)] // 3,000 lookups: too slow under Miri, checked natively
fn a_100_km_route_keeps_sub_millimetre_precision() {
    // Twelve alter-course points over 100 km at UTM-sized coordinates.
    let origin = p(5.6e6, 4.3e5);
    let mut prior = vec![origin];
    let mut h = 0.3_f64;
    for i in 0..11 {
        h += if i % 2 == 0 { 0.35 } else { -0.5 };
        let last = *prior.last().unwrap();
        prior.push(last + (100_000.0 / 11.0) * Vector2::new(h.cos(), h.sin()));
    }
    let mut storage = vec![RouteVertex::default(); prior.len()];
    let route = RouteFrame::build(&prior, &mut storage).unwrap();
    assert_eq!(route.vertex_count(), 12);
    // The length, summed independently in the world coordinates.
    let length: f64 = prior.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    assert!((route.length_m() - length).abs() < 1e-6);
    assert!((length - 100_000.0).abs() < 1e-6);
    let mut worst = 0.0_f64;
    for i in 0..=1_000 {
        let kp = 100.0 * f64::from(i);
        for dcc in [-10.0, 0.0, 10.0] {
            let c = CablePoint::new(kp, dcc);
            let q = route.to_world(&c).unwrap();
            let back = route
                .to_route(&q, Some(KpHint::try_new(kp, 200.0).unwrap()))
                .unwrap();
            worst = worst
                .max((back.along_m - kp).abs())
                .max((back.normal_m - dcc).abs());
            worst = worst.max((route.to_world(&back).unwrap() - q).norm());
        }
    }
    assert!(worst < 1e-8, "worst round-trip error {worst} m");
    // Each alter-course point sits at its KP.
    for (j, q) in prior.iter().enumerate() {
        let c = route.to_route(q, None).unwrap();
        close(c, route.vertex_kp_m(j).unwrap(), 0.0, 1e-6);
    }
}

#[test]
fn two_point_route_extends_beyond_both_ends() {
    let prior = [p(10.0, 10.0), p(10.0, 30.0)];
    let mut storage = [RouteVertex::default(); 2];
    let route = RouteFrame::build(&prior, &mut storage).unwrap();
    assert!(route.one_to_one_reach_m().is_infinite());
    close(
        route.to_route(&p(11.0, 0.0), None).unwrap(),
        -10.0,
        -1.0,
        1e-12,
    );
    close(
        route.to_route(&p(8.0, 40.0), None).unwrap(),
        30.0,
        2.0,
        1e-12,
    );
    let back = route.to_world(&CablePoint::new(-10.0, -1.0)).unwrap();
    assert!((back - p(11.0, 0.0)).norm() < 1e-12);
    assert!((route.heading_at_rad(-50.0).unwrap() - FRAC_PI_2).abs() < 1e-12);
    assert!(route.vertex(2).is_none() && route.inner_reach_m(2).is_none());
}
