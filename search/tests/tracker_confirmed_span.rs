//! `confirmed_span`: after a sparse accepted run (three lines among some twenty frames) the
//! search still spans the full band; after a dense one, or with the switch off, it searches
//! the route map's envelope about the evidence. The local search (which narrows the band about
//! the last line for its own distance whatever the route map says) is off in all three, and
//! so is `lateral_runs`, whose frame count would end the sparse run before it is accepted.

mod common;

use cable_detect_tiles::TileGrid;
use cable_frame::Pose2;
use cable_search::{FrameResult, Improvement, ImprovementSet, Mode, StepInput};
use common::paper_tracker::{PaperBuffers, paper_tracker_with};

const DT_S: f64 = 0.5;
const SPEED_MPS: f64 = 0.2;

/// Flies the commanded heading exactly with a frame every step, a line under the vehicle in
/// the frames `lines` lists, and returns the first search leg's target after a run was
/// accepted, with the map's envelope and centre there.
fn first_search_after_acceptance(improvements: ImprovementSet, lines: &[usize]) -> (f64, f64) {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker_with(&mut buffers, improvements);
    let line = TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap();
    let mut pose = Pose2::try_new(10.0, 7.5, 0.0).unwrap();
    let mut accepted = false;
    for k in 0..2000 {
        let tiles = if lines.contains(&k) {
            line
        } else {
            TileGrid::<3>::empty()
        };
        let report = tracker
            .step(&StepInput::new(
                k as f64 * DT_S,
                pose,
                Some(FrameResult::new(pose, tiles)),
            ))
            .unwrap();
        accepted |= report.filter.is_some_and(|f| f.is_accepted());
        let c = report.command;
        if accepted && c.mode == Mode::Search {
            let along = c.target.along_m;
            let centre = tracker.route().lateral_m(along).unwrap();
            let offset = (c.target.normal_m - centre).abs();
            return (offset, tracker.route().sigma_m(along));
        }
        let psi = c.heading_rad;
        pose = Pose2::try_new(
            pose.position().x + DT_S * SPEED_MPS * psi.cos(),
            pose.position().y + DT_S * SPEED_MPS * psi.sin(),
            psi,
        )
        .unwrap();
    }
    panic!("no run accepted, or no search after it");
}

#[test]
#[cfg_attr(miri, ignore)] // a few thousand steps
fn a_sparse_run_leaves_the_full_band_a_dense_one_closes_it() {
    let sparse = [0, 10, 20];
    let dense = [0, 3, 6, 9, 12];
    let sigma_max = 14.14;
    let on = ImprovementSet::DEFAULT
        .without(Improvement::LocalSearch)
        .without(Improvement::LateralRuns);
    let (offset, sigma) = first_search_after_acceptance(on, &sparse);
    assert!(
        sigma < sigma_max - 1.0,
        "the map's envelope closed: {sigma}"
    );
    assert!((offset - sigma_max).abs() < 0.1, "{offset} {sigma}");
    let off = on.without(Improvement::ConfirmedSpan);
    let (offset, sigma) = first_search_after_acceptance(off, &sparse);
    assert!(offset <= sigma + 1e-6, "{offset} {sigma}");
    let (offset, sigma) = first_search_after_acceptance(on, &dense);
    assert!(offset <= sigma + 1e-6, "{offset} {sigma}");
}
