//! WGS84 geodesy for real routes: geodetic, ECEF and local NED coordinates, and a map
//! projection for long routes whose metric distortion is bounded.
//!
//! Operators hold a cable's route as a Route Position List (RPL) of WGS84 latitudes and
//! longitudes; the rest of this crate works in planar metres (`x` north, `y` east). This
//! module is the bridge, in `f64` with `libm`, with no allocation and no panics: every input
//! goes through a checked constructor ([`Geodetic`], [`Ecef`]) or returns an
//! [`Error`](crate::Error). Longitudes beyond +/-180 degrees are rejected, not wrapped.
//!
//! - [`Geodetic`] <-> [`Ecef`]: textbook forward, Vermeille's closed-form inverse.
//! - [`LocalNed`]: an exact 3-D north-east-down frame at an origin, for short-range work.
//! - [`TransverseMercator`]: Krüger's series to `n^6` (Karney 2011), forward, inverse, point
//!   scale and meridian convergence.
//! - [`RouteProjection`]: the plane a route is tracked in, built once from the route.
//!
//! # Which plane, and why
//!
//! The tracker compares lengths and offsets in a plane, so the plane's metric distortion
//! (planar length over ground length, minus one) along the route must be small: the target
//! is 1e-4, 0.1 m per km, against geodesic distances on the ellipsoid, over a 200 km route.
//!
//! - A single tangent plane ([`LocalNed`]) shortens distances radially by about
//!   `s^2 / (2 R^2)` at distance `s` from its origin: 1.2e-4 at 100 km, beyond the target
//!   for a 200 km route even with the origin at its middle, and growing quadratically.
//! - An azimuthal-equidistant projection about the route's mid-point is exact radially but
//!   stretches transversely by `(s/R) / sin(s/R) - 1 = s^2 / (6 R^2)`, 4.1e-5 at 100 km; it
//!   needs a geodesic solution per point (iterative on the ellipsoid) and is not conformal,
//!   so its distortion depends on direction.
//! - A chain of local frames along the route has no distortion to speak of but breaks the
//!   plane into pieces; the cable frame and the route graph want one plane.
//! - **Transverse Mercator about the route's own central meridian** (chosen). It is
//!   conformal, so the distortion at a point is one number `k` in every direction, and `k`
//!   depends almost only on the distance `x` from the central meridian:
//!   `k = k0 (1 + x^2 / (2 R^2) + ...)`. A route running north-south has no distortion
//!   whatever its length; one running east-west across a width `w` has
//!   `k - k0` between 0 and `w^2 / (8 R^2)` (1.2e-4 for 200 km), and choosing
//!   `k0 = 2 / (k_min + k_max)` centres that on zero, for a worst `|k - 1|` of
//!   `w^2 / (16 R^2)`: 6.1e-5 for 200 km east-west, under the 1e-4 target up to about
//!   250 km. Its forward and inverse are closed form (no iteration but a bounded Newton
//!   step for the conformal latitude) and accurate to nanometres (Karney 2011). UTM is the
//!   same projection with a fixed zone meridian and `k0 = 0.9996`: 4e-4 on the meridian and
//!   up to 1e-3 at the zone edge, which is why the route gets its own.
//!
//! The measured worst distortion on 200 km geodesic test routes (north-south, east-west and
//! diagonal at latitudes 0, 50 and 70 degrees, across the antimeridian, at 85 degrees and
//! over the North Pole) is printed by `tests/geodesy.rs`, which checks it against geodesic
//! lengths from GeographicLib: on every such route it equals the bound this projection
//! states for itself ([`RouteProjection::max_scale_error`]), at most 6.2e-5.
//!
//! Two things the plane does not remove, and a caller must handle:
//!
//! - **Headings.** Grid north differs from true north by the meridian convergence, up to
//!   degrees at high latitude: a true heading becomes a grid heading through
//!   [`RouteProjection::grid_heading_rad`].
//! - **Depth.** The plane is the ellipsoid's. A seabed `d` below it is shorter by `d / R`
//!   (6.3e-4 at 4,000 m), so a dead-reckoned distance at depth and the same distance on the
//!   plane differ by that much; positions given as latitude and longitude and put through
//!   the same projection agree exactly.

mod ecef;
mod geodetic;
mod ned;
mod route;
mod tmerc;
pub mod wgs84;

pub use ecef::Ecef;
pub use geodetic::Geodetic;
pub use ned::LocalNed;
pub use route::RouteProjection;
pub use tmerc::{GridFactors, TransverseMercator};
