//! Reproductions of the seed thesis ("Orbital Dynamics Analysis and Scale Model
//! Testing of Galloping Transmission Lines"), kept apart from the
//! finite-element pipeline so that its numbers can be checked one by one.
//!
//! - [`rod`]: the spring-supported rigid rod of the wind tunnel (thesis
//!   eq. 4.48–4.90): modes and quasi-steady aerodynamic damping.
//! - [`scale`]: similitude factors and spring design (eq. 4.15–4.27,
//!   Appendix II), with every number the thesis prints inconsistently flagged.
//! - [`segment`]: the 2-DOF conductor-segment model (eq. 2.36–2.37, 3.1–3.7)
//!   integrated by fixed-step RK4, with the thesis's linearised forces or full
//!   relative-velocity forces.
//! - [`reduce`]: a span of the finite-element model reduced to the segment
//!   (fundamental modes referred to mid-span), with its report table, the
//!   segment case file it writes and reads ([`reduce::SegmentCase`]) and its
//!   check against the finite-element orbit ([`reduce::check_linear`]).
//! - [`study`]: chapter 3's parametric study with the segment and the
//!   finite-element span: orbit plots and a summary table.
//! - [`forces`]: the quasi-steady section force model shared by the rod and the
//!   segment, behind the [`forces::SectionAero`] trait.
//!
//! Units are SI; angles are radians inside and degrees only in fields whose
//! names end in `_deg`. Section-plane axes are y horizontal downwind and z up;
//! the thesis's X (wind) and Y (down) appear only in inputs and outputs that
//! say so. `docs/thesis.md` lists what the thesis wrote and what gallop does.

pub mod forces;
pub mod reduce;
pub mod rod;
pub mod scale;
pub mod segment;
pub mod study;

use crate::error::{Error, IntegrateError};
use thiserror::Error;

/// Why a thesis reproduction refused its input or stopped.
#[derive(Debug, Error)]
pub enum ThesisError {
    /// A parameter outside its admissible range.
    #[error("parameter `{key}` = {value}: {rule}")]
    Invalid {
        key: &'static str,
        value: f64,
        rule: Rule,
    },
    /// The RK4 step is too large for the fastest mode of the linearised
    /// system. Not the core's [`IntegrateError::TimeStepTooLarge`]: this
    /// limit is `2√2 / max |λ|` of the segment with its aerodynamic damping
    /// (the core's sees the structure alone and refuses any step for a
    /// growing mode, which the thesis integrates).
    #[error(
        "time step dt = {dt_s} s is too large for RK4: the fastest linearised mode \
         (|lambda| = {rate_1_s:.4} 1/s) needs dt <= {limit_s:.6} s"
    )]
    StepTooLarge {
        dt_s: f64,
        rate_1_s: f64,
        limit_s: f64,
    },
    /// The eigenvalues of a linearised system did not converge.
    #[error("the eigenvalues of {system} did not converge")]
    Eigenvalues { system: &'static str },
    /// The integration failed (a non-finite state:
    /// [`IntegrateError::Diverged`]).
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
}

/// What an admissible value of a parameter is (the reason a value is refused).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    Positive,
    NonNegative,
    Finite,
    /// A fraction of critical damping, in [0, 1).
    DampingRatio,
    /// A wind inclination, in [−90°, 90°].
    Inclination,
    /// Below vertical, for the thesis's linearised forces (they divide by
    /// U cos β).
    BelowVertical,
    /// At most the value of the parameter `other`.
    AtMost {
        other: &'static str,
        limit: f64,
    },
    /// A run of at most `most` steps; it would take `steps`.
    Steps {
        steps: f64,
        most: f64,
    },
    /// At least 1.
    AtLeastOne,
    /// At most `most` samples kept; it would keep `samples`.
    Samples {
        samples: f64,
        most: f64,
    },
    /// A stiffness that leaves every eigenvalue of this rod plane positive.
    PositiveEigenvalues {
        plane: rod::Plane,
    },
    /// A wind speed at which the linearised aerodynamic damping is finite.
    FiniteAeroDamping,
}

impl std::fmt::Display for Rule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Rule::Positive => write!(f, "must be positive and finite"),
            Rule::NonNegative => write!(f, "must be finite and ≥ 0"),
            Rule::Finite => write!(f, "must be finite"),
            Rule::DampingRatio => write!(f, "must be in [0, 1)"),
            Rule::Inclination => write!(
                f,
                "must be in [-90, 90] (inclination of the wind to the horizontal)"
            ),
            Rule::BelowVertical => write!(
                f,
                "the thesis's linearised forces divide by U cos(beta): need |beta| < 90 deg \
                 (the relative-velocity forces take a vertical wind)"
            ),
            Rule::AtMost { other, limit } => write!(f, "must not exceed {other} = {limit}"),
            Rule::Steps { steps, most } => write!(f, "{steps:.3e} steps: at most {most:e} allowed"),
            Rule::AtLeastOne => write!(f, "must be at least 1"),
            Rule::Samples { samples, most } => write!(
                f,
                "{samples:.3e} samples: at most {most:e} kept, raise sample_every"
            ),
            Rule::PositiveEigenvalues { plane } => {
                write!(f, "the {plane:?} plane has a non-positive eigenvalue")
            }
            Rule::FiniteAeroDamping => {
                write!(f, "the linearised aerodynamic damping is not finite")
            }
        }
    }
}

impl Rule {
    /// Whether `value` is admissible under a rule that depends on the value
    /// alone: [`Rule::Positive`], [`Rule::NonNegative`], [`Rule::Finite`],
    /// [`Rule::DampingRatio`], [`Rule::Inclination`]; `None` for the others,
    /// whose admissibility the caller decides from other values.
    pub fn admits(self, value: f64) -> Option<bool> {
        match self {
            Rule::Positive => Some(value.is_finite() && value > 0.0),
            Rule::NonNegative => Some(value.is_finite() && value >= 0.0),
            Rule::Finite => Some(value.is_finite()),
            Rule::DampingRatio => Some((0.0..1.0).contains(&value)),
            Rule::Inclination => Some((-90.0..=90.0).contains(&value)),
            _ => None,
        }
    }
}

impl ThesisError {
    /// As the crate's error: an integration that failed is a failed run
    /// ([`Error::Integrate`], exit 1), anything else bad input
    /// ([`Error::Thesis`], exit 2).
    pub fn into_error(self) -> Error {
        match self {
            ThesisError::Integrate(e) => Error::Integrate(e),
            e => Error::Thesis(e),
        }
    }
}

/// Result of a thesis reproduction.
pub type ThesisResult<T> = std::result::Result<T, ThesisError>;

/// `value` if `rule` admits it, else [`ThesisError::Invalid`] naming `key`.
pub(crate) fn check(key: &'static str, value: f64, rule: Rule, ok: bool) -> ThesisResult<f64> {
    if ok {
        Ok(value)
    } else {
        Err(ThesisError::Invalid { key, value, rule })
    }
}

/// `value` if the value-only `rule` ([`Rule::admits`]) admits it.
fn admitted(key: &'static str, value: f64, rule: Rule) -> ThesisResult<f64> {
    check(key, value, rule, rule.admits(value) == Some(true))
}

/// Returns `value` if it is finite and strictly positive.
pub(crate) fn positive(key: &'static str, value: f64) -> ThesisResult<f64> {
    admitted(key, value, Rule::Positive)
}

/// Returns `value` if it is finite and not negative.
pub(crate) fn non_negative(key: &'static str, value: f64) -> ThesisResult<f64> {
    admitted(key, value, Rule::NonNegative)
}

/// Returns `value` if it is finite.
pub(crate) fn finite(key: &'static str, value: f64) -> ThesisResult<f64> {
    admitted(key, value, Rule::Finite)
}

/// Returns `value` if it is a fraction of critical damping, in [0, 1).
pub(crate) fn damping_ratio(key: &'static str, value: f64) -> ThesisResult<f64> {
    admitted(key, value, Rule::DampingRatio)
}

/// Returns `value` if it is a wind inclination in [−90°, 90°].
pub(crate) fn inclination(key: &'static str, value: f64) -> ThesisResult<f64> {
    admitted(key, value, Rule::Inclination)
}

/// Relative difference `(gallop - printed) / printed`.
pub(crate) fn relative_difference(gallop: f64, printed: f64) -> f64 {
    (gallop - printed) / printed
}

/// A number the thesis prints next to the value gallop computes for it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Comparison {
    /// What the number is, with the thesis equation it comes from.
    pub quantity: String,
    /// The value printed in the thesis.
    pub thesis: f64,
    /// The value gallop computes.
    pub gallop: f64,
    /// `(gallop - thesis) / thesis`.
    pub relative_difference: f64,
}

impl Comparison {
    pub(crate) fn new(quantity: impl Into<String>, thesis: f64, gallop: f64) -> Self {
        Self {
            quantity: quantity.into(),
            thesis,
            gallop,
            relative_difference: relative_difference(gallop, thesis),
        }
    }
}
