//! Long calls that Ctrl-C stops: the work runs on a worker thread with the GIL released
//! while the calling thread checks for Python signals, and a signal sets the cancellation
//! flag that bike-core's loops read.

use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// How often the calling thread looks for signals while the work runs.
const POLL: Duration = Duration::from_millis(20);

/// Run `work` with a cancellation flag. The calling thread releases the GIL and, every
/// 20 ms, runs the Python signal handlers (`PyErr_CheckSignals`); the first exception they
/// raise (`KeyboardInterrupt` for Ctrl-C) sets the flag. Returns the work's result and that
/// exception, if any: a caller either raises it or, like `simulate`, returns the partial
/// result the work made of the flag.
pub fn run<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> T + Send,
) -> (T, Option<PyErr>) {
    let cancel = AtomicBool::new(false);
    // Set by the worker before it wakes the caller: the thread itself finishes a moment
    // later, and waiting for `is_finished` would let the caller park again for a whole
    // poll interval (20 ms added to most calls).
    let done = AtomicBool::new(false);
    let caller = std::thread::current();
    let mut signal = None;
    let result = std::thread::scope(|s| {
        let worker = s.spawn(|| {
            let out = work(&cancel);
            done.store(true, Ordering::Release);
            caller.unpark();
            out
        });
        while !done.load(Ordering::Acquire) {
            py.detach(|| std::thread::park_timeout(POLL));
            if signal.is_none() && !done.load(Ordering::Acquire) {
                if let Err(e) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    signal = Some(e);
                }
            }
        }
        worker.join()
    });
    match result {
        Ok(value) => (value, signal),
        Err(panic) => std::panic::resume_unwind(panic),
    }
}

/// [`run`] for work whose interruption is an error: the signal's exception is raised in
/// place of the result (which is then `bike_core::BikeError::Interrupted` or partial).
pub fn raising<T: Send>(py: Python<'_>, work: impl FnOnce(&AtomicBool) -> T + Send) -> PyResult<T> {
    match run(py, work) {
        (_, Some(e)) => Err(e),
        (value, None) => Ok(value),
    }
}
