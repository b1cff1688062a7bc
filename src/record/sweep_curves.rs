//! A speed sweep on the `rpm` timeline, and the critical speeds.

use super::{paths, sdk_error, send_scalar_series};
use crate::{Error, Result};
use rerun::RecordingStream;

/// One speed of a sweep: the steady-state peak-to-peak values there (the sweep's rows, in the
/// recorder's own terms so that it does not depend on the sweep's internals).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    /// Pinion speed [rpm].
    pub rpm: f64,
    /// Peak-to-peak bearing forces [N], pinion/gear × normal/frictional direction.
    pub pinion_normal: f64,
    pub pinion_frictional: f64,
    pub gear_normal: f64,
    pub gear_frictional: f64,
    /// Largest tooth normal force [N].
    pub max_tooth_force: f64,
}

/// A critical pinion speed (eqs 41–43 and their integer fractions).
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalSpeed {
    /// Entity-safe key, e.g. `normal_1`, `pinion_frictional_half`.
    pub key: String,
    /// Display label, e.g. `ω_n,1` or `ω_p,f / 2`.
    pub label: String,
    /// Critical pinion speed [rpm].
    pub rpm: f64,
}

/// The sweep's curves: entity key, display name, colour, getter.
type Curve = (&'static str, &'static str, [u8; 3], fn(&SweepPoint) -> f64);
const CURVES: [Curve; 5] = [
    (
        "pinion_normal",
        "pinion normal, peak-to-peak [N]",
        [31, 119, 180],
        |p| p.pinion_normal,
    ),
    (
        "pinion_frictional",
        "pinion frictional, peak-to-peak [N]",
        [174, 199, 232],
        |p| p.pinion_frictional,
    ),
    (
        "gear_normal",
        "gear normal, peak-to-peak [N]",
        [214, 39, 40],
        |p| p.gear_normal,
    ),
    (
        "gear_frictional",
        "gear frictional, peak-to-peak [N]",
        [255, 152, 150],
        |p| p.gear_frictional,
    ),
    (
        "max_tooth_force",
        "max tooth force [N]",
        [44, 160, 44],
        |p| p.max_tooth_force,
    ),
];

fn rpm_index(what: &str, rpm: f64) -> Result<i64> {
    if rpm.is_finite() && rpm >= 0.0 {
        Ok(rpm.round() as i64)
    } else {
        Err(Error::out_of_range(what, rpm, "finite and ≥ 0 rpm"))
    }
}

/// Logs the critical speeds as a static markdown table (`analysis/critical_speeds`).
pub fn log_critical_speeds(
    rec: &RecordingStream,
    speeds: &[CriticalSpeed],
    source: &str,
) -> Result<()> {
    let mut text = format!("# Critical pinion speeds\n\n{source}\n\n");
    if speeds.is_empty() {
        text.push_str("(none computed for this recording)\n");
    } else {
        text.push_str("| mode | rpm | ω_p [rad/s] |\n|---|---|---|\n");
        for s in speeds {
            rpm_index("critical speed", s.rpm)?;
            let omega = s.rpm * std::f64::consts::TAU / 60.0;
            text.push_str(&format!("| {} | {:.0} | {:.1} |\n", s.label, s.rpm, omega));
        }
    }
    rec.log_static(
        paths::CRITICAL_SPEEDS,
        &rerun::TextDocument::new(text).with_media_type(rerun::MediaType::markdown()),
    )
    .map_err(|e| sdk_error(paths::CRITICAL_SPEEDS, e))
}

/// Adds a sweep to a recording: one peak-to-peak curve per quantity on the `rpm` timeline
/// (`sweep/peak_to_peak/*`, whole rpm: sweeps step by ≥ 1 rpm) and a marker at each critical
/// speed inside the swept range (`sweep/critical_speeds/*`, a point at 0 N labelled with the mode).
pub fn log_sweep(
    rec: &RecordingStream,
    points: &[SweepPoint],
    critical: &[CriticalSpeed],
) -> Result<()> {
    let mut rpms = Vec::with_capacity(points.len());
    for p in points {
        rpms.push(rpm_index("sweep rpm", p.rpm)?);
        for (key, _, _, get) in CURVES {
            let v = get(p);
            if !v.is_finite() {
                return Err(Error::recording(
                    paths::sweep_peak_to_peak(key),
                    format!("non-finite value {v} at {} rpm", p.rpm),
                ));
            }
        }
    }
    for (key, name, [r, g, b], get) in CURVES {
        let path = paths::sweep_peak_to_peak(key);
        send_scalar_series(
            rec,
            &path,
            &rerun::SeriesLines::new()
                .with_names([name])
                .with_colors([rerun::Color::from_rgb(r, g, b)]),
            [rerun::TimeColumn::new_sequence(
                paths::RPM,
                rpms.iter().copied(),
            )],
            points.iter().map(get),
        )?;
    }
    let lo = points.iter().map(|p| p.rpm).fold(f64::INFINITY, f64::min);
    let hi = points
        .iter()
        .map(|p| p.rpm)
        .fold(f64::NEG_INFINITY, f64::max);
    for s in critical.iter().filter(|s| s.rpm >= lo && s.rpm <= hi) {
        let path = paths::sweep_critical_speed(&s.key);
        send_scalar_series(
            rec,
            &path,
            &rerun::SeriesPoints::new()
                .with_names([format!("{} = {:.0} rpm", s.label, s.rpm)])
                .with_markers([rerun::components::MarkerShape::Diamond])
                .with_marker_sizes([6.0])
                .with_colors([rerun::Color::from_rgb(0, 0, 0)]),
            [rerun::TimeColumn::new_sequence(
                paths::RPM,
                [rpm_index("critical speed", s.rpm)?],
            )],
            [0.0],
        )?;
    }
    Ok(())
}

impl From<&crate::analysis::sweep::SweepRow> for SweepPoint {
    fn from(row: &crate::analysis::sweep::SweepRow) -> Self {
        Self {
            rpm: row.rpm,
            pinion_normal: row.pinion_normal_pp_n,
            pinion_frictional: row.pinion_frictional_pp_n,
            gear_normal: row.gear_normal_pp_n,
            gear_frictional: row.gear_frictional_pp_n,
            max_tooth_force: row.max_tooth_force_n,
        }
    }
}

impl CriticalSpeed {
    /// The critical speeds of an eigen-analysis (eqs 41–43), with their integer fractions
    /// 1/2 … 1/`max_fraction` (keys `normal_1`, `normal_1_over_2`, …).
    pub fn from_modes(modes: &crate::analysis::modes::Modes, max_fraction: u32) -> Vec<Self> {
        const KEYS: [&str; 6] = [
            "normal_1",
            "normal_2",
            "normal_3",
            "pinion_frictional",
            "gear_frictional",
            "stiff_bearing",
        ];
        let mut out = Vec::new();
        for (c, key) in modes.critical_speeds().iter().zip(KEYS) {
            for k in 1..=max_fraction.max(1) {
                let (key, label) = if k == 1 {
                    (key.to_string(), c.name.to_string())
                } else {
                    (format!("{key}_over_{k}"), format!("{} / {k}", c.name))
                };
                out.push(Self {
                    key,
                    label,
                    rpm: c.fraction_rpm(k),
                });
            }
        }
        out
    }
}
