//! Exports: each plot as PNG, SVG or CSV, the mesh as STL or OBJ, the 3D view as PNG. The format follows
//! the file name's extension; every file is written atomically on a worker.

use super::command::Command;
use super::figures;
use super::jobs::{Outcome, PathPurpose, Reply, pick};
use super::session::Session;
use crate::geometry::mesh::{MeshOptions, flat_mesh};
use crate::io::export_mesh;
use crate::io::figure::Figure;
use std::path::PathBuf;

/// Resolution of exported meshes (true scale, for CAD).
const EXPORT_MESH: usize = 300;

#[derive(Default)]
pub struct ExportPanel;

impl ExportPanel {
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        let label = ui.label("Export file");
        ui.add(egui::TextEdit::singleline(&mut session.settings.export_path).desired_width(f32::INFINITY))
            .labelled_by(label.id)
            .on_hover_text("Plots: .png, .svg or .csv. Mesh: .stl or .obj (mm, true scale). 3D view: .png.");
        ui.horizontal_wrapped(|ui| {
            let path = PathBuf::from(&session.settings.export_path);
            if ui
                .button("Domain plot")
                .on_hover_text("The feasible-domain plot")
                .clicked()
            {
                let figure = figures::domain(&session.params, &session.model.domain);
                export_figure(session, figure, path.clone());
            }
            if ui
                .button("Section plot")
                .on_hover_text("The section plot with its overlays")
                .clicked()
            {
                let settings = &session.settings;
                let (offsets, overlays) = (&settings.section_offsets_mm, &settings.overlays);
                let figure = figures::sections(&session.model.surface, &session.params, offsets, overlays);
                export_figure(session, figure, path.clone());
            }
            if ui
                .button("Mesh")
                .on_hover_text("The flat and the surrounding tread, true scale")
                .clicked()
            {
                export_flat_mesh(session, path.clone());
            }
            if ui
                .button("3D view")
                .on_hover_text("The 3D preview as it is on screen")
                .clicked()
            {
                session.commands.send(Command::ExportView(path));
            }
            if session.dialogs && ui.button("Choose…").clicked() {
                session.jobs.spawn("save dialog", || {
                    let dialog = rfd::FileDialog::new()
                        .add_filter("image", &["png", "svg"])
                        .add_filter("data", &["csv"])
                        .add_filter("mesh", &["stl", "obj"]);
                    pick(dialog.save_file(), PathPurpose::Export)
                });
            }
        });
    }
}

pub fn export_figure(session: &mut Session, figure: Figure, path: PathBuf) {
    session.jobs.spawn("export plot", move || match figure.export(&path) {
        Ok(_) => Outcome::Wrote(path),
        Err(e) => Outcome::Failed(format!("{}: {e}", path.display())),
    });
}

fn export_flat_mesh(session: &mut Session, path: PathBuf) {
    let surface = session.model.surface;
    session.jobs.spawn("export mesh", move || {
        let options = MeshOptions {
            nx: EXPORT_MESH,
            ny: EXPORT_MESH,
            ..MeshOptions::default()
        };
        let result = flat_mesh(&surface, &options)
            .map_err(|e| e.to_string())
            .and_then(|mesh| export_mesh(&mesh, &path).map_err(|e| e.to_string()));
        match result {
            Ok(_) => Outcome::Wrote(path),
            Err(e) => Outcome::Failed(e),
        }
    });
}

/// Crops a screenshot of the window to the 3D view and writes it as PNG, answering `reply`.
pub fn save_view_screenshot(image: &egui::ColorImage, rect: egui::Rect, ppp: f32, path: PathBuf, reply: Reply) {
    let [w, h] = image.size;
    let px = |v: f32, max: usize| ((v * ppp).round().max(0.0) as usize).min(max);
    let (x0, y0, x1, y1) = (
        px(rect.min.x, w),
        px(rect.min.y, h),
        px(rect.max.x, w),
        px(rect.max.y, h),
    );
    if x1 <= x0 || y1 <= y0 {
        return reply.send(Outcome::Failed(
            "the 3D view is not on screen; nothing to export".into(),
        ));
    }
    let mut rgba = Vec::with_capacity((x1 - x0) * (y1 - y0) * 4);
    for y in y0..y1 {
        for c in &image.pixels[y * w + x0..y * w + x1] {
            rgba.extend_from_slice(&c.to_array());
        }
    }
    let (cw, ch) = ((x1 - x0) as u32, (y1 - y0) as u32);
    // Encoding takes a few tens of ms: off the renderer's thread.
    reply.spawn("export view", move || {
        let result = crate::io::figure::encode_png_rgba(&rgba, cw, ch)
            .map_err(|e| e.to_string())
            .and_then(|png| crate::io::write_atomic(&path, |w| w.write_all(&png)).map_err(|e| e.to_string()));
        match result {
            Ok(()) => Outcome::Wrote(path),
            Err(e) => Outcome::Failed(e),
        }
    });
}
