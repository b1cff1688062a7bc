//! Frame time of the scene renderer at 1280×800 (on whatever adapter wgpu finds; lavapipe on a
//! machine without a GPU): the CPU draw-list build alone, and build + GPU render + readback of a
//! whole frame, for the whole-pair and the mesh-zone views.

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::app::snapshot::trace_cycle;
use gearscope::app::source::SceneSource;
use gearscope::render::{Builder, Camera, Headless, RenderOptions, SceneInput, View};
use gearscope::Params;

fn bench_render(c: &mut Criterion) {
    let source = SceneSource::new(&Params::default()).expect("paper geometry");
    let frame = source.kinematic_frame(3f64.to_radians());
    let trace = trace_cycle(&source, 240);
    let options = RenderOptions::default();
    let size = [1280u32, 800u32];
    let mut builder = Builder::new();
    let mut gpu = match Headless::new() {
        Ok(g) => Some(g),
        Err(e) => {
            eprintln!("SKIPPED GPU part of the render bench: {e}");
            None
        }
    };
    if let Some(g) = &gpu {
        eprintln!(
            "adapter: {} ({:?}), {}× MSAA",
            g.adapter_info.name,
            g.adapter_info.device_type,
            g.sample_count()
        );
    }
    for view in [View::Pair, View::Mesh] {
        let camera = Camera::framing(view, &source.scene, [1280.0, 800.0]);
        let input = SceneInput {
            scene: &source.scene,
            frame: &frame,
            trace: &trace,
            camera: &camera,
            options: &options,
        };
        c.bench_function(&format!("draw list build 1280x800 {view:?}"), |b| {
            b.iter(|| builder.build(&input, size).lines.len())
        });
        if let Some(g) = gpu.as_mut() {
            c.bench_function(
                &format!("frame 1280x800 {view:?} (build + render + readback)"),
                |b| {
                    b.iter(|| {
                        let list = builder.build(&input, size).clone();
                        g.render(&list).expect("render").rgba.len()
                    })
                },
            );
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_render
}
criterion_main!(benches);
