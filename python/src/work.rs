//! Long calls: off the interpreter's lock, stoppable by Ctrl-C.
//!
//! The work runs on a scoped thread while the calling (main) thread,
//! detached from the interpreter, waits for it and lets Python run its
//! signal handlers every [`POLL`]. A KeyboardInterrupt there sets the
//! crate's stop flag (`gallop::cli::interrupt`, the flag the CLI's first
//! Ctrl-C sets): a run stops at its next sample, a sweep skips the cases
//! not started; the call then raises KeyboardInterrupt. Work that does not
//! poll the flag (statics, modes, a stability scan) runs to its end first.

use crate::errors::to_py;
use gallop::cli::interrupt;
use pyo3::prelude::*;
use std::sync::mpsc;
use std::time::Duration;

/// How often the waiting thread lets Python look at its signals.
const POLL: Duration = Duration::from_millis(50);

/// `work()` with the interpreter's lock released; its error as a Python
/// exception, a Ctrl-C during it as KeyboardInterrupt.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> gallop::Result<T> + Send,
) -> PyResult<T> {
    interrupt::clear_stop();
    let (result, signal) = py.detach(|| {
        std::thread::scope(|scope| {
            let (done, finished) = mpsc::channel();
            let worker = scope.spawn(move || {
                let out = work();
                // The receiver outlives the scope's threads.
                let _ = done.send(());
                out
            });
            let mut signal = None;
            while let Err(mpsc::RecvTimeoutError::Timeout) = finished.recv_timeout(POLL) {
                if signal.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        interrupt::request_stop();
                        signal = Some(e);
                    }
                }
            }
            (worker.join(), signal)
        })
    });
    interrupt::clear_stop();
    let result = result.map_err(|panic| {
        let what = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        pyo3::exceptions::PyRuntimeError::new_err(format!("gallop panicked: {what}"))
    })?;
    match (result, signal) {
        (_, Some(e)) => Err(e),
        (Ok(v), None) => Ok(v),
        (Err(e), None) => Err(to_py(e)),
    }
}
