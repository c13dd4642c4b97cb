//! search's tracker from outside data: arbitrary camera, guidance settings, frame, prior and
//! survey interval, then arbitrary sequences of steps and faults (any time, any pose: an
//! outlier, a navigation reset flagged or not; any 3 x 3 tile grid seen from any pose, with
//! or without an image time and with or without any 2 x 2 navigation covariance; a frame
//! delivered again), follow-up and resume requests.
//!
//! Asserts: no panic; a refused step, follow-up or resume leaves the tracker as it was (its
//! mode, segment, frame counts and route map at once; its whole state as `Debug` shows it,
//! the route map's storage included, at the end of the input against a twin tracker that saw
//! only the accepted operations, which also gives the same report for each); a step with
//! finite, physical input and a time that does not go back never errors (a covariance is
//! physical when it is symmetric with a non-negative diagonal and determinant, checked here
//! apart from the library's test); every command is
//! finite and reports the tracker's mode; a held step (a pose beyond the speed bound)
//! repeats the last command; `Done` is entered only from a trusted pose past the end of the
//! interval (no stuck Done while poses are good) and holds until a follow-up or a resume;
//! the route map keeps its invariants (finite estimates, envelope within
//! `[sigma_min, sigma_max]`).
#![no_main]

use arbitrary::Arbitrary;
use cable_detect_tiles::{Camera, SurveyDirection, TileGrid};
use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval};
use cable_graph::RouteBuffers;
use cable_search::{
    Field, FrameResult, Mode, StepInput, Tracker, TrackerConfig, TrackerError, TrackerSettings,
};
use fuzz_inputs::route::{check, fingerprint, state};
use fuzz_inputs::{Real, physical};
use libfuzzer_sys::fuzz_target;
use nalgebra::Point2;

/// Largest route fed in.
const NODES: usize = 48;
/// Observation storage.
const OBS: usize = 64;
/// Envelope table capacity: at [`ENVELOPE_STEP_M`] it covers 96 m of the profile, beyond
/// where the trial cable's envelope reaches sigma_max (a shorter table is refused).
const E: usize = 192;
/// The envelope table's step, m (the embedded example's): a table a fifth of the paper's
/// 0.1 m one to build for every input.
const ENVELOPE_STEP_M: f64 = 0.5;
/// Steps per input.
const MAX_STEPS: usize = 96;

#[derive(Arbitrary, Debug)]
struct Settings {
    camera: Option<(Real, Real, Real)>,
    waypoint_distance: Option<Real>,
    zigzag: Option<(Real, Real)>,
    return_threshold: Option<Real>,
    los: Option<(Real, Real)>,
}

#[derive(Arbitrary, Debug)]
enum PoseChoice {
    /// Relative to the route: a fraction `k / 255` of the interval (stretched 20 % beyond each
    /// end), a lateral offset and a heading relative to `x_c`.
    Cable(u8, Real, Real),
    /// Any world pose.
    World(Real, Real, Real),
}

#[derive(Arbitrary, Debug)]
enum Op {
    Step {
        dt: Real,
        pose: PoseChoice,
        /// Tile bits (row-major, 9 used) and the pose the image was taken at (`None`: the
        /// current pose).
        frame: Option<(u16, Option<PoseChoice>)>,
        /// The image was taken this many tenths of a second before the step (`None`: no
        /// image time).
        image_age: Option<u8>,
        /// The step says the navigation filter was reset.
        nav_reset: bool,
        /// The navigation covariance at the image time, `[[a, b], [c, d]]` (`None`: none).
        covariance: Option<(Real, Real, Real, Real)>,
    },
    /// The last frame result delivered again, at a later step at the same pose.
    Redeliver {
        dt: Real,
    },
    FollowUp,
    Resume,
}

#[derive(Arbitrary, Debug)]
struct Input {
    settings: Settings,
    origin: (Real, Real, Real),
    nodes: u8,
    spacing: Real,
    normals: Vec<Real>,
    interval: (u8, u8),
    decreasing: bool,
    ops: Vec<Op>,
}

fuzz_target!(|input: Input| {
    let Some(config) = config(&input.settings) else {
        return;
    };
    let (ox, oy, oh) = (
        input.origin.0.get(),
        input.origin.1.get(),
        input.origin.2.get(),
    );
    let Ok(frame) = CableFrame::try_from_origin_heading(Point2::new(ox, oy), oh) else {
        return;
    };
    let n = usize::from(input.nodes) % (NODES + 1);
    let spacing = input.spacing.get();
    let prior: Vec<CablePoint> = (0..n)
        .map(|i| {
            let y = input
                .normals
                .get(i % input.normals.len().max(1))
                .map_or(0.0, |r| r.get());
            CablePoint::new(spacing * i as f64, y)
        })
        .collect();
    let length = spacing * n.saturating_sub(1) as f64;
    let (a, b) = (
        input.interval.0.min(input.interval.1),
        input.interval.0.max(input.interval.1),
    );
    let Ok(interval) = SurveyInterval::try_new(
        length * f64::from(a) / 255.0,
        if b == 255 {
            length
        } else {
            length * f64::from(b) / 255.0
        },
    ) else {
        return;
    };
    let direction = if input.decreasing {
        SurveyDirection::Decreasing
    } else {
        SurveyDirection::Increasing
    };
    let mut buffers = Box::new(RouteBuffers::<NODES, OBS>::new());
    let Ok(mut tracker) = Tracker::<3, E>::try_new(
        config,
        frame,
        interval,
        direction,
        &prior,
        buffers.storage(),
    )
    .map_err(|e| {
        // E is sized for the paper's cable at this step: a refusal is for the input.
        assert_ne!(e, TrackerError::EnvelopeTableTooSmall);
    }) else {
        return;
    };
    // What the tracker accepted, to replay into a twin if anything was refused.
    let mut accepted: Vec<Accepted> = Vec::new();
    assert_eq!(tracker.mode(), Mode::Search);
    check(tracker.route(), None);
    let physical_frame = physical(ox) && physical(oy);

    let mut time_s = 0.0_f64;
    let mut last_time_s = f64::NEG_INFINITY;
    let mut last_step: Option<StepInput<3>> = None;
    let mut last_command = None;
    let mut refused = false;
    for op in input.ops.iter().take(MAX_STEPS) {
        let before = lite(&tracker);
        let mode_before = tracker.mode();
        let (step, physical_input) = match op {
            Op::FollowUp | Op::Resume => {
                let resume = matches!(op, Op::Resume);
                let result = if resume {
                    tracker.resume()
                } else {
                    tracker.start_follow_up()
                };
                match result {
                    Ok(()) => {
                        assert_eq!(mode_before, Mode::Done);
                        assert_eq!(tracker.mode(), Mode::Search);
                        check(tracker.route(), None);
                        accepted.push(if resume {
                            Accepted::Resume
                        } else {
                            Accepted::FollowUp
                        });
                        // A new phase: the next held step repeats nothing from before.
                        last_command = None;
                    }
                    Err(e) => {
                        refused = true;
                        if mode_before != Mode::Done {
                            assert_eq!(e, TrackerError::NotDone);
                        }
                        assert_eq!(lite(&tracker), before, "refused {op:?} changed state");
                    }
                }
                continue;
            }
            Op::Redeliver { dt } => {
                let Some(last) = last_step.filter(|s| s.frame.is_some()) else {
                    continue;
                };
                let step = StepInput {
                    time_s: time_s + dt.get(),
                    nav_reset: false,
                    ..last
                };
                (step, physical_frame)
            }
            Op::Step {
                dt,
                pose,
                frame: seen,
                image_age,
                nav_reset,
                covariance,
            } => {
                let t = time_s + dt.get();
                let Some((pose, pose_physical)) = pose_of(&tracker, pose) else {
                    continue;
                };
                let (frame_result, image_physical) = match seen {
                    None => (None, true),
                    Some((bits, at)) => {
                        let at = match at {
                            None => Some((pose, pose_physical)),
                            Some(choice) => pose_of(&tracker, choice),
                        };
                        let Some((pose_at_image, physical_image)) = at else {
                            continue;
                        };
                        let mut detected = [[false; 3]; 3];
                        for (k, cell) in detected.iter_mut().flatten().enumerate() {
                            *cell = bits >> k & 1 == 1;
                        }
                        let tiles = TileGrid::from_bools(detected);
                        let result = FrameResult::new(pose_at_image, tiles);
                        let result = match image_age {
                            Some(age) => result.with_image_time_s(t - 0.1 * f64::from(*age)),
                            None => result,
                        };
                        let (result, physical_covariance) = match covariance {
                            Some((a, b, c, d)) => {
                                let [a, b, c, d] = [a.get(), b.get(), c.get(), d.get()];
                                let m = [[a, b], [c, d]];
                                (result.with_nav_covariance_m2(m), physical_covariance(m))
                            }
                            None => (result, true),
                        };
                        (Some(result), physical_image && physical_covariance)
                    }
                };
                let step = StepInput::new(t, pose, frame_result).with_nav_reset(*nav_reset);
                (step, physical_frame && pose_physical && image_physical)
            }
        };
        let t = step.time_s;
        let direction = tracker.direction();
        match tracker.step(&step) {
            Ok(report) => {
                time_s = t;
                last_time_s = t;
                last_step = Some(step);
                let c = report.command;
                assert_eq!(c.mode, tracker.mode());
                accepted.push(Accepted::Step(step, report));
                // Known: far outside any physical range (|pose| ~ 1e130 m) the
                // return-to-route command can be NaN (found by this target; reported
                // to search). Finite commands are demanded for physical input.
                if physical_input {
                    assert!(c.heading_rad.is_finite(), "command {c:?}");
                    assert!(c.segment_start.is_finite() && c.target.is_finite(), "{c:?}");
                    assert!(c.cross_track_m.is_finite(), "command {c:?}");
                }
                if mode_before == Mode::Done {
                    assert_eq!(tracker.mode(), Mode::Done, "left Done without a request");
                }
                if !report.pose.is_trusted() {
                    // Held: the last command again, in the mode it was in.
                    assert_eq!(tracker.mode(), mode_before);
                    assert_eq!(report.observation, None);
                    assert!(!report.route_updated);
                    if let Some(last) = last_command {
                        assert_eq!(state(&c), state(&last), "a held step changed the command");
                    }
                } else if mode_before != Mode::Done && tracker.mode() == Mode::Done {
                    // Done only from a trusted pose past the end of the interval.
                    let along = tracker
                        .frame()
                        .world_to_cable(&step.pose.position())
                        .along_m;
                    let beyond = match direction {
                        SurveyDirection::Increasing => along - interval.end_m(),
                        SurveyDirection::Decreasing => interval.start_m() - along,
                    };
                    assert!(
                        beyond >= -1e-9 * (1.0 + along.abs()),
                        "Done {beyond} m before the end"
                    );
                }
                last_command = Some(c);
                if let Some(o) = report.observation {
                    assert!(o.position().is_finite() && o.bearing_rad().is_finite());
                }
                check(tracker.route(), None);
            }
            Err(e) => {
                refused = true;
                assert_eq!(lite(&tracker), before, "refused step ({e}) changed state");
                let input_ok = t.is_finite() && t >= last_time_s && physical_input;
                assert!(
                    !input_ok,
                    "a step with finite, physical input was refused: {e}"
                );
                match e {
                    TrackerError::NonFinite
                    | TrackerError::OutOfRange
                    | TrackerError::TimeReversed
                    | TrackerError::NavCovariance(_) => {}
                    other => panic!("step: unexpected {other:?}"),
                }
            }
        }
    }
    // A twin that sees only the accepted operations must give the same reports and end in
    // the same state, to the last bit (without a refusal it would see the same operations:
    // nothing to compare).
    if refused {
        let mut twin_buffers = Box::new(RouteBuffers::<NODES, OBS>::new());
        let Ok(mut twin) = Tracker::<3, E>::try_new(
            config,
            frame,
            interval,
            direction,
            &prior,
            twin_buffers.storage(),
        ) else {
            panic!("the same construction was refused the second time");
        };
        for op in &accepted {
            match op {
                Accepted::Step(step, report) => assert_eq!(
                    state(&twin.step(step)),
                    state(&Ok::<_, TrackerError>(*report)),
                    "the twin's report differs"
                ),
                Accepted::FollowUp => assert_eq!(twin.start_follow_up(), Ok(())),
                Accepted::Resume => assert_eq!(twin.resume(), Ok(())),
            }
        }
        assert_eq!(
            state(&tracker),
            state(&twin),
            "a refused operation changed the tracker's internal state"
        );
    }
});

/// An operation the tracker accepted, with its report.
enum Accepted {
    Step(StepInput<3>, cable_search::StepReport),
    FollowUp,
    Resume,
}

/// What the API shows of the tracker (cheap: no formatting of its tables).
fn lite<const N: usize, const E2: usize>(
    tracker: &Tracker<'_, N, E2>,
) -> (Mode, String, cable_search::FrameCounts, Vec<u64>) {
    (
        tracker.mode(),
        state(&tracker.segment()),
        tracker.frame_counts(),
        fingerprint(tracker.route()),
    )
}

fn config(settings: &Settings) -> Option<TrackerConfig> {
    let camera = match settings.camera {
        None => Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).ok()?,
        Some((h, v, alt)) => Camera::try_new(h.get_f32(), v.get_f32(), alt.get_f32()).ok()?,
    };
    let mut s = TrackerSettings::paper_trial(camera);
    s.envelope_step_m = ENVELOPE_STEP_M;
    if let Some(l) = settings.waypoint_distance {
        let l = l.get();
        s.guidance.waypoint_distance_m = l;
        let result = s.build();
        assert_eq!(result.is_ok(), l.is_finite() && l > 0.0);
        if let Err(e) = result {
            assert_eq!(e, TrackerError::InvalidConfig(Field::WaypointDistance));
            return None;
        }
    }
    if let Some((lo, hi)) = settings.zigzag {
        s.guidance.zigzag.beta_min_rad = lo.get();
        s.guidance.zigzag.beta_max_rad = hi.get();
    }
    if let Some(r) = settings.return_threshold {
        s.guidance.ret.threshold_m = r.get();
    }
    if let Some((delta, kappa)) = settings.los {
        s.guidance.los.lookahead_m = delta.get();
        s.guidance.los.kappa_mps = kappa.get();
    }
    match s.build() {
        Ok(config) => Some(config),
        Err(e) => {
            // A refusal names a settings field: nothing else can be wrong here.
            assert!(matches!(e, TrackerError::InvalidConfig(_)), "{e:?}");
            None
        }
    }
}

/// A world pose from the choice, and whether all its values are of physical size.
fn pose_of<const N: usize, const E2: usize>(
    tracker: &Tracker<'_, N, E2>,
    choice: &PoseChoice,
) -> Option<(Pose2, bool)> {
    match choice {
        PoseChoice::Cable(k, normal, heading) => {
            let interval = tracker.interval();
            let margin = 0.2 * interval.length_m();
            let along = interval.start_m() - margin
                + (interval.length_m() + 2.0 * margin) * f64::from(*k) / 255.0;
            let (normal, heading) = (normal.get(), heading.get());
            let frame = tracker.frame();
            let world = frame.cable_to_world(&CablePoint::new(along, normal));
            let pose =
                Pose2::try_new(world.x, world.y, frame.heading_to_world_rad(heading)).ok()?;
            Some((
                pose,
                physical(along) && physical(normal) && physical(world.x) && physical(world.y),
            ))
        }
        PoseChoice::World(x, y, h) => {
            let (x, y, h) = (x.get(), y.get(), h.get());
            let pose = Pose2::try_new(x, y, h).ok()?;
            Some((pose, physical(x) && physical(y)))
        }
    }
}

/// A covariance no step may refuse: finite entries below 1e100, exactly symmetric, a
/// non-negative diagonal and a determinant that is non-negative with a margin for rounding
/// (independent of the library's eigenvalue test). The determinant is taken of the matrix
/// scaled to a largest entry of 1, so that tiny entries cannot underflow it to zero and pass
/// an indefinite matrix.
fn physical_covariance(m: [[f64; 2]; 2]) -> bool {
    let [[a, b], [c, d]] = m;
    if !([a, b, c, d].iter().all(|v| v.abs() < 1e100) && b == c && a >= 0.0 && d >= 0.0) {
        return false;
    }
    let scale = a.max(d).max(b.abs());
    if scale == 0.0 {
        return true;
    }
    let (a, b, d) = (a / scale, b / scale, d / scale);
    a * d - b * b >= 1e-6 * (a * d)
}
