//! The wgpu gear-scene renderer, shared by the window and the offscreen path (feature `gui`).
//!
//! Input is only [`crate::scene`]: a [`SceneStatic`](crate::scene::SceneStatic) (outlines in each
//! gear's local frame, circles, line of action) and a [`SceneFrame`](crate::scene::SceneFrame)
//! (poses, deflections, contacts). The pipeline, in data-flow order:
//! - [`camera`]: world metres ↔ pixels (f64), pan, zoom about the cursor, "pair" and "mesh" views;
//! - [`refine`]: adaptive refinement of outlines in screen space (smooth tip roundings at any zoom);
//! - [`draw_list`]: the frame as GPU primitives in pixels (fills, lines, discs);
//! - [`gpu`]: pipelines (`shaders/*.wgsl`, one per pipeline), the multisampled target;
//! - [`offscreen`]: headless device, readback, PNG; [`callback`]: the egui paint callback.
//!
//! Frames and sign conventions are the crate's (see [`crate::scene`]): world x right, y up,
//! metres; the pinion's undeflected centre at the origin, the gear's at (a_0, 0); poses map each
//! gear's local outline into the world, `world = centre + R(angle)·local`, and the pinion turns
//! counter-clockwise (Γ_p > 0), the gear clockwise (its pose angle is −Γ_g). Bearing deflections
//! are drawn multiplied by [`RenderOptions::exaggeration`] (the scene's world-frame deflection
//! vectors, so the bearing frames of Fig. 4 never enter here); the contact point moves with the
//! mean of the two gears' exaggerated displacements. Pixels: origin top-left, y down.

pub mod callback;
pub mod camera;
pub mod draw_list;
pub mod gpu;
pub mod offscreen;
pub mod refine;
pub mod style;

pub use camera::{Camera, View};
pub use draw_list::{Builder, DrawList, SceneInput};
pub use offscreen::{Headless, Image, RenderError};
pub use style::{Palette, RenderOptions};
