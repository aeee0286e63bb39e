//! wheelflat: the parameter-driven 3D wheel flat model of Zhao, Li, Sun and Chi (Appl. Sci. 2024, 14, 5956),
//! its feasible parameter domain, the flat geometries it is compared against, the reconstruction of a flat
//! from measured roughness files, and their exports.
//!
//! Layers point one way: [`geometry`] and [`reconstruction`] (plain numerics, SI units) ← [`io`] (files)
//! ← the faces ([`cli`] and the desktop explorer, [`app`]).

#[cfg(feature = "gui")]
pub mod app;
pub mod cli;
pub mod contact;
pub mod dynamics;
pub mod files;
pub mod geometry;
pub mod io;
pub mod numerics;
pub mod reconstruction;
pub mod studies;
pub mod units;
pub mod worker;
