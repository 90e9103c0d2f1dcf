//! `gallop assemble`: the linear model's matrices as Matrix Market files.

use crate::assemble::{export, LinearModel};
use crate::error::{Error, Result};
use crate::modal::{self, ModalOptions, DAMPING_ANCHOR_MODE};
use crate::model::Section;
use crate::statics;
use std::path::Path;

/// Runs `gallop assemble`: statics, assembly, the lowest modes for the
/// Rayleigh anchors, then the files into `out`.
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
    let count = DAMPING_ANCHOR_MODE.min(model.dof_count());
    let modes = modal::solve(&model, &ModalOptions::new(count))?;
    model.set_damping(modal::rayleigh_for(&modes, section.damping_ratio));
    export::write_dir(&model, out)?;
    println!(
        "{}: {} DOFs, {} stored entries per sparse matrix, rank {} span terms",
        section.title,
        model.dof_count(),
        model.pattern.nnz(),
        model.lowrank.ncols()
    );
    println!(
        "Rayleigh damping C = {:.6e} M + {:.6e} K_sparse (ratio {} at {:.4} and {:.4} rad/s)",
        model.rayleigh.alpha,
        model.rayleigh.beta,
        section.damping_ratio,
        modes.modes[0].omega,
        modes.modes[count - 1].omega
    );
    for name in export::FILES {
        println!("wrote {}", out.join(name).display());
    }
    Ok(())
}
