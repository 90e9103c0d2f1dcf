//! A `gallop run` in the nonlinear geometry: every chain (the spans
//! between two dead-ends, joined at their strings' clamps:
//! [`super::strings::section_chains`]) from its own equilibrium, started as the linear run starts
//! ([`Transient::initial_displacement`], [`Transient::initial_velocity`]),
//! stepped by [`Newmark`] (an implicit [`Rule`]) or [`Rk4`], with the
//! tensions, the monitored nodes (their orbit metrics as the linear run
//! takes them) and the support reactions (their settled window too)
//! tracked at every output sample, each sample handed to a [`SampleSink`]
//! (the result files).

use super::newmark::{Newmark, Rule};
use super::rk4::Rk4;
use super::strings::section_chains;
use super::{equilibrium, Chain};
use crate::error::{CaseError, Error, IntegrateError};
use crate::mesh::{DofKind, Mesh};
use crate::model::damping::DampingModel;
use crate::model::solver::Scheme;
use crate::model::SupportKind;
use crate::orbit::OrbitMetrics;
use crate::output::csv::TensionExtremes;
use crate::statics::MAX_ELASTIC_STRAIN;
use crate::transient::peaks::{ReactionRecord, ReactionSummary};
use crate::transient::{Monitor, Transient, METRIC_CYCLES};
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
/// monitors), and its orbit metrics.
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
    /// The orbit metrics over the last [`METRIC_CYCLES`] cycles, as the
    /// linear run's (`crate::orbit::orbit_metrics` on the same y, z
    /// history); `None` (absent from the JSON) if it did not oscillate.
    #[serde(flatten)]
    pub metrics: Option<OrbitMetrics>,
}

/// A finished (or interrupted) nonlinear run.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Outcome {
    pub spans: Vec<SpanSummary>,
    /// The mid-span of every span, then the case's `[[monitor]]` points.
    pub monitors: Vec<MonitorExtremes>,
    /// Per support, the extremes of the force the conductor exerts on it
    /// (N, global x, y, z), from the end bars' tensions, over the run and
    /// (`settled`) over the dominant orbit's last cycles.
    pub supports: Vec<ReactionSummary>,
    /// Steps taken.
    pub steps: usize,
    /// s.
    pub dt: f64,
    /// Most Newton iterations one step took (0 for RK4).
    pub most_iterations: usize,
}

/// One output sample of a nonlinear run, for the result files. Every
/// slice is the run's own buffer, overwritten at the next sample.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// s.
    pub t: f64,
    /// m, per mesh node, its displacement (global x, y, z) from its span's
    /// equilibrium (0 at the dead-ends).
    pub displacement: &'a [Vec3],
    /// m/s, per mesh node.
    pub velocity: &'a [Vec3],
    /// N, per span, the chord component of its first bar's tension minus
    /// its value at the span's equilibrium: the linear run's added chord
    /// tension h, measured at the left support.
    pub added_tension: &'a [f64],
    /// N, per mesh element (the mesh's cable order), its tension.
    pub tension: &'a [f64],
    /// Per span, its elements' largest and least tension and slack count.
    pub extremes: &'a [TensionExtremes],
    /// N, per support, the force on it (global x, y, z).
    pub reactions: &'a [Vec3],
}

/// Receives every output sample of a nonlinear run.
pub trait SampleSink {
    /// # Errors
    /// [`Error::Output`] if the sample cannot be stored.
    fn sample(&mut self, sample: &Sample) -> Result<(), Error>;
}

/// A sink that stores nothing.
struct Discard;

impl SampleSink for Discard {
    fn sample(&mut self, _: &Sample) -> Result<(), Error> {
        Ok(())
    }
}

/// One chain's integrator.
#[derive(Debug)]
enum Stepper {
    Implicit(Box<Newmark>),
    Explicit(Box<Rk4>),
}

impl Stepper {
    /// One step; the Newton iterations it took (0 for RK4).
    fn step(&mut self) -> Result<usize, IntegrateError> {
        match self {
            Self::Implicit(s) => s.step(),
            Self::Explicit(s) => {
                s.step();
                Ok(0)
            }
        }
    }

    fn chain(&self) -> &Chain {
        match self {
            Self::Implicit(s) => &s.chain,
            Self::Explicit(s) => &s.chain,
        }
    }

    /// m, m/s: the free-DOF displacement and velocity.
    fn state(&self) -> (&[f64], &[f64]) {
        match self {
            Self::Implicit(s) => (&s.u, &s.v),
            Self::Explicit(s) => (&s.u, &s.v),
        }
    }

    /// s.
    fn time(&self) -> f64 {
        match self {
            Self::Implicit(s) => s.time,
            Self::Explicit(s) => s.time,
        }
    }
}

/// Refuses what this slice does not model, naming the key.
fn check(transient: &Transient) -> Result<(), CaseError> {
    let section = &transient.section;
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
    if solver.scheme != Scheme::Rk4 && Rule::of(solver.scheme).is_none() {
        return Err(invalid(
            "solver.scheme",
            "solver.geometry = \"nonlinear\" steps with scheme = \"newmark\" (gamma = 0.5, \
             beta = 0.25), \"hht\", \"rk4\" or \"energy\"",
        ));
    }
    if solver.divergence_limit.is_some() {
        return Err(invalid(
            "solver.divergence_limit",
            "does not apply to solver.geometry = \"nonlinear\" (a run stops as diverged when a \
             bar strains beyond 2 %)",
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

/// The mesh node of `chain`'s node 0 (its spans' nodes follow in order,
/// the clamps shared as in the mesh).
fn first_node(mesh: &Mesh, chain: &Chain) -> usize {
    mesh.spans[chain.parts[0].span].nodes.start
}

/// The free-DOF field of `chain` (x, y, z per interior node) that the mesh
/// DOF vector `q` moves its nodes by: Σ q_d direction_d, plus, since the
/// linear model's span stretch is uniform and its interior nodes have no
/// DOF along the line, each clamp's motion along the line spread linearly
/// over its spans' interior nodes (else the bar next to a clamp would take
/// it all as strain).
fn on_chain(mesh: &Mesh, chain: &Chain, q: &[f64]) -> Vec<f64> {
    let first = first_node(mesh, chain);
    let mut field = vec![0.0; chain.dofs()];
    for (k, node) in (first + 1..first + chain.elements()).enumerate() {
        for (d, direction) in mesh.dofs.with_directions(node) {
            for i in 0..3 {
                field[3 * k + i] += q[d] * direction[i];
            }
        }
    }
    // A clamp's displacement along the line (None at a dead-end).
    let along_line = |node: usize| {
        let d = mesh.dofs.dof(node, DofKind::Longitudinal)?;
        let (_, direction) = mesh.dofs.with_directions(node).find(|&(i, _)| i == d)?;
        Some(direction.map(|c| q[d] * c))
    };
    for part in &chain.parts {
        let (a, b) = (part.elements.start, part.elements.end);
        let (left, right) = (along_line(first + a), along_line(first + b));
        if left.is_none() && right.is_none() {
            continue;
        }
        let (left, right) = (left.unwrap_or([0.0; 3]), right.unwrap_or([0.0; 3]));
        for k in a + 1..b {
            let s = (k - a) as f64 / (b - a) as f64;
            for i in 0..3 {
                field[3 * (k - 1) + i] += (1.0 - s) * left[i] + s * right[i];
            }
        }
    }
    field
}

/// Runs the transient of `transient` as [`run_into`] does, storing no
/// sample.
///
/// # Errors
/// As [`run_into`].
pub fn run(transient: &Transient, stop: &AtomicBool) -> Result<Outcome, Error> {
    run_into(transient, stop, &mut Discard)
}

/// The integrator of a `chain` from `u`, `v` about its equilibrium
/// `rest`, under the case's scheme.
fn stepper(
    transient: &Transient,
    chain: Chain,
    (u, v): (Vec<f64>, Vec<f64>),
    rest: &[f64],
) -> Result<Stepper, CaseError> {
    let rayleigh = transient.model.structural_damping.rayleigh;
    let damping = (rayleigh.alpha, rayleigh.beta);
    let dt = transient.dt;
    Ok(match Rule::of(transient.solver.scheme) {
        Some(rule) => {
            let run = Newmark::new(chain, dt, (u, v), rest, damping).with_rule(rule);
            Stepper::Implicit(Box::new(run))
        }
        None => {
            let path = &transient.section.label;
            Stepper::Explicit(Box::new(Rk4::new(chain, dt, (u, v), rest, damping, path)?))
        }
    })
}

/// Runs the transient of `transient` (prepared by the linear path: its
/// statics, modes, start, step and Rayleigh coefficients) in the nonlinear
/// geometry, by the [`Rule`] of its `solver.scheme` or by RK4. Each chain
/// starts at its equilibrium plus the linear run's initial
/// displacement, with its initial velocity (any `initial.kind`); every
/// output sample goes to `sink`; `stop` ends it early (the outcome then
/// covers the steps taken, without the settled reaction window).
///
/// # Errors
/// [`CaseError`] for what the slice does not model (and RK4's `solver.dt`
/// above its stable step); the statics' and the steps' errors
/// ([`crate::error::IntegrateError`] when Newton diverges); the sink's.
pub fn run_into(
    transient: &Transient,
    stop: &AtomicBool,
    sink: &mut dyn SampleSink,
) -> Result<Outcome, Error> {
    check(transient)?;
    let section = &transient.section;
    let mesh = &transient.model.mesh;
    let (q0, v0) = (
        transient.initial_displacement(),
        transient.initial_velocity(),
    );
    let mut runs = Vec::new();
    for chain in section_chains(section, &transient.state) {
        let rest = equilibrium(&chain)?;
        let mut u = on_chain(mesh, &chain, &q0);
        u.iter_mut().zip(&rest).for_each(|(u, r)| *u += r);
        chain.hold_strings(&rest, &mut u);
        let v = on_chain(mesh, &chain, &v0);
        runs.push((stepper(transient, chain, (u, v), &rest)?, rest));
    }
    let mut spans = (1..=section.span_count())
        .map(|span| SpanSummary {
            span,
            max_tension: f64::NEG_INFINITY,
            min_tension: f64::INFINITY,
            slack: 0,
        })
        .collect::<Vec<_>>();
    let window = transient.monitor_samples();
    let mut monitors = (transient.monitors().into_iter())
        .map(|m| match window {
            Some(w) => m.with_window(w),
            None => m,
        })
        .collect::<Vec<_>>();
    let mut extremes = monitors.iter().map(empty_extremes).collect::<Vec<_>>();
    let mut samples = Samples::new(mesh, &runs);
    support_forces(&runs, true, &mut samples.reactions);
    let kinds = (section.supports.iter())
        .map(|s| match s.kind {
            SupportKind::DeadEnd => "dead-end",
            SupportKind::Suspension { .. } => "suspension",
        })
        .collect::<Vec<_>>();
    let mut reactions = ReactionRecord::new(&kinds, &samples.reactions, window);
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
            let t = step as f64 * transient.dt;
            for (run, _) in &runs {
                track(run, &mut spans)?;
            }
            samples.fill(mesh, &runs);
            for (m, e) in monitors.iter_mut().zip(extremes.iter_mut()) {
                let d = samples.displacement[m.node];
                m.record_displacement(t, d);
                add_displacement(d, e);
            }
            support_forces(&runs, false, &mut samples.reactions);
            reactions.record(t, &samples.reactions);
            sink.sample(&samples.at(t))?;
        }
        if stopping {
            break;
        }
    }
    if taken == steps {
        reactions.settle(&monitors, METRIC_CYCLES);
    }
    for (m, e) in monitors.iter().zip(extremes.iter_mut()) {
        e.metrics = m.metrics(METRIC_CYCLES);
    }
    Ok(Outcome {
        spans,
        monitors: extremes,
        supports: reactions.summaries,
        steps: taken,
        dt: transient.dt,
        most_iterations,
    })
}

/// A monitor's extremes before any sample.
fn empty_extremes(m: &Monitor) -> MonitorExtremes {
    MonitorExtremes {
        label: m.label.clone(),
        span: m.span + 1,
        position: m.position,
        horizontal_max: f64::NEG_INFINITY,
        horizontal_min: f64::INFINITY,
        vertical_max: f64::NEG_INFINITY,
        vertical_min: f64::INFINITY,
        metrics: None,
    }
}

/// A span's [`TensionExtremes`] before any element.
const NO_TENSION: TensionExtremes = TensionExtremes {
    max: f64::NEG_INFINITY,
    min: f64::INFINITY,
    slack: 0,
};

/// The buffers of one output sample ([`Sample`]), allocated once, and where
/// each chain's nodes and elements sit in the mesh.
struct Samples {
    displacement: Vec<Vec3>,
    velocity: Vec<Vec3>,
    added_tension: Vec<f64>,
    /// N, per span, the chord component of its first bar's tension at rest.
    rest_tension: Vec<f64>,
    tension: Vec<f64>,
    /// N, per span, the largest and smallest element tension and the slack
    /// elements of the present sample.
    extremes: Vec<TensionExtremes>,
    /// Per mesh element, (run, chain element).
    elements: Vec<(usize, usize)>,
    reactions: Vec<Vec3>,
}

impl Samples {
    fn new(mesh: &Mesh, runs: &[(Stepper, Vec<f64>)]) -> Self {
        // The run of each span.
        let mut of_span = vec![0; mesh.spans.len()];
        for (r, (run, _)) in runs.iter().enumerate() {
            for part in &run.chain().parts {
                of_span[part.span] = r;
            }
        }
        let elements = (mesh.cables.iter())
            .map(|c| {
                let r = of_span[c.span];
                (r, c.nodes[0] - first_node(mesh, runs[r].0.chain()))
            })
            .collect::<Vec<_>>();
        let mut rest_tension = vec![0.0; mesh.spans.len()];
        for (run, rest) in runs {
            for part in &run.chain().parts {
                rest_tension[part.span] = first_bar_pull(run.chain(), rest, part);
            }
        }
        Self {
            displacement: vec![[0.0; 3]; mesh.nodes.len()],
            velocity: vec![[0.0; 3]; mesh.nodes.len()],
            added_tension: vec![0.0; mesh.spans.len()],
            rest_tension,
            tension: vec![0.0; elements.len()],
            extremes: vec![NO_TENSION; mesh.spans.len()],
            elements,
            reactions: vec![[0.0; 3]; mesh.spans.len() + 1],
        }
    }

    /// The nodal fields, the added tensions and the element tensions of
    /// the chains' present state.
    fn fill(&mut self, mesh: &Mesh, runs: &[(Stepper, Vec<f64>)]) {
        for (run, rest) in runs {
            let (u, v) = run.state();
            let first = first_node(mesh, run.chain()) + 1;
            for k in 0..u.len() / 3 {
                for c in 0..3 {
                    let i = 3 * k + c;
                    self.displacement[first + k][c] = u[i] - rest[i];
                    self.velocity[first + k][c] = v[i];
                }
            }
            for part in &run.chain().parts {
                let pull = first_bar_pull(run.chain(), u, part);
                self.added_tension[part.span] = pull - self.rest_tension[part.span];
            }
        }
        self.extremes.fill(NO_TENSION);
        let elements = self.tension.iter_mut().zip(&self.elements);
        for ((t, &(r, e)), cable) in elements.zip(&mesh.cables) {
            let (run, _) = &runs[r];
            *t = run.chain().tension(run.state().0, e).0;
            let x = &mut self.extremes[cable.span];
            (x.max, x.min) = (x.max.max(*t), x.min.min(*t));
            x.slack += usize::from(*t <= 0.0);
        }
    }

    fn at(&self, t: f64) -> Sample<'_> {
        Sample {
            t,
            displacement: &self.displacement,
            velocity: &self.velocity,
            added_tension: &self.added_tension,
            tension: &self.tension,
            extremes: &self.extremes,
            reactions: &self.reactions,
        }
    }
}

/// N, the chord component T e · along of the first bar of the span `part`
/// of `chain` at `u`.
fn first_bar_pull(chain: &Chain, u: &[f64], part: &super::chain::SpanPart) -> f64 {
    let (t, e) = bar_direction(chain, u, part.elements.start);
    t * (0..3).map(|i| e[i] * part.along[i]).sum::<f64>()
}

/// The tension (N) and unit vector (left to right) of element `element`.
fn bar_direction(chain: &Chain, u: &[f64], element: usize) -> (f64, Vec3) {
    let (t, _) = chain.tension(u, element);
    // Span-local positions: global ones lose digits far from the origin.
    let (a, b) = (chain.local(u, element), chain.local(u, element + 1));
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    (t, [d[0] / l, d[1] / l, d[2] / l])
}

/// Writes into `forces` (N, global x, y, z, one per support: one more
/// than the spans) the force on every support of the chains `runs`, at
/// their equilibrium `at_rest` or at their present state: at a chain's left
/// dead-end T e of its first bar, at its right one −T e of its last (e the
/// bar's unit vector, left to right), each plus the half-bar share of the
/// span's load (dead and aerodynamic) the lumping leaves at the support
/// node; at a suspension the string's pull T_s e_s on its hinge (e_s from
/// hinge to clamp) plus the half of the string's weight and drag that goes
/// straight to the hinge ([`super::strings`]; the string's own inertia is
/// left out).
fn support_forces(runs: &[(Stepper, Vec<f64>)], at_rest: bool, forces: &mut [Vec3]) {
    forces.fill([0.0; 3]);
    for (run, rest) in runs {
        let chain = run.chain();
        let (u, v) = if at_rest {
            (&rest[..], None)
        } else {
            let (u, v) = run.state();
            (u, Some(v))
        };
        let n = chain.elements();
        let (left, right) = (
            chain.parts[0].span,
            chain.parts[chain.parts.len() - 1].span + 1,
        );
        for (end, element, sign) in [(left, 0, 1.0), (right, n - 1, -1.0)] {
            let (t, e) = bar_direction(chain, u, element);
            let share = chain.support_load(u, v, element == 0);
            for i in 0..3 {
                forces[end][i] += sign * t * e[i] + share[i];
            }
        }
        for (s, string) in chain.strings.iter().enumerate() {
            let (t, _, e) = chain.string_state(u, s);
            for i in 0..3 {
                forces[string.support][i] += t * e[i] + string.clamp_load[i];
            }
        }
    }
}

/// Adds a monitored node's present displacement `d` (m, from its span's
/// equilibrium) to its extremes.
fn add_displacement(d: Vec3, m: &mut MonitorExtremes) {
    let (y, z) = (d[1], d[2]);
    m.horizontal_max = m.horizontal_max.max(y);
    m.horizontal_min = m.horizontal_min.min(y);
    m.vertical_max = m.vertical_max.max(z);
    m.vertical_min = m.vertical_min.min(z);
}

/// Adds the present tensions of `run` to its spans' summaries.
///
/// # Errors
/// [`IntegrateError::Diverged`] when an element is strained beyond
/// [`MAX_ELASTIC_STRAIN`]: no conductor survives that, so the step is
/// unstable (or the case wrong), and its numbers must not be reported.
fn track(run: &Stepper, spans: &mut [SpanSummary]) -> Result<(), IntegrateError> {
    let chain = run.chain();
    for part in &chain.parts {
        track_span(run, part, &mut spans[part.span])?;
    }
    Ok(())
}

/// [`track`] on one span.
fn track_span(
    run: &Stepper,
    part: &super::chain::SpanPart,
    summary: &mut SpanSummary,
) -> Result<(), IntegrateError> {
    let chain = run.chain();
    for e in part.elements.clone() {
        let (t, strain) = chain.tension(run.state().0, e);
        if strain.is_nan() || strain > MAX_ELASTIC_STRAIN {
            return Err(IntegrateError::Diverged {
                t: run.time(),
                cause: format!(
                    "span {}, element {}: strain {strain:.3e} beyond the {} a conductor survives \
                     (the step is unstable: reduce dt, or the motion snaps the cable)",
                    summary.span,
                    e - part.elements.start + 1,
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
