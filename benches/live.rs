//! Speed of the explorer's live impact force, headless (the GUI only reads these figures): one P1
//! point of the default preset at 200 km/h on one core (target < 30 ms), the 20-point P1–speed curve
//! of the flat on 2 cores (target < 300 ms), and the readout's first value after a parameter step
//! that supersedes a running computation (target < 50 ms). In the half-space input: the readout after
//! a parameter step, which builds the new flat's table (target < 3 s), and after a speed step, which finds
//! it in the cache (target < 100 ms).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use wheelflat::dynamics::{Control, InputMode, RunSpec, Speed};
use wheelflat::io::preset::default_dynamics;
use wheelflat::studies::Progress;
use wheelflat::studies::live::{LiveFigures, LiveInputs, LiveRunner, default_curve_kmh, readout};
use wheelflat::studies::run_points;

/// The default preset (CRH3C on slab track, the edge-worn 0.6 mm flat) at 200 km/h.
fn default_inputs() -> LiveInputs {
    let preset = default_dynamics();
    LiveInputs {
        spec: RunSpec::new(preset.simulation(), preset.params(), Speed::from_kmh(200.0)),
        curve_kmh: default_curve_kmh(),
    }
}

fn live_benches(c: &mut Criterion) {
    let inputs = default_inputs();
    let mut group = c.benchmark_group("live");
    group.sample_size(20);
    group.bench_function("p1_point_200kmh", |b| {
        b.iter(|| black_box(readout(&inputs, &Control::default()).unwrap().unwrap().summary.p1))
    });
    let study = inputs.curve_study().unwrap();
    let flat_curve: Vec<usize> = (0..inputs.curve_kmh.len()).collect();
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    // On one thread too: the curve's whole cost, which two cores at best halve.
    for threads in [1, 2] {
        group.bench_function(BenchmarkId::new("curve_20_points_threads", threads), |b| {
            b.iter(|| {
                let mut n = 0;
                let (control, progress) = (Control::default(), Progress::default());
                run_points(&study, &flat_curve, Some(threads), &control, &progress, |_| {
                    n += 1;
                    Ok(())
                })
                .unwrap();
                black_box(n)
            })
        });
    }
    // Alternating depths, each start cancelling the computation before it (busy with its curves).
    let mut runner = LiveRunner::new(None, || {});
    let mut step = 0usize;
    let mut after_step = |runner: &mut LiveRunner, done: &dyn Fn(&LiveFigures) -> bool| {
        step += 1;
        let mut next = inputs.clone();
        next.spec.params.depth = if step.is_multiple_of(2) { 0.6e-3 } else { 0.65e-3 };
        runner.start(next);
        while !runner.figures().is_some_and(|f| done(&f)) {
            std::thread::sleep(Duration::from_micros(200));
        }
    };
    group.sample_size(30);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("readout_after_step", |b| {
        b.iter(|| after_step(&mut runner, &|f| f.readout.is_some()))
    });
    // The flat's whole curve as the panel gets it: the readout (its 200 km/h point), then 19 points.
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    group.bench_function("flat_curve_after_step", |b| {
        b.iter(|| after_step(&mut runner, &|f| f.curves[0].len() == f.inputs.curve_kmh.len()))
    });
    group.finish();

    // The half-space input: each parameter step a depth not seen before (a new table), each speed step
    // the same flat at another speed (its table from the cache).
    let mut half_space = inputs.clone();
    half_space.spec.mode = InputMode::HalfSpace;
    let mut runner = LiveRunner::new(None, || {});
    let (mut steps, mut depth) = (0usize, half_space.spec.params.depth);
    let mut after = |runner: &mut LiveRunner, new_flat: bool| {
        steps += 1;
        let mut next = half_space.clone();
        if new_flat {
            depth += 1e-9;
        }
        next.spec.params.depth = depth;
        next.spec.speed = Speed::from_kmh(if steps.is_multiple_of(2) { 200.0 } else { 210.0 });
        runner.start(next);
        while runner.figures().is_none_or(|f| f.readout.is_none()) {
            std::thread::sleep(Duration::from_micros(200));
        }
    };
    let mut group = c.benchmark_group("live_halfspace");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    group.bench_function("readout_after_parameter_step", |b| b.iter(|| after(&mut runner, true)));
    group.bench_function("readout_after_speed_step", |b| b.iter(|| after(&mut runner, false)));
    group.finish();
}

criterion_group!(benches, live_benches);
criterion_main!(benches);
