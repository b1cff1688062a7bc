//! A run that reaches no steady state writes no result file unless asked to
//! (`--allow-unconverged`), and then every file says so; the exit code is 1 either way — the
//! rule of `run`, held here for `spectrum` and `record`.

use std::path::Path;
use std::process::{Command, Output};

fn gearscope(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .current_dir(dir)
        .env("GEARSCOPE_CACHE_DIR", dir.join("cache"))
        .output()
        .expect("run gearscope")
}

/// Three mesh cycles are fewer than any steady state needs (four windows that agree).
const TOO_FEW: [&str; 7] = [
    "--rpm",
    "2000",
    "--max-cycles",
    "3",
    "--model",
    "linear",
    "--cycles",
];

#[test]
fn an_unconverged_spectrum_writes_nothing_unless_asked_and_then_marks_it() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["spectrum"];
    args.extend(TOO_FEW);
    args.extend(["2", "--csv", "sa.csv", "--plot", "sa.png"]);
    let o = gearscope(&args, dir.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("NOT CONVERGED") && err.contains("no file written"),
        "{err}"
    );
    assert!(!dir.path().join("sa.csv").exists() && !dir.path().join("sa.png").exists());

    args.push("--allow-unconverged");
    let o = gearscope(&args, dir.path());
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let csv = std::fs::read_to_string(dir.path().join("sa.csv")).unwrap();
    assert!(
        csv.starts_with("# NOT CONVERGED after 3 mesh cycles"),
        "{csv:.200}"
    );
    assert!(dir.path().join("sa.png").exists());
}

#[cfg(feature = "rerun")]
#[test]
fn an_unconverged_recording_is_written_only_when_asked_and_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["record"];
    args.extend(TOO_FEW);
    args.extend(["1", "--out", "r.rrd"]);
    let o = gearscope(&args, dir.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("nothing recorded") && err.contains("--allow-unconverged"),
        "{err}"
    );
    assert!(!dir.path().join("r.rrd").exists());

    args.push("--allow-unconverged");
    let o = gearscope(&args, dir.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("transient"), "{err}");
    assert!(dir.path().join("r.rrd").exists());
}
