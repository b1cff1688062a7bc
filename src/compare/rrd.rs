//! A gearscope `.rrd` recording read as a [`Dataset`] (feature `rerun`), streamed: messages are
//! decoded one at a time and only the scalar series and the parameter documents are kept, so the
//! memory used grows with the scalar traces, not with the file (the scene's per-frame points,
//! arrows and paths are dropped as they are read).
//!
//! Read: the `traces/*` series (run recordings, on the `time` or `pinion_angle` timeline), the
//! `sweep/peak_to_peak/*` curves and `sweep/critical_speeds/*` markers (sweep recordings, on
//! `rpm`), the `analysis/critical_speeds` table, `config/parameters` (the TOML of the parameters)
//! and the run line of `config/recording` (speed, bearings, model). A file that ends inside a
//! message, or without the footer the writer puts at the end, is refused as truncated.

use super::{Axis, CompareError, Dataset, Format, Kind, RunAxis, Scalar, Signal, TOOTH_FORCE};
use crate::record::paths;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use std::collections::BTreeMap;
use std::io::BufReader;
use std::path::Path;

/// What is being collected while the messages stream past.
#[derive(Default)]
struct Collected {
    /// Entity → (abscissa, value) samples.
    series: BTreeMap<String, Vec<(f64, f64)>>,
    /// Sweep markers: key → rpm.
    critical_markers: BTreeMap<String, f64>,
    parameters_text: Option<String>,
    recording_text: Option<String>,
    critical_text: Option<String>,
    skipped_overlaps: bool,
}

/// The signal name and unit of a scalar entity, `None` for entities not compared.
fn signal_of(entity: &str) -> Option<(String, &'static str, bool)> {
    if let Some(pair) = entity.strip_prefix("traces/tooth_force/") {
        return Some((format!("{TOOTH_FORCE}{pair}"), "N", true));
    }
    if let Some(q) = entity.strip_prefix("sweep/peak_to_peak/") {
        return Some((format!("peak_to_peak/{q}"), "N", false));
    }
    let (name, unit) = match entity {
        paths::TRANSMISSION_ERROR => ("transmission_error", "m"),
        paths::MESH_STIFFNESS => ("mesh_stiffness", "N/m"),
        paths::PINION_BEARING_NORMAL => ("bearing_force/pinion/normal", "N"),
        paths::PINION_BEARING_FRICTIONAL => ("bearing_force/pinion/frictional", "N"),
        paths::GEAR_BEARING_NORMAL => ("bearing_force/gear/normal", "N"),
        paths::GEAR_BEARING_FRICTIONAL => ("bearing_force/gear/frictional", "N"),
        _ => return None,
    };
    Some((name.to_string(), unit, false))
}

/// The texts of a static TextDocument chunk.
fn texts(chunk: &Chunk) -> String {
    let component = rerun::TextDocument::descriptor_text().component;
    chunk
        .iter_component::<rerun::components::Text>(component)
        .flat_map(|row| {
            row.iter()
                .map(|t| t.as_str().to_string())
                .collect::<Vec<_>>()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

impl Collected {
    fn add(&mut self, chunk: &Chunk, run_axis: RunAxis) {
        let entity = chunk.entity_path().to_string();
        let entity = entity.trim_start_matches('/');
        if chunk.is_static() {
            match entity {
                paths::CONFIG_PARAMETERS => self.parameters_text = Some(texts(chunk)),
                paths::CONFIG_RECORDING => self.recording_text = Some(texts(chunk)),
                paths::CRITICAL_SPEEDS => self.critical_text = Some(texts(chunk)),
                _ => {}
            }
            return;
        }
        let component = rerun::Scalars::descriptor_scalars().component;
        if let Some(key) = entity.strip_prefix("sweep/critical_speeds/") {
            if let Some((rpm, _)) = chunk
                .iter_component_indices(paths::RPM.into(), component)
                .next()
            {
                self.critical_markers
                    .insert(key.to_string(), rpm.as_i64() as f64);
            }
            return;
        }
        if entity.starts_with("traces/overlap/") {
            self.skipped_overlaps = true;
            return;
        }
        if signal_of(entity).is_none() {
            return;
        }
        let (timeline, to_x): (&str, fn(i64) -> f64) = if entity.starts_with("sweep/") {
            (paths::RPM, |v| v as f64)
        } else {
            match run_axis {
                RunAxis::Time => (paths::TIME, |ns| ns as f64 * 1e-9),
                RunAxis::PinionAngle => (paths::PINION_ANGLE, |md| md as f64 * 1e-3),
            }
        };
        let samples = self.series.entry(entity.to_string()).or_default();
        let indices = chunk.iter_component_indices(timeline.into(), component);
        for ((t, _), v) in indices.zip(chunk.iter_slices::<f64>(component)) {
            if let Some(&v) = v.first() {
                samples.push((to_x(t.as_i64()), v));
            }
        }
    }

    fn into_dataset(self, path: &Path, run_axis: RunAxis) -> Result<Dataset, CompareError> {
        let has = |prefix: &str| self.series.keys().any(|k| k.starts_with(prefix));
        let (kind, axis) = if has("traces/") {
            let axis = match run_axis {
                RunAxis::Time => Axis::Time,
                RunAxis::PinionAngle => Axis::PinionAngle,
            };
            (Kind::Run, axis)
        } else if has("sweep/") {
            (Kind::Sweep, Axis::Rpm)
        } else {
            return Err(CompareError::unreadable(
                path,
                "the recording holds neither `traces/*` nor `sweep/*` series: not a gearscope \
                 run or sweep recording",
            ));
        };
        let mut notes = Vec::new();
        let parameters = match &self.parameters_text {
            Some(text) => {
                let mut map = super::flatten_toml(toml_block(text)).map_err(|e| {
                    CompareError::unreadable(path, format!("config/parameters: {e}"))
                })?;
                if let Some(r) = &self.recording_text {
                    map.extend(run_settings(r));
                }
                Some(map)
            }
            None => None,
        };
        if self.skipped_overlaps {
            notes.push("tooth overlaps (`traces/overlap/*`) are not compared".into());
        }
        let mut signals = Vec::new();
        for (entity, mut samples) in self.series {
            let Some((name, unit, zero_outside)) = signal_of(&entity) else {
                continue;
            };
            samples.sort_by(|a, b| a.0.total_cmp(&b.0));
            samples.dedup_by(|a, b| a.0 == b.0);
            let (x, y) = samples.into_iter().unzip();
            signals.push(Signal {
                name,
                source: entity,
                unit,
                x,
                y,
                zero_outside,
            });
        }
        let mut scalars: Vec<Scalar> = self
            .critical_markers
            .into_iter()
            .map(|(key, rpm)| Scalar {
                name: format!("critical_speed/{key}"),
                unit: "rpm",
                value: rpm,
            })
            .collect();
        if let Some(text) = &self.critical_text {
            scalars.extend(critical_table(text));
        }
        Ok(Dataset {
            kind,
            format: Format::Rrd,
            axis,
            parameters,
            signals,
            scalars,
            notes,
        })
    }
}

/// The TOML between the ```` ```toml ```` fence and the closing fence (the whole text if none).
fn toml_block(text: &str) -> &str {
    match text.split_once("```toml") {
        Some((_, rest)) => rest.split_once("```").map_or(rest, |(t, _)| t),
        None => text,
    }
}

/// `run.rpm`, `run.bearings`, `run.model` from the run line of `config/recording`
/// ("Steady state at 2000 rpm, …, elastic bearings, model: ….").
fn run_settings(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if let Some(rest) = text.split_once(" at ").map(|(_, r)| r) {
        if let Some((rpm, _)) = rest.split_once(" rpm") {
            out.push(("run.rpm".to_string(), rpm.trim().to_string()));
        }
    }
    for b in ["stiff", "elastic"] {
        if text.contains(&format!("{b} bearings")) {
            out.push(("run.bearings".to_string(), b.to_string()));
        }
    }
    if let Some((_, model)) = text.split_once("model: ") {
        let model = model.lines().next().unwrap_or("").trim_end_matches('.');
        out.push(("run.model".to_string(), model.to_string()));
    }
    out
}

/// Rows `| label | rpm | ω |` of the `analysis/critical_speeds` table.
fn critical_table(text: &str) -> Vec<Scalar> {
    text.lines()
        .filter_map(|line| {
            let cells: Vec<&str> = line
                .trim()
                .trim_matches('|')
                .split('|')
                .map(str::trim)
                .collect();
            let [label, rpm, _] = cells.as_slice() else {
                return None;
            };
            Some(Scalar {
                name: format!("critical_speed/{label}"),
                unit: "rpm",
                value: rpm.parse().ok()?,
            })
        })
        .collect()
}

/// Reads a recording (see the module doc).
pub fn read(path: &Path, run_axis: RunAxis) -> Result<Dataset, CompareError> {
    let bad = |reason: String| CompareError::unreadable(path, reason);
    let file = std::fs::File::open(path).map_err(|e| bad(e.to_string()))?;
    let size = file.metadata().map_err(|e| bad(e.to_string()))?.len();
    let mut messages = DecoderApp::decode_eager(BufReader::new(file))
        .map_err(|e| bad(format!("not a Rerun recording: {e}")))?;
    let mut collected = Collected::default();
    for msg in messages.by_ref() {
        let msg = msg.map_err(|e| bad(format!("corrupt recording: {e}")))?;
        if let LogMsg::ArrowMsg(store, arrow) = msg {
            if !store.is_recording() {
                continue;
            }
            let chunk = Chunk::from_arrow_msg(&arrow)
                .map_err(|e| bad(format!("corrupt recording chunk: {e}")))?;
            collected.add(&chunk, run_axis);
        }
    }
    let read = messages.num_bytes_processed();
    if read < size {
        return Err(bad(format!(
            "truncated recording: it ends inside a message ({read} of {size} bytes decode)"
        )));
    }
    let footers = messages
        .rrd_manifests()
        .map_err(|e| bad(format!("corrupt footer: {e}")))?;
    if footers.is_empty() {
        return Err(bad(
            "truncated recording: no end-of-stream footer (an interrupted write?)".to_string(),
        ));
    }
    collected.into_dataset(path, run_axis)
}

/// Writes both datasets overlaid to `target` (atomically): `baseline/{signal}` as a thin grey
/// line, `current/{signal}` as a wider coloured line, and `difference/{signal}` = current −
/// baseline at the baseline's samples inside the overlap, all on the compared timeline (`time`
/// [s], `pinion_angle` [m°] or `rpm`) and after the same alignment and `--signals` selection as
/// the comparison. (Rerun 0.36's `SeriesLines` has colours, widths and names but no dash pattern,
/// so the baseline is told apart by colour and width.) Returns the file size [bytes].
pub fn write_overlay(
    target: &Path,
    baseline: &Dataset,
    current: &Dataset,
    options: &super::Options,
) -> Result<u64, CompareError> {
    let fail = |e: crate::Error| CompareError::unreadable(target, e);
    let (mut b, mut c) = (baseline.clone(), current.clone());
    if options.align == super::Align::Start {
        b.align_start();
        c.align_start();
    }
    b.select(&options.signals);
    c.select(&options.signals);
    let (rec, storage) = crate::record::memory_recording().map_err(fail)?;
    let axis = b.axis;
    let overlap = match (b.range(), c.range()) {
        (Some(x), Some(y)) => (x.0.max(y.0), x.1.min(y.1)),
        _ => (f64::INFINITY, f64::NEG_INFINITY),
    };
    let grey = [150, 150, 150];
    for s in &b.signals {
        send(
            &rec,
            &format!("baseline/{}", s.name),
            axis,
            &s.x,
            &s.y,
            grey,
            1.0,
        )
        .map_err(fail)?;
    }
    for s in &c.signals {
        send(
            &rec,
            &format!("current/{}", s.name),
            axis,
            &s.x,
            &s.y,
            [31, 119, 180],
            2.0,
        )
        .map_err(fail)?;
        if let Some(base) = b.signals.iter().find(|x| x.name == s.name) {
            let (x, d): (Vec<f64>, Vec<f64>) = base
                .x
                .iter()
                .zip(&base.y)
                .filter(|(x, _)| (overlap.0..=overlap.1).contains(*x))
                .filter_map(|(&x, &yb)| Some((x, super::align::value_at(s, x)? - yb)))
                .unzip();
            if !x.is_empty() {
                send(
                    &rec,
                    &format!("difference/{}", s.name),
                    axis,
                    &x,
                    &d,
                    [214, 39, 40],
                    1.5,
                )
                .map_err(fail)?;
            }
        }
    }
    crate::record::save_atomically(target, &storage).map_err(fail)
}

/// One series, its style static, its values column-wise.
fn send(
    rec: &rerun::RecordingStream,
    path: &str,
    axis: Axis,
    x: &[f64],
    y: &[f64],
    [r, g, bl]: [u8; 3],
    width: f32,
) -> crate::Result<()> {
    rec.log_static(
        path,
        &rerun::SeriesLines::new()
            .with_names([path])
            .with_colors([rerun::Color::from_rgb(r, g, bl)])
            .with_widths([width]),
    )
    .map_err(|e| crate::record::sdk_error(path, e))?;
    let time = match axis {
        Axis::Time => rerun::TimeColumn::new_duration_secs(paths::TIME, x.iter().copied()),
        Axis::PinionAngle => rerun::TimeColumn::new_sequence(
            paths::PINION_ANGLE,
            x.iter().map(|d| (d * 1000.0).round() as i64),
        ),
        Axis::Rpm => {
            rerun::TimeColumn::new_sequence(paths::RPM, x.iter().map(|n| n.round() as i64))
        }
    };
    let columns = rerun::Scalars::new(y.iter().copied())
        .columns_of_unit_batches()
        .map_err(|e| crate::record::sdk_error(path, e))?;
    rec.send_columns(path, [time], columns)
        .map_err(|e| crate::record::sdk_error(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_run_line_of_the_recording_document_gives_speed_bearings_and_model() {
        let text =
            "# Recording\n\nSteady state at 2000 rpm, 3 mesh cycles recorded after 40 cycles \
                    (converged: true), μ = 0.05, elastic bearings, model: linear stand-in.\n";
        let s: BTreeMap<String, String> = run_settings(text).into_iter().collect();
        assert_eq!(s["run.rpm"], "2000");
        assert_eq!(s["run.bearings"], "elastic");
        assert_eq!(s["run.model"], "linear stand-in");
    }

    #[test]
    fn the_critical_speed_table_is_read_row_by_row() {
        let text = "| mode | rpm | ω_p [rad/s] |\n|---|---|---|\n| ω_n,1 | 4526 | 474.0 |\n";
        let s = critical_table(text);
        assert_eq!(s.len(), 1);
        assert_eq!(
            (s[0].name.as_str(), s[0].value),
            ("critical_speed/ω_n,1", 4526.0)
        );
    }
}
