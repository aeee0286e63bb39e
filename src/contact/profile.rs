//! A wheel or rail profile as the contact search uses it: z(y) in metres on a uniform grid, interpolated
//! by a natural cubic spline, so that value, slope and curvature are available anywhere in O(1).

use super::standard::{ProfileKind, Standard};
use super::{ContactError, Number, grid_points};
use crate::units::mm_to_m;

/// Grid step of every profile, m. Fine enough that the spline's error (~h⁴·z''''/384) stays far below a
/// micrometre on the tightest standard arc (R12 at the flange tip).
pub const GRID_STEP: f64 = 0.05e-3;

/// At least this many points make a profile (a cubic needs four).
pub const MIN_POINTS: usize = 4;

/// At most this many points make a profile (measured ones have a few thousand).
pub const MAX_POINTS: usize = 100_000;

/// Every point of a profile lies within this of its origin in y and in z, m: a wheel is some 140 mm
/// wide, a rail head 75 mm; beyond a metre a file is in the wrong unit (or not a profile).
pub const MAX_EXTENT: f64 = 1.0;

/// A profile placed on the track (in a side frame) lies up to this much further out in y, m: half the
/// widest gauge and back-to-back distance the placement accepts (2.5 m).
pub const MAX_PLACEMENT: f64 = 1.25;

/// Neighbouring points of a profile lie at least this far apart in y, m: closer, the spline through
/// them divides by the gap squared (files give y to a micrometre or so).
pub const MIN_SPACING: f64 = 1e-9;

/// Most grid points of a profile: its widest extent on the grid.
const MAX_GRID_POINTS: usize = (2.0 * MAX_EXTENT / GRID_STEP) as usize + 2;

/// A wheel's points that start with a segment steeper than this begin at its flange back face (the
/// inner face, vertical in the profile's section). The standards' flange-back arcs (R20.5 on S1002) are
/// this steep only within 0.08 mm of the face, so a file cut short by more is not mistaken for one.
const FACE_SLOPE_DEG: f64 = 85.0;

#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pub name: String,
    pub kind: ProfileKind,
    start: f64,
    step: f64,
    /// 1/step, for the contact search's hot path.
    inv_step: f64,
    z: Vec<f64>,
    /// Spline second derivatives at the grid points.
    m: Vec<f64>,
    /// y of a wheel's flange back (its inner face) in the profile's frame, m, where the profile says
    /// where it is: a standard's, a face the points begin with, or one given.
    flange_back: Option<f64>,
}

impl Profile {
    /// A built-in profile, sampled from its definition.
    pub fn standard(standard: Standard) -> Self {
        let shape = standard.shape();
        let (a, b) = (mm_to_m(shape.start()), mm_to_m(shape.end()));
        let n = ((b - a) / GRID_STEP).round() as usize;
        let step = (b - a) / n as f64;
        let z = (0..=n)
            .map(|i| mm_to_m(shape.eval(crate::units::m_to_mm(a + step * i as f64)).0))
            .collect();
        let flange_back = (standard.kind() == ProfileKind::Wheel).then_some(a);
        Self::on_grid(standard.name().to_string(), standard.kind(), a, step, z, flange_back)
    }

    /// A profile through `points` (y, z) in metres, y strictly increasing; resampled onto the grid by a
    /// natural cubic spline through the points. A wheel whose points begin with a near-vertical segment
    /// has its flange back there.
    pub fn from_points(name: &str, kind: ProfileKind, points: &[(f64, f64)]) -> Result<Self, ContactError> {
        if points.len() < MIN_POINTS {
            return Err(ContactError::TooFewPoints {
                name: name.to_string(),
                found: points.len(),
            });
        }
        if points.len() > MAX_POINTS {
            return Err(ContactError::TooManyPoints {
                name: name.to_string(),
                found: points.len(),
                limit: MAX_POINTS,
            });
        }
        // In a profile's own frame within MAX_EXTENT (the file readers check that), placed on the track
        // up to MAX_PLACEMENT further out; the grid's cap below bounds its width. NaN fails as well.
        let y_limit = MAX_EXTENT + MAX_PLACEMENT;
        if let Some(index) = points
            .iter()
            .position(|&(y, z)| !(y.abs() <= y_limit && z.abs() <= MAX_EXTENT))
        {
            let (y, z) = points[index];
            return Err(ContactError::BeyondExtent {
                name: name.to_string(),
                index,
                y_mm: Number(crate::units::m_to_mm(y)),
                z_mm: Number(crate::units::m_to_mm(z)),
                y_limit_mm: crate::units::m_to_mm(y_limit),
                z_limit_mm: crate::units::m_to_mm(MAX_EXTENT),
            });
        }
        if let Some(i) = points.windows(2).position(|w| w[1].0 <= w[0].0 || w[1].0.is_nan()) {
            return Err(ContactError::NotIncreasing {
                name: name.to_string(),
                index: i + 1,
            });
        }
        if let Some(i) = points.windows(2).position(|w| w[1].0 - w[0].0 < MIN_SPACING) {
            return Err(ContactError::TooClose {
                name: name.to_string(),
                index: i + 1,
                limit_mm: crate::units::m_to_mm(MIN_SPACING),
            });
        }
        let (ys, zs): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
        let m = natural_spline(&ys, &zs);
        let (a, b) = (ys[0], ys[ys.len() - 1]);
        let n = grid_points(
            "the profile's grid",
            ((b - a) / GRID_STEP).ceil().max(3.0),
            GRID_STEP,
            MAX_GRID_POINTS,
        )?;
        let step = (b - a) / n as f64;
        let mut k = 0;
        let z = (0..=n)
            .map(|i| {
                let y = a + step * i as f64;
                while k + 2 < ys.len() && y > ys[k + 1] {
                    k += 1;
                }
                spline_segment(ys[k], ys[k + 1] - ys[k], zs[k], zs[k + 1], m[k], m[k + 1], y).0
            })
            .collect();
        let face = FACE_SLOPE_DEG.to_radians().tan();
        let flange_back = (kind == ProfileKind::Wheel && (zs[1] - zs[0]) / (ys[1] - ys[0]) > face).then_some(a);
        Ok(Self::on_grid(name.to_string(), kind, a, step, z, flange_back))
    }

    fn on_grid(name: String, kind: ProfileKind, start: f64, step: f64, z: Vec<f64>, flange_back: Option<f64>) -> Self {
        let ys: Vec<f64> = (0..z.len()).map(|i| start + step * i as f64).collect();
        let m = natural_spline(&ys, &z);
        Self {
            name,
            kind,
            start,
            step,
            inv_step: 1.0 / step,
            z,
            m,
            flange_back,
        }
    }

    /// y of a wheel's flange back (its inner face) in the profile's frame, m, if the profile says where
    /// it is (see [`super::placement`] for the rule when it does not).
    pub fn flange_back(&self) -> Option<f64> {
        self.flange_back
    }

    /// The same profile with its flange back at y (m, in the profile's frame).
    pub fn with_flange_back(mut self, y: f64) -> Self {
        self.flange_back = Some(y);
        self
    }

    /// The range of y the profile covers, m.
    pub fn range(&self) -> (f64, f64) {
        (self.start, self.start + self.step * (self.z.len() - 1) as f64)
    }

    /// (z, dz/dy, d²z/dy²) at y; outside the range the end segments continue as their cubics.
    #[inline]
    pub fn eval(&self, y: f64) -> (f64, f64, f64) {
        let last = self.z.len() - 2;
        let t = (y - self.start) / self.step;
        let i = if t <= 0.0 { 0 } else { (t as usize).min(last) };
        let y0 = self.start + self.step * i as f64;
        spline_segment(y0, self.step, self.z[i], self.z[i + 1], self.m[i], self.m[i + 1], y)
    }

    /// z at y: the value of [`Self::eval`] without its derivatives and divisions (the contact search
    /// evaluates it some thousand times a search).
    #[inline]
    pub fn z(&self, y: f64) -> f64 {
        let last = self.z.len() - 2;
        let t = (y - self.start) * self.inv_step;
        let i = if t <= 0.0 { 0 } else { (t as usize).min(last) };
        let b = t - i as f64;
        let a = 1.0 - b;
        let h2_6 = self.step * self.step * (1.0 / 6.0);
        a * self.z[i] + b * self.z[i + 1] + ((a * a * a - a) * self.m[i] + (b * b * b - b) * self.m[i + 1]) * h2_6
    }

    /// The grid points (y, z), m.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.z
            .iter()
            .enumerate()
            .map(|(i, &z)| (self.start + self.step * i as f64, z))
    }

    /// The same profile with z replaced by `f(y, z)` on the grid (used to cut a flat into a tread).
    pub fn mapped(&self, name: String, f: impl Fn(f64, f64) -> f64) -> Self {
        let z = self.points().map(|(y, z)| f(y, z)).collect();
        Self::on_grid(name, self.kind, self.start, self.step, z, self.flange_back)
    }
}

/// Second derivatives of the natural cubic spline through (x, y), by the tridiagonal (Thomas) solve.
fn natural_spline(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    // Rows i = 1 … n−2: h0·m[i−1] + 2(h0 + h1)·m[i] + h1·m[i+1] = 6·(Δ1/h1 − Δ0/h0).
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    for i in 1..n - 1 {
        let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
        let rhs = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
        let diag = 2.0 * (h0 + h1) - h0 * c[i - 1];
        c[i] = h1 / diag;
        d[i] = (rhs - h0 * d[i - 1]) / diag;
    }
    for i in (1..n - 1).rev() {
        m[i] = d[i] - c[i] * m[i + 1];
    }
    m
}

/// The spline on [x0, x0 + h] with end values z0, z1 and second derivatives m0, m1, at x.
#[inline]
fn spline_segment(x0: f64, h: f64, z0: f64, z1: f64, m0: f64, m1: f64, x: f64) -> (f64, f64, f64) {
    let (a, b) = ((x0 + h - x) / h, (x - x0) / h);
    let z = a * z0 + b * z1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
    let dz = (z1 - z0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
    let d2z = a * m0 + b * m1;
    (z, dz, d2z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spline_of_a_circle_recovers_slope_and_curvature() {
        let r = 0.3;
        let pts: Vec<(f64, f64)> = (0..=200)
            .map(|i| {
                let y = -0.02 + 0.04 * i as f64 / 200.0;
                (y, (r * r - y * y).sqrt() - r)
            })
            .collect();
        let p = Profile::from_points("circle", ProfileKind::Rail, &pts).unwrap();
        for y in [-0.015, -0.003, 0.0, 0.0071, 0.012] {
            let (z, dz, d2z) = p.eval(y);
            let w = (r * r - y * y).sqrt();
            assert!((z - (w - r)).abs() < 1e-10, "{y}: {z}");
            assert!((dz + y / w).abs() < 1e-7, "{y}: {dz}");
            assert!((d2z + r * r / (w * w * w)).abs() < 1e-3 / r, "{y}: {d2z}");
        }
        // The fast value is the spline's, on the grid, between its points and beyond its ends.
        for k in -30..=230 {
            let y = -0.02 + 0.04 * k as f64 / 200.0 + 1.3e-5;
            assert!((p.z(y) - p.eval(y).0).abs() < 1e-15, "{y}");
        }
    }

    #[test]
    fn standard_profiles_follow_their_definitions_between_grid_points() {
        for s in Standard::ALL {
            let shape = s.shape();
            let p = Profile::standard(s);
            let (a, b) = p.range();
            // Stay clear of the flange back, where the wheel profile turns vertical.
            let (mut worst, mut at): (f64, f64) = (0.0, 0.0);
            for i in 0..997 {
                let y = a + 0.5e-3 + (b - a - 1e-3) * (i as f64 + 0.37) / 997.0;
                let (exact, slope, _) = shape.eval(crate::units::m_to_mm(y));
                // Where the profile turns near vertical (a rail's gauge flank, steeper than 80°) z(y)
                // changes too fast for the grid; no contact angle reaches that far.
                if slope.abs() > 80f64.to_radians().tan() {
                    continue;
                }
                let exact = mm_to_m(exact);
                if (p.z(y) - exact).abs() > worst {
                    (worst, at) = ((p.z(y) - exact).abs(), y);
                }
            }
            assert!(worst < 1e-7, "{}: {worst:e} at {at}", s.name());
        }
    }

    #[test]
    fn bad_point_lists_are_refused_with_their_position() {
        let few = [(0.0, 0.0), (1e-3, 0.0)];
        assert!(matches!(
            Profile::from_points("p", ProfileKind::Wheel, &few),
            Err(ContactError::TooFewPoints { found: 2, .. })
        ));
        let back = [(0.0, 0.0), (1e-3, 0.0), (0.5e-3, 0.0), (2e-3, 0.0)];
        assert!(matches!(
            Profile::from_points("p", ProfileKind::Wheel, &back),
            Err(ContactError::NotIncreasing { index: 2, .. })
        ));
    }
}
