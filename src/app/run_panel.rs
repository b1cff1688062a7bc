//! The run panel: what the next run computes (solver, mesh model, speed, friction, bearings) and
//! the playback's slow motion.

use super::command::Command;
use super::playback::Playback;
use super::worker::{ModelChoice, RunMode};
use eframe::egui;

/// The run panel's settings: what the next run computes.
pub(super) struct RunControls {
    pub(super) mode: RunMode,
    pub(super) model: ModelChoice,
    /// Pair stiffness of the linear stand-in model, kept while the FE model is chosen [N/m].
    pub(super) linear_stiffness: f64,
    /// Pinion speed [rpm].
    pub(super) speed_rpm: f64,
    pub(super) stiff_bearings: bool,
}

/// The run panel's grid: solver, mesh model, speed, friction, bearings, slow motion.
/// Its own settings change in place; a change that needs a new run pushes [`Command::Restart`].
pub(super) fn run_controls(
    ui: &mut egui::Ui,
    c: &mut RunControls,
    playback: &mut Playback,
    friction: f64,
    commands: &mut Vec<Command>,
) {
    let mut restart = false;
    egui::Grid::new("run").num_columns(2).show(ui, |ui| {
        ui.label("solver");
        egui::ComboBox::from_id_salt("mode")
            .selected_text(c.mode.name())
            .show_ui(ui, |ui| {
                for m in [RunMode::Dynamic, RunMode::Static, RunMode::Kinematic] {
                    restart |= ui.selectable_value(&mut c.mode, m, m.name()).changed();
                }
            });
        ui.end_row();
        ui.label("mesh model");
        restart |= model_choice(ui, c);
        ui.end_row();
        if let ModelChoice::Linear { pair_stiffness: k } = &mut c.model {
            let label = ui.label("pair stiffness [N/m]");
            if ui
                .add(egui::DragValue::new(k).range(1e6..=1e11).speed(1e6))
                .labelled_by(label.id)
                .changed()
            {
                c.linear_stiffness = *k;
                restart = true;
            }
            ui.end_row();
        }
        let label = ui.label("speed [rpm]");
        restart |= ui
            .add(
                egui::DragValue::new(&mut c.speed_rpm)
                    .range(
                        crate::config::limits::PINION_SPEED_RPM.min
                            ..=crate::config::limits::PINION_SPEED_RPM.max,
                    )
                    .speed(10.0),
            )
            .labelled_by(label.id)
            .on_hover_text("pinion speed")
            .changed();
        ui.end_row();
        let label = ui.label("friction μ");
        let mut mu = friction;
        if ui
            .add(
                egui::DragValue::new(&mut mu)
                    .range(0.0..=1.0)
                    .speed(0.005)
                    .max_decimals(3),
            )
            .labelled_by(label.id)
            .changed()
        {
            commands.push(Command::SetFriction(mu));
        }
        ui.end_row();
        let label = ui.label("stiff bearings");
        restart |= ui
            .checkbox(&mut c.stiff_bearings, "")
            .labelled_by(label.id)
            .changed();
        ui.end_row();
        let label = ui.label("slow motion ×");
        ui.add(
            egui::Slider::new(&mut playback.slow_motion, 1.0..=100_000.0)
                .logarithmic(true)
                .max_decimals(0),
        )
        .labelled_by(label.id)
        .on_hover_text("wall-clock seconds per simulated second");
        ui.end_row();
    });
    if restart {
        commands.push(Command::Restart);
    }
}

/// The mesh-model combo box; whether the choice changed.
pub(super) fn model_choice(ui: &mut egui::Ui, c: &mut RunControls) -> bool {
    let mut changed = false;
    let is_fe = matches!(c.model, ModelChoice::FiniteElement);
    egui::ComboBox::from_id_salt("model")
        .selected_text(if is_fe {
            "finite element + Hertz"
        } else {
            "linear stand-in"
        })
        .show_ui(ui, |ui| {
            if ui
                .selectable_label(is_fe, "finite element + Hertz")
                .clicked()
                && !is_fe
            {
                c.model = ModelChoice::FiniteElement;
                changed = true;
            }
            if ui.selectable_label(!is_fe, "linear stand-in").clicked() && is_fe {
                c.model = ModelChoice::Linear {
                    pair_stiffness: c.linear_stiffness,
                };
                changed = true;
            }
        });
    changed
}
