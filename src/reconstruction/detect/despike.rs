//! Spikes: isolated points, one to three wide, that stand out of the trace (dust, a stylus jump).
//!
//! A point is a spike only when it departs, in the same direction, from the robust level (median) of the
//! points on its left and from that of the points on its right (each side beyond the `width − 1` points next
//! to it, where the rest of a spike would lie). A run of such points, with its shoulders (the next points
//! departing half as far), is replaced only when it is at most `width` points wide and its two outer neighbours
//! agree with their side's level rather than with the run. On the unworn tread the long wave changes the level
//! by well under a µm over a side's span, so a level is as good as a line there and far steadier. The bottom
//! of a flat fails the test: its neighbours lie on the flanks or the bottom, nearer the run than the side
//! levels, and a flat bottom is a run of agreeing points wider than a spike. So no flat loses depth here.

use super::baseline::{median_of, running_median};

/// Points each side level is taken over: a median that up to three other spike points cannot move far.
const SIDE: usize = 8;
/// The fewest points a side level needs (near the record's ends).
const SIDE_MIN: usize = 4;

/// The trace with its spikes replaced, and which points were replaced.
pub(super) struct Despiked {
    pub values: Vec<f64>,
    pub replaced: Vec<bool>,
    pub count: usize,
}

fn level(values: &[f64]) -> Option<f64> {
    let mut buf = [0.0; SIDE];
    let side = buf.get_mut(..values.len())?;
    side.copy_from_slice(values);
    (values.len() >= SIDE_MIN).then(|| median_of(side))
}

/// Replaces the spikes of `values`: departures beyond `limit` from both side levels, in runs of at most `width`
/// points.
pub(super) fn despike(values: &[f64], limit: f64, width: usize) -> Despiked {
    let n = values.len();
    // Only points off a running median can be spikes: a cheap pass keeps the side levels to a few points.
    let median = running_median(values, 2 * width + 3);
    let mut direction = vec![0i8; n];
    let mut levels: Vec<Option<(f64, f64)>> = vec![None; n];
    for i in 0..n {
        if (values[i] - median[i]).abs() <= 0.5 * limit {
            continue;
        }
        let (l1, r0) = (i.saturating_sub(width - 1), (i + width).min(n));
        let (l0, r1) = (l1.saturating_sub(SIDE), (r0 + SIDE).min(n));
        let (Some(left), Some(right)) = (level(&values[l0..l1]), level(&values[r0..r1])) else {
            continue;
        };
        let (dl, dr) = (values[i] - left, values[i] - right);
        if dl > limit && dr > limit {
            direction[i] = 1;
        } else if dl < -limit && dr < -limit {
            direction[i] = -1;
        }
        levels[i] = Some((left, right));
    }
    let mut out = values.to_vec();
    let mut replaced = vec![false; n];
    let mut count = 0;
    let mut a = 0;
    while a < n {
        let d = direction[a];
        if d == 0 {
            a += 1;
            continue;
        }
        let mut b = a;
        while b + 1 < n && direction[b + 1] == d {
            b += 1;
        }
        if let (Some((left, _)), Some((_, right))) = (levels[a], levels[b]) {
            let sign = f64::from(d);
            // The run's shoulders, up to the widest spike.
            let (mut lo, mut hi) = (a, b);
            while lo > 0 && hi - lo + 1 < width && sign * (values[lo - 1] - left) > 0.5 * limit {
                lo -= 1;
            }
            while hi + 1 < n && hi - lo + 1 < width && sign * (values[hi + 1] - right) > 0.5 * limit {
                hi += 1;
            }
            // A neighbour agrees with its side when it is nearer the side's level than half-way to the run.
            let agrees = |neighbour: f64, run: f64, side: f64| {
                (neighbour - side).abs() <= (0.5 * (run - side).abs()).max(0.5 * limit)
            };
            let replace = hi - lo < width
                && lo > 0
                && hi + 1 < n
                && agrees(values[lo - 1], values[lo], left)
                && agrees(values[hi + 1], values[hi], right);
            if replace {
                for i in lo..=hi {
                    out[i] = 0.5 * (left + right);
                    replaced[i] = true;
                    count += 1;
                }
            }
        }
        a = b + 1;
    }
    Despiked {
        values: out,
        replaced,
        count,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize) -> Vec<f64> {
        (0..n).map(|i| i as f64 * 1e-3).collect()
    }

    #[test]
    fn spikes_one_to_three_wide_go_and_their_neighbours_stay() {
        let xs = grid(200);
        // The long wave's steepest slope, 0.1 µm per mm.
        let line = |x: f64| 5e-6 + 1e-4 * x;
        let mut ys: Vec<f64> = xs.iter().map(|&x| line(x)).collect();
        let spikes: [(usize, &[f64]); 3] = [(40, &[90e-6]), (100, &[50e-6, 100e-6]), (150, &[40e-6, 80e-6, 30e-6])];
        for (at, heights) in spikes {
            for (k, h) in heights.iter().enumerate() {
                ys[at + k] += h;
            }
        }
        let d = despike(&ys, 20e-6, 3);
        assert_eq!(d.count, 6);
        for (i, &x) in xs.iter().enumerate() {
            let miss = (d.values[i] - line(x)).abs();
            assert!(
                if d.replaced[i] { miss < 0.5e-6 } else { miss == 0.0 },
                "point {i}: {miss}"
            );
        }
    }

    #[test]
    fn a_flat_bottom_is_never_moved() {
        // A sharp V (60 µm per mm), a rounded V and a five-point flat bottom, each 0.3 mm deep.
        let xs = grid(300);
        let ys: Vec<f64> = xs
            .iter()
            .map(|&x| {
                let v = |c: f64, h: f64| (0.3e-3 * (1.0 - ((x - c) / h).abs())).max(0.0);
                let round = |c: f64, h: f64| (0.3e-3 * (1.0 - ((x - c) / h).powi(2))).max(0.0);
                let trapezoid = (0.3e-3 * (1.0 - ((x - 0.25).abs() - 0.002).max(0.0) / 0.004)).clamp(0.0, 0.3e-3);
                -(v(0.05, 0.005) + round(0.15, 0.005) + trapezoid)
            })
            .collect();
        let d = despike(&ys, 20e-6, 3);
        assert_eq!(d.count, 0);
        assert_eq!(d.values, ys);
    }

    #[test]
    fn a_four_point_run_is_a_feature() {
        let mut ys = vec![0.0; 100];
        ys[50..54].iter_mut().for_each(|y| *y = 80e-6);
        assert_eq!(despike(&ys, 20e-6, 3).count, 0);
    }
}
