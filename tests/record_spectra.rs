//! Spectra in the recordings (issue 14), through the real binary: `record` logs a bar chart per
//! signal (`spectra/<signal>`), `sweep --out` the waterfall as one scalar series per signal and
//! order on the `rpm` timeline (`sweep/spectra/<signal>/order_<k>`). The logged amplitudes are
//! compared with the same sweep's `--spectra` CSV, an output written by another path.
#![cfg(feature = "rerun")]

mod common;
use common::rrd::{decode, entity};
use gearscope::analysis::spectrum::Signal;
use gearscope::record::{paths, spectra};
use rerun::log::Chunk;
use std::collections::BTreeSet;
use std::process::Command;

fn ok(args: &[&str]) {
    let bin =
        std::env::var_os("GEARSCOPE_BIN").unwrap_or_else(|| env!("CARGO_BIN_EXE_gearscope").into());
    let out = Command::new(bin)
        .args(args)
        .output()
        .expect("run gearscope");
    assert!(
        out.status.success(),
        "gearscope {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// (rpm, value) of every Scalars row of `path` on the `rpm` timeline.
fn rpm_scalars(chunks: &[Chunk], path: &str) -> Vec<(i64, f64)> {
    common::rrd::scalars_on(chunks, path, paths::RPM)
}

#[test]
fn the_sweep_recording_holds_the_waterfall_and_the_run_recording_its_spectra() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("sweep.rrd");
    let csv = dir.path().join("spectra.csv");
    ok(&[
        "sweep",
        "--model",
        "linear",
        "--from",
        "1000",
        "--to",
        "3000",
        "--step",
        "1000",
        "--threads",
        "2",
        "--out",
        rrd.to_str().unwrap(),
        "--spectra",
        csv.to_str().unwrap(),
    ]);
    let chunks = decode(&rrd);
    let found: BTreeSet<String> = chunks.iter().map(entity).collect();
    // The mesh order of every mesh-periodic signal, and the fundamental of a tooth force.
    for (signal, order) in [
        (Signal::TransmissionError, 20.0),
        (Signal::PinionBearingNormal, 20.0),
        (Signal::GearBearingFrictional, 40.0),
        (Signal::OutputShaftTorque, 20.0),
        (Signal::PinionToothForce, 1.0),
    ] {
        let path = spectra::waterfall_series(signal, order);
        assert!(found.contains(&path), "{path} missing");
    }
    // The series of gear_bearing_normal at order 20 holds the CSV's amplitudes at 1000, 2000
    // and 3000 rpm (the CSV prints them with {:e}: shortest round trip, so equal to the bit).
    let path = spectra::waterfall_series(Signal::GearBearingNormal, 20.0);
    let logged = rpm_scalars(&chunks, &path);
    let text = std::fs::read_to_string(&csv).unwrap();
    let from_csv: Vec<(i64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|f| f[1] == "gear_bearing_normal" && f[2] == "20")
        .map(|f| (f[0].parse::<f64>().unwrap() as i64, f[4].parse().unwrap()))
        .collect();
    assert_eq!(from_csv.len(), 3);
    assert_eq!(logged, from_csv);

    let run = dir.path().join("run.rrd");
    ok(&[
        "record",
        "--model",
        "linear",
        "--rpm",
        "2000",
        "--cycles",
        "2",
        "--out",
        run.to_str().unwrap(),
    ]);
    let found: BTreeSet<String> = decode(&run).iter().map(entity).collect();
    for signal in Signal::ALL {
        let path = spectra::run_spectrum(signal);
        assert!(found.contains(&path), "{path} missing");
    }
}
