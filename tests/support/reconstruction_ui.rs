//! Driving the explorer's reconstruction workspace: files loaded, reconstructed, and its table read.

use super::explorer::{explorer, wait_for_notice};
use super::roughness::{MeasurementPlan, write_measurement};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use std::path::PathBuf;
use wheelflat::app::WheelflatApp;
use wheelflat::geometry::FlatSurface;

/// The explorer on the Reconstruction tab with the paper-like sections of `flat` loaded at 4.5 mm
/// spacing; the files' names as the table shows them. Keep the directory alive while the test runs.
pub fn loaded(flat: &FlatSurface, seed: u64) -> (Harness<'static, WheelflatApp>, Vec<String>, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let paths = write_measurement(flat, &MeasurementPlan::paper_like(), dir.path(), seed);
    let (h, names) = loaded_files(&paths, 4.5);
    (h, names, dir)
}

/// The explorer on the Reconstruction tab with `paths` loaded at `spacing_mm`; the files' names as the table
/// shows them.
pub fn loaded_files(paths: &[PathBuf], spacing_mm: f64) -> (Harness<'static, WheelflatApp>, Vec<String>) {
    let field: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    let names: Vec<String> = paths
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    let mut h = explorer(false);
    h.get_by_label("Reconstruction").click();
    h.run();
    h.get_by_label("Roughness file")
        .set_text_value_accesskit(&field.join(";"));
    h.run();
    h.get_by_label("Add").click();
    wait_for_notice(&mut h, "sections loaded");
    h.run();
    h.get_by_label("Section spacing").set_value_accesskit(spacing_mm);
    h.run();
    (h, names)
}

/// Clicks Reconstruct and waits for this reconstruction's notice.
pub fn reconstruct(h: &mut Harness<'static, WheelflatApp>) -> String {
    h.state_mut().session.notice = None;
    h.get_by_label("Reconstruct").click();
    let text = wait_for_notice(h, "reconstructed");
    h.run();
    text
}

/// Vertical centre of the table row whose direction box is labelled by `source`.
pub fn row_of(h: &Harness<'static, WheelflatApp>, source: &str) -> f32 {
    h.get_by_label(source).rect().center().y
}

/// The "aligned" cell (lateral position and direction used) on the row of `source`.
pub fn aligned(h: &Harness<'static, WheelflatApp>, source: &str) -> String {
    let y = row_of(h, source);
    let cells: Vec<String> = h
        .query_all_by_label_contains("y = ")
        .filter(|n| (n.rect().center().y - y).abs() < 6.0)
        .map(|n| text_of(&n))
        .collect();
    assert_eq!(cells.len(), 1, "aligned cell of {source}: {cells:?}");
    cells[0].clone()
}

/// The text a node shows: a label's is its value.
pub fn text_of<'t>(node: &impl NodeT<'t>) -> String {
    let n = node.accesskit_node();
    n.label().or_else(|| n.value()).unwrap_or_default()
}
