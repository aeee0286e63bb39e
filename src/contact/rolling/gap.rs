//! The undeformed gap between the flat wheel and its rail around the nominal contact point, and the
//! potential contact area chosen from it.
//!
//! At rolling position X (the distance the nominal contact point has rolled from the flat's centre) the
//! gap at x along the rail from the nominal contact point and at local wheel y is
//!   h(x, y) = g0(y) + [r(y) − sqrt(r(y)² − x²)] + e(X + x, y),
//! g0 the profiles' gap across the tread with the wheelset held in the pose of its unflatted contact
//! ([`Clearance`]), r(y) the wheel's local rolling radius, e ≥ 0 the flat's radius deviation. h is 0
//! where the undeformed unflatted wheel just touches, so an approach δ measured from h = 0 is the drop
//! of the wheel centre.

use super::super::hertz::{Elastic, coefficient_from_relative};
use super::super::lateral::Clearance;
use super::super::placement::{Track, Wheelset};
use super::super::search::SearchOptions;
use super::super::{ContactError, check_range};
use super::FlatDeviation;

/// The right wheel's tread across its width in the pose of its unflatted contact, one row per element
/// across: row k at local wheel y = `y0` + k·`step`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sections {
    pub y0: f64,
    pub step: f64,
    /// g0 of each row, m (0 at the contact row).
    pub gap: Vec<f64>,
    /// Local rolling radius r(y) of each row, m.
    pub radius: Vec<f64>,
    /// Row of the nominal contact point.
    pub contact: usize,
    /// Hertz coefficient at the nominal contact point, m/N^(2/3) (None where it is not Hertzian).
    pub hertz: Option<f64>,
}

impl Sections {
    /// The rows `step` apart whose gap stays below `gap_limit`, for the wheelset at lateral displacement
    /// `lateral`.
    pub fn new(
        wheelset: &Wheelset,
        track: &Track,
        lateral: f64,
        step: f64,
        gap_limit: f64,
        elastic: &Elastic,
    ) -> Result<Self, ContactError> {
        let c = Clearance::new(
            wheelset,
            track,
            lateral,
            step,
            gap_limit,
            &SearchOptions::default(),
            Some(elastic),
        )?;
        let radius = (0..c.len())
            .map(|i| wheelset.options.radius + wheelset.right.z(c.y(i)))
            .collect();
        Ok(Self {
            y0: c.y(0),
            step,
            gap: c.gap.clone(),
            radius,
            contact: c.contact,
            hertz: c.hertz[c.contact],
        })
    }

    pub fn y(&self, row: usize) -> f64 {
        self.y0 + self.step * row as f64
    }

    pub fn len(&self) -> usize {
        self.gap.len()
    }

    pub fn is_empty(&self) -> bool {
        self.gap.is_empty()
    }

    /// The wheel's drop below its lowest point at x along the rail on row `row`, m: r − sqrt(r² − x²),
    /// written without the cancellation.
    #[inline]
    pub fn circle(&self, row: usize, x: f64) -> f64 {
        let r = self.radius[row];
        x * x / (r + (r * r - x * x).max(0.0).sqrt())
    }

    /// The elastic approach that bounds the contact under `load`, m: the Hertz approach at the nominal
    /// contact point, or where that is not Hertzian (a conformal tread), the approach of a sphere of the
    /// rolling radius on a plane, which is larger than that of any laterally flatter contact.
    pub fn approach_bound(&self, load: f64, elastic: &Elastic) -> Result<f64, ContactError> {
        let g = match self.hertz {
            Some(g) => g,
            None => {
                let a = 0.5 / self.radius[self.contact];
                coefficient_from_relative(a, a, elastic.contact_modulus())?
            }
        };
        Ok(g * load.powf(2.0 / 3.0))
    }
}

/// The potential contact area: `nx` elements along x centred at `x0` + i·`dx` (x from the nominal contact
/// point), over the rows `row0..row0 + ny` of the [`Sections`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    pub x0: f64,
    pub dx: f64,
    pub nx: usize,
    pub row0: usize,
    pub ny: usize,
}

/// Elements kept around the region that can close, each side: the pressure falls to zero inside the
/// region, and a flat's gap is sampled only at the elements' centres when the area is chosen.
pub const MARGIN: usize = 2;

/// The rule for the potential contact area. At each rolling position the gap can close where
/// h − min h ≤ `bound` (the rigid overlap at the largest approach the load can give: a Hertz patch is
/// 1/√2 of the region h < δ across, so the region holds the patch with room). The area is the bounding
/// box of that region over the rolling positions, sampled on the element lattice every element between
/// the first and last position (so every position in between is covered), plus [`MARGIN`] elements.
pub fn choose_window(sections: &Sections, flat: &FlatDeviation, positions: &[f64], bound: f64) -> Window {
    let d = sections.step;
    let depth = flat.depth();
    let r_max = sections.radius.iter().copied().fold(0.0, f64::max);
    // No point with g0 + circle above bound + depth can be within bound of the lowest (which is at most
    // the depth, at the nominal contact point): x beyond this reach never closes.
    let reach = (2.0 * r_max * (bound + depth)).sqrt();
    let m = (reach / d).ceil() as i64 + 1;
    let width = (2 * m + 1) as usize;
    let rows = sections.len();
    // Positions further from the flat than its half-length plus the reach are all alike (unflatted).
    let far = ((flat.half_length + reach) / d).ceil() as i64 + 1;
    let lo = positions.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = positions.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (k_lo, k_hi) = if lo.is_finite() && hi.is_finite() {
        (
            ((lo / d).floor() as i64).clamp(-far, far),
            ((hi / d).ceil() as i64).clamp(-far, far),
        )
    } else {
        (far, far)
    };
    // e on the lattice s = k·d, row by row, for every scanned position and x.
    let (s_lo, s_hi) = (k_lo - m, k_hi + m);
    let ns = (s_hi - s_lo + 1) as usize;
    let mut e = vec![0.0; rows * ns];
    for row in 0..rows {
        let y = sections.y(row);
        for (k, v) in e[row * ns..(row + 1) * ns].iter_mut().enumerate() {
            *v = flat.at((s_lo + k as i64) as f64 * d, y);
        }
    }
    let base: Vec<f64> = (0..rows)
        .flat_map(|row| (0..width).map(move |i| (row, (i as i64 - m) as f64 * d)))
        .map(|(row, x)| sections.gap[row] + sections.circle(row, x))
        .collect();
    let (mut i_lo, mut i_hi, mut j_lo, mut j_hi) = (usize::MAX, 0, usize::MAX, 0);
    let mut h = vec![0.0; rows * width];
    for k in k_lo..=k_hi {
        let mut lowest = f64::INFINITY;
        for row in 0..rows {
            let start = row * ns + (k - m - s_lo) as usize;
            let er = &e[start..start + width];
            for ((hv, b), ev) in h[row * width..(row + 1) * width]
                .iter_mut()
                .zip(&base[row * width..])
                .zip(er)
            {
                *hv = b + ev;
                lowest = lowest.min(*hv);
            }
        }
        for row in 0..rows {
            for i in 0..width {
                if h[row * width + i] - lowest <= bound {
                    (i_lo, i_hi, j_lo, j_hi) = (i_lo.min(i), i_hi.max(i), j_lo.min(row), j_hi.max(row));
                }
            }
        }
    }
    let i_lo = i_lo.saturating_sub(MARGIN);
    let i_hi = (i_hi + MARGIN).min(width - 1);
    let j_lo = j_lo.saturating_sub(MARGIN);
    let j_hi = (j_hi + MARGIN).min(rows - 1);
    Window {
        x0: (i_lo as i64 - m) as f64 * d,
        dx: d,
        nx: i_hi - i_lo + 1,
        row0: j_lo,
        ny: j_hi - j_lo + 1,
    }
}

/// The gap h at rolling position `x_roll` on every element of `window` (element (i, j) at index
/// j·nx + i), m; returns the lowest.
pub fn fill_gap(sections: &Sections, flat: &FlatDeviation, window: &Window, x_roll: f64, out: &mut [f64]) -> f64 {
    debug_assert_eq!(out.len(), window.nx * window.ny);
    let mut lowest = f64::INFINITY;
    for (j, row) in out.chunks_exact_mut(window.nx).enumerate() {
        let r = window.row0 + j;
        let (g0, y) = (sections.gap[r], sections.y(r));
        for (i, h) in row.iter_mut().enumerate() {
            let x = window.x0 + window.dx * i as f64;
            *h = g0 + sections.circle(r, x) + flat.at(x_roll + x, y);
            lowest = lowest.min(*h);
        }
    }
    lowest
}

/// Checks an element size, m.
pub fn check_element(element: f64) -> Result<f64, ContactError> {
    check_range("element size", element, 0.05e-3, 2e-3, "0.05 … 2 mm")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Profile, Standard, TrackOptions, WheelsetOptions};

    fn s1002_60e1() -> (Wheelset, Track) {
        let ws = Wheelset::new(
            Profile::standard(Standard::S1002),
            WheelsetOptions {
                back_to_back: 1.360,
                radius: 0.46,
            },
        )
        .unwrap();
        let track = Track::new(Profile::standard(Standard::Uic60E1), TrackOptions::default()).unwrap();
        (ws, track)
    }

    /// G = 82 GPa, ν = 0.28.
    fn steel() -> Elastic {
        Elastic {
            young: 2.0 * 82e9 * 1.28,
            poisson: 0.28,
        }
    }

    #[test]
    fn the_gap_adds_the_profiles_the_wheels_circle_and_the_flat() {
        let (ws, track) = s1002_60e1();
        let sections = Sections::new(&ws, &track, 0.0, 0.4e-3, 0.3e-3, &steel()).unwrap();
        assert_eq!(sections.gap[sections.contact], 0.0);
        // A bump of the radius deviation, 0.1 mm deep and 40 mm long, uniform across.
        let bump = |s: f64| 1e-4 * (1.0 - (s / 0.02).powi(2));
        let flat = FlatDeviation::new(move |s, _| bump(s), 0.02, f64::INFINITY);
        let window = Window {
            x0: -10e-3,
            dx: 0.4e-3,
            nx: 51,
            row0: sections.contact - 10,
            ny: 21,
        };
        let mut h = vec![0.0; window.nx * window.ny];
        let x_roll = 15e-3;
        let lowest = fill_gap(&sections, &flat, &window, x_roll, &mut h);
        assert_eq!(lowest, h.iter().copied().fold(f64::INFINITY, f64::min));
        for (j, i) in [(10, 25), (10, 0), (0, 50), (20, 7)] {
            let row = window.row0 + j;
            let x = window.x0 + window.dx * i as f64;
            let r = ws.options.radius + ws.right.z(sections.y(row));
            // The circle's series to x⁴: the next term, x⁶/(16r⁵), is at most 3e-12 m here (x ≤ 10 mm).
            let circle = x * x / (2.0 * r) + x.powi(4) / (8.0 * r.powi(3));
            let e = if (x_roll + x).abs() < 0.02 {
                bump(x_roll + x)
            } else {
                0.0
            };
            let expected = sections.gap[row] + circle + e;
            assert!(
                (h[j * window.nx + i] - expected).abs() < 1e-11,
                "({i}, {j}): {} vs {expected}",
                h[j * window.nx + i]
            );
        }
        // Away from the flat the lowest gap is 0, at the nominal contact point.
        assert_eq!(fill_gap(&sections, &flat, &window, 0.2, &mut h), 0.0);
        assert_eq!(h[10 * window.nx + 25], 0.0);
    }

    #[test]
    fn the_window_holds_every_element_that_can_close() {
        let (ws, track) = s1002_60e1();
        let elastic = steel();
        let probe = Sections::new(&ws, &track, 0.0, 0.4e-3, 20e-6, &elastic).unwrap();
        let bound = 1.25 * probe.approach_bound(100e3, &elastic).unwrap();
        // The Hertz approach at 100 kN is of the order of CONTACT's 0.0752 mm.
        assert!((0.05e-3..0.1e-3).contains(&(bound / 1.25)), "{bound}");
        let chord = crate::geometry::baselines::Baseline::NewFlatChord {
            depth: 0.6e-3,
            wheel_radius: 0.46,
        };
        for (flat, positions) in [
            (FlatDeviation::none(), vec![0.0]),
            (
                FlatDeviation::from_baseline(chord).unwrap(),
                vec![-0.03, -0.01, 0.0, 0.012, 0.03],
            ),
        ] {
            let sections = Sections::new(&ws, &track, 0.0, 0.4e-3, bound + flat.depth(), &elastic).unwrap();
            let w = choose_window(&sections, &flat, &positions, bound);
            // A wide window over every row, checked element by element at each position.
            let wide = Window {
                x0: -40e-3,
                dx: 0.4e-3,
                nx: 201,
                row0: 0,
                ny: sections.len(),
            };
            let mut h = vec![0.0; wide.nx * wide.ny];
            for &x in &positions {
                let lowest = fill_gap(&sections, &flat, &wide, x, &mut h);
                for j in 0..wide.ny {
                    for i in 0..wide.nx {
                        if h[j * wide.nx + i] - lowest <= bound {
                            let xe = wide.x0 + wide.dx * i as f64;
                            assert!(
                                xe > w.x0 - 1e-9 && xe < w.x0 + w.dx * (w.nx - 1) as f64 + 1e-9,
                                "x {xe} at {x}"
                            );
                            assert!((w.row0..w.row0 + w.ny).contains(&j), "row {j} at {x}");
                        }
                    }
                }
            }
            println!(
                "{} positions: {} × {} = {} elements",
                positions.len(),
                w.nx,
                w.ny,
                w.nx * w.ny
            );
        }
    }

    #[test]
    fn the_unflatted_window_is_about_three_thousand_elements() {
        let (ws, track) = s1002_60e1();
        let elastic = steel();
        let probe = Sections::new(&ws, &track, 0.0, 0.4e-3, 20e-6, &elastic).unwrap();
        let bound = 1.25 * probe.approach_bound(100e3, &elastic).unwrap();
        let sections = Sections::new(&ws, &track, 0.0, 0.4e-3, bound, &elastic).unwrap();
        let w = choose_window(&sections, &FlatDeviation::none(), &[0.0], bound);
        // CONTACT's patch at 100 kN is 27 × 53 elements; the region h ≤ δ is √2 larger each way.
        assert!((2000..=4500).contains(&(w.nx * w.ny)), "{w:?}");
        assert!(w.nx >= 27 + 2 * MARGIN && w.ny >= 53 + 2 * MARGIN, "{w:?}");
    }
}
