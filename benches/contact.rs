//! Hot paths of the geometry and contact layer: one contact search (called at every Runge–Kutta
//! stage of the dynamics), the back-flank check, and building the outlines.

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::contact::{back_flank_clearance, find_contacts, BearingDeflection, MeshKinematics};
use gearscope::geometry::GearPair;
use gearscope::Params;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let pair = GearPair::new(&Params::default());
    let kin = MeshKinematics::new(&pair).expect("paper set");
    let d = BearingDeflection {
        pinion_x: 2e-6,
        pinion_y: -3e-6,
        gear_x: 1e-6,
        gear_y: 4e-6,
    };
    let mut out = Vec::with_capacity(8);
    let mut i = 0u32;
    c.bench_function("find_contacts (paper set, loaded, sweeping Γ_p)", |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let gamma_p = f64::from(i % 1000) * 1e-3;
            find_contacts(
                &kin,
                black_box(gamma_p),
                black_box(gamma_p - 1e-4),
                &d,
                1e-5,
                &mut out,
            );
            black_box(out.len())
        })
    });
    c.bench_function("back_flank_clearance", |b| {
        b.iter(|| back_flank_clearance(&kin, black_box(0.1), black_box(0.0999), &d))
    });
    c.bench_function("MeshKinematics::new (both profiles)", |b| {
        b.iter(|| MeshKinematics::new(black_box(&pair)))
    });
    c.bench_function("gear_outline at 0.1 mm", |b| {
        b.iter(|| kin.pinion_profile().gear_outline(black_box(1e-4)).len())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
