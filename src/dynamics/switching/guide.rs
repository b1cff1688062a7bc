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
//! halve the bracket). A relieved flank's change of surfaces has no such quantity among the
//! forces (its contact jumps from the relieved involute onto the rounding) and is bisected.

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
}

/// What a guide needs of the train: the flank coordinates where the pinion's and the gear's
/// involutes end [m] (none for a flank with a profile modification: there the contact jumps
/// from the relieved involute onto the rounding, so its flank coordinate does not pass through
/// the end), the mesh damping d [N s/m] and the friction band's half-width v_ε [m/s] (none
/// without friction: then no friction side is read, [`Regime::read`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct GuideConstants {
    pub involute_ends: [Option<f64>; 2],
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
            (Some(b), Some(a)) if b.3 != a.3 => surface_change(b, a, k.involute_ends)?,
            (Some(b), Some(a)) => band_edge(b.4, a.4, k.band?),
            (None, None) => return None,
        };
        let key = one.0.or(one.1)?;
        Some(Self {
            pair: (key.0, key.1, key.2),
            indicator,
        })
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

/// A change between the involutes and a tip rounding: where the rounding's own involute ends.
fn surface_change(before: Loaded, after: Loaded, ends: [Option<f64>; 2]) -> Option<Indicator> {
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
        end: ends[usize::from(!pinion)]?,
        sign,
    })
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
pub(super) type Sample = (f64, f64);

/// The indicator's samples so far: the latest two on each side of the switch.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Samples {
    /// Before the switch (the regime of the step's start), latest first.
    before: [Option<Sample>; 2],
    /// Past it, latest first.
    past: [Option<Sample>; 2],
}

impl Samples {
    /// Records a value at `s` (none where the point has no value) on its side of the switch.
    pub(super) fn push(&mut self, s: f64, value: Option<f64>, past: bool) {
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
pub(super) fn next_trial(lo: f64, hi: f64, tol: f64, samples: &Samples, bisect: bool) -> f64 {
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
        involute_ends: [Some(0.02), Some(0.03)],
        damping: 100.0,
        band: Some(0.01),
    };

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
            involute_ends: [None, Some(0.03)],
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
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut samples = Samples::default();
        samples.push(0.0, Some(v(0.0)), false);
        samples.push(1.0, Some(v(1.0)), true);
        let mut trials = 0;
        while hi - lo > tol {
            let s = next_trial(lo, hi, tol, &samples, false);
            let past = s > root;
            samples.push(s, Some(v(s)), past);
            if past {
                hi = s
            } else {
                lo = s
            }
            trials += 1;
        }
        assert_eq!(trials, 2, "bracket [{lo}, {hi}]");
        assert!(lo < root && root < hi);
    }

    /// Trials of a search for the switch at `root` of an indicator `value` that has values only
    /// past the switch (an entry's force), from its value at the step's end.
    fn trials_one_sided(root: f64, value: impl Fn(f64) -> f64) -> usize {
        let tol = 2f64.powi(-12);
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut samples = Samples::default();
        samples.push(1.0, Some(value(1.0)), true);
        let (mut trials, mut misses) = (0, 0);
        while hi - lo > tol {
            let width = hi - lo;
            let s = next_trial(lo, hi, tol, &samples, misses >= 3);
            let past = s > root;
            samples.push(s, past.then(|| value(s)), past);
            if past {
                hi = s
            } else {
                lo = s
            }
            misses = if hi - lo > 0.5 * width { misses + 1 } else { 0 };
            trials += 1;
            assert!(trials <= 48, "no end");
        }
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
        let trials: Vec<usize> = (0..100)
            .map(|i| {
                let root = 0.005 + 0.0099 * f64::from(i);
                trials_one_sided(root, |s| {
                    let x = s - root;
                    760.0 * x * x / (x + 5e-4)
                })
            })
            .collect();
        let mean = trials.iter().sum::<usize>() as f64 / trials.len() as f64;
        let most = *trials.iter().max().unwrap();
        assert!(mean <= 6.0 && most <= 12, "mean {mean}, most {most} trials");
    }
}
