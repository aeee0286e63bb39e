//! Excel workbooks (.xlsx) as the instrument's software also exports them: one section per workbook, the first
//! sheet holding position and deviation in columns A and B, numbers without a header; further sheets are ignored.
//! Engineers' copies keep their own scratch beside the data (a formula column, columns of zeros): other columns
//! are ignored with a warning naming them.
//!
//! A workbook is a zip archive of XML, so a small file can unpack to gigabytes, and a sheet's cells at A1 and
//! XFD6100 span 10⁸ cells. Before calamine unpacks anything, the archive's entries are measured against
//! [`cap::WORKBOOK_UNCOMPRESSED`] (by inflating them into nothing, whatever sizes they declare); the sheet is then
//! streamed cell by cell (never as a dense range), its declared and its read cells capped at
//! [`cap::WORKBOOK_CELLS`].

use std::collections::BTreeSet;
use std::io::{Cursor, Read};

use calamine::{DataRef, Reader, Xlsx};

use super::text::{Num, clip, number};
use super::{Builder, ColumnOptions, LineProblem, ParseError, Trace, too_few};
use crate::files::cap;

/// The first bytes of every .xlsx file (a zip archive).
pub const XLSX_MAGIC: &[u8] = b"PK\x03\x04";

/// The workbook's string table, which calamine holds in memory whole (and a roughness workbook of numbers
/// hardly needs): its own, smaller cap.
const SHARED_STRINGS_BYTES: u64 = 16 << 20;
/// Ignored columns a warning names one by one.
const NAMED_COLUMNS: usize = 8;

/// Reads the first sheet of an .xlsx workbook: column A position, column B deviation, in the units of
/// `options` (the instrument's: mm and µm). Rows with no number at all before the data (a title) and rows
/// empty in A and B are skipped; a row number in a message is the sheet's own.
pub fn parse_workbook(bytes: &[u8], source: &str, options: &ColumnOptions) -> Result<Trace, ParseError> {
    if bytes.len() > super::MAX_FILE_BYTES {
        return Err(ParseError::TooLarge {
            file: source.into(),
            size: bytes.len(),
        });
    }
    let unreadable = |reason: String| ParseError::Workbook {
        file: source.into(),
        reason,
    };
    let refused = |reason: String| ParseError::WorkbookTooLarge {
        file: source.into(),
        reason,
    };
    check_archive(bytes).map_err(|e| match e {
        ArchiveProblem::Unreadable(reason) => unreadable(reason),
        ArchiveProblem::TooLarge(reason) => refused(reason),
    })?;
    let mut workbook = Xlsx::new(Cursor::new(bytes)).map_err(|e| unreadable(e.to_string()))?;
    let Some(sheet) = workbook.sheet_names().first().cloned() else {
        return Err(unreadable("it has no sheet".into()));
    };
    let mut cells = workbook
        .worksheet_cells_reader(&sheet)
        .map_err(|e| unreadable(e.to_string()))?;
    let declared = cells.dimensions();
    if declared.len() > cap::WORKBOOK_CELLS {
        return Err(refused(format!(
            "its first sheet declares {} rows × {} columns ({}{}:{}{}), more than the {} cells a roughness \
             workbook may have",
            u64::from(declared.end.0 - declared.start.0) + 1,
            u64::from(declared.end.1 - declared.start.1) + 1,
            column_name(declared.start.1),
            declared.start.0 + 1,
            column_name(declared.end.1),
            declared.end.0 + 1,
            cap::WORKBOOK_CELLS
        )));
    }
    let mut rows = RowReader {
        source,
        options,
        builder: Builder::with_capacity(0),
        data_seen: false,
        ignored: BTreeSet::new(),
    };
    let mut current: Option<(u32, RowCells)> = None;
    let mut count = 0u64;
    while let Some(cell) = cells.next_cell().map_err(|e| unreadable(e.to_string()))? {
        count += 1;
        if count > cap::WORKBOOK_CELLS {
            return Err(refused(format!(
                "its first sheet has more than {} cells, more than a roughness workbook may have",
                cap::WORKBOOK_CELLS
            )));
        }
        let (row, column) = cell.get_position();
        if current.as_ref().is_some_and(|(r, _)| *r != row)
            && let Some((r, done)) = current.take()
        {
            rows.row(r, done)?;
        }
        let (_, slot) = current.get_or_insert_with(|| (row, RowCells::default()));
        let value = cell.get_value();
        if matches!(value, DataRef::Empty) {
            continue;
        }
        match column {
            0 => slot.position = Some(Cell::of(value)),
            1 => slot.deviation = Some(Cell::of(value)),
            c => {
                rows.ignored.insert(c);
            }
        }
    }
    if let Some((r, done)) = current.take() {
        rows.row(r, done)?;
    }
    if !rows.data_seen {
        return Err(too_few(source, 0, None));
    }
    let ignored = std::mem::take(&mut rows.ignored);
    let mut trace = rows.builder.finish(source)?;
    if !ignored.is_empty() {
        let mut names: Vec<String> = ignored.iter().take(NAMED_COLUMNS).map(|&c| column_name(c)).collect();
        if ignored.len() > NAMED_COLUMNS {
            names.push(format!("and {} more", ignored.len() - NAMED_COLUMNS));
        }
        trace.warnings.push(format!(
            "{source}: column{} {} ignored (position is read from column A, deviation from column B)",
            if ignored.len() == 1 { "" } else { "s" },
            names.join(", ")
        ));
    }
    Ok(trace)
}

/// A cell of column A or B: its number, or its text for a message.
struct Cell {
    number: Option<f64>,
    text: String,
}

impl Cell {
    fn of(value: &DataRef) -> Self {
        Cell {
            number: cell_number(value),
            text: clip(&calamine::Data::from(value.clone()).to_string()),
        }
    }
}

#[derive(Default)]
struct RowCells {
    position: Option<Cell>,
    deviation: Option<Cell>,
}

/// The sheet's rows as they stream past, into one trace.
struct RowReader<'a> {
    source: &'a str,
    options: &'a ColumnOptions,
    builder: Builder,
    data_seen: bool,
    /// Columns other than A and B that hold something, 0-based.
    ignored: BTreeSet<u32>,
}

impl RowReader<'_> {
    /// Row `r` (0-based) with its cells in columns A and B.
    fn row(&mut self, r: u32, cells: RowCells) -> Result<(), ParseError> {
        let row = r as usize + 1;
        let (position, deviation) = match (cells.position, cells.deviation) {
            (None, None) => return Ok(()),
            (p, d) => (p, d),
        };
        let number = |c: &Option<Cell>| c.as_ref().and_then(|c| c.number);
        if !self.data_seen && number(&position).is_none() && number(&deviation).is_none() {
            return Ok(()); // a title or header row
        }
        self.data_seen = true;
        let at = |problem: LineProblem| ParseError::Row {
            file: self.source.into(),
            row,
            problem,
        };
        let (p, d) = match (&position, &deviation) {
            (Some(p), Some(d)) => match (p.number, d.number) {
                (Some(p), Some(d)) => (p, d),
                (None, _) => return Err(at(LineProblem::NotANumber(p.text.clone()))),
                (_, None) => return Err(at(LineProblem::NotANumber(d.text.clone()))),
            },
            (Some(_), None) => return Err(at(LineProblem::MissingValue("deviation"))),
            (None, _) => return Err(at(LineProblem::MissingValue("position"))),
        };
        let shown = format!("{p}");
        self.builder
            .push(
                self.source,
                row,
                &shown,
                p,
                p * self.options.position.to_metres(),
                d * self.options.deviation.to_metres(),
            )
            .map_err(|e| match e {
                ParseError::Line { file, line, problem } => ParseError::Row {
                    file,
                    row: line,
                    problem,
                },
                e => e,
            })
    }
}

enum ArchiveProblem {
    Unreadable(String),
    TooLarge(String),
}

/// Measures the archive before anything unpacks it: the number of entries, the sizes they declare and the
/// bytes they really inflate to, against the caps.
fn check_archive(bytes: &[u8]) -> Result<(), ArchiveProblem> {
    let mut zip = zip::ZipArchive::new(Cursor::new(bytes)).map_err(|e| ArchiveProblem::Unreadable(e.to_string()))?;
    if zip.len() > cap::WORKBOOK_ENTRIES {
        return Err(ArchiveProblem::TooLarge(format!(
            "{} entries in its archive, more than the {} a workbook may have",
            zip.len(),
            cap::WORKBOOK_ENTRIES
        )));
    }
    let mb = |b: u64| b >> 20;
    let total_cap = cap::WORKBOOK_UNCOMPRESSED;
    let too_large = |name: &str, limit: u64| {
        ArchiveProblem::TooLarge(if limit == total_cap {
            format!(
                "it unpacks to more than {} MB ({name} and the entries before it), the most a workbook may",
                mb(total_cap)
            )
        } else {
            format!("{name} unpacks to more than {} MB, the most it may", mb(limit))
        })
    };
    let mut declared = 0u64;
    for i in 0..zip.len() {
        let entry = zip
            .by_index_raw(i)
            .map_err(|e| ArchiveProblem::Unreadable(e.to_string()))?;
        let name = clip(&String::from_utf8_lossy(entry.name_raw()));
        let limit = entry_limit(&name);
        declared = declared.saturating_add(entry.size());
        if entry.size() > limit {
            return Err(too_large(&name, limit));
        }
        if declared > total_cap {
            return Err(too_large(&name, total_cap));
        }
    }
    // The declared sizes may lie: inflate each entry into nothing, one byte past what it may hold.
    let mut inflated = 0u64;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| ArchiveProblem::Unreadable(e.to_string()))?;
        let name = clip(&String::from_utf8_lossy(entry.name_raw()));
        let own = entry_limit(&name);
        let limit = own.min(total_cap - inflated);
        let n = std::io::copy(&mut (&mut entry).take(limit + 1), &mut std::io::sink())
            .map_err(|e| ArchiveProblem::Unreadable(format!("{name}: {e}")))?;
        if n > limit {
            return Err(too_large(&name, if limit == own { own } else { total_cap }));
        }
        inflated += n;
    }
    Ok(())
}

/// The most one entry of the archive may unpack to.
fn entry_limit(name: &str) -> u64 {
    if name.eq_ignore_ascii_case("xl/sharedStrings.xml") {
        SHARED_STRINGS_BYTES
    } else {
        cap::WORKBOOK_UNCOMPRESSED
    }
}

/// A column's letters: 0 → A, 25 → Z, 26 → AA, 16383 → XFD.
fn column_name(column: u32) -> String {
    let mut n = u64::from(column) + 1;
    let mut letters = Vec::new();
    while n > 0 {
        let r = ((n - 1) % 26) as u8;
        letters.push(char::from(b'A' + r));
        n = (n - 1) / 26;
    }
    letters.iter().rev().collect()
}

/// A cell's number: a numeric cell, or text that reads as one (a decimal comma allowed). Non-finite values
/// cannot be stored in a workbook cell, so text such as "NaN" is not a number here.
fn cell_number(cell: &DataRef) -> Option<f64> {
    match cell {
        DataRef::Float(v) => Some(*v).filter(|v| v.is_finite()),
        DataRef::Int(v) => Some(*v as f64),
        DataRef::String(s) => text_number(s),
        DataRef::SharedString(s) => text_number(s),
        _ => None,
    }
}

fn text_number(s: &str) -> Option<f64> {
    match number(s.trim(), true) {
        Num::Value(v) => Some(v),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::column_name;

    #[test]
    fn column_letters_as_a_spreadsheet_names_them() {
        // Spreadsheet columns: A … Z, AA … AZ, …; XFD is the last of 16384.
        for (c, name) in [
            (0, "A"),
            (1, "B"),
            (10, "K"),
            (25, "Z"),
            (26, "AA"),
            (51, "AZ"),
            (52, "BA"),
            (16383, "XFD"),
        ] {
            assert_eq!(column_name(c), name);
        }
    }
}
