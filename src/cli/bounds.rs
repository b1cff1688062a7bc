//! clap value parsers for the shared bounds of [`gearscope::config::limits`]: a value outside
//! is refused while the command line is parsed, before any work, and clap's message names the
//! flag as the user typed it (`invalid value '1e12' for '--rpm <RPM>': allowed [1, 20000] rpm`),
//! exit code 2.

use gearscope::config::limits::{self, CountRange, RealRange};

fn real(s: &str, range: RealRange) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("not a number; allowed {}", range.describe()))?;
    if range.contains(v) {
        Ok(v)
    } else {
        Err(format!("allowed {}", range.describe()))
    }
}

fn count(s: &str, range: CountRange) -> Result<u64, String> {
    let v: u64 = s
        .trim()
        .parse()
        .map_err(|_| format!("not a whole number; allowed {}", range.describe()))?;
    if range.contains(v) {
        Ok(v)
    } else {
        Err(format!("allowed {}", range.describe()))
    }
}

/// Pinion speed [rpm].
pub fn rpm(s: &str) -> Result<f64, String> {
    real(s, limits::PINION_SPEED_RPM)
}

/// Speed step of a sweep [rpm].
pub fn sweep_step(s: &str) -> Result<f64, String> {
    real(s, limits::SWEEP_STEP_RPM)
}

/// Largest time step [s].
pub fn max_time_step(s: &str) -> Result<f64, String> {
    real(s, limits::MAX_TIME_STEP_S)
}

/// Deflection exaggeration.
#[cfg(any(feature = "gui", feature = "rerun"))]
pub fn exaggeration(s: &str) -> Result<f64, String> {
    real(s, limits::DEFLECTION_EXAGGERATION)
}

/// Mesh cycles of the drawn path of contact.
#[cfg(feature = "rerun")]
pub fn contact_path_cycles(s: &str) -> Result<f64, String> {
    real(s, limits::CONTACT_PATH_CYCLES)
}

macro_rules! count_parser {
    ($(#[$doc:meta])* $name:ident, $range:expr, $t:ty) => {
        $(#[$doc])*
        #[allow(dead_code)] // each subcommand's feature decides which parsers it uses
        pub fn $name(s: &str) -> Result<$t, String> {
            count(s, $range).map(|v| v as $t)
        }
    };
}

count_parser!(
    /// Mesh cycles of output.
    output_cycles, limits::OUTPUT_CYCLES, usize);
count_parser!(
    /// Mesh cycles allowed to reach steady state.
    max_cycles, limits::MAX_SETTLE_CYCLES, usize);
count_parser!(
    /// Positions over a mesh cycle.
    positions, limits::POSITIONS, usize);
count_parser!(
    /// Harmonics.
    harmonics, limits::HARMONICS, usize);
count_parser!(
    /// Worker threads (0: one per core).
    threads, limits::THREADS, usize);
count_parser!(
    /// Frames per mesh cycle.
    frames_per_cycle, limits::FRAMES_PER_CYCLE, usize);
count_parser!(
    /// Image width or height [px].
    image_side, limits::IMAGE_SIDE_PX, u32);

/// Brake torque of a TE map [N m].
pub fn te_map_torque(s: &str) -> Result<f64, String> {
    real(s, limits::TE_MAP_TORQUE_N_M)
}

/// Pinion revolutions of a static analysis.
pub fn revolutions(s: &str) -> Result<f64, String> {
    real(s, limits::STATIC_REVOLUTIONS)
}

count_parser!(
    /// Torques of a TE map.
    te_map_steps, limits::TE_MAP_STEPS, usize);
