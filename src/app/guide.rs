//! The model guide, for teaching: the three wear stages, each parameter and the two boundaries of the
//! feasible domain, with the equations and the current values.

use super::session::Session;
use super::workspace::Workspace;
use crate::geometry::domain::{self, margins};
use crate::units::m_to_mm;
use egui::RichText;

#[derive(Default)]
pub struct GuideWorkspace;

impl Workspace for GuideWorkspace {
    fn title(&self) -> &'static str {
        "Model guide"
    }

    fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        let dims = *session.model.dims();
        let p = session.params;
        let stage = session.model.surface.stage();
        let mm = |m: f64| format!("{:.3} mm", m_to_mm(m));
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.heading("How the flat is modelled");
            ui.label(
                "A flat forms when a locked wheel slides: the rail head grinds a patch off the tread. Seen from \
                 the side the new patch is a shallow crown; in rolling its sharp ends are hammered round, the \
                 flat grows longer, and finally it is rounded to the centre. Four numbers follow it through \
                 these three stages (Zhao et al., Appl. Sci. 2024, 14, 5956).",
            );
            ui.add_space(6.0);
            section(ui, "Stage I — new flat (β = 1, γ = 0)",
                "A semi-ellipsoidal crown F_I(x, y) = c·sqrt(1 − x²/a² − y²/b²) + d0 (Eq. 1) with a = L0/2, b = Lw/2, \
                 c = d − d0. On the centre section it meets the rolling circle r(x) = Rw − sqrt(Rw² − x²) at the \
                 two corners x = ±L0/2, where the wheel pivots and the impact starts.");
            section(ui, "Stage II — edge-worn flat ((β − 1)/2 < γ < β/2)",
                "The ends are worn round: over a length l = γ·L0 at each end the surface is a cubic g(x) with the \
                 value and slope of the rolling circle at x1 = −L/2 and of the crown at x2 = −L/2 + l (Eq. 6). \
                 The flat grows to L = β·L0 without getting deeper or wider.");
            section(ui, "Stage III — completely worn flat (γ = β/2)",
                "The two cubics meet at the centre with zero slope; no crown is left and the flat is smooth.");
            ui.add_space(6.0);
            ui.heading("Parameters, now");
            egui::Grid::new("guide parameters").num_columns(3).striped(true).show(ui, |ui| {
                let mut row = |sym: &str, value: String, meaning: &str| {
                    ui.label(RichText::new(sym).strong());
                    ui.label(value);
                    ui.label(meaning);
                    ui.end_row();
                };
                row("d", mm(p.depth), "depth below the unworn rolling circle");
                row("α", format!("{}", p.alpha), "depth coefficient d/d0; d0 = d/α is where the crown meets the circle");
                row("β", format!("{:.4}", p.beta), "length coefficient L/L0");
                row("γ", format!("{:.4}", p.gamma), "worn coefficient l/L0");
                row("Rw", mm(p.wheel_radius), "rolling radius of the wheel");
                row("Rr", mm(p.rail_radius), "curvature radius of the rail head (sets the width)");
                row("d0", mm(dims.nominal_depth), "d/α");
                row("L0", mm(dims.new_length()), "2·sqrt(2·Rw·d0 − d0²), Eq. 2");
                row("Lw", mm(dims.width()), "2·sqrt(2·Rr·d − d²), Eq. 3");
                row("L0/Lw", format!("{:.4}", dims.aspect_ratio()), &format!("Eq. 4; ≈ sqrt(Rw/(α·Rr)) = {:.4}, Eq. 5", dims.aspect_ratio_approx()));
                row("stage", stage.numeral().to_string(), stage.explanation());
                if let Some(g) = session.model.surface.centre().worn {
                    let [a1, a2, a3, a4] = g.power_coefficients();
                    row(
                        "g(x)",
                        format!("{a1:.4e}·x³ + {a2:.4e}·x² + {a3:.4e}·x + {a4:.4e}"),
                        &format!(
                            "the leading worn cubic of Eq. 8 (x in m) on [{:.2}, {:.2}] mm",
                            m_to_mm(g.start),
                            m_to_mm(g.end())
                        ),
                    );
                }
            });
            ui.add_space(6.0);
            ui.heading("The feasible domain");
            ui.label(
                "Wear only removes material (Eq. 13): each cubic must lie on or inside the rolling circle \
                 (g ≥ r) and on or inside the crown where the crown exists (g ≥ F_I).",
            );
            ui.label("• Lower boundary γ_L(β): below it the cubic bulges outside the rolling circle near x1 — error type E.");
            ui.label("• Upper boundary γ_U(β): above it the cubic bulges outside the crown near x2 — error type B.");
            ui.label("• From β_C on, γ_U = β/2: the completely worn flat becomes reachable (Eq. 14).");
            let bounds = domain::gamma_bounds(&dims, p.beta);
            let m = margins(&dims, p.beta, p.gamma);
            egui::Grid::new("guide domain").num_columns(2).striped(true).show(ui, |ui| {
                let band = bounds.map_or("none".into(), |b| format!("{:.4} … {:.4}", b.lower, b.upper));
                ui.label(format!("γ_L … γ_U at β = {:.4}", p.beta));
                ui.label(band);
                ui.end_row();
                ui.label("β_C");
                ui.label(session.model.domain.critical_beta.map_or("none".into(), |b| format!("{b:.4}")));
                ui.end_row();
                ui.label("type E margin (≥ 0 when met)");
                ui.label(fmt_margin(m.rolling));
                ui.end_row();
                ui.label("type B margin (≥ 0 when met)");
                ui.label(fmt_margin(m.crown));
                ui.end_row();
            });
            ui.label(
                RichText::new(
                    "Margins: min of (g − r)/(d·t²) and (g − F_I)/(d·(1 − t)²) over the worn region, t = (x − x1)/(x2 − x1).",
                )
                .small(),
            );
            ui.add_space(6.0);
            ui.heading("Across the tread");
            ui.label(
                "Each lateral section y is the centre section scaled: depth by λ = 1 − y²/b², length by sqrt(λ) \
                 (the factor of Eq. 10). The surface is continuous, its depth falls to zero at the footprint's \
                 edge, and every section meets Eq. 13 exactly when the centre section does.",
            );
        });
    }
}

fn section(ui: &mut egui::Ui, title: &str, text: &str) {
    ui.label(RichText::new(title).strong());
    ui.label(text);
    ui.add_space(4.0);
}

fn fmt_margin(m: f64) -> String {
    if m.is_infinite() {
        "no worn region".into()
    } else {
        format!("{m:.4}")
    }
}
