//! A tab of the central area. A new capability adds one [`Workspace`] in a new file and one line in
//! `WheelflatApp::new`.

use super::command::Command;
use super::session::Session;
use std::any::Any;

pub trait Workspace: Any {
    fn title(&self) -> &'static str;
    fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session);
    /// Runs every frame for every workspace, shown or not, before the active one draws: follows what it
    /// takes from the session and sends what the other tabs need from it as commands.
    fn sync(&mut self, _ctx: &egui::Context, _session: &mut Session) {}
    /// Takes a command addressed to this workspace; true when it took it, which brings it forward.
    fn handle(&mut self, _ctx: &egui::Context, _session: &mut Session, _command: &Command) -> bool {
        false
    }
    /// Where this workspace drew the 3D view that exports, when it drew one the last time it drew.
    fn view_rect(&self) -> Option<egui::Rect> {
        None
    }
    /// Files dropped on the window; a workspace that takes them returns true and is brought forward.
    fn take_files(&mut self, _ctx: &egui::Context, _paths: &[std::path::PathBuf]) -> bool {
        false
    }
}
