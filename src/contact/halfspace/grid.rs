//! The regular grid of rectangular elements the half-space problem is discretised on.

use super::HalfSpaceError;

/// The largest number of elements a grid may have: the padded FFT holds four times as many complex
/// values (64 MiB at this cap), and a potential contact area of a wheel on a rail needs far fewer.
pub const MAX_ELEMENTS: usize = 1 << 20;

/// Regular grid of rectangular elements. x: rolling direction, y: lateral (wheel-local y of the
/// contact module's conventions), metres. Element (i, j), i along x (0..nx), j along y (0..ny), is
/// stored at index j * nx + i; its centre is (x0 + i·dx, y0 + j·dy); it spans ±dx/2, ±dy/2 about it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub x0: f64,
    pub y0: f64,
    pub dx: f64,
    pub dy: f64,
    pub nx: usize,
    pub ny: usize,
}

impl Grid {
    /// Checks the origin (finite), the element sizes (finite, > 0) and the size (1 ≤ nx·ny ≤
    /// [`MAX_ELEMENTS`]).
    pub fn new(x0: f64, y0: f64, dx: f64, dy: f64, nx: usize, ny: usize) -> Result<Grid, HalfSpaceError> {
        for (parameter, value) in [("grid x0", x0), ("grid y0", y0)] {
            if !value.is_finite() {
                return Err(HalfSpaceError::OutOfRange {
                    parameter,
                    value,
                    allowed: "a finite length, m",
                });
            }
        }
        for (parameter, value) in [("element length dx", dx), ("element width dy", dy)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(HalfSpaceError::OutOfRange {
                    parameter,
                    value,
                    allowed: "a finite length > 0, m",
                });
            }
        }
        let elements = nx.checked_mul(ny).unwrap_or(usize::MAX);
        if nx == 0 || ny == 0 || elements > MAX_ELEMENTS {
            return Err(HalfSpaceError::GridSize {
                nx,
                ny,
                max: MAX_ELEMENTS,
            });
        }
        Ok(Grid { x0, y0, dx, dy, nx, ny })
    }

    /// A grid of elements dx × dy centred on (xc, yc) that covers at least the lengths `lx` × `ly`
    /// (odd counts, so one element is centred on (xc, yc)).
    pub fn covering(xc: f64, yc: f64, lx: f64, ly: f64, dx: f64, dy: f64) -> Result<Grid, HalfSpaceError> {
        let count = |l: f64, d: f64| {
            let half = (0.5 * l / d).ceil();
            if half.is_finite() && half >= 0.0 && half < (MAX_ELEMENTS / 2) as f64 {
                2 * half as usize + 1
            } else {
                usize::MAX
            }
        };
        if !(dx.is_finite() && dx > 0.0 && dy.is_finite() && dy > 0.0) {
            return Self::new(xc, yc, dx, dy, 1, 1);
        }
        let (nx, ny) = (count(lx, dx), count(ly, dy));
        if nx == usize::MAX || ny == usize::MAX {
            return Err(HalfSpaceError::GridSize {
                nx,
                ny,
                max: MAX_ELEMENTS,
            });
        }
        Self::new(xc - (nx / 2) as f64 * dx, yc - (ny / 2) as f64 * dy, dx, dy, nx, ny)
    }

    /// Number of elements, nx·ny.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Always false: a grid has at least one element.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Centre x of column i, m.
    pub fn x(&self, i: usize) -> f64 {
        self.x0 + i as f64 * self.dx
    }

    /// Centre y of row j, m.
    pub fn y(&self, j: usize) -> f64 {
        self.y0 + j as f64 * self.dy
    }

    /// dx·dy, m².
    pub fn element_area(&self) -> f64 {
        self.dx * self.dy
    }

    /// The gap of every element from a function h(x, y) of its centre, grid order.
    pub fn sample(&self, mut h: impl FnMut(f64, f64) -> f64) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.len());
        for j in 0..self.ny {
            for i in 0..self.nx {
                out.push(h(self.x(i), self.y(j)));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_sizes_and_names_them() {
        assert!(matches!(
            Grid::new(0.0, 0.0, 1e-3, 1e-3, 1025, 1025),
            Err(HalfSpaceError::GridSize { nx: 1025, ny: 1025, .. })
        ));
        assert!(Grid::new(0.0, 0.0, 1e-3, 1e-3, 0, 5).is_err());
        assert!(Grid::new(0.0, 0.0, -1e-3, 1e-3, 5, 5).is_err());
        assert!(Grid::new(f64::NAN, 0.0, 1e-3, 1e-3, 5, 5).is_err());
        let message = Grid::new(0.0, 0.0, 1e-3, 1e-3, 2000, 1000).unwrap_err().to_string();
        assert!(
            message.contains("2000") && message.contains("1000") && message.contains("1048576"),
            "{message}"
        );
    }

    #[test]
    fn covering_centres_an_element_on_the_point() {
        let g = Grid::covering(0.01, -0.002, 0.02, 0.016, 4e-4, 4e-4).unwrap();
        assert_eq!((g.nx, g.ny), (51, 41));
        assert!((g.x(25) - 0.01).abs() < 1e-15 && (g.y(20) + 0.002).abs() < 1e-15);
        assert_eq!(g.len(), 51 * 41);
    }
}
