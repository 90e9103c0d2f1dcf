//! Degrees of freedom: what each one means and where it sits in the global
//! vectors. Numbering is node-major (all DOFs of node 0, then node 1, ...), so
//! the sparse matrices of a chain of cable elements stay banded.

use serde::Serialize;

/// What a degree of freedom measures (all translations in m).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum DofKind {
    /// In-plane displacement v of an interior node, along the unit normal to
    /// its span's chord in the span's plane (pointing up; the plane is
    /// vertical without wind).
    InPlane,
    /// Longitudinal swing u of a suspension clamp, perpendicular to its string
    /// and nearest +x (horizontal for a vertical string).
    Longitudinal,
    /// Out-of-plane displacement w: along the span plane's normal at interior
    /// nodes, perpendicular to string and u at a clamp (+y, downwind, without
    /// wind).
    OutOfPlane,
    /// Twist ϑ (rad) of the conductor about the line's +x (counter-clockwise
    /// looking from +x towards the origin: +y turns towards +z), at interior
    /// nodes and at the clamps that let it run on (issue 21). A rotation: its
    /// [`DofMap::direction`] is zero (it moves its node nowhere).
    Twist,
}

/// The families a mode can belong to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// Motion in the spans' planes (v and u).
    InPlane,
    /// Motion across them (w).
    OutOfPlane,
    /// Twist about the line (ϑ).
    Torsional,
}

impl Family {
    /// 0 in-plane, 1 out-of-plane, 2 torsional: the index of per-family
    /// arrays.
    pub fn index(self) -> usize {
        match self {
            Family::InPlane => 0,
            Family::OutOfPlane => 1,
            Family::Torsional => 2,
        }
    }

    /// The name used in tables and files (as serialised).
    pub fn name(self) -> &'static str {
        match self {
            Family::InPlane => "in-plane",
            Family::OutOfPlane => "out-of-plane",
            Family::Torsional => "torsional",
        }
    }
}

impl DofKind {
    /// The family the DOF belongs to.
    pub fn family(self) -> Family {
        match self {
            DofKind::InPlane | DofKind::Longitudinal => Family::InPlane,
            DofKind::OutOfPlane => Family::OutOfPlane,
            DofKind::Twist => Family::Torsional,
        }
    }

    /// Name used in `dofs.csv`.
    pub fn name(self) -> &'static str {
        match self {
            DofKind::InPlane => "in-plane",
            DofKind::Longitudinal => "longitudinal",
            DofKind::OutOfPlane => "out-of-plane",
            DofKind::Twist => "twist",
        }
    }
}

/// Node-major DOF numbering: the DOFs of node `k` are
/// `first[k]..first[k + 1]`, in the order of their kinds, each with the
/// unit vector (global x, y, z) along which it moves its node.
#[derive(Debug, Clone, PartialEq)]
pub struct DofMap {
    first: Vec<usize>,
    kinds: Vec<DofKind>,
    nodes: Vec<usize>,
    directions: Vec<[f64; 3]>,
}

impl DofMap {
    /// Numbers the DOFs of nodes whose kinds are listed in order.
    pub fn new<'a>(node_kinds: impl IntoIterator<Item = &'a [DofKind]>) -> Self {
        let mut first = vec![0];
        let mut kinds = Vec::new();
        let mut nodes = Vec::new();
        for (node, node_kinds) in node_kinds.into_iter().enumerate() {
            kinds.extend_from_slice(node_kinds);
            nodes.extend(std::iter::repeat_n(node, node_kinds.len()));
            first.push(kinds.len());
        }
        Self {
            directions: vec![[0.0; 3]; kinds.len()],
            first,
            kinds,
            nodes,
        }
    }

    /// Appends `other`'s nodes and DOFs after this map's, their directions
    /// kept (a line's wires numbered one after the other).
    pub(super) fn append(&mut self, other: &DofMap) {
        let (nodes, dofs) = (self.first.len() - 1, self.len());
        self.first.extend(other.first[1..].iter().map(|f| f + dofs));
        self.kinds.extend_from_slice(&other.kinds);
        self.nodes.extend(other.nodes.iter().map(|k| k + nodes));
        self.directions.extend_from_slice(&other.directions);
    }

    /// Sets the direction of global DOF `i` (a unit vector, global x, y, z).
    pub(super) fn set_direction(&mut self, i: usize, direction: [f64; 3]) {
        self.directions[i] = direction;
    }

    /// The unit vector (global x, y, z) along which global DOF `i` moves
    /// its node, at the static state the mesh was built for (zero for a
    /// twist, which moves no node).
    pub fn direction(&self, i: usize) -> [f64; 3] {
        self.directions[i]
    }

    /// The global DOFs of `node` with their directions.
    pub fn with_directions(&self, node: usize) -> impl Iterator<Item = (usize, [f64; 3])> + '_ {
        self.of_node(node).map(|i| (i, self.directions[i]))
    }

    /// The global DOFs of `node`, in numbering order.
    pub fn of_node(&self, node: usize) -> std::ops::Range<usize> {
        self.first[node]..self.first[node + 1]
    }

    /// Total number of DOFs.
    pub fn len(&self) -> usize {
        self.kinds.len()
    }

    /// True if no node has a DOF.
    pub fn is_empty(&self) -> bool {
        self.kinds.is_empty()
    }

    /// Global index of the DOF of `kind` at `node`, if the node has one.
    pub fn dof(&self, node: usize, kind: DofKind) -> Option<usize> {
        self.of_node(node).find(|&i| self.kinds[i] == kind)
    }

    /// (node, global DOF) of every DOF of `kind`, in numbering order.
    pub fn of_kind(&self, kind: DofKind) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.len())
            .filter(move |&i| self.kinds[i] == kind)
            .map(|i| (self.nodes[i], i))
    }

    /// The kind of global DOF `i`.
    pub fn kind(&self, i: usize) -> DofKind {
        self.kinds[i]
    }

    /// The node of global DOF `i`.
    pub fn node(&self, i: usize) -> usize {
        self.nodes[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_major_numbering_skips_nodes_without_dofs() {
        let fixed: &[DofKind] = &[];
        let interior: &[DofKind] = &[DofKind::InPlane, DofKind::OutOfPlane];
        let clamp: &[DofKind] = &[DofKind::Longitudinal, DofKind::OutOfPlane];
        let map = DofMap::new([fixed, interior, clamp, interior, fixed]);
        assert_eq!(map.len(), 6);
        assert_eq!(map.dof(0, DofKind::InPlane), None);
        assert_eq!(map.dof(1, DofKind::OutOfPlane), Some(1));
        assert_eq!(map.dof(2, DofKind::Longitudinal), Some(2));
        assert_eq!(map.dof(2, DofKind::InPlane), None);
        assert_eq!((map.node(5), map.kind(5)), (3, DofKind::OutOfPlane));
        assert_eq!(map.kind(2).family(), Family::InPlane);
    }

    #[test]
    fn an_appended_map_numbers_its_nodes_and_dofs_after_the_first() {
        let fixed: &[DofKind] = &[];
        let interior: &[DofKind] = &[DofKind::InPlane, DofKind::OutOfPlane];
        let mut map = DofMap::new([fixed, interior, fixed]);
        let mut second = DofMap::new([fixed, interior, interior, fixed]);
        second.set_direction(3, [0.0, 1.0, 0.0]);
        map.append(&second);
        assert_eq!(map.len(), 6);
        assert_eq!(map.of_node(3), 2..2);
        assert_eq!(map.of_node(5), 4..6);
        assert_eq!(map.dof(5, DofKind::OutOfPlane), Some(5));
        assert_eq!((map.node(5), map.kind(5)), (5, DofKind::OutOfPlane));
        assert_eq!(map.direction(5), [0.0, 1.0, 0.0]);
    }
}
