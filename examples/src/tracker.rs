//! The tracker (`search::Tracker`) as an [`Autopilot`](crate::autopilot::Autopilot).

use crate::run::{Setup, SurveyOutcome};

/// Flies the initial survey and, if the scenario asks, the follow-up.
///
/// # Errors
/// A message when the tracker cannot be built.
pub fn fly_tracker(
    _setup: &Setup,
    _seed: u64,
) -> Result<(SurveyOutcome, Option<SurveyOutcome>), String> {
    Err("search::Tracker is not available yet".into())
}
