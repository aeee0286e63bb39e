//! DC-FFT (Liu, Wang & Liu, Wear 243, 2000): the discrete convolution u = C * p of a real field on
//! nx × ny elements with the influence coefficients, by FFT on a zero-padded domain of at least
//! 2nx × 2ny, so the cyclic convolution equals the linear one on the original elements. The padded
//! sides are the next lengths with no prime factor above 5, which the FFT does fastest.
//!
//! Both fields are real and the kernel is even, so the work is halved twice over: two real rows go
//! through one complex FFT (split by Hermitian symmetry), only the nx + 1 non-negative x frequencies
//! are transformed along y, and only the ny rows that carry data are transformed along x. The plans,
//! the kernel's spectrum and the buffers are made once.

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

pub(crate) struct Convolver {
    nx: usize,
    ny: usize,
    /// Padded lengths (px even, ≥ 2nx; py ≥ 2ny) and the x frequencies kept, px/2 + 1.
    px: usize,
    py: usize,
    kx: usize,
    row_forward: Arc<dyn Fft<f64>>,
    row_inverse: Arc<dyn Fft<f64>>,
    column_forward: Arc<dyn Fft<f64>>,
    column_inverse: Arc<dyn Fft<f64>>,
    /// The kernel's spectrum (real: the padded kernel is even), scaled by 1/(px·py), column-major
    /// over the kx kept x frequencies: index k·py + m.
    kernel: Vec<f64>,
    /// The kernel itself, (2nx − 1) × (2ny − 1), offset (di, dj) at (di + nx − 1) + (dj + ny − 1)·(2nx − 1),
    /// for the direct update of a few changed elements.
    direct: Vec<f64>,
    /// Working spectrum, same layout.
    spectrum: Vec<Complex<f64>>,
    row: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    /// Convolutions done since the count was last reset.
    pub(crate) count: usize,
}

impl Convolver {
    /// `coefficient(di, dj)`: the influence of an element on one offset by (di, dj) elements, even in
    /// both (it is asked only for di, dj ≥ 0).
    pub(crate) fn new(nx: usize, ny: usize, coefficient: impl Fn(i64, i64) -> f64) -> Convolver {
        let quadrant: Vec<f64> = (0..ny)
            .flat_map(|dj| (0..nx).map(move |di| (di, dj)))
            .map(|(di, dj)| coefficient(di as i64, dj as i64))
            .collect();
        let coefficient = |di: i64, dj: i64| quadrant[dj.unsigned_abs() as usize * nx + di.unsigned_abs() as usize];
        let (px, py) = (2 * smooth(nx), smooth(2 * ny));
        let kx = px / 2 + 1;
        let mut planner = FftPlanner::<f64>::new();
        let row_forward = planner.plan_fft_forward(px);
        let row_inverse = planner.plan_fft_inverse(px);
        let column_forward = planner.plan_fft_forward(py);
        let column_inverse = planner.plan_fft_inverse(py);
        let scratch_len = [&row_forward, &row_inverse, &column_forward, &column_inverse]
            .iter()
            .map(|f| f.get_inplace_scratch_len())
            .max()
            .unwrap_or(0);
        let mut conv = Convolver {
            nx,
            ny,
            px,
            py,
            kx,
            row_forward,
            row_inverse,
            column_forward,
            column_inverse,
            kernel: vec![0.0; kx * py],
            direct: Vec::with_capacity((px - 1) * (py - 1)),
            spectrum: vec![Complex::new(0.0, 0.0); kx * py],
            row: vec![Complex::new(0.0, 0.0); px],
            scratch: vec![Complex::new(0.0, 0.0); scratch_len],
            count: 0,
        };
        // The kernel wrapped onto the padded domain: offset d at index d mod p; the indices between
        // the offsets n − 1 and p − (n − 1) are never used by the original elements and stay 0.
        let mut padded = vec![0.0; px * py];
        let wrap = |d: usize, n: usize, p: usize| -> Option<i64> {
            match d {
                d if d < n => Some(d as i64),
                d if d > p - n => Some(d as i64 - p as i64),
                _ => None,
            }
        };
        for m in 0..py {
            for k in 0..px {
                if let (Some(di), Some(dj)) = (wrap(k, nx, px), wrap(m, ny, py)) {
                    padded[m * px + k] = coefficient(di, dj);
                }
            }
        }
        for dj in -(ny as i64 - 1)..ny as i64 {
            for di in -(nx as i64 - 1)..nx as i64 {
                conv.direct.push(coefficient(di, dj));
            }
        }
        conv.forward(&padded, px, py);
        let scale = 1.0 / (px * py) as f64;
        for (k, s) in conv.kernel.iter_mut().zip(&conv.spectrum) {
            *k = s.re * scale;
        }
        conv
    }

    /// The influence of an element on one offset by (di, dj) elements, |di| < nx, |dj| < ny.
    pub(crate) fn coefficient(&self, di: i64, dj: i64) -> f64 {
        let (nx, ny) = (self.nx as i64, self.ny as i64);
        self.direct[((di + nx - 1) + (dj + ny - 1) * (2 * nx - 1)) as usize]
    }

    /// (px, py): the size of each FFT pass.
    pub(crate) fn fft_size(&self) -> (usize, usize) {
        (self.px, self.py)
    }

    /// out = C * field, both nx × ny in grid order.
    pub(crate) fn apply(&mut self, field: &[f64], out: &mut [f64]) {
        self.count += 1;
        self.forward(field, self.nx, self.ny);
        for (s, k) in self.spectrum.iter_mut().zip(&self.kernel) {
            *s *= *k;
        }
        self.inverse(out);
    }

    /// out += value · (the column of C of element `index`): the displacement of one element's pressure,
    /// nx·ny operations (cheaper than a convolution for a few elements).
    pub(crate) fn add_element(&self, out: &mut [f64], index: usize, value: f64) {
        let (nx, ny) = (self.nx, self.ny);
        let (i0, j0) = (index % nx, index / nx);
        let width = 2 * nx - 1;
        for (j, row) in out.chunks_exact_mut(nx).enumerate() {
            let start = (j + ny - 1 - j0) * width + nx - 1 - i0;
            for (o, k) in row.iter_mut().zip(&self.direct[start..start + nx]) {
                *o += value * k;
            }
        }
    }

    /// The half spectrum (x frequencies 0..kx, all y frequencies) of a real field of `rows` rows of
    /// `width` values (row-major), zero-padded to px × py.
    fn forward(&mut self, field: &[f64], width: usize, rows: usize) {
        let (px, py, kx) = (self.px, self.py, self.kx);
        for j in (0..rows).step_by(2) {
            let second = j + 1 < rows;
            let a = &field[j * width..(j + 1) * width];
            for (i, z) in self.row.iter_mut().enumerate() {
                let re = if i < width { a[i] } else { 0.0 };
                let im = if second && i < width {
                    field[(j + 1) * width + i]
                } else {
                    0.0
                };
                *z = Complex::new(re, im);
            }
            self.row_forward.process_with_scratch(&mut self.row, &mut self.scratch);
            for k in 0..kx {
                let zk = self.row[k];
                let zn = self.row[(px - k) % px].conj();
                // Rows a (real part) and b (imaginary part): A = (Z_k + conj Z_−k)/2,
                // B = (Z_k − conj Z_−k)/(2i).
                self.spectrum[k * py + j] = 0.5 * (zk + zn);
                if second {
                    let d = zk - zn;
                    self.spectrum[k * py + j + 1] = Complex::new(0.5 * d.im, -0.5 * d.re);
                }
            }
        }
        for k in 0..kx {
            self.spectrum[k * py + rows..(k + 1) * py].fill(Complex::new(0.0, 0.0));
        }
        self.column_forward
            .process_with_scratch(&mut self.spectrum, &mut self.scratch);
    }

    /// The first ny rows (nx values each) of the real field whose half spectrum is in `spectrum`.
    fn inverse(&mut self, out: &mut [f64]) {
        let (px, py, nx, ny) = (self.px, self.py, self.nx, self.ny);
        let half = px / 2;
        self.column_inverse
            .process_with_scratch(&mut self.spectrum, &mut self.scratch);
        for j in (0..ny).step_by(2) {
            let second = j + 1 < ny;
            // Each real row's x spectrum is Hermitian: the bins above px/2 are conjugates.
            for k in 0..px {
                let (kk, conj) = if k <= half { (k, false) } else { (px - k, true) };
                let mut a = self.spectrum[kk * py + j];
                let mut b = if second {
                    self.spectrum[kk * py + j + 1]
                } else {
                    Complex::new(0.0, 0.0)
                };
                if conj {
                    a = a.conj();
                    b = b.conj();
                }
                // a + i·b
                self.row[k] = Complex::new(a.re - b.im, a.im + b.re);
            }
            self.row_inverse.process_with_scratch(&mut self.row, &mut self.scratch);
            for i in 0..nx {
                out[j * nx + i] = self.row[i].re;
                if second {
                    out[(j + 1) * nx + i] = self.row[i].im;
                }
            }
        }
    }
}

/// The smallest n' ≥ n with no prime factor above 5.
fn smooth(n: usize) -> usize {
    (n.max(1)..)
        .find(|&m| {
            let mut r = m;
            for f in [2, 3, 5] {
                while r % f == 0 {
                    r /= f;
                }
            }
            r == 1
        })
        .unwrap_or(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equals_the_direct_sum_for_odd_and_even_sizes() {
        // An arbitrary uneven kernel (even in both offsets, as the influence coefficients are).
        let kernel = |di: i64, dj: i64| 1.0 / (1.0 + (di * di) as f64 + 0.7 * (dj * dj) as f64).sqrt();
        for (nx, ny) in [(5, 4), (4, 7), (1, 3), (6, 1), (7, 11), (29, 13)] {
            let mut conv = Convolver::new(nx, ny, kernel);
            let field: Vec<f64> = (0..nx * ny).map(|n| ((n * 37 % 11) as f64) - 3.0).collect();
            let mut out = vec![0.0; nx * ny];
            conv.apply(&field, &mut out);
            for j in 0..ny {
                for i in 0..nx {
                    let mut direct = 0.0;
                    for jj in 0..ny {
                        for ii in 0..nx {
                            direct += kernel(i as i64 - ii as i64, j as i64 - jj as i64) * field[jj * nx + ii];
                        }
                    }
                    let got = out[j * nx + i];
                    assert!(
                        (got - direct).abs() < 1e-12 * (1.0 + direct.abs()),
                        "{nx}x{ny} ({i},{j}): {got} {direct}"
                    );
                }
            }
            // The element-wise update adds up to the same sum.
            let mut sum = vec![0.0; nx * ny];
            for (k, &f) in field.iter().enumerate() {
                conv.add_element(&mut sum, k, f);
            }
            for (a, b) in sum.iter().zip(&out) {
                assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()), "{nx}x{ny}: {a} {b}");
            }
        }
    }
}
