//! One simulated mesh cycle at 2000 rpm (300 RK4 steps of 5 µs, 1200 right-hand-side
//! evaluations), with the linear involute stand-in mesh (`dynamics::reference_models`); the
//! finite-element model's cost per evaluation adds to this.

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::analysis::static_mesh::{static_equilibrium, StaticSettings};
use gearscope::dynamics::reference_models::{ContactLimits, InvoluteLinearMesh};
use gearscope::dynamics::{DynamicsOptions, GearTrain, InputDrive, Rk4};
use gearscope::Params;
use std::f64::consts::TAU;

fn one_mesh_cycle(c: &mut Criterion) {
    let params = Params::default();
    let mut model = InvoluteLinearMesh::new(&params, 2.0e8, ContactLimits::SharpTips);
    model.tip_ramp = 0.5e-3;
    let speed = 2000.0 * TAU / 60.0;
    let st = static_equilibrium(
        &model,
        &params,
        -TAU / 40.0,
        &StaticSettings::default(),
        None,
    )
    .expect("static start");
    let y0 = st.to_state(&params, speed);
    let options = DynamicsOptions {
        input: InputDrive::ConstantSpeed { speed_rad_s: speed },
        ..DynamicsOptions::default()
    };
    let mut train = GearTrain::new(&model, &params, options).expect("train");
    let steps = 300;
    let dt = TAU / (speed * 20.0) / steps as f64;
    let mut rk = Rk4::new();
    c.bench_function("mesh cycle at 2000 rpm (linear stand-in mesh)", |b| {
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

criterion_group!(benches, one_mesh_cycle);
criterion_main!(benches);
