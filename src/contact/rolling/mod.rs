//! The flat wheel rolled quasi-statically over its rail on the elastic half-space: the undeformed gap
//! around the nominal contact point at each rolling position ([`gap`]), from any flat source
//! ([`FlatDeviation`]), and the normal contact solved on it.

pub mod flat;
pub mod gap;

pub use flat::FlatDeviation;
pub use gap::{Sections, Window, choose_window, fill_gap};
pub mod solve;
pub use solve::{Roll, RollPoint, RollingContact, RollingError, RollingOptions, RollingSolution, roll};
