//! The 3D fractal kernel on the GPU against fractal-core's `distance_batch` (f32) on one CPU
//! core, on the same grid: a 64³ grid over [−1.5, 1.5]³ of the default Mandelbulb (power 8,
//! strict derivative) and of a Mandelbox (scale −2, 12 iterations) over [−3, 3]³. The
//! adapter is printed first.
//!
//! ```text
//! cargo bench -p fractal-gpu --bench fractal3d
//! ```
//!
//! Without an adapter the GPU cases are left out (and say so).

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use fractal_core::{DistanceEstimator, Mandelbox, Mandelbulb};
use fractal_gpu::{Fractal3dKernel, GpuDistanceEstimator, Grid3};

fn case<F: GpuDistanceEstimator + Sync>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    fractal: &F,
    grid: &Grid3,
    kernel: Option<&Fractal3dKernel>,
    one_core: &rayon::ThreadPool,
) {
    let points = grid.points();
    let mut out = vec![0.0f32; points.len()];
    group.bench_function(format!("{name}/cpu-f32-one-core"), |b| {
        b.iter(|| {
            one_core
                .install(|| DistanceEstimator::<f32>::distance_batch(fractal, &points, &mut out))
        });
    });
    if let Some(kernel) = kernel {
        group.bench_function(format!("{name}/gpu"), |b| {
            b.iter(|| kernel.distances(fractal, grid).expect("evaluates"));
        });
    }
}

fn fractal3d(c: &mut Criterion) {
    let gpu = common::gpu_kernel(Fractal3dKernel::new);
    let one_core = common::one_core();
    let kernel = gpu.as_ref().map(|(_, k)| k);
    let mut group = c.benchmark_group("fractal3d-64");
    group.sample_size(10);
    let bulb = Mandelbulb::default();
    case(
        &mut group,
        "mandelbulb",
        &bulb,
        &Grid3::cube(-1.5, 1.5, 64),
        kernel,
        &one_core,
    );
    let mandelbox = Mandelbox::new(-2.0, 1.0, 0.5, 1.0).expect("a valid Mandelbox");
    case(
        &mut group,
        "mandelbox",
        &mandelbox,
        &Grid3::cube(-3.0, 3.0, 64),
        kernel,
        &one_core,
    );
    group.finish();
}

criterion_group!(benches, fractal3d);
criterion_main!(benches);
