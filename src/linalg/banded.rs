//! Cholesky factorisation of a symmetric positive definite band matrix.
//!
//! The node-major DOF numbering keeps the matrices of a chain of two-node
//! elements within a narrow band (3 for two DOFs per node), where a band
//! solve costs a few flops per DOF; general sparse factorisations spend more
//! on bookkeeping than on arithmetic at that width.
//!
//! Storage: row i holds L[i][i − b ..= i] in `l[i * (b + 1) ..]`, the diagonal
//! last; entries before column 0 are zero.

use faer::sparse::SymbolicSparseColMat;

/// L Lᵀ of a band matrix of half-bandwidth `band`.
#[derive(Debug, Clone)]
pub struct BandCholesky {
    n: usize,
    band: usize,
    l: Vec<f64>,
    /// 1 / L[i][i]: the solves multiply, keeping a division off the chain
    /// of dependent rows.
    inverse_diagonal: Vec<f64>,
}

/// Half-bandwidth max |i − j| of a CSC pattern.
pub fn bandwidth(pattern: &SymbolicSparseColMat<usize>) -> usize {
    let col_ptr = pattern.col_ptr();
    let rows = pattern.row_idx();
    (0..pattern.ncols())
        .flat_map(|j| {
            rows[col_ptr[j]..col_ptr[j + 1]]
                .iter()
                .map(move |&i| i.abs_diff(j))
        })
        .max()
        .unwrap_or(0)
}

impl BandCholesky {
    /// Factorises the symmetric matrix of `pattern` (both triangles stored)
    /// with `values`; `None` if it is not positive definite.
    pub fn new(pattern: &SymbolicSparseColMat<usize>, values: &[f64]) -> Option<Self> {
        let n = pattern.ncols();
        let band = bandwidth(pattern);
        let mut factor = Self {
            n,
            band,
            l: vec![0.0; n * (band + 1)],
            inverse_diagonal: vec![0.0; n],
        };
        factor.refactor(pattern, values).then_some(factor)
    }

    /// Factorises new `values` of the pattern it was made for, in place (a
    /// Newton loop refactorises without allocating); false if the matrix is
    /// not positive definite.
    pub fn refactor(&mut self, pattern: &SymbolicSparseColMat<usize>, values: &[f64]) -> bool {
        let (n, band) = (self.n, self.band);
        debug_assert_eq!(pattern.ncols(), n);
        let w = band + 1;
        let l = &mut self.l;
        l.fill(0.0);
        let col_ptr = pattern.col_ptr();
        let rows = pattern.row_idx();
        // Lower triangle of A into the band rows: A[i][j], j ≤ i.
        for j in 0..n {
            for p in col_ptr[j]..col_ptr[j + 1] {
                let i = rows[p];
                if i >= j {
                    l[i * w + band - (i - j)] = values[p];
                }
            }
        }
        for i in 0..n {
            let first = i.saturating_sub(band);
            for j in first..=i {
                // L[i][j] = (A[i][j] − Σ_k L[i][k] L[j][k]) / L[j][j], k in [max(first, j − band), j)
                let mut sum = l[i * w + band - (i - j)];
                let k0 = first.max(j.saturating_sub(band));
                for k in k0..j {
                    sum -= l[i * w + band - (i - k)] * l[j * w + band - (j - k)];
                }
                if j == i {
                    if sum <= 0.0 || !sum.is_finite() {
                        return false;
                    }
                    l[i * w + band] = sum.sqrt();
                } else {
                    l[i * w + band - (i - j)] = sum / l[j * w + band];
                }
            }
        }
        for i in 0..n {
            self.inverse_diagonal[i] = 1.0 / l[i * w + band];
        }
        true
    }

    /// Overwrites `x` with A⁻¹ x.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (n, b, w) = (self.n, self.band, self.band + 1);
        debug_assert_eq!(x.len(), n);
        for i in 0..n {
            let row = &self.l[i * w..(i + 1) * w];
            let first = i.saturating_sub(b);
            let mut s = x[i];
            for k in first..i {
                s -= row[b - (i - k)] * x[k];
            }
            x[i] = s * self.inverse_diagonal[i];
        }
        for i in (0..n).rev() {
            let s = x[i] * self.inverse_diagonal[i];
            x[i] = s;
            let first = i.saturating_sub(b);
            let row = &self.l[i * w..(i + 1) * w];
            for k in first..i {
                x[k] -= row[b - (i - k)] * s;
            }
        }
    }
}
