//! The surface through the resampled sections and what is read off it: depth misses at the data, the regular
//! depth map, the width across the sections and the removed volume.

use super::super::bspline::{KnotRule, Surface};
use super::super::detect;
use super::{ReconstructError, ReconstructOptions};

/// The surface (Eqs. 15–18) evaluated with the chosen knots (Eq. 21), and its depth misses at the data with
/// those knots and with Hartley–Judd's.
pub(super) fn fit_surface(
    grid: &[Vec<[f64; 3]>],
    options: &ReconstructOptions,
) -> Result<(Surface, f64, f64), ReconstructError> {
    let solved = Surface::interpolate(grid, options.end)?;
    let hartley_judd = solved.with_knot_rule(KnotRule::HartleyJudd);
    let residual_hartley_judd = depth_miss(&hartley_judd, grid);
    let surface = match options.knots {
        KnotRule::Interpolation => solved,
        KnotRule::HartleyJudd => hartley_judd,
    };
    let residual = depth_miss(&surface, grid);
    Ok((surface, residual, residual_hartley_judd))
}

/// Depth map on a regular (x, y) grid of `nx` × `ny` points: x depends on u only and y on v only (every
/// section has the same x samples and one y), so each is inverted once per grid line.
pub(super) fn depth_map(
    surface: &Surface,
    grid: &[Vec<[f64; 3]>],
    half: f64,
    (nx, ny): (usize, usize),
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (y0, y1) = (grid[0][0][1], grid[grid.len() - 1][0][1]);
    let xs: Vec<f64> = (0..nx)
        .map(|i| -half + 2.0 * half * i as f64 / (nx - 1) as f64)
        .collect();
    let ys: Vec<f64> = (0..ny).map(|j| y0 + (y1 - y0) * j as f64 / (ny - 1) as f64).collect();
    let us = invert_all(|u| surface.eval(u, 0.5)[0], &xs);
    let vs = invert_all(|v| surface.eval(0.5, v)[1], &ys);
    // The spline may undershoot a little between data points; no depth is negative.
    let depth_map: Vec<f64> = surface.eval_grid(&us, &vs).iter().map(|p| p[2].max(0.0)).collect();
    (xs, ys, depth_map)
}

/// Largest |depth| miss of `s` at the (x, y) of the data `grid`. x depends on u alone and y on v alone
/// (every section has the same x samples and one y, and the knots leave that so), so each data column and
/// row is located once; with other knots than those solved for, the parameters move and so does the point.
fn depth_miss(s: &Surface, grid: &[Vec<[f64; 3]>]) -> f64 {
    let xs: Vec<f64> = grid[0].iter().map(|q| q[0]).collect();
    let ys: Vec<f64> = grid.iter().map(|row| row[0][1]).collect();
    let us = invert_all(|u| s.eval(u, 0.5)[0], &xs);
    let vs = invert_all(|v| s.eval(0.5, v)[1], &ys);
    s.eval_grid(&us, &vs)
        .iter()
        .zip(grid.iter().flatten())
        .map(|(p, q)| (p[2] - q[2]).abs())
        .fold(0.0, f64::max)
}

/// Solves f(t) = target for every target, t ∈ [0, 1], f increasing: a table of f brackets each target,
/// Brent's method finishes it to 1e-14 in t. A few evaluations per target instead of a bisection's 45.
pub(super) fn invert_all(f: impl Fn(f64) -> f64, targets: &[f64]) -> Vec<f64> {
    const TABLE: usize = 512;
    let ts: Vec<f64> = (0..=TABLE).map(|k| k as f64 / TABLE as f64).collect();
    let fs: Vec<f64> = ts.iter().map(|&t| f(t)).collect();
    targets
        .iter()
        .map(|&target| {
            if target <= fs[0] {
                return 0.0;
            }
            if target >= fs[TABLE] {
                return 1.0;
            }
            let k = fs.partition_point(|&v| v < target).clamp(1, TABLE);
            crate::numerics::brent_root(|t| f(t) - target, ts[k - 1], ts[k], 1e-14).unwrap_or(ts[k])
        })
        .collect()
}

pub(super) fn lateral_width(sections: &[(f64, f64)], spacing: f64) -> f64 {
    let span = |s: &[(f64, f64)]| {
        let (lo, hi) = s.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(y, _)| {
            (a.min(y), b.max(y))
        });
        hi - lo + spacing
    };
    if sections.len() < 3 {
        return span(sections);
    }
    // depth = c0 + c1·y + c2·y², concave: width 2b with b² = c1²/(4c2²) − c0/c2.
    match detect::quadratic_fit(sections, 0.0) {
        Some(c) if c[2] < 0.0 => {
            let b2 = c[1] * c[1] / (4.0 * c[2] * c[2]) - c[0] / c[2];
            if b2 > 0.0 { 2.0 * b2.sqrt() } else { span(sections) }
        }
        _ => span(sections),
    }
}

pub(super) fn trapezoid(values: &[f64], nx: usize, ny: usize) -> f64 {
    let mut sum = 0.0;
    for j in 0..ny {
        let wy = if j == 0 || j == ny - 1 { 0.5 } else { 1.0 };
        for i in 0..nx {
            let wx = if i == 0 || i == nx - 1 { 0.5 } else { 1.0 };
            sum += wx * wy * values[j * nx + i];
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inversion_solves_every_target() {
        let f = |t: f64| 0.02 * (t * t * t + t) - 0.01;
        let targets: Vec<f64> = (0..=50).map(|i| -0.012 + 0.05 * i as f64 / 50.0).collect();
        for (&target, t) in targets.iter().zip(invert_all(f, &targets)) {
            let clamped = target.clamp(f(0.0), f(1.0));
            assert!((f(t) - clamped).abs() < 1e-15, "{target}: f({t}) = {}", f(t));
        }
    }

    #[test]
    fn lateral_width_of_a_parabola() {
        // Depths d(1 − y²/b²) at five sections give back 2b.
        let b = 0.019;
        let sections: Vec<(f64, f64)> = (-2..=2)
            .map(|k| (k as f64 * 0.006, 0.6e-3 * (1.0 - (k as f64 * 0.006 / b).powi(2))))
            .collect();
        assert!((lateral_width(&sections, 0.006) - 2.0 * b).abs() < 1e-12);
    }
}
