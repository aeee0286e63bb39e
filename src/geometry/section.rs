//! The centre section (y = 0) of the flat: rolling circle, new-flat crown and the worn cubics
//! (Eqs. 1, 6–9). Every other section is a scaled copy of this one (see [`super::surface`]).
//!
//! Frame: x along the rolling direction with the flat centre at 0, z radial from the tangent plane at the
//! lowest point of the unworn wheel, positive into the wheel. Material is gone where z exceeds r(x).

use super::params::{FlatDims, ParamError, Stage, check_shape};

/// Unworn rolling circle r(x) = Rw − sqrt(Rw² − x²), Eq. (7), written as x²/(Rw + sqrt(Rw² − x²))
/// to avoid cancellation for |x| ≪ Rw.
pub fn rolling_circle(radius: f64, x: f64) -> f64 {
    x * x / (radius + (radius * radius - x * x).sqrt())
}

/// r'(x) = x / sqrt(Rw² − x²).
pub fn rolling_circle_slope(radius: f64, x: f64) -> f64 {
    x / (radius * radius - x * x).sqrt()
}

/// Second-order Taylor remainder of S(x) = sqrt(R² − x²) about x0, divided by δ²:
/// [S(x0 + δ) − S(x0) − S'(x0)·δ] / δ², in a form free of cancellation (no difference of nearly equal
/// terms, no division by δ), so it stays exact as δ → 0 where it tends to S''(x0)/2 = −R²/(2·S0³).
/// Used to evaluate the constraint margins of Eq. (13) right up to the worn region's ends.
pub fn circle_taylor_remainder(radius: f64, x0: f64, delta: f64) -> f64 {
    let s0 = (radius * radius - x0 * x0).sqrt();
    let x = x0 + delta;
    let s = (radius * radius - x * x).max(0.0).sqrt();
    -(x0 * (2.0 * x0 + delta) / (s + s0) + s0) / (s0 * (s + s0))
}

/// The new-flat crown on the centre section, F_I(x) = c·sqrt(1 − x²/a²) + d0 for |x| ≤ a (Eqs. 1 and 9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crown {
    /// Half-length a = L0/2, m.
    pub half_length: f64,
    /// Crown height c = d − d0, m.
    pub height: f64,
    /// Nominal depth d0, m: the crown's value at x = ±a, where it meets the rolling circle.
    pub base: f64,
}

impl Crown {
    pub fn of(dims: &FlatDims) -> Self {
        Self {
            half_length: dims.half_length,
            height: dims.crown_height,
            base: dims.nominal_depth,
        }
    }

    /// F_I(x); `x` must lie in [−a, a].
    pub fn value(&self, x: f64) -> f64 {
        let u = x / self.half_length;
        self.height * (1.0 - u * u).max(0.0).sqrt() + self.base
    }

    /// F_I'(x), infinite at x = ±a when α > 1.
    pub fn slope(&self, x: f64) -> f64 {
        if self.height == 0.0 {
            return 0.0;
        }
        let u = x / self.half_length;
        -self.height * u / (self.half_length * (1.0 - u * u).sqrt())
    }
}

/// The worn-region cubic g(x) of Eq. (8), fixed by the Hermite conditions of Eq. (6): value and slope of
/// the rolling circle at x1, value and slope of the crown at x2. Stored in the local variable
/// t = (x − x1)/h, h = x2 − x1, as g = k0 + k1·t + k2·t² + k3·t³, which keeps the coefficients well
/// scaled (the power form in x has coefficients spanning ten decades).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WornCubic {
    /// Start x1 of the worn region, m.
    pub start: f64,
    /// Length h = x2 − x1 of the worn region, m.
    pub length: f64,
    /// Coefficients in t.
    pub k: [f64; 4],
}

impl WornCubic {
    /// The cubic with g(x1) = p0, g'(x1) = m0, g(x2) = p1, g'(x2) = m1.
    pub fn hermite(x1: f64, p0: f64, m0: f64, x2: f64, p1: f64, m1: f64) -> Self {
        let h = x2 - x1;
        let (s0, s1) = (m0 * h, m1 * h);
        Self {
            start: x1,
            length: h,
            k: [p0, s0, 3.0 * (p1 - p0) - 2.0 * s0 - s1, 2.0 * (p0 - p1) + s0 + s1],
        }
    }

    /// The leading worn cubic of the centre section for (β, γ): x1 = −β·a, x2 = −(β − 2γ)·a.
    pub fn leading(dims: &FlatDims, beta: f64, gamma: f64) -> Self {
        let a = dims.half_length;
        let (x1, x2) = (-beta * a, -(beta - 2.0 * gamma) * a);
        let crown = Crown::of(dims);
        let rw = dims.wheel_radius;
        Self::hermite(
            x1,
            rolling_circle(rw, x1),
            rolling_circle_slope(rw, x1),
            x2,
            crown.value(x2),
            crown.slope(x2),
        )
    }

    /// End x2 of the worn region, m.
    pub fn end(&self) -> f64 {
        self.start + self.length
    }

    /// g at local parameter t ∈ [0, 1].
    pub fn at(&self, t: f64) -> f64 {
        let k = &self.k;
        k[0] + t * (k[1] + t * (k[2] + t * k[3]))
    }

    /// [g(t) − g(0) − g_t(0)·t] / t² = k2 + k3·t, exact for every t.
    pub fn remainder_from_start(&self, t: f64) -> f64 {
        self.k[2] + self.k[3] * t
    }

    /// [g(1 − τ) − g(1) + g_t(1)·τ] / τ² = g_tt(1)/2 − k3·τ, exact for every τ.
    pub fn remainder_from_end(&self, tau: f64) -> f64 {
        self.k[2] + 3.0 * self.k[3] - self.k[3] * tau
    }

    /// g(x).
    pub fn value(&self, x: f64) -> f64 {
        self.at((x - self.start) / self.length)
    }

    /// g'(x).
    pub fn slope(&self, x: f64) -> f64 {
        let t = (x - self.start) / self.length;
        let k = &self.k;
        (k[1] + t * (2.0 * k[2] + 3.0 * t * k[3])) / self.length
    }

    /// Coefficients (a1, a2, a3, a4) of g(x) = a1·x³ + a2·x² + a3·x + a4 as written in Eq. (8).
    pub fn power_coefficients(&self) -> [f64; 4] {
        let (x1, h) = (self.start, self.length);
        let k = &self.k;
        // Expand k0 + k1·t + k2·t² + k3·t³ with t = (x − x1)/h.
        let (c1, c2, c3) = (k[1] / h, k[2] / (h * h), k[3] / (h * h * h));
        [
            c3,
            c2 - 3.0 * c3 * x1,
            c1 - 2.0 * c2 * x1 + 3.0 * c3 * x1 * x1,
            k[0] - c1 * x1 + c2 * x1 * x1 - c3 * x1 * x1 * x1,
        ]
    }
}

/// Smallest and largest β of the search space (the paper's (1, 5]).
pub const BETA_RANGE: (f64, f64) = (1.0, 5.0);

/// The largest β of the search: 5, or less where a longer flat would not fit on the wheel.
pub fn max_beta(dims: &FlatDims) -> f64 {
    (0.5 * dims.wheel_radius / dims.half_length).min(BETA_RANGE.1)
}

/// Whether a flat of length β·L0 fits the model: its half-length at most Rw/2 (a 60° arc), so that it
/// stays a part of the tread rather than a cut through the wheel.
pub fn fits_on_wheel(dims: &FlatDims, beta: f64) -> bool {
    beta * dims.half_length <= 0.5 * dims.wheel_radius
}

/// The centre section of a flat with given (β, γ). Building one checks only that (β, γ) is structurally
/// valid (the worn region ends on the crown); whether it is feasible (Eq. 13) is the domain's question,
/// so this type can also describe the infeasible shapes the domain rejects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentreSection {
    pub dims: FlatDims,
    pub beta: f64,
    pub gamma: f64,
    pub crown: Crown,
    /// The leading worn cubic; `None` for the new flat. The trailing one is its mirror image.
    pub worn: Option<WornCubic>,
}

impl CentreSection {
    pub fn new(dims: FlatDims, beta: f64, gamma: f64) -> Result<Self, ParamError> {
        check_shape(beta, gamma)?;
        if !fits_on_wheel(&dims, beta) {
            return Err(ParamError::TooLong {
                length_mm: crate::units::m_to_mm(2.0 * beta * dims.half_length),
                radius_mm: crate::units::m_to_mm(dims.wheel_radius),
                beta_max: max_beta(&dims),
            });
        }
        let worn = (Stage::of(beta, gamma) != Stage::New).then(|| WornCubic::leading(&dims, beta, gamma));
        Ok(Self {
            dims,
            beta,
            gamma,
            crown: Crown::of(&dims),
            worn,
        })
    }

    pub fn stage(&self) -> Stage {
        Stage::of(self.beta, self.gamma)
    }

    /// Half of the flat length, L/2 = β·a, m.
    pub fn half_length(&self) -> f64 {
        self.beta * self.dims.half_length
    }

    /// Half-length of the remaining crown, L/2 − l = (β − 2γ)·a, m (0 in Stage III).
    pub fn crown_half_length(&self) -> f64 {
        (self.beta - 2.0 * self.gamma).max(0.0) * self.dims.half_length
    }

    /// Unworn rolling circle r(x).
    pub fn rolling(&self, x: f64) -> f64 {
        rolling_circle(self.dims.wheel_radius, x)
    }

    /// The surface F(x) of the centre section (Eq. 12 on y = 0): crown in the middle, worn cubics at
    /// both ends (mirror images), rolling circle outside.
    pub fn surface(&self, x: f64) -> f64 {
        let ax = x.abs();
        if ax >= self.half_length() {
            self.rolling(x)
        } else if ax <= self.crown_half_length() {
            self.crown.value(x)
        } else {
            // Only reachable with a worn region: L/2 > crown half-length.
            self.worn.map_or_else(|| self.rolling(x), |g| g.value(-ax))
        }
    }

    /// Radius deviation F(x) − r(x) ≥ 0: the depth of the flat below the unworn tread.
    pub fn deviation(&self, x: f64) -> f64 {
        if x.abs() >= self.half_length() {
            return 0.0;
        }
        self.surface(x) - self.rolling(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::params::FlatParams;

    fn dims() -> FlatDims {
        FlatDims::of(&FlatParams::default()).unwrap()
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    #[test]
    fn rolling_circle_matches_direct_formula() {
        let (r, x) = (0.46, 0.03);
        assert!(rel(rolling_circle(r, x), r - (r * r - x * x).sqrt()) < 1e-12);
    }

    #[test]
    fn worn_cubic_is_c1_at_both_ends() {
        let dims = dims();
        for (beta, gamma) in [(1.5, 0.4), (2.0, 1.0), (3.0, 1.2), (1.2, 0.15)] {
            let g = WornCubic::leading(&dims, beta, gamma);
            let crown = Crown::of(&dims);
            let (x1, x2) = (g.start, g.end());
            let rw = dims.wheel_radius;
            assert!(rel(g.value(x1), rolling_circle(rw, x1)) < 1e-14);
            assert!(rel(g.slope(x1), rolling_circle_slope(rw, x1)) < 1e-12);
            assert!(rel(g.value(x2), crown.value(x2)) < 1e-14);
            let slope_scale = crown.slope(x2).abs().max(rolling_circle_slope(rw, x1).abs());
            assert!((g.slope(x2) - crown.slope(x2)).abs() < 1e-12 * slope_scale);
        }
    }

    #[test]
    fn power_coefficients_reproduce_the_cubic() {
        let g = WornCubic::leading(&dims(), 2.0, 0.8);
        let [a1, a2, a3, a4] = g.power_coefficients();
        for i in 0..=10 {
            let x = g.start + g.length * i as f64 / 10.0;
            let power = ((a1 * x + a2) * x + a3) * x + a4;
            assert!((power - g.value(x)).abs() < 1e-12, "{power} vs {}", g.value(x));
        }
    }

    #[test]
    fn stage_iii_is_the_hermite_interpolant_and_has_no_kink_at_the_centre() {
        let dims = dims();
        let s = CentreSection::new(dims, 2.0, 1.0).unwrap();
        assert_eq!(s.stage(), Stage::CompletelyWorn);
        assert!(rel(s.deviation(0.0), 0.6e-3) < 1e-13);
        // Interior values against the cubic Hermite basis in x, with the end conditions written out here:
        // the rolling circle at x1 = −L/2 = −2a, the crown's top (F_I = d, F_I' = 0) at x2 = 0.
        let rw = dims.wheel_radius;
        let x1 = -2.0 * dims.half_length;
        let h = -x1;
        let (p0, m0) = (rw - (rw * rw - x1 * x1).sqrt(), x1 / (rw * rw - x1 * x1).sqrt());
        let (p1, m1) = (dims.depth, 0.0);
        for i in 1..10 {
            let t = i as f64 / 10.0;
            let (t2, t3) = (t * t, t * t * t);
            let hermite = (2.0 * t3 - 3.0 * t2 + 1.0) * p0
                + (t3 - 2.0 * t2 + t) * h * m0
                + (3.0 * t2 - 2.0 * t3) * p1
                + (t3 - t2) * h * m1;
            let x = x1 + h * t;
            assert!(
                (s.surface(x) - hermite).abs() < 1e-14,
                "{x}: {} vs {hermite}",
                s.surface(x)
            );
            assert!(
                (s.surface(-x) - hermite).abs() < 1e-14,
                "trailing cubic mirrors the leading one"
            );
        }
        // The two cubics meet without a kink: the surface's own difference quotient at 0 falls like δ.
        let quotient = |delta: f64| (s.deviation(0.0) - s.deviation(delta)) / delta;
        let (coarse, fine) = (quotient(1e-4), quotient(1e-5));
        assert!(coarse > 0.0 && fine < 0.2 * coarse, "{coarse:e}, {fine:e}");
    }

    #[test]
    fn alpha_one_is_the_chord() {
        let dims = FlatDims::new(0.4e-3, 1.0, 0.46, 0.3).unwrap();
        let s = CentreSection::new(dims, 1.0, 0.0).unwrap();
        for i in 0..=20 {
            let x = dims.half_length * (i as f64 / 10.0 - 1.0);
            assert!((s.surface(x) - 0.4e-3).abs() < 1e-15, "flat chord at depth d");
        }
        assert!((s.deviation(0.0) - 0.4e-3).abs() < 1e-15);
        assert!(s.deviation(dims.half_length).abs() < 1e-15);
    }

    #[test]
    fn new_flat_crown_meets_rolling_circle_at_corners() {
        let dims = dims();
        let s = CentreSection::new(dims, 1.0, 0.0).unwrap();
        assert!(s.deviation(dims.half_length).abs() < 1e-15);
        assert!(rel(s.deviation(0.0), dims.depth) < 1e-13);
    }

    #[test]
    fn too_long_flat_is_rejected() {
        let dims = FlatDims::new(5e-3, 1.0, 0.1, 0.3).unwrap();
        let err = CentreSection::new(dims, 5.0, 2.5).unwrap_err();
        assert!(matches!(err, ParamError::TooLong { .. }), "{err}");
    }
}
