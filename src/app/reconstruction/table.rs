//! Cells of the sections table: a section's notes, its flat window (detected or set by hand), its depth with
//! the uncertainty the noise leaves, and the noise.

use crate::reconstruction::detect::{Analysis, DetectOptions};
use crate::reconstruction::pipeline::SectionInput;
use crate::units::{m_to_mm, m_to_um, mm_to_m};
use egui::RichText;

/// A loaded section with the user's settings for it.
pub(super) struct Row {
    pub(super) input: SectionInput,
    pub(super) analysis: Analysis,
    /// The settings `analysis` was made with: a reconstruction reuses it while they are current.
    pub(super) detect: DetectOptions,
    /// What reading the section noted.
    pub(super) notes: Vec<String>,
    pub(super) include: bool,
}

/// A section's notes: the first, and all of them on hover.
pub fn notes_ui(ui: &mut egui::Ui, notes: &[&String]) {
    match notes {
        [] => {
            ui.label("");
        }
        [only] => {
            ui.label(RichText::new(only.as_str()).small());
        }
        [first, rest @ ..] => {
            let all: Vec<&str> = notes.iter().map(|n| n.as_str()).collect();
            ui.label(RichText::new(format!("{first} (+{} more)", rest.len())).small())
                .on_hover_text(all.join("\n"));
        }
    }
}

pub fn window_ui(ui: &mut egui::Ui, row: &mut Row, j: usize) {
    ui.horizontal(|ui| {
        let mut manual = row.input.window.is_some();
        if ui
            .checkbox(&mut manual, "set")
            .on_hover_text("Override the detected window")
            .changed()
        {
            row.input.window = if manual {
                row.analysis.window.map(|w| (w.start, w.end)).or_else(|| {
                    // No flat detected: start from 40 mm in the middle of the record.
                    let p = &row.analysis.positions;
                    let mid = 0.5 * (p[0] + p[p.len() - 1]);
                    Some((mid - 0.02, mid + 0.02))
                })
            } else {
                None
            };
        }
        match &mut row.input.window {
            Some((start, end)) => {
                let (mut s, mut e) = (m_to_mm(*start), m_to_mm(*end));
                ui.add(egui::DragValue::new(&mut s).speed(0.5).suffix(" mm"))
                    .on_hover_text(format!("start of the window of section {}", j + 1));
                ui.add(egui::DragValue::new(&mut e).speed(0.5).suffix(" mm"))
                    .on_hover_text("end of the window");
                (*start, *end) = (mm_to_m(s.min(e)), mm_to_m(e.max(s)));
            }
            None => {
                ui.label(row.analysis.window.map_or("–".into(), |w| {
                    format!("{:.1} … {:.1}", m_to_mm(w.start), m_to_mm(w.end))
                }));
            }
        }
    });
}

/// The depth below the local baseline ± one standard uncertainty, and the noise σ outside the flat.
pub fn depth_ui(ui: &mut egui::Ui, analysis: &Analysis) {
    ui.label(analysis.window.map_or("no flat".into(), |w| {
        format!("{:.4} ± {:.4} mm", m_to_mm(w.depth), m_to_mm(w.depth_uncertainty))
    }))
    .on_hover_text("Deepest point below the local unworn baseline, ± one standard uncertainty from the noise");
    ui.label(format!("{:.1} µm", m_to_um(analysis.noise)))
        .on_hover_text("Noise σ of the detrended record outside the flat (from the median absolute deviation)");
}
