//! The camera's footprint on the seabed and the body-frame centre of each tile.
//!
//! The camera looks straight down from altitude `h`. Its footprint is
//!
//! ```text
//! width_m  = 2 h tan(hfov / 2)     athwartships (along the body's starboard axis)
//! height_m = 2 h tan(vfov / 2)     fore-aft     (along the body's forward axis)
//! ```
//!
//! so the paper's camera, 60 x 46 degrees at 2 m, sees 2.31 m athwartships by 1.70 m
//! fore-aft. Image axes map to body axes as follows:
//!
//! - image rows, counted from the top of the image, run from forward to aft: row 0 is the
//!   most forward row;
//! - image columns, counted from the left of the image, run from port to starboard;
//! - the horizontal field of view spans the athwartships direction, the vertical one the
//!   forward direction.
//!
//! Tile `(r, c)` of an `N x N` grid has its centre, relative to the camera, at
//!
//! ```text
//! forward   = (N/2 - r - 1/2) * height_m / N
//! starboard = (c - N/2 + 1/2) * width_m  / N
//! ```
//!
//! The camera sits at the body origin unless a fixed mount offset is given
//! ([`Camera::with_mount_offset`]), which is added to every tile centre. A flat seabed and
//! zero pitch and roll are assumed, as in the paper.
//!
//! Precision: everything here is `f32`, for a Cortex-M4F's single-precision FPU. Footprints
//! are metres in size, so a tile centre carries a relative error of about `1e-7`
//! (sub-micrometre), far below what the tiles resolve.

use crate::error::Error;

/// A point in the body frame, in `f32`: forward and starboard of the body origin, metres.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BodyPoint {
    /// Forward of the body origin, metres.
    pub forward_m: f32,
    /// To starboard of the body origin, metres.
    pub starboard_m: f32,
}

/// A validated downward camera: its footprint at the current altitude and its mount offset.
///
/// With the `serde` feature it is written as `{ hfov_rad, vfov_rad, altitude_m, mount }`,
/// the arguments it was built from, and read back through [`Camera::try_new`] and
/// [`Camera::with_mount_offset`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    width_m: f32,
    height_m: f32,
    mount: BodyPoint,
    /// The construction arguments, kept so that the camera can be written back as them.
    hfov_rad: f32,
    vfov_rad: f32,
    altitude_m: f32,
}

impl Camera {
    /// A square 90 x 90 degree camera at 1 m altitude, mounted at the body origin: a 2 m x 2 m
    /// footprint, the one field of view whose footprint needs no tangent (`tan 45° = 1`), so
    /// it exists in `const` contexts (a placeholder until the real camera is known, as in an
    /// idle tracker). [`Self::try_new`] gives the same camera to within `f32` rounding.
    ///
    /// ```
    /// use cable_detect_tiles::Camera;
    /// use core::f32::consts::FRAC_PI_2;
    /// let built = Camera::try_new(FRAC_PI_2, FRAC_PI_2, 1.0)?;
    /// assert_eq!(Camera::SQUARE_90_DEG.width_m(), 2.0);
    /// assert!((built.width_m() - 2.0).abs() < 1e-6 && (built.height_m() - 2.0).abs() < 1e-6);
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    pub const SQUARE_90_DEG: Self = Self {
        width_m: 2.0,
        height_m: 2.0,
        mount: BodyPoint {
            forward_m: 0.0,
            starboard_m: 0.0,
        },
        hfov_rad: core::f32::consts::FRAC_PI_2,
        vfov_rad: core::f32::consts::FRAC_PI_2,
        altitude_m: 1.0,
    };

    /// A camera with horizontal (athwartships) field of view `hfov_rad` and vertical
    /// (fore-aft) field of view `vfov_rad`, at `altitude_m` above a flat seabed, mounted at
    /// the body origin.
    ///
    /// ```
    /// use cable_detect_tiles::Camera;
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// assert!((camera.width_m() - 2.309).abs() < 1e-3); // athwartships
    /// assert!((camera.height_m() - 1.698).abs() < 1e-3); // fore-aft
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite input, [`Error::NonPositiveAltitude`] for
    /// an altitude at or below zero, [`Error::FovOutOfRange`] for a field of view outside
    /// `(0, pi)` or one whose footprint overflows `f32`.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn try_new(hfov_rad: f32, vfov_rad: f32, altitude_m: f32) -> Result<Self, Error> {
        if !(hfov_rad.is_finite() && vfov_rad.is_finite() && altitude_m.is_finite()) {
            return Err(Error::NonFinite);
        }
        if altitude_m <= 0.0 {
            return Err(Error::NonPositiveAltitude);
        }
        let width_m = footprint_m(hfov_rad, altitude_m)?;
        let height_m = footprint_m(vfov_rad, altitude_m)?;
        Ok(Self {
            width_m,
            height_m,
            mount: BodyPoint::default(),
            hfov_rad,
            vfov_rad,
            altitude_m,
        })
    }

    /// The same camera mounted `forward_m` ahead of and `starboard_m` to starboard of the
    /// body origin.
    ///
    /// ```
    /// use cable_detect_tiles::Camera;
    /// let camera = Camera::try_new(1.0, 1.0, 2.0)?.with_mount_offset(0.5, 0.0)?;
    /// let centre = camera.tile_centre::<1>(0, 0)?;
    /// assert_eq!(centre.forward_m, 0.5);
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite input.
    pub fn with_mount_offset(self, forward_m: f32, starboard_m: f32) -> Result<Self, Error> {
        if !(forward_m.is_finite() && starboard_m.is_finite()) {
            return Err(Error::NonFinite);
        }
        Ok(Self {
            mount: BodyPoint {
                forward_m,
                starboard_m,
            },
            ..self
        })
    }

    /// Footprint across the body (athwartships, spanned by the horizontal field of view), m.
    #[must_use]
    pub fn width_m(&self) -> f32 {
        self.width_m
    }

    /// Footprint along the body (fore-aft, spanned by the vertical field of view), m.
    #[must_use]
    pub fn height_m(&self) -> f32 {
        self.height_m
    }

    /// The camera's mount offset in the body frame.
    #[must_use]
    pub fn mount_offset(&self) -> BodyPoint {
        self.mount
    }

    /// The horizontal (athwartships) field of view it was built with, rad.
    #[must_use]
    pub fn hfov_rad(&self) -> f32 {
        self.hfov_rad
    }

    /// The vertical (fore-aft) field of view it was built with, rad.
    #[must_use]
    pub fn vfov_rad(&self) -> f32 {
        self.vfov_rad
    }

    /// The altitude above the seabed it was built for, m.
    #[must_use]
    pub fn altitude_m(&self) -> f32 {
        self.altitude_m
    }

    /// The fore-aft and athwartships size of one tile of an `N x N` grid, metres.
    #[must_use]
    pub fn tile_size_m<const N: usize>(&self) -> (f32, f32) {
        let n = N.max(1) as f32;
        (self.height_m / n, self.width_m / n)
    }

    /// The body-frame centre of tile `(row, col)` of an `N x N` grid (row 0 at the top of
    /// the image, the most forward; column 0 at its left, the most to port).
    ///
    /// ```
    /// use cable_detect_tiles::Camera;
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let top_right = camera.tile_centre::<3>(0, 2)?;
    /// assert!(top_right.forward_m > 0.0 && top_right.starboard_m > 0.0);
    /// assert!((top_right.starboard_m - camera.width_m() / 3.0).abs() < 1e-6);
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::TileOutOfRange`] when `row` or `col` is not below `N`.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn tile_centre<const N: usize>(&self, row: usize, col: usize) -> Result<BodyPoint, Error> {
        if row >= N || col >= N {
            return Err(Error::TileOutOfRange { row, col });
        }
        Ok(self.tile_centre_unchecked::<N>(row, col))
    }

    /// [`Camera::tile_centre`] for indices known to be inside the grid. Outside it the
    /// result is just the same formula extrapolated (no panic, no undefined behaviour).
    pub(crate) fn tile_centre_unchecked<const N: usize>(
        &self,
        row: usize,
        col: usize,
    ) -> BodyPoint {
        let n = N as f32;
        let half = 0.5 * n;
        // Row and column indices are small integers, exact in f32, and `half - r - 1/2`
        // is exact too, so mirrored tiles get exactly opposite offsets.
        let forward = (half - row as f32 - 0.5) * (self.height_m / n);
        let starboard = (col as f32 - half + 0.5) * (self.width_m / n);
        BodyPoint {
            forward_m: self.mount.forward_m + forward,
            starboard_m: self.mount.starboard_m + starboard,
        }
    }
}

/// `2 h tan(fov / 2)`, checked to be a finite positive number.
fn footprint_m(fov_rad: f32, altitude_m: f32) -> Result<f32, Error> {
    if !(fov_rad > 0.0 && fov_rad < core::f32::consts::PI) {
        return Err(Error::FovOutOfRange);
    }
    let size = 2.0 * altitude_m * libm::tanf(0.5 * fov_rad);
    // Near pi, tan(fov/2) overflows or (with f32 rounding of pi/2) turns negative.
    if size.is_finite() && size > 0.0 {
        Ok(size)
    } else {
        Err(Error::FovOutOfRange)
    }
}
