//! The escape-time kernel on the GPU against fractal-core on one CPU core, on the same
//! image: a 512 × 512 full view of the Mandelbrot set (256 iterations, smooth colouring) and
//! the seahorse valley with distance shading (1000 iterations). The adapter is printed first.
//!
//! ```text
//! cargo bench -p fractal-gpu --bench escape
//! ```
//!
//! Without an adapter the GPU cases are left out (and say so).

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use fractal_core::{Colouring, Complex64, Mandelbrot, Palette, Viewport, render_rgba};
use fractal_gpu::EscapeKernel;

/// The cases: a short name, the fractal, the view and the colouring.
fn cases() -> Vec<(&'static str, Mandelbrot, Viewport, Colouring)> {
    let full = Viewport::new(Complex64::new(-0.75, 0.0), 2.6, 512, 512).expect("a valid view");
    let seahorse = Viewport::from_zoom(
        Complex64::new(-0.743_643_887, 0.131_825_904),
        600.0,
        512,
        512,
    )
    .expect("a valid view");
    vec![
        (
            "full-256",
            Mandelbrot::new().with_max_iterations(256).expect("valid"),
            full,
            Colouring::default(),
        ),
        (
            "seahorse-1000",
            Mandelbrot::new().with_max_iterations(1000).expect("valid"),
            seahorse,
            Colouring::distance(Palette::named("ocean").expect("a palette"), 1.0),
        ),
    ]
}

fn escape(c: &mut Criterion) {
    let gpu = common::gpu_kernel(EscapeKernel::new);
    let one_core = common::one_core();
    let mut group = c.benchmark_group("escape-512");
    group.sample_size(10);
    for (name, m, view, colouring) in cases() {
        group.bench_function(format!("{name}/cpu-f32-one-core"), |b| {
            b.iter(|| {
                one_core.install(|| render_rgba::<f32, _>(&m, &view, &colouring).expect("renders"))
            });
        });
        if let Some((_, kernel)) = &gpu {
            group.bench_function(format!("{name}/gpu"), |b| {
                b.iter(|| kernel.rgba(&m, &view, &colouring).expect("renders"));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, escape);
criterion_main!(benches);
