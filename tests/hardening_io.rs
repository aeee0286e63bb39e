//! Hostile and careless input at the edges: outputs that are not regular files, endless devices as
//! inputs, study files with bad headers or foreign rows, grids that can never run, and the messages
//! all of these end in.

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

/// The message of a command that must fail: one `error:` line, ending with a newline.
fn error_of(dir: &Path, args: &[&str]) -> String {
    let out = wheelflat(dir, args);
    let text = stderr(&out);
    assert!(!out.status.success(), "{args:?} succeeded: {text}");
    assert!(text.ends_with('\n'), "{args:?}: no newline at the end: {text:?}");
    let errors: Vec<&str> = text.lines().filter(|l| l.starts_with("error: ")).collect();
    assert_eq!(errors.len(), 1, "{args:?}: {text}");
    errors[0].to_string()
}

/// A one-point study file of the small set-up, `name` in `dir`.
fn one_point_study(dir: &Path, name: &str) -> String {
    let preset = support::study::small_preset(dir);
    let out = wheelflat(
        dir,
        &[
            "study",
            "--preset",
            preset.to_str().unwrap(),
            "--vary",
            "speed-kmh=100",
            "--out",
            name,
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    std::fs::read_to_string(dir.join(name)).unwrap()
}

#[cfg(unix)]
fn file_type(path: &Path) -> std::fs::FileType {
    std::fs::symlink_metadata(path).unwrap().file_type()
}

// ---- 1. Atomic writes replace regular files only.

#[cfg(unix)]
#[test]
fn a_symlink_as_out_writes_its_target_and_stays_a_link() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("real")).unwrap();
    std::fs::write(d.join("real/mesh.stl"), b"old").unwrap();
    std::os::unix::fs::symlink("real/mesh.stl", d.join("link.stl")).unwrap();
    let out = wheelflat(d, &["mesh", "--nx", "8", "--ny", "8", "--out", "link.stl"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(file_type(&d.join("link.stl")).is_symlink(), "the link was replaced");
    let stl = std::fs::read(d.join("real/mesh.stl")).unwrap();
    // Binary STL: 80-byte header, u32 count, 50 bytes per triangle; 8 × 8 vertices are 2·7² triangles.
    assert_eq!(stl.len(), 84 + 50 * 2 * 7 * 7);
    // The temporary file was made and renamed in the target's directory, none is left anywhere.
    for sub in [d.to_path_buf(), d.join("real")] {
        let names: Vec<String> = std::fs::read_dir(&sub)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(!names.iter().any(|n| n.ends_with(".tmp")), "{names:?}");
    }
    // A dangling link: the file it names is created, the link kept.
    std::os::unix::fs::symlink("real/new.stl", d.join("dangling.stl")).unwrap();
    let out = wheelflat(d, &["mesh", "--nx", "8", "--ny", "8", "--out", "dangling.stl"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(file_type(&d.join("dangling.stl")).is_symlink());
    assert!(file_type(&d.join("real/new.stl")).is_file());
}

#[cfg(unix)]
#[test]
fn a_fifo_as_out_is_written_into_and_stays_a_fifo() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.csv");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let out = wheelflat(dir.path(), &["profile-export", "--wheel", "S1002", "--out", "pipe.csv"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(reader.join().unwrap()).unwrap();
    assert!(text.starts_with("y_mm,z_mm"), "{}", &text[..text.len().min(80)]);
    assert!(file_type(&fifo).is_fifo(), "the FIFO was replaced");
}

#[cfg(unix)]
#[test]
fn dev_full_as_out_fails_clearly_and_stays_a_device() {
    use std::os::unix::fs::FileTypeExt;
    let full = Path::new("/dev/full");
    if !full.exists() {
        return; // not every system has it
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    one_point_study(d, "s.csv");
    let preset = d.join("small.json");
    let preset = preset.to_str().unwrap();
    // A mesh takes its format from the name: through a link named .stl to the device.
    std::os::unix::fs::symlink(full, d.join("full.stl")).unwrap();
    let commands: [(&[&str], &str); 4] = [
        (&["mesh", "--nx", "8", "--ny", "8", "--out", "full.stl"], "full.stl"),
        (
            &["profile-export", "--wheel", "S1002", "--out", "/dev/full"],
            "/dev/full",
        ),
        (&["merge", "s.csv", "--out", "/dev/full"], "/dev/full"),
        (&["simulate", "--preset", preset, "--out", "/dev/full"], "/dev/full"),
    ];
    for (args, named) in commands {
        let message = error_of(d, args);
        assert!(
            message.contains(&format!("cannot write {named}")) && message.contains("No space left on device"),
            "{args:?}: {message}"
        );
        // Only the type is checked: the node must still be the device.
        assert!(file_type(full).is_char_device(), "{args:?} replaced /dev/full");
    }
    assert!(file_type(&d.join("full.stl")).is_symlink());
}

#[test]
fn a_stale_temp_file_is_removed_by_the_next_write_to_its_target() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // What a write killed before its rename leaves: 64 MB in the real case, a few bytes here.
    let stale = d.join(".mesh.stl.wheelflat-k3Jx9Q.tmp");
    let other = d.join(".other.stl.wheelflat-k3Jx9Q.tmp");
    std::fs::write(&stale, b"half a mesh").unwrap();
    std::fs::write(&other, b"another target's").unwrap();
    let out = wheelflat(d, &["mesh", "--nx", "8", "--ny", "8", "--out", "mesh.stl"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!stale.exists(), "the stale temporary file is still there");
    assert!(other.exists(), "another target's temporary file was removed");
}

// ---- 2. Reads are capped: an endless device is refused, not read until memory runs out.

#[cfg(unix)]
#[test]
fn dev_zero_as_preset_or_roughness_file_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let message = error_of(d, &["simulate", "--preset", "/dev/zero"]);
    assert!(
        message.contains("preset /dev/zero is larger than") && message.contains("bytes"),
        "{message}"
    );
    let out = wheelflat(d, &["reconstruct", "/dev/zero"]);
    let text = stderr(&out);
    assert!(!out.status.success(), "reconstruct of nothing succeeded: {text}");
    assert!(
        text.contains("warning: /dev/zero is larger than 64 MB") && text.contains("none of the 1 roughness files"),
        "{text}"
    );
}

// ---- 4. Study file headers are input: validated before anything indexes with them.

#[test]
fn bad_study_headers_are_refused_with_clear_messages() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let good = one_point_study(d, "s.csv");
    let (head, rest) = good.split_once('\n').unwrap();
    let axes_at = head.find("\"axes\":").unwrap();
    let axes_end = axes_at + head[axes_at..].find("]}]").unwrap() + 3;
    let with_axes = |axes: &str| format!("{}\"axes\":{axes}{}\n{rest}", &head[..axes_at], &head[axes_end..]);
    let huge: Vec<String> = (0..100_000).map(|i| i.to_string()).collect();
    let huge = huge.join(",");
    let cases = [
        ("[]", "at least one parameter"),
        (r#"[{"variable":"speed-kmh","values":[]}]"#, "speed-kmh has no values"),
        (
            &format!(r#"[{{"variable":"speed-kmh","values":[{huge}]}},{{"variable":"depth-mm","values":[{huge}]}}]"#),
            "speed-kmh has 100000 values, more than the 1000",
        ),
        (
            r#"[{"variable":"beta","values":[1]},{"variable":"alpha","values":[1]},{"variable":"gamma","values":[0]}]"#,
            "one or two parameters",
        ),
    ];
    for (axes, says) in cases {
        std::fs::write(d.join("bad.csv"), with_axes(axes)).unwrap();
        let message = error_of(d, &["plot", "bad.csv", "--out", "p.svg"]);
        assert!(
            message.contains("bad.csv, line 1: the study definition") && message.contains(says),
            "{}: {message}",
            &axes[..axes.len().min(60)]
        );
        assert!(!message.contains("18446744073709551615"), "{message}");
    }
}

// ---- 5. A resumed study checks every row it keeps against the point it claims to be.

#[test]
fn foreign_and_duplicated_rows_are_computed_again_on_resume() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let preset = support::study::small_preset(d);
    let preset = preset.to_str().unwrap();
    let args = [
        "study",
        "--preset",
        preset,
        "--vary",
        "speed-kmh=100,200",
        "--out",
        "s.csv",
        "--json",
    ];
    let first = wheelflat(d, &args);
    assert!(first.status.success(), "{}", stderr(&first));
    let whole = std::fs::read_to_string(d.join("s.csv")).unwrap();
    let lines: Vec<&str> = whole.lines().collect();
    assert_eq!(lines.len(), 4);
    // Row 0 as copied from a study at 600 km/h; row 1 twice, a bogus copy (speed 600) first.
    let foreign = lines[2].replacen(",100,", ",600,", 1);
    let bogus = lines[3].replacen(",200,", ",600,", 1);
    assert!(foreign != lines[2] && bogus != lines[3]);
    let edited = format!("{}\n{}\n{foreign}\n{bogus}\n{}\n", lines[0], lines[1], lines[3]);
    std::fs::write(d.join("s.csv"), edited).unwrap();
    let again = wheelflat(d, &args);
    let text = stderr(&again);
    assert!(again.status.success(), "{text}");
    assert!(
        text.contains("s.csv, line 3: point 0: speed_kmh is '600' in the file, '100' for this point; computed again"),
        "{text}"
    );
    assert!(text.contains("s.csv, line 4: point 1: speed_kmh is '600'"), "{text}");
    let summary: serde_json::Value = serde_json::from_slice(&again.stdout).unwrap();
    // Point 0 computed again; point 1's real row kept.
    assert_eq!(
        (summary["computed"].as_u64(), summary["reused"].as_u64()),
        (Some(1), Some(1))
    );
    assert_eq!(std::fs::read_to_string(d.join("s.csv")).unwrap(), whole);

    // Two rows of one point that both claim the right inputs but differ: neither is trusted.
    let p1 = lines[2].split(',').nth(12).unwrap();
    let hand_edited = lines[2].replacen(&format!(",{p1},"), ",1.0,", 1);
    let edited = format!(
        "{}\n{}\n{}\n{hand_edited}\n{}\n",
        lines[0], lines[1], lines[2], lines[3]
    );
    std::fs::write(d.join("s.csv"), edited).unwrap();
    let again = wheelflat(d, &args);
    let text = stderr(&again);
    assert!(text.contains("point 0 has 2 different rows; computed again"), "{text}");
    assert_eq!(std::fs::read_to_string(d.join("s.csv")).unwrap(), whole);
}

// ---- 6. Grid values that can never run are refused up front; failed points fail the command.

#[test]
fn grid_values_that_can_never_run_are_refused_before_the_study_starts() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let preset = support::study::small_preset(d);
    let preset = preset.to_str().unwrap();
    for (vary, says) in [
        ("model=bogus", "--vary model=bogus cannot run: unknown model 'bogus'"),
        ("impact-at=1.5", "--vary impact-at=1.5 cannot run"),
        ("depth-mm=0,10", "--vary depth-mm=0 cannot run"),
        (
            "gamma-frac=-1,2",
            "--vary gamma-frac=-1 cannot run: gamma-frac -1 is outside 0 … 1",
        ),
    ] {
        let message = error_of(d, &["study", "--preset", preset, "--vary", vary, "--out", "s.csv"]);
        assert!(message.contains(says), "{vary}: {message}");
        assert!(!d.join("s.csv").exists(), "{vary}: the study started");
    }
    // On a 2-D grid a value is refused when it fails beside every value of the other axis, named with it.
    let message = error_of(
        d,
        &[
            "study",
            "--preset",
            preset,
            "--vary",
            "depth-mm=0",
            "--vary",
            "model=flat",
            "--out",
            "s.csv",
        ],
    );
    assert!(
        message.contains("depth-mm=0 cannot run") && message.contains("with any model"),
        "{message}"
    );
}

#[test]
fn a_study_with_failed_points_exits_non_zero_and_counts_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A rail far too short for the vehicle: every point fails inside its run.
    let mut preset = wheelflat::io::preset::Preset::load(&support::study::small_preset(d)).unwrap();
    let mut track = preset.track.clone().unwrap();
    track.length = 3.0;
    track.modes = 15;
    preset.track = Some(track);
    let short = d.join("short.json");
    preset.save(&short).unwrap();
    let out = wheelflat(
        d,
        &[
            "study",
            "--preset",
            short.to_str().unwrap(),
            "--vary",
            "speed-kmh=100,200",
            "--out",
            "s.csv",
        ],
    );
    let text = stderr(&out);
    if out.status.success() {
        panic!("a study whose every point failed exited 0: {text}");
    }
    assert!(
        text.contains("error: 2 of 2 points failed; the column error of s.csv says why"),
        "{text}"
    );
}

#[test]
fn a_grid_past_100000_points_needs_large() {
    let dir = tempfile::tempdir().unwrap();
    let message = error_of(
        dir.path(),
        &[
            "study",
            "--vary",
            "speed-kmh=1:1000:1",
            "--vary",
            "alpha=1:2:0.01",
            "--out",
            "s.csv",
        ],
    );
    assert!(
        message.contains("the grid has 101000 points, more than 100000") && message.contains("--large"),
        "{message}"
    );
}

// ---- 8. Messages: each said once, one line, input quoted short and without control bytes.

#[test]
fn a_message_with_its_cause_says_the_cause_once() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut preset = wheelflat::io::preset::Preset::load(&support::study::small_preset(d)).unwrap();
    preset.depth_mm = -1.0;
    let text = serde_json::to_string_pretty(&preset).unwrap();
    std::fs::write(d.join("bad.json"), text).unwrap();
    let message = error_of(d, &["simulate", "--preset", "bad.json"]);
    assert_eq!(message.matches("depth d = -1 mm").count(), 1, "{message}");
    assert!(
        message.starts_with("error: preset bad.json: depth d = -1 mm"),
        "{message}"
    );
}

#[test]
fn garbage_input_is_not_echoed_in_full() {
    let dir = tempfile::tempdir().unwrap();
    let garbage: String = (0..4000u32).map(|i| char::from_u32(1 + i % 126).unwrap()).collect();
    let spec = format!("model={garbage}");
    let message = error_of(dir.path(), &["study", "--vary", &spec, "--out", "s.csv"]);
    assert!(!message.chars().any(|c| c.is_control()), "{message:?}");
    assert!(message.len() < 1000, "{} bytes: {message}", message.len());
    // A roughness file whose second value is a blob of terminal escapes and binary.
    let mut blob = b"0 1\n1 2\n2 \x1b[31m\x1b[2J".to_vec();
    blob.extend((0..5000u32).map(|i| (i % 31 + 1) as u8));
    std::fs::write(dir.path().join("g.dat"), blob).unwrap();
    let out = wheelflat(dir.path(), &["reconstruct", "g.dat"]);
    let text = stderr(&out);
    assert!(!out.status.success());
    assert!(text.contains("warning: g.dat"), "{text}");
    for line in text.lines() {
        assert!(!line.chars().any(|c| c.is_control()), "{line:?}");
        assert!(line.len() < 400, "{} bytes: {line:?}", line.len());
    }
}

#[test]
fn merge_names_the_line_of_a_conflicting_row() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let whole = one_point_study(d, "a.csv");
    let p1 = whole.lines().nth(2).unwrap().split(',').nth(12).unwrap().to_string();
    std::fs::write(d.join("b.csv"), whole.replacen(&format!(",{p1},"), ",1.0,", 1)).unwrap();
    let message = error_of(d, &["merge", "a.csv", "b.csv", "--out", "m.csv"]);
    // The rows start on line 3, after the definition and the column names.
    assert!(
        message.contains("b.csv, line 3: point 0 differs from its row in a.csv"),
        "{message}"
    );
}

#[test]
fn a_mesh_too_fine_says_the_size_of_its_file_in_that_format() {
    let dir = tempfile::tempdir().unwrap();
    // 1024 × 1024 vertices: 2·1023² triangles; binary STL 84 + 50 bytes per triangle = 104.65 MB.
    let message = error_of(dir.path(), &["mesh", "--nx", "2000", "--out", "m.stl"]);
    assert!(message.contains("a binary STL of 105 MB"), "{message}");
    // OBJ: the estimate from its line lengths; the issue measured 169 MB for such a file.
    let message = error_of(dir.path(), &["mesh", "--nx", "2000", "--out", "m.obj"]);
    let mb: f64 = message
        .split("an OBJ of ~")
        .nth(1)
        .and_then(|r| r.split(" MB").next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{message}"));
    // Within 10 %: the coordinates' digits vary with the flat.
    assert!((mb - 169.0).abs() < 17.0, "{message}");
}
