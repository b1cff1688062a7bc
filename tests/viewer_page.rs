//! The recording as a user sees it (issue 16): `gearscope record` writes a recording, the official
//! viewer of the SDK's version serves it (`rerun --serve-web`, from the pip package
//! rerun-sdk==0.36.3) on 127.0.0.1, Debian's headless `chromium` (software WebGL) opens it in the
//! light and in the dark theme and takes a screenshot, and the pixels are checked:
//! * the scene view is found as the backdrop (the explorer's background colour, drawn by the
//!   recording behind the gears);
//! * the gear bodies cover the share of it that the geometry says: the outlines' areas (shoelace)
//!   over the backdrop's bounding box, both computed here from the gear set, independently of the
//!   viewer. Outlines, reference circles and the line of action are drawn over the fill, so the
//!   fill colour shows on a little less than that (measured 85–95 %): at least 70 % of it must;
//! * the contact markers (the explorer's contact colours) are visible: at least one marker's worth
//!   of pixels (a marker at zero load is a disc of 5 UI points radius, 78 px at 1 px per point).
//!
//! The viewer needs 15–40 s to load its WebAssembly under a software rasterizer, and headless
//! Chromium takes its screenshot when the page has loaded: the page opened is a wrapper served
//! here that holds the viewer in a full-window frame and one image whose response is held back,
//! so that "loaded" comes after the viewer has drawn (retried once with a longer hold).
//!
//! Without `rerun` 0.36.3 or `chromium` the test prints `SKIPPED viewer test …` and passes,
//! unless `GEARSCOPE_REQUIRE_VIEWER_TESTS=1` is set (CI), when it fails. The rerun binary is
//! `$GEARSCOPE_RERUN_BIN` (else `rerun` on the PATH), the browser `$GEARSCOPE_CHROMIUM` (else
//! `chromium`). Screenshots: `$CARGO_TARGET_TMPDIR/viewer_page/{light,dark}.png`.
#![cfg(feature = "rerun")]

use gearscope::contact::{scene_static, MeshKinematics};
use gearscope::geometry::GearPair;
use gearscope::record::style::{palette, Rgba8};
use gearscope::Params;
use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Prints past the test harness's output capture.
macro_rules! note {
    ($($t:tt)*) => {{
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

const REQUIRE: &str = "GEARSCOPE_REQUIRE_VIEWER_TESTS";
const VERSION: &str = "0.36.3";
/// Largest segment of the recorded outlines [m], as `gearscope record` draws them.
const MAX_SEGMENT: f64 = 0.1e-3;
/// Window of the browser [px].
const WINDOW: (u32, u32) = (1280, 800);

/// Skips (or fails, in CI) with a reason.
fn unavailable(why: &str) {
    if std::env::var(REQUIRE).as_deref() == Ok("1") {
        panic!("viewer test: {why} ({REQUIRE}=1)");
    }
    note!("SKIPPED viewer test: {why}");
}

/// A tool from `var` or the PATH, with the output of `args`.
fn tool(var: &str, default: &str, args: &[&str]) -> Option<(PathBuf, String)> {
    let path = std::env::var_os(var).map_or_else(|| PathBuf::from(default), PathBuf::from);
    let out = Command::new(&path).args(args).output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout).into_owned()
        + &String::from_utf8_lossy(&out.stderr);
    out.status.success().then_some((path, text))
}

/// A child in its own process group, ended with the group (the pip `rerun` is a Python
/// launcher that starts the viewer binary as its child).
struct Group(Child);

impl Group {
    fn spawn(cmd: &mut Command) -> Group {
        Group(cmd.process_group(0).spawn().expect("spawn"))
    }
}

impl Drop for Group {
    fn drop(&mut self) {
        let _ = Command::new("kill")
            .arg("-TERM")
            .arg(format!("-{}", self.0.id()))
            .status();
        let _ = self.0.wait();
    }
}

fn free_port() -> u16 {
    let l = TcpListener::bind("127.0.0.1:0").expect("bind");
    l.local_addr().expect("addr").port()
}

fn wait_for_port(port: u16, limit: Duration) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        if TcpStream::connect(("127.0.0.1", port)).is_ok() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    false
}

/// Serves the wrapper page at `/` (the viewer in a full-window frame, and an image from `/hold`)
/// and answers `/hold` after `hold`. Runs until the process ends.
fn serve_wrapper(viewer_url: String, hold: Duration) -> u16 {
    let listener = TcpListener::bind("127.0.0.1:0").expect("bind wrapper");
    let port = listener.local_addr().expect("addr").port();
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let url = viewer_url.clone();
            std::thread::spawn(move || answer(stream, &url, hold));
        }
    });
    port
}

fn answer(mut stream: TcpStream, viewer_url: &str, hold: Duration) {
    let mut buf = [0u8; 4096];
    let n = stream.read(&mut buf).unwrap_or(0);
    let request = String::from_utf8_lossy(&buf[..n]);
    let (kind, body): (&str, Vec<u8>) = if request.starts_with("GET /hold") {
        std::thread::sleep(hold);
        ("image/gif", b"GIF89a\x01\x00\x01\x00\x00\x00\x00;".to_vec())
    } else {
        let page = format!(
            "<!doctype html><html><body style=\"margin:0;overflow:hidden\">\
             <iframe style=\"border:0;width:100vw;height:100vh;display:block\" src=\"{viewer_url}\">\
             </iframe><img src=\"/hold\" style=\"position:absolute;width:1px;height:1px\">\
             </body></html>"
        );
        ("text/html", page.into_bytes())
    };
    let head = format!(
        "HTTP/1.1 200 OK\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    let _ = stream.write_all(head.as_bytes());
    let _ = stream.write_all(&body);
}

/// An RGB screenshot.
struct Shot {
    width: usize,
    height: usize,
    rgb: Vec<[u8; 3]>,
}

impl Shot {
    fn read(path: &Path) -> Option<Shot> {
        let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).ok()?));
        let mut reader = decoder.read_info().ok()?;
        let mut buf = vec![0; reader.output_buffer_size()?];
        let info = reader.next_frame(&mut buf).ok()?;
        let channels = info.color_type.samples();
        let rgb = buf[..info.buffer_size()]
            .chunks_exact(channels)
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        Some(Shot {
            width: info.width as usize,
            height: info.height as usize,
            rgb,
        })
    }

    fn at(&self, x: usize, y: usize) -> [u8; 3] {
        self.rgb[y * self.width + x]
    }
}

fn near(p: [u8; 3], c: Rgba8, tol: i32) -> bool {
    (0..3).all(|i| (i32::from(p[i]) - i32::from(c[i])).abs() <= tol)
}

/// Bounding box (x0, y0, x1, y1), exclusive ends, of the pixels of colour `c`, when there are
/// more than `min` of them.
fn bbox(shot: &Shot, c: Rgba8, tol: i32, min: usize) -> Option<(usize, usize, usize, usize)> {
    let (mut x0, mut y0, mut x1, mut y1, mut n) = (usize::MAX, usize::MAX, 0, 0, 0);
    for y in 0..shot.height {
        for x in 0..shot.width {
            if near(shot.at(x, y), c, tol) {
                (x0, y0, x1, y1, n) = (x0.min(x), y0.min(y), x1.max(x + 1), y1.max(y + 1), n + 1);
            }
        }
    }
    (n > min).then_some((x0, y0, x1, y1))
}

fn count(shot: &Shot, region: (usize, usize, usize, usize), c: Rgba8, tol: i32) -> usize {
    let (x0, y0, x1, y1) = region;
    (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .filter(|&(x, y)| near(shot.at(x, y), c, tol))
        .count()
}

/// Shoelace area of a closed polygon [m²].
fn area(polygon: &[[f64; 2]]) -> f64 {
    let n = polygon.len();
    0.5 * (0..n)
        .map(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        .abs()
}

/// The geometry's shares of the backdrop's bounding box covered by the pinion and the gear: the
/// backdrop spans the tip circles plus 8 % of the centre distance a on every side (record::scene).
fn expected_shares() -> (f64, f64) {
    let params = Params::default();
    let pair = GearPair::new(&params);
    let kin = MeshKinematics::new(&pair).expect("paper geometry");
    let scene = scene_static(&kin, MAX_SEGMENT);
    let (rp, rg) = (
        scene.pinion_circles.tip_radius,
        scene.gear_circles.tip_radius,
    );
    let a = pair.center_distance;
    let m = 0.08 * a;
    let width = rp + a + rg + 2.0 * m;
    let height = 2.0 * rp.max(rg) + 2.0 * m;
    (
        area(&scene.pinion_outline) / (width * height),
        area(&scene.gear_outline) / (width * height),
    )
}

/// Headless Chromium's screenshot of `url` into `out` (false if it produced none).
fn screenshot(chromium: &Path, url: &str, out: &Path, dark: bool, profile: &Path) -> bool {
    let mut cmd = Command::new(chromium);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--use-gl=angle",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--hide-scrollbars",
        "--no-first-run",
        "--disable-extensions",
        "--virtual-time-budget=5000",
    ])
    .arg(format!("--window-size={},{}", WINDOW.0, WINDOW.1))
    .arg(format!("--user-data-dir={}", profile.display()))
    .arg(format!("--screenshot={}", out.display()))
    .args(dark.then_some("--force-dark-mode"))
    .arg(url)
    .stdout(Stdio::null())
    .stderr(Stdio::null());
    let mut child = Group::spawn(&mut cmd);
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(240) {
        if let Ok(Some(_)) = child.0.try_wait() {
            return out.exists();
        }
        std::thread::sleep(Duration::from_millis(250));
    }
    false
}

/// What one screenshot shows.
#[derive(Debug)]
struct Seen {
    scene: (usize, usize, usize, usize),
    pinion_share: f64,
    gear_share: f64,
    contact_pixels: [usize; 4],
    ui_luma: u32,
}

fn inspect(shot: &Shot) -> Option<Seen> {
    let scene = bbox(shot, palette::BACKGROUND, 3, 10_000)?;
    let (x0, y0, x1, y1) = scene;
    let pixels = ((x1 - x0) * (y1 - y0)) as f64;
    let share = |c| count(shot, scene, c, 6) as f64 / pixels;
    let contact_pixels = [
        palette::INVOLUTE_CONTACT,
        palette::PINION_TIP_CONTACT,
        palette::GEAR_TIP_CONTACT,
        palette::BACK_FLANK_CONTACT,
    ]
    .map(|c| count(shot, scene, c, 12));
    // The viewer's own background beside the scene view's top-left corner (the top bar).
    let [r, g, b] = shot.at(shot.width / 2, 4);
    Some(Seen {
        scene,
        pinion_share: share(palette::PINION_FILL),
        gear_share: share(palette::GEAR_FILL),
        contact_pixels,
        ui_luma: (u32::from(r) + u32::from(g) + u32::from(b)) / 3,
    })
}

#[test]
fn the_viewer_shows_the_gear_bodies_and_the_contact_markers_in_both_themes() {
    let Some((rerun, version)) = tool("GEARSCOPE_RERUN_BIN", "rerun", &["--version"]) else {
        return unavailable("no `rerun` (pip install rerun-sdk==0.36.3; or set GEARSCOPE_RERUN_BIN)");
    };
    if !version.contains(VERSION) {
        return unavailable(&format!("`rerun --version` is not {VERSION}: {}", version.trim()));
    }
    let Some((chromium, _)) = tool("GEARSCOPE_CHROMIUM", "chromium", &["--version"]) else {
        return unavailable("no `chromium` (apt-get install chromium; or set GEARSCOPE_CHROMIUM)");
    };
    let started = Instant::now();
    let dir = tempfile::tempdir().expect("tempdir");
    let rrd = dir.path().join("mesh.rrd");
    let out = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(["record", "--rpm", "2000", "--cycles", "1", "--model", "linear", "--out"])
        .arg(&rrd)
        .output()
        .expect("run gearscope record");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));

    let (web, grpc) = (free_port(), free_port());
    let _server = Group::spawn(
        Command::new(&rerun)
            .arg("--serve-web")
            .arg(&rrd)
            .args(["--bind", "127.0.0.1", "--web-viewer-port"])
            .arg(web.to_string())
            .arg("--port")
            .arg(grpc.to_string())
            .stdout(Stdio::null())
            .stderr(Stdio::null()),
    );
    assert!(
        wait_for_port(web, Duration::from_secs(60)) && wait_for_port(grpc, Duration::from_secs(60)),
        "rerun --serve-web did not listen on 127.0.0.1:{web} and :{grpc}"
    );
    let viewer_url =
        format!("http://127.0.0.1:{web}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{grpc}%2Fproxy");

    let shots = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("viewer_page");
    std::fs::create_dir_all(&shots).expect("screenshot dir");
    let (pinion_expected, gear_expected) = expected_shares();
    for (theme, dark) in [("light", false), ("dark", true)] {
        let png = shots.join(format!("{theme}.png"));
        let mut seen = None;
        for hold in [25, 60] {
            let _ = std::fs::remove_file(&png);
            let page = serve_wrapper(viewer_url.clone(), Duration::from_secs(hold));
            let profile = dir.path().join(format!("profile-{theme}-{hold}"));
            if screenshot(&chromium, &format!("http://127.0.0.1:{page}/"), &png, dark, &profile) {
                seen = Shot::read(&png).and_then(|s| inspect(&s));
            }
            if seen.is_some() {
                break;
            }
            note!("viewer test ({theme}): no scene after a {hold} s hold, retrying");
        }
        let seen = seen.unwrap_or_else(|| panic!("{theme}: no scene view in {}", png.display()));
        note!(
            "viewer test ({theme}): scene view {:?}, pinion {:.1} % (geometry {:.1} %), gear {:.1} % \
             (geometry {:.1} %), contact marker pixels {:?}, UI luma {}; {}",
            seen.scene,
            100.0 * seen.pinion_share,
            100.0 * pinion_expected,
            100.0 * seen.gear_share,
            100.0 * gear_expected,
            seen.contact_pixels,
            seen.ui_luma,
            png.display()
        );
        // The theme really is the one asked for: the viewer's top bar is light or dark.
        if dark {
            assert!(seen.ui_luma < 90, "{theme}: UI luma {}", seen.ui_luma);
        } else {
            assert!(seen.ui_luma > 160, "{theme}: UI luma {}", seen.ui_luma);
        }
        for (what, got, want) in [
            ("pinion", seen.pinion_share, pinion_expected),
            ("gear", seen.gear_share, gear_expected),
        ] {
            assert!(
                got >= 0.7 * want && got <= 1.05 * want,
                "{theme}: {what} covers {:.1} % of the scene view, the geometry {:.1} %",
                100.0 * got,
                100.0 * want
            );
        }
        let markers: usize = seen.contact_pixels.iter().sum();
        assert!(markers >= 60, "{theme}: contact marker pixels {markers}");
    }
    note!("viewer test: {:.0} s", started.elapsed().as_secs_f64());
}
