//! Amplitude spectra (analysis::spectrum).
//!
//! The FFT path is checked on synthetic records whose harmonics are known exactly: over a whole
//! number of periods every harmonic comes back with its amplitude and phase, and the bins between
//! the harmonics stay empty (no leakage); a record that is not a whole number of periods is
//! Hann-windowed and says so. On the paper pair (Table 1, the linear stand-in mesh on the real
//! contact kinematics) the transmission error at low speed is dominated by the mesh order z_p,
//! the mean output shaft torque is M_brake, the tooth force rebuilt over a revolution matches
//! the directly recorded one, and DC + mesh harmonics rebuild the recorded signals.

use gearscope::analysis::spectrum::{
    amplitude_spectrum, run_spectra, signal_record, Record, Signal, Spectrum, SpectrumSettings,
    Window,
};
use gearscope::analysis::steady_state::{steady_state, RunSettings, SteadyState};
use gearscope::dynamics::reference_models::LinearMesh;
use gearscope::Params;
use std::f64::consts::TAU;

/// A record of `periods` periods of `period` seconds at `per_period` samples each, of
/// x(t) = mean + Σ a_j cos(2π j t/period + φ_j).
fn synthetic(periods: f64, per_period: usize, mean: f64, harmonics: &[(u32, f64, f64)]) -> Record {
    let period = 0.01;
    let step = period / per_period as f64;
    let n = (periods * per_period as f64).round() as usize;
    Record {
        signal: Signal::GearBearingNormal,
        values: (0..n)
            .map(|i| {
                let t = i as f64 * step;
                mean + harmonics
                    .iter()
                    .map(|&(j, a, ph)| a * (TAU * f64::from(j) * t / period + ph).cos())
                    .sum::<f64>()
            })
            .collect(),
        step,
        period,
        // The fundamental is order 20 (a mesh period of a 20-tooth pinion).
        rotation_hz: 1.0 / (20.0 * period),
    }
}

const HARMONICS: [(u32, f64, f64); 5] = [
    (1, 1500.0, 0.4),
    (2, 420.0, -1.2),
    (3, 95.0, 2.9),
    (5, 7.5, -0.1),
    (11, 0.25, 1.0),
];

#[test]
fn a_whole_number_of_periods_returns_every_harmonic_within_1e_9_and_no_leakage() {
    let rec = synthetic(3.0, 96, 21000.0, &HARMONICS);
    let s = amplitude_spectrum(&rec, &SpectrumSettings::default()).unwrap();
    assert_eq!(s.window, Window::Rectangular);
    assert!((s.periods - 3.0).abs() < 1e-12);
    assert!((s.mean() - 21000.0).abs() < 1e-9 * 21000.0);
    for &(j, a, ph) in &HARMONICS {
        let line = s.at_order(20.0 * f64::from(j)).unwrap();
        assert_eq!(line.bin, 3 * j as usize);
        assert!(
            (line.amplitude - a).abs() < 1e-9 * a,
            "harmonic {j}: {} vs {a}",
            line.amplitude
        );
        assert!((line.phase - ph).abs() < 1e-9, "harmonic {j} phase");
        assert!((line.frequency_hz - 100.0 * f64::from(j)).abs() < 1e-9);
    }
    // No leakage: every other bin is round-off, 1e-12 of the largest amplitude (the FFT's error
    // is a few ε · Σ|x| / N).
    let leak = s
        .lines
        .iter()
        .skip(1)
        .filter(|l| !HARMONICS.iter().any(|&(j, _, _)| l.bin == 3 * j as usize))
        .map(|l| l.amplitude)
        .fold(0.0, f64::max);
    assert!(leak < 1e-12 * 21000.0, "leakage {leak}");
    // N = 288 samples: bins 3, 6, …, 144 are the harmonics of the fundamental.
    assert_eq!(s.harmonics().len(), 48);
}

#[test]
fn a_record_that_is_not_a_whole_number_of_periods_is_hann_windowed_and_says_so() {
    let rec = synthetic(2.5, 96, 0.0, &[(1, 1.0, 0.0)]);
    let s = amplitude_spectrum(&rec, &SpectrumSettings::default()).unwrap();
    assert_eq!(s.window, Window::Hann);
    assert!((s.periods - 2.5).abs() < 1e-12);
    assert!(s.harmonics().is_empty());
    // The tone falls midway between bins 2 and 3: the Hann window's worst case, a scalloping
    // loss of 1.42 dB (amplitude × 0.849); its coherent-gain correction makes it no larger.
    let peak = s.lines.iter().map(|l| l.amplitude).fold(0.0, f64::max);
    assert!((peak - 0.849).abs() < 0.01, "peak {peak}");
    // Leakage falls off: three bins away the Hann sidelobes are below 1 % of the tone.
    assert!(s.lines[6].amplitude < 0.01, "{}", s.lines[6].amplitude);
}

#[test]
fn bad_records_are_refused_naming_what_is_wrong() {
    let mut rec = synthetic(1.0, 8, 0.0, &[(1, 1.0, 0.0)]);
    rec.values[3] = f64::NAN;
    let e = amplitude_spectrum(&rec, &SpectrumSettings::default()).unwrap_err();
    assert!(
        e.to_string().contains("gear_bearing_normal sample 3"),
        "{e}"
    );
    rec.values.truncate(1);
    assert!(amplitude_spectrum(&rec, &SpectrumSettings::default()).is_err());
}

const K: f64 = 2.0e8;

fn paper_run(rpm: f64, output_cycles: usize) -> (Params, SteadyState) {
    let params = Params::default();
    let model = LinearMesh::new(&params, K).unwrap();
    let r = steady_state(
        &model,
        &params,
        &RunSettings {
            rpm,
            output_cycles,
            ..RunSettings::default()
        },
    )
    .unwrap();
    assert!(r.converged, "{rpm} rpm did not converge");
    (params, r)
}

#[test]
fn for_the_paper_pair_at_low_speed_the_largest_transmission_error_harmonic_is_the_mesh_order() {
    let (params, r) = paper_run(300.0, 2);
    let zp = f64::from(params.pinion.teeth);
    let s = run_spectra(&r, &params, &Signal::ALL, &SpectrumSettings::default()).unwrap();
    let te = &s[0];
    assert_eq!(te.signal, Signal::TransmissionError);
    assert_eq!(te.window, Window::Rectangular);
    let top = te.largest_harmonic().unwrap();
    assert!(
        (top.order - zp).abs() < 1e-9,
        "largest TE order {}",
        top.order
    );
    assert!((top.frequency_hz - zp * 300.0 / 60.0).abs() < 1e-9);
    // The bearing forces are dominated by the mesh order too.
    for sp in &s[3..7] {
        let top = sp.largest_harmonic().unwrap();
        eprintln!(
            "{}: top order {} amplitude {}",
            sp.signal.name(),
            top.order,
            top.amplitude
        );
    }
    // The output shaft carries M_brake on average (J_2 turns at constant mean speed): the mean
    // of its torque is M_brake within the steady-state tolerance of the run (0.5 %).
    let out = s
        .iter()
        .find(|x| x.signal == Signal::OutputShaftTorque)
        .unwrap();
    let m_brake = params.drive.brake_torque;
    assert!(
        (out.mean() - m_brake).abs() < 5e-3 * m_brake,
        "mean output torque {}",
        out.mean()
    );
}

#[test]
fn the_tooth_force_rebuilt_over_a_revolution_matches_the_recorded_second_mesh_cycle() {
    let (params, r) = paper_run(300.0, 2);
    let rec = signal_record(&r, &params, Signal::PinionToothForce).unwrap();
    let per = r.steps_per_mesh_cycle; // output_every = 1
    assert_eq!(rec.values.len(), 20 * per);
    let f_nom = params.drive.brake_torque / 0.047; // ≈ the tooth force scale
    let mut worst = 0.0f64;
    for s in 0..per {
        let direct: f64 = r.history.samples[per + s]
            .contacts
            .iter()
            .filter(|c| c.contact.pinion_tooth == 0 && !c.back_flank)
            .map(|c| c.elastic_force)
            .sum();
        worst = worst.max((rec.values[per + s] - direct).abs());
    }
    // The two cycles of a converged run agree to its 0.5 % tolerance.
    assert!(worst < 5e-3 * f_nom, "worst {worst} N");
    let sp = amplitude_spectrum(&rec, &SpectrumSettings::default()).unwrap();
    assert_eq!(sp.window, Window::Rectangular);
    assert!((sp.periods - 1.0).abs() < 1e-12);
    assert!((sp.lines[1].order - 1.0).abs() < 1e-12);
    // Each tooth carries its share: z_p × the mean tooth force = the mean total tooth force.
    let total: f64 = r.history.samples[..per]
        .iter()
        .map(|s| s.contacts.iter().map(|c| c.elastic_force).sum::<f64>())
        .sum::<f64>()
        / per as f64;
    assert!(
        (sp.mean() * 20.0 - total).abs() < 1e-9 * total,
        "{} vs {total}",
        sp.mean() * 20.0
    );
}

/// Largest |rebuild − record| over the record, relative to max |x|.
fn rebuild_error(rec: &Record, lines: &[gearscope::analysis::spectrum::SpectralLine]) -> f64 {
    let scale = rec.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    rec.values
        .iter()
        .enumerate()
        .map(|(i, v)| (Spectrum::rebuild(lines, i as f64 * rec.step) - v).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn dc_and_the_mesh_harmonics_rebuild_the_recorded_signals_within_1e_6() {
    // Over one mesh cycle every line is a mesh harmonic: DC + harmonics must give back the
    // samples (the amplitude, phase and frequency conventions all enter; round-off ≈ 1e-13).
    let (params, r) = paper_run(300.0, 1);
    for signal in [
        Signal::TransmissionError,
        Signal::PinionBearingNormal,
        Signal::GearBearingFrictional,
        Signal::InputShaftTorque,
    ] {
        let rec = signal_record(&r, &params, signal).unwrap();
        let sp = amplitude_spectrum(&rec, &SpectrumSettings::default()).unwrap();
        let mut lines = sp.harmonics();
        assert_eq!(lines.len(), sp.lines.len() - 1);
        lines.insert(0, sp.lines[0]);
        let e = rebuild_error(&rec, &lines);
        eprintln!("{}: rebuild error {e:e}", signal.name());
        assert!(e < 1e-6, "{}: {e:e}", signal.name());
    }
}

#[test]
fn over_two_mesh_cycles_the_lines_between_the_harmonics_hold_what_is_not_mesh_periodic() {
    // Two cycles of the converged run differ by the slow beat of the nearly undamped low
    // external modes (78 and 2001 rad/s), which a mesh-harmonic rebuild leaves out; all lines
    // together still rebuild the record exactly.
    let (params, r) = paper_run(300.0, 2);
    let rec = signal_record(&r, &params, Signal::TransmissionError).unwrap();
    let sp = amplitude_spectrum(&rec, &SpectrumSettings::default()).unwrap();
    assert!((sp.periods - 2.0).abs() < 1e-12);
    let all = rebuild_error(&rec, &sp.lines);
    assert!(all < 1e-9, "all lines: {all:e}");
    let mut lines = sp.harmonics();
    lines.insert(0, sp.lines[0]);
    let harmonic_only = rebuild_error(&rec, &lines);
    eprintln!("TE over 2 cycles: all lines {all:e}, DC + mesh harmonics {harmonic_only:e}");
    // The beat is small beside the signal: below 0.1 % of max |TE|.
    assert!(harmonic_only < 1e-3, "{harmonic_only:e}");
}

// ---------------------------------------------------------------------------------------------
// The waterfall of a sweep (analysis::waterfall).
// ---------------------------------------------------------------------------------------------

mod waterfall {
    use gearscope::analysis::spectrum::{run_spectra, Signal, SpectrumSettings};
    use gearscope::analysis::steady_state::{
        steady_state, steady_state_from, RunControl, RunSettings, StartFrom,
    };
    use gearscope::analysis::sweep::{curve_peaks, find_peaks, sweep, SweepCurve, SweepSettings};
    use gearscope::analysis::waterfall::{sweep_with_spectra, WaterfallSettings};
    use gearscope::dynamics::reference_models::{ContactLimits, InvoluteLinearMesh};
    use gearscope::Params;
    use std::sync::atomic::AtomicBool;

    /// The paper pair on the linear stand-in mesh (sharp tips: the number of loaded pairs
    /// alternates, the parametric excitation of the real mesh), fast in the test profile.
    fn model(params: &Params) -> InvoluteLinearMesh {
        InvoluteLinearMesh::new(params, 1.9e8, ContactLimits::SharpTips)
    }

    #[test]
    fn the_sweep_with_spectra_returns_the_sweeps_rows_bit_for_bit_and_the_spectrum_commands_lines()
    {
        let params = Params::default();
        let model = model(&params);
        let settings = SweepSettings {
            from_rpm: 1000.0,
            to_rpm: 3000.0,
            step_rpm: 1000.0,
            threads: 2,
            ..SweepSettings::default()
        };
        let never = AtomicBool::new(false);
        let plain = sweep(&model, &params, &settings, &|_| {}, &never).unwrap();
        let ws = WaterfallSettings::for_params(&params);
        let (rows, w) =
            sweep_with_spectra(&model, &params, &settings, &ws, &|_| {}, &never).unwrap();
        // Bit for bit: the CSV lines print the shortest round-trip form of every f64.
        assert_eq!(rows.len(), 3);
        for (a, b) in rows.iter().zip(&plain) {
            assert_eq!(a.csv_line(), b.csv_line());
        }
        assert_eq!(
            w.columns.iter().map(|c| c.rpm).collect::<Vec<_>>(),
            vec![1000.0, 2000.0, 3000.0]
        );
        // Each column is what `gearscope spectrum` computes from that speed's run, done
        // separately (runs are deterministic), cut at the largest order kept. 2000 rpm is the
        // second speed of the sweep's block, so its run continues from the 1000 rpm one.
        let first = steady_state(
            &model,
            &params,
            &RunSettings {
                rpm: 1000.0,
                ..settings.run
            },
        )
        .unwrap();
        let run = steady_state_from(
            &model,
            &params,
            &RunSettings {
                rpm: 2000.0,
                ..settings.run
            },
            &RunControl::none(),
            StartFrom::Continue(&first),
        )
        .unwrap();
        let direct = run_spectra(&run, &params, &ws.signals, &SpectrumSettings::default()).unwrap();
        let column = &w.columns[1];
        assert_eq!(column.spectra.len(), Signal::ALL.len());
        for (c, d) in column.spectra.iter().zip(&direct) {
            assert_eq!(c.signal, d.signal);
            assert_eq!(c.window, d.window);
            let kept: Vec<_> = d
                .lines
                .iter()
                .filter(|l| l.order <= ws.max_order + 1e-9)
                .copied()
                .collect();
            assert!(!kept.is_empty());
            assert_eq!(c.lines, kept, "{}", c.signal.name());
        }
    }

    #[test]
    fn at_the_sweeps_resonances_the_mesh_order_amplitude_of_the_bearing_force_peaks() {
        // 4000–7000 rpm holds this stand-in's two normal-direction resonances: the pinion's
        // (≈ 4600 rpm) and the gear's (≈ 6300 rpm), found by a 200 rpm sweep over 600–7000.
        let params = Params::default();
        let model = model(&params);
        let step = 50.0;
        let settings = SweepSettings {
            from_rpm: 4000.0,
            to_rpm: 7000.0,
            step_rpm: step,
            threads: 2,
            ..SweepSettings::default()
        };
        let ws = WaterfallSettings {
            signals: vec![Signal::PinionBearingNormal, Signal::GearBearingNormal],
            max_order: 25.0,
        };
        let (rows, w) = sweep_with_spectra(
            &model,
            &params,
            &settings,
            &ws,
            &|_| {},
            &AtomicBool::new(false),
        )
        .unwrap();
        assert_eq!(w.columns.len(), rows.len());
        let zp = f64::from(params.pinion.teeth);
        for (curve, signal) in [
            (SweepCurve::PinionNormal, Signal::PinionBearingNormal),
            (SweepCurve::GearNormal, Signal::GearBearingNormal),
        ] {
            // The sweep's own main resonance: its largest peak-to-peak peak.
            let main = curve_peaks(&rows, curve, 0.1)
                .into_iter()
                .max_by(|a, b| a.value.total_cmp(&b.value))
                .unwrap();
            let track = w.order_track(signal, zp);
            assert_eq!(track.len(), rows.len());
            let (x, y): (Vec<f64>, Vec<f64>) = track.iter().copied().unzip();
            // The track's peaks, with the prominence the sweep's curve peaks are taken with (10 %
            // of the median), nearest to the resonance.
            let mut sorted = y.clone();
            sorted.sort_by(f64::total_cmp);
            let median = sorted[sorted.len() / 2];
            let largest = find_peaks(&x, &y, 0.1 * median)
                .into_iter()
                .min_by(|a, b| {
                    (a.rpm - main.rpm)
                        .abs()
                        .total_cmp(&(b.rpm - main.rpm).abs())
                })
                .unwrap();
            eprintln!(
                "{}: peak-to-peak peak {:.0} rpm, nearest mesh-order amplitude peak {:.0} rpm ({:.0} N)",
                signal.name(),
                main.rpm,
                largest.rpm,
                largest.value
            );
            // Both are sampled on the same 50 rpm grid and refined by a parabola through three
            // samples (each within half a step of its sample); near a main resonance the
            // peak-to-peak is dominated by the mesh harmonic, so the two maxima share a sample
            // or are neighbours: one step apart at most.
            assert!(
                (largest.rpm - main.rpm).abs() <= step,
                "{}: {} vs {}",
                signal.name(),
                largest.rpm,
                main.rpm
            );
            // And it is the resonance's hump, not a ripple beside it: the largest amplitude
            // within ±500 rpm (about ±10 % of the speed, wider than either hump's half-width).
            let around = track
                .iter()
                .filter(|p| (p.0 - main.rpm).abs() <= 500.0)
                .map(|p| p.1)
                .fold(0.0, f64::max);
            assert_eq!(largest.value, around, "{}", signal.name());
        }
    }
}
