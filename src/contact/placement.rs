//! The profiles on the track: rails canted and set to gauge, wheels set to their back-to-back distance
//! (frames and signs in [`super`]).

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
        Ok(Self {
            right_offset: options.back_to_back / 2.0 - right.range().0,
            left_offset: options.back_to_back / 2.0 - left.range().0,
            right,
            left,
            options,
        })
    }

    /// The same wheelset with another right wheel (same flange back position assumed from its profile).
    pub fn with_right(&self, right: Profile) -> Self {
        Self {
            right_offset: self.options.back_to_back / 2.0 - right.range().0,
            right,
            left: self.left.clone(),
            left_offset: self.left_offset,
            options: self.options,
        }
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
