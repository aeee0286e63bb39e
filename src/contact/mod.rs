//! Wheel–rail contact geometry: profiles, their placement on the track, the rigid contact search of a
//! wheelset, the rolling-radius difference and equivalent conicity, the Hertz coefficient, and the
//! lateral jump of the contact point over a flat (the paper's Sections 4.2 and 5.4).
//!
//! # Sign conventions (the only place they are written)
//! Every length is in metres, every angle in radians.
//! - **Rail profile** (local): y lateral from the crown, positive toward the field side (away from the
//!   track centre); z up, z = 0 at the crown. Standard heads are symmetric.
//! - **Wheel profile** (local): y lateral from the nominal rolling circle (the tape circle), positive
//!   toward the field side, negative toward the flange; z down (away from the axle, toward the rail),
//!   z = 0 on the nominal circle. The local rolling radius is r(y) = r0 + z(y); the flange tip has the
//!   largest z, and the flange back is the profile's smallest y.
//! - **Track**: Y lateral from the track centre line, positive to the right rail; Z up. Each side is
//!   worked in its own *side frame* u = ±Y (outward positive, + on the right, − on the left), so a profile
//!   means the same on both sides (the left side is the mirror image of the right one).
//! - **Wheelset**: lateral displacement y positive to the right; roll φ positive when the right wheel
//!   rises (rotation about the running direction, counter-clockwise seen from behind with Y right, Z up).
//! - **Cant**: each rail is tilted toward the track centre by atan(1/n) (1:40 by default): in its side
//!   frame the head is rotated counter-clockwise, so its field side rises.
//! - **Contact angle** δ: angle of the common tangent in the side frame, positive when the rail surface
//!   rises outward (≈ +1/40 on a canted rail's crown, ≈ +60°–70° at flange contact).
//! - **Curvatures**: 1/radius, positive where the body is convex at the contact point (its centre of
//!   curvature inside the body): a rail crown and a cone's rolling circle are positive, a hollow worn
//!   tread is negative laterally. The wheel's rolling-direction curvature is cos δ_w / r.
//! - **Flat on the tread**: the flat's lateral coordinate is the wheel's local y (the flat is centred on
//!   the nominal rolling circle, as the flat model defines it), and its depth lowers the local radius:
//!   z_flat(y) = z(y) − deviation(x, y).

pub mod conicity;
pub mod format;
pub mod halfspace;
pub mod hertz;
pub mod jump;
pub mod lateral;
pub mod placement;
pub mod profile;
pub mod rolling;
pub mod search;
pub mod shape;
pub mod standard;

pub use placement::{Track, TrackOptions, Wheelset, WheelsetOptions};
pub use profile::Profile;
pub use search::{Contact, SearchOptions, WheelsetContact, solve};
pub use standard::{ProfileKind, Standard};

use thiserror::Error;

/// What can go wrong in the contact geometry; each message names the profile or parameter.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ContactError {
    #[error("profile '{name}' has {found} points; at least 4 are needed")]
    TooFewPoints { name: String, found: usize },
    #[error("profile '{name}': y must increase strictly, but point {index} (counting from 0) does not")]
    NotIncreasing { name: String, index: usize },
    #[error("{parameter} = {value} is outside its allowed range {allowed}")]
    OutOfRange {
        parameter: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("rail profile '{name}' does not reach {depth_mm} mm below its top on the gauge side")]
    NoGaugePoint { name: String, depth_mm: f64 },
    #[error("the wheel does not touch the rail on the {side} side at lateral displacement {lateral_mm} mm")]
    NoContact { side: &'static str, lateral_mm: f64 },
    #[error("the roll of the wheelset did not converge at lateral displacement {lateral_mm} mm")]
    RollNotConverged { lateral_mm: f64 },
    #[error(
        "no Hertz contact: the relative curvatures are A = {a} 1/m and B = {b} 1/m (both must be positive; a conformal contact needs a non-Hertzian model)"
    )]
    NotHertzian { a: f64, b: f64 },
    #[error("profile '{name}': point {index} (counting from 0) lies within {limit_mm} mm of the one before it in y")]
    TooClose { name: String, index: usize, limit_mm: f64 },
    #[error("profile '{name}' has {found} points, more than the {limit} a profile may have")]
    TooManyPoints { name: String, found: usize, limit: usize },
    #[error(
        "profile '{name}': point {index} (counting from 0) at y = {y_mm} mm, z = {z_mm} mm lies beyond y ±{y_limit_mm} mm, z ±{z_limit_mm} mm"
    )]
    BeyondExtent {
        name: String,
        index: usize,
        y_mm: Number,
        z_mm: Number,
        y_limit_mm: f64,
        z_limit_mm: f64,
    },
    #[error("{what} would need {points} points at a step of {step_mm} mm, more than its limit of {limit}")]
    GridTooLarge {
        what: &'static str,
        points: Number,
        step_mm: Number,
        limit: usize,
    },
    #[error(transparent)]
    Flat(#[from] crate::geometry::ParamError),
}

/// A number in a message: plain while it reads well, in exponent form when it is huge or tiny (a
/// hostile file's 1e300 is not printed with 300 digits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number(pub f64);

impl std::fmt::Display for Number {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
            // Six significant digits, without trailing zeros: 1e300, 2.00067e-313.
            let text = format!("{v:.5e}");
            let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
            let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
            write!(f, "{mantissa}e{exponent}")
        } else {
            write!(f, "{v}")
        }
    }
}

/// `points` (a grid's point count of `step`, m, as computed in f64) as a count, refused beyond `limit`
/// before anything is allocated for it.
pub(crate) fn grid_points(what: &'static str, points: f64, step: f64, limit: usize) -> Result<usize, ContactError> {
    // NaN fails the comparison as well.
    if points >= 0.0 && points <= limit as f64 {
        Ok(points as usize)
    } else {
        Err(ContactError::GridTooLarge {
            what,
            points: Number(points),
            step_mm: Number(crate::units::m_to_mm(step)),
            limit,
        })
    }
}

/// Checks that `value` is finite and inside [lo, hi].
pub(crate) fn check_range(
    parameter: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    allowed: &'static str,
) -> Result<f64, ContactError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(ContactError::OutOfRange {
            parameter,
            value,
            allowed,
        })
    }
}
