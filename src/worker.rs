//! Work off the caller's thread, one way for every face: a computation runs on its own named thread with
//! a [`Control`] (progress and cancel), a panic in it arrives as an error message rather than as silence,
//! and a [`Worker`] keeps only the newest of the computations it started ("latest request wins").

use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

/// Progress and cancel, shared between a computation and whoever watches it.
#[derive(Default, Debug)]
pub struct Control {
    cancelled: AtomicBool,
    progress_bits: AtomicU64,
}

impl Control {
    pub fn cancel(&self) {
        self.cancelled.store(true, Ordering::Relaxed);
    }
    pub fn is_cancelled(&self) -> bool {
        self.cancelled.load(Ordering::Relaxed)
    }
    /// Fraction done, 0 … 1.
    pub fn progress(&self) -> f64 {
        f64::from_bits(self.progress_bits.load(Ordering::Relaxed))
    }
    pub fn set_progress(&self, fraction: f64) {
        self.progress_bits
            .store(fraction.clamp(0.0, 1.0).to_bits(), Ordering::Relaxed);
    }
}

/// Runs `work`, turning a panic into an error that names `what` and the panic's message.
pub fn catch<T>(what: &str, work: impl FnOnce() -> T) -> Result<T, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)).map_err(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned());
        match message {
            Some(m) => format!("internal error in {what}: {m}"),
            None => format!("internal error in {what}"),
        }
    })
}

/// Runs `work` on a new thread named after `what`; `done` gets its result, or its panic as an error, on
/// that thread. If no thread can start, `done` gets that error at once on this one.
pub fn spawn<T: 'static>(
    what: &str,
    control: Arc<Control>,
    work: impl FnOnce(&Control) -> T + Send + 'static,
    done: impl FnOnce(Result<T, String>) + Send + 'static,
) {
    // `done` is needed on whichever side of the spawn ends up calling it.
    let done = Arc::new(Mutex::new(Some(done)));
    let answer = Arc::clone(&done);
    let name = what.to_string();
    let spawned = std::thread::Builder::new()
        .name(format!("wheelflat {what}"))
        .spawn(move || {
            let result = catch(&name, || work(&control));
            if let Some(done) = lock(&answer).take() {
                done(result);
            }
        });
    if let Err(e) = spawned
        && let Some(done) = lock(&done).take()
    {
        done(Err(format!("cannot start {what}: {e}")));
    }
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Called from a worker thread when its answer is there (e.g. to wake a UI).
pub type Wake = Arc<dyn Fn() + Send + Sync>;

/// One started computation: its control and the slot its answer arrives in.
struct Job<T> {
    control: Arc<Control>,
    answer: Arc<Mutex<Option<Result<T, String>>>>,
}

/// Keeps one computation of a kind: [`Worker::start`] cancels the one still running and drops its answer
/// unseen, so only the newest request's answer is ever delivered.
pub struct Worker<T> {
    what: String,
    job: Option<Job<T>>,
    /// Threads started here that have not ended, superseded ones included.
    alive: Arc<AtomicUsize>,
    started: usize,
}

/// Counts a thread as alive until it ends, however it ends.
struct Alive(Arc<AtomicUsize>);

impl Drop for Alive {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

impl<T> Worker<T> {
    /// A worker for computations described as `what` in its thread's name and its errors.
    pub fn new(what: &str) -> Self {
        Self {
            what: what.to_string(),
            job: None,
            alive: Arc::new(AtomicUsize::new(0)),
            started: 0,
        }
    }

    /// A computation was started and its answer not yet taken by [`Worker::poll`].
    pub fn busy(&self) -> bool {
        self.job.is_some()
    }

    /// The newest computation has answered (its answer waits for [`Worker::poll`]).
    pub fn finished(&self) -> bool {
        self.job.as_ref().is_some_and(|j| lock(&j.answer).is_some())
    }

    /// The error the newest computation ended with (a panic, or a thread that did not start), before it
    /// is taken by [`Worker::poll`].
    pub fn failure(&self) -> Option<String> {
        match &*lock(&self.job.as_ref()?.answer) {
            Some(Err(e)) => Some(e.clone()),
            _ => None,
        }
    }

    /// Fraction done of the newest computation, 0 … 1; None when nothing was started.
    pub fn progress(&self) -> Option<f64> {
        self.job.as_ref().map(|j| j.control.progress())
    }

    /// Asks the newest computation to stop. Its answer (for work that honours the cancel, usually an
    /// error saying so) still arrives through [`Worker::poll`].
    pub fn cancel(&self) {
        if let Some(j) = &self.job {
            j.control.cancel();
        }
    }

    /// True once [`Worker::cancel`] was called on the newest computation.
    pub fn cancelling(&self) -> bool {
        self.job.as_ref().is_some_and(|j| j.control.is_cancelled())
    }

    /// Threads started here that have not ended, superseded ones included.
    pub fn alive(&self) -> usize {
        self.alive.load(Ordering::SeqCst)
    }

    /// Computations started so far.
    pub fn started(&self) -> usize {
        self.started
    }

    /// The newest computation's answer, once it is there; taking it leaves the worker idle.
    pub fn poll(&mut self) -> Option<Result<T, String>> {
        let answer = lock(&self.job.as_ref()?.answer).take();
        if answer.is_some() {
            self.job = None;
        }
        answer
    }
}

impl<T: Send + 'static> Worker<T> {
    /// Starts `work` on a new thread with its own [`Control`], after cancelling the computation still
    /// running (whose answer is never delivered); `wake` is called on the thread once the answer is there.
    pub fn start(&mut self, wake: Wake, work: impl FnOnce(&Control) -> T + Send + 'static) {
        self.cancel();
        let control = Arc::new(Control::default());
        let answer = Arc::new(Mutex::new(None));
        let slot = Arc::clone(&answer);
        self.alive.fetch_add(1, Ordering::SeqCst);
        let alive = Alive(Arc::clone(&self.alive));
        let work = move |c: &Control| {
            let _alive = alive;
            work(c)
        };
        spawn(&self.what, Arc::clone(&control), work, move |result| {
            *lock(&slot) = Some(result);
            wake();
        });
        self.started += 1;
        self.job = Some(Job { control, answer });
    }
}

impl<T> Drop for Worker<T> {
    fn drop(&mut self) {
        self.cancel();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    fn nothing() -> Wake {
        Arc::new(|| {})
    }

    /// Polls until the worker answers (the work runs on a real thread).
    fn wait<T: Send + 'static>(worker: &mut Worker<T>) -> Result<T, String> {
        let start = Instant::now();
        loop {
            if let Some(result) = worker.poll() {
                return result;
            }
            assert!(start.elapsed() < Duration::from_secs(10), "the worker did not answer");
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
    fn a_panicking_job_reports_its_panic_as_an_error() {
        let mut worker: Worker<u32> = Worker::new("the test job");
        worker.start(nothing(), |_| panic!("broken work {}", 7));
        let start = Instant::now();
        while !worker.finished() {
            assert!(start.elapsed() < Duration::from_secs(10), "no answer");
            std::thread::sleep(Duration::from_millis(2));
        }
        let expected = "internal error in the test job: broken work 7";
        assert_eq!(worker.failure().as_deref(), Some(expected));
        assert_eq!(wait(&mut worker), Err(expected.to_string()));
        assert!(!worker.busy());
    }

    #[test]
    fn cancel_stops_a_job_and_progress_is_seen_meanwhile() {
        let mut worker = Worker::new("the test job");
        worker.start(nothing(), until_cancelled);
        let start = Instant::now();
        while worker.progress() != Some(0.5) {
            assert!(start.elapsed() < Duration::from_secs(10), "no progress seen");
            std::thread::sleep(Duration::from_millis(1));
        }
        assert!(worker.busy() && !worker.cancelling());
        worker.cancel();
        assert!(worker.cancelling());
        // The work returns true only if it saw the cancel before its 10 s ran out.
        assert_eq!(wait(&mut worker), Ok(true));
        assert!(!worker.busy() && worker.progress().is_none());
        let start = Instant::now();
        while worker.alive() > 0 {
            assert!(start.elapsed() < Duration::from_secs(10), "the thread did not end");
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    #[test]
    fn a_newer_request_supersedes_an_older_one() {
        let mut worker = Worker::new("the test job");
        let (first_saw_cancel, flag) = {
            let f = Arc::new(AtomicBool::new(false));
            (Arc::clone(&f), f)
        };
        worker.start(nothing(), move |c| {
            flag.store(until_cancelled(c), Ordering::SeqCst);
            1
        });
        // The second start cancels the first, which then answers at once; the second answers later.
        worker.start(nothing(), |_| {
            std::thread::sleep(Duration::from_millis(50));
            2
        });
        assert_eq!(wait(&mut worker), Ok(2));
        let start = Instant::now();
        while worker.alive() > 0 {
            assert!(start.elapsed() < Duration::from_secs(10), "a thread did not end");
            std::thread::sleep(Duration::from_millis(1));
        }
        assert!(
            first_saw_cancel.load(Ordering::SeqCst),
            "the first job was not cancelled"
        );
        assert!(worker.poll().is_none(), "a second answer arrived");
        assert_eq!(worker.started(), 2);
    }

    #[test]
    fn spawn_answers_once_with_the_result() {
        let (tx, rx) = std::sync::mpsc::channel();
        spawn("the test job", Arc::default(), |_| 3 + 4, move |r| tx.send(r).unwrap());
        assert_eq!(rx.recv_timeout(Duration::from_secs(10)), Ok(Ok(7)));
        assert!(rx.recv_timeout(Duration::from_millis(20)).is_err(), "a second answer");
    }
}
