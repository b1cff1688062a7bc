//! Bounds on the run settings that every subcommand and the explorer share: the pinion speed,
//! the time step, the deflection exaggeration, and every count and size a user can ask for.
//!
//! The upper bounds keep time and memory sane on a 2-core, 24 GiB machine; the lower bounds
//! refuse values that mean nothing (0 cycles of output) rather than silently raising them.

/// A closed range of a real setting, in the unit the user writes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealRange {
    pub min: f64,
    pub max: f64,
    /// Unit as shown in messages ("rpm", "s", "").
    pub unit: &'static str,
}

/// A closed range of a count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CountRange {
    pub min: u64,
    pub max: u64,
}

impl RealRange {
    /// Whether `v` is finite and inside.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite() && v >= self.min && v <= self.max
    }
    /// The range in words: `[1, 20000] rpm`.
    pub fn describe(&self) -> String {
        let n = fmt_number;
        format!("[{}, {}] {}", n(self.min), n(self.max), self.unit)
            .trim_end()
            .to_string()
    }
    /// `v`, or the error naming `field` (a flag as typed, a settings field) and the range.
    pub fn check(&self, field: &str, v: f64) -> crate::Result<f64> {
        if self.contains(v) {
            Ok(v)
        } else {
            Err(crate::Error::out_of_range(
                field,
                fmt_number(v),
                self.describe(),
            ))
        }
    }
}

impl CountRange {
    pub fn contains(&self, v: u64) -> bool {
        v >= self.min && v <= self.max
    }
    pub fn describe(&self) -> String {
        format!("a whole number in [{}, {}]", self.min, self.max)
    }
    pub fn check(&self, field: &str, v: u64) -> crate::Result<u64> {
        if self.contains(v) {
            Ok(v)
        } else {
            Err(crate::Error::out_of_range(field, v, self.describe()))
        }
    }
}

/// Pinion speed n_p. Below 1 rpm a mesh cycle lasts longer than 3 s and takes more than
/// 600 000 steps at the default time step; above 20 000 rpm the mesh frequency passes every
/// mode of the model many times over (the paper's sweep ends at 7000 rpm).
pub const PINION_SPEED_RPM: RealRange = RealRange {
    min: 1.0,
    max: 20_000.0,
    unit: "rpm",
};

/// Largest integration time step. 15 µs (the default) resolves the stiffest mode (≈ 3.4e4
/// rad/s) with ≈ 12 steps per period; 100 µs is past the explicit RK4 stability limit of that
/// mode; below 10 ns a run at low speed would take billions of steps.
pub const MAX_TIME_STEP_S: RealRange = RealRange {
    min: 1e-8,
    max: 1e-4,
    unit: "s",
};

/// Deflection exaggeration of the drawn bearing displacements (1 = true scale).
pub const DEFLECTION_EXAGGERATION: RealRange = RealRange {
    min: 1.0,
    max: 2000.0,
    unit: "",
};

/// Mesh cycles of output history (run, record).
pub const OUTPUT_CYCLES: CountRange = CountRange { min: 1, max: 200 };
/// Mesh cycles allowed to reach steady state.
pub const MAX_SETTLE_CYCLES: CountRange = CountRange { min: 1, max: 5000 };
/// Positions over one mesh cycle (static, stiffness).
pub const POSITIONS: CountRange = CountRange {
    min: 2,
    max: 20_000,
};
/// Harmonics of a Fourier series (friction estimate).
pub const HARMONICS: CountRange = CountRange { min: 1, max: 1000 };
/// Worker threads.
pub const THREADS: CountRange = CountRange { min: 0, max: 256 };
/// Frames per mesh cycle of a recording or the explorer.
pub const FRAMES_PER_CYCLE: CountRange = CountRange { min: 1, max: 1000 };
/// Width or height of a rendered image [pixels].
pub const IMAGE_SIDE_PX: CountRange = CountRange { min: 16, max: 8192 };
/// Speed step of a sweep [rpm].
pub const SWEEP_STEP_RPM: RealRange = RealRange {
    min: 1e-3,
    max: 20_000.0,
    unit: "rpm",
};
/// Speeds in one sweep.
pub const SWEEP_SPEEDS: CountRange = CountRange {
    min: 1,
    max: 20_000,
};
/// Mesh cycles of the drawn path of contact.
pub const CONTACT_PATH_CYCLES: RealRange = RealRange {
    min: 0.0,
    max: 1000.0,
    unit: "mesh cycles",
};
/// The brake torque M_brake [N m] (`drive.brake_torque_n_m`, and the torques of a TE map).
/// Below 0.1 N m the paper set's tooth deflections (≈ 1e-11 m) come within a few thousand ulps
/// of the contact geometry's coordinates (≈ 0.05 m, ulp 7e-18 m): the static force balance then
/// stalls at a relative residual of 2.5e-8 (measured at 0.01 N m) instead of the 1e-8 it needs,
/// so such a load is refused rather than solved to noise.
pub const BRAKE_TORQUE_N_M: RealRange = RealRange {
    min: 0.1,
    max: 1e7,
    unit: "N m",
};
/// Brake torque of a TE map [N m]: the range of `drive.brake_torque_n_m`.
pub const TE_MAP_TORQUE_N_M: RealRange = BRAKE_TORQUE_N_M;
/// Torques in one TE map.
pub const TE_MAP_STEPS: CountRange = CountRange { min: 1, max: 1000 };
/// Pinion revolutions of a static analysis over whole revolutions (each ~20 mesh cycles).
pub const STATIC_REVOLUTIONS: RealRange = RealRange {
    min: 1e-3,
    max: 100.0,
    unit: "revolutions",
};

/// Largest pinion or gear rotation of one position (`contact --pinion-angle`, `--gear-angle`)
/// [deg]: a hundred revolutions either way. The contact geometry repeats every angular pitch;
/// past this the angle in radians loses digits that the contact search needs.
pub const ROTATION_ANGLE_DEG: RealRange = RealRange {
    min: -36_000.0,
    max: 36_000.0,
    unit: "°",
};

/// A number as the user reads it: `1e13` rather than `10000000000000`.
pub fn fmt_number(v: f64) -> String {
    let a = v.abs();
    if v != 0.0 && a.is_finite() && !(1e-3..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A number as a message echoes it: [`fmt_number`] of `v` to 12 significant digits, so that a
/// value converted between units and back (1001 µm → 0.001001 m → 1000.9999999999999 µm)
/// reads as it was written.
pub fn fmt_significant(v: f64) -> String {
    let rounded = format!("{v:.11e}").parse().unwrap_or(v);
    fmt_number(rounded)
}

/// `v` to 6 significant digits, rounded towards the inside of a range: up at its lower end
/// (`is_lower`), down at its upper end, so that the number shown is itself inside. Any finite
/// `v` (subnormal, or near the largest double) rounds to a finite number; 0 and non-finite
/// values are returned as they are.
pub fn round_inward(v: f64, is_lower: bool) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let inside = |r: f64| r.is_finite() && if is_lower { r >= v } else { r <= v };
    let text = format!("{v:.5e}");
    let nearest: f64 = text.parse().unwrap_or(v);
    if inside(nearest) {
        return nearest;
    }
    // One unit of the sixth digit inwards.
    let Some((mantissa, exponent)) = text.split_once('e') else {
        return v;
    };
    let (Ok(m), Ok(e)) = (mantissa.parse::<f64>(), exponent.parse::<i32>()) else {
        return v;
    };
    let step = if is_lower { 1e-5 } else { -1e-5 };
    let moved: f64 = format!("{:.5}e{e}", m + step).parse().unwrap_or(v);
    if inside(moved) {
        moved
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_inward_stays_inside_and_finite_at_every_magnitude() {
        let mut v = f64::MIN_POSITIVE / 1e15; // subnormal
        while v.is_finite() {
            let values = [v, -v, v * 1.234_567_891, -v * 9.876_543_21];
            for x in values.into_iter().filter(|x| x.is_finite()) {
                let up = round_inward(x, true);
                let down = round_inward(x, false);
                assert!(up.is_finite() && up >= x, "{x:e} → {up:e}");
                assert!(down.is_finite() && down <= x, "{x:e} → {down:e}");
                // Six digits at most (subnormals carry fewer exact digits; skip them).
                if x.abs() >= f64::MIN_POSITIVE {
                    for r in [up, down] {
                        let text = format!("{r:e}");
                        let mantissa = text.split('e').next().unwrap_or("");
                        let digits = mantissa.chars().filter(char::is_ascii_digit).count();
                        assert!(digits <= 6, "{x:e} → {text}");
                    }
                }
            }
            v *= 7.3;
        }
        assert_eq!(round_inward(2.5, false), 2.5);
        assert_eq!(round_inward(1.0 / 3.0, false), 0.333333);
        assert_eq!(round_inward(1.0 / 3.0, true), 0.333334);
    }

    #[test]
    fn numbers_converted_between_units_read_as_written() {
        assert_eq!(fmt_significant(1001.0 / 1e6 * 1e6), "1001");
        assert_eq!(fmt_significant(0.1 + 0.2), "0.3");
        assert_eq!(fmt_significant(1e-320), "1e-320");
        assert_eq!(fmt_significant(f64::NAN), "NaN");
    }
}
