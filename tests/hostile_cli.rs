//! The command line under hostile input: every bad input is refused at once (exit code 2,
//! naming the flag or file as the user wrote it, with the allowed range), before any work;
//! interrupted and unconverged runs never leave a file that looks like a whole result.
//!
//! Each case runs the real binary. Refusals come before any solver work, so these cases are
//! fast even in a debug build; the runs that do solve use the linear stand-in mesh model.

mod common;

use common::cli::{gearscope, refused, stderr};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn every_bound_is_refused_naming_the_flag_and_its_range() {
    let cases: &[(&[&str], &[&str])] = &[
        (&["run", "--rpm", "1e12"], &["--rpm", "[1, 20000] rpm"]),
        (&["run", "--rpm", "0.001"], &["--rpm", "[1, 20000] rpm"]),
        (&["run", "--rpm", "nan"], &["--rpm"]),
        (
            &["run", "--max-time-step", "1e-12"],
            &["--max-time-step", "1e-8"],
        ),
        (&["run", "--max-time-step", "1"], &["--max-time-step"]),
        (&["run", "--cycles", "0"], &["--cycles", "[1, 200]"]),
        (
            &["run", "--max-cycles", "100000000"],
            &["--max-cycles", "5000"],
        ),
        (
            &["static", "--positions", "1"],
            &["--positions", "[2, 20000]"],
        ),
        (&["static", "--positions", "99999999999"], &["--positions"]),
        (&["stiffness", "--steps", "0"], &["--steps"]),
        (
            &["friction-estimate", "--harmonics", "100000"],
            &["--harmonics"],
        ),
        (&["sweep", "--threads", "100000"], &["--threads"]),
        (&["sweep", "--from", "0"], &["--from", "rpm"]),
        (&["sweep", "--to", "1e9"], &["--to"]),
        (&["sweep", "--step", "0"], &["--step"]),
        (&["sweep", "--max-cycles", "0"], &["--max-cycles", "5000"]),
        (
            &["sweep", "--from", "1", "--to", "20000", "--step", "0.001"],
            &["number of speeds", "20000"],
        ),
        (
            &["sweep", "--from", "3000", "--to", "2000"],
            &["--to", "--from"],
        ),
        (&["run", "--mu", "2"], &["--mu", "[0, 1)"]),
        (
            &["geometry", "--set", "pinion.teeth=100000"],
            &["pinion.teeth", "[6, 1000]"],
        ),
        (
            &["geometry", "--set", "nonsense"],
            &["--set nonsense", "KEY=VALUE"],
        ),
        (
            &["run", "--model", "linear", "--pair-stiffness=-1"],
            &["--pair-stiffness"],
        ),
    ];
    for (args, names) in cases {
        refused(args, names);
    }
}

#[test]
fn a_config_is_read_only_from_a_regular_file_of_bounded_size() {
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.toml");
    std::fs::write(&big, vec![b'#'; 5 * 1024 * 1024]).unwrap();
    let d = dir.path().to_str().unwrap();
    refused(&["geometry", "--config", d], &[d, "directory"]);
    refused(
        &["geometry", "--config", "/dev/zero"],
        &["/dev/zero", "not a regular file"],
    );
    let b = big.to_str().unwrap();
    refused(&["geometry", "--config", b], &[b, "bytes"]);
    refused(
        &["geometry", "--config", "/nonexistent/x.toml"],
        &["/nonexistent/x.toml"],
    );
    // Every bad field of a file, at once.
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "[geometry]\nmodule_mm = -1\n[mesh]\nfriction_coefficient = 7\n",
    )
    .unwrap();
    refused(
        &["geometry", "--config", bad.to_str().unwrap()],
        &[
            "bad.toml",
            "geometry.module_mm",
            "mesh.friction_coefficient",
            "2 invalid parameters",
        ],
    );
}

#[test]
fn an_unwritable_output_path_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let started = Instant::now();
    refused(
        &["run", "--csv", "/nonexistent-folder/run.csv"],
        &["--csv", "does not exist"],
    );
    refused(&["static", "--csv", d], &["--csv", "folder"]);
    refused(&["sweep", "--csv", "/nonexistent-folder/s.csv"], &["--csv"]);
    // Refused before the FE tables or any run: well under the seconds a solve takes.
    eprintln!("four refusals in {:?}", started.elapsed());
}

#[test]
fn a_sweeps_max_cycles_bounds_every_speed_and_marks_it_unconverged() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sweep.csv");
    let args = [
        "sweep",
        "--model",
        "linear",
        "--from",
        "1000",
        "--to",
        "1100",
        "--step",
        "100",
        "--max-cycles",
        "2",
        "--csv",
        csv.to_str().unwrap(),
    ];
    let o = gearscope(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (converged, cycles) = (col("converged"), col("cycles"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2, "{text}");
    for row in rows {
        // Four windows must agree before a speed settles: two cycles are never enough.
        assert_eq!(row[converged], "false", "{text}");
        assert!(row[cycles].parse::<usize>().unwrap() <= 2, "{text}");
    }
}

#[test]
fn an_unconverged_run_writes_no_result_unless_asked_and_then_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let c = csv.to_str().unwrap();
    let base = [
        "run",
        "--model",
        "linear",
        "--max-cycles",
        "1",
        "--cycles",
        "1",
        "--csv",
        c,
    ];
    let o = gearscope(&base);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(!csv.exists(), "an unconverged run wrote its CSV");
    let mut json = base.to_vec();
    json.push("--json");
    let o = gearscope(&json);
    assert_eq!(
        o.status.code(),
        Some(1),
        "same exit code in JSON mode: {}",
        stderr(&o)
    );
    assert!(
        o.stdout.is_empty(),
        "JSON of a transient printed without --allow-unconverged"
    );
    let mut allow = base.to_vec();
    allow.push("--allow-unconverged");
    let o = gearscope(&allow);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        text.starts_with("# NOT CONVERGED"),
        "{}",
        &text[..80.min(text.len())]
    );
}

fn send(signal: &str, pid: u32) {
    let ok = Command::new("kill")
        .args([signal, &pid.to_string()])
        .status()
        .expect("kill")
        .success();
    assert!(ok, "kill {signal} {pid}");
}

fn wait_with_timeout(child: &mut std::process::Child, limit: Duration) -> std::process::ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(s) = child.try_wait().expect("wait") {
            return s;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("gearscope did not stop within {limit:?} of the signal");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn an_interrupted_sweep_writes_its_finished_rows_to_a_marked_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sweep.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args([
            "sweep", "--model", "linear", "--from", "600", "--to", "7000", "--step", "1",
        ])
        .args(["--threads", "1", "--csv", csv.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn sweep");
    // Let it finish a few speeds (the 6401 take about 40 s on one thread of this machine's
    // release build; the 641 of a 10 rpm step took 3.7 s, too close to this wait).
    std::thread::sleep(Duration::from_secs(4));
    send("-INT", child.id());
    let status = wait_with_timeout(&mut child, Duration::from_secs(120));
    assert_eq!(
        status.code(),
        Some(1),
        "an interrupted sweep is not a success"
    );
    assert!(
        !csv.exists(),
        "the complete file's name must hold only a complete sweep"
    );
    let partial = dir.path().join("sweep.partial.csv");
    let text = std::fs::read_to_string(&partial).expect("sweep.partial.csv written");
    let mut lines = text.lines();
    let mark = lines.next().unwrap();
    assert!(
        mark.starts_with("# interrupted:") && mark.contains("of 6401 speeds"),
        "{mark}"
    );
    assert!(lines.next().unwrap().starts_with("rpm,"));
    let rpms: Vec<f64> = lines
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(rpms.len() < 6401);
    assert!(rpms.windows(2).all(|w| w[0] < w[1]), "rows sorted by speed");
    assert!(
        rpms.iter().all(|r| (r - 600.0).fract() == 0.0),
        "rows on the grid"
    );
    // No temporary is left behind.
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["sweep.partial.csv".to_string()], "{names:?}");
}

#[cfg(feature = "rerun")]
#[test]
fn a_recording_killed_by_sigterm_leaves_no_file_and_stale_temporaries_are_removed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.rrd");
    // A temporary of a process that no longer exists (PID above Linux's pid_max).
    let stale = dir.path().join(".run.rrd.partial-4194304");
    std::fs::write(&stale, "half").unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args([
            "record", "--rpm", "100", "--cycles", "200", "--model", "linear",
        ])
        .args(["--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn record");
    std::thread::sleep(Duration::from_secs(3));
    send("-TERM", child.id());
    let status = wait_with_timeout(&mut child, Duration::from_secs(60));
    assert_ne!(status.code(), Some(0));
    assert!(!stale.exists(), "the stale temporary was not removed");
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(left.is_empty(), "files left after SIGTERM: {left:?}");
}

#[test]
fn a_load_the_face_cannot_carry_is_flagged_in_the_json() {
    let o = gearscope(&[
        "static",
        "--model",
        "linear",
        "--positions",
        "5",
        "--json",
        "--set",
        "drive.brake_torque_n_m=1000000",
        "--set",
        "geometry.face_width_mm=1",
    ]);
    let e = stderr(&o);
    let json: serde_json::Value = match serde_json::from_slice(&o.stdout) {
        Ok(v) => v,
        // The static solve itself may fail at such a load: then the warning came first and
        // the error says which analysis failed and points to it, exit code 1.
        Err(_) => {
            assert!(e.contains("load too high for this face width"), "{e}");
            assert!(
                e.contains("static analysis over 5 positions found no equilibrium"),
                "{e}"
            );
            assert!(e.contains("see the warning above"), "{e}");
            assert_eq!(o.status.code(), Some(1));
            return;
        }
    };
    let codes: Vec<&str> = json["warnings"]
        .as_array()
        .expect("warnings list")
        .iter()
        .filter_map(|w| w["code"].as_str())
        .collect();
    assert!(codes.contains(&"contact_half_width"), "{codes:?}");
    assert!(e.contains("load too high for this face width"), "{e}");
}

#[test]
fn a_gear_whose_fe_mesh_would_exceed_the_memory_budget_is_refused_before_meshing() {
    // A 400-tooth gear at m = 5 mm: about 2.3 million elements (the paper's gear: 30 000).
    // Refused at once (no meshing: well under a second even in a debug build), exit 2, saying
    // the estimate, the limit and what to do; the linear stand-in still runs it.
    let started = Instant::now();
    refused(
        &["--set", "gear.teeth=400", "static"],
        &["elements", "888888", "memory budget", "--model linear"],
    );
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "took {:?}",
        started.elapsed()
    );
    let o = gearscope(&["--set", "gear.teeth=400", "static", "--model", "linear"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn extreme_but_valid_inputs_give_a_result_or_say_what_to_change() {
    // A bearing a thousand times stiffer than steel on steel: the run takes a shorter step
    // (the integrator's stable step, dynamics::stability) and converges.
    let o = gearscope(&[
        "--set",
        "pinion.bearing_stiffness_n_per_m=1e13",
        "run",
        "--model",
        "linear",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(json["converged"], true);
    assert!(
        json["time_step_s"].as_f64().unwrap() < 1e-6,
        "{}",
        json["time_step_s"]
    );
    // A mesh damping no explicit step can integrate: refused at once, naming the key.
    refused(
        &[
            "--set",
            "mesh.damping_n_s_per_m=1e9",
            "run",
            "--model",
            "linear",
        ],
        &["mesh.damping_n_s_per_m", "integrable", "1e-8 s"],
    );
    refused(
        &[
            "--set",
            "mesh.damping_n_s_per_m=1e9",
            "sweep",
            "--model",
            "linear",
        ],
        &["mesh.damping_n_s_per_m"],
    );
    // A load lighter than double precision resolves: refused with the range.
    refused(
        &["--set", "drive.brake_torque_n_m=1e-6", "static"],
        &["drive.brake_torque_n_m", "[0.1, 1e7]"],
    );
    // A load the face cannot carry: the warning says what to change, the failure says where
    // and points at it, in words rather than solver internals; no panic on the sweep.
    for args in [
        &[
            "--set",
            "drive.brake_torque_n_m=1e7",
            "run",
            "--model",
            "linear",
        ][..],
        &[
            "--set",
            "drive.brake_torque_n_m=1e7",
            "sweep",
            "--from",
            "1000",
            "--to",
            "1100",
            "--step",
            "100",
            "--model",
            "linear",
        ][..],
    ] {
        let o = gearscope(args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        assert!(
            !e.contains("panicked") && !e.contains("Newton"),
            "{args:?}: {e}"
        );
        assert!(
            e.contains("lower drive.brake_torque_n_m or widen geometry.face_width_mm"),
            "{e}"
        );
        assert!(e.contains("see the warning above"), "{e}");
    }
}

#[test]
fn per_tooth_errors_on_both_gears_that_repeat_too_seldom_are_refused_before_any_work() {
    // 23 and 29 teeth, each gear eccentric: the errors repeat every lcm = 667 mesh cycles,
    // beyond the 200 a run resolves; every command that runs the dynamics refuses at once
    // (before the model is built: fast even in a debug build with no table cached).
    let set = [
        "--set",
        "pinion.teeth=23",
        "--set",
        "gear.teeth=29",
        "--set",
        "pinion.modification.eccentricity_um=5",
        "--set",
        "gear.modification.eccentricity_um=5",
    ];
    for command in [
        &["run"][..],
        &["sweep", "--from", "1000", "--to", "1100"],
        &["spectrum"],
    ] {
        let args: Vec<&str> = command.iter().chain(set.iter()).copied().collect();
        let t = Instant::now();
        refused(
            &args,
            &["eccentricity_um", "667 mesh cycles", "at most 200"],
        );
        assert!(
            t.elapsed() < Duration::from_secs(20),
            "{command:?}: {:?}",
            t.elapsed()
        );
    }
}

#[test]
fn a_max_cycles_too_few_for_whole_error_periods_is_said_before_the_run() {
    // 25 and 40 teeth, each gear eccentric: the errors repeat every lcm = 200 mesh cycles, so
    // four settle windows need 800 cycles, more than the default 600 (the linear stand-in mesh
    // keeps the run short); a run that cannot converge says so before it starts, and still
    // ends unconverged (exit 1). With room for the windows no warning is given.
    let set = [
        "--model",
        "linear",
        "--set",
        "pinion.teeth=25",
        "--set",
        "gear.teeth=40",
        "--set",
        "pinion.modification.eccentricity_um=5",
        "--set",
        "gear.modification.eccentricity_um=5",
    ];
    let args: Vec<&str> = ["run"].iter().chain(set.iter()).copied().collect();
    let o = gearscope(&args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let warning = err.find("--max-cycles 600 is fewer than the 800 mesh cycles");
    let verdict = err.find("no steady state within 600 mesh cycles");
    assert!(
        warning.is_some() && verdict.is_some() && warning < verdict,
        "{err}"
    );
    let enough: Vec<&str> = args
        .iter()
        .copied()
        .chain(["--max-cycles", "800"])
        .collect();
    let o = gearscope(&enough);
    assert!(!stderr(&o).contains("is fewer than"), "{}", stderr(&o));
}
