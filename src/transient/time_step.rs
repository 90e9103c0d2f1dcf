//! The time step of a run whose `[solver] dt` is left out: the longest step
//! that resolves the highest computed mode with [`STEPS_PER_PERIOD`] steps
//! per period and, for RK4, stays within its stability limit, shortened to
//! divide the duration into a whole number of steps.

use crate::error::CaseError;
use crate::integrate::stability::Rk4Limit;
use crate::modal::Modes;
use crate::model::solver::MAX_STEPS;
use serde::Serialize;
use std::f64::consts::TAU;

/// Steps per period of the highest computed mode a chosen step takes: twice
/// [`super::MIN_STEPS_PER_PERIOD`], so that the average-acceleration rule
/// lengthens that period by (ω dt)²/12 = 0.82 % (and the modes below it by
/// less), against 3.3 % at the coarsest step a run accepts.
pub const STEPS_PER_PERIOD: usize = 20;

/// How a run's step was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepChoice {
    /// s, the step: `duration` divided into the fewest whole steps no
    /// longer than `accuracy` and `stability`.
    pub dt: f64,
    /// s, the period of the highest computed mode over [`STEPS_PER_PERIOD`].
    pub accuracy: f64,
    /// 1-based index of that mode.
    pub mode: usize,
    /// Hz, its frequency.
    pub frequency: f64,
    /// s, RK4's stability limit ([`crate::integrate::stability::rk4_limit`],
    /// its safety factor included); `None` for Newmark and HHT, stable at
    /// any step.
    pub stability: Option<f64>,
}

impl StepChoice {
    /// Whether RK4's stability limit, not the accuracy rule, set the step.
    pub fn limited_by_stability(&self) -> bool {
        self.stability.is_some_and(|s| s < self.accuracy)
    }
}

/// The step of a run of `duration` (s) from its computed `modes` and, for
/// RK4, its stability limit `rk4`; `label` names the case in messages.
///
/// # Errors
/// [`CaseError::Invalid`] on `solver.dt` if there is no mode to choose from
/// or the step would make more than [`MAX_STEPS`] steps.
pub fn choose(
    modes: &Modes,
    rk4: Option<Rk4Limit>,
    duration: f64,
    label: &str,
) -> Result<StepChoice, CaseError> {
    let invalid = |reason: String| CaseError::Invalid {
        path: label.to_string(),
        key: "solver.dt".into(),
        reason,
    };
    let (index, highest) = (modes.modes.iter().enumerate())
        .max_by(|a, b| a.1.omega.total_cmp(&b.1.omega))
        .filter(|(_, m)| m.omega > 0.0 && m.omega.is_finite())
        .ok_or_else(|| invalid("missing: no natural mode was computed to choose it from".into()))?;
    let accuracy = TAU / highest.omega / STEPS_PER_PERIOD as f64;
    let stability = rk4.map(|limit| limit.dt);
    let longest = stability.map_or(accuracy, |s| s.min(accuracy));
    let steps = (duration / longest).ceil().max(1.0);
    if steps > MAX_STEPS {
        return Err(invalid(format!(
            "left out, it would be {longest:.3e} s, making {steps:.3e} steps of the duration \
             {duration} s; at most {MAX_STEPS:e} are allowed"
        )));
    }
    Ok(StepChoice {
        dt: duration / steps,
        accuracy,
        mode: index + 1,
        frequency: highest.frequency,
        stability,
    })
}
