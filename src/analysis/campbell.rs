//! Campbell diagram: the natural frequencies of eqs 41–43 ([`super::modes`]) as horizontal lines
//! over the pinion speed, the mesh harmonics f = k z_p n/60 (k = 1 … K) as rays through the
//! origin, and their crossings, the critical speeds n = 60 f_i/(k z_p).
//!
//! The natural frequencies are those of [`super::modes::modes`] (not recomputed): `modes`
//! returns each as the critical pinion angular speed ω_i/z_p, so f_i = z_p (ω_i/z_p)/2π [Hz].
//! In the simplified model they do not depend on speed (no gyroscopic or centrifugal terms), so
//! the lines are flat; the k-th ray crosses line i at n = 60 f_i/(k z_p), which is `modes`'
//! [`super::modes::CriticalSpeed::fraction_rpm`]`(k)`.

use super::modes::{CriticalSpeed, Modes};
use crate::{Error, Result};
use std::f64::consts::TAU;

/// One natural frequency (a horizontal line of the diagram).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NaturalFrequency {
    /// Paper symbol of its critical speed, e.g. `"ω_n,1"`.
    pub name: &'static str,
    /// Natural frequency f_i [Hz].
    pub hz: f64,
}

/// A crossing of mesh harmonic k with natural frequency `name`: a critical speed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Crossing {
    pub name: &'static str,
    /// Mesh harmonic k (1: the mesh frequency).
    pub harmonic: u32,
    /// Pinion speed of the crossing n = 60 f/(k z_p) [rpm].
    pub rpm: f64,
    /// Frequency of the crossing [Hz] (= the natural frequency).
    pub hz: f64,
}

/// The Campbell diagram over a speed range.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Campbell {
    /// Speed range [rpm].
    pub from_rpm: f64,
    pub to_rpm: f64,
    /// Pinion teeth z_p.
    pub pinion_teeth: u32,
    /// Mesh stiffness c used by `modes` [N/m].
    pub mesh_stiffness: f64,
    /// The natural frequencies (the six of [`Modes::critical_speeds`]).
    pub lines: Vec<NaturalFrequency>,
    /// Harmonics drawn, k = 1 ..= `harmonics`.
    pub harmonics: u32,
    /// Crossings inside [from_rpm, to_rpm], sorted by speed.
    pub crossings: Vec<Crossing>,
}

impl Campbell {
    /// Frequency of mesh harmonic k at pinion speed `rpm`: k z_p n/60 [Hz].
    pub fn ray_hz(&self, harmonic: u32, rpm: f64) -> f64 {
        f64::from(harmonic) * f64::from(self.pinion_teeth) * rpm / 60.0
    }
}

/// Natural frequency [Hz] of a `modes` critical speed (ω/z_p [rad/s]) for z_p teeth.
pub fn natural_frequency_hz(c: &CriticalSpeed, pinion_teeth: u32) -> f64 {
    c.rad_s * f64::from(pinion_teeth) / TAU
}

/// The Campbell diagram of `modes` over [from_rpm, to_rpm] with mesh harmonics 1 ..= `harmonics`.
pub fn campbell(modes: &Modes, from_rpm: f64, to_rpm: f64, harmonics: u32) -> Result<Campbell> {
    if !(from_rpm.is_finite() && from_rpm >= 0.0) {
        return Err(Error::out_of_range("from_rpm", from_rpm, "finite and >= 0"));
    }
    if !(to_rpm.is_finite() && to_rpm > from_rpm) {
        return Err(Error::out_of_range(
            "to_rpm",
            to_rpm,
            format!("finite and > from_rpm = {from_rpm}"),
        ));
    }
    if !(1..=50).contains(&harmonics) {
        return Err(Error::out_of_range("harmonics", harmonics, "1 ..= 50"));
    }
    let zp = modes.pinion_teeth;
    let lines: Vec<NaturalFrequency> = modes
        .critical_speeds()
        .iter()
        .map(|c| NaturalFrequency {
            name: c.name,
            hz: natural_frequency_hz(c, zp),
        })
        .collect();
    let mut crossings: Vec<Crossing> = lines
        .iter()
        .flat_map(|l| {
            (1..=harmonics).map(move |k| Crossing {
                name: l.name,
                harmonic: k,
                rpm: 60.0 * l.hz / (f64::from(k) * f64::from(zp)),
                hz: l.hz,
            })
        })
        .filter(|c| (from_rpm..=to_rpm).contains(&c.rpm))
        .collect();
    crossings.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
    Ok(Campbell {
        from_rpm,
        to_rpm,
        pinion_teeth: zp,
        mesh_stiffness: modes.mesh_stiffness,
        lines,
        harmonics,
        crossings,
    })
}
