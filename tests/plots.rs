//! Figures as files (`--plot FILE.{png,svg}`, feature `plot`), through the real binary: each
//! file exists, has the asked size (1200 × 800), is not blank (the pixel values vary), and an
//! SVG keeps its axis titles as text. A bad `--plot` name exits with code 2 before any work.
#![cfg(feature = "plot")]

use std::path::Path;
use std::process::Command;

/// The binary under test; `GEARSCOPE_BIN` overrides it (a copy, where a shared target directory
/// may be rebuilt by others while the tests run).
fn gearscope(args: &[&str]) -> std::process::Output {
    let bin =
        std::env::var_os("GEARSCOPE_BIN").unwrap_or_else(|| env!("CARGO_BIN_EXE_gearscope").into());
    Command::new(bin)
        .args(args)
        .output()
        .expect("run gearscope")
}

fn ok(args: &[&str]) {
    let out = gearscope(args);
    assert!(
        out.status.success(),
        "gearscope {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Width, height and the variance of the grey level of a PNG.
fn png_stats(path: &Path) -> (u32, u32, f64) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let px: Vec<f64> = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|c| c.iter().take(3).map(|&v| f64::from(v)).sum::<f64>() / 3.0)
        .collect();
    let mean = px.iter().sum::<f64>() / px.len() as f64;
    let var = px.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / px.len() as f64;
    (info.width, info.height, var)
}

fn check_png(path: &Path) {
    let (w, h, var) = png_stats(path);
    assert_eq!((w, h), (1200, 800), "{}", path.display());
    // A blank white figure has variance 0; axes, text and curves on white give hundreds.
    assert!(var > 50.0, "{}: grey variance {var}", path.display());
}

fn check_svg(path: &Path, titles: &[&str]) {
    let svg = std::fs::read_to_string(path).unwrap();
    assert!(svg.contains("width=\"1200\"") && svg.contains("height=\"800\""));
    for t in titles {
        assert!(
            svg.contains(&format!(">{t}<")) || svg.contains(t),
            "{}: axis title {t:?} missing",
            path.display()
        );
    }
    assert!(svg.matches("<text").count() > 10);
}

#[test]
fn campbell_writes_a_png_and_an_svg_with_its_axis_titles() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("campbell.png");
    let svg = dir.path().join("campbell.svg");
    for p in [&png, &svg] {
        ok(&[
            "campbell",
            "--mesh-stiffness",
            "3.3e8",
            "--to",
            "8000",
            "--plot",
            p.to_str().unwrap(),
        ]);
    }
    check_png(&png);
    check_svg(&svg, &["pinion speed n [rpm]", "frequency [Hz]"]);
    // Nothing but the two figures (no temporary files left behind).
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn spectrum_and_dynamic_factor_write_their_figures() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("te.png");
    ok(&[
        "spectrum",
        "--model",
        "linear",
        "--rpm",
        "300",
        "--signal",
        "te",
        "--plot",
        png.to_str().unwrap(),
    ]);
    check_png(&png);
    let svg = dir.path().join("kv.svg");
    let csv = dir.path().join("kv.csv");
    ok(&[
        "dynamic-factor",
        "--model",
        "linear",
        "--from",
        "1000",
        "--to",
        "3000",
        "--step",
        "1000",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    check_svg(&svg, &["pinion speed n [rpm]", "dynamic factor K_v [-]"]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "rpm,kv_sim,kv_iso,n_over_n_e1,regime,converged"
    );
    assert_eq!(lines.count(), 3);
}

#[test]
fn a_plot_name_without_png_or_svg_exits_2_naming_the_flag() {
    let out = gearscope(&["campbell", "--mesh-stiffness", "3e8", "--plot", "x.jpg"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--plot"));
    let out = gearscope(&["spectrum", "--rpm=0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--rpm"));
}

/// `sweep` on the linear stand-in over three speeds with every figure and the spectra CSV; the
/// sweep CSV then feeds `campbell --sweep`.
#[test]
fn sweep_writes_its_figure_waterfall_and_spectra_and_campbell_draws_the_sweep_on_top() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let (csv, spectra, plot, water) = (
        p("sweep.csv"),
        p("spectra.csv"),
        p("sweep.png"),
        p("waterfall.svg"),
    );
    ok(&[
        "sweep",
        "--model",
        "linear",
        "--from",
        "1000",
        "--to",
        "3000",
        "--step",
        "1000",
        "--threads",
        "2",
        "--csv",
        &csv,
        "--spectra",
        &spectra,
        "--plot",
        &plot,
        "--spectra-plot",
        &water,
    ]);
    check_png(Path::new(&plot));
    check_svg(
        Path::new(&water),
        &[
            "pinion speed n [rpm]",
            "order of the pinion rotation [-]",
            "amplitude [dB re 1 N]",
        ],
    );
    // The same waterfall over frequency.
    let water_hz = p("waterfall_hz.svg");
    ok(&[
        "sweep",
        "--model",
        "linear",
        "--from",
        "1000",
        "--to",
        "3000",
        "--step",
        "1000",
        "--spectra-plot",
        &water_hz,
        "--spectra-axis",
        "hz",
    ]);
    check_svg(
        Path::new(&water_hz),
        &[
            "pinion speed n [rpm]",
            "frequency f [Hz]",
            "amplitude [dB re 1 N]",
        ],
    );
    // The long format: a header, then one row per speed × signal × line up to 5 z_p = 100.
    let text = std::fs::read_to_string(&spectra).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "rpm,signal,order,frequency_hz,amplitude"
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert!(rows.iter().all(|r| r.len() == 5));
    let speeds: std::collections::BTreeSet<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(
        speeds.into_iter().collect::<Vec<_>>(),
        ["1000", "2000", "3000"]
    );
    for r in &rows {
        let (rpm, order, hz): (f64, f64, f64) = (
            r[0].parse().unwrap(),
            r[2].parse().unwrap(),
            r[3].parse().unwrap(),
        );
        // f = order · n/60: the two frequency columns agree (to the rounding of the order).
        assert!(
            (hz - order * rpm / 60.0).abs() <= 1e-9 * hz.max(1.0),
            "{r:?}"
        );
        assert!(order <= 100.0 + 1e-9);
        assert!(r[4].parse::<f64>().unwrap().is_finite());
    }
    // Every signal of the spectrum command at every speed.
    assert!(rows.iter().any(|r| r[1] == "transmission_error"));
    assert!(rows.iter().any(|r| r[1] == "output_shaft_torque"));
    // The Campbell diagram with the sweep's response on the right axis.
    let campbell = p("campbell.svg");
    ok(&[
        "campbell",
        "--mesh-stiffness",
        "3.3e8",
        "--to",
        "8000",
        "--sweep",
        &csv,
        "--plot",
        &campbell,
    ]);
    check_svg(
        Path::new(&campbell),
        &[
            "pinion speed n [rpm]",
            "frequency [Hz]",
            "sweep response, peak-to-peak [N]",
        ],
    );
    // Nothing but the asked files.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 6);
}

#[test]
fn static_and_run_write_the_fig_6_and_fig_7_style_figures() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("static.png");
    let svg = dir.path().join("static.svg");
    for p in [&png, &svg] {
        ok(&[
            "static",
            "--model",
            "linear",
            "--positions",
            "31",
            "--plot",
            p.to_str().unwrap(),
        ]);
    }
    check_png(&png);
    check_svg(&svg, &["pinion angle Γp [deg]", "force [N]"]);
    let run = dir.path().join("run.svg");
    ok(&[
        "run",
        "--model",
        "linear",
        "--rpm",
        "2000",
        "--plot",
        run.to_str().unwrap(),
    ]);
    check_svg(
        &run,
        &[
            "time t [ms] from the start of the steady-state window",
            "force [N]",
        ],
    );
}

#[test]
fn campbell_refuses_a_sweep_file_that_is_not_a_sweep_csv_naming_the_flag_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "rpm,pinion_normal_pp_n\n1000,12\n2000,abc\n").unwrap();
    let svg = dir.path().join("c.svg");
    let out = gearscope(&[
        "campbell",
        "--mesh-stiffness",
        "3e8",
        "--sweep",
        bad.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("--sweep line 3") && e.contains("abc"), "{e}");
    assert!(!svg.exists());
}

#[test]
fn an_interrupted_sweep_marks_its_spectra_and_figure_partial() {
    use std::process::Stdio;
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let spectra = dir.path().join("spectra.csv");
    let plot = dir.path().join("sweep.svg");
    let bin =
        std::env::var_os("GEARSCOPE_BIN").unwrap_or_else(|| env!("CARGO_BIN_EXE_gearscope").into());
    let mut child = Command::new(bin)
        .args([
            "sweep",
            "--model",
            "linear",
            "--from",
            "600",
            "--to",
            "7000",
            "--step",
            "10",
            "--threads",
            "1",
        ])
        .args(["--spectra", spectra.to_str().unwrap()])
        .args(["--plot", plot.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn sweep");
    // A few speeds finish in this time; 641 take far longer in any build.
    std::thread::sleep(Duration::from_secs(4));
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(start.elapsed() < Duration::from_secs(120), "no stop");
        std::thread::sleep(Duration::from_millis(50));
    };
    assert_eq!(status.code(), Some(1));
    assert!(!spectra.exists() && !plot.exists());
    let text = std::fs::read_to_string(dir.path().join("spectra.partial.csv")).unwrap();
    let mark = text.lines().next().unwrap();
    assert!(
        mark.starts_with("# interrupted:") && mark.contains("of 641 speeds"),
        "{mark}"
    );
    assert_eq!(
        text.lines().nth(1).unwrap(),
        "rpm,signal,order,frequency_hz,amplitude"
    );
    let svg = std::fs::read_to_string(dir.path().join("sweep.partial.svg")).unwrap();
    assert!(svg.contains("INTERRUPTED"), "the figure says it is partial");
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["spectra.partial.csv", "sweep.partial.svg"]);
}

/// `stiffness --plot` (FE model, 6 positions) and `friction-estimate --plot` (linear stand-in)
/// write their figures: the asked size, not blank, the axis titles in the SVG.
#[test]
fn stiffness_and_friction_estimate_write_their_figures() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let (stiff_png, stiff_svg, fric) = (p("stiffness.png"), p("stiffness.svg"), p("friction.svg"));
    for path in [&stiff_png, &stiff_svg] {
        ok(&["stiffness", "--steps", "6", "--plot", path]);
    }
    check_png(Path::new(&stiff_png));
    check_svg(
        Path::new(&stiff_svg),
        &[
            "pinion angle Γp [°]",
            "mesh stiffness ΣF/δ [1e8 N/m]",
            "ISO 6336-1: c_γα b",
        ],
    );
    ok(&["friction-estimate", "--model", "linear", "--plot", &fric]);
    check_svg(
        Path::new(&fric),
        &[
            "pinion speed n [rpm]",
            "bearing force, frictional, peak-to-peak [N]",
            "pinion, estimate at ω_p,f / i (eq 47)",
        ],
    );
}
