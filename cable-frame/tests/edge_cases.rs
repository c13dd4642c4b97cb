//! Edge cases: every error variant, the caller's storage left untouched on error, and
//! degenerate but valid inputs (two points, a very long route).

use core::f64::consts::FRAC_PI_2;

use cable_frame::{BodyOffset, CableFrame, CablePoint, Error, Pose2, SurveyInterval};
use nalgebra::Point2;

const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

/// A value no computation here produces, to see whether storage was written.
const SENTINEL: CablePoint = CablePoint::new(-123_456.789, 987_654.321);

fn straight_prior() -> Vec<Point2<f64>> {
    (0..11)
        .map(|i| Point2::new(10.0 * f64::from(i), 0.0))
        .collect()
}

fn assert_untouched(storage: &[CablePoint]) {
    assert!(
        storage.iter().all(|p| *p == SENTINEL),
        "storage was written"
    );
}

#[test]
fn pose_rejects_non_finite() {
    for bad in BAD {
        assert_eq!(Pose2::try_new(bad, 0.0, 0.0), Err(Error::NonFinite));
        assert_eq!(Pose2::try_new(0.0, bad, 0.0), Err(Error::NonFinite));
        assert_eq!(Pose2::try_new(0.0, 0.0, bad), Err(Error::NonFinite));
    }
    // The largest finite values are accepted.
    assert!(Pose2::try_new(f64::MAX, -f64::MAX, 1e300).is_ok());
}

#[test]
fn offset_rejects_non_finite() {
    for bad in BAD {
        assert_eq!(BodyOffset::try_new(bad, 0.0), Err(Error::NonFinite));
        assert_eq!(BodyOffset::try_new(0.0, bad), Err(Error::NonFinite));
        assert_eq!(
            BodyOffset::from_range_bearing(bad, 0.0),
            Err(Error::NonFinite)
        );
        assert_eq!(
            BodyOffset::from_range_bearing(1.0, bad),
            Err(Error::NonFinite)
        );
    }
    // NaN range is NonFinite, not NegativeLength, and -inf is NonFinite too.
    assert_eq!(
        BodyOffset::from_range_bearing(f64::NEG_INFINITY, 0.0),
        Err(Error::NonFinite)
    );
}

#[test]
fn negative_range_rejected() {
    assert_eq!(
        BodyOffset::from_range_bearing(-1.0, 0.0),
        Err(Error::NegativeLength)
    );
    assert_eq!(
        BodyOffset::from_range_bearing(-f64::MIN_POSITIVE, FRAC_PI_2),
        Err(Error::NegativeLength)
    );
    // Zero range (and negative zero, which is not below zero) is a detection at the vehicle.
    for zero in [0.0, -0.0] {
        let o = BodyOffset::from_range_bearing(zero, 1.0).unwrap();
        assert_eq!(o.forward_m().abs() + o.starboard_m().abs(), 0.0);
    }
    // Negative forward/starboard components are fine: behind and to port.
    assert!(BodyOffset::try_new(-3.0, -4.0).is_ok());
}

#[test]
fn interval_rejects_non_finite_empty_and_reversed() {
    for bad in BAD {
        assert_eq!(SurveyInterval::try_new(bad, 1.0), Err(Error::NonFinite));
        assert_eq!(SurveyInterval::try_new(0.0, bad), Err(Error::NonFinite));
    }
    assert_eq!(SurveyInterval::try_new(5.0, 5.0), Err(Error::EmptyInterval));
    assert_eq!(SurveyInterval::try_new(5.0, 4.0), Err(Error::EmptyInterval));
    assert_eq!(
        SurveyInterval::try_new(0.0, -0.0),
        Err(Error::EmptyInterval)
    );
    // A length that overflows f64 is rejected rather than giving an infinite spacing.
    assert_eq!(
        SurveyInterval::try_new(-f64::MAX, f64::MAX),
        Err(Error::EmptyInterval)
    );
    let i = SurveyInterval::try_new(-1.0, 1.0).unwrap();
    assert_eq!((i.start_m(), i.end_m(), i.length_m()), (-1.0, 1.0, 2.0));
}

#[test]
fn frame_from_origin_heading_rejects_non_finite() {
    for bad in BAD {
        assert_eq!(
            CableFrame::try_from_origin_heading(Point2::new(bad, 0.0), 0.0),
            Err(Error::NonFinite)
        );
        assert_eq!(
            CableFrame::try_from_origin_heading(Point2::new(0.0, bad), 0.0),
            Err(Error::NonFinite)
        );
        assert_eq!(
            CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), bad),
            Err(Error::NonFinite)
        );
    }
}

#[test]
fn fit_rejects_non_finite_points() {
    for bad in BAD {
        for index in 0..3 {
            for north in [true, false] {
                let mut prior = straight_prior();
                if north {
                    prior[index].x = bad;
                } else {
                    prior[index].y = bad;
                }
                assert_eq!(CableFrame::fit(&prior), Err(Error::NonFinite), "{prior:?}");
            }
        }
    }
    // Finite coordinates whose scatter overflows f64.
    let huge = [Point2::new(-1e300, 0.0), Point2::new(1e300, 0.0)];
    assert_eq!(CableFrame::fit(&huge), Err(Error::NonFinite));
}

#[test]
fn fit_rejects_zero_and_one_point() {
    assert_eq!(CableFrame::fit(&[]), Err(Error::TooFewPoints));
    assert_eq!(
        CableFrame::fit(&[Point2::new(1.0, 2.0)]),
        Err(Error::TooFewPoints)
    );
    // Even a NaN single point is "too few" first: the count is checked before the values.
    assert_eq!(
        CableFrame::fit(&[Point2::new(f64::NAN, 2.0)]),
        Err(Error::TooFewPoints)
    );
}

#[test]
fn fit_rejects_coincident_points() {
    for p in [
        Point2::new(0.0, 0.0),
        Point2::new(-7.5, 3.25),
        Point2::new(5e6, 5e5),
        Point2::new(-5e6, 5e5),
        Point2::new(1e9, -1e9),
    ] {
        for m in [2, 3, 7, 100] {
            let prior = vec![p; m];
            assert_eq!(
                CableFrame::fit(&prior),
                Err(Error::CoincidentPoints),
                "{m} copies of {p:?}"
            );
        }
    }
}

#[test]
fn fit_accepts_short_route_at_large_coordinates() {
    // 1 cm of route at UTM-like coordinates is a direction, not coincident points.
    let prior = [Point2::new(5e6, 5e5), Point2::new(5e6 + 0.01, 5e5)];
    let frame = CableFrame::fit(&prior).unwrap();
    assert!(frame.heading_rad().abs() < 1e-6);
}

#[test]
fn fit_rejects_route_that_doubles_back() {
    // Out along north, then back south past the middle.
    let prior = [
        Point2::new(0.0, 0.0),
        Point2::new(10.0, 0.0),
        Point2::new(20.0, 0.0),
        Point2::new(15.0, 0.5),
        Point2::new(30.0, 0.0),
    ];
    assert_eq!(
        CableFrame::fit(&prior),
        Err(Error::DoublesBack { index: 3 })
    );
    // A closed loop: first and last are the same point.
    let square = [
        Point2::new(0.0, 0.0),
        Point2::new(10.0, 0.0),
        Point2::new(10.0, 10.0),
        Point2::new(0.0, 10.0),
        Point2::new(0.0, 0.0),
    ];
    assert!(matches!(
        CableFrame::fit(&square),
        Err(Error::DoublesBack { .. })
    ));
}

/// Consecutive duplicate points do not advance along x_c, so they are `DoublesBack` at the
/// duplicate's index: resampling needs one lateral offset per along-route distance, and a
/// zero-length segment would divide by zero. Callers should drop duplicates first.
#[test]
fn consecutive_duplicates_are_doubles_back() {
    let prior = [
        Point2::new(0.0, 0.0),
        Point2::new(10.0, 1.0),
        Point2::new(10.0, 1.0),
        Point2::new(20.0, 0.0),
    ];
    assert_eq!(
        CableFrame::fit(&prior),
        Err(Error::DoublesBack { index: 2 })
    );
    // The same with an existing frame.
    let frame = CableFrame::try_from_origin_heading(Point2::new(0.0, 0.0), 0.0).unwrap();
    assert_eq!(
        frame.check_advances(&prior),
        Err(Error::DoublesBack { index: 2 })
    );
    assert_eq!(
        frame.prior_interval(&prior),
        Err(Error::DoublesBack { index: 2 })
    );
}

#[test]
fn two_point_prior() {
    // Two points heading due west.
    let prior = [Point2::new(3.0, 40.0), Point2::new(3.0, 10.0)];
    let frame = CableFrame::fit(&prior).unwrap();
    assert!((frame.heading_rad() + FRAC_PI_2).abs() < 1e-12);
    assert!((frame.origin().x - 3.0).abs() < 1e-12 && (frame.origin().y - 25.0).abs() < 1e-12);
    let interval = frame.prior_interval(&prior).unwrap();
    assert!((interval.start_m() + 15.0).abs() < 1e-12 && (interval.end_m() - 15.0).abs() < 1e-12);
    let mut storage = [SENTINEL; 4];
    let nodes = frame
        .resample_into(&prior, interval, 4, &mut storage)
        .unwrap();
    for (i, node) in nodes.iter().enumerate() {
        assert!((node.along_m - (-15.0 + 10.0 * i as f64)).abs() < 1e-12);
        assert!(node.normal_m.abs() < 1e-12);
    }
    // Two nodes: exactly the two ends.
    let ends = frame.resample::<2>(&prior, interval, 2).unwrap();
    assert_eq!(ends[0].along_m, interval.start_m());
    assert_eq!(ends[1].along_m, interval.end_m());
}

#[test]
fn resample_rejects_too_few_nodes() {
    let prior = straight_prior();
    let frame = CableFrame::fit(&prior).unwrap();
    let interval = frame.prior_interval(&prior).unwrap();
    for n in [0, 1] {
        let mut storage = [SENTINEL; 8];
        assert_eq!(
            frame.resample_into(&prior, interval, n, &mut storage),
            Err(Error::TooFewNodes)
        );
        assert_untouched(&storage);
        assert_eq!(
            frame.resample::<8>(&prior, interval, n),
            Err(Error::TooFewNodes)
        );
    }
}

#[test]
fn resample_rejects_more_nodes_than_storage() {
    let prior = straight_prior();
    let frame = CableFrame::fit(&prior).unwrap();
    let interval = frame.prior_interval(&prior).unwrap();
    let mut storage = [SENTINEL; 8];
    assert_eq!(
        frame.resample_into(&prior, interval, 9, &mut storage),
        Err(Error::CapacityExceeded {
            requested: 9,
            capacity: 8
        })
    );
    assert_untouched(&storage);
    let mut empty: [CablePoint; 0] = [];
    assert_eq!(
        frame.resample_into(&prior, interval, 2, &mut empty),
        Err(Error::CapacityExceeded {
            requested: 2,
            capacity: 0
        })
    );
    assert_eq!(
        frame.resample::<8>(&prior, interval, 9),
        Err(Error::CapacityExceeded {
            requested: 9,
            capacity: 8
        })
    );
    assert_eq!(
        frame.resample::<8>(&prior, interval, usize::MAX),
        Err(Error::CapacityExceeded {
            requested: usize::MAX,
            capacity: 8
        })
    );
    // Exactly full storage is fine.
    assert_eq!(
        frame
            .resample_into(&prior, interval, 8, &mut storage)
            .unwrap()
            .len(),
        8
    );
}

#[test]
fn resample_rejects_interval_outside_prior() {
    let prior = straight_prior();
    let frame = CableFrame::fit(&prior).unwrap();
    let span = frame.prior_interval(&prior).unwrap();
    let outside = [
        (span.start_m() - 1e-6, span.end_m()),
        (span.start_m(), span.end_m() + 1e-6),
        (span.start_m() - 10.0, span.end_m() + 10.0),
        (span.end_m() + 1.0, span.end_m() + 2.0),
        (span.start_m() - 2.0, span.start_m() - 1.0),
    ];
    for (a, b) in outside {
        let interval = SurveyInterval::try_new(a, b).unwrap();
        let mut storage = [SENTINEL; 16];
        assert_eq!(
            frame.resample_into(&prior, interval, 16, &mut storage),
            Err(Error::IntervalOutsidePrior),
            "[{a}, {b}]"
        );
        assert_untouched(&storage);
        assert_eq!(
            frame.resample::<16>(&prior, interval, 16),
            Err(Error::IntervalOutsidePrior)
        );
    }
}

#[test]
fn resample_rejects_bad_prior_and_leaves_storage() {
    let good = straight_prior();
    let frame = CableFrame::fit(&good).unwrap();
    let interval = frame.prior_interval(&good).unwrap();

    let mut nan = good.clone();
    nan[4].y = f64::NAN;
    let mut inf = good.clone();
    inf[0].x = f64::INFINITY;
    let mut back = good.clone();
    back.swap(5, 6);
    let cases: [(&[Point2<f64>], Error); 5] = [
        (&nan, Error::NonFinite),
        (&inf, Error::NonFinite),
        (&back, Error::DoublesBack { index: 6 }),
        (&[], Error::TooFewPoints),
        (&good[..1], Error::TooFewPoints),
    ];
    for (prior, expected) in cases {
        let mut storage = [SENTINEL; 16];
        assert_eq!(
            frame.resample_into(prior, interval, 16, &mut storage),
            Err(expected),
            "{prior:?}"
        );
        assert_untouched(&storage);
        assert_eq!(frame.prior_interval(prior), Err(expected));
    }
}

#[test]
fn errors_display() {
    let all = [
        Error::NonFinite,
        Error::NegativeLength,
        Error::TooFewPoints,
        Error::CoincidentPoints,
        Error::DoublesBack { index: 7 },
        Error::TooFewNodes,
        Error::CapacityExceeded {
            requested: 9,
            capacity: 8,
        },
        Error::EmptyInterval,
        Error::IntervalOutsidePrior,
    ];
    let texts: Vec<String> = all.iter().map(ToString::to_string).collect();
    for (i, t) in texts.iter().enumerate() {
        assert!(!t.is_empty());
        assert!(texts[..i].iter().all(|u| u != t), "duplicate message {t}");
    }
    assert!(texts[4].contains('7'));
    assert!(texts[6].contains('9') && texts[6].contains('8'));
    let _: &dyn core::error::Error = &all[0];
}

/// A 100,000-point route at UTM-like coordinates, gently meandering, resampled into
/// 100,000 nodes of a Vec. In the frame the route was built in, the nodes coincide with
/// the prior points, so they must reproduce the prior's along positions and offsets.
#[test]
#[cfg_attr(miri, ignore)] // slow under Miri: over 3 ms natively
fn long_route_into_vec_storage() {
    const M: usize = 100_000;
    let heading = 0.3_f64;
    let origin = Point2::new(4.2e6, 6.1e5);
    let (s, c) = heading.sin_cos();
    let spacing = 0.5;
    let offset = |i: usize| 2.0 * (i as f64 * 1e-3).sin();
    let prior: Vec<_> = (0..M)
        .map(|i| {
            let (a, n) = (i as f64 * spacing, offset(i));
            Point2::new(origin.x + a * c - n * s, origin.y + a * s + n * c)
        })
        .collect();

    // The fit copes with the long route: the meander is small against 50 km of route.
    let fitted = CableFrame::fit(&prior).unwrap();
    assert!((fitted.heading_rad() - heading).abs() < 1e-4);

    let frame = CableFrame::try_from_origin_heading(origin, heading).unwrap();
    let interval = frame.prior_interval(&prior).unwrap();
    // World coordinates of 4.2e6 m are rounded to ~1e-9 m.
    assert!(interval.start_m().abs() < 1e-8);
    assert!((interval.end_m() - spacing * (M - 1) as f64).abs() < 1e-8);

    let mut storage = vec![SENTINEL; M];
    let nodes = frame
        .resample_into(&prior, interval, M, &mut storage)
        .unwrap();
    assert_eq!(nodes.len(), M);
    assert_eq!(nodes[0].along_m, interval.start_m());
    assert_eq!(nodes[M - 1].along_m, interval.end_m());
    let d = interval.length_m() / (M - 1) as f64;
    for (i, node) in nodes.iter().enumerate() {
        assert!(
            (node.along_m - i as f64 * spacing).abs() < 1e-7,
            "node {i}: {node:?}"
        );
        assert!(
            (node.normal_m - offset(i)).abs() < 1e-7,
            "node {i}: {node:?} vs {}",
            offset(i)
        );
        if i > 0 {
            let gap = node.along_m - nodes[i - 1].along_m;
            assert!((gap - d).abs() <= 1e-9 * d, "gap {gap} at {i}");
        }
    }
}
