//! The *Spectrum* tab: bars of the single-sided amplitude spectrum of one signal of the current
//! steady-state run ([`crate::analysis::spectrum`]), x in orders of the pinion rotation or in
//! Hz, the mesh orders k·z_p marked, amplitudes in the signal's own unit (the transmission error
//! in µm, as its trace). The mean A_0 is printed, not drawn: it would dwarf the harmonics.

use super::{colour_key, colours};
use crate::analysis::spectrum::{Signal, Spectrum, Window};
use crate::app::worker::RunSpectra;
use eframe::egui;
use egui_plot::{Bar, BarChart, Plot, Text, VLine};

/// Highest mesh harmonic the bars may reach (the control's range).
pub const MAX_MESH_HARMONIC: u32 = 20;

/// The spectra of one run.
struct Shown {
    /// Pinion speed [rpm] and teeth z_p (the mesh order).
    rpm: f64,
    pinion_teeth: u32,
    spectra: RunSpectra,
}

/// State of the Spectrum tab.
pub struct SpectrumTab {
    /// The run's spectra; `None` before the first dynamic run.
    data: Option<Shown>,
    pub signal: Signal,
    /// x in Hz (else in orders of the pinion rotation).
    pub in_hz: bool,
    /// Bars up to this mesh harmonic k (order k·z_p).
    pub mesh_harmonics: u32,
    /// The bars drawn in the last frame: (x in the shown unit, amplitude in the shown unit).
    bars: Vec<[f64; 2]>,
}

impl Default for SpectrumTab {
    fn default() -> Self {
        Self {
            data: None,
            signal: Signal::TransmissionError,
            in_hz: false,
            mesh_harmonics: 5,
            bars: Vec::new(),
        }
    }
}

/// The unit an amplitude of `signal` is shown in, and the factor from its SI unit.
pub fn display_unit(signal: Signal) -> (&'static str, f64) {
    match signal {
        Signal::TransmissionError => ("µm", 1e6),
        s => (s.unit(), 1.0),
    }
}

/// Bars of `spectrum` (bin 0, the mean, left out) up to `max_order`: (x, amplitude) with x in
/// Hz or orders and the amplitude scaled by `scale`; lines that are not finite are left out.
pub fn bars(spectrum: &Spectrum, max_order: f64, in_hz: bool, scale: f64) -> Vec<[f64; 2]> {
    spectrum
        .lines
        .iter()
        .filter(|l| l.bin > 0 && l.order <= max_order + 1e-9)
        .map(|l| {
            let x = if in_hz { l.frequency_hz } else { l.order };
            [x, l.amplitude * scale]
        })
        .filter(|[x, y]| x.is_finite() && y.is_finite())
        .collect()
}

impl SpectrumTab {
    /// The spectra of a new run at `rpm` of a pinion with `pinion_teeth` teeth; keeps the
    /// chosen signal when the run has it.
    pub fn set(&mut self, rpm: f64, pinion_teeth: u32, spectra: RunSpectra) {
        if let Some(first) = spectra.spectra.first() {
            if !spectra.spectra.iter().any(|s| s.signal == self.signal) {
                self.signal = first.signal;
            }
        }
        self.data = Some(Shown {
            rpm,
            pinion_teeth,
            spectra,
        });
    }

    /// The bars drawn in the last frame (x in Hz when [`SpectrumTab::in_hz`], else in orders;
    /// amplitudes in [`display_unit`]).
    pub fn drawn_bars(&self) -> &[[f64; 2]] {
        &self.bars
    }

    /// The spectrum of the chosen signal, if the run has one.
    pub fn shown_spectrum(&self) -> Option<&Spectrum> {
        let d = self.data.as_ref()?;
        d.spectra.spectra.iter().find(|s| s.signal == self.signal)
    }

    pub fn ui(&mut self, ui: &mut egui::Ui) {
        self.bars.clear();
        match self.data.take() {
            Some(shown) => {
                self.draw(ui, &shown);
                self.data = Some(shown);
            }
            None => {
                ui.label("Spectrum: no dynamic steady-state run yet (choose the dynamic solver).");
            }
        }
    }

    fn draw(&mut self, ui: &mut egui::Ui, shown: &Shown) {
        let (rpm, z_p, data) = (shown.rpm, f64::from(shown.pinion_teeth), &shown.spectra);
        let (signal, in_hz, harmonics) = self.controls(ui, data);
        for note in &data.notes {
            ui.weak(note.as_str());
        }
        let Some(spectrum) = data.spectra.iter().find(|s| s.signal == signal) else {
            return;
        };
        let (unit, scale) = display_unit(spectrum.signal);
        ui.label(format!(
            "Spectrum of the {} at {rpm:.0} rpm: {}; mean A0 = {:.4} {unit} (not drawn)",
            spectrum.signal.label(),
            window_text(spectrum),
            spectrum.mean() * scale
        ));
        let max_order = f64::from(harmonics) * z_p + 0.5 * z_p;
        let drawn = bars(spectrum, max_order, in_hz, scale);
        // One bin's width in the x unit, drawn at 80 %.
        let bin = if in_hz {
            spectrum.resolution_hz()
        } else {
            spectrum.resolution_hz() / spectrum.rotation_hz
        };
        let x_per_order = if in_hz { spectrum.rotation_hz } else { 1.0 };
        colour_key(
            ui,
            "spectrum",
            &[
                (&format!("amplitude [{unit}]"), colours::BARS),
                ("mesh orders k z_p", colours::MESH_ORDER),
            ],
        );
        let chart = BarChart::new(
            spectrum.signal.label(),
            drawn
                .iter()
                .map(|&[x, y]| Bar::new(x, y).width(0.8 * bin))
                .collect(),
        )
        .color(colours::BARS);
        let top = drawn.iter().map(|b| b[1]).fold(0.0, f64::max);
        let shown = crate::app::plot_axes::with_ticks(
            Plot::new("spectrum")
                .x_axis_label(if in_hz {
                    "frequency [Hz]"
                } else {
                    "order of the pinion rotation [-]"
                })
                .y_axis_label(format!("amplitude [{unit}]")),
        )
        .show(ui, |p| {
            p.bar_chart(chart);
            for k in 1..=harmonics {
                let x = f64::from(k) * z_p * x_per_order;
                p.vline(
                    VLine::new("mesh orders", x)
                        .color(colours::MESH_ORDER.gamma_multiply(0.6))
                        .width(1.0),
                );
                p.text(
                    Text::new(
                        "mesh orders",
                        egui_plot::PlotPoint::new(x, 1.05 * top),
                        format!("{k} z_p"),
                    )
                    .color(colours::MESH_ORDER),
                );
            }
        });
        crate::app::legend::mark_frame(ui, "spectrum", shown.response.rect);
        self.bars = drawn;
    }

    /// The signal combo, the x unit and the order range; returns them as chosen.
    fn controls(&mut self, ui: &mut egui::Ui, data: &RunSpectra) -> (Signal, bool, u32) {
        ui.horizontal(|ui| {
            ui.label("signal");
            egui::ComboBox::from_id_salt("spectrum_signal")
                .selected_text(self.signal.label())
                .show_ui(ui, |ui| {
                    for s in &data.spectra {
                        ui.selectable_value(&mut self.signal, s.signal, s.signal.label());
                    }
                });
            ui.separator();
            ui.selectable_value(&mut self.in_hz, false, "orders");
            ui.selectable_value(&mut self.in_hz, true, "Hz");
            ui.separator();
            let label = ui.label("up to mesh harmonic");
            ui.add(egui::DragValue::new(&mut self.mesh_harmonics).range(1..=MAX_MESH_HARMONIC))
                .labelled_by(label.id);
        });
        (self.signal, self.in_hz, self.mesh_harmonics)
    }
}

/// How the record was weighted, for the tab's line.
fn window_text(s: &Spectrum) -> String {
    match s.window {
        Window::Rectangular => format!("{:.0} whole periods, no window (no leakage)", s.periods),
        Window::Hann => format!(
            "windowed (Hann): the record is {:.3} periods, not a whole number; amplitudes \
             corrected by the window's gain, neighbouring bins leak",
            s.periods
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::spectrum::SpectralLine;

    #[test]
    fn bars_leave_out_the_mean_what_is_above_the_order_range_and_what_is_not_finite() {
        let f1 = 10.0;
        let line = |bin: usize, amplitude: f64| SpectralLine {
            bin,
            order: bin as f64 * 0.5,
            frequency_hz: bin as f64 * 0.5 * f1,
            amplitude,
            phase: 0.0,
        };
        let s = Spectrum {
            signal: Signal::TransmissionError,
            window: Window::Rectangular,
            periods: 2.0,
            fundamental_hz: f1,
            rotation_hz: f1,
            sample_step: 0.01,
            samples: 20,
            lines: vec![
                line(0, 5e-6),
                line(1, 1e-6),
                line(2, f64::NAN),
                line(3, 2e-6),
                line(4, 3e-6),
            ],
        };
        let (_, scale) = display_unit(Signal::TransmissionError);
        // Orders 0.5 … 1.5 kept (≤ 1.5), in µm; order 1's NaN left out.
        let b = bars(&s, 1.5, false, scale);
        assert_eq!(b.len(), 2);
        assert_eq!(b[0][0], 0.5);
        assert!((b[0][1] - 1.0).abs() < 1e-9 && (b[1][1] - 2.0).abs() < 1e-9);
        // In Hz: x = order · f_1.
        let hz = bars(&s, 1.5, true, scale);
        assert_eq!((hz[0][0], hz[1][0]), (5.0, 15.0));
    }
}
