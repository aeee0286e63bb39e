//! The flat's input to the contact: e(s) ≥ 0, how far the wheel's contact surface is lifted off the
//! rail when the tread point s (m from the flat centre, growing as the wheel rolls) is at the bottom.
//!
//! Two modes (both from the same [`FlatGeometry`]):
//! - **radius deviation** (the paper's): e(s) = Δr at the tread point under the wheel centre. The
//!   contact is assumed to stay under the centre; a sharp new-flat edge is then felt as a step in
//!   slope at the wrong place, and where the flat is shorter than the wheel can follow the contact point
//!   would in reality be at a corner.
//! - **trajectory**: e(s) = the drop of the wheel centre when the profile, rotated by s/R, rests on a
//!   rigid flat rail: R − max over tread points σ of ρ(σ)·cos((σ − s)/R), ρ = R − Δr. The wheel then
//!   pivots on the flat's corners as a rigid wheel does. Both agree where the flat's curvature is below
//!   the wheel's (a worn flat) and differ at sharp edges; e_trajectory ≤ e_radius everywhere.

use crate::geometry::FlatGeometry;
use crate::geometry::baselines::{Baseline, Quantity};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InputMode {
    #[default]
    RadiusDeviation,
    Trajectory,
}

#[derive(Clone)]
pub enum FlatSource {
    /// A smooth wheel (no flat).
    None,
    /// The analytical model (a geometry::FlatSurface) or a reconstructed surface.
    Geometry(Arc<dyn FlatGeometry + Send + Sync>),
    /// A Table 1 model.
    Baseline(Baseline),
}

#[derive(Clone)]
pub struct FlatInput {
    pub source: FlatSource,
    pub mode: InputMode,
    /// Lateral position of the section under the contact, m (0: the centre section).
    pub lateral_offset: f64,
}

impl FlatInput {
    pub fn smooth() -> Self {
        Self {
            source: FlatSource::None,
            mode: InputMode::RadiusDeviation,
            lateral_offset: 0.0,
        }
    }
}

/// Sampling step of the input table, m: far below the distance rolled in one time step at any speed of
/// interest (0.55 mm at 100 km/h and 2e-5 s); the linear interpolation error on the wheel's own curvature
/// is step²/(8R) ≈ 1 nm.
const STEP: f64 = 5e-5;

/// e(s) tabulated on a uniform grid; zero outside it.
#[derive(Debug, Clone)]
pub struct Excitation {
    start: f64,
    step: f64,
    values: Vec<f64>,
    /// Half the length of the region where e can be non-zero, m.
    pub half_length: f64,
    /// Total equivalent dip angle 2α of the geometric trajectory (rad): its largest slope change.
    pub dip_angle: f64,
}

impl Excitation {
    /// The table for `input` on a wheel of radius `wheel_radius` (used for the trajectory of models
    /// that do not carry one). `None` for a smooth wheel.
    pub fn new(input: &FlatInput, wheel_radius: f64) -> Option<Self> {
        let y = input.lateral_offset;
        let (half, radius, deviation): (f64, f64, Box<dyn Fn(f64) -> f64 + '_>) = match &input.source {
            FlatSource::None => return None,
            FlatSource::Geometry(g) => {
                let r = g.wheel_radius();
                (
                    g.half_length(),
                    r,
                    Box::new(move |s: f64| g.deviation(r * (s / r).sin(), y).max(0.0)),
                )
            }
            FlatSource::Baseline(b) => (
                0.5 * b.length(),
                wheel_radius,
                Box::new(move |s: f64| b.value(s).max(0.0)),
            ),
        };
        let is_trajectory_model =
            matches!(&input.source, FlatSource::Baseline(b) if b.quantity() != Quantity::RadiusDeviation);
        let n = ((2.0 * half) / STEP).ceil() as usize + 1;
        let start = -half;
        let s_at = |i: usize| start + i as f64 * STEP;
        let radial: Vec<f64> = (0..n).map(|i| deviation(s_at(i))).collect();
        let trajectory = if is_trajectory_model {
            radial.clone()
        } else {
            centre_drop(&radial, start, STEP, radius)
        };
        let values = match input.mode {
            InputMode::Trajectory => trajectory.clone(),
            InputMode::RadiusDeviation => radial,
        };
        let slopes = trajectory.windows(2).map(|w| (w[1] - w[0]) / STEP);
        let (lo, hi) = slopes.fold((0.0f64, 0.0f64), |(lo, hi), s| (lo.min(s), hi.max(s)));
        Some(Self {
            start,
            step: STEP,
            values,
            half_length: half,
            dip_angle: hi - lo,
        })
    }

    /// e(s), linearly interpolated; 0 outside the flat.
    #[inline]
    pub fn at(&self, s: f64) -> f64 {
        let u = (s - self.start) / self.step;
        // NaN fails this test too.
        if u.is_nan() || u < 0.0 {
            return 0.0;
        }
        let i = u as usize;
        if i + 1 >= self.values.len() {
            return 0.0;
        }
        let f = u - i as f64;
        self.values[i] * (1.0 - f) + self.values[i + 1] * f
    }

    /// Largest input, m.
    pub fn depth(&self) -> f64 {
        self.values.iter().copied().fold(0.0, f64::max)
    }
}

/// Wheel-centre drop over a rigid flat rail for radius deviations `dr` sampled at s = start + i·step:
/// R − max_σ (R − Δr(σ))·cos((σ − s)/R), with the unworn tread outside the samples.
fn centre_drop(dr: &[f64], start: f64, step: f64, radius: f64) -> Vec<f64> {
    let n = dr.len();
    let end = start + (n - 1) as f64 * step;
    // cos of the angle between two samples depends only on their distance in samples.
    let cosines: Vec<f64> = (0..n).map(|k| (k as f64 * step / radius).cos()).collect();
    let rho: Vec<f64> = dr.iter().map(|d| radius - d).collect();
    (0..n)
        .map(|i| {
            let s = start + i as f64 * step;
            // The unworn tread just outside the flat: the nearest point beyond either end.
            let mut height = radius * ((s - start).min(end - s).max(0.0) / radius).cos();
            // A sample further than acos(height/R) cannot rise above that.
            let reach = ((height / radius).min(1.0).acos() * radius / step).ceil() as usize + 1;
            let (lo, hi) = (i.saturating_sub(reach), (i + reach).min(n - 1));
            for j in lo..=hi {
                let h = rho[j] * cosines[i.abs_diff(j)];
                if h > height {
                    height = h;
                }
            }
            radius - height
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chord(depth: f64, radius: f64) -> FlatInput {
        FlatInput {
            source: FlatSource::Baseline(Baseline::NewFlatChord {
                depth,
                wheel_radius: radius,
            }),
            mode: InputMode::Trajectory,
            lateral_offset: 0.0,
        }
    }

    #[test]
    fn trajectory_of_a_chord_is_the_pivot_drop_of_table_1() {
        let (d, r) = (0.6e-3, 0.46);
        let e = Excitation::new(&chord(d, r), r).unwrap();
        let reference = Baseline::NewFlatTrajectory {
            length: (8.0 * r * d).sqrt(),
            wheel_radius: r,
        };
        for s in [-0.02, -0.01, -0.003, 0.0, 0.004, 0.015] {
            let (got, want) = (e.at(s), reference.value(s));
            assert!((got - want).abs() < 0.02 * d, "s = {s}: {got} against {want}");
        }
        // With the chord flat on the rail the centre stands R − d above it: the drop is the depth.
        assert!((e.depth() / d - 1.0).abs() < 0.01, "{}", e.depth());
        // 2α = l/R for a chord of length l.
        let l = (8.0 * r * d).sqrt();
        assert!(
            (e.dip_angle / (l / r) - 1.0).abs() < 0.02,
            "{} against {}",
            e.dip_angle,
            l / r
        );
    }

    /// A long shallow cosine dip on the tread, far gentler than the wheel's own curvature.
    struct GentleDip;

    impl FlatGeometry for GentleDip {
        fn deviation(&self, x: f64, _y: f64) -> f64 {
            if x.abs() < 0.1 {
                0.5e-4 * (1.0 + (std::f64::consts::PI * x / 0.1).cos())
            } else {
                0.0
            }
        }
        fn half_length(&self) -> f64 {
            0.1
        }
        fn half_width(&self) -> f64 {
            0.02
        }
        fn wheel_radius(&self) -> f64 {
            0.46
        }
    }

    #[test]
    fn trajectory_never_exceeds_the_radius_deviation_and_follows_a_gentle_dip() {
        let (d, r) = (0.2e-3, 0.46);
        let mut input = chord(d, r);
        input.source = FlatSource::Baseline(Baseline::Haversine {
            depth: d,
            wheel_radius: r,
        });
        let traj = Excitation::new(&input, r).unwrap();
        input.mode = InputMode::RadiusDeviation;
        let radial = Excitation::new(&input, r).unwrap();
        for i in -100..=100 {
            let s = i as f64 * 2e-4;
            assert!(traj.at(s) <= radial.at(s) + 1e-12);
        }
        // The haversine flat's centre is concave on the wheel (curvature π²/(8R) > 1/R): the wheel bridges it.
        assert!(traj.at(0.0) < radial.at(0.0) - 0.01 * d);
        let gentle = |mode| FlatInput {
            source: FlatSource::Geometry(Arc::new(GentleDip)),
            mode,
            lateral_offset: 0.0,
        };
        let (t, rd) = (
            Excitation::new(&gentle(InputMode::Trajectory), r).unwrap(),
            Excitation::new(&gentle(InputMode::RadiusDeviation), r).unwrap(),
        );
        for i in -40..=40 {
            let s = i as f64 * 2.5e-3;
            // They differ only by where the contact sits on a sloping profile, of order R·e'²/2 (e' ≤ 1.6e-3).
            assert!(
                (t.at(s) - rd.at(s)).abs() < 0.46 * 1.6e-3f64.powi(2) / 2.0 * 1.05,
                "s = {s}: {} against {}",
                t.at(s),
                rd.at(s)
            );
        }
    }
}
