//! `gallop assemble`: the linear model's matrices as Matrix Market files.

use crate::assemble::{export, LinearModel};
use crate::error::{Error, Result};
use crate::modal;
use crate::model::Section;
use crate::statics;
use std::path::Path;

/// Runs `gallop assemble`: statics, assembly, the lowest modes and the
/// structural damping a run applies, then the files into `out`.
pub fn run(case: &Path, out: &Path) -> Result<()> {
    let section = Section::from_file(case)?;
    if !out.is_dir() {
        let why = if out.exists() {
            "is a file, not a folder"
        } else {
            "does not exist"
        };
        return Err(Error::OutputPath(format!(
            "output folder {} {why}",
            out.display()
        )));
    }
    let state = statics::solve(&section)?;
    let mut model = LinearModel::new(&section, &state);
    let runs = crate::transient::MODES.min(model.dof_count());
    let (_, damping) = modal::with_damping(&model, &section, runs, 1)?;
    model.set_damping(damping);
    export::write_dir(&model, out)?;
    println!(
        "{}: {} DOFs, {} stored entries per sparse matrix, rank {} span terms",
        section.title,
        model.dof_count(),
        model.pattern.nnz(),
        model.lowrank.ncols()
    );
    let d = &model.structural_damping;
    println!(
        "damping C = C.mtx + beta U U^T + W W^T: alpha = {:.6e} 1/s, beta = {:.6e} s, W of rank {} \
         (C_modal.mtx; ratio {} on the lowest {} modes)",
        d.rayleigh.alpha,
        d.rayleigh.beta,
        d.modal_rank(),
        section.damping_ratio,
        d.modes
    );
    for name in export::FILES {
        println!("wrote {}", out.join(name).display());
    }
    Ok(())
}
