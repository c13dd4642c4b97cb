//! Hand-written SVG plots in the cable frame, like the paper's dive figures: true cable
//! (buried part dashed red), prior (blue dotted) with its `sigma_max` band, the updated
//! route (green dotted) with its envelope band, the vehicle's true path, observations
//! (violet; larger where they re-solved the route) and the inspection points.
//!
//! `x_c` runs left to right in the survey frame; `y_c` (positive to the right of `x_c`,
//! NED) is drawn upwards. The aspect ratio is 1:1 when the plot stays reasonably tall,
//! otherwise (long cables) `y_c` is stretched and the axis labels say so.

use std::fmt::Write as _;

use cable_frame::CablePoint;

use crate::run::{Setup, SurveyOutcome, Trial};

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

fn polyline(out: &mut String, s: &Scale, pts: &[CablePoint], style: &str) {
    if pts.len() < 2 {
        return;
    }
    let mut d = String::new();
    for p in decimate(pts) {
        let (x, y) = s.px(&p);
        let _ = write!(d, "{x:.1},{y:.1} ");
    }
    let _ = writeln!(out, r#"<polyline fill="none" points="{d}" {style}/>"#);
}

fn band(out: &mut String, s: &Scale, lower: &[CablePoint], upper: &[CablePoint], fill: &str) {
    if lower.len() < 2 {
        return;
    }
    let mut d = String::new();
    for p in decimate(lower).iter().chain(decimate(upper).iter().rev()) {
        let (x, y) = s.px(p);
        let _ = write!(d, "{x:.1},{y:.1} ");
    }
    let _ = writeln!(
        out,
        r#"<polygon points="{d}" fill="{fill}" stroke="none"/>"#
    );
}

/// The plot of one trial.
pub fn plot(setup: &Setup, trial: &Trial, which: Which) -> String {
    let f = &setup.frame;
    let sigma_max = setup.scenario.tracker.sigma_max_m;
    let prior: Vec<CablePoint> = setup
        .world
        .prior
        .iter()
        .map(|p| f.world_to_cable(p))
        .collect();
    let surveys: Vec<(&str, &SurveyOutcome, &str)> = match which {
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
    };
    let paths: Vec<Vec<CablePoint>> = surveys
        .iter()
        .map(|(_, s, _)| {
            s.trajectory
                .iter()
                .map(|r| f.world_to_cable(&r.truth))
                .collect()
        })
        .collect();
    // Extents.
    let (x0, x1) = (setup.interval.start_m() - 5.0, setup.interval.end_m() + 5.0);
    let mut y_lo = prior
        .iter()
        .map(|p| p.normal_m)
        .fold(f64::INFINITY, f64::min)
        - sigma_max;
    let mut y_hi = prior
        .iter()
        .map(|p| p.normal_m)
        .fold(f64::NEG_INFINITY, f64::max)
        + sigma_max;
    for p in paths.iter().flatten() {
        y_lo = y_lo.min(p.normal_m);
        y_hi = y_hi.max(p.normal_m);
    }
    let (y_lo, y_hi) = (y_lo - 2.0, y_hi + 2.0);
    let sx = (W - 2.0 * MARGIN) / (x1 - x0).max(1e-6);
    let natural_h = (y_hi - y_lo) * sx + 2.0 * MARGIN + 60.0;
    let (h, sy, stretched) = if natural_h <= 800.0 {
        (natural_h.max(300.0), sx, false)
    } else {
        (600.0, (600.0 - 2.0 * MARGIN - 60.0) / (y_hi - y_lo), true)
    };
    let s = Scale {
        x0,
        y0: y_lo,
        sx,
        sy,
        h: h - 60.0,
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{h:.0}" viewBox="0 0 {W} {h:.0}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    // Prior band.
    let lo: Vec<CablePoint> = prior
        .iter()
        .map(|p| CablePoint::new(p.along_m, p.normal_m - sigma_max))
        .collect();
    let hi: Vec<CablePoint> = prior
        .iter()
        .map(|p| CablePoint::new(p.along_m, p.normal_m + sigma_max))
        .collect();
    band(&mut out, &s, &lo, &hi, "#d6eaf8");
    // Envelope bands of the route estimates.
    let fills = ["#abebc6", "#a3e4d7"];
    let strokes = ["#27ae60", "#117a65"];
    let mut legend: Vec<(String, String)> =
        vec![("prior ± sigma_max".into(), r##"fill="#d6eaf8""##.into())];
    for (k, (name, sv, _)) in surveys.iter().enumerate() {
        if let Some(route) = &sv.route {
            let lo: Vec<CablePoint> = route
                .iter()
                .map(|n| CablePoint::new(n.along_m, n.estimate_m - n.sigma_m))
                .collect();
            let hi: Vec<CablePoint> = route
                .iter()
                .map(|n| CablePoint::new(n.along_m, n.estimate_m + n.sigma_m))
                .collect();
            let fill = fills.get(k).copied().unwrap_or("#abebc6");
            band(
                &mut out,
                &s,
                &lo,
                &hi,
                &format!("{fill}\" fill-opacity=\"0.6"),
            );
            legend.push((
                format!("envelope after {}", name.trim_end_matches(" path")),
                format!(r#"fill="{fill}""#),
            ));
        }
    }
    polyline(
        &mut out,
        &s,
        &prior,
        r##"stroke="#2e86c1" stroke-width="1.5" stroke-dasharray="2,3""##,
    );
    legend.push((
        "prior route".into(),
        r##"stroke="#2e86c1" stroke-dasharray="2,3""##.into(),
    ));
    for (k, (name, sv, _)) in surveys.iter().enumerate() {
        if let Some(route) = &sv.route {
            let est: Vec<CablePoint> = route
                .iter()
                .map(|n| CablePoint::new(n.along_m, n.estimate_m))
                .collect();
            let stroke = strokes.get(k).copied().unwrap_or("#27ae60");
            polyline(
                &mut out,
                &s,
                &est,
                &format!(r#"stroke="{stroke}" stroke-width="1.5" stroke-dasharray="4,3""#),
            );
            legend.push((
                format!("route after {}", name.trim_end_matches(" path")),
                format!(r#"stroke="{stroke}" stroke-dasharray="4,3""#),
            ));
        }
    }
    // True cable, visible and buried runs.
    let cable = &setup.world.cable;
    let mut run: Vec<CablePoint> = Vec::new();
    let mut run_vis = true;
    let flush = |out: &mut String, run: &[CablePoint], vis: bool| {
        let style = if vis {
            r##"stroke="black" stroke-width="2""##
        } else {
            r##"stroke="#c0392b" stroke-width="2" stroke-dasharray="6,4""##
        };
        polyline(out, &s, run, style);
    };
    for i in 0..cable.vertices.len().saturating_sub(1) {
        if let Some((seg, vis)) = cable.segment(i) {
            if vis != run_vis && !run.is_empty() {
                flush(&mut out, &run, run_vis);
                run.clear();
            }
            if run.is_empty() {
                run.push(f.world_to_cable(&seg.a));
            }
            run.push(f.world_to_cable(&seg.b));
            run_vis = vis;
        }
    }
    flush(&mut out, &run, run_vis);
    legend.push(("true cable".into(), r#"stroke="black""#.into()));
    legend.push((
        "buried".into(),
        r##"stroke="#c0392b" stroke-dasharray="6,4""##.into(),
    ));
    for (p, (name, _, colour)) in paths.iter().zip(&surveys) {
        polyline(
            &mut out,
            &s,
            p,
            &format!(r#"stroke="{colour}" stroke-width="1""#),
        );
        legend.push(((*name).into(), format!(r#"stroke="{colour}""#)));
    }
    for (_, sv, _) in &surveys {
        for o in &sv.observations {
            let (x, y) = s.px(&f.world_to_cable(&o.position));
            let r = if o.route_updated { 4.5 } else { 2.5 };
            let _ = writeln!(
                out,
                r##"<circle cx="{x:.1}" cy="{y:.1}" r="{r}" fill="#9b59b6" fill-opacity="0.8"/>"##
            );
        }
    }
    legend.push((
        "observations (large: route re-solved)".into(),
        r##"fill="#9b59b6""##.into(),
    ));
    // Inspection points: inspected in any shown survey green, missed grey, buried red.
    let inspected: Vec<bool> = {
        let mut v = vec![false; setup.coverage.iter().count()];
        for (_, sv, _) in &surveys {
            for (a, (_, _, i)) in v.iter_mut().zip(sv.coverage.iter()) {
                *a |= i;
            }
        }
        v
    };
    for ((p, vis, _), ins) in setup.coverage.iter().zip(&inspected) {
        let (x, y) = s.px(&f.world_to_cable(p));
        let fill = match (vis, ins) {
            (false, _) => "#c0392b",
            (true, true) => "#2ecc71",
            (true, false) => "#bdc3c7",
        };
        let _ = writeln!(
            out,
            r##"<circle cx="{x:.1}" cy="{y:.1}" r="2" fill="{fill}" stroke="#333" stroke-width="0.3"/>"##
        );
    }
    legend.push((
        "cable points: inspected / missed / buried".into(),
        r##"fill="#2ecc71""##.into(),
    ));
    // Axes.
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
    let nice = |span: f64| -> f64 {
        let raw = span / 8.0;
        let mag = 10f64.powf(raw.log10().floor());
        [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|v| *v >= raw)
            .unwrap_or(raw)
    };
    let dx = nice(x1 - x0);
    let mut t = (x0 / dx).ceil() * dx;
    while t <= x1 {
        let (x, _) = s.px(&CablePoint::new(t, y_lo));
        let _ = writeln!(
            out,
            r#"<line x1="{x:.1}" y1="{base:.1}" x2="{x:.1}" y2="{:.1}" stroke="black"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{t}</text>"#,
            base + 5.0,
            base + 18.0
        );
        t += dx;
    }
    let dy = nice(y_hi - y_lo);
    let mut t = (y_lo / dy).ceil() * dy;
    while t <= y_hi {
        let (_, y) = s.px(&CablePoint::new(x0, t));
        let _ = writeln!(
            out,
            r#"<line x1="{:.1}" y1="{y:.1}" x2="{MARGIN}" y2="{y:.1}" stroke="black"/><text x="{:.1}" y="{:.1}" text-anchor="end">{t}</text>"#,
            MARGIN - 5.0,
            MARGIN - 8.0,
            y + 4.0
        );
        t += dy;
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
    let title = match which {
        Which::Tracker => "tracker",
        Which::Lawnmower => "lawnmower",
    };
    let _ = writeln!(
        out,
        r#"<text x="{MARGIN}" y="20" font-size="15">{} — {title}, seed {}</text>"#,
        setup.scenario.name, trial.seed
    );
    // Legend in a row at the bottom.
    let mut lx = MARGIN;
    let ly = h - 25.0;
    for (label, style) in legend {
        if style.starts_with("fill") {
            let _ = writeln!(
                out,
                r#"<rect x="{lx:.1}" y="{:.1}" width="14" height="10" {style}/>"#,
                ly - 9.0
            );
        } else {
            let _ = writeln!(
                out,
                r#"<line x1="{lx:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" {style} stroke-width="2"/>"#,
                ly - 4.0,
                lx + 14.0,
                ly - 4.0
            );
        }
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{ly:.1}" font-size="10">{label}</text>"#,
            lx + 18.0
        );
        lx += 24.0 + 5.6 * label.chars().count() as f64;
    }
    out.push_str("</svg>\n");
    out
}
