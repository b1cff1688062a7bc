//! Where inside a step a switch lies, guessed from a quantity that crosses zero there, so that
//! [`super::SwitchedRk4`]'s search needs a few evaluations where a bisection needs twelve.
//!
//! Every switch between two regimes that differ in one pair is the zero of a quantity that is
//! continuous across it and smooth on either side ([`Indicator`]): the elastic force F at an
//! entry, N = F + d Δv_n at an exit, the flank coordinate minus the involute's end at a change
//! of surfaces, the sliding velocity minus the band's edge at a friction switch. Secants through
//! its values at the evaluated points find that zero, and a point a little past it and one a
//! little before close the bracket: an FE run at 2000 rpm takes 3–6 evaluations per switch
//! where the bisection took 12 (6 at a kink), 503.8 instead of 545.5 evaluations per mesh
//! cycle. The indicator only proposes where to evaluate; which side of the switch a point lies
//! on is still decided by its regime, so the bracket is the bisection's, only narrowed faster
//! ([`next_trial`] falls back to the midpoint wherever a guess is missing or the guesses do not
//! halve the bracket). On a relieved flank the contact jumps between the relieved involute and
//! the rounding, short of the involute's end (~3.6 µm of flank coordinate for the tip-relief
//! preset), where no quantity among the forces crosses zero; but it jumps at nearly the same
//! flank coordinate in every mesh cycle, so the coordinate on the involute's side at the last
//! located jump ([`JumpWatch::learned`]) stands in for the end: the first jump of each kind is
//! bisected, the later ones guided.

use super::{pair_key, Loaded, Regime};
use crate::contact::ContactKind;
use crate::dynamics::equations::ContactForce;

/// The quantity that crosses zero at the one change between two regimes, signed to be positive
/// on the side of the later regime.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Indicator {
    /// A pair starts to carry load: its elastic force F rises from 0 (a value only where F > 0).
    Entry,
    /// A loaded pair lets go: −(F + d Δv_n), the normal force before its clamp at 0, with the
    /// mesh damping d [N s/m] (a value only where F > 0).
    Exit { damping: f64 },
    /// The contact passes the end of an involute onto the tip rounding there (`sign` +1) or
    /// back (−1): the flank coordinate of the pinion (`pinion`) or the gear less the
    /// coordinate `end` where its involute ends [m].
    FlankEnd { pinion: bool, end: f64, sign: f64 },
    /// The sliding velocity Δv_f crosses the friction band's edge at `edge` [m/s], upwards
    /// (`sign` +1) or downwards (−1).
    BandEdge { edge: f64, sign: f64 },
}

/// The indicator of the one pair whose regime changes between two regimes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Guide {
    /// Pinion tooth, gear tooth, back flank.
    pair: (i32, i32, bool),
    indicator: Indicator,
    /// For a jump on a profiled flank, the side of the change (true: past it) whose values
    /// count: the involute's. The flank coordinate jumps there, so the other side's values lie
    /// off the line that meets the learned end.
    one_side: Option<bool>,
}

/// What a guide needs of the train: for the pinion's and the gear's flank [0, 1], onto their
/// tip rounding and off it [0, 1], the flank coordinate where the contact leaves or reaches the
/// involute [m] (its end; on a flank with a profile modification the coordinate on the
/// involute's side at the last located jump, none before the first: [`JumpWatch::learned`]),
/// whether the flank carries a profile modification, the mesh damping d [N s/m] and the
/// friction band's half-width v_ε [m/s] (none without friction: then no friction side is read,
/// [`Regime::read`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct GuideConstants {
    pub surface_ends: [[Option<f64>; 2]; 2],
    pub profiled: [bool; 2],
    pub damping: f64,
    pub band: Option<f64>,
}

impl Guide {
    /// The guide between `before` and `after` where exactly one pair differs (it enters, it
    /// exits, its surfaces or its friction side change); `None` otherwise.
    pub(super) fn between(before: &Regime, after: &Regime, k: GuideConstants) -> Option<Self> {
        let find = |r: &Regime, key: (i32, i32, bool)| {
            r.loaded.iter().find(|l| pair_key(l) == key).copied()
        };
        let mut changed = before
            .loaded
            .iter()
            .map(|b| (Some(*b), find(after, pair_key(b))))
            .chain(
                after
                    .loaded
                    .iter()
                    .filter(|a| find(before, pair_key(a)).is_none())
                    .map(|a| (None, Some(*a))),
            )
            .filter(|(b, a)| b != a);
        let one = changed.next()?;
        if changed.next().is_some() {
            return None;
        }
        let indicator = match one {
            (None, Some(_)) => Indicator::Entry,
            (Some(_), None) => Indicator::Exit { damping: k.damping },
            (Some(b), Some(a)) if b.3 != a.3 => surface_change(b, a, k.surface_ends)?,
            (Some(b), Some(a)) => band_edge(b.4, a.4, k.band?),
            (None, None) => return None,
        };
        let key = one.0.or(one.1)?;
        let one_side = match indicator {
            Indicator::FlankEnd { pinion, sign, .. } if k.profiled[usize::from(!pinion)] => {
                Some(sign < 0.0)
            }
            _ => None,
        };
        Some(Self {
            pair: (key.0, key.1, key.2),
            indicator,
            one_side,
        })
    }

    /// The indicator's value in `contacts`, a state on the side `past` of the switch, where
    /// that state has one and its side counts.
    pub(super) fn sample(&self, contacts: &[ContactForce], past: bool) -> Option<f64> {
        if self.one_side.is_some_and(|side| side != past) {
            return None;
        }
        self.value(contacts)
    }

    /// The indicator's value in `contacts` (the forces at one state), if that state has one.
    pub(super) fn value(&self, contacts: &[ContactForce]) -> Option<f64> {
        let (p, g, back) = self.pair;
        let c = contacts.iter().find(|c| {
            c.contact.pinion_tooth == p && c.contact.gear_tooth == g && c.back_flank == back
        })?;
        let flanks = [c.contact.flank_pinion, c.contact.flank_gear];
        self.indicator.at(
            c.elastic_force,
            c.normal_velocity,
            flanks,
            c.sliding_velocity,
        )
    }
}

impl Indicator {
    /// The value at a contact with elastic force F = `force` [N], approach velocity Δv_n [m/s],
    /// flank coordinates (pinion, gear) [m] and sliding velocity Δv_f [m/s].
    fn at(self, force: f64, normal_velocity: f64, flanks: [f64; 2], sliding: f64) -> Option<f64> {
        match self {
            Indicator::Entry => (force > 0.0).then_some(force),
            Indicator::Exit { damping } => {
                (force > 0.0).then(|| -(force + damping * normal_velocity))
            }
            Indicator::FlankEnd { pinion, end, sign } => {
                Some(sign * (flanks[usize::from(!pinion)] - end))
            }
            Indicator::BandEdge { edge, sign } => Some(sign * (sliding - edge)),
        }
    }
}

/// A change between the involutes and a tip rounding: where the rounding's own involute ends
/// (or where the contact last jumped, [`GuideConstants::surface_ends`]).
fn surface_change(before: Loaded, after: Loaded, ends: [[Option<f64>; 2]; 2]) -> Option<Indicator> {
    const INVOLUTES: u8 = ContactKind::InvoluteInvolute as u8;
    const PINION_TIP: u8 = ContactKind::PinionTipOnGearFlank as u8;
    const GEAR_TIP: u8 = ContactKind::GearTipOnPinionFlank as u8;
    let (pinion, sign) = match (before.3, after.3) {
        (INVOLUTES, PINION_TIP) => (true, 1.0),
        (PINION_TIP, INVOLUTES) => (true, -1.0),
        (INVOLUTES, GEAR_TIP) => (false, 1.0),
        (GEAR_TIP, INVOLUTES) => (false, -1.0),
        _ => return None,
    };
    Some(Indicator::FlankEnd {
        pinion,
        end: ends[usize::from(!pinion)][usize::from(sign < 0.0)]?,
        sign,
    })
}

/// A change of surfaces on a flank with a profile modification, watched for where its contact
/// jumps ([`GuideConstants::surface_ends`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct JumpWatch {
    /// The index into [`GuideConstants::surface_ends`]: flank, direction.
    at: [usize; 2],
    /// The change's guide with its end at 0: sign × the raw flank coordinate, on the
    /// involute's side only ([`Guide::sample`]).
    raw: Guide,
    /// The latest two points on the involute's side: fraction of the step, flank coordinate.
    points: [Option<Sample>; 2],
}

impl JumpWatch {
    /// The watch of the change between `before` and `after` where it is one pair's change of
    /// surfaces on a profiled flank; None otherwise.
    pub(super) fn between(before: &Regime, after: &Regime, k: GuideConstants) -> Option<Self> {
        let free = GuideConstants {
            surface_ends: [[Some(0.0); 2]; 2],
            ..k
        };
        let raw = Guide::between(before, after, free)?;
        match raw.indicator {
            Indicator::FlankEnd { pinion, sign, .. } if k.profiled[usize::from(!pinion)] => {
                Some(Self {
                    at: [usize::from(!pinion), usize::from(sign < 0.0)],
                    raw,
                    points: [None; 2],
                })
            }
            _ => None,
        }
    }

    /// Records the pair's flank coordinate in `contacts`, the state at the fraction `s` of the
    /// step on the side `past` of the change, where that is the involute's side.
    pub(super) fn record(&mut self, s: f64, contacts: &[ContactForce], past: bool) {
        let Indicator::FlankEnd { sign, .. } = self.raw.indicator else {
            return;
        };
        if let Some(v) = self.raw.sample(contacts, past) {
            self.points = [Some((s, sign * v)), self.points[0]];
        }
    }

    /// The flank coordinate [m] of the jump inside the located bracket [`lo`, `hi`]: the line
    /// through the latest two points on the involute's side at the bracket's middle (the
    /// latest point alone where there is one), so that the next search's guess, a little past
    /// the zero of the flank coordinate less this, lies as often on either side of the jump.
    pub(super) fn learned(&self, lo: f64, hi: f64) -> Option<f64> {
        let mid = 0.5 * (lo + hi);
        match self.points {
            [Some((s1, f1)), Some((s0, f0))] if s1 != s0 => {
                Some(f1 + (f1 - f0) / (s1 - s0) * (mid - s1))
            }
            [Some((_, f1)), _] => Some(f1),
            _ => None,
        }
    }
}

/// What a search for one switch keeps: the guide to it with its samples so far, and the watch
/// of a relieved flank's jump ([`JumpWatch`]), where the switch has them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Track {
    guide: Option<Guide>,
    samples: Samples,
    watch: Option<JumpWatch>,
}

impl Track {
    /// The track of the switch between `before` and `after`, without samples yet.
    pub(super) fn between(before: &Regime, after: &Regime, k: GuideConstants) -> Self {
        Self {
            guide: Guide::between(before, after, k),
            samples: Samples::default(),
            watch: JumpWatch::between(before, after, k),
        }
    }

    /// Records the forces' `contacts` at the fraction `s` of the step, on the side `past` of
    /// the switch.
    pub(super) fn record(&mut self, s: f64, contacts: &[ContactForce], past: bool) {
        if let Some(g) = self.guide {
            self.samples.push(s, g.sample(contacts, past), past);
        }
        if let Some(w) = &mut self.watch {
            w.record(s, contacts, past);
        }
    }

    pub(super) fn samples(&self) -> &Samples {
        &self.samples
    }

    /// For a located jump inside [`lo`, `hi`]: where [`GuideConstants::surface_ends`] keeps it,
    /// and its flank coordinate ([`JumpWatch::learned`]).
    pub(super) fn learned(&self, lo: f64, hi: f64) -> Option<([usize; 2], f64)> {
        let w = self.watch?;
        Some((w.at, w.learned(lo, hi)?))
    }
}

/// A change of friction side from `before` to `after` (−1, 0, +1; the band |Δv_f| ≤ `band`):
/// the edge crossed first.
fn band_edge(before: i8, after: i8, band: f64) -> Indicator {
    let upwards = after > before;
    let edge = match (before, upwards) {
        (-1, _) => -band,
        (1, _) => band,
        (_, true) => band,
        (_, false) => -band,
    };
    Indicator::BandEdge {
        edge,
        sign: if upwards { 1.0 } else { -1.0 },
    }
}

/// One evaluated point of the search: its fraction of the step and the indicator's value.
pub(crate) type Sample = (f64, f64);

/// The indicator's samples so far: the latest two on each side of the switch.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Samples {
    /// Before the switch (the regime of the step's start), latest first.
    before: [Option<Sample>; 2],
    /// Past it, latest first.
    past: [Option<Sample>; 2],
}

impl Samples {
    /// Records a value at `s` (none where the point has no value) on its side of the switch.
    pub(crate) fn push(&mut self, s: f64, value: Option<f64>, past: bool) {
        let Some(v) = value else { return };
        let side = if past {
            &mut self.past
        } else {
            &mut self.before
        };
        *side = [Some((s, v)), side[0]];
    }

    /// Where the indicator is zero: on the line through the latest two samples of one side,
    /// of the side where it is steeper if both have two (the indicator may bend sharply at
    /// the switch: on a tip rounding the flank coordinate moves far more slowly than on the
    /// involute, so a secant across the switch would land near the slow side); else on the
    /// secant through the latest sample on each side, where their values have the signs of
    /// their sides.
    fn zero(&self) -> Option<f64> {
        let line = |(s0, v0): Sample, (s1, v1): Sample| {
            let slope = (v1 - v0) / (s1 - s0);
            (slope.is_finite() && slope != 0.0).then(|| (s0 - v0 / slope, slope.abs()))
        };
        let one_sided = |side: [Option<Sample>; 2], sign: f64| match side {
            [Some(a), Some(b)] if sign * a.1 > 0.0 && sign * b.1 > 0.0 => line(a, b),
            _ => None,
        };
        match (one_sided(self.before, -1.0), one_sided(self.past, 1.0)) {
            (Some((zb, slope_b)), Some((zp, slope_p))) => {
                Some(if slope_b >= slope_p { zb } else { zp })
            }
            (Some((z, _)), None) | (None, Some((z, _))) => Some(z),
            (None, None) => match (self.before[0], self.past[0]) {
                (Some(b), Some(p)) if b.1 < 0.0 && p.1 > 0.0 => line(b, p).map(|(z, _)| z),
                _ => None,
            },
        }
    }
}

/// The next point of a search for a switch inside the bracket [`lo`, `hi`] (fractions of the
/// step) that ends when the bracket is at most `tol` wide: a little past the indicator's zero
/// towards the farther end of the bracket (0.4 `tol`), so that a good guess and one more point
/// close the bracket. A zero outside the bracket (a one-sided line that missed the bend at the
/// switch) says the switch lies close to the nearer end: the point is then the geometric mean
/// of `tol` and the bracket's width away from that end, which takes the width to that mean
/// where the guess holds. The midpoint where there is no guess or `bisect` (the caller's: the
/// guesses have failed to halve the bracket).
fn next_trial(lo: f64, hi: f64, tol: f64, samples: &Samples, bisect: bool) -> f64 {
    let width = hi - lo;
    let mid = 0.5 * (lo + hi);
    let zero = match samples.zero() {
        Some(z) if !bisect => z,
        _ => return mid,
    };
    let trial = if zero <= lo {
        lo + (tol * width).sqrt()
    } else if zero >= hi {
        hi - (tol * width).sqrt()
    } else {
        let towards = if hi - zero > zero - lo { 1.0 } else { -1.0 };
        zero + towards * 0.4 * tol
    };
    // Keep the trial strictly inside, where it narrows the bracket.
    let margin = 0.05 * tol.min(width);
    trial.clamp(lo + margin, hi - margin)
}

/// A bracket [`lo`, `hi`] of a step's fractions about a switch, narrowed at the points of
/// [`next_trial`] by the side of the switch each lies on. Three points in a row that do not
/// halve it are followed by a midpoint, so a search ends within four times the bisection's
/// evaluations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bracket {
    pub(crate) lo: f64,
    pub(crate) hi: f64,
    misses: u32,
}

impl Bracket {
    /// The whole step.
    pub(crate) fn step() -> Self {
        Bracket {
            lo: 0.0,
            hi: 1.0,
            misses: 0,
        }
    }

    /// The next point to evaluate; none once the bracket is at most `tol` wide, or so narrow
    /// that no point lies strictly inside (the rounding of the fractions).
    pub(crate) fn trial(&self, tol: f64, samples: &Samples) -> Option<f64> {
        let (lo, hi) = (self.lo, self.hi);
        if hi - lo <= tol {
            return None;
        }
        let trial = next_trial(lo, hi, tol, samples, self.misses >= 3);
        (trial > lo && trial < hi).then_some(trial)
    }

    /// Narrows the bracket by the point at `s`, past the switch or before it.
    pub(crate) fn narrow(&mut self, s: f64, past: bool) {
        let width = self.hi - self.lo;
        if past {
            self.hi = s;
        } else {
            self.lo = s;
        }
        self.misses = if self.hi - self.lo > 0.5 * width {
            self.misses + 1
        } else {
            0
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A regime of the given loaded pairs.
    fn regime(loaded: &[Loaded]) -> Regime {
        Regime {
            loaded: loaded.to_vec(),
        }
    }

    const K: GuideConstants = GuideConstants {
        surface_ends: [[Some(0.02); 2], [Some(0.03); 2]],
        profiled: [false; 2],
        damping: 100.0,
        band: Some(0.01),
    };

    /// The forces of one pair (pinion tooth 0, gear tooth 0, working flanks) at flank
    /// coordinates `flanks` [m].
    fn at_flanks(flanks: [f64; 2]) -> Vec<ContactForce> {
        let contact = crate::contact::Contact {
            pinion_tooth: 0,
            gear_tooth: 0,
            kind: ContactKind::InvoluteInvolute,
            overlap: 1e-6,
            normal_angle: 0.35,
            tau: 0.0,
            center_distance: 0.15,
            lever_arm_normal_pinion: 0.04,
            lever_arm_normal_gear: 0.06,
            lever_arm_friction_pinion: 0.01,
            lever_arm_friction_gear: 0.01,
            point_pinion: [0.0; 2],
            point_gear: [0.0; 2],
            normal: [0.0, 1.0],
            flank_pinion: flanks[0],
            flank_gear: flanks[1],
            curvature_radius_pinion: 0.01,
            curvature_radius_gear: 0.02,
        };
        vec![ContactForce {
            contact,
            elastic_force: 1e3,
            normal_force: 1e3,
            friction_force: 50.0,
            normal_velocity: 0.0,
            sliding_velocity: 1.0,
            back_flank: false,
        }]
    }

    #[test]
    fn a_jump_on_a_profiled_flank_is_watched_on_its_involute_side() {
        let inv = ContactKind::InvoluteInvolute as u8;
        let pinion_tip = (0, 0, false, ContactKind::PinionTipOnGearFlank as u8, 1);
        let gear_tip = (0, 0, false, ContactKind::GearTipOnPinionFlank as u8, 1);
        let involutes = regime(&[(0, 0, false, inv, 1)]);
        let profiled = GuideConstants {
            profiled: [true, true],
            surface_ends: [[None; 2]; 2],
            ..K
        };
        // Onto the pinion's rounding: the involute before the change, the flank coordinate
        // moving 1 mm per step; the line through the latest two points, at the bracket's middle.
        let mut onto = JumpWatch::between(&involutes, &regime(&[pinion_tip]), profiled).unwrap();
        assert_eq!(onto.at, [0, 0]);
        onto.record(0.0, &at_flanks([0.020, 0.028]), false);
        onto.record(0.5, &at_flanks([0.0205, 0.028]), false);
        onto.record(0.75, &at_flanks([0.03, 0.028]), true);
        assert_eq!(onto.learned(0.5, 0.75), Some(0.020625));
        // Off the gear's rounding: the involute past it; one point only.
        let mut off = JumpWatch::between(&regime(&[gear_tip]), &involutes, profiled).unwrap();
        assert_eq!(off.at, [1, 1]);
        off.record(0.2, &at_flanks([0.02, 0.031]), false);
        assert_eq!(off.learned(0.0, 1.0), None);
        off.record(0.6, &at_flanks([0.02, 0.028]), true);
        assert_eq!(off.learned(0.2, 0.6), Some(0.028));
        // No watch on an unmodified flank, nor for another change; no guide before a jump
        // has been located, one to the learned place after.
        let unprofiled = GuideConstants {
            profiled: [false, true],
            ..profiled
        };
        assert_eq!(
            JumpWatch::between(&involutes, &regime(&[pinion_tip]), unprofiled),
            None
        );
        let entry = regime(&[(0, 0, false, inv, 1), (1, 1, false, inv, 1)]);
        assert_eq!(JumpWatch::between(&involutes, &entry, profiled), None);
        assert_eq!(
            Guide::between(&involutes, &regime(&[pinion_tip]), profiled),
            None
        );
        let learned = GuideConstants {
            surface_ends: [[Some(0.0205), None], [None; 2]],
            ..profiled
        };
        let guide = Guide::between(&involutes, &regime(&[pinion_tip]), learned).unwrap();
        assert_eq!(
            guide.indicator,
            Indicator::FlankEnd {
                pinion: true,
                end: 0.0205,
                sign: 1.0
            }
        );
    }

    #[test]
    fn a_jump_guided_to_where_the_last_one_was_is_found_in_fewer_trials_than_the_bisection() {
        // The contact on the relieved involute moves at a flank rate of 100 µm per step towards
        // the jump at s_j, then sits on the rounding past the involute's end (3.6 µm beyond s_j)
        // moving ten times slower. The learned end lies 2 nm off s_j (consecutive jumps of a
        // tip-relief run at 2000 rpm: under 1 nm apart, where the bracket is 24 nm of flank
        // coordinate wide). Over 100 positions of the jump in the step the search takes a mean
        // of at most 6 trials, where the bisection takes 12 (2^-12 of the step), and never more
        // than 16; with the learned end 10 nm off it could not (a mean above 10).
        let (s_j, rate) = (8.5e-3, 1e-4);
        let mean_trials = |learned: f64| {
            let k = GuideConstants {
                surface_ends: [[Some(learned), None], [None; 2]],
                profiled: [true, false],
                ..K
            };
            let involutes = regime(&[(0, 0, false, ContactKind::InvoluteInvolute as u8, 1)]);
            let tip = regime(&[(0, 0, false, ContactKind::PinionTipOnGearFlank as u8, 1)]);
            let guide = Guide::between(&involutes, &tip, k).unwrap();
            let mut total = 0;
            for i in 0..100 {
                let root = 0.005 + 0.99 * f64::from(i) / 100.0;
                let flank = |s: f64| {
                    if s < root {
                        s_j - rate * (root - s)
                    } else {
                        s_j + 3.6e-6 + 0.1 * rate * (s - root)
                    }
                };
                let value = |s: f64, past: bool| guide.sample(&at_flanks([flank(s), 0.03]), past);
                let (trials, lo, hi) = search(|s| s >= root, value);
                assert!(lo < root && root <= hi);
                assert!(trials <= 16, "root {root}: {trials} trials");
                total += trials;
            }
            f64::from(total) / 100.0
        };
        let (near, far) = (mean_trials(s_j + 2e-9), mean_trials(s_j + 1e-8));
        eprintln!("mean trials: {near} with the end 2 nm off, {far} with 10 nm");
        assert!(near <= 6.0 && far > 10.0, "{near}, {far}");
    }

    #[test]
    fn one_change_gives_its_indicator_and_two_give_none() {
        let inv = ContactKind::InvoluteInvolute as u8;
        let tip = ContactKind::PinionTipOnGearFlank as u8;
        let a = (0, 0, false, inv, 1);
        let b = (1, 1, false, inv, -1);
        let entry = Guide::between(&regime(&[a]), &regime(&[a, b]), K).unwrap();
        assert_eq!(entry.indicator, Indicator::Entry);
        assert_eq!(entry.pair, (1, 1, false));
        let exit = Guide::between(&regime(&[a, b]), &regime(&[b]), K).unwrap();
        assert_eq!(exit.indicator, Indicator::Exit { damping: 100.0 });
        assert_eq!(exit.pair, (0, 0, false));
        let change = Guide::between(&regime(&[a]), &regime(&[(0, 0, false, tip, 1)]), K);
        assert_eq!(
            change.unwrap().indicator,
            Indicator::FlankEnd {
                pinion: true,
                end: 0.02,
                sign: 1.0
            }
        );
        let band = Guide::between(&regime(&[a]), &regime(&[(0, 0, false, inv, 0)]), K);
        assert_eq!(
            band.unwrap().indicator,
            Indicator::BandEdge {
                edge: 0.01,
                sign: -1.0
            }
        );
        assert_eq!(Guide::between(&regime(&[a]), &regime(&[b]), K), None);
        let relieved = GuideConstants {
            surface_ends: [[None; 2], [Some(0.03); 2]],
            profiled: [true, false],
            ..K
        };
        let tip_change = regime(&[(0, 0, false, tip, 1)]);
        assert_eq!(Guide::between(&regime(&[a]), &tip_change, relieved), None);
    }

    #[test]
    fn the_band_edge_crossed_first_is_the_one_next_to_the_start_side() {
        for (before, after, edge) in [
            (-1, 0, -0.01),
            (0, 1, 0.01),
            (1, 0, 0.01),
            (0, -1, -0.01),
            (-1, 1, -0.01),
            (1, -1, 0.01),
        ] {
            let Indicator::BandEdge { edge: e, sign } = band_edge(before, after, 0.01) else {
                panic!("not a band edge");
            };
            assert_eq!(e, edge, "{before} -> {after}");
            // Negative on the start's side of the edge, positive on the later side.
            let ind = Indicator::BandEdge { edge: e, sign };
            let at = |v: f64| ind.at(1.0, 0.0, [0.0; 2], v).unwrap();
            let (start_side, later_side) = if after > before {
                (edge - 1e-3, edge + 1e-3)
            } else {
                (edge + 1e-3, edge - 1e-3)
            };
            assert!(
                at(start_side) < 0.0 && at(later_side) > 0.0,
                "{before} -> {after}"
            );
        }
    }

    #[test]
    fn a_linear_indicator_is_closed_in_two_trials() {
        // Indicator v(s) = 3 (s − 0.3172), the switch at its zero; bracket closed to 2^−12.
        let root = 0.3172;
        let v = |s: f64| 3.0 * (s - root);
        let tol = 2f64.powi(-12);
        let mut bracket = Bracket::step();
        let mut samples = Samples::default();
        samples.push(0.0, Some(v(0.0)), false);
        samples.push(1.0, Some(v(1.0)), true);
        let mut trials = 0;
        while let Some(s) = bracket.trial(tol, &samples) {
            let past = s > root;
            samples.push(s, Some(v(s)), past);
            bracket.narrow(s, past);
            trials += 1;
        }
        let Bracket { lo, hi, .. } = bracket;
        assert_eq!(trials, 2, "bracket [{lo}, {hi}]");
        assert!(lo < root && root < hi);
    }

    /// A search, as [`super::super::SwitchedRk4`]'s, to 2^−12 of the step for a switch where
    /// `past` says a point lies past it, with the indicator's `value` at a point on a side (from
    /// the step's two ends): its trials and its bracket.
    fn search(
        past: impl Fn(f64) -> bool,
        value: impl Fn(f64, bool) -> Option<f64>,
    ) -> (u32, f64, f64) {
        let tol = 2f64.powi(-12);
        let mut bracket = Bracket::step();
        let mut samples = Samples::default();
        samples.push(0.0, value(0.0, false), false);
        samples.push(1.0, value(1.0, true), true);
        let mut trials = 0;
        while let Some(s) = bracket.trial(tol, &samples) {
            let side = past(s);
            samples.push(s, value(s, side), side);
            bracket.narrow(s, side);
            trials += 1;
            assert!(trials <= 48, "no end");
        }
        (trials, bracket.lo, bracket.hi)
    }

    /// Trials of a search for the switch at `root` of an indicator `value` that has values only
    /// past the switch (an entry's force), from its value at the step's end.
    fn trials_one_sided(root: f64, value: impl Fn(f64) -> f64) -> u32 {
        let (trials, lo, hi) = search(|s| s > root, |s, past| past.then(|| value(s)));
        assert!(lo <= root && root < hi);
        trials
    }

    #[test]
    fn an_entry_force_bent_at_its_start_is_found_in_half_the_bisections() {
        // An entering pair's force rises linearly but for the first few 1e-4 of the step past
        // its entry, where the Hertz term bends it: F = c x² / (x + ε), x the fraction of the
        // step past the entry, fits the FE run at 2000 rpm (c = 760 N, ε = 5e-4: 1.1 N at
        // x = 0.0018 and 0.018 N at x = 1.2e-4, where the run has 1.19 N and 0.019 N).
        // Bisection takes 12 trials for 2^−12.
        let trials: Vec<u32> = (0..100)
            .map(|i| {
                let root = 0.005 + 0.0099 * f64::from(i);
                trials_one_sided(root, |s| {
                    let x = s - root;
                    760.0 * x * x / (x + 5e-4)
                })
            })
            .collect();
        let mean = trials.iter().sum::<u32>() as f64 / trials.len() as f64;
        let most = *trials.iter().max().unwrap();
        assert!(mean <= 6.0 && most <= 12, "mean {mean}, most {most} trials");
    }
}
