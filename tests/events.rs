//! Contact events (issue 12), each against an independent value:
//! - a convergence study: halving the time step moves every located event by < 1e-3 of a mesh
//!   period (the root is bracketed to 1e-6 of a period on the Hermite interpolant, so what
//!   moves it is the integration error itself);
//! - at 10 rpm the dynamics are quasi-static, so the entry point of every tooth pair (its
//!   pinion roll length, its distance from the line of action, its phase) must agree with the
//!   static analysis's entry, located independently by bisection on static equilibria, within
//!   2 %;
//! - `gearscope run --events FILE` writes the same events as CSV and JSON, and refuses any other
//!   extension with exit code 2 before any work.

use gearscope::analysis::events::{
    locate_events, static_events, ContactEvent, EventKind, EventSettings,
};
use gearscope::analysis::static_mesh::{static_mesh, StaticSettings};
use gearscope::analysis::steady_state::{steady_state, RunSettings, SteadyState};
use gearscope::dynamics::reference_models::LinearMesh;
use gearscope::Params;
use std::f64::consts::TAU;
use std::process::Command;

/// Linear spring per tooth pair [N/m] on the real contact kinematics (the `--model linear`
/// default): the run is cheap and its events are those of the real flank geometry.
const K: f64 = 2e8;

fn events_of(model: &LinearMesh, p: &Params, s: &RunSettings) -> (SteadyState, Vec<ContactEvent>) {
    let r = steady_state(model, p, s).unwrap();
    let tolerance = EventSettings::default().time_tolerance_cycles;
    let e = located(model, p, s, &r, tolerance).unwrap();
    (r, e)
}

/// The events of run `r` (settings `s`) located to a bracket of `tolerance` mesh periods.
fn located(
    model: &LinearMesh,
    p: &Params,
    s: &RunSettings,
    r: &SteadyState,
    tolerance: f64,
) -> gearscope::error::Result<Vec<ContactEvent>> {
    let settings = EventSettings {
        time_tolerance_cycles: tolerance,
    };
    let options = s.dynamics_options(r.requested_pinion_speed);
    locate_events(model, p, options, &r.history, &settings)
}

/// A run at 2000 rpm of a fixed number of cycles (a settle tolerance no run meets) recording
/// the last two: runs that differ in one setting record the same window of time.
fn two_recorded_cycles_at_2000_rpm() -> RunSettings {
    RunSettings {
        rpm: 2000.0,
        max_cycles: 3,
        output_cycles: 2,
        tolerance: 1e-12,
        ..RunSettings::default()
    }
}

/// The mesh period of run `r` [s].
fn mesh_period(r: &SteadyState, p: &Params) -> f64 {
    TAU / (r.requested_pinion_speed * f64::from(p.pinion.teeth))
}

#[test]
fn halving_the_time_step_moves_each_event_by_less_than_a_thousandth_of_a_mesh_period() {
    let p = Params::default();
    let model = LinearMesh::new(&p, K).unwrap();
    let base = two_recorded_cycles_at_2000_rpm();
    let (r1, e1) = events_of(&model, &p, &base);
    let fine = RunSettings {
        max_time_step: 0.5 * r1.time_step,
        ..base
    };
    let (r2, e2) = events_of(&model, &p, &fine);
    assert_eq!(2 * r1.steps_per_mesh_cycle, r2.steps_per_mesh_cycle);
    let period = mesh_period(&r1, &p);
    let entries = e1.iter().filter(|e| e.kind == EventKind::Entry).count();
    let exits = e1.iter().filter(|e| e.kind == EventKind::Exit).count();
    // Two mesh cycles: each pair enters and leaves once per cycle.
    assert!(entries >= 2 && exits >= 2, "{e1:#?}");
    assert_eq!(e1.len(), e2.len(), "{e1:#?}\n{e2:#?}");
    let mut worst = 0.0_f64;
    for (a, b) in e1.iter().zip(&e2) {
        assert_eq!(
            (a.kind, a.pinion_tooth, a.gear_tooth),
            (b.kind, b.pinion_tooth, b.gear_tooth)
        );
        let shift = (a.time.unwrap() - b.time.unwrap()).abs() / period;
        worst = worst.max(shift);
    }
    eprintln!(
        "{} events, Δt {:.3e} → {:.3e} s: largest shift {worst:.3e} mesh periods",
        e1.len(),
        r1.time_step,
        r2.time_step
    );
    assert!(worst < 1e-3, "worst shift {worst:e} periods");
}

/// The guided search keeps each root inside its bracket: a bracket a thousand times narrower
/// (1e-9 of a mesh period, near the rounding of the time) finds every event within the default
/// bracket's half-width (5e-7 periods) of the default's, on the FE-free linear mesh and on the
/// run's own history, where the force guides every point.
#[test]
fn a_thousandfold_narrower_bracket_moves_each_event_by_less_than_half_the_default_bracket() {
    let p = Params::default();
    let model = LinearMesh::new(&p, K).unwrap();
    let s = two_recorded_cycles_at_2000_rpm();
    let (r, default) = events_of(&model, &p, &s);
    let tol = EventSettings::default().time_tolerance_cycles;
    let fine = located(&model, &p, &s, &r, 1e-3 * tol).unwrap();
    let period = mesh_period(&r, &p);
    assert!(default.len() >= 4, "{default:#?}");
    assert_eq!(default.len(), fine.len());
    let mut worst = 0.0_f64;
    for (a, b) in default.iter().zip(&fine) {
        assert_eq!((a.kind, a.pinion_tooth), (b.kind, b.pinion_tooth));
        worst = worst.max((a.time.unwrap() - b.time.unwrap()).abs() / period);
    }
    eprintln!(
        "{} events: largest shift {worst:.3e} mesh periods",
        default.len()
    );
    assert!(worst <= 0.5 * tol * (1.0 + 1e-3) + 1e-12, "{worst:e}");
}

/// A bracket narrower than the rounding allows, wider than the 1e-3, or not a number
/// is refused before any work, naming the setting and its range.
#[test]
fn an_event_tolerance_outside_its_range_is_refused_naming_it() {
    let p = Params::default();
    let model = LinearMesh::new(&p, K).unwrap();
    let s = RunSettings {
        max_cycles: 1,
        output_cycles: 1,
        tolerance: 1e-12,
        ..RunSettings::default()
    };
    let r = steady_state(&model, &p, &s).unwrap();
    for t in [0.0, 1e-13, 2e-3, f64::NAN, -1e-6] {
        let e = located(&model, &p, &s, &r, t).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("time_tolerance_cycles") && text.contains("[1e-12, 1e-3]"),
            "{t}: {text}"
        );
    }
}

#[test]
fn at_10_rpm_the_entry_point_agrees_with_the_static_analysis() {
    let p = Params::default();
    let model = LinearMesh::new(&p, K).unwrap();
    let statics = StaticSettings::default();
    let rows = static_mesh(&model, &p, &statics).unwrap();
    let st = static_events(&model, &p, &statics, &rows, 1e-9).unwrap();
    let entry = st
        .iter()
        .find(|e| e.kind == EventKind::Entry)
        .expect("the static analysis has an entry");
    let exit = st
        .iter()
        .find(|e| e.kind == EventKind::Exit)
        .expect("the static analysis has an exit");
    eprintln!("static entry {entry:?}\nstatic exit {exit:?}");
    // The entry lies off the line of action (tip contact before the theoretical start).
    assert!(entry.distance_from_line_of_action.abs() > 1e-5);
    let run = RunSettings {
        rpm: 10.0,
        max_cycles: 1,
        output_cycles: 2,
        tolerance: 1e-12,
        max_time_step: 2e-5,
        ..RunSettings::default()
    };
    let (_, events) = events_of(&model, &p, &run);
    let pitch = TAU / f64::from(p.pinion.teeth);
    let dynamic: Vec<&ContactEvent> = events
        .iter()
        .filter(|e| e.kind == EventKind::Entry)
        .collect();
    assert!(!dynamic.is_empty(), "{events:#?}");
    for e in dynamic {
        // Tooth k meets where tooth 0 does, k pitches earlier; angles taken within (−π, π].
        let raw = e.pinion_angle + f64::from(e.pinion_tooth) * pitch;
        let phase = raw - TAU * (raw / TAU).round();
        eprintln!(
            "10 rpm entry of pinion tooth {}: phase {:.5}° (static {:.5}°), ρ_p {:.4e} m (static \
             {:.4e}), distance from the line of action {:.4e} m (static {:.4e}), Δv_n {:.3e} m/s",
            e.pinion_tooth,
            phase.to_degrees(),
            entry.pinion_angle.to_degrees(),
            e.roll_length_pinion,
            entry.roll_length_pinion,
            e.distance_from_line_of_action,
            entry.distance_from_line_of_action,
            e.normal_velocity
        );
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(rel(e.roll_length_pinion, entry.roll_length_pinion) < 0.02);
        assert!(
            rel(
                e.distance_from_line_of_action,
                entry.distance_from_line_of_action
            ) < 0.02
        );
        // Its phase within 2 % of the contact's angular span (ε_α pitches).
        assert!((phase - entry.pinion_angle).abs() < 0.02 * pitch);
        assert_eq!(e.contact_type, entry.contact_type);
    }
}

fn gearscope() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearscope"))
}

#[test]
fn run_writes_its_events_as_csv_and_json_and_refuses_other_extensions() {
    let dir = std::env::temp_dir().join(format!("gearscope-events-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = gearscope()
        .args(["run", "--model", "linear", "--events"])
        .arg(dir.join("events.txt"))
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&bad.stderr);
    assert!(msg.contains("--events") && msg.contains(".csv"), "{msg}");
    for name in ["events.csv", "events.json"] {
        let path = dir.join(name);
        let out = gearscope()
            .args([
                "run",
                "--model",
                "linear",
                "--max-cycles",
                "400",
                "--events",
            ])
            .arg(&path)
            .output()
            .unwrap();
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        if name.ends_with(".csv") {
            let mut lines = text.lines();
            let header = lines.next().unwrap();
            assert!(
                header.starts_with("time_s,pinion_angle_deg,kind,"),
                "{header}"
            );
            assert!(lines.any(|l| l.contains(",entry,")), "{text}");
        } else {
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            let rows = v.as_array().unwrap();
            assert!(rows.iter().any(|r| r["kind"] == "exit"), "{text}");
            assert!(rows[0]["normal_approach_speed_m_s"].is_number());
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
