//! A finished run of the Dynamics tab with what it was run from, as its figures and animation read it.

use crate::dynamics::{FlatInput, FlatSource, RunOutput, Simulation};
use crate::io::run_record::RunInputs;
use std::f64::consts::PI;
use std::sync::Arc;

/// Samples of the tread's radius deviation kept for drawing the wheel (about 0.7 mm apart on a
/// 460 mm wheel).
const TREAD_SAMPLES: usize = 4096;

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
    pub fn new(started: Started, output: RunOutput) -> Self {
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
pub struct Started {
    pub sim: Simulation,
    pub flat: FlatInput,
    pub description: String,
    pub inputs: RunInputs,
}
