//! `[solver]`, `[initial]` and `[output]`: how a transient run integrates and
//! what it writes. Units: s, m.

use crate::error::CaseError;
use serde::Deserialize;

/// Most time steps a run may take (10⁹: hours of stepping even for a single
/// span); a larger count is a mistyped dt or duration.
pub const MAX_STEPS: f64 = 1e9;

/// Default tolerance of [`LoadCoupling::Implicit`].
pub const DEFAULT_LOAD_TOLERANCE: f64 = 1e-10;

/// How a load that depends on the state enters a Newmark or HHT step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "lowercase", tag = "kind")]
pub enum LoadCoupling {
    /// F₁ at the new state, by fixed point until the increment of q is
    /// below `tolerance` relative to q.
    Implicit { tolerance: f64 },
    /// F₁ once, at the predicted state: one load evaluation and one solve
    /// per step.
    Explicit,
}

impl Default for LoadCoupling {
    fn default() -> Self {
        Self::Implicit {
            tolerance: DEFAULT_LOAD_TOLERANCE,
        }
    }
}

/// Integration scheme names of the case file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SchemeName {
    Rk4,
    Newmark,
    Hht,
    Energy,
}

/// `solver.aero_load` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AeroLoadName {
    Implicit,
    Explicit,
}

/// `[solver]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverTable {
    #[serde(default = "SolverTable::default_scheme")]
    pub scheme: SchemeName,
    /// s, fixed time step; chosen by the run when left out.
    pub dt: Option<f64>,
    /// s, simulated time.
    pub duration: f64,
    /// Steps between stored samples (monitors, result files).
    #[serde(default = "SolverTable::default_output_every")]
    pub output_every: i64,
    /// Newmark γ (scheme = "newmark").
    pub gamma: Option<f64>,
    /// Newmark β (scheme = "newmark").
    pub beta: Option<f64>,
    /// HHT α in [0, 1/3] (scheme = "hht").
    pub alpha: Option<f64>,
    /// m, a displacement magnitude beyond which the run is declared diverged.
    pub divergence_limit: Option<f64>,
    /// Relative tolerance of the implicit schemes' load iteration.
    pub load_tolerance: Option<f64>,
    /// Whether Newmark and HHT iterate the aerodynamic load to the new
    /// state ("implicit", the default) or take it once at the predicted
    /// state ("explicit").
    pub aero_load: Option<AeroLoadName>,
    /// "linear" (the default) or "nonlinear" ([`Geometry`]).
    #[serde(default)]
    pub geometry: Geometry,
}

impl SolverTable {
    fn default_scheme() -> SchemeName {
        SchemeName::Newmark
    }
    fn default_output_every() -> i64 {
        1
    }
}

/// How the run starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum InitialKind {
    /// At rest, displaced by a half-sine of the in-plane DOFs in every span.
    Perturbation,
    /// At rest, displaced along a natural mode.
    Mode,
    /// At the static state, moving with the velocity
    /// `amplitude · sin(half_waves · π · x / l)` (m/s) on every span.
    Velocity,
}

/// `initial.direction`: which DOFs of the interior nodes the velocity start
/// moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum VelocityDirection {
    /// Along the chord normal in the span's plane (up on a level span).
    InPlane,
    /// Along the normal of the span's plane (+y without wind).
    OutOfPlane,
}

/// The shape of [`InitialKind::Velocity`]: `half_waves` half sines per span
/// along `direction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct VelocityShape {
    /// n ≥ 1.
    pub half_waves: usize,
    pub direction: VelocityDirection,
}

impl Default for VelocityShape {
    fn default() -> Self {
        Self {
            half_waves: 1,
            direction: VelocityDirection::InPlane,
        }
    }
}

/// `[initial]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialTable {
    #[serde(default = "InitialTable::default_kind")]
    pub kind: InitialKind,
    /// m, largest displacement of the initial shape.
    #[serde(default = "InitialTable::default_amplitude")]
    pub amplitude: f64,
    /// 1-based mode number (kind = "mode").
    pub mode: Option<i64>,
    /// Half sines per span of the velocity (kind = "velocity"), default 1.
    pub half_waves: Option<i64>,
    /// DOFs the velocity moves (kind = "velocity"), default "in-plane".
    pub direction: Option<VelocityDirection>,
}

impl InitialTable {
    fn default_kind() -> InitialKind {
        InitialKind::Perturbation
    }
    fn default_amplitude() -> f64 {
        0.01
    }
}

impl Default for InitialTable {
    fn default() -> Self {
        Self {
            kind: Self::default_kind(),
            amplitude: Self::default_amplitude(),
            mode: None,
            half_waves: None,
            direction: None,
        }
    }
}

/// `[output]` as written.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputTable {
    /// Result file (HDF5), relative to the working directory.
    pub file: Option<String>,
}

/// A validated integration scheme.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Scheme {
    Rk4,
    Newmark {
        gamma: f64,
        beta: f64,
    },
    Hht {
        alpha: f64,
    },
    /// The energy-momentum midpoint rule of the nonlinear geometry
    /// ([`crate::nonlinear::newmark::Rule::EnergyMomentum`]).
    Energy,
}

impl Scheme {
    /// Name as in the case file.
    pub fn name(&self) -> &'static str {
        match self {
            Scheme::Rk4 => "rk4",
            Scheme::Newmark { .. } => "newmark",
            Scheme::Hht { .. } => "hht",
            Scheme::Energy => "energy",
        }
    }
}

/// The validated `[solver]` and `[initial]` tables.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Solver {
    pub scheme: Scheme,
    /// s, the fixed step of `[solver] dt`; `None` when left out: the run
    /// chooses it ([`crate::transient::time_step`]).
    pub dt: Option<f64>,
    /// s.
    pub duration: f64,
    pub output_every: usize,
    /// m.
    pub divergence_limit: Option<f64>,
    /// How Newmark and HHT take the aerodynamic load within a step (unused
    /// by RK4).
    pub load: LoadCoupling,
    pub initial: InitialKind,
    /// m; m/s for [`InitialKind::Velocity`].
    pub initial_amplitude: f64,
    /// 0-based mode index for [`InitialKind::Mode`].
    pub initial_mode: usize,
    pub geometry: Geometry,
    /// The shape of [`InitialKind::Velocity`] (unused by the other kinds).
    pub initial_velocity: VelocityShape,
}

impl Solver {
    /// Validates the tables; `label` names the case file in messages.
    ///
    /// # Errors
    /// [`CaseError::Invalid`] naming the key.
    pub fn from_tables(s: &SolverTable, i: &InitialTable, label: &str) -> Result<Self, CaseError> {
        let invalid = |key: &str, reason: String| CaseError::Invalid {
            path: label.to_string(),
            key: key.to_string(),
            reason,
        };
        let checker = super::Checker { path: label };
        let positive = |key: &str, v: f64| checker.positive(key, v);
        let dt = s.dt.map(|dt| positive("solver.dt", dt)).transpose()?;
        let duration = positive("solver.duration", s.duration)?;
        if let Some(dt) = dt {
            check_steps(dt, duration, &invalid)?;
        }
        if s.output_every < 1 {
            return Err(invalid(
                "solver.output_every",
                format!("must be a positive integer, got {}", s.output_every),
            ));
        }
        let misplaced = |key: &str, value: Option<f64>, scheme: &str| match value {
            Some(_) => Err(invalid(
                key,
                format!("applies only to scheme = \"{scheme}\""),
            )),
            None => Ok(()),
        };
        let scheme = match s.scheme {
            SchemeName::Rk4 => {
                misplaced(
                    "solver.load_tolerance",
                    s.load_tolerance,
                    "newmark\" or \"hht",
                )?;
                if s.aero_load.is_some() {
                    return Err(invalid(
                        "solver.aero_load",
                        "applies only to scheme = \"newmark\" or \"hht\" (RK4 takes the load explicitly at every stage)".into(),
                    ));
                }
                misplaced("solver.gamma", s.gamma, "newmark")?;
                misplaced("solver.beta", s.beta, "newmark")?;
                misplaced("solver.alpha", s.alpha, "hht")?;
                Scheme::Rk4
            }
            SchemeName::Newmark => {
                misplaced("solver.alpha", s.alpha, "hht")?;
                let gamma = s.gamma.unwrap_or(0.5);
                let beta = s.beta.unwrap_or(0.25);
                // Unconditional stability of Newmark-β: γ ≥ ½, β ≥ (γ + ½)²/4.
                if !(gamma.is_finite() && gamma >= 0.5) {
                    return Err(invalid(
                        "solver.gamma",
                        format!("must be at least 0.5, got {gamma}"),
                    ));
                }
                let minimum = 0.25 * (gamma + 0.5) * (gamma + 0.5);
                if !(beta.is_finite() && beta >= minimum - 1e-15) {
                    return Err(invalid(
                        "solver.beta",
                        format!("must be at least (gamma + 1/2)^2 / 4 = {minimum} for unconditional stability, got {beta}"),
                    ));
                }
                Scheme::Newmark { gamma, beta }
            }
            SchemeName::Hht => {
                misplaced("solver.gamma", s.gamma, "newmark")?;
                misplaced("solver.beta", s.beta, "newmark")?;
                let alpha = s.alpha.unwrap_or(0.05);
                if !(alpha.is_finite() && (0.0..=1.0 / 3.0).contains(&alpha)) {
                    return Err(invalid(
                        "solver.alpha",
                        format!("must be in [0, 1/3], got {alpha}"),
                    ));
                }
                Scheme::Hht { alpha }
            }
            SchemeName::Energy => {
                if s.geometry != Geometry::Nonlinear {
                    return Err(invalid(
                        "solver.scheme",
                        "\"energy\" steps the exact geometry only: it needs geometry = \"nonlinear\""
                            .into(),
                    ));
                }
                misplaced("solver.gamma", s.gamma, "newmark")?;
                misplaced("solver.beta", s.beta, "newmark")?;
                misplaced("solver.alpha", s.alpha, "hht")?;
                Scheme::Energy
            }
        };
        // The nonlinear geometry takes the wind inside each Newton iteration
        // (RK4 at each stage): the linear path's load iteration keys would do
        // nothing.
        if s.geometry == Geometry::Nonlinear {
            let keys = [
                ("solver.aero_load", s.aero_load.is_some()),
                ("solver.load_tolerance", s.load_tolerance.is_some()),
            ];
            if let Some((key, _)) = keys.iter().find(|(_, given)| *given) {
                return Err(invalid(
                    key,
                    "applies only to geometry = \"linear\": the nonlinear geometry takes the \
                     wind inside every Newton iteration, to the step's tolerance"
                        .into(),
                ));
            }
        }
        let divergence_limit = s
            .divergence_limit
            .map(|v| positive("solver.divergence_limit", v))
            .transpose()?;
        let load = match s.aero_load.unwrap_or(AeroLoadName::Implicit) {
            AeroLoadName::Implicit => {
                let tolerance = s.load_tolerance.unwrap_or(DEFAULT_LOAD_TOLERANCE);
                if !(tolerance > 0.0 && tolerance <= 1e-3) {
                    return Err(invalid(
                        "solver.load_tolerance",
                        format!("must be positive and at most 1e-3, got {tolerance}"),
                    ));
                }
                LoadCoupling::Implicit { tolerance }
            }
            AeroLoadName::Explicit => {
                misplaced(
                    "solver.load_tolerance",
                    s.load_tolerance,
                    "newmark\" or \"hht\" with aero_load = \"implicit",
                )?;
                LoadCoupling::Explicit
            }
        };
        let amplitude = i.amplitude;
        if !(amplitude.is_finite() && amplitude >= 0.0) {
            return Err(invalid(
                "initial.amplitude",
                format!("must be finite and not negative, got {amplitude}"),
            ));
        }
        let initial_mode = match (i.kind, i.mode) {
            (InitialKind::Mode, Some(m)) if m >= 1 => (m - 1) as usize,
            (InitialKind::Mode, Some(m)) => {
                return Err(invalid(
                    "initial.mode",
                    format!("modes are numbered from 1, got {m}"),
                ))
            }
            (InitialKind::Mode, None) => {
                return Err(invalid(
                    "initial.mode",
                    "missing: kind = \"mode\" needs the mode number".into(),
                ))
            }
            (InitialKind::Perturbation | InitialKind::Velocity, Some(_)) => {
                return Err(invalid(
                    "initial.mode",
                    "applies only to kind = \"mode\"".into(),
                ))
            }
            (InitialKind::Perturbation | InitialKind::Velocity, None) => 0,
        };
        let initial_velocity = velocity_shape(i, &invalid)?;
        Ok(Self {
            scheme,
            dt,
            duration,
            output_every: s.output_every as usize,
            divergence_limit,
            load,
            initial: i.kind,
            initial_amplitude: amplitude,
            initial_mode,
            geometry: s.geometry,
            initial_velocity,
        })
    }
}

/// `solver.geometry`: how the spans move in a transient run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Geometry {
    /// Small motion about the static state (the linear model).
    #[default]
    Linear,
    /// Exact geometry, tension-only bars ([`crate::nonlinear`]).
    Nonlinear,
}

/// The velocity start's `half_waves` and `direction`, refused with any other
/// kind.
fn velocity_shape(
    i: &InitialTable,
    invalid: &impl Fn(&str, String) -> CaseError,
) -> Result<VelocityShape, CaseError> {
    if i.kind != InitialKind::Velocity {
        for (key, given) in [
            ("initial.half_waves", i.half_waves.is_some()),
            ("initial.direction", i.direction.is_some()),
        ] {
            if given {
                return Err(invalid(key, "applies only to kind = \"velocity\"".into()));
            }
        }
        return Ok(VelocityShape::default());
    }
    let half_waves = match i.half_waves {
        None => 1,
        Some(n) if n >= 1 => n as usize,
        Some(n) => {
            return Err(invalid(
                "initial.half_waves",
                format!("must be a whole number of half sines, at least 1, got {n}"),
            ))
        }
    };
    Ok(VelocityShape {
        half_waves,
        direction: i.direction.unwrap_or(VelocityDirection::InPlane),
    })
}

/// Refuses a given step longer than the duration, one that does not divide
/// it into a whole number of steps (to round-off: a duration the steps do
/// not fill would be silently shortened or lengthened), or one that makes
/// more than [`MAX_STEPS`].
fn check_steps(
    dt: f64,
    duration: f64,
    invalid: &impl Fn(&str, String) -> CaseError,
) -> Result<(), CaseError> {
    if dt > duration {
        return Err(invalid(
            "solver.dt",
            format!("the step {dt} s is longer than the duration {duration} s"),
        ));
    }
    let steps = duration / dt;
    let whole = steps.round();
    if (steps - whole).abs() > 1e-9 * whole {
        return Err(invalid(
            "solver.duration",
            format!(
                "{duration} s is not a whole number of steps of dt = {dt} s ({steps:.4} \
                 steps); take {} s or {} s",
                rounded(steps.floor() * dt),
                rounded(steps.ceil() * dt)
            ),
        ));
    }
    if whole > MAX_STEPS {
        return Err(invalid(
            "solver.dt",
            format!(
                "{dt} s makes {whole:.3e} steps of the duration {duration} s; at most \
                 {MAX_STEPS:e} are allowed"
            ),
        ));
    }
    Ok(())
}

/// `x` to nine decimals, for a message (0.08 rather than 0.08000000000000002).
fn rounded(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}
