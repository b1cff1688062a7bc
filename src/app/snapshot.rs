//! One scene rendered offscreen (what `gearscope snapshot` writes and the render tests check).

use super::source::SceneSource;
use crate::render::{
    Builder, Camera, Headless, Image, RenderError, RenderOptions, SceneInput, View,
};
use crate::scene::{ContactFrame, SceneFrame};

/// What to render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnapshotSpec {
    /// Pinion angle Γ_p [rad].
    pub pinion_angle: f64,
    pub view: View,
    /// Image size [px].
    pub width: u32,
    pub height: u32,
    /// Samples of the traced path of contact over one mesh cycle (0: no trace).
    pub trace_samples: usize,
    pub options: RenderOptions,
}

impl Default for SnapshotSpec {
    fn default() -> Self {
        Self {
            pinion_angle: 0.0,
            view: View::Mesh,
            width: 1280,
            height: 800,
            trace_samples: 240,
            options: RenderOptions::default(),
        }
    }
}

/// A rendered scene with what it was drawn from.
#[derive(Debug, Clone)]
pub struct Snapshot {
    pub image: Image,
    pub camera: Camera,
    pub frame: SceneFrame,
}

/// Contacts collected over one mesh cycle (for the traced path of contact).
pub fn trace_cycle(source: &SceneSource, samples: usize) -> Vec<ContactFrame> {
    if samples == 0 {
        return Vec::new();
    }
    source
        .kinematic_cycle(0.0, samples)
        .into_iter()
        .flat_map(|f| f.contacts)
        .collect()
}

/// Renders the rigid kinematic scene at `spec.pinion_angle`.
pub fn render_snapshot(
    source: &SceneSource,
    spec: &SnapshotSpec,
    headless: &mut Headless,
) -> Result<Snapshot, RenderError> {
    let frame = source.kinematic_frame(spec.pinion_angle);
    render_frame(source, frame, spec, headless)
}

/// The loaded static equilibrium at `spec.pinion_angle` (paper §3.1, through
/// [`crate::analysis::static_mesh::static_equilibrium`]) with the mesh force `model`.
pub fn static_frame(
    source: &SceneSource,
    model: &dyn crate::compliance::MeshForceModel,
    pinion_angle: f64,
) -> crate::Result<SceneFrame> {
    use crate::analysis::static_mesh::{static_equilibrium, StaticSettings};
    let sol = static_equilibrium(
        model,
        &source.params,
        pinion_angle,
        &StaticSettings::default(),
        None,
    )?;
    Ok(crate::scene::frames::frame_from_static(
        source.kinematics.pair(),
        &sol,
    ))
}

/// Renders `frame` of `source`'s scene as `spec` says (its `pinion_angle` is not used).
pub fn render_frame(
    source: &SceneSource,
    frame: SceneFrame,
    spec: &SnapshotSpec,
    headless: &mut Headless,
) -> Result<Snapshot, RenderError> {
    let trace = trace_cycle(source, spec.trace_samples);
    let size = [f64::from(spec.width), f64::from(spec.height)];
    // The gears stay in view with their deflection exaggerated (the renderer's displacement).
    let x = spec.options.exaggeration;
    let displacement =
        [frame.pinion_deflection, frame.gear_deflection].map(|d| [x * d[0], x * d[1]]);
    let camera = Camera::framing_displaced(spec.view, &source.scene, displacement, size);
    let mut builder = Builder::new();
    let list = builder.build(
        &SceneInput {
            scene: &source.scene,
            frame: &frame,
            trace: &trace,
            camera: &camera,
            options: &spec.options,
        },
        [spec.width, spec.height],
    );
    let image = headless.render(list)?;
    Ok(Snapshot {
        image,
        camera,
        frame,
    })
}
