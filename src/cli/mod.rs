//! Subcommands of the `gearscope` binary: each parses its flags (clap) and prints what the library
//! computes, human-readable by default and machine-readable with `--json`/`--csv`.

pub mod contact;
#[cfg(feature = "gui")]
pub mod explore;
pub mod friction_estimate;
pub mod geometry;
pub mod modes;
#[cfg(feature = "rerun")]
pub mod record;
pub mod run;
#[cfg(feature = "gui")]
pub mod snapshot;
pub mod static_mesh;
pub mod stiffness;
pub mod sweep;
