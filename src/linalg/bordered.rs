//! The bordered matrix B = [[A, U], [Uᵀ, −I]] of a sparse symmetric A and a
//! span factor U, factorised by a profile LDLᵀ without pivoting.
//!
//! Solving B (x, y) = (b, 0) gives y = Uᵀx and (A + U Uᵀ) x = b, so x is the
//! solve with the low-rank update at O(n) cost for any rank r.
//!
//! Symbolic once, numeric per value change: [`BorderedSymbolic`] (the
//! ordering, the profile and where each value goes) is built once per model
//! and shared; [`Bordered`] refills and refactorises it for each shift,
//! wind speed or time step.
//!
//! Ordering (`elimination_order`): the separators of the [`Layout`] (every
//! DOF of a suspension clamp, between the runs of its two spans) are given,
//! not inferred. Each
//! run of separators is eliminated after the run of the other DOFs that
//! follows it, so that the chain of a span's interior never meets a DOF
//! that couples its two families (the clamp's swing mixes in-plane and
//! out-of-plane): its in-plane and out-of-plane rows stay exact two-term
//! chains, which the solve runs side by side. Each border unknown y_j comes
//! right after the last non-separator DOF of its support: its profile row
//! covers its span's interior alone, and a clamp's row covers the interior
//! of the span to its right (fill the clamp's elimination needs anyway).
//!
//! By Haynsworth's inertia additivity on the −I block,
//! In(B) = In(A + U Uᵀ) + (0, r, 0): B has exactly r negative pivots when
//! A + U Uᵀ is positive definite, and r more when it is not. With A SPD, B is
//! quasi-definite and factorises in any order (Vanderbei 1995, SIAM J.
//! Optim. 5(1)).

use super::layout::Layout;
use super::profile::{ProfileLdlt, ProfileShape};
use super::ColumnBlocks;
use faer::sparse::SymbolicSparseColMat;
use std::cell::Cell;
use std::ops::Range;
use std::sync::Arc;

/// Marks a CSC entry above the diagonal of B (not stored in the profile).
const UPPER: usize = usize::MAX;

thread_local! {
    static ANALYSES: Cell<usize> = const { Cell::new(0) };
}

/// Symbolic analyses ([`BorderedSymbolic::new`]) run on this thread so
/// far: a model is analysed once, whatever its shifts, speeds and steps.
pub fn symbolic_analyses() -> usize {
    ANALYSES.with(Cell::get)
}

/// The symbolic part of B: its ordering, profile and the slots the values
/// go to, for one pattern of A, one set of U supports and one layout.
/// Built once per model and shared (`Arc`) by every numeric factorisation.
#[derive(Debug)]
pub struct BorderedSymbolic {
    pattern: SymbolicSparseColMat<usize>,
    supports: Vec<Range<usize>>,
    layout: Layout,
    profile: Arc<ProfileShape>,
    /// Position in B's ordering of each DOF and of each border unknown.
    dof_position: Vec<usize>,
    border_position: Vec<usize>,
    /// Profile slot of each CSC entry of A (lower triangle), or [`UPPER`].
    slots: Vec<usize>,
    /// Profile slot of each entry of U, column by column, then of each
    /// border unknown's diagonal.
    border_slots: Vec<usize>,
    /// `dof_position` as blocks of consecutive DOFs at consecutive
    /// positions, (first DOF, first position, length): the solve moves the
    /// right-hand side in and out block by block (a few blocks per span).
    blocks: Vec<(usize, usize, usize)>,
}

impl BorderedSymbolic {
    /// The ordering and profile of B for A's `pattern` (both triangles
    /// stored), U's column `supports` and the `layout` of the DOFs.
    ///
    /// # Panics
    /// If a support or the layout does not fit A's number of rows.
    pub fn new(
        pattern: &SymbolicSparseColMat<usize>,
        supports: &[Range<usize>],
        layout: Layout,
    ) -> Arc<Self> {
        ANALYSES.with(|count| count.set(count.get() + 1));
        let (n, r) = (pattern.ncols(), supports.len());
        assert_eq!(layout.len(), n);
        assert!(supports.iter().all(|s| s.start <= s.end && s.end <= n));
        let (dof_position, border_position) = elimination_order(supports, &layout);
        let mut first: Vec<usize> = (0..n + r).collect();
        let (col_ptr, rows) = (pattern.col_ptr(), pattern.row_idx());
        // Row max(a, b) of B reaches column min(a, b) for every coupling.
        let mut reach = |a: usize, b: usize| {
            let row = &mut first[a.max(b)];
            *row = (*row).min(a.min(b));
        };
        for j in 0..n {
            for &i in &rows[col_ptr[j]..col_ptr[j + 1]] {
                reach(dof_position[i], dof_position[j]);
            }
        }
        for (support, &p) in supports.iter().zip(&border_position) {
            for i in support.clone() {
                reach(dof_position[i], p);
            }
        }
        let profile = ProfileShape::new(first);
        let slots = (0..n)
            .flat_map(|j| {
                rows[col_ptr[j]..col_ptr[j + 1]]
                    .iter()
                    .map(move |&i| (i, j))
            })
            .map(|(i, j)| {
                let (a, b) = (dof_position[i], dof_position[j]);
                if a >= b {
                    profile.slot(a, b)
                } else {
                    UPPER
                }
            })
            .collect();
        let positions = &dof_position;
        let mut border_slots: Vec<usize> = supports
            .iter()
            .zip(&border_position)
            .flat_map(|(support, &p)| support.clone().map(move |i| (positions[i], p)))
            .map(|(a, p)| profile.slot(a.max(p), a.min(p)))
            .collect();
        border_slots.extend(border_position.iter().map(|&p| profile.slot(p, p)));
        let mut blocks: Vec<(usize, usize, usize)> = Vec::new();
        for (i, &p) in dof_position.iter().enumerate() {
            match blocks.last_mut() {
                Some((d, q, len)) if *d + *len == i && *q + *len == p => *len += 1,
                _ => blocks.push((i, p, 1)),
            }
        }
        Arc::new(Self {
            pattern: pattern.clone(),
            supports: supports.to_vec(),
            layout,
            profile: Arc::new(profile),
            dof_position,
            border_position,
            slots,
            border_slots,
            blocks,
        })
    }

    /// The same for the supports of `u`.
    pub fn for_blocks(
        pattern: &SymbolicSparseColMat<usize>,
        u: &ColumnBlocks,
        layout: Layout,
    ) -> Arc<Self> {
        let supports: Vec<_> = (0..u.ncols()).map(|j| u.support(j)).collect();
        Self::new(pattern, &supports, layout)
    }

    /// A's pattern.
    pub fn pattern(&self) -> &SymbolicSparseColMat<usize> {
        &self.pattern
    }

    /// U's column supports.
    pub fn supports(&self) -> &[Range<usize>] {
        &self.supports
    }

    /// The layout the ordering was built for.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }
}

/// The numeric factorisation of B on a shared [`BorderedSymbolic`].
#[derive(Debug, Clone)]
pub struct Bordered {
    symbolic: Arc<BorderedSymbolic>,
    factor: ProfileLdlt,
    u: ColumnBlocks,
    /// Right-hand side in B's ordering.
    work: Vec<f64>,
}

impl Bordered {
    /// B for `u` on `symbolic`; the values of A are set by
    /// [`Self::factorize`].
    ///
    /// # Panics
    /// If `u`'s rows or supports are not those of `symbolic`.
    pub fn new(symbolic: Arc<BorderedSymbolic>, u: &ColumnBlocks) -> Self {
        assert_eq!(u.nrows(), symbolic.pattern.ncols());
        assert!(
            (0..u.ncols())
                .map(|j| u.support(j))
                .eq(symbolic.supports.iter().cloned()),
            "U's supports differ from the symbolic analysis's"
        );
        let chain_stride = symbolic.layout.chain_stride();
        Self {
            factor: ProfileLdlt::new(symbolic.profile.clone(), chain_stride),
            u: u.clone(),
            work: vec![0.0; symbolic.profile.len()],
            symbolic,
        }
    }

    /// Number of DOFs n (B has n + r rows).
    pub fn len(&self) -> usize {
        self.symbolic.dof_position.len()
    }

    /// Whether there are no DOFs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Rank r of the update.
    pub fn rank(&self) -> usize {
        self.symbolic.border_position.len()
    }

    /// Factorises B for A's `values` (CSC order of the pattern). Returns
    /// B's number of negative pivots, or `None` at a zero or non-finite one.
    ///
    /// # Panics
    /// If `values` does not match the pattern.
    pub fn factorize(&mut self, values: &[f64]) -> Option<usize> {
        self.fill(values);
        self.factor.factorize()
    }

    /// [`Self::factorize`] for B's number of negative pivots alone: the
    /// factor cannot solve until the next [`Self::factorize`].
    ///
    /// # Panics
    /// If `values` does not match the pattern.
    pub fn inertia(&mut self, values: &[f64]) -> Option<usize> {
        self.fill(values);
        self.factor.factorize_inertia()
    }

    /// Stores B for A's `values` in the factor's profile.
    fn fill(&mut self, values: &[f64]) {
        let symbolic = &*self.symbolic;
        assert_eq!(values.len(), symbolic.slots.len());
        let stored = self.factor.values_mut();
        stored.fill(0.0);
        for (&slot, &v) in symbolic.slots.iter().zip(values) {
            if slot != UPPER {
                stored[slot] = v;
            }
        }
        let u_values = (0..self.u.ncols()).flat_map(|j| self.u.col(j).iter().copied());
        let border_diagonal = std::iter::repeat_n(-1.0, symbolic.border_position.len());
        for (&slot, v) in symbolic
            .border_slots
            .iter()
            .zip(u_values.chain(border_diagonal))
        {
            stored[slot] = v;
        }
    }

    /// Overwrites `x` (length n) with (A + U Uᵀ)⁻¹ x. Allocates nothing.
    pub fn solve_in_place(&mut self, x: &mut [f64]) {
        assert_eq!(x.len(), self.len());
        let symbolic = &*self.symbolic;
        super::wide(
            #[inline(always)]
            || {
                for &p in &symbolic.border_position {
                    self.work[p] = 0.0;
                }
                for &(d, p, len) in &symbolic.blocks {
                    self.work[p..p + len].copy_from_slice(&x[d..d + len]);
                }
                self.factor.solve_in_place(&mut self.work);
                for &(d, p, len) in &symbolic.blocks {
                    x[d..d + len].copy_from_slice(&self.work[p..p + len]);
                }
            },
        )
    }
}

/// Positions in B's ordering of every DOF and of every border unknown
/// (module documentation); without separators (one span) the DOFs keep
/// their order.
fn elimination_order(supports: &[Range<usize>], layout: &Layout) -> (Vec<usize>, Vec<usize>) {
    let (n, r) = (layout.len(), supports.len());
    let separator: Vec<bool> = (0..n).map(|i| layout.is_separator(i)).collect();
    // DOF order: each separator run waits for the end of the next other run.
    let mut order = Vec::with_capacity(n);
    let mut waiting = 0..0;
    let mut start = 0;
    while start < n {
        let kind = separator[start];
        let end = (start..n).find(|&i| separator[i] != kind).unwrap_or(n);
        if kind {
            order.extend(waiting);
            waiting = start..end;
        } else {
            order.extend(start..end);
            order.extend(waiting);
            waiting = 0..0;
        }
        start = end;
    }
    order.extend(waiting);
    let mut rank = vec![0; n];
    for (p, &i) in order.iter().enumerate() {
        rank[i] = p;
    }
    // Border j after the last of its support's non-separator DOFs (or of
    // all of them if every one is a separator); an empty support first.
    let anchor = |j: usize| {
        let support = supports[j].clone();
        let last = |keep: &dyn Fn(usize) -> bool| {
            support.clone().filter(|&i| keep(i)).map(|i| rank[i]).max()
        };
        last(&|i| !separator[i]).or_else(|| last(&|_| true))
    };
    let mut after: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut leading = Vec::new();
    for j in 0..r {
        match anchor(j) {
            Some(p) => after[p].push(j),
            None => leading.push(j),
        }
    }
    let (mut dof_position, mut border_position) = (vec![0; n], vec![0; r]);
    let mut position = 0;
    for j in leading {
        border_position[j] = position;
        position += 1;
    }
    for (p, &i) in order.iter().enumerate() {
        dof_position[i] = position;
        position += 1;
        for &j in &after[p] {
            border_position[j] = position;
            position += 1;
        }
    }
    (dof_position, border_position)
}

#[cfg(test)]
mod tests {
    use super::{elimination_order, symbolic_analyses, Bordered, BorderedSymbolic};
    use crate::linalg::{ColumnBlocks, Layout};
    use faer::linalg::solvers::Solve;
    use faer::sparse::SymbolicSparseColMat;
    use faer::Mat;
    use std::ops::Range;

    /// A random-looking symmetric band matrix of half-bandwidth 3 with
    /// diagonal `diagonal`, its CSC pattern and values, dense.
    fn band(n: usize, diagonal: f64) -> (SymbolicSparseColMat<usize>, Vec<f64>, Mat<f64>) {
        let dense = Mat::from_fn(n, n, |i, j| {
            let (a, b) = (i.min(j), i.max(j));
            match b - a {
                0 => diagonal + ((a * 13) % 7) as f64 * 0.3,
                d if d <= 3 => ((a * 7 + b * 3) % 5) as f64 * 0.2 - 0.4,
                _ => 0.0,
            }
        });
        let (mut col_ptr, mut rows, mut values) = (vec![0], Vec::new(), Vec::new());
        for j in 0..n {
            for i in j.saturating_sub(3)..(j + 4).min(n) {
                rows.push(i);
                values.push(dense[(i, j)]);
            }
            col_ptr.push(rows.len());
        }
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows);
        (pattern, values, dense)
    }

    /// The layout of [`spans`]: the DOFs two supports share are separators.
    fn spans_layout(n: usize) -> Layout {
        Layout::new(n, (40..42).chain(78..80), Some(2))
    }

    /// Columns on overlapping ranges like spans sharing a clamp, one empty,
    /// listed out of order.
    fn spans(n: usize) -> ColumnBlocks {
        let supports = [(40, 80), (0, 42), (78, n), (0, 0)];
        let dense = Mat::from_fn(n, supports.len(), |i, j| {
            let (a, b) = supports[j];
            if (a..b).contains(&i) {
                3.0 * ((i * (j + 2)) as f64 * 0.61).sin()
            } else {
                0.0
            }
        });
        ColumnBlocks::from_dense(dense.as_ref())
    }

    fn max_error(x: &[f64], expected: &Mat<f64>) -> f64 {
        x.iter()
            .enumerate()
            .map(|(i, x)| (x - expected[(i, 0)]).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn clamps_wait_for_the_next_span_and_borders_follow_their_interior() {
        // Three spans of a chain: DOFs 0..6, 4..10, 8..14; 4, 5 and 8, 9 are
        // the two clamps.
        let layout = Layout::new(14, [4, 5, 8, 9], Some(2));
        let (dofs, borders) = elimination_order(&[0..6, 4..10, 8..14], &layout);
        let mut sequence = vec![String::new(); 17];
        for (i, &p) in dofs.iter().enumerate() {
            sequence[p] = i.to_string();
        }
        for (j, &p) in borders.iter().enumerate() {
            sequence[p] = format!("y{j}");
        }
        assert_eq!(
            sequence.join(" "),
            "0 1 2 3 y0 6 7 y1 4 5 10 11 12 13 y2 8 9"
        );
        // One span: no separators, the DOFs keep their order.
        let one = [Range { start: 0, end: 5 }];
        let (dofs, borders) = elimination_order(&one, &Layout::unstructured(5));
        assert_eq!((dofs, borders), ((0..5).collect(), vec![5]));
    }

    #[test]
    fn solves_with_the_low_rank_update_like_a_dense_solve() {
        let n = 100;
        let (pattern, values, a) = band(n, 4.0);
        let u = spans(n);
        let dense_u = u.to_dense();
        let k = &a + &dense_u * dense_u.transpose();
        let b = Mat::from_fn(n, 1, |i, _| (i as f64 * 0.37).cos());
        let expected = k.partial_piv_lu().solve(&b);
        let scale = (0..n).map(|i| expected[(i, 0)].abs()).fold(0.0, f64::max);
        // The given separators, and none (the general path): both exact.
        for layout in [spans_layout(n), Layout::unstructured(n)] {
            let mut bordered =
                Bordered::new(BorderedSymbolic::for_blocks(&pattern, &u, layout), &u);
            assert_eq!(bordered.factorize(&values), Some(u.ncols()));
            let mut x: Vec<f64> = (0..n).map(|i| b[(i, 0)]).collect();
            bordered.solve_in_place(&mut x);
            let err = max_error(&x, &expected);
            assert!(err < 1e-12 * scale, "error {err}, scale {scale}");
        }
    }

    #[test]
    fn counts_the_negative_eigenvalues_of_the_updated_matrix() {
        let n = 100;
        let (pattern, mut values, a) = band(n, 4.0);
        let u = spans(n);
        let dense_u = u.to_dense();
        let before = symbolic_analyses();
        let symbolic = BorderedSymbolic::for_blocks(&pattern, &u, spans_layout(n));
        let mut bordered = Bordered::new(symbolic.clone(), &u);
        for shift in [1.0, 3.7, 6.1, 40.0] {
            // A − shift I, shifted on the diagonal entries of the pattern.
            let col_ptr = pattern.col_ptr();
            for j in 0..n {
                for p in col_ptr[j]..col_ptr[j + 1] {
                    values[p] = a[(pattern.row_idx()[p], j)]
                        - if pattern.row_idx()[p] == j {
                            shift
                        } else {
                            0.0
                        };
                }
            }
            let k = &a + &dense_u * dense_u.transpose() - Mat::<f64>::identity(n, n) * shift;
            let expected = k
                .self_adjoint_eigenvalues(faer::Side::Lower)
                .unwrap()
                .iter()
                .filter(|&&e| e < 0.0)
                .count();
            let negative = bordered.factorize(&values).unwrap();
            assert_eq!(negative - u.ncols(), expected, "shift {shift}");
            // A second numeric factor on the same analysis agrees.
            let mut again = Bordered::new(symbolic.clone(), &u);
            assert_eq!(again.factorize(&values), Some(negative));
        }
        assert_eq!(
            symbolic_analyses() - before,
            1,
            "one analysis for every shift"
        );
    }
}
