//! The vehicle: kinematics at the surge speed the pilot asks for with a bounded turn rate,
//! the current added to the ground velocity, and a navigation error model.
//!
//! Speed: [`SpeedRequest::Cruise`] is `vehicle.surge_m_s`, [`SpeedRequest::Slow`]
//! `vehicle.slow_surge_m_s` (default half the surge), [`SpeedRequest::Hold`] station keeping
//! (the vehicle stems the current: it does not move over ground, and turns as commanded). The
//! speed changes at once: the simulator has no surge dynamics (an AUV at survey speed reaches
//! a new speed within a few seconds, short against a classifier stall).
//!
//! Navigation: the estimated position is the true one plus an error `e` that follows a
//! first-order Gauss-Markov process per axis,
//!
//! ```text
//! e_{k+1} = a e_k + sigma sqrt(1 - a^2) w_k,   a = exp(-dt / tau),   w_k ~ N(0, 1)
//! ```
//!
//! with stationary standard deviation `sigma` (the bound USBL fixes keep a DVL-aided INS
//! within) and correlation time `tau` (how slowly it wanders: over times short against
//! `tau` it drifts like a random walk of `sigma sqrt(2 / tau)` m per square-root second).
//! The heading estimate carries a constant bias `beta`. With
//! `[navigation] heading_bias_drives_drift = true` the dead reckoning integrates the
//! velocity over ground turned by the bias, so the bias feeds the position error:
//!
//! ```text
//! e_{k+1} = a (e_k + (R(beta) - I) v_k dt) + sigma sqrt(1 - a^2) w_k
//! ```
//!
//! a drift of `|v| sin(beta)` square to the track, held by the same pull towards the fixes
//! as the noise: on a straight track it settles at about `|v| beta tau` (0.21 m at 0.2 m/s,
//! 0.5 degrees and 120 s) and swings across as the vehicle turns. Off by default (the
//! bias then turns the heading only), so the shipped scenarios keep their figures.
//! Guidance and the projection of observations use the estimate; the camera sees from the
//! truth.

use cable_frame::{Pose2, wrap_angle_rad};
use cable_search::SpeedRequest;
use rand::Rng;
use rand_distr::StandardNormal;

use crate::scenario::{NavigationConfig, VehicleConfig};

/// The simulated vehicle.
#[derive(Clone, Debug)]
pub struct Vehicle {
    cfg: VehicleConfig,
    nav: NavigationConfig,
    /// True north, east, heading.
    north_m: f64,
    east_m: f64,
    heading_rad: f64,
    err: [f64; 2],
    /// True distance over ground so far, metres.
    pub distance_m: f64,
}

impl Vehicle {
    /// A vehicle at a true pose, its navigation error drawn from the stationary distribution.
    pub fn new(
        cfg: VehicleConfig,
        nav: NavigationConfig,
        north_m: f64,
        east_m: f64,
        heading_rad: f64,
        rng: &mut impl Rng,
    ) -> Self {
        let mut g = || -> f64 { rng.sample::<f64, _>(StandardNormal) * nav.position_sigma_m };
        let err = [g(), g()];
        Self {
            cfg,
            nav,
            north_m,
            east_m,
            heading_rad,
            err,
            distance_m: 0.0,
        }
    }

    /// The true pose.
    ///
    /// # Errors
    /// Only if the state became non-finite (it cannot with validated inputs).
    pub fn true_pose(&self) -> Result<Pose2, cable_frame::Error> {
        Pose2::try_new(self.north_m, self.east_m, self.heading_rad)
    }

    /// The estimated pose (what the vehicle believes).
    ///
    /// # Errors
    /// As [`Vehicle::true_pose`].
    pub fn estimated_pose(&self) -> Result<Pose2, cable_frame::Error> {
        Pose2::try_new(
            self.north_m + self.err[0],
            self.east_m + self.err[1],
            wrap_angle_rad(self.heading_rad + self.nav.heading_bias_deg.to_radians()),
        )
    }

    /// Advances by `dt` towards the commanded world heading at cruise speed
    /// ([`Self::step_at`] with [`SpeedRequest::Cruise`]).
    pub fn step(&mut self, heading_cmd_rad: f64, current: [f64; 2], dt_s: f64, rng: &mut impl Rng) {
        self.step_at(heading_cmd_rad, SpeedRequest::Cruise, current, dt_s, rng);
    }

    /// The surge speed for a request, m/s (module docs; 0 when holding station).
    pub fn surge_for_m_s(&self, speed: SpeedRequest) -> f64 {
        match speed {
            SpeedRequest::Slow => self.cfg.slow_surge_m_s(),
            SpeedRequest::Hold => 0.0,
            _ => self.cfg.surge_m_s,
        }
    }

    /// Advances by `dt` towards the commanded world heading (applied to the *estimated*
    /// heading) at the requested speed, in the given current.
    pub fn step_at(
        &mut self,
        heading_cmd_rad: f64,
        speed: SpeedRequest,
        current: [f64; 2],
        dt_s: f64,
        rng: &mut impl Rng,
    ) {
        let surge = self.surge_for_m_s(speed);
        // Holding station: the vehicle stems the current.
        let current = if speed == SpeedRequest::Hold {
            [0.0, 0.0]
        } else {
            current
        };
        let est = self.heading_rad + self.nav.heading_bias_deg.to_radians();
        let err = wrap_angle_rad(heading_cmd_rad - est);
        let max_rate = self.cfg.max_turn_rate_deg_s.to_radians();
        let rate = (self.cfg.heading_gain_per_s * err).clamp(-max_rate, max_rate);
        // Midpoint heading over the step, so a turn at the rate limit is integrated well.
        let mid = self.heading_rad + 0.5 * rate * dt_s;
        let vn = surge * mid.cos() + current[0];
        let ve = surge * mid.sin() + current[1];
        self.north_m += vn * dt_s;
        self.east_m += ve * dt_s;
        self.distance_m += (vn * vn + ve * ve).sqrt() * dt_s;
        self.heading_rad = wrap_angle_rad(self.heading_rad + rate * dt_s);
        if self.nav.heading_bias_drives_drift {
            let (sb, cb) = self.nav.heading_bias_deg.to_radians().sin_cos();
            self.err[0] += ((cb - 1.0) * vn - sb * ve) * dt_s;
            self.err[1] += (sb * vn + (cb - 1.0) * ve) * dt_s;
        }
        let a = (-dt_s / self.nav.correlation_time_s).exp();
        let b = self.nav.position_sigma_m * (1.0 - a * a).sqrt();
        for e in &mut self.err {
            *e = a * *e + b * rng.sample::<f64, _>(StandardNormal);
        }
    }

    /// Moves the vehicle (truth) to a new position, keeping heading and navigation error.
    pub fn place(&mut self, north_m: f64, east_m: f64) {
        self.north_m = north_m;
        self.east_m = east_m;
    }

    /// The current navigation error (estimate minus truth), metres.
    pub fn nav_error_m(&self) -> [f64; 2] {
        self.err
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn cfgs(sigma: f64) -> (VehicleConfig, NavigationConfig) {
        (
            VehicleConfig {
                surge_m_s: 0.2,
                slow_surge_m_s: None,
                max_turn_rate_deg_s: 10.0,
                heading_gain_per_s: 0.5,
                altitude_m: 2.0,
            },
            NavigationConfig {
                position_sigma_m: sigma,
                correlation_time_s: 100.0,
                heading_bias_deg: 0.0,
                heading_bias_drives_drift: false,
                report_covariance: false,
            },
        )
    }

    #[test]
    fn straight_run_covers_speed_times_time() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let (c, n) = cfgs(0.0);
        let mut v = Vehicle::new(c, n, 0.0, 0.0, 0.0, &mut rng);
        for _ in 0..500 {
            v.step(0.0, [0.0, 0.0], 0.2, &mut rng);
        }
        assert!((v.distance_m - 20.0).abs() < 1e-9);
        let p = v.true_pose().map(|p| p.x_m()).unwrap_or(f64::NAN);
        assert!((p - 20.0).abs() < 1e-9);
    }

    #[test]
    fn turn_rate_is_bounded_and_current_adds() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let (c, n) = cfgs(0.0);
        let mut v = Vehicle::new(c, n, 0.0, 0.0, 0.0, &mut rng);
        v.step(std::f64::consts::PI * 0.9, [0.0, 0.1], 1.0, &mut rng);
        let h = v.true_pose().map(|p| p.heading_rad()).unwrap_or(f64::NAN);
        assert!((h - 10f64.to_radians()).abs() < 1e-9);
        assert!(v.true_pose().map(|p| p.y_m()).unwrap_or(0.0) > 0.1);
    }

    #[test]
    fn a_heading_bias_drives_the_drift_only_when_asked() {
        let run = |drives: bool| {
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            let (c, mut n) = cfgs(0.0);
            n.heading_bias_deg = 2.0;
            n.heading_bias_drives_drift = drives;
            let mut v = Vehicle::new(c, n, 0.0, 0.0, 0.0, &mut rng);
            // North for 2000 s: twenty correlation times.
            for _ in 0..10_000 {
                v.step(0.0, [0.0, 0.0], 0.2, &mut rng);
            }
            v.nav_error_m()
        };
        assert_eq!(run(false), [0.0, 0.0]);
        // The INS believes the heading 2 degrees to starboard of the truth, so it places the
        // vehicle east of where it is, by about |v| sin(beta) tau / (1 - a) dt = v beta tau.
        let [n, e] = run(true);
        let expected = 0.2 * 2f64.to_radians().sin() * 100.0;
        assert!(
            (e - expected).abs() < 0.02 * expected,
            "east {e}, expected {expected}"
        );
        assert!(n.abs() < 0.05 * e, "north {n}");
    }

    #[test]
    fn nav_error_has_the_configured_spread() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (c, n) = cfgs(0.5);
        let mut v = Vehicle::new(c, n, 0.0, 0.0, 0.0, &mut rng);
        let (mut s2, mut k) = (0.0, 0.0);
        for i in 0..200_000 {
            v.step(0.0, [0.0, 0.0], 0.5, &mut rng);
            if i % 50 == 0 {
                s2 += v.nav_error_m()[0].powi(2);
                k += 1.0;
            }
        }
        let sd = (s2 / k).sqrt();
        assert!((sd - 0.5).abs() < 0.05, "sd {sd}");
    }

    #[test]
    fn the_vehicle_flies_the_speed_asked_for() {
        let (c, n) = cfgs(0.0);
        for (speed, metres) in [
            (SpeedRequest::Cruise, 20.0),
            (SpeedRequest::Slow, 10.0),
            (SpeedRequest::Hold, 0.0),
        ] {
            let mut rng = ChaCha8Rng::seed_from_u64(1);
            let mut v = Vehicle::new(c, n, 0.0, 0.0, 0.0, &mut rng);
            for _ in 0..500 {
                v.step_at(0.0, speed, [0.05, 0.0], 0.2, &mut rng);
            }
            // Cruise and slow drift with the current (0.05 m/s for 100 s); hold stems it.
            let drift = if speed == SpeedRequest::Hold {
                0.0
            } else {
                5.0
            };
            let north = v.true_pose().unwrap().x_m();
            assert!((north - metres - drift).abs() < 1e-9, "{speed:?}: {north}");
        }
    }
}
