//! Where named widgets were drawn (automation hooks): the web page publishes them so that a
//! headless browser can click the *Speed sweep* tab and *Run sweep* like a user
//! (tests/web_page.rs), and tests can find a widget without guessing its place.

use eframe::egui;

/// The widgets marked.
pub const SWEEP_TAB: &str = "sweep_tab";
pub const RUN_SWEEP: &str = "run_sweep";
pub const CANCEL_SWEEP: &str = "cancel_sweep";
pub const PLAY_PAUSE: &str = "play_pause";
/// The scene view (drawn once a run has arrived).
pub const SCENE: &str = "scene";
/// The left panel's visible part (its scroll area's clip rectangle): a widget is clickable
/// where it lies inside it (else the driver scrolls).
pub const CONTROLS: &str = "controls";
/// The left panel itself (its right edge is the resize handle).
pub const CONTROLS_PANEL: &str = "controls_panel";
/// The headers of the left panel's *Parameters* and *Export* sections.
pub const PARAMETERS: &str = "parameters";
pub const EXPORT: &str = "export";
/// The parameter editor's *Apply*, and the browser's *Open TOML…* and *Download TOML*.
pub const APPLY_PARAMS: &str = "apply_params";
pub const OPEN_TOML: &str = "open_toml";
pub const DOWNLOAD_TOML: &str = "download_toml";
/// The export section's *Export traces (CSV)* and *Screenshot (PNG)*.
pub const EXPORT_CSV: &str = "export_csv";
pub const SCREENSHOT_PNG: &str = "screenshot_png";

/// The header of the parameter editor's section `name` (e.g. "section.pinion").
pub fn section(name: &str) -> String {
    format!("section.{name}")
}

/// The *browse* button of the path field `key` (e.g. "browse.pinion.modification.profile_deviation_csv").
pub fn browse(key: &str) -> String {
    format!("browse.{key}")
}

fn id(name: &str) -> egui::Id {
    egui::Id::unique(("gearscope-mark", name))
}

/// Records that `name` was drawn at `rect` [pt] in this frame.
pub fn mark(ctx: &egui::Context, name: &str, rect: egui::Rect) {
    let frame = ctx.cumulative_frame_nr();
    ctx.data_mut(|d| d.insert_temp(id(name), (rect, frame)));
}

/// Where `name` was drawn in this or the previous frame [pt]; `None` if it was not.
pub fn get(ctx: &egui::Context, name: &str) -> Option<egui::Rect> {
    let now = ctx.cumulative_frame_nr();
    ctx.data(|d| d.get_temp::<(egui::Rect, u64)>(id(name)))
        .filter(|(_, frame)| frame + 1 >= now)
        .map(|(rect, _)| rect)
}
