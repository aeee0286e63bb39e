//! What a pressure field's loaded elements look like: extents, area, the number of separate patches
//! (4-connected groups), the force-weighted centroid.

use super::Grid;

/// The measures of the loaded elements (p > 0) of one pressure field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Measures {
    pub force: f64,
    pub max_pressure: f64,
    pub length: f64,
    pub width: f64,
    pub area: f64,
    pub patches: usize,
    pub centroid: Option<(f64, f64)>,
}

/// `stack` is scratch (emptied and reused), `seen` has the grid's length.
pub(crate) fn measure(grid: &Grid, pressure: &[f64], seen: &mut [bool], stack: &mut Vec<usize>) -> Measures {
    let (nx, ny) = (grid.nx, grid.ny);
    let a = grid.element_area();
    let (mut force, mut max_pressure, mut count) = (0.0, 0.0f64, 0usize);
    let (mut fx, mut fy) = (0.0, 0.0);
    let (mut i_lo, mut i_hi, mut j_lo, mut j_hi) = (usize::MAX, 0, usize::MAX, 0);
    for j in 0..ny {
        for i in 0..nx {
            let p = pressure[j * nx + i];
            if p > 0.0 {
                force += p * a;
                fx += p * a * grid.x(i);
                fy += p * a * grid.y(j);
                max_pressure = max_pressure.max(p);
                count += 1;
                i_lo = i_lo.min(i);
                i_hi = i_hi.max(i);
                j_lo = j_lo.min(j);
                j_hi = j_hi.max(j);
            }
        }
    }
    seen.fill(false);
    let mut patches = 0;
    for start in 0..nx * ny {
        if seen[start] || pressure[start] <= 0.0 {
            continue;
        }
        patches += 1;
        seen[start] = true;
        stack.clear();
        stack.push(start);
        while let Some(n) = stack.pop() {
            let (i, j) = (n % nx, n / nx);
            let neighbours = [
                (i > 0).then(|| n - 1),
                (i + 1 < nx).then(|| n + 1),
                (j > 0).then(|| n - nx),
                (j + 1 < ny).then(|| n + nx),
            ];
            for m in neighbours.into_iter().flatten() {
                if !seen[m] && pressure[m] > 0.0 {
                    seen[m] = true;
                    stack.push(m);
                }
            }
        }
    }
    let extent = |lo: usize, hi: usize, d: f64| if count > 0 { (hi - lo + 1) as f64 * d } else { 0.0 };
    Measures {
        force,
        max_pressure,
        length: extent(i_lo, i_hi, grid.dx),
        width: extent(j_lo, j_hi, grid.dy),
        area: count as f64 * a,
        patches,
        centroid: (force > 0.0).then(|| (fx / force, fy / force)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_four_connected_groups_and_measures_them() {
        let grid = Grid::new(0.0, 0.0, 1.0, 2.0, 5, 3).unwrap();
        // Rows j = 0..3 (x across): two groups touching only diagonally count twice.
        #[rustfmt::skip]
        let p = [
            1.0, 1.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 2.0, 0.0, 0.0,
            0.0, 0.0, 2.0, 0.0, 4.0,
        ];
        let mut seen = vec![false; 15];
        let m = measure(&grid, &p, &mut seen, &mut Vec::new());
        assert_eq!(m.patches, 3);
        assert_eq!(m.area, 5.0 * 2.0);
        assert_eq!(m.length, 5.0);
        assert_eq!(m.width, 6.0);
        assert_eq!(m.max_pressure, 4.0);
        assert!((m.force - 20.0).abs() < 1e-12);
        // Σ p·A·x / Σ p·A with A = 2: x (0·1 + 1·1 + 2·2 + 2·2 + 4·4) / 10, y (0 + 0 + 2·2 + 4·2 + 4·4) / 10.
        let (cx, cy) = m.centroid.unwrap();
        assert!((cx - 2.5).abs() < 1e-12 && (cy - 2.8).abs() < 1e-12, "{cx} {cy}");
    }
}
