//! The plot panel's analysis tabs: *Spectrum* of the current steady-state run,
//! *Waterfall* of the sweep's spectra, *Campbell* diagram and *Dynamic factor* beside ISO 6336-1.
//!
//! What they draw is computed off the UI frame: the spectra and the sweep's static tooth force
//! on the solver thread ([`super::worker::RunSpectra`], [`super::worker::SweepAnalysis`]); the
//! Campbell diagram and K_v are closed forms over those results, computed once when their
//! inputs change, never per frame. No non-finite number reaches a plot: a value that is not
//! finite is left out and the tab says how many were.
//!
//! Each tab's plot records its screen ↔ plot mapping ([`Clickable`]), so that a click picks the
//! speed under the cursor ([`TabAction::JumpTo`]) and a test can find where a point was drawn.
//! Legends are colour keys drawn above the plot frame ([`colour_key`]), so they never cover a
//! curve.

pub mod campbell;
pub mod dynamic_factor;
pub mod spectrum;
pub mod waterfall;

use super::plot_tabs::PlotTab;
use super::worker::{RunSpectra, SweepAnalysis};
use crate::analysis::modes::Modes;
use crate::analysis::sweep::SweepRow;
use eframe::egui;
use egui_plot::{PlotPoint, PlotTransform};

/// What the tabs need of the app each frame.
pub struct TabInputs<'a> {
    /// The live run's pinion speed [rpm] (the vertical line on the speed plots).
    pub current_rpm: f64,
    /// The sweep's rows (sorted by speed) and its panel's range [rpm].
    pub sweep_rows: &'a [SweepRow],
    pub sweep_from_rpm: f64,
    pub sweep_to_rpm: f64,
    /// Pinion teeth z_p (the mesh order).
    pub pinion_teeth: f64,
}

/// What the user asked of an analysis tab.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TabAction {
    /// Show the live view at this speed [rpm].
    JumpTo(f64),
}

/// The state of the four analysis tabs.
#[derive(Default)]
pub struct AnalysisTabs {
    pub spectrum: spectrum::SpectrumTab,
    pub campbell: campbell::CampbellTab,
    pub dynamic_factor: dynamic_factor::DynamicFactorTab,
    pub waterfall: waterfall::WaterfallTab,
}

impl AnalysisTabs {
    /// The spectra of the run shown (at `rpm`, z_p pinion teeth) arrived.
    pub fn set_run_spectra(&mut self, rpm: f64, pinion_teeth: u32, spectra: RunSpectra) {
        self.spectrum.set(rpm, pinion_teeth, spectra);
    }

    /// A run with a mesh stiffness arrived: its modes (eqs 41–43) for the Campbell diagram.
    pub fn set_run_modes(&mut self, modes: Option<Modes>) {
        if modes.is_some() {
            self.campbell
                .set_modes(modes, "the live run's mean mesh stiffness");
        }
    }

    /// A sweep started: its analyses are no longer those of the rows.
    pub fn sweep_started(&mut self) {
        self.dynamic_factor.clear();
        self.waterfall.clear();
    }

    /// The sweep's analysis arrived (after its rows).
    pub fn set_sweep_analysis(&mut self, rows: &[SweepRow], mut analysis: SweepAnalysis) {
        if let Some(w) = analysis.waterfall.take() {
            self.waterfall.set(w, analysis.step_rpm, rows);
        }
        if analysis.modes.is_some() {
            self.campbell
                .set_modes(analysis.modes, "a static pass at the sweep's torque");
        }
        self.dynamic_factor.set(rows, analysis);
    }

    /// Draws the selected tab (one of the analysis tabs; others draw nothing).
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        tab: PlotTab,
        inputs: &TabInputs<'_>,
    ) -> Option<TabAction> {
        match tab {
            PlotTab::Spectrum => {
                self.spectrum.ui(ui);
                None
            }
            PlotTab::Campbell => self.campbell.ui(ui, inputs),
            PlotTab::DynamicFactor => self.dynamic_factor.ui(ui, inputs),
            PlotTab::Waterfall => self.waterfall.ui(ui, inputs),
            _ => None,
        }
    }
}

/// A plot's screen ↔ plot mapping of the last frame it was drawn in.
#[derive(Default)]
pub struct Clickable {
    transform: Option<PlotTransform>,
}

impl Clickable {
    /// Keeps the mapping of a plot just drawn.
    pub fn drawn(&mut self, transform: PlotTransform) {
        self.transform = Some(transform);
    }

    /// Where the plot point (x, y) was drawn [pt]; `None` before the plot was first shown.
    pub fn screen_position(&self, x: f64, y: f64) -> Option<egui::Pos2> {
        self.transform
            .as_ref()
            .map(|t| t.position_from_point(&PlotPoint::new(x, y)))
    }
}

/// The x coordinate (a speed [rpm] on the speed plots) under a click in the plot, if the plot
/// was clicked this frame.
pub fn clicked_x(plot: &egui_plot::PlotUi<'_>) -> Option<f64> {
    if plot.response().clicked() {
        plot.pointer_coordinate()
            .map(|c| c.x)
            .filter(|x| x.is_finite())
    } else {
        None
    }
}

/// A speed clicked on a speed plot as the tab's action (positive speeds only).
pub fn jump(rpm: Option<f64>) -> Option<TabAction> {
    rpm.filter(|r| *r > 0.0).map(TabAction::JumpTo)
}

/// A colour key of the plot's series, drawn above the plot frame (a legend that cannot cover
/// a curve).
/// Its place is recorded as the legend of plot `plot_id` ([`crate::app::legend::legend_mark`]).
pub fn colour_key(ui: &mut egui::Ui, plot_id: &str, entries: &[(&str, egui::Color32)]) {
    let row = ui.horizontal_wrapped(|ui| {
        for (label, colour) in entries {
            let (swatch, _) = ui.allocate_exact_size(egui::vec2(14.0, 4.0), egui::Sense::hover());
            ui.painter().rect_filled(swatch, 1.0, *colour);
            ui.label(*label);
            ui.add_space(8.0);
        }
    });
    crate::app::marks::mark(
        ui.ctx(),
        &crate::app::legend::legend_mark(plot_id),
        row.response.rect,
    );
}

/// Colours shared by the tabs.
pub mod colours {
    use eframe::egui::Color32;
    pub const BARS: Color32 = Color32::from_rgb(90, 170, 255);
    pub const MESH_ORDER: Color32 = Color32::from_rgb(235, 90, 90);
    pub const NATURAL: Color32 = Color32::from_rgb(120, 220, 120);
    pub const RAY: Color32 = Color32::from_rgb(255, 160, 70);
    pub const CROSSING: Color32 = Color32::from_rgb(235, 90, 90);
    pub const CURRENT: Color32 = Color32::from_gray(200);
    pub const RESPONSE: Color32 = Color32::from_rgb(230, 110, 200);
    pub const KV_SIM: Color32 = Color32::from_rgb(90, 170, 255);
    pub const KV_ISO: Color32 = Color32::from_rgb(255, 160, 70);
}
