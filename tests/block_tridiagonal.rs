//! The block LDLᵀ of a chain's 3 × 3 block-tridiagonal tangent
//! (`gallop::linalg::block_tridiagonal`, issue 22 § Speed) against the band
//! Cholesky of the linear path (`gallop::linalg::banded`) and against the
//! matrix itself: its solution x gives A x = b to round-off.

use faer::sparse::SymbolicSparseColMat;
use gallop::linalg::banded::BandCholesky;
use gallop::linalg::block_tridiagonal::BlockTridiagonalLdl;

/// The pattern (both triangles, 3 × 3 blocks, block tridiagonal) of
/// `blocks` block rows, and values of a diagonally dominant symmetric
/// matrix on it with irregular entries.
fn matrix(blocks: usize) -> (SymbolicSparseColMat<usize>, Vec<f64>) {
    let n = 3 * blocks;
    let (mut col_ptr, mut rows, mut values) = (vec![0], Vec::new(), Vec::new());
    let entry = |i: usize, j: usize| {
        let (a, b) = (i.min(j) as f64, i.max(j) as f64);
        let off = ((a * 1.7 + b * 0.3).sin() + 0.1 * (a - b)).abs() * 0.4;
        if i == j {
            10.0 + (a * 0.9).cos()
        } else {
            off
        }
    };
    for j in 0..n {
        let b = j / 3;
        for i in 3 * b.saturating_sub(1)..3 * (b + 2).min(blocks) {
            rows.push(i);
            values.push(entry(i, j));
        }
        col_ptr.push(rows.len());
    }
    (
        SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows),
        values,
    )
}

/// The block factor solves as the band Cholesky of the same matrix, to
/// round-off, and its solution x gives A x = b.
#[test]
fn solves_as_the_band_cholesky() {
    for blocks in [1, 2, 7] {
        let (pattern, values) = matrix(blocks);
        let band = BandCholesky::new(&pattern, &values).expect("positive definite");
        let block = BlockTridiagonalLdl::new(&pattern, &values).expect("positive definite");
        let rhs: Vec<f64> = (0..3 * blocks).map(|i| (i as f64 * 0.37).cos()).collect();
        let (mut x, mut y) = (rhs.clone(), rhs.clone());
        band.solve_in_place(&mut x);
        block.solve_in_place(&mut y);
        for (a, b) in x.iter().zip(&y) {
            assert!((a - b).abs() <= 1e-13 * a.abs().max(1.0), "{a} vs {b}");
        }
        // A y = rhs.
        let (col_ptr, rows) = (pattern.col_ptr(), pattern.row_idx());
        let mut product = vec![0.0; rhs.len()];
        for j in 0..rhs.len() {
            for p in col_ptr[j]..col_ptr[j + 1] {
                product[rows[p]] += values[p] * y[j];
            }
        }
        for (p, r) in product.iter().zip(&rhs) {
            assert!((p - r).abs() <= 1e-13, "{p} vs {r}");
        }
    }
}

/// A matrix that is not positive definite is refused.
#[test]
fn refuses_an_indefinite_matrix() {
    let (pattern, mut values) = matrix(4);
    let mut factor = BlockTridiagonalLdl::new(&pattern, &values).expect("definite");
    values.iter_mut().for_each(|v| *v = -*v);
    assert!(!factor.refactor(&values));
    assert!(BlockTridiagonalLdl::new(&pattern, &values).is_none());
}
