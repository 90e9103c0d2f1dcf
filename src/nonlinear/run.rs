//! A `gallop run` in the nonlinear geometry: every dead-end span's chain
//! from its own equilibrium, started as the linear run starts
//! ([`Transient::initial_displacement`], [`Transient::initial_velocity`]),
//! stepped by [`Newmark`], with the tensions, the monitored nodes and the
//! support reactions tracked at every output sample.

use super::aero::BarAero;
use super::newmark::{Newmark, Rule};
use super::{check_supported, equilibrium, Chain};
use crate::error::{CaseError, Error, IntegrateError};
use crate::mesh::Mesh;
use crate::model::damping::DampingModel;
use crate::statics::MAX_ELASTIC_STRAIN;
use crate::transient::peaks::{ReactionRecord, ReactionSummary};
use crate::transient::Transient;
use std::sync::atomic::{AtomicBool, Ordering};

type Vec3 = [f64; 3];

/// What a nonlinear run reports for one span.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpanSummary {
    /// 1-based.
    pub span: usize,
    /// N, the largest element tension at any sample (the start included).
    pub max_tension: f64,
    /// N, the smallest element tension (0 when an element went slack).
    pub min_tension: f64,
    /// Element-samples at zero tension (strain ≤ 0): element-steps with
    /// `solver.output_every = 1`.
    pub slack: usize,
}

/// The extremes of one monitored node's displacement from its span's
/// equilibrium (m, global y horizontal and z vertical, as the linear run's
/// monitors).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MonitorExtremes {
    /// `span J mid-span`, or the label of a `[[monitor]]`.
    pub label: String,
    /// 1-based span.
    pub span: usize,
    /// m, static position (x, y, z) of the node (on the elastic catenary).
    pub position: Vec3,
    pub horizontal_max: f64,
    pub horizontal_min: f64,
    pub vertical_max: f64,
    pub vertical_min: f64,
}

/// A finished (or interrupted) nonlinear run.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Outcome {
    pub spans: Vec<SpanSummary>,
    /// The mid-span of every span, then the case's `[[monitor]]` points.
    pub monitors: Vec<MonitorExtremes>,
    /// Per support, the extremes of the force the conductor exerts on it
    /// (N, global x, y, z), from the end bars' tensions (no settled window:
    /// `settled` is `null`).
    pub supports: Vec<ReactionSummary>,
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
    let unmodelled = [
        (
            section.torsion.is_some(),
            "no twist DOF: leave out the torsion keys",
        ),
        (
            !section.point_masses.is_empty() || !section.dampers.is_empty(),
            "no devices yet: leave out [[point_mass]] and [[damper]]",
        ),
    ];
    if let Some((_, what)) = unmodelled.iter().find(|(given, _)| *given) {
        return Err(invalid(
            "solver.geometry",
            &format!("\"nonlinear\" has {what}, or use geometry = \"linear\""),
        ));
    }
    let solver = &transient.solver;
    if Rule::of(solver.scheme).is_none() {
        return Err(invalid(
            "solver.scheme",
            "solver.geometry = \"nonlinear\" steps with scheme = \"newmark\" (gamma = 0.5, \
             beta = 0.25) or \"energy\"",
        ));
    }
    if solver.divergence_limit.is_some() {
        return Err(invalid(
            "solver.divergence_limit",
            "does not apply to solver.geometry = \"nonlinear\" (a run stops as diverged when a \
             bar strains beyond 2 %)",
        ));
    }
    if section.output_file.is_some() {
        return Err(invalid(
            "output.file",
            "solver.geometry = \"nonlinear\" writes no result file yet",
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

/// The free-DOF field of span `span`'s chain (x, y, z per interior node)
/// that the mesh DOF vector `q` moves its nodes by: Σ q_d direction_d.
fn on_chain(mesh: &Mesh, span: usize, q: &[f64]) -> Vec<f64> {
    let nodes = &mesh.spans[span].nodes;
    let mut field = vec![0.0; 3 * (nodes.end - nodes.start - 2)];
    for (k, node) in (nodes.start + 1..nodes.end - 1).enumerate() {
        for (d, direction) in mesh.dofs.with_directions(node) {
            for i in 0..3 {
                field[3 * k + i] += q[d] * direction[i];
            }
        }
    }
    field
}

/// Runs the transient of `transient` (prepared by the linear path: its
/// statics, modes, start, step and Rayleigh coefficients) in the nonlinear
/// geometry, by the [`Rule`] of its `solver.scheme`. Each span starts at its
/// chain's equilibrium plus the linear run's initial displacement, with its
/// initial velocity (any `initial.kind`); `stop` ends it early (the outcome
/// then covers the steps taken).
///
/// # Errors
/// [`CaseError`] for what the slice does not model; the statics' and the
/// steps' errors ([`crate::error::IntegrateError`] when Newton diverges).
pub fn run(transient: &Transient, stop: &AtomicBool) -> Result<Outcome, Error> {
    check(transient)?;
    let section = &transient.section;
    let mesh = &transient.model.mesh;
    let rayleigh = transient.model.structural_damping.rayleigh;
    let (q0, v0) = (
        transient.initial_displacement(),
        transient.initial_velocity(),
    );
    let rule = Rule::of(transient.solver.scheme).expect("checked");
    let mut runs = Vec::new();
    for (j, span) in transient.state.spans.iter().enumerate() {
        let mut chain = Chain::new(span, section.elements_per_span, section.conductor.ea);
        if let Some(aero) = BarAero::of_span(section, j) {
            chain = chain.with_aero(aero, section.weight_per_length(j, true));
        }
        let rest = equilibrium(&chain)?;
        let mut u = on_chain(mesh, j, &q0);
        u.iter_mut().zip(&rest).for_each(|(u, r)| *u += r);
        let v = on_chain(mesh, j, &v0);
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
    let mut spans = (1..=runs.len())
        .map(|span| SpanSummary {
            span,
            max_tension: f64::NEG_INFINITY,
            min_tension: f64::INFINITY,
            slack: 0,
        })
        .collect::<Vec<_>>();
    let mut monitors = (transient.monitors().into_iter())
        .map(|m| {
            let k = m.node - mesh.spans[m.span].nodes.start;
            let extremes = MonitorExtremes {
                label: m.label,
                span: m.span + 1,
                position: m.position,
                horizontal_max: f64::NEG_INFINITY,
                horizontal_min: f64::INFINITY,
                vertical_max: f64::NEG_INFINITY,
                vertical_min: f64::INFINITY,
            };
            (k, extremes)
        })
        .collect::<Vec<_>>();
    let mut forces = vec![[0.0; 3]; runs.len() + 1];
    support_forces(&runs, true, &mut forces);
    let mut reactions = ReactionRecord::new(&vec!["dead-end"; forces.len()], &forces, Some(1));
    let (steps, every) = (transient.steps(), transient.solver.output_every);
    let mut most_iterations = 0;
    let mut taken = 0;
    for step in 0..=steps {
        for (run, _) in runs.iter_mut() {
            if step > 0 {
                most_iterations = most_iterations.max(run.step()?);
            }
        }
        taken = step;
        let stopping = stop.load(Ordering::Relaxed);
        if step % every == 0 || step == steps || stopping {
            for (j, (run, rest)) in runs.iter().enumerate() {
                track(run, &mut spans[j])?;
                for (k, extremes) in monitors.iter_mut().filter(|(_, m)| m.span == j + 1) {
                    add_displacement(run, rest, *k, extremes);
                }
            }
            support_forces(&runs, false, &mut forces);
            reactions.record(step as f64 * transient.dt, &forces);
        }
        if stopping {
            break;
        }
    }
    Ok(Outcome {
        spans,
        monitors: monitors.into_iter().map(|(_, m)| m).collect(),
        supports: reactions.summaries,
        steps: taken,
        dt: transient.dt,
        most_iterations,
    })
}

/// Writes into `forces` (N, global x, y, z, one per support: one more
/// than the spans) the force on every support of the chains `runs`, at
/// their equilibrium `at_rest` or at their present state: at span j's left
/// support (support j) T e of its first bar, at its right one −T e of its
/// last (e the bar's unit vector, left to right), each plus the half-bar
/// share of the span's load (dead and aerodynamic) the lumping leaves at
/// the support node.
fn support_forces(runs: &[(Newmark, Vec<f64>)], at_rest: bool, forces: &mut [Vec3]) {
    forces.fill([0.0; 3]);
    for (j, (run, rest)) in runs.iter().enumerate() {
        let chain = &run.chain;
        let (u, v) = if at_rest {
            (rest, None)
        } else {
            (&run.u, Some(&run.v[..]))
        };
        let n = chain.elements();
        for (end, element, sign) in [(j, 0, 1.0), (j + 1, n - 1, -1.0)] {
            let (t, _) = chain.tension(u, element);
            let (a, b) = (chain.local(u, element), chain.local(u, element + 1));
            let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let share = chain.support_load(u, v, element == 0);
            for i in 0..3 {
                forces[end][i] += sign * t * d[i] / l + share[i];
            }
        }
    }
}

/// Adds node k's present displacement from its span's equilibrium `rest`
/// to its extremes (a support node does not move).
fn add_displacement(run: &Newmark, rest: &[f64], k: usize, m: &mut MonitorExtremes) {
    let (y, z) = if k == 0 || k == run.chain.elements() {
        (0.0, 0.0)
    } else {
        let i = 3 * (k - 1);
        (run.u[i + 1] - rest[i + 1], run.u[i + 2] - rest[i + 2])
    };
    m.horizontal_max = m.horizontal_max.max(y);
    m.horizontal_min = m.horizontal_min.min(y);
    m.vertical_max = m.vertical_max.max(z);
    m.vertical_min = m.vertical_min.min(z);
}

/// Adds the present tensions of `run` to its span's summary.
///
/// # Errors
/// [`IntegrateError::Diverged`] when an element is strained beyond
/// [`MAX_ELASTIC_STRAIN`]: no conductor survives that, so the step is
/// unstable (or the case wrong), and its numbers must not be reported.
fn track(run: &Newmark, summary: &mut SpanSummary) -> Result<(), IntegrateError> {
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
    Ok(())
}
