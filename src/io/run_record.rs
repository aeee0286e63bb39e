//! The record of one dynamics run's inputs, written with its results (JSON `inputs`, the `#` lines of
//! a time-history CSV) so that the run can be repeated exactly: the resolved preset (the flat's
//! parameters and every dynamics object), what the wheel carried, the input mode, the lateral section,
//! the speed and the wheelflat version.

use super::preset::Preset;
use crate::dynamics::InputMode;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Everything a run was made from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunInputs {
    /// The wheelflat that made the run.
    pub wheelflat_version: String,
    /// The resolved preset: the flat's parameters and the full vehicle, track, contact, solver and run,
    /// every field written out. Saved as a file, it is a preset `--preset` reads.
    pub preset: Preset,
    /// What the wheel carried.
    pub flat: FlatRecord,
    /// How the flat entered the contact.
    pub input: InputMode,
    /// Lateral offset of the section under the contact from the centre section, mm.
    pub section_mm: f64,
    pub speed_kmh: f64,
}

/// The flat of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "source", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FlatRecord {
    /// The analytical model with the preset's parameters.
    Model,
    /// A Table 1 model (`geometry::baselines::MODEL_NAMES`) made comparable to the preset's flat.
    Baseline { model: String },
    /// A depth map read from this file, on a wheel of the preset's `wheel_radius_mm`.
    Surface { file: PathBuf },
    /// The explorer's reconstructed surface (not stored in the record: export its depth map from the
    /// Reconstruction tab and repeat the run with `simulate --surface`).
    Reconstruction,
    /// A smooth wheel.
    None,
}

impl RunInputs {
    /// The version of this build, for a new record.
    pub fn this_version() -> String {
        env!("CARGO_PKG_VERSION").to_string()
    }

    /// The record as pretty JSON lines.
    pub fn to_json_lines(&self) -> Vec<String> {
        let text = serde_json::to_string_pretty(self).expect("a run record always serialises");
        text.lines().map(str::to_string).collect()
    }
}
