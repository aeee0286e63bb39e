//! Runs the points of a study in parallel (rayon, on all cores or a local pool of a given size), hands
//! each finished point to a sink on the calling thread as it arrives, reports progress and stops on a
//! cancel. Each point is an independent run, so the results do not depend on the thread count or the
//! order in which points finish.

use super::StudyError;
use super::grid::{Grid, Value, Variable};
use super::point::{PointInputs, StudyBase};
use crate::dynamics::{Control, DynamicsError, RunOutput, RunSummary, simulate};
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
    /// The run's figures, or why the point could not be run.
    pub outcome: Result<RunSummary, String>,
}

impl Study {
    /// Runs point `index`; None when the run was cancelled.
    pub fn compute(&self, index: usize, control: &Control) -> Option<PointResult> {
        let point = self.grid.point(index);
        let assignments: Vec<_> = self
            .grid
            .axes
            .iter()
            .map(|a| a.variable)
            .zip(point.values.iter())
            .collect();
        let (inputs, outcome) = evaluate(&self.base, &assignments, control)?;
        Some(PointResult {
            index,
            key: point.key(&self.grid.axes),
            inputs,
            outcome,
        })
    }
}

/// The run of one point of `base`: its inputs and its figures (or why it could not be run); None
/// when the run was cancelled.
pub fn evaluate(
    base: &StudyBase,
    assignments: &[(Variable, &Value)],
    control: &Control,
) -> Option<(PointInputs, Result<RunSummary, String>)> {
    let (inputs, outcome) = run_point(base, assignments, control)?;
    Some((inputs, outcome.map(|output| output.summary)))
}

/// [`evaluate`] with the run's whole output, histories included.
pub fn run_point(
    base: &StudyBase,
    assignments: &[(Variable, &Value)],
    control: &Control,
) -> Option<(PointInputs, Result<RunOutput, String>)> {
    let (inputs, run) = base.point(assignments);
    let outcome = match run {
        Err(e) => Err(e),
        Ok(run) => match simulate(&run.sim, &run.flat, run.speed, control) {
            Ok(output) => Ok(output),
            Err(DynamicsError::Cancelled) => return None,
            Err(e) => Err(e.to_string()),
        },
    };
    Some((inputs, outcome))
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
