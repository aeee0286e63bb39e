//! The Hertz contact coefficient G of P = (δ/G)^(3/2) from the principal curvatures at the contact point.
//!
//! Hertz's elliptical contact (Johnson, Contact Mechanics, 1985, §4.2, Eqs. 4.39–4.41): with the relative
//! curvatures A ≤ B (A = ½(κ_w,roll + κ_r,roll), B = ½(κ_w,lat + κ_r,lat) for aligned principal axes),
//! the ellipse's eccentricity e (b/a = sqrt(1 − e²)) solves
//!   B/A = [(a/b)²·E(e) − K(e)] / [K(e) − E(e)],
//! and with 1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2 the load and approach are
//!   P = (2/3)·π·a·b·p0,   δ = p0·b·K(e)/E*,   A = p0·b·[K(e) − E(e)]/(E*·a²·e²).
//! Eliminating a, b and p0: δ = G·P^(2/3) with
//!   G = K(e)·(3/(2π))^(2/3)·(A·e²/(K(e) − E(e)))^(1/3)·E*^(−2/3).
//! For a sphere of radius R on a plane (A = B = 1/(2R), e → 0) this is the closed form
//! G = (9/(16·R·E*²))^(1/3).

use super::ContactError;
use std::f64::consts::PI;

/// Elastic constants of the two bodies.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Elastic {
    /// Young's modulus, Pa (wheel and rail steel alike).
    pub young: f64,
    /// Poisson's ratio.
    pub poisson: f64,
}

impl Default for Elastic {
    /// Wheel and rail steel: E = 2.1e11 Pa, ν = 0.3.
    fn default() -> Self {
        Self {
            young: 2.1e11,
            poisson: 0.3,
        }
    }
}

impl Elastic {
    /// The constants from the shear modulus G (Pa) and Poisson's ratio: E = 2G(1 + ν).
    pub fn from_shear(shear: f64, poisson: f64) -> Self {
        Self {
            young: 2.0 * shear * (1.0 + poisson),
            poisson,
        }
    }

    /// E* for two bodies of this material.
    pub fn contact_modulus(&self) -> f64 {
        self.young / (2.0 * (1.0 - self.poisson * self.poisson))
    }
}

/// Complete elliptic integrals K(m) and E(m) of parameter m = e², by the arithmetic–geometric mean.
pub fn elliptic_ke(m: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0, (1.0 - m).sqrt());
    let mut c = m.sqrt();
    let (mut sum, mut pow) = (0.5 * c * c, 0.5);
    for _ in 0..40 {
        if (a - b).abs() <= 1e-16 * a {
            break;
        }
        let an = 0.5 * (a + b);
        c = 0.5 * (a - b);
        b = (a * b).sqrt();
        a = an;
        pow *= 2.0;
        sum += pow * c * c;
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// [K − E]/m and [E/(1−m) − K]/m, both finite as m → 0 (series for small m).
fn ratios(m: f64) -> (f64, f64) {
    if m < 1e-6 {
        // K − E = (π/2)(m/2 + 3m²/16 …), E/(1−m) − K = (π/2)(m/2 + 9m²/16 …).
        let h = PI / 2.0;
        return (h * (0.5 + 3.0 * m / 16.0), h * (0.5 + 9.0 * m / 16.0));
    }
    let (k, e) = elliptic_ke(m);
    ((k - e) / m, (e / (1.0 - m) - k) / m)
}

/// m = e² of Hertz's ellipse whose relative curvatures have the ratio B/A = `target` ≥ 1. B/A as a function
/// of m rises from 1 (m = 0) without bound (m → 1); bisect in m.
fn eccentricity_sq(target: f64) -> f64 {
    let ratio = |m: f64| {
        let (ke, ek) = ratios(m);
        ek / ke
    };
    let (mut lo, mut hi) = (0.0, 1.0 - 1e-15);
    if target > 1.0 {
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if ratio(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-15 {
                break;
            }
        }
    } else {
        hi = 0.0;
    }
    0.5 * (lo + hi)
}

/// The relative curvatures as (smaller, larger), checked Hertzian.
fn ordered(a: f64, b: f64) -> Result<(f64, f64), ContactError> {
    if !(a > 0.0 && b > 0.0 && a.is_finite() && b.is_finite()) {
        return Err(ContactError::NotHertzian { a, b });
    }
    Ok(if a <= b { (a, b) } else { (b, a) })
}

/// G, m/N^(2/3), from the relative curvatures A and B (1/m, both > 0; their order does not matter) and
/// the combined modulus E* (Pa).
pub fn coefficient_from_relative(a: f64, b: f64, modulus: f64) -> Result<f64, ContactError> {
    let (small, large) = ordered(a, b)?;
    let m = eccentricity_sq(large / small);
    let (k, _) = elliptic_ke(m);
    let (ke, _) = ratios(m);
    Ok(k * (3.0 / (2.0 * PI)).powf(2.0 / 3.0) * (small / ke).powf(1.0 / 3.0) * modulus.powf(-2.0 / 3.0))
}

/// Hertz's ellipse under `load` (N) for the relative curvatures `a` along x and `b` along y (1/m) and the
/// combined modulus E* (Pa): the semi-axes along x and y (m) and the peak pressure p0 (Pa). With δ = G·P^(2/3),
/// δ = p0·b'·K/E* and P = (2/3)·π·a'·b'·p0 the major semi-axis is a' = 3·P·K/(2π·E*·δ), b' = a'·sqrt(1 − e²);
/// the major axis lies along the smaller relative curvature.
pub fn ellipse(a: f64, b: f64, modulus: f64, load: f64) -> Result<(f64, f64, f64), ContactError> {
    let (small, large) = ordered(a, b)?;
    let m = eccentricity_sq(large / small);
    let (k, _) = elliptic_ke(m);
    let delta = coefficient_from_relative(a, b, modulus)? * load.powf(2.0 / 3.0);
    let major = 3.0 * load * k / (2.0 * PI * modulus * delta);
    let minor = major * (1.0 - m).sqrt();
    let p0 = 3.0 * load / (2.0 * PI * major * minor);
    Ok(if a <= b { (major, minor, p0) } else { (minor, major, p0) })
}

/// G, m/N^(2/3), from the principal curvatures at the contact point (1/m, convex positive, as
/// [`super::search::Contact`] reports them): the wheel along and across the tread, the rail across the
/// head (straight along the track). This is the function the dynamics calls.
pub fn coefficient(
    wheel_rolling: f64,
    wheel_lateral: f64,
    rail_lateral: f64,
    elastic: &Elastic,
) -> Result<f64, ContactError> {
    let a = 0.5 * wheel_rolling;
    let b = 0.5 * (wheel_lateral + rail_lateral);
    coefficient_from_relative(a, b, elastic.contact_modulus())
}

/// Zhai's fitted coefficients, m/N^(2/3), wheel radius R in m: 4.57·R^−0.149·1e−8 for a conical tread,
/// 3.86·R^−0.115·1e−8 for a worn tread (Zhai, Vehicle–Track Coupled Dynamics).
pub fn zhai(radius: f64, worn: bool) -> f64 {
    if worn {
        3.86e-8 * radius.powf(-0.115)
    } else {
        4.57e-8 * radius.powf(-0.149)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elliptic_integrals_match_known_values() {
        let (k, e) = elliptic_ke(0.0);
        assert!((k - PI / 2.0).abs() < 1e-15 && (e - PI / 2.0).abs() < 1e-15);
        // K(0.5) and E(0.5) (Abramowitz & Stegun, Table 17.1).
        let (k, e) = elliptic_ke(0.5);
        assert!((k - 1.854_074_677_301_372).abs() < 1e-13, "{k}");
        assert!((e - 1.350_643_881_047_675).abs() < 1e-13, "{e}");
    }

    #[test]
    fn sphere_on_plane_reduces_to_the_closed_form() {
        let es = Elastic::default().contact_modulus();
        for r in [0.01, 0.3, 0.46] {
            let g = coefficient(1.0 / r, 1.0 / r, 0.0, &Elastic::default()).unwrap();
            let closed = (9.0 / (16.0 * r * es * es)).powf(1.0 / 3.0);
            assert!((g / closed - 1.0).abs() < 1e-9, "{r}: {g} vs {closed}");
        }
        // Nearly a sphere: continuous across the small-m series.
        let g = coefficient(1.0 / 0.46, 1.0 / 0.46 * (1.0 + 1e-7), 0.0, &Elastic::default()).unwrap();
        let closed = (9.0 / (16.0 * 0.46 * es * es)).powf(1.0 / 3.0);
        assert!((g / closed - 1.0).abs() < 1e-7);
    }

    #[test]
    fn the_load_from_g_matches_the_ellipse_equations() {
        // Pick e, build A and B and the load of Johnson's equations directly, then recover δ.
        let es = Elastic::default().contact_modulus();
        let (m, a_semi, p0) = (0.6_f64, 6e-3, 1.0e9);
        let (k, e) = elliptic_ke(m);
        let b_semi = a_semi * (1.0 - m).sqrt();
        let a = p0 * b_semi * (k - e) / (es * a_semi * a_semi * m);
        let b = p0 * b_semi * ((a_semi / b_semi).powi(2) * e - k) / (es * a_semi * a_semi * m);
        let load = 2.0 / 3.0 * PI * a_semi * b_semi * p0;
        let delta = p0 * b_semi * k / es;
        let g = coefficient_from_relative(b, a, es).unwrap();
        assert!((g * load.powf(2.0 / 3.0) / delta - 1.0).abs() < 1e-9);
    }

    #[test]
    fn conformal_contact_is_refused() {
        let err = coefficient(1.0 / 0.46, -1.0 / 0.29, 1.0 / 0.3, &Elastic::default()).unwrap_err();
        assert!(matches!(err, ContactError::NotHertzian { .. }), "{err}");
    }
}
