//! The explorer as a web page, in a real browser: Debian's Chromium headless (WebGL2 on its
//! SwiftShader software rasteriser) loads `web/dist` (built by `scripts/web.sh`) from a local
//! static server; `scripts/web_page_driver.py` drives it over the DevTools protocol and this
//! test checks what it brought back:
//!
//! - the screenshot shows the pinion's and the gear's fill colours inside their bodies and each
//!   loaded contact's marker in its kind's colour, at the places the page reports it drew them
//!   (the page's camera, as `tests/render.rs` uses the offscreen camera);
//! - a click on the *Speed sweep* tab and *Run sweep* runs the sweep in the solver's Web
//!   Worker with progress; *Cancel* stops it early and says so; a whole sweep returns every
//!   speed and its curve is drawn where the plot puts its points; a click on the curve's highest
//!   point (click-to-jump) starts the live run at that point's speed;
//! - the files, through the app's own buttons and the browser's downloads and file input:
//!   *Export traces (CSV)* arrives with the explorer's header and one finite row per frame of
//!   the run shown, its pinion turning at that run's speed; *Screenshot (PNG)* arrives at the
//!   page's size and shows both gears' fill colours; *Download TOML* arrives and reads back
//!   through gearscope's own parser to the paper preset the page runs; *Open TOML…* with that
//!   file's brake torque changed, then *Apply*, gives a run with the new brake torque (and the
//!   page's parameters differ from the paper's in that key alone); the pinion's profile-CSV
//!   *browse* button with a CSV, then *Apply*, gives a run with that measured profile;
//! - neither the page nor its Worker logged an error;
//! - the times (first frame, first steady state at 2000 rpm with the tables shipped and built
//!   in the browser, frame time) are printed for the README.
//!
//! Skipped with a notice when the page, Chromium or python3 is missing, unless
//! `GEARSCOPE_REQUIRE_WEB_TESTS=1` (CI), where a missing piece fails the test.

use serde_json::Value;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

fn required() -> bool {
    std::env::var("GEARSCOPE_REQUIRE_WEB_TESTS").is_ok_and(|v| v == "1")
}

/// The page and the browser, or `None` (with a notice) when a piece is missing.
fn page_or_skip() -> Option<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dist = root.join("web/dist");
    let chromium = std::env::var("GEARSCOPE_CHROMIUM").unwrap_or_else(|_| "chromium".into());
    let has = |cmd: &str| {
        Command::new(cmd)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let missing = if !dist.join("gearscope_bg.wasm").is_file() || !dist.join("index.html").is_file()
    {
        Some("the page web/dist (build it with scripts/web.sh)".to_string())
    } else if !has("python3") {
        Some("python3".to_string())
    } else if !has(&chromium) {
        Some(format!(
            "the browser `{chromium}` (apt-get install chromium)"
        ))
    } else {
        None
    };
    match missing {
        None => Some((dist, chromium)),
        Some(what) if required() => {
            panic!("GEARSCOPE_REQUIRE_WEB_TESTS=1 but {what} is missing")
        }
        Some(what) => {
            // Past the harness's capture of a passing test's output, so that `cargo test` shows it.
            let _ = writeln!(
                std::io::stderr(),
                "SKIPPED web page test (tests/web_page.rs): {what} is missing \
                 (GEARSCOPE_REQUIRE_WEB_TESTS=1 makes this a failure)"
            );
            None
        }
    }
}

type Image = (u32, u32, Vec<u8>);

fn read_png(path: &Path) -> Image {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).expect("screenshot"),
    ));
    let mut reader = decoder.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let info = reader.next_frame(&mut buf).expect("png frame");
    let channels = info.color_type.samples();
    let rgba = buf[..info.buffer_size()]
        .chunks(channels)
        .flat_map(|c| [c[0], c[1], c[2], if channels == 4 { c[3] } else { 255 }])
        .collect();
    (info.width, info.height, rgba)
}

fn pixel(img: &Image, x: i64, y: i64) -> Option<[i32; 3]> {
    let (w, h, data) = img;
    if x < 0 || y < 0 || x >= i64::from(*w) || y >= i64::from(*h) {
        return None;
    }
    let i = 4 * (y as usize * *w as usize + x as usize);
    Some([data[i].into(), data[i + 1].into(), data[i + 2].into()])
}

/// Whether a pixel within `r` px of (x, y) [pt = px here: device scale factor 1] passes `ok`.
fn near(img: &Image, (x, y): (f64, f64), r: i64, ok: impl Fn([i32; 3]) -> bool) -> bool {
    let (cx, cy) = (x.round() as i64, y.round() as i64);
    (-r..=r).any(|dy| (-r..=r).any(|dx| pixel(img, cx + dx, cy + dy).is_some_and(&ok)))
}

/// Within `tol` per channel of `c`.
fn close(c: [i32; 3], tol: i32) -> impl Fn([i32; 3]) -> bool {
    move |p| (0..3).all(|k| (p[k] - c[k]).abs() <= tol)
}

fn xy(v: &Value) -> (f64, f64) {
    (v[0].as_f64().expect("x"), v[1].as_f64().expect("y"))
}

/// The pixels within `tol` per channel of `c`.
fn count_close(img: &Image, c: [i32; 3], tol: i32) -> usize {
    let ok = close(c, tol);
    img.2
        .chunks(4)
        .filter(|p| ok([p[0].into(), p[1].into(), p[2].into()]))
        .count()
}

/// The explorer's trace CSV columns (src/app/plots.rs `csv_bytes`), written out here.
fn trace_csv_header() -> String {
    let mut h = vec![
        "time_s",
        "pinion_angle_deg",
        "transmission_error_m",
        "mesh_stiffness_n_per_m",
        "pinion_bearing_normal_n",
        "pinion_bearing_frictional_n",
        "gear_bearing_normal_n",
        "gear_bearing_frictional_n",
    ]
    .into_iter()
    .map(String::from)
    .collect::<Vec<_>>();
    for i in 0..3 {
        for c in ["pinion_tooth", "kind", "force_n", "overlap_m", "off_line_m"] {
            h.push(format!("pair{i}_{c}"));
        }
    }
    h.join(",")
}

/// The downloaded trace CSV against the run the page showed when *Export* was clicked.
fn check_trace_csv(path: &Path, before: &Value) {
    let text = std::fs::read_to_string(path).expect("the downloaded CSV");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(trace_csv_header().as_str()),
        "CSV header"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), 23, "CSV row {l:?}");
            cells[..8]
                .iter()
                .map(|c| c.parse::<f64>().expect("a number"))
                .collect()
        })
        .collect();
    let frames = before["run_frames"].as_u64().expect("run_frames") as usize;
    assert!(frames > 10, "{frames} frames shown");
    assert_eq!(rows.len(), frames, "CSV rows = frames of the run shown");
    assert!(
        rows.iter().flatten().all(|v| v.is_finite()),
        "non-finite values in the CSV"
    );
    // The pinion turns at the run's speed n: dΓ_p/dt = 6 n deg/s. The dynamic angle adds the
    // vibration (transmission error over the base radius, micro-radians against the radians
    // of a mesh cycle), so the end-to-end slope is within 1 % of 6 n.
    let rpm = before["run_rpm"].as_f64().expect("run_rpm");
    let (first, last) = (&rows[0], &rows[rows.len() - 1]);
    let slope = (last[1] - first[1]) / (last[0] - first[0]);
    assert!(
        (slope / (6.0 * rpm) - 1.0).abs() < 0.01,
        "pinion angle rate {slope} deg/s at {rpm} rpm"
    );
}

fn ms(v: &Value) -> String {
    v.as_f64().map_or("—".into(), |x| format!("{x:.0} ms"))
}

#[test]
fn the_web_page_draws_the_gears_and_contacts_and_runs_a_cancellable_sweep_in_headless_chromium() {
    let Some((dist, chromium)) = page_or_skip() else {
        return;
    };
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("web_page");
    let _ = std::fs::remove_dir_all(&out);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let status = Command::new("python3")
        .arg(root.join("scripts/web_page_driver.py"))
        .args(["--dist".as_ref(), dist.as_os_str()])
        .args(["--out".as_ref(), out.as_os_str()])
        .args(["--chromium", &chromium, "--sweep-range", "1000,3000,250"])
        .status()
        .expect("python3 runs the driver");
    let text = std::fs::read_to_string(out.join("result.json")).expect("the driver's result.json");
    let r: Value = serde_json::from_str(&text).expect("result.json parses");
    assert!(
        status.success(),
        "the browser run failed: {} (screenshot: {})",
        r["failure"],
        out.join("failure.png").display()
    );
    let steps = &r["steps"];

    // No error from the page or its Worker (warnings such as SwiftShader's "GPU stall due to
    // ReadPixels" are not errors).
    let errors: Vec<&Value> = r["console"]
        .as_array()
        .expect("console")
        .iter()
        .filter(|m| matches!(m["level"].as_str(), Some("error" | "exception" | "assert")))
        .collect();
    assert!(errors.is_empty(), "console errors: {errors:#?}");

    // The steady state at 2000 rpm (the explorer's default) with the finite-element model; the
    // shipped tables were used (the Worker says so), and then built in the browser on reload.
    let paused = &steps["paused"];
    assert_eq!(paused["run_rpm"].as_f64(), Some(2000.0));
    assert_eq!(paused["run_mode"].as_str(), Some("Dynamic"));
    let console_text: Vec<&str> = r["console"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|m| m["text"].as_str())
        .collect();
    assert!(
        console_text
            .iter()
            .any(|t| t.contains("table") && t.contains("loaded")),
        "the shipped tables were not used: {console_text:#?}"
    );
    assert!(
        console_text
            .iter()
            .any(|t| t.contains("built in the browser")),
        "?tables=build did not build the tables: {console_text:#?}"
    );

    // Gear colours inside the bodies (style.rs: pinion 74,118,168; gear 176,124,64), within 12
    // per channel (blending of the 1-px anti-aliased edges does not reach the body's middle).
    let img = read_png(&out.join("page.png"));
    for (name, colour) in [
        ("pinion_body", [74, 118, 168]),
        ("gear_body", [176, 124, 64]),
    ] {
        let at = xy(&paused[name]);
        assert!(
            near(&img, at, 1, close(colour, 12)),
            "{name} at {at:?}: {:?}, not {colour:?}",
            pixel(&img, at.0 as i64, at.1 as i64)
        );
    }
    // Each loaded contact's marker in its kind's colour at its centre (a filled disc; the force
    // arrow is drawn below it), within 30 per channel, 1 px.
    let contacts = paused["contacts"].as_array().expect("contacts");
    let loaded: Vec<&Value> = contacts
        .iter()
        .filter(|c| c["force_n"].as_f64().unwrap_or(0.0) > 0.0)
        .collect();
    assert!(
        !loaded.is_empty(),
        "no loaded contact in the frame shown: {contacts:?}"
    );
    for c in &loaded {
        // style.rs: involute 60,220,110; pinion tip 236,52,84; gear tip 190,80,240.
        let colour = match c["kind"].as_str() {
            Some("involute_involute") => [60, 220, 110],
            Some("pinion_tip_on_gear_flank") => [236, 52, 84],
            Some("gear_tip_on_pinion_flank") => [190, 80, 240],
            k => panic!("contact of unknown kind {k:?}"),
        };
        let at = (c["x"].as_f64().unwrap(), c["y"].as_f64().unwrap());
        assert!(
            near(&img, at, 1, close(colour, 30)) || near(&img, at, 1, close([255, 140, 0], 30)),
            "contact {c} at {at:?}: {:?}",
            pixel(&img, at.0 as i64, at.1 as i64)
        );
    }

    // The sweep: progress reported, the cancel stopped it early and said so.
    let progress = &steps["sweep_progress"]["sweep_done"];
    assert_eq!(
        progress[1].as_u64(),
        Some(641),
        "600..7000 step 10: 641 speeds"
    );
    let cancelled = &steps["cancelled"];
    let message = cancelled["sweep_message"].as_str().unwrap_or_default();
    assert!(message.contains("(cancelled)"), "after Cancel: {message:?}");
    let kept = cancelled["sweep_rows"].as_u64().unwrap();
    assert!(
        (2..641).contains(&kept),
        "{kept} rows kept after the cancel"
    );
    // The whole sweep: every speed, and its pinion-normal curve drawn where the plot put its
    // points (a saturated plot colour within 4 px: a 1-px line, and the plot's transform is
    // the one of the frame the page last reported, which may lie a frame before the picture;
    // the plot background and grid are grey).
    let sweep = &steps["sweep"];
    assert_eq!(sweep["sweep_rows"].as_u64(), Some(9));
    assert_eq!(sweep["sweep_message"].as_str(), Some("9 speeds"));
    let img = read_png(&out.join("sweep.png"));
    let saturated = |p: [i32; 3]| p.iter().max().unwrap() - p.iter().min().unwrap() > 60;
    for pt in sweep["sweep_points"].as_array().expect("points") {
        let at = xy(pt);
        assert!(
            near(&img, at, 2, saturated),
            "no curve at sweep point {at:?}"
        );
    }

    // Click-to-jump: a click on the highest pinion-normal point of the sweep (at another speed
    // than the run shown) started a live run at that point's speed. The click is at the point's
    // drawn position (CDP takes fractional pixels) and JumpTo rounds the clicked speed to 10 rpm,
    // so it gives the point's speed (a multiple of 250 rpm) while the click is within 5 rpm of
    // it: within 5 rpm × the plot's scale in px, checked to exceed 1 px.
    let jump = &r["jump"];
    let target = jump["target_rpm"]
        .as_f64()
        .expect("the jump's target speed");
    let px_per_rpm = jump["px_per_rpm"].as_f64().expect("the sweep plot's scale");
    assert!(
        5.0 * px_per_rpm > 1.0,
        "sweep plot scale {px_per_rpm} px/rpm"
    );
    assert_eq!(
        steps["jumped"]["run_rpm"].as_f64(),
        Some(target),
        "after the click at {} on the sweep point of {target} rpm",
        jump["at"]
    );
    assert_eq!(steps["jumped"]["run_mode"].as_str(), Some("Dynamic"));

    // The downloads and the file input (step 2b of the driver).
    let downloads = &r["downloads"];
    let file = |k: &str| PathBuf::from(downloads[k]["path"].as_str().expect("a download"));
    check_trace_csv(&file("csv"), &steps["before_csv"]);
    assert!(
        steps["csv"]["export_message"]
            .as_str()
            .is_some_and(|m| m == "downloaded gearscope_traces.csv"),
        "export message {}",
        steps["csv"]["export_message"]
    );
    // The PNG: the page's size in pixels (1280 × 800 points at the page's scale), both gear
    // fills in it (as in page.png above: within 12 per channel), thousands of pixels each.
    let png = read_png(&file("png"));
    let ppp = steps["png"]["pixels_per_point"]
        .as_f64()
        .expect("pixels_per_point");
    assert_eq!(
        (png.0, png.1),
        ((1280.0 * ppp).round() as u32, (800.0 * ppp).round() as u32),
        "the downloaded screenshot's size"
    );
    for colour in [[74, 118, 168], [176, 124, 64]] {
        let n = count_close(&png, colour, 12);
        assert!(n > 2000, "{n} pixels of {colour:?} in the downloaded PNG");
    }
    // The TOML: read back through gearscope's parser, the paper preset the page runs, and the
    // same as the page's own report of its parameters.
    let toml = std::fs::read_to_string(file("toml")).expect("the downloaded TOML");
    let saved = gearscope::config::parse(&toml).expect("the downloaded TOML parses");
    assert_eq!(saved, gearscope::Params::default(), "the downloaded TOML");
    let page_params = |step: &str| {
        let text = steps[step]["params_toml"].as_str().expect("params_toml");
        gearscope::config::parse(text).expect("the page's parameters parse")
    };
    assert_eq!(page_params("toml"), saved);
    // Open TOML… with the brake torque changed: the editor says so, Apply runs with it, and the
    // parameters in use differ from the paper's by that key alone.
    let opened = &steps["toml_opened"];
    assert_eq!(
        opened["file_message"],
        serde_json::json!([true, "loaded brake.toml (press Apply)"])
    );
    let applied = &steps["toml_applied"];
    assert_eq!(applied["run_brake_torque_n_m"].as_f64(), Some(637.5));
    let mut in_use = page_params("toml_applied");
    assert_eq!(in_use.drive.brake_torque, 637.5);
    in_use.drive.brake_torque = gearscope::Params::default().drive.brake_torque;
    assert_eq!(
        in_use,
        gearscope::Params::default(),
        "besides the brake torque"
    );
    // The pinion's profile CSV through its browse button: read without a problem, applied,
    // and the run after it has the file's four samples.
    let chosen = &steps["profile_chosen"];
    assert_eq!(
        chosen["param_errors"].as_array().map(Vec::len),
        Some(0),
        "problems after choosing the profile: {}",
        chosen["param_errors"]
    );
    let profile = &steps["profile_applied"]["run_pinion_profile"];
    assert_eq!(profile["path"].as_str(), Some("pinion_profile.csv"));
    assert_eq!(profile["samples"].as_u64(), Some(4));
    // Every file dialog and download came with the click's user activation.
    let blocked: Vec<&&str> = console_text
        .iter()
        .filter(|t| t.contains("user activation"))
        .collect();
    assert!(blocked.is_empty(), "blocked by the browser: {blocked:?}");

    // The figures for the README.
    let played = &steps["played"];
    let built = &steps["built_tables"];
    eprintln!(
        "web page in {}: first frame {}; steady state at 2000 rpm {} (tables shipped), {} (tables \
         built in the browser); frame interval {} mean, explorer ui {} mean / {} max, egui CPU {} \
         per frame; 9-speed sweep {:.1} s; whole browser run {:.0} s",
        r["browser"]["product"],
        ms(&steps["steady"]["first_frame_ms"]),
        ms(&steps["steady"]["steady_state_ms"]),
        ms(&built["steady_state_ms"]),
        ms(&played["frame_interval_ms_mean"]),
        ms(&played["ui_ms_mean"]),
        ms(&played["ui_ms_max"]),
        ms(&played["cpu_ms_mean"]),
        r["sweep_wall_s"].as_f64().unwrap_or(f64::NAN),
        r["total_wall_s"].as_f64().unwrap_or(f64::NAN),
    );
    eprintln!(
        "  downloads: CSV {} B, PNG {} B, TOML {} B; clicks per button (Apply is used twice; \
         a missed click is retried): {}",
        downloads["csv"]["bytes"],
        downloads["png"]["bytes"],
        downloads["toml"]["bytes"],
        r["clicks"]
    );
    for t in console_text.iter().filter(|t| t.starts_with("gearscope:")) {
        eprintln!("  {t}");
    }
    // The screenshot for the README (assets/web_page.png) when asked.
    if let Ok(to) = std::env::var("GEARSCOPE_WEB_SCREENSHOT") {
        std::fs::copy(out.join("page.png"), to).expect("copy the screenshot");
    }
}
