//! The run's contact events ([`crate::analysis::events`]) in the explorer: a list in
//! the side panel (kind, time, tooth pair, distance from the line of action, approach speed,
//! force; the whole event on hover) whose rows jump to that instant, marks at their angles on the
//! run plots, and rings at their places in the scene.

use super::worker::RunEvents;
use crate::analysis::events::{ContactEvent, EventKind};
use crate::scene::SceneFrame;
use eframe::egui;

/// The colour of an event kind, as the recording draws it ([`crate::scene::event_colour`]).
pub fn colour(kind: EventKind) -> egui::Color32 {
    let [r, g, b, a] = crate::scene::event_colour(kind);
    egui::Color32::from_rgba_unmultiplied(r, g, b, a)
}

/// Whether an event is listed and marked: a change of the number of loaded pairs comes at the
/// instant of the entry or exit that causes it, so it is left out.
pub fn is_shown(e: &ContactEvent) -> bool {
    e.kind != EventKind::PairsInContactChanged
}

/// The frame closest to the event: by time where the event has one (a run), else by pinion
/// angle (the static analysis). `None` without frames.
pub fn nearest_frame(frames: &[SceneFrame], e: &ContactEvent) -> Option<usize> {
    let distance = |f: &SceneFrame| match e.time {
        Some(t) => (f.time - t).abs(),
        None => (f.pinion_angle - e.pinion_angle).abs(),
    };
    frames
        .iter()
        .enumerate()
        .min_by(|(_, a), (_, b)| distance(a).total_cmp(&distance(b)))
        .map(|(i, _)| i)
}

/// The list, with a row per shown event. Returns the frame the user asked to see: the nearest
/// frame of the event whose row was clicked.
pub fn events_ui(ui: &mut egui::Ui, events: &RunEvents, frames: &[SceneFrame]) -> Option<usize> {
    let events = match events {
        Ok(events) => events,
        Err(why) => {
            ui.colored_label(
                egui::Color32::from_rgb(235, 110, 110),
                format!("events not located: {why}"),
            );
            return None;
        }
    };
    let shown: Vec<&ContactEvent> = events.iter().filter(|e| is_shown(e)).collect();
    if shown.is_empty() {
        ui.label("no contact events in this run");
        return None;
    }
    ui.label(format!(
        "{} events; click one to show that instant",
        shown.len()
    ));
    let mut seek = None;
    egui::Grid::new("contact_events")
        .striped(true)
        .num_columns(6)
        .show(ui, |ui| {
            for h in [
                "event",
                "time [ms]",
                "pair p/g",
                "off LoA [mm]",
                "Δv_n [m/s]",
                "ΣF [N]",
            ] {
                ui.strong(h);
            }
            ui.end_row();
            for e in shown {
                let row = ui
                    .add(egui::Button::new(
                        egui::RichText::new(e.kind.name()).color(colour(e.kind)),
                    ))
                    .on_hover_text(e.summary());
                ui.label(
                    e.time
                        .map_or("static".to_string(), |t| format!("{:.4}", t * 1e3)),
                );
                ui.label(format!("{}/{}", e.pinion_tooth, e.gear_tooth));
                ui.label(format!("{:.3}", e.distance_from_line_of_action * 1e3));
                ui.label(format!("{:.4}", e.normal_velocity));
                ui.label(format!("{:.0}", e.total_force));
                ui.end_row();
                if row.clicked() {
                    seek = nearest_frame(frames, e);
                }
            }
        });
    seek
}

/// Marks for the run plots: (pinion angle [deg], kind) of each shown event.
pub fn plot_marks(events: &RunEvents) -> Vec<(f64, EventKind)> {
    events.as_ref().map_or_else(
        |_| Vec::new(),
        |events| {
            events
                .iter()
                .filter(|e| is_shown(e))
                .map(|e| (e.pinion_angle.to_degrees(), e.kind))
                .collect()
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactKind;

    fn event(time: Option<f64>, pinion_angle: f64) -> ContactEvent {
        ContactEvent {
            time,
            pinion_angle,
            kind: EventKind::Entry,
            pinion_tooth: 0,
            gear_tooth: 0,
            contact_type: ContactKind::InvoluteInvolute,
            back_flank: false,
            point: [0.0, 0.0],
            distance_from_line_of_action: 0.0,
            roll_length_pinion: 0.0,
            roll_length_gear: 0.0,
            normal_velocity: 0.0,
            total_force: 0.0,
            peak_force: None,
            pairs_in_contact: 1,
        }
    }

    fn frames() -> Vec<SceneFrame> {
        (0..10)
            .map(|i| SceneFrame {
                time: 1e-4 * i as f64,
                // Angles that do not follow time, so that the two lookups differ.
                pinion_angle: -0.01 * i as f64,
                ..SceneFrame::default()
            })
            .collect()
    }

    #[test]
    fn a_timed_event_jumps_to_the_frame_nearest_in_time_a_static_one_nearest_in_angle() {
        let f = frames();
        assert_eq!(nearest_frame(&f, &event(Some(3.4e-4), 0.0)), Some(3));
        assert_eq!(nearest_frame(&f, &event(Some(3.6e-4), 0.0)), Some(4));
        assert_eq!(nearest_frame(&f, &event(None, -0.062)), Some(6));
        assert_eq!(nearest_frame(&[], &event(None, 0.0)), None);
    }

    #[test]
    fn pair_count_changes_are_not_marked_and_failed_events_give_no_marks() {
        let mut changed = event(None, 0.1);
        changed.kind = EventKind::PairsInContactChanged;
        let marks = plot_marks(&Ok(vec![event(None, 0.2), changed]));
        assert_eq!(marks, vec![(0.2f64.to_degrees(), EventKind::Entry)]);
        assert!(plot_marks(&Err("no".into())).is_empty());
    }
}
