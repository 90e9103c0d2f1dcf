//! Linear algebra shared by the modal solver and the integrators: products
//! with matrices that share one CSC pattern, the span factor U stored by
//! column blocks, and the SPD solve with the low-rank update U Uᵀ through
//! the bordered matrix [[A, U], [Uᵀ, −I]]; the dense rank-r block of the
//! modal damping ([`RowBlock`]) and the solve with it ([`LowRankSolver`]).

pub mod banded;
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
    assert_eq!(y.len(), pattern.ncols());
    gather_mul(pattern.col_ptr(), pattern.row_idx(), terms, 0, y);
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
    assert_eq!(y.len(), a.ncols());
    symmetric_mul_rows(pattern.col_ptr(), pattern.row_idx(), a.val(), x, 0, y);
}

/// Entries below which [`symmetric_mul`] stays on one thread (about 30 µs).
const PARALLEL_ENTRIES: usize = 1 << 15;

/// Rows `first..first + y.len()` of [`symmetric_mul`], halved between
/// rayon's threads while they hold many entries: each row's sum is the same
/// whoever computes it, so the split changes no bit.
fn symmetric_mul_rows(
    col_ptr: &[usize],
    rows: &[usize],
    values: &[f64],
    x: &[f64],
    first: usize,
    y: &mut [f64],
) {
    let len = y.len();
    if len >= 2 && col_ptr[first + len] - col_ptr[first] >= PARALLEL_ENTRIES {
        let (y0, y1) = y.split_at_mut(len / 2);
        rayon::join(
            || symmetric_mul_rows(col_ptr, rows, values, x, first, y0),
            || symmetric_mul_rows(col_ptr, rows, values, x, first + len / 2, y1),
        );
    } else {
        gather_mul(col_ptr, rows, &[(values, x)], first, y);
    }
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

/// The gathering product of [`shared_pattern_mul`] on a pattern's arrays,
/// for its rows (columns) `first..first + y.len()`.
fn gather_mul<const K: usize>(
    col_ptr: &[usize],
    rows: &[usize],
    terms: &[(&[f64], &[f64]); K],
    first: usize,
    y: &mut [f64],
) {
    let n = col_ptr.len() - 1;
    assert!(first + y.len() <= n);
    for (values, x) in terms {
        assert!(values.len() == rows.len() && x.len() == n);
    }
    for (j, yj) in (first..).zip(y.iter_mut()) {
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
