//! Placing the sections against each other: lateral positions, tracing directions and flat centres, and the
//! common grid along the circumference that every section is resampled to.

use super::{Analysis, FULL_REVOLUTION_TOLERANCE, MAX_RESAMPLE, ReconstructError, SectionInput};
use crate::units::m_to_mm;

/// Rows of (x, y, depth), one per section in lateral order, all on the same x samples.
pub(super) type Grid = Vec<Vec<[f64; 3]>>;

/// Lateral positions, centred on the middle of the sections: as given, else by the spacing.
pub(super) fn lateral_positions(
    inputs: &[SectionInput],
    spacing: f64,
    warnings: &mut Vec<String>,
) -> Result<Vec<f64>, ReconstructError> {
    let given = inputs.iter().filter(|s| s.lateral.is_some()).count();
    if given > 0 && given < inputs.len() {
        warnings.push(format!(
            "{given} of {} sections state their lateral position; the others are placed by the spacing from 0",
            inputs.len()
        ));
    }
    let mut lateral: Vec<f64> = inputs
        .iter()
        .enumerate()
        .map(|(j, s)| s.lateral.unwrap_or(j as f64 * spacing))
        .collect();
    for a in 0..lateral.len() {
        for b in a + 1..lateral.len() {
            if (lateral[a] - lateral[b]).abs() < 1e-9 {
                return Err(ReconstructError::Section {
                    source_name: format!("{} and {}", inputs[a].source, inputs[b].source),
                    reason: "the two sections share one lateral position; give distinct positions or a spacing".into(),
                });
            }
        }
    }
    let (lo, hi) = lateral
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
    let middle = 0.5 * (lo + hi);
    lateral.iter_mut().for_each(|y| *y -= middle);
    Ok(lateral)
}

/// How each section lies against the reference (the deepest): its direction and flat centre.
pub(super) struct Alignment {
    pub(super) reversed: Vec<bool>,
    centres: Vec<Option<f64>>,
    reference_centre: f64,
}

/// Direction of each section against the deepest one (the reference): a trace in the other direction finds
/// the flat near circumference − (reference position). A full-revolution record measures the circumference
/// itself; a partial one takes the full records' median, or without any the wheel radius's.
pub(super) fn align(
    inputs: &[SectionInput],
    analyses: &[Analysis],
    wheel_radius: f64,
    notes: &mut [Vec<String>],
) -> Result<Alignment, ReconstructError> {
    let reference = (0..analyses.len())
        .filter(|&j| analyses[j].window.is_some())
        .max_by(|&a, &b| depth_of(&analyses[a]).total_cmp(&depth_of(&analyses[b])))
        .ok_or(ReconstructError::NoFlat)?;
    let reference_centre = analyses[reference].window.map(|w| w.centre).unwrap_or_default();
    let ref_reversed = inputs[reference].reversed.unwrap_or(false);
    let ref_length = analyses[reference].window.map_or(0.0, |w| w.length());
    let nominal = 2.0 * std::f64::consts::PI * wheel_radius;
    let measured: Vec<Option<f64>> = analyses
        .iter()
        .map(|a| full_revolution(&a.positions, nominal))
        .collect();
    let mut full: Vec<f64> = measured.iter().flatten().copied().collect();
    let wheel_circumference = if full.is_empty() {
        nominal
    } else {
        full.sort_by(f64::total_cmp);
        full[full.len() / 2]
    };
    let centres: Vec<Option<f64>> = analyses.iter().map(|a| a.window.map(|w| w.centre)).collect();
    let mut reversed = vec![ref_reversed; analyses.len()];
    for j in 0..analyses.len() {
        match (inputs[j].reversed, centres[j]) {
            (Some(r), _) => reversed[j] = r,
            (None, Some(c)) => {
                let circumference = measured[j].unwrap_or(wheel_circumference);
                let same = circular(c - reference_centre, circumference);
                let mirrored = circular(c - (circumference - reference_centre), circumference);
                if j != reference && (same - mirrored).abs() < ref_length {
                    notes[j]
                        .push("direction ambiguous (flat near the record's start or middle); set it by hand".into());
                }
                reversed[j] = ref_reversed ^ (j != reference && mirrored < same);
            }
            (None, None) => {}
        }
        if centres[j].is_none() {
            notes[j].push("no flat detected; depth taken as zero".into());
        }
    }
    Ok(Alignment {
        reversed,
        centres,
        reference_centre,
    })
}

/// A common x grid over the widest window, and each section's depth on it (zero outside its window), in
/// lateral order: the half span of the grid and its rows of (x, y, depth).
pub(super) fn resample(
    analyses: &[Analysis],
    lateral: &[f64],
    alignment: &Alignment,
    step: f64,
    notes: &mut [Vec<String>],
) -> Result<(f64, Grid), ReconstructError> {
    let half = 1.25
        * analyses
            .iter()
            .filter_map(|a| {
                a.window
                    .map(|w| (w.start - w.centre).abs().max((w.end - w.centre).abs()))
            })
            .fold(0.0f64, f64::max);
    let steps = (2.0 * half / step).ceil();
    if steps.is_nan() || steps > MAX_RESAMPLE as f64 {
        return Err(ReconstructError::ResampleCount {
            steps,
            span_mm: m_to_mm(2.0 * half),
            step_mm: m_to_mm(step),
        });
    }
    let steps = (steps as usize).max(8);
    let xs_data: Vec<f64> = (0..=steps)
        .map(|i| -half + 2.0 * half * i as f64 / steps as f64)
        .collect();
    let mut order: Vec<usize> = (0..analyses.len()).collect();
    order.sort_by(|&a, &b| lateral[a].total_cmp(&lateral[b]));
    let mut grid = Vec::with_capacity(order.len());
    for &j in &order {
        let a = &analyses[j];
        let centre = alignment.centres[j].unwrap_or(alignment.reference_centre);
        let direction = if alignment.reversed[j] { -1.0 } else { 1.0 };
        let row: Vec<[f64; 3]> = xs_data
            .iter()
            .map(|&x| {
                let p = centre + direction * x;
                let depth = match a.window {
                    Some(w) if p >= w.start && p <= w.end => sample(&a.positions, &a.depth, p).unwrap_or(0.0),
                    _ => 0.0,
                };
                [x, lateral[j], depth]
            })
            .collect();
        if a.window.is_some() && (centre - half < a.positions[0] || centre + half > a.positions[a.positions.len() - 1])
        {
            notes[j].push("the record does not cover the whole flat region; missing part taken as zero depth".into());
        }
        grid.push(row);
    }
    Ok((half, grid))
}

fn depth_of(a: &Analysis) -> f64 {
    a.window.map_or(0.0, |w| w.depth)
}

/// The circumference a full-revolution record measures: its span plus one step, when that is within
/// [`FULL_REVOLUTION_TOLERANCE`] of `nominal`.
fn full_revolution(positions: &[f64], nominal: f64) -> Option<f64> {
    let n = positions.len();
    if n < 2 {
        return None;
    }
    let span = (positions[n - 1] - positions[0]) * n as f64 / (n - 1) as f64;
    ((span - nominal).abs() <= FULL_REVOLUTION_TOLERANCE * nominal).then_some(span)
}

/// Distance on a circle of circumference `c`.
fn circular(d: f64, c: f64) -> f64 {
    let r = d.rem_euclid(c);
    r.min(c - r)
}

/// Linear interpolation of `values` at `x` over increasing `positions`.
fn sample(positions: &[f64], values: &[f64], x: f64) -> Option<f64> {
    let k = positions.partition_point(|&p| p < x);
    if k == 0 || k >= positions.len() {
        return (positions.first() == Some(&x)).then(|| values[0]);
    }
    let (x0, x1) = (positions[k - 1], positions[k]);
    Some(values[k - 1] + (values[k] - values[k - 1]) * (x - x0) / (x1 - x0))
}
