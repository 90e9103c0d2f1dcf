//! `gallop modes`: the lowest natural modes of a section, with the damping
//! ratio `gallop run` gives each of them; of a line of several wires
//! (`[[phase]]`), the modes of the whole line with each mode's share per
//! wire.

use crate::assemble::LinearModel;
use crate::error::OutputError;
use crate::error::{Error, Result};
use crate::mesh::Family;
use crate::modal::{self, Symmetry};
use crate::model::line::Line;
use crate::model::Section;
use crate::statics;
use serde::Serialize;
use std::path::Path;

/// One mode of the report; `span` is 1-based as in `gallop static`.
#[derive(Debug, Serialize)]
pub struct ModeReport {
    index: usize,
    omega: f64,
    frequency: f64,
    family: Family,
    symmetry: Symmetry,
    span: usize,
    modal_mass: f64,
    /// Fraction of critical damping of the structural damping a run applies,
    /// φᵀCφ / (2ω).
    damping_ratio: f64,
    /// A line of several wires: the wire holding the largest share of the
    /// mode's kinetic energy (`span` is that of the span holding the most,
    /// counted on its own wire).
    #[serde(skip_serializing_if = "Option::is_none")]
    phase: Option<String>,
    /// A line of several wires: per wire, in the case's order, the fraction
    /// of the mode's kinetic energy φᵀMφ it carries (they sum to 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    participation: Option<Vec<f64>>,
}

/// What `gallop modes --json` prints.
#[derive(Debug, Serialize)]
pub struct ModesReport {
    pub modes: Vec<ModeReport>,
}

/// [`OutputError::NonFiniteMode`] naming the first mode of `report` whose
/// frequency, modal mass or damping ratio is not finite.
fn refuse_non_finite(report: &ModesReport) -> Result<()> {
    match (report.modes.iter())
        .find(|m| !(m.omega.is_finite() && m.modal_mass.is_finite() && m.damping_ratio.is_finite()))
    {
        Some(bad) => Err(OutputError::NonFiniteMode { index: bad.index }.into()),
        None => Ok(()),
    }
}

/// The modes of a section as `gallop modes` computes them: the report, the
/// static state and linear model they are about, the shapes.
#[derive(Debug)]
pub struct Computed {
    pub report: ModesReport,
    pub state: statics::StaticState,
    pub model: LinearModel,
    /// The lowest `count` modes, shapes included.
    pub modes: crate::modal::Modes,
    pub damping: crate::assemble::Damping,
}

/// The lowest `count` modes of `section` with the damping ratio a run
/// gives each.
///
/// # Errors
/// [`Error::Usage`] for more modes than DOFs; the statics' or the
/// eigensolver's error; [`OutputError::NonFiniteMode`].
pub fn compute(section: &Section, count: usize) -> Result<Computed> {
    super::resources::check(section, super::resources::Work::Setup)?;
    let state = super::static_cmd::solve(section)?;
    super::warn_implausible(section, Some(&state));
    let model = LinearModel::new(section, &state);
    if count > model.dof_count() {
        return Err(Error::Usage(format!(
            "--count {count}: the model has only {} degrees of freedom (raise \
             mesh.elements_per_span for more modes)",
            model.dof_count()
        )));
    }
    let runs = crate::transient::MODES.min(model.dof_count());
    let (mut modes, damping) = modal::with_damping(&model, section, runs, count)?;
    modes.truncate(count);
    let report = ModesReport {
        modes: modes
            .modes
            .iter()
            .enumerate()
            .map(|(k, m)| ModeReport {
                index: m.index,
                omega: m.omega,
                frequency: m.frequency,
                family: m.family,
                symmetry: m.symmetry,
                span: m.span + 1,
                modal_mass: m.modal_mass,
                damping_ratio: damping.ratio_of(&model, modes.shapes.col(k), m.omega),
                phase: None,
                participation: None,
            })
            .collect(),
    };
    refuse_non_finite(&report)?;
    Ok(Computed {
        report,
        state,
        model,
        modes,
        damping,
    })
}

/// Runs `gallop modes`; with `out`, also writes the modes to an HDF5 file
/// (with an XDMF sidecar, one grid per mode shape).
pub fn run(case: &Path, count: usize, json: bool, out: Option<&Path>) -> Result<()> {
    let line = Line::from_file(case)?;
    if line.multi {
        if out.is_some() {
            return Err(Error::Usage(
                "--out: not yet for a line of several wires ([[phase]]); the table and \
                 --json give its modes"
                    .into(),
            ));
        }
        return run_line(&line, count, json);
    }
    let section = line.wires.into_iter().next().expect("one wire").section;
    if let Some(path) = out {
        crate::output::check_not_input(path, case)?;
        crate::output::check_output_path(path)?;
    }
    let Computed {
        report,
        state,
        model,
        modes,
        damping,
    } = compute(&section, count)?;
    if let Some(path) = out {
        let header =
            crate::output::model_data::results_header(&section, case, &state, &model, &modes);
        crate::output::write_results(path, &header)?;
    }
    if json {
        let text = serde_json::to_string_pretty(&report).map_err(OutputError::from)?;
        println!("{text}");
        return Ok(());
    }
    println!("{} ({} DOFs)", section.title, model.dof_count());
    print_table(&report, &[]);
    println!("zeta: {}", damping_note(&section, &damping));
    if report.modes.iter().any(|m| m.family == Family::Torsional) {
        println!("modal mass: of the shape scaled to a largest translation of 1 m; torsional modes: kg m^2, largest twist 1 rad");
    }
    Ok(())
}

/// The modes table; `wires` (a line's wire names) adds the phase and the
/// participation columns.
fn print_table(report: &ModesReport, wires: &[&str]) {
    print!(
        "{:>4} {:>12} {:>10} {:>13} {:>14} {:>4} {:>14} {:>9}",
        "mode",
        "omega [rad/s]",
        "f [Hz]",
        "family",
        "symmetry",
        "span",
        "modal mass [kg]",
        "zeta [1]"
    );
    if !wires.is_empty() {
        print!(" {:>8}", "phase");
        wires.iter().for_each(|w| print!(" {:>8}", w));
    }
    println!();
    for m in &report.modes {
        print!(
            "{:>4} {:>12.6} {:>10.6} {:>13} {:>14} {:>4} {:>14.3} {:>9.6}",
            m.index,
            m.omega,
            m.frequency,
            m.family.name(),
            m.symmetry.name(),
            m.span,
            m.modal_mass,
            m.damping_ratio
        );
        if let (Some(phase), Some(shares)) = (&m.phase, &m.participation) {
            print!(" {phase:>8}");
            shares.iter().for_each(|s| print!(" {s:>8.4}"));
        }
        println!();
    }
}

/// The modes of a line of several wires as `gallop modes` computes them:
/// the report and the model they are about.
#[derive(Debug)]
pub struct LineComputed {
    pub report: ModesReport,
    pub model: LinearModel,
    pub modes: crate::modal::Modes,
    pub damping: crate::assemble::Damping,
}

/// The lowest `count` modes of the whole `line` (its wires joined by its
/// interphase spacers), each with its share per wire. The damping keys are
/// the line's (shared by its wires), applied to the line's modes.
///
/// # Errors
/// As [`compute`]; a wire's statics error.
pub fn compute_line(line: &Line, count: usize) -> Result<LineComputed> {
    for w in &line.wires {
        super::resources::check(&w.section, super::resources::Work::Setup)?;
    }
    let states = super::static_cmd::solve_line(line)?;
    let model = LinearModel::of_mesh(crate::mesh::Mesh::of_line_case(line, &states)?);
    if count > model.dof_count() {
        return Err(Error::Usage(format!(
            "--count {count}: the line has only {} degrees of freedom (raise \
             mesh.elements_per_span for more modes)",
            model.dof_count()
        )));
    }
    let section = &line.wires[0].section;
    let runs = crate::transient::MODES.min(model.dof_count());
    let (modes, damping) = modal::with_damping(&model, section, runs, count)?;
    let modes = modes.truncated(count);
    let mesh = &model.mesh;
    let report = ModesReport {
        modes: (modes.modes.iter().enumerate())
            .map(|(k, m)| {
                let shape = modes.shapes.col(k);
                let shares = model.line_shares(shape);
                let phase = (0..shares.len())
                    .max_by(|&a, &b| shares[a].total_cmp(&shares[b]))
                    .expect("a wire");
                let wire = mesh.line_of_span(m.span);
                // A bundle as subconductors: its turn is its twist.
                let turns = (line.bundle.as_ref()).is_some_and(|b| {
                    crate::mesh::bundle_turn::turn_share(mesh, b.count, shape) > 0.5
                });
                ModeReport {
                    index: m.index,
                    omega: m.omega,
                    frequency: m.frequency,
                    family: if turns { Family::Torsional } else { m.family },
                    symmetry: m.symmetry,
                    span: m.span - mesh.line(wire).spans.start + 1,
                    modal_mass: m.modal_mass,
                    damping_ratio: damping.ratio_of(&model, shape, m.omega),
                    phase: Some(line.wires[phase].name.clone()),
                    participation: Some(shares),
                }
            })
            .collect(),
    };
    refuse_non_finite(&report)?;
    Ok(LineComputed {
        report,
        model,
        modes,
        damping,
    })
}

/// `gallop modes` of a line of several wires.
fn run_line(line: &Line, count: usize, json: bool) -> Result<()> {
    let LineComputed {
        report,
        model,
        damping,
        ..
    } = compute_line(line, count)?;
    if json {
        let text = serde_json::to_string_pretty(&report).map_err(OutputError::from)?;
        println!("{text}");
        return Ok(());
    }
    let names: Vec<&str> = line.wires.iter().map(|w| w.name.as_str()).collect();
    let (joints, joined) = super::line_joints(line);
    println!(
        "{} ({} wires, {joints}, {} DOFs)",
        line.title,
        names.len(),
        model.dof_count()
    );
    print_table(&report, &names);
    println!("zeta: {}", damping_note(&line.wires[0].section, &damping));
    println!(
        "phase columns: each wire's share of the mode's kinetic energy; the wires are coupled \
         by {joined} only (the towers are rigid)"
    );
    Ok(())
}

/// One line on the damping model behind the zeta column.
fn damping_note(section: &Section, damping: &crate::assemble::Damping) -> String {
    use crate::model::damping::DampingModel;
    let ratio = section.damping_ratio;
    match section.damping_model {
        DampingModel::Rayleigh { anchors_hz: [a, b] } => format!(
            "Rayleigh damping C = alpha M + beta K matched to {ratio} at {a} and {b} Hz \
             (alpha = {:.6e} 1/s, beta = {:.6e} s)",
            damping.rayleigh.alpha, damping.rayleigh.beta
        ),
        DampingModel::Modal { .. } => match &section.torsion {
            Some(t) if t.damping_ratio != ratio => format!(
                "modal damping, {ratio} on each of the lowest {} modes, {} on the torsional \
                 ones among them (damping.torsion_ratio), beta omega / 2 above them \
                 (beta = {:.6e} s; damping.modes)",
                damping.modes, t.damping_ratio, damping.rayleigh.beta
            ),
            _ => format!(
                "modal damping, {ratio} on each of the lowest {} modes, growing as \
                 zeta omega / omega_N above them (damping.modes)",
                damping.modes
            ),
        },
    }
}
