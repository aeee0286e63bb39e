//! Presets: the shipped paper cases in a menu, and loading/saving preset files through a path field
//! (and a file dialog where one is available). Reading and writing happen on a worker; a broken or newer
//! file is reported and the current parameters stay as they are.

use super::command::Command;
use super::jobs::{Outcome, PathPurpose, pick};
use super::session::Session;
use crate::io::preset::{self, Preset};
use std::path::PathBuf;

pub struct PresetsPanel {
    builtin: Vec<Preset>,
    /// A Save to an existing file, waiting for the user to confirm it.
    overwrite: Option<PathBuf>,
}

impl Default for PresetsPanel {
    fn default() -> Self {
        Self {
            builtin: preset::builtin(),
            overwrite: None,
        }
    }
}

impl PresetsPanel {
    /// The shipped presets, for the menu bar.
    pub fn menu(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        for p in &self.builtin {
            if ui.button(&p.name).on_hover_text(&p.description).clicked() {
                session.commands.send(Command::ApplyPreset(p.clone()));
                ui.close();
            }
        }
    }

    pub fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        let label = ui.label("Preset file");
        ui.add(egui::TextEdit::singleline(&mut session.settings.preset_path).desired_width(f32::INFINITY))
            .labelled_by(label.id)
            .on_hover_text("Path of a wheelflat preset (.json). Load reads it; Save writes the current parameters.");
        ui.horizontal(|ui| {
            if ui.button("Load").clicked() {
                load(session, PathBuf::from(&session.settings.preset_path));
            }
            if ui.button("Save").clicked() {
                let path = PathBuf::from(&session.settings.preset_path);
                // A file dialog asks before replacing a file; the path field asks here.
                if path.exists() {
                    self.overwrite = Some(path);
                } else {
                    save(session, path);
                }
            }
            if session.dialogs {
                if ui.button("Open…").clicked() {
                    session.jobs.spawn("open dialog", || {
                        pick(
                            rfd::FileDialog::new()
                                .add_filter("wheelflat preset", &["json"])
                                .pick_file(),
                            PathPurpose::PresetLoad,
                        )
                    });
                }
                if ui.button("Save as…").clicked() {
                    session.jobs.spawn("save dialog", || {
                        let dialog = rfd::FileDialog::new().add_filter("wheelflat preset", &["json"]);
                        pick(dialog.set_file_name("flat.json").save_file(), PathPurpose::PresetSave)
                    });
                }
            }
        });
        if let Some(path) = self.overwrite.clone() {
            ui.horizontal_wrapped(|ui| {
                ui.colored_label(ui.visuals().warn_fg_color, format!("{} exists.", path.display()));
                if ui.button("Replace it").clicked() {
                    save(session, path);
                    self.overwrite = None;
                }
                if ui.button("Keep it").clicked() {
                    self.overwrite = None;
                }
            });
        }
    }
}

/// Takes the flat and the dynamics of `preset`; true when the flat was taken as it was (see
/// [`Session::set_params`]).
pub fn apply(session: &mut Session, preset: &Preset) -> bool {
    session.simulation = preset.simulation();
    session.set_params(preset.params())
}

pub fn load(session: &mut Session, path: PathBuf) {
    session.jobs.spawn("load preset", move || match Preset::load(&path) {
        Ok(preset) => Outcome::PresetLoaded(Box::new(preset), path),
        Err(e) => Outcome::Failed(e.to_string()),
    });
}

pub fn save(session: &mut Session, path: PathBuf) {
    let name = path
        .file_stem()
        .map_or("preset".to_string(), |s| s.to_string_lossy().into_owned());
    let preset =
        Preset::new(&name, "saved from the wheelflat explorer", &session.params).with_simulation(&session.simulation);
    session.jobs.spawn("save preset", move || match preset.save(&path) {
        Ok(()) => Outcome::Wrote(path),
        Err(e) => Outcome::Failed(e.to_string()),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::jobs::Outcome;
    use crate::dynamics::params::TrackParams;

    fn finish(session: &mut Session) -> Outcome {
        let start = std::time::Instant::now();
        loop {
            if let Some(outcome) = session.jobs.poll().pop() {
                return outcome;
            }
            assert!(start.elapsed().as_secs() < 30, "the job did not finish");
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
    }

    #[test]
    fn a_loaded_preset_saves_with_its_dynamics() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.json");
        let mut sim = crate::dynamics::Simulation {
            track: TrackParams::ballasted(),
            ..Default::default()
        };
        sim.solver.dt = 1.25e-5;
        sim.run.flat_wheelset = 2;
        let original = preset::builtin()[3].clone().with_simulation(&sim);
        let mut session = Session::new(None);
        assert!(apply(&mut session, &original));
        save(&mut session, path.clone());
        assert!(matches!(finish(&mut session), Outcome::Wrote(_)));
        let saved = Preset::load(&path).unwrap();
        assert_eq!(saved.simulation(), sim);
        assert_eq!(saved.params(), original.params());
        // And back: loading what was saved gives the same session.
        let mut again = Session::new(None);
        load(&mut again, path);
        let Outcome::PresetLoaded(loaded, _) = finish(&mut again) else {
            panic!("the saved preset loads")
        };
        assert_eq!(*loaded, saved);
    }
}
