//! Speed of a parameter study: the paper's speed × γ map at one depth (41 speeds × 21 γ across the
//! feasible band, the default CRH3C on slab track, default time step) on all cores; target < 60 s.
//! Also one point of it (200 km/h, mid-band γ), so that the map's cost can be read as points × cost.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use wheelflat::dynamics::{Control, RunSpec, Simulation, Speed};
use wheelflat::geometry::FlatParams;
use wheelflat::studies::builtin::axes;
use wheelflat::studies::{Axis, Grid, Progress, Study, StudyBase, run_points};

fn map_study() -> Study {
    let grid = Grid::new(
        axes("speed-gamma")
            .unwrap()
            .iter()
            .map(|s| Axis::parse(s).unwrap())
            .collect(),
    )
    .unwrap();
    Study {
        base: StudyBase {
            spec: RunSpec::new(
                Simulation::default(),
                // The shipped default flat: the edge-worn 0.6 mm flat, β = 2.
                FlatParams {
                    beta: 2.0,
                    gamma: 0.8,
                    ..FlatParams::default()
                },
                Speed::from_kmh(120.0),
            ),
            presets: Vec::new(),
            preset_name: "default".into(),
            impact_sweep: None,
        },
        grid,
    }
}

fn study_benches(c: &mut Criterion) {
    let study = map_study();
    let mut group = c.benchmark_group("studies");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    // Index of 200 km/h (the 20th speed) at γ in the middle of the band.
    let point = 19 * 21 + 10;
    group.bench_function("map_point_200kmh", |b| {
        b.iter(|| black_box(study.compute(point, &Control::default())))
    });
    let all: Vec<usize> = (0..study.grid.len()).collect();
    group.measurement_time(Duration::from_secs(300));
    group.bench_function("speed_gamma_map_41x21", |b| {
        b.iter(|| {
            let mut n = 0;
            run_points(&study, &all, None, &Control::default(), &Progress::default(), |_| {
                n += 1;
                Ok(())
            })
            .unwrap();
            black_box(n)
        })
    });
    group.finish();
}

criterion_group!(benches, study_benches);
criterion_main!(benches);
