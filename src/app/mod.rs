//! The interactive explorer (eframe/egui, feature `gui`).
