//! Global matrices of the linear model: sparse banded mass M, stiffness
//! K_sparse and the sparse part α M + β K_sparse + C_e of the damping (C_e
//! the elements' own dashpots) on one sparsity pattern, and the n × r factor U of the spans' condensed
//! stretching, K = K_sparse + U Uᵀ, stored by column blocks (column j on
//! span j's DOFs only). The whole damping C = α M + β K + W Wᵀ is described
//! in [`damping`].
//!
//! The pattern and the element-to-value scatter map are built once from the
//! elements' declared couplings ([`Pattern::new`], faer's symbolic structure);
//! [`LinearModel::refill`] recomputes all values for a new static state of
//! the same section without touching the pattern. Units: M in kg, K in N/m,
//! C in N·s/m, U in √(N/m).

pub mod damping;
pub mod export;
pub mod layout;
pub mod pattern;

pub use damping::{Damping, ModalTerm, Rayleigh};
pub use pattern::{Pattern, Values};

use crate::integrate::Structure;
use crate::linalg::{BorderedSymbolic, ColumnBlocks, RowBlock};
use crate::mesh::Mesh;
use crate::model::Section;
use crate::statics::StaticState;
use faer::sparse::SparseColMat;
use std::sync::Arc;

/// The assembled linear model of a section about a static state.
#[derive(Debug, Clone)]
pub struct LinearModel {
    pub mesh: Mesh,
    pub pattern: Pattern,
    /// kg.
    pub mass: SparseColMat<usize, f64>,
    /// N/m, the banded part of K.
    pub stiffness: SparseColMat<usize, f64>,
    /// √(N/m), n × (spans): column j is √(EA/L_e) b_j for span j.
    pub lowrank: ColumnBlocks,
    /// N·s/m, α M + β K_sparse + C_e, the sparse part of C (C_e until
    /// [`Self::set_damping`]).
    pub damping: SparseColMat<usize, f64>,
    /// N·s/m, C_e: the elements' own dashpots (pattern values).
    pub element_damping: Vec<f64>,
    /// The whole structural damping C = α M + β K + W Wᵀ.
    pub structural_damping: Damping,
    /// The solvers' symbolic analysis (ordering, profile) of the pattern,
    /// U's supports and the mesh's layout: once per model, shared by its
    /// clones (refills keep the pattern) and its [`Structure`].
    pub symbolic: Arc<BorderedSymbolic>,
}

impl LinearModel {
    /// Meshes and assembles `section` about `state`. Damping starts at zero.
    ///
    /// # Panics
    /// If `state` does not belong to `section`.
    pub fn new(section: &Section, state: &StaticState) -> Self {
        Self::of_mesh(Mesh::new(section, state))
    }

    /// Assembles a mesh (of a section, or of a line: [`Mesh::of_line`]).
    /// Damping starts at zero.
    pub fn of_mesh(mesh: Mesh) -> Self {
        let pattern = Pattern::new(&mesh);
        let lowrank = pattern.span_factor_zeros();
        let symbolic =
            BorderedSymbolic::for_blocks(pattern.symbolic(), &lowrank, layout::of_mesh(&mesh));
        let mut model = Self {
            mass: pattern.zeros(),
            stiffness: pattern.zeros(),
            damping: pattern.zeros(),
            element_damping: vec![0.0; pattern.nnz()],
            lowrank,
            structural_damping: Damping::default(),
            symbolic,
            mesh,
            pattern,
        };
        model.fill();
        model
    }

    /// Recomputes every value for a new static state of the same section; the
    /// DOF numbering and the pattern stay, the damping's α, β and modal term
    /// are kept (its modes are those of the old state: set the damping
    /// again for exact ratios).
    ///
    /// # Panics
    /// If `state` does not belong to the section the model was built for.
    pub fn refill(&mut self, section: &Section, state: &StaticState) {
        self.mesh.update(section, state);
        self.fill();
    }

    /// Recomputes every value for `mesh`, the mesh of a new static state of
    /// the same line ([`Mesh::joined`] of the same wires and spacers: the
    /// same DOFs and elements), keeping the pattern, as [`Self::refill`]
    /// does for a section.
    ///
    /// # Panics
    /// If `mesh` has another DOF count or element count.
    pub fn refill_with(&mut self, mesh: Mesh) {
        assert_eq!(mesh.dof_count(), self.dof_count(), "the same line's mesh");
        assert_eq!(mesh.elements().count(), self.mesh.elements().count());
        self.mesh = mesh;
        self.fill();
    }

    fn fill(&mut self) {
        let values = Values {
            mass: self.mass.val_mut(),
            stiffness: self.stiffness.val_mut(),
            damping: &mut self.element_damping,
        };
        self.pattern.fill(&self.mesh, values, &mut self.lowrank);
        self.update_damping();
    }

    /// Sets the structural damping.
    ///
    /// # Panics
    /// If its modal term does not have the model's number of rows.
    pub fn set_damping(&mut self, damping: Damping) {
        if let Some(m) = &damping.modal {
            assert_eq!(m.factor.nrows(), self.dof_count());
        }
        self.structural_damping = damping;
        self.update_damping();
    }

    fn update_damping(&mut self) {
        let Rayleigh { alpha, beta } = self.structural_damping.rayleigh;
        let (m, k, e) = (self.mass.val(), self.stiffness.val(), &self.element_damping);
        for (((c, m), k), e) in self.damping.val_mut().iter_mut().zip(m).zip(k).zip(e) {
            *c = alpha * m + beta * k + e;
        }
    }

    /// Number of DOFs.
    pub fn dof_count(&self) -> usize {
        self.mesh.dof_count()
    }

    /// Per line of the mesh, the fraction of φᵀMφ carried by its DOFs (they
    /// sum to 1; no element couples the mass of two lines, so the shares
    /// split φᵀMφ exactly). All zero for φ = 0.
    pub fn line_shares(&self, phi: faer::ColRef<'_, f64>) -> Vec<f64> {
        let (col_ptr, rows) = (
            self.mass.symbolic().col_ptr(),
            self.mass.symbolic().row_idx(),
        );
        let values = self.mass.val();
        let mut shares = vec![0.0; self.mesh.lines.len()];
        let mut line = 0;
        for j in 0..self.dof_count() {
            while !self.mesh.lines[line].dofs.contains(&j) {
                line += 1;
            }
            let m_phi: f64 = (col_ptr[j]..col_ptr[j + 1])
                .map(|k| values[k] * phi[rows[k]])
                .sum();
            shares[line] += phi[j] * m_phi;
        }
        let total: f64 = shares.iter().sum();
        if total > 0.0 {
            shares.iter_mut().for_each(|s| *s /= total);
        }
        shares
    }

    /// The matrices as the integrators take them (values copied, one shared
    /// pattern).
    pub fn structure(&self) -> Structure {
        let damping = &self.structural_damping;
        let modal = damping.modal.as_ref().map_or_else(
            || RowBlock::empty(self.dof_count()),
            |m| RowBlock::from_mat(m.factor.as_ref()),
        );
        Structure::on(
            self.symbolic.clone(),
            self.mass.val().to_vec(),
            self.damping.val().to_vec(),
            self.stiffness.val().to_vec(),
            self.lowrank.clone(),
        )
        .with_damping_terms(damping.rayleigh.beta, modal)
        .with_element_dashpots(self.element_damping.iter().any(|c| *c != 0.0))
    }
}
