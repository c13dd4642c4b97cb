//! Layer 2: the cable route map.
//!
//! The prior route, resampled into `n` nodes evenly spaced along the cable frame's `x_c`
//! (`cable-frame`), is the graph's initial estimate; the unknowns are the nodes' 2-D positions
//! `x_i = (x_c,i, y_c,i)`. Accepted observations are measurements on them, never unknowns.
//!
//! # The factors
//!
//! ```text
//! shape        e_i = (x_{i+1} - x_i) - (x0_{i+1} - x0_i)      Omega_i = diag(1/a_along^2, 1/a_lat,i^2)
//! observation  e_k = z_k - x_k                                 W = I / sigma_obs^2, Cauchy kernel
//! anchor       e_k = x0_k - x_k                                W = I / (m sigma_anchor^2)
//! bend         e_i = (x_{i+2} - 2 x_{i+1} + x_i)
//!                    - (x0_{i+2} - 2 x0_{i+1} + x0_i)           Omega = I / sigma_b^2   (optional)
//! ```
//!
//! * `a_lat,i = envelope.segment_allowance_m(d_i, h)`: the lateral shift the catenary allows
//!   over one spacing `h` at the segment's along-distance `d_i` from the nearest accepted
//!   observation (0 when one lies in the segment, else the nearer end node's distance), which is
//!   a whole spacing when nothing was seen (the catenary's own rule beyond its table) and is
//!   floored by `cable_catenary::MIN_ALLOWANCE_FRACTION` so that it stays finite at `d = 0`;
//!   with [`RouteMapSettings::free_heading`] at least `psi_max h`, the shift of a cable that
//!   crosses the segment at the steepest heading relative to the prior it can have
//!   ([`cable_catenary::Envelope::heading_allowance_rad`]). The
//!   shape is therefore stiff next to what was seen and free far from it. Recomputed at every
//!   solve (for the window's segments in a windowed one), as `d_i` changes with every
//!   accepted run.
//! * `a_along` (default 0.01 m): nodes keep their along-track spacing. The observations say
//!   where the cable is across the route; nothing measures where a node is along it, and
//!   `x_c,k` is the correspondence itself. A tight `a_along` keeps every node at its `x_c` so
//!   that the map stays a function `y_c(x_c)` and the interpolating queries stay exact.
//! * Observation factors: see [`association`](self) below.
//! * Bend factors, with a curvature shape prior ([`RouteMapSettings::curvature_scale`] `= c >
//!   0`): `sigma_b = c h^2 / R0`, where `R0 = T0 / (mu_n w)` is the cable's lay radius, the
//!   tightest bend friction holds it in (121 m for the trial cable: `sigma_b` = 2.4 cm at
//!   `c = 2`, `h = 1.2 m`). The estimate may then take any shape whose curvature departs from
//!   the prior's by a few lay curvatures, and carries the slope the observations show on past
//!   the last one; the first-difference factors then hold `a_lat,i = psi_max h` at every node.
//!   The normal equations are block pentadiagonal ([`crate::block_pentadiagonal`]), and every
//!   re-solve is of the whole chain.
//! * Anchors: every node is anchored towards its prior, so the problem stays well posed with no
//!   observation. With [`AnchorCorrelation::CatenaryLength`] (the default), the `m` nodes of one
//!   catenary length share one `sigma_anchor = sigma_max` measurement.
//!
//! # Why the anchors are shared (numbers for the paper's trial)
//!
//! 100 nodes 1.2 m apart, prior 7.5 m off the true cable, a run of three observations
//! (`sigma_obs = 3 m`, so 0.33 m^-2 of information in all). The catenary makes the shape stiff
//! over the whole 120 m (the envelope reaches `sigma_max` only about 60 m from an observation),
//! so the route moves as one piece by `u`, held by the anchors' total information `I_a`:
//! `u = 7.5 * 0.33 / (0.33 + I_a)`. With independent anchors of `sigma_max` each,
//! `I_a = 100 / 14.14^2 = 0.5` and `u = 3 m`: the route stays 4.5 m from a cable that was just
//! seen three times, and with the Cauchy kernel it moves even less. That is the anchors
//! claiming the prior's offset is known to `14.14 / sqrt(100) = 1.4 m`, which the prior does
//! not know. Shared over a catenary length (`m` = 50 nodes here) `I_a = 0.01` and `u = 7.3 m`,
//! as in the paper, where the whole map moved onto the observations.
//!
//! # The consecutive-observation filter
//!
//! A run is a sequence of observations each within `d_obs` (Euclidean distance in the cable
//! frame) of the previous one. A run is accepted when it reaches `N_obs >= 2` observations;
//! from then on each further observation of the run is accepted as it comes. An observation
//! farther than `d_obs` from the previous one starts a new run and drops a run that never
//! reached `N_obs`, so an isolated detection never reaches the map. Frames without a
//! detection do not break a run (the vehicle may miss the cable in one image); the tracker
//! breaks it explicitly with [`RouteMap::end_run`] when tracking is lost.
//!
//! With [`RouteMapSettings::run_gap_m`] `= g > 0` the test is made across and along the
//! route apart: the next observation continues the run when
//! `|y_next - y_last| <= d_obs` and `|x_next - x_last| <= g`. Two detections of one cable
//! agree across the route within the tile size wherever along it they were made; along it
//! they are as far apart as the vehicle flew between them, which the Euclidean test counts
//! against them (at 0.2 m/s and one classified image every 4.5 s, two images that missed
//! the cable put the next line 2.7 m on). The caller bounds how many missed images a run may
//! reach across by ending it ([`RouteMap::end_run`]).
//!
//! # Association
//!
//! The accepted run's observations, sorted by `x_c`, are interpolated linearly to every node
//! between its first and last (`y'_obs` at `x_c,k`); a run spanning less than one node spacing
//! gives the node nearest its mean `x_c` its mean `y_c`. The factor's target keeps the node's
//! own `x_c,k`. Alternatives (nearest node per observation, observation unknowns, information
//! split over a run) are discussed in the `association` source module. Each accepted
//! observation re-associates its run (only the newest run can grow, so earlier runs' factors
//! stay as they are) and re-solves the map.
//!
//! # Solving
//!
//! Layer 1's robust Gauss-Newton / Levenberg-Marquardt ([`Solver`](crate::Solver)), starting
//! from the current estimate, then layer 1's marginal covariances. During a survey each
//! accepted observation re-solves only a window about the new evidence
//! ([`RouteMap::solve`]): the nodes it can move by more than the window tolerance
//! ([`SolverConfig::window_tolerance_m`](crate::SolverConfig::window_tolerance_m), 1 mm),
//! found from the shape and anchor informations (the coupling gains of the elimination
//! decay along the chain; the derivation is in the `window` source module), with the
//! window's neighbours held. O(w) per iteration for a window of `w` nodes, whatever the
//! route's length. [`RouteMap::solve_full`] solves the whole chain exactly, O(n) per
//! iteration: at the end of a survey, and on request.
//!
//! # The envelope
//!
//! `sigma(x_c) = clamp(y(d), sigma_min, sigma_max)` of the along-route distance `d` to the
//! nearest accepted observation, and `sigma_max` with none. `d` comes from a distance transform
//! over the node intervals (module `nearest`), rebuilt by a full solve and updated about each
//! accepted observation (only as far as the envelope reaches), O(1) per query; it is
//! exact except when the query point lies between two observations of the same node interval,
//! where it is overestimated by less than half a spacing (a wider, safe envelope).

mod association;
mod config;
mod error;
mod grid;
mod index;
mod map;
mod nearest;
mod outcome;
mod storage;
mod store;
mod window;

pub use config::{
    AnchorCorrelation, MAX_COORDINATE_M, MAX_SIGMA_M, MIN_SIGMA_M, RouteMapConfig, RouteMapSettings,
};
pub use error::{Capacity, ConfigField, RouteError};
pub use map::{OwnedRouteMap, RouteMap};
pub use outcome::{FilterOutcome, RouteNode, SolveReport};
pub use storage::{
    BEND_ZERO, BETWEEN_ZERO, FactorSlot, NodeSlot, ObservationSlot, RouteBuffers, RouteSlices,
    RouteStorage, UNARY_ZERO,
};
pub use store::RouteStore;
