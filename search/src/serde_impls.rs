//! `serde` support (feature `serde`): the tracker's configuration deserialises through
//! [`TrackerSettings::build`], so a bad file is refused with the same error as bad code
//! ([`TrackerError::InvalidConfig`](crate::TrackerError::InvalidConfig) naming the field, or
//! the error of the crate whose type refused it: a camera, a cable or sigma limits that fail
//! their constructors).
//!
//! [`TrackerConfig`] is written as its [`TrackerSettings`]; the settings and their groups
//! derive both traits (unknown fields refused), [`Mode`](crate::Mode) too, and the step's
//! [`Command`](crate::Command) and [`StepReport`](crate::StepReport) serialise. JSON has no
//! infinity: a `route_bearing_sigma_rad` of `f64::INFINITY` needs a format that has one
//! (TOML's `inf`), or `improvements = None`.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::{TrackerConfig, TrackerSettings};

impl Serialize for TrackerConfig {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.settings().serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for TrackerConfig {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        TrackerSettings::deserialize(deserializer)?
            .build()
            .map_err(D::Error::custom)
    }
}
