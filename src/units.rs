//! Unit conversions at the edges (CLI, files, UI). The library works in SI units only.

/// Metres per millimetre.
pub const M_PER_MM: f64 = 1e-3;
/// Metres per micrometre.
pub const M_PER_UM: f64 = 1e-6;
/// Cubic metres per cubic millimetre.
pub const M3_PER_MM3: f64 = 1e-9;

/// Millimetres to metres.
pub fn mm_to_m(mm: f64) -> f64 {
    mm * M_PER_MM
}

/// Metres to millimetres.
pub fn m_to_mm(m: f64) -> f64 {
    m / M_PER_MM
}

/// Micrometres to metres.
pub fn um_to_m(um: f64) -> f64 {
    um * M_PER_UM
}

/// Metres to micrometres.
pub fn m_to_um(m: f64) -> f64 {
    m / M_PER_UM
}

/// Cubic metres to cubic millimetres.
pub fn m3_to_mm3(m3: f64) -> f64 {
    m3 / M3_PER_MM3
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_invert_and_scale() {
        assert_eq!(m_to_mm(0.6e-3), 0.6);
        assert_eq!(m_to_um(17e-6), 17.0);
        assert_eq!(um_to_m(363.0), 363e-6);
        assert!((m3_to_mm3(2.5e-9) - 2.5).abs() < 1e-12);
        for x in [1e-7, 0.363e-3, 2.9] {
            assert!((mm_to_m(m_to_mm(x)) - x).abs() <= 1e-18 * x.max(1.0));
            assert!((um_to_m(m_to_um(x)) - x).abs() <= 1e-15 * x);
        }
    }
}
