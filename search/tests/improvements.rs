//! The improvement switches: names, sets, and what each switch turns off in the validated
//! configuration (the paper's value whatever the parameter says).

use cable_detect_tiles::Camera;
use cable_graph::Kernel;
use cable_graph::route::RouteMapSettings;
use cable_search::{Improvement, ImprovementSet, TrackerSettings};

fn camera() -> Camera {
    Camera::try_new(60f32.to_radians(), 46f32.to_radians(), 2.0).unwrap()
}

#[test]
fn names_are_unique_and_round_trip() {
    for (k, i) in Improvement::ALL.into_iter().enumerate() {
        assert_eq!(Improvement::from_name(i.name()), Some(i));
        for j in Improvement::ALL.into_iter().skip(k + 1) {
            assert_ne!(i.name(), j.name());
        }
    }
    assert_eq!(ImprovementSet::ALL.iter().count(), Improvement::ALL.len());
    assert_eq!(ImprovementSet::NONE.iter().count(), 0);
    assert_eq!(ImprovementSet::default(), ImprovementSet::DEFAULT);
    assert_eq!(
        ImprovementSet::ALL.without(Improvement::Curvature),
        ImprovementSet::DEFAULT
    );
    let set: ImprovementSet = [Improvement::LineChecks, Improvement::MissBudget]
        .into_iter()
        .collect();
    assert_eq!(
        set.iter().collect::<Vec<_>>(),
        [Improvement::MissBudget, Improvement::LineChecks]
    );
}

#[test]
fn the_paper_method_has_no_improvement_end_to_end() {
    let paper = TrackerSettings::paper_method(camera()).build().unwrap();
    let none = TrackerSettings::paper_trial(camera())
        .with_improvements(ImprovementSet::NONE)
        .build()
        .unwrap();
    for config in [paper, none] {
        assert_eq!(config.improvements(), ImprovementSet::NONE);
        assert!(!config.zigzag_at_once());
        assert!(config.route_bearing_sigma_rad().is_infinite());
        assert_eq!(config.local_search_m(), 0.0);
        assert_eq!(config.follow_miss_frames(), u32::MAX);
        assert_eq!(config.acquisition(), None);
        assert_eq!(config.ilos().kappa_mps(), 0.0);
        assert_eq!(config.route().kernel(), Kernel::Quadratic);
        assert_eq!(
            config.route().anchor_sigma_m(),
            Some(RouteMapSettings::WELL_POSED_ANCHOR_SIGMA_M)
        );
        assert!(!config.detector().line_checks());
        assert!(!config.keeps_evidence());
        assert_eq!(config.route().min_run_span_m(), 0.0);
        assert_eq!(config.route().run_gap_m(), 0.0);
        assert!(!config.route().free_heading());
        assert_eq!(config.route().curvature_scale(), 0.0);
        assert_eq!(config.run_gap_frames(), None);
    }
    let all = TrackerSettings::paper_trial(camera()).build().unwrap();
    assert_eq!(all.improvements(), ImprovementSet::DEFAULT);
    assert!(all.zigzag_at_once() && all.detector().line_checks());
    // The route map's own settings, with the tracker's run span (change 11), free heading
    // (change 13) and run gap (change 14).
    assert_eq!(
        all.route(),
        RouteMapSettings {
            min_run_span_m: cable_search::Improvements::MIN_RUN_SPAN_M,
            free_heading: true,
            run_gap_m: cable_search::Improvements::RUN_GAP_M,
            ..RouteMapSettings::paper_trial()
        }
        .build()
        .unwrap()
    );
    // A span the route settings give is kept, and switched off it is the paper's 0.
    let mut given = TrackerSettings::paper_trial(camera());
    given.route.min_run_span_m = 2.5;
    assert_eq!(given.build().unwrap().route().min_run_span_m(), 2.5);
    let off = given.with_improvements(ImprovementSet::DEFAULT.without(Improvement::RunSpan));
    assert_eq!(off.build().unwrap().route().min_run_span_m(), 0.0);
    // So is a run gap, and switched off it is the paper's distance test.
    let mut given = TrackerSettings::paper_trial(camera());
    given.route.run_gap_m = 6.0;
    assert_eq!(given.build().unwrap().route().run_gap_m(), 6.0);
    let off = given.with_improvements(ImprovementSet::DEFAULT.without(Improvement::LateralRuns));
    let off = off.build().unwrap();
    assert_eq!((off.route().run_gap_m(), off.run_gap_frames()), (0.0, None));
    // The curvature prior is off by default; on, it is the tracker's scale, or the one the
    // route settings give.
    assert_eq!(all.route().curvature_scale(), 0.0);
    let on = TrackerSettings::paper_trial(camera())
        .with_improvements(ImprovementSet::ALL)
        .build()
        .unwrap();
    assert_eq!(
        on.route().curvature_scale(),
        cable_search::Improvements::CURVATURE_SCALE
    );
    let mut given = TrackerSettings::paper_trial(camera());
    given.route.curvature_scale = 3.5;
    assert_eq!(given.build().unwrap().route().curvature_scale(), 0.0);
    let off = given.with_improvements(ImprovementSet::ALL);
    assert_eq!(off.build().unwrap().route().curvature_scale(), 3.5);
}

#[test]
fn each_switch_turns_off_its_change_alone() {
    let all = TrackerSettings::paper_trial(camera())
        .with_improvements(ImprovementSet::ALL)
        .build()
        .unwrap();
    for i in Improvement::ALL {
        let but = TrackerSettings::paper_trial(camera())
            .with_improvements(ImprovementSet::ALL.without(i))
            .build()
            .unwrap();
        let differs = [
            but.zigzag_at_once() != all.zigzag_at_once(),
            but.route_bearing_sigma_rad() != all.route_bearing_sigma_rad(),
            but.local_search_m() != all.local_search_m(),
            but.follow_miss_frames() != all.follow_miss_frames(),
            but.ilos() != all.ilos(),
            but.acquisition() != all.acquisition(),
            but.route().anchor_sigma_m() != all.route().anchor_sigma_m(),
            but.route().kernel() != all.route().kernel(),
            but.detector() != all.detector(),
            but.keeps_evidence() != all.keeps_evidence(),
            but.route().min_run_span_m() != all.route().min_run_span_m(),
            but.confirms_evidence() != all.confirms_evidence(),
            but.route().free_heading() != all.route().free_heading(),
            but.route().run_gap_m() != all.route().run_gap_m()
                || but.run_gap_frames() != all.run_gap_frames(),
            but.route().curvature_scale() != all.route().curvature_scale(),
        ];
        let which: Vec<usize> = (0..differs.len()).filter(|&k| differs[k]).collect();
        let expected = Improvement::ALL.iter().position(|j| *j == i).unwrap();
        assert_eq!(which, [expected], "{}", i.name());
    }
}
