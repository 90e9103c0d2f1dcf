//! Loads on the DOFs: the [`Forcing`] interface the integrators and the
//! stability analysis call, the aerodynamic load ([`aero::AeroLoad`]), and
//! [`Loads`], a list of forcings applied in turn (point dampers and devices
//! join it as further parts).
//!
//! Every force is the generalised force (N) on the DOFs of the mesh's
//! numbering (`crate::mesh::DofMap`), written into caller-owned vectors.

pub mod aero;
pub mod bundle_aero;
pub mod bundle_statics;
pub mod line;

pub use aero::AeroLoad;
pub use bundle_aero::BundleAero;
pub use line::LineLoad;

/// The aerodynamic load of `section` on `mesh` (meshed about `state`): a
/// bundle's ([`BundleAero`]) or a single conductor's ([`AeroLoad`]); `None`
/// without `[aero]` and `[wind]`.
pub fn aerodynamic(
    section: &crate::model::Section,
    state: &crate::statics::StaticState,
    mesh: &crate::mesh::Mesh,
) -> Option<Box<dyn Part>> {
    if section.bundle.is_some() {
        return BundleAero::new(section, state, mesh).map(|b| Box::new(b) as Box<dyn Part>);
    }
    AeroLoad::new(section, state, mesh).map(|a| Box::new(a) as Box<dyn Part>)
}

/// The aerodynamic load of a line (issue 23): each wire's
/// ([`aerodynamic`], its own section, tables and diameter) built on its own
/// mesh `parts[w]` (meshed about `wires[w].1`) and placed at `lines[w]` of
/// the line's mesh; `None` if a wire has no `[aero]` and `[wind]`.
pub fn aerodynamic_line(
    wires: &[(&crate::model::Section, &crate::statics::StaticState)],
    parts: &[crate::mesh::Mesh],
    lines: &[crate::mesh::LineMesh],
) -> Option<LineLoad> {
    let loads = (wires.iter().zip(parts))
        .map(|((section, state), mesh)| aerodynamic(section, state, mesh))
        .collect::<Option<Vec<_>>>()?;
    Some(LineLoad::new(loads.into_iter().zip(lines.iter().cloned())))
}

/// An external load on the DOFs: aerodynamics, a dashpot, or anything else.
pub trait Forcing {
    /// Writes into `f` the generalised force (N; N·m on a twist DOF) on
    /// every DOF at time `t` (s) for displacements `q` (m; rad on a twist
    /// DOF) and velocities `v` (m/s; rad/s).
    fn force(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]);

    /// Adds the same force into `f`; `scratch` (as long as `f`) is free
    /// workspace. The default writes into `scratch` and adds it; a forcing
    /// on a few DOFs overrides it to add in place.
    fn add_force(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64], scratch: &mut [f64]) {
        self.force(t, q, v, scratch);
        for (f, s) in f.iter_mut().zip(scratch.iter()) {
            *f += s;
        }
    }

    /// Whether the force depends on q or v (the implicit schemes then iterate
    /// within each step).
    fn depends_on_state(&self) -> bool {
        true
    }

    /// The linearisation about the static state at rest: calls
    /// `entry(row, col, ∂f_row/∂v_col)` (N·s/m) for every contribution
    /// (repeated pairs add up); minus the forcing's damping matrix. The
    /// default, nothing, is right for a force that does not depend on v; a
    /// forcing that does overrides it, or the stability analysis misses it.
    fn velocity_jacobian(&self, _entry: &mut dyn FnMut(usize, usize, f64)) {}

    /// The linearisation about the static state at rest in displacement:
    /// calls `entry(row, col, ∂f_row/∂q_col)` (N/m) for every contribution
    /// (repeated pairs add up); minus the forcing's stiffness matrix (the
    /// aerodynamic stiffness K_a of the twist). The default, nothing, is
    /// right for a force that does not depend on q; a forcing that does
    /// overrides it, or the stability analysis misses it.
    fn displacement_jacobian(&self, _entry: &mut dyn FnMut(usize, usize, f64)) {}

    /// N, adds into `load` (global x, y, z) what the latest [`Self::force`]
    /// put on node `node`, whether or not the node has DOFs: at a support,
    /// the share the support carries directly. The default, nothing, is
    /// right for a forcing that loads no support node.
    fn add_nodal_load(&self, _node: usize, _load: &mut [f64; 3]) {}
}

/// No load: free vibration.
#[derive(Debug, Clone, Copy, Default)]
pub struct FreeVibration;

impl Forcing for FreeVibration {
    fn force(&mut self, _: f64, _: &[f64], _: &[f64], f: &mut [f64]) {
        f.fill(0.0);
    }

    fn depends_on_state(&self) -> bool {
        false
    }
}

/// A forcing that can be one part of [`Loads`]: shareable between threads
/// (runs from several starts go in parallel) and cloned with its list.
pub trait Part: Forcing + Send + Sync {
    /// A boxed copy.
    fn boxed_clone(&self) -> Box<dyn Part>;
}

impl<T: Forcing + Clone + Send + Sync + 'static> Part for T {
    fn boxed_clone(&self) -> Box<dyn Part> {
        Box::new(self.clone())
    }
}

/// The forcings of a model, applied in turn: their forces add up. Empty is
/// free vibration. Evaluating it allocates nothing: the workspace of
/// [`Forcing::add_force`] is sized with the DOF count once.
pub struct Loads {
    parts: Vec<Box<dyn Part>>,
    scratch: Vec<f64>,
}

impl Clone for Loads {
    fn clone(&self) -> Self {
        Self {
            parts: self.parts.iter().map(|p| p.boxed_clone()).collect(),
            scratch: self.scratch.clone(),
        }
    }
}

impl std::fmt::Debug for Loads {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Loads")
            .field("parts", &self.parts.len())
            .finish()
    }
}

impl Loads {
    /// No forcing yet on a model of `dofs` DOFs: free vibration.
    pub fn new(dofs: usize) -> Self {
        Self {
            parts: Vec::new(),
            scratch: vec![0.0; dofs],
        }
    }

    /// Appends `part`.
    pub fn push(&mut self, part: impl Part + 'static) {
        self.parts.push(Box::new(part));
    }

    /// Appends a part already boxed.
    pub fn push_boxed(&mut self, part: Box<dyn Part>) {
        self.parts.push(part);
    }

    /// Whether there is no forcing (free vibration).
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// Number of forcings.
    pub fn len(&self) -> usize {
        self.parts.len()
    }
}

impl Forcing for Loads {
    fn force(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        let Some((first, rest)) = self.parts.split_first_mut() else {
            f.fill(0.0);
            return;
        };
        first.force(t, q, v, f);
        for part in rest {
            part.add_force(t, q, v, f, &mut self.scratch);
        }
    }

    fn add_force(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64], scratch: &mut [f64]) {
        for part in &mut self.parts {
            part.add_force(t, q, v, f, scratch);
        }
    }

    fn depends_on_state(&self) -> bool {
        self.parts.iter().any(|p| p.depends_on_state())
    }

    fn velocity_jacobian(&self, entry: &mut dyn FnMut(usize, usize, f64)) {
        for part in &self.parts {
            part.velocity_jacobian(entry);
        }
    }

    fn displacement_jacobian(&self, entry: &mut dyn FnMut(usize, usize, f64)) {
        for part in &self.parts {
            part.displacement_jacobian(entry);
        }
    }

    fn add_nodal_load(&self, node: usize, load: &mut [f64; 3]) {
        for part in &self.parts {
            part.add_nodal_load(node, load);
        }
    }
}
