//! `serde` support (feature `serde`): the validated types deserialise through their checked
//! constructors, so a bad file is refused with the same [`Error`](crate::Error) as bad code.
//!
//! Each validated type is written as a plain struct of its constructor's arguments
//! (`Pose2` as `{ x_m, y_m, heading_rad }`, `BodyOffset` as `{ forward_m, starboard_m }`,
//! `SurveyInterval` as `{ start_m, end_m }`), and read back through `try_new`. The plain
//! types (`CablePoint`, `CablePose`) derive both traits.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::{BodyOffset, Pose2, SurveyInterval};

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseRepr {
    x_m: f64,
    y_m: f64,
    heading_rad: f64,
}

impl Serialize for Pose2 {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        PoseRepr {
            x_m: self.x_m(),
            y_m: self.y_m(),
            heading_rad: self.heading_rad(),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Pose2 {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let r = PoseRepr::deserialize(deserializer)?;
        Self::try_new(r.x_m, r.y_m, r.heading_rad).map_err(D::Error::custom)
    }
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct OffsetRepr {
    forward_m: f64,
    starboard_m: f64,
}

impl Serialize for BodyOffset {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        OffsetRepr {
            forward_m: self.forward_m(),
            starboard_m: self.starboard_m(),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for BodyOffset {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let r = OffsetRepr::deserialize(deserializer)?;
        Self::try_new(r.forward_m, r.starboard_m).map_err(D::Error::custom)
    }
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct IntervalRepr {
    start_m: f64,
    end_m: f64,
}

impl Serialize for SurveyInterval {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        IntervalRepr {
            start_m: self.start_m(),
            end_m: self.end_m(),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for SurveyInterval {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let r = IntervalRepr::deserialize(deserializer)?;
        Self::try_new(r.start_m, r.end_m).map_err(D::Error::custom)
    }
}
