//! The contact events of a run ([`crate::analysis::events`]) and the flank modifications in a
//! recording:
//! - `events/log`: a `TextLog` entry at each event's exact time (on the `time` and
//!   `pinion_angle` timelines), its level INFO for an entry or exit, WARN for a separation, a
//!   reimpact or a back-flank contact;
//! - `world/events/{kind}`: `Points2D` at the events' contact points (true world positions,
//!   metres), every event of that kind so far, labelled with the tooth pair;
//! - `config/modification`: a static `TextDocument` (markdown) with each gear's modification.

use super::paths;
use super::{millidegrees, sdk_error};
use crate::analysis::events::{ContactEvent, EventKind};
use crate::error::Result;
use crate::geometry::modification::FlankModification;
use crate::params::Params;
use rerun::RecordingStream;

/// Logs every timed event of `events` that lies within `span` — the times of the first and the
/// last logged frame ([`super::FramesSummary::time_span`]; `None`: no frame, nothing logged):
/// an event before the first frame would put the viewer's cursor where the scene has no pose
/// yet, and the gears would not be drawn. Events without a time (the static analysis's) are
/// skipped.
pub fn log_events(
    rec: &RecordingStream,
    events: &[ContactEvent],
    span: Option<(f64, f64)>,
) -> Result<()> {
    let Some((first, last)) = span else {
        return Ok(());
    };
    let mut so_far: Vec<&ContactEvent> = Vec::with_capacity(events.len());
    for e in events {
        let Some(time) = e.time.filter(|t| (first..=last).contains(t)) else {
            continue;
        };
        rec.set_duration_secs(paths::TIME, time);
        rec.set_time_sequence(paths::PINION_ANGLE, millidegrees(e.pinion_angle));
        let level = match e.kind {
            EventKind::Entry | EventKind::Exit => rerun::TextLogLevel::INFO,
            EventKind::PairsInContactChanged => rerun::TextLogLevel::DEBUG,
            _ => rerun::TextLogLevel::WARN,
        };
        rec.log(
            paths::EVENTS_LOG,
            &rerun::TextLog::new(e.summary()).with_level(level),
        )
        .map_err(|err| sdk_error(paths::EVENTS_LOG, err))?;
        so_far.push(e);
        let same: Vec<&&ContactEvent> = so_far.iter().filter(|o| o.kind == e.kind).collect();
        let path = paths::event_points(e.kind.name());
        rec.log(
            path.as_str(),
            &rerun::Points2D::new(same.iter().map(|o| [o.point[0] as f32, o.point[1] as f32]))
                .with_colors(same.iter().map(|o| crate::scene::event_colour(o.kind)))
                .with_radii([rerun::Radius::new_ui_points(5.0)])
                .with_labels(
                    same.iter().map(|o| {
                        format!("{} p{}/g{}", o.kind.name(), o.pinion_tooth, o.gear_tooth)
                    }),
                ),
        )
        .map_err(|err| sdk_error(path.as_str(), err))?;
    }
    Ok(())
}

/// Markdown rows of one gear's modification (SI values converted to the config keys' units).
fn modification_rows(name: &str, m: &FlankModification) -> String {
    if m.is_none() {
        return format!(
            "## {name}\n\nNo modification (the ideal involute at its ideal place).\n\n"
        );
    }
    let mut s = format!("## {name}\n\n| key | value |\n|---|---|\n");
    for (label, r) in [("tip", &m.tip_relief), ("root", &m.root_relief)] {
        if !r.is_none() {
            s += &format!(
                "| {label}_relief_um | {:.3} |\n| {label}_relief_roll_length_mm | {:.3} |\n\
                 | {label}_relief_shape | {:?} |\n",
                r.amount * 1e6,
                r.roll_length * 1e3,
                r.shape
            );
        }
    }
    if !m.measured_profile.is_empty() {
        let (rho, dev) = m.measured_profile.samples();
        s += &format!(
            "| profile_deviation_csv | `{}` ({} samples, ρ {:.3}…{:.3} mm, {:.2}…{:.2} µm) |\n",
            m.measured_profile.path(),
            rho.len(),
            rho.first().copied().unwrap_or(0.0) * 1e3,
            rho.last().copied().unwrap_or(0.0) * 1e3,
            dev.iter().copied().fold(f64::INFINITY, f64::min) * 1e6,
            dev.iter().copied().fold(f64::NEG_INFINITY, f64::max) * 1e6
        );
    }
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{:.2}", x * 1e6))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if !m.pitch_deviations.is_empty() {
        s += &format!(
            "| pitch_deviations_um | {} |\n",
            list(m.pitch_deviations.as_slice())
        );
    }
    if !m.flank_offsets.is_empty() {
        s += &format!(
            "| flank_offsets_um | {} |\n",
            list(m.flank_offsets.as_slice())
        );
    }
    if m.eccentricity != 0.0 {
        s += &format!(
            "| eccentricity_um | {:.3} |\n| eccentricity_phase_deg | {:.2} |\n",
            m.eccentricity * 1e6,
            m.eccentricity_phase.to_degrees()
        );
    }
    s + "\n"
}

/// Logs both gears' modifications as a static markdown document at `config/modification`.
pub fn log_modification(rec: &RecordingStream, params: &Params) -> Result<()> {
    let text = format!(
        "# Flank modifications and errors\n\nAmounts are material removed (positive), roll \
         lengths along the line of action (ISO 21771); the FE flexibility tables are those of \
         the unmodified teeth.\n\n{}{}",
        modification_rows("Pinion", &params.pinion.modification),
        modification_rows("Gear", &params.gear.modification)
    );
    rec.log_static(
        paths::CONFIG_MODIFICATION,
        &rerun::TextDocument::new(text).with_media_type(rerun::MediaType::markdown()),
    )
    .map_err(|e| sdk_error(paths::CONFIG_MODIFICATION, e))?;
    Ok(())
}
