//! Speed of the quasi-static roll on the elastic half-space: `roll` over 25 positions across the default
//! edge-worn 0.6 mm flat (presets/edge-worn-0.6mm.json) at 0.4 mm elements under the default preset's
//! static wheel load (target < 0.5 s), for the roll's default profiles LMB10 on CHN60 and for S1002 on
//! 60E1. The set-up prints the work: the elements of the potential area and the solver's iterations.
//!
//! Also one solve of the S1002/60E1 patch at 100 kN (CONTACT's case: back-to-back 1360 mm, rail
//! inclined 1:40) at 0.4 mm elements, single-threaded (targets < 10 ms cold, < 2 ms warm-started from
//! the neighbouring position): unflatted and cold, and 0.4 mm further on over the edge-worn flat's
//! leading edge, cold and warm from the position before.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::sync::Arc;
use wheelflat::contact::halfspace::Control;
use wheelflat::contact::rolling::{FlatDeviation, RollingContact, RollingOptions, roll};
use wheelflat::contact::{Profile, Standard, Track, TrackOptions, Wheelset, WheelsetOptions};
use wheelflat::geometry::{FlatParams, FlatSurface};
use wheelflat::io::preset;

fn pair(wheel: Standard, rail: Standard) -> (Wheelset, Track) {
    (
        Wheelset::new(Profile::standard(wheel), WheelsetOptions::default()).unwrap(),
        Track::new(Profile::standard(rail), TrackOptions::default()).unwrap(),
    )
}

fn single_solve_benches(c: &mut Criterion) {
    let ws = Wheelset::new(
        Profile::standard(Standard::S1002),
        WheelsetOptions {
            back_to_back: 1.360,
            radius: 0.46,
        },
    )
    .unwrap();
    let track = Track::new(
        Profile::standard(Standard::Uic60E1),
        TrackOptions {
            cant: 1.0 / 40.0,
            ..TrackOptions::default()
        },
    )
    .unwrap();
    let options = RollingOptions::default();
    let load = Control::Load(100e3);
    let mut unflatted = RollingContact::new(&ws, &track, FlatDeviation::none(), &[0.0], 100e3, &options).unwrap();
    let s = unflatted.solve_at(0.0, load, None).unwrap().solution;
    let grid = *unflatted.grid();
    eprintln!(
        "S1002/60E1 unflatted, 100 kN: {} × {} = {} elements, FFT {:?}, {} iterations, approach {:.4} mm",
        grid.nx,
        grid.ny,
        grid.len(),
        unflatted.fft_size(),
        s.iterations,
        s.approach * 1e3
    );
    c.bench_function("rolling/solve_unflatted_s1002_60e1_cold", |b| {
        b.iter(|| unflatted.solve_at(black_box(0.0), load, None).unwrap())
    });
    let preset = preset::default_dynamics();
    let surface = Arc::new(FlatSurface::new(&preset.params()).unwrap());
    let flat = FlatDeviation::from_geometry(surface);
    // On the leading edge: the flat reaches the patch's front and the two positions differ.
    let x = -flat.half_length - 2e-3;
    let (here, next) = (x, x + 0.4e-3);
    let mut over = RollingContact::new(&ws, &track, flat, &[here, next], 100e3, &options).unwrap();
    let before = over.solve_at(here, load, None).unwrap().solution;
    let cold = over.solve_at(next, load, None).unwrap().solution;
    let warm = over.solve_at(next, load, Some(&before.pressure)).unwrap().solution;
    eprintln!(
        "S1002/60E1 over the edge-worn flat's edge: {} elements, iterations cold {}, warm {}",
        over.grid().len(),
        cold.iterations,
        warm.iterations
    );
    c.bench_function("rolling/solve_flat_edge_s1002_60e1_cold", |b| {
        b.iter(|| over.solve_at(black_box(next), load, None).unwrap())
    });
    c.bench_function("rolling/solve_flat_edge_s1002_60e1_warm", |b| {
        b.iter(|| over.solve_at(black_box(next), load, Some(&before.pressure)).unwrap())
    });
}

fn roll_benches(c: &mut Criterion) {
    let preset = preset::default_dynamics();
    let params: FlatParams = preset.params();
    let load = preset.simulation().vehicle.static_wheel_load();
    let surface = Arc::new(FlatSurface::new(&params).unwrap());
    let flat = || FlatDeviation::from_geometry(surface.clone());
    let half = flat().half_length + 5e-3;
    let positions: Vec<f64> = (0..25).map(|i| -half + 2.0 * half * i as f64 / 24.0).collect();
    let options = RollingOptions::default();
    for (wheel, rail) in [(Standard::Lmb10, Standard::Chn60), (Standard::S1002, Standard::Uic60E1)] {
        let (ws, track) = pair(wheel, rail);
        let rolled = roll(&ws, &track, flat(), &positions, load, &options).unwrap();
        let grid = rolled.contact.grid();
        let iterations: Vec<usize> = rolled.points.iter().map(|p| p.iterations).collect();
        eprintln!(
            "{} on {}: {} × {} = {} elements, iterations per position {:?} (total {})",
            wheel.name(),
            rail.name(),
            grid.nx,
            grid.ny,
            grid.len(),
            iterations,
            iterations.iter().sum::<usize>()
        );
        let name = format!("rolling/roll_25_edge_worn_{}_{}", wheel.name(), rail.name());
        c.bench_function(&name, |b| {
            b.iter(|| roll(black_box(&ws), &track, flat(), black_box(&positions), load, &options).unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = single_solve_benches, roll_benches
}
criterion_main!(benches);
