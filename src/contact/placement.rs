//! The profiles on the track: rails canted and set to gauge, wheels set to their back-to-back distance
//! (frames and signs in [`super`]).
//!
//! # Where a wheel sits
//! A wheel profile is placed by its own frame (y = 0 on the nominal rolling circle, as SIMPACK and
//! CONTACT define it) and the y of its flange back: the inner faces are the back-to-back distance apart.
//! The flange back is the profile's own ([`Profile::flange_back`]: the standard's, a near-vertical face the
//! file's points begin with, or one given, like CONTACT's FBPOS), else [`DEFAULT_FLANGE_BACK`] from the
//! rolling circle. Where the points begin is not the flange back: measured and exchanged files often stop
//! short of it, and taking their first point for it would move the wheel by as much.

use super::profile::Profile;
use super::standard::ProfileKind;
use super::{ContactError, check_range};

/// Track layout.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrackOptions {
    /// Track gauge between the gauge points, m (standard 1.435).
    pub gauge: f64,
    /// Depth of the gauge point below the rail top, m (14 mm, or 16 mm in some networks).
    pub gauge_depth: f64,
    /// Rail cant as a slope, tan of the inclination toward the track centre (1/40; 0 for upright rails).
    pub cant: f64,
}

impl Default for TrackOptions {
    fn default() -> Self {
        Self {
            gauge: 1.435,
            gauge_depth: 0.014,
            cant: 1.0 / 40.0,
        }
    }
}

/// A rail placed on the track, in its side frame (u outward from the track centre, Z up).
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// The rail profile in its own frame.
    pub rail: Profile,
    /// The same surface in the side frame, Z(u).
    pub placed: Profile,
    /// Lateral position of the rail's profile origin (the crown) in the side frame, m.
    pub offset: f64,
    /// Cant angle, rad.
    pub cant_angle: f64,
    pub options: TrackOptions,
}

impl Track {
    /// Cants the rail and sets it to gauge. The gauge point is the gauge-side point `gauge_depth` below
    /// the canted rail's highest point.
    pub fn new(rail: Profile, options: TrackOptions) -> Result<Self, ContactError> {
        check_range("gauge", options.gauge, 0.5, 2.5, "0.5 … 2.5 m")?;
        check_range("gauge depth", options.gauge_depth, 0.0, 0.03, "0 … 0.03 m")?;
        // Steeper cants would fold the 1:20 flank over in the side frame.
        check_range("cant", options.cant, 0.0, 1.0 / 25.0, "0 … 1/25")?;
        let theta = options.cant.atan();
        let (s, c) = theta.sin_cos();
        let turned: Vec<(f64, f64)> = rail.points().map(|(y, z)| (y * c - z * s, y * s + z * c)).collect();
        let at_origin = Profile::from_points(&rail.name, ProfileKind::Rail, &turned)?;
        let gauge_u = gauge_point(&at_origin, options.gauge_depth).ok_or_else(|| ContactError::NoGaugePoint {
            name: rail.name.clone(),
            depth_mm: crate::units::m_to_mm(options.gauge_depth),
        })?;
        let offset = options.gauge / 2.0 - gauge_u;
        let shifted: Vec<(f64, f64)> = turned.iter().map(|&(u, z)| (u + offset, z)).collect();
        let placed = Profile::from_points(&rail.name, ProfileKind::Rail, &shifted)?;
        Ok(Self {
            rail,
            placed,
            offset,
            cant_angle: theta,
            options,
        })
    }

    /// A point (u, Z) of the side frame in the rail's own frame (y, z).
    pub fn to_rail(&self, u: f64, z: f64) -> (f64, f64) {
        let (s, c) = self.cant_angle.sin_cos();
        let du = u - self.offset;
        (du * c + z * s, -du * s + z * c)
    }
}

/// u of the gauge-side point `depth` below the highest point of the placed profile `p`.
fn gauge_point(p: &Profile, depth: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = p.points().collect();
    let (top_i, &(_, top)) = pts.iter().enumerate().max_by(|a, b| a.1.1.total_cmp(&b.1.1))?;
    let target = top - depth;
    // Walk from the top toward the track centre (decreasing u) to the first point below the target.
    let below = (0..top_i).rev().find(|&i| pts[i].1 <= target)?;
    let f = |u: f64| p.z(u) - target;
    crate::numerics::brent_root(f, pts[below].0, pts[below + 1].0, 1e-12)
}

/// Distance from the nominal rolling circle (tape circle) to the flange back face of a wheel whose
/// profile does not say, m: EN 13715's 70 mm (S1002), which TB/T 449's LMA and LMB10 share.
pub const DEFAULT_FLANGE_BACK: f64 = 0.070;

/// A profile that reaches to within this of its flange back reaches it, m (a file's rounding).
const FACE_REACHED: f64 = 1e-6;

/// y of the flange back of `wheel` in its frame, m: its own, else [`DEFAULT_FLANGE_BACK`] inward.
pub fn flange_back(wheel: &Profile) -> f64 {
    wheel.flange_back().unwrap_or(-DEFAULT_FLANGE_BACK)
}

/// What a user should know about where `wheel` sits: it stops short of the flange back it is placed by
/// (then the part that is missing cannot touch), or reaches beyond it.
pub fn placement_warning(wheel: &Profile) -> Option<String> {
    let back = flange_back(wheel);
    let start = wheel.range().0;
    let mm = crate::units::m_to_mm;
    let whence = if wheel.flange_back().is_some() {
        String::new()
    } else {
        format!(
            " ({} mm inward of the rolling circle, EN 13715's distance: give the wheel's own if it differs)",
            mm(DEFAULT_FLANGE_BACK)
        )
    };
    if start > back + FACE_REACHED {
        Some(format!(
            "wheel profile '{}' starts at y = {:.3} mm, {:.3} mm short of its flange back at y = {:.3} mm{whence}: it is placed by the flange back, not by its first point",
            wheel.name,
            mm(start),
            mm(start - back),
            mm(back)
        ))
    } else if start < back - FACE_REACHED {
        Some(format!(
            "wheel profile '{}' starts at y = {:.3} mm, {:.3} mm beyond its flange back at y = {:.3} mm{whence}",
            wheel.name,
            mm(start),
            mm(back - start),
            mm(back)
        ))
    } else {
        None
    }
}

/// Wheelset layout.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WheelsetOptions {
    /// Distance between the wheels' inner faces (flange backs), m (1.353; 1.360 on some networks).
    pub back_to_back: f64,
    /// Nominal rolling radius r0, m (the flat model's Rw).
    pub radius: f64,
}

impl Default for WheelsetOptions {
    fn default() -> Self {
        Self {
            back_to_back: 1.353,
            radius: 0.46,
        }
    }
}

/// A wheelset: the two wheel profiles and where their nominal circles sit.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheelset {
    /// The right wheel (the one a flat is cut into).
    pub right: Profile,
    pub left: Profile,
    /// Lateral distance of each nominal rolling circle from the wheelset centre, m: half the
    /// back-to-back distance plus the flange back's distance from the nominal circle.
    pub right_offset: f64,
    pub left_offset: f64,
    /// y of each wheel's flange back in its profile's frame, m ([`flange_back`]).
    pub right_flange_back: f64,
    pub left_flange_back: f64,
    pub options: WheelsetOptions,
}

impl Wheelset {
    /// Both wheels with the same profile.
    pub fn new(wheel: Profile, options: WheelsetOptions) -> Result<Self, ContactError> {
        Self::with_wheels(wheel.clone(), wheel, options)
    }

    pub fn with_wheels(right: Profile, left: Profile, options: WheelsetOptions) -> Result<Self, ContactError> {
        check_range("back-to-back", options.back_to_back, 0.5, 2.5, "0.5 … 2.5 m")?;
        check_range("wheel radius", options.radius, 0.1, 1.0, "0.1 … 1 m")?;
        let (right_flange_back, left_flange_back) = (flange_back(&right), flange_back(&left));
        Ok(Self {
            right_offset: options.back_to_back / 2.0 - right_flange_back,
            left_offset: options.back_to_back / 2.0 - left_flange_back,
            right_flange_back,
            left_flange_back,
            right,
            left,
            options,
        })
    }

    /// The same wheelset with another right wheel, placed by its own flange back.
    pub fn with_right(&self, right: Profile) -> Self {
        let right_flange_back = flange_back(&right);
        Self {
            right_offset: self.options.back_to_back / 2.0 - right_flange_back,
            right_flange_back,
            right,
            left: self.left.clone(),
            left_offset: self.left_offset,
            left_flange_back: self.left_flange_back,
            options: self.options,
        }
    }

    /// What a user should know about where the wheels sit ([`placement_warning`]), once per profile.
    pub fn warnings(&self) -> Vec<String> {
        let mut out: Vec<String> = placement_warning(&self.right).into_iter().collect();
        if let Some(w) = placement_warning(&self.left)
            && !out.contains(&w)
        {
            out.push(w);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Standard;

    #[test]
    fn gauge_points_sit_at_half_the_gauge_and_the_given_depth() {
        for depth in [0.014, 0.016] {
            let options = TrackOptions {
                gauge_depth: depth,
                ..TrackOptions::default()
            };
            let t = Track::new(Profile::standard(Standard::Uic60E1), options).unwrap();
            let top = t.placed.points().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
            let z = t.placed.z(0.7175);
            assert!((z - (top - depth)).abs() < 1e-9, "{z} vs {}", top - depth);
            // The crown lies about 30–40 mm outside the gauge point for a 60 kg head.
            assert!(t.offset > 0.7175 + 0.025 && t.offset < 0.7175 + 0.045, "{}", t.offset);
        }
    }

    #[test]
    fn rail_frame_round_trip() {
        let t = Track::new(Profile::standard(Standard::Chn60), TrackOptions::default()).unwrap();
        let (y, z) = (0.012, t.rail.z(0.012));
        let (s, c) = t.cant_angle.sin_cos();
        let (u, zz) = (t.offset + y * c - z * s, y * s + z * c);
        let back = t.to_rail(u, zz);
        assert!((back.0 - y).abs() < 1e-15 && (back.1 - z).abs() < 1e-15);
        assert!((t.placed.z(u) - zz).abs() < 1e-9);
    }
}
