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
