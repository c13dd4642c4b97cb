//! The acquisition sweep: a survey that starts with nothing seen flies its first legs
//! steeply across the envelope, counts only the legs it completes, and then flies the
//! paper's zig-zag; the paper's method flies the paper's zig-zag from the start.

mod common;

use cable_detect_tiles::TileGrid;
use cable_frame::{CablePoint, Pose2};
use cable_search::{FrameResult, Mode, StepInput, Tracker, TrackerSettings};
use common::paper_tracker::{PaperBuffers, paper_tracker};

const DT_S: f64 = 0.5;
const SPEED_MPS: f64 = 0.2;

/// Flies the commanded heading exactly (no frames unless `tiles_at` gives some) and
/// returns the distinct search legs as (start, target), at most `legs` of them.
fn search_legs(
    tracker: &mut Tracker<'_, 3, 2048>,
    legs: usize,
    mut tiles_at: impl FnMut(f64) -> Option<TileGrid<3>>,
) -> Vec<(CablePoint, CablePoint)> {
    let mut pose = Pose2::try_new(0.0, 7.5, 0.0).unwrap();
    let mut found: Vec<(CablePoint, CablePoint)> = Vec::new();
    let mut t = 0.0;
    while found.len() < legs && t < 5000.0 {
        let frame = tiles_at(t).map(|tiles| FrameResult {
            nav_covariance_m2: None,
            image_time_s: None,
            pose_at_image: pose,
            tiles,
        });
        let report = tracker
            .step(&StepInput {
                nav_reset: false,
                time_s: t,
                pose,
                frame,
            })
            .unwrap();
        let c = report.command;
        if c.mode == Mode::Search && found.last().is_none_or(|l| l.1 != c.target) {
            found.push((c.segment_start, c.target));
        }
        let psi = c.heading_rad;
        pose = Pose2::try_new(
            pose.position().x + DT_S * SPEED_MPS * psi.cos(),
            pose.position().y + DT_S * SPEED_MPS * psi.sin(),
            psi,
        )
        .unwrap();
        t += DT_S;
    }
    found
}

fn angle_deg(leg: &(CablePoint, CablePoint)) -> f64 {
    let (a, b) = leg;
    (b.normal_m - a.normal_m)
        .abs()
        .atan2((b.along_m - a.along_m).abs())
        .to_degrees()
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn the_first_two_legs_cross_steeply_then_the_paper_zigzag_follows() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let sweep = tracker.config().acquisition().unwrap();
    let beta_deg = sweep.beta_rad.to_degrees();
    assert_eq!(sweep.legs, 2);
    let flown = search_legs(&mut tracker, 3, |_| None);
    assert_eq!(flown.len(), 3);
    for leg in &flown[..2] {
        assert!((angle_deg(leg) - beta_deg).abs() < 0.5, "{leg:?}");
    }
    // Nothing seen: sigma_max everywhere, the paper's beta_max.
    assert!((angle_deg(&flown[2]) - 50.0).abs() < 0.5, "{:?}", flown[2]);
    // Across the whole envelope: from one edge to the other, 2 sigma_max.
    let lateral = (flown[1].1.normal_m - flown[1].0.normal_m).abs();
    assert!((lateral - 2.0 * 14.14).abs() < 0.2, "{lateral}");
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn the_paper_method_zigzags_at_beta_max_from_the_start() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let camera = tracker.config().camera();
    let mut buffers2 = Box::new(PaperBuffers::new());
    let route = tracker.route();
    let prior: Vec<CablePoint> = route.nodes().map(|n| n.prior).collect();
    let mut paper = Tracker::<3, 2048>::try_new(
        TrackerSettings::paper_method(camera).build().unwrap(),
        *tracker.frame(),
        tracker.interval(),
        tracker.direction(),
        &prior,
        buffers2.storage(),
    )
    .unwrap();
    let flown = search_legs(&mut paper, 2, |_| None);
    for leg in &flown {
        assert!((angle_deg(leg) - 50.0).abs() < 0.5, "{leg:?}");
    }
    // The improved tracker differs only by the acquisition here.
    let improved = search_legs(&mut tracker, 1, |_| None);
    assert!(angle_deg(&improved[0]) > 80.0);
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn an_interrupted_leg_does_not_count() {
    // One isolated detection a few seconds into the first leg: the tracker follows it,
    // loses it, and starts the acquisition again (two more steep legs, not one).
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let mut one_line = TileGrid::<3>::empty();
    for row in 0..3 {
        one_line.set(row, 1, true).unwrap();
    }
    let mut sent = false;
    let flown = search_legs(&mut tracker, 4, |t| {
        (t >= 10.0 && !std::mem::replace(&mut sent, true)).then_some(one_line)
    });
    assert_eq!(flown.len(), 4);
    let steep: Vec<bool> = flown.iter().map(|l| angle_deg(l) > 80.0).collect();
    // The interrupted first leg, then two complete steep legs, then the paper's.
    assert_eq!(steep, [true, true, true, false], "{flown:?}");
}
