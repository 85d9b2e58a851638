//! The noise kernel on the GPU against fractal-noise on one CPU core, on the same grids: a
//! 1024 × 1024 fill of six octaves of simplex FBM (2D) and a 128³ fill of four octaves of
//! ridged Perlin (3D). The adapter is printed first, and for each grid the largest
//! |GPU − CPU| of the values the two produce (they are the same fill, within fractal-gpu's
//! 10⁻⁵).
//!
//! ```text
//! cargo bench -p fractal-gpu --bench noise
//! ```
//!
//! The CPU side is [`NoiseExt::fill_grid`], fractal-noise's single-threaded fill (with the
//! SIMD level it detects). Without an adapter the GPU cases are left out (and say so).

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use fractal_gpu::{GpuNoise, NoiseKernel};
use fractal_noise::{Fbm, Grid, Noise, NoiseExt, Octaves, Perlin, Ridged, Simplex};

/// The largest |GPU − CPU| over `grid` (NaN when they disagree on a NaN), printed.
fn agreement<N: GpuNoise<D> + Noise<D>, const D: usize>(
    name: &str,
    kernel: &NoiseKernel,
    noise: &N,
    grid: &Grid<D>,
) {
    let gpu = kernel.fill_grid(noise, grid).expect("the GPU fills");
    let cpu = noise.fill_grid(grid);
    let worst = gpu
        .iter()
        .zip(&cpu)
        .map(|(g, c)| (f64::from(*g) - f64::from(*c)).abs())
        .fold(0.0f64, |w, d| if d.is_nan() || d > w { d } else { w });
    eprintln!(
        "{name}: max |GPU − CPU| = {worst:.3e} over {} values",
        cpu.len()
    );
}

fn noise(c: &mut Criterion) {
    let gpu = common::gpu_kernel(NoiseKernel::new);

    let fbm = Fbm::new(
        Simplex::new(7),
        Octaves::new(6)
            .expect("valid")
            .with_frequency(1.0 / 128.0)
            .expect("valid"),
    );
    let plane = Grid::new([0.5, 0.5], [1.0, 1.0], [1024, 1024]).expect("a valid grid");
    let ridged = Ridged::new(
        Perlin::new(11),
        Octaves::new(4)
            .expect("valid")
            .with_frequency(1.0 / 32.0)
            .expect("valid"),
    );
    let volume = Grid::new([0.5; 3], [1.0; 3], [128; 3]).expect("a valid grid");

    if let Some((_, kernel)) = &gpu {
        agreement("fbm-simplex-6-1024²", kernel, &fbm, &plane);
        agreement("ridged-perlin-4-128³", kernel, &ridged, &volume);
    }

    let mut group = c.benchmark_group("noise");
    group.sample_size(10);
    group.bench_function("fbm-simplex-6-1024²/cpu-one-core", |b| {
        b.iter(|| fbm.fill_grid(&plane));
    });
    if let Some((_, kernel)) = &gpu {
        group.bench_function("fbm-simplex-6-1024²/gpu", |b| {
            b.iter(|| kernel.fill_grid(&fbm, &plane).expect("fills"));
        });
    }
    group.bench_function("ridged-perlin-4-128³/cpu-one-core", |b| {
        b.iter(|| ridged.fill_grid(&volume));
    });
    if let Some((_, kernel)) = &gpu {
        group.bench_function("ridged-perlin-4-128³/gpu", |b| {
            b.iter(|| kernel.fill_grid(&ridged, &volume).expect("fills"));
        });
    }
    group.finish();
}

criterion_group!(benches, noise);
criterion_main!(benches);
