//! The tracker's validated configuration.

use cable_graph::RouteMapConfig;
use catenary::{CableParams, SigmaLimits};
use detect_tiles::{Camera, DetectorConfig};

use super::error::TrackerError;
use crate::{IlosConfig, ReturnConfig, ZigZagConfig};

/// Everything the tracker needs, validated once.
///
/// Start from [`TrackerConfig::paper_trial`] and refine with the `with_*` methods, each of
/// which validates its argument. The envelope limits are the route map's
/// ([`RouteMapConfig::limits`]); the zig-zag angle scales over the same limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackerConfig {
    look_ahead_m: f64,
    zigzag: ZigZagConfig,
    ret: ReturnConfig,
    los_lookahead_m: f64,
    ilos_gain_mps: f64,
    route: RouteMapConfig,
    cable: CableParams,
    envelope_step_m: f64,
    detector: DetectorConfig,
    camera: Camera,
    route_bearing_sigma_rad: f64,
    local_search_m: f64,
    follow_miss_frames: u32,
    acquisition_beta_rad: Option<f64>,
    acquisition_legs: u32,
}

impl TrackerConfig {
    /// LOS lookahead distance `Delta` of the paper-trial configuration, m: about one and a
    /// half footprint lengths, so that a vehicle a footprint off the segment turns back at
    /// about 35 degrees.
    pub const PAPER_LOS_LOOKAHEAD_M: f64 = 3.0;

    /// Default ILOS integral gain `kappa`, m/s: the integral action that cancels the
    /// cross-track offset a cross current holds against plain LOS (module docs of the
    /// tracker, change 5).
    pub const DEFAULT_ILOS_GAIN_MPS: f64 = 0.2;

    /// Default standard deviation of the cable's direction about the estimated route's
    /// tangent, rad (8 degrees): the prior of the bearing fusion (module
    /// [`bearing`](super) docs in the tracker).
    pub const DEFAULT_ROUTE_BEARING_SIGMA_RAD: f64 = 8.0 * core::f64::consts::PI / 180.0;

    /// Default distance along the route over which a lost cable is first searched for
    /// about the last observation, m (the tracker's local search).
    pub const DEFAULT_LOCAL_SEARCH_M: f64 = 24.0;

    /// Default number of consecutive classified frames without a line after which a follow
    /// is given up even before its segment is used up.
    pub const DEFAULT_FOLLOW_MISS_FRAMES: u32 = 20;

    /// Default zig angle of the acquisition sweep, rad (85 degrees: nearly across the
    /// route; module docs of the tracker, change 6).
    pub const DEFAULT_ACQUISITION_BETA_RAD: f64 = 85.0 * core::f64::consts::PI / 180.0;

    /// Default number of acquisition legs: one sweep to an edge and one across the whole
    /// envelope to the other.
    pub const DEFAULT_ACQUISITION_LEGS: u32 = 2;

    /// The paper's field trial: `L_wp = 12 m`, zig-zag 30 to 50 degrees, return threshold
    /// 10 m, LOS lookahead [`Self::PAPER_LOS_LOOKAHEAD_M`], [`RouteMapConfig::paper_trial`],
    /// the trial cable, a 0.1 m envelope step, and the detector thresholds of
    /// [`DetectorConfig::for_camera`] for the paper's 3 x 3 tiles (use [`Self::with_detector`] for other grids); with this crate's
    /// improvements on the paper (module docs of the tracker), which
    /// [`Self::paper_method`] turns off.
    ///
    /// ```
    /// use detect_tiles::Camera;
    /// use search::TrackerConfig;
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let config = TrackerConfig::paper_trial(camera);
    /// assert_eq!(config.look_ahead_m(), 12.0);
    /// assert_eq!(config.return_threshold_m(), 10.0);
    /// # Ok::<(), detect_tiles::Error>(())
    /// ```
    #[must_use]
    pub fn paper_trial(camera: Camera) -> Self {
        Self {
            look_ahead_m: 12.0,
            zigzag: ZigZagConfig::paper_trial(),
            ret: ReturnConfig::paper_trial(),
            los_lookahead_m: Self::PAPER_LOS_LOOKAHEAD_M,
            ilos_gain_mps: Self::DEFAULT_ILOS_GAIN_MPS,
            route: RouteMapConfig::paper_trial(),
            cable: CableParams::PAPER_TRIAL,
            envelope_step_m: 0.1,
            detector: DetectorConfig::for_camera::<3>(&camera),
            camera,
            route_bearing_sigma_rad: Self::DEFAULT_ROUTE_BEARING_SIGMA_RAD,
            local_search_m: Self::DEFAULT_LOCAL_SEARCH_M,
            follow_miss_frames: Self::DEFAULT_FOLLOW_MISS_FRAMES,
            acquisition_beta_rad: Some(Self::DEFAULT_ACQUISITION_BETA_RAD),
            acquisition_legs: Self::DEFAULT_ACQUISITION_LEGS,
        }
    }

    /// The paper's method exactly: [`Self::paper_trial`] without this crate's improvements
    /// (the observed bearing alone, the search always about the route map's corridor, the
    /// paper's zig-zag from the start, follows given up only at the look-ahead's end, and
    /// plain LOS).
    ///
    /// ```
    /// use detect_tiles::Camera;
    /// use search::TrackerConfig;
    /// let camera = Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0)?;
    /// let config = TrackerConfig::paper_method(camera);
    /// assert!(config.route_bearing_sigma_rad().is_infinite());
    /// assert_eq!(config.local_search_m(), 0.0);
    /// assert_eq!((config.acquisition().0, config.ilos_gain_mps()), (None, 0.0));
    /// # Ok::<(), detect_tiles::Error>(())
    /// ```
    #[must_use]
    pub fn paper_method(camera: Camera) -> Self {
        Self {
            route_bearing_sigma_rad: f64::INFINITY,
            local_search_m: 0.0,
            follow_miss_frames: u32::MAX,
            acquisition_beta_rad: None,
            ilos_gain_mps: 0.0,
            ..Self::paper_trial(camera)
        }
    }

    /// The same with another standard deviation of the cable's direction about the route's
    /// tangent, the prior of the bearing fusion; `f64::INFINITY` follows the observed
    /// bearing alone (the paper).
    ///
    /// ```
    /// use detect_tiles::Camera;
    /// use search::TrackerConfig;
    /// let camera = Camera::try_new(1.0, 0.8, 2.0)?;
    /// let config = TrackerConfig::paper_trial(camera).with_route_bearing_sigma_rad(0.2)?;
    /// assert_eq!(config.route_bearing_sigma_rad(), 0.2);
    /// assert!(TrackerConfig::paper_trial(camera).with_route_bearing_sigma_rad(-1.0).is_err());
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`TrackerError::InvalidBearingSigma`] for NaN or a value at or below zero.
    pub fn with_route_bearing_sigma_rad(self, sigma_rad: f64) -> Result<Self, TrackerError> {
        if sigma_rad.is_nan() || sigma_rad <= 0.0 {
            return Err(TrackerError::InvalidBearingSigma);
        }
        Ok(Self {
            route_bearing_sigma_rad: sigma_rad,
            ..self
        })
    }

    /// The same with another local-search distance `D_trust`, m (0: none, the paper).
    ///
    /// ```
    /// use detect_tiles::Camera;
    /// use search::TrackerConfig;
    /// let camera = Camera::try_new(1.0, 0.8, 2.0)?;
    /// let config = TrackerConfig::paper_trial(camera).with_local_search_m(12.0)?;
    /// assert_eq!(config.local_search_m(), 12.0);
    /// assert!(TrackerConfig::paper_trial(camera).with_local_search_m(f64::NAN).is_err());
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`TrackerError::InvalidLocalSearch`] unless finite and non-negative.
    pub fn with_local_search_m(self, distance_m: f64) -> Result<Self, TrackerError> {
        if !(distance_m.is_finite() && distance_m >= 0.0) {
            return Err(TrackerError::InvalidLocalSearch);
        }
        Ok(Self {
            local_search_m: distance_m,
            ..self
        })
    }

    /// The same with another number of consecutive classified frames without a line after
    /// which a follow is given up (`u32::MAX`: only at the segment's end, the paper).
    ///
    /// ```
    /// use detect_tiles::Camera;
    /// use search::TrackerConfig;
    /// let camera = Camera::try_new(1.0, 0.8, 2.0)?;
    /// let config = TrackerConfig::paper_trial(camera).with_follow_miss_frames(5)?;
    /// assert_eq!(config.follow_miss_frames(), 5);
    /// assert!(TrackerConfig::paper_trial(camera).with_follow_miss_frames(0).is_err());
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`TrackerError::InvalidLocalSearch`] for 0 (a follow would end at once).
    pub fn with_follow_miss_frames(self, frames: u32) -> Result<Self, TrackerError> {
        if frames == 0 {
            return Err(TrackerError::InvalidLocalSearch);
        }
        Ok(Self {
            follow_miss_frames: frames,
            ..self
        })
    }

    /// Consecutive classified frames without a line after which a follow is given up.
    #[must_use]
    pub fn follow_miss_frames(&self) -> u32 {
        self.follow_miss_frames
    }

    /// The same with another acquisition sweep: the first `legs` zig-zag legs of a survey
    /// that starts with no accepted observation are flown at the fixed angle `beta_rad`
    /// instead of `beta(sigma)`; `None` (or `legs = 0`) flies the paper's zig-zag from the
    /// start.
    ///
    /// ```
    /// use detect_tiles::Camera;
    /// use search::TrackerConfig;
    /// let camera = Camera::try_new(1.0, 0.8, 2.0)?;
    /// let config = TrackerConfig::paper_trial(camera).with_acquisition(Some(1.2), 3)?;
    /// assert_eq!(config.acquisition(), (Some(1.2), 3));
    /// assert!(TrackerConfig::paper_trial(camera).with_acquisition(Some(1.6), 2).is_err());
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`TrackerError::Guidance`] with [`crate::Error::InvalidAngle`] unless `beta_rad`
    /// lies in `(0, pi/2)`.
    pub fn with_acquisition(self, beta_rad: Option<f64>, legs: u32) -> Result<Self, TrackerError> {
        if let Some(b) = beta_rad
            && !(b > 0.0 && b < core::f64::consts::FRAC_PI_2)
        {
            return Err(TrackerError::Guidance(crate::Error::InvalidAngle));
        }
        Ok(Self {
            acquisition_beta_rad: beta_rad,
            acquisition_legs: legs,
            ..self
        })
    }

    /// The acquisition sweep: its zig angle (rad, `None` when off) and number of legs.
    #[must_use]
    pub fn acquisition(&self) -> (Option<f64>, u32) {
        (self.acquisition_beta_rad, self.acquisition_legs)
    }

    /// The standard deviation of the cable's direction about the route's tangent, rad.
    #[must_use]
    pub fn route_bearing_sigma_rad(&self) -> f64 {
        self.route_bearing_sigma_rad
    }

    /// The local-search distance `D_trust`, m.
    #[must_use]
    pub fn local_search_m(&self) -> f64 {
        self.local_search_m
    }

    /// The same with another cable-following look-ahead `L_wp`.
    ///
    /// ```
    /// use detect_tiles::Camera;
    /// use search::TrackerConfig;
    /// let camera = Camera::try_new(1.0, 0.8, 2.0)?;
    /// let config = TrackerConfig::paper_trial(camera).with_look_ahead_m(6.0)?;
    /// assert_eq!(config.look_ahead_m(), 6.0);
    /// assert!(TrackerConfig::paper_trial(camera).with_look_ahead_m(0.0).is_err());
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`TrackerError::InvalidLookAhead`] unless finite and positive.
    pub fn with_look_ahead_m(self, look_ahead_m: f64) -> Result<Self, TrackerError> {
        if !(look_ahead_m.is_finite() && look_ahead_m > 0.0) {
            return Err(TrackerError::InvalidLookAhead);
        }
        Ok(Self {
            look_ahead_m,
            ..self
        })
    }

    /// The same with other zig-zag angles `beta_min`, `beta_max`.
    ///
    /// # Errors
    /// [`TrackerError::Guidance`] with the zig-zag's error.
    pub fn with_zigzag_angles(
        self,
        beta_min_rad: f64,
        beta_max_rad: f64,
    ) -> Result<Self, TrackerError> {
        let zigzag = ZigZagConfig::try_new(beta_min_rad, beta_max_rad, self.route.limits())?;
        Ok(Self { zigzag, ..self })
    }

    /// The same with another return-to-route threshold (beyond the envelope), m.
    ///
    /// # Errors
    /// [`TrackerError::Guidance`] with the return logic's error.
    pub fn with_return_threshold_m(self, threshold_m: f64) -> Result<Self, TrackerError> {
        let ret = ReturnConfig::try_new(threshold_m)?
            .with_tangent_baseline_m(self.ret.tangent_baseline_m())?;
        Ok(Self { ret, ..self })
    }

    /// The same with another LOS lookahead `Delta` and ILOS integral gain `kappa` (0 for
    /// plain LOS used as a heading law).
    ///
    /// # Errors
    /// [`TrackerError::Guidance`] with the ILOS configuration's error.
    pub fn with_los(self, lookahead_m: f64, kappa_mps: f64) -> Result<Self, TrackerError> {
        IlosConfig::try_new(lookahead_m, kappa_mps)?;
        Ok(Self {
            los_lookahead_m: lookahead_m,
            ilos_gain_mps: kappa_mps,
            ..self
        })
    }

    /// The same with another route map configuration (its limits become the envelope's and
    /// the zig-zag's).
    ///
    /// # Errors
    /// [`TrackerError::Guidance`] if the zig-zag angles cannot be kept (not expected).
    pub fn with_route(self, route: RouteMapConfig) -> Result<Self, TrackerError> {
        let zigzag = ZigZagConfig::try_new(
            self.zigzag.beta_min_rad(),
            self.zigzag.beta_max_rad(),
            route.limits(),
        )?;
        Ok(Self {
            route,
            zigzag,
            ..self
        })
    }

    /// The same with another cable, and envelope step (the table's `h`), m.
    ///
    /// # Errors
    /// [`TrackerError::InvalidEnvelopeStep`] unless the step is finite and positive.
    pub fn with_cable(
        self,
        cable: CableParams,
        envelope_step_m: f64,
    ) -> Result<Self, TrackerError> {
        if !(envelope_step_m.is_finite() && envelope_step_m > 0.0) {
            return Err(TrackerError::InvalidEnvelopeStep);
        }
        Ok(Self {
            cable,
            envelope_step_m,
            ..self
        })
    }

    /// The same with another detector configuration (e.g. [`DetectorConfig::for_camera`]
    /// for the grid size in use).
    #[must_use]
    pub fn with_detector(self, detector: DetectorConfig) -> Self {
        Self { detector, ..self }
    }

    /// The same with another camera (the detector thresholds are kept).
    #[must_use]
    pub fn with_camera(self, camera: Camera) -> Self {
        Self { camera, ..self }
    }

    /// `L_wp`, m.
    #[must_use]
    pub fn look_ahead_m(&self) -> f64 {
        self.look_ahead_m
    }

    /// `beta_min`, rad.
    #[must_use]
    pub fn beta_min_rad(&self) -> f64 {
        self.zigzag.beta_min_rad()
    }

    /// `beta_max`, rad.
    #[must_use]
    pub fn beta_max_rad(&self) -> f64 {
        self.zigzag.beta_max_rad()
    }

    /// The return-to-route threshold beyond the envelope, m.
    #[must_use]
    pub fn return_threshold_m(&self) -> f64 {
        self.ret.threshold_m()
    }

    /// LOS lookahead distance `Delta`, m.
    #[must_use]
    pub fn los_lookahead_m(&self) -> f64 {
        self.los_lookahead_m
    }

    /// ILOS integral gain `kappa`, m/s.
    #[must_use]
    pub fn ilos_gain_mps(&self) -> f64 {
        self.ilos_gain_mps
    }

    /// The route map configuration.
    #[must_use]
    pub fn route(&self) -> RouteMapConfig {
        self.route
    }

    /// The cable parameters.
    #[must_use]
    pub fn cable(&self) -> CableParams {
        self.cable
    }

    /// The envelope limits (the route map's).
    #[must_use]
    pub fn limits(&self) -> SigmaLimits {
        self.route.limits()
    }

    /// The envelope table step, m.
    #[must_use]
    pub fn envelope_step_m(&self) -> f64 {
        self.envelope_step_m
    }

    /// The detector configuration.
    #[must_use]
    pub fn detector(&self) -> DetectorConfig {
        self.detector
    }

    /// The camera.
    #[must_use]
    pub fn camera(&self) -> Camera {
        self.camera
    }

    pub(crate) fn zigzag(&self) -> ZigZagConfig {
        self.zigzag
    }

    pub(crate) fn ret(&self) -> ReturnConfig {
        self.ret
    }

    pub(crate) fn ilos(&self) -> Result<IlosConfig, crate::Error> {
        IlosConfig::try_new(self.los_lookahead_m, self.ilos_gain_mps)
    }
}
