//! Export of the current run as a Rerun recording (features `gui` + `rerun`): the same logging
//! helpers as `gearscope record`, so the file matches what the headless mode writes (contact
//! events and the flank modification included).

use super::worker::RunResult;
use crate::record::{self, CriticalSpeed, RecordSettings};
use std::path::Path;

/// Writes `run` to `path` (temporary name, renamed when complete); returns the size in bytes.
pub fn write_recording(path: &Path, run: &RunResult) -> crate::Result<u64> {
    let scene = &run.source.scene;
    let params = &run.request.params;
    let settings = RecordSettings {
        reference_force: params.drive.brake_torque / scene.gear_circles.base_radius,
        ..RecordSettings::default()
    };
    let critical: Vec<CriticalSpeed> = run
        .critical_speeds
        .iter()
        .enumerate()
        .map(|(i, c)| CriticalSpeed {
            key: format!("mode_{i}"),
            label: c.name.to_string(),
            rpm: c.rpm(),
        })
        .collect();
    let (rec, storage) = record::memory_recording()?;
    record::log_blueprint(&rec, scene)?;
    record::log_config(&rec, params, &settings, &run.description)?;
    record::log_critical_speeds(
        &rec,
        &critical,
        "Eqs 41–43 with the run's mean mesh stiffness.",
    )?;
    record::log_static(&rec, scene, &settings)?;
    record::log_modification(&rec, params)?;
    let summary = record::log_frames(&rec, scene, &run.frames, &settings)?;
    // Events the explorer could not locate are left out, as they are left out of its list.
    if let Ok(events) = &run.events {
        record::log_events(&rec, events, summary.time_span(&run.frames))?;
    }
    record::save_atomically(path, &storage)
}
