//! The GPU ray marcher against fractal-sdf's renderer on one CPU core, on the same image: a
//! 320 × 240 render of a coloured CSG scene (a smooth union of spheres and a torus, a box
//! minus a sphere, a limited repetition of small spheres, a ground plane) with the default
//! settings (two lights, soft shadows, ambient occlusion, Reinhard tone mapping). The adapter
//! is printed first.
//!
//! ```text
//! cargo bench -p fractal-gpu --bench raymarch
//! ```
//!
//! Without an adapter the GPU case is left out (and says so).

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use fractal_gpu::SceneRenderer;
use fractal_sdf::{
    Camera, IntoNode, RenderSettings, Scene, SdfExt, cuboid, plane, render, sphere, torus,
};
use glam::Vec3;

const WIDTH: u32 = 320;
const HEIGHT: u32 = 240;

fn scene() -> Scene {
    let node = sphere(0.6)
        .colour(Vec3::new(0.9, 0.2, 0.1))
        .translate(Vec3::new(-0.9, 0.0, 0.0))
        .smooth_union(
            torus(0.6, 0.2)
                .colour(Vec3::new(0.2, 0.4, 0.9))
                .translate(Vec3::new(0.2, -0.3, 0.0)),
            0.3,
        )
        .union(
            cuboid(Vec3::splat(0.45))
                .subtract(sphere(0.55))
                .colour(Vec3::new(0.9, 0.8, 0.3))
                .translate(Vec3::new(1.3, 0.0, -0.4)),
        )
        .union(
            sphere(0.15)
                .colour(Vec3::new(0.3, 0.8, 0.4))
                .repeat_limited(Vec3::new(0.5, 0.0, 0.5), [5, 1, 3])
                .translate(Vec3::new(0.0, -0.85, 1.0)),
        )
        .union(plane(Vec3::Y, 1.0).colour(Vec3::splat(0.6)))
        .into_node();
    Scene::new(node).expect("a valid scene")
}

fn raymarch(c: &mut Criterion) {
    let scene = scene();
    let camera = Camera::look_at(
        Vec3::new(1.5, 1.8, 4.5),
        Vec3::new(0.0, -0.2, 0.0),
        Vec3::Y,
        45.0,
    )
    .expect("a valid camera");
    let settings = RenderSettings::default();
    let gpu = common::gpu_kernel(|gpu| SceneRenderer::new(gpu, &scene));
    let one_core = common::one_core();
    let mut group = c.benchmark_group("raymarch-320x240");
    group.sample_size(10);
    group.bench_function("cpu-one-core", |b| {
        b.iter(|| {
            one_core.install(|| {
                render(&scene, &camera, &settings, WIDTH, HEIGHT).expect("the CPU renders")
            })
        });
    });
    if let Some((_, renderer)) = &gpu {
        group.bench_function("gpu", |b| {
            b.iter(|| {
                renderer
                    .render(&camera, &settings, WIDTH, HEIGHT)
                    .expect("the GPU renders")
            });
        });
    }
    group.finish();
}

criterion_group!(benches, raymarch);
criterion_main!(benches);
