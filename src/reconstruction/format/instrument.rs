//! The measuring instrument's export: `[HEADER]` block, `[MeasurementData]`, units line, TAB-ended rows.

use super::text::{Num, clip, encode_cp1252, normalize, number, section, split_lines, value};
use super::{Builder, InstrumentHeader, LengthUnit, LineProblem, ParseError, Trace};

/// The file name and its warnings, worded like the errors ("file, line n: …").
struct Warnings<'a>(&'a str, Vec<String>);

impl Warnings<'_> {
    fn add(&mut self, line: usize, text: &str) {
        self.1.push(format!("{}, line {line}: {text}", self.0));
    }
}

/// Reads an instrument export (`[HEADER]` … `[MeasurementData]`, units line, `position<TAB>deviation<TAB>` rows).
pub fn parse_instrument(bytes: &[u8], source: &str) -> Result<Trace, ParseError> {
    let lines = split_lines(bytes, source)?;
    let mut rest = lines.iter().filter(|l| !l.text.trim().is_empty());
    let mut warnings = Warnings(source, Vec::new());
    let (mut header, mut count_line) = (None, 0);
    let Some(first) = rest.next() else {
        return Err(ParseError::Empty { file: source.into() });
    };
    match section(first.text.trim()).as_deref() {
        Some("header") => {
            let h = header.insert(InstrumentHeader::default());
            loop {
                let Some(line) = rest.next() else {
                    return Err(ParseError::NoMeasurementData { file: source.into() });
                };
                let t = line.text.trim();
                match (section(t).as_deref(), header_key_value(t)) {
                    (Some("measurementdata"), _) => break,
                    (Some(_), _) => {} // sub-blocks some firmware writes: their keys belong to the header too
                    (None, Some((key, value))) => {
                        if header_field(h, key, value, line.number, &mut warnings) {
                            count_line = line.number;
                        }
                    }
                    (None, None) => warnings.add(line.number, &format!("header line '{}' ignored", clip(t))),
                }
            }
        }
        Some("measurementdata") => {}
        _ => return LineProblem::NotInstrument(clip(first.text.trim())).at(source, first.number),
    }

    let (mut units, mut trace, mut tab_seen) = (None, Builder::with_capacity(lines.len()), false);
    for line in rest {
        let (t, n) = (line.text.trim(), line.number);
        let (pos_unit, dev_unit) = match units {
            Some(u) => u,
            None if t.starts_with('[') => {
                let (pos_unit, dev_unit, undecoded) = parse_units(t, source, n)?;
                if undecoded {
                    let text = format!("units '{}' not decoded; read as [mm] [µm]", clip(t));
                    warnings.add(n, &text);
                }
                units = Some((pos_unit, dev_unit));
                continue;
            }
            None => {
                warnings.add(n, "no units line; [mm] [µm] assumed");
                *units.insert((LengthUnit::Millimetre, LengthUnit::Micrometre))
            }
        };
        if t.starts_with('[') {
            warnings.add(n, &format!("'{}' and what follows ignored", clip(t)));
            break;
        }
        // A cut-off file shows as a last line without the TAB that ends every complete row.
        let has_tab = line.text.trim_end_matches([' ', '\r']).ends_with('\t');
        if !line.terminated && !has_tab && tab_seen {
            return LineProblem::Truncated.at(source, n);
        }
        tab_seen |= has_tab;
        let mut fields = t.split_ascii_whitespace();
        let (p, d) = match (fields.next(), fields.next(), fields.next()) {
            (Some(p), Some(d), None) => (p, d),
            (_, None, _) => return LineProblem::MissingValue("deviation").at(source, n),
            _ => {
                let expected = "2 (position, deviation)".into();
                return LineProblem::WrongColumns(3 + fields.count(), expected).at(source, n);
            }
        };
        let raw = value(p, true, "position", source, n)?;
        let deviation = value(d, true, "deviation", source, n)? * dev_unit.to_metres();
        trace.push(source, n, p, raw, raw * pos_unit.to_metres(), deviation)?;
    }
    let mut trace = trace.finish(source)?;
    let n = trace.positions.len();
    if let Some(claimed) = header.as_ref().and_then(|h| h.point_count).filter(|&c| c != n) {
        let text = format!("the header says {claimed} points, the data has {n}; the data is used");
        warnings.add(count_line, &text);
    }
    trace.header = header;
    trace.warnings = warnings.1;
    Ok(trace)
}

/// Writes a trace in the instrument format exactly as the instrument does (Windows-1252 µ in the units line,
/// decimal comma, CRLF, trailing TAB, header lines `Hnn=Key:\tvalue`), so tests can generate realistic files.
///
/// Positions are written in mm to 0.001 mm, deviations in µm to 0.1 µm (the instrument's resolution). The point
/// count written is `header.point_count`, else the number of points, so a test can make the two disagree. Text
/// that Windows-1252 cannot hold becomes '?'; TABs and line breaks in values become spaces.
pub fn write_instrument(trace: &Trace, header: &InstrumentHeader) -> Vec<u8> {
    let n = trace.positions.len().min(trace.deviations.len());
    let text = |v: &Option<String>| v.clone().unwrap_or_default();
    let length = |v: Option<f64>| v.map(|x| decimal(x, 3, true)).unwrap_or_default();
    let count = header.point_count.unwrap_or(n).to_string();
    let known = [
        ("Project", text(&header.project)),
        ("User", text(&header.user)),
        ("Date", text(&header.date)),
        ("Time", text(&header.time)),
        ("File name", text(&header.file_name)),
        ("Vehicle", text(&header.vehicle)),
        ("Wheelset", text(&header.wheelset)),
        ("Base distance", length(header.base_distance_mm)),
        ("Trace offset", length(header.trace_offset_mm)),
        ("Number of measurement points", count),
        ("Status", text(&header.status)),
        ("Comment", text(&header.comment)),
    ];
    let mut out = Vec::with_capacity(512 + 16 * n);
    out.extend_from_slice(b"[HEADER]\r\n");
    let other = header.other.iter().map(|(k, v)| (k.replace(':', " "), v.clone()));
    let all = known.into_iter().map(|(k, v)| (k.to_string(), v)).chain(other);
    for (i, (key, value)) in all.enumerate() {
        out.extend_from_slice(format!("H{:02}=", i + 1).as_bytes());
        encode_cp1252(&key, &mut out);
        out.extend_from_slice(b":\t");
        encode_cp1252(&value, &mut out);
        out.extend_from_slice(b"\r\n");
    }
    out.extend_from_slice(b"[MeasurementData]\r\n[mm]\t[\xB5m]\r\n");
    for (p, d) in trace.positions.iter().zip(&trace.deviations) {
        out.extend_from_slice(decimal(p * 1e3, 3, true).as_bytes());
        out.push(b'\t');
        out.extend_from_slice(decimal(d * 1e6, 1, false).as_bytes());
        out.extend_from_slice(b"\t\r\n");
    }
    out
}

/// `Hnn=Key:<TAB>value`, tolerating a missing `Hnn=` and a TAB instead of the colon.
fn header_key_value(t: &str) -> Option<(&str, &str)> {
    let is_tag = |tag: &str| tag.strip_prefix(['H', 'h']).is_some_and(|d| d.parse::<u32>().is_ok());
    let body = t
        .split_once('=')
        .filter(|(tag, _)| is_tag(tag))
        .map_or(t, |(_, rest)| rest);
    let (key, value) = body.split_once(':').or_else(|| body.split_once('\t'))?;
    Some((key.trim(), value.trim())).filter(|(k, _)| !k.is_empty())
}

/// Stores one header entry; keys match loosely. Returns true when it set the point count.
fn header_field(h: &mut InstrumentHeader, key: &str, value: &str, line: usize, warnings: &mut Warnings) -> bool {
    let norm = normalize(key);
    let slot = match norm.as_str() {
        "project" => Some(&mut h.project),
        "user" | "operator" => Some(&mut h.user),
        "date" => Some(&mut h.date),
        "time" => Some(&mut h.time),
        "filename" | "file" => Some(&mut h.file_name),
        "status" => Some(&mut h.status),
        n if n.starts_with("vehicle") => Some(&mut h.vehicle),
        n if n.starts_with("wheelset") => Some(&mut h.wheelset),
        n if n.starts_with("comment") || n == "remark" => Some(&mut h.comment),
        _ => None,
    };
    let number_text = value.trim_end_matches("mm").trim_end();
    let length = match number(number_text, true) {
        Num::Value(v) => Some(Some(v)),
        _ if value.is_empty() => Some(None),
        _ => None, // not a number: kept as text below
    };
    let count = value
        .parse::<usize>()
        .ok()
        .map(Some)
        .or(value.is_empty().then_some(None));
    match (slot, length, count) {
        (Some(slot), ..) => *slot = Some(value.to_string()).filter(|v| !v.is_empty()),
        (_, Some(v), _) if norm.starts_with("basedistance") => h.base_distance_mm = v,
        (_, Some(v), _) if norm.starts_with("traceoffset") => h.trace_offset_mm = v,
        (.., Some(v)) if norm.contains("point") => {
            h.point_count = v;
            return v.is_some();
        }
        _ => {
            if norm.starts_with("basedistance") || norm.starts_with("traceoffset") || norm.contains("point") {
                warnings.add(line, &format!("{key} '{}' is not a number; kept as text", clip(value)));
            }
            h.other.push((key.into(), value.into()));
        }
    }
    false
}

/// The two units of the units line, and whether the deviation's was an undecoded µ ("[mm] [?m]", see
/// [`LengthUnit::is_undecoded_micro`]). A unit that reads as something else ("[mm] [in]") is refused: reading
/// it as µm would be a silent error, not a decoding repair.
fn parse_units(t: &str, file: &str, line: usize) -> Result<(LengthUnit, LengthUnit, bool), ParseError> {
    let labels: Vec<&str> = t.split('[').skip(1).filter_map(|p| p.split(']').next()).collect();
    let bad = || LineProblem::BadUnits(clip(t)).at(file, line);
    let [p, d] = labels[..] else {
        return bad();
    };
    let Some(position) = LengthUnit::from_label(p) else {
        return bad();
    };
    match LengthUnit::from_label(d) {
        Some(deviation) => Ok((position, deviation, false)),
        None if LengthUnit::is_undecoded_micro(d) => Ok((position, LengthUnit::Micrometre, true)),
        None => bad(),
    }
}

/// Fixed decimals with a decimal comma; `trim` drops trailing zeros (positions are usually whole mm).
fn decimal(x: f64, places: usize, trim: bool) -> String {
    let mut s = format!("{x:.places$}");
    if trim && s.contains('.') {
        s.truncate(s.trim_end_matches('0').trim_end_matches('.').len());
    }
    if s.strip_prefix('-')
        .is_some_and(|m| m.bytes().all(|b| b == b'0' || b == b'.'))
    {
        s.remove(0); // the instrument never writes "-0,0"
    }
    s.replace('.', ",")
}

#[cfg(test)]
mod tests {
    use super::super::tests::{close, full_header, one, sample_trace};
    use super::*;

    /// A real-looking export: legacy code page (ü = 0xFC, µ = 0xB5), CRLF, mixed key spellings, one unknown key.
    const SAMPLE: &[u8] = b"[HEADER]\r\nH01=Project:\tRadsatz Pr\xFCfung\r\nH02=USER:\tK. M\xFCller\r\n\
        H03=Date:\t05.11.2023\r\nH04=Time:\t09:14:55\r\nH05=FileName:\tRS_0815_L.txt\r\nH06=Wheelset:\t0815\r\n\
        H07=Base distance:\t100 mm\r\nH08=Points:\t6\r\nH09=Probe:\tT3\r\n[MeasurementData]\r\n[mm]\t[\xB5m]\r\n\
        0\t-13,7\t\r\n1\t-12,9\t\r\n2\t-11,0\t\r\n3\t-8,4\t\r\n4\t-6,1\t\r\n5\t-3,0\t\r\n";

    #[test]
    fn reads_real_looking_instrument_file() {
        let t = one(SAMPLE);
        let h = t.header.clone().unwrap();
        assert_eq!(h.project.as_deref(), Some("Radsatz Prüfung"));
        assert_eq!(h.user.as_deref(), Some("K. Müller"));
        assert_eq!(h.date.as_deref(), Some("05.11.2023"));
        assert_eq!(h.time.as_deref(), Some("09:14:55"));
        assert_eq!(h.file_name.as_deref(), Some("RS_0815_L.txt"));
        assert_eq!((h.base_distance_mm, h.point_count), (Some(100.0), Some(6)));
        assert_eq!(h.other, [("Probe".to_string(), "T3".to_string())]);
        let deviations_um = [-13.7, -12.9, -11.0, -8.4, -6.1, -3.0].map(|d| d * 1e-6);
        assert!(close(&t.deviations, &deviations_um, 1e-15));
        assert!(close(&t.positions, &[0.0, 0.001, 0.002, 0.003, 0.004, 0.005], 1e-15));
        assert!(t.warnings.is_empty() && !t.is_descending() && t.lateral.is_none());
    }

    #[test]
    fn encodings_and_line_endings_give_the_same_trace() {
        let base = one(SAMPLE);
        let text = String::from_utf8_lossy(SAMPLE);
        let utf8 = |mu: &str| text.replace("[\u{FFFD}m]", mu).replace('\u{FFFD}', "ü");
        let lf = utf8("[µm]").replace("\r\n", "\n");
        for variant in [utf8("[µm]"), utf8("[μm]"), utf8("[um]"), utf8("[?m]"), lf] {
            let t = one(variant.as_bytes());
            assert_eq!(t.deviations, base.deviations, "{variant:?}");
            assert_eq!(t.header.unwrap().user.as_deref(), Some("K. Müller"));
        }
        let cr_only: Vec<u8> = SAMPLE.iter().copied().filter(|&b| b != b'\n').collect();
        assert_eq!(one(&cr_only).deviations, base.deviations);
    }

    /// The µ of the units line as each code page writes it, and what cannot be decoded.
    #[test]
    fn units_line_in_every_code_page() {
        let file = |units: &[u8]| {
            let mut f = b"[HEADER]\r\nH01=Project:\t\xCF\xEE\xC4\xBF\r\n[MeasurementData]\r\n".to_vec();
            f.extend_from_slice(units);
            f.extend_from_slice(b"0\t-13,7\t\r\n1\t-12,9\t\r\n2\t-11,0\t\r\n3\t-8,4\t\r\n");
            f
        };
        let expected = [-13.7, -12.9, -11.0, -8.4].map(|d| d * 1e-6);
        #[rustfmt::skip]
        let cases: [(&[u8], Option<&str>); 8] = [
            (b"[mm]\t[\xA6\xCCm]\r\n", None),      // GBK / GB2312
            (b"[mm]\t[\xB5m]\r\n", None),           // Windows-1252 / Latin-1
            (b"[mm] [\xC2\xB5m]\r\n", None),        // UTF-8 micro sign
            (b"[mm] [\xCE\xBCm]\r\n", None),        // UTF-8 Greek mu
            (b"[mm]\t[um]\r\n", None),
            (b"[mm] [\x9Dm]\r\n", Some("w.txt, line 4: units '[mm] [?m]' not decoded; read as [mm] [µm]")),
            (b"[mm] [?m]\r\n", Some("w.txt, line 4: units '[mm] [?m]' not decoded; read as [mm] [µm]")),
            (b"", Some("w.txt, line 4: no units line; [mm] [µm] assumed")),
        ];
        for (units, warning) in cases {
            let t = one(&file(units));
            assert!(close(&t.deviations, &expected, 1e-15), "{units:?}");
            assert_eq!(t.warnings, warning.into_iter().collect::<Vec<_>>(), "{units:?}");
        }
        // Read as GBK, the header's Chinese text is kept too.
        let project = one(&file(b"[mm]\t[\xA6\xCCm]\r\n")).header.unwrap().project;
        assert_eq!(project.as_deref(), Some("项目"));
        // A unit that reads as another one is not a decoding problem: the file is refused, naming the line.
        for units in [&b"[mm] [nm]\r\n"[..], b"[in] [um]\r\n", b"[mm] [\xB5m] [m]\r\n"] {
            let e = parse_instrument(&file(units), "w.txt").unwrap_err().to_string();
            assert!(e.starts_with("w.txt, line 4: units '"), "{e}");
        }
    }

    #[test]
    fn point_count_disagreeing_with_data_warns_and_uses_data() {
        let header = InstrumentHeader {
            point_count: Some(2900),
            ..Default::default()
        };
        let t = one(&write_instrument(&sample_trace(50), &header));
        assert_eq!(t.positions.len(), 50);
        let expected = "w.txt, line 11: the header says 2900 points, the data has 50; the data is used";
        assert_eq!(t.warnings, [expected]);
    }

    #[test]
    fn partial_record_measured_backwards_is_kept_in_file_order() {
        let t = one("[MeasurementData]\n[mm] [µm]\n10\t1,5\t\n9\t1,0\t\n8\t0,5\t\n7\t-0,5\t\n".as_bytes());
        assert!(t.header.is_none() && t.is_descending());
        assert!(close(&t.positions, &[0.010, 0.009, 0.008, 0.007], 1e-15));
    }

    /// Run with `cargo test --release -- --nocapture timing` for the figure.
    #[test]
    fn timing_of_one_revolution() {
        let bytes = write_instrument(&sample_trace(2900), &full_header());
        let runs = 200;
        let start = std::time::Instant::now();
        for _ in 0..runs {
            std::hint::black_box(parse_instrument(std::hint::black_box(&bytes), "t.txt").unwrap());
        }
        let each = start.elapsed() / runs;
        println!(
            "parse_instrument, 2,900 points, {} bytes: {each:?} per file",
            bytes.len()
        );
        assert!(each.as_millis() < 50, "{each:?}");
    }
}
