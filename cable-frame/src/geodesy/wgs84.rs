//! The WGS84 ellipsoid's defining constants and the derived ones this module uses.

/// Semi-major axis `a` (equatorial radius), metres.
pub const A_M: f64 = 6_378_137.0;
/// Flattening `f = (a - b) / a`.
pub const F: f64 = 1.0 / 298.257_223_563;
/// First eccentricity squared `e^2 = f (2 - f)`.
pub const E2: f64 = F * (2.0 - F);
/// Semi-minor axis `b = a (1 - f)` (polar radius), metres.
pub const B_M: f64 = A_M * (1.0 - F);
/// Third flattening `n = f / (2 - f)`, the small parameter of the transverse Mercator series.
pub const N: f64 = F / (2.0 - F);
