//! Aggregation over seeds, the printed results table (laid out like the paper's efficiency
//! table, with the paper's figures beside ours) and the JSON summary.

use std::fmt::Write as _;

use serde::ser::{SerializeMap as _, Serializer};
use tabled::builder::Builder;
use tabled::settings::style::HorizontalLine;
use tabled::settings::{Alignment, Span, Style};

use crate::faults::FaultCounts;
use crate::metrics::{Metrics, RouteMetrics};
use crate::run::{Setup, SurveyOutcome, Trial};
use crate::scenario::Scenario;
use crate::step_times::StepTimes;
use cable_search::ImprovementSet;

/// Mean and sample standard deviation of one metric over the runs, in percent; NaN when
/// no run has the metric (a survey that did not run).
#[derive(Clone, Copy, Debug)]
pub struct Stat {
    /// Mean, percent.
    pub mean: f64,
    /// Sample standard deviation, percent (0 for a single run).
    pub sd: f64,
}

impl Stat {
    /// The statistics of the finite `fractions`, in percent.
    pub fn of_fractions(fractions: impl Iterator<Item = f64>) -> Self {
        Self::of_scaled(fractions, 100.0)
    }

    /// The statistics of the finite `values`, each multiplied by `scale`.
    pub fn of_scaled(values: impl Iterator<Item = f64>, scale: f64) -> Self {
        let xs: Vec<f64> = values
            .filter(|x| x.is_finite())
            .map(|x| scale * x)
            .collect();
        if xs.is_empty() {
            return Self {
                mean: f64::NAN,
                sd: f64::NAN,
            };
        }
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = if xs.len() > 1 {
            xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        Self {
            mean,
            sd: var.sqrt(),
        }
    }

    /// The table cell: `mean ± sd` over several runs, the value alone for one, `-` for none.
    fn cell(self, runs: usize) -> String {
        if !self.mean.is_finite() {
            "-".into()
        } else if runs > 1 {
            format!("{:.1} ± {:.1}", self.mean, self.sd)
        } else {
            format!("{:.2}", self.mean)
        }
    }
}

/// What the runs gave, aggregated. Its serialisation is the `--json` summary: each metric's
/// mean under the metric's name and its standard deviation under `<name>_sd` (null where no
/// run has it), plus the fields below that are not skipped.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Number of runs.
    pub runs: usize,
    /// First seed.
    pub seed: u64,
    /// Each headline metric over the runs.
    #[serde(flatten, serialize_with = "stats_flat")]
    pub metrics: Metrics<Stat>,
    /// How well the route learned the true cable, over the runs: metres for the
    /// `route_rms_error*_m` keys, percent for the fractions, mean and `<name>_sd`.
    #[serde(flatten, serialize_with = "route_stats_flat")]
    pub route: RouteMetrics<Stat>,
    /// The route metrics and the combined inspection of each run (for the table's tails).
    #[serde(skip)]
    pub per_run: Vec<(RouteMetrics, f64)>,
    /// Each run's headline metrics, fractions (for the tails of the rules table).
    #[serde(skip)]
    pub per_run_metrics: Vec<Metrics>,
    /// Runs whose initial survey accepted a run of observations (re-solved the route map
    /// from it), which is what moves the route for the follow-up.
    pub initial_surveys_with_accepted_run: usize,
    /// Surveys stopped by the time limit (each a warning).
    pub timed_out: usize,
    /// Surveys stopped by an error (each an error).
    pub surveys_errored: usize,
    /// The message of the first survey stopped by an error (null when none was).
    pub first_error: Option<String>,
    /// The warnings the table prints, counted: surveys stopped by the time limit or by an
    /// error (`timed_out + surveys_errored`), so a script can fail a run set on a non-zero
    /// count without reading the table.
    pub warnings: usize,
    /// Mean per-run wall time, s.
    #[serde(rename = "wall_s_per_run")]
    pub wall_s: f64,
    /// Faults injected into the tracker's surveys (initial and follow-up), per kind, summed
    /// over the runs (the lawnmower's are in its [`crate::run::SurveyOutcome::faults`]).
    pub faults_injected: FaultCounts,
    /// Steps the tracker refused (an error, or a pose it held) and results it ignored (a
    /// re-delivered or out-of-order frame), summed over its surveys of every run (the surveys
    /// went on).
    pub faults_refused: usize,
    /// The first message of a step the tracker refused.
    #[serde(skip)]
    pub first_refusal: Option<String>,
    /// Observations per tracker survey (mean) and the share whose image truly held cable.
    #[serde(skip)]
    pub observations: (f64, f64),
    /// Classifier results per tracker survey (mean) and the share with cable truly in view.
    #[serde(skip)]
    pub frames: (f64, f64),
    /// The wall times of the tracker's steps, when the setup timed them (`--step-times`);
    /// absent from the JSON otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step_times: Option<StepTimes>,
}

/// Writes each `Stat` of `metrics` as two flat entries, `name: mean` and `name_sd: sd`.
fn stats_flat<S: Serializer>(metrics: &Metrics<Stat>, serializer: S) -> Result<S::Ok, S::Error> {
    let means = serde_json::to_value(metrics.map(|s| s.mean)).map_err(serde::ser::Error::custom)?;
    let sds = serde_json::to_value(metrics.map(|s| s.sd)).map_err(serde::ser::Error::custom)?;
    let mut map = serializer.serialize_map(None)?;
    for (name, mean) in means.as_object().into_iter().flatten() {
        map.serialize_entry(name, mean)?;
    }
    for (name, sd) in sds.as_object().into_iter().flatten() {
        map.serialize_entry(&format!("{name}_sd"), sd)?;
    }
    map.end()
}

/// Writes each `Stat` of the route metrics as `name: mean` and `name_sd: sd`.
fn route_stats_flat<S: Serializer>(
    metrics: &RouteMetrics<Stat>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    let means = serde_json::to_value(metrics.map(|s| s.mean)).map_err(serde::ser::Error::custom)?;
    let sds = serde_json::to_value(metrics.map(|s| s.sd)).map_err(serde::ser::Error::custom)?;
    let mut map = serializer.serialize_map(None)?;
    for (name, mean) in means.as_object().into_iter().flatten() {
        map.serialize_entry(name, mean)?;
    }
    for (name, sd) in sds.as_object().into_iter().flatten() {
        map.serialize_entry(&format!("{name}_sd"), sd)?;
    }
    map.end()
}

/// Mean, the tail the worst tenth of the runs reach (the 10th percentile, or the 90th for
/// an error, nearest rank) and the worst run of the finite `values`; NaN for none.
pub fn tails(values: impl Iterator<Item = f64>, higher_is_worse: bool) -> [f64; 3] {
    let mut xs: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    if xs.is_empty() {
        return [f64::NAN; 3];
    }
    xs.sort_by(|a, b| a.total_cmp(b));
    if higher_is_worse {
        xs.reverse();
    }
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    // Nearest rank: the ceil(n / 10)-th worst value.
    let rank = xs.len().div_ceil(10).saturating_sub(1);
    let tail = xs.get(rank).copied().unwrap_or(f64::NAN);
    let worst = xs.first().copied().unwrap_or(f64::NAN);
    [mean, tail, worst]
}

/// Aggregates the trials.
pub fn summarise(setup: &Setup, trials: &[Trial], seed: u64) -> Summary {
    let per_trial: Vec<Metrics> = trials.iter().map(|t| t.metrics(setup)).collect();
    let metrics = Metrics::from_each(|field: fn(&Metrics) -> &f64| {
        Stat::of_fractions(per_trial.iter().map(|m| *field(m)))
    });
    let per_route: Vec<RouteMetrics> = trials.iter().map(|t| t.route_metrics(setup)).collect();
    let route = RouteMetrics::from_each(|field: fn(&RouteMetrics) -> &f64, metres| {
        Stat::of_scaled(
            per_route.iter().map(|m| *field(m)),
            if metres { 1.0 } else { 100.0 },
        )
    });
    let per_run = per_route
        .into_iter()
        .zip(per_trial.iter().map(|m| m.inspection_combined))
        .collect();
    let per_run_metrics = per_trial.clone();
    let surveys = || {
        trials
            .iter()
            .flat_map(|t| [&t.initial, &t.follow_up, &t.lawnmower])
            .flatten()
    };
    let tracker_surveys: Vec<_> = trials
        .iter()
        .flat_map(|t| [&t.initial, &t.follow_up])
        .flatten()
        .collect();
    let ns = tracker_surveys.len().max(1) as f64;
    let obs: usize = tracker_surveys.iter().map(|s| s.observations.len()).sum();
    let obs_true: usize = tracker_surveys
        .iter()
        .map(|s| {
            s.observations
                .iter()
                .filter(|o| o.true_cable_in_image)
                .count()
        })
        .sum();
    let frames: usize = tracker_surveys.iter().map(|s| s.frames).sum();
    let frames_cable: usize = tracker_surveys.iter().map(|s| s.frames_with_cable).sum();
    let errors: Vec<&String> = surveys().filter_map(|s| s.error.as_ref()).collect();
    let timed_out = surveys().filter(|s| s.timed_out).count();
    let mut faults_injected = FaultCounts::default();
    for s in &tracker_surveys {
        faults_injected.add(&s.faults);
    }
    Summary {
        scenario: setup.scenario.name.clone(),
        runs: trials.len(),
        seed,
        metrics,
        route,
        per_run,
        per_run_metrics,
        initial_surveys_with_accepted_run: trials
            .iter()
            .filter(|t| {
                t.initial
                    .as_ref()
                    .is_some_and(|s| s.observations.iter().any(|o| o.route_updated))
            })
            .count(),
        timed_out,
        surveys_errored: errors.len(),
        first_error: errors.first().map(|s| (*s).clone()),
        warnings: timed_out + errors.len(),
        faults_injected,
        faults_refused: tracker_surveys.iter().map(|s| s.refused).sum(),
        first_refusal: tracker_surveys.iter().find_map(|s| s.first_refusal.clone()),
        wall_s: trials.iter().map(|t| t.wall_s).sum::<f64>() / trials.len().max(1) as f64,
        observations: (obs as f64 / ns, obs_true as f64 / obs.max(1) as f64),
        frames: (
            frames as f64 / ns,
            frames_cable as f64 / frames.max(1) as f64,
        ),
        step_times: setup.time_steps.then(|| {
            let timed = |survey: fn(&Trial) -> Option<&SurveyOutcome>| {
                trials
                    .iter()
                    .filter_map(move |t| survey(t)?.step_times.as_deref())
            };
            StepTimes::of(
                timed(|t| t.initial.as_ref()),
                timed(|t| t.follow_up.as_ref()),
            )
        }),
    }
}

/// The paper's one sentence on its earlier simulation, as it states it.
pub const EARLIER_SIMULATION: &str = "Paper's earlier simulation (its set-up is not described beyond the two rates): \
     2 % false positives and 25 % false negatives gave 90.3 ± 4.7 % cable coverage.";

/// The paper's rows: label, inspection initial, follow-up and combined, distance and survey
/// efficiency.
const PAPER: [[&str; 6]; 4] = [
    [
        "Paper dive 1 (L_wp 12 m)",
        "21.59",
        "36.36",
        "52.27",
        "26.62",
        "13.91",
    ],
    [
        "Paper dive 2 (L_wp 12 m)",
        "29.55",
        "46.59",
        "57.95",
        "21.18",
        "12.27",
    ],
    [
        "Paper dive 3 (L_wp 6 m)",
        "10.23",
        "54.55",
        "59.09",
        "34.94",
        "20.65",
    ],
    ["Paper lawnmower", "100", "-", "-", "8", "8"],
];

/// The two header rows; the inspection heading spans its three columns.
const HEADER: [[&str; 6]; 2] = [
    [
        "Dive",
        "Inspection efficiency (%)",
        "",
        "",
        "Distance",
        "Survey",
    ],
    [
        "",
        "Initial",
        "Follow-up",
        "Combined",
        "efficiency (%)",
        "efficiency (%)",
    ],
];

/// The efficiency table: header, the paper's rows, then ours, all cells centred.
fn efficiency_table(setup: &Setup, s: &Summary) -> String {
    let m = &s.metrics;
    let cell = |stat: Stat| stat.cell(s.runs);
    let mut b = Builder::default();
    for row in HEADER.into_iter().chain(PAPER) {
        b.push_record(row);
    }
    b.push_record([
        format!(
            "Simulated tracker (L_wp {} m)",
            setup.scenario.tracker.look_ahead_m
        ),
        cell(m.inspection_initial),
        cell(m.inspection_followup),
        cell(m.inspection_combined),
        cell(m.distance_efficiency),
        cell(m.survey_efficiency),
    ]);
    b.push_record([
        "Simulated lawnmower".into(),
        cell(m.lawnmower_inspection),
        "-".into(),
        "-".into(),
        cell(m.lawnmower_distance_efficiency),
        cell(m.lawnmower_survey_efficiency),
    ]);
    let rule = HorizontalLine::full('-', '+', '+', '+');
    let mut table = b.build();
    table
        .with(
            Style::ascii()
                .remove_horizontal()
                .horizontals([(HEADER.len(), rule), (HEADER.len() + PAPER.len(), rule)]),
        )
        .with(Alignment::center())
        .modify((0, 1), Span::column(3));
    table.to_string()
}

/// The results table with its notes.
pub fn table(setup: &Setup, s: &Summary) -> String {
    let sc = &setup.scenario;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Scenario '{}': {} run(s) from seed {}{}",
        sc.name,
        s.runs,
        s.seed,
        if s.runs > 1 {
            ", mean ± standard deviation"
        } else {
            ""
        }
    );
    let _ = writeln!(out, "{}", efficiency_table(setup, s));
    out.push_str(&notes(setup, s));
    out
}

/// The notes under a results table: what the scenario's rules did (one rule set).
fn notes(setup: &Setup, s: &Summary) -> String {
    let sc = &setup.scenario;
    let mut out = String::new();
    let follow = sc.survey.follow_up;
    let _ = writeln!(
        out,
        "Tracker distance and survey efficiency are {}; initial survey alone: distance {} %, survey {} %.",
        if follow {
            "those of the combined surveys (cable length / total distance of both), as in the paper"
        } else {
            "those of the initial survey (no follow-up in this scenario)"
        },
        s.metrics.distance_efficiency_initial.cell(s.runs),
        s.metrics.survey_efficiency_initial.cell(s.runs)
    );
    let _ = writeln!(out, "{EARLIER_SIMULATION}");
    let _ = writeln!(
        out,
        "Tracker: {:.0} classifier results per survey, {:.0} % with visible cable truly in view; {:.1} observations per survey, {:.0} % of them from images truly showing cable.",
        s.frames.0,
        100.0 * s.frames.1,
        s.observations.0,
        100.0 * s.observations.1
    );
    let _ = write!(out, "{}", route_lines(s));
    if s.timed_out > 0 {
        let _ = writeln!(
            out,
            "WARNING: {} survey(s) stopped at the time limit.",
            s.timed_out
        );
    }
    if s.faults_injected.total() > 0 || s.faults_refused > 0 {
        let f = &s.faults_injected;
        let _ = writeln!(
            out,
            "Faults injected into the tracker's surveys: {} navigation outlier(s), {} navigation reset(s), {} classifier stall(s), {} duplicated and {} out-of-order result(s); {} step(s) or result(s) the tracker refused or ignored.",
            f.nav_outlier,
            f.nav_reset,
            f.classifier_stall,
            f.duplicate_frame,
            f.out_of_order_frame,
            s.faults_refused
        );
    }
    if let Some(m) = &s.first_refusal {
        let _ = writeln!(out, "First step the tracker refused: {m}");
    }
    if let Some(m) = &s.first_error {
        let n = s.surveys_errored;
        let _ = writeln!(out, "WARNING: {n} survey(s) stopped by an error, e.g.: {m}");
    }
    let _ = writeln!(out, "Mean wall time per run: {:.2} s.", s.wall_s);
    out
}

/// The notes under the rules table, for the scenario's own rules (`set`).
pub fn table_notes(setup: &Setup, s: &Summary, set: ImprovementSet) -> String {
    let rules = if set == ImprovementSet::NONE {
        "the paper's rules"
    } else if set == ImprovementSet::DEFAULT {
        "the improved rules"
    } else {
        "the scenario's rules"
    };
    let accepted = format!(
        "Initial surveys that accepted a run of observations (and so moved the route for the follow-up), {rules}: {} of {}.\n",
        s.initial_surveys_with_accepted_run, s.runs
    );
    format!("Below, {rules}:\n{}{accepted}", notes(setup, s))
}

/// The route lines of the table: mean, the worst tenth's tail and the worst run of each
/// route metric and of the combined inspection.
fn route_lines(s: &Summary) -> String {
    let mut out = String::new();
    if s.per_run
        .iter()
        .all(|(m, _)| !m.route_rms_error_m.is_finite())
    {
        return out;
    }
    let _ = writeln!(
        out,
        "Route against the true cable over {} run(s): mean / worst tenth (10th or 90th percentile) / worst",
        s.runs
    );
    let row = |label: &str, field: fn(&RouteMetrics) -> f64, metres: bool| {
        let [m, t, w] = tails(s.per_run.iter().map(|(r, _)| field(r)), metres);
        let (k, unit) = if metres { (1.0, "m") } else { (100.0, "%") };
        format!(
            "  {label:<34} {:>7} / {:>7} / {:>7} {unit}\n",
            figure(k * m),
            figure(k * t),
            figure(k * w)
        )
    };
    for (label, field, metres) in [
        (
            "RMS error, prior",
            (|r: &RouteMetrics| r.route_rms_error_prior_m) as fn(&RouteMetrics) -> f64,
            true,
        ),
        (
            "RMS error, after initial",
            |r| r.route_rms_error_initial_m,
            true,
        ),
        ("RMS error, final", |r| r.route_rms_error_m, true),
        (
            "RMS error at inspected, initial",
            |r| r.route_rms_error_inspected_initial_m,
            true,
        ),
        (
            "RMS error at inspected, final",
            |r| r.route_rms_error_inspected_m,
            true,
        ),
        (
            "RMS at initially inspected, final",
            |r| r.route_rms_error_inspected_kept_m,
            true,
        ),
        (
            "envelope containment, initial",
            |r| r.envelope_containment_initial,
            false,
        ),
        (
            "envelope containment, final",
            |r| r.envelope_containment,
            false,
        ),
        (
            "displaced inspection, initial",
            |r| r.displaced_inspection_initial,
            false,
        ),
        (
            "displaced inspection, combined",
            |r| r.displaced_inspection,
            false,
        ),
    ] {
        out.push_str(&row(label, field, metres));
    }
    let [m, t, w] = tails(s.per_run.iter().map(|(_, i)| *i), false);
    let _ = writeln!(
        out,
        "  {:<34} {:>7} / {:>7} / {:>7} %",
        "inspection, combined",
        figure(100.0 * m),
        figure(100.0 * t),
        figure(100.0 * w)
    );
    out
}

/// A figure with two decimals, `-` where it could not be measured.
fn figure(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else {
        "-".into()
    }
}

/// The per-tile rates the scenario's per-image figures translate to.
pub fn rates(setup: &Setup) -> String {
    let mut out = String::from("Detector, per tile (per image it gives back):\n");
    for ((sub, (fp, fn_)), fpi) in setup
        .scenario
        .substrate
        .iter()
        .zip(&setup.rates.substrate)
        .zip(&setup.rates.fp_per_image)
    {
        let _ = writeln!(
            out,
            "  {:<12} false positive {:.3} % per tile ({:.2} % per image), false negative {:.1} % per tile",
            sub.name,
            100.0 * fp,
            100.0 * fpi,
            100.0 * fn_
        );
    }
    let _ = writeln!(
        out,
        "  cable recall per image (random line through the footprint): {:.1} %",
        100.0 * setup.rates.recall_per_image
    );
    out
}

/// The JSON summary (keys in alphabetical order).
///
/// # Errors
/// If serde_json cannot represent the summary.
pub fn json(s: &Summary) -> serde_json::Result<serde_json::Value> {
    serde_json::to_value(s)
}

/// A metric of one run.
type MetricOf = fn(&Metrics) -> f64;

/// One row of a rules table: what flew (rules and detector) and what the runs gave.
#[derive(Clone, Debug)]
pub struct RulesRow {
    /// The row's label.
    pub label: String,
    /// The runs' summary.
    pub summary: Summary,
}

/// The scenario's detector assumption, for a row label: the per-image recall it was
/// derived from, or the per-tile rate it gives.
pub fn detector_label(scenario: &Scenario) -> String {
    let d = &scenario.detector;
    match (d.cable_recall_per_image, d.cable_fn_per_tile) {
        (_, Some(fn_tile)) => format!("per-tile FN {:.0} %", 100.0 * fn_tile),
        (Some(recall), None) => format!("recall {:.1} %/image", 100.0 * recall),
        (None, None) => "detector".into(),
    }
}

/// Mean ± sd, the 10th percentile and the worst run of one metric (fractions), in percent.
fn stat_cells(s: &Summary, field: fn(&Metrics) -> f64) -> [String; 2] {
    let values = || s.per_run_metrics.iter().map(field);
    let stat = Stat::of_fractions(values());
    let [_, p10, worst] = tails(values(), false);
    let tail = if p10.is_finite() {
        format!("{:.1} / {:.1}", 100.0 * p10, 100.0 * worst)
    } else {
        "-".into()
    };
    [stat.cell(s.runs), tail]
}

/// A table of rule sets on the same seeds: initial, follow-up and combined inspection, then
/// distance and survey efficiency; combined inspection and survey efficiency with their
/// 10th percentile and worst run. With `paper`, the paper's dives and lawnmower come first
/// (from the paper), and `lawnmower` closes the table.
pub fn rules_table(rows: &[RulesRow], paper: bool, lawnmower: Option<&Summary>) -> String {
    let header: [[&str; 8]; 2] = [
        [
            "Rules (detector)",
            "Inspection efficiency (%)",
            "",
            "",
            "",
            "Distance",
            "Survey",
            "",
        ],
        [
            "",
            "Initial",
            "Follow-up",
            "Combined",
            "p10 / worst",
            "efficiency (%)",
            "efficiency (%)",
            "p10 / worst",
        ],
    ];
    let mut b = Builder::default();
    for row in header {
        b.push_record(row);
    }
    let mut rules: Vec<usize> = vec![header.len()];
    if paper {
        for [label, initial, follow, combined, distance, survey] in PAPER {
            b.push_record([label, initial, follow, combined, "-", distance, survey, "-"]);
        }
        rules.push(header.len() + PAPER.len());
    }
    for row in rows {
        let s = &row.summary;
        let [initial, _] = stat_cells(s, |m| m.inspection_initial);
        let [follow, _] = stat_cells(s, |m| m.inspection_followup);
        let [combined, combined_tail] = stat_cells(s, |m| m.inspection_combined);
        let [distance, _] = stat_cells(s, |m| m.distance_efficiency);
        let [survey, survey_tail] = stat_cells(s, |m| m.survey_efficiency);
        b.push_record([
            row.label.clone(),
            initial,
            follow,
            combined,
            combined_tail,
            distance,
            survey,
            survey_tail,
        ]);
    }
    if let Some(s) = lawnmower {
        rules.push(header.len() + if paper { PAPER.len() } else { 0 } + rows.len());
        let [inspection, _] = stat_cells(s, |m| m.lawnmower_inspection);
        let [distance, _] = stat_cells(s, |m| m.lawnmower_distance_efficiency);
        let [survey, survey_tail] = stat_cells(s, |m| m.lawnmower_survey_efficiency);
        b.push_record([
            "Simulated lawnmower".into(),
            inspection,
            "-".into(),
            "-".into(),
            "-".into(),
            distance,
            survey,
            survey_tail,
        ]);
    }
    let rule = HorizontalLine::full('-', '+', '+', '+');
    let mut table = b.build();
    // At most three rules; a missing one repeats the first.
    let at = |k: usize| rules.get(k).or(rules.first()).copied().unwrap_or(0);
    let lines = [(at(0), rule), (at(1), rule), (at(2), rule)];
    table
        .with(Style::ascii().remove_horizontal().horizontals(lines))
        .with(Alignment::center())
        .modify((0, 1), Span::column(4))
        .modify((0, 6), Span::column(2));
    table.to_string()
}

/// The JSON of rows of a rules table: an array of objects, each the row's summary (the
/// `--json` keys) with `configuration` (its label), `improvements` (the names in force)
/// and the 10th percentile and worst run of every inspection and efficiency metric as
/// `<name>_p10` and `<name>_worst`.
///
/// # Errors
/// If serde_json cannot represent a summary.
pub fn rules_json(rows: &[(RulesRow, Vec<&'static str>)]) -> serde_json::Result<serde_json::Value> {
    let mut out = Vec::new();
    for (row, improvements) in rows {
        let mut value = serde_json::to_value(&row.summary)?;
        if let Some(map) = value.as_object_mut() {
            map.insert("configuration".into(), row.label.clone().into());
            map.insert("improvements".into(), improvements.clone().into());
            let fields: [(&str, MetricOf); 5] = [
                ("inspection_initial", |m| m.inspection_initial),
                ("inspection_followup", |m| m.inspection_followup),
                ("inspection_combined", |m| m.inspection_combined),
                ("distance_efficiency", |m| m.distance_efficiency),
                ("survey_efficiency", |m| m.survey_efficiency),
            ];
            for (name, field) in fields {
                let [_, p10, worst] = tails(row.summary.per_run_metrics.iter().map(field), false);
                let percent = |v: f64| if v.is_finite() { Some(100.0 * v) } else { None };
                map.insert(format!("{name}_p10"), percent(p10).into());
                map.insert(format!("{name}_worst"), percent(worst).into());
            }
        }
        out.push(value);
    }
    Ok(serde_json::Value::Array(out))
}

/// The index of the run whose combined inspection (initial inspection without a
/// follow-up) is the median, the lower of the two middle ones for an even count.
pub fn median_run(s: &Summary) -> Option<usize> {
    let value = |m: &Metrics| {
        if m.inspection_combined.is_finite() {
            m.inspection_combined
        } else {
            m.inspection_initial
        }
    };
    let mut order: Vec<usize> = (0..s.per_run_metrics.len()).collect();
    order.sort_by(|&a, &b| {
        let (x, y) = (value(&s.per_run_metrics[a]), value(&s.per_run_metrics[b]));
        x.total_cmp(&y).then(a.cmp(&b))
    });
    order.get(order.len().saturating_sub(1) / 2).copied()
}
