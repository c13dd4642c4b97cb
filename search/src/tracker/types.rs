//! What goes into and comes out of a tracker step.

use core::fmt;

use cable_detect_tiles::{CableObservation, TileGrid};
use cable_frame::{CablePoint, Pose2};
use cable_graph::{FilterOutcome, RouteError};

use super::frame_guard::FrameRefusal;
use super::nav_guard::PoseCheck;
use super::speed::SpeedRequest;

/// The tracker's mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Mode {
    /// Zig-zag inside the envelope about the estimated route.
    Search,
    /// Follow the follow segment from the last observation.
    Follow,
    /// Head back normal to the route: the vehicle is beyond the envelope by more than the
    /// return threshold.
    Return,
    /// The survey passed the end of its interval: hold until a follow-up is requested.
    Done,
}

impl Mode {
    /// The mode's name in lower case: `"search"`, `"follow"`, `"return"`, `"done"`.
    ///
    /// ```
    /// use cable_search::Mode;
    /// assert_eq!(Mode::Follow.as_str(), "follow");
    /// assert_eq!(format!("{}", Mode::Return), "return");
    /// ```
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Search => "search",
            Self::Follow => "follow",
            Self::Return => "return",
            Self::Done => "done",
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One image's classifier result, which arrives one processing period after the image was
/// taken: the tiles and the vehicle pose at which the image was taken.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameResult<const N: usize> {
    /// The vehicle pose when the image was taken (world, NED).
    pub pose_at_image: Pose2,
    /// The tiles the classifier marked as cable.
    pub tiles: TileGrid<N>,
    /// The time the image was taken, s, on the clock of [`StepInput::time_s`] (`None`:
    /// unknown, and then a re-delivery cannot be told apart and the image pose is checked
    /// against the pose history without it; module `frame_guard` of the tracker).
    pub image_time_s: Option<f64>,
    /// The navigation filter's position covariance at the image time, m^2, world
    /// north-east (`[[c_nn, c_ne], [c_en, c_ee]]`; `None`: not known, and the observation
    /// gets the configured observation sigma). It sets the observation's weight in the route
    /// graph, never above the configured sigma's (module `nav_covariance` of the tracker).
    pub nav_covariance_m2: Option<[[f64; 2]; 2]>,
}

/// One control step's input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInput<const N: usize> {
    /// The time now, s (non-decreasing from step to step).
    pub time_s: f64,
    /// The vehicle pose now (world, NED).
    pub pose: Pose2,
    /// A classifier result that arrived since the last step, if any.
    pub frame: Option<FrameResult<N>>,
    /// The navigation filter was reset at this step (a known jump of its estimate): the pose
    /// is trusted however far it moved ([`PoseCheck::Reset`]). `false` from [`Self::new`].
    pub nav_reset: bool,
}

impl<const N: usize> FrameResult<N> {
    /// The result `tiles` of the image taken at `pose_at_image`, at an unknown time, with no
    /// navigation covariance.
    #[must_use]
    pub const fn new(pose_at_image: Pose2, tiles: TileGrid<N>) -> Self {
        Self {
            pose_at_image,
            tiles,
            image_time_s: None,
            nav_covariance_m2: None,
        }
    }

    /// The same result, of the image taken at `time_s`.
    #[must_use]
    pub const fn with_image_time_s(self, time_s: f64) -> Self {
        Self {
            image_time_s: Some(time_s),
            ..self
        }
    }

    /// The same result, with the navigation filter's position covariance `c` at the image
    /// time (m^2, world north-east; [`Self::nav_covariance_m2`]).
    ///
    /// ```
    /// use cable_detect_tiles::TileGrid;
    /// use cable_frame::Pose2;
    /// use cable_search::FrameResult;
    /// let pose = Pose2::try_new(0.0, 0.0, 0.0)?;
    /// let frame = FrameResult::new(pose, TileGrid::<3>::empty())
    ///     .with_image_time_s(12.5)
    ///     .with_nav_covariance_m2([[16.0, 2.0], [2.0, 9.0]]);
    /// assert_eq!(frame.nav_covariance_m2, Some([[16.0, 2.0], [2.0, 9.0]]));
    /// # Ok::<(), cable_frame::Error>(())
    /// ```
    #[must_use]
    pub const fn with_nav_covariance_m2(self, c: [[f64; 2]; 2]) -> Self {
        Self {
            nav_covariance_m2: Some(c),
            ..self
        }
    }
}

impl<const N: usize> StepInput<N> {
    /// The input at `time_s` with the vehicle at `pose` and, if one arrived, a classifier
    /// result `frame`; no navigation reset.
    #[must_use]
    pub const fn new(time_s: f64, pose: Pose2, frame: Option<FrameResult<N>>) -> Self {
        Self {
            time_s,
            pose,
            frame,
            nav_reset: false,
        }
    }

    /// The same input with the navigation filter's reset flag set to `reset`.
    #[must_use]
    pub const fn with_nav_reset(self, reset: bool) -> Self {
        Self {
            nav_reset: reset,
            ..self
        }
    }
}

/// The guidance command.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Command {
    /// The mode that produced it.
    pub mode: Mode,
    /// Desired heading, world frame, from north towards east, rad, in `[-pi, pi]`.
    pub heading_rad: f64,
    /// Start of the active segment, cable frame (the vehicle itself while returning or
    /// holding).
    pub segment_start: CablePoint,
    /// The active waypoint, cable frame: the waypoint (Follow), the zig-zag leg's
    /// end (Search), the foot of the normal on the route (Return), the vehicle (Done).
    pub target: CablePoint,
    /// Cross-track error, m: from the active segment, positive to starboard of it (Follow,
    /// Search); the lateral offset `y_v - centre(x_v)` from the estimated route (Return);
    /// 0 (Done).
    pub cross_track_m: f64,
    /// The speed asked for: cruise, slow (following while the classifier is slow), hold
    /// (Done); module docs of the tracker, "The speed request".
    pub speed: SpeedRequest,
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StepReport {
    /// The command.
    pub command: Command,
    /// The cable-frame observation made from this step's frame result, if it was a line.
    pub observation: Option<CableObservation>,
    /// Whether the route map was re-solved in this step (an accepted run, or the final solve).
    pub route_updated: bool,
    /// What the consecutive filter did with the observation.
    pub filter: Option<FilterOutcome>,
    /// A route map refusal that the tracker absorbed (an observation beyond the route ends,
    /// full storage): guidance went on without it.
    pub route_error: Option<RouteError>,
    /// What the check of the step's pose against the speed bound found; when
    /// [`PoseCheck::Held`], the command is the last one, repeated, and nothing else changed.
    pub pose: PoseCheck,
    /// Why the step's frame result was ignored, if it was (module `frame_guard` of the
    /// tracker): then it reached neither guidance nor the route map.
    pub frame_refused: Option<FrameRefusal>,
}

/// By hand: the observation is logged as its position and bearing.
#[cfg(feature = "defmt")]
impl defmt::Format for StepReport {
    fn format(&self, f: defmt::Formatter<'_>) {
        let observation = self.observation.map(|o| (o.position(), o.bearing_rad()));
        defmt::write!(
            f,
            "StepReport {{ command: {}, observation: {}, route_updated: {}, filter: {}, route_error: {}, pose: {}, frame_refused: {} }}",
            self.command,
            observation,
            self.route_updated,
            self.filter,
            self.route_error,
            self.pose,
            self.frame_refused
        );
    }
}
