//! The unworn surface under a section: the long-wave trend of the whole record, and the local quadratic
//! through the unworn flanks beside a flat, from which the depth is measured.

use nalgebra::{Matrix3, Vector3};

/// The median, by selection (reorders `values`); 0 for no values.
pub(super) fn median_of(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mid = values.len() / 2;
    let (_, m, _) = values.select_nth_unstable_by(mid, f64::total_cmp);
    *m
}

/// The noise σ of `residual` from its median absolute deviation (1.4826·MAD is σ for Gaussian noise), over the
/// points `keep` accepts.
pub(super) fn mad_sigma(residual: &[f64], keep: impl Fn(usize) -> bool) -> f64 {
    let mut kept: Vec<f64> = (0..residual.len()).filter(|&i| keep(i)).map(|i| residual[i]).collect();
    let centre = median_of(&mut kept);
    kept.iter_mut().for_each(|r| *r = (*r - centre).abs());
    1.4826 * median_of(&mut kept)
}

pub(super) fn running_median(values: &[f64], window: usize) -> Vec<f64> {
    let half = window / 2;
    let mut buf = Vec::with_capacity(window);
    (0..values.len())
        .map(|i| {
            buf.clear();
            buf.extend_from_slice(&values[i.saturating_sub(half)..(i + half + 1).min(values.len())]);
            median_of(&mut buf)
        })
        .collect()
}

/// The long-wave trend: medians of blocks of `block` points, then a median over 11 neighbouring
/// blocks (so a flat spanning fewer than 5 blocks cannot pull it down), linearly interpolated.
pub(super) fn trend(values: &[f64], block: usize) -> Vec<f64> {
    let n = values.len();
    let blocks: Vec<(f64, f64)> = (0..n.div_ceil(block))
        .map(|b| {
            let (lo, hi) = (b * block, ((b + 1) * block).min(n));
            ((lo + hi - 1) as f64 / 2.0, median_of(&mut values[lo..hi].to_vec()))
        })
        .collect();
    let levels: Vec<f64> = blocks.iter().map(|b| b.1).collect();
    let smooth = running_median(&levels, 11.min(levels.len() | 1));
    (0..n)
        .map(|i| {
            let t = i as f64;
            let k = blocks.partition_point(|b| b.0 < t);
            if k == 0 {
                smooth[0]
            } else if k >= blocks.len() {
                smooth[blocks.len() - 1]
            } else {
                let (t0, t1) = (blocks[k - 1].0, blocks[k].0);
                smooth[k - 1] + (smooth[k] - smooth[k - 1]) * (t - t0) / (t1 - t0)
            }
        })
        .collect()
}

/// `values` with the samples inside [start, end] replaced by the straight line between the samples
/// just outside it.
pub(super) fn bridged(positions: &[f64], values: &[f64], start: f64, end: f64) -> Vec<f64> {
    let lo = positions.partition_point(|&x| x < start).saturating_sub(1);
    let hi = positions.partition_point(|&x| x <= end).min(positions.len() - 1);
    let mut out = values.to_vec();
    if hi > lo {
        let (x0, x1, v0, v1) = (positions[lo], positions[hi], values[lo], values[hi]);
        for i in lo + 1..hi {
            out[i] = v0 + (v1 - v0) * (positions[i] - x0) / (x1 - x0);
        }
    }
    out
}

/// How far beside the window the unworn flanks are taken: three quarters of the window, at least
/// 22.5 mm, so that a short flat still gets a baseline over a stretch longer than the long-wave noise.
pub(super) fn flank_reach(start: f64, end: f64) -> f64 {
    (end - start).max(0.03) * 0.75
}

/// Flanks start this far outside the window, clear of its rounded ends.
pub(super) const FLANK_GAP: f64 = 0.002;

/// Points of each flank, before and after the window: the local baseline's support on either side.
pub(super) fn flank_points(positions: &[f64], start: f64, end: f64) -> (usize, usize) {
    let reach = flank_reach(start, end);
    let count = |lo: f64, hi: f64| positions.partition_point(|&x| x <= hi) - positions.partition_point(|&x| x < lo);
    (
        count(start - reach, start - FLANK_GAP),
        count(end + FLANK_GAP, end + reach),
    )
}

/// A quadratic c0 + c1·t + c2·t² in t = x − centre, fitted by least squares, with what its uncertainty needs.
pub(super) struct LocalFit {
    c: [f64; 3],
    centre: f64,
    /// (AᵀA)⁻¹ of the fit: the variance of the fitted value at x is σ²·rᵀ(AᵀA)⁻¹r with r = (1, t, t²).
    inverse: Matrix3<f64>,
}

impl LocalFit {
    pub(super) fn eval(&self, x: f64) -> f64 {
        let t = x - self.centre;
        self.c[0] + self.c[1] * t + self.c[2] * t * t
    }

    /// Variance of the fitted value at x in units of the data's noise variance.
    pub(super) fn leverage(&self, x: f64) -> f64 {
        let t = x - self.centre;
        let r = Vector3::new(1.0, t, t * t);
        (r.transpose() * self.inverse * r)[0].max(0.0)
    }
}

/// A quadratic fitted to the unworn flanks on both sides of the window (excluding points more than 3σ
/// off, twice). `None` when the flanks hold too few points.
pub(super) fn local_baseline(positions: &[f64], values: &[f64], start: f64, end: f64, noise: f64) -> Option<LocalFit> {
    let reach = flank_reach(start, end);
    let mut points: Vec<(f64, f64)> = positions
        .iter()
        .zip(values)
        .filter(|&(&x, _)| (x >= start - reach && x <= start - FLANK_GAP) || (x >= end + FLANK_GAP && x <= end + reach))
        .map(|(&x, &v)| (x, v))
        .collect();
    let centre = 0.5 * (start + end);
    let mut fit = None;
    for _ in 0..3 {
        if points.len() < 6 {
            return None;
        }
        let f = fit_quadratic(&points, centre)?;
        let limit = 3.0 * noise.max(1e-7);
        let kept: Vec<(f64, f64)> = points
            .iter()
            .copied()
            .filter(|&(x, v)| (v - f.eval(x)).abs() <= limit)
            .collect();
        fit = Some(f);
        if kept.len() == points.len() {
            break;
        }
        points = kept;
    }
    fit
}

fn fit_quadratic(points: &[(f64, f64)], centre: f64) -> Option<LocalFit> {
    let mut a = Matrix3::zeros();
    let mut b = Vector3::zeros();
    for &(x, v) in points {
        let t = x - centre;
        let row = Vector3::new(1.0, t, t * t);
        a += row * row.transpose();
        b += row * v;
    }
    let inverse = a.try_inverse()?;
    let c = inverse * b;
    Some(LocalFit {
        c: [c[0], c[1], c[2]],
        centre,
        inverse,
    })
}

/// Least-squares c0 + c1·(x − centre) + c2·(x − centre)² through `points`.
pub fn quadratic_fit(points: &[(f64, f64)], centre: f64) -> Option<[f64; 3]> {
    fit_quadratic(points, centre).map(|f| f.c)
}
