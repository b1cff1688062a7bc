//! Fixtures shared by the integration tests: the paper's gear set, its finite-element model,
//! and a relative-error assertion whose tolerance each caller states. A test file takes them
//! with `mod common;`; not every file uses every item.
#![allow(dead_code)]

pub mod cli;
#[cfg(feature = "rerun")]
pub mod rrd;

use gearscope::compliance::{ComplianceSettings, FeMesh};
use gearscope::geometry::GearPair;
use gearscope::Params;

/// The paper's parameters (Table 1).
pub fn paper() -> Params {
    Params::default()
}

/// The paper's gear pair (Table 1).
pub fn paper_pair() -> GearPair {
    GearPair::new(&paper())
}

/// The finite-element compliance model of the method (paper §3) with the default mesh, from
/// the disk cache when it holds the tables.
pub fn fe_model(params: &Params) -> FeMesh {
    FeMesh::new(params, &ComplianceSettings::default()).expect("the FE model of a valid set")
}

/// Compliance settings without the disk cache (a test that checks building).
pub fn no_cache() -> ComplianceSettings {
    ComplianceSettings {
        use_cache: false,
        ..ComplianceSettings::default()
    }
}

/// |a − b| / |b|: the relative error of `a` against the reference `b`.
pub fn relative_error(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Whether `a` and `b` agree to `tolerance` relative to the larger of them (0 and 0 agree).
pub fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance * a.abs().max(b.abs())
}

/// Asserts that `actual` is within `tolerance` (relative) of `expected`, naming `what` and
/// both numbers when it is not. The caller states why the tolerance is what it is.
#[track_caller]
pub fn assert_relative(what: &str, actual: f64, expected: f64, tolerance: f64) {
    let e = relative_error(actual, expected);
    assert!(
        e <= tolerance,
        "{what}: {actual:e} against {expected:e}, relative error {e:.3e} > {tolerance:e}"
    );
}
