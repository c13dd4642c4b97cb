//! `serde` support (feature `serde`): the cable parameters and the sigma limits deserialise
//! through their checked constructors, so a bad file is refused with the same
//! [`Error`](crate::Error) as bad code.
//!
//! `CableParams` is written as `{ wet_weight_n_per_m, mu_normal, mu_axial, lay_tension_n,
//! mbl_n }` and `SigmaLimits` as `{ min_m, max_m }`, the arguments of their `try_new`.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::{CableParams, SigmaLimits};

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamsRepr {
    wet_weight_n_per_m: f64,
    mu_normal: f64,
    mu_axial: f64,
    lay_tension_n: f64,
    mbl_n: f64,
}

impl Serialize for CableParams {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        ParamsRepr {
            wet_weight_n_per_m: self.wet_weight_n_per_m(),
            mu_normal: self.mu_normal(),
            mu_axial: self.mu_axial(),
            lay_tension_n: self.lay_tension_n(),
            mbl_n: self.mbl_n(),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for CableParams {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let r = ParamsRepr::deserialize(deserializer)?;
        Self::try_new(
            r.wet_weight_n_per_m,
            r.mu_normal,
            r.mu_axial,
            r.lay_tension_n,
            r.mbl_n,
        )
        .map_err(D::Error::custom)
    }
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitsRepr {
    min_m: f64,
    max_m: f64,
}

impl Serialize for SigmaLimits {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        LimitsRepr {
            min_m: self.min_m(),
            max_m: self.max_m(),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for SigmaLimits {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let r = LimitsRepr::deserialize(deserializer)?;
        Self::try_new(r.min_m, r.max_m).map_err(D::Error::custom)
    }
}
