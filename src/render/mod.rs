//! The wgpu gear-scene renderer, shared by the window and the offscreen path (feature `gui`).
