//! The sweep panel: run a speed sweep from the app (progress, cancel), plot the peak-to-peak
//! curves with the critical speeds of the eigen-analysis and their fractions; a click on the plot
//! picks that speed for the live view.

use super::legend::{legend_row, mark_frame, Entry};
use super::plots::BEARING_SERIES;
use crate::analysis::modes::CriticalSpeed;
use crate::analysis::sweep::{SweepProgress, SweepRow, SweepSettings};
use eframe::egui;
use egui_plot::{Line, Plot, PlotPoint, PlotPoints, PlotTransform, VLine};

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
    /// Where the critical speeds' labels were drawn in the last frame [pt].
    label_rects: Vec<egui::Rect>,
}

/// Colour of the critical speeds' labels.
const LABEL_COLOUR: egui::Color32 = egui::Color32::from_rgb(235, 130, 130);
/// The critical speeds' lines and their fractions', as their legend entries name them.
const CRITICAL_NAME: &str = "critical speeds (eqs 41–43)";
const CRITICAL_COLOUR: egui::Color32 = egui::Color32::from_rgb(235, 90, 90);
const FRACTIONS_NAME: &str = "fractions 1/2…1/5";
const FRACTIONS_COLOUR: egui::Color32 = egui::Color32::from_rgba_premultiplied(55, 21, 21, 60);
/// Least horizontal space between two labels of one row [pt].
const LABEL_GAP_PX: f32 = 6.0;
/// Height of a label [pt] (egui_plot's text in the body font).
const LABEL_HEIGHT_PX: f32 = 16.0;

/// Width of a label [pt] in the font egui_plot draws it with (the body text style).
fn label_width(ui: &egui::Ui, text: &str) -> f32 {
    let font = egui::TextStyle::Body.resolve(ui.style());
    ui.painter()
        .layout_no_wrap(text.to_string(), font, LABEL_COLOUR)
        .size()
        .x
}

/// Rows for labels centred at `centres` with `widths` (same unit, any order): in order of their
/// centre each label takes the lowest row where it keeps `gap` from the label last put there, so
/// that no two labels of one row overlap. Row 0 is the top row.
pub fn label_rows(centres: &[f32], widths: &[f32], gap: f32) -> Vec<usize> {
    let mut order: Vec<usize> = (0..centres.len()).collect();
    order.sort_by(|&a, &b| centres[a].total_cmp(&centres[b]));
    let mut right_ends: Vec<f32> = Vec::new();
    let mut rows = vec![0; centres.len()];
    for i in order {
        let left = centres[i] - 0.5 * widths[i];
        let row = right_ends
            .iter()
            .position(|&end| end + gap <= left)
            .unwrap_or(right_ends.len());
        let right = centres[i] + 0.5 * widths[i];
        match right_ends.get_mut(row) {
            Some(end) => *end = right,
            None => right_ends.push(right),
        }
        rows[i] = row;
    }
    rows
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
            label_rects: Vec::new(),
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

    /// Where the critical speeds' labels were drawn in the last frame [pt].
    pub fn label_rects(&self) -> &[egui::Rect] {
        &self.label_rects
    }

    pub fn ui(&mut self, ui: &mut egui::Ui, stiff_bearings: bool) -> Option<SweepAction> {
        let mut action = self.controls_row(ui, stiff_bearings);
        let labels = self.critical_labels(ui, stiff_bearings);
        let response = self.show_plot(ui, &labels);
        self.remember_layout(ui, &response, &labels);
        if let Some(rpm) = response.inner {
            if rpm > 0.0 {
                action = Some(SweepAction::JumpTo(rpm));
            }
        }
        action
    }

    /// The row of controls: the range and step, "Run sweep" (or "Cancel" with the progress while
    /// a sweep runs), the fractions' checkbox and the last message.
    fn controls_row(&mut self, ui: &mut egui::Ui, stiff_bearings: bool) -> Option<SweepAction> {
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
        action
    }

    /// Whether `rpm` lies in the swept range, widened by 5 % on each side.
    fn in_range(&self, rpm: f64) -> bool {
        rpm >= 0.95 * self.from_rpm && rpm <= 1.05 * self.to_rpm
    }

    /// The critical speeds inside the swept range (the stiff-bearing mode ω_n,0 only with
    /// stiff bearings, the others only without), and their labels' rows: close speeds get
    /// their labels one above the other instead of on top of each other (laid out with the
    /// last frame's scale; the first frame has none and puts them in one row).
    fn critical_labels(&self, ui: &egui::Ui, stiff_bearings: bool) -> CriticalLabels {
        let shown: Vec<CriticalSpeed> = self
            .critical_speeds
            .iter()
            .filter(|c| c.name.starts_with("ω_n,0") == stiff_bearings && self.in_range(c.rpm()))
            .copied()
            .collect();
        let widths: Vec<f32> = shown.iter().map(|c| label_width(ui, c.name)).collect();
        let px_per_rpm = self.transform.as_ref().map_or(0.0, |t| t.dpos_dvalue_x()) as f32;
        let centres: Vec<f32> = shown.iter().map(|c| c.rpm() as f32 * px_per_rpm).collect();
        let rows_of_labels = label_rows(&centres, &widths, LABEL_GAP_PX);
        let top = self
            .rows
            .iter()
            .map(|r| {
                r.pinion_normal_pp_n
                    .max(r.gear_normal_pp_n)
                    .max(r.pinion_frictional_pp_n)
                    .max(r.gear_frictional_pp_n)
            })
            .fold(0.0, f64::max);
        // A label's place: above the curves, each row a label's height (plus 2 pt) lower,
        // in force units at the last frame's scale (before it: 6 % of the top value).
        let row_step = self.transform.as_ref().map_or(0.06 * top, |t| {
            f64::from(LABEL_HEIGHT_PX + 2.0) / t.dpos_dvalue_y().abs().max(1e-12)
        });
        CriticalLabels {
            shown,
            widths,
            rows: rows_of_labels,
            top,
            row_step,
        }
    }

    /// The legend row and the plot of the peak-to-peak curves with the critical speeds, their
    /// fractions and labels; the plot's inner value is the speed clicked [rpm], if any.
    fn show_plot(
        &self,
        ui: &mut egui::Ui,
        labels: &CriticalLabels,
    ) -> egui_plot::PlotResponse<Option<f64>> {
        let rows = &self.rows;
        let curve = |f: fn(&SweepRow) -> f64| -> Vec<[f64; 2]> {
            rows.iter().map(|r| [r.rpm, f(r)]).collect()
        };
        let hidden = legend_row(ui, "sweep", &self.legend_entries());
        super::plot_axes::with_ticks(Plot::new("sweep"))
            .x_axis_label("pinion speed [rpm]")
            .y_axis_label("peak-to-peak bearing force [N]")
            .show(ui, |p| {
                let values: [fn(&SweepRow) -> f64; 4] = [
                    |r| r.pinion_normal_pp_n,
                    |r| r.pinion_frictional_pp_n,
                    |r| r.gear_normal_pp_n,
                    |r| r.gear_frictional_pp_n,
                ];
                for (&(name, colour), value) in BEARING_SERIES.iter().zip(values) {
                    if !hidden.hides(name) {
                        p.line(Line::new(name, PlotPoints::from(curve(value))).color(colour));
                    }
                }
                for c in labels.shown.iter().filter(|_| !hidden.hides(CRITICAL_NAME)) {
                    p.vline(VLine::new(CRITICAL_NAME, c.rpm()).color(CRITICAL_COLOUR));
                }
                let fractions = self.show_fractions && !hidden.hides(FRACTIONS_NAME);
                for c in labels.shown.iter().filter(|_| fractions) {
                    for k in (2..=5).filter(|&k| self.in_range(c.fraction_rpm(k))) {
                        p.vline(
                            VLine::new(FRACTIONS_NAME, c.fraction_rpm(k)).color(FRACTIONS_COLOUR),
                        );
                    }
                }
                for (c, row) in labels
                    .shown
                    .iter()
                    .zip(&labels.rows)
                    .filter(|_| !hidden.hides(CRITICAL_NAME))
                {
                    p.text(
                        egui_plot::Text::new("", labels.point(c.rpm(), *row), c.name)
                            .color(LABEL_COLOUR),
                    );
                }
                if p.response().clicked() {
                    p.pointer_coordinate().map(|c| c.x)
                } else {
                    None
                }
            })
    }

    /// The legend's entries: the four bearing curves, the critical speeds and (when shown)
    /// their fractions.
    fn legend_entries(&self) -> Vec<Entry> {
        let mut entries: Vec<Entry> = BEARING_SERIES
            .iter()
            .map(|&(n, c)| Entry::new(n, c))
            .collect();
        entries.push(Entry::new(CRITICAL_NAME, CRITICAL_COLOUR));
        if self.show_fractions {
            entries.push(Entry::new(FRACTIONS_NAME, FRACTIONS_COLOUR));
        }
        entries
    }

    /// Remembers where this frame drew the plot and the critical speeds' labels (for
    /// [`Self::screen_position`] and [`Self::label_rects`]) and marks the plot's frame.
    fn remember_layout(
        &mut self,
        ui: &egui::Ui,
        response: &egui_plot::PlotResponse<Option<f64>>,
        labels: &CriticalLabels,
    ) {
        mark_frame(ui, "sweep", response.response.rect);
        self.transform = Some(response.transform);
        self.label_rects = labels
            .shown
            .iter()
            .zip(&labels.rows)
            .zip(&labels.widths)
            .map(|((c, row), w)| {
                let centre = response
                    .transform
                    .position_from_point(&labels.point(c.rpm(), *row));
                egui::Rect::from_center_size(centre, egui::vec2(*w, LABEL_HEIGHT_PX))
            })
            .collect();
    }
}

/// The critical speeds shown on the sweep plot and where their labels go.
struct CriticalLabels {
    /// The critical speeds inside the swept range.
    shown: Vec<CriticalSpeed>,
    /// Their labels' widths [pt].
    widths: Vec<f32>,
    /// Their labels' rows (0 the top row, see [`label_rows`]).
    rows: Vec<usize>,
    /// The largest peak-to-peak bearing force of the sweep [N].
    top: f64,
    /// One label row's height in force units [N].
    row_step: f64,
}

impl CriticalLabels {
    /// A label's place: above the curves, each row a label's height (plus 2 pt) lower,
    /// in force units at the last frame's scale (before it: 6 % of the top value).
    fn point(&self, rpm: f64, row: usize) -> PlotPoint {
        PlotPoint::new(rpm, 1.04 * self.top - self.row_step * row as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::label_rows;

    /// Whether two labels of one row overlap (closer than `gap`).
    fn overlap(c: &[f32], w: &[f32], rows: &[usize], gap: f32) -> Option<(usize, usize)> {
        for i in 0..c.len() {
            for j in i + 1..c.len() {
                let apart = (c[i] - c[j]).abs() - 0.5 * (w[i] + w[j]);
                if rows[i] == rows[j] && apart < gap - 1e-4 {
                    return Some((i, j));
                }
            }
        }
        None
    }

    #[test]
    fn close_labels_take_separate_rows_and_distant_ones_share_the_top_row() {
        // Three labels 30 px wide, 10 px apart: one row each; a fourth far right: the top row.
        let (c, w) = ([100.0, 110.0, 120.0, 400.0], [30.0; 4]);
        let rows = label_rows(&c, &w, 6.0);
        assert_eq!(rows, vec![0, 1, 2, 0]);
        // Labels in any order, pseudo-random places: never two of one row overlapping, and a
        // label leaves the top row only when it would overlap there.
        let mut x = 12345u32;
        let mut next = || {
            x = x.wrapping_mul(1_103_515_245).wrapping_add(12345);
            (x >> 8) as f32 / (1u32 << 24) as f32
        };
        for _ in 0..200 {
            let n = 1 + (next() * 12.0) as usize;
            let c: Vec<f32> = (0..n).map(|_| 600.0 * next()).collect();
            let w: Vec<f32> = (0..n).map(|_| 20.0 + 40.0 * next()).collect();
            let rows = label_rows(&c, &w, 6.0);
            assert_eq!(overlap(&c, &w, &rows, 6.0), None, "{c:?} {w:?} {rows:?}");
            let lonely = (0..n).filter(|&i| {
                (0..n).all(|j| j == i || (c[i] - c[j]).abs() - 0.5 * (w[i] + w[j]) >= 6.0)
            });
            for i in lonely {
                assert_eq!(rows[i], 0, "a label with room is on the top row");
            }
        }
    }
}
