//! Support reactions: the force (N, global x, y, z) that the conductor system
//! exerts on each support, static plus the dynamic part of the linear model.
//!
//! The static reaction is the catenaries' pull at the ends of the spans
//! meeting there, `to_global(H, −V_left)` at a left end and
//! `to_global(−H, −V_right)` at a right end, plus, at a suspension support,
//! the string's weight (0, 0, −m_s g).
//!
//! The dynamic part is the force the finite-element model transmits to the
//! support node with its constrained DOFs kept. Per cable element attached
//! to the support node s (other node o), in the element's components on its
//! span's (e_n, e_y), c_k the components of node k's displacement:
//!
//!   g = (T/l)(c_s − c_o) + β (T/l)(ċ_s − ċ_o) + (mΔL0/12)(5 c̈_s + c̈_o)
//!       + (mΔL0/12)(5 u_s + u_o)
//!
//! (with the lumped mass (mΔL0/12)(6 u_s) and (mΔL0/12)(6 c̈_s)),
//!
//! the row of K_e q + C_e v + M_e a at node s for the damping
//! C = α M + β (K_sparse + U Uᵀ) + M Φ diag(c) Φᵀ M
//! ([`crate::assemble::damping`]): its mass-proportional parts act as M
//! times the velocity field u = α v + Φ diag(c) Φᵀ M v, a damping to ground
//! like α M (the modal term is M times a filtered velocity); the element
//! pushes the node with −(g_n e_n + g_y e_y). The span's additional chord
//! tension h* + β ḣ* (elastic and the span term's damping) pulls the left
//! end with h* (e_c + s_1 e_n) and the right
//! end with −h* (e_c + s_N e_n), s_1, s_N the slopes of the end elements
//! relative to the chord: the tension increment along the end element. The
//! aerodynamic load's consistent share at the node acts on it as well. A
//! dead-end carries all of that; a suspension string (rigid, mass m_s,
//! hinged at the crossarm) carries it plus its weight less its inertia,
//! −m_s a_clamp / 2 (the string's centre moves half as much as the clamp).
//! Each adjoining span's longitudinal inertia pushes the node with
//! −(m L0 / 6)(2 (ü*_s + u*_s) + ü*_o + u*_o) e_c (its row of M times the
//! acceleration and u; lumped −(m L0 / 2)(ü*_s + u*_s) e_c), u* the
//! chord-wise components of this end s and the other o.
//!
//! The modal term's share is linear in the modal velocities η̇ = Φᵀ M v:
//! per support and mode a fixed force, set up once, so a sample costs
//! 2 · n · N flops for it.
//!
//! Linearised: the element tension's change of direction (geometric
//! stiffness), the tension increment uniform along the chord (the
//! chord-wise motion linear between the span ends), the string's
//! centripetal acceleration dropped; the static pulls keep their global
//! directions.

use crate::assemble::LinearModel;
use crate::element::{Element, Matrix};
use crate::integrate::{Forcing, Structure};
use crate::linalg::ColumnBlocks;
use crate::linalg::SpdSolver;
use crate::model::{Section, SupportKind};
use crate::statics::StaticState;
use faer::Mat;
use std::sync::Arc;

type Vec3 = [f64; 3];

fn add(r: &mut Vec3, f: Vec3) {
    for c in 0..3 {
        r[c] += f[c];
    }
}

/// What acts on one support.
#[derive(Debug, Clone)]
struct SupportTerms {
    node: usize,
    /// The elements acting on the node (its cables, the spans'
    /// longitudinal inertia, attachments on its elements), asked for their
    /// forces on it.
    elements: Vec<Arc<dyn Element>>,
    /// Per adjoining span j, the force per unit h*_j on the node (1/1).
    stretch: Vec<(usize, Vec3)>,
    /// kg, string mass (0 at a dead-end).
    string_mass: f64,
    /// The clamp's DOFs and their directions (none at a dead-end).
    clamp: Vec<(usize, Vec3)>,
    /// N per unit of (Wᵀ v)_i, per column i of the modal damping's W =
    /// M Φ diag(√c): the mass rows above times √c_i φ_i.
    modal: Vec<Vec3>,
}

impl SupportTerms {
    /// N, the force of the elements' `matrix` rows at the node times `x`.
    fn rows(&self, matrix: Matrix, x: &[f64]) -> Vec3 {
        let mut r = [0.0; 3];
        for e in &self.elements {
            if let Some(f) = e.node_force(matrix, self.node, x) {
                add(&mut r, f);
            }
        }
        r
    }
}

/// The reactions of every support of a model, allocation-free per sample.
#[derive(Debug, Clone)]
pub struct SupportReactions {
    supports: Vec<SupportTerms>,
    /// N, static reaction (x, y, z) of each support.
    pub statics: Vec<Vec3>,
    /// `"dead-end"` or `"suspension"`, per support.
    pub kinds: Vec<&'static str>,
    /// 1/s and s, α and β of the damping.
    alpha: f64,
    beta: f64,
    /// The span factor U and, per span, √(EA/L_e): h*_j = √(EA/L_e) U_jᵀ q.
    lowrank: ColumnBlocks,
    stretch_scale: Vec<f64>,
    /// W of the modal damping (n × N, by columns).
    modal: Mat<f64>,
}

impl SupportReactions {
    /// The reaction terms of `model`, meshed from `section` about `state`.
    ///
    /// # Panics
    /// If the model does not belong to the section and state.
    pub fn new(section: &Section, state: &StaticState, model: &LinearModel) -> Self {
        Self::of_wires(&[(section, state)], model)
    }

    /// The reaction terms of `model`, the mesh of a line whose wires (in
    /// its order) are meshed from `wires`' sections about their states
    /// (issue 23): every wire's supports in turn, wire after wire.
    ///
    /// # Panics
    /// If the model does not belong to the wires.
    pub fn of_wires(wires: &[(&Section, &StaticState)], model: &LinearModel) -> Self {
        let mesh = &model.mesh;
        let count: usize = wires.iter().map(|(s, _)| s.supports.len()).sum();
        let mut supports = Vec::with_capacity(count);
        let mut statics = Vec::with_capacity(count);
        let mut kinds = Vec::with_capacity(count);
        let attached = |node: usize| -> Vec<Arc<dyn Element>> {
            // The cables and spans touching the node, copied into shared
            // elements (only those: a section has many cables).
            let touches = |e: &dyn Element| e.nodes().contains(&node);
            let cables = (mesh.cables.iter())
                .filter(|e| touches(*e))
                .map(|e| Arc::new(*e) as Arc<dyn Element>);
            let longitudinal = (mesh.longitudinal.iter())
                .filter(|e| touches(*e))
                .map(|e| Arc::new(*e) as Arc<dyn Element>);
            let attachments = (mesh.attachments.iter()).filter(|e| touches(e.as_ref()));
            cables
                .chain(longitudinal)
                .chain(attachments.cloned())
                .collect()
        };
        for (w, (section, state)) in wires.iter().enumerate() {
            let first = mesh.line(w).spans.start;
            let spans = state.spans.len();
            assert!(section.supports.len() == spans + 1 && mesh.line(w).spans.len() == spans);
            for (i, support) in section.supports.iter().enumerate() {
                let node = if i < spans {
                    mesh.spans[first + i].nodes.start
                } else {
                    mesh.spans[first + i - 1].nodes.end - 1
                };
                let mut stretch = Vec::new();
                let mut pull = [0.0; 3];
                // The span to the left ends here, the span to the right starts here.
                for (j, end) in [(i.wrapping_sub(1), 1), (i, 0)] {
                    if j >= spans {
                        continue;
                    }
                    let span = &mesh.spans[first + j];
                    let e = if end == 1 {
                        span.elements.end - 1
                    } else {
                        span.elements.start
                    };
                    let element = &mesh.cables[e];
                    assert_eq!(element.nodes[end], node);
                    let sign = if end == 0 { 1.0 } else { -1.0 };
                    let s = element.cable.slope;
                    stretch.push((
                        first + j,
                        [0, 1, 2].map(|c| sign * (span.chord[c] + s * span.in_plane[c])),
                    ));
                    let st = &state.spans[j];
                    let cat = &st.catenary;
                    let p = if end == 0 {
                        st.plane.to_global(cat.horizontal, -cat.vertical_left)
                    } else {
                        st.plane.to_global(-cat.horizontal, -cat.vertical_right())
                    };
                    add(&mut pull, p);
                }
                let (string_mass, kind) = match support.kind {
                    SupportKind::DeadEnd => (0.0, "dead-end"),
                    SupportKind::Suspension { mass, .. } => (mass, "suspension"),
                };
                pull[2] -= string_mass * section.gravity;
                for (p, d) in pull.iter_mut().zip(section.string_drag(i)) {
                    *p += d;
                }
                let clamp = mesh.dofs.with_directions(node).collect();
                supports.push(SupportTerms {
                    node,
                    elements: attached(node),
                    stretch,
                    string_mass,
                    clamp,
                    modal: Vec::new(),
                });
                statics.push(pull);
                kinds.push(kind);
            }
        }
        let damping = &model.structural_damping;
        let modal = match &damping.modal {
            Some(term) => {
                for s in &mut supports {
                    s.modal = (0..term.coefficients.len())
                        .map(|i| {
                            let c = term.coefficients[i].sqrt();
                            let field: Vec<f64> =
                                term.shapes.col(i).iter().map(|x| c * x).collect();
                            s.rows(Matrix::Mass, &field)
                        })
                        .collect();
                }
                term.factor.clone()
            }
            None => Mat::zeros(model.dof_count(), 0),
        };
        Self {
            supports,
            statics,
            kinds,
            alpha: damping.rayleigh.alpha,
            beta: damping.rayleigh.beta,
            lowrank: model.lowrank.clone(),
            stretch_scale: mesh
                .spans
                .iter()
                .map(|s| (s.ea / s.effective_length).sqrt())
                .collect(),
            modal,
        }
    }

    /// Number of supports.
    pub fn len(&self) -> usize {
        self.supports.len()
    }

    /// Whether there are no supports.
    pub fn is_empty(&self) -> bool {
        self.supports.is_empty()
    }

    /// The global node of each support.
    pub fn nodes(&self) -> impl Iterator<Item = usize> + '_ {
        self.supports.iter().map(|s| s.node)
    }

    /// Writes the dynamic reaction (N) of every support into `out` for DOF
    /// displacements `q` (m), velocities `v` (m/s), accelerations `a`
    /// (m/s²), additional chord tensions `h` (N, per span, elastic: the
    /// damping's share β ḣ* is added here) and the external loads on the
    /// conductor at each support node `loads` (N, global; the aerodynamic
    /// load's consistent share there). Allocates nothing.
    ///
    /// # Panics
    /// If `loads` or `out` do not have one entry per support.
    pub fn dynamic_into(
        &self,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        h: &[f64],
        loads: &[Vec3],
        out: &mut [Vec3],
    ) {
        assert!(loads.len() == self.len() && out.len() == self.len());
        for ((s, r), load) in self.supports.iter().zip(out.iter_mut()).zip(loads) {
            *r = *load;
            let (kq, kv) = (s.rows(Matrix::Stiffness, q), s.rows(Matrix::Stiffness, v));
            let (ma, mv) = (s.rows(Matrix::Mass, a), s.rows(Matrix::Mass, v));
            add(r, s.rows(Matrix::Damping, v));
            for c in 0..3 {
                r[c] += kq[c] + self.beta * kv[c] + ma[c] + self.alpha * mv[c];
            }
            for &(j, dir) in &s.stretch {
                let rate = if self.beta == 0.0 {
                    0.0
                } else {
                    self.beta * self.stretch_scale[j] * self.lowrank.col_dot(j, v)
                };
                for c in 0..3 {
                    r[c] += (h[j] + rate) * dir[c];
                }
            }
            for &(d, dir) in &s.clamp {
                for c in 0..3 {
                    r[c] -= 0.5 * s.string_mass * a[d] * dir[c];
                }
            }
        }
        // The modal damping's share: per mode, a fixed force per unit of
        // (Wᵀ v)_i.
        for i in 0..self.modal.ncols() {
            let column = self
                .modal
                .col(i)
                .try_as_col_major()
                .expect("contiguous column");
            let rate: f64 = column.as_slice().iter().zip(v).map(|(w, v)| w * v).sum();
            for (s, r) in self.supports.iter().zip(out.iter_mut()) {
                for (r, f) in r.iter_mut().zip(s.modal[i]) {
                    *r += rate * f;
                }
            }
        }
    }

    /// Adds the static reaction of every support to `out` (a dynamic
    /// reaction from [`Self::dynamic_into`]), giving the total.
    ///
    /// # Panics
    /// If `out` does not have one entry per support.
    pub fn add_static(&self, out: &mut [Vec3]) {
        assert_eq!(out.len(), self.len());
        for (r, s) in out.iter_mut().zip(&self.statics) {
            for c in 0..3 {
                r[c] += s[c];
            }
        }
    }
}

/// The acceleration that satisfies the equation of motion at a state,
/// a = M⁻¹ (F(t, q, v) − C v − K q), for any integrator (RK4 keeps none,
/// HHT's satisfies the weighted equation). One load evaluation and one
/// banded solve; allocation-free.
#[derive(Debug)]
pub struct Accelerations {
    /// Shared with the stepper (`Arc`).
    structure: Arc<Structure>,
    mass: SpdSolver,
    force: Vec<f64>,
    internal: Vec<f64>,
    scratch: Vec<f64>,
    /// m/s², the latest acceleration.
    pub a: Vec<f64>,
}

impl Accelerations {
    /// Factorises the mass matrix of `structure` (pass the stepper's, to
    /// share one copy).
    ///
    /// # Errors
    /// [`crate::error::SolveError`] if M is not positive definite.
    pub fn new(structure: impl Into<Arc<Structure>>) -> Result<Self, crate::error::SolveError> {
        let structure: Arc<Structure> = structure.into();
        let n = structure.len();
        let mass = structure.mass_solver()?;
        Ok(Self {
            mass,
            force: vec![0.0; n],
            internal: vec![0.0; n],
            scratch: vec![0.0; structure.scratch_len()],
            a: vec![0.0; n],
            structure,
        })
    }

    /// Computes [`Self::a`] at (t, q, v) under `forcing` (which is
    /// evaluated there, so its per-node state is that of this sample).
    pub fn solve<F: Forcing>(&mut self, forcing: &mut F, t: f64, q: &[f64], v: &[f64]) -> &[f64] {
        forcing.force(t, q, v, &mut self.force);
        self.structure
            .internal_force(q, v, &mut self.scratch, &mut self.internal);
        for ((a, f), r) in self.a.iter_mut().zip(&self.force).zip(&self.internal) {
            *a = f - r;
        }
        self.mass.solve_vec(&mut self.a);
        &self.a
    }
}
