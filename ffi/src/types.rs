//! The `#[repr(C)]` values that cross the boundary: points, poses, frames, commands,
//! reports and route nodes. Flags are bytes (0 is off, anything else on) and enumerations
//! are `uint32_t` constants, so that no bit pattern C can write is invalid in Rust.

use crate::status::ct_status;

/// Tiles per side of the classifier grid the C API takes: the paper's 3 x 3.
pub const CT_TILE_GRID_SIZE: usize = 3;

/// Mode: zig-zag inside the envelope about the estimated route.
pub const CT_MODE_SEARCH: u32 = 0;
/// Mode: follow the follow segment from the last observation.
pub const CT_MODE_FOLLOW: u32 = 1;
/// Mode: head back normal to the route: the vehicle is beyond the envelope by more than the
/// return threshold.
pub const CT_MODE_RETURN: u32 = 2;
/// Mode: the survey passed the end of its interval: hold until a follow-up is requested.
pub const CT_MODE_DONE: u32 = 3;

/// Filter outcome: no observation this step.
pub const CT_FILTER_NONE: u32 = 0;
/// Filter outcome: the observation continues a run that is still shorter than `N_obs`:
/// stored, not yet used by the map.
pub const CT_FILTER_PENDING: u32 = 1;
/// Filter outcome: the run is accepted (it just reached `N_obs`, or it already had): all its
/// observations are associated with nodes and the map was re-solved.
pub const CT_FILTER_ACCEPTED: u32 = 2;
/// Filter outcome: the observation starts a new run. A pending run it breaks is dropped: an
/// isolated detection never reaches the map.
pub const CT_FILTER_NEW_RUN: u32 = 3;

/// Speed request: the survey speed (also what a zero-initialised command says).
pub const CT_SPEED_CRUISE: u32 = 0;
/// Speed request: slower, following while the classifier is slow (no result for the
/// tracker's `slow_after_s`, 10 s by default).
pub const CT_SPEED_SLOW: u32 = 1;
/// Speed request: hold station, the survey is done.
pub const CT_SPEED_HOLD: u32 = 2;

/// Frame: used (or no frame arrived).
pub const CT_FRAME_USED: u32 = 0;
/// Frame ignored: the same image time as the last frame used (a re-delivery).
pub const CT_FRAME_DUPLICATE: u32 = 1;
/// Frame ignored: an image time earlier than the last frame used (it arrived after a newer
/// one).
pub const CT_FRAME_OUT_OF_ORDER: u32 = 2;
/// Frame ignored: its image pose is farther from where the vehicle was at the image time
/// than the vehicle can have moved.
pub const CT_FRAME_IMAGE_POSE_FAR: u32 = 3;

/// A point in local metres: north and east of the caller's origin (world, NED).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ct_point {
    /// North, m.
    pub north_m: f64,
    /// East, m.
    pub east_m: f64,
}

/// A vehicle pose in local metres (world, NED).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ct_pose {
    /// North, m.
    pub north_m: f64,
    /// East, m.
    pub east_m: f64,
    /// Heading from north towards east, rad.
    pub heading_rad: f64,
}

/// One image's classifier result, which arrives one processing period after the image was
/// taken: the tiles and the vehicle pose at which the image was taken, and optionally the
/// image's time and the navigation's covariance then. Zero-initialise it (`ct_frame f = {0};`)
/// and set what you have: the optional fields are off at zero.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ct_frame {
    /// The vehicle pose when the image was taken (world, NED).
    pub pose_at_image: ct_pose,
    /// The tiles the classifier marked as cable, `tiles[row][col]`, row 0 at the top of the
    /// image (the most forward), column 0 at its left (the most to port); 0 is no cable,
    /// anything else cable.
    pub tiles: [[u8; CT_TILE_GRID_SIZE]; CT_TILE_GRID_SIZE],
    /// Non-zero if `image_time_s` holds the image's time; 0 (the default): unknown, and then
    /// a re-delivered or out-of-order frame cannot be told apart.
    pub has_image_time: u8,
    /// Non-zero if `nav_covariance_m2` holds the navigation's covariance at the image time;
    /// 0 (the default): the observation gets the configured `observation_sigma_m`.
    pub has_nav_covariance: u8,
    /// The time the image was taken, s, on the clock of the step's time (read if
    /// `has_image_time`; must be finite).
    pub image_time_s: f64,
    /// The navigation filter's position covariance at the image time, m^2, world
    /// north-east, `{{c_nn, c_ne}, {c_en, c_ee}}` (read if `has_nav_covariance`): finite,
    /// symmetric and positive semi-definite, else the step returns a `CT_NAV_COVARIANCE_*`
    /// status. It sets the observation's sigma to `sqrt(max(observation_sigma_m^2,
    /// lambda_max))`.
    pub nav_covariance_m2: [[f64; 2]; 2],
}

/// One control step's input besides the frame, for `ct_tracker_step_input`.
/// Zero-initialise it and set the time and the pose: the flags are off at zero.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ct_step_input {
    /// The time now, s (non-decreasing from step to step).
    pub time_s: f64,
    /// The vehicle pose now (world, NED).
    pub pose: ct_pose,
    /// Non-zero if the navigation filter was reset at this step (a known jump of its
    /// estimate): the pose is trusted however far it moved. 0 (the default): a jump beyond
    /// the speed bound is held until the navigation confirms it.
    pub nav_reset: u8,
}

/// The guidance command.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ct_command {
    /// The mode that produced it (`CT_MODE_*`).
    pub mode: u32,
    /// Desired heading, world frame, from north towards east, rad, in `[-pi, pi]`.
    pub heading_rad: f64,
    /// Start of the active segment, world (the vehicle itself while returning or holding).
    pub segment_start: ct_point,
    /// The active waypoint, world: the waypoint (Follow), the zig-zag leg's end (Search),
    /// the foot of the normal on the route (Return), the vehicle (Done).
    pub target: ct_point,
    /// Cross-track error, m: from the active segment, positive to starboard of it (Follow,
    /// Search); the lateral offset from the estimated route (Return); 0 (Done).
    pub cross_track_m: f64,
    /// The speed asked for (`CT_SPEED_*`): cruise, slow (following while the classifier is
    /// slow), hold (Done).
    pub speed: u32,
}

/// What one step did.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ct_report {
    /// The command.
    pub command: ct_command,
    /// 1 if this step's frame result was a line, and `observation` holds it; else 0.
    pub has_observation: u8,
    /// 1 if the route map was re-solved in this step (an accepted run, or the final solve).
    pub route_updated: u8,
    /// The observation made from this step's frame result, world (valid if
    /// `has_observation`).
    pub observation: ct_point,
    /// What the consecutive filter did with the observation (`CT_FILTER_*`).
    pub filter: u32,
    /// Observations in the run so far (`CT_FILTER_PENDING` and `CT_FILTER_ACCEPTED`), else 0.
    pub run_len: u32,
    /// A route map refusal that the tracker absorbed (an observation beyond the route ends,
    /// full storage): guidance went on without it. `CT_OK` if none.
    pub route_error: ct_status,
    /// Why this step's frame was ignored (`CT_FRAME_*`; `CT_FRAME_USED` if it was not, or
    /// none arrived): an ignored frame reaches neither guidance nor the route map.
    pub frame_refused: u32,
    /// 1 if this step's pose was not trusted (beyond the speed bound, not confirmed): the
    /// command is the last one, repeated; else 0.
    pub pose_held: u8,
}

/// One node of the route map: the prior, the estimate, and the envelope.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ct_route_node {
    /// The node's distance along the route from the cable frame's origin, m.
    pub along_m: f64,
    /// The prior node, world (for a follow-up survey: the previous survey's estimate).
    pub prior: ct_point,
    /// The current estimate, world.
    pub estimate: ct_point,
    /// The envelope's half-width at the node: `sigma(d)` of its along-distance to the
    /// nearest accepted observation, `sigma_max` without one, m.
    pub sigma_m: f64,
    /// Lateral marginal standard deviation of the estimate, m.
    pub marginal_std_m: f64,
}
