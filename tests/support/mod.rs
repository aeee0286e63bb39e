//! Shared test support; each test crate uses a part of it.
#![allow(dead_code)]

pub mod cli;
pub mod explorer;
pub mod real_exports;
pub mod reconstruction_ui;
pub mod roughness;
