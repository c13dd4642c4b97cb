//! Fixed-step RK4 integration of the friction catenary, with the along-route distance `x`
//! as the independent variable.
//!
//! Integrating in `x` rather than in arc length puts the nodes on a uniform grid in `x`,
//! which is what the envelope table wants: `sigma(d)` then needs no search, only an index.
//! Dividing the arc-length system by `dx/ds = cos psi` gives
//!
//! ```text
//! dpsi/dx = mu_n w / (T cos psi)
//! dT/dx   = mu_a w / cos psi
//! dy/dx   = tan psi
//! ds/dx   = 1 / cos psi
//! ```
//!
//! which is smooth while `psi < pi / 2`. The right-hand side does not depend on `y` or `s`,
//! so classic RK4 advances `(psi, T)` and integrates `y` and `s` with the same stages. The
//! profile ends at the last node before the tension reaches `T_MBL` or `psi` reaches
//! `pi / 2` (where `dx/ds = 0` and `x` stops growing). With the paper's cable and a 0.1 m
//! step the nodes are within 1e-6 m of the closed form over the first 120 m (tested). In
//! the last few steps before the right angle `dpsi/dx` grows without bound and the error
//! grows with it (about 2e-3 m one step before the end of the circle `mu_a = 0`, tested);
//! there the envelope is far beyond any practical `sigma_max`.
//!
//! The integrator is an iterator: it yields node after node and needs no storage, so a
//! caller decides how much of the profile to keep.

use core::f64::consts::FRAC_PI_2;

use crate::closed_form::{ProfileEnd, ProfileNode};
use crate::error::{Error, Parameter};
use crate::params::CableParams;

/// Derivatives of the state with respect to `x`.
#[derive(Clone, Copy, Debug)]
struct Slope {
    psi: f64,
    tension: f64,
    y: f64,
    arc: f64,
}

/// The profile nodes at `x = k * step_m`, `k = 0, 1, ...`, as an iterator.
#[derive(Clone, Debug)]
pub struct ProfileIter {
    params: CableParams,
    step_m: f64,
    max_x_m: f64,
    next: Option<ProfileNode>,
    index: u64,
    end: Option<ProfileEnd>,
}

impl ProfileIter {
    /// Integrates the profile of `params` with step `step_m` up to `max_x_m` (inclusive,
    /// within a millionth of a step); `max_x_m` may be infinite, as the profile ends anyway.
    ///
    /// Each node costs four evaluations of the right-hand side (two divisions, one cosine);
    /// no allocation.
    ///
    /// ```
    /// use cable_catenary::{CableParams, ProfileIter};
    /// let nodes = ProfileIter::try_new(CableParams::PAPER_TRIAL, 0.1, 120.0)?;
    /// let last = nodes.last().map_or(0.0, |n| n.x_m);
    /// assert!((last - 120.0).abs() < 1e-9);
    /// # Ok::<(), cable_catenary::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::NotPositive`] for a step that is not a positive
    /// finite number, [`Error::Negative`] or [`Error::NonFinite`] (NaN) for `max_x_m`.
    pub fn try_new(params: CableParams, step_m: f64, max_x_m: f64) -> Result<Self, Error> {
        if !step_m.is_finite() {
            return Err(Error::NonFinite(Parameter::Step));
        }
        if step_m <= 0.0 {
            return Err(Error::NotPositive(Parameter::Step));
        }
        if max_x_m.is_nan() {
            return Err(Error::NonFinite(Parameter::MaxX));
        }
        if max_x_m < 0.0 {
            return Err(Error::Negative(Parameter::MaxX));
        }
        Ok(Self {
            params,
            step_m,
            max_x_m,
            next: Some(ProfileNode {
                x_m: 0.0,
                y_m: 0.0,
                psi_rad: 0.0,
                tension_n: params.lay_tension_n(),
                arc_length_m: 0.0,
            }),
            index: 0,
            end: None,
        })
    }

    /// Why the profile ended, once the iterator has returned `None`.
    #[must_use]
    pub fn end(&self) -> Option<ProfileEnd> {
        self.end
    }

    /// The step along `x`, m.
    #[must_use]
    pub fn step_m(&self) -> f64 {
        self.step_m
    }

    /// The derivatives with respect to `x` at `(psi, T)`, or `None` where the cable has
    /// turned to a right angle (or beyond), where `x` no longer parameterises it.
    fn slope(&self, psi: f64, tension: f64) -> Option<Slope> {
        let (sin, cos) = libm::sincos(psi);
        if !(cos > 0.0 && tension > 0.0) {
            return None;
        }
        let w = self.params.wet_weight_n_per_m();
        Some(Slope {
            psi: self.params.mu_normal() * w / (tension * cos),
            tension: self.params.mu_axial() * w / cos,
            y: sin / cos,
            arc: 1.0 / cos,
        })
    }

    /// One classic RK4 step of length `h` from `node`.
    fn rk4(&self, node: &ProfileNode, h: f64) -> Option<ProfileNode> {
        let (psi, t) = (node.psi_rad, node.tension_n);
        let k1 = self.slope(psi, t)?;
        let k2 = self.slope(psi + 0.5 * h * k1.psi, t + 0.5 * h * k1.tension)?;
        let k3 = self.slope(psi + 0.5 * h * k2.psi, t + 0.5 * h * k2.tension)?;
        let k4 = self.slope(psi + h * k3.psi, t + h * k3.tension)?;
        let blend =
            |f: fn(&Slope) -> f64| h / 6.0 * (f(&k1) + 2.0 * f(&k2) + 2.0 * f(&k3) + f(&k4));
        Some(ProfileNode {
            x_m: node.x_m + h,
            psi_rad: psi + blend(|k| k.psi),
            tension_n: t + blend(|k| k.tension),
            y_m: node.y_m + blend(|k| k.y),
            arc_length_m: node.arc_length_m + blend(|k| k.arc),
        })
    }

    /// The node after `node`, or why there is none.
    fn advance(&self, node: &ProfileNode) -> Result<ProfileNode, ProfileEnd> {
        let x_next = (self.index + 1) as f64 * self.step_m;
        if x_next > self.max_x_m + 1e-6 * self.step_m {
            return Err(ProfileEnd::Truncated);
        }
        let Some(mut next) = self.rk4(node, self.step_m) else {
            return Err(ProfileEnd::RightAngle);
        };
        next.x_m = x_next;
        let finite = next.psi_rad.is_finite()
            && next.tension_n.is_finite()
            && next.y_m.is_finite()
            && next.arc_length_m.is_finite();
        if next.tension_n > self.params.mbl_n() {
            return Err(ProfileEnd::BreakingLoad);
        }
        if !finite || next.psi_rad >= FRAC_PI_2 {
            return Err(ProfileEnd::RightAngle);
        }
        Ok(next)
    }
}

impl Iterator for ProfileIter {
    type Item = ProfileNode;

    fn next(&mut self) -> Option<ProfileNode> {
        let current = self.next.take()?;
        match self.advance(&current) {
            Ok(next) => {
                self.next = Some(next);
                self.index += 1;
            }
            Err(end) => self.end = Some(end),
        }
        Some(current)
    }
}
