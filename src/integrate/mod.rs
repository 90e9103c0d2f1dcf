//! Time integration of the linear structure under nonlinear loads:
//!
//! M a + C v + (K_sparse + U Uᵀ) q = F(t, q, v),
//! C = C_sparse + β U Uᵀ + W Wᵀ,
//!
//! with q the DOF displacements from the static state (m), v = q̇, a = q̈.
//! M, C_sparse and K_sparse share one CSC pattern; U is the n × r factor of
//! the spans' condensed stretching, column j on span j's DOFs; W the dense
//! n × N factor of the modal damping ([`crate::assemble::damping`]), applied
//! as W (Wᵀ v) in 4 · n · N flops. Two families of scheme:
//!
//! - [`rk4::Rk4`]: classical fixed-step fourth-order Runge–Kutta on (q, v),
//!   explicit; refuses a step above its stability limit
//!   ([`stability::rk4_limit`]).
//! - [`newmark::Newmark`]: Newmark-β (average acceleration by default) and its
//!   HHT-α variant, implicit, the effective matrix factorised once; a
//!   state-dependent load is iterated to convergence within each step.
//!
//! Both evaluate C v + K q through [`InternalForce`] (the linear
//! [`Structure`] by default) and the load through [`Forcing`].

pub mod internal;
pub mod newmark;
pub mod rk4;
pub mod stability;

/// The load interface the schemes step under (defined with the loads).
pub use crate::load::{Forcing, FreeVibration};
pub use internal::{InternalForce, Tangent};

use crate::error::SolveError;
use crate::linalg::{
    shared_pattern_mul, BorderedSymbolic, ColumnBlocks, Layout, PackedProduct, RowBlock, SpdSolver,
};
use faer::sparse::SymbolicSparseColMat;
use std::sync::Arc;

/// The linear structure: matrices on one shared pattern, values in CSC
/// order. The values are fixed by [`Structure::new`], which packs K and C
/// for [`Structure::internal_force`]; they are read through accessors, so
/// the packed copy cannot go stale.
#[derive(Debug, Clone)]
pub struct Structure {
    pattern: SymbolicSparseColMat<usize>,
    /// The solvers' symbolic analysis of the pattern with U's supports,
    /// shared with the model (mass and effective-matrix factorisations).
    symbolic: Arc<BorderedSymbolic>,
    /// kg.
    mass: Vec<f64>,
    /// N·s/m, the sparse part of C.
    damping: Vec<f64>,
    /// N/m, the banded part of K.
    stiffness: Vec<f64>,
    /// √(N/m), n × r: K = K_sparse + U Uᵀ.
    lowrank: ColumnBlocks,
    /// s, β of the damping's span term β U Uᵀ.
    span_damping: f64,
    /// n × N, W of the damping's modal term W Wᵀ (N = 0: none).
    modal: RowBlock,
    /// Whether C holds the elements' own dashpots (RK4's limit then also
    /// looks for the most damped mode: [`stability`]).
    element_dashpots: bool,
    /// K_sparse and C packed for the product.
    stiffness_damping: PackedProduct<2>,
}

impl Structure {
    /// The structure of these matrices (values in the CSC order of
    /// `pattern`), analysed without a layout (the solvers' general paths).
    pub fn new(
        pattern: SymbolicSparseColMat<usize>,
        mass: Vec<f64>,
        damping: Vec<f64>,
        stiffness: Vec<f64>,
        lowrank: ColumnBlocks,
    ) -> Self {
        let layout = Layout::unstructured(pattern.ncols());
        let symbolic = BorderedSymbolic::for_blocks(&pattern, &lowrank, layout);
        Self::on(symbolic, mass, damping, stiffness, lowrank)
    }

    /// The structure of these matrices on an existing symbolic analysis
    /// (values in the CSC order of its pattern, U on its supports).
    pub fn on(
        symbolic: Arc<BorderedSymbolic>,
        mass: Vec<f64>,
        damping: Vec<f64>,
        stiffness: Vec<f64>,
        lowrank: ColumnBlocks,
    ) -> Self {
        let pattern = symbolic.pattern().clone();
        let stride = symbolic.layout().chain_stride();
        let stiffness_damping = PackedProduct::new(&pattern, stride, [&stiffness, &damping]);
        let n = pattern.ncols();
        Self {
            pattern,
            symbolic,
            mass,
            damping,
            stiffness,
            lowrank,
            span_damping: 0.0,
            modal: RowBlock::empty(n),
            element_dashpots: false,
            stiffness_damping,
        }
    }

    /// The same with the damping's low-rank terms: C = C_sparse +
    /// `span_damping` U Uᵀ + W Wᵀ, W = `modal` (n × N).
    ///
    /// # Panics
    /// If `modal` does not have n rows.
    pub fn with_damping_terms(mut self, span_damping: f64, modal: RowBlock) -> Self {
        assert_eq!(modal.nrows(), self.len());
        self.span_damping = span_damping;
        self.modal = modal;
        self
    }

    /// The same, marked as holding the elements' own dashpots in C
    /// (`present`), which RK4's stability limit must see.
    pub fn with_element_dashpots(mut self, present: bool) -> Self {
        self.element_dashpots = present;
        self
    }

    /// Whether C holds the elements' own dashpots.
    pub fn has_element_dashpots(&self) -> bool {
        self.element_dashpots
    }

    /// s, β of the damping's span term β U Uᵀ.
    pub fn span_damping(&self) -> f64 {
        self.span_damping
    }

    /// W of the damping's modal term W Wᵀ.
    pub fn modal_damping(&self) -> &RowBlock {
        &self.modal
    }

    /// Length of the scratch of [`Self::internal_force`]: the spans r plus
    /// the rank N of the modal term.
    pub fn scratch_len(&self) -> usize {
        self.lowrank.ncols() + self.modal.ncols()
    }

    /// out += sign · (U Uᵀ (q + β v) + W Wᵀ v): the low-rank terms of
    /// C v + K q (of C v alone without `q`).
    #[inline(always)]
    fn add_low_rank(
        &self,
        sign: f64,
        q: Option<&[f64]>,
        v: &[f64],
        scratch: &mut [f64],
        out: &mut [f64],
    ) {
        let (span, modal) = scratch.split_at_mut(self.lowrank.ncols());
        let beta = self.span_damping;
        if q.is_some() || beta != 0.0 {
            for (j, s) in span.iter_mut().enumerate() {
                let stretch = q.map_or(0.0, |q| self.lowrank.col_dot(j, q));
                let rate = if beta == 0.0 {
                    0.0
                } else {
                    beta * self.lowrank.col_dot(j, v)
                };
                *s = sign * (stretch + rate);
            }
            self.lowrank.add_mul(span, out);
        }
        if !modal.is_empty() {
            self.modal.tr_mul(v, modal);
            self.modal.add_mul(sign, modal, out);
        }
    }

    /// out += (β U Uᵀ + W Wᵀ) v, the low-rank part of C v; `scratch` has
    /// length [`Self::scratch_len`].
    #[inline(always)]
    pub fn add_low_rank_damping(&self, v: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        self.add_low_rank(1.0, None, v, scratch, out);
    }

    /// out = C v (allocates: for set-up and checks, not for steps).
    pub fn damping_force(&self, v: &[f64], out: &mut [f64]) {
        let mut scratch = vec![0.0; self.scratch_len()];
        shared_pattern_mul(&self.pattern, &[(&self.damping, v)], out);
        self.add_low_rank_damping(v, &mut scratch, out);
    }

    /// The pattern all three matrices share.
    pub fn pattern(&self) -> &SymbolicSparseColMat<usize> {
        &self.pattern
    }

    /// The solvers' symbolic analysis of the pattern and U's supports.
    pub fn symbolic(&self) -> &Arc<BorderedSymbolic> {
        &self.symbolic
    }

    /// kg, M's values in the pattern's CSC order.
    pub fn mass(&self) -> &[f64] {
        &self.mass
    }

    /// N·s/m, the values of C's sparse part in the pattern's CSC order
    /// (the low-rank terms: [`Self::span_damping`], [`Self::modal_damping`]).
    pub fn damping(&self) -> &[f64] {
        &self.damping
    }

    /// N/m, K_sparse's values in the pattern's CSC order.
    pub fn stiffness(&self) -> &[f64] {
        &self.stiffness
    }

    /// √(N/m), the span factor U of K = K_sparse + U Uᵀ.
    pub fn lowrank(&self) -> &ColumnBlocks {
        &self.lowrank
    }

    /// M factorised for solves, ordered like the effective matrices: with
    /// the span blocks of U at zero values (exactly M, since U Uᵀ is then
    /// zero), the bordered ordering eliminates each clamp after its two
    /// spans, and the solve runs their in-plane and out-of-plane chains side
    /// by side where a band factor chains every row to the one before.
    ///
    /// # Errors
    /// [`crate::error::SolveError`] if M is not positive definite.
    pub fn mass_solver(&self) -> Result<SpdSolver, SolveError> {
        let u = &self.lowrank;
        let supports: Vec<_> = (0..u.ncols()).map(|j| u.support(j)).collect();
        SpdSolver::new(
            &self.symbolic,
            &self.mass,
            &ColumnBlocks::zeros(self.len(), &supports),
            1,
            "the mass matrix",
        )
    }

    /// Number of DOFs.
    pub fn len(&self) -> usize {
        self.pattern.ncols()
    }

    /// Whether there are no DOFs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// out = C v + K q; `scratch` has length [`Self::scratch_len`].
    pub fn internal_force(&self, q: &[f64], v: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        crate::linalg::wide(
            #[inline(always)]
            || {
                self.stiffness_damping.mul([q, v], out);
                self.add_low_rank(1.0, Some(q), v, scratch, out);
            },
        )
    }

    /// out −= C v + K q; `scratch` has length [`Self::scratch_len`].
    pub fn sub_internal_force(&self, q: &[f64], v: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        crate::linalg::wide(
            #[inline(always)]
            || {
                self.stiffness_damping.sub_mul([q, v], out);
                self.add_low_rank(-1.0, Some(q), v, scratch, out);
            },
        )
    }

    /// J, kinetic plus strain energy ½ vᵀ M v + ½ qᵀ K q.
    pub fn energy(&self, q: &[f64], v: &[f64]) -> f64 {
        let n = self.len();
        let (mut mv, mut kq) = (vec![0.0; n], vec![0.0; n]);
        let mut scratch = vec![0.0; self.lowrank.ncols()];
        shared_pattern_mul(&self.pattern, &[(&self.mass, v)], &mut mv);
        shared_pattern_mul(&self.pattern, &[(&self.stiffness, q)], &mut kq);
        self.lowrank.add_outer_mul(q, &mut scratch, &mut kq);
        0.5 * (dot(v, &mv) + dot(q, &kq))
    }
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The state of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// s.
    pub t: f64,
    /// m (or rad for rotational DOFs), displacement from the static state.
    pub q: Vec<f64>,
    /// Velocity.
    pub v: Vec<f64>,
    /// Acceleration (kept by the implicit schemes).
    pub a: Vec<f64>,
}

impl State {
    /// At rest on the static state at time 0.
    pub fn at_rest(n: usize) -> Self {
        Self {
            t: 0.0,
            q: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
        }
    }

    /// Whether every entry is finite.
    pub fn is_finite(&self) -> bool {
        // A non-short-circuit `&` over the whole state vectorises.
        self.q
            .iter()
            .chain(&self.v)
            .fold(true, |finite, x| finite & x.is_finite())
    }
}
