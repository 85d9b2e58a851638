//! Density accumulation of the Clifford and Hénon attractors into a 1024 × 1024 histogram on
//! one thread: 16 orbits (one chunk of lanes) × 2²⁰ points, the transient included in the
//! time but not in the count. Throughput is in plotted points per second. The de Jong map
//! (same cost as Clifford) and the Lorenz flow (scalar RK4) are there for comparison, and a
//! scalar loop over `Attractor::step` shows what the lane kernels gain.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use fractal_core::{
    Attractor, AttractorSampling, Clifford, Complex64, DeJong, Henon, Histogram, Lorenz, Viewport,
    attractor_histogram,
};

const SIZE: u32 = 1024;
const ORBITS: u32 = 16;
const POINTS: u64 = 1 << 20;

fn sampling() -> AttractorSampling {
    AttractorSampling::default()
        .with_orbits(ORBITS)
        .unwrap()
        .with_points_per_orbit(POINTS)
        .unwrap()
        .with_transient(1000)
}

/// The plain loop: one orbit at a time through `step`, binned with the same pixel map.
fn scalar<A: Attractor<State = [f64; 2]>>(a: &A, view: &Viewport, n: u64) -> Histogram {
    let map = view.pixel_map();
    let mut h = Histogram::for_view(view);
    let mut s = a.start();
    for _ in 0..n {
        s = a.step(s);
        let [x, y] = a.project(s);
        if let Some(i) = map.index(x, y) {
            h.increment_index(i);
        }
    }
    h
}

/// Accumulates on `pool`; the histogram is returned so that criterion drops it outside the
/// timed region.
fn density<A: Attractor + Sync>(
    a: &A,
    view: &Viewport,
    s: &AttractorSampling,
    pool: &rayon::ThreadPool,
) -> Histogram {
    pool.install(|| attractor_histogram(a, view, s).unwrap())
}

fn bench(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let square = |scale| Viewport::new(Complex64::new(0.0, 0.0), scale, SIZE, SIZE).unwrap();
    let (clifford_view, dejong_view, henon_view) = (square(4.0), square(4.5), square(2.8));
    let s = sampling();
    let n = u64::from(ORBITS) * POINTS;
    let mut g = c.benchmark_group("attractor_density_1024_one_thread");
    g.sample_size(10);
    g.throughput(Throughput::Elements(n));
    g.bench_function("clifford/lanes", |b| {
        b.iter_with_large_drop(|| density(&Clifford::default(), &clifford_view, &s, &pool));
    });
    g.bench_function("dejong/lanes", |b| {
        b.iter_with_large_drop(|| density(&DeJong::default(), &dejong_view, &s, &pool));
    });
    g.bench_function("henon/lanes", |b| {
        b.iter_with_large_drop(|| density(&Henon::default(), &henon_view, &s, &pool));
    });
    g.bench_function("clifford/scalar_step", |b| {
        b.iter_with_large_drop(|| scalar(&Clifford::default(), &clifford_view, n));
    });
    g.bench_function("henon/scalar_step", |b| {
        b.iter_with_large_drop(|| scalar(&Henon::default(), &henon_view, n));
    });
    g.finish();

    let mut g = c.benchmark_group("attractor_density_1024_one_thread_lorenz");
    g.sample_size(10);
    let lorenz = AttractorSampling::default()
        .with_orbits(16)
        .unwrap()
        .with_points_per_orbit(1 << 16)
        .unwrap();
    g.throughput(Throughput::Elements(lorenz.points()));
    let view = Viewport::new(Complex64::new(0.0, 25.0), 60.0, SIZE, SIZE).unwrap();
    g.bench_function("lorenz/rk4", |b| {
        b.iter_with_large_drop(|| density(&Lorenz::default(), &view, &lorenz, &pool));
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
