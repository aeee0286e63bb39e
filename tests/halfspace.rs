//! The elastic half-space normal contact solver against closed forms: Love's coefficient, the direct
//! convolution sum, Hertz's crossed cylinders and sphere, and its own consistency (two patches, load
//! against approach control, warm against cold starts).

use std::f64::consts::PI;
use wheelflat::contact::halfspace::{Control, Grid, HalfSpaceError, SolveOptions, Solver, love_rectangle, steel};

/// E* of the default steel, G = 82 GPa, ν = 0.28: E = 2G(1 + ν), E* = E / (2(1 − ν²)).
fn modulus() -> f64 {
    let e = 2.0 * 82e9 * 1.28;
    e / (2.0 * (1.0 - 0.28 * 0.28))
}

/// The wheel (rolling radius 460 mm, straight across) on a rail crown of 300 mm (crossed cylinders).
fn crossed_cylinders(x: f64, y: f64) -> f64 {
    x * x / (2.0 * 0.46) + y * y / (2.0 * 0.30)
}

/// A grid of square elements `d` covering ±hx × ±hy about the origin, one element centred on it.
fn grid(hx: f64, hy: f64, d: f64) -> Grid {
    Grid::covering(0.0, 0.0, 2.0 * hx, 2.0 * hy, d, d).unwrap()
}

fn rel(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs()
}

#[test]
fn love_coefficient_matches_the_published_value_and_a_quadrature() {
    let (x, y, a, b) = (0.3, 0.1, 0.2, 0.15);
    let c = love_rectangle(x, y, a, b);
    // MODEL-NOTES, "Elastic half-space normal contact": 0.418808 (6 digits).
    assert!((c - 0.418808).abs() < 5e-7, "{c}");
    // Composite Simpson over the rectangle; the point lies outside it, so 1/r is smooth and 400
    // intervals a side give ~1e-10.
    let n = 400;
    let w = |k: usize| {
        if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        }
    };
    let (hx, hy) = (2.0 * a / n as f64, 2.0 * b / n as f64);
    let mut sum = 0.0;
    for i in 0..=n {
        for j in 0..=n {
            let (xp, yp) = (-a + i as f64 * hx, -b + j as f64 * hy);
            sum += w(i) * w(j) / ((x - xp).powi(2) + (y - yp).powi(2)).sqrt();
        }
    }
    let quadrature = sum * hx * hy / 9.0;
    assert!((c - quadrature).abs() < 1e-9, "{c} {quadrature}");
}

#[test]
fn fft_displacement_equals_the_direct_sum() {
    // Uneven sizes, unequal dx and dy, an irregular field with negative values.
    let g = Grid::new(-1e-3, 2e-3, 3e-4, 5e-4, 13, 8).unwrap();
    let mut solver = Solver::new(g, &steel()).unwrap();
    let p: Vec<f64> = (0..g.len()).map(|k| 1e8 * (((k * 7919) % 23) as f64 - 9.0)).collect();
    let u = solver.displacement(&p);
    let es = modulus();
    let mut scale = 0.0f64;
    let mut worst = 0.0f64;
    for j in 0..g.ny {
        for i in 0..g.nx {
            let mut direct = 0.0;
            for jj in 0..g.ny {
                for ii in 0..g.nx {
                    let (x, y) = ((i as f64 - ii as f64) * g.dx, (j as f64 - jj as f64) * g.dy);
                    direct += p[jj * g.nx + ii] * love_rectangle(x, y, 0.5 * g.dx, 0.5 * g.dy) / (PI * es);
                }
            }
            scale = scale.max(direct.abs());
            worst = worst.max((u[j * g.nx + i] - direct).abs());
        }
    }
    // Round-off of two 2-D FFTs of 26 × 16 values: far below 1e-12 of the largest displacement.
    assert!(worst < 1e-12 * scale, "{worst} of {scale}");
}

#[test]
fn one_element_is_its_own_influence_coefficient() {
    // A single 1 mm × 2 mm element: δ = p·C00 exactly, C00 = Love's value at the centre / (π E*).
    let g = Grid::new(0.0, 0.0, 1e-3, 2e-3, 1, 1).unwrap();
    let mut solver = Solver::new(g, &steel()).unwrap();
    let c00 = love_rectangle(0.0, 0.0, 0.5e-3, 1e-3) / (PI * modulus());
    let s = solver
        .solve(&[0.0], Control::Load(1000.0), None, &SolveOptions::default())
        .unwrap();
    let p = 1000.0 / 2e-6;
    assert!(
        rel(s.pressure[0], p) < 1e-12 && rel(s.approach, p * c00) < 1e-12,
        "{s:?}"
    );
    let s = solver
        .solve(&[1e-6], Control::Approach(3e-6), None, &SolveOptions::default())
        .unwrap();
    assert!(rel(s.pressure[0], 2e-6 / c00) < 1e-8, "{s:?}");
}

#[test]
fn hertz_crossed_cylinders_at_the_default_element_size() {
    // The Hertz figures (Johnson §4.2 with E* for G 82 GPa, ν 0.28): at 100 kN the approach
    // 0.10503 mm, semi-axes 7.193 mm (rolling) × 5.411 mm, peak 1226.8 MPa; at 0.100 mm, 92.90 kN.
    let d = 0.4e-3;
    let g = grid(9.6e-3, 7.2e-3, d);
    let mut solver = Solver::new(g, &steel()).unwrap();
    let gap = g.sample(crossed_cylinders);
    let options = SolveOptions::default();
    let s = solver.solve(&gap, Control::Load(100e3), None, &options).unwrap();
    println!(
        "crossed cylinders, 0.4 mm, {}×{} (FFT {:?}): approach {:.5} mm, peak {:.1} MPa, {:.3} × {:.3} mm, {} iterations",
        g.nx,
        g.ny,
        solver.fft_size(),
        s.approach * 1e3,
        s.max_pressure * 1e-6,
        s.patch_length * 1e3,
        s.patch_width * 1e3,
        s.iterations
    );
    assert!(rel(s.force, 100e3) < 1e-12, "{}", s.force);
    assert!(rel(s.approach, 0.10503e-3) < 0.01, "{}", s.approach);
    assert!(rel(s.max_pressure, 1226.8e6) < 0.01, "{}", s.max_pressure);
    // Whole elements: the discrete patch's last loaded element on each side lies within one element
    // of the ellipse's edge (inside it, or overlapping it), so the extent is within 2 elements.
    assert!((s.patch_length - 2.0 * 7.193e-3).abs() <= 2.0 * d, "{}", s.patch_length);
    assert!((s.patch_width - 2.0 * 5.411e-3).abs() <= 2.0 * d, "{}", s.patch_width);
    assert_eq!(s.patches, 1);
    assert!(
        s.centroid.0.abs() < 1e-9 && s.centroid.1.abs() < 1e-9,
        "{:?}",
        s.centroid
    );
    // The ellipse's area π·a·b, within a ring of one element's width around its perimeter.
    let ellipse = PI * 7.193e-3 * 5.411e-3;
    assert!((s.area - ellipse).abs() < 0.5 * d * 2.0 * PI * 6.3e-3, "{}", s.area);

    let s = solver.solve(&gap, Control::Approach(0.100e-3), None, &options).unwrap();
    assert!(rel(s.force, 92.90e3) < 0.01, "{}", s.force);
}

#[test]
fn hertz_sphere_on_a_plane() {
    // R 50 mm on a plane: P = (4/3)·E*·sqrt(R)·δ^1.5 gives 379.6 / 1073.8 / 3037.0 N (the issue's
    // figures). Elements of 0.025 mm: 20 across the smallest contact radius sqrt(Rδ) = 0.5 mm.
    let r = 0.05;
    let g = grid(1.3e-3, 1.3e-3, 0.025e-3);
    let mut solver = Solver::new(g, &steel()).unwrap();
    let gap = g.sample(|x, y| (x * x + y * y) / (2.0 * r));
    for (delta, force) in [(0.005e-3, 379.6), (0.010e-3, 1073.8), (0.020e-3, 3037.0)] {
        let closed = 4.0 / 3.0 * modulus() * r.sqrt() * f64::powf(delta, 1.5);
        assert!(rel(closed, force) < 2e-4, "{closed}");
        let s = solver
            .solve(&gap, Control::Approach(delta), None, &SolveOptions::default())
            .unwrap();
        println!(
            "sphere δ {:.3} mm: {:.1} N (Hertz {force} N), {} iterations",
            delta * 1e3,
            s.force,
            s.iterations
        );
        assert!(rel(s.force, force) < 0.01, "{delta}: {}", s.force);
    }
}

#[test]
fn converges_with_element_size() {
    // The crossed cylinders at 0.8 / 0.4 / 0.2 mm: the errors against Hertz fall as the elements shrink.
    let mut previous: Option<(f64, f64)> = None;
    for d in [0.8e-3, 0.4e-3, 0.2e-3] {
        let g = grid(9.6e-3, 7.2e-3, d);
        let mut solver = Solver::new(g, &steel()).unwrap();
        let gap = g.sample(crossed_cylinders);
        let options = SolveOptions::default();
        let at_load = solver.solve(&gap, Control::Load(100e3), None, &options).unwrap();
        let at_approach = solver.solve(&gap, Control::Approach(0.100e-3), None, &options).unwrap();
        let errors = (rel(at_load.approach, 0.10503e-3), rel(at_approach.force, 92.90e3));
        println!(
            "element {:.1} mm ({}×{}): approach at 100 kN {:.5} mm (error {:.3} %), peak {:.1} MPa, load at 0.1 mm {:.2} kN (error {:.3} %), {} + {} iterations",
            d * 1e3,
            g.nx,
            g.ny,
            at_load.approach * 1e3,
            100.0 * errors.0,
            at_load.max_pressure * 1e-6,
            at_approach.force * 1e-3,
            100.0 * errors.1,
            at_load.iterations,
            at_approach.iterations
        );
        if let Some(p) = previous {
            assert!(errors.0 < p.0 && errors.1 < p.1, "{errors:?} after {p:?}");
        }
        previous = Some(errors);
    }
}

/// A gap with two separate minima: the crossed cylinders with a haversine flat 20 mm long and
/// 0.3 mm deep, whose centre lifts the middle of the patch off the rail.
fn flat_gap(x: f64, y: f64) -> f64 {
    let (length, depth) = (0.02, 0.3e-3);
    let flat = if x.abs() < 0.5 * length {
        0.5 * depth * (1.0 + (2.0 * PI * x / length).cos())
    } else {
        0.0
    };
    crossed_cylinders(x, y) + flat
}

#[test]
fn a_flat_splits_the_patch_in_two() {
    let g = grid(16e-3, 7.2e-3, 0.4e-3);
    let mut solver = Solver::new(g, &steel()).unwrap();
    let gap = g.sample(flat_gap);
    let s = solver
        .solve(&gap, Control::Load(100e3), None, &SolveOptions::default())
        .unwrap();
    assert_eq!(s.patches, 2);
    // Load control scales the pressure to the load each step: only round-off remains.
    assert!(rel(s.force, 100e3) < 1e-12, "{}", s.force);
    // Symmetric gap: half the load on each side, the centre element unloaded.
    let left: f64 = (0..g.len())
        .filter(|k| g.x(k % g.nx) < 0.0)
        .map(|k| s.pressure[k])
        .sum();
    let right: f64 = (0..g.len())
        .filter(|k| g.x(k % g.nx) > 0.0)
        .map(|k| s.pressure[k])
        .sum();
    assert!(rel(left, right) < 1e-6, "{left} {right}");
    assert_eq!(s.pressure[g.ny / 2 * g.nx + g.nx / 2], 0.0);
}

/// The largest pressure difference, as a fraction of the first field's peak.
fn pressure_difference(a: &[f64], b: &[f64]) -> f64 {
    let peak = a.iter().copied().fold(0.0, f64::max);
    a.iter().zip(b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / peak
}

#[test]
fn default_tolerance_is_as_accurate_as_documented() {
    // SolveOptions' default against a solve to 1e-11: force or approach within 1e-6 (to 2e-6 here),
    // pressures within 1e-4 of the peak (to 2e-4).
    let g = grid(16e-3, 7.2e-3, 0.4e-3);
    let mut solver = Solver::new(g, &steel()).unwrap();
    let tight = SolveOptions {
        tolerance: 1e-11,
        max_iterations: 5000,
    };
    let options = SolveOptions::default();
    for gap in [g.sample(crossed_cylinders), g.sample(flat_gap)] {
        let exact = solver.solve(&gap, Control::Load(80e3), None, &tight).unwrap();
        let by_load = solver.solve(&gap, Control::Load(80e3), None, &options).unwrap();
        let control = Control::Approach(exact.approach);
        let exact_by_approach = solver.solve(&gap, control, None, &tight).unwrap();
        let by_approach = solver.solve(&gap, control, None, &options).unwrap();
        println!(
            "default tolerance: approach {:.1e}, pressure {:.1e} ({} iterations) | force {:.1e}, pressure {:.1e} ({} iterations)",
            rel(by_load.approach, exact.approach),
            pressure_difference(&exact.pressure, &by_load.pressure),
            by_load.iterations,
            rel(by_approach.force, exact_by_approach.force),
            pressure_difference(&exact_by_approach.pressure, &by_approach.pressure),
            by_approach.iterations
        );
        assert!(rel(by_load.approach, exact.approach) < 2e-6);
        assert!(pressure_difference(&exact.pressure, &by_load.pressure) < 2e-4);
        assert!(rel(by_approach.force, exact_by_approach.force) < 2e-6);
        assert!(pressure_difference(&exact_by_approach.pressure, &by_approach.pressure) < 2e-4);
    }
}

#[test]
fn load_and_approach_control_agree() {
    let g = grid(16e-3, 7.2e-3, 0.4e-3);
    let mut solver = Solver::new(g, &steel()).unwrap();
    let options = SolveOptions::default();
    for gap in [g.sample(crossed_cylinders), g.sample(flat_gap)] {
        let by_load = solver.solve(&gap, Control::Load(80e3), None, &options).unwrap();
        let by_approach = solver
            .solve(&gap, Control::Approach(by_load.approach), None, &options)
            .unwrap();
        // Each is within 2e-4 of the converged pressures and 2e-6 of its force or approach (the test
        // above); the force's sensitivity to δ is 1.5 F/δ, so the force within 1.5·2e-6 + 2e-6.
        assert!(pressure_difference(&by_load.pressure, &by_approach.pressure) < 4e-4);
        assert!(rel(by_approach.force, 80e3) < 5e-6, "{}", by_approach.force);
        assert_eq!(by_load.patches, by_approach.patches);
    }
}

#[test]
fn warm_start_gives_the_cold_answer_in_fewer_iterations() {
    // Over the flat: the gap moved by a quarter element along x (a time step of the dynamics at
    // speed moves the wheel by about that much).
    let g = grid(16e-3, 7.2e-3, 0.4e-3);
    let mut solver = Solver::new(g, &steel()).unwrap();
    let options = SolveOptions::default();
    for control in [Control::Load(100e3), Control::Approach(0.1e-3)] {
        let here = g.sample(|x, y| flat_gap(x - 4e-3, y));
        let next = g.sample(|x, y| flat_gap(x - 4e-3 - 0.25 * g.dx, y));
        let previous = solver.solve(&here, control, None, &options).unwrap();
        let cold = solver.solve(&next, control, None, &options).unwrap();
        let warm = solver
            .solve(&next, control, Some(&previous.pressure), &options)
            .unwrap();
        println!(
            "{control:?}: cold {} iterations, warm {}",
            cold.iterations, warm.iterations
        );
        // Both within 2e-4 of the converged pressures (the default tolerance's accuracy).
        assert!(pressure_difference(&cold.pressure, &warm.pressure) < 4e-4);
        // Under load control the warm start saves a quarter of the steps (24 → 18 measured); under
        // approach control the cold start (the rigid overlap, scaled) is already as close (12, 12).
        match control {
            Control::Load(_) => assert!(
                warm.iterations < cold.iterations,
                "{} {}",
                warm.iterations,
                cold.iterations
            ),
            Control::Approach(_) => assert!(
                warm.iterations <= cold.iterations,
                "{} {}",
                warm.iterations,
                cold.iterations
            ),
        }
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    let g = grid(2e-3, 2e-3, 0.4e-3);
    let mut solver = Solver::new(g, &steel()).unwrap();
    let options = SolveOptions::default();
    let mut gap = g.sample(crossed_cylinders);
    for w in [0.0, -5.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            solver.solve(&gap, Control::Load(w), None, &options),
            Err(HalfSpaceError::BadLoad { .. })
        ));
    }
    assert!(matches!(
        solver.solve(&gap[1..], Control::Load(1e3), None, &options),
        Err(HalfSpaceError::Length { found, .. }) if found == g.len() - 1
    ));
    // An approach short of the smallest gap touches nothing: the zero solution.
    let s = solver.solve(&gap, Control::Approach(-1e-6), None, &options).unwrap();
    assert_eq!((s.force, s.patches, s.area, s.iterations), (0.0, 0, 0.0, 0));
    // Non-convergence says how far it got.
    let few = SolveOptions {
        max_iterations: 2,
        ..options.clone()
    };
    match solver.solve(&gap, Control::Load(1e4), None, &few) {
        Err(HalfSpaceError::NotConverged {
            iterations, residual, ..
        }) => assert!(iterations == 2 && residual > 1e-8, "{iterations} {residual}"),
        other => panic!("{other:?}"),
    }
    gap[7] = f64::NAN;
    let e = solver.solve(&gap, Control::Load(1e3), None, &options).unwrap_err();
    assert!(matches!(e, HalfSpaceError::BadGap { index: 7, .. }), "{e}");
    let never = vec![f64::INFINITY; g.len()];
    assert_eq!(
        solver.solve(&never, Control::Load(1e3), None, &options).unwrap_err(),
        HalfSpaceError::NothingToTouch
    );
    assert!(matches!(
        Grid::new(0.0, 0.0, 1e-4, 1e-4, 1 << 11, 1 << 10),
        Err(HalfSpaceError::GridSize { .. })
    ));
}

#[test]
fn a_part_solver_takes_the_coefficients_of_its_grid_and_solves_anywhere() {
    // A 20 × 14 part of a 40 × 30 grid, moved to the sphere's centre, against a solver made for the part
    // itself (coefficients evaluated from Love's formula).
    let element = 0.05e-3;
    let whole = Solver::new(Grid::new(-1e-3, -0.75e-3, element, element, 40, 30).unwrap(), &steel()).unwrap();
    let (x0, y0) = (-0.5e-3 + 0.5 * element, -0.35e-3 + 0.5 * element);
    let part_grid = Grid::new(x0, y0, element, element, 20, 14).unwrap();
    let mut part = whole
        .for_part(Grid {
            x0: 7.0,
            y0: -3.0,
            ..part_grid
        })
        .unwrap();
    part.move_to(x0, y0);
    let mut own = Solver::new(part_grid, &steel()).unwrap();
    let radius = 0.05;
    let gap: Vec<f64> = (0..part_grid.len())
        .map(|k| {
            let (x, y) = (part_grid.x(k % 20), part_grid.y(k / 20));
            (x * x + y * y) / (2.0 * radius)
        })
        .collect();
    let a = part
        .solve(&gap, Control::Approach(0.004e-3), None, &SolveOptions::default())
        .unwrap();
    let b = own
        .solve(&gap, Control::Approach(0.004e-3), None, &SolveOptions::default())
        .unwrap();
    // The same coefficients and the same iterations: equal to round-off.
    assert!((a.force / b.force - 1.0).abs() < 1e-12, "{} {}", a.force, b.force);
    assert!((a.centroid.0 - b.centroid.0).abs() < 1e-12 && (a.centroid.1 - b.centroid.1).abs() < 1e-12);
    // A part larger than its grid, or of other elements, is refused.
    assert!(
        whole
            .for_part(Grid::new(0.0, 0.0, element, element, 41, 30).unwrap())
            .is_err()
    );
    assert!(
        whole
            .for_part(Grid::new(0.0, 0.0, element, 2.0 * element, 20, 14).unwrap())
            .is_err()
    );
}
