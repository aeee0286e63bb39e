//! The flat's geometry: parameters and stages, the centre section, the 3D surface, the feasible domain,
//! the Table 1 models it is compared with, and the triangle mesh.

pub mod baselines;
pub mod domain;
pub mod grid_search;
pub mod mesh;
pub mod params;
pub mod section;
pub mod surface;

pub use domain::{Domain, GammaBounds, Margins, Violation, gamma_bounds, is_feasible};
pub use params::{FlatDims, FlatParams, ParamError, Parameter, Stage};
pub use surface::{FlatSurface, Section};

/// A flat as a radius deviation over the tread: the analytical model or a reconstructed surface. The
/// mesh (and the dynamics) work on this, so either kind of flat can be used anywhere.
pub trait FlatGeometry {
    /// Radius deviation at (x, y), m: how deep the tread lies inside the unworn rolling circle.
    fn deviation(&self, x: f64, y: f64) -> f64;
    /// Half-length along x of the region where the deviation can be non-zero, m.
    fn half_length(&self) -> f64;
    /// Half-width along y of that region, m.
    fn half_width(&self) -> f64;
    /// Nominal rolling radius of the wheel, m.
    fn wheel_radius(&self) -> f64;
}

impl FlatGeometry for FlatSurface {
    fn deviation(&self, x: f64, y: f64) -> f64 {
        FlatSurface::deviation(self, x, y)
    }
    fn half_length(&self) -> f64 {
        FlatSurface::half_length(self)
    }
    fn half_width(&self) -> f64 {
        FlatSurface::half_width(self)
    }
    fn wheel_radius(&self) -> f64 {
        self.dims().wheel_radius
    }
}
