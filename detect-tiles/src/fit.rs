//! Detected tiles to a body-frame observation: a total-least-squares line through the
//! detected tile centres.
//!
//! With the `k` detected tile centres `p_i` (forward, starboard), their mean `p̄` and the
//! scatter
//!
//! ```text
//! S = sum_i (p_i - p̄)(p_i - p̄)^T = [ Sff Sfs ]
//!                                   [ Sfs Sss ]
//! ```
//!
//! the observation is
//!
//! - position `t_BB' = p̄` (the paper's "mean of the detected tile positions");
//! - bearing `alpha = 1/2 atan2(2 Sfs, Sff - Sss)`, from forward towards starboard, the
//!   direction of the eigenvector of the larger eigenvalue `lambda_1` of `S`, in
//!   `(-pi/2, pi/2]` (a line has no head or tail: see
//!   [`BodyObservation::to_cable`](crate::BodyObservation::to_cable));
//! - quality: the RMS perpendicular distance of the centres from that line,
//!   `sqrt(lambda_2 / k)`, and the eigenvalue ratio `lambda_2 / lambda_1`.
//!
//! The paper says "linear regression". Regressing starboard on forward (or the reverse)
//! breaks down for a cable that crosses the image along the regressor's perpendicular
//! (every regressor value the same), so this is the principal axis instead, which treats
//! both image directions alike.
//!
//! Which tiles give a line is decided in this order, so each outcome is distinct:
//! no tile: [`Detection::NoDetection`]; fewer than `min_tiles` (one tile, by default):
//! [`Detection::TooFewTiles`]; every tile of the grid: [`Detection::AllTiles`]; a set
//! with no principal axis (isotropic scatter) or one that fails the quality thresholds:
//! [`Detection::NotALine`]; otherwise [`Detection::Line`]. A 1 x 1 grid therefore never
//! gives a line: its one tile is [`Detection::TooFewTiles`].
//!
//! # The paper's rule and the line checks
//!
//! The paper's rule is only the first two: "an observation requires at least two tiles with
//! positive detections for the bearing to be calculated". The rejections of every tile, of
//! an isotropic scatter and of the quality thresholds are this crate's additions, the *line
//! checks*, on by default ([`DetectorConfig::with_line_checks`]); with them off, every set
//! of at least `min_tiles` tiles is a [`Detection::Line`] (an isotropic set gets the bearing
//! `atan2(0, 0) / 2 = 0`, straight ahead), as in the paper. Only a non-finite fit (a camera
//! near `f32::MAX`) is refused either way.
//!
//! All of this runs in `f32`. Sums run over the grid in one fixed row-major order, so the
//! result is a function of the set of detected tiles only, bit for bit. The mean is taken
//! first and the scatter summed from deviations (two passes), which keeps the rounding of
//! `S` at about `1e-7` relative to its trace.

use crate::camera::{BodyPoint, Camera};
use crate::error::Error;
use crate::grid::TileGrid;

/// Scatter matrices whose eigenvalue gap is at most this fraction of their trace count as
/// isotropic: they have no principal axis. `f32` rounding of the sums is about `1e-6` of the
/// trace for the grids in use, so this is well clear of it, and it only catches sets whose
/// eigenvalue ratio is above `(1 - 1e-4) / (1 + 1e-4)`, which no threshold would pass.
const ISOTROPIC_GAP: f32 = 1e-4;

/// The validated thresholds that decide when detected tiles form a line.
///
/// Build once with [`DetectorConfig::try_new`] (or [`DetectorConfig::for_camera`]); the
/// per-frame [`DetectorConfig::detect`] then trusts it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DetectorConfig {
    min_tiles: usize,
    max_rms_residual_m: f32,
    max_eigen_ratio: f32,
    line_checks: bool,
}

impl DetectorConfig {
    /// Thresholds: at least `min_tiles` detected tiles, an RMS perpendicular residual of at
    /// most `max_rms_residual_m`, an eigenvalue ratio `lambda_2 / lambda_1` of at most
    /// `max_eigen_ratio`.
    ///
    /// ```
    /// use cable_detect_tiles::DetectorConfig;
    /// let config = DetectorConfig::try_new(2, 0.4, 0.5)?;
    /// assert_eq!(config.min_tiles(), 2);
    /// assert!(DetectorConfig::try_new(1, 0.4, 0.5).is_err());
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::MinTilesTooSmall`] for `min_tiles < 2`, [`Error::NonFinite`] for a NaN or
    /// infinite threshold, [`Error::NegativeResidual`] for a negative residual,
    /// [`Error::RatioOutOfRange`] for a ratio outside `[0, 1]`.
    pub const fn try_new(
        min_tiles: usize,
        max_rms_residual_m: f32,
        max_eigen_ratio: f32,
    ) -> Result<Self, Error> {
        if min_tiles < 2 {
            return Err(Error::MinTilesTooSmall);
        }
        if !(max_rms_residual_m.is_finite() && max_eigen_ratio.is_finite()) {
            return Err(Error::NonFinite);
        }
        if max_rms_residual_m < 0.0 {
            return Err(Error::NegativeResidual);
        }
        // Not `RangeInclusive::contains`, which is not `const`.
        if !(max_eigen_ratio >= 0.0 && max_eigen_ratio <= 1.0) {
            return Err(Error::RatioOutOfRange);
        }
        Ok(Self {
            min_tiles,
            max_rms_residual_m,
            max_eigen_ratio,
            line_checks: true,
        })
    }

    /// The loosest thresholds that still mean something for an `N x N` grid seen by
    /// `camera`: two tiles, no eigenvalue-ratio limit, and an RMS residual of half a tile
    /// diagonal, `sqrt(a^2 + b^2) / 2` for tiles of `a x b` metres.
    ///
    /// That residual passes every straight cable: the cable crosses each tile it marks, so
    /// each marked centre lies within half a diagonal of it, and the total-least-squares
    /// line is at least as close in RMS as the cable itself. Scattered false positives
    /// (four corner tiles, say, at a distance of a whole tile or more from any line) fail it.
    ///
    /// ```
    /// use cable_detect_tiles::{Camera, DetectorConfig};
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let config = DetectorConfig::for_camera::<3>(&camera);
    /// assert!((config.max_rms_residual_m() - 0.478).abs() < 1e-3);
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    #[must_use]
    pub fn for_camera<const N: usize>(camera: &Camera) -> Self {
        let (fore_m, athwart_m) = camera.tile_size_m::<N>();
        // A hair over the bound, so that f32 rounding of a cable through tile corners
        // cannot tip a true line over it.
        let half_diagonal_m = 0.5 * libm::sqrtf(fore_m * fore_m + athwart_m * athwart_m);
        Self {
            min_tiles: 2,
            max_rms_residual_m: half_diagonal_m * (1.0 + 1e-5),
            max_eigen_ratio: 1.0,
            line_checks: true,
        }
    }

    /// The same with the line checks on (the default) or off (module docs): off, every set
    /// of at least [`Self::min_tiles`] tiles is a line, the paper's rule, and the thresholds
    /// are kept but not applied.
    ///
    /// ```
    /// use cable_detect_tiles::{Camera, Detection, DetectorConfig, TileGrid};
    /// let camera = Camera::try_new(1.0, 1.0, 2.0)?;
    /// let checked = DetectorConfig::for_camera::<3>(&camera);
    /// let paper = checked.with_line_checks(false);
    /// let all = TileGrid::<3>::from_tiles(&[(0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (1, 2),
    ///     (2, 0), (2, 1), (2, 2)])?;
    /// assert_eq!(checked.detect(&camera, &all), Detection::AllTiles);
    /// assert!(paper.detect(&camera, &all).observation().is_some());
    /// assert!(!paper.line_checks());
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    #[must_use]
    pub fn with_line_checks(self, line_checks: bool) -> Self {
        Self {
            line_checks,
            ..self
        }
    }

    /// Whether the line checks (every tile, isotropic scatter, the thresholds) apply.
    #[must_use]
    pub fn line_checks(&self) -> bool {
        self.line_checks
    }

    /// The minimum number of detected tiles for a line.
    #[must_use]
    pub fn min_tiles(&self) -> usize {
        self.min_tiles
    }

    /// The largest RMS perpendicular residual accepted, metres.
    #[must_use]
    pub fn max_rms_residual_m(&self) -> f32 {
        self.max_rms_residual_m
    }

    /// The largest eigenvalue ratio `lambda_2 / lambda_1` accepted.
    #[must_use]
    pub fn max_eigen_ratio(&self) -> f32 {
        self.max_eigen_ratio
    }

    /// Turns one image's tile detections into a [`Detection`].
    ///
    /// Time O(N^2), no allocation, no panic.
    ///
    /// ```
    /// use cable_detect_tiles::{Camera, Detection, DetectorConfig, TileGrid};
    /// let camera = Camera::try_new(1.0, 1.0, 2.0)?;
    /// let config = DetectorConfig::for_camera::<3>(&camera);
    /// // A cable straight ahead, along the middle column.
    /// let grid = TileGrid::<3>::from_tiles(&[(0, 1), (1, 1), (2, 1)])?;
    /// let Detection::Line(obs) = config.detect(&camera, &grid) else { panic!() };
    /// assert!(obs.bearing_rad().abs() < 1e-6);
    /// assert!(obs.position().starboard_m.abs() < 1e-6);
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    #[must_use]
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn detect<const N: usize>(&self, camera: &Camera, grid: &TileGrid<N>) -> Detection {
        let count = grid.count();
        if count == 0 {
            return Detection::NoDetection;
        }
        if count < self.min_tiles {
            return Detection::TooFewTiles { detected: count };
        }
        if self.line_checks && grid.is_full() {
            return Detection::AllTiles;
        }
        let k = count as f32;
        let centres = || {
            grid.detected_tiles()
                .map(|(row, col)| camera.tile_centre_unchecked::<N>(row, col))
        };
        let (sum_f, sum_s) = centres().fold((0.0_f32, 0.0_f32), |(f, s), p| {
            (f + p.forward_m, s + p.starboard_m)
        });
        let mean = BodyPoint {
            forward_m: sum_f / k,
            starboard_m: sum_s / k,
        };
        let (sff, sfs, sss) = centres().fold((0.0_f32, 0.0_f32, 0.0_f32), |(ff, fs, ss), p| {
            let df = p.forward_m - mean.forward_m;
            let ds = p.starboard_m - mean.starboard_m;
            (ff + df * df, fs + df * ds, ss + ds * ds)
        });
        let trace = sff + sss;
        let half_diff = 0.5 * (sff - sss);
        let gap = libm::sqrtf(half_diff * half_diff + sfs * sfs);
        let lambda_1 = 0.5 * trace + gap;
        // lambda_2 = trace/2 - gap cancels for collinear sets; rounding may leave it a hair
        // below zero, which is a residual of zero.
        let lambda_2 = (0.5 * trace - gap).max(0.0);
        let quality = FitQuality {
            tiles: count,
            rms_residual_m: libm::sqrtf(lambda_2 / k),
            eigen_ratio: if lambda_1 > 0.0 {
                lambda_2 / lambda_1
            } else {
                1.0
            },
        };
        let not_a_line = 2.0 * gap <= ISOTROPIC_GAP * trace
            || quality.rms_residual_m > self.max_rms_residual_m
            || quality.eigen_ratio > self.max_eigen_ratio;
        if self.line_checks && not_a_line {
            return Detection::NotALine(quality);
        }
        let mut bearing_rad = 0.5 * libm::atan2f(2.0 * sfs, sff - sss);
        // atan2 gives [-pi, pi], so the half angle is in [-pi/2, pi/2]; -pi/2 and pi/2 are
        // the same line, and the half-open range makes the bearing unique.
        if bearing_rad <= -core::f32::consts::FRAC_PI_2 {
            bearing_rad += core::f32::consts::PI;
        }
        // A camera whose footprint or mount offset is near f32::MAX overflows the sums (found
        // by fuzzing); an observation only ever holds finite values, so that is no line.
        let finite = mean.forward_m.is_finite()
            && mean.starboard_m.is_finite()
            && bearing_rad.is_finite()
            && quality.rms_residual_m.is_finite()
            && quality.eigen_ratio.is_finite();
        if !finite {
            return Detection::NotALine(quality);
        }
        Detection::Line(BodyObservation {
            position: mean,
            bearing_rad,
            quality,
        })
    }
}

/// How well the detected tiles fit a line.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FitQuality {
    /// Number of detected tiles.
    pub tiles: usize,
    /// RMS perpendicular distance of the detected tile centres from the fitted line,
    /// `sqrt(lambda_2 / k)`, metres.
    pub rms_residual_m: f32,
    /// `lambda_2 / lambda_1`, the small over the large eigenvalue of the scatter: 0 for
    /// collinear centres, 1 for an isotropic set.
    pub eigen_ratio: f32,
}

/// A cable seen in one image, in the body frame at the moment the image was taken.
///
/// Holds only finite values, with the bearing in `(-pi/2, pi/2]`: it is built only by
/// [`DetectorConfig::detect`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BodyObservation {
    pub(crate) position: BodyPoint,
    pub(crate) bearing_rad: f32,
    pub(crate) quality: FitQuality,
}

impl BodyObservation {
    /// The mean of the detected tile centres, `t_BB'`, in the body frame.
    #[must_use]
    pub fn position(&self) -> BodyPoint {
        self.position
    }

    /// The direction of the fitted line from forward towards starboard, in `(-pi/2, pi/2]`.
    #[must_use]
    pub fn bearing_rad(&self) -> f32 {
        self.bearing_rad
    }

    /// The line-fit quality.
    #[must_use]
    pub fn quality(&self) -> FitQuality {
        self.quality
    }
}

/// The outcome of one image.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Detection {
    /// The detected tiles form a line: an observation.
    Line(BodyObservation),
    /// No tile was detected.
    NoDetection,
    /// Some tiles, but fewer than the configured minimum (one tile, by default): a point
    /// has no direction.
    TooFewTiles {
        /// Number of detected tiles.
        detected: usize,
    },
    /// Tiles were detected but do not form a line: their scatter is isotropic, or the fit
    /// fails the residual or eigenvalue-ratio threshold (scattered false positives).
    NotALine(FitQuality),
    /// Every tile was detected: no direction can be told. A classifier failure mode (glare,
    /// a texture that looks like cable everywhere) rather than a cable.
    AllTiles,
}

impl Detection {
    /// The observation, if this is a line.
    #[must_use]
    pub fn observation(&self) -> Option<&BodyObservation> {
        match self {
            Self::Line(obs) => Some(obs),
            _ => None,
        }
    }
}
