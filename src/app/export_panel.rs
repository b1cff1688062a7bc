//! The export panel: the file name, the buttons that write the run or the window, and the last
//! result.

use super::command::Command;
use eframe::egui;
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

/// The export panel: the file name and the last result.
pub(super) struct ExportPanel {
    pub(super) path: String,
    pub(super) message: Option<String>,
    /// The screenshot asked for and not yet arrived: frames are asked for until it does (in a
    /// browser the picture comes back asynchronously, and a paused page draws no frame that
    /// would hand it over).
    pub(super) shot: Option<ShotOutcome>,
}

impl ExportPanel {
    /// The export path with its `.csv` replaced by `extension` (e.g. ".png").
    pub(super) fn sibling(&self, extension: &str) -> PathBuf {
        PathBuf::from(self.path.replace(".csv", extension))
    }

    /// The download's name: the last part of [`ExportPanel::sibling`].
    #[cfg(target_arch = "wasm32")]
    pub(super) fn file_name(&self, extension: &str) -> String {
        let p = self.sibling(extension);
        p.file_name().map_or_else(
            || format!("gearscope{extension}"),
            |n| n.to_string_lossy().into_owned(),
        )
    }
}

/// Whether a screenshot was saved; set once by egui's screenshot callback.
pub(super) type ShotOutcome = Arc<OnceLock<bool>>;

/// The export file name and the buttons that write the run (CSV, .rrd) or the window (PNG).
pub(super) fn export_controls(
    ui: &mut egui::Ui,
    export: &mut ExportPanel,
    commands: &mut Vec<Command>,
) {
    ui.horizontal(|ui| {
        let label = ui.label("file");
        ui.text_edit_singleline(&mut export.path)
            .labelled_by(label.id);
    });
    ui.horizontal(|ui| {
        let csv = ui.button("Export traces (CSV)");
        super::marks::mark(ui.ctx(), super::marks::EXPORT_CSV, csv.rect);
        if csv.clicked() {
            commands.push(Command::ExportCsv);
        }
        #[cfg(feature = "rerun")]
        if ui.button("Export run (Rerun .rrd)").clicked() {
            commands.push(Command::ExportRecording);
        }
        let png = ui.button("Screenshot (PNG)");
        super::marks::mark(ui.ctx(), super::marks::SCREENSHOT_PNG, png.rect);
        if png.clicked() {
            commands.push(Command::Screenshot(export.sibling(".png")));
        }
    });
    #[cfg(target_arch = "wasm32")]
    ui.weak(
        "In the browser the files are downloads. Rerun recordings (.rrd) need the desktop \
         build: `gearscope record` or the desktop explorer's Export.",
    );
    if let Some(m) = &export.message {
        ui.label(m.as_str());
    }
}
