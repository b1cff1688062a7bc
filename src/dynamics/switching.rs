//! RK4 steps that stop where the contact forces switch.
//!
//! The right-hand side of eqs 18–29 is smooth except where a contact changes regime:
//! - at a pair's **entry** its normal force N = max(0, F + d Δv_n) jumps from 0 to d Δv_n, the
//!   mesh damping of the approach ([`super`]'s modelling decisions);
//! - at its **exit** N meets 0 with a kink;
//! - the regularised **friction** μ N clamp(Δv_f/v_ε, −1, 1) bends at Δv_f = ±v_ε (with μ > 0;
//!   without friction the band switches nothing and is not read), and at speed
//!   the sliding velocity sweeps through that band within a fraction of a step, so that to the
//!   step it is a jump of 2 μ N;
//! - where a loaded pair's contact passes between an involute and a **tip rounding** (at the
//!   start of the path the gear's rounding hands over to its involute, at the end the pinion's
//!   involute to its rounding), the radius of curvature of the Hertz term u_c(F) jumps from the
//!   involute's ρ (≈ 10–30 mm) to the rounding's r (0.25 mm for the paper set), and with it the
//!   force.
//!
//! A Runge–Kutta step across a jump is only first-order accurate, and because the grid is fixed
//! to the mesh cycle, where inside its step the jump falls repeats every cycle: the error varies
//! erratically with the step (0.26 % and 0.47 % of the gear's normal bearing force at 5600 rpm
//! for 10 and 5 µs, against a 1.25 µs run).
//!
//! [`SwitchedRk4`] reads the [`Regime`] (which pairs carry load, with which surfaces they touch
//! and on which side of the friction band each slides) at both ends of every step. Where the two
//! differ, the first switch is located on the step's cubic Hermite interpolant (to a bracket of
//! 2^−[`ENTRY_BISECTIONS`] of the step for a jump, 2^−[`KINK_BISECTIONS`] for a kink: where one
//! pair switches, in a few evaluations guided by a quantity that crosses zero there, [`guide`];
//! else by bisection), the step is redone up to the switch and continued from there, until the
//! rest of the step holds no switch. The piece up to
//! an entry ends just past it, so its last stage would see the damping jump (an error of a sixth
//! of the piece times the jump, as large as the unsplit step's): the entering pairs are held
//! before their entry for that piece ([`GearTrain::continue_before_entry`]), the smooth
//! continuation of the regime before. An exit and the band's edges are kinks, continuous, and
//! need no continuation. A change of surfaces has no smooth continuation (the contact on the
//! involute past its end is another geometry), so it is stepped across instead: a piece up to
//! the bisection bracket's lower end, every stage of it on the near side, and one across the
//! bracket, 2^−[`ENTRY_BISECTIONS`] of the step wide ([`SwitchedRk4::across_surface_change`]).
//! Unlocated, that jump made the FE model's results vary erratically with the step (the gear's
//! normal bearing-force p-p at 2570 rpm: 2612.5, 2606.2, 2613.3, 2587.6 N at 2.5, 5, 10 and
//! 15 µs; located: 2610.0, 2610.2, 2609.1, 2601.8 N), and held the step at 10 µs. (With
//! v_ε = 0 the friction sign itself jumps at Δv_f = 0; that jump is located but not continued.)
//! The evaluation at the end of every step is the first stage of the
//! next (first same as last), so a step without a switch costs the four evaluations of a plain
//! RK4 step.

mod guide;

use super::equations::{ContactForce, Forces, GearTrain};
use super::integrator::Rk4;
use super::state::{State, STATE_LEN};
use crate::error::Result;
/// The guided search's bracket and samples, also used by the contact events' search
/// ([`crate::analysis::events`]).
pub(crate) use guide::{Bracket, Samples};
use guide::{GuideConstants, Track};

/// Bisections that locate an entry inside a step: to 2^−12 ≈ 2.4e-4 of the step (3.7 ns at
/// 15 µs; the guided search of [`guide`] ends in a bracket as narrow). Between the entry and
/// the located point the entering pair is held before its entry, so the error is the damping
/// jump times that distance, and the located time moves with the state in steps fine enough
/// to leave no cycle-to-cycle jitter a steady-state criterion of 1e-3 would see (with 8
/// bisections for every switch and no continuation, the paper sweep's strict
/// reference run needed twice the cycles).
pub const ENTRY_BISECTIONS: usize = 12;

/// Bisections that locate a kink (an exit, an edge of the friction band): to 2^−6 of the step.
/// The force is continuous there, so a step that ends a distance w past the kink errs by the
/// kink's change of slope times w², not w.
pub const KINK_BISECTIONS: usize = 6;

/// The most switches located in one step; a step with more takes the rest in one piece.
pub const MAX_SWITCHES_PER_STEP: usize = 4;

/// Which side of the friction band |Δv_f| ≤ v_ε a sliding velocity lies on: −1, 0 (inside) or
/// +1. With v_ε = 0 (the discontinuous sign) the band is the point 0.
fn friction_side(sliding_velocity: f64, scale: f64) -> i8 {
    if sliding_velocity > scale {
        1
    } else if sliding_velocity < -scale {
        -1
    } else {
        0
    }
}

/// The regime of the contact forces: the loaded pairs (N > 0), each with its tooth numbers, its
/// flank, the surfaces that touch ([`crate::contact::ContactKind`]) and its [`friction_side`],
/// in a fixed order. Within one regime the right-hand side is smooth.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Regime {
    loaded: Vec<Loaded>,
}

/// A loaded pair in a [`Regime`]: pinion tooth, gear tooth, back flank, contact kind, friction
/// side.
type Loaded = (i32, i32, bool, u8, i8);

/// A loaded pair's key in a [`Regime`]: its teeth and flank.
fn pair_key(&(p, g, back, _, _): &Loaded) -> (i32, i32, bool) {
    (p, g, back)
}

impl Regime {
    /// Reads the regime of `forces` with the friction band's half-width v_ε = `band` [m/s], or
    /// `None` without friction (μ = 0: then a sliding velocity switches nothing, and every
    /// friction side reads 0). Reuses its buffer: no allocation once it has grown.
    pub fn read(&mut self, forces: &Forces, band: Option<f64>) {
        self.loaded.clear();
        self.loaded.extend(
            forces
                .contacts
                .iter()
                .filter(|c| c.normal_force > 0.0)
                .map(|c| {
                    (
                        c.contact.pinion_tooth,
                        c.contact.gear_tooth,
                        c.back_flank,
                        c.contact.kind as u8,
                        band.map_or(0, |v| friction_side(c.sliding_velocity, v)),
                    )
                }),
        );
        self.loaded.sort_unstable();
    }

    /// The pairs (pinion tooth, gear tooth, back flank) loaded in `after` that this regime has
    /// not loaded: their entries.
    fn entries<'r>(&'r self, after: &'r Regime) -> impl Iterator<Item = (i32, i32, bool)> + 'r {
        after
            .loaded
            .iter()
            .map(pair_key)
            .filter(move |k| !self.loaded.iter().map(pair_key).any(|k0| k0 == *k))
    }

    /// Whether `after` loads a pair this regime does not (an entry).
    fn has_entry_in(&self, after: &Regime) -> bool {
        self.entries(after).next().is_some()
    }

    /// Whether a pair loaded in both this regime and `after` touches with other surfaces there
    /// (its contact passed from an involute onto a tip rounding or back).
    fn has_surface_change_in(&self, after: &Regime) -> bool {
        after.loaded.iter().any(|a| {
            self.loaded
                .iter()
                .any(|b| pair_key(a) == pair_key(b) && a.3 != b.3)
        })
    }

    /// Whether the forces jump between this regime and `after`: an entry (the damping force
    /// d Δv_n) or a change of surfaces (the Hertz term's radius of curvature, from the
    /// involute's ρ to the rounding's r).
    fn has_jump_in(&self, after: &Regime) -> bool {
        self.has_entry_in(after) || self.has_surface_change_in(after)
    }

    /// The entries of `after` ([`Self::entries`]) into `out`.
    fn entering(&self, after: &Regime, out: &mut Vec<(i32, i32, bool)>) {
        out.clear();
        out.extend(self.entries(after));
    }
}

/// The cubic Hermite interpolant of a step of length `h` from (y0, y0′ = k0) to (y1, y1′ = k1),
/// at the fraction `s` ∈ [0, 1] of the step.
pub fn hermite(y0: &State, k0: &State, y1: &State, k1: &State, h: f64, s: f64) -> State {
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = (s3 - 2.0 * s2 + s) * h;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = (s3 - s2) * h;
    let mut y = State::default();
    for i in 0..STATE_LEN {
        y.y[i] = h00 * y0.y[i] + h10 * k0.y[i] + h01 * y1.y[i] + h11 * k1.y[i];
    }
    y
}

/// RK4 on a gear train that stops at every switch of its regime (module docs). It owns the
/// train, so the forces it keeps for the start of the next step stay those of that state.
pub struct SwitchedRk4<'a> {
    train: GearTrain<'a>,
    rk: Rk4,
    /// f(y) at the state `start`, evaluated at the end of the last step; the train's forces
    /// are that evaluation's.
    k1: State,
    start: Option<State>,
    regime_start: Regime,
    regime_end: Regime,
    /// The regime just after the switch being located ([`Self::locate`]).
    regime_after: Regime,
    /// Pairs that enter at the switch being stepped to.
    entering: Vec<(i32, i32, bool)>,
    /// The contacts at `start` (the guide's values there, [`Self::locate`]).
    start_contacts: Vec<ContactForce>,
    guide_constants: GuideConstants,
    switches: u64,
    /// Located switches at which pairs entered and were held before their entry.
    entries: u64,
    /// Located changes of surfaces stepped across ([`Self::across_surface_change`]).
    surface_changes: u64,
    evaluations: u64,
}

impl<'a> SwitchedRk4<'a> {
    pub fn new(train: GearTrain<'a>) -> Self {
        let kin = train.kinematics();
        let profiled = kin.modifiers().map_or([false; 2], |(p, g)| {
            [p.profile_range > 0.0, g.profile_range > 0.0]
        });
        // Onto the rounding and off it, the involute's end; learned on a profiled flank.
        let ends = |profile: &crate::geometry::ToothProfile, profiled: bool| {
            [(!profiled).then(|| profile.flank_limits().involute_end); 2]
        };
        let band = (train.params().mesh.friction_coefficient != 0.0)
            .then_some(train.options().friction_velocity_scale);
        let guide_constants = GuideConstants {
            surface_ends: [
                ends(kin.pinion_profile(), profiled[0]),
                ends(kin.gear_profile(), profiled[1]),
            ],
            profiled,
            damping: train.params().mesh.damping,
            band,
        };
        Self {
            train,
            rk: Rk4::new(),
            k1: State::default(),
            start: None,
            regime_start: Regime::default(),
            regime_end: Regime::default(),
            regime_after: Regime::default(),
            entering: Vec::new(),
            start_contacts: Vec::new(),
            guide_constants,
            switches: 0,
            entries: 0,
            surface_changes: 0,
            evaluations: 0,
        }
    }

    pub fn train(&self) -> &GearTrain<'a> {
        &self.train
    }

    /// Switches located so far.
    pub fn switches(&self) -> u64 {
        self.switches
    }

    /// Located switches so far at which a pair entered: the piece up to each was stepped with
    /// the entering pairs held before their entry ([`GearTrain::continue_before_entry`]).
    pub fn entries(&self) -> u64 {
        self.entries
    }

    /// Located switches so far at which a loaded pair's contact passed between an involute and
    /// a tip rounding, stepped across ([`Self::across_surface_change`]).
    pub fn surface_changes(&self) -> u64 {
        self.surface_changes
    }

    /// Right-hand-side evaluations so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Advances `y` from `t` by `dt`, stopping at every switch inside (module docs). `observe`
    /// sees the forces at (t, y) before the step. A non-finite state is an
    /// [`crate::error::Error::NonFinite`], as for [`Rk4::step`]. The forces at the end are kept
    /// for a next step that starts from the state this one ends in (the train is autonomous:
    /// time enters only its error messages).
    pub fn step(
        &mut self,
        t: f64,
        dt: f64,
        y: &mut State,
        observe: impl FnOnce(&Forces),
    ) -> Result<()> {
        if self.start != Some(*y) {
            self.evaluate_start(t, y)?;
        }
        observe(self.train.forces());
        let band = self.guide_constants.band;
        self.read_start();
        // Time of `y` from t, and what is left of the step.
        let (mut done, mut left) = (0.0, dt);
        for switch in 0..=MAX_SWITCHES_PER_STEP {
            let (y0, k0) = (*y, self.k1);
            self.rk.step_from(&mut self.train, t + done, left, y, &k0)?;
            self.evaluate_start(t + dt, y)?;
            self.evaluations += 3;
            self.regime_end.read(self.train.forces(), band);
            if self.regime_end == self.regime_start || switch == MAX_SWITCHES_PER_STEP {
                break;
            }
            let (y1, k1) = (*y, self.k1);
            let (s_lo, s) = self.locate(t + done, left, [&y0, &k0, &y1, &k1])?;
            if s >= 1.0 {
                // The switch lies within the last bisection bracket of the step.
                self.evaluate_start(t + dt, y)?;
                break;
            }
            let piece = s * left;
            // The regime just past the switch is the bisection's upper end's, not the last
            // midpoint's.
            self.regime_start
                .entering(&self.regime_after, &mut self.entering);
            self.entries += u64::from(!self.entering.is_empty());
            *y = y0;
            if self.entering.is_empty()
                && self.regime_start.has_surface_change_in(&self.regime_after)
            {
                self.across_surface_change(t + done, s_lo * left, piece, y, &k0)?;
            } else {
                self.continued_piece(t + done, piece, y, &k0)?;
            }
            self.evaluate_start(t + done + piece, y)?;
            self.read_start();
            self.switches += 1;
            done += piece;
            left -= piece;
        }
        Ok(())
    }

    /// The RK4 step of `piece` from (t_a, y) with first stage `k0`, up to a located switch: the
    /// pairs of `entering` are held before their entry ([`GearTrain::continue_before_entry`]),
    /// since the piece ends just past it and its last stage would otherwise see the jump.
    fn continued_piece(&mut self, t_a: f64, piece: f64, y: &mut State, k0: &State) -> Result<()> {
        self.train.continue_before_entry(&self.entering);
        let stepped = self.rk.step_from(&mut self.train, t_a, piece, y, k0);
        self.train.continue_before_entry(&[]);
        self.evaluations += 3;
        stepped
    }

    /// The steps from (t_a, y) with first stage `k0` over a located change of surfaces, which
    /// lies between `before` and `past` from t_a: a step up to `before`, every stage of it on
    /// the near side, and one across the bisection bracket (2^−[`ENTRY_BISECTIONS`] of the
    /// step), whose error is at most that width times the jump. The force has no smooth
    /// continuation across (the contact's radius of curvature itself jumps), so the piece
    /// cannot end just past the change as at an entry.
    fn across_surface_change(
        &mut self,
        t_a: f64,
        before: f64,
        past: f64,
        y: &mut State,
        k0: &State,
    ) -> Result<()> {
        let k = if before > 0.0 {
            self.rk.step_from(&mut self.train, t_a, before, y, k0)?;
            self.evaluate_start(t_a + before, y)?;
            self.evaluations += 3;
            self.k1
        } else {
            *k0
        };
        self.rk
            .step_from(&mut self.train, t_a + before, past - before, y, &k)?;
        self.evaluations += 3;
        self.surface_changes += 1;
        Ok(())
    }

    /// Reads the regime of the train's forces, and keeps their contacts, as those of the start
    /// of the (rest of the) step.
    fn read_start(&mut self) {
        self.regime_start
            .read(self.train.forces(), self.guide_constants.band);
        self.start_contacts
            .clone_from(&self.train.forces().contacts);
    }

    /// Evaluates f(t, y) into `k1` (the first stage of the step from there).
    fn evaluate_start(&mut self, t: f64, y: &State) -> Result<()> {
        self.train.derivative(t, y, &mut self.k1)?;
        self.evaluations += 1;
        self.start = Some(*y);
        Ok(())
    }

    /// The fractions of the step [t_a, t_a + h] just taken between which its regime first
    /// differs from `regime_start`: a bracket on the step's Hermite interpolant
    /// `[y0, k0, y1, k1]`, at most 2^−[`KINK_BISECTIONS`] of the step wide, or
    /// 2^−[`ENTRY_BISECTIONS`] while the regime at its upper end differs by a jump
    /// ([`Regime::has_jump_in`]). That regime is left in `regime_after`. The points are those
    /// of a bisection, or where one pair's switch is ahead ([`guide`]), a little past the zero
    /// of its indicator; each narrows the bracket by the regime it finds there.
    fn locate(&mut self, t_a: f64, h: f64, [y0, k0, y1, k1]: [&State; 4]) -> Result<(f64, f64)> {
        let band = self.guide_constants.band;
        self.regime_after.clone_from(&self.regime_end);
        let mut bracket = Bracket::step();
        // The guide's samples and, at a relieved flank's jump, where it lies (learned from the
        // points on the involute's side to guide the next such jump).
        let mut track =
            Track::between(&self.regime_start, &self.regime_after, self.guide_constants);
        track.record(0.0, &self.start_contacts, false);
        track.record(1.0, &self.train.forces().contacts, true);
        // The bracket's own rule bounds the search to four times the bisection's evaluations;
        // the count is a backstop.
        for _ in 0..4 * ENTRY_BISECTIONS {
            let bisections = if self.regime_start.has_jump_in(&self.regime_after) {
                ENTRY_BISECTIONS
            } else {
                KINK_BISECTIONS
            };
            let tol = 0.5f64.powi(bisections as i32);
            let Some(trial) = bracket.trial(tol, track.samples()) else {
                break;
            };
            let y_trial = hermite(y0, k0, y1, k1, h, trial);
            self.train.evaluate(t_a + trial * h, &y_trial)?;
            self.evaluations += 1;
            self.regime_end.read(self.train.forces(), band);
            let past = self.regime_end != self.regime_start;
            if past && self.regime_end != self.regime_after {
                // Another switch lies ahead of the one guided to: guide to it afresh.
                self.regime_after.clone_from(&self.regime_end);
                track =
                    Track::between(&self.regime_start, &self.regime_after, self.guide_constants);
                track.record(0.0, &self.start_contacts, false);
            }
            bracket.narrow(trial, past);
            track.record(trial, &self.train.forces().contacts, past);
        }
        let Bracket { lo, hi, .. } = bracket;
        if let Some(([f, d], flank)) = track.learned(lo, hi) {
            self.guide_constants.surface_ends[f][d] = Some(flank);
        }
        Ok((lo, hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hermite_interpolant_of_a_cubic_is_the_cubic() {
        // y = t³ − 2t² + 0.5 t + 1 on [0.3, 0.3 + h]: a cubic is reproduced exactly.
        let f = |t: f64| t * t * t - 2.0 * t * t + 0.5 * t + 1.0;
        let df = |t: f64| 3.0 * t * t - 4.0 * t + 0.5;
        let (t0, h) = (0.3, 0.7);
        let one = |v: f64| {
            let mut s = State::default();
            s.y[3] = v;
            s
        };
        for s in [0.0, 0.25, 0.5, 0.9, 1.0] {
            let y = hermite(
                &one(f(t0)),
                &one(df(t0)),
                &one(f(t0 + h)),
                &one(df(t0 + h)),
                h,
                s,
            );
            assert!((y.y[3] - f(t0 + s * h)).abs() < 1e-14, "s {s}: {}", y.y[3]);
        }
    }

    #[test]
    fn friction_sides_are_the_bands_edges_and_the_sign_without_a_band() {
        assert_eq!(friction_side(0.02, 0.01), 1);
        assert_eq!(friction_side(0.01, 0.01), 0);
        assert_eq!(friction_side(-0.005, 0.01), 0);
        assert_eq!(friction_side(-0.0100001, 0.01), -1);
        assert_eq!(friction_side(1e-12, 0.0), 1);
        assert_eq!(friction_side(0.0, 0.0), 0);
    }
}
