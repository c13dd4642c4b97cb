//! Per-run output files: CSVs of the trajectory, observations, route estimates with their
//! envelope, and the true cable with the inspection points; plus the SVG plots.

use std::fs;
use std::path::Path;

use crate::frame::SurveyFrame;
use anyhow::Context as _;
use serde::{Serialize, Serializer};

use crate::autopilot::RouteRow;
use crate::run::{ObsRow, Setup, SurveyOutcome, TrajRow, Trial};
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

/// A number written with `D` decimals (the files' precision: 2 for times and headings, 3
/// for positions), not serde's shortest round-trip form.
#[derive(Clone, Copy, Debug, Default)]
struct Fixed<const D: usize>(f64);

impl<const D: usize> Serialize for Fixed<D> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(&format_args!("{:.*}", D, self.0))
    }
}

/// A row of `trajectory.csv`: one logged sample of a survey.
#[derive(Default, Serialize)]
struct TrajectoryRecord<'a> {
    survey: &'a str,
    time_s: Fixed<2>,
    true_north_m: Fixed<3>,
    true_east_m: Fixed<3>,
    est_north_m: Fixed<3>,
    est_east_m: Fixed<3>,
    true_x_c_m: Fixed<3>,
    true_y_c_m: Fixed<3>,
    heading_deg: Fixed<2>,
    mode: &'a str,
}

impl<'a> TrajectoryRecord<'a> {
    fn new(f: &SurveyFrame, survey: &'a str, r: &TrajRow) -> Self {
        let c = f.world_to_cable(&r.truth);
        Self {
            survey,
            time_s: Fixed(r.time_s),
            true_north_m: Fixed(r.truth.x),
            true_east_m: Fixed(r.truth.y),
            est_north_m: Fixed(r.estimate.x),
            est_east_m: Fixed(r.estimate.y),
            true_x_c_m: Fixed(c.along_m),
            true_y_c_m: Fixed(c.normal_m),
            heading_deg: Fixed(r.heading_rad.to_degrees()),
            mode: r.mode,
        }
    }
}

/// A row of `observations.csv`.
#[derive(Default, Serialize)]
struct ObservationRecord<'a> {
    survey: &'a str,
    time_s: Fixed<2>,
    north_m: Fixed<3>,
    east_m: Fixed<3>,
    x_c_m: Fixed<3>,
    y_c_m: Fixed<3>,
    true_cable_in_image: bool,
    route_updated: bool,
}

impl<'a> ObservationRecord<'a> {
    fn new(f: &SurveyFrame, survey: &'a str, o: &ObsRow) -> Self {
        let c = f.world_to_cable(&o.position);
        Self {
            survey,
            time_s: Fixed(o.time_s),
            north_m: Fixed(o.position.x),
            east_m: Fixed(o.position.y),
            x_c_m: Fixed(c.along_m),
            y_c_m: Fixed(c.normal_m),
            true_cable_in_image: o.true_cable_in_image,
            route_updated: o.route_updated,
        }
    }
}

/// A row of `route.csv`: one node of the final route estimate with its `± sigma` band.
#[derive(Default, Serialize)]
struct RouteRecord<'a> {
    survey: &'a str,
    x_c_m: Fixed<3>,
    prior_y_c_m: Fixed<3>,
    estimate_y_c_m: Fixed<3>,
    sigma_m: Fixed<3>,
    lower_y_c_m: Fixed<3>,
    upper_y_c_m: Fixed<3>,
}

impl<'a> RouteRecord<'a> {
    fn new(survey: &'a str, n: &RouteRow) -> Self {
        Self {
            survey,
            x_c_m: Fixed(n.along_m),
            prior_y_c_m: Fixed(n.prior_m),
            estimate_y_c_m: Fixed(n.estimate_m),
            sigma_m: Fixed(n.sigma_m),
            lower_y_c_m: Fixed(n.estimate_m - n.sigma_m),
            upper_y_c_m: Fixed(n.estimate_m + n.sigma_m),
        }
    }
}

/// A row of `cable.csv`: a vertex of the true cable, or an inspection point with whether
/// each survey inspected it (empty when that survey did not run, and for vertices).
#[derive(Default, Serialize)]
struct CableRecord {
    kind: &'static str,
    x_c_m: Fixed<3>,
    y_c_m: Fixed<3>,
    visible: bool,
    inspected_initial: Option<bool>,
    inspected_follow_up: Option<bool>,
    inspected_lawnmower: Option<bool>,
}

/// Writes `rows` to `dir/name` as CSV, with the header from the record's field names; a
/// table without rows still gets its header.
fn write_csv<R: Serialize + Default>(
    dir: &Path,
    name: &str,
    rows: impl IntoIterator<Item = R>,
) -> anyhow::Result<()> {
    let p = dir.join(name);
    let context = || format!("cannot write {}", p.display());
    let mut w = csv::Writer::from_path(&p).with_context(context)?;
    let mut empty = true;
    for r in rows {
        w.serialize(r).with_context(context)?;
        empty = false;
    }
    w.flush().with_context(context)?;
    if empty {
        // csv writes the header with the first record: take it from a default one.
        let mut probe = csv::Writer::from_writer(Vec::new());
        probe.serialize(R::default()).with_context(context)?;
        let bytes = probe.into_inner().map_err(|e| e.into_error())?;
        let header = bytes.split_inclusive(|b| *b == b'\n').next().unwrap_or(&[]);
        fs::write(&p, header).with_context(context)?;
    }
    Ok(())
}

fn write(dir: &Path, name: &str, text: &str) -> anyhow::Result<()> {
    let p = dir.join(name);
    fs::write(&p, text).with_context(|| format!("cannot write {}", p.display()))
}

/// Writes one trial's files into `dir` (created if needed).
///
/// # Errors
/// An I/O error, with the file that could not be written as context.
pub fn write_trial(setup: &Setup, trial: &Trial, dir: &Path) -> anyhow::Result<()> {
    fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let f = &setup.frame;
    let surveys = surveys(trial);
    write_csv(
        dir,
        "trajectory.csv",
        surveys.iter().flat_map(|(name, s)| {
            s.trajectory
                .iter()
                .map(|r| TrajectoryRecord::new(f, name, r))
        }),
    )?;
    write_csv(
        dir,
        "observations.csv",
        surveys.iter().flat_map(|(name, s)| {
            s.observations
                .iter()
                .map(|o| ObservationRecord::new(f, name, o))
        }),
    )?;
    write_csv(
        dir,
        "route.csv",
        surveys
            .iter()
            .flat_map(|(name, s)| s.route.iter().flatten().map(|n| RouteRecord::new(name, n))),
    )?;
    let cable = &setup.world.cable;
    let vertices = cable.vertices.iter().enumerate().map(|(i, p)| {
        let c = f.world_to_cable(p);
        CableRecord {
            kind: "vertex",
            x_c_m: Fixed(c.along_m),
            y_c_m: Fixed(c.normal_m),
            visible: cable.visible.get(i).copied().unwrap_or(false),
            ..CableRecord::default()
        }
    });
    // Per survey, whether it inspected each point (None for a survey that did not run).
    let flags = |s: &Option<SurveyOutcome>| {
        s.as_ref()
            .map(|s| s.coverage.iter().map(|(_, _, i)| i).collect::<Vec<_>>())
    };
    let (initial, follow_up, lawnmower) = (
        flags(&trial.initial),
        flags(&trial.follow_up),
        flags(&trial.lawnmower),
    );
    let inspected = |f: &Option<Vec<bool>>, k: usize| f.as_ref().and_then(|f| f.get(k).copied());
    let points = setup
        .coverage
        .iter()
        .enumerate()
        .map(|(k, (p, visible, _))| {
            let c = f.world_to_cable(p);
            CableRecord {
                kind: "point",
                x_c_m: Fixed(c.along_m),
                y_c_m: Fixed(c.normal_m),
                visible,
                inspected_initial: inspected(&initial, k),
                inspected_follow_up: inspected(&follow_up, k),
                inspected_lawnmower: inspected(&lawnmower, k),
            }
        });
    write_csv(dir, "cable.csv", vertices.chain(points))?;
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
