//! What the fast solvers are told about the DOF numbering, instead of
//! inferring it: which DOFs separate the chains of neighbouring spans (every
//! DOF of a suspension clamp, whose swing couples the families) and the
//! offset between a DOF and the same DOF of the next node inside a span
//! (the DOFs per interior node). Built from the mesh by
//! [`crate::assemble::layout::of_mesh`]; a third DOF per node changes the
//! stride, not the solvers.

/// The separators and chain stride of a DOF numbering.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// Per DOF, whether it is a separator.
    separator: Vec<bool>,
    /// DOFs per interior node, if every interior node has the same number.
    chain_stride: Option<usize>,
}

impl Layout {
    /// `n` DOFs of which `separators` are separators, interior nodes of
    /// `chain_stride` DOFs each (`None`: no uniform stride, the solvers take
    /// their general paths).
    ///
    /// # Panics
    /// If a separator is not below `n` or the stride is zero.
    pub fn new(
        n: usize,
        separators: impl IntoIterator<Item = usize>,
        chain_stride: Option<usize>,
    ) -> Self {
        assert_ne!(chain_stride, Some(0), "a chain stride of zero");
        let mut separator = vec![false; n];
        for i in separators {
            separator[i] = true;
        }
        Self {
            separator,
            chain_stride,
        }
    }

    /// `n` DOFs without separators or chains (the general paths).
    pub fn unstructured(n: usize) -> Self {
        Self::new(n, [], None)
    }

    /// Number of DOFs.
    pub fn len(&self) -> usize {
        self.separator.len()
    }

    /// Whether there are no DOFs.
    pub fn is_empty(&self) -> bool {
        self.separator.is_empty()
    }

    /// Whether DOF `i` is a separator.
    pub fn is_separator(&self, i: usize) -> bool {
        self.separator[i]
    }

    /// DOFs per interior node, if uniform.
    pub fn chain_stride(&self) -> Option<usize> {
        self.chain_stride
    }
}
