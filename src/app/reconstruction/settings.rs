//! The reconstruction's settings grid: section detection, spline knots and ends, and the column units
//! of plain-text files.

use crate::reconstruction::bspline::{EndCondition, KnotRule};
use crate::reconstruction::detect::{DetectOptions, EXTENT_LEVEL, FlatSign};
use crate::reconstruction::format::{ColumnOptions, LengthUnit};
use crate::reconstruction::pipeline::ReconstructOptions;
use crate::units::{m_to_mm, m_to_um, mm_to_m, um_to_m};

/// The rows of the settings grid.
pub fn grid(ui: &mut egui::Ui, options: &mut ReconstructOptions, columns: &mut ColumnOptions) {
    detect_settings_ui(ui, &mut options.detect);
    let o = &mut *options;
    setting(
        ui,
        "Knots",
        "Knots the surface is evaluated with: the interpolation knots pass through the data; the paper's Hartley–Judd knots miss it by a few µm",
        |ui| {
            choice(
                ui,
                "knots",
                &mut o.knots,
                &[
                    (KnotRule::Interpolation, "interpolation"),
                    (KnotRule::HartleyJudd, "Hartley–Judd"),
                ],
            )
        },
    );
    setting(
        ui,
        "End condition",
        "Spline ends: cubic (reproduces cubic polynomials) or natural (the paper's free ends, zero second derivative)",
        |ui| {
            choice(
                ui,
                "ends",
                &mut o.end,
                &[(EndCondition::CubicEnds, "cubic"), (EndCondition::Natural, "natural")],
            )
        },
    );
    let c = columns;
    for (name, unit, tip) in [
        (
            "Column unit: position",
            &mut c.position,
            "Unit of the position column of plain-text files; applies to files added next",
        ),
        (
            "Column unit: deviation",
            &mut c.deviation,
            "Unit of the deviation column of plain-text files; applies to files added next",
        ),
        (
            "Column unit: lateral",
            &mut c.lateral,
            "Unit of the optional lateral-position column of plain-text files; applies to files added next",
        ),
    ] {
        setting(ui, name, tip, |ui| {
            choice(
                ui,
                name,
                unit,
                &[
                    (LengthUnit::Metre, "m"),
                    (LengthUnit::Millimetre, "mm"),
                    (LengthUnit::Micrometre, "µm"),
                ],
            )
        });
    }
}

fn detect_settings_ui(ui: &mut egui::Ui, d: &mut DetectOptions) {
    setting(
        ui,
        "Spike threshold",
        "A point departing this many noise σ from robust lines through its left and its right neighbours is a spike",
        |ui| {
            ui.add(
                egui::DragValue::new(&mut d.spike_sigma)
                    .range(1.0..=50.0)
                    .speed(0.1)
                    .suffix(" σ"),
            )
        },
    );
    setting(
        ui,
        "Spike width",
        "Widest spike; a wider run of departing points is kept as a feature of the wheel",
        |ui| ui.add(egui::DragValue::new(&mut d.spike_width).range(1..=10).suffix(" points")),
    );
    setting(
        ui,
        "Detection threshold",
        "A flat must be deeper than this many noise σ (the residual's σ outside the flat) …",
        |ui| {
            ui.add(
                egui::DragValue::new(&mut d.detect_sigma)
                    .range(1.0..=50.0)
                    .speed(0.1)
                    .suffix(" σ"),
            )
        },
    );
    let mut min_depth_um = m_to_um(d.min_depth);
    setting(ui, "Minimum depth", "… and deeper than this …", |ui| {
        ui.add(
            egui::DragValue::new(&mut min_depth_um)
                .range(0.1..=1000.0)
                .speed(0.1)
                .suffix(" µm"),
        )
    });
    d.min_depth = um_to_m(min_depth_um);
    let extent_tip = format!(
        "… over at least this many consecutive points deeper than {:.0} % of its depth",
        100.0 * EXTENT_LEVEL
    );
    setting(ui, "Minimum extent", &extent_tip, |ui| {
        ui.add(egui::DragValue::new(&mut d.min_points).range(1..=100).suffix(" points"))
    });
    let mut block_mm = m_to_mm(d.trend_block);
    setting(
        ui,
        "Trend block",
        "Length over which the long-wave out-of-roundness is taken as a median",
        |ui| {
            ui.add(
                egui::DragValue::new(&mut block_mm)
                    .range(5.0..=500.0)
                    .speed(0.5)
                    .suffix(" mm"),
            )
        },
    );
    d.trend_block = mm_to_m(block_mm);
    setting(ui, "Flat sign", "Sign of a flat in the files' deviation column", |ui| {
        choice(
            ui,
            "flat sign",
            &mut d.sign,
            &[(FlatSign::Negative, "negative"), (FlatSign::Positive, "positive")],
        )
    });
}

/// One row of a settings grid: a name (labelling the widget) and the widget, both with `tip`.
fn setting(ui: &mut egui::Ui, name: &str, tip: &str, widget: impl FnOnce(&mut egui::Ui) -> egui::Response) {
    let label = ui.label(name).on_hover_text(tip);
    widget(ui).labelled_by(label.id).on_hover_text(tip);
    ui.end_row();
}

/// A combo box over `options`.
fn choice<T: PartialEq + Copy>(ui: &mut egui::Ui, id: &str, value: &mut T, options: &[(T, &str)]) -> egui::Response {
    let text = options.iter().find(|(v, _)| v == value).map_or("?", |o| o.1);
    egui::ComboBox::from_id_salt(("reconstruction setting", id))
        .selected_text(text)
        .show_ui(ui, |ui| {
            for &(v, name) in options {
                ui.selectable_value(value, v, name);
            }
        })
        .response
}
