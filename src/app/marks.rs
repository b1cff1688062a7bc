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
