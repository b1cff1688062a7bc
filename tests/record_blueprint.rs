//! The blueprint sent with every recording (src/record/blueprint.rs), read back from a
//! saved .rrd with the SDK's decoder: the recording carries a blueprint store, the command that
//! activates it and makes it the default (what the viewer's "Reset to default blueprint"
//! returns to), the views by name and class, and the 2-D view's bounds on the backdrop's
//! rectangle, computed here from the gear set (tip circles plus 8 % of the centre distance).
#![cfg(feature = "rerun")]

use gearscope::contact::MeshKinematics;
use gearscope::geometry::GearPair;
use gearscope::record;
use gearscope::scene::scene_static;
use gearscope::Params;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::external::re_sdk_types::blueprint::archetypes::{ViewBlueprint, VisualBounds2D};
use rerun::external::re_sdk_types::blueprint::components as bp;
use rerun::log::{Chunk, LogMsg};
use std::io::BufReader;

/// Largest segment of the outlines [m], as `gearscope record` draws them.
const MAX_SEGMENT: f64 = 0.1e-3;

/// Every message of a recording holding only the blueprint, saved and read back.
fn saved_blueprint() -> Vec<LogMsg> {
    let pair = GearPair::new(&Params::default());
    let kin = MeshKinematics::new(&pair).expect("paper geometry");
    let scene = scene_static(&kin, MAX_SEGMENT);
    let (rec, storage) = record::memory_recording().expect("memory recording");
    record::log_blueprint(&rec, &scene).expect("blueprint");
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("blueprint.rrd");
    record::save_atomically(&path, &storage).expect("save");
    let file = std::fs::File::open(&path).expect("open rrd");
    DecoderApp::decode_eager(BufReader::new(file))
        .expect("rrd header")
        .map(|m| m.expect("decodable message"))
        .collect()
}

/// The backdrop's rectangle [[x0, y0], [x1, y1]] in the world frame [m].
fn backdrop() -> [[f64; 2]; 2] {
    let pair = GearPair::new(&Params::default());
    let kin = MeshKinematics::new(&pair).expect("paper geometry");
    let scene = scene_static(&kin, MAX_SEGMENT);
    let (rp, rg) = (
        scene.pinion_circles.tip_radius,
        scene.gear_circles.tip_radius,
    );
    let a = pair.center_distance;
    let m = 0.08 * a;
    let h = rp.max(rg) + m;
    [[-rp - m, -h], [a + rg + m, h]]
}

#[test]
fn the_recording_carries_an_activated_default_blueprint_framing_the_mesh_on_the_backdrop() {
    let messages = saved_blueprint();
    let commands: Vec<_> = messages
        .iter()
        .filter_map(|m| match m {
            LogMsg::BlueprintActivationCommand(c) => Some(c),
            _ => None,
        })
        .collect();
    assert_eq!(commands.len(), 1, "one activation command");
    let command = commands[0];
    assert!(command.make_active && command.make_default, "{command:?}");
    let blueprint = &command.blueprint_id;
    assert!(blueprint.is_blueprint());
    // The activation comes after everything of its store (the viewer activates what it has).
    let last_of_store = messages
        .iter()
        .rposition(|m| {
            m.store_id() == blueprint && !matches!(m, LogMsg::BlueprintActivationCommand(_))
        })
        .expect("blueprint data");
    let activation_at = messages
        .iter()
        .position(|m| matches!(m, LogMsg::BlueprintActivationCommand(_)))
        .unwrap();
    assert!(activation_at > last_of_store);

    let chunks: Vec<Chunk> = messages
        .iter()
        .filter_map(|m| match m {
            LogMsg::ArrowMsg(store, arrow) if store == blueprint => {
                Some(Chunk::from_arrow_msg(arrow).expect("chunk"))
            }
            _ => None,
        })
        .collect();
    // The views: (entity path, class, name).
    let mut views = Vec::new();
    for c in &chunks {
        let classes: Vec<String> = c
            .iter_component::<bp::ViewClass>(ViewBlueprint::descriptor_class_identifier().component)
            .flat_map(|v| {
                v.as_slice()
                    .iter()
                    .map(|x| x.0.to_string())
                    .collect::<Vec<_>>()
            })
            .collect();
        let names: Vec<String> = c
            .iter_component::<rerun::components::Name>(
                ViewBlueprint::descriptor_display_name().component,
            )
            .flat_map(|v| {
                v.as_slice()
                    .iter()
                    .map(|x| x.0.to_string())
                    .collect::<Vec<_>>()
            })
            .collect();
        if let (Some(class), Some(name)) = (classes.first(), names.first()) {
            views.push((c.entity_path().to_string(), class.clone(), name.clone()));
        }
    }
    for (class, name) in [
        ("2D", record::MESH_VIEW),
        ("TimeSeries", "tooth forces [N]"),
        ("TimeSeries", "bearing forces [N]"),
        ("TimeSeries", "transmission error [m]"),
        ("TimeSeries", "mesh stiffness [N/m]"),
        ("TextDocument", "parameters"),
    ] {
        assert!(
            views.iter().any(|(_, c, n)| c == class && n == name),
            "no {class} view named {name:?} in {views:#?}"
        );
    }
    let mesh = &views.iter().find(|(_, c, _)| c == "2D").unwrap().0;

    // The mesh view's bounds: the backdrop, y negated (the view's y points down, the world's up).
    let bounds: Vec<(String, bp::VisualBounds2D)> = chunks
        .iter()
        .flat_map(|c| {
            let path = c.entity_path().to_string();
            c.iter_component::<bp::VisualBounds2D>(VisualBounds2D::descriptor_range().component)
                .flat_map(|v| v.as_slice().to_vec())
                .map(move |b| (path.clone(), b))
                .collect::<Vec<_>>()
        })
        .collect();
    assert_eq!(bounds.len(), 1, "{bounds:?}");
    let (path, b) = &bounds[0];
    assert_eq!(
        path,
        &format!("{mesh}/VisualBounds2D"),
        "the bounds are the mesh view's"
    );
    let [[x0, y0], [x1, y1]] = backdrop();
    // Stored as f64: equal to rounding (the two computations add the same terms in another order).
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12;
    let (xr, yr) = (b.0.x_range.0, b.0.y_range.0);
    assert!(
        close(xr[0], x0) && close(xr[1], x1) && close(yr[0], -y1) && close(yr[1], -y0),
        "bounds x {xr:?} y {yr:?}, backdrop x [{x0}, {x1}] y [{y0}, {y1}]"
    );
}

/// The view origins of the blueprint in `messages` and the entity paths of its recording's data.
fn origins_and_data(messages: &[LogMsg]) -> (Vec<String>, Vec<String>) {
    let (mut origins, mut data) = (Vec::new(), Vec::new());
    for m in messages {
        let LogMsg::ArrowMsg(store, arrow) = m else {
            continue;
        };
        let chunk = Chunk::from_arrow_msg(arrow).expect("chunk");
        if store.is_blueprint() {
            origins.extend(
                chunk
                    .iter_component::<bp::ViewOrigin>(
                        ViewBlueprint::descriptor_space_origin().component,
                    )
                    .flat_map(|v| v.as_slice().to_vec())
                    .map(|o| o.0 .0.to_string()),
            );
        } else {
            data.push(chunk.entity_path().to_string());
        }
    }
    (origins, data)
}

#[test]
fn every_view_of_a_runs_recording_has_data() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.rrd");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args([
            "record", "--rpm", "2000", "--model", "linear", "--cycles", "1", "--out",
        ])
        .arg(&path)
        .env("GEARSCOPE_CACHE_DIR", dir.path().join("cache"))
        .output()
        .expect("run gearscope record");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file = std::fs::File::open(&path).expect("open rrd");
    let messages: Vec<LogMsg> = DecoderApp::decode_eager(BufReader::new(file))
        .expect("rrd header")
        .map(|m| m.expect("decodable message"))
        .collect();
    let (origins, data) = origins_and_data(&messages);
    assert!(origins.len() >= 6, "{origins:?}");
    for origin in &origins {
        let prefix = origin.trim_end_matches('/');
        assert!(
            data.iter()
                .any(|p| p == origin || p.starts_with(&format!("{prefix}/"))),
            "the view on {origin} shows nothing: no data under it in {data:?}"
        );
    }
}
