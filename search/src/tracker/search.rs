//! The Search phase's command: fly the current leg, and plan the next when it is used up
//! (the local search about the anchor, the acquisition sweep, the paper's zig-zag, and the
//! fallbacks outside the corridor's along range).

use cable_catenary::Envelope;
use cable_detect_tiles::SurveyDirection;
use cable_frame::{CablePoint, TrackPose};
use cable_graph::{RouteStorage, RouteStore};

use super::config::TrackerConfig;
use super::local::LocalCorridor;
use super::machine::{State, direct, steer_command};
use super::route_corridor::RouteCorridor;
use super::types::{Command, Mode};
use crate::clamp::clamp_f64;
use crate::{Corridor, LosOutput, PathSegment};

/// What the search reads of the tracker in one step.
#[derive(Clone, Copy, Debug)]
pub(super) struct Context<'c, 'm, 'a, const E: usize, S = RouteStorage<'a>> {
    /// The route map's corridor over the survey interval, built once per step.
    pub corridor: &'c RouteCorridor<'m, 'a, E, S>,
    /// The route map's catenary envelope.
    pub envelope: &'c Envelope<E>,
    /// The route map's accepted observations.
    pub accepted: usize,
    pub config: &'c TrackerConfig,
    /// The vehicle located in the frame: every command's heading is turned into the world
    /// through its tangent and rates ([`TrackPose::heading_to_world_rad`]).
    pub at: TrackPose,
    pub direction: SurveyDirection,
}

impl State {
    /// Zig-zag inside the envelope: follow the current leg, plan the next when it is used
    /// up. Outside the corridor's along range (before its start, or in the last micrometre
    /// of it) no leg can be planned; the vehicle then heads for the route `L_wp` ahead.
    /// Returns the command and the Search phase's new data (the leg, whether it is an
    /// acquisition leg).
    pub(super) fn search<const E: usize, S: RouteStore>(
        &mut self,
        context: &Context<'_, '_, '_, E, S>,
        segment: Option<PathSegment>,
        acquisition_leg: bool,
        position: CablePoint,
        dt_s: f64,
    ) -> (Command, Option<PathSegment>, bool) {
        let current = segment.and_then(|segment| {
            let out = self.ilos.steer(&segment, position, dt_s).ok()?;
            (out.remaining_m >= 0.0).then_some((segment, out))
        });
        if let Some((segment, out)) = current {
            let command = search_command(&context.at, &segment, &out);
            return (command, Some(segment), acquisition_leg);
        }
        if acquisition_leg {
            // Completed, not interrupted by a detection or a return: it counts.
            self.acquisition_left = self.acquisition_left.saturating_sub(1);
        }
        let (planned, acquisition_leg) = self.plan_leg(context, position);
        let steered = planned.and_then(|segment| {
            let out = self.ilos.steer(&segment, position, dt_s).ok()?;
            Some((segment, out))
        });
        let command = match steered {
            Some((segment, out)) => search_command(&context.at, &segment, &out),
            // Only for positions so large that no segment can be formed about them.
            None => {
                let d = context.direction.sign();
                let ahead = CablePoint::new(position.along_m + d, position.normal_m);
                direct(&context.at, Mode::Search, position, ahead)
            }
        };
        (command, planned, acquisition_leg)
    }

    /// The next leg from `position`, and whether it is an acquisition leg.
    fn plan_leg<const E: usize, S: RouteStore>(
        &mut self,
        context: &Context<'_, '_, '_, E, S>,
        position: CablePoint,
    ) -> (Option<PathSegment>, bool) {
        let corridor = context.corridor;
        let config = context.config;
        let direction = context.direction;
        let (first, last) = corridor.along_range();
        // A vehicle just outside the range (a survey starts at its first node, navigation
        // noise puts it a little before; a follow-up starts past the end) zig-zags at once:
        // the leg is planned from the nearest point of the range and flown from the vehicle.
        // Without that improvement no leg can be planned there, and it flies `L_wp` ahead.
        let along = if config.zigzag_at_once() {
            clamp_f64(position.along_m, first, last)
        } else {
            position.along_m
        };
        let from = CablePoint::new(along, position.normal_m);
        let trust = config.local_search_m();
        let local = self
            .anchor
            .filter(|_| trust > 0.0)
            .and_then(|a| LocalCorridor::new(corridor, context.envelope, a, trust))
            .filter(|l| l.applies_at(from.along_m));
        if let Some(l) = &local
            && let Ok(leg) = self
                .zigzag
                .next_leg(l, context.envelope.limits(), from, direction)
            && let Ok(segment) = PathSegment::try_new(position, leg.end)
        {
            return (Some(segment), false);
        }
        // Past the trusted distance: the tentative centre is dropped for good.
        self.anchor = None;
        // Acquisition: nothing seen yet, so the cable the vehicle passes before finding it
        // is lost to this pass; the first legs cross the envelope steeply.
        if let Some(beta) = config.acquisition().map(|a| a.beta_rad)
            && self.acquisition_left > 0
            && context.accepted == 0
            && let Ok(leg) = self
                .zigzag
                .next_leg_at_angle(corridor, from, direction, beta)
            && let Ok(segment) = PathSegment::try_new(position, leg.end)
        {
            return (Some(segment), true);
        }
        if let Ok(leg) = self
            .zigzag
            .next_leg(corridor, context.envelope.limits(), from, direction)
            && let Ok(segment) = PathSegment::try_new(position, leg.end)
        {
            return (Some(segment), false);
        }
        let d = direction.sign();
        let along = clamp_f64(
            position.along_m + d * config.waypoint_distance_m(),
            first,
            last,
        );
        let normal = corridor.centre_m(along).unwrap_or(position.normal_m);
        let target = CablePoint::new(along, normal);
        let approach = PathSegment::try_new(position, target)
            .or_else(|_| {
                let ahead = CablePoint::new(
                    position.along_m + d * config.waypoint_distance_m(),
                    position.normal_m,
                );
                PathSegment::try_new(position, ahead)
            })
            .ok();
        (approach, false)
    }
}

fn search_command(at: &TrackPose, segment: &PathSegment, out: &LosOutput) -> Command {
    steer_command(at, Mode::Search, segment, out)
}
