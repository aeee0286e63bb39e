//! The pressure over a flat: the wheel rolled quasi-statically over the current flat under a constant
//! load on the elastic half-space (`contact::rolling`), every 1 mm, on a worker thread. The slider picks
//! one position of that roll: its pressure field as a heat map with the patch outline and the Hertz
//! ellipse of the unflatted contact, its figures, and its place on the roll's curves.

use super::super::jobs::{Worker, waker};
use super::super::session::Session;
use super::pair::pair;
use crate::contact::halfspace::{Control, Grid};
use crate::contact::hertz::ellipse;
use crate::contact::rolling::{FlatDeviation, RollPoint, RollingContact, RollingError, RollingOptions, roll};
use crate::contact::{SearchOptions, Standard, solve};
use crate::geometry::{FlatParams, FlatSurface};
use crate::units::{m_to_mm, mm_to_m};
use egui::{Color32, ColorImage, TextureHandle, TextureOptions};
use egui_plot::{Legend, Line, Plot, PlotImage, PlotPoint, VLine};
use std::collections::HashMap;
use std::f64::consts::PI;
use std::sync::Arc;

/// Rolling step of the roll, mm (the slider's step: each slider position is one solved position).
const STEP_MM: f64 = 1.0;
/// The roll starts and ends this far beyond the flat's ends, mm: more than a Hertz patch's half-length
/// at the loads of a wheel (≈ 6 mm at 70 kN), so its ends are the unflatted contact.
const BEYOND_MM: f64 = 12.0;
/// Loads the field accepts, kN.
const LOADS_KN: (f64, f64) = (1.0, 1000.0);
/// Points on the Hertz ellipse.
const ELLIPSE_POINTS: usize = 120;

/// What the roll depends on; it is computed again whenever this changes.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct RollRequest {
    pub wheel: Standard,
    pub rail: Standard,
    pub lateral_mm: f64,
    pub load_kn: f64,
    pub params: FlatParams,
}

/// Hertz's contact of the unflatted wheel: semi-axes along x (rolling) and y (lateral), and the peak
/// pressure, SI; centred at the nominal contact point (x = 0, local wheel y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzEllipse {
    pub rolling: f64,
    pub lateral: f64,
    pub p0: f64,
    pub y: f64,
}

/// The roll, ready to draw.
pub(super) struct RollView {
    pub positions_mm: Vec<f64>,
    pub points: Vec<RollPoint>,
    /// Pressure of each element at each position, MPa (grid order).
    pub fields: Vec<Vec<f32>>,
    pub grid: Grid,
    /// The largest pressure of the roll, MPa: the top of the colour scale.
    pub scale_mpa: f64,
    pub hertz: HertzEllipse,
    pub load: f64,
    /// The wheel and rail, for the Hertz line.
    pub pair: String,
}

/// The roll over the flat of `r`, every [`STEP_MM`], each position warm-started from the previous one;
/// `None` when `cancel` was set (a newer request replaced it).
fn compute(r: &RollRequest, cancel: &crate::worker::Control) -> Result<Option<RollView>, String> {
    let text = |e: &dyn std::fmt::Display| e.to_string();
    let (wheelset, track) = pair(r.wheel, r.rail, r.params.wheel_radius).map_err(|e| text(&e))?;
    let surface: Arc<FlatSurface> = Arc::new(FlatSurface::new(&r.params).map_err(|e| text(&e))?);
    let flat = || FlatDeviation::from_geometry(surface.clone());
    let reach = (m_to_mm(flat().half_length) / STEP_MM).ceil() + (BEYOND_MM / STEP_MM).ceil();
    let n = reach as i64;
    let positions_mm: Vec<f64> = (-n..=n).map(|k| k as f64 * STEP_MM).collect();
    let positions: Vec<f64> = positions_mm.iter().map(|&x| mm_to_m(x)).collect();
    let load = r.load_kn * 1e3;
    let options = RollingOptions {
        lateral: mm_to_m(r.lateral_mm),
        ..RollingOptions::default()
    };
    let pass = |contact: &mut RollingContact| -> Result<Option<Rolled>, RollingError> {
        let mut points = Vec::with_capacity(positions.len());
        let mut fields = Vec::with_capacity(positions.len());
        let mut warm: Option<Vec<f64>> = None;
        for &x in &positions {
            if cancel.is_cancelled() {
                return Ok(None);
            }
            let s = contact.solve_at(x, Control::Load(load), warm.as_deref())?;
            points.push(s.point());
            fields.push(s.solution.pressure.iter().map(|&p| (p * 1e-6) as f32).collect());
            warm = Some(s.solution.pressure);
        }
        Ok(Some((points, fields)))
    };
    let mut contact =
        RollingContact::new(&wheelset, &track, flat(), &positions, load, &options).map_err(|e| text(&e))?;
    let solved = match pass(&mut contact) {
        // The area chosen first was too small somewhere: `roll` grows it until the contact fits.
        Err(RollingError::AreaTooSmall { .. }) => {
            contact = roll(&wheelset, &track, flat(), &positions, load, &options)
                .map_err(|e| text(&e))?
                .contact;
            pass(&mut contact)
        }
        other => other,
    }
    .map_err(|e| text(&e))?;
    let Some((points, fields)) = solved else {
        return Ok(None);
    };
    let nominal = solve(&wheelset, &track, options.lateral, &SearchOptions::default()).map_err(|e| text(&e))?;
    let c = nominal.right;
    let rel_rolling = 0.5 * c.wheel_rolling_curvature;
    let rel_lateral = 0.5 * (c.wheel_lateral_curvature + c.rail_lateral_curvature);
    let (rolling, lateral, p0) =
        ellipse(rel_rolling, rel_lateral, options.elastic.contact_modulus(), load).map_err(|e| text(&e))?;
    let scale_mpa = points.iter().map(|p| p.max_pressure * 1e-6).fold(0.0, f64::max);
    Ok(Some(RollView {
        positions_mm,
        points,
        fields,
        grid: *contact.grid(),
        scale_mpa,
        hertz: HertzEllipse {
            rolling,
            lateral,
            p0,
            y: c.wheel_y,
        },
        load,
        pair: format!("{} on {}", r.wheel.name(), r.rail.name()),
    }))
}

/// The boundary of the loaded elements as closed loops through element corners, mm: every edge between
/// a loaded and an unloaded element (or the grid's border), walked with the loaded side on the left.
fn outline(grid: &Grid, field: &[f32]) -> Vec<Vec<[f64; 2]>> {
    let (nx, ny) = (grid.nx, grid.ny);
    let loaded = |i: i64, j: i64| {
        i >= 0 && j >= 0 && (i as usize) < nx && (j as usize) < ny && field[j as usize * nx + i as usize] > 0.0
    };
    let mut edges: HashMap<(i64, i64), Vec<(i64, i64)>> = HashMap::new();
    for j in 0..ny as i64 {
        for i in 0..nx as i64 {
            if !loaded(i, j) {
                continue;
            }
            let mut add = |from: (i64, i64), to: (i64, i64)| edges.entry(from).or_default().push(to);
            if !loaded(i, j - 1) {
                add((i, j), (i + 1, j));
            }
            if !loaded(i + 1, j) {
                add((i + 1, j), (i + 1, j + 1));
            }
            if !loaded(i, j + 1) {
                add((i + 1, j + 1), (i, j + 1));
            }
            if !loaded(i - 1, j) {
                add((i, j + 1), (i, j));
            }
        }
    }
    let corner = |(i, j): (i64, i64)| {
        [
            m_to_mm(grid.x0 + (i as f64 - 0.5) * grid.dx),
            m_to_mm(grid.y0 + (j as f64 - 0.5) * grid.dy),
        ]
    };
    let mut loops = Vec::new();
    while let Some(&start) = edges.keys().next() {
        let mut line = vec![corner(start)];
        let mut at = start;
        // Each corner has as many edges out as in, so the walk returns to its start.
        while let Some(next) = edges.get_mut(&at).and_then(Vec::pop) {
            if edges.get(&at).is_some_and(Vec::is_empty) {
                edges.remove(&at);
            }
            line.push(corner(next));
            at = next;
        }
        edges.remove(&at);
        loops.push(line);
    }
    loops
}

/// The colour scale: dark blue through teal and yellow to red over t ∈ [0, 1].
fn colour(t: f64) -> Color32 {
    const STOPS: [[f64; 3]; 5] = [
        [40.0, 30.0, 120.0],
        [30.0, 110.0, 200.0],
        [40.0, 180.0, 150.0],
        [240.0, 220.0, 50.0],
        [210.0, 40.0, 30.0],
    ];
    let s = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let k = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - k as f64;
    let c = |n: usize| (STOPS[k][n] + f * (STOPS[k + 1][n] - STOPS[k][n])).round() as u8;
    Color32::from_rgb(c(0), c(1), c(2))
}

/// The field as an image, top row the largest y; unloaded elements transparent.
fn field_image(grid: &Grid, field: &[f32], scale_mpa: f64) -> ColorImage {
    let (nx, ny) = (grid.nx, grid.ny);
    let mut pixels = Vec::with_capacity(nx * ny);
    for row in 0..ny {
        let j = ny - 1 - row;
        pixels.extend(field[j * nx..(j + 1) * nx].iter().map(|&p| {
            if p > 0.0 {
                colour(f64::from(p) / scale_mpa)
            } else {
                Color32::TRANSPARENT
            }
        }));
    }
    ColorImage::new([nx, ny], pixels)
}

/// The figures and pressure fields of a roll's positions.
type Rolled = (Vec<RollPoint>, Vec<Vec<f32>>);

/// Results kept for a request, or why there are none.
type Outcome = Result<Option<RollView>, String>;

/// The panel's state: the load, the position, the roll shown and the one being computed.
pub(super) struct PressurePanel {
    /// Wheel load, kN (None until the first frame sets it from the session's vehicle).
    load_kn: Option<f64>,
    position_mm: f64,
    shown: Option<(RollRequest, Result<RollView, String>)>,
    /// The request the worker computes.
    pending: Option<RollRequest>,
    worker: Worker<Outcome>,
    /// The heat map's texture and the position (and roll) it shows.
    texture: Option<(usize, u64, TextureHandle)>,
    scale: Option<TextureHandle>,
    /// Counts the rolls shown, so a texture knows which one it belongs to.
    generation: u64,
}

impl Default for PressurePanel {
    fn default() -> Self {
        Self {
            load_kn: None,
            position_mm: 0.0,
            shown: None,
            pending: None,
            worker: Worker::new("the roll over the flat"),
            texture: None,
            scale: None,
            generation: 0,
        }
    }
}

impl PressurePanel {
    /// The load, from the session's vehicle until the user sets one.
    pub fn load_kn(&mut self, session: &Session) -> f64 {
        *self
            .load_kn
            .get_or_insert_with(|| session.simulation.vehicle.static_wheel_load() * 1e-3)
    }

    pub fn busy(&self) -> bool {
        self.worker.busy()
    }

    /// Starts a roll when the request changed (cancelling one still running), and takes a finished one.
    pub fn update(&mut self, ctx: &egui::Context, request: RollRequest) {
        if let Some(result) = self.worker.poll()
            && let Some(req) = self.pending.take()
        {
            match result.and_then(|outcome| outcome) {
                Ok(Some(view)) => {
                    self.generation += 1;
                    self.shown = Some((req, Ok(view)));
                }
                Ok(None) => {}
                Err(e) => self.shown = Some((req, Err(e))),
            }
        }
        let wanted = |r: Option<&RollRequest>| r == Some(&request);
        if wanted(self.shown.as_ref().map(|s| &s.0)) || wanted(self.pending.as_ref()) {
            return;
        }
        let req = request.clone();
        self.worker.start(waker(ctx), move |control| compute(&req, control));
        self.pending = Some(request);
    }

    /// The load field (before the request is made from it).
    pub fn load_control(&mut self, ui: &mut egui::Ui, session: &Session) {
        let mut load = self.load_kn(session);
        let label = ui.label("load (kN)");
        ui.add(
            egui::DragValue::new(&mut load)
                .range(LOADS_KN.0..=LOADS_KN.1)
                .speed(0.5)
                .max_decimals(2),
        )
        .labelled_by(label.id);
        self.load_kn = Some(load);
    }

    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let view = match &self.shown {
            None => {
                ui.label("rolling the wheel over the flat…");
                return;
            }
            Some((_, Err(e))) => {
                ui.colored_label(ui.visuals().error_fg_color, e);
                return;
            }
            Some((_, Ok(v))) => v,
        };
        let (first, last) = (view.positions_mm[0], *view.positions_mm.last().unwrap_or(&0.0));
        ui.add(
            egui::Slider::new(&mut self.position_mm, first..=last)
                .text("rolling position")
                .suffix(" mm")
                .step_by(STEP_MM),
        );
        let index = (((self.position_mm - first) / STEP_MM).round().max(0.0) as usize).min(view.points.len() - 1);
        let p = &view.points[index];
        let x_mm = view.positions_mm[index];
        let h = view.hertz;
        ui.label(format!(
            "at x = {x_mm} mm: force {:.2} kN, peak pressure {:.1} MPa, patch {:.1} × {:.1} mm, area {:.1} mm², \
             {} patch{}, centre drop {:.4} mm",
            p.normal_force * 1e-3,
            p.max_pressure * 1e-6,
            m_to_mm(p.patch_length),
            m_to_mm(p.patch_width),
            p.area * 1e6,
            p.patches,
            if p.patches == 1 { "" } else { "es" },
            m_to_mm(p.centre_drop),
        ));
        ui.label(format!(
            "Hertz, unflatted {}, at {:.2} kN: semi-axes {:.2} mm (rolling) × {:.2} mm, p0 {:.1} MPa \
             (the profiles' curvatures at the nominal contact point)",
            view.pair,
            view.load * 1e-3,
            m_to_mm(h.rolling),
            m_to_mm(h.lateral),
            h.p0 * 1e-6,
        ));
        let generation = self.generation;
        let texture = match &self.texture {
            Some((i, g, t)) if *i == index && *g == generation => t.clone(),
            _ => {
                let image = field_image(&view.grid, &view.fields[index], view.scale_mpa);
                let t = ui
                    .ctx()
                    .load_texture("contact pressure", image, TextureOptions::NEAREST);
                self.texture = Some((index, generation, t.clone()));
                t
            }
        };
        let scale = self
            .scale
            .get_or_insert_with(|| {
                let pixels = (0..128).rev().map(|k| colour(k as f64 / 127.0)).collect();
                ui.ctx().load_texture(
                    "pressure scale",
                    ColorImage::new([1, 128], pixels),
                    TextureOptions::LINEAR,
                )
            })
            .clone();
        let g = &view.grid;
        let (w, hgt) = (m_to_mm(g.dx) * g.nx as f64, m_to_mm(g.dy) * g.ny as f64);
        let centre = PlotPoint::new(
            m_to_mm(g.x0 - 0.5 * g.dx) + 0.5 * w,
            m_to_mm(g.y0 - 0.5 * g.dy) + 0.5 * hgt,
        );
        let ellipse: Vec<[f64; 2]> = (0..=ELLIPSE_POINTS)
            .map(|k| {
                let t = 2.0 * PI * k as f64 / ELLIPSE_POINTS as f64;
                [m_to_mm(h.rolling * t.cos()), m_to_mm(h.y + h.lateral * t.sin())]
            })
            .collect();
        let loops = outline(g, &view.fields[index]);
        let height = ((ui.available_height() - 30.0) * 0.55).max(180.0);
        ui.horizontal(|ui| {
            let width = (ui.available_width() - 110.0).max(200.0);
            Plot::new("contact pressure")
                .width(width)
                .height(height)
                .data_aspect(1.0)
                .legend(Legend::default())
                .x_axis_label("x along the rail from the nominal contact (mm)")
                .y_axis_label("y on the wheel (mm)")
                .show(ui, |plot| {
                    plot.image(
                        PlotImage::new("pressure", texture.id(), centre, [w as f32, hgt as f32])
                            .bg_fill(Color32::TRANSPARENT),
                    );
                    for l in loops {
                        plot.line(Line::new("patch outline", l).color(Color32::WHITE).width(1.5));
                    }
                    plot.line(
                        Line::new("Hertz ellipse (unflatted)", ellipse)
                            .color(Color32::from_rgb(255, 127, 14))
                            .width(2.0)
                            .style(egui_plot::LineStyle::dashed_loose()),
                    );
                });
            let top = view.scale_mpa;
            Plot::new("pressure scale")
                .width(100.0)
                .height(height)
                .show_x(false)
                .show_axes([false, true])
                .allow_drag(false)
                .allow_zoom(false)
                .allow_scroll(false)
                .include_y(0.0)
                .include_y(top)
                .y_axis_label("pressure (MPa)")
                .show(ui, |plot| {
                    plot.image(PlotImage::new(
                        "scale",
                        scale.id(),
                        PlotPoint::new(0.5, 0.5 * top),
                        [1.0, top as f32],
                    ));
                });
        });
        let curve = |f: &dyn Fn(&RollPoint) -> f64| -> Vec<[f64; 2]> {
            view.positions_mm
                .iter()
                .zip(&view.points)
                .map(|(&x, p)| [x, f(p)])
                .collect()
        };
        let height = (ui.available_height() - 10.0).max(140.0);
        ui.columns(2, |cols| {
            Plot::new("roll centre drop")
                .height(height)
                .legend(Legend::default())
                .x_axis_label("rolling position (mm)")
                .y_axis_label("mm")
                .show(&mut cols[0], |plot| {
                    plot.line(Line::new("centre drop", curve(&|p| m_to_mm(p.centre_drop))).width(2.0));
                    plot.line(Line::new("rigid approach", curve(&|p| m_to_mm(p.approach))).width(1.5));
                    plot.vline(VLine::new("position", x_mm));
                });
            Plot::new("roll pressure")
                .height(height)
                .legend(Legend::default())
                .x_axis_label("rolling position (mm)")
                .y_axis_label("MPa / kN")
                .show(&mut cols[1], |plot| {
                    plot.line(Line::new("peak pressure (MPa)", curve(&|p| p.max_pressure * 1e-6)).width(2.0));
                    plot.line(Line::new("normal force (kN)", curve(&|p| p.normal_force * 1e-3)).width(1.5));
                    plot.line(
                        Line::new("Hertz p0 (MPa)", vec![[first, h.p0 * 1e-6], [last, h.p0 * 1e-6]])
                            .style(egui_plot::LineStyle::dashed_loose()),
                    );
                    plot.vline(VLine::new("position", x_mm));
                });
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::hertz::Elastic;

    #[test]
    fn hertz_ellipse_of_crossed_cylinders_and_a_sphere() {
        // The crossed cylinders, wheel R 460 mm on a rail crown R 300 mm at 100 kN, E* of steel
        // (G 82 GPa, ν 0.28): semi-axes 7.193 mm (rolling) × 5.411 mm, peak 1226.8 MPa (4-5 digits).
        let es = Elastic::from_shear(82e9, 0.28).contact_modulus();
        let (a, b, p0) = ellipse(0.5 / 0.46, 0.5 / 0.3, es, 100e3).unwrap();
        assert!((a / 7.193e-3 - 1.0).abs() < 2e-4, "{a}");
        assert!((b / 5.411e-3 - 1.0).abs() < 2e-4, "{b}");
        assert!((p0 / 1226.8e6 - 1.0).abs() < 2e-4, "{p0}");
        // Swapped curvatures swap the axes.
        let (a2, b2, _) = ellipse(0.5 / 0.3, 0.5 / 0.46, es, 100e3).unwrap();
        assert!((a2 - b).abs() < 1e-12 && (b2 - a).abs() < 1e-12);
        // A sphere R on a plane: a = (3PR/(4E*))^(1/3) (Johnson Eq. 4.22).
        let (r, load) = (0.05, 1000.0);
        let (a, b, _) = ellipse(0.5 / r, 0.5 / r, es, load).unwrap();
        let exact = (3.0 * load * r / (4.0 * es)).cbrt();
        assert!(
            (a / exact - 1.0).abs() < 1e-6 && (b / exact - 1.0).abs() < 1e-6,
            "{a} {b} {exact}"
        );
    }

    #[test]
    fn outline_of_an_l_and_a_separate_element() {
        // Loaded: (0,0), (1,0), (0,1) and, apart, (3,1); 1 mm elements with the first centre at 0.
        let grid = Grid::new(0.0, 0.0, 1e-3, 1e-3, 4, 2).unwrap();
        let mut field = vec![0.0f32; 8];
        for (i, j) in [(0, 0), (1, 0), (0, 1), (3, 1)] {
            field[j * 4 + i] = 1.0;
        }
        let mut loops = outline(&grid, &field);
        loops.sort_by_key(|l| l.len());
        assert_eq!(loops.len(), 2);
        // One point per element side walked, and back to the start: the single element's 4 sides, the
        // L's perimeter of 8.
        assert_eq!(loops[0].len(), 5);
        assert_eq!(loops[1].len(), 9);
        assert_eq!(loops[0].first(), loops[0].last());
        assert_eq!(loops[1].first(), loops[1].last());
        // Shoelace area of the L: 3 elements of 1 mm².
        let area: f64 = loops[1]
            .windows(2)
            .map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1])
            .sum::<f64>()
            / 2.0;
        assert!((area - 3.0).abs() < 1e-9, "{area}");
    }
}
