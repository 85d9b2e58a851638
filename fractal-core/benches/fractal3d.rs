//! Distance estimates of the 3D fractals, f64 and f32: `distance_batch` over 4096 points
//! drawn uniformly in each fractal's bounding ball (throughput in points), and sphere tracing
//! of a 64 × 64 orthographic view to a hit threshold of 10⁻⁴ (throughput in rays).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use fractal_core::{
    DistanceEstimator, JuliaPower, Kifs, Mandelbox, Mandelbulb, QuaternionJulia, Real,
};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

const POINTS: usize = 4096;
const SIDE: u32 = 64;

/// Points uniform in the ball of radius `r`, from a fixed seed.
fn points<T: Real>(r: f64) -> Vec<[T; 3]> {
    let mut rng = Pcg64Mcg::seed_from_u64(1);
    let mut out = Vec::with_capacity(POINTS);
    while out.len() < POINTS {
        let p: [f64; 3] = [
            rng.random_range(-r..r),
            rng.random_range(-r..r),
            rng.random_range(-r..r),
        ];
        if p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= r * r {
            out.push(p.map(T::from_f64));
        }
    }
    out
}

/// Sphere-traces a `SIDE × SIDE` orthographic view along −z of the square of half side `r`,
/// from `z = r + 0.5`; returns the number of hits (so the work is not optimised away).
fn trace<T: Real, D: DistanceEstimator<T>>(d: &D, r: f64) -> u32 {
    let eps = T::from_f64(1e-4);
    let far = T::from_f64(2.0 * r + 1.0);
    let mut hits = 0;
    for i in 0..SIDE {
        for j in 0..SIDE {
            let x = T::from_f64(r * (2.0 * (f64::from(i) + 0.5) / f64::from(SIDE) - 1.0));
            let y = T::from_f64(r * (2.0 * (f64::from(j) + 0.5) / f64::from(SIDE) - 1.0));
            let z0 = T::from_f64(r + 0.5);
            let mut t = T::zero();
            for _ in 0..256 {
                let de = d.distance([x, y, z0 - t]);
                if de < eps {
                    hits += 1;
                    break;
                }
                t = t + de;
                if t > far {
                    break;
                }
            }
        }
    }
    hits
}

fn bench_one<D>(c: &mut Criterion, name: &str, d: D)
where
    D: DistanceEstimator<f32> + DistanceEstimator<f64> + Copy,
{
    let r = DistanceEstimator::<f64>::bounding_radius(&d).unwrap_or(2.0);
    let mut group = c.benchmark_group("distance_batch");
    group.throughput(Throughput::Elements(POINTS as u64));
    let p64 = points::<f64>(r);
    let mut out64 = vec![0.0f64; POINTS];
    group.bench_function(BenchmarkId::new(name, "f64"), |b| {
        b.iter(|| d.distance_batch(&p64, &mut out64));
    });
    let p32 = points::<f32>(r);
    let mut out32 = vec![0.0f32; POINTS];
    group.bench_function(BenchmarkId::new(name, "f32"), |b| {
        b.iter(|| d.distance_batch(&p32, &mut out32));
    });
    group.finish();
    let mut group = c.benchmark_group("sphere_trace_64x64");
    group.throughput(Throughput::Elements(u64::from(SIDE * SIDE)));
    group.bench_function(BenchmarkId::new(name, "f64"), |b| {
        b.iter(|| trace::<f64, D>(&d, r));
    });
    group.bench_function(BenchmarkId::new(name, "f32"), |b| {
        b.iter(|| trace::<f32, D>(&d, r));
    });
    group.finish();
}

fn all(c: &mut Criterion) {
    let julia = QuaternionJulia::default();
    bench_one(c, "julia", julia);
    bench_one(c, "julia_cube", julia.with_power(JuliaPower::Cube));
    bench_one(c, "mandelbulb", Mandelbulb::default());
    bench_one(
        c,
        "mandelbulb_white_nylander",
        Mandelbulb::default().with_strict_derivative(false),
    );
    bench_one(c, "mandelbox", Mandelbox::default());
    bench_one(c, "menger", Kifs::menger_sponge());
    bench_one(c, "sierpinski", Kifs::sierpinski_tetrahedron());
}

criterion_group!(benches, all);
criterion_main!(benches);
