//! `gearscope report` through the real binary (feature `plot`): every file its index.html names
//! is written, and nothing else; every PNG has the asked size and is not blank; every SVG has
//! the asked size and keeps its axis titles as text; a folder that cannot be written is refused
//! before any work, naming `--out`.
#![cfg(feature = "plot")]

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

fn gearscope(args: &[&str]) -> std::process::Output {
    let bin =
        std::env::var_os("GEARSCOPE_BIN").unwrap_or_else(|| env!("CARGO_BIN_EXE_gearscope").into());
    Command::new(bin)
        .args(args)
        .output()
        .expect("run gearscope")
}

/// The values of every `src="…"` and `href="…"` attribute of an HTML text.
fn linked_files(html: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for attr in ["src=\"", "href=\""] {
        for (i, _) in html.match_indices(attr) {
            let rest = &html[i + attr.len()..];
            let end = rest.find('"').expect("a closed attribute");
            out.insert(rest[..end].to_string());
        }
    }
    out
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

/// The axis titles each figure must carry (its x axis; the y axis where it is fixed).
fn titles(stem: &str) -> &'static [&'static str] {
    match stem {
        "static" => &["pinion angle Γp [deg]", "force [N]"],
        "run" => &[
            "time t [ms] from the start of the steady-state window",
            "force [N]",
        ],
        "spectrum" => &["order of the pinion rotation [-]", "amplitude [N]"],
        "waterfall" => &[
            "pinion speed n [rpm]",
            "order of the pinion rotation [-]",
            "amplitude [dB re 1 N]",
        ],
        "waterfall_hz" => &[
            "pinion speed n [rpm]",
            "frequency f [Hz]",
            "amplitude [dB re 1 N]",
        ],
        "campbell" => &[
            "pinion speed n [rpm]",
            "frequency [Hz]",
            "sweep response, peak-to-peak [N]",
        ],
        "dynamic_factor" => &["pinion speed n [rpm]", "dynamic factor K_v [-]"],
        "friction_estimate" => &[
            "pinion speed n [rpm]",
            "bearing force, frictional, peak-to-peak [N]",
        ],
        s if s.starts_with("sweep_") => &[
            "pinion speed n [rpm]",
            "bearing force, peak-to-peak [N]",
            "largest tooth force [N]",
        ],
        other => panic!("a figure the test does not know: {other}"),
    }
}

#[test]
fn report_writes_every_file_its_index_names_and_each_figure_is_a_real_figure() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    // The linear stand-in and two speeds per sweep: the report's paths, fast in a debug build.
    let o = gearscope(&[
        "report",
        "--out",
        out.to_str().unwrap(),
        "--model",
        "linear",
        "--from",
        "1000",
        "--to",
        "4000",
        "--step",
        "3000",
        "--size",
        "800x600",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(!html.contains("<script"), "a static page");
    let named = linked_files(&html);
    let written: BTreeSet<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "index.html")
        .collect();
    // Every named file exists, and every file written is named (no temporaries left).
    assert_eq!(named, written);
    let stems: BTreeSet<&str> = named
        .iter()
        .filter_map(|n| n.strip_suffix(".png"))
        .collect();
    // Figs 6, 7, 8–15 (three sweeps), spectra, the waterfall over order and over frequency,
    // friction estimate, Campbell, K_v.
    assert_eq!(stems.len(), 11, "{stems:?}");
    for stem in stems {
        let (w, h, var) = png_stats(&out.join(format!("{stem}.png")));
        assert_eq!((w, h), (800, 600), "{stem}.png");
        // A blank figure has variance 0; axes, text and curves on white give hundreds.
        assert!(var > 50.0, "{stem}.png: grey variance {var}");
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg")))
            .unwrap_or_else(|e| panic!("{stem}.svg: {e}"));
        assert!(
            svg.contains("width=\"800\"") && svg.contains("height=\"600\""),
            "{stem}.svg"
        );
        for t in titles(stem) {
            assert!(svg.contains(t), "{stem}.svg: axis title {t:?} missing");
        }
        // Each figure has a line in the index saying which paper figure it is.
        assert!(html.contains(&format!("src=\"{stem}.png\"")));
    }
    for csv in named.iter().filter(|n| n.ends_with(".csv")) {
        let text = std::fs::read_to_string(out.join(csv)).unwrap();
        assert!(text.lines().count() >= 2, "{csv}: a header and rows");
        // Every row has the header's number of fields (commas inside quotes do not count:
        // mode names such as "ω_n,1" are quoted).
        let fields = |l: &str| {
            let mut quoted = false;
            1 + l
                .chars()
                .filter(|&ch| {
                    if ch == '"' {
                        quoted = !quoted;
                    }
                    ch == ',' && !quoted
                })
                .count()
        };
        let mut lines = text.lines().filter(|l| !l.starts_with('#'));
        let width = fields(lines.next().unwrap());
        for l in lines {
            assert_eq!(fields(l), width, "{csv}: {l}");
        }
    }
    assert!(html.matches("Paper: ").count() >= 10);
    let text = visible_text(&html);
    assert_eq!(
        doubled_words(&text),
        Vec::<String>::new(),
        "doubled words in the index"
    );
    assert_eq!(
        ticket_references(&text),
        Vec::<String>::new(),
        "in the index"
    );
}

/// Each `issue N`, `issue #N` or `#N` of `text` (a ticket number a user cannot follow).
fn ticket_references(text: &str) -> Vec<String> {
    let lower = text.to_lowercase();
    let digit_at = |i: usize| lower[i..].starts_with(|c: char| c.is_ascii_digit());
    let mut found = Vec::new();
    for (i, _) in lower.match_indices("issue") {
        let rest = lower[i + 5..].trim_start_matches([' ', '#']);
        if rest.starts_with(|c: char| c.is_ascii_digit()) {
            found.push(lower[i..].chars().take(12).collect());
        }
    }
    for (i, _) in lower.match_indices('#') {
        if digit_at(i + 1) {
            found.push(lower[i..].chars().take(6).collect());
        }
    }
    found
}

/// The page's text a reader sees: without its tags and its style sheet.
fn visible_text(html: &str) -> String {
    let html = match (html.find("<style>"), html.find("</style>")) {
        (Some(a), Some(b)) if a < b => format!("{}{}", &html[..a], &html[b..]),
        _ => html.to_string(),
    };
    let mut out = String::new();
    let mut in_tag = false;
    for ch in html.chars() {
        match ch {
            '<' => in_tag = true,
            '>' => {
                in_tag = false;
                out.push(' ');
            }
            c if !in_tag => out.push(c),
            _ => {}
        }
    }
    out
}

/// Each word written twice in a row ("mesh mesh"), ignoring case and punctuation.
fn doubled_words(text: &str) -> Vec<String> {
    let word = |w: &String| w.chars().count() > 1 && w.chars().all(char::is_alphabetic);
    let words: Vec<String> = text
        .split_whitespace()
        .map(|w| {
            w.trim_matches(|c: char| !c.is_alphanumeric())
                .to_lowercase()
        })
        .collect();
    words
        .windows(2)
        .filter(|p| word(&p[0]) && p[0] == p[1])
        .map(|p| format!("{} {}", p[0], p[1]))
        .collect()
}

#[test]
fn the_doubled_word_check_finds_the_words_a_reader_would() {
    assert_eq!(
        doubled_words("the finite-element mesh Mesh model, (a) a b, 700 rpm 900 rpm"),
        ["mesh mesh"]
    );
    assert_eq!(
        visible_text("<p>mesh</p><p>mesh</p>")
            .split_whitespace()
            .count(),
        2
    );
    assert_eq!(
        ticket_references("(issue 14; see #3) an issue, colour #ccc"),
        ["issue 14; se", "#3) an"]
    );
    let page = "<style>a{color:#555}</style><p>ok</p>";
    assert_eq!(ticket_references(&visible_text(page)), Vec::<String>::new());
}

#[test]
fn an_output_folder_that_is_a_file_is_refused_naming_out_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("taken");
    std::fs::write(&file, "x").unwrap();
    let o = gearscope(&[
        "report",
        "--out",
        file.to_str().unwrap(),
        "--model",
        "linear",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--out"), "{e}");
    let o = gearscope(&[
        "report",
        "--out",
        "/proc/gearscope-report",
        "--model",
        "linear",
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = gearscope(&["report", "--out", "x", "--size", "10x10"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--size"));
}
