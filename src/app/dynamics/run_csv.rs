//! A run's time histories as one wide CSV table (SI units, each column named with its unit).

use crate::dynamics::Histories;
use super::plots::wheel_name;

/// Header and one row per recorded sample.
pub fn histories_csv(h: &Histories) -> String {
    let mut columns: Vec<(String, &[f64])> = vec![("time_s".into(), &h.time)];
    for (w, f) in h.wheel_force.iter().enumerate() {
        columns.push((format!("force_{}_N", wheel_name(w).replace(' ', "_")), f));
    }
    let groups: [(&str, &Vec<Vec<f64>>, &str); 4] = [
        ("wheelset", &h.wheelset_displacement, "m"),
        ("wheelset_acceleration", &h.wheelset_acceleration, "m_s2"),
        ("bogie", &h.bogie_displacement, "m"),
        ("bogie_acceleration", &h.bogie_acceleration, "m_s2"),
    ];
    for (name, group, unit) in groups {
        for (k, values) in group.iter().enumerate() {
            columns.push((format!("{name}_{}_{unit}", k + 1), values));
        }
    }
    let singles: [(&str, &[f64]); 7] = [
        ("car_body_m", &h.car_body_displacement),
        ("car_body_acceleration_m_s2", &h.car_body_acceleration),
        ("rail_displacement_m", &h.rail_displacement),
        ("pad_force_N", &h.pad_force),
        ("flat_wheel_x_m", &h.flat_wheel_x),
        ("flat_input_m", &h.flat_input),
        ("flat_angle_rad", &h.flat_angle),
    ];
    columns.extend(
        singles
            .into_iter()
            .filter(|(_, v)| !v.is_empty())
            .map(|(n, v)| (n.to_string(), v)),
    );
    // Series shorter than the time axis (a body the vehicle lacks) are left out.
    columns.retain(|(_, v)| v.len() == h.time.len());
    let mut out = columns.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(",");
    out.push('\n');
    for i in 0..h.time.len() {
        let row: Vec<String> = columns.iter().map(|(_, v)| v[i].to_string()).collect();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_row_per_sample_and_missing_bodies_left_out() {
        let h = Histories {
            time: vec![0.0, 1e-5],
            wheel_force: vec![vec![1.0, 2.0], vec![3.0, 4.0]],
            wheelset_displacement: vec![vec![0.1, 0.2]],
            wheelset_acceleration: vec![],
            bogie_displacement: vec![],
            bogie_acceleration: vec![],
            car_body_displacement: vec![],
            car_body_acceleration: vec![],
            rail_displacement: vec![5.0, 6.0],
            pad_force: vec![],
            flat_wheel_x: vec![],
            flat_input: vec![],
            flat_angle: vec![],
        };
        let csv = histories_csv(&h);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines[0],
            "time_s,force_wheelset_1_left_N,force_wheelset_1_right_N,wheelset_1_m,rail_displacement_m"
        );
        assert_eq!(lines[2], "0.00001,2,4,0.2,6");
        assert_eq!(lines.len(), 3);
    }
}
