//! The density kernels on the GPU against the CPU crates on one core, on the same histogram:
//! a 256 × 256 Buddhabrot (2¹⁸ uniform samples, iterations 1 to 500), the Clifford
//! attractor (4096 orbits of 1024 points after 1000 transient steps) and Barnsley's fern
//! (2²² chaos-game points), both 512 × 512. The adapter is printed first.
//!
//! ```text
//! cargo bench -p fractal-gpu --bench density
//! ```
//!
//! Without an adapter the GPU cases are left out (and say so).

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use fractal_core::{
    AttractorSampling, Buddhabrot, Clifford, Complex64, Viewport, attractor_histogram,
};
use fractal_gpu::DensityKernel;
use fractal_lsys::{ChaosSettings, Preset2};

fn density(c: &mut Criterion) {
    let gpu = common::gpu_kernel(DensityKernel::new).map(|(_, kernel)| kernel);
    let one_core = common::one_core();
    let mut group = c.benchmark_group("density");
    group.sample_size(10);

    let view = Viewport::new(Complex64::new(-0.4, 0.0), 3.6, 256, 256).expect("a valid view");
    let buddhabrot = Buddhabrot::new(view)
        .with_samples(1 << 18)
        .and_then(|b| b.with_iterations(1, 500))
        .expect("valid parameters");
    group.bench_function("buddhabrot-256/cpu-one-core", |b| {
        b.iter(|| one_core.install(|| buddhabrot.density()));
    });
    if let Some(kernel) = &gpu {
        group.bench_function("buddhabrot-256/gpu", |b| {
            b.iter(|| kernel.buddhabrot(&buddhabrot).expect("renders"));
        });
    }

    let view = Viewport::new(Complex64::new(-0.2, 0.0), 4.2, 512, 512).expect("a valid view");
    let sampling = AttractorSampling::default()
        .with_orbits(4096)
        .and_then(|s| s.with_points_per_orbit(1024))
        .expect("valid sampling");
    let clifford = Clifford::default();
    group.bench_function("clifford-512/cpu-one-core", |b| {
        b.iter(|| {
            one_core.install(|| attractor_histogram(&clifford, &view, &sampling).expect("renders"))
        });
    });
    if let Some(kernel) = &gpu {
        group.bench_function("clifford-512/gpu", |b| {
            b.iter(|| {
                kernel
                    .attractor(&clifford, &view, &sampling)
                    .expect("renders")
            });
        });
    }

    let fern = Preset2::Fern.ifs();
    let view = Viewport::new(Complex64::new(0.25, 5.0), 10.5, 512, 512).expect("a valid view");
    let settings = ChaosSettings::new(1 << 22).with_seed(1);
    group.bench_function("fern-512/cpu-one-core", |b| {
        b.iter(|| one_core.install(|| fern.histogram(&settings, &view).expect("renders")));
    });
    if let Some(kernel) = &gpu {
        group.bench_function("fern-512/gpu", |b| {
            b.iter(|| kernel.chaos_game(&fern, &settings, &view).expect("renders"));
        });
    }
    group.finish();
}

criterion_group!(benches, density);
criterion_main!(benches);
