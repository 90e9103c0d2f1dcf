//! Equilibrium of a whole section: every span an elastic catenary of fixed
//! unstretched length in the plane of its chord and its load, every
//! suspension string a rigid pendulum that swings (along the line and across
//! it) until the moments about its hinge vanish.
//!
//! Unknowns: the swing (δx, δy) of each suspension string, the clamp's offset
//! (m) from below the hinge (x, y, z); the clamp hangs at (x + δx, y + δy, z − c) with
//! c = √(L² − δx² − δy²). With F the pull of the two spans on the clamp and
//! the string's weight m g and the mean wind's drag D_s on it at its
//! mid-length, the moments about the hinge vanish when F' is parallel to the
//! string r = (δx, δy, −c):
//!
//! R = (c F'x + δx F'z, c F'y + δy F'z) = 0,   F' = F − (m g / 2) e_z + D_s / 2.
//!
//! A string moves only the two spans it joins, so the Jacobian is block
//! tridiagonal (2 × 2 blocks); it is formed by finite differences, perturbing
//! every third string at once.

use super::catenary::Catenary;
use super::span::SpanGeometry;
use crate::error::SolveError;
use crate::model::{Section, SupportKind};

const MAX_ITERATIONS: usize = 100;
/// Tolerance on each string's moment residual, relative to L · max |F|. The
/// span solves resolve tensions to about 1e-11 relative (end points to 1e-13
/// of the chord, times the span's longitudinal stiffness), which bounds what
/// is attainable here.
const TOLERANCE: f64 = 1e-10;
/// Finite-difference step of the Jacobian, relative to the string length.
const FD_STEP: f64 = 1e-7;

type Vec3 = [f64; 3];

fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn scaled(a: Vec3, k: f64) -> Vec3 {
    [a[0] * k, a[1] * k, a[2] * k]
}

fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// The plane a span hangs in: spanned by its chord and its load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpanPlane {
    /// Unit vector normal to the load, in the plane, toward the right end.
    pub along: Vec3,
    /// Unit vector opposite to the load ("up" in the span's plane).
    pub up: Vec3,
}

impl SpanPlane {
    /// Unit normal of the plane, `up × along`: +y for a windless level span.
    pub fn normal(&self) -> Vec3 {
        let (a, u) = (self.along, self.up);
        [
            u[1] * a[2] - u[2] * a[1],
            u[2] * a[0] - u[0] * a[2],
            u[0] * a[1] - u[1] * a[0],
        ]
    }

    /// Global vector of in-plane components (along, up).
    pub fn to_global(&self, along: f64, up: f64) -> Vec3 {
        let (a, u) = (self.along, self.up);
        [
            a[0] * along + u[0] * up,
            a[1] * along + u[1] * up,
            a[2] * along + u[2] * up,
        ]
    }
}

/// A solved span: its catenary in its plane between two clamps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolvedSpan {
    pub catenary: Catenary,
    pub plane: SpanPlane,
    pub left: Vec3,
    pub right: Vec3,
}

impl SolvedSpan {
    /// N, force of the cable on its left attachment.
    fn pull_left(&self) -> Vec3 {
        let c = &self.catenary;
        self.plane.to_global(c.horizontal, -c.vertical_left)
    }

    /// N, force of the cable on its right attachment.
    fn pull_right(&self) -> Vec3 {
        let c = &self.catenary;
        self.plane.to_global(-c.horizontal, -c.vertical_right())
    }
}

/// The solved state of one support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportState {
    /// m, offset of the clamp from below the hinge along +x; zero at dead-ends.
    pub swing: f64,
    /// m, offset of the clamp from below the hinge along +y; zero at dead-ends.
    pub swing_transverse: f64,
    /// m, (x, y, z) of the conductor attachment.
    pub clamp: Vec3,
}

/// Loads and lengths of the spans, with the support layout.
struct Problem<'a> {
    section: &'a Section,
    lengths: &'a [f64],
    /// N/m of unstretched length, (y, z) components per span.
    loads: &'a [[f64; 2]],
}

impl Problem<'_> {
    /// Clamp of support `i` for swing `d`.
    fn clamp(&self, i: usize, d: [f64; 2]) -> Vec3 {
        let s = &self.section.supports[i];
        match s.kind {
            SupportKind::DeadEnd => s.hinge(),
            SupportKind::Suspension { length, .. } => {
                let c = (length * length - d[0] * d[0] - d[1] * d[1]).sqrt();
                [s.x + d[0], s.y + d[1], s.z - c]
            }
        }
    }

    /// Solves span `j` between the clamps for swings `swings`.
    fn span(
        &self,
        j: usize,
        swings: &[[f64; 2]],
        guess: Option<(f64, f64)>,
    ) -> Result<SolvedSpan, SolveError> {
        let (left, right) = (self.clamp(j, swings[j]), self.clamp(j + 1, swings[j + 1]));
        let [qy, qz] = self.loads[j];
        let q = qy.hypot(qz);
        let up = [0.0, -qy / q, -qz / q];
        let chord = sub(right, left);
        let rise = dot(chord, up);
        let level = sub(chord, scaled(up, rise));
        let run = norm(level);
        if run.is_nan() || run <= 0.0 || level[0] <= 0.0 {
            return Err(SolveError::ClampsOutOfOrder { span: j + 1 });
        }
        let geometry = SpanGeometry {
            dx: run,
            dz: rise,
            weight_per_length: q,
            ea: self.section.conductor.ea,
        };
        let catenary = geometry.with_length(self.lengths[j], guess, &format!("span {}", j + 1))?;
        Ok(SolvedSpan {
            catenary,
            plane: SpanPlane {
                along: scaled(level, 1.0 / run),
                up,
            },
            left,
            right,
        })
    }

    fn spans(
        &self,
        swings: &[[f64; 2]],
        previous: Option<&[SolvedSpan]>,
    ) -> Result<Vec<SolvedSpan>, SolveError> {
        (0..self.section.span_count())
            .map(|j| {
                let guess =
                    previous.map(|p| (p[j].catenary.horizontal, p[j].catenary.vertical_left));
                self.span(j, swings, guess)
            })
            .collect()
    }

    /// Moment residual (N·m) of support `i`, and its scale L · |F|.
    fn residual(&self, i: usize, spans: &[SolvedSpan], swings: &[[f64; 2]]) -> ([f64; 2], f64) {
        let SupportKind::Suspension { length, mass, .. } = self.section.supports[i].kind else {
            return ([0.0; 2], 0.0);
        };
        let (l, r) = (spans[i - 1].pull_right(), spans[i].pull_left());
        let weight = 0.5 * mass * self.section.gravity;
        let drag = self.section.string_drag(i);
        let f = [
            l[0] + r[0] + 0.5 * drag[0],
            l[1] + r[1] + 0.5 * drag[1],
            l[2] + r[2] + 0.5 * drag[2] - weight,
        ];
        let d = swings[i];
        let c = (length * length - d[0] * d[0] - d[1] * d[1]).sqrt();
        let scale = length * norm(l).max(norm(r));
        ([c * f[0] + d[0] * f[2], c * f[1] + d[1] * f[2]], scale)
    }

    fn residuals(&self, spans: &[SolvedSpan], swings: &[[f64; 2]]) -> (Vec<[f64; 2]>, f64) {
        let mut worst: f64 = 0.0;
        let r = (0..swings.len())
            .map(|i| {
                let (r, scale) = self.residual(i, spans, swings);
                if scale > 0.0 {
                    worst = worst.max(r[0].abs().max(r[1].abs()) / scale);
                }
                r
            })
            .collect();
        (r, worst)
    }

    /// Whether every string hangs below its hinge, clear of horizontal.
    fn hangs(&self, swings: &[[f64; 2]]) -> bool {
        self.section
            .supports
            .iter()
            .zip(swings)
            .all(|(s, d)| match s.kind {
                SupportKind::Suspension { length, .. } => d[0].hypot(d[1]) < 0.999 * length,
                SupportKind::DeadEnd => true,
            })
    }
}

/// The equilibrium of the section with unstretched lengths `lengths` (m) and
/// span loads `loads` ((y, z) components, N/m of unstretched length).
///
/// # Errors
/// [`SolveError`] if Newton does not converge or a string would swing past
/// horizontal.
pub fn solve_section(
    section: &Section,
    lengths: &[f64],
    loads: &[[f64; 2]],
) -> Result<(Vec<SolvedSpan>, Vec<SupportState>, usize), SolveError> {
    let problem = Problem {
        section,
        lengths,
        loads,
    };
    let n = section.supports.len();
    let mut swings = vec![[0.0; 2]; n];
    let mut spans = problem.spans(&swings, None)?;
    let (mut r, mut residual) = problem.residuals(&spans, &swings);
    for iteration in 0..MAX_ITERATIONS {
        if residual <= TOLERANCE {
            let supports = (0..n)
                .map(|i| SupportState {
                    swing: swings[i][0],
                    swing_transverse: swings[i][1],
                    clamp: problem.clamp(i, swings[i]),
                })
                .collect();
            return Ok((spans, supports, iteration));
        }
        let step = newton_step(&problem, &spans, &swings, &r)?;
        // Backtrack until the residual drops and every string stays below horizontal.
        let mut t = 1.0;
        loop {
            let trial: Vec<[f64; 2]> = swings
                .iter()
                .zip(&step)
                .map(|(d, s)| [d[0] - t * s[0], d[1] - t * s[1]])
                .collect();
            if problem.hangs(&trial) {
                if let Ok(trial_spans) = problem.spans(&trial, Some(&spans)) {
                    let (trial_r, trial_residual) = problem.residuals(&trial_spans, &trial);
                    if trial_residual < residual || t < 1e-3 {
                        (swings, spans, r, residual) =
                            (trial, trial_spans, trial_r, trial_residual);
                        break;
                    }
                }
            }
            t *= 0.5;
            if t < 1e-6 {
                return Err(SolveError::StringsPastHorizontal);
            }
        }
    }
    Err(SolveError::NoConvergence {
        what: "section equilibrium (string swings)".into(),
        iterations: MAX_ITERATIONS,
        residual,
    })
}

/// The Newton step for the swings: J Δ = R with J block tridiagonal, its
/// columns by forward differences, every third string perturbed at once.
fn newton_step(
    problem: &Problem,
    spans: &[SolvedSpan],
    swings: &[[f64; 2]],
    r: &[[f64; 2]],
) -> Result<Vec<[f64; 2]>, SolveError> {
    let n = swings.len();
    let supports = &problem.section.supports;
    let step_of = |i: usize| match supports[i].kind {
        SupportKind::Suspension { length, .. } => FD_STEP * length,
        SupportKind::DeadEnd => 0.0,
    };
    // blocks[i] = [∂R_i/∂δ_{i-1}, ∂R_i/∂δ_i, ∂R_i/∂δ_{i+1}], each 2 × 2 (row = residual component).
    let mut blocks = vec![[[[0.0; 2]; 2]; 3]; n];
    for colour in 0..3 {
        for component in 0..2 {
            let mut perturbed = swings.to_vec();
            let moved: Vec<usize> = (colour..n)
                .step_by(3)
                .filter(|&i| step_of(i) > 0.0)
                .collect();
            if moved.is_empty() {
                continue;
            }
            for &i in &moved {
                perturbed[i][component] += step_of(i);
            }
            let trial = problem.spans(&perturbed, Some(spans))?;
            for &k in &moved {
                for i in k.saturating_sub(1)..(k + 2).min(n) {
                    let (ri, _) = problem.residual(i, &trial, &perturbed);
                    let slot = i + 1 - k; // 0: row below k, 1: k itself, 2: row above
                    for row in 0..2 {
                        blocks[i][2 - slot][row][component] = (ri[row] - r[i][row]) / step_of(k);
                    }
                }
            }
        }
    }
    for (i, s) in supports.iter().enumerate() {
        if s.kind == SupportKind::DeadEnd {
            blocks[i] = [[[0.0; 2]; 2], [[1.0, 0.0], [0.0, 1.0]], [[0.0; 2]; 2]];
        }
    }
    let mut rhs: Vec<[f64; 2]> = r
        .iter()
        .zip(supports)
        .map(|(ri, s)| {
            if s.kind == SupportKind::DeadEnd {
                [0.0; 2]
            } else {
                *ri
            }
        })
        .collect();
    block_thomas(&blocks, &mut rhs)?;
    Ok(rhs)
}

type Block = [[f64; 2]; 2];

fn mul(a: &Block, b: &Block) -> Block {
    let mut c = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

fn mul_vec(a: &Block, v: [f64; 2]) -> [f64; 2] {
    [
        a[0][0] * v[0] + a[0][1] * v[1],
        a[1][0] * v[0] + a[1][1] * v[1],
    ]
}

fn inverse(a: &Block) -> Result<Block, SolveError> {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if det == 0.0 || !det.is_finite() {
        return Err(SolveError::SingularSectionJacobian);
    }
    Ok([
        [a[1][1] / det, -a[0][1] / det],
        [-a[1][0] / det, a[0][0] / det],
    ])
}

/// Solves a block-tridiagonal system in place; `blocks[i]` holds the blocks
/// left of, on and right of the diagonal in row i.
fn block_thomas(blocks: &[[Block; 3]], rhs: &mut [[f64; 2]]) -> Result<(), SolveError> {
    let n = blocks.len();
    let mut upper: Vec<Block> = vec![[[0.0; 2]; 2]; n];
    for i in 0..n {
        let [lower, mut diag, up] = blocks[i];
        if i > 0 {
            let lu = mul(&lower, &upper[i - 1]);
            for r in 0..2 {
                for c in 0..2 {
                    diag[r][c] -= lu[r][c];
                }
            }
            let carried = mul_vec(&lower, rhs[i - 1]);
            rhs[i] = [rhs[i][0] - carried[0], rhs[i][1] - carried[1]];
        }
        let inv = inverse(&diag)?;
        upper[i] = mul(&inv, &up);
        rhs[i] = mul_vec(&inv, rhs[i]);
    }
    for i in (0..n - 1).rev() {
        let back = mul_vec(&upper[i], rhs[i + 1]);
        rhs[i] = [rhs[i][0] - back[0], rhs[i][1] - back[1]];
    }
    Ok(())
}
