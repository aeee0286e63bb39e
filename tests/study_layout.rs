//! Study files of the layout written before rows were typed: hand-written bytes of such files (a
//! finished row, a failed row, an impact-sweep row) read, resume, merge and plot, and come back out
//! byte for byte; every output column plots; a file of another column layout is refused with the
//! reason.

mod support;

use std::path::Path;
use std::process::{Command, Output};

fn wheelflat(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wheelflat"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run wheelflat")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The column line of the current layout, written out by hand.
const COLUMN_LINE: &str = "index,key,speed_kmh,depth_mm,alpha,beta,gamma,gamma_requested,model,impact_at,input,preset,\
p1_kn,p1_time_ms,min_force_kn,contact_loss_ms,static_load_kn,p2_kn,p2_jenkins_kn,dip_angle_mrad,contact_shift_mm,\
p1_min_over_positions_kn,impact_at_p1_min,dofs,steps,dt_s,error";

/// The output columns of that layout, by hand: a column dropped from the row type fails the test.
const OUTPUT_COLUMNS: [&str; 14] = [
    "p1_kn",
    "p1_time_ms",
    "min_force_kn",
    "contact_loss_ms",
    "static_load_kn",
    "p2_kn",
    "p2_jenkins_kn",
    "dip_angle_mrad",
    "contact_shift_mm",
    "p1_min_over_positions_kn",
    "impact_at_p1_min",
    "dofs",
    "steps",
    "dt_s",
];

/// The small set-up's inputs at `speed` km/h, as the cells of a row after its key.
fn inputs(speed: &str, impact_at: &str) -> String {
    format!("{speed},0.6,1.2,2,0.8,,flat,{impact_at},radius-deviation,Single wheelset on slab track (teaching)")
}

/// A finished point (p2_jenkins_kn and the sweep's columns empty) and a failed one whose error has a
/// comma and quotes.
fn two_rows() -> [String; 2] {
    [
        format!(
            "0,speed_kmh=100,{},154.5,12.74,0,0.44,70.87725,85.125,,42.1875,0,,,372,1695,0.00002,\n",
            inputs("100", "midspan")
        ),
        format!(
            "1,speed_kmh=200,{},,,,,,,,,,,,,,,\"the run failed: a \"\"quoted\"\" reason, with a comma\"\n",
            inputs("200", "midspan")
        ),
    ]
}

/// The definition line a study of these arguments writes (the line before the columns).
fn definition_line(dir: &Path, args: &[&str]) -> String {
    let out = wheelflat(dir, args);
    assert!(out.status.success(), "{}", stderr(&out));
    let out_file = args[args.iter().position(|a| *a == "--out").unwrap() + 1];
    let text = std::fs::read_to_string(dir.join(out_file)).unwrap();
    let mut lines = text.lines();
    let definition = lines.next().unwrap().to_string();
    assert_eq!(lines.next(), Some(COLUMN_LINE));
    std::fs::remove_file(dir.join(out_file)).unwrap();
    definition
}

#[test]
fn a_file_of_the_current_layout_resumes_and_merges_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let preset = support::study::small_preset(d);
    let args = [
        "study",
        "--preset",
        preset.to_str().unwrap(),
        "--input",
        "radius-deviation",
        "--vary",
        "speed-kmh=100,200,300",
        "--out",
        "s.csv",
        "--json",
    ];
    let head = format!("{}\n{COLUMN_LINE}\n", definition_line(d, &args));
    let [finished, failed] = two_rows();
    let partial = format!("{head}{finished}{failed}");

    // Two files of one row each merge to the file of both.
    std::fs::write(d.join("a.csv"), format!("{head}{finished}")).unwrap();
    std::fs::write(d.join("b.csv"), format!("{head}{failed}")).unwrap();
    let out = wheelflat(d, &["merge", "b.csv", "a.csv", "--out", "m.csv"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(d.join("m.csv")).unwrap(), partial);

    // The resume keeps both rows (the failed one too), drops a row cut short and computes only point 2.
    std::fs::write(d.join("s.csv"), format!("{partial}2,speed_kmh=300,300,0.")).unwrap();
    let out = wheelflat(d, &args);
    let text = stderr(&out);
    assert!(!out.status.success(), "a study with a failed point exited 0");
    assert!(text.contains("error: 1 of 3 points failed"), "{text}");
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (
            summary["computed"].as_u64(),
            summary["reused"].as_u64(),
            summary["failed"].as_u64()
        ),
        (Some(1), Some(2), Some(1))
    );
    assert_eq!(
        summary["first_error"].as_str(),
        Some("the run failed: a \"quoted\" reason, with a comma")
    );
    let whole = std::fs::read_to_string(d.join("s.csv")).unwrap();
    let rest = whole
        .strip_prefix(&partial)
        .unwrap_or_else(|| panic!("rows not kept as written:\n{whole}"));
    assert!(
        rest.starts_with(&format!("2,speed_kmh=300,{},", inputs("300", "midspan"))) && rest.ends_with(",\n"),
        "{rest}"
    );
    assert_eq!(rest.lines().count(), 1, "{rest}");
}

#[test]
fn every_output_column_of_an_impact_sweep_row_plots() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let preset = support::study::small_preset(d);
    let args = [
        "study",
        "--preset",
        preset.to_str().unwrap(),
        "--input",
        "radius-deviation",
        "--vary",
        "speed-kmh=150",
        "--impact-sweep",
        "3",
        "--out",
        "sw.csv",
    ];
    let head = format!("{}\n{COLUMN_LINE}\n", definition_line(d, &args));
    // The impact position is where the highest P1 landed; every output column has a value.
    let cells = [
        "257.5",
        "8.72",
        "0",
        "0.8",
        "70.87725",
        "76.5",
        "491.875",
        "42.1875",
        "0.125",
        "232.625",
        "0.6666666666666666",
        "372",
        "1463",
        "0.00002",
    ];
    let file = format!("{head}0,speed_kmh=150,{},{},\n", inputs("150", "0"), cells.join(","));
    std::fs::write(d.join("sw.csv"), &file).unwrap();

    // A complete file resumes to itself: nothing computed, nothing rewritten differently.
    let out = wheelflat(d, &args);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("computed      0 now, 1 already in the file"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(std::fs::read_to_string(d.join("sw.csv")).unwrap(), file);

    // Every value column plots, and it is every output column of the layout.
    let values = wheelflat::io::study_figure::VALUE_COLUMNS;
    assert_eq!(values, OUTPUT_COLUMNS);
    assert!(!values.contains(&"input") && !values.contains(&"preset"));
    for (column, cell) in values.iter().zip(cells) {
        let out = wheelflat(d, &["plot", "sw.csv", "--value", column, "--out", "p.csv"]);
        assert!(out.status.success(), "--value {column}: {}", stderr(&out));
        let figure = std::fs::read_to_string(d.join("p.csv")).unwrap();
        let y: f64 = cell.parse().unwrap();
        assert_eq!(
            figure,
            format!("series,speed_kmh,{column},y_upper\n{column},150,{y},\n"),
            "--value {column}"
        );
    }
    let out = wheelflat(d, &["plot", "sw.csv", "--value", "preset", "--out", "p.csv"]);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains(&format!(
            "cannot plot 'preset': use one of {}",
            OUTPUT_COLUMNS.join(", ")
        )),
        "{}",
        stderr(&out)
    );
}

#[test]
fn a_file_of_another_column_layout_is_refused_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let preset = support::study::small_preset(d);
    let args = [
        "study",
        "--preset",
        preset.to_str().unwrap(),
        "--input",
        "radius-deviation",
        "--vary",
        "speed-kmh=100",
        "--out",
        "s.csv",
    ];
    let definition = definition_line(d, &args);
    // The layout before the input and preset columns.
    let old = COLUMN_LINE.replace("input,preset,", "");
    let row = "0,speed_kmh=100,100,0.6,1.2,2,0.8,,flat,midspan,154.5,12.74,0,0.44,70.87725,85.125,,42.1875,0,,,372,1695,0.00002,\n";
    std::fs::write(d.join("s.csv"), format!("{definition}\n{old}\n{row}")).unwrap();
    for command in [&args[..], &["plot", "s.csv", "--out", "p.svg"]] {
        let out = wheelflat(d, command);
        let text = stderr(&out);
        assert!(!out.status.success(), "{command:?} accepted the old layout");
        assert!(
            text.contains(
                "s.csv, line 2: not the column layout of this wheelflat's study files (column 11 is 'p1_kn', \
                 expected 'input')"
            ),
            "{text}"
        );
    }
}
