//! A galloping transient of a whole section: the static state under the
//! mean wind, the linear model about it, the aerodynamic load, an integrator,
//! monitors at mid-span (and the case's `[[monitor]]` points) and their
//! orbit metrics, support reactions ([`reaction`]).
//!
//! The pipeline ([`Transient::prepare`] then [`Transient::run`]):
//! case → statics (weight, ice, mean wind) → mesh and matrices → lowest
//! modes (structural damping, initial mode shape, the step when
//! `[solver] dt` is left out: [`time_step`]) → aerodynamic load → RK4 /
//! Newmark / HHT steps, each output sample handed to a [`Sink`].
//!
//! A case without `[wind]` and `[aero]` runs as free vibration: no
//! aerodynamic load ([`Transient::loads`] is empty), structural damping
//! only; nothing aerodynamic is evaluated per step.

pub mod clearance;
pub mod envelope;
pub mod initial;
pub mod monitor;
pub mod peaks;
pub mod reaction;
pub mod starts;
pub mod time_step;

pub use clearance::{ClearanceTracker, RunClearance};
pub use envelope::{Envelope, SpanEnvelope, TwistEnvelope, WindowEnvelope};
pub use monitor::{Monitor, TwistMetrics};
pub use peaks::{ReactionPeaks, ReactionRecord, ReactionSummary, SettledPeaks};
pub use reaction::{Accelerations, SupportReactions};
pub use starts::{Start, StartSummary, StartsReport};
pub use time_step::StepChoice;

use crate::assemble::LinearModel;
use crate::error::{CaseError, Error, IntegrateError};
use crate::integrate::newmark::{Newmark, NewmarkParams};
use crate::integrate::rk4::Rk4;
use crate::integrate::{stability, State, Structure};
use crate::load::{Forcing, Loads};
use crate::mesh::{DofKind, Mesh};
use crate::modal::{self, Modes};
use crate::model::clearance::{Clearance, Ground};
use crate::model::line::{Line, WireKind};
use crate::model::solver::{InitialKind, Scheme, Solver};
use crate::model::Section;
use crate::orbit::OrbitMetrics;
use crate::statics::{self, StaticState};
use crate::validity::{RunTracker, Validity};
use serde::Serialize;
use std::sync::Arc;

/// Modes a run computes, for its damping, the initial shape and the step
/// checks (more if `damping.modes` asks for more).
pub const MODES: usize = 20;
/// Cycles the orbit metrics are taken over.
pub const METRIC_CYCLES: usize = 5;

/// Fewest steps per period of the highest computed mode that a run accepts:
/// below it the orbit is aliased (on the shipped case at 4.8 steps per
/// period of its galloping mode the measured frequency came out 15× too
/// low), whatever the scheme's stability. At 10 the average-acceleration
/// rule lengthens that period by (ω dt)²/12, 3.3 %.
pub const MIN_STEPS_PER_PERIOD: usize = 10;
/// Periods of the lowest mode a monitor keeps with
/// [`Transient::bounded_monitors`]: the last [`METRIC_CYCLES`] cycles of any
/// orbit down to a quarter of the lowest natural frequency, and the
/// [`crate::orbit::STATE_CYCLES`] cycles its state is judged over (with a
/// margin for the partial cycles at both ends) of any orbit at or above it.
pub const WINDOW_PERIODS: f64 = {
    let state = crate::orbit::STATE_CYCLES + 2;
    let shape = 4 * METRIC_CYCLES;
    (if state > shape { state } else { shape }) as f64
};

/// Receives the state at every output sample.
pub trait Sink {
    /// `q`, `v`: DOF displacement (m) and velocity (m/s) from the static
    /// state; `h`: additional horizontal tension of every span (N).
    ///
    /// # Errors
    /// [`Error::Output`] if the sample cannot be stored.
    fn sample(&mut self, t: f64, q: &[f64], v: &[f64], h: &[f64]) -> Result<(), Error>;

    /// The support reactions (N, total, global (x, y, z), one per support)
    /// of the sample handed to [`Sink::sample`] right after this call.
    ///
    /// # Errors
    /// [`Error::Output`] if they cannot be stored.
    fn reactions(&mut self, _t: f64, _reactions: &[[f64; 3]]) -> Result<(), Error> {
        Ok(())
    }
}

/// A sink that stores nothing.
#[derive(Debug, Default)]
pub struct Discard;

impl Sink for Discard {
    fn sample(&mut self, _: f64, _: &[f64], _: &[f64], _: &[f64]) -> Result<(), Error> {
        Ok(())
    }
}

/// One wire of a line's run (issue 23): its section and static state.
#[derive(Debug, Clone)]
pub struct RunWire {
    pub name: String,
    pub kind: WireKind,
    pub section: Section,
    pub state: StaticState,
}

/// The wires of a line's run beside its joined model, and what its
/// clearances are measured against.
#[derive(Debug, Clone)]
pub struct LineRun {
    /// In the line's order (the mesh's lines).
    pub wires: Vec<RunWire>,
    pub ground: Option<Ground>,
    pub clearance: Clearance,
}

/// Everything a run needs, prepared.
#[derive(Debug, Clone)]
pub struct Transient {
    /// The section; of a line ([`Self::line`]), its first wire's, which
    /// gives the shared solver, damping and output keys.
    pub section: Section,
    pub solver: Solver,
    /// The static state; of a line, its first wire's.
    pub state: StaticState,
    pub model: LinearModel,
    pub modes: Modes,
    /// The forcings of the run, applied in turn: the aerodynamic load, none
    /// without `[wind]` and `[aero]` (free vibration).
    pub loads: Loads,
    /// s, the step of the run: `[solver] dt`, or the one chosen.
    pub dt: f64,
    /// How the step was chosen; `None` when the case gives `[solver] dt`.
    pub step_choice: Option<StepChoice>,
    /// s, history the monitors keep; `None` (the default): all of it.
    pub monitor_window: Option<f64>,
    /// A line of several wires ([`Transient::prepare_line`]); `None` for
    /// a section.
    pub line: Option<LineRun>,
}

/// Per monitor, the summary of `gallop run`.
#[derive(Debug, Clone, Serialize)]
pub struct MonitorSummary {
    /// `span J mid-span`, or the label of a `[[monitor]]`.
    pub label: String,
    /// 1-based span.
    pub span: usize,
    /// m, static position (x, y, z) of the monitored node.
    pub position: [f64; 3],
    /// Orbit metrics over the last cycles; `None` if it did not oscillate.
    #[serde(flatten)]
    pub metrics: Option<OrbitMetrics>,
    /// With torsion, the twist over the same cycles; `None` (absent from
    /// the JSON) without torsion.
    #[serde(flatten)]
    pub twist: Option<TwistMetrics>,
}

/// What a run produced.
#[derive(Debug)]
pub struct Outcome {
    /// The mid-span monitors (span order), then the case's `[[monitor]]`s.
    pub monitors: Vec<Monitor>,
    /// Per support, the extremes of its reaction.
    pub reactions: Vec<ReactionSummary>,
    /// The extremes of every node's motion, over the whole run and its last
    /// [`Transient::envelope_window`].
    pub envelope: Envelope,
    /// N, largest end tension reached in each span (static end tension plus
    /// the dynamic addition h scaled by T_end / H).
    pub max_tension: Vec<f64>,
    pub steps: usize,
    /// Load-and-solve passes of Newmark's or HHT's load iteration over
    /// the run; `None` for RK4 and for free vibration (no load to iterate).
    pub load_passes: Option<u64>,
    /// Why the run stopped early, if it did.
    pub failure: Option<IntegrateError>,
    /// Where the run left the range of the linear model.
    pub validity: Validity,
    /// Of a line: the least clearance over the run of every pair of wires
    /// and of every phase to the ground, per span ([`clearance`]); empty
    /// for a section.
    pub clearances: Vec<RunClearance>,
}

impl Outcome {
    /// N, the largest end tension reached in any span.
    pub fn max_tension(&self) -> f64 {
        self.max_tension.iter().copied().fold(0.0, f64::max)
    }

    /// N, per span, the least total tension of any of its elements over the
    /// run (the validity guard's, [`crate::validity::SpanValidity::min_tension`]:
    /// the same linear tension as [`Self::max_tension`], at every element).
    pub fn min_tension_per_span(&self) -> Vec<f64> {
        (self.validity.spans.iter())
            .map(|s| s.min_tension.value)
            .collect()
    }

    /// N, the least total tension of any element of any span.
    pub fn min_tension(&self) -> f64 {
        (self.validity.spans.iter())
            .map(|s| s.min_tension.value)
            .fold(f64::INFINITY, f64::min)
    }

    /// Per span, its element-samples at or below zero tension
    /// ([`crate::validity::SpanValidity::slack`]).
    pub fn slack_per_span(&self) -> Vec<usize> {
        self.validity.spans.iter().map(|s| s.slack).collect()
    }

    /// Orbit metrics of every monitor.
    pub fn summaries(&self) -> Vec<MonitorSummary> {
        self.monitors
            .iter()
            .map(|m| {
                let metrics = m.metrics(METRIC_CYCLES);
                MonitorSummary {
                    label: m.label.clone(),
                    span: m.span + 1,
                    position: m.position,
                    twist: m.twist_metrics(metrics.as_ref(), METRIC_CYCLES),
                    metrics,
                }
            })
            .collect()
    }
}

/// The integrator of a run, set up (matrices factorised, RK4's step checked).
#[derive(Debug)]
pub enum Stepper {
    Rk4(Box<Rk4>),
    Newmark(Box<Newmark>),
}

impl Stepper {
    /// Load-and-solve passes of the implicit schemes' load iteration since
    /// the start; `None` for RK4.
    pub fn load_passes(&self) -> Option<u64> {
        match self {
            Stepper::Rk4(_) => None,
            Stepper::Newmark(s) => Some(s.passes()),
        }
    }

    /// The structure it integrates.
    pub fn structure(&self) -> &Arc<Structure> {
        match self {
            Stepper::Rk4(s) => s.structure(),
            Stepper::Newmark(s) => s.structure(),
        }
    }

    /// One step under `loads`.
    fn step(&mut self, state: &mut State, loads: &mut Loads) -> Result<(), IntegrateError> {
        match self {
            Stepper::Rk4(s) => s.step(state, loads),
            Stepper::Newmark(s) => s.step(state, loads),
        }
    }
}

/// m, the displacement beyond which a run counts as diverged: `solver`'s
/// `divergence_limit`, else a quarter of the shortest span of `state`.
fn divergence_limit(solver: &Solver, state: &StaticState) -> f64 {
    solver.divergence_limit.unwrap_or_else(|| {
        let shortest = state.spans.iter().map(|s| s.length());
        0.25 * shortest.fold(f64::INFINITY, f64::min)
    })
}

/// Refuses an initial amplitude at or above the divergence limit, before
/// the model is built: the run would count as diverged from its start.
fn check_initial_amplitude(
    section: &Section,
    solver: &Solver,
    state: &StaticState,
) -> Result<(), Error> {
    let (amplitude, limit) = (solver.initial_amplitude, divergence_limit(solver, state));
    // A velocity start's amplitude is a speed (m/s), not a displacement.
    if amplitude < limit || solver.initial == InitialKind::Velocity {
        return Ok(());
    }
    let whose = match solver.divergence_limit {
        Some(_) => "solver.divergence_limit",
        None => "a quarter of the shortest span, the default of solver.divergence_limit",
    };
    Err(CaseError::Invalid {
        path: section.label.clone(),
        key: "initial.amplitude".into(),
        reason: format!(
            "{amplitude} m is not below the divergence limit {limit:.4} m ({whose}): \
             the run would count as diverged from its start"
        ),
    }
    .into())
}

/// m, a half sine of `amplitude` over every span on the in-plane DOFs:
/// the default initial perturbation of a run.
pub fn half_sine(mesh: &Mesh, amplitude: f64) -> Vec<f64> {
    let mut q = vec![0.0; mesh.dofs.len()];
    for span in &mesh.spans {
        let count = (span.nodes.end - span.nodes.start - 1) as f64;
        for node in span.nodes.clone() {
            if let Some(d) = mesh.dofs.dof(node, DofKind::InPlane) {
                let s = (node - span.nodes.start) as f64 / count;
                q[d] = amplitude * (std::f64::consts::PI * s).sin();
            }
        }
    }
    q
}

/// The step of a run whose `[solver] dt` is left out: from the highest of
/// `modes` and, for RK4, the stability limit of `model` (the estimate
/// [`Rk4::new`] checks the step against).
fn choose_step(
    section: &Section,
    solver: &Solver,
    model: &LinearModel,
    modes: &Modes,
) -> Result<StepChoice, Error> {
    let rk4 = match solver.scheme {
        Scheme::Rk4 => {
            let structure = model.structure();
            let mut mass = structure.mass_solver()?;
            Some(stability::rk4_limit(&structure, &mut mass)?)
        }
        Scheme::Newmark { .. } | Scheme::Hht { .. } | Scheme::Energy => None,
    };
    Ok(time_step::choose(
        modes,
        rk4,
        solver.duration,
        &section.label,
    )?)
}

impl Transient {
    /// Solves the statics, assembles the model, computes the modes and
    /// builds the aerodynamic load.
    ///
    /// Without `[wind]` and `[aero]` the run is free vibration; without
    /// `[solver] dt` the step is chosen ([`time_step::choose`]).
    ///
    /// # Errors
    /// [`CaseError`] if `[solver]` is missing, or one of `[aero]` and
    /// `[wind]` without the other; any statics or modal failure.
    pub fn prepare(section: Section) -> Result<Self, Error> {
        let solver = section.solver.clone().ok_or_else(|| {
            section.missing(
                "solver",
                "a transient run needs a [solver] table (duration, and dt or not)",
            )
        })?;
        if section.wind.is_some() || section.aero.is_some() {
            section.require_aerodynamics(
                "a transient run with an aerodynamic load (leave out both [wind] and [aero] \
                 for free vibration)",
            )?;
        }
        let state = statics::solve(&section)?;
        check_initial_amplitude(&section, &solver, &state)?;
        let model = LinearModel::new(&section, &state);
        let aero = crate::load::aerodynamic(&section, &state, &model.mesh);
        Self::about(section, solver, state, model, aero, None)
    }

    /// [`Self::prepare`] for a line of several wires (issue 23) about the
    /// wires' static `states` (in its order): the line's mesh
    /// ([`Mesh::joined`], the interphase spacers included), each wire's own
    /// load on its DOFs ([`crate::load::LineLoad`]); the modes, damping
    /// ratios, step and solver are the line's, the shared keys read from
    /// the first wire. The towers are rigid: the wires meet only through
    /// the spacers.
    ///
    /// # Errors
    /// As [`Self::prepare`]; [`CaseError`] naming `solver.geometry` for the
    /// nonlinear geometry (not yet on a line).
    pub fn prepare_line(line: &Line, states: Vec<StaticState>) -> Result<Self, Error> {
        let first = &line.wires[0].section;
        let solver = first.solver.clone().ok_or_else(|| {
            first.missing(
                "solver",
                "a transient run needs a [solver] table (duration, and dt or not)",
            )
        })?;
        if solver.geometry == crate::model::solver::Geometry::Nonlinear {
            return Err(CaseError::Invalid {
                path: first.label.clone(),
                key: "solver.geometry".into(),
                reason: "\"nonlinear\" is not yet available on a line of several wires \
                         ([[phase]] tables): use \"linear\""
                    .into(),
            }
            .into());
        }
        if first.wind.is_some() || first.aero.is_some() {
            for w in &line.wires {
                w.section.require_aerodynamics(
                    "a transient run with an aerodynamic load (leave out both [wind] and \
                     [aero] for free vibration)",
                )?;
            }
        }
        check_initial_amplitude(first, &solver, &states[0])?;
        let parts: Vec<Mesh> = (line.wires.iter().zip(&states))
            .map(|(w, st)| Mesh::new(&w.section, st))
            .collect();
        let label = |w: usize| line.wires[w].section.label.clone();
        let mesh = Mesh::joined(parts.clone(), &line.spacers, label)?;
        let wires: Vec<_> = (line.wires.iter().map(|w| &w.section))
            .zip(&states)
            .collect();
        let aero = crate::load::aerodynamic_line(&wires, &parts, &mesh.lines)
            .map(|l| Box::new(l) as Box<dyn crate::load::Part>);
        let model = LinearModel::of_mesh(mesh);
        let run = LineRun {
            wires: (line.wires.iter().zip(states))
                .map(|(w, state)| RunWire {
                    name: w.name.clone(),
                    kind: w.kind,
                    section: w.section.clone(),
                    state,
                })
                .collect(),
            ground: line.ground.clone(),
            clearance: line.clearance,
        };
        let (section, state) = (first.clone(), run.wires[0].state.clone());
        Self::about(section, solver, state, model, aero, Some(run))
    }

    /// The run of `model` (of `section` about `state`, or of `line`'s
    /// wires) under `aero` (none: free vibration): its modes and damping,
    /// the step, the start's checks.
    fn about(
        section: Section,
        solver: Solver,
        state: StaticState,
        mut model: LinearModel,
        aero: Option<Box<dyn crate::load::Part>>,
        line: Option<LineRun>,
    ) -> Result<Self, Error> {
        let count = MODES.min(model.dof_count());
        let (modes, damping) = modal::with_damping(&model, &section, count, count)
            .map_err(|e| crate::validity::explain_uplift(&section, &state, e))?;
        model.set_damping(damping);
        let mut loads = Loads::new(model.dof_count());
        if let Some(aero) = aero {
            loads.push_boxed(aero);
        }
        let (dt, step_choice) = match solver.dt {
            Some(dt) => (dt, None),
            None => {
                let choice = choose_step(&section, &solver, &model, &modes)?;
                (choice.dt, Some(choice))
            }
        };
        let half_waves = solver.initial_velocity.half_waves;
        if solver.initial == InitialKind::Velocity && 2 * half_waves > section.elements_per_span {
            return Err(CaseError::Invalid {
                path: section.label.clone(),
                key: "initial.half_waves".into(),
                reason: format!(
                    "{half_waves} half sines need at least two elements each, and \
                     mesh.elements_per_span is {}",
                    section.elements_per_span
                ),
            }
            .into());
        }
        if solver.initial == InitialKind::Mode && solver.initial_mode >= modes.modes.len() {
            return Err(CaseError::Invalid {
                path: section.label.clone(),
                key: "initial.mode".into(),
                reason: format!(
                    "mode {} is not among the {} computed",
                    solver.initial_mode + 1,
                    modes.modes.len()
                ),
            }
            .into());
        }
        Ok(Self {
            section,
            solver,
            state,
            model,
            modes,
            loads,
            dt,
            step_choice,
            monitor_window: None,
            line,
        })
    }

    /// The section and static state of every wire, in the mesh's order:
    /// the section's own for a section.
    pub fn wires(&self) -> Vec<(&Section, &StaticState)> {
        match &self.line {
            Some(line) => (line.wires.iter())
                .map(|w| (&w.section, &w.state))
                .collect(),
            None => vec![(&self.section, &self.state)],
        }
    }

    /// Number of steps to cover the duration (a whole number of them, checked
    /// at validation or so chosen).
    pub fn steps(&self) -> usize {
        (self.solver.duration / self.dt).round().max(1.0) as usize
    }

    /// Makes the monitors keep only the latest [`WINDOW_PERIODS`] periods of
    /// the lowest mode (at least), enough for the orbit metrics: a run's
    /// memory then does not grow with its duration. The full histories go
    /// to the result files.
    pub fn bounded_monitors(&mut self) {
        let omega = self.modes.modes.first().map_or(0.0, |m| m.omega);
        if omega > 0.0 {
            self.monitor_window = Some(WINDOW_PERIODS * std::f64::consts::TAU / omega);
        }
    }

    /// The output samples the monitors keep at least: those of
    /// [`Self::monitor_window`] (`None`: all).
    pub fn monitor_samples(&self) -> Option<usize> {
        let sample_time = self.dt * self.solver.output_every as f64;
        (self.monitor_window).map(|w| (w / sample_time).ceil() as usize + 1)
    }

    /// The monitors of a run, empty: the mid-span of every span, then the
    /// case's `[[monitor]]` points.
    pub fn monitors(&self) -> Vec<Monitor> {
        let mesh = &self.model.mesh;
        let label = |j: usize| {
            let line = self.line.as_ref()?;
            let w = mesh.line_of_span(j);
            let local = j - mesh.line(w).spans.start;
            Some(format!(
                "{} span {} mid-span",
                line.wires[w].name,
                local + 1
            ))
        };
        (0..mesh.spans.len())
            .map(|j| match label(j) {
                Some(l) => Monitor::midspan(mesh, j).with_label(l),
                None => Monitor::midspan(mesh, j),
            })
            .chain(self.section.monitors.iter().map(|p| {
                Monitor::at_position(mesh, p.span, p.position).with_label(p.label.clone())
            }))
            .collect()
    }

    /// The initial displacement (m) of every DOF.
    pub fn initial_displacement(&self) -> Vec<f64> {
        let amplitude = self.solver.initial_amplitude;
        match self.solver.initial {
            InitialKind::Perturbation => half_sine(&self.model.mesh, amplitude),
            InitialKind::Velocity => vec![0.0; self.model.dof_count()],
            InitialKind::Mode => {
                let shape = self.modes.shapes.col(self.solver.initial_mode);
                let n = self.model.dof_count();
                let largest = (0..n).map(|i| shape[i].abs()).fold(0.0, f64::max);
                (0..n).map(|i| amplitude * shape[i] / largest).collect()
            }
        }
    }

    /// The initial velocity (m/s) of every DOF: zero but for a velocity
    /// start ([`initial::velocity`]).
    pub fn initial_velocity(&self) -> Vec<f64> {
        match self.solver.initial {
            InitialKind::Velocity => initial::velocity(
                &self.model.mesh,
                self.solver.initial_amplitude,
                self.solver.initial_velocity,
            ),
            InitialKind::Perturbation | InitialKind::Mode => vec![0.0; self.model.dof_count()],
        }
    }

    /// m, the displacement beyond which the run counts as diverged: the
    /// case's `divergence_limit`, else a quarter of the shortest span.
    pub fn divergence_limit(&self) -> f64 {
        divergence_limit(&self.solver, &self.state)
    }

    /// s, length of the last window of the span envelopes: [`METRIC_CYCLES`]
    /// periods of the lowest mode (so at least that many cycles of any
    /// orbit), at most the whole run.
    pub fn envelope_window(&self) -> f64 {
        let omega = self.modes.modes.first().map_or(0.0, |m| m.omega);
        let periods = METRIC_CYCLES as f64 * std::f64::consts::TAU / omega;
        periods.min(self.solver.duration)
    }

    /// Sets up the integrator of `[solver]`.
    ///
    /// # Errors
    /// [`IntegrateError::TimeStepTooLarge`] for RK4 above its stability
    /// limit (far below the modes' periods); for Newmark and HHT,
    /// unconditionally stable, [`IntegrateError::TimeStepTooCoarse`] for a
    /// step above a tenth of the period of the highest computed mode
    /// ([`MIN_STEPS_PER_PERIOD`]); a factorisation failure.
    pub fn stepper(&self) -> Result<Stepper, Error> {
        let structure = self.model.structure();
        let dt = self.dt;
        Ok(match self.solver.scheme {
            Scheme::Rk4 => Stepper::Rk4(Box::new(Rk4::new(structure, dt)?)),
            Scheme::Newmark { gamma, beta } => {
                let params = NewmarkParams {
                    gamma,
                    beta,
                    alpha: 0.0,
                };
                self.newmark(structure, params, dt)?
            }
            Scheme::Hht { alpha } => self.newmark(structure, NewmarkParams::hht(alpha), dt)?,
            // Validation keeps it to the nonlinear geometry (crate::nonlinear).
            Scheme::Energy => {
                return Err(CaseError::Invalid {
                    path: self.section.label.clone(),
                    key: "solver.scheme".into(),
                    reason: "\"energy\" needs geometry = \"nonlinear\"".into(),
                }
                .into())
            }
        })
    }

    fn newmark(
        &self,
        structure: Structure,
        params: NewmarkParams,
        dt: f64,
    ) -> Result<Stepper, Error> {
        if let Some((index, mode)) = self
            .modes
            .modes
            .iter()
            .take(MODES)
            .enumerate()
            .max_by(|a, b| a.1.omega.total_cmp(&b.1.omega))
        {
            let steps = MIN_STEPS_PER_PERIOD;
            let limit = std::f64::consts::TAU / mode.omega / steps as f64;
            if dt > limit {
                return Err(IntegrateError::TimeStepTooCoarse {
                    dt,
                    limit,
                    mode: index + 1,
                    omega: mode.omega,
                    steps,
                }
                .into());
            }
        }
        let mut scheme = Newmark::new(structure, params, dt)?;
        scheme.load = self.solver.load;
        Ok(Stepper::Newmark(Box::new(scheme)))
    }

    /// Integrates the run with a fresh [`Self::stepper`]; see [`Self::run_with`].
    ///
    /// # Errors
    /// As [`Self::stepper`] and [`Self::run_with`].
    pub fn run(
        &mut self,
        sink: &mut dyn Sink,
        progress: impl FnMut(f64),
    ) -> Result<Outcome, Error> {
        let mut stepper = self.stepper()?;
        self.run_with(&mut stepper, sink, progress)
    }

    /// Integrates the run, handing every output sample to `sink` and the
    /// simulated time to `progress`. A failure (divergence, no convergence)
    /// ends the run early and is returned in [`Outcome::failure`].
    ///
    /// # Errors
    /// [`Error`] if the sink fails.
    pub fn run_with(
        &mut self,
        stepper: &mut Stepper,
        sink: &mut dyn Sink,
        mut progress: impl FnMut(f64),
    ) -> Result<Outcome, Error> {
        let mut sampler = Sampler::new(self, stepper)?;
        let mut tensions = SpanTensions::new(&self.model, &self.wires());
        let mut state = State::at_rest(self.model.dof_count());
        state.q = self.initial_displacement();
        state.v = self.initial_velocity();
        let (limit, steps, every) = (
            self.divergence_limit(),
            self.steps(),
            self.solver.output_every,
        );
        tensions.update(&state.q);
        sampler.record(&state, &tensions.h, &mut self.loads, sink)?;
        let mut failure = None;
        let mut done = 0;
        for step in 1..=steps {
            if let Err(e) = stepper.step(&mut state, &mut self.loads) {
                failure = Some(e);
                break;
            }
            done = step;
            if let Err(e) = check_divergence(&state, limit) {
                failure = Some(e);
                break;
            }
            if step % every == 0 || step == steps {
                tensions.update(&state.q);
                sampler.record(&state, &tensions.h, &mut self.loads, sink)?;
                progress(state.t);
            }
        }
        Ok(sampler.finish(self, stepper, tensions, done, failure))
    }
}

/// [`IntegrateError::Diverged`] if a displacement of `state` exceeds
/// `limit` (m).
fn check_divergence(state: &State, limit: f64) -> Result<(), IntegrateError> {
    let largest = state.q.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if largest <= limit {
        return Ok(());
    }
    Err(IntegrateError::Diverged {
        t: state.t,
        cause: format!(
            "a displacement of {largest:.3} m exceeds the divergence limit {limit:.3} m \
             (solver.divergence_limit)"
        ),
    })
}

/// The spans' additional horizontal tension h (N) at a sample and the
/// largest end tension (N) reached so far.
struct SpanTensions<'a> {
    lowrank: &'a crate::linalg::ColumnBlocks,
    /// √(EA/L_e) per span: h_j = √(EA/L_e) (U_jᵀ q), U's column j being
    /// √(EA/L_e) b_j.
    scale: Vec<f64>,
    /// T_end / H of the static state per span.
    end_ratio: Vec<f64>,
    /// N, static largest end tension per span.
    static_max: Vec<f64>,
    max: Vec<f64>,
    h: Vec<f64>,
}

impl<'a> SpanTensions<'a> {
    /// Of `model`, meshed from `wires`' sections about their states.
    fn new(model: &'a LinearModel, wires: &[(&Section, &StaticState)]) -> Self {
        let scale = (model.mesh.spans.iter())
            .map(|s| (s.ea / s.effective_length).sqrt())
            .collect();
        let spans = || wires.iter().flat_map(|(_, state)| state.spans.iter());
        let end_ratio = spans()
            .map(|s| s.max_tension().0 / s.catenary.horizontal)
            .collect();
        let static_max: Vec<f64> = spans().map(|s| s.max_tension().0).collect();
        Self {
            lowrank: &model.lowrank,
            scale,
            end_ratio,
            max: static_max.clone(),
            h: vec![0.0; static_max.len()],
            static_max,
        }
    }

    /// h at displacements `q`, and the largest end tensions with it.
    fn update(&mut self, q: &[f64]) {
        for j in 0..self.h.len() {
            self.h[j] = self.scale[j] * self.lowrank.col_dot(j, q);
            let end = self.static_max[j] + self.h[j] * self.end_ratio[j];
            self.max[j] = self.max[j].max(end);
        }
    }
}

/// What a run records at every output sample: the monitors, the envelope,
/// the support reactions and their peaks, the validity guards, and the
/// sink.
struct Sampler {
    monitors: Vec<Monitor>,
    envelope: Envelope,
    reactions: SupportReactions,
    support_nodes: Vec<usize>,
    accelerations: Accelerations,
    /// N, per support, the load's share carried there directly.
    support_loads: Vec<[f64; 3]>,
    /// N, per support, its reaction at the sample.
    support_reactions: Vec<[f64; 3]>,
    peaks: ReactionRecord,
    guards: RunTracker,
    /// Of a line; `None` for a section.
    clearances: Option<ClearanceTracker>,
}

impl Sampler {
    /// Monitors (keeping [`Transient::monitor_window`]) and records for
    /// `run` stepped by `stepper`.
    fn new(run: &Transient, stepper: &Stepper) -> Result<Self, Error> {
        let window = run.monitor_samples();
        let monitors = (run.monitors().into_iter())
            .map(|m| match window {
                Some(w) => m.with_window(w),
                None => m,
            })
            .collect();
        let mesh = &run.model.mesh;
        let wires = run.wires();
        let reactions = SupportReactions::of_wires(&wires, &run.model);
        let left_supports = (wires.iter())
            .flat_map(|(section, state)| section.supports[..state.spans.len()].iter());
        let envelope = Envelope::new(
            mesh,
            left_supports.map(|s| s.x).collect(),
            run.solver.duration - run.envelope_window(),
        );
        Ok(Self {
            monitors,
            envelope,
            support_nodes: reactions.nodes().collect(),
            accelerations: Accelerations::new(stepper.structure().clone())?,
            support_loads: vec![[0.0; 3]; reactions.len()],
            support_reactions: vec![[0.0; 3]; reactions.len()],
            peaks: ReactionRecord::new(&reactions.kinds, &reactions.statics, window),
            guards: RunTracker::of_wires(&wires, mesh),
            clearances: run.line.as_ref().map(|l| ClearanceTracker::new(mesh, l)),
            reactions,
        })
    }

    /// Records `state` with the spans' tensions `h` (N) under `loads`.
    fn record(
        &mut self,
        state: &State,
        h: &[f64],
        loads: &mut Loads,
        sink: &mut dyn Sink,
    ) -> Result<(), Error> {
        for m in self.monitors.iter_mut() {
            m.record(state.t, &state.q);
        }
        self.envelope.record(state.t, &state.q);
        // The acceleration of the equation of motion at the sample, and the
        // loads' share at the support nodes from the same evaluation.
        let a = self.accelerations.solve(loads, state.t, &state.q, &state.v);
        for (l, &k) in self.support_loads.iter_mut().zip(&self.support_nodes) {
            *l = [0.0; 3];
            loads.add_nodal_load(k, l);
        }
        let reactions = &mut self.support_reactions;
        (self.reactions).dynamic_into(&state.q, &state.v, a, h, &self.support_loads, reactions);
        self.reactions.add_static(reactions);
        self.peaks.record(state.t, reactions);
        self.guards.record(state.t, &state.q, h, reactions);
        if let Some(c) = &mut self.clearances {
            c.record(state.t, &state.q);
        }
        sink.reactions(state.t, reactions)?;
        sink.sample(state.t, &state.q, &state.v, h)
    }

    /// The outcome of `run` after `steps` steps, stopped by `failure` if
    /// it was.
    fn finish(
        mut self,
        run: &Transient,
        stepper: &Stepper,
        tensions: SpanTensions,
        steps: usize,
        failure: Option<IntegrateError>,
    ) -> Outcome {
        if failure.is_none() {
            self.peaks.settle(&self.monitors, METRIC_CYCLES);
        }
        let validity = self.guards.finish(
            &run.wires(),
            &run.solver,
            run.dt,
            &self.envelope,
            &self.monitors,
        );
        Outcome {
            monitors: self.monitors,
            reactions: self.peaks.summaries,
            envelope: self.envelope,
            max_tension: tensions.max,
            steps,
            load_passes: stepper.load_passes().filter(|_| !run.loads.is_empty()),
            failure,
            validity,
            clearances: self.clearances.map_or(Vec::new(), ClearanceTracker::finish),
        }
    }
}
