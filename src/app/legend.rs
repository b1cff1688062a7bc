//! Plot legends drawn in a row above the plot frame, so that they never cover a curve.
//!
//! egui_plot's own legend sits inside the frame (a corner of it), where it hides whatever the
//! curves do there — in the sweep plot, often a peak. Here each plot draws its legend first, as a
//! row of toggles outside the frame (click an entry to hide or show its series, as egui_plot's
//! legend does), and then the plot with the series that are not hidden, each in the colour its
//! entry shows. Where a legend and its plot were drawn is recorded ([`super::marks`]) under
//! [`legend_mark`] and [`frame_mark`], for the tests.

use eframe::egui;
use std::collections::BTreeSet;

/// One series of a plot as its legend shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub name: String,
    pub colour: egui::Color32,
}

impl Entry {
    pub fn new(name: impl Into<String>, colour: egui::Color32) -> Self {
        Self {
            name: name.into(),
            colour,
        }
    }
}

/// The names of the series a user has hidden in the plot `plot_id`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Hidden(BTreeSet<String>);

impl Hidden {
    /// Whether the series `name` is hidden.
    pub fn hides(&self, name: &str) -> bool {
        self.0.contains(name)
    }

    /// Hides a shown series, shows a hidden one.
    pub fn toggle(&mut self, name: &str) {
        if !self.0.remove(name) {
            self.0.insert(name.to_owned());
        }
    }
}

/// The mark name of the legend row of plot `plot_id`.
pub fn legend_mark(plot_id: &str) -> String {
    format!("legend:{plot_id}")
}

/// The mark name of the frame (the area inside the axes) of plot `plot_id`.
pub fn frame_mark(plot_id: &str) -> String {
    format!("plot frame:{plot_id}")
}

fn memory_id(plot_id: &str) -> egui::Id {
    egui::Id::unique(("gearscope-legend", plot_id))
}

/// Draws the legend row of plot `plot_id` (entries of the same name once, in their first
/// colour) and returns what is hidden after this frame's clicks. An entry is a selectable label
/// (selected = shown) after a swatch of its colour.
pub fn legend_row(ui: &mut egui::Ui, plot_id: &str, entries: &[Entry]) -> Hidden {
    let id = memory_id(plot_id);
    let mut hidden: Hidden = ui.data(|d| d.get_temp(id)).unwrap_or_default();
    let mut seen = BTreeSet::new();
    let row = ui.horizontal_wrapped(|ui| {
        for e in entries.iter().filter(|e| seen.insert(e.name.as_str())) {
            let (swatch, _) = ui.allocate_exact_size(egui::vec2(14.0, 10.0), egui::Sense::hover());
            let shown = !hidden.hides(&e.name);
            let colour = if shown {
                e.colour
            } else {
                e.colour.gamma_multiply(0.25)
            };
            ui.painter()
                .rect_filled(swatch.shrink2(egui::vec2(0.0, 3.0)), 1.0, colour);
            if ui.selectable_label(shown, e.name.as_str()).clicked() {
                hidden.toggle(&e.name);
            }
        }
    });
    super::marks::mark(ui.ctx(), &legend_mark(plot_id), row.response.rect);
    ui.data_mut(|d| d.insert_temp(id, hidden.clone()));
    hidden
}

/// Records where the frame of plot `plot_id` was drawn (`response.rect` of its `PlotResponse`).
pub fn mark_frame(ui: &egui::Ui, plot_id: &str, frame: egui::Rect) {
    super::marks::mark(ui.ctx(), &frame_mark(plot_id), frame);
}

#[cfg(test)]
mod tests {
    use super::Hidden;

    #[test]
    fn toggling_a_series_twice_shows_it_again() {
        let mut h = Hidden::default();
        assert!(!h.hides("pinion normal"));
        h.toggle("pinion normal");
        assert!(h.hides("pinion normal") && !h.hides("gear normal"));
        h.toggle("pinion normal");
        assert_eq!(h, Hidden::default());
    }
}
