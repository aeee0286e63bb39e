//! Speed of the reconstruction: 10 sections × 2,890 points, read + detect + align + reconstruct +
//! evaluate on a 500 × 100 grid (target < 50 ms), and its stages; and the same on 10 real-style exports of
//! 2,900 points (4–7 µm noise, 10–90 spikes each, every µ encoding).

#[path = "../tests/support/real_exports.rs"]
#[allow(dead_code)]
mod real_exports;
#[path = "../tests/support/roughness.rs"]
#[allow(dead_code)]
mod roughness;

use criterion::{Criterion, criterion_group, criterion_main};
use real_exports::{flat_set, write_set};
use roughness::{MeasurementPlan, Noise, write_measurement};
use std::hint::black_box;
use wheelflat::geometry::{FlatParams, FlatSurface};
use wheelflat::reconstruction::format::{ColumnOptions, parse_auto};
use wheelflat::reconstruction::pipeline::{ReconstructOptions, SectionInput, analyse_section, reconstruct};

fn reconstruction_benches(c: &mut Criterion) {
    let flat = FlatSurface::new(&FlatParams {
        beta: 2.0,
        gamma: 0.8,
        ..FlatParams::default()
    })
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let paths = write_measurement(&flat, &MeasurementPlan::paper_like(), dir.path(), 1);
    let files: Vec<(String, Vec<u8>)> = paths
        .iter()
        .map(|p| (p.display().to_string(), std::fs::read(p).unwrap()))
        .collect();
    let options = ReconstructOptions {
        spacing: 4.5e-3,
        ..ReconstructOptions::default()
    };
    let parse = |files: &[(String, Vec<u8>)]| -> Vec<SectionInput> {
        files
            .iter()
            .flat_map(|(name, bytes)| parse_auto(bytes, name, &ColumnOptions::default()).unwrap())
            .map(|t| SectionInput {
                source: t.source,
                positions: t.positions,
                deviations: t.deviations,
                lateral: None,
                reversed: None,
                window: None,
            })
            .collect()
    };
    c.bench_function("reconstruction/parse_10_files", |b| b.iter(|| parse(black_box(&files))));
    let sections = parse(&files);
    c.bench_function("reconstruction/analyse_10_sections", |b| {
        b.iter(|| {
            sections
                .iter()
                .map(|s| analyse_section(black_box(s), &options.detect).unwrap().0.noise)
                .sum::<f64>()
        })
    });
    c.bench_function("reconstruction/detect_align_surface_grid_500x100", |b| {
        b.iter(|| reconstruct(black_box(&sections), &options).unwrap())
    });
    c.bench_function("reconstruction/whole_pipeline_from_bytes", |b| {
        b.iter(|| reconstruct(&parse(black_box(&files)), &options).unwrap())
    });

    let mut rng = Noise::new(11);
    let set = flat_set(0.363e-3, &[0, 8, 9], &mut rng);
    let real_dir = tempfile::tempdir().unwrap();
    let (real_paths, _) = write_set(&set, real_dir.path(), &mut rng);
    let real: Vec<(String, Vec<u8>)> = real_paths
        .iter()
        .map(|p| (p.display().to_string(), std::fs::read(p).unwrap()))
        .collect();
    c.bench_function("reconstruction/real_style_10x2900_from_bytes", |b| {
        b.iter(|| reconstruct(&parse(black_box(&real)), &options).unwrap())
    });
}

criterion_group!(benches, reconstruction_benches);
criterion_main!(benches);
