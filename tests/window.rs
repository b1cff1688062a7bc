//! Window test: `gearscope explore --screenshot FILE.png --frames N` opens the explorer under a
//! virtual X server (Xvfb), takes a screenshot after N frames and exits; the PNG must have the
//! window's size (1280×800 logical px at scale 1) and must not be blank.
//!
//! Without `xvfb-run` or a graphics adapter the test prints `SKIPPED render test …` and passes,
//! unless `GEARSCOPE_REQUIRE_GPU_TESTS=1` is set (CI), when it fails.
#![cfg(feature = "gui")]

/// Prints past the test harness's output capture (straight to the process's stderr), so that
/// a plain `cargo test` shows which rendering tests were skipped.
macro_rules! skipped_note {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

use std::process::Command;

fn require() -> bool {
    std::env::var("GEARSCOPE_REQUIRE_GPU_TESTS").as_deref() == Ok("1")
}

fn skip(why: &str) {
    if require() {
        panic!("window test: {why} (GEARSCOPE_REQUIRE_GPU_TESTS=1)");
    }
    skipped_note!("SKIPPED render test explore_window_screenshot: {why}");
}

fn xdg_runtime_dir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join("gearscope-xdg");
    let _ = std::fs::create_dir_all(&dir);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
    }
    dir
}

#[test]
fn explore_under_xvfb_writes_a_non_blank_screenshot_of_the_window_size() {
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        return skip("xvfb-run is not installed");
    }
    if let Err(e) = gearscope::render::Headless::new() {
        return skip(&format!("no graphics adapter: {e}"));
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let png_path = dir.path().join("explore.png");
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_gearscope"))
        // Rigid kinematics: no finite-element build, so the first frame comes at once.
        .args([
            "explore",
            "--solver",
            "kinematic",
            "--frames",
            "5",
            "--screenshot",
        ])
        .arg(&png_path)
        .env("XDG_RUNTIME_DIR", xdg_runtime_dir())
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("run xvfb-run");
    let log = format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    if !out.status.success() || !png_path.exists() {
        let stderr = String::from_utf8_lossy(&out.stderr);
        if stderr.contains("adapter")
            || stderr.contains("Vulkan")
            || stderr.to_lowercase().contains("wgpu")
        {
            return skip(&format!("no usable graphics adapter under Xvfb:\n{log}"));
        }
        panic!("explore failed:\n{log}");
    }
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&png_path).expect("open png"),
    ));
    let mut reader = decoder.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size().expect("png size")];
    let info = reader.next_frame(&mut buf).expect("png data");
    // The window is 1280×800 logical points and Xvfb reports scale 1.
    assert_eq!((info.width, info.height), (1280, 800), "{log}");
    let bytes = &buf[..info.buffer_size()];
    let channels = info.color_type.samples();
    // Not blank: many distinct colours (panels, text, both gears, the line of action), and no
    // single colour covers more than 90 % of the image.
    let mut counts = std::collections::HashMap::new();
    for px in bytes.chunks_exact(channels) {
        *counts.entry(px[..3].to_vec()).or_insert(0usize) += 1;
    }
    let total = (info.width * info.height) as usize;
    let biggest = counts.values().copied().max().unwrap_or(0);
    assert!(counts.len() > 50, "only {} colours", counts.len());
    assert!(
        biggest < total * 9 / 10,
        "one colour covers {biggest} of {total} px"
    );
}

#[test]
fn explore_without_a_display_explains_how_to_run_headless() {
    let out = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .arg("explore")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("run gearscope");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("xvfb-run") && stderr.contains("snapshot"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}
