//! The selected section's trace and the reconstruction's results: the plot of the trace with its baseline and
//! window, the buttons that reconstruct, fit and export, and the figures of the last surface.

use super::super::jobs::Outcome;
use super::super::session::Session;
use super::ReconstructionWorkspace;
use crate::io::surface_export::write_surface;
use crate::reconstruction::fit::fit_model;
use crate::units::{m_to_mm, m_to_um, m3_to_mm3};
use egui::RichText;
use egui_plot::{Legend, Line, Plot, VLine};
use std::path::PathBuf;

impl ReconstructionWorkspace {
    pub(super) fn trace_plot(&self, ui: &mut egui::Ui) {
        let Some(row) = self.rows.get(self.selected) else {
            return;
        };
        let a = &row.analysis;
        let points = |values: &[f64]| -> Vec<[f64; 2]> {
            a.positions
                .iter()
                .zip(values)
                .map(|(&x, &v)| [m_to_mm(x), m_to_um(v)])
                .collect()
        };
        Plot::new("trace")
            .height(200.0)
            .legend(Legend::default())
            .x_axis_label("position, mm")
            .y_axis_label("deviation, µm")
            .show(ui, |plot_ui| {
                plot_ui.line(Line::new("trace (despiked)", points(&a.despiked)));
                plot_ui.line(Line::new("baseline", points(&a.baseline)).style(egui_plot::LineStyle::dashed_loose()));
                if let Some(w) = a.window {
                    plot_ui.vline(VLine::new("flat start", m_to_mm(w.start)));
                    plot_ui.vline(VLine::new("flat end", m_to_mm(w.end)));
                }
            });
    }

    pub(super) fn results_ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        ui.horizontal(|ui| {
            let enough =
                self.rows.iter().filter(|r| r.include).count() >= crate::reconstruction::pipeline::MIN_SECTIONS;
            if ui.add_enabled(enough, egui::Button::new("Reconstruct")).clicked() {
                self.start_reconstruction(ui.ctx(), session);
            }
            if self.reconstructing.busy() {
                ui.spinner();
            }
            let current = self.result.is_some() && !self.stale();
            let can_fit = current && !self.fitting.busy();
            if ui
                .add_enabled(can_fit, egui::Button::new("Fit model"))
                .on_hover_text("Fit d, α, β, γ and move the sliders there")
                .clicked()
                && let Some(recon) = self.result.clone()
            {
                // The wheel the surface was reconstructed for; the rail head as the sliders say.
                let (rw, rr) = (
                    crate::geometry::FlatGeometry::wheel_radius(&*recon),
                    session.params.rail_radius,
                );
                let generation = self.result_generation;
                self.fitting.start(super::super::jobs::waker(ui.ctx()), move |_| {
                    (generation, fit_model(&recon, rw, rr).map_err(|e| e.to_string()))
                });
            }
            if self.fitting.busy() {
                ui.spinner();
            }
            if ui
                .add_enabled(current, egui::Button::new("Export surface"))
                .on_hover_text("Writes the surface to the export file: .csv (depth map), .stl or .obj (mesh, mm)")
                .clicked()
                && let Some(recon) = self.result.clone()
            {
                let path = PathBuf::from(&session.settings.export_path);
                session
                    .jobs
                    .spawn("export surface", move || match write_surface(&recon, &path) {
                        Ok(()) => Outcome::Wrote(path),
                        Err(e) => Outcome::Failed(e.to_string()),
                    });
            }
        });
        let Some(r) = &self.result else { return };
        if self.stale() {
            ui.label(
                RichText::new("The sections changed since this surface was made: reconstruct again.")
                    .color(ui.visuals().warn_fg_color),
            );
        }
        egui::Grid::new("reconstruction results")
            .num_columns(2)
            .striped(true)
            .show(ui, |ui| {
                let mut row = |name: &str, value: String| {
                    ui.label(name);
                    ui.label(value);
                    ui.end_row();
                };
                let with_flat = r.sections.iter().filter(|s| s.window.is_some()).count();
                row("sections with a flat", format!("{with_flat} of {}", r.sections.len()));
                row("max depth", format!("{:.4} mm", m_to_mm(r.max_depth)));
                row("length", format!("{:.2} mm", m_to_mm(r.length)));
                row("width", format!("{:.2} mm", m_to_mm(r.width)));
                row("removed volume", format!("{:.2} mm³", m3_to_mm3(r.volume)));
                row("residual at the data", format!("{:.2e} mm", m_to_mm(r.residual_max)));
                row(
                    "with Hartley–Judd knots",
                    format!("{:.2e} mm", m_to_mm(r.residual_max_hartley_judd)),
                );
                if let Some(f) = &self.fit {
                    row(
                        "fitted model",
                        format!(
                            "stage {}: d = {:.4} mm, α = {:.3}, β = {:.3}, γ = {:.3} (rms {:.4} mm)",
                            f.stage.numeral(),
                            m_to_mm(f.params.depth),
                            f.params.alpha,
                            f.params.beta,
                            f.params.gamma,
                            m_to_mm(f.rms)
                        ),
                    );
                }
            });
    }
}
