//! The static state of a bundle modelled as its subconductors (issue 24,
//! docs/bundles.md § Statics in wind): the subconductors' own mean wind
//! loads differ (a leeward one sits in the wake, each reads its own table),
//! and the spacers hold them together.
//!
//! 1. **The bundle as a whole.** Every subconductor hangs as an elastic
//!    catenary under the mean of the subconductors' span loads (weight,
//!    drag and lift at rest), so the bundle swings and sags as one: the
//!    catenaries are the same, offset, and the spacers carry nothing yet.
//!    This is the equivalent model's swing and sag (n times the load on n
//!    times the mass, EA and tension).
//! 2. **What the spacers carry.** What is left of each subconductor's own
//!    load, F_s(ϑ_s) − F̄ (its force at rest at its twist ϑ_s less the
//!    mean the catenaries carry, and its own moment), acts on the joined
//!    line's linear model about those catenaries (cables, twist, Irvine's
//!    stretch, the spacers' penalty links: K = K_band + U Uᵀ):
//!    K q = F(q), consistent nodal loads of linear densities. The load
//!    depends on q through the twists (the angle of attack θ + β − ϑ_s), so
//!    Newton solves it (Jacobian K − ∂F/∂q, the twist columns by central
//!    differences), by continuation in the load from q = 0 as the single
//!    conductor's static twist ([`crate::statics::twist`]).
//!
//! The result: each subconductor's static state is its catenary with the
//! twist q gives it (its aerodynamic load and the linearisation read it);
//! the spacers' loads are k e of their links at q. The displacement q
//! itself (the bundle's turn r ϑ and the subconductors' small moves against
//! each other, mm to cm) stays out of the geometry and the tensions, as the
//! single conductor's static twist does: first order in q.
//!
//! It lives above `assemble` (it solves on the joined model's stiffness),
//! which `statics` may not import.

use crate::aero::{span_aerodynamics, QuasiSteady};
use crate::assemble::LinearModel;
use crate::element::bundle_spacer::{self, PlacedLink};
use crate::error::{Error, SolveError};
use crate::mesh::{DofKind, Mesh};
use crate::model::line::Line;
use crate::model::subconductors::SubconductorBundle;
use crate::model::Section;
use crate::statics::{self, StaticState};
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::Mat;

/// Newton stops when no DOF moves by more than this (m or rad).
const TOLERANCE: f64 = 1e-10;
/// Newton iterations allowed per load step.
const MAX_ITERATIONS: usize = 40;
/// Largest twist step (rad) of one Newton iteration: a larger one left the
/// branch's basin, and the load step is halved.
const MAX_STEP: f64 = 0.5;
/// Smallest load step (fraction of the differential load).
const MIN_LOAD_STEP: f64 = 1.0 / 4096.0;
/// rad, the central differences' half step on the twist.
const TWIST_STEP: f64 = 1e-7;

/// The load in one spacer link at the static state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpacerLoad {
    /// 1-based spacer, in the order of span and position.
    pub spacer: usize,
    /// 1-based span.
    pub span: usize,
    /// m, the spacer's place along the line (x) from the first tower.
    pub x: f64,
    /// 1-based subconductors a and b the link joins.
    pub between: [usize; 2],
    /// N, the force of the link on a's clamp along the span's in-plane
    /// direction e_n (normal to the chord in the swung span plane, up);
    /// b's clamp takes the opposite.
    pub in_plane: f64,
    /// N, the same along the span's out-of-plane direction e_y (the plane's
    /// normal, downwind without swing).
    pub out_of_plane: f64,
    /// N·m, the moment of the link about +x (counter-clockwise seen from
    /// +x) on b's twist; a's takes the opposite.
    pub moment: f64,
}

/// The static state of a bundle as subconductors.
#[derive(Debug, Clone)]
pub struct BundleStatics {
    /// Each subconductor's state, in the bundle's order.
    pub states: Vec<StaticState>,
    /// Every spacer link's load, spacer by spacer.
    pub spacers: Vec<SpacerLoad>,
    /// m, (x, y, z) per node of a subconductor's mesh (its order along the
    /// line): the bundle axis' displacement from the catenaries of step 1,
    /// the mean of its subconductors' (the spacers' correction; zero
    /// without wind).
    pub axis_shift: Vec<[f64; 3]>,
    /// Newton iterations over all load steps.
    pub iterations: usize,
}

/// The static state of `line`, a bundle as its subconductors, from the
/// reference lengths of its wires.
///
/// # Errors
/// A wire's reference lengths or catenary failing, or the twist with no
/// equilibrium ([`SolveError::TwistDivergence`]).
///
/// # Panics
/// If `line` is not a bundle modelled as its subconductors.
pub fn solve(line: &Line) -> Result<BundleStatics, Error> {
    let bundle = line.bundle.as_ref().expect("a bundle as subconductors");
    let sections: Vec<Section> = line.wires.iter().map(|w| w.section.clone()).collect();
    let lengths = (sections.iter())
        .map(statics::reference_lengths)
        .collect::<Result<Vec<_>, _>>()?;
    solve_at(&sections, &lengths, bundle)
}

/// As [`solve`] for the subconductors `sections` (the bundle's order) with
/// unstretched span `lengths` (m, per subconductor).
///
/// # Errors
/// As [`solve`].
///
/// # Panics
/// If there is not one section and one list of lengths per subconductor.
pub fn solve_at(
    sections: &[Section],
    lengths: &[Vec<f64>],
    bundle: &SubconductorBundle,
) -> Result<BundleStatics, Error> {
    assert!(sections.len() == bundle.count && lengths.len() == bundle.count);
    let models: Option<Vec<Vec<QuasiSteady>>> = (sections.iter())
        .map(|s| {
            let wind = s.wind.as_ref()?;
            Some(
                span_aerodynamics(s)?
                    .iter()
                    .map(|a| a.global(wind))
                    .collect(),
            )
        })
        .collect();
    let Some(models) = models else {
        // Without wind the subconductors' loads are the same: each wire's
        // own statics is the bundle's, and the spacers carry nothing.
        let states = (sections.iter().zip(lengths))
            .map(|(s, l)| statics::solve_at(s, l))
            .collect::<Result<Vec<_>, _>>()?;
        let nodes = states[0].twist.len().max(node_count(&sections[0]));
        return Ok(BundleStatics {
            spacers: unloaded(sections, bundle),
            axis_shift: vec![[0.0; 3]; nodes],
            states,
            iterations: 0,
        });
    };
    let n = bundle.count as f64;
    let own: Vec<Vec<[f64; 2]>> = sections.iter().map(statics::span_loads).collect();
    let mean: Vec<[f64; 2]> = (0..own[0].len())
        .map(|j| {
            let sum = own
                .iter()
                .fold([0.0; 2], |a, l| [a[0] + l[j][0], a[1] + l[j][1]]);
            [sum[0] / n, sum[1] / n]
        })
        .collect();
    let states = (sections.iter().zip(lengths))
        .map(|(s, l)| {
            let twist = vec![
                0.0;
                if s.torsion.is_some() {
                    node_count(s)
                } else {
                    0
                }
            ];
            statics::hung(s, l, &mean, twist)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let wires: Vec<_> = sections.iter().zip(&states).collect();
    let mut mesh = Mesh::of_line(&wires, &[])?;
    let links = bundle_spacer::links(&mesh, bundle);
    mesh.attachments.extend(bundle_spacer::build(&mesh, bundle));
    let model = LinearModel::of_mesh(mesh);
    let problem = Problem::new(&model, &models);
    let (q, iterations) = problem.continuation()?;
    Ok(finish(
        sections,
        bundle,
        &model.mesh,
        &links,
        states,
        &q,
        iterations,
    ))
}

/// Nodes of a section's mesh along the line: dead-ends only.
fn node_count(section: &Section) -> usize {
    section.span_count() * section.elements_per_span + 1
}

/// The load `loads` ([`bundle_spacer::SpacerLink::loads`]) of the link
/// joining `pair` in spacer `spacer` (0-based), with its place.
fn spacer_load(
    sections: &[Section],
    bundle: &SubconductorBundle,
    spacer: usize,
    pair: [usize; 2],
    loads: [f64; 3],
) -> SpacerLoad {
    let s = &bundle.spacers[spacer];
    let supports = &sections[0].supports;
    let (left, right) = (supports[s.span].x, supports[s.span + 1].x);
    SpacerLoad {
        spacer: spacer + 1,
        span: s.span + 1,
        x: left + s.position * (right - left),
        between: [pair[0] + 1, pair[1] + 1],
        in_plane: loads[0],
        out_of_plane: loads[1],
        moment: loads[2],
    }
}

/// Every link's load, zero: the spacers of a bundle without wind.
fn unloaded(sections: &[Section], bundle: &SubconductorBundle) -> Vec<SpacerLoad> {
    (0..bundle.spacers.len())
        .flat_map(|spacer| {
            (bundle_spacer::ring(bundle.count).into_iter())
                .map(move |pair| spacer_load(sections, bundle, spacer, pair, [0.0; 3]))
        })
        .collect()
}

/// The states, spacer loads and axis shift of the solved displacement `q`.
fn finish(
    sections: &[Section],
    bundle: &SubconductorBundle,
    mesh: &Mesh,
    links: &[PlacedLink],
    mut states: Vec<StaticState>,
    q: &[f64],
    iterations: usize,
) -> BundleStatics {
    let nodes = node_count(&sections[0]);
    let mut axis_shift = vec![[0.0; 3]; nodes];
    for (w, state) in states.iter_mut().enumerate() {
        let first = mesh.line(w).nodes.start;
        for (k, shift) in axis_shift.iter_mut().enumerate() {
            for (i, d) in mesh.dofs.with_directions(first + k) {
                for c in 0..3 {
                    shift[c] += q[i] * d[c] / bundle.count as f64;
                }
            }
        }
        for (k, t) in state.twist.iter_mut().enumerate() {
            *t = mesh
                .dofs
                .dof(first + k, DofKind::Twist)
                .map_or(0.0, |i| q[i]);
        }
    }
    let spacers = (links.iter())
        .map(|p| spacer_load(sections, bundle, p.spacer, p.pair, p.link.loads(q)))
        .collect();
    BundleStatics {
        states,
        spacers,
        axis_shift,
        iterations,
    }
}

/// One end of a cable element: its node's translations and twist.
#[derive(Debug, Clone)]
struct End {
    /// (DOF, its unit direction).
    translations: Vec<(usize, [f64; 3])>,
    twist: Option<usize>,
}

/// A cable element's share of the differential load.
#[derive(Debug, Clone)]
struct ElementLoad {
    /// The subconductor's force model on the element's span.
    model: QuasiSteady,
    /// N/m, the mean force at rest (y, z) the catenaries carry.
    mean: [f64; 2],
    /// m, l/6 of the element's (stretched) length.
    sixth: f64,
    ends: [End; 2],
}

impl ElementLoad {
    /// The load density (F_y, F_z, M_x) at twist `twist`, less the mean.
    fn density(&self, twist: f64) -> [f64; 3] {
        let [fy, fz, m] = self.model.mean_load(twist);
        [fy - self.mean[0], fz - self.mean[1], m]
    }

    /// The density's derivative by the twist, by central differences.
    fn slope(&self, twist: f64) -> [f64; 3] {
        let (a, b) = (
            self.density(twist + TWIST_STEP),
            self.density(twist - TWIST_STEP),
        );
        [0, 1, 2].map(|c| (a[c] - b[c]) / (2.0 * TWIST_STEP))
    }

    /// Calls `emit(dof, value)` for the consistent nodal loads of densities
    /// `d` at the two ends (linear between them).
    fn scatter(&self, d: [[f64; 3]; 2], emit: &mut impl FnMut(usize, f64)) {
        for (p, end) in self.ends.iter().enumerate() {
            let o = 1 - p;
            let f = [0, 1, 2].map(|c| self.sixth * (2.0 * d[p][c] + d[o][c]));
            for &(i, dir) in &end.translations {
                emit(i, dir[1] * f[0] + dir[2] * f[1]);
            }
            if let Some(i) = end.twist {
                emit(i, f[2]);
            }
        }
    }
}

/// The spacers' correction K q = λ F(q) on the joined line.
struct Problem<'a> {
    model: &'a LinearModel,
    elements: Vec<ElementLoad>,
}

impl<'a> Problem<'a> {
    /// The differential loads of every subconductor's cable elements,
    /// `models[w][j]` subconductor w's force model on its span j.
    fn new(model: &'a LinearModel, models: &[Vec<QuasiSteady>]) -> Self {
        let mesh = &model.mesh;
        let n = models.len() as f64;
        let end = |node: usize| End {
            translations: (mesh.dofs.with_directions(node))
                .filter(|&(i, _)| mesh.dofs.kind(i) != DofKind::Twist)
                .collect(),
            twist: mesh.dofs.dof(node, DofKind::Twist),
        };
        let elements = (mesh.cables.iter())
            .map(|e| {
                let w = mesh.line_of_span(e.span);
                let j = e.span - mesh.line(w).spans.start;
                let sum = (models.iter()).fold([0.0; 2], |a, m| {
                    let [fy, fz, _] = m[j].mean_load(0.0);
                    [a[0] + fy, a[1] + fz]
                });
                let [a, b] = e.nodes.map(|k| &mesh.nodes[k]);
                let length =
                    ((b.x - a.x).powi(2) + (b.y - a.y).powi(2) + (b.z - a.z).powi(2)).sqrt();
                ElementLoad {
                    model: models[w][j].clone(),
                    mean: [sum[0] / n, sum[1] / n],
                    sixth: length / 6.0,
                    ends: e.nodes.map(end),
                }
            })
            .collect();
        Self { model, elements }
    }

    fn twist_at(q: &[f64], end: &End) -> f64 {
        end.twist.map_or(0.0, |i| q[i])
    }

    /// λ F(q) − K q.
    fn residual(&self, q: &[f64], factor: f64) -> Vec<f64> {
        let n = q.len();
        let mut r = vec![0.0; n];
        for e in &self.elements {
            let d = e.ends.clone().map(|end| e.density(Self::twist_at(q, &end)));
            e.scatter(d, &mut |i, f| r[i] += factor * f);
        }
        let k = self.model.stiffness.as_ref();
        let (cols, rows, values) = (k.symbolic().col_ptr(), k.symbolic().row_idx(), k.val());
        for j in 0..n {
            for p in cols[j]..cols[j + 1] {
                r[rows[p]] -= values[p] * q[j];
            }
        }
        let mut scratch = vec![0.0; self.model.lowrank.ncols()];
        self.model.lowrank.sub_outer_mul(q, &mut scratch, &mut r);
        r
    }

    /// The Newton step Δ with (K − λ ∂F/∂q) Δ = r: the band and the
    /// load's twist columns by sparse LU, U Uᵀ by Sherman–Morrison–Woodbury.
    fn step(&self, q: &[f64], factor: f64, r: &[f64]) -> Result<Vec<f64>, SolveError> {
        let n = q.len();
        let k = self.model.stiffness.as_ref();
        let (cols, rows, values) = (k.symbolic().col_ptr(), k.symbolic().row_idx(), k.val());
        let mut triplets: Vec<Triplet<usize, usize, f64>> = (0..n)
            .flat_map(|j| (cols[j]..cols[j + 1]).map(move |p| Triplet::new(rows[p], j, values[p])))
            .collect();
        for e in &self.elements {
            for (p, end) in e.ends.iter().enumerate() {
                let Some(column) = end.twist else { continue };
                let slope = e.slope(Self::twist_at(q, end));
                // Only end p's twist moves: its density changes by `slope`.
                let mut d = [[0.0; 3]; 2];
                d[p] = slope;
                e.scatter(d, &mut |i, f| {
                    triplets.push(Triplet::new(i, column, -factor * f))
                });
            }
        }
        let a =
            SparseColMat::try_new_from_triplets(n, n, &triplets).expect("DOFs of the model's mesh");
        let lu = a.sp_lu().map_err(|_| SolveError::SingularSectionJacobian)?;
        let u = self.model.lowrank.to_dense();
        let y = lu.solve(&u);
        let mut s = self.model.lowrank.tr_mul_dense(y.as_ref());
        for i in 0..s.nrows() {
            s[(i, i)] += 1.0;
        }
        let x = lu.solve(Mat::from_fn(n, 1, |i, _| r[i]));
        let correction = s
            .partial_piv_lu()
            .solve(self.model.lowrank.tr_mul_dense(x.as_ref()));
        let delta = &x - &y * &correction;
        Ok((0..n).map(|i| delta[(i, 0)]).collect())
    }

    /// Newton on `q` at load factor `factor`; the iterations, or `None`
    /// when it leaves the branch or does not converge.
    fn newton(&self, q: &mut [f64], factor: f64) -> Option<usize> {
        let twists: Vec<usize> = (0..q.len())
            .filter(|&i| self.model.mesh.dofs.kind(i) == DofKind::Twist)
            .collect();
        for iteration in 1..=MAX_ITERATIONS {
            let r = self.residual(q, factor);
            let delta = self.step(q, factor, &r).ok()?;
            if twists.iter().any(|&i| delta[i].abs() > MAX_STEP) {
                return None;
            }
            q.iter_mut().zip(&delta).for_each(|(q, d)| *q += d);
            if delta.iter().all(|d| d.abs() <= TOLERANCE) {
                return Some(iteration);
            }
        }
        None
    }

    /// The displacement q at the full load by continuation from q = 0, and
    /// the Newton iterations it took.
    fn continuation(&self) -> Result<(Vec<f64>, usize), SolveError> {
        let n = self.model.dof_count();
        let mut q = vec![0.0; n];
        let (mut reached, mut step, mut iterations) = (0.0, 1.0, 0);
        while reached < 1.0 {
            let target = f64::min(reached + step, 1.0);
            let mut trial = q.clone();
            match self.newton(&mut trial, target) {
                Some(k) => {
                    (q, reached) = (trial, target);
                    iterations += k;
                    step *= 2.0;
                }
                None => {
                    step *= 0.5;
                    if step < MIN_LOAD_STEP {
                        return Err(SolveError::BundleDivergence {
                            reached,
                            residual: max_abs(&self.residual(&q, reached)),
                        });
                    }
                }
            }
        }
        Ok((q, iterations))
    }
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
}
