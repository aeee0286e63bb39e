//! Section plots: the centre section and sections at chosen lateral offsets (depth against x), with the
//! Table 1 models of the same depth overlaid.

use super::figures;
use super::plotting;
use super::session::Session;
use crate::geometry::baselines::MODEL_NAMES;
use crate::units::m_to_mm;
use egui_plot::{Legend, Plot};

#[derive(Default)]
pub struct SectionsPanel {
    new_offset_mm: f64,
}

impl SectionsPanel {
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        ui.horizontal_wrapped(|ui| {
            ui.label("Overlay:");
            for name in MODEL_NAMES {
                let mut on = session.settings.overlays.iter().any(|o| o == name);
                if ui.checkbox(&mut on, name).on_hover_text(overlay_help(name)).changed() {
                    session.settings.overlays.retain(|o| o != name);
                    if on {
                        session.settings.overlays.push(name.to_string());
                    }
                }
            }
        });
        ui.horizontal_wrapped(|ui| {
            let label = ui.label("Sections at y (mm):");
            let half_width_mm = m_to_mm(session.model.surface.half_width());
            let help = format!(
                "Lateral offset of a section from the flat's centre line, 0 … {half_width_mm:.2} mm (the footprint's half-width)"
            );
            let mut remove = None;
            for (i, y) in session.settings.section_offsets_mm.iter_mut().enumerate() {
                ui.add(
                    egui::DragValue::new(y)
                        .range(0.0..=half_width_mm)
                        .speed(0.1)
                        .suffix(" mm"),
                )
                .labelled_by(label.id)
                .on_hover_text(&help);
                if ui.small_button("x").on_hover_text("remove this section").clicked() {
                    remove = Some(i);
                }
            }
            if let Some(i) = remove {
                session.settings.section_offsets_mm.remove(i);
            }
            let field = ui.label("new:");
            ui.add(
                egui::DragValue::new(&mut self.new_offset_mm)
                    .range(0.0..=half_width_mm)
                    .speed(0.1)
                    .suffix(" mm"),
            )
            .labelled_by(field.id)
            .on_hover_text(&help);
            if ui.button("add section").on_hover_text("Plot a section at the new offset (up to 8)").clicked() && session.settings.section_offsets_mm.len() < 8 {
                session.settings.section_offsets_mm.push(self.new_offset_mm);
            }
        });
        let settings = &session.settings;
        let (offsets, overlays) = (&settings.section_offsets_mm, &settings.overlays);
        let figure = figures::sections(&session.model.surface, &session.params, offsets, overlays);
        Plot::new("sections")
            .legend(Legend::default())
            .invert_y(true)
            .x_axis_label("x, mm")
            .y_axis_label("depth, mm")
            .include_y(0.0)
            .show(ui, |plot_ui| plotting::draw(plot_ui, &figure));
    }
}

fn overlay_help(name: &str) -> &'static str {
    match name {
        "chord" => "New flat as a radius deviation, d − x²/(2Rw), same depth (Table 1)",
        "trajectory" => "Wheel-centre drop over a new flat of the same depth, pivoting on its corners (Table 1)",
        "haversine" => "Rounded flat, (d/2)(1 + cos 2πx/l) with l = 4·sqrt(Rw·d) (Table 1)",
        "indentation" => "Rail dip of the flat's depth and length (Table 1)",
        _ => "Steenbergen's staged wheel-centre trajectory for this flat's stage (Table 1, ref. 8)",
    }
}
