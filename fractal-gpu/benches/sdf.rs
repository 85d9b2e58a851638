//! A compiled scene on the GPU against fractal-sdf's `distance_batch` on one CPU core, on
//! the same grid: a 128³ grid over [−1.5, 1.5]³ of a CSG scene (a smooth union of a sphere
//! and a rotated torus, minus repeated cubes, twisted), and a 64³ grid of a sphere displaced
//! by four octaves of FBM noise. The adapter is printed first.
//!
//! ```text
//! cargo bench -p fractal-gpu --bench sdf
//! ```
//!
//! Without an adapter the GPU cases are left out (and say so).

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use fractal_gpu::{Grid3, SceneKernel};
use fractal_sdf::{IntoNode, Scene, SdfExt, cuboid, distance_batch, sphere, torus};
use glam::{Quat, Vec3};

/// The cases: a short name, the scene and the grid.
fn cases() -> Vec<(&'static str, Scene, Grid3)> {
    let csg = sphere(1.0)
        .smooth_union(torus(0.9, 0.2).rotate(Quat::from_rotation_x(0.6)), 0.1)
        .subtract(cuboid(Vec3::splat(0.12)).repeat(Vec3::splat(0.5)))
        .twist(0.4)
        .into_node();
    let rock = sphere(1.0).displace_fbm(7, 4, 2.0, 0.1).into_node();
    vec![
        (
            "csg-128",
            Scene::new(csg).expect("a valid scene"),
            Grid3::cube(-1.5, 1.5, 128),
        ),
        (
            "fbm-displaced-64",
            Scene::new(rock).expect("a valid scene"),
            Grid3::cube(-1.5, 1.5, 64),
        ),
    ]
}

fn sdf(c: &mut Criterion) {
    let gpu = common::gpu_kernel(|_| Ok(())).map(|(gpu, ())| gpu);
    let mut group = c.benchmark_group("sdf-grid");
    group.sample_size(10);
    for (name, scene, grid) in cases() {
        let points: Vec<Vec3> = grid.points().into_iter().map(Vec3::from).collect();
        let mut out = vec![0.0f32; points.len()];
        // distance_batch runs on the calling thread: one core.
        group.bench_function(format!("{name}/cpu-f32-one-core"), |b| {
            b.iter(|| distance_batch(&scene, &points, &mut out));
        });
        if let Some(gpu) = &gpu {
            let kernel = SceneKernel::new(gpu, &scene).expect("the scene compiles");
            group.bench_function(format!("{name}/gpu"), |b| {
                b.iter(|| kernel.grid(&grid).expect("evaluates"));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, sdf);
criterion_main!(benches);
