//! How a recording is drawn and decimated.

use crate::scene::SceneFrame;
use crate::{Error, Result};
use std::f64::consts::TAU;

/// Drawing and decimation settings of a recording. Each field states its unit and default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordSettings {
    /// Logged frames per mesh cycle (a pinion rotation of 2π/z_p). Default 50 (0.36° of the
    /// 20-tooth pinion per frame). Frames are picked by pinion angle, see [`decimate`].
    pub frames_per_mesh_cycle: usize,
    /// Factor applied to the bearing deflections when placing the gears' outlines (dimensionless).
    /// Default 1 (true scale: deflections of tens of µm are then invisible; 100–300 shows them).
    /// Contact points, arrows and traces are never exaggerated.
    pub deflection_exaggeration: f64,
    /// Reference tooth force F_ref [N] for the drawing scales below. Default 21 285 N, the
    /// paper's M_brake / r_b,g (1000 N m over the 46.98 mm base radius); the CLI computes it from
    /// the parameters in use.
    pub reference_force: f64,
    /// Radius of a contact point carrying no force [m]. Default 0.3 mm.
    pub point_radius_min: f64,
    /// Growth of the contact point radius per F_ref of force [m]. Default 1.2 mm.
    pub point_radius_per_reference_force: f64,
    /// Length of a force arrow carrying F_ref [m]. Default 15 mm.
    pub arrow_length_per_reference_force: f64,
    /// How far back the drawn path of contact reaches, in mesh cycles; `None` (default) keeps the
    /// whole run ("the path so far"). The path is re-sent each frame, so its size grows with the
    /// square of the frames kept: bound it for long runs.
    pub contact_path_cycles: Option<f64>,
    /// Segments of each drawn reference circle. Default 360.
    pub circle_segments: usize,
}

impl Default for RecordSettings {
    fn default() -> Self {
        Self {
            frames_per_mesh_cycle: 50,
            deflection_exaggeration: 1.0,
            reference_force: 21_285.0,
            point_radius_min: 0.3e-3,
            point_radius_per_reference_force: 1.2e-3,
            arrow_length_per_reference_force: 15.0e-3,
            contact_path_cycles: None,
            circle_segments: 360,
        }
    }
}

impl RecordSettings {
    /// Checks every field; a broken setting is an input error that says which field.
    pub fn validate(&self) -> Result<()> {
        if self.frames_per_mesh_cycle == 0 {
            return Err(Error::out_of_range(
                "frames_per_mesh_cycle",
                self.frames_per_mesh_cycle,
                "≥ 1",
            ));
        }
        if self.circle_segments < 3 {
            return Err(Error::out_of_range(
                "circle_segments",
                self.circle_segments,
                "≥ 3",
            ));
        }
        let positive = [
            ("reference_force", self.reference_force),
            (
                "arrow_length_per_reference_force",
                self.arrow_length_per_reference_force,
            ),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::out_of_range(field, value, "finite and > 0"));
            }
        }
        let non_negative = [
            ("deflection_exaggeration", self.deflection_exaggeration),
            ("point_radius_min", self.point_radius_min),
            (
                "point_radius_per_reference_force",
                self.point_radius_per_reference_force,
            ),
            (
                "contact_path_cycles",
                self.contact_path_cycles.unwrap_or(0.0),
            ),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::out_of_range(field, value, "finite and ≥ 0"));
            }
        }
        Ok(())
    }

    /// The pinion rotation between two logged frames [rad]: 2π / (z_p · frames per mesh cycle).
    pub fn frame_spacing(&self, pinion_teeth: u32) -> f64 {
        TAU / (f64::from(pinion_teeth.max(1)) * self.frames_per_mesh_cycle.max(1) as f64)
    }
}

/// Indices of the frames to log: the first frame, then the first frame to enter each new bin of
/// pinion rotation of width 2π / (z_p · `frames_per_mesh_cycle`), measured from the first frame.
///
/// For solver output at a uniform step h with that width k·h (k an integer), this keeps every k-th
/// frame: ⌈N / k⌉ of N. Binning by angle rather than by index makes the count a property of the
/// rotation covered, whatever the output step. A tolerance of 10⁻⁶ of a bin absorbs rounding of
/// Γ at exact multiples of the bin width.
pub fn decimate(
    frames: &[SceneFrame],
    pinion_teeth: u32,
    frames_per_mesh_cycle: usize,
) -> Result<Vec<usize>> {
    if frames_per_mesh_cycle == 0 {
        return Err(Error::out_of_range("frames_per_mesh_cycle", 0, "≥ 1"));
    }
    if pinion_teeth == 0 {
        return Err(Error::out_of_range("pinion_teeth", 0, "≥ 1"));
    }
    let Some(first) = frames.first() else {
        return Ok(Vec::new());
    };
    let width = TAU / (f64::from(pinion_teeth) * frames_per_mesh_cycle as f64);
    let mut kept = vec![0];
    let mut last_bin = 0.0_f64;
    for (i, frame) in frames.iter().enumerate().skip(1) {
        let travel = (frame.pinion_angle - first.pinion_angle).abs();
        if !travel.is_finite() {
            return Err(Error::NonFinite {
                quantity: "pinion angle".into(),
                time_s: frame.time,
                pinion_angle_deg: frame.pinion_angle.to_degrees(),
            });
        }
        let bin = (travel / width + 1e-6).floor();
        if bin > last_bin {
            kept.push(i);
            last_bin = bin;
        }
    }
    Ok(kept)
}
