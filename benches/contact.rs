//! Speed figures of the contact geometry: one wheelset contact search (target < 50 µs) and a full roll
//! over a flat with ≥ 100 steps (target < 20 ms), for LMB10 on CHN60 and S1002 on 60E1.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wheelflat::contact::jump::{JumpOptions, roll_over_flat};
use wheelflat::contact::{Profile, SearchOptions, Standard, Track, TrackOptions, Wheelset, WheelsetOptions, solve};
use wheelflat::geometry::{FlatParams, FlatSurface};

fn pair(wheel: Standard, rail: Standard) -> (Wheelset, Track) {
    (
        Wheelset::new(Profile::standard(wheel), WheelsetOptions::default()).unwrap(),
        Track::new(Profile::standard(rail), TrackOptions::default()).unwrap(),
    )
}

fn search_benches(c: &mut Criterion) {
    let options = SearchOptions::default();
    for (wheel, rail) in [(Standard::Lmb10, Standard::Chn60), (Standard::S1002, Standard::Uic60E1)] {
        let (ws, track) = pair(wheel, rail);
        for y_mm in [0.0, 3.0] {
            let name = format!("contact/search_{}_{}_y{y_mm}mm", wheel.name(), rail.name());
            c.bench_function(&name, |b| {
                b.iter(|| solve(black_box(&ws), black_box(&track), y_mm * 1e-3, &options).unwrap())
            });
        }
    }
}

fn jump_benches(c: &mut Criterion) {
    let (ws, track) = pair(Standard::Lmb10, Standard::Chn60);
    let flat = FlatSurface::new(&FlatParams {
        beta: 2.0,
        gamma: 1.0,
        ..FlatParams::default()
    })
    .unwrap();
    let options = JumpOptions {
        steps: 101,
        ..JumpOptions::default()
    };
    let mut group = c.benchmark_group("contact");
    group.sample_size(20);
    group.bench_function("jump_LMB10_CHN60_101_steps", |b| {
        b.iter(|| roll_over_flat(&ws, &track, black_box(&flat), &options, &SearchOptions::default()).unwrap())
    });
    group.finish();
}

criterion_group!(benches, search_benches, jump_benches);
criterion_main!(benches);
