//! Linear algebra shared by the modal solver and the integrators: products
//! with matrices that share one CSC pattern, the span factor U stored by
//! column blocks, and the SPD solve with the low-rank update U Uᵀ through
//! the bordered matrix [[A, U], [Uᵀ, −I]]; the dense rank-r block of the
//! modal damping ([`RowBlock`]) and the solve with it ([`LowRankSolver`]).

pub mod banded;
pub mod block_tridiagonal;
pub mod bordered;
pub mod column_blocks;
pub mod layout;
pub mod packed;
pub mod profile;
pub mod row_block;
pub mod simd_state;
pub mod spd;
pub mod tall;
pub mod woodbury;

pub use bordered::{symbolic_analyses, BorderedSymbolic};
pub use column_blocks::ColumnBlocks;
pub use layout::Layout;
pub use packed::PackedProduct;
pub use row_block::RowBlock;
pub use simd_state::{clear_upper_state, wide};
pub use spd::SpdSolver;
pub use woodbury::LowRankSolver;

use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};

/// y = Σ_k A_k x_k for symmetric matrices that share one CSC pattern, in one
/// gathering pass (column j of a symmetric matrix is its row j, so every
/// `y[j]` is a dot product: no scatter, and K terms fused by the compiler).
///
/// # Panics
/// If the sizes differ.
pub fn shared_pattern_mul<const K: usize>(
    pattern: &SymbolicSparseColMat<usize>,
    terms: &[(&[f64], &[f64]); K],
    y: &mut [f64],
) {
    gather_mul(pattern.col_ptr(), pattern.row_idx(), terms, y);
}

/// y = A x for a symmetric `a` stored whole (both triangles), as
/// [`shared_pattern_mul`]: about a third of the instructions of a general
/// sparse-dense product, which scatters column by column.
///
/// # Panics
/// If the sizes differ or `a` has uncompressed columns.
pub fn symmetric_mul(a: SparseColMatRef<'_, usize, f64>, x: &[f64], y: &mut [f64]) {
    let pattern = a.symbolic();
    assert!(pattern.col_nnz().is_none(), "compressed columns expected");
    gather_mul(pattern.col_ptr(), pattern.row_idx(), &[(a.val(), x)], y);
}

/// xᵀ A x for a symmetric `a` stored whole, without a product vector.
///
/// # Panics
/// As [`symmetric_mul`].
pub fn symmetric_quadratic(a: SparseColMatRef<'_, usize, f64>, x: &[f64]) -> f64 {
    let pattern = a.symbolic();
    assert!(pattern.col_nnz().is_none() && x.len() == a.ncols());
    let (col_ptr, rows, values) = (pattern.col_ptr(), pattern.row_idx(), a.val());
    (0..a.ncols())
        .map(|j| {
            let column: f64 = (col_ptr[j]..col_ptr[j + 1])
                .map(|p| values[p] * x[rows[p]])
                .sum();
            x[j] * column
        })
        .sum()
}

/// The gathering product of [`shared_pattern_mul`] on a pattern's arrays.
fn gather_mul<const K: usize>(
    col_ptr: &[usize],
    rows: &[usize],
    terms: &[(&[f64], &[f64]); K],
    y: &mut [f64],
) {
    let n = col_ptr.len() - 1;
    assert_eq!(y.len(), n);
    for (values, x) in terms {
        assert!(values.len() == rows.len() && x.len() == n);
    }
    for (j, yj) in y.iter_mut().enumerate() {
        let mut sum = 0.0;
        for p in col_ptr[j]..col_ptr[j + 1] {
            let r = rows[p];
            for (values, x) in terms {
                sum += values[p] * x[r];
            }
        }
        *yj = sum;
    }
}
