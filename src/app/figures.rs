//! The figures of the flat the explorer draws and exports, built from plain inputs (no panel state), in
//! plot units (mm).

use super::plotting::PALETTE;
use crate::geometry::baselines::{Baseline, Quantity};
use crate::geometry::domain::{BETA_RANGE, Domain};
use crate::geometry::{FlatParams, FlatSurface};
use crate::io::figure::{Figure, Series, SeriesKind};
use crate::units::{m_to_mm, mm_to_m};

/// Points per section profile.
const POINTS: usize = 401;

/// The section plot as a figure (x and depth in mm, depth drawn downwards).
/// `offsets_mm`: lateral offsets of the extra sections; `overlays`: Table 1 models by name.
pub fn sections(surface: &FlatSurface, params: &FlatParams, offsets_mm: &[f64], overlays: &[String]) -> Figure {
    let mut half = 1.15 * surface.half_length();
    let overlays: Vec<(String, Baseline)> = overlays
        .iter()
        .filter_map(|name| Baseline::comparable(name, surface).map(|b| (name.clone(), b)))
        .collect();
    for (_, b) in &overlays {
        half = half.max(0.575 * b.length());
    }
    let xs: Vec<f64> = (0..POINTS)
        .map(|i| -half + 2.0 * half * i as f64 / (POINTS - 1) as f64)
        .collect();
    let profile = |f: &dyn Fn(f64) -> f64| xs.iter().map(|&x| [m_to_mm(x), m_to_mm(f(x))]).collect::<Vec<_>>();

    let mut series = vec![Series {
        name: "centre section".into(),
        points: profile(&|x| surface.deviation(x, 0.0)),
        color: PALETTE[0],
        kind: SeriesKind::Line,
    }];
    for (i, &y_mm) in offsets_mm.iter().enumerate() {
        let y = mm_to_m(y_mm);
        series.push(Series {
            name: format!("section y = {y_mm} mm"),
            points: profile(&|x| surface.deviation(x, y)),
            color: PALETTE[(1 + i) % PALETTE.len()],
            kind: SeriesKind::Line,
        });
    }
    for (i, (name, model)) in overlays.iter().enumerate() {
        let what = match model.quantity() {
            Quantity::RadiusDeviation => "radius deviation",
            Quantity::WheelCentreDrop => "wheel-centre drop",
            Quantity::RailDip => "rail dip",
        };
        series.push(Series {
            name: format!("{name} ({what})"),
            points: profile(&|x| model.value(x)),
            color: PALETTE[(3 + i) % PALETTE.len()],
            kind: SeriesKind::Dashed,
        });
    }
    Figure {
        title: format!("Sections of the flat ({params})"),
        x_label: "x along the rolling direction, mm".into(),
        y_label: "depth below the unworn tread, mm".into(),
        series,
        invert_y: true,
    }
}

/// The domain as a figure: band, structural limits, β_C, the error regions' labels and the current point.
pub fn domain(p: &FlatParams, domain: &Domain) -> Figure {
    let rows: Vec<_> = domain
        .rows
        .iter()
        .filter_map(|r| r.bounds.map(|b| (r.beta, b)))
        .collect();
    let mut points: Vec<[f64; 2]> = vec![[1.0, 0.0]];
    let mut upper = vec![0.0];
    for (beta, b) in &rows {
        points.push([*beta, b.lower]);
        upper.push(b.upper);
    }
    let line = |f: fn(f64) -> f64| -> Vec<[f64; 2]> {
        (0..=40)
            .map(|k| BETA_RANGE.0 + (BETA_RANGE.1 - BETA_RANGE.0) * k as f64 / 40.0)
            .map(|b| [b, f(b)])
            .collect()
    };
    let mut annotations = Vec::new();
    if let Some(bc) = domain.critical_beta {
        annotations.push(Series {
            name: format!("β_C = {bc:.3}"),
            points: vec![[bc, 0.0]],
            color: [214, 39, 40],
            kind: SeriesKind::VLine,
        });
    }
    // Region labels, placed where each region is widest.
    let bounds_at = |beta: f64| domain.rows.iter().find(|r| r.beta >= beta).and_then(|r| r.bounds);
    let label = |name: &str, text: &str, at: [f64; 2]| Series {
        name: name.into(),
        points: vec![at],
        color: [0, 0, 0],
        kind: SeriesKind::Label { text: text.into() },
    };
    if let Some(b) = bounds_at(3.5) {
        annotations.push(label(
            "type E",
            "type E: g < r",
            [3.5, 0.5 * (b.lower + (3.5 - 1.0) / 2.0)],
        ));
    }
    if let Some(b) = bounds_at(1.5).filter(|b| b.upper < 0.75) {
        annotations.push(label("type B", "type B: g < F_I", [1.5, 0.5 * (b.upper + 0.75)]));
    }
    let mut figure = Figure {
        title: format!(
            "Feasible domain (d = {:.3} mm, α = {}, Rw = {} mm, Rr = {} mm)",
            p.depth * 1e3,
            p.alpha,
            p.wheel_radius * 1e3,
            p.rail_radius * 1e3
        ),
        x_label: "length coefficient beta".into(),
        y_label: "worn coefficient gamma".into(),
        series: vec![
            Series {
                name: "feasible (Stage II)".into(),
                points,
                color: [230, 180, 30],
                kind: SeriesKind::Band { upper },
            },
            Series {
                name: "γ = β/2 (Stage III)".into(),
                points: line(|b| b / 2.0),
                color: [214, 39, 40],
                kind: SeriesKind::Dashed,
            },
            Series {
                name: "γ = (β−1)/2 (crown edge)".into(),
                points: line(|b| (b - 1.0) / 2.0),
                color: [120, 120, 120],
                kind: SeriesKind::Dashed,
            },
            Series {
                name: "current".into(),
                points: vec![[p.beta, p.gamma]],
                color: [31, 119, 180],
                kind: SeriesKind::Points,
            },
        ],
        invert_y: false,
    };
    figure.series.extend(annotations);
    figure
}
