//! Validated physical parameters of a cable on the seabed.

use crate::error::{Error, Parameter};

/// Physical parameters of a cable lying on the seabed.
///
/// The paper's trial cable (its Table I) is [`CableParams::PAPER_TRIAL`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableParams {
    wet_weight_n_per_m: f64,
    mu_normal: f64,
    mu_axial: f64,
    lay_tension_n: f64,
    mbl_n: f64,
}

impl CableParams {
    /// The 27 mm cable of the field trial: `w = 12.7 N/m`, `mu_n = 1.0`, `mu_a = 0.1`,
    /// `T0 = 1.54 kN`, `T_MBL = 200 kN`.
    pub const PAPER_TRIAL: Self = Self {
        wet_weight_n_per_m: 12.7,
        mu_normal: 1.0,
        mu_axial: 0.1,
        lay_tension_n: 1540.0,
        mbl_n: 200_000.0,
    };

    /// Validated cable parameters.
    ///
    /// `mu_axial = 0` is allowed: it is the limit where the tension stays `T0` and the
    /// profile is a circle of radius `T0 / (mu_n w)`.
    ///
    /// ```
    /// use cable_catenary::CableParams;
    /// let p = CableParams::try_new(12.7, 1.0, 0.1, 1540.0, 200_000.0)?;
    /// assert_eq!(p, CableParams::PAPER_TRIAL);
    /// # Ok::<(), cable_catenary::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinity, [`Error::NotPositive`] for a weight,
    /// normal friction, lay tension or breaking load that is not above zero,
    /// [`Error::Negative`] for a negative axial friction, and
    /// [`Error::LayTensionAtOrAboveMbl`] unless `T0 < T_MBL`.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn try_new(
        wet_weight_n_per_m: f64,
        mu_normal: f64,
        mu_axial: f64,
        lay_tension_n: f64,
        mbl_n: f64,
    ) -> Result<Self, Error> {
        let positive = [
            (wet_weight_n_per_m, Parameter::WetWeight),
            (mu_normal, Parameter::MuNormal),
            (lay_tension_n, Parameter::LayTension),
            (mbl_n, Parameter::MinimumBreakingLoad),
        ];
        for (value, parameter) in positive {
            if !value.is_finite() {
                return Err(Error::NonFinite(parameter));
            }
            if value <= 0.0 {
                return Err(Error::NotPositive(parameter));
            }
        }
        if !mu_axial.is_finite() {
            return Err(Error::NonFinite(Parameter::MuAxial));
        }
        if mu_axial < 0.0 {
            return Err(Error::Negative(Parameter::MuAxial));
        }
        if lay_tension_n >= mbl_n {
            return Err(Error::LayTensionAtOrAboveMbl);
        }
        Ok(Self {
            wet_weight_n_per_m,
            mu_normal,
            mu_axial,
            lay_tension_n,
            mbl_n,
        })
    }

    /// Immersed weight per metre `w`, N/m.
    #[must_use]
    pub fn wet_weight_n_per_m(&self) -> f64 {
        self.wet_weight_n_per_m
    }

    /// Normal friction coefficient `mu_n`.
    #[must_use]
    pub fn mu_normal(&self) -> f64 {
        self.mu_normal
    }

    /// Axial friction coefficient `mu_a`.
    #[must_use]
    pub fn mu_axial(&self) -> f64 {
        self.mu_axial
    }

    /// Lay tension `T0`, N.
    #[must_use]
    pub fn lay_tension_n(&self) -> f64 {
        self.lay_tension_n
    }

    /// Minimum breaking load `T_MBL`, N.
    #[must_use]
    pub fn mbl_n(&self) -> f64 {
        self.mbl_n
    }

    /// The bend radius at the start of the profile, `R = T0 / (mu_n w)`, m. With
    /// `k = mu_n / mu_a` it is one of the two numbers the profile's shape depends on.
    #[must_use]
    pub fn initial_radius_m(&self) -> f64 {
        self.lay_tension_n / (self.mu_normal * self.wet_weight_n_per_m)
    }
}
