//! The per-run files: headers present even when a table has no rows, rows for a real
//! trial, and plots that show the scenario's seabed.

use cable_survey::output::write_trial;
use cable_survey::run::{Setup, Trial};
use cable_survey::scenario::Scenario;
use cable_survey::trial::run_trial;

const HEADERS: [(&str, &str); 4] = [
    (
        "trajectory.csv",
        "survey,time_s,true_north_m,true_east_m,est_north_m,est_east_m,true_x_c_m,true_y_c_m,heading_deg,mode",
    ),
    (
        "observations.csv",
        "survey,time_s,north_m,east_m,x_c_m,y_c_m,true_cable_in_image,route_updated",
    ),
    (
        "route.csv",
        "survey,x_c_m,prior_y_c_m,estimate_y_c_m,sigma_m,lower_y_c_m,upper_y_c_m",
    ),
    (
        "cable.csv",
        "kind,x_c_m,y_c_m,visible,inspected_initial,inspected_follow_up,inspected_lawnmower",
    ),
];

fn setup() -> Setup {
    Setup::new(Scenario::field_trial().unwrap()).unwrap()
}

fn out_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("cable-survey-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn empty_tables_keep_their_headers() {
    let setup = setup();
    let trial = Trial {
        seed: 0,
        initial: None,
        follow_up: None,
        lawnmower: None,
        wall_s: 0.0,
    };
    let dir = out_dir("empty");
    write_trial(&setup, &trial, &dir).unwrap();
    for (name, header) in HEADERS {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(header), "{name}");
        if name != "cable.csv" {
            assert_eq!(lines.next(), None, "{name} has rows without a survey");
        }
    }
    // No survey ran: the cable's points carry empty inspection flags, and no plot is made.
    let cable = std::fs::read_to_string(dir.join("cable.csv")).unwrap();
    let point = cable.lines().find(|l| l.starts_with("point,")).unwrap();
    assert!(point.ends_with(",,,"), "{point}");
    assert!(!dir.join("tracker.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_trial_writes_rows_with_fixed_decimals() {
    let setup = setup();
    let trial = run_trial(&setup, 1).unwrap();
    let dir = out_dir("trial");
    write_trial(&setup, &trial, &dir).unwrap();
    for (name, header) in HEADERS {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(header), "{name}");
        let row = lines.next().unwrap_or_else(|| panic!("{name} has no rows"));
        assert_eq!(
            row.split(',').count(),
            header.split(',').count(),
            "{name}: {row}"
        );
    }
    let traj = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let first = traj.lines().nth(1).unwrap();
    let fields: Vec<&str> = first.split(',').collect();
    // time_s with 2 decimals, positions with 3.
    assert_eq!(
        fields[1].split('.').nth(1).map(str::len),
        Some(2),
        "{first}"
    );
    assert_eq!(
        fields[2].split('.').nth(1).map(str::len),
        Some(3),
        "{first}"
    );
    for svg in ["tracker.svg", "lawnmower.svg"] {
        let text = std::fs::read_to_string(dir.join(svg)).unwrap();
        assert!(
            text.starts_with("<svg") && text.ends_with("</svg>\n"),
            "{svg}"
        );
        // The seabed layers: every substrate and linear feature of the scenario has its
        // legend entry, and each substrate region is drawn.
        for s in &setup.world.substrates {
            assert!(text.contains(&format!(">{}", s.name)), "{svg}: {}", s.name);
        }
        for f in &setup.world.features {
            assert!(text.contains(&format!(">{}<", f.name)), "{svg}: {}", f.name);
        }
        let regions = text
            .lines()
            .filter(|l| l.starts_with("<polygon") && l.contains(r#"stroke-dasharray="5,3""#))
            .count();
        assert_eq!(regions, setup.world.substrates.len() - 1, "{svg}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
