//! Aggregation over seeds and the printed results table (laid out like the paper's
//! efficiency table, with the paper's figures beside ours) and the JSON summary.

use std::fmt::Write as _;

use crate::run::{Metrics, Setup, Trial};

/// The metrics in a fixed order, with their JSON names.
const FIELDS: [&str; 10] = [
    "inspection_initial",
    "inspection_followup",
    "inspection_combined",
    "distance_efficiency",
    "survey_efficiency",
    "distance_efficiency_initial",
    "survey_efficiency_initial",
    "lawnmower_inspection",
    "lawnmower_distance_efficiency",
    "lawnmower_survey_efficiency",
];

fn values(m: &Metrics) -> [f64; 10] {
    [
        m.inspection_initial,
        m.inspection_followup,
        m.inspection_combined,
        m.distance_efficiency,
        m.survey_efficiency,
        m.distance_efficiency_initial,
        m.survey_efficiency_initial,
        m.lawnmower_inspection,
        m.lawnmower_distance_efficiency,
        m.lawnmower_survey_efficiency,
    ]
}

/// Mean and sample standard deviation of each metric over the runs, in percent (NaN
/// entries, i.e. surveys that did not run, are skipped).
#[derive(Clone, Debug)]
pub struct Summary {
    /// Number of runs.
    pub runs: usize,
    /// First seed.
    pub seed: u64,
    /// Mean per field, percent.
    pub mean: [f64; 10],
    /// Standard deviation per field, percent.
    pub sd: [f64; 10],
    /// Surveys stopped by the time limit.
    pub timed_out: usize,
    /// Surveys stopped by a pilot error, with the first message.
    pub errors: (usize, Option<String>),
    /// Mean per-run wall time, s.
    pub wall_s: f64,
    /// Observations per tracker survey (mean) and the share whose image truly held cable.
    pub observations: (f64, f64),
    /// Classifier results per tracker survey (mean) and the share with cable truly in view.
    pub frames: (f64, f64),
}

/// Aggregates the trials.
pub fn summarise(setup: &Setup, trials: &[Trial], seed: u64) -> Summary {
    let all: Vec<[f64; 10]> = trials.iter().map(|t| values(&t.metrics(setup))).collect();
    let mut mean = [f64::NAN; 10];
    let mut sd = [f64::NAN; 10];
    for k in 0..10 {
        let xs: Vec<f64> = all
            .iter()
            .filter_map(|v| v.get(k).copied())
            .filter(|x| x.is_finite())
            .map(|x| 100.0 * x)
            .collect();
        if xs.is_empty() {
            continue;
        }
        let n = xs.len() as f64;
        let m = xs.iter().sum::<f64>() / n;
        let var = if xs.len() > 1 {
            xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        if let (Some(a), Some(b)) = (mean.get_mut(k), sd.get_mut(k)) {
            *a = m;
            *b = var.sqrt();
        }
    }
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
    Summary {
        runs: trials.len(),
        seed,
        mean,
        sd,
        timed_out: surveys().filter(|s| s.timed_out).count(),
        errors: (errors.len(), errors.first().map(|s| (*s).clone())),
        wall_s: trials.iter().map(|t| t.wall_s).sum::<f64>() / trials.len().max(1) as f64,
        observations: (obs as f64 / ns, obs_true as f64 / obs.max(1) as f64),
        frames: (
            frames as f64 / ns,
            frames_cable as f64 / frames.max(1) as f64,
        ),
    }
}

fn cell(mean: f64, sd: f64, runs: usize) -> String {
    if !mean.is_finite() {
        "-".into()
    } else if runs > 1 {
        format!("{mean:.1} ± {sd:.1}")
    } else {
        format!("{mean:.2}")
    }
}

/// The paper's rows: (label, initial, follow-up, combined, distance, survey).
const PAPER: [(&str, &str, &str, &str, &str, &str); 4] = [
    (
        "Paper dive 1 (L_wp 12 m)",
        "21.59",
        "36.36",
        "52.27",
        "26.62",
        "13.91",
    ),
    (
        "Paper dive 2 (L_wp 12 m)",
        "29.55",
        "46.59",
        "57.95",
        "21.18",
        "12.27",
    ),
    (
        "Paper dive 3 (L_wp 6 m)",
        "10.23",
        "54.55",
        "59.09",
        "34.94",
        "20.65",
    ),
    ("Paper lawnmower", "100", "-", "-", "8", "8"),
];

/// The results table.
pub fn table(setup: &Setup, s: &Summary) -> String {
    let g = |k: usize| cell(s.mean[k], s.sd[k], s.runs);
    let sc = &setup.scenario;
    let mut rows: Vec<[String; 6]> = PAPER
        .iter()
        .map(|r| [r.0, r.1, r.2, r.3, r.4, r.5].map(String::from))
        .collect();
    rows.push([
        format!("Simulated tracker (L_wp {} m)", sc.tracker.look_ahead_m),
        g(0),
        g(1),
        g(2),
        g(3),
        g(4),
    ]);
    rows.push([
        "Simulated lawnmower".into(),
        g(7),
        "-".into(),
        "-".into(),
        g(8),
        g(9),
    ]);
    let heads = [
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
    let mut w = [0usize; 6];
    // The second header row sets the column widths; the first one's spanning cell is
    // fitted below.
    let first = heads[0].map(|c| c.chars().count());
    let widths_first = [first[0], 0, 0, 0, first[4], first[5]];
    for r in rows
        .iter()
        .map(|r| r.each_ref().map(|c| c.chars().count()))
        .chain([heads[1].map(|c| c.chars().count()), widths_first])
    {
        for (a, b) in w.iter_mut().zip(r) {
            *a = (*a).max(b);
        }
    }
    // The spanning header needs the three inspection columns together to be wide enough.
    let span = w[1] + w[2] + w[3] + 6;
    let need = "Inspection efficiency (%)".chars().count();
    if span < need {
        w[3] += need - span;
    }
    let line = |cells: [&str; 6]| -> String {
        let mut l = String::from("|");
        for (c, width) in cells.iter().zip(w) {
            let _ = write!(l, " {c:^width$} |");
        }
        l
    };
    let rule = {
        let mut l = String::from("+");
        for width in w {
            l.push_str(&"-".repeat(width + 2));
            l.push('+');
        }
        l
    };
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
    let _ = writeln!(out, "{rule}");
    let span_w = w[1] + w[2] + w[3] + 6;
    let _ = writeln!(
        out,
        "| {:^w0$} | {:^span_w$} | {:^w4$} | {:^w5$} |",
        heads[0][0],
        heads[0][1],
        heads[0][4],
        heads[0][5],
        w0 = w[0],
        w4 = w[4],
        w5 = w[5]
    );
    let _ = writeln!(out, "{}", line(heads[1]));
    let _ = writeln!(out, "{rule}");
    for (i, r) in rows.iter().enumerate() {
        if i == PAPER.len() {
            let _ = writeln!(out, "{rule}");
        }
        let _ = writeln!(out, "{}", line(r.each_ref().map(String::as_str)));
    }
    let _ = writeln!(out, "{rule}");
    let follow = sc.survey.follow_up;
    let _ = writeln!(
        out,
        "Tracker distance and survey efficiency are {}; initial survey alone: distance {} %, survey {} %.",
        if follow {
            "those of the combined surveys (cable length / total distance of both), as in the paper"
        } else {
            "those of the initial survey (no follow-up in this scenario)"
        },
        g(5),
        g(6)
    );
    let _ = writeln!(
        out,
        "Paper's earlier simulation (2 % FP, 25 % FN per tile): 90.3 ± 4.7 % coverage in one pass."
    );
    let _ = writeln!(
        out,
        "Tracker: {:.0} classifier results per survey, {:.0} % with visible cable truly in view; {:.1} observations per survey, {:.0} % of them from images truly showing cable.",
        s.frames.0,
        100.0 * s.frames.1,
        s.observations.0,
        100.0 * s.observations.1
    );
    if s.timed_out > 0 {
        let _ = writeln!(
            out,
            "WARNING: {} survey(s) stopped at the time limit.",
            s.timed_out
        );
    }
    if let (n, Some(m)) = &s.errors {
        let _ = writeln!(out, "WARNING: {n} survey(s) stopped by an error, e.g.: {m}");
    }
    let _ = writeln!(out, "Mean wall time per run: {:.2} s.", s.wall_s);
    out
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

/// The JSON summary: each headline metric's mean in percent, plus runs and seed.
pub fn json(setup: &Setup, s: &Summary) -> serde_json::Value {
    let mut map = serde_json::Map::new();
    for (k, name) in FIELDS.iter().enumerate() {
        let v = s.mean.get(k).copied().unwrap_or(f64::NAN);
        map.insert(
            (*name).into(),
            serde_json::json!(v.is_finite().then_some(v)),
        );
        let sd = s.sd.get(k).copied().unwrap_or(f64::NAN);
        map.insert(
            format!("{name}_sd"),
            serde_json::json!(sd.is_finite().then_some(sd)),
        );
    }
    map.insert("runs".into(), serde_json::json!(s.runs));
    map.insert("seed".into(), serde_json::json!(s.seed));
    map.insert("scenario".into(), serde_json::json!(setup.scenario.name));
    map.insert("timed_out".into(), serde_json::json!(s.timed_out));
    map.insert("wall_s_per_run".into(), serde_json::json!(s.wall_s));
    serde_json::Value::Object(map)
}
