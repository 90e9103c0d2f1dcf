//! A dense n × r block W stored by rows (r small, n long), for the
//! symmetric low-rank term W Wᵀ of the modal damping: Wᵀx and W s each read
//! W once, row by row, so that the r entries of a row sit side by side and
//! the long vector is read or written once. Costs 2 · n · r flops each.
//! Rows are padded with zeros to a multiple of 4 entries; up to 32 of them
//! the products run in kernels of that fixed width, whose r accumulators
//! (or the r entries of s) stay in registers: the loop of a run-time width
//! stored and reloaded them for every row, 4× slower at 100 spans.

use faer::MatRef;

/// n × r, row i in `values[i·r .. (i + 1)·r]`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RowBlock {
    nrows: usize,
    ncols: usize,
    /// Entries per stored row: `ncols` rounded up to a multiple of 4.
    stride: usize,
    values: Vec<f64>,
}

/// Widest row with a fixed-width kernel.
const FIXED_WIDTH: usize = 32;

impl RowBlock {
    /// The block of a dense matrix.
    pub fn from_mat(w: MatRef<'_, f64>) -> Self {
        let (nrows, ncols) = w.shape();
        let stride = ncols.div_ceil(4) * 4;
        let mut values = Vec::with_capacity(nrows * stride);
        for i in 0..nrows {
            values.extend((0..stride).map(|j| if j < ncols { w[(i, j)] } else { 0.0 }));
        }
        Self {
            nrows,
            ncols,
            stride,
            values,
        }
    }

    /// An n × 0 block (no term).
    pub fn empty(nrows: usize) -> Self {
        Self {
            nrows,
            ncols: 0,
            stride: 0,
            values: Vec::new(),
        }
    }

    /// factor · W.
    pub fn scaled(&self, factor: f64) -> Self {
        Self {
            values: self.values.iter().map(|v| factor * v).collect(),
            nrows: self.nrows,
            ncols: self.ncols,
            stride: self.stride,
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
        assert!(j < self.ncols);
        self.values[i * self.stride + j]
    }

    /// out = Wᵀ x (length r).
    ///
    /// # Panics
    /// If the lengths do not match.
    #[inline(always)]
    pub fn tr_mul(&self, x: &[f64], out: &mut [f64]) {
        assert!(x.len() == self.nrows && out.len() == self.ncols);
        macro_rules! fixed {
            ($($p:literal)*) => {
                match self.stride {
                    0 => return,
                    $($p => return tr_mul_fixed::<$p>(&self.values, x, out),)*
                    _ => {}
                }
            };
        }
        fixed!(4 8 12 16 20 24 28 32);
        debug_assert!(self.stride > FIXED_WIDTH);
        out.fill(0.0);
        for (row, &xi) in self.values.chunks_exact(self.stride).zip(x) {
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
        macro_rules! fixed {
            ($($p:literal)*) => {
                match self.stride {
                    0 => return,
                    $($p => return add_mul_fixed::<$p>(&self.values, factor, s, y),)*
                    _ => {}
                }
            };
        }
        fixed!(4 8 12 16 20 24 28 32);
        for (row, yi) in self.values.chunks_exact(self.stride).zip(y.iter_mut()) {
            *yi += factor * dot4(&row[..self.ncols], s);
        }
    }
}

/// out = Wᵀ x for rows of exactly `P` entries (padding included).
#[inline(always)]
fn tr_mul_fixed<const P: usize>(values: &[f64], x: &[f64], out: &mut [f64]) {
    let mut acc = [0.0f64; P];
    for (row, &xi) in values.chunks_exact(P).zip(x) {
        let row: &[f64; P] = row.try_into().expect("rows of P entries");
        for k in 0..P {
            acc[k] += row[k] * xi;
        }
    }
    let r = out.len();
    out.copy_from_slice(&acc[..r]);
}

/// y += factor · W s for rows of exactly `P` entries (padding included).
#[inline(always)]
fn add_mul_fixed<const P: usize>(values: &[f64], factor: f64, s: &[f64], y: &mut [f64]) {
    let mut z = [0.0f64; P];
    for (z, s) in z.iter_mut().zip(s) {
        *z = factor * s;
    }
    for (row, yi) in values.chunks_exact(P).zip(y.iter_mut()) {
        let row: &[f64; P] = row.try_into().expect("rows of P entries");
        let mut sums = [0.0f64; 4];
        for k in 0..P {
            sums[k % 4] += row[k] * z[k];
        }
        *yi += (sums[0] + sums[1]) + (sums[2] + sums[3]);
    }
}

/// a · b in four partial sums, so that the reduction vectorises.
#[inline(always)]
pub(crate) fn dot4(a: &[f64], b: &[f64]) -> f64 {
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
        // A fixed-width kernel (6 padded to 8) and the general loop (37).
        for r in [6, 37] {
            products_match(r);
        }
    }

    fn products_match(r: usize) {
        let w = Mat::from_fn(11, r, |i, j| ((i * 7 + j * 3) % 5) as f64 - 1.5);
        let block = RowBlock::from_mat(w.as_ref());
        let x: Vec<f64> = (0..11).map(|i| (i as f64 * 0.3).sin()).collect();
        let mut s = vec![0.0; r];
        block.tr_mul(&x, &mut s);
        let xm = Mat::from_fn(11, 1, |i, _| x[i]);
        let expected = w.transpose() * &xm;
        for j in 0..r {
            assert!((s[j] - expected[(j, 0)]).abs() < 1e-12);
        }
        let mut y = x.clone();
        block.add_mul(-2.0, &s, &mut y);
        let ww = &w * (w.transpose() * &xm);
        for i in 0..11 {
            assert!((y[i] - (x[i] - 2.0 * ww[(i, 0)])).abs() < 1e-12);
        }
    }
}
