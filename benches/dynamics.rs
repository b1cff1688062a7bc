//! One simulated mesh cycle at 2000 rpm (300 plain RK4 steps of 5 µs, 1200 right-hand-side
//! evaluations: the cost of the right-hand side), with the two stand-in meshes of
//! `dynamics::reference_models`: the eqs 1–6 involute pair, the linear spring on the real contact kinematics (`find_contacts`), and the
//! finite-element compliance model (`FeMesh`, tables from the cache or built once); the FE
//! model again on the tip-relief preset's modified flanks (issue 12: modifications may add
//! < 10 %); the contact events of one and of ten mesh cycles of a steady run's history, at the
//! run's own step, located afterwards (issue 12: < 5 % of such a cycle; a run computes them
//! only when asked, so without `--events` they cost nothing); and
//! ten mesh cycles stepped as a run steps them (its default step and per-step checks): what a
//! cycle of a run costs (issue 13).

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::analysis::events::{locate_events, EventSettings};
use gearscope::analysis::static_mesh::{static_equilibrium, StaticSettings};
use gearscope::compliance::MeshForceModel;
use gearscope::dynamics::reference_models::{ContactLimits, InvoluteLinearMesh, LinearMesh};
use gearscope::dynamics::{DynamicsOptions, GearTrain, InputDrive, Rk4};
use gearscope::geometry::modification::{Relief, ReliefShape};
use gearscope::Params;
use std::f64::consts::TAU;

/// The train, its start state and the step of one mesh cycle at 2000 rpm in 300 steps.
fn setup<'a>(
    model: &'a dyn MeshForceModel,
    params: &Params,
) -> (GearTrain<'a>, gearscope::dynamics::State, f64, usize) {
    let speed = 2000.0 * TAU / 60.0;
    let st = static_equilibrium(model, params, -TAU / 40.0, &StaticSettings::default(), None)
        .expect("static start");
    let y0 = st.to_state(params, speed);
    let options = DynamicsOptions {
        input: InputDrive::ConstantSpeed { speed_rad_s: speed },
        ..DynamicsOptions::default()
    };
    let train = GearTrain::new(model, params, options).expect("train");
    let steps = 300;
    (train, y0, TAU / (speed * 20.0) / steps as f64, steps)
}

/// Locating the events of `cycles` mesh cycles of a run's history at 2000 rpm (the work
/// `run --events` adds: the steady run's recorded cycles at its own step, 100 per cycle; each
/// call also builds its own train and kinematics once, which a run of many cycles amortises).
fn bench_events(
    c: &mut Criterion,
    name: &str,
    model: &dyn MeshForceModel,
    params: &Params,
    cycles: usize,
) {
    use gearscope::analysis::steady_state::{steady_state, RunSettings};
    let settings = RunSettings {
        output_cycles: cycles,
        ..RunSettings::default()
    };
    let run = steady_state(model, params, &settings).expect("run");
    let options = settings.dynamics_options(run.requested_pinion_speed);
    let history = &run.history;
    let n = locate_events(model, params, options, history, &EventSettings::default())
        .expect("events")
        .len();
    assert!(n >= 2 * cycles, "{n} events in {cycles} mesh cycles");
    c.bench_function(name, |b| {
        b.iter(|| locate_events(model, params, options, history, &EventSettings::default()))
    });
}

/// The paper set with the tip-relief preset's linear relief (15 µm over 7.7 mm) on both gears.
fn tip_relieved() -> Params {
    let mut p = Params::default();
    for m in [&mut p.pinion.modification, &mut p.gear.modification] {
        m.tip_relief = Relief {
            amount: 15e-6,
            roll_length: 7.7e-3,
            shape: ReliefShape::Linear,
        };
    }
    p
}

fn bench_model(c: &mut Criterion, name: &str, model: &dyn MeshForceModel, params: &Params) {
    let (mut train, y0, dt, steps) = setup(model, params);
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
    let relieved = tip_relieved();
    let fe_relieved = gearscope::compliance::FeMesh::new(
        &relieved,
        &gearscope::compliance::ComplianceSettings::default(),
    )
    .expect("FE model");
    bench_model(
        c,
        "mesh cycle at 2000 rpm, FE model, tip relief on both gears",
        &fe_relieved,
        &relieved,
    );
    bench_events(
        c,
        "events of a run's one recorded mesh cycle at 2000 rpm, FE model, tip relief",
        &fe_relieved,
        &relieved,
        1,
    );
    bench_events(
        c,
        "events of a run's ten recorded mesh cycles at 2000 rpm, FE model, tip relief",
        &fe_relieved,
        &relieved,
        10,
    );
}

/// Ten mesh cycles at 2000 rpm as a run steps them (`integrate_cycles`: the run's default time
/// step, its steps stopping at the force switches, and its per-step checks), FE model, from the
/// run's start state, for the ideal pair and the tip-relief preset, and the tip-relief preset
/// alternating with the ideal pair (it prints the ratio of their times); one cycle is a tenth
/// of the figure.
fn run_stepping(c: &mut Criterion) {
    use gearscope::analysis::steady_state::{integrate_cycles, start_state, RunSettings};
    let params = Params::default();
    let fe = gearscope::compliance::FeMesh::new(
        &params,
        &gearscope::compliance::ComplianceSettings::default(),
    )
    .expect("FE model");
    let settings = RunSettings::default();
    let y0_ideal = start_state(&fe, &params, &settings, settings.rpm * TAU / 60.0).expect("start");
    c.bench_function(
        "ten mesh cycles at 2000 rpm, FE model, the run's stepping",
        |b| b.iter(|| integrate_cycles(&fe, &params, &settings, y0_ideal, 10).expect("cycles")),
    );
    let relieved = tip_relieved();
    let fe_relieved = gearscope::compliance::FeMesh::new(
        &relieved,
        &gearscope::compliance::ComplianceSettings::default(),
    )
    .expect("FE model");
    let y0 = start_state(
        &fe_relieved,
        &relieved,
        &settings,
        settings.rpm * TAU / 60.0,
    )
    .expect("start");
    c.bench_function(
        "ten mesh cycles at 2000 rpm, FE model, tip relief, the run's stepping",
        |b| {
            b.iter(|| integrate_cycles(&fe_relieved, &relieved, &settings, y0, 10).expect("cycles"))
        },
    );
    // The relieved run's cost relative to the ideal one's, each iteration running both in
    // turn: on a machine whose speed drifts by tens of percent between benches (this
    // project's 2-core machine), the ratio of the two benches above is not the ratio of the
    // costs. The figure is the relieved run's time; the ratio is printed after it.
    let totals = std::cell::Cell::new((0.0f64, 0.0f64));
    c.bench_function(
        "ten mesh cycles, tip relief, alternating with the ideal pair, the run's stepping",
        |b| {
            b.iter_custom(|iters| {
                let (mut ideal, mut relief) = (0.0, 0.0);
                for _ in 0..iters {
                    let t = std::time::Instant::now();
                    std::hint::black_box(
                        integrate_cycles(&fe, &params, &settings, y0_ideal, 10).expect("cycles"),
                    );
                    ideal += t.elapsed().as_secs_f64();
                    let t = std::time::Instant::now();
                    std::hint::black_box(
                        integrate_cycles(&fe_relieved, &relieved, &settings, y0, 10)
                            .expect("cycles"),
                    );
                    relief += t.elapsed().as_secs_f64();
                }
                let (a, b) = totals.get();
                totals.set((a + ideal, b + relief));
                std::time::Duration::from_secs_f64(relief)
            })
        },
    );
    let (ideal, relief) = totals.get();
    if ideal > 0.0 {
        eprintln!(
            "tip relief / ideal pair, the run's stepping, alternating: {:.3}",
            relief / ideal
        );
    }
}

criterion_group!(benches, one_mesh_cycle, run_stepping);
criterion_main!(benches);
