//! Frictional-direction bearing force estimate from the static force (paper §4, eqs 44–47).
//!
//! The static bearing force in the frictional direction F_f (paper Fig. 6, from the static analysis
//! through one mesh cycle) is periodic with the mesh period. Written as a Fourier series in the
//! mesh phase θ = z_p Ω_p t (Ω_p the pinion angular speed),
//!
//! F_f(θ) = a_0 + Σ_j (a_j cos jθ + b_j sin jθ),                                   (eq 44)
//!
//! it drives each bearing as a damped oscillator in the frictional direction (eq 45),
//!
//! m δ̈_f + d δ̇_f + c δ_f = Σ_j (a_j cos jθ + b_j sin jθ).
//!
//! The paper keeps only the sine terms b_j (the phase origin at the pitch point makes F_f nearly
//! odd) and its eq 46 is garbled in the available text. The steady response used here is derived
//! directly: for the harmonic j at ω_j = j z_p Ω_p, with the complex receptance
//! H_j = 1 / (c − m ω_j² + i d ω_j),
//!
//! δ_f(t) = Σ_j Re{ (a_j − i b_j) H_j e^{i ω_j t} }
//!        = Σ_j [ (c − m ω_j²)(a_j cos + b_j sin) + d ω_j (a_j sin − b_j cos) ] / ((c − m ω_j²)² + (d ω_j)²),
//!
//! which for a_j = 0 is the structure of the paper's eq 46. At the critical speed
//! Ω_p = ω_f / (i z_p), ω_f = √(c/m), the harmonic j runs at ω_j = (j/i) ω_f. The peak-to-peak
//! bearing force is ΔF_f = c (δ_f,max − δ_f,min) (eq 47; the damping force d δ̇_f is not added, as in
//! the paper). The mean a_0 only shifts δ_f and does not enter ΔF_f.
//!
//! Fourier coefficients are computed exactly for the piecewise-linear interpolant of the sampled
//! signal (so a jump such as the friction reversal at the pitch point is resolved as well as the
//! samples bracket it), and δ_f,max/min are found by dense sampling of one period (see
//! [`FrictionEstimateSettings::samples_per_period`]).

use super::static_mesh::{static_equilibrium, StaticSettings, StaticSolution};
use crate::compliance::MeshForceModel;
use crate::{Error, Params, Result};
use std::f64::consts::PI;

/// Fourier coefficients of a periodic signal with period 2π in the phase θ.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FourierSeries {
    /// Mean a_0.
    pub mean: f64,
    /// Cosine coefficients a_1 … a_J (index 0 is harmonic 1).
    pub cos: Vec<f64>,
    /// Sine coefficients b_1 … b_J (index 0 is harmonic 1).
    pub sin: Vec<f64>,
}

impl FourierSeries {
    /// The truncated series at phase θ.
    pub fn eval(&self, theta: f64) -> f64 {
        self.mean
            + self
                .cos
                .iter()
                .zip(&self.sin)
                .enumerate()
                .map(|(k, (a, b))| {
                    let j = (k + 1) as f64;
                    a * (j * theta).cos() + b * (j * theta).sin()
                })
                .sum::<f64>()
    }

    /// The same series with the cosine terms dropped (the paper's sine-only eq 44).
    pub fn sine_only(&self) -> Self {
        Self {
            mean: self.mean,
            cos: vec![0.0; self.cos.len()],
            sin: self.sin.clone(),
        }
    }
}

/// Fourier coefficients a_0, a_j, b_j (j = 1…`harmonics`) of the periodic function given by the
/// samples `(theta_k, f_k)`, θ increasing over exactly one period [θ_0, θ_0 + 2π] (any θ_0: the
/// coefficients refer to the phase origin θ = 0), taken as the
/// piecewise-linear interpolant of the samples (integrated exactly segment by segment).
/// Two samples at the same θ describe a jump.
pub fn fourier_coefficients(samples: &[(f64, f64)], harmonics: usize) -> Result<FourierSeries> {
    if samples.len() < 2 {
        return Err(Error::out_of_range(
            "fourier samples",
            samples.len(),
            "at least 2 samples over one period",
        ));
    }
    for (k, &(t, f)) in samples.iter().enumerate() {
        if !t.is_finite() || !f.is_finite() {
            return Err(Error::out_of_range(
                format!("fourier sample {k}"),
                format!("({t}, {f})"),
                "finite phase and value",
            ));
        }
    }
    for (k, w) in samples.windows(2).enumerate() {
        if w[1].0 < w[0].0 {
            return Err(Error::out_of_range(
                format!("fourier sample {} phase", k + 1),
                w[1].0,
                format!("non-decreasing (previous {})", w[0].0),
            ));
        }
    }
    let span = samples[samples.len() - 1].0 - samples[0].0;
    if (span - 2.0 * PI).abs() > 1e-9 * 2.0 * PI {
        return Err(Error::out_of_range(
            "fourier sample phase span",
            span,
            "exactly one period, 2π",
        ));
    }

    let mut mean = 0.0;
    let mut cos = vec![0.0; harmonics];
    let mut sin = vec![0.0; harmonics];
    for w in samples.windows(2) {
        let ((t0, f0), (t1, f1)) = (w[0], w[1]);
        let h = t1 - t0;
        if h <= 0.0 {
            continue; // a jump: no area
        }
        mean += 0.5 * (f0 + f1) * h;
        let slope = (f1 - f0) / h;
        for k in 0..harmonics {
            let j = (k + 1) as f64;
            // ∫ (f0 + s (t − t0)) cos jt dt and … sin jt dt over [t0, t1], by parts.
            let (s0, c0) = (j * t0).sin_cos();
            let (s1, c1) = (j * t1).sin_cos();
            let ic = (f1 * s1 - f0 * s0) / j + slope * (c1 - c0) / (j * j);
            let is = -(f1 * c1 - f0 * c0) / j + slope * (s1 - s0) / (j * j);
            cos[k] += ic;
            sin[k] += is;
        }
    }
    let period = 2.0 * PI;
    mean /= period;
    for v in cos.iter_mut().chain(sin.iter_mut()) {
        *v /= PI;
    }
    Ok(FourierSeries { mean, cos, sin })
}

/// One damped single-degree-of-freedom oscillator m ẍ + d ẋ + c x = f(t) (eq 45).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Oscillator {
    /// Mass m [kg].
    pub mass: f64,
    /// Viscous damping d [N s/m].
    pub damping: f64,
    /// Stiffness c [N/m].
    pub stiffness: f64,
}

impl Oscillator {
    /// Undamped natural frequency √(c/m) [rad/s].
    pub fn natural_frequency(&self) -> f64 {
        (self.stiffness / self.mass).sqrt()
    }

    /// Steady-state displacement and velocity at time t under the forcing
    /// Σ_j (a_j cos jΩt + b_j sin jΩt) (the mean a_0 gives the constant a_0/c) — the derived
    /// eq 46 of the module docs. `omega` is the fundamental Ω [rad/s].
    pub fn steady_response(&self, forcing: &FourierSeries, omega: f64, t: f64) -> (f64, f64) {
        let mut x = forcing.mean / self.stiffness;
        let mut v = 0.0;
        for (k, (a, b)) in forcing.cos.iter().zip(&forcing.sin).enumerate() {
            let wj = (k + 1) as f64 * omega;
            let re = self.stiffness - self.mass * wj * wj;
            let im = self.damping * wj;
            let den = re * re + im * im;
            let (s, c) = (wj * t).sin_cos();
            // x_j = Re{(a − i b) e^{iωt} / (re + i im)}
            let xj = (re * (a * c + b * s) + im * (a * s - b * c)) / den;
            let vj = wj * (re * (-a * s + b * c) + im * (a * c + b * s)) / den;
            x += xj;
            v += vj;
        }
        (x, v)
    }

    /// Peak-to-peak steady displacement max δ − min δ over one period 2π/Ω, found by sampling
    /// `samples` evenly spaced instants.
    pub fn peak_to_peak_displacement(
        &self,
        forcing: &FourierSeries,
        omega: f64,
        samples: usize,
    ) -> f64 {
        let period = 2.0 * PI / omega;
        let n = samples.max(8);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..n {
            let t = period * k as f64 / n as f64;
            let (x, _) = self.steady_response(forcing, omega, t);
            lo = lo.min(x);
            hi = hi.max(x);
        }
        hi - lo
    }
}

/// Settings of the estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionEstimateSettings {
    /// Number of Fourier terms J kept in the sums. The paper needs at least 5; default 20.
    pub harmonics: usize,
    /// Evenly spaced instants per period at which δ_f is sampled for its max and min. Default 8192:
    /// the sampled extreme of a harmonic k is low by at most (π k / n)²/2 relative, 7e-6 for k = 4.
    pub samples_per_period: usize,
    /// The fractions i of the critical speeds, ω_f / i. Default 1…4 as in eq 47.
    pub fractions: [u32; 4],
    /// Equally spaced static positions over one mesh period for [`static_frictional_force`].
    /// Default 360 (0.05° of pinion rotation for z_p = 20).
    pub static_positions: usize,
    /// Bisection steps that locate each jump of the static force (the friction reversal at the
    /// pitch point) in [`static_frictional_force`]; 0 leaves it between two positions. Default 30
    /// (the jump located to 2⁻³⁰ of a step).
    pub jump_bisections: usize,
}

impl Default for FrictionEstimateSettings {
    fn default() -> Self {
        Self {
            harmonics: 20,
            samples_per_period: 8192,
            fractions: [1, 2, 3, 4],
            static_positions: 360,
            jump_bisections: 30,
        }
    }
}

/// Result of eqs 44–47.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrictionEstimate {
    /// Fourier series of the static frictional-direction bearing force over one mesh period [N];
    /// its phase origin is that of the samples (θ = z_p Γ_p, the pitch point, for
    /// [`static_frictional_force`]).
    pub series: FourierSeries,
    /// Fractions i (speeds ω_f / i).
    pub fractions: [u32; 4],
    /// Critical pinion speeds ω_p,f / i [rpm].
    pub pinion_rpm: [f64; 4],
    /// Critical pinion speeds ω_g,f / i [rpm].
    pub gear_rpm: [f64; 4],
    /// ΔF_p,f at ω_p,f / i, full series (sines and cosines) [N].
    pub delta_f_pinion: [f64; 4],
    /// ΔF_g,f at ω_g,f / i, full series [N].
    pub delta_f_gear: [f64; 4],
    /// ΔF_p,f with the paper's sine-only series [N].
    pub delta_f_pinion_sine_only: [f64; 4],
    /// ΔF_g,f with the paper's sine-only series [N].
    pub delta_f_gear_sine_only: [f64; 4],
}

/// Eq 47's values from the paper, i = 1…4 [N]: (ΔF_p,f, ΔF_g,f).
pub const PAPER_DELTA_F: ([f64; 4], [f64; 4]) = (
    [12300.0, 12900.0, 11400.0, 7900.0],
    [15000.0, 15500.0, 13600.0, 9200.0],
);

/// Eqs 44–47: from the static frictional-direction bearing force sampled over one mesh period
/// (`samples` as (mesh phase θ ∈ [θ_0, θ_0 + 2π], force [N]); θ = z_p Γ_p for the pinion angle Γ_p),
/// the peak-to-peak frictional bearing forces at the critical speeds ω_p,f/i and ω_g,f/i.
pub fn friction_estimate(
    samples: &[(f64, f64)],
    params: &Params,
    settings: &FrictionEstimateSettings,
) -> Result<FrictionEstimate> {
    if settings.harmonics == 0 {
        return Err(Error::out_of_range("harmonics", 0, ">= 1"));
    }
    let series = fourier_coefficients(samples, settings.harmonics)?;
    let sine = series.sine_only();
    let oscillator = |g: &crate::params::GearParams, name: &str| -> Result<Oscillator> {
        for (field, v) in [("mass", g.mass), ("bearing_stiffness", g.bearing_stiffness)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::out_of_range(
                    format!("{name}.{field}"),
                    v,
                    "finite and > 0",
                ));
            }
        }
        if !(g.bearing_damping.is_finite() && g.bearing_damping >= 0.0) {
            return Err(Error::out_of_range(
                format!("{name}.bearing_damping"),
                g.bearing_damping,
                "finite and >= 0",
            ));
        }
        Ok(Oscillator {
            mass: g.mass,
            damping: g.bearing_damping,
            stiffness: g.bearing_stiffness,
        })
    };
    let pinion = oscillator(&params.pinion, "pinion")?;
    let gear = oscillator(&params.gear, "gear")?;
    let zp = f64::from(params.pinion.teeth.max(1));
    let mut out = FrictionEstimate {
        series: series.clone(),
        fractions: settings.fractions,
        pinion_rpm: [0.0; 4],
        gear_rpm: [0.0; 4],
        delta_f_pinion: [0.0; 4],
        delta_f_gear: [0.0; 4],
        delta_f_pinion_sine_only: [0.0; 4],
        delta_f_gear_sine_only: [0.0; 4],
    };
    let n = settings.samples_per_period;
    for (k, &i) in settings.fractions.iter().enumerate() {
        let i = f64::from(i.max(1));
        // Mesh frequency z_p Ω_p = ω_f / i at the pinion speed Ω_p = ω_f / (i z_p).
        let wp = pinion.natural_frequency() / i;
        let wg = gear.natural_frequency() / i;
        out.pinion_rpm[k] = super::modes::rad_s_to_rpm(wp / zp);
        out.gear_rpm[k] = super::modes::rad_s_to_rpm(wg / zp);
        out.delta_f_pinion[k] = pinion.stiffness * pinion.peak_to_peak_displacement(&series, wp, n);
        out.delta_f_gear[k] = gear.stiffness * gear.peak_to_peak_displacement(&series, wg, n);
        out.delta_f_pinion_sine_only[k] =
            pinion.stiffness * pinion.peak_to_peak_displacement(&sine, wp, n);
        out.delta_f_gear_sine_only[k] =
            gear.stiffness * gear.peak_to_peak_displacement(&sine, wg, n);
    }
    for v in out
        .delta_f_pinion
        .iter()
        .chain(&out.delta_f_gear)
        .chain(&out.delta_f_pinion_sine_only)
        .chain(&out.delta_f_gear_sine_only)
    {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                quantity: "friction estimate ΔF_f".into(),
                time_s: 0.0,
                pinion_angle_deg: 0.0,
            });
        }
    }
    Ok(out)
}

/// One mesh period of a signal sampled against the pinion angle: the samples `(Γ_p, f)` (Γ_p
/// increasing, spanning at least one angular pitch 2π/z_p) restricted to
/// [Γ_start, Γ_start + 2π/z_p], with both ends linearly interpolated, as (mesh phase θ, f) with
/// θ = z_p (Γ_p − Γ_start) ∈ [0, 2π] — the input of [`fourier_coefficients`].
pub fn one_mesh_period(
    samples: &[(f64, f64)],
    pinion_teeth: u32,
    start_angle: f64,
) -> Result<Vec<(f64, f64)>> {
    if pinion_teeth == 0 {
        return Err(Error::out_of_range("pinion_teeth", 0, ">= 1"));
    }
    let zp = f64::from(pinion_teeth);
    let pitch = 2.0 * PI / zp;
    let end_angle = start_angle + pitch;
    let (first, last) = match (samples.first(), samples.last()) {
        (Some(f), Some(l)) => (f.0, l.0),
        _ => {
            return Err(Error::out_of_range(
                "mesh-period samples",
                0,
                "at least 2 samples",
            ))
        }
    };
    let tol = 1e-12 * pitch;
    if start_angle < first - tol || end_angle > last + tol {
        return Err(Error::out_of_range(
            "mesh-period window",
            format!("[{start_angle}, {end_angle}] rad"),
            format!("inside the sampled pinion angles [{first}, {last}] rad"),
        ));
    }
    let at = |g: f64| -> f64 {
        // Linear interpolation; the last sample at or before g and the next one after it.
        let k = samples.partition_point(|s| s.0 <= g);
        if k == 0 {
            return samples[0].1;
        }
        if k >= samples.len() {
            return samples[samples.len() - 1].1;
        }
        let (a, b) = (samples[k - 1], samples[k]);
        if b.0 > a.0 {
            a.1 + (b.1 - a.1) * (g - a.0) / (b.0 - a.0)
        } else {
            b.1
        }
    };
    let mut out = Vec::with_capacity(samples.len() + 2);
    out.push((0.0, at(start_angle)));
    for &(g, f) in samples {
        if g > start_angle && g < end_angle {
            out.push((zp * (g - start_angle), f));
        }
    }
    out.push((2.0 * PI, at(end_angle)));
    Ok(out)
}

/// The static frictional-direction bearing force (paper Fig. 6) over one mesh period centred on
/// the pitch point, Γ_p ∈ [−π/z_p, π/z_p], as (mesh phase θ = z_p Γ_p ∈ [−π, π], force [N]) —
/// the input of [`friction_estimate`].
///
/// Each position is a [`static_equilibrium`] warm-started from its neighbour. Statically the
/// pinion and the gear carry the same bearing force; the pinion's is used. A step across which
/// the force changes by more than a quarter of its whole range is a jump (the friction reversal):
/// it is located by bisection (`settings.jump_bisections`) and stored as two samples a hair
/// apart, so the Fourier integration sees a sharp step instead of a ramp. Where the equilibrium
/// fails inside a bracket (a discontinuous model), that bisection stops at the bracket reached.
pub fn static_frictional_force(
    model: &dyn MeshForceModel,
    params: &Params,
    static_settings: &StaticSettings,
    settings: &FrictionEstimateSettings,
) -> Result<Vec<(f64, f64)>> {
    let n = settings.static_positions;
    if n < 8 {
        return Err(Error::out_of_range("static_positions", n, ">= 8"));
    }
    if params.pinion.teeth == 0 {
        return Err(Error::out_of_range("pinion.teeth", 0, ">= 1"));
    }
    let zp = f64::from(params.pinion.teeth);
    let half = PI / zp;
    let force = |s: &StaticSolution| s.bearing_forces.pinion.frictional;
    let mut sols: Vec<StaticSolution> = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let angle = -half + 2.0 * half * k as f64 / n as f64;
        let sol = static_equilibrium(model, params, angle, static_settings, sols.last())?;
        sols.push(sol);
    }
    let (lo, hi) = sols
        .iter()
        .map(force)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
            (a.min(f), b.max(f))
        });
    let threshold = 0.25 * (hi - lo);
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(n + 8);
    let phase = |angle: f64| zp * angle;
    out.push((phase(sols[0].pinion_angle), force(&sols[0])));
    for w in sols.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if settings.jump_bisections > 0 && (force(b) - force(a)).abs() > threshold {
            let (mut left, mut right) = (a.clone(), b.clone());
            for _ in 0..settings.jump_bisections {
                let mid = 0.5 * (left.pinion_angle + right.pinion_angle);
                // A model whose force itself jumps there (sharp tips: a contact appears) may
                // have no equilibrium within round-off of the jump: keep the bracket so far.
                let Ok(m) = static_equilibrium(model, params, mid, static_settings, Some(&left))
                else {
                    break;
                };
                // The jump is on the side whose end value differs more from the midpoint's.
                if (force(&m) - force(&left)).abs() < (force(&right) - force(&m)).abs() {
                    left = m;
                } else {
                    right = m;
                }
            }
            out.push((phase(left.pinion_angle), force(&left)));
            out.push((phase(right.pinion_angle), force(&right)));
        }
        out.push((phase(b.pinion_angle), force(b)));
    }
    // Pin the ends to exactly −π and π (they are, up to round-off).
    if let Some(first) = out.first_mut() {
        first.0 = -PI;
    }
    if let Some(last) = out.last_mut() {
        last.0 = PI;
    }
    Ok(out)
}
