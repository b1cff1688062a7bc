//! Amplitude spectra of a steady-state run's signals, in orders of the pinion rotation and in Hz.
//!
//! # Record and period
//! A steady-state history ([`super::steady_state::TimeHistory`]) is sampled at the fixed step
//! Δt = `time_step` · `output_every` over `output_cycles` mesh cycles of period
//! T_z = 2π/(Ω z_p) = `steps_per_mesh_cycle` · `time_step` (Ω the requested pinion speed, the
//! input's constant speed). For the ideal pair (identical teeth, no errors) every signal of the
//! mesh — transmission error, bearing forces, shaft torques — repeats with T_z, so a record of
//! N samples covering P = N Δt / T_z whole mesh cycles is periodic: its discrete Fourier
//! transform X_k = Σ x_n e^{−2πi kn/N} has no leakage, and bin k sits exactly at the frequency
//! f_k = k/(N Δt), order k/(N Δt f_1) with f_1 = Ω/2π the pinion rotation frequency. The mesh
//! order is z_p; its harmonics are the bins k = j·P.
//!
//! A single tooth's force repeats only once per revolution of its gear. For the ideal pair it is
//! rebuilt over one whole revolution from one mesh cycle of the history: tooth k is tooth 0
//! turned by k pitches in the direction of rotation ([`crate::contact::Contact`]), so
//! F_j(t + c T_z) = F_{j+c}(t) ([`tooth_force_record`]). Its fundamental is order 1 (pinion
//! tooth) or z_p/z_g (gear tooth).
//!
//! # Amplitudes
//! Single-sided amplitudes in the signal's own unit: A_0 = X_0/N (the mean, signed),
//! A_k = 2|X_k|/N for 0 < k < N/2, A_{N/2} = |X_{N/2}|/N; phase φ_k = arg X_k, so that
//! x(t) = A_0 + Σ A_k cos(2π f_k t + φ_k) with t from the record's first sample
//! ([`Spectrum::rebuild`]).
//!
//! When the record is not a whole number of periods (e.g. `output_every` does not divide the
//! output steps) it is multiplied by the periodic Hann window w_n = ½(1 − cos 2πn/N) and the
//! amplitudes are divided by the window's coherent gain Σw/N = ½ (A_k = 2|X_k|/Σw); the result
//! says so ([`Window::Hann`]) and cannot be rebuilt into the signal.
//!
//! The FFT is [`realfft`] (a real-to-complex layer over rustfft, both well kept and pure Rust;
//! for a real record it does half the work of a complex FFT).

use super::steady_state::{HistorySample, SteadyState};
use crate::dynamics::state::idx;
use crate::{Error, Params, Result};
use realfft::RealFftPlanner;
use std::f64::consts::TAU;

/// The signals of a run that have a spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Signal {
    /// Transmission error g_p Γ_p − g_g Γ_g [m].
    TransmissionError,
    /// Elastic normal force F_i on pinion tooth 0 over one pinion revolution [N].
    PinionToothForce,
    /// Elastic normal force F_i on gear tooth 0 over one gear revolution [N].
    GearToothForce,
    /// Bearing force on the pinion, normal direction (eq 39) [N].
    PinionBearingNormal,
    /// Bearing force on the pinion, frictional direction (eq 40) [N].
    PinionBearingFrictional,
    /// Bearing force on the gear, normal direction [N].
    GearBearingNormal,
    /// Bearing force on the gear, frictional direction [N].
    GearBearingFrictional,
    /// Input shaft torque M_p = c_1 (Γ_1 − Γ_p) + d_1 (Γ̇_1 − Γ̇_p) (eq 18) [N m].
    InputShaftTorque,
    /// Output shaft torque M_g = c_2 (Γ_g − Γ_2) + d_2 (Γ̇_g − Γ̇_2) (eq 19) [N m].
    OutputShaftTorque,
}

/// Groups of signals as the CLI's `--signal` names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SignalGroup {
    TransmissionError,
    ToothForce,
    BearingForce,
    ShaftTorque,
}

impl SignalGroup {
    /// The signals of the group.
    pub fn signals(self) -> &'static [Signal] {
        match self {
            SignalGroup::TransmissionError => &[Signal::TransmissionError],
            SignalGroup::ToothForce => &[Signal::PinionToothForce, Signal::GearToothForce],
            SignalGroup::BearingForce => &[
                Signal::PinionBearingNormal,
                Signal::PinionBearingFrictional,
                Signal::GearBearingNormal,
                Signal::GearBearingFrictional,
            ],
            SignalGroup::ShaftTorque => &[Signal::InputShaftTorque, Signal::OutputShaftTorque],
        }
    }
}

impl Signal {
    /// Every signal, in display order.
    pub const ALL: [Signal; 9] = [
        Signal::TransmissionError,
        Signal::PinionToothForce,
        Signal::GearToothForce,
        Signal::PinionBearingNormal,
        Signal::PinionBearingFrictional,
        Signal::GearBearingNormal,
        Signal::GearBearingFrictional,
        Signal::InputShaftTorque,
        Signal::OutputShaftTorque,
    ];

    /// Machine name (CSV/JSON).
    pub fn name(self) -> &'static str {
        match self {
            Signal::TransmissionError => "transmission_error",
            Signal::PinionToothForce => "pinion_tooth_force",
            Signal::GearToothForce => "gear_tooth_force",
            Signal::PinionBearingNormal => "pinion_bearing_normal",
            Signal::PinionBearingFrictional => "pinion_bearing_frictional",
            Signal::GearBearingNormal => "gear_bearing_normal",
            Signal::GearBearingFrictional => "gear_bearing_frictional",
            Signal::InputShaftTorque => "input_shaft_torque",
            Signal::OutputShaftTorque => "output_shaft_torque",
        }
    }

    /// Human label.
    pub fn label(self) -> &'static str {
        match self {
            Signal::TransmissionError => "transmission error",
            Signal::PinionToothForce => "pinion tooth force",
            Signal::GearToothForce => "gear tooth force",
            Signal::PinionBearingNormal => "pinion bearing force, normal",
            Signal::PinionBearingFrictional => "pinion bearing force, frictional",
            Signal::GearBearingNormal => "gear bearing force, normal",
            Signal::GearBearingFrictional => "gear bearing force, frictional",
            Signal::InputShaftTorque => "input shaft torque",
            Signal::OutputShaftTorque => "output shaft torque",
        }
    }

    /// SI unit of the signal and of its amplitudes.
    pub fn unit(self) -> &'static str {
        match self {
            Signal::TransmissionError => "m",
            Signal::InputShaftTorque | Signal::OutputShaftTorque => "N m",
            _ => "N",
        }
    }
}

/// How the record was weighted before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Window {
    /// No window: the record is a whole number of periods (no leakage).
    Rectangular,
    /// Periodic Hann window: the record is not a whole number of periods; amplitudes corrected
    /// by the coherent gain ½, neighbouring bins carry leakage.
    Hann,
}

/// Settings of the spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectrumSettings {
    /// A record counts as a whole number of periods when |P − round(P)| ≤ this × P. Default 1e-9
    /// (the history's times are integer multiples of the step: an exact record is exact to
    /// round-off).
    pub periodicity_tolerance: f64,
    /// Largest record length accepted [samples]. Default 2²⁴.
    pub max_samples: usize,
}

impl Default for SpectrumSettings {
    fn default() -> Self {
        Self {
            periodicity_tolerance: 1e-9,
            max_samples: 1 << 24,
        }
    }
}

/// One bin of a spectrum.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpectralLine {
    /// Bin index k.
    pub bin: usize,
    /// Order of the pinion rotation f_k / f_1.
    pub order: f64,
    /// Frequency f_k [Hz].
    pub frequency_hz: f64,
    /// Single-sided amplitude A_k in the signal's unit (A_0: the signed mean).
    pub amplitude: f64,
    /// Phase φ_k = arg X_k [rad] (cosine reference, t from the record's first sample).
    pub phase: f64,
}

/// The amplitude spectrum of one record.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Spectrum {
    pub signal: Signal,
    pub window: Window,
    /// Record length in fundamental periods P (a whole number unless `window` is Hann).
    pub periods: f64,
    /// Fundamental frequency of the signal [Hz] (the mesh frequency, or a revolution for a
    /// tooth force).
    pub fundamental_hz: f64,
    /// Pinion rotation frequency f_1 = Ω/2π [Hz] (order 1).
    pub rotation_hz: f64,
    /// Sample step Δt [s] and number of samples N.
    pub sample_step: f64,
    pub samples: usize,
    /// Bins 0 ..= N/2.
    pub lines: Vec<SpectralLine>,
}

impl Spectrum {
    /// Frequency resolution 1/(N Δt) [Hz].
    pub fn resolution_hz(&self) -> f64 {
        1.0 / (self.samples as f64 * self.sample_step)
    }

    /// The line nearest to `order`, if one lies within half a bin of it.
    pub fn at_order(&self, order: f64) -> Option<&SpectralLine> {
        let bin_order = self.resolution_hz() / self.rotation_hz;
        let k = (order / bin_order).round();
        if k < 0.0 || (order / bin_order - k).abs() > 0.5 {
            return None;
        }
        self.lines.get(k as usize)
    }

    /// The harmonics of the fundamental (bins j·P, j ≥ 1) — all lines of a periodic signal
    /// besides the mean. Empty for a Hann-windowed record.
    pub fn harmonics(&self) -> Vec<SpectralLine> {
        if self.window != Window::Rectangular {
            return Vec::new();
        }
        let p = self.periods.round().max(1.0) as usize;
        self.lines
            .iter()
            .filter(|l| l.bin > 0 && l.bin % p == 0)
            .copied()
            .collect()
    }

    /// The harmonic line with the largest amplitude, if any.
    pub fn largest_harmonic(&self) -> Option<SpectralLine> {
        self.harmonics()
            .into_iter()
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
    }

    /// The mean A_0.
    pub fn mean(&self) -> f64 {
        self.lines.first().map_or(0.0, |l| l.amplitude)
    }

    /// x(t) = A_0 + Σ A_k cos(2π f_k t + φ_k) over `lines` (t [s] from the record's first
    /// sample). Meaningful only for a rectangular (periodic) record.
    pub fn rebuild(lines: &[SpectralLine], t: f64) -> f64 {
        lines
            .iter()
            .map(|l| {
                if l.bin == 0 {
                    l.amplitude
                } else {
                    l.amplitude * (TAU * l.frequency_hz * t + l.phase).cos()
                }
            })
            .sum()
    }
}

/// A uniformly sampled record of one signal with its expected period.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub signal: Signal,
    pub values: Vec<f64>,
    /// Sample step Δt [s].
    pub step: f64,
    /// The signal's fundamental period [s].
    pub period: f64,
    /// Pinion rotation frequency [Hz].
    pub rotation_hz: f64,
}

thread_local! {
    /// One FFT planner per thread: it keeps the plans it made, so a sweep's many records of the
    /// same length (every signal at every speed) are planned once per worker thread.
    static PLANNER: std::cell::RefCell<RealFftPlanner<f64>> =
        std::cell::RefCell::new(RealFftPlanner::new());
}

/// The forward real FFT of length `n`, from this thread's planner.
fn forward_plan(n: usize) -> std::sync::Arc<dyn realfft::RealToComplex<f64>> {
    PLANNER.with(|p| p.borrow_mut().plan_fft_forward(n))
}

/// The amplitude spectrum of `record` (module docs): rectangular when the record covers a whole
/// number of periods within `settings.periodicity_tolerance`, Hann-windowed otherwise.
pub fn amplitude_spectrum(record: &Record, settings: &SpectrumSettings) -> Result<Spectrum> {
    let n = record.values.len();
    if n < 2 || n > settings.max_samples {
        return Err(Error::out_of_range(
            "spectrum record length",
            n,
            format!("2 ..= {} samples", settings.max_samples),
        ));
    }
    for (field, v) in [
        ("spectrum sample step", record.step),
        ("spectrum period", record.period),
        ("spectrum rotation frequency", record.rotation_hz),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::out_of_range(field, v, "finite and > 0"));
        }
    }
    if let Some(i) = record.values.iter().position(|v| !v.is_finite()) {
        return Err(Error::out_of_range(
            format!("{} sample {i}", record.signal.name()),
            record.values[i],
            "finite",
        ));
    }
    let periods = n as f64 * record.step / record.period;
    let whole = periods.round() >= 1.0
        && (periods - periods.round()).abs() <= settings.periodicity_tolerance * periods;
    let window = if whole {
        Window::Rectangular
    } else {
        Window::Hann
    };
    let mut input: Vec<f64> = record.values.clone();
    let gain = match window {
        Window::Rectangular => n as f64,
        Window::Hann => {
            let mut sum = 0.0;
            for (i, x) in input.iter_mut().enumerate() {
                let w = 0.5 * (1.0 - (TAU * i as f64 / n as f64).cos());
                *x *= w;
                sum += w;
            }
            sum
        }
    };
    let fft = forward_plan(n);
    let mut output = fft.make_output_vec();
    fft.process(&mut input, &mut output)
        .map_err(|e| Error::out_of_range("spectrum record", n, format!("an FFT: {e}")))?;
    let df = 1.0 / (n as f64 * record.step);
    let lines = output
        .iter()
        .enumerate()
        .map(|(k, x)| {
            let edge = k == 0 || (n.is_multiple_of(2) && k == n / 2);
            let amplitude = if k == 0 {
                x.re / gain
            } else if edge {
                x.norm() / gain
            } else {
                2.0 * x.norm() / gain
            };
            SpectralLine {
                bin: k,
                order: k as f64 * df / record.rotation_hz,
                frequency_hz: k as f64 * df,
                amplitude,
                phase: if k == 0 { 0.0 } else { x.im.atan2(x.re) },
            }
        })
        .collect();
    Ok(Spectrum {
        signal: record.signal,
        window,
        periods,
        fundamental_hz: 1.0 / record.period,
        rotation_hz: record.rotation_hz,
        sample_step: record.step,
        samples: n,
        lines,
    })
}

/// Sampling of a history: step Δt [s], mesh period T_z [s], samples per mesh cycle (when whole).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    pub step: f64,
    pub mesh_period: f64,
    pub per_mesh_cycle: Option<usize>,
    pub rotation_hz: f64,
}

/// The sampling of a run's history (module docs).
pub fn sampling(run: &SteadyState) -> Result<Sampling> {
    let s = &run.history.samples;
    if s.len() < 2 {
        return Err(Error::out_of_range(
            "history samples",
            s.len(),
            ">= 2 (record at least one output cycle)",
        ));
    }
    let every = ((s[1].time - s[0].time) / run.time_step).round().max(1.0) as usize;
    let per = run
        .steps_per_mesh_cycle
        .is_multiple_of(every)
        .then_some(run.steps_per_mesh_cycle / every);
    Ok(Sampling {
        step: every as f64 * run.time_step,
        mesh_period: run.steps_per_mesh_cycle as f64 * run.time_step,
        per_mesh_cycle: per,
        rotation_hz: run.requested_pinion_speed / TAU,
    })
}

/// Force F_i on tooth `tooth` of the pinion (`pinion` true) or gear at one sample: the sum of
/// the elastic forces of its working-flank contacts (back-flank contacts excluded) [N].
fn tooth_force(sample: &HistorySample, pinion: bool, tooth: i32) -> f64 {
    sample
        .contacts
        .iter()
        .filter(|c| {
            !c.back_flank
                && (if pinion {
                    c.contact.pinion_tooth
                } else {
                    c.contact.gear_tooth
                }) == tooth
        })
        .map(|c| c.elastic_force)
        .sum()
}

/// The force on tooth 0 of the pinion (`pinion` true) or the gear over one whole revolution of
/// its gear (z mesh cycles), rebuilt from the first mesh cycle of the history with
/// F_0(t_s + c T_z) = F_c(t_s) (module docs; ideal pair).
pub fn tooth_force_record(run: &SteadyState, params: &Params, pinion: bool) -> Result<Record> {
    let sm = sampling(run)?;
    let Some(per) = sm.per_mesh_cycle else {
        return Err(Error::out_of_range(
            "output_every",
            "a step that does not divide the steps per mesh cycle",
            "a divisor of the steps per mesh cycle (the tooth-force record needs whole cycles)",
        ));
    };
    let s = &run.history.samples;
    if s.len() < per {
        return Err(Error::out_of_range(
            "output_cycles",
            0,
            ">= 1 mesh cycle of history",
        ));
    }
    let z = if pinion {
        params.pinion.teeth
    } else {
        params.gear.teeth
    };
    let mut values = Vec::with_capacity(z as usize * per);
    for c in 0..z {
        for sample in &s[..per] {
            values.push(tooth_force(sample, pinion, c as i32));
        }
    }
    Ok(Record {
        signal: if pinion {
            Signal::PinionToothForce
        } else {
            Signal::GearToothForce
        },
        values,
        step: sm.step,
        period: f64::from(z) * sm.mesh_period,
        rotation_hz: sm.rotation_hz,
    })
}

/// The record of `signal` over the whole history (tooth forces: over a revolution, see
/// [`tooth_force_record`]).
pub fn signal_record(run: &SteadyState, params: &Params, signal: Signal) -> Result<Record> {
    let sm = sampling(run)?;
    let d = &params.drive;
    let value = |s: &HistorySample| -> f64 {
        let y = &s.state;
        match signal {
            Signal::TransmissionError => s.transmission_error,
            Signal::PinionBearingNormal => s.bearing_forces.pinion.normal,
            Signal::PinionBearingFrictional => s.bearing_forces.pinion.frictional,
            Signal::GearBearingNormal => s.bearing_forces.gear.normal,
            Signal::GearBearingFrictional => s.bearing_forces.gear.frictional,
            Signal::InputShaftTorque => {
                d.input_stiffness * (y.q(idx::GAMMA_1) - y.q(idx::GAMMA_P))
                    + d.input_damping * (y.v(idx::GAMMA_1) - y.v(idx::GAMMA_P))
            }
            Signal::OutputShaftTorque => {
                d.output_stiffness * (y.q(idx::GAMMA_G) - y.q(idx::GAMMA_2))
                    + d.output_damping * (y.v(idx::GAMMA_G) - y.v(idx::GAMMA_2))
            }
            Signal::PinionToothForce | Signal::GearToothForce => 0.0,
        }
    };
    match signal {
        Signal::PinionToothForce => tooth_force_record(run, params, true),
        Signal::GearToothForce => tooth_force_record(run, params, false),
        _ => Ok(Record {
            signal,
            values: run.history.samples.iter().map(value).collect(),
            step: sm.step,
            period: sm.mesh_period,
            rotation_hz: sm.rotation_hz,
        }),
    }
}

/// The spectra of `signals` of one steady-state run.
pub fn run_spectra(
    run: &SteadyState,
    params: &Params,
    signals: &[Signal],
    settings: &SpectrumSettings,
) -> Result<Vec<Spectrum>> {
    signals
        .iter()
        .map(|&s| amplitude_spectrum(&signal_record(run, params, s)?, settings))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cosine_on_bin_three_comes_back_with_its_amplitude_and_phase() {
        let n = 64;
        let rec = Record {
            signal: Signal::TransmissionError,
            values: (0..n)
                .map(|i| 2.0 + 0.5 * (TAU * 3.0 * i as f64 / n as f64 + 0.3).cos())
                .collect(),
            step: 1.0 / n as f64,
            period: 1.0,
            rotation_hz: 1.0,
        };
        let s = amplitude_spectrum(&rec, &SpectrumSettings::default()).unwrap();
        assert_eq!(s.window, Window::Rectangular);
        assert!((s.mean() - 2.0).abs() < 1e-12);
        assert!((s.lines[3].amplitude - 0.5).abs() < 1e-12);
        assert!((s.lines[3].phase - 0.3).abs() < 1e-12);
        assert!((s.lines[3].order - 3.0).abs() < 1e-12);
    }
}
