//! The real binary as the command-line tests run it: with the tests' shared FE table cache, and
//! the assertion that a command line is refused as bad input.

use std::process::{Command, Output};

/// `gearscope ARGS` with the tests' table cache.
pub fn gearscope(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .env(
            "GEARSCOPE_CACHE_DIR",
            std::env::temp_dir().join("gearscope-test-cache"),
        )
        .output()
        .expect("run gearscope")
}

/// The command's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts exit code 2 without a panic, and that stderr names every one of `names`; returns
/// the stderr.
pub fn refused(args: &[&str], names: &[&str]) -> String {
    let o = gearscope(args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert!(!e.contains("panicked"), "{args:?}: {e}");
    for n in names {
        assert!(e.contains(n), "{args:?}: `{n}` not named in: {e}");
    }
    e
}
