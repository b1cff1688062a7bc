//! The scene: static geometry once, gear poses and contacts per logged frame.

use super::paths;
use super::settings::{decimate, RecordSettings};
use super::traces::log_traces;
use super::{millidegrees, sdk_error, FramesSummary};
use crate::contact::ContactKind;
use crate::scene::{GearCircles, SceneFrame, SceneStatic};
use crate::{Error, Params, Result};
use rerun::RecordingStream;
use std::collections::BTreeMap;
use std::f64::consts::TAU;

/// Colours: pinion, gear, reference circles, line of action, path of contact.
const PINION_COLOR: [u8; 3] = [70, 110, 200];
const GEAR_COLOR: [u8; 3] = [200, 110, 60];
const CIRCLE_COLOR: [u8; 3] = [150, 150, 150];
const LINE_OF_ACTION_COLOR: [u8; 3] = [90, 90, 90];
const PATH_COLOR: [u8; 3] = [214, 39, 40];

/// Line widths (radii) [m].
const OUTLINE_RADIUS: f32 = 0.12e-3;
const CIRCLE_RADIUS: f32 = 0.04e-3;
const LINE_OF_ACTION_RADIUS: f32 = 0.08e-3;
const PATH_RADIUS: f32 = 0.15e-3;

/// Colour of a contact point by contact type.
pub fn contact_color(kind: ContactKind) -> [u8; 3] {
    match kind {
        ContactKind::InvoluteInvolute => [31, 119, 180],
        ContactKind::PinionTipOnGearFlank => [255, 127, 14],
        ContactKind::GearTipOnPinionFlank => [44, 160, 44],
    }
}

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

fn log_gear_static(
    rec: &RecordingStream,
    gear: &str,
    outline: &[[f64; 2]],
    circles: &GearCircles,
    color: [u8; 3],
    settings: &RecordSettings,
) -> Result<()> {
    finite_points(&format!("{gear} outline"), outline)?;
    let outline_path = format!("world/{gear}/outline");
    rec.log_static(
        outline_path.as_str(),
        &rerun::LineStrips2D::new([closed_strip(outline)])
            .with_colors([rerun::Color::from_rgb(color[0], color[1], color[2])])
            .with_radii([OUTLINE_RADIUS]),
    )
    .map_err(|e| sdk_error(&outline_path, e))?;
    let radii = [
        circles.base_radius,
        circles.pitch_radius,
        circles.tip_radius,
        circles.root_radius,
    ];
    for (name, radius) in paths::CIRCLE_NAMES.iter().zip(radii) {
        let path = paths::circle(gear, name);
        if !(radius.is_finite() && radius > 0.0) {
            return Err(Error::recording(
                path,
                format!("radius {radius} m is not finite and positive"),
            ));
        }
        rec.log_static(
            path.as_str(),
            &rerun::LineStrips2D::new([circle_strip(radius, settings.circle_segments)])
                .with_colors([rerun::Color::from_rgb(
                    CIRCLE_COLOR[0],
                    CIRCLE_COLOR[1],
                    CIRCLE_COLOR[2],
                )])
                .with_radii([CIRCLE_RADIUS])
                .with_labels([format!("{gear} {name} circle, r = {:.3} mm", radius * 1e3)]),
        )
        .map_err(|e| sdk_error(&path, e))?;
    }
    Ok(())
}

/// Logs what never changes: the reflection that puts y up, each gear's outline and reference
/// circles in its own frame, the line of action and the theoretical path of contact.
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
        PINION_COLOR,
        settings,
    )?;
    log_gear_static(
        rec,
        "gear",
        &scene.gear_outline,
        &scene.gear_circles,
        GEAR_COLOR,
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
    rec.log_static(
        paths::LINE_OF_ACTION,
        &rerun::LineStrips2D::new([scene.line_of_action.map(to_f32)])
            .with_colors([rerun::Color::from_rgb(
                LINE_OF_ACTION_COLOR[0],
                LINE_OF_ACTION_COLOR[1],
                LINE_OF_ACTION_COLOR[2],
            )])
            .with_radii([LINE_OF_ACTION_RADIUS])
            .with_labels(["line of action"]),
    )
    .map_err(|e| sdk_error(paths::LINE_OF_ACTION, e))?;
    rec.log_static(
        paths::PATH_OF_CONTACT_THEORETICAL,
        &rerun::LineStrips2D::new([scene.path_of_contact.map(to_f32)])
            .with_colors([rerun::Color::from_rgb(0, 0, 0)])
            .with_radii([2.0 * LINE_OF_ACTION_RADIUS])
            .with_labels(["theoretical path of contact"]),
    )
    .map_err(|e| sdk_error(paths::PATH_OF_CONTACT_THEORETICAL, e))?;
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
         Contact colours: blue involute–involute, orange pinion tip on gear flank, \
         green gear tip on pinion flank.\n",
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

/// Sends a blueprint: the mesh in a 2-D view with its origin at the root (so the y-up reflection
/// on `world` applies), beside time-series views of the tooth forces, the bearing forces and the
/// transmission error and mesh stiffness, and the configuration.
pub fn log_blueprint(rec: &RecordingStream) -> Result<()> {
    use rerun::blueprint::{
        Blueprint, BlueprintActivation, Horizontal, Spatial2DView, Tabs, TextDocumentView,
        TimeSeriesView, Vertical,
    };
    let mesh = Spatial2DView::new("gear mesh")
        .with_origin("/")
        .with_contents(["/world/**"]);
    let traces = Vertical::new([
        TimeSeriesView::new("tooth forces [N]")
            .with_origin("/traces/tooth_force")
            .into(),
        TimeSeriesView::new("bearing forces [N]")
            .with_origin("/traces/bearing_force")
            .into(),
        TimeSeriesView::new("transmission error [m]")
            .with_origin("/traces/transmission_error")
            .into(),
        TimeSeriesView::new("mesh stiffness [N/m]")
            .with_origin("/traces/mesh_stiffness")
            .into(),
    ]);
    let side = Tabs::new([
        traces.into(),
        TimeSeriesView::new("sweep: peak-to-peak [N]")
            .with_origin("/sweep")
            .into(),
        TextDocumentView::new("parameters")
            .with_origin("/config/parameters")
            .into(),
        TextDocumentView::new("recording")
            .with_origin("/config/recording")
            .into(),
        TextDocumentView::new("critical speeds")
            .with_origin("/analysis/critical_speeds")
            .into(),
    ]);
    let blueprint = Blueprint::new(Horizontal::new([mesh.into(), side.into()]));
    blueprint
        .send(rec, BlueprintActivation::default())
        .map_err(|e| sdk_error("blueprint", e))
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

    let f_ref = settings.reference_force;
    let points: Vec<[f32; 2]> = frame.contacts.iter().map(|c| to_f32(c.point)).collect();
    let colors: Vec<rerun::Color> = frame
        .contacts
        .iter()
        .map(|c| {
            let [r, g, b] = contact_color(c.kind);
            rerun::Color::from_rgb(r, g, b)
        })
        .collect();
    let radii: Vec<f32> = frame
        .contacts
        .iter()
        .map(|c| {
            (settings.point_radius_min
                + settings.point_radius_per_reference_force * c.force.max(0.0) / f_ref)
                as f32
        })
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
    rec.log(
        paths::CONTACT_POINTS,
        &rerun::Points2D::new(points.iter().copied())
            .with_colors(colors.iter().copied())
            .with_radii(radii)
            .with_labels(labels),
    )
    .map_err(|e| sdk_error(paths::CONTACT_POINTS, e))?;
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
            .with_colors(colors),
    )
    .map_err(|e| sdk_error(paths::CONTACT_FORCES, e))?;
    // The path of contact: one entity per tooth meeting, logged again only when it grows (or
    // shrinks at the window's trailing edge), cleared when it leaves the window.
    for ((p, g), strip) in trail.changed_strips() {
        let path = paths::contact_path_meeting(p, g);
        rec.log(
            path.as_str(),
            &rerun::LineStrips2D::new([strip])
                .with_colors([rerun::Color::from_rgb(
                    PATH_COLOR[0],
                    PATH_COLOR[1],
                    PATH_COLOR[2],
                )])
                .with_radii([PATH_RADIUS]),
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

/// Logs a run: decimates `frames` to `settings.frames_per_mesh_cycle` frames per mesh cycle
/// ([`decimate`]), logs each kept frame's geometry ([`log_frame`]) and the scalar traces of the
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
    let logged = decimate(frames, scene.pinion_teeth, settings.frames_per_mesh_cycle)?;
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
