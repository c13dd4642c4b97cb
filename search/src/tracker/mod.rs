//! The tracker: one object that turns each control step's pose, time and (sometimes) camera
//! frame result into a guidance command, and keeps the route map current.
//!
//! # The frame: a straight prior or a route prior
//!
//! The tracker works in along/cross coordinates of a frame `F`
//! ([`TrackFrame`](cable_frame::TrackFrame)); everything after the frame (route map, LOS,
//! zig-zag, return, corridors) sees only those coordinates, and every command's heading is
//! turned into the world through the frame's tangent at the vehicle.
//!
//! - **Straight prior, [`CableFrame`](cable_frame::CableFrame)** (the default,
//!   [`Tracker::from_prior`]): one axis fitted to the prior by total least squares. Use it
//!   for a near-straight prior, such as the paper's 120 m trial cable. Its lateral
//!   coordinate is the offset from that one axis, so on a bent route the prior itself
//!   lies tens of metres off the axis, the envelope and the zig-zag are drawn about the
//!   axis, not the route, and a route that turns back along the axis is refused
//!   ([`DoublesBack`](cable_frame::Error::DoublesBack)).
//! - **Route prior, [`RouteFrame`](cable_frame::RouteFrame)**
//!   ([`Tracker::from_route_prior`]): KP (arc length along the prior polyline) and DCC
//!   (offset across it). Use it for any prior with alter-course points: route nodes are
//!   evenly spaced in KP, observations are associated by KP, the envelope grows along KP,
//!   zig-zag legs and LOS segments are drawn in KP/DCC and flown through the local route
//!   tangent ([`TrackPose::heading_to_world_rad`](cable_frame::TrackPose::heading_to_world_rad),
//!   which also allows for KP running at twice the rate near the inside of a bend), so
//!   they bend with the route: a leg that crosses an alter-course point stays within its
//!   DCC bounds (`tests/tracker_route_loop.rs` flies one round a 90 degree bend), and
//!   return is normal to the local leg. Each step locates the vehicle with a
//!   [`KpHint`](cable_frame::KpHint) about its last KP, so that where another part of the
//!   route comes nearer (the far side of a hairpin or a loop) it is not taken. The hint's
//!   half width is `w = 2 |p - p_last| + sigma_max + R`: inside the map's one-to-one reach KP
//!   changes at most twice as fast as the position (its stretch near an inner bisector has
//!   slope 2), the measured displacement covers any speed and any navigation jump, and
//!   `sigma_max + R` (the widest envelope and the return threshold, the largest offset at
//!   which the tracker steers by the route) covers the inner side of a bend beyond the
//!   reach, where KP is not Lipschitz. A detection is looked for about the vehicle's KP with
//!   the distance from the vehicle to it in place of `|p - p_last|`. The first step
//!   searches every leg. The frame costs one [`RouteVertex`](cable_frame::RouteVertex)
//!   (72 bytes) per prior point and a lookup of O(log m + w) per step for m points and w
//!   legs in the window.
//!
//!   Where a bend is tighter than the envelope (its one-to-one reach,
//!   [`RouteFrame::inner_reach_m`](cable_frame::RouteFrame::inner_reach_m), below
//!   `sigma_max`: a hairpin narrower than twice the envelope), a zig-zag waypoint on its
//!   inner side could have no world point that maps back to it, and a search flying for it
//!   circled without progress. Each step therefore caps the corridor's half width at half
//!   the frame's reach ([`TrackFrame::cross_reach_m`](cable_frame::TrackFrame::cross_reach_m))
//!   over the KP span a leg planned now can cover, `2 sigma_max / tan(beta_min) + L_wp`
//!   (a 20 m hairpin: 5 m instead of 14.14 m, and the search gets round). The straight
//!   frame's reach is infinite: no cap.
//!
//! On a straight prior both give the same commands up to rounding (a property test
//! compares them); the straight frame is kept as the default because it is bit-for-bit the
//! frame every existing user, the C interface and the embedded example were built on.
//!
//! # One camera frame, end to end
//!
//! 1. A frame result carries the tiles and the pose **at which the image was taken**; the
//!    observation is projected with that pose, not the current one (detect-tiles:
//!    [`BodyObservation::to_cable`](cable_detect_tiles::BodyObservation::to_cable)).
//! 2. A line detection switches to [`Mode::Follow`] and sets the follow segment from
//!    the observation to the waypoint `L_wp` ahead, `x_wp = x_obs + L_wp cos(beta)`,
//!    `y_wp = y_obs + L_wp sin(beta)`; LOS ([`Ilos`](crate::Ilos), plain LOS with
//!    `kappa = 0`) steers along it.
//! 3. The observation enters the route map's consecutive filter; an accepted run re-solves
//!    the map ([`StepReport::route_updated`]).
//! 4. Frames without a line keep the current segment. When the vehicle's along-segment
//!    progress passes its end without a new detection, the run ends
//!    ([`RouteMap::end_run`](cable_graph::RouteMap::end_run); accepted observations were
//!    solved for as they came, so nothing needs re-solving) and the tracker searches:
//!    zig-zag legs ([`ZigZag`](crate::ZigZag)) inside the envelope about the estimated
//!    route, through [`RouteCorridor`], the route map as a [`Corridor`](crate::Corridor).
//! 5. Beyond the envelope by more than the return threshold, in any mode but Done: return
//!    normal to the route ([`ReturnToRoute`](crate::ReturnToRoute)); once back inside the
//!    envelope, search again. A follow that ran away (after a false detection) ends its run.
//!    Detections made while returning still reach the filter, but do not steer: the vehicle
//!    is where the cable cannot physically be.
//! 6. Past the end of the planned interval in the survey direction: a final solve, then
//!    [`Mode::Done`], which holds (heading kept, target the vehicle itself) until
//!    [`Tracker::start_follow_up`] reverses the direction and starts a survey from the
//!    updated route and envelope, in Search mode from wherever the vehicle is.
//!
//! A vehicle outside the corridor's along range (a survey starts at its first node and
//! navigation noise puts it a little before; a follow-up starts just past its end) zig-zags
//! at once (`zigzag_at_once`): the leg is planned from the nearest point of the range and
//! flown from the vehicle. Only if no leg can be planned does the vehicle head for the route
//! `L_wp` ahead.
//!
//! # The rules, in priority order
//!
//! Each step first gathers its facts (a line detection and its follow segment, the end
//! of the interval, the return-to-route hysteresis, whether the follow still holds), then
//! one `match` decides the next phase; the first rule that applies wins. "Item" is the
//! frame walk above, "change" the list below.
//!
//! | # | phase | fact | next | rule |
//! |---|---|---|---|---|
//! | 1 | Done | any | stay (hold) | item 6 |
//! | 2 | any | past the interval's end, by the done distance | Done, after a final solve | item 6 |
//! | 3 | any | beyond the envelope by the return threshold | Return | paper's return to route; item 5 |
//! | 4 | any | a detection whose follow holds | Follow its segment | paper's cable following; item 2 |
//! | 5 | any | a detection whose follow does not hold | Search, restarted | item 4 |
//! | 6 | Return | back inside the envelope | Search, restarted | item 5 |
//! | 7 | Follow | the follow holds | stay | paper's cable following; item 4 |
//! | 8 | Follow | segment used up, or the miss budget spent | Search, restarted | paper; item 4, `miss_budget` |
//! | 9 | Search | none of the above | stay (the next leg once this one is used up) | paper's search |
//!
//! A follow *holds* while the vehicle has not passed its segment's end and fewer than
//! [`TrackerConfig::follow_miss_frames`] classified frames in a row showed no line
//! (`miss_budget`). Detections while returning (rule 3 before rule 4) reach the route map's
//! filter but do not steer: the vehicle is where the cable cannot physically be.
//!
//! One transition function is the only place the mode changes, and it does the resets: a
//! change of mode restarts the ILOS integral, a (re)started search also the zig-zag sides,
//! entering Return drops the local search's anchor, and a follow that ends (one under way,
//! or one that this step's detection began) ends the route map's run.
//!
//! # Beyond the paper: the improvements, each a named switch
//!
//! Every change this workspace makes to the paper's method, in every crate, is one
//! [`Improvement`], switched on or off by name in [`Improvements::enabled`] (an
//! [`ImprovementSet`]; in a mission file or a `cable-survey` scenario,
//! `improvements = ["bearing_fusion", "local_search", ...]`). [`TrackerSettings::paper_trial`]
//! has the default ones ([`ImprovementSet::DEFAULT`]: all but `curvature`, change 15);
//! [`TrackerSettings::paper_method`] none: the paper's method end to end,
//! tracker, cost function and detection rule. A switch that is off gives the paper's
//! behaviour whatever its parameter says. Each change is physically motivated:
//!
//! 1. **`zigzag_at_once`**: a vehicle just outside the corridor's along range (a survey
//!    starts at its first node, and navigation noise puts the estimate a few centimetres
//!    before it) plans its leg from the nearest point of the range. Off, no leg can be
//!    planned there and the survey starts with a straight `L_wp` leg along the prior. The
//!    paper ("the AUV starts searching for the cable within the initial search area") fits
//!    either reading.
//! 2. **`bearing_fusion`** (module `bearing`): the followed bearing is the detector's line
//!    bearing fused with the estimated route's tangent, weighted by their variances
//!    ([`Improvements::route_bearing_sigma_rad`], 8 deg). The tile quantisation makes a
//!    two-tile bearing nearly uninformative (sd ~40 deg), while the cable runs along its
//!    route within a few degrees: the vehicle stays on the cable between detections.
//! 3. **`local_search`** (module `local`): when a follow is lost, the zig-zag first sweeps a
//!    narrow band about the last confirmed observation's lateral offset carried along the
//!    route, with the catenary envelope grown from that observation, for
//!    [`Improvements::local_search_m`] (`D_trust`, 24 m) along the route. Only an observation
//!    that continues a run anchors it: at the GPU rate isolated false positives otherwise
//!    pinned the search.
//! 4. **`miss_budget`**: a follow is also given up after [`Improvements::follow_miss_frames`]
//!    (20) consecutive classified frames without a line. At the paper's CPU rate (4.5 s,
//!    0.9 m per frame) that is 18 m, beyond `L_wp`, so the paper's rule is unchanged; at the
//!    GPU's 0.3 s it stops false positives from holding the vehicle on a parallel track.
//! 5. **`integral_los`**: ILOS ([`Ilos`](crate::Ilos), `kappa` =
//!    [`Improvements::DEFAULT_ILOS_GAIN_MPS`], 0.2 m/s, `Delta = 3 m`) instead of plain LOS
//!    as a heading law, which holds a cross current at a steady offset of
//!    `Delta V_c / sqrt(U^2 - V_c^2)` (0.45 to 0.75 m in the trial's current, against a
//!    1.15 m half footprint). The paper's "LOS ... to minimise the impact of currents" allows
//!    integral LOS too: this is partly another reading of the same sentence.
//! 6. **`acquisition_sweep`** ([`Improvements::acquisition`], 85 degrees, 2 legs): a survey
//!    that starts with no accepted observation flies its first legs nearly across the route,
//!    one to an edge and one across the whole envelope, then the paper's zig-zag. At
//!    `beta_max = 50 deg` the first crossing of a 7.5 m offset comes 6 to 30 m along; at 85
//!    degrees within about 3 m. It costs distance.
//! 7. **`route_anchor`** (cable-graph): every route node is anchored towards its prior with
//!    one `sigma_max` shared over a catenary length. Off, the paper's `F(X)` of shape and
//!    observation factors, with only the anchor that keeps it well posed
//!    ([`RouteMapSettings::WELL_POSED_ANCHOR_SIGMA_M`](cable_graph::route::RouteMapSettings::WELL_POSED_ANCHOR_SIGMA_M),
//!    10 km per node; a hundred times weaker moves no estimate by a millimetre, as
//!    cable-graph's `tests/route_paper_method.rs` checks).
//! 8. **`robust_kernel`** (cable-graph): a Cauchy kernel on the observation factors. Off,
//!    least squares, the paper's Levenberg-Marquardt without a kernel.
//! 9. **`line_checks`** (detect-tiles): a line is refused when every tile is marked, the
//!    scatter is isotropic, or the fit fails the residual threshold. Off, the paper's "at
//!    least two tiles" alone
//!    ([`DetectorConfig::with_line_checks`](cable_detect_tiles::DetectorConfig::with_line_checks)).
//! 10. **`kept_evidence`** (cable-graph): a follow-up survey continues the first survey's
//!     graph ([`RouteMap::continue_follow_up`](cable_graph::RouteMap::continue_follow_up)):
//!     the same prior, and every accepted observation's factor with the weight and kernel it
//!     had, so the follow-up refines what was confirmed and cannot drag it away. Off, the
//!     paper's hand-over: the updated route becomes the follow-up's prior and the factors
//!     are dropped, leaving a confirmed section held only by the anchors and the shape
//!     factors. The route map's factor storage then holds both surveys' factors (about
//!     `2 n`, as [`RouteBuffers`](cable_graph::RouteBuffers) provides); a run that does not
//!     fit is refused and reported, and nothing already in the graph is dropped.
//! 11. **`run_span`** (cable-graph): a run is accepted once it has `N_obs` observations
//!     that also span [`Improvements::MIN_RUN_SPAN_M`] (1 m) in `x_c`
//!     ([`RouteMapSettings::min_run_span_m`](cable_graph::route::RouteMapSettings::min_run_span_m);
//!     one subtraction per observation, one `f64` of configuration). At the GPU's 0.3 s an
//!     image overlaps the last by 95 % (0.06 m of travel against a 1.7 m footprint), so
//!     three frames of one patch of texture are `N_obs` observations within a few
//!     decimetres: in seed 75 of `field-trial-gpu` such a cluster (0.43 m, then 0.33 m in
//!     the follow-up) passed the paper's filter, closed the envelope to +/-3 m about the
//!     prior and kept the cable 7.5 m away out of both surveys (0.0 % inspected; with the
//!     span 100 %). At the CPU's 4.5 s consecutive frames are 0.9 m apart and a run of three
//!     spans about 1.3 to 1.8 m: a 2 m span cost `anchor-drag` 4.6 points of inspection on
//!     tuning seeds, 1 m nothing measurable. A run that never spans it is dropped when its
//!     follow ends, as a short run is. Off, `N_obs` alone.
//! 12. **`confirmed_span`** (module `evidence`): the corridor the tracker searches in does
//!     not close below `sigma_max` until the accepted evidence is confirmed: a run accepted
//!     with at least one line per four classified frames since its first observation, or
//!     accepted observations spanning [`Improvements::CONFIRMED_SPAN_M`] (5 m) along the
//!     route. The route map's estimate and envelope are unchanged. At the GPU's 0.3 s
//!     isolated false positives near the prior fall within `d_obs` of each other by chance:
//!     in seeds 99 and 55 of `field-trial-gpu` three lines among some forty frames over 2 to
//!     3 m passed the filter (and the span), closed the envelope to +/-3 m about the prior
//!     and kept the cable 7.5 m away out of both surveys (2.2 % and 3.3 % combined
//!     inspection; with the switch 53.3 % and 45.7 %; seeds 1 to 100: worst 2.2 % -> 45.7 %,
//!     mean 97.3 % -> 98.6 %). At the CPU's 4.5 s every accepted run is dense, and every
//!     other shipped scenario flies exactly as without it (20 runs each). Floor by span
//!     alone (no density test) cost `field-trial` 4.8 points of inspection on tuning seeds.
//!     Cost: 24 bytes of tracker state, a few comparisons per classified frame. Off, the
//!     route map's envelope as it is.
//! 13. **`free_heading`** (cable-graph): the route graph's shape factor allows a lateral shift
//!     of at least `psi_max h` per spacing `h`, where `psi_max = sqrt(2 sigma_max / R0)`
//!     ([`Envelope::heading_allowance_rad`](cable_catenary::Envelope::heading_allowance_rad),
//!     0.48 rad for the trial cable) is the steepest a cable can cross the route while it
//!     stays within `sigma_max` of it and bends no tighter than its lay radius
//!     ([`RouteMapSettings::free_heading`](cable_graph::route::RouteMapSettings::free_heading)).
//!     The paper's catenary allowance grows from 0 at an observation, which holds the cable
//!     parallel to the prior there: a cable that crosses the prior at an angle, or meanders
//!     about it, could only be matched by shifting the whole route. Off, the paper's shape
//!     factor. Cost: one square root per solve.
//! 14. **`lateral_runs`** (cable-graph and the tracker): an observation continues the run
//!     when it lies within `d_obs` of the last one across the route and within
//!     [`Improvements::RUN_GAP_M`] (10 m) along it
//!     ([`RouteMapSettings::run_gap_m`](cable_graph::route::RouteMapSettings::run_gap_m)),
//!     and the tracker ends the run after more than [`Improvements::RUN_GAP_FRAMES`] (4)
//!     classified frames in a row without a line. The paper's test is the Euclidean
//!     distance: at the CPU rate a cable followed at 0.2 m/s is detected in about one frame
//!     in seven (13 % recall), two lines with two misses between them are 2.7 m apart along
//!     the route, and the run breaks although both lie on the cable; most true observations
//!     never reach the map. Across the route the two lines agree within the tile size. The
//!     frame count keeps chance false positives from chaining: at the GPU's 0.3 s four
//!     frames are 1.2 s, and at the CPU rate a limit of 8 frames let three false positives
//!     13 and 28 s apart, within 2 m across, form a run (seed 30 of `field-trial`: 17.4 %
//!     combined inspection, 60.9 % without the change, 100 % with the limit of 4). Off,
//!     the paper's distance test. Cost: one `u32` of tracker state, one comparison per
//!     observation.
//! 15. **`curvature`** (cable-graph; not in the default set): the route graph's shape prior
//!     is the cable's curvature. A bend factor on every three consecutive nodes holds the
//!     second difference of the estimate to the prior's with standard deviation
//!     [`Improvements::CURVATURE_SCALE`] (2) lay curvatures, `2 h^2 / R0`, and the
//!     first-difference factors hold the heading relative to the prior to `psi_max h` at
//!     every node instead of the catenary's allowance, which is stiff next to every
//!     observation
//!     ([`RouteMapSettings::curvature_scale`](cable_graph::route::RouteMapSettings::curvature_scale)).
//!     The estimate then takes the slope and bend the observations show and carries them
//!     on past the last one, where the first difference turns back to the prior's
//!     direction. Off by default because the route map then solves the whole chain at every
//!     accepted run (its window's bound holds for a tridiagonal chain only), and because
//!     it needs bend storage (80 B per node) that the owned tracker and the C ABI do not
//!     have. Cost: the pentadiagonal solve, about 1.6 to 5 times the tridiagonal one per
//!     iteration (the cable-graph README has the figures).
//!
//!     Together, on seeds the choices were not made on (13 and 14 were tuned on seeds
//!     7001 to 7060 and 101 to 200): `field-trial` seeds 1 to 100, combined inspection
//!     80.2 % -> 86.3 % on the mean, 57.6 % -> 66.3 % at the tenth percentile, worst run
//!     39.1 % -> 40.2 %; `field-trial-gpu` seeds 1 to 100, worst run 45.7 % -> 95.7 %. The
//!     route learns the cable's shape: on `rotated-prior` (20 tuning seeds) the route's RMS
//!     error falls from 10.4 m to 4.3 m (the prior's 10.35 m). What they cost: on the
//!     parallel-ridges worlds the route follows a coherent false line as readily as the
//!     cable, and at per-tile 0.5 more often than before (the workspace README has the
//!     figures).
//!
//! What each is worth is measured by the simulator, on the same seeds, for any scenario:
//!
//! ```text
//! cargo run --release -p cable-survey -- --ablation --scenario examples/scenarios/field-trial.toml --runs 20
//! ```
//!
//! flies the paper's method, the default improvements, all but each one of them and the
//! default ones with each of the others (`--json` for an array of objects); the workspace
//! README shows its tables for the field trial, its GPU variant and the earlier
//! simulation's rates.
//!
//! # Navigation faults
//!
//! Before the rules, each step's pose is checked against a speed bound from the last
//! trusted pose ([`NavigationSettings`]): a pose that jumped further than the vehicle can
//! have moved is not trusted until the navigation confirms it with
//! [`NavigationSettings::confirm_poses`] consistent poses at the new place, or the caller
//! sets [`StepInput::nav_reset`]. An untrusted step repeats the last command
//! ([`StepReport::pose`] is [`PoseCheck::Held`]) and changes nothing but the check and the
//! time. Rule 2 needs the vehicle to have flown [`NavigationSettings::done_distance_m`] past
//! the end, and [`Tracker::resume`] leaves Done to carry the same survey on.
//!
//! A frame result is then checked against the last [`POSE_HISTORY`] trusted poses: one
//! re-delivered (the same [`FrameResult::image_time_s`] as the last used), out of order (an
//! earlier one: a newer image's result came first) or taken at a pose the vehicle was not
//! near at that time is ignored, reported in [`StepReport::frame_refused`]
//! and counted ([`Tracker::frame_counts`]). A line observed beyond the envelope by more than
//! the return threshold never steers, in any mode (item 5): it reaches the route map's
//! filter only.
//!
//! # The speed request
//!
//! Every [`Command`] carries a [`SpeedRequest`] besides its heading: hold station in Done,
//! slow while following once no classifier result has arrived for
//! [`SpeedSettings::slow_after_s`], cruise otherwise (module `speed`).
//!
//! # Failure behaviour
//!
//! Settings are validated once ([`TrackerSettings::build`] into a [`TrackerConfig`], naming
//! the bad field; then [`Tracker::try_new`]). A step checks
//! its input first (non-finite or reversed time, a pose or observation that overflows, a
//! frame's navigation covariance that is not a covariance: module `nav_covariance`) and
//! changes nothing on error; after that nothing fails: a route map refusal (an observation
//! beyond the route ends, full storage) is reported in [`StepReport::route_error`] and
//! guidance goes on. A step never panics and never allocates: with the `no-panic` feature,
//! `Tracker::step` carries a `#[no_panic]` proof that fails to link if the compiler finds a
//! panic path (`tests/no_panic.rs`, release build with fat LTO).

mod bearing;
mod config;
mod error;
mod evidence;
mod frame_guard;
mod improvement;
mod local;
mod machine;
mod nav_covariance;
mod nav_guard;
mod owned;
mod phase;
mod route_corridor;
mod search;
mod settings;
mod speed;
mod start;
mod types;

pub use config::TrackerConfig;
pub use error::{Field, TrackerError};
pub use frame_guard::{FrameCounts, FrameRefusal, POSE_HISTORY};
pub use improvement::{Improvement, ImprovementSet};
pub use machine::{MAX_RANGE_M, Tracker};
pub use nav_covariance::{CovarianceFault, EIGEN_TOLERANCE, SYMMETRY_TOLERANCE};
pub use nav_guard::{NavigationSettings, PoseCheck};
pub use owned::OwnedTracker;
pub use route_corridor::RouteCorridor;
pub use settings::{
    Acquisition, GuidanceSettings, Improvements, LosSettings, ReturnSettings, TrackerSettings,
    ZigZagSettings,
};
pub use speed::{SpeedRequest, SpeedSettings};
pub use start::RouteStorageLengths;
pub use types::{Command, FrameResult, Mode, StepInput, StepReport};
