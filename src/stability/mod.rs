//! Linear galloping stability of a whole section: the aerodynamic damping
//! matrix, the complex eigenvalues of the damped system against the mean
//! wind speed, onset speeds, the Den Hartog chart and the ice-angle map.
//!
//! # Equations
//! About the static state under a mean wind U, small motions q (m) obey
//!
//! M q̈ + (C + C_a(U)) q̇ + (K_sparse + U Uᵀ + K_a(U)) q = 0,
//!
//! C the structural damping of the case (`[damping]`: by default the
//! case's ratio on every one of the lowest N modes of the state, N the
//! basis size, [`crate::assemble::damping`]; built from each state's Ritz
//! modes as `gallop run` builds it from the modes of its own state) and
//! C_a(U) (N·s/m) the exact linearisation
//! of the transient's aerodynamic load about zero velocity
//! ([`forcing_damping`]): per node the velocity Jacobian of the quasi-steady
//! force in its span's frame, spread by the consistent element weights. At
//! rest in a horizontal wind its vertical part per unit length is
//! ½ρDU (dC_L/dα + C_D). K_a(U) (N/m, not symmetric) is the aerodynamic
//! stiffness, minus the displacement Jacobian of the same load
//! ([`forcing_stiffness`]): with the twist DOF the angle of attack is
//! α = θ + φ − ϑ, so the force and the moment change with ϑ (−½ρDU²C_L' on
//! the vertical force, +½ρD²U²C_M' on the moment, docs/torsion.md). Without
//! a twist DOF it is zero and not built.
//!
//! # Method
//! - For each speed the statics are re-solved with that mean wind (the drag
//!   swings and stretches the spans) and the model is refilled on its fixed
//!   pattern ([`LinearModel::refill`]).
//! - The damped system is projected on a basis of N =
//!   [`StabilityOptions::basis`] vectors: the lowest undamped modes Φ (both
//!   families) at the reference speed, the first of the scan, carried to
//!   each speed's state by one step of subspace iteration,
//!   Z = K(U)⁻¹ M(U) Φ Ω² ([`Stability::basis_at`]; Z = Φ at the reference).
//!   The projected quadratic problem keeps C_r = Zᵀ(C + C_a)Z full, so the
//!   aerodynamic coupling of close in-plane and out-of-plane modes is in the
//!   eigenvalues ([`reduced`]); its 2N × 2N state-space matrix is solved
//!   densely.
//! - Mode k (1-based, by the reference frequency) is followed from the
//!   reference speed upward by the MAC of its shape in reference
//!   coordinates, (MΦ)ᵀ Z η ([`track`]), not by sort order. Its damping ratio is ζ = −Re λ / |λ|;
//!   where ζ changes sign between two scanned speeds the onset is refined
//!   ([`track::refine_zero`]) to [`StabilityOptions::tolerance`].
//! - Per in-plane mode the closed form U_c = 4 m ζ ω / (−ρ D (dC_L/dα + C_D))
//!   of its dominant span ([`crate::aero::onset_speed`]) is given beside it.
//!
//! Units are SI, angles rad (degrees only in the CLI). See
//! `docs/stability.md` for the design choices and their limits.

pub mod chart;
pub mod damping;
pub mod line;
pub mod reduced;
pub mod track;

pub use chart::{den_hartog_chart, DenHartogChart};
pub use damping::{forcing_damping, forcing_stiffness};
pub use line::LineWires;
pub use reduced::{damping_ratio, Reduced, Spectrum, StructuralDamping};

use crate::aero::{den_hartog_coefficient, onset_speed, span_aerodynamics};
use crate::assemble::{Damping, LinearModel};
use crate::error::{Error, SolveError};
use crate::linalg::SpdSolver;
use crate::mesh::Family;
use crate::modal::{self, classify, ModalOptions, Mode, Modes};
use crate::model::damping::DampingModel;
use crate::model::interphase::InterphaseSpacer;
use crate::model::Section;
use crate::statics::{self, StaticState};
use faer::linalg::matmul::matmul;
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::{c64, Accum, Mat, MatRef, Par};
use rayon::prelude::*;

/// Options of a stability scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilityOptions {
    /// Modes followed and reported (the lowest, by reference frequency).
    pub modes: usize,
    /// Undamped modes in the projection basis (at least `modes` and the
    /// case's `damping.modes`; clamped to the DOF count).
    pub basis: usize,
    /// m/s, width to which an onset bracket is refined.
    pub tolerance: f64,
    /// Evaluate wind speeds (and onset refinements) on rayon's pool.
    pub parallel: bool,
}

impl Default for StabilityOptions {
    /// 20 modes on a basis of 60, onsets to 0.01 m/s, parallel.
    fn default() -> Self {
        Self {
            modes: 20,
            basis: 60,
            tolerance: 0.01,
            parallel: true,
        }
    }
}

/// One mode followed over the scanned wind speeds.
#[derive(Debug, Clone)]
pub struct Branch {
    /// The undamped mode at the reference speed.
    pub mode: Mode,
    /// Its structural damping ratio at the reference state, φᵀCφ / (2ω).
    pub structural_damping_ratio: f64,
    /// Per scanned speed: ζ = −Re λ / |λ| (negative: the mode gallops).
    pub damping_ratio: Vec<f64>,
    /// 1/s, per speed: Re λ, the amplitude's exponential growth rate.
    pub growth_rate: Vec<f64>,
    /// rad/s, per speed: Im λ, the damped circular frequency.
    pub damped_omega: Vec<f64>,
    /// Per speed: MAC of the shape with the one at the previous speed (1 at
    /// the reference speed, against the undamped mode).
    pub mac: Vec<f64>,
    /// m/s, the lowest speed at which ζ reaches zero, refined; the first
    /// scanned speed if the mode is already unstable there; `None` if it is
    /// stable over the whole range.
    pub onset_speed: Option<f64>,
    /// Smallest ζ over the scanned speeds.
    pub min_damping_ratio: f64,
    /// m/s, the 1-DOF Den Hartog onset of an in-plane mode's dominant span,
    /// `None` for out-of-plane modes or a non-negative coefficient.
    pub closed_form_onset: Option<f64>,
}

/// The result of a scan at one ice angle.
#[derive(Debug, Clone)]
pub struct Scan {
    /// m/s, ascending: the speeds asked, up to the first without a static
    /// twist (`twist_divergence_speed`).
    pub speeds: Vec<f64>,
    /// m/s, the first speed asked at which the static twist has no
    /// equilibrium (static torsional divergence,
    /// [`SolveError::TwistDivergence`]); the scan ends before it. `None`
    /// when every speed has a static state.
    pub twist_divergence_speed: Option<f64>,
    /// rad, the ice angle θ of the iced spans.
    pub ice_angle: f64,
    pub branches: Vec<Branch>,
}

impl Scan {
    /// The damping ratio of every branch against wind speed, as the result
    /// file stores and the stability plot draws it, each branch labelled
    /// `mode K (family)`.
    pub fn data(&self) -> crate::output::StabilityData {
        crate::output::StabilityData {
            wind_speed: self.speeds.clone(),
            labels: (self.branches.iter())
                .map(|b| format!("mode {} ({})", b.mode.index, b.mode.family.name()))
                .collect(),
            damping_ratio: (self.branches.iter())
                .map(|b| b.damping_ratio.clone())
                .collect(),
        }
    }
}

/// The linearisation of a section about its static state at one wind speed.
#[derive(Debug, Clone)]
pub struct Linearised {
    /// The model refilled about `state`.
    pub model: LinearModel,
    /// The static state (of a line: its first wire's).
    pub state: StaticState,
    /// N·s/m, C_a: F ≈ −C_a v.
    pub damping: faer::sparse::SparseColMat<usize, f64>,
    /// N/m, K_a: F ≈ −K_a q; `None` without the twist DOF (the load does
    /// not depend on displacement).
    pub stiffness: Option<faer::sparse::SparseColMat<usize, f64>>,
}

/// A stability analysis prepared at one ice angle: the reference state,
/// model and basis; of a section, or of a line of several wires
/// ([`Stability::prepare_line`]).
#[derive(Debug, Clone)]
pub struct Stability {
    /// The section (of a line: its first wire's, whose damping keys, wind
    /// and ice angle the line shares).
    pub section: Section,
    /// m/s, the speed of the reference state and basis.
    pub reference_speed: f64,
    /// The reference static state (of a line: its first wire's).
    pub state: StaticState,
    /// The line's wires, `None` for a section.
    pub line: Option<LineWires>,
    pub model: LinearModel,
    /// The undamped modes of the basis, M-orthonormal at the reference state.
    pub basis: Modes,
    /// The structural damping at the reference state.
    pub damping: Damping,
    /// The structural damping of the projected system at every state.
    pub structural: StructuralDamping,
    pub options: StabilityOptions,
    lengths: Vec<f64>,
    /// n × N, M Φ at the reference state: maps shapes to reference
    /// coordinates, η_ref = (MΦ)ᵀ x.
    mass_basis: Mat<f64>,
}

/// What a model is assembled about: the section (of a line, its first
/// wire), the reference speed (m/s), the static state, the unstretched
/// lengths (m; a line keeps each wire's in `line`).
struct Reference {
    section: Section,
    speed: f64,
    state: StaticState,
    lengths: Vec<f64>,
    line: Option<LineWires>,
}

/// The preparations' programmer checks: a finite, non-negative reference
/// speed and a positive onset tolerance.
fn check_entry(reference_speed: f64, options: StabilityOptions) {
    assert!(reference_speed.is_finite() && reference_speed >= 0.0);
    assert!(
        options.tolerance.is_finite() && options.tolerance > 0.0,
        "the onset tolerance must be positive"
    );
}

/// `section` with its mean wind at `speed` (m/s).
pub(crate) fn with_speed(section: &Section, speed: f64) -> Section {
    let mut s = section.clone();
    if let Some(w) = s.wind.as_mut() {
        w.speed = speed;
    }
    s
}

/// `f` over `items`, on rayon's pool if `parallel`.
/// The family index of each Ritz mode whose coordinates in `basis` are the
/// columns of `eta`: the family holding the largest share of its kinetic
/// energy, as [`crate::modal`] classifies the undamped modes.
fn ritz_families(model: &LinearModel, basis: MatRef<'_, f64>, eta: MatRef<'_, f64>) -> Vec<usize> {
    let shapes = basis * eta;
    (0..shapes.ncols())
        .map(|j| {
            let shares = classify::energy_shares(&model.mesh, shapes.col(j)).families();
            classify::dominant_family(shares).index()
        })
        .collect()
}

fn map<T: Sync, R: Send>(items: &[T], parallel: bool, f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    if parallel {
        items.par_iter().map(f).collect()
    } else {
        items.iter().map(f).collect()
    }
}

impl Stability {
    /// Solves the statics at `reference_speed` (m/s), assembles the model and
    /// computes the basis.
    ///
    /// # Errors
    /// [`CaseError`](crate::error::CaseError) if `[aero]` or `[wind]` is missing; [`SolveError`] if
    /// more modes are asked than the model has or `basis < modes`; statics
    /// and modal failures.
    ///
    /// # Panics
    /// If `reference_speed` is negative or not finite, or
    /// `options.tolerance` is not positive and finite.
    pub fn prepare(
        section: Section,
        reference_speed: f64,
        options: StabilityOptions,
    ) -> Result<Self, Error> {
        check_entry(reference_speed, options);
        section.require_aerodynamics("a stability scan")?;
        let section = with_speed(&section, reference_speed);
        let lengths = statics::reference_lengths(&section)?;
        let state =
            statics::solve_at(&section, &lengths).map_err(|e| at_speed(e, reference_speed))?;
        let model = LinearModel::new(&section, &state);
        let reference = Reference {
            section,
            speed: reference_speed,
            state,
            lengths,
            line: None,
        };
        Self::about(reference, model, options)
    }

    /// As [`Self::prepare`] for the line of `wires` (each a wire's section,
    /// in the line's order) joined by `spacers`: the statics of every wire,
    /// the line's model and its basis. The damping keys, ice angle and wind
    /// are the first wire's (the line shares them).
    ///
    /// # Errors
    /// As [`Self::prepare`], for any wire; [`crate::error::CaseError`] if the
    /// wires cannot be joined ([`crate::mesh::Mesh::joined`]).
    ///
    /// # Panics
    /// As [`Self::prepare`], or if `wires` is empty.
    pub fn prepare_line(
        wires: &[Section],
        spacers: &[InterphaseSpacer],
        reference_speed: f64,
        options: StabilityOptions,
    ) -> Result<Self, Error> {
        Self::prepare_joined(wires, spacers, None, reference_speed, options)
    }

    /// As [`Self::prepare_line`], the wires also joined by the spacers of
    /// `bundle` when given (the wires are then its subconductors, their
    /// statics solved together: [`crate::load::bundle_statics`]).
    ///
    /// # Errors
    /// As [`Self::prepare_line`].
    ///
    /// # Panics
    /// As [`Self::prepare_line`].
    pub fn prepare_joined(
        wires: &[Section],
        spacers: &[InterphaseSpacer],
        bundle: Option<&crate::model::subconductors::SubconductorBundle>,
        reference_speed: f64,
        options: StabilityOptions,
    ) -> Result<Self, Error> {
        check_entry(reference_speed, options);
        let (line, mesh) = LineWires::prepare_with(wires, spacers, bundle, reference_speed)?;
        let reference = Reference {
            section: line.sections[0].clone(),
            speed: reference_speed,
            state: line.states[0].clone(),
            lengths: Vec::new(),
            line: Some(line),
        };
        Self::about(reference, LinearModel::of_mesh(mesh), options)
    }

    /// The basis and structural damping of `model`, assembled about
    /// `reference`.
    fn about(
        reference: Reference,
        model: LinearModel,
        options: StabilityOptions,
    ) -> Result<Self, Error> {
        let Reference {
            section,
            speed: reference_speed,
            state,
            lengths,
            line,
        } = reference;
        let n = model.dof_count();
        if options.modes == 0 || options.modes > n || options.basis < options.modes {
            return Err(SolveError::ModesExceedBasis {
                modes: options.modes,
                basis: options.basis,
                dofs: n,
            }
            .into());
        }
        let damped = section
            .damping_model
            .damped_modes(options.basis.min(n), n, &section.label)?;
        let size = options.basis.max(damped).min(n);
        let basis = modal::solve(&model, &ModalOptions::new(size))
            .map_err(|e| crate::validity::explain_uplift(&section, &state, e.into()))?;
        let ratios = modal::family_ratios(&section);
        let damping = modal::family_damping(&model, &basis, ratios, &section.damping_model, damped);
        let structural = match section.damping_model {
            DampingModel::Rayleigh { .. } => StructuralDamping::Rayleigh(damping.rayleigh),
            DampingModel::Modal { .. } => StructuralDamping::Modal {
                ratios,
                modes: damped,
            },
        };
        let mut mass_basis = Mat::<f64>::zeros(n, basis.shapes.ncols());
        sparse_dense_matmul(
            mass_basis.as_mut(),
            Accum::Replace,
            model.mass.as_ref(),
            basis.shapes.as_ref(),
            1.0,
            Par::Seq,
        );
        Ok(Self {
            mass_basis,
            section,
            reference_speed,
            state,
            line,
            model,
            basis,
            damping,
            structural,
            options,
            lengths,
        })
    }

    /// The model refilled about the static state at `speed` (m/s), with that
    /// state and its aerodynamic damping C_a.
    ///
    /// # Errors
    /// A statics failure.
    pub fn model_at(
        &self,
        speed: f64,
    ) -> Result<
        (
            LinearModel,
            StaticState,
            faer::sparse::SparseColMat<usize, f64>,
        ),
        Error,
    > {
        self.linearised_at(speed)
            .map(|l| (l.model, l.state, l.damping))
    }

    /// The model refilled about the static state at `speed` (m/s), with the
    /// aerodynamic damping C_a and stiffness K_a there.
    ///
    /// # Errors
    /// A statics failure.
    pub fn linearised_at(&self, speed: f64) -> Result<Linearised, Error> {
        if let Some(line) = &self.line {
            return line.linearised_at(&self.model, speed);
        }
        let section = with_speed(&self.section, speed);
        let state = statics::solve_at(&section, &self.lengths).map_err(|e| at_speed(e, speed))?;
        let mut model = self.model.clone();
        model.refill(&section, &state);
        let load =
            crate::load::aerodynamic(&section, &state, &model.mesh).expect("aero and wind checked");
        let damping = forcing_damping(&model, &*load);
        let stiffness = forcing_stiffness(&model, &*load);
        Ok(Linearised {
            model,
            state,
            damping,
            stiffness,
        })
    }

    /// The basis at the state of `model`: one step of subspace iteration
    /// from the reference modes, Z = K⁻¹ M Φ Ω² (column k scaled by ω_k², so
    /// that Z = Φ at the reference state). It follows the change of the mode
    /// shapes with the static state (swing, tension) to second order in the
    /// ratio ω_k / ω_(N+1) at the cost of one banded factorisation.
    ///
    /// # Errors
    /// [`SolveError::NotPositiveDefinite`] if K is not positive definite.
    pub fn basis_at(&self, model: &LinearModel) -> Result<Mat<f64>, SolveError> {
        let (n, size) = self.mass_basis.shape();
        let mut z = Mat::<f64>::zeros(n, size);
        sparse_dense_matmul(
            z.as_mut(),
            Accum::Replace,
            model.mass.as_ref(),
            self.basis.shapes.as_ref(),
            1.0,
            Par::Seq,
        );
        let mut solver = SpdSolver::new(
            &model.symbolic,
            model.stiffness.val(),
            &model.lowrank,
            size,
            "the stiffness matrix",
        )?;
        solver.solve_in_place(z.as_mut());
        for (k, lambda) in self.basis.eigenvalues.iter().enumerate() {
            z.col_mut(k).iter_mut().for_each(|x| *x *= lambda);
        }
        Ok(z)
    }

    /// The projected spectrum at `speed` (m/s), its shapes in the reference
    /// basis's coordinates (unit norm).
    ///
    /// # Errors
    /// A statics failure or [`SolveError`] from the eigensolvers.
    pub fn spectrum(&self, speed: f64) -> Result<Spectrum, Error> {
        let linearised = self.linearised_at(speed)?;
        let model = &linearised.model;
        let basis = self.basis_at(model)?;
        let mut reduced = Reduced::new(model, linearised.damping.as_ref(), basis.as_ref());
        if let Some(ka) = &linearised.stiffness {
            reduced = reduced.with_aero_stiffness(ka.as_ref(), basis.as_ref());
        }
        let families = |eta: MatRef<'_, f64>| ritz_families(model, basis.as_ref(), eta);
        let mut spectrum = reduced::solve(&reduced, self.structural, &families, speed)?;
        // η_ref = (MΦ)ᵀ Z η, for the real and imaginary parts.
        let mut g = Mat::<f64>::zeros(basis.ncols(), basis.ncols());
        matmul(
            g.as_mut(),
            Accum::Replace,
            self.mass_basis.transpose(),
            basis.as_ref(),
            1.0,
            Par::Seq,
        );
        let (size, count) = spectrum.shapes.shape();
        let part = |f: fn(&c64) -> f64| {
            Mat::<f64>::from_fn(size, count, |i, j| f(&spectrum.shapes[(i, j)]))
        };
        let (re, im) = (&g * part(|z| z.re), &g * part(|z| z.im));
        for j in 0..count {
            let norm = (0..size)
                .map(|i| re[(i, j)].powi(2) + im[(i, j)].powi(2))
                .sum::<f64>()
                .sqrt();
            for i in 0..size {
                spectrum.shapes[(i, j)] = c64::new(re[(i, j)] / norm, im[(i, j)] / norm);
            }
        }
        Ok(spectrum)
    }

    /// ζ of the mode whose shape matches `shape` best at `speed`. A speed
    /// whose static twist has no equilibrium counts as unstable (static
    /// torsional divergence), with ζ = [`NO_STATIC_TWIST`].
    fn ratio_like(&self, speed: f64, shape: &[c64]) -> Result<f64, Error> {
        let s = match self.spectrum(speed) {
            Err(Error::Solve(e)) if e.is_twist_divergence() => return Ok(NO_STATIC_TWIST),
            s => s?,
        };
        let (j, _) = track::assign(&[shape.to_vec()], s.shapes.as_ref())[0];
        Ok(damping_ratio(s.eigenvalues[j]))
    }

    /// m/s, the closed-form 1-DOF onset of `mode` with damping ratio
    /// `ratio`, for an in-plane mode: mass, diameter and coefficient of its
    /// dominant span at the mean angle of attack θ + β.
    pub fn closed_form_onset(&self, mode: &Mode, ratio: f64) -> Option<f64> {
        if mode.family != Family::InPlane {
            return None;
        }
        let (section, state, j) = match &self.line {
            Some(line) => line.span_owner(&self.model.mesh, mode.span),
            None => (&self.section, &self.state, mode.span),
        };
        let wind = section.wind.as_ref()?;
        let aero = span_aerodynamics(section)?;
        let span = &aero[j];
        let coefficient =
            den_hartog_coefficient(&span.coefficients, span.ice_angle + wind.incidence);
        onset_speed(
            state.spans[j].mass_per_length,
            ratio,
            mode.omega,
            wind.air_density,
            span.diameter,
            coefficient,
        )
    }

    /// Scans `speeds` (m/s, ascending, the first at or above the reference
    /// speed for a meaningful basis), follows the lowest
    /// [`StabilityOptions::modes`] modes and refines their onsets. A speed
    /// past the first one whose static twist has no equilibrium ends the
    /// scan there ([`Scan::twist_divergence_speed`]).
    ///
    /// # Errors
    /// A statics or eigensolver failure at a scanned speed, or a static
    /// twist without equilibrium at the first speed.
    ///
    /// # Panics
    /// If `speeds` is empty, not ascending, or holds a negative or non-finite
    /// value.
    pub fn scan(&self, speeds: &[f64]) -> Result<Scan, Error> {
        assert!(!speeds.is_empty(), "scan: no wind speeds");
        assert!(
            speeds.iter().all(|u| u.is_finite() && *u >= 0.0)
                && speeds.windows(2).all(|w| w[0] < w[1]),
            "scan: speeds must be finite, non-negative and ascending"
        );
        let parallel = self.options.parallel;
        let mut results = map(speeds, parallel, |&u| self.spectrum(u));
        // The scan ends at the first speed whose static twist has no
        // equilibrium (static torsional divergence): there is no state to
        // linearise about.
        let end = (results.iter())
            .position(|r| matches!(r, Err(Error::Solve(e)) if e.is_twist_divergence()))
            .filter(|&j| j > 0)
            .unwrap_or(results.len());
        let twist_divergence_speed = speeds.get(end).copied();
        results.truncate(end);
        let speeds = &speeds[..end];
        let spectra: Vec<Spectrum> = results.into_iter().collect::<Result<_, _>>()?;
        let count = self.options.modes;
        let size = self.basis.shapes.ncols();
        let mut previous: Vec<Vec<c64>> = (0..count)
            .map(|k| {
                (0..size)
                    .map(|i| c64::new(if i == k { 1.0 } else { 0.0 }, 0.0))
                    .collect()
            })
            .collect();
        let mut branches: Vec<Branch> = (0..count)
            .map(|k| {
                let mode = self.basis.modes[k];
                let phi = self.basis.shapes.col(k);
                let ratio = self.damping.ratio_of(&self.model, phi, mode.omega);
                Branch {
                    mode,
                    structural_damping_ratio: ratio,
                    damping_ratio: Vec::with_capacity(speeds.len()),
                    growth_rate: Vec::with_capacity(speeds.len()),
                    damped_omega: Vec::with_capacity(speeds.len()),
                    mac: Vec::with_capacity(speeds.len()),
                    onset_speed: None,
                    min_damping_ratio: f64::INFINITY,
                    closed_form_onset: self.closed_form_onset(&mode, ratio),
                }
            })
            .collect();
        // Per branch, its shape at every speed (for the refinement).
        let mut shapes: Vec<Vec<Vec<c64>>> = vec![Vec::with_capacity(speeds.len()); count];
        for s in &spectra {
            let matched = track::assign(&previous, s.shapes.as_ref());
            for (k, (j, mac)) in matched.into_iter().enumerate() {
                let lambda = s.eigenvalues[j];
                let b = &mut branches[k];
                let zeta = damping_ratio(lambda);
                b.damping_ratio.push(zeta);
                b.growth_rate.push(lambda.re);
                b.damped_omega.push(lambda.im);
                b.mac.push(mac);
                b.min_damping_ratio = b.min_damping_ratio.min(zeta);
                previous[k] = track::column(s.shapes.as_ref(), j);
                shapes[k].push(previous[k].clone());
            }
        }
        let tolerance = self.options.tolerance;
        let onsets: Vec<Result<Option<f64>, Error>> =
            map(&(0..count).collect::<Vec<_>>(), parallel, |&k| {
                let z = &branches[k].damping_ratio;
                if z[0] <= 0.0 {
                    return Ok(Some(speeds[0]));
                }
                match (1..z.len()).find(|&j| z[j] <= 0.0) {
                    None => Ok(None),
                    Some(j) => {
                        let shape = &shapes[k][j - 1];
                        track::refine_zero(
                            (speeds[j - 1], z[j - 1]),
                            (speeds[j], z[j]),
                            tolerance,
                            |u| self.ratio_like(u, shape),
                        )
                        .map(Some)
                    }
                }
            });
        for (b, onset) in branches.iter_mut().zip(onsets) {
            b.onset_speed = onset?;
        }
        Ok(Scan {
            speeds: speeds.to_vec(),
            twist_divergence_speed,
            ice_angle: self.section.ice.as_ref().map_or(0.0, |i| i.angle),
            branches,
        })
    }
}

/// The stability map: a [`Scan`] of `speeds` (m/s) at every ice angle of
/// `ice_angles` (rad), each about its own reference state at `speeds[0]`.
///
/// # Errors
/// [`CaseError`](crate::error::CaseError) if the case has no `[ice]` table; as [`Stability::prepare`]
/// and [`Stability::scan`].
///
/// # Panics
/// As [`Stability::scan`], or if an angle is not finite.
pub fn stability_map(
    section: &Section,
    speeds: &[f64],
    ice_angles: &[f64],
    options: StabilityOptions,
) -> Result<Vec<Scan>, Error> {
    if section.ice.is_none() {
        return Err(section
            .missing(
                "ice",
                "an ice-angle sweep needs an [ice] table (the angle it varies)",
            )
            .into());
    }
    assert!(!speeds.is_empty(), "stability_map: no wind speeds");
    ice_angles
        .iter()
        .map(|&theta| {
            Stability::prepare(with_ice_angle(section, theta), speeds[0], options)?.scan(speeds)
        })
        .collect()
}

/// The stability map of a line ([`Stability::prepare_line`]): as
/// [`stability_map`], every iced wire's ice at each angle of `ice_angles`
/// (rad) in turn.
///
/// # Errors
/// [`CaseError`](crate::error::CaseError) naming `ice` if no wire has ice;
/// as [`Stability::prepare_line`] and [`Stability::scan`].
///
/// # Panics
/// As [`stability_map`], or if `wires` is empty.
pub fn stability_map_line(
    wires: &[Section],
    spacers: &[InterphaseSpacer],
    speeds: &[f64],
    ice_angles: &[f64],
    options: StabilityOptions,
) -> Result<Vec<Scan>, Error> {
    if wires.iter().all(|w| w.ice.is_none()) {
        return Err(wires[0]
            .missing(
                "ice",
                "an ice-angle sweep needs ice on a wire (the angle it varies)",
            )
            .into());
    }
    assert!(!speeds.is_empty(), "stability_map: no wind speeds");
    ice_angles
        .iter()
        .map(|&theta| {
            let iced: Vec<Section> = wires.iter().map(|w| with_ice_angle(w, theta)).collect();
            Stability::prepare_line(&iced, spacers, speeds[0], options)?.scan(speeds)
        })
        .collect()
}

/// `section` with its ice (if any) at angle `theta` (rad).
///
/// # Panics
/// If `theta` is not finite.
fn with_ice_angle(section: &Section, theta: f64) -> Section {
    assert!(theta.is_finite(), "stability_map: ice angle not finite");
    let mut s = section.clone();
    if let Some(ice) = s.ice.as_mut() {
        ice.angle = theta;
    }
    s
}

/// The damping ratio an onset's refinement takes at a speed without a
/// static twist: unstable, and far enough below any mode's ζ that the
/// secant leans to the speeds that have a state.
const NO_STATIC_TWIST: f64 = -1.0;

/// A statics failure at one wind speed of a scan, saying which speed: the
/// case itself may be fine at the others.
fn at_speed(e: Error, speed: f64) -> Error {
    match e {
        Error::Solve(e) => SolveError::AtSpeed {
            speed,
            source: Box::new(e),
        }
        .into(),
        other => other,
    }
}
