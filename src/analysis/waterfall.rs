//! Waterfall of a speed sweep: the amplitude spectra of [`super::spectrum`] at every
//! speed of a sweep, amplitude over speed × order (and speed × Hz, f = order · n/60).
//!
//! Each speed's spectra are taken from the very steady-state run its [`SweepRow`] comes from
//! ([`super::sweep::sweep_runs`]): no second run, and the rows are those of
//! [`super::sweep::sweep`] bit for bit. The record is the run's history over its
//! `output_cycles` whole mesh cycles, transformed exactly as `gearscope spectrum` does
//! ([`run_spectra`]: rectangular window over whole periods, Hann otherwise, and said so in
//! [`Spectrum::window`]). Only the lines up to [`WaterfallSettings::max_order`] are kept, so
//! a 641-speed sweep holds 641 × signals × (a few hundred) lines, not whole spectra.

use super::spectrum::{run_spectra, Signal, Spectrum, SpectrumSettings};
use super::sweep::{sweep_runs, SweepProgress, SweepRow, SweepSettings};
use crate::compliance::MeshForceModel;
use crate::{Error, Params, Result};
use std::sync::atomic::AtomicBool;

/// What the waterfall keeps at each speed.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterfallSettings {
    /// The signals, in the order of [`SpeedSpectra::spectra`].
    pub signals: Vec<Signal>,
    /// Highest order of the pinion rotation kept (the mesh order is z_p); 0 < max_order ≤ 1e4.
    pub max_order: f64,
}

impl WaterfallSettings {
    /// Every signal, up to the fifth mesh harmonic (5 z_p), as `gearscope spectrum` reports.
    pub fn for_params(params: &Params) -> Self {
        Self {
            signals: Signal::ALL.to_vec(),
            max_order: 5.0 * f64::from(params.pinion.teeth),
        }
    }

    /// Checks `max_order` (finite, in (0, 1e4]) before any work.
    pub fn validate(&self) -> Result<()> {
        if !(self.max_order.is_finite() && self.max_order > 0.0 && self.max_order <= 1e4) {
            return Err(Error::out_of_range(
                "max_order",
                self.max_order,
                "finite, > 0 and <= 10000 (orders of the pinion rotation)",
            ));
        }
        Ok(())
    }
}

/// The spectra of one speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpeedSpectra {
    /// Requested pinion speed n_p [rpm] (the row's `rpm`).
    pub rpm: f64,
    /// One per signal of [`WaterfallSettings::signals`], same order, lines up to `max_order`.
    pub spectra: Vec<Spectrum>,
}

/// The spectra of every finished speed of a sweep.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Waterfall {
    /// Sorted by rpm.
    pub columns: Vec<SpeedSpectra>,
}

/// One long-format row of a waterfall: (rpm, signal, order, frequency, amplitude).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaterfallPoint {
    pub rpm: f64,
    pub signal: Signal,
    /// Order of the pinion rotation.
    pub order: f64,
    /// Frequency [Hz].
    pub frequency_hz: f64,
    /// Single-sided amplitude in the signal's unit (order 0: the signed mean).
    pub amplitude: f64,
}

impl Waterfall {
    /// The amplitude of `signal` at `order` over speed: (rpm, amplitude) for each column that has
    /// the signal and a line within half a bin of `order`.
    pub fn order_track(&self, signal: Signal, order: f64) -> Vec<(f64, f64)> {
        self.columns
            .iter()
            .filter_map(|c| {
                let s = c.spectra.iter().find(|s| s.signal == signal)?;
                Some((c.rpm, s.at_order(order)?.amplitude))
            })
            .collect()
    }

    /// Every line of every column, in long format (columns by rpm, then signals, then order).
    pub fn points(&self) -> impl Iterator<Item = WaterfallPoint> + '_ {
        self.columns.iter().flat_map(|c| {
            c.spectra.iter().flat_map(move |s| {
                s.lines.iter().map(move |l| WaterfallPoint {
                    rpm: c.rpm,
                    signal: s.signal,
                    order: l.order,
                    frequency_hz: l.frequency_hz,
                    amplitude: l.amplitude,
                })
            })
        })
    }
}

/// The spectra of `settings.signals` of one run, lines up to `max_order`.
pub fn speed_spectra(
    rpm: f64,
    run: &super::steady_state::SteadyState,
    params: &Params,
    settings: &WaterfallSettings,
) -> Result<SpeedSpectra> {
    let mut spectra = run_spectra(run, params, &settings.signals, &SpectrumSettings::default())?;
    for s in &mut spectra {
        s.lines.retain(|l| l.order <= settings.max_order + 1e-9);
    }
    Ok(SpeedSpectra { rpm, spectra })
}

/// [`super::sweep::sweep`] that also keeps the spectra of each speed's steady-state run (module
/// docs): the same rows bit for bit and the waterfall of the finished speeds (all of them
/// unless cancelled), both sorted by rpm.
pub fn sweep_with_spectra(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &SweepSettings,
    spectra: &WaterfallSettings,
    progress: &(dyn Fn(SweepProgress) + Sync),
    cancel: &AtomicBool,
) -> Result<(Vec<SweepRow>, Waterfall)> {
    spectra.validate()?;
    let pairs = sweep_runs(
        model,
        params,
        settings,
        &|rpm, run| speed_spectra(rpm, run, params, spectra),
        progress,
        cancel,
    )?;
    let (rows, columns) = pairs.into_iter().unzip();
    Ok((rows, Waterfall { columns }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_max_order_outside_its_range_is_refused_by_name() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 2e4] {
            let s = WaterfallSettings {
                signals: vec![Signal::TransmissionError],
                max_order: bad,
            };
            let e = s.validate().unwrap_err().to_string();
            assert!(e.contains("max_order"), "{e}");
        }
    }
}
