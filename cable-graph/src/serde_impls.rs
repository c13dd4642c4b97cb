//! `serde` support (feature `serde`): the validated configurations deserialise through their
//! checked constructors, so a bad file is refused with the same error as bad code.
//!
//! [`RouteMapConfig`] is written as its [`RouteMapSettings`] and read back through
//! [`RouteMapSettings::build`] (a bad field gives [`RouteError::InvalidConfig`] naming it);
//! [`Solver`] is written as its [`SolverConfig`] and read back through [`Solver::try_new`].
//! The plain settings, kernels, node views and solve reports derive both traits; the errors
//! and the filter outcomes, which only come out of the library, serialise only.
//!
//! [`RouteError::InvalidConfig`]: crate::RouteError::InvalidConfig

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::route::{RouteMapConfig, RouteMapSettings};
use crate::{Solver, SolverConfig};

impl Serialize for RouteMapConfig {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.settings().serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for RouteMapConfig {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        RouteMapSettings::deserialize(deserializer)?
            .build()
            .map_err(D::Error::custom)
    }
}

impl Serialize for Solver {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.config().serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Solver {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        Self::try_new(SolverConfig::deserialize(deserializer)?).map_err(D::Error::custom)
    }
}
