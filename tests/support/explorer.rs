//! Driving the explorer in tests: building it, and waiting for its background work.

use egui_kittest::Harness;
use std::time::{Duration, Instant};
use wheelflat::app::WheelflatApp;

/// The explorer at its default size, dialogs off, the live impact force off (its runs would compete
/// with the work under test; tests/explorer_live.rs tests it); with `wgpu`, rendered on the software
/// adapter.
pub fn explorer(wgpu: bool) -> Harness<'static, WheelflatApp> {
    let mut harness = explorer_live(wgpu);
    harness.state_mut().session.settings.live = false;
    if let Some(live) = harness.state().live_runner() {
        live.stop();
    }
    harness.run();
    harness
}

/// [`explorer`] with the live impact force on, as the explorer starts.
pub fn explorer_live(wgpu: bool) -> Harness<'static, WheelflatApp> {
    let builder = Harness::builder().with_size([1400.0, 900.0]);
    let builder = if wgpu { builder.wgpu() } else { builder };
    let mut harness = builder.build_eframe(|cc| WheelflatApp::new(cc));
    harness.state_mut().session.dialogs = false;
    harness.run();
    harness
}

/// Steps until the background jobs are done (they run on real threads). The first step delivers the
/// click that starts the job.
pub fn wait_for_jobs(harness: &mut Harness<'_, WheelflatApp>) {
    harness.step();
    let start = Instant::now();
    while harness.state().session.jobs.busy() {
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "background job did not finish"
        );
        std::thread::sleep(Duration::from_millis(5));
        harness.step();
    }
    harness.run();
}

/// Steps until the status bar says something containing `text`, and returns it.
pub fn wait_for_notice(harness: &mut Harness<'_, WheelflatApp>, text: &str) -> String {
    let start = Instant::now();
    loop {
        harness.step();
        if let Some(n) = &harness.state().session.notice
            && n.text.contains(text)
        {
            return n.text.clone();
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no '{text}': {:?}",
            harness.state().session.notice
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}
