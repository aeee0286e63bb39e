//! The dynamics workspace: set up a vehicle–track run (vehicle, track, speed, flat, input mode, impact
//! position, time step), run it on a worker with progress and cancel, and see its results: the table,
//! the force and displacement histories, an animation in step with the plots' cursor, and the track's
//! receptance. Plots export as PNG, SVG or CSV, the histories as a run CSV with the run's record.

mod animation;
mod plots;
mod setup;

use super::Workspace;
use super::export::export_figure;
use super::jobs::{Outcome, Task};
use super::run_request::RunRequest;
use super::session::{Level, Session};
use crate::dynamics::{
    DynamicsError, FlatInput, FlatSource, Receptance, RunOutput, Simulation, TrackParams, receptance,
};
use crate::io::figure::{Figure, FigureFormat};
use crate::io::run_export::write_run_csv;
use crate::io::run_record::RunInputs;
use crate::units::{ms_to_s, n_to_kn, s_to_ms, s_to_us};
use animation::{Animation, sample_at};
use egui::RichText;
use setup::Setup;
use std::f64::consts::PI;
use std::path::PathBuf;
use std::sync::Arc;

/// Samples of the tread's radius deviation kept for drawing the wheel (about 0.7 mm apart on a
/// 460 mm wheel).
const TREAD_SAMPLES: usize = 4096;
/// Band and resolution of the receptance plot.
const RECEPTANCE_HZ: (f64, f64, usize) = (20.0, 3000.0, 150);

/// A finished run with what it was run from.
pub struct Finished {
    pub sim: Simulation,
    pub description: String,
    /// What the run was made from, for its CSV.
    pub inputs: Arc<RunInputs>,
    pub output: Arc<RunOutput>,
    /// Radius deviation of the flat's section around the whole tread at equal angles, starting half a
    /// turn before the flat centre, m.
    pub tread: Vec<f64>,
    /// The largest of `tread`, m.
    pub tread_depth: f64,
}

impl Finished {
    fn new(started: Started, output: RunOutput) -> Self {
        let Started {
            sim,
            flat,
            description,
            inputs,
        } = started;
        let radius = sim.vehicle.wheel_radius;
        let tread: Vec<f64> = (0..TREAD_SAMPLES)
            .map(|k| {
                let s = radius * (2.0 * PI * k as f64 / TREAD_SAMPLES as f64 - PI);
                match &flat.source {
                    FlatSource::None => 0.0,
                    FlatSource::Geometry(g) => g.deviation(s, flat.lateral_offset),
                    FlatSource::Baseline(b) => b.value(s),
                }
            })
            .collect();
        let tread_depth = tread.iter().copied().fold(0.0, f64::max);
        Self {
            sim,
            description,
            inputs: Arc::new(inputs),
            output: Arc::new(output),
            tread,
            tread_depth,
        }
    }

    /// Index of the flat wheel in the histories.
    pub fn flat_wheel(&self) -> usize {
        2 * self.sim.run.flat_wheelset + self.sim.run.flat_side.index()
    }
}

/// What a run was started from.
struct Started {
    sim: Simulation,
    flat: FlatInput,
    description: String,
    inputs: RunInputs,
}

#[derive(Debug, Clone, PartialEq)]
enum Status {
    Idle,
    Running,
    Done,
    Cancelled,
    Failed(String),
}

type RunResult = Result<RunOutput, DynamicsError>;

pub struct DynamicsWorkspace {
    setup: Setup,
    run: Task<RunResult>,
    /// What the running computation was started from.
    pending: Option<Started>,
    last: Option<Finished>,
    status: Status,
    receptance: Task<Result<Receptance, DynamicsError>>,
    /// The track of the receptance being computed or last computed.
    receptance_for: Option<TrackParams>,
    /// The last receptance, with its track's name.
    receptance_result: Option<(String, Result<Receptance, String>)>,
    animation: Animation,
}

impl Default for DynamicsWorkspace {
    fn default() -> Self {
        Self {
            setup: Setup::default(),
            run: Task::default(),
            pending: None,
            last: None,
            status: Status::Idle,
            receptance: Task::default(),
            receptance_for: None,
            receptance_result: None,
            animation: Animation::default(),
        }
    }
}

impl DynamicsWorkspace {
    fn start(&mut self, ctx: &egui::Context, session: &mut Session) {
        let spec = self
            .setup
            .run_setup()
            .spec(&session.params, session.reconstruction.as_ref());
        let flat = match spec.input() {
            Ok(flat) => flat,
            Err(e) => return self.fail(session, e),
        };
        let description = self.setup.describe();
        self.pending = Some(Started {
            inputs: RunInputs::of(&spec, "explorer run", &description),
            sim: spec.sim.clone(),
            flat: flat.clone(),
            description,
        });
        self.run
            .start_controlled(ctx, move |control| spec.simulate(&flat, control));
        self.status = Status::Running;
    }

    /// Sets up and starts the run another tab asks for, on its flat's parameters (moved into the
    /// feasible domain, or kept, as the sliders do and say).
    fn open(&mut self, ctx: &egui::Context, session: &mut Session, request: &RunRequest) {
        if request.spec.params != session.params {
            session.set_params(request.spec.params);
        }
        let matched = self.setup.open(&request.spec);
        self.start(ctx, session);
        if !matched {
            session.inform(
                Level::Warning,
                "the run's vehicle or track is not the Dynamics tab's; it runs on the closest set-up",
            );
        }
    }

    fn poll(&mut self, session: &mut Session) {
        let Some(result) = self.run.poll() else { return };
        let pending = self.pending.take();
        match result {
            Ok(Ok(output)) => {
                let s = &output.summary;
                let text = format!(
                    "dynamics run done: P1 = {:.1} kN at {:.2} ms ({:.2} s wall time)",
                    n_to_kn(s.p1),
                    s_to_ms(s.p1_time),
                    s.wall
                );
                session.inform(Level::Info, text);
                if let Some(started) = pending {
                    self.last = Some(Finished::new(started, output));
                }
                self.animation.reset();
                self.status = Status::Done;
            }
            Ok(Err(DynamicsError::Cancelled)) => {
                session.inform(Level::Info, "dynamics run cancelled");
                self.status = Status::Cancelled;
            }
            Ok(Err(e)) => self.fail(session, e.to_string()),
            Err(e) => self.fail(session, e),
        }
    }

    fn fail(&mut self, session: &mut Session, message: String) {
        session.inform(Level::Error, format!("dynamics run failed: {message}"));
        self.status = Status::Failed(message);
    }

    fn receptance_done(&mut self, result: Result<Result<Receptance, DynamicsError>, String>) {
        let name = self.receptance_for.as_ref().map_or(String::new(), |t| t.name.clone());
        self.receptance_result = Some((name, result.and_then(|r| r.map_err(|e| e.to_string()))));
    }

    /// Keeps the receptance plot on the set-up's track: one computation at a time (it cannot be
    /// cancelled), started again when it ends if the track changed meanwhile.
    fn update_receptance(&mut self, ctx: &egui::Context) {
        let track = self.setup.track_params();
        if !self.receptance.busy() && self.receptance_for.as_ref() != Some(&track) {
            let t = track.clone();
            // The band ends at the highest rail mode where a track with few modes has it below 3 kHz.
            let (from, to, n) = RECEPTANCE_HZ;
            let to = to.min(crate::dynamics::receptance::highest_mode_hz(&t));
            self.receptance.start(ctx, move || receptance(&t, from, to, n));
            self.receptance_for = Some(track);
        }
    }

    fn run_bar(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        ui.horizontal(|ui| {
            if ui
                .button("Run")
                .on_hover_text("Simulate on a worker; a run still going is cancelled")
                .clicked()
            {
                self.start(ui.ctx(), session);
            }
            let running = self.run.busy();
            if ui
                .add_enabled(running && !self.run.cancelling(), egui::Button::new("Cancel"))
                .clicked()
            {
                self.run.cancel();
            }
            match (&self.status, self.run.progress()) {
                (Status::Running, Some(p)) => {
                    let text = if self.run.cancelling() {
                        "cancelling…".to_string()
                    } else {
                        format!("running {:.0} %", 100.0 * p)
                    };
                    ui.add(egui::ProgressBar::new(p as f32).desired_width(240.0).text(text));
                }
                (Status::Cancelled, _) => {
                    ui.label(RichText::new("run cancelled").color(ui.visuals().warn_fg_color));
                }
                (Status::Failed(message), _) => {
                    ui.label(RichText::new(format!("run failed: {message}")).color(ui.visuals().error_fg_color));
                }
                (Status::Done, _) => {
                    ui.label("run done");
                }
                _ => {}
            }
        });
    }

    fn results_table(ui: &mut egui::Ui, run: &Finished) {
        let s = &run.output.summary;
        let kn = |f: f64| format!("{:.2} kN", n_to_kn(f));
        egui::Grid::new("dynamics results")
            .num_columns(2)
            .striped(true)
            .show(ui, |ui| {
                let mut row = |name: &str, value: String, tip: &str| {
                    ui.label(name).on_hover_text(tip);
                    ui.label(value);
                    ui.end_row();
                };
                row(
                    "P1",
                    format!("{} at {:.3} ms", kn(s.p1), s_to_ms(s.p1_time)),
                    "Peak wheel–rail force of the flat wheel during the impact",
                );
                row("minimum force", kn(s.min_force), "Minimum force of the flat wheel");
                row(
                    "contact loss",
                    format!("{:.3} ms", s_to_ms(s.contact_loss)),
                    "Total time the flat wheel is off the rail",
                );
                row(
                    "static load",
                    kn(s.static_load),
                    "Static load of the flat wheel, from the equilibrium",
                );
                row("P2", kn(s.p2), "Peak of the low-passed force");
                row(
                    "P2, Jenkins",
                    s.p2_jenkins.map_or("–".into(), kn),
                    "Jenkins' formula for the flat's equivalent dip angle",
                );
                row(
                    "dip angle 2α",
                    format!("{:.2} mrad", s.dip_angle * 1e3),
                    "Total equivalent dip angle of the flat",
                );
                row(
                    "contact section moves",
                    format!("{:.2} mm", s.contact_shift * 1e3),
                    "Largest sideways move of the flat wheel's contact section over the flat",
                );
                row("Hertz coefficient G", format!("{:.3e} m/N^(2/3)", s.hertz_g), "");
                row("degrees of freedom", s.dofs.to_string(), "");
                row("steps", s.steps.to_string(), "");
                row(
                    "time step",
                    format!("{:.2} µs (limit {:.2} µs)", s_to_us(s.dt), s_to_us(s.dt_limit)),
                    "The step used and the stability limit estimated before the run",
                );
                row("simulated", format!("{:.2} ms", s_to_ms(s.simulated)), "");
                row("wall time", format!("{:.3} s", s.wall), "");
            });
        // What the run warns of (a section beside the flat, too few rail modes) stays beside its figures.
        for w in &s.warnings {
            ui.colored_label(ui.visuals().warn_fg_color, format!("⚠ {w}"));
        }
    }

    fn export_buttons(ui: &mut egui::Ui, session: &mut Session, what: &str, figure: impl FnOnce() -> Figure) {
        if ui
            .button(format!("Export {what}"))
            .on_hover_text("To the export file (set under Exports): .png, .svg or .csv")
            .clicked()
        {
            export_figure(session, figure(), PathBuf::from(&session.settings.export_path));
        }
    }

    fn export_histories(session: &mut Session, run: &Finished) {
        let path = PathBuf::from(&session.settings.export_path);
        if FigureFormat::from_path(&path) != Some(FigureFormat::Csv) {
            let text = format!("run data is written as CSV: {} does not end in .csv", path.display());
            return session.inform(Level::Error, text);
        }
        let (inputs, output) = (run.inputs.clone(), run.output.clone());
        session.jobs.spawn("export run", move || {
            match write_run_csv(&path, &inputs, &output.histories) {
                Ok(()) => Outcome::Wrote(path),
                Err(e) => Outcome::Failed(e.to_string()),
            }
        });
    }

    fn run_ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        let Some(run) = &self.last else {
            ui.label("No run yet: set it up and press Run.");
            return;
        };
        ui.label(RichText::new(&run.description).strong());
        let h = &run.output.histories;
        let end = h.time.last().copied().unwrap_or(0.0);
        ui.horizontal_top(|ui| {
            ui.vertical(|ui| {
                ui.set_max_width(340.0);
                Self::results_table(ui, run);
            });
            ui.vertical(|ui| {
                self.animation.controls(ui, end);
                self.animation.draw(ui, run);
            });
        });
        let i = sample_at(&h.time, self.animation.time);
        if let Some(&t) = h.time.get(i) {
            let force = h.wheel_force[run.flat_wheel()][i];
            ui.label(format!(
                "cursor at t = {:.3} ms: flat wheel force {:.1} kN",
                s_to_ms(t),
                n_to_kn(force)
            ));
        }
        let cursor = Some(s_to_ms(self.animation.time));
        let force = plots::force_figure(run);
        if let Some(t_ms) = plots::show(ui, "wheel-rail force plot", &force, cursor) {
            self.animation.time = ms_to_s(t_ms).clamp(0.0, end);
        }
        let displacement = plots::displacement_figure(run);
        if let Some(t_ms) = plots::show(ui, "displacement plot", &displacement, cursor) {
            self.animation.time = ms_to_s(t_ms).clamp(0.0, end);
        }
        ui.horizontal_wrapped(|ui| {
            Self::export_buttons(ui, session, "force plot", || force);
            Self::export_buttons(ui, session, "displacement plot", || displacement);
            if ui
                .button("Export run data")
                .on_hover_text("Every time history as one CSV table, with the run's inputs on top, to the export file")
                .clicked()
            {
                Self::export_histories(session, run);
            }
            ui.label(RichText::new(format!("export file: {}", session.settings.export_path)).small());
        });
    }

    /// The receptance section; computed only while it is open.
    fn receptance_ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        egui::CollapsingHeader::new("Track receptance")
            .id_salt("dynamics receptance")
            .show(ui, |ui| {
                self.update_receptance(ui.ctx());
                self.receptance_plot(ui, session);
            });
    }

    fn receptance_plot(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        if self.receptance.busy() {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label("computing the receptance of the track as set…");
            });
        }
        match &self.receptance_result {
            None => {}
            Some((_, Err(e))) => {
                ui.label(RichText::new(format!("receptance failed: {e}")).color(ui.visuals().error_fg_color));
            }
            Some((track, Ok(r))) => {
                ui.label(format!(
                    "pinned–pinned {:.0} Hz, static flexibility {:.3e} m/N",
                    r.pinned_pinned_hz, r.static_flexibility
                ));
                let figure = plots::receptance_figure(r, track);
                plots::show(ui, "receptance plot", &figure, None);
                Self::export_buttons(ui, session, "receptance plot", || figure);
            }
        }
    }
}

impl Workspace for DynamicsWorkspace {
    fn title(&self) -> &'static str {
        "Dynamics"
    }

    fn sync(&mut self, ctx: &egui::Context, session: &mut Session) -> bool {
        self.setup.follow(&session.simulation);
        let request = session.run_request.take();
        if let Some(request) = &request {
            self.open(ctx, session, request);
        }
        session.dynamics_setup = self.setup.run_setup();
        request.is_some()
    }

    fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        self.poll(session);
        if let Some(result) = self.receptance.poll() {
            self.receptance_done(result);
        }
        if self.run.busy() || self.receptance.busy() {
            // The progress bar moves and the answers arrive even if nothing else does.
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(50));
        }
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.heading("Vehicle–track dynamics");
            egui::CollapsingHeader::new("Set-up")
                .id_salt("dynamics set-up")
                .default_open(true)
                .show(ui, |ui| {
                    self.setup
                        .ui(ui, session.model.surface.half_width(), session.reconstruction.is_some())
                });
            self.run_bar(ui, session);
            ui.separator();
            self.run_ui(ui, session);
            ui.separator();
            self.receptance_ui(ui, session);
        });
    }
}
