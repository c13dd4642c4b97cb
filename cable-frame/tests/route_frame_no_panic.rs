//! Calls every route-frame entry point that carries `#[no_panic]`, so that a release build
//! with the `no-panic` feature links them and fails if the compiler cannot prove one
//! panic-free:
//!
//! ```text
//! CARGO_PROFILE_RELEASE_LTO=fat CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 \
//!   cargo test --release -p cable-frame --features no-panic --test route_frame_no_panic
//! ```
//!
//! Without the feature these are ordinary tests of the same calls.

use cable_frame::{BodyOffset, CablePoint, KpHint, Pose2, RouteFrame, RouteVertex};
use nalgebra::Point2;
use std::hint::black_box;

#[test]
fn route_frame_entry_points_link_without_panics() {
    let prior = black_box([
        Point2::new(0.0, 0.0),
        Point2::new(60.0, 1.0),
        Point2::new(60.0, 1.0),
        Point2::new(120.0, 40.0),
        Point2::new(100.0, 90.0),
    ]);
    let mut storage = [RouteVertex::default(); 8];
    let route = RouteFrame::build(&prior, &mut storage).unwrap();
    assert_eq!(route.vertex_count(), 4);
    let hint = KpHint::try_new(black_box(70.0), black_box(30.0)).unwrap();
    let point = Point2::new(black_box(65.0), black_box(4.0));
    let near = route.to_route(&point, Some(hint)).unwrap();
    let far = route.to_route(&point, None).unwrap();
    assert_eq!(near, far);
    let back = route.to_world(&near).unwrap();
    assert!((back - point).norm() < 1e-9);

    let pose = Pose2::try_new(black_box(62.0), 2.0, black_box(0.6)).unwrap();
    let offset = BodyOffset::from_range_bearing(black_box(1.5), black_box(-0.4)).unwrap();
    let seen = route.project_detection(&pose, &offset, Some(hint)).unwrap();
    let in_route = route.pose_to_route(&pose, Some(hint)).unwrap();
    let pose_back = route.route_pose_to_world(&in_route).unwrap();
    assert!((pose_back.position() - pose.position()).norm() < 1e-9);
    assert!(seen.is_finite());

    let kp = black_box(75.0);
    let tangent = route.heading_at_rad(kp).unwrap();
    let relative = route.heading_to_route_rad(kp, black_box(1.0)).unwrap();
    let world = route.heading_to_world_rad(kp, relative).unwrap();
    assert!((world - 1.0).abs() < 1e-12 && tangent.is_finite());

    let interval = route.prior_interval().unwrap();
    let mut nodes = [CablePoint::default(); 32];
    let filled = route
        .resample_into(interval, black_box(32), &mut nodes)
        .unwrap();
    assert_eq!(filled.len(), 32);
    let mut world_nodes = [Point2::origin(); 32];
    let filled = route
        .resample_world_into(interval, black_box(32), &mut world_nodes)
        .unwrap();
    assert!((filled[0] - prior[0]).norm() < 1e-12);
    assert!(
        RouteFrame::build(
            &[Point2::new(f64::NAN, 0.0), Point2::origin()],
            &mut storage
        )
        .is_err()
    );
}
