//! Property tests of `cable-frame` against independent geometry.
//!
//! Expected values are computed here with plain trigonometry on `f64` (north/east
//! components written out by hand), never by calling the function under test a second
//! time. Tolerances are derived from the magnitudes involved: an `f64` operation on a
//! value of magnitude `T` rounds by at most `EPS * T / 2`, so a chain of a few products
//! and sums of world coordinates up to `T` is exact to a small multiple of `EPS * T`.

use core::f64::consts::{FRAC_PI_2, PI, TAU};

use cable_frame::{BodyOffset, CableFrame, CablePoint, Pose2, SurveyInterval, wrap_angle_rad};
use nalgebra::Point2;
use proptest::prelude::*;

const EPS: f64 = f64::EPSILON;

/// Largest world coordinate the tests use (a UTM-like magnitude).
const WORLD_M: f64 = 1e6;

/// Shortest angular distance between two angles, in `[0, pi]`, computed without the
/// crate's `wrap_angle_rad` so that it can check it.
fn angle_distance_rad(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

/// World coordinate strategy: anywhere within `WORLD_M` of the origin.
fn coord() -> impl Strategy<Value = f64> {
    -WORLD_M..WORLD_M
}

/// Any heading, including the exact cardinal directions and several turns either way.
fn heading() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(FRAC_PI_2),
        Just(PI),
        Just(-PI),
        Just(-FRAC_PI_2),
        -4.0 * PI..4.0 * PI,
    ]
}

/// A cable frame given directly by origin and heading.
fn frame() -> impl Strategy<Value = CableFrame> {
    (coord(), coord(), heading()).prop_map(|(x, y, h)| {
        CableFrame::try_from_origin_heading(Point2::new(x, y), h).expect("finite input")
    })
}

/// Expected cable coordinates of a world point for a frame with origin `o` and heading
/// `theta`: `x_c = (p - o) . (cos, sin)`, `y_c = (p - o) . (-sin, cos)`.
fn expected_cable(o: (f64, f64), theta: f64, p: (f64, f64)) -> (f64, f64) {
    let (dn, de) = (p.0 - o.0, p.1 - o.1);
    let (s, c) = theta.sin_cos();
    (dn * c + de * s, -dn * s + de * c)
}

/// A route in the world built from its own (true) cable-frame description: it starts at
/// `origin`, runs at heading `theta`, advances by each `step` (positive) and sits `normal`
/// to the side of the axis at each point.
#[derive(Clone, Debug)]
struct Route {
    origin: (f64, f64),
    theta: f64,
    /// True along-axis distance of each point from the first.
    along: Vec<f64>,
    /// True lateral offset of each point from the axis.
    normal: Vec<f64>,
}

impl Route {
    fn world(&self) -> Vec<Point2<f64>> {
        let (s, c) = self.theta.sin_cos();
        self.along
            .iter()
            .zip(&self.normal)
            .map(|(&a, &n)| {
                Point2::new(self.origin.0 + a * c - n * s, self.origin.1 + a * s + n * c)
            })
            .collect()
    }
}

/// Routes of 2..60 points, steps of 1..20 m, lateral noise up to `noise_m` (at most half
/// the shortest step, so the route always advances along any axis within 45 degrees of
/// the true one).
fn route(noise_m: f64) -> impl Strategy<Value = Route> {
    (
        coord(),
        coord(),
        heading(),
        prop::collection::vec((1.0..20.0_f64, -1.0..1.0_f64), 2..60),
    )
        .prop_map(move |(x, y, theta, steps)| {
            let mut along = Vec::with_capacity(steps.len());
            let mut normal = Vec::with_capacity(steps.len());
            let mut s = 0.0;
            for (k, (step, lateral)) in steps.iter().enumerate() {
                if k > 0 {
                    s += step;
                }
                along.push(s);
                normal.push(lateral * noise_m);
            }
            Route {
                origin: (x, y),
                theta,
                along,
                normal,
            }
        })
}

fn sum_normal_sq(frame: &CableFrame, prior: &[Point2<f64>]) -> f64 {
    prior
        .iter()
        .map(|p| frame.world_to_cable(p).normal_m.powi(2))
        .sum()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 1 } else { 512 }))]

    /// world -> cable -> world is the identity to 1e-9 m for coordinates up to 1e6 m.
    #[test]
    fn world_cable_world_round_trip(frame in frame(), x in coord(), y in coord()) {
        let p = Point2::new(x, y);
        let back = frame.cable_to_world(&frame.world_to_cable(&p));
        prop_assert!((back.x - x).abs() <= 1e-9, "north {} vs {}", back.x, x);
        prop_assert!((back.y - y).abs() <= 1e-9, "east {} vs {}", back.y, y);
    }

    /// world_to_cable and cable_to_world agree with the hand-written projection on the
    /// frame axes. Tolerance: the coordinates are sums of products of values up to
    /// 2e6 m, a few roundings of EPS * 2e6 each.
    #[test]
    fn transforms_match_independent_projection(frame in frame(), x in coord(), y in coord()) {
        let o = frame.origin();
        let (along, normal) = expected_cable((o.x, o.y), frame.heading_rad(), (x, y));
        let c = frame.world_to_cable(&Point2::new(x, y));
        let tol = 16.0 * EPS * 2.0 * WORLD_M;
        prop_assert!((c.along_m - along).abs() <= tol, "along {} vs {}", c.along_m, along);
        prop_assert!((c.normal_m - normal).abs() <= tol, "normal {} vs {}", c.normal_m, normal);

        // And back: origin + along * x_c + normal * y_c.
        let (s, co) = frame.heading_rad().sin_cos();
        let w = frame.cable_to_world(&CablePoint::new(along, normal));
        prop_assert!((w.x - (o.x + along * co - normal * s)).abs() <= tol);
        prop_assert!((w.y - (o.y + along * s + normal * co)).abs() <= tol);
    }

    /// The frame's heading is the input heading (wrapped) and its axes are the NED ones:
    /// x_c = (cos, sin), y_c = x_c turned +90 degrees = (-sin, cos).
    #[test]
    fn frame_axes_follow_ned(frame_heading in heading(), x in coord(), y in coord()) {
        let frame = CableFrame::try_from_origin_heading(Point2::new(x, y), frame_heading).unwrap();
        prop_assert!(frame.heading_rad().abs() <= PI);
        prop_assert!(angle_distance_rad(frame.heading_rad(), frame_heading) <= 1e-14);
        let (s, c) = frame_heading.sin_cos();
        let (a, n) = (frame.along_axis(), frame.normal_axis());
        prop_assert!((a.x - c).abs() <= 1e-14 && (a.y - s).abs() <= 1e-14);
        prop_assert!((n.x + s).abs() <= 1e-14 && (n.y - c).abs() <= 1e-14);
    }

    /// Rotating and translating the whole route changes nothing in the cable frame.
    ///
    /// Tolerance: the moved route's world coordinates (up to T ~ 1.1e6 m) are each rounded
    /// by up to ~2 EPS T, and `world_to_cable` rounds by a few EPS T again. The fitted
    /// angle inherits an error of about (rounding / route extent), because the routes are
    /// elongated (noise at most 0.5 m against steps of at least 1 m) so the principal axis
    /// is well conditioned; multiplied back by a point's distance from the centroid, at
    /// most about sqrt(m) ~ 8 times the rms extent, that is ~ 16 EPS T more. 128 EPS T
    /// (3e-8 m at 1.1e6 m) covers this with margin; an error in the fit (wrong sign,
    /// wrong axis, wrong origin) moves coordinates by metres.
    #[test]
    fn fit_is_invariant_to_rigid_motion(
        route in route(0.5),
        phi in -PI..PI,
        tx in coord(),
        ty in coord(),
    ) {
        let prior = route.world();
        let (s, c) = phi.sin_cos();
        let moved: Vec<_> = prior
            .iter()
            .map(|p| Point2::new(c * p.x - s * p.y + tx, s * p.x + c * p.y + ty))
            .collect();
        let f0 = CableFrame::fit(&prior).unwrap();
        let f1 = CableFrame::fit(&moved).unwrap();
        let t = prior
            .iter()
            .chain(&moved)
            .fold(1.0_f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
        let tol = 128.0 * EPS * t;
        for (p0, p1) in prior.iter().zip(&moved) {
            let (c0, c1) = (f0.world_to_cable(p0), f1.world_to_cable(p1));
            prop_assert!((c0.along_m - c1.along_m).abs() <= tol, "along {:?} vs {:?}", c0, c1);
            prop_assert!((c0.normal_m - c1.normal_m).abs() <= tol, "normal {:?} vs {:?}", c0, c1);
        }
        prop_assert!(angle_distance_rad(f1.heading_rad(), f0.heading_rad() + phi) <= 1e-6);
    }

    /// A noiseless straight route at any heading (exactly N, E, S, W included) gives that
    /// heading, pointing from the first point to the last, and zero lateral offsets.
    #[test]
    fn fit_heading_exact_without_noise(route in route(0.0)) {
        let prior = route.world();
        let frame = CableFrame::fit(&prior).unwrap();
        // Rounding of the world points (EPS * 1e6) against a route of >= 1 m length.
        prop_assert!(
            angle_distance_rad(frame.heading_rad(), route.theta) <= 1e-8,
            "fitted {} true {}", frame.heading_rad(), route.theta
        );
        for p in &prior {
            prop_assert!(frame.world_to_cable(p).normal_m.abs() <= 1e-8);
        }
    }

    /// With lateral noise the fitted heading stays within the bound that the noise allows,
    /// and it is the total-least-squares axis: no nearby heading (through the same
    /// centroid) has a smaller sum of squared normal offsets.
    ///
    /// Bound: in the true frame, with centred along coordinates s_i and normals n_i,
    /// A = sum s_i^2, B = sum s_i n_i, C = sum n_i^2; the principal axis is off by
    /// delta with tan(2 delta) = 2B / (A - C), and |B| <= sqrt(A C) (Cauchy-Schwarz).
    #[test]
    #[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
    fn fit_heading_with_noise(route in route(0.5)) {
        let prior = route.world();
        let frame = CableFrame::fit(&prior).unwrap();
        let m = route.along.len() as f64;
        let s_mean = route.along.iter().sum::<f64>() / m;
        let n_mean = route.normal.iter().sum::<f64>() / m;
        let a: f64 = route.along.iter().map(|s| (s - s_mean).powi(2)).sum();
        let c: f64 = route.normal.iter().map(|n| (n - n_mean).powi(2)).sum();
        let bound = 0.5 * (2.0 * (a * c).sqrt()).atan2(a - c) + 1e-8;
        let err = angle_distance_rad(frame.heading_rad(), route.theta);
        prop_assert!(err <= bound, "heading error {} > bound {}", err, bound);

        let best = sum_normal_sq(&frame, &prior);
        for delta in [-1e-3, -1e-5, 1e-5, 1e-3] {
            let other = CableFrame::try_from_origin_heading(
                frame.origin(),
                frame.heading_rad() + delta,
            ).unwrap();
            let alt = sum_normal_sq(&other, &prior);
            // Rounding of sum y^2 with y computed to ~1e-9 m.
            prop_assert!(best <= alt + 1e-8 * (1.0 + best), "{} > {} at delta {}", best, alt, delta);
        }
        // The origin is the centroid.
        let cn = prior.iter().map(|p| p.x).sum::<f64>() / m;
        let ce = prior.iter().map(|p| p.y).sum::<f64>() / m;
        prop_assert!((frame.origin().x - cn).abs() <= 1e-9);
        prop_assert!((frame.origin().y - ce).abs() <= 1e-9);
    }

    /// x_c increases strictly with the prior point index, and the prior interval runs
    /// from the first point to the last.
    #[test]
    fn along_increases_with_index(route in route(0.5)) {
        let prior = route.world();
        let frame = CableFrame::fit(&prior).unwrap();
        let along: Vec<f64> = prior.iter().map(|p| frame.world_to_cable(p).along_m).collect();
        for w in along.windows(2) {
            prop_assert!(w[1] > w[0], "{:?}", along);
        }
        prop_assert!(frame.check_advances(&prior).is_ok());
        let interval = frame.prior_interval(&prior).unwrap();
        prop_assert_eq!(interval.start_m(), along[0]);
        prop_assert_eq!(interval.end_m(), along[along.len() - 1]);
    }

    /// Resampled nodes are evenly spaced, start and end exactly at the interval bounds,
    /// and reproduce a straight prior offset from the frame's axis.
    #[test]
    fn resample_straight_offset_prior(
        frame in frame(),
        offset in -50.0..50.0_f64,
        steps in prop::collection::vec(1.0..20.0_f64, 1..40),
        n in 2usize..300,
        lo in 0.0..0.4_f64,
        hi in 0.6..1.0_f64,
    ) {
        let o = frame.origin();
        let (s, c) = frame.heading_rad().sin_cos();
        let mut along = vec![-100.0];
        for step in &steps {
            let last = along[along.len() - 1];
            along.push(last + step);
        }
        let prior: Vec<_> = along
            .iter()
            .map(|&a| Point2::new(o.x + a * c - offset * s, o.y + a * s + offset * c))
            .collect();
        let span = frame.prior_interval(&prior).unwrap();
        let interval = SurveyInterval::try_new(
            span.start_m() + lo * span.length_m(),
            span.start_m() + hi * span.length_m(),
        ).unwrap();
        let mut storage = vec![CablePoint::new(f64::NAN, f64::NAN); n + 3];
        let nodes = frame.resample_into(&prior, interval, n, &mut storage).unwrap();
        prop_assert_eq!(nodes.len(), n);
        prop_assert_eq!(nodes[0].along_m, interval.start_m());
        prop_assert_eq!(nodes[n - 1].along_m, interval.end_m());
        let spacing = interval.length_m() / (n - 1) as f64;
        for w in nodes.windows(2) {
            let d = w[1].along_m - w[0].along_m;
            prop_assert!((d - spacing).abs() <= 1e-9 * spacing, "spacing {} vs {}", d, spacing);
        }
        for node in nodes.iter() {
            prop_assert!((node.normal_m - offset).abs() <= 1e-9, "{:?} vs {}", node, offset);
        }
        // Storage beyond n is not written.
        prop_assert!(storage[n..].iter().all(|p| p.along_m.is_nan() && p.normal_m.is_nan()));
    }

    /// Resampling a piecewise-linear prior whose points sit on nodes reproduces the
    /// prior's lateral offsets there, and between them the nodes lie on the segments.
    #[test]
    fn resample_reproduces_piecewise_linear_prior(
        frame in frame(),
        spacing in 0.5..10.0_f64,
        segments in prop::collection::vec((1usize..6, -20.0..20.0_f64), 1..30),
        y0 in -20.0..20.0_f64,
    ) {
        // Prior point k sits on node j_k = sum of gaps; its offset is chosen freely.
        let mut node_index = vec![0usize];
        let mut normal = vec![y0];
        for (gap, y) in &segments {
            let last = node_index[node_index.len() - 1];
            node_index.push(last + gap);
            normal.push(*y);
        }
        let start = -37.0;
        let n = node_index[node_index.len() - 1] + 1;
        let along: Vec<f64> = node_index.iter().map(|&j| start + j as f64 * spacing).collect();
        let o = frame.origin();
        let (s, c) = frame.heading_rad().sin_cos();
        let prior: Vec<_> = along
            .iter()
            .zip(&normal)
            .map(|(&a, &y)| Point2::new(o.x + a * c - y * s, o.y + a * s + y * c))
            .collect();
        let interval = frame.prior_interval(&prior).unwrap();
        let nodes = frame.resample::<200>(&prior, interval, n).unwrap();
        prop_assert_eq!(nodes.len(), n);
        // World coordinates up to ~1.4e6 m round the prior's cable coordinates by ~1e-9 m;
        // the slopes are at most 40 m over 0.5 m, which scales that by up to 80.
        let tol = 1e-7;
        for (k, &j) in node_index.iter().enumerate() {
            prop_assert!((nodes[j].along_m - along[k]).abs() <= tol);
            prop_assert!((nodes[j].normal_m - normal[k]).abs() <= tol,
                "node {} = {:?}, prior {} offset {}", j, nodes[j], k, normal[k]);
        }
        for k in 0..node_index.len() - 1 {
            let (j0, j1) = (node_index[k], node_index[k + 1]);
            for j in j0..=j1 {
                let t = (j - j0) as f64 / (j1 - j0) as f64;
                let y = normal[k] + t * (normal[k + 1] - normal[k]);
                prop_assert!((nodes[j].normal_m - y).abs() <= tol, "node {}: {:?} vs {}", j, nodes[j], y);
            }
        }
    }

    /// A detection at body offset (forward, starboard) from any pose lands at
    /// pose + forward (cos h, sin h) + starboard (-sin h, cos h), projected on the axes.
    ///
    /// Tolerance: world values up to ~1e6 m, a handful of roundings of EPS * 2e6 m each.
    #[test]
    fn project_detection_matches_geometry(
        frame in frame(),
        px in coord(),
        py in coord(),
        h in heading(),
        forward in -1e3..1e3_f64,
        starboard in -1e3..1e3_f64,
    ) {
        let pose = Pose2::try_new(px, py, h).unwrap();
        let offset = BodyOffset::try_new(forward, starboard).unwrap();
        let (s, c) = h.sin_cos();
        let det = (px + forward * c - starboard * s, py + forward * s + starboard * c);
        let o = frame.origin();
        let (along, normal) = expected_cable((o.x, o.y), frame.heading_rad(), det);
        let got = frame.project_detection(&pose, &offset);
        let tol = 32.0 * EPS * 2.0 * WORLD_M;
        prop_assert!((got.along_m - along).abs() <= tol, "along {} vs {}", got.along_m, along);
        prop_assert!((got.normal_m - normal).abs() <= tol, "normal {} vs {}", got.normal_m, normal);

        // Same point via the world: body_to_world then world_to_cable.
        let w = pose.body_to_world(&offset);
        prop_assert!((w.x - det.0).abs() <= tol && (w.y - det.1).abs() <= tol);
    }

    /// The (range, bearing) form: t_BB' = r (cos alpha, sin alpha), alpha from forward
    /// towards starboard.
    #[test]
    fn project_range_bearing_matches_geometry(
        frame in frame(),
        px in coord(),
        py in coord(),
        h in heading(),
        range in 0.0..1e3_f64,
        bearing in -4.0 * PI..4.0 * PI,
    ) {
        let pose = Pose2::try_new(px, py, h).unwrap();
        let offset = BodyOffset::from_range_bearing(range, bearing).unwrap();
        // The detection's world direction is the pose heading plus the bearing.
        let (s, c) = (h + bearing).sin_cos();
        let det = (px + range * c, py + range * s);
        let o = frame.origin();
        let (along, normal) = expected_cable((o.x, o.y), frame.heading_rad(), det);
        let got = frame.project_detection(&pose, &offset);
        // Plus the rounding of h + bearing (EPS * 4 pi) times the range.
        let tol = 32.0 * EPS * 2.0 * WORLD_M + 8.0 * EPS * 4.0 * PI * range;
        prop_assert!((got.along_m - along).abs() <= tol, "along {} vs {}", got.along_m, along);
        prop_assert!((got.normal_m - normal).abs() <= tol, "normal {} vs {}", got.normal_m, normal);
        // The components are those of the range and bearing.
        let (sb, cb) = bearing.sin_cos();
        prop_assert!((offset.forward_m() - range * cb).abs() <= 1e-12 * (1.0 + range));
        prop_assert!((offset.starboard_m() - range * sb).abs() <= 1e-12 * (1.0 + range));
    }

    /// pose_to_cable's position is the projection of the pose's position and its heading
    /// is the world heading minus the frame heading; body_bearing_to_cable_rad adds the
    /// bearing. Both are checked as directions: the cable-frame heading's unit vector,
    /// mapped through the frame's axes, is the world heading's unit vector.
    #[test]
    fn pose_and_bearing_headings_match_geometry(
        frame in frame(),
        px in coord(),
        py in coord(),
        h in heading(),
        bearing in -4.0 * PI..4.0 * PI,
    ) {
        let pose = Pose2::try_new(px, py, h).unwrap();
        let cp = frame.pose_to_cable(&pose);
        let o = frame.origin();
        let (along, normal) = expected_cable((o.x, o.y), frame.heading_rad(), (px, py));
        let tol = 16.0 * EPS * 2.0 * WORLD_M;
        prop_assert!((cp.position.along_m - along).abs() <= tol);
        prop_assert!((cp.position.normal_m - normal).abs() <= tol);

        let world_dir = |world_heading: f64, cable_heading: f64| {
            // Direction of cable_heading in world coordinates: cos * x_c + sin * y_c.
            let (a, n) = (frame.along_axis(), frame.normal_axis());
            let (s, c) = cable_heading.sin_cos();
            let d = a * c + n * s;
            let (ws, wc) = world_heading.sin_cos();
            (d.x - wc).abs().max((d.y - ws).abs())
        };
        prop_assert!(cp.heading_rad.abs() <= PI);
        prop_assert!(world_dir(h, cp.heading_rad) <= 1e-12, "pose heading {}", cp.heading_rad);

        let b = frame.body_bearing_to_cable_rad(&pose, bearing);
        prop_assert!(b.abs() <= PI);
        prop_assert!(world_dir(h + bearing, b) <= 1e-12, "bearing {}", b);

        // heading_to_world_rad undoes heading_to_cable_rad.
        let back = frame.heading_to_world_rad(frame.heading_to_cable_rad(h));
        prop_assert!(angle_distance_rad(back, h) <= 1e-12);
    }

    /// wrap_angle_rad lands in [-pi, pi] and differs from its input by a whole number of
    /// turns (of the f64 value of 2 pi, which `remainder` reduces by exactly).
    #[test]
    fn wrap_angle_in_range_and_congruent(
        angle in prop_oneof![
            -10.0..10.0_f64,
            -1e6..1e6_f64,
            Just(PI), Just(-PI), Just(TAU), Just(-TAU), Just(0.0), Just(-0.0),
            Just(3.0 * PI), Just(-3.0 * PI),
        ],
    ) {
        let w = wrap_angle_rad(angle);
        prop_assert!((-PI..=PI).contains(&w), "{} -> {}", angle, w);
        let turns = ((angle - w) / TAU).round();
        // angle - w is exactly turns * TAU in real arithmetic; the f64 product and
        // difference round by EPS * |angle| each.
        let residual = angle - w - turns * TAU;
        prop_assert!(residual.abs() <= 4.0 * EPS * angle.abs().max(1.0), "residual {}", residual);
        // Same direction, up to the rounding of sin at large arguments.
        prop_assert!((w.sin() - angle.sin()).abs() <= 1e-9 && (w.cos() - angle.cos()).abs() <= 1e-9);
        // Already-wrapped angles are unchanged.
        if angle.abs() < PI {
            prop_assert_eq!(w, angle);
        }
    }
}
