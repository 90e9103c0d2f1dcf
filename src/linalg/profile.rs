//! LDLᵀ without pivoting of a symmetric matrix stored by its lower profile
//! (envelope): row i keeps columns `first[i] ..= i`. Fill stays inside the
//! profile, so the structure is fixed before the numbers; rows are stored
//! contiguously, so the factorisation and the solves are dot products and
//! axpys on slices. Row i costs O(Σ_j overlap(row i, row j)): a long row
//! over short ones (a span's border over its chain) stays linear.
//!
//! No pivoting: the caller's matrix must be strongly factorisable (SPD, or
//! quasi-definite in any order, Vanderbei 1995); an indefinite matrix that
//! happens to factorise gives its inertia (Sylvester).

/// The profile factors L (unit lower) and D, in place of the matrix.
#[derive(Debug, Clone)]
pub struct ProfileLdlt {
    first: Vec<usize>,
    /// Row i in `values[offset[i]..offset[i + 1]]`, its diagonal last.
    offset: Vec<usize>,
    values: Vec<f64>,
    /// 1 / D[i] after [`Self::factorize`]: the solve multiplies.
    inverse_pivots: Vec<f64>,
    /// Per row, the part of L the solves use, after [`Self::factorize`].
    solve_rows: Vec<SolveRow>,
    /// The rows in order as runs, after [`Self::factorize`].
    runs: Vec<Run>,
    /// The one entry l_i of every chain row, in row order.
    chain: Vec<f64>,
    /// l_i l_(i−2) per chain row (0 for a run's first two rows): two steps
    /// of a chain at once.
    chain_products: Vec<f64>,
}

/// The rows of an interleaved pair of chains (two DOF families of a span's
/// interior) each have one entry, at column i − 2: a linear recurrence
/// x_i −= l_i x_(i−2) the solve runs with both chains' last values in
/// registers, without reading a row record. Four rows at a time, the third
/// and fourth from the values before the first two,
/// x_(i+2) −= l_(i+2) x_i − l_(i+2) l_i x_(i−2), so that each chain waits
/// on one multiply-add per two rows (`benches/README.md`, issue 4).
const CHAIN_STRIDE: usize = 2;

/// Consecutive rows, either all chain rows (their entries at `chain[at..]`)
/// or rows solved through their [`SolveRow`]s.
#[derive(Debug, Clone)]
struct Run {
    rows: std::ops::Range<usize>,
    chain: Option<usize>,
}

/// Row i's entries of L in columns `lo..lo + len`, at `values[start..]`:
/// outside them its stored entries are exact zeros, which the solves skip.
/// A zero entry next to the diagonal would chain every row to the one
/// before it, where the rows of two uncoupled DOF families (in-plane and
/// out-of-plane chains) can run side by side. 32-bit fields keep the row
/// records of a long chain in few cache lines.
#[derive(Debug, Clone, Copy, Default)]
struct SolveRow {
    start: u32,
    lo: u32,
    len: u32,
}

impl ProfileLdlt {
    /// Zeros with row i starting at column `first[i]`.
    ///
    /// # Panics
    /// If `first[i] > i`.
    pub fn zeros(first: Vec<usize>) -> Self {
        assert!(first.len() < u32::MAX as usize);
        let mut offset = Vec::with_capacity(first.len() + 1);
        offset.push(0);
        for (i, &f) in first.iter().enumerate() {
            assert!(f <= i, "row {i} starts at column {f}");
            offset.push(offset[i] + i - f + 1);
        }
        Self {
            values: vec![0.0; offset[first.len()]],
            inverse_pivots: vec![0.0; first.len()],
            solve_rows: vec![SolveRow::default(); first.len()],
            runs: Vec::new(),
            chain: Vec::new(),
            chain_products: Vec::new(),
            first,
            offset,
        }
    }

    /// Size of the matrix.
    pub fn len(&self) -> usize {
        self.first.len()
    }

    /// Whether the matrix is empty.
    pub fn is_empty(&self) -> bool {
        self.first.is_empty()
    }

    /// Position of entry (i, j), j ≤ i inside the profile, in [`Self::values_mut`].
    pub fn slot(&self, i: usize, j: usize) -> usize {
        debug_assert!(
            self.first[i] <= j && j <= i,
            "({i}, {j}) outside the profile"
        );
        self.offset[i] + j - self.first[i]
    }

    /// The stored lower profile, to be filled before [`Self::factorize`].
    pub fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// Overwrites the stored matrix with L and D. Returns the number of
    /// negative pivots, or `None` at a zero or non-finite pivot.
    pub fn factorize(&mut self) -> Option<usize> {
        let mut negative = 0;
        for i in 0..self.len() {
            let f = self.first[i];
            let (done, rest) = self.values.split_at_mut(self.offset[i]);
            let row = &mut rest[..=i - f];
            // t_j = L[i][j] D[j], from the rows above.
            for j in f..i {
                let fj = self.first[j];
                let m0 = f.max(fj);
                let lj = &done[self.offset[j] + m0 - fj..self.offset[j + 1] - 1];
                let sum: f64 = row[m0 - f..j - f].iter().zip(lj).map(|(t, l)| t * l).sum();
                row[j - f] -= sum;
            }
            let mut d = row[i - f];
            for j in f..i {
                let t = row[j - f];
                let l = t / done[self.offset[j + 1] - 1];
                d -= t * l;
                row[j - f] = l;
            }
            if d == 0.0 || !d.is_finite() {
                return None;
            }
            negative += usize::from(d < 0.0);
            row[i - f] = d;
            self.inverse_pivots[i] = 1.0 / d;
            let lower = &row[..i - f];
            let lo = lower.iter().position(|&l| l != 0.0).unwrap_or(i - f);
            let hi = lower.iter().rposition(|&l| l != 0.0).map_or(lo, |p| p + 1);
            let start = self.offset[i] + lo;
            assert!(start < u32::MAX as usize, "profile too large");
            self.solve_rows[i] = SolveRow {
                start: start as u32,
                lo: (f + lo) as u32,
                len: (hi - lo) as u32,
            };
        }
        self.find_chains();
        Some(negative)
    }

    /// Splits the rows into runs of chain rows and of other rows.
    fn find_chains(&mut self) {
        self.runs.clear();
        self.chain.clear();
        self.chain_products.clear();
        for (i, row) in self.solve_rows.iter().enumerate() {
            let is_chain = row.len == 1 && row.lo as usize + CHAIN_STRIDE == i;
            let at = self.chain.len();
            match self.runs.last_mut() {
                Some(run) if run.chain.is_some() == is_chain => run.rows.end = i + 1,
                _ => self.runs.push(Run {
                    rows: i..i + 1,
                    chain: is_chain.then_some(at),
                }),
            }
            if is_chain {
                let l = self.values[row.start as usize];
                let run = self.runs.last().expect("pushed above");
                let product = if i >= run.rows.start + CHAIN_STRIDE {
                    l * self.chain[at - CHAIN_STRIDE]
                } else {
                    0.0
                };
                self.chain.push(l);
                self.chain_products.push(product);
            }
        }
    }

    /// Overwrites `x` with (L D Lᵀ)⁻¹ x.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        assert_eq!(x.len(), self.len());
        for run in &self.runs {
            match run.chain {
                Some(at) => self.forward_chain(at, run.rows.clone(), x),
                None => {
                    for i in run.rows.clone() {
                        let row = &self.solve_rows[i];
                        let (head, tail) = x.split_at_mut(i);
                        let (l, y) = (self.entries(row), &head[row.columns()]);
                        tail[0] -= dot(l, y);
                    }
                }
            }
        }
        for (x, inverse) in x.iter_mut().zip(&self.inverse_pivots) {
            *x *= inverse;
        }
        for run in self.runs.iter().rev() {
            match run.chain {
                Some(at) => self.backward_chain(at, run.rows.clone(), x),
                None => {
                    for i in run.rows.clone().rev() {
                        let row = &self.solve_rows[i];
                        let (head, tail) = x.split_at_mut(i);
                        let (l, y) = (self.entries(row), &mut head[row.columns()]);
                        let xi = tail[0];
                        y.iter_mut().zip(l).for_each(|(y, l)| *y -= l * xi);
                    }
                }
            }
        }
    }

    /// The entries and products of the chain rows `rows` from `at`, and
    /// `x` from two rows before them.
    #[inline(always)]
    fn chain_run<'a>(
        &'a self,
        at: usize,
        rows: std::ops::Range<usize>,
        x: &'a mut [f64],
    ) -> (&'a [f64], &'a [f64], &'a mut [f64]) {
        let len = rows.len();
        (
            &self.chain[at..at + len],
            &self.chain_products[at..at + len],
            &mut x[rows.start - CHAIN_STRIDE..rows.end],
        )
    }

    /// x_i −= l_i x_(i−2) over the chain rows `rows`.
    #[inline(always)]
    fn forward_chain(&self, at: usize, rows: std::ops::Range<usize>, x: &mut [f64]) {
        let (l, products, x) = self.chain_run(at, rows, x);
        let (mut before, mut last) = (x[0], x[1]);
        let mut quads = x[CHAIN_STRIDE..].chunks_exact_mut(4);
        let (l4, p4) = (l.chunks_exact(4), products.chunks_exact(4));
        let l_rest = l4.remainder();
        for ((x, l), p) in (&mut quads).zip(l4).zip(p4) {
            let (first, second) = (x[0] - l[0] * before, x[1] - l[1] * last);
            let third = (x[2] - l[2] * x[0]) + p[2] * before;
            let fourth = (x[3] - l[3] * x[1]) + p[3] * last;
            (x[0], x[1], x[2], x[3]) = (first, second, third, fourth);
            (before, last) = (third, fourth);
        }
        for (xi, l) in quads.into_remainder().iter_mut().zip(l_rest) {
            let value = *xi - l * before;
            *xi = value;
            (before, last) = (last, value);
        }
    }

    /// x_(i−2) −= l_i x_i over the chain rows `rows`, last row first.
    #[inline(always)]
    fn backward_chain(&self, at: usize, rows: std::ops::Range<usize>, x: &mut [f64]) {
        let (l, products, x) = self.chain_run(at, rows, x);
        let len = l.len();
        let (mut after, mut next) = (x[len + 1], x[len]);
        let mut quads = x[..len].rchunks_exact_mut(4);
        let (l4, p4) = (l.rchunks_exact(4), products.rchunks_exact(4));
        let l_rest = l4.remainder();
        for ((x, l), p) in (&mut quads).zip(l4).zip(p4) {
            let (fourth, third) = (x[3] - l[3] * after, x[2] - l[2] * next);
            let second = (x[1] - l[1] * x[3]) + p[3] * after;
            let first = (x[0] - l[0] * x[2]) + p[2] * next;
            (x[0], x[1], x[2], x[3]) = (first, second, third, fourth);
            (after, next) = (second, first);
        }
        let rest = quads.into_remainder();
        for (xi, l) in rest.iter_mut().rev().zip(l_rest.iter().rev()) {
            let value = *xi - l * after;
            *xi = value;
            (after, next) = (next, value);
        }
    }

    /// A row's entries of L that the solves use.
    #[inline(always)]
    fn entries(&self, row: &SolveRow) -> &[f64] {
        let start = row.start as usize;
        &self.values[start..start + row.len as usize]
    }
}

impl SolveRow {
    /// The columns of the entries.
    #[inline(always)]
    fn columns(&self) -> std::ops::Range<usize> {
        self.lo as usize..(self.lo + self.len) as usize
    }
}

/// Σ aᵢ bᵢ over the common length, in four independent partial sums: a
/// clamp's row spans a whole span, and one running sum would wait on every
/// addition in turn.
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut sum = [0.0; 4];
    let (blocks, rest) = (a.chunks_exact(4), b.chunks_exact(4));
    let (a_rest, b_rest) = (blocks.remainder(), rest.remainder());
    for (x, y) in blocks.zip(rest) {
        for k in 0..4 {
            sum[k] += x[k] * y[k];
        }
    }
    let tail: f64 = a_rest.iter().zip(b_rest).map(|(x, y)| x * y).sum();
    (sum[0] + sum[1]) + (sum[2] + sum[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::ProfileLdlt;

    #[test]
    fn an_indefinite_arrow_matrix_solves_and_counts_its_negative_pivots() {
        // Tridiagonal 2 on the diagonal, -1 beside it, and a last row over
        // every column with diagonal -3: eigenvalues of both signs.
        let n = 6;
        let dense = nalgebra::DMatrix::from_fn(n, n, |i, j| match (i, j) {
            (5, 5) => -3.0,
            (5, _) | (_, 5) => 0.5,
            _ if i == j => 2.0,
            _ if i.abs_diff(j) == 1 => -1.0,
            _ => 0.0,
        });
        let first: Vec<usize> = (0..n)
            .map(|i| if i == 5 { 0 } else { i.saturating_sub(1) })
            .collect();
        let mut p = ProfileLdlt::zeros(first.clone());
        for i in 0..n {
            for j in first[i]..=i {
                let s = p.slot(i, j);
                p.values_mut()[s] = dense[(i, j)];
            }
        }
        let negative = p.factorize().unwrap();
        let eig = dense.clone().symmetric_eigen();
        assert_eq!(
            negative,
            eig.eigenvalues.iter().filter(|&&e| e < 0.0).count()
        );
        let b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let mut x = b.clone();
        p.solve_in_place(&mut x);
        let r = &dense * nalgebra::DVector::from_column_slice(&x)
            - nalgebra::DVector::from_column_slice(&b);
        assert!(r.amax() < 1e-13, "residual {}", r.amax());
    }

    #[test]
    fn interleaved_chains_solve_as_chain_runs() {
        // Two interleaved tridiagonal chains (DOFs 2i and 2i + 1 couple to
        // 2i ± 2 only) and a last row over every column: the chain rows
        // take the register recurrence, four at a time and the rest one by
        // one, the last row its row record. Chains of 6 to 10 rows cover
        // every remainder.
        for n in 9..14 {
            let arrow = n - 1;
            let dense = nalgebra::DMatrix::from_fn(n, n, |i, j| match (i, j) {
                _ if i == arrow && j == arrow => 30.0,
                _ if i == arrow || j == arrow => 0.25 + 0.1 * (i + j) as f64,
                _ if i == j => 4.0 + 0.1 * i as f64,
                _ if i.abs_diff(j) == 2 => -1.0 - 0.05 * (i + j) as f64,
                _ => 0.0,
            });
            let first: Vec<usize> = (0..n)
                .map(|i| if i == arrow { 0 } else { i.saturating_sub(2) })
                .collect();
            let mut p = ProfileLdlt::zeros(first.clone());
            for i in 0..n {
                for j in first[i]..=i {
                    let s = p.slot(i, j);
                    p.values_mut()[s] = dense[(i, j)];
                }
            }
            assert_eq!(p.factorize(), Some(0));
            assert_eq!(p.chain.len(), n - 3, "rows 2..{arrow} are chain rows");
            let b: Vec<f64> = (0..n).map(|i| (1.0 + i as f64).sin()).collect();
            let mut x = b.clone();
            p.solve_in_place(&mut x);
            let r = &dense * nalgebra::DVector::from_column_slice(&x)
                - nalgebra::DVector::from_column_slice(&b);
            assert!(r.amax() < 1e-14, "n = {n}: residual {}", r.amax());
        }
    }
}
