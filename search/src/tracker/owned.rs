//! The tracker that owns its storage, and building any tracker in place.
//!
//! On a microcontroller the tracker, its envelope table and its route map's arrays are one
//! value, [`OwnedTracker`], which a `static` holds from reset: [`Tracker::idle`] is a `const
//! fn`, so the initialiser is evaluated at compile time and the value sits in `.bss`/`.data`
//! with no code run to build it. [`Tracker::restart`] then gives it a route where it lies:
//! the envelope table is integrated into its place and the prior written into the storage,
//! so no tracker, envelope or storage is ever built on the stack (building the tracker by
//! value, then moving it, takes a stack frame the size of the tracker: 16 kB for the
//! embedded program's 320-entry table, and the whole storage with owned arrays).
//!
//! Restarting checks everything first, then writes: on error the tracker is exactly as it
//! was, idle or in the middle of a survey.

use cable_detect_tiles::SurveyDirection;
use cable_frame::{CableFrame, CablePoint, SurveyInterval};
use cable_graph::{RouteBuffers, RouteMap, RouteStore};

use super::config::TrackerConfig;
use super::error::TrackerError;
use super::evidence::EvidenceSpan;
use super::frame_guard::FrameGuard;
use super::machine::{State, Tracker, check_construction, interval_within};
use super::nav_guard::NavGuard;
use super::phase::Phase;
use crate::{Ilos, IlosConfig, ReturnConfig, ReturnToRoute, ZigZag, ZigZagConfig};

/// A [`Tracker`] whose route map owns its arrays ([`RouteBuffers`]): tile grid `N`, envelope
/// table `E`, `NODES` route nodes and `OBS` observations. The same tracker as the borrowed
/// one (one implementation, generic over the storage); only where the arrays live differs.
///
/// ```
/// use cable_detect_tiles::{Camera, SurveyDirection};
/// use cable_frame::{CableFrame, CablePoint, Pose2, SurveyInterval};
/// use cable_graph::RouteBuffers;
/// use cable_search::{Mode, OwnedTracker, StepInput, TrackerError, TrackerSettings};
/// // The tracker and all its storage, built at compile time (in firmware: a `static`).
/// static mut TRACKER: OwnedTracker<3, 320, 100, 256> = OwnedTracker::idle(RouteBuffers::new());
/// let mut tracker = Box::new(OwnedTracker::<3, 320, 100, 256>::idle(RouteBuffers::new()));
/// let pose = Pose2::try_new(0.0, 7.5, 0.0)?;
/// let input = StepInput::new(0.0, pose, None);
/// assert_eq!(tracker.step(&input), Err(TrackerError::NoRoute));
///
/// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
/// let mut settings = TrackerSettings::paper_trial(camera);
/// settings.envelope_step_m = 0.5; // 260 table entries reach the end of the profile
/// let prior: Vec<CablePoint> = (0..100).map(|i| CablePoint::new(1.2 * i as f64, 7.5)).collect();
/// tracker.restart(
///     settings.build()?,
///     CableFrame::IDENTITY,
///     SurveyInterval::try_new(0.0, 118.8)?,
///     SurveyDirection::Increasing,
///     &prior,
/// )?;
/// assert_eq!(tracker.step(&input)?.command.mode, Mode::Search);
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
pub type OwnedTracker<const N: usize, const E: usize, const NODES: usize, const OBS: usize> =
    Tracker<'static, N, E, CableFrame, RouteBuffers<NODES, OBS>>;

impl<'a, const N: usize, const E: usize, S: RouteStore> Tracker<'a, N, E, CableFrame, S> {
    /// A tracker with no route yet, over `storage`, for a `static` initialiser: its steps
    /// return [`TrackerError::NoRoute`] and it is in [`Mode::Done`](super::Mode::Done)
    /// until [`Self::restart`] gives it a route in place. Its configuration is a
    /// placeholder; its route map is [`RouteMap::idle`].
    #[must_use]
    pub const fn idle(storage: S) -> Self {
        Self {
            config: TrackerConfig::IDLE,
            frame: CableFrame::IDENTITY,
            interval: IDLE_INTERVAL,
            direction: SurveyDirection::Increasing,
            route: RouteMap::idle(storage),
            // The placeholder configuration's controllers (`TrackerConfig::IDLE`).
            state: State {
                phase: Phase::Done,
                ilos: Ilos::new(IlosConfig::PLAIN_UNIT),
                zigzag: ZigZag::new(ZigZagConfig::paper_trial()),
                ret: ReturnToRoute::new(ReturnConfig::paper_trial()),
                anchor: None,
                acquisition_left: 0,
                evidence: EvidenceSpan::EMPTY,
            },
            last_time_s: f64::NEG_INFINITY,
            last_fix: (),
            nav: NavGuard::NEW,
            last_command: None,
            frames: FrameGuard::NEW,
            last_frame_time_s: f64::NEG_INFINITY,
        }
    }

    /// Makes this tracker, in place, the one [`Self::try_new`] would build from the same
    /// arguments (a survey of `interval` in `direction` over the route map of `prior`, in
    /// [`Mode::Search`](super::Mode::Search)), whatever it held before: idle, or a survey
    /// under way. The envelope table is integrated into its place and the prior written into
    /// the storage the tracker holds ([`RouteMap::restart`]); the rest is a few hundred
    /// bytes. Nothing the size of the envelope or the storage is built on the stack.
    ///
    /// # Errors
    /// Those of [`Self::try_new`]: [`TrackerError::DetectorGridMismatch`] and
    /// [`TrackerError::EnvelopeTableTooSmall`] first, then
    /// [`TrackerError::IntervalOutsideRoute`] (checked against
    /// the prior's first and last nodes before the route map's own checks, so with several
    /// faults the first one reported may differ from `try_new`'s),
    /// [`TrackerError::Route`] for the prior, the storage or the route settings. Everything
    /// is checked before anything is written: on error the tracker is exactly as it was.
    pub fn restart(
        &mut self,
        config: TrackerConfig,
        frame: CableFrame,
        interval: SurveyInterval,
        direction: SurveyDirection,
        prior: &[CablePoint],
    ) -> Result<(), TrackerError> {
        check_construction::<N, E>(&config)?;
        // The route's extent is its first and last prior node; a prior too short or not
        // finite is the route map's to refuse.
        if let (Some(first), Some(last)) = (prior.first(), prior.last())
            && prior.len() >= 2
            && first.is_finite()
            && last.is_finite()
            && !interval_within(interval, first.along_m, last.along_m)
        {
            return Err(TrackerError::IntervalOutsideRoute);
        }
        // The last check and the first write: the route map checks its own inputs before
        // it writes anything. The settings were checked when `config` was built.
        self.route.restart(
            config.route(),
            config.cable(),
            config.limits(),
            config.envelope_step_m(),
            prior,
        )?;
        self.config = config;
        self.frame = frame;
        self.interval = interval;
        self.direction = direction;
        self.state = State::start(&config);
        self.last_time_s = f64::NEG_INFINITY;
        self.last_fix = ();
        self.nav = NavGuard::NEW;
        self.last_command = None;
        self.frames = FrameGuard::NEW;
        self.last_frame_time_s = f64::NEG_INFINITY;
        Ok(())
    }
}

impl State {
    /// The state a survey starts in: Search, the controllers of `config` reset.
    pub(super) fn start(config: &TrackerConfig) -> Self {
        Self {
            phase: Phase::SEARCH,
            ilos: Ilos::new(config.ilos()),
            zigzag: ZigZag::new(config.zigzag()),
            ret: ReturnToRoute::new(config.ret()),
            anchor: None,
            acquisition_left: config.acquisition().map_or(0, |a| a.legs),
            evidence: EvidenceSpan::EMPTY,
        }
    }
}

/// The survey interval of an idle tracker, which has no route: a placeholder.
const IDLE_INTERVAL: SurveyInterval = match SurveyInterval::try_new(0.0, 1.0) {
    Ok(interval) => interval,
    // Evaluated at compile time: this arm cannot be reached at run time.
    Err(_) => panic!("[0, 1] is an interval"),
};

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_PI_4;

    /// The idle tracker's placeholders are values the checked constructors build: the
    /// placeholder configuration is a configuration like any other.
    #[test]
    fn the_idle_placeholders_pass_the_checks() {
        let idle = TrackerConfig::IDLE;
        let checked = TrackerConfig::try_from(*idle.settings()).unwrap();
        assert_eq!(checked.settings(), idle.settings());
        assert_eq!(
            (checked.zigzag(), checked.ret(), checked.route()),
            (idle.zigzag(), idle.ret(), idle.route())
        );
        let ilos = IlosConfig::try_new(1.0, 0.0)
            .and_then(|c| c.with_max_crab_rad(FRAC_PI_4))
            .unwrap();
        let plain = IlosConfig::PLAIN_UNIT;
        assert_eq!(
            (ilos.lookahead_m(), ilos.kappa_mps(), ilos.max_crab_rad()),
            (plain.lookahead_m(), plain.kappa_mps(), plain.max_crab_rad())
        );
        assert!((ilos.max_integral_offset_m() - plain.max_integral_offset_m()).abs() < 1e-15);
        assert_eq!(idle.ilos(), plain);
    }
}
