//! The flat wheel rolled over its rail on the elastic half-space: the unflatted S1002/60E1 contact against
//! the CONTACT code's figures, the quasi-static wheel-centre drop against the rigid trajectory, the
//! far field, and the split patch at a haversine's centre. Run with --nocapture for the figures.

use wheelflat::contact::halfspace::{Control, SolveOptions, Solver, steel};
use wheelflat::contact::rolling::{FlatDeviation, RollPoint, RollingContact, RollingOptions, roll};
use wheelflat::contact::{Profile, SearchOptions, Standard, Track, TrackOptions, Wheelset, WheelsetOptions, solve};
use wheelflat::geometry::baselines::Baseline;

/// The configuration of the CONTACT figures in issue 17: S1002 on a 60E1 rail inclined 1:40, back-to-back
/// 1360 mm, gauge 1435 mm, nominal radius 460 mm.
fn s1002_60e1() -> (Wheelset, Track) {
    let ws = Wheelset::new(
        Profile::standard(Standard::S1002),
        WheelsetOptions {
            back_to_back: 1.360,
            radius: 0.46,
        },
    )
    .unwrap();
    let track = Track::new(
        Profile::standard(Standard::Uic60E1),
        TrackOptions {
            gauge: 1.435,
            gauge_depth: 0.014,
            cant: 1.0 / 40.0,
        },
    )
    .unwrap();
    (ws, track)
}

fn options() -> RollingOptions {
    RollingOptions {
        element: 0.4e-3,
        elastic: steel(),
        ..RollingOptions::default()
    }
}

/// Rolling radius at the nominal contact point, m.
fn contact_radius(ws: &Wheelset, track: &Track) -> f64 {
    solve(ws, track, 0.0, &SearchOptions::default())
        .unwrap()
        .right
        .rolling_radius
}

/// Tolerances against CONTACT. The discretisation is the same (0.4 mm elements), but (1) the built-in
/// S1002 is built from the standard's defining arcs and lines while CONTACT reads the published profile
/// file, whose sampling and smoothing change the lateral curvature at the contact by a few per cent;
/// (2) the gap here is vertical, CONTACT's is normal to the contact plane (1:40 plus the wheel's local
/// slope: cos δ − 1 ≈ −3e-4, negligible); (3) the grids sit differently on the patch, so its length and
/// width can differ by an element at each end. A 3 % curvature difference moves the Hertz approach and
/// peak pressure by about 1 % and the force at a given approach by 1.5 %; the tolerances allow three times
/// that.
const APPROACH_TOL: f64 = 0.03;
const PEAK_TOL: f64 = 0.03;
const FORCE_TOL: f64 = 0.045;
const AREA_TOL: f64 = 0.05;
/// Two elements at 0.4 mm.
const EXTENT_TOL: f64 = 0.8e-3;

#[test]
fn the_unflatted_s1002_60e1_contact_matches_contact() {
    let (ws, track) = s1002_60e1();
    let load = 100e3;
    let rolled = roll(&ws, &track, FlatDeviation::none(), &[0.0], load, &options()).unwrap();
    let p = rolled.points[0];
    let grid = *rolled.contact.grid();
    println!(
        "CONTACT at 100 kN: approach {:.4} mm (0.0752), peak {:.1} MPa (981.5), patch {:.1} × {:.1} mm (10.8 × \
         21.2), area {:.1} mm² (195.4), patches {}, on {} × {} = {} elements",
        p.centre_drop * 1e3,
        p.max_pressure * 1e-6,
        p.patch_length * 1e3,
        p.patch_width * 1e3,
        p.area * 1e6,
        p.patches,
        grid.nx,
        grid.ny,
        grid.len()
    );
    assert!((p.normal_force / load - 1.0).abs() < 1e-6, "{}", p.normal_force);
    assert!((p.centre_drop / 0.0752e-3 - 1.0).abs() < APPROACH_TOL, "{p:?}");
    assert_eq!(p.centre_drop, p.approach, "unflatted: the drop is the rigid approach");
    assert!((p.max_pressure / 981.5e6 - 1.0).abs() < PEAK_TOL, "{p:?}");
    assert!((p.patch_length - 10.8e-3).abs() <= EXTENT_TOL, "{p:?}");
    assert!((p.patch_width - 21.2e-3).abs() <= EXTENT_TOL, "{p:?}");
    assert!((p.area / 195.4e-6 - 1.0).abs() < AREA_TOL, "{p:?}");
    assert_eq!(p.patches, 1);
    // The potential area the rule chooses: about 3,000 elements for this contact.
    assert!((2000..=4500).contains(&grid.len()), "{} elements", grid.len());

    // With the approach prescribed (the wheelset's position fixed): CONTACT's forces.
    let mut contact = RollingContact::new(&ws, &track, FlatDeviation::none(), &[0.0], 200e3, &options()).unwrap();
    for (approach, force) in [(0.0160e-3, 10.01e3), (0.0678e-3, 86.79e3), (0.1178e-3, 186.3e3)] {
        let s = contact.solve_at(0.0, Control::Approach(approach), None).unwrap();
        println!(
            "CONTACT at approach {:.4} mm: {:.2} kN ({:.2})",
            approach * 1e3,
            s.solution.force * 1e-3,
            force * 1e-3
        );
        assert!(
            (s.solution.force / force - 1.0).abs() < FORCE_TOL,
            "{approach}: {}",
            s.solution.force
        );
    }
}

/// The rigid wheel's centre drop over a radius deviation uniform across the width, written here
/// independently: the wheel section of radius `r` through the contact point, lowered until its lowest
/// point touches the flat rail: min over x of [r − sqrt(r² − x²) + e(X + x)], sampled every 5 µm.
fn rigid_trajectory(e: impl Fn(f64) -> f64, r: f64, x_roll: f64, reach: f64) -> f64 {
    let n = (reach / 5e-6).ceil() as i64;
    (-n..=n)
        .map(|k| {
            let x = k as f64 * 5e-6;
            r - (r * r - x * x).sqrt() + e(x_roll + x)
        })
        .fold(f64::INFINITY, f64::min)
}

fn show(name: &str, points: &[RollPoint], trajectory: &[f64], far: f64) {
    println!("{name}: x_mm, centre_drop_mm, rigid trajectory + far-field approach_mm, difference_um, patches");
    for (p, t) in points.iter().zip(trajectory) {
        println!(
            "  {:7.1} {:9.5} {:9.5} {:8.2} {}",
            p.x * 1e3,
            p.centre_drop * 1e3,
            (t + far) * 1e3,
            (p.centre_drop - t - far) * 1e6,
            p.patches
        );
    }
}

#[test]
fn a_wide_smooth_flat_follows_the_trajectory_and_a_sharp_new_flat_does_not() {
    let (ws, track) = s1002_60e1();
    let r = contact_radius(&ws, &track);
    let load = 150e3;
    let far = roll(&ws, &track, FlatDeviation::none(), &[0.0], load, &options())
        .unwrap()
        .points[0]
        .centre_drop;

    // Wide and smooth: a raised cosine 0.3 mm deep and 300 mm long, uniform across the width. Its largest
    // curvature, (d/2)(2π/l)² = 0.066 1/m, is 3 % of the wheel's (2.2 1/m): the contact under it is the
    // unflatted one to about 1 % in approach, 1 µm of the 0.3 mm depth.
    let wide = Baseline::RailIndentation {
        depth: 0.3e-3,
        length: 0.3,
    };
    let positions: Vec<f64> = (-8..=8).map(|k| k as f64 * 0.02).collect();
    let flat = FlatDeviation::from_baseline(wide).unwrap();
    let smooth = roll(&ws, &track, flat, &positions, load, &options()).unwrap();
    let trajectory: Vec<f64> = positions
        .iter()
        .map(|&x| rigid_trajectory(|s| wide.value(s), r, x, 0.03))
        .collect();
    show("wide haversine 0.3 mm × 300 mm", &smooth.points, &trajectory, far);
    for (p, t) in smooth.points.iter().zip(&trajectory) {
        assert!(
            (p.centre_drop - (t + far)).abs() < 3e-6,
            "{p:?}: trajectory {t}, far {far}"
        );
        assert!((p.normal_force / load - 1.0).abs() < 1e-6);
    }

    // Sharp and new: the chord flat 0.6 mm deep (l = sqrt(8·R·d) = 47 mm), uniform across the width.
    let chord = Baseline::NewFlatChord {
        depth: 0.6e-3,
        wheel_radius: 0.46,
    };
    let half = 0.5 * chord.length();
    let positions: Vec<f64> = (-6..=6).map(|k| k as f64 * half / 5.0).collect();
    let sharp = roll(
        &ws,
        &track,
        FlatDeviation::from_baseline(chord).unwrap(),
        &positions,
        load,
        &options(),
    )
    .unwrap();
    let trajectory: Vec<f64> = positions
        .iter()
        .map(|&x| rigid_trajectory(|s| chord.value(s), r, x, 0.04))
        .collect();
    show("new chord flat 0.6 mm", &sharp.points, &trajectory, far);
    // At the centre the wheel lies on the chord, conformal along the rail: a long patch that carries the
    // load with far less approach than the unflatted one, so the drop stays well short of the trajectory
    // plus the far-field approach.
    let centre = positions.iter().position(|&x| x == 0.0).unwrap();
    let short = trajectory[centre] + far - sharp.points[centre].centre_drop;
    assert!(
        short > 0.3 * far,
        "at the centre: {:?}, trajectory {}",
        sharp.points[centre],
        trajectory[centre]
    );
    assert!(sharp.points[centre].patch_length > 3.0 * smooth.points[8].patch_length);
    // Where it pivots on a corner, the corner's kink is less conformal than the tread: more approach.
    let corner = centre + 3;
    let over = sharp.points[corner].centre_drop - (trajectory[corner] + far);
    assert!(
        over > 0.0,
        "on the corner: {:?}, trajectory {}",
        sharp.points[corner],
        trajectory[corner]
    );
}

#[test]
fn far_from_the_flat_the_roll_is_the_unflatted_contact() {
    let (ws, track) = s1002_60e1();
    let load = 100e3;
    let chord = Baseline::NewFlatChord {
        depth: 0.6e-3,
        wheel_radius: 0.46,
    };
    let positions = [-0.08, -0.06, 0.0, 0.06, 0.08];
    let flat = roll(
        &ws,
        &track,
        FlatDeviation::from_baseline(chord).unwrap(),
        &positions,
        load,
        &options(),
    )
    .unwrap();
    let plain = roll(&ws, &track, FlatDeviation::none(), &[0.0], load, &options())
        .unwrap()
        .points[0];
    for p in flat.points.iter().filter(|p| p.x.abs() > 0.05) {
        assert_eq!(p.centre_drop, p.approach, "{p:?}");
        // The same element lattice, a larger area: the same solution to the solver's tolerance.
        assert!(
            (p.centre_drop / plain.centre_drop - 1.0).abs() < 1e-4,
            "{p:?} vs {plain:?}"
        );
        assert!(
            (p.max_pressure / plain.max_pressure - 1.0).abs() < 1e-3,
            "{p:?} vs {plain:?}"
        );
        assert_eq!(
            (p.patch_length, p.patch_width, p.patches),
            (plain.patch_length, plain.patch_width, 1)
        );
    }
}

#[test]
fn a_deep_haversine_splits_the_patch_at_its_centre() {
    // The haversine of Table 1 is concave at its centre: its curvature there, (d/2)(2π/l)² with
    // l = 4·sqrt(R·d), is π²/(8R), above the wheel's 1/R, so the tread there is hollow along the rail and
    // touches on both sides of the centre once the hollow is deeper than the elastic approach can close.
    let (ws, track) = s1002_60e1();
    let haversine = Baseline::Haversine {
        depth: 1.0e-3,
        wheel_radius: 0.46,
    };
    let positions: Vec<f64> = (-5..=5).map(|k| k as f64 * 1e-3).collect();
    let rolled = roll(
        &ws,
        &track,
        FlatDeviation::from_baseline(haversine).unwrap(),
        &positions,
        100e3,
        &options(),
    )
    .unwrap();
    for p in &rolled.points {
        println!(
            "haversine 1 mm at {:5.1} mm: {} patch(es), length {:.1} mm, peak {:.0} MPa",
            p.x * 1e3,
            p.patches,
            p.patch_length * 1e3,
            p.max_pressure * 1e-6
        );
    }
    assert_eq!(rolled.points[5].patches, 2, "{:?}", rolled.points[5]);
    let far = roll(
        &ws,
        &track,
        FlatDeviation::from_baseline(haversine).unwrap(),
        &[0.08],
        100e3,
        &options(),
    )
    .unwrap();
    assert_eq!(far.points[0].patches, 1);
}

#[test]
fn a_prescribed_approach_solved_on_the_part_that_can_close_equals_the_whole_area_solve() {
    // The rolling contact solves a prescribed approach only on the elements whose gap is below it; the
    // reference here is the plain solver on the whole potential area, with coefficients of its own.
    let (ws, track) = s1002_60e1();
    let new_flat = Baseline::NewFlatChord {
        depth: 0.6e-3,
        wheel_radius: 0.46,
    };
    let positions: Vec<f64> = (-40..=40).map(|i| i as f64 * 1e-3).collect();
    let mut contact = RollingContact::new(
        &ws,
        &track,
        FlatDeviation::from_baseline(new_flat).unwrap(),
        &positions,
        400e3,
        &options(),
    )
    .unwrap();
    let grid = *contact.grid();
    let mut whole = Solver::new(grid, &steel()).unwrap();
    let mut gap = vec![0.0; grid.len()];
    let mut parts = 0;
    // Off the flat, on its edge, and at its centre (two patches on the chord's corners).
    for x in [-0.035, -0.02, -0.012, 0.0, 0.015] {
        let lowest = contact.gap_at(x, &mut gap);
        for overlap in [0.02e-3, 0.08e-3, 0.2e-3] {
            let delta = lowest + overlap;
            let part = contact.solve_at(x, Control::Approach(delta), None).unwrap().solution;
            let reference = whole
                .solve(&gap, Control::Approach(delta), None, &SolveOptions::default())
                .unwrap();
            // Both are solved to the solver's relative residual of 1e-6: their forces agree to a few
            // times that, their pressures to 1e-4 of the peak (the solver's documented accuracy).
            let force = part.force / reference.force - 1.0;
            assert!(
                force.abs() < 1e-5,
                "x {x} overlap {overlap}: force {} vs {}",
                part.force,
                reference.force
            );
            let worst = part
                .pressure
                .iter()
                .zip(&reference.pressure)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                worst < 1e-4 * reference.max_pressure,
                "x {x} overlap {overlap}: pressure off by {worst} Pa"
            );
            assert_eq!(part.patches, reference.patches, "x {x} overlap {overlap}");
            assert!((part.centroid.0 - reference.centroid.0).abs() < 1e-6, "x {x}");
            assert!((part.centroid.1 - reference.centroid.1).abs() < 1e-6, "x {x}");
            // Off the flat the part is much smaller than the area (else the test would not test it).
            parts += usize::from(part.patch_length < 0.5 * grid.nx as f64 * grid.dx);
        }
    }
    assert!(parts >= 6, "{parts}");
}
