//! What a run is set up from: vehicle, track, speed, flat source, input mode, impact position and the
//! solver's step, and how they become the engine's [`Simulation`] and [`FlatInput`].

use crate::dynamics::{FlatInput, FlatSource, ImpactPosition, InputMode, Simulation, TrackParams, VehicleKind};
use crate::geometry::FlatSurface;
use crate::geometry::baselines::{Baseline, MODEL_NAMES};
use crate::units::{m_to_mm, mm_to_m, ms_to_s, s_to_ms, s_to_us, us_to_s};
use egui::DragValue;
use std::sync::Arc;

/// The track built-ins.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackChoice {
    Slab,
    Ballasted,
}

impl TrackChoice {
    fn params(self) -> TrackParams {
        match self {
            TrackChoice::Slab => TrackParams::slab(),
            TrackChoice::Ballasted => TrackParams::ballasted(),
        }
    }

    fn name(self) -> &'static str {
        match self {
            TrackChoice::Slab => "slab track",
            TrackChoice::Ballasted => "ballasted track",
        }
    }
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
    /// A smooth wheel.
    None,
}

impl FlatChoice {
    pub fn name(self) -> String {
        match self {
            FlatChoice::Current => "current parameters".into(),
            FlatChoice::Model(name) => format!("Table 1: {name}"),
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
    dt_us: f64,
    /// Length of the modelled rails, m.
    track_length: f64,
    modes: usize,
    after_impact_ms: f64,
}

impl Default for Setup {
    fn default() -> Self {
        let sim = Simulation::default();
        Self {
            track: TrackChoice::Slab,
            vehicle: sim.vehicle.kind,
            speed_kmh: 100.0,
            flat: FlatChoice::Current,
            mode: InputMode::RadiusDeviation,
            impact: ImpactChoice::Midspan,
            impact_fraction: 0.25,
            lateral_mm: 0.0,
            dt_us: s_to_us(sim.solver.dt),
            track_length: sim.track.length,
            modes: sim.track.modes,
            after_impact_ms: s_to_ms(sim.run.after_impact),
        }
    }
}

impl Setup {
    /// The run's parameters: the defaults with this setup's choices.
    pub fn simulation(&self) -> Simulation {
        let mut sim = Simulation::default();
        sim.vehicle.kind = self.vehicle;
        sim.track = self.track_params();
        sim.solver.dt = us_to_s(self.dt_us);
        sim.run.after_impact = ms_to_s(self.after_impact_ms);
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
        TrackParams {
            length: self.track_length,
            modes: self.modes,
            ..self.track.params()
        }
    }

    /// The flat as the engine takes it, made from the current flat `surface`.
    pub fn flat_input(&self, surface: &FlatSurface) -> FlatInput {
        let source = match self.flat {
            FlatChoice::Current => FlatSource::Geometry(Arc::new(*surface)),
            FlatChoice::Model(name) => Baseline::comparable(name, surface).map_or(FlatSource::None, FlatSource::Baseline),
            FlatChoice::None => FlatSource::None,
        };
        FlatInput {
            source,
            mode: self.mode,
            lateral_offset: mm_to_m(self.lateral_mm),
        }
    }

    /// One line naming the run's vehicle, track, speed and flat.
    pub fn describe(&self) -> String {
        format!(
            "{} on {}, {:.0} km/h, flat: {}",
            vehicle_name(self.vehicle),
            self.track.name(),
            self.speed_kmh,
            self.flat.name()
        )
    }

    /// The settings grid; `half_width` of the current flat bounds the lateral section (m).
    pub fn ui(&mut self, ui: &mut egui::Ui, half_width: f64) {
        egui::Grid::new("dynamics setup").num_columns(2).striped(true).show(ui, |ui| {
            let label = ui.label("Vehicle");
            egui::ComboBox::from_id_salt("dynamics vehicle")
                .selected_text(vehicle_name(self.vehicle))
                .show_ui(ui, |ui| {
                    for kind in [VehicleKind::Full, VehicleKind::SingleWheelset, VehicleKind::UnsprungWheelset] {
                        ui.selectable_value(&mut self.vehicle, kind, vehicle_name(kind));
                    }
                })
                .response
                .labelled_by(label.id)
                .on_hover_text(
                    "Full: car body, two bogies, four wheelsets. Single: one wheelset under half a bogie frame. \
                     Unsprung: the wheelset alone with the static axle load.",
                );
            ui.end_row();

            let label = ui.label("Track");
            egui::ComboBox::from_id_salt("dynamics track")
                .selected_text(self.track.name())
                .show_ui(ui, |ui| {
                    for t in [TrackChoice::Slab, TrackChoice::Ballasted] {
                        ui.selectable_value(&mut self.track, t, t.name());
                    }
                })
                .response
                .labelled_by(label.id)
                .on_hover_text("Slab: the paper's Table A2. Ballasted: Zhai's standard parameter set.");
            ui.end_row();

            let label = ui.label("Speed");
            ui.add(DragValue::new(&mut self.speed_kmh).range(1.0..=500.0).suffix(" km/h"))
                .labelled_by(label.id);
            ui.end_row();

            let label = ui.label("Flat");
            let mut choices = vec![FlatChoice::Current];
            choices.extend(MODEL_NAMES.iter().map(|&n| FlatChoice::Model(n)));
            choices.push(FlatChoice::None);
            egui::ComboBox::from_id_salt("dynamics flat")
                .selected_text(self.flat.name())
                .show_ui(ui, |ui| {
                    for c in choices {
                        ui.selectable_value(&mut self.flat, c, c.name());
                    }
                })
                .response
                .labelled_by(label.id)
                .on_hover_text("The flat model at the sliders, or a Table 1 model of the same depth.");
            ui.end_row();

            let label = ui.label("Input");
            ui.horizontal(|ui| {
                ui.radio_value(&mut self.mode, InputMode::RadiusDeviation, "radius deviation")
                    .on_hover_text("The radius deviation of the section under the contact, as the paper does.");
                ui.radio_value(&mut self.mode, InputMode::Trajectory, "wheel-centre trajectory")
                    .on_hover_text("The lowest point of the rotated profile on a flat rail: sharp edges pivot.");
            })
            .response
            .labelled_by(label.id);
            ui.end_row();

            let label = ui.label("Lateral section");
            ui.add(
                DragValue::new(&mut self.lateral_mm)
                    .range(0.0..=m_to_mm(half_width).max(0.0))
                    .speed(0.1)
                    .suffix(" mm"),
            )
            .labelled_by(label.id)
            .on_hover_text("Lateral position of the section under the contact (0: the centre section).");
            ui.end_row();

            let label = ui.label("Impact at");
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
            .labelled_by(label.id)
            .on_hover_text("Where the flat's trailing end lands, relative to the rail supports.");
            ui.end_row();

            let label = ui.label("Time step");
            ui.add(DragValue::new(&mut self.dt_us).range(0.1..=200.0).speed(0.1).suffix(" µs"))
                .labelled_by(label.id)
                .on_hover_text("Refused above the model's stability limit, which the results report.");
            ui.end_row();

            let label = ui.label("Rail length");
            ui.add(DragValue::new(&mut self.track_length).range(2.0..=400.0).suffix(" m"))
                .labelled_by(label.id)
                .on_hover_text("Length of the modelled rails; the vehicle runs in the middle.");
            ui.end_row();

            let label = ui.label("Rail modes");
            ui.add(DragValue::new(&mut self.modes).range(4..=2000))
                .labelled_by(label.id)
                .on_hover_text("Bending modes per rail.");
            ui.end_row();

            let label = ui.label("After impact");
            ui.add(DragValue::new(&mut self.after_impact_ms).range(1.0..=1000.0).suffix(" ms"))
                .labelled_by(label.id)
                .on_hover_text("Simulated time after the flat has passed the contact (the decay of the impact).");
            ui.end_row();
        });
    }
}
