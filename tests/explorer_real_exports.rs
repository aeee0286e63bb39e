//! The explorer's Reconstruction tab on real-style exports: the same per-section depths, uncertainties and
//! noise as `wheelflat reconstruct --json` on the same files, and the units warnings.

mod support;

use egui_kittest::kittest::Queryable;
use support::real_exports::{flat_set, write_set};
use support::reconstruction_ui::{loaded_files, reconstruct, row_of};
use support::roughness::Noise;

#[test]
fn the_tab_shows_what_the_command_line_reports() {
    let mut rng = Noise::new(90);
    let specs = flat_set(0.363e-3, &[0, 8, 9], &mut rng);
    let dir = tempfile::tempdir().unwrap();
    let (paths, _) = write_set(&specs, dir.path(), &mut rng);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_wheelflat"))
        .arg("reconstruct")
        .args(&paths)
        .args(["--spacing-mm", "4.5", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["sections_with_flat"], 7);

    let (mut h, names) = loaded_files(&paths, 4.5);
    let text = reconstruct(&mut h);
    let max_depth = report["max_depth_mm"].as_f64().unwrap();
    assert!(
        text.contains(&format!("depth {max_depth:.4} mm")),
        "{text} vs {max_depth}"
    );
    assert!(h.query_by_label("7 of 10").is_some(), "sections with a flat");
    let on_row = |h: &egui_kittest::Harness<'static, wheelflat::app::WheelflatApp>, y: f32, label: &str| {
        h.get_all_by_label(label).any(|n| (n.rect().center().y - y).abs() < 6.0)
    };
    for (j, name) in names.iter().enumerate() {
        let section = &report["per_section"][j];
        let y = row_of(&h, name);
        let depth = match section["flat"].as_object() {
            Some(f) => format!(
                "{:.4} ± {:.4} mm",
                f["depth_mm"].as_f64().unwrap(),
                f["depth_uncertainty_mm"].as_f64().unwrap()
            ),
            None => "no flat".into(),
        };
        assert!(on_row(&h, y, &depth), "{name}: {depth}");
        let noise = format!("{:.1} µm", section["noise_um"].as_f64().unwrap());
        assert!(on_row(&h, y, &noise), "{name}: {noise}");
    }
    // The two files whose units line needed a fallback say so, as the command line does.
    let warnings: Vec<String> = report["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .filter(|w| w.contains("[mm] [µm]"))
        .collect();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    h.get_by_label_contains("Warnings (").click();
    h.run();
    for w in &warnings {
        assert!(h.query_by_label(w).is_some(), "{w}");
    }
}
