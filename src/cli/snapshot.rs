//! `gearscope snapshot`: the scene rendered offscreen to a PNG, without a window.

use anyhow::Context;
use gearscope::app::snapshot::{render_frame, static_frame, SnapshotSpec};
use gearscope::app::source::SceneSource;
use gearscope::render::{Headless, View};
use std::path::PathBuf;

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Pinion angle Γ_p from the pitch-point position [deg].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub pinion_angle: f64,
    /// `mesh` (the path of contact and the teeth around it) or `pair` (both gears whole).
    #[arg(long, default_value = "mesh", value_parser = ["mesh", "pair"])]
    pub view: String,
    /// Output PNG.
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
    /// Image width [px].
    #[arg(long, default_value_t = 1280, value_parser = super::bounds::image_side)]
    pub width: u32,
    /// Image height [px].
    #[arg(long, default_value_t = 800, value_parser = super::bounds::image_side)]
    pub height: u32,
    /// Bearing-deflection exaggeration (1–2000).
    #[arg(long, default_value_t = 1.0, value_parser = super::bounds::exaggeration)]
    pub exaggeration: f64,
    /// `static`: the loaded static equilibrium with the finite-element mesh model (forces,
    /// deflections); `kinematic`: rigid unloaded teeth (geometry and contact search only).
    #[arg(long, default_value = "static", value_parser = ["static", "kinematic"])]
    pub solver: String,
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    gearscope::config::limits::ROTATION_ANGLE_DEG.check("--pinion-angle", args.pinion_angle)?;
    if !gearscope::config::limits::DEFLECTION_EXAGGERATION.contains(args.exaggeration) {
        return Err(gearscope::Error::out_of_range(
            "--exaggeration",
            args.exaggeration,
            gearscope::config::limits::DEFLECTION_EXAGGERATION.describe(),
        )
        .into());
    }
    let view = View::parse(&args.view).unwrap_or_default();
    let source = SceneSource::new(params).context("building the gear geometry")?;
    let mut headless = Headless::new()?;
    let mut spec = SnapshotSpec {
        pinion_angle: args.pinion_angle.to_radians(),
        view,
        width: args.width,
        height: args.height,
        ..SnapshotSpec::default()
    };
    spec.options.exaggeration = args.exaggeration;
    let frame = if args.solver == "kinematic" {
        source.kinematic_frame(spec.pinion_angle)
    } else {
        let model = gearscope::compliance::FeMesh::new(
            params,
            &gearscope::compliance::ComplianceSettings::default(),
        )
        .context("building the finite-element mesh model")?;
        static_frame(&source, &model, spec.pinion_angle).context("static equilibrium")?
    };
    let shot = render_frame(&source, frame, &spec, &mut headless)?;
    shot.image.write_png(&args.out)?;
    super::emit(&format!(
        "wrote {} ({}×{} px, {} contact(s), adapter {} [{:?}], {}× MSAA)\n",
        args.out.display(),
        args.width,
        args.height,
        shot.frame.contacts.len(),
        headless.adapter_info.name,
        headless.adapter_info.device_type,
        headless.sample_count()
    ))
}
