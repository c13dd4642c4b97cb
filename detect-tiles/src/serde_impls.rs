//! `serde` support (feature `serde`): the camera, the detector configuration and the
//! cable-frame observation deserialise through their checked constructors, so a bad file is
//! refused with the same [`Error`](crate::Error) as bad code.
//!
//! `Camera` is written as `{ hfov_rad, vfov_rad, altitude_m, mount }` and read back through
//! `try_new` and `with_mount_offset`.
//!
//! `DetectorConfig` is written as `{ min_tiles, max_rms_residual_m, max_eigen_ratio,
//! line_checks }` (`line_checks` true when absent) and
//! `CableObservation` as `{ position, bearing_rad, direction, quality }`, the arguments of
//! their `try_new`. The plain types derive both traits; `BodyObservation` and `Detection`
//! are outcomes of [`DetectorConfig::detect`](crate::DetectorConfig::detect) and only
//! serialise.

use cable_frame::CablePoint;
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::{BodyPoint, CableObservation, Camera, DetectorConfig, FitQuality, SurveyDirection};

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DetectorRepr {
    min_tiles: usize,
    max_rms_residual_m: f32,
    max_eigen_ratio: f32,
    #[serde(default = "line_checks_default")]
    line_checks: bool,
}

fn line_checks_default() -> bool {
    true
}

impl Serialize for DetectorConfig {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        DetectorRepr {
            min_tiles: self.min_tiles(),
            max_rms_residual_m: self.max_rms_residual_m(),
            max_eigen_ratio: self.max_eigen_ratio(),
            line_checks: self.line_checks(),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for DetectorConfig {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let r = DetectorRepr::deserialize(deserializer)?;
        Self::try_new(r.min_tiles, r.max_rms_residual_m, r.max_eigen_ratio)
            .map(|c| c.with_line_checks(r.line_checks))
            .map_err(D::Error::custom)
    }
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObservationRepr {
    position: CablePoint,
    bearing_rad: f64,
    direction: SurveyDirection,
    quality: FitQuality,
}

impl Serialize for CableObservation {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        ObservationRepr {
            position: self.position(),
            bearing_rad: self.bearing_rad(),
            direction: self.direction(),
            quality: self.quality(),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for CableObservation {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let r = ObservationRepr::deserialize(deserializer)?;
        Self::try_new(r.position, r.bearing_rad, r.direction, r.quality).map_err(D::Error::custom)
    }
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraRepr {
    hfov_rad: f32,
    vfov_rad: f32,
    altitude_m: f32,
    mount: BodyPoint,
}

impl Serialize for Camera {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        CameraRepr {
            hfov_rad: self.hfov_rad(),
            vfov_rad: self.vfov_rad(),
            altitude_m: self.altitude_m(),
            mount: self.mount_offset(),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Camera {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let r = CameraRepr::deserialize(deserializer)?;
        Self::try_new(r.hfov_rad, r.vfov_rad, r.altitude_m)
            .and_then(|camera| camera.with_mount_offset(r.mount.forward_m, r.mount.starboard_m))
            .map_err(D::Error::custom)
    }
}
