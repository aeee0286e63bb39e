//! Wheel roughness (out-of-roundness) files: the measuring instrument's export, plain text columns and Excel
//! workbooks.
//!
//! Everything leaves this module in metres. A trace's positions are finite and strictly increasing or strictly
//! decreasing (a wheel measured the other way round); they are never reordered here, because a silent reorder would
//! hide a direction mistake that mirrors the flat in the reconstruction. Duplicates and reversals are errors that
//! name the line. Nothing here panics on any input: every problem is a [`ParseError`] naming the file and line.

mod columns;
mod instrument;
mod text;
mod workbook;

use thiserror::Error;

pub use columns::parse_columns;
pub use instrument::{parse_instrument, write_instrument};
use text::{clip, section};
pub use workbook::{XLSX_MAGIC, parse_workbook};

/// Larger inputs are refused: one revolution is ~40 kB, so 64 MiB is a wrong file, not a big wheel.
pub const MAX_FILE_BYTES: usize = crate::files::cap::ROUGHNESS as usize;
/// Fewer points carry no usable shape (a cubic spline needs four).
pub const MIN_POINTS: usize = 4;

/// Unit of a column in a file; converted to metres on reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthUnit {
    Metre,
    Millimetre,
    Micrometre,
}

impl LengthUnit {
    /// Metres per unit.
    pub fn to_metres(self) -> f64 {
        match self {
            Self::Metre => 1.0,
            Self::Millimetre => 1e-3,
            Self::Micrometre => 1e-6,
        }
    }

    /// Reads a unit label. The µ arrives in the code page of the PC that wrote the file: Windows-1252/Latin-1
    /// (`B5`) and UTF-8 (`C2 B5`, or the Greek mu `CE BC`) decode to µ or μ; GBK (`A6 CC`) to μ when the file is
    /// read as GBK and to "¦Ì" when read as Windows-1252; "Âµ" is UTF-8 read once as Windows-1252.
    pub(super) fn from_label(label: &str) -> Option<Self> {
        match label.trim().to_lowercase().as_str() {
            "m" => Some(Self::Metre),
            "mm" => Some(Self::Millimetre),
            "µm" | "μm" | "um" | "¦ìm" | "âµm" => Some(Self::Micrometre),
            _ => None,
        }
    }

    /// A label of the shape "?m" whose prefix did not survive a code-page conversion (one to four characters,
    /// none an ASCII letter or digit): it can only have been µm. "nm" or "km" are not this shape.
    pub(super) fn is_undecoded_micro(label: &str) -> bool {
        let Some(prefix) = label.trim().strip_suffix('m') else {
            return false;
        };
        let count = prefix.chars().count();
        (1..=4).contains(&count) && !prefix.chars().any(|c| c.is_ascii_alphanumeric() || c.is_whitespace())
    }
}

/// Units of the columns of a plain text file, which says nothing about them itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ColumnOptions {
    pub position: LengthUnit,
    pub deviation: LengthUnit,
    pub lateral: LengthUnit,
}

impl Default for ColumnOptions {
    /// The instrument's own units: positions and lateral in mm, deviations in µm.
    fn default() -> Self {
        Self {
            position: LengthUnit::Millimetre,
            deviation: LengthUnit::Micrometre,
            lateral: LengthUnit::Millimetre,
        }
    }
}

/// The `[HEADER]` block of an instrument file. Lengths stay in mm: they are metadata shown as written.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct InstrumentHeader {
    pub project: Option<String>,
    pub user: Option<String>,
    /// As written, usually DD.MM.YYYY.
    pub date: Option<String>,
    pub time: Option<String>,
    pub file_name: Option<String>,
    pub vehicle: Option<String>,
    pub wheelset: Option<String>,
    pub status: Option<String>,
    pub comment: Option<String>,
    pub base_distance_mm: Option<f64>,
    pub trace_offset_mm: Option<f64>,
    /// What the header claims; the data wins when they disagree (see [`Trace::warnings`]).
    pub point_count: Option<usize>,
    /// Keys not recognised, in file order, so nothing the instrument wrote is lost.
    pub other: Vec<(String, String)>,
}

/// One measured section of the wheel tread.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// File name as given by the caller.
    pub source: String,
    pub header: Option<InstrumentHeader>,
    /// m, along the circumference; strictly monotonic, in file order.
    pub positions: Vec<f64>,
    /// m, radial, sign as in the file.
    pub deviations: Vec<f64>,
    /// m, lateral position of the section, if the file says where it is.
    pub lateral: Option<f64>,
    /// Problems that did not stop reading, each naming file and line.
    pub warnings: Vec<String>,
}

impl Trace {
    /// True when the file runs towards decreasing positions.
    pub fn is_descending(&self) -> bool {
        matches!(self.positions.as_slice(), [a, b, ..] if b < a)
    }
}

/// Why a file could not be read; `file` is the source name as given, `line` counts from 1.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParseError {
    #[error("{file} is {size} bytes; files over 64 MiB (67108864 bytes) are refused")]
    TooLarge { file: String, size: usize },
    #[error("{file} is empty")]
    Empty { file: String },
    #[error("{file} is not text (byte 0x{byte:02X} on line {line})")]
    NotText { file: String, line: usize, byte: u8 },
    #[error("{file} ends inside the header (no [MeasurementData])")]
    NoMeasurementData { file: String },
    #[error("{file}{}: {count} points, at least 4 needed", section_label(.lateral))]
    TooFewPoints {
        file: String,
        count: usize,
        lateral: Option<f64>,
    },
    #[error("{file} is not a readable .xlsx workbook: {reason}")]
    Workbook { file: String, reason: String },
    /// A workbook past a size cap, checked before the workbook is unpacked: the cap and the value.
    #[error("{file} is refused unread: {reason}")]
    WorkbookTooLarge { file: String, reason: String },
    /// A problem on a row of a workbook's first sheet (rows count as the sheet numbers them).
    #[error("{file}, row {row}: {problem}")]
    Row {
        file: String,
        row: usize,
        problem: LineProblem,
    },
    /// One variant for every problem on a line, so a caller can point at the line without knowing the problem.
    #[error("{file}, line {line}: {problem}")]
    Line {
        file: String,
        line: usize,
        problem: LineProblem,
    },
}

/// What is wrong on a line of a file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LineProblem {
    #[error("expected [HEADER] or [MeasurementData], found '{0}'")]
    NotInstrument(String),
    #[error("units '{0}' not understood (expected two of [m], [mm], [µm], like '[mm] [µm]')")]
    BadUnits(String),
    #[error("'{0}' is not a number")]
    NotANumber(String),
    /// The quantity ("position", "deviation", "lateral position") and "NaN" or "infinite".
    #[error("{0} is {1}")]
    NotFinite(&'static str, &'static str),
    #[error("no {0} (line cut short?)")]
    MissingValue(&'static str),
    #[error("the last line is cut short (no trailing TAB as on the lines before)")]
    Truncated,
    /// Columns found, columns expected.
    #[error("{0} columns, expected {1}")]
    WrongColumns(usize, String),
    /// The position as written, the line it first appeared on.
    #[error("position '{0}' repeats the one on line {1}")]
    DuplicatePosition(String, usize),
    /// The position as written, "increase" or "decrease", the last line in order.
    #[error("position '{0}' breaks the order (positions {1} up to line {2}); files are not reordered")]
    NotMonotonic(String, &'static str, usize),
}

impl LineProblem {
    pub(super) fn at<T>(self, file: &str, line: usize) -> Result<T, ParseError> {
        Err(ParseError::Line {
            file: file.into(),
            line,
            problem: self,
        })
    }
}

fn section_label(lateral: &Option<f64>) -> String {
    // Rounded to 1 µm so a section at 5 mm does not print as 4.999999999 mm.
    lateral.map_or_else(String::new, |l| {
        format!(", section at lateral {} mm", (l * 1e6).round() / 1e3)
    })
}

pub(super) fn too_few(file: &str, count: usize, lateral: Option<f64>) -> ParseError {
    ParseError::TooFewPoints {
        file: file.into(),
        count,
        lateral,
    }
}

/// Detects the format (a zip archive → .xlsx workbook; [HEADER] or [MeasurementData] as the first non-blank
/// line → instrument; else plain columns) and parses.
pub fn parse_auto(bytes: &[u8], source: &str, options: &ColumnOptions) -> Result<Vec<Trace>, ParseError> {
    if bytes.starts_with(XLSX_MAGIC) {
        return parse_workbook(bytes, source, options).map(|t| vec![t]);
    }
    let head = &bytes[..bytes.len().min(4096)];
    let head = head.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(head);
    let mut lines = head.split(|&b| b == b'\n' || b == b'\r').map(<[u8]>::trim_ascii);
    let first = lines.find(|l| !l.is_empty()).map(String::from_utf8_lossy);
    let name = first.and_then(|l| section(&l));
    if matches!(name.as_deref(), Some("header" | "measurementdata")) {
        parse_instrument(bytes, source).map(|t| vec![t])
    } else {
        parse_columns(bytes, source, options)
    }
}

/// Collects one trace and checks the order while reading, so an error can name the line.
#[derive(Default)]
pub(super) struct Builder {
    positions: Vec<f64>,
    deviations: Vec<f64>,
    lateral: Option<f64>,
    last: Option<(f64, usize)>,
    rising: Option<bool>,
}

impl Builder {
    pub(super) fn with_capacity(n: usize) -> Self {
        let (positions, deviations) = (Vec::with_capacity(n), Vec::with_capacity(n));
        Self {
            positions,
            deviations,
            ..Self::default()
        }
    }

    /// One section of a multi-section file.
    pub(super) fn at_lateral(lateral: Option<f64>) -> Self {
        Self {
            lateral,
            ..Self::default()
        }
    }

    /// `raw` is the position as written: comparing before unit conversion keeps distinct values distinct.
    pub(super) fn push(
        &mut self,
        file: &str,
        line: usize,
        text: &str,
        raw: f64,
        pos: f64,
        dev: f64,
    ) -> Result<(), ParseError> {
        if let Some((previous, previous_line)) = self.last {
            if raw == previous {
                return LineProblem::DuplicatePosition(clip(text), previous_line).at(file, line);
            }
            let rising = *self.rising.get_or_insert(raw > previous);
            if rising != (raw > previous) {
                let direction = if rising { "increase" } else { "decrease" };
                return LineProblem::NotMonotonic(clip(text), direction, previous_line).at(file, line);
            }
        }
        self.last = Some((raw, line));
        self.positions.push(pos);
        self.deviations.push(dev);
        Ok(())
    }

    pub(super) fn finish(self, file: &str) -> Result<Trace, ParseError> {
        let (positions, deviations, lateral) = (self.positions, self.deviations, self.lateral);
        if positions.len() < MIN_POINTS {
            return Err(too_few(file, positions.len(), lateral));
        }
        Ok(Trace {
            source: file.into(),
            positions,
            deviations,
            lateral,
            ..Trace::default()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    pub(super) const UM: ColumnOptions = ColumnOptions {
        position: LengthUnit::Millimetre,
        deviation: LengthUnit::Micrometre,
        lateral: LengthUnit::Micrometre,
    };

    fn trace(positions: Vec<f64>, deviations: Vec<f64>) -> Trace {
        Trace {
            positions,
            deviations,
            ..Trace::default()
        }
    }

    /// Whole mm and deviations on the 0.1 µm grid the writer keeps.
    pub(super) fn sample_trace(n: usize) -> Trace {
        let deviation = |i: usize| ((i as f64 * 0.01).sin() * 200.0).round() * 1e-7;
        trace(
            (0..n).map(|i| i as f64 * 1e-3).collect(),
            (0..n).map(deviation).collect(),
        )
    }

    pub(super) fn full_header() -> InstrumentHeader {
        let s = |v: &str| Some(v.to_string());
        InstrumentHeader {
            project: s("Messfahrt Süd"),
            user: s("Müller"),
            date: s("12.03.2024"),
            time: s("14:32:10"),
            file_name: s("wheel_03.txt"),
            vehicle: s("BR 445 €"),
            wheelset: s("WS 2"),
            status: s("OK"),
            comment: s("flat near 0°"),
            base_distance_mm: Some(100.0),
            trace_offset_mm: Some(12.5),
            point_count: None,
            other: vec![("Sensor".into(), "LVDT-3".into())],
        }
    }

    fn auto(bytes: &[u8]) -> Result<Vec<Trace>, ParseError> {
        parse_auto(bytes, "w.txt", &ColumnOptions::default())
    }

    pub(super) fn one(bytes: &[u8]) -> Trace {
        let mut traces = auto(bytes).unwrap();
        assert_eq!(traces.len(), 1);
        traces.remove(0)
    }

    pub(super) fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    fn has(bytes: &[u8], part: &[u8]) -> bool {
        bytes.windows(part.len()).any(|w| w == part)
    }

    #[test]
    fn round_trip_keeps_data_header_and_instrument_bytes() {
        let (trace, header) = (sample_trace(2900), full_header());
        let bytes = write_instrument(&trace, &header);
        assert!(has(&bytes, b"\r\n[mm]\t[\xB5m]\r\n"), "legacy µ in the units line");
        assert!(
            has(&bytes, b"M\xFCller") && has(&bytes, b"\x80"),
            "ü and € in Windows-1252"
        );
        assert!(has(&bytes, b"\r\n1\t0,2\t\r\n"), "decimal comma, trailing TAB, CRLF");
        assert!(has(&bytes, b"\r\nH10=Number of measurement points:\t2900\r\n"));
        let lone_lf = bytes.windows(2).any(|w| w[1] == b'\n' && w[0] != b'\r');
        assert!(bytes.ends_with(b"\t\r\n") && !lone_lf, "CRLF only");
        let back = parse_instrument(&bytes, "gen.txt").unwrap();
        assert!(close(&back.positions, &trace.positions, 1e-12));
        assert!(close(&back.deviations, &trace.deviations, 0.05e-6 + 1e-12));
        assert_eq!(
            back.header,
            Some(InstrumentHeader {
                point_count: Some(2900),
                ..header
            })
        );
        assert!(back.warnings.is_empty(), "{:?}", back.warnings);
    }

    #[test]
    fn malformed_files_name_the_error_and_line() {
        #[rustfmt::skip]
        let cases: [(&[u8], &str); 26] = [
            (b"", "w.txt is empty"),
            (b" \r\n\t\r\n", "w.txt is empty"),
            (b"[HEADER]\r\nH01=Project:\tP\r\n", "w.txt ends inside the header (no [MeasurementData])"),
            (b"[HEADER]\r\n[MeasurementData]\r\n[mm]\t[um]\r\n", "w.txt: 0 points, at least 4 needed"),
            (b"[MeasurementData]\r\n[mm]\t[um]\r\n0\t1,0\t\r\n1\tabc\t\r\n", "w.txt, line 4: 'abc' is not a number"),
            (b"[MeasurementData]\r\n[mm] [um]\r\n0\t1\t\r\n1\t2\t\r\n2\tNaN\t\r\n", "w.txt, line 5: deviation is NaN"),
            (b"[MeasurementData]\r\n[mm] [um]\r\n0\t1\t\r\n-inf\t2\t\r\n", "w.txt, line 4: position is infinite"),
            (b"[MeasurementData]\r\n[mm] [um]\r\n0\t1\t\r\n1\t2\t\r\n2\t-13,", "w.txt, line 5: the last line is cut short"),
            (b"[MeasurementData]\r\n[mm] [um]\r\n0\t1\t\r\n1\t2\t\r\n2\t-13,\t", "w.txt, line 5: '-13,' is not a number"),
            (b"[MeasurementData]\r\n[mm] [um]\r\n0\t1\t\r\n1\t2\t\r\n2\t", "w.txt, line 5: no deviation (line cut short?)"),
            (b"[MeasurementData]\r\n[mm] [um]\r\n0\t1\t\r\n1\t2\t\r\n2\t3\t\r\n1\t4\t\r\n",
             "w.txt, line 6: position '1' breaks the order (positions increase up to line 5); files are not reordered"),
            (b"[MeasurementData]\r\n[mm] [um]\r\n0\t1\t\r\n1\t2\t\r\n1\t3\t\r\n", "w.txt, line 5: position '1' repeats the one on line 4"),
            (b"[MeasurementData]\r\n[mm] [um]\r\n0\t1\t2\t\r\n", "w.txt, line 3: 3 columns, expected 2 (position, deviation)"),
            (b"[MeasurementData]\r\n[mm]\t[in]\r\n", "w.txt, line 2: units '[mm]\t[in]' not understood"),
            (b"\x7fELF\x02\x01\x01\x00", "w.txt is not text (byte 0x7F on line 1)"),
            (b"1,2\n\x81\x00", "w.txt is not text (byte 0x00 on line 2)"),
            (b"1;2\n2;\x9d\n", "w.txt is not text (byte 0x9D on line 2)"),
            (b"x,y\n1,2\n2,abc\n", "w.txt, line 3: 'abc' is not a number"),
            (b"1;2\n2;3;4\n", "w.txt, line 2: 3 columns, expected 2 as on line 1"),
            (b"1 2 3 4\n", "w.txt, line 1: 4 columns, expected 2 or 3"),
            (b"# c\n1;x\n", "w.txt, line 2: 'x' is not a number"),
            (b"0,1,5\n1,2,nan\n", "w.txt, line 2: lateral position is NaN"),
            (b"0,1\n1,2\n2,3\n", "w.txt: 3 points, at least 4 needed"),
            (b"0,1\n1,2\n2,3\n3,4\n4,", "w.txt, line 5: 1 columns, expected 2 as on line 1"),
            (b"0;1;5\n1;1;5\n2;1;5\n3;1;5\n0;1;7\n", "w.txt, section at lateral 7 mm: 1 points, at least 4 needed"),
            (b"0;1\n2;1\n1,5;1\n", "w.txt, line 3: position '1,5' breaks the order (positions increase up to line 2)"),
        ];
        for (bytes, expected) in cases {
            let message = auto(bytes).unwrap_err().to_string();
            assert!(message.starts_with(expected), "{message:?} for {bytes:?}");
        }
        let e = parse_instrument(b"1,2\n", "w.txt").unwrap_err().to_string();
        assert_eq!(e, "w.txt, line 1: expected [HEADER] or [MeasurementData], found '1,2'");
        let big = vec![b'1'; MAX_FILE_BYTES + 1];
        assert!(matches!(auto(&big), Err(ParseError::TooLarge { size, .. }) if size == big.len()));
    }

    /// What every successful parse promises, whatever the input.
    fn check_invariants(bytes: &[u8]) {
        let as_vec = |t: Trace| vec![t];
        let results = [
            auto(bytes),
            parse_instrument(bytes, "p").map(as_vec),
            parse_columns(bytes, "p", &UM),
        ];
        for trace in results.into_iter().flatten().flatten() {
            let (p, d) = (&trace.positions, &trace.deviations);
            assert!(p.len() == d.len() && p.len() >= MIN_POINTS);
            assert!(p.iter().chain(d).chain(&trace.lateral).all(|v| v.is_finite()));
            assert!(p.windows(2).all(|w| w[0] < w[1]) || p.windows(2).all(|w| w[0] > w[1]));
        }
    }

    proptest! {
        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
            check_invariants(&bytes);
        }

        #[test]
        fn random_text_never_panics(text in "([0-9 ,.;#eE+-]|\t|\r|\n|\\[|\\]|nan|µ|m){0,300}", inst: bool) {
            let head = if inst { "[HEADER]\r\nH01=Points:\t9\r\n[MeasurementData]\r\n" } else { "" };
            check_invariants(format!("{head}{text}").as_bytes());
        }

        #[test]
        fn damaged_files_never_panic(n in 0usize..120, flips in proptest::collection::vec(any::<(usize, u8)>(), 0..6),
                                     cut in any::<usize>()) {
            let mut bytes = write_instrument(&sample_trace(n), &full_header());
            let len = bytes.len();
            for (i, b) in flips {
                bytes[i % len] = b;
            }
            bytes.truncate(cut % (len + 1));
            check_invariants(&bytes);
        }

        #[test]
        fn round_trip_any_trace(devs in proptest::collection::vec(-3e3f64..3e3, 4..200), start in -500i32..500,
                                down: bool) {
            let step = if down { -1e-3 } else { 1e-3 };
            let positions = (0..devs.len()).map(|i| f64::from(start) * 1e-3 + i as f64 * step).collect();
            let trace = trace(positions, devs.iter().map(|d| d * 1e-6).collect());
            let back = parse_instrument(&write_instrument(&trace, &InstrumentHeader::default()), "r").unwrap();
            prop_assert!(close(&back.positions, &trace.positions, 1e-12));
            prop_assert!(close(&back.deviations, &trace.deviations, 0.05e-6 + 1e-12));
            prop_assert_eq!(back.is_descending(), down);
        }
    }
}
