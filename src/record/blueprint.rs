//! The viewer's layout sent with every recording: a blueprint, activated and made the
//! default, so that the viewer's "Reset to default blueprint" returns to it.
//!
//! Layout: the mesh in a 2-D view (origin at the root, so that the y-up reflection on `world`
//! applies) on three fifths of the width, beside the tooth and bearing forces and, in tabs, the
//! transmission error, the mesh stiffness and the documents: only views that a run's recording
//! fills (a sweep's recording carries no blueprint; the viewer lays out its curves itself). The side panels start
//! collapsed and the time panel paused on `time`: the viewer then opens at the timeline's start,
//! which [`super::log_frames`] puts at the first contact entry.
//!
//! The 2-D view is framed on the backdrop ([`super::scene_log::backdrop_rect`]: both gears' tip
//! circles plus the margin), as a `VisualBounds2D` view property. Without it the viewer's own
//! framing crops the gear off the right edge. The SDK's `Spatial2DView` (0.36) has no setter for
//! that property (only `GraphView` has one), so the property is logged into the same blueprint
//! store as the SDK's layout, under the view's own blueprint path (`view/{id}/VisualBounds2D`, as
//! the SDK logs `GraphView`'s), before the activation command.

use super::{paths, sdk_error, APPLICATION_ID};
use crate::scene::SceneStatic;
use crate::{Error, Result};
use rerun::blueprint::{
    components::{PanelState, PlayState},
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel,
    Spatial2DView, Tabs, TextDocumentView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::external::re_sdk_types::blueprint::archetypes::VisualBounds2D;
use rerun::external::re_sdk_types::datatypes::{Range1D, Range2D};
use rerun::log::LogMsg;
use rerun::{EntityPath, RecordingStream, RecordingStreamBuilder};

/// Name of the 2-D view of the mesh (the tab's title in the viewer).
pub const MESH_VIEW: &str = "gear mesh";

/// Sends the blueprint (module docs) for the scene `scene` to `rec`.
pub fn log_blueprint(rec: &RecordingStream, scene: &SceneStatic) -> Result<()> {
    let mesh: ContainerLike = Spatial2DView::new(MESH_VIEW)
        .with_origin("/")
        .with_contents(["/world/**"])
        .into();
    let ContainerLike::View(view) = &mesh else {
        return Err(blueprint_error("the mesh view is not a view"));
    };
    let mesh_path = view.blueprint_path();
    let (mut messages, activation) = sdk_messages(layout(mesh))?;
    messages.extend(bounds_messages(&activation, &mesh_path, scene)?);
    rec.send_blueprint(messages, activation);
    Ok(())
}

/// The layout around the mesh view `mesh`.
fn layout(mesh: ContainerLike) -> Blueprint {
    let more = Tabs::new([
        TimeSeriesView::new("transmission error [m]")
            .with_origin("/traces/transmission_error")
            .into(),
        TimeSeriesView::new("mesh stiffness [N/m]")
            .with_origin("/traces/mesh_stiffness")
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
    let side = Vertical::new([
        TimeSeriesView::new("tooth forces [N]")
            .with_origin("/traces/tooth_force")
            .into(),
        TimeSeriesView::new("bearing forces [N]")
            .with_origin("/traces/bearing_force")
            .into(),
        more.into(),
    ]);
    Blueprint::new(Horizontal::new([mesh, side.into()]).with_column_shares([3.0, 2.0]))
        .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
        .with_time_panel(
            TimePanel::new()
                .with_state(PanelState::Collapsed)
                .with_timeline(paths::TIME)
                .with_play_state(PlayState::Paused),
        )
}

/// The SDK's messages of `blueprint` (its blueprint store only) and its activation command
/// (activate, make default), captured from a memory stream.
fn sdk_messages(
    blueprint: Blueprint,
) -> Result<(
    Vec<LogMsg>,
    rerun::external::re_log_types::BlueprintActivationCommand,
)> {
    let (capture, storage) = RecordingStreamBuilder::new(APPLICATION_ID)
        .memory()
        .map_err(|e| sdk_error("blueprint (memory stream)", e))?;
    blueprint
        .send(&capture, BlueprintActivation::default())
        .map_err(|e| sdk_error("blueprint", e))?;
    let mut messages = Vec::new();
    let mut activation = None;
    for m in storage.take() {
        match m {
            LogMsg::BlueprintActivationCommand(cmd) => activation = Some(cmd),
            m if m.store_id().is_blueprint() => messages.push(m),
            _ => {}
        }
    }
    let activation = activation.ok_or_else(|| blueprint_error("no activation command"))?;
    Ok((messages, activation))
}

/// The mesh view's `VisualBounds2D` (the backdrop, in the view's frame: y down, so the world's
/// y range negated) as messages of the blueprint store that `activation` activates.
fn bounds_messages(
    activation: &rerun::external::re_log_types::BlueprintActivationCommand,
    mesh_path: &EntityPath,
    scene: &SceneStatic,
) -> Result<Vec<LogMsg>> {
    let [[x0, y0], [x1, y1]] = super::scene_log::backdrop_rect(scene);
    let range = Range2D {
        x_range: Range1D([x0, x1]),
        y_range: Range1D([-y1, -y0]),
    };
    let (bounds, storage) = RecordingStreamBuilder::new(APPLICATION_ID)
        .recording_id(activation.blueprint_id.recording_id().clone())
        .blueprint()
        .memory()
        .map_err(|e| sdk_error("blueprint (bounds stream)", e))?;
    // The SDK's blueprint chunks sit at sequence 0 of the `blueprint` timeline; so does this one.
    bounds.set_time_sequence("blueprint", 0);
    bounds
        .log(
            format!("{mesh_path}/VisualBounds2D"),
            &VisualBounds2D::new(range),
        )
        .map_err(|e| sdk_error("blueprint (the mesh view's bounds)", e))?;
    let messages: Vec<LogMsg> = storage
        .take()
        .into_iter()
        .filter(|m| matches!(m, LogMsg::ArrowMsg(..)))
        .collect();
    if messages
        .iter()
        .any(|m| m.store_id() != &activation.blueprint_id)
    {
        return Err(blueprint_error(
            "the bounds went to another store than the layout",
        ));
    }
    Ok(messages)
}

fn blueprint_error(why: &str) -> Error {
    Error::recording("blueprint", why.to_string())
}
