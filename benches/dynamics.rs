//! One simulated mesh cycle at 2000 rpm (300 RK4 steps of 5 µs, 1200 right-hand-side
//! evaluations), with the two stand-in meshes of `dynamics::reference_models`: the eqs 1–6
//! involute pair, the linear spring on the real contact kinematics (`find_contacts`), and the
//! finite-element compliance model (`FeMesh`, tables from the cache or built once).

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::analysis::static_mesh::{static_equilibrium, StaticSettings};
use gearscope::compliance::MeshForceModel;
use gearscope::dynamics::reference_models::{ContactLimits, InvoluteLinearMesh, LinearMesh};
use gearscope::dynamics::{DynamicsOptions, GearTrain, InputDrive, Rk4};
use gearscope::Params;
use std::f64::consts::TAU;

fn bench_model(c: &mut Criterion, name: &str, model: &dyn MeshForceModel, params: &Params) {
    let speed = 2000.0 * TAU / 60.0;
    let st = static_equilibrium(model, params, -TAU / 40.0, &StaticSettings::default(), None)
        .expect("static start");
    let y0 = st.to_state(params, speed);
    let options = DynamicsOptions {
        input: InputDrive::ConstantSpeed { speed_rad_s: speed },
        ..DynamicsOptions::default()
    };
    let mut train = GearTrain::new(model, params, options).expect("train");
    let steps = 300;
    let dt = TAU / (speed * 20.0) / steps as f64;
    let mut rk = Rk4::new();
    c.bench_function(name, |b| {
        b.iter(|| {
            let mut y = y0;
            for i in 0..steps {
                rk.step(&mut train, i as f64 * dt, dt, &mut y)
                    .expect("step");
            }
            y
        })
    });
}

fn one_mesh_cycle(c: &mut Criterion) {
    let params = Params::default();
    let mut involute = InvoluteLinearMesh::new(&params, 2.0e8, ContactLimits::SharpTips);
    involute.tip_ramp = 0.5e-3;
    bench_model(
        c,
        "mesh cycle at 2000 rpm, eqs 1-6 involute pair",
        &involute,
        &params,
    );
    let linear = LinearMesh::new(&params, 2.0e8).expect("kinematics");
    bench_model(
        c,
        "mesh cycle at 2000 rpm, linear spring on find_contacts",
        &linear,
        &params,
    );
    let fe = gearscope::compliance::FeMesh::new(
        &params,
        &gearscope::compliance::ComplianceSettings::default(),
    )
    .expect("FE model");
    bench_model(c, "mesh cycle at 2000 rpm, FE model", &fe, &params);
}

criterion_group!(benches, one_mesh_cycle);
criterion_main!(benches);
