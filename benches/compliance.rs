//! Hot paths of the compliance module: one gear's FE table build, the contact-force solve of
//! eqs 30–31 for 1, 2 and 3 contacts, and `FeMesh::loaded_contacts` (search + solve) as the
//! dynamics calls it at every Runge–Kutta stage.

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::compliance::flexibility_table::build_table;
use gearscope::compliance::hertz::HertzMaterial;
use gearscope::compliance::solve::{
    solve_contact_forces, ForceSolveSettings, NearContactLaw, MAX_CONTACTS,
};
use gearscope::compliance::{ComplianceSettings, FeMesh, MeshForceModel};
use gearscope::contact::BearingDeflection;
use gearscope::geometry::{GearPair, ToothProfile};
use gearscope::Params;
use std::hint::black_box;

fn fe_build(c: &mut Criterion) {
    let params = Params::default();
    let pair = GearPair::new(&params);
    let profile = ToothProfile::new(&pair.pinion).expect("paper profile");
    let settings = ComplianceSettings {
        use_cache: false,
        ..ComplianceSettings::default()
    };
    let mut g = c.benchmark_group("fe_build");
    g.sample_size(10);
    g.bench_function("one_gear_table", |b| {
        b.iter(|| {
            build_table(
                &profile,
                &params.material,
                pair.face_width,
                params.pinion.shaft_radius,
                &settings,
            )
            .expect("table")
        })
    });
    g.finish();
}

fn force_solve(c: &mut Criterion) {
    let law = NearContactLaw {
        radius: 8.5e-3,
        depth_pinion: 0.5e-3,
        depth_gear: 0.5e-3,
        face_width: 0.025,
        material: HertzMaterial::new(&Params::default().material),
    };
    let a = [
        [3.0e-9, 0.7e-9, 0.5e-9],
        [0.7e-9, 2.6e-9, 0.7e-9],
        [0.5e-9, 0.7e-9, 3.2e-9],
    ];
    let mut flex = [[0.0; MAX_CONTACTS]; MAX_CONTACTS];
    for i in 0..3 {
        for j in 0..3 {
            flex[i][j] = a[i][j];
        }
    }
    let settings = ForceSolveSettings::default();
    let overlap = [50e-6, 47e-6, 20e-6];
    let laws = [law; 3];
    for k in 1..=3 {
        c.bench_function(&format!("contact_force_solve_{k}"), |b| {
            let mut f = [0.0; 3];
            b.iter(|| {
                solve_contact_forces(
                    black_box(&overlap[..k]),
                    &flex,
                    &laws[..k],
                    &settings,
                    &mut f[..k],
                )
                .expect("solve")
            })
        });
    }
}

fn loaded_contacts(c: &mut Criterion) {
    let params = Params::default();
    let model = FeMesh::new(&params, &ComplianceSettings::default()).expect("model");
    let kin = model.kinematics();
    // One double-contact and one single-contact position, each with a 50 µm lag.
    let lag = 50e-6 / kin.pair().gear.base_radius;
    let mut out = Vec::with_capacity(8);
    for (name, gamma_p) in [("double", -6f64.to_radians()), ("single", 0.0)] {
        let gamma_g = kin.rigid_gear_angle(gamma_p) - lag;
        c.bench_function(&format!("fe_mesh_loaded_contacts_{name}"), |b| {
            b.iter(|| {
                model
                    .loaded_contacts(
                        black_box(gamma_p),
                        gamma_g,
                        &BearingDeflection::default(),
                        &mut out,
                    )
                    .expect("contacts")
            })
        });
    }
}

criterion_group!(benches, fe_build, force_solve, loaded_contacts);
criterion_main!(benches);
