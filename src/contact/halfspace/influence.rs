//! Love's influence coefficients: the surface approach under a uniform pressure on a rectangle.

use std::f64::consts::PI;

/// ∬ 1/r over the rectangle [−a, a] × [−b, b], seen from the point (x, y): Love's closed form
/// F(x + a, y + b) − F(x − a, y + b) − F(x + a, y − b) + F(x − a, y − b) with
/// F(ξ, η) = ξ ln(η + r) + η ln(ξ + r), r = sqrt(ξ² + η²). Dividing by π E* gives the combined normal
/// approach of both bodies per unit pressure.
pub fn love_rectangle(x: f64, y: f64, a: f64, b: f64) -> f64 {
    love_f(x + a, y + b) - love_f(x - a, y + b) - love_f(x + a, y - b) + love_f(x - a, y - b)
}

/// F(ξ, η); a term is 0 where its factor is 0 (its limit).
fn love_f(xi: f64, eta: f64) -> f64 {
    let r = xi.hypot(eta);
    xi_log(xi, eta, r) + xi_log(eta, xi, r)
}

/// f·ln(s + r), with s + r written as f²/(r − s) for s < 0 to avoid the cancellation near the
/// negative s axis.
fn xi_log(f: f64, s: f64, r: f64) -> f64 {
    if f == 0.0 {
        return 0.0;
    }
    let sum = if s >= 0.0 { s + r } else { f * f / (r - s) };
    f * sum.ln()
}

/// The influence coefficient of an element dx × dy on one whose centre is offset by (di·dx, dj·dy),
/// m/Pa, for the combined modulus E* (Pa).
pub fn coefficient(di: i64, dj: i64, dx: f64, dy: f64, modulus: f64) -> f64 {
    love_rectangle(di as f64 * dx, dj as f64 * dy, 0.5 * dx, 0.5 * dy) / (PI * modulus)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetric_and_finite_on_the_element_and_its_edges() {
        let c = love_rectangle(0.0, 0.0, 0.2, 0.15);
        // Centre of a square a = b: 8a·ln(1 + √2) (the integral in polar form over the 8 triangles).
        let s = love_rectangle(0.0, 0.0, 0.5, 0.5);
        assert!((s - 4.0 * (1.0 + 2f64.sqrt()).ln()).abs() < 1e-14, "{s}");
        assert!(c.is_finite() && c > 0.0);
        for (x, y) in [(0.3, 0.1), (0.2, 0.0), (0.2, 0.15), (-0.7, 1.3)] {
            let v = love_rectangle(x, y, 0.2, 0.15);
            assert!(v.is_finite());
            for (sx, sy) in [(-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                assert!((love_rectangle(sx * x, sy * y, 0.2, 0.15) - v).abs() < 1e-14 * v.abs());
            }
        }
    }

    #[test]
    fn far_field_is_a_point_load() {
        // Far away the rectangle acts as a point force: area / distance.
        let (x, y) = (40.0, 30.0);
        let v = love_rectangle(x, y, 0.2, 0.15);
        let point = 4.0 * 0.2 * 0.15 / 50.0;
        assert!((v - point).abs() < 1e-4 * point, "{v} {point}");
    }
}
