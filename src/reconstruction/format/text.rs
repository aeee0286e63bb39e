//! Lines and numbers as the files write them: line splitting, UTF-8 / Windows-1252 / GBK decoding, decimal
//! commas.

use std::borrow::Cow;

use super::{LineProblem, MAX_FILE_BYTES, ParseError};

/// One decoded line; `number` counts from 1.
pub(super) struct Line<'a> {
    pub(super) number: usize,
    pub(super) text: Cow<'a, str>,
    /// False for a last line with no line break after it: where a cut-off file ends.
    pub(super) terminated: bool,
}

/// Splits into lines (LF, CRLF or lone CR) and decodes each: UTF-8 where valid, else the file's legacy code page:
/// GBK when its units line writes the µ as GBK does (`A6 CC`), else Windows-1252, the code page the instrument
/// writes on European PCs. Control bytes other than TAB mean the input is not text.
pub(super) fn split_lines<'a>(bytes: &'a [u8], file: &str) -> Result<Vec<Line<'a>>, ParseError> {
    if bytes.len() > MAX_FILE_BYTES {
        return Err(ParseError::TooLarge {
            file: file.into(),
            size: bytes.len(),
        });
    }
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let bytes = bytes.strip_suffix(b"\x1A").unwrap_or(bytes); // DOS end-of-file mark
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(ParseError::Empty { file: file.into() });
    }
    let eol = if bytes.contains(&b'\n') { b'\n' } else { b'\r' };
    let breaks = bytes.iter().filter(|&&b| b == eol).count();
    // One pass over the whole input is much faster than one per line; the line number is only needed on error.
    let binary = |&b: &u8| (b < 0x20 && !matches!(b, b'\t' | b'\r' | b'\n')) || b == 0x7F;
    if let Some(at) = bytes.iter().position(binary) {
        let line = 1 + bytes[..at].iter().filter(|&&b| b == eol).count();
        return Err(ParseError::NotText {
            file: file.into(),
            line,
            byte: bytes[at],
        });
    }
    let gbk = is_gbk(bytes);
    let mut lines = Vec::with_capacity(breaks + 1);
    for (i, raw) in bytes.split(|&b| b == eol).enumerate() {
        let (number, terminated) = (i + 1, i < breaks);
        if !terminated && raw.is_empty() {
            break;
        }
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        let not_text = |byte| ParseError::NotText {
            file: file.into(),
            line: number,
            byte,
        };
        let text = match std::str::from_utf8(raw) {
            Ok(s) => Cow::Borrowed(s),
            Err(_) if gbk => encoding_rs::GBK.decode_without_bom_handling(raw).0,
            // A units line is never skipped for its µ: a byte no code page here defines becomes U+FFFD there.
            Err(_) if raw.starts_with(b"[") && raw.trim_ascii_end().ends_with(b"]") => {
                Cow::Owned(decode_cp1252(raw).unwrap_or_else(|_| String::from_utf8_lossy(raw).into_owned()))
            }
            Err(_) => Cow::Owned(decode_cp1252(raw).map_err(not_text)?),
        };
        lines.push(Line {
            number,
            text,
            terminated,
        });
    }
    Ok(lines)
}

/// The GBK (GB2312) µ, `A6 CC`, as the deviation unit: `[A6 CC m]`. The units line is the one place where every
/// export writes a non-ASCII character, so it tells the code page of the whole file.
pub(super) const GBK_MICRO_UNIT: &[u8] = b"[\xA6\xCCm]";

fn is_gbk(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(64 * 1024)];
    head.windows(GBK_MICRO_UNIT.len()).any(|w| w == GBK_MICRO_UNIT)
}

/// Windows-1252 0x80–0x9F; the five bytes the code page leaves undefined decode to C1 controls and count as binary.
const CP1252_HIGH: [char; 32] = [
    '€', '\u{81}', '‚', 'ƒ', '„', '…', '†', '‡', 'ˆ', '‰', 'Š', '‹', 'Œ', '\u{8D}', 'Ž', '\u{8F}', '\u{90}', '‘', '’',
    '“', '”', '•', '–', '—', '˜', '™', 'š', '›', 'œ', '\u{9D}', 'ž', 'Ÿ',
];

fn decode_cp1252(raw: &[u8]) -> Result<String, u8> {
    let high = |b: u8| Some(CP1252_HIGH[usize::from(b & 0x1F)]).filter(|c| !c.is_control());
    raw.iter()
        .map(|&b| {
            if (0x80..0xA0).contains(&b) {
                high(b).ok_or(b)
            } else {
                Ok(char::from(b))
            }
        })
        .collect()
}

pub(super) fn encode_cp1252(text: &str, out: &mut Vec<u8>) {
    for c in text.chars() {
        let code = u32::from(c);
        let high = || {
            CP1252_HIGH
                .iter()
                .position(|&h| h == c)
                .map_or(b'?', |i| 0x80 + i as u8)
        };
        out.push(match c {
            _ if c.is_control() => b' ',
            _ if code < 0x80 || (0xA0..=0xFF).contains(&code) => code as u8,
            _ => high(),
        });
    }
}

/// Lower case without spaces and punctuation, so "File name", "FileName" and "FILE_NAME" match.
pub(super) fn normalize(s: &str) -> String {
    s.chars()
        .filter(|c| c.is_alphanumeric())
        .flat_map(char::to_lowercase)
        .collect()
}

/// Normalized name of a `[Name]` line, so `[Measurement Data]` matches too.
pub(super) fn section(t: &str) -> Option<String> {
    Some(normalize(t.strip_prefix('[')?.strip_suffix(']')?))
}

pub(super) enum Num {
    Value(f64),
    NonFinite(&'static str),
    Invalid,
}

/// A decimal number with '.' or, where allowed, ',' as separator. Stricter than `str::parse`: a number cut after
/// its separator ("-13,") is refused rather than read as -13.
pub(super) fn number(s: &str, comma: bool) -> Num {
    let mut buf = [0u8; 64]; // numbers are short: no allocation per value
    let text = match s.as_bytes() {
        b if !comma || !b.contains(&b',') => s,
        b if b.len() <= buf.len() => {
            let buf = &mut buf[..b.len()];
            buf.copy_from_slice(b);
            buf.iter_mut().filter(|c| **c == b',').for_each(|c| *c = b'.');
            std::str::from_utf8(buf).unwrap_or_default()
        }
        _ => return Num::Invalid,
    };
    if text.ends_with('.') {
        return Num::Invalid;
    }
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Num::Value(v),
        Ok(v) if v.is_nan() => Num::NonFinite("NaN"),
        Ok(_) => Num::NonFinite("infinite"),
        Err(_) => Num::Invalid,
    }
}

pub(super) fn value(
    text: &str,
    comma: bool,
    quantity: &'static str,
    file: &str,
    line: usize,
) -> Result<f64, ParseError> {
    match number(text, comma) {
        Num::Value(v) => Ok(v),
        Num::NonFinite(value) => LineProblem::NotFinite(quantity, value).at(file, line),
        Num::Invalid if text.is_empty() => LineProblem::MissingValue(quantity).at(file, line),
        Num::Invalid => LineProblem::NotANumber(clip(text)).at(file, line),
    }
}

/// Keeps messages readable when a "number" is a whole binary blob. An undecodable byte shows as '?': the
/// replacement character is in no font the explorer has; control bytes but TAB are escaped (`\u{1b}`), so that a
/// message never moves a terminal's cursor or changes its colours.
pub(super) fn clip(s: &str) -> String {
    let s = match s.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_string(),
    };
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\u{fffd}' => out.push('?'),
            c if c.is_control() && c != '\t' => out.extend(c.escape_debug()),
            c => out.push(c),
        }
    }
    out
}
