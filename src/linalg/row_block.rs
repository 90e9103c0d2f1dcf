//! A dense n × r block W stored by rows (r small, n long), for the
//! symmetric low-rank term W Wᵀ of the modal damping: Wᵀx and W s each read
//! W once, row by row, so that the r entries of a row sit side by side and
//! the long vector is read or written once. Costs 2 · n · r flops each.

use faer::MatRef;

/// n × r, row i in `values[i·r .. (i + 1)·r]`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RowBlock {
    nrows: usize,
    ncols: usize,
    values: Vec<f64>,
}

impl RowBlock {
    /// The block of a dense matrix.
    pub fn from_mat(w: MatRef<'_, f64>) -> Self {
        let (nrows, ncols) = w.shape();
        let mut values = Vec::with_capacity(nrows * ncols);
        for i in 0..nrows {
            values.extend((0..ncols).map(|j| w[(i, j)]));
        }
        Self {
            nrows,
            ncols,
            values,
        }
    }

    /// An n × 0 block (no term).
    pub fn empty(nrows: usize) -> Self {
        Self {
            nrows,
            ncols: 0,
            values: Vec::new(),
        }
    }

    /// factor · W.
    pub fn scaled(&self, factor: f64) -> Self {
        Self {
            values: self.values.iter().map(|v| factor * v).collect(),
            nrows: self.nrows,
            ncols: self.ncols,
        }
    }

    /// n.
    pub fn nrows(&self) -> usize {
        self.nrows
    }

    /// r.
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// W[i, j].
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.values[i * self.ncols + j]
    }

    /// out = Wᵀ x (length r).
    ///
    /// # Panics
    /// If the lengths do not match.
    #[inline(always)]
    pub fn tr_mul(&self, x: &[f64], out: &mut [f64]) {
        assert!(x.len() == self.nrows && out.len() == self.ncols);
        out.fill(0.0);
        if self.ncols == 0 {
            return;
        }
        for (row, &xi) in self.values.chunks_exact(self.ncols).zip(x) {
            for (o, w) in out.iter_mut().zip(row) {
                *o += w * xi;
            }
        }
    }

    /// y += factor · W s (s of length r).
    ///
    /// # Panics
    /// If the lengths do not match.
    #[inline(always)]
    pub fn add_mul(&self, factor: f64, s: &[f64], y: &mut [f64]) {
        assert!(y.len() == self.nrows && s.len() == self.ncols);
        if self.ncols == 0 {
            return;
        }
        for (row, yi) in self.values.chunks_exact(self.ncols).zip(y.iter_mut()) {
            *yi += factor * dot4(row, s);
        }
    }
}

/// a · b in four partial sums, so that the reduction vectorises.
#[inline(always)]
fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let (a4, b4) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = a4
        .remainder()
        .iter()
        .zip(b4.remainder())
        .map(|(x, y)| x * y)
        .sum();
    let mut sums = [0.0; 4];
    for (x, y) in a4.zip(b4) {
        for c in 0..4 {
            sums[c] += x[c] * y[c];
        }
    }
    (sums[0] + sums[1]) + (sums[2] + sums[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::RowBlock;
    use faer::Mat;

    #[test]
    fn products_match_the_dense_matrix() {
        let w = Mat::from_fn(11, 6, |i, j| ((i * 7 + j * 3) % 5) as f64 - 1.5);
        let block = RowBlock::from_mat(w.as_ref());
        let x: Vec<f64> = (0..11).map(|i| (i as f64 * 0.3).sin()).collect();
        let mut s = vec![0.0; 6];
        block.tr_mul(&x, &mut s);
        let xm = Mat::from_fn(11, 1, |i, _| x[i]);
        let expected = w.transpose() * &xm;
        for j in 0..6 {
            assert!((s[j] - expected[(j, 0)]).abs() < 1e-13);
        }
        let mut y = x.clone();
        block.add_mul(-2.0, &s, &mut y);
        let ww = &w * (w.transpose() * &xm);
        for i in 0..11 {
            assert!((y[i] - (x[i] - 2.0 * ww[(i, 0)])).abs() < 1e-12);
        }
    }
}
