//! Excel workbooks (.xlsx) as the instrument's software also exports them: one section per workbook, the first
//! sheet holding position and deviation in two columns, numbers without a header; further sheets are ignored.

use std::io::Cursor;

use calamine::{Data, Reader, Xlsx};

use super::text::{Num, clip, number};
use super::{Builder, ColumnOptions, LineProblem, ParseError, Trace, too_few};

/// The first bytes of every .xlsx file (a zip archive).
pub const XLSX_MAGIC: &[u8] = b"PK\x03\x04";

/// Reads the first sheet of an .xlsx workbook: column A position, column B deviation, in the units of
/// `options` (the instrument's: mm and µm). Rows with no number at all before the data (a title) and empty rows
/// are skipped; a row number in a message is the sheet's own.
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
    let mut workbook = Xlsx::new(Cursor::new(bytes)).map_err(|e| unreadable(e.to_string()))?;
    let range = match workbook.worksheet_range_at(0) {
        Some(Ok(range)) => range,
        Some(Err(e)) => return Err(unreadable(e.to_string())),
        None => return Err(unreadable("it has no sheet".into())),
    };
    let first_row = range.start().map_or(0, |(row, _)| row as usize);
    let first_column = range.start().map_or(0, |(_, column)| column as usize);
    let mut builder = Builder::with_capacity(range.height());
    let mut data_seen = false;
    for (k, cells) in range.rows().enumerate() {
        let row = first_row + k + 1;
        let values: Vec<(usize, &Data)> = cells
            .iter()
            .enumerate()
            .filter(|(_, c)| !matches!(c, Data::Empty))
            .map(|(i, c)| (first_column + i, c))
            .collect();
        if values.is_empty() {
            continue;
        }
        let numbers: Vec<Option<f64>> = values.iter().map(|(_, c)| cell_number(c)).collect();
        if !data_seen && numbers.iter().all(Option::is_none) {
            continue; // a title or header row
        }
        data_seen = true;
        let at = |problem: LineProblem| ParseError::Row {
            file: source.into(),
            row,
            problem,
        };
        let text = |c: &Data| clip(&c.to_string());
        let (position, deviation) = match (values.as_slice(), numbers.as_slice()) {
            ([(0, _), (1, _)], [Some(p), Some(d)]) => (*p, *d),
            ([(0, _), (1, _)], [None, _]) => return Err(at(LineProblem::NotANumber(text(values[0].1)))),
            ([(0, _), (1, _)], [_, None]) => return Err(at(LineProblem::NotANumber(text(values[1].1)))),
            ([(0, _)], _) => return Err(at(LineProblem::MissingValue("deviation"))),
            _ => {
                let expected = "2 (position in column A, deviation in column B)".into();
                return Err(at(LineProblem::WrongColumns(values.len(), expected)));
            }
        };
        let shown = format!("{position}");
        builder
            .push(
                source,
                row,
                &shown,
                position,
                position * options.position.to_metres(),
                deviation * options.deviation.to_metres(),
            )
            .map_err(|e| match e {
                ParseError::Line { file, line, problem } => ParseError::Row {
                    file,
                    row: line,
                    problem,
                },
                e => e,
            })?;
    }
    if !data_seen {
        return Err(too_few(source, 0, None));
    }
    builder.finish(source)
}

/// A cell's number: a numeric cell, or text that reads as one (a decimal comma allowed). Non-finite values
/// cannot be stored in a workbook cell, so text such as "NaN" is not a number here.
fn cell_number(cell: &Data) -> Option<f64> {
    match cell {
        Data::Float(v) => Some(*v).filter(|v| v.is_finite()),
        Data::Int(v) => Some(*v as f64),
        Data::String(s) => match number(s.trim(), true) {
            Num::Value(v) => Some(v),
            _ => None,
        },
        _ => None,
    }
}
