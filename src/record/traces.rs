//! The scalar traces, sent column-wise (`send_columns`) on both timelines.

use super::{millidegrees, paths, send_scalar_series};
use crate::scene::{SceneFrame, SceneStatic};
use crate::Result;
use rerun::RecordingStream;
use std::collections::{BTreeMap, BTreeSet};

/// One scalar series: values at frame times.
#[derive(Debug, Default)]
struct Series {
    times: Vec<f64>,
    angles: Vec<i64>,
    values: Vec<f64>,
}

impl Series {
    fn push(&mut self, frame: &SceneFrame, value: f64) {
        self.times.push(frame.time);
        self.angles.push(millidegrees(frame.pinion_angle));
        self.values.push(value);
    }

    fn send(
        self,
        rec: &RecordingStream,
        path: &str,
        name: &str,
        color: Option<[u8; 3]>,
    ) -> Result<()> {
        let mut style = rerun::SeriesLines::new().with_names([name]);
        if let Some([r, g, b]) = color {
            style = style.with_colors([rerun::Color::from_rgb(r, g, b)]);
        }
        send_scalar_series(
            rec,
            path,
            &style,
            [
                rerun::TimeColumn::new_duration_secs(paths::TIME, self.times),
                rerun::TimeColumn::new_sequence(paths::PINION_ANGLE, self.angles),
            ],
            self.values,
        )
    }
}

/// Logs the scalar traces of the given (already decimated) frames, returning the tooth-pair
/// entity paths created.
///
/// Tooth force and overlap are one series per physical tooth pair ([`paths::tooth_pair`]). A pair
/// not in contact carries no force, so its force series gets a 0 at the frame before it enters and
/// the frame after it leaves: the line then drops to zero between meetings instead of bridging
/// them. Overlap (negative for a separated pair, unknown outside the search margin) is logged only
/// where the pair is listed.
pub fn log_traces(
    rec: &RecordingStream,
    scene: &SceneStatic,
    frames: &[&SceneFrame],
) -> Result<Vec<String>> {
    let pair_of = |c: &crate::scene::ContactFrame| {
        paths::tooth_pair(
            c.pinion_tooth,
            c.gear_tooth,
            scene.pinion_teeth,
            scene.gear_teeth,
        )
    };
    let mut forces: BTreeMap<String, Series> = BTreeMap::new();
    let mut overlaps: BTreeMap<String, Series> = BTreeMap::new();
    let mut previous: BTreeSet<String> = BTreeSet::new();
    for (j, frame) in frames.iter().enumerate() {
        let present: BTreeSet<String> = frame.contacts.iter().map(pair_of).collect();
        for pair in present.difference(&previous) {
            if j > 0 {
                forces
                    .entry(pair.clone())
                    .or_default()
                    .push(frames[j - 1], 0.0);
            }
        }
        for pair in previous.difference(&present) {
            forces.entry(pair.clone()).or_default().push(frame, 0.0);
        }
        for c in &frame.contacts {
            let pair = pair_of(c);
            forces.entry(pair.clone()).or_default().push(frame, c.force);
            overlaps.entry(pair).or_default().push(frame, c.overlap);
        }
        previous = present;
    }

    let mut created = Vec::new();
    for (pair, series) in forces {
        let path = paths::tooth_force(&pair);
        series.send(rec, &path, &format!("tooth force {pair} [N]"), None)?;
        created.push(path);
    }
    for (pair, series) in overlaps {
        let path = paths::overlap(&pair);
        series.send(rec, &path, &format!("overlap {pair} [m]"), None)?;
        created.push(path);
    }

    type Getter = fn(&SceneFrame) -> f64;
    let scalars: [(&str, &str, [u8; 3], Getter); 6] = [
        (
            paths::MESH_STIFFNESS,
            "mesh stiffness [N/m]",
            [90, 90, 90],
            |f| f.mesh_stiffness,
        ),
        (
            paths::TRANSMISSION_ERROR,
            "transmission error [m]",
            [148, 103, 189],
            |f| f.transmission_error,
        ),
        (
            paths::PINION_BEARING_NORMAL,
            "pinion bearing, normal [N]",
            [31, 119, 180],
            |f| f.bearing_forces.pinion.normal,
        ),
        (
            paths::PINION_BEARING_FRICTIONAL,
            "pinion bearing, frictional [N]",
            [174, 199, 232],
            |f| f.bearing_forces.pinion.frictional,
        ),
        (
            paths::GEAR_BEARING_NORMAL,
            "gear bearing, normal [N]",
            [214, 39, 40],
            |f| f.bearing_forces.gear.normal,
        ),
        (
            paths::GEAR_BEARING_FRICTIONAL,
            "gear bearing, frictional [N]",
            [255, 152, 150],
            |f| f.bearing_forces.gear.frictional,
        ),
    ];
    for (path, name, color, get) in scalars {
        let mut series = Series::default();
        for frame in frames {
            series.push(frame, get(frame));
        }
        series.send(rec, path, name, Some(color))?;
    }
    Ok(created)
}
