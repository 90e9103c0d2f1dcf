//! One span of the finite-element model reduced to the thesis's single
//! segment ([`super::segment`]): the two-mode Galerkin projection onto the
//! span's fundamental horizontal and vertical modes, referred to mid-span.
//!
//! # The reduction
//! The horizontal mode is the lowest out-of-plane mode of the span, the
//! vertical one the lowest in-plane mode, each among the modes whose
//! displacement at the mid-span node is at least [`MIDSPAN_FRACTION`] of their
//! largest in the span (an antisymmetric mode has a node there). Each shape φ
//! is scaled to 1 at mid-span along its axis of the span's frame (y' the span
//! plane's normal, downwind; z' the chord normal in the plane, up; the frame
//! the aerodynamic load uses, swung downwind by the mean wind), so that the
//! modal coordinate a is the mid-span displacement. Then, per mode:
//!
//! - generalised mass `M = φᵀMφ / φ_mid²` (kg),
//! - effective length `ℓ = ∫ φ² ds / φ_mid²` over the span (m), the
//!   integral taken with the consistent element weights the aerodynamic
//!   load uses, exact for the piecewise-linear shape,
//! - mass per length `m = M / ℓ` (kg/m), the segment's mass,
//! - frequency ω of the mode (rad/s) and its damping ratio
//!   `ζ = φᵀCφ / (2 ω φᵀMφ)` from the model's Rayleigh matrix.
//!
//! Dividing row i of the projected equations by `ℓ_i` makes them per unit
//! length, the segment's form; the aerodynamic force of the span's section
//! (the same quasi-steady model and frame as the finite-element load) then
//! linearises to the section's damping matrix C, except that the coupling
//! terms of the projection carry `∫ φ_h φ_v ds / ℓ_i`: those are
//! [`ModalTerms::coupling`].
//!
//! # Where the reduction and the finite-element span part
//! The projection is exact in the linear regime when the two modes are the
//! only ones the aerodynamic damping couples. It leaves out: other modes of
//! the same symmetry (the aerodynamic coupling terms C_yz, C_zy drive every
//! symmetric mode of the other family, strongly when one lies close to the
//! frequency of the moving mode), neighbouring spans (their aerodynamics act
//! on the mode's shape there, but the segment carries only the reduced span's
//! section), and at large amplitude the variation of the relative wind along
//! the span (the segment evaluates it at mid-span velocity).
//! [`ReducedSpan::fe_aero_damping`] reports the finite-element model's own
//! projected damping next to the reduced one, so the size of the first two
//! can be read off; `docs/thesis.md` gives measured numbers.

use super::forces::TabulatedSection;
use super::segment::{simulate_segment_with, ForceModel, ModalTerms, SegmentParams};
use crate::aero::table::AeroTable;
use crate::aero::{span_aerodynamics, Coefficients, Curve};
use crate::assemble::LinearModel;
use crate::error::{CaseError, Error, Result};
use crate::integrate::Forcing;
use crate::linalg::shared_pattern_mul;
use crate::load::AeroLoad;
use crate::mesh::Family;
use crate::modal::{self, Symmetry};
use crate::model::solver::{InitialKind, Scheme, Solver};
use crate::model::Section;
use crate::orbit::{orbit_metrics, OrbitMetrics};
use crate::statics;
use crate::transient::{Discard, Monitor, Transient};
use faer::ColRef;
use serde::{Deserialize, Serialize};
use std::fmt::{self, Write as _};
use std::path::Path;

/// Modes computed to find the fundamentals (as many as a transient run uses).
pub const MODES: usize = 20;
/// A mode moves at mid-span when its mid-span displacement is at least this
/// fraction of its largest displacement in the span.
pub const MIDSPAN_FRACTION: f64 = 0.1;
/// m/s, mid-span velocity of the finite differences of the finite-element
/// aerodynamic load (small against any wind, large against round-off).
const FD_VELOCITY: f64 = 1e-4;

type Vec3 = [f64; 3];

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// One of the two modes of the reduction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReducedMode {
    /// 1-based mode number among the model's modes (for `[initial] mode`).
    pub mode: usize,
    pub omega_rad_s: f64,
    pub frequency_hz: f64,
    pub symmetry: Symmetry,
    /// Mid-span displacement over the largest DOF of the shape (the scale
    /// `[initial] kind = "mode"` uses).
    pub midspan_over_largest: f64,
    /// kg, φᵀMφ / φ_mid².
    pub generalised_mass_kg: f64,
    /// m, ∫ φ² ds / φ_mid² over the span.
    pub effective_length_m: f64,
    /// kg/m, generalised mass over effective length.
    pub mass_per_length_kg_m: f64,
    /// Fraction of critical damping, φᵀCφ / (2ωφᵀMφ) of the structural damping.
    pub damping_ratio: f64,
}

/// A span reduced to the segment.
#[derive(Debug, Clone, Serialize)]
pub struct ReducedSpan {
    pub title: String,
    /// 1-based span.
    pub span: usize,
    /// m, chord length.
    pub chord_m: f64,
    /// Global mid-span node.
    pub midspan_node: usize,
    /// deg, swing of the span plane under the mean wind (rotation about +x).
    pub swing_deg: f64,
    /// Global unit vectors of the segment's axes y' (X of the segment) and
    /// z' (−Y of the segment).
    pub axes: [Vec3; 2],
    /// Out-of-plane fundamental (the segment's X).
    pub horizontal: ReducedMode,
    /// In-plane fundamental (the segment's Y).
    pub vertical: ReducedMode,
    /// m, ∫ φ_h φ_v ds / (φ_h,mid φ_v,mid) over the span.
    pub coupling_length_m: f64,
    /// m/s, mean wind speed.
    pub wind_speed_m_s: f64,
    /// deg, wind incidence in the span frame (β minus the swing).
    pub incidence_deg: f64,
    /// deg, ice angle in the span frame (θ plus the swing).
    pub theta_deg: f64,
    /// kg/m³.
    pub air_density_kg_m3: f64,
    /// m, aerodynamic reference diameter of the span.
    pub diameter_m: f64,
    /// N·s/m², damping matrix `-∂F/∂v` of the span's section at rest, axes
    /// (y', z').
    pub section_aero_damping: [[f64; 2]; 2],
    /// N·s/m², the reduced model's aerodynamic damping per unit length:
    /// `section_aero_damping` with the coupling weights.
    pub reduced_aero_damping: [[f64; 2]; 2],
    /// N·s/m², the finite-element load's damping projected on the two shapes,
    /// `-ψ_iᵀ (∂f/∂v) ψ_j / ℓ_i` (all spans, consistent loads): equal to
    /// `reduced_aero_damping` when only the reduced span carries wind load.
    pub fe_aero_damping: [[f64; 2]; 2],
    #[serde(skip)]
    coefficients: Coefficients,
}

/// Which axis of the span frame a family moves along, and the component of a
/// shape along it at every node of the span.
fn components(mesh: &crate::mesh::Mesh, span: usize, phi: ColRef<'_, f64>, axis: Vec3) -> Vec<f64> {
    let q: Vec<f64> = phi.iter().copied().collect();
    mesh.spans[span]
        .nodes
        .clone()
        .map(|k| dot(Monitor::at(mesh, span, k).displacement(&q), axis))
        .collect()
}

/// `∫ f g ds` over the span's elements with consistent weights, `f` and `g`
/// indexed from the span's first node.
fn integral(mesh: &crate::mesh::Mesh, span: usize, f: &[f64], g: &[f64]) -> f64 {
    let first = mesh.spans[span].nodes.start;
    mesh.elements[mesh.spans[span].elements.clone()]
        .iter()
        .map(|e| {
            let [a, b] = e.nodes;
            let (p, q) = (&mesh.nodes[a], &mesh.nodes[b]);
            let l = dot(
                [q.x - p.x, q.y - p.y, q.z - p.z],
                [q.x - p.x, q.y - p.y, q.z - p.z],
            )
            .sqrt();
            let (a, b) = (a - first, b - first);
            l / 6.0 * (2.0 * f[a] * g[a] + f[a] * g[b] + f[b] * g[a] + 2.0 * f[b] * g[b])
        })
        .sum()
}

/// `xᵀ A x` for a matrix `a` of `model` (on its shared pattern).
fn quadratic(model: &LinearModel, a: &faer::sparse::SparseColMat<usize, f64>, x: &[f64]) -> f64 {
    let mut y = vec![0.0; x.len()];
    shared_pattern_mul(model.pattern.symbolic(), &[(a.val(), x)], &mut y);
    x.iter().zip(&y).map(|(a, b)| a * b).sum()
}

fn usage(message: String) -> Error {
    Error::Usage(message)
}

/// The prepared model of a reduction: statics, matrices, modes, load.
struct Prepared {
    model: LinearModel,
    modes: modal::Modes,
    load: AeroLoad,
    swing: f64,
}

fn prepare(section: &Section, span: usize) -> Result<Prepared> {
    if span >= section.span_count() {
        return Err(usage(format!(
            "span {} does not exist: the case has {} span(s)",
            span + 1,
            section.span_count()
        )));
    }
    let missing = |key: &str| -> Error {
        CaseError::Invalid {
            path: section.label.clone(),
            key: key.into(),
            reason: "missing: the reduction linearises the aerodynamic load, so the case needs \
                     [aero] and [wind] (e.g. [aero] table = \"aero/thesis-bare.toml\")"
                .into(),
        }
        .into()
    };
    if section.aero.is_none() {
        return Err(missing("aero"));
    }
    if section.wind.is_none() {
        return Err(missing("wind"));
    }
    let state = statics::solve(section)?;
    let mut model = LinearModel::new(section, &state);
    let count = MODES.min(model.dof_count());
    let (modes, damping) = modal::with_damping(&model, section, count, count)?;
    model.set_damping(damping);
    let load = AeroLoad::new(section, &state, &model.mesh).ok_or_else(|| missing("aero"))?;
    Ok(Prepared {
        model,
        modes,
        load,
        swing: state.spans[span].swing_angle(),
    })
}

/// The lowest mode of `family` dominated by `span` that moves at mid-span:
/// (0-based mode, components along `axis` at the span's nodes).
fn fundamental(
    p: &Prepared,
    span: usize,
    family: Family,
    axis: Vec3,
    mid: usize,
) -> Option<(usize, Vec<f64>)> {
    let mesh = &p.model.mesh;
    p.modes
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| m.family == family && m.span == span)
        .map(|(i, _)| (i, components(mesh, span, p.modes.shapes.col(i), axis)))
        .find(|(_, c)| {
            let largest = c.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            largest > 0.0 && c[mid].abs() >= MIDSPAN_FRACTION * largest
        })
}

/// Reduces span `span` (0-based) of `section` to the segment.
///
/// # Errors
/// [`Error::Usage`] for a span that does not exist, or one without an
/// out-of-plane or in-plane mode moving at mid-span among the lowest
/// [`MODES`]; [`CaseError`] if the case lacks `[aero]` or `[wind]`; statics
/// or modal failures.
pub fn reduce_span(section: &Section, span: usize) -> Result<ReducedSpan> {
    let mut p = prepare(section, span)?;
    let mesh = &p.model.mesh;
    let monitor = Monitor::midspan(mesh, span);
    let mid = monitor.node - mesh.spans[span].nodes.start;
    let axes = [mesh.spans[span].out_of_plane, mesh.spans[span].in_plane];
    let pick = |family: Family, axis: Vec3, name: &str| {
        fundamental(&p, span, family, axis, mid).ok_or_else(|| {
            usage(format!(
                "span {}: no {name} mode among the lowest {} moves at mid-span",
                span + 1,
                p.modes.modes.len()
            ))
        })
    };
    let (ih, ch) = pick(Family::OutOfPlane, axes[0], "out-of-plane")?;
    let (iv, cv) = pick(Family::InPlane, axes[1], "in-plane")?;
    // Shapes scaled to 1 at mid-span, per node of the span and as DOF vectors.
    let psi_h: Vec<f64> = ch.iter().map(|v| v / ch[mid]).collect();
    let psi_v: Vec<f64> = cv.iter().map(|v| v / cv[mid]).collect();
    let dof_shape = |i: usize, scale: f64| -> Vec<f64> {
        p.modes.shapes.col(i).iter().map(|v| v / scale).collect()
    };
    let (qh, qv) = (dof_shape(ih, ch[mid]), dof_shape(iv, cv[mid]));
    let lengths = [
        integral(mesh, span, &psi_h, &psi_h),
        integral(mesh, span, &psi_v, &psi_v),
    ];
    let coupling_length = integral(mesh, span, &psi_h, &psi_v);
    let reduced_mode = |i: usize, q: &[f64], length: f64, c_mid: f64| {
        let mode = p.modes.modes[i];
        let mass = quadratic(&p.model, &p.model.mass, q);
        let largest = p
            .modes
            .shapes
            .col(i)
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()));
        ReducedMode {
            mode: i + 1,
            omega_rad_s: mode.omega,
            frequency_hz: mode.frequency,
            symmetry: mode.symmetry,
            midspan_over_largest: c_mid.abs() / largest,
            generalised_mass_kg: mass,
            effective_length_m: length,
            mass_per_length_kg_m: mass / length,
            damping_ratio: (p.model.structural_damping).ratio_of(
                &p.model,
                faer::ColRef::from_slice(q),
                mode.omega,
            ),
        }
    };
    let horizontal = reduced_mode(ih, &qh, lengths[0], ch[mid]);
    let vertical = reduced_mode(iv, &qv, lengths[1], cv[mid]);
    let coupling = [coupling_length / lengths[0], coupling_length / lengths[1]];

    let aero = span_aerodynamics(section).expect("checked by prepare");
    let wind = section.wind.expect("checked by prepare");
    let local = aero[span].in_swung_plane(&wind, p.swing);
    let jac = local.jacobian(0.0, 0.0);
    let section_c = [[-jac[0][0], -jac[0][1]], [-jac[1][0], -jac[1][1]]];
    let reduced_c = [
        [section_c[0][0], coupling[0] * section_c[0][1]],
        [coupling[1] * section_c[1][0], section_c[1][1]],
    ];
    // The finite-element load's Jacobian on the shapes, by central differences.
    let n = p.model.dof_count();
    let zeros = vec![0.0; n];
    let shapes = [&qh, &qv];
    let mut fe_c = [[0.0; 2]; 2];
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..2 {
        let vp: Vec<f64> = shapes[j].iter().map(|v| FD_VELOCITY * v).collect();
        let vm: Vec<f64> = vp.iter().map(|v| -v).collect();
        p.load.force(0.0, &zeros, &vp, &mut fp);
        p.load.force(0.0, &zeros, &vm, &mut fm);
        for i in 0..2 {
            let projected: f64 =
                (0..n).map(|d| shapes[i][d] * (fp[d] - fm[d])).sum::<f64>() / (2.0 * FD_VELOCITY);
            fe_c[i][j] = -projected / lengths[i];
        }
    }
    let s = &mesh.spans[span];
    Ok(ReducedSpan {
        title: section.title.clone(),
        span: span + 1,
        chord_m: s.chord_length,
        midspan_node: monitor.node,
        swing_deg: p.swing.to_degrees(),
        axes,
        horizontal,
        vertical,
        coupling_length_m: coupling_length,
        wind_speed_m_s: wind.speed,
        incidence_deg: (wind.incidence - p.swing).to_degrees(),
        theta_deg: (aero[span].ice_angle + p.swing).to_degrees(),
        air_density_kg_m3: wind.air_density,
        diameter_m: aero[span].diameter,
        section_aero_damping: section_c,
        reduced_aero_damping: reduced_c,
        fe_aero_damping: fe_c,
        coefficients: aero[span].coefficients.clone(),
    })
}

impl ReducedSpan {
    /// The segment's parameters: no sag coupling (the modes' frequencies
    /// already hold it), full relative-velocity forces, starting at the
    /// mean-wind equilibrium displaced by `start` (m, mid-span (y', z')).
    pub fn segment_case(&self, duration_s: f64, dt_s: f64, start: [f64; 2]) -> SegmentCase {
        let aero = TabulatedSection {
            coefficients: self.coefficients.clone(),
            rho_air: self.air_density_kg_m3,
            diameter: self.diameter_m,
        };
        let modal = ModalTerms {
            mass_kg_m: [
                self.horizontal.mass_per_length_kg_m,
                self.vertical.mass_per_length_kg_m,
            ],
            damping_ratio: [self.horizontal.damping_ratio, self.vertical.damping_ratio],
            coupling: [
                self.coupling_length_m / self.horizontal.effective_length_m,
                self.coupling_length_m / self.vertical.effective_length_m,
            ],
        };
        let mut params = SegmentParams {
            wind_speed_m_s: self.wind_speed_m_s,
            theta_deg: self.theta_deg,
            beta_deg: self.incidence_deg,
            damping_ratio: 0.0,
            duration_s,
            dt_s,
            conductor_mass_kg_m: self.vertical.mass_per_length_kg_m,
            ice_area_m2: 0.0,
            diameter_m: self.diameter_m,
            rho_air_kg_m3: self.air_density_kg_m3,
            omega_x_rad_s: self.horizontal.omega_rad_s,
            omega_y_rad_s: self.vertical.omega_rad_s,
            lambda_sq: 0.0,
            force_model: ForceModel::RelativeVelocity,
            modal: Some(modal),
            ..SegmentParams::default()
        };
        let offset = equilibrium(&params, &aero);
        // Thesis axes: X = y', Y = -z'.
        params.initial_thesis_axes = [offset[0] + start[0], offset[1] - start[1], 0.0, 0.0];
        SegmentCase {
            title: format!("{}: span {} reduced to the segment", self.title, self.span),
            params,
            aero,
        }
    }
}

/// m, the segment's static offset (X, Y) under the mean wind at rest.
fn equilibrium(params: &SegmentParams, aero: &TabulatedSection) -> [f64; 2] {
    use super::forces::SectionAero;
    let (sin_b, cos_b) = params.beta_deg.to_radians().sin_cos();
    let w = [params.wind_speed_m_s * cos_b, params.wind_speed_m_s * sin_b];
    let f = aero.force(w, params.theta_deg.to_radians() + w[1].atan2(w[0]));
    let m = params.masses();
    let (wx, wz) = (params.omega_x_rad_s, params.omega_z_rad_s());
    [f[0] / (m[0] * wx * wx), -f[1] / (m[1] * wz * wz)]
}

impl fmt::Display for ReducedSpan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{}: span {} reduced to the segment",
            self.title, self.span
        )?;
        writeln!(
            f,
            "  chord {:.3} m, mid-span node {}, span plane swung {:.3} deg by the mean wind",
            self.chord_m, self.midspan_node, self.swing_deg
        )?;
        writeln!(
            f,
            "  direction   mode  omega [rad/s]  f [Hz]    symmetry        M_eq [kg]  l_eff [m]  m_eq [kg/m]  zeta"
        )?;
        for (name, m) in [("X (y')", &self.horizontal), ("Y (-z')", &self.vertical)] {
            writeln!(
                f,
                "  {name:<10} {:>5}  {:>13.6}  {:>7.5}  {:<14}  {:>9.3}  {:>9.3}  {:>11.5}  {:.5}",
                m.mode,
                m.omega_rad_s,
                m.frequency_hz,
                format!("{:?}", m.symmetry).to_lowercase(),
                m.generalised_mass_kg,
                m.effective_length_m,
                m.mass_per_length_kg_m,
                m.damping_ratio
            )?;
        }
        writeln!(
            f,
            "  coupling length {:.4} m: velocity weights {:.5} (Y in X), {:.5} (X in Y)",
            self.coupling_length_m,
            self.coupling_length_m / self.horizontal.effective_length_m,
            self.coupling_length_m / self.vertical.effective_length_m
        )?;
        writeln!(
            f,
            "  wind {} m/s, in the span frame: incidence {:.4} deg, ice angle {:.4} deg, rho {} kg/m^3, D {} m",
            self.wind_speed_m_s, self.incidence_deg, self.theta_deg, self.air_density_kg_m3, self.diameter_m
        )?;
        let row = |c: &[[f64; 2]; 2]| {
            format!(
                "[[{:.5e}, {:.5e}], [{:.5e}, {:.5e}]]",
                c[0][0], c[0][1], c[1][0], c[1][1]
            )
        };
        writeln!(
            f,
            "  aero damping (y', z') N s/m^2: section {}",
            row(&self.section_aero_damping)
        )?;
        writeln!(
            f,
            "                                 reduced {}",
            row(&self.reduced_aero_damping)
        )?;
        write!(
            f,
            "                                 FE load {}",
            row(&self.fe_aero_damping)
        )
    }
}

// ------------------------------------------------------------ segment case

/// `[segment]` of a segment case file: a segment reduced from a span.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentTable {
    /// m/s.
    wind_speed: f64,
    #[serde(default)]
    incidence_deg: f64,
    #[serde(default)]
    theta_deg: f64,
    #[serde(default = "default_air_density")]
    air_density: f64,
    /// m.
    diameter: f64,
    /// rad/s.
    omega_x: f64,
    omega_y: f64,
    /// kg/m.
    mass_x: f64,
    mass_y: f64,
    #[serde(default)]
    damping_ratio_x: f64,
    #[serde(default)]
    damping_ratio_y: f64,
    #[serde(default = "one")]
    coupling_xy: f64,
    #[serde(default = "one")]
    coupling_yx: f64,
    /// `[X, Y, Ẋ, Ẏ]` in thesis axes (m, m/s).
    #[serde(default)]
    initial: [f64; 4],
}

impl SegmentTable {
    /// Every key in range, named as in the file (the model's own checks
    /// use its parameter names, which the file does not show).
    fn validate(&self, label: &str) -> Result<(), CaseError> {
        let invalid = |key: &str, value: f64, rule: &str| CaseError::Invalid {
            path: label.to_string(),
            key: format!("segment.{key}"),
            reason: format!("must be {rule}, got {value}"),
        };
        let check = |key: &str, value: f64, rule: &str, ok: fn(f64) -> bool| {
            if ok(value) {
                Ok(())
            } else {
                Err(invalid(key, value, rule))
            }
        };
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let ratio = |x: f64| (0.0..1.0).contains(&x);
        check("wind_speed", self.wind_speed, "finite and ≥ 0", |x| {
            x.is_finite() && x >= 0.0
        })?;
        for (key, value) in [
            ("incidence_deg", self.incidence_deg),
            ("theta_deg", self.theta_deg),
            ("coupling_xy", self.coupling_xy),
            ("coupling_yx", self.coupling_yx),
        ] {
            check(key, value, "finite", f64::is_finite)?;
        }
        for (key, value) in [
            ("air_density", self.air_density),
            ("diameter", self.diameter),
            ("omega_x", self.omega_x),
            ("omega_y", self.omega_y),
            ("mass_x", self.mass_x),
            ("mass_y", self.mass_y),
        ] {
            check(key, value, "positive and finite", positive)?;
        }
        for (key, value) in [
            ("damping_ratio_x", self.damping_ratio_x),
            ("damping_ratio_y", self.damping_ratio_y),
        ] {
            check(key, value, "in [0, 1)", ratio)?;
        }
        for (k, &value) in self.initial.iter().enumerate() {
            check(&format!("initial[{k}]"), value, "finite", f64::is_finite)?;
        }
        Ok(())
    }
}

fn default_air_density() -> f64 {
    crate::aero::wind::DEFAULT_AIR_DENSITY
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentCaseFile {
    title: Option<String>,
    segment: SegmentTable,
    aero: AeroTable,
}

/// A segment with tabulated coefficients, as `gallop reduce --write-case`
/// writes it and `gallop thesis segment --case` reads it.
///
/// ```toml
/// title = "..."
/// [segment]
/// wind_speed = 5.0      # m/s
/// incidence_deg = 0.0   # β in the segment's frame, default 0
/// theta_deg = 25.0      # θ in the segment's frame, default 0
/// air_density = 1.25    # kg/m³, default 1.25
/// diameter = 0.03556    # m
/// omega_x = 0.83        # rad/s, horizontal
/// omega_y = 2.34        # rad/s, vertical
/// mass_x = 2.43         # kg/m, horizontal equivalent mass per length
/// mass_y = 2.43         # kg/m
/// damping_ratio_x = 0.0 # default 0
/// damping_ratio_y = 0.0 # default 0
/// coupling_xy = 1.0     # weight of Ẏ in F_X, default 1
/// coupling_yx = 1.0     # weight of Ẋ in F_Y, default 1
/// initial = [0.0, 0.0, 0.0, 0.0]  # [X, Y, Ẋ, Ẏ], m and m/s, thesis axes
/// [aero]                # as in a case file (constants, lists or a table file)
/// cd = 1.0
/// cl = 0.65
/// ```
#[derive(Debug, Clone)]
pub struct SegmentCase {
    pub title: String,
    /// Duration and step are those of the caller.
    pub params: SegmentParams,
    pub aero: TabulatedSection,
}

impl SegmentCase {
    /// Reads and validates a segment case file; `duration_s` and `dt_s` set
    /// the run (they are not part of the file).
    ///
    /// # Errors
    /// [`CaseError`] naming the file and key.
    pub fn from_file(path: &Path, duration_s: f64, dt_s: f64) -> Result<Self> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| CaseError::Read {
            path: label.clone(),
            source,
        })?;
        let file: SegmentCaseFile = crate::model::case::parse_toml(&text, &label)?;
        let coefficients = file.aero.validate(&label)?;
        let s = file.segment;
        s.validate(&label)?;
        let params = SegmentParams {
            wind_speed_m_s: s.wind_speed,
            theta_deg: s.theta_deg,
            beta_deg: s.incidence_deg,
            duration_s,
            dt_s,
            conductor_mass_kg_m: s.mass_y,
            diameter_m: s.diameter,
            rho_air_kg_m3: s.air_density,
            omega_x_rad_s: s.omega_x,
            omega_y_rad_s: s.omega_y,
            force_model: ForceModel::RelativeVelocity,
            initial_thesis_axes: s.initial,
            modal: Some(ModalTerms {
                mass_kg_m: [s.mass_x, s.mass_y],
                damping_ratio: [s.damping_ratio_x, s.damping_ratio_y],
                coupling: [s.coupling_xy, s.coupling_yx],
            }),
            ..SegmentParams::default()
        };
        Ok(Self {
            title: file.title.unwrap_or_else(|| label.clone()),
            params,
            aero: TabulatedSection {
                coefficients,
                rho_air: s.air_density,
                diameter: s.diameter,
            },
        })
    }

    /// The case as a segment case file.
    pub fn to_toml(&self) -> String {
        let p = &self.params;
        let t = p.modal.unwrap_or(ModalTerms {
            mass_kg_m: p.masses(),
            damping_ratio: p.damping_ratios(),
            coupling: [1.0, 1.0],
        });
        let mut s = String::new();
        let title = self.title.replace('\\', "\\\\").replace('"', "\\\"");
        let _ = writeln!(s, "# Segment case for `gallop thesis segment --case`.");
        let _ = writeln!(s, "title = \"{title}\"\n\n[segment]");
        let mut key = |k: &str, v: f64, unit: &str| {
            let _ = writeln!(
                s,
                "{k} = {v:?}{}",
                if unit.is_empty() {
                    String::new()
                } else {
                    format!("  # {unit}")
                }
            );
        };
        key("wind_speed", p.wind_speed_m_s, "m/s");
        key(
            "incidence_deg",
            p.beta_deg,
            "deg, beta in the segment's frame",
        );
        key(
            "theta_deg",
            p.theta_deg,
            "deg, ice angle in the segment's frame",
        );
        key("air_density", p.rho_air_kg_m3, "kg/m^3");
        key("diameter", p.diameter_m, "m");
        key(
            "omega_x",
            p.omega_x_rad_s,
            "rad/s, horizontal (out-of-plane) mode",
        );
        key(
            "omega_y",
            p.omega_y_rad_s,
            "rad/s, vertical (in-plane) mode",
        );
        key(
            "mass_x",
            t.mass_kg_m[0],
            "kg/m, equivalent mass per length, referred to mid-span",
        );
        key("mass_y", t.mass_kg_m[1], "kg/m");
        key("damping_ratio_x", t.damping_ratio[0], "");
        key("damping_ratio_y", t.damping_ratio[1], "");
        key("coupling_xy", t.coupling[0], "weight of dY/dt in F_X");
        key("coupling_yx", t.coupling[1], "weight of dX/dt in F_Y");
        let [a, b, c, d] = p.initial_thesis_axes;
        let _ = writeln!(
            s,
            "initial = [{a:?}, {b:?}, {c:?}, {d:?}]  # [X, Y, dX/dt, dY/dt], m and m/s, thesis axes (Y down)"
        );
        let _ = writeln!(s, "\n[aero]");
        let c = &self.aero.coefficients;
        let angles = [c.drag(), c.lift(), c.moment()]
            .into_iter()
            .find_map(|curve| match curve {
                Curve::Spline(sp) => Some(
                    sp.knots()
                        .iter()
                        .map(|a| a.to_degrees())
                        .collect::<Vec<_>>(),
                ),
                Curve::Constant(_) => None,
            });
        if let Some(a) = angles {
            let _ = writeln!(s, "angle_deg = {a:?}");
        }
        for (name, curve) in [("cd", c.drag()), ("cl", c.lift()), ("cm", c.moment())] {
            let _ = match curve {
                Curve::Constant(v) => writeln!(s, "{name} = {v:?}"),
                Curve::Spline(sp) => writeln!(s, "{name} = {:?}", sp.values()),
            };
        }
        s
    }
}

// ------------------------------------------------------ check against FE

/// The reduced model's orbit against the finite-element mid-span orbit, both
/// in global (y, z) axes and measured by [`orbit_metrics`] over all full
/// cycles of the record.
#[derive(Debug, Clone, Serialize)]
pub struct LinearCheck {
    pub reduced: ReducedSpan,
    /// m, initial mid-span displacement (y', z') of both runs.
    pub start: [f64; 2],
    pub fe: OrbitMetrics,
    pub segment: OrbitMetrics,
    /// 1/s, the reduced model's linearised growth rate (largest real part).
    pub segment_linear_growth_rate_1_s: f64,
}

/// Runs the finite-element span from its vertical fundamental at `amplitude`
/// (m, largest DOF; `[initial] kind = "mode"`) with Newmark's average
/// acceleration at step `dt_s`, and the reduced segment from the same
/// mid-span displacement with RK4 at the same step, for `duration_s`.
///
/// # Errors
/// As [`reduce_span`]; integration failures of either run; [`Error::Usage`] if
/// either record holds fewer than two full cycles.
pub fn check_linear(
    section: &Section,
    span: usize,
    amplitude: f64,
    duration_s: f64,
    dt_s: f64,
) -> Result<LinearCheck> {
    let reduced = reduce_span(section, span)?;
    let mut fe_section = section.clone();
    fe_section.solver = Some(Solver {
        scheme: Scheme::Newmark {
            gamma: 0.5,
            beta: 0.25,
        },
        dt: Some(dt_s),
        duration: duration_s,
        output_every: 1,
        divergence_limit: None,
        load: crate::integrate::newmark::LoadCoupling::default(),
        initial: InitialKind::Mode,
        initial_amplitude: amplitude,
        initial_mode: reduced.vertical.mode - 1,
    });
    let mut transient = Transient::prepare(fe_section)?;
    let q0 = transient.initial_displacement();
    let outcome = transient.run(&mut Discard, |_| {})?;
    if let Some(e) = outcome.failure {
        return Err(e.into());
    }
    let monitor = &outcome.monitors[span];
    let d0 = monitor.displacement(&q0);
    let [ey, ez] = reduced.axes;
    let start = [dot(d0, ey), dot(d0, ez)];
    let case = reduced.segment_case(duration_s, dt_s, start);
    let run = simulate_segment_with(&case.params, &case.aero)?;
    let offset = equilibrium(&case.params, &case.aero);
    // Segment (X, Y) about its equilibrium to global (y, z).
    let (mut t, mut y, mut z) = (Vec::new(), Vec::new(), Vec::new());
    for s in &run.samples {
        let (a, b) = (s.x_m - offset[0], -(s.y_m - offset[1]));
        t.push(s.t_s);
        y.push(a * ey[1] + b * ez[1]);
        z.push(a * ey[2] + b * ez[2]);
    }
    let all = usize::MAX;
    let short = || usage("the record holds fewer than two full cycles: run longer".into());
    let fe = orbit_metrics(&monitor.time, &monitor.horizontal, &monitor.vertical, all)
        .ok_or_else(short)?;
    let segment = orbit_metrics(&t, &y, &z, all).ok_or_else(short)?;
    Ok(LinearCheck {
        reduced,
        start,
        fe,
        segment,
        segment_linear_growth_rate_1_s: run.linear_growth_rate_1_s,
    })
}
