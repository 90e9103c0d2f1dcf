//! Block shift-invert Lanczos in the M-inner product, with full
//! reorthogonalisation.
//!
//! The operator Op = (K − σM)⁻¹ M is self-adjoint in ⟨x, y⟩ = xᵀ M y; its
//! largest eigenvalues θ = 1/(λ − σ) belong to the eigenvalues λ = ω² of
//! K φ = λ M φ nearest above σ. A block Krylov space of b columns holds up to
//! b independent vectors of every eigenspace, so eigenvalues repeated up to b
//! times (identical spans) are all found; every new block is
//! M-orthogonalised twice against the whole basis (classical block
//! Gram–Schmidt), then column by column within itself, a column that
//! vanishes being replaced by a fresh pseudo-random one. The projected matrix
//! T = Qᵀ M Op Q is kept explicitly; Ritz pairs of T give the modes and the
//! last block row of T bounds their residuals ‖Op y − θ y‖_M.

use super::operator::ShiftInvert;
use crate::error::SolveError;
use crate::linalg::{symmetric_mul, tall};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::linalg::matmul::matmul;
use faer::reborrow::*;
use faer::sparse::SparseColMatRef;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use std::ops::Range;

/// Tuning of the block Lanczos iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LanczosOptions {
    /// Columns per block: the largest multiplicity resolved.
    pub block: usize,
    /// Largest basis (columns) before giving up.
    pub max_basis: usize,
    /// Relative residual ‖Op y − θ y‖_M / θ at which a Ritz pair is accepted.
    pub tolerance: f64,
}

/// Statistics of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LanczosInfo {
    /// Block steps taken (solves with `block` right-hand sides each).
    pub steps: usize,
    /// Final basis size.
    pub basis: usize,
    /// Columns per block of the run that was accepted.
    pub block: usize,
}

/// Pseudo-random numbers in [−1, 1) for start and replacement vectors
/// (xorshift64*: deterministic runs, no dependency).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        bits as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The basis and its workspace, all sized at start.
struct Basis<'a> {
    mass: SparseColMatRef<'a, usize, f64>,
    q: Mat<f64>,
    mq: Mat<f64>,
    coeff: Mat<f64>,
    random: Random,
}

impl<'a> Basis<'a> {
    /// An empty basis of `mass`'s size for blocks of `block` columns, with
    /// room for `cap` columns, which
    /// are written (and their memory touched) only as the basis grows: a
    /// run that converges early never pays for the rest.
    ///
    /// # Errors
    /// As [`reserve_or_refuse`].
    fn new(
        mass: SparseColMatRef<'a, usize, f64>,
        block: usize,
        cap: usize,
    ) -> Result<Self, SolveError> {
        let n = mass.nrows();
        Ok(Self {
            mass,
            q: reserve_or_refuse(n, cap)?,
            mq: reserve_or_refuse(n, cap)?,
            coeff: Mat::zeros(cap, block),
            random: Random(0x9e37_79b9_7f4a_7c15),
        })
    }

    /// Grows Q and M Q to at least `len` columns (within their capacity).
    fn grow(&mut self, len: usize) {
        grow_columns(&mut self.q, len);
        grow_columns(&mut self.mq, len);
    }

    /// M-orthogonalises the columns of `w` against basis columns `range`
    /// (one pass of classical Gram–Schmidt).
    fn orthogonalise(&mut self, w: MatMut<'_, f64>, range: Range<usize>) {
        self.project(w.rb(), range.clone());
        self.subtract(w, range);
    }

    /// coeff[0..len, 0..k] = (M Q[:, range])ᵀ w.
    fn project(&mut self, w: MatRef<'_, f64>, range: Range<usize>) {
        let k = w.ncols();
        tall::transpose_mul(
            self.mq.as_ref().subcols(range.start, range.len()),
            w,
            self.coeff.as_mut().submatrix_mut(0, 0, range.len(), k),
        );
    }

    /// w −= Q[:, range] coeff[0..len, 0..k].
    fn subtract(&mut self, w: MatMut<'_, f64>, range: Range<usize>) {
        let k = w.ncols();
        tall::sub_mul(
            w,
            self.q.as_ref().subcols(range.start, range.len()),
            self.coeff.as_ref().submatrix(0, 0, range.len(), k),
        );
    }

    /// M-norm of column `c` of `w`, leaving M w in `mw[:, c]`.
    fn norm(&self, w: MatRef<'_, f64>, mut mw: MatMut<'_, f64>, c: usize) -> f64 {
        let (w, mw) = (column(w, c), column_mut(mw.rb_mut(), c));
        symmetric_mul(self.mass, w, mw);
        tall::dot(w, mw).max(0.0).sqrt()
    }

    /// Appends the columns of `w` (already M-orthogonal to columns `0..end`)
    /// as basis columns `end..end + k`, M-orthonormalised one by one against
    /// each other (twice). A column whose (Euclidean) norm collapses below
    /// 1e-10 of its original is replaced by a random one, orthogonalised
    /// against the whole basis.
    fn append(&mut self, mut w: MatMut<'_, f64>, mut mw: MatMut<'_, f64>, end: usize) {
        let k = w.ncols();
        self.grow(end + k);
        for c in 0..k {
            let mut reference = tall::dot(column(w.rb(), c), column(w.rb(), c)).sqrt();
            let mut from = end;
            for attempt in 0.. {
                for _ in 0..2 {
                    self.orthogonalise(w.rb_mut().subcols_mut(c, 1), from..end + c);
                }
                let length = tall::dot(column(w.rb(), c), column(w.rb(), c)).sqrt();
                let norm = if length > 1e-10 * reference {
                    self.norm(w.rb(), mw.rb_mut(), c)
                } else {
                    0.0
                };
                if norm > 0.0 {
                    let q = self.q.as_mut().col_mut(end + c);
                    for (dst, src) in q.iter_mut().zip(w.rb().col(c).iter()) {
                        *dst = src / norm;
                    }
                    let mq = self.mq.as_mut().col_mut(end + c);
                    for (dst, src) in mq.iter_mut().zip(mw.rb().col(c).iter()) {
                        *dst = src / norm;
                    }
                    break;
                }
                assert!(attempt < 10, "random vectors keep falling into the basis");
                for x in w.rb_mut().col_mut(c).iter_mut() {
                    *x = self.random.next();
                }
                reference = tall::dot(column(w.rb(), c), column(w.rb(), c)).sqrt();
                from = 0;
            }
        }
    }
}

/// Column `c` of `m` as a slice.
fn column<'m>(m: MatRef<'m, f64>, c: usize) -> &'m [f64] {
    m.col(c)
        .try_as_col_major()
        .expect("faer stores matrix columns contiguously")
        .as_slice()
}

/// Column `c` of `m` as a mutable slice.
fn column_mut<'m>(m: MatMut<'m, f64>, c: usize) -> &'m mut [f64] {
    m.col_mut(c)
        .try_as_col_major_mut()
        .expect("faer stores matrix columns contiguously")
        .as_slice_mut()
}

/// An n × 0 matrix with room for n × cap, or an error saying how much
/// memory the basis needs when it cannot be had (faer's `Mat::zeros` would
/// abort). Its columns are laid out as `Mat::zeros(n, cap)` lays them out.
fn reserve_or_refuse(n: usize, cap: usize) -> Result<Mat<f64>, SolveError> {
    let mut m = Mat::new();
    m.try_reserve(n, cap)
        .map_err(|_| SolveError::BasisTooLarge {
            vectors: cap,
            dofs: n,
        })?;
    m.resize_with(n, 0, |_, _| 0.0);
    Ok(m)
}

/// Appends zero columns to `m` up to `len` (within its capacity): memory is
/// written, and its pages touched, only as far as it is used.
fn grow_columns(m: &mut Mat<f64>, len: usize) {
    if m.ncols() < len {
        m.resize_with(m.nrows(), len, |_, _| 0.0);
    }
}

/// The projected matrix T = Qᵀ M Op Q (kept explicitly, cap rows, its
/// columns added as the basis grows) and the workspace of its Ritz pairs
/// (columns added as the checks need them).
struct Projected {
    t: Mat<f64>,
    sym: Mat<f64>,
    vectors: Mat<f64>,
    values: faer::diag::Diag<f64>,
    evd_buffer: MemBuffer,
}

impl Projected {
    /// # Errors
    /// As [`reserve_or_refuse`].
    fn new(cap: usize) -> Result<Self, SolveError> {
        Ok(Self {
            t: reserve_or_refuse(cap, cap)?,
            sym: reserve_or_refuse(cap, cap)?,
            vectors: reserve_or_refuse(cap, cap)?,
            values: faer::diag::Diag::zeros(cap),
            evd_buffer: MemBuffer::new(evd::self_adjoint_evd_scratch::<f64>(
                cap,
                ComputeEigenvectors::Yes,
                Par::Seq,
                Default::default(),
            )),
        })
    }

    /// The Ritz pairs of the symmetrised T[0..end, 0..end], eigenvalues
    /// ascending in `values`, eigenvectors in `vectors`.
    fn ritz(&mut self, end: usize) -> Result<(), SolveError> {
        grow_columns(&mut self.sym, end);
        grow_columns(&mut self.vectors, end);
        let t = &self.t;
        let mut s = self.sym.as_mut().submatrix_mut(0, 0, end, end);
        for i in 0..end {
            for j in 0..end {
                s[(i, j)] = 0.5 * (t[(i, j)] + t[(j, i)]);
            }
        }
        evd::self_adjoint_evd(
            s.rb(),
            (self.values.as_mut().column_vector_mut())
                .subrows_mut(0, end)
                .as_diagonal_mut(),
            Some(self.vectors.as_mut().submatrix_mut(0, 0, end, end)),
            Par::Seq,
            MemStack::new(&mut self.evd_buffer),
            Default::default(),
        )
        .map_err(|cause| SolveError::Eigensolver {
            problem: "projected eigenproblem",
            cause,
        })
    }

    /// The largest relative residual ‖Op y − θ y‖_M / θ of the wanted
    /// (last `count`) Ritz pairs, from the last block row of T (block
    /// `start..end`).
    fn worst_residual(&self, start: usize, end: usize, count: usize) -> f64 {
        let b = end - start;
        let beta = self.t.as_ref().submatrix(end, start, b, b);
        let mut worst: f64 = 0.0;
        for i in (end - count.min(end)..end).rev() {
            let tail = self.vectors.as_ref().submatrix(start, i, b, 1);
            let mut norm_sq = 0.0;
            for row in 0..b {
                let v: f64 = (0..b).map(|c| beta[(row, c)] * tail[(c, 0)]).sum();
                norm_sq += v * v;
            }
            worst = f64::max(worst, norm_sq.sqrt() / self.values[i].abs());
        }
        worst
    }

    /// The `count` largest Ritz values (descending) and their vectors in
    /// the basis `q` (n × end).
    fn ritz_pairs(&self, q: MatRef<'_, f64>, count: usize) -> (Vec<f64>, Mat<f64>) {
        let end = q.ncols();
        let k = count.min(end);
        let theta: Vec<f64> = (end - k..end).rev().map(|i| self.values[i]).collect();
        let mut y = Mat::<f64>::zeros(end, k);
        for (c, i) in (end - k..end).rev().enumerate() {
            y.col_mut(c)
                .copy_from(self.vectors.as_ref().col(i).subrows(0, end));
        }
        let mut phi = Mat::<f64>::zeros(q.nrows(), k);
        matmul(phi.as_mut(), Accum::Replace, q, y.as_ref(), 1.0, Par::Seq);
        (theta, phi)
    }
}

/// The block workspace of a Lanczos step: W, Op Q_j and M W.
struct Block {
    w: Mat<f64>,
    w0: Mat<f64>,
    mw: Mat<f64>,
}

/// One block step: W = Op Q_j (block `start..end`), its coefficients
/// against the basis into T's block column, W M-orthogonalised twice and
/// appended as the next block, and T's next block row (M Q_{j+1})ᵀ Op Q_j.
fn expand(
    op: &mut ShiftInvert,
    basis: &mut Basis<'_>,
    block: &mut Block,
    t: &mut Mat<f64>,
    start: usize,
    end: usize,
) {
    let Block { w, w0, mw } = block;
    let b = end - start;
    grow_columns(t, end);
    w.copy_from(basis.mq.as_ref().subcols(start, b));
    op.solve_in_place(w.as_mut());
    w0.copy_from(&*w);
    basis.project(w.as_ref(), 0..end);
    t.as_mut()
        .submatrix_mut(0, start, end, b)
        .copy_from(basis.coeff.as_ref().submatrix(0, 0, end, b));
    basis.subtract(w.as_mut(), 0..end);
    basis.orthogonalise(w.as_mut(), 0..end);
    basis.append(w.as_mut(), mw.as_mut(), end);
    tall::transpose_mul(
        basis.mq.as_ref().subcols(end, b),
        w0.as_ref(),
        t.as_mut().submatrix_mut(end, start, b, b),
    );
}

/// The `count` largest eigenvalues θ of Op = (K − σM)⁻¹ M, descending, with
/// M-orthonormal eigenvectors (n × count).
///
/// # Errors
/// [`SolveError::NoConvergence`] if the basis reaches `max_basis` first.
///
/// # Panics
/// If `count` or the block size is zero, or the basis cannot hold two blocks.
pub fn largest(
    op: &mut ShiftInvert,
    mass: SparseColMatRef<'_, usize, f64>,
    count: usize,
    options: &LanczosOptions,
) -> Result<(Vec<f64>, Mat<f64>, LanczosInfo), SolveError> {
    let n = mass.nrows();
    let b = options.block;
    assert!(count > 0 && b > 0);
    // Room for the blocks of the basis plus one more for the residual.
    let max_blocks = options.max_basis.min(n) / b;
    assert!(
        max_blocks >= 2,
        "basis of {} columns too small for blocks of {b}",
        options.max_basis.min(n)
    );
    let cap = (max_blocks + 1) * b;
    let mut basis = Basis::new(mass, b, cap)?;
    let mut projected = Projected::new(cap)?;
    let mut block = Block {
        w: Mat::zeros(n, b),
        w0: Mat::zeros(n, b),
        mw: Mat::zeros(n, b),
    };
    for x in block.w.as_mut().col_iter_mut().flat_map(|c| c.iter_mut()) {
        *x = basis.random.next();
    }
    basis.append(block.w.as_mut(), block.mw.as_mut(), 0);
    let mut worst = f64::INFINITY;
    let mut checked = 0;
    for step in 0..max_blocks {
        let (start, end) = (step * b, (step + 1) * b);
        expand(op, &mut basis, &mut block, &mut projected.t, start, end);
        // Ritz checks cost O(end³): only once the basis has grown by a
        // tenth since the last one (and on the last step).
        let last = step + 1 == max_blocks;
        if !last && (end < count + b || 10 * end < 11 * checked) {
            continue;
        }
        checked = end;
        projected.ritz(end)?;
        worst = projected.worst_residual(start, end, count);
        if end >= count && worst <= options.tolerance {
            let (theta, phi) = projected.ritz_pairs(basis.q.as_ref().subcols(0, end), count);
            let info = LanczosInfo {
                steps: step + 1,
                basis: end,
                block: b,
            };
            return Ok((theta, phi, info));
        }
    }
    Err(SolveError::NoConvergence {
        what: format!(
            "block Lanczos for {count} modes (basis {} columns)",
            max_blocks * b
        ),
        iterations: max_blocks,
        residual: worst,
    })
}
