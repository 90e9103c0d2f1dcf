//! The results table of a sweep: one row per case, written as CSV or HDF5
//! (by the file's extension), read back for `gallop merge`.
//!
//! # CSV
//! ```text
//! # gallop-sweep-1
//! # analysis: run
//! # case: meshes/three-span-section.toml
//! # grid: wind_speed_m_s=[2 3 4] x ice_angle_deg=[0 90] (6 cases)
//! # shard: 2/3                      (only in a shard's file)
//! case,wind_speed_m_s,ice_angle_deg,status,reason,...
//! 1,2,90,ok,,...
//! ```
//! Numbers are written in Rust's shortest round-trip form, whole-number
//! columns (span, steps, loops, modes) as integers, so a file read
//! back and written again is identical byte for byte; a missing value (a
//! failed case, an orbit that did not oscillate) is an empty field. Text
//! fields holding a comma or a quote are quoted as RFC 4180 says.
//!
//! # HDF5
//! Root attributes `format`, `analysis`, `case`, `grid`, `cases`, `shard`;
//! group `/sweep` with one rank-1 dataset per column (its `units` and
//! `description` attributes set), the column order in the string dataset
//! `/sweep/columns`. Missing numbers are NaN there (the `missing` attribute
//! of each numeric dataset says so).

use super::columns::{column, Kind};
use crate::error::{Error, Result};
use crate::output::hdf5::{sweep_file, SweepDataset};
use std::path::Path;

/// Identifies the table layout; bumped when it changes incompatibly.
pub const FORMAT: &str = "gallop-sweep-1";

/// One value of the table.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Int(i64),
    /// `None`: no value (failed case, no orbit).
    Num(Option<f64>),
    Text(String),
}

impl Cell {
    fn to_csv(&self, kind: Kind) -> String {
        match self {
            Cell::Int(i) => i.to_string(),
            Cell::Num(Some(x)) if kind == Kind::Count => {
                debug_assert_eq!(x.fract(), 0.0, "a count column holds {x}");
                format!("{}", *x as i64)
            }
            Cell::Num(Some(x)) => format!("{x:?}"),
            Cell::Num(None) => String::new(),
            Cell::Text(s) if s.contains([',', '"', '\n', '\r']) => {
                format!("\"{}\"", s.replace('"', "\"\""))
            }
            Cell::Text(s) => s.clone(),
        }
    }

    fn from_csv(text: &str, kind: Kind) -> Option<Cell> {
        Some(match kind {
            Kind::Int => Cell::Int(text.parse().ok()?),
            Kind::Num | Kind::Count if text.is_empty() => Cell::Num(None),
            Kind::Count => Cell::Num(Some(text.parse::<i64>().ok()? as f64)),
            Kind::Num => Cell::Num(Some(text.parse().ok().filter(|x: &f64| x.is_finite())?)),
            Kind::Text => Cell::Text(text.to_string()),
        })
    }
}

/// What identifies a sweep: shards of one sweep share all of it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Identity {
    /// "run" or "stability".
    pub analysis: String,
    /// The case file as given on the command line.
    pub case: String,
    /// [`super::Grid::describe`].
    pub grid: String,
    /// Cases of the whole grid.
    pub cases: usize,
}

/// A sweep's results, one row per case, in case order.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub identity: Identity,
    /// `K/N` for a shard's table, `None` for a whole sweep.
    pub shard: Option<String>,
    /// Column names, each known to [`column`](fn@column).
    pub columns: Vec<String>,
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    /// The values of column `name`.
    pub fn column(&self, name: &str) -> Option<Vec<&Cell>> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| &r[j]).collect())
    }

    /// Writes the table to `path` (`.csv` or `.h5`) through a temporary
    /// sibling and a rename, so the path never holds half a table.
    ///
    /// # Errors
    /// [`Error::Output`] naming the path.
    pub fn write(&self, path: &Path) -> Result<()> {
        match Format::of(path)? {
            Format::Csv => crate::output::write_text(path, &self.to_csv()),
            Format::Hdf5 => sweep_file::write(path, &self.hdf5_metadata(), &self.datasets()),
        }
    }

    /// Reads a table written by [`Self::write`].
    ///
    /// # Errors
    /// [`Error::Usage`] naming the path and what is wrong with it (a file the
    /// user gave that is missing or not a sweep table).
    pub fn read(path: &Path) -> Result<Table> {
        match Format::of(path)? {
            Format::Csv => {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| Error::Usage(format!("{}: cannot read: {e}", path.display())))?;
                Self::from_csv(&text).map_err(|e| {
                    Error::Usage(format!("{}: not a sweep table: {e}", path.display()))
                })
            }
            Format::Hdf5 => {
                let (meta, data) =
                    sweep_file::read(path).map_err(|e| Error::Usage(e.to_string()))?;
                Self::from_hdf5(meta, data).map_err(|e| {
                    Error::Usage(format!("{}: not a sweep table: {e}", path.display()))
                })
            }
        }
    }

    fn to_csv(&self) -> String {
        let id = &self.identity;
        let mut s = format!(
            "# {FORMAT}\n# analysis: {}\n# case: {}\n# grid: {}\n",
            id.analysis, id.case, id.grid
        );
        if let Some(shard) = &self.shard {
            s += &format!("# shard: {shard}\n");
        }
        s += &self.columns.join(",");
        s.push('\n');
        let kinds = kinds_of(&self.columns).expect("every column is known");
        for row in &self.rows {
            let cells: Vec<String> = row.iter().zip(&kinds).map(|(c, &k)| c.to_csv(k)).collect();
            s += &cells.join(",");
            s.push('\n');
        }
        s
    }

    fn from_csv(text: &str) -> std::result::Result<Table, String> {
        let mut lines = text.lines();
        if lines.next() != Some(&format!("# {FORMAT}")) {
            return Err(format!("the first line is not `# {FORMAT}`"));
        }
        let mut meta = std::collections::HashMap::new();
        let mut header = None;
        for line in lines.by_ref() {
            match line.strip_prefix("# ") {
                Some(m) => {
                    let (k, v) = m
                        .split_once(": ")
                        .ok_or(format!("bad comment line {m:?}"))?;
                    meta.insert(k.to_string(), v.to_string());
                }
                None => {
                    header = Some(line);
                    break;
                }
            }
        }
        let columns: Vec<String> = header
            .ok_or("no header row")?
            .split(',')
            .map(str::to_string)
            .collect();
        let kinds = kinds_of(&columns)?;
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            let fields = split_csv(line);
            if fields.len() != columns.len() {
                return Err(format!(
                    "row {} has {} fields, the header {}",
                    k + 1,
                    fields.len(),
                    columns.len()
                ));
            }
            let row = fields
                .iter()
                .zip(&kinds)
                .map(|(f, &kind)| Cell::from_csv(f, kind))
                .collect::<Option<Vec<Cell>>>()
                .ok_or(format!("row {}: a value does not parse", k + 1))?;
            rows.push(row);
        }
        let get = |k: &str| meta.get(k).cloned().ok_or(format!("no `# {k}:` line"));
        let identity = Identity {
            analysis: get("analysis")?,
            case: get("case")?,
            grid: get("grid")?,
            cases: cases_in(&get("grid")?)?,
        };
        Ok(Table {
            identity,
            shard: meta.get("shard").cloned(),
            columns,
            rows,
        })
    }

    fn hdf5_metadata(&self) -> Vec<(&'static str, String)> {
        let id = &self.identity;
        vec![
            ("format", FORMAT.to_string()),
            ("analysis", id.analysis.clone()),
            ("case", id.case.clone()),
            ("grid", id.grid.clone()),
            ("shard", self.shard.clone().unwrap_or_default()),
        ]
    }

    fn datasets(&self) -> Vec<SweepDataset> {
        self.columns
            .iter()
            .enumerate()
            .map(|(j, name)| {
                let info = column(name).expect("every column is known");
                let cells = self.rows.iter().map(|r| &r[j]);
                let data = match info.kind {
                    Kind::Int => sweep_file::Data::Int(
                        cells
                            .map(|c| match c {
                                Cell::Int(i) => *i,
                                _ => unreachable!("column kinds are checked on insertion"),
                            })
                            .collect(),
                    ),
                    Kind::Num | Kind::Count => sweep_file::Data::Num(
                        cells
                            .map(|c| match c {
                                Cell::Num(x) => x.unwrap_or(f64::NAN),
                                _ => unreachable!("column kinds are checked on insertion"),
                            })
                            .collect(),
                    ),
                    Kind::Text => sweep_file::Data::Text(
                        cells
                            .map(|c| match c {
                                Cell::Text(s) => s.clone(),
                                _ => unreachable!("column kinds are checked on insertion"),
                            })
                            .collect(),
                    ),
                };
                SweepDataset {
                    name: name.clone(),
                    units: info.units,
                    description: info.description,
                    data,
                }
            })
            .collect()
    }

    fn from_hdf5(
        meta: Vec<(String, String)>,
        data: Vec<(String, sweep_file::Data)>,
    ) -> std::result::Result<Table, String> {
        let get = |k: &str| {
            meta.iter()
                .find(|(m, _)| m == k)
                .map(|(_, v)| v.clone())
                .ok_or(format!("no `{k}` attribute"))
        };
        if get("format")? != FORMAT {
            return Err(format!("the format is not {FORMAT}"));
        }
        let columns: Vec<String> = data.iter().map(|(n, _)| n.clone()).collect();
        let kinds = kinds_of(&columns)?;
        let rows_count = data.first().map_or(0, |(_, d)| d.len());
        let mut rows = vec![Vec::with_capacity(columns.len()); rows_count];
        for ((name, d), kind) in data.iter().zip(kinds) {
            if d.len() != rows_count {
                return Err(format!("column {name} has {} rows", d.len()));
            }
            for (i, row) in rows.iter_mut().enumerate() {
                row.push(match (d, kind) {
                    (sweep_file::Data::Int(v), Kind::Int) => Cell::Int(v[i]),
                    (sweep_file::Data::Num(v), Kind::Num | Kind::Count) => {
                        Cell::Num(Some(v[i]).filter(|x| x.is_finite()))
                    }
                    (sweep_file::Data::Text(v), Kind::Text) => Cell::Text(v[i].clone()),
                    _ => return Err(format!("column {name} has the wrong type")),
                });
            }
        }
        let grid = get("grid")?;
        let shard = get("shard")?;
        Ok(Table {
            identity: Identity {
                analysis: get("analysis")?,
                case: get("case")?,
                cases: cases_in(&grid)?,
                grid,
            },
            shard: Some(shard).filter(|s| !s.is_empty()),
            columns,
            rows,
        })
    }
}

/// Joins the tables of the shards of one sweep into the table of the whole
/// sweep, rows in case order.
///
/// # Errors
/// [`Error::Usage`] if the tables come from different sweeps, if a case is
/// in two of them or if a case of the grid is in none.
pub fn merge(tables: Vec<(String, Table)>) -> Result<Table> {
    let (first_name, first) = tables
        .first()
        .ok_or_else(|| Error::Usage("gallop merge needs at least one table".into()))?;
    let identity = first.identity.clone();
    let columns = first.columns.clone();
    let mut rows: Vec<Option<Vec<Cell>>> = vec![None; identity.cases];
    for (name, t) in &tables {
        if t.identity != identity || t.columns != columns {
            return Err(Error::Usage(format!(
                "{name} is not a shard of the sweep of {first_name} (analysis, case, grid or \
                 columns differ)"
            )));
        }
        let case = columns.iter().position(|c| c == "case").expect("known");
        for row in &t.rows {
            let Cell::Int(i) = row[case] else {
                unreachable!("the case column is an integer column")
            };
            let slot = usize::try_from(i)
                .ok()
                .and_then(|i| rows.get_mut(i))
                .ok_or_else(|| Error::Usage(format!("{name}: case {i} is not in the grid")))?;
            if slot.replace(row.clone()).is_some() {
                return Err(Error::Usage(format!("{name}: case {i} is in two tables")));
            }
        }
    }
    let missing: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].is_none()).collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(|i| i.to_string()).collect();
        return Err(Error::Usage(format!(
            "{} of the {} cases are in no table (cases {}{}): a shard is missing",
            missing.len(),
            identity.cases,
            shown.join(", "),
            if missing.len() > 10 { ", …" } else { "" }
        )));
    }
    Ok(Table {
        identity,
        shard: None,
        columns,
        rows: rows.into_iter().flatten().collect(),
    })
}

enum Format {
    Csv,
    Hdf5,
}

impl Format {
    fn of(path: &Path) -> Result<Format> {
        match path.extension().and_then(|e| e.to_str()) {
            Some("csv") => Ok(Format::Csv),
            Some("h5" | "hdf5") => Ok(Format::Hdf5),
            _ => Err(Error::Usage(format!(
                "{}: a sweep table ends in .csv or .h5",
                path.display()
            ))),
        }
    }
}

fn kinds_of(columns: &[String]) -> std::result::Result<Vec<Kind>, String> {
    columns
        .iter()
        .map(|c| {
            column(c)
                .map(|i| i.kind)
                .ok_or(format!("unknown column {c:?}"))
        })
        .collect()
}

/// The case count at the end of a grid description, `(… N cases)`.
fn cases_in(grid: &str) -> std::result::Result<usize, String> {
    grid.rsplit_once('(')
        .and_then(|(_, n)| n.strip_suffix(" cases)").or(n.strip_suffix(" case)")))
        .and_then(|n| n.parse().ok())
        .ok_or(format!("the grid line {grid:?} does not end in (N cases)"))
}

/// Splits one CSV line, honouring quoted fields.
fn split_csv(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        let field = fields.last_mut().expect("one field at least");
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => fields.push(String::new()),
            c => field.push(c),
        }
    }
    fields
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> Table {
        Table {
            identity: Identity {
                analysis: "run".into(),
                case: "x.toml".into(),
                grid: "wind_speed_m_s=[1 2] (2 cases)".into(),
                cases: 2,
            },
            shard: None,
            columns: ["case", "wind_speed_m_s", "status", "reason"]
                .map(String::from)
                .to_vec(),
            rows: vec![
                vec![
                    Cell::Int(0),
                    Cell::Num(Some(0.1 + 0.2)),
                    Cell::Text("ok".into()),
                    Cell::Text(String::new()),
                ],
                vec![
                    Cell::Int(1),
                    Cell::Num(None),
                    Cell::Text("failed".into()),
                    Cell::Text("diverged, at \"t\" = 3 s".into()),
                ],
            ],
        }
    }

    #[test]
    fn csv_round_trips_exactly() {
        let t = table();
        let text = t.to_csv();
        let back = Table::from_csv(&text).unwrap();
        assert_eq!(back, t);
        assert_eq!(back.to_csv(), text);
    }

    #[test]
    fn whole_number_columns_are_written_as_integers() {
        let mut t = table();
        t.columns.push("span".into());
        t.rows[0].push(Cell::Num(Some(2.0)));
        t.rows[1].push(Cell::Num(None));
        let text = t.to_csv();
        assert!(text.contains(",ok,,2\n"), "{text}");
        assert!(!text.contains("2.0"), "{text}");
        assert_eq!(Table::from_csv(&text).unwrap(), t);
        assert!(Table::from_csv(&text.replace(",ok,,2\n", ",ok,,2.5\n")).is_err());
    }

    #[test]
    fn merge_needs_every_case_once() {
        let t = table();
        let mut a = t.clone();
        a.rows.truncate(1);
        a.shard = Some("1/2".into());
        let mut b = t.clone();
        b.rows.remove(0);
        b.shard = Some("2/2".into());
        let merged = merge(vec![("b".into(), b.clone()), ("a".into(), a.clone())]).unwrap();
        assert_eq!(merged, t);
        assert!(merge(vec![("a".into(), a.clone())]).is_err());
        assert!(merge(vec![("a".into(), a.clone()), ("a2".into(), a)]).is_err());
    }
}
