//! The Contact workspace: the wheel on its rail with the contact points at a lateral displacement, the
//! rolling-radius difference Δr(y), and the contact positions per rolling step over the current flat
//! (the paper's Fig. 13); and the pressure of the patch over the flat ([`pressure`]). Everything is
//! computed by the contact library on worker threads; the panel only draws the answer for the request it
//! matches.

mod pair;
mod pressure;

use super::jobs::{Worker, waker};
use super::session::Session;
use super::workspace::Workspace;
use crate::contact::conicity::{equivalent_conicity, half_contact_distance, interpolate_delta_r, sweep};
use crate::contact::jump::{JumpOptions, roll_over_flat};
use crate::contact::search::{Side, wheel_outline};
use crate::contact::{ContactError, SearchOptions, Standard, solve};
use crate::geometry::{FlatParams, FlatSurface};
use crate::units::{m_to_mm, mm_to_m};
use egui::Color32;
use egui_plot::{Legend, Line, Plot, Points, VLine};
use pair::pair;

const WHEELS: [Standard; 3] = [Standard::Lmb10, Standard::Lma, Standard::S1002];
const RAILS: [Standard; 2] = [Standard::Chn60, Standard::Uic60E1];
/// Lateral displacements of the Δr curve, mm.
const SWEEP_MM: (f64, f64, f64) = (-10.0, 10.0, 0.25);
/// Amplitude of the equivalent conicity, mm.
const AMPLITUDE_MM: f64 = 3.0;
/// Every this many grid points (0.05 mm apart) are drawn.
const DRAW_EVERY: usize = 10;

/// What the panel asks for; a new answer is computed whenever this changes.
#[derive(Debug, Clone, PartialEq)]
struct Request {
    wheel: Standard,
    rail: Standard,
    lateral_mm: f64,
    tolerance_um: f64,
    params: FlatParams,
}

/// The answer, in the units it is drawn in (mm).
struct View {
    rail: Vec<[f64; 2]>,
    wheel: Vec<[f64; 2]>,
    contacts: Vec<[f64; 2]>,
    summary: String,
    delta_r: Vec<[f64; 2]>,
    conicity: Option<f64>,
    right_steps: Vec<[f64; 2]>,
    left_steps: Vec<[f64; 2]>,
    jump: String,
}

fn points(v: impl IntoIterator<Item = (f64, f64)>) -> Vec<[f64; 2]> {
    v.into_iter().map(|(a, b)| [m_to_mm(a), m_to_mm(b)]).collect()
}

fn compute(r: &Request) -> Result<View, ContactError> {
    let (wheelset, track) = pair(r.wheel, r.rail, r.params.wheel_radius)?;
    let search = SearchOptions::default();
    let c = solve(&wheelset, &track, mm_to_m(r.lateral_mm), &search)?;
    let mut contacts = vec![[m_to_mm(c.right.side_u), m_to_mm(c.right.side_z)]];
    contacts.extend(c.right_second.map(|s| [m_to_mm(s.side_u), m_to_mm(s.side_z)]));
    let two_point = if c.right_second.is_some() {
        ", two-point contact"
    } else {
        ""
    };
    let summary = format!(
        "lateral {} mm: right wheel y {:.2} mm, rail y {:.2} mm, contact angle {:.2}°{two_point}; \
         left wheel y {:.2} mm; Δr = {:.4} mm",
        r.lateral_mm,
        m_to_mm(c.right.wheel_y),
        m_to_mm(c.right.rail_y),
        c.right.contact_angle.to_degrees(),
        m_to_mm(c.left.wheel_y),
        m_to_mm(c.rolling_radius_difference()),
    );
    let (a, b, step) = SWEEP_MM;
    let curve = sweep(&wheelset, &track, mm_to_m(a), mm_to_m(b), mm_to_m(step), &search)?;
    let centred = solve(&wheelset, &track, 0.0, &search)?;
    let conicity = equivalent_conicity(
        interpolate_delta_r(&curve),
        mm_to_m(AMPLITUDE_MM),
        half_contact_distance(&centred, &wheelset),
        wheelset.options.radius,
    )
    .map(|g| g.conicity);
    let flat = FlatSurface::new(&r.params)?;
    let options = JumpOptions {
        tolerance: r.tolerance_um * 1e-6,
        ..JumpOptions::default()
    };
    let jump = roll_over_flat(&wheelset, &track, &flat, &options, &search)?;
    let jump_text = match (jump.jump_start_step, jump.jump_end_step) {
        (Some(s), Some(e)) => format!(
            "jump: steps {s}–{e} of {}, {} steps ({:.1} mm of rolling)",
            options.steps,
            jump.duration_steps(),
            m_to_mm(jump.duration_length())
        ),
        _ => format!("jump: none in {} steps at this tolerance", options.steps),
    };
    Ok(View {
        rail: points(track.placed.points().step_by(DRAW_EVERY)),
        wheel: points(wheel_outline(&wheelset, &track, Side::Right, &c, DRAW_EVERY)),
        contacts,
        summary,
        delta_r: points(curve.iter().map(|c| (c.lateral, c.rolling_radius_difference()))),
        conicity,
        right_steps: jump
            .steps
            .iter()
            .map(|s| [s.step as f64, m_to_mm(s.right_wheel_y)])
            .collect(),
        left_steps: jump
            .steps
            .iter()
            .map(|s| [s.step as f64, m_to_mm(s.left_wheel_y)])
            .collect(),
        jump: jump_text,
    })
}

/// What the workspace shows below its controls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Page {
    Profiles,
    Pressure,
}

pub struct ContactWorkspace {
    page: Page,
    pressure: pressure::PressurePanel,
    wheel: Standard,
    rail: Standard,
    lateral_mm: f64,
    tolerance_um: f64,
    shown: Option<(Request, Result<View, String>)>,
    /// The request the worker computes.
    pending: Option<Request>,
    worker: Worker<Result<View, String>>,
}

impl Default for ContactWorkspace {
    fn default() -> Self {
        Self {
            page: Page::Profiles,
            pressure: pressure::PressurePanel::default(),
            wheel: Standard::Lmb10,
            rail: Standard::Chn60,
            lateral_mm: 0.0,
            tolerance_um: JumpOptions::default().tolerance * 1e6,
            shown: None,
            pending: None,
            worker: Worker::new("the contact computation"),
        }
    }
}

impl ContactWorkspace {
    fn request(&self, session: &Session) -> Request {
        Request {
            wheel: self.wheel,
            rail: self.rail,
            lateral_mm: self.lateral_mm,
            tolerance_um: self.tolerance_um,
            params: session.params,
        }
    }

    /// Starts a computation when the request changed (the newest request wins), and takes a finished one.
    fn update(&mut self, ctx: &egui::Context, request: Request) {
        if let Some(result) = self.worker.poll()
            && let Some(req) = self.pending.take()
        {
            self.shown = Some((req, result.and_then(|view| view)));
        }
        let wanted = |r: Option<&Request>| r == Some(&request);
        if wanted(self.shown.as_ref().map(|s| &s.0)) || wanted(self.pending.as_ref()) {
            return;
        }
        let req = request.clone();
        self.worker
            .start(waker(ctx), move |_| compute(&req).map_err(|e| e.to_string()));
        self.pending = Some(request);
    }

    fn roll_request(&mut self, session: &Session) -> pressure::RollRequest {
        pressure::RollRequest {
            wheel: self.wheel,
            rail: self.rail,
            lateral_mm: self.lateral_mm,
            load_kn: self.pressure.load_kn(session),
            params: session.params,
        }
    }

    fn controls(&mut self, ui: &mut egui::Ui, session: &Session) {
        ui.horizontal(|ui| {
            ui.selectable_value(&mut self.page, Page::Profiles, "Profiles and jump");
            ui.selectable_value(&mut self.page, Page::Pressure, "Pressure over the flat");
        });
        ui.horizontal_wrapped(|ui| {
            let pick = |ui: &mut egui::Ui, id: &str, label: &str, value: &mut Standard, options: &[Standard]| {
                let label = ui.label(label);
                egui::ComboBox::from_id_salt(id)
                    .selected_text(value.name())
                    .show_ui(ui, |ui| {
                        for &s in options {
                            ui.selectable_value(value, s, s.name());
                        }
                    })
                    .response
                    .labelled_by(label.id);
            };
            pick(ui, "contact wheel", "Wheel", &mut self.wheel, &WHEELS);
            pick(ui, "contact rail", "Rail", &mut self.rail, &RAILS);
            ui.add(
                egui::Slider::new(&mut self.lateral_mm, -12.0..=12.0)
                    .text("lateral displacement")
                    .suffix(" mm")
                    .step_by(0.1),
            );
            ui.add(
                egui::Slider::new(&mut self.tolerance_um, 0.1..=100.0)
                    .logarithmic(true)
                    .text("search tolerance")
                    .suffix(" µm"),
            );
            if self.page == Page::Pressure {
                self.pressure.load_control(ui, session);
            }
        });
    }
}

impl Workspace for ContactWorkspace {
    fn title(&self) -> &'static str {
        "Contact"
    }

    fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        self.controls(ui, session);
        self.update(ui.ctx(), self.request(session));
        if self.page == Page::Pressure {
            let request = self.roll_request(session);
            self.pressure.update(ui.ctx(), request);
        }
        let busy = self.worker.busy() || (self.page == Page::Pressure && self.pressure.busy());
        if busy {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(50));
        }
        ui.horizontal(|ui| {
            if busy {
                ui.spinner();
            }
            ui.label(format!(
                "{} on {}, gauge 1435 mm at 14 mm, cant 1:40, back-to-back 1353 mm, wheel radius {:.0} mm",
                self.wheel.name(),
                self.rail.name(),
                m_to_mm(session.params.wheel_radius)
            ));
        });
        let Some((_, result)) = &self.shown else {
            return;
        };
        let view = match result {
            Ok(v) => v,
            Err(e) => {
                ui.colored_label(ui.visuals().error_fg_color, e);
                return;
            }
        };
        ui.label(&view.summary);
        let conicity = view.conicity.map_or("n/a".to_string(), |g| format!("{g:.4}"));
        ui.label(format!(
            "equivalent conicity at {AMPLITUDE_MM} mm: {conicity}; {}",
            view.jump
        ));
        if self.page == Page::Pressure {
            self.pressure.ui(ui);
            return;
        }
        let height = ((ui.available_height() - 20.0) / 2.0).max(160.0);
        Plot::new("contact profiles")
            .height(height)
            .data_aspect(1.0)
            .legend(Legend::default())
            .x_axis_label("u from track centre (mm)")
            .y_axis_label("z (mm)")
            .show(ui, |p| {
                p.line(Line::new("rail", view.rail.clone()).color(Color32::GRAY).width(2.0));
                p.line(
                    Line::new("wheel", view.wheel.clone())
                        .color(Color32::from_rgb(31, 119, 180))
                        .width(2.0),
                );
                p.points(
                    Points::new("contact", view.contacts.clone())
                        .radius(5.0)
                        .color(Color32::from_rgb(214, 39, 40)),
                );
            });
        ui.columns(2, |cols| {
            Plot::new("contact delta r")
                .height(height)
                .legend(Legend::default())
                .x_axis_label("lateral displacement (mm)")
                .y_axis_label("Δr (mm)")
                .show(&mut cols[0], |p| {
                    p.line(Line::new("Δr", view.delta_r.clone()).width(2.0));
                    p.vline(VLine::new("current", self.lateral_mm));
                });
            Plot::new("contact over flat")
                .height(height)
                .legend(Legend::default())
                .x_axis_label("rolling step")
                .y_axis_label("contact y on the wheel (mm)")
                .show(&mut cols[1], |p| {
                    p.line(Line::new("right wheel (flat)", view.right_steps.clone()).width(2.0));
                    p.line(Line::new("left wheel", view.left_steps.clone()).width(2.0));
                });
        });
    }
}
