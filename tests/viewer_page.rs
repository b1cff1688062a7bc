//! The recording as a user sees it (issue 16): `gearscope record` writes a recording, the official
//! viewer of the SDK's version serves it (`rerun --serve-web FILE.rrd`, from the pip package
//! rerun-sdk==0.36.3) on 127.0.0.1, and Debian's headless `chromium` (software WebGL through
//! SwiftShader) opens the viewer page in the light and then in the dark colour scheme.
//! `scripts/viewer_page_driver.py` takes a screenshot every 3 s; the test inspects each and moves
//! on once two in a row show the same scene view with both gear fills and a contact marker in it
//! (the viewer has loaded the recording and stands paused at the first contact entry, as the
//! blueprint says). It then checks that picture, by pixels:
//! * the scene view is found as the backdrop (the explorer's background colour, drawn by the
//!   recording behind the gears), and it is whole: its bounding box has the aspect ratio of the
//!   backdrop's rectangle, within 3 % (the blueprint frames the 2-D view on that rectangle;
//!   without those bounds the viewer crops the gear off the view's right edge);
//! * the gear bodies cover the share of it that the geometry says: each outline's area
//!   (shoelace) over the backdrop's rectangle, both computed here from the gear set, independently
//!   of the viewer and of the recording's code. A pixel counts when it is the fill colour as the
//!   viewer shades its strips ([`shaded`]). Outlines, reference circles and the line of action
//!   are drawn over the fill, so it shows on somewhat less than that (measured 93–94 %): at least
//!   80 % of it, and at most 105 % (anti-aliased edges);
//! * the contact markers (the explorer's contact colours) are visible: at least one marker's worth
//!   of pixels (a marker at zero load is a disc of 5 UI points radius, 78 px at 1 px per point:
//!   at least 60 px);
//! * the theme is the one asked for: the viewer's top bar is light (luma > 160) or dark (< 90).
//!
//! Without `rerun` 0.36.3, `chromium` or `python3` the test prints `SKIPPED viewer test …` and
//! passes, unless `GEARSCOPE_REQUIRE_VIEWER_TESTS=1` is set (CI), when it fails. The rerun binary
//! is `$GEARSCOPE_RERUN_BIN` (else `rerun` on the PATH), the browser `$GEARSCOPE_CHROMIUM` (else
//! `chromium`). Screenshots: `$CARGO_TARGET_TMPDIR/viewer_page/{light,dark}.png`; with
//! `GEARSCOPE_VIEWER_SCREENSHOT=PATH` the light one is copied there (the README's picture).
//!
//! Every process started (the server, the driver and its browser) runs in its own process group
//! and is ended with it when the test ends, also on a failure; the whole test is bounded by
//! [`LIMIT`].
#![cfg(feature = "rerun")]

use gearscope::contact::MeshKinematics;
use gearscope::geometry::GearPair;
use gearscope::record::style::{palette, Rgba8};
use gearscope::scene::scene_static;
use gearscope::Params;
use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc;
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
/// The whole test, both themes: 95–200 s on the shared 2-core machine at load averages of 9–14
/// (each screenshot of the software-rendered page took 10–25 s there).
const LIMIT: Duration = Duration::from_secs(300);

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
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    out.status.success().then_some((path, text))
}

/// A child in its own process group, ended with the whole group on drop (the pip `rerun` is a
/// Python launcher that starts the viewer binary as its child; the driver starts Chromium).
struct Group(Child);

impl Group {
    fn spawn(cmd: &mut Command) -> Group {
        Group(cmd.process_group(0).spawn().expect("spawn"))
    }

    fn signal(&self, sig: &str) {
        let _ = Command::new("kill")
            .arg(sig)
            .arg("--")
            .arg(format!("-{}", self.0.id()))
            .stderr(Stdio::null())
            .status();
    }
}

impl Drop for Group {
    fn drop(&mut self) {
        self.signal("-TERM");
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(5) {
            if let Ok(Some(_)) = self.0.try_wait() {
                // The leader is gone; what else of the group remains goes too.
                self.signal("-KILL");
                return;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        self.signal("-KILL");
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

/// Bounding box (x0, y0, x1, y1), exclusive ends, of the rows and columns holding at least
/// `line` pixels of colour `c`, when there are more than `min` of them in all: the backdrop, and
/// not the odd anti-aliased pixel of the viewer's own (dark) interface that happens to match.
fn bbox(
    shot: &Shot,
    c: Rgba8,
    tol: i32,
    min: usize,
    line: usize,
) -> Option<(usize, usize, usize, usize)> {
    let (mut rows, mut cols) = (vec![0usize; shot.height], vec![0usize; shot.width]);
    for (i, p) in shot.rgb.iter().enumerate() {
        if near(*p, c, tol) {
            rows[i / shot.width] += 1;
            cols[i % shot.width] += 1;
        }
    }
    let span = |v: &[usize]| {
        let first = v.iter().position(|&n| n >= line)?;
        let last = v.iter().rposition(|&n| n >= line)?;
        Some((first, last + 1))
    };
    let ((x0, x1), (y0, y1)) = (span(&cols)?, span(&rows)?);
    (rows.iter().sum::<usize>() > min).then_some((x0, y0, x1, y1))
}

fn count(shot: &Shot, region: (usize, usize, usize, usize), ok: impl Fn([u8; 3]) -> bool) -> usize {
    let (x0, y0, x1, y1) = region;
    (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .filter(|&(x, y)| ok(shot.at(x, y)))
        .count()
}

/// Whether `p` is the colour `c` as the viewer shades it: k·c within `tol` per channel, for a k
/// in [0.6, 1.05]. The viewer draws the fill's scanline strips (and the markers) darkened towards
/// their edges: measured k = 0.74, 0.88 and 1.0 across the strips, channel by channel alike.
fn shaded(c: Rgba8, tol: f64) -> impl Fn([u8; 3]) -> bool {
    let c = [f64::from(c[0]), f64::from(c[1]), f64::from(c[2])];
    let cc: f64 = c.iter().map(|v| v * v).sum();
    move |p| {
        let p = p.map(f64::from);
        let k = (0..3).map(|i| p[i] * c[i]).sum::<f64>() / cc;
        (0.6..=1.05).contains(&k) && (0..3).all(|i| (p[i] - k * c[i]).abs() <= tol)
    }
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

/// What the geometry says the scene view shows.
struct Expected {
    /// Shares of the backdrop's rectangle covered by the pinion's and the gear's outline.
    pinion: f64,
    gear: f64,
    /// Width over height of the backdrop's rectangle.
    aspect: f64,
}

/// The backdrop spans the tip circles plus 8 % of the centre distance a on every side
/// (record::scene_log); the gears' centres lie on the x axis.
fn expected() -> Expected {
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
    Expected {
        pinion: area(&scene.pinion_outline) / (width * height),
        gear: area(&scene.gear_outline) / (width * height),
        aspect: width / height,
    }
}

/// What one screenshot shows.
#[derive(Debug, Clone, PartialEq)]
struct Seen {
    /// Bounding box (x0, y0, x1, y1) of the backdrop's colour [px].
    scene: (usize, usize, usize, usize),
    pinion_share: f64,
    gear_share: f64,
    contact_pixels: [usize; 4],
    /// Mean of R, G, B in the middle of the viewer's top bar.
    ui_luma: u32,
}

impl Seen {
    fn aspect(&self) -> f64 {
        let (x0, y0, x1, y1) = self.scene;
        (x1 - x0) as f64 / (y1 - y0) as f64
    }

    fn markers(&self) -> usize {
        self.contact_pixels.iter().sum()
    }

    /// Something of every kind checked is drawn (both fills, a marker), and the picture of the
    /// scene is the one of `other` (shares within 0.2 % of the view, markers within 10 %): the
    /// viewer has loaded the recording and stands still. (The data arrive in bursts under load:
    /// two pictures 20 s apart once showed the pinion alone.)
    fn settled(&self, other: &Seen) -> bool {
        let (a, b) = (self.markers() as f64, other.markers() as f64);
        let drawn = self.pinion_share > 0.0 && self.gear_share > 0.0 && self.markers() > 0;
        drawn
            && self.scene == other.scene
            && (self.pinion_share - other.pinion_share).abs() < 2e-3
            && (self.gear_share - other.gear_share).abs() < 2e-3
            && (a - b).abs() <= 0.1 * a.max(b)
    }
}

fn inspect(shot: &Shot) -> Option<Seen> {
    let scene = bbox(shot, palette::BACKGROUND, 3, 10_000, 20)?;
    let (x0, y0, x1, y1) = scene;
    let pixels = ((x1 - x0) * (y1 - y0)) as f64;
    let share = |c| count(shot, scene, shaded(c, 8.0)) as f64 / pixels;
    let contact_pixels = [
        palette::INVOLUTE_CONTACT,
        palette::PINION_TIP_CONTACT,
        palette::GEAR_TIP_CONTACT,
        palette::BACK_FLANK_CONTACT,
    ]
    .map(|c| count(shot, scene, shaded(c, 12.0)));
    let [r, g, b] = shot.at(shot.width / 2, 4);
    Some(Seen {
        scene,
        pinion_share: share(palette::PINION_FILL),
        gear_share: share(palette::GEAR_FILL),
        contact_pixels,
        ui_luma: (u32::from(r) + u32::from(g) + u32::from(b)) / 3,
    })
}

/// A settled view: the screenshot, what it shows, and the seconds since its navigation.
type Settled = (PathBuf, Seen, f64);

/// Opens `url` in the driver's headless Chromium, one theme after the other in one browser, and
/// answers its screenshots until two in a row show the same scene; returns, per theme, that
/// screenshot's path, what it shows and when, or a reason.
fn settled_views(
    chromium: &Path,
    url: &str,
    out: &Path,
    themes: &[&str],
    deadline: Instant,
) -> Result<Vec<Settled>, String> {
    let driver = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/viewer_page_driver.py");
    let left = deadline.saturating_duration_since(Instant::now());
    let mut cmd = Command::new("python3");
    cmd.arg(driver)
        .args(["--url", url, "--themes", &themes.join(",")])
        .arg("--out")
        .arg(out)
        .arg("--chromium")
        .arg(chromium)
        .arg("--timeout")
        .arg(left.as_secs().to_string())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped());
    let mut group = Group::spawn(&mut cmd);
    let mut stdin: ChildStdin = group.0.stdin.take().expect("driver stdin");
    let stdout = group.0.stdout.take().expect("driver stdout");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                return;
            }
        }
    });
    let mut settled = Vec::new();
    let mut last: Option<Seen> = None;
    while settled.len() < themes.len() {
        let theme = themes[settled.len()];
        let left = deadline.saturating_duration_since(Instant::now());
        let line = rx.recv_timeout(left).map_err(|e| {
            format!(
                "{theme}: no settled view ({e:?}: the limit, or the driver ended); last: {last:?}"
            )
        })?;
        let words: Vec<&str> = line.split_whitespace().collect();
        let ["shot", shot_theme, path, secs] = words[..] else {
            continue;
        };
        if shot_theme != theme {
            return Err(format!("the driver shows {shot_theme}, expected {theme}"));
        }
        let seen = Shot::read(Path::new(path)).and_then(|s| inspect(&s));
        let done = matches!((&seen, &last), (Some(s), Some(l)) if s.settled(l));
        let _ = writeln!(stdin, "{}", if done { "done" } else { "more" });
        match seen {
            Some(seen) if done => {
                settled.push((PathBuf::from(path), seen, secs.parse().unwrap_or(f64::NAN)));
                last = None;
            }
            seen => last = seen,
        }
    }
    Ok(settled)
}

/// `gearscope record` of one mesh cycle at 2000 rpm (the linear model: no FE tables to build).
fn record(rrd: &Path) {
    let out = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args([
            "record", "--rpm", "2000", "--cycles", "1", "--model", "linear", "--out",
        ])
        .arg(rrd)
        .output()
        .expect("run gearscope record");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The asserted checks (module docs) on what the settled screenshot of `theme` shows.
fn check(theme: &str, seen: &Seen, want: &Expected) {
    if theme == "dark" {
        assert!(seen.ui_luma < 90, "{theme}: UI luma {}", seen.ui_luma);
    } else {
        assert!(seen.ui_luma > 160, "{theme}: UI luma {}", seen.ui_luma);
    }
    assert!(
        (seen.aspect() / want.aspect - 1.0).abs() < 0.03,
        "{theme}: the scene view {:?} has the aspect {:.3}, the backdrop {:.3}: not framed whole",
        seen.scene,
        seen.aspect(),
        want.aspect
    );
    for (what, got, want) in [
        ("pinion", seen.pinion_share, want.pinion),
        ("gear", seen.gear_share, want.gear),
    ] {
        assert!(
            got >= 0.8 * want && got <= 1.05 * want,
            "{theme}: {what} covers {:.1} % of the scene view, the geometry {:.1} %",
            100.0 * got,
            100.0 * want
        );
    }
    assert!(
        seen.markers() >= 60,
        "{theme}: contact marker pixels {:?}",
        seen.contact_pixels
    );
}

#[test]
fn the_viewer_shows_the_gear_bodies_and_the_contact_markers_in_both_themes() {
    let Some((rerun, version)) = tool("GEARSCOPE_RERUN_BIN", "rerun", &["--version"]) else {
        return unavailable(
            "no `rerun` on the PATH: `pip install rerun-sdk==0.36.3`; a `rerun` in a virtual \
             environment that is not on the PATH runs with GEARSCOPE_RERUN_BIN=VENV/bin/rerun",
        );
    };
    if !version.contains(VERSION) {
        return unavailable(&format!(
            "`rerun --version` is not {VERSION}: {}",
            version.trim()
        ));
    }
    let Some((chromium, _)) = tool("GEARSCOPE_CHROMIUM", "chromium", &["--version"]) else {
        return unavailable("no `chromium` (apt-get install chromium; or set GEARSCOPE_CHROMIUM)");
    };
    if tool("PYTHON3", "python3", &["--version"]).is_none() {
        return unavailable("no `python3` (it runs scripts/viewer_page_driver.py)");
    }
    let started = Instant::now();
    let deadline = started + LIMIT;
    let dir = tempfile::tempdir().expect("tempdir");
    let rrd = dir.path().join("mesh.rrd");
    record(&rrd);

    // `--serve-web FILE` loads the file into its gRPC server and hosts the viewer page; the
    // page is pointed at that server with `?url=` (the address the server prints).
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
        wait_for_port(web, Duration::from_secs(30)) && wait_for_port(grpc, Duration::from_secs(30)),
        "rerun --serve-web did not listen on 127.0.0.1:{web} and :{grpc}"
    );
    let url =
        format!("http://127.0.0.1:{web}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{grpc}%2Fproxy");

    let shots = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("viewer_page");
    let _ = std::fs::remove_dir_all(&shots);
    std::fs::create_dir_all(&shots).expect("screenshot dir");
    let want = expected();
    let themes = ["light", "dark"];
    let views = settled_views(&chromium, &url, &shots, &themes, deadline)
        .unwrap_or_else(|why| panic!("{why} (screenshots in {})", shots.display()));
    for (theme, (png, seen, secs)) in themes.into_iter().zip(views) {
        let keep = shots.join(format!("{theme}.png"));
        std::fs::copy(&png, &keep).expect("keep the screenshot");
        note!(
            "viewer test ({theme}): settled after {secs:.0} s; scene view {:?} (aspect {:.3}, \
             backdrop {:.3}), pinion {:.1} % (geometry {:.1} %), gear {:.1} % (geometry {:.1} %), \
             contact marker pixels {:?}, UI luma {}; {}",
            seen.scene,
            seen.aspect(),
            want.aspect,
            100.0 * seen.pinion_share,
            100.0 * want.pinion,
            100.0 * seen.gear_share,
            100.0 * want.gear,
            seen.contact_pixels,
            seen.ui_luma,
            keep.display()
        );
        check(theme, &seen, &want);
    }
    if let Ok(to) = std::env::var("GEARSCOPE_VIEWER_SCREENSHOT") {
        std::fs::copy(shots.join("light.png"), to).expect("copy the screenshot");
    }
    note!(
        "viewer test: {:.0} s in all",
        started.elapsed().as_secs_f64()
    );
}
