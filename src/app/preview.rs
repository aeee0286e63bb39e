//! The flat workspace: the 3D preview of the flat on the tread above the section plots and, beside
//! them, the live impact force.

use super::live::LivePanel;
use super::sections::SectionsPanel;
use super::session::Session;
use super::view3d::View3d;
use super::workspace::Workspace;
use eframe::egui_wgpu;

pub struct FlatWorkspace {
    view: View3d,
    mesh_version: u64,
    /// Where the 3D view was drawn the last time this tab drew, in points.
    view_rect: Option<egui::Rect>,
    sections: SectionsPanel,
    live: LivePanel,
}

impl FlatWorkspace {
    pub fn new(render_state: Option<&egui_wgpu::RenderState>) -> Self {
        Self {
            view: View3d::new(render_state),
            mesh_version: u64::MAX,
            view_rect: None,
            sections: SectionsPanel::default(),
            live: LivePanel::default(),
        }
    }

    pub fn live_runner(&self) -> Option<&crate::studies::live::LiveRunner> {
        self.live.runner()
    }
}

impl Workspace for FlatWorkspace {
    fn title(&self) -> &'static str {
        "Flat"
    }

    fn view_rect(&self) -> Option<egui::Rect> {
        self.view_rect
    }

    fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        ui.horizontal_wrapped(|ui| {
            ui.heading("3D preview");
            let label = ui.label("depth ×");
            let exaggeration = ui
                .add(egui::Slider::new(&mut session.settings.exaggeration, 1.0..=200.0).logarithmic(true))
                .labelled_by(label.id)
                .on_hover_text("Depth exaggeration: a 0.6 mm flat on a 460 mm wheel is invisible at true scale.");
            if exaggeration.changed() {
                session.refresh();
            }
            ui.checkbox(&mut session.settings.wireframe, "wireframe")
                .on_hover_text("Draw the mesh edges");
            if ui
                .button("reset view")
                .on_hover_text("Back to the default camera (or double-click the view)")
                .clicked()
            {
                self.view.reset_view();
            }
        });
        if self.mesh_version != session.model.mesh_version {
            self.view.set_mesh(session.model.mesh.clone());
            self.mesh_version = session.model.mesh_version;
        }
        self.view.wireframe = session.settings.wireframe;
        let height = (ui.available_height() * 0.55).max(160.0);
        let response = ui.allocate_ui(egui::vec2(ui.available_width(), height), |ui| self.view.ui(ui));
        self.view_rect = Some(response.response.rect);
        ui.separator();
        ui.columns(2, |columns| {
            columns[0].heading("Sections");
            self.sections.ui(&mut columns[0], session);
            self.live.ui(&mut columns[1], session);
        });
    }
}
