//! `wheelflat roll` as scripts use it: the JSON and CSV reports, the pressure field, and bad input.

mod support;

use support::cli::{json, wheelflat};

fn failure(args: &[&str]) -> String {
    let out = wheelflat(args);
    assert!(!out.status.success(), "{args:?} should fail");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The default preset's static wheel load, kN, from the masses in presets/crh3c-slab.json (car body
/// 47236 kg, bogies 2 × 2248 kg, wheelsets 4 × 1517 kg) shared by 8 wheels, g = 9.81 m/s².
const STATIC_LOAD_KN: f64 = 9.81 * (47236.0 + 2.0 * 2248.0 + 4.0 * 1517.0) / 8.0 / 1e3;

const FIELDS: [&str; 10] = [
    "x_mm",
    "centre_drop_mm",
    "approach_mm",
    "normal_force_kn",
    "max_pressure_mpa",
    "patch_length_mm",
    "patch_width_mm",
    "area_mm2",
    "patches",
    "contact_y_mm",
];

#[test]
fn roll_reports_every_position_under_the_preset_static_load() {
    let v = json(&["roll", "--positions-mm", "-40:40:20", "--json"]);
    let positions = v["positions"].as_array().unwrap();
    let xs: Vec<f64> = positions.iter().map(|p| p["x_mm"].as_f64().unwrap()).collect();
    assert_eq!(xs, [-40.0, -20.0, 0.0, 20.0, 40.0]);
    let load = v["inputs"]["load_kn"].as_f64().unwrap();
    assert!((load - STATIC_LOAD_KN).abs() < 1e-9, "{load} vs {STATIC_LOAD_KN}");
    assert_eq!(
        v["inputs"]["beta"].as_f64(),
        Some(2.0),
        "the default preset's edge-worn flat: {v}"
    );
    for p in positions {
        for key in FIELDS {
            assert!(p[key].is_number(), "{key} in {p}");
        }
        // Under a prescribed load the solver carries it to its tolerance.
        assert!(
            (p["normal_force_kn"].as_f64().unwrap() / load - 1.0).abs() < 1e-6,
            "{p}"
        );
    }
    // The edge-worn 0.6 mm flat is β·L0 = 2 × 42.9 mm long: ±40 mm is on it near its ends, 0 at its deepest.
    let drop = |i: usize| positions[i]["centre_drop_mm"].as_f64().unwrap();
    let approach = |i: usize| positions[i]["approach_mm"].as_f64().unwrap();
    assert!(drop(2) > drop(0) + 0.3, "the centre drops by most of the depth: {v}");
    assert!(approach(2) < drop(2));
    let far = json(&["roll", "--positions-mm", "-90,90", "--json"]);
    for p in far["positions"].as_array().unwrap() {
        assert_eq!(p["centre_drop_mm"], p["approach_mm"], "off the flat: {p}");
    }
}

#[test]
fn roll_writes_csv_and_one_positions_pressure_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pressure.csv");
    let out = wheelflat(&[
        "roll",
        "--model",
        "none",
        "--load-kn",
        "100",
        "--positions-mm",
        "-1:1:1",
        "--out",
        path.to_str().unwrap(),
        "--pressure-at",
        "0",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows[0], FIELDS.join(","));
    assert_eq!(rows.len(), 4, "{text}");
    let field = std::fs::read_to_string(&path).unwrap();
    let mut lines = field.lines();
    assert_eq!(lines.next(), Some("x_mm,y_mm,pressure_mpa"));
    // The pressures carry the load: Σ p·(0.4 mm)² = 100 kN (MPa·mm² = N).
    let (mut force, mut peak) = (0.0, 0.0f64);
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
        assert_eq!(v.len(), 3, "{line}");
        force += v[2] * 0.16;
        peak = peak.max(v[2]);
    }
    assert!((force / 100e3 - 1.0).abs() < 1e-4, "{force} N");
    let csv_peak: f64 = rows[2].split(',').nth(4).unwrap().parse().unwrap();
    assert!((peak - csv_peak).abs() < 0.01, "{peak} vs {csv_peak}");
}

#[test]
fn bad_roll_options_are_named_with_their_range() {
    let one_line = |e: &str| {
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    };
    let e = failure(&["roll", "--element-mm", "5"]);
    assert!(e.contains("--element-mm 5") && e.contains("0.05 … 2 mm"), "{e}");
    one_line(&e);
    let e = failure(&["roll", "--positions-mm", "3:1:1"]);
    assert!(
        e.contains("--positions-mm '3:1:1'") && e.contains("START ≤ STOP"),
        "{e}"
    );
    one_line(&e);
    let e = failure(&["roll", "--load-kn", "-3"]);
    assert!(e.contains("--load-kn -3") && e.contains("(0, 2000] kN"), "{e}");
    one_line(&e);
    let e = failure(&["roll", "--model", "trajectory"]);
    assert!(e.contains("--model trajectory") && e.contains("haversine"), "{e}");
    one_line(&e);
    let e = failure(&[
        "roll",
        "--positions-mm",
        "-10:10:5",
        "--out",
        "x.csv",
        "--pressure-at",
        "99",
    ]);
    assert!(e.contains("--pressure-at 99") && e.contains("-10 … 10 mm"), "{e}");
    one_line(&e);
    let e = failure(&["roll", "--out", "x.csv"]);
    assert!(e.contains("--pressure-at"), "{e}");
    one_line(&e);
}
