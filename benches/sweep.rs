//! A reduced speed sweep to steady state: 9 speeds spread over the paper's 600–7000 rpm (every
//! 800 rpm), μ = 0.05, elastic bearings, on the rayon pool (all cores), with the
//! finite-element mesh model (tables from the disk cache after the first build) and, beside it,
//! the linear involute stand-in (`dynamics::reference_models`). The whole paper sweep (641
//! speeds) is timed once from the CLI in release (`gearscope sweep`, see the report).

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::analysis::sweep::{sweep, SweepSettings};
use gearscope::analysis::waterfall::{sweep_with_spectra, WaterfallSettings};
use gearscope::compliance::{ComplianceSettings, FeMesh};
use gearscope::dynamics::reference_models::{ContactLimits, InvoluteLinearMesh};
use gearscope::geometry::basic::GearPair;
use gearscope::Params;
use std::sync::atomic::AtomicBool;

fn reduced_sweep(c: &mut Criterion) {
    let params = Params::default();
    // Per-pair stiffness giving the paper's mean mesh stiffness 3e8 N/m (k ε).
    let k = 3.0e8 / GearPair::new(&params).contact_ratio();
    let mut model = InvoluteLinearMesh::new(&params, k, ContactLimits::SharpTips);
    model.tip_ramp = 0.5e-3;
    let settings = SweepSettings {
        from_rpm: 600.0,
        to_rpm: 7000.0,
        step_rpm: 800.0,
        ..SweepSettings::default()
    };
    let cancel = AtomicBool::new(false);
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    let fe = FeMesh::new(&params, &ComplianceSettings::default()).expect("FE model");
    group.bench_function(
        "9 speeds 600-7000 rpm to steady state (finite-element mesh)",
        |b| b.iter(|| sweep(&fe, &params, &settings, &|_| {}, &cancel).expect("sweep")),
    );
    // The same sweep keeping every speed's spectra (the waterfall, issue 14: < 5 % more).
    let spectra = WaterfallSettings::for_params(&params);
    group.bench_function(
        "9 speeds 600-7000 rpm to steady state with spectra (finite-element mesh)",
        |b| {
            b.iter(|| {
                sweep_with_spectra(&fe, &params, &settings, &spectra, &|_| {}, &cancel)
                    .expect("sweep")
            })
        },
    );
    group.bench_function(
        "9 speeds 600-7000 rpm to steady state (linear stand-in mesh)",
        |b| b.iter(|| sweep(&model, &params, &settings, &|_| {}, &cancel).expect("sweep")),
    );
    group.finish();
}

criterion_group!(benches, reduced_sweep);
criterion_main!(benches);
