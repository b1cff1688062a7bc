//! The steady-state run at one pinion speed (paper Fig. 7), in named stages over one stepping
//! routine ([`steady_state_with`]; [`steady_state`] is the same run without cancel or progress):
//!
//! 0. [`RunSettings::validate`] checks the settings before any work.
//! 1. [`start_state`]: solve the static equilibrium ([`super::static_mesh::static_equilibrium`]) at the start
//!    position and give every body its rigid-body speed (bearings at rest). The input shaft is
//!    twisted by the cycle-mean static drive torque, and the two low external modes (the gears
//!    turning together against the shafts, ≈ 2001 rad/s, and J_2 against the shafts, ≈ 78
//!    rad/s, both lightly damped) start on their periodic response to the static mesh's torque
//!    and transmission-error fluctuation ([`super::torsional_chain`],
//!    [`RunSettings::start_on_forced_orbit`]): both only shorten the transient (a test shows
//!    the settled values unchanged).
//! 2. Every step of the fixed grid t_k = k Δt integrates eqs 18–29 with RK4, stopping inside the
//!    step where a contact enters, leaves or crosses its friction band
//!    ([`crate::dynamics::SwitchedRk4`]); the input is driven at the constant speed
//!    Ω = rpm·2π/60 (see [`crate::dynamics`] for why and for its effect on the external modes),
//!    so the mean pinion speed is Ω. The window extremes are read at the grid times, with the
//!    parabolic vertex of three samples where one is a local extreme (`extremes`).
//! 3. `settle`: after every window of [`RunSettings::window_cycles`] mesh cycles compare the peak-to-peak
//!    values ([`PeakToPeak`]) with the previous windows'; the run has converged when the last
//!    [`RunSettings::settle_windows`] + 1 windows all agree pairwise within
//!    [`RunSettings::tolerance`] (relative to the larger value and at least 1 % of the nominal
//!    tooth force M_brake/g_g). Comparing a span of windows, not only neighbours, keeps a slow
//!    beat of the nearly undamped low external modes (which changes little from one window to
//!    the next near its extremes) from passing as steady; near an external mode's critical
//!    speed the span is stretched to half the beat (`settle_span`). The drift the span's two
//!    halves extrapolate beyond its last window must be within the tolerance too
//!    (`extrapolated_drift`), so that a transient that drifts slowly enough to pass the pairwise
//!    check is not taken for steady. A run that reaches
//!    [`RunSettings::max_cycles`] first is returned with `converged = false`, never as a steady
//!    state.
//! 4. `record`: record [`RunSettings::output_cycles`] further mesh cycles as the [`TimeHistory`]; its
//!    peak-to-peak values are the result.
//!
//! Loss of contact (no tooth force at all) is physics: it is counted, not an error. Contact of
//! the back flanks (the backlash closed), which eqs 1–17 do not cover, is modelled by the
//! dynamics as the working-flank contact of the mirrored pair ([`crate::dynamics`]), checked at
//! every step and reported ([`SteadyState::back_flank_contact`]). A non-finite state stops the
//! run with [`crate::Error::NonFinite`].
//!
//! The stepping routine checks [`RunControl::cancel`] every [`CANCEL_CHECK_STEPS`] steps and then
//! reports [`RunProgress`]; a set flag stops the run with [`crate::Error::Cancelled`].

use super::extremes::Extremes;
use super::static_mesh::{static_equilibrium, StaticSettings, StaticSolution};
use super::torsional_chain::{forced_response, static_excitation, ChainExcitation};
use crate::compliance::MeshForceModel;
use crate::contact::{back_flank_clearance, back_flank_clearance_bound, MeshKinematics};
use crate::dynamics::stability::check_integrable;
use crate::dynamics::state::idx;
use crate::dynamics::{
    external_mode_frequencies, BearingForces, ContactForce, DynamicsOptions, Forces, GearTrain,
    InputDrive, State, SwitchedRk4,
};
use crate::error::{Error, Result};
use crate::geometry::GearPair;
use crate::params::Params;
use std::collections::VecDeque;
use std::f64::consts::TAU;
use std::sync::atomic::{AtomicBool, Ordering};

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
    /// 15 µs (≈ 1/12 of the period of the highest mode, ω_n,3 z_p ≈ 3.4e4 rad/s, for the paper
    /// set; below 3125 rpm, where 64 steps per mesh cycle would be longer): with the steps
    /// stopping at the force switches ([`SwitchedRk4`]), the changes of surfaces included, and
    /// the extremes taken through parabolic vertices, the paper sweep's peak-to-peak forces lie
    /// within a median 3.6e-4 and at most 0.41 % of a strict sweep at 2.5 µs, where the 10 µs
    /// step without the surfaces located gave 3.9e-4 and 0.49 %.
    pub max_time_step: f64,
    /// Mesh cycles allowed before the run gives up (not counting the output cycles). Default 600.
    pub max_cycles: usize,
    /// Relative change of the peak-to-peak values between windows that counts as steady.
    /// Default 0.005.
    pub tolerance: f64,
    /// Mesh cycles recorded into the history after convergence. Default 2. Rounded up to
    /// whole periods of the pair's per-tooth errors ([`error_period_cycles`]).
    pub output_cycles: usize,
    /// Mesh cycles per comparison window. Default 1. Rounded up to whole periods of the
    /// pair's per-tooth errors ([`error_period_cycles`]).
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
    /// ([`start_state`]). Default true.
    pub start_on_forced_orbit: bool,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            rpm: 2000.0,
            stiff_bearings: false,
            steps_per_mesh_cycle: 64,
            max_time_step: 1.5e-5,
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
    pub bearing_forces: BearingForces,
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
    /// Mesh cycles of the output window: [`RunSettings::output_cycles`] rounded up to whole
    /// periods of the pair's per-tooth errors ([`RunSettings::in_whole_error_periods`]).
    #[serde(default)]
    pub output_cycles: usize,
    pub history: TimeHistory,
    /// Largest relative change among the last windows compared (`settle_windows + 1`, or more
    /// near an external mode's critical speed), or the drift they extrapolate, if larger.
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
    /// The state at the end of the run (after the output window): where a run at a
    /// neighbouring speed may start ([`StartFrom::Continue`]).
    #[serde(default)]
    pub end_state: State,
    /// The static start of this speed ([`start_state`]), which a continued run started from
    /// too, with the previous run's departure added ([`continued_state`]).
    #[serde(default)]
    pub static_start: State,
}

/// Where a run starts.
#[derive(Debug, Clone, Copy)]
pub enum StartFrom<'a> {
    /// The static equilibrium at the start angle with the low external modes on their forced
    /// orbit ([`start_state`]).
    Static,
    /// The end of a run at another speed of the same gear set ([`continued_state`]): a sweep's
    /// next speed starts on (nearly) its steady state instead of on a fresh transient.
    Continue(&'a SteadyState),
}

/// The start of a run at the pinion speed `speed` [rad/s] from the end of `previous` (a run of
/// the same parameters and settings at another speed), given this run's own static start
/// `fresh` ([`start_state`] at `speed`): the fresh start plus the previous run's mesh and
/// bearing vibration, without its low external modes.
///
/// - A run covers whole mesh cycles of the constant-speed input, so it ends at the mesh phase
///   it started at. Its *departure* y_end − y_fresh(Ω′) is then its steady vibration at the
///   start's phase, plus a rigid rotation of whole pitches (R on Γ_1 and Γ_p, R g_p/g_g on Γ_g
///   and Γ_2), which leaves the mesh as it was.
/// - The departure is split into the transmission error e = g_p Γ_p − g_g Γ_g (its part of
///   the pinion and gear angles chosen without angular momentum, J_p a + J_g b g_p/g_g = 0,
///   g_p a − g_g b = 1, so that it does not set the pair turning), the bearing deflections,
///   and the rest: the pair turning together and Γ_2, the coordinates of the two low external
///   modes. Only e and the bearings are carried over, their rates scaled by Ω/Ω′ (a steady state
///   is, to first order in the change of speed, a function of the pinion angle Ω t alone).
/// - The low external modes keep the fresh start's forced orbit at the new speed
///   ([`add_forced_orbit`]). They are lightly damped (ζ ≈ 5e-3 and 4e-4), and near their
///   critical speeds their response changes fast with speed: carried over, the old one beats
///   against the new forcing so slowly (at 970 rpm, 30 rad/s against a decay of 0.1 s per
///   e-fold) that a few settle windows cannot tell the beat from a steady state.
///
/// Whatever difference remains is an ordinary transient, which the settle stage waits out as it
/// waits out the static start's.
pub fn continued_state(
    previous: &SteadyState,
    fresh: &State,
    speed: f64,
    params: &Params,
) -> State {
    let pair = GearPair::new(params);
    let (g_p, g_g) = (pair.pinion.base_radius, pair.gear.base_radius);
    let (j_p, j_g) = (params.pinion.inertia, params.gear.inertia);
    let r = g_p / g_g;
    // Γ_p = m + a e, Γ_g = r m + b e, with g_p a − g_g b = 1 and J_p a + J_g r b = 0.
    let a = j_g * r / (j_p * g_g + g_p * j_g * r);
    let b = -j_p * a / (j_g * r);
    let scale = speed / previous.requested_pinion_speed;
    let (end, old) = (&previous.end_state, &previous.static_start);
    let departure = |i: usize| (end.q(i) - old.q(i), end.v(i) - old.v(i));
    let rotation = departure(idx::GAMMA_1).0;
    let (dp, dvp) = departure(idx::GAMMA_P);
    let (dg, dvg) = departure(idx::GAMMA_G);
    let (e, de) = (g_p * dp - g_g * dg, g_p * dvp - g_g * dvg);
    let mut y = *fresh;
    let mut add = |i: usize, dq: f64, dv: f64| {
        y.set_q(i, y.q(i) + dq);
        y.set_v(i, y.v(i) + dv);
    };
    add(idx::GAMMA_1, rotation, 0.0);
    add(idx::GAMMA_P, rotation + a * e, a * de * scale);
    add(idx::GAMMA_G, r * rotation + b * e, b * de * scale);
    add(idx::GAMMA_2, r * rotation, 0.0);
    for i in [idx::PINION_X, idx::PINION_Y, idx::GEAR_X, idx::GEAR_Y] {
        let (dq, dv) = departure(i);
        add(i, dq, dv * scale);
    }
    y
}

impl PeakToPeak {
    /// From the peak-to-peak of the four bearing components and the largest tooth force
    /// ([`Extremes::peak_to_peak_and_max`]).
    fn of(extremes: &Extremes) -> Self {
        let (pp, max_tooth_force) = extremes.peak_to_peak_and_max();
        Self {
            pinion_normal: pp[0],
            pinion_frictional: pp[1],
            gear_normal: pp[2],
            gear_frictional: pp[3],
            max_tooth_force,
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

/// How often a run checks its cancel flag and reports progress: every this many RK4 steps
/// (counted from the start of the run, step 0 included). 64 steps are under two thirds of a
/// mesh cycle at 2000 rpm with the default 15 µs step, so a cancelled run stops within that
/// much work.
pub const CANCEL_CHECK_STEPS: u64 = 64;

/// The stage a run is in ([`steady_state_with`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunStage {
    /// Windows of mesh cycles until the peak-to-peak values settle (or `max_cycles`).
    Settle,
    /// The output cycles recorded into the history.
    Record,
}

/// Progress report of a run, sent every [`CANCEL_CHECK_STEPS`] steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunProgress {
    pub stage: RunStage,
    /// RK4 steps done since the start of the run.
    pub steps: u64,
    /// Upper bound of the run's steps: (max_cycles + output_cycles) mesh cycles.
    pub max_steps: u64,
    /// Whole mesh cycles done since the start of the run.
    pub cycles: u64,
}

/// Cancel flag and progress callback of a run, as [`super::sweep::sweep`] takes them.
///
/// When `cancel` becomes true the run stops at its next check (at most [`CANCEL_CHECK_STEPS`]
/// steps later) with [`Error::Cancelled`]. `progress` is called after each check that found
/// the flag clear.
#[derive(Clone, Copy)]
pub struct RunControl<'a> {
    pub cancel: &'a AtomicBool,
    pub progress: &'a (dyn Fn(RunProgress) + Sync),
}

/// The flag of [`RunControl::none`]: never set.
static NEVER_CANCELLED: AtomicBool = AtomicBool::new(false);

fn no_progress(_: RunProgress) {}

impl RunControl<'static> {
    /// No cancel, no progress reports (what [`steady_state`] uses).
    pub fn none() -> Self {
        Self {
            cancel: &NEVER_CANCELLED,
            progress: &no_progress,
        }
    }
}

impl RunSettings {
    /// The dynamics options of a run at pinion speed `speed_rad_s` [rad/s] (driven at constant
    /// speed, eq 18 with Γ̇_p fixed): the one place that turns run settings into them.
    pub fn dynamics_options(&self, speed_rad_s: f64) -> DynamicsOptions {
        DynamicsOptions {
            stiff_bearings: self.stiff_bearings,
            input: InputDrive::ConstantSpeed { speed_rad_s },
            friction_velocity_scale: self.friction_velocity_scale,
        }
    }

    /// Checks every setting before any work; the error names the setting and its allowed range.
    pub fn validate(&self) -> Result<()> {
        if !(self.rpm.is_finite() && self.rpm > 0.0) {
            return Err(Error::out_of_range("rpm", self.rpm, "finite and > 0"));
        }
        if !(self.max_time_step.is_finite() && self.max_time_step > 0.0) {
            return Err(Error::out_of_range(
                "max_time_step",
                self.max_time_step,
                "finite and > 0",
            ));
        }
        for (field, value) in [
            ("steps_per_mesh_cycle", self.steps_per_mesh_cycle),
            ("window_cycles", self.window_cycles),
            ("output_every", self.output_every),
        ] {
            if value == 0 {
                return Err(Error::out_of_range(field, value, "≥ 1"));
            }
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(Error::out_of_range("tolerance", self.tolerance, "> 0"));
        }
        Ok(())
    }
}

/// The longest period of per-tooth errors a run resolves [mesh cycles]: the longest output
/// window a run may be asked for (`--cycles`).
pub const MAX_ERROR_PERIOD_CYCLES: usize = crate::config::limits::OUTPUT_CYCLES.max as usize;

/// Mesh cycles after which the pair's per-tooth errors repeat: 1 without any (every mesh cycle
/// then alike, profile modifications being the same on every tooth); the teeth z of the one
/// gear that carries pitch deviations, flank offsets or an eccentricity (its revolution);
/// lcm(z_p, z_g) where both do (the hunting period, after which the same teeth mesh again).
pub fn error_period_cycles(params: &Params) -> usize {
    let (zp, zg) = (params.pinion.teeth as usize, params.gear.teeth as usize);
    match (
        params.pinion.modification.has_tooth_errors(),
        params.gear.modification.has_tooth_errors(),
    ) {
        (false, false) => 1,
        (true, false) => zp,
        (false, true) => zg,
        (true, true) => zp / gcd(zp, zg) * zg,
    }
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// [`error_period_cycles`] where a run resolves it, else an error naming the keys that make
/// it (refused where it exceeds [`MAX_ERROR_PERIOD_CYCLES`]); commands that run the dynamics
/// check it before any work.
pub fn resolvable_error_period(params: &Params) -> Result<usize> {
    let period = error_period_cycles(params);
    if period > MAX_ERROR_PERIOD_CYCLES {
        return Err(Error::out_of_range(
            "pitch_deviations_um, flank_offsets_um, eccentricity_um of both gears",
            format!("a period of {period} mesh cycles"),
            format!(
                "a period of at most {MAX_ERROR_PERIOD_CYCLES} mesh cycles (with per-tooth \
                 errors on both gears they repeat every lcm(z_p, z_g) mesh cycles: give them \
                 to one gear)"
            ),
        ));
    }
    Ok(period)
}

impl RunSettings {
    /// The fewest mesh cycles in which a run of these settings can settle: `settle_windows + 1`
    /// windows, each rounded up to whole periods of the pair's per-tooth errors (more near an
    /// external mode's critical speed). A `max_cycles` below it can only end unconverged.
    pub fn least_settle_cycles(&self, params: &Params) -> Result<usize> {
        let whole = self.in_whole_error_periods(params)?;
        Ok(whole.window_cycles.saturating_mul(self.windows_compared()))
    }

    /// The windows that must agree before a run settles, away from an external mode's critical
    /// speed: `settle_windows + 1` (at least 2).
    pub fn windows_compared(&self) -> usize {
        self.settle_windows.max(1) + 1
    }

    /// These settings with the comparison window and the output window rounded up to whole
    /// periods P of the pair's per-tooth errors ([`error_period_cycles`]): a window over part
    /// of P holds only some of the teeth, so its peak-to-peak values would depend on which (the
    /// paper pair with one pitch error and an eccentricity: 9 % more bearing-force p-p over
    /// 20 mesh cycles than over the old default 2). Refused where P exceeds
    /// [`MAX_ERROR_PERIOD_CYCLES`].
    pub fn in_whole_error_periods(&self, params: &Params) -> Result<RunSettings> {
        let period = resolvable_error_period(params)?;
        let whole = |cycles: usize| cycles.div_ceil(period) * period;
        Ok(RunSettings {
            window_cycles: whole(self.window_cycles),
            output_cycles: whole(self.output_cycles),
            ..*self
        })
    }
}

/// The most memory a run's output history may take [bytes]: 1 GiB. A run whose estimate
/// ([`HistorySize`]) exceeds it is refused before any work, instead of growing its history
/// until the allocator aborts the process (at 1 rpm one mesh cycle is 200 000 steps of 15 µs).
pub const MAX_HISTORY_BYTES: usize = 1 << 30;

/// Contacts counted per history sample in [`HistorySize`]: the loaded pairs of a spur mesh of
/// contact ratio below 3, plus one entering or leaving. A sample holds the contacts that carry
/// load, so this bounds the usual case from above.
const CONTACTS_PER_SAMPLE: usize = 4;

/// What a run's output window keeps ([`record`]): its samples and an upper estimate of their
/// memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistorySize {
    /// Output mesh cycles, rounded up to whole periods of the teeth's errors.
    pub output_cycles: usize,
    /// RK4 steps per mesh cycle at this speed.
    pub steps_per_mesh_cycle: usize,
    /// Samples kept (every `output_every`-th step).
    pub samples: usize,
    /// Estimated bytes of the samples and their contacts.
    pub bytes: usize,
}

impl HistorySize {
    /// The history of a run of `settings` on `params`, from the run's own time grid.
    pub fn of(params: &Params, settings: &RunSettings) -> Result<Self> {
        settings.validate()?;
        let whole = settings.in_whole_error_periods(params)?;
        let steps = TimeGrid::new(params, &whole)?.steps;
        Ok(Self::on_grid(&whole, steps))
    }

    /// The history of `whole` (settings already in whole error periods) on a grid of `steps`
    /// steps per mesh cycle.
    fn on_grid(whole: &RunSettings, steps: usize) -> Self {
        let samples = whole
            .output_cycles
            .saturating_mul(steps)
            .div_ceil(whole.output_every);
        let per_sample = std::mem::size_of::<HistorySample>()
            + CONTACTS_PER_SAMPLE * std::mem::size_of::<ContactForce>();
        Self {
            output_cycles: whole.output_cycles,
            steps_per_mesh_cycle: steps,
            samples,
            bytes: samples.saturating_mul(per_sample),
        }
    }

    /// The most output cycles whose history fits [`MAX_HISTORY_BYTES`] at this speed (0 where
    /// not even one does).
    pub fn max_output_cycles(&self) -> usize {
        let per_cycle = (self.bytes / self.output_cycles.max(1)).max(1);
        MAX_HISTORY_BYTES / per_cycle
    }

    /// An error naming the output window, the speed and what to change where the history
    /// would exceed [`MAX_HISTORY_BYTES`].
    pub fn check(&self, rpm: f64) -> Result<()> {
        if self.bytes <= MAX_HISTORY_BYTES {
            return Ok(());
        }
        let gib = |bytes: usize| bytes as f64 / f64::from(1u32 << 30);
        let fits = match self.max_output_cycles() {
            0 => format!("not even one mesh cycle at {rpm} rpm (run faster)"),
            n => format!("at most {n} mesh cycles at {rpm} rpm"),
        };
        Err(Error::out_of_range(
            "output_cycles",
            self.output_cycles,
            format!(
                "{fits}: the output window keeps {} samples ({} steps a mesh cycle), about \
                 {:.1} GiB, over the history's limit of {:.0} GiB; record fewer cycles, keep \
                 every n-th step, or run faster",
                self.samples,
                self.steps_per_mesh_cycle,
                gib(self.bytes),
                gib(MAX_HISTORY_BYTES),
            ),
        ))
    }
}

/// Runs the gear train at `settings.rpm` to steady state (see the module docs); not
/// cancellable. [`steady_state_with`] takes a cancel flag and a progress callback.
pub fn steady_state(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &RunSettings,
) -> Result<SteadyState> {
    steady_state_with(model, params, settings, &RunControl::none())
}

/// Runs the gear train at `settings.rpm` to steady state in the stages of the module docs:
/// [`RunSettings::validate`], [`start_state`], `settle`, `record`, all stepping through
/// one routine that checks `control.cancel` every [`CANCEL_CHECK_STEPS`] steps.
pub fn steady_state_with(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &RunSettings,
    control: &RunControl<'_>,
) -> Result<SteadyState> {
    steady_state_from(model, params, settings, control, StartFrom::Static)
}

/// [`steady_state_with`] started from `start` ([`StartFrom`]); the stages after the start are
/// the same, so a continued run is converged by the same criterion as a fresh one.
pub fn steady_state_from(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &RunSettings,
    control: &RunControl<'_>,
    start: StartFrom<'_>,
) -> Result<SteadyState> {
    settings.validate()?;
    // Refused before the static start's work, as by [`steady_state_started`].
    resolvable_error_period(params)?;
    HistorySize::of(params, settings)?.check(settings.rpm)?;
    let statics = StaticStart::new(model, params, settings, control.cancel)?;
    steady_state_started(model, params, settings, control, start, &statics)
}

/// [`steady_state_from`] with the speed-independent part of its start already solved
/// (`statics`, [`StaticStart::new`] of the same model, parameters and settings).
pub fn steady_state_started(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &RunSettings,
    control: &RunControl<'_>,
    start: StartFrom<'_>,
    statics: &StaticStart,
) -> Result<SteadyState> {
    settings.validate()?;
    let settings = &settings.in_whole_error_periods(params)?;
    let pair = GearPair::new(params);
    let grid = TimeGrid::new(params, settings)?;
    HistorySize::on_grid(settings, grid.steps).check(settings.rpm)?;
    let static_start = statics.state(params, grid.speed)?;
    let y = match start {
        StartFrom::Static => static_start,
        StartFrom::Continue(previous) => {
            continued_state(previous, &static_start, grid.speed, params)
        }
    };
    let mut stepper = Stepper::new(model, params, settings, &grid, y, control)?;
    // The convergence floor: 1 % of the nominal tooth force M_brake/g_g.
    let floor = 0.01 * params.drive.brake_torque.abs() / pair.gear.base_radius;
    let span = settle_span(params, settings, grid.speed)?;
    let settled = settle(&mut stepper, settings, grid.steps, floor, grid.speed, span)?;
    let recorded = record(&mut stepper, settings, grid.steps, &pair, &settled)?;
    let (peak_to_peak, mean_pinion_speed) = recorded
        .peak_to_peak
        .unwrap_or((settled.last_pp, settled.window_speed));
    Ok(SteadyState {
        converged: settled.converged,
        cycles: settled.cycles,
        peak_to_peak,
        output_cycles: settings.output_cycles,
        history: recorded.history,
        last_change: settled.last_change,
        mean_pinion_speed,
        requested_pinion_speed: grid.speed,
        time_step: grid.dt,
        steps_per_mesh_cycle: grid.steps,
        contact_loss_fraction: recorded.contact_loss_fraction,
        min_back_flank_clearance: stepper.back.min_clearance,
        back_flank_contact: stepper.back.first,
        end_state: stepper.y,
        static_start,
    })
}

/// The run's fixed time grid.
#[derive(Debug, Clone, Copy)]
struct TimeGrid {
    /// Pinion speed Ω = n_p·2π/60 [rad/s].
    speed: f64,
    /// RK4 steps per mesh cycle: at least `steps_per_mesh_cycle`, and enough that Δt ≤
    /// `max_time_step`.
    steps: usize,
    /// Time step Δt = (2π/(Ω z_p))/steps [s].
    dt: f64,
}

impl TimeGrid {
    /// The grid of a run: Δt at most `max_time_step` and at most the integrator's stable step
    /// for these parameters ([`check_integrable`]). Parameters whose stable step is shorter than
    /// the shortest step allowed are refused, naming the stiffness or damping that limits it.
    fn new(params: &Params, settings: &RunSettings) -> Result<Self> {
        let zp = f64::from(params.pinion.teeth);
        let speed = settings.rpm * TAU / 60.0;
        let mesh_period = TAU / (speed * zp);
        let stable = check_integrable(params, settings.stiff_bearings)?;
        let dt_max = settings.max_time_step.min(stable.dt);
        let steps = settings
            .steps_per_mesh_cycle
            .max((mesh_period / dt_max).ceil() as usize);
        Ok(Self {
            speed,
            steps,
            dt: mesh_period / steps as f64,
        })
    }
}

/// Stage 1, the start state: the static equilibrium at the start angle turning at the pinion
/// speed `speed` [rad/s] ([`super::static_mesh::StaticSolution::to_state`]), the input shaft twisted by the
/// cycle-mean static drive torque, and the low external modes on their forced orbit
/// ([`RunSettings::start_on_forced_orbit`]).
pub fn start_state(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &RunSettings,
    speed: f64,
) -> Result<State> {
    StaticStart::new(model, params, settings, &NEVER_CANCELLED)?.state(params, speed)
}

/// The part of a run's start state ([`start_state`]) that does not depend on the speed: the
/// static equilibrium at the start angle and the static excitation over a mesh cycle from
/// there (`mean_torque_positions` static solutions, none without an input shaft). A sweep
/// computes it once for all its speeds.
#[derive(Debug, Clone)]
pub struct StaticStart {
    initial: StaticSolution,
    excitation: Option<ChainExcitation>,
    /// [`RunSettings::start_on_forced_orbit`] of the settings it was solved for.
    forced_orbit: bool,
}

impl StaticStart {
    /// The static solutions of `settings` (its start angle, its bearings and its
    /// `mean_torque_positions`; its speed plays no part). A set `cancel` stops them with
    /// [`Error::Cancelled`] ([`static_excitation`]).
    pub fn new(
        model: &dyn MeshForceModel,
        params: &Params,
        settings: &RunSettings,
        cancel: &AtomicBool,
    ) -> Result<Self> {
        let zp = f64::from(params.pinion.teeth);
        let start = settings
            .start_pinion_angle
            .unwrap_or(-std::f64::consts::PI / zp);
        let static_settings = StaticSettings {
            stiff_bearings: settings.stiff_bearings,
            ..StaticSettings::default()
        };
        // The start state is the static equilibrium there: its failure says where.
        let initial = static_equilibrium(model, params, start, &static_settings, None)
            .map_err(|e| e.at_position(start))?;
        let n = settings.mean_torque_positions;
        let excitation = (params.drive.input_stiffness > 0.0 && n > 0)
            .then(|| {
                let positions = (n, error_period_cycles(params));
                static_excitation(
                    model,
                    params,
                    &static_settings,
                    0.0,
                    &initial,
                    positions,
                    cancel,
                )
            })
            .transpose()?;
        Ok(Self {
            initial,
            excitation,
            forced_orbit: settings.start_on_forced_orbit,
        })
    }

    /// The start state at the pinion speed `speed` [rad/s] ([`start_state`]); `params` as
    /// given to [`Self::new`].
    pub fn state(&self, params: &Params, speed: f64) -> Result<State> {
        let mut y = self.initial.to_state(params, speed);
        // The input shaft is twisted by the cycle-mean static drive torque rather than the one
        // at the start position: a mismatch ΔM would set the nearly undamped low external mode
        // (≈ 78 rad/s, ζ ≈ 4e-4) ringing with amplitude ΔM, which never settles.
        if let Some(excitation) = &self.excitation {
            let mean_torque = excitation.mean_pinion_torque();
            y.set_q(
                idx::GAMMA_1,
                self.initial.pinion_angle + mean_torque / params.drive.input_stiffness,
            );
            if self.forced_orbit && excitation.pinion_torque.len() >= 3 {
                let at_speed = ChainExcitation {
                    mesh_frequency: speed * f64::from(params.pinion.teeth),
                    ..excitation.clone()
                };
                add_forced_orbit(&mut y, params, &at_speed)?;
            }
        }
        Ok(y)
    }
}

/// Starts both low external modes (the gears turning together against the shafts, ≈ 2001
/// rad/s, and J_2 against them, ≈ 78 rad/s) on their periodic response to the static mesh's
/// torque and transmission-error fluctuation ([`super::torsional_chain`]) instead of at rest:
/// their free oscillations, damped only by d_1, d_2, would otherwise outlast the run (≈ 32 s
/// per e-fold for the 78 rad/s mode, i.e. 100 mesh cycles at 10 rpm).
fn add_forced_orbit(y: &mut State, params: &Params, excitation: &ChainExcitation) -> Result<()> {
    let ratio = f64::from(params.pinion.teeth) / f64::from(params.gear.teeth);
    let chain = forced_response(params, excitation)?;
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
    Ok(())
}

/// The one stepping routine of a run: RK4 steps on the grid t_k = k Δt, each stopping at the
/// switches of the contact forces inside it ([`SwitchedRk4`]), the back-flank watch before every
/// step, and the cancel check and progress report every [`CANCEL_CHECK_STEPS`] steps.
struct Stepper<'a> {
    integrator: SwitchedRk4<'a>,
    y: State,
    /// Time of `y` [s] (= `step_index`·Δt).
    t: f64,
    /// Steps done since the start of the run.
    step_index: u64,
    dt: f64,
    steps_per_cycle: u64,
    max_steps: u64,
    /// Working pressure angle α_0 of the force directions (eqs 39–40) [rad].
    alpha0: f64,
    back: BackFlankWatch,
    control: &'a RunControl<'a>,
}

impl<'a> Stepper<'a> {
    /// The stepper of a run on `grid` from the state `y` at t = 0.
    fn new(
        model: &'a dyn MeshForceModel,
        params: &Params,
        settings: &RunSettings,
        grid: &TimeGrid,
        y: State,
        control: &'a RunControl<'a>,
    ) -> Result<Self> {
        let train = GearTrain::new(model, params, settings.dynamics_options(grid.speed))?;
        let cycles_bound = (settings.max_cycles.max(settings.window_cycles))
            .saturating_add(settings.output_cycles);
        Ok(Self {
            integrator: SwitchedRk4::new(train),
            y,
            t: 0.0,
            step_index: 0,
            dt: grid.dt,
            steps_per_cycle: grid.steps as u64,
            max_steps: (cycles_bound as u64).saturating_mul(grid.steps as u64),
            alpha0: GearPair::new(params).working_pressure_angle,
            back: BackFlankWatch::default(),
            control,
        })
    }
}

/// Integrates `cycles` mesh cycles from `y` with a run's own stepping (its time grid, the
/// back-flank watch), without settling or recording: what one cycle of a run costs (the
/// benchmark's measure), and the state after.
pub fn integrate_cycles(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &RunSettings,
    y: State,
    cycles: usize,
) -> Result<State> {
    settings.validate()?;
    let grid = TimeGrid::new(params, settings)?;
    let control = RunControl::none();
    let mut stepper = Stepper::new(model, params, settings, &grid, y, &control)?;
    for _ in 0..cycles.saturating_mul(grid.steps) {
        stepper.step(RunStage::Settle, |_, _, _| {})?;
    }
    Ok(stepper.y)
}

impl Stepper<'_> {
    /// One RK4 step from (t, y). `observe` sees the forces at the start of the step, their
    /// bearing components (pinion n, f, gear n, f) [N] and the largest elastic tooth force [N].
    fn step(
        &mut self,
        stage: RunStage,
        mut observe: impl FnMut(&Forces, BearingForces, f64),
    ) -> Result<()> {
        if self.step_index.is_multiple_of(CANCEL_CHECK_STEPS) {
            self.check_in(stage)?;
        }
        self.back
            .check(self.integrator.train().kinematics(), self.t, &self.y);
        let alpha0 = self.alpha0;
        self.integrator.step(self.t, self.dt, &mut self.y, |f| {
            let max_force = f
                .contacts
                .iter()
                .map(|c| c.elastic_force)
                .fold(0.0, f64::max);
            observe(f, BearingForces::of(f, alpha0), max_force);
        })?;
        self.step_index += 1;
        self.t = self.step_index as f64 * self.dt;
        Ok(())
    }

    /// The cancel check: [`Error::Cancelled`] if the flag is set, else a progress report.
    fn check_in(&self, stage: RunStage) -> Result<()> {
        if self.control.cancel.load(Ordering::Acquire) {
            return Err(Error::Cancelled {
                steps: self.step_index,
            });
        }
        (self.control.progress)(RunProgress {
            stage,
            steps: self.step_index,
            max_steps: self.max_steps,
            cycles: self.step_index / self.steps_per_cycle.max(1),
        });
        Ok(())
    }
}

/// The most windows [`settle_span`] stretches the compared span to (near a critical speed of an
/// external mode): 32 mesh cycles at the mode's critical speed of 956 rpm are 0.1 s, one e-fold
/// of its decay (ζ ≈ 5e-3 at 2001 rad/s, [`crate::dynamics`]).
pub const MAX_SETTLE_SPAN: usize = 32;

/// How many windows `settle` compares at pinion speed `speed` [rad/s]: `settle_windows + 1`, or
/// more where a low external mode ω_e ([`external_mode_frequencies`]) lies near a harmonic
/// k ω_f of the excitation (k ≥ 1; ω_f = ω_m / P, ω_m = z_p Ω the mesh frequency and P the
/// [`error_period_cycles`], 1 for teeth that are alike). A transient of that mode then shows in
/// the window values as a beat of period 2π/|ω_e − k ω_f| that changes little from window to
/// window near its extremes (at 940 rpm 60 mesh cycles, and a 5-window span accepted a beat
/// 3.6 % off the steady value; with a pitch error the once-per-revolution ω_f = Ω meets the
/// 78 rad/s mode near 750 rpm). Over half its period any oscillation sweeps its whole
/// peak-to-peak, so a span of half the beat catches every residual beat larger than half the
/// tolerance; it is capped at [`MAX_SETTLE_SPAN`].
fn settle_span(params: &Params, settings: &RunSettings, speed: f64) -> Result<usize> {
    let base = settings.windows_compared();
    let mesh = speed * f64::from(params.pinion.teeth);
    let fundamental = mesh / error_period_cycles(params) as f64;
    let window = settings.window_cycles as f64 * TAU / mesh;
    let modes = external_mode_frequencies(params, &settings.dynamics_options(speed).input)?;
    let beat_windows = modes
        .iter()
        .map(|&w| {
            let k = (w / fundamental).round().max(1.0);
            let half_beat = std::f64::consts::PI / (w - k * fundamental).abs();
            (half_beat / window).ceil()
        })
        .fold(0.0, f64::max);
    Ok((beat_windows.min(MAX_SETTLE_SPAN as f64) as usize).max(base))
}

/// What `settle` found.
struct Settled {
    converged: bool,
    /// Mesh cycles run.
    cycles: usize,
    /// Largest pairwise relative change among the windows compared, or their extrapolated
    /// drift if larger.
    last_change: f64,
    /// Peak-to-peak values of the last window and its mean pinion speed [rad/s].
    last_pp: PeakToPeak,
    window_speed: f64,
    /// The extremes of the last window, whose last samples the output window continues from.
    extremes: Extremes,
}

/// Stage 2, settle: windows of `window_cycles` mesh cycles (`steps` steps each) until the last
/// `settle_windows + 1` windows agree pairwise within the tolerance (relative to the larger
/// value and at least `floor` [N]) or `max_cycles` are run. `speed` [rad/s] is the window
/// speed reported when no window runs.
fn settle(
    stepper: &mut Stepper<'_>,
    settings: &RunSettings,
    steps: usize,
    floor: f64,
    speed: f64,
    span: usize,
) -> Result<Settled> {
    let mut recent: VecDeque<PeakToPeak> = VecDeque::with_capacity(span + 1);
    let mut ext = Extremes::new();
    let mut out = Settled {
        converged: false,
        cycles: 0,
        last_change: f64::INFINITY,
        last_pp: PeakToPeak::default(),
        window_speed: speed,
        extremes: Extremes::new(),
    };
    while out.cycles + settings.window_cycles <= settings.max_cycles.max(settings.window_cycles) {
        ext = ext.next_window();
        let (gamma_p0, t0) = (stepper.y.q(idx::GAMMA_P), stepper.t);
        for _ in 0..settings.window_cycles * steps {
            stepper.step(RunStage::Settle, |_, bearing_forces, max_force| {
                ext.add(bearing_forces.components(), max_force)
            })?;
        }
        out.cycles += settings.window_cycles;
        out.window_speed = (stepper.y.q(idx::GAMMA_P) - gamma_p0) / (stepper.t - t0);
        let pp = PeakToPeak::of(&ext);
        recent.push_back(pp);
        if recent.len() > span {
            recent.pop_front();
        }
        out.last_pp = pp;
        if recent.len() == span {
            out.last_change =
                largest_pairwise_change(&recent, floor).max(extrapolated_drift(&recent, floor));
            if out.last_change < settings.tolerance {
                out.converged = true;
                break;
            }
        }
        if out.cycles >= settings.max_cycles {
            break;
        }
    }
    out.extremes = ext;
    Ok(out)
}

/// The most half-spans of drift [`extrapolated_drift`] extrapolates beyond the last window.
pub const DRIFT_EXTRAPOLATION_HALF_SPANS: f64 = 4.0;

/// The drift still to come after the last of `windows`, relative to each quantity's largest
/// value and at least `floor`, extrapolated from the windows' two halves: with m = ⌊n/2⌋, the
/// change a over the first m windows and b over the last m. Where a and b have opposite signs
/// (an oscillation, or noise) nothing is extrapolated. Where |b| < |a| the values decay as
/// r^i, b/a = r^(n−1−m), and the rest of the decay is |b| r^m/(1 − r^m); where |b| ≥ |a| they
/// do not decay at all. Either extrapolation is capped at
/// [`DRIFT_EXTRAPOLATION_HALF_SPANS`] times |b|. Spans under 4 windows give 0.
///
/// A slow transient can pass the pairwise check while it drifts: at 4640 rpm a continued start
/// drifted 0.1 % per window for 20 windows (1.5 % in all), and its first six windows, nearly
/// flat before the drift set in, agreed within 0.47 %.
fn extrapolated_drift(windows: &VecDeque<PeakToPeak>, floor: f64) -> f64 {
    let n = windows.len();
    let m = n / 2;
    if m < 2 {
        return 0.0;
    }
    let offset = (n - 1 - m) as f64;
    let first = windows[0].values();
    let (middle, last_start, last) = (
        windows[m].values(),
        windows[n - 1 - m].values(),
        windows[n - 1].values(),
    );
    let mut worst = 0.0f64;
    for q in 0..first.len() {
        let (a, b) = (middle[q] - first[q], last[q] - last_start[q]);
        if a * b <= 0.0 {
            continue;
        }
        let half_spans = if b.abs() < a.abs() {
            let decay = (b / a).powf(m as f64 / offset);
            (decay / (1.0 - decay)).min(DRIFT_EXTRAPOLATION_HALF_SPANS)
        } else {
            DRIFT_EXTRAPOLATION_HALF_SPANS
        };
        let scale = windows
            .iter()
            .fold(floor, |s, w| s.max(w.values()[q].abs()));
        worst = worst.max(half_spans * b.abs() / scale);
    }
    worst
}

/// The largest relative change between any two of `windows` ([`PeakToPeak::relative_change`]).
fn largest_pairwise_change(windows: &VecDeque<PeakToPeak>, floor: f64) -> f64 {
    windows
        .iter()
        .enumerate()
        .flat_map(|(i, a)| {
            windows
                .iter()
                .skip(i + 1)
                .map(move |b| a.relative_change(b, floor))
        })
        .fold(0.0, f64::max)
}

/// What `record` produced.
struct Recorded {
    history: TimeHistory,
    /// Peak-to-peak values and mean pinion speed [rad/s] of the output window (None when it is
    /// empty).
    peak_to_peak: Option<(PeakToPeak, f64)>,
    contact_loss_fraction: f64,
}

/// Stage 3, record: `output_cycles` further mesh cycles, every `output_every`-th step kept as
/// a [`HistorySample`] of the state and forces at its start.
fn record(
    stepper: &mut Stepper<'_>,
    settings: &RunSettings,
    steps: usize,
    pair: &GearPair,
    settled: &Settled,
) -> Result<Recorded> {
    let output_steps = settings.output_cycles * steps;
    // Sized once: growing by doubling would ask for up to twice the history's memory.
    let mut history = TimeHistory {
        samples: Vec::with_capacity(output_steps.div_ceil(settings.output_every)),
    };
    let mut ext = settled.extremes.next_window();
    let (gamma_p_start, t_start) = (stepper.y.q(idx::GAMMA_P), stepper.t);
    let (g_p, g_g) = (pair.pinion.base_radius, pair.gear.base_radius);
    let mut unloaded = 0usize;
    for i in 0..output_steps {
        let keep = i % settings.output_every == 0;
        let (state_before, time_before) = (stepper.y, stepper.t);
        let mut sample: Option<HistorySample> = None;
        stepper.step(RunStage::Record, |f, bearing_forces, max_force| {
            ext.add(bearing_forces.components(), max_force);
            if keep {
                sample = Some(HistorySample {
                    time: time_before,
                    state: state_before,
                    contacts: f.contacts.clone(),
                    bearing_forces,
                    transmission_error: g_p * state_before.q(idx::GAMMA_P)
                        - g_g * state_before.q(idx::GAMMA_G),
                });
            }
        })?;
        if let Some(s) = sample {
            if s.contacts.iter().all(|c| c.elastic_force <= 0.0) {
                unloaded += 1;
            }
            history.samples.push(s);
        }
    }
    let sampled = history.samples.len();
    Ok(Recorded {
        peak_to_peak: (output_steps > 0).then(|| {
            (
                PeakToPeak::of(&ext),
                (stepper.y.q(idx::GAMMA_P) - gamma_p_start) / (stepper.t - t_start),
            )
        }),
        contact_loss_fraction: if sampled > 0 {
            unloaded as f64 / sampled as f64
        } else {
            0.0
        },
        history,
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
    /// Takes the clearance at (t, y) into the smallest and the first contact. Where its cheap
    /// lower bound ([`back_flank_clearance_bound`]) already lies above the smallest clearance so
    /// far, the clearance can neither be a new smallest one nor a contact (the smallest is then
    /// below the bound, so a contact, negative, came before), and it is not located: the watch
    /// keeps exactly what it would with every clearance.
    fn check(&mut self, kin: &MeshKinematics, t: f64, y: &State) {
        let gamma_p = y.q(idx::GAMMA_P);
        let (gamma_g, deflection) = (y.q(idx::GAMMA_G), y.deflection());
        if back_flank_clearance_bound(kin, gamma_p, gamma_g, &deflection) > self.min_clearance {
            return;
        }
        let clearance = back_flank_clearance(kin, gamma_p, gamma_g, &deflection);
        self.min_clearance = self.min_clearance.min(clearance);
        if clearance < 0.0 && self.first.is_none() {
            self.first = Some(BackFlankContact {
                time: t,
                pinion_angle: gamma_p,
                clearance,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_history_size_follows_the_time_grid_and_refuses_what_exceeds_its_limit() {
        let params = Params::default();
        // 1 rpm, z_p = 20: a mesh period of 60/(1·20) = 3 s in steps of at most 15 µs is
        // ⌈3 / 15e-6⌉ = 200 000 steps (the stable step of the paper's set is longer).
        let slow = RunSettings {
            rpm: 1.0,
            output_cycles: 200,
            ..RunSettings::default()
        };
        let h = HistorySize::of(&params, &slow).unwrap();
        assert_eq!(h.steps_per_mesh_cycle, 200_000);
        assert_eq!(h.samples, 200 * 200_000);
        let per_sample = std::mem::size_of::<HistorySample>()
            + CONTACTS_PER_SAMPLE * std::mem::size_of::<ContactForce>();
        assert_eq!(h.bytes, h.samples * per_sample);
        let e = h.check(1.0).unwrap_err().to_string();
        assert!(e.contains("output_cycles") && e.contains("1 rpm"), "{e}");
        assert!(h.max_output_cycles() * 200_000 * per_sample <= MAX_HISTORY_BYTES);
        assert!((h.max_output_cycles() + 1) * 200_000 * per_sample > MAX_HISTORY_BYTES);
        // Every 100th step kept: a hundredth of the samples.
        let thinned = HistorySize::of(
            &params,
            &RunSettings {
                output_every: 100,
                ..slow
            },
        )
        .unwrap();
        assert_eq!(thinned.samples, 200 * 2_000);
        // The paper's run (2000 rpm, 2 output cycles) is far inside the limit.
        let paper = HistorySize::of(&params, &RunSettings::default()).unwrap();
        assert!(paper.check(2000.0).is_ok());
        assert!(paper.bytes < MAX_HISTORY_BYTES / 1000);
    }

    fn windows(values: &[f64]) -> VecDeque<PeakToPeak> {
        values
            .iter()
            .map(|&v| PeakToPeak {
                pinion_normal: v,
                ..PeakToPeak::default()
            })
            .collect()
    }

    #[test]
    fn a_geometric_decay_extrapolates_to_the_rest_of_its_drift() {
        // v_i = 1000 + 100·0.5^i over 6 windows: after the last (i = 5) the rest is
        // 100·0.5^5 = 3.125, relative to the largest value 1100.
        let w = windows(
            &(0..6)
                .map(|i| 1000.0 + 100.0 * 0.5f64.powi(i))
                .collect::<Vec<_>>(),
        );
        let expected = 3.125 / 1100.0;
        assert!((extrapolated_drift(&w, 1.0) - expected).abs() < 1e-12 * expected);
        // A slow decay is capped at four half-spans of the last half's change.
        let w = windows(
            &(0..6)
                .map(|i| 1000.0 + 100.0 * 0.99f64.powi(i))
                .collect::<Vec<_>>(),
        );
        let b = 100.0 * (0.99f64.powi(5) - 0.99f64.powi(2));
        let capped = DRIFT_EXTRAPOLATION_HALF_SPANS * b.abs() / 1100.0;
        assert!((extrapolated_drift(&w, 1.0) - capped).abs() < 1e-12);
    }

    #[test]
    fn a_steady_drift_counts_four_half_spans_and_an_oscillation_nothing() {
        // +1 per window: the last half moved 3, as the first did.
        let w = windows(&[100.0, 101.0, 102.0, 103.0, 104.0, 105.0]);
        assert!((extrapolated_drift(&w, 1.0) - 4.0 * 3.0 / 105.0).abs() < 1e-12);
        // Alternating values (noise, or a beat near an extreme) extrapolate nothing; nor do
        // constant ones, or spans under four windows.
        let w = windows(&[100.0, 101.0, 100.0, 101.0, 100.0, 101.0, 100.0]);
        assert_eq!(extrapolated_drift(&w, 1.0), 0.0);
        assert_eq!(extrapolated_drift(&windows(&[5.0; 6]), 1.0), 0.0);
        assert_eq!(extrapolated_drift(&windows(&[1.0, 2.0, 3.0]), 1.0), 0.0);
    }

    #[test]
    fn integrate_cycles_turns_the_pinion_one_pitch_per_cycle_and_composes() {
        use crate::dynamics::reference_models::{ContactLimits, InvoluteLinearMesh};
        let params = Params::default();
        let model = InvoluteLinearMesh::new(&params, 1.9e8, ContactLimits::SharpTips);
        let settings = RunSettings::default();
        let speed = settings.rpm * TAU / 60.0;
        let y0 = start_state(&model, &params, &settings, speed).unwrap();
        let two = integrate_cycles(&model, &params, &settings, y0, 2).unwrap();
        let one = integrate_cycles(&model, &params, &settings, y0, 1).unwrap();
        let one_one = integrate_cycles(&model, &params, &settings, one, 1).unwrap();
        // The stand-in mesh keeps no state and the input is autonomous: bit for bit.
        assert_eq!(two, one_one);
        // Γ_1 = Γ_1(0) + Ω t exactly; Γ_p follows it within the shaft twist's swing.
        let pitch = TAU / f64::from(params.pinion.teeth);
        let input = two.q(idx::GAMMA_1) - y0.q(idx::GAMMA_1);
        assert!((input - 2.0 * pitch).abs() < 1e-12, "{input}");
        let pinion = two.q(idx::GAMMA_P) - y0.q(idx::GAMMA_P);
        assert!((pinion - 2.0 * pitch).abs() < 1e-3 * pitch, "{pinion}");
    }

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
