//! The steady-state run at one pinion speed (paper Fig. 7).
//!
//! 1. Solve the static equilibrium ([`super::static_mesh::static_equilibrium`]) at the start
//!    position and give every body its rigid-body speed (bearings at rest). The input shaft is
//!    twisted by the cycle-mean static drive torque, and the two low external modes (the gears
//!    turning together against the shafts, ≈ 2001 rad/s, and J_2 against the shafts, ≈ 78
//!    rad/s, both lightly damped) start on their periodic response to the static mesh's torque
//!    and transmission-error fluctuation ([`super::torsional_chain`],
//!    [`RunSettings::start_on_forced_orbit`]): both only shorten the transient (a test shows
//!    the settled values unchanged).
//! 2. Integrate eqs 18–29 with fixed-step RK4 ([`crate::dynamics::Rk4`]); the input is driven
//!    at the constant speed Ω = rpm·2π/60 (see [`crate::dynamics`] for why and for its effect on
//!    the external modes), so the mean pinion speed is Ω.
//! 3. After every window of [`RunSettings::window_cycles`] mesh cycles compare the peak-to-peak
//!    values ([`PeakToPeak`]) with the previous windows'; the run has converged when the last
//!    [`RunSettings::settle_windows`] + 1 windows all agree pairwise within
//!    [`RunSettings::tolerance`] (relative to the larger value and at least 1 % of the nominal
//!    tooth force M_brake/g_g). Comparing a span of windows, not only neighbours, keeps a slow
//!    beat of the nearly undamped low external modes (which changes little from one window to
//!    the next near its extremes) from passing as steady. A run that reaches
//!    [`RunSettings::max_cycles`] first is returned with `converged = false`, never as a steady
//!    state.
//! 4. Record [`RunSettings::output_cycles`] further mesh cycles as the [`TimeHistory`]; its
//!    peak-to-peak values are the result.
//!
//! Loss of contact (no tooth force at all) is physics: it is counted, not an error. Contact of
//! the back flanks (the backlash closed), which eqs 1–17 do not cover, is modelled by the
//! dynamics as the working-flank contact of the mirrored pair ([`crate::dynamics`]), checked at
//! every step and reported ([`SteadyState::back_flank_contact`]). A non-finite state stops the
//! run with [`crate::Error::NonFinite`].

use super::static_mesh::{bearing_components, static_equilibrium, StaticSettings};
use super::torsional_chain::{forced_response, static_excitation};
use crate::compliance::MeshForceModel;
use crate::contact::{back_flank_clearance, MeshKinematics};
use crate::dynamics::state::idx;
use crate::dynamics::{ContactForce, DynamicsOptions, Forces, GearTrain, InputDrive, Rk4, State};
use crate::error::{Error, Result};
use crate::geometry::GearPair;
use crate::params::Params;
use std::f64::consts::TAU;

/// Settings of a steady-state run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunSettings {
    /// Pinion speed n_p [rpm] (> 0).
    pub rpm: f64,
    /// Rigid bearings (removes the four bearing freedoms). Default false.
    pub stiff_bearings: bool,
    /// Least number of RK4 steps per mesh cycle. Default 64.
    pub steps_per_mesh_cycle: usize,
    /// Largest time step [s]; the step count per mesh cycle is raised to respect it. Default
    /// 5 µs (≈ 1/37 of the period of the highest mode, ω_n,3 z_p ≈ 3.4e4 rad/s, for the paper set).
    pub max_time_step: f64,
    /// Mesh cycles allowed before the run gives up (not counting the output cycles). Default 600.
    pub max_cycles: usize,
    /// Relative change of the peak-to-peak values between windows that counts as steady.
    /// Default 0.005.
    pub tolerance: f64,
    /// Mesh cycles recorded into the history after convergence. Default 2.
    pub output_cycles: usize,
    /// Mesh cycles per comparison window. Default 1.
    pub window_cycles: usize,
    /// The last `settle_windows + 1` windows must agree pairwise within the tolerance.
    /// Default 3.
    pub settle_windows: usize,
    /// Velocity scale v_ε of the regularised friction sign [m/s]. Default 0.01.
    pub friction_velocity_scale: f64,
    /// Pinion angle Γ_p at the start [rad]. Default −π/z_p (half a pitch before the pitch point,
    /// inside the double-contact zone for the paper set).
    pub start_pinion_angle: Option<f64>,
    /// Store every n-th step in the history. Default 1.
    pub output_every: usize,
    /// Static positions over one mesh cycle whose mean drive torque sets the initial input
    /// shaft twist (0: the start position's own). Default 16.
    pub mean_torque_positions: usize,
    /// Start the low external modes on their forced response to the static mesh's torque and
    /// transmission-error fluctuation
    /// (see [`steady_state`]'s source). Default true.
    pub start_on_forced_orbit: bool,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            rpm: 2000.0,
            stiff_bearings: false,
            steps_per_mesh_cycle: 64,
            max_time_step: 5e-6,
            max_cycles: 600,
            tolerance: 0.005,
            output_cycles: 2,
            window_cycles: 1,
            settle_windows: 3,
            friction_velocity_scale: 0.01,
            start_pinion_angle: None,
            output_every: 1,
            mean_torque_positions: 16,
            start_on_forced_orbit: true,
        }
    }
}

/// Peak-to-peak values over a window [N].
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PeakToPeak {
    /// Bearing force of the pinion in the normal / frictional direction (eqs 39–40).
    pub pinion_normal: f64,
    pub pinion_frictional: f64,
    /// Bearing force of the gear in the normal / frictional direction.
    pub gear_normal: f64,
    pub gear_frictional: f64,
    /// The largest elastic tooth normal force F_i in the window (a peak, not a peak-to-peak).
    pub max_tooth_force: f64,
}

/// One output sample.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HistorySample {
    /// Time since the start of the run [s].
    pub time: f64,
    /// Γ_1, Γ_p, Γ_g, Γ_2, bearing deflections and their rates.
    pub state: State,
    /// Every contact with its forces and relative velocities.
    pub contacts: Vec<ContactForce>,
    /// Bearing forces (force of the bearing on the gear, eqs 39–40 directions) [N].
    pub pinion_bearing_force_normal: f64,
    pub pinion_bearing_force_frictional: f64,
    pub gear_bearing_force_normal: f64,
    pub gear_bearing_force_frictional: f64,
    /// Transmission error g_p Γ_p − g_g Γ_g [m].
    pub transmission_error: f64,
}

/// Output samples over the last `output_cycles` mesh cycles.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct TimeHistory {
    pub samples: Vec<HistorySample>,
}

/// The first instant at which the back flanks touched (the backlash closed). Eqs 1–17 do not
/// cover it; the dynamics models it by the mirrored pair, and the run reports it because it
/// means rattle (the teeth crossed the whole backlash).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BackFlankContact {
    pub time: f64,
    pub pinion_angle: f64,
    /// Back-flank clearance there [m] (< 0: interpenetration).
    pub clearance: f64,
}

/// Result of [`steady_state`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SteadyState {
    /// Whether the peak-to-peak values settled within the tolerance.
    pub converged: bool,
    /// Mesh cycles run before the output window.
    pub cycles: usize,
    /// Peak-to-peak values over the output window (the last window if `output_cycles` = 0).
    pub peak_to_peak: PeakToPeak,
    pub history: TimeHistory,
    /// Largest relative change among the last `settle_windows + 1` windows.
    pub last_change: f64,
    /// Mean pinion speed over the output window [rad/s] and the requested one.
    pub mean_pinion_speed: f64,
    pub requested_pinion_speed: f64,
    /// Time step [s] and steps per mesh cycle used.
    pub time_step: f64,
    pub steps_per_mesh_cycle: usize,
    /// Fraction of the output window's samples without any loaded tooth (loss of contact).
    pub contact_loss_fraction: f64,
    /// Smallest back-flank clearance over the whole run [m] (the normal backlash when the
    /// teeth never part), checked at every step with [`crate::contact::back_flank_clearance`].
    pub min_back_flank_clearance: f64,
    /// The first back-flank contact, if the backlash closed at any time of the run.
    pub back_flank_contact: Option<BackFlankContact>,
}

/// Running extremes of the window quantities.
#[derive(Debug, Clone, Copy)]
struct Extremes {
    min: [f64; 4],
    max: [f64; 4],
    max_force: f64,
}

impl Extremes {
    fn new() -> Self {
        Self {
            min: [f64::INFINITY; 4],
            max: [f64::NEG_INFINITY; 4],
            max_force: 0.0,
        }
    }
    fn add(&mut self, values: [f64; 4], max_force: f64) {
        for ((lo, hi), v) in self.min.iter_mut().zip(self.max.iter_mut()).zip(values) {
            *lo = lo.min(v);
            *hi = hi.max(v);
        }
        self.max_force = self.max_force.max(max_force);
    }
    fn peak_to_peak(&self) -> PeakToPeak {
        let pp = |i: usize| self.max[i] - self.min[i];
        PeakToPeak {
            pinion_normal: pp(0),
            pinion_frictional: pp(1),
            gear_normal: pp(2),
            gear_frictional: pp(3),
            max_tooth_force: self.max_force,
        }
    }
}

impl PeakToPeak {
    fn values(&self) -> [f64; 5] {
        [
            self.pinion_normal,
            self.pinion_frictional,
            self.gear_normal,
            self.gear_frictional,
            self.max_tooth_force,
        ]
    }
    /// Largest relative change from `previous`, each relative to the larger of its value and
    /// `floor`.
    pub fn relative_change(&self, previous: &PeakToPeak, floor: f64) -> f64 {
        self.values()
            .iter()
            .zip(previous.values())
            .map(|(a, b)| (a - b).abs() / a.abs().max(b.abs()).max(floor))
            .fold(0.0, f64::max)
    }
}

/// Bearing force components (pinion n, f, gear n, f) of a force evaluation.
pub fn bearing_force_components(forces: &Forces, alpha0: f64) -> [f64; 4] {
    let (pn, pf) = bearing_components(forces.bearing_force_pinion, alpha0);
    let (gn, gf) = bearing_components(forces.bearing_force_gear, alpha0);
    [pn, pf, gn, gf]
}

/// Runs the gear train at `settings.rpm` to steady state (see the module docs).
pub fn steady_state(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &RunSettings,
) -> Result<SteadyState> {
    if !(settings.rpm.is_finite() && settings.rpm > 0.0) {
        return Err(Error::out_of_range("rpm", settings.rpm, "finite and > 0"));
    }
    if !(settings.max_time_step.is_finite() && settings.max_time_step > 0.0) {
        return Err(Error::out_of_range(
            "max_time_step",
            settings.max_time_step,
            "finite and > 0",
        ));
    }
    if settings.steps_per_mesh_cycle == 0
        || settings.window_cycles == 0
        || settings.output_every == 0
    {
        return Err(Error::out_of_range(
            "steps_per_mesh_cycle / window_cycles / output_every",
            format!(
                "{} / {} / {}",
                settings.steps_per_mesh_cycle, settings.window_cycles, settings.output_every
            ),
            "≥ 1",
        ));
    }
    if !(settings.tolerance.is_finite() && settings.tolerance > 0.0) {
        return Err(Error::out_of_range("tolerance", settings.tolerance, "> 0"));
    }
    let pair = GearPair::new(params);
    let alpha0 = pair.working_pressure_angle;
    let zp = f64::from(params.pinion.teeth);
    let speed = settings.rpm * TAU / 60.0;
    let mesh_period = TAU / (speed * zp);
    let steps = settings
        .steps_per_mesh_cycle
        .max((mesh_period / settings.max_time_step).ceil() as usize);
    let dt = mesh_period / steps as f64;

    let start = settings
        .start_pinion_angle
        .unwrap_or(-std::f64::consts::PI / zp);
    let static_settings = StaticSettings {
        stiff_bearings: settings.stiff_bearings,
        ..StaticSettings::default()
    };
    let initial = static_equilibrium(model, params, start, &static_settings, None)?;
    let mut y = initial.to_state(params, speed);
    // The input shaft is twisted by the cycle-mean static drive torque rather than the one at
    // the start position: a mismatch ΔM would set the nearly undamped low external mode
    // (≈ 78 rad/s, ζ ≈ 4e-4) ringing with amplitude ΔM, which never settles.
    if params.drive.input_stiffness > 0.0 && settings.mean_torque_positions > 0 {
        let n = settings.mean_torque_positions;
        let ratio = zp / f64::from(params.gear.teeth);
        let excitation = static_excitation(model, params, &static_settings, speed, &initial, n)?;
        let mean_torque = excitation.mean_pinion_torque();
        y.set_q(
            idx::GAMMA_1,
            initial.pinion_angle + mean_torque / params.drive.input_stiffness,
        );
        if settings.start_on_forced_orbit && n >= 3 {
            // Start both low external modes (the gears turning together against the shafts,
            // ≈ 2001 rad/s, and J_2 against them, ≈ 78 rad/s) on their periodic response to
            // the static mesh's torque and transmission-error fluctuation
            // ([`super::torsional_chain`]) instead of at rest: their free oscillations, damped
            // only by d_1, d_2, would otherwise outlast the run (≈ 32 s per e-fold for the
            // 78 rad/s mode, i.e. 100 mesh cycles at 10 rpm).
            let chain = forced_response(params, &excitation)?;
            let (q0, v0) = chain.pinion(0.0);
            let (x0, vx0) = chain.output(0.0);
            let (g0, vg0) = chain.gear_lag(0.0);
            y.set_q(idx::GAMMA_P, y.q(idx::GAMMA_P) + q0);
            y.set_v(idx::GAMMA_P, y.v(idx::GAMMA_P) + v0);
            // The static gear angle at the start already lags by g(0).
            y.set_q(idx::GAMMA_G, y.q(idx::GAMMA_G) + ratio * q0);
            y.set_v(idx::GAMMA_G, y.v(idx::GAMMA_G) + ratio * v0 - vg0);
            // Γ_2 = r Γ_p,rigid − ḡ − M_brake/c_2 + x; the static one is Γ_g − M_brake/c_2.
            y.set_q(idx::GAMMA_2, y.q(idx::GAMMA_2) + g0 + x0);
            y.set_v(idx::GAMMA_2, y.v(idx::GAMMA_2) + vx0);
        }
    }
    let options = DynamicsOptions {
        stiff_bearings: settings.stiff_bearings,
        input: InputDrive::ConstantSpeed { speed_rad_s: speed },
        friction_velocity_scale: settings.friction_velocity_scale,
    };
    let mut train = GearTrain::new(model, params, options)?;
    let mut rk = Rk4::new();
    let mut back = BackFlankWatch::default();
    let floor = 0.01 * params.drive.brake_torque.abs() / pair.gear.base_radius;

    let mut t = 0.0;
    let mut step_index: u64 = 0;
    let mut cycles = 0;
    let span = settings.settle_windows.max(1) + 1;
    let mut recent: std::collections::VecDeque<PeakToPeak> =
        std::collections::VecDeque::with_capacity(span + 1);
    let mut last_change = f64::INFINITY;
    let mut last_pp = PeakToPeak::default();
    let mut converged = false;
    let mut window_speed = speed;
    while cycles + settings.window_cycles <= settings.max_cycles.max(settings.window_cycles) {
        let mut ext = Extremes::new();
        let (gamma_p0, t0) = (y.q(idx::GAMMA_P), t);
        for _ in 0..settings.window_cycles * steps {
            back.check(train.kinematics(), t, &y);
            rk.step_observed(&mut train, t, dt, &mut y, |f| {
                let max_force = f
                    .contacts
                    .iter()
                    .map(|c| c.elastic_force)
                    .fold(0.0, f64::max);
                ext.add(bearing_force_components(f, alpha0), max_force);
            })?;
            step_index += 1;
            t = step_index as f64 * dt;
        }
        cycles += settings.window_cycles;
        window_speed = (y.q(idx::GAMMA_P) - gamma_p0) / (t - t0);
        let pp = ext.peak_to_peak();
        recent.push_back(pp);
        if recent.len() > span {
            recent.pop_front();
        }
        last_pp = pp;
        if recent.len() == span {
            last_change = recent
                .iter()
                .enumerate()
                .flat_map(|(i, a)| {
                    recent
                        .iter()
                        .skip(i + 1)
                        .map(move |b| a.relative_change(b, floor))
                })
                .fold(0.0, f64::max);
            if last_change < settings.tolerance {
                converged = true;
                break;
            }
        }
        if cycles >= settings.max_cycles {
            break;
        }
    }

    // Output window.
    let mut history = TimeHistory::default();
    let mut ext = Extremes::new();
    let output_steps = settings.output_cycles * steps;
    let gamma_p_start = y.q(idx::GAMMA_P);
    let t_start = t;
    let mut unloaded = 0usize;
    let mut sampled = 0usize;
    for i in 0..output_steps {
        let keep = i % settings.output_every == 0;
        let state_before = y;
        let time_before = t;
        let mut sample: Option<HistorySample> = None;
        back.check(train.kinematics(), t, &y);
        rk.step_observed(&mut train, t, dt, &mut y, |f| {
            let comps = bearing_force_components(f, alpha0);
            let max_force = f
                .contacts
                .iter()
                .map(|c| c.elastic_force)
                .fold(0.0, f64::max);
            ext.add(comps, max_force);
            if keep {
                sample = Some(HistorySample {
                    time: time_before,
                    state: state_before,
                    contacts: f.contacts.clone(),
                    pinion_bearing_force_normal: comps[0],
                    pinion_bearing_force_frictional: comps[1],
                    gear_bearing_force_normal: comps[2],
                    gear_bearing_force_frictional: comps[3],
                    transmission_error: pair.pinion.base_radius * state_before.q(idx::GAMMA_P)
                        - pair.gear.base_radius * state_before.q(idx::GAMMA_G),
                });
            }
        })?;
        if let Some(s) = sample {
            sampled += 1;
            if s.contacts.iter().all(|c| c.elastic_force <= 0.0) {
                unloaded += 1;
            }
            history.samples.push(s);
        }
        step_index += 1;
        t = step_index as f64 * dt;
    }
    let (peak_to_peak, mean_pinion_speed) = if output_steps > 0 {
        (
            ext.peak_to_peak(),
            (y.q(idx::GAMMA_P) - gamma_p_start) / (t - t_start),
        )
    } else {
        (last_pp, window_speed)
    };
    Ok(SteadyState {
        converged,
        cycles,
        peak_to_peak,
        history,
        last_change,
        mean_pinion_speed,
        requested_pinion_speed: speed,
        time_step: dt,
        steps_per_mesh_cycle: steps,
        contact_loss_fraction: if sampled > 0 {
            unloaded as f64 / sampled as f64
        } else {
            0.0
        },
        min_back_flank_clearance: back.min_clearance,
        back_flank_contact: back.first,
    })
}

/// Watches the back-flank clearance at every step.
struct BackFlankWatch {
    min_clearance: f64,
    first: Option<BackFlankContact>,
}

impl Default for BackFlankWatch {
    fn default() -> Self {
        Self {
            min_clearance: f64::INFINITY,
            first: None,
        }
    }
}

impl BackFlankWatch {
    fn check(&mut self, kin: &MeshKinematics, t: f64, y: &State) {
        let gp = y.q(idx::GAMMA_P);
        let clearance = back_flank_clearance(kin, gp, y.q(idx::GAMMA_G), &y.deflection());
        self.min_clearance = self.min_clearance.min(clearance);
        if clearance < 0.0 && self.first.is_none() {
            self.first = Some(BackFlankContact {
                time: t,
                pinion_angle: gp,
                clearance,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gear_turned_ahead_by_more_than_the_backlash_is_reported_as_back_flank_contact() {
        // At the pitch position the back flanks are j_n apart along their line of action; turning
        // the gear ahead by (j_n + 10 µm)/g_g closes them by 10 µm more than the backlash.
        let params = Params::default();
        let pair = GearPair::new(&params);
        let kin = MeshKinematics::new(&pair).unwrap();
        let jn = params.geometry.normal_backlash;
        let mut watch = BackFlankWatch::default();
        let mut y = State::default();
        watch.check(&kin, 0.0, &y);
        assert!(
            (watch.min_clearance - jn).abs() < 1e-9,
            "{}",
            watch.min_clearance
        );
        assert!(watch.first.is_none());
        y.set_q(idx::GAMMA_G, (jn + 1e-5) / pair.gear.base_radius);
        watch.check(&kin, 1.5, &y);
        let first = watch.first.expect("back-flank contact reported");
        assert_eq!(first.time, 1.5);
        assert!((first.clearance + 1e-5).abs() < 1e-8, "{}", first.clearance);
    }
}
