//! From the finite-element model to the plain data the result files take:
//! DOF vectors to nodal (x, y, z) vectors, the mesh, static and modal tables.

use crate::assemble::LinearModel;
use crate::mesh::{DofKind, Mesh};
use crate::modal::Modes;
use crate::model::Section;
use crate::output::{CaseInfo, DofMap, MeshData, ModesData, ParamValue, ResultsHeader, Series};
use crate::statics::StaticState;
use std::path::Path;

type Vec3 = [f64; 3];

/// Maps DOF vectors to nodal displacement vectors (and nodal twists),
/// allocation-free.
#[derive(Debug, Clone)]
pub struct NodalMap {
    /// Per node, its DOFs and their global directions.
    nodes: Vec<Vec<(usize, Vec3)>>,
    /// (node, DOF) of every twist DOF; empty without torsion.
    twist: Vec<(usize, usize)>,
}

impl NodalMap {
    pub fn new(mesh: &Mesh) -> Self {
        let nodes = (0..mesh.nodes.len())
            .map(|k| mesh.dofs.with_directions(k).collect())
            .collect();
        let twist = mesh.dofs.of_kind(DofKind::Twist).collect();
        Self { nodes, twist }
    }

    /// Whether the mesh has twist DOFs.
    pub fn has_twist(&self) -> bool {
        !self.twist.is_empty()
    }

    /// Writes the twist (rad) of every node for the DOF vector `q`, 0 at a
    /// node without a twist DOF.
    pub fn twist_into(&self, q: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for &(node, d) in &self.twist {
            out[node] = q[d];
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the mesh has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Writes the (x, y, z) vector of every node for the DOF vector `q`.
    pub fn nodal_into(&self, q: &[f64], out: &mut [Vec3]) {
        for (o, dofs) in out.iter_mut().zip(&self.nodes) {
            *o = [0.0; 3];
            for (d, dir) in dofs {
                for c in 0..3 {
                    o[c] += q[*d] * dir[c];
                }
            }
        }
    }
}

/// The mesh at the static state, with the DOF map (its `twist` column
/// only for a mesh with twist DOFs).
pub fn mesh_data(mesh: &Mesh) -> MeshData {
    let translations = [DofKind::InPlane, DofKind::Longitudinal, DofKind::OutOfPlane];
    let twist = mesh
        .dofs
        .of_kind(DofKind::Twist)
        .next()
        .map(|_| DofKind::Twist);
    let kinds: Vec<DofKind> = translations.into_iter().chain(twist).collect();
    MeshData {
        nodes: mesh.nodes.iter().map(|n| [n.x, n.y, n.z]).collect(),
        elements: mesh.cables.iter().map(|e| e.nodes).collect(),
        node_span: mesh.nodes.iter().map(|n| n.span).collect(),
        element_span: mesh.cables.iter().map(|e| e.span).collect(),
        dofs: DofMap {
            names: kinds.iter().map(|k| k.name().to_string()).collect(),
            equations: (0..mesh.nodes.len())
                .map(|k| {
                    kinds
                        .iter()
                        .map(|kind| mesh.dofs.dof(k, *kind).map_or(-1, |d| d as i64))
                        .collect()
                })
                .collect(),
        },
    }
}

/// Per-span and per-support static results.
pub fn static_series(state: &StaticState) -> Vec<Series> {
    let spans = &state.spans;
    let per_span = |f: &dyn Fn(&crate::statics::SpanState) -> f64| spans.iter().map(f).collect();
    vec![
        Series::new(
            "horizontal_tension",
            "N",
            "tension component along the span plane's horizontal, per span",
            per_span(&|s| s.catenary.horizontal),
        ),
        Series::new(
            "sag",
            "m",
            "mid-span sag in the span's plane, per span",
            per_span(&|s| s.sag()),
        ),
        Series::new(
            "max_tension",
            "N",
            "largest static tension (at an end), per span",
            per_span(&|s| s.max_tension().0),
        ),
        Series::new(
            "unstretched_length",
            "m",
            "unstretched length, per span",
            per_span(&|s| s.catenary.unstretched_length),
        ),
        Series::new(
            "swing_angle",
            "rad",
            "tilt of the span's plane from vertical by the mean wind, per span",
            per_span(&|s| s.swing_angle()),
        ),
        Series::new(
            "string_swing",
            "m",
            "longitudinal offset of each support's clamp from below its hinge (+x), per support",
            state.supports.iter().map(|s| s.swing).collect(),
        ),
        Series::new(
            "string_swing_transverse",
            "m",
            "transverse offset of each support's clamp from below its hinge (+y), per support",
            state.supports.iter().map(|s| s.swing_transverse).collect(),
        ),
    ]
}

/// Frequencies, families and nodal shapes of the modes (M-orthonormal
/// shapes, so in m·√kg⁻¹ … written as the solver returns them).
pub fn modes_data(model: &LinearModel, modes: &Modes) -> ModesData {
    let map = NodalMap::new(&model.mesh);
    let n = model.dof_count();
    let mut q = vec![0.0; n];
    let mut nodal = vec![[0.0; 3]; map.len()];
    let mut twist = Vec::new();
    let shapes = (0..modes.modes.len())
        .map(|i| {
            let col = modes.shapes.col(i);
            for (d, qd) in q.iter_mut().enumerate() {
                *qd = col[d];
            }
            map.nodal_into(&q, &mut nodal);
            if map.has_twist() {
                let mut t = vec![0.0; map.len()];
                map.twist_into(&q, &mut t);
                twist.push(t);
            }
            nodal.clone()
        })
        .collect();
    ModesData {
        omega: modes.modes.iter().map(|m| m.omega).collect(),
        family: modes
            .modes
            .iter()
            .map(|m| format!("{} {}", m.family.name(), m.symmetry.name()))
            .collect(),
        shapes,
        twist,
    }
}

/// The parsed case parameters stored as attributes of `/case`.
pub fn case_parameters(section: &Section) -> Vec<(String, ParamValue)> {
    use ParamValue::{Integer, Number, Text};
    let mut p = vec![
        ("gravity".into(), Number(section.gravity)),
        (
            "conductor.diameter".into(),
            Number(section.conductor.diameter),
        ),
        (
            "conductor.mass_per_length".into(),
            Number(section.conductor.mass_per_length),
        ),
        ("conductor.ea".into(), Number(section.conductor.ea)),
        (
            "mesh.elements_per_span".into(),
            Integer(section.elements_per_span as i64),
        ),
        ("damping.ratio".into(), Number(section.damping_ratio)),
        ("spans".into(), Integer(section.span_count() as i64)),
    ];
    if let Some(s) = &section.solver {
        p.push(("solver.scheme".into(), Text(s.scheme.name().into())));
        if let Some(dt) = s.dt {
            p.push(("solver.dt".into(), Number(dt)));
        }
        p.push(("solver.duration".into(), Number(s.duration)));
    }
    if let Some(w) = &section.wind {
        p.push(("wind.speed".into(), Number(w.speed)));
        p.push((
            "wind.incidence_deg".into(),
            Number(w.incidence.to_degrees()),
        ));
        p.push(("wind.air_density".into(), Number(w.air_density)));
    }
    if let Some(ice) = &section.ice {
        p.push(("ice.mass_per_length".into(), Number(ice.mass_per_length)));
        p.push(("ice.diameter".into(), Number(ice.diameter)));
        p.push(("ice.angle_deg".into(), Number(ice.angle.to_degrees())));
    }
    p
}

/// Everything a result file holds besides a transient: the case, the mesh,
/// the static state and the modes.
pub fn results_header(
    section: &Section,
    source: &Path,
    state: &StaticState,
    model: &LinearModel,
    modes: &Modes,
) -> ResultsHeader {
    ResultsHeader {
        case: CaseInfo {
            title: section.title.clone(),
            source: source.display().to_string(),
            text: section.source.clone(),
            parameters: case_parameters(section),
        },
        mesh: mesh_data(&model.mesh),
        statics: static_series(state),
        modes: Some(modes_data(model, modes)),
        stability: None,
        den_hartog: None,
    }
}
