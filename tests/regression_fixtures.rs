//! Results must not move (issue 13): the paper sweep and the 2000 rpm run of `gearscope`, as
//! the CLI writes them today, against the fixtures in `tests/fixtures/` (see the README there
//! for the commit and the commands that produced them).
//!
//! Tolerance: 0.5 % (the issue's), relative to the larger of the two values and a floor of 1 %
//! of the nominal tooth force M_brake/g_g (≈ 210 N for the paper set). The floor is the one the
//! steady-state criterion itself uses ([`gearscope::analysis::steady_state`]): a run only
//! settles to 0.5 % of max(value, floor), so a value far below the floor (a nearly vanishing
//! peak-to-peak) is not determined more closely than 0.5 % of the floor, ≈ 1 N, by any run.
//! The critical-speed peaks (prominence as in tests/sweep.rs) must lie at the same speeds, but
//! for a tie: a peak may lie at the next speed of the grid where the fixture's own values at
//! the two speeds differ by less than [`TIE`].

use gearscope::analysis::sweep::{curve_peaks, SweepCurve, SweepRow};
use gearscope::geometry::GearPair;
use gearscope::Params;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The tolerance on every peak-to-peak value and the peak tooth force.
const TOLERANCE: f64 = 5e-3;

/// Two values of the fixture closer than this (relative) are a tie: which of the two speeds
/// carries the peak is not determined by the runs. It is 50 times below the runs' settle
/// tolerance (0.5 %), and of the order of the changes any change of the stepping leaves in
/// every value (the guided location of the switches: median 4.5e-5). The fixture has eight
/// such flat tops (pinion normal p-p at 5560 and 6100 rpm: 3.8e-5 and 2.9e-5 between the top
/// and its neighbour; peak tooth force at 1140, 1800, 2540, 3090, 3420 and 5980 rpm, 2e-5 to
/// 5e-5). A strict reference (a tenth of the step, tolerance 1e-5) at 6090 and 6100 rpm has
/// the pinion's peak at 6100 rpm by 1.3 N of 6147 N; the sweep puts it at 6090 or 6100 rpm by
/// 0.02 to 0.2 N, depending on the stepping.
const TIE: f64 = 1e-4;

/// Peak prominence thresholds of tests/sweep.rs (fraction of the curve's median).
const MIN_PROMINENCE: f64 = 0.1;
const MIN_PROMINENCE_TOOTH_FORCE: f64 = 0.05;

/// The floor of the relative comparison [N]: 1 % of M_brake/g_g (see the module docs).
fn floor() -> f64 {
    let params = Params::default();
    0.01 * params.drive.brake_torque.abs() / GearPair::new(&params).gear.base_radius
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("fixtures")
        .join(name)
}

/// Relative difference of `new` from `old`, against max(|old|, |new|, floor).
fn relative(new: f64, old: f64, floor: f64) -> f64 {
    (new - old).abs() / new.abs().max(old.abs()).max(floor)
}

/// Runs the gearscope binary of this build with `args` and returns the CSV it wrote.
fn gearscope_csv(args: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("out.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "gearscope {args:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::read_to_string(&csv).unwrap()
}

/// Header and rows of a CSV as text fields.
fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .filter(|l| !l.is_empty())
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

fn number(field: &str) -> f64 {
    field.parse().unwrap_or_else(|e| panic!("{field:?}: {e}"))
}

/// Sweep rows from the CSV of `gearscope sweep` (columns of [`SweepRow::CSV_HEADER`]).
fn sweep_rows(text: &str) -> Vec<SweepRow> {
    let (header, rows) = parse_csv(text);
    assert_eq!(header.join(","), SweepRow::CSV_HEADER);
    rows.iter()
        .map(|r| SweepRow {
            rpm: number(&r[0]),
            pinion_normal_pp_n: number(&r[1]),
            pinion_frictional_pp_n: number(&r[2]),
            gear_normal_pp_n: number(&r[3]),
            gear_frictional_pp_n: number(&r[4]),
            max_tooth_force_n: number(&r[5]),
            converged: r[6] == "true",
            cycles: number(&r[7]) as usize,
            mean_rpm: number(&r[8]),
            contact_loss_fraction: number(&r[9]),
            min_back_flank_clearance_m: number(&r[10]),
        })
        .collect()
}

const CURVES: [(SweepCurve, &str); 5] = [
    (SweepCurve::PinionNormal, "pinion normal pp"),
    (SweepCurve::PinionFrictional, "pinion frictional pp"),
    (SweepCurve::GearNormal, "gear normal pp"),
    (SweepCurve::GearFrictional, "gear frictional pp"),
    (SweepCurve::MaxToothForce, "peak tooth force"),
];

/// Speeds and curves where a value of `new` is more than the tolerance from `old`, and the
/// largest relative change seen (with where).
fn value_changes(new: &[SweepRow], old: &[SweepRow]) -> (Vec<String>, (f64, f64, &'static str)) {
    assert_eq!(new.len(), old.len(), "number of speeds");
    let floor = floor();
    let mut worst = (0.0, 0.0, "");
    let mut failures = Vec::new();
    for (a, b) in new.iter().zip(old) {
        assert_eq!(a.rpm, b.rpm, "speed grid");
        for (curve, name) in CURVES {
            let d = relative(a.value(curve), b.value(curve), floor);
            if d > worst.0 {
                worst = (d, a.rpm, name);
            }
            if d > TOLERANCE {
                failures.push(format!(
                    "{} rpm {name}: {} vs fixture {} ({:.2} %)",
                    a.rpm,
                    a.value(curve),
                    b.value(curve),
                    100.0 * d
                ));
            }
        }
    }
    (failures, worst)
}

/// Curves whose critical-speed peaks (prominence as in tests/sweep.rs) lie at other speeds in
/// `new` than in `old`.
fn peak_changes(new: &[SweepRow], old: &[SweepRow]) -> Vec<String> {
    let mut failures = Vec::new();
    for (curve, name) in CURVES {
        let threshold = match curve {
            SweepCurve::MaxToothForce => MIN_PROMINENCE_TOOTH_FORCE,
            _ => MIN_PROMINENCE,
        };
        let speeds = |rows: &[SweepRow]| -> Vec<usize> {
            curve_peaks(rows, curve, threshold)
                .iter()
                .map(|p| p.index)
                .collect()
        };
        let (now, then) = (speeds(new), speeds(old));
        let tie = |i: usize, j: usize| {
            let (a, b) = (old[i].value(curve), old[j].value(curve));
            i.abs_diff(j) == 1 && (a - b).abs() < TIE * a.abs().max(b.abs())
        };
        let same =
            now.len() == then.len() && now.iter().zip(&then).all(|(&i, &j)| i == j || tie(i, j));
        if !same {
            let rpm = |idx: &[usize], rows: &[SweepRow]| -> Vec<f64> {
                idx.iter().map(|&i| rows[i].rpm).collect()
            };
            failures.push(format!(
                "{name}: peaks at {:?} rpm, fixture {:?} rpm",
                rpm(&now, new),
                rpm(&then, old)
            ));
        }
    }
    failures
}

/// Peak-to-peak bearing forces (pinion n, f, gear n, f) and the peak tooth force of the CSV of
/// `gearscope run`.
fn run_summary(text: &str) -> [f64; 5] {
    let (header, rows) = parse_csv(text);
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("column {name}"))
    };
    let bearing = [
        col("pinion_bearing_force_normal_n"),
        col("pinion_bearing_force_frictional_n"),
        col("gear_bearing_force_normal_n"),
        col("gear_bearing_force_frictional_n"),
    ];
    let forces: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| h.starts_with('c') && h.ends_with("_force_n"))
        .map(|(i, _)| i)
        .collect();
    assert!(!rows.is_empty() && !forces.is_empty());
    let mut out = [0.0; 5];
    for (k, &c) in bearing.iter().enumerate() {
        let values = rows.iter().map(|r| number(&r[c]));
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        out[k] = hi - lo;
    }
    out[4] = rows
        .iter()
        .flat_map(|r| forces.iter().filter_map(|&c| r[c].parse::<f64>().ok()))
        .fold(0.0, f64::max);
    out
}

#[test]
fn the_2000_rpm_run_keeps_its_peak_to_peak_forces_and_peak_tooth_force() {
    let old = run_summary(&std::fs::read_to_string(fixture("run_2000rpm.csv")).unwrap());
    let new = run_summary(&gearscope_csv(&["run", "--rpm", "2000"]));
    let floor = floor();
    let names = [
        "pinion normal pp",
        "pinion frictional pp",
        "gear normal pp",
        "gear frictional pp",
        "peak tooth force",
    ];
    for ((a, b), name) in new.iter().zip(&old).zip(names) {
        let d = relative(*a, *b, floor);
        eprintln!("{name}: {a} N vs fixture {b} N ({:.3} %)", 100.0 * d);
        assert!(d <= TOLERANCE, "{name}: {a} vs fixture {b}");
    }
}

#[test]
#[ignore = "long: run in release by scripts/test.sh"]
fn the_paper_sweep_keeps_every_value_and_its_critical_speed_peaks() {
    let old = sweep_rows(&std::fs::read_to_string(fixture("paper_sweep.csv")).unwrap());
    let new = sweep_rows(&gearscope_csv(&[
        "sweep", "--from", "600", "--to", "7000", "--step", "10",
    ]));
    assert_eq!(old.len(), 641);
    let (values, worst) = value_changes(&new, &old);
    eprintln!(
        "largest change {:.3} % ({} at {} rpm)",
        100.0 * worst.0,
        worst.2,
        worst.1
    );
    assert!(values.is_empty(), "{}", values.join("\n"));
    let peaks = peak_changes(&new, &old);
    assert!(peaks.is_empty(), "{}", peaks.join("\n"));
}

#[test]
fn the_comparison_catches_a_moved_value_and_a_moved_peak() {
    // The checker itself: the fixture against itself passes; one value moved by 1 % is caught;
    // a peak of the gear normal curve moved by one speed step (its value swapped with the
    // neighbour's) is caught by the peak comparison, unless the two values are a tie.
    let old = sweep_rows(&std::fs::read_to_string(fixture("paper_sweep.csv")).unwrap());
    assert_eq!(old.len(), 641);
    assert!(value_changes(&old, &old).0.is_empty());
    assert!(peak_changes(&old, &old).is_empty());
    let mut moved = old.clone();
    moved[100].gear_normal_pp_n *= 1.01;
    assert_eq!(value_changes(&moved, &old).0.len(), 1);
    let peaks = curve_peaks(&old, SweepCurve::GearNormal, MIN_PROMINENCE);
    let i = peaks
        .first()
        .expect("the gear normal curve has a peak")
        .index;
    let mut shifted = old.clone();
    shifted[i].gear_normal_pp_n = old[i + 1].gear_normal_pp_n;
    shifted[i + 1].gear_normal_pp_n = old[i].gear_normal_pp_n;
    assert_eq!(peak_changes(&shifted, &old).len(), 1);
    // A tie is not a move: the pinion's flat top at 6100 rpm (its neighbour at 6090 rpm within
    // 2.9e-5) swapped with that neighbour passes; the same swap of a top that stands out by
    // more than the tie (at 650 rpm, 4 %) does not.
    let swap = |rpm: f64| {
        let i = old.iter().position(|r| r.rpm == rpm).expect("on the grid");
        let mut swapped = old.clone();
        swapped[i].pinion_normal_pp_n = old[i - 1].pinion_normal_pp_n;
        swapped[i - 1].pinion_normal_pp_n = old[i].pinion_normal_pp_n;
        peak_changes(&swapped, &old).len()
    };
    assert_eq!(swap(6100.0), 0);
    assert_eq!(swap(650.0), 1);
}
