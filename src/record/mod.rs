//! Rerun recordings of the scene and traces (feature `rerun`): the headless counterpart of the
//! explorer, drawn from [`crate::scene`] and nothing else.
//!
//! One `log_*` helper per logged thing, each taking the [`rerun::RecordingStream`] explicitly
//! (the style of Rerun's own Rust examples). What never changes goes through `log_static`
//! ([`log_static`], [`log_config`], [`log_critical_speeds`], [`log_blueprint`]); what changes per
//! solver output step is logged per decimated frame ([`log_frames`]); the scalar traces go
//! column-wise with `send_columns`; a speed sweep goes on its own `rpm` timeline ([`log_sweep`]),
//! its waterfall too ([`log_waterfall`]); a run's spectra are static bar charts
//! ([`log_run_spectra`]).
//! [`save_atomically`] writes a finished recording to a temporary name and renames it, and
//! [`connect`] streams to a running viewer.
//!
//! # Frames and units
//! * World frame (see [`crate::scene`]): x right, y up, metres; the pinion's undeflected centre at
//!   (0, 0), the gear's at (a_0, 0); the pinion drives counter-clockwise. Rerun's 2-D view draws y
//!   downwards, so the entity `world` carries one static transform, a reflection y → −y, and the
//!   blueprint's 2-D view has its origin at the root `/`: all data below `world` stay in the crate's
//!   world frame, y up, and appear upright.
//! * Each gear's entity (`world/pinion`, `world/gear`) carries its [`crate::scene::Pose`] as a
//!   `Transform3D` (translation in the plane, rotation about +z by the pose angle: +Γ_p for the
//!   pinion, −Γ_g for the gear), so its outline and circles are logged once, statically, in the
//!   gear's local frame. The translation is the nominal centre plus
//!   [`RecordSettings::deflection_exaggeration`] × the true bearing deflection; contact points,
//!   arrows and the path of contact are logged at their true world positions.
//! * Lengths in metres, forces in newtons, stiffness in N/m, angles of the poses in radians. Rerun
//!   stores positions as `f32` (≈ 6 nm at 0.1 m, far below what is drawn); scalars stay `f64`.
//!
//! # Timelines
//! * `time`: simulated time, a duration timeline in seconds.
//! * `pinion_angle`: Γ_p in **millidegrees**, a sequence timeline (Rerun timelines are integers;
//!   one millidegree resolves 18 000 steps per mesh cycle of the 20-tooth pinion).
//! * `rpm`: pinion speed of a sweep, a sequence timeline in whole rpm.
//!
//! # Entity paths (an interface: docs/recordings.md lists them)
//! See [`paths`].

mod blueprint;
mod events;
pub mod paths;
mod scene_log;
mod settings;
mod sink;
pub mod size;
pub mod spectra;
pub mod style;
mod sweep_curves;
mod traces;

pub use blueprint::{log_blueprint, MESH_VIEW};
pub use events::{log_events, log_modification};
pub use scene_log::{log_config, log_frame, log_frames, log_static, ContactTrail};
pub use settings::{decimate, RecordSettings};
pub use sink::{
    connect, finish_stream, memory_recording, save_atomically, write_atomically, write_rrd,
    APPLICATION_ID,
};
pub use spectra::{log_run_spectra, log_waterfall};
pub use sweep_curves::{log_critical_speeds, log_sweep, CriticalSpeed, SweepPoint};
pub use traces::log_traces;

/// What [`log_frames`] logged.
#[derive(Debug, Clone, PartialEq)]
pub struct FramesSummary {
    /// Indices of the source frames that were logged (after decimation).
    pub logged: Vec<usize>,
    /// Entity paths of the per-tooth-pair traces that were created.
    pub tooth_pair_entities: Vec<String>,
}

impl FramesSummary {
    /// The times [s] of the first and the last logged frame of `frames` (the frames given to
    /// [`log_frames`]); `None` when none was logged.
    pub fn time_span(&self, frames: &[crate::scene::SceneFrame]) -> Option<(f64, f64)> {
        let time = |i: &usize| frames.get(*i).map(|f| f.time);
        Some((time(self.logged.first()?)?, time(self.logged.last()?)?))
    }
}

/// Converts an angle in radians into the `pinion_angle` timeline's integer millidegrees.
pub fn millidegrees(angle_rad: f64) -> i64 {
    (angle_rad.to_degrees() * 1000.0).round() as i64
}

/// Sends one scalar series to `path` column-wise: its `style` (`SeriesLines` or `SeriesPoints`)
/// as static data, then `values` in unit batches at the times of the `timelines` (one entry per
/// value). The one sender of the run's traces ([`log_traces`]), the sweep's curves and markers
/// ([`log_sweep`]) and the waterfall's series ([`log_waterfall`]).
fn send_scalar_series(
    rec: &rerun::RecordingStream,
    path: &str,
    style: &impl rerun::AsComponents,
    timelines: impl IntoIterator<Item = rerun::TimeColumn>,
    values: impl IntoIterator<Item = f64>,
) -> crate::Result<()> {
    rec.log_static(path, style)
        .map_err(|e| sdk_error(path, e))?;
    let columns = rerun::Scalars::new(values)
        .columns_of_unit_batches()
        .map_err(|e| sdk_error(path, e))?;
    rec.send_columns(path, timelines, columns)
        .map_err(|e| sdk_error(path, e))
}

/// Maps a Rerun SDK error into the crate's error, saying what was being logged.
pub(crate) fn sdk_error(
    what: impl Into<String>,
    err: impl std::error::Error + Send + Sync + 'static,
) -> crate::Error {
    crate::Error::recording(what, err)
}
