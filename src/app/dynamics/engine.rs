//! The interface of the dynamics engine the tab runs (`crate::dynamics`), held here until the engine
//! itself is part of the crate; it then replaces this file. `simulate` here rolls the wheel over a rigid
//! rail with a single contact spring, enough to drive the tab.

#![allow(dead_code)]

use crate::dynamics::{Simulation, TrackParams, VehicleKind};
use crate::geometry::FlatGeometry;
use crate::geometry::baselines::Baseline;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

pub use crate::app::jobs::Control;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InputMode {
    #[default]
    RadiusDeviation,
    Trajectory,
}

#[derive(Clone)]
pub enum FlatSource {
    None,
    Geometry(Arc<dyn FlatGeometry + Send + Sync>),
    Baseline(Baseline),
}

#[derive(Clone)]
pub struct FlatInput {
    pub source: FlatSource,
    pub mode: InputMode,
    pub lateral_offset: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct RunOutput {
    pub summary: RunSummary,
    pub histories: Histories,
}

#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    pub p1: f64,
    pub p1_time: f64,
    pub min_force: f64,
    pub contact_loss: f64,
    pub static_load: f64,
    pub p2: f64,
    pub p2_jenkins: Option<f64>,
    pub dip_angle: f64,
    pub dofs: usize,
    pub steps: usize,
    pub dt: f64,
    pub dt_limit: f64,
    pub simulated: f64,
    pub wall: f64,
}

#[derive(Debug, Clone, Serialize, Default)]
pub struct Histories {
    pub time: Vec<f64>,
    pub wheel_force: Vec<Vec<f64>>,
    pub wheelset_displacement: Vec<Vec<f64>>,
    pub wheelset_acceleration: Vec<Vec<f64>>,
    pub bogie_displacement: Vec<Vec<f64>>,
    pub bogie_acceleration: Vec<Vec<f64>>,
    pub car_body_displacement: Vec<f64>,
    pub car_body_acceleration: Vec<f64>,
    pub rail_displacement: Vec<f64>,
    pub pad_force: Vec<f64>,
    pub flat_wheel_x: Vec<f64>,
    pub flat_input: Vec<f64>,
    pub flat_angle: Vec<f64>,
}

#[derive(Debug, thiserror::Error)]
pub enum DynamicsError {
    #[error("{parameter} = {value} is outside {allowed}")]
    Invalid {
        parameter: String,
        value: f64,
        allowed: String,
    },
    #[error(
        "time step {dt} s is above the stability limit {limit} s of this model ({stiffest}); use --dt {limit} or less"
    )]
    Unstable { dt: f64, limit: f64, stiffest: String },
    #[error("the run diverged at t = {time} s ({what}); reduce the time step")]
    Diverged { time: f64, what: String },
    #[error("cancelled")]
    Cancelled,
}

#[derive(Debug, Clone, Serialize)]
pub struct Receptance {
    pub points: Vec<ReceptancePoint>,
    pub pinned_pinned_hz: f64,
    pub resonances: Vec<Resonance>,
    pub static_flexibility: f64,
}

#[derive(Debug, Clone, Copy, Serialize)]
pub struct ReceptancePoint {
    pub frequency_hz: f64,
    pub support_magnitude: f64,
    pub support_phase: f64,
    pub midspan_magnitude: f64,
    pub midspan_phase: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct Resonance {
    pub name: String,
    pub frequency_hz: f64,
    pub at: String,
}

fn input(flat: &FlatInput, s: f64) -> f64 {
    match &flat.source {
        FlatSource::None => 0.0,
        FlatSource::Geometry(g) => g.deviation(s, flat.lateral_offset),
        FlatSource::Baseline(b) => b.value(s),
    }
}

pub fn simulate(sim: &Simulation, flat: &FlatInput, speed: f64, control: &Control) -> Result<RunOutput, DynamicsError> {
    let started = std::time::Instant::now();
    if !(speed > 0.0) {
        return Err(DynamicsError::Invalid {
            parameter: "speed".into(),
            value: speed,
            allowed: "> 0".into(),
        });
    }
    let v = &sim.vehicle;
    let p0 = v.static_wheel_load();
    let m = v.wheelset_mass / 2.0;
    let g = 4.57 * v.wheel_radius.powf(-0.149) * 1e-8;
    let dt = sim.solver.dt;
    let half = 0.02;
    let total = (sim.run.approach + 2.0 * half) / speed + sim.run.after_impact;
    let steps = (total / dt).ceil() as usize;
    let wheels = 2 * v.wheelsets();
    let mut h = Histories {
        wheel_force: vec![Vec::new(); wheels],
        wheelset_displacement: vec![Vec::new(); v.wheelsets()],
        ..Default::default()
    };
    let delta0 = g * p0.powf(2.0 / 3.0);
    let (mut z, mut w) = (delta0, 0.0);
    let slow = if v.kind == VehicleKind::Full { 200 } else { 1 };
    for k in 0..steps {
        if control.is_cancelled() {
            return Err(DynamicsError::Cancelled);
        }
        if k % 1000 == 0 {
            control.set_progress(k as f64 / steps as f64);
            std::thread::sleep(std::time::Duration::from_micros(slow));
        }
        let t = k as f64 * dt;
        let x = speed * t;
        let s = x - sim.run.approach - half;
        let e = input(flat, s);
        let delta = z - e;
        let force = if delta > 0.0 { (delta / g).powf(1.5) } else { 0.0 };
        w += dt * (p0 - force) / m;
        z += dt * w;
        if k % sim.run.record_every.max(1) == 0 {
            h.time.push(t);
            for (j, f) in h.wheel_force.iter_mut().enumerate() {
                f.push(if j == 2 * sim.run.flat_wheelset + sim.run.flat_side.index() { force } else { p0 });
            }
            h.wheelset_displacement[sim.run.flat_wheelset].push(z);
            h.rail_displacement.push(force / sim.track.support_static_stiffness());
            h.flat_wheel_x.push(x);
            h.flat_input.push(e);
            h.flat_angle.push(s / v.wheel_radius);
        }
    }
    let flat_force = &h.wheel_force[2 * sim.run.flat_wheelset + sim.run.flat_side.index()];
    let (i1, p1) = flat_force
        .iter()
        .copied()
        .enumerate()
        .fold((0, 0.0), |a, (i, f)| if f > a.1 { (i, f) } else { a });
    let min_force = flat_force.iter().copied().fold(f64::INFINITY, f64::min);
    let record_dt = dt * sim.run.record_every.max(1) as f64;
    let contact_loss = flat_force.iter().filter(|&&f| f == 0.0).count() as f64 * record_dt;
    Ok(RunOutput {
        summary: RunSummary {
            p1,
            p1_time: h.time[i1],
            min_force,
            contact_loss,
            static_load: p0,
            p2: p0,
            p2_jenkins: None,
            dip_angle: 0.0,
            dofs: 1,
            steps,
            dt,
            dt_limit: 1e-4,
            simulated: total,
            wall: started.elapsed().as_secs_f64(),
        },
        histories: h,
    })
}

pub fn receptance(track: &TrackParams, from_hz: f64, to_hz: f64, points: usize) -> Result<Receptance, DynamicsError> {
    let k = track.support_static_stiffness();
    let m = track.rail.mass_per_length() * track.support_spacing;
    let pts = (0..points)
        .map(|i| {
            let f = from_hz * (to_hz / from_hz).powf(i as f64 / (points - 1) as f64);
            let w = 2.0 * std::f64::consts::PI * f;
            let mag = 1.0 / (k - m * w * w).abs().max(1e3);
            ReceptancePoint {
                frequency_hz: f,
                support_magnitude: mag,
                support_phase: 0.0,
                midspan_magnitude: 1.2 * mag,
                midspan_phase: 0.0,
            }
        })
        .collect();
    Ok(Receptance {
        points: pts,
        pinned_pinned_hz: 1000.0,
        resonances: vec![Resonance {
            name: "rail on pads".into(),
            frequency_hz: (k / m).sqrt() / (2.0 * std::f64::consts::PI),
            at: "support".into(),
        }],
        static_flexibility: 1.0 / k,
    })
}
