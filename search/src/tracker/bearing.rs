//! The following bearing: the observed line bearing fused with the estimated route's local
//! direction, each weighted by how much it is worth.
//!
//! A cable runs roughly along its route: the catenary envelope grows by about 10 m over
//! 50 m from an observation (the trial cable), so the cable's direction relative to the
//! route's tangent is a few degrees typically and rarely more than ~15 degrees. The tile
//! detector's bearing, on the other hand, is a line through two or three tile *centres*:
//! the cable crosses each marked tile anywhere inside it, so each centre is off the cable
//! by up to half a tile diagonal, and over the short baseline of two neighbouring tiles
//! that makes the bearing nearly uninformative (up to 54 degrees off with 3 x 3 tiles of
//! 0.77 x 0.57 m). Driving the full waypoint distance `L_wp` along such a bearing takes the vehicle
//! off the cable within a few metres.
//!
//! Both are treated as Gaussian measurements of the cable's deviation `delta` from the
//! route's direction `phi` (the route tangent, resolved along the survey direction):
//!
//! ```text
//! route:        delta = 0                 sd  sigma_r  (TrackerConfig, 8 deg default)
//! observation:  delta = delta_obs         sd  sigma_o = sigma_p / sqrt(lambda_1)
//! fused:        delta = w delta_obs,      w = sigma_r^2 / (sigma_r^2 + sigma_o^2)
//! beta_follow = phi + delta
//! ```
//!
//! `sigma_p = d_half / sqrt(3)` is the standard deviation of a tile centre's offset from
//! the cable (uniform over +/- half a tile diagonal `d_half`), and
//! `lambda_1 = sum_i ((p_i - p_bar) . u)^2` the tiles' spread along the fitted line `u`:
//! the textbook variance of a fitted line's angle, `sigma^2 / sum u_i^2`. Two neighbouring
//! tiles give `sigma_o` of about 40 degrees (`w` about 0.13), three in a row along the
//! image about 20 degrees (`w` about 0.36), a long diagonal run more. `sigma_r = infinity`
//! gives the paper's rule (the observed bearing alone).

use cable_detect_tiles::{BodyObservation, Camera, SurveyDirection, TileGrid};
use cable_frame::wrap_angle_rad;
use core::f64::consts::{FRAC_PI_2, PI};

use crate::Corridor;
use crate::corridor::tangent_slope;
use crate::los::atan_f32;

/// Baseline of the route-tangent estimate, m (a central difference of the route's centre).
const TANGENT_BASELINE_M: f64 = 2.0;
/// Floor of the tiles' along-line spread `lambda_1`, m^2: keeps `sigma_o` finite.
const MIN_SPREAD_M2: f32 = 1e-6;

/// The route's direction at `along_m`, resolved along `direction`, rad from `+x_c`
/// (`None` outside the corridor's range): [`Corridor::tangent_rad`] over
/// [`TANGENT_BASELINE_M`], its `atan` taken in `f32` (`los::atan_f32`): within
/// [`STEERING_F32_TOLERANCE_RAD`] (3e-7 rad) of the `f64` angle, tested. The bearing it is
/// fused into is rounded to `f32` for the waypoint's offset anyway (`waypoint`), a step of
/// up to 2.4e-7 rad near `pi`.
///
/// [`STEERING_F32_TOLERANCE_RAD`]: crate::los::STEERING_F32_TOLERANCE_RAD
pub(crate) fn route_direction_rad(
    corridor: &impl Corridor,
    along_m: f64,
    direction: SurveyDirection,
) -> Option<f64> {
    let theta = atan_f32(tangent_slope(corridor, along_m, TANGENT_BASELINE_M)?);
    Some(match direction {
        SurveyDirection::Increasing => theta,
        SurveyDirection::Decreasing => wrap_angle_rad(theta + PI),
    })
}

/// Standard deviation of the detector's bearing, rad (module docs), from the marked tiles.
///
/// In `f32`, the precision of the detector's tile geometry and bearing it is computed from:
/// a weight needs no more. The spread is summed about the tiles' mean (two passes), so that
/// it does not cancel in `sum u^2 - (sum u)^2 / n`.
pub(crate) fn observed_bearing_sigma_rad<const N: usize>(
    camera: &Camera,
    tiles: &TileGrid<N>,
    body: &BodyObservation,
) -> f64 {
    let (fore, athwart) = camera.tile_size_m::<N>();
    let half_diagonal = 0.5 * libm::hypotf(fore, athwart);
    let sigma_p = half_diagonal / SQRT_3;
    let (sin_a, cos_a) = libm::sincosf(body.bearing_rad());
    // u = p . (cos alpha, sin alpha), the tile centre along the fitted line.
    let along_line = |(row, col)| {
        camera
            .tile_centre::<N>(row, col)
            .ok()
            .map(|p| p.forward_m * cos_a + p.starboard_m * sin_a)
    };
    let (count, sum_u) = tiles
        .detected_tiles()
        .filter_map(along_line)
        .fold((0.0_f32, 0.0_f32), |(n, sum), u| (n + 1.0, sum + u));
    let spread = if count > 0.0 {
        let mean_u = sum_u / count;
        tiles
            .detected_tiles()
            .filter_map(along_line)
            .map(|u| (u - mean_u) * (u - mean_u))
            .sum()
    } else {
        0.0
    };
    f64::from(sigma_p / libm::sqrtf(spread.max(MIN_SPREAD_M2)))
}

/// `sqrt(3)`, rounded to `f32`.
const SQRT_3: f32 = 1.732_050_8;

/// The fused following bearing (module docs), rad from `+x_c`. Falls back to the observed
/// bearing when the route direction is unknown or `sigma_route_rad` is not finite.
pub(crate) fn fused_bearing_rad(
    observed_rad: f64,
    observed_sigma_rad: f64,
    route_rad: Option<f64>,
    sigma_route_rad: f64,
) -> f64 {
    let Some(phi) = route_rad else {
        return observed_rad;
    };
    if !(sigma_route_rad.is_finite() && observed_sigma_rad.is_finite()) {
        return observed_rad;
    }
    // The deviation of the line from the route direction; a line has no head or tail.
    let mut delta = wrap_angle_rad(observed_rad - phi);
    if delta > FRAC_PI_2 {
        delta -= PI;
    } else if delta <= -FRAC_PI_2 {
        delta += PI;
    }
    let vr = sigma_route_rad * sigma_route_rad;
    let vo = observed_sigma_rad * observed_sigma_rad;
    let w = if vr + vo > 0.0 { vr / (vr + vo) } else { 1.0 };
    let fused = wrap_angle_rad(phi + w * delta);
    if fused.is_finite() {
        fused
    } else {
        observed_rad
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SampledCorridor;
    use crate::los::STEERING_F32_TOLERANCE_RAD;
    use cable_frame::CablePoint;

    #[test]
    fn the_route_direction_in_f32_is_within_the_tolerance_of_f64() {
        let mut worst: f64 = 0.0;
        for k in -400..=400 {
            // Slopes from -40 to 40, over a route far along x_c.
            let slope = f64::from(k) * 0.1 + 1e-3;
            let nodes = [
                CablePoint::new(1e5, 3.0),
                CablePoint::new(1e5 + 10.0, 3.0 + 10.0 * slope),
            ];
            let corridor = SampledCorridor::try_new(&nodes, &[5.0, 5.0]).unwrap();
            let at = 1e5 + 5.0;
            let exact = corridor.tangent_rad(at, TANGENT_BASELINE_M).unwrap();
            let up = route_direction_rad(&corridor, at, SurveyDirection::Increasing).unwrap();
            let down = route_direction_rad(&corridor, at, SurveyDirection::Decreasing).unwrap();
            worst = worst.max((up - exact).abs());
            worst = worst.max((down - wrap_angle_rad(exact + PI)).abs());
        }
        assert!(worst <= STEERING_F32_TOLERANCE_RAD, "{worst}");
        assert!(
            worst > 0.0,
            "the f32 angle differs from the f64 one somewhere"
        );
    }
}
