//! The *Campbell* tab: the natural frequencies of eqs 41–43 as lines over the pinion speed, the
//! mesh harmonics k·z_p·n/60 (k = 1 … [`HARMONICS`]) as rays, their crossings (the critical
//! speeds and their fractions) marked, the live run's speed as a vertical line and the sweep's
//! response on top (pinion normal peak-to-peak force, on its own axis at the right).
//!
//! The diagram is [`crate::analysis::campbell::campbell`] of the modes the explorer last got:
//! of the live run's mean mesh stiffness, or of the sweep's static pass (the same modes whose
//! critical speeds the sweep plot marks). It is a closed form over those modes, computed again
//! only when the modes or the speed range change. A click picks the speed under the cursor.

use super::{clicked_x, colour_key, colours, jump, Clickable, TabAction, TabInputs};
use crate::analysis::campbell::{campbell, Campbell};
use crate::analysis::modes::Modes;
use eframe::egui;
use egui_plot::{AxisHints, HPlacement, Line, MarkerShape, Plot, PlotPoints, Points, VLine};

/// Mesh harmonics drawn as rays, k = 1 ..= HARMONICS (k = 1 … 5).
pub const HARMONICS: u32 = 5;

/// State of the Campbell tab.
#[derive(Default)]
pub struct CampbellTab {
    modes: Option<Modes>,
    /// Where the modes' mesh stiffness came from (shown under the plot).
    source: &'static str,
    /// The diagram and the range [rpm] it was computed for.
    diagram: Option<((f64, f64), Result<Campbell, String>)>,
    plot: Clickable,
}

/// The speed range of the diagram [rpm]: from 0 (the rays start at the origin) to the sweep
/// range's end, widened to show the live run's speed.
pub fn speed_range(inputs: &TabInputs<'_>) -> (f64, f64) {
    let to = inputs.sweep_to_rpm.max(1.1 * inputs.current_rpm);
    (0.0, if to.is_finite() && to > 0.0 { to } else { 1.0 })
}

impl CampbellTab {
    /// New modes; the diagram is computed again at the next frame.
    pub fn set_modes(&mut self, modes: Option<Modes>, source: &'static str) {
        self.modes = modes;
        self.source = source;
        self.diagram = None;
    }

    /// The diagram drawn in the last frame (its crossings are the marked points).
    pub fn diagram(&self) -> Option<&Campbell> {
        self.diagram.as_ref().and_then(|(_, d)| d.as_ref().ok())
    }

    /// Where the plot point (rpm, Hz) was drawn [pt] in the last frame.
    pub fn screen_position(&self, rpm: f64, hz: f64) -> Option<egui::Pos2> {
        self.plot.screen_position(rpm, hz)
    }

    /// The diagram for `range`, computed when the modes or the range changed.
    fn update(&mut self, range: (f64, f64)) {
        let Some(m) = &self.modes else {
            self.diagram = None;
            return;
        };
        if self.diagram.as_ref().is_some_and(|(r, _)| *r == range) {
            return;
        }
        let d = campbell(m, range.0, range.1, HARMONICS).map_err(|e| e.report());
        self.diagram = Some((range, d));
    }

    pub fn ui(&mut self, ui: &mut egui::Ui, inputs: &TabInputs<'_>) -> Option<TabAction> {
        self.update(speed_range(inputs));
        let d = match &self.diagram {
            None => {
                ui.label(
                    "Campbell diagram: needs the mesh stiffness of a static or dynamic run, or \
                     of a sweep.",
                );
                return None;
            }
            Some((_, Err(e))) => {
                ui.colored_label(colours::MESH_ORDER, format!("Campbell diagram: {e}"));
                return None;
            }
            Some((_, Ok(d))) => d,
        };
        ui.label(format!(
            "Campbell diagram: natural frequencies (eqs 41–43, c = {:.4e} N/m from {}) and mesh \
             harmonics k z_p n/60, k = 1…{}; {} crossings (critical speeds) marked",
            d.mesh_stiffness,
            self.source,
            d.harmonics,
            d.crossings.len()
        ));
        let response = response_curve(inputs, d);
        let mut key = vec![
            ("natural frequencies", colours::NATURAL),
            ("mesh harmonics k z_p n/60", colours::RAY),
            ("crossings: critical speeds", colours::CROSSING),
            ("live run's speed", colours::CURRENT),
        ];
        let unconverged = inputs.sweep_rows.iter().filter(|r| !r.converged).count();
        let response_label = if unconverged > 0 {
            format!(
                "sweep: pinion normal peak-to-peak (right axis; {unconverged} speeds not \
                 converged, left out)"
            )
        } else {
            "sweep: pinion normal peak-to-peak (right axis)".to_string()
        };
        if response.is_some() {
            key.push((&response_label, colours::RESPONSE));
        }
        colour_key(ui, "campbell", &key);
        let scale = response.as_ref().map_or(1.0, |(_, s)| *s);
        let mut axes = vec![AxisHints::new_y().label("frequency [Hz]")];
        if response.is_some() {
            axes.push(
                AxisHints::new_y()
                    .label("pinion normal peak-to-peak [N]")
                    .placement(HPlacement::Right)
                    .formatter(move |m, _| format!("{:.0}", m.value / scale)),
            );
        }
        let current = inputs.current_rpm;
        let shown = crate::app::plot_axes::with_ticks(
            Plot::new("campbell")
                .x_axis_label("pinion speed [rpm]")
                .custom_y_axes(axes),
        )
        .show(ui, |p| {
            for l in &d.lines {
                p.line(
                    Line::new(
                        l.name,
                        PlotPoints::from(vec![[d.from_rpm, l.hz], [d.to_rpm, l.hz]]),
                    )
                    .color(colours::NATURAL),
                );
            }
            for k in 1..=d.harmonics {
                let ray = [d.from_rpm, d.to_rpm].map(|n| [n, d.ray_hz(k, n)]);
                p.line(
                    Line::new(format!("{k} z_p n/60"), PlotPoints::from(ray.to_vec()))
                        .color(colours::RAY),
                );
            }
            let crossings: Vec<[f64; 2]> = d.crossings.iter().map(|c| [c.rpm, c.hz]).collect();
            p.points(
                Points::new("critical speeds", PlotPoints::from(crossings))
                    .shape(MarkerShape::Circle)
                    .radius(4.0)
                    .color(colours::CROSSING),
            );
            if let Some((curve, _)) = &response {
                p.line(
                    Line::new("sweep response", PlotPoints::from(curve.clone()))
                        .color(colours::RESPONSE),
                );
            }
            if current.is_finite() {
                p.vline(VLine::new("live run", current).color(colours::CURRENT));
            }
            clicked_x(p)
        });
        self.plot.drawn(shown.transform);
        crate::app::legend::mark_frame(ui, "campbell", shown.response.rect);
        jump(shown.inner)
    }
}

/// The sweep's pinion normal peak-to-peak force scaled onto the frequency axis (its largest
/// value at the highest natural frequency), and the scale [Hz/N]; `None` without a sweep.
/// Speeds that did not converge, and values that are not finite, are left out.
fn response_curve(inputs: &TabInputs<'_>, d: &Campbell) -> Option<(Vec<[f64; 2]>, f64)> {
    let curve: Vec<[f64; 2]> = inputs
        .sweep_rows
        .iter()
        .filter(|r| r.converged)
        .map(|r| [r.rpm, r.pinion_normal_pp_n])
        .filter(|[x, y]| x.is_finite() && y.is_finite())
        .collect();
    let top = curve.iter().map(|p| p[1]).fold(0.0, f64::max);
    let f_top = d.lines.iter().map(|l| l.hz).fold(0.0, f64::max);
    if curve.is_empty() || top <= 0.0 || f_top <= 0.0 {
        return None;
    }
    let scale = f_top / top;
    Some((curve.iter().map(|&[x, y]| [x, y * scale]).collect(), scale))
}
