//! Worlds on polyline routes: the `[prior]`, `[cable]` and `[site]` keys and their errors,
//! site coordinates (KP, DCC) on a bent route, the straightened twin, and the straight path
//! left as it was.

use std::path::{Path, PathBuf};

use cable_survey::frame::SurveyFrame;
use cable_survey::run::Setup;
use cable_survey::scenario::{FIELD_TRIAL_TOML, Scenario, ScenarioError};
use cable_survey::site::Site;
use nalgebra::Point2;
use proptest::prelude::*;

const L_ROUTE: &str = include_str!("../scenarios/l-route.toml");

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// The L-route with its `[cable]` and `[prior]` lines replaced.
fn l_route_with(cable: &str, prior: &str) -> String {
    L_ROUTE
        .replace(
            "vertices_ne_m = [[0.0, 0.0], [0.0, 120.0], [120.0, 120.0]]",
            cable,
        )
        .replace("lateral_offset_m = 7.5", prior)
}

fn refused(text: &str) -> String {
    match Scenario::from_toml_in(text, &scenarios_dir()) {
        Ok(_) => panic!("accepted a bad scenario"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_missing_route_file_is_named_with_its_key() {
    let text = l_route_with(
        "rpl = \"../routes/no-such-route.csv\"",
        "lateral_offset_m = 7.5",
    );
    let msg = refused(&text);
    assert!(
        msg.contains("cable.rpl") && msg.contains("no-such-route.csv"),
        "{msg}"
    );
    let text = l_route_with(
        "vertices_ne_m = [[0.0, 0.0], [0.0, 120.0]]",
        "geojson = \"../routes/missing.geojson\"",
    );
    let msg = refused(&text);
    assert!(
        msg.contains("prior.geojson") && msg.contains("missing.geojson"),
        "{msg}"
    );
    // A malformed file: the reader's message names the place in it.
    let text = l_route_with(
        "vertices_ne_m = [[0.0, 0.0], [0.0, 120.0]]",
        "rpl = \"../routes/dogleg.geojson\"",
    );
    let msg = refused(&text);
    assert!(msg.contains("prior.rpl"), "{msg}");
}

#[test]
fn a_prior_from_both_an_rpl_and_a_geojson_is_refused() {
    let text = l_route_with(
        "vertices_ne_m = [[0.0, 0.0], [0.0, 120.0]]",
        "rpl = \"../routes/dogleg.csv\"\ngeojson = \"../routes/dogleg.geojson\"",
    );
    let msg = refused(&text);
    assert!(
        msg.contains("prior.rpl") && msg.contains("prior.geojson"),
        "{msg}"
    );
}

#[test]
fn a_vertex_list_needs_two_finite_points() {
    let msg = refused(&l_route_with(
        "vertices_ne_m = [[0.0, 0.0]]",
        "lateral_offset_m = 7.5",
    ));
    assert!(
        msg.contains("cable.vertices_ne_m") && msg.contains("at least 2"),
        "{msg}"
    );
    let msg = refused(&l_route_with(
        "vertices_ne_m = [[0.0, 0.0], [0.0, nan], [120.0, 120.0]]",
        "lateral_offset_m = 7.5",
    ));
    assert!(msg.contains("cable.vertices_ne_m[1]"), "{msg}");
    let msg = refused(&l_route_with(
        "vertices_ne_m = [[0.0, 0.0], [0.0, 0.0]]",
        "lateral_offset_m = 7.5",
    ));
    assert!(msg.contains("cable.vertices_ne_m"), "{msg}");
}

#[test]
fn the_nominal_line_is_given_once() {
    // A straight site and a polyline.
    let msg = refused(&l_route_with(
        "vertices_ne_m = [[0.0, 0.0], [0.0, 120.0]]\nlength_m = 120.0",
        "lateral_offset_m = 7.5",
    ));
    assert!(msg.contains("cable: give one nominal line"), "{msg}");
    // Half a straight site.
    let bad = FIELD_TRIAL_TOML.replace("heading_deg = 90.0", "");
    let msg = refused(&bad);
    assert!(msg.contains("heading_deg"), "{msg}");
    // A prior file is used as given.
    let msg = refused(&l_route_with(
        "vertices_ne_m = [[0.0, 0.0], [0.0, 120.0]]",
        "lateral_offset_m = 7.5\nrpl = \"../routes/dogleg.csv\"",
    ));
    assert!(msg.contains("lateral_offset_m"), "{msg}");
}

#[test]
fn a_site_origin_needs_geodetic_positions_and_both_keys() {
    let text = L_ROUTE.replace(
        "[site]\n",
        "[site]\norigin_lat_deg = 50.0\norigin_lon_deg = -4.0\n",
    );
    let msg = refused(&text);
    assert!(msg.contains("site.origin_lat_deg"), "{msg}");
    let dogleg = std::fs::read_to_string(scenarios_dir().join("dogleg.toml")).unwrap();
    let text = dogleg.replace("[site]\n", "[site]\norigin_lat_deg = 50.33\n");
    let msg = refused(&text);
    assert!(msg.contains("site.origin_lon_deg"), "{msg}");
    let text = dogleg.replace(
        "[site]\n",
        "[site]\norigin_lat_deg = nan\norigin_lon_deg = -4.0\n",
    );
    let msg = refused(&text);
    assert!(msg.contains("site.origin_lat_deg"), "{msg}");
    // A real origin moves the local frame: the prior's first point is no longer at 0.
    let text = dogleg.replace(
        "[site]\n",
        "[site]\norigin_lat_deg = 50.3333\norigin_lon_deg = -4.1667\n",
    );
    let s = Scenario::from_toml_in(&text, &scenarios_dir()).unwrap();
    let setup = Setup::new(s).unwrap();
    let first = setup.world.prior[0];
    // The origin is 0.0000333 degrees of latitude south and of longitude west of it.
    assert!(
        (first.x - 3.7).abs() < 0.1 && (first.y - 2.4).abs() < 0.1,
        "{first}"
    );
}

#[test]
fn route_file_errors_are_scenario_read_errors() {
    let text = l_route_with(
        "rpl = \"../routes/no-such-route.csv\"",
        "lateral_offset_m = 7.5",
    );
    let err = Scenario::from_toml_in(&text, &scenarios_dir()).err();
    assert!(
        matches!(
            err,
            Some(ScenarioError::Read {
                key: Some("cable.rpl"),
                ..
            })
        ),
        "{err:?}"
    );
}

/// The L with the prior on the truth (no offset, no meander): site coordinates are KP and
/// DCC of the L itself.
fn plain_l() -> Setup {
    let text = l_route_with(
        "vertices_ne_m = [[0.0, 0.0], [0.0, 120.0], [120.0, 120.0]]",
        "lateral_offset_m = 0.0",
    )
    .replace(
        "meander = [{ amplitude_m = 0.8, wavelength_m = 480.0, phase_deg = 0.0 }]\n",
        "",
    );
    Setup::new(Scenario::from_toml(&text).unwrap()).unwrap()
}

#[test]
fn site_coordinates_on_the_l_are_where_the_route_says() {
    let setup = plain_l();
    let site = &setup.world.site;
    assert!(matches!(site, Site::Route(_)));
    // 30 m past the turn (KP 150), 5 m to starboard of the northbound leg: east of it.
    let p = site.to_world(150.0, 5.0);
    assert!((p - Point2::new(30.0, 125.0)).norm() < 1e-9, "{p}");
    // 20 m before the turn, 4 m to port of the eastbound leg: north of it.
    let p = site.to_world(100.0, -4.0);
    assert!((p - Point2::new(4.0, 100.0)).norm() < 1e-9, "{p}");
    // The prior (the L itself) is DCC 0 and the truth's end is KP 240.
    let (kp, dcc) = site.to_site(&Point2::new(120.0, 120.0));
    assert!((kp - 240.0).abs() < 1e-9 && dcc.abs() < 1e-9);
    assert!((setup.interval.length_m() - 240.0).abs() < 1e-9);
    // A band of KP follows the route round the turn: a point 3 m to port on the second leg
    // is in a band at KP [140, 160], one on the first leg at the same distance is not.
    let mut s = setup.scenario.clone();
    s.substrate.push(cable_survey::scenario::SubstrateConfig {
        name: "band".into(),
        fp_per_image: None,
        fp_per_tile: Some(0.5),
        fn_per_tile: None,
        along_m: Some([140.0, 160.0]),
        across_m: Some([-5.0, 5.0]),
        polygon: None,
    });
    let setup = Setup::new(s).unwrap();
    assert_eq!(setup.world.substrate_at(&Point2::new(30.0, 117.0)), 1);
    assert_eq!(setup.world.substrate_at(&Point2::new(-3.0, 30.0)), 0);
}

/// The distance from `p` to the polyline `line`.
fn distance_to(line: &[Point2<f64>], p: &Point2<f64>) -> f64 {
    line.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let ab = b - a;
            let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
            (a + ab * t - p).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// On the hairpin's prior (six alter courses of 30 degrees), a site point (KP, DCC)
    /// within half the frame's one-to-one reach lands |DCC| from the prior, on the side
    /// DCC says, and maps back to the same KP and DCC.
    #[test]
    fn site_points_on_a_bent_route_land_where_kp_and_dcc_say(
        kp in 0.0..900.0_f64,
        dcc in -40.0..40.0_f64,
    ) {
        let setup = hairpin();
        let site = &setup.world.site;
        let Some(route) = setup.world.route else {
            panic!("the hairpin flies in its route frame");
        };
        prop_assume!(dcc.abs() < 0.5 * route.one_to_one_reach_m());
        let p = site.to_world(kp, dcc);
        let prior = &setup.world.prior;
        prop_assert!((distance_to(prior, &p) - dcc.abs()).abs() < 1e-6);
        // Starboard of the local direction for a positive DCC.
        let heading = route.heading_at_rad(kp).unwrap();
        let on = site.to_world(kp, 0.0);
        let side = heading.cos() * (p.y - on.y) - heading.sin() * (p.x - on.x);
        prop_assert!(dcc.abs() < 1e-9 || side * dcc > 0.0);
        let (k, d) = site.to_site(&p);
        prop_assert!((d - dcc).abs() < 1e-6, "dcc {} -> {}", dcc, d);
        // In an outer wedge the whole wedge is one KP: the round trip holds elsewhere.
        let wedge = (0..route.vertex_count()).any(|i| {
            route.vertex_kp_m(i).is_some_and(|v| (v - kp).abs() < 1e-9)
        });
        prop_assert!(wedge || (k - kp).abs() < 1e-6, "kp {} -> {}", kp, k);
    }
}

fn hairpin() -> Setup {
    use std::sync::OnceLock;
    static SETUP: OnceLock<Setup> = OnceLock::new();
    SETUP
        .get_or_init(|| {
            let s = Scenario::from_file(&scenarios_dir().join("hairpin.toml")).unwrap();
            Setup::new(s).unwrap()
        })
        .clone()
}

#[test]
fn the_straightened_twin_lays_each_true_point_at_its_kp_and_dcc() {
    let curved = hairpin();
    let s = Scenario::from_file(&scenarios_dir().join("hairpin-straight.toml")).unwrap();
    let twin = Setup::new(s).unwrap();
    assert!(matches!(twin.frame, SurveyFrame::Cable(_)));
    let route = curved.world.route.unwrap();
    assert_eq!(
        twin.world.cable.vertices.len(),
        curved.world.cable.vertices.len()
    );
    let mut last = None;
    for (c, t) in curved
        .world
        .cable
        .vertices
        .iter()
        .zip(&twin.world.cable.vertices)
        .step_by(37)
    {
        let hint = last.map(|kp| cable_frame::KpHint::try_new(kp, 50.0).unwrap());
        let r = route.to_route(c, hint).unwrap();
        last = Some(r.along_m);
        let (along, across) = twin.world.site.to_site(t);
        assert!((along - r.along_m).abs() < 1e-6 && (across - r.normal_m).abs() < 1e-6);
    }
    // Same route length, same prior (DCC 0), arc length within a few metres (the bends).
    assert!((twin.interval.length_m() - curved.interval.length_m()).abs() < 1e-6);
    let (lc, lt) = (curved.world.cable.length_m(), twin.world.cable.length_m());
    assert!((lc - lt).abs() < 0.01 * lc, "{lc} {lt}");
    // The buried stretch is carried over by its vertices.
    let (bc, bt) = (curved.world.cable.buried[0], twin.world.cable.buried[0]);
    assert!(
        (bc[1] - bc[0] - (bt[1] - bt[0])).abs() < 0.5,
        "{bc:?} {bt:?}"
    );
}

#[test]
fn a_straight_site_keeps_the_cable_frame_and_the_straight_site() {
    let setup = Setup::new(Scenario::field_trial().unwrap()).unwrap();
    assert!(matches!(setup.frame, SurveyFrame::Cable(_)));
    assert!(matches!(setup.world.site, Site::Straight(_)));
    assert!(setup.world.route.is_none());
}

#[test]
fn a_geodetic_prior_and_cable_share_one_projection() {
    let s = Scenario::from_file(&scenarios_dir().join("dogleg.toml")).unwrap();
    let setup = Setup::new(s).unwrap();
    // The prior's first point is the local origin (the default site origin).
    assert!(setup.world.prior[0].coords.norm() < 1e-9);
    // The as-laid start was moved 5 m south of the planned one.
    let start = setup.world.cable.vertices[0];
    assert!((start - Point2::new(-5.0, 0.0)).norm() < 0.05, "{start}");
    // The route is 6 km: three legs of 2 km.
    assert!((setup.interval.length_m() - 6000.0).abs() < 1.0);
}

/// The tracker on a route prior, in the closed loop: with a perfect detector the L-route's
/// first pass inspects nearly all of the cable (95 % over 20 seeds is the target; these
/// seeds are each at or above it), as its straightened twin does.
#[test]
fn the_l_route_is_inspected_on_the_first_pass() {
    for name in ["l-route", "l-route-straight"] {
        let mut s = Scenario::from_file(&scenarios_dir().join(format!("{name}.toml"))).unwrap();
        s.lawnmower.enabled = false;
        s.survey.follow_up = false;
        let setup = Setup::new(s).unwrap();
        for seed in [1, 2] {
            let trial = cable_survey::trial::run_trial(&setup, seed).unwrap();
            let m = trial.metrics(&setup);
            assert!(
                m.inspection_initial >= 0.95,
                "{name}, seed {seed}: {}",
                m.inspection_initial
            );
        }
    }
}
