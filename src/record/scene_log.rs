//! The scene: static geometry once, gear poses and contacts per logged frame.

use super::paths;
use super::settings::{decimate, RecordSettings};
use super::style;
use super::traces::log_traces;
use super::{millidegrees, sdk_error, FramesSummary};
use crate::contact::ContactKind;
use crate::scene::{GearCircles, SceneFrame, SceneStatic};
use crate::{Error, Params, Result};
use rerun::RecordingStream;
use std::collections::BTreeMap;
use std::f64::consts::TAU;

/// Rows of the scanline fill per tip radius: 0.17 mm apart on the paper's 55 mm pinion, so the
/// fill stays solid down to a view of a single tooth.
const FILL_ROWS_PER_TIP_RADIUS: f64 = 320.0;

fn to_f32(p: [f64; 2]) -> [f32; 2] {
    [p[0] as f32, p[1] as f32]
}

fn finite_points(what: &str, points: &[[f64; 2]]) -> Result<()> {
    match points
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        None => Ok(()),
        Some(i) => Err(Error::recording(
            what,
            format!("point {i} is not finite: {:?}", points[i]),
        )),
    }
}

/// A closed polyline of a circle of radius `radius` about the local origin, first point repeated.
fn circle_strip(radius: f64, segments: usize) -> Vec<[f32; 2]> {
    (0..=segments)
        .map(|i| {
            let phi = TAU * i as f64 / segments as f64;
            to_f32([radius * phi.cos(), radius * phi.sin()])
        })
        .collect()
}

/// The outline as a closed strip: the scene's points (last ≠ first) plus the first point again.
fn closed_strip(outline: &[[f64; 2]]) -> Vec<[f32; 2]> {
    outline
        .iter()
        .chain(outline.first())
        .map(|&p| to_f32(p))
        .collect()
}

/// A line style: colour, half-width in UI points, draw order.
fn styled(
    strips: rerun::LineStrips2D,
    color: style::Rgba8,
    width: f32,
    order: f32,
) -> rerun::LineStrips2D {
    strips
        .with_colors([style::rr(color)])
        .with_radii([rerun::Radius::new_ui_points(width)])
        .with_draw_order(order)
}

fn log_gear_static(
    rec: &RecordingStream,
    gear: &str,
    outline: &[[f64; 2]],
    circles: &GearCircles,
    fill: style::Rgba8,
    settings: &RecordSettings,
) -> Result<()> {
    finite_points(&format!("{gear} outline"), outline)?;
    let radii = [
        circles.base_radius,
        circles.pitch_radius,
        circles.tip_radius,
        circles.root_radius,
    ];
    for (name, radius) in paths::CIRCLE_NAMES.iter().zip(radii) {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(Error::recording(
                paths::circle(gear, name),
                format!("radius {radius} m is not finite and positive"),
            ));
        }
    }
    // The body: scanline strips of the explorer's fill colour, half a row wider than the rows'
    // spacing so that no seam shows, under a dark outline in UI points.
    let spacing = circles.tip_radius / FILL_ROWS_PER_TIP_RADIUS;
    let fill_path = paths::fill(gear);
    rec.log_static(
        fill_path.as_str(),
        &rerun::LineStrips2D::new(style::scanline_fill(outline, spacing))
            .with_colors([style::rr(fill)])
            .with_radii([rerun::Radius::new_scene_units(0.75 * spacing as f32)])
            .with_draw_order(style::order::FILL),
    )
    .map_err(|e| sdk_error(&fill_path, e))?;
    let outline_path = paths::outline(gear);
    rec.log_static(
        outline_path.as_str(),
        &styled(
            rerun::LineStrips2D::new([closed_strip(outline)]),
            style::palette::OUTLINE,
            style::width::OUTLINE,
            style::order::OUTLINE,
        ),
    )
    .map_err(|e| sdk_error(&outline_path, e))?;
    // Reference circles: thin, translucent, unlabelled (their names are in the entity paths and
    // the README), as in the explorer; the root circle in the explorer's ghost colour.
    let colors = [
        style::palette::BASE_CIRCLE,
        style::palette::PITCH_CIRCLE,
        style::palette::TIP_CIRCLE,
        style::palette::GHOST,
    ];
    for ((name, radius), color) in paths::CIRCLE_NAMES.iter().zip(radii).zip(colors) {
        let path = paths::circle(gear, name);
        rec.log_static(
            path.as_str(),
            &styled(
                rerun::LineStrips2D::new([circle_strip(radius, settings.circle_segments)]),
                color,
                style::width::CIRCLE,
                style::order::CIRCLES,
            ),
        )
        .map_err(|e| sdk_error(&path, e))?;
    }
    Ok(())
}

/// The backdrop's rectangle [[x0, y0], [x1, y1]] in the world frame [m]: both gears' tip circles
/// plus a margin of 8 % of the centre distance on every side. The blueprint frames the 2-D view
/// on it ([`super::blueprint`]).
pub(crate) fn backdrop_rect(scene: &SceneStatic) -> [[f64; 2]; 2] {
    let rp = scene.pinion_circles.tip_radius;
    let rg = scene.gear_circles.tip_radius;
    let [xp, yp] = scene.pinion_centre;
    let [xg, yg] = scene.gear_centre;
    let margin = 0.08 * (xg - xp).hypot(yg - yp);
    [
        [
            (xp - rp).min(xg - rg) - margin,
            (yp - rp).min(yg - rg) - margin,
        ],
        [
            (xp + rp).max(xg + rg) + margin,
            (yp + rp).max(yg + rg) + margin,
        ],
    ]
}

/// The backdrop: the explorer's background colour over [`backdrop_rect`], drawn as one strip as
/// wide as the rectangle is high, so that the scene reads the same on the viewer's light and dark
/// theme.
fn log_backdrop(rec: &RecordingStream, scene: &SceneStatic) -> Result<()> {
    let [[x0, y0], [x1, y1]] = backdrop_rect(scene);
    let half = 0.5 * (y1 - y0);
    let y = 0.5 * (y0 + y1);
    // Round caps of radius `half` end the strip: start and end it `half` inside the rectangle.
    let strip = [to_f32([x0 + half, y]), to_f32([x1 - half, y])];
    rec.log_static(
        paths::BACKDROP,
        &rerun::LineStrips2D::new([strip])
            .with_colors([style::rr(style::palette::BACKGROUND)])
            .with_radii([rerun::Radius::new_scene_units(half as f32)])
            .with_draw_order(style::order::BACKDROP),
    )
    .map_err(|e| sdk_error(paths::BACKDROP, e))
}

/// Logs what never changes: the reflection that puts y up, the backdrop, each gear's filled body,
/// outline and reference circles in its own frame, the line of action (labelled once, at the
/// pinion's tangent point, away from the mesh zone) and the theoretical path of contact.
pub fn log_static(
    rec: &RecordingStream,
    scene: &SceneStatic,
    settings: &RecordSettings,
) -> Result<()> {
    settings.validate()?;
    // y up: the 2-D view draws image-style (y down), so the root of the world reflects y.
    rec.log_static(
        paths::WORLD,
        &rerun::Transform3D::from_scale([1.0, -1.0, 1.0]),
    )
    .map_err(|e| sdk_error(paths::WORLD, e))?;
    log_gear_static(
        rec,
        "pinion",
        &scene.pinion_outline,
        &scene.pinion_circles,
        style::palette::PINION_FILL,
        settings,
    )?;
    log_gear_static(
        rec,
        "gear",
        &scene.gear_outline,
        &scene.gear_circles,
        style::palette::GEAR_FILL,
        settings,
    )?;
    // The poses come per frame (a static transform would shadow them); check the centres here.
    for (path, centre) in [
        (paths::PINION, scene.pinion_centre),
        (paths::GEAR, scene.gear_centre),
    ] {
        finite_points(path, &[centre])?;
    }
    finite_points("line of action", &scene.line_of_action)?;
    finite_points("path of contact", &scene.path_of_contact)?;
    log_backdrop(rec, scene)?;
    rec.log_static(
        paths::LINE_OF_ACTION,
        &styled(
            rerun::LineStrips2D::new([scene.line_of_action.map(to_f32)]),
            style::palette::LINE_OF_ACTION,
            style::width::LINE_OF_ACTION,
            style::order::LINE_OF_ACTION,
        ),
    )
    .map_err(|e| sdk_error(paths::LINE_OF_ACTION, e))?;
    rec.log_static(
        paths::PATH_OF_CONTACT_THEORETICAL,
        &styled(
            rerun::LineStrips2D::new([scene.path_of_contact.map(to_f32)]),
            style::palette::LINE_OF_ACTION,
            style::width::PATH_OF_CONTACT,
            style::order::PATH_OF_CONTACT,
        ),
    )
    .map_err(|e| sdk_error(paths::PATH_OF_CONTACT_THEORETICAL, e))?;
    // One label, at the pinion's tangent point T_p, far from the mesh zone.
    rec.log_static(
        paths::LABELS,
        &rerun::Points2D::new([to_f32(scene.line_of_action[0])])
            .with_colors([style::rr(style::palette::LINE_OF_ACTION)])
            .with_radii([rerun::Radius::new_ui_points(2.0)])
            .with_labels(["line of action"])
            .with_draw_order(style::order::LABELS),
    )
    .map_err(|e| sdk_error(paths::LABELS, e))?;
    Ok(())
}

/// Logs the parameters (`config/parameters`, their TOML in a markdown code block) and how the
/// recording was made (`config/recording`, markdown), both static.
pub fn log_config(
    rec: &RecordingStream,
    params: &Params,
    settings: &RecordSettings,
    run_description: &str,
) -> Result<()> {
    // The configuration file itself (config keys with their units): it loads back with
    // `--config`, and `gearscope compare` reads it.
    let toml =
        crate::config::to_toml(params).map_err(|e| sdk_error(paths::CONFIG_PARAMETERS, e))?;
    let text = format!("# Parameters (the configuration file)\n\n```toml\n{toml}```\n");
    rec.log_static(
        paths::CONFIG_PARAMETERS,
        &rerun::TextDocument::new(text).with_media_type(rerun::MediaType::markdown()),
    )
    .map_err(|e| sdk_error(paths::CONFIG_PARAMETERS, e))?;
    let path_window = match settings.contact_path_cycles {
        None => "the whole run".to_string(),
        Some(c) => format!("the last {c} mesh cycles"),
    };
    let text = format!(
        "# Recording\n\n{run_description}\n\n\
         | setting | value |\n|---|---|\n\
         | frames per mesh cycle | {} |\n\
         | bearing deflection exaggeration (gear outlines only) | {} × |\n\
         | reference force F_ref | {:.0} N |\n\
         | contact point radius | {:.2} mm + {:.2} mm per F_ref |\n\
         | force arrow length | {:.1} mm per F_ref |\n\
         | path of contact shown over | {path_window} |\n\
         | `pinion_angle` timeline unit | millidegree |\n\n\
         Colours (the explorer's): pinion blue, gear bronze; contact markers green \
         involute–involute, red pinion tip on gear flank, purple gear tip on pinion flank, \
         orange back flank; yellow line of action, pale path of contact.\n",
        settings.frames_per_mesh_cycle,
        settings.deflection_exaggeration,
        settings.reference_force,
        settings.point_radius_min * 1e3,
        settings.point_radius_per_reference_force * 1e3,
        settings.arrow_length_per_reference_force * 1e3,
    );
    rec.log_static(
        paths::CONFIG_RECORDING,
        &rerun::TextDocument::new(text).with_media_type(rerun::MediaType::markdown()),
    )
    .map_err(|e| sdk_error(paths::CONFIG_RECORDING, e))?;
    Ok(())
}

/// A point of the path of contact: (pinion angle [rad], world point [m]).
type TrailPoint = (f64, [f32; 2]);

/// The loaded contact points so far, one strip per tooth meeting (unwrapped tooth indices).
#[derive(Debug, Clone, Default)]
pub struct ContactTrail {
    /// (pinion tooth, gear tooth) → (pinion angle [rad], world point [m]) in order of logging.
    strips: BTreeMap<(i32, i32), Vec<TrailPoint>>,
    /// Meetings whose strip changed in the last [`ContactTrail::push`].
    changed: Vec<(i32, i32)>,
    /// Meetings that left the window in the last push.
    dropped: Vec<(i32, i32)>,
}

impl ContactTrail {
    /// Adds the frame's loaded contacts and forgets points older than `window` [rad] of pinion
    /// rotation (all are kept for `None`).
    pub fn push(&mut self, frame: &SceneFrame, window: Option<f64>) {
        self.changed.clear();
        self.dropped.clear();
        for c in frame.contacts.iter().filter(|c| c.force > 0.0) {
            let key = (c.pinion_tooth, c.gear_tooth);
            self.strips
                .entry(key)
                .or_default()
                .push((frame.pinion_angle, to_f32(c.point)));
            if !self.changed.contains(&key) {
                self.changed.push(key);
            }
        }
        if let Some(window) = window {
            let oldest = frame.pinion_angle - window;
            for (key, strip) in self.strips.iter_mut() {
                let before = strip.len();
                strip.retain(|(angle, _)| *angle >= oldest);
                if strip.len() != before && !self.changed.contains(key) {
                    self.changed.push(*key);
                }
            }
            let gone: Vec<(i32, i32)> = self
                .strips
                .iter()
                .filter(|(_, s)| s.is_empty())
                .map(|(k, _)| *k)
                .collect();
            for key in gone {
                self.strips.remove(&key);
                self.changed.retain(|k| *k != key);
                self.dropped.push(key);
            }
        }
    }

    /// The meetings whose strip changed in the last push, with their points: only these are
    /// logged again, so a recording grows linearly with its frames.
    pub fn changed_strips(&self) -> impl Iterator<Item = ((i32, i32), Vec<[f32; 2]>)> + '_ {
        self.changed.iter().filter_map(|k| {
            self.strips
                .get(k)
                .map(|s| (*k, s.iter().map(|(_, p)| *p).collect()))
        })
    }

    /// The meetings that left the window in the last push (cleared from the recording).
    pub fn dropped(&self) -> &[(i32, i32)] {
        &self.dropped
    }

    /// The strips to draw.
    pub fn strips(&self) -> impl Iterator<Item = Vec<[f32; 2]>> + '_ {
        self.strips
            .values()
            .map(|s| s.iter().map(|(_, p)| *p).collect())
    }

    /// Number of points held.
    pub fn len(&self) -> usize {
        self.strips.values().map(Vec::len).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Reports the first non-finite number of a frame, so that none reaches the recording.
fn check_frame(frame: &SceneFrame) -> Result<()> {
    let mut values: Vec<(&str, f64)> = vec![
        ("time", frame.time),
        ("pinion angle", frame.pinion_angle),
        ("pinion pose centre x", frame.pinion_pose.centre[0]),
        ("pinion pose centre y", frame.pinion_pose.centre[1]),
        ("pinion pose angle", frame.pinion_pose.angle),
        ("gear pose centre x", frame.gear_pose.centre[0]),
        ("gear pose centre y", frame.gear_pose.centre[1]),
        ("gear pose angle", frame.gear_pose.angle),
        ("pinion deflection x", frame.pinion_deflection[0]),
        ("pinion deflection y", frame.pinion_deflection[1]),
        ("gear deflection x", frame.gear_deflection[0]),
        ("gear deflection y", frame.gear_deflection[1]),
        (
            "pinion bearing force (normal)",
            frame.bearing_forces.pinion.normal,
        ),
        (
            "pinion bearing force (frictional)",
            frame.bearing_forces.pinion.frictional,
        ),
        (
            "gear bearing force (normal)",
            frame.bearing_forces.gear.normal,
        ),
        (
            "gear bearing force (frictional)",
            frame.bearing_forces.gear.frictional,
        ),
        ("transmission error", frame.transmission_error),
        ("mesh stiffness", frame.mesh_stiffness),
    ];
    for c in &frame.contacts {
        values.extend([
            ("contact point x", c.point[0]),
            ("contact point y", c.point[1]),
            ("contact normal x", c.normal[0]),
            ("contact normal y", c.normal[1]),
            ("tooth force", c.force),
            ("overlap", c.overlap),
            (
                "distance from the line of action",
                c.distance_from_line_of_action,
            ),
        ]);
    }
    match values.iter().find(|(_, v)| !v.is_finite()) {
        None => Ok(()),
        Some((quantity, _)) => Err(Error::NonFinite {
            quantity: format!("{quantity} (recording)"),
            time_s: frame.time,
            pinion_angle_deg: frame.pinion_angle.to_degrees(),
        }),
    }
}

fn gear_transform(
    nominal: [f64; 2],
    deflection: [f64; 2],
    angle: f64,
    exaggeration: f64,
) -> rerun::Transform3D {
    let centre = [
        nominal[0] + exaggeration * deflection[0],
        nominal[1] + exaggeration * deflection[1],
    ];
    // Reduce before the f32 conversion: Γ grows without bound during a run.
    let angle = angle.rem_euclid(TAU) as f32;
    rerun::Transform3D::from_translation_rotation(
        [centre[0] as f32, centre[1] as f32, 0.0],
        rerun::RotationAxisAngle::new([0.0, 0.0, 1.0], rerun::Angle::from_radians(angle)),
    )
}

/// Logs one frame's geometry at the frame's time (both timelines): the two gear poses, the
/// contact points and force arrows, and the path of contact so far (`trail`, already holding this
/// frame). The scalar traces are logged column-wise by [`super::log_traces`].
pub fn log_frame(
    rec: &RecordingStream,
    scene: &SceneStatic,
    frame: &SceneFrame,
    trail: &ContactTrail,
    settings: &RecordSettings,
) -> Result<()> {
    check_frame(frame)?;
    rec.set_duration_secs(paths::TIME, frame.time);
    rec.set_time_sequence(paths::PINION_ANGLE, millidegrees(frame.pinion_angle));
    log_gear_poses(rec, scene, frame, settings)?;
    let points = log_contact_points(rec, scene, frame, settings)?;
    log_contact_forces(rec, frame, settings, points)?;
    log_path_of_contact(rec, trail)
}

/// The two gears' poses: nominal centre plus [`RecordSettings::deflection_exaggeration`] × the
/// bearing deflection, rotated by the pose angle.
fn log_gear_poses(
    rec: &RecordingStream,
    scene: &SceneStatic,
    frame: &SceneFrame,
    settings: &RecordSettings,
) -> Result<()> {
    let k = settings.deflection_exaggeration;
    rec.log(
        paths::PINION,
        &gear_transform(
            scene.pinion_centre,
            frame.pinion_deflection,
            frame.pinion_pose.angle,
            k,
        ),
    )
    .map_err(|e| sdk_error(paths::PINION, e))?;
    rec.log(
        paths::GEAR,
        &gear_transform(
            scene.gear_centre,
            frame.gear_deflection,
            frame.gear_pose.angle,
            k,
        ),
    )
    .map_err(|e| sdk_error(paths::GEAR, e))?;
    Ok(())
}

/// The contact points, coloured by kind and sized by force; returns the points (for
/// [`log_contact_forces`]).
fn log_contact_points(
    rec: &RecordingStream,
    scene: &SceneStatic,
    frame: &SceneFrame,
    settings: &RecordSettings,
) -> Result<Vec<[f32; 2]>> {
    let f_ref = settings.reference_force;
    let points: Vec<[f32; 2]> = frame.contacts.iter().map(|c| to_f32(c.point)).collect();
    let colors: Vec<rerun::Color> = frame
        .contacts
        .iter()
        .map(|c| style::rr(style::contact_color(c)))
        .collect();
    // Marker radii in UI points, as the explorer's in pixels: the same size at any zoom.
    let radii: Vec<rerun::Radius> = frame
        .contacts
        .iter()
        .map(|c| rerun::Radius::new_ui_points(style::marker_radius(c.force, f_ref)))
        .collect();
    let labels: Vec<String> = frame
        .contacts
        .iter()
        .map(|c| {
            format!(
                "{} {:.0} N{}",
                paths::tooth_pair(
                    c.pinion_tooth,
                    c.gear_tooth,
                    scene.pinion_teeth,
                    scene.gear_teeth
                ),
                c.force,
                if c.back_flank { " (back flank)" } else { "" }
            )
        })
        .collect();
    // The labels are kept for hover and selection but not drawn: they would cover the mesh zone.
    rec.log(
        paths::CONTACT_POINTS,
        &rerun::Points2D::new(points.iter().copied())
            .with_colors(colors)
            .with_radii(radii)
            .with_labels(labels)
            .with_show_labels(false)
            .with_draw_order(style::order::CONTACT_POINTS),
    )
    .map_err(|e| sdk_error(paths::CONTACT_POINTS, e))?;
    Ok(points)
}

/// The force arrows at the contact `points`, of length proportional to the tooth force.
fn log_contact_forces(
    rec: &RecordingStream,
    frame: &SceneFrame,
    settings: &RecordSettings,
    points: Vec<[f32; 2]>,
) -> Result<()> {
    let f_ref = settings.reference_force;
    let vectors: Vec<[f32; 2]> = frame
        .contacts
        .iter()
        .map(|c| {
            let length = settings.arrow_length_per_reference_force * c.force / f_ref;
            to_f32([c.normal[0] * length, c.normal[1] * length])
        })
        .collect();
    rec.log(
        paths::CONTACT_FORCES,
        &rerun::Arrows2D::from_vectors(vectors)
            .with_origins(points)
            .with_colors([style::rr(style::palette::FORCE_ARROW)])
            .with_radii([rerun::Radius::new_ui_points(style::width::FORCE_ARROW)])
            .with_draw_order(style::order::FORCE_ARROWS),
    )
    .map_err(|e| sdk_error(paths::CONTACT_FORCES, e))
}

/// The path of contact: one entity per tooth meeting, logged again only when it grows (or
/// shrinks at the window's trailing edge), cleared when it leaves the window.
fn log_path_of_contact(rec: &RecordingStream, trail: &ContactTrail) -> Result<()> {
    for ((p, g), strip) in trail.changed_strips() {
        let path = paths::contact_path_meeting(p, g);
        rec.log(
            path.as_str(),
            &styled(
                rerun::LineStrips2D::new([strip]),
                style::palette::PATH_OF_CONTACT,
                style::width::PATH_OF_CONTACT,
                style::order::PATH_OF_CONTACT,
            ),
        )
        .map_err(|e| sdk_error(&path, e))?;
    }
    for &(p, g) in trail.dropped() {
        let path = paths::contact_path_meeting(p, g);
        rec.log(path.as_str(), &rerun::Clear::flat())
            .map_err(|e| sdk_error(&path, e))?;
    }
    Ok(())
}

/// The entry angle of a pinion tooth [rad]: where its contact, moving along the line of action at
/// ds/dΓ_p = ±r_b,p (the sign seen in the frames), would reach the start of the theoretical path
/// of contact (the end the contacts come from). Rigid geometry from one loaded contact, so the
/// result moves with the load only by the contact point's µm shift (≈ 10⁻⁴ of a frame).
fn entry_angle(scene: &SceneStatic, frames: &[SceneFrame], logged: &[usize]) -> Option<f64> {
    let [t, u] = scene.line_of_action;
    let length = (u[0] - t[0]).hypot(u[1] - t[1]);
    let dir = [(u[0] - t[0]) / length, (u[1] - t[1]) / length];
    let along = |p: [f64; 2]| (p[0] - t[0]) * dir[0] + (p[1] - t[1]) * dir[1];
    let loaded = |i: usize| {
        frames[i]
            .contacts
            .iter()
            .filter(|c| c.force > 0.0 && c.kind == ContactKind::InvoluteInvolute)
            .map(move |c| {
                (
                    (c.pinion_tooth, c.gear_tooth),
                    frames[i].pinion_angle,
                    along(c.point),
                )
            })
    };
    // Two logged frames sharing a loaded involute contact give the direction of travel.
    let (first, second) = logged
        .iter()
        .zip(logged.iter().skip(1))
        .find_map(|(&i, &j)| {
            let a = loaded(i).next()?;
            let b = loaded(j).find(|b| b.0 == a.0)?;
            Some((a, b))
        })?;
    let slope = (second.2 - first.2) / (second.1 - first.1);
    if !slope.is_finite() || slope == 0.0 {
        return None;
    }
    let [p, q] = scene.path_of_contact.map(along);
    let start = if slope > 0.0 { p.min(q) } else { p.max(q) };
    let r_b = scene.pinion_circles.base_radius * slope.signum();
    Some(first.1 - (first.2 - start) / r_b)
}

/// Index into `logged` of the first frame at or after the first contact entry in the frames (a
/// pinion tooth's entry angle, [`entry_angle`], plus whole tooth pitches 2π/z_p); 0 when no
/// entry can be found (no loaded contact, a run shorter than a mesh cycle).
fn first_entry(scene: &SceneStatic, frames: &[SceneFrame], logged: &[usize]) -> usize {
    let (Some(&i0), Some(&last)) = (logged.first(), logged.last()) else {
        return 0;
    };
    let Some(entry) = entry_angle(scene, frames, logged) else {
        return 0;
    };
    let pitch = TAU / f64::from(scene.pinion_teeth.max(1));
    let start = frames[i0].pinion_angle;
    let first = entry + ((start - entry) / pitch).ceil() * pitch;
    // A frame within 10⁻⁶ of a frame spacing of the entry counts as at it (rounding of Γ).
    let slack = 1e-6 * pitch;
    if !first.is_finite() || first > frames[last].pinion_angle + slack {
        return 0;
    }
    logged
        .iter()
        .position(|&i| frames[i].pinion_angle >= first - slack)
        .unwrap_or(0)
}

/// Logs a run: decimates `frames` to `settings.frames_per_mesh_cycle` frames per mesh cycle
/// ([`decimate`]), drops the decimated frames before the first contact entry ([`first_entry`],
/// less than one mesh cycle: the timeline, where the viewer opens, then starts there), logs each kept frame's geometry ([`log_frame`]) and the scalar traces of the
/// same frames ([`log_traces`]). Every frame is checked for non-finite values before anything of
/// it is logged.
pub fn log_frames(
    rec: &RecordingStream,
    scene: &SceneStatic,
    frames: &[SceneFrame],
    settings: &RecordSettings,
) -> Result<FramesSummary> {
    settings.validate()?;
    for frame in frames {
        check_frame(frame)?;
    }
    let mut logged = decimate(frames, scene.pinion_teeth, settings.frames_per_mesh_cycle)?;
    let from = first_entry(scene, frames, &logged);
    logged.drain(..from);
    let window = settings
        .contact_path_cycles
        .map(|cycles| cycles * TAU / f64::from(scene.pinion_teeth.max(1)));
    let mut trail = ContactTrail::default();
    for &i in &logged {
        trail.push(&frames[i], window);
        log_frame(rec, scene, &frames[i], &trail, settings)?;
    }
    let kept: Vec<&SceneFrame> = logged.iter().map(|&i| &frames[i]).collect();
    let tooth_pair_entities = log_traces(rec, scene, &kept)?;
    Ok(FramesSummary {
        logged,
        tooth_pair_entities,
    })
}
