//! Polonsky & Keer's conjugate-gradient solution of the normal contact problem on a grid, under a
//! prescribed load or a prescribed approach (the problem and the criterion: the module's doc).

use super::convolution::Convolver;
use super::patch::measure;
use super::{Elastic, Grid, HalfSpaceError, influence};

/// What is prescribed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// Total normal force, N, > 0.
    Load(f64),
    /// Rigid approach δ, m, measured from h = 0.
    Approach(f64),
}

/// When a solve stops.
#[derive(Debug, Clone)]
pub struct SolveOptions {
    /// Relative gap residual to reach (the module doc defines it).
    pub tolerance: f64,
    /// Conjugate-gradient steps allowed before [`HalfSpaceError::NotConverged`].
    pub max_iterations: usize,
}

impl Default for SolveOptions {
    /// 1e-6: the force or approach then agrees with a fully converged solve to about 1e-6 and the
    /// pressures to 1e-4 of the peak (tests/halfspace.rs), far inside the discretisation error of
    /// any element size that resolves a patch (0.03 % for Hertz at 0.4 mm).
    fn default() -> Self {
        Self {
            tolerance: 1e-6,
            max_iterations: 2000,
        }
    }
}

/// One solution of the contact problem.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Pa, per element, grid order.
    pub pressure: Vec<f64>,
    /// N (Σ p·element area).
    pub force: f64,
    /// δ, m: the rigid approach measured from h = 0.
    pub approach: f64,
    /// Pa.
    pub max_pressure: f64,
    /// m: extent along x of the loaded elements, first to last loaded column, whole elements.
    pub patch_length: f64,
    /// m: the same along y.
    pub patch_width: f64,
    /// m²: loaded elements × element area.
    pub area: f64,
    /// 4-connected groups of loaded elements.
    pub patches: usize,
    /// Force-weighted centre (x, y), m; with no load, the centre of the element of smallest gap.
    pub centroid: (f64, f64),
    /// Conjugate-gradient steps taken (each is two convolutions).
    pub iterations: usize,
}

/// The solver for one grid and material: it owns the FFT of the influence coefficients and its
/// scratch buffers, so repeated solves (a roll over positions, a table) allocate nothing new but
/// their solutions.
pub struct Solver {
    grid: Grid,
    convolver: Convolver,
    p: Vec<f64>,
    u: Vec<f64>,
    g: Vec<f64>,
    t: Vec<f64>,
    r: Vec<f64>,
    seen: Vec<bool>,
    stack: Vec<usize>,
    /// Elements clipped or entered in a step, with their pressure change (for the update of u).
    changed: Vec<(usize, f64)>,
}

/// Above this many changed elements in a step, u is recomputed by convolution instead of being
/// updated element by element (each update costs nx·ny operations, a convolution a few dozen times
/// as much on the grids of a wheel-rail patch).
const SPARSE_UPDATES: usize = 32;
/// Steps between full recomputations of u, so round-off in the carried u cannot build up.
const REFRESH: usize = 25;

impl Solver {
    /// Plans the FFTs and transforms the influence coefficients of `grid` for two bodies of
    /// `elastic` (E finite > 0, −1 < ν < 0.5).
    pub fn new(grid: Grid, elastic: &Elastic) -> Result<Solver, HalfSpaceError> {
        let grid = Grid::new(grid.x0, grid.y0, grid.dx, grid.dy, grid.nx, grid.ny)?;
        if !(elastic.young.is_finite() && elastic.young > 0.0) {
            return Err(HalfSpaceError::OutOfRange {
                parameter: "Young's modulus",
                value: elastic.young,
                allowed: "finite and > 0 Pa",
            });
        }
        if !(elastic.poisson > -1.0 && elastic.poisson < 0.5) {
            return Err(HalfSpaceError::OutOfRange {
                parameter: "Poisson's ratio",
                value: elastic.poisson,
                allowed: "−1 < ν < 0.5",
            });
        }
        let modulus = elastic.contact_modulus();
        let (dx, dy) = (grid.dx, grid.dy);
        let convolver = Convolver::new(grid.nx, grid.ny, |di, dj| {
            influence::coefficient(di, dj, dx, dy, modulus)
        });
        Ok(Self::with_convolver(grid, convolver))
    }

    /// A solver for `part`, a grid of this one's element size and at most its extent in each direction
    /// (anywhere): the influence coefficients depend only on the offsets between elements, so they are
    /// taken from this solver's instead of being evaluated again.
    pub fn for_part(&self, part: Grid) -> Result<Solver, HalfSpaceError> {
        let part = Grid::new(part.x0, part.y0, part.dx, part.dy, part.nx, part.ny)?;
        let g = &self.grid;
        if part.dx != g.dx || part.dy != g.dy || part.nx > g.nx || part.ny > g.ny {
            return Err(HalfSpaceError::NotAPart {
                part: (part.nx, part.ny, part.dx, part.dy),
                grid: (g.nx, g.ny, g.dx, g.dy),
            });
        }
        let convolver = Convolver::new(part.nx, part.ny, |di, dj| self.convolver.coefficient(di, dj));
        Ok(Self::with_convolver(part, convolver))
    }

    /// Moves the grid so that its first element's centre is at (x0, y0), m: the coefficients do not
    /// change with the place (a part of a larger area solved wherever the contact is).
    pub fn move_to(&mut self, x0: f64, y0: f64) {
        self.grid.x0 = x0;
        self.grid.y0 = y0;
    }

    fn with_convolver(grid: Grid, convolver: Convolver) -> Solver {
        let n = grid.len();
        Solver {
            grid,
            convolver,
            p: vec![0.0; n],
            u: vec![0.0; n],
            g: vec![0.0; n],
            t: vec![0.0; n],
            r: vec![0.0; n],
            seen: vec![false; n],
            stack: Vec::with_capacity(n),
            changed: Vec::with_capacity(n),
        }
    }

    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The padded FFT size (2nx, 2ny) each convolution transforms.
    pub fn fft_size(&self) -> (usize, usize) {
        self.convolver.fft_size()
    }

    /// The convolutions (FFT pairs of [`Self::fft_size`]) the last solve did: its work.
    pub fn last_convolutions(&self) -> usize {
        self.convolver.count
    }

    /// u = C * p, the combined normal displacement of both surfaces, m (for checks and pictures).
    /// `pressure` has the grid's length (Pa, grid order); a shorter one is padded with zeros.
    pub fn displacement(&mut self, pressure: &[f64]) -> Vec<f64> {
        let n = self.grid.len();
        self.p.fill(0.0);
        let m = pressure.len().min(n);
        self.p[..m].copy_from_slice(&pressure[..m]);
        let mut out = vec![0.0; n];
        self.convolver.apply(&self.p, &mut out);
        out
    }

    /// `gap`: the undeformed gap h of every element, m (grid order; f64::INFINITY = never in contact).
    /// The problem: p ≥ 0, u − (δ − h) = 0 where p > 0, u ≥ δ − h where p = 0 (u = C * p, both bodies).
    /// `warm`: a pressure field to start from (e.g. the previous position's), same length; under load
    /// control it is scaled to the load.
    pub fn solve(
        &mut self,
        gap: &[f64],
        control: Control,
        warm: Option<&[f64]>,
        options: &SolveOptions,
    ) -> Result<Solution, HalfSpaceError> {
        let n = self.grid.len();
        self.convolver.count = 0;
        check_inputs(n, gap, warm, options)?;
        let min_gap = gap.iter().copied().fold(f64::INFINITY, f64::min);
        let load = match control {
            Control::Load(w) => {
                if !(w.is_finite() && w > 0.0) {
                    return Err(HalfSpaceError::BadLoad { value: w });
                }
                if min_gap == f64::INFINITY {
                    return Err(HalfSpaceError::NothingToTouch);
                }
                Some(w)
            }
            Control::Approach(d) => {
                if !d.is_finite() {
                    return Err(HalfSpaceError::BadApproach { value: d });
                }
                if d <= min_gap {
                    return Ok(self.untouched(gap, d));
                }
                None
            }
        };
        let area = self.grid.element_area();

        // Starting pressure: the warm field where it can touch, else a cold guess.
        self.p.fill(0.0);
        if let Some(w) = warm {
            for ((p, &w), &h) in self.p.iter_mut().zip(w).zip(gap) {
                if h.is_finite() {
                    *p = w;
                }
            }
        }
        if self.p.iter().all(|&p| p == 0.0) {
            self.cold_start(gap, control);
        }
        if let Some(w) = load {
            let total: f64 = self.p.iter().sum::<f64>() * area;
            self.p.iter_mut().for_each(|p| *p *= w / total);
        }

        let mut conjugate = false;
        let mut g_old = 1.0;
        self.t.fill(0.0);
        // u is carried from step to step (u − τ·C t plus the few elements clipped or entered),
        // recomputed by a full convolution when many change, every REFRESH steps, and before the
        // answer is accepted.
        let mut fresh = false;
        let mut since_fresh = 0;
        let mut steps = 0;
        let mut restarted = false;
        let residual = loop {
            if !fresh {
                self.convolver.apply(&self.p, &mut self.u);
                fresh = true;
                since_fresh = 0;
            }
            // Under approach control, first the energy-minimising multiple of p (a line search along
            // p itself: the load level, the mode the conjugate gradient finds slowest).
            if let Control::Approach(d) = control {
                let (mut num, mut den) = (0.0, 0.0);
                for ((&p, &u), &h) in self.p.iter().zip(&self.u).zip(gap) {
                    if p > 0.0 {
                        num += (d - h) * p;
                        den += u * p;
                    }
                }
                let s = num / den;
                if s.is_finite() && s > 0.0 {
                    self.p.iter_mut().for_each(|p| *p *= s);
                    self.u.iter_mut().for_each(|u| *u *= s);
                }
            }
            let delta = match control {
                Control::Load(_) => {
                    let (mut sum, mut count) = (0.0, 0usize);
                    for ((&p, &u), &h) in self.p.iter().zip(&self.u).zip(gap) {
                        if p > 0.0 {
                            sum += u + h;
                            count += 1;
                        }
                    }
                    sum / count as f64
                }
                Control::Approach(d) => d,
            };
            let (mut in_contact, mut violation, mut overlap) = (0.0, 0.0, 0.0);
            for (i, &h) in gap.iter().enumerate() {
                if !h.is_finite() {
                    self.g[i] = f64::INFINITY;
                    continue;
                }
                let g = self.u[i] + h - delta;
                self.g[i] = g;
                if self.p[i] > 0.0 {
                    in_contact += g * g;
                } else if g < 0.0 {
                    violation += g * g;
                }
                if h < delta {
                    overlap += (delta - h) * (delta - h);
                }
            }
            let residual = ((in_contact + violation) / overlap).sqrt();
            if residual <= options.tolerance {
                if since_fresh == 0 {
                    return Ok(self.solution(gap, delta, steps));
                }
                // Check against an exact u before accepting.
                fresh = false;
                continue;
            }
            if steps == options.max_iterations || !residual.is_finite() {
                break residual;
            }
            steps += 1;

            // Conjugate direction on the loaded elements.
            let ratio = if conjugate && g_old > 0.0 {
                in_contact / g_old
            } else {
                0.0
            };
            g_old = in_contact;
            for i in 0..n {
                self.t[i] = if self.p[i] > 0.0 {
                    self.g[i] + ratio * self.t[i]
                } else {
                    0.0
                };
            }
            self.convolver.apply(&self.t, &mut self.r);
            // Under load control the step keeps the load: r less its mean over the loaded elements.
            let mean = if load.is_some() {
                let (mut sum, mut count) = (0.0, 0usize);
                for (&p, &r) in self.p.iter().zip(&self.r) {
                    if p > 0.0 {
                        sum += r;
                        count += 1;
                    }
                }
                sum / count as f64
            } else {
                0.0
            };
            let (mut num, mut den) = (0.0, 0.0);
            for i in 0..n {
                if self.p[i] > 0.0 {
                    num += self.g[i] * self.t[i];
                    den += (self.r[i] - mean) * self.t[i];
                }
            }
            if den.is_nan() || den <= 0.0 {
                // No descent left on the loaded elements (all were clipped, or their gap is
                // already closed while others overlap): start again from the cold guess, once.
                if restarted {
                    break residual;
                }
                restarted = true;
                self.cold_start(gap, control);
                if let Some(w) = load {
                    let total: f64 = self.p.iter().sum::<f64>() * area;
                    self.p.iter_mut().for_each(|p| *p *= w / total);
                }
                conjugate = false;
                fresh = false;
                continue;
            }
            let tau = num / den;
            // The step on the loaded elements, clipped at p = 0; unloaded elements that overlap
            // enter with a steepest-descent step, and then the conjugacy restarts.
            self.changed.clear();
            conjugate = true;
            for k in 0..n {
                let (p, g) = (self.p[k], self.g[k]);
                let predicted = if p > 0.0 { p - tau * self.t[k] } else { 0.0 };
                let mut next = predicted.max(0.0);
                if next == 0.0 && g < 0.0 {
                    next = -tau * g;
                    conjugate = false;
                }
                if next != predicted {
                    self.changed.push((k, next - predicted));
                }
                self.p[k] = next;
            }
            if self.changed.len() <= SPARSE_UPDATES && since_fresh < REFRESH {
                for (u, &r) in self.u.iter_mut().zip(&self.r) {
                    *u -= tau * r;
                }
                for &(k, c) in &self.changed {
                    self.convolver.add_element(&mut self.u, k, c);
                }
                since_fresh += 1;
            } else {
                fresh = false;
            }
            if let Some(w) = load {
                let total: f64 = self.p.iter().sum::<f64>() * area;
                if total.is_nan() || total <= 0.0 {
                    break residual;
                }
                let scale = w / total;
                self.p.iter_mut().for_each(|p| *p *= scale);
                self.u.iter_mut().for_each(|u| *u *= scale);
            }
        };
        Err(HalfSpaceError::NotConverged {
            iterations: steps,
            residual,
            tolerance: options.tolerance,
        })
    }

    /// Polonsky & Keer's start under load control: uniform on every element that can touch; under
    /// approach control the rigid overlap (its scale comes from the first step's line search).
    fn cold_start(&mut self, gap: &[f64], control: Control) {
        for (p, &h) in self.p.iter_mut().zip(gap) {
            *p = match control {
                Control::Load(_) if h.is_finite() => 1.0,
                Control::Load(_) => 0.0,
                Control::Approach(d) => (d - h).max(0.0),
            };
        }
    }

    fn solution(&mut self, gap: &[f64], approach: f64, iterations: usize) -> Solution {
        let m = measure(&self.grid, &self.p, &mut self.seen, &mut self.stack);
        Solution {
            pressure: self.p.clone(),
            force: m.force,
            approach,
            max_pressure: m.max_pressure,
            patch_length: m.length,
            patch_width: m.width,
            area: m.area,
            patches: m.patches,
            centroid: m.centroid.unwrap_or_else(|| self.closest(gap)),
            iterations,
        }
    }

    /// The zero solution of an approach that touches nothing.
    fn untouched(&mut self, gap: &[f64], approach: f64) -> Solution {
        self.p.fill(0.0);
        self.solution(gap, approach, 0)
    }

    /// Centre of the element of smallest gap.
    fn closest(&self, gap: &[f64]) -> (f64, f64) {
        let (mut best, mut index) = (f64::INFINITY, 0);
        for (k, &h) in gap.iter().enumerate() {
            if h < best {
                best = h;
                index = k;
            }
        }
        (self.grid.x(index % self.grid.nx), self.grid.y(index / self.grid.nx))
    }
}

fn check_inputs(n: usize, gap: &[f64], warm: Option<&[f64]>, options: &SolveOptions) -> Result<(), HalfSpaceError> {
    if gap.len() != n {
        return Err(HalfSpaceError::Length {
            what: "gap",
            found: gap.len(),
            expected: n,
        });
    }
    if let Some((index, &value)) = gap
        .iter()
        .enumerate()
        .find(|(_, h)| h.is_nan() || **h == f64::NEG_INFINITY)
    {
        return Err(HalfSpaceError::BadGap { index, value });
    }
    if let Some(w) = warm {
        if w.len() != n {
            return Err(HalfSpaceError::Length {
                what: "starting pressure",
                found: w.len(),
                expected: n,
            });
        }
        if let Some((index, &value)) = w.iter().enumerate().find(|(_, p)| !(p.is_finite() && **p >= 0.0)) {
            return Err(HalfSpaceError::BadWarmStart { index, value });
        }
    }
    if !(options.tolerance.is_finite() && options.tolerance > 0.0) {
        return Err(HalfSpaceError::OutOfRange {
            parameter: "solver tolerance",
            value: options.tolerance,
            allowed: "finite and > 0",
        });
    }
    Ok(())
}
