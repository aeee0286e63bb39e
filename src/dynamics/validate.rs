//! Checks of a run's parameters before anything is built from them: every number finite and inside the
//! range the model can use. A failure names the field by its path in a preset (`track.pad.stiffness`),
//! its value and the allowed range with its unit.

use super::DynamicsError;
use super::params::{
    ContactParams, HertzCoefficient, ImpactPosition, RailSection, RunParams, Simulation, SolverParams, SpringDamper,
    TrackParams, VehicleParams,
};

/// What every check returns: `DynamicsError::Invalid` naming the field.
type Checked = Result<(), DynamicsError>;

/// Fewest and most rail modes a run may ask for (each mode is a degree of freedom per rail, two with
/// Timoshenko).
pub const MIN_MODES: usize = 1;
pub const MAX_MODES: usize = 2000;
/// The shortest rail, in support spacings.
pub const MIN_SPANS: f64 = 4.0;
/// Highest running speed a run accepts, km/h and m/s (above any wheel–rail vehicle in service); the
/// explorer's speed fields end there too.
pub const MAX_SPEED_KMH: f64 = 600.0;
pub const MAX_SPEED: f64 = crate::units::kmh_to_mps(MAX_SPEED_KMH);
/// Most rail supports per rail: 1.2 km of rail at 0.6 m (a run's cost and memory grow with the square).
pub const MAX_SUPPORTS: usize = 2000;
/// Most time steps of a run (400 s simulated at 2e-5 s; minutes of computing).
pub const MAX_STEPS: usize = 20_000_000;
/// Most values the time histories of a run store (samples × series): 1 GB, a long full-rate run of the
/// full vehicle (1.3 million steps) with room to spare.
pub const MAX_HISTORY_VALUES: usize = 128_000_000;
/// Range of the Hertz coefficient G, m/N^(2/3): a 70 kN wheel load compresses such contacts by 0.17 µm …
/// 17 mm (steel wheels on steel rails: about 5e-8).
pub const HERTZ_G: (f64, f64) = (1e-10, 1e-5);

/// The whole run description.
pub fn simulation(sim: &Simulation) -> Checked {
    vehicle(&sim.vehicle)?;
    track(&sim.track)?;
    contact(&sim.contact)?;
    solver(&sim.solver)?;
    run(&sim.run, &sim.vehicle)?;
    p2_cutoff(sim.run.p2_cutoff_hz, sim.solver.dt)
}

/// The P2 filter's cut-off must lie below the Nyquist frequency 1/(2·Δt) of the force it filters (the
/// flat wheel's force at every step).
pub fn p2_cutoff(cutoff_hz: f64, dt: f64) -> Checked {
    let nyquist = 0.5 / dt;
    if cutoff_hz < nyquist {
        return Ok(());
    }
    let (f, dt) = (show(nyquist), show(dt));
    Err(invalid(
        "run",
        "p2_cutoff_hz",
        cutoff_hz,
        format!(
            "(0, {f}) Hz: below the Nyquist frequency {f} Hz of the force it filters (1/(2·solver.dt), solver.dt = \
             {dt} s)"
        ),
    ))
}

/// Number of time steps for `duration` s at `dt` (s) and `speed` (m/s): at least one, at most [`MAX_STEPS`].
pub fn steps(duration: f64, dt: f64, speed: f64) -> Result<usize, DynamicsError> {
    let steps = (duration / dt).ceil();
    if steps.is_nan() || steps < 1.0 {
        return Err(DynamicsError::Invalid {
            parameter: "run.approach + the flat + run.after_impact".into(),
            value: duration,
            allowed: "a run of at least one time step (the run would compute nothing)".into(),
        });
    }
    if steps > MAX_STEPS as f64 {
        return Err(DynamicsError::TooLarge(format!(
            "the run needs {steps:.3e} time steps ({} s simulated at solver.dt = {} s, speed {} m/s = {} km/h), \
             above the limit of {MAX_STEPS}: use a higher speed, a longer solver.dt or a shorter run \
             (run.approach, run.after_impact)",
            show(round3(duration)),
            show(dt),
            show(round3(speed)),
            show(round3(crate::units::mps_to_kmh(speed))),
        )));
    }
    Ok(steps as usize)
}

/// The stored time histories: `samples` × `series` values at most [`MAX_HISTORY_VALUES`].
pub fn history(samples: usize, series: usize, steps: usize, every: usize) -> Checked {
    let values = samples as f64 * series as f64;
    if values <= MAX_HISTORY_VALUES as f64 {
        return Ok(());
    }
    // The smallest record_every that fits.
    let per_sample = MAX_HISTORY_VALUES / series.max(1);
    let needed = steps.div_ceil(per_sample.max(1)).max(every + 1);
    Err(DynamicsError::TooLarge(format!(
        "the time histories would hold {samples} samples × {series} series = {values:.3e} values ({} MB), above the \
         limit of {MAX_HISTORY_VALUES} values ({} MB): set run.record_every to {needed} or more (now {every}), or \
         shorten the run",
        (values * 8.0 / 1e6).round(),
        (MAX_HISTORY_VALUES as f64 * 8.0 / 1e6).round()
    )))
}

/// A number for a message: as typed for ordinary magnitudes (at most 12 significant digits, so that a
/// computed 24999.999999999996 reads 25000), in exponent form for huge and tiny ones (1e308, 1e-9).
pub fn show(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    if !(1e-6..1e15).contains(&x.abs()) {
        return format!("{x:e}");
    }
    let scale = 10f64.powi(11 - x.abs().log10().floor() as i32);
    let rounded = (x * scale).round() / scale;
    format!("{}", if rounded.is_finite() { rounded } else { x })
}

/// `x` to three significant digits, for messages.
pub fn round3(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(2 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

/// Every field, whatever the kind: the lighter kinds still take their loads from the masses.
pub fn vehicle(v: &VehicleParams) -> Checked {
    let p = "vehicle";
    for (field, value, unit) in [
        ("car_body_mass", v.car_body_mass, "kg"),
        ("car_body_roll_inertia", v.car_body_roll_inertia, "kg·m²"),
        ("car_body_pitch_inertia", v.car_body_pitch_inertia, "kg·m²"),
        ("bogie_mass", v.bogie_mass, "kg"),
        ("bogie_roll_inertia", v.bogie_roll_inertia, "kg·m²"),
        ("bogie_pitch_inertia", v.bogie_pitch_inertia, "kg·m²"),
        ("wheelset_mass", v.wheelset_mass, "kg"),
        ("wheelset_roll_inertia", v.wheelset_roll_inertia, "kg·m²"),
        ("wheel_radius", v.wheel_radius, "m"),
        ("wheelbase", v.wheelbase, "m"),
        ("contact_span", v.contact_span, "m"),
        ("primary_span", v.primary_span, "m"),
        ("secondary_span", v.secondary_span, "m"),
        ("primary_stiffness", v.primary_stiffness, "N/m"),
        (
            "primary_damper_series_stiffness",
            v.primary_damper_series_stiffness,
            "N/m",
        ),
        ("secondary_stiffness", v.secondary_stiffness, "N/m"),
        (
            "secondary_damper_series_stiffness",
            v.secondary_damper_series_stiffness,
            "N/m",
        ),
        // A Maxwell element relaxes at k/c: it needs a damper.
        ("primary_damping", v.primary_damping, "N·s/m"),
        ("secondary_damping", v.secondary_damping, "N·s/m"),
    ] {
        check_positive(p, field, value, unit)?;
    }
    // The two bogies must not overlap: their inner axles are bogie_centre_distance − wheelbase apart.
    above(
        p,
        "bogie_centre_distance",
        v.bogie_centre_distance,
        v.wheelbase,
        "m (the wheelbase)",
    )
}

/// A rail section: every field within a range far around real rails (a 60 kg/m rail: E 2.1e11 Pa, A 77 cm²,
/// I 3200 cm⁴, 7850 kg/m³), so that the modal masses and stiffnesses stay finite numbers.
pub fn rail(prefix: &str, r: &RailSection) -> Checked {
    physical(prefix, "youngs_modulus", r.youngs_modulus, (1e8, 1e13), "Pa", "")?;
    physical(prefix, "shear_modulus", r.shear_modulus, (1e7, 1e13), "Pa", "")?;
    physical(prefix, "area", r.area, (1e-6, 1.0), "m²", "")?;
    physical(prefix, "second_moment", r.second_moment, (1e-12, 1.0), "m⁴", "")?;
    physical(prefix, "density", r.density, (100.0, 1e5), "kg/m³", "")?;
    let k = r.shear_coefficient;
    if !(k.is_finite() && k > 0.0 && k <= 1.0) {
        return Err(invalid(prefix, "shear_coefficient", k, "(0, 1]".into()));
    }
    Ok(())
}

pub fn track(t: &TrackParams) -> Checked {
    let p = "track";
    rail("track.rail", &t.rail)?;
    check_positive(p, "support_spacing", t.support_spacing, "m")?;
    spring_damper("track.pad", &t.pad)?;
    for (i, layer) in t.layers.iter().enumerate() {
        let prefix = format!("track.layers[{i}]");
        check_positive(&prefix, "mass", layer.mass, "kg")?;
        spring_damper(&format!("{prefix}.below"), &layer.below)?;
    }
    // A few spans at least; whether the vehicle and the run fit is checked when the run is placed.
    let shortest = MIN_SPANS * t.support_spacing;
    if !(t.length.is_finite() && t.length >= shortest) {
        let allowed = format!("[{shortest}, ∞) m ({MIN_SPANS} support spacings)");
        return Err(invalid(p, "length", t.length, allowed));
    }
    let supports = t.length / t.support_spacing;
    if supports > MAX_SUPPORTS as f64 {
        let longest = MAX_SUPPORTS as f64 * t.support_spacing;
        let allowed = format!(
            "[{}, {}] m: {MIN_SPANS} … {MAX_SUPPORTS} rail supports at track.support_spacing = {} m ({} supports)",
            show(shortest),
            show(longest),
            show(t.support_spacing),
            show(round3(supports))
        );
        return Err(invalid(p, "length", t.length, allowed));
    }
    count(p, "modes", t.modes, MIN_MODES, MAX_MODES)
}

/// A spring–damper in the load path: the spring must carry the static load, the damper may be absent.
fn spring_damper(prefix: &str, s: &SpringDamper) -> Checked {
    check_positive(prefix, "stiffness", s.stiffness, "N/m")?;
    non_negative(prefix, "damping", s.damping, "N·s/m")
}

pub fn contact(c: &ContactParams) -> Checked {
    if let HertzCoefficient::Value { g } = c.hertz {
        physical(
            "contact.hertz",
            "g",
            g,
            HERTZ_G,
            "m/N^(2/3)",
            " (steel on steel: about 5e-8)",
        )?;
    }
    let p = "contact.profiles";
    let pr = &c.profiles;
    within(p, "gauge", pr.gauge, 0.9, 2.0, "m")?;
    within(p, "gauge_depth", pr.gauge_depth, 0.0, 0.03, "m")?;
    within(p, "cant", pr.cant, 0.0, 0.05, "(a slope: 1/40 = 0.025)")?;
    within(p, "back_to_back", pr.back_to_back, 0.9, 2.0, "m")?;
    within(p, "lateral", pr.lateral, -0.05, 0.05, "m")?;
    within(p, "tolerance", pr.tolerance, 0.0, 1e-3, "m")?;
    within("contact.strips", "width", c.strips.width, 1e-5, 5e-3, "m")?;
    within("contact.strips", "gap_limit", c.strips.gap_limit, 1e-5, 0.02, "m")?;
    let h = "contact.half_space";
    let hs = &c.half_space;
    within(h, "element", hs.element, 0.05e-3, 2e-3, "m")?;
    within(h, "position_step", hs.position_step, 0.1e-3, 10e-3, "m")?;
    within(h, "approach_steps", hs.approach_steps as f64, 2.0, 200.0, "")?;
    within(
        h,
        "force_factor",
        hs.force_factor,
        1.5,
        50.0,
        "(a multiple of the static wheel load)",
    )?;
    within(h, "shear_modulus", hs.shear_modulus, 1e9, 1e12, "Pa")?;
    within(h, "poisson", hs.poisson, 0.0, 0.49, "")
}

/// A positive quantity inside a physical range `[lo, hi]`, bounds written compactly (1e-10, not 0.0000000001).
fn physical(prefix: &str, field: &str, value: f64, (lo, hi): (f64, f64), unit: &str, note: &str) -> Checked {
    check_positive(prefix, field, value, unit)?;
    if (lo..=hi).contains(&value) {
        return Ok(());
    }
    let short = |x: f64| {
        if (1e-3..1e6).contains(&x) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    };
    Err(invalid(
        prefix,
        field,
        value,
        format!("[{}, {}] {unit}{note}", short(lo), short(hi)),
    ))
}

fn within(prefix: &str, field: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Checked {
    if value.is_finite() && (lo..=hi).contains(&value) {
        return Ok(());
    }
    Err(invalid(prefix, field, value, format!("[{lo}, {hi}] {unit}")))
}

pub fn solver(s: &SolverParams) -> Checked {
    let p = "solver";
    check_positive(p, "dt", s.dt, "s")?;
    unit_interval(p, "psi", s.psi)?;
    unit_interval(p, "phi", s.phi)?;
    if super::integrator::stability_limit(s.psi, s.phi) <= 0.0 {
        let allowed = format!(
            "values for which Zhai's method is stable with solver.psi = {}: it is unstable at every time step \
             with these (the paper's ψ = φ = 0.5 are stable up to ω·Δt = 2)",
            s.psi
        );
        return Err(invalid(p, "phi", s.phi, allowed));
    }
    let f = s.stability_force_factor;
    if !(f.is_finite() && f >= 1.0) {
        let allowed = "[1, ∞) (multiples of the static wheel load)".to_string();
        return Err(invalid(p, "stability_force_factor", f, allowed));
    }
    Ok(())
}

/// The run settings; the flat wheelset must exist on `vehicle`.
pub fn run(r: &RunParams, vehicle: &VehicleParams) -> Checked {
    let p = "run";
    non_negative(p, "approach", r.approach, "m")?;
    non_negative(p, "after_impact", r.after_impact, "s")?;
    impact_at(r.impact_at)?;
    count(p, "flat_wheelset", r.flat_wheelset, 0, vehicle.wheelsets() - 1)?;
    check_positive(p, "p2_cutoff_hz", r.p2_cutoff_hz, "Hz")?;
    if let Some(stop) = r.stop_after {
        non_negative(p, "stop_after", stop, "s")?;
    }
    count(p, "record_every", r.record_every, 1, usize::MAX)
}

/// Where the impact lands: a fraction of the span in [0, 1).
pub fn impact_at(at: ImpactPosition) -> Checked {
    let f = at.fraction();
    if !(f.is_finite() && (0.0..1.0).contains(&f)) {
        return Err(invalid(
            "run.impact_at",
            "fraction",
            f,
            "[0, 1) of the support spacing".into(),
        ));
    }
    Ok(())
}

/// A running speed, m/s.
pub fn speed(v: f64) -> Checked {
    if !(v.is_finite() && v > 0.0 && v <= MAX_SPEED) {
        return Err(invalid("", "speed", v, format!("(0, {MAX_SPEED}] m/s")));
    }
    Ok(())
}

/// Most points of a receptance curve.
pub const MAX_BAND_POINTS: usize = 20_000;

/// A frequency band: 0 < from_hz < to_hz, 2 … [`MAX_BAND_POINTS`] points.
pub fn band(from_hz: f64, to_hz: f64, points: usize) -> Checked {
    check_positive("", "from_hz", from_hz, "Hz")?;
    above("", "to_hz", to_hz, from_hz, "Hz (from_hz)")?;
    count("", "points", points, 2, MAX_BAND_POINTS)
}

fn invalid(prefix: &str, field: &str, value: f64, allowed: String) -> DynamicsError {
    let parameter = if prefix.is_empty() {
        field.to_string()
    } else {
        format!("{prefix}.{field}")
    };
    DynamicsError::Invalid {
        parameter,
        value,
        allowed,
    }
}

/// `value` > 0 and finite, else `parameter = value is outside allowed`.
pub fn positive(parameter: &str, value: f64, allowed: &str) -> Checked {
    if value.is_finite() && value > 0.0 {
        return Ok(());
    }
    Err(invalid("", parameter, value, allowed.to_string()))
}

fn check_positive(prefix: &str, field: &str, value: f64, unit: &str) -> Checked {
    if value.is_finite() && value > 0.0 {
        return Ok(());
    }
    Err(invalid(prefix, field, value, format!("(0, ∞) {unit}")))
}

fn non_negative(prefix: &str, field: &str, value: f64, unit: &str) -> Checked {
    if value.is_finite() && value >= 0.0 {
        return Ok(());
    }
    Err(invalid(prefix, field, value, format!("[0, ∞) {unit}")))
}

fn above(prefix: &str, field: &str, value: f64, bound: f64, what: &str) -> Checked {
    if value.is_finite() && value > bound {
        return Ok(());
    }
    Err(invalid(prefix, field, value, format!("({bound}, ∞) {what}")))
}

fn unit_interval(prefix: &str, field: &str, value: f64) -> Checked {
    if value.is_finite() && (0.0..=1.0).contains(&value) {
        return Ok(());
    }
    Err(invalid(prefix, field, value, "[0, 1]".into()))
}

fn count(prefix: &str, field: &str, value: usize, lo: usize, hi: usize) -> Checked {
    if (lo..=hi).contains(&value) {
        return Ok(());
    }
    let allowed = if hi == usize::MAX {
        format!("{lo} … ∞")
    } else {
        format!("{lo} … {hi}")
    };
    Err(invalid(prefix, field, value as f64, allowed))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::params::{SupportLayer, TrackParams, VehicleKind};

    fn message(sim: &Simulation) -> String {
        simulation(sim).unwrap_err().to_string()
    }

    #[test]
    fn shipped_defaults_are_valid() {
        assert!(simulation(&Simulation::default()).is_ok());
        let ballasted = Simulation {
            track: TrackParams::ballasted(),
            ..Simulation::default()
        };
        assert!(simulation(&ballasted).is_ok());
        for kind in [VehicleKind::SingleWheelset, VehicleKind::UnsprungWheelset] {
            let mut sim = Simulation::default();
            sim.vehicle.kind = kind;
            assert!(simulation(&sim).is_ok(), "{kind:?}");
        }
    }

    #[test]
    fn each_bad_value_is_named_with_its_range() {
        let mut sim = Simulation::default();
        sim.vehicle.wheelset_mass = -1.0;
        assert_eq!(message(&sim), "vehicle.wheelset_mass = -1 is outside (0, ∞) kg");

        let mut sim = Simulation::default();
        sim.track.pad.stiffness = f64::NAN;
        assert_eq!(message(&sim), "track.pad.stiffness = NaN is outside (0, ∞) N/m");

        let mut sim = Simulation::default();
        sim.track.layers[0].below.damping = -3.0;
        assert_eq!(
            message(&sim),
            "track.layers[0].below.damping = -3 is outside [0, ∞) N·s/m"
        );

        let mut sim = Simulation::default();
        sim.solver.dt = 0.0;
        assert_eq!(message(&sim), "solver.dt = 0 is outside (0, ∞) s");

        let mut sim = Simulation::default();
        sim.track.modes = 0;
        assert_eq!(message(&sim), format!("track.modes = 0 is outside 1 … {MAX_MODES}"));

        let mut sim = Simulation::default();
        sim.track.rail.shear_coefficient = 1.5;
        assert_eq!(message(&sim), "track.rail.shear_coefficient = 1.5 is outside (0, 1]");

        let mut sim = Simulation::default();
        sim.contact.hertz = HertzCoefficient::Value { g: 0.0 };
        assert_eq!(message(&sim), "contact.hertz.g = 0 is outside (0, ∞) m/N^(2/3)");

        let mut sim = Simulation::default();
        sim.run.record_every = 0;
        assert_eq!(message(&sim), "run.record_every = 0 is outside 1 … ∞");

        let mut sim = Simulation::default();
        sim.run.impact_at = ImpactPosition::Fraction { fraction: 1.0 };
        assert!(message(&sim).starts_with("run.impact_at.fraction = 1 is outside [0, 1)"));

        let mut sim = Simulation::default();
        sim.vehicle.bogie_centre_distance = 2.0;
        assert!(message(&sim).contains("vehicle.bogie_centre_distance = 2 is outside (2.5, ∞) m"));
    }

    #[test]
    fn the_flat_wheelset_must_exist() {
        let mut sim = Simulation::default();
        sim.run.flat_wheelset = 3;
        assert!(simulation(&sim).is_ok());
        sim.run.flat_wheelset = 4;
        assert_eq!(message(&sim), "run.flat_wheelset = 4 is outside 0 … 3");
        sim.vehicle.kind = VehicleKind::SingleWheelset;
        sim.run.flat_wheelset = 1;
        assert_eq!(message(&sim), "run.flat_wheelset = 1 is outside 0 … 0");
    }

    #[test]
    fn maxwell_dampers_need_damping() {
        let mut sim = Simulation::default();
        sim.vehicle.secondary_damping = 0.0;
        assert_eq!(message(&sim), "vehicle.secondary_damping = 0 is outside (0, ∞) N·s/m");
    }

    #[test]
    fn layers_and_length() {
        let mut sim = Simulation::default();
        sim.track.layers.push(SupportLayer {
            name: "subgrade".into(),
            mass: 0.0,
            below: SpringDamper {
                stiffness: 1e8,
                damping: 0.0,
            },
        });
        assert_eq!(message(&sim), "track.layers[1].mass = 0 is outside (0, ∞) kg");
        let mut sim = Simulation::default();
        sim.track.length = 1.0;
        assert_eq!(
            message(&sim),
            "track.length = 1 is outside [2.6, ∞) m (4 support spacings)"
        );
        assert!(speed(f64::NAN).is_err() && speed(0.0).is_err() && speed(50.0).is_ok());
        assert!(band(10.0, 2000.0, 2).is_ok());
        assert_eq!(
            band(10.0, 5.0, 100).unwrap_err().to_string(),
            "to_hz = 5 is outside (10, ∞) Hz (from_hz)"
        );
        assert!(band(f64::NAN, 5.0, 100).is_err() && band(1.0, 5.0, 1).is_err());
    }
}
