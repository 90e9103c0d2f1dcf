//! Static equilibrium of a line section: the state every dynamic analysis
//! linearises about.
//!
//! 1. The reference state (bare conductor, strings vertical) fixes each span's
//!    unstretched length from `[tension]`: a common horizontal tension, the
//!    first span's sag, or the lengths themselves.
//! 2. Under the analysed load (ice on the spans that carry it) the unstretched
//!    lengths stay fixed and the suspension strings swing until every string's
//!    moments about its hinge vanish ([`section::solve_section`]).
//! 3. With torsion the static twist ([`twist`]) comes before step 2: it does
//!    not depend on the swing, and the span loads take the drag and lift at
//!    the twisted angle of attack ([`solve_at`]).
//!
//! Each span is the exact elastic catenary ([`catenary::Catenary`]); the
//! flat-sag parabola only seeds Newton.

pub mod catenary;
pub mod section;
pub mod span;
pub mod twist;

use crate::error::{CaseError, Error, SolveError};
use crate::model::{Section, TensionTarget};
pub use catenary::Catenary;
pub use section::{SpanPlane, SupportState};
use span::SpanGeometry;

/// Largest axial strain T/EA accepted: stranded conductors break near 1 %,
/// so a state beyond 2 % means the case is wrong, not the conductor.
pub const MAX_ELASTIC_STRAIN: f64 = 0.02;

/// One span at equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpanState {
    /// The catenary in the span's plane: `horizontal` is the tension
    /// component along [`SpanPlane::along`] (the horizontal tension when the
    /// load is weight alone), `vertical_left` the reaction along
    /// [`SpanPlane::up`].
    pub catenary: Catenary,
    /// The plane of the chord and the load.
    pub plane: SpanPlane,
    /// m, (x, y, z) of the left attachment (clamp).
    pub left: [f64; 3],
    /// m, (x, y, z) of the right attachment (clamp).
    pub right: [f64; 3],
    /// kg/m of unstretched length, conductor plus ice.
    pub mass_per_length: f64,
    /// N/m of unstretched length, the (y, z) components of the distributed
    /// load: weight, and the mean wind force when there is one.
    pub load: [f64; 2],
}

/// Where along a span the tension is largest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpanEnd {
    Left,
    Right,
}

/// A point of the discretised static profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// m, Lagrangian coordinate along the unstretched span from its left end.
    pub s: f64,
    /// m, global x.
    pub x: f64,
    /// m, global y (downwind swing of the conductor).
    pub y: f64,
    /// m, global z.
    pub z: f64,
    /// N, tension.
    pub tension: f64,
}

impl SpanState {
    /// N, tension largest along the span and the end where it occurs (the
    /// tension of a catenary is largest at one of its ends).
    pub fn max_tension(&self) -> (f64, SpanEnd) {
        let c = &self.catenary;
        let (left, right) = (c.tension(0.0), c.tension(c.unstretched_length));
        if left >= right {
            (left, SpanEnd::Left)
        } else {
            (right, SpanEnd::Right)
        }
    }

    /// m, horizontal distance between the clamps along the line.
    pub fn length(&self) -> f64 {
        self.right[0] - self.left[0]
    }

    /// rad, angle of the span's plane from the vertical, positive when the
    /// conductor is blown toward +y (atan of wind load over weight).
    pub fn swing_angle(&self) -> f64 {
        self.load[0].atan2(-self.load[1])
    }

    /// m, vertical distance from the chord down to the cable at mid-chord,
    /// measured in the span's plane (along the load).
    pub fn sag(&self) -> f64 {
        self.catenary.midspan_sag()
    }

    /// The point at Lagrangian coordinate `s` (m), global coordinates.
    pub fn point(&self, s: f64) -> ProfilePoint {
        let c = &self.catenary;
        let (along, up) = c.position(s);
        let offset = self.plane.to_global(along, up);
        ProfilePoint {
            s,
            x: self.left[0] + offset[0],
            y: self.left[1] + offset[1],
            z: self.left[2] + offset[2],
            tension: c.tension(s),
        }
    }

    /// The profile at `elements + 1` points equally spaced in unstretched
    /// length, global coordinates.
    pub fn profile(&self, elements: usize) -> Vec<ProfilePoint> {
        let l0 = self.catenary.unstretched_length;
        (0..=elements)
            .map(|k| self.point(l0 * k as f64 / elements as f64))
            .collect()
    }
}

/// The equilibrium of a section under its analysed load.
#[derive(Debug, Clone)]
pub struct StaticState {
    pub spans: Vec<SpanState>,
    pub supports: Vec<SupportState>,
    /// Newton iterations of the section solve.
    pub iterations: usize,
    /// rad, the static twist ϑ at every mesh node (spans ·
    /// elements_per_span + 1, along the line); empty without torsion
    /// ([`twist::solve`]).
    pub twist: Vec<f64>,
    /// The load factor at which the static twist's stable branch ended
    /// (static torsional divergence, [`twist::StaticTwist::branch_end`]):
    /// `twist` is then an unstable equilibrium. `None` without torsion or
    /// when the twist is stable.
    pub twist_branch_end: Option<f64>,
}

impl StaticState {
    /// rad, span `j`'s static twist at mid-span (the middle node, or the
    /// mean of the two middle nodes) and its largest magnitude (signed), for
    /// a mesh of `elements` per span; `None` without torsion.
    pub fn span_twist(&self, j: usize, elements: usize) -> Option<[f64; 2]> {
        let nodes = self.twist.get(j * elements..=(j + 1) * elements)?;
        let mid = 0.5 * (nodes[elements / 2] + nodes[elements.div_ceil(2)]);
        let max = nodes
            .iter()
            .copied()
            .fold(0.0, |m: f64, t| if t.abs() > m.abs() { t } else { m });
        Some([mid, max])
    }
}

/// Unstretched lengths (m) of every span from `[tension]`, at the reference
/// state: bare conductor, suspension strings vertical.
///
/// # Errors
/// [`CaseError`] for lengths so much shorter than the chord that stretching
/// them to it would strain the conductor beyond [`MAX_ELASTIC_STRAIN`];
/// [`SolveError`] if a catenary solve fails.
pub fn reference_lengths(section: &Section) -> Result<Vec<f64>, Error> {
    let geometry = |j: usize| {
        let (a, b) = (&section.supports[j], &section.supports[j + 1]);
        SpanGeometry {
            dx: b.x - a.x,
            dz: b.clamp_height_at_rest() - a.clamp_height_at_rest(),
            weight_per_length: section.weight_per_length(j, false),
            ea: section.conductor.ea,
        }
    };
    let name = |j: usize| format!("span {}", j + 1);
    let horizontal = match &section.tension {
        TensionTarget::Horizontal(h) => *h,
        TensionTarget::Sag(sag) => {
            let first = geometry(0);
            if *sag >= first.dx {
                return Err(CaseError::Invalid {
                    path: section.label.clone(),
                    key: "tension.sag".into(),
                    reason: format!(
                        "a sag of {sag} m is not below the first span's length {} m",
                        first.dx
                    ),
                }
                .into());
            }
            first.with_sag(*sag, &name(0))?.horizontal
        }
        TensionTarget::UnstretchedLengths(lengths) => {
            // A length at most the chord is a taut span, hanging by its
            // elastic stretch alone (the elastic catenary solves it), unless
            // the stretch to the chord already exceeds what a conductor takes.
            for (j, &l0) in lengths.iter().enumerate() {
                let chord = geometry(j).chord();
                let strain = (chord - l0) / l0;
                if strain > MAX_ELASTIC_STRAIN {
                    return Err(CaseError::Invalid {
                        path: section.label.clone(),
                        key: format!("tension.unstretched_length[{}]", j + 1),
                        reason: format!(
                            "{l0} m is shorter than the chord {chord:.6} m between the attachments \
                             by {:.3} %: stretched to the chord the conductor would be strained \
                             beyond the {} % any conductor survives",
                            100.0 * strain,
                            100.0 * MAX_ELASTIC_STRAIN
                        ),
                    }
                    .into());
                }
            }
            return Ok(lengths.clone());
        }
    };
    (0..section.span_count())
        .map(|j| {
            Ok(geometry(j)
                .with_horizontal_tension(horizontal, &name(j))?
                .unstretched_length)
        })
        .collect()
}

/// Solves the section's equilibrium under its analysed load: weight, with ice
/// on the spans that carry it, and the mean wind force when the case has
/// `[wind]` and `[aero]` tables.
///
/// # Errors
/// [`Error`] from [`reference_lengths`] or [`solve_at`].
pub fn solve(section: &Section) -> Result<StaticState, Error> {
    let lengths = reference_lengths(section)?;
    solve_at(section, &lengths)
}

/// Solves the section's equilibrium under its analysed load for the
/// unstretched `lengths` (m). With torsion, the static twist comes first
/// (under the ice's weight and the mean aerodynamic moment; it does not
/// depend on the swing, [`twist`]), then the span loads at the twisted angle
/// of attack ([`twisted_loads`]), then the swing: the coupling runs one way,
/// so this sequence is the converged state and no iteration is needed.
/// Without torsion it is [`solve_with`] at [`span_loads`].
///
/// # Errors
/// [`SolveError`] from the twist or the section solve.
pub fn solve_at(section: &Section, lengths: &[f64]) -> Result<StaticState, Error> {
    let twist = twist::solve(section, lengths)?;
    let loads = twisted_loads(section, &twist.nodes);
    equilibrium(section, lengths, &loads, twist)
}

/// N/m of unstretched length, the (y, z) load of every span: weight (ice
/// included) plus the mean aerodynamic force at rest, of the untwisted
/// section.
pub fn span_loads(section: &Section) -> Vec<[f64; 2]> {
    twisted_loads(section, &[])
}

/// [`span_loads`] with the section twisted by `twist` (rad per mesh node,
/// as [`StaticState::twist`]; empty: untwisted). A span's catenary takes a
/// uniform load, so its drag and lift are those at the span's mean angle of
/// attack θ + β − ϑ̄, ϑ̄ the mean of the twist along the span (of the
/// linear interpolant between its nodes).
pub fn twisted_loads(section: &Section, twist: &[f64]) -> Vec<[f64; 2]> {
    let aero = crate::aero::span_aerodynamics(section);
    let ne = section.elements_per_span;
    (0..section.span_count())
        .map(|j| {
            let weight = section.weight_per_length(j, true);
            match (&aero, &section.wind) {
                (Some(a), Some(wind)) => {
                    let [fy, fz] = match twist.get(j * ne..=(j + 1) * ne) {
                        Some(nodes) => a[j].twisted(span_mean(nodes)).global(wind).mean_force(),
                        None => a[j].global(wind).mean_force(),
                    };
                    let [fy, fz] = with_spoilers(section, j, &a[j], wind, [fy, fz]);
                    [fy, fz - weight]
                }
                _ => [0.0, -weight],
            }
        })
        .collect()
}

/// N/m, span `j`'s mean aerodynamic load at rest `load` (y, z) with its
/// airflow spoilers (`[[spoiler]]`, issue 24): each stretch replaces the
/// span's table `span` by its own over its share of the span, so the
/// catenary takes the load averaged along the span (its non-uniform part
/// is neglected, docs/bundles.md § Airflow spoilers). Unchanged without.
fn with_spoilers(
    section: &Section,
    j: usize,
    span: &crate::aero::SpanAero,
    wind: &crate::aero::Wind,
    load: [f64; 2],
) -> [f64; 2] {
    if !section.spoilers.iter().any(|s| s.span == j) {
        return load;
    }
    let base = span.global(wind).mean_force();
    (section.spoilers.iter())
        .filter(|s| s.span == j)
        .fold(load, |[fy, fz], s| {
            let own = span
                .with_coefficients(&s.coefficients)
                .global(wind)
                .mean_force();
            let share = s.to - s.from;
            [
                fy + share * (own[0] - base[0]),
                fz + share * (own[1] - base[1]),
            ]
        })
}

/// The mean over a span of the linear interpolant of its equally spaced
/// nodal values (the trapezoid rule, exact for it).
fn span_mean(nodes: &[f64]) -> f64 {
    let ends = 0.5 * (nodes[0] + nodes[nodes.len() - 1]);
    let inner: f64 = nodes[1..nodes.len() - 1].iter().sum();
    (ends + inner) / (nodes.len() - 1) as f64
}

/// Solves the section's equilibrium for given unstretched lengths (m) and span
/// loads ((y, z) components, N/m of unstretched length; weight is negative z),
/// the static twist as [`solve_at`] solves it (which also takes the loads at
/// the twisted angle of attack: use it for the analysed load).
///
/// # Errors
/// [`SolveError`] if the equilibrium cannot be found or would strain the
/// conductor beyond [`MAX_ELASTIC_STRAIN`].
pub fn solve_with(
    section: &Section,
    lengths: &[f64],
    loads: &[[f64; 2]],
) -> Result<StaticState, Error> {
    let twist = twist::solve(section, lengths)?;
    equilibrium(section, lengths, loads, twist)
}

/// The section's equilibrium for unstretched `lengths` (m) and span `loads`
/// (as [`solve_with`]) with a static twist solved elsewhere, `twist` (rad
/// per mesh node, as [`StaticState::twist`]): a bundle modelled as its
/// subconductors, whose twist its spacers hold (`load::bundle_statics`).
///
/// # Errors
/// As [`solve_with`], but for the twist.
pub fn hung(
    section: &Section,
    lengths: &[f64],
    loads: &[[f64; 2]],
    twist: Vec<f64>,
) -> Result<StaticState, Error> {
    let twist = twist::StaticTwist {
        nodes: twist,
        branch_end: None,
    };
    equilibrium(section, lengths, loads, twist)
}

/// [`solve_with`] with the static twist already solved.
fn equilibrium(
    section: &Section,
    lengths: &[f64],
    loads: &[[f64; 2]],
    twist: twist::StaticTwist,
) -> Result<StaticState, Error> {
    let (solved, supports, iterations) = section::solve_section(section, lengths, loads)?;
    let spans = solved
        .into_iter()
        .enumerate()
        .map(|(j, s)| SpanState {
            catenary: s.catenary,
            plane: s.plane,
            left: s.left,
            right: s.right,
            mass_per_length: section.mass_per_length(j, true),
            load: loads[j],
        })
        .collect::<Vec<_>>();
    for (j, span) in spans.iter().enumerate() {
        let (tension, _) = span.max_tension();
        let strain = tension / section.conductor.ea;
        if !(strain.is_finite() && strain <= MAX_ELASTIC_STRAIN) {
            return Err(SolveError::Overstrained {
                span: j + 1,
                tension,
                strain,
                limit: MAX_ELASTIC_STRAIN,
            }
            .into());
        }
    }
    Ok(StaticState {
        spans,
        supports,
        iterations,
        twist: twist.nodes,
        twist_branch_end: twist.branch_end,
    })
}
