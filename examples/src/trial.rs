//! One seed's trial: the tracker's initial (and follow-up) survey and the lawnmower, in
//! the same world, each on its own random streams of the same seed.

use std::time::Instant;

use cable_detect_tiles::SurveyDirection;

use crate::mower::LawnmowerPilot;
use crate::run::{Setup, Streams, Trial, fly, start_vehicle};
use crate::scenario::Direction;
use crate::tracker;

/// The survey direction in detect-tiles' terms.
pub fn direction(d: Direction) -> SurveyDirection {
    match d {
        Direction::Increasing => SurveyDirection::Increasing,
        Direction::Decreasing => SurveyDirection::Decreasing,
    }
}

/// Runs every survey the scenario asks for, with `seed`.
///
/// # Errors
/// A message when a pilot cannot be built.
pub fn run_trial(setup: &Setup, seed: u64) -> Result<Trial, String> {
    let started = Instant::now();
    let (initial, follow_up) = match tracker::fly_tracker(setup, seed) {
        Ok((i, f)) => (Some(i), f),
        Err(e) if e.contains("not available") => (None, None),
        Err(e) => return Err(e),
    };
    let lawnmower = if setup.scenario.lawnmower.enabled {
        Some(fly_lawnmower(setup, seed)?)
    } else {
        None
    };
    Ok(Trial {
        seed,
        initial,
        follow_up,
        lawnmower,
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// The lawnmower over the prior band (`sigma_max` either side of the prior centre line).
///
/// # Errors
/// A message when the plan is impossible.
pub fn fly_lawnmower(setup: &Setup, seed: u64) -> Result<crate::run::SurveyOutcome, String> {
    let sc = &setup.scenario;
    let mut streams = Streams::new(seed, 1);
    let prior = setup
        .world
        .prior
        .iter()
        .map(|p| setup.frame.world_to_cable(p))
        .collect();
    let mut pilot = LawnmowerPilot::new(
        setup.frame,
        setup.interval,
        prior,
        sc.tracker.sigma_max_m,
        setup.camera.width_m() * sc.lawnmower.swath_fraction,
        direction(sc.survey.direction),
    )
    .map_err(|e| format!("lawnmower: {e}"))?;
    let mut vehicle = start_vehicle(setup, sc.survey.direction, &mut streams);
    if let Some(p) = pilot.start() {
        let w = setup.frame.cable_to_world(&p);
        vehicle.place(w.x, w.y);
    }
    // The plan's own length sets the time limit (a current can slow the vehicle down).
    let limit_s = 3.0 * pilot.path_length_m() / sc.vehicle.surge_m_s;
    Ok(fly(
        setup,
        &mut vehicle,
        &mut pilot,
        &mut streams,
        0.0,
        limit_s,
    ))
}
