//! What the Dynamics tab runs, as the other tabs see it: its set-up, from which the Dynamics tab, the
//! Studies tab and the Flat tab's live impact force all build their run ([`RunSetup::spec`]), and a
//! request from another tab to set up a run there, start it and show it.

use crate::dynamics::{FlatChoice, InputMode, RunSpec, Simulation, Speed, Surface, SurfaceOrigin};
use crate::geometry::FlatParams;
use crate::io::run_record::FlatRecord;
use crate::reconstruction::pipeline::Reconstruction;
use std::sync::Arc;

/// The Dynamics tab's set-up, as far as it is shared.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSetup {
    /// Vehicle, track, contact, solver and run (with the impact position), the set-up's choices laid
    /// over the session's simulation.
    pub sim: Simulation,
    /// What the wheel carries: the sliders' flat, a Table 1 model of it, the reconstruction or none.
    pub flat: FlatRecord,
    pub mode: InputMode,
    /// Lateral position of the section under the contact, m.
    pub lateral_offset: f64,
    pub speed_kmh: f64,
}

impl Default for RunSetup {
    fn default() -> Self {
        Self {
            sim: Simulation::default(),
            flat: FlatRecord::Model,
            mode: InputMode::default(),
            lateral_offset: 0.0,
            speed_kmh: 100.0,
        }
    }
}

impl RunSetup {
    /// The run of this set-up over the flat of `params` (or the session's `reconstruction`; without
    /// one, that choice is a smooth wheel, and the set-up no longer offers it). Every tab builds its run
    /// here, so they agree on vehicle, track, flat, input mode, section and impact position.
    pub fn spec(&self, params: &FlatParams, reconstruction: Option<&Arc<Reconstruction>>) -> RunSpec {
        let flat = match (&self.flat, reconstruction) {
            (FlatRecord::Model, _) => FlatChoice::Model,
            (FlatRecord::Baseline { model }, _) => FlatChoice::Baseline(*model),
            (FlatRecord::Reconstruction, Some(r)) => FlatChoice::Surface(Surface {
                geometry: r.clone(),
                origin: SurfaceOrigin::Reconstruction,
            }),
            // A file is not a choice of the explorer's; the reconstruction may be gone.
            (FlatRecord::Reconstruction, None) | (FlatRecord::Surface { .. }, _) | (FlatRecord::None, _) => {
                FlatChoice::None
            }
        };
        let mut spec = RunSpec::new(self.sim.clone(), *params, Speed::from_kmh(self.speed_kmh));
        spec.flat = flat;
        spec.mode = self.mode;
        spec.lateral_offset = self.lateral_offset;
        spec
    }
}

/// A run for the Dynamics tab to set up, start and show; the app brings that tab forward. Its flat's
/// parameters move the sliders.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRequest {
    pub spec: RunSpec,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{Control, TrackParams, VehicleKind};
    use crate::studies::live::{LiveInputs, readout};
    use crate::studies::{Axis, Grid, Study, StudyBase};

    /// A quick set-up: one wheelset on a short rail, trajectory input, impact above a support.
    fn setup() -> RunSetup {
        let mut sim = Simulation::default();
        sim.vehicle.kind = VehicleKind::SingleWheelset;
        sim.track = TrackParams {
            length: 16.0,
            modes: 60,
            ..TrackParams::default()
        };
        sim.run.after_impact = 0.01;
        sim.run.impact_at = crate::dynamics::ImpactPosition::Support;
        RunSetup {
            sim,
            flat: FlatRecord::Model,
            mode: InputMode::Trajectory,
            lateral_offset: 0.0,
            speed_kmh: 140.0,
        }
    }

    #[test]
    fn the_live_readout_a_study_point_and_the_dynamics_run_of_one_set_up_agree() {
        let setup = setup();
        let params = FlatParams {
            beta: 2.0,
            gamma: 0.8,
            ..FlatParams::default()
        };
        // The Dynamics tab: the set-up's run, as its Run button starts it.
        let spec = setup.spec(&params, None);
        let flat = spec.input().unwrap();
        let dynamics = spec.simulate(&flat, &Control::default()).unwrap().summary.p1;
        // The live readout at the same speed (its run is cut short after the impact: the same steps).
        let live = LiveInputs {
            spec: setup.spec(&params, None),
            curve_kmh: vec![140.0],
        };
        let live = readout(&live, &Control::default()).unwrap().unwrap().summary.p1;
        // The Studies tab: a one-point study over the set-up at that speed.
        let study = Study {
            base: StudyBase {
                spec: setup.spec(&params, None),
                presets: Vec::new(),
                preset_name: "explorer".into(),
                impact_sweep: None,
            },
            grid: Grid::new(vec![Axis::parse("speed-kmh=140").unwrap()]).unwrap(),
        };
        let point = study.compute(0, &Control::default()).unwrap().outcome.unwrap().p1;
        assert_eq!(dynamics.to_bits(), live.to_bits());
        assert_eq!(dynamics.to_bits(), point.to_bits());
        // A set-up that differs (the default input mode) gives another P1: the set-up was followed.
        let other = RunSetup {
            mode: InputMode::RadiusDeviation,
            ..setup
        }
        .spec(&params, None);
        let other_p1 = other
            .simulate(&other.input().unwrap(), &Control::default())
            .unwrap()
            .summary
            .p1;
        assert_ne!(other_p1, dynamics);
    }

    /// The run the Studies tab asks the Dynamics tab for when a point is clicked: the point's own spec.
    fn point_spec(base: RunSpec, presets: Vec<(String, Simulation)>, axes: &[&str], index: usize) -> RunSpec {
        let study = Study {
            base: StudyBase {
                spec: base,
                presets,
                preset_name: "explorer".into(),
                impact_sweep: None,
            },
            grid: Grid::new(axes.iter().map(|a| Axis::parse(a).unwrap()).collect()).unwrap(),
        };
        study.spec(index).unwrap()
    }

    #[test]
    fn a_study_point_becomes_the_dynamics_tab_s_run() {
        use crate::dynamics::ImpactPosition;
        use crate::geometry::FlatSurface;
        use crate::geometry::baselines::Table1;
        let params = FlatParams::default();
        let setup = RunSetup::default();
        let base = setup.spec(&params, None);
        let point = point_spec(base.clone(), Vec::new(), &["impact-at=support", "input=trajectory"], 0);
        assert_eq!(point.sim.run.impact_at, ImpactPosition::Support);
        assert_eq!(point.mode, InputMode::Trajectory);
        assert_ne!(setup.sim.run.impact_at, ImpactPosition::Support);
        let models = ["model=new,haversine,flat,none,surface", "speed-kmh=160"];
        let surface = FlatChoice::Surface(Surface {
            geometry: Arc::new(FlatSurface::new(&params).unwrap()),
            origin: SurfaceOrigin::Reconstruction,
        });
        let on_surface = RunSpec {
            flat: surface,
            ..base.clone()
        };
        let model = |i: usize| {
            let spec = point_spec(on_surface.clone(), Vec::new(), &models, i);
            assert_eq!(spec.speed.kmh(), 160.0);
            FlatRecord::of(&spec.flat)
        };
        // A wear stage is the sliders' flat at the stage's β and γ.
        assert_eq!(model(0), FlatRecord::Model);
        let new = point_spec(on_surface.clone(), Vec::new(), &models, 0);
        assert_eq!((new.params.beta, new.params.gamma), (1.0, 0.0));
        assert_eq!(
            model(1),
            FlatRecord::Baseline {
                model: Table1::Haversine
            }
        );
        assert_eq!(model(2), FlatRecord::Model);
        assert_eq!(model(3), FlatRecord::None);
        assert_eq!(model(4), FlatRecord::Reconstruction);
        // A point of a preset axis runs on that preset's simulation.
        let ballasted = Simulation {
            track: crate::dynamics::TrackParams::ballasted(),
            ..Simulation::default()
        };
        let on_preset = point_spec(
            base,
            vec![("crh3c-ballasted".into(), ballasted.clone())],
            &["preset=crh3c-ballasted", "impact-at=support"],
            0,
        );
        assert_eq!(on_preset.sim.track, ballasted.track);
        assert_eq!(on_preset.sim.run.impact_at, ImpactPosition::Support);
    }

    #[test]
    fn a_missing_reconstruction_is_a_smooth_wheel() {
        let setup = RunSetup {
            flat: FlatRecord::Reconstruction,
            ..RunSetup::default()
        };
        assert_eq!(setup.spec(&FlatParams::default(), None).flat, FlatChoice::None);
        let haversine = RunSetup {
            flat: FlatRecord::Baseline {
                model: crate::geometry::baselines::Table1::Haversine,
            },
            ..RunSetup::default()
        };
        let spec = haversine.spec(&FlatParams::default(), None);
        assert_eq!(
            spec.flat,
            FlatChoice::Baseline(crate::geometry::baselines::Table1::Haversine)
        );
        assert_eq!(spec.speed.kmh(), 100.0);
    }
}
