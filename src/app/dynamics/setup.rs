//! What a run is set up from: vehicle, track, speed, flat source, input mode, impact position and the
//! solver's step, on top of the session's dynamics (from the last preset loaded), and how they become
//! the engine's [`Simulation`] and [`FlatInput`] and the run's record.

use crate::app::run_request::{RunRequest, RunSetup};
use crate::dynamics::{
    FlatInput, FlatSource, HertzCoefficient, ImpactPosition, InputMode, SectionRule, Simulation, TrackParams,
    VehicleKind,
};
use crate::geometry::baselines::{Baseline, MODEL_NAMES};
use crate::geometry::{FlatParams, FlatSurface};
use crate::io::preset::Preset;
use crate::io::run_record::{FlatRecord, RunInputs};
use crate::reconstruction::pipeline::Reconstruction;
use crate::units::{m_to_mm, mm_to_m, ms_to_s, s_to_ms, s_to_us, us_to_s};
use egui::DragValue;
use std::sync::Arc;

/// The preset's track or a built-in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackChoice {
    Preset,
    Slab,
    Ballasted,
}

fn vehicle_name(kind: VehicleKind) -> &'static str {
    match kind {
        VehicleKind::Full => "full vehicle (CRH3C)",
        VehicleKind::SingleWheelset => "single wheelset",
        VehicleKind::UnsprungWheelset => "unsprung wheelset",
    }
}

/// Where the flat comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlatChoice {
    /// The analytical model at the sliders' parameters.
    Current,
    /// A Table 1 model of the same depth (one of `MODEL_NAMES`).
    Model(&'static str),
    /// The Reconstruction tab's surface.
    Reconstruction,
    /// A smooth wheel.
    None,
}

impl FlatChoice {
    pub fn name(self) -> String {
        match self {
            FlatChoice::Current => "current parameters".into(),
            FlatChoice::Model(name) => format!("Table 1: {name}"),
            FlatChoice::Reconstruction => "the current reconstruction".into(),
            FlatChoice::None => "no flat (smooth wheel)".into(),
        }
    }
}

/// Where the impact lands, as the user picks it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ImpactChoice {
    Support,
    Midspan,
    Fraction,
}

pub struct Setup {
    /// The session's dynamics the fields were last filled from.
    base: Simulation,
    pub track: TrackChoice,
    pub vehicle: VehicleKind,
    pub speed_kmh: f64,
    pub flat: FlatChoice,
    pub mode: InputMode,
    impact: ImpactChoice,
    /// Fraction of the span after a support, for [`ImpactChoice::Fraction`].
    impact_fraction: f64,
    /// Lateral position of the section under the contact, mm.
    lateral_mm: f64,
    /// The section follows the contact point of the profiles (else it is `lateral_mm`).
    pub follow_contact: bool,
    pub hertz: HertzCoefficient,
    dt_us: f64,
    /// Length of the modelled rails, m.
    track_length: f64,
    modes: usize,
    after_impact_ms: f64,
}

impl Default for Setup {
    fn default() -> Self {
        let mut setup = Self {
            base: Simulation::default(),
            track: TrackChoice::Preset,
            vehicle: VehicleKind::Full,
            speed_kmh: 100.0,
            flat: FlatChoice::Current,
            mode: InputMode::default(),
            impact: ImpactChoice::Midspan,
            impact_fraction: 0.25,
            lateral_mm: 0.0,
            follow_contact: false,
            hertz: HertzCoefficient::Conical,
            dt_us: 0.0,
            track_length: 0.0,
            modes: 0,
            after_impact_ms: 0.0,
        };
        setup.fill();
        setup
    }
}

impl Setup {
    /// Takes the fields from `base` (the session's dynamics) when it changed, e.g. by loading a preset.
    pub fn follow(&mut self, base: &Simulation) {
        if &self.base != base {
            self.base = base.clone();
            self.fill();
        }
    }

    fn fill(&mut self) {
        let base = self.base.clone();
        self.fill_from(&base);
    }

    /// Takes the fields from `sim`, whose track is the base's or a built-in (with its own length and
    /// modes).
    fn fill_from(&mut self, b: &Simulation) {
        let rails = |t: TrackParams| TrackParams {
            length: b.track.length,
            modes: b.track.modes,
            ..t
        };
        self.track = if rails(TrackParams::slab()) == b.track && rails(self.base.track.clone()) != b.track {
            TrackChoice::Slab
        } else if rails(TrackParams::ballasted()) == b.track && rails(self.base.track.clone()) != b.track {
            TrackChoice::Ballasted
        } else {
            TrackChoice::Preset
        };
        self.vehicle = b.vehicle.kind;
        self.dt_us = s_to_us(b.solver.dt);
        self.track_length = b.track.length;
        self.modes = b.track.modes;
        self.after_impact_ms = s_to_ms(b.run.after_impact);
        self.follow_contact = b.contact.section == SectionRule::ContactPoint;
        self.hertz = b.contact.hertz;
        (self.impact, self.impact_fraction) = match b.run.impact_at {
            ImpactPosition::Support => (ImpactChoice::Support, self.impact_fraction),
            ImpactPosition::Midspan => (ImpactChoice::Midspan, self.impact_fraction),
            ImpactPosition::Fraction { fraction } => (ImpactChoice::Fraction, fraction),
        };
    }

    fn track_name(&self, choice: TrackChoice) -> String {
        match choice {
            TrackChoice::Preset => format!("preset: {}", self.base.track.name),
            TrackChoice::Slab => "slab track (built-in)".into(),
            TrackChoice::Ballasted => "ballasted track (built-in)".into(),
        }
    }

    /// What the other tabs read of this set-up.
    pub fn run_setup(&self) -> RunSetup {
        RunSetup {
            sim: self.simulation(),
            mode: self.mode,
            lateral_offset: mm_to_m(self.lateral_mm),
        }
    }

    /// Sets up the run `request` asks for. False when its vehicle or track is not one this set-up can
    /// make from the session's dynamics (the run then uses the closest it can).
    pub fn open(&mut self, request: &RunRequest) -> bool {
        if self.simulation() != request.setup.sim {
            self.fill_from(&request.setup.sim);
        }
        self.speed_kmh = request.speed_kmh;
        self.flat = request.flat;
        self.mode = request.setup.mode;
        // Through mm and back only when it moved: the field keeps its typed value.
        if mm_to_m(self.lateral_mm) != request.setup.lateral_offset {
            self.lateral_mm = m_to_mm(request.setup.lateral_offset);
        }
        self.simulation() == request.setup.sim
    }

    /// The run's parameters: the defaults with this setup's choices.
    pub fn simulation(&self) -> Simulation {
        let mut sim = self.base.clone();
        sim.vehicle.kind = self.vehicle;
        sim.track = self.track_params();
        sim.solver.dt = us_to_s(self.dt_us);
        sim.run.after_impact = ms_to_s(self.after_impact_ms);
        sim.contact.section = if self.follow_contact {
            SectionRule::ContactPoint
        } else {
            SectionRule::Fixed
        };
        sim.contact.hertz = self.hertz;
        sim.run.impact_at = match self.impact {
            ImpactChoice::Support => ImpactPosition::Support,
            ImpactChoice::Midspan => ImpactPosition::Midspan,
            ImpactChoice::Fraction => ImpactPosition::Fraction {
                fraction: self.impact_fraction,
            },
        };
        sim
    }

    /// The track the run and the receptance use.
    pub fn track_params(&self) -> TrackParams {
        let track = match self.track {
            TrackChoice::Preset => self.base.track.clone(),
            TrackChoice::Slab => TrackParams::slab(),
            TrackChoice::Ballasted => TrackParams::ballasted(),
        };
        TrackParams {
            length: self.track_length,
            modes: self.modes,
            ..track
        }
    }

    /// The flat as the engine takes it, made from the current flat `surface` (or the session's
    /// `reconstruction`; without one that choice is a smooth wheel, and the set-up no longer offers it).
    pub fn flat_input(&self, surface: &FlatSurface, reconstruction: Option<&Arc<Reconstruction>>) -> FlatInput {
        let source = match self.flat {
            FlatChoice::Current => FlatSource::Geometry(Arc::new(*surface)),
            FlatChoice::Reconstruction => match reconstruction {
                Some(r) => FlatSource::Geometry(r.clone()),
                None => FlatSource::None,
            },
            FlatChoice::Model(name) => {
                Baseline::comparable(name, surface).map_or(FlatSource::None, FlatSource::Baseline)
            }
            FlatChoice::None => FlatSource::None,
        };
        FlatInput {
            source,
            mode: self.mode,
            lateral_offset: mm_to_m(self.lateral_mm),
        }
    }

    /// What a run of this set-up records, for its CSV: `sim` and the flat `params` as a preset.
    pub fn record(&self, params: &FlatParams, sim: &Simulation) -> RunInputs {
        let preset = Preset::new("explorer run", &self.describe(), params).with_simulation(sim);
        RunInputs {
            wheelflat_version: RunInputs::this_version(),
            preset,
            flat: match self.flat {
                FlatChoice::Current => FlatRecord::Model,
                FlatChoice::Model(name) => FlatRecord::Baseline { model: name.into() },
                FlatChoice::Reconstruction => FlatRecord::Reconstruction,
                FlatChoice::None => FlatRecord::None,
            },
            input: self.mode,
            section_mm: self.lateral_mm,
            speed_kmh: self.speed_kmh,
        }
    }

    /// One line naming the run's vehicle, track, speed and flat.
    pub fn describe(&self) -> String {
        format!(
            "{} on {}, {:.0} km/h, flat: {}",
            vehicle_name(self.vehicle),
            self.track_params().name,
            self.speed_kmh,
            self.flat.name()
        )
    }

    /// The settings grid; `half_width` of the current flat bounds the lateral section (m).
    pub fn ui(&mut self, ui: &mut egui::Ui, half_width: f64, has_reconstruction: bool) {
        if !has_reconstruction && self.flat == FlatChoice::Reconstruction {
            self.flat = FlatChoice::Current;
        }
        let vehicles = [
            VehicleKind::Full,
            VehicleKind::SingleWheelset,
            VehicleKind::UnsprungWheelset,
        ]
        .map(|k| (k, vehicle_name(k).to_string()));
        let tracks = [TrackChoice::Preset, TrackChoice::Slab, TrackChoice::Ballasted].map(|t| (t, self.track_name(t)));
        let mut flats = vec![FlatChoice::Current];
        flats.extend(MODEL_NAMES.iter().map(|&n| FlatChoice::Model(n)));
        if has_reconstruction {
            flats.push(FlatChoice::Reconstruction);
        }
        flats.push(FlatChoice::None);
        let flats: Vec<(FlatChoice, String)> = flats.into_iter().map(|f| (f, f.name())).collect();
        egui::Grid::new("dynamics setup")
            .num_columns(2)
            .striped(true)
            .show(ui, |ui| {
                row(
                    ui,
                    "Vehicle",
                    "Full: car body, two bogies, four wheelsets. Single: one wheelset under half a bogie frame. \
                 Unsprung: the wheelset alone with the static axle load.",
                    |ui| combo(ui, "dynamics vehicle", &mut self.vehicle, &vehicles),
                );
                row(
                    ui,
                    "Track",
                    "The last preset's track, or a built-in: slab (the paper's Table A2) or ballasted (Zhai's \
                 standard set). Rail length and modes below apply to each.",
                    |ui| combo(ui, "dynamics track", &mut self.track, &tracks),
                );
                row(ui, "Speed", "", |ui| {
                    ui.add(DragValue::new(&mut self.speed_kmh).range(1.0..=500.0).suffix(" km/h"))
                });
                row(
                    ui,
                    "Flat",
                    "The flat model at the sliders, or a Table 1 model of the same depth.",
                    |ui| combo(ui, "dynamics flat", &mut self.flat, &flats),
                );
                row(ui, "Input", "", |ui| {
                    ui.horizontal(|ui| {
                        ui.radio_value(&mut self.mode, InputMode::RadiusDeviation, "radius deviation")
                            .on_hover_text("The radius deviation of the section under the contact, as the paper does.");
                        ui.radio_value(&mut self.mode, InputMode::Trajectory, "wheel-centre trajectory")
                            .on_hover_text(
                                "The lowest point of the rotated profile on a flat rail: sharp edges pivot.",
                            );
                        ui.radio_value(&mut self.mode, InputMode::MultiStrip, "multi-strip")
                            .on_hover_text(
                                "The normal contact spread over strips across the tread (profiles of the \
                                 preset), each with its own section's radius deviation.",
                            );
                        ui.radio_value(&mut self.mode, InputMode::HalfSpace, "half-space")
                            .on_hover_text(
                                "The non-Hertzian normal contact on the elastic half-space over the whole \
                                 patch (profiles of the preset), tabulated once per flat.",
                            );
                    })
                    .response
                });
                row(
                    ui,
                    "Lateral section",
                    "The section under the contact: fixed (0: the centre section), or the one under the \
                     contact point of the wheel and rail profiles, which jumps sideways over the flat.",
                    |ui| {
                        ui.horizontal(|ui| {
                            ui.checkbox(&mut self.follow_contact, "follow the contact point");
                            if !self.follow_contact {
                                let range = 0.0..=m_to_mm(half_width).max(0.0);
                                ui.add(
                                    DragValue::new(&mut self.lateral_mm)
                                        .range(range)
                                        .speed(0.1)
                                        .suffix(" mm"),
                                );
                            }
                        })
                        .response
                    },
                );
                row(
                    ui,
                    "Hertz coefficient",
                    "Zhai's formulas, or Hertz's elliptical contact from the profiles' curvatures at the \
                     contact point (it follows the contact point when the section does).",
                    |ui| {
                        ui.horizontal(|ui| {
                            ui.radio_value(&mut self.hertz, HertzCoefficient::Conical, "conical");
                            ui.radio_value(&mut self.hertz, HertzCoefficient::Worn, "worn");
                            ui.radio_value(&mut self.hertz, HertzCoefficient::Profiles, "from the profiles");
                        })
                        .response
                    },
                );
                row(
                    ui,
                    "Impact at",
                    "Where the flat's trailing end lands, relative to the rail supports.",
                    |ui| {
                        ui.horizontal(|ui| {
                            ui.radio_value(&mut self.impact, ImpactChoice::Support, "support");
                            ui.radio_value(&mut self.impact, ImpactChoice::Midspan, "mid-span");
                            ui.radio_value(&mut self.impact, ImpactChoice::Fraction, "fraction of span");
                            if self.impact == ImpactChoice::Fraction {
                                let label = ui.label("Impact fraction");
                                ui.add(DragValue::new(&mut self.impact_fraction).range(0.0..=1.0).speed(0.01))
                                    .labelled_by(label.id);
                            }
                        })
                        .response
                    },
                );
                row(
                    ui,
                    "Time step",
                    "Refused above the model's stability limit, which the results report.",
                    |ui| {
                        ui.add(
                            DragValue::new(&mut self.dt_us)
                                .range(0.1..=200.0)
                                .speed(0.1)
                                .suffix(" µs"),
                        )
                    },
                );
                row(
                    ui,
                    "Rail length",
                    "Length of the modelled rails; the vehicle runs in the middle.",
                    |ui| ui.add(DragValue::new(&mut self.track_length).range(2.0..=400.0).suffix(" m")),
                );
                row(ui, "Rail modes", "Bending modes per rail.", |ui| {
                    ui.add(DragValue::new(&mut self.modes).range(4..=2000))
                });
                row(
                    ui,
                    "After impact",
                    "Simulated time after the flat has passed the contact (the decay of the impact).",
                    |ui| {
                        ui.add(
                            DragValue::new(&mut self.after_impact_ms)
                                .range(1.0..=1000.0)
                                .suffix(" ms"),
                        )
                    },
                );
            });
    }
}

/// One row of the grid: `name`, and the widget `add` puts beside it, named by it (for screen readers
/// and tests) and explained by `tip`.
fn row(ui: &mut egui::Ui, name: &str, tip: &str, add: impl FnOnce(&mut egui::Ui) -> egui::Response) {
    let label = ui.label(name);
    let response = add(ui).labelled_by(label.id);
    if !tip.is_empty() {
        response.on_hover_text(tip);
    }
    ui.end_row();
}

/// A combo box choosing `value` among `options` (value, shown name).
fn combo<T: PartialEq + Copy>(ui: &mut egui::Ui, id: &str, value: &mut T, options: &[(T, String)]) -> egui::Response {
    let selected = options.iter().find(|(v, _)| v == value).map_or("", |(_, n)| n.as_str());
    egui::ComboBox::from_id_salt(id)
        .selected_text(selected)
        .show_ui(ui, |ui| {
            for (v, name) in options {
                ui.selectable_value(value, *v, name.as_str());
            }
        })
        .response
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{TrackParams, VehicleKind};

    fn request(sim: Simulation) -> RunRequest {
        RunRequest {
            setup: RunSetup {
                sim,
                mode: InputMode::Trajectory,
                lateral_offset: 0.0,
            },
            speed_kmh: 160.0,
            params: FlatParams::default(),
            flat: FlatChoice::Model("haversine"),
        }
    }

    #[test]
    fn a_request_sets_up_its_run() {
        let mut setup = Setup::default();
        let mut sim = Simulation::default();
        sim.vehicle.kind = VehicleKind::SingleWheelset;
        sim.track = TrackParams {
            length: 30.0,
            modes: 100,
            ..TrackParams::ballasted()
        };
        sim.solver.dt = 1e-5;
        sim.run.impact_at = ImpactPosition::Fraction { fraction: 0.3 };
        let asked = request(sim);
        assert!(setup.open(&asked));
        assert_eq!(setup.run_setup(), asked.setup);
        assert_eq!(setup.track, TrackChoice::Ballasted);
        assert_eq!((setup.speed_kmh, setup.flat), (160.0, FlatChoice::Model("haversine")));
        // Back to the session's dynamics, as a study's point asks.
        assert!(setup.open(&request(Simulation::default())));
        assert_eq!(setup.simulation(), Simulation::default());
        assert_eq!(setup.track, TrackChoice::Preset);
    }

    #[test]
    fn a_vehicle_the_set_up_cannot_make_is_reported() {
        let mut sim = Simulation::default();
        sim.vehicle.wheel_radius = 0.5;
        assert!(!Setup::default().open(&request(sim)));
    }
}
