//! The study file: a CSV table with one row per grid point, headed by a `#` line that holds the study's
//! definition (the grid and the resolved base run) as JSON.
//!
//! A running study appends each finished point and flushes it, so an interrupted study keeps its
//! points; opening the file again for the same study reads them, and for another study refuses it. A
//! complete file (and a merge of shard files) is written sorted by point index, so that a single run and
//! a merge of shards give the same bytes.

use super::atomic::{WriteError, write_atomic};
use super::figure::csv_field;
use super::run_record::{RunFigures, RunInputs};
use crate::dynamics::params::ImpactPosition;
use crate::studies::{Grid, PointInputs, PointResult};
use crate::units::{m_to_mm, n_to_kn};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// What the first line of a study file starts with.
const MARK: &str = "# wheelflat-study ";

/// The columns, inputs first, then the run's figures (named like `simulate --json`), then `error`.
pub const COLUMNS: [&str; 27] = [
    "index",
    "key",
    "speed_kmh",
    "depth_mm",
    "alpha",
    "beta",
    "gamma",
    "gamma_requested",
    "model",
    "impact_at",
    "input",
    "preset",
    "p1_kn",
    "p1_time_ms",
    "min_force_kn",
    "contact_loss_ms",
    "static_load_kn",
    "p2_kn",
    "p2_jenkins_kn",
    "dip_angle_mrad",
    "contact_shift_mm",
    "p1_min_over_positions_kn",
    "impact_at_p1_min",
    "dofs",
    "steps",
    "dt_s",
    "error",
];

/// Everything a study is made of; two files belong to the same study when their definitions are equal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyDefinition {
    pub grid: Grid,
    /// The run every point starts from (the resolved preset, flat, input mode, section, speed).
    pub base: RunInputs,
    /// Impact positions each point sweeps across a span, if it sweeps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impact_sweep: Option<usize>,
}

#[derive(Debug, thiserror::Error)]
pub enum StudyFileError {
    #[error("cannot read {}: {source}", .path.display())]
    Read { path: PathBuf, source: std::io::Error },
    #[error("cannot write {}: {source}", .path.display())]
    Append { path: PathBuf, source: std::io::Error },
    #[error("{}, line {line}: {message}", .path.display())]
    Format {
        path: PathBuf,
        line: usize,
        message: String,
    },
    #[error(
        "{} holds a different study ({what} differs: {detail}); give another --out or remove the file",
        .path.display()
    )]
    Mismatch {
        path: PathBuf,
        what: String,
        detail: String,
    },
    #[error("nothing to merge")]
    NothingToMerge,
    #[error(transparent)]
    Capped(#[from] crate::files::ReadError),
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// One row as text, with its point index.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub index: usize,
    pub line: String,
}

impl Row {
    /// The row of a finished point.
    pub fn of(result: &PointResult, p2_cutoff_hz: f64) -> Self {
        let mut cells = input_cells(result.index, &result.key, &result.inputs);
        match &result.outcome {
            Ok(summary) => {
                let f = RunFigures::new(summary, p2_cutoff_hz);
                cells.extend(
                    [
                        f.p1_kn,
                        f.p1_time_ms,
                        f.min_force_kn,
                        f.contact_loss_ms,
                        f.static_load_kn,
                        f.p2_kn,
                    ]
                    .map(|x| x.to_string()),
                );
                cells.push(f.p2_jenkins_kn.map_or(String::new(), |x| x.to_string()));
                cells.push(f.dip_angle_mrad.to_string());
                cells.push(f.contact_shift_mm.to_string());
                match &result.sweep {
                    Some(sw) => {
                        cells.push(n_to_kn(sw.p1_min).to_string());
                        cells.push(sw.at_min.to_string());
                    }
                    None => cells.extend([String::new(), String::new()]),
                }
                cells.push(f.dofs.to_string());
                cells.push(f.steps.to_string());
                cells.push(f.dt_s.to_string());
                cells.push(String::new());
            }
            Err(e) => {
                cells.extend(std::iter::repeat_n(String::new(), COLUMNS.len() - cells.len() - 1));
                cells.push(csv_field(&e.replace(['\n', '\r'], " ")));
            }
        }
        Row {
            index: result.index,
            line: cells.join(","),
        }
    }

    /// A row of the point's inputs alone (its figures empty): what a row of that point must start with.
    pub fn of_inputs(index: usize, key: &str, inputs: &PointInputs) -> Self {
        let mut cells = input_cells(index, key, inputs);
        cells.resize(COLUMNS.len(), String::new());
        Row {
            index,
            line: cells.join(","),
        }
    }

    /// The row's cells by column name (the error unquoted).
    pub fn cells(&self) -> BTreeMap<&'static str, String> {
        let mut parts: Vec<String> = self.line.splitn(COLUMNS.len(), ',').map(str::to_string).collect();
        if let Some(last) = parts.last_mut()
            && last.starts_with('"')
        {
            *last = last.trim_matches('"').replace("\"\"", "\"");
        }
        COLUMNS.into_iter().zip(parts).collect()
    }
}

/// The cells of a point's index, key and inputs, the first columns of its row.
fn input_cells(index: usize, key: &str, i: &PointInputs) -> Vec<String> {
    let p = &i.params;
    let impact = match i.impact_at {
        ImpactPosition::Support => "support".to_string(),
        ImpactPosition::Midspan => "midspan".to_string(),
        ImpactPosition::Fraction { fraction } => fraction.to_string(),
    };
    vec![
        index.to_string(),
        key.to_string(),
        i.speed_kmh.to_string(),
        m_to_mm(p.depth).to_string(),
        p.alpha.to_string(),
        p.beta.to_string(),
        p.gamma.to_string(),
        i.gamma_requested.map_or(String::new(), |g| g.to_string()),
        i.model.clone(),
        impact,
        i.input.name().to_string(),
        // Cells are split at commas (only the last, the error, may be quoted).
        i.preset.replace(',', ";"),
    ]
}

/// Columns of a row that its point's index and grid decide.
const INPUT_COLUMNS: usize = 12;

/// Why `row` is not the row of the point `expected` (from [`Row::of_inputs`]) describes, if it is
/// not: the first of its key and input columns that differs. With an impact sweep the impact
/// position is a result, not an input, and is not compared.
pub fn row_mismatch(row: &Row, expected: &Row, impact_sweep: bool) -> Option<String> {
    let (found, wanted) = (row.cells(), expected.cells());
    COLUMNS[..INPUT_COLUMNS]
        .iter()
        .filter(|c| !(impact_sweep && **c == "impact_at"))
        .find(|c| found.get(*c) != wanted.get(*c))
        .map(|c| {
            let cell = |m: &BTreeMap<&str, String>| crate::files::quote(m.get(c).map_or("", String::as_str));
            format!(
                "{c} is '{}' in the file, '{}' for this point",
                cell(&found),
                cell(&wanted)
            )
        })
}

/// The text of a study file's head: the definition line and the column names.
pub fn head(definition: &StudyDefinition) -> String {
    let json = serde_json::to_string(definition).expect("a study definition always serialises");
    format!("{MARK}{json}\n{}\n", COLUMNS.join(","))
}

/// A study file as read: its definition and its rows in file order.
#[derive(Debug, Clone)]
pub struct StudyTable {
    pub definition: StudyDefinition,
    pub rows: Vec<Row>,
}

impl StudyTable {
    /// Reads a study file. A last line without its newline (a write cut short) is left out.
    pub fn read(path: &Path) -> Result<Self, StudyFileError> {
        let text = crate::files::read_text_capped(path, crate::files::cap::STUDY)?;
        let format = |line: usize, message: String| StudyFileError::Format {
            path: path.to_path_buf(),
            line,
            message,
        };
        let mut lines: Vec<&str> = text.split('\n').collect();
        // The piece after the last newline is empty in a whole file and a cut-short row otherwise.
        lines.pop();
        let first = lines
            .first()
            .ok_or_else(|| format(1, "empty file, not a study file".into()))?;
        let json = first.strip_prefix(MARK).ok_or_else(|| {
            format(
                1,
                format!(
                    "not a study file (the first line does not start with '{}')",
                    MARK.trim()
                ),
            )
        })?;
        let definition: StudyDefinition =
            serde_json::from_str(json).map_err(|e| format(1, format!("the study definition: {e}")))?;
        // A header is input like any other: an empty or oversized grid must not reach an index.
        definition
            .grid
            .check()
            .map_err(|e| format(1, format!("the study definition: {e}")))?;
        if lines.get(1).copied() != Some(COLUMNS.join(",").as_str()) {
            return Err(format(2, format!("expected the columns {}", COLUMNS.join(","))));
        }
        let total = definition.grid.len();
        let mut rows = Vec::with_capacity(lines.len().saturating_sub(2));
        for (n, line) in lines.iter().enumerate().skip(2) {
            let index = line
                .split(',')
                .next()
                .and_then(|i| i.parse::<usize>().ok())
                .filter(|&i| i < total)
                .ok_or_else(|| {
                    format(
                        n + 1,
                        format!("no point index 0 … {} at the start of the row", total - 1),
                    )
                })?;
            if line.splitn(COLUMNS.len(), ',').count() != COLUMNS.len() {
                return Err(format(n + 1, format!("expected {} columns", COLUMNS.len())));
            }
            rows.push(Row {
                index,
                line: line.to_string(),
            });
        }
        Ok(Self { definition, rows })
    }

    /// Writes the table sorted by point index, one row per point, atomically.
    pub fn write_sorted(&self, path: &Path) -> Result<(), StudyFileError> {
        let mut rows: Vec<&Row> = self.rows.iter().collect();
        rows.sort_by_key(|r| r.index);
        rows.dedup_by_key(|r| r.index);
        let head = head(&self.definition);
        write_atomic(path, |w| {
            w.write_all(head.as_bytes())?;
            for row in rows {
                w.write_all(row.line.as_bytes())?;
                w.write_all(b"\n")?;
            }
            Ok(())
        })?;
        Ok(())
    }

    /// Indices of the points in the table.
    pub fn indices(&self) -> std::collections::BTreeSet<usize> {
        self.rows.iter().map(|r| r.index).collect()
    }
}

/// A study file open for appending finished points.
pub struct StudyWriter {
    path: PathBuf,
    file: std::fs::File,
}

impl StudyWriter {
    /// Opens `path` for `definition`: a new file gets the head; an existing one must hold the same
    /// study, and its rows are returned (a cut-short last row is dropped from the file).
    pub fn open(path: &Path, definition: &StudyDefinition) -> Result<(Self, Vec<Row>), StudyFileError> {
        Self::open_checked(path, definition, |_| None).map(|(writer, rows, _)| (writer, rows))
    }

    /// [`StudyWriter::open`], keeping only the rows `check` finds nothing wrong with (it says what is
    /// wrong otherwise) and one row per point: a point whose kept rows differ is dropped. The file is
    /// rewritten with the rows kept; a warning names each row dropped, so that its point is computed
    /// again.
    pub fn open_checked(
        path: &Path,
        definition: &StudyDefinition,
        check: impl Fn(&Row) -> Option<String>,
    ) -> Result<(Self, Vec<Row>, Vec<String>), StudyFileError> {
        let mut warnings = Vec::new();
        let rows = if path.exists() {
            let mut table = StudyTable::read(path)?;
            if table.definition != *definition {
                let (what, detail) = difference(&table.definition, definition);
                return Err(StudyFileError::Mismatch {
                    path: path.to_path_buf(),
                    what,
                    detail,
                });
            }
            let mut by_point: BTreeMap<usize, Vec<Row>> = BTreeMap::new();
            // Rows follow the definition line and the column names, one per line.
            for (k, row) in table.rows.drain(..).enumerate() {
                match check(&row) {
                    None => by_point.entry(row.index).or_default().push(row),
                    Some(why) => warnings.push(format!(
                        "{}, line {}: point {}: {why}; computed again",
                        path.display(),
                        k + 3,
                        row.index
                    )),
                }
            }
            for (index, mut rows) in by_point {
                rows.sort_by(|a, b| a.line.cmp(&b.line));
                rows.dedup_by(|a, b| a.line == b.line);
                if rows.len() == 1 {
                    table.rows.extend(rows);
                } else {
                    warnings.push(format!(
                        "{}: point {index} has {} different rows; computed again",
                        path.display(),
                        rows.len()
                    ));
                }
            }
            // Rewrite what was kept: drops a cut-short row and orders the rows.
            table.write_sorted(path)?;
            table.rows
        } else {
            let head = head(definition);
            write_atomic(path, |w| w.write_all(head.as_bytes()))?;
            Vec::new()
        };
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|source| StudyFileError::Append {
                path: path.to_path_buf(),
                source,
            })?;
        Ok((
            Self {
                path: path.to_path_buf(),
                file,
            },
            rows,
            warnings,
        ))
    }

    /// Appends one row and flushes it to the file.
    pub fn append(&mut self, row: &Row) -> std::io::Result<()> {
        let mut line = row.line.clone();
        line.push('\n');
        self.file.write_all(line.as_bytes())?;
        self.file.flush()
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Which part of two definitions differs, and the first field that does.
fn difference(found: &StudyDefinition, wanted: &StudyDefinition) -> (String, String) {
    let (a, b) = (
        serde_json::to_value(found).unwrap_or_default(),
        serde_json::to_value(wanted).unwrap_or_default(),
    );
    let what = if found.grid != wanted.grid {
        "the grid"
    } else {
        "the base run"
    };
    let detail = first_difference(&a, &b, String::new())
        .map(|(path, x, y)| format!("{path} is {x} in the file, {y} here"))
        .unwrap_or_default();
    (what.to_string(), detail)
}

fn first_difference(a: &serde_json::Value, b: &serde_json::Value, path: String) -> Option<(String, String, String)> {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            keys.into_iter().find_map(|k| {
                let next = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                first_difference(x.get(k).unwrap_or(&Value::Null), y.get(k).unwrap_or(&Value::Null), next)
            })
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (p, q))| first_difference(p, q, format!("{path}[{i}]"))),
        _ if a == b => None,
        _ => Some((path, a.to_string(), b.to_string())),
    }
}

/// Merges study files of one study (shards, partial runs) into `out`, sorted by point index: the file
/// a single run of the study writes. Returns the merged table. A point found twice must have the
/// same row in both files.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<StudyTable, StudyFileError> {
    let (first, rest) = inputs.split_first().ok_or(StudyFileError::NothingToMerge)?;
    let mut table = StudyTable::read(first)?;
    let mut seen: BTreeMap<usize, (String, PathBuf)> = table
        .rows
        .iter()
        .map(|r| (r.index, (r.line.clone(), first.clone())))
        .collect();
    for path in rest {
        let other = StudyTable::read(path)?;
        if other.definition != table.definition {
            let (what, detail) = difference(&other.definition, &table.definition);
            return Err(StudyFileError::Mismatch {
                path: path.clone(),
                what,
                detail: format!("{detail} (compared with {})", first.display()),
            });
        }
        // Rows follow the definition line and the column names, one per line (a read refuses others).
        for (k, row) in other.rows.into_iter().enumerate() {
            if let Some((line, from)) = seen.get(&row.index) {
                if *line != row.line {
                    return Err(StudyFileError::Format {
                        path: path.clone(),
                        line: k + 3,
                        message: format!("point {} differs from its row in {}", row.index, from.display()),
                    });
                }
                continue;
            }
            seen.insert(row.index, (row.line.clone(), path.clone()));
            table.rows.push(row);
        }
    }
    table.write_sorted(out)?;
    table.rows.sort_by_key(|r| r.index);
    table.rows.dedup_by_key(|r| r.index);
    Ok(table)
}
