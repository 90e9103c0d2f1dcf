//! The solvers' [`Layout`] of a mesh: every translation of a suspension-clamp
//! node is a separator, and the chain stride is the number of DOFs of an
//! interior node. A clamp's twist is not: it mixes no families, and as a
//! separator, eliminated after the span to its right, its row would fill
//! along that span's whole twist chain (K_eff's twist chain is stiffness
//! dominated, 2GJ/l against a few N·m of polar inertia at dt 0.02 s, so its
//! fill decays by only about 0.7 per node): left in place it is one more
//! link of the chain (`benches/README.md`, issue 21).

use crate::linalg::Layout;
use crate::mesh::{DofKind, Mesh, NodeKind};

/// The layout of `mesh`'s DOF numbering. Interior nodes with different
/// numbers of DOFs give no stride (the solvers' general paths).
pub fn of_mesh(mesh: &Mesh) -> Layout {
    let dofs = &mesh.dofs;
    let kind = |i: usize| mesh.nodes[dofs.node(i)].kind;
    let separators = (0..dofs.len())
        .filter(|&i| matches!(kind(i), NodeKind::Clamp { .. }) && dofs.kind(i) != DofKind::Twist);
    // DOFs per interior node, counted node by node (numbering is node-major).
    let mut per_node: Vec<usize> = Vec::new();
    let mut last = None;
    for i in (0..dofs.len()).filter(|&i| kind(i) == NodeKind::Interior) {
        let node = dofs.node(i);
        if last == Some(node) {
            *per_node.last_mut().expect("counted") += 1;
        } else {
            per_node.push(1);
            last = Some(node);
        }
    }
    let stride = per_node
        .first()
        .copied()
        .filter(|&s| per_node.iter().all(|&c| c == s));
    Layout::new(dofs.len(), separators, stride)
}

#[cfg(test)]
mod tests {
    use crate::assemble::LinearModel;
    use crate::model::Section;

    #[test]
    fn clamp_dofs_are_the_separators_and_interior_nodes_give_the_stride() {
        let path = std::path::Path::new("meshes/three-span-section.toml");
        let section = Section::from_file(path).unwrap();
        let state = crate::statics::solve(&section).unwrap();
        let model = LinearModel::new(&section, &state);
        let layout = super::of_mesh(&model.mesh);
        let separators: Vec<usize> = (0..layout.len())
            .filter(|&i| layout.is_separator(i))
            .collect();
        // 100 elements per span: 99 interior nodes of [v, w], then a clamp
        // of [u, w], twice.
        assert_eq!(separators, vec![198, 199, 398, 399]);
        assert_eq!(layout.chain_stride(), Some(2));
    }
}
