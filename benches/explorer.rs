//! Speed of the explorer: the CPU time of one UI update on the default preset (target < 5 ms), of a
//! parameter change reaching the 3D view's mesh (what a slider drag costs per frame), and of a slider
//! step through the real UI to the rendered 3D view.

use criterion::{Criterion, criterion_group, criterion_main};
use egui_kittest::Harness;
use std::hint::black_box;
use wheelflat::app::WheelflatApp;
use wheelflat::geometry::FlatParams;

fn explorer_benches(c: &mut Criterion) {
    let mut harness = Harness::builder()
        .with_size([1400.0, 900.0])
        .build_eframe(|cc| WheelflatApp::new(cc));
    quiet(&mut harness);
    harness.run();
    c.bench_function("explorer/ui_update_default_preset", |b| b.iter(|| harness.step()));

    // A β drag: each frame sets a new β, which rebuilds the surface and the preview mesh.
    let mut toggle = false;
    c.bench_function("explorer/beta_change_to_mesh", |b| {
        b.iter(|| {
            toggle = !toggle;
            let session = &mut harness.state_mut().session;
            let beta = if toggle { 2.0 } else { 2.05 };
            session.set_params(FlatParams {
                beta,
                gamma: 0.9,
                ..session.params
            });
            black_box(session.model.mesh_version)
        })
    });
    // A d drag also recomputes the domain boundaries for the plot.
    depth_drag(c, "explorer/depth_change_to_mesh_and_domain", &mut harness);
}

/// Each iteration moves d between 0.6 and 0.61 mm.
fn depth_drag(c: &mut Criterion, name: &str, harness: &mut Harness<'_, WheelflatApp>) {
    let mut toggle = false;
    c.bench_function(name, |b| {
        b.iter(|| {
            toggle = !toggle;
            let session = &mut harness.state_mut().session;
            let depth = if toggle { 0.6e-3 } else { 0.61e-3 };
            session.set_params(FlatParams {
                depth,
                ..session.params
            });
            black_box(session.model.mesh_version)
        })
    });
}

/// Domain boundaries dominate a d change; they cost most where the band is widest.
fn extreme_parameters(c: &mut Criterion) {
    let mut harness = Harness::builder()
        .with_size([1400.0, 900.0])
        .build_eframe(|cc| WheelflatApp::new(cc));
    quiet(&mut harness);
    let start = FlatParams {
        alpha: 3.0,
        wheel_radius: 1.0,
        beta: 3.0,
        gamma: 1.0,
        ..FlatParams::default()
    };
    // (β, γ) may be clamped into this flat's domain; α and Rw are taken as they are.
    harness.state_mut().session.set_params(start);
    let applied = harness.state().session.params;
    assert_eq!((applied.alpha, applied.wheel_radius), (3.0, 1.0));
    depth_drag(c, "explorer/depth_change_alpha3_rw1000", &mut harness);
}

/// A β slider step through the real UI up to the rendered 3D view, on whatever wgpu adapter there is
/// (Mesa's CPU rasteriser on a machine without a GPU: an upper bound for a real one). The idle frame
/// is the same frame without a change; the difference is what the step costs.
fn slider_to_rendered_view(c: &mut Criterion) {
    use egui_kittest::kittest::Queryable;
    let mut harness = Harness::builder()
        .with_size([1400.0, 900.0])
        .wgpu()
        .build_eframe(|cc| WheelflatApp::new(cc));
    quiet(&mut harness);
    harness.run();
    let _ = harness.render();
    c.bench_function("explorer/idle_frame_rendered_wgpu", |b| {
        b.iter(|| {
            harness.step();
            black_box(harness.render().map(|image| image.width()))
        })
    });
    let mut toggle = false;
    c.bench_function("explorer/beta_slider_to_rendered_3d_view_wgpu", |b| {
        b.iter(|| {
            toggle = !toggle;
            let beta = if toggle { 2.0 } else { 2.05 };
            harness
                .get_by_role_and_label(egui::accesskit::Role::Slider, "β  length coefficient")
                .set_value_accesskit(beta);
            harness.step();
            black_box(harness.render().map(|image| image.width()))
        })
    });
    let version = harness.state().session.model.mesh_version;
    assert!(version > 2, "the slider reached the mesh ({version})");
}

/// Dialogs off, and the live impact force off: its runs would take the cores from the frames measured
/// here (benches/live.rs measures it).
fn quiet(harness: &mut Harness<'_, WheelflatApp>) {
    let session = &mut harness.state_mut().session;
    session.dialogs = false;
    session.settings.live = false;
    if let Some(live) = harness.state().live_runner() {
        live.stop();
    }
}

criterion_group!(benches, explorer_benches, extreme_parameters, slider_to_rendered_view);
criterion_main!(benches);
