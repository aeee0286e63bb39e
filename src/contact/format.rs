//! Profile text formats: two-column y–z text or CSV, SIMPACK's `.prw` (wheel) and `.prr` (rail), and the
//! CSV this library writes (`y_mm,z_mm` in the conventions of [`super`]). Everything is parsed from text;
//! reading the file is the caller's business. Errors name the profile and the line.

use super::profile::{MAX_EXTENT, MAX_POINTS, MIN_SPACING, Profile};
use super::standard::ProfileKind;
use super::{ContactError, Number};
use crate::units::m_to_mm;
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum FormatError {
    #[error("{name}, line {line}: {message}")]
    Line { name: String, line: usize, message: String },
    #[error("cannot read profile file {name}: {message}")]
    Io { name: String, message: String },
    #[error("'{spec}' is neither a {kind} profile name ({names}) nor a readable file")]
    Unknown {
        spec: String,
        kind: &'static str,
        names: String,
    },
    #[error("{name} is a {found} profile, not a {wanted} profile")]
    WrongKind {
        name: String,
        found: &'static str,
        wanted: &'static str,
    },
    #[error("{name}: no profile points found")]
    Empty { name: String },
    // The profile's error is part of this message, not a source of it: printed with its chain, the
    // message would say it twice.
    #[error("{name}: {error}")]
    Profile { name: String, error: ContactError },
}

/// How a two-column file's numbers map onto this library's conventions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReadOptions {
    pub kind: ProfileKind,
    /// Metres per file unit (1e-3 for millimetres).
    pub unit: f64,
    /// The file's z points the other way than this library's (wheel z down, rail z up).
    pub flip_z: bool,
    /// Mirror y. `None`: for a wheel, mirror when the flange (the largest z) lies at the high-y end, so
    /// that the flange is toward −y; a rail is left as it is.
    pub mirror_y: Option<bool>,
    /// A wheel's flange back distance from its nominal rolling circle, m (positive; CONTACT's FBPOS
    /// with the sign turned). `None`: the profile's own, else the default of [`super::placement`].
    pub flange_back: Option<f64>,
}

impl ReadOptions {
    pub fn new(kind: ProfileKind) -> Self {
        Self {
            kind,
            unit: 1e-3,
            flip_z: false,
            mirror_y: None,
            flange_back: None,
        }
    }

    /// `profile` with the flange back these options give (a wheel's; a rail has none), checked.
    fn place(&self, profile: Profile) -> Result<Profile, FormatError> {
        match self.flange_back {
            Some(distance) if profile.kind == ProfileKind::Wheel => {
                // Inward of the rolling circle within a wheel's width (some 140 mm).
                super::check_range("flange back distance", distance, 0.02, 0.2, "0.02 … 0.2 m").map_err(|error| {
                    FormatError::Profile {
                        name: profile.name.clone(),
                        error,
                    }
                })?;
                Ok(profile.with_flange_back(-distance))
            }
            _ => Ok(profile),
        }
    }
}

/// Splits a data line into numbers: commas, semicolons, tabs and spaces all separate.
fn numbers(line: &str) -> Result<Vec<f64>, String> {
    line.split(|c: char| c == ',' || c == ';' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| format!("'{}' is not a number", excerpt(t)))
        })
        .collect()
}

/// At most the first 24 characters of `token` (a garbage file's token can be a whole binary line).
fn excerpt(token: &str) -> String {
    match token.char_indices().nth(24) {
        Some((end, _)) => format!("{}…", &token[..end]),
        None => token.to_string(),
    }
}

/// Points (file line, y, z) from `lines`, skipping blank lines, `#` and `!` comments and a header line
/// before the first number.
fn collect_points<'a>(
    name: &str,
    lines: impl Iterator<Item = (usize, &'a str)>,
) -> Result<Vec<(usize, f64, f64)>, FormatError> {
    let mut points = Vec::new();
    for (no, raw) in lines {
        let line = raw.split(['#', '!']).next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let err = |message: String| FormatError::Line {
            name: name.to_string(),
            line: no,
            message,
        };
        match numbers(line) {
            Ok(v) if v.len() >= 2 => {
                if !(v[0].is_finite() && v[1].is_finite()) {
                    return Err(err("y and z must be finite".into()));
                }
                if points.len() == MAX_POINTS {
                    return Err(err(format!(
                        "more than {MAX_POINTS} points, the most a profile may have"
                    )));
                }
                points.push((no, v[0], v[1]));
            }
            Ok(v) => return Err(err(format!("expected two columns y z, found {}", v.len()))),
            // A header line is allowed before the data.
            Err(_) if points.is_empty() && line.chars().any(|c| c.is_alphabetic()) => {}
            Err(message) => return Err(err(message)),
        }
    }
    Ok(points)
}

/// Applies the options and builds the profile; an order break is reported at its file line.
fn build(name: &str, mut points: Vec<(usize, f64, f64)>, options: &ReadOptions) -> Result<Profile, FormatError> {
    if points.is_empty() {
        return Err(FormatError::Empty { name: name.to_string() });
    }
    for p in &mut points {
        let (y, z) = (p.1, p.2);
        p.1 *= options.unit;
        p.2 *= options.unit * if options.flip_z { -1.0 } else { 1.0 };
        // NaN (an overflow of a huge unit) fails the comparison as well.
        if !(p.1.abs() <= MAX_EXTENT && p.2.abs() <= MAX_EXTENT) {
            return Err(FormatError::Line {
                name: name.to_string(),
                line: p.0,
                message: if options.unit == crate::units::M_PER_MM {
                    format!(
                        "y = {} mm, z = {} mm lies beyond ±{} mm, the largest extent of a profile",
                        Number(y),
                        Number(z),
                        m_to_mm(MAX_EXTENT)
                    )
                } else {
                    format!(
                        "y = {}, z = {} in file units of {} m is y = {} mm, z = {} mm, beyond ±{} mm, the largest extent of a profile (is the unit right?)",
                        Number(y),
                        Number(z),
                        Number(options.unit),
                        Number(m_to_mm(p.1)),
                        Number(m_to_mm(p.2)),
                        m_to_mm(MAX_EXTENT)
                    )
                },
            });
        }
    }
    if points.len() >= 2 && points[points.len() - 1].1 < points[0].1 {
        points.reverse();
    }
    let mirror = options.mirror_y.unwrap_or_else(|| {
        options.kind == ProfileKind::Wheel && {
            let top = points.iter().max_by(|a, b| a.2.total_cmp(&b.2)).map_or(0.0, |p| p.1);
            let mid = 0.5 * (points[0].1 + points[points.len() - 1].1);
            top > mid
        }
    });
    if mirror {
        for p in &mut points {
            p.1 = -p.1;
        }
        points.reverse();
    }
    if let Some(w) = points
        .windows(2)
        .find(|w| w[1].1 <= w[0].1 || w[1].1.is_nan() || w[1].1 - w[0].1 < MIN_SPACING)
    {
        let close = w[1].1 > w[0].1;
        return Err(FormatError::Line {
            name: name.to_string(),
            line: w[1].0,
            message: if close {
                format!(
                    "y = {} lies within {} mm of y = {} (line {}): points must be further apart",
                    Number(w[1].1 / options.unit),
                    m_to_mm(MIN_SPACING),
                    Number(w[0].1 / options.unit),
                    w[0].0
                )
            } else {
                format!(
                    "y = {} does not follow y = {} (line {}): y must run one way without repeats",
                    Number(w[1].1 / options.unit),
                    Number(w[0].1 / options.unit),
                    w[0].0
                )
            },
        });
    }
    let yz: Vec<(f64, f64)> = points.iter().map(|p| (p.1, p.2)).collect();
    let profile = Profile::from_points(name, options.kind, &yz).map_err(|error| FormatError::Profile {
        name: name.to_string(),
        error,
    })?;
    options.place(profile)
}

/// A two-column y–z text or CSV profile.
pub fn parse_columns(name: &str, text: &str, options: &ReadOptions) -> Result<Profile, FormatError> {
    let points = collect_points(name, text.lines().enumerate().map(|(i, l)| (i + 1, l)))?;
    build(name, points, options)
}

/// A SIMPACK profile (`.prw` wheel, `.prr` rail): the points between `point.begin` and `point.end`,
/// in the unit of `units.len.f` (file units per metre, 1000 when absent: millimetres). SIMPACK's z
/// points down for both, so a rail's z is flipped; `mirror_y` as in [`ReadOptions`].
pub fn parse_simpack(
    name: &str,
    text: &str,
    kind: ProfileKind,
    mirror_y: Option<bool>,
) -> Result<Profile, FormatError> {
    parse_simpack_with(
        name,
        text,
        &ReadOptions {
            mirror_y,
            ..ReadOptions::new(kind)
        },
    )
}

/// As [`parse_simpack`], with the kind, `mirror_y` and `flange_back` of `options` (its unit and z
/// direction are SIMPACK's).
pub fn parse_simpack_with(name: &str, text: &str, options: &ReadOptions) -> Result<Profile, FormatError> {
    let kind = options.kind;
    let mut per_metre = 1000.0;
    let mut inside = false;
    let mut seen_block = false;
    let mut data = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('!').next().unwrap_or("").trim();
        let key = line.to_ascii_lowercase();
        if key.starts_with("point.begin") {
            inside = true;
            seen_block = true;
        } else if key.starts_with("point.end") {
            inside = false;
        } else if inside {
            data.push((i + 1, raw));
        } else if let Some(value) = key.strip_prefix("units.len.f") {
            let value = value.trim_start_matches([' ', '=']).trim_end_matches(';').trim();
            per_metre = value
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| FormatError::Line {
                    name: name.to_string(),
                    line: i + 1,
                    message: format!("units.len.f = '{value}' is not a positive number"),
                })?;
        }
    }
    if !seen_block {
        return Err(FormatError::Line {
            name: name.to_string(),
            line: text.lines().count().max(1),
            message: "no point.begin … point.end block".into(),
        });
    }
    let points = collect_points(name, data.into_iter())?;
    let options = ReadOptions {
        unit: 1.0 / per_metre,
        flip_z: kind == ProfileKind::Rail,
        ..*options
    };
    build(name, points, &options)
}

fn kind_name(kind: ProfileKind) -> &'static str {
    match kind {
        ProfileKind::Wheel => "wheel",
        ProfileKind::Rail => "rail",
    }
}

/// A profile by built-in name (case-insensitive) or from a file: `.prw`/`.prr` as SIMPACK, anything
/// else as two-column text with `options`. `read` reads the file (the caller's I/O), so this module
/// touches no files itself.
pub fn load(
    spec: &str,
    options: &ReadOptions,
    read: impl FnOnce(&std::path::Path) -> std::io::Result<String>,
) -> Result<Profile, FormatError> {
    let kind = options.kind;
    if let Some(s) = super::Standard::by_name(spec) {
        if s.kind() != kind {
            return Err(FormatError::WrongKind {
                name: s.name().to_string(),
                found: kind_name(s.kind()),
                wanted: kind_name(kind),
            });
        }
        return options.place(Profile::standard(s));
    }
    let path = std::path::Path::new(spec);
    let text = read(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound && path.extension().is_none() {
            let names: Vec<&str> = super::Standard::ALL
                .iter()
                .filter(|s| s.kind() == kind)
                .map(|s| s.name())
                .collect();
            FormatError::Unknown {
                spec: spec.to_string(),
                kind: kind_name(kind),
                names: names.join(", "),
            }
        } else {
            FormatError::Io {
                name: spec.to_string(),
                message: e.to_string(),
            }
        }
    })?;
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("prw") | Some("prr") => parse_simpack_with(spec, &text, options),
        _ => parse_columns(spec, &text, options),
    }
}

/// Grid points between two exported rows: 0.1 mm apart.
pub const EXPORT_EVERY: usize = 2;

/// A built-in profile as shipped in `assets/profiles/NAME.csv`.
pub fn standard_csv(standard: super::Standard) -> String {
    to_csv(&Profile::standard(standard), EXPORT_EVERY)
}

/// The profile as `y_mm,z_mm` CSV at its grid points, every `every`-th one.
pub fn to_csv(profile: &Profile, every: usize) -> String {
    let mut out = String::from("y_mm,z_mm\n");
    let every = every.max(1);
    let pts: Vec<(f64, f64)> = profile.points().collect();
    for (i, (y, z)) in pts.iter().enumerate() {
        if i % every == 0 || i == pts.len() - 1 {
            out.push_str(&format!("{:.4},{:.6}\n", m_to_mm(*y), m_to_mm(*z)));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Standard;

    #[test]
    fn csv_round_trip_keeps_the_profile() {
        let p = Profile::standard(Standard::S1002);
        let text = to_csv(&p, 2);
        let back = parse_columns("s1002.csv", &text, &ReadOptions::new(ProfileKind::Wheel)).unwrap();
        for y in [-0.05, -0.02, 0.0, 0.013, 0.04] {
            assert!((back.z(y) - p.z(y)).abs() < 2e-8, "{y}: {} vs {}", back.z(y), p.z(y));
        }
    }

    #[test]
    fn a_wheel_written_the_other_way_round_is_mirrored_and_flipped_by_option() {
        let p = Profile::standard(Standard::Lma);
        let text: String = p
            .points()
            .step_by(20)
            .map(|(y, z)| format!("{} {}\n", -m_to_mm(y), -m_to_mm(z)))
            .collect();
        let options = ReadOptions {
            flip_z: true,
            ..ReadOptions::new(ProfileKind::Wheel)
        };
        let back = parse_columns("lma.txt", &text, &options).unwrap();
        assert!((back.z(0.01) - p.z(0.01)).abs() < 1e-7);
    }

    #[test]
    fn errors_name_the_line() {
        let opts = ReadOptions::new(ProfileKind::Rail);
        let err = parse_columns("r.csv", "y_mm,z_mm\n0,0\n1,x\n", &opts).unwrap_err();
        assert_eq!(err.to_string(), "r.csv, line 3: 'x' is not a number");
        let err = parse_columns("r.csv", "0 0\n1 0\n1 0.1\n2 0\n3 0\n", &opts).unwrap_err();
        assert!(matches!(err, FormatError::Line { line: 3, .. }), "{err}");
        let err = parse_columns("r.csv", "0 0 \n1\n", &opts).unwrap_err();
        assert!(err.to_string().contains("line 2: expected two columns"), "{err}");
        assert!(matches!(
            parse_columns("e.csv", "# nothing\n", &opts),
            Err(FormatError::Empty { .. })
        ));
    }

    #[test]
    fn simpack_rail_is_read_in_its_units_with_z_down() {
        let mut text = String::from("header.begin\n  version = 1\n  type = 2\nheader.end\nspline.begin\n");
        text.push_str("  units.len.f = 1.\n  point.begin\n");
        for i in 0..=40 {
            let y = -0.02 + 0.001 * i as f64;
            text.push_str(&format!("   {y} {}\n", 0.3 - (0.09 - y * y).sqrt()));
        }
        text.push_str("  point.end\nspline.end\n");
        let p = parse_simpack("r.prr", &text, ProfileKind::Rail, None).unwrap();
        assert!(p.z(0.0).abs() < 1e-12 && p.z(0.01) < -1e-4, "z up after reading");
        let err = parse_simpack("r.prr", "units.len.f = abc\n", ProfileKind::Rail, None).unwrap_err();
        assert!(err.to_string().starts_with("r.prr, line 1: units.len.f"), "{err}");
    }
}
