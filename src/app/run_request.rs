//! What the Dynamics tab runs, as the other tabs see it: its set-up (the Flat tab's live impact force
//! is computed on it), and a request from another tab to set up a run there, start it and show it.

use super::dynamics::FlatChoice;
use crate::dynamics::{InputMode, Simulation};
use crate::geometry::FlatParams;
use crate::geometry::baselines::MODEL_NAMES;
use crate::studies::PointInputs;
use crate::studies::point::STAGES;

/// The Dynamics tab's set-up, as far as it is shared.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunSetup {
    /// Vehicle, track, solver and run, with the impact position.
    pub sim: Simulation,
    pub mode: InputMode,
    /// Lateral position of the section under the contact, m.
    pub lateral_offset: f64,
}

/// A run for the Dynamics tab to set up, start and show; the app brings that tab forward.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRequest {
    pub setup: RunSetup,
    pub speed_kmh: f64,
    /// The flat's parameters: the sliders move to them.
    pub params: FlatParams,
    pub flat: FlatChoice,
}

impl RunRequest {
    /// The run of a study point, of a study over `setup` (whose impact position and input mode the
    /// point's replace, and whose simulation the point's preset, one of `presets`, replaces).
    pub fn of_point(setup: &RunSetup, presets: &[(String, Simulation)], point: &PointInputs) -> Self {
        let mut setup = setup.clone();
        if let Some((_, sim)) = presets.iter().find(|(name, _)| *name == point.preset) {
            setup.sim = sim.clone();
        }
        setup.sim.run.impact_at = point.impact_at;
        setup.mode = point.input;
        Self {
            setup,
            speed_kmh: point.speed_kmh,
            params: point.params,
            flat: flat_of_model(&point.model),
        }
    }
}

/// The Dynamics tab's flat for a study's `model` name: a wear stage is the current flat (its β and γ
/// are in the point's parameters).
fn flat_of_model(model: &str) -> FlatChoice {
    if let Some(&name) = MODEL_NAMES.iter().find(|&&n| n == model) {
        return FlatChoice::Model(name);
    }
    match model {
        "surface" => FlatChoice::Reconstruction,
        "none" => FlatChoice::None,
        _ => {
            debug_assert!(model == "flat" || STAGES.iter().any(|s| s.0 == model), "model {model}");
            FlatChoice::Current
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::ImpactPosition;

    #[test]
    fn a_study_point_becomes_the_dynamics_tab_s_run() {
        let point = PointInputs {
            speed_kmh: 160.0,
            params: FlatParams {
                beta: 1.0,
                gamma: 0.0,
                ..FlatParams::default()
            },
            gamma_requested: None,
            model: "new".into(),
            impact_at: ImpactPosition::Support,
            input: InputMode::Trajectory,
            preset: "explorer".into(),
        };
        let setup = RunSetup::default();
        let request = RunRequest::of_point(&setup, &[], &point);
        assert_eq!(request.flat, FlatChoice::Current);
        assert_eq!((request.speed_kmh, request.params), (160.0, point.params));
        assert_eq!(request.setup.sim.run.impact_at, ImpactPosition::Support);
        assert_eq!(request.setup.mode, InputMode::Trajectory);
        assert_ne!(setup.sim.run.impact_at, ImpactPosition::Support);
        let model = |m: &str| {
            RunRequest::of_point(
                &setup,
                &[],
                &PointInputs {
                    model: m.into(),
                    ..point.clone()
                },
            )
            .flat
        };
        assert_eq!(model("haversine"), FlatChoice::Model("haversine"));
        // A point of a preset axis runs on that preset's simulation.
        let ballasted = Simulation {
            track: crate::dynamics::TrackParams::ballasted(),
            ..Simulation::default()
        };
        let on_preset = RunRequest::of_point(
            &setup,
            &[("crh3c-ballasted".into(), ballasted.clone())],
            &PointInputs {
                preset: "crh3c-ballasted".into(),
                ..point.clone()
            },
        );
        assert_eq!(on_preset.setup.sim.track, ballasted.track);
        assert_eq!(on_preset.setup.sim.run.impact_at, ImpactPosition::Support);
        assert_eq!(model("surface"), FlatChoice::Reconstruction);
        assert_eq!(model("none"), FlatChoice::None);
        assert_eq!(model("flat"), FlatChoice::Current);
    }
}
