//! Error types of every stage of the pipeline.
//!
//! Each stage has its own enum whose variants carry what a user needs to fix the
//! problem: the case-file key, the span, the residual. [`Error`](enum@Error) wraps them so the
//! CLI can print one line and exit non-zero.

use std::path::PathBuf;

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
    Parse {
        path: String,
        message: String,
        /// The key path the message names (`conductor.ea`), when there is one.
        key: Option<String>,
    },
    /// A value that parses but is not acceptable (non-positive, non-finite, ...).
    #[error("{path}: key `{key}`: {reason}")]
    Invalid {
        path: String,
        key: String,
        reason: String,
    },
}

impl CaseError {
    /// The key path (`conductor.ea`, `support[2].x`) the error is about;
    /// `None` for an unreadable file or a syntax error outside any key.
    pub fn key(&self) -> Option<&str> {
        match self {
            CaseError::Read { .. } => None,
            CaseError::Parse { key, .. } => key.as_deref(),
            CaseError::Invalid { key, .. } => Some(key),
        }
    }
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
    /// A factorisation found a matrix that must be positive definite not so.
    #[error("{matrix} is not positive definite (a DOF without stiffness or mass?)")]
    NotPositiveDefinite { matrix: String },
    /// The stability scan's Ritz-projected mass or stiffness (`matrix`) is
    /// not positive definite.
    #[error("the projected {matrix} matrix is not positive definite")]
    ProjectedNotPositiveDefinite { matrix: &'static str },
    #[error("the low-rank damping term gives a capacitance matrix that is not positive definite")]
    CapacitanceNotPositiveDefinite,
    /// The sparse Cholesky's symbolic analysis of `matrix` failed.
    #[error("sparse factorisation of {matrix}: {cause:?}")]
    SparseAnalysis {
        matrix: String,
        cause: faer::sparse::FaerError,
    },
    /// A refactorisation given values outside the pattern it was built for.
    #[error("{matrix}: couplings outside the blocks it was factorised with")]
    PatternChanged { matrix: String },
    /// A dense eigensolver (`problem`) that did not converge.
    #[error("{problem}: {cause:?}")]
    Eigensolver {
        problem: &'static str,
        cause: faer::linalg::evd::EvdError,
    },
    #[error("the model has no stiffness: no natural frequency to limit the step")]
    NoStiffness,
    #[error("K - sigma M is singular at sigma = {sigma:e}")]
    SingularShift { sigma: f64 },
    #[error("the shift must be finite and not positive, got {shift}")]
    InvalidShift { shift: f64 },
    #[error("cannot compute {count} modes of a model with {dofs} DOFs (ask for 1 to {dofs})")]
    ModeCount { count: usize, dofs: usize },
    #[error("cannot follow {modes} modes on a basis of {basis} (the model has {dofs} DOFs)")]
    ModesExceedBasis {
        modes: usize,
        basis: usize,
        dofs: usize,
    },
    #[error("only {found} of the {requested} requested modes have finite frequency")]
    TooFewFiniteModes { found: usize, requested: usize },
    #[error(
        "the Lanczos basis of {vectors} vectors of {dofs} DOFs needs {:.1} GB, which cannot \
         be allocated: fewer elements or a smaller basis",
        (.dofs * .vectors * 8) as f64 / 1e9
    )]
    BasisTooLarge { vectors: usize, dofs: usize },
    /// `span` is 1-based.
    #[error("span {span}: the clamps do not follow each other along the line")]
    ClampsOutOfOrder { span: usize },
    #[error(
        "section equilibrium: the strings would swing past horizontal; the unstretched lengths \
         cannot hang between these supports"
    )]
    StringsPastHorizontal,
    #[error("singular Jacobian in the section solve")]
    SingularSectionJacobian,
    /// `span` is 1-based; `strain` and `limit` are T/EA (dimensionless).
    #[error(
        "span {span}: the maximum tension {tension:.6e} N strains the conductor by {:.3} % \
         (T/EA), beyond the {} % any conductor survives; check conductor.ea and [tension]",
        100.0 * .strain,
        100.0 * .limit
    )]
    Overstrained {
        span: usize,
        tension: f64,
        strain: f64,
        limit: f64,
    },
    /// No horizontal tension of `what` (a span) hangs it with mid-span sag
    /// `sag` (m); `cause` is the tension's own failure, if any.
    #[error(
        "{what}: no horizontal tension gives a mid-span sag of {sag} m{}",
        .cause.as_ref().map_or_else(String::new, |e| format!(" ({e})"))
    )]
    NoSagTension {
        what: String,
        sag: f64,
        cause: Option<Box<SolveError>>,
    },
    /// `error`, explained by strings in compression at the static state:
    /// `strings` holds (1-based support, static axial force in N) of each;
    /// `remedy` says what would model it.
    #[error(
        "{error}: the string of support {} is in compression at the static state (uplift), and \
         the linear model's pendulum takes that as a negative stiffness; {remedy}",
        .strings.iter().map(|(s, n)| format!("{s} ({:.1} kN)", n / 1e3)).collect::<Vec<_>>().join(", ")
    )]
    Uplift {
        error: Box<Error>,
        strings: Vec<(usize, f64)>,
        remedy: &'static str,
    },
    /// A failure at one mean wind speed (m/s) of a scan.
    #[error("at the mean wind speed {speed} m/s: {source}")]
    AtSpeed { speed: f64, source: Box<SolveError> },
    /// The static twist has no equilibrium: its stable branch ends at load
    /// factor `reached` (static torsional divergence, docs/torsion.md
    /// "Which equilibrium") and Newton from the untwisted state does not
    /// converge either (`residual`, N·m/m, after `iterations`).
    #[error(
        "the static twist under {load} has no equilibrium: its stable branch ends at {:.1} % of \
         the load (the twist's stiffness GJ k^2 - 1/2 rho U^2 D^2 dC_M/dalpha - m_ice g e sin psi \
         reaches zero there: static torsional divergence), and Newton from the untwisted state \
         did not converge after {iterations} iterations (residual {residual:.3e} N m/m)",
        100.0 * reached
    )]
    TwistDivergence {
        load: &'static str,
        reached: f64,
        iterations: usize,
        residual: f64,
    },
    /// The static state of a bundle as subconductors (issue 24) has no
    /// equilibrium: the continuation of the subconductors' own wind loads,
    /// held by the spacers, ends at load factor `reached` (`residual`, N,
    /// the largest nodal force left there).
    #[error(
        "the bundle's statics as subconductors: the subconductors' own mean wind loads, held by \
         the spacers, have no equilibrium past {:.1} % of the load (the bundle's twist loses \
         its stiffness there: static torsional divergence; largest nodal residual {residual:.3e} N)",
        100.0 * reached
    )]
    BundleDivergence { reached: f64, residual: f64 },
}

impl SolveError {
    /// Whether this is (or wraps, at one wind speed) a static twist with no
    /// equilibrium.
    pub fn is_twist_divergence(&self) -> bool {
        match self {
            SolveError::TwistDivergence { .. } | SolveError::BundleDivergence { .. } => true,
            SolveError::AtSpeed { source, .. } => source.is_twist_divergence(),
            _ => false,
        }
    }
}

/// A time integration that cannot start or cannot go on.
#[derive(Debug, Error)]
pub enum IntegrateError {
    #[error(
        "time step dt = {dt} s (solver.dt) is above the stability limit {limit:.4e} s of {scheme} \
         for this model (highest frequency {omega_max:.4e} rad/s; damping rate {damping:.4e} 1/s \
         of the mode that sets the limit); use dt <= {limit:.4e} s or an implicit scheme"
    )]
    TimeStepTooLarge {
        scheme: &'static str,
        dt: f64,
        /// s.
        limit: f64,
        /// rad/s, the model's highest natural frequency.
        omega_max: f64,
        /// 1/s, the damping rate γ of the mode that sets `limit`
        /// (s² + γ s + ω² = 0): the fastest mode's, or the most damped
        /// one's when the elements' dashpots make it the tighter.
        damping: f64,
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

/// A result that cannot be written or read back, found while or after the
/// work ran (a full disk, a file without what a reader needs).
#[derive(Debug, Error)]
pub enum OutputError {
    /// A file-system call on `path` failed; `action` names it ("create",
    /// "write", "rename into", "remove").
    #[error("{}: cannot {action}: {source}", path.display())]
    Io {
        path: PathBuf,
        action: &'static str,
        source: std::io::Error,
    },
    /// `path` is not a folder results can be written into; `why` says what
    /// it is instead.
    #[error("output folder {} {why}", path.display())]
    NotAFolder { path: PathBuf, why: &'static str },
    /// A results file (or plot) that cannot be written or read as it should:
    /// `reason` is the writer's or reader's own account.
    #[error("{}: {reason}", path.display())]
    File { path: PathBuf, reason: String },
    /// `error` stopped a results file, which was then moved to `moved`.
    #[error("{error}; the file is left as {}", moved.display())]
    LeftAs { error: Box<Error>, moved: PathBuf },
    /// A summary that cannot be turned into JSON.
    #[error("cannot write the JSON summary: {0}")]
    Json(#[from] serde_json::Error),
    /// Mode `index` (1-based) of a result came out with a non-finite
    /// frequency or damping ratio.
    #[error("mode {index} is not finite")]
    NonFiniteMode { index: usize },
    #[error("mode {index}: the damping ratio is not finite")]
    NonFiniteDamping { index: usize },
    /// A stability scan that followed no mode has no row to report.
    #[error("the scan followed no mode")]
    NoModeFollowed,
    #[error("cannot start the thread pool: {0}")]
    ThreadPool(#[from] rayon::ThreadPoolBuildError),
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
    #[error(transparent)]
    Output(#[from] OutputError),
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
    /// [`crate::validity::plausibility`]).
    #[error("{error}; likely cause: {hint}")]
    Hinted { error: Box<Error>, hint: String },
    /// A run that stopped before its end; what it wrote is marked incomplete.
    #[error("{0} (results written so far are marked incomplete)")]
    RunFailed(String),
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_errors_format_their_data_as_the_messages_did() {
        let strained = SolveError::Overstrained {
            span: 2,
            tension: 1.5e5,
            strain: 0.0125,
            limit: 0.01,
        };
        assert_eq!(
            strained.to_string(),
            "span 2: the maximum tension 1.500000e5 N strains the conductor by 1.250 % (T/EA), \
             beyond the 1 % any conductor survives; check conductor.ea and [tension]"
        );
        let uplift = SolveError::Uplift {
            error: Box::new(SolveError::NoStiffness.into()),
            strings: vec![(2, -1234.0), (3, -50.0)],
            remedy: "a nonlinear model",
        };
        assert!(uplift
            .to_string()
            .contains("the string of support 2 (-1.2 kN), 3 (-0.1 kN) is in compression"));
        let sag = SolveError::NoSagTension {
            what: "span 1".into(),
            sag: 3.0,
            cause: Some(Box::new(SolveError::NoStiffness)),
        };
        assert!(sag.to_string().ends_with(
            "sag of 3 m (the model has no stiffness: no natural frequency to limit the step)"
        ));
        let io = OutputError::Io {
            path: "out/x.csv".into(),
            action: "create",
            source: std::io::Error::from(std::io::ErrorKind::NotFound),
        };
        assert!(io.to_string().starts_with("out/x.csv: cannot create: "));
    }
}
