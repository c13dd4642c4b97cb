//! The tracker: one object that turns each control step's pose, time and (sometimes) camera
//! frame result into a guidance command, and keeps the route map current.
//!
//! # One camera frame, end to end
//!
//! 1. A frame result carries the tiles and the pose **at which the image was taken**; the
//!    observation is projected with that pose, not the current one (detect-tiles:
//!    [`BodyObservation::to_cable`](detect_tiles::BodyObservation::to_cable)).
//! 2. A line detection switches to [`Mode::Follow`] and sets the look-ahead segment from
//!    the observation to the waypoint `L_wp` ahead, `x_wp = x_obs + L_wp cos(beta)`,
//!    `y_wp = y_obs + L_wp sin(beta)`; LOS ([`Ilos`](crate::Ilos), plain LOS with
//!    `kappa = 0`) steers along it.
//! 3. The observation enters the route map's consecutive filter; an accepted run re-solves
//!    the map ([`StepReport::route_updated`]).
//! 4. Frames without a line keep the current segment. When the vehicle's along-segment
//!    progress passes its end without a new detection, the run ends
//!    ([`RouteMap::end_run`](cable_graph::RouteMap::end_run); accepted observations were
//!    solved for as they came, so nothing needs re-solving) and the tracker searches:
//!    zig-zag legs ([`ZigZag`](crate::ZigZag)) inside the envelope about the estimated
//!    route, through [`RouteCorridor`], the route map as a [`Corridor`](crate::Corridor).
//! 5. Beyond the envelope by more than the return threshold, in any mode but Done: return
//!    normal to the route ([`ReturnToRoute`](crate::ReturnToRoute)); once back inside the
//!    envelope, search again. A follow that ran away (after a false detection) ends its run.
//!    Detections made while returning still reach the filter, but do not steer: the vehicle
//!    is where the cable cannot physically be.
//! 6. Past the end of the planned interval in the survey direction: a final solve, then
//!    [`Mode::Done`], which holds (heading kept, target the vehicle itself) until
//!    [`Tracker::start_follow_up`] reverses the direction and starts a survey from the
//!    updated route and envelope, in Search mode from wherever the vehicle is.
//!
//! Outside the corridor's along range (a follow-up starts just past its end) no zig-zag leg
//! can be planned; the vehicle then heads for the estimated route `L_wp` ahead.
//!
//! # Failure behaviour
//!
//! Configuration is validated once ([`TrackerConfig`], [`Tracker::try_new`]). A step checks
//! its input first (non-finite or reversed time, a pose or observation that overflows) and
//! changes nothing on error; after that nothing fails: a route map refusal (an observation
//! beyond the route ends, full storage) is reported in [`StepReport::route_error`] and
//! guidance goes on. A step never panics and never allocates.

mod config;
mod corridor;
mod error;
mod machine;
mod types;

pub use config::TrackerConfig;
pub use corridor::RouteCorridor;
pub use error::TrackerError;
pub use machine::Tracker;
pub use types::{Command, FrameResult, Mode, StepInput, StepReport};
