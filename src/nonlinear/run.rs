//! A `gallop run` in the nonlinear geometry: every dead-end span's chain
//! from its own equilibrium, stepped by [`Newmark`], with the tensions and
//! the mid-span motion tracked per span.

use super::newmark::{Newmark, Rule};
use super::{check_supported, equilibrium, Chain};
use crate::error::{CaseError, Error, IntegrateError};
use crate::model::damping::DampingModel;
use crate::model::solver::InitialKind;
use crate::statics::MAX_ELASTIC_STRAIN;
use crate::transient::Transient;
use std::sync::atomic::{AtomicBool, Ordering};

/// What a nonlinear run reports for one span.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpanSummary {
    /// 1-based.
    pub span: usize,
    /// N, the largest element tension at any step (the start included).
    pub max_tension: f64,
    /// N, the smallest element tension (0 when an element went slack).
    pub min_tension: f64,
    /// Element-steps at zero tension (strain ≤ 0).
    pub slack: usize,
    /// m, the mid-span node's largest and smallest displacement from the
    /// equilibrium along the span's in-plane normal ("up", z for a windless
    /// level span).
    pub mid_up_max: f64,
    pub mid_up_min: f64,
}

/// A finished (or interrupted) nonlinear run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Outcome {
    pub spans: Vec<SpanSummary>,
    /// Steps taken.
    pub steps: usize,
    /// s.
    pub dt: f64,
    /// Most Newton iterations one step took.
    pub most_iterations: usize,
}

/// Refuses what this slice does not model, naming the key.
fn check(transient: &Transient) -> Result<(), CaseError> {
    let section = &transient.section;
    check_supported(section)?;
    let invalid = |key: &str, reason: &str| CaseError::Invalid {
        path: section.label.clone(),
        key: key.into(),
        reason: reason.into(),
    };
    if Rule::of(transient.solver.scheme).is_none() {
        return Err(invalid(
            "solver.scheme",
            "solver.geometry = \"nonlinear\" steps with scheme = \"newmark\" (gamma = 0.5, \
             beta = 0.25) or \"energy\"",
        ));
    }
    if section.wind.is_some() || section.aero.is_some() {
        return Err(invalid(
            "solver.geometry",
            "\"nonlinear\" has no aerodynamic load yet: leave out [wind] and [aero] (free \
             vibration) or use geometry = \"linear\"",
        ));
    }
    if transient.solver.initial != InitialKind::Perturbation {
        return Err(invalid(
            "initial.kind",
            "only \"perturbation\" is available with solver.geometry = \"nonlinear\" so far",
        ));
    }
    if matches!(section.damping_model, DampingModel::Modal { .. }) && section.damping_ratio > 0.0 {
        return Err(invalid(
            "damping.model",
            "solver.geometry = \"nonlinear\" takes Rayleigh damping (model = \"rayleigh\") or \
             ratio = 0",
        ));
    }
    Ok(())
}

/// Runs the transient of `transient` (prepared by the linear path: its
/// statics, step and Rayleigh coefficients) in the nonlinear geometry, by
/// the [`Rule`] of its `solver.scheme`. The
/// start is at rest, displaced from each span's equilibrium by
/// `initial.amplitude` · sin(πx/l) along its in-plane normal ([`Chain::half_sine`]); `stop` ends it
/// early (the outcome then covers the steps taken).
///
/// # Errors
/// [`CaseError`] for what the slice does not model; the statics' and the
/// steps' errors ([`crate::error::IntegrateError`] when Newton diverges).
pub fn run(transient: &Transient, stop: &AtomicBool) -> Result<Outcome, Error> {
    check(transient)?;
    let section = &transient.section;
    let rayleigh = transient.model.structural_damping.rayleigh;
    let amplitude = transient.solver.initial_amplitude;
    let rule = Rule::of(transient.solver.scheme).expect("checked");
    let mut runs = Vec::new();
    for span in &transient.state.spans {
        let chain = Chain::new(span, section.elements_per_span, section.conductor.ea);
        let rest = equilibrium(&chain)?;
        let mut u = chain.half_sine(amplitude, chain.up);
        u.iter_mut().zip(&rest).for_each(|(u, r)| *u += r);
        let v = vec![0.0; u.len()];
        let run = Newmark::new(
            chain,
            transient.dt,
            (u, v),
            &rest,
            (rayleigh.alpha, rayleigh.beta),
        )
        .with_rule(rule);
        runs.push((run, rest));
    }
    let mut spans = (runs.iter().enumerate())
        .map(|(j, _)| SpanSummary {
            span: j + 1,
            max_tension: f64::NEG_INFINITY,
            min_tension: f64::INFINITY,
            slack: 0,
            mid_up_max: f64::NEG_INFINITY,
            mid_up_min: f64::INFINITY,
        })
        .collect::<Vec<_>>();
    let steps = transient.steps();
    let mut most_iterations = 0;
    let mut taken = 0;
    for step in 0..=steps {
        for ((run, rest), summary) in runs.iter_mut().zip(spans.iter_mut()) {
            if step > 0 {
                most_iterations = most_iterations.max(run.step()?);
            }
            track(run, rest, summary)?;
        }
        taken = step;
        if stop.load(Ordering::Relaxed) {
            break;
        }
    }
    Ok(Outcome {
        spans,
        steps: taken,
        dt: transient.dt,
        most_iterations,
    })
}

/// Adds the present state of `run` to its span's summary.
///
/// # Errors
/// [`IntegrateError::Diverged`] when an element is strained beyond
/// [`MAX_ELASTIC_STRAIN`]: no conductor survives that, so the step is
/// unstable (or the case wrong), and its numbers must not be reported.
fn track(run: &Newmark, rest: &[f64], summary: &mut SpanSummary) -> Result<(), IntegrateError> {
    let chain = &run.chain;
    for e in 0..chain.elements() {
        let (t, strain) = chain.tension(&run.u, e);
        if strain.is_nan() || strain > MAX_ELASTIC_STRAIN {
            return Err(IntegrateError::Diverged {
                t: run.time,
                cause: format!(
                    "span {}, element {}: strain {strain:.3e} beyond the {} a conductor survives \
                     (the step is unstable: reduce dt, or the motion snaps the cable)",
                    summary.span,
                    e + 1,
                    MAX_ELASTIC_STRAIN
                ),
            });
        }
        summary.max_tension = summary.max_tension.max(t);
        summary.min_tension = summary.min_tension.min(t);
        summary.slack += usize::from(strain <= 0.0);
    }
    let k = chain.elements() / 2 - 1;
    let up: f64 = (0..3)
        .map(|i| (run.u[3 * k + i] - rest[3 * k + i]) * chain.up[i])
        .sum();
    summary.mid_up_max = summary.mid_up_max.max(up);
    summary.mid_up_min = summary.mid_up_min.min(up);
    Ok(())
}
