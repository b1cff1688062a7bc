//! A gear's profile modifications and deviations evaluated on its tooth ([`FlankModifier`]):
//! the data ([`FlankModification`] and its parts) live in [`crate::params::modification`], which
//! says what is modelled, with its signs and units; they are re-exported here.

pub use crate::params::modification::*;

/// A gear's modification evaluated on its tooth: the landmarks of the reliefs on the flank and
/// the per-tooth turns and offsets. Built by the contact search for each gear.
#[derive(Debug, Clone, PartialEq)]
pub struct FlankModifier {
    pub modification: FlankModification,
    /// Roll lengths [m]: start of the active profile ρ_s, start of the tip rounding ρ_e.
    pub active_start_roll_length: f64,
    pub involute_end_roll_length: f64,
    /// Base radius g [m] (flank coordinate s ↔ roll length ρ = √(2 g s)).
    base_radius: f64,
    /// Largest minus smallest profile removal over the flank [m] (0 without a profile
    /// modification): bounds how far the contact can move from the involute contact.
    pub profile_range: f64,
    /// Smallest profile removal over the flank [m] (0 without a profile modification): exact
    /// for reliefs, else the smallest sampled value.
    pub profile_lowest: f64,
    /// Turn of each tooth from its pitch deviation, F_p,k / r [rad] (empty: none).
    pub tooth_turns: Vec<f64>,
    /// Flank offset of each tooth [m] (empty: none).
    pub tooth_offsets: Vec<f64>,
    /// [`Self::breaks`], computed once.
    break_rolls: [f64; 3],
    /// The tip and root reliefs with their starts: the roll lengths where their depths are
    /// zero (ρ_e − L_a, rising into the tip relief; ρ_s + L_f, falling into the root relief).
    tip: (ReliefPolynomial, f64),
    root: (ReliefPolynomial, f64),
}

/// A relief's removal as a polynomial in the depth d into it [m]: c d (linear, c = C/L) or
/// c d² (parabolic, c = C/L²); none without amount or length. Its jet needs no division.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ReliefPolynomial {
    c: f64,
    parabolic: bool,
    removes: bool,
}

impl ReliefPolynomial {
    fn new(r: &Relief) -> Self {
        let l = r.roll_length;
        let parabolic = r.shape == ReliefShape::Parabolic;
        ReliefPolynomial {
            c: if parabolic {
                r.amount / (l * l)
            } else {
                r.amount / l
            },
            parabolic,
            removes: removes(r),
        }
    }

    /// The removal and its first two derivatives in the depth.
    #[inline]
    fn jet(&self, depth: f64) -> [f64; 3] {
        if !self.removes || depth <= 0.0 {
            return [0.0; 3];
        }
        let c = self.c;
        if self.parabolic {
            [c * depth * depth, 2.0 * c * depth, 2.0 * c]
        } else {
            [c * depth, c, 0.0]
        }
    }
}

impl FlankModifier {
    /// Evaluates `modification` on a flank with the given landmarks: active-profile start ρ_s,
    /// involute end ρ_e, form point ρ_F [m], base radius g and reference radius r [m].
    pub fn new(
        modification: &FlankModification,
        active_start: f64,
        involute_end: f64,
        form: f64,
        base_radius: f64,
        reference_radius: f64,
    ) -> Self {
        let f = modification.pitch_deviations.as_slice();
        let tooth_turns = if f.iter().all(|v| *v == 0.0) {
            Vec::new()
        } else {
            let mean = f.iter().sum::<f64>() / f.len() as f64;
            let mut acc = 0.0;
            let mut turns = Vec::with_capacity(f.len());
            for (k, v) in f.iter().enumerate() {
                if k > 0 {
                    acc += v - mean;
                }
                turns.push(acc / reference_radius);
            }
            turns
        };
        let offsets = modification.flank_offsets.as_slice();
        let tooth_offsets = if offsets.iter().all(|v| *v == 0.0) {
            Vec::new()
        } else {
            offsets.to_vec()
        };
        let mut out = Self {
            modification: *modification,
            active_start_roll_length: active_start,
            involute_end_roll_length: involute_end,
            base_radius,
            profile_range: 0.0,
            profile_lowest: 0.0,
            tooth_turns,
            tooth_offsets,
            break_rolls: [f64::NAN; 3],
            tip: (
                ReliefPolynomial::new(&modification.tip_relief),
                involute_end - modification.tip_relief.roll_length,
            ),
            root: (
                ReliefPolynomial::new(&modification.root_relief),
                active_start + modification.root_relief.roll_length,
            ),
        };
        out.break_rolls = out.compute_breaks();
        if modification.has_profile() {
            let (lo, hi) = out.relief_extremes(form).unwrap_or_else(|| {
                // The removal over the flank, sampled finely enough for its extremes (reliefs
                // are monotone on their pieces; the measured profile's extremes lie at its
                // samples).
                let n = 2000;
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                let mut visit = |rho: f64| {
                    let v = out.profile_removal(rho);
                    lo = lo.min(v);
                    hi = hi.max(v);
                };
                for i in 0..=n {
                    visit(form + (involute_end - form) * i as f64 / n as f64);
                }
                let (x, _) = modification.measured_profile.samples();
                for &rho in x.iter().filter(|r| (form..=involute_end).contains(*r)) {
                    visit(rho);
                }
                (lo, hi)
            });
            out.profile_range = hi - lo;
            out.profile_lowest = lo;
        }
        out
    }

    /// The smallest and largest relief removal over [form, ρ_e] without sampling, where they
    /// lie at known places: with no measured profile, the tip relief's removal does not fall
    /// and the root relief's does not rise as ρ rises (each zero outside its relief), so where
    /// the reliefs do not overlap (the root relief ends below the tip relief's start) or both
    /// are linear (their sum is linear where they overlap) the removal is monotone between
    /// the form point, the reliefs' starts and ρ_e, and its extremes are among its values
    /// there (the end point also as the sampling writes it, so that the range is the sampled
    /// one wherever that is exact). None otherwise (a measured profile, overlapping reliefs
    /// of which one is parabolic).
    fn relief_extremes(&self, form: f64) -> Option<(f64, f64)> {
        let m = &self.modification;
        let rho_e = self.involute_end_roll_length;
        let [tip_start, _, root_start] = self.compute_breaks();
        let overlap = tip_start < root_start;
        let linear =
            m.tip_relief.shape == ReliefShape::Linear && m.root_relief.shape == ReliefShape::Linear;
        if !m.measured_profile.is_empty() || (overlap && !linear) {
            return None;
        }
        let n = 2000;
        let end_as_sampled = form + (rho_e - form) * n as f64 / n as f64;
        let candidates = [form, end_as_sampled, rho_e, tip_start, root_start];
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for rho in candidates.into_iter().filter(|r| !r.is_nan()) {
            let v = self.profile_removal(rho.clamp(form, rho_e));
            lo = lo.min(v);
            hi = hi.max(v);
        }
        Some((lo, hi))
    }

    /// Profile removal Δ(ρ) [m] at roll length ρ: reliefs plus the measured deviation; on the tip
    /// rounding (ρ > ρ_e) the value at ρ_e.
    pub fn profile_removal(&self, rho: f64) -> f64 {
        let m = &self.modification;
        let rho = rho.min(self.involute_end_roll_length);
        let mut v = self.tip.0.jet(rho - self.tip.1)[0] + self.root.0.jet(self.root.1 - rho)[0];
        if !m.measured_profile.is_empty() {
            v += m.measured_profile.deviation_at(rho);
        }
        v
    }

    /// Slope dΔ/dρ of the reliefs' removal at roll length ρ [m/m] (0 on the tip rounding,
    /// ρ > ρ_e, where the removal is held; the slope above ρ at a relief's start). The measured
    /// profile is not included.
    pub fn relief_slope(&self, rho: f64) -> f64 {
        let m = &self.modification;
        let rho_e = self.involute_end_roll_length;
        if rho > rho_e {
            return 0.0;
        }
        let slope = |r: &Relief, depth: f64| {
            if !removes(r) || depth < 0.0 {
                return 0.0;
            }
            match r.shape {
                ReliefShape::Linear => r.amount / r.roll_length,
                ReliefShape::Parabolic => 2.0 * r.amount * depth / (r.roll_length * r.roll_length),
            }
        };
        let (tip, root) = (&m.tip_relief, &m.root_relief);
        slope(tip, rho - (rho_e - tip.roll_length))
            - slope(root, self.active_start_roll_length + root.roll_length - rho)
    }

    /// The reliefs' removal Δ(ρ) [m] with its first and second derivatives in the roll length
    /// ρ [m/m, 1/m] (the measured profile is not included): linear C t (slope C/L), parabolic
    /// C t² (slope 2C t/L, curvature 2C/L²), t the depth into the relief over its length; on
    /// the tip rounding (ρ > ρ_e) the value at ρ_e, slope and curvature 0. At a relief's start
    /// the side outside the relief. The value is [`Self::profile_removal`]'s, bit for bit.
    #[inline]
    pub fn relief_jet(&self, rho: f64) -> [f64; 3] {
        let m = &self.modification;
        let rho_e = self.involute_end_roll_length;
        let held = rho > rho_e;
        let rho = rho.min(rho_e);
        let t = self.tip.0.jet(rho - self.tip.1);
        // The root relief's depth falls as ρ rises: its slope changes sign, its curvature not.
        let r = self.root.0.jet(self.root.1 - rho);
        let mut value = t[0] + r[0];
        if !m.measured_profile.is_empty() {
            value += m.measured_profile.deviation_at(rho);
        }
        if held {
            [value, 0.0, 0.0]
        } else {
            [value, t[1] - r[1], t[2] + r[2]]
        }
    }

    /// Profile removal at flank coordinate s [m] (involute: ρ = √(2 g s); rounding: its start).
    pub fn removal_at_flank(&self, s: f64) -> f64 {
        self.profile_removal((2.0 * self.base_radius * s.max(0.0)).sqrt())
    }

    /// Roll lengths [m] where the profile removal's slope or curvature jumps: the start of a
    /// tip relief ρ_e − L_a, the involute's end ρ_e under a tip relief (the removal is held
    /// beyond it), the start of a root relief ρ_s + L_f. NaN where there is none. A measured
    /// profile's samples are not listed (see [`Self::flat_over`]).
    #[inline]
    pub fn breaks(&self) -> [f64; 3] {
        self.break_rolls
    }

    fn compute_breaks(&self) -> [f64; 3] {
        let m = &self.modification;
        let (tip, root) = (&m.tip_relief, &m.root_relief);
        let rho_e = self.involute_end_roll_length;
        let (tip_start, tip_end) = if removes(tip) {
            (rho_e - tip.roll_length, rho_e)
        } else {
            (f64::NAN, f64::NAN)
        };
        let root_start = if removes(root) {
            self.active_start_roll_length + root.roll_length
        } else {
            f64::NAN
        };
        [tip_start, tip_end, root_start]
    }

    /// The profile removal [m] where it is one and the same over the whole roll-length interval
    /// [lo, hi] [m] (no relief reaches into it, or all of it lies on the tip rounding), else
    /// None; always None with a measured profile.
    #[inline]
    pub fn flat_over(&self, lo: f64, hi: f64) -> Option<f64> {
        let m = &self.modification;
        if !m.measured_profile.is_empty() || lo.partial_cmp(&hi).is_none_or(|o| o.is_gt()) {
            return None;
        }
        let rho_e = self.involute_end_roll_length;
        let (lo, hi) = (lo.min(rho_e), hi.min(rho_e));
        let (tip, root) = (&m.tip_relief, &m.root_relief);
        let tip_flat = !removes(tip) || hi <= rho_e - tip.roll_length || lo >= rho_e;
        let root_flat = !removes(root) || lo >= self.active_start_roll_length + root.roll_length;
        (tip_flat && root_flat).then(|| self.profile_removal(lo))
    }

    /// Whether roll length ρ [m] lies strictly between the reliefs (past the root relief's start,
    /// before the tip relief's), no relief amount is negative and no measured profile is present:
    /// then the profile removal is zero there and nowhere below zero, its smallest value.
    #[inline]
    pub fn unrelieved_at(&self, rho: f64) -> bool {
        let m = &self.modification;
        let (tip, root) = (&m.tip_relief, &m.root_relief);
        // The breaks are NaN where a relief removes nothing.
        let [tip_start, _, root_start] = self.break_rolls;
        let below_tip = tip_start.is_nan() || rho < tip_start;
        let above_root = root_start.is_nan() || rho > root_start;
        m.measured_profile.is_empty()
            && tip.amount >= 0.0
            && root.amount >= 0.0
            && below_tip
            && above_root
    }

    /// A lower bound of the profile removal [m] over the roll lengths [lo, hi] [m]: the tip
    /// relief's removal does not fall as ρ rises (held on the rounding), the root relief's does
    /// not rise, so their sum is at least the tip relief's at lo plus the root relief's at hi.
    /// None with a measured profile or a negative relief amount (not monotone).
    #[inline]
    pub fn lowest_over(&self, lo: f64, hi: f64) -> Option<f64> {
        let m = &self.modification;
        let (tip, root) = (&m.tip_relief, &m.root_relief);
        if !m.measured_profile.is_empty() || tip.amount < 0.0 || root.amount < 0.0 {
            return None;
        }
        let rho_e = self.involute_end_roll_length;
        let (lo, hi) = (lo.min(rho_e), hi.min(rho_e));
        Some(
            tip.removal(lo - (rho_e - tip.roll_length))
                + root.removal(self.active_start_roll_length + root.roll_length - hi),
        )
    }

    /// Turn of physical tooth `k` from the accumulated pitch deviation [rad].
    pub fn tooth_turn(&self, k: i32) -> f64 {
        self.tooth_turns.get(k as usize).copied().unwrap_or(0.0)
    }

    /// Flank offset of physical tooth `k` [m].
    pub fn tooth_offset(&self, k: i32) -> f64 {
        self.tooth_offsets.get(k as usize).copied().unwrap_or(0.0)
    }

    /// Eccentricity of the tooth ring in the gear's local frame [m].
    pub fn eccentricity_local(&self) -> [f64; 2] {
        let m = &self.modification;
        let (s, c) = m.eccentricity_phase.sin_cos();
        [m.eccentricity * c, m.eccentricity * s]
    }
}

/// Whether a relief removes anything ([`Relief::removal`] is zero without amount or length).
fn removes(r: &Relief) -> bool {
    r.amount != 0.0 && r.roll_length > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_monotone_interpolant_is_exact_on_a_straight_line_and_does_not_overshoot() {
        let samples: Vec<(f64, f64)> = (0..6).map(|i| (f64::from(i), 2.0 * f64::from(i))).collect();
        let m = MeasuredProfile::new("x.csv", &samples).unwrap();
        for x in [0.25, 1.5, 3.7, 4.99] {
            assert!((m.deviation_at(x) - 2.0 * x).abs() < 1e-12, "{x}");
        }
        // A step: values stay within the neighbouring samples.
        let step = [(0.0, 0.0), (1.0, 0.0), (2.0, 1.0), (3.0, 1.0)];
        let m = MeasuredProfile::new("s.csv", &step).unwrap();
        for i in 0..=300 {
            let v = m.deviation_at(f64::from(i) / 100.0);
            assert!((-1e-15..=1.0 + 1e-15).contains(&v), "{v}");
        }
    }

    #[test]
    fn a_profile_with_a_roll_length_that_does_not_increase_is_refused() {
        let e = MeasuredProfile::new("x.csv", &[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)]).unwrap_err();
        assert!(e.contains("strictly increasing"), "{e}");
    }

    #[test]
    fn the_csv_reader_takes_the_named_columns_in_any_order() {
        let rows = parse_profile_csv("deviation_um, roll_length_mm\n1.5, 10\n3, 11\n").unwrap();
        assert_eq!(rows.len(), 2);
        assert!((rows[1].0 - 11e-3).abs() < 1e-15 && (rows[1].1 - 3e-6).abs() < 1e-18);
        assert!(parse_profile_csv("a,b\n1,2\n").is_err());
        assert!(parse_profile_csv("roll_length_mm,deviation_um\n1,x\n").is_err());
    }

    #[test]
    fn flat_intervals_breaks_and_slopes_follow_the_relief_definitions() {
        // Active start 10 mm, involute end 30 mm; tip relief 20 µm over 5 mm (start 25 mm),
        // parabolic root relief 8 µm over 4 mm (start 14 mm).
        let m = FlankModification {
            tip_relief: Relief {
                amount: 20e-6,
                roll_length: 5e-3,
                shape: ReliefShape::Linear,
            },
            root_relief: Relief {
                amount: 8e-6,
                roll_length: 4e-3,
                shape: ReliefShape::Parabolic,
            },
            ..Default::default()
        };
        let f = FlankModifier::new(&m, 10e-3, 30e-3, 9e-3, 0.05, 0.055);
        assert_eq!(f.breaks(), [30e-3 - 5e-3, 30e-3, 10e-3 + 4e-3]);
        assert_eq!(f.flat_over(14e-3, 24.9e-3), Some(0.0));
        assert_eq!(f.flat_over(13.9e-3, 20e-3), None);
        assert_eq!(f.flat_over(20e-3, 25.1e-3), None);
        // On the rounding only: the removal held at the involute's end, C_a.
        assert_eq!(f.flat_over(30e-3, 31e-3), Some(f.profile_removal(30e-3)));
        assert!((f.profile_removal(30e-3) - 20e-6).abs() < 1e-18);
        assert_eq!(f.flat_over(20e-3, 19e-3), None);
        // The slope against central differences of the removal (h = 1 µm: the parabola's
        // difference quotient is exact, the line's too, away from the breaks).
        for rho in [11e-3, 12.5e-3, 18e-3, 26e-3, 29e-3, 30.5e-3] {
            let h = 1e-6;
            let fd = (f.profile_removal(rho + h) - f.profile_removal(rho - h)) / (2.0 * h);
            assert!((f.relief_slope(rho) - fd).abs() < 1e-9, "{rho}: {fd}");
        }
        let none = FlankModifier::new(
            &FlankModification::default(),
            10e-3,
            30e-3,
            9e-3,
            0.05,
            0.055,
        );
        assert!(none.breaks().iter().all(|b| b.is_nan()));
        assert_eq!(none.flat_over(0.0, 1.0), Some(0.0));
    }

    #[test]
    fn the_lowest_removal_over_an_interval_bounds_a_dense_sampling_and_meets_it_apart() {
        // Separate reliefs (tip 20 µm linear from 25 mm, root 8 µm parabolic to 14 mm) and
        // overlapping ones (tip parabolic from 12 mm, root linear to 20 mm), on [9, 31] mm.
        let relief = |amount, roll_length, shape| Relief {
            amount,
            roll_length,
            shape,
        };
        let cases = [
            (
                relief(20e-6, 5e-3, ReliefShape::Linear),
                relief(8e-6, 4e-3, ReliefShape::Parabolic),
                true,
            ),
            (
                relief(20e-6, 18e-3, ReliefShape::Parabolic),
                relief(8e-6, 10e-3, ReliefShape::Linear),
                false,
            ),
        ];
        for (tip, root, apart) in cases {
            let m = FlankModification {
                tip_relief: tip,
                root_relief: root,
                ..Default::default()
            };
            let f = FlankModifier::new(&m, 10e-3, 30e-3, 9e-3, 0.05, 0.055);
            for (lo, hi) in [
                (9e-3, 31e-3),
                (11e-3, 13e-3),
                (15e-3, 24e-3),
                (24e-3, 26e-3),
            ] {
                let sampled = (0..=4000)
                    .map(|i| f.profile_removal(lo + (hi - lo) * f64::from(i) / 4000.0))
                    .fold(f64::INFINITY, f64::min);
                let bound = f.lowest_over(lo, hi).unwrap();
                assert!(
                    bound <= sampled + 1e-18,
                    "[{lo}, {hi}]: {bound} > {sampled}"
                );
                // Apart, one relief at most reaches into a piece, and the bound is its least
                // value (sampled at the interval's ends, exactly).
                if apart {
                    assert!(
                        (bound - sampled).abs() < 1e-18,
                        "[{lo}, {hi}]: {bound} {sampled}"
                    );
                }
            }
        }
        let measured = FlankModification {
            measured_profile: MeasuredProfile::new("p.csv", &[(10e-3, 1e-6), (30e-3, 2e-6)])
                .unwrap(),
            ..Default::default()
        };
        let f = FlankModifier::new(&measured, 10e-3, 30e-3, 9e-3, 0.05, 0.055);
        assert_eq!(f.lowest_over(10e-3, 30e-3), None);
    }

    #[test]
    fn the_relief_extremes_are_those_of_a_dense_sampling() {
        // Separate reliefs (parabolic root, linear tip), overlapping linear ones (exact), and
        // overlapping ones with a parabola (sampled): the range and lowest value against
        // 200 001 samples of the removal, which can only miss the extremes by the removal's
        // change over a sample step (slope ≤ 0.02 × 1e-7 m = 2e-9 m; the extremes of these
        // piecewise monotone removals sit at the pieces' ends, which the dense grid brackets).
        let sets = [
            (
                relief(8e-6, 4e-3, ReliefShape::Parabolic),
                relief(20e-6, 5e-3, ReliefShape::Linear),
            ),
            (
                relief(8e-6, 15e-3, ReliefShape::Linear),
                relief(20e-6, 12e-3, ReliefShape::Linear),
            ),
            (
                relief(8e-6, 15e-3, ReliefShape::Parabolic),
                relief(20e-6, 12e-3, ReliefShape::Linear),
            ),
        ];
        for (k, (root, tip)) in sets.into_iter().enumerate() {
            let m = FlankModification {
                tip_relief: tip,
                root_relief: root,
                ..Default::default()
            };
            let f = FlankModifier::new(&m, 10e-3, 30e-3, 9e-3, 0.05, 0.055);
            let n = 200_000;
            let (lo, hi) = (0..=n)
                .map(|i| f.profile_removal(9e-3 + 21e-3 * f64::from(i) / f64::from(n)))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
            assert!(
                (f.profile_range - (hi - lo)).abs() < 2e-9,
                "{root:?} {tip:?}"
            );
            assert!((f.profile_lowest - lo).abs() < 2e-9, "{root:?} {tip:?}");
            // Where the extremes are found exactly (not the third set, which is sampled) they
            // are no narrower than any sampling's.
            if k < 2 {
                assert!(f.profile_range >= hi - lo - 1e-18, "{root:?} {tip:?}");
                assert!(f.profile_lowest <= lo + 1e-18, "{root:?} {tip:?}");
            }
        }
    }

    fn relief(amount: f64, roll_length: f64, shape: ReliefShape) -> Relief {
        Relief {
            amount,
            roll_length,
            shape,
        }
    }

    #[test]
    fn accumulated_pitch_deviations_take_tooth_zero_as_datum_and_close_the_circle() {
        // f_pt of +10 µm on tooth 2 of 4, mean 2.5 µm.
        let m = FlankModification {
            pitch_deviations: ToothValues::new(&[0.0, 0.0, 10e-6, 0.0]).unwrap(),
            ..Default::default()
        };
        let f = FlankModifier::new(&m, 0.0, 1.0, 0.0, 1.0, 0.1);
        let fp: Vec<f64> = (0..4).map(|k| f.tooth_turn(k) * 0.1 * 1e6).collect();
        let expected = [0.0, -2.5, 5.0, 2.5];
        for (a, b) in fp.iter().zip(expected) {
            assert!((a - b).abs() < 1e-9, "{fp:?}");
        }
    }
}
