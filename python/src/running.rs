//! Running a long job (training, a search) off the Python thread: the GIL is released while it
//! runs; every 0.1 s the Python thread takes the GIL back for a moment to pass progress to a
//! Python callback and to check for Ctrl-C, which stops the job at its next progress report
//! (within a second while networks train; after the closed-form fit under way, a few seconds
//! at most) and raises `KeyboardInterrupt`.
//!
//! The crates have no cancellation points of their own beyond their progress callbacks, so a
//! cancelled job is stopped by unwinding out of the next callback (`resume_unwind`, which runs
//! no panic hook and prints nothing) and caught here. The job owns everything it touches, so
//! nothing is left half-done: a model file is only written after the job returns.

use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Duration;

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;

/// How often the Python thread looks in on the job.
const POLL: Duration = Duration::from_millis(100);

/// The payload a cancelled job unwinds with.
struct Cancelled;

/// What a running job reports, and whether it should stop.
#[derive(Debug, Default)]
pub struct Tracker {
    done: AtomicUsize,
    total: AtomicUsize,
    best: Mutex<Option<f64>>,
    cancel: AtomicBool,
    finished: AtomicBool,
}

impl Tracker {
    /// Records progress: `done` of `total` units of work, and the best score so far.
    pub fn report(&self, done: usize, total: usize, best: Option<f64>) {
        self.done.store(done, Ordering::Relaxed);
        self.total.store(total, Ordering::Relaxed);
        if let Some(b) = best.filter(|b| b.is_finite()) {
            if let Ok(mut slot) = self.best.lock() {
                *slot = Some(b);
            }
        }
        self.check();
    }

    /// Whether the job was cancelled (for the crates' `stop` hooks).
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Unwinds out of the job if it was cancelled; called from the crates' callbacks.
    pub fn check(&self) {
        if self.cancelled() {
            resume_unwind(Box::new(Cancelled));
        }
    }

    fn snapshot(&self) -> (usize, usize, Option<f64>) {
        let best = self.best.lock().ok().and_then(|b| *b);
        (
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
            best,
        )
    }
}

/// Runs `job` on another thread with the GIL released, calling `progress(done, total, best)`
/// on the Python thread as it goes; Ctrl-C (or an exception raised by `progress`) stops the job
/// and is raised once it has stopped.
pub fn run_interruptibly<T: Send>(
    py: Python<'_>,
    tracker: &Tracker,
    progress: Option<&Bound<'_, PyAny>>,
    job: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let result = catch_unwind(AssertUnwindSafe(job));
            tracker.finished.store(true, Ordering::Release);
            result
        });
        let mut raised: Option<PyErr> = None;
        loop {
            py.detach(|| {
                let mut waited = Duration::ZERO;
                while waited < POLL && !tracker.finished.load(Ordering::Acquire) {
                    std::thread::sleep(Duration::from_millis(5));
                    waited += Duration::from_millis(5);
                }
            });
            let finished = tracker.finished.load(Ordering::Acquire);
            if raised.is_none() {
                let (done, total, best) = tracker.snapshot();
                let step = match progress {
                    Some(callback) => callback.call1((done, total, best)).map(drop),
                    None => Ok(()),
                };
                if let Err(e) = step.and_then(|()| py.check_signals()) {
                    tracker.cancel.store(true, Ordering::Relaxed);
                    raised = Some(e);
                }
            }
            if finished {
                break;
            }
        }
        let outcome = py.detach(|| worker.join());
        if let Some(e) = raised {
            return Err(e);
        }
        match outcome {
            Ok(Ok(value)) => Ok(value),
            Ok(Err(payload)) if payload.is::<Cancelled>() => Err(PyKeyboardInterrupt::new_err(())),
            Ok(Err(payload)) | Err(payload) => Err(PyRuntimeError::new_err(format!(
                "eqln: internal error: {}",
                panic_text(&payload)
            ))),
        }
    })
}

fn panic_text(payload: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}
