//! A kinematic test vehicle: `x' = U cos(psi) + Vc_x`, `y' = U sin(psi) + Vc_y`, with the
//! heading either set directly to the command or following it with a first-order lag
//! `psi' = wrap(psi_d - psi) / T`. Explicit Euler; the tests choose small steps.

#![allow(dead_code)]

pub mod paper_tracker;

use cable_frame::{CablePoint, CablePose, wrap_angle_rad};

#[derive(Clone, Copy, Debug)]
pub struct Vehicle {
    pub x_m: f64,
    pub y_m: f64,
    pub heading_rad: f64,
    pub speed_mps: f64,
    pub current_mps: (f64, f64),
    /// `None`: heading follows the command instantly.
    pub lag_s: Option<f64>,
    pub travelled_m: f64,
}

impl Vehicle {
    pub fn new(x_m: f64, y_m: f64, heading_rad: f64, speed_mps: f64) -> Self {
        Self {
            x_m,
            y_m,
            heading_rad,
            speed_mps,
            current_mps: (0.0, 0.0),
            lag_s: None,
            travelled_m: 0.0,
        }
    }

    pub fn with_current(self, vx: f64, vy: f64) -> Self {
        Self {
            current_mps: (vx, vy),
            ..self
        }
    }

    pub fn with_lag(self, lag_s: f64) -> Self {
        Self {
            lag_s: Some(lag_s),
            ..self
        }
    }

    pub fn position(&self) -> CablePoint {
        CablePoint::new(self.x_m, self.y_m)
    }

    pub fn pose(&self) -> CablePose {
        CablePose {
            position: self.position(),
            heading_rad: self.heading_rad,
        }
    }

    /// Steers the heading towards `heading_cmd_rad` and moves for `dt_s`.
    pub fn step(&mut self, heading_cmd_rad: f64, dt_s: f64) {
        match self.lag_s {
            None => self.heading_rad = heading_cmd_rad,
            Some(t) => {
                self.heading_rad = wrap_angle_rad(
                    self.heading_rad
                        + dt_s * wrap_angle_rad(heading_cmd_rad - self.heading_rad) / t,
                )
            }
        }
        let vx = self.speed_mps * self.heading_rad.cos() + self.current_mps.0;
        let vy = self.speed_mps * self.heading_rad.sin() + self.current_mps.1;
        self.x_m += dt_s * vx;
        self.y_m += dt_s * vy;
        self.travelled_m += dt_s * vx.hypot(vy);
    }

    /// Moves for `dt_s` with the velocity over ground along `course_rad` at the vehicle's
    /// speed (a perfect course controller: the current is compensated).
    pub fn step_course(&mut self, course_rad: f64, dt_s: f64) {
        self.heading_rad = course_rad;
        self.x_m += dt_s * self.speed_mps * course_rad.cos();
        self.y_m += dt_s * self.speed_mps * course_rad.sin();
        self.travelled_m += dt_s * self.speed_mps;
    }
}
