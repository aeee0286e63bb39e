//! The feasible-domain plot: the β–γ plane with the feasible band, the two error regions, β_C and the
//! current point. Clicking or dragging in the plot moves (β, γ), clamped into the domain.

use super::figures;
use super::plotting;
use super::session::Session;
use crate::geometry::FlatParams;
use crate::geometry::domain::BETA_RANGE;
use egui::RichText;
use egui_plot::Plot;

#[derive(Default)]
pub struct DomainPlot;

impl DomainPlot {
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        ui.heading("Feasible domain");
        let figure = figures::domain(&session.params, &session.model.domain);
        let response = Plot::new("feasible domain")
            .height(ui.available_width().min(320.0))
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .allow_boxed_zoom(false)
            .allow_double_click_reset(false)
            .include_x(BETA_RANGE.0)
            .include_x(BETA_RANGE.1)
            .include_y(0.0)
            .include_y(BETA_RANGE.1 / 2.0)
            .x_axis_label("β")
            .y_axis_label("γ")
            .show(ui, |plot_ui| {
                plotting::draw(plot_ui, &figure);
                plot_ui.pointer_coordinate()
            });
        let plot = &response.response;
        plot.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "feasible domain plot"));
        if (plot.clicked() || plot.dragged())
            && let Some(point) = response.inner
        {
            session.set_params(FlatParams {
                beta: point.x,
                gamma: point.y,
                ..session.params
            });
        }
        ui.label(
            RichText::new("Click or drag in the plot to move (β, γ). Below the band: type E (cubic outside the rolling circle); above it: type B (cubic outside the new-flat crown).")
                .small(),
        );
    }
}
