//! The curvature-based Hertz coefficient against Zhai's fitted formulas, over their range of wheel
//! radii (0.40–0.50 m): the TB cone and the LM ("worn-type") tread on a 60 kg/m rail's R300 crown.

use wheelflat::contact::hertz::{Elastic, coefficient, zhai};
use wheelflat::contact::{Profile, SearchOptions, Standard, Track, TrackOptions, Wheelset, WheelsetOptions, solve};

/// Zhai's G are regressions; the elliptic-integral G agrees within this fraction, and its power law in R
/// within this much of Zhai's exponent.
const FIT: f64 = 0.07;
const EXPONENT: f64 = 0.04;

fn check_against_zhai(g: impl Fn(f64) -> f64, worn: bool) {
    let radii = [0.40, 0.425, 0.45, 0.475, 0.50];
    for r in radii {
        let ratio = g(r) / zhai(r, worn);
        assert!(
            (ratio - 1.0).abs() < FIT,
            "R = {r}, worn = {worn}: G / G_Zhai = {ratio}"
        );
    }
    let exponent = (g(0.5) / g(0.4)).ln() / (0.5f64 / 0.4).ln();
    let zhai_exponent = if worn { -0.115 } else { -0.149 };
    assert!(
        (exponent - zhai_exponent).abs() < EXPONENT,
        "worn = {worn}: exponent {exponent}"
    );
}

#[test]
fn conical_tread_on_the_crown_matches_zhai_conical() {
    let rail = Profile::standard(Standard::Chn60);
    let kr = -rail.eval(0.0).2;
    assert!((kr - 1.0 / 0.3).abs() < 1e-3, "the R300 crown: {kr}");
    // A cone is straight across the tread.
    check_against_zhai(|r| coefficient(1.0 / r, 0.0, kr, &Elastic::default()).unwrap(), false);
}

#[test]
fn lm_tread_in_its_hollow_matches_zhai_worn() {
    // The LMA tread's R450 hollow on the CHN60 crown, from the contact search (displaced 3 mm so the
    // contact sits in the hollow rather than on the 1:40 cone).
    let g = |r: f64| {
        let ws = Wheelset::new(
            Profile::standard(Standard::Lma),
            WheelsetOptions {
                radius: r,
                ..Default::default()
            },
        )
        .unwrap();
        let track = Track::new(Profile::standard(Standard::Chn60), TrackOptions::default()).unwrap();
        let c = solve(&ws, &track, 3e-3, &SearchOptions::default()).unwrap().right;
        assert!((c.wheel_lateral_curvature + 1.0 / 0.45).abs() < 1e-2, "{c:?}");
        coefficient(
            c.wheel_rolling_curvature,
            c.wheel_lateral_curvature,
            c.rail_lateral_curvature,
            &Elastic::default(),
        )
        .unwrap()
    };
    check_against_zhai(g, true);
}
