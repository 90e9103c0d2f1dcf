//! The stability of a line of several wires (issue 23): the scan of
//! [`super::Stability`] on the whole line's model, its wires joined by their
//! interphase spacers.
//!
//! At every wind speed each wire's statics are re-solved with its own
//! unstretched lengths (the wires are independent at rest: the rods carry no
//! static load; a bundle modelled as its subconductors is solved with its
//! spacers instead, which carry the differences of the subconductors'
//! loads: [`crate::load::bundle_statics`]), the line's mesh is rebuilt from
//! the wires' meshes on the same numbering and the model refilled on its
//! pattern ([`LinearModel::refill_with`]); the aerodynamic damping and stiffness
//! are those of the line's load, each wire's own load on its DOFs
//! ([`crate::load::LineLoad`]). The projection, the mode tracking and the
//! onset refinement are the section's.

use super::{at_speed, forcing_damping, forcing_stiffness, with_speed, Linearised};
use crate::assemble::LinearModel;
use crate::error::Error;
use crate::mesh::Mesh;
use crate::model::interphase::InterphaseSpacer;
use crate::model::subconductors::SubconductorBundle;
use crate::model::Section;
use crate::statics::{self, StaticState};

/// The wires of a line under a stability scan, at its reference speed.
#[derive(Debug, Clone)]
pub struct LineWires {
    /// Each wire's section with the mean wind at the reference speed, in
    /// the line's order.
    pub sections: Vec<Section>,
    /// Each wire's static state at the reference speed.
    pub states: Vec<StaticState>,
    pub spacers: Vec<InterphaseSpacer>,
    /// A bundle as subconductors (issue 24): the wires are its
    /// subconductors, joined by its spacers, and their statics are solved
    /// together ([`crate::load::bundle_statics`]).
    pub bundle: Option<SubconductorBundle>,
    /// m, each wire's unstretched span lengths, kept over the scan.
    lengths: Vec<Vec<f64>>,
}

/// The mesh of the line `sections` about `states`, with each wire's own
/// mesh (what its load is built on).
fn meshes(
    sections: &[Section],
    states: &[StaticState],
    spacers: &[InterphaseSpacer],
    bundle: Option<&SubconductorBundle>,
) -> Result<(Mesh, Vec<Mesh>), Error> {
    let parts: Vec<Mesh> = (sections.iter().zip(states))
        .map(|(s, st)| Mesh::new(s, st))
        .collect();
    let mut line = Mesh::joined(parts.clone(), spacers, |w| sections[w].label.clone())?;
    if let Some(bundle) = bundle {
        let built = crate::element::bundle_spacer::build(&line, bundle);
        line.attachments.extend(built);
    }
    Ok((line, parts))
}

/// Every wire's static state at the wind of `sections` (m/s) for its
/// unstretched `lengths`: wire by wire, or for a bundle as subconductors
/// with its spacers.
fn states(
    sections: &[Section],
    lengths: &[Vec<f64>],
    bundle: Option<&SubconductorBundle>,
    speed: f64,
) -> Result<Vec<StaticState>, Error> {
    if let Some(bundle) = bundle {
        return crate::load::bundle_statics::solve_at(sections, lengths, bundle)
            .map(|b| b.states)
            .map_err(|e| at_speed(e, speed));
    }
    (sections.iter().zip(lengths))
        .map(|(s, l)| statics::solve_at(s, l).map_err(|e| at_speed(e, speed)))
        .collect()
}

impl LineWires {
    /// Solves every wire's statics at `speed` (m/s) and meshes the line
    /// about them.
    ///
    /// # Errors
    /// A wire without `[aero]` or `[wind]`, a statics failure (saying the
    /// speed), [`crate::error::CaseError`] from [`Mesh::joined`].
    pub fn prepare(
        sections: &[Section],
        spacers: &[InterphaseSpacer],
        speed: f64,
    ) -> Result<(Self, Mesh), Error> {
        Self::prepare_with(sections, spacers, None, speed)
    }

    /// As [`Self::prepare`], the wires also joined by a bundle's spacers
    /// when `bundle` is given (the wires are then its subconductors).
    ///
    /// # Errors
    /// As [`Self::prepare`].
    pub fn prepare_with(
        sections: &[Section],
        spacers: &[InterphaseSpacer],
        bundle: Option<&SubconductorBundle>,
        speed: f64,
    ) -> Result<(Self, Mesh), Error> {
        let mut wires = Self {
            sections: Vec::with_capacity(sections.len()),
            states: Vec::new(),
            spacers: spacers.to_vec(),
            bundle: bundle.cloned(),
            lengths: Vec::with_capacity(sections.len()),
        };
        for section in sections {
            section.require_aerodynamics("a stability scan")?;
            let section = with_speed(section, speed);
            wires.lengths.push(statics::reference_lengths(&section)?);
            wires.sections.push(section);
        }
        wires.states = states(&wires.sections, &wires.lengths, bundle, speed)?;
        let (mesh, _) = meshes(&wires.sections, &wires.states, spacers, bundle)?;
        Ok((wires, mesh))
    }

    /// `reference` (the line's model at the reference speed) refilled
    /// about the wires' static states at `speed` (m/s), with the line
    /// load's C_a and K_a there; `state` is the first wire's.
    ///
    /// # Errors
    /// A statics failure.
    pub fn linearised_at(&self, reference: &LinearModel, speed: f64) -> Result<Linearised, Error> {
        let sections: Vec<Section> = (self.sections.iter())
            .map(|s| with_speed(s, speed))
            .collect();
        let bundle = self.bundle.as_ref();
        let states = states(&sections, &self.lengths, bundle, speed)?;
        let (mesh, parts) = meshes(&sections, &states, &self.spacers, bundle)?;
        let wires: Vec<_> = sections.iter().zip(&states).collect();
        let load = crate::load::aerodynamic_line(&wires, &parts, &mesh.lines)
            .expect("aero and wind checked");
        let mut model = reference.clone();
        model.refill_with(mesh);
        let damping = forcing_damping(&model, &load);
        let stiffness = forcing_stiffness(&model, &load);
        Ok(Linearised {
            model,
            state: states.into_iter().next().expect("a wire"),
            damping,
            stiffness,
        })
    }

    /// The section and static state of the wire holding the line's span
    /// `span` (global in the line's mesh), and the span's index on it.
    pub fn span_owner<'a>(
        &'a self,
        mesh: &Mesh,
        span: usize,
    ) -> (&'a Section, &'a StaticState, usize) {
        let w = mesh.line_of_span(span);
        (
            &self.sections[w],
            &self.states[w],
            span - mesh.line(w).spans.start,
        )
    }
}
