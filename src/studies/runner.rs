//! Runs the points of a study in parallel (rayon, on all cores or a local pool of a given size), hands
//! each finished point to a sink on the calling thread as it arrives, reports progress and stops on a
//! cancel. Each point is an independent run, so the results do not depend on the thread count or the
//! order in which points finish.

use super::StudyError;
use super::grid::{Grid, Point, Value, Variable};
use super::point::{PointInputs, StudyBase};
use crate::dynamics::params::ImpactPosition;
use crate::dynamics::{Control, DynamicsError, FlatInput, RunOutput, RunSpec, RunSummary};
use rayon::prelude::*;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// A study: the base run and the grid over it.
#[derive(Clone)]
pub struct Study {
    pub base: StudyBase,
    pub grid: Grid,
}

/// One finished point.
#[derive(Debug, Clone)]
pub struct PointResult {
    pub index: usize,
    pub key: String,
    pub inputs: PointInputs,
    /// The run's figures, or why the point could not be run. For an impact sweep, the run of the
    /// position with the highest P1 (its position is `inputs.impact_at`).
    pub outcome: Result<RunSummary, String>,
    pub sweep: Option<ImpactSweep>,
}

/// P1 over the impact positions of a sweep across one support span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactSweep {
    pub positions: usize,
    /// The lowest P1 of the positions, N, and where it landed (fraction of the span after a support).
    pub p1_min: f64,
    pub at_min: f64,
    /// Where the highest P1 landed.
    pub at_max: f64,
}

impl Study {
    /// The axes' variables paired with the values of `point`.
    fn assignments<'p>(&self, point: &'p Point) -> Vec<(Variable, &'p Value)> {
        self.grid
            .axes
            .iter()
            .map(|a| a.variable)
            .zip(point.values.iter())
            .collect()
    }

    /// The key and the inputs of point `index`, as its run takes them (without running it). With an
    /// impact sweep the impact position is the sweep's result, not this.
    pub fn inputs(&self, index: usize) -> (String, PointInputs) {
        let point = self.grid.point(index);
        (point.key(&self.grid.axes), self.base.point(&self.assignments(&point)).0)
    }

    /// The run of point `index` (at its own impact position: without the sweep), or why it cannot run.
    pub fn spec(&self, index: usize) -> Result<RunSpec, String> {
        let point = self.grid.point(index);
        self.base.point(&self.assignments(&point)).1.map(|run| run.spec)
    }

    /// Refuses a grid value with which no point can be set up (an unknown model, a depth no flat
    /// has, a fraction outside 0 … 1, …), naming the axis and the value, before any point runs. A
    /// value is refused only when it fails with every value of the other axis: `depth-mm=0` is
    /// fine beside `model=none`.
    pub fn check_values(&self) -> Result<(), StudyError> {
        let axes = &self.grid.axes;
        for (a, axis) in axes.iter().enumerate() {
            let others: Vec<Option<&Value>> = if axes.len() == 2 {
                axes[1 - a].values.iter().map(Some).collect()
            } else {
                vec![None]
            };
            for value in &axis.values {
                let mut first = None;
                for other in &others {
                    let mut assignments = vec![(axis.variable, value)];
                    if let Some(w) = other {
                        assignments.push((axes[1 - a].variable, *w));
                        // In the grid's order: a preset axis replaces the simulation first either way.
                        if a == 1 {
                            assignments.swap(0, 1);
                        }
                    }
                    match self.base.point(&assignments).1 {
                        Ok(_) => {
                            first = None;
                            break;
                        }
                        Err(e) => {
                            first.get_or_insert(e);
                        }
                    }
                }
                if let Some(reason) = first {
                    let with = match axes.len() {
                        2 => format!(" with any {}", axes[1 - a].variable.name()),
                        _ => String::new(),
                    };
                    return Err(StudyError::Value {
                        axis: axis.variable.name(),
                        value: value.to_string(),
                        reason: format!("{reason}{with}"),
                    });
                }
            }
        }
        Ok(())
    }

    /// Runs point `index`; None when the run was cancelled.
    pub fn compute(&self, index: usize, control: &Control) -> Option<PointResult> {
        let point = self.grid.point(index);
        let assignments = self.assignments(&point);
        let (inputs, outcome, sweep) = evaluate(&self.base, &assignments, control)?;
        Some(PointResult {
            index,
            key: point.key(&self.grid.axes),
            inputs,
            outcome,
            sweep,
        })
    }
}

/// A point's inputs, figures (or why it could not be run) and impact sweep.
pub type Evaluated = (PointInputs, Result<RunSummary, String>, Option<ImpactSweep>);

/// The run of one point of `base`; None when the run was cancelled. With `base.impact_sweep` the point
/// runs at that many positions across a span, 0, 1/n, …, (n − 1)/n after a support, and reports the
/// one with the highest P1.
pub fn evaluate(base: &StudyBase, assignments: &[(Variable, &Value)], control: &Control) -> Option<Evaluated> {
    let (mut inputs, run) = base.point(assignments);
    let run = match run {
        Err(e) => return Some((inputs, Err(e), None)),
        Ok(run) => run,
    };
    let once = |spec: &RunSpec| run_once(spec, &run.flat, control).map(|r| r.map(|o| o.summary));
    let Some(n) = base.impact_sweep else {
        return Some((inputs, once(&run.spec)?, None));
    };
    let n = n.max(1);
    let mut best: Option<(f64, RunSummary)> = None;
    let mut lowest = (f64::INFINITY, 0.0);
    for k in 0..n {
        let fraction = k as f64 / n as f64;
        let mut spec = run.spec.clone();
        spec.sim.run.impact_at = ImpactPosition::Fraction { fraction };
        let summary = match once(&spec)? {
            Ok(s) => s,
            Err(e) => return Some((inputs, Err(format!("impact at {fraction} of the span: {e}")), None)),
        };
        if summary.p1 < lowest.0 {
            lowest = (summary.p1, fraction);
        }
        if best.as_ref().is_none_or(|(_, b)| summary.p1 > b.p1) {
            best = Some((fraction, summary));
        }
    }
    let (at_max, summary) = best.expect("a sweep has at least one position");
    inputs.impact_at = ImpactPosition::Fraction { fraction: at_max };
    let sweep = ImpactSweep {
        positions: n,
        p1_min: lowest.0,
        at_min: lowest.1,
        at_max,
    };
    Some((inputs, Ok(summary), Some(sweep)))
}

/// One run of a point of `base` at its own impact position (no sweep), with the whole output,
/// histories included; None when the run was cancelled.
pub fn run_point(
    base: &StudyBase,
    assignments: &[(Variable, &Value)],
    control: &Control,
) -> Option<(PointInputs, Result<RunOutput, String>)> {
    let (inputs, run) = base.point(assignments);
    let outcome = match run {
        Err(e) => Err(e),
        Ok(run) => run_once(&run.spec, &run.flat, control)?,
    };
    Some((inputs, outcome))
}

/// One engine run; None when it was cancelled.
fn run_once(spec: &RunSpec, flat: &FlatInput, control: &Control) -> Option<Result<RunOutput, String>> {
    match spec.simulate(flat, control) {
        Ok(output) => Some(Ok(output)),
        Err(DynamicsError::Cancelled) => None,
        Err(e) => Some(Err(e.to_string())),
    }
}

/// Done/total, rate and time left of a running study, readable from any thread.
#[derive(Debug)]
pub struct Progress {
    total: AtomicUsize,
    done: AtomicUsize,
    /// Points computed by this run (not taken from an earlier file), for the rate.
    computed: AtomicUsize,
    started: Mutex<Instant>,
}

impl Default for Progress {
    fn default() -> Self {
        Self {
            total: AtomicUsize::new(0),
            done: AtomicUsize::new(0),
            computed: AtomicUsize::new(0),
            started: Mutex::new(Instant::now()),
        }
    }
}

impl Progress {
    /// Starts counting: `done` of `total` points are already there.
    pub fn start(&self, done: usize, total: usize) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(done, Ordering::Relaxed);
        self.computed.store(0, Ordering::Relaxed);
        *self.started.lock().unwrap_or_else(|e| e.into_inner()) = Instant::now();
    }

    fn point_done(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
        self.computed.fetch_add(1, Ordering::Relaxed);
    }

    pub fn done(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    pub fn total(&self) -> usize {
        self.total.load(Ordering::Relaxed)
    }

    /// Points computed so far by this run.
    pub fn computed(&self) -> usize {
        self.computed.load(Ordering::Relaxed)
    }

    pub fn elapsed(&self) -> f64 {
        self.started
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .elapsed()
            .as_secs_f64()
    }

    /// Points per second of this run.
    pub fn rate(&self) -> f64 {
        let t = self.elapsed();
        if t > 0.0 { self.computed() as f64 / t } else { 0.0 }
    }

    /// Seconds left at the current rate; None before the first point.
    pub fn time_left(&self) -> Option<f64> {
        let rate = self.rate();
        (rate > 0.0).then(|| self.total().saturating_sub(self.done()) as f64 / rate)
    }

    /// `12/861 points, 3.1 /s, 4 min 33 s left`.
    pub fn describe(&self) -> String {
        let left = self.time_left().map_or("–".to_string(), |s| {
            if s >= 60.0 {
                format!("{} min {:02.0} s", (s / 60.0).floor(), s % 60.0)
            } else {
                format!("{s:.0} s")
            }
        });
        format!(
            "{}/{} points, {:.2} /s, {left} left",
            self.done(),
            self.total(),
            self.rate()
        )
    }
}

/// How a run of points ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunEnd {
    Complete,
    Cancelled,
}

/// Runs the points `indices` of `study` on `threads` threads (None: all cores), calling `sink` with
/// each finished point on the calling thread. A sink error cancels the rest and is returned.
pub fn run_points(
    study: &Study,
    indices: &[usize],
    threads: Option<usize>,
    control: &Control,
    progress: &Progress,
    mut sink: impl FnMut(&PointResult) -> std::io::Result<()>,
) -> Result<RunEnd, StudyError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .thread_name(|i| format!("wheelflat study {i}"))
        .build()
        .map_err(|e| StudyError::Threads(e.to_string()))?;
    let mut failure = None;
    std::thread::scope(|scope| {
        let (tx, rx) = std::sync::mpsc::channel();
        scope.spawn(move || {
            pool.install(|| {
                // One point per task: points differ in cost (speed sets the simulated time).
                indices.par_iter().with_max_len(1).for_each_with(tx, |tx, &index| {
                    if control.is_cancelled() {
                        return;
                    }
                    if let Some(result) = study.compute(index, control) {
                        let _ = tx.send(result);
                    }
                });
            });
        });
        for result in rx {
            progress.point_done();
            if failure.is_none()
                && let Err(e) = sink(&result)
            {
                failure = Some(e);
                control.cancel();
            }
        }
    });
    if let Some(e) = failure {
        return Err(StudyError::Output(e.to_string()));
    }
    Ok(if control.is_cancelled() {
        RunEnd::Cancelled
    } else {
        RunEnd::Complete
    })
}
