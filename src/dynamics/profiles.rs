//! The contact geometry of the wheel and rail profiles in a run: the flat wheelset on its track, the
//! flat wheel's tread across its width ([`Clearance`]), and the stiffness of the multi-strip contact.
//! The profiles are the same on both wheels, so a flat on the left wheel is the right wheel's case of the
//! mirrored wheelset (lateral displacement −y).

use super::DynamicsError;
use super::excitation::{FlatInput, FlatSource};
use super::halfspace::{HalfSpaceLaw, TableRange};
use super::params::{HalfSpaceParams, ProfilePair, Side};
use crate::contact::format::{ReadOptions, load};
use crate::contact::halfspace::SolveOptions;
use crate::contact::hertz::{Elastic, coefficient};
use crate::contact::lateral::Clearance;
use crate::contact::rolling::{FlatDeviation, RollingContact, RollingError, RollingOptions};
use crate::contact::{
    Profile, ProfileKind, SearchOptions, Standard, Track, TrackOptions, Wheelset, WheelsetOptions, solve,
};
use crate::files;
use crate::geometry::debug_hash;
use std::sync::{Arc, Mutex, OnceLock};

/// Lateral resolution of the section that follows the contact point, m.
pub const SECTION_STEP: f64 = 0.25e-3;

/// A wheel or rail profile: a built-in by name, or a file read and parsed once, by [`ProfileSource::resolve`]
/// (which the readers of presets and options call, so a bad file fails before any run), and shared by every
/// clone of the simulation naming it. Written (in presets and records) as the name or the path as given.
#[derive(Debug, Clone)]
pub enum ProfileSource {
    Standard(Standard),
    File(Arc<ProfileFile>),
}

/// A profile file and, once read, its profile (or why it could not be read).
#[derive(Debug)]
pub struct ProfileFile {
    /// The path as given (relative to the working directory).
    pub given: String,
    parsed: OnceLock<Result<Profile, String>>,
}

impl ProfileSource {
    /// The source `text` names: a built-in profile (case-insensitive), else a file, not read yet.
    pub fn named(text: &str) -> Self {
        match Standard::by_name(text) {
            Some(s) => ProfileSource::Standard(s),
            None => ProfileSource::File(Arc::new(ProfileFile {
                given: text.to_string(),
                parsed: OnceLock::new(),
            })),
        }
    }

    /// The name or path, as presets write it.
    pub fn text(&self) -> &str {
        match self {
            ProfileSource::Standard(s) => s.name(),
            ProfileSource::File(f) => &f.given,
        }
    }

    /// The profile as a `kind` profile; a file is read on the first call only (by whichever clone), and
    /// its error is kept. `field` names the source in errors (`contact.profiles.wheel`).
    pub fn resolve(&self, kind: ProfileKind, field: &str) -> Result<Profile, DynamicsError> {
        let options = ReadOptions::new(kind);
        match self {
            ProfileSource::Standard(s) => load(s.name(), &options, read_profile).map_err(|e| contact_error(field, e)),
            ProfileSource::File(f) => f
                .parsed
                .get_or_init(|| load(&f.given, &options, read_profile).map_err(|e| e.to_string()))
                .clone()
                .map_err(|e| contact_error(field, e)),
        }
    }
}

impl PartialEq for ProfileSource {
    /// The same built-in, or the same path.
    fn eq(&self, other: &Self) -> bool {
        self.text() == other.text()
    }
}

impl serde::Serialize for ProfileSource {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.text())
    }
}

impl<'de> serde::Deserialize<'de> for ProfileSource {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        Ok(Self::named(&text))
    }
}

impl ProfilePair {
    /// Reads and parses the wheel and rail profiles (once: see [`ProfileSource`]).
    pub fn resolve(&self) -> Result<(), DynamicsError> {
        self.wheel.resolve(ProfileKind::Wheel, "contact.profiles.wheel")?;
        self.rail.resolve(ProfileKind::Rail, "contact.profiles.rail")?;
        Ok(())
    }
}

/// The flat wheelset and its track.
pub struct Pair {
    wheelset: Wheelset,
    track: Track,
    /// The flat wheel's lateral displacement in the frame where it is the right wheel, m.
    lateral: f64,
    /// A hash of the three above, made once: part of a half-space table's key.
    fingerprint: u64,
}

/// A profile file's text, at most [`files::cap::PROFILE`] bytes (a device or a huge file stops there).
fn read_profile(path: &std::path::Path) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind};
    files::read_text_capped(path, files::cap::PROFILE).map_err(|e| match e {
        files::ReadError::Io { source, .. } => source,
        files::ReadError::TooLarge { limit_mb, .. } => Error::new(
            ErrorKind::InvalidData,
            format!("larger than {limit_mb} MB, the limit for a profile file (is it the right file?)"),
        ),
        files::ReadError::NotText { .. } => Error::new(ErrorKind::InvalidData, "not UTF-8 text"),
    })
}

fn contact_error(what: &str, e: impl std::fmt::Display) -> DynamicsError {
    DynamicsError::Contact(format!("{what}: {e}"))
}

impl Pair {
    pub fn new(pair: &ProfilePair, radius: f64, flat_side: Side) -> Result<Self, DynamicsError> {
        let wheel = pair.wheel.resolve(ProfileKind::Wheel, "contact.profiles.wheel")?;
        let rail = pair.rail.resolve(ProfileKind::Rail, "contact.profiles.rail")?;
        let track = Track::new(
            rail,
            TrackOptions {
                gauge: pair.gauge,
                gauge_depth: pair.gauge_depth,
                cant: pair.cant,
            },
        )
        .map_err(|e| contact_error("contact.profiles", e))?;
        let wheelset = Wheelset::new(
            wheel,
            WheelsetOptions {
                back_to_back: pair.back_to_back,
                radius,
            },
        )
        .map_err(|e| contact_error("contact.profiles", e))?;
        let lateral = match flat_side {
            Side::Right => pair.lateral,
            Side::Left => -pair.lateral,
        };
        let fingerprint = debug_hash(&(&wheelset, &track, lateral));
        Ok(Self {
            wheelset,
            track,
            lateral,
            fingerprint,
        })
    }

    /// The flat wheel's tread across its width at `step`, where its gap stays below `gap_limit`, with
    /// the Hertz coefficient (steel on steel) at each point when `with_hertz`.
    pub fn clearance(&self, step: f64, gap_limit: f64, with_hertz: bool) -> Result<Clearance, DynamicsError> {
        Clearance::new(
            &self.wheelset,
            &self.track,
            self.lateral,
            step,
            gap_limit,
            &SearchOptions::default(),
            with_hertz.then_some(&Elastic::default()),
        )
        .map_err(|e| contact_error("contact.profiles", e))
    }

    /// The Hertz coefficient at the flat wheel's contact point without the flat, m/N^(2/3) (None where the
    /// pair is not Hertzian there).
    pub fn contact_hertz(&self) -> Result<Option<f64>, DynamicsError> {
        let c = solve(&self.wheelset, &self.track, self.lateral, &SearchOptions::default())
            .map_err(|e| contact_error("contact.profiles", e))?
            .right;
        Ok(coefficient(
            c.wheel_rolling_curvature,
            c.wheel_lateral_curvature,
            c.rail_lateral_curvature,
            &Elastic::default(),
        )
        .ok())
    }
}

/// The contact geometry of the runs given it: each wheelset on its track and each clearance table,
/// built once per distinct profiles, wheel radius and flat side (and per table step and reach) and shared
/// by those runs, e.g. the points of one study. Building holds the lock, so concurrent runs wait for one
/// build instead of repeating it.
#[derive(Default)]
pub struct ContactGeometry {
    pairs: Mutex<Vec<Arc<PairTables>>>,
}

/// One wheelset on its track and its clearance tables.
pub struct PairTables {
    key: (ProfilePair, u64, Side),
    pub pair: Pair,
    clearances: Mutex<Vec<ClearanceEntry>>,
}

/// A clearance table by (step, gap limit, with Hertz coefficients).
type ClearanceEntry = ((u64, u64, bool), Arc<Clearance>);

impl ContactGeometry {
    /// The wheelset of `pair` with wheels of `radius` on its track, the flat on `flat_side`.
    pub fn tables(&self, pair: &ProfilePair, radius: f64, flat_side: Side) -> Result<Arc<PairTables>, DynamicsError> {
        let key = (pair.clone(), radius.to_bits(), flat_side);
        let mut pairs = self.pairs.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(t) = pairs.iter().find(|t| t.key == key) {
            return Ok(Arc::clone(t));
        }
        let tables = Arc::new(PairTables {
            pair: Pair::new(pair, radius, flat_side)?,
            key,
            clearances: Mutex::new(Vec::new()),
        });
        pairs.push(Arc::clone(&tables));
        Ok(tables)
    }

    /// Wheelsets built so far and the clearance tables of each.
    pub fn built(&self) -> Vec<usize> {
        let pairs = self.pairs.lock().unwrap_or_else(|e| e.into_inner());
        pairs
            .iter()
            .map(|t| t.clearances.lock().unwrap_or_else(|e| e.into_inner()).len())
            .collect()
    }
}

impl PairTables {
    /// [`Pair::clearance`], built on the first call with these arguments.
    pub fn clearance(&self, step: f64, gap_limit: f64, with_hertz: bool) -> Result<Arc<Clearance>, DynamicsError> {
        let key = (step.to_bits(), gap_limit.to_bits(), with_hertz);
        let mut tables = self.clearances.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, c)) = tables.iter().find(|(k, _)| *k == key) {
            return Ok(Arc::clone(c));
        }
        let c = Arc::new(self.pair.clearance(step, gap_limit, with_hertz)?);
        tables.push((key, Arc::clone(&c)));
        Ok(c)
    }
}

/// How far from the contact the section can move: no point whose gap exceeds the flat's depth can become
/// the lowest (the contact point itself opens by at most the depth).
pub fn section_gap_limit(flat: &FlatInput) -> f64 {
    let depth = match &flat.source {
        FlatSource::None | FlatSource::Baseline(_) => 0.0,
        FlatSource::Geometry(g) => {
            let (hx, hy) = (g.half_length(), g.half_width());
            let grid = 40;
            (0..=grid)
                .flat_map(|i| (0..=grid).map(move |j| (i, j)))
                .map(|(i, j)| {
                    let x = hx * (2.0 * i as f64 / grid as f64 - 1.0);
                    let y = hy * (2.0 * j as f64 / grid as f64 - 1.0);
                    g.deviation(x, y)
                })
                .fold(0.0, f64::max)
        }
    };
    // Room for the grid's sampling of the depth and the search tolerance.
    (1.2 * depth + 50e-6).min(0.02)
}

/// Stiffness of one strip, N/m: the strips of `clearance` compress under `static_load` as much as the
/// Hertz contact of coefficient `g` does.
pub fn strip_stiffness(clearance: &Clearance, g: f64, static_load: f64) -> f64 {
    let delta = super::hertz::compression(static_load, g);
    let overlap: f64 = clearance.gap.iter().map(|&c| (delta - c).max(0.0)).sum();
    static_load / overlap
}

/// Rolling positions beyond each end of the flat that the half-space table covers, m: the largest patch
/// (its semi-length at the table's largest force, about 12 mm at four times the static load on a
/// 460 mm wheel) must be clear of the flat at the first and last position.
const HALF_SPACE_REACH: f64 = 0.03;

impl Pair {
    /// The flat wheel's normal contact on the elastic half-space, tabulated over the flat
    /// ([`HalfSpaceLaw`]), for forces up to `params.force_factor` × `static_load`.
    pub fn half_space_law(
        &self,
        flat: &FlatInput,
        params: &HalfSpaceParams,
        static_load: f64,
    ) -> Result<Arc<HalfSpaceLaw>, DynamicsError> {
        let elastic = Elastic::from_shear(params.shear_modulus, params.poisson);
        // Only a surface enters the gap; a model that is a wheel-centre trajectory is refused here once.
        let deviation = || match &flat.source {
            FlatSource::None => Some(FlatDeviation::none()),
            FlatSource::Geometry(g) => Some(FlatDeviation::from_geometry(g.clone())),
            FlatSource::Baseline(b) => FlatDeviation::from_baseline(*b),
        };
        let Some(first) = deviation() else {
            return Err(DynamicsError::Invalid {
                parameter: "input".into(),
                value: f64::NAN,
                allowed: "half-space with a flat surface: a wheel-centre trajectory model is not a surface (use \
                          chord, haversine or indentation)"
                    .into(),
            });
        };
        let half = first.half_length;
        let (start, end) = (-half - HALF_SPACE_REACH, half + HALF_SPACE_REACH);
        let positions = ((end - start) / params.position_step).ceil() as usize + 1;
        let options = RollingOptions {
            element: params.element,
            elastic,
            lateral: self.lateral,
            solve: SolveOptions::default(),
        };
        let max_force = params.force_factor * static_load;
        // The potential area is chosen for half again the largest force, so the table's largest overlaps
        // stay inside it over the flat too.
        let make = |xs: &[f64]| -> Result<RollingContact, RollingError> {
            let flat = deviation().unwrap_or_else(FlatDeviation::none);
            RollingContact::new(&self.wheelset, &self.track, flat, xs, 1.5 * max_force, &options)
        };
        let range = TableRange {
            start,
            step: params.position_step,
            positions,
            max_force,
            overlaps: params.approach_steps,
        };
        // The inputs' key: the flat's fingerprint and everything `make` reads besides it.
        let flat_key = match &flat.source {
            FlatSource::None => Some(0),
            FlatSource::Geometry(g) => g.fingerprint(),
            FlatSource::Baseline(b) => Some(debug_hash(b)),
        };
        let inputs = flat_key.map(|f| debug_hash(&(f, self.fingerprint, params)));
        HalfSpaceLaw::cached(&make, &range, &elastic, inputs).map_err(|e| contact_error("contact.half_space", &e))
    }
}
