//! The physical description of a line section, validated from a case file.
//!
//! Units: SI throughout (m, kg, s, N); angles in radians inside, degrees only in
//! the case file's `_deg` keys. Axes: x horizontal along the line from the first
//! support, y horizontal across it (downwind positive), z up.

pub mod bundle;
pub mod case;
pub mod clearance;
pub mod damping;
pub mod devices;
pub mod interphase;
pub mod line;
pub mod solver;
pub mod spoiler;
pub mod subconductors;
pub mod torsion;

use crate::aero::{Coefficients, Wind};
use crate::error::CaseError;
pub use bundle::Bundle;
pub use case::MassKind;
use case::{CaseFile, SupportKindName};
pub use devices::{Damper, DetuningPendulum, PointMass, TorsionalDamper};
pub use spoiler::Spoiler;
use std::path::Path;
pub use torsion::{Torsion, TwistHold};

/// N, the conductor axial stiffness from which a case is refused.
const MAX_EA: f64 = 1e12;

/// Elements a section may have in all (10⁶: 200 spans of 5,000). The modal
/// solve of 900,000 elements asked for 1.5 GB in one block (audit of
/// 2026-12-17); beyond this a case is more likely a typing error.
const MAX_ELEMENTS: usize = 1_000_000;

/// The bare conductor.
#[derive(Debug, Clone, PartialEq)]
pub struct Conductor {
    /// m, bare outer diameter.
    pub diameter: f64,
    /// kg/m of unstretched length.
    pub mass_per_length: f64,
    /// N, axial stiffness.
    pub ea: f64,
    /// N, rated tensile strength, if known.
    pub rated_strength: Option<f64>,
}

/// An ice accretion.
#[derive(Debug, Clone, PartialEq)]
pub struct Ice {
    /// kg/m of unstretched conductor length.
    pub mass_per_length: f64,
    /// m, aerodynamic reference diameter with ice.
    pub diameter: f64,
    /// rad, ice orientation θ relative to the wind.
    pub angle: f64,
    /// kg/m³, `[ice] density` (glaze by default); used by ice-thickness sweeps.
    pub density: f64,
    /// `iced[j]` tells whether span j (0-based) carries the ice.
    pub iced: Vec<bool>,
}

/// How a support holds the conductor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SupportKind {
    /// The conductor is fixed at the attachment point.
    DeadEnd,
    /// A rigid string of `length` (m) and `mass` (kg) hinged at the support
    /// point, with `drag_area` (m², C_D A) for the mean wind's drag on it.
    Suspension {
        length: f64,
        mass: f64,
        drag_area: f64,
    },
}

/// A tower.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Support {
    /// m along the line.
    pub x: f64,
    /// m across the line (+y downwind), shared by every support of the
    /// section.
    pub y: f64,
    /// m, attachment height (dead-end) or hinge height (suspension).
    pub z: f64,
    pub kind: SupportKind,
}

impl Support {
    /// m, (x, y, z) of the attachment point (dead-end) or of the string's
    /// hinge (suspension).
    pub fn hinge(&self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }

    /// m, height of the conductor clamp when the string hangs vertically.
    pub fn clamp_height_at_rest(&self) -> f64 {
        match self.kind {
            SupportKind::DeadEnd => self.z,
            SupportKind::Suspension { length, .. } => self.z - length,
        }
    }
}

/// What fixes the unstretched lengths at the reference state (bare conductor,
/// strings vertical).
#[derive(Debug, Clone, PartialEq)]
pub enum TensionTarget {
    /// N, horizontal tension common to all spans.
    Horizontal(f64),
    /// m, mid-span sag of the first span.
    Sag(f64),
    /// m, unstretched length of each span.
    UnstretchedLengths(Vec<f64>),
}

/// An extra monitored point of a transient, from `[[monitor]]`.
#[derive(Debug, Clone, PartialEq)]
pub struct MonitorPoint {
    /// 0-based span.
    pub span: usize,
    /// Fraction (0 … 1) of the span's length along the line (x) from its
    /// left support.
    pub position: f64,
    pub label: String,
}

/// A validated line section: what every analysis starts from.
#[derive(Debug, Clone)]
pub struct Section {
    pub title: String,
    /// m/s².
    pub gravity: f64,
    pub conductor: Conductor,
    pub ice: Option<Ice>,
    pub supports: Vec<Support>,
    pub tension: TensionTarget,
    pub elements_per_span: usize,
    /// The element mass matrix (`mesh.mass`).
    pub mass: MassKind,
    /// Fraction of critical damping (`damping.ratio`).
    pub damping_ratio: f64,
    /// How that ratio is applied (`damping.model`).
    pub damping_model: damping::DampingModel,
    /// Aerodynamic coefficients of the section (iced if `ice` is set).
    pub aero: Option<Coefficients>,
    /// The steady mean wind.
    pub wind: Option<Wind>,
    /// Time integration (`[solver]`, `[initial]`), if the case has one.
    pub solver: Option<solver::Solver>,
    /// Result file from `[output] file`.
    pub output_file: Option<String>,
    /// Extra monitored points (`[[monitor]]`), besides every mid-span.
    pub monitors: Vec<MonitorPoint>,
    /// Concentrated masses (`[[point_mass]]`).
    pub point_masses: Vec<PointMass>,
    /// Dashpots to ground (`[[damper]]`).
    pub dampers: Vec<Damper>,
    /// The twist DOF (`[conductor] torsional_stiffness` and the other
    /// torsion keys), if switched on.
    pub torsion: Option<Torsion>,
    /// The ground under the line (`[ground]`).
    pub ground: Option<clearance::Ground>,
    /// Required clearances (`[clearance]`).
    pub clearance: clearance::Clearance,
    // Bundles and the twist's devices (issue 24).
    /// The bundle (`[conductor] bundle`), if the conductor is one; then
    /// `conductor`, `ice`, `tension` and `torsion` above are its equivalent
    /// chain's ([`bundle`]).
    pub bundle: Option<Bundle>,
    /// Detuning pendulums (`[[pendulum]]`).
    pub pendulums: Vec<DetuningPendulum>,
    /// Rotational dashpots on the twist (`[[torsional_damper]]`).
    pub torsional_dampers: Vec<TorsionalDamper>,
    /// Airflow spoilers (`[[spoiler]]`), in case order.
    pub spoilers: Vec<Spoiler>,
    /// The case file's text, kept for result files.
    pub source: String,
    /// Where the case came from (a file path), for messages.
    pub label: String,
}

impl Section {
    /// Reads, parses and validates a case file.
    ///
    /// # Errors
    /// [`CaseError`] naming the file and the offending key.
    pub fn from_file(path: &Path) -> Result<Self, CaseError> {
        let (text, label) = case::read_text(path)?;
        Self::from_toml(&text, &label)
    }

    /// Parses and validates case text; `label` names it in messages.
    ///
    /// # Errors
    /// [`CaseError`] naming the offending key.
    pub fn from_toml(text: &str, label: &str) -> Result<Self, CaseError> {
        let case: CaseFile = case::parse_toml(text, label)?;
        Self::from_case(case, text, label)
    }

    /// Validates a parsed case file.
    ///
    /// # Errors
    /// [`CaseError::Invalid`] naming the offending key.
    pub fn from_case(case: CaseFile, text: &str, label: &str) -> Result<Self, CaseError> {
        let check = Checker { path: label };
        if !case.phases.is_empty() {
            return Err(check.invalid(
                "phase",
                format!(
                    "a line of {} wires ([[phase]] tables): `gallop static`, `modes`, \
                     `stability`, `run` and `ellipses` read it (and `gallop.Line` in \
                     Python); this command reads single-conductor cases only for now",
                    case.phases.len()
                ),
            ));
        }
        if !case.interphase_spacers.is_empty() {
            return Err(check.invalid(
                "interphase_spacer",
                "joins two phases: describe the line's wires in [[phase]] tables \
                 (docs/phases.md)",
            ));
        }
        let gravity = check.positive("gravity", case.gravity)?;
        let c = &case.conductor;
        let conductor = Conductor {
            diameter: check.positive("conductor.diameter", c.diameter)?,
            mass_per_length: check.positive("conductor.mass_per_length", c.mass_per_length)?,
            ea: check.positive("conductor.ea", c.ea).and_then(|ea| {
                // A solid steel bar of 1 m² has EA = 2·10¹¹ N; far beyond a
                // conductor, EA ruins the conditioning of the stretching terms.
                if ea < MAX_EA {
                    Ok(ea)
                } else {
                    Err(check.invalid(
                        "conductor.ea",
                        format!("{ea:e} N is beyond any conductor (must be below {MAX_EA:e} N)"),
                    ))
                }
            })?,
            rated_strength: c
                .rated_strength
                .map(|v| check.positive("conductor.rated_strength", v))
                .transpose()?,
        };

        let supports = case
            .supports
            .iter()
            .enumerate()
            .map(|(i, s)| check.support(i, s))
            .collect::<Result<Vec<_>, _>>()?;
        check.support_order(&supports)?;
        let span_count = supports.len() - 1;

        let ice = case
            .ice
            .as_ref()
            .map(|ice| check.ice(ice, &conductor, span_count))
            .transpose()?;

        let tension = check.tension(&case.tension, span_count)?;
        let elements = case.mesh.elements_per_span;
        if !(2..=1_000_000).contains(&elements) {
            return Err(check.invalid(
                "mesh.elements_per_span",
                format!("must be an integer from 2 to 1000000, got {elements}"),
            ));
        }
        let total = elements as usize * span_count;
        if total > MAX_ELEMENTS {
            return Err(check.invalid(
                "mesh.elements_per_span",
                format!(
                    "{elements} elements in each of {span_count} spans make {total}; at most \
                     {MAX_ELEMENTS} are allowed in a section"
                ),
            ));
        }
        let damping_ratio = case.damping.ratio;
        if !(damping_ratio.is_finite() && (0.0..1.0).contains(&damping_ratio)) {
            return Err(check.invalid(
                "damping.ratio",
                format!("must be in [0, 1), got {damping_ratio}"),
            ));
        }
        let damping_model = damping::validate(&case.damping, label)?;

        // A bundle's `subconductor_tables` are read with the bundle below.
        let aero = (case.aero.as_ref())
            .filter(|a| a.subconductor_tables.is_none())
            .map(|a| a.validate(label))
            .transpose()?;
        let wind = case.wind.as_ref().map(|w| w.validate(label)).transpose()?;
        if case.solver.is_none() && case.initial.is_some() {
            return Err(check.invalid(
                "initial",
                "applies only to a transient run: add a [solver] table (or leave out [initial])",
            ));
        }
        let initial = case.initial.clone().unwrap_or_default();
        let solver = case
            .solver
            .as_ref()
            .map(|s| solver::Solver::from_tables(s, &initial, label))
            .transpose()?;
        let monitors = check.monitors(&case.monitors, span_count)?;
        let point_masses = devices::point_masses(&case.point_masses, span_count, label)?;
        let dampers = devices::dampers(&case.dampers, span_count, label)?;
        let torsion = torsion::validate(&case, &conductor, ice.as_ref(), damping_ratio, label)?;
        // Bundles and the twist's devices (issue 24): the keys above were
        // one subconductor's; the section carries the equivalent chain.
        let twist_on = torsion.is_some();
        let pendulums = devices::pendulums(&case.pendulums, span_count, twist_on, label)?;
        let torsional_dampers =
            devices::torsional_dampers(&case.torsional_dampers, span_count, twist_on, label)?;
        let bundle = (case.conductor.bundle.as_ref())
            .map(|b| {
                let eccentric = torsion.as_ref().is_some_and(|t| t.eccentricity > 0.0);
                let context = bundle::AeroContext {
                    table: case.aero.as_ref(),
                    coefficients: aero.as_ref(),
                    partly_iced: ice.as_ref().is_some_and(|i| i.iced.contains(&false)),
                    tension: &tension,
                    ice_angle: ice.as_ref().map_or(0.0, |i| i.angle),
                };
                bundle::validate(b, &conductor, (twist_on, eccentric), context, label)
            })
            .transpose()?;
        let lengths: Vec<f64> = supports.windows(2).map(|s| s[1].x - s[0].x).collect();
        subconductors::check_section(&case, bundle.as_ref().map(|b| b.model), &lengths, label)?;
        if bundle.is_none()
            && case
                .aero
                .as_ref()
                .is_some_and(|a| a.subconductor_tables.is_some())
        {
            return Err(check.invalid(
                "aero.subconductor_tables",
                "applies to a bundle ([conductor] bundle) only; give [aero] table for a single \
                 conductor",
            ));
        }
        let spoilers = spoiler::spoilers(
            &case.spoilers,
            spoiler::SpoilerContext {
                span_count,
                elements_per_span: elements as usize,
                aero: aero.is_some(),
                torsion: twist_on,
                bundle: bundle.is_some(),
                nonlinear: solver
                    .as_ref()
                    .is_some_and(|s| s.geometry == solver::Geometry::Nonlinear),
            },
            label,
        )?;
        let (conductor, ice, tension, torsion, aero) = match (&bundle, torsion) {
            (Some(b), Some(t)) => {
                let diameter = ice.as_ref().map_or(conductor.diameter, |i| i.diameter);
                let aero = b.equivalent_coefficients(diameter);
                let (c, i, h, t) = b.equivalent(ice, tension, t);
                (c, i, h, Some(t), aero)
            }
            (_, torsion) => (conductor, ice, tension, torsion, aero),
        };
        let x_range = (supports[0].x, supports[span_count].x);
        let ground = case
            .ground
            .as_ref()
            .map(|g| clearance::ground(g, x_range, label))
            .transpose()?;
        let clearance = case
            .clearance
            .as_ref()
            .map(|c| clearance::clearance(c, ground.is_some(), label))
            .transpose()?
            .unwrap_or_default();
        if case.output.file.as_deref().is_some_and(str::is_empty) {
            return Err(check.invalid("output.file", "must name a file, got an empty path"));
        }

        Ok(Self {
            title: case.title,
            gravity,
            conductor,
            ice,
            supports,
            tension,
            elements_per_span: elements as usize,
            mass: case.mesh.mass,
            damping_ratio,
            damping_model,
            aero,
            wind,
            solver,
            output_file: case.output.file.clone(),
            monitors,
            point_masses,
            dampers,
            torsion,
            ground,
            clearance,
            bundle,
            pendulums,
            torsional_dampers,
            spoilers,
            source: text.to_string(),
            label: label.to_string(),
        })
    }

    /// The error for a table or key the case lacks: `why` says what needs it.
    pub fn missing(&self, key: &str, why: &str) -> CaseError {
        CaseError::Invalid {
            path: self.label.clone(),
            key: key.into(),
            reason: format!("missing: {why}"),
        }
    }

    /// The `[aero]` coefficients and `[wind]` that `what` (e.g. "a transient
    /// run") needs.
    ///
    /// # Errors
    /// [`CaseError::Invalid`] naming the missing table.
    pub fn require_aerodynamics(&self, what: &str) -> Result<(&Coefficients, &Wind), CaseError> {
        let missing = |key: &str, needs: &str| self.missing(key, &format!("{what} needs {needs}"));
        let wind = self
            .wind
            .as_ref()
            .ok_or_else(|| missing("wind", "the mean wind (a [wind] table)"))?;
        let aero = self
            .aero
            .as_ref()
            .ok_or_else(|| missing("aero", "aerodynamic coefficients (an [aero] table)"))?;
        Ok((aero, wind))
    }

    /// Number of spans (supports minus one).
    pub fn span_count(&self) -> usize {
        self.supports.len() - 1
    }

    /// kg/m of unstretched length carried by span `j` (0-based), ice included if
    /// `with_ice` and the span is iced.
    pub fn mass_per_length(&self, j: usize, with_ice: bool) -> f64 {
        let ice = match &self.ice {
            Some(ice) if with_ice && ice.iced[j] => ice.mass_per_length,
            _ => 0.0,
        };
        self.conductor.mass_per_length + ice
    }

    /// N/m of unstretched length: weight of span `j`.
    pub fn weight_per_length(&self, j: usize, with_ice: bool) -> f64 {
        self.mass_per_length(j, with_ice) * self.gravity
    }

    /// N, global (x, y, z): the mean wind's drag on the string of support
    /// `i`, ½ ρ (C_D A) U² along the wind (0, cos β, sin β), spread evenly
    /// over the string (so it acts at mid-length, like the weight). Zero for
    /// a dead-end, without wind, or without `insulator_drag_area`.
    pub fn string_drag(&self, i: usize) -> [f64; 3] {
        match (self.supports[i].kind, &self.wind) {
            (SupportKind::Suspension { drag_area, .. }, Some(w)) => {
                let d = 0.5 * w.air_density * drag_area * w.speed * w.speed;
                [0.0, d * w.incidence.cos(), d * w.incidence.sin()]
            }
            _ => [0.0; 3],
        }
    }
}

/// The 0-based index of the 1-based span number `span` of a section of
/// `span_count` spans, or why it names none.
fn span_index(span: i64, span_count: usize) -> Result<usize, String> {
    if span < 1 || span as usize > span_count {
        Err(format!(
            "span {span} does not exist: spans are numbered 1 to {span_count}"
        ))
    } else {
        Ok(span as usize - 1)
    }
}

/// Validation helpers that know the file label for messages.
struct Checker<'a> {
    path: &'a str,
}

impl Checker<'_> {
    fn invalid(&self, key: impl Into<String>, reason: impl Into<String>) -> CaseError {
        CaseError::Invalid {
            path: self.path.to_string(),
            key: key.into(),
            reason: reason.into(),
        }
    }

    fn finite(&self, key: &str, value: f64) -> Result<f64, CaseError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.invalid(key, format!("must be finite, got {value}")))
        }
    }

    fn positive(&self, key: &str, value: f64) -> Result<f64, CaseError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(key, format!("must be positive and finite, got {value}")))
        }
    }

    fn support(&self, i: usize, s: &case::SupportTable) -> Result<Support, CaseError> {
        let key = |name: &str| format!("support[{}].{name}", i + 1);
        let x = self.finite(&key("x"), s.x)?;
        let y = self.finite(&key("y"), s.y.unwrap_or(0.0))?;
        let z = s.z.ok_or_else(|| {
            self.invalid(
                key("z"),
                "missing: the attachment height (dead-end) or the string's hinge height (m)",
            )
        })?;
        let z = self.finite(&key("z"), z)?;
        let kind = match s.kind {
            SupportKindName::DeadEnd => {
                for (name, value) in [
                    ("insulator_length", s.insulator_length),
                    ("insulator_mass", s.insulator_mass),
                    ("insulator_drag_area", s.insulator_drag_area),
                ] {
                    if value.is_some() {
                        return Err(self.invalid(
                            key(name),
                            "a dead-end holds the conductor directly; remove the key or make the support a suspension",
                        ));
                    }
                }
                SupportKind::DeadEnd
            }
            SupportKindName::Suspension => {
                let length = s.insulator_length.ok_or_else(|| {
                    self.invalid(
                        key("insulator_length"),
                        "missing: a suspension needs its string length (m)",
                    )
                })?;
                let mass = s.insulator_mass.ok_or_else(|| {
                    self.invalid(
                        key("insulator_mass"),
                        "missing: a suspension needs its string mass (kg)",
                    )
                })?;
                let mass = self.finite(&key("insulator_mass"), mass)?;
                if mass < 0.0 {
                    return Err(self.invalid(
                        key("insulator_mass"),
                        format!("must not be negative, got {mass}"),
                    ));
                }
                let drag_area = self.finite(
                    &key("insulator_drag_area"),
                    s.insulator_drag_area.unwrap_or(0.0),
                )?;
                if drag_area < 0.0 {
                    return Err(self.invalid(
                        key("insulator_drag_area"),
                        format!("must not be negative, got {drag_area}"),
                    ));
                }
                SupportKind::Suspension {
                    length: self.positive(&key("insulator_length"), length)?,
                    mass,
                    drag_area,
                }
            }
        };
        Ok(Support { x, y, z, kind })
    }

    fn monitors(
        &self,
        tables: &[case::MonitorTable],
        span_count: usize,
    ) -> Result<Vec<MonitorPoint>, CaseError> {
        let mut points: Vec<MonitorPoint> = Vec::with_capacity(tables.len());
        for (k, m) in tables.iter().enumerate() {
            let key = |name: &str| format!("monitor[{}].{name}", k + 1);
            let span = span_index(m.span, span_count).map_err(|r| self.invalid(key("span"), r))?;
            let position = m.position;
            if !(position.is_finite() && (0.0..=1.0).contains(&position)) {
                return Err(self.invalid(
                    key("position"),
                    format!("must be a fraction of the span from 0 to 1, got {position}"),
                ));
            }
            let label = match &m.label {
                Some(l) if l.trim().is_empty() => {
                    return Err(self.invalid(key("label"), "must not be empty"))
                }
                Some(l) => l.trim().to_string(),
                None => format!("span {} at {position}", m.span),
            };
            if let Some(i) = points.iter().position(|p| p.label == label) {
                return Err(self.invalid(
                    key("label"),
                    format!("`{label}` is already the label of monitor[{}]", i + 1),
                ));
            }
            points.push(MonitorPoint {
                span,
                position,
                label,
            });
        }
        Ok(points)
    }

    fn support_order(&self, supports: &[Support]) -> Result<(), CaseError> {
        if supports.len() < 2 {
            return Err(self.invalid(
                "support",
                format!(
                    "a section needs at least two supports, got {}",
                    supports.len()
                ),
            ));
        }
        for (i, pair) in supports.windows(2).enumerate() {
            if pair[1].x <= pair[0].x {
                return Err(self.invalid(
                    format!("support[{}].x", i + 2),
                    format!(
                        "supports must be in increasing x: {} m does not exceed the previous {} m",
                        pair[1].x, pair[0].x
                    ),
                ));
            }
        }
        // One line hangs in one vertical plane of supports for now; a second
        // phase on the same towers is a second line at another y (issue 23).
        if let Some(i) = supports.iter().position(|s| s.y != supports[0].y) {
            return Err(self.invalid(
                format!("support[{}].y", i + 1),
                format!(
                    "every support of a line must have the same y for now: {} m differs from \
                     support[1].y = {} m",
                    supports[i].y, supports[0].y
                ),
            ));
        }
        let last = supports.len() - 1;
        for i in [0, last] {
            if supports[i].kind != SupportKind::DeadEnd {
                return Err(self.invalid(
                    format!("support[{}].kind", i + 1),
                    "the first and the last support of a section must be dead-ends",
                ));
            }
        }
        Ok(())
    }

    fn ice(
        &self,
        ice: &case::IceTable,
        conductor: &Conductor,
        span_count: usize,
    ) -> Result<Ice, CaseError> {
        let mass_per_length = match (ice.mass_per_length, ice.area) {
            (Some(m), None) => self.positive("ice.mass_per_length", m)?,
            (None, Some(a)) => {
                self.positive("ice.area", a)? * self.positive("ice.density", ice.density)?
            }
            (Some(_), Some(_)) => {
                return Err(self.invalid(
                    "ice.area",
                    "give either ice.mass_per_length or ice.area, not both",
                ))
            }
            (None, None) => {
                return Err(self.invalid(
                    "ice.mass_per_length",
                    "missing: give ice.mass_per_length (kg/m) or ice.area (m^2)",
                ))
            }
        };
        let diameter = match ice.diameter {
            Some(d) => {
                let d = self.positive("ice.diameter", d)?;
                if d < conductor.diameter {
                    return Err(self.invalid(
                        "ice.diameter",
                        format!(
                            "the iced diameter {d} m is smaller than the bare conductor's {} m",
                            conductor.diameter
                        ),
                    ));
                }
                d
            }
            None => conductor.diameter,
        };
        let angle = self.finite("ice.angle_deg", ice.angle_deg)?.to_radians();
        let mut iced = vec![ice.spans.is_none(); span_count];
        if ice.spans.as_ref().is_some_and(Vec::is_empty) {
            return Err(self.invalid(
                "ice.spans",
                "names no span: list the iced spans, or leave the key out to ice them all",
            ));
        }
        for &k in ice.spans.iter().flatten() {
            if k < 1 || k as usize > span_count {
                return Err(self.invalid(
                    "ice.spans",
                    format!("span {k} does not exist: spans are numbered 1 to {span_count}"),
                ));
            }
            if iced[k as usize - 1] {
                return Err(self.invalid("ice.spans", format!("span {k} is listed twice")));
            }
            iced[k as usize - 1] = true;
        }
        Ok(Ice {
            mass_per_length,
            diameter,
            angle,
            density: self.positive("ice.density", ice.density)?,
            iced,
        })
    }

    fn tension(
        &self,
        t: &case::TensionTable,
        span_count: usize,
    ) -> Result<TensionTarget, CaseError> {
        let given = [
            t.horizontal.is_some(),
            t.sag.is_some(),
            t.unstretched_length.is_some(),
        ]
        .iter()
        .filter(|&&g| g)
        .count();
        if given != 1 {
            return Err(self.invalid(
                "tension",
                format!("give exactly one of horizontal, sag, unstretched_length (got {given})"),
            ));
        }
        if let Some(h) = t.horizontal {
            return Ok(TensionTarget::Horizontal(
                self.positive("tension.horizontal", h)?,
            ));
        }
        if let Some(d) = t.sag {
            return Ok(TensionTarget::Sag(self.positive("tension.sag", d)?));
        }
        let lengths = t.unstretched_length.clone().unwrap_or_default();
        if lengths.len() != span_count {
            return Err(self.invalid(
                "tension.unstretched_length",
                format!(
                    "needs one length per span: {span_count} spans, {} lengths",
                    lengths.len()
                ),
            ));
        }
        for (j, &l) in lengths.iter().enumerate() {
            self.positive(&format!("tension.unstretched_length[{}]", j + 1), l)?;
        }
        Ok(TensionTarget::UnstretchedLengths(lengths))
    }
}
