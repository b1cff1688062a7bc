//! The display panel: the modified-flank drawing and the magnifications of what is drawn.

use super::scene_view::{FlankOverlay, FLANK_EXAGGERATION};
use crate::render::RenderOptions;
use eframe::egui;

/// The modified-flank drawing: on or off, and its magnification.
pub(super) fn flank_controls(ui: &mut egui::Ui, flank: &mut FlankOverlay) {
    ui.horizontal(|ui| {
        ui.checkbox(&mut flank.show, "flank modification ×");
        ui.add_enabled(
            flank.show,
            egui::Slider::new(&mut flank.exaggeration, FLANK_EXAGGERATION)
                .logarithmic(true),
        );
    })
    .response
    .on_hover_text(
        "each modified flank (yellow) with its removal from the involute (grey) magnified; dots: relief starts",
    );
}

/// Magnifications of the trace and overlaps, and the force arrows' reference.
pub(super) fn display_controls(ui: &mut egui::Ui, options: &mut RenderOptions) {
    ui.add(
        egui::Slider::new(&mut options.trace_magnification, 1.0..=1000.0)
            .logarithmic(true)
            .text("trace off-line ×"),
    )
    .on_hover_text("the trace's distance from the line of action, magnified");
    let mut show_overlap = options.overlap_magnification > 0.0;
    ui.horizontal(|ui| {
        ui.checkbox(&mut show_overlap, "overlap δ ×");
        let mut m = options.overlap_magnification.max(1.0);
        ui.add_enabled(
            show_overlap,
            egui::DragValue::new(&mut m).range(1.0..=1e5).speed(10.0),
        );
        options.overlap_magnification = if show_overlap { m } else { 0.0 };
    });
    ui.add(
        egui::Slider::new(&mut options.reference_force, 100.0..=100_000.0)
            .logarithmic(true)
            .text("reference force [N]"),
    );
}
