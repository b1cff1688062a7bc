//! Profile modifications and manufacturing deviations of one gear, as data (ISO 21771, ISO 1328-1 and
//! VDI 2608 terms and signs). SI units inside: metres and radians.
//!
//! # What is modelled, and where
//! Every deviation is *material removed from the working flank, normal to the involute*,
//! positive when removed, as a function of the flank's roll length ρ (the length along the line
//! of action, ISO 21771's "roll path length"; see [`crate::geometry::profile`]):
//! - tip relief C_a over L_a: from ρ_a = ρ_e − L_a (ρ_e the start of the tip rounding) up to
//!   ρ_e, amount C_a·t (linear) or C_a·t² (parabolic), t = (ρ − ρ_a)/L_a;
//! - root relief C_f over L_f: from the start of the active profile ρ_s up to ρ_s + L_f, amount
//!   C_f·t or C_f·t², t = (ρ_s + L_f − ρ)/L_f, continued below ρ_s (towards the form point);
//! - a measured profile deviation (samples of ρ and the deviation, material removed positive),
//!   interpolated by the monotone piecewise-cubic Hermite interpolant of Fritsch & Carlson (1980):
//!   C¹, exact on straight pieces, no overshoot between samples; held at its end values outside
//!   the samples; added to the reliefs;
//! - on the tip rounding the removal is that of its start ρ_e (the rounding is offset as a whole);
//! - per tooth k a flank offset (material removed uniformly from its working flank) and the
//!   single pitch deviation f_pt,k (ISO 1328-1: actual minus theoretical pitch from tooth k−1's
//!   working flank to tooth k's, on the reference circle, teeth counted in the direction of
//!   rotation; positive: tooth k's working flank lies further ahead). Accumulated with tooth 0 as
//!   the datum: F_p,k = Σ_{i=1..k} (f_pt,i − f̄), f̄ the mean (the pitches of a whole gear close
//!   the circle, so measured f_pt sum to zero; a list that does not is taken relative to its
//!   mean, as ISO 1328-1 evaluates against the mean pitch). Tooth k is turned by F_p,k / r;
//! - eccentricity e with phase φ_e: the tooth ring's centre lies at e·(cos φ_e, sin φ_e) from the
//!   axis in the gear's local frame and turns with the gear (radial runout F_r = 2e).
//!
//! The deviations are micrometres, so the finite-element flexibility tables stay those of the
//! unmodified tooth: only the contact search (eqs 1–17) meets the modified flank.

//! The data only; [`crate::geometry::modification::FlankModifier`] evaluates it on a tooth.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The most teeth a per-tooth list may describe (lists live inline in the `Copy` parameters).
pub const MAX_LISTED_TEETH: usize = 256;
/// The most samples of a measured profile deviation.
pub const MAX_PROFILE_SAMPLES: usize = 256;
/// The longest path of a measured profile deviation file [bytes].
pub const MAX_PATH_BYTES: usize = 256;
/// The largest |deviation| of a measured profile [m] (1000 µm): the bound of every other
/// modification amount (reliefs, pitch deviations, flank offsets, eccentricity).
pub const MAX_PROFILE_DEVIATION: f64 = MAX_PROFILE_DEVIATION_UM * 1e-6;
/// [`MAX_PROFILE_DEVIATION`] in the CSV file's unit [µm].
pub const MAX_PROFILE_DEVIATION_UM: f64 = 1000.0;

/// Shape of a relief over its length.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReliefShape {
    /// Amount × t (a straight line in the roll-length diagram).
    #[default]
    Linear,
    /// Amount × t² (tangent to the unmodified involute at the relief start).
    Parabolic,
}

/// The shapes' names in the configuration file, in [`ReliefShape`] index order.
pub const RELIEF_SHAPES: &[&str] = &["linear", "parabolic"];

impl ReliefShape {
    /// The shape's index in [`RELIEF_SHAPES`].
    pub fn index(self) -> usize {
        match self {
            ReliefShape::Linear => 0,
            ReliefShape::Parabolic => 1,
        }
    }
    /// The shape of index `i` (anything but 1 is linear).
    pub fn from_index(i: f64) -> Self {
        if i == 1.0 {
            ReliefShape::Parabolic
        } else {
            ReliefShape::Linear
        }
    }
}

/// A tip or root relief (VDI 2608): amount C at the relief's outer end, length L along the line
/// of action.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Relief {
    /// Amount C_a (tip) or C_f (root) [m]; 0: no relief.
    pub amount: f64,
    /// Length L_a or L_f along the line of action [m].
    pub roll_length: f64,
    pub shape: ReliefShape,
}

impl Relief {
    /// Whether the relief removes anything.
    pub fn is_none(&self) -> bool {
        self.amount == 0.0
    }

    /// Material removed at `depth` [m] into the relief, measured from its start towards its outer
    /// end (≤ 0: outside the relief, nothing removed; beyond L the shape is continued).
    pub fn removal(&self, depth: f64) -> f64 {
        if depth <= 0.0 || self.amount == 0.0 || self.roll_length <= 0.0 {
            return 0.0;
        }
        let t = depth / self.roll_length;
        match self.shape {
            ReliefShape::Linear => self.amount * t,
            ReliefShape::Parabolic => self.amount * t * t,
        }
    }
}

/// One value per tooth [m], stored inline (at most [`MAX_LISTED_TEETH`]); empty: none.
#[derive(Clone, Copy, PartialEq)]
pub struct ToothValues {
    len: u16,
    values: [f64; MAX_LISTED_TEETH],
}

impl Default for ToothValues {
    fn default() -> Self {
        Self {
            len: 0,
            values: [0.0; MAX_LISTED_TEETH],
        }
    }
}

impl ToothValues {
    /// The list of `values` [m]; None when longer than [`MAX_LISTED_TEETH`].
    pub fn new(values: &[f64]) -> Option<Self> {
        if values.len() > MAX_LISTED_TEETH {
            return None;
        }
        let mut out = Self::default();
        out.values[..values.len()].copy_from_slice(values);
        out.len = values.len() as u16;
        Some(out)
    }
    pub fn as_slice(&self) -> &[f64] {
        &self.values[..usize::from(self.len)]
    }
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

impl std::fmt::Debug for ToothValues {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

impl Serialize for ToothValues {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.as_slice().serialize(s)
    }
}

impl<'de> Deserialize<'de> for ToothValues {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        Self::new(&v)
            .ok_or_else(|| serde::de::Error::custom(format!("more than {MAX_LISTED_TEETH} values")))
    }
}

/// A measured profile deviation: the file it came from and its samples (roll length ρ [m],
/// strictly increasing; deviation [m], material removed positive). No samples: none.
#[derive(Clone, Copy, PartialEq)]
pub struct MeasuredProfile {
    path_len: u16,
    path: [u8; MAX_PATH_BYTES],
    len: u16,
    roll: [f64; MAX_PROFILE_SAMPLES],
    deviation: [f64; MAX_PROFILE_SAMPLES],
}

impl Default for MeasuredProfile {
    fn default() -> Self {
        Self {
            path_len: 0,
            path: [0; MAX_PATH_BYTES],
            len: 0,
            roll: [0.0; MAX_PROFILE_SAMPLES],
            deviation: [0.0; MAX_PROFILE_SAMPLES],
        }
    }
}

impl MeasuredProfile {
    /// A measured profile from `path` (as written by the user) and its samples (ρ [m], deviation
    /// [m]). Errors (in words) unless there are 2 … [`MAX_PROFILE_SAMPLES`] finite samples with
    /// strictly increasing roll length and the path fits [`MAX_PATH_BYTES`].
    pub fn new(path: &str, samples: &[(f64, f64)]) -> Result<Self, String> {
        if path.len() > MAX_PATH_BYTES {
            return Err(format!("a path of at most {MAX_PATH_BYTES} bytes"));
        }
        if samples.len() < 2 || samples.len() > MAX_PROFILE_SAMPLES {
            return Err(format!(
                "2 to {MAX_PROFILE_SAMPLES} rows (this file has {})",
                samples.len()
            ));
        }
        let mut out = Self::default();
        for (i, &(rho, dev)) in samples.iter().enumerate() {
            if !(rho.is_finite() && dev.is_finite()) {
                return Err(format!("finite numbers (row {} is not)", i + 1));
            }
            if i > 0 && rho <= samples[i - 1].0 {
                return Err(format!(
                    "roll_length_mm strictly increasing (row {} is not above row {})",
                    i + 1,
                    i
                ));
            }
            out.roll[i] = rho;
            out.deviation[i] = dev;
        }
        out.len = samples.len() as u16;
        out.path[..path.len()].copy_from_slice(path.as_bytes());
        out.path_len = path.len() as u16;
        Ok(out)
    }

    /// The file's path as the user wrote it ("" for none).
    pub fn path(&self) -> &str {
        std::str::from_utf8(&self.path[..usize::from(self.path_len)]).unwrap_or("")
    }

    /// Roll lengths [m] and deviations [m] of the samples.
    pub fn samples(&self) -> (&[f64], &[f64]) {
        let n = usize::from(self.len);
        (&self.roll[..n], &self.deviation[..n])
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The deviation at roll length `rho` [m]: Fritsch–Carlson monotone cubic Hermite
    /// interpolation, end values held outside the samples; 0 without samples.
    pub fn deviation_at(&self, rho: f64) -> f64 {
        let (x, y) = self.samples();
        let n = x.len();
        if n == 0 {
            return 0.0;
        }
        if rho <= x[0] {
            return y[0];
        }
        if rho >= x[n - 1] {
            return y[n - 1];
        }
        // x[k] ≤ ρ < x[k+1]
        let k = x.partition_point(|&v| v <= rho) - 1;
        let secant = |i: usize| (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
        let slope = |i: usize| -> f64 {
            if i == 0 {
                return secant(0);
            }
            if i == n - 1 {
                return secant(n - 2);
            }
            let (a, b) = (secant(i - 1), secant(i));
            if a * b <= 0.0 {
                return 0.0;
            }
            // Weighted harmonic mean (Fritsch & Butland), which keeps the interpolant monotone.
            let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
            let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
            (w1 + w2) / (w1 / a + w2 / b)
        };
        let h = x[k + 1] - x[k];
        let t = (rho - x[k]) / h;
        let (d0, d1) = (slope(k), slope(k + 1));
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * y[k]
            + (t3 - 2.0 * t2 + t) * h * d0
            + (-2.0 * t3 + 3.0 * t2) * y[k + 1]
            + (t3 - t2) * h * d1
    }
}

impl std::fmt::Debug for MeasuredProfile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (x, y) = self.samples();
        f.debug_struct("MeasuredProfile")
            .field("path", &self.path())
            .field("roll", &x)
            .field("deviation", &y)
            .finish()
    }
}

#[derive(Serialize, Deserialize)]
struct MeasuredProfileSerde {
    path: String,
    roll: Vec<f64>,
    deviation: Vec<f64>,
}

impl Serialize for MeasuredProfile {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (x, y) = self.samples();
        MeasuredProfileSerde {
            path: self.path().to_string(),
            roll: x.to_vec(),
            deviation: y.to_vec(),
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for MeasuredProfile {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let m = MeasuredProfileSerde::deserialize(d)?;
        if m.roll.is_empty() && m.deviation.is_empty() {
            return Ok(Self::default());
        }
        if m.roll.len() != m.deviation.len() {
            return Err(serde::de::Error::custom(
                "roll and deviation differ in length",
            ));
        }
        let samples: Vec<(f64, f64)> = m.roll.into_iter().zip(m.deviation).collect();
        Self::new(&m.path, &samples).map_err(serde::de::Error::custom)
    }
}

/// Reads a measured profile deviation from CSV text: a header naming the columns
/// `roll_length_mm` and `deviation_um` (any order, other columns ignored), then one row per
/// sample. Returns (ρ [m], deviation [m]) pairs. Every value must be a finite number, every
/// deviation within ±[`MAX_PROFILE_DEVIATION`], every roll length ≥ 0; errors (in words) name
/// the line of the file and the column.
pub fn parse_profile_csv(text: &str) -> Result<Vec<(f64, f64)>, String> {
    // Comment lines are skipped here, not by the reader: its line count leaves them out.
    let mut records = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes())
        .into_records()
        .enumerate()
        .map(|(i, r)| {
            r.map_err(|e| format!("readable rows (record {}: {e})", i + 1))
                .map(|r| {
                    let line = r.position().map_or(i as u64 + 1, |p| p.line());
                    (line, r)
                })
        })
        .filter(|r| {
            r.as_ref()
                .map_or(true, |(_, r)| !r.get(0).is_some_and(|f| f.starts_with('#')))
        });
    let headers = match records.next() {
        Some(r) => r?.1,
        None => return Err("a header with the columns roll_length_mm, deviation_um".into()),
    };
    let column = |name: &str| {
        headers.iter().position(|h| h == name).ok_or_else(|| {
            format!("a header with the columns roll_length_mm, deviation_um (no {name})")
        })
    };
    let (ci, cd) = (column("roll_length_mm")?, column("deviation_um")?);
    let max_um = MAX_PROFILE_DEVIATION_UM;
    let mut out = Vec::new();
    for record in records {
        let (line, record) = record?;
        let number = |c: usize, name: &str, (lo, hi): (f64, f64), allowed: &str| {
            let text = record.get(c).unwrap_or("");
            text.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && (lo..=hi).contains(v))
                .ok_or_else(|| format!("{name} {allowed} (line {line}, column {name}: \"{text}\")"))
        };
        let rho = number(
            ci,
            "roll_length_mm",
            (0.0, f64::INFINITY),
            "a finite number ≥ 0 mm",
        )?;
        let deviation = number(
            cd,
            "deviation_um",
            (-max_um, max_um),
            &format!("within [-{max_um}, {max_um}] µm"),
        )?;
        out.push((rho * 1e-3, deviation * 1e-6));
        if out.len() > MAX_PROFILE_SAMPLES {
            return Err(format!("at most {MAX_PROFILE_SAMPLES} rows"));
        }
    }
    Ok(out)
}

/// The modifications and deviations of one gear (see the module docs). `Default`: none.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct FlankModification {
    pub tip_relief: Relief,
    pub root_relief: Relief,
    pub measured_profile: MeasuredProfile,
    /// Single pitch deviations f_pt,k [m], one per tooth (or none).
    pub pitch_deviations: ToothValues,
    /// Material removed uniformly from each tooth's working flank [m], one per tooth (or none).
    pub flank_offsets: ToothValues,
    /// Eccentricity e of the tooth ring [m] and its phase φ_e in the gear's local frame [rad].
    pub eccentricity: f64,
    pub eccentricity_phase: f64,
}

impl FlankModification {
    /// Whether the flank is the ideal involute at its ideal place.
    pub fn is_none(&self) -> bool {
        !self.has_profile() && !self.has_tooth_errors()
    }

    /// Whether the teeth differ from one another or sit off their ideal places: a pitch
    /// deviation, a flank offset or an eccentricity (the response then repeats per revolution).
    pub fn has_tooth_errors(&self) -> bool {
        self.pitch_deviations.as_slice().iter().any(|v| *v != 0.0)
            || self.flank_offsets.as_slice().iter().any(|v| *v != 0.0)
            || self.eccentricity != 0.0
    }

    /// Whether the flank's shape (not only its place) differs from the involute.
    pub fn has_profile(&self) -> bool {
        !(self.tip_relief.is_none()
            && self.root_relief.is_none()
            && self.measured_profile.is_empty())
    }
}
