//! From a prior route to a survey: `cargo run -p cable-search --example quickstart`.
use cable_detect_tiles::{Camera, SurveyDirection, TileGrid};
use cable_frame::{BodyOffset, CablePoint, Pose2};
use cable_graph::RouteBuffers;
use cable_search::nalgebra::Point2;
use cable_search::{FrameResult, Mode, StepInput, Tracker, TrackerSettings};
use core::array::from_fn;
fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The prior route runs north 7.5 m east of the real cable, which lies along east = 0.
    let prior = [Point2::new(0.0, 7.5), Point2::new(118.8, 7.5)];
    let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    let config = TrackerSettings::paper_trial(camera).build()?;
    let mut buffers = Box::new(RouteBuffers::<100, 256>::new());
    let mut nodes = [CablePoint::default(); 100];
    let (dir, storage) = (SurveyDirection::Increasing, buffers.storage());
    let mut tracker = Tracker::<3, 2048>::from_prior(config, &prior, &mut nodes, dir, storage)?;
    // A synthetic 3 x 3 classifier: a tile whose centre is within half a tile of the cable.
    let half_tile_m = f64::from(camera.tile_size_m::<3>().1) / 2.0;
    let sees = |pose: &Pose2, row, col| {
        let t = camera.tile_centre::<3>(row, col).unwrap_or_default();
        let o = BodyOffset::try_new(t.forward_m.into(), t.starboard_m.into());
        o.is_ok_and(|o| pose.body_to_world(&o).y.abs() < half_tile_m)
    };
    // A vehicle at 1 m/s that turns to the commanded heading; steps of 0.1 s, images at 2 Hz.
    let (mut pose, mut step) = (Pose2::try_new(-2.0, 7.5, 0.0)?, 0);
    while tracker.mode() != Mode::Done && step < 10_000 {
        let tiles = TileGrid::from_bools(from_fn(|r| from_fn(|c| sees(&pose, r, c))));
        let frame = (step % 5 == 0).then_some(FrameResult::new(pose, tiles));
        let report = tracker.step(&StepInput::new(0.1 * f64::from(step), pose, frame))?;
        let h = report.command.heading_rad;
        pose = Pose2::try_new(pose.x_m() + 0.1 * h.cos(), pose.y_m() + 0.1 * h.sin(), h)?;
        step += 1;
    }
    let (mode, route) = (tracker.mode(), tracker.route());
    let found = route.accepted_count();
    let mid_m = route.lateral_m(0.0).ok_or("no route")?; // the frame's origin, mid-route
    println!("{mode}: {found} observations, route at mid-route {mid_m:.2} m off the prior");
    Ok(())
}
