//! Speed of one elastic half-space solve on a wheel-on-rail patch at 0.4 mm elements (targets:
//! < 10 ms cold, < 2 ms warm-started from the neighbouring position), single-threaded.
//!
//! The gap is Hertz-like with the S1002/60E1 curvatures at the nominal rolling circle: rolling radius
//! 460 mm, a relative lateral curvature of 0.42 1/m (Hertz: 21.3 mm wide, 11.3 mm long at 100 kN,
//! close to CONTACT's 21.2 × 10.8 mm patch), on a potential area of 50 × 60 elements (20 × 24 mm).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wheelflat::contact::halfspace::{Control, Grid, SolveOptions, Solver, steel};

fn gap(grid: &Grid, shift: f64) -> Vec<f64> {
    grid.sample(|x, y| (x - shift).powi(2) / (2.0 * 0.46) + 0.42 * y * y)
}

fn halfspace_benches(c: &mut Criterion) {
    let d = 0.4e-3;
    let grid = Grid::new(-24.5 * d, -29.5 * d, d, d, 50, 60).unwrap();
    let mut solver = Solver::new(grid, &steel()).unwrap();
    let options = SolveOptions::default();
    let here = gap(&grid, 0.0);
    let next = gap(&grid, d);
    let load = Control::Load(100e3);
    let previous = solver.solve(&here, load, None, &options).unwrap();
    let cold = solver.solve(&next, load, None, &options).unwrap();
    let warm = solver.solve(&next, load, Some(&previous.pressure), &options).unwrap();
    let by_approach = solver
        .solve(&next, Control::Approach(cold.approach), None, &options)
        .unwrap();
    eprintln!(
        "half-space 50×60 at 0.4 mm, FFT {:?}: {:.1} × {:.1} mm, peak {:.0} MPa; iterations cold {}, warm {}, approach-controlled {}",
        solver.fft_size(),
        cold.patch_length * 1e3,
        cold.patch_width * 1e3,
        cold.max_pressure * 1e-6,
        cold.iterations,
        warm.iterations,
        by_approach.iterations
    );
    c.bench_function("halfspace/solve_cold_50x60", |b| {
        b.iter(|| solver.solve(black_box(&next), load, None, &options).unwrap())
    });
    c.bench_function("halfspace/solve_warm_50x60", |b| {
        b.iter(|| {
            solver
                .solve(black_box(&next), load, Some(&previous.pressure), &options)
                .unwrap()
        })
    });
    c.bench_function("halfspace/solve_approach_cold_50x60", |b| {
        b.iter(|| {
            solver
                .solve(black_box(&next), Control::Approach(cold.approach), None, &options)
                .unwrap()
        })
    });
    c.bench_function("halfspace/convolution_50x60", |b| {
        b.iter(|| solver.displacement(black_box(&cold.pressure)))
    });
}

criterion_group!(benches, halfspace_benches);
criterion_main!(benches);
