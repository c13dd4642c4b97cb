//! The speed the command asks for (module docs of the tracker, "The speed request").
//!
//! - [`SpeedRequest::Hold`] in [`Mode::Done`]: hold station, the survey is over.
//! - [`SpeedRequest::Slow`] in [`Mode::Follow`] once no classifier result has arrived for
//!   [`SpeedSettings::slow_after_s`]: the classifier is slow or stalled, and at cruise the
//!   vehicle would run off the end of the follow segment before the next result can confirm
//!   or end it.
//! - [`SpeedRequest::Cruise`] otherwise.
//!
//! The tracker asks; the vehicle's own speed controller decides what "slow" is (a step
//! down, or the slowest speed at which it still steers).

use super::error::{Field, TrackerError};
use super::settings::check;
use super::types::Mode;

/// The speed request of a command.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum SpeedRequest {
    /// The survey speed.
    Cruise,
    /// Slower: following while the classifier is slow.
    Slow,
    /// Hold station: the survey is done.
    Hold,
}

impl SpeedRequest {
    /// The request's name in lower case: `"cruise"`, `"slow"`, `"hold"`.
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Cruise => "cruise",
            Self::Slow => "slow",
            Self::Hold => "hold",
        }
    }
}

/// When the command asks to slow down.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SpeedSettings {
    /// While following, the time without a classifier result after which the command asks
    /// for [`SpeedRequest::Slow`], s (finite, positive).
    pub slow_after_s: f64,
}

impl SpeedSettings {
    /// Default: 10 s, twice the paper's 4.5 s CPU classifier period; a stall (no result for
    /// 30 s) slows the vehicle a third of the way in.
    pub const DEFAULT_SLOW_AFTER_S: f64 = 10.0;

    /// The default above.
    pub const DEFAULT: Self = Self {
        slow_after_s: Self::DEFAULT_SLOW_AFTER_S,
    };

    /// Checks the field.
    pub(super) fn validate(&self) -> Result<(), TrackerError> {
        check(
            self.slow_after_s.is_finite() && self.slow_after_s > 0.0,
            Field::SlowAfter,
        )
    }

    /// The request in `mode`, `since_frame_s` after the last classifier result.
    pub(super) fn request(&self, mode: Mode, since_frame_s: f64) -> SpeedRequest {
        match mode {
            Mode::Done => SpeedRequest::Hold,
            Mode::Follow if since_frame_s >= self.slow_after_s => SpeedRequest::Slow,
            _ => SpeedRequest::Cruise,
        }
    }
}

impl Default for SpeedSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hold_at_done_slow_in_a_long_follow_without_results_else_cruise() {
        let s = SpeedSettings::DEFAULT;
        assert_eq!(s.request(Mode::Done, 0.0), SpeedRequest::Hold);
        assert_eq!(s.request(Mode::Follow, 9.9), SpeedRequest::Cruise);
        assert_eq!(s.request(Mode::Follow, 10.0), SpeedRequest::Slow);
        assert_eq!(s.request(Mode::Search, 100.0), SpeedRequest::Cruise);
        assert_eq!(s.request(Mode::Return, 100.0), SpeedRequest::Cruise);
        assert_eq!(SpeedRequest::Slow.as_str(), "slow");
        let bad = SpeedSettings { slow_after_s: 0.0 };
        assert_eq!(
            bad.validate(),
            Err(TrackerError::InvalidConfig(Field::SlowAfter))
        );
    }
}
