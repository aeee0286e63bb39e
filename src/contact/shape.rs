//! Profiles as their standards define them: a chain of straight lines, circular arcs and polynomials,
//! each valid over an interval of y, in millimetres (the units the definitions are written in).
//!
//! [`Chain`] builds a C1 profile from radii and approximate centres: each new element is placed tangent
//! to the previous one (arc to arc on the line of centres, arc to line at the foot of the perpendicular),
//! so the tangency points are solved rather than copied. Two straight lines that meet in a corner are
//! joined by a blending arc of a stated radius.

/// One element of a profile z(y).
#[derive(Debug, Clone, PartialEq)]
pub enum Element {
    /// z = cz + s·sqrt(r² − (y − cy)²) with s = +1 (`upper`, the arc bulges toward +z) or −1.
    Arc { cy: f64, cz: f64, r: f64, upper: bool },
    /// z = z0 + slope·(y − y0).
    Line { y0: f64, z0: f64, slope: f64 },
    /// z = Σ c[k]·y^k.
    Poly { c: Vec<f64> },
}

impl Element {
    /// (z, dz/dy, d²z/dy²) at y.
    pub fn eval(&self, y: f64) -> (f64, f64, f64) {
        match self {
            Element::Arc { cy, cz, r, upper } => {
                let u = y - cy;
                let w = (r * r - u * u).max(1e-30).sqrt();
                let s = if *upper { 1.0 } else { -1.0 };
                (cz + s * w, -s * u / w, -s * r * r / (w * w * w))
            }
            Element::Line { y0, z0, slope } => (z0 + slope * (y - y0), *slope, 0.0),
            Element::Poly { c } => {
                let (mut z, mut d1, mut d2) = (0.0, 0.0, 0.0);
                // Horner's scheme carrying the first two derivatives.
                for &ck in c.iter().rev() {
                    d2 = d2 * y + 2.0 * d1;
                    d1 = d1 * y + z;
                    z = z * y + ck;
                }
                (z, d1, d2)
            }
        }
    }

    /// The same element mirrored about y = 0.
    fn mirrored(&self) -> Element {
        match self {
            Element::Arc { cy, cz, r, upper } => Element::Arc {
                cy: -cy,
                cz: *cz,
                r: *r,
                upper: *upper,
            },
            Element::Line { y0, z0, slope } => Element::Line {
                y0: -y0,
                z0: *z0,
                slope: -slope,
            },
            Element::Poly { c } => Element::Poly {
                c: c.iter()
                    .enumerate()
                    .map(|(k, &ck)| if k % 2 == 1 { -ck } else { ck })
                    .collect(),
            },
        }
    }
}

/// An element over [start, end].
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    pub element: Element,
    pub start: f64,
    pub end: f64,
}

/// A piecewise profile, pieces in increasing y, each starting where the previous one ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    pub pieces: Vec<Piece>,
}

/// The largest value and slope jumps over a shape's joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointJumps {
    /// |Δz|, in the shape's units.
    pub value: f64,
    /// |Δ(angle of the tangent)|, rad: angles, not slopes, so steep joints are measured fairly.
    pub slope_angle: f64,
    /// y of the worst slope joint.
    pub at: f64,
}

impl Shape {
    pub fn start(&self) -> f64 {
        self.pieces[0].start
    }

    pub fn end(&self) -> f64 {
        self.pieces[self.pieces.len() - 1].end
    }

    /// (z, z', z'') at y, clamped to the shape's range.
    pub fn eval(&self, y: f64) -> (f64, f64, f64) {
        let y = y.clamp(self.start(), self.end());
        let piece = self
            .pieces
            .iter()
            .find(|p| y <= p.end)
            .unwrap_or(&self.pieces[self.pieces.len() - 1]);
        piece.element.eval(y)
    }

    /// Joint continuity: each piece's end against the next one's start.
    pub fn joint_jumps(&self) -> JointJumps {
        let mut worst = JointJumps {
            value: 0.0,
            slope_angle: 0.0,
            at: f64::NAN,
        };
        for pair in self.pieces.windows(2) {
            let (za, da, _) = pair[0].element.eval(pair[0].end);
            let (zb, db, _) = pair[1].element.eval(pair[1].start);
            worst.value = worst
                .value
                .max((za - zb).abs())
                .max((pair[0].end - pair[1].start).abs());
            let angle = (da.atan() - db.atan()).abs();
            if angle > worst.slope_angle || worst.at.is_nan() {
                worst.slope_angle = worst.slope_angle.max(angle);
                worst.at = pair[0].end;
            }
        }
        worst
    }

    /// The shape for y ≥ 0 mirrored to y < 0 (rail heads are symmetric); `self` must start at y = 0.
    pub fn mirrored_to_both_sides(&self) -> Shape {
        let mut pieces: Vec<Piece> = self
            .pieces
            .iter()
            .rev()
            .map(|p| Piece {
                element: p.element.mirrored(),
                start: -p.end,
                end: -p.start,
            })
            .collect();
        pieces.extend(self.pieces.iter().cloned());
        Shape { pieces }
    }
}

/// Builds a C1 chain of elements from left to right.
pub struct Chain {
    done: Vec<Piece>,
    current: Element,
    start: f64,
}

impl Chain {
    /// Starts with `element` at y = `start`.
    pub fn new(element: Element, start: f64) -> Self {
        Self {
            done: Vec::new(),
            current: element,
            start,
        }
    }

    fn close(&mut self, end: f64, next: Element) {
        let element = std::mem::replace(&mut self.current, next);
        self.done.push(Piece {
            element,
            start: self.start,
            end,
        });
        self.start = end;
    }

    /// The current element.
    pub fn current(&self) -> &Element {
        &self.current
    }

    /// The current element as a line when it is one; a polynomial is replaced by its tangent at the
    /// current start (chains normally hold lines and arcs only).
    fn as_line(&self) -> Option<(f64, f64, f64)> {
        match &self.current {
            Element::Line { y0, z0, slope } => Some((*y0, *z0, *slope)),
            Element::Poly { .. } => {
                let (z, d, _) = self.current.eval(self.start);
                Some((self.start, z, d))
            }
            Element::Arc { .. } => None,
        }
    }

    /// Next an arc of radius `r` tangent to the current element, its centre as near `approx` as
    /// tangency allows: on the ray from the previous centre through `approx` after an arc; after a
    /// line, on the parallel at distance r, at the point nearest `approx` moved `shift` along the line.
    pub fn arc(mut self, r: f64, upper: bool, approx: (f64, f64), shift: f64) -> Self {
        if let Some((y0, z0, slope)) = self.as_line() {
            let k = 1.0 / (1.0 + slope * slope).sqrt();
            let (ny, nz) = (-slope * k, k);
            let (ty, tz) = (k, slope * k);
            // An upper arc (z = cz + w ≥ cz) has its centre on the −z side of the line.
            let off = if upper { -r } else { r };
            let (oy, oz) = (y0 + off * ny, z0 + off * nz);
            let along = (approx.0 - oy) * ty + (approx.1 - oz) * tz + shift;
            let (cy, cz) = (oy + along * ty, oz + along * tz);
            self.close(cy - off * ny, Element::Arc { cy, cz, r, upper });
            return self;
        }
        let Element::Arc {
            cy: py,
            cz: pz,
            r: r0,
            upper: upper0,
        } = self.current.clone()
        else {
            return self;
        };
        let (dy, dz) = (approx.0 - py, approx.1 - pz);
        let n = dy.hypot(dz);
        let (uy, uz) = (dy / n, dz / n);
        // Same bulge: one circle inside the other, touching where the ray from the larger centre
        // through the smaller one leaves the larger circle. Opposite bulge: circles touch outside.
        let (dist, touch_y) = if upper == upper0 {
            let d = (r0 - r).abs();
            let (cy, _) = (py + d * uy, pz + d * uz);
            (d, if r0 >= r { py + r0 * uy } else { cy - r * uy })
        } else {
            (r0 + r, py + r0 * uy)
        };
        let (cy, cz) = (py + dist * uy, pz + dist * uz);
        self.close(touch_y, Element::Arc { cy, cz, r, upper });
        self
    }

    /// Next a straight line of `slope` tangent to the current arc (after a line: a sharp corner at the
    /// current start, which the joint check reports).
    pub fn line(mut self, slope: f64) -> Self {
        let Element::Arc { cy, cz, r, upper } = self.current.clone() else {
            let start = self.start;
            return self.line_after_corner(start, slope, 0.0);
        };
        let s = if upper { 1.0 } else { -1.0 };
        let k = 1.0 / (1.0 + slope * slope).sqrt();
        // Where the arc's slope −s·u/w equals `slope`.
        let (py, pz) = (cy - s * slope * r * k, cz + s * r * k);
        self.close(py, Element::Line { y0: py, z0: pz, slope });
        self
    }

    /// Next a straight line of `slope` starting from the current line at y = `corner`, the corner
    /// rounded by an arc of radius `blend`.
    pub fn line_after_corner(mut self, corner: f64, slope: f64, blend: f64) -> Self {
        let Some((y0, z0, s0)) = self.as_line() else {
            return self.line(slope);
        };
        let zc = z0 + s0 * (corner - y0);
        let (a0, a1) = (s0.atan(), slope.atan());
        let upper = a1 < a0;
        // Tangent length from the corner to each tangency point.
        let t = blend * ((a1 - a0).abs() / 2.0).tan();
        let p0 = (corner - t * a0.cos(), zc - t * a0.sin());
        let p1 = (corner + t * a1.cos(), zc + t * a1.sin());
        let sgn = if upper { -1.0 } else { 1.0 };
        let (ny, nz) = (-a0.sin(), a0.cos());
        let centre = (p0.0 + sgn * blend * ny, p0.1 + sgn * blend * nz);
        self.close(
            p0.0,
            Element::Arc {
                cy: centre.0,
                cz: centre.1,
                r: blend,
                upper,
            },
        );
        self.close(
            p1.0,
            Element::Line {
                y0: p1.0,
                z0: p1.1,
                slope,
            },
        );
        self
    }

    /// Ends the chain at y = `end`.
    pub fn finish(mut self, end: f64) -> Shape {
        let last = self.current.clone();
        self.close(end, last);
        Shape { pieces: self.done }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomial_derivatives_match_difference_quotients() {
        let e = Element::Poly {
            c: vec![1.0, -2.0, 0.5, 0.1, -0.01],
        };
        let (z, d1, d2) = e.eval(1.3);
        let f = |y: f64| e.eval(y).0;
        let h = 1e-4;
        assert!((z - (1.0 - 2.6 + 0.5 * 1.69 + 0.1 * 2.197 - 0.01 * 2.8561)).abs() < 1e-12);
        assert!((d1 - (f(1.3 + h) - f(1.3 - h)) / (2.0 * h)).abs() < 1e-7);
        assert!((d2 - (f(1.3 + h) - 2.0 * z + f(1.3 - h)) / (h * h)).abs() < 1e-4);
    }

    #[test]
    fn chain_of_arcs_and_lines_is_c1() {
        let shape = Chain::new(
            Element::Arc {
                cy: 0.0,
                cz: -300.0,
                r: 300.0,
                upper: true,
            },
            0.0,
        )
        .arc(80.0, true, (7.3, -80.12), 0.0)
        .arc(13.0, true, (22.42, -14.85), 0.0)
        .line(-20.0)
        .finish(36.0);
        let j = shape.joint_jumps();
        assert!(j.value < 1e-9 && j.slope_angle < 1e-9, "{j:?}");
        // Concave arc after a line, then a corner blend between two lines.
        let shape = Chain::new(
            Element::Line {
                y0: -10.0,
                z0: 5.0,
                slope: -1.0,
            },
            -10.0,
        )
        .arc(20.0, false, (5.0, 15.0), 0.0)
        .line(-0.025)
        .line_after_corner(30.0, -1.0 / 15.0, 50.0)
        .finish(60.0);
        let j = shape.joint_jumps();
        assert!(j.value < 1e-9 && j.slope_angle < 1e-9, "{j:?}");
    }

    #[test]
    fn a_corner_shows_as_a_slope_jump() {
        let shape = Shape {
            pieces: vec![
                Piece {
                    element: Element::Line {
                        y0: 0.0,
                        z0: 0.0,
                        slope: 0.0,
                    },
                    start: -1.0,
                    end: 0.0,
                },
                Piece {
                    element: Element::Line {
                        y0: 0.0,
                        z0: 0.0,
                        slope: 1.0,
                    },
                    start: 0.0,
                    end: 1.0,
                },
            ],
        };
        let j = shape.joint_jumps();
        assert!((j.slope_angle - std::f64::consts::FRAC_PI_4).abs() < 1e-12, "{j:?}");
    }
}
