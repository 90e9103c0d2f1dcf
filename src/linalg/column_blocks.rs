//! An n × r matrix whose column j is zero outside one contiguous row range,
//! stored as that range and its values: the spans' stretching factor U,
//! whose column j lives on the DOFs of span j (contiguous in node-major
//! numbering). Memory and every product cost O(Σ range lengths), O(n) for a
//! chain of spans, where a dense U costs O(n · r).

use faer::{Mat, MatRef};
use std::ops::Range;

/// Column j holds `values[ptr[j]..ptr[j + 1]]` in rows `start[j]..`.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnBlocks {
    nrows: usize,
    start: Vec<usize>,
    ptr: Vec<usize>,
    values: Vec<f64>,
}

impl ColumnBlocks {
    /// Zeros with column j supported on `supports[j]`.
    ///
    /// # Panics
    /// If a range ends beyond `nrows`.
    pub fn zeros(nrows: usize, supports: &[Range<usize>]) -> Self {
        let mut ptr = vec![0];
        for s in supports {
            assert!(
                s.start <= s.end && s.end <= nrows,
                "support {s:?} of {nrows} rows"
            );
            ptr.push(ptr.last().copied().unwrap_or(0) + s.len());
        }
        Self {
            nrows,
            start: supports.iter().map(|s| s.start).collect(),
            values: vec![0.0; ptr[supports.len()]],
            ptr,
        }
    }

    /// The columns of a dense matrix, each kept from its first to its last
    /// non-zero row.
    pub fn from_dense(u: faer::MatRef<'_, f64>) -> Self {
        let supports: Vec<Range<usize>> = (0..u.ncols())
            .map(|j| {
                let col = u.col(j);
                let nonzero = |i: &usize| col[*i] != 0.0;
                match (0..u.nrows()).find(nonzero) {
                    Some(first) => {
                        first..(0..u.nrows()).rev().find(nonzero).map_or(first, |l| l + 1)
                    }
                    None => 0..0,
                }
            })
            .collect();
        let mut blocks = Self::zeros(u.nrows(), &supports);
        for (j, s) in supports.iter().enumerate() {
            for (v, i) in blocks.col_mut(j).iter_mut().zip(s.clone()) {
                *v = u[(i, j)];
            }
        }
        blocks
    }

    /// n, the number of rows.
    pub fn nrows(&self) -> usize {
        self.nrows
    }

    /// r, the number of columns.
    pub fn ncols(&self) -> usize {
        self.start.len()
    }

    /// Rows where column j may be non-zero.
    pub fn support(&self, j: usize) -> Range<usize> {
        self.start[j]..self.start[j] + (self.ptr[j + 1] - self.ptr[j])
    }

    /// Values of column j on its support.
    pub fn col(&self, j: usize) -> &[f64] {
        &self.values[self.ptr[j]..self.ptr[j + 1]]
    }

    /// Mutable values of column j on its support.
    pub fn col_mut(&mut self, j: usize) -> &mut [f64] {
        &mut self.values[self.ptr[j]..self.ptr[j + 1]]
    }

    /// Sets every stored value to zero (the supports stay).
    pub fn fill_zero(&mut self) {
        self.values.fill(0.0);
    }

    /// Multiplies every value by `factor`.
    pub fn scale(&mut self, factor: f64) {
        self.values.iter_mut().for_each(|v| *v *= factor);
    }

    /// Column j dotted with the n-vector x.
    #[inline(always)]
    pub fn col_dot(&self, j: usize, x: &[f64]) -> f64 {
        debug_assert_eq!(x.len(), self.nrows);
        let col = self.col(j);
        let x = &x[self.start[j]..self.start[j] + col.len()];
        super::row_block::dot4(col, x)
    }

    /// out = Uᵀ x (length r).
    ///
    /// # Panics
    /// If the lengths do not match.
    #[inline(always)]
    pub fn tr_mul(&self, x: &[f64], out: &mut [f64]) {
        assert!(x.len() == self.nrows && out.len() == self.ncols());
        for (j, o) in out.iter_mut().enumerate() {
            *o = self.col_dot(j, x);
        }
    }

    /// Uᵀ B (r × k) for a dense n × k block B.
    ///
    /// # Panics
    /// If B does not have n rows.
    pub fn tr_mul_dense(&self, b: MatRef<'_, f64>) -> Mat<f64> {
        assert_eq!(b.nrows(), self.nrows);
        Mat::from_fn(self.ncols(), b.ncols(), |j, c| {
            self.support(j)
                .zip(self.col(j))
                .map(|(i, u)| u * b[(i, c)])
                .sum()
        })
    }

    /// y += U s (s of length r).
    ///
    /// # Panics
    /// If the lengths do not match.
    #[inline(always)]
    pub fn add_mul(&self, s: &[f64], y: &mut [f64]) {
        assert!(y.len() == self.nrows && s.len() == self.ncols());
        for (j, s) in s.iter().enumerate() {
            let y = &mut y[self.start[j]..];
            for (y, u) in y.iter_mut().zip(self.col(j)) {
                *y += u * s;
            }
        }
    }

    /// y += U (Uᵀ x); `scratch` has length r.
    #[inline(always)]
    pub fn add_outer_mul(&self, x: &[f64], scratch: &mut [f64], y: &mut [f64]) {
        self.tr_mul(x, scratch);
        self.add_mul(scratch, y);
    }

    /// y −= U (Uᵀ x); `scratch` has length r.
    #[inline(always)]
    pub fn sub_outer_mul(&self, x: &[f64], scratch: &mut [f64], y: &mut [f64]) {
        self.tr_mul(x, scratch);
        scratch.iter_mut().for_each(|s| *s = -*s);
        self.add_mul(scratch, y);
    }

    /// The dense n × r matrix, for small models (tests, dense checks).
    pub fn to_dense(&self) -> Mat<f64> {
        let mut u = Mat::zeros(self.nrows, self.ncols());
        for j in 0..self.ncols() {
            for (i, v) in self.support(j).zip(self.col(j)) {
                u[(i, j)] = *v;
            }
        }
        u
    }
}

impl std::ops::Index<(usize, usize)> for ColumnBlocks {
    type Output = f64;

    /// U[i, j], zero outside column j's support.
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        assert!(i < self.nrows, "row {i} of {}", self.nrows);
        let s = self.support(j);
        if s.contains(&i) {
            &self.col(j)[i - s.start]
        } else {
            &0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ColumnBlocks;
    use faer::Mat;

    fn example() -> (ColumnBlocks, Mat<f64>) {
        let dense = Mat::from_fn(9, 3, |i, j| match j {
            0 if i < 4 => 1.0 + i as f64,
            1 if (3..7).contains(&i) => -0.5 * i as f64,
            2 if i == 8 => 2.0,
            _ => 0.0,
        });
        (ColumnBlocks::from_dense(dense.as_ref()), dense)
    }

    #[test]
    fn from_dense_keeps_first_to_last_non_zero_and_round_trips() {
        let (u, dense) = example();
        assert_eq!(
            (0..3).map(|j| u.support(j)).collect::<Vec<_>>(),
            [0..4, 3..7, 8..9]
        );
        assert_eq!(u.to_dense(), dense);
        assert_eq!(u[(5, 1)], -2.5);
        assert_eq!(u[(5, 0)], 0.0);
        let empty = ColumnBlocks::from_dense(Mat::<f64>::zeros(4, 1).as_ref());
        assert_eq!(empty.support(0), 0..0);
    }

    #[test]
    fn products_match_the_dense_matrix() {
        let (u, dense) = example();
        let x: Vec<f64> = (0..9).map(|i| (i as f64 * 0.7).cos()).collect();
        let xm = Mat::from_fn(9, 1, |i, _| x[i]);
        let expected = &dense * (dense.transpose() * &xm) + &xm;
        let (mut y, mut scratch) = (x.clone(), vec![0.0; 3]);
        u.add_outer_mul(&x, &mut scratch, &mut y);
        for (i, y) in y.iter().enumerate() {
            assert!((y - expected[(i, 0)]).abs() < 1e-14, "row {i}");
        }
        let utx = dense.transpose() * &xm;
        assert!((u.tr_mul_dense(xm.as_ref()) - &utx).norm_max() < 1e-14);
        for (j, s) in scratch.iter().enumerate() {
            assert!((s - utx[(j, 0)]).abs() < 1e-14);
            assert!((u.col_dot(j, &x) - s).abs() == 0.0);
        }
    }
}
