//! Speed of the quasi-static roll on the elastic half-space: `roll` over 25 positions across the default
//! edge-worn 0.6 mm flat (presets/edge-worn-0.6mm.json) at 0.4 mm elements under the default preset's
//! static wheel load (target < 0.5 s), for the roll's default profiles LMB10 on CHN60 and for S1002 on
//! 60E1. The set-up prints the work: the elements of the potential area and the solver's iterations.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::sync::Arc;
use wheelflat::contact::rolling::{FlatDeviation, RollingOptions, roll};
use wheelflat::contact::{Profile, Standard, Track, TrackOptions, Wheelset, WheelsetOptions};
use wheelflat::geometry::{FlatParams, FlatSurface};
use wheelflat::io::preset;

fn pair(wheel: Standard, rail: Standard) -> (Wheelset, Track) {
    (
        Wheelset::new(Profile::standard(wheel), WheelsetOptions::default()).unwrap(),
        Track::new(Profile::standard(rail), TrackOptions::default()).unwrap(),
    )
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
    targets = roll_benches
}
criterion_main!(benches);
