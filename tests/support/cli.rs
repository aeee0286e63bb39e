//! Running the wheelflat binary as scripts do.

use std::process::{Command, Output};

pub fn wheelflat(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wheelflat"))
        .args(args)
        .output()
        .expect("run wheelflat")
}

/// The JSON a successful run prints.
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = wheelflat(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}
