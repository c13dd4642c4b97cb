//! Per-run output files: CSVs of the trajectory, observations, route estimates with their
//! envelope, and the true cable with the inspection points; plus the SVG plots.

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

use crate::run::{Setup, SurveyOutcome, Trial};
use crate::svg;

fn surveys(trial: &Trial) -> Vec<(&'static str, &SurveyOutcome)> {
    [
        ("initial", &trial.initial),
        ("follow-up", &trial.follow_up),
        ("lawnmower", &trial.lawnmower),
    ]
    .into_iter()
    .filter_map(|(n, s)| s.as_ref().map(|s| (n, s)))
    .collect()
}

fn write(dir: &Path, name: &str, text: &str) -> Result<(), String> {
    let p = dir.join(name);
    fs::write(&p, text).map_err(|e| format!("cannot write {}: {e}", p.display()))
}

/// Writes one trial's files into `dir` (created if needed).
///
/// # Errors
/// A message naming the file that could not be written.
pub fn write_trial(setup: &Setup, trial: &Trial, dir: &Path) -> Result<(), String> {
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let f = &setup.frame;
    let mut traj = String::from(
        "survey,time_s,true_north_m,true_east_m,est_north_m,est_east_m,true_x_c_m,true_y_c_m,heading_deg,mode\n",
    );
    let mut obs = String::from(
        "survey,time_s,north_m,east_m,x_c_m,y_c_m,true_cable_in_image,route_updated\n",
    );
    let mut route =
        String::from("survey,x_c_m,prior_y_c_m,estimate_y_c_m,sigma_m,lower_y_c_m,upper_y_c_m\n");
    for (name, s) in surveys(trial) {
        for r in &s.trajectory {
            let c = f.world_to_cable(&r.truth);
            let _ = writeln!(
                traj,
                "{name},{:.2},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.2},{}",
                r.time_s,
                r.truth.x,
                r.truth.y,
                r.estimate.x,
                r.estimate.y,
                c.along_m,
                c.normal_m,
                r.heading_rad.to_degrees(),
                r.mode
            );
        }
        for o in &s.observations {
            let c = f.world_to_cable(&o.position);
            let _ = writeln!(
                obs,
                "{name},{:.2},{:.3},{:.3},{:.3},{:.3},{},{}",
                o.time_s,
                o.position.x,
                o.position.y,
                c.along_m,
                c.normal_m,
                o.true_cable_in_image,
                o.route_updated
            );
        }
        for n in s.route.iter().flatten() {
            let _ = writeln!(
                route,
                "{name},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3}",
                n.along_m,
                n.prior_m,
                n.estimate_m,
                n.sigma_m,
                n.estimate_m - n.sigma_m,
                n.estimate_m + n.sigma_m
            );
        }
    }
    write(dir, "trajectory.csv", &traj)?;
    write(dir, "observations.csv", &obs)?;
    write(dir, "route.csv", &route)?;
    let mut cable = String::from(
        "kind,x_c_m,y_c_m,visible,inspected_initial,inspected_follow_up,inspected_lawnmower\n",
    );
    let n_seg = setup.world.cable.vertices.len();
    for i in 0..n_seg {
        if let Some(p) = setup.world.cable.vertices.get(i) {
            let c = f.world_to_cable(p);
            let vis = setup.world.cable.visible.get(i).copied().unwrap_or(false);
            let _ = writeln!(cable, "vertex,{:.3},{:.3},{vis},,,", c.along_m, c.normal_m);
        }
    }
    let flags = |s: &Option<SurveyOutcome>| -> Vec<Option<bool>> {
        match s {
            Some(s) => s.coverage.iter().map(|(_, _, i)| Some(i)).collect(),
            None => vec![None; setup.coverage.iter().count()],
        }
    };
    let (fi, ff, fl) = (
        flags(&trial.initial),
        flags(&trial.follow_up),
        flags(&trial.lawnmower),
    );
    let show = |v: Option<&Option<bool>>| {
        v.copied()
            .flatten()
            .map_or(String::new(), |b| b.to_string())
    };
    for (k, (p, vis, _)) in setup.coverage.iter().enumerate() {
        let c = f.world_to_cable(p);
        let _ = writeln!(
            cable,
            "point,{:.3},{:.3},{vis},{},{},{}",
            c.along_m,
            c.normal_m,
            show(fi.get(k)),
            show(ff.get(k)),
            show(fl.get(k))
        );
    }
    write(dir, "cable.csv", &cable)?;
    if trial.initial.is_some() {
        write(
            dir,
            "tracker.svg",
            &svg::plot(setup, trial, svg::Which::Tracker),
        )?;
    }
    if trial.lawnmower.is_some() {
        write(
            dir,
            "lawnmower.svg",
            &svg::plot(setup, trial, svg::Which::Lawnmower),
        )?;
    }
    Ok(())
}
