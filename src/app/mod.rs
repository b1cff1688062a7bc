//! The interactive explorer (eframe/egui, feature `gui`), and what it shares with the offscreen
//! snapshot.
//!
//! - [`source`]: scenes from the solver (geometry, contacts, poses);
//! - [`snapshot`]: one scene rendered offscreen (`gearscope snapshot`);
//! - [`worker`]: the solver on a background thread, in a browser a Web Worker (the UI never
//!   blocks);
//! - `browser` (wasm32): downloads and the file dialog in place of the file system;
//! - [`marks`]: where named widgets were drawn (automation hooks);
//! - [`legend`], [`plot_axes`]: every plot's legend (a row above its frame) and its 1-2-5 ticks;
//! - the panels, one a file, each editing its own state and returning (or pushing) what the user
//!   asked for as a [`command::Command`]: [`params_panel`] (the parameter editor), [`run_panel`],
//!   [`playback`], [`display_panel`], [`export_panel`], [`sweep_panel`] (the speed sweep),
//!   [`events_panel`] (the run's contact events);
//! - [`plot_tabs`], [`plots`], [`analysis_tabs`]: the plot panel's tabs, the live run plots, and
//!   its Spectrum, Waterfall, Campbell and Dynamic factor tabs;
//! - [`scene_view`]: the central view (camera input, the paint callback, the overlay);
//! - [`explorer`]: the eframe application and its window, which composes the panels and carries
//!   out their commands in one place.

pub mod analysis_tabs;
#[cfg(target_arch = "wasm32")]
pub mod browser;
pub mod command;
pub mod display_panel;
pub mod events_panel;
pub mod explorer;
#[cfg(feature = "rerun")]
pub mod export;
pub mod export_panel;
pub mod legend;
pub mod marks;
pub mod params_panel;
pub mod playback;
pub mod plot_axes;
pub mod plot_tabs;
pub mod plots;
pub mod run_panel;
pub mod scene_view;
pub mod snapshot;
pub mod source;
pub mod sweep_panel;
pub mod worker;

#[cfg(not(target_arch = "wasm32"))]
pub use explorer::run_native;
pub use explorer::{ExploreOptions, ExplorerApp};
