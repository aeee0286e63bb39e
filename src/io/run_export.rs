//! A run's time histories as CSV: the run's inputs as `#` lines on top (pretty JSON, see
//! [`RunInputs`]), a header, then one row per recorded sample. Forces in kN, displacements in mm,
//! accelerations in m/s², the rest SI; every column name says its unit.

use super::atomic::{WriteError, write_atomic};
use super::run_record::RunInputs;
use crate::dynamics::Histories;
use crate::units::{m_to_mm, n_to_kn};
use std::io::Write;
use std::path::Path;

/// Writes `histories` with `inputs` to `path`, atomically.
pub fn write_run_csv(path: &Path, inputs: &RunInputs, histories: &Histories) -> Result<(), WriteError> {
    write_atomic(path, |w| write_run(w, inputs, histories))
}

/// The CSV text of a run.
pub fn write_run(w: &mut dyn Write, inputs: &RunInputs, histories: &Histories) -> std::io::Result<()> {
    for line in inputs.to_json_lines() {
        writeln!(w, "# {line}")?;
    }
    let columns = columns(histories);
    let names: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
    writeln!(w, "{}", names.join(","))?;
    let mut row = String::new();
    for k in 0..histories.time.len() {
        row.clear();
        for (n, column) in columns.iter().enumerate() {
            if n > 0 {
                row.push(',');
            }
            // A column shorter than the time axis leaves its cell empty rather than shift the row.
            if let Some(&v) = column.values.get(k) {
                row.push_str(&(column.convert)(v).to_string());
            }
        }
        writeln!(w, "{row}")?;
    }
    Ok(())
}

/// The inputs recorded in the `#` lines at the top of a run's CSV.
pub fn read_run_inputs(csv: &str) -> Result<RunInputs, serde_json::Error> {
    let json: Vec<&str> = csv
        .lines()
        .map_while(|l| l.strip_prefix('#'))
        .map(|l| l.strip_prefix(' ').unwrap_or(l))
        .collect();
    serde_json::from_str(&json.join("\n"))
}

struct Column<'a> {
    name: String,
    values: &'a [f64],
    convert: fn(f64) -> f64,
}

fn column<'a>(name: impl Into<String>, values: &'a [f64], convert: fn(f64) -> f64) -> Column<'a> {
    Column {
        name: name.into(),
        values,
        convert,
    }
}

fn si(v: f64) -> f64 {
    v
}

/// The wheel of index 2·wheelset + side (0 left, 1 right), as a column name.
fn wheel_name(index: usize) -> String {
    let side = if index.is_multiple_of(2) { "left" } else { "right" };
    format!("wheelset{}_{side}", index / 2 + 1)
}

fn columns(h: &Histories) -> Vec<Column<'_>> {
    let mut c = vec![
        column("time_s", &h.time, si),
        column("flat_wheel_x_m", &h.flat_wheel_x, si),
        column("flat_angle_rad", &h.flat_angle, si),
        column("flat_input_mm", &h.flat_input, m_to_mm),
        column("contact_section_mm", &h.contact_section, m_to_mm),
    ];
    for (i, force) in h.wheel_force.iter().enumerate() {
        c.push(column(format!("{}_force_kn", wheel_name(i)), force, n_to_kn));
    }
    let bodies = [
        ("wheelset", &h.wheelset_displacement, &h.wheelset_acceleration),
        ("bogie", &h.bogie_displacement, &h.bogie_acceleration),
    ];
    for (body, displacements, accelerations) in bodies {
        for (i, (z, a)) in displacements.iter().zip(accelerations.iter()).enumerate() {
            c.push(column(format!("{body}{}_displacement_mm", i + 1), z, m_to_mm));
            c.push(column(format!("{body}{}_acceleration_m_s2", i + 1), a, si));
        }
    }
    if !h.car_body_displacement.is_empty() {
        c.push(column("car_body_displacement_mm", &h.car_body_displacement, m_to_mm));
        c.push(column("car_body_acceleration_m_s2", &h.car_body_acceleration, si));
    }
    c.push(column("rail_displacement_mm", &h.rail_displacement, m_to_mm));
    c.push(column("pad_force_kn", &h.pad_force, n_to_kn));
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::InputMode;
    use crate::io::run_record::FlatRecord;

    fn histories() -> Histories {
        let samples = |scale: f64| (0..3).map(|k| scale * (k + 1) as f64).collect::<Vec<f64>>();
        Histories {
            time: samples(1e-5),
            wheel_force: vec![samples(7e4), samples(8e4)],
            wheelset_displacement: vec![samples(1e-4)],
            wheelset_acceleration: vec![samples(2.0)],
            bogie_displacement: vec![],
            bogie_acceleration: vec![],
            car_body_displacement: vec![],
            car_body_acceleration: vec![],
            rail_displacement: samples(5e-4),
            pad_force: samples(3e4),
            flat_wheel_x: samples(0.01),
            flat_input: samples(1e-5),
            flat_approach: samples(9e-5),
            flat_angle: samples(-0.1),
            contact_section: samples(1e-3),
        }
    }

    fn inputs() -> RunInputs {
        RunInputs {
            wheelflat_version: RunInputs::this_version(),
            preset: crate::io::preset::default_dynamics(),
            flat: FlatRecord::Baseline {
                model: crate::geometry::baselines::Table1::Haversine,
            },
            input: InputMode::Trajectory,
            section_mm: 2.5,
            speed_kmh: 120.0,
        }
    }

    #[test]
    fn columns_units_and_inputs() {
        let mut text = Vec::new();
        write_run(&mut text, &inputs(), &histories()).unwrap();
        let text = String::from_utf8(text).unwrap();
        assert_eq!(read_run_inputs(&text).unwrap(), inputs(), "the inputs read back");
        let mut table = text.lines().skip_while(|l| l.starts_with('#'));
        let header: Vec<&str> = table.next().unwrap().split(',').collect();
        assert_eq!(
            header,
            [
                "time_s",
                "flat_wheel_x_m",
                "flat_angle_rad",
                "flat_input_mm",
                "contact_section_mm",
                "wheelset1_left_force_kn",
                "wheelset1_right_force_kn",
                "wheelset1_displacement_mm",
                "wheelset1_acceleration_m_s2",
                "rail_displacement_mm",
                "pad_force_kn",
            ]
        );
        let rows: Vec<Vec<f64>> = table
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 3);
        let h = histories();
        let last = &rows[2];
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        assert!(close(last[0], h.time[2]) && close(last[3], 1e3 * h.flat_input[2]));
        assert!(close(last[4], 1e3 * h.contact_section[2]));
        assert!(close(last[6], 1e-3 * h.wheel_force[1][2]) && close(last[7], 1e3 * h.wheelset_displacement[0][2]));
        assert!(close(last[8], h.wheelset_acceleration[0][2]) && close(last[10], 1e-3 * h.pad_force[2]));
    }

    #[test]
    fn written_atomically_to_a_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("forces.csv");
        write_run_csv(&path, &inputs(), &histories()).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("# {") && text.lines().count() > 5);
        let missing = dir.path().join("no/such/dir/forces.csv");
        let err = write_run_csv(&missing, &inputs(), &histories()).unwrap_err();
        assert!(err.to_string().contains("forces.csv"), "{err}");
    }
}
