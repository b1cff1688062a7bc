//! The periodic forced response of the two low "external" modes: the torsional chain
//! J_1–c_1–(J_p, J_g)–c_2–J_2 of Fig. 3 with the input at constant speed and the mesh taken as
//! rigid apart from its static transmission error.
//!
//! The mesh modes (≥ 9 000 rad/s for the paper set) are far above the external ones (78 and
//! 2001 rad/s, [`crate::dynamics::external_mode_frequencies`]), so for the chain the mesh is the
//! static one: at pinion position θ it transmits the static drive torque M_p(θ) for M_brake
//! and lags the gear by the static transmission error. Over a mesh cycle both fluctuate; they
//! drive the chain. With the deviations q (pinion from its rigid rotation Ω t), x (Γ_2 from
//! its rigid rotation) and the gear lag g (Γ_g = r Γ_p − g, zero mean, r = z_p/z_g), linearised:
//!
//! (J_p + r² J_g) q̈ + d_1 q̇ + c_1 q + r M̃_g = −(M_p(θ) − M̄_p) + r J_g g̈,
//! J_2 ẍ = M̃_g, with M̃_g = c_2 (r q − g − x) + d_2 (r q̇ − ġ − ẋ) = M_g − M_brake.
//!
//! Each harmonic is solved on its own (a 2 × 2 complex system). For gears whose teeth are alike
//! the excitation repeats every mesh cycle and its harmonics are the mesh harmonics h ω_m; where
//! teeth differ (pitch deviations, flank offsets, an eccentricity) it repeats only after P mesh
//! cycles ([`super::steady_state::error_period_cycles`]: a revolution, or the hunting period)
//! and its harmonics are h ω_m / P — the once-per-revolution ones among them, far below the
//! mesh frequency and so often near the 78 rad/s mode. The steady-state run starts the chain
//! on this orbit ([`super::steady_state`]); the response also tells how far the output shaft
//! torque M_g, and with it every tooth force, departs from M_brake at a given speed: at 10 rpm
//! the 4th mesh harmonic (83.8 rad/s) sits next to the 78 rad/s mode.

use super::static_mesh::{static_equilibrium, StaticSettings, StaticSolution};
use crate::compliance::MeshForceModel;
use crate::error::{Error, Result};
use crate::params::Params;
use nalgebra::Complex;
use std::sync::atomic::{AtomicBool, Ordering};

/// The static mesh over one period of its excitation (`cycles` mesh cycles), sampled at equal
/// steps of time from the start.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainExcitation {
    /// Mesh frequency ω_m = Ω z_p [rad/s].
    pub mesh_frequency: f64,
    /// Mesh cycles the samples span, P ≥ 1: the excitation's period is P · 2π/ω_m.
    pub cycles: usize,
    /// Static drive torque M_p(θ_j) [N m].
    pub pinion_torque: Vec<f64>,
    /// Static gear lag r Γ_p,j − Γ_g,j [rad] (the transmission error as a gear angle).
    pub gear_lag: Vec<f64>,
}

impl ChainExcitation {
    /// Period mean of the static drive torque M̄_p [N m].
    pub fn mean_pinion_torque(&self) -> f64 {
        self.pinion_torque.iter().sum::<f64>() / self.pinion_torque.len() as f64
    }

    /// The fundamental frequency of the excitation, ω_m / P [rad/s].
    pub fn fundamental_frequency(&self) -> f64 {
        self.mesh_frequency / self.cycles.max(1) as f64
    }
}

/// The excitation at pinion speed `speed` [rad/s]: `n` static solutions per mesh cycle over
/// `cycles` mesh cycles (its period, [`super::steady_state::error_period_cycles`]) from the
/// solved start position `start` (each warm-started from the previous one). A set `cancel`
/// stops it between two solutions with [`Error::Cancelled`] (a period of 200 mesh cycles takes
/// 3200 solutions, about 0.2 s).
pub fn static_excitation(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &StaticSettings,
    speed: f64,
    start: &StaticSolution,
    (n, cycles): (usize, usize),
    cancel: &AtomicBool,
) -> Result<ChainExcitation> {
    let zp = f64::from(params.pinion.teeth);
    let ratio = zp / f64::from(params.gear.teeth);
    let pitch = std::f64::consts::TAU / zp;
    let cycles = cycles.max(1);
    let samples = n.saturating_mul(cycles);
    let mut excitation = ChainExcitation {
        mesh_frequency: speed * zp,
        cycles,
        pinion_torque: Vec::with_capacity(samples),
        gear_lag: Vec::with_capacity(samples),
    };
    let mut previous = start.clone();
    for i in 0..samples {
        if cancel.load(Ordering::Relaxed) {
            return Err(Error::Cancelled { steps: 0 });
        }
        let angle = start.pinion_angle + pitch * i as f64 / n as f64;
        let sol = static_equilibrium(model, params, angle, settings, Some(&previous))?;
        excitation.pinion_torque.push(sol.pinion_torque);
        excitation
            .gear_lag
            .push(ratio * sol.pinion_angle - sol.gear_angle);
        previous = sol;
    }
    Ok(excitation)
}

/// One mesh harmonic of the response: complex amplitudes, s(t) = Re(S e^{i ω t}).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Harmonic {
    omega: f64,
    pinion: Complex<f64>,
    output: Complex<f64>,
    gear_lag: Complex<f64>,
    output_torque: Complex<f64>,
}

/// The periodic response of the chain (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainResponse {
    harmonics: Vec<Harmonic>,
    /// Cycle means of the static drive torque [N m] and of the gear lag [rad].
    pub mean_pinion_torque: f64,
    pub mean_gear_lag: f64,
}

/// Value and rate of one deviation at time `t`.
fn evaluate(
    harmonics: &[Harmonic],
    t: f64,
    pick: impl Fn(&Harmonic) -> Complex<f64>,
) -> (f64, f64) {
    harmonics.iter().fold((0.0, 0.0), |(v, r), h| {
        let phasor = pick(h) * Complex::new(0.0, h.omega * t).exp();
        (v + phasor.re, r + (Complex::new(0.0, h.omega) * phasor).re)
    })
}

impl ChainResponse {
    /// Pinion deviation q and its rate at `t` [rad, rad/s].
    pub fn pinion(&self, t: f64) -> (f64, f64) {
        evaluate(&self.harmonics, t, |h| h.pinion)
    }
    /// Output-inertia deviation x and its rate at `t`.
    pub fn output(&self, t: f64) -> (f64, f64) {
        evaluate(&self.harmonics, t, |h| h.output)
    }
    /// Gear lag fluctuation g (zero mean) and its rate at `t`.
    pub fn gear_lag(&self, t: f64) -> (f64, f64) {
        evaluate(&self.harmonics, t, |h| h.gear_lag)
    }
    /// Output shaft torque minus M_brake, M_g − M_brake, at `t` [N m].
    pub fn output_torque_deviation(&self, t: f64) -> f64 {
        evaluate(&self.harmonics, t, |h| h.output_torque).0
    }
    /// Largest |M_g − M_brake| over the excitation's period [N m] (sampled 64 times per
    /// highest harmonic).
    pub fn max_output_torque_deviation(&self) -> f64 {
        let Some(w_m) = self.harmonics.first().map(|h| h.omega) else {
            return 0.0;
        };
        let n = 64 * self.harmonics.len().max(1);
        let period = std::f64::consts::TAU / w_m;
        (0..n)
            .map(|j| {
                self.output_torque_deviation(period * j as f64 / n as f64)
                    .abs()
            })
            .fold(0.0, f64::max)
    }
}

/// Complex amplitude of harmonic `h` of samples taken at t_j = j T / n.
fn harmonic_of(samples: &[f64], h: usize) -> Complex<f64> {
    let n = samples.len();
    let mean = samples.iter().sum::<f64>() / n as f64;
    let sum: Complex<f64> = samples
        .iter()
        .enumerate()
        .map(|(j, s)| {
            let phase = std::f64::consts::TAU * (h * j) as f64 / n as f64;
            (s - mean) * Complex::new(0.0, -phase).exp()
        })
        .sum();
    sum * (2.0 / n as f64)
}

/// Solves the chain's periodic response, harmonics 1 … (n − 1)/2 of the samples (of the
/// fundamental ω_m / P, [`ChainExcitation::fundamental_frequency`]).
pub fn forced_response(params: &Params, excitation: &ChainExcitation) -> Result<ChainResponse> {
    let n = excitation.pinion_torque.len();
    if n < 3 || excitation.gear_lag.len() != n {
        return Err(Error::out_of_range(
            "chain excitation samples",
            format!("{n} torques, {} lags", excitation.gear_lag.len()),
            "≥ 3 of each, as many lags as torques",
        ));
    }
    let w_m = excitation.mesh_frequency;
    if !(w_m.is_finite() && w_m > 0.0) {
        return Err(Error::out_of_range("mesh_frequency", w_m, "finite and > 0"));
    }
    let w_f = excitation.fundamental_frequency();
    if let Some(bad) = excitation
        .pinion_torque
        .iter()
        .chain(&excitation.gear_lag)
        .find(|v| !v.is_finite())
    {
        return Err(Error::out_of_range(
            "chain excitation sample",
            bad,
            "finite",
        ));
    }
    let d = &params.drive;
    let r = f64::from(params.pinion.teeth) / f64::from(params.gear.teeth);
    let j_m = params.pinion.inertia + r * r * params.gear.inertia;
    let harmonics = (1..=(n - 1) / 2)
        .map(|h| {
            let w = h as f64 * w_f;
            let torque = harmonic_of(&excitation.pinion_torque, h);
            let lag = harmonic_of(&excitation.gear_lag, h);
            let k1 = Complex::new(d.input_stiffness, w * d.input_damping);
            let k2 = Complex::new(d.output_stiffness, w * d.output_damping);
            // [a11 a12; a21 a22] (Q, X) = (b1, b2), from the two equations of the module docs.
            let a11 = k1 + k2 * (r * r) - w * w * j_m;
            let a12 = -k2 * r;
            let a21 = -k2 * r;
            let a22 = k2 - w * w * d.output_inertia;
            let b1 = -torque + k2 * lag * r - lag * (w * w * r * params.gear.inertia);
            let b2 = -k2 * lag;
            let det = a11 * a22 - a12 * a21;
            let (pinion, output) = if det.norm() > 0.0 {
                ((b1 * a22 - a12 * b2) / det, (a11 * b2 - a21 * b1) / det)
            } else {
                (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0))
            };
            Harmonic {
                omega: w,
                pinion,
                output,
                gear_lag: lag,
                output_torque: k2 * (pinion * r - lag - output),
            }
        })
        .collect();
    Ok(ChainResponse {
        harmonics,
        mean_pinion_torque: excitation.mean_pinion_torque(),
        mean_gear_lag: excitation.gear_lag.iter().sum::<f64>() / n as f64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples of a cos(h ω_m t) + b sin(h ω_m t) at n equal steps over one mesh cycle.
    fn wave(n: usize, h: usize, a: f64, b: f64) -> Vec<f64> {
        (0..n)
            .map(|j| {
                let phase = std::f64::consts::TAU * (h * j) as f64 / n as f64;
                a * phase.cos() + b * phase.sin()
            })
            .collect()
    }

    #[test]
    fn a_gear_lag_wave_on_a_rigid_input_drives_j2_as_the_closed_form_oscillator() {
        // Rigid input shaft (c_1 → ∞ holds q = 0): J_2 ẍ = k_2 (−g − x) with g = G cos ω t, so
        // M_g − M_brake = k_2 G ω² J_2 / (k_2 − ω² J_2), k_2 = c_2 + i ω d_2.
        let mut params = Params::default();
        params.drive.input_stiffness = 1e15;
        let (h, w_m, lag) = (4, 20.94, 5e-5);
        let excitation = ChainExcitation {
            mesh_frequency: w_m,
            cycles: 1,
            pinion_torque: vec![700.0; 32],
            gear_lag: wave(32, h, lag, 0.0).iter().map(|g| g + 1e-3).collect(),
        };
        let chain = forced_response(&params, &excitation).unwrap();
        let w = h as f64 * w_m;
        let k2 = Complex::new(
            params.drive.output_stiffness,
            w * params.drive.output_damping,
        );
        let j2 = params.drive.output_inertia;
        let expected = k2 * lag * (w * w * j2) / (k2 - w * w * j2);
        for t in [0.0, 0.013, 0.1] {
            let want = (expected * Complex::new(0.0, w * t).exp()).re;
            let got = chain.output_torque_deviation(t);
            assert!(
                (got - want).abs() < 1e-6 * expected.norm(),
                "{got} vs {want}"
            );
        }
        assert!(
            (chain.max_output_torque_deviation() - expected.norm()).abs() < 2e-3 * expected.norm()
        );
        assert!((chain.mean_gear_lag - 1e-3).abs() < 1e-15);
        assert!(chain.pinion(0.05).0.abs() < 1e-12);
    }

    #[test]
    fn a_torque_wave_below_the_modes_twists_the_shafts_statically() {
        // Far below the modes, with J_2 so massive that it turns steadily (x = 0), a drive-torque
        // fluctuation ΔM cos ω t twists both shafts as springs in parallel on the gears:
        // q = −ΔM / (c_1 + r² c_2).
        let mut params = Params::default();
        params.drive.output_inertia = 1e20;
        params.drive.input_damping = 0.0;
        params.drive.output_damping = 0.0;
        let (dm, w_m) = (30.0, 1e-3);
        let excitation = ChainExcitation {
            mesh_frequency: w_m,
            cycles: 1,
            pinion_torque: wave(16, 1, dm, 0.0).iter().map(|m| m + 1000.0).collect(),
            gear_lag: vec![0.0; 16],
        };
        let chain = forced_response(&params, &excitation).unwrap();
        let r = f64::from(params.pinion.teeth) / f64::from(params.gear.teeth);
        let want = -dm / (params.drive.input_stiffness + r * r * params.drive.output_stiffness);
        assert!((chain.pinion(0.0).0 - want).abs() < 1e-9 * want.abs());
        assert!((chain.mean_pinion_torque - 1000.0).abs() < 1e-9);
    }

    #[test]
    fn bad_samples_are_refused_naming_them() {
        let params = Params::default();
        let mut excitation = ChainExcitation {
            mesh_frequency: 20.0,
            cycles: 1,
            pinion_torque: vec![1.0; 8],
            gear_lag: vec![0.0; 7],
        };
        assert!(forced_response(&params, &excitation).is_err());
        excitation.gear_lag.push(f64::NAN);
        let e = forced_response(&params, &excitation)
            .unwrap_err()
            .to_string();
        assert!(e.contains("chain excitation sample"), "{e}");
        excitation.gear_lag[7] = 0.0;
        excitation.mesh_frequency = 0.0;
        assert!(forced_response(&params, &excitation).is_err());
    }
}
