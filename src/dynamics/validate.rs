//! Checks of a run's parameters before anything is built: every message names the field, its value
//! and what is allowed.

use super::DynamicsError;
use super::params::Simulation;

pub fn positive(parameter: &str, value: f64, allowed: &str) -> Result<(), DynamicsError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(invalid(parameter, value, allowed))
    }
}

fn non_negative(parameter: &str, value: f64) -> Result<(), DynamicsError> {
    if value >= 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(invalid(parameter, value, "≥ 0 and finite"))
    }
}

fn invalid(parameter: &str, value: f64, allowed: &str) -> DynamicsError {
    DynamicsError::Invalid {
        parameter: parameter.to_string(),
        value,
        allowed: allowed.to_string(),
    }
}

pub fn simulation(sim: &Simulation) -> Result<(), DynamicsError> {
    let v = &sim.vehicle;
    for (name, value) in [
        ("vehicle.car_body_mass", v.car_body_mass),
        ("vehicle.car_body_roll_inertia", v.car_body_roll_inertia),
        ("vehicle.car_body_pitch_inertia", v.car_body_pitch_inertia),
        ("vehicle.bogie_mass", v.bogie_mass),
        ("vehicle.bogie_roll_inertia", v.bogie_roll_inertia),
        ("vehicle.bogie_pitch_inertia", v.bogie_pitch_inertia),
        ("vehicle.wheelset_mass", v.wheelset_mass),
        ("vehicle.wheelset_roll_inertia", v.wheelset_roll_inertia),
        ("vehicle.wheel_radius", v.wheel_radius),
        ("vehicle.wheelbase", v.wheelbase),
        ("vehicle.bogie_centre_distance", v.bogie_centre_distance),
        ("vehicle.contact_span", v.contact_span),
        ("vehicle.primary_span", v.primary_span),
        ("vehicle.secondary_span", v.secondary_span),
        ("vehicle.primary_stiffness", v.primary_stiffness),
        (
            "vehicle.primary_damper_series_stiffness",
            v.primary_damper_series_stiffness,
        ),
        ("vehicle.secondary_stiffness", v.secondary_stiffness),
        (
            "vehicle.secondary_damper_series_stiffness",
            v.secondary_damper_series_stiffness,
        ),
    ] {
        positive(name, value, "> 0 and finite")?;
    }
    for (name, value) in [
        ("vehicle.primary_damping", v.primary_damping),
        ("vehicle.secondary_damping", v.secondary_damping),
    ] {
        positive(name, value, "> 0 and finite (a Maxwell damper needs damping)")?;
    }
    let t = &sim.track;
    let r = &t.rail;
    for (name, value) in [
        ("track.rail.youngs_modulus", r.youngs_modulus),
        ("track.rail.shear_modulus", r.shear_modulus),
        ("track.rail.area", r.area),
        ("track.rail.second_moment", r.second_moment),
        ("track.rail.density", r.density),
        ("track.rail.shear_coefficient", r.shear_coefficient),
        ("track.support_spacing", t.support_spacing),
        ("track.length", t.length),
        ("track.pad.stiffness", t.pad.stiffness),
    ] {
        positive(name, value, "> 0 and finite")?;
    }
    non_negative("track.pad.damping", t.pad.damping)?;
    for (i, layer) in t.layers.iter().enumerate() {
        positive(
            &format!("track.layers[{i}].mass"),
            layer.mass,
            "> 0 (the explicit method needs every node to have mass)",
        )?;
        positive(
            &format!("track.layers[{i}].below.stiffness"),
            layer.below.stiffness,
            "> 0 and finite",
        )?;
        non_negative(&format!("track.layers[{i}].below.damping"), layer.below.damping)?;
    }
    if !(1..=2000).contains(&t.modes) {
        return Err(invalid("track.modes", t.modes as f64, "1 … 2000"));
    }
    if t.length < 4.0 * t.support_spacing {
        return Err(invalid("track.length", t.length, "at least 4 support spacings"));
    }
    if let super::HertzCoefficient::Value { g } = sim.contact.hertz {
        positive("contact.hertz.g", g, "> 0 and finite (m/N^(2/3))")?;
    }
    let s = &sim.solver;
    positive("solver.dt", s.dt, "> 0 and finite (s)")?;
    for (name, value) in [("solver.psi", s.psi), ("solver.phi", s.phi)] {
        if !(0.0..=1.0).contains(&value) {
            return Err(invalid(name, value, "0 … 1 (1/2 in Zhai's method)"));
        }
    }
    positive(
        "solver.stability_force_factor",
        s.stability_force_factor,
        "> 0 and finite",
    )?;
    let run = &sim.run;
    non_negative("run.approach", run.approach)?;
    non_negative("run.after_impact", run.after_impact)?;
    positive("run.p2_cutoff_hz", run.p2_cutoff_hz, "> 0 and finite (Hz)")?;
    let f = run.impact_at.fraction();
    if !(0.0..=1.0).contains(&f) {
        return Err(invalid("run.impact_at.fraction", f, "0 … 1 of the support span"));
    }
    Ok(())
}
