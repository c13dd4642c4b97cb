//! The lawnmower baseline: coverage of the band, the track count, boustrophedon order, the
//! LOS follower in closed loop, and edge cases.

mod common;

use cable_detect_tiles::SurveyDirection;
use cable_frame::{CablePoint, CablePose, SurveyInterval};
use cable_search::{Error, Lawnmower, LawnmowerFollower, Los};
use common::Vehicle;
use proptest::prelude::*;

fn interval(a: f64, b: f64) -> SurveyInterval {
    SurveyInterval::try_new(a, b).unwrap()
}

/// Smallest n >= 1 with n swath >= 2 half_width, by counting (independent of the ceil).
fn tracks_needed(half_width: f64, swath: f64) -> usize {
    let mut n = 1;
    while (n as f64) * swath < 2.0 * half_width {
        n += 1;
    }
    n
}

#[test]
fn paper_band_needs_thirteen_tracks() {
    let plan = Lawnmower::try_new(
        interval(0.0, 120.0),
        14.14,
        2.3,
        SurveyDirection::Increasing,
    )
    .unwrap()
    .with_centre_m(7.5)
    .unwrap();
    assert_eq!(plan.track_count(), 13);
    assert_eq!(plan.len(), 26);
    assert!(!plan.is_empty());
    // Symmetric about the centre: track 6 is on it.
    assert!((plan.track_offset_m(6).unwrap() - 7.5).abs() < 1e-12);
    assert_eq!(plan.track_offset_m(13), None);
    assert_eq!(plan.waypoint(26), None);
    assert!((plan.path_length_m() - (13.0 * 120.0 + 12.0 * 2.3)).abs() < 1e-9);
}

#[test]
fn exact_multiple_has_no_extra_track() {
    let plan =
        Lawnmower::try_new(interval(0.0, 10.0), 5.0, 2.0, SurveyDirection::Increasing).unwrap();
    assert_eq!(plan.track_count(), 5);
    assert!((plan.track_offset_m(0).unwrap() + 4.0).abs() < 1e-12);
    assert!((plan.track_offset_m(4).unwrap() - 4.0).abs() < 1e-12);
}

#[test]
fn zero_half_width_is_one_centre_track() {
    let plan = Lawnmower::try_new(interval(-5.0, 5.0), 0.0, 2.0, SurveyDirection::Decreasing)
        .unwrap()
        .with_centre_m(3.0)
        .unwrap();
    assert_eq!(plan.track_count(), 1);
    assert_eq!(plan.waypoint(0), Some(CablePoint::new(5.0, 3.0)));
    assert_eq!(plan.waypoint(1), Some(CablePoint::new(-5.0, 3.0)));
}

#[test]
fn invalid_inputs() {
    let i = interval(0.0, 10.0);
    let d = SurveyDirection::Increasing;
    assert_eq!(Lawnmower::try_new(i, 5.0, 0.0, d), Err(Error::InvalidSwath));
    assert_eq!(
        Lawnmower::try_new(i, 5.0, -1.0, d),
        Err(Error::InvalidSwath)
    );
    assert_eq!(
        Lawnmower::try_new(i, -1.0, 1.0, d),
        Err(Error::InvalidHalfWidth)
    );
    assert_eq!(
        Lawnmower::try_new(i, f64::NAN, 1.0, d),
        Err(Error::NonFinite)
    );
    assert_eq!(
        Lawnmower::try_new(i, 5.0, f64::INFINITY, d),
        Err(Error::NonFinite)
    );
    assert_eq!(
        Lawnmower::try_new(i, 1e9, 1e-3, d),
        Err(Error::TooManyTracks)
    );
    assert_eq!(
        Lawnmower::try_new(i, 1e300, 1e-300, d),
        Err(Error::TooManyTracks)
    );
    let plan = Lawnmower::try_new(i, 5.0, 1.0, d).unwrap();
    assert_eq!(plan.with_centre_m(f64::NAN), Err(Error::NonFinite));

    let mut f = LawnmowerFollower::new(plan, Los::try_new(2.0).unwrap());
    let good = CablePose {
        position: CablePoint::new(11.0, -4.5),
        heading_rad: 0.0,
    };
    f.step(good).unwrap();
    let before = f;
    let bad = CablePose {
        position: CablePoint::new(f64::NAN, 0.0),
        heading_rad: 0.0,
    };
    assert_eq!(f.step(bad), Err(Error::NonFinite));
    let bad = CablePose {
        position: CablePoint::new(0.0, 0.0),
        heading_rad: f64::INFINITY,
    };
    assert_eq!(f.step(bad), Err(Error::NonFinite));
    assert_eq!(f, before);
}

fn fly(plan: Lawnmower, vehicle: &mut Vehicle, dt: f64) -> (bool, Vec<f64>, LawnmowerFollower) {
    let mut follower = LawnmowerFollower::new(plan, Los::try_new(2.0).unwrap());
    let waypoints: Vec<CablePoint> = plan.waypoints().collect();
    let mut closest = vec![f64::INFINITY; waypoints.len()];
    let mut done = false;
    for _ in 0..200_000 {
        for (c, w) in closest.iter_mut().zip(&waypoints) {
            *c = c.min((vehicle.x_m - w.along_m).hypot(vehicle.y_m - w.normal_m));
        }
        let cmd = follower.step(vehicle.pose()).unwrap();
        if cmd.done {
            done = true;
            assert!(follower.is_done());
            break;
        }
        vehicle.step(cmd.heading_rad_cable, dt);
    }
    (done, closest, follower)
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn follower_visits_every_waypoint_and_path_length_matches() {
    let plan =
        Lawnmower::try_new(interval(0.0, 60.0), 6.0, 2.3, SurveyDirection::Increasing).unwrap();
    assert_eq!(plan.track_count(), 6);
    let start = plan.waypoint(0).unwrap();
    let mut v = Vehicle::new(start.along_m, start.normal_m, 0.0, 1.0).with_lag(0.5);
    let (done, closest, mut follower) = fly(plan, &mut v, 0.01);
    assert!(done);
    for (i, c) in closest.iter().enumerate() {
        assert!(*c < 0.5, "waypoint {i} missed by {c} m");
    }
    let nominal = 6.0 * 60.0 + 5.0 * 2.3;
    println!(
        "lawnmower: travelled {:.2} m, nominal {nominal:.2} m",
        v.travelled_m
    );
    assert!((v.travelled_m - nominal).abs() < 0.02 * nominal);
    // Done is sticky: any later pose gets done, the last waypoint and the last leg's
    // direction (track 5 runs back, towards -x_c).
    for position in [CablePoint::new(-1.0, 0.0), CablePoint::new(1e4, -1e4)] {
        let cmd = follower
            .step(CablePose {
                position,
                heading_rad: 0.0,
            })
            .unwrap();
        assert!(cmd.done);
        assert_eq!(cmd.target, plan.waypoint(plan.len() - 1).unwrap());
        assert!((cmd.heading_rad_cable.abs() - core::f64::consts::PI).abs() < 1e-12);
    }
}

#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn follower_in_a_cross_current_still_covers_the_band() {
    let plan =
        Lawnmower::try_new(interval(0.0, 40.0), 3.0, 2.0, SurveyDirection::Decreasing).unwrap();
    let start = plan.waypoint(0).unwrap();
    let mut v = Vehicle::new(start.along_m, start.normal_m, core::f64::consts::PI, 1.0)
        .with_current(0.0, 0.2);
    let (done, closest, _) = fly(plan, &mut v, 0.01);
    assert!(done);
    // LOS under heading control keeps an offset of Delta Vc / sqrt(U^2 - Vc^2) = 0.41 m.
    for c in &closest {
        assert!(*c < 1.0);
    }
}

proptest! {
    #[test]
    fn tracks_cover_the_band_and_alternate(
        half_width in 0.0f64..50.0,
        swath in 0.2f64..10.0,
        centre in -100.0f64..100.0,
        a in -100.0f64..100.0,
        length in 1.0f64..200.0,
        up in any::<bool>(),
        samples in prop::collection::vec(-1.0f64..=1.0, 50),
    ) {
        let direction = if up { SurveyDirection::Increasing } else { SurveyDirection::Decreasing };
        let plan = Lawnmower::try_new(interval(a, a + length), half_width, swath, direction)
            .unwrap()
            .with_centre_m(centre)
            .unwrap();
        let n = plan.track_count();
        prop_assert_eq!(n, tracks_needed(half_width, swath));
        prop_assert_eq!(plan.len(), 2 * n);
        let offsets: Vec<f64> = (0..n).map(|j| plan.track_offset_m(j).unwrap()).collect();
        // Every point of the band within swath / 2 of a track (edges included).
        for f in samples.iter().chain([-1.0, 1.0].iter()) {
            let y = centre + f * half_width;
            let d = offsets.iter().map(|o| (o - y).abs()).fold(f64::INFINITY, f64::min);
            prop_assert!(d <= 0.5 * swath + 1e-9, "y {} is {} from a track", y, d);
        }
        // Spacing equals the swath.
        for w in offsets.windows(2) {
            prop_assert!((w[1] - w[0] - swath).abs() < 1e-9);
        }
        // Boustrophedon: track j runs along the survey direction for even j, against it
        // for odd j, and each track is at its own offset.
        let wps: Vec<CablePoint> = plan.waypoints().collect();
        prop_assert_eq!(wps.len(), 2 * n);
        for j in 0..n {
            let (s, e) = (wps[2 * j], wps[2 * j + 1]);
            let run = (e.along_m - s.along_m) * direction.sign();
            let expected = if j % 2 == 0 { length } else { -length };
            prop_assert!((run - expected).abs() < 1e-9);
            prop_assert_eq!(s.normal_m, offsets[j]);
            prop_assert_eq!(e.normal_m, offsets[j]);
            if j + 1 < n {
                // The turn leg: same x, one swath across.
                prop_assert_eq!(e.along_m, wps[2 * j + 2].along_m);
            }
        }
        let first_start = if up { a } else { a + length };
        prop_assert_eq!(wps[0].along_m, first_start);
    }
}
