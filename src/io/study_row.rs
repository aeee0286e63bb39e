//! One row of a study file, typed: the point's index, key and inputs, the run's figures (named like
//! `simulate --json`) and why the point failed, if it did. Rows are written and read with the csv
//! crate; each cell keeps the text study files have always had (numbers as Rust's `Display` writes
//! them, an empty cell for a figure a row lacks), so files written before still load and resume.

use super::run_record::RunFigures;
use crate::dynamics::{ImpactPosition, InputMode};
use crate::files::quote;
use crate::studies::{PointInputs, PointResult};
use crate::units::{m_to_mm, n_to_kn};
use serde::{Deserialize, Serialize};
use std::sync::LazyLock;

/// A cell's text as written, and the value read back from it.
trait Cell: Sized {
    fn text(&self) -> String;
    fn parse(text: &str) -> Result<Self, String>;
}

impl Cell for f64 {
    fn text(&self) -> String {
        // Not the csv crate's float format (`100.0`, `2e-5`): the layout of files already written.
        self.to_string()
    }
    fn parse(text: &str) -> Result<Self, String> {
        text.parse().map_err(|_| format!("'{}' is not a number", quote(text)))
    }
}

impl Cell for usize {
    fn text(&self) -> String {
        self.to_string()
    }
    fn parse(text: &str) -> Result<Self, String> {
        text.parse()
            .map_err(|_| format!("'{}' is not a whole number", quote(text)))
    }
}

impl Cell for String {
    fn text(&self) -> String {
        self.clone()
    }
    fn parse(text: &str) -> Result<Self, String> {
        Ok(text.to_string())
    }
}

impl Cell for ImpactPosition {
    fn text(&self) -> String {
        self.to_string()
    }
    fn parse(text: &str) -> Result<Self, String> {
        text.parse()
    }
}

impl Cell for InputMode {
    fn text(&self) -> String {
        self.to_string()
    }
    fn parse(text: &str) -> Result<Self, String> {
        text.parse()
    }
}

/// An empty cell is `None`.
impl<T: Cell> Cell for Option<T> {
    fn text(&self) -> String {
        self.as_ref().map_or(String::new(), Cell::text)
    }
    fn parse(text: &str) -> Result<Self, String> {
        if text.is_empty() {
            Ok(None)
        } else {
            T::parse(text).map(Some)
        }
    }
}

/// A figure as a number to plot.
trait Number {
    fn number(&self) -> Option<f64>;
}

impl Number for Option<f64> {
    fn number(&self) -> Option<f64> {
        *self
    }
}

impl Number for Option<usize> {
    fn number(&self) -> Option<f64> {
        self.map(|n| n as f64)
    }
}

/// Serde through [`Cell`]: every cell is a string to the csv crate.
mod cell {
    use super::Cell;
    use serde::{Deserialize, Deserializer, Serializer, de::Error};

    pub fn serialize<T: Cell, S: Serializer>(value: &T, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&value.text())
    }

    pub fn deserialize<'de, T: Cell, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
        T::parse(&String::deserialize(d)?).map_err(D::Error::custom)
    }
}

/// A struct of cells and its column names, from one list of fields; `numbers` adds the value of a
/// column by name.
macro_rules! cells {
    ($(#[$meta:meta])* pub struct $name:ident { $($(#[$doc:meta])* $field:ident: $ty:ty,)* }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        pub struct $name {
            $($(#[$doc])* #[serde(with = "cell")] pub $field: $ty,)*
        }

        impl $name {
            /// The columns, in the file's order: the field names.
            pub const COLUMNS: &'static [&'static str] = &[$(stringify!($field)),*];

            /// The cells' text, in the order of the columns.
            fn texts(&self) -> Vec<String> {
                vec![$(self.$field.text()),*]
            }

            /// The first of `cells` (in the order of the columns) that does not read, and why.
            fn first_bad(cells: &[&str]) -> Option<(&'static str, String)> {
                let mut cells = cells.iter();
                $(
                    if let Err(e) = <$ty as Cell>::parse(cells.next().copied().unwrap_or_default()) {
                        return Some((stringify!($field), e));
                    }
                )*
                None
            }
        }
    };
    (numbers $(#[$meta:meta])* pub struct $name:ident { $($(#[$doc:meta])* $field:ident: $ty:ty,)* }) => {
        cells!($(#[$meta])* pub struct $name { $($(#[$doc])* $field: $ty,)* });

        impl $name {
            /// The figure of `column` (one of the columns), if the row has it.
            pub fn value(&self, column: &str) -> Option<f64> {
                match column {
                    $(stringify!($field) => self.$field.number(),)*
                    _ => None,
                }
            }
        }
    };
}

cells! {
    /// A point's inputs as its run took them, in the file's units.
    pub struct RowInputs {
        speed_kmh: f64,
        depth_mm: f64,
        alpha: f64,
        beta: f64,
        gamma: f64,
        /// The γ asked for, when it lay outside the feasible band and was clipped to it.
        gamma_requested: Option<f64>,
        /// The `model` name of what the wheel carried.
        model: String,
        impact_at: ImpactPosition,
        input: InputMode,
        preset: String,
    }
}

cells! {
    numbers
    /// A run's figures ([`RunFigures`]'s), empty for a failed point.
    pub struct RowFigures {
        p1_kn: Option<f64>,
        p1_time_ms: Option<f64>,
        min_force_kn: Option<f64>,
        contact_loss_ms: Option<f64>,
        static_load_kn: Option<f64>,
        p2_kn: Option<f64>,
        p2_jenkins_kn: Option<f64>,
        dip_angle_mrad: Option<f64>,
        contact_shift_mm: Option<f64>,
        /// The lowest P1 of an impact sweep, and where it landed (fraction of the span).
        p1_min_over_positions_kn: Option<f64>,
        impact_at_p1_min: Option<f64>,
        dofs: Option<usize>,
        steps: Option<usize>,
        dt_s: Option<f64>,
    }
}

/// One row of a study file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub index: usize,
    pub key: String,
    pub inputs: RowInputs,
    pub figures: RowFigures,
    /// Why the point could not be run.
    #[serde(with = "cell")]
    pub error: Option<String>,
}

/// The columns: index and key, the inputs, the run's figures, then `error`.
pub static COLUMNS: LazyLock<Vec<&'static str>> = LazyLock::new(|| {
    [
        &["index", "key"][..],
        RowInputs::COLUMNS,
        RowFigures::COLUMNS,
        &["error"],
    ]
    .concat()
});

/// Columns of a row that its point's index and grid decide.
fn input_columns() -> usize {
    2 + RowInputs::COLUMNS.len()
}

impl RowFigures {
    /// The figures of a finished run.
    fn of(result: &PointResult, p2_cutoff_hz: f64) -> Self {
        let Ok(summary) = &result.outcome else {
            return Self::empty();
        };
        let f = RunFigures::new(summary, p2_cutoff_hz);
        Self {
            p1_kn: Some(f.p1_kn),
            p1_time_ms: Some(f.p1_time_ms),
            min_force_kn: Some(f.min_force_kn),
            contact_loss_ms: Some(f.contact_loss_ms),
            static_load_kn: Some(f.static_load_kn),
            p2_kn: Some(f.p2_kn),
            p2_jenkins_kn: f.p2_jenkins_kn,
            dip_angle_mrad: Some(f.dip_angle_mrad),
            contact_shift_mm: Some(f.contact_shift_mm),
            p1_min_over_positions_kn: result.sweep.map(|sw| n_to_kn(sw.p1_min)),
            impact_at_p1_min: result.sweep.map(|sw| sw.at_min),
            dofs: Some(f.dofs),
            steps: Some(f.steps),
            dt_s: Some(f.dt_s),
        }
    }

    fn empty() -> Self {
        Self {
            p1_kn: None,
            p1_time_ms: None,
            min_force_kn: None,
            contact_loss_ms: None,
            static_load_kn: None,
            p2_kn: None,
            p2_jenkins_kn: None,
            dip_angle_mrad: None,
            contact_shift_mm: None,
            p1_min_over_positions_kn: None,
            impact_at_p1_min: None,
            dofs: None,
            steps: None,
            dt_s: None,
        }
    }
}

impl RowInputs {
    fn of(i: &PointInputs) -> Self {
        let p = &i.params;
        Self {
            speed_kmh: i.speed_kmh,
            depth_mm: m_to_mm(p.depth),
            alpha: p.alpha,
            beta: p.beta,
            gamma: p.gamma,
            gamma_requested: i.gamma_requested,
            model: i.model.clone(),
            impact_at: i.impact_at,
            input: i.input,
            // Files before the csv crate split rows at every comma; a name keeps that text.
            preset: i.preset.replace(',', ";"),
        }
    }
}

impl Row {
    /// The row of a finished point.
    pub fn of(result: &PointResult, p2_cutoff_hz: f64) -> Self {
        Self {
            index: result.index,
            key: result.key.clone(),
            inputs: RowInputs::of(&result.inputs),
            figures: RowFigures::of(result, p2_cutoff_hz),
            error: result.outcome.as_ref().err().map(|e| e.replace(['\n', '\r'], " ")),
        }
    }

    /// A row of the point's inputs alone (its figures empty): what a row of that point must start with.
    pub fn of_inputs(index: usize, key: &str, inputs: &PointInputs) -> Self {
        Self {
            index,
            key: key.to_string(),
            inputs: RowInputs::of(inputs),
            figures: RowFigures::empty(),
            error: None,
        }
    }

    /// The cells' text (unquoted), in the order of [`COLUMNS`].
    pub fn texts(&self) -> Vec<String> {
        let mut cells = vec![self.index.text(), self.key.clone()];
        cells.extend(self.inputs.texts());
        cells.extend(self.figures.texts());
        cells.push(self.error.text());
        cells
    }

    /// The row as a line of the file, with its newline.
    pub fn line(&self) -> String {
        let mut out = Vec::new();
        write_rows(&mut out, std::slice::from_ref(self)).expect("a row always writes to memory");
        String::from_utf8(out).expect("a row is UTF-8")
    }
}

/// Writes rows, one line each.
pub fn write_rows(out: impl std::io::Write, rows: &[Row]) -> std::io::Result<()> {
    let mut writer = csv::WriterBuilder::new().has_headers(false).from_writer(out);
    for row in rows {
        writer.serialize(row).map_err(std::io::Error::other)?;
    }
    writer.flush()
}

/// Reads the rows of a study file's body, which starts on line `first_line`, for a grid of `points`
/// points; a bad row gives its line and what is wrong with it.
pub fn read_rows(body: &str, first_line: usize, points: usize) -> Result<Vec<Row>, (usize, String)> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(body.as_bytes());
    let mut rows = Vec::new();
    for record in reader.records() {
        let at = |record: &csv::StringRecord| first_line + record.position().map_or(1, |p| p.line() as usize) - 1;
        let record = record.map_err(|e| {
            let line = e.position().map_or(first_line, |p| first_line + p.line() as usize - 1);
            (line, e.to_string())
        })?;
        let line = at(&record);
        let index = record
            .get(0)
            .and_then(|i| i.parse::<usize>().ok())
            .filter(|&i| i < points)
            .ok_or_else(|| {
                (
                    line,
                    format!("no point index 0 … {} at the start of the row", points - 1),
                )
            })?;
        if record.len() != COLUMNS.len() {
            return Err((
                line,
                format!("expected {} columns, found {}", COLUMNS.len(), record.len()),
            ));
        }
        let row = record.deserialize::<Row>(None).map_err(|e| {
            let cells: Vec<&str> = record.iter().collect();
            let why = RowInputs::first_bad(&cells[2..])
                .or_else(|| RowFigures::first_bad(&cells[input_columns()..]))
                .map_or(e.to_string(), |(column, why)| format!("column {column}: {why}"));
            (line, why)
        })?;
        debug_assert_eq!(row.index, index);
        rows.push(row);
    }
    Ok(rows)
}

/// Why `row` is not the row of the point `expected` (from [`Row::of_inputs`]) describes, if it is
/// not: the first of its key and input columns that differs. With an impact sweep the impact
/// position is a result, not an input, and is not compared.
pub fn row_mismatch(row: &Row, expected: &Row, impact_sweep: bool) -> Option<String> {
    let (found, wanted) = (row.texts(), expected.texts());
    (0..input_columns())
        .filter(|&c| !(impact_sweep && COLUMNS[c] == "impact_at"))
        .find(|&c| found[c] != wanted[c])
        .map(|c| {
            format!(
                "{} is '{}' in the file, '{}' for this point",
                COLUMNS[c],
                quote(&found[c]),
                quote(&wanted[c])
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Today's output columns, written out by hand: a column dropped from the row type fails here.
    const OUTPUTS: [&str; 14] = [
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
    ];

    #[test]
    fn the_columns_are_those_of_the_files_already_written() {
        let inputs = [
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
        ];
        assert_eq!(RowFigures::COLUMNS, OUTPUTS);
        assert_eq!(RowInputs::COLUMNS, inputs);
        let all: Vec<&str> = [&["index", "key"][..], &inputs, &OUTPUTS, &["error"]].concat();
        assert_eq!(*COLUMNS, all);
    }

    #[test]
    fn a_bad_cell_is_named_by_its_column() {
        let line = "0,speed-kmh=100,100,0.6,0.4,3,0.5,,flat,midspan,radius-deviation,p,\
                    12.5,1,2,0,3,4,,5,6,,,7,x,0.00002,\n";
        let err = read_rows(line, 3, 1).unwrap_err();
        assert_eq!(err, (3, "column steps: 'x' is not a whole number".to_string()));
        let line = line.replace("midspan", "middle");
        let err = read_rows(&line, 3, 1).unwrap_err();
        assert_eq!(err.0, 3);
        assert!(
            err.1.starts_with("column impact_at: 'middle' is not support, midspan"),
            "{}",
            err.1
        );
    }
}
