//! x ↦ (A + U Uᵀ)⁻¹ x for a sparse SPD A and a span factor U (n × r).
//!
//! Without U, a narrow band (node-major chains: half-bandwidth 3) is
//! factorised by the band Cholesky of [`super::banded`], a few flops per DOF
//! to solve; wider patterns by faer's sparse Cholesky, whose symbolic part
//! depends only on the pattern. With U, the bordered matrix
//! [[A, U], [Uᵀ, −I]] is factorised instead ([`super::bordered`]): O(n)
//! memory and work per solve for any r, where Sherman–Morrison–Woodbury
//! needs the dense n × r A⁻¹U. [`SpdSolver::refactor`] redoes the numeric
//! part alone; A + U Uᵀ is never formed.

use super::banded::{bandwidth, BandCholesky};
use super::bordered::{Bordered, BorderedSymbolic};
use super::ColumnBlocks;
use crate::error::SolveError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::reborrow::*;
use faer::sparse::linalg::cholesky::{self, LltRef, SymbolicCholesky, SymmetricOrdering};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};
use std::sync::Arc;

/// Half-bandwidth up to which the band factorisation is used.
const BAND_LIMIT: usize = 32;

/// The factorisation of A, or of the bordered matrix when U has columns.
enum Factor {
    /// A with U zero made of uncoupled 1 × 1 and 2 × 2 diagonal blocks (a
    /// lumped mass matrix: a suspension clamp's two DOFs couple through the
    /// conductor's anisotropic inertia there), inverted block by block.
    Blocks(Blocks),
    Band(BandCholesky),
    Sparse {
        symbolic: Box<SymbolicCholesky<usize>>,
        factor: Vec<f64>,
        buffer: MemBuffer,
    },
    Bordered(Box<Bordered>),
}

/// (A + U Uᵀ)⁻¹ applied to blocks of up to `max_cols` columns, allocation-free.
pub struct SpdSolver {
    symbolic: Arc<BorderedSymbolic>,
    factor: Factor,
    max_cols: usize,
}

impl SpdSolver {
    /// Factorises A (`values` in the CSC order of the pattern of
    /// `symbolic`, both triangles stored) with the span factor `u` (n × r, r
    /// may be 0; its supports those of `symbolic`), for right-hand sides of
    /// up to `max_cols` columns. The bordered path reuses `symbolic`'s
    /// ordering and profile: only the numeric factorisation is done here.
    ///
    /// # Errors
    /// [`SolveError::NotPositiveDefinite`] naming `what` if A (r = 0) or A + U Uᵀ
    /// (r > 0) is not positive definite.
    ///
    /// # Panics
    /// If `u` does not have A's number of rows or `symbolic`'s supports.
    pub fn new(
        symbolic: &Arc<BorderedSymbolic>,
        values: &[f64],
        u: &ColumnBlocks,
        max_cols: usize,
        what: &str,
    ) -> Result<Self, SolveError> {
        let pattern = symbolic.pattern();
        assert_eq!(u.nrows(), pattern.ncols());
        let u_is_zero = (0..u.ncols()).all(|j| u.col(j).iter().all(|&x| x == 0.0));
        let blocks = u_is_zero.then(|| Blocks::of(pattern, values)).flatten();
        let factor = if let Some(blocks) = blocks {
            Factor::Blocks(blocks)
        } else if u.ncols() > 0 {
            Factor::Bordered(Box::new(Bordered::new(symbolic.clone(), u)))
        } else if bandwidth(pattern) <= BAND_LIMIT {
            Factor::Band(BandCholesky::new(pattern, values).ok_or_else(|| not_spd(what))?)
        } else {
            let symbolic = cholesky::factorize_symbolic_cholesky(
                pattern.rb(),
                Side::Lower,
                SymmetricOrdering::Amd,
                Default::default(),
            )
            .map_err(|cause| SolveError::SparseAnalysis {
                matrix: what.to_owned(),
                cause,
            })?;
            let par = Par::Seq;
            let buffer = MemBuffer::new(
                symbolic
                    .factorize_numeric_llt_scratch::<f64>(par, Default::default())
                    .or(symbolic.solve_in_place_scratch::<f64>(max_cols, par)),
            );
            Factor::Sparse {
                factor: vec![0.0; symbolic.len_val()],
                symbolic: Box::new(symbolic),
                buffer,
            }
        };
        let mut solver = Self {
            symbolic: symbolic.clone(),
            factor,
            max_cols,
        };
        solver.refactor(values, what)?;
        Ok(solver)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.symbolic.pattern().ncols()
    }

    /// Whether the system is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Redoes the numeric factorisation for new values of A on the same
    /// pattern, U unchanged.
    ///
    /// # Errors
    /// [`SolveError::NotPositiveDefinite`] if A (r = 0) or A + U Uᵀ is not
    /// positive definite, or `PatternChanged`, for a factorisation chosen block
    /// diagonal at [`Self::new`], if the new values couple rows outside its blocks (the
    /// factor is then left as it was).
    ///
    /// # Panics
    /// If `values` does not match the pattern.
    pub fn refactor(&mut self, values: &[f64], what: &str) -> Result<(), SolveError> {
        assert_eq!(values.len(), self.symbolic.pattern().row_idx().len());
        match &mut self.factor {
            Factor::Blocks(blocks) => {
                let fresh = Blocks::of(self.symbolic.pattern(), values)
                    .filter(|b| b.partner == blocks.partner)
                    .ok_or_else(|| SolveError::PatternChanged {
                        matrix: what.to_owned(),
                    })?;
                if !fresh.is_positive_definite() {
                    return Err(not_spd(what));
                }
                *blocks = fresh;
            }
            Factor::Band(band) => {
                *band = BandCholesky::new(self.symbolic.pattern(), values)
                    .ok_or_else(|| not_spd(what))?;
            }
            Factor::Sparse {
                symbolic,
                factor,
                buffer,
            } => {
                let a = SparseColMatRef::new(self.symbolic.pattern().rb(), values);
                symbolic
                    .factorize_numeric_llt(
                        factor,
                        a,
                        Side::Lower,
                        Default::default(),
                        Par::Seq,
                        MemStack::new(buffer),
                        Default::default(),
                    )
                    .map_err(|_| not_spd(what))?;
            }
            // In(B) = In(A + U Uᵀ) + (0, r, 0): r negative pivots exactly
            // when A + U Uᵀ is positive definite.
            Factor::Bordered(bordered) => {
                if bordered.factorize(values) != Some(bordered.rank()) {
                    return Err(not_spd(what));
                }
            }
        }
        Ok(())
    }

    /// Overwrites `x` (n × k, k ≤ `max_cols`) with (A + U Uᵀ)⁻¹ x.
    ///
    /// # Panics
    /// If `x` has the wrong number of rows or too many columns.
    pub fn solve_in_place(&mut self, mut x: MatMut<'_, f64>) {
        assert!(x.ncols() <= self.max_cols && x.nrows() == self.len());
        super::clear_upper_state();
        let mut each_column = |solve: &mut dyn FnMut(&mut [f64])| {
            for j in 0..x.ncols() {
                let col = x
                    .rb_mut()
                    .col_mut(j)
                    .try_as_col_major_mut()
                    .expect("contiguous column");
                solve(col.as_slice_mut());
            }
        };
        match &mut self.factor {
            Factor::Blocks(blocks) => each_column(&mut |x| {
                super::wide(
                    #[inline(always)]
                    || blocks.solve_in_place(x),
                )
            }),
            Factor::Band(band) => each_column(&mut |x| band.solve_in_place(x)),
            Factor::Bordered(bordered) => each_column(&mut |x| bordered.solve_in_place(x)),
            Factor::Sparse {
                symbolic,
                factor,
                buffer,
            } => LltRef::new(symbolic, factor).solve_in_place_with_conj(
                Conj::No,
                x,
                Par::Seq,
                MemStack::new(buffer),
            ),
        }
    }

    /// Overwrites the vector `x` with (A + U Uᵀ)⁻¹ x.
    pub fn solve_vec(&mut self, x: &mut [f64]) {
        let n = x.len();
        self.solve_in_place(MatMut::from_column_major_slice_mut(x, n, 1));
    }
}

/// A symmetric matrix whose rows couple with at most one other row, and
/// that one back: 1 × 1 and 2 × 2 diagonal blocks, with their inverses.
#[derive(Debug, Clone)]
struct Blocks {
    /// Row i's partner, i itself for a 1 × 1 block.
    partner: Vec<usize>,
    /// Per row, the diagonal entry of its block's inverse.
    own: Vec<f64>,
    /// The 2 × 2 blocks (i < j) with the off-diagonal entry of their inverse.
    pairs: Vec<(usize, usize, f64)>,
    /// The runs of consecutive 1 × 1 rows: the solve scales them in
    /// loops that vectorise (a lumped mass has few 2 × 2 blocks, at the
    /// suspension clamps).
    singles: Vec<std::ops::Range<usize>>,
    /// Per row, its block's determinant (the entry of a 1 × 1 block).
    determinant: Vec<f64>,
}

impl Blocks {
    /// The blocks of A (`values` in the CSC order of `pattern`, both
    /// triangles), if its exact nonzeros form them.
    fn of(pattern: &SymbolicSparseColMat<usize>, values: &[f64]) -> Option<Self> {
        let (col_ptr, rows) = (pattern.col_ptr(), pattern.row_idx());
        let n = pattern.ncols();
        let mut partner: Vec<usize> = (0..n).collect();
        let (mut diagonal, mut coupling) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            for p in col_ptr[j]..col_ptr[j + 1] {
                let (i, v) = (rows[p], values[p]);
                if i == j {
                    diagonal[j] = v;
                } else if v != 0.0 {
                    if partner[j] != j {
                        return None;
                    }
                    (partner[j], coupling[j]) = (i, v);
                }
            }
        }
        let mutual = |i: usize| partner[partner[i]] == i && coupling[partner[i]] == coupling[i];
        if !(0..n).all(mutual) {
            return None;
        }
        let (mut own, mut determinant) = (vec![0.0; n], vec![0.0; n]);
        let (mut pairs, mut singles) = (Vec::new(), Vec::<std::ops::Range<usize>>::new());
        for i in 0..n {
            let j = partner[i];
            if i == j {
                determinant[i] = diagonal[i];
                own[i] = 1.0 / diagonal[i];
                match singles.last_mut() {
                    Some(run) if run.end == i => run.end = i + 1,
                    _ => singles.push(i..i + 1),
                }
                continue;
            }
            let d = diagonal[i] * diagonal[j] - coupling[i] * coupling[i];
            determinant[i] = d;
            own[i] = diagonal[j] / d;
            if i < j {
                pairs.push((i, j, -coupling[i] / d));
            }
        }
        Some(Self {
            partner,
            own,
            pairs,
            singles,
            determinant,
        })
    }

    /// Whether every block is positive definite (Sylvester): its diagonal
    /// entries and its determinant positive and finite.
    fn is_positive_definite(&self) -> bool {
        let positive = |x: f64| x > 0.0 && x.is_finite();
        (0..self.partner.len()).all(|i| positive(self.determinant[i]) && positive(self.own[i]))
    }

    #[inline(always)]
    fn solve_in_place(&self, x: &mut [f64]) {
        assert_eq!(x.len(), self.own.len());
        for &(i, j, other) in &self.pairs {
            let (xi, xj) = (x[i], x[j]);
            x[i] = self.own[i] * xi + other * xj;
            x[j] = self.own[j] * xj + other * xi;
        }
        for run in &self.singles {
            let own = &self.own[run.clone()];
            x[run.clone()]
                .iter_mut()
                .zip(own)
                .for_each(|(x, a)| *x *= a);
        }
    }
}

fn not_spd(what: &str) -> SolveError {
    SolveError::NotPositiveDefinite {
        matrix: what.to_owned(),
    }
}

impl std::fmt::Debug for SpdSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (kind, rank) = match &self.factor {
            Factor::Blocks(_) => ("block-diagonal", 0),
            Factor::Band(_) => ("band", 0),
            Factor::Sparse { .. } => ("sparse", 0),
            Factor::Bordered(b) => ("bordered", b.rank()),
        };
        f.debug_struct("SpdSolver")
            .field("dofs", &self.len())
            .field("rank", &rank)
            .field("factor", &kind)
            .field("max_cols", &self.max_cols)
            .finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests {
    use super::SpdSolver;
    use crate::linalg::{BorderedSymbolic, ColumnBlocks, Layout};
    use faer::sparse::SymbolicSparseColMat;
    use faer::Mat;

    /// An SPD matrix of half-bandwidth `band` (diagonally dominant), its CSC
    /// pattern and values, and the same as a dense matrix.
    fn banded(
        n: usize,
        band: usize,
    ) -> (
        SymbolicSparseColMat<usize>,
        Vec<f64>,
        nalgebra::DMatrix<f64>,
    ) {
        let mut dense = nalgebra::DMatrix::zeros(n, n);
        for i in 0..n {
            for j in i.saturating_sub(band)..=i {
                let v = if i == j {
                    4.0 * band as f64 + 1.0
                } else {
                    ((i * 7 + j * 3) % 5) as f64 * 0.2 - 0.4
                };
                dense[(i, j)] = v;
                dense[(j, i)] = v;
            }
        }
        let (mut col_ptr, mut rows, mut values) = (vec![0], Vec::new(), Vec::new());
        for j in 0..n {
            for i in j.saturating_sub(band)..(j + band + 1).min(n) {
                rows.push(i);
                values.push(dense[(i, j)]);
            }
            col_ptr.push(rows.len());
        }
        (
            SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows),
            values,
            dense,
        )
    }

    #[test]
    fn band_sparse_and_bordered_paths_solve_with_the_low_rank_update() {
        // Without U, half-bandwidth 3 takes the band factorisation, 40 the
        // sparse one; with U both take the bordered one.
        for (band, rank) in [(3, 0), (40, 0), (3, 2), (40, 2)] {
            let n = 120;
            let (pattern, values, dense) = banded(n, band);
            let u = Mat::from_fn(n, rank, |i, k| if (i / 30) % 2 == k { 0.5 } else { 0.0 });
            let blocks = ColumnBlocks::from_dense(u.as_ref());
            let symbolic = BorderedSymbolic::for_blocks(&pattern, &blocks, Layout::unstructured(n));
            let mut solver = SpdSolver::new(&symbolic, &values, &blocks, 2, "test").unwrap();
            let full = &dense
                + nalgebra::DMatrix::from_fn(n, n, |i, j| {
                    (0..rank).map(|k| u[(i, k)] * u[(j, k)]).sum::<f64>()
                });
            let b = Mat::from_fn(n, 2, |i, j| (i as f64 * 0.37 + j as f64).sin());
            let mut x = b.clone();
            solver.solve_in_place(x.as_mut());
            for j in 0..2 {
                let expected = full
                    .clone()
                    .lu()
                    .solve(&nalgebra::DVector::from_fn(n, |i, _| b[(i, j)]))
                    .unwrap();
                let err = (0..n)
                    .map(|i| (x[(i, j)] - expected[i]).abs())
                    .fold(0.0, f64::max);
                assert!(err < 1e-12, "band {band}, rank {rank}: error {err}");
            }
        }
    }

    #[test]
    fn refuses_an_update_that_is_not_positive_definite() {
        let n = 40;
        let (pattern, values, _) = banded(n, 3);
        // A − 100 I is indefinite, and a rank-one update cannot mend it.
        let shifted: Vec<f64> = values
            .iter()
            .zip(pattern.row_idx())
            .enumerate()
            .map(|(p, (v, &i))| {
                let j = pattern.col_ptr().partition_point(|&c| c <= p) - 1;
                v - if i == j { 100.0 } else { 0.0 }
            })
            .collect();
        let u = ColumnBlocks::from_dense(Mat::from_fn(n, 1, |_, _| 1.0).as_ref());
        let symbolic = BorderedSymbolic::for_blocks(&pattern, &u, Layout::unstructured(n));
        assert!(SpdSolver::new(&symbolic, &shifted, &u, 1, "test").is_err());
        assert!(SpdSolver::new(&symbolic, &values, &u, 1, "test").is_ok());
    }
}
