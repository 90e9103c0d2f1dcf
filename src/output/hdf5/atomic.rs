//! Writing through a temporary sibling and a rename, and the name a run
//! that stopped early leaves its file under.

use crate::error::Result;
use crate::output::{output_error, temporary_path};
use hdf5_pure::FileBuilder;
use std::path::{Path, PathBuf};

/// Writes `b` to `path` through the temporary sibling and a rename.
pub(super) fn write_atomically(b: FileBuilder, path: &Path) -> Result<()> {
    let tmp = temporary_path(path);
    // Nothing half-written stays behind, not even under the temporary name.
    let cleanup = |reason: String| {
        let _ = std::fs::remove_file(&tmp);
        output_error(path, reason)
    };
    b.write(&tmp)
        .map_err(|e| cleanup(format!("cannot write {}: {e}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| cleanup(format!("cannot rename: {e}")))
}

/// `results.h5` → `results.incomplete.h5`, as the CSV files of a run that
/// stopped early are named.
pub(super) fn incomplete_path(path: &Path) -> PathBuf {
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    match path.extension() {
        Some(ext) => path.with_file_name(format!("{stem}.incomplete.{}", ext.to_string_lossy())),
        None => path.with_file_name(format!("{stem}.incomplete")),
    }
}
