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

/// xᵀ A_k x for K symmetric matrices stored whole on one pattern (its
/// `col_ptr` and `rows`), in one pass: each column's sum in stored order,
/// then over the columns (the order `Iterator::sum` would give), the K sums
/// side by side.
///
/// # Panics
/// If the sizes differ.
pub fn shared_pattern_quadratics<const K: usize>(
    col_ptr: &[usize],
    rows: &[usize],
    values: [&[f64]; K],
    x: &[f64],
) -> [f64; K] {
    let n = col_ptr.len() - 1;
    assert!(x.len() == n && values.iter().all(|v| v.len() == rows.len()));
    // −0.0 is the start of `Iterator::sum` for floats: the same bits.
    let mut total = [-0.0; K];
    for (j, xj) in x.iter().enumerate() {
        let mut column = [-0.0; K];
        for p in col_ptr[j]..col_ptr[j + 1] {
            let xr = x[rows[p]];
            for k in 0..K {
                column[k] += values[k][p] * xr;
            }
        }
        for k in 0..K {
            total[k] += xj * column[k];
        }
    }
    total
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
