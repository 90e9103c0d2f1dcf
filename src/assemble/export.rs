//! Matrix Market and CSV dumps of a [`LinearModel`], for checks in scipy or
//! MATLAB: `M.mtx`, `C.mtx` (the sparse part α M + β K_sparse of the
//! damping), `K_sparse.mtx` (coordinate, general, 1-based), `K_lowrank.mtx`
//! (coordinate, n × r, the entries on each span's DOFs), `C_modal.mtx`
//! (the n × N factor W of the damping's modal term; C = C.mtx + β U Uᵀ +
//! W Wᵀ, β in the comment lines) and `dofs.csv`.

use super::LinearModel;
use crate::error::Error;
use crate::error::OutputError;
use crate::linalg::ColumnBlocks;
use faer::sparse::SparseColMat;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The files [`write_dir`] produces, in order.
pub const FILES: [&str; 6] = [
    "M.mtx",
    "C.mtx",
    "K_sparse.mtx",
    "K_lowrank.mtx",
    "C_modal.mtx",
    "dofs.csv",
];

/// Writes a sparse matrix in Matrix Market coordinate format.
///
/// # Errors
/// The writer's I/O error.
pub fn write_sparse(
    out: &mut impl Write,
    a: &SparseColMat<usize, f64>,
    comment: &str,
) -> std::io::Result<()> {
    writeln!(out, "%%MatrixMarket matrix coordinate real general")?;
    writeln!(out, "% {comment}")?;
    writeln!(out, "{} {} {}", a.nrows(), a.ncols(), a.val().len())?;
    let s = a.symbolic();
    for j in 0..a.ncols() {
        let range = s.col_ptr()[j]..s.col_ptr()[j + 1];
        for (i, v) in s.row_idx()[range.clone()].iter().zip(&a.val()[range]) {
            writeln!(out, "{} {} {:.17e}", i + 1, j + 1, v)?;
        }
    }
    Ok(())
}

/// Writes the low-rank factor U in Matrix Market coordinate format, the
/// entries on each column's support: O(n) lines for a chain of spans,
/// where a dense array has n × r.
///
/// # Errors
/// The writer's I/O error.
pub fn write_blocks(out: &mut impl Write, u: &ColumnBlocks, comment: &str) -> std::io::Result<()> {
    writeln!(out, "%%MatrixMarket matrix coordinate real general")?;
    writeln!(out, "% {comment}")?;
    let entries: usize = (0..u.ncols()).map(|j| u.col(j).len()).sum();
    writeln!(out, "{} {} {}", u.nrows(), u.ncols(), entries)?;
    for j in 0..u.ncols() {
        for (i, v) in u.support(j).zip(u.col(j)) {
            writeln!(out, "{} {} {:.17e}", i + 1, j + 1, v)?;
        }
    }
    Ok(())
}

/// Writes one line per DOF: its 0-based index (the matrices' row), node,
/// 1-based span, static position x, y and z (m), and kind.
///
/// # Errors
/// The writer's I/O error.
pub fn write_dofs(out: &mut impl Write, model: &LinearModel) -> std::io::Result<()> {
    writeln!(out, "dof,node,span,x,y,z,kind")?;
    let dofs = &model.mesh.dofs;
    for i in 0..dofs.len() {
        let node = dofs.node(i);
        let n = &model.mesh.nodes[node];
        writeln!(
            out,
            "{i},{node},{},{:.6},{:.6},{:.6},{}",
            n.span + 1,
            n.x,
            n.y,
            n.z,
            dofs.kind(i).name()
        )?;
    }
    Ok(())
}

/// Writes all [`FILES`] into `dir`, which must exist. Each file is written
/// under a temporary name first; only when all are complete are they renamed
/// into place, so a failure leaves no partial result under the final names.
///
/// # Errors
/// [`Error::Output`] naming the file that could not be written.
pub fn write_dir(model: &LinearModel, dir: &Path) -> Result<(), Error> {
    if !dir.is_dir() {
        let why = if dir.exists() {
            "is a file, not a folder"
        } else {
            "does not exist"
        };
        return Err(OutputError::NotAFolder {
            path: dir.to_path_buf(),
            why,
        }
        .into());
    }
    let n = model.dof_count();
    let damping = &model.structural_damping;
    let (alpha, beta) = (damping.rayleigh.alpha, damping.rayleigh.beta);
    let modal_factor = damping.modal.as_ref().map_or_else(
        || ColumnBlocks::zeros(n, &[]),
        |m| ColumnBlocks::from_dense(m.factor.as_ref()),
    );
    let temp = |name: &str| dir.join(format!(".{name}.partial"));
    let mut written: Vec<PathBuf> = Vec::with_capacity(FILES.len());
    let result = (|| -> Result<(), Error> {
        for name in FILES {
            let path = temp(name);
            let file = std::fs::File::create(&path).map_err(|source| OutputError::Io {
                path: path.clone(),
                action: "create",
                source,
            })?;
            written.push(path.clone());
            let mut out = std::io::BufWriter::new(file);
            let r = match name {
                "M.mtx" => write_sparse(
                    &mut out,
                    &model.mass,
                    &format!("gallop mass matrix M (kg), {n} DOFs"),
                ),
                "C.mtx" => write_sparse(
                    &mut out,
                    &model.damping,
                    &format!(
                        "gallop damping, sparse part {alpha:e} M + {beta:e} K_sparse (N s/m); \
                         C = C.mtx + {beta:e} U U^T + W W^T (W: C_modal.mtx)"
                    ),
                ),
                "C_modal.mtx" => write_blocks(
                    &mut out,
                    &modal_factor,
                    &format!(
                        "gallop modal damping factor W = M Phi diag(sqrt(c)) (sqrt(kg/s)), rank {}; \
                         C = C.mtx + {beta:e} U U^T + W W^T",
                        modal_factor.ncols()
                    ),
                ),
                "K_sparse.mtx" => write_sparse(
                    &mut out,
                    &model.stiffness,
                    "gallop banded stiffness K_sparse (N/m); K = K_sparse + U U^T",
                ),
                "K_lowrank.mtx" => write_blocks(
                    &mut out,
                    &model.lowrank,
                    "gallop low-rank factor U (sqrt(N/m)), one column per span",
                ),
                _ => write_dofs(&mut out, model),
            };
            r.and_then(|()| out.flush())
                .map_err(|source| OutputError::Io {
                    path: path.clone(),
                    action: "write",
                    source,
                })?;
        }
        for name in FILES {
            std::fs::rename(temp(name), dir.join(name)).map_err(|source| OutputError::Io {
                path: dir.join(name),
                action: "rename into",
                source,
            })?;
        }
        Ok(())
    })();
    if result.is_err() {
        for path in &written {
            // Best effort: a temporary that was already renamed no longer exists.
            let _ = std::fs::remove_file(path);
        }
    }
    result
}

#[cfg(test)]
mod tests {
    use super::write_blocks;
    use crate::linalg::ColumnBlocks;

    #[test]
    fn the_low_rank_factor_round_trips_through_its_coordinate_file() {
        // Three columns on overlapping row ranges, like spans sharing clamps.
        let mut u = ColumnBlocks::zeros(9, &[0..4, 3..7, 6..9]);
        for j in 0..3 {
            for (k, v) in u.col_mut(j).iter_mut().enumerate() {
                *v = 0.1 + (j * 10 + k) as f64 / 7.0;
            }
        }
        let mut text = Vec::new();
        write_blocks(&mut text, &u, "test").unwrap();
        let text = String::from_utf8(text).unwrap();
        let mut lines = text.lines().filter(|l| !l.starts_with('%'));
        assert_eq!(lines.next(), Some("9 3 11"));
        let mut read = faer::Mat::<f64>::zeros(9, 3);
        for line in lines {
            let f: Vec<&str> = line.split(' ').collect();
            let (i, j): (usize, usize) = (f[0].parse().unwrap(), f[1].parse().unwrap());
            read[(i - 1, j - 1)] = f[2].parse().unwrap();
        }
        assert_eq!(read, u.to_dense());
    }
}
