//! What a panel asks for: the explorer's commands, returned by the panels and carried out in one
//! place ([`super::explorer::ExplorerApp::apply`]), as egui's demo app does with its `Command`.

use super::sweep_panel::SweepAction;
use crate::render::View;
use crate::Params;
use std::path::PathBuf;

/// What a panel asked for this frame, carried out by [`super::explorer::ExplorerApp::apply`].
#[derive(Debug, Clone)]
pub enum Command {
    /// Recompute the live view with the current run settings.
    Restart,
    /// Use these (validated) parameters, frame the whole pair and recompute.
    ApplyParams(Box<Params>),
    /// The run panel's friction coefficient μ: applied at once and kept in the editor's draft.
    SetFriction(f64),
    /// Frame the camera on a view.
    FrameView(View),
    TogglePlay,
    /// Pause and step this many frames (wrapping around).
    Step(i64),
    /// Pause and show this frame.
    Seek(usize),
    Sweep(SweepAction),
    /// Write the run's traces as CSV to the export path.
    ExportCsv,
    /// Write the run as a Rerun recording next to the export path (`.rrd`).
    #[cfg(feature = "rerun")]
    ExportRecording,
    /// Save the window as a PNG.
    Screenshot(PathBuf),
}
