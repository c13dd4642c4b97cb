//! Property tests of [`TrackFrame`] on the route frame: a frame direction turned into the
//! world by [`TrackPose::heading_to_world_rad`] moves the vehicle along that direction in
//! KP/DCC (also where KP is stretched near an inner bisector), and on a straight prior the
//! route frame's and the cable frame's trait methods agree.

use core::f64::consts::PI;

use cable_frame::{
    BodyOffset, CableFrame, CablePoint, Pose2, RouteFrame, RouteVertex, TrackFrame, wrap_angle_rad,
};
use nalgebra::{Point2, Vector2};
use proptest::prelude::*;

const CASES: u32 = if cfg!(miri) { 1 } else { 256 };

/// A polyline: legs of 30 m to 200 m, alter courses of up to 120 degrees either way.
fn polyline() -> impl Strategy<Value = Vec<Point2<f64>>> {
    (
        -1.0e4..1.0e4_f64,
        -1.0e4..1.0e4_f64,
        -PI..PI,
        prop::collection::vec((30.0..200.0_f64, -2.1..2.1_f64), 2..6),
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

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// Within half the one-to-one reach and away from the vertices' KPs (the outer wedges,
    /// where KP stands still, map to those), a small move along the world heading for a
    /// frame direction `h` moves the frame point along `h`.
    #[test]
    fn a_frame_direction_is_flown_as_drawn(
        prior in polyline(),
        kp_fraction in 0.0..1.0_f64,
        dcc_fraction in -1.0..1.0_f64,
        h in -PI..PI,
    ) {
        let mut storage = vec![RouteVertex::default(); prior.len()];
        let route = RouteFrame::build(&prior, &mut storage).unwrap();
        let reach = route.one_to_one_reach_m().min(50.0);
        let kp = kp_fraction * route.length_m();
        let near_vertex = (0..route.vertex_count())
            .filter_map(|i| route.vertex_kp_m(i))
            .any(|v| (v - kp).abs() < 1e-3);
        prop_assume!(!near_vertex);
        let start = CablePoint::new(kp, 0.5 * reach * dcc_fraction);
        let world = route.track_to_world(&start).unwrap();
        let pose = Pose2::try_new(world.x, world.y, 0.0).unwrap();
        let at = route.track_pose(&pose, None).unwrap();
        // Only where the point maps back (the nearest part of the route is its own).
        prop_assume!((at.pose.position.along_m - kp).abs() < 1e-6);
        let heading = at.heading_to_world_rad(h);
        let step = 1e-5;
        let moved = world + step * Vector2::new(heading.cos(), heading.sin());
        let end = route.track_point(&moved, None).unwrap();
        let (da, dd) = (end.along_m - at.pose.position.along_m, end.normal_m - at.pose.position.normal_m);
        let direction = libm::atan2(dd, da);
        prop_assert!(
            wrap_angle_rad(direction - h).abs() < 1e-4,
            "frame direction {} flown as {} (rates {} {})", h, direction, at.kp_rate, at.kp_per_dcc
        );
    }

    /// On a straight prior the two frames' trait methods agree, up to the along origin.
    #[test]
    fn straight_priors_agree_with_the_cable_frame(
        x in -1.0e4..1.0e4_f64,
        y in -1.0e4..1.0e4_f64,
        heading in -PI..PI,
        length in 20.0..500.0_f64,
        along in -0.2..1.2_f64,
        normal in -30.0..30.0_f64,
        pose_heading in -PI..PI,
        forward in -2.0..2.0_f64,
        starboard in -2.0..2.0_f64,
        bearing in -1.5..1.5_f64,
        h in -PI..PI,
    ) {
        let axis = Vector2::new(heading.cos(), heading.sin());
        let prior = [Point2::new(x, y), Point2::new(x, y) + length * axis];
        let mut storage = [RouteVertex::default(); 2];
        let route = RouteFrame::build(&prior, &mut storage).unwrap();
        let cable = CableFrame::fit(&prior).unwrap();
        let shift = cable.world_to_cable(&prior[0]).along_m;
        let p = prior[0] + along * length * axis + normal * Vector2::new(-axis.y, axis.x);
        let pose = Pose2::try_new(p.x, p.y, pose_heading).unwrap();
        let (r, c) = (route.track_pose(&pose, None).unwrap(), cable.track_pose(&pose, None).unwrap());
        prop_assert!((r.pose.position.along_m + shift - c.pose.position.along_m).abs() < 1e-8);
        prop_assert!((r.pose.position.normal_m - c.pose.position.normal_m).abs() < 1e-8);
        prop_assert!(wrap_angle_rad(r.pose.heading_rad - c.pose.heading_rad).abs() < 1e-9);
        prop_assert!(wrap_angle_rad(r.heading_to_world_rad(h) - c.heading_to_world_rad(h)).abs() < 1e-9);
        let offset = BodyOffset::try_new(forward, starboard).unwrap();
        let (rd, cd) = (
            route.track_detection(&pose, &offset, None).unwrap(),
            cable.track_detection(&pose, &offset, None).unwrap(),
        );
        prop_assert!((rd.along_m + shift - cd.along_m).abs() < 1e-8);
        prop_assert!((rd.normal_m - cd.normal_m).abs() < 1e-8);
        let kp = rd.along_m;
        let (rb, cb) = (
            route.track_body_bearing_rad(kp, &pose, bearing).unwrap(),
            cable.track_body_bearing_rad(kp + shift, &pose, bearing).unwrap(),
        );
        prop_assert!(wrap_angle_rad(rb - cb).abs() < 1e-9);
        let back = route.track_to_world(&r.pose.position).unwrap();
        prop_assert!((back - pose.position()).norm() < 1e-8);
        prop_assert!(
            wrap_angle_rad(route.track_heading_to_world_rad(kp, h).unwrap()
                - cable.track_heading_to_world_rad(kp + shift, h).unwrap()).abs() < 1e-9
        );
        prop_assert!(
            wrap_angle_rad(route.world_heading_to_track_rad(kp, h).unwrap()
                - cable.world_heading_to_track_rad(kp + shift, h).unwrap()).abs() < 1e-9
        );
    }
}
