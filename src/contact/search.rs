//! Rigid contact search of a wheelset at lateral displacement y and yaw 0 (frames in [`super`]).
//!
//! With yaw 0 every contact lies in the vertical plane through the axle, where the wheel's surface is
//! its profile turned by the roll φ. For a pose (y, φ, axle height h) the vertical gap between wheel and
//! rail, as a function of the wheel's local y, is scanned on a coarse grid and its local minima refined by
//! Brent's method; the lowest minimum of each side is where that wheel touches when the wheelset
//! is lowered. The roll is iterated (secant) until both sides' minimum gaps agree, so both wheels touch.
//! A further local minimum whose gap is within [`SearchOptions::two_point_gap`] of the lowest one is a
//! second contact point (tread and flange touching at once).

use super::placement::{Track, Wheelset};
use super::profile::Profile;
use super::{ContactError, check_range, grid_points};
use serde::Serialize;

/// A wheel's tread as the search sees it: z(y) with slope and curvature, in the wheel's local frame.
pub trait Tread {
    /// (z, dz/dy, d²z/dy²) at local y.
    fn eval(&self, y: f64) -> (f64, f64, f64);
    /// z alone at local y (the scan's hot path).
    fn z(&self, y: f64) -> f64 {
        self.eval(y).0
    }
    /// The local y range the profile covers.
    fn range(&self) -> (f64, f64);
}

impl Tread for Profile {
    #[inline]
    fn eval(&self, y: f64) -> (f64, f64, f64) {
        Profile::eval(self, y)
    }
    #[inline]
    fn z(&self, y: f64) -> f64 {
        Profile::z(self, y)
    }
    fn range(&self) -> (f64, f64) {
        Profile::range(self)
    }
}

/// Inputs of the search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct SearchOptions {
    /// Step of the coarse scan over the wheel profile, m. Local minima closer than this can merge.
    pub scan_step: f64,
    /// Part of the wheel profile next to the flange back left out of the search, m (the back face
    /// never touches the rail head).
    pub back_margin: f64,
    /// A second local minimum of the gap within this much of the lowest one counts as a second contact
    /// point, m.
    pub two_point_gap: f64,
    /// The two sides' minimum gaps agree to this when the roll has converged, m.
    pub roll_tolerance: f64,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            scan_step: 0.5e-3,
            back_margin: 3e-3,
            two_point_gap: 10e-6,
            roll_tolerance: 1e-11,
        }
    }
}

/// Right (+Y) or left side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Side {
    Right,
    Left,
}

impl Side {
    /// Sign of the side frame: u = sign·Y.
    pub fn sign(self) -> f64 {
        match self {
            Side::Right => 1.0,
            Side::Left => -1.0,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Side::Right => "right",
            Side::Left => "left",
        }
    }
}

/// Wheelset pose: lateral displacement, roll and axle height above the track's rail-top level.
#[derive(Debug, Clone, Copy)]
struct Pose {
    lateral: f64,
    sin: f64,
    cos: f64,
    height: f64,
}

impl Pose {
    fn new(lateral: f64, roll: f64, height: f64) -> Self {
        let (sin, cos) = roll.sin_cos();
        Self {
            lateral,
            sin,
            cos,
            height,
        }
    }
}

/// One side of the wheelset: its tread, where its nominal circle sits, and its rail.
struct SideGeometry<'a, T: Tread> {
    side: Side,
    tread: &'a T,
    offset: f64,
    /// y of the wheel's flange back in the tread's frame, m.
    flange_back: f64,
    radius: f64,
    track: &'a Track,
}

impl<T: Tread> SideGeometry<'_, T> {
    /// The searched part of the tread: from [`search_start`] to its end.
    fn searched(&self, options: &SearchOptions) -> (f64, f64) {
        let (a, b) = self.tread.range();
        (search_start(a, self.flange_back, options.back_margin), b)
    }

    /// The wheel point at local y in the side frame (u, Z), and the gap Z − Z_rail(u).
    #[inline]
    fn point(&self, pose: &Pose, y: f64) -> (f64, f64, f64) {
        self.point_at_height(pose, y, self.tread.z(y))
    }

    /// As [`Self::point`], with the tread's z at y given.
    #[inline]
    fn point_at_height(&self, pose: &Pose, y: f64, z: f64) -> (f64, f64, f64) {
        let s = self.side.sign();
        let (wy, wz) = (s * (self.offset + y), -(self.radius + z));
        let big_y = pose.lateral + wy * pose.cos - wz * pose.sin;
        let big_z = pose.height + wy * pose.sin + wz * pose.cos;
        let u = s * big_y;
        // No rail beyond the rail profile's ends: no contact there.
        let (lo, hi) = self.track.placed.range();
        let gap = if (lo..=hi).contains(&u) {
            big_z - self.track.placed.z(u)
        } else {
            f64::INFINITY
        };
        (u, big_z, gap)
    }

    /// Whether the wheel point at local y is surely beyond the rail's ends, told without the tread: z
    /// moves the point sideways by at most |z·sin φ| ≤ Z_REACH·|sin φ|.
    #[inline]
    fn beside_rail(&self, pose: &Pose, y: f64) -> bool {
        let s = self.side.sign();
        let (lo, hi) = self.track.placed.range();
        let u_flat = s * (pose.lateral + s * (self.offset + y) * pose.cos + self.radius * pose.sin);
        let reach = Z_REACH * pose.sin.abs();
        u_flat < lo - reach || u_flat > hi + reach
    }

    /// The gap alone (infinite beside the rail).
    #[inline]
    fn gap(&self, pose: &Pose, y: f64) -> f64 {
        if self.beside_rail(pose, y) {
            return f64::INFINITY;
        }
        self.point(pose, y).2
    }

    /// The coarse scan's grid over the wheel profile, with the tread's z there (the same in every pose).
    fn scan(&self, options: &SearchOptions) -> Result<Scan, ContactError> {
        let (a, b) = self.searched(options);
        let n = grid_points(
            "the contact search's scan",
            ((b - a) / options.scan_step).ceil(),
            options.scan_step,
            MAX_SCAN_POINTS,
        )?
        .max(2);
        let h = (b - a) / n as f64;
        let z = (0..=n).map(|i| self.tread.z(a + h * i as f64)).collect();
        Ok(Scan { start: a, step: h, z })
    }

    /// The contact candidates, the touching one first: the refined local minima of the gap, lowest
    /// first, unless `keep` holds a point whose gap is within its tolerance of the lowest: then that
    /// point touches (the search cannot tell it from the minimum).
    fn candidates(&self, pose: &Pose, scan: &Scan, keep: Option<Keep>) -> Vec<(f64, f64)> {
        let mut found = self.minima(pose, scan);
        if let (Some(keep), Some(&(_, lowest))) = (keep, found.first()) {
            let g = self.gap(pose, keep.wheel_y);
            if g - lowest <= keep.tolerance {
                found.insert(0, (keep.wheel_y, g));
            }
        }
        found
    }

    /// The candidates `prev` refined again in this pose within a scan step of where they were, lowest
    /// first, with the kept point as in [`Self::candidates`].
    fn refined(&self, pose: &Pose, options: &SearchOptions, prev: &[(f64, f64)], keep: Option<Keep>) -> Candidates {
        let (a, b) = self.searched(options);
        let h = options.scan_step;
        let mut found: Candidates = prev
            .iter()
            .filter(|p| keep.is_none_or(|k| p.0 != k.wheel_y))
            .map(|&(y, _)| refine(|y| self.gap(pose, y), (y - h).max(a), (y + h).min(b)))
            .collect();
        found.sort_by(|p, q| p.1.total_cmp(&q.1));
        if let (Some(keep), Some(&(_, lowest))) = (keep, found.first()) {
            let g = self.gap(pose, keep.wheel_y);
            if g - lowest <= keep.tolerance {
                found.insert(0, (keep.wheel_y, g));
            }
        }
        found
    }

    /// Local minima of the gap over the wheel profile, lowest first, refined.
    fn minima(&self, pose: &Pose, scan: &Scan) -> Vec<(f64, f64)> {
        let n = scan.z.len() - 1;
        let at = |i: usize| scan.start + scan.step * i as f64;
        let g: Vec<f64> = (0..=n)
            .map(|i| {
                if self.beside_rail(pose, at(i)) {
                    f64::INFINITY
                } else {
                    self.point_at_height(pose, at(i), scan.z[i]).2
                }
            })
            .collect();
        let mut lows: Vec<usize> = (0..=n)
            .filter(|&i| (i == 0 || g[i] <= g[i - 1]) && (i == n || g[i] < g[i + 1]))
            .collect();
        // Only the lowest few can touch or make a second contact point: refine those.
        lows.sort_by(|&i, &j| g[i].total_cmp(&g[j]));
        lows.truncate(REFINED_MINIMA);
        let mut found: Vec<(f64, f64)> = lows
            .into_iter()
            .map(|i| {
                let (lo, hi) = (at(i.saturating_sub(1)), at((i + 1).min(n)));
                refine(|y| self.gap(pose, y), lo, hi)
            })
            .collect();
        found.sort_by(|p, q| p.1.total_cmp(&q.1));
        found
    }

    /// The contact at local wheel y, in the solved pose.
    fn contact(&self, pose: &Pose, y: f64, gap: f64) -> Contact {
        let (z, dz, d2z) = self.tread.eval(y);
        let (u, big_z, _) = self.point(pose, y);
        let (rail_y, rail_z) = self.track.to_rail(u, big_z - gap);
        let (_, rail_slope, rail_d2) = self.track.rail.eval(rail_y);
        let (_, placed_slope, _) = self.track.placed.eval(u);
        let rolling_radius = self.radius + z;
        let wheel_norm = (1.0 + dz * dz).sqrt();
        Contact {
            wheel_y: y,
            rail_y,
            rail_z,
            side_u: u,
            side_z: big_z - gap,
            rolling_radius,
            contact_angle: placed_slope.atan(),
            wheel_lateral_curvature: -d2z / wheel_norm.powi(3),
            wheel_rolling_curvature: 1.0 / (rolling_radius * wheel_norm),
            rail_lateral_curvature: -rail_d2 / (1.0 + rail_slope * rail_slope).powf(1.5),
            gap_above_minimum: gap,
        }
    }
}

/// The coarse scan's points over one wheel's profile.
struct Scan {
    start: f64,
    step: f64,
    /// The tread's z at each point.
    z: Vec<f64>,
}

/// No wheel profile reaches further than this from its nominal circle, m (a flange is about 30 mm high).
const Z_REACH: f64 = 0.1;

/// Most points of a coarse scan: a profile's widest extent (2 m) at 0.02 mm, forty times the default
/// step's points on a real profile.
const MAX_SCAN_POINTS: usize = 100_000;

/// Where the search over a wheel's tread begins, m: `back_margin` past its flange back `flange_back`, or
/// the profile's first point `start` where that lies further out (a profile cut short of its back face).
pub(crate) fn search_start(start: f64, flange_back: f64, back_margin: f64) -> f64 {
    start.max(flange_back + back_margin)
}

/// Local minima of the coarse scan refined per side, lowest first.
const REFINED_MINIMA: usize = 3;

/// A contact point the search keeps while the gap elsewhere is not lower by more than `tolerance`:
/// the accuracy of a contact search, below which a change of the surface does not move the contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Keep {
    /// Local wheel y of the kept point, m.
    pub wheel_y: f64,
    /// Gap difference that moves the contact, m.
    pub tolerance: f64,
}

/// Minimum of the gap between two scan points, to 1e-10 m in y.
fn refine(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> (f64, f64) {
    crate::numerics::brent_minimum(f, lo, hi, 1e-10)
}

/// One contact point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Contact {
    /// Lateral position on the wheel profile (local), m.
    pub wheel_y: f64,
    /// Lateral position on the rail profile (local), m.
    pub rail_y: f64,
    /// Height on the rail profile (local), m.
    pub rail_z: f64,
    /// The point on the rail in the side frame (u outward from the track centre, Z up), m.
    pub side_u: f64,
    pub side_z: f64,
    /// Rolling radius r0 + z(wheel_y), m.
    pub rolling_radius: f64,
    /// Contact angle δ, rad.
    pub contact_angle: f64,
    /// Principal curvatures, 1/m (convex positive): the wheel across and along the tread, the rail
    /// across the head (along the rail it is 0).
    pub wheel_lateral_curvature: f64,
    pub wheel_rolling_curvature: f64,
    pub rail_lateral_curvature: f64,
    /// Gap left at this point when the wheel touches at its main point, m (0 for the main point).
    pub gap_above_minimum: f64,
}

/// The contact of both wheels at one lateral displacement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelsetContact {
    /// Lateral displacement y, m.
    pub lateral: f64,
    /// Roll φ, rad.
    pub roll: f64,
    /// Axle height above the track's rail-top level, m.
    pub axle_height: f64,
    pub right: Contact,
    pub left: Contact,
    /// Second contact points (two-point contact), if any.
    pub right_second: Option<Contact>,
    pub left_second: Option<Contact>,
}

impl WheelsetContact {
    /// Rolling-radius difference Δr = r_right − r_left, m.
    pub fn rolling_radius_difference(&self) -> f64 {
        self.right.rolling_radius - self.left.rolling_radius
    }
}

/// The wheel profile of `side` in its side frame (u, Z), m, in the pose the search found, every
/// `every`-th grid point (for drawing the wheel on its rail).
pub fn wheel_outline(
    wheelset: &Wheelset,
    track: &Track,
    side: Side,
    contact: &WheelsetContact,
    every: usize,
) -> Vec<(f64, f64)> {
    let (tread, offset, flange_back) = match side {
        Side::Right => (&wheelset.right, wheelset.right_offset, wheelset.right_flange_back),
        Side::Left => (&wheelset.left, wheelset.left_offset, wheelset.left_flange_back),
    };
    let geometry = SideGeometry {
        side,
        tread,
        offset,
        flange_back,
        radius: wheelset.options.radius,
        track,
    };
    let pose = Pose::new(contact.lateral, contact.roll, contact.axle_height);
    tread
        .points()
        .step_by(every.max(1))
        .map(|(y, _)| {
            let (u, z, _) = geometry.point(&pose, y);
            (u, z)
        })
        .collect()
}

/// The right wheel's point at local wheel y with the wheelset held in the pose `contact` found: the
/// contact it would make there (rail point, curvatures), with `gap_above_minimum` its vertical gap to the
/// rail in that pose (0 at the contact point, ≥ 0 elsewhere).
pub fn right_point_in_pose(wheelset: &Wheelset, track: &Track, contact: &WheelsetContact, y: f64) -> Contact {
    let geometry = SideGeometry {
        side: Side::Right,
        tread: &wheelset.right,
        offset: wheelset.right_offset,
        flange_back: wheelset.right_flange_back,
        radius: wheelset.options.radius,
        track,
    };
    let pose = Pose::new(contact.lateral, contact.roll, contact.axle_height);
    let gap = geometry.gap(&pose, y);
    geometry.contact(&pose, y, gap)
}

/// Contact candidates of one side, (local wheel y, gap), the touching one first.
type Candidates = Vec<(f64, f64)>;

/// Contact of `wheelset` on `track` at lateral displacement `lateral`.
pub fn solve(
    wheelset: &Wheelset,
    track: &Track,
    lateral: f64,
    options: &SearchOptions,
) -> Result<WheelsetContact, ContactError> {
    solve_with_right(&wheelset.right, wheelset, track, lateral, options, None)
}

/// As [`solve`], with the right wheel's tread given separately (a tread with a flat cut into it) and
/// optionally a point on it that keeps the contact while the search cannot tell it from the minimum.
pub fn solve_with_right<T: Tread>(
    right: &T,
    wheelset: &Wheelset,
    track: &Track,
    lateral: f64,
    options: &SearchOptions,
    keep_right: Option<Keep>,
) -> Result<WheelsetContact, ContactError> {
    check_range("lateral displacement", lateral, -0.05, 0.05, "−0.05 … 0.05 m")?;
    check_range("scan step", options.scan_step, 1e-6, 5e-3, "1e-6 … 5e-3 m")?;
    let radius = wheelset.options.radius;
    let sides = (
        SideGeometry {
            side: Side::Right,
            tread: right,
            offset: wheelset.right_offset,
            flange_back: wheelset.right_flange_back,
            radius,
            track,
        },
        SideGeometry {
            side: Side::Left,
            tread: &wheelset.left,
            offset: wheelset.left_offset,
            flange_back: wheelset.left_flange_back,
            radius,
            track,
        },
    );
    let lateral_mm = crate::units::m_to_mm(lateral);
    let scans = (sides.0.scan(options)?, sides.1.scan(options)?);
    let lowest = |pose: &Pose| -> Result<(Candidates, Candidates), ContactError> {
        let r = sides.0.candidates(pose, &scans.0, keep_right);
        let l = sides.1.minima(pose, &scans.1);
        let no = |side: Side| ContactError::NoContact {
            side: side.name(),
            lateral_mm,
        };
        if r.is_empty() || !r[0].1.is_finite() {
            return Err(no(Side::Right));
        }
        if l.is_empty() || !l[0].1.is_finite() {
            return Err(no(Side::Left));
        }
        Ok((r, l))
    };
    // f(φ) = min gap right − min gap left; raising the right wheel by φ·(offset) makes f grow by about
    // the track width per radian, which seeds the secant.
    let width = wheelset.right_offset + wheelset.left_offset;
    let f = |roll: f64| -> Result<(f64, (Candidates, Candidates)), ContactError> {
        let m = lowest(&Pose::new(lateral, roll, radius))?;
        Ok((m.0[0].1 - m.1[0].1, m))
    };
    // Between roll iterations the candidates move little: refine them where they were, and scan the
    // whole profile again only to confirm a converged roll (a contact may have jumped meanwhile).
    let near = |roll: f64, prev: &(Candidates, Candidates)| -> (f64, (Candidates, Candidates)) {
        let pose = Pose::new(lateral, roll, radius);
        let r = sides.0.refined(&pose, options, &prev.0, keep_right);
        let l = sides.1.refined(&pose, options, &prev.1, None);
        (r[0].1 - l[0].1, (r, l))
    };
    let (mut r0, (mut f0, mut m)) = (0.0, f(0.0)?);
    let mut r1 = -f0 / width;
    let mut converged = f0.abs() <= options.roll_tolerance;
    let mut iterations = 0;
    while !converged && iterations < 60 {
        iterations += 1;
        let (mut f1, mut m1) = near(r1, &m);
        if f1.abs() <= options.roll_tolerance {
            (f1, m1) = f(r1)?;
            if f1.abs() <= options.roll_tolerance {
                converged = true;
                r0 = r1;
                m = m1;
                break;
            }
        }
        m = m1;
        let slope = if f1 != f0 { (f1 - f0) / (r1 - r0) } else { width };
        // A jump of a contact point makes f discontinuous: fall back to the geometric slope then.
        let slope = if slope > 0.1 * width && slope < 10.0 * width {
            slope
        } else {
            width
        };
        (r0, f0) = (r1, f1);
        r1 -= f1 / slope;
    }
    if !converged {
        return Err(ContactError::RollNotConverged { lateral_mm });
    }
    let roll = r0;
    let gap = m.0[0].1;
    let pose = Pose::new(lateral, roll, radius - gap);
    let second = |minima: &[(f64, f64)], side: &dyn Fn(f64, f64) -> Contact| {
        minima
            .iter()
            .skip(1)
            .find(|&&(y, g)| (g - minima[0].1).abs() <= options.two_point_gap && (y - minima[0].0).abs() > 1e-3)
            .map(|&(y, g)| side(y, g - minima[0].1))
    };
    let right_at = |y: f64, g: f64| sides.0.contact(&pose, y, g);
    let left_at = |y: f64, g: f64| sides.1.contact(&pose, y, g);
    Ok(WheelsetContact {
        lateral,
        roll,
        axle_height: radius - gap,
        right: right_at(m.0[0].0, 0.0),
        left: left_at(m.1[0].0, 0.0),
        right_second: second(&m.0, &right_at),
        left_second: second(&m.1, &left_at),
    })
}
