//! cable-frame from outside data: fitting the frame to an arbitrary prior route, resampling
//! it into caller storage, and projecting arbitrary poses and body offsets.
//!
//! Asserts: no panic; a fitted frame is finite and the prior advances along it; a resample
//! fills exactly the nodes asked for, with finite, non-decreasing `x_c` from the interval's
//! start to its end and `y_c` within the prior's range; a rejected call leaves the caller's
//! storage bit for bit as it was; projections of physical inputs are finite and invert.
#![no_main]

use arbitrary::Arbitrary;
use cable_frame::{BodyOffset, CableFrame, CablePoint, Error, Pose2, SurveyInterval};
use fuzz_inputs::{Real, physical, same_bits};
use libfuzzer_sys::fuzz_target;
use nalgebra::Point2;

/// Longest prior route fed in; a longer one exercises nothing new.
const MAX_PRIOR: usize = 64;
/// Node storage the resample writes into.
const STORAGE: usize = 256;
/// A value no resample produces, to tell untouched storage from written storage.
const SENTINEL: f64 = -123_456.789;

#[derive(Arbitrary, Debug)]
enum IntervalChoice {
    /// The prior's own span.
    Prior,
    /// A sub-interval of the prior's span: fractions `a / 255` and `b / 255` of it.
    Inside(u8, u8),
    /// Any bounds (mostly rejected).
    Any(Real, Real),
}

#[derive(Arbitrary, Debug)]
struct Input {
    prior: Vec<(Real, Real)>,
    interval: IntervalChoice,
    nodes: u16,
    capacity: u16,
    pose: (Real, Real, Real),
    range_bearing: (Real, Real),
    offset: (Real, Real),
    origin: (Real, Real, Real),
}

fuzz_target!(|input: Input| {
    let prior: Vec<Point2<f64>> = input
        .prior
        .iter()
        .take(MAX_PRIOR)
        .map(|(x, y)| Point2::new(x.get(), y.get()))
        .collect();
    fit_and_resample(&input, &prior);
    project(&input, &prior);
});

fn fit_and_resample(input: &Input, prior: &[Point2<f64>]) {
    let frame = match CableFrame::fit(prior) {
        Ok(frame) => frame,
        Err(e) => {
            if prior.len() < 2 {
                assert_eq!(e, Error::TooFewPoints);
            } else if prior.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
                assert_eq!(e, Error::NonFinite);
            }
            return;
        }
    };
    assert!(prior.len() >= 2);
    assert!(frame.heading_rad().is_finite());
    assert!(frame.heading_rad().abs() <= core::f64::consts::PI + 1e-12);
    assert!(frame.origin().x.is_finite() && frame.origin().y.is_finite());
    assert!((frame.along_axis().norm() - 1.0).abs() < 1e-12);
    assert_eq!(frame.check_advances(prior), Ok(()));
    let span = frame
        .prior_interval(prior)
        .expect("the fitted prior has an interval");
    assert!(span.start_m() < span.end_m());

    let interval = match input.interval {
        IntervalChoice::Prior => Ok(span),
        IntervalChoice::Inside(a, b) => {
            let (lo, hi) = (a.min(b), a.max(b));
            let at = |k: u8| span.start_m() + span.length_m() * f64::from(k) / 255.0;
            let start = if lo == 0 { span.start_m() } else { at(lo) };
            let end = if hi == 255 { span.end_m() } else { at(hi) };
            SurveyInterval::try_new(start, end.min(span.end_m()))
        }
        IntervalChoice::Any(a, b) => SurveyInterval::try_new(a.get(), b.get()),
    };
    let Ok(interval) = interval else { return };
    assert!(interval.start_m() < interval.end_m() && interval.length_m().is_finite());

    let n = usize::from(input.nodes) % (STORAGE + 8);
    let capacity = usize::from(input.capacity) % (STORAGE + 1);
    let mut storage = [CablePoint::new(SENTINEL, SENTINEL); STORAGE];
    let before = flatten(&storage);
    let result = frame.resample_into(prior, interval, n, &mut storage[..capacity]);
    let written = match result {
        Ok(nodes) => {
            assert_eq!(nodes.len(), n);
            nodes.len()
        }
        Err(e) => {
            assert_eq!(
                flatten(&storage),
                before,
                "a rejected resample wrote storage: {e}"
            );
            match e {
                Error::TooFewNodes => assert!(n < 2),
                Error::CapacityExceeded {
                    requested,
                    capacity: c,
                } => assert!(requested == n && c == capacity && n > capacity),
                Error::IntervalOutsidePrior => {
                    assert!(interval.start_m() < span.start_m() || interval.end_m() > span.end_m())
                }
                other => panic!("unexpected resample error {other:?}"),
            }
            return;
        }
    };
    assert!(n >= 2 && n <= capacity);
    assert!(same_bits(
        &flatten(&storage)[2 * written..],
        &before[2 * written..]
    ));
    let nodes = &storage[..written];
    let (lo, hi) = prior
        .iter()
        .map(|p| frame.world_to_cable(p).normal_m)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
            (lo.min(y), hi.max(y))
        });
    let slack = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
    for node in nodes {
        assert!(node.is_finite(), "non-finite node {node:?}");
        assert!(node.normal_m >= lo - slack && node.normal_m <= hi + slack);
        assert!(node.along_m >= interval.start_m() && node.along_m <= interval.end_m());
    }
    assert!(nodes.windows(2).all(|w| w[0].along_m <= w[1].along_m));
    assert_eq!(nodes[0].along_m, interval.start_m());
    assert_eq!(nodes[written - 1].along_m, interval.end_m());

    // The fixed-capacity variant agrees with the slice variant.
    if let Ok(held) = frame.resample::<64>(prior, interval, n) {
        assert!(same_bits(&flatten(&held), &flatten(nodes)));
    } else {
        assert!(n > 64);
    }
}

fn project(input: &Input, prior: &[Point2<f64>]) {
    let (x, y, heading) = (input.pose.0.get(), input.pose.1.get(), input.pose.2.get());
    let pose = Pose2::try_new(x, y, heading);
    assert_eq!(
        pose.is_ok(),
        x.is_finite() && y.is_finite() && heading.is_finite()
    );
    let (range, bearing) = (input.range_bearing.0.get(), input.range_bearing.1.get());
    let polar = BodyOffset::from_range_bearing(range, bearing);
    match polar {
        Ok(o) => assert!(o.forward_m().is_finite() && o.starboard_m().is_finite()),
        Err(Error::NegativeLength) => assert!(range < 0.0),
        Err(e) => assert_eq!(e, Error::NonFinite),
    }
    let (f, s) = (input.offset.0.get(), input.offset.1.get());
    let cartesian = BodyOffset::try_new(f, s);
    assert_eq!(cartesian.is_ok(), f.is_finite() && s.is_finite());

    let (ox, oy, oh) = (
        input.origin.0.get(),
        input.origin.1.get(),
        input.origin.2.get(),
    );
    let given = CableFrame::try_from_origin_heading(Point2::new(ox, oy), oh);
    assert_eq!(
        given.is_ok(),
        ox.is_finite() && oy.is_finite() && oh.is_finite()
    );
    let frames = [given.ok(), CableFrame::fit(prior).ok()];
    let (Ok(pose), Ok(offset)) = (pose, cartesian) else {
        return;
    };
    for frame in frames.into_iter().flatten() {
        let point = frame.project_detection(&pose, &offset);
        let pose_c = frame.pose_to_cable(&pose);
        let polar_point = polar.map(|o| frame.project_detection(&pose, &o));
        let origin = frame.origin();
        let in_range = [x, y, f, s, origin.x, origin.y].into_iter().all(physical)
            && polar.is_ok_and(|o| physical(o.forward_m()) && physical(o.starboard_m()));
        if !in_range {
            continue;
        }
        assert!(point.is_finite(), "non-finite projection {point:?}");
        assert!(polar_point.is_ok_and(|p| p.is_finite()));
        assert!(pose_c.position.is_finite() && pose_c.heading_rad.is_finite());
        // Back to the world and into the cable frame again: the same point.
        let world = frame.cable_to_world(&point);
        let again = frame.world_to_cable(&world);
        let scale = 1.0
            + [x, y, f, s, origin.x, origin.y]
                .into_iter()
                .fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!((again.along_m - point.along_m).abs() <= 1e-9 * scale);
        assert!((again.normal_m - point.normal_m).abs() <= 1e-9 * scale);
        let h = frame.heading_to_world_rad(frame.heading_to_cable_rad(heading));
        let diff = cable_frame::wrap_angle_rad(h - heading);
        assert!(diff.abs() < 1e-6 || !heading.is_finite() || heading.abs() > 1e6);
    }
}

fn flatten(points: &[CablePoint]) -> Vec<f64> {
    points
        .iter()
        .flat_map(|p| [p.along_m, p.normal_m])
        .collect()
}
