//! Modal analysis of the linear model: the lowest modes of K φ = ω² M φ with
//! K = K_sparse + U Uᵀ.
//!
//! The sparse route is block shift-invert Lanczos ([`lanczos`]) on the
//! bordered LDLᵀ of K_sparse − σM with the span terms ([`operator`]); tiny models go to the dense
//! solver ([`dense`]), which the tests also use as a cross-check. Shapes are
//! M-orthonormal (φᵀ M φ = 1 kg·m², DOFs in m). Each mode is classified by
//! [`classify`]: family by kinetic-energy share, dominant span by kinetic
//! energy, symmetry of the dominant family's displacement about the dominant
//! span's mid-point, and the modal mass of the shape scaled to a largest DOF
//! of its family of 1 (m, or rad for a torsional mode).

pub mod classify;
pub mod dense;
pub mod lanczos;
pub mod operator;

pub use lanczos::{LanczosInfo, LanczosOptions};
pub use operator::ShiftInvert;

use crate::assemble::{Damping, LinearModel, Rayleigh};
use crate::error::Error;
use crate::error::SolveError;
use crate::mesh::Family;
use crate::model::damping::DampingModel;
use crate::model::Section;
use faer::Mat;
use serde::Serialize;

/// Models with at most this many DOFs are solved densely by [`Method::Auto`].
pub const DENSE_LIMIT: usize = 200;
/// Relative margin below the highest eigenvalue found at which the Sturm
/// check counts eigenvalues (well above Lanczos's relative error ~1e-12).
const STURM_MARGIN: f64 = 1e-8;

/// Symmetry of a mode in its dominant span.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Symmetry {
    Symmetric,
    Antisymmetric,
}

impl Symmetry {
    /// The name used in tables and files (as serialised).
    pub fn name(self) -> &'static str {
        match self {
            Symmetry::Symmetric => "symmetric",
            Symmetry::Antisymmetric => "antisymmetric",
        }
    }
}

/// One mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mode {
    /// 1-based, in ascending frequency.
    pub index: usize,
    /// rad/s.
    pub omega: f64,
    /// Hz.
    pub frequency: f64,
    pub family: Family,
    pub symmetry: Symmetry,
    /// 0-based dominant span.
    pub span: usize,
    /// kg, φᵀMφ for the shape scaled so that its largest translation is
    /// 1 m; for a torsional mode kg·m², its largest twist 1 rad.
    pub modal_mass: f64,
    /// Fraction of the modal kinetic energy in the in-plane family.
    pub in_plane_share: f64,
}

/// Which eigensolver to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Dense up to [`DENSE_LIMIT`] DOFs, block Lanczos above.
    Auto,
    Dense,
    Lanczos,
}

/// Options of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalOptions {
    /// Number of modes wanted.
    pub count: usize,
    pub method: Method,
    /// (rad/s)², σ ≤ 0: a lower bound for the shift of the shift-invert
    /// operator, which the sparse solver moves up to just below the lowest
    /// eigenvalue by Sturm counts.
    pub shift: f64,
    pub lanczos: LanczosOptions,
}

impl ModalOptions {
    /// Defaults for `count` modes: σ = 0, blocks of 2 columns (the exact
    /// pairs of coinciding in-plane and out-of-plane antisymmetric modes;
    /// doubled by the Sturm check while a multiplicity is missed), basis up to
    /// 8 · count + 64 columns, residual tolerance 1e-10.
    pub fn new(count: usize) -> Self {
        Self {
            count,
            method: Method::Auto,
            shift: 0.0,
            lanczos: LanczosOptions {
                block: 2,
                max_basis: 8 * count + 64,
                tolerance: 1e-10,
            },
        }
    }
}

/// The modes of a model.
#[derive(Debug, Clone)]
pub struct Modes {
    pub modes: Vec<Mode>,
    /// n × count, M-orthonormal, column i the shape of `modes[i]`.
    pub shapes: Mat<f64>,
    /// (rad/s)², eigenvalues ω² in ascending order.
    pub eigenvalues: Vec<f64>,
    /// Block Lanczos statistics; `None` for the dense solver.
    pub info: Option<LanczosInfo>,
}

/// The lowest `options.count` modes of `model`.
///
/// # Errors
/// [`SolveError::ModeCount`] for a count outside 1..=DOFs, `InvalidShift`
/// for a positive shift, `NotPositiveDefinite`; [`SolveError::NoConvergence`]
/// if Lanczos does not converge.
pub fn solve(model: &LinearModel, options: &ModalOptions) -> Result<Modes, SolveError> {
    let n = model.dof_count();
    let count = options.count;
    if count == 0 || count > n {
        return Err(SolveError::ModeCount { count, dofs: n });
    }
    if !(options.shift <= 0.0 && options.shift.is_finite()) {
        return Err(SolveError::InvalidShift {
            shift: options.shift,
        });
    }
    let dense = match options.method {
        Method::Dense => true,
        Method::Lanczos => false,
        Method::Auto => {
            n <= DENSE_LIMIT || options.lanczos.max_basis.min(n) < 2 * options.lanczos.block
        }
    };
    let (eigenvalues, shapes, info) = if dense {
        let (lambda, phi) = dense::lowest(model, count)?;
        (lambda, phi, None)
    } else {
        let (lambda, phi, info) = sparse_lowest(model, options)?;
        (lambda, phi, Some(info))
    };
    let modes = eigenvalues
        .iter()
        .enumerate()
        .map(|(i, &lambda)| classify::classify(&model.mesh, shapes.col(i), lambda, i + 1))
        .collect();
    Ok(Modes {
        modes,
        shapes,
        eigenvalues,
        info,
    })
}

/// Relative distance below the lowest eigenvalue at which the Lanczos shift
/// is placed ([`shift_below_lowest`]). 1 % needs four counts fewer than
/// 0.1 % and no more Lanczos steps on the ten-span benchmark case: 5 % fewer
/// instructions for `gallop modes --count 20` (callgrind, benches/README.md).
const SHIFT_GAP: f64 = 1e-2;

/// (rad/s)², a shift σ ≥ `lower` just below the lowest eigenvalue λ₁
/// (within [`SHIFT_GAP`] of it), found by Sturm counts alone: factor-4 steps
/// from 1 (rad/s)² to bracket λ₁, then geometric bisection. K − σM stays
/// positive definite, and shift-invert then separates the lowest modes of a
/// tight cluster (many similar spans) far better than σ = 0: the relative
/// gap between the wanted θ = 1/(λ − σ) and the next one grows by about
/// λ / (λ − λ₁). About ten O(n) factorisations, for the inertia alone.
///
/// # Errors
/// As [`operator::count_below`].
fn shift_below_lowest(
    model: &LinearModel,
    sturm: &mut operator::SturmCount,
    lower: f64,
) -> Result<f64, SolveError> {
    // lo: no eigenvalue below it (σ ≤ 0 has none); hi: at least one.
    let mut below = |sigma: f64| sturm.below(model, sigma).map(|c| c == 0);
    let (mut lo, mut hi) = (lower, 1.0);
    while below(hi)? {
        lo = hi;
        hi *= 4.0;
        if !hi.is_finite() {
            return Ok(lower);
        }
    }
    if lo <= 0.0 {
        lo = hi / 4.0;
        while !below(lo)? {
            if lo < f64::MIN_POSITIVE {
                return Ok(lower);
            }
            hi = lo;
            lo /= 4.0;
        }
    }
    while hi - lo > SHIFT_GAP * hi {
        let mid = (lo * hi).sqrt();
        if below(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(lo)
}

/// Block Lanczos with a Sturm check: if more eigenvalues lie below the
/// highest one found than were found (a multiplicity larger than the block),
/// the block is doubled, up to `count` columns.
fn sparse_lowest(
    model: &LinearModel,
    options: &ModalOptions,
) -> Result<(Vec<f64>, Mat<f64>, LanczosInfo), SolveError> {
    let count = options.count;
    let mut lanczos = options.lanczos;
    lanczos.block = lanczos.block.clamp(1, count);
    let mut sturm = operator::SturmCount::new(model);
    let shift = shift_below_lowest(model, &mut sturm, options.shift)?;
    loop {
        let mut op = ShiftInvert::new(model, shift, lanczos.block)?;
        let (theta, phi, info) =
            match lanczos::largest(&mut op, model.mass.as_ref(), count, &lanczos) {
                Ok(found) => found,
                // Long sections of similar spans pack many modes into a narrow
                // band; without restarts the basis must grow to separate them.
                Err(SolveError::NoConvergence { .. }) if lanczos.max_basis < model.dof_count() => {
                    lanczos.max_basis = (2 * lanczos.max_basis).min(model.dof_count());
                    continue;
                }
                Err(e) => return Err(e),
            };
        let lambda: Vec<f64> = theta.iter().map(|t| shift + 1.0 / t).collect();
        if lanczos.block == count {
            return Ok((lambda, phi, info));
        }
        // Every eigenvalue below the cut must be among those found; copies of
        // the highest value itself beyond `count` are not wanted.
        let top = lambda.iter().copied().fold(0.0, f64::max);
        let cut = top * (1.0 - STURM_MARGIN);
        let found = lambda.iter().filter(|&&l| l < cut).count();
        if sturm.below(model, cut)? == found {
            return Ok((lambda, phi, info));
        }
        lanczos.block = (2 * lanczos.block).min(count);
        lanczos.max_basis = lanczos.max_basis.max(4 * lanczos.block);
    }
}

/// The structural damping of ratio `ratio` and model `model` on `linear`
/// with its modes `modes`: for [`DampingModel::Modal`], `ratio` on each of
/// the lowest `count` of them ([`Damping::modal`]); for
/// [`DampingModel::Rayleigh`], matched at its anchors (`modes` unused).
///
/// # Panics
/// For the modal model, if `count` is 0 or more than the modes computed.
pub fn damping_for(
    linear: &LinearModel,
    modes: &Modes,
    ratio: f64,
    model: &DampingModel,
    count: usize,
) -> Damping {
    family_damping(linear, modes, [ratio; 3], model, count)
}

/// [`damping_for`] with a ratio per family (indexed by [`Family::index`]):
/// each of the lowest `count` modes takes its family's. The Rayleigh model
/// takes `ratios[0]` (a case cannot give it another ratio for the
/// torsional modes, `model::torsion`).
///
/// # Panics
/// As [`damping_for`].
pub fn family_damping(
    linear: &LinearModel,
    modes: &Modes,
    ratios: [f64; 3],
    model: &DampingModel,
    count: usize,
) -> Damping {
    match *model {
        DampingModel::Rayleigh { anchors_hz: [a, b] } => {
            let tau = std::f64::consts::TAU;
            Damping::rayleigh(Rayleigh::matched(ratios[0], tau * a, tau * b))
        }
        DampingModel::Modal { .. } => {
            assert!(count >= 1 && count <= modes.modes.len());
            let damped = &modes.modes[..count];
            let omegas: Vec<f64> = damped.iter().map(|m| m.omega).collect();
            let per_mode: Vec<f64> = damped.iter().map(|m| ratios[m.family.index()]).collect();
            Damping::modal(linear, modes.shapes.as_ref(), &omegas, &per_mode)
        }
    }
}

/// The damping ratio of each family of `section` (indexed by
/// [`Family::index`]): `damping.ratio`, and `damping.torsion_ratio` for the
/// torsional modes.
pub fn family_ratios(section: &Section) -> [f64; 3] {
    let ratio = section.damping_ratio;
    let torsional = section.torsion.as_ref().map_or(ratio, |t| t.damping_ratio);
    [ratio, ratio, torsional]
}

/// The lowest `wanted` modes (or more) of `model` and the structural
/// damping of `section` as an analysis that computes `computed` modes
/// applies it (`damping.modes`, else all `computed`, at least
/// [`crate::model::damping::MIN_DAMPED_MODES`]).
///
/// # Errors
/// [`crate::error::CaseError`] naming `damping.modes` if it exceeds the
/// DOFs; the modal solver's errors.
pub fn with_damping(
    model: &LinearModel,
    section: &Section,
    computed: usize,
    wanted: usize,
) -> Result<(Modes, Damping), Error> {
    let n = model.dof_count();
    let damped = section
        .damping_model
        .damped_modes(computed.min(n), n, &section.label)?;
    let modes = solve(model, &ModalOptions::new(wanted.max(damped).max(1).min(n)))?;
    let damping = family_damping(
        model,
        &modes,
        family_ratios(section),
        &section.damping_model,
        damped,
    );
    Ok((modes, damping))
}

impl Modes {
    /// Keeps the lowest `count` of these modes (in place: no copy of the
    /// shapes); more than there are keeps them all.
    pub fn truncate(&mut self, count: usize) {
        let count = count.min(self.modes.len());
        self.modes.truncate(count);
        self.eigenvalues.truncate(count);
        self.shapes.truncate(self.shapes.nrows(), count);
    }

    /// The lowest `count` of these modes.
    ///
    /// # Panics
    /// If there are fewer.
    pub fn truncated(&self, count: usize) -> Modes {
        assert!(count <= self.modes.len());
        Modes {
            modes: self.modes[..count].to_vec(),
            shapes: self.shapes.subcols(0, count).to_owned(),
            eigenvalues: self.eigenvalues[..count].to_vec(),
            info: self.info,
        }
    }
}
