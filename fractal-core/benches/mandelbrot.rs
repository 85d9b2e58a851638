//! The Mandelbrot set, 1024 × 1024, full view, 1000 iterations: the plain scalar loop (the
//! reference), the lane kernel without interior shortcuts, and the full fast path, in f64
//! and f32, on one thread and on all threads. Throughput is in pixel-iterations (the sum over
//! pixels of the iterations the plain loop performs), so all cases share one unit.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use fractal_core::{
    Complex, Complex64, Escape, EscapeBuffer, EscapeTime, Mandelbrot, Real, Viewport,
    render_escapes,
};

const SIZE: u32 = 1024;
const MAX: u32 = 1000;

/// Hides the batch kernel: every point goes through `escape_with`, one at a time.
struct Scalar<F>(F);

impl<T: Real, F: EscapeTime<T>> EscapeTime<T> for Scalar<F> {
    fn escape_with(&self, p: Complex<T>, max: u32) -> Escape<T> {
        self.0.escape_with(p, max)
    }
    fn iteration_limit(&self) -> Option<u32> {
        self.0.iteration_limit()
    }
    fn bailout(&self) -> T {
        self.0.bailout()
    }
    fn degree(&self) -> Option<T> {
        self.0.degree()
    }
}

fn view() -> Viewport {
    Viewport::new(Complex64::new(-0.75, 0.0), 2.6, SIZE, SIZE).unwrap()
}

fn pixel_iterations(plain: &Mandelbrot) -> u64 {
    let buf = render_escapes::<f64, _>(&Scalar(*plain), &view()).unwrap();
    buf.as_slice().iter().map(|e| u64::from(e.iterations)).sum()
}

/// Renders the escape buffer on `pool`. The buffer is returned so that criterion drops it
/// outside the timed region (`iter_with_large_drop`): freeing 48 MB is not rendering.
fn run<T: Real, F: EscapeTime<T> + Sync>(f: &F, pool: &rayon::ThreadPool) -> EscapeBuffer<T> {
    pool.install(|| render_escapes::<T, _>(f, &view()).unwrap())
}

fn bench(c: &mut Criterion) {
    let plain = Mandelbrot::new()
        .with_max_iterations(MAX)
        .unwrap()
        .with_interior_checks(false);
    let fast = plain.with_interior_checks(true);
    // Without the derivative (what a smooth-coloured render needs): the scalar loop hides the
    // derivative in its latency shadow, the lanes pay for it in throughput.
    let plain_nd = plain.with_derivative(false);
    let fast_nd = fast.with_derivative(false);
    let all = rayon::current_num_threads();
    let pools: Vec<rayon::ThreadPool> = (0..=all)
        .map(|n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n.max(1))
                .build()
                .unwrap()
        })
        .collect();
    let mut g = c.benchmark_group("mandelbrot_1024_full_view_1000_iter");
    g.sample_size(10);
    g.throughput(Throughput::Elements(pixel_iterations(&plain)));
    macro_rules! case {
        ($name:expr, $t:ty, $f:expr, $threads:expr) => {
            g.bench_function(
                BenchmarkId::new($name, format!("{}/{}t", stringify!($t), $threads)),
                |b| b.iter_with_large_drop(|| run::<$t, _>(&$f, &pools[$threads])),
            );
        };
    }
    case!("scalar_reference", f64, Scalar(plain), 1);
    case!("scalar_reference", f64, Scalar(plain), all);
    case!("lanes", f64, plain, 1);
    case!("lanes", f64, plain, all);
    case!("fast", f64, fast, 1);
    case!("fast", f64, fast, all);
    case!("scalar_reference", f32, Scalar(plain), 1);
    case!("lanes", f32, plain, 1);
    case!("fast", f32, fast, 1);
    case!("fast", f32, fast, all);
    case!("scalar_reference_no_derivative", f64, Scalar(plain_nd), 1);
    case!("lanes_no_derivative", f64, plain_nd, 1);
    case!("fast_no_derivative", f64, fast_nd, 1);
    case!("scalar_reference_no_derivative", f32, Scalar(plain_nd), 1);
    case!("lanes_no_derivative", f32, plain_nd, 1);
    case!("fast_no_derivative", f32, fast_nd, 1);
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
