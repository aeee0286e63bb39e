//! The flat wheel's normal contact on the elastic half-space (input mode `half-space`): the force
//! F(s, δ) of the non-Hertzian solution ([`crate::contact::halfspace`]) at tread coordinate s and wheel–rail
//! approach δ, tabulated once per flat and contact geometry.
//!
//! A table does not depend on the speed, so one serves a whole P1–speed curve or a study column: tables are
//! kept in a small process-wide cache keyed by the gap fields they were solved for.
//!
//! At each position s_i the solver is run with the approach prescribed at overlaps δ' = δ − lift_i
//! (lift_i: the smallest undeformed gap at s_i, the rigid wheel's lift over the flat) on a uniform grid
//! 0, Δ, 2Δ, …; the table holds F^(2/3), which is linear in δ' for a Hertzian contact (F = (δ'/G)^(3/2)),
//! so piecewise-linear interpolation is exact there and close to it where the flat makes the contact
//! non-Hertzian. Between positions the force at the same δ is interpolated linearly, each position with its
//! own lift; beyond the last overlap F^(2/3) is extrapolated along the last piece.

use crate::contact::halfspace::{Control, Elastic};
use crate::contact::rolling::{RollingContact, RollingError};
use rayon::prelude::*;
use std::collections::VecDeque;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, OnceLock};

/// Builds the flat wheel's rolling contact for the given rolling positions (one per worker: each owns
/// its solver and buffers).
pub type MakeContact<'a> = dyn Fn(&[f64]) -> Result<RollingContact, RollingError> + Sync + 'a;

/// The positions and overlaps a table covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableRange {
    /// First tread coordinate, step and count of the positions, m. The first position must lie where the
    /// flat does not reach the contact area (it is the law off the flat).
    pub start: f64,
    pub step: f64,
    pub positions: usize,
    /// The largest force the table must reach, N: the overlaps go to 1.2 times the one that carries it
    /// off the flat.
    pub max_force: f64,
    /// The number of overlap steps.
    pub overlaps: usize,
}

impl TableRange {
    /// The tabulated rolling positions, m.
    pub fn positions(&self) -> Vec<f64> {
        (0..self.positions).map(|i| self.start + i as f64 * self.step).collect()
    }
}

/// A kept table: the key of its inputs (when the flat gave one), the hash of the gap fields it was
/// solved for, and the table.
type Cache = VecDeque<(Option<u64>, u64, Arc<HalfSpaceLaw>)>;

/// One worker's rows: position index, F^(2/3) over the overlaps, solver iterations.
type Rows = Vec<(usize, Vec<f64>, usize)>;

/// The tabulated law.
#[derive(Debug)]
pub struct HalfSpaceLaw {
    start: f64,
    step: f64,
    positions: usize,
    overlap_step: f64,
    /// Overlap samples per position (the overlap steps + 1, from 0).
    samples: usize,
    /// Rigid lift at each position, m.
    lift: Vec<f64>,
    /// F^(2/3) at (position i, overlap k), position-major, N^(2/3).
    table: Vec<f64>,
    /// Solves done to build the table, and the solver iterations they took.
    pub solves: usize,
    pub iterations: usize,
}

/// A table could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("half-space contact table: {0}")]
pub struct TableError(pub String);

impl HalfSpaceLaw {
    /// The table over `range` for the contact `make` builds, from the cache when the same inputs or the
    /// same gap fields were solved before.
    /// `elastic`: the material the contact was made with; `inputs`: a hash of everything else `make`
    /// builds from (profiles, placement, element size, the flat's fingerprint), when the flat gives one,
    /// so that a table solved before is found without building the contact and sampling its gaps.
    pub fn cached(
        make: &MakeContact,
        range: &TableRange,
        elastic: &Elastic,
        inputs: Option<u64>,
    ) -> Result<Arc<Self>, TableError> {
        static CACHE: OnceLock<Mutex<Cache>> = OnceLock::new();
        let cache = CACHE.get_or_init(|| Mutex::new(VecDeque::new()));
        let lookup = |hit: &dyn Fn(Option<u64>, u64) -> bool| {
            let c = cache.lock().unwrap_or_else(|e| e.into_inner());
            c.iter().find(|(i, f, _)| hit(*i, *f)).map(|(_, _, law)| law.clone())
        };
        let inputs = inputs.map(|i| range_hash(i, range, elastic));
        let by_inputs = || inputs.and_then(|key| lookup(&|i, _| i == Some(key)));
        if let Some(law) = by_inputs() {
            return Ok(law);
        }
        // One table is built at a time (its solves are parallel): the points of a curve that start
        // together wait for the first one's table instead of each building it.
        static BUILDING: Mutex<()> = Mutex::new(());
        let _building = BUILDING.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(law) = by_inputs() {
            return Ok(law);
        }
        let contact = make(&range.positions()).map_err(|e| TableError(e.to_string()))?;
        let (fields, key) = fingerprint(&contact, range, elastic);
        if let Some(law) = lookup(&|_, f| f == key) {
            return Ok(law);
        }
        let law = Arc::new(Self::build(make, contact, range, fields)?);
        let mut c = cache.lock().unwrap_or_else(|e| e.into_inner());
        // A few flats at a time: the live curves of the current flat and its references, a study's flats.
        const KEEP: usize = 8;
        if c.len() >= KEEP {
            c.pop_front();
        }
        c.push_back((inputs, key, law.clone()));
        Ok(law)
    }

    /// Solves the table. `fields`: the gap at every position (position-major), as [`fingerprint`] made them.
    fn build(
        make: &MakeContact,
        first: RollingContact,
        range: &TableRange,
        fields: Vec<f64>,
    ) -> Result<Self, TableError> {
        let n = first.grid().len();
        let samples = range.overlaps + 1;
        let at = |i: usize| range.start + i as f64 * range.step;
        // The overlap that carries the largest force off the flat, on an area chosen for that position alone.
        let far_approach = make(&[range.start])
            .and_then(|mut far| far.solve_at(range.start, Control::Load(range.max_force), None))
            .map_err(|e| TableError(format!("off the flat under {:.0} kN: {e}", range.max_force * 1e-3)))?
            .solution
            .approach;
        let max_overlap = 1.2 * far_approach;
        let overlap_step = max_overlap / range.overlaps as f64;
        let lift: Vec<f64> = fields
            .chunks(n)
            .map(|g| g.iter().copied().fold(f64::INFINITY, f64::min))
            .collect();
        if let Some(i) = lift.iter().position(|l| !l.is_finite()) {
            return Err(TableError(format!(
                "no element of the potential contact area can touch at s = {:.2} mm",
                at(i) * 1e3
            )));
        }
        // A position whose gap equals the first one's wherever either can close under the largest overlap
        // (the flat does not reach the contact there) copies its row: no other element carries pressure.
        let reach = lift[0] + max_overlap;
        let far = &fields[..n];
        let same_as_far: Vec<bool> = fields
            .chunks(n)
            .zip(&lift)
            .map(|(g, &l)| l == lift[0] && g.iter().zip(far).all(|(a, b)| a == b || a.min(*b) >= reach))
            .collect();
        let solve_rows: Vec<usize> = (0..range.positions).filter(|&i| i == 0 || !same_as_far[i]).collect();
        // Positions in parallel, each worker with its own contact; along the overlaps and from one position
        // to the next each solve starts from the previous pressure field.
        let workers = rayon::current_num_threads().max(1);
        let chunk = solve_rows.len().div_ceil(workers).max(1);
        let first = Mutex::new(Some(first));
        let blocks: Vec<Result<Rows, TableError>> = solve_rows
            .par_chunks(chunk)
            .map(|block| {
                let taken = first.lock().unwrap_or_else(|e| e.into_inner()).take();
                let mut contact = match taken {
                    Some(c) => c,
                    None => make(&range.positions()).map_err(|e| TableError(e.to_string()))?,
                };
                let mut warm: Vec<Option<Vec<f64>>> = vec![None; samples];
                let mut rows = Vec::with_capacity(block.len());
                for &i in block {
                    let (mut row, mut iterations) = (vec![0.0; samples], 0);
                    for k in 1..samples {
                        let delta = lift[i] + k as f64 * overlap_step;
                        let start = warm[k].as_deref().or(warm[k - 1].as_deref());
                        let s = contact
                            .solve_at(at(i), Control::Approach(delta), start)
                            .map_err(|e| TableError(format!("at s = {:.2} mm: {e}", at(i) * 1e3)))?;
                        iterations += s.solution.iterations;
                        row[k] = s.solution.force.max(0.0).powf(2.0 / 3.0);
                        warm[k] = Some(s.solution.pressure);
                    }
                    rows.push((i, row, iterations));
                }
                Ok(rows)
            })
            .collect();
        let mut table = vec![0.0; range.positions * samples];
        let mut iterations = 0;
        for block in blocks {
            for (i, row, it) in block? {
                table[i * samples..(i + 1) * samples].copy_from_slice(&row);
                iterations += it;
            }
        }
        for i in (0..range.positions).filter(|&i| i > 0 && same_as_far[i]) {
            table.copy_within(0..samples, i * samples);
        }
        Ok(Self {
            start: range.start,
            step: range.step,
            positions: range.positions,
            overlap_step,
            samples,
            lift,
            table,
            solves: solve_rows.len() * range.overlaps,
            iterations,
        })
    }

    /// F and dF/dδ at position row `i` and approach δ.
    #[inline]
    fn row(&self, i: usize, delta: f64) -> (f64, f64) {
        let d = delta - self.lift[i];
        if d <= 0.0 {
            return (0.0, 0.0);
        }
        let u = d / self.overlap_step;
        let k = (u as usize).min(self.samples - 2);
        let row = &self.table[i * self.samples..(i + 1) * self.samples];
        let slope = (row[k + 1] - row[k]) / self.overlap_step;
        let phi = row[k] + slope * (d - k as f64 * self.overlap_step);
        if phi <= 0.0 {
            return (0.0, 0.0);
        }
        // F = φ^(3/2), dF/dδ = (3/2)·φ^(1/2)·dφ/dδ.
        let root = phi.sqrt();
        (phi * root, 1.5 * root * slope)
    }

    /// Row and fraction of tread coordinate s, clamped to the table (its ends lie off the flat).
    #[inline]
    fn locate(&self, s: f64) -> (usize, f64) {
        let u = ((s - self.start) / self.step).clamp(0.0, (self.positions - 1) as f64);
        let i = (u as usize).min(self.positions.saturating_sub(2));
        (i, (u - i as f64).min(1.0))
    }

    /// Force at approach δ and tread coordinate s, N, and its slope dF/dδ, N/m.
    #[inline]
    pub fn law(&self, delta: f64, s: f64) -> (f64, f64) {
        if self.positions == 1 {
            return self.row(0, delta);
        }
        let (i, f) = self.locate(s);
        let (a, da) = self.row(i, delta);
        let (b, db) = self.row(i + 1, delta);
        (a * (1.0 - f) + b * f, da * (1.0 - f) + db * f)
    }

    /// The force when the contact is in series with a linear flexibility `c` (m/N): the P that solves
    /// P = F(s, δ − c·P). P − F(δ − c·P) increases with P from −F(δ) at 0, so Newton's method from P = F(δ)
    /// (kept inside [0, F(δ)]) finds its one root.
    pub fn force_in_series(&self, delta: f64, s: f64, c: f64) -> f64 {
        let (upper, _) = self.law(delta, s);
        if upper <= 0.0 || c <= 0.0 {
            return upper;
        }
        let mut p = upper;
        for _ in 0..30 {
            let (f, slope) = self.law(delta - c * p, s);
            let residual = p - f;
            let next = (p - residual / (1.0 + c * slope)).clamp(0.0, upper);
            if (next - p).abs() <= 1e-10 * upper {
                return next;
            }
            p = next;
        }
        p
    }

    /// Approach under the force `p` off the flat (m) and the tangent stiffness there (N/m), for the
    /// static start: from the first position, which lies beyond the flat's reach.
    pub fn compression(&self, p: f64) -> (f64, f64) {
        let (mut lo, mut hi) = (self.lift[0], self.lift[0] + self.overlap_step);
        while self.row(0, hi).0 < p && hi < 1.0 {
            hi += hi - lo;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if self.row(0, mid).0 < p {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (hi, self.row(0, hi).1)
    }

    /// The largest tangent stiffness of the contact at forces up to `p` anywhere over the flat, N/m: for
    /// the stability bound.
    pub fn stiffness_bound(&self, p: f64) -> f64 {
        let mut bound: f64 = 0.0;
        for i in 0..self.positions {
            let row = &self.table[i * self.samples..(i + 1) * self.samples];
            let phi_p = p.max(0.0).powf(2.0 / 3.0);
            // The row's slope at the overlap where it carries p (or its last piece beyond the table).
            let k = row
                .iter()
                .position(|&phi| phi >= phi_p)
                .unwrap_or(self.samples - 1)
                .max(1);
            let slope = (row[k] - row[k - 1]) / self.overlap_step;
            bound = bound.max(1.5 * phi_p.max(row[k]).sqrt() * slope);
        }
        bound
    }

    /// Rigid lift at tread coordinate s, m (the flat's lift of the undeformed wheel off the rail).
    pub fn lift_at(&self, s: f64) -> f64 {
        if self.positions == 1 {
            return self.lift[0];
        }
        let (i, f) = self.locate(s);
        self.lift[i] * (1.0 - f) + self.lift[i + 1] * f
    }
}

/// `inputs` with everything else a table depends on: its range and the material.
fn range_hash(inputs: u64, range: &TableRange, elastic: &Elastic) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    inputs.hash(&mut h);
    for v in [range.start, range.step, range.max_force, elastic.young, elastic.poisson] {
        v.to_bits().hash(&mut h);
    }
    (range.positions, range.overlaps).hash(&mut h);
    h.finish()
}

/// The gap fields of every position and a hash of them with everything else the table depends on.
fn fingerprint(contact: &RollingContact, range: &TableRange, elastic: &Elastic) -> (Vec<f64>, u64) {
    let g = *contact.grid();
    let n = g.len();
    let mut fields = vec![0.0; n * range.positions];
    for (i, out) in fields.chunks_mut(n).enumerate() {
        contact.gap_at(range.start + i as f64 * range.step, out);
    }
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for v in [
        g.x0,
        g.y0,
        g.dx,
        g.dy,
        elastic.young,
        elastic.poisson,
        range.start,
        range.step,
        range.max_force,
    ] {
        v.to_bits().hash(&mut h);
    }
    (g.nx, g.ny, range.positions, range.overlaps).hash(&mut h);
    for v in &fields {
        v.to_bits().hash(&mut h);
    }
    (fields, h.finish())
}
