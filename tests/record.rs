//! The Rerun recording (issue 5): a short synthetic run is recorded, saved through the atomic
//! writer, decoded with the SDK's own decoder, and compared with the source values.
//!
//! The static scene is the contact module's (`scene_static`, real tooth outlines). The run is
//! rigid kinematics built here from the closed-form geometry (`GearPair`): the pinion
//! turns at constant speed, tooth pair k is in contact while its roll position lies on the path of
//! contact, and carries a made-up smooth force. It has the shape of the solver's output without
//! depending on the solver, so this file checks the recorder alone.
#![cfg(feature = "rerun")]

mod common;
use common::rrd::{decode, entity, scalars};
use gearscope::contact::{ContactKind, MeshKinematics};
use gearscope::dynamics::{BearingForce, BearingForces};
use gearscope::geometry::GearPair;
use gearscope::record::{self, paths, CriticalSpeed, RecordSettings, SweepPoint};
use gearscope::scene::scene_static;
use gearscope::scene::{ContactFrame, Pose, SceneFrame, SceneStatic};
use gearscope::Params;
use rerun::log::{Chunk, LogMsg};
use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::{PI, TAU};
use std::path::Path;

/// Largest segment of the drawn tooth outlines [m]: 0.1 mm, 1/50 of the module.
const MAX_SEGMENT: f64 = 0.1e-3;

/// The static scene of the pair from the contact module (real tooth outlines).
fn scene(params: &Params) -> SceneStatic {
    let kin = MeshKinematics::new(&GearPair::new(params)).expect("paper geometry");
    scene_static(&kin, MAX_SEGMENT)
}

/// Made-up force of a pair at fraction `u` ∈ [0, 1] of its path of contact [N].
fn synthetic_force(u: f64) -> f64 {
    12_000.0 * (PI * u).sin() + 1.0
}

/// `cycles` mesh cycles of rigid rotation at `rpm`, `steps` outputs per mesh cycle, plus the end.
fn frames(params: &Params, rpm: f64, cycles: usize, steps: usize) -> Vec<SceneFrame> {
    let pair = GearPair::new(params);
    let zp = f64::from(pair.pinion.teeth);
    let zg = f64::from(pair.gear.teeth);
    let alpha = pair.working_pressure_angle;
    let normal = [alpha.sin(), alpha.cos()];
    let g_p = pair.pinion.base_radius;
    let t_p = [g_p * alpha.cos(), -g_p * alpha.sin()];
    let length = pair.path_of_contact_length();
    // Distance of the pitch point from T_p along the line of action (g_p tan α_w), and of the
    // path's start (the synthetic path is centred on the pitch point).
    let pitch = g_p * alpha.tan();
    let start = pitch - 0.5 * length;
    let omega = rpm * TAU / 60.0;
    let n = cycles * steps;
    (0..=n)
        .map(|i| {
            let gamma_p = TAU / zp * i as f64 / steps as f64;
            let time = gamma_p / omega;
            let gamma_g = gamma_p * zp / zg;
            let mut contacts = Vec::new();
            for k in -3..=(cycles as i32 + 3) {
                // Roll position of pair k: at the pitch point when Γ_p = k·2π/z_p.
                let s = pitch + g_p * (gamma_p - f64::from(k) * TAU / zp);
                let u = (s - start) / length;
                if (0.0..=1.0).contains(&u) {
                    contacts.push(ContactFrame {
                        pinion_tooth: k,
                        gear_tooth: k,
                        kind: if u < 0.1 {
                            ContactKind::GearTipOnPinionFlank
                        } else if u > 0.9 {
                            ContactKind::PinionTipOnGearFlank
                        } else {
                            ContactKind::InvoluteInvolute
                        },
                        point: [t_p[0] + s * normal[0], t_p[1] + s * normal[1]],
                        normal,
                        force: synthetic_force(u),
                        overlap: 1e-5 * (PI * u).sin(),
                        distance_from_line_of_action: 0.0,
                        back_flank: false,
                    });
                }
            }
            let deflection = [-2e-5, -1e-5 * (TAU * i as f64 / steps as f64).sin()];
            SceneFrame {
                time,
                pinion_angle: gamma_p,
                pinion_pose: Pose {
                    centre: deflection,
                    angle: gamma_p,
                },
                gear_pose: Pose {
                    centre: [pair.center_distance, 0.0],
                    angle: -gamma_g,
                },
                pinion_deflection: deflection,
                gear_deflection: [0.0, 0.0],
                bearing_forces: BearingForces {
                    pinion: BearingForce {
                        normal: 20_000.0 + 100.0 * (i as f64).sin(),
                        frictional: 500.0 * (i as f64).cos(),
                    },
                    gear: BearingForce {
                        normal: 20_000.0 - 100.0 * (i as f64).sin(),
                        frictional: -500.0 * (i as f64).cos(),
                    },
                },
                transmission_error: 1e-6 * (TAU * i as f64 / steps as f64).cos(),
                mesh_stiffness: 3e8 + 1e7 * i as f64 / n as f64,
                contacts,
            }
        })
        .collect()
}

/// Records a run into a file through the atomic writer, returning its size.
fn record_to_file(
    path: &Path,
    params: &Params,
    scene: &SceneStatic,
    frames: &[SceneFrame],
    settings: &RecordSettings,
) -> (u64, record::FramesSummary) {
    let (rec, storage) = record::memory_recording().expect("memory recording");
    record::log_blueprint(&rec, scene).expect("blueprint");
    record::log_config(&rec, params, settings, "synthetic rigid run").expect("config");
    let speeds = [CriticalSpeed {
        key: "normal_1".into(),
        label: "ω_n,1".into(),
        rpm: 4526.0,
    }];
    record::log_critical_speeds(&rec, &speeds, "test values").expect("critical speeds");
    record::log_static(&rec, scene, settings).expect("static");
    let summary = record::log_frames(&rec, scene, frames, settings).expect("frames");
    let size = record::save_atomically(path, &storage).expect("save");
    (size, summary)
}

fn temp_rrd(dir: &tempfile::TempDir, name: &str) -> std::path::PathBuf {
    dir.path().join(name)
}

/// Logged frames before the first contact entry, from the synthetic kinematics: pair k rolls at
/// s = g_p tan α_w + g_p (Γ_p − k·2π/z_p) from T_p along the line of action, so it reaches the
/// start s_A of the scene's path of contact at Γ_p = k·2π/z_p + (s_A − g_p tan α_w)/g_p; the
/// recording starts at the first frame at or after the first such angle ≥ 0.
fn frames_before_entry(params: &Params, scene: &SceneStatic, frames_per_cycle: usize) -> usize {
    let pair = GearPair::new(params);
    let g_p = pair.pinion.base_radius;
    let pitch = TAU / f64::from(pair.pinion.teeth);
    let t_p = scene.line_of_action[0];
    let s_a = scene
        .path_of_contact
        .iter()
        .map(|p| (p[0] - t_p[0]).hypot(p[1] - t_p[1]))
        .fold(f64::INFINITY, f64::min);
    let entry = ((s_a - g_p * pair.working_pressure_angle.tan()) / g_p).rem_euclid(pitch);
    let skipped = (entry / (pitch / frames_per_cycle as f64) - 1e-6).ceil() as usize;
    assert!(skipped > 0 && skipped < frames_per_cycle, "{skipped}");
    skipped
}

/// Settings of the tests: 20 frames per mesh cycle from 200 solver steps per cycle.
fn test_settings() -> RecordSettings {
    RecordSettings {
        frames_per_mesh_cycle: 20,
        deflection_exaggeration: 100.0,
        ..RecordSettings::default()
    }
}

#[test]
fn a_saved_recording_holds_every_documented_entity_path() {
    let params = Params::default();
    let (scene, frames) = (scene(&params), frames(&params, 2000.0, 3, 200));
    let dir = tempfile::tempdir().expect("tempdir");
    let path = temp_rrd(&dir, "run.rrd");
    let (_, summary) = record_to_file(&path, &params, &scene, &frames, &test_settings());
    let chunks = decode(&path);
    let found: BTreeSet<String> = chunks.iter().map(entity).collect();
    let mut expected: Vec<String> = [
        paths::WORLD,
        paths::PINION,
        paths::GEAR,
        paths::PINION_OUTLINE,
        paths::GEAR_OUTLINE,
        paths::BACKDROP,
        paths::LABELS,
        paths::LINE_OF_ACTION,
        paths::PATH_OF_CONTACT_THEORETICAL,
        paths::CONTACT_POINTS,
        paths::CONTACT_FORCES,
        paths::MESH_STIFFNESS,
        paths::TRANSMISSION_ERROR,
        paths::PINION_BEARING_NORMAL,
        paths::PINION_BEARING_FRICTIONAL,
        paths::GEAR_BEARING_NORMAL,
        paths::GEAR_BEARING_FRICTIONAL,
        paths::CONFIG_PARAMETERS,
        paths::CONFIG_RECORDING,
        paths::CRITICAL_SPEEDS,
    ]
    .map(String::from)
    .to_vec();
    for gear in ["pinion", "gear"] {
        expected.push(paths::fill(gear));
        for name in paths::CIRCLE_NAMES {
            expected.push(paths::circle(gear, name));
        }
    }
    // Three mesh cycles with contact ratio ≈ 1.56: at least pairs 0…3 take part.
    for pair in ["p0_g0", "p1_g1", "p2_g2", "p3_g3"] {
        expected.push(paths::tooth_force(pair));
        expected.push(paths::overlap(pair));
    }
    for k in 0..4 {
        expected.push(paths::contact_path_meeting(k, k));
    }
    for path in &expected {
        assert!(found.contains(path), "{path} missing; found {found:?}");
    }
    for path in &summary.tooth_pair_entities {
        assert!(found.contains(path), "{path} reported but not in the file");
    }
}

#[test]
fn the_number_of_logged_frames_matches_the_decimation() {
    let params = Params::default();
    let (scene, frames) = (scene(&params), frames(&params, 2000.0, 3, 200));
    assert_eq!(frames.len(), 601);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = temp_rrd(&dir, "run.rrd");
    let settings = test_settings();
    let (_, summary) = record_to_file(&path, &params, &scene, &frames, &settings);
    // 3 mesh cycles × 20 frames, plus the frame that closes the last cycle, less the frames
    // before the first contact entry.
    let skipped = frames_before_entry(&params, &scene, settings.frames_per_mesh_cycle);
    let expected = 3 * settings.frames_per_mesh_cycle + 1 - skipped;
    assert_eq!(summary.logged.len(), expected);
    assert_eq!(
        summary.logged[0],
        skipped * 10,
        "every 10th of 200 steps per cycle"
    );
    let chunks = decode(&path);
    for path in [paths::PINION, paths::GEAR, paths::CONTACT_POINTS] {
        let times: BTreeSet<i64> = chunks
            .iter()
            .filter(|c| entity(c) == path)
            .flat_map(|c| {
                c.iter_indices(&paths::TIME.into())
                    .map(|(t, _)| t.as_i64())
                    .collect::<Vec<_>>()
            })
            .collect();
        assert_eq!(times.len(), expected, "{path}");
        let angles: BTreeSet<i64> = chunks
            .iter()
            .filter(|c| entity(c) == path)
            .flat_map(|c| {
                c.iter_indices(&paths::PINION_ANGLE.into())
                    .map(|(t, _)| t.as_i64())
                    .collect::<Vec<_>>()
            })
            .collect();
        assert_eq!(angles.len(), expected, "{path} on pinion_angle");
        // Frame spacing: one mesh cycle of the 20-tooth pinion (18°) over 20 frames = 900 mdeg.
        let spacing: BTreeSet<i64> = angles
            .iter()
            .zip(angles.iter().skip(1))
            .map(|(a, b)| b - a)
            .collect();
        assert_eq!(spacing, BTreeSet::from([900]), "{path}");
    }
    let stiffness = scalars(&chunks, paths::MESH_STIFFNESS);
    assert_eq!(stiffness.len(), expected);
}

#[test]
fn a_logged_tooth_force_equals_the_source_value_at_that_step() {
    let params = Params::default();
    let (scene, frames) = (scene(&params), frames(&params, 2000.0, 3, 200));
    let dir = tempfile::tempdir().expect("tempdir");
    let path = temp_rrd(&dir, "run.rrd");
    let (_, summary) = record_to_file(&path, &params, &scene, &frames, &test_settings());
    let chunks = decode(&path);
    let force = scalars(&chunks, &paths::tooth_force("p1_g1"));
    let by_time: BTreeMap<i64, f64> = force.iter().copied().collect();
    let mut compared = 0;
    for &i in &summary.logged {
        let frame = &frames[i];
        let t_ns = (frame.time * 1e9).round() as i64;
        if let Some(c) = frame.contacts.iter().find(|c| c.pinion_tooth == 1) {
            // f64 scalars go through the file bit for bit.
            assert_eq!(by_time.get(&t_ns), Some(&c.force), "frame {i}");
            compared += 1;
        }
    }
    // Pair 1 is in contact over ε ≈ 1.56 mesh cycles ≈ 31 of the 20-per-cycle frames.
    assert!(compared >= 25, "compared {compared} frames");
    // The recording starts at pair 1's entry (the first contact entry); after its exit the force
    // series drops to exactly zero (the padding frames).
    assert!(force.first().is_some_and(|r| r.1 > 0.0));
    assert!(force.last().is_some_and(|r| r.1 == 0.0));
    // Bearing forces: every logged frame, same values.
    let bearing = scalars(&chunks, paths::GEAR_BEARING_FRICTIONAL);
    for (&i, &(t, v)) in summary.logged.iter().zip(&bearing) {
        assert_eq!(t, (frames[i].time * 1e9).round() as i64);
        assert_eq!(v, frames[i].bearing_forces.gear.frictional);
    }
}

#[test]
fn the_static_outline_has_the_scene_points_plus_the_closing_point() {
    let params = Params::default();
    let (scene, frames) = (scene(&params), frames(&params, 2000.0, 1, 50));
    let dir = tempfile::tempdir().expect("tempdir");
    let path = temp_rrd(&dir, "run.rrd");
    record_to_file(&path, &params, &scene, &frames, &test_settings());
    let chunks = decode(&path);
    let component = rerun::LineStrips2D::descriptor_strips().component;
    for (path, outline) in [
        (paths::PINION_OUTLINE, &scene.pinion_outline),
        (paths::GEAR_OUTLINE, &scene.gear_outline),
    ] {
        let strips: Vec<rerun::components::LineStrip2D> = chunks
            .iter()
            .filter(|c| entity(c) == path)
            .inspect(|c| assert!(c.is_static(), "{path} must be static"))
            .flat_map(|c| {
                c.iter_component::<rerun::components::LineStrip2D>(component)
                    .flat_map(|row| row.to_vec())
                    .collect::<Vec<_>>()
            })
            .collect();
        assert_eq!(strips.len(), 1, "{path}: one strip");
        let strip = &strips[0].0;
        assert!(
            outline.len() > 1000,
            "{path}: a real outline, {} points",
            outline.len()
        );
        assert_eq!(strip.len(), outline.len() + 1, "{path}");
        assert_eq!(strip.first(), strip.last(), "{path} is closed");
        // The first point is the scene's, in the gear's local frame (f32 storage: 1e-9 m).
        let p = strip[0];
        assert!((f64::from(p.x()) - outline[0][0]).abs() < 1e-9);
        assert!((f64::from(p.y()) - outline[0][1]).abs() < 1e-9);
    }
}

#[test]
fn the_parameters_document_holds_toml_that_parses_back_to_the_parameters() {
    let mut params = Params::default();
    params.mesh.friction_coefficient = 0.07;
    let (scene, frames) = (scene(&params), frames(&params, 2000.0, 1, 50));
    let dir = tempfile::tempdir().expect("tempdir");
    let path = temp_rrd(&dir, "run.rrd");
    record_to_file(&path, &params, &scene, &frames, &test_settings());
    let chunks = decode(&path);
    let component = rerun::TextDocument::descriptor_text().component;
    let text: String = chunks
        .iter()
        .filter(|c| entity(c) == paths::CONFIG_PARAMETERS)
        .flat_map(|c| {
            c.iter_component::<rerun::components::Text>(component)
                .flat_map(|row| {
                    row.iter()
                        .map(|t| t.as_str().to_string())
                        .collect::<Vec<_>>()
                })
                .collect::<Vec<_>>()
        })
        .next()
        .expect("parameters document");
    let toml = text
        .split("```toml\n")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("a toml code block");
    // The configuration file of these parameters, which loads back exactly.
    let parsed = gearscope::config::parse(toml).expect("a valid configuration");
    assert_eq!(parsed, params);
}

#[test]
fn decimation_keeps_every_kth_frame_of_uniform_output() {
    let params = Params::default();
    let frames = frames(&params, 2000.0, 3, 200);
    // 200 steps per cycle, 40 frames per cycle: every 5th frame, ⌈601 / 5⌉ = 121.
    let kept = record::decimate(&frames, 20, 40).expect("decimate");
    assert_eq!(kept.len(), 121);
    assert!(kept.iter().enumerate().all(|(j, &i)| i == 5 * j));
    // Asking for more frames than the solver produced keeps every frame.
    let all = record::decimate(&frames, 20, 400).expect("decimate");
    assert_eq!(all.len(), frames.len());
    assert!(record::decimate(&frames, 20, 0).is_err());
}

#[test]
fn a_three_cycle_2000_rpm_recording_stays_under_10_mb() {
    let params = Params::default();
    // 400 solver steps per mesh cycle, decimated to the default 50 frames per cycle.
    let (scene, frames) = (scene(&params), frames(&params, 2000.0, 3, 400));
    let dir = tempfile::tempdir().expect("tempdir");
    let path = temp_rrd(&dir, "run.rrd");
    let (size, summary) =
        record_to_file(&path, &params, &scene, &frames, &RecordSettings::default());
    let skipped = frames_before_entry(&params, &scene, 50);
    assert_eq!(summary.logged.len(), 151 - skipped);
    assert_eq!(std::fs::metadata(&path).expect("file").len(), size);
    eprintln!("3 cycles at 2000 rpm, 50 frames per cycle: {size} bytes");
    // To inspect it with the official tools (`rerun rrd verify`, `rerun FILE`), keep a copy.
    if let Some(keep) = std::env::var_os("GEARSCOPE_KEEP_RRD") {
        std::fs::copy(&path, keep).expect("copy the recording");
    }
    assert!(size < 10_000_000, "{size} bytes");
}

#[test]
fn a_recording_grows_linearly_with_the_frames_recorded() {
    // The path of contact used to be logged whole at every frame, so the file grew with the
    // square of the frames. Now each tooth meeting is logged only while it moves: the size
    // added by 8 more cycles must be twice the size added by 4 more (linear), within 15 %
    // (compression and chunk boundaries); quadratic growth would give a ratio near 3.
    let params = Params::default();
    let scene = scene(&params);
    let dir = tempfile::tempdir().expect("tempdir");
    let size = |cycles: usize| {
        let frames = frames(&params, 2000.0, cycles, 50);
        let path = temp_rrd(&dir, &format!("c{cycles}.rrd"));
        record_to_file(&path, &params, &scene, &frames, &RecordSettings::default()).0 as f64
    };
    let (s4, s8, s16) = (size(4), size(8), size(16));
    let ratio = (s16 - s8) / (s8 - s4);
    let per_frame = (s16 - s8) / (8.0 * 50.0);
    eprintln!(
        "recording size: 4 cycles {s4} B, 8: {s8} B, 16: {s16} B; {per_frame:.0} B per frame"
    );
    assert!((1.7..=2.3).contains(&ratio), "growth ratio {ratio}");
}

/// A writer that fails after `left` bytes, as a full disk would.
struct FailAfter<W> {
    inner: W,
    left: usize,
}

impl<W: std::io::Write> std::io::Write for FailAfter<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.left == 0 {
            return Err(std::io::Error::other("disk full (simulated)"));
        }
        let n = buf.len().min(self.left);
        self.left -= n;
        self.inner.write(&buf[..n])
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

fn some_messages() -> Vec<LogMsg> {
    let params = Params::default();
    let (scene, frames) = (scene(&params), frames(&params, 2000.0, 1, 50));
    let (rec, storage) = record::memory_recording().expect("memory recording");
    record::log_static(&rec, &scene, &test_settings()).expect("static");
    record::log_frames(&rec, &scene, &frames, &test_settings()).expect("frames");
    storage.take()
}

#[test]
fn a_write_that_fails_midway_leaves_no_file_at_the_target() {
    let messages = some_messages();
    let full = record::write_rrd(&messages, Vec::new()).expect("encode");
    let dir = tempfile::tempdir().expect("tempdir");
    let target = temp_rrd(&dir, "run.rrd");
    let result = record::write_atomically(&target, |w| {
        let failing = FailAfter {
            inner: w,
            left: full.len() / 2,
        };
        record::write_rrd(&messages, failing).map(|_| ())
    });
    assert!(result.is_err(), "the simulated disk-full must be reported");
    assert!(!target.exists(), "no file at the target");
    let left: Vec<_> = std::fs::read_dir(dir.path()).expect("dir").collect();
    assert!(left.is_empty(), "temporary file removed: {left:?}");
}

#[test]
fn a_failed_write_keeps_the_previous_complete_file() {
    let messages = some_messages();
    let dir = tempfile::tempdir().expect("tempdir");
    let target = temp_rrd(&dir, "run.rrd");
    let size = record::write_atomically(&target, |w| record::write_rrd(&messages, w).map(|_| ()))
        .expect("first write");
    let before = std::fs::read(&target).expect("read");
    assert_eq!(before.len() as u64, size);
    let result = record::write_atomically(&target, |w| {
        record::write_rrd(
            &messages,
            FailAfter {
                inner: w,
                left: 100,
            },
        )
        .map(|_| ())
    });
    assert!(result.is_err());
    assert_eq!(std::fs::read(&target).expect("read"), before);
    // And the complete file decodes.
    assert!(!decode(&target).is_empty());
}

#[test]
fn streaming_to_an_address_where_no_viewer_listens_fails_within_seconds() {
    // A port that was free a moment ago: bind, read the port, release.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("free port")
        .port();
    let start = std::time::Instant::now();
    let result = record::connect(
        Some(&format!("127.0.0.1:{port}")),
        std::time::Duration::from_secs(2),
    );
    let Err(err) = result else {
        panic!("no viewer listens: connect must fail");
    };
    assert!(
        start.elapsed().as_secs_f64() < 5.0,
        "took {:?}",
        start.elapsed()
    );
    // The error says what failed, its source why (the chain, as the CLI and the explorer show it).
    let text = err.report();
    assert!(text.starts_with("recording stream to"), "{text}");
    assert!(text.contains("no viewer is listening"), "{text}");
    assert!(record::connect(Some("not an address"), std::time::Duration::from_secs(1)).is_err());
}

#[test]
fn a_non_finite_tooth_force_is_reported_and_not_logged() {
    let params = Params::default();
    let (scene, mut frames) = (scene(&params), frames(&params, 2000.0, 1, 50));
    let i = frames
        .iter()
        .position(|f| !f.contacts.is_empty())
        .expect("a contact");
    frames[i].contacts[0].force = f64::NAN;
    let (rec, storage) = record::memory_recording().expect("memory recording");
    let err = record::log_frames(&rec, &scene, &frames, &test_settings()).expect_err("NaN");
    assert!(matches!(err, gearscope::Error::NonFinite { .. }), "{err}");
    assert!(err.to_string().contains("tooth force"), "{err}");
    // Nothing of the run reached the recording.
    let logged: Vec<_> = storage
        .take()
        .into_iter()
        .filter_map(|m| match m {
            LogMsg::ArrowMsg(_, a) => Chunk::from_arrow_msg(&a).ok(),
            _ => None,
        })
        .filter(|c| entity(c).starts_with("traces") || entity(c).starts_with("world"))
        .collect();
    assert!(logged.is_empty(), "{} chunks logged", logged.len());
}

#[test]
fn a_sweep_lies_on_the_rpm_timeline_with_markers_at_the_critical_speeds_inside_it() {
    let points: Vec<SweepPoint> = (0..=64)
        .map(|j| {
            let rpm = 600.0 + 100.0 * f64::from(j);
            SweepPoint {
                rpm,
                pinion_normal: rpm,
                pinion_frictional: 2.0 * rpm,
                gear_normal: 3.0 * rpm,
                gear_frictional: 4.0 * rpm,
                max_tooth_force: 5.0 * rpm,
            }
        })
        .collect();
    let critical = [
        CriticalSpeed {
            key: "normal_1".into(),
            label: "ω_n,1".into(),
            rpm: 4526.0,
        },
        CriticalSpeed {
            key: "normal_3".into(),
            label: "ω_n,3".into(),
            rpm: 16_186.0,
        },
    ];
    let (rec, storage) = record::memory_recording().expect("memory recording");
    record::log_sweep(&rec, &points, &critical).expect("sweep");
    let dir = tempfile::tempdir().expect("tempdir");
    let path = temp_rrd(&dir, "sweep.rrd");
    record::save_atomically(&path, &storage).expect("save");
    let chunks = decode(&path);
    let component = rerun::Scalars::descriptor_scalars().component;
    let on_rpm = |path: &str| -> Vec<(i64, f64)> {
        let mut rows: Vec<(i64, f64)> = chunks
            .iter()
            .filter(|c| entity(c) == path && !c.is_static())
            .flat_map(|c| {
                c.iter_component_indices(paths::RPM.into(), component)
                    .zip(c.iter_slices::<f64>(component))
                    .map(|((t, _), v)| (t.as_i64(), v[0]))
                    .collect::<Vec<_>>()
            })
            .collect();
        rows.sort_by_key(|r| r.0);
        rows
    };
    let gear_frictional = on_rpm(&paths::sweep_peak_to_peak("gear_frictional"));
    assert_eq!(gear_frictional.len(), points.len());
    for ((rpm, v), p) in gear_frictional.iter().zip(&points) {
        assert_eq!(*rpm, p.rpm as i64);
        assert_eq!(*v, p.gear_frictional);
    }
    assert_eq!(
        on_rpm(&paths::sweep_critical_speed("normal_1")),
        vec![(4526, 0.0)]
    );
    // 16 186 rpm lies outside 600–7000 rpm: no marker.
    assert!(on_rpm(&paths::sweep_critical_speed("normal_3")).is_empty());
}

#[test]
fn critical_speeds_from_the_modes_carry_their_fractions() {
    let modes = gearscope::analysis::modes::modes(&Params::default(), 3e8).expect("modes");
    let speeds = CriticalSpeed::from_modes(&modes, 5);
    assert_eq!(speeds.len(), 6 * 5);
    // n = 60 ω / (2π), and the fraction 1/3 of it.
    let n1 = modes.normal[0] * 60.0 / TAU;
    assert!((speeds[0].rpm - n1).abs() < 1e-9 * n1);
    assert_eq!(speeds[2].key, "normal_1_over_3");
    assert!((speeds[2].rpm - n1 / 3.0).abs() < 1e-9 * n1);
}

/// The explorer's "Run → Rerun .rrd" export writes the same recording as `gearscope record`.
#[cfg(feature = "gui")]
#[test]
fn the_explorers_export_writes_a_recording_with_the_runs_tooth_forces() {
    use gearscope::app::source::SceneSource;
    use gearscope::app::worker::{RunMode, RunRequest, RunResult};
    let params = Params::default();
    let frames = frames(&params, 2000.0, 3, 200);
    let run = RunResult {
        generation: 1,
        request: RunRequest {
            params,
            mode: RunMode::Dynamic,
            model: Default::default(),
            speed_rpm: 2000.0,
            stiff_bearings: false,
            samples_per_cycle: 50,
        },
        source: std::sync::Arc::new(SceneSource::new(&params).expect("paper geometry")),
        frames: frames.clone(),
        description: "synthetic run".into(),
        critical_speeds: Vec::new(),
        events: Ok(Vec::new()),
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let path = temp_rrd(&dir, "export.rrd");
    let bytes = gearscope::app::export::write_recording(&path, &run).expect("export");
    assert_eq!(std::fs::metadata(&path).expect("file").len(), bytes);
    let chunks = decode(&path);
    let entities: BTreeSet<String> = chunks.iter().map(entity).collect();
    for p in [
        paths::PINION_OUTLINE,
        paths::GEAR_OUTLINE,
        paths::PINION,
        paths::LINE_OF_ACTION,
    ] {
        assert!(entities.contains(p), "{p} missing from {entities:?}");
    }
    // Every logged tooth force of pair 1 is one of the run's values at that time.
    let by_time: BTreeMap<i64, f64> = frames
        .iter()
        .filter_map(|f| {
            let c = f.contacts.iter().find(|c| c.pinion_tooth == 1)?;
            Some(((f.time * 1e9).round() as i64, c.force))
        })
        .collect();
    let logged = scalars(&chunks, &paths::tooth_force("p1_g1"));
    let matched = logged
        .iter()
        .filter(|(t, v)| by_time.get(t) == Some(v))
        .count();
    assert!(
        matched >= 25,
        "only {matched} logged tooth forces match the run"
    );
}

#[test]
fn the_size_estimate_brackets_the_recordings_written_and_warns_only_above_a_gigabyte() {
    // record::size is what `record` warns from before it solves: it must not underestimate a
    // real recording by more than a little, nor overestimate it wildly (within 30 %).
    let params = Params::default();
    let scene = scene(&params);
    let dir = tempfile::tempdir().expect("tempdir");
    for cycles in [4, 16] {
        let frames = frames(&params, 2000.0, cycles, 50);
        let path = temp_rrd(&dir, &format!("s{cycles}.rrd"));
        let (size, summary) =
            record_to_file(&path, &params, &scene, &frames, &RecordSettings::default());
        let estimate = record::size::estimated_bytes(summary.logged.len());
        let ratio = estimate / size as f64;
        eprintln!("{cycles} cycles: {size} B written, {estimate:.0} B estimated");
        assert!((0.95..=1.3).contains(&ratio), "estimate/size = {ratio}");
    }
    // The largest recording the bounds allow (200 cycles × 1000 frames) and the threshold.
    let per_gb = ((1e9 - record::size::FIXED_BYTES) / record::size::BYTES_PER_FRAME) as usize;
    assert!(record::size::large_recording_warning(per_gb).is_none());
    let w = record::size::large_recording_warning(per_gb + 10).expect("a warning above 1 GB");
    assert!(w.contains("--frames-per-cycle"), "{w}");
}

/// One colour vocabulary: the recording draws with the explorer's palette, value for value.
#[cfg(feature = "gui")]
#[test]
fn the_recordings_colours_are_the_explorers() {
    use gearscope::record::style::palette as rec;
    use gearscope::render::style::Palette;
    let explorer = Palette::default();
    let to8 = |c: [f32; 4]| c.map(|v| (v * 255.0).round() as u8);
    for (name, recorded, explorer) in [
        ("background", rec::BACKGROUND, explorer.background),
        ("pinion fill", rec::PINION_FILL, explorer.pinion_fill),
        ("gear fill", rec::GEAR_FILL, explorer.gear_fill),
        ("outline", rec::OUTLINE, explorer.outline),
        ("ghost", rec::GHOST, explorer.ghost),
        ("base circle", rec::BASE_CIRCLE, explorer.base_circle),
        ("pitch circle", rec::PITCH_CIRCLE, explorer.pitch_circle),
        ("tip circle", rec::TIP_CIRCLE, explorer.tip_circle),
        (
            "line of action",
            rec::LINE_OF_ACTION,
            explorer.line_of_action,
        ),
        (
            "path of contact",
            rec::PATH_OF_CONTACT,
            explorer.path_of_contact,
        ),
        (
            "involute contact",
            rec::INVOLUTE_CONTACT,
            explorer.involute_contact,
        ),
        (
            "pinion tip contact",
            rec::PINION_TIP_CONTACT,
            explorer.pinion_tip_contact,
        ),
        (
            "gear tip contact",
            rec::GEAR_TIP_CONTACT,
            explorer.gear_tip_contact,
        ),
        (
            "back flank contact",
            rec::BACK_FLANK_CONTACT,
            explorer.back_flank_contact,
        ),
        ("force arrow", rec::FORCE_ARROW, explorer.force_arrow),
        ("centre mark", rec::CENTRE_MARK, explorer.centre_mark),
    ] {
        assert_eq!(recorded, to8(explorer), "{name}");
    }
}

/// The recording's contact markers have the explorer's radii (UI points = its pixels).
#[cfg(feature = "gui")]
#[test]
fn the_contact_marker_radius_is_the_explorers() {
    let options = gearscope::render::RenderOptions::default();
    for force in [0.0, 5e3, 21e3, 60e3] {
        let recorded = f64::from(gearscope::record::style::marker_radius(
            force,
            options.reference_force,
        ));
        assert!(
            (recorded - options.marker_radius_px(force)).abs() < 1e-5,
            "{force} N"
        );
    }
}
