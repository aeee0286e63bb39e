//! The Dynamics tab driven through its real UI, headless: set-up, a run on a worker with its results,
//! cancelling a run, and the animation's scrubber moving the plots' cursor.

mod support;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use support::explorer::{explorer, wait_for_notice};
use support::reconstruction_ui::text_of;
use wheelflat::app::WheelflatApp;
use wheelflat::app::session::Level;
use wheelflat::dynamics::{VehicleKind, VehicleParams};
use wheelflat::io::run_export::read_run_inputs;

/// The explorer on the Dynamics tab.
fn dynamics_tab() -> Harness<'static, WheelflatApp> {
    let mut h = explorer(false);
    h.get_by_label("Dynamics").click();
    settle(&mut h);
    h
}

/// Steps until a label containing `text` shows, and returns the label.
fn wait_for_label(h: &mut Harness<'static, WheelflatApp>, text: &str, unlike: &str) -> String {
    let start = std::time::Instant::now();
    loop {
        h.step();
        if let Some(n) = h.query_by_label_contains(text)
            && text_of(&n) != unlike
        {
            return text_of(&n);
        }
        assert!(start.elapsed().as_secs() < 120, "no label with '{text}'");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

/// A few frames: background work (the receptance, a run) keeps the UI repainting, so it never settles.
fn settle(h: &mut Harness<'static, WheelflatApp>) {
    h.run_steps(4);
}

/// Picks `option` in the combo box labelled `label`.
fn choose(h: &mut Harness<'static, WheelflatApp>, label: &str, option: &str) {
    h.get_by_role_and_label(Role::ComboBox, label).click();
    settle(h);
    h.get_by_label(option).click();
    settle(h);
}

fn set_number(h: &mut Harness<'static, WheelflatApp>, label: &str, value: f64) {
    h.get_by_role_and_label(Role::SpinButton, label)
        .set_value_accesskit(value);
    settle(h);
}

/// The value cell of the results table's row `name`.
fn cell(h: &Harness<'static, WheelflatApp>, name: &str) -> String {
    let y = h.get_by_label(name).rect().center().y;
    let x = h.get_by_label(name).rect().right();
    // The nearest label to the right on the same line.
    h.query_all_by_role(Role::Label)
        .filter(|n| (n.rect().center().y - y).abs() < 4.0 && n.rect().left() > x)
        .min_by(|a, b| a.rect().left().total_cmp(&b.rect().left()))
        .map(|n| text_of(&n))
        .unwrap_or_else(|| panic!("no value in row {name}"))
}

/// The leading number of `text`.
fn number(text: &str) -> f64 {
    let end = text
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
        .unwrap_or(text.len());
    text[..end].parse().unwrap_or_else(|_| panic!("no number in '{text}'"))
}

/// A short run: one wheelset on a short rail.
fn fast_run(h: &mut Harness<'static, WheelflatApp>) {
    choose(h, "Vehicle", "single wheelset");
    set_number(h, "Rail length", 16.0);
    set_number(h, "Rail modes", 60.0);
    set_number(h, "After impact", 10.0);
    h.get_by_label("Run").click();
    let text = wait_for_notice(h, "dynamics run");
    assert!(text.contains("run done"), "{text}");
    settle(h);
}

#[test]
fn the_tab_opens_with_its_set_up_and_the_receptance() {
    let mut h = dynamics_tab();
    assert!(h.query_by_label("Vehicle–track dynamics").is_some());
    assert!(h.query_by_label("No run yet: set it up and press Run.").is_some());
    assert!(h.query_by_role_and_label(Role::ComboBox, "Track").is_some());
    // The receptance is computed on a worker when its section opens, and again for another track.
    assert!(h.query_by_label_contains("static flexibility").is_none());
    // Fewer rail modes than the default, for a quicker test.
    set_number(&mut h, "Rail modes", 60.0);
    h.get_by_label("Track receptance").click();
    let slab = wait_for_label(&mut h, "static flexibility", "");
    assert!(h.query_by_label("receptance plot").is_some());
    choose(&mut h, "Track", "ballasted track (built-in)");
    let ballasted = wait_for_label(&mut h, "static flexibility", &slab);
    assert_ne!(slab, ballasted);
}

#[test]
fn a_fast_run_fills_the_results_table() {
    let mut h = dynamics_tab();
    fast_run(&mut h);
    assert!(h.query_by_label("run done").is_some());
    let title = text_of(&h.get_by_label_contains("single wheelset on "));
    assert!(title.contains("slab track") && title.contains("100 km/h"), "{title}");
    // The static load shown is the single wheelset's share of the vehicle weight.
    let static_kn = number(&cell(&h, "static load"));
    let expected = VehicleParams::default().static_wheel_load() * 1e-3;
    assert!(
        (static_kn - expected).abs() < 0.01 * expected,
        "static load {static_kn} kN, expected {expected} kN"
    );
    // An impact: P1 above the static load, with the time it happens.
    let p1 = cell(&h, "P1");
    assert!(number(&p1) > static_kn && p1.contains(" ms"), "P1 {p1}");
    assert!(number(&cell(&h, "steps")) > 0.0);
    assert!(h.query_by_label("wheel-rail force plot").is_some());
    assert!(h.query_by_label("run animation").is_some());

    // The histories export as a run CSV that records the run; the force plot as an image.
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    export(&mut h, &csv, "Export run data");
    let text = std::fs::read_to_string(&csv).unwrap();
    let inputs = read_run_inputs(&text).expect("the run's record on top");
    assert_eq!(inputs.speed_kmh, 100.0);
    assert_eq!(inputs.preset.simulation().vehicle.kind, VehicleKind::SingleWheelset);
    assert_eq!(inputs.preset.simulation().track.length, 16.0);
    let rows = text.lines().filter(|l| !l.starts_with('#')).count();
    assert_eq!(rows as f64 - 1.0, number(&cell(&h, "steps")), "one row per step");
    let png = dir.path().join("force.png");
    export(&mut h, &png, "Export force plot");
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
}

/// Sets the export file to `path`, clicks `button` and waits for the file.
fn export(h: &mut Harness<'static, WheelflatApp>, path: &std::path::Path, button: &str) {
    if h.query_by_label("Export file").is_none() {
        h.get_by_label("Exports").click();
        settle(h);
    }
    h.get_by_label("Export file")
        .set_text_value_accesskit(path.to_str().unwrap());
    settle(h);
    h.get_by_label(button).scroll_to_me();
    settle(h);
    h.get_by_label(button).click();
    wait_for_notice(h, &format!("wrote {}", path.display()));
}

#[test]
fn a_loaded_preset_sets_up_the_run() {
    let mut h = dynamics_tab();
    let vehicle = |h: &Harness<'static, WheelflatApp>| {
        let node = h.get_by_role_and_label(Role::ComboBox, "Vehicle");
        node.accesskit_node().value().unwrap_or_default()
    };
    assert_eq!(vehicle(&h), "full vehicle (CRH3C)");
    h.get_by_label("Presets").click();
    settle(&mut h);
    h.get_by_label("Single wheelset on slab track (teaching)").click();
    settle(&mut h);
    assert_eq!(vehicle(&h), "single wheelset");
    let track = h.get_by_role_and_label(Role::ComboBox, "Track");
    assert_eq!(
        track.accesskit_node().value().unwrap_or_default(),
        "preset: CRTS slab track (Table A2)"
    );
}

#[test]
fn cancel_stops_a_run() {
    let mut h = dynamics_tab();
    // A long run: the full vehicle, slowly, on a long rail with a fine step.
    set_number(&mut h, "Speed", 5.0);
    set_number(&mut h, "After impact", 1000.0);
    set_number(&mut h, "Time step", 1.0);
    h.get_by_label("Run").click();
    h.step();
    h.step();
    assert!(h.query_by_label_contains("running").is_some(), "no progress bar");
    h.get_by_label("Cancel").click();
    let text = wait_for_notice(&mut h, "dynamics run");
    assert_eq!(text, "dynamics run cancelled");
    assert_eq!(h.state().session.notice.as_ref().unwrap().level, Level::Info);
    settle(&mut h);
    assert!(h.query_by_label("run cancelled").is_some());
    assert!(h.query_by_label("No run yet: set it up and press Run.").is_some());
}

#[test]
fn the_scrubber_moves_the_cursor() {
    let mut h = dynamics_tab();
    fast_run(&mut h);
    let cursor = |h: &Harness<'static, WheelflatApp>| text_of(&h.get_by_label_contains("cursor at t = "));
    assert!(cursor(&h).starts_with("cursor at t = 0.000 ms"), "{}", cursor(&h));
    let scrubber = h.get_by_role_and_label(Role::Slider, "animation time");
    let end: f64 = scrubber
        .accesskit_node()
        .max_numeric_value()
        .expect("the scrubber's range");
    assert!(end > 1.0, "run of {end} ms");
    let target = (0.6 * end * 1000.0).round() / 1000.0;
    scrubber.set_value_accesskit(target);
    settle(&mut h);
    let shown = number(cursor(&h).trim_start_matches("cursor at t = "));
    // The cursor sits on the last sample at or before the scrubbed time (one sample every step).
    let step_ms = number(&cell(&h, "time step")) * 1e-3;
    assert!(
        shown <= target && shown > target - step_ms - 1e-3,
        "cursor at {shown} ms, scrubbed to {target} ms"
    );
    // Play moves the cursor on; Pause holds it.
    h.get_by_label("Play").click();
    h.run_steps(10);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    let paused = number(cursor(&h).trim_start_matches("cursor at t = "));
    assert!(paused > shown, "playing from {shown} ms reached {paused} ms");
    h.run_steps(10);
    assert_eq!(number(cursor(&h).trim_start_matches("cursor at t = ")), paused);
}
