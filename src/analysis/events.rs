//! Contact events: the instants at which a tooth pair starts or stops carrying load,
//! located in time between the integration steps of a run, and the entry and exit points of
//! the static analysis in the same terms.
//!
//! # Method (dynamic run)
//! An event is a root of a pair's elastic tooth force F_i (eqs 30–31): the force is positive
//! exactly while the pair carries load. Between two consecutive history samples (t_k, y_k) and
//! (t_k+1, y_k+1) a pair whose loaded state differs at the two ends has a root there. The state
//! in between is the cubic Hermite interpolant of every coordinate q from q and q̇ at both ends
//! (error O(Δt⁴), the order of the RK4 step itself), and the mesh force model is evaluated on
//! it ([`GearTrain::evaluate`], back flanks included). Whether the pair is loaded there
//! decides which end of the bracket a point replaces, so the root is bracketed as by a
//! bisection, to [`EventSettings::time_tolerance_cycles`] of a mesh period; the points are
//! guided by the pair's elastic force, which is continuous across the root and smooth on its
//! loaded side (the secants of the run's own switch search, [`Bracket`]): 4–5 evaluations
//! per root where the bisection took 14 on a run's step. Nothing of this runs unless events
//! are asked for: it reads a finished [`TimeHistory`].
//!
//! # Kinds
//! A working-flank pair that starts carrying load is an `entry` the first time it does in the
//! history while its contact lies in the approach half of the path (pinion roll length below
//! the pitch point's, ρ_p < g_p tan α_0), else a `reimpact`. A pair that stops carrying load is
//! an `exit` when it is not loaded again later in the history and its contact lies in the
//! recess half, else a `separation` (a separation whose reimpact falls after the end of the
//! history, in the recess half, therefore reads as an exit). Back-flank pairs give
//! `back_flank_entry` / `back_flank_exit`. Each of these that changes the number of loaded
//! pairs is followed by a `pairs_in_contact_changed` at the same instant.

use super::static_mesh::{static_equilibrium, StaticSettings, StaticSolution};
use super::steady_state::{HistorySample, RunSettings, SteadyState, TimeHistory};
use crate::compliance::MeshForceModel;
use crate::contact::{
    distance_from_line_of_action, gear_deflection_world, pinion_deflection_world, Contact,
    ContactKind,
};
use crate::dynamics::state::{idx, State, COORDINATES};
use crate::dynamics::switching::{Bracket, Samples};
use crate::dynamics::{ContactForce, DynamicsOptions, GearTrain};
use crate::error::{Error, Result};
use crate::geometry::GearPair;
use crate::params::Params;
use std::f64::consts::TAU;

/// What happened at an event (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    Entry,
    Exit,
    Separation,
    Reimpact,
    BackFlankEntry,
    BackFlankExit,
    PairsInContactChanged,
}

impl EventKind {
    /// The name in the CSV/JSON output.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Entry => "entry",
            EventKind::Exit => "exit",
            EventKind::Separation => "separation",
            EventKind::Reimpact => "reimpact",
            EventKind::BackFlankEntry => "back_flank_entry",
            EventKind::BackFlankExit => "back_flank_exit",
            EventKind::PairsInContactChanged => "pairs_in_contact_changed",
        }
    }

    /// Whether the event's pair starts carrying load (an impact).
    pub fn is_loading(self) -> bool {
        matches!(
            self,
            EventKind::Entry | EventKind::Reimpact | EventKind::BackFlankEntry
        )
    }
}

/// One contact event.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactEvent {
    /// Time of the event [s] (None for the static analysis, which has no time).
    pub time: Option<f64>,
    /// Pinion rotation Γ_p at the event [rad].
    pub pinion_angle: f64,
    pub kind: EventKind,
    pub pinion_tooth: i32,
    pub gear_tooth: i32,
    /// Which surfaces touch, on the loaded side of the event.
    pub contact_type: ContactKind,
    pub back_flank: bool,
    /// Contact point (midway between the two surfaces' points), world frame [m].
    pub point: [f64; 2],
    /// Signed distance of that point from the theoretical line of action [m]
    /// ([`distance_from_line_of_action`]).
    pub distance_from_line_of_action: f64,
    /// Roll length ρ = √(r² − g²) of the contact point on each flank [m] (r its distance from
    /// its gear's deflected centre, g the base radius; on the involute this is the roll length
    /// of ISO 21771, on a tip rounding the roll length of the circle through the point).
    pub roll_length_pinion: f64,
    pub roll_length_gear: f64,
    /// Normal approach speed Δv_n of the pair at the event (eq 20) [m/s]; > 0 while the
    /// surfaces approach. 0 in the static analysis.
    pub normal_velocity: f64,
    /// Total elastic tooth force of the mesh at the event, Σ F_i [N] (the event's own pair
    /// carries ≈ 0 at its root).
    pub total_force: f64,
    /// For a loading event of a run: the largest elastic force the pair reaches in the
    /// history samples until it next stops carrying load [N] (the entry shock).
    pub peak_force: Option<f64>,
    /// Number of loaded pairs just after the event.
    pub pairs_in_contact: usize,
}

impl ContactEvent {
    /// The event in one line of words and numbers (mm, m/s, N): the recording's log line and
    /// the explorer's hover text.
    pub fn summary(&self) -> String {
        format!(
            "{} of pinion tooth {} / gear tooth {} ({}{}): {:.3} mm off the line of action, roll \
             lengths {:.3} / {:.3} mm, Δv_n = {:.4} m/s, Σ F = {:.0} N{}, {} pair(s) in contact",
            self.kind.name(),
            self.pinion_tooth,
            self.gear_tooth,
            self.contact_type.name(),
            if self.back_flank { ", back flank" } else { "" },
            self.distance_from_line_of_action * 1e3,
            self.roll_length_pinion * 1e3,
            self.roll_length_gear * 1e3,
            self.normal_velocity,
            self.total_force,
            self.peak_force
                .map_or(String::new(), |f| format!(", peak {f:.0} N")),
            self.pairs_in_contact
        )
    }
}

/// The narrowest bracket [`EventSettings::time_tolerance_cycles`] may ask for: for history
/// steps of up to a mesh period, at least ten thousand times the rounding of a step's
/// fraction (1.1e-16), so that every point of the search still narrows the bracket.
pub const MIN_TIME_TOLERANCE_CYCLES: f64 = 1e-12;

/// The widest bracket it may ask for: the 1e-3 of a mesh period.
pub const MAX_TIME_TOLERANCE_CYCLES: f64 = 1e-3;

/// Settings of the event location.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EventSettings {
    /// Width of the final bracket of each root, as a fraction of a mesh period, in
    /// [[`MIN_TIME_TOLERANCE_CYCLES`], [`MAX_TIME_TOLERANCE_CYCLES`]]. Default 1e-6.
    pub time_tolerance_cycles: f64,
}

impl Default for EventSettings {
    fn default() -> Self {
        Self {
            time_tolerance_cycles: 1e-6,
        }
    }
}

/// A tooth pair: (pinion tooth, gear tooth, back flank).
type PairKey = (i32, i32, bool);

fn key(c: &ContactForce) -> PairKey {
    (c.contact.pinion_tooth, c.contact.gear_tooth, c.back_flank)
}

/// Cubic Hermite interpolation of the coordinates between `a` (at 0) and `b` (at `h`), at
/// fraction `s` ∈ [0, 1]; velocities from the interpolant's derivative.
fn hermite(a: &State, b: &State, h: f64, s: f64) -> State {
    let (s2, s3) = (s * s, s * s * s);
    let (h00, h10, h01, h11) = (
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    );
    let (d00, d10, d01, d11) = (
        (6.0 * s2 - 6.0 * s) / h,
        3.0 * s2 - 4.0 * s + 1.0,
        (-6.0 * s2 + 6.0 * s) / h,
        3.0 * s2 - 2.0 * s,
    );
    let mut y = State::default();
    for i in 0..COORDINATES {
        let (q0, v0, q1, v1) = (a.q(i), a.v(i), b.q(i), b.v(i));
        y.set_q(i, h00 * q0 + h10 * h * v0 + h01 * q1 + h11 * h * v1);
        y.set_v(i, d00 * q0 + d10 * v0 + d01 * q1 + d11 * v1);
    }
    y
}

/// Roll length √(r² − g²) of `point` about `centre` for base radius `g` [m].
fn roll_length(point: [f64; 2], centre: [f64; 2], g: f64) -> f64 {
    let r2 = (point[0] - centre[0]).powi(2) + (point[1] - centre[1]).powi(2);
    (r2 - g * g).max(0.0).sqrt()
}

/// Contact point, its distance from the line of action and the roll lengths of `c` with the
/// bearings at `d`.
struct Place {
    point: [f64; 2],
    distance: f64,
    rho_p: f64,
    rho_g: f64,
}

fn place(pair: &GearPair, c: &Contact, d: &crate::contact::BearingDeflection) -> Place {
    let point = [
        0.5 * (c.point_pinion[0] + c.point_gear[0]),
        0.5 * (c.point_pinion[1] + c.point_gear[1]),
    ];
    let cp = pinion_deflection_world(d);
    let dg = gear_deflection_world(d);
    let cg = [pair.center_distance + dg[0], dg[1]];
    Place {
        point,
        distance: distance_from_line_of_action(pair, point),
        rho_p: roll_length(c.point_pinion, cp, pair.pinion.base_radius),
        rho_g: roll_length(c.point_gear, cg, pair.gear.base_radius),
    }
}

/// A located root of one pair's loaded state, before classification.
struct Transition {
    time: f64,
    /// The state and contacts on the loaded side of the root.
    state: State,
    contact: ContactForce,
    loading: bool,
    total_force: f64,
    pairs_before: usize,
    pairs_after: usize,
    /// Index of the history sample that ends the step of the root.
    sample: usize,
}

fn loaded_count(contacts: &[ContactForce]) -> usize {
    contacts.iter().filter(|c| c.elastic_force > 0.0).count()
}

/// The contact events of a finished run's output window, located with the run's own dynamics
/// options ([`RunSettings::dynamics_options`]) and the default [`EventSettings`].
pub fn events_of_run(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &RunSettings,
    run: &SteadyState,
) -> Result<Vec<ContactEvent>> {
    locate_events(
        model,
        params,
        settings.dynamics_options(run.requested_pinion_speed),
        &run.history,
        &EventSettings::default(),
    )
}

/// The events of a run's history (see the module docs). `options` are the run's dynamics
/// options (the back flanks and damping enter the force evaluation as in the run).
pub fn locate_events(
    model: &dyn MeshForceModel,
    params: &Params,
    options: DynamicsOptions,
    history: &TimeHistory,
    settings: &EventSettings,
) -> Result<Vec<ContactEvent>> {
    let tol = settings.time_tolerance_cycles;
    check_time_tolerance(tol)?;
    let pair = GearPair::new(params);
    let mut train = GearTrain::new(model, params, options)?;
    let mesh_period = first_mesh_period(params, history);
    let mut transitions = Vec::new();
    // Each side's latest point: its state and contacts (buffers kept across the roots).
    let mut sides = Sides::default();
    for (k, w) in history.samples.windows(2).enumerate() {
        let (a, b) = (&w[0], &w[1]);
        let h = b.time - a.time;
        // Also skips a NaN step.
        if h.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            continue;
        }
        if unchanged(&a.contacts, &b.contacts) && unchanged(&b.contacts, &a.contacts) {
            continue;
        }
        let mut keys: Vec<PairKey> = a.contacts.iter().chain(&b.contacts).map(key).collect();
        keys.sort_unstable();
        keys.dedup();
        for kk in keys {
            let (la, lb) = (loaded(&a.contacts, kk), loaded(&b.contacts, kk));
            if la == lb {
                continue;
            }
            let width = (tol * mesh_period / h).min(1.0);
            let step = Step {
                a,
                b,
                h,
                sample: k + 1,
            };
            if let Some(t) = locate_root(&mut train, &step, kk, (la, lb), width, &mut sides)? {
                transitions.push(t);
            }
        }
    }
    transitions.sort_by(|x, y| x.time.total_cmp(&y.time));
    Ok(classify(&pair, history, &transitions))
}

/// An error unless the time tolerance `tol` [mesh cycles] is finite and within
/// [`MIN_TIME_TOLERANCE_CYCLES`]`..=`[`MAX_TIME_TOLERANCE_CYCLES`].
fn check_time_tolerance(tol: f64) -> Result<()> {
    let range = MIN_TIME_TOLERANCE_CYCLES..=MAX_TIME_TOLERANCE_CYCLES;
    if !(tol.is_finite() && range.contains(&tol)) {
        return Err(Error::out_of_range(
            "time_tolerance_cycles",
            tol,
            format!("in [{MIN_TIME_TOLERANCE_CYCLES:e}, {MAX_TIME_TOLERANCE_CYCLES:e}]"),
        ));
    }
    Ok(())
}

/// The mesh period 2π/(|Γ̇_p| z_p) at the history's first sample [s] (infinite at rest or
/// without samples).
fn first_mesh_period(params: &Params, history: &TimeHistory) -> f64 {
    let speed_guess = history
        .samples
        .first()
        .map(|s| s.state.v(idx::GAMMA_P).abs())
        .unwrap_or(0.0);
    if speed_guess > 0.0 {
        TAU / (speed_guess * f64::from(params.pinion.teeth))
    } else {
        f64::INFINITY
    }
}

/// Whether the pair `key_` is loaded among the contacts `cs`.
fn loaded(cs: &[ContactForce], key_: PairKey) -> bool {
    cs.iter().any(|c| key(c) == key_ && c.elastic_force > 0.0)
}

/// Whether every pair loaded in `from` is loaded in `to`. Most windows change nothing: the
/// loaded pairs of each side loaded on the other too (no allocation, a handful of contacts on
/// each side).
fn unchanged(from: &[ContactForce], to: &[ContactForce]) -> bool {
    from.iter()
        .filter(|c| c.elastic_force > 0.0)
        .all(|c| loaded(to, key(c)))
}

/// One step of the history: its samples `a`, `b`, its length h [s] and the index of `b`.
struct Step<'a> {
    a: &'a HistorySample,
    b: &'a HistorySample,
    h: f64,
    sample: usize,
}

/// Each side's latest point of a root's bracket: its state and contacts (buffers kept across
/// the roots).
#[derive(Default)]
struct Sides {
    lo: (State, Vec<ContactForce>),
    hi: (State, Vec<ContactForce>),
}

/// The root of pair `kk`'s loaded state in `step`, loaded (`la`, `lb`) at its ends (at one
/// only), to the bracket width `width` (in steps); none where the loaded side has no contact of
/// the pair.
fn locate_root(
    train: &mut GearTrain<'_>,
    step: &Step,
    kk: PairKey,
    (la, lb): (bool, bool),
    width: f64,
    sides: &mut Sides,
) -> Result<Option<Transition>> {
    let Step { a, b, h, sample } = *step;
    let Sides {
        lo: lo_side,
        hi: hi_side,
    } = sides;
    // The bracket s ∈ [lo, hi] of the step, loaded(lo) = la, loaded(hi) = lb, narrowed
    // at points guided by the pair's elastic force: its values on the loaded side,
    // signed positive on the later side, meet zero at the root ([`Bracket`]).
    let mut bracket = Bracket::step();
    let sign = if lb { 1.0 } else { -1.0 };
    let force = |cs: &[ContactForce]| {
        cs.iter()
            .find(|c| key(c) == kk && c.elastic_force > 0.0)
            .map(|c| sign * c.elastic_force)
    };
    let mut samples = Samples::default();
    samples.push(0.0, force(&a.contacts), false);
    samples.push(1.0, force(&b.contacts), true);
    lo_side.0 = a.state;
    lo_side.1.clone_from(&a.contacts);
    hi_side.0 = b.state;
    hi_side.1.clone_from(&b.contacts);
    while let Some(trial) = bracket.trial(width, &samples) {
        let y = hermite(&a.state, &b.state, h, trial);
        train.evaluate(a.time + trial * h, &y)?;
        let cs = &train.forces().contacts;
        let past = loaded(cs, kk) != la;
        samples.push(trial, force(cs), past);
        bracket.narrow(trial, past);
        let side = if past { &mut *hi_side } else { &mut *lo_side };
        side.0 = y;
        side.1.clone_from(cs);
    }
    let Bracket { lo, hi, .. } = bracket;
    let (loaded_side, before, after) = if lb {
        (&*hi_side, &lo_side.1, &hi_side.1)
    } else {
        (&*lo_side, &lo_side.1, &hi_side.1)
    };
    let Some(contact) = loaded_side.1.iter().find(|c| key(c) == kk).copied() else {
        return Ok(None);
    };
    Ok(Some(Transition {
        time: a.time + 0.5 * (lo + hi) * h,
        state: loaded_side.0,
        contact,
        loading: lb,
        total_force: loaded_side.1.iter().map(|c| c.elastic_force).sum(),
        pairs_before: loaded_count(before),
        pairs_after: loaded_count(after),
        sample,
    }))
}

/// Kinds of the located roots (module docs) and the `pairs_in_contact_changed` events.
fn classify(pair: &GearPair, history: &TimeHistory, ts: &[Transition]) -> Vec<ContactEvent> {
    let rho_pitch = pair.pinion.base_radius * pair.working_pressure_angle.tan();
    let mut seen_loading: Vec<PairKey> = Vec::new();
    let mut out = Vec::with_capacity(2 * ts.len());
    for (i, t) in ts.iter().enumerate() {
        let kk = key(&t.contact);
        let c = &t.contact.contact;
        let d = t.state.deflection();
        let pl = place(pair, c, &d);
        let kind = match (kk.2, t.loading) {
            (true, true) => EventKind::BackFlankEntry,
            (true, false) => EventKind::BackFlankExit,
            (false, true) => {
                let first = !seen_loading.contains(&kk);
                seen_loading.push(kk);
                if first && pl.rho_p < rho_pitch {
                    EventKind::Entry
                } else {
                    EventKind::Reimpact
                }
            }
            (false, false) => {
                let again = ts[i + 1..]
                    .iter()
                    .any(|o| o.loading && key(&o.contact) == kk);
                if !again && pl.rho_p > rho_pitch {
                    EventKind::Exit
                } else {
                    EventKind::Separation
                }
            }
        };
        let peak_force = t.loading.then(|| peak_after(history, t.sample, kk));
        let event = ContactEvent {
            time: Some(t.time),
            pinion_angle: t.state.q(idx::GAMMA_P),
            kind,
            pinion_tooth: c.pinion_tooth,
            gear_tooth: c.gear_tooth,
            contact_type: c.kind,
            back_flank: kk.2,
            point: pl.point,
            distance_from_line_of_action: pl.distance,
            roll_length_pinion: pl.rho_p,
            roll_length_gear: pl.rho_g,
            normal_velocity: t.contact.normal_velocity,
            total_force: t.total_force,
            peak_force,
            pairs_in_contact: t.pairs_after,
        };
        out.push(event);
        if t.pairs_after != t.pairs_before {
            out.push(ContactEvent {
                kind: EventKind::PairsInContactChanged,
                peak_force: None,
                ..event
            });
        }
    }
    out
}

/// The largest elastic force of pair `kk` from sample `from` until it stops carrying load [N].
fn peak_after(history: &TimeHistory, from: usize, kk: PairKey) -> f64 {
    let mut peak = 0.0_f64;
    for s in &history.samples[from.min(history.samples.len())..] {
        let f = s
            .contacts
            .iter()
            .find(|c| key(c) == kk)
            .map_or(0.0, |c| c.elastic_force);
        if f <= 0.0 {
            break;
        }
        peak = peak.max(f);
    }
    peak
}

/// Angle tolerance [rad] of [`static_events`] as `gearscope static` and the explorer use it:
/// 1e-9 rad of pinion angle, ≈ 5e-11 m of roll length on the paper's pinion.
pub const STATIC_EVENT_ANGLE_TOLERANCE: f64 = 1e-9;

/// The static analysis's entry and exit of tooth pair (0, 0) (the pair [`super::static_mesh::static_mesh`]
/// follows), each located by bisection on the pinion angle between the two static positions
/// that bracket it (each trial a [`static_equilibrium`] warm-started from the bracket's loaded
/// end) to `angle_tolerance` [rad]. `rows` are the static positions in increasing angle.
/// A pair loaded in the first (last) row has no entry (exit) in the range.
pub fn static_events(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &StaticSettings,
    rows: &[StaticSolution],
    angle_tolerance: f64,
) -> Result<Vec<ContactEvent>> {
    if !(angle_tolerance.is_finite() && angle_tolerance > 0.0) {
        return Err(Error::out_of_range(
            "angle_tolerance",
            angle_tolerance,
            "finite and > 0",
        ));
    }
    let pair = GearPair::new(params);
    let force_of = |r: &StaticSolution| {
        r.contacts
            .iter()
            .find(|c| c.loaded.contact.pinion_tooth == 0 && c.loaded.contact.gear_tooth == 0)
            .map_or(0.0, |c| c.loaded.force)
    };
    let loaded = |r: &StaticSolution| force_of(r) > 0.0;
    let mut out = Vec::new();
    for w in rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if loaded(a) == loaded(b) {
            continue;
        }
        let entering = loaded(b);
        let (mut lo, mut hi) = (a.clone(), b.clone());
        while (hi.pinion_angle - lo.pinion_angle).abs() > angle_tolerance {
            let mid = 0.5 * (lo.pinion_angle + hi.pinion_angle);
            let from = if entering { &hi } else { &lo };
            let s = static_equilibrium(model, params, mid, settings, Some(from))
                .map_err(|e| e.at_position(mid))?;
            if loaded(&s) == loaded(a) {
                lo = s;
            } else {
                hi = s;
            }
        }
        let side = if entering { &hi } else { &lo };
        let Some(c) = side
            .contacts
            .iter()
            .find(|c| c.loaded.contact.pinion_tooth == 0 && c.loaded.contact.gear_tooth == 0)
        else {
            continue;
        };
        let pl = place(&pair, &c.loaded.contact, &side.deflection);
        let count = |r: &StaticSolution| r.contacts.iter().filter(|c| c.loaded.force > 0.0).count();
        out.push(ContactEvent {
            time: None,
            pinion_angle: 0.5 * (lo.pinion_angle + hi.pinion_angle),
            kind: if entering {
                EventKind::Entry
            } else {
                EventKind::Exit
            },
            pinion_tooth: 0,
            gear_tooth: 0,
            contact_type: c.loaded.contact.kind,
            back_flank: false,
            point: pl.point,
            distance_from_line_of_action: pl.distance,
            roll_length_pinion: pl.rho_p,
            roll_length_gear: pl.rho_g,
            normal_velocity: 0.0,
            total_force: side.total_tooth_force(),
            peak_force: None,
            pairs_in_contact: count(&hi),
        });
    }
    Ok(out)
}

/// An event as the CSV/JSON outputs write it (SI units in the names, angles in degrees).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EventRecord {
    pub time_s: Option<f64>,
    pub pinion_angle_deg: f64,
    pub kind: &'static str,
    pub pinion_tooth: i32,
    pub gear_tooth: i32,
    pub contact_type: &'static str,
    pub back_flank: bool,
    pub x_m: f64,
    pub y_m: f64,
    pub distance_from_line_of_action_m: f64,
    pub roll_length_pinion_m: f64,
    pub roll_length_gear_m: f64,
    pub normal_approach_speed_m_s: f64,
    pub total_force_n: f64,
    pub peak_force_n: Option<f64>,
    pub pairs_in_contact: usize,
}

impl From<&ContactEvent> for EventRecord {
    fn from(e: &ContactEvent) -> Self {
        Self {
            time_s: e.time,
            pinion_angle_deg: e.pinion_angle.to_degrees(),
            kind: e.kind.name(),
            pinion_tooth: e.pinion_tooth,
            gear_tooth: e.gear_tooth,
            contact_type: e.contact_type.name(),
            back_flank: e.back_flank,
            x_m: e.point[0],
            y_m: e.point[1],
            distance_from_line_of_action_m: e.distance_from_line_of_action,
            roll_length_pinion_m: e.roll_length_pinion,
            roll_length_gear_m: e.roll_length_gear,
            normal_approach_speed_m_s: e.normal_velocity,
            total_force_n: e.total_force,
            peak_force_n: e.peak_force,
            pairs_in_contact: e.pairs_in_contact,
        }
    }
}

/// The events as CSV: a header and one row per event (empty cells for absent values).
pub fn events_csv(events: &[ContactEvent]) -> String {
    use std::fmt::Write as _;
    let mut f = String::from(
        "time_s,pinion_angle_deg,kind,pinion_tooth,gear_tooth,contact_type,back_flank,x_m,y_m,\
         distance_from_line_of_action_m,roll_length_pinion_m,roll_length_gear_m,\
         normal_approach_speed_m_s,total_force_n,peak_force_n,pairs_in_contact\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:e}"));
    for e in events.iter().map(EventRecord::from) {
        // Writing to a String cannot fail.
        let _ = writeln!(
            f,
            "{},{},{},{},{},{},{},{:e},{:e},{:e},{:e},{:e},{:e},{},{},{}",
            opt(e.time_s),
            e.pinion_angle_deg,
            e.kind,
            e.pinion_tooth,
            e.gear_tooth,
            e.contact_type,
            e.back_flank,
            e.x_m,
            e.y_m,
            e.distance_from_line_of_action_m,
            e.roll_length_pinion_m,
            e.roll_length_gear_m,
            e.normal_approach_speed_m_s,
            e.total_force_n,
            e.peak_force_n.map_or(String::new(), |x| x.to_string()),
            e.pairs_in_contact
        );
    }
    f
}
