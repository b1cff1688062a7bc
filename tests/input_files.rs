//! Files the user names (a config, a measured profile, a sweep CSV) are read only as regular
//! files and never past their limit, whatever size they report; what is in them is bounded
//! like every other input. Each case runs the real binary and expects exit code 2, before any
//! solver work, with a message that names the file (and the line and column of a bad value).

mod common;

use common::cli::refused;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

/// A link to `/proc/self/pagemap`: a "regular" file of 0 bytes that reads on for terabytes
/// (8 bytes per page of the reading process's address space).
#[cfg(target_os = "linux")]
fn endless_file(dir: &Path, name: &str) -> std::path::PathBuf {
    let link = dir.join(name);
    std::os::unix::fs::symlink("/proc/self/pagemap", &link).unwrap();
    link
}

#[cfg(target_os = "linux")]
#[test]
fn a_file_that_reports_no_size_is_read_only_to_the_input_limit_wherever_a_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let started = Instant::now();
    let limit = gearscope::config::MAX_INPUT_FILE_BYTES.to_string();
    let config = endless_file(dir.path(), "p.toml");
    refused(
        &["geometry", "--config", s(&config)],
        &[s(&config), "reads on past", &limit],
    );
    let csv = endless_file(dir.path(), "p.csv");
    let with_profile = dir.path().join("profile.toml");
    std::fs::write(
        &with_profile,
        format!(
            "[pinion.modification]\nprofile_deviation_csv = {:?}\n",
            s(&csv)
        ),
    )
    .unwrap();
    refused(
        &["geometry", "--config", s(&with_profile)],
        &[
            "pinion.modification.profile_deviation_csv",
            s(&csv),
            "reads on past",
        ],
    );
    refused(
        &[
            "campbell",
            "--mesh-stiffness",
            "1e9",
            "--json",
            "--sweep",
            s(&csv),
        ],
        &[s(&csv), "reads on past"],
    );
    refused(
        &[
            "friction-estimate",
            "--model",
            "linear",
            "--sweep-csv",
            s(&csv),
        ],
        &[s(&csv), "reads on past"],
    );
    assert!(
        started.elapsed() < Duration::from_secs(60),
        "took {:?}: the files were read far past the limit",
        started.elapsed()
    );
}

#[cfg(unix)]
#[test]
fn a_pipe_named_as_an_input_is_refused_without_waiting_for_a_writer() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("sweep.csv");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    refused(
        &[
            "friction-estimate",
            "--model",
            "linear",
            "--sweep-csv",
            s(&fifo),
        ],
        &[s(&fifo), "not a regular file"],
    );
}

#[test]
fn profile_deviations_beyond_a_millimetre_are_refused_naming_the_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("huge.csv");
    std::fs::write(
        &csv,
        "roll_length_mm,deviation_um\n# measured 2026\n5,1e300\n15,-1e300\n",
    )
    .unwrap();
    let config = dir.path().join("c.toml");
    std::fs::write(
        &config,
        "[gear.modification]\nprofile_deviation_csv = \"huge.csv\"\n",
    )
    .unwrap();
    refused(
        &["contact", "--pinion-angle", "0", "--config", s(&config)],
        &[
            "gear.modification.profile_deviation_csv",
            "huge.csv",
            "line 3",
            "column deviation_um",
            "[-1000, 1000] µm",
        ],
    );
}

#[test]
fn profile_roll_lengths_off_the_flank_are_refused_naming_the_file_row_and_range() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("c.toml");
    for (rows, row) in [
        ("5,0\n15,1\n9000,2\n", "data row 3"),
        ("-1,0\n5,1\n", "line 2"),
    ] {
        let csv = dir.path().join("far.csv");
        std::fs::write(&csv, format!("roll_length_mm,deviation_um\n{rows}")).unwrap();
        std::fs::write(
            &config,
            "[pinion.modification]\nprofile_deviation_csv = \"far.csv\"\n",
        )
        .unwrap();
        refused(
            &["geometry", "--config", s(&config)],
            &[
                "pinion.modification.profile_deviation_csv",
                "far.csv",
                row,
                "roll_length_mm",
            ],
        );
    }
}

#[test]
fn a_sweep_csv_with_a_value_that_is_not_finite_is_refused_naming_the_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sweep.csv");
    std::fs::write(
        &csv,
        "# interrupted: test\nrpm,pinion_frictional_pp_n,gear_frictional_pp_n\n\
         1000,1,2\n1100,NaN,2\n",
    )
    .unwrap();
    refused(
        &[
            "friction-estimate",
            "--model",
            "linear",
            "--sweep-csv",
            s(&csv),
        ],
        &[
            "sweep.csv",
            "line 4",
            "pinion_frictional_pp_n",
            "not a finite number",
        ],
    );
}

#[test]
fn a_measured_profile_set_without_a_file_is_bounded_too() {
    // The explorer and a saved state set the samples directly: validation holds the same bounds.
    use gearscope::params::modification::MeasuredProfile;
    let mut p = gearscope::Params::default();
    p.gear.modification.measured_profile =
        MeasuredProfile::new("set.csv", &[(10e-3, 0.0), (20e-3, 2e-3)]).unwrap();
    let e = gearscope::config::validate(&p).unwrap_err();
    let f = &e.fields()[0];
    assert_eq!(f.field, "gear.modification.profile_deviation_csv");
    assert!(f.value.contains("set.csv"), "{f:?}");
    assert!(
        f.allowed.contains("[-1000, 1000] µm") && f.allowed.contains("data row 2"),
        "{f:?}"
    );
    p.gear.modification.measured_profile =
        MeasuredProfile::new("set.csv", &[(10e-3, 0.0), (20e-3, 2e-6)]).unwrap();
    gearscope::config::validate(&p).unwrap();
}
