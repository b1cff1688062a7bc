//! The interactive explorer (eframe/egui, feature `gui`), and what it shares with the offscreen
//! snapshot.
//!
//! - [`source`]: scenes from the solver (geometry, contacts, poses);
//! - [`snapshot`]: one scene rendered offscreen (`gearscope snapshot`);
//! - [`worker`]: the solver on a background thread (the UI never blocks);
//! - [`params_panel`], [`plots`]: the parameter editor and the live plots;
//! - [`explorer`]: the eframe application and its window.

pub mod explorer;
pub mod params_panel;
pub mod plots;
pub mod snapshot;
pub mod source;
pub mod worker;

pub use explorer::{run_native, ExploreOptions, ExplorerApp};
