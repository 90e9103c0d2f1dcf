//! The block LDLᵀ factorisation of a symmetric positive definite
//! block-tridiagonal matrix of 3 × 3 blocks: the tangent of a chain of
//! two-node bars with three translations per node
//! (`crate::nonlinear::chain`).
//!
//! Block Gaussian elimination down the chain (the block Thomas algorithm):
//! the pivots S_0 = A_00, S_b = A_bb − W_b A_{b−1,b}, with the multipliers
//! W_b = A_{b,b−1} S_{b−1}⁻¹. A is positive definite exactly when every
//! S_b is, which the Cholesky factor of each S_b checks as it inverts it.
//! The solve is then z_b = x_b − W_b z_{b−1} down the chain and
//! x_b = S_b⁻¹ z_b − W_{b+1}ᵀ x_{b+1} back up: each block waits on its
//! neighbour through one 3 × 3 product only (S_b⁻¹ z_b does not wait), where
//! a Cholesky factor's triangular solves wait through three dependent
//! divisions a block and a band solve's general loops through more.
//! Each 3 × 3 step is written out, and the factor reads the matrix from its
//! CSC values without copying them into a band.

use faer::sparse::SymbolicSparseColMat;

type Block = [[f64; 3]; 3];

/// LDLᵀ (D block diagonal) of a block-tridiagonal matrix of 3 × 3 blocks.
#[derive(Debug, Clone)]
pub struct BlockTridiagonalLdl {
    /// Per column j, the offset of entry (i, j) in the CSC values less i:
    /// each column's rows are one contiguous range.
    offset: Vec<usize>,
    /// S_b⁻¹, per block.
    pivot_inverse: Vec<Block>,
    /// W_b, per block and one past the last; W_0 and W_blocks are 0 (the
    /// ends of the chain), so the solve's sweeps need no end cases.
    multiplier: Vec<Block>,
}

impl BlockTridiagonalLdl {
    /// Factorises the symmetric matrix of `pattern` (both triangles stored)
    /// with `values`; `None` if it is not positive definite.
    ///
    /// # Panics
    /// If `pattern` is not block tridiagonal in 3 × 3 blocks with every
    /// column's rows the contiguous range of its three blocks (the chain's
    /// pattern, built so).
    pub fn new(pattern: &SymbolicSparseColMat<usize>, values: &[f64]) -> Option<Self> {
        let n = pattern.ncols();
        assert_eq!(n % 3, 0, "3 × 3 blocks");
        let blocks = n / 3;
        let (col_ptr, rows) = (pattern.col_ptr(), pattern.row_idx());
        let offset = (0..n)
            .map(|j| {
                let b = j / 3;
                let (first, last) = (3 * b.saturating_sub(1), 3 * (b + 2).min(blocks));
                let column = &rows[col_ptr[j]..col_ptr[j + 1]];
                assert!(
                    column.iter().copied().eq(first..last),
                    "column {j} is not the rows of its three blocks"
                );
                col_ptr[j] - first
            })
            .collect();
        let mut factor = Self {
            offset,
            pivot_inverse: vec![[[0.0; 3]; 3]; blocks],
            multiplier: vec![[[0.0; 3]; 3]; blocks + 1],
        };
        factor.refactor(values).then_some(factor)
    }

    /// Block (row block a, column block b) of the matrix of `values`.
    fn block(&self, values: &[f64], a: usize, b: usize) -> Block {
        let column = |c: usize| &values[self.offset[3 * b + c] + 3 * a..][..3];
        let (c0, c1, c2) = (column(0), column(1), column(2));
        std::array::from_fn(|r| [c0[r], c1[r], c2[r]])
    }

    /// Factorises new `values` of the pattern it was made for, in place;
    /// false if the matrix is not positive definite.
    pub fn refactor(&mut self, values: &[f64]) -> bool {
        let blocks = self.pivot_inverse.len();
        let mut pivot = if blocks > 0 {
            self.block(values, 0, 0)
        } else {
            return true;
        };
        for b in 0..blocks {
            let Some(inverse) = inverse_spd(&pivot) else {
                return false;
            };
            self.pivot_inverse[b] = inverse;
            if b + 1 < blocks {
                // W_{b+1} = A_{b+1,b} S_b⁻¹; S_{b+1} = A_{b+1,b+1} − W_{b+1} A_{b+1,b}ᵀ.
                let below = self.block(values, b + 1, b);
                let w = product(&below, &inverse);
                let mut next = self.block(values, b + 1, b + 1);
                for (r, row) in next.iter_mut().enumerate() {
                    for (c, x) in row.iter_mut().enumerate() {
                        *x -= w[r][0] * below[c][0] + w[r][1] * below[c][1] + w[r][2] * below[c][2];
                    }
                }
                self.multiplier[b + 1] = w;
                pivot = next;
            }
        }
        true
    }

    /// Overwrites `x` with A⁻¹ x.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        debug_assert_eq!(x.len(), 3 * self.pivot_inverse.len());
        // z_b = x_b − W_b z_{b−1} (W_0 = 0).
        let mut previous = [0.0; 3];
        for (chunk, w) in x.chunks_exact_mut(3).zip(&self.multiplier) {
            let z: [f64; 3] = std::array::from_fn(|r| chunk[r] - apply_row(&w[r], &previous));
            chunk.copy_from_slice(&z);
            previous = z;
        }
        // x_b = S_b⁻¹ z_b − W_{b+1}ᵀ x_{b+1} (W_blocks = 0).
        let mut next = [0.0; 3];
        let below = self.multiplier.iter().skip(1);
        for ((chunk, s), w) in (x.chunks_exact_mut(3).zip(&self.pivot_inverse).zip(below)).rev() {
            let z = [chunk[0], chunk[1], chunk[2]];
            let solved: [f64; 3] = std::array::from_fn(|r| {
                apply_row(&s[r], &z) - (w[0][r] * next[0] + w[1][r] * next[1] + w[2][r] * next[2])
            });
            chunk.copy_from_slice(&solved);
            next = solved;
        }
    }
}

/// Row `row` of a block times `x`.
fn apply_row(row: &[f64; 3], x: &[f64; 3]) -> f64 {
    row[0] * x[0] + row[1] * x[1] + row[2] * x[2]
}

/// a b.
fn product(a: &Block, b: &Block) -> Block {
    std::array::from_fn(|r| {
        std::array::from_fn(|c| a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c])
    })
}

/// The inverse of the symmetric 3 × 3 `s` through its Cholesky factor L
/// (s⁻¹ = L⁻ᵀ L⁻¹); `None` unless `s` is positive definite.
fn inverse_spd(s: &Block) -> Option<Block> {
    let pivot = |p: f64| (p > 0.0 && p.is_finite()).then(|| 1.0 / p.sqrt());
    let i0 = pivot(s[0][0])?;
    let (l10, l20) = (s[1][0] * i0, s[2][0] * i0);
    let i1 = pivot(s[1][1] - l10 * l10)?;
    let l21 = (s[2][1] - l20 * l10) * i1;
    let i2 = pivot(s[2][2] - l20 * l20 - l21 * l21)?;
    // M = L⁻¹, lower triangular.
    let m10 = -l10 * i0 * i1;
    let m21 = -l21 * i1 * i2;
    let m20 = -(l20 * i0 + l21 * m10) * i2;
    let m = [[i0, 0.0, 0.0], [m10, i1, 0.0], [m20, m21, i2]];
    // (Mᵀ M)[r][c] = Σ_k M[k][r] M[k][c], k ≥ max(r, c).
    Some(std::array::from_fn(|r| {
        std::array::from_fn(|c| (r.max(c)..3).map(|k| m[k][r] * m[k][c]).sum())
    }))
}
