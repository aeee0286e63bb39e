//! The paper's grid search for the feasible domain (Section 2.3), on the generated surface.
//!
//! It tests the constraints of Eq. (13) point by point on 50 lateral sections instead of through the
//! margins and root finding of [`super::domain`], so it checks those; it does not check the lateral rule,
//! since its off-centre sections are the same λ-scaled copies and agree with the centre section by
//! construction. It sits above the surface in the module order (params ← section ← domain ← surface ←
//! grid_search), so nothing imports back.

use super::domain::{BoundaryRow, GammaBounds, beta_grid};
use super::params::FlatDims;
use super::surface::FlatSurface;
use serde::Serialize;

/// The paper's grid search (Section 2.3): β ∈ (1, 5] and γ ∈ ((β − 1)/2, β/2] each in `steps` cells,
/// a cell valid when all `points` points of each of `sections` lateral sections of the generated surface
/// meet Eq. (13) within `tolerance`, valid cells intersected over sections.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GridOptions {
    pub steps: usize,
    pub sections: usize,
    pub points: usize,
    /// How far, m, the cubic may dip below the rolling circle or crown and still count as meeting Eq. (13).
    pub tolerance: f64,
}

impl Default for GridOptions {
    /// The paper's 20 × 20 cells, 50 sections × 50 points; a tolerance of 10 nm, far below the
    /// resolution of any roughness measurement (the paper does not give its tolerance).
    fn default() -> Self {
        Self {
            steps: 20,
            sections: 50,
            points: 50,
            tolerance: 1e-8,
        }
    }
}

/// Result of the grid search: for each β cell, the valid γ values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridDomain {
    pub options: GridOptions,
    /// β_C at grid resolution: the first β cell whose γ = β/2 cell is valid.
    pub critical_beta: Option<f64>,
    pub rows: Vec<BoundaryRow>,
}

/// Runs the grid search. Each cell is checked point by point on the surface sections, not through the
/// centre-section margins, so it checks the margin formulas and root finding of [`Domain::exact`] (not
/// the lateral rule: the sections are scaled copies of the centre one).
pub fn grid_domain(dims: &FlatDims, options: GridOptions) -> GridDomain {
    let mut rows = Vec::with_capacity(options.steps);
    let mut critical = None;
    for beta in beta_grid(options.steps) {
        let lo = (beta - 1.0) / 2.0;
        let hi = beta / 2.0;
        let valid: Vec<f64> = (1..=options.steps)
            .map(|k| lo + (hi - lo) * k as f64 / options.steps as f64)
            .filter(|&gamma| cell_is_valid(dims, beta, gamma, &options))
            .collect();
        if critical.is_none() && valid.last().is_some_and(|&g| g == hi) {
            critical = Some(beta);
        }
        let bounds = valid
            .first()
            .zip(valid.last())
            .map(|(&lower, &upper)| GammaBounds { lower, upper });
        rows.push(BoundaryRow { beta, bounds });
    }
    GridDomain {
        options,
        critical_beta: critical,
        rows,
    }
}

fn cell_is_valid(dims: &FlatDims, beta: f64, gamma: f64, options: &GridOptions) -> bool {
    let Ok(surface) = FlatSurface::from_shape(*dims, beta, gamma) else {
        return false;
    };
    let tol = options.tolerance;
    let b = dims.half_width;
    (0..options.sections).all(|j| {
        // Sections across [0, b) (the surface is symmetric in y); the edge y = b has no flat.
        let y = b * j as f64 / options.sections as f64;
        let section = surface.section(y);
        section.worn_region().is_none_or(|(x1, x2)| {
            (0..options.points).all(|i| {
                let x = x1 + (x2 - x1) * (i as f64 + 0.5) / options.points as f64;
                let g = section.worn(x);
                let above_rolling = g >= section.rolling(x) - tol;
                let above_crown = section.crown(x).is_none_or(|f| g >= f - tol);
                above_rolling && above_crown
            })
        })
    })
}
