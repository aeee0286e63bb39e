//! The feasible domain of (β, γ), Eqs. (13)–(14): wear only removes material, so each worn cubic must
//! lie on or inside both the rolling circle (g ≥ r, else error type E) and the new-flat crown
//! (g ≥ F_I where the crown exists, else error type B).
//!
//! Because every lateral section is a scaled copy of the centre section (see [`super::surface`]), a
//! shape is feasible on every section exactly when it is feasible on the centre one; the domain is
//! therefore computed there. The paper's grid search over the generated surface, which checks these
//! margins point by point, lives in [`super::grid_search`] (it needs the surface, which needs this
//! module's feasibility check); its names are re-exported here.

pub use super::grid_search::{GridDomain, GridOptions, grid_domain};
use super::params::{FlatDims, ParamError, Parameter, STAGE_III_TOLERANCE, check_shape};
pub use super::section::{BETA_RANGE, max_beta};
use super::section::{WornCubic, circle_taylor_remainder, fits_on_wheel};
use crate::numerics::{brent_root, sampled_minimum};
use serde::Serialize;

/// A margin above −this counts as met (relative to the depth; ~1e-9 of d is far below any measurement).
pub const MARGIN_TOLERANCE: f64 = 1e-9;

/// Samples per margin evaluation before golden refinement. The normalised margins are smooth and
/// nearly linear in t, so a coarse scan finds the basin of the minimum.
const MARGIN_SAMPLES: usize = 12;

/// Constraint margins of one shape, dimensionless (divided by the depth d). Both are ≥ 0 exactly when the
/// shape is feasible; each is a continuous function of (β, γ) whose zero is a domain boundary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Margins {
    /// Type E margin: min over the worn region of (g − r) / (d·t²), t = (x − x1)/(x2 − x1). Dividing by
    /// t² removes the double zero at x1 that the C1 joint forces, so the sign is decided by the shape.
    pub rolling: f64,
    /// Type B margin: min over the crown part of the worn region of (g − F_I) / (d·(1 − t)²).
    pub crown: f64,
}

impl Margins {
    /// Both constraints met; a NaN margin (a shape the formulas cannot evaluate) is not met.
    pub fn is_feasible(&self) -> bool {
        self.violation().is_none()
    }

    /// The constraint that fails, if any.
    pub fn violation(&self) -> Option<Violation> {
        if !met(self.rolling) {
            Some(Violation::BelowRollingCircle)
        } else if !met(self.crown) {
            Some(Violation::BelowCrown)
        } else {
            None
        }
    }
}

/// A margin meets its constraint within the tolerance; NaN does not.
fn met(margin: f64) -> bool {
    margin >= -MARGIN_TOLERANCE
}

/// The two error types of the paper's Fig. 5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Violation {
    /// Type E: the cubic leaves the rolling circle (g < r), below γ_L.
    BelowRollingCircle,
    /// Type B: the cubic leaves the new-flat crown (g < F_I), above γ_U.
    BelowCrown,
}

impl Violation {
    pub fn describe(self) -> &'static str {
        match self {
            Violation::BelowRollingCircle => "type E, the worn cubic would add material outside the rolling circle",
            Violation::BelowCrown => "type B, the worn cubic would add material outside the new-flat crown",
        }
    }
}

/// Margins of the structurally valid shape (β, γ) ≠ (1, 0). The new flat has no worn region and
/// meets both constraints trivially.
///
/// The cubic shares value and slope with the rolling circle at x1 and with the crown at x2, so both
/// differences are τ²·(difference of Taylor remainders); evaluating the remainders directly
/// ([`circle_taylor_remainder`]) gives the normalised margins without cancellation, right up to the ends.
pub fn margins(dims: &FlatDims, beta: f64, gamma: f64) -> Margins {
    if beta == 1.0 && gamma == 0.0 {
        return Margins {
            rolling: f64::INFINITY,
            crown: f64::INFINITY,
        };
    }
    let g = WornCubic::leading(dims, beta, gamma);
    let (x1, h, x2, d) = (g.start, g.length, g.end(), dims.depth);

    // g − r = t²·[(k2 + k3·t) − h²·rem_r(t)], where r = Rw − S_Rw(x) so rem_r = −rem_S.
    let rw = dims.wheel_radius;
    let rolling_ratio = |t: f64| (g.remainder_from_start(t) + h * h * circle_taylor_remainder(rw, x1, h * t)) / d;
    let (_, rolling) = sampled_minimum(rolling_ratio, 0.0, 1.0, MARGIN_SAMPLES);

    // F_I = d0 + (c/a)·S_a(x); with τ = 1 − t, g − F_I = τ²·[rem_g(τ) − (c/a)·h²·rem_S(τ)].
    // The crown exists from x = −a on, which lies inside the worn region once β > 1.
    let (a, c) = (dims.half_length, dims.crown_height);
    let tau_max = ((x2 + a) / h).min(1.0);
    let crown_ratio =
        |tau: f64| (g.remainder_from_end(tau) - (c / a) * h * h * circle_taylor_remainder(a, x2, -h * tau)) / d;
    let (_, crown) = sampled_minimum(crown_ratio, 0.0, tau_max, MARGIN_SAMPLES + 4);
    Margins { rolling, crown }
}

/// The feasible γ interval at one β.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GammaBounds {
    pub lower: f64,
    pub upper: f64,
}

impl GammaBounds {
    /// γ_U = β/2: the completely worn flat is reachable at this β (β ≥ β_C).
    pub fn reaches_stage_iii(&self, beta: f64) -> bool {
        self.upper >= beta / 2.0 - STAGE_III_TOLERANCE * beta
    }
}

/// The exact boundaries γ_L(β), γ_U(β) for d, α, Rw, Rr. `None` when no γ is feasible at this β (deep
/// flats on small wheels close the band at large β, where even γ = β/2 dips below the rolling circle)
/// or the flat does not fit on the wheel. β = 1 is the new flat (γ = 0 only).
///
/// Along γ the type E margin rises and the type B margin falls (checked against a dense scan in the
/// tests), so γ_L is the root of the first and γ_U the root of the second, or β/2 where the second is
/// still met there (β ≥ β_C). Both roots are refined by Brent's method to 1e-12 in γ.
pub fn gamma_bounds(dims: &FlatDims, beta: f64) -> Option<GammaBounds> {
    if !(BETA_RANGE.0..=BETA_RANGE.1).contains(&beta) || !fits_on_wheel(dims, beta) {
        return None;
    }
    if beta == 1.0 {
        return Some(GammaBounds { lower: 0.0, upper: 0.0 });
    }
    const X_TOL: f64 = 1e-12;
    let hi = beta / 2.0;
    // γ = (β − 1)/2 itself is excluded: there the worn region ends on the crown's vertical tangent.
    let lo = (beta - 1.0) / 2.0 + 1e-9;
    let at_hi = margins(dims, beta, hi);
    if at_hi.rolling < -MARGIN_TOLERANCE {
        return None;
    }
    // Boundaries at the zeros of the margins, so that the boundary values themselves pass the
    // feasibility test (which allows MARGIN_TOLERANCE) with room for rounding.
    let rolling = |gamma: f64| margins(dims, beta, gamma).rolling;
    // γ = β/2 meets the rolling-circle constraint (checked above), so a failed bracket can only mean
    // the margin ends within the tolerance below zero there: then the boundary is β/2.
    let lower = if rolling(lo) >= -MARGIN_TOLERANCE {
        lo
    } else {
        brent_root(rolling, lo, hi, X_TOL).unwrap_or(hi)
    };
    let upper = if at_hi.crown >= -MARGIN_TOLERANCE {
        hi
    } else {
        let crown = |gamma: f64| margins(dims, beta, gamma).crown;
        if !met(crown(lower)) {
            return None;
        }
        brent_root(crown, lower, hi, X_TOL).unwrap_or(lower)
    };
    (lower <= upper).then_some(GammaBounds { lower, upper })
}

/// The critical β_C: the smallest β at which the completely worn flat (γ = β/2) is feasible.
/// Found by scanning β over (1, [`max_beta`]] and refining the first sign change with Brent's method.
pub fn critical_beta(dims: &FlatDims) -> Option<f64> {
    const SCAN: usize = 64;
    let worst = |beta: f64| {
        let m = margins(dims, beta, beta / 2.0);
        m.rolling.min(m.crown)
    };
    first_met(worst, BETA_RANGE.0, max_beta(dims), SCAN)
}

/// The smallest x in (lo, hi] where `margin` is met: the first of `scan` equally spaced points that meets
/// it, refined by Brent between it and the point before. A first point met only within the tolerance
/// (margin in [−tolerance, 0)) brackets no sign change; it is then the answer itself.
fn first_met(margin: impl Fn(f64) -> f64, lo: f64, hi: f64, scan: usize) -> Option<f64> {
    let at = |k: usize| lo + (hi - lo) * k as f64 / scan as f64;
    let first = (1..=scan).find(|&k| met(margin(at(k))))?;
    // lo itself (β = 1, the new flat) has no worn region; bracket from just above it.
    let below = if first == 1 { lo + 1e-9 } else { at(first - 1) };
    brent_root(&margin, below, at(first), 1e-12).or(Some(at(first)))
}

/// One row of a boundary table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoundaryRow {
    pub beta: f64,
    /// `None` where no γ is feasible.
    pub bounds: Option<GammaBounds>,
}

/// The domain for given d, α, Rw, Rr: β_C and the boundaries at the requested β values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Domain {
    pub critical_beta: Option<f64>,
    pub rows: Vec<BoundaryRow>,
}

impl Domain {
    /// Exact boundaries at `n` β values equally spaced over (1, 5] (β = 1 excluded: it is the new flat).
    pub fn exact(dims: &FlatDims, n: usize) -> Self {
        let rows = beta_grid(n)
            .map(|beta| BoundaryRow {
                beta,
                bounds: gamma_bounds(dims, beta),
            })
            .collect();
        Self {
            critical_beta: critical_beta(dims),
            rows,
        }
    }
}

/// `n` β values equally spaced over (1, 5], excluding 1.
pub fn beta_grid(n: usize) -> impl Iterator<Item = f64> {
    let (lo, hi) = BETA_RANGE;
    (1..=n).map(move |k| lo + (hi - lo) * k as f64 / n as f64)
}

/// Whether (β, γ) is feasible for d, α, Rw, Rr: structurally valid and meeting Eq. (13).
pub fn is_feasible(dims: &FlatDims, beta: f64, gamma: f64) -> bool {
    check_feasible(dims, beta, gamma).is_ok()
}

/// Checks (β, γ) and says which constraint fails and where the domain is at this β.
pub fn check_feasible(dims: &FlatDims, beta: f64, gamma: f64) -> Result<(), ParamError> {
    check_shape(beta, gamma)?;
    if !fits_on_wheel(dims, beta) {
        return Err(ParamError::TooLong {
            length_mm: crate::units::m_to_mm(2.0 * beta * dims.half_length),
            radius_mm: crate::units::m_to_mm(dims.wheel_radius),
            beta_max: max_beta(dims),
        });
    }
    let m = margins(dims, beta, gamma);
    let Some(violation) = m.violation() else {
        return Ok(());
    };
    match gamma_bounds(dims, beta) {
        None => Err(ParamError::NoFeasibleGamma {
            beta,
            nearest_beta: nearest_feasible_beta(dims, beta).0,
        }),
        Some(b) => Err(ParamError::Infeasible {
            beta,
            gamma,
            gamma_lower: b.lower,
            gamma_upper: b.upper,
            reason: violation.describe(),
        }),
    }
}

/// The feasible (β, γ) nearest to the request: β is clamped into [1, 5] and, if no γ is feasible there,
/// moved to the nearest β that has one; γ is then clamped into [γ_L(β), γ_U(β)].
/// Non-finite inputs are rejected.
pub fn clamp(dims: &FlatDims, beta: f64, gamma: f64) -> Result<(f64, f64), ParamError> {
    for (parameter, value) in [(Parameter::Beta, beta), (Parameter::Gamma, gamma)] {
        if !value.is_finite() {
            return Err(ParamError::NotFinite { parameter, value });
        }
    }
    let beta = beta.clamp(BETA_RANGE.0, BETA_RANGE.1);
    if beta == 1.0 {
        return Ok((1.0, 0.0));
    }
    let (beta, bounds) = match gamma_bounds(dims, beta) {
        Some(b) => (beta, b),
        None => nearest_feasible_beta(dims, beta),
    };
    Ok((beta, gamma.clamp(bounds.lower, bounds.upper)))
}

/// Nearest β with a non-empty γ interval, searched outward in steps of 1/400 of the β range and refined
/// by bisection on emptiness. β = 1 (the new flat) is always available as a last resort.
fn nearest_feasible_beta(dims: &FlatDims, beta: f64) -> (f64, GammaBounds) {
    let step = (BETA_RANGE.1 - BETA_RANGE.0) / 400.0;
    for k in 1..=400 {
        for candidate in [beta + step * k as f64, beta - step * k as f64] {
            if !(BETA_RANGE.0 < candidate && candidate <= BETA_RANGE.1) {
                continue;
            }
            if gamma_bounds(dims, candidate).is_some() {
                // Bisect between the empty β and the candidate for the edge of the domain.
                let (mut empty, mut full) = (beta, candidate);
                for _ in 0..50 {
                    let mid = 0.5 * (empty + full);
                    if gamma_bounds(dims, mid).is_some() {
                        full = mid;
                    } else {
                        empty = mid;
                    }
                }
                if let Some(b) = gamma_bounds(dims, full) {
                    return (full, b);
                }
            }
        }
    }
    (1.0, GammaBounds { lower: 0.0, upper: 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::params::FlatParams;
    use crate::geometry::section::{Crown, rolling_circle};

    fn dims() -> FlatDims {
        FlatDims::of(&FlatParams::default()).unwrap()
    }

    #[test]
    fn first_met_accepts_a_point_met_only_within_the_tolerance() {
        let (lo, hi, scan) = (1.0, 5.0, 64);
        let at = |k: usize| lo + (hi - lo) * k as f64 / scan as f64;
        // The margin is −tolerance/2 at the 10th scan point and −0.0625e-3 at the 9th: no sign change
        // between them, yet the 10th point is met.
        let zero = at(10) + 0.5 * MARGIN_TOLERANCE / 1e-3;
        let x = first_met(|b| 1e-3 * (b - zero), lo, hi, scan).expect("a met point gives a β_C");
        assert_eq!(x, at(10));
        // With a true sign change between scan points, Brent finds the zero.
        let x = first_met(|b| 1e-3 * (b - 2.0001), lo, hi, scan).unwrap();
        assert!((x - 2.0001).abs() < 1e-10, "{x}");
        // Met at the first scan point: the bracket starts just above lo.
        let x = first_met(|b| b - 1.01, lo, hi, scan).unwrap();
        assert!((x - 1.01).abs() < 1e-10, "{x}");
        assert_eq!(first_met(|_| -1.0, lo, hi, scan), None);
    }

    #[test]
    fn no_feasible_gamma_names_the_nearest_beta_that_has_one() {
        // A 2.5 mm chord flat on a 460 mm wheel: the band closes at β ≈ 4.77, just before the flat
        // stops fitting (β ≤ 4.80).
        let dims = FlatDims::new(2.5e-3, 1.0, 0.46, 0.30).unwrap();
        let beta = beta_grid(400)
            .find(|&b| b <= max_beta(&dims) && gamma_bounds(&dims, b).is_none())
            .expect("the band closes");
        let err = check_feasible(&dims, beta, beta / 2.0).unwrap_err();
        let ParamError::NoFeasibleGamma { nearest_beta, .. } = err else {
            panic!("{err}");
        };
        assert!(
            nearest_beta < beta && gamma_bounds(&dims, nearest_beta).is_some(),
            "{nearest_beta}"
        );
        assert!(err.to_string().contains("the nearest β with a feasible γ is"), "{err}");
    }

    #[test]
    fn margins_match_a_dense_brute_force() {
        let dims = dims();
        for (beta, gamma) in [(1.5, 0.3), (2.0, 0.7), (2.0, 1.0), (3.5, 1.5), (4.8, 2.3)] {
            let m = margins(&dims, beta, gamma);
            let g = WornCubic::leading(&dims, beta, gamma);
            let crown = Crown::of(&dims);
            let (mut rolling, mut crown_min) = (f64::INFINITY, f64::INFINITY);
            // Direct differences lose digits as t → 0 or 1; stay 1e-4 away and allow for the slope there.
            for i in 1..20_000 {
                let t = 1e-4 + (1.0 - 2e-4) * i as f64 / 20_000.0;
                let x = g.start + g.length * t;
                rolling = rolling.min((g.at(t) - rolling_circle(dims.wheel_radius, x)) / (dims.depth * t * t));
                if x >= -dims.half_length {
                    crown_min = crown_min.min((g.at(t) - crown.value(x)) / (dims.depth * (1.0 - t).powi(2)));
                }
            }
            for (exact, brute) in [(m.rolling, rolling), (m.crown, crown_min)] {
                assert!(
                    exact <= brute + 1e-9,
                    "{beta},{gamma}: {m:?} vs {brute}: the minimum was missed"
                );
                assert!(
                    exact >= brute - 2e-4 * (1.0 + brute.abs()),
                    "{beta},{gamma}: {m:?} vs {brute}"
                );
            }
        }
    }
}
