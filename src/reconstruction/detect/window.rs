//! Where a section's flat is, and whether what was found is a flat at all.

use super::DetectOptions;
use super::baseline::{FLANK_GAP, flank_points, flank_reach, running_median};

/// The flat candidate around the deepest point: the run of points deeper than a low level, with each end
/// extrapolated to zero depth along its flank. Whether it stands out of the noise is [`reject`]'s to say.
pub(super) fn find_window(positions: &[f64], depth: &[f64], noise: f64) -> Option<(f64, f64)> {
    // A median over five points: a dip one or two points wide cannot be the candidate.
    let smooth = running_median(depth, 5);
    // No flat can have its deepest point nearer a record's end than the shortest flank reach: the baseline
    // there is extrapolated. Looking only inside keeps a dip at an end from hiding a flat.
    let margin = flank_reach(0.0, 0.0) + FLANK_GAP;
    let (first, last) = (positions[0] + margin, positions[positions.len() - 1] - margin);
    let inside = positions.partition_point(|&x| x < first)..positions.partition_point(|&x| x <= last);
    if inside.is_empty() {
        return None;
    }
    let (peak, &deepest) = smooth[inside.clone()]
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, d)| (i + inside.start, d))?;
    if deepest <= 0.0 {
        return None;
    }
    let level = (2.0 * noise).max(0.02 * deepest);
    let mut lo = peak;
    while lo > 0 && smooth[lo - 1] > level {
        lo -= 1;
    }
    let mut hi = peak;
    while hi + 1 < smooth.len() && smooth[hi + 1] > level {
        hi += 1;
    }
    if hi <= lo {
        return None;
    }
    let upper = 0.35 * deepest;
    let outside_lo = positions[lo.saturating_sub(1)];
    let outside_hi = positions[(hi + 1).min(positions.len() - 1)];
    let start = flank_root(positions, &smooth, lo, peak, level, upper, 1.0).unwrap_or(outside_lo);
    let end = flank_root(positions, &smooth, peak, hi, level, upper, -1.0).unwrap_or(outside_hi);
    // Each end lies outside the run above the level, and no further out than the run is long.
    let run = positions[hi] - positions[lo];
    let start = start.clamp(positions[lo] - run, positions[lo]);
    let end = end.clamp(positions[hi], positions[hi] + run);
    (end > start).then_some((start, end))
}

/// Why a candidate window is not a flat, or `None` when it is one. The rule (see [`DetectOptions`]): its depth
/// (deepest point below the local baseline) is at least `detect_sigma` noise σ and `min_depth`; at least
/// `min_points` consecutive points around the deepest are deeper than [`EXTENT_LEVEL`] of that depth (in a
/// three-point median, so that one noisy point does not split a flat bottom); and the baseline has unworn
/// flanks on both sides within the record, since near a record's start or end it is extrapolated.
pub(super) fn reject(
    positions: &[f64],
    depth: &[f64],
    (start, end): (f64, f64),
    noise: f64,
    options: &DetectOptions,
) -> Option<String> {
    let lo = positions.partition_point(|&x| x < start);
    let hi = positions.partition_point(|&x| x <= end);
    let Some((deepest, &max)) = depth[lo..hi].iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)) else {
        return Some("the window holds no point".into());
    };
    let threshold = (options.detect_sigma * noise).max(options.min_depth);
    if max < threshold {
        return Some(format!(
            "deepest dip {:.1} µm, below {:.1} µm ({} σ of {:.1} µm noise, at least {:.1} µm)",
            max * 1e6,
            threshold * 1e6,
            options.detect_sigma,
            noise * 1e6,
            options.min_depth * 1e6
        ));
    }
    let smooth = &running_median(depth, 3)[lo..hi];
    let level = EXTENT_LEVEL * max;
    let (mut a, mut b) = (deepest, deepest);
    while a > 0 && smooth[a - 1] > level {
        a -= 1;
    }
    while b + 1 < smooth.len() && smooth[b + 1] > level {
        b += 1;
    }
    let extent = if smooth[deepest] > level { b - a + 1 } else { 0 };
    if extent < options.min_points {
        return Some(format!(
            "deepest dip {:.1} µm is {extent} point(s) wide; a flat spans at least {}",
            max * 1e6,
            options.min_points
        ));
    }
    let step = (positions[positions.len() - 1] - positions[0]) / (positions.len() - 1) as f64;
    let nominal = (flank_reach(start, end) - FLANK_GAP) / step;
    let (before, after) = flank_points(positions, start, end);
    // A flank cut short by the record's end leaves the baseline there to extrapolation.
    let short = |count: usize| (count as f64) < (0.75 * nominal).max(6.0);
    if short(before) || short(after) {
        let place = if short(before) { "start" } else { "end" };
        return Some(format!(
            "dip of {:.1} µm at the record's {place}, where the baseline is extrapolated: not taken as a flat",
            max * 1e6
        ));
    }
    None
}

/// Fraction of the depth the points of a flat's extent reach.
pub const EXTENT_LEVEL: f64 = 0.4;

/// Where the flank between indices `a..=b` reaches zero depth: fits depth = A·|x − x0|^p for
/// p ∈ {1/2, 1, 2} (the new flat's crown corner, a kink, a rounded worn end) to the flank points between
/// `lower` and `upper`, through the linearisation depth^(1/p) = c·(x − x0), and keeps the best fit whose
/// slope has the flank's sign (`rising`: +1 on the leading flank, −1 on the trailing one).
fn flank_root(
    positions: &[f64],
    depth: &[f64],
    a: usize,
    b: usize,
    lower: f64,
    upper: f64,
    rising: f64,
) -> Option<f64> {
    let points: Vec<(f64, f64)> = (a..=b)
        .filter(|&i| depth[i] > lower && depth[i] < upper)
        .map(|i| (positions[i], depth[i]))
        .collect();
    if points.len() < 3 {
        return None;
    }
    let mut best: Option<(f64, f64)> = None;
    for p in [0.5, 1.0, 2.0] {
        let lin: Vec<(f64, f64)> = points.iter().map(|&(x, d)| (x, d.powf(1.0 / p))).collect();
        let Some((slope, intercept)) = line_fit(&lin) else {
            continue;
        };
        if slope.is_nan() || slope * rising <= 0.0 {
            continue;
        }
        let root = -intercept / slope;
        let error: f64 = points
            .iter()
            .map(|&(x, d)| {
                let model = (slope * x + intercept).max(0.0).powf(p);
                (model - d).powi(2)
            })
            .sum();
        if best.is_none_or(|(_, e)| error < e) {
            best = Some((root, error));
        }
    }
    best.map(|(root, _)| root)
}

fn line_fit(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = points.len() as f64;
    let (sx, sy) = points.iter().fold((0.0, 0.0), |(a, b), &(x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let (mut sxx, mut sxy) = (0.0, 0.0);
    for &(x, y) in points {
        sxx += (x - mx) * (x - mx);
        sxy += (x - mx) * (y - my);
    }
    (sxx > 0.0).then(|| {
        let slope = sxy / sxx;
        (slope, my - slope * mx)
    })
}
