//! Fault injection between the simulated world and the pilot: navigation outliers and
//! resets in the pose the pilot is given, classifier stalls, duplicated and swapped
//! classifier results, and jitter of the time stamp, as the scenario's `[faults]` table
//! asks ([`FaultsConfig`]).
//!
//! The faults draw from their own random stream ([`Faults::new`]), so a scenario without
//! `[faults]` draws nothing from it and flies exactly as before. The truth, the camera and
//! the vehicle's own dynamics are never affected: only what the pilot is handed.
//!
//! - Arrivals of outliers, resets and stalls are Poisson: the time to the next one is
//!   exponential with the configured mean interval, drawn when the previous one happens (the
//!   first from the first step). Arrivals that fall within one control step count once.
//! - An outlier adds `nav_outlier_m` in a uniformly random direction to the position of that
//!   one step (and of an image taken at that step); the next step is good again.
//! - A reset adds `nav_reset_m` in a random direction to a persistent offset of the
//!   estimated position (a step change of the navigation error), and sets the step's
//!   `nav_reset` flag.
//! - During a stall of `classifier_stall_s` no classifier result is delivered (those that
//!   finish are lost).
//! - A result is delivered a second time at the next step with probability
//!   `duplicate_frame_fraction`; it is held back and delivered one step after the next result
//!   with probability `out_of_order_frame_fraction` (one held at a time; a result still held
//!   when the survey ends is lost). One result is delivered per step; the rest wait in order.
//! - The time handed to the pilot is the step time plus `N(0, time_jitter_s^2)`, clamped to at
//!   least the previous handed time plus [`MIN_TIME_STEP_FRACTION`] of a step, so that it
//!   strictly increases (also across the surveys of one vehicle).

use std::collections::VecDeque;

use cable_frame::Pose2;
use nalgebra::Vector2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Exp1, StandardNormal};
use serde::Serialize;

use crate::autopilot::Frame;
use crate::scenario::FaultsConfig;

/// The ChaCha8 stream of the faults of stream group `k` is `FAULT_STREAM + k` (far from the
/// navigation and classifier streams `2k`, `2k + 1`).
pub const FAULT_STREAM: u64 = 1 << 32;

/// A jittered time is at least the previous one plus this fraction of a control step.
pub const MIN_TIME_STEP_FRACTION: f64 = 0.01;

/// How many faults of each kind were injected.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct FaultCounts {
    /// Steps whose position was an outlier.
    pub nav_outlier: usize,
    /// Resets of the navigation estimate.
    pub nav_reset: usize,
    /// Classifier stalls begun.
    pub classifier_stall: usize,
    /// Classifier results delivered twice.
    pub duplicate_frame: usize,
    /// Classifier results delivered after the next one.
    pub out_of_order_frame: usize,
}

impl FaultCounts {
    /// The sum of every kind.
    pub fn total(&self) -> usize {
        self.nav_outlier
            + self.nav_reset
            + self.classifier_stall
            + self.duplicate_frame
            + self.out_of_order_frame
    }

    /// The counts since `earlier` (kind by kind; `earlier` is a former value of `self`).
    pub fn since(&self, earlier: &Self) -> Self {
        Self {
            nav_outlier: self.nav_outlier.saturating_sub(earlier.nav_outlier),
            nav_reset: self.nav_reset.saturating_sub(earlier.nav_reset),
            classifier_stall: self
                .classifier_stall
                .saturating_sub(earlier.classifier_stall),
            duplicate_frame: self.duplicate_frame.saturating_sub(earlier.duplicate_frame),
            out_of_order_frame: self
                .out_of_order_frame
                .saturating_sub(earlier.out_of_order_frame),
        }
    }

    /// Adds `other` kind by kind.
    pub fn add(&mut self, other: &Self) {
        self.nav_outlier += other.nav_outlier;
        self.nav_reset += other.nav_reset;
        self.classifier_stall += other.classifier_stall;
        self.duplicate_frame += other.duplicate_frame;
        self.out_of_order_frame += other.out_of_order_frame;
    }
}

/// The state of the faults of one vehicle, kept across its surveys.
#[derive(Clone, Debug)]
pub struct Faults {
    rng: ChaCha8Rng,
    next_outlier_s: Option<f64>,
    next_reset_s: Option<f64>,
    next_stall_s: Option<f64>,
    stall_until_s: f64,
    /// Persistent navigation offset from the resets, metres (north, east).
    offset_m: Vector2<f64>,
    /// The outlier of the current step, metres.
    outlier_m: Vector2<f64>,
    /// The last time handed to the pilot.
    last_time_s: Option<f64>,
    /// A result held back to be delivered after the next one.
    held: Option<(Frame, bool)>,
    /// Results waiting to be delivered, one per step.
    queue: VecDeque<(Frame, bool)>,
    /// What was injected so far.
    pub counts: FaultCounts,
}

impl Faults {
    /// The faults of stream group `k` of `seed`, nothing injected yet.
    pub fn new(seed: u64, k: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(FAULT_STREAM.wrapping_add(k));
        Self {
            rng,
            next_outlier_s: None,
            next_reset_s: None,
            next_stall_s: None,
            stall_until_s: f64::NEG_INFINITY,
            offset_m: Vector2::zeros(),
            outlier_m: Vector2::zeros(),
            last_time_s: None,
            held: None,
            queue: VecDeque::new(),
            counts: FaultCounts::default(),
        }
    }

    /// Starts a survey: results still waiting from the previous one are dropped (the
    /// persistent navigation offset and the arrival schedule carry on).
    pub fn start_survey(&mut self) {
        self.held = None;
        self.queue.clear();
    }

    fn exp(&mut self, mean_s: f64) -> f64 {
        mean_s * self.rng.sample::<f64, _>(Exp1)
    }

    fn direction(&mut self) -> Vector2<f64> {
        let a = self.rng.random_range(0.0..std::f64::consts::TAU);
        Vector2::new(a.cos(), a.sin())
    }

    /// Whether a Poisson arrival with mean interval `mean_s` falls at or before `t_s`; the
    /// next one is scheduled from the last.
    fn arrival(&mut self, next: fn(&mut Self) -> &mut Option<f64>, mean_s: f64, t_s: f64) -> bool {
        let due = match *next(self) {
            Some(d) => d,
            None => {
                let d = t_s + self.exp(mean_s);
                *next(self) = Some(d);
                d
            }
        };
        if t_s < due {
            return false;
        }
        // Arrivals within this step count once; the next is drawn after `t_s`.
        let mut d = due;
        while d <= t_s {
            d += self.exp(mean_s);
        }
        *next(self) = Some(d);
        true
    }

    /// The navigation faults of the step at `t_s`: the offset applies from now on, the
    /// outlier to this step only.
    pub fn navigation(&mut self, cfg: &FaultsConfig, t_s: f64) -> bool {
        self.outlier_m = Vector2::zeros();
        if let (Some(i), Some(m)) = (cfg.nav_outlier_interval_s, cfg.nav_outlier_m)
            && self.arrival(|f| &mut f.next_outlier_s, i, t_s)
        {
            self.outlier_m = m * self.direction();
            self.counts.nav_outlier += 1;
        }
        let mut reset = false;
        if let (Some(i), Some(m)) = (cfg.nav_reset_interval_s, cfg.nav_reset_m)
            && self.arrival(|f| &mut f.next_reset_s, i, t_s)
        {
            let jump = m * self.direction();
            self.offset_m += jump;
            self.counts.nav_reset += 1;
            reset = true;
        }
        reset
    }

    /// The estimated pose with this step's navigation faults (an error if it became
    /// non-finite, which validated magnitudes cannot make it).
    ///
    /// # Errors
    /// As `Pose2::try_new`.
    pub fn pose(&self, est: &Pose2) -> Result<Pose2, cable_frame::Error> {
        let d = self.offset_m + self.outlier_m;
        if d == Vector2::zeros() {
            return Ok(*est);
        }
        Pose2::try_new(est.x_m() + d.x, est.y_m() + d.y, est.heading_rad())
    }

    /// The time handed to the pilot at step time `t_s`: with jitter, strictly after the
    /// previous one; without, `t_s` itself (the first step of a follow-up survey repeats the
    /// last step's time of the survey before, as it always has).
    pub fn time(&mut self, cfg: &FaultsConfig, t_s: f64, dt_s: f64) -> f64 {
        let Some(sd) = cfg.time_jitter_s.filter(|sd| *sd > 0.0) else {
            return t_s;
        };
        let mut t = t_s + sd * self.rng.sample::<f64, _>(StandardNormal);
        if let Some(last) = self.last_time_s {
            t = t.max(last + MIN_TIME_STEP_FRACTION * dt_s);
        }
        self.last_time_s = Some(t);
        t
    }

    /// The result the pilot is handed at the step at `t_s`, given what the classifier
    /// finished at this step.
    pub fn deliver(
        &mut self,
        cfg: &FaultsConfig,
        t_s: f64,
        finished: Option<(Frame, bool)>,
    ) -> Option<(Frame, bool)> {
        if let (Some(i), Some(s)) = (cfg.classifier_stall_interval_s, cfg.classifier_stall_s)
            && self.arrival(|f| &mut f.next_stall_s, i, t_s)
        {
            self.stall_until_s = self.stall_until_s.max(t_s + s);
            self.counts.classifier_stall += 1;
        }
        let finished = finished.filter(|_| t_s >= self.stall_until_s);
        if let Some(r) = finished {
            let swap = cfg.out_of_order_frame_fraction.unwrap_or(0.0);
            let dup = cfg.duplicate_frame_fraction.unwrap_or(0.0);
            if swap > 0.0 && self.held.is_none() && self.rng.random_bool(swap) {
                self.held = Some(r);
                self.counts.out_of_order_frame += 1;
            } else {
                self.queue.push_back(r);
                if dup > 0.0 && self.rng.random_bool(dup) {
                    self.queue.push_back(r);
                    self.counts.duplicate_frame += 1;
                }
                if let Some(h) = self.held.take() {
                    self.queue.push_back(h);
                }
            }
        }
        self.queue.pop_front()
    }
}
