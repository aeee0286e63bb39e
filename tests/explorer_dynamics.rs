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
use wheelflat::dynamics::VehicleParams;

/// The explorer on the Dynamics tab, once the track receptance it computes on opening is there.
fn dynamics_tab() -> Harness<'static, WheelflatApp> {
    let mut h = explorer(false);
    h.get_by_label("Dynamics").click();
    let start = std::time::Instant::now();
    while h.query_by_label_contains("static flexibility").is_none() {
        assert!(start.elapsed().as_secs() < 60, "no receptance");
        std::thread::sleep(std::time::Duration::from_millis(10));
        h.step();
    }
    settle(&mut h);
    h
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
    h.get_by_role_and_label(Role::SpinButton, label).set_value_accesskit(value);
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
    assert!(h.query_by_label("receptance plot").is_some());
    // Another track: its receptance is computed again.
    let before = text_of(&h.get_by_label_contains("static flexibility"));
    choose(&mut h, "Track", "ballasted track");
    let start = std::time::Instant::now();
    loop {
        h.step();
        if let Some(n) = h.query_by_label_contains("static flexibility")
            && text_of(&n) != before
        {
            break;
        }
        assert!(start.elapsed().as_secs() < 60, "no receptance of the ballasted track");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

#[test]
fn a_fast_run_fills_the_results_table() {
    let mut h = dynamics_tab();
    fast_run(&mut h);
    assert!(h.query_by_label("run done").is_some());
    assert!(h.query_by_label_contains("single wheelset on slab track, 100 km/h").is_some());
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
    let end: f64 = scrubber.accesskit_node().max_numeric_value().expect("the scrubber's range");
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
}
