//! Instrument exports that look like real ones: 4–7 µm roughness, ±20–50 µm long-wave out-of-roundness,
//! 10–90 isolated spikes per record (mostly upward, one to three points wide, 30–100 µm), short V-bottomed and long
//! flat-bottomed flats 8–55 mm long and 0.03–0.6 mm deep at 1 mm spacing, noise-only edge sections with 15–25 µm
//! dips (some near a record's end), mixed trace directions, a partial record, and the µ of the units line in
//! every code page seen on instrument PCs.
//!
//! Each section's true depth is what a hand measurement gives: the deepest recorded point below the true unworn
//! surface (the long wave). Spikes are kept off the flat, where they would hide that point from the hand
//! measurement as well.

use super::roughness::Noise;
use std::path::{Path, PathBuf};
use wheelflat::reconstruction::format::{InstrumentHeader, Trace, write_instrument};

/// Points in a full record (1 mm steps).
pub const RECORD: usize = 2900;

/// How the units line writes the µ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Micro {
    /// GBK / GB2312: `A6 CC`.
    Gbk,
    /// Windows-1252 / Latin-1: `B5`.
    Latin1,
    /// UTF-8 micro sign: `C2 B5`.
    Utf8MicroSign,
    /// UTF-8 Greek mu: `CE BC`.
    Utf8Mu,
    /// ASCII `um`.
    Ascii,
    /// A prefix no code page decodes (`[mm] [?m]` with an odd byte): read with a warning.
    Undecodable,
    /// No units line at all: read with a warning.
    Missing,
}

impl Micro {
    pub const ALL: [Micro; 7] = [
        Micro::Gbk,
        Micro::Latin1,
        Micro::Utf8MicroSign,
        Micro::Utf8Mu,
        Micro::Ascii,
        Micro::Undecodable,
        Micro::Missing,
    ];

    /// The units line's bytes (without its CRLF).
    pub fn units_line(self) -> &'static [u8] {
        match self {
            Micro::Gbk => b"[mm]\t[\xA6\xCCm]",
            Micro::Latin1 => b"[mm]\t[\xB5m]",
            Micro::Utf8MicroSign => b"[mm]\t[\xC2\xB5m]",
            Micro::Utf8Mu => b"[mm]\t[\xCE\xBCm]",
            Micro::Ascii => b"[mm]\t[um]",
            Micro::Undecodable => b"[mm]\t[\x9Dm]",
            Micro::Missing => b"",
        }
    }

    /// Whether reading the file must warn about its units.
    pub fn warns(self) -> bool {
        matches!(self, Micro::Undecodable | Micro::Missing)
    }
}

/// A flat's shape along the section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A short flat with a sharp bottom: straight flanks meeting in a point rounded over ±1 mm.
    V,
    /// A long flat: rounded ends and a flat bottom over the middle half.
    FlatBottom,
    /// A shallow short flat: the parabola of a chord.
    Chord,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatSpec {
    pub shape: Shape,
    /// m
    pub length: f64,
    /// m
    pub depth: f64,
    /// Position of the flat centre on the wheel (forward trace), m.
    pub centre: f64,
}

impl FlatSpec {
    /// Depth below the unworn surface at `x` from the centre, m.
    pub fn depth_at(&self, x: f64) -> f64 {
        let u = (2.0 * x / self.length).abs();
        if u >= 1.0 {
            return 0.0;
        }
        match self.shape {
            Shape::V => {
                // |u| rounded by a parabola within 1 mm of the bottom.
                let r = (2e-3 / self.length).min(0.5);
                let v = if u < r { 0.5 * (r + u * u / r) } else { u };
                self.depth * (1.0 - v) / (1.0 - 0.5 * r)
            }
            Shape::FlatBottom => {
                let e = ((u - 0.5) / 0.5).max(0.0);
                self.depth * (1.0 - e * e)
            }
            Shape::Chord => self.depth * (1.0 - u * u),
        }
    }
}

/// One section to generate.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionSpec {
    pub flat: Option<FlatSpec>,
    /// Roughness σ, m.
    pub sigma: f64,
    /// Peak of the long wave, m.
    pub wave: f64,
    pub spikes: usize,
    /// 15–25 µm dips, one or two points wide, as (position index on the wheel, depth m).
    pub dips: Vec<(usize, f64)>,
    pub reversed: bool,
    /// First point and count of a partial record.
    pub partial: Option<(usize, usize)>,
    pub micro: Micro,
}

/// A generated section and its truth.
pub struct Generated {
    /// Positions in file order, m.
    pub positions: Vec<f64>,
    pub deviations: Vec<f64>,
    /// Hand-measured depth, m (`None` for a noise-only section).
    pub depth: Option<f64>,
    /// The long wave at the deepest point, m, and that point's raw deviation, m.
    pub baseline_at_bottom: f64,
    pub raw_minimum: f64,
}

impl SectionSpec {
    /// A noise-only section with realistic statistics drawn from `rng`; one of its dips is near a record end.
    pub fn noise_only(rng: &mut Noise, micro: Micro) -> Self {
        let mut dips = vec![];
        for k in 0..1 + (rng.uniform() * 3.0) as usize {
            let at = if k == 0 {
                let off = 2 + (rng.uniform() * 12.0) as usize;
                if rng.uniform() < 0.5 { off } else { RECORD - 1 - off }
            } else {
                (rng.uniform() * RECORD as f64) as usize
            };
            dips.push((at, (15.0 + 10.0 * rng.uniform()) * 1e-6));
        }
        Self {
            flat: None,
            sigma: (4.0 + 3.0 * rng.uniform()) * 1e-6,
            wave: (20.0 + 30.0 * rng.uniform()) * 1e-6,
            spikes: 10 + (rng.uniform() * 81.0) as usize,
            dips,
            reversed: rng.uniform() < 0.5,
            partial: None,
            micro,
        }
    }

    pub fn generate(&self, rng: &mut Noise) -> Generated {
        let circumference = RECORD as f64 * 1e-3;
        let tau = std::f64::consts::TAU;
        let (p1, p2, p3) = (rng.uniform() * tau, rng.uniform() * tau, rng.uniform() * tau);
        let wave = |s: f64| {
            let t = tau * s / circumference;
            self.wave * (0.6 * (t + p1).sin() + 0.3 * (2.0 * t + p2).sin() + 0.1 * (3.0 * t + p3).sin())
        };
        // The wheel, point by point (index = position on the wheel in mm).
        let mut noise: Vec<f64> = (0..RECORD).map(|_| self.sigma * rng.normal()).collect();
        for &(at, depth) in &self.dips {
            let width = 1 + (rng.uniform() * 2.0) as usize;
            for n in &mut noise[at..(at + width).min(RECORD)] {
                *n = -depth * (1.0 + 0.1 * rng.normal());
            }
        }
        let flat_depth = |k: usize| self.flat.map_or(0.0, |f| f.depth_at(k as f64 * 1e-3 - f.centre));
        let mut wheel: Vec<f64> = (0..RECORD)
            .map(|k| wave(k as f64 * 1e-3) - flat_depth(k) + noise[k])
            .collect();
        let on_flat = |k: usize| {
            self.flat
                .is_some_and(|f| (k as f64 * 1e-3 - f.centre).abs() < 0.5 * f.length + 3e-3)
        };
        let (mut depth, mut baseline_at_bottom, mut raw_minimum) = (None, 0.0, 0.0);
        if self.flat.is_some() {
            let (k, d) = (0..RECORD)
                .filter(|&k| on_flat(k))
                .map(|k| (k, wave(k as f64 * 1e-3) - wheel[k]))
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            (depth, baseline_at_bottom, raw_minimum) = (Some(d), wave(k as f64 * 1e-3), wheel[k]);
        }
        // Isolated: no spike within 12 points of another or of a dip.
        let mut taken: Vec<usize> = self.dips.iter().map(|d| d.0).collect();
        for _ in 0..self.spikes {
            let k = 1 + (rng.uniform() * (RECORD - 5) as f64) as usize;
            if on_flat(k) || on_flat(k + 3) || taken.iter().any(|&t| t.abs_diff(k) < 12) {
                continue;
            }
            taken.push(k);
            let (width, up) = (1 + (rng.uniform() * 3.0) as usize, rng.uniform() < 0.85);
            // Smaller "spikes" than 30 µm are the roughness's own (4–7 σ at most).
            let height = (30.0 + 70.0 * rng.uniform()) * 1e-6 * if up { 1.0 } else { -1.0 };
            for w in 0..width {
                wheel[k + w] += height * if w == 1 { 1.0 } else { 0.6 };
            }
        }
        let (first, count) = self.partial.unwrap_or((0, RECORD));
        let mut positions = Vec::with_capacity(count);
        let mut deviations = Vec::with_capacity(count);
        for i in first..first + count {
            // A reversed trace meets the wheel's points in the opposite order.
            let k = if self.reversed { RECORD - 1 - i } else { i };
            positions.push(i as f64 * 1e-3);
            deviations.push(wheel[k]);
        }
        Generated {
            positions,
            deviations,
            depth,
            baseline_at_bottom,
            raw_minimum,
        }
    }
}

/// The bytes of an instrument export of `g`, with the µ written as `micro` writes it.
pub fn export_bytes(name: &str, g: &Generated, micro: Micro) -> Vec<u8> {
    let trace = Trace {
        source: name.into(),
        positions: g.positions.clone(),
        deviations: g.deviations.clone(),
        ..Trace::default()
    };
    let header = InstrumentHeader {
        project: Some("Radsatzprüfung".into()),
        file_name: Some(name.into()),
        ..InstrumentHeader::default()
    };
    let bytes = write_instrument(&trace, &header);
    let latin1 = Micro::Latin1.units_line();
    let at = bytes.windows(latin1.len()).position(|w| w == latin1).unwrap();
    let mut out = bytes[..at].to_vec();
    let rest = &bytes[at + latin1.len()..];
    if micro == Micro::Missing {
        out.extend_from_slice(&rest[2..]); // the line and its CRLF
    } else {
        out.extend_from_slice(micro.units_line());
        out.extend_from_slice(rest);
    }
    out
}

/// A set of ten sections across a flat of `depth` (m) at its deepest section: depths falling off as a parabola
/// across the tread, the outer sections noise-only, each section's length that of a chord of its depth on a
/// 460 mm wheel (8–55 mm), short flats V-bottomed (a chord's parabola when shallower than 0.1 mm) and long
/// ones flat-bottomed, sections 1, 4 and 7 reversed,
/// section 5 a partial record, and the units lines in every encoding in turn.
pub fn flat_set(depth: f64, noise_only: &[usize], rng: &mut Noise) -> Vec<SectionSpec> {
    let with_flat: Vec<usize> = (0..10).filter(|j| !noise_only.contains(j)).collect();
    let middle = 0.5 * (with_flat[0] + with_flat[with_flat.len() - 1]) as f64;
    let half = 0.5 * (with_flat.len() as f64 + 1.0);
    (0..10)
        .map(|j| {
            let micro = Micro::ALL[j % Micro::ALL.len()];
            let mut spec = SectionSpec::noise_only(rng, micro);
            spec.reversed = [1, 4, 7].contains(&j);
            if noise_only.contains(&j) {
                return spec;
            }
            spec.dips.clear();
            let u = (j as f64 - middle) / half;
            let d = depth * (1.0 - u * u) * (0.97 + 0.06 * rng.uniform());
            let length = (2.0 * (2.0 * 0.46 * d).sqrt() * (0.8 + 0.4 * rng.uniform())).clamp(8e-3, 55e-3);
            let shape = match (length < 25e-3, d < 0.1e-3) {
                (true, false) => Shape::V,
                (true, true) => Shape::Chord,
                (false, _) => Shape::FlatBottom,
            };
            spec.flat = Some(FlatSpec {
                shape,
                length,
                depth: d,
                centre: 1.2 + 0.01 * rng.normal(),
            });
            if j == 5 {
                spec.partial = Some((600, 1400));
            }
            spec
        })
        .collect()
}

/// Writes `set` into `dir` as instrument exports; the paths and what was generated, in set order.
pub fn write_set(set: &[SectionSpec], dir: &Path, rng: &mut Noise) -> (Vec<PathBuf>, Vec<Generated>) {
    let mut paths = Vec::new();
    let mut generated = Vec::new();
    for (j, spec) in set.iter().enumerate() {
        let name = format!("trace_{j:02}.dat");
        let g = spec.generate(rng);
        let path = dir.join(&name);
        std::fs::write(&path, export_bytes(&name, &g, spec.micro)).unwrap();
        paths.push(path);
        generated.push(g);
    }
    (paths, generated)
}
