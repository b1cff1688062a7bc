//! The dynamic factor over speed: the simulated K_v,sim(n) beside ISO 6336-1:2006 method B.
//!
//! # Simulated
//! K_v,sim(n) = max_t F_i(n) / max F_i,static: the largest elastic tooth force of the
//! steady-state run at n (a sweep row's `max_tooth_force_n`) over the largest tooth force of the
//! static analysis through one mesh at the same brake torque and friction
//! ([`super::static_mesh::static_mesh`], [`static_max_tooth_force`]).
//!
//! # ISO 6336-1:2006, clause 6 (dynamic factor), method B ([`iso_dynamic_factor`])
//! Units as the standard: lengths in mm, deviations in µm, stiffness in N/(mm µm), masses per
//! face width in kg/mm.
//! - Resonance running speed of the pinion:
//!   n_E1 = 30 000/(π z_1) · √(c_γα / m_red) [min⁻¹], with the reduced mass per face width
//!   m_red = m_1* m_2*/(m_1* + m_2*), m_i* = J_i*/r_bi², here from the model's own
//!   inertias J_i/b (the standard also estimates J* from solid discs; the model knows J).
//! - Resonance ratio N = n_1/n_E1; lower limit of the main resonance range
//!   N_S = 0.85, or 0.5 + 0.35 √(F_t K_A/(100 b)) when F_t K_A/b < 100 N/mm.
//! - Subcritical N ≤ N_S: K_v = N K + 1, K = C_v1 B_p + C_v2 B_f + C_v3 B_k;
//!   main resonance N_S < N ≤ 1.15: K_v = C_v1 B_p + C_v2 B_f + C_v4 B_k + 1;
//!   intermediate 1.15 < N < 1.5: linear between K_v(1.15) and K_v(1.5);
//!   supercritical N ≥ 1.5: K_v = C_v5 B_p + C_v6 B_f + C_v7.
//! - B_p = c′ f_pb,eff/(F_t K_A/b), B_f = c′ f_f,eff/(F_t K_A/b), B_k = |1 − c′ C_a/(F_t K_A/b)|,
//!   f_pb,eff = f_pb − y_p, f_f,eff = f_fα − y_f (running-in allowances y_p = y_α(f_pb),
//!   y_f = y_α(f_fα)), C_a the tip relief.
//! - C_v1 … C_v7 from the total contact ratio ε_γ (= ε_α for spur gears; the standard's table
//!   for 1 < ε_γ ≤ 2 and ε_γ > 2).
//! - c′ and c_γα: [`crate::compliance::stiffness::iso6336_stiffness`] (clause 9).
//!
//! All of it is clause 6.5 of the 2006 edition (method B; the resonance speed and ratio are in
//! its opening subclauses, the four speed ranges in the following ones). The sub-clause and
//! equation numbers were not checked against the text of the standard here and are left out.
//!
//! The deviations, each from the first of: the settings' override (the CLI flags), the
//! configuration's modification ([`super::iso_deviations`]: the pitch deviations, flank offsets
//! and eccentricity give f_pb, the measured profile f_fα, the tip relief C_a), the defaults of the
//! accuracy grade Q (`rating.accuracy_grade`). [`IsoMethodB`] says which ([`DeviationSource`]).
//! The grade's defaults are the ISO 1328-1:1995 tolerances for the actual m and d (not the
//! standard's interval means, and unrounded): single pitch f_pt = 0.3 (m + 0.4 √d + 4) ·
//! 2^{(Q−5)/2}, profile form f_fα = (2.5 √m + 0.17 √d + 0.5) · 2^{(Q−5)/2} [µm]; the base-pitch
//! deviation is taken as f_pb = f_pt cos α. Without a tip relief C_a = 0 (the paper's teeth have
//! only tip rounding), so B_k = 1.

use super::iso_deviations;
use super::static_mesh::{static_mesh, StaticSettings};
use super::sweep::SweepRow;
use crate::compliance::stiffness::iso6336_stiffness;
use crate::compliance::MeshForceModel;
use crate::config::parameter_table::Section;
use crate::geometry::basic::GearPair;
use crate::{Error, Params, Result};

/// Settings of the ISO 6336-1 method B dynamic factor beyond the configuration (whose
/// `[rating]` gives the accuracy grade and K_A, and whose modification the deviations).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IsoSettings {
    /// Base pitch deviation f_pb [µm]; `None`: from the modification, else the grade.
    pub pitch_deviation_um: Option<f64>,
    /// Profile form deviation f_fα [µm]; `None`: from the measured profile, else the grade.
    pub profile_form_deviation_um: Option<f64>,
    /// Tip relief C_a [µm]; `None`: from the modification, else 0.
    pub tip_relief_um: Option<f64>,
    /// Running-in allowance as a fraction of the deviation, y = `running_in_factor` · f, capped
    /// at `running_in_cap_um`. Default 0.075 and 3 µm (the running-in allowance y_α of
    /// ISO 6336-1 for case-hardened or nitrided steel).
    pub running_in_factor: f64,
    pub running_in_cap_um: f64,
}

impl Default for IsoSettings {
    fn default() -> Self {
        Self {
            pitch_deviation_um: None,
            profile_form_deviation_um: None,
            tip_relief_um: None,
            running_in_factor: 0.075,
            running_in_cap_um: 3.0,
        }
    }
}

/// Where a deviation of method B came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DeviationSource {
    /// The settings' override (a CLI flag).
    Given,
    /// The configuration's modification and deviations.
    Modification,
    /// The tolerance of the accuracy grade.
    Grade,
    /// None given, none assumed (the tip relief: 0).
    None,
}

impl DeviationSource {
    pub fn name(self) -> &'static str {
        match self {
            DeviationSource::Given => "given",
            DeviationSource::Modification => "modification",
            DeviationSource::Grade => "grade",
            DeviationSource::None => "none",
        }
    }
}

/// Speed regime of method B.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// N ≤ N_S.
    Subcritical,
    /// N_S < N ≤ 1.15.
    MainResonance,
    /// 1.15 < N < 1.5.
    Intermediate,
    /// N ≥ 1.5.
    Supercritical,
}

impl Regime {
    pub fn name(self) -> &'static str {
        match self {
            Regime::Subcritical => "subcritical",
            Regime::MainResonance => "main_resonance",
            Regime::Intermediate => "intermediate",
            Regime::Supercritical => "supercritical",
        }
    }
}

/// Everything method B needs that does not depend on speed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct IsoMethodB {
    /// Single-pair stiffness c′ and mesh stiffness c_γα [N/(mm µm)].
    pub c_prime: f64,
    pub c_gamma_alpha: f64,
    /// Reduced mass per face width m_red [kg/mm].
    pub reduced_mass_kg_per_mm: f64,
    /// Resonance running speed of the pinion n_E1 [rpm].
    pub n_e1_rpm: f64,
    /// Lower limit of the main resonance range N_S.
    pub n_s: f64,
    /// Nominal tangential load F_t [N] and the line load F_t K_A / b [N/mm].
    pub tangential_load_n: f64,
    pub line_load_n_per_mm: f64,
    /// ISO 1328-1 accuracy grade Q and application factor K_A (the configuration's `[rating]`).
    pub accuracy_grade: u32,
    pub application_factor: f64,
    /// Deviations used [µm]: f_pb, f_fα, their effective values after running-in, C_a.
    pub f_pb_um: f64,
    pub f_f_alpha_um: f64,
    pub f_pb_eff_um: f64,
    pub f_f_eff_um: f64,
    pub tip_relief_um: f64,
    /// Where f_pb, f_fα and C_a came from.
    pub f_pb_source: DeviationSource,
    pub f_f_alpha_source: DeviationSource,
    pub tip_relief_source: DeviationSource,
    /// B_p, B_f, B_k.
    pub b_p: f64,
    pub b_f: f64,
    pub b_k: f64,
    /// Total contact ratio ε_γ (= ε_α).
    pub contact_ratio: f64,
    /// C_v1 … C_v7.
    pub c_v: [f64; 7],
}

/// ISO 1328-1:1995 single pitch tolerance f_pt [µm] at grade Q for module m and reference
/// diameter d [mm] (unrounded).
pub fn iso1328_single_pitch_um(module_mm: f64, diameter_mm: f64, grade: u32) -> f64 {
    0.3 * (module_mm + 0.4 * diameter_mm.sqrt() + 4.0) * grade_factor(grade)
}

/// ISO 1328-1:1995 profile form tolerance f_fα [µm] at grade Q (unrounded).
pub fn iso1328_profile_form_um(module_mm: f64, diameter_mm: f64, grade: u32) -> f64 {
    (2.5 * module_mm.sqrt() + 0.17 * diameter_mm.sqrt() + 0.5) * grade_factor(grade)
}

/// 2^{(Q−5)/2}: each grade is a step of √2.
fn grade_factor(grade: u32) -> f64 {
    2f64.powf((f64::from(grade) - 5.0) / 2.0)
}

/// C_v1 … C_v7 of method B for the total contact ratio ε_γ (ISO 6336-1:2006, the table of method B).
pub fn c_v_factors(eps: f64) -> [f64; 7] {
    let le2 = eps <= 2.0;
    let c_v7 = if eps <= 1.5 {
        0.75
    } else if eps <= 2.5 {
        0.125 * (std::f64::consts::PI * (eps - 2.0)).sin() + 0.875
    } else {
        1.0
    };
    [
        0.32,
        if le2 { 0.34 } else { 0.57 / (eps - 0.3) },
        if le2 { 0.23 } else { 0.096 / (eps - 1.56) },
        if le2 {
            0.90
        } else {
            (0.57 - 0.05 * eps) / (eps - 1.44)
        },
        0.47,
        if le2 { 0.47 } else { 0.12 / (eps - 1.74) },
        c_v7,
    ]
}

/// The speed-independent part of method B for the pair of `params` (module docs).
pub fn iso_method_b(params: &Params, settings: &IsoSettings) -> Result<IsoMethodB> {
    // The rating's ranges are those of the parameter table, their one home.
    let errors: Vec<_> = Section::Rating
        .parameters()
        .filter_map(|spec| spec.check(params))
        .collect();
    if !errors.is_empty() {
        return Err(Error::InvalidFields { errors });
    }
    let grade = params.rating.accuracy_grade;
    let ka = params.rating.application_factor;
    for (field, v) in [
        ("pitch_deviation_um", settings.pitch_deviation_um),
        (
            "profile_form_deviation_um",
            settings.profile_form_deviation_um,
        ),
        ("tip_relief_um", settings.tip_relief_um),
        ("running_in_factor", Some(settings.running_in_factor)),
        ("running_in_cap_um", Some(settings.running_in_cap_um)),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::out_of_range(field, v, "finite and >= 0"));
            }
        }
    }
    let pair = GearPair::new(params);
    let b_mm = pair.face_width * 1e3;
    let z1 = f64::from(params.pinion.teeth);
    // m_i* = J_i/(r_bi² b) [kg/m per m of face width → kg/mm].
    let m1 = params.pinion.inertia / (pair.pinion.base_radius.powi(2) * b_mm);
    let m2 = params.gear.inertia / (pair.gear.base_radius.powi(2) * b_mm);
    let m_red = m1 * m2 / (m1 + m2);
    let (c_prime, c_gamma_alpha) = iso6336_stiffness(&pair, params.geometry.rack.dedendum_factor);
    let n_e1 = 30_000.0 / (std::f64::consts::PI * z1) * (c_gamma_alpha / m_red).sqrt();
    // F_t = 2000 T_1/d_1 with T_1 = M_brake z_p/z_g: F_t = M_brake / r_2.
    let ft = params.drive.brake_torque.abs() / pair.gear.pitch_radius;
    let line = ft * ka / b_mm;
    let n_s = if line < 100.0 {
        0.5 + 0.35 * (line / 100.0).sqrt()
    } else {
        0.85
    };
    let m_mm = pair.pinion.module * 1e3;
    let d_mm = 2.0 * pair.pinion.pitch_radius * 1e3;
    let um = |m: f64| m * 1e6;
    let (f_pb, f_pb_source) = pick(
        settings.pitch_deviation_um,
        iso_deviations::base_pitch_deviation(params).map(um),
        || iso1328_single_pitch_um(m_mm, d_mm, grade) * pair.pinion.pressure_angle.cos(),
    );
    let (f_fa, f_f_alpha_source) = pick(
        settings.profile_form_deviation_um,
        iso_deviations::profile_form_deviation(params)?.map(um),
        || iso1328_profile_form_um(m_mm, d_mm, grade),
    );
    let (tip_relief_um, tip_relief_source) = match (
        settings.tip_relief_um,
        iso_deviations::tip_relief(params).map(um),
    ) {
        (Some(c), _) => (c, DeviationSource::Given),
        (None, Some(c)) => (c, DeviationSource::Modification),
        (None, None) => (0.0, DeviationSource::None),
    };
    let running_in = |f: f64| (settings.running_in_factor * f).min(settings.running_in_cap_um);
    let f_pb_eff = (f_pb - running_in(f_pb)).max(0.0);
    let f_f_eff = (f_fa - running_in(f_fa)).max(0.0);
    let eps = pair.contact_ratio();
    Ok(IsoMethodB {
        c_prime,
        c_gamma_alpha,
        reduced_mass_kg_per_mm: m_red,
        n_e1_rpm: n_e1,
        n_s,
        tangential_load_n: ft,
        line_load_n_per_mm: line,
        f_pb_um: f_pb,
        f_f_alpha_um: f_fa,
        f_pb_eff_um: f_pb_eff,
        f_f_eff_um: f_f_eff,
        tip_relief_um,
        f_pb_source,
        f_f_alpha_source,
        tip_relief_source,
        accuracy_grade: grade,
        application_factor: ka,
        b_p: c_prime * f_pb_eff / line,
        b_f: c_prime * f_f_eff / line,
        b_k: (1.0 - c_prime * tip_relief_um / line).abs(),
        contact_ratio: eps,
        c_v: c_v_factors(eps),
    })
}

/// The first of a given value, the modification's, the grade's, with its source.
fn pick(
    given: Option<f64>,
    modification: Option<f64>,
    grade: impl FnOnce() -> f64,
) -> (f64, DeviationSource) {
    match (given, modification) {
        (Some(v), _) => (v, DeviationSource::Given),
        (None, Some(v)) => (v, DeviationSource::Modification),
        (None, None) => (grade(), DeviationSource::Grade),
    }
}

impl IsoMethodB {
    /// The regime of the resonance ratio N.
    pub fn regime(&self, n_ratio: f64) -> Regime {
        if n_ratio <= self.n_s {
            Regime::Subcritical
        } else if n_ratio <= 1.15 {
            Regime::MainResonance
        } else if n_ratio < 1.5 {
            Regime::Intermediate
        } else {
            Regime::Supercritical
        }
    }

    /// K_v at the resonance ratio N = n_1/n_E1 (module docs).
    pub fn k_v(&self, n_ratio: f64) -> f64 {
        let c = &self.c_v;
        let (bp, bf, bk) = (self.b_p, self.b_f, self.b_k);
        let main = c[0] * bp + c[1] * bf + c[3] * bk + 1.0;
        let supercritical = c[4] * bp + c[5] * bf + c[6];
        match self.regime(n_ratio) {
            Regime::Subcritical => n_ratio * (c[0] * bp + c[1] * bf + c[2] * bk) + 1.0,
            Regime::MainResonance => main,
            Regime::Intermediate => supercritical + (main - supercritical) / 0.35 * (1.5 - n_ratio),
            Regime::Supercritical => supercritical,
        }
    }
}

/// One speed of the dynamic-factor comparison.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DynamicFactorRow {
    /// Pinion speed [rpm].
    pub rpm: f64,
    /// K_v,sim = largest dynamic / largest static tooth force.
    pub kv_sim: f64,
    /// K_v of ISO 6336-1 method B.
    pub kv_iso: f64,
    /// Resonance ratio N = n/n_E1.
    pub n_over_n_e1: f64,
    pub regime: Regime,
    /// Whether the run reached its steady state.
    pub converged: bool,
}

impl DynamicFactorRow {
    pub const CSV_HEADER: &'static str = "rpm,kv_sim,kv_iso,n_over_n_e1,regime,converged";

    pub fn csv_line(&self) -> String {
        format!(
            "{},{},{},{},{},{}",
            self.rpm,
            self.kv_sim,
            self.kv_iso,
            self.n_over_n_e1,
            self.regime.name(),
            self.converged
        )
    }
}

/// The largest tooth force of the static analysis through one mesh [N] (the K_v,sim
/// denominator), at the parameters' brake torque and friction.
pub fn static_max_tooth_force(
    model: &dyn MeshForceModel,
    params: &Params,
    stiff_bearings: bool,
) -> Result<f64> {
    let settings = StaticSettings {
        stiff_bearings,
        ..StaticSettings::default()
    };
    let rows = static_mesh(model, params, &settings)?;
    let max = rows
        .iter()
        .flat_map(|r| r.contacts.iter().map(|c| c.loaded.force))
        .fold(0.0, f64::max);
    if !(max.is_finite() && max > 0.0) {
        return Err(Error::out_of_range(
            "static tooth force",
            max,
            "> 0 (the static mesh carries the brake torque)",
        ));
    }
    Ok(max)
}

/// K_v,sim and K_v,ISO at every row of a sweep.
pub fn dynamic_factor(
    rows: &[SweepRow],
    static_max_force: f64,
    iso: &IsoMethodB,
) -> Vec<DynamicFactorRow> {
    rows.iter()
        .map(|r| {
            let n = r.rpm / iso.n_e1_rpm;
            DynamicFactorRow {
                rpm: r.rpm,
                kv_sim: r.max_tooth_force_n / static_max_force,
                kv_iso: iso.k_v(n),
                n_over_n_e1: n,
                regime: iso.regime(n),
                converged: r.converged,
            }
        })
        .collect()
}
