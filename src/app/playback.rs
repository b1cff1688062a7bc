//! Playback of the run's frames: the cursor, its controls and the keyboard shortcuts.

use super::command::Command;
use crate::render::View;
use crate::scene::SceneFrame;
use eframe::egui;
// std's Instant panics in a browser (wasm32); web_time is std's natively.
use web_time::Instant;

/// Playback of the run's frames.
pub(super) struct Playback {
    pub(super) playing: bool,
    /// Wall-clock seconds per simulated second.
    pub(super) slow_motion: f64,
    /// Frame position (fractional while playing).
    pub(super) cursor: f64,
    pub(super) last_tick: Option<Instant>,
}

impl Playback {
    /// The frame shown, of `n`.
    pub(super) fn index(&self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.cursor.floor().max(0.0) as usize).min(n - 1)
        }
    }

    /// Pauses and moves `by` frames, wrapping around.
    pub(super) fn step(&mut self, by: i64, n: usize) {
        if n > 0 {
            self.playing = false;
            self.cursor = (self.index(n) as f64 + by as f64).rem_euclid(n as f64);
        }
    }

    /// Pauses on frame `index`.
    pub(super) fn seek(&mut self, index: usize) {
        self.playing = false;
        self.cursor = index as f64;
    }

    /// Moves the cursor by the wall-clock time since the last call, slowed down.
    pub(super) fn advance(&mut self, frames: &[SceneFrame]) {
        let now = Instant::now();
        let dt = self
            .last_tick
            .map_or(0.0, |t| now.duration_since(t).as_secs_f64())
            .min(0.1);
        self.last_tick = Some(now);
        let n = frames.len();
        if !self.playing || n < 2 {
            return;
        }
        // Simulated time per frame.
        let dt_frame = (frames[n - 1].time - frames[0].time) / (n - 1) as f64;
        if dt_frame.is_nan() || dt_frame <= 0.0 {
            return;
        }
        self.cursor += dt / self.slow_motion.max(1.0) / dt_frame;
        self.cursor = self.cursor.rem_euclid(n as f64);
    }
}

/// Play/pause, single steps and the frame slider (`frames` frames in the run).
pub(super) fn playback_controls(
    ui: &mut egui::Ui,
    playback: &Playback,
    frames: usize,
    commands: &mut Vec<Command>,
) {
    ui.horizontal(|ui| {
        let play = ui.button(if playback.playing { "Pause" } else { "Play" });
        super::marks::mark(ui.ctx(), super::marks::PLAY_PAUSE, play.rect);
        if play.clicked() {
            commands.push(Command::TogglePlay);
        }
        if ui.button("< step").on_hover_text("step back").clicked() {
            commands.push(Command::Step(-1));
        }
        if ui.button("step >").on_hover_text("single step").clicked() {
            commands.push(Command::Step(1));
        }
    });
    // Counted from 1, as the scene's readout counts them ("frame i/n").
    if frames > 1 {
        let mut number = playback.index(frames) + 1;
        if ui
            .add(egui::Slider::new(&mut number, 1..=frames).text("frame"))
            .changed()
        {
            commands.push(Command::Seek(number - 1));
        }
    }
}

/// Space: play/pause; ← →: single step; P / M: whole pair / mesh zone.
pub(super) fn keyboard(ctx: &egui::Context, frames: usize) -> Vec<Command> {
    let mut commands = Vec::new();
    if ctx.egui_wants_keyboard_input() {
        return commands;
    }
    ctx.input(|i| {
        if i.key_pressed(egui::Key::Space) {
            commands.push(Command::TogglePlay);
        }
        if frames > 0 && i.key_pressed(egui::Key::ArrowRight) {
            commands.push(Command::Step(1));
        }
        if frames > 0 && i.key_pressed(egui::Key::ArrowLeft) {
            commands.push(Command::Step(-1));
        }
        if i.key_pressed(egui::Key::P) {
            commands.push(Command::FrameView(View::Pair));
        }
        if i.key_pressed(egui::Key::M) {
            commands.push(Command::FrameView(View::Mesh));
        }
    });
    commands
}
