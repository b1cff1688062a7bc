//! What the command line writes: stdout and the output files.
//!
//! - Printing to a closed pipe (`| head -1`) ends quietly (exit code 0), printing to a full disk
//!   (`> /dev/full`) is an error that names stdout (exit code 1); never a panic. The subcommands
//!   print only through the one writer (no `println!` in `src/cli/`).
//! - Every output path is checked before any work (exit code 2, the flag named): a missing
//!   folder, a folder in the way, a name that does not end as the flag requires.
//! - An output that names the same file as an input or as another output is refused before any
//!   work, naming both flags, however the two paths are spelled (the same text, `./` and `..`,
//!   a symbolic link, a hard link): checked over every pair of such flags of several
//!   subcommands.
//! - The temporaries of an interrupted earlier run are removed at start-up, and an interrupted
//!   report leaves no index of an earlier report beside its new files.
//!
//! Each case runs the real binary with the linear stand-in mesh model, so the few runs that do
//! solve are fast in a debug build.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn gearscope() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gearscope"));
    c.env(
        "GEARSCOPE_CACHE_DIR",
        std::env::temp_dir().join("gearscope-test-cache"),
    );
    c
}

fn run_in(dir: &Path, args: &[String]) -> Output {
    gearscope()
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run gearscope")
}

fn strings(args: &[&str]) -> Vec<String> {
    args.iter().map(|s| s.to_string()).collect()
}

/// Subcommands that print, each with flags that keep it quick (human and JSON output).
const PRINTING: &[&[&str]] = &[
    &["parameters"],
    &["geometry", "--json"],
    &["contact", "--pinion-angle", "0"],
    &["static", "--model", "linear", "--positions", "5"],
    &["static", "--model", "linear", "--positions", "5", "--json"],
    &["modes", "--model", "linear"],
    &["modes", "--model", "linear", "--json"],
    &["friction-estimate", "--model", "linear"],
    &["campbell", "--model", "linear", "--json"],
    &[
        "te-map",
        "--model",
        "linear",
        "--steps",
        "2",
        "--positions",
        "5",
    ],
    &["run", "--model", "linear", "--rpm", "3000"],
    &["run", "--model", "linear", "--rpm", "3000", "--json"],
    &[
        "sweep", "--model", "linear", "--from", "3000", "--to", "3100", "--step", "100",
    ],
    &[
        "sweep", "--model", "linear", "--from", "3000", "--to", "3100", "--step", "100", "--json",
    ],
];

#[test]
fn printing_into_a_closed_pipe_ends_quietly() {
    for args in PRINTING {
        let mut child = gearscope()
            .args(*args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn gearscope");
        // The reader goes before the subcommand has printed anything (as `| head -0` would).
        drop(child.stdout.take());
        let o = child.wait_with_output().expect("wait");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!e.contains("panicked"), "{args:?}: {e}");
        assert_eq!(o.status.code(), Some(0), "{args:?}: {e}");
    }
}

#[test]
fn printing_onto_a_full_disk_is_an_error_naming_stdout() {
    for args in PRINTING {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        let o = gearscope()
            .args(*args)
            .stdout(full)
            .output()
            .expect("run gearscope");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!e.contains("panicked"), "{args:?}: {e}");
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        assert!(e.contains("stdout"), "{args:?}: {e}");
    }
}

#[test]
fn the_subcommands_print_only_through_the_one_writer() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<PathBuf> = std::fs::read_dir(root.join("src/cli"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.push(root.join("src/main.rs"));
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            let prints = ["println!(", "print!("].iter().any(|m| {
                code.match_indices(m)
                    .any(|(at, _)| !code[..at].ends_with('e'))
            });
            assert!(
                !prints,
                "{}:{}: print through cli::emit instead: {line}",
                f.display(),
                i + 1
            );
        }
    }
}

/// What an output flag requires of its file name.
#[derive(Clone, Copy)]
enum Ending {
    Any,
    Is(&'static str),
}

impl Ending {
    /// A file name for this flag (`stem.EXT`, `.csv` where any will do).
    fn name(self, stem: &str) -> String {
        match self {
            Ending::Any => format!("{stem}.csv"),
            Ending::Is(ext) => format!("{stem}.{ext}"),
        }
    }

    /// The ending two flags can share, if any.
    fn shared(self, other: Ending) -> Option<Ending> {
        match (self, other) {
            (Ending::Any, e) | (e, Ending::Any) => Some(e),
            (Ending::Is(a), Ending::Is(b)) => (a == b).then_some(self),
        }
    }
}

/// A subcommand, the flags that keep it quick, its input flags and its output flags.
struct Case {
    args: &'static [&'static str],
    inputs: &'static [(&'static str, Ending)],
    outputs: &'static [(&'static str, Ending)],
}

const FIGURE: Ending = Ending::Is("svg");

const CASES: &[Case] = &[
    Case {
        args: &["static", "--model", "linear", "--positions", "5"],
        inputs: &[("--config", Ending::Is("toml"))],
        outputs: &[("--csv", Ending::Any), ("--plot", FIGURE)],
    },
    Case {
        args: &["run", "--model", "linear", "--rpm", "3000"],
        inputs: &[("--config", Ending::Is("toml"))],
        outputs: &[
            ("--csv", Ending::Any),
            ("--plot", FIGURE),
            ("--events", Ending::Is("json")),
        ],
    },
    Case {
        args: &[
            "sweep", "--model", "linear", "--from", "3000", "--to", "3100", "--step", "100",
        ],
        inputs: &[("--config", Ending::Is("toml"))],
        outputs: &[
            ("--csv", Ending::Any),
            ("--spectra", Ending::Any),
            ("--plot", FIGURE),
            ("--spectra-plot", FIGURE),
            ("--out", Ending::Is("rrd")),
        ],
    },
    Case {
        args: &["spectrum", "--model", "linear", "--rpm", "3000"],
        inputs: &[("--config", Ending::Is("toml"))],
        outputs: &[("--csv", Ending::Any), ("--plot", FIGURE)],
    },
    Case {
        args: &["campbell", "--model", "linear"],
        inputs: &[("--sweep", Ending::Is("csv"))],
        outputs: &[("--csv", Ending::Any), ("--plot", FIGURE)],
    },
    Case {
        args: &["friction-estimate", "--model", "linear"],
        inputs: &[("--sweep-csv", Ending::Is("csv"))],
        outputs: &[("--plot", FIGURE)],
    },
    Case {
        args: &[
            "dynamic-factor",
            "--model",
            "linear",
            "--from",
            "3000",
            "--to",
            "3100",
            "--step",
            "100",
        ],
        inputs: &[("--config", Ending::Is("toml"))],
        outputs: &[("--csv", Ending::Any), ("--plot", FIGURE)],
    },
    Case {
        args: &[
            "te-map",
            "--model",
            "linear",
            "--steps",
            "2",
            "--positions",
            "5",
        ],
        inputs: &[("--config", Ending::Is("toml"))],
        outputs: &[("--csv", Ending::Any), ("--plot", FIGURE)],
    },
    Case {
        args: &["stiffness"],
        inputs: &[("--config", Ending::Is("toml"))],
        outputs: &[("--plot", FIGURE)],
    },
];

/// A file that must survive: a valid configuration (so that only the refusal stops the run).
fn precious(path: &Path) {
    let preset =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/presets/vedmar_andersson_2003.toml");
    std::fs::copy(preset, path).unwrap();
}

/// The ways a second path can name the file at `first` (inside `dir`, named `first_name`),
/// with a name of `ending`: the same text, another spelling through `sub/..`, a symbolic link,
/// a hard link. The links are made now (`first` then exists).
fn aliases(dir: &Path, first_name: &str, ending: Ending, same_text: bool) -> Vec<String> {
    let mut out = Vec::new();
    if same_text {
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        out.push(first_name.to_string());
        out.push(format!("./sub/../{first_name}"));
        out.push(dir.join(first_name).display().to_string());
    }
    if !dir.join(first_name).exists() {
        precious(&dir.join(first_name));
    }
    let sym = ending.name("symlink");
    std::os::unix::fs::symlink(first_name, dir.join(&sym)).unwrap();
    out.push(sym);
    let hard = ending.name("hardlink");
    std::fs::hard_link(dir.join(first_name), dir.join(&hard)).unwrap();
    out.push(hard);
    out
}

/// Runs `args` (in `dir`) and asserts a refusal before any work that names both flags, with
/// the file at `kept` unchanged and nothing new in `dir`.
fn assert_refused(dir: &Path, args: &[String], flags: [&str; 2], kept: &Path) {
    let before = std::fs::read(kept).unwrap();
    let listing = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let files = listing(dir);
    let o = run_in(dir, args);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    for f in flags {
        assert!(e.contains(f), "{args:?}: {f} not named in: {e}");
    }
    assert_eq!(std::fs::read(kept).unwrap(), before, "{args:?} changed it");
    assert_eq!(listing(dir), files, "{args:?} wrote a file");
}

#[test]
fn an_output_that_names_an_input_is_refused_naming_both_flags() {
    let mut checked = 0;
    for case in CASES {
        for &(input, in_ending) in case.inputs {
            for &(output, out_ending) in case.outputs {
                let same_text = in_ending.shared(out_ending).is_some();
                let scratch = tempfile::tempdir().unwrap();
                let dir = scratch.path();
                let input_name = in_ending.name("input");
                precious(&dir.join(&input_name));
                for alias in aliases(dir, &input_name, out_ending, same_text) {
                    let mut args = strings(case.args);
                    args.extend([input.to_string(), input_name.clone()]);
                    args.extend([output.to_string(), alias]);
                    assert_refused(dir, &args, [input, output], &dir.join(&input_name));
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 50, "{checked} cases");
}

#[test]
fn two_outputs_that_name_one_file_are_refused_naming_both_flags() {
    let mut checked = 0;
    for case in CASES {
        for (i, &(first, first_ending)) in case.outputs.iter().enumerate() {
            for &(second, second_ending) in &case.outputs[i + 1..] {
                let scratch = tempfile::tempdir().unwrap();
                let dir = scratch.path();
                let shared = first_ending.shared(second_ending);
                let first_name = shared.unwrap_or(first_ending).name("first");
                for alias in aliases(dir, &first_name, second_ending, shared.is_some()) {
                    let mut args = strings(case.args);
                    args.extend([first.to_string(), first_name.clone()]);
                    args.extend([second.to_string(), alias]);
                    assert_refused(dir, &args, [first, second], &dir.join(&first_name));
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 50, "{checked} cases");
}

#[test]
fn compare_refuses_an_out_that_names_either_input() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path();
    for (name, positional) in [("a.rrd", "<BASELINE>"), ("b.rrd", "<CURRENT>")] {
        precious(&dir.join(name));
        for alias in aliases(dir, name, Ending::Is("rrd"), true) {
            let args = strings(&["compare", "a.rrd", "b.rrd", "--out", &alias]);
            assert_refused(dir, &args, [positional, "--out"], &dir.join(name));
        }
        for link in ["symlink.rrd", "hardlink.rrd"] {
            std::fs::remove_file(dir.join(link)).unwrap();
        }
    }
}

#[test]
fn report_refuses_a_folder_whose_files_would_overwrite_the_config() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path();
    std::fs::create_dir(dir.join("rep")).unwrap();
    precious(&dir.join("rep/run.csv"));
    let args = strings(&[
        "report",
        "--out",
        "rep",
        "--model",
        "linear",
        "--config",
        "rep/run.csv",
    ]);
    assert_refused(dir, &args, ["--out", "--config"], &dir.join("rep/run.csv"));
}

/// Every output flag of the [`CASES`], of compare's `--out`, and report's folder.
fn every_output() -> Vec<(Vec<String>, &'static str, Ending)> {
    let mut all: Vec<(Vec<String>, &'static str, Ending)> = CASES
        .iter()
        .flat_map(|c| c.outputs.iter().map(|&(f, e)| (strings(c.args), f, e)))
        .collect();
    all.push((
        strings(&["compare", "a.csv", "b.csv"]),
        "--out",
        Ending::Is("rrd"),
    ));
    all
}

#[test]
fn an_output_in_a_missing_folder_or_onto_a_folder_is_refused_before_any_work() {
    for (args, flag, ending) in every_output() {
        let scratch = tempfile::tempdir().unwrap();
        let dir = scratch.path();
        let name = ending.name("x");
        let missing = format!("/nonexistent-gearscope/{name}");
        std::fs::create_dir(dir.join(&name)).unwrap();
        for (path, why) in [(missing.as_str(), "does not exist"), (&name, "is a folder")] {
            let mut a = args.clone();
            a.extend([flag.to_string(), path.to_string()]);
            let started = Instant::now();
            let o = run_in(dir, &a);
            let e = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{a:?}: {e}");
            assert!(e.contains(flag) && e.contains(why), "{a:?}: {e}");
            assert!(started.elapsed() < Duration::from_secs(20), "{a:?}");
        }
    }
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path();
    std::fs::create_dir_all(dir.join("rep3/run.svg")).unwrap();
    let o = run_in(
        dir,
        &strings(&["report", "--out", "rep3", "--model", "linear"]),
    );
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("--out") && e.contains("run.svg"), "{e}");
    let left: Vec<_> = std::fs::read_dir(dir.join("rep3")).unwrap().collect();
    assert_eq!(left.len(), 1, "the report wrote files: {left:?}");
}

#[test]
fn a_recording_name_must_end_in_rrd() {
    let o = run_in(
        &std::env::temp_dir(),
        &strings(&["compare", "a.csv", "b.csv", "--out", "s.txt"]),
    );
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("--out") && e.contains("ending in .rrd"), "{e}");
}

#[test]
fn a_temporary_left_by_a_killed_run_is_removed_at_start_up() {
    // PID 4194304 is above Linux's pid_max limit (2^22): no process has it.
    for args in [
        &["spectrum", "--model", "linear", "--rpm", "3000"][..],
        &["campbell", "--model", "linear"][..],
        &[
            "dynamic-factor",
            "--model",
            "linear",
            "--from",
            "3000",
            "--to",
            "3100",
            "--step",
            "100",
        ][..],
    ] {
        let scratch = tempfile::tempdir().unwrap();
        let dir = scratch.path();
        let stale = dir.join(".x.csv.partial-4194304");
        std::fs::write(&stale, "half").unwrap();
        let mut a = strings(args);
        a.extend(["--csv".to_string(), "x.csv".to_string()]);
        let o = run_in(dir, &a);
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{a:?}: {e}");
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["x.csv"], "{a:?}: only the result is left");
    }
}

#[test]
fn an_interrupted_report_leaves_no_index_of_an_earlier_report() {
    let scratch = tempfile::tempdir().unwrap();
    let rep = scratch.path().join("rep");
    std::fs::create_dir(&rep).unwrap();
    std::fs::write(rep.join("index.html"), "<p>an earlier report</p>").unwrap();
    // Sweeps of 641 speeds: minutes of work after the first files.
    let mut child = gearscope()
        .args([
            "report",
            "--model",
            "linear",
            "--step",
            "10",
            "--threads",
            "1",
        ])
        .arg("--out")
        .arg(&rep)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn report");
    let started = Instant::now();
    while !rep.join("static.csv").exists() {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no static.csv"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(killed.success());
    let status = child.wait().expect("wait");
    assert_ne!(status.code(), Some(0), "the report was interrupted");
    assert!(
        !rep.join("index.html").exists(),
        "the earlier index is still beside the new files"
    );
}
