//! From measured sections to a flat surface: per-section analysis, alignment of direction and offset,
//! resampling to a common grid, the cubic B-spline surface through it (Eqs. 15–21), and the results
//! (depth, lengths, width, volume, depth map, residuals).

mod align;
mod surface_map;

use super::bspline::{EndCondition, KnotRule, SplineError, Surface};
use super::detect::{self, Analysis, DetectOptions, FlatWindow};
use crate::geometry::FlatGeometry;
use crate::units::m_to_mm;
use align::{align, lateral_positions, resample};
use serde::Serialize;
use surface_map::{depth_map, fit_surface, lateral_width, trapezoid};

/// One measured section as the pipeline takes it.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionInput {
    /// Where it came from (a file name), for messages.
    pub source: String,
    /// Positions along the circumference, m (increasing or decreasing).
    pub positions: Vec<f64>,
    /// Radial deviations, m.
    pub deviations: Vec<f64>,
    /// Lateral position of the section, m; `None` places it by the spacing.
    pub lateral: Option<f64>,
    /// Force the tracing direction (true: reversed against the reference section).
    pub reversed: Option<bool>,
    /// Override the flat window (start, end) in this section's own positions, m.
    pub window: Option<(f64, f64)>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReconstructOptions {
    /// Lateral spacing of sections without a given lateral position, m. Not in the files: the user's.
    pub spacing: f64,
    pub detect: DetectOptions,
    pub end: EndCondition,
    /// Knots used to evaluate the surface.
    pub knots: KnotRule,
    /// Depth-map grid: points along x, along y.
    pub grid: (usize, usize),
    /// Step of the common grid the sections are resampled to, m.
    pub resample_step: f64,
    /// Wheel radius, m: the circumference of a partial record for telling reversed traces apart (a
    /// full-revolution record measures its own), and the model fit.
    pub wheel_radius: f64,
}

impl Default for ReconstructOptions {
    fn default() -> Self {
        Self {
            spacing: 4e-3,
            detect: DetectOptions::default(),
            end: EndCondition::CubicEnds,
            knots: KnotRule::Interpolation,
            grid: (500, 100),
            resample_step: 1e-3,
            wheel_radius: 0.46,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ReconstructError {
    #[error("need at least {needed} sections for a cubic surface, got {got}")]
    TooFewSections { needed: usize, got: usize },
    #[error("{source_name}: {reason}")]
    Section { source_name: String, reason: String },
    #[error("no section shows a flat (deepest departure below the detection threshold)")]
    NoFlat,
    #[error("spacing {0} mm is not a positive length")]
    Spacing(f64),
    #[error("resample step {0} mm is not a positive length")]
    ResampleStep(f64),
    #[error("wheel radius {0} mm is not a positive length")]
    WheelRadius(f64),
    #[error(
        "the common grid would need {steps:.0} samples over {span_mm:.1} mm at {step_mm} mm steps (at most \
         {MAX_RESAMPLE}): a flat window is far longer than a flat can be"
    )]
    ResampleCount { steps: f64, span_mm: f64, step_mm: f64 },
    #[error("depth-map grid {0} × {1} is outside 2 … 4096 points per side")]
    Grid(usize, usize),
    #[error("surface interpolation failed: {0}")]
    Spline(#[from] SplineError),
}

/// What became of one section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SectionResult {
    pub source: String,
    /// Lateral position used, m (centred on the middle of the sections).
    pub lateral: f64,
    /// Traced against the reference direction.
    pub reversed: bool,
    /// The flat window in the section's own positions, if it shows one.
    pub window: Option<FlatWindow>,
    pub noise: f64,
    pub spikes: usize,
    pub warnings: Vec<String>,
}

/// The reconstructed flat.
#[derive(Debug, Clone)]
pub struct Reconstruction {
    pub sections: Vec<SectionResult>,
    /// The surface through the resampled data: points (x, y, depth), m.
    pub surface: Surface,
    /// The analyses, in the order of `sections`.
    pub analyses: Vec<Analysis>,
    /// Depth-map grid coordinates, m, and depths, m, row-major (`ys.len()` rows of `xs.len()`).
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    pub depth_map: Vec<f64>,
    /// Deepest point of the depth map, m.
    pub max_depth: f64,
    /// Longest flat window over the sections, m.
    pub length: f64,
    /// Width of the flat, m: 2b of a parabola d(1 − (y − y0)²/b²) through the sections' depths (three or
    /// more sections with a flat), else the span of those sections plus one spacing.
    pub width: f64,
    /// Removed volume ∫∫ depth, m³.
    pub volume: f64,
    /// Largest depth miss of the evaluated surface at the data points' (x, y), m.
    pub residual_max: f64,
    /// The same with Hartley–Judd knots (the paper's evaluation), m.
    pub residual_max_hartley_judd: f64,
    pub warnings: Vec<String>,
    wheel_radius: f64,
}

/// The minimum number of sections for a cubic surface.
pub const MIN_SECTIONS: usize = 4;
/// The fewest points a section may have (the parsers refuse fewer).
pub use super::format::MIN_POINTS;
/// Most samples of the common grid along x: 20 m at 1 mm, far beyond any flat.
pub const MAX_RESAMPLE: usize = 20_000;
/// A record whose span is within this fraction of the nominal circumference is a full revolution.
pub const FULL_REVOLUTION_TOLERANCE: f64 = 0.15;

/// A section with its analysis and the notes for the user, as [`analyse_section`] makes them.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysedSection {
    pub input: SectionInput,
    pub analysis: Analysis,
    pub notes: Vec<String>,
}

/// Analyses every section on its own ([`analyse_section`]).
pub fn analyse_sections(
    inputs: &[SectionInput],
    options: &DetectOptions,
) -> Result<Vec<AnalysedSection>, ReconstructError> {
    inputs
        .iter()
        .map(|input| {
            let (analysis, notes) = analyse_section(input, options)?;
            Ok(AnalysedSection {
                input: input.clone(),
                analysis,
                notes,
            })
        })
        .collect()
}

/// The surface from measured sections: each analysed, then [`reconstruct_analysed`].
pub fn reconstruct(inputs: &[SectionInput], options: &ReconstructOptions) -> Result<Reconstruction, ReconstructError> {
    check_options(options, inputs.len())?;
    reconstruct_analysed(analyse_sections(inputs, &options.detect)?, options)
}

/// The surface from sections the caller has already analysed with `options.detect` (the explorer keeps its
/// sections' analyses): lateral places, directions, the common grid, the surface, its depth map and results.
pub fn reconstruct_analysed(
    sections: Vec<AnalysedSection>,
    options: &ReconstructOptions,
) -> Result<Reconstruction, ReconstructError> {
    check_options(options, sections.len())?;
    let mut warnings = Vec::new();
    let (mut inputs, mut analyses, mut notes) = (Vec::new(), Vec::new(), Vec::new());
    for s in sections {
        inputs.push(s.input);
        analyses.push(s.analysis);
        notes.push(s.notes);
    }
    let lateral = lateral_positions(&inputs, options.spacing, &mut warnings)?;
    let alignment = align(&inputs, &analyses, options.wheel_radius, &mut notes)?;
    let (half, grid) = resample(&analyses, &lateral, &alignment, options.resample_step, &mut notes)?;
    let (surface, residual_max, residual_max_hartley_judd) = fit_surface(&grid, options)?;
    let (xs, ys, depth_map) = depth_map(&surface, &grid, half, options.grid);

    let max_depth = depth_map.iter().cloned().fold(0.0, f64::max);
    let length = analyses
        .iter()
        .filter_map(|a| a.window.map(|w| w.length()))
        .fold(0.0, f64::max);
    let with_flat: Vec<(f64, f64)> = (0..analyses.len())
        .filter_map(|j| analyses[j].window.map(|w| (lateral[j], w.depth)))
        .collect();
    let width = lateral_width(&with_flat, options.spacing);
    let (dx, dy) = (xs[1] - xs[0], ys[1] - ys[0]);
    let volume = trapezoid(&depth_map, xs.len(), ys.len()) * dx * dy;
    if with_flat.len() < analyses.len() {
        warnings.push(format!(
            "{} of {} sections show no flat",
            analyses.len() - with_flat.len(),
            analyses.len()
        ));
    }
    let sections = (0..analyses.len())
        .map(|j| SectionResult {
            source: inputs[j].source.clone(),
            lateral: lateral[j],
            reversed: alignment.reversed[j],
            window: analyses[j].window,
            noise: analyses[j].noise,
            spikes: analyses[j].spikes,
            warnings: std::mem::take(&mut notes[j]),
        })
        .collect();
    Ok(Reconstruction {
        sections,
        surface,
        analyses,
        xs,
        ys,
        depth_map,
        max_depth,
        length,
        width,
        volume,
        residual_max,
        residual_max_hartley_judd,
        warnings,
        wheel_radius: options.wheel_radius,
    })
}

fn check_options(options: &ReconstructOptions, sections: usize) -> Result<(), ReconstructError> {
    if !(options.spacing.is_finite() && options.spacing > 0.0) {
        return Err(ReconstructError::Spacing(m_to_mm(options.spacing)));
    }
    if !(options.resample_step.is_finite() && options.resample_step > 0.0) {
        return Err(ReconstructError::ResampleStep(m_to_mm(options.resample_step)));
    }
    if !(options.wheel_radius.is_finite() && options.wheel_radius > 0.0) {
        return Err(ReconstructError::WheelRadius(m_to_mm(options.wheel_radius)));
    }
    let (gx, gy) = options.grid;
    if !(2..=4096).contains(&gx) || !(2..=4096).contains(&gy) {
        return Err(ReconstructError::Grid(gx, gy));
    }
    if sections < MIN_SECTIONS {
        return Err(ReconstructError::TooFewSections {
            needed: MIN_SECTIONS,
            got: sections,
        });
    }
    Ok(())
}

/// One section on its own: positions made increasing, then cleaned and measured. Returns the analysis
/// and notes for the user. A window override must span at least two samples.
pub fn analyse_section(
    input: &SectionInput,
    options: &DetectOptions,
) -> Result<(Analysis, Vec<String>), ReconstructError> {
    let fail = |reason: String| ReconstructError::Section {
        source_name: input.source.clone(),
        reason,
    };
    let (mut p, mut d) = (input.positions.clone(), input.deviations.clone());
    if p.len() < MIN_POINTS || p.len() != d.len() {
        return Err(fail(format!(
            "{} positions and {} deviations; at least {MIN_POINTS} points needed",
            p.len(),
            d.len()
        )));
    }
    let mut notes = Vec::new();
    if p[0] > p[p.len() - 1] {
        p.reverse();
        d.reverse();
        notes.push("positions decrease in the file; read in increasing order".to_string());
    }
    if let Some(bad) = p.iter().chain(&d).find(|v| !v.is_finite()) {
        return Err(fail(format!(
            "holds the value {bad}; positions and deviations must be finite"
        )));
    }
    if let Some(k) = p.windows(2).position(|w| w[1] <= w[0]) {
        return Err(fail(format!(
            "position {:.3} mm at point {} does not follow {:.3} mm; positions must be strictly monotonic",
            m_to_mm(p[k + 1]),
            k + 2,
            m_to_mm(p[k])
        )));
    }
    if let Some((start, end)) = input.window {
        let (first, last) = (p[0], p[p.len() - 1]);
        let step = (last - first) / (p.len() - 1) as f64;
        if (end - start).is_nan() || end - start < 2.0 * step {
            return Err(fail(format!(
                "the window set by hand, {:.1} … {:.1} mm, is shorter than two samples",
                m_to_mm(start),
                m_to_mm(end)
            )));
        }
        // Outside the record there is nothing to measure: the window would read as a flat of no depth.
        if start < first - 0.5 * step || end > last + 0.5 * step {
            return Err(fail(format!(
                "the window set by hand, {:.1} … {:.1} mm, is not inside the record ({:.1} … {:.1} mm)",
                m_to_mm(start),
                m_to_mm(end),
                m_to_mm(first),
                m_to_mm(last)
            )));
        }
    }
    let analysis = detect::analyse(&p, &d, options, input.window);
    notes.extend(analysis.refused.clone());
    Ok((analysis, notes))
}

impl Reconstruction {
    /// Depth at grid node (i, j), m.
    pub fn depth_at_node(&self, i: usize, j: usize) -> f64 {
        self.depth_map[j * self.xs.len() + i]
    }
}

/// The reconstructed flat as a geometry: bilinear interpolation of the depth map, zero outside it.
impl FlatGeometry for Reconstruction {
    fn deviation(&self, x: f64, y: f64) -> f64 {
        let (nx, ny) = (self.xs.len(), self.ys.len());
        let (x0, x1, y0, y1) = (self.xs[0], self.xs[nx - 1], self.ys[0], self.ys[ny - 1]);
        if !(x >= x0 && x <= x1 && y >= y0 && y <= y1) {
            return 0.0;
        }
        let fx = (x - x0) / (x1 - x0) * (nx - 1) as f64;
        let fy = if ny > 1 && y1 > y0 {
            (y - y0) / (y1 - y0) * (ny - 1) as f64
        } else {
            0.0
        };
        let (i, j) = ((fx as usize).min(nx - 2), (fy as usize).min(ny.saturating_sub(2)));
        let (tx, ty) = (fx - i as f64, fy - j as f64);
        let at = |i: usize, j: usize| self.depth_map[j * nx + i];
        let lower = at(i, j) * (1.0 - tx) + at(i + 1, j) * tx;
        let upper = at(i, j + 1) * (1.0 - tx) + at(i + 1, j + 1) * tx;
        lower * (1.0 - ty) + upper * ty
    }
    fn half_length(&self) -> f64 {
        0.5 * (self.xs[self.xs.len() - 1] - self.xs[0])
    }
    fn half_width(&self) -> f64 {
        let (y0, y1) = (self.ys[0], self.ys[self.ys.len() - 1]);
        y0.abs().max(y1.abs())
    }
    fn wheel_radius(&self) -> f64 {
        self.wheel_radius
    }
}
