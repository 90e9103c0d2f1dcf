//! y = Σ_k A_k x_k for K symmetric matrices on one CSC pattern, stored for
//! the product alone. The assembled pattern holds every pair of DOFs that
//! share an element, but the in-plane and out-of-plane DOFs of a span's
//! interior nodes never couple in M, C or K (only a suspension clamp's do):
//! half of a chain row's entries are exact zeros.
//! Dropping them, with 32-bit columns and the K values of an entry side by
//! side, halves the entries and the bytes per entry of the time step's
//! products (`benches/README.md`, issue 4). What is left of a row inside a
//! span is a three-point stencil along its own chain, stored by diagonals.
//! The stride of the stencil (the offset between a DOF and the same DOF of
//! the next node inside a span: the DOFs per interior node, node-major
//! numbering) is given by the caller's [`crate::linalg::Layout`].
//!
//! With the twist and eccentric ice (issue 21) the first moment couples the
//! three DOFs of a node with each other and with the neighbouring nodes':
//! a row inside a span has nine entries, no stencil. At the twist's stride
//! those rows are *band rows* instead, stored by the [`BAND_WIDTH`]
//! diagonals around the diagonal (zeros where the row has no entry), so
//! that they too multiply in a loop without indices; their sums run in
//! column order, as the indexed rows' do.

use faer::sparse::SymbolicSparseColMat;
use std::ops::Range;

/// The stride at which rows are stored as band rows: three DOFs per node
/// (the twist's). Two-DOF meshes keep their stencil and indexed rows.
const BAND_STRIDE: usize = 3;
/// Diagonals of a band row: every column of the neighbouring nodes' and
/// its own node's DOFs lies within 2s − 1 of the row (s = [`BAND_STRIDE`]).
const BAND_WIDTH: usize = 2 * (2 * BAND_STRIDE - 1) + 1;
/// Diagonals on each side of a band row's diagonal.
const BAND_HALF: usize = BAND_WIDTH / 2;

/// The rows of K symmetric matrices with their common exact zeros dropped.
/// A row whose entries are exactly its own DOF and the same DOF of the two
/// neighbouring nodes (columns j − s, j, j + s for the stride s: every row
/// inside a span)
/// is a *stencil row*, stored by diagonals so that runs of them multiply
/// in a loop without indices the compiler vectorises; the other rows
/// (span ends, clamps) keep their columns.
#[derive(Debug, Clone)]
pub struct PackedProduct<const K: usize> {
    n: usize,
    /// The stencil's stride; `None`: no stencil rows.
    stride: Option<usize>,
    /// The rows in order, each run of one storage.
    runs: Vec<Run>,
    /// Per matrix, its diagonal over the stencil rows of all runs, in row
    /// order.
    diagonal: [Vec<f64>; K],
    /// Per matrix and stencil run, the entries at −s of the run's first s
    /// rows (all its rows if it has fewer), then the entry at +s of every row: by symmetry the entry at −s
    /// of row i is the one at +s of row i − s, so
    /// each is stored once (a third less matrix data to read per product).
    off_diagonal: [Vec<f64>; K],
    /// Per matrix, the band rows' entries, run by run: a run of `len` rows
    /// from `at` holds diagonal d (column i − [`BAND_HALF`] + d of row i)
    /// at `at + d · len ..`, in row order.
    band: [Vec<f64>; K],
    /// Other row i in `columns[row_start[i]..row_start[i + 1]]`, in row
    /// order.
    row_start: Vec<u32>,
    columns: Vec<u32>,
    values: Vec<[f64; K]>,
}

/// Consecutive rows of one storage, from entry `at` of that storage's
/// rows (and, for stencil rows, `off_at` of the off-diagonals).
#[derive(Debug, Clone)]
struct Run {
    rows: Range<usize>,
    storage: Storage,
    at: usize,
    off_at: usize,
}

/// How a run's rows are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Storage {
    /// By the stencil's three diagonals.
    Stencil,
    /// By the [`BAND_WIDTH`] diagonals around the diagonal.
    Band,
    /// By columns and values.
    Indexed,
}

/// Band runs shorter than this are stored as indexed rows: each band run
/// sets up [`BAND_WIDTH`] diagonals per matrix, which the few band rows at
/// a span's ends (the rows next to a support's DOFs, with the ice on the
/// axis) would pay for every product. Both storages sum in column order,
/// so the products are the same bits.
const MIN_BAND_RUN: usize = 16;

/// Marks the rows of band runs shorter than [`MIN_BAND_RUN`] indexed.
fn demote_short_band_runs(storages: &mut [Storage]) {
    let mut start = 0;
    while start < storages.len() {
        let len = storages[start..]
            .iter()
            .take_while(|&&s| s == storages[start])
            .count();
        if storages[start] == Storage::Band && len < MIN_BAND_RUN {
            storages[start..start + len].fill(Storage::Indexed);
        }
        start += len;
    }
}

impl<const K: usize> PackedProduct<K> {
    /// Packs `matrices` (values in the CSC order of `pattern`, both
    /// triangles stored), with stencil rows of `stride` (`None`: every row
    /// keeps its columns). Column j of a symmetric matrix is its row j.
    ///
    /// # Panics
    /// If a value array does not match the pattern, or the pattern has
    /// 2³² entries or more.
    pub fn new(
        pattern: &SymbolicSparseColMat<usize>,
        stride: Option<usize>,
        matrices: [&[f64]; K],
    ) -> Self {
        let (col_ptr, rows) = (pattern.col_ptr(), pattern.row_idx());
        for m in matrices {
            assert_eq!(m.len(), rows.len());
        }
        assert!(rows.len() < u32::MAX as usize, "pattern too large to pack");
        let mut packed = Self {
            n: pattern.ncols(),
            stride,
            runs: Vec::new(),
            diagonal: std::array::from_fn(|_| Vec::new()),
            off_diagonal: std::array::from_fn(|_| Vec::new()),
            band: std::array::from_fn(|_| Vec::new()),
            row_start: vec![0],
            columns: Vec::new(),
            values: Vec::new(),
        };
        // Row j's nonzero entries (column, values), in column order.
        let row_of = |j: usize, row: &mut Vec<(usize, [f64; K])>| {
            row.clear();
            for p in col_ptr[j]..col_ptr[j + 1] {
                let entry: [f64; K] = std::array::from_fn(|k| matrices[k][p]);
                if entry.iter().any(|&a| a != 0.0) {
                    row.push((rows[p], entry));
                }
            }
        };
        let n = pattern.ncols();
        let mut row = Vec::new();
        let mut storages: Vec<Storage> = (0..n)
            .map(|j| {
                row_of(j, &mut row);
                let stencil = stride.is_some_and(|s| {
                    j >= s
                        && row.len() == 3
                        && [j - s, j, j + s]
                            .iter()
                            .zip(&row)
                            .all(|(&c, &(r, _))| c == r)
                });
                let band = stride == Some(BAND_STRIDE)
                    && !stencil
                    && j >= BAND_HALF
                    && j + BAND_HALF < n
                    && row.iter().all(|&(c, _)| c.abs_diff(j) <= BAND_HALF);
                match (stencil, band) {
                    (true, _) => Storage::Stencil,
                    (false, true) => Storage::Band,
                    (false, false) => Storage::Indexed,
                }
            })
            .collect();
        demote_short_band_runs(&mut storages);
        for (j, &storage) in storages.iter().enumerate() {
            row_of(j, &mut row);
            packed.push_row(j, storage, &row);
        }
        packed.band_by_diagonals();
        packed
    }

    fn push_row(&mut self, j: usize, storage: Storage, row: &[(usize, [f64; K])]) {
        let off_len = self.off_diagonal[0].len();
        let stride = self.stride.unwrap_or(0);
        let stencil = storage == Storage::Stencil;
        // A stencil row continues a stencil run if its entry at −s is the
        // one stored at +s of row j − s (symmetry, to the bit).
        let continues = |run: &Run| {
            let local = j - run.rows.start;
            run.storage == storage
                && (!stencil
                    || local < stride
                    || (0..K).all(|k| self.off_diagonal[k][run.off_at + local] == row[0].1[k]))
        };
        match self.runs.last_mut() {
            Some(run) if continues(run) => run.rows.end = j + 1,
            _ => self.runs.push(Run {
                rows: j..j + 1,
                storage,
                at: match storage {
                    Storage::Stencil => self.diagonal[0].len(),
                    Storage::Band => self.band[0].len(),
                    Storage::Indexed => self.row_start.len() - 1,
                },
                off_at: off_len,
            }),
        }
        let run = self.runs.last().expect("pushed above");
        if storage == Storage::Band {
            // Row by row here; [`Self::band_by_diagonals`] reorders each run.
            let mut entries = [[0.0; K]; BAND_WIDTH];
            for &(c, entry) in row {
                entries[c + BAND_HALF - j] = entry;
            }
            for k in 0..K {
                self.band[k].extend(entries.iter().map(|e| e[k]));
            }
        } else if stencil {
            let local = j - run.rows.start;
            for k in 0..K {
                if local < stride {
                    // The run's first rows: their entry at −s goes before
                    // the entries at +s.
                    self.off_diagonal[k].insert(run.off_at + local, row[0].1[k]);
                }
                self.diagonal[k].push(row[1].1[k]);
                self.off_diagonal[k].push(row[2].1[k]);
            }
        } else {
            for &(c, entry) in row {
                self.columns.push(c as u32);
                self.values.push(entry);
            }
            self.row_start.push(self.columns.len() as u32);
        }
    }

    /// Reorders each band run's entries, pushed row by row, by diagonals.
    fn band_by_diagonals(&mut self) {
        for run in self.runs.iter().filter(|r| r.storage == Storage::Band) {
            let len = run.rows.len();
            for band in &mut self.band {
                let rows = band[run.at..run.at + len * BAND_WIDTH].to_vec();
                for (i, row) in rows.chunks_exact(BAND_WIDTH).enumerate() {
                    for (d, &a) in row.iter().enumerate() {
                        band[run.at + d * len + i] = a;
                    }
                }
            }
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Stored entries (a band row's zeros included).
    pub fn entries(&self) -> usize {
        self.columns.len() + 3 * self.stencil_rows() + self.band[0].len()
    }

    /// Rows stored as stencil rows.
    pub fn stencil_rows(&self) -> usize {
        self.diagonal[0].len()
    }

    /// y = Σ_k A_k x_k, in one gathering pass.
    ///
    /// # Panics
    /// If the sizes differ.
    #[inline(always)]
    pub fn mul(&self, x: [&[f64]; K], y: &mut [f64]) {
        self.apply(x, y, |y, sum| *y = sum);
    }

    /// y −= Σ_k A_k x_k, in one gathering pass.
    ///
    /// # Panics
    /// If the sizes differ.
    #[inline(always)]
    pub fn sub_mul(&self, x: [&[f64]; K], y: &mut [f64]) {
        self.apply(x, y, |y, sum| *y -= sum);
    }

    /// `store(y_j, (Σ_k A_k x_k)_j)` for every row j.
    #[inline(always)]
    fn apply(&self, x: [&[f64]; K], y: &mut [f64], store: impl Fn(&mut f64, f64) + Copy) {
        let n = self.len();
        assert_eq!(y.len(), n);
        for xk in x {
            assert_eq!(xk.len(), n);
        }
        for run in &self.runs {
            let y = &mut y[run.rows.clone()];
            match run.storage {
                Storage::Stencil => self.mul_stencil(run, x, y, store),
                Storage::Band => self.mul_band(run, x, y, store),
                Storage::Indexed => self.mul_sparse(run, x, y, store),
            }
        }
    }

    /// The stencil rows of `run` (entries summed in column order, as
    /// [`Self::mul_sparse`] sums them).
    #[inline(always)]
    fn mul_stencil(&self, run: &Run, x: [&[f64]; K], y: &mut [f64], store: impl Fn(&mut f64, f64)) {
        let (rows, len) = (run.rows.clone(), run.rows.len());
        let stride = self.stride.expect("stencil rows have a stride");
        let diagonal = self.diagonal.each_ref().map(|d| &d[run.at..run.at + len]);
        let below = (self.off_diagonal.each_ref()).map(|d| &d[run.off_at..run.off_at + len]);
        // A run shorter than the stride stored only its own rows' −s entries.
        let first = stride.min(len);
        let above = (self.off_diagonal.each_ref())
            .map(|d| &d[run.off_at + first..run.off_at + first + len]);
        let neighbours = x.map(|x| {
            [
                &x[rows.start - stride..rows.end - stride],
                &x[rows.clone()],
                &x[rows.start + stride..rows.end + stride],
            ]
        });
        for (i, yi) in y.iter_mut().enumerate() {
            let mut sum = 0.0;
            for (d, coefficients) in [below, diagonal, above].iter().enumerate() {
                for k in 0..K {
                    sum += coefficients[k][i] * neighbours[k][d][i];
                }
            }
            store(yi, sum);
        }
    }

    /// The band rows of `run`: per row the [`BAND_WIDTH`] diagonals in
    /// column order, the rows side by side in the loop.
    #[inline(always)]
    fn mul_band(&self, run: &Run, x: [&[f64]; K], y: &mut [f64], store: impl Fn(&mut f64, f64)) {
        let (rows, len) = (run.rows.clone(), run.rows.len());
        assert_eq!(y.len(), len);
        let band = self
            .band
            .each_ref()
            .map(|b| &b[run.at..run.at + BAND_WIDTH * len]);
        let diagonals: [[&[f64]; BAND_WIDTH]; K] =
            band.map(|b| std::array::from_fn(|d| &b[d * len..(d + 1) * len]));
        let columns: [[&[f64]; BAND_WIDTH]; K] = x.map(|x| {
            let x = &x[rows.start - BAND_HALF..rows.end + BAND_HALF];
            std::array::from_fn(|d| &x[d..d + len])
        });
        for (i, yi) in y.iter_mut().enumerate() {
            let mut sum = 0.0;
            for d in 0..BAND_WIDTH {
                for k in 0..K {
                    sum += diagonals[k][d][i] * columns[k][d][i];
                }
            }
            store(yi, sum);
        }
    }

    #[inline(always)]
    fn mul_sparse(&self, run: &Run, x: [&[f64]; K], y: &mut [f64], store: impl Fn(&mut f64, f64)) {
        for (i, yi) in y.iter_mut().enumerate() {
            let row = run.at + i;
            let range = self.row_start[row] as usize..self.row_start[row + 1] as usize;
            let mut sum = 0.0;
            for (&c, a) in self.columns[range.clone()].iter().zip(&self.values[range]) {
                for k in 0..K {
                    sum += a[k] * x[k][c as usize];
                }
            }
            store(yi, sum);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::PackedProduct;
    use crate::linalg::shared_pattern_mul;
    use faer::sparse::SymbolicSparseColMat;

    #[test]
    fn the_packed_product_equals_the_pattern_product_and_drops_common_zeros() {
        // Two 4 × 4 symmetric matrices on a full pattern, zero together at
        // (0, 3) and (3, 0) only.
        let n = 4;
        let col_ptr: Vec<usize> = (0..=n).map(|j| j * n).collect();
        let rows: Vec<usize> = (0..n * n).map(|p| p % n).collect();
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows);
        let value = |scale: f64, p: usize| {
            let (i, j) = (p % n, p / n);
            let common_zero = i.min(j) == 0 && i.max(j) == 3;
            if common_zero || (i == 1 && j == 1 && scale > 1.0) {
                0.0
            } else {
                scale * (1.0 + (i + j) as f64 + (i * j) as f64)
            }
        };
        let a: Vec<f64> = (0..n * n).map(|p| value(1.0, p)).collect();
        let b: Vec<f64> = (0..n * n).map(|p| value(2.5, p)).collect();
        let packed = PackedProduct::new(&pattern, Some(2), [&a, &b]);
        assert_eq!(packed.entries(), n * n - 2);
        let x = [1.0, -2.0, 0.5, 3.0];
        let z = [0.25, 4.0, -1.0, 2.0];
        let mut expected = vec![0.0; n];
        shared_pattern_mul(&pattern, &[(&a, &x), (&b, &z)], &mut expected);
        let mut y = vec![0.0; n];
        packed.mul([&x, &z], &mut y);
        assert_eq!(y, expected);
    }

    /// The n × n pattern of the pairs `coupled` names, with its column
    /// pointers and row indices.
    fn pattern_of(
        n: usize,
        coupled: impl Fn(usize, usize) -> bool,
    ) -> (SymbolicSparseColMat<usize>, Vec<usize>, Vec<usize>) {
        let mut col_ptr = vec![0];
        let mut rows = Vec::new();
        for j in 0..n {
            rows.extend((0..n).filter(|&i| coupled(i, j)));
            col_ptr.push(rows.len());
        }
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr.clone(), None, rows.clone());
        (pattern, col_ptr, rows)
    }

    #[test]
    fn chain_rows_become_stencil_rows_and_multiply_exactly() {
        // Two interleaved chains of 6 nodes (DOFs 2i, 2i + 1), coupled to
        // each other at node 0 only, as at a clamp.
        let n = 12;
        let coupled = |i: usize, j: usize| {
            let same_chain = i % 2 == j % 2 && i.abs_diff(j) <= 2;
            same_chain || (i < 2 && j < 2)
        };
        let (pattern, col_ptr, rows) = pattern_of(n, coupled);
        let values = |scale: f64| -> Vec<f64> {
            (0..n)
                .flat_map(|j| {
                    let r = &rows[col_ptr[j]..col_ptr[j + 1]];
                    r.iter()
                        .map(move |&i| scale / (1.0 + (i + j) as f64) + (i * j) as f64)
                })
                .collect()
        };
        let (a, mut b) = (values(1.0), values(-3.0));
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let z: Vec<f64> = (0..n).map(|i| (i as f64 * 1.3).cos()).collect();
        // Symmetric, then with entry (6, 4) of b one ulp off (6, 4)'s mirror:
        // row 6 then starts a new run, with its own entry at −2.
        for asymmetric in [false, true] {
            if asymmetric {
                let p = (col_ptr[4]..col_ptr[5]).find(|&p| rows[p] == 6).unwrap();
                b[p] = f64::from_bits(b[p].to_bits() + 1);
            }
            // Without a stride every row keeps its columns, as exact.
            let general = PackedProduct::new(&pattern, None, [&a, &b]);
            assert_eq!(general.stencil_rows(), 0);
            let mut y = vec![0.0; n];
            general.mul([&x, &z], &mut y);
            let mut expected = vec![0.0; n];
            shared_pattern_mul(&pattern, &[(&a, &x), (&b, &z)], &mut expected);
            assert_eq!(y, expected);
            let packed = PackedProduct::new(&pattern, Some(2), [&a, &b]);
            // Rows 2..10 have exactly (j - 2, j, j + 2); rows 0, 1 couple and
            // rows 10, 11 end the chains.
            assert_eq!(packed.stencil_rows(), 8);
            assert_eq!(packed.entries(), rows.len());
            let stencil_runs = (packed.runs.iter())
                .filter(|r| r.storage == super::Storage::Stencil)
                .count();
            assert_eq!(stencil_runs, 1 + usize::from(asymmetric));
            let mut expected = vec![0.0; n];
            shared_pattern_mul(&pattern, &[(&a, &x), (&b, &z)], &mut expected);
            let mut y = vec![0.0; n];
            packed.mul([&x, &z], &mut y);
            for (got, want) in y.iter().zip(&expected) {
                assert!(
                    (got - want).abs() <= 1e-14 * want.abs().max(1.0),
                    "{y:?} {expected:?}"
                );
            }
        }
    }

    #[test]
    fn a_stencil_run_shorter_than_the_stride_multiplies_exactly() {
        // Three interleaved chains of 5 nodes (DOFs 3i, 3i + 1, 3i + 2, a
        // twist DOF per node), the first two coupled to each other at node
        // 2 as at a clamp: the third chain's row 8 is a stencil row alone
        // between non-stencil rows (a run of 1 < stride 3).
        let n = 15;
        let coupled = |i: usize, j: usize| {
            let same_chain = i % 3 == j % 3 && i.abs_diff(j) <= 3;
            let clamp = |k: usize| k % 3 < 2 && (3..=9).contains(&k);
            same_chain || (clamp(i) && clamp(j) && i.abs_diff(j) <= 4)
        };
        let (pattern, col_ptr, rows) = pattern_of(n, coupled);
        let a: Vec<f64> = (0..n)
            .flat_map(|j| {
                let r = &rows[col_ptr[j]..col_ptr[j + 1]];
                r.iter().map(move |&i| 1.0 / (1.0 + (i + j) as f64))
            })
            .collect();
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let packed = PackedProduct::new(&pattern, Some(3), [&a]);
        assert!(
            (packed.runs.iter()).any(|r| r.storage == super::Storage::Stencil && r.rows.len() < 3)
        );
        let mut expected = vec![0.0; n];
        shared_pattern_mul(&pattern, &[(&a, &x)], &mut expected);
        let mut y = vec![0.0; n];
        packed.mul([&x], &mut y);
        for (got, want) in y.iter().zip(&expected) {
            assert!(
                (got - want).abs() <= 1e-14 * want.abs().max(1.0),
                "{y:?} {expected:?}"
            );
        }
    }

    #[test]
    fn coupled_node_blocks_become_band_rows_and_multiply_to_the_bit() {
        // Three DOFs per node, each coupled with every DOF of its own and
        // the neighbouring nodes (the first moment of eccentric ice), 12
        // nodes: the rows from BAND_HALF on, save the last BAND_HALF, are
        // band rows, and the product sums in column order as the pattern
        // product does.
        let n = 36;
        let coupled = |i: usize, j: usize| (i / 3).abs_diff(j / 3) <= 1;
        let (pattern, col_ptr, rows) = pattern_of(n, coupled);
        let values = |scale: f64| -> Vec<f64> {
            (0..n)
                .flat_map(|j| {
                    let r = &rows[col_ptr[j]..col_ptr[j + 1]];
                    r.iter()
                        .map(move |&i| scale / (1.0 + (i + j) as f64) + (i * j % 5) as f64)
                })
                .collect()
        };
        let (a, b) = (values(1.0), values(-2.5));
        let packed = PackedProduct::new(&pattern, Some(super::BAND_STRIDE), [&a, &b]);
        let band_rows: usize = (packed.runs.iter())
            .filter(|r| r.storage == super::Storage::Band)
            .map(|r| r.rows.len())
            .sum();
        assert_eq!(band_rows, n - 2 * super::BAND_HALF);
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let z: Vec<f64> = (0..n).map(|i| (i as f64 * 1.3).cos()).collect();
        let mut expected = vec![0.0; n];
        shared_pattern_mul(&pattern, &[(&a, &x), (&b, &z)], &mut expected);
        let mut y = vec![0.0; n];
        packed.mul([&x, &z], &mut y);
        assert_eq!(y, expected);
        packed.sub_mul([&x, &z], &mut y);
        assert!(y.iter().all(|&r| r == 0.0));
    }

    #[test]
    fn band_runs_shorter_than_the_minimum_become_indexed_rows() {
        use super::Storage::{Band, Indexed, Stencil};
        let short = [Stencil, Band, Band, Stencil];
        let long = [Band; super::MIN_BAND_RUN];
        let mut storages: Vec<_> = short.iter().chain(&long).chain(&short).copied().collect();
        super::demote_short_band_runs(&mut storages);
        let expected: Vec<_> = [Stencil, Indexed, Indexed, Stencil]
            .iter()
            .chain(&long)
            .chain(&[Stencil, Indexed, Indexed, Stencil])
            .copied()
            .collect();
        assert_eq!(storages, expected);
    }
}
