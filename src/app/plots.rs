//! Live plots of the current run (egui_plot) and their CSV export.
//!
//! Tooth forces per tooth pair against the pinion angle (as the paper's Figs 6–7), bearing forces
//! of pinion and gear in the normal and frictional directions, overlap per tooth pair and the
//! transmission error; a vertical cursor line marks the frame shown in the scene, thin lines of
//! their kind's colour the run's contact events.

use super::legend::{legend_row, mark_frame, Entry, Hidden};
use super::plot_tabs::PlotTab;
use crate::analysis::events::EventKind;
use crate::scene::SceneFrame;
use eframe::egui;
use egui_plot::{Line, Plot, PlotPoints, VLine};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// Plot series of a run, x = pinion angle [deg].
#[derive(Debug, Clone, Default)]
pub struct Traces {
    /// Per pinion tooth: contiguous runs of (angle, force [N]).
    pub tooth_force: BTreeMap<i32, Vec<Vec<[f64; 2]>>>,
    /// Per pinion tooth: contiguous runs of (angle, overlap [µm]).
    pub overlap: BTreeMap<i32, Vec<Vec<[f64; 2]>>>,
    /// Pinion normal, pinion frictional, gear normal, gear frictional [N].
    pub bearing: [Vec<[f64; 2]>; 4],
    /// Transmission error [µm].
    pub transmission_error: Vec<[f64; 2]>,
}

impl Traces {
    pub fn from_frames(frames: &[SceneFrame]) -> Self {
        let mut t = Traces::default();
        let mut last_seen: BTreeMap<i32, usize> = BTreeMap::new();
        for (i, f) in frames.iter().enumerate() {
            let x = f.pinion_angle.to_degrees();
            for c in &f.contacts {
                let contiguous = last_seen.get(&c.pinion_tooth).is_some_and(|&j| j + 1 == i);
                for (map, y) in [
                    (&mut t.tooth_force, c.force),
                    (&mut t.overlap, c.overlap * 1e6),
                ] {
                    let runs = map.entry(c.pinion_tooth).or_default();
                    if !contiguous || runs.is_empty() {
                        runs.push(Vec::new());
                    }
                    if let Some(run) = runs.last_mut() {
                        run.push([x, y]);
                    }
                }
                last_seen.insert(c.pinion_tooth, i);
            }
            for (k, v) in [
                f.bearing_forces.pinion.normal,
                f.bearing_forces.pinion.frictional,
                f.bearing_forces.gear.normal,
                f.bearing_forces.gear.frictional,
            ]
            .into_iter()
            .enumerate()
            {
                t.bearing[k].push([x, v]);
            }
            t.transmission_error.push([x, f.transmission_error * 1e6]);
        }
        t
    }
}

fn tooth_lines(plot: &mut egui_plot::PlotUi<'_>, map: &TraceRuns, hidden: &Hidden) {
    for (tooth, runs) in map {
        let name = pair_name(*tooth);
        if hidden.hides(&name) {
            continue;
        }
        for run in runs {
            plot.line(
                Line::new(name.as_str(), PlotPoints::from(run.clone())).color(tooth_colour(*tooth)),
            );
        }
    }
}

/// Contiguous runs of (angle [deg], value) per pinion tooth.
type TraceRuns = BTreeMap<i32, Vec<Vec<[f64; 2]>>>;

fn pair_name(tooth: i32) -> String {
    format!("pair {tooth}")
}

fn tooth_entries(map: &TraceRuns) -> Vec<Entry> {
    map.keys()
        .map(|&t| Entry::new(pair_name(t), tooth_colour(t)))
        .collect()
}

fn tooth_colour(tooth: i32) -> egui::Color32 {
    const C: [egui::Color32; 4] = [
        egui::Color32::from_rgb(90, 170, 255),
        egui::Color32::from_rgb(255, 160, 70),
        egui::Color32::from_rgb(120, 220, 120),
        egui::Color32::from_rgb(230, 110, 200),
    ];
    C[tooth.rem_euclid(4) as usize]
}

/// The four bearing-force series (pinion, gear × normal, frictional), in the order of
/// [`Traces::bearing`], with their colours; the sweep plot draws its peak-to-peak curves of the
/// same forces in the same colours.
pub const BEARING_SERIES: [(&str, egui::Color32); 4] = [
    ("pinion normal", egui::Color32::from_rgb(90, 170, 255)),
    ("pinion frictional", egui::Color32::from_rgb(120, 220, 120)),
    ("gear normal", egui::Color32::from_rgb(255, 160, 70)),
    ("gear frictional", egui::Color32::from_rgb(230, 110, 200)),
];

const TE_COLOUR: egui::Color32 = egui::Color32::from_rgb(90, 170, 255);
const CURSOR_COLOUR: egui::Color32 = egui::Color32::from_gray(200);
const CURSOR_NAME: &str = "frame shown";

/// The legend's name of the lines of one kind of contact event ("exit events").
fn event_series(kind: EventKind) -> String {
    format!("{} events", kind.name())
}

/// The frame cursor and the contact events' lines, as legend entries (each kind once).
fn mark_entries(cursor_deg: Option<f64>, event_marks: &[(f64, EventKind)]) -> Vec<Entry> {
    let mut entries: Vec<Entry> = event_marks
        .iter()
        .map(|&(_, kind)| Entry::new(event_series(kind), super::events_panel::colour(kind)))
        .collect();
    if cursor_deg.is_some() {
        entries.push(Entry::new(CURSOR_NAME, CURSOR_COLOUR));
    }
    entries
}

/// Draws the plot panel's tabs and the selected run plot; returns `true` when the selected tab
/// is one the caller draws ([`PlotTab::drawn_by_caller`]: the sweep panel, the analysis tabs).
pub fn plots_ui(
    ui: &mut egui::Ui,
    tab: &mut PlotTab,
    traces: &Traces,
    cursor_deg: Option<f64>,
    event_marks: &[(f64, EventKind)],
) -> bool {
    super::plot_tabs::tab_row(ui, tab);
    // The frame shown, and a thin line of its kind's colour at each contact event.
    let marks = |plot: &mut egui_plot::PlotUi<'_>, hidden: &Hidden| {
        for &(x, kind) in event_marks {
            let name = event_series(kind);
            if !hidden.hides(&name) {
                plot.vline(
                    VLine::new(name, x)
                        .color(super::events_panel::colour(kind))
                        .width(1.0),
                );
            }
        }
        if let Some(x) = cursor_deg.filter(|_| !hidden.hides(CURSOR_NAME)) {
            plot.vline(VLine::new(CURSOR_NAME, x).color(CURSOR_COLOUR));
        }
    };
    let (id, y_label, mut entries) = match *tab {
        PlotTab::ToothForces => (
            "tooth_forces",
            "tooth force F [N]",
            tooth_entries(&traces.tooth_force),
        ),
        PlotTab::Overlap => ("overlap", "overlap δ [µm]", tooth_entries(&traces.overlap)),
        PlotTab::BearingForces => (
            "bearing",
            "bearing force [N]",
            BEARING_SERIES
                .iter()
                .map(|&(n, c)| Entry::new(n, c))
                .collect(),
        ),
        PlotTab::TransmissionError => (
            "te",
            "TE = g_p Γ_p − g_g Γ_g [µm]",
            vec![Entry::new("transmission error", TE_COLOUR)],
        ),
        t if t.drawn_by_caller() => return true,
        _ => return false,
    };
    entries.extend(mark_entries(cursor_deg, event_marks));
    let hidden = legend_row(ui, id, &entries);
    let response = super::plot_axes::with_ticks(Plot::new(id))
        .x_axis_label("pinion angle Γp [°]")
        .y_axis_label(y_label)
        .show(ui, |p| {
            match *tab {
                PlotTab::ToothForces => tooth_lines(p, &traces.tooth_force, &hidden),
                PlotTab::Overlap => tooth_lines(p, &traces.overlap, &hidden),
                PlotTab::BearingForces => {
                    for (&(name, colour), series) in BEARING_SERIES.iter().zip(&traces.bearing) {
                        if !hidden.hides(name) {
                            p.line(Line::new(name, PlotPoints::from(series.clone())).color(colour));
                        }
                    }
                }
                PlotTab::TransmissionError if !hidden.hides("transmission error") => {
                    p.line(
                        Line::new(
                            "transmission error",
                            PlotPoints::from(traces.transmission_error.clone()),
                        )
                        .color(TE_COLOUR),
                    );
                }
                _ => {}
            }
            marks(p, &hidden);
        });
    mark_frame(ui, id, response.response.rect);
    false
}

/// Writes the run's traces as CSV ([`csv_bytes`]).
/// Complete or absent: written through [`crate::output::write_atomically`].
pub fn write_csv(path: &Path, frames: &[SceneFrame]) -> std::io::Result<()> {
    let w = csv_bytes(frames)?;
    crate::output::write_atomically(path, |out| {
        out.write_all(&w).map_err(|e| crate::Error::Io {
            path: path.display().to_string(),
            source: e,
        })
    })
    .map(|_| ())
    .map_err(|e| std::io::Error::other(e.report()))
}

/// The run's traces as CSV: one row per frame, up to three tooth contacts per row (what
/// [`write_csv`] writes, and the web page downloads).
pub fn csv_bytes(frames: &[SceneFrame]) -> std::io::Result<Vec<u8>> {
    let mut w: Vec<u8> = Vec::new();
    write!(
        w,
        "time_s,pinion_angle_deg,transmission_error_m,mesh_stiffness_n_per_m,\
         pinion_bearing_normal_n,pinion_bearing_frictional_n,gear_bearing_normal_n,gear_bearing_frictional_n"
    )?;
    for i in 0..3 {
        write!(w, ",pair{i}_pinion_tooth,pair{i}_kind,pair{i}_force_n,pair{i}_overlap_m,pair{i}_off_line_m")?;
    }
    writeln!(w)?;
    for f in frames {
        write!(
            w,
            "{},{},{},{},{},{},{},{}",
            f.time,
            f.pinion_angle.to_degrees(),
            f.transmission_error,
            f.mesh_stiffness,
            f.bearing_forces.pinion.normal,
            f.bearing_forces.pinion.frictional,
            f.bearing_forces.gear.normal,
            f.bearing_forces.gear.frictional
        )?;
        for i in 0..3 {
            match f.contacts.get(i) {
                Some(c) => write!(
                    w,
                    ",{},{},{},{},{}",
                    c.pinion_tooth,
                    c.kind.name(),
                    c.force,
                    c.overlap,
                    c.distance_from_line_of_action
                )?,
                None => write!(w, ",,,,,")?,
            }
        }
        writeln!(w)?;
    }
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactKind;
    use crate::dynamics::{BearingForce, BearingForces};
    use crate::scene::{ContactFrame, Pose};

    fn frame(angle_deg: f64, teeth: &[(i32, f64)]) -> SceneFrame {
        SceneFrame {
            time: angle_deg * 1e-3,
            pinion_angle: angle_deg.to_radians(),
            pinion_pose: Pose::default(),
            gear_pose: Pose::default(),
            pinion_deflection: [0.0; 2],
            gear_deflection: [0.0; 2],
            contacts: teeth
                .iter()
                .map(|&(t, f)| ContactFrame {
                    pinion_tooth: t,
                    gear_tooth: t,
                    kind: ContactKind::InvoluteInvolute,
                    point: [0.05, 0.0],
                    normal: [0.342, 0.940],
                    force: f,
                    overlap: f * 1e-10,
                    distance_from_line_of_action: 0.0,
                    back_flank: false,
                })
                .collect(),
            bearing_forces: BearingForces {
                pinion: BearingForce {
                    normal: 1.0,
                    frictional: 2.0,
                },
                gear: BearingForce {
                    normal: 3.0,
                    frictional: 4.0,
                },
            },
            transmission_error: 1e-6,
            mesh_stiffness: 0.0,
        }
    }

    #[test]
    fn a_tooth_pair_that_leaves_and_re_enters_contact_gets_two_separate_curves() {
        let frames = vec![
            frame(0.0, &[(0, 10.0)]),
            frame(1.0, &[(0, 20.0), (1, 5.0)]),
            frame(2.0, &[(1, 6.0)]),
            frame(3.0, &[(0, 30.0), (1, 7.0)]),
        ];
        let t = Traces::from_frames(&frames);
        // Two runs for tooth 0 (frames 0–1 and 3), one of three points for tooth 1; forces
        // exact, angles back from radians to degrees to round-off.
        let runs = &t.tooth_force[&0];
        assert_eq!(runs.len(), 2);
        assert_eq!((runs[0].len(), runs[1].len()), (2, 1));
        assert_eq!((runs[0][1][1], runs[1][0][1]), (20.0, 30.0));
        assert!((runs[1][0][0] - 3.0).abs() < 1e-12);
        assert_eq!(t.tooth_force[&1].len(), 1);
        assert_eq!(t.tooth_force[&1][0].len(), 3);
        // Overlap in µm: 20 N · 1e-10 m/N = 2e-9 m = 0.002 µm.
        assert!((t.overlap[&0][0][1][1] - 0.002).abs() < 1e-12);
        assert_eq!(t.transmission_error.len(), 4);
        assert!((t.transmission_error[0][1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_csv_has_one_row_per_frame_and_the_frames_values() {
        let frames = vec![frame(0.0, &[(0, 10.0)]), frame(1.0, &[(0, 20.0), (1, 5.0)])];
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("t.csv");
        write_csv(&path, &frames).expect("csv");
        let text = std::fs::read_to_string(&path).expect("read");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        let header: Vec<&str> = lines[0].split(',').collect();
        let row: Vec<&str> = lines[2].split(',').collect();
        assert_eq!(header.len(), row.len());
        let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
        assert_eq!(row[col("pair1_force_n")].parse::<f64>().expect("f"), 5.0);
        assert_eq!(row[col("pinion_angle_deg")].parse::<f64>().expect("f"), 1.0);
        assert_eq!(row[col("pair0_kind")], "involute_involute");
    }
}
