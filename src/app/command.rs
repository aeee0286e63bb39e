//! What a panel asks of the app. Panels do not write into each other's state: they send a [`Command`],
//! and the app drains the queue during the frame (after the workspaces' `sync` and again after the
//! panels have drawn) and hands each command to its owner.

use super::run_request::{RunRequest, RunSetup};
use crate::io::preset::Preset;
use crate::reconstruction::pipeline::Reconstruction;
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::Arc;

#[derive(Debug, Clone)]
// A preset is large, but commands are few (a handful per user action) and moved once: boxing buys nothing.
#[allow(clippy::large_enum_variant)]
pub enum Command {
    /// Set up, start and show this run in the Dynamics tab.
    OpenRun(RunRequest),
    /// Write the Flat tab's 3D view, as it is on screen, to this PNG file.
    ExportView(PathBuf),
    /// The Dynamics tab's set-up changed; the figures that follow it (the live impact force) take it.
    RunSetupChanged(RunSetup),
    /// The Reconstruction tab's surface changed (None: cleared); the Dynamics tab can run on it.
    ReconstructionChanged(Option<Arc<Reconstruction>>),
    /// Take the flat and the dynamics of this preset.
    ApplyPreset(Preset),
}

/// The queue of commands sent this frame, in order.
#[derive(Debug, Default)]
pub struct Commands(VecDeque<Command>);

impl Commands {
    pub fn send(&mut self, command: Command) {
        self.0.push_back(command);
    }

    /// The oldest command waiting, taken off the queue.
    pub fn next(&mut self) -> Option<Command> {
        self.0.pop_front()
    }
}
