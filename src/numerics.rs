//! Root finding and minimisation: Brent's root and minimum, a sampled golden-section minimum for the
//! feasible-domain search, Nelder–Mead for the model fit of a reconstructed flat.

/// Finds a root of `f` in `[a, b]` where `f(a)` and `f(b)` have opposite signs (or one is zero),
/// by Brent's method (inverse quadratic interpolation guarded by bisection).
/// Returns `None` when the interval does not bracket a sign change or the iteration does not converge.
pub fn brent_root(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, x_tol: f64) -> Option<f64> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a), f(b));
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    if !(fa.is_finite() && fb.is_finite()) || fa.signum() == fb.signum() {
        return None;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * x_tol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Some(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
    }
    None
}

/// Minimum of a unimodal `f` on `[lo, hi]` by Brent's method (parabolic interpolation guarded by golden
/// sections; Brent, Algorithms for Minimization without Derivatives, 1973, ch. 5), to about `x_tol` in x.
/// A smooth minimum takes about half the evaluations of golden sections alone. Non-finite values
/// (a point where `f` is undefined) only make it fall back to golden sections. Returns `(x_min, f_min)`.
pub fn brent_minimum(mut f: impl FnMut(f64) -> f64, lo: f64, hi: f64, x_tol: f64) -> (f64, f64) {
    const GOLDEN: f64 = 0.381_966_011_250_105_1;
    let (mut a, mut b) = (lo.min(hi), lo.max(hi));
    let mut x = a + GOLDEN * (b - a);
    let mut fx = f(x);
    let (mut w, mut fw, mut v, mut fv) = (x, fx, x, fx);
    // d: the last step; e: the step before it (a parabolic step must be less than half of it).
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let tol = f64::EPSILON.sqrt() * x.abs() + x_tol / 3.0;
        if (x - m).abs() <= 2.0 * tol - 0.5 * (b - a) {
            break;
        }
        let mut parabolic = false;
        if e.abs() > tol {
            let r = (x - w) * (fx - fv);
            let q = (x - v) * (fx - fw);
            let (mut p, mut q) = ((x - v) * q - (x - w) * r, 2.0 * (q - r));
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                if (x + d) - a < 2.0 * tol || b - (x + d) < 2.0 * tol {
                    d = tol.copysign(m - x);
                }
                parabolic = true;
            }
        }
        if !parabolic {
            e = if x < m { b - x } else { a - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol { x + d } else { x + tol.copysign(d) };
        let fu = f(u);
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, fx)
}

/// Minimum of `f` on `[lo, hi]`: `samples` equally spaced evaluations locate the lowest sample, then a
/// golden-section search refines it between its neighbours. Returns `(x_min, f_min)`; a NaN met anywhere,
/// in the scan or in the refinement, is returned as the minimum at once, so that an undefined value never
/// passes for a met constraint.
/// Robust for the smooth, possibly multi-modal margin functions of the domain search as long as
/// `samples` resolves their wiggles.
pub fn sampled_minimum(mut f: impl FnMut(f64) -> f64, lo: f64, hi: f64, samples: usize) -> (f64, f64) {
    let n = samples.max(2);
    let step = (hi - lo) / (n - 1) as f64;
    let (mut best_i, mut best_f) = (0, f64::INFINITY);
    for i in 0..n {
        let x = lo + step * i as f64;
        let v = f(x);
        if v.is_nan() {
            return (x, f64::NAN);
        }
        if v < best_f {
            best_i = i;
            best_f = v;
        }
    }
    let mut a = lo + step * best_i.saturating_sub(1) as f64;
    let mut b = lo + step * (best_i + 1).min(n - 1) as f64;
    let best_x = lo + step * best_i as f64;
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let mut x1 = b - INV_PHI * (b - a);
    let mut x2 = a + INV_PHI * (b - a);
    let (mut f1, mut f2) = (f(x1), f(x2));
    // Each step shrinks the bracket by 0.618; 30 steps reach ~1e-6 of a sample spacing.
    for _ in 0..30 {
        if f1.is_nan() {
            return (x1, f64::NAN);
        }
        if f2.is_nan() {
            return (x2, f64::NAN);
        }
        if f1 < f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - INV_PHI * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + INV_PHI * (b - a);
            f2 = f(x2);
        }
    }
    for (x, v) in [(x1, f1), (x2, f2)] {
        if v.is_nan() {
            return (x, f64::NAN);
        }
    }
    let (x, v) = if f1 < f2 { (x1, f1) } else { (x2, f2) };
    if v < best_f { (x, v) } else { (best_x, best_f) }
}

/// Minimises `f` over R^n by the Nelder–Mead simplex method from `start` with initial steps `scale`,
/// for at most `max_evaluations` calls or until the simplex's values agree to `f_tol`. Bounds are the
/// caller's business (map the variables, e.g. by clamping inside `f`). Returns (x, f(x), evaluations).
pub fn nelder_mead(
    mut f: impl FnMut(&[f64]) -> f64,
    start: &[f64],
    scale: &[f64],
    max_evaluations: usize,
    f_tol: f64,
) -> (Vec<f64>, f64, usize) {
    let n = start.len();
    let mut simplex: Vec<Vec<f64>> = vec![start.to_vec()];
    for i in 0..n {
        let mut p = start.to_vec();
        p[i] += scale[i];
        simplex.push(p);
    }
    let mut values: Vec<f64> = simplex.iter().map(|p| f(p)).collect();
    let mut evaluations = n + 1;
    let combine =
        |a: &[f64], b: &[f64], t: f64| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect() };
    while evaluations < max_evaluations {
        let mut order: Vec<usize> = (0..=n).collect();
        order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
        simplex = order.iter().map(|&i| simplex[i].clone()).collect();
        values = order.iter().map(|&i| values[i]).collect();
        if (values[n] - values[0]).abs() <= f_tol {
            break;
        }
        let centroid: Vec<f64> = (0..n)
            .map(|k| simplex[..n].iter().map(|p| p[k]).sum::<f64>() / n as f64)
            .collect();
        let reflected = combine(&centroid, &simplex[n], -1.0);
        let fr = f(&reflected);
        evaluations += 1;
        if fr < values[0] {
            let expanded = combine(&centroid, &simplex[n], -2.0);
            let fe = f(&expanded);
            evaluations += 1;
            (simplex[n], values[n]) = if fe < fr { (expanded, fe) } else { (reflected, fr) };
        } else if fr < values[n - 1] {
            (simplex[n], values[n]) = (reflected, fr);
        } else {
            let towards = if fr < values[n] { &reflected } else { &simplex[n] };
            let contracted = combine(&centroid, towards, 0.5);
            let fc = f(&contracted);
            evaluations += 1;
            if fc < values[n].min(fr) {
                (simplex[n], values[n]) = (contracted, fc);
            } else {
                for i in 1..=n {
                    simplex[i] = combine(&simplex[0], &simplex[i], 0.5);
                    values[i] = f(&simplex[i]);
                }
                evaluations += n;
            }
        }
    }
    let best = (0..=n).min_by(|&a, &b| values[a].total_cmp(&values[b])).unwrap_or(0);
    (simplex[best].clone(), values[best], evaluations)
}

/// Zero-phase low-pass filter: a second-order Butterworth section (bilinear transform, cut-off
/// `cutoff_hz` at the sample step `dt`) run forward and then backward, so peaks stay where they are and
/// the gain at the cut-off is 1/2 (−3 dB each way). Each pass starts at rest at its first sample.
pub fn lowpass_zero_phase(signal: &[f64], dt: f64, cutoff_hz: f64) -> Vec<f64> {
    let k = (std::f64::consts::PI * cutoff_hz * dt).tan();
    let norm = 1.0 / (1.0 + std::f64::consts::SQRT_2 * k + k * k);
    let b0 = k * k * norm;
    let (b1, b2) = (2.0 * b0, b0);
    let a1 = 2.0 * (k * k - 1.0) * norm;
    let a2 = (1.0 - std::f64::consts::SQRT_2 * k + k * k) * norm;
    let pass = |input: &mut Vec<f64>| {
        let Some(&first) = input.first() else { return };
        let (mut x1, mut x2, mut y1, mut y2) = (first, first, first, first);
        for v in input.iter_mut() {
            let x0 = *v;
            let y0 = b0 * x0 + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
            (x2, x1, y2, y1) = (x1, x0, y1, y0);
            *v = y0;
        }
    };
    let mut out = signal.to_vec();
    pass(&mut out);
    out.reverse();
    pass(&mut out);
    out.reverse();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_minimum_finds_smooth_and_kinked_minima_in_few_evaluations() {
        let mut calls = 0;
        let (x, f) = brent_minimum(
            |x| {
                calls += 1;
                (x - 0.3).powi(2) + 1.0
            },
            -1.0,
            2.0,
            1e-10,
        );
        // f is flat at its minimum: x is found to about sqrt(ε)·|x|, f to rounding.
        assert!((x - 0.3).abs() < 1e-8 && (f - 1.0).abs() < 1e-15, "{x} {f}");
        // Golden sections alone need ln(3e10)/ln(1.618) = 50 evaluations for this bracket and tolerance.
        assert!(calls <= 30, "{calls} evaluations");
        // A kink (no parabola fits) still converges, by golden sections.
        let (x, _) = brent_minimum(|x: f64| (x - 0.1).abs(), -1.0, 1.0, 1e-10);
        assert!((x - 0.1).abs() < 1e-9, "{x}");
        // Undefined values on part of the interval do not stop it.
        let (x, _) = brent_minimum(
            |x: f64| if x < -0.5 { f64::INFINITY } else { (x + 0.2).powi(2) },
            -1.0,
            1.0,
            1e-10,
        );
        assert!((x + 0.2).abs() < 1e-8, "{x}");
    }

    #[test]
    fn nelder_mead_finds_the_rosenbrock_minimum() {
        let rosenbrock = |p: &[f64]| (1.0 - p[0]).powi(2) + 100.0 * (p[1] - p[0] * p[0]).powi(2);
        let (x, v, _) = nelder_mead(rosenbrock, &[-1.2, 1.0], &[0.5, 0.5], 5000, 1e-16);
        assert!(
            (x[0] - 1.0).abs() < 1e-3 && (x[1] - 1.0).abs() < 2e-3 && v < 1e-6,
            "{x:?} {v}"
        );
    }

    #[test]
    fn brent_finds_cube_root_of_two() {
        let root = brent_root(|x| x * x * x - 2.0, 0.0, 2.0, 1e-14).unwrap();
        assert!((root - 2f64.cbrt()).abs() < 1e-13, "{root}");
    }

    #[test]
    fn brent_rejects_unbracketed_interval() {
        assert!(brent_root(|x| x * x + 1.0, -1.0, 1.0, 1e-12).is_none());
    }

    #[test]
    fn sampled_minimum_of_shifted_parabola() {
        let (x, v) = sampled_minimum(|x| (x - 0.3).powi(2) - 1.0, 0.0, 1.0, 9);
        assert!((x - 0.3).abs() < 1e-6, "{x}");
        assert!((v + 1.0).abs() < 1e-12, "{v}");
    }

    #[test]
    fn sampled_minimum_reports_nan() {
        let (_, v) = sampled_minimum(|x| if x > 0.5 { f64::NAN } else { x }, 0.0, 1.0, 5);
        assert!(v.is_nan());
    }

    #[test]
    fn sampled_minimum_reports_nan_met_while_refining() {
        // NaN only within 1e-3 of the minimum at 0.3: no sample of the 9 lands there, the refinement does.
        let f = |x: f64| {
            if (x - 0.3).abs() < 1e-3 {
                f64::NAN
            } else {
                (x - 0.3).powi(2)
            }
        };
        let (x, v) = sampled_minimum(f, 0.0, 1.0, 9);
        assert!(v.is_nan(), "({x}, {v})");
        assert!((x - 0.3).abs() < 1e-3, "{x}");
    }

    #[test]
    fn sampled_minimum_at_interval_end() {
        let (x, v) = sampled_minimum(|x| x, 0.0, 1.0, 5);
        assert_eq!((x, v), (0.0, 0.0));
    }

    #[test]
    fn lowpass_passes_dc_halves_the_cutoff_and_stops_high_frequencies() {
        let dt = 1e-4;
        let tone = |f: f64| -> f64 {
            let x: Vec<f64> = (0..20_000)
                .map(|i| (2.0 * std::f64::consts::PI * f * i as f64 * dt).sin())
                .collect();
            let y = lowpass_zero_phase(&x, dt, 100.0);
            // Amplitude in the middle, away from the ends.
            y[5_000..15_000].iter().fold(0.0f64, |m, v| m.max(v.abs()))
        };
        assert!((tone(5.0) - 1.0).abs() < 0.01);
        assert!((tone(100.0) - 0.5).abs() < 0.01, "{}", tone(100.0));
        assert!(tone(1000.0) < 0.01);
        let step = lowpass_zero_phase(&[3.0; 100], dt, 100.0);
        assert!(step.iter().all(|v| (v - 3.0).abs() < 1e-12));
    }
}
