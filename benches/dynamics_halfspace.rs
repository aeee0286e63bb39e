//! Speed of the half-space input of the dynamics (targets: a whole run at 120 km/h ≤ 2 s with its table,
//! ≤ 1.3 × the Hertz run once the table exists; a 20-point P1–speed curve ≤ 3 s on 2 cores): the default
//! preset (CRH3C on slab track) with the new 0.6 mm flat. A "cold" run gets a flat 1 nm deeper than the
//! last one, so its table is built again; a "warm" one finds the table of its flat in the cache. The
//! set-up prints the table's work (solves and solver iterations).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rayon::prelude::*;
use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;
use wheelflat::dynamics::{Control, FlatInput, FlatSource, InputMode, Simulation, simulate};
use wheelflat::geometry::{FlatParams, FlatSurface};
use wheelflat::io::preset::default_dynamics;

fn new_flat(depth: f64) -> FlatInput {
    let params = FlatParams {
        depth,
        beta: 1.0,
        gamma: 0.0,
        ..FlatParams::default()
    };
    FlatInput {
        source: FlatSource::Geometry(Arc::new(FlatSurface::new(&params).unwrap())),
        mode: InputMode::HalfSpace,
        lateral_offset: 0.0,
    }
}

fn p1(sim: &Simulation, flat: &FlatInput, kmh: f64) -> f64 {
    simulate(sim, flat, kmh / 3.6, &Control::default()).unwrap().summary.p1
}

fn benches(c: &mut Criterion) {
    let sim = default_dynamics().simulation();
    let mut depth = 0.6e-3;
    let mut next_flat = move || {
        depth += 1e-9;
        new_flat(depth)
    };
    let warm = new_flat(0.6e-3);
    let first = std::time::Instant::now();
    let p = p1(&sim, &warm, 120.0);
    eprintln!(
        "half-space, new 0.6 mm flat, 120 km/h: P1 {:.2} kN, first run with its table {:.2} s",
        p * 1e-3,
        first.elapsed().as_secs_f64()
    );
    let mut group = c.benchmark_group("halfspace_run");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    group.bench_function("cold_120kmh", |b| b.iter(|| black_box(p1(&sim, &next_flat(), 120.0))));
    group.bench_function("warm_120kmh", |b| b.iter(|| black_box(p1(&sim, &warm, 120.0))));
    for mode in [InputMode::RadiusDeviation, InputMode::Trajectory] {
        let flat = FlatInput { mode, ..warm.clone() };
        group.bench_function(BenchmarkId::new("hertz_120kmh", mode.name()), |b| {
            b.iter(|| black_box(p1(&sim, &flat, 120.0)))
        });
    }
    group.finish();

    // 20 speeds 20 … 400 km/h on 2 threads, a new flat each time (its one table is built by the first
    // point that needs it; the others wait for it).
    let speeds: Vec<f64> = (0..20).map(|i| 20.0 + 20.0 * i as f64).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let mut group = c.benchmark_group("halfspace_curve");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(30));
    group.bench_function("20_points_cold_2_threads", |b| {
        b.iter(|| {
            let flat = next_flat();
            pool.install(|| speeds.par_iter().map(|&v| p1(&sim, &flat, v)).sum::<f64>())
        })
    });
    group.finish();
}

criterion_group!(halfspace_dynamics, benches);
criterion_main!(halfspace_dynamics);
