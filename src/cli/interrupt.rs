//! Ctrl-C (SIGINT) for every command, through one handler installed before
//! the command starts.
//!
//! `run` and `sweep` take the [`stop_flag`]: the first Ctrl-C sets it, they
//! stop at their next sample or case, keep what they have (files marked
//! incomplete, the table with the cases not run) and return
//! [`Error::Interrupted`](crate::error::Error::Interrupted). Every other
//! command, and a second Ctrl-C, ends the process at once with a one-line
//! message. Either way the exit status is [`EXIT_INTERRUPTED`].

use std::sync::atomic::{AtomicBool, Ordering};

/// Exit status after Ctrl-C: 128 + SIGINT, as shells report a process the
/// signal ended.
pub const EXIT_INTERRUPTED: u8 = 130;

/// Whether the running command polls [`REQUESTED`].
static COOPERATIVE: AtomicBool = AtomicBool::new(false);
/// Set by the first Ctrl-C of a cooperative command.
static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Installs the handler; call once, before the command starts.
pub fn install() {
    // Fails only when a handler is already installed (a second call).
    let _ = ctrlc::set_handler(on_interrupt);
}

/// The flag a command that can stop cleanly polls; from this call on, the
/// first Ctrl-C only sets it.
pub fn stop_flag() -> &'static AtomicBool {
    COOPERATIVE.store(true, Ordering::SeqCst);
    &REQUESTED
}

/// Sets the flag [`stop_flag`] returns, as a first Ctrl-C does: for a host
/// that catches the interrupt itself (the Python module, whose interpreter
/// owns SIGINT).
pub fn request_stop() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Clears the flag, so that the next command of a long-lived host (the
/// Python module) starts unstopped.
pub fn clear_stop() {
    REQUESTED.store(false, Ordering::SeqCst);
}

fn on_interrupt() {
    let cooperative = COOPERATIVE.load(Ordering::SeqCst);
    if cooperative && !REQUESTED.swap(true, Ordering::SeqCst) {
        return;
    }
    let kept = if cooperative {
        "a second Ctrl-C stops at once; files written so far are incomplete"
    } else {
        "stopped at once, no result written"
    };
    eprintln!("gallop: interrupted by the user (Ctrl-C); {kept}");
    std::process::exit(i32::from(EXIT_INTERRUPTED));
}
