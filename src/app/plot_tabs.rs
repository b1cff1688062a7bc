//! The plot panel's tabs: which plot the bottom panel shows, and the row of tab buttons.

use super::marks;
use eframe::egui;

/// Which plot the bottom panel shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotTab {
    ToothForces,
    BearingForces,
    Overlap,
    TransmissionError,
    Sweep,
    /// Spectrum of the current steady-state run ([`super::analysis_tabs`]).
    Spectrum,
    /// Spectra over the sweep's speeds as a colour map.
    Waterfall,
    /// Natural frequencies and mesh harmonics over speed.
    Campbell,
    /// K_v,sim of the sweep beside ISO 6336-1 method B.
    DynamicFactor,
}

impl PlotTab {
    /// Whether the caller draws this tab (the sweep panel, the analysis tabs): the run plots
    /// are drawn by [`super::plots::plots_ui`].
    pub fn drawn_by_caller(self) -> bool {
        matches!(
            self,
            PlotTab::Sweep
                | PlotTab::Spectrum
                | PlotTab::Waterfall
                | PlotTab::Campbell
                | PlotTab::DynamicFactor
        )
    }
}

/// The plot panel's row of tab buttons: the run plots, the speed sweep and the analysis tabs.
pub fn tab_row(ui: &mut egui::Ui, tab: &mut PlotTab) {
    ui.horizontal(|ui| {
        ui.selectable_value(tab, PlotTab::ToothForces, "Tooth forces");
        ui.selectable_value(tab, PlotTab::BearingForces, "Bearing forces");
        ui.selectable_value(tab, PlotTab::Overlap, "Overlap δ");
        ui.selectable_value(tab, PlotTab::TransmissionError, "Transmission error");
        let sweep = ui.selectable_value(tab, PlotTab::Sweep, "Speed sweep");
        marks::mark(ui.ctx(), marks::SWEEP_TAB, sweep.rect);
        ui.selectable_value(tab, PlotTab::Spectrum, "Spectrum");
        ui.selectable_value(tab, PlotTab::Waterfall, "Waterfall");
        ui.selectable_value(tab, PlotTab::Campbell, "Campbell");
        ui.selectable_value(tab, PlotTab::DynamicFactor, "Dynamic factor");
    });
}
