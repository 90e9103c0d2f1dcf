//! The CSV time series of `gallop run --csv`: `monitors.csv` (m, per
//! monitor its horizontal y and vertical z displacement; rad, its twist
//! about +x in a case with torsion), `span_tension.csv`
//! (N, per span the added horizontal tension; in the nonlinear geometry
//! also per span the largest and least element tension, N, and the number
//! of slack elements at the sample) and `support_reactions.csv` (N, per
//! support the force on it along x, y, z), one row a sample, time in s.

use crate::error::{Error, OutputError, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// `monitors.csv`, `span_tension.csv` and `support_reactions.csv`, written
/// under temporary names and renamed when the run completes.
pub struct CsvSink {
    dir: PathBuf,
    monitors: std::io::BufWriter<std::fs::File>,
    tension: std::io::BufWriter<std::fs::File>,
    reactions: std::io::BufWriter<std::fs::File>,
    /// Whether `monitors.csv` has a twist column per monitor.
    twist: bool,
}

/// One span's element tensions at one sample of a nonlinear run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionExtremes {
    /// N, the largest and least element tension.
    pub max: f64,
    pub min: f64,
    /// Elements at zero tension (slack).
    pub slack: usize,
}

const CSV_FILES: [&str; 3] = ["monitors.csv", "span_tension.csv", "support_reactions.csv"];

/// A monitor's column prefix in `monitors.csv`: `span{j}` for a mid-span,
/// else its label with every character but letters, digits, `-` and `.`
/// turned into `_`.
pub fn column_prefix(label: &str, span: usize, midspan: bool) -> String {
    if midspan {
        return format!("span{}", span + 1);
    }
    label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

impl CsvSink {
    /// `prefixes`: the column prefix of each monitor, in recording order;
    /// `twist`: whether each monitor also gets its twist column;
    /// `tension`: whether each span also gets its [`TensionExtremes`]
    /// columns (a nonlinear run).
    pub fn create(
        dir: &Path,
        spans: usize,
        prefixes: &[String],
        (twist, tension_columns): (bool, bool),
    ) -> Result<Self> {
        let fail = |source| OutputError::Io {
            path: dir.to_path_buf(),
            action: "write",
            source,
        };
        std::fs::create_dir_all(dir).map_err(fail)?;
        let open = |name: &str| -> Result<std::io::BufWriter<std::fs::File>> {
            let path = dir.join(format!("{name}.tmp"));
            std::fs::File::create(&path)
                .map(std::io::BufWriter::new)
                .map_err(|source| {
                    OutputError::Io {
                        path,
                        action: "create",
                        source,
                    }
                    .into()
                })
        };
        let mut monitors = open(CSV_FILES[0])?;
        let mut tension = open(CSV_FILES[1])?;
        let mut reactions = open(CSV_FILES[2])?;
        let mut header_m = String::from("t_s");
        let mut header_t = String::from("t_s");
        let mut header_r = String::from("t_s");
        for p in prefixes {
            header_m += &format!(",{p}_horizontal_m,{p}_vertical_m");
            if twist {
                header_m += &format!(",{p}_twist_rad");
            }
        }
        for j in 1..=spans {
            header_t += &format!(",span{j}_h_N");
        }
        if tension_columns {
            for j in 1..=spans {
                header_t +=
                    &format!(",span{j}_max_tension_N,span{j}_min_tension_N,span{j}_slack_elements");
            }
        }
        for i in 1..=spans + 1 {
            header_r += &format!(",support{i}_Rx_N,support{i}_Ry_N,support{i}_Rz_N");
        }
        writeln!(monitors, "{header_m}").map_err(fail)?;
        writeln!(tension, "{header_t}").map_err(fail)?;
        writeln!(reactions, "{header_r}").map_err(fail)?;
        Ok(Self {
            dir: dir.to_path_buf(),
            monitors,
            tension,
            reactions,
            twist,
        })
    }

    /// Writes the sample at `t` (s): `displacement` (m, per mesh node,
    /// global x, y, z) and, in files with twist columns, `twist` (rad, per
    /// mesh node) at the monitored `nodes`, the spans' added tension `h` (N)
    /// and, in files with tension columns, their `extremes`, and the
    /// supports' `reactions` (N).
    pub fn sample(
        &mut self,
        t: f64,
        displacement: &[[f64; 3]],
        twist: &[f64],
        (h, extremes): (&[f64], &[TensionExtremes]),
        reactions: &[[f64; 3]],
        nodes: &[usize],
    ) -> Result<()> {
        let fail = |source| {
            Error::from(OutputError::Io {
                path: self.dir.clone(),
                action: "write",
                source,
            })
        };
        write!(self.monitors, "{t}").map_err(fail)?;
        for &n in nodes {
            let d = displacement[n];
            write!(self.monitors, ",{},{}", d[1], d[2]).map_err(fail)?;
            if self.twist {
                write!(self.monitors, ",{}", twist[n]).map_err(fail)?;
            }
        }
        writeln!(self.monitors).map_err(fail)?;
        write!(self.tension, "{t}").map_err(fail)?;
        for x in h {
            write!(self.tension, ",{x}").map_err(fail)?;
        }
        for e in extremes {
            write!(self.tension, ",{},{},{}", e.max, e.min, e.slack).map_err(fail)?;
        }
        writeln!(self.tension).map_err(fail)?;
        write!(self.reactions, "{t}").map_err(fail)?;
        for r in reactions {
            write!(self.reactions, ",{},{},{}", r[0], r[1], r[2]).map_err(fail)?;
        }
        writeln!(self.reactions).map_err(fail)
    }

    /// Renames the files into place (complete) or to `*.incomplete.csv`,
    /// removing the other name's file of an earlier run.
    pub fn close(mut self, complete: bool) -> Result<Vec<PathBuf>> {
        let fail = |source| {
            Error::from(OutputError::Io {
                path: self.dir.clone(),
                action: "write",
                source,
            })
        };
        // A file that did not flush (a full disk) is renamed incomplete too.
        let flushed = [
            self.monitors.flush(),
            self.tension.flush(),
            self.reactions.flush(),
        ]
        .into_iter()
        .collect::<std::io::Result<()>>();
        let complete = complete && flushed.is_ok();
        let renamed = CSV_FILES
            .iter()
            .map(|name| {
                let from = self.dir.join(format!("{name}.tmp"));
                let finished = self.dir.join(name);
                let stopped = self.dir.join(name.replace(".csv", ".incomplete.csv"));
                let (to, stale) = if complete {
                    (finished, stopped)
                } else {
                    (stopped, finished)
                };
                std::fs::rename(&from, &to).map_err(|source| OutputError::Io {
                    path: to.clone(),
                    action: "rename into",
                    source,
                })?;
                // The other name, left by an earlier run in this folder,
                // would pass for this run's result.
                match std::fs::remove_file(&stale) {
                    Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(fail(e)),
                    _ => {}
                }
                Ok(to)
            })
            .collect();
        flushed.map_err(fail)?;
        renamed
    }
}
