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
//!   `ζ = φᵀCφ / (2 ω φᵀMφ)` of the model's damping matrix C (modal by
//!   default: the case's ratio in each computed mode).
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

mod case;
mod check;
mod report;

pub use case::SegmentCase;
pub use check::{check_linear, LinearCheck};

use super::forces::TabulatedSection;
use super::segment::{ForceModel, ModalTerms, SegmentParams};
use crate::aero::wind::Wind;
use crate::aero::{span_aerodynamics, Coefficients, SpanAero};
use crate::assemble::LinearModel;
use crate::error::{CaseError, Error, Result};
use crate::integrate::Forcing;
use crate::linalg::shared_pattern_mul;
use crate::load::AeroLoad;
use crate::mesh::Family;
use crate::modal::{self, Symmetry};
use crate::model::Section;
use crate::statics;
use crate::transient::Monitor;
use faer::ColRef;
use serde::Serialize;

/// Modes computed to find the fundamentals (as many as a transient run uses).
pub const MODES: usize = 20;
/// A mode moves at mid-span when its mid-span displacement is at least this
/// fraction of its largest displacement in the span.
pub const MIDSPAN_FRACTION: f64 = 0.1;
/// m/s, mid-span velocity of the finite differences of the finite-element
/// aerodynamic load (small against any wind, large against round-off).
const FD_VELOCITY: f64 = 1e-4;

type Vec3 = [f64; 3];

pub(super) fn dot(a: Vec3, b: Vec3) -> f64 {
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
    mesh.cables[mesh.spans[span].elements.clone()]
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

pub(super) fn usage(message: String) -> Error {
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
    if section.bundle.is_some() {
        return Err(CaseError::Invalid {
            path: section.label.clone(),
            key: "conductor.bundle".into(),
            reason: "the thesis reduction is of a single conductor; a bundle's subconductor \
                     aerodynamics (docs/bundles.md) is not reduced"
                .into(),
        }
        .into());
    }
    if !section.spoilers.is_empty() {
        return Err(CaseError::Invalid {
            path: section.label.clone(),
            key: "spoiler".into(),
            reason: "the thesis reduction takes one table per span; leave out [[spoiler]]".into(),
        }
        .into());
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

/// The two fundamental shapes of a span, scaled to 1 at mid-span along
/// their axes: index 0 horizontal (out-of-plane), 1 vertical (in-plane).
struct Shapes {
    /// 0-based modes.
    mode: [usize; 2],
    /// m, mid-span component of the unscaled shape along its axis.
    midspan: [f64; 2],
    /// The scaled shapes as DOF vectors.
    dofs: [Vec<f64>; 2],
    /// m, effective lengths `∫ ψ_i² ds`.
    lengths: [f64; 2],
    /// m, `∫ ψ_h ψ_v ds`.
    coupling_length: f64,
}

impl Shapes {
    /// The fundamentals of `span`, mid-span at node `mid` of the span.
    fn pick(p: &Prepared, span: usize, axes: [Vec3; 2], mid: usize) -> Result<Self> {
        let mesh = &p.model.mesh;
        let pick = |family: Family, axis: Vec3, name: &str| {
            fundamental(p, span, family, axis, mid).ok_or_else(|| {
                usage(format!(
                    "span {}: no {name} mode among the lowest {} moves at mid-span",
                    span + 1,
                    p.modes.modes.len()
                ))
            })
        };
        let (ih, ch) = pick(Family::OutOfPlane, axes[0], "out-of-plane")?;
        let (iv, cv) = pick(Family::InPlane, axes[1], "in-plane")?;
        let per_node = |c: &[f64]| -> Vec<f64> { c.iter().map(|v| v / c[mid]).collect() };
        let (psi_h, psi_v) = (per_node(&ch), per_node(&cv));
        let dof_shape = |i: usize, scale: f64| -> Vec<f64> {
            p.modes.shapes.col(i).iter().map(|v| v / scale).collect()
        };
        Ok(Self {
            mode: [ih, iv],
            midspan: [ch[mid], cv[mid]],
            dofs: [dof_shape(ih, ch[mid]), dof_shape(iv, cv[mid])],
            lengths: [
                integral(mesh, span, &psi_h, &psi_h),
                integral(mesh, span, &psi_v, &psi_v),
            ],
            coupling_length: integral(mesh, span, &psi_h, &psi_v),
        })
    }

    /// Velocity weights `∫ ψ_h ψ_v ds / ℓ_i` ([`ModalTerms::coupling`]).
    fn coupling(&self) -> [f64; 2] {
        [
            self.coupling_length / self.lengths[0],
            self.coupling_length / self.lengths[1],
        ]
    }

    /// Shape `k` (0 horizontal, 1 vertical) as one mode of the reduction.
    fn reduced_mode(&self, p: &Prepared, k: usize) -> ReducedMode {
        let (i, q) = (self.mode[k], &self.dofs[k]);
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
            midspan_over_largest: self.midspan[k].abs() / largest,
            generalised_mass_kg: mass,
            effective_length_m: self.lengths[k],
            mass_per_length_kg_m: mass / self.lengths[k],
            damping_ratio: (p.model.structural_damping).ratio_of(
                &p.model,
                faer::ColRef::from_slice(q),
                mode.omega,
            ),
        }
    }

    /// N·s/m², the finite-element load's damping projected on the shapes,
    /// `-ψ_iᵀ (∂f/∂v) ψ_j / ℓ_i`, by central differences.
    fn fe_aero_damping(&self, load: &mut AeroLoad) -> [[f64; 2]; 2] {
        let n = self.dofs[0].len();
        let zeros = vec![0.0; n];
        let mut fe_c = [[0.0; 2]; 2];
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        for (j, shape) in self.dofs.iter().enumerate() {
            let vp: Vec<f64> = shape.iter().map(|v| FD_VELOCITY * v).collect();
            let vm: Vec<f64> = vp.iter().map(|v| -v).collect();
            load.force(0.0, &zeros, &vp, &mut fp);
            load.force(0.0, &zeros, &vm, &mut fm);
            for (row, (psi, length)) in fe_c.iter_mut().zip(self.dofs.iter().zip(self.lengths)) {
                let projected: f64 = psi
                    .iter()
                    .zip(fp.iter().zip(&fm))
                    .map(|(s, (p, m))| s * (p - m))
                    .sum::<f64>()
                    / (2.0 * FD_VELOCITY);
                row[j] = -projected / length;
            }
        }
        fe_c
    }
}

/// N·s/m², `-∂F/∂v` at rest of a span's section in its swung plane (y', z').
fn section_aero_damping(aero: &SpanAero, wind: &Wind, swing: f64) -> [[f64; 2]; 2] {
    let jac = aero.in_swung_plane(wind, swing).jacobian(0.0, 0.0);
    [[-jac[0][0], -jac[0][1]], [-jac[1][0], -jac[1][1]]]
}

/// `c` with its coupling terms weighted as the projection weights them.
fn weighted(c: [[f64; 2]; 2], coupling: [f64; 2]) -> [[f64; 2]; 2] {
    [
        [c[0][0], coupling[0] * c[0][1]],
        [coupling[1] * c[1][0], c[1][1]],
    ]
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
    let shapes = Shapes::pick(&p, span, axes, mid)?;
    let aero = span_aerodynamics(section).expect("checked by prepare");
    let wind = section.wind.expect("checked by prepare");
    let section_c = section_aero_damping(&aero[span], &wind, p.swing);
    let fe_c = shapes.fe_aero_damping(&mut p.load);
    let s = &mesh.spans[span];
    Ok(ReducedSpan {
        title: section.title.clone(),
        span: span + 1,
        chord_m: s.chord_length,
        midspan_node: monitor.node,
        swing_deg: p.swing.to_degrees(),
        axes,
        horizontal: shapes.reduced_mode(&p, 0),
        vertical: shapes.reduced_mode(&p, 1),
        coupling_length_m: shapes.coupling_length,
        wind_speed_m_s: wind.speed,
        incidence_deg: (wind.incidence - p.swing).to_degrees(),
        theta_deg: (aero[span].ice_angle + p.swing).to_degrees(),
        air_density_kg_m3: wind.air_density,
        diameter_m: aero[span].diameter,
        section_aero_damping: section_c,
        reduced_aero_damping: weighted(section_c, shapes.coupling()),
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
pub(super) fn equilibrium(params: &SegmentParams, aero: &TabulatedSection) -> [f64; 2] {
    use super::forces::SectionAero;
    let (sin_b, cos_b) = params.beta_deg.to_radians().sin_cos();
    let w = [params.wind_speed_m_s * cos_b, params.wind_speed_m_s * sin_b];
    let f = aero.force(w, params.theta_deg.to_radians() + w[1].atan2(w[0]));
    let m = params.masses();
    let (wx, wz) = (params.omega_x_rad_s, params.omega_z_rad_s());
    [f[0] / (m[0] * wx * wx), -f[1] / (m[1] * wz * wz)]
}
