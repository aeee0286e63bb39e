//! Checks of a run's parameters before anything is built from them: every number finite and inside the
//! range the model can use. A failure names the field by its path in a preset (`track.pad.stiffness`),
//! its value and the allowed range with its unit.

use super::params::{
    ContactParams, HertzCoefficient, ImpactPosition, RailSection, RunParams, Simulation, SolverParams, SpringDamper,
    TrackParams, VehicleKind, VehicleParams,
};

/// A parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{parameter} = {value} is outside {allowed}")]
pub struct Invalid {
    pub parameter: String,
    pub value: f64,
    pub allowed: String,
}

/// Most rail modes a run may ask for (each mode is a degree of freedom per rail, two with Timoshenko).
pub const MAX_MODES: usize = 20_000;
/// Highest running speed a run accepts, m/s (600 km/h: above any wheel–rail vehicle in service).
pub const MAX_SPEED: f64 = crate::units::kmh_to_mps(600.0);

/// The whole run description.
pub fn simulation(sim: &Simulation) -> Result<(), Invalid> {
    vehicle(&sim.vehicle)?;
    track(&sim.track)?;
    contact(&sim.contact)?;
    solver(&sim.solver)?;
    run(&sim.run, &sim.vehicle)
}

pub fn vehicle(v: &VehicleParams) -> Result<(), Invalid> {
    let p = "vehicle";
    // The unsprung wheelset carries the whole axle load itself: body, bogie and suspension only load it.
    let sprung = v.kind != VehicleKind::UnsprungWheelset;
    positive(p, "car_body_mass", v.car_body_mass, "kg")?;
    positive(p, "bogie_mass", v.bogie_mass, "kg")?;
    positive(p, "wheelset_mass", v.wheelset_mass, "kg")?;
    positive(p, "wheelset_roll_inertia", v.wheelset_roll_inertia, "kg·m²")?;
    positive(p, "wheel_radius", v.wheel_radius, "m")?;
    positive(p, "contact_span", v.contact_span, "m")?;
    if v.kind == VehicleKind::Full {
        positive(p, "car_body_roll_inertia", v.car_body_roll_inertia, "kg·m²")?;
        positive(p, "car_body_pitch_inertia", v.car_body_pitch_inertia, "kg·m²")?;
        positive(p, "bogie_roll_inertia", v.bogie_roll_inertia, "kg·m²")?;
        positive(p, "bogie_pitch_inertia", v.bogie_pitch_inertia, "kg·m²")?;
        positive(p, "wheelbase", v.wheelbase, "m")?;
        // The two bogies must not overlap: their inner axles are bogie_centre_distance − wheelbase apart.
        above(
            p,
            "bogie_centre_distance",
            v.bogie_centre_distance,
            v.wheelbase,
            "m (the wheelbase)",
        )?;
        positive(p, "secondary_span", v.secondary_span, "m")?;
        positive(p, "secondary_stiffness", v.secondary_stiffness, "N/m")?;
        non_negative(p, "secondary_damping", v.secondary_damping, "N·s/m")?;
        positive(
            p,
            "secondary_damper_series_stiffness",
            v.secondary_damper_series_stiffness,
            "N/m",
        )?;
    }
    if sprung {
        positive(p, "primary_span", v.primary_span, "m")?;
        positive(p, "primary_stiffness", v.primary_stiffness, "N/m")?;
        non_negative(p, "primary_damping", v.primary_damping, "N·s/m")?;
        positive(
            p,
            "primary_damper_series_stiffness",
            v.primary_damper_series_stiffness,
            "N/m",
        )?;
    }
    Ok(())
}

pub fn rail(prefix: &str, r: &RailSection) -> Result<(), Invalid> {
    positive(prefix, "youngs_modulus", r.youngs_modulus, "Pa")?;
    positive(prefix, "shear_modulus", r.shear_modulus, "Pa")?;
    positive(prefix, "area", r.area, "m²")?;
    positive(prefix, "second_moment", r.second_moment, "m⁴")?;
    positive(prefix, "density", r.density, "kg/m³")?;
    let k = r.shear_coefficient;
    if !(k.is_finite() && k > 0.0 && k <= 1.0) {
        return Err(invalid(prefix, "shear_coefficient", k, "(0, 1]".into()));
    }
    Ok(())
}

pub fn track(t: &TrackParams) -> Result<(), Invalid> {
    let p = "track";
    rail("track.rail", &t.rail)?;
    positive(p, "support_spacing", t.support_spacing, "m")?;
    spring_damper("track.pad", &t.pad)?;
    for (i, layer) in t.layers.iter().enumerate() {
        let prefix = format!("track.layers[{i}]");
        positive(&prefix, "mass", layer.mass, "kg")?;
        spring_damper(&format!("{prefix}.below"), &layer.below)?;
    }
    // At least two spans, so that both a support and a mid-span lie inside the model.
    let shortest = 2.0 * t.support_spacing;
    if !(t.length.is_finite() && t.length >= shortest) {
        let allowed = format!("[{shortest}, ∞) m (two support spacings)");
        return Err(invalid(p, "length", t.length, allowed));
    }
    count(p, "modes", t.modes, 1, MAX_MODES)
}

/// A spring–damper in the load path: the spring must carry the static load, the damper may be absent.
fn spring_damper(prefix: &str, s: &SpringDamper) -> Result<(), Invalid> {
    positive(prefix, "stiffness", s.stiffness, "N/m")?;
    non_negative(prefix, "damping", s.damping, "N·s/m")
}

pub fn contact(c: &ContactParams) -> Result<(), Invalid> {
    match c.hertz {
        HertzCoefficient::Value { g } => positive("contact.hertz", "g", g, "m/N^(2/3)"),
        HertzCoefficient::Conical | HertzCoefficient::Worn => Ok(()),
    }
}

pub fn solver(s: &SolverParams) -> Result<(), Invalid> {
    let p = "solver";
    positive(p, "dt", s.dt, "s")?;
    unit_interval(p, "psi", s.psi)?;
    unit_interval(p, "phi", s.phi)?;
    let f = s.stability_force_factor;
    if !(f.is_finite() && f >= 1.0) {
        let allowed = "[1, ∞) (multiples of the static wheel load)".to_string();
        return Err(invalid(p, "stability_force_factor", f, allowed));
    }
    Ok(())
}

/// The run settings; the flat wheelset must exist on `vehicle`.
pub fn run(r: &RunParams, vehicle: &VehicleParams) -> Result<(), Invalid> {
    let p = "run";
    non_negative(p, "approach", r.approach, "m")?;
    non_negative(p, "after_impact", r.after_impact, "s")?;
    impact_at(r.impact_at)?;
    count(p, "flat_wheelset", r.flat_wheelset, 0, vehicle.wheelsets() - 1)?;
    positive(p, "p2_cutoff_hz", r.p2_cutoff_hz, "Hz")?;
    count(p, "record_every", r.record_every, 1, usize::MAX)
}

/// Where the impact lands: a fraction of the span in [0, 1).
pub fn impact_at(at: ImpactPosition) -> Result<(), Invalid> {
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
pub fn speed(v: f64) -> Result<(), Invalid> {
    if !(v.is_finite() && v > 0.0 && v <= MAX_SPEED) {
        return Err(invalid("", "speed", v, format!("(0, {MAX_SPEED}] m/s")));
    }
    Ok(())
}

/// Most points of a receptance curve.
pub const MAX_BAND_POINTS: usize = 100_000;

/// A frequency band: 0 < from_hz < to_hz, 2 … [`MAX_BAND_POINTS`] points.
pub fn band(from_hz: f64, to_hz: f64, points: usize) -> Result<(), Invalid> {
    positive("", "from_hz", from_hz, "Hz")?;
    above("", "to_hz", to_hz, from_hz, "Hz (from_hz)")?;
    count("", "points", points, 2, MAX_BAND_POINTS)
}

fn invalid(prefix: &str, field: &str, value: f64, allowed: String) -> Invalid {
    let parameter = if prefix.is_empty() {
        field.to_string()
    } else {
        format!("{prefix}.{field}")
    };
    Invalid {
        parameter,
        value,
        allowed,
    }
}

fn positive(prefix: &str, field: &str, value: f64, unit: &str) -> Result<(), Invalid> {
    if value.is_finite() && value > 0.0 {
        return Ok(());
    }
    Err(invalid(prefix, field, value, format!("(0, ∞) {unit}")))
}

fn non_negative(prefix: &str, field: &str, value: f64, unit: &str) -> Result<(), Invalid> {
    if value.is_finite() && value >= 0.0 {
        return Ok(());
    }
    Err(invalid(prefix, field, value, format!("[0, ∞) {unit}")))
}

fn above(prefix: &str, field: &str, value: f64, bound: f64, what: &str) -> Result<(), Invalid> {
    if value.is_finite() && value > bound {
        return Ok(());
    }
    Err(invalid(prefix, field, value, format!("({bound}, ∞) {what}")))
}

fn unit_interval(prefix: &str, field: &str, value: f64) -> Result<(), Invalid> {
    if value.is_finite() && (0.0..=1.0).contains(&value) {
        return Ok(());
    }
    Err(invalid(prefix, field, value, "[0, 1]".into()))
}

fn count(prefix: &str, field: &str, value: usize, lo: usize, hi: usize) -> Result<(), Invalid> {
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
    use crate::dynamics::params::{SupportLayer, TrackParams};

    fn message(sim: &Simulation) -> String {
        simulation(sim).unwrap_err().to_string()
    }

    #[test]
    fn shipped_defaults_are_valid() {
        assert_eq!(simulation(&Simulation::default()), Ok(()));
        let ballasted = Simulation {
            track: TrackParams::ballasted(),
            ..Simulation::default()
        };
        assert_eq!(simulation(&ballasted), Ok(()));
        for kind in [VehicleKind::SingleWheelset, VehicleKind::UnsprungWheelset] {
            let mut sim = Simulation::default();
            sim.vehicle.kind = kind;
            assert_eq!(simulation(&sim), Ok(()), "{kind:?}");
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
        assert_eq!(simulation(&sim), Ok(()));
        sim.run.flat_wheelset = 4;
        assert_eq!(message(&sim), "run.flat_wheelset = 4 is outside 0 … 3");
        sim.vehicle.kind = VehicleKind::SingleWheelset;
        sim.run.flat_wheelset = 1;
        assert_eq!(message(&sim), "run.flat_wheelset = 1 is outside 0 … 0");
    }

    #[test]
    fn unused_parts_are_not_checked() {
        // An unsprung wheelset has no suspension: a zero primary spring there is not an error.
        let mut sim = Simulation::default();
        sim.vehicle.kind = VehicleKind::UnsprungWheelset;
        sim.vehicle.primary_stiffness = 0.0;
        sim.vehicle.car_body_pitch_inertia = 0.0;
        assert_eq!(simulation(&sim), Ok(()));
        sim.vehicle.kind = VehicleKind::SingleWheelset;
        assert_eq!(message(&sim), "vehicle.primary_stiffness = 0 is outside (0, ∞) N/m");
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
            "track.length = 1 is outside [1.3, ∞) m (two support spacings)"
        );
        assert!(speed(f64::NAN).is_err() && speed(0.0).is_err() && speed(50.0).is_ok());
        assert_eq!(band(10.0, 2000.0, 2), Ok(()));
        assert_eq!(
            band(10.0, 5.0, 100).unwrap_err().to_string(),
            "to_hz = 5 is outside (10, ∞) Hz (from_hz)"
        );
        assert!(band(f64::NAN, 5.0, 100).is_err() && band(1.0, 5.0, 1).is_err());
    }
}
