//! The results header (`/case`, `/mesh`, `/static`, `/modes`, `/stability`,
//! `/aero`): checked against itself, added to a file builder, and written
//! alone as a results file without a transient.

use super::{
    as_i64, check_finite, f64_dataset, flatten3, i64_dataset, invalid, param_attr, string_dataset,
    vstr, write_atomically, write_sidecar, WrittenFiles, AXES, FORMAT,
};
use crate::error::Result;
use crate::output::xdmf;
use crate::output::{DenHartogData, ModesData, ResultsHeader, StabilityData};
use hdf5_pure::{AttrValue, FileBuilder};
use std::path::Path;

/// Checks the header's arrays against each other before anything is written.
pub(super) fn validate_header(path: &Path, h: &ResultsHeader) -> Result<()> {
    let m = &h.mesh;
    let n = m.nodes.len();
    check_finite(path, "mesh.nodes", m.nodes.iter().flatten().copied())?;
    if m.node_span.len() != n {
        return Err(invalid(
            path,
            format!("{} node spans for {n} nodes", m.node_span.len()),
        ));
    }
    if m.element_span.len() != m.elements.len() {
        return Err(invalid(
            path,
            format!(
                "{} element spans for {} elements",
                m.element_span.len(),
                m.elements.len()
            ),
        ));
    }
    if let Some(e) = m.elements.iter().position(|el| el[0] >= n || el[1] >= n) {
        return Err(invalid(
            path,
            format!("element {e} refers to a node beyond the {n} nodes"),
        ));
    }
    if !m.dofs.names.is_empty() || !m.dofs.equations.is_empty() {
        let d = m.dofs.names.len();
        if m.dofs.equations.len() != n || m.dofs.equations.iter().any(|r| r.len() != d) {
            return Err(invalid(
                path,
                format!("the DOF map must have {n} rows of {d} equations"),
            ));
        }
    }
    for s in &h.statics {
        check_finite(
            path,
            &format!("static.{}", s.name),
            s.values.iter().copied(),
        )?;
        if s.name.is_empty() || s.name.contains('/') || s.name.contains('.') {
            return Err(invalid(path, format!("static series name `{}`", s.name)));
        }
    }
    if let Some(md) = &h.modes {
        let k = md.omega.len();
        if k == 0 || md.family.len() != k || md.shapes.len() != k {
            return Err(invalid(
                path,
                format!(
                    "modes: {k} frequencies, {} families, {} shapes (need the same number, at least one)",
                    md.family.len(),
                    md.shapes.len()
                ),
            ));
        }
        if md.shapes.iter().any(|s| s.len() != n) {
            return Err(invalid(path, format!("modes: each shape needs {n} nodes")));
        }
        if !md.twist.is_empty() && (md.twist.len() != k || md.twist.iter().any(|t| t.len() != n)) {
            return Err(invalid(
                path,
                format!("modes: the twist needs {k} shapes of {n} nodes, or none"),
            ));
        }
        check_finite(path, "modes.twist", md.twist.iter().flatten().copied())?;
        check_finite(path, "modes.omega", md.omega.iter().copied())?;
        check_finite(
            path,
            "modes.shapes",
            md.shapes.iter().flatten().flatten().copied(),
        )?;
    }
    if let Some(st) = &h.stability {
        let j = st.wind_speed.len();
        if j == 0
            || st.labels.is_empty()
            || st.labels.len() != st.damping_ratio.len()
            || st.damping_ratio.iter().any(|r| r.len() != j)
        {
            return Err(invalid(
                path,
                "stability: need one label and one damping ratio per wind speed for each mode"
                    .to_string(),
            ));
        }
    }
    if let Some(dh) = &h.den_hartog {
        if dh.alpha.is_empty() || dh.alpha.len() != dh.criterion.len() {
            return Err(invalid(
                path,
                "den Hartog: need as many criterion values as angles (at least one)".to_string(),
            ));
        }
    }
    Ok(())
}

/// `each_mode`: also store each mode's shape whole (`/modes/shape_<i>`), the
/// form meshio reads from the sidecar of a file without a transient.
pub(super) fn add_header(b: &mut FileBuilder, h: &ResultsHeader, each_mode: bool) {
    b.set_attr("format", vstr(FORMAT));
    b.set_attr("title", vstr(&h.case.title));
    b.set_attr("gallop_version", vstr(env!("CARGO_PKG_VERSION")));
    b.set_attr("axes", vstr(AXES));

    let mut case = b.create_group("case");
    case.set_attr("title", vstr(&h.case.title));
    case.set_attr("source", vstr(&h.case.source));
    case.set_attr("text", vstr(&h.case.text));
    let mut params = case.create_group("parameters");
    for (key, value) in &h.case.parameters {
        params.set_attr(key, param_attr(value));
    }
    case.add_group(params.finish());
    b.add_group(case.finish());

    let m = &h.mesh;
    let n = m.nodes.len();
    let e = m.elements.len();
    let mut mesh = b.create_group("mesh");
    f64_dataset(
        &mut mesh,
        "nodes",
        &flatten3(&m.nodes),
        &[n, 3],
        "m",
        "node coordinates (x, y, z) at static equilibrium",
    );
    let elements: Vec<i64> = m.elements.iter().flatten().map(|&i| i as i64).collect();
    i64_dataset(
        &mut mesh,
        "elements",
        &elements,
        &[e, 2],
        "two-node elements, 0-based node indices",
    );
    i64_dataset(
        &mut mesh,
        "node_span",
        &as_i64(&m.node_span),
        &[n],
        "0-based span of each node",
    );
    i64_dataset(
        &mut mesh,
        "element_span",
        &as_i64(&m.element_span),
        &[e],
        "0-based span of each element",
    );
    let d = m.dofs.names.len();
    let eq: Vec<i64> = m.dofs.equations.iter().flatten().copied().collect();
    i64_dataset(
        &mut mesh,
        "dof_map",
        &eq,
        &[if d == 0 { 0 } else { n }, d],
        "global equation number of each DOF of each node (-1: constrained); columns named by the attribute `dof_names` of /mesh",
    );
    if d > 0 {
        mesh.set_attr(
            "dof_names",
            AttrValue::VarLenStringArray(m.dofs.names.clone()),
        );
    }
    b.add_group(mesh.finish());

    let mut statics = b.create_group("static");
    for s in &h.statics {
        f64_dataset(
            &mut statics,
            &s.name,
            &s.values,
            &[s.values.len()],
            &s.units,
            &s.description,
        );
    }
    b.add_group(statics.finish());

    if let Some(md) = &h.modes {
        add_modes(b, md, n, each_mode);
    }
    if let Some(st) = &h.stability {
        add_stability(b, st);
    }
    if let Some(dh) = &h.den_hartog {
        add_den_hartog(b, dh);
    }
}

fn add_modes(b: &mut FileBuilder, md: &ModesData, n: usize, each_mode: bool) {
    let k = md.omega.len();
    let mut g = b.create_group("modes");
    f64_dataset(
        &mut g,
        "omega",
        &md.omega,
        &[k],
        "rad/s",
        "circular natural frequency",
    );
    let f: Vec<f64> = md.omega.iter().map(|w| w / std::f64::consts::TAU).collect();
    f64_dataset(&mut g, "frequency", &f, &[k], "Hz", "natural frequency");
    string_dataset(&mut g, "family", &md.family, "family of each mode");
    let shapes: Vec<f64> = md.shapes.iter().flat_map(|s| flatten3(s)).collect();
    f64_dataset(
        &mut g,
        "shapes",
        &shapes,
        &[k, n, 3],
        "kg^-1/2",
        "mode shapes [mode × node × (x, y, z)], mass-normalised (φᵀ M φ = 1 with M in kg, \
         so per unit modal coordinate of 1 kg^1/2·m)",
    );
    if !md.twist.is_empty() {
        let twist: Vec<f64> = md.twist.iter().flatten().copied().collect();
        f64_dataset(
            &mut g,
            "twist",
            &twist,
            &[k, n],
            "rad kg^-1/2",
            "twist of each mode shape [mode × node] about +x (counter-clockwise in the section \
             figure), in the normalisation of /modes/shapes; 0 at a node without a twist DOF",
        );
    }
    if each_mode {
        for (i, shape) in md.shapes.iter().enumerate() {
            f64_dataset(
                &mut g,
                &xdmf::mode_dataset(i),
                &flatten3(shape),
                &[n, 3],
                "kg^-1/2",
                &format!(
                    "shape of mode {} [node × (x, y, z)], /modes/shapes[{i}] whole for the XDMF sidecar",
                    i + 1
                ),
            );
        }
    }
    b.add_group(g.finish());
}

fn add_stability(b: &mut FileBuilder, st: &StabilityData) {
    let (k, j) = (st.labels.len(), st.wind_speed.len());
    let mut g = b.create_group("stability");
    f64_dataset(
        &mut g,
        "wind_speed",
        &st.wind_speed,
        &[j],
        "m/s",
        "mean wind speed",
    );
    let z: Vec<f64> = st.damping_ratio.iter().flatten().copied().collect();
    f64_dataset(
        &mut g,
        "damping_ratio",
        &z,
        &[k, j],
        "1",
        "damping ratio [mode × wind speed]; negative: the mode gallops",
    );
    string_dataset(&mut g, "label", &st.labels, "label of each mode");
    b.add_group(g.finish());
}

fn add_den_hartog(b: &mut FileBuilder, dh: &DenHartogData) {
    let a = dh.alpha.len();
    let mut g = b.create_group("aero");
    f64_dataset(&mut g, "alpha", &dh.alpha, &[a], "rad", "angle of attack");
    f64_dataset(
        &mut g,
        "den_hartog",
        &dh.criterion,
        &[a],
        "1/rad",
        "Den Hartog criterion dC_L/dα + C_D; negative: galloping possible",
    );
    b.add_group(g.finish());
}

/// Writes a results file without a transient (`gallop modes`, `gallop
/// stability`): `/case`, `/mesh`, `/static` and whichever of `/modes`,
/// `/stability`, `/aero` the header carries, with `complete = 1`; and, when
/// there are modes, the XDMF sidecar with one grid per mode shape. Both go
/// through a temporary name and a rename.
///
/// # Errors
///
/// [`Error::Output`] naming the path if the header's arrays disagree or a
/// file cannot be written.
///
/// [`Error::Output`]: crate::error::Error::Output
pub fn write_results(path: &Path, header: &ResultsHeader) -> Result<WrittenFiles> {
    validate_header(path, header)?;
    let mut b = FileBuilder::new();
    add_header(&mut b, header, true);
    b.set_attr("complete", AttrValue::U8(1));
    b.set_attr("status", vstr("finished"));
    b.set_attr("steps_written", AttrValue::U64(0));
    write_atomically(b, path)?;
    let (xdmf, steps) = write_sidecar(path)?;
    Ok(WrittenFiles {
        hdf5: path.to_path_buf(),
        xdmf,
        steps,
    })
}
