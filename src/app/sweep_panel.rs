//! The sweep panel: run a speed sweep from the app (progress, cancel), plot the peak-to-peak
//! curves with the critical speeds of the eigen-analysis and their fractions; a click on the plot
//! picks that speed for the live view.

use crate::analysis::modes::CriticalSpeed;
use crate::analysis::sweep::{SweepProgress, SweepRow, SweepSettings};
use eframe::egui;
use egui_plot::{Legend, Line, Plot, PlotPoint, PlotPoints, PlotTransform, VLine};

/// State of the sweep panel.
pub struct SweepPanel {
    pub from_rpm: f64,
    pub to_rpm: f64,
    pub step_rpm: f64,
    pub running: bool,
    pub progress: Option<SweepProgress>,
    pub rows: Vec<SweepRow>,
    pub critical_speeds: Vec<CriticalSpeed>,
    pub message: Option<String>,
    /// Show the fractions 1/2 … 1/5 of each critical speed.
    pub show_fractions: bool,
    /// The plot's screen ↔ plot mapping of the last frame drawn.
    transform: Option<PlotTransform>,
}

impl Default for SweepPanel {
    fn default() -> Self {
        Self {
            from_rpm: 600.0,
            to_rpm: 7000.0,
            step_rpm: 50.0,
            running: false,
            progress: None,
            rows: Vec::new(),
            critical_speeds: Vec::new(),
            message: None,
            show_fractions: true,
            transform: None,
        }
    }
}

/// What the user asked of the sweep panel this frame.
#[derive(Debug, Clone)]
pub enum SweepAction {
    Start(SweepSettings),
    Cancel,
    /// Show the live view at this speed [rpm].
    JumpTo(f64),
}

impl SweepPanel {
    /// The "Run sweep" button, marked for the browser page's driver.
    fn run_sweep_button(&self, ui: &mut egui::Ui) -> egui::Response {
        let run = ui.button("Run sweep");
        super::marks::mark(ui.ctx(), super::marks::RUN_SWEEP, run.rect);
        run
    }

    /// Where the plot point (`rpm`, `force_n` [N]) was drawn in the last frame [pt]; `None`
    /// before the plot was first shown. (What a click there picks: [`SweepAction::JumpTo`].)
    pub fn screen_position(&self, rpm: f64, force_n: f64) -> Option<egui::Pos2> {
        self.transform
            .as_ref()
            .map(|t| t.position_from_point(&PlotPoint::new(rpm, force_n)))
    }

    pub fn ui(&mut self, ui: &mut egui::Ui, stiff_bearings: bool) -> Option<SweepAction> {
        let mut action = None;
        ui.horizontal(|ui| {
            ui.label("from");
            ui.add(
                egui::DragValue::new(&mut self.from_rpm)
                    .range(1.0..=50_000.0)
                    .speed(10.0)
                    .suffix(" rpm"),
            );
            ui.label("to");
            ui.add(
                egui::DragValue::new(&mut self.to_rpm)
                    .range(1.0..=50_000.0)
                    .speed(10.0)
                    .suffix(" rpm"),
            );
            ui.label("step");
            ui.add(
                egui::DragValue::new(&mut self.step_rpm)
                    .range(1.0..=5_000.0)
                    .speed(1.0)
                    .suffix(" rpm"),
            );
            if self.running {
                let cancel = ui.button("Cancel");
                super::marks::mark(ui.ctx(), super::marks::CANCEL_SWEEP, cancel.rect);
                if cancel.clicked() {
                    action = Some(SweepAction::Cancel);
                }
                let frac = self
                    .progress
                    .map_or(0.0, |p| p.done as f32 / p.total.max(1) as f32);
                let text = self.progress.map_or("starting…".to_string(), |p| {
                    format!("{}/{} speeds, last {:.0} rpm", p.done, p.total, p.rpm)
                });
                ui.add(egui::ProgressBar::new(frac).text(text).desired_width(260.0));
            } else if self.run_sweep_button(ui).clicked() {
                if self.to_rpm < self.from_rpm {
                    self.message = Some("'to' must not be below 'from'".into());
                } else {
                    self.message = None;
                    action = Some(SweepAction::Start(SweepSettings {
                        from_rpm: self.from_rpm,
                        to_rpm: self.to_rpm,
                        step_rpm: self.step_rpm,
                        stiff_bearings,
                        ..SweepSettings::default()
                    }));
                }
            }
            ui.checkbox(&mut self.show_fractions, "1/2…1/5");
            if let Some(m) = &self.message {
                ui.label(m.as_str());
            }
        });
        let rows = &self.rows;
        let curve = |f: fn(&SweepRow) -> f64| -> Vec<[f64; 2]> {
            rows.iter().map(|r| [r.rpm, f(r)]).collect()
        };
        let response = Plot::new("sweep")
            .legend(Legend::default())
            .x_axis_label("pinion speed [rpm]")
            .y_axis_label("peak-to-peak bearing force [N]")
            .show(ui, |p| {
                p.line(Line::new(
                    "pinion normal",
                    PlotPoints::from(curve(|r| r.pinion_normal_pp_n)),
                ));
                p.line(Line::new(
                    "gear normal",
                    PlotPoints::from(curve(|r| r.gear_normal_pp_n)),
                ));
                p.line(Line::new(
                    "pinion frictional",
                    PlotPoints::from(curve(|r| r.pinion_frictional_pp_n)),
                ));
                p.line(Line::new(
                    "gear frictional",
                    PlotPoints::from(curve(|r| r.gear_frictional_pp_n)),
                ));
                // Markers inside the swept range only (the stiff-bearing mode ω_n,0 only with
                // stiff bearings, the others only without), one legend entry per kind.
                let top = rows
                    .iter()
                    .map(|r| {
                        r.pinion_normal_pp_n
                            .max(r.gear_normal_pp_n)
                            .max(r.pinion_frictional_pp_n)
                            .max(r.gear_frictional_pp_n)
                    })
                    .fold(0.0, f64::max);
                let in_range = |rpm: f64| rpm >= 0.95 * self.from_rpm && rpm <= 1.05 * self.to_rpm;
                for c in self
                    .critical_speeds
                    .iter()
                    .filter(|c| c.name.starts_with("ω_n,0") == stiff_bearings)
                {
                    if in_range(c.rpm()) {
                        p.vline(
                            VLine::new("critical speeds (eqs 41–43)", c.rpm())
                                .color(egui::Color32::from_rgb(235, 90, 90)),
                        );
                        p.text(
                            egui_plot::Text::new(
                                "",
                                egui_plot::PlotPoint::new(c.rpm(), top * 1.04),
                                c.name,
                            )
                            .color(egui::Color32::from_rgb(235, 130, 130)),
                        );
                    }
                    if self.show_fractions {
                        for k in 2..=5 {
                            if in_range(c.fraction_rpm(k)) {
                                p.vline(
                                    VLine::new("fractions 1/2…1/5", c.fraction_rpm(k)).color(
                                        egui::Color32::from_rgba_unmultiplied(235, 90, 90, 60),
                                    ),
                                );
                            }
                        }
                    }
                }
                if p.response().clicked() {
                    p.pointer_coordinate().map(|c| c.x)
                } else {
                    None
                }
            });
        self.transform = Some(response.transform);
        if let Some(rpm) = response.inner {
            if rpm > 0.0 {
                action = Some(SweepAction::JumpTo(rpm));
            }
        }
        action
    }
}
