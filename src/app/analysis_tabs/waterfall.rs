//! The *Waterfall* tab: the amplitude of one signal over pinion speed × order of the pinion
//! rotation, from the spectra the sweep kept at every speed
//! ([`crate::analysis::waterfall::sweep_with_spectra`]), as a colour map.
//!
//! The map is an egui [`egui::ColorImage`] (one pixel per sweep speed × spectral bin) uploaded
//! once as a texture ([`egui::TextureHandle`]) and shown in the plot with egui_plot's
//! [`PlotImage`], so a frame draws one textured rectangle, not thousands of cells. Colour:
//! 20 log₁₀(A/A_max) over [−[`DYNAMIC_RANGE_DB`], 0] dB, A_max the largest amplitude of the map
//! (the mean, bin 0, left out as in the Spectrum tab). A cell without a finite value (a speed not
//! swept, a cancelled sweep) stays dark grey. The hover readout gives the speed, order,
//! frequency f = order · n/60 and amplitude of the cell under the cursor; a click picks its
//! speed.

use super::spectrum::display_unit;
use super::{clicked_x, colour_key, colours, jump, Clickable, TabAction, TabInputs};
use crate::analysis::spectrum::Signal;
use crate::analysis::sweep::SweepRow;
use crate::analysis::waterfall::Waterfall;
use eframe::egui;
use egui_plot::{HLine, Plot, PlotImage, PlotPoint};

/// Decibels below the map's largest amplitude drawn darkest.
pub const DYNAMIC_RANGE_DB: f64 = 60.0;
/// Largest side of the map [pixels] (the smallest texture side every wgpu adapter and WebGL 2
/// accept).
pub const MAX_SIDE: usize = 2048;
/// Colour of a cell without data.
const NO_DATA: egui::Color32 = egui::Color32::from_gray(40);

/// The amplitudes of one signal on the grid speed × bin.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub signal: Signal,
    /// Speed of column 0 [rpm] and the speed step [rpm].
    pub rpm0: f64,
    pub step_rpm: f64,
    pub columns: usize,
    /// Order of one bin (row r holds bin r + 1, order (r + 1) · `bin_order`).
    pub bin_order: f64,
    pub rows: usize,
    /// Amplitudes (SI unit of the signal), column-major: `values[c * rows + r]`; `NaN`: no data.
    pub values: Vec<f64>,
    /// The largest amplitude of the map (SI unit of the signal).
    pub largest: f64,
}

/// The cell under a plot point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    pub rpm: f64,
    pub order: f64,
    pub frequency_hz: f64,
    /// Amplitude in the signal's SI unit; `None` without data.
    pub amplitude: Option<f64>,
}

impl Grid {
    /// The grid of `signal` over the waterfall's columns (speeds on a uniform grid of step
    /// `step_rpm`, as the sweep's); `Err` says why there is none.
    pub fn new(w: &Waterfall, signal: Signal, step_rpm: f64) -> Result<Self, String> {
        let spectra: Vec<(f64, &crate::analysis::spectrum::Spectrum)> = w
            .columns
            .iter()
            .filter_map(|c| Some((c.rpm, c.spectra.iter().find(|s| s.signal == signal)?)))
            .filter(|(rpm, _)| rpm.is_finite())
            .collect();
        let Some(&(rpm0, first)) = spectra.first() else {
            return Err(format!(
                "the sweep kept no spectrum of the {}",
                signal.label()
            ));
        };
        let bin_order = first.resolution_hz() / first.rotation_hz;
        let last = spectra.last().map_or(rpm0, |(r, _)| *r);
        if !(bin_order.is_finite() && bin_order > 0.0 && step_rpm > 0.0) {
            return Err("the spectra have no frequency resolution".into());
        }
        let columns = ((last - rpm0) / step_rpm).round() as usize + 1;
        let max_order = spectra
            .iter()
            .flat_map(|(_, s)| s.lines.iter().map(|l| l.order))
            .filter(|o| o.is_finite())
            .fold(0.0, f64::max);
        let rows = (max_order / bin_order).round() as usize;
        if columns > MAX_SIDE || rows > MAX_SIDE || rows == 0 {
            return Err(format!(
                "a map of {columns} speeds × {rows} bins; it is drawn for 1 … {MAX_SIDE} of each \
                 (sweep fewer speeds)"
            ));
        }
        let mut values = vec![f64::NAN; columns * rows];
        for (rpm, s) in &spectra {
            let c = ((rpm - rpm0) / step_rpm).round() as usize;
            for l in &s.lines {
                let r = (l.order / bin_order).round() as usize;
                if (1..=rows).contains(&r) && c < columns && l.amplitude.is_finite() {
                    values[c * rows + r - 1] = l.amplitude;
                }
            }
        }
        let largest = values
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        Ok(Self {
            signal,
            rpm0,
            step_rpm,
            columns,
            bin_order,
            rows,
            values,
            largest,
        })
    }

    /// The cell at plot point (`rpm`, `order`), if inside the map.
    pub fn cell(&self, rpm: f64, order: f64) -> Option<Cell> {
        let c = ((rpm - self.rpm0) / self.step_rpm).round();
        let r = (order / self.bin_order).round();
        if !(c >= 0.0 && (c as usize) < self.columns && r >= 1.0 && (r as usize) <= self.rows) {
            return None;
        }
        let (c, r) = (c as usize, r as usize);
        let rpm = self.rpm0 + c as f64 * self.step_rpm;
        let order = r as f64 * self.bin_order;
        let v = self.values[c * self.rows + r - 1];
        Some(Cell {
            rpm,
            order,
            frequency_hz: order * rpm / 60.0,
            amplitude: v.is_finite().then_some(v),
        })
    }

    /// The colour map: one pixel per cell, the highest order in the top row.
    pub fn image(&self) -> egui::ColorImage {
        let mut pixels = Vec::with_capacity(self.columns * self.rows);
        for row in (0..self.rows).rev() {
            for c in 0..self.columns {
                pixels.push(colour(self.values[c * self.rows + row], self.largest));
            }
        }
        egui::ColorImage::new([self.columns, self.rows], pixels)
    }

    /// Centre and size of the map in plot coordinates (rpm, order): each cell centred on its
    /// speed and bin.
    fn placement(&self) -> (PlotPoint, egui::Vec2) {
        let width = self.columns as f64 * self.step_rpm;
        let height = self.rows as f64 * self.bin_order;
        let centre = PlotPoint::new(
            self.rpm0 - 0.5 * self.step_rpm + 0.5 * width,
            0.5 * self.bin_order + 0.5 * height,
        );
        (centre, egui::vec2(width as f32, height as f32))
    }
}

/// The colour of amplitude `a` on a map whose largest amplitude is `largest`: dark blue at
/// −[`DYNAMIC_RANGE_DB`] dB and below, through teal and yellow, to red at 0 dB.
pub fn colour(a: f64, largest: f64) -> egui::Color32 {
    if !(a.is_finite() && largest > 0.0) {
        return NO_DATA;
    }
    let db = 20.0 * (a.max(1e-300) / largest).log10();
    let t = ((db + DYNAMIC_RANGE_DB) / DYNAMIC_RANGE_DB).clamp(0.0, 1.0) as f32;
    const STOPS: [[f32; 3]; 4] = [
        [20.0, 20.0, 90.0],
        [30.0, 160.0, 160.0],
        [240.0, 220.0, 60.0],
        [220.0, 40.0, 40.0],
    ];
    let x = t * (STOPS.len() - 1) as f32;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let mix = |k: usize| (STOPS[i][k] + (STOPS[i + 1][k] - STOPS[i][k]) * f).round() as u8;
    egui::Color32::from_rgb(mix(0), mix(1), mix(2))
}

/// State of the Waterfall tab.
#[derive(Default)]
pub struct WaterfallTab {
    waterfall: Option<Waterfall>,
    /// Speed step of the sweep [rpm].
    step_rpm: f64,
    /// Speeds left out because their run did not converge.
    unconverged: usize,
    pub signal: Option<Signal>,
    /// The grid of the chosen signal and its texture (made again when either changes).
    grid: Option<Result<Grid, String>>,
    texture: Option<egui::TextureHandle>,
    /// The cell under the cursor in the last frame.
    hovered: Option<Cell>,
    plot: Clickable,
}

impl WaterfallTab {
    /// A new sweep started.
    pub fn clear(&mut self) {
        self.waterfall = None;
        self.grid = None;
        self.texture = None;
        self.hovered = None;
    }

    /// The spectra of a finished sweep of speed step `step_rpm`; the speeds whose `rows` did
    /// not reach their steady state are left out (drawn as no data, and counted).
    pub fn set(&mut self, mut waterfall: Waterfall, step_rpm: f64, rows: &[SweepRow]) {
        self.clear();
        let unconverged: Vec<f64> = rows
            .iter()
            .filter(|r| !r.converged)
            .map(|r| r.rpm)
            .collect();
        let before = waterfall.columns.len();
        waterfall.columns.retain(|c| !unconverged.contains(&c.rpm));
        self.unconverged = before - waterfall.columns.len();
        self.waterfall = Some(waterfall);
        self.step_rpm = step_rpm;
    }

    /// Whether a sweep's spectra have arrived.
    pub fn has_data(&self) -> bool {
        self.waterfall.is_some()
    }

    /// The grid drawn (once the tab was drawn).
    pub fn grid(&self) -> Option<&Grid> {
        self.grid.as_ref().and_then(|g| g.as_ref().ok())
    }

    /// The hover readout's cell of the last frame.
    pub fn hovered(&self) -> Option<Cell> {
        self.hovered
    }

    /// Where the plot point (rpm, order) was drawn [pt] in the last frame.
    pub fn screen_position(&self, rpm: f64, order: f64) -> Option<egui::Pos2> {
        self.plot.screen_position(rpm, order)
    }

    /// The signals the waterfall has, in its order.
    fn signals(&self) -> Vec<Signal> {
        self.waterfall
            .as_ref()
            .and_then(|w| w.columns.first())
            .map_or_else(Vec::new, |c| c.spectra.iter().map(|s| s.signal).collect())
    }

    pub fn ui(&mut self, ui: &mut egui::Ui, inputs: &TabInputs<'_>) -> Option<TabAction> {
        if self.waterfall.is_none() {
            ui.label(if inputs.sweep_rows.is_empty() {
                "Waterfall: run a speed sweep (Speed sweep tab) first; its spectra come with it."
            } else {
                "Waterfall: waiting for the sweep's spectra."
            });
            return None;
        }
        let signal = self.choose_signal(ui)?;
        let (grid, texture) = match (&self.grid, &self.texture) {
            (Some(Ok(g)), Some(t)) => (g, t),
            (Some(Err(e)), _) => {
                ui.label(format!("Waterfall: {e}"));
                return None;
            }
            _ => return None,
        };
        let (unit, scale) = display_unit(signal);
        describe_map(ui, signal, grid, self.unconverged, unit, scale);
        hover_readout(ui, self.hovered, unit, scale);
        let shown = show_map(ui, grid, texture, inputs);
        self.plot.drawn(shown.transform);
        crate::app::legend::mark_frame(ui, "waterfall", shown.response.rect);
        let (hovered, clicked) = shown.inner;
        self.hovered = if shown.response.hovered() {
            hovered
        } else {
            None
        };
        jump(clicked)
    }

    /// The signal chooser (the one chosen before if the waterfall still has it, else the
    /// first); rebuilds the grid and texture when the signal changed or none was built yet.
    /// `None` when the waterfall has no signal.
    fn choose_signal(&mut self, ui: &mut egui::Ui) -> Option<Signal> {
        let signals = self.signals();
        let mut signal = self
            .signal
            .filter(|s| signals.contains(s))
            .or_else(|| signals.first().copied())?;
        ui.horizontal(|ui| {
            ui.label("signal");
            egui::ComboBox::from_id_salt("waterfall_signal")
                .selected_text(signal.label())
                .show_ui(ui, |ui| {
                    for s in &signals {
                        ui.selectable_value(&mut signal, *s, s.label());
                    }
                });
        });
        if self.signal != Some(signal) || self.grid.is_none() {
            self.signal = Some(signal);
            self.rebuild(ui.ctx(), signal);
        }
        Some(signal)
    }

    /// The grid and texture of `signal`.
    fn rebuild(&mut self, ctx: &egui::Context, signal: Signal) {
        self.texture = None;
        let grid = match &self.waterfall {
            Some(w) => Grid::new(w, signal, self.step_rpm),
            None => return,
        };
        if let Ok(g) = &grid {
            self.texture =
                Some(ctx.load_texture("waterfall", g.image(), egui::TextureOptions::NEAREST));
        }
        self.grid = Some(grid);
    }
}

/// The line that says what the map shows (signal, size, colour scale, A_max in the display
/// `unit` at `scale` per SI unit, the speeds left out) and the colour key.
fn describe_map(
    ui: &mut egui::Ui,
    signal: Signal,
    grid: &Grid,
    unconverged: usize,
    unit: &str,
    scale: f64,
) {
    ui.label(format!(
        "Waterfall of the {}: {} speeds × orders up to {:.0}; colour 20 log10(A / A_max) from \
         -{DYNAMIC_RANGE_DB:.0} dB (dark blue) to 0 dB (red), A_max = {:.4} {unit}; grey: no data{}",
        signal.label(),
        grid.columns,
        grid.rows as f64 * grid.bin_order,
        grid.largest * scale,
        if unconverged > 0 {
            format!(" ({unconverged} speeds not converged, left out)")
        } else {
            String::new()
        }
    ));
    colour_key(
        ui,
        "waterfall",
        &[
            ("-60 dB", colour(1e-3, 1.0)),
            ("-40 dB", colour(1e-2, 1.0)),
            ("-20 dB", colour(1e-1, 1.0)),
            ("0 dB", colour(1.0, 1.0)),
            ("mesh orders k z_p", colours::MESH_ORDER),
            ("live run's speed", colours::CURRENT),
        ],
    );
}

/// The hover readout: speed, order, frequency and amplitude (in the display `unit` at `scale`
/// per SI unit) of the cell `hovered` in the last frame, or how to use the map.
fn hover_readout(ui: &mut egui::Ui, hovered: Option<Cell>, unit: &str, scale: f64) {
    ui.label(match hovered {
        Some(c) => format!(
            "n = {:.0} rpm, order {:.2}, f = {:.1} Hz, amplitude {}",
            c.rpm,
            c.order,
            c.frequency_hz,
            c.amplitude.map_or("no data".to_string(), |a| format!(
                "{:.4} {unit}",
                a * scale
            ))
        ),
        None => "hover over the map for its values; click to run that speed".to_string(),
    });
}

/// The map as one image in the plot, with the mesh orders k z_p and the live run's speed; the
/// plot's inner value is the cell under the pointer and the speed clicked [rpm], if any.
fn show_map(
    ui: &mut egui::Ui,
    grid: &Grid,
    texture: &egui::TextureHandle,
    inputs: &TabInputs<'_>,
) -> egui_plot::PlotResponse<(Option<Cell>, Option<f64>)> {
    let (centre, size) = grid.placement();
    let image = PlotImage::new("waterfall", texture.id(), centre, size);
    let current = inputs.current_rpm;
    let z_p = inputs.pinion_teeth;
    let top = grid.rows as f64 * grid.bin_order;
    crate::app::plot_axes::with_ticks(
        Plot::new("waterfall")
            .x_axis_label("pinion speed [rpm]")
            .y_axis_label("order of the pinion rotation [-]"),
    )
    .show(ui, |p| {
        p.image(image);
        let mut k = 1.0;
        while k * z_p <= top {
            p.hline(
                HLine::new("mesh orders", k * z_p)
                    .color(colours::MESH_ORDER.gamma_multiply(0.5))
                    .width(1.0),
            );
            k += 1.0;
        }
        if current.is_finite() {
            p.vline(egui_plot::VLine::new("live run", current).color(colours::CURRENT));
        }
        let hovered = p.pointer_coordinate().and_then(|c| grid.cell(c.x, c.y));
        (hovered, clicked_x(p))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::spectrum::{SpectralLine, Spectrum, Window};
    use crate::analysis::waterfall::SpeedSpectra;

    fn spectrum(rpm: f64, amplitudes: &[f64]) -> Spectrum {
        let f1 = rpm / 60.0;
        // Bins one order apart: N Δt = 1/f_1.
        let n = 2 * amplitudes.len();
        Spectrum {
            signal: Signal::TransmissionError,
            window: Window::Rectangular,
            periods: 1.0,
            fundamental_hz: f1,
            rotation_hz: f1,
            sample_step: 1.0 / (f1 * n as f64),
            samples: n,
            lines: amplitudes
                .iter()
                .enumerate()
                .map(|(k, a)| SpectralLine {
                    bin: k,
                    order: k as f64,
                    frequency_hz: k as f64 * f1,
                    amplitude: *a,
                    phase: 0.0,
                })
                .collect(),
        }
    }

    #[test]
    fn each_cell_holds_its_speed_and_bins_amplitude_and_a_missing_speed_has_none() {
        // Speeds 1000, 1100, (1200 missing), 1300; orders 0 … 3, amplitude = rpm/1000 + order.
        let w = Waterfall {
            columns: [1000.0, 1100.0, 1300.0]
                .iter()
                .map(|&rpm| SpeedSpectra {
                    rpm,
                    spectra: vec![spectrum(
                        rpm,
                        &(0..4).map(|k| rpm / 1000.0 + k as f64).collect::<Vec<_>>(),
                    )],
                })
                .collect(),
        };
        let g = Grid::new(&w, Signal::TransmissionError, 100.0).expect("grid");
        assert_eq!((g.columns, g.rows), (4, 3));
        assert!((g.bin_order - 1.0).abs() < 1e-12);
        let c = g.cell(1290.0, 2.2).expect("inside");
        assert_eq!((c.rpm, c.order), (1300.0, 2.0));
        assert!((c.amplitude.expect("data") - 3.3).abs() < 1e-12);
        assert!((c.frequency_hz - 2.0 * 1300.0 / 60.0).abs() < 1e-9);
        assert_eq!(g.cell(1200.0, 1.0).expect("inside").amplitude, None);
        assert!(
            g.cell(1000.0, 0.2).is_none(),
            "the mean (bin 0) is not drawn"
        );
        assert!(g.cell(1500.0, 1.0).is_none());
        // The image: the top row is the highest order, the missing speed grey, the largest
        // amplitude (1300 rpm, order 3) red.
        let img = g.image();
        assert_eq!(img.size, [4, 3]);
        assert_eq!(img.pixels[3], colour(1.0, 1.0));
        assert_eq!(img.pixels[2], NO_DATA);
    }

    #[test]
    fn a_speed_that_did_not_converge_is_left_out_of_the_map_and_counted() {
        let row = |rpm: f64, converged: bool| SweepRow {
            rpm,
            pinion_normal_pp_n: 1.0,
            pinion_frictional_pp_n: 1.0,
            gear_normal_pp_n: 1.0,
            gear_frictional_pp_n: 1.0,
            max_tooth_force_n: 1.0,
            converged,
            cycles: 10,
            mean_rpm: rpm,
            contact_loss_fraction: 0.0,
            min_back_flank_clearance_m: 1e-4,
        };
        let w = Waterfall {
            columns: [1000.0, 1100.0, 1200.0]
                .iter()
                .map(|&rpm| SpeedSpectra {
                    rpm,
                    spectra: vec![spectrum(rpm, &[1.0, 2.0, 3.0])],
                })
                .collect(),
        };
        let mut tab = WaterfallTab::default();
        let rows = [row(1000.0, true), row(1100.0, false), row(1200.0, true)];
        tab.set(w.clone(), 100.0, &rows);
        assert_eq!(tab.unconverged, 1);
        let g = Grid::new(
            tab.waterfall.as_ref().expect("kept"),
            Signal::TransmissionError,
            100.0,
        )
        .expect("grid");
        assert_eq!(g.columns, 3);
        assert_eq!(g.cell(1100.0, 1.0).expect("inside").amplitude, None);
        assert_eq!(g.cell(1200.0, 1.0).expect("inside").amplitude, Some(2.0));
    }

    #[test]
    fn the_colour_ramp_runs_from_the_floor_to_red_and_greys_what_is_not_finite() {
        assert_eq!(colour(1.0, 1.0), egui::Color32::from_rgb(220, 40, 40));
        assert_eq!(colour(1e-6, 1.0), egui::Color32::from_rgb(20, 20, 90));
        assert_eq!(colour(0.0, 1.0), egui::Color32::from_rgb(20, 20, 90));
        assert_eq!(colour(f64::NAN, 1.0), NO_DATA);
        assert_eq!(colour(1.0, 0.0), NO_DATA);
    }
}
