//! The navigation covariance of a frame: below the configured observation sigma it changes
//! nothing, above it the observation pulls less, and a matrix that is not a covariance is
//! refused with the tracker unchanged.

mod common;

use cable_frame::Pose2;
use cable_search::{CovarianceFault, FrameResult, StepInput, Tracker, TrackerError};
use common::paper_tracker::{PaperBuffers, paper_tracker};
use proptest::prelude::*;

const DT_S: f64 = 0.2;

fn line() -> cable_detect_tiles::TileGrid<3> {
    cable_detect_tiles::TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)]).unwrap()
}

/// The inputs of a straight pass 2 m west of the prior (the cable under the vehicle), a
/// frame every fifth step taken one step earlier with the covariance `c`.
fn pass(c: Option<[[f64; 2]; 2]>) -> Vec<StepInput<3>> {
    (0..200)
        .map(|k| {
            let t = DT_S * f64::from(k);
            let pose = Pose2::try_new(t, 5.5, 0.0).unwrap();
            let frame = (k > 0 && k % 5 == 0).then(|| {
                let image = Pose2::try_new(t - DT_S, 5.5, 0.0).unwrap();
                let frame = FrameResult::new(image, line()).with_image_time_s(t - DT_S);
                match c {
                    Some(c) => frame.with_nav_covariance_m2(c),
                    None => frame,
                }
            });
            StepInput::new(t, pose, frame)
        })
        .collect()
}

/// Flies `inputs` open loop; the reports' debug text and the tracker's.
fn fly(tracker: &mut Tracker<'_, 3, 2048>, inputs: &[StepInput<3>]) -> Vec<String> {
    inputs
        .iter()
        .map(|i| format!("{:?}", tracker.step(i).unwrap()))
        .collect()
}

/// The route's lateral estimate at `x_c = 20 m` after the pass with `c`.
fn lateral_after(c: Option<[[f64; 2]; 2]>) -> f64 {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    fly(&mut tracker, &pass(c));
    assert!(tracker.route().accepted_count() >= 5);
    tracker.route().lateral_m(20.0).unwrap()
}

/// A covariance with eigenvalues `l1`, `l2` along the angle `theta`.
fn rotated(l1: f64, l2: f64, theta: f64) -> [[f64; 2]; 2] {
    let (s, c) = theta.sin_cos();
    [
        [l1 * c * c + l2 * s * s, (l1 - l2) * s * c],
        [(l1 - l2) * s * c, l1 * s * s + l2 * c * c],
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Below the floor (3 m, 9 m^2) every step and the tracker are bit-identical to a pass
    /// without a covariance.
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn a_covariance_below_the_floor_is_the_default(
        l1 in 0.0_f64..=9.0, ratio in 0.0_f64..=1.0, theta in -3.2_f64..3.2,
    ) {
        let mut a = Box::new(PaperBuffers::new());
        let mut b = Box::new(PaperBuffers::new());
        let (mut with, mut without) = (paper_tracker(&mut a), paper_tracker(&mut b));
        let c = rotated(l1, l1 * ratio, theta);
        prop_assert_eq!(fly(&mut with, &pass(Some(c))), fly(&mut without, &pass(None)));
        prop_assert_eq!(format!("{with:?}"), format!("{without:?}"));
    }

    /// A larger covariance moves the estimate less towards the observations (from the prior
    /// at 7.5 m towards the cable at 5.5 m).
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn a_larger_covariance_pulls_less(
        l1 in 9.0_f64..400.0, more in 0.0_f64..400.0, theta in -3.2_f64..3.2,
    ) {
        let small = lateral_after(Some(rotated(l1, 1.0, theta)));
        let large = lateral_after(Some(rotated(l1 + more, 1.0, theta)));
        prop_assert!(large >= small - 1e-9, "{l1}: {small}, {}: {large}", l1 + more);
        prop_assert!(large <= 7.5 + 1e-9);
    }
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn the_covariance_sets_the_weight() {
    let default = lateral_after(None);
    let loose = lateral_after(Some([[100.0, 0.0], [0.0, 100.0]]));
    assert!(default < 6.0, "{default}");
    assert!(loose > default + 0.03, "{loose} against {default}");
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn bad_covariances_are_refused_by_name_and_change_nothing() {
    let mut buffers = Box::new(PaperBuffers::new());
    let mut tracker = paper_tracker(&mut buffers);
    let inputs = pass(None);
    let (first, rest) = inputs.split_at(60);
    fly(&mut tracker, first);
    let before = format!("{tracker:?}");
    let next = rest.iter().find(|i| i.frame.is_some()).unwrap();
    for (c, fault) in [
        ([[f64::NAN, 0.0], [0.0, 1.0]], CovarianceFault::NonFinite),
        (
            [[1.0, 0.0], [0.0, f64::INFINITY]],
            CovarianceFault::NonFinite,
        ),
        ([[4.0, 1.0], [0.0, 4.0]], CovarianceFault::Asymmetric),
        (
            [[-4.0, 0.0], [0.0, 4.0]],
            CovarianceFault::NotPositiveSemiDefinite,
        ),
        (
            [[1.0, 3.0], [3.0, 1.0]],
            CovarianceFault::NotPositiveSemiDefinite,
        ),
    ] {
        let frame = next.frame.map(|f| f.with_nav_covariance_m2(c));
        let input = StepInput { frame, ..*next };
        assert_eq!(
            tracker.step(&input),
            Err(TrackerError::NavCovariance(fault))
        );
        assert_eq!(format!("{tracker:?}"), before);
    }
    // The same step without the bad covariance goes on as usual.
    assert!(tracker.step(next).is_ok());
}
