//! The vehicle as rigid bodies on springs and Maxwell dampers, built from [`VehicleParams`]. Each body
//! has a bounce DOF and optionally roll and pitch; a point (x, y) of a body (relative to its centre)
//! moves down by z + y·φ + x·θ.

use super::params::{GRAVITY, Side, VehicleKind, VehicleParams};

/// A rigid body of the vehicle and where its DOFs start in the vehicle's DOF vector.
#[derive(Debug, Clone)]
pub struct Body {
    pub name: String,
    pub mass: f64,
    pub roll_inertia: Option<f64>,
    pub pitch_inertia: Option<f64>,
    pub first_dof: usize,
}

impl Body {
    pub fn dofs(&self) -> usize {
        1 + self.roll_inertia.is_some() as usize + self.pitch_inertia.is_some() as usize
    }
}

/// How a point's vertical displacement depends on the vehicle's DOFs: up to three (dof, coefficient).
#[derive(Debug, Clone, Copy)]
pub struct PointMap {
    pub terms: [(usize, f64); 3],
}

impl PointMap {
    #[inline]
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.terms.iter().map(|&(i, c)| c * x[i]).sum()
    }

    /// Adds `force` (positive down) at the point to the generalised forces `q`.
    #[inline]
    pub fn apply(&self, force: f64, q: &mut [f64]) {
        for &(i, c) in &self.terms {
            q[i] += c * force;
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Element {
    /// A spring with a parallel damper.
    Kelvin { stiffness: f64, damping: f64 },
    /// A damper in series with a spring: its force F follows dF/dt = k·(v_rel − F/c).
    Maxwell { series_stiffness: f64, damping: f64 },
}

/// An element between a point of an upper body and a point of a lower body; compression (upper
/// moving down against lower) is positive.
#[derive(Debug, Clone)]
pub struct Connection {
    pub name: String,
    pub upper: PointMap,
    pub lower: PointMap,
    pub element: Element,
}

/// A wheel: the wheelset body it belongs to and its point map.
#[derive(Debug, Clone)]
pub struct Wheel {
    pub wheelset: usize,
    pub side: Side,
    /// Position along the vehicle, m, ahead of the leading wheelset (0 for it, negative behind).
    pub offset: f64,
    pub point: PointMap,
}

#[derive(Debug, Clone)]
pub struct Vehicle {
    pub bodies: Vec<Body>,
    pub connections: Vec<Connection>,
    /// Constant generalised forces: gravity and loads of parts not modelled, N (down +).
    pub loads: Vec<f64>,
    pub wheels: Vec<Wheel>,
    /// Index of the wheelset bodies, leading first.
    pub wheelset_bodies: Vec<usize>,
    pub bogie_bodies: Vec<usize>,
    pub car_body: Option<usize>,
    /// Nominal wheel radius, m (the wheels' rotation angle).
    pub wheel_radius: f64,
}

/// A vehicle as it is put together: bodies first, then the connections between them.
#[derive(Default)]
struct Builder {
    bodies: Vec<Body>,
    dofs: usize,
    connections: Vec<Connection>,
    wheelset_bodies: Vec<usize>,
    bogie_bodies: Vec<usize>,
    car_body: Option<usize>,
    /// Loads of parts not modelled, on a body, N (down +).
    extra_load: Vec<(usize, f64)>,
    /// Position of each wheelset along the vehicle, m.
    ws_offsets: Vec<f64>,
}

impl Builder {
    fn body(&mut self, name: &str, mass: f64, roll: Option<f64>, pitch: Option<f64>) -> usize {
        let b = Body {
            name: name.to_string(),
            mass,
            roll_inertia: roll,
            pitch_inertia: pitch,
            first_dof: self.dofs,
        };
        self.dofs += b.dofs();
        self.bodies.push(b);
        self.bodies.len() - 1
    }

    /// The point (x, y) of body `b` (relative to its centre).
    fn point(&self, b: usize, x: f64, y: f64) -> PointMap {
        let body = &self.bodies[b];
        let z = body.first_dof;
        let mut terms = [(z, 1.0), (z, 0.0), (z, 0.0)];
        let mut next = z + 1;
        if body.roll_inertia.is_some() {
            terms[1] = (next, y);
            next += 1;
        }
        if body.pitch_inertia.is_some() {
            terms[2] = (next, x);
        }
        PointMap { terms }
    }

    /// A spring and its damper (Maxwell: with the damper's series stiffness) side by side between `upper`
    /// and `lower`, named `spring` and `damper`.
    fn spring_and_damper(
        &mut self,
        (spring, damper): (String, String),
        upper: PointMap,
        lower: PointMap,
        stiffness: f64,
        series_stiffness: f64,
        damping: f64,
    ) {
        self.connections.push(Connection {
            name: spring,
            upper,
            lower,
            element: Element::Kelvin {
                stiffness,
                damping: 0.0,
            },
        });
        self.connections.push(Connection {
            name: damper,
            upper,
            lower,
            element: Element::Maxwell {
                series_stiffness,
                damping,
            },
        });
    }

    /// Primary suspension between a frame point above (x_frame, ±y) and the wheelset below.
    fn primary(&mut self, p: &VehicleParams, frame: usize, x_frame: f64, ws: usize) {
        for side in [Side::Left, Side::Right] {
            let y = side.sign() * p.primary_span / 2.0;
            let (upper, lower) = (self.point(frame, x_frame, y), self.point(ws, 0.0, y));
            let names = (
                format!("primary spring {:?}", side),
                format!("primary damper {:?}", side),
            );
            self.spring_and_damper(
                names,
                upper,
                lower,
                p.primary_stiffness,
                p.primary_damper_series_stiffness,
                p.primary_damping,
            );
        }
    }

    /// A wheelset body, named by its place in the vehicle.
    fn wheelset(&mut self, p: &VehicleParams) -> usize {
        let name = format!("wheelset {}", self.wheelset_bodies.len() + 1);
        let ws = self.body(&name, p.wheelset_mass, Some(p.wheelset_roll_inertia), None);
        self.wheelset_bodies.push(ws);
        ws
    }

    /// The car body on two bogies on air springs, each bogie on two wheelsets.
    fn full(&mut self, p: &VehicleParams) {
        let (lc, lw) = (p.bogie_centre_distance / 2.0, p.wheelbase / 2.0);
        let car = self.body(
            "car body",
            p.car_body_mass,
            Some(p.car_body_roll_inertia),
            Some(p.car_body_pitch_inertia),
        );
        self.car_body = Some(car);
        for (i, xb) in [lc, -lc].into_iter().enumerate() {
            let bogie = self.body(
                &format!("bogie {}", i + 1),
                p.bogie_mass,
                Some(p.bogie_roll_inertia),
                Some(p.bogie_pitch_inertia),
            );
            self.bogie_bodies.push(bogie);
            for side in [Side::Left, Side::Right] {
                let y = side.sign() * p.secondary_span / 2.0;
                let (upper, lower) = (self.point(car, xb, y), self.point(bogie, 0.0, y));
                let names = (
                    format!("air spring {} {:?}", i + 1, side),
                    format!("secondary damper {} {:?}", i + 1, side),
                );
                self.spring_and_damper(
                    names,
                    upper,
                    lower,
                    p.secondary_stiffness,
                    p.secondary_damper_series_stiffness,
                    p.secondary_damping,
                );
            }
            for xw in [lw, -lw] {
                let ws = self.wheelset(p);
                self.primary(p, bogie, xw, ws);
                self.ws_offsets.push(xb + xw);
            }
        }
    }

    /// Half a bogie frame as the sprung mass; the car body's share (a quarter of it) as a load.
    fn single_wheelset(&mut self, p: &VehicleParams) {
        let sprung = self.body("half bogie", p.bogie_mass / 2.0, Some(p.bogie_roll_inertia / 2.0), None);
        self.bogie_bodies.push(sprung);
        let ws = self.wheelset(p);
        self.primary(p, sprung, 0.0, ws);
        self.extra_load.push((sprung, GRAVITY * p.car_body_mass / 4.0));
        self.ws_offsets.push(0.0);
    }

    /// The wheelset alone, loaded with its axle load.
    fn unsprung_wheelset(&mut self, p: &VehicleParams) {
        let ws = self.wheelset(p);
        let axle_load = 2.0 * p.static_wheel_load();
        self.extra_load.push((ws, axle_load - GRAVITY * p.wheelset_mass));
        self.ws_offsets.push(0.0);
    }

    /// The vehicle: its wheels (offsets from the leading wheelset) and its constant loads.
    fn finish(self, p: &VehicleParams) -> Vehicle {
        let lead = self.ws_offsets[0];
        let mut wheels = Vec::new();
        for (i, (&ws, &x)) in self.wheelset_bodies.iter().zip(&self.ws_offsets).enumerate() {
            for side in [Side::Left, Side::Right] {
                wheels.push(Wheel {
                    wheelset: i,
                    side,
                    offset: x - lead,
                    point: self.point(ws, 0.0, side.sign() * p.contact_span / 2.0),
                });
            }
        }
        let mut loads = vec![0.0; self.dofs];
        for body in &self.bodies {
            loads[body.first_dof] += GRAVITY * body.mass;
        }
        for &(body, load) in &self.extra_load {
            loads[self.bodies[body].first_dof] += load;
        }
        Vehicle {
            bodies: self.bodies,
            connections: self.connections,
            loads,
            wheels,
            wheelset_bodies: self.wheelset_bodies,
            bogie_bodies: self.bogie_bodies,
            car_body: self.car_body,
            wheel_radius: p.wheel_radius,
        }
    }
}

impl Vehicle {
    pub fn new(p: &VehicleParams) -> Self {
        let mut b = Builder::default();
        match p.kind {
            VehicleKind::Full => b.full(p),
            VehicleKind::SingleWheelset => b.single_wheelset(p),
            VehicleKind::UnsprungWheelset => b.unsprung_wheelset(p),
        }
        b.finish(p)
    }

    pub fn dofs(&self) -> usize {
        self.loads.len()
    }

    /// Masses and inertias in DOF order.
    pub fn masses(&self) -> Vec<f64> {
        let mut m = Vec::with_capacity(self.dofs());
        for b in &self.bodies {
            m.push(b.mass);
            m.extend(b.roll_inertia);
            m.extend(b.pitch_inertia);
        }
        m
    }

    /// Bounce DOF of a body.
    pub fn bounce_dof(&self, body: usize) -> usize {
        self.bodies[body].first_dof
    }

    /// Static stiffness matrix of the suspension (springs only: Maxwell dampers carry no static force).
    pub fn static_stiffness(&self) -> nalgebra::DMatrix<f64> {
        let n = self.dofs();
        let mut k = nalgebra::DMatrix::zeros(n, n);
        for c in &self.connections {
            if let Element::Kelvin { stiffness, .. } = c.element {
                let terms: Vec<(usize, f64)> = c
                    .upper
                    .terms
                    .iter()
                    .copied()
                    .chain(c.lower.terms.iter().map(|&(i, v)| (i, -v)))
                    .collect();
                for &(i, a) in &terms {
                    for &(j, b) in &terms {
                        k[(i, j)] += stiffness * a * b;
                    }
                }
            }
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_vehicle_has_seventeen_dofs_and_eight_wheels() {
        let v = Vehicle::new(&VehicleParams::default());
        assert_eq!(v.dofs(), 3 + 2 * 3 + 4 * 2);
        assert_eq!(v.wheels.len(), 8);
        let total: f64 = v.loads.iter().sum();
        let p = VehicleParams::default();
        assert!((total - 8.0 * p.static_wheel_load()).abs() < 1e-6 * total);
        // Wheelsets 2.5 m apart in a bogie, bogie centres 17.375 m apart.
        assert!((v.wheels[2].offset + 2.5).abs() < 1e-12);
        assert!((v.wheels[4].offset + 17.375).abs() < 1e-12);
    }

    #[test]
    fn every_kind_carries_the_same_wheel_load() {
        for kind in [
            VehicleKind::Full,
            VehicleKind::SingleWheelset,
            VehicleKind::UnsprungWheelset,
        ] {
            let p = VehicleParams {
                kind,
                ..Default::default()
            };
            let v = Vehicle::new(&p);
            let total: f64 = v.loads.iter().sum();
            assert!(
                (total / v.wheels.len() as f64 / p.static_wheel_load() - 1.0).abs() < 1e-12,
                "{kind:?}"
            );
        }
    }
}
