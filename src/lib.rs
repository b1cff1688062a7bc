//! gearscope: dynamic loads on spur gear teeth and elastic bearings after Vedmar & Andersson (2003).
//!
//! The modules follow the paper's method in the order data flows:
//! [`geometry`] → [`contact`] (eqs 1–17) → [`compliance`] (FE + Hertz, eqs 30–31) →
//! [`dynamics`] (eqs 18–29) → [`analysis`] (static, steady state, sweep, eqs 32–47) →
//! [`scene`] (what is drawn) → `record` (Rerun) / `render` + `app` (explorer).
//! The solver modules never depend on egui, wgpu or rerun.

pub mod analysis;
pub mod compare;
pub mod compliance;
pub mod config;
pub mod contact;
pub mod dynamics;
pub mod error;
pub mod geometry;
pub mod output;
pub mod params;
pub mod scene;

#[cfg(feature = "rerun")]
pub mod record;

#[cfg(feature = "gui")]
pub mod app;
#[cfg(feature = "gui")]
pub mod render;

/// The explorer as a web page (wasm32 only): `scripts/web.sh` builds it.
#[cfg(all(feature = "web", target_arch = "wasm32"))]
pub mod web;
#[cfg(all(target_arch = "wasm32", feature = "gui", not(feature = "web")))]
compile_error!("in a browser (wasm32) the explorer needs the `web` feature: see scripts/web.sh");

pub use error::{Error, Result};
pub use params::Params;
