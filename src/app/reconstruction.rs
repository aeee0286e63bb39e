//! The reconstruction workspace: load roughness files (path field, file dialog or drop on the window),
//! inspect each section with its baseline and detected window, set spacing, order, direction, windows
//! and the detection and spline settings, reconstruct the surface in the background, see it in 3D with
//! every warning, and move the parameter sliders to the fitted model.

mod results;
mod settings;
mod table;

use table::Row;

use super::command::Command;
use super::jobs::{Worker, waker};
use super::session::{Level, Session};
use super::view3d::View3d;
use super::workspace::Workspace;
use crate::geometry::mesh::{Mesh, MeshOptions, flat_mesh};
use crate::io::roughness::load_sections;
use crate::reconstruction::detect::{Analysis, DetectOptions};
use crate::reconstruction::fit::ModelFit;
use crate::reconstruction::format::ColumnOptions;
use crate::reconstruction::pipeline::{
    AnalysedSection, ReconstructOptions, Reconstruction, SectionInput, analyse_section, reconstruct_analysed,
};
use crate::units::{m_to_mm, mm_to_m};
use eframe::egui_wgpu;
use egui::RichText;
use std::path::PathBuf;
use std::sync::Arc;

type SettingsKey = (f64, Vec<(bool, Option<bool>, Option<(f64, f64)>, String)>);
type Loaded = (DetectOptions, Vec<(SectionInput, Analysis, Vec<String>)>, Vec<String>);
type Reconstructed = (u64, Result<(Arc<Reconstruction>, Arc<Mesh>), String>);
/// Each section (by source) measured again with these detection settings.
type Reanalysed = (DetectOptions, Vec<(String, Result<(Analysis, Vec<String>), String>)>);

pub struct ReconstructionWorkspace {
    path_field: String,
    rows: Vec<Row>,
    selected: usize,
    spacing_mm: f64,
    options: ReconstructOptions,
    /// Units of plain-text columns, for the files loaded next.
    columns: ColumnOptions,
    /// Every warning of the loads so far.
    warnings: Vec<String>,
    result: Option<Arc<Reconstruction>>,
    fit: Option<ModelFit>,
    /// One task per batch of files, so that a second batch never displaces the first.
    loading: Vec<Worker<Loaded>>,
    reconstructing: Worker<Reconstructed>,
    reanalysing: Worker<Reanalysed>,
    fitting: Worker<(u64, Result<ModelFit, String>)>,
    /// Bumped by every change to the sections or their settings; a result of an older generation is
    /// stale and cannot be fitted or exported.
    generation: u64,
    result_generation: u64,
    view: View3d,
}

impl ReconstructionWorkspace {
    pub fn new(render_state: Option<&egui_wgpu::RenderState>) -> Self {
        Self {
            path_field: String::new(),
            rows: Vec::new(),
            selected: 0,
            spacing_mm: 4.0,
            options: ReconstructOptions::default(),
            columns: ColumnOptions::default(),
            warnings: Vec::new(),
            result: None,
            fit: None,
            loading: Vec::new(),
            reconstructing: Worker::new("the reconstruction"),
            reanalysing: Worker::new("the analysis"),
            fitting: Worker::new("the model fit"),
            generation: 0,
            result_generation: 0,
            view: View3d::new(render_state),
        }
    }

    /// Loads and analyses the files `paths` names (a dialog may be what names them), on a worker.
    fn load(&mut self, ctx: &egui::Context, paths: impl FnOnce() -> Vec<PathBuf> + Send + 'static) {
        let (detect, columns) = (self.options.detect, self.columns);
        let mut task = Worker::new("loading");
        task.start(waker(ctx), move |_| {
            let (sections, mut warnings) = load_sections(&paths(), &columns);
            let mut analysed = Vec::new();
            for s in sections {
                match analyse_section(&s, &detect) {
                    Ok((a, notes)) => analysed.push((s, a, notes)),
                    Err(e) => warnings.push(format!("{e}; skipped")),
                }
            }
            (detect, analysed, warnings)
        });
        self.loading.push(task);
    }

    fn start_reconstruction(&mut self, ctx: &egui::Context, session: &Session) {
        let spacing = mm_to_m(self.spacing_mm);
        // Sections keep their place across the tread when others are left out.
        // Each row's analysis as the table shows it, unless the settings changed since (then the worker measures
        // the section again); its notes are the row's own, so they are not repeated.
        let detect = self.options.detect;
        let sections: Vec<(SectionInput, Option<Analysis>)> = self
            .rows
            .iter()
            .enumerate()
            .filter(|(_, r)| r.include)
            .map(|(j, r)| {
                let input = SectionInput {
                    lateral: r.input.lateral.or(Some(j as f64 * spacing)),
                    ..r.input.clone()
                };
                (input, (r.detect == detect).then(|| r.analysis.clone()))
            })
            .collect();
        let options = ReconstructOptions {
            spacing,
            wheel_radius: session.params.wheel_radius,
            ..self.options
        };
        let exaggeration = session.settings.exaggeration.clamp(1.0, 1000.0);
        let generation = self.generation;
        self.reconstructing.start(waker(ctx), move |_| {
            let result = (|| {
                let analysed = sections
                    .into_iter()
                    .map(|(input, analysis)| {
                        let analysis = match analysis {
                            Some(a) => a,
                            None => analyse_section(&input, &options.detect).map_err(|e| e.to_string())?.0,
                        };
                        Ok(AnalysedSection {
                            input,
                            analysis,
                            notes: Vec::new(),
                        })
                    })
                    .collect::<Result<Vec<_>, String>>()?;
                let recon = reconstruct_analysed(analysed, &options).map_err(|e| e.to_string())?;
                let mesh_options = MeshOptions {
                    nx: 160,
                    ny: 80,
                    margin: 0.0,
                    depth_exaggeration: exaggeration,
                };
                let mesh = flat_mesh(&recon, &mesh_options).map_err(|e| e.to_string())?;
                Ok((Arc::new(recon), Arc::new(mesh)))
            })();
            (generation, result)
        });
    }

    /// Measures every section again with the current detection settings, on a worker (a drag on a
    /// setting starts one per frame; only the newest result is kept).
    fn reanalyse(&mut self, ctx: &egui::Context) {
        let detect = self.options.detect;
        let inputs: Vec<SectionInput> = self.rows.iter().map(|r| r.input.clone()).collect();
        self.reanalysing.start(waker(ctx), move |_| {
            let analysed = inputs
                .iter()
                .map(|s| (s.source.clone(), analyse_section(s, &detect).map_err(|e| e.to_string())))
                .collect();
            (detect, analysed)
        });
    }

    fn stale(&self) -> bool {
        self.result.is_some() && self.result_generation != self.generation
    }

    fn poll(&mut self, session: &mut Session) {
        let mut arrived = Vec::new();
        self.loading.retain_mut(|task| match task.poll() {
            Some(result) => {
                arrived.push(result);
                false
            }
            None => true,
        });
        for result in arrived {
            match result {
                Ok((detect, loaded, warnings)) => {
                    let count = loaded.len();
                    self.rows.extend(loaded.into_iter().map(|(input, analysis, notes)| Row {
                        input,
                        analysis,
                        detect,
                        notes,
                        include: true,
                    }));
                    self.generation += 1;
                    match warnings.as_slice() {
                        [] => session.inform(Level::Info, format!("{count} sections loaded")),
                        [only] => session.inform(Level::Warning, format!("{count} sections loaded; {only}")),
                        [first, rest @ ..] => session.inform(
                            Level::Warning,
                            format!(
                                "{count} sections loaded; {first} (and {} more warnings, listed under Warnings)",
                                rest.len()
                            ),
                        ),
                    }
                    self.warnings.extend(warnings);
                }
                Err(e) => session.inform(Level::Error, format!("loading failed: {e}")),
            }
        }
        match self.reanalysing.poll() {
            Some(Ok((detect, analysed))) if detect == self.options.detect => {
                for (source, result) in analysed {
                    let Some(row) = self.rows.iter_mut().find(|r| r.input.source == source) else {
                        continue;
                    };
                    match result {
                        Ok((analysis, notes)) => (row.analysis, row.detect, row.notes) = (analysis, detect, notes),
                        Err(e) => row.notes = vec![e],
                    }
                }
            }
            Some(Err(e)) => session.inform(Level::Error, format!("measuring the sections failed: {e}")),
            _ => {}
        }
        if let Some(result) = self.reconstructing.poll() {
            match result {
                Ok((generation, Ok((recon, mesh)))) => {
                    self.view.set_mesh(mesh);
                    let text = format!(
                        "reconstructed: depth {:.4} mm, length {:.2} mm, width {:.2} mm",
                        m_to_mm(recon.max_depth),
                        m_to_mm(recon.length),
                        m_to_mm(recon.width)
                    );
                    session.inform(Level::Info, text);
                    let shared = Some(recon.clone());
                    session.commands.send(Command::ReconstructionChanged(shared));
                    self.result = Some(recon);
                    self.result_generation = generation;
                    self.fit = None;
                }
                Ok((_, Err(e))) | Err(e) => session.inform(Level::Error, format!("reconstruction failed: {e}")),
            }
        }
        if let Some(result) = self.fitting.poll() {
            match result {
                // A fit of a surface that has since been replaced is dropped.
                Ok((generation, _)) if generation != self.result_generation => {}
                Ok((_, Ok(fit))) => {
                    if session.set_params(fit.params) {
                        let text = format!(
                            "fitted stage {} (rms {:.4} mm); sliders moved to the fit",
                            fit.stage.numeral(),
                            m_to_mm(fit.rms)
                        );
                        session.inform(Level::Info, text);
                    }
                    self.fit = Some(fit);
                }
                Ok((_, Err(e))) | Err(e) => session.inform(Level::Error, format!("model fit failed: {e}")),
            }
        }
    }

    fn files_ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        ui.horizontal(|ui| {
            let label = ui.label("Roughness file");
            ui.add(egui::TextEdit::singleline(&mut self.path_field).desired_width(360.0))
                .labelled_by(label.id)
                .on_hover_text("A roughness file (instrument export or 2/3-column text); several separated by ';'.");
            if ui.button("Add").clicked() && !self.path_field.trim().is_empty() {
                let paths: Vec<PathBuf> = self.path_field.split(';').map(|p| PathBuf::from(p.trim())).collect();
                self.load(ui.ctx(), move || paths);
            }
            if session.dialogs && ui.button("Open…").clicked() {
                self.load(ui.ctx(), || rfd::FileDialog::new().pick_files().unwrap_or_default());
            }
            if ui.button("Clear").clicked() {
                self.rows.clear();
                self.warnings.clear();
                self.result = None;
                session.commands.send(Command::ReconstructionChanged(None));
                self.fit = None;
                self.generation += 1;
            }
            if !self.loading.is_empty() {
                ui.spinner();
            }
        });
        ui.label(RichText::new("Files can also be dropped on the window.").small());
    }

    fn sections_ui(&mut self, ui: &mut egui::Ui) {
        let before = self.settings_key();
        ui.horizontal(|ui| {
            let label = ui.label("Section spacing");
            ui.add(
                egui::DragValue::new(&mut self.spacing_mm)
                    .range(0.1..=50.0)
                    .speed(0.1)
                    .suffix(" mm"),
            )
            .labelled_by(label.id)
            .on_hover_text("Lateral distance between neighbouring sections; the files do not record it.");
            let used: Vec<usize> = (0..self.rows.len()).filter(|&j| self.rows[j].include).collect();
            let span = used.last().zip(used.first()).map_or(0, |(l, f)| l - f);
            ui.label(format!(
                "assumed measured width: {:.1} mm",
                span as f64 * self.spacing_mm
            ));
        });
        let mut swap = None;
        egui::Grid::new("sections table")
            .striped(true)
            .num_columns(10)
            .show(ui, |ui| {
                for h in [
                    "use",
                    "section",
                    "points",
                    "direction",
                    "flat window (mm)",
                    "depth",
                    "noise",
                    "",
                    "aligned",
                    "notes",
                ] {
                    ui.label(RichText::new(h).strong());
                }
                ui.end_row();
                let n = self.rows.len();
                // The result's view of each section, while it is current.
                let result = self
                    .result
                    .as_ref()
                    .filter(|_| self.result_generation == self.generation);
                for (j, row) in self.rows.iter_mut().enumerate() {
                    let outcome = result.and_then(|r| r.sections.iter().find(|s| s.source == row.input.source));
                    ui.checkbox(&mut row.include, format!("{}", j + 1))
                        .on_hover_text("Use this section");
                    // The file name; the whole path on hover.
                    let source = &row.input.source;
                    let file = std::path::Path::new(source).file_name().map(|f| f.to_string_lossy());
                    let name = ui
                        .selectable_label(self.selected == j, file.as_deref().unwrap_or(source))
                        .on_hover_text(source);
                    if name.clicked() {
                        self.selected = j;
                    }
                    ui.label(row.input.positions.len().to_string());
                    let mut direction = match row.input.reversed {
                        None => 0,
                        Some(false) => 1,
                        Some(true) => 2,
                    };
                    egui::ComboBox::from_id_salt(("direction", j))
                        .selected_text(["auto", "forward", "reversed"][direction])
                        .show_ui(ui, |ui| {
                            for (k, name) in ["auto", "forward", "reversed"].iter().enumerate() {
                                ui.selectable_value(&mut direction, k, *name);
                            }
                        })
                        .response
                        .labelled_by(name.id)
                        .on_hover_text("Tracing direction: detected (auto), or forced");
                    row.input.reversed = [None, Some(false), Some(true)][direction];
                    table::window_ui(ui, row, j);
                    table::depth_ui(ui, &row.analysis);
                    ui.horizontal(|ui| {
                        if j > 0 && ui.small_button("up").clicked() {
                            swap = Some((j - 1, j));
                        }
                        if j + 1 < n && ui.small_button("down").clicked() {
                            swap = Some((j, j + 1));
                        }
                    });
                    match outcome {
                        Some(s) => ui.label(format!(
                            "y = {:.2} mm, {}",
                            m_to_mm(s.lateral),
                            if s.reversed { "reversed" } else { "forward" }
                        )),
                        None => ui.label("–"),
                    }
                    .on_hover_text("Lateral position and direction the last reconstruction used");
                    let notes: Vec<&String> = row
                        .notes
                        .iter()
                        .chain(outcome.iter().flat_map(|s| s.warnings.iter()))
                        .collect();
                    table::notes_ui(ui, &notes);
                    ui.end_row();
                }
            });
        if let Some((a, b)) = swap {
            self.rows.swap(a, b);
        }
        let after = self.settings_key();
        if after != before {
            self.generation += 1;
            // A window set by hand is measured again at once, so the table and the plot show it.
            for (row, (old, new)) in self.rows.iter_mut().zip(before.1.iter().zip(&after.1)) {
                if old.2 != new.2
                    && let Ok((analysis, _)) = analyse_section(&row.input, &self.options.detect)
                {
                    (row.analysis, row.detect) = (analysis, self.options.detect);
                }
            }
        }
    }

    /// Everything a reconstruction depends on that the table edits.
    fn settings_key(&self) -> SettingsKey {
        let rows = self
            .rows
            .iter()
            .map(|r| (r.include, r.input.reversed, r.input.window, r.input.source.clone()))
            .collect();
        (self.spacing_mm, rows)
    }

    /// Detection, spline and file settings; a change to the first two re-measures the sections and marks
    /// the result stale.
    fn settings_ui(&mut self, ui: &mut egui::Ui) {
        let before = (self.options.detect, self.options.knots, self.options.end);
        egui::CollapsingHeader::new("Settings")
            .id_salt("reconstruction settings")
            .show(ui, |ui| {
                egui::Grid::new("reconstruction settings grid")
                    .num_columns(2)
                    .striped(true)
                    .show(ui, |ui| settings::grid(ui, &mut self.options, &mut self.columns));
            });
        if (self.options.detect, self.options.knots, self.options.end) != before {
            self.generation += 1;
            if self.options.detect != before.0 {
                self.reanalyse(ui.ctx());
            }
        }
    }

    /// Every load warning and the last reconstruction's, in one collapsible list.
    fn warnings_ui(&self, ui: &mut egui::Ui) {
        let all: Vec<&String> = self
            .warnings
            .iter()
            .chain(self.result.iter().flat_map(|r| r.warnings.iter()))
            .collect();
        if all.is_empty() {
            return;
        }
        egui::CollapsingHeader::new(format!("Warnings ({})", all.len()))
            .id_salt("reconstruction warnings")
            .show(ui, |ui| {
                for w in all {
                    ui.label(RichText::new(w).color(ui.visuals().warn_fg_color));
                }
            });
    }
}

impl Workspace for ReconstructionWorkspace {
    fn title(&self) -> &'static str {
        "Reconstruction"
    }

    fn take_files(&mut self, ctx: &egui::Context, paths: &[PathBuf]) -> bool {
        let paths = paths.to_vec();
        self.load(ctx, move || paths);
        true
    }

    fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        self.poll(session);
        if !self.loading.is_empty() || self.reconstructing.busy() || self.fitting.busy() {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(50));
        }
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.heading("Measured sections");
            self.files_ui(ui, session);
            if self.rows.is_empty() {
                ui.label("No sections loaded yet.");
                return;
            }
            self.settings_ui(ui);
            self.sections_ui(ui);
            self.warnings_ui(ui);
            self.trace_plot(ui);
            ui.separator();
            ui.heading("Reconstructed surface");
            // Results beside the 3D view of the surface.
            ui.horizontal_top(|ui| {
                ui.vertical(|ui| {
                    ui.set_max_width(560.0);
                    self.results_ui(ui, session);
                });
                if self.result.is_some() {
                    ui.allocate_ui(egui::vec2(ui.available_width(), 300.0), |ui| self.view.ui(ui));
                }
            });
        });
    }
}
