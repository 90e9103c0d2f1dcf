//! The sparsity pattern shared by M, K_sparse and C: the union of the
//! pairs every element declares it couples ([`Element::couples`]), built
//! once per mesh topology with faer's symbolic structure; the map from each
//! element's local entries to positions in the CSC value array; and the
//! row range of each span's column of U.
//!
//! faer's `Argsort` would refill a new matrix per value change; the scatter
//! map here refills the same value arrays in place, allocation-free.

use crate::element::{Element, Matrix, MAX_DOFS};
use crate::linalg::ColumnBlocks;
use crate::mesh::Mesh;
use faer::sparse::{Pair, SparseColMat, SymbolicSparseColMat};
use std::ops::Range;

/// Marks a local entry with no value position: a held DOF.
const NONE: usize = usize::MAX;
/// Marks a local entry of a pair the element does not couple (its value
/// must be zero).
const UNCOUPLED: usize = usize::MAX - 1;

/// CSC pattern (faer) with the scatter map of every element.
#[derive(Debug, Clone)]
pub struct Pattern {
    symbolic: SymbolicSparseColMat<usize>,
    /// Per element of [`Mesh::elements`], the range of its slots in
    /// `slots`: one per local entry (n² row-major) if it writes a matrix,
    /// none otherwise.
    element_slots: Vec<Range<usize>>,
    slots: Vec<usize>,
    /// Per span, the DOFs its stretching involves, contiguous in node-major
    /// numbering.
    spans: Vec<Range<usize>>,
}

/// Whether an element writes any of the sparse matrices.
fn writes_any(e: &dyn Element) -> bool {
    [Matrix::Mass, Matrix::Stiffness, Matrix::Damping]
        .into_iter()
        .any(|m| e.writes(m))
}

/// The declared global pairs (i, j) of an element, with their local entry.
fn declared(e: &dyn Element) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
    let dofs = e.dofs();
    let n = dofs.len();
    (0..n * n).filter_map(move |k| {
        let (a, b) = (k / n, k % n);
        match (dofs[a], dofs[b]) {
            (Some(i), Some(j)) if e.couples(a, b) => Some((k, i, j)),
            _ => None,
        }
    })
}

/// The n × n CSC pattern of `pairs` (repeats merged, rows ascending in
/// each column), as faer's `try_new_from_indices` builds it, by a counting
/// sort on the columns: a few entries per column need no general sort.
///
/// # Panics
/// If an index is not below `n`.
fn compressed(n: usize, pairs: &[Pair<usize, usize>]) -> SymbolicSparseColMat<usize> {
    let mut col_ptr = vec![0; n + 1];
    for p in pairs {
        assert!(p.row < n && p.col < n, "DOF indices are in range");
        col_ptr[p.col + 1] += 1;
    }
    for j in 0..n {
        col_ptr[j + 1] += col_ptr[j];
    }
    let mut next = col_ptr.clone();
    let mut rows = vec![0; pairs.len()];
    for p in pairs {
        rows[next[p.col]] = p.row;
        next[p.col] += 1;
    }
    // Sort and merge each column in place, packing the columns down.
    let mut end = 0;
    for j in 0..n {
        let (from, to) = (col_ptr[j], col_ptr[j + 1]);
        let column = &mut rows[from..to];
        column.sort_unstable();
        col_ptr[j] = end;
        for k in from..to {
            if k == from || rows[k] != rows[end - 1] {
                rows[end] = rows[k];
                end += 1;
            }
        }
    }
    col_ptr[n] = end;
    rows.truncate(end);
    SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows)
}

impl Pattern {
    /// Builds the pattern of `mesh` from its elements' declarations.
    ///
    /// # Panics
    /// If an element has more than [`MAX_DOFS`] local DOFs or declares a
    /// pair without its mirror (the matrices are symmetric).
    pub fn new(mesh: &Mesh) -> Self {
        let n = mesh.dof_count();
        let mut pairs = Vec::new();
        for e in mesh.elements().filter(|e| writes_any(*e)) {
            assert!(e.dofs().len() <= MAX_DOFS, "element with too many DOFs");
            pairs.extend(declared(e).map(|(_, row, col)| Pair { row, col }));
        }
        let symbolic = compressed(n, &pairs);
        let position = |i: usize, j: usize| -> usize {
            let rows = symbolic.row_idx_of_col_raw(j);
            symbolic.col_ptr()[j] + rows.binary_search(&i).expect("entry is in the pattern")
        };
        debug_assert!(pairs.iter().all(|p| {
            let (i, j) = (p.row, p.col);
            symbolic.row_idx_of_col_raw(i).binary_search(&j).is_ok()
        }));
        let mut element_slots = Vec::new();
        let mut slots = Vec::new();
        for e in mesh.elements() {
            let start = slots.len();
            if writes_any(e) {
                let n = e.dofs().len();
                slots.resize(start + n * n, NONE);
                for (k, slot) in slots[start..].iter_mut().enumerate() {
                    let (a, b) = (e.dofs()[k / n], e.dofs()[k % n]);
                    if a.is_some() && b.is_some() {
                        *slot = UNCOUPLED;
                    }
                }
                for (k, i, j) in declared(e) {
                    slots[start + k] = position(i, j);
                }
            }
            element_slots.push(start..slots.len());
        }
        let spans = mesh
            .stretches
            .iter()
            .map(|s| match (s.dofs.first(), s.dofs.last()) {
                (Some(Some(a)), Some(Some(b))) => *a..b + 1,
                _ => 0..0,
            })
            .collect();
        Self {
            symbolic,
            element_slots,
            slots,
            spans,
        }
    }

    /// The faer symbolic structure.
    pub fn symbolic(&self) -> &SymbolicSparseColMat<usize> {
        &self.symbolic
    }

    /// Number of stored entries (both triangles).
    pub fn nnz(&self) -> usize {
        self.symbolic.row_idx().len()
    }

    /// A matrix of this pattern with all values zero.
    pub fn zeros(&self) -> SparseColMat<usize, f64> {
        SparseColMat::new(self.symbolic.clone(), vec![0.0; self.nnz()])
    }

    /// The span factor U (n × spans) with each span's support, all zero.
    pub fn span_factor_zeros(&self) -> ColumnBlocks {
        ColumnBlocks::zeros(self.symbolic.ncols(), &self.spans)
    }

    /// Writes the values of M, K_sparse and the elements' own damping C_e
    /// (CSC order of this pattern) and of the span factor U (from
    /// [`Self::span_factor_zeros`]) of `mesh`. Allocates nothing.
    ///
    /// # Panics
    /// If the slices or U do not have this pattern's sizes, or `mesh` is not
    /// the one the pattern was built from.
    pub fn fill(&self, mesh: &Mesh, values: Values<'_>, lowrank: &mut ColumnBlocks) {
        let Values {
            mass,
            stiffness,
            damping,
        } = values;
        let nnz = self.nnz();
        assert!(mass.len() == nnz && stiffness.len() == nnz && damping.len() == nnz);
        assert!(lowrank.nrows() == mesh.dof_count() && lowrank.ncols() == mesh.spans.len());
        mass.fill(0.0);
        stiffness.fill(0.0);
        damping.fill(0.0);
        lowrank.fill_zero();
        let mut block = [0.0; MAX_DOFS * MAX_DOFS];
        let mut count = 0;
        for (e, range) in mesh.elements().zip(&self.element_slots) {
            count += 1;
            if let Some((j, column)) = e.stretch() {
                debug_assert_eq!(lowrank.support(j), self.spans[j]);
                let start = self.spans[j].start;
                let col = lowrank.col_mut(j);
                for (d, c) in e.dofs().iter().zip(column) {
                    if let Some(d) = d {
                        col[d - start] += c;
                    }
                }
            }
            let slots = &self.slots[range.clone()];
            let local = &mut block[..slots.len()];
            for (matrix, values) in [
                (Matrix::Mass, &mut *mass),
                (Matrix::Stiffness, &mut *stiffness),
                (Matrix::Damping, &mut *damping),
            ] {
                if !e.writes(matrix) {
                    continue;
                }
                e.matrix_into(matrix, local);
                for (&slot, v) in slots.iter().zip(local.iter()) {
                    if slot < UNCOUPLED {
                        values[slot] += v;
                    } else {
                        debug_assert!(slot == NONE || *v == 0.0, "undeclared coupling {v}");
                    }
                }
            }
        }
        assert_eq!(count, self.element_slots.len(), "mesh of another topology");
    }
}

/// The value arrays [`Pattern::fill`] writes, one per matrix, each in the
/// pattern's CSC order.
#[derive(Debug)]
pub struct Values<'a> {
    /// kg.
    pub mass: &'a mut [f64],
    /// N/m.
    pub stiffness: &'a mut [f64],
    /// N·s/m, the elements' own dashpots.
    pub damping: &'a mut [f64],
}

#[cfg(test)]
mod tests {
    use super::compressed;
    use faer::sparse::{Pair, SymbolicSparseColMat};

    #[test]
    fn the_counting_sort_builds_faers_pattern() {
        // Pairs in a scrambled order, with repeats and empty columns.
        let n = 37;
        let mut state = 12345_u64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            (state >> 33) as usize
        };
        let pairs: Vec<Pair<usize, usize>> = (0..500)
            .map(|_| {
                let col = next() % n;
                let row = (col + next() % 5).min(n - 1);
                Pair { row, col }
            })
            .collect();
        let (faer, _) = SymbolicSparseColMat::try_new_from_indices(n, n, &pairs).unwrap();
        let ours = compressed(n, &pairs);
        assert_eq!(ours.col_ptr(), faer.col_ptr());
        assert_eq!(ours.row_idx(), faer.row_idx());
        assert!(ours.col_nnz().is_none());
    }
}
