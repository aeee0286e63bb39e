//! Work off the UI thread: file dialogs, loading, saving and exports run on worker threads and send
//! their outcome back; the UI polls once a frame and never waits. Long computations report progress and
//! stop when cancelled.

use std::path::PathBuf;
use std::sync::Arc;

pub use crate::dynamics::Control;
use std::sync::mpsc::{Receiver, Sender, channel};

/// What a finished job reports.
#[derive(Debug)]
// A preset is large, but outcomes are few (one per finished job) and moved once: boxing buys nothing.
#[allow(clippy::large_enum_variant)]
pub enum Outcome {
    /// A file was written.
    Wrote(PathBuf),
    /// A preset was read and validated.
    PresetLoaded(Box<crate::io::preset::Preset>, PathBuf),
    /// A file dialog returned a path for `purpose`.
    Picked { purpose: PathPurpose, path: PathBuf },
    /// The user closed a dialog without choosing.
    Cancelled,
    /// The job failed; the message names what and where.
    Failed(String),
}

/// Which path field a dialog fills.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathPurpose {
    PresetLoad,
    PresetSave,
    Export,
}

pub struct Jobs {
    tx: Sender<Outcome>,
    rx: Receiver<Outcome>,
    running: usize,
    ctx: Option<egui::Context>,
}

impl Default for Jobs {
    fn default() -> Self {
        let (tx, rx) = channel();
        Self {
            tx,
            rx,
            running: 0,
            ctx: None,
        }
    }
}

impl Jobs {
    /// The context to wake when a job finishes.
    pub fn set_context(&mut self, ctx: &egui::Context) {
        self.ctx = Some(ctx.clone());
    }

    /// A handle that answers one pending job from anywhere (a thread, a renderer callback). If it is
    /// dropped unanswered, the job reports that it ended without an answer, so nothing waits forever.
    pub fn reply(&mut self) -> Reply {
        self.running += 1;
        Reply {
            tx: self.tx.clone(),
            ctx: self.ctx.clone(),
            sent: false,
        }
    }

    /// Runs `work` on a new thread.
    pub fn spawn(&mut self, name: &str, work: impl FnOnce() -> Outcome + Send + 'static) {
        let reply = self.reply();
        let spawned = std::thread::Builder::new()
            .name(format!("wheelflat {name}"))
            .spawn(move || {
                let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work))
                    .unwrap_or_else(|_| Outcome::Failed("internal error in a background job".to_string()));
                reply.send(outcome);
            });
        // If the thread could not start, the reply it owned was dropped unanswered and reports that.
        if let Err(e) = spawned {
            eprintln!("cannot start {name}: {e}");
        }
    }

    /// Outcomes that arrived since the last poll.
    pub fn poll(&mut self) -> Vec<Outcome> {
        let done: Vec<Outcome> = self.rx.try_iter().collect();
        self.running = self.running.saturating_sub(done.len());
        done
    }

    pub fn busy(&self) -> bool {
        self.running > 0
    }
}

pub struct Reply {
    tx: Sender<Outcome>,
    ctx: Option<egui::Context>,
    sent: bool,
}

impl Reply {
    pub fn send(mut self, outcome: Outcome) {
        self.deliver(outcome);
    }

    fn deliver(&mut self, outcome: Outcome) {
        self.sent = true;
        let _ = self.tx.send(outcome);
        if let Some(ctx) = &self.ctx {
            ctx.request_repaint();
        }
    }
}

impl Drop for Reply {
    fn drop(&mut self) {
        if !self.sent {
            self.deliver(Outcome::Failed("a background job ended without an answer".to_string()));
        }
    }
}

/// One background computation with a typed result, for a panel that owns its work (loading files,
/// reconstructing, a dynamics run). The work gets a [`Control`] to report progress and to see a cancel.
/// Starting again cancels the computation still running and drops its result unseen; a panic in the
/// work arrives as an error, never as silence.
pub struct Task<T> {
    rx: Option<Receiver<Result<T, String>>>,
    control: Option<Arc<Control>>,
}

impl<T> Default for Task<T> {
    fn default() -> Self {
        Self {
            rx: None,
            control: None,
        }
    }
}

impl<T: Send + 'static> Task<T> {
    /// Starts `work`, which neither reports progress nor looks at a cancel, on a new thread.
    pub fn start(&mut self, ctx: &egui::Context, work: impl FnOnce() -> T + Send + 'static) {
        self.start_controlled(ctx, move |_| work());
    }

    /// Starts `work` on a new thread with its own [`Control`]; the computation still running from an
    /// earlier start is cancelled and its result is never delivered.
    pub fn start_controlled(&mut self, ctx: &egui::Context, work: impl FnOnce(&Control) -> T + Send + 'static) {
        self.cancel();
        let control = Arc::new(Control::default());
        let (tx, rx) = channel();
        let wake = ctx.clone();
        let failed = tx.clone();
        let shared = Arc::clone(&control);
        let spawned = std::thread::Builder::new()
            .name("wheelflat task".into())
            .spawn(move || {
                let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&shared)))
                    .map_err(|_| "internal error in a background task".to_string());
                let _ = tx.send(result);
                wake.request_repaint();
            });
        if let Err(e) = spawned {
            let _ = failed.send(Err(format!("cannot start a background task: {e}")));
        }
        self.rx = Some(rx);
        self.control = Some(control);
    }

    /// The result, once it is there.
    pub fn poll(&mut self) -> Option<Result<T, String>> {
        let result = self.rx.as_ref()?.try_recv();
        match result {
            Ok(value) => {
                self.finish();
                Some(value)
            }
            Err(std::sync::mpsc::TryRecvError::Empty) => None,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                self.finish();
                Some(Err("a background task ended without an answer".into()))
            }
        }
    }

    fn finish(&mut self) {
        self.rx = None;
        self.control = None;
    }
}

impl<T> Task<T> {
    pub fn busy(&self) -> bool {
        self.rx.is_some()
    }

    /// Fraction done of the running computation, 0 … 1; None when nothing runs.
    pub fn progress(&self) -> Option<f64> {
        self.control.as_ref().map(|c| c.progress())
    }

    /// Asks the running computation to stop. Its answer (for work that honours the cancel, usually an
    /// error saying so) still arrives through [`Task::poll`].
    pub fn cancel(&self) {
        if let Some(c) = &self.control {
            c.cancel();
        }
    }

    /// True once [`Task::cancel`] was called on the running computation.
    pub fn cancelling(&self) -> bool {
        self.control.as_ref().is_some_and(|c| c.is_cancelled())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    /// Polls until the task answers (the work runs on a real thread).
    fn wait<T: Send + 'static>(task: &mut Task<T>) -> Result<T, String> {
        let start = Instant::now();
        loop {
            if let Some(result) = task.poll() {
                return result;
            }
            assert!(start.elapsed() < Duration::from_secs(10), "the task did not answer");
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    /// Work that reports half done and waits for a cancel (at most 10 s); true if it saw one.
    fn until_cancelled(control: &Control) -> bool {
        control.set_progress(0.5);
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(10) {
            if control.is_cancelled() {
                return true;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        false
    }

    #[test]
    fn cancel_is_seen_by_the_work_and_progress_by_the_watcher() {
        let ctx = egui::Context::default();
        let mut task = Task::default();
        task.start_controlled(&ctx, until_cancelled);
        let start = Instant::now();
        while task.progress() != Some(0.5) {
            assert!(start.elapsed() < Duration::from_secs(10), "no progress seen");
            std::thread::sleep(Duration::from_millis(1));
        }
        assert!(task.busy() && !task.cancelling());
        task.cancel();
        assert!(task.cancelling());
        assert_eq!(wait(&mut task), Ok(true));
        assert!(!task.busy() && task.progress().is_none());
    }

    #[test]
    fn a_superseded_result_is_never_delivered() {
        let ctx = egui::Context::default();
        let mut task = Task::default();
        let saw_cancel = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&saw_cancel);
        task.start_controlled(&ctx, move |c| {
            flag.store(until_cancelled(c), Ordering::SeqCst);
            1
        });
        // The second start cancels the first, which then answers at once; the second answers later.
        task.start(&ctx, || {
            std::thread::sleep(Duration::from_millis(50));
            2
        });
        assert_eq!(wait(&mut task), Ok(2));
        assert!(
            saw_cancel.load(Ordering::SeqCst),
            "the first computation was not cancelled"
        );
        std::thread::sleep(Duration::from_millis(20));
        assert!(task.poll().is_none(), "a second answer arrived");
    }

    #[test]
    fn a_panic_arrives_as_an_error() {
        let ctx = egui::Context::default();
        let mut task: Task<u32> = Task::default();
        task.start(&ctx, || panic!("broken work"));
        let result = wait(&mut task);
        assert!(
            result.as_ref().is_err_and(|e| e.contains("internal error")),
            "{result:?}"
        );
    }
}
