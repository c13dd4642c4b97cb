//! Property tests of the route frame: round trips within the one-to-one range, continuity
//! around every alter-course point, KP along the prior, agreement with the straight cable
//! frame, and heading round trips.

use core::f64::consts::PI;

use cable_frame::{
    BodyOffset, CableFrame, CablePoint, KpHint, Pose2, RouteFrame, RouteVertex, wrap_angle_rad,
};
use nalgebra::{Point2, Vector2};
use proptest::prelude::*;

const CASES: u32 = if cfg!(miri) { 1 } else { 256 };

/// A polyline from a start point, a start heading, and (length, turn) per leg: legs of
/// 20 m to 500 m, alter courses of up to 150 degrees either way.
fn polyline() -> impl Strategy<Value = Vec<Point2<f64>>> {
    (
        -1.0e6..1.0e6_f64,
        -1.0e6..1.0e6_f64,
        -PI..PI,
        prop::collection::vec((20.0..500.0_f64, -2.6..2.6_f64), 1..8),
    )
        .prop_map(|(x, y, heading, legs)| {
            let mut points = vec![Point2::new(x, y)];
            let mut h = heading;
            let mut p = Point2::new(x, y);
            for (i, (length, turn)) in legs.into_iter().enumerate() {
                if i > 0 {
                    h += turn;
                }
                p += length * Vector2::new(h.cos(), h.sin());
                points.push(p);
            }
            points
        })
}

fn build<'a>(prior: &[Point2<f64>], storage: &'a mut Vec<RouteVertex>) -> RouteFrame<'a> {
    storage.clear();
    storage.resize(prior.len(), RouteVertex::default());
    RouteFrame::build(prior, storage).unwrap()
}

/// Distance from `p` to the segment `a`-`b`.
fn distance_to_segment(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (p - (a + t * ab)).norm()
}

/// The distance from `p` to the nearest leg that is neither `leg` nor one next to it.
fn distance_to_other_legs(route: &RouteFrame<'_>, leg: usize, p: Point2<f64>) -> f64 {
    (0..route.vertex_count() - 1)
        .filter(|&k| k + 1 < leg || k > leg + 1)
        .map(|k| distance_to_segment(p, route.vertex(k).unwrap(), route.vertex(k + 1).unwrap()))
        .fold(f64::INFINITY, f64::min)
}

/// World point at leg position `s` and cross offset `d` on leg `k`.
fn on_leg(route: &RouteFrame<'_>, k: usize, s: f64, d: f64) -> Point2<f64> {
    let a = route.vertex(k).unwrap();
    let b = route.vertex(k + 1).unwrap();
    let t = (b - a).normalize();
    a + s * t + d * Vector2::new(-t.y, t.x)
}

fn leg_reach(route: &RouteFrame<'_>, k: usize) -> f64 {
    route
        .inner_reach_m(k)
        .unwrap()
        .min(route.inner_reach_m(k + 1).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// world -> route -> world is the identity for points within half the one-to-one range
    /// of their leg, and route -> world -> route too.
    #[test]
    fn world_route_world_round_trip(
        prior in polyline(),
        leg in 0..8_usize,
        fraction in 0.0..=1.0_f64,
        side in -1.0..=1.0_f64,
    ) {
        let mut storage = Vec::new();
        let route = build(&prior, &mut storage);
        let k = leg % (route.vertex_count() - 1);
        let length = route.vertex_kp_m(k + 1).unwrap() - route.vertex_kp_m(k).unwrap();
        let s = fraction * length;
        let d = side * (0.5 * leg_reach(&route, k)).min(100.0);
        let p = on_leg(&route, k, s, d);
        prop_assume!(distance_to_other_legs(&route, k, p) > d.abs() + 1e-6);
        let hint = KpHint::try_new(route.vertex_kp_m(k).unwrap() + s, length).unwrap();
        let c = route.to_route(&p, Some(hint)).unwrap();
        prop_assert!(c.normal_m.abs() <= d.abs() + 1e-6, "{c:?} farther than {d}");
        let back = route.to_world(&c).unwrap();
        prop_assert!((back - p).norm() < 1e-6, "{p} -> {c:?} -> {back}");
        let again = route.to_route(&back, Some(hint)).unwrap();
        prop_assert!((again.along_m - c.along_m).abs() < 1e-6);
        prop_assert!((again.normal_m - c.normal_m).abs() < 1e-6);
    }

    /// Points on a small circle around each alter-course point map to nearby (KP, DCC): the
    /// step between neighbouring samples is bounded by the map's Lipschitz constant within
    /// half the reach, `3 + 2 tan(|phi|/2)` (the largest turn at either leg's ends), times
    /// the chord, so a jump (the nearest-point projection's `2 d tan(|phi|/2)` across the
    /// bisector) fails the test.
    #[test]
    fn continuous_around_every_vertex(prior in polyline()) {
        let mut storage = Vec::new();
        let route = build(&prior, &mut storage);
        for j in 1..route.vertex_count() - 1 {
            let vertex = route.vertex(j).unwrap();
            let kp = route.vertex_kp_m(j).unwrap();
            let before = kp - route.vertex_kp_m(j - 1).unwrap();
            let after = route.vertex_kp_m(j + 1).unwrap() - kp;
            // Within 0.4 of the reach of both legs at this vertex (their far ends count).
            let reach = (j - 1..=j + 1)
                .map(|i| route.inner_reach_m(i).unwrap())
                .fold(f64::INFINITY, f64::min);
            let r = (0.25_f64 * before.min(after)).min(0.4 * reach).min(20.0);
            // Far parts of the route that come close are another matter (the hint's).
            let far = (0..route.vertex_count() - 1)
                .filter(|&k| k + 1 < j - 1 || k > j)
                .map(|k| distance_to_segment(vertex, route.vertex(k).unwrap(),
                                             route.vertex(k + 1).unwrap()))
                .fold(f64::INFINITY, f64::min);
            if far < 3.0 * r {
                continue;
            }
            let tan_half = (j - 1..=j + 1)
                .map(|i| (0.5_f64 * route.turn_rad(i).unwrap().abs()).tan())
                .fold(0.0, f64::max);
            let samples = if cfg!(miri) { 90 } else { 2_880 };
            let step = 2.0 * PI / f64::from(samples);
            let chord = 2.0 * r * (0.5 * step).sin();
            let bound = (3.0 + 2.0 * tan_half) * chord * 1.001 + 1e-9;
            let hint = Some(KpHint::try_new(kp, 2.0 * r).unwrap());
            let map = |i: u32| {
                let a = step * f64::from(i);
                route
                    .to_route(&(vertex + r * Vector2::new(a.cos(), a.sin())), hint)
                    .unwrap()
            };
            let mut previous = map(0);
            for i in 1..=samples {
                let c = map(i % samples);
                let jump = (c.along_m - previous.along_m).abs()
                    + (c.normal_m - previous.normal_m).abs();
                prop_assert!(jump <= bound, "vertex {j}, r {r}: {previous:?} -> {c:?}, bound {bound}");
                prop_assert!((c.along_m - kp).abs() <= 3.0 * r + 1e-9);
                prop_assert!(c.normal_m.abs() <= r + 1e-9);
                previous = c;
            }
        }
    }

    /// Along the prior, KP is the arc length (so strictly increasing) and DCC is zero.
    #[test]
    fn kp_is_arc_length_along_the_prior(prior in polyline()) {
        let mut storage = Vec::new();
        let route = build(&prior, &mut storage);
        let mut arc = 0.0;
        let mut previous = f64::NEG_INFINITY;
        for k in 0..route.vertex_count() - 1 {
            let (a, b) = (route.vertex(k).unwrap(), route.vertex(k + 1).unwrap());
            let length = (b - a).norm();
            prop_assert!((route.vertex_kp_m(k).unwrap() - arc).abs() < 1e-6);
            for i in 0..10 {
                let s = length * f64::from(i) / 10.0;
                let p = a + (b - a) * (s / length);
                let hint = KpHint::try_new(arc + s, 1.0).unwrap();
                let c = route.to_route(&p, Some(hint)).unwrap();
                prop_assert!((c.along_m - (arc + s)).abs() < 1e-6, "{c:?} at {}", arc + s);
                prop_assert!(c.normal_m.abs() < 1e-6);
                prop_assert!(c.along_m > previous);
                previous = c.along_m;
                let on = route.to_world(&CablePoint::new(arc + s, 0.0)).unwrap();
                prop_assert!((on - p).norm() < 1e-6);
            }
            arc += length;
        }
        prop_assert!((route.length_m() - arc).abs() < 1e-6);
    }

    /// On a straight prior the route frame is the cable frame shifted by the first point's
    /// cable coordinates: points, poses, headings and detections agree to 1e-9.
    #[test]
    fn straight_prior_is_the_cable_frame(
        x in -1.0e5..1.0e5_f64,
        y in -1.0e5..1.0e5_f64,
        heading in -PI..PI,
        gaps in prop::collection::vec(10.0..300.0_f64, 1..8),
        along in -0.3..1.3_f64,
        across in -100.0..100.0_f64,
        pose_heading in -PI..PI,
        bearing in -PI..PI,
    ) {
        let u = Vector2::new(heading.cos(), heading.sin());
        let mut prior = vec![Point2::new(x, y)];
        let mut s = 0.0;
        for gap in &gaps {
            s += gap;
            prior.push(Point2::new(x, y) + s * u);
        }
        let frame = CableFrame::fit(&prior).unwrap();
        let mut storage = Vec::new();
        let route = build(&prior, &mut storage);
        let shift = frame.world_to_cable(&prior[0]);
        // A point from 30 % of the length before the start to 30 % past the end.
        let p = Point2::new(x, y) + along * s * u + across * Vector2::new(-u.y, u.x);
        let c = frame.world_to_cable(&p);
        let r = route.to_route(&p, None).unwrap();
        prop_assert!((r.along_m - (c.along_m - shift.along_m)).abs() < 1e-9, "{r:?} {c:?} {shift:?}");
        prop_assert!((r.normal_m - (c.normal_m - shift.normal_m)).abs() < 1e-9);

        let pose = Pose2::try_new(p.x, p.y, pose_heading).unwrap();
        let cp = frame.pose_to_cable(&pose);
        let rp = route.pose_to_route(&pose, None).unwrap();
        prop_assert!((rp.position.along_m - (cp.position.along_m - shift.along_m)).abs() < 1e-9);
        prop_assert!(wrap_angle_rad(rp.heading_rad - cp.heading_rad).abs() < 1e-9);
        let h = route.heading_to_route_rad(r.along_m, pose_heading).unwrap();
        prop_assert!(wrap_angle_rad(h - frame.heading_to_cable_rad(pose_heading)).abs() < 1e-9);

        let offset = BodyOffset::from_range_bearing(3.0, bearing).unwrap();
        let cd = frame.project_detection(&pose, &offset);
        let rd = route.project_detection(&pose, &offset, None).unwrap();
        prop_assert!((rd.along_m - (cd.along_m - shift.along_m)).abs() < 1e-9);
        prop_assert!((rd.normal_m - (cd.normal_m - shift.normal_m)).abs() < 1e-9);
        let back = route.to_world(&r).unwrap();
        prop_assert!((back - frame.cable_to_world(&c)).norm() < 1e-9);
    }

    /// World heading -> route-relative -> world is the identity at any KP, and a pose
    /// within the one-to-one range comes back whole.
    #[test]
    fn headings_round_trip(
        prior in polyline(),
        kp_fraction in -0.2..1.2_f64,
        heading in -10.0..10.0_f64,
        leg in 0..8_usize,
        fraction in 0.0..=1.0_f64,
        side in -1.0..=1.0_f64,
    ) {
        let mut storage = Vec::new();
        let route = build(&prior, &mut storage);
        let kp = kp_fraction * route.length_m();
        let relative = route.heading_to_route_rad(kp, heading).unwrap();
        prop_assert!(relative.abs() <= PI);
        let world = route.heading_to_world_rad(kp, relative).unwrap();
        prop_assert!(wrap_angle_rad(world - heading).abs() < 1e-12);
        let tangent = route.heading_at_rad(kp).unwrap();
        prop_assert!(wrap_angle_rad(tangent + relative - heading).abs() < 1e-12);

        let k = leg % (route.vertex_count() - 1);
        let length = route.vertex_kp_m(k + 1).unwrap() - route.vertex_kp_m(k).unwrap();
        let d = side * (0.5 * leg_reach(&route, k)).min(100.0);
        let p = on_leg(&route, k, fraction * length, d);
        prop_assume!(distance_to_other_legs(&route, k, p) > d.abs() + 1e-6);
        let hint = KpHint::try_new(route.vertex_kp_m(k).unwrap() + fraction * length, length)
            .unwrap();
        let pose = Pose2::try_new(p.x, p.y, heading).unwrap();
        let in_route = route.pose_to_route(&pose, Some(hint)).unwrap();
        let back = route.route_pose_to_world(&in_route).unwrap();
        prop_assert!((back.position() - pose.position()).norm() < 1e-6);
        prop_assert!(wrap_angle_rad(back.heading_rad() - heading).abs() < 1e-9);
    }
}
