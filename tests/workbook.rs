//! Excel workbooks of roughness traces: the same section as the instrument export they came from, in the
//! library and through the command line; bad workbooks named with their row.

mod support;

use rust_xlsxwriter::Workbook;
use support::real_exports::{Micro, export_bytes, flat_set, write_set};
use support::roughness::Noise;
use wheelflat::reconstruction::format::{ColumnOptions, LengthUnit, ParseError, Trace, parse_auto};
use wheelflat::reconstruction::pipeline::{SectionInput, analyse_section};

/// The workbook the instrument's software writes for `trace`: position (mm) and deviation (µm) in columns A and
/// B of the first sheet, no header; an empty second sheet.
fn workbook_of(trace: &Trace) -> Vec<u8> {
    let mut book = Workbook::new();
    let sheet = book.add_worksheet();
    for (row, (p, d)) in trace.positions.iter().zip(&trace.deviations).enumerate() {
        // To the instrument's resolution, 0.001 mm and 0.1 µm, as its export writes them.
        sheet.write_number(row as u32, 0, (p * 1e6).round() / 1e3).unwrap();
        sheet.write_number(row as u32, 1, (d * 1e7).round() / 10.0).unwrap();
    }
    book.add_worksheet();
    book.save_to_buffer().unwrap()
}

fn one(bytes: &[u8], name: &str) -> Trace {
    let mut traces = parse_auto(bytes, name, &ColumnOptions::default()).unwrap();
    assert_eq!(traces.len(), 1);
    traces.remove(0)
}

fn input(t: &Trace) -> SectionInput {
    SectionInput {
        source: t.source.clone(),
        positions: t.positions.clone(),
        deviations: t.deviations.clone(),
        lateral: None,
        reversed: None,
        window: None,
    }
}

#[test]
fn a_workbook_and_its_export_give_the_same_section() {
    let mut rng = Noise::new(77);
    let specs = flat_set(0.363e-3, &[0, 8, 9], &mut rng);
    let g = specs[4].generate(&mut rng);
    let dat = one(&export_bytes("s.dat", &g, Micro::Gbk), "s.dat");
    let xlsx = one(&workbook_of(&dat), "s.xlsx");
    assert_eq!(xlsx.positions.len(), dat.positions.len());
    for (a, b) in xlsx
        .positions
        .iter()
        .zip(&dat.positions)
        .chain(xlsx.deviations.iter().zip(&dat.deviations))
    {
        assert_eq!(a, b);
    }
    let (from_xlsx, _) = analyse_section(&input(&xlsx), &Default::default()).unwrap();
    let (from_dat, _) = analyse_section(&input(&dat), &Default::default()).unwrap();
    let (w, v) = (from_xlsx.window.unwrap(), from_dat.window.unwrap());
    assert_eq!(w, v);
    assert!((w.depth - g.depth.unwrap()).abs() <= (0.02 * g.depth.unwrap()).max(5e-6));
}

#[test]
fn workbook_units_follow_the_column_options() {
    let trace = Trace {
        positions: (0..6).map(|i| i as f64 * 1e-3).collect(),
        deviations: vec![1e-6, 2e-6, -3e-6, 4e-6, 5e-6, 6e-6],
        ..Trace::default()
    };
    let bytes = workbook_of(&trace);
    let options = ColumnOptions {
        position: LengthUnit::Metre,
        deviation: LengthUnit::Millimetre,
        ..ColumnOptions::default()
    };
    let t = parse_auto(&bytes, "u.xlsx", &options).unwrap().remove(0);
    assert!((t.positions[1] - 1.0).abs() < 1e-12, "{:?}", t.positions);
    assert!((t.deviations[2] + 3e-3).abs() < 1e-15, "{:?}", t.deviations);
}

#[test]
fn bad_workbooks_name_the_row() {
    let write = |rows: &[&[&str]]| {
        let mut book = Workbook::new();
        let sheet = book.add_worksheet();
        for (r, cells) in rows.iter().enumerate() {
            for (c, text) in cells.iter().enumerate() {
                match text.parse::<f64>() {
                    Ok(v) => sheet.write_number(r as u32, c as u16, v).unwrap(),
                    Err(_) => sheet.write_string(r as u32, c as u16, *text).unwrap(),
                };
            }
        }
        book.save_to_buffer().unwrap()
    };
    let err = |bytes: &[u8]| {
        parse_auto(bytes, "b.xlsx", &ColumnOptions::default())
            .unwrap_err()
            .to_string()
    };
    // A title row is skipped; numbers written as text with a decimal comma are read.
    let ok = write(&[
        &["Position", "Deviation"],
        &["0", "1"],
        &["1", "2,5"],
        &["2", "3"],
        &["3", "4"],
    ]);
    assert!((one(&ok, "ok.xlsx").deviations[1] - 2.5e-6).abs() < 1e-15);
    #[rustfmt::skip]
    let cases: [(&[&[&str]], &str); 5] = [
        (&[&["0", "1"], &["1", "abc"]], "b.xlsx, row 2: 'abc' is not a number"),
        (&[&["0", "1"], &["1"]], "b.xlsx, row 2: no deviation"),
        // A third column is scratch beside the data, ignored: the one row is one point.
        (&[&["0", "1", "7"]], "b.xlsx: 1 points, at least 4 needed"),
        (&[&["0", "1"], &["0", "2"]], "b.xlsx, row 2: position '0' repeats the one on line 1"),
        (&[&["0", "1"], &["1", "2"]], "b.xlsx: 2 points, at least 4 needed"),
    ];
    for (rows, expected) in cases {
        let message = err(&write(rows));
        assert!(message.starts_with(expected), "{message}");
    }
    // A zip that is no workbook, and damaged workbooks: an error, never a panic.
    let message = err(b"PK\x03\x04 not a workbook");
    assert!(
        message.starts_with("b.xlsx is not a readable .xlsx workbook"),
        "{message}"
    );
    let mut rng = Noise::new(3);
    for _ in 0..200 {
        let mut bytes = ok.clone();
        for _ in 0..4 {
            let i = (rng.uniform() * bytes.len() as f64) as usize % bytes.len();
            bytes[i] = (rng.uniform() * 256.0) as u8;
        }
        let _ = parse_auto(&bytes, "d.xlsx", &ColumnOptions::default());
    }
    assert!(matches!(
        parse_auto(b"PK\x03\x04", "e.xlsx", &ColumnOptions::default()),
        Err(ParseError::Workbook { .. })
    ));
}

#[test]
fn the_command_line_reads_workbooks_as_it_reads_exports() {
    let mut rng = Noise::new(78);
    let specs = flat_set(0.4e-3, &[0, 9], &mut rng);
    let dir = tempfile::tempdir().unwrap();
    let (dats, _) = write_set(&specs, dir.path(), &mut rng);
    let xlsx: Vec<std::path::PathBuf> = dats
        .iter()
        .map(|p| {
            let t = one(&std::fs::read(p).unwrap(), "t");
            let path = p.with_extension("xlsx");
            std::fs::write(&path, workbook_of(&t)).unwrap();
            path
        })
        .collect();
    let run = |files: &[std::path::PathBuf]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_wheelflat"))
            .arg("reconstruct")
            .args(files)
            .args(["--spacing-mm", "4.5", "--json"])
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let (a, b) = (run(&dats), run(&xlsx));
    assert_eq!(a["sections_with_flat"], 8);
    for field in ["max_depth_mm", "length_mm", "width_mm", "volume_mm3"] {
        assert_eq!(a[field], b[field], "{field}");
    }
    for j in 0..10 {
        assert_eq!(a["per_section"][j]["flat"], b["per_section"][j]["flat"], "section {j}");
        assert_eq!(
            a["per_section"][j]["noise_um"], b["per_section"][j]["noise_um"],
            "section {j}"
        );
    }
}

/// An engineer's copy of `trace`: the data in A and B as the instrument writes them, a formula column
/// in C and columns of zeros in K and L beside them, as one real workbook has.
fn scratch_workbook_of(trace: &Trace) -> Vec<u8> {
    let mut book = Workbook::new();
    let sheet = book.add_worksheet();
    for (row, (p, d)) in trace.positions.iter().zip(&trace.deviations).enumerate() {
        let r = row as u32;
        let position = (p * 1e6).round() / 1e3;
        sheet.write_number(r, 0, position).unwrap();
        sheet.write_number(r, 1, (d * 1e7).round() / 10.0).unwrap();
        let formula = rust_xlsxwriter::Formula::new(format!("=1.49604405715666/141*A{}", row + 1))
            .set_result((1.49604405715666 / 141.0 * position).to_string());
        sheet.write_formula(r, 2, formula).unwrap();
        sheet.write_number(r, 10, 0.0).unwrap();
        sheet.write_number(r, 11, 0.0).unwrap();
    }
    book.save_to_buffer().unwrap()
}

#[test]
fn scratch_columns_beside_the_data_are_ignored_with_a_warning() {
    let mut rng = Noise::new(79);
    let specs = flat_set(0.363e-3, &[0, 8, 9], &mut rng);
    let g = specs[4].generate(&mut rng);
    let dat = one(&export_bytes("s.dat", &g, Micro::Gbk), "s.dat");
    let xlsx = one(&scratch_workbook_of(&dat), "s.xlsx");
    assert_eq!(xlsx.positions, dat.positions);
    assert_eq!(xlsx.deviations, dat.deviations);
    assert_eq!(
        xlsx.warnings,
        vec!["s.xlsx: columns C, K, L ignored (position is read from column A, deviation from column B)".to_string()]
    );
    let (from_xlsx, _) = analyse_section(&input(&xlsx), &Default::default()).unwrap();
    let (from_dat, _) = analyse_section(&input(&dat), &Default::default()).unwrap();
    assert_eq!(from_xlsx.window, from_dat.window);
}

/// The entries of `workbook` with `grow` applied to each (name, bytes), packed again with deflate.
fn repacked(workbook: &[u8], grow: impl Fn(&str, Vec<u8>) -> Vec<u8>) -> Vec<u8> {
    use std::io::{Read, Write};
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(workbook)).unwrap();
    let mut out = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(Some(1))
        .large_file(true);
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let name = entry.name().unwrap().to_string();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        out.start_file(name.as_str(), options).unwrap();
        out.write_all(&grow(&name, bytes)).unwrap();
    }
    out.finish().unwrap().into_inner()
}

fn refused(bytes: &[u8]) -> String {
    match parse_auto(bytes, "big.xlsx", &ColumnOptions::default()) {
        Err(e @ ParseError::WorkbookTooLarge { .. }) => e.to_string(),
        other => panic!("not refused for its size: {other:?}"),
    }
}

#[test]
fn oversized_workbooks_are_refused_before_they_are_unpacked() {
    // Two cells, A1 and XFD6100: a dense range of 6100 × 16384 cells (3.1 GB before the cap).
    let mut book = Workbook::new();
    let sheet = book.add_worksheet();
    sheet.write_number(0, 0, 1.0).unwrap();
    sheet.write_number(6099, 16383, 1.0).unwrap();
    let corners = book.save_to_buffer().unwrap();
    assert!(corners.len() < 10_000, "{} bytes", corners.len());
    let message = refused(&corners);
    assert!(
        message.contains("declares 6100 rows × 16384 columns (A1:XFD6100), more than the 10000000 cells"),
        "{message}"
    );

    let trace = Trace {
        positions: (0..6).map(|i| i as f64 * 1e-3).collect(),
        deviations: vec![1e-6; 6],
        ..Trace::default()
    };
    let small = workbook_of(&trace);
    // A sheet of compressed whitespace: 65 MB of blanks between its rows pack to well under 1 MB.
    let blanks = repacked(&small, |name, bytes| {
        if name != "xl/worksheets/sheet1.xml" {
            return bytes;
        }
        let text = String::from_utf8(bytes).unwrap();
        text.replacen("<sheetData>", &format!("<sheetData>{}", " ".repeat(65 << 20)), 1)
            .into_bytes()
    });
    assert!(blanks.len() < 1 << 20, "{} bytes", blanks.len());
    let message = refused(&blanks);
    assert!(message.contains("unpacks to more than 64 MB"), "{message}");

    // A string table of 17 MB, which calamine would hold whole: its own cap of 16 MB.
    let mut book = Workbook::new();
    let sheet = book.add_worksheet();
    sheet.write_string(0, 0, "Position").unwrap();
    let mut strings = book.save_to_buffer().unwrap();
    strings = repacked(&strings, |name, mut bytes| {
        if name == "xl/sharedStrings.xml" {
            bytes.extend(std::iter::repeat_n(b' ', 17 << 20));
        }
        bytes
    });
    let message = refused(&strings);
    assert!(
        message.contains("xl/sharedStrings.xml unpacks to more than 16 MB"),
        "{message}"
    );
}
