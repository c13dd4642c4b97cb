//! Hand-written SVG plots in the cable frame, like the paper's dive figures: the seabed
//! (substrate regions shaded, linear features such as ropes and ridges as thick brown-toned
//! lines), the true cable (buried part dashed red), the prior (blue dotted) with its
//! `sigma_max` band, the updated route (green dashed) with its envelope band, the vehicle's
//! true path, observations (violet; larger where they re-solved the route) and the
//! inspection points, with a legend that wraps onto as many rows as it needs.
//!
//! `x_c` runs left to right in the survey frame; `y_c` (positive to the right of `x_c`,
//! NED) is drawn upwards. The aspect ratio is 1:1 when that gives a plot between 300 and
//! 800 pixels tall; otherwise (a long cable, a very wide search) `y_c` is scaled to a
//! 600-pixel plot and its axis label says "stretched".
//!
//! The SVG is written by hand rather than through a plotting crate: the output depends on
//! no system fonts (text is left to the viewer) and is byte-for-byte deterministic, so
//! plots of two runs can be compared with `diff`. Each layer is one function below; [`plot`]
//! lists them in drawing order.

use std::fmt::Write as _;

use cable_frame::CablePoint;

use crate::run::{Setup, SurveyOutcome, Trial};
use crate::world::Region;

/// Which surveys a plot shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// Tracker initial and follow-up.
    Tracker,
    /// Lawnmower.
    Lawnmower,
}

const W: f64 = 1400.0;
const MARGIN: f64 = 60.0;
const MAX_POINTS: usize = 4000;
/// Height of the band under the plot holding the axis label and the legend's first row.
const FOOTER: f64 = 60.0;
/// Height of each further legend row.
const LEGEND_ROW: f64 = 18.0;

/// Fills of the substrate regions (the background substrate is not drawn).
const SUBSTRATE_FILLS: [&str; 4] = ["#b9770e", "#6e2c00", "#7d3c98", "#1e8449"];
/// Strokes of the linear features.
const FEATURE_STROKES: [&str; 4] = ["#a0522d", "#7e5109", "#566573", "#943126"];

/// Cable-frame metres to pixels.
struct Scale {
    x0: f64,
    y0: f64,
    sx: f64,
    sy: f64,
    h: f64,
}

impl Scale {
    fn px(&self, p: &CablePoint) -> (f64, f64) {
        (
            MARGIN + (p.along_m - self.x0) * self.sx,
            self.h - MARGIN - (p.normal_m - self.y0) * self.sy,
        )
    }
}

/// The plotted window in the cable frame, metres.
#[derive(Clone, Copy)]
struct Extent {
    x0: f64,
    x1: f64,
    y_lo: f64,
    y_hi: f64,
}

/// How a legend entry shows its layer: a filled box, or a line of the given width, with
/// SVG attributes.
enum Swatch {
    Fill(String),
    Stroke(String, f64),
}

/// The SVG body under construction and the legend entries its layers added.
struct Canvas {
    scale: Scale,
    body: String,
    legend: Vec<(String, Swatch)>,
}

impl Canvas {
    fn key(&mut self, label: impl Into<String>, swatch: Swatch) {
        self.legend.push((label.into(), swatch));
    }

    fn polyline(&mut self, pts: &[CablePoint], style: &str) {
        if pts.len() < 2 {
            return;
        }
        let mut d = String::new();
        for p in decimate(pts) {
            let (x, y) = self.scale.px(&p);
            let _ = write!(d, "{x:.1},{y:.1} ");
        }
        let _ = writeln!(self.body, r#"<polyline fill="none" points="{d}" {style}/>"#);
    }

    /// The area between `lower` and `upper` (both ordered by `x_c`).
    fn band(&mut self, lower: &[CablePoint], upper: &[CablePoint], fill: &str) {
        if lower.len() < 2 {
            return;
        }
        let mut d = String::new();
        for p in decimate(lower).iter().chain(decimate(upper).iter().rev()) {
            let (x, y) = self.scale.px(p);
            let _ = write!(d, "{x:.1},{y:.1} ");
        }
        let _ = writeln!(
            self.body,
            r#"<polygon points="{d}" fill="{fill}" stroke="none"/>"#
        );
    }

    /// A closed polygon with free styling.
    fn polygon(&mut self, pts: &[CablePoint], style: &str) {
        if pts.len() < 3 {
            return;
        }
        let mut d = String::new();
        for p in pts {
            let (x, y) = self.scale.px(p);
            let _ = write!(d, "{x:.1},{y:.1} ");
        }
        let _ = writeln!(self.body, r#"<polygon points="{d}" {style}/>"#);
    }

    fn circle(&mut self, p: &CablePoint, r: f64, style: &str) {
        let (x, y) = self.scale.px(p);
        let _ = writeln!(
            self.body,
            r#"<circle cx="{x:.1}" cy="{y:.1}" r="{r}" {style}/>"#
        );
    }
}

fn decimate<T: Copy>(v: &[T]) -> Vec<T> {
    let step = v.len().div_ceil(MAX_POINTS).max(1);
    let mut out: Vec<T> = v.iter().step_by(step).copied().collect();
    if let Some(last) = v.last()
        && v.len() % step != 1
    {
        out.push(*last);
    }
    out
}

/// `text` with the characters XML reserves escaped (scenario names are free text).
fn escaped(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// One survey drawn on a plot: legend name, outcome, path colour.
type Shown<'a> = (&'static str, &'a SurveyOutcome, &'static str);

fn shown(trial: &Trial, which: Which) -> Vec<Shown<'_>> {
    match which {
        Which::Tracker => [
            ("initial survey path", &trial.initial, "#e67e22"),
            ("follow-up survey path", &trial.follow_up, "#8e44ad"),
        ]
        .into_iter()
        .filter_map(|(n, s, c)| s.as_ref().map(|s| (n, s, c)))
        .collect(),
        Which::Lawnmower => trial
            .lawnmower
            .iter()
            .map(|s| ("lawnmower path", s, "#7f8c8d"))
            .collect(),
    }
}

/// The window: the survey interval (plus 5 m) along, the prior's `± sigma_max` band and the
/// paths (plus 2 m) across.
fn extent(setup: &Setup, prior: &[CablePoint], paths: &[Vec<CablePoint>]) -> Extent {
    let sigma_max = setup.scenario.tracker.sigma_max_m;
    let normals = || {
        prior
            .iter()
            .chain(paths.iter().flatten())
            .map(|p| p.normal_m)
    };
    let prior_lo = prior
        .iter()
        .map(|p| p.normal_m)
        .fold(f64::INFINITY, f64::min)
        - sigma_max;
    let prior_hi = prior
        .iter()
        .map(|p| p.normal_m)
        .fold(f64::NEG_INFINITY, f64::max)
        + sigma_max;
    Extent {
        x0: setup.interval.start_m() - 5.0,
        x1: setup.interval.end_m() + 5.0,
        y_lo: normals().fold(prior_lo, f64::min) - 2.0,
        y_hi: normals().fold(prior_hi, f64::max) + 2.0,
    }
}

/// The pixel scale and the height of the plot area (without the legend rows below it), and
/// whether `y_c` is stretched.
fn layout(e: &Extent) -> (Scale, bool) {
    let sx = (W - 2.0 * MARGIN) / (e.x1 - e.x0).max(1e-6);
    let natural_h = (e.y_hi - e.y_lo) * sx + 2.0 * MARGIN + FOOTER;
    // At 1:1 a long cable's band would be a pixel high and a wide search area too tall:
    // outside these heights `y_c` gets its own scale.
    let (h, sy, stretched) = if (300.0..=800.0).contains(&natural_h) {
        (natural_h, sx, false)
    } else {
        (
            600.0,
            (600.0 - 2.0 * MARGIN - FOOTER) / (e.y_hi - e.y_lo),
            true,
        )
    };
    let scale = Scale {
        x0: e.x0,
        y0: e.y_lo,
        sx,
        sy,
        h: h - FOOTER,
    };
    (scale, stretched)
}

/// The prior's `± sigma_max` band.
fn prior_band(c: &mut Canvas, setup: &Setup, prior: &[CablePoint]) {
    let sigma_max = setup.scenario.tracker.sigma_max_m;
    let offset = |d: f64| -> Vec<CablePoint> {
        prior
            .iter()
            .map(|p| CablePoint::new(p.along_m, p.normal_m + d))
            .collect()
    };
    c.band(&offset(-sigma_max), &offset(sigma_max), "#d6eaf8");
    c.key(
        "prior ± sigma_max",
        Swatch::Fill(r##"fill="#d6eaf8""##.into()),
    );
}

const ENVELOPE_FILLS: [&str; 2] = ["#abebc6", "#a3e4d7"];
const ROUTE_STROKES: [&str; 2] = ["#27ae60", "#117a65"];

fn survey_label(name: &str) -> &str {
    name.trim_end_matches(" path")
}

/// The envelope (`estimate ± sigma`) of each survey's final route estimate.
fn envelopes(c: &mut Canvas, surveys: &[Shown<'_>]) {
    for (k, (name, sv, _)) in surveys.iter().enumerate() {
        let Some(route) = &sv.route else { continue };
        let offset = |sign: f64| -> Vec<CablePoint> {
            route
                .iter()
                .map(|n| CablePoint::new(n.along_m, n.estimate_m + sign * n.sigma_m))
                .collect()
        };
        let fill = ENVELOPE_FILLS.get(k).copied().unwrap_or("#abebc6");
        c.band(
            &offset(-1.0),
            &offset(1.0),
            &format!("{fill}\" fill-opacity=\"0.6"),
        );
        c.key(
            format!("envelope after {}", survey_label(name)),
            Swatch::Fill(format!(r#"fill="{fill}""#)),
        );
    }
}

/// The scenario's substrate regions other than the background, clipped to the plot, each
/// translucent with an outline so the bands under it stay readable.
fn substrates(c: &mut Canvas, setup: &Setup, e: &Extent) {
    let f = &setup.frame;
    let site = &setup.world.site;
    // The window's corners in site coordinates bound what an unbounded band can show.
    let corners = [
        (e.x0, e.y_lo),
        (e.x1, e.y_lo),
        (e.x1, e.y_hi),
        (e.x0, e.y_hi),
    ]
    .map(|(x, y)| site.to_site(&f.cable_to_world(&CablePoint::new(x, y))));
    let lo = |i: fn(&(f64, f64)) -> f64| corners.iter().map(i).fold(f64::INFINITY, f64::min);
    let hi = |i: fn(&(f64, f64)) -> f64| corners.iter().map(i).fold(f64::NEG_INFINITY, f64::max);
    let (a_lo, a_hi, c_lo, c_hi) = (lo(|p| p.0), hi(|p| p.0), lo(|p| p.1), hi(|p| p.1));
    let to_cable = |(along, across): (f64, f64)| f.world_to_cable(&site.to_world(along, across));
    // Regions sharing a name share a colour and a legend entry.
    let mut names: Vec<&str> = Vec::new();
    for sub in &setup.world.substrates {
        let outline: Vec<CablePoint> = match &sub.region {
            Region::Everywhere => {
                c.key(
                    format!("{} (elsewhere)", sub.name),
                    Swatch::Fill(r##"fill="white" stroke="#999""##.into()),
                );
                continue;
            }
            Region::Band { along, across } => {
                let (a0, a1) = (along[0].max(a_lo), along[1].min(a_hi));
                let (c0, c1) = (across[0].max(c_lo), across[1].min(c_hi));
                if a0 >= a1 || c0 >= c1 {
                    continue;
                }
                [(a0, c0), (a1, c0), (a1, c1), (a0, c1)]
                    .map(to_cable)
                    .to_vec()
            }
            Region::Polygon(p) => p.iter().map(|v| to_cable((v[0], v[1]))).collect(),
        };
        let seen = names.iter().position(|n| *n == sub.name);
        let k = seen.unwrap_or(names.len());
        let colour = SUBSTRATE_FILLS
            .get(k % SUBSTRATE_FILLS.len())
            .copied()
            .unwrap_or("#b9770e");
        c.polygon(
            &outline,
            &format!(
                r#"fill="{colour}" fill-opacity="0.18" stroke="{colour}" stroke-width="1" stroke-dasharray="5,3""#
            ),
        );
        if seen.is_some() {
            continue;
        }
        names.push(&sub.name);
        c.key(
            sub.name.clone(),
            Swatch::Fill(format!(
                r#"fill="{colour}" fill-opacity="0.18" stroke="{colour}" stroke-dasharray="5,3""#
            )),
        );
    }
}

/// The prior route.
fn prior_line(c: &mut Canvas, prior: &[CablePoint]) {
    c.polyline(
        prior,
        r##"stroke="#2e86c1" stroke-width="1.5" stroke-dasharray="2,3""##,
    );
    c.key(
        "prior route",
        Swatch::Stroke(r##"stroke="#2e86c1" stroke-dasharray="2,3""##.into(), 2.0),
    );
}

/// Each survey's final route estimate.
fn routes(c: &mut Canvas, surveys: &[Shown<'_>]) {
    for (k, (name, sv, _)) in surveys.iter().enumerate() {
        let Some(route) = &sv.route else { continue };
        let est: Vec<CablePoint> = route
            .iter()
            .map(|n| CablePoint::new(n.along_m, n.estimate_m))
            .collect();
        let stroke = ROUTE_STROKES.get(k).copied().unwrap_or("#27ae60");
        c.polyline(
            &est,
            &format!(r#"stroke="{stroke}" stroke-width="1.5" stroke-dasharray="4,3""#),
        );
        c.key(
            format!("route after {}", survey_label(name)),
            Swatch::Stroke(format!(r#"stroke="{stroke}" stroke-dasharray="4,3""#), 2.0),
        );
    }
}

/// The linear seabed features (ropes, striations, ridges) that the classifier can mistake
/// for cable, one colour each.
fn features(c: &mut Canvas, setup: &Setup) {
    let f = &setup.frame;
    for (k, feature) in setup.world.features.iter().enumerate() {
        let colour = FEATURE_STROKES
            .get(k % FEATURE_STROKES.len())
            .copied()
            .unwrap_or("#a0522d");
        let style = format!(
            r#"stroke="{colour}" stroke-width="4" stroke-opacity="0.75" stroke-linecap="round""#
        );
        for seg in &feature.segments {
            c.polyline(
                &[f.world_to_cable(&seg.a), f.world_to_cable(&seg.b)],
                &style,
            );
        }
        c.key(
            feature.name.clone(),
            Swatch::Stroke(format!(r#"stroke="{colour}" stroke-opacity="0.75""#), 4.0),
        );
    }
}

/// The true cable: visible runs solid black, buried runs dashed red.
fn cable(c: &mut Canvas, setup: &Setup) {
    let f = &setup.frame;
    let cable = &setup.world.cable;
    let mut run: Vec<CablePoint> = Vec::new();
    let mut run_vis = true;
    let flush = |c: &mut Canvas, run: &[CablePoint], vis: bool| {
        let style = if vis {
            r##"stroke="black" stroke-width="2""##
        } else {
            r##"stroke="#c0392b" stroke-width="2" stroke-dasharray="6,4""##
        };
        c.polyline(run, style);
    };
    for i in 0..cable.vertices.len().saturating_sub(1) {
        if let Some((seg, vis)) = cable.segment(i) {
            if vis != run_vis && !run.is_empty() {
                flush(c, &run, run_vis);
                run.clear();
            }
            if run.is_empty() {
                run.push(f.world_to_cable(&seg.a));
            }
            run.push(f.world_to_cable(&seg.b));
            run_vis = vis;
        }
    }
    flush(c, &run, run_vis);
    c.key(
        "true cable",
        Swatch::Stroke(r#"stroke="black""#.into(), 2.0),
    );
    c.key(
        "buried",
        Swatch::Stroke(r##"stroke="#c0392b" stroke-dasharray="6,4""##.into(), 2.0),
    );
}

/// The vehicle's true paths.
fn paths(c: &mut Canvas, surveys: &[Shown<'_>], paths: &[Vec<CablePoint>]) {
    for (p, (name, _, colour)) in paths.iter().zip(surveys) {
        c.polyline(p, &format!(r#"stroke="{colour}" stroke-width="1""#));
        c.key(*name, Swatch::Stroke(format!(r#"stroke="{colour}""#), 2.0));
    }
}

/// The observations, larger where they re-solved the route (no legend entry without any:
/// the lawnmower makes none).
fn observations(c: &mut Canvas, setup: &Setup, surveys: &[Shown<'_>]) {
    for (_, sv, _) in surveys {
        for o in &sv.observations {
            let r = if o.route_updated { 4.5 } else { 2.5 };
            c.circle(
                &setup.frame.world_to_cable(&o.position),
                r,
                r##"fill="#9b59b6" fill-opacity="0.8""##,
            );
        }
    }
    if surveys.iter().all(|(_, sv, _)| sv.observations.is_empty()) {
        return;
    }
    c.key(
        "observations (large: route re-solved)",
        Swatch::Fill(r##"fill="#9b59b6""##.into()),
    );
}

/// The inspection points: inspected in any shown survey green, missed grey, buried red.
fn inspection_points(c: &mut Canvas, setup: &Setup, surveys: &[Shown<'_>]) {
    let mut inspected = vec![false; setup.coverage.iter().count()];
    for (_, sv, _) in surveys {
        for (a, (_, _, i)) in inspected.iter_mut().zip(sv.coverage.iter()) {
            *a |= i;
        }
    }
    for ((p, vis, _), ins) in setup.coverage.iter().zip(&inspected) {
        let fill = match (vis, ins) {
            (false, _) => "#c0392b",
            (true, true) => "#2ecc71",
            (true, false) => "#bdc3c7",
        };
        c.circle(
            &setup.frame.world_to_cable(p),
            2.0,
            &format!(r##"fill="{fill}" stroke="#333" stroke-width="0.3""##),
        );
    }
    c.key(
        "cable points: inspected / missed / buried",
        Swatch::Fill(r##"fill="#2ecc71""##.into()),
    );
}

/// A tick spacing of 1, 2 or 5 times a power of ten giving about 8 ticks over `span`.
fn tick_step(span: f64) -> f64 {
    let raw = span / 8.0;
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|v| *v >= raw)
        .unwrap_or(raw)
}

/// The ticks of `[lo, hi]` at multiples of `tick_step`.
fn ticks(lo: f64, hi: f64) -> impl Iterator<Item = f64> {
    let step = tick_step(hi - lo);
    let first = (lo / step).ceil() * step;
    std::iter::successors(Some(first), move |t| Some(t + step)).take_while(move |t| *t <= hi)
}

/// Axes with ticks and labels.
fn axes(c: &mut Canvas, e: &Extent, stretched: bool) {
    let s = &c.scale;
    let out = &mut c.body;
    let base = s.h - MARGIN;
    let _ = writeln!(
        out,
        r#"<line x1="{MARGIN}" y1="{base:.1}" x2="{:.1}" y2="{base:.1}" stroke="black"/>"#,
        W - MARGIN
    );
    let _ = writeln!(
        out,
        r#"<line x1="{MARGIN}" y1="{MARGIN}" x2="{MARGIN}" y2="{base:.1}" stroke="black"/>"#
    );
    for t in ticks(e.x0, e.x1) {
        let (x, _) = s.px(&CablePoint::new(t, e.y_lo));
        let _ = writeln!(
            out,
            r#"<line x1="{x:.1}" y1="{base:.1}" x2="{x:.1}" y2="{:.1}" stroke="black"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{t}</text>"#,
            base + 5.0,
            base + 18.0
        );
    }
    for t in ticks(e.y_lo, e.y_hi) {
        let (_, y) = s.px(&CablePoint::new(e.x0, t));
        let _ = writeln!(
            out,
            r#"<line x1="{:.1}" y1="{y:.1}" x2="{MARGIN}" y2="{y:.1}" stroke="black"/><text x="{:.1}" y="{:.1}" text-anchor="end">{t}</text>"#,
            MARGIN - 5.0,
            MARGIN - 8.0,
            y + 4.0
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">x_c (m)</text>"#,
        0.5 * W,
        base + 34.0
    );
    let _ = writeln!(
        out,
        r#"<text x="14" y="{:.1}" transform="rotate(-90 14 {:.1})" text-anchor="middle">y_c (m){}</text>"#,
        0.5 * base,
        0.5 * base,
        if stretched { " (stretched)" } else { "" }
    );
}

/// The legend below the plot, wrapped onto rows; returns how many rows it took.
fn legend(c: &mut Canvas) -> usize {
    let first_row = c.scale.h + FOOTER - 25.0;
    let mut lx = MARGIN;
    let mut row = 0;
    for (label, swatch) in &c.legend {
        let width = 24.0 + 5.6 * label.chars().count() as f64;
        if lx > MARGIN && lx + width > W - MARGIN {
            lx = MARGIN;
            row += 1;
        }
        let ly = first_row + LEGEND_ROW * row as f64;
        let _ = match swatch {
            Swatch::Fill(style) => writeln!(
                c.body,
                r#"<rect x="{lx:.1}" y="{:.1}" width="14" height="10" {style}/>"#,
                ly - 9.0
            ),
            Swatch::Stroke(style, width) => writeln!(
                c.body,
                r#"<line x1="{lx:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" {style} stroke-width="{width}"/>"#,
                ly - 4.0,
                lx + 14.0,
                ly - 4.0
            ),
        };
        let _ = writeln!(
            c.body,
            r#"<text x="{:.1}" y="{ly:.1}" font-size="10">{}</text>"#,
            lx + 18.0,
            escaped(label)
        );
        lx += width;
    }
    row + 1
}

/// The plot of one trial.
pub fn plot(setup: &Setup, trial: &Trial, which: Which) -> String {
    let f = &setup.frame;
    let prior: Vec<CablePoint> = setup
        .world
        .prior
        .iter()
        .map(|p| f.world_to_cable(p))
        .collect();
    let surveys = shown(trial, which);
    let survey_paths: Vec<Vec<CablePoint>> = surveys
        .iter()
        .map(|(_, s, _)| {
            s.trajectory
                .iter()
                .map(|r| f.world_to_cable(&r.truth))
                .collect()
        })
        .collect();
    let e = extent(setup, &prior, &survey_paths);
    let (scale, stretched) = layout(&e);
    let mut c = Canvas {
        scale,
        body: String::new(),
        legend: Vec::new(),
    };
    // The bands and the seabed may reach outside the window: they are clipped to the plot
    // area.
    let (left, top) = c.scale.px(&CablePoint::new(e.x0, e.y_hi));
    let (right, bottom) = c.scale.px(&CablePoint::new(e.x1, e.y_lo));
    let _ = writeln!(
        c.body,
        r#"<defs><clipPath id="plot-area"><rect x="{left:.1}" y="{top:.1}" width="{:.1}" height="{:.1}"/></clipPath></defs>"#,
        right - left,
        bottom - top
    );
    c.body.push_str("<g clip-path=\"url(#plot-area)\">\n");
    prior_band(&mut c, setup, &prior);
    envelopes(&mut c, &surveys);
    substrates(&mut c, setup, &e);
    c.body.push_str("</g>\n");
    prior_line(&mut c, &prior);
    routes(&mut c, &surveys);
    c.body.push_str("<g clip-path=\"url(#plot-area)\">\n");
    features(&mut c, setup);
    c.body.push_str("</g>\n");
    cable(&mut c, setup);
    paths(&mut c, &surveys, &survey_paths);
    observations(&mut c, setup, &surveys);
    inspection_points(&mut c, setup, &surveys);
    axes(&mut c, &e, stretched);
    let title = match which {
        Which::Tracker => "tracker",
        Which::Lawnmower => "lawnmower",
    };
    let _ = writeln!(
        c.body,
        r#"<text x="{MARGIN}" y="20" font-size="15">{} — {title}, seed {}</text>"#,
        escaped(&setup.scenario.name),
        trial.seed
    );
    let rows = legend(&mut c);
    let h = c.scale.h + FOOTER + LEGEND_ROW * (rows - 1) as f64;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{h:.0}" viewBox="0 0 {W} {h:.0}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    out.push_str(&c.body);
    out.push_str("</svg>\n");
    out
}
