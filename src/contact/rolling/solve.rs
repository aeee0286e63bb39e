//! The normal contact on the elastic half-space at each rolling position, and the quasi-static roll.

use super::super::halfspace::{Control, Grid, HalfSpaceError, Solution, SolveOptions, Solver};
use super::super::hertz::Elastic;
use super::super::placement::{Track, Wheelset};
use super::super::{ContactError, check_range};
use super::FlatDeviation;
use super::gap::{Sections, Window, check_element, choose_window, fill_gap};
use serde::Serialize;
use std::collections::HashMap;
use std::collections::hash_map::Entry;

/// What can go wrong in a rolling contact; each message names the value and its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RollingError {
    #[error(transparent)]
    Contact(#[from] ContactError),
    #[error(transparent)]
    HalfSpace(#[from] HalfSpaceError),
    #[error(
        "the contact at rolling position {position_mm} mm reaches the edge of the potential contact area \
         chosen for positions {from_mm} … {to_mm} mm and loads up to {load_kn} kN"
    )]
    AreaTooSmall {
        position_mm: f64,
        from_mm: f64,
        to_mm: f64,
        load_kn: f64,
    },
}

/// Inputs of a rolling contact besides the profiles and the flat.
#[derive(Debug, Clone)]
pub struct RollingOptions {
    /// Side of the square elements, m.
    pub element: f64,
    pub elastic: Elastic,
    /// Lateral displacement of the wheelset, m.
    pub lateral: f64,
    pub solve: SolveOptions,
}

impl Default for RollingOptions {
    fn default() -> Self {
        Self {
            element: 0.4e-3,
            elastic: super::super::halfspace::steel(),
            lateral: 0.0,
            solve: SolveOptions::default(),
        }
    }
}

/// Factor on the Hertz approach of the largest load that sets the region where the gap can close
/// ([`choose_window`]): the profiles' contact is not exactly Hertzian (S1002 on 60E1 at 100 kN: a
/// half-space approach 1.0–1.1× Hertz's), and a flat's corner stiffens or softens it further.
const BOUND_FACTOR: f64 = 1.25;

/// Each time a contact reaches the area's edge in [`roll`], the bound grows by this, at most
/// [`REGROWS`] times.
const REGROW: f64 = 1.6;
const REGROWS: usize = 3;

/// The flat wheel on its rail, ready to solve the normal contact at any rolling position in the range
/// it was built for: the rows across the tread, the potential contact area, and the solver on it.
pub struct RollingContact {
    sections: Sections,
    flat: FlatDeviation,
    window: Window,
    solver: Solver,
    solve_options: SolveOptions,
    /// The range of positions and the load the area was chosen for (for the error that says so).
    range: (f64, f64, f64),
    gap: Vec<f64>,
    /// The rolling position `gap` was filled for (several solves at one position share it).
    gap_position: Option<f64>,
    lowest_gap: f64,
    /// Solvers for the parts of the area solved under a prescribed approach, by size.
    parts: HashMap<(usize, usize), Solver>,
    part_gap: Vec<f64>,
    part_warm: Vec<f64>,
}

/// A part's sides are rounded up to a multiple of this many elements, so that a table's solves share a
/// few part solvers.
const PART_ROUNDING: usize = 8;
/// A part larger than this fraction of the area is solved on the whole area.
const PART_LARGEST: f64 = 0.6;

/// One solve at a rolling position.
#[derive(Debug, Clone)]
pub struct RollingSolution {
    /// Rolling position X, m.
    pub position: f64,
    /// The lowest undeformed gap on the area, m (0 away from the flat).
    pub lowest_gap: f64,
    pub solution: Solution,
}

/// One rolling position's figures, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RollPoint {
    /// Rolling position X, m.
    pub x: f64,
    /// Drop of the wheel centre from where the undeformed unflatted wheel just touches, m (the solver's
    /// approach measured from h = 0).
    pub centre_drop: f64,
    /// Rigid approach: the largest overlap of the undeformed surfaces, δ − min h, m.
    pub approach: f64,
    pub normal_force: f64,
    pub max_pressure: f64,
    pub patch_length: f64,
    pub patch_width: f64,
    pub area: f64,
    pub patches: usize,
    /// Local wheel y of the force's centroid, m.
    pub contact_y: f64,
    pub iterations: usize,
}

impl RollingSolution {
    pub fn point(&self) -> RollPoint {
        let s = &self.solution;
        RollPoint {
            x: self.position,
            centre_drop: s.approach,
            approach: s.approach - self.lowest_gap,
            normal_force: s.force,
            max_pressure: s.max_pressure,
            patch_length: s.patch_length,
            patch_width: s.patch_width,
            area: s.area,
            patches: s.patches,
            contact_y: s.centroid.1,
            iterations: s.iterations,
        }
    }
}

impl RollingContact {
    /// The contact of the right wheel of `wheelset` (with `flat`) on `track`, for rolling positions
    /// over the range of `positions` (m) and loads up to `max_load` (N).
    pub fn new(
        wheelset: &Wheelset,
        track: &Track,
        flat: FlatDeviation,
        positions: &[f64],
        max_load: f64,
        options: &RollingOptions,
    ) -> Result<Self, RollingError> {
        Self::with_bound_factor(wheelset, track, flat, positions, max_load, options, BOUND_FACTOR)
    }

    fn with_bound_factor(
        wheelset: &Wheelset,
        track: &Track,
        flat: FlatDeviation,
        positions: &[f64],
        max_load: f64,
        options: &RollingOptions,
        factor: f64,
    ) -> Result<Self, RollingError> {
        let element = check_element(options.element)?;
        check_range("load", max_load, 1.0, 5e6, "1 N … 5 MN")?;
        for &x in positions {
            check_range("rolling position", x, -1.0, 1.0, "−1 … 1 m")?;
        }
        let elastic = &options.elastic;
        // The rows across: first at a generous limit to find the bound, then the rows that can close.
        let probe = Sections::new(wheelset, track, options.lateral, element, 20e-6, elastic)?;
        let bound = factor * probe.approach_bound(max_load, elastic)?;
        let limit = (bound + flat.depth()).min(0.02);
        let sections = Sections::new(wheelset, track, options.lateral, element, limit, elastic)?;
        let window = choose_window(&sections, &flat, positions, bound);
        let grid = Grid::new(
            window.x0,
            sections.y(window.row0),
            element,
            element,
            window.nx,
            window.ny,
        )?;
        let solver = Solver::new(grid, elastic)?;
        let lo = positions.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = positions.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Ok(Self {
            sections,
            flat,
            window,
            solver,
            solve_options: options.solve.clone(),
            range: (lo, hi, max_load),
            gap: vec![0.0; window.nx * window.ny],
            gap_position: None,
            lowest_gap: f64::INFINITY,
            parts: HashMap::new(),
            part_gap: Vec::new(),
            part_warm: Vec::new(),
        })
    }

    pub fn grid(&self) -> &Grid {
        self.solver.grid()
    }

    /// The padded FFT size of a solve on the whole area.
    pub fn fft_size(&self) -> (usize, usize) {
        self.solver.fft_size()
    }

    pub fn flat(&self) -> &FlatDeviation {
        &self.flat
    }

    /// The undeformed gap at rolling position `x` on every element (grid order), m; returns the lowest.
    pub fn gap_at(&self, x: f64, out: &mut [f64]) -> f64 {
        fill_gap(&self.sections, &self.flat, &self.window, x, out)
    }

    /// The normal contact at rolling position `x` under `control`, starting from `warm` (e.g. the
    /// previous position's pressure). An error if the contact reaches the area's edge.
    pub fn solve_at(
        &mut self,
        x: f64,
        control: Control,
        warm: Option<&[f64]>,
    ) -> Result<RollingSolution, RollingError> {
        check_range("rolling position", x, -1.0, 1.0, "−1 … 1 m")?;
        let mut gap = std::mem::take(&mut self.gap);
        if self.gap_position != Some(x) {
            self.lowest_gap = self.gap_at(x, &mut gap);
            self.gap_position = Some(x);
        }
        let lowest = self.lowest_gap;
        let solved = match control {
            Control::Approach(d) => self.solve_on_part(&gap, d, warm),
            Control::Load(_) => self.solver.solve(&gap, control, warm, &self.solve_options),
        };
        self.gap = gap;
        let solution = solved?;
        if touches_edge(self.grid(), &solution.pressure) {
            let (lo, hi, load) = self.range;
            return Err(RollingError::AreaTooSmall {
                position_mm: crate::units::m_to_mm(x),
                from_mm: crate::units::m_to_mm(lo),
                to_mm: crate::units::m_to_mm(hi),
                load_kn: load * 1e-3,
            });
        }
        Ok(RollingSolution {
            position: x,
            lowest_gap: lowest,
            solution,
        })
    }
}

impl RollingContact {
    /// The solve under the approach δ on the smallest part of the area that holds every element with a
    /// gap below δ: no other element can carry pressure (there the surfaces would have to overlap by
    /// more than δ less their elastic displacement, which is positive), so the answer is the whole
    /// area's at a fraction of its work. The solution is given on the whole area.
    fn solve_on_part(&mut self, gap: &[f64], delta: f64, warm: Option<&[f64]>) -> Result<Solution, HalfSpaceError> {
        let grid = *self.solver.grid();
        let (nx, ny) = (grid.nx, grid.ny);
        let (mut i_lo, mut i_hi, mut j_lo, mut j_hi) = (usize::MAX, 0, usize::MAX, 0);
        for (j, row) in gap.chunks_exact(nx).enumerate() {
            for (i, &h) in row.iter().enumerate() {
                if h < delta {
                    (i_lo, i_hi, j_lo, j_hi) = (i_lo.min(i), i_hi.max(i), j_lo.min(j), j_hi.max(j));
                }
            }
        }
        let round = |n: usize, most: usize| n.div_ceil(PART_ROUNDING).saturating_mul(PART_ROUNDING).min(most);
        let (px, py) = if i_lo == usize::MAX {
            (nx, ny)
        } else {
            (round(i_hi - i_lo + 1, nx), round(j_hi - j_lo + 1, ny))
        };
        if (px * py) as f64 > PART_LARGEST * (nx * ny) as f64 {
            return self
                .solver
                .solve(gap, Control::Approach(delta), warm, &self.solve_options);
        }
        // The rounded part kept inside the area.
        let (i0, j0) = (i_lo.min(nx - px), j_lo.min(ny - py));
        let take = |from: &[f64], to: &mut Vec<f64>| {
            to.clear();
            for j in j0..j0 + py {
                to.extend_from_slice(&from[j * nx + i0..j * nx + i0 + px]);
            }
        };
        take(gap, &mut self.part_gap);
        if let Some(w) = warm {
            take(w, &mut self.part_warm);
        }
        let (x0, y0) = (grid.x(i0), grid.y(j0));
        let solver = match self.parts.entry((px, py)) {
            Entry::Occupied(e) => e.into_mut(),
            Entry::Vacant(e) => {
                let part = Grid::new(x0, y0, grid.dx, grid.dy, px, py)?;
                e.insert(self.solver.for_part(part)?)
            }
        };
        solver.move_to(x0, y0);
        let part_warm = warm.map(|_| self.part_warm.as_slice());
        let mut solution = solver.solve(&self.part_gap, Control::Approach(delta), part_warm, &self.solve_options)?;
        let mut pressure = vec![0.0; nx * ny];
        for (j, row) in solution.pressure.chunks_exact(px).enumerate() {
            pressure[(j0 + j) * nx + i0..(j0 + j) * nx + i0 + px].copy_from_slice(row);
        }
        solution.pressure = pressure;
        Ok(solution)
    }
}

/// Whether any element on the border of the grid carries pressure.
fn touches_edge(grid: &Grid, pressure: &[f64]) -> bool {
    let (nx, ny) = (grid.nx, grid.ny);
    let loaded = |i: usize, j: usize| pressure[j * nx + i] > 0.0;
    (0..nx).any(|i| loaded(i, 0) || loaded(i, ny - 1)) || (0..ny).any(|j| loaded(0, j) || loaded(nx - 1, j))
}

/// A quasi-static roll: the figures at each position, and the contact it was solved with (for a pressure
/// field at one position, warm from the roll's).
pub struct Roll {
    pub points: Vec<RollPoint>,
    pub contact: RollingContact,
    /// The last position's pressure field.
    pub last_pressure: Vec<f64>,
}

/// The wheel rolled over `positions` (m, in this order) under the constant `load` (N), each position
/// warm-started from the previous one. Where a contact reaches the potential area's edge the area is
/// chosen again with a larger bound and the roll repeated.
pub fn roll(
    wheelset: &Wheelset,
    track: &Track,
    flat: FlatDeviation,
    positions: &[f64],
    load: f64,
    options: &RollingOptions,
) -> Result<Roll, RollingError> {
    let mut factor = BOUND_FACTOR;
    let mut flat = flat;
    let mut attempt = 0;
    loop {
        let mut contact = RollingContact::with_bound_factor(wheelset, track, flat, positions, load, options, factor)?;
        let mut points = Vec::with_capacity(positions.len());
        let mut warm: Option<Vec<f64>> = None;
        let mut failed = None;
        for &x in positions {
            match contact.solve_at(x, Control::Load(load), warm.as_deref()) {
                Ok(s) => {
                    points.push(s.point());
                    warm = Some(s.solution.pressure);
                }
                Err(e @ RollingError::AreaTooSmall { .. }) => {
                    failed = Some(e);
                    break;
                }
                Err(e) => return Err(e),
            }
        }
        match failed {
            None => {
                return Ok(Roll {
                    points,
                    last_pressure: warm.unwrap_or_default(),
                    contact,
                });
            }
            Some(e) if attempt == REGROWS => return Err(e),
            Some(_) => {
                attempt += 1;
                factor *= REGROW;
                flat = contact.flat;
            }
        }
    }
}
