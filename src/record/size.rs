//! The size of a recording before it is written: a recording grows linearly with the frames
//! it logs (each tooth meeting's path of contact is logged only while it moves), so its size is
//! a fixed part (outlines, circles, documents, blueprint) plus a part per frame.

/// Bytes per logged frame, measured on the paper set at 2000 rpm, 50 frames per mesh cycle
/// (tests/record.rs, `a_recording_grows_linearly_with_the_frames_recorded`: 636 B), rounded up.
pub const BYTES_PER_FRAME: f64 = 700.0;

/// The fixed part [bytes]: the 4-cycle recording of that test less its frames (≈ 400 kB),
/// rounded up.
pub const FIXED_BYTES: f64 = 500e3;

/// Above this estimated size `record` warns before it starts solving [bytes].
pub const LARGE_RECORDING_BYTES: f64 = 1e9;

/// The estimated size of a recording that logs `frames` frames [bytes].
pub fn estimated_bytes(frames: usize) -> f64 {
    FIXED_BYTES + BYTES_PER_FRAME * frames as f64
}

/// The warning for a recording of `frames` frames, when its estimated size is above
/// [`LARGE_RECORDING_BYTES`].
pub fn large_recording_warning(frames: usize) -> Option<String> {
    let bytes = estimated_bytes(frames);
    (bytes > LARGE_RECORDING_BYTES).then(|| {
        format!(
            "the recording will be about {:.1} GB ({frames} frames of about {BYTES_PER_FRAME:.0} B): \
             lower --cycles or --frames-per-cycle for a smaller file",
            bytes / 1e9
        )
    })
}
