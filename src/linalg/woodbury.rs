//! x ↦ (A + W Wᵀ)⁻¹ x for an SPD A with its own solver (banded, bordered
//! with the span factor) and a dense n × r block W of small rank r, the
//! modal damping term of Newmark's effective matrix. Sherman–Morrison–
//! Woodbury: with Y = A⁻¹W (r solves, once) and S = I + WᵀY (r × r, SPD),
//!
//! (A + W Wᵀ)⁻¹ b = x − Y S⁻¹ Wᵀ x,  x = A⁻¹ b:
//!
//! one solve with A and 4 · n · r flops more per solve, nothing allocated.

use super::row_block::RowBlock;
use super::SpdSolver;
use crate::error::SolveError;
use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, Side};

/// (A + W Wᵀ)⁻¹ with A's factorisation and the precomputed Y and S⁻¹.
#[derive(Debug)]
pub struct LowRankSolver {
    solver: SpdSolver,
    w: RowBlock,
    y: RowBlock,
    /// r × r, S⁻¹ by rows.
    capacitance: Vec<f64>,
    z: Vec<f64>,
    s: Vec<f64>,
}

impl LowRankSolver {
    /// Prepares the solve with `solver` (of A) and `w` (n × r, r may be 0).
    ///
    /// # Errors
    /// [`SolveError::CapacitanceNotPositiveDefinite`] if S is not positive definite (a
    /// non-finite W).
    ///
    /// # Panics
    /// If `w` does not have A's number of rows.
    pub fn new(mut solver: SpdSolver, w: RowBlock) -> Result<Self, SolveError> {
        let (n, r) = (w.nrows(), w.ncols());
        assert_eq!(n, solver.len());
        let mut y = Mat::<f64>::zeros(n, r);
        for j in 0..r {
            let mut col: Vec<f64> = (0..n).map(|i| w.get(i, j)).collect();
            solver.solve_vec(&mut col);
            for (i, v) in col.into_iter().enumerate() {
                y[(i, j)] = v;
            }
        }
        let s = Mat::<f64>::from_fn(r, r, |a, b| {
            let wy: f64 = (0..n).map(|i| w.get(i, a) * y[(i, b)]).sum();
            wy + if a == b { 1.0 } else { 0.0 }
        });
        // Symmetrised against the round-off of the two products.
        let s = Mat::<f64>::from_fn(r, r, |a, b| 0.5 * (s[(a, b)] + s[(b, a)]));
        let inverse = s
            .llt(Side::Lower)
            .map_err(|_| SolveError::CapacitanceNotPositiveDefinite)?
            .inverse();
        let mut capacitance = Vec::with_capacity(r * r);
        for a in 0..r {
            capacitance.extend((0..r).map(|b| inverse[(a, b)]));
        }
        Ok(Self {
            solver,
            y: RowBlock::from_mat(y.as_ref()),
            w,
            capacitance,
            z: vec![0.0; r],
            s: vec![0.0; r],
        })
    }

    /// Overwrites `x` with (A + W Wᵀ)⁻¹ x. Allocates nothing.
    #[inline(always)]
    pub fn solve_vec(&mut self, x: &mut [f64]) {
        self.solver.solve_vec(x);
        let r = self.z.len();
        if r == 0 {
            return;
        }
        self.w.tr_mul(x, &mut self.z);
        for (s, row) in self.s.iter_mut().zip(self.capacitance.chunks_exact(r)) {
            *s = row.iter().zip(&self.z).map(|(a, b)| a * b).sum();
        }
        self.y.add_mul(-1.0, &self.s, x);
    }
}

#[cfg(test)]
mod tests {
    use super::LowRankSolver;
    use crate::linalg::row_block::RowBlock;
    use crate::linalg::{BorderedSymbolic, ColumnBlocks, Layout, SpdSolver};
    use faer::sparse::SymbolicSparseColMat;
    use faer::Mat;

    #[test]
    fn solves_with_the_dense_low_rank_update() {
        // A tridiagonal SPD A of 40 rows and a dense rank-3 W.
        let n: usize = 40;
        let (mut col_ptr, mut rows, mut values) = (vec![0], Vec::new(), Vec::new());
        for j in 0..n {
            for i in j.saturating_sub(1)..(j + 2).min(n) {
                rows.push(i);
                values.push(if i == j { 3.0 } else { -1.0 });
            }
            col_ptr.push(rows.len());
        }
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows);
        let symbolic = BorderedSymbolic::new(&pattern, &[], Layout::unstructured(n));
        let a = SpdSolver::new(&symbolic, &values, &ColumnBlocks::zeros(n, &[]), 1, "A").unwrap();
        let w = Mat::from_fn(n, 3, |i, j| ((i + 2 * j) as f64 * 0.4).cos());
        let mut solver = LowRankSolver::new(a, RowBlock::from_mat(w.as_ref())).unwrap();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.9).sin()).collect();
        let mut x = b.clone();
        solver.solve_vec(&mut x);
        // Residual (A + W Wᵀ) x − b.
        let xm = Mat::from_fn(n, 1, |i, _| x[i]);
        let wwx = &w * (w.transpose() * &xm);
        for i in 0..n {
            let ax = 3.0 * x[i]
                - if i > 0 { x[i - 1] } else { 0.0 }
                - if i + 1 < n { x[i + 1] } else { 0.0 };
            assert!((ax + wwx[(i, 0)] - b[i]).abs() < 1e-12, "row {i}");
        }
    }
}
