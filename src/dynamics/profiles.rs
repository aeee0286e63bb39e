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
use crate::contact::{ProfileKind, SearchOptions, Track, TrackOptions, Wheelset, WheelsetOptions, solve};
use crate::files;
use crate::geometry::debug_hash;
use std::sync::Arc;

/// Lateral resolution of the section that follows the contact point, m.
pub const SECTION_STEP: f64 = 0.25e-3;

/// The flat wheelset and its track.
pub struct Pair {
    wheelset: Wheelset,
    track: Track,
    /// The flat wheel's lateral displacement in the frame where it is the right wheel, m.
    lateral: f64,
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
        let read = read_profile;
        let wheel = load(&pair.wheel, &ReadOptions::new(ProfileKind::Wheel), read)
            .map_err(|e| contact_error("contact.profiles.wheel", e))?;
        let rail = load(&pair.rail, &ReadOptions::new(ProfileKind::Rail), read)
            .map_err(|e| contact_error("contact.profiles.rail", e))?;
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
        Ok(Self {
            wheelset,
            track,
            lateral,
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
        let inputs = flat_key.map(|f| debug_hash(&(f, &self.wheelset, &self.track, self.lateral, params)));
        HalfSpaceLaw::cached(&make, &range, &elastic, inputs).map_err(|e| contact_error("contact.half_space", &e))
    }
}
