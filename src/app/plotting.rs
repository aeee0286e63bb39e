//! Draws a [`Figure`] with egui_plot, so what is on screen is exactly what an export writes.

use crate::io::figure::{Figure, SeriesKind, heat_color};
use egui::{Color32, RichText};
use egui_plot::{FilledArea, Line, LineStyle, PlotPoint, PlotUi, Points, Polygon, Text, VLine};

pub fn draw(plot_ui: &mut PlotUi<'_>, figure: &Figure) {
    for s in &figure.series {
        let color = Color32::from_rgb(s.color[0], s.color[1], s.color[2]);
        match &s.kind {
            SeriesKind::Line => plot_ui.line(Line::new(s.name.clone(), s.points.clone()).color(color).width(2.0)),
            SeriesKind::Dashed => plot_ui.line(
                Line::new(s.name.clone(), s.points.clone())
                    .color(color)
                    .width(1.5)
                    .style(LineStyle::dashed_loose()),
            ),
            SeriesKind::Points => plot_ui.points(
                Points::new(s.name.clone(), s.points.clone())
                    .color(color)
                    .radius(5.0)
                    .filled(true),
            ),
            SeriesKind::VLine => {
                for &[x, _] in &s.points {
                    plot_ui.vline(VLine::new(s.name.clone(), x).color(color));
                }
            }
            SeriesKind::Label { text } => {
                if let Some(&[x, y]) = s.points.first() {
                    plot_ui.text(Text::new(
                        s.name.clone(),
                        PlotPoint::new(x, y),
                        RichText::new(text).small(),
                    ));
                }
            }
            SeriesKind::Heat { values, cell, range } => {
                let [hx, hy] = [0.5 * cell[0], 0.5 * cell[1]];
                for (&[x, y], &v) in s.points.iter().zip(values).filter(|(_, v)| v.is_finite()) {
                    let [r, g, b] = heat_color(v, *range);
                    let corners = vec![[x - hx, y - hy], [x + hx, y - hy], [x + hx, y + hy], [x - hx, y + hy]];
                    plot_ui.polygon(
                        Polygon::new(s.name.clone(), corners)
                            .fill_color(Color32::from_rgb(r, g, b))
                            .stroke(egui::Stroke::NONE),
                    );
                }
            }
            SeriesKind::Band { upper } => {
                let xs: Vec<f64> = s.points.iter().map(|p| p[0]).collect();
                let lower: Vec<f64> = s.points.iter().map(|p| p[1]).collect();
                if upper.len() == xs.len() {
                    plot_ui
                        .add(FilledArea::new(s.name.clone(), &xs, &lower, upper).fill_color(color.gamma_multiply(0.4)));
                }
            }
        }
    }
}

/// A qualitative palette that reads on dark and light backgrounds.
pub const PALETTE: [[u8; 3]; 6] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
];
