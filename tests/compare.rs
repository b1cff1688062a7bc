//! `gearscope compare`, the regression gate (issue 16), run as a user runs it: results are made
//! by the binary itself (`run`, `sweep`, `static`, `record`, on the cheap linear mesh model and
//! short windows so that the tests stay fast in debug builds), then compared.
//!
//! What must hold:
//! * a result compared with itself: exit 0 and every difference exactly 0;
//! * μ changed from 0.05 to 0.06 (`--mu`): exit 1, the frictional bearing forces named first.
//!   Coulomb friction on the teeth is μ·N, so the frictional-direction bearing forces scale with
//!   μ and move by about 0.06/0.05 − 1 = 20 % of their magnitude; the normal-direction forces
//!   change only through the friction moments' small effect on the tooth loads (measured below
//!   the bound stated in the test);
//! * two sweeps where one speed's row was perturbed: exactly that speed is reported;
//! * unusable input — a CSV of another kind, two different kinds, a non-overlapping time range,
//!   a truncated recording — exits 2 with a message that says what is wrong.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The linear stand-in model and a short window: fast in debug, same outputs as the FE model.
const MODEL: [&str; 2] = ["--model", "linear"];
/// Run speed [rpm] of the tests: well below the first critical speed, so the run settles fast.
const RPM: &str = "1500";

fn gearscope(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .output()
        .expect("run gearscope")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Runs a producing subcommand and insists that it succeeded.
fn produce(args: &[&str]) {
    let o = gearscope(args);
    assert!(
        o.status.success(),
        "gearscope {args:?} failed: {}",
        stderr(&o)
    );
}

/// The inputs, made once per test binary.
struct Fixtures {
    _dir: tempfile::TempDir,
    run_a: PathBuf,
    run_a_json: PathBuf,
    run_mu: PathBuf,
    run_mu_json: PathBuf,
    sweep: PathBuf,
    static_csv: PathBuf,
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

fn fixtures() -> &'static Fixtures {
    static F: OnceLock<Fixtures> = OnceLock::new();
    F.get_or_init(|| {
        let dir = tempfile::tempdir().expect("tempdir");
        let p = |n: &str| dir.path().join(n);
        let (run_a, run_mu, sweep, static_csv) = (
            p("run_a.csv"),
            p("run_mu.csv"),
            p("sweep.csv"),
            p("static.csv"),
        );
        let (run_a_json, run_mu_json) = (p("run_a.json"), p("run_mu.json"));
        for (mu, csv, json) in [
            ("0.05", &run_a, &run_a_json),
            ("0.06", &run_mu, &run_mu_json),
        ] {
            let o = gearscope(&[
                "run",
                "--rpm",
                RPM,
                "--mu",
                mu,
                "--cycles",
                "1",
                "--json",
                "--csv",
                path_str(csv),
                MODEL[0],
                MODEL[1],
            ]);
            assert!(o.status.success(), "run μ = {mu}: {}", stderr(&o));
            std::fs::write(json, &o.stdout).expect("write run JSON");
        }
        produce(&[
            "sweep",
            "--from",
            "1000",
            "--to",
            "1400",
            "--step",
            "100",
            "--csv",
            path_str(&sweep),
            MODEL[0],
            MODEL[1],
        ]);
        produce(&[
            "static",
            "--positions",
            "21",
            "--csv",
            path_str(&static_csv),
            MODEL[0],
            MODEL[1],
        ]);
        Fixtures {
            _dir: dir,
            run_a,
            run_a_json,
            run_mu,
            run_mu_json,
            sweep,
            static_csv,
        }
    })
}

/// `gearscope compare … --json`: the exit code and the parsed report (Null when none printed).
fn compare(baseline: &Path, current: &Path, extra: &[&str]) -> (i32, Value, String) {
    let mut args = vec!["compare", path_str(baseline), path_str(current), "--json"];
    args.extend_from_slice(extra);
    let o = gearscope(&args);
    let report = serde_json::from_slice(&o.stdout).unwrap_or(Value::Null);
    (o.status.code().expect("exit code"), report, stderr(&o))
}

fn signals(report: &Value) -> &Vec<Value> {
    report["signals"].as_array().expect("signals list")
}

fn named<'a>(report: &'a Value, name: &str) -> &'a Value {
    signals(report)
        .iter()
        .find(|s| s["name"] == name)
        .unwrap_or_else(|| panic!("signal {name} in the report"))
}

/// max|Δ| / max|baseline| of one signal: its relative change.
fn relative_change(report: &Value, name: &str) -> f64 {
    let s = named(report, name);
    s["max_difference"].as_f64().expect("number") / s["scale"].as_f64().expect("number")
}

fn assert_identical(path: &Path) {
    let (code, report, err) = compare(path, path, &[]);
    assert_eq!(code, 0, "{}: {err}", path.display());
    assert!(!signals(&report).is_empty());
    for s in signals(&report) {
        assert_eq!(s["max_difference"].as_f64(), Some(0.0), "{s}");
    }
}

#[test]
fn a_csv_or_json_result_compared_with_itself_has_no_difference() {
    let f = fixtures();
    for path in [&f.run_a, &f.run_a_json, &f.sweep, &f.static_csv] {
        assert_identical(path);
    }
    let (_, report, _) = compare(&f.run_a, &f.run_a, &[]);
    // Bearing forces, TE and at least two tooth pairs of a contact ratio above 1.
    let names: Vec<&str> = signals(&report)
        .iter()
        .filter_map(|s| s["name"].as_str())
        .collect();
    for n in [
        "bearing_force/pinion/frictional",
        "transmission_error",
        "tooth_force/1",
    ] {
        assert!(names.contains(&n), "{n} in {names:?}");
    }
}

#[test]
fn a_change_of_friction_moves_the_frictional_bearing_forces_first() {
    let f = fixtures();
    let (code, report, err) = compare(&f.run_a, &f.run_mu, &["--tolerance", "0.01"]);
    assert_eq!(code, 1, "{err}");
    let order: Vec<&str> = signals(&report)
        .iter()
        .take(2)
        .filter_map(|s| s["name"].as_str())
        .collect();
    let mut first_two = order.clone();
    first_two.sort();
    assert_eq!(
        first_two,
        [
            "bearing_force/gear/frictional",
            "bearing_force/pinion/frictional"
        ],
        "largest first: {order:?}"
    );
    for side in ["pinion", "gear"] {
        let fr = relative_change(&report, &format!("bearing_force/{side}/frictional"));
        let n = relative_change(&report, &format!("bearing_force/{side}/normal"));
        eprintln!(
            "{side}: frictional moved {:.2} %, normal {:.3} %",
            100.0 * fr,
            100.0 * n
        );
        // Frictional forces ∝ μ: 20 %, less what the normal loads and the phase of the friction
        // reversal at the pitch point take off; the 10 % floor is half of it (measured 21.3 %
        // pinion, 20.4 % gear at 1500 rpm on the linear model).
        assert!(fr > 0.10, "{side} frictional moved only {fr}");
        // Normal forces in the dynamic run: measured 2.5 % (pinion) and 1.9 % (gear) of their
        // magnitude, through the changed dynamic response (their peak-to-peak rises 10 %);
        // the stated bound is 4 %, and at least 5 times less than the frictional change.
        assert!(n < 0.04, "{side} normal moved {n}");
        assert!(fr > 5.0 * n, "{side}: frictional {fr} vs normal {n}");
    }
    // Statically (no dynamic response) the normal bearing force moves by only the friction
    // moments' share: measured 0.41 %; bound 1 %. The frictional one moves ≈ 20 %.
    let dir = tempfile::tempdir().expect("tempdir");
    let static_mu = dir.path().join("static_mu.csv");
    produce(&[
        "static",
        "--positions",
        "21",
        "--mu",
        "0.06",
        "--csv",
        path_str(&static_mu),
        MODEL[0],
        MODEL[1],
    ]);
    let (code, report, err) = compare(&f.static_csv, &static_mu, &["--tolerance", "0.01"]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(
        signals(&report)[0]["name"],
        "bearing_force/pinion/frictional"
    );
    let n = relative_change(&report, "bearing_force/pinion/normal");
    let fr = relative_change(&report, "bearing_force/pinion/frictional");
    eprintln!(
        "static: frictional moved {:.2} %, normal {:.3} %",
        100.0 * fr,
        100.0 * n
    );
    assert!(n < 0.01 && fr > 0.15, "static: normal {n}, frictional {fr}");
    // The JSON outputs carry μ: the gate says the parameters differ and stops unless allowed.
    let (code, _, err) = compare(&f.run_a_json, &f.run_mu_json, &[]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("friction_coefficient: 0.05 → 0.06"), "{err}");
    let (code, report, err) = compare(&f.run_a_json, &f.run_mu_json, &["--allow-different-config"]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(
        report["parameter_differences"][0]["key"],
        "friction_coefficient"
    );
}

#[test]
fn one_perturbed_speed_of_a_sweep_is_the_only_one_reported() {
    let f = fixtures();
    let text = std::fs::read_to_string(&f.sweep).expect("sweep CSV");
    let header: Vec<&str> = text.lines().next().expect("header").split(',').collect();
    let column = header
        .iter()
        .position(|h| *h == "gear_frictional_pp_n")
        .expect("column");
    // Raise the 1200 rpm row's gear frictional peak-to-peak by 5 % of the curve's largest value.
    let largest = text
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .nth(column)
                .expect("cell")
                .parse::<f64>()
                .expect("number")
        })
        .fold(0.0, f64::max);
    let perturbed: Vec<String> = text
        .lines()
        .map(|l| {
            let mut cells: Vec<String> = l.split(',').map(str::to_string).collect();
            if cells[0] == "1200" {
                let v: f64 = cells[column].parse().expect("number");
                cells[column] = (v + 0.05 * largest).to_string();
            }
            cells.join(",")
        })
        .collect();
    let dir = tempfile::tempdir().expect("tempdir");
    let current = dir.path().join("perturbed.csv");
    std::fs::write(&current, perturbed.join("\n") + "\n").expect("write");
    let (code, report, err) = compare(&f.sweep, &current, &["--tolerance", "0.01"]);
    assert_eq!(code, 1, "{err}");
    let moved: Vec<&Value> = signals(&report)
        .iter()
        .filter(|s| s["moved"] == true)
        .collect();
    assert_eq!(moved.len(), 1, "{moved:?}");
    assert_eq!(moved[0]["name"], "peak_to_peak/gear_frictional");
    assert_eq!(moved[0]["exceeded_at"], serde_json::json!([1200.0]));
    assert_eq!(moved[0]["exceedances"], 1);
    // The human report names the speed too.
    let o = gearscope(&[
        "compare",
        path_str(&f.sweep),
        path_str(&current),
        "--tolerance",
        "0.01",
    ]);
    assert!(stdout(&o).contains("n = 1200 rpm"), "{}", stdout(&o));
}

#[test]
fn unusable_input_exits_2_and_says_why() {
    let f = fixtures();
    let dir = tempfile::tempdir().expect("tempdir");
    // A CSV that is no gearscope result.
    let other = dir.path().join("other.csv");
    std::fs::write(&other, "pinion_teeth,gear_teeth\n20,30\n").expect("write");
    let (code, _, err) = compare(&f.run_a, &other, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("not a CSV of `gearscope run`, `sweep` or `static`"),
        "{err}"
    );
    // Two results of different kinds.
    let (code, _, err) = compare(&f.run_a, &f.static_csv, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("different kinds: the baseline is a run result, the current a static"),
        "{err}"
    );
    // A time range that does not overlap: the run's times shifted by 1 s, compared as written.
    let text = std::fs::read_to_string(&f.run_a).expect("run CSV");
    let shifted: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return l.to_string();
            }
            let (t, rest) = l.split_once(',').expect("cells");
            format!("{:e},{rest}", t.parse::<f64>().expect("time") + 1.0)
        })
        .collect();
    let later = dir.path().join("later.csv");
    std::fs::write(&later, shifted.join("\n") + "\n").expect("write");
    let (code, _, err) = compare(&f.run_a, &later, &["--align", "absolute"]);
    assert_eq!(code, 2);
    assert!(err.contains("no overlap: the baseline covers t ="), "{err}");
    // Aligned on each output's start, the same file shifted is identical again.
    let (code, _, err) = compare(&f.run_a, &later, &[]);
    assert_eq!(code, 0, "{err}");
    // A bad tolerance and a missing file.
    let (code, _, err) = compare(&f.run_a, &f.run_a, &["--tolerance=-1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--tolerance = -1 is out of range"), "{err}");
    let (code, _, err) = compare(&f.run_a, &dir.path().join("absent.csv"), &[]);
    assert_eq!(code, 2);
    assert!(err.contains("absent.csv"), "{err}");
}

/// `text` with the cell of `column` on data row `row` (1 = the first below the header)
/// replaced by `cell`.
fn with_cell(text: &str, column: &str, row: usize, cell: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let c = lines[0]
        .split(',')
        .position(|h| h == column)
        .expect("column");
    let mut cells: Vec<String> = lines[row].split(',').map(str::to_string).collect();
    cells[c] = cell.to_string();
    lines[row] = cells.join(",");
    lines.join("\n") + "\n"
}

#[test]
fn a_cell_that_is_not_finite_is_unusable_input_naming_the_file_line_and_column() {
    let f = fixtures();
    let dir = tempfile::tempdir().expect("tempdir");
    let text = std::fs::read_to_string(&f.run_a).expect("run CSV");
    let column = "pinion_bearing_force_normal_n";
    let write = |name: &str, cell: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, with_cell(&text, column, 2, cell)).expect("write");
        p
    };
    let (inf, nan, nan_too) = (
        write("inf.csv", "inf"),
        write("nan.csv", "NaN"),
        write("nan2.csv", "nan"),
    );
    // An infinite baseline would make every tolerance infinite (and the gate say OK).
    for (baseline, current, named) in [
        (&inf, &f.run_a, "inf.csv"),
        (&f.run_a, &inf, "inf.csv"),
        (&nan, &nan_too, "nan.csv"),
    ] {
        let (code, _, err) = compare(baseline, current, &[]);
        assert_eq!(code, 2, "{err}");
        for n in [named, "line 3", column, "not a finite number"] {
            assert!(err.contains(n), "`{n}` not in: {err}");
        }
    }
}

#[test]
fn a_run_and_its_csv_compare_only_what_both_carry() {
    let f = fixtures();
    for (baseline, current) in [(&f.run_a_json, &f.run_a), (&f.run_a, &f.run_a_json)] {
        let (code, report, err) = compare(baseline, current, &[]);
        assert_eq!(code, 0, "{err}\n{report}");
        assert_eq!(
            report["only_in_baseline"],
            serde_json::json!([]),
            "{report}"
        );
        assert_eq!(report["only_in_current"], serde_json::json!([]), "{report}");
        let notes = report["notes"].to_string();
        assert!(
            notes.contains("not compared: peak_to_peak/pinion_normal"),
            "{notes}"
        );
        assert!(!signals(&report).is_empty());
    }
}

/// Recordings (feature `rerun`): `gearscope record` output compared.
#[cfg(feature = "rerun")]
mod recordings {
    use super::*;

    struct Recordings {
        _dir: tempfile::TempDir,
        a: PathBuf,
        mu: PathBuf,
    }

    fn recordings() -> &'static Recordings {
        static R: OnceLock<Recordings> = OnceLock::new();
        R.get_or_init(|| {
            let dir = tempfile::tempdir().expect("tempdir");
            let (a, mu) = (dir.path().join("a.rrd"), dir.path().join("mu.rrd"));
            for (m, out) in [("0.05", &a), ("0.06", &mu)] {
                produce(&[
                    "record",
                    "--rpm",
                    RPM,
                    "--mu",
                    m,
                    "--cycles",
                    "1",
                    "--out",
                    path_str(out),
                    MODEL[0],
                    MODEL[1],
                ]);
            }
            Recordings { _dir: dir, a, mu }
        })
    }

    #[test]
    fn a_recording_compared_with_itself_has_no_difference() {
        assert_identical(&recordings().a);
        let (_, report, _) = compare(&recordings().a, &recordings().a, &[]);
        assert_eq!(report["parameter_differences"], serde_json::json!([]));
        assert!(
            report["scalars"].as_array().is_some_and(|s| !s.is_empty()),
            "critical speeds"
        );
    }

    #[test]
    fn recordings_of_another_friction_coefficient_differ_in_parameters_then_in_friction() {
        let r = recordings();
        let (code, _, err) = compare(&r.a, &r.mu, &[]);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains("mesh.friction_coefficient: 0.05 → 0.06"),
            "{err}"
        );
        let (code, report, err) = compare(
            &r.a,
            &r.mu,
            &["--allow-different-config", "--tolerance", "0.01"],
        );
        assert_eq!(code, 1, "{err}");
        let mut first_two: Vec<&str> = signals(&report)
            .iter()
            .take(2)
            .filter_map(|s| s["name"].as_str())
            .collect();
        first_two.sort();
        assert_eq!(
            first_two,
            [
                "bearing_force/gear/frictional",
                "bearing_force/pinion/frictional"
            ]
        );
        // The bound of the CSV test above (the recording's frames are every 8th solver step).
        for side in ["pinion", "gear"] {
            let n = relative_change(&report, &format!("bearing_force/{side}/normal"));
            let fr = relative_change(&report, &format!("bearing_force/{side}/frictional"));
            assert!(
                n < 0.04 && fr > 5.0 * n,
                "{side}: normal {n}, frictional {fr}"
            );
        }
    }

    #[test]
    fn a_truncated_recording_exits_2() {
        let r = recordings();
        let bytes = std::fs::read(&r.a).expect("rrd");
        let dir = tempfile::tempdir().expect("tempdir");
        let cut = dir.path().join("cut.rrd");
        std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).expect("write");
        let (code, _, err) = compare(&r.a, &cut, &[]);
        assert_eq!(code, 2);
        assert!(err.contains("truncated recording"), "{err}");
    }

    #[test]
    fn the_overlay_recording_holds_both_results() {
        let r = recordings();
        let dir = tempfile::tempdir().expect("tempdir");
        let out = dir.path().join("diff.rrd");
        let o = gearscope(&[
            "compare",
            path_str(&r.a),
            path_str(&r.mu),
            "--allow-different-config",
            "--out",
            path_str(&out),
            "--signals",
            "bearing_force",
        ]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        use rerun::external::re_log_encoding::DecoderApp;
        use rerun::log::{Chunk, LogMsg};
        let file = std::fs::File::open(&out).expect("diff.rrd written");
        let mut entities = std::collections::BTreeSet::new();
        for msg in DecoderApp::decode_eager(std::io::BufReader::new(file)).expect("rrd") {
            if let LogMsg::ArrowMsg(store, arrow) = msg.expect("message") {
                if store.is_recording() {
                    let chunk = Chunk::from_arrow_msg(&arrow).expect("chunk");
                    entities.insert(chunk.entity_path().to_string());
                }
            }
        }
        for side in ["baseline", "current", "difference"] {
            let e = format!("/{side}/bearing_force/pinion/frictional");
            assert!(entities.contains(&e), "{e} in {entities:?}");
        }
        assert!(
            !entities.iter().any(|e| e.contains("tooth_force")),
            "--signals applies"
        );
    }
}
