//! Unit conversions at the edges (CLI, files, UI). The library works in SI units only.

/// Metres per millimetre.
pub const M_PER_MM: f64 = 1e-3;

/// Millimetres to metres.
pub fn mm_to_m(mm: f64) -> f64 {
    mm * M_PER_MM
}

/// Metres to millimetres.
pub fn m_to_mm(m: f64) -> f64 {
    m / M_PER_MM
}

/// Kilometres per hour to metres per second.
pub const fn kmh_to_mps(kmh: f64) -> f64 {
    kmh / 3.6
}

/// Metres per second to kilometres per hour.
pub const fn mps_to_kmh(mps: f64) -> f64 {
    mps * 3.6
}

/// Newtons to kilonewtons.
pub fn n_to_kn(n: f64) -> f64 {
    n * 1e-3
}

/// Kilonewtons to newtons.
pub fn kn_to_n(kn: f64) -> f64 {
    kn * 1e3
}

/// Seconds to milliseconds.
pub fn s_to_ms(s: f64) -> f64 {
    s * 1e3
}

/// Radians to milliradians.
pub fn rad_to_mrad(rad: f64) -> f64 {
    rad * 1e3
}

/// Seconds to microseconds.
pub fn s_to_us(s: f64) -> f64 {
    s * 1e6
}

/// Microseconds to seconds.
pub fn us_to_s(us: f64) -> f64 {
    // Division keeps round values exact (20 µs is 2e-5 s, not 1.9999999999999998e-5).
    us / 1e6
}

/// Milliseconds to seconds.
pub fn ms_to_s(ms: f64) -> f64 {
    ms / 1e3
}
