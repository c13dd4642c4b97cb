//! The exported entry points and the panic handler of the bare-metal build.

use cable_catenary::{CableParams, Envelope, SigmaLimits};
use cable_frame::{BodyOffset, CableFrame, CablePoint, Pose2, SurveyInterval};
use nalgebra::Point2;

/// A panic cannot be reported on bare metal without a console; park the core.
#[panic_handler]
fn panic(_info: &core::panic::PanicInfo<'_>) -> ! {
    loop {
        core::hint::spin_loop();
    }
}

/// Fits a frame to a four-point prior and projects a detection: NaN on any error.
#[unsafe(no_mangle)]
pub extern "C" fn nostd_check_project(north_m: f64, east_m: f64, heading_rad: f64) -> f64 {
    let prior = [
        Point2::new(0.0, 0.0),
        Point2::new(40.0, 1.0),
        Point2::new(80.0, -1.0),
        Point2::new(120.0, 0.0),
    ];
    let project = || -> Result<f64, cable_frame::Error> {
        let frame = CableFrame::fit(&prior)?;
        let pose = Pose2::try_new(north_m, east_m, heading_rad)?;
        let point = frame.project_detection(&pose, &BodyOffset::from_range_bearing(1.0, 0.3)?);
        let mut nodes = [CablePoint::default(); 16];
        let interval = SurveyInterval::try_new(-50.0, 50.0)?;
        let resampled = frame.resample_into(&prior, interval, 16, &mut nodes)?;
        Ok(point.normal_m + resampled.len() as f64)
    };
    project().unwrap_or(f64::NAN)
}

/// Builds an envelope for the paper's cable and looks `sigma(d)` up: NaN on any error.
#[unsafe(no_mangle)]
pub extern "C" fn nostd_check_sigma(distance_m: f64) -> f64 {
    Envelope::<256>::try_new(CableParams::PAPER_TRIAL, SigmaLimits::PAPER_TRIAL, 0.5)
        .map_or(f64::NAN, |envelope| envelope.sigma_m(distance_m))
}
