//! Random bytes and random numbers into every parser of user files and into the preset validator: an
//! error or a value, never a panic. Memory stays bounded because every reader is capped before it
//! allocates; the last tests check that the caps answer with errors. Case counts are small so that the
//! file runs in seconds; the inputs are built to reach past the first line of each format.

use proptest::prelude::*;
use std::path::Path;
use wheelflat::contact::format::{ReadOptions, parse_columns, parse_simpack};
use wheelflat::contact::standard::ProfileKind;
use wheelflat::io::preset::Preset;
use wheelflat::io::study_figure::{Layout, study_figure};
use wheelflat::io::study_file::StudyTable;
use wheelflat::io::surface_import::SurfaceGrid;
use wheelflat::reconstruction::format::{ColumnOptions, MAX_FILE_BYTES, ParseError, XLSX_MAGIC, parse_auto};

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 48,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Numbers a careless or hostile file holds: signs, zeros, subnormals, the ends of f64, ordinary values.
fn hostile_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(1e-300),
        Just(-1e300),
        Just(1e308),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(4294967296.0),
        -1e6..1e6f64,
        -10.0..10.0f64,
    ]
}

/// Text that starts like `head` and goes on with lines of random numbers and random characters.
fn text_after(head: &'static str) -> impl Strategy<Value = String> {
    let line = prop_oneof![
        (hostile_number(), hostile_number()).prop_map(|(a, b)| format!("{a} {b}")),
        (hostile_number(), hostile_number(), hostile_number()).prop_map(|(a, b, c)| format!("{a}\t{b}\t{c}\t")),
        "[ -~]{0,40}",
        "\\PC{0,20}",
    ];
    proptest::collection::vec(line, 0..40).prop_map(move |lines| format!("{head}{}", lines.join("\n")))
}

/// A shipped preset as JSON, every object written out.
fn preset_json() -> serde_json::Value {
    let preset = wheelflat::io::preset::default_dynamics();
    let sim = preset.simulation();
    serde_json::to_value(preset.with_simulation(&sim)).unwrap()
}

/// The paths of every number in `value`.
fn number_paths(value: &serde_json::Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match value {
        serde_json::Value::Number(_) => out.push(path.clone()),
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                path.push(k.clone());
                number_paths(v, path, out);
                path.pop();
            }
        }
        serde_json::Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                path.push(i.to_string());
                number_paths(v, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn set(value: &mut serde_json::Value, path: &[String], x: f64) {
    let mut at = value;
    for key in path {
        at = match at {
            serde_json::Value::Object(map) => map.get_mut(key).unwrap(),
            serde_json::Value::Array(items) => &mut items[key.parse::<usize>().unwrap()],
            _ => unreachable!("a path leads through objects and arrays"),
        };
    }
    // Integers stay integers where the field is one (a count), else the float.
    *at = if at.is_u64() && (0.0..1e15).contains(&x) {
        serde_json::json!(x as u64)
    } else {
        serde_json::json!(x)
    };
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn presets_of_random_bytes_are_errors(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let text = String::from_utf8_lossy(&bytes);
        prop_assert!(Preset::parse(&text, Path::new("f.json")).is_err());
    }

    #[test]
    fn the_preset_validator_takes_any_numbers(
        changes in proptest::collection::vec((any::<prop::sample::Index>(), hostile_number()), 1..6)
    ) {
        let mut json = preset_json();
        let mut paths = Vec::new();
        number_paths(&json, &mut Vec::new(), &mut paths);
        for (at, x) in changes {
            set(&mut json, &paths[at.index(paths.len())], x);
        }
        // Valid or refused with a message; the version field may have become a newer one.
        if let Err(e) = Preset::parse(&json.to_string(), Path::new("p.json")) {
            prop_assert!(!e.to_string().is_empty());
        }
    }

    #[test]
    fn roughness_files_of_random_content_never_panic(
        head in prop_oneof![Just(""), Just("[HEADER]\n"), Just("[MeasurementData]\n[mm] [µm]\n"), Just("0 1\n1 2\n")],
        body in text_after(""),
        bytes in proptest::collection::vec(any::<u8>(), 0..300),
    ) {
        let options = ColumnOptions::default();
        let _ = parse_auto(format!("{head}{body}").as_bytes(), "r.dat", &options);
        let _ = parse_auto(&bytes, "r.bin", &options);
    }

    #[test]
    fn workbooks_of_random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        let mut book = XLSX_MAGIC.to_vec();
        book.extend(&bytes);
        prop_assert!(parse_auto(&book, "w.xlsx", &ColumnOptions::default()).is_err());
    }

    #[test]
    fn damaged_workbooks_never_panic(flips in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8)) {
        let mut book = small_workbook();
        for (at, byte) in flips {
            let i = at.index(book.len());
            book[i] = byte;
        }
        let _ = parse_auto(&book, "d.xlsx", &ColumnOptions::default());
    }

    #[test]
    fn study_files_of_random_content_never_panic(
        axes in proptest::collection::vec(
            (prop_oneof![Just("speed-kmh"), Just("model"), Just("gamma"), Just("impact-at")],
             proptest::collection::vec(hostile_number(), 0..5)),
            0..4),
        rows in proptest::collection::vec("[0-9]{1,3}(,[ -~]{0,8}){0,30}", 0..6),
        bytes in proptest::collection::vec(any::<u8>(), 0..300),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.csv");
        std::fs::write(&path, &bytes).unwrap();
        prop_assert!(StudyTable::read(&path).is_err());
        // A real head with the grid replaced, then rows of random cells.
        let head = study_head();
        let axes: Vec<serde_json::Value> = axes
            .into_iter()
            .map(|(v, values)| serde_json::json!({ "variable": v, "values": values }))
            .collect();
        let mut definition: serde_json::Value = serde_json::from_str(&head[0]).unwrap();
        definition["grid"]["axes"] = serde_json::Value::Array(axes);
        let text = format!("# wheelflat-study {definition}\n{}\n{}\n", head[1], rows.join("\n"));
        std::fs::write(&path, text).unwrap();
        if let Ok(table) = StudyTable::read(&path) {
            for value in ["p1_kn", "p2_kn"] {
                let _ = study_figure(&table, value, Layout::Auto);
                let _ = study_figure(&table, value, Layout::Curves { along: 1 });
            }
        }
    }

    // Surface and profile files are read by other modules, whose own tests take the extreme
    // magnitudes (grids spanning kilometres); here numbers of a real file's size among random text.
    #[test]
    fn surface_files_of_random_content_never_panic(
        lines in proptest::collection::vec(
            prop_oneof![
                (-50.0..50.0f64, -50.0..50.0f64, -5.0..5.0f64).prop_map(|(x, y, d)| format!("{x},{y},{d}")),
                "[ -~]{0,30}",
            ],
            0..30),
        bytes in proptest::collection::vec(any::<u8>(), 0..300),
    ) {
        let csv = format!("x_mm,y_mm,depth_mm\n{}", lines.join("\n"));
        let _ = SurfaceGrid::parse(&csv, Path::new("s.csv"), 0.46);
        let _ = SurfaceGrid::parse(&String::from_utf8_lossy(&bytes), Path::new("b.csv"), 0.46);
    }

    #[test]
    fn profile_files_of_random_text_never_panic(
        body in proptest::collection::vec((-80.0..80.0f64, -40.0..40.0f64, "[ -~]{0,12}"), 0..30)
            .prop_map(|lines| lines.into_iter().map(|(y, z, junk)| format!("{y} {z}{junk}")).collect::<Vec<_>>().join("\n")),
        bytes in proptest::collection::vec(any::<u8>(), 0..300),
    ) {
        let garbage = String::from_utf8_lossy(&bytes);
        for kind in [ProfileKind::Wheel, ProfileKind::Rail] {
            for text in [body.as_str(), &garbage] {
                let _ = parse_columns("p.txt", text, &ReadOptions::new(kind));
                let prw = format!("header.begin\nheader.end\npoint.begin\n{text}\npoint.end\n");
                let _ = parse_simpack("p.prw", &prw, kind, None);
            }
        }
    }
}

/// A valid five-row workbook, made once.
fn small_workbook() -> Vec<u8> {
    static BOOK: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    BOOK.get_or_init(|| {
        let mut book = rust_xlsxwriter::Workbook::new();
        let sheet = book.add_worksheet();
        for r in 0..5u32 {
            sheet.write_number(r, 0, f64::from(r)).unwrap();
            sheet.write_number(r, 1, f64::from(r * r)).unwrap();
        }
        book.save_to_buffer().unwrap()
    })
    .clone()
}

/// The definition line (its JSON) and the column line of a study file of one axis, written by the
/// library for a point run of nothing (the head needs no run).
fn study_head() -> [String; 2] {
    use wheelflat::io::run_record::{FlatRecord, RunInputs};
    use wheelflat::io::study_file::{StudyDefinition, head};
    use wheelflat::studies::{Axis, Grid};
    let preset = wheelflat::io::preset::default_dynamics();
    let definition = StudyDefinition {
        grid: Grid::new(vec![Axis::parse("speed-kmh=100,200").unwrap()]).unwrap(),
        base: RunInputs {
            wheelflat_version: "0".into(),
            preset,
            flat: FlatRecord::Model,
            input: wheelflat::dynamics::InputMode::RadiusDeviation,
            section_mm: 0.0,
            speed_kmh: 100.0,
        },
        impact_sweep: None,
    };
    let text = head(&definition);
    let mut lines = text.lines();
    let json = lines
        .next()
        .unwrap()
        .strip_prefix("# wheelflat-study ")
        .unwrap()
        .to_string();
    [json, lines.next().unwrap().to_string()]
}

#[test]
fn oversized_inputs_are_refused_not_read() {
    // One byte past the roughness cap.
    let big = vec![b'1'; MAX_FILE_BYTES + 1];
    assert!(matches!(
        parse_auto(&big, "big.dat", &ColumnOptions::default()),
        Err(ParseError::TooLarge { .. })
    ));
    // A study header past the axis cap (1000 values) is refused before any allocation by its size.
    let [json, columns] = study_head();
    let mut definition: serde_json::Value = serde_json::from_str(&json).unwrap();
    let values: Vec<f64> = (0..1001).map(f64::from).collect();
    definition["grid"]["axes"][0]["values"] = serde_json::json!(values);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.csv");
    std::fs::write(&path, format!("# wheelflat-study {definition}\n{columns}\n")).unwrap();
    let err = StudyTable::read(&path).unwrap_err().to_string();
    assert!(err.contains("1001 values, more than the 1000"), "{err}");
}
