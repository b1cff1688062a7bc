//! Rerun recordings of the scene and traces (feature `rerun`).
