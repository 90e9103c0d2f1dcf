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

use faer::sparse::SymbolicSparseColMat;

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
    let n = pattern.ncols();
    let col_ptr = pattern.col_ptr();
    let rows = pattern.row_idx();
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
