//! `gallop modes`: the lowest natural modes of a section, with the damping
//! ratio `gallop run` gives each of them.

use crate::assemble::LinearModel;
use crate::error::OutputError;
use crate::error::{Error, Result};
use crate::mesh::Family;
use crate::modal::{self, Symmetry};
use crate::model::Section;
use crate::statics;
use rayon::prelude::*;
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
}

/// What `gallop modes --json` prints.
#[derive(Debug, Serialize)]
pub struct ModesReport {
    pub modes: Vec<ModeReport>,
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
        modes: (modes.modes.par_iter().enumerate())
            .map(|(k, m)| ModeReport {
                index: m.index,
                omega: m.omega,
                frequency: m.frequency,
                family: m.family,
                symmetry: m.symmetry,
                span: m.span + 1,
                modal_mass: m.modal_mass,
                damping_ratio: damping.ratio_of(&model, modes.shapes.col(k), m.omega),
            })
            .collect(),
    };
    if let Some(bad) = report
        .modes
        .iter()
        .find(|m| !(m.omega.is_finite() && m.modal_mass.is_finite() && m.damping_ratio.is_finite()))
    {
        return Err(OutputError::NonFiniteMode { index: bad.index }.into());
    }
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
    let section = Section::from_file(case)?;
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
    println!(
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
    for m in &report.modes {
        println!(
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
    }
    println!("zeta: {}", damping_note(&section, &damping));
    if report.modes.iter().any(|m| m.family == Family::Torsional) {
        println!("modal mass: of the shape scaled to a largest translation of 1 m; torsional modes: kg m^2, largest twist 1 rad");
    }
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
