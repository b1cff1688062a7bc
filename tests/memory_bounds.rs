//! Runs whose outputs the bounds admit but whose memory would not fit are refused before any
//! work, never aborted by the allocator: the command line under `ulimit -v` at the largest
//! output window the flags admit, at the lowest speed.

use std::process::Command;
use std::time::{Duration, Instant};

/// `gearscope ARGS` under a 3 GB address-space limit (the tester's `ulimit -v 3000000`).
fn under_memory_limit(args: &str) -> (Option<i32>, String, Duration) {
    let bin = env!("CARGO_BIN_EXE_gearscope");
    let t0 = Instant::now();
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v 3000000 && exec \"{bin}\" {args}"))
        .env(
            "GEARSCOPE_CACHE_DIR",
            std::env::temp_dir().join("gearscope-test-cache"),
        )
        .output()
        .expect("run gearscope under sh");
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        t0.elapsed(),
    )
}

#[test]
fn the_largest_output_window_at_the_lowest_speed_is_refused_before_any_work() {
    // 200 output cycles at 1 rpm: 200 × 200 000 steps of history (tens of GB), which used to
    // grow until the allocator aborted the process.
    for cmd in [
        "run --rpm 1 --cycles 200 --model linear",
        "run --rpm 1 --cycles 200 --model linear --stiff-bearings --set gear.teeth=1000",
    ] {
        let (code, err, took) = under_memory_limit(cmd);
        assert_eq!(code, Some(2), "{cmd}: {err}");
        assert!(
            !err.contains("panicked") && !err.contains("memory allocation"),
            "{err}"
        );
        assert!(
            err.contains("output_cycles") && err.contains("GiB"),
            "{cmd}: {err}"
        );
        // Refused before the settling run (minutes at 1 rpm), in a debug build too.
        assert!(took < Duration::from_secs(30), "{cmd}: took {took:?}");
    }
}
