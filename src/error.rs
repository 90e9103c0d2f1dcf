//! Error types of every stage of the pipeline.
//!
//! Each stage has its own enum whose variants carry what a user needs to fix the
//! problem: the case-file key, the span, the residual. [`Error`](enum@Error) wraps them so the
//! CLI can print one line and exit non-zero.

use thiserror::Error;

/// A problem with the case file: it cannot be read, parsed, or describes
/// something physically impossible. Raised before any meshing or solving.
#[derive(Debug, Error)]
pub enum CaseError {
    #[error("cannot read case file {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },
    /// TOML syntax, a wrong type, a missing or an unknown key. The message of
    /// the TOML parser names the key and the line.
    #[error("{path}: {message}")]
    Parse { path: String, message: String },
    /// A value that parses but is not acceptable (non-positive, non-finite, ...).
    #[error("{path}: key `{key}`: {reason}")]
    Invalid {
        path: String,
        key: String,
        reason: String,
    },
}

/// A numerical solve that failed to deliver a trustworthy answer.
#[derive(Debug, Error)]
pub enum SolveError {
    #[error("{what} did not converge after {iterations} iterations (residual {residual:.3e})")]
    NoConvergence {
        what: String,
        iterations: usize,
        residual: f64,
    },
    #[error("{0}")]
    Impossible(String),
}

/// A time integration that cannot start or cannot go on.
#[derive(Debug, Error)]
pub enum IntegrateError {
    #[error(
        "time step dt = {dt} s is above the stability limit {limit:.4e} s of {scheme} for this model \
         (highest frequency {omega_max:.4e} rad/s); use dt <= {limit:.4e} s or an implicit scheme"
    )]
    TimeStepTooLarge {
        scheme: &'static str,
        dt: f64,
        limit: f64,
        omega_max: f64,
    },
    #[error(
        "time step dt = {dt} s (solver.dt) gives fewer than {steps} steps per period of mode \
         {mode} ({omega:.4e} rad/s, the highest of the modes computed for the run), so its \
         motion would be aliased; use dt <= {limit:.4e} s"
    )]
    TimeStepTooCoarse {
        dt: f64,
        limit: f64,
        /// 1-based.
        mode: usize,
        omega: f64,
        steps: usize,
    },
    #[error("the run diverged at t = {t} s: {cause}")]
    Diverged { t: f64, cause: String },
    #[error(
        "{scheme} did not converge at t = {t} s after {iterations} iterations \
         (increment {increment:.3e} m); reduce dt"
    )]
    NoConvergence {
        scheme: &'static str,
        t: f64,
        iterations: usize,
        increment: f64,
    },
    #[error(transparent)]
    Solve(#[from] SolveError),
}

/// Any error of gallop.
#[derive(Debug, Error)]
pub enum Error {
    #[error(transparent)]
    Case(#[from] CaseError),
    #[error(transparent)]
    Solve(#[from] SolveError),
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// Writing a result failed while or after the work ran (a full disk).
    #[error("{0}")]
    Output(String),
    /// An output path the user gave that cannot be used (a missing folder,
    /// a directory, the input file itself, an extension no writer takes),
    /// found before any work starts.
    #[error("{0}")]
    OutputPath(String),
    /// Invalid parameters of a thesis reproduction.
    #[error(transparent)]
    Thesis(#[from] crate::thesis::ThesisError),
    /// Command-line arguments that do not fit together.
    #[error("{0}")]
    Usage(String),
    /// The user interrupted the command (Ctrl-C); the text says what was
    /// kept (empty when a library loop stopped and the caller adds it).
    #[error("interrupted by the user (Ctrl-C){}", if .0.is_empty() { String::new() } else { format!("; {}", .0) })]
    Interrupted(String),
    /// A failure with the likely cause found in the input (a unit slip,
    /// [`crate::model::plausibility`]).
    #[error("{error}; likely cause: {hint}")]
    Hinted { error: Box<Error>, hint: String },
    /// A run that stopped before its end; what it wrote is marked incomplete.
    #[error("{0} (results written so far are marked incomplete)")]
    RunFailed(String),
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
