//! A small, fast study set-up: the single-wheelset teaching vehicle on a 16 m slab track (80 modes,
//! the default's 5 modes per metre), written as a preset file.

use std::path::{Path, PathBuf};
use wheelflat::io::preset::Preset;

pub fn small_preset(dir: &Path) -> PathBuf {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/single-wheelset.json");
    let mut preset = Preset::load(&shipped).expect("shipped preset");
    let mut track = preset.track.clone().expect("the shipped preset has a track");
    track.length = 16.0;
    track.modes = 80;
    preset.track = Some(track);
    let path = dir.join("small.json");
    preset.save(&path).expect("save the test preset");
    path
}
