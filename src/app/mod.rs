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
//! - [`params_panel`], [`plots`], [`sweep_panel`], [`events_panel`]: the parameter editor, the
//!   live plots, the speed sweep, the run's contact events;
//! - [`analysis_tabs`]: the plot panel's Spectrum, Waterfall, Campbell and Dynamic factor tabs;
//! - [`scene_view`]: the central view (camera input, the paint callback, the overlay);
//! - [`explorer`]: the eframe application and its window.

pub mod analysis_tabs;
#[cfg(target_arch = "wasm32")]
pub mod browser;
pub mod events_panel;
pub mod explorer;
#[cfg(feature = "rerun")]
pub mod export;
pub mod legend;
pub mod marks;
pub mod params_panel;
pub mod plot_axes;
pub mod plot_tabs;
pub mod plots;
pub mod scene_view;
pub mod snapshot;
pub mod source;
pub mod sweep_panel;
pub mod worker;

#[cfg(not(target_arch = "wasm32"))]
pub use explorer::run_native;
pub use explorer::{ExploreOptions, ExplorerApp};
