//! The flat as the rolling contact sees it: a radius deviation e(s, y) ≥ 0 at tread coordinate s (m
//! along the tread from the flat's centre) and local wheel y, zero outside its half-length and
//! half-width. Any flat source gives one, as the dynamics' excitation builds its opening.

use crate::geometry::FlatGeometry;
use crate::geometry::baselines::{Baseline, Quantity};
use std::sync::Arc;

/// Boxed e(s, y), m.
type Deviation = Box<dyn Fn(f64, f64) -> f64 + Send + Sync>;

pub struct FlatDeviation {
    deviation: Deviation,
    /// Half-length along s of the region where e can be non-zero, m.
    pub half_length: f64,
    /// Half-width along y of that region, m (infinite for a model uniform across the width).
    pub half_width: f64,
    /// The largest deviation on a sampling of the region, m.
    depth: f64,
}

impl std::fmt::Debug for FlatDeviation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FlatDeviation")
            .field("half_length", &self.half_length)
            .field("half_width", &self.half_width)
            .finish_non_exhaustive()
    }
}

/// Samples along each half-axis when the depth is taken from the deviation.
const DEPTH_SAMPLES: usize = 60;

impl FlatDeviation {
    /// e(s, y) from any function, with its half-length and half-width (m).
    pub fn new(deviation: impl Fn(f64, f64) -> f64 + Send + Sync + 'static, half_length: f64, half_width: f64) -> Self {
        let mut flat = Self {
            deviation: Box::new(deviation),
            half_length,
            half_width,
            depth: 0.0,
        };
        flat.depth = flat.sampled_depth();
        flat
    }

    /// A smooth wheel.
    pub fn none() -> Self {
        Self::new(|_, _| 0.0, 0.0, 0.0)
    }

    /// The analytical model or a reconstructed surface. Its deviation is given at x along the chord of
    /// the tread; the tread point at arc s from the centre lies at x = R·sin(s/R).
    pub fn from_geometry(g: Arc<dyn FlatGeometry + Send + Sync>) -> Self {
        let r = g.wheel_radius();
        let half_length = r * (g.half_length() / r).min(1.0).asin();
        let half_width = g.half_width();
        Self::new(move |s, y| g.deviation(r * (s / r).sin(), y), half_length, half_width)
    }

    /// A Table 1 model, uniform across the width. Only a surface can enter the gap: a radius deviation
    /// (chord, haversine) or a rail dip (indentation, the same gap at the contact); a wheel-centre
    /// trajectory is what a rolling contact produces, not its input (None).
    pub fn from_baseline(b: Baseline) -> Option<Self> {
        if b.quantity() == Quantity::WheelCentreDrop {
            return None;
        }
        Some(Self::new(move |s, _| b.value(s), 0.5 * b.length(), f64::INFINITY))
    }

    /// e(s, y) ≥ 0, m; 0 outside the flat.
    #[inline]
    pub fn at(&self, s: f64, y: f64) -> f64 {
        if s.abs() >= self.half_length || y.abs() >= self.half_width {
            0.0
        } else {
            (self.deviation)(s, y).max(0.0)
        }
    }

    /// The largest deviation on a sampling of the flat's region, m (its depth, to the sampling; used only
    /// to bound where the gap can close).
    pub fn depth(&self) -> f64 {
        self.depth
    }

    fn sampled_depth(&self) -> f64 {
        if self.half_length <= 0.0 {
            return 0.0;
        }
        // A flat without a width bound is sampled on its centre section.
        let (ny, hy) = if self.half_width.is_finite() {
            (DEPTH_SAMPLES, self.half_width)
        } else {
            (0, 0.0)
        };
        let n = DEPTH_SAMPLES;
        let mut depth = 0.0f64;
        for i in 0..=2 * n {
            let s = self.half_length * (i as f64 / n as f64 - 1.0);
            for j in 0..=2 * ny {
                let y = if ny == 0 {
                    0.0
                } else {
                    hy * (j as f64 / ny as f64 - 1.0)
                };
                depth = depth.max(self.at(s, y));
            }
        }
        depth
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{FlatParams, FlatSurface};

    #[test]
    fn only_surfaces_enter_the_gap() {
        let trajectory = Baseline::NewFlatTrajectory {
            length: 0.047,
            wheel_radius: 0.46,
        };
        assert!(FlatDeviation::from_baseline(trajectory).is_none());
        let chord = FlatDeviation::from_baseline(Baseline::NewFlatChord {
            depth: 0.6e-3,
            wheel_radius: 0.46,
        })
        .unwrap();
        // d − s²/(2R) at its centre and at 10 mm, the same on every section.
        assert_eq!(chord.depth(), 0.6e-3);
        assert!((chord.at(0.01, 0.05) - (0.6e-3 - 1e-4 / 0.92)).abs() < 1e-15);
        assert_eq!(chord.at(0.03, 0.0), 0.0);
    }

    #[test]
    fn the_models_surface_is_read_along_its_chord() {
        let surface = Arc::new(FlatSurface::new(&FlatParams::default()).unwrap());
        let flat = FlatDeviation::from_geometry(surface.clone());
        let r = surface.dims().wheel_radius;
        let s = 0.01;
        assert_eq!(flat.at(s, 0.0), surface.deviation(r * (s / r).sin(), 0.0).max(0.0));
        // The sampled depth is the model's depth d (its largest deviation) to the sampling.
        let d = FlatParams::default().depth;
        assert!(
            flat.depth() <= d + 1e-12 && flat.depth() > 0.99 * d,
            "{} vs {d}",
            flat.depth()
        );
        assert_eq!(flat.at(0.0, surface.half_width() + 1e-4), 0.0);
    }
}
