//! Zhai's explicit two-step integration method (W. Zhai, "Two simple fast integration methods for
//! large-scale dynamic problems in engineering", Int. J. Numer. Meth. Engng 39, 1996), generic over the
//! system it advances:
//!
//! X(n+1) = X(n) + V(n)·Δt + (1/2 + ψ)·A(n)·Δt² − ψ·A(n−1)·Δt²
//! V(n+1) = V(n) + (1 + φ)·A(n)·Δt − φ·A(n−1)·Δt
//!
//! with ψ = φ = 0 on the first step (no A(−1) yet). Accelerations come from the state at step n only, so a
//! step needs no solve; the mass matrix is diagonal inside the system. This is the predictor alone, with
//! no Newmark corrector.

/// A mechanical system the integrator advances: second-order DOFs with accelerations from the state.
pub trait System {
    fn dofs(&self) -> usize;
    /// Accelerations at time `t` for displacements `x` and velocities `v`, written to `a`.
    fn accelerations(&mut self, t: f64, x: &[f64], v: &[f64], a: &mut [f64]);
    /// Called once a step is complete, with the step length and the state the step started from
    /// (internal first-order variables, such as Maxwell damper forces, advance here).
    fn after_step(&mut self, _dt: f64, _x: &[f64], _v: &[f64]) {}
}

/// The integrator's state: X, V and the last two accelerations.
#[derive(Debug, Clone)]
pub struct Zhai {
    pub psi: f64,
    pub phi: f64,
    pub dt: f64,
    pub t: f64,
    pub x: Vec<f64>,
    pub v: Vec<f64>,
    /// A(n) of the last step taken.
    pub a: Vec<f64>,
    a_prev: Vec<f64>,
    steps: usize,
    x_old: Vec<f64>,
    v_old: Vec<f64>,
}

impl Zhai {
    pub fn new(psi: f64, phi: f64, dt: f64, x0: Vec<f64>, v0: Vec<f64>) -> Self {
        let n = x0.len();
        assert_eq!(v0.len(), n, "displacements and velocities differ in length");
        Self {
            psi,
            phi,
            dt,
            t: 0.0,
            x: x0,
            v: v0,
            a: vec![0.0; n],
            a_prev: vec![0.0; n],
            steps: 0,
            x_old: vec![0.0; n],
            v_old: vec![0.0; n],
        }
    }

    /// Steps taken so far.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Displacements and velocities at the start of the last step (the state its A(n) belongs to).
    pub fn start_state(&self) -> (&[f64], &[f64]) {
        (&self.x_old, &self.v_old)
    }

    /// Advances the state by one step.
    pub fn step(&mut self, system: &mut impl System) {
        std::mem::swap(&mut self.a, &mut self.a_prev);
        system.accelerations(self.t, &self.x, &self.v, &mut self.a);
        let (psi, phi) = if self.steps == 0 {
            (0.0, 0.0)
        } else {
            (self.psi, self.phi)
        };
        let h = self.dt;
        let h2 = h * h;
        let (ca, cp) = ((0.5 + psi) * h2, psi * h2);
        let (va, vp) = ((1.0 + phi) * h, phi * h);
        self.x_old.copy_from_slice(&self.x);
        self.v_old.copy_from_slice(&self.v);
        for i in 0..self.x.len() {
            let (a, ap) = (self.a[i], self.a_prev[i]);
            self.x[i] += self.v[i] * h + ca * a - cp * ap;
            self.v[i] += va * a - vp * ap;
        }
        system.after_step(h, &self.x_old, &self.v_old);
        self.t += h;
        self.steps += 1;
    }
}

/// Spectral radius of the method's amplification matrix for an undamped oscillator at Ω = ω·Δt.
/// State (X(n), V(n)·Δt, A(n−1)·Δt²); A(n) = −Ω²·X(n) in those units.
pub fn spectral_radius(omega_dt: f64, psi: f64, phi: f64) -> f64 {
    let w2 = omega_dt * omega_dt;
    let m = nalgebra::Matrix3::new(
        1.0 - (0.5 + psi) * w2,
        1.0,
        -psi,
        -(1.0 + phi) * w2,
        1.0,
        -phi,
        -w2,
        0.0,
        0.0,
    );
    m.complex_eigenvalues().iter().map(|z| z.norm()).fold(0.0, f64::max)
}

/// The largest Ω = ω·Δt at which the method is stable for an undamped oscillator (2 for ψ = φ = 1/2,
/// as for the central difference method), found by bisection on the spectral radius.
pub fn stability_limit(psi: f64, phi: f64) -> f64 {
    let stable = |w: f64| spectral_radius(w, psi, phi) <= 1.0 + 1e-9;
    let (mut lo, mut hi) = (1e-3, 4.0);
    if !stable(lo) {
        return 0.0;
    }
    if stable(hi) {
        return hi;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if stable(mid) { lo = mid } else { hi = mid }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;

    /// m·ẍ + c·ẋ + k·x = 0.
    struct Oscillator {
        omega: f64,
        zeta: f64,
    }

    impl System for Oscillator {
        fn dofs(&self) -> usize {
            1
        }
        fn accelerations(&mut self, _t: f64, x: &[f64], v: &[f64], a: &mut [f64]) {
            a[0] = -self.omega * self.omega * x[0] - 2.0 * self.zeta * self.omega * v[0];
        }
    }

    fn run(omega: f64, zeta: f64, dt: f64, t_end: f64) -> Zhai {
        let mut system = Oscillator { omega, zeta };
        let mut z = Zhai::new(0.5, 0.5, dt, vec![1.0], vec![0.0]);
        while z.t < t_end - 0.5 * dt {
            z.step(&mut system);
        }
        z
    }

    #[test]
    fn oscillator_follows_its_exact_solution_with_second_order_error() {
        let (omega, zeta): (f64, f64) = (2.0 * std::f64::consts::PI * 10.0, 0.05);
        let exact = |t: f64| {
            let wd = omega * (1.0 - zeta * zeta).sqrt();
            (-zeta * omega * t).exp() * ((wd * t).cos() + zeta * omega / wd * (wd * t).sin())
        };
        let err = |dt: f64| {
            let z = run(omega, zeta, dt, 0.5);
            (z.x[0] - exact(z.t)).abs()
        };
        let (coarse, fine) = (err(1e-3), err(5e-4));
        assert!(coarse < 2e-2, "error {coarse}");
        let order = (coarse / fine).log2();
        assert!((1.7..2.3).contains(&order), "observed order {order}");
    }

    #[test]
    fn stability_limit_is_two_for_the_papers_parameters() {
        let limit = stability_limit(0.5, 0.5);
        assert!((limit - 2.0).abs() < 1e-6, "{limit}");
        let omega = 1000.0;
        let below = run(omega, 0.0, 0.995 * limit / omega, 2.0);
        assert!(
            below.x[0].abs() < 1.5 && below.x[0].is_finite(),
            "stable below the limit"
        );
        let above = run(omega, 0.0, 1.02 * limit / omega, 2.0);
        assert!(
            above.x[0].is_nan() || above.x[0].abs() >= 1e3,
            "grows above the limit: {}",
            above.x[0]
        );
    }
}
