//! A solver failure says where it happened: the stage, the pinion position and, in a family
//! of loads, the brake torque (they used to come out as a bare "did not converge").

mod common;

use common::cli::{gearscope, stderr};

fn stderr_of(args: &[&str]) -> (Option<i32>, String) {
    let o = gearscope(args);
    (o.status.code(), stderr(&o))
}

#[test]
fn a_static_event_that_cannot_be_located_names_the_stage_and_the_position() {
    // A 3 m face: every position balances, the bisection for pair (0, 0)'s entry does not.
    let (code, err) = stderr_of(&["static", "--set", "geometry.face_width_mm=3000"]);
    assert_eq!(code, Some(1), "{err}");
    for needle in ["pair (0, 0) enters and leaves contact", "at pinion angle"] {
        assert!(err.contains(needle), "`{needle}` not in: {err}");
    }
}

#[test]
fn a_transmission_error_map_names_the_torque_that_failed() {
    let (code, err) = stderr_of(&["te-map", "--to-torque-n-m", "1e7"]);
    assert_eq!(code, Some(1), "{err}");
    for needle in ["at brake torque", " N m: at pinion angle"] {
        assert!(err.contains(needle), "`{needle}` not in: {err}");
    }
}
