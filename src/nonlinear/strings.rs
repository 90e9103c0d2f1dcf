//! Suspension strings in the nonlinear geometry (issue 22): the spans
//! between two dead-ends form one chain through their clamps, and each
//! string hangs its clamp node from its hinge on the crossarm.
//!
//! The linear model's string is rigid (`crate::element::pendulum`): a
//! uniform rod of length L and mass m_s hinged at the crossarm, the clamp
//! moving on the sphere |x_c − x_h| = L. Here it is a stiff tension-only bar
//! from the fixed hinge to the clamp node (docs/nonlinear.md § Suspension
//! strings):
//!
//! - **Stiffness** k = (EA/L₀)·m_c/m_n, L₀ the shorter adjacent conductor
//!   element, m_n the conductor's lumped mass at the clamp and m_c the
//!   clamp's whole mass: the string's axial frequency √(k/m_c) is then the
//!   adjacent bars' √(EA/(L₀ m_n)), so it does not lower RK4's stable step,
//!   while it stretches by ΔN/k under a change ΔN of its load (k grows with
//!   the elements, so the string tends to the rigid one).
//! - **Prestress**: its unstretched length L_u = L − N/k, N the linear
//!   model's static string load (the conductors' pull on the clamp and half
//!   the string's weight and drag, along the string), so that at the static
//!   state of `gallop static` it is exactly L long: the chain's equilibrium
//!   then differs from the elastic catenary with string swing by the
//!   discretisation alone.
//! - **Mass**: m_s/3 at the clamp on each translation (a uniform rod turning
//!   about its end has the kinetic energy ½ (m_s/3)|ẋ_c|², the linear
//!   model's equivalent clamp mass); its weight and the mean wind's drag on
//!   it half at the clamp (a constant load), half straight to the hinge.
//! - **Tension only**, as the conductor: a string pushed up goes slack
//!   instead of carrying compression.

use super::aero::BarAero;
use super::chain::{difference, norm, SpanInput};
use super::Chain;
use crate::model::{Section, SupportKind};
use crate::statics::StaticState;

type Vec3 = [f64; 3];

/// One suspension string of a chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hanger {
    /// 0-based support of the section.
    pub support: usize,
    /// The chain node of its clamp.
    pub node: usize,
    /// m, the hinge relative to the chain's left dead-end.
    pub hinge: Vec3,
    /// m, unstretched length L_u.
    pub length: f64,
    /// N, axial stiffness k L_u.
    pub ea: f64,
    /// kg, its share of mass at the clamp on each translation, m_s/3.
    pub clamp_mass: f64,
    /// N, its constant load at the clamp (global): half its weight and half
    /// the mean wind's drag on it; the same again goes to the hinge.
    pub clamp_load: Vec3,
}

/// The chains of `section` at its static state `state`: one for each run
/// of spans between two dead-ends, joined at the clamps of the suspension
/// strings between them (each span alone when all supports are
/// dead-ends), left to right. A span with `[aero]` and `[wind]` takes the
/// wind on its bars ([`BarAero`]), its weight as its dead load.
pub fn section_chains(section: &Section, state: &StaticState) -> Vec<Chain> {
    let mut chains = Vec::new();
    let mut first = 0;
    for j in 0..section.span_count() {
        if matches!(section.supports[j + 1].kind, SupportKind::DeadEnd) {
            chains.push(chain_of(section, state, first..j + 1));
            first = j + 1;
        }
    }
    chains
}

/// The chain of the spans `spans` (dead-ends at both ends, suspensions
/// between).
fn chain_of(section: &Section, state: &StaticState, spans: std::ops::Range<usize>) -> Chain {
    let inputs = (spans.clone())
        .map(|j| SpanInput {
            span: j,
            state: &state.spans[j],
            aero: BarAero::of_span(section, j).map(|a| (a, section.weight_per_length(j, true))),
        })
        .collect::<Vec<_>>();
    let ne = section.elements_per_span;
    let chain = Chain::of_spans(&inputs, ne, section.conductor.ea);
    let hangers = (spans.start + 1..spans.end)
        .map(|i| hanger(section, state, &chain, i, (i - spans.start) * ne))
        .collect();
    chain.with_strings(hangers)
}

/// The string of suspension `i` on the clamp node `node` of `chain`.
fn hanger(section: &Section, state: &StaticState, chain: &Chain, i: usize, node: usize) -> Hanger {
    let support = &section.supports[i];
    let SupportKind::Suspension { length, mass, .. } = support.kind else {
        unreachable!("a chain's inner supports are suspensions")
    };
    let drag = section.string_drag(i);
    let weight = 0.5 * mass * section.gravity;
    let clamp_load = [0.5 * drag[0], 0.5 * drag[1], 0.5 * drag[2] - weight];
    // The conductors' pull on the clamp at the static state.
    let (left, right) = (&state.spans[i - 1], &state.spans[i]);
    let from_left =
        (left.plane).to_global(-left.catenary.horizontal, -left.catenary.vertical_right());
    let from_right =
        (right.plane).to_global(right.catenary.horizontal, -right.catenary.vertical_left);
    let hinge = support.hinge();
    let down = difference(state.supports[i].clamp, hinge);
    let l = norm(down);
    let axial: f64 = (0..3)
        .map(|c| (from_left[c] + from_right[c] + clamp_load[c]) * down[c] / l)
        .sum();
    let conductor_mass = chain.mass[3 * (node - 1)];
    let element = chain.lengths[node - 1].min(chain.lengths[node]);
    let clamp_mass = mass / 3.0;
    let stiffness = chain.ea / element * (conductor_mass + clamp_mass) / conductor_mass;
    let unstretched = length - axial / stiffness;
    Hanger {
        support: i,
        node,
        hinge: difference(hinge, chain.left),
        length: unstretched,
        ea: stiffness * unstretched,
        clamp_mass,
        clamp_load,
    }
}
