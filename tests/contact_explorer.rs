//! The Contact workspace driven through the explorer's UI.

mod support;

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use std::time::{Duration, Instant};
use support::explorer::explorer;
use wheelflat::app::WheelflatApp;

/// Steps until a label containing `text` is shown (the contact work runs on its own thread).
fn wait_for_label(h: &mut Harness<'_, WheelflatApp>, text: &str) -> String {
    let start = Instant::now();
    loop {
        h.step();
        if let Some(node) = h.query_by_label_contains(text) {
            let n = node.accesskit_node();
            return n.label().or_else(|| n.value()).unwrap_or_default();
        }
        assert!(start.elapsed() < Duration::from_secs(60), "no label with '{text}'");
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn contact_tab_shows_the_contact_the_conicity_and_the_jump() {
    let mut h = explorer(false);
    h.get_by_label("Contact").click();
    // The tab repaints while its worker runs: step, do not run to a settled state.
    h.step();
    let summary = wait_for_label(&mut h, "lateral 0 mm");
    assert!(summary.contains("Δr = 0.0000 mm"), "{summary}");
    let line = wait_for_label(&mut h, "equivalent conicity");
    // The default flat is new (β = 1): the 0.6 mm flat still moves the contact at 10 µm.
    assert!(line.contains("jump: steps"), "{line}");

    h.get_by_role_and_label(egui::accesskit::Role::Slider, "lateral displacement")
        .set_value_accesskit(3.0);
    let summary = wait_for_label(&mut h, "lateral 3 mm");
    let dr: f64 = summary
        .split("Δr = ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse().ok())
        .expect("a Δr in the summary");
    assert!(
        dr > 0.0,
        "moved toward the right flange, the right wheel rolls on a larger radius: {summary}"
    );

    // A tolerance larger than the flat's depth: no jump.
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "search tolerance")
        .set_value_accesskit(100.0);
    wait_for_label(&mut h, "jump: none");
}
