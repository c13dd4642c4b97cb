//! Navigation faults: which poses the tracker trusts, and when the end of the interval is
//! reached.
//!
//! # The speed bound
//!
//! A pose is *consistent* with an earlier one at time `t0` when it lies within
//! `v_max (t - t0) + m` of it, `v_max` the vehicle's largest speed over ground
//! ([`NavigationSettings::max_speed_mps`]) and `m` a margin for the navigation filter's own
//! noise ([`NavigationSettings::jump_margin_m`]). The rule, at each step:
//!
//! 1. The first step, and a step whose [`StepInput::nav_reset`](super::StepInput::nav_reset)
//!    says the navigation filter was reset, are trusted as they are.
//! 2. A pose consistent with the last *trusted* pose is trusted.
//! 3. Otherwise it is a *candidate* for a new place: it continues the candidate run when it
//!    is consistent with the run's last pose, else it starts a new run. When the run reaches
//!    [`NavigationSettings::confirm_poses`] poses, the navigation has confirmed the new place
//!    and the pose is trusted ([`PoseCheck::Confirmed`]); before that the step is held
//!    ([`PoseCheck::Held`]): the tracker repeats its last command and changes nothing but this
//!    check's own state and the time.
//!
//! A single bad fix (a USBL outlier) is therefore never trusted: the next good pose is
//! consistent with the last trusted one again (rule 2) and the run is dropped. A jump that the
//! filter really made (a reset it did not report) is followed after `confirm_poses` steps.
//!
//! # The end of the interval
//!
//! A survey is [`Done`](super::Mode::Done) only once the vehicle has stayed past the end of
//! its interval while flying [`NavigationSettings::done_distance_m`]: the distance is summed
//! over consecutive trusted steps past the end (the first counts its distance beyond the
//! end, each later one the distance from the last trusted pose), and a trusted step before
//! the end starts it again; a held step adds nothing. [`Tracker::resume`](super::Tracker::resume) leaves Done and carries the survey on.

use cable_frame::nalgebra::Point2;

use super::error::{Field, TrackerError};
use super::settings::check;

/// The navigation-fault settings (module `nav_guard` of the tracker: the speed bound and the
/// end of the interval).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct NavigationSettings {
    /// The largest speed over ground the vehicle can make, m/s (finite, positive): surge
    /// plus current, with room to spare.
    pub max_speed_mps: f64,
    /// The margin of the speed bound for the navigation filter's noise, m (finite,
    /// non-negative).
    pub jump_margin_m: f64,
    /// Consecutive consistent poses at a new place after which a jump is trusted (at least 1;
    /// 1 trusts every jump at once).
    pub confirm_poses: u32,
    /// The distance the vehicle must fly past the end of the interval before the survey is
    /// done, m (finite, non-negative; 0 is the first trusted step past the end).
    pub done_distance_m: f64,
}

impl NavigationSettings {
    /// Default speed bound, m/s: three times a survey AUV's usual 1 m/s, far above the trial
    /// vehicle's 0.2 m/s and any current it flies in.
    pub const DEFAULT_MAX_SPEED_MPS: f64 = 3.0;

    /// Default margin, m: ten times the trial's 0.5 m navigation standard deviation.
    pub const DEFAULT_JUMP_MARGIN_M: f64 = 5.0;

    /// Default confirmation: five consistent poses (one second at the trial's 5 Hz).
    pub const DEFAULT_CONFIRM_POSES: u32 = 5;

    /// Default distance past the end before Done, m: none, the first trusted step past the
    /// end, as before this check existed. The speed bound already keeps a single bad fix
    /// from ending a survey; a mission that also fears a reset past the end sets a metre or
    /// two (in the simulated field trial 1 m moves no fault figure beyond its seed noise).
    pub const DEFAULT_DONE_DISTANCE_M: f64 = 0.0;

    /// The defaults above.
    pub const DEFAULT: Self = Self {
        max_speed_mps: Self::DEFAULT_MAX_SPEED_MPS,
        jump_margin_m: Self::DEFAULT_JUMP_MARGIN_M,
        confirm_poses: Self::DEFAULT_CONFIRM_POSES,
        done_distance_m: Self::DEFAULT_DONE_DISTANCE_M,
    };

    /// Checks every field, naming the first one out of its range.
    pub(super) fn validate(&self) -> Result<(), TrackerError> {
        check(
            self.max_speed_mps.is_finite() && self.max_speed_mps > 0.0,
            Field::MaxSpeed,
        )?;
        check(
            self.jump_margin_m.is_finite() && self.jump_margin_m >= 0.0,
            Field::JumpMargin,
        )?;
        check(self.confirm_poses >= 1, Field::ConfirmPoses)?;
        check(
            self.done_distance_m.is_finite() && self.done_distance_m >= 0.0,
            Field::DoneDistance,
        )
    }
}

impl Default for NavigationSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// What the step's pose check found (module `nav_guard` of the tracker).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum PoseCheck {
    /// Consistent with the last trusted pose (or the first step).
    Trusted,
    /// Trusted because the caller reported a navigation filter reset.
    Reset,
    /// A jump that the navigation confirmed with `confirm_poses` consistent poses.
    Confirmed,
    /// Not trusted: the last command is held. `poses` is the length of the run of
    /// consistent poses at the new place so far.
    Held {
        /// Consistent poses at the new place so far (fewer than `confirm_poses`).
        poses: u32,
    },
}

impl PoseCheck {
    /// Whether the step's pose was used.
    #[must_use]
    pub const fn is_trusted(self) -> bool {
        !matches!(self, Self::Held { .. })
    }
}

/// A pose and its time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Fix {
    pub(super) position: Point2<f64>,
    pub(super) time_s: f64,
}

/// The check's state: the last trusted pose, the candidate run, the distance past the end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct NavGuard {
    trusted: Option<Fix>,
    /// The last pose of the candidate run and its length.
    candidate: Option<(Fix, u32)>,
    /// Distance flown past the end of the interval, over consecutive trusted steps, m (`None`
    /// before the end).
    past_end_m: Option<f64>,
}

/// The check of one step, to be committed once the step is known to go on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Verdict {
    pub(super) check: PoseCheck,
    /// The distance from the last trusted pose, m (0 at the first step and after a reset).
    pub(super) moved_m: f64,
    next: NavGuard,
}

impl NavGuard {
    /// Nothing trusted yet.
    pub(super) const NEW: Self = Self {
        trusted: None,
        candidate: None,
        past_end_m: None,
    };

    /// The check of a pose at `position`, `time_s` (changes nothing; see
    /// [`Self::commit`]).
    pub(super) fn assess(
        &self,
        settings: &NavigationSettings,
        position: Point2<f64>,
        time_s: f64,
        reset: bool,
    ) -> Verdict {
        let fix = Fix { position, time_s };
        let trust = |check, moved_m| Verdict {
            check,
            moved_m,
            next: Self {
                trusted: Some(fix),
                candidate: None,
                past_end_m: self.past_end_m,
            },
        };
        let Some(last) = self.trusted.filter(|_| !reset) else {
            let check = if reset {
                PoseCheck::Reset
            } else {
                PoseCheck::Trusted
            };
            return trust(check, 0.0);
        };
        let moved_m = (position - last.position).norm();
        if reachable(settings, fix.time_s - last.time_s, moved_m) {
            return trust(PoseCheck::Trusted, moved_m);
        }
        let poses = match self.candidate {
            Some((c, n)) if consistent(settings, &c, &fix) => n.saturating_add(1),
            _ => 1,
        };
        if poses >= settings.confirm_poses {
            return trust(PoseCheck::Confirmed, 0.0);
        }
        Verdict {
            check: PoseCheck::Held { poses },
            moved_m,
            next: Self {
                candidate: Some((fix, poses)),
                ..*self
            },
        }
    }

    /// The time of the last held step, s (minus infinity if the last step was trusted): a
    /// later step may not come before it.
    pub(super) fn held_time_s(&self) -> f64 {
        self.candidate
            .map_or(f64::NEG_INFINITY, |(fix, _)| fix.time_s)
    }

    /// Keeps the state of `verdict`.
    pub(super) fn commit(&mut self, verdict: &Verdict) {
        *self = verdict.next;
    }

    /// Whether the survey has reached its end: the vehicle is past the end by `beyond_m`
    /// (`None` before it) and has flown `done_distance_m` past it over consecutive trusted
    /// steps: the first step past the end counts its distance beyond the end, each later one
    /// the distance it moved (`moved_m`).
    pub(super) fn stayed_past_end(
        &mut self,
        beyond_m: Option<f64>,
        moved_m: f64,
        done_distance_m: f64,
    ) -> bool {
        self.past_end_m = match (beyond_m, self.past_end_m) {
            (None, _) => None,
            (Some(beyond_m), None) => Some(beyond_m),
            (Some(_), Some(flown_m)) => Some(flown_m + moved_m),
        };
        self.past_end_m
            .is_some_and(|flown_m| flown_m >= done_distance_m)
    }

    /// Forgets the distance past the end (a survey resumed or started again).
    pub(super) fn restart_end(&mut self) {
        self.past_end_m = None;
    }
}

/// Whether `later` lies within the speed bound of `earlier`.
fn consistent(settings: &NavigationSettings, earlier: &Fix, later: &Fix) -> bool {
    reachable(
        settings,
        later.time_s - earlier.time_s,
        (later.position - earlier.position).norm(),
    )
}

/// Whether a move of `distance_m` in `dt_s` lies within the speed bound:
/// `distance <= v_max max(dt, 0) + jump_margin`.
fn reachable(settings: &NavigationSettings, dt_s: f64, distance_m: f64) -> bool {
    let reach_m = settings.max_speed_mps * libm::fmax(dt_s, 0.0) + settings.jump_margin_m;
    distance_m <= reach_m
}

/// Whether `a` and `b` lie within the speed bound of each other, whichever came first.
pub(super) fn within_reach(settings: &NavigationSettings, a: &Fix, b: &Fix) -> bool {
    let dt_s = libm::fabs(a.time_s - b.time_s);
    let reach_m = settings.max_speed_mps * dt_s + settings.jump_margin_m;
    (a.position - b.position).norm() <= reach_m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> NavigationSettings {
        NavigationSettings::DEFAULT
    }

    fn at(x: f64) -> Point2<f64> {
        Point2::new(x, 0.0)
    }

    #[test]
    fn a_single_outlier_is_held_and_the_next_good_pose_trusted() {
        let s = settings();
        let mut g = NavGuard::NEW;
        let v = g.assess(&s, at(0.0), 0.0, false);
        assert_eq!(v.check, PoseCheck::Trusted);
        g.commit(&v);
        let v = g.assess(&s, at(100.0), 0.2, false);
        assert_eq!(v.check, PoseCheck::Held { poses: 1 });
        g.commit(&v);
        let v = g.assess(&s, at(0.1), 0.4, false);
        assert_eq!(v.check, PoseCheck::Trusted);
        assert!((v.moved_m - 0.1).abs() < 1e-12);
    }

    #[test]
    fn a_jump_is_trusted_after_the_confirming_poses_or_at_once_on_a_reset() {
        let s = settings();
        let mut g = NavGuard::NEW;
        g.commit(&g.assess(&s, at(0.0), 0.0, false));
        for k in 1..s.confirm_poses {
            let v = g.assess(&s, at(100.0), 0.2 * f64::from(k), false);
            assert_eq!(v.check, PoseCheck::Held { poses: k });
            g.commit(&v);
        }
        let v = g.assess(&s, at(100.0), 1.0, false);
        assert_eq!(v.check, PoseCheck::Confirmed);
        g.commit(&v);
        assert_eq!(
            g.assess(&s, at(100.1), 1.2, false).check,
            PoseCheck::Trusted
        );
        let v = g.assess(&s, at(-500.0), 1.4, true);
        assert_eq!(v.check, PoseCheck::Reset);
    }

    #[test]
    fn the_end_needs_the_done_distance_past_it() {
        let mut g = NavGuard::NEW;
        assert!(!g.stayed_past_end(Some(0.1), 50.0, 1.0));
        assert!(!g.stayed_past_end(Some(0.7), 0.6, 1.0));
        assert!(!g.stayed_past_end(None, 0.6, 1.0));
        assert!(!g.stayed_past_end(Some(0.2), 0.6, 1.0));
        assert!(!g.stayed_past_end(Some(0.8), 0.6, 1.0));
        assert!(g.stayed_past_end(Some(1.4), 0.6, 1.0));
        let mut g = NavGuard::NEW;
        assert!(g.stayed_past_end(Some(0.0), 0.0, 0.0));
    }

    #[test]
    fn settings_out_of_range_are_named() {
        let mut s = settings();
        s.max_speed_mps = 0.0;
        assert_eq!(
            s.validate(),
            Err(TrackerError::InvalidConfig(Field::MaxSpeed))
        );
        let mut s = settings();
        s.jump_margin_m = f64::NAN;
        assert_eq!(
            s.validate(),
            Err(TrackerError::InvalidConfig(Field::JumpMargin))
        );
        let mut s = settings();
        s.confirm_poses = 0;
        assert_eq!(
            s.validate(),
            Err(TrackerError::InvalidConfig(Field::ConfirmPoses))
        );
        let mut s = settings();
        s.done_distance_m = -1.0;
        assert_eq!(
            s.validate(),
            Err(TrackerError::InvalidConfig(Field::DoneDistance))
        );
    }
}
