//! The frictionless normal contact of two elastic bodies of one material, each approximated by an
//! elastic half-space (the non-Hertzian contact over a wheel flat).
//!
//! # The problem
//! On a regular grid of rectangular elements ([`Grid`]) with piecewise-constant pressure p, find p ≥ 0
//! with the deformed gap g = h + u − δ equal to 0 where p > 0 and ≥ 0 where p = 0. Sign convention:
//! h ≥ 0 is the undeformed gap between the surfaces (h = 0 where they touch first, f64::INFINITY for an
//! element that can never touch), δ > 0 the rigid approach of the bodies (their overlap were they rigid
//! is δ − h), and u = C * p ≥ 0 the combined normal displacement of both surfaces, which opens the
//! gap. The total force is Σ p·dx·dy. Either the force ([`Control::Load`]; δ is then an output) or the
//! approach ([`Control::Approach`]) is prescribed.
//!
//! # The method
//! - Influence coefficients: Love's closed form for a uniform pressure on a rectangle
//!   (A. E. H. Love, Phil. Trans. R. Soc. A 228, 1929), divided by π E* with E* = E / (2(1 − ν²)).
//! - u = C * p by DC-FFT (Liu, Wang & Liu, Wear 243, 2000): the kernel zero-padded to 2nx × 2ny, its
//!   spectrum computed once per [`Solver`].
//! - The conjugate-gradient method of Polonsky & Keer (Wear 231, 1999) on the elements with p > 0,
//!   which keeps p ≥ 0 and, under load control, the load exactly (δ is the mean of h + u over the
//!   loaded elements). Under approach control the same iteration runs without the load constraint and
//!   without the mean (a projected conjugate gradient on the bound-constrained quadratic
//!   ½ pᵀCp − (δ − h)ᵀp, p ≥ 0), and each step first takes the energy-minimising multiple of p, the
//!   load level that the conjugate gradient alone finds slowest (a third fewer steps than without).
//!   The cold start is Polonsky & Keer's uniform pressure under load control, the rigid overlap
//!   δ − h under approach control; a warm start takes a given pressure field.
//! - One convolution per step: u is carried (u − τ·C t, plus the columns of C of the few elements
//!   clipped or entered, summed directly) and recomputed by FFT when many change, every 25 steps, and
//!   before a solution is accepted.
//! - Convergence: the gap residual, relative: sqrt(Σ g² over the loaded elements and over the
//!   unloaded ones with g < 0) / sqrt(Σ (δ − h)² over the elements with h < δ) ≤
//!   [`SolveOptions::tolerance`], i.e. the violation of the contact conditions against the rigid
//!   overlap it has to remove.

mod convolution;
mod grid;
mod influence;
mod patch;
mod solver;

pub use crate::contact::hertz::Elastic;
pub use grid::{Grid, MAX_ELEMENTS};
pub use influence::{coefficient, love_rectangle};
pub use solver::{Control, Solution, SolveOptions, Solver};

use thiserror::Error;

/// Wheel and rail steel: shear modulus 82 GPa, Poisson's ratio 0.28 (E = 209.92 GPa,
/// E* = 113.89 GPa), the constants of the CONTACT reference figures.
pub fn steel() -> Elastic {
    Elastic::from_shear(82e9, 0.28)
}

/// What can go wrong in a half-space solve; each message names the value and its allowed range.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HalfSpaceError {
    #[error("{parameter} = {value} is outside its allowed range: {allowed}")]
    OutOfRange {
        parameter: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("a half-space grid of {nx} × {ny} elements is too large or empty: 1 to {max} elements are allowed")]
    GridSize { nx: usize, ny: usize, max: usize },
    #[error("the {what} has {found} values but the grid has {expected} elements")]
    Length {
        what: &'static str,
        found: usize,
        expected: usize,
    },
    #[error("the gap of element {index} is {value} m; a gap must be finite, or +∞ for an element that can never touch")]
    BadGap { index: usize, value: f64 },
    #[error("the starting pressure of element {index} is {value} Pa; it must be finite and ≥ 0")]
    BadWarmStart { index: usize, value: f64 },
    #[error("the prescribed load is {value} N; it must be finite and > 0")]
    BadLoad { value: f64 },
    #[error("the prescribed approach is {value} m; it must be finite")]
    BadApproach { value: f64 },
    #[error(
        "a part of {}×{} elements of {}×{} m is not within a grid of {}×{} elements of {}×{} m",
        part.0, part.1, part.2, part.3, grid.0, grid.1, grid.2, grid.3
    )]
    NotAPart {
        part: (usize, usize, f64, f64),
        grid: (usize, usize, f64, f64),
    },
    #[error("no element of the grid can touch (every gap is infinite), so no load can be carried")]
    NothingToTouch,
    #[error(
        "the half-space solve did not converge: after {iterations} iterations the relative gap residual is {residual:.3e} (tolerance {tolerance:.3e})"
    )]
    NotConverged {
        iterations: usize,
        residual: f64,
        tolerance: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steel_has_the_reference_constants() {
        // E = 2·82·1.28 GPa = 209.92 GPa; E* = E/(2(1 − 0.28²)) = 113.89 GPa (MODEL-NOTES).
        let s = steel();
        assert!((s.young - 209.92e9).abs() < 1.0 && s.poisson == 0.28);
        assert!(
            (s.contact_modulus() - 113.89e9).abs() < 0.005e9,
            "{}",
            s.contact_modulus()
        );
    }
}
