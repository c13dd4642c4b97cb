//! Closed loops on curved routes in the route frame (KP, DCC): a kinematic vehicle, the
//! prior equal to the true cable, a perfect detector, no noise.
//!
//! - An L (one 90 degree alter course, 120 m legs): the first pass inspects at least 95 %
//!   of the cable (the straight cable frame fitted to the same prior is printed beside it).
//! - The same L with nothing detected: the zig-zag runs round the bend and the vehicle,
//!   flying the commands, stays within the envelope's DCC bounds, also on the legs that
//!   cross the alter-course point.
//! - A route that doubles back (180 degrees of turn over 300 m) and a 20 m hairpin: the
//!   survey completes and follows both legs.

mod route_common;

use cable_frame::{Pose2, RouteVertex, TrackFrame};
use cable_search::{Corridor, Mode, RouteCorridor, Tracker, TrackerSettings};
use nalgebra::Point2;
use route_common::{
    Buffers, E, Loop, N, camera, fly, fly_from, fraction, inspected, length_m, node_count,
    polyline, route_tracker,
};

fn l_route() -> Vec<Point2<f64>> {
    polyline(Point2::new(0.0, 0.0), &[(120.0, 0.0), (120.0, 90.0)])
}

#[test]
#[cfg_attr(miri, ignore)] // a closed loop of thousands of steps
fn l_route_first_pass_inspects_at_least_95_percent() {
    let cable = l_route();
    let mut vertices = [RouteVertex::default(); 3];
    let mut buffers = Box::new(Buffers::new());
    let mut tracker = route_tracker(
        TrackerSettings::paper_trial(camera()),
        &cable,
        &mut vertices,
        &mut buffers,
    );
    let start = Pose2::try_new(0.0, 0.0, 0.0).unwrap();
    let flight = fly(
        &mut tracker,
        Some(&cable),
        start,
        &Loop::paper(),
        |_, _, _| {},
    );
    let seen = inspected(&cable, &flight.images);
    let figure = fraction(&seen, 0.0, 240.0);
    let (first, second) = (fraction(&seen, 0.0, 120.0), fraction(&seen, 120.0, 240.0));

    // The same world through the straight cable frame fitted to the prior.
    let mut straight_buffers = Box::new(Buffers::new());
    let mut nodes = vec![cable_frame::CablePoint::default(); node_count(length_m(&cable))];
    let mut straight = Tracker::<N, E>::from_prior(
        TrackerSettings::paper_trial(camera()).build().unwrap(),
        &cable,
        &mut nodes,
        cable_detect_tiles::SurveyDirection::Increasing,
        straight_buffers.storage(),
    )
    .unwrap();
    let straight_flight = fly(
        &mut straight,
        Some(&cable),
        start,
        &Loop::paper(),
        |_, _, _| {},
    );
    let straight_figure = fraction(&inspected(&cable, &straight_flight.images), 0.0, 240.0);

    println!(
        "L route, perfect detector, first pass: inspection {:.1} % (legs {:.1} % and {:.1} %), \
         {:.0} m flown in {:.0} s, {} accepted; straight cable frame: {:.1} %",
        100.0 * figure,
        100.0 * first,
        100.0 * second,
        flight.distance_m,
        flight.time_s,
        flight.accepted,
        100.0 * straight_figure,
    );
    assert!(flight.done, "not done after {} s", flight.time_s);
    assert!(figure >= 0.95, "inspection {figure}");
    assert!(figure > straight_figure);

    // The follow-up runs back along both legs from the updated route and envelope.
    tracker.start_follow_up().unwrap();
    let (end, _) = flight.trajectory.last().copied().unwrap();
    let back = fly_from(
        &mut tracker,
        Some(&cable),
        end,
        flight.time_s + 1.0,
        &Loop::paper(),
        |_, _, _| {},
    );
    let back_figure = fraction(&inspected(&cable, &back.images), 0.0, 240.0);
    println!(
        "L route follow-up: inspection {:.1} %, {:.0} m flown",
        100.0 * back_figure,
        back.distance_m
    );
    assert!(back.done, "follow-up not done after {} s", back.time_s);
    assert!(back_figure >= 0.95, "follow-up inspection {back_figure}");
}

#[test]
#[cfg_attr(miri, ignore)] // a closed loop of thousands of steps
fn zig_zag_round_a_bend_stays_within_the_envelope() {
    let cable = l_route();
    let mut vertices = [RouteVertex::default(); 3];
    let mut buffers = Box::new(Buffers::new());
    let mut tracker = route_tracker(
        TrackerSettings::paper_trial(camera()),
        &cable,
        &mut vertices,
        &mut buffers,
    );
    // The heading follows the command at once, so the vehicle is where the commands put
    // it, up to one step past a leg's end before the next leg is planned.
    let config = Loop {
        max_turn_rate_rad_s: None,
        ..Loop::standard()
    };
    let step_m = config.speed_mps * config.dt_s;
    let bend_kp = 120.0;
    let mut worst_excess = f64::NEG_INFINITY;
    let mut worst_at_bend = f64::NEG_INFINITY;
    let mut crossing_legs = 0;
    let mut last_segment = None;
    let start = Pose2::try_new(0.0, 0.0, 0.0).unwrap();
    let flight = fly(
        &mut tracker,
        None,
        start,
        &config,
        |tracker, pose, report| {
            let at = tracker
                .frame()
                .track_pose(pose, None)
                .unwrap()
                .pose
                .position;
            let corridor = RouteCorridor::new(tracker.route(), 0.0, 240.0);
            if report.command.mode == Mode::Search
                && let Some(centre) = corridor.centre_m(at.along_m)
            {
                let excess = (at.normal_m - centre).abs() - corridor.half_width_m(at.along_m);
                worst_excess = worst_excess.max(excess);

                if (at.along_m - bend_kp).abs() < 20.0 {
                    worst_at_bend = worst_at_bend.max(excess);
                }
            }
            let segment = tracker.segment();
            if segment != last_segment
                && let Some(s) = segment
                && (s.start().along_m - bend_kp) * (s.end().along_m - bend_kp) < 0.0
            {
                crossing_legs += 1;
            }
            last_segment = segment;
        },
    );
    println!(
        "L route, nothing detected: worst |DCC - centre| - sigma {worst_excess:.3} m \
         ({worst_at_bend:.3} m within 20 m of the bend), {crossing_legs} legs across the \
         alter course, one step {step_m} m"
    );
    assert!(flight.done, "not done after {} s", flight.time_s);
    assert!(crossing_legs >= 1, "no leg crossed the alter course");
    assert!(worst_at_bend > f64::NEG_INFINITY, "never near the bend");
    assert!(
        worst_excess <= step_m + 1e-9,
        "{worst_excess} m outside the envelope"
    );
}

/// Flies `cable` (= the prior) with the perfect detector; returns the inspection of each
/// KP range in `legs`.
fn survey(cable: &[Point2<f64>], legs: &[(f64, f64)], name: &str) -> Vec<f64> {
    let mut vertices = vec![RouteVertex::default(); cable.len()];
    let mut buffers = Box::new(Buffers::new());
    let mut tracker = route_tracker(
        TrackerSettings::paper_trial(camera()),
        cable,
        &mut vertices,
        &mut buffers,
    );
    let start = Pose2::try_new(cable[0].x, cable[0].y, 0.0).unwrap();
    let flight = fly(
        &mut tracker,
        Some(cable),
        start,
        &Loop::standard(),
        |_, _, _| {},
    );
    assert!(flight.done, "{name}: not done after {} s", flight.time_s);
    let seen = inspected(cable, &flight.images);
    let figures: Vec<f64> = legs
        .iter()
        .map(|&(from, to)| fraction(&seen, from, to))
        .collect();
    println!(
        "{name}: inspection {:.1} %, per leg {:?} %, {:.0} m flown",
        100.0 * fraction(&seen, 0.0, length_m(cable)),
        figures
            .iter()
            .map(|f| (1000.0 * f).round() / 10.0)
            .collect::<Vec<_>>(),
        flight.distance_m,
    );
    figures
}

#[test]
#[cfg_attr(miri, ignore)] // a closed loop of thousands of steps
fn a_route_that_doubles_back_is_followed_along_both_legs() {
    // North 120 m, four 45 degree alter courses to starboard 20 m apart, south 120 m: 180
    // degrees of turn over 300 m, legs 48 m apart.
    let cable = polyline(
        Point2::new(0.0, 0.0),
        &[
            (120.0, 0.0),
            (20.0, 45.0),
            (20.0, 90.0),
            (20.0, 135.0),
            (120.0, 180.0),
        ],
    );
    assert!((length_m(&cable) - 300.0).abs() < 1e-9);
    let figures = survey(&cable, &[(0.0, 120.0), (180.0, 300.0)], "doubling back");
    assert!(figures.iter().all(|f| *f >= 0.9), "{figures:?}");
}

/// North 200 m, round to starboard in three 45 degree alter courses 25 m apart, and back
/// south-south-west 200 m, closing to 15 m from the outbound leg at its end: a zig-zag
/// 13 m off the return leg comes within 3 m of the outbound one.
fn teardrop() -> Vec<Point2<f64>> {
    polyline(
        Point2::new(0.0, 0.0),
        &[
            (200.0, 0.0),
            (25.0, 45.0),
            (25.0, 90.0),
            (25.0, 135.0),
            (200.0, 193.0),
        ],
    )
}

#[test]
#[cfg_attr(miri, ignore)] // a closed loop of thousands of steps
fn a_route_that_closes_on_itself_is_followed_along_both_legs() {
    let cable = teardrop();
    let figures = survey(&cable, &[(0.0, 200.0), (275.0, 475.0)], "teardrop");
    assert!(figures.iter().all(|f| *f >= 0.9), "{figures:?}");
}

#[test]
#[cfg_attr(miri, ignore)] // a closed loop of thousands of steps
fn a_search_stays_on_the_leg_it_is_on_where_another_is_nearer() {
    // Nothing detected: the zig-zag sweeps the envelope, 14 m either side of the return
    // leg, where the outbound leg is nearer (a lookup without a hint). With its KP hint the
    // tracker stays on the return leg and finishes at the route's end.
    let cable = teardrop();
    let mut vertices = [RouteVertex::default(); 6];
    let mut buffers = Box::new(Buffers::new());
    let mut tracker = route_tracker(
        TrackerSettings::paper_trial(camera()),
        &cable,
        &mut vertices,
        &mut buffers,
    );
    let mut nearer_the_outbound_leg = 0;
    let start = Pose2::try_new(0.0, 0.0, 0.0).unwrap();
    let flight = fly(
        &mut tracker,
        None,
        start,
        &Loop::standard(),
        |tracker, pose, report| {
            let nearest = tracker
                .frame()
                .track_pose(pose, None)
                .unwrap()
                .pose
                .position;
            // A search step on the return half whose nearest leg is the outbound one.
            if report.command.mode == Mode::Search && pose.y_m() > 0.0 {
                let return_leg = report.command.segment_start.along_m > 275.0;
                if return_leg && nearest.along_m < 200.0 {
                    nearer_the_outbound_leg += 1;
                }
            }
        },
    );
    let (end_pose, _) = flight.trajectory.last().copied().unwrap();
    let end = *cable.last().unwrap();
    println!(
        "teardrop, nothing detected: done {} after {:.0} s, {:.0} m flown, {} search steps \
         where the outbound leg was the nearer, ended {:.1} m from the route's end",
        flight.done,
        flight.time_s,
        flight.distance_m,
        nearer_the_outbound_leg,
        (end_pose.position() - end).norm(),
    );
    assert!(flight.done, "not done after {} s", flight.time_s);
    assert!(
        nearer_the_outbound_leg > 0,
        "the search never came near the other leg"
    );
    // The survey ended at the route's end, not back along the outbound leg.
    assert!((end_pose.position() - end).norm() < 30.0);
}

#[test]
#[cfg_attr(miri, ignore)] // a closed loop of thousands of steps
fn a_search_round_a_hairpin_narrower_than_the_envelope_completes() {
    // Legs 20 m apart: the frame is one-to-one only 10 m into the bend's inner side, less
    // than the 14.14 m envelope. The tracker narrows its corridor there to half of that, so
    // that every zig-zag target has a world point, and the search gets round.
    let cable = polyline(
        Point2::new(0.0, 0.0),
        &[(200.0, 0.0), (20.0, 90.0), (200.0, 180.0)],
    );
    let mut vertices = [RouteVertex::default(); 4];
    let mut buffers = Box::new(Buffers::new());
    let mut tracker = route_tracker(
        TrackerSettings::paper_trial(camera()),
        &cable,
        &mut vertices,
        &mut buffers,
    );
    let start = Pose2::try_new(0.0, 0.0, 0.0).unwrap();
    let flight = fly(&mut tracker, None, start, &Loop::standard(), |_, _, _| {});
    let (end_pose, _) = flight.trajectory.last().copied().unwrap();
    println!(
        "hairpin 20 m wide, nothing detected: done {} after {:.0} s, {:.0} m flown, ended \
         {:.1} m from the route's end",
        flight.done,
        flight.time_s,
        flight.distance_m,
        (end_pose.position() - cable[3]).norm(),
    );
    assert!(flight.done, "not done after {} s", flight.time_s);
    assert!((end_pose.position() - cable[3]).norm() < 30.0);
}
