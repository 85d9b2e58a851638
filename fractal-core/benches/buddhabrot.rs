//! The Buddhabrot family: (1) orbit iterations per second, uniform sampling of the full view
//! on one thread; (2) Metropolis against uniform sampling in a window 0.05 wide: contributing
//! orbits per second of each, and the ratio; (3) histogram accumulation on one and on two
//! threads. Thread pools are built once, outside the timed closures.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use fractal_core::{Buddhabrot, Complex64, Metropolis, Sampling, Viewport};

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// The full view, 512 × 512, 1000 iterations, `samples` samples.
fn full_view(samples: u64) -> Buddhabrot {
    let view = Viewport::new(Complex64::new(-0.5, 0.0), 4.0, 512, 512).unwrap();
    Buddhabrot::new(view)
        .with_samples(samples)
        .unwrap()
        .with_iterations(1, 1000)
        .unwrap()
}

fn iterations(c: &mut Criterion) {
    let one = pool(1);
    let b = full_view(1 << 18);
    let stats = one.install(|| b.density()).stats;
    println!(
        "full view: {} samples, {} iterations ({:.1} per sample), {} points",
        stats.samples,
        stats.iterations,
        stats.iterations as f64 / stats.samples as f64,
        stats.points
    );
    let mut g = c.benchmark_group("buddhabrot_orbit_iterations");
    g.sample_size(10);
    g.throughput(Throughput::Elements(stats.iterations));
    g.bench_function("uniform_full_view_1000/1t", |bench| {
        bench.iter_with_large_drop(|| one.install(|| b.density()));
    });
    g.finish();
}

/// Median time in seconds of a finished criterion benchmark, read from its report.
fn median_seconds(group: &str, id: &str) -> Option<f64> {
    let dir = std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| "target".into());
    let path = format!("{dir}/criterion/{group}/{id}/new/estimates.json");
    let json = std::fs::read_to_string(path).ok()?;
    let at = json.find("\"median\"")?;
    let rest = &json[at..];
    let p = rest.find("\"point_estimate\":")? + "\"point_estimate\":".len();
    let end = rest[p..].find([',', '}'])?;
    rest[p..p + end]
        .trim()
        .parse::<f64>()
        .ok()
        .map(|ns| ns * 1e-9)
}

fn metropolis_vs_uniform(c: &mut Criterion) {
    let one = pool(1);
    let view = Viewport::new(Complex64::new(-1.4, 0.0), 0.05, 64, 64).unwrap();
    let base = Buddhabrot::new(view).with_iterations(1, 1000).unwrap();
    let uniform = base.with_samples(4_000_000).unwrap();
    let mh = base
        .with_samples(200_000)
        .unwrap()
        .with_sampling(Sampling::Metropolis(Metropolis::new()));
    let group = "buddhabrot_window_0.05_contributing_orbits";
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    let mut per_sample = [0.0; 2];
    let mut counts = [0u64; 2];
    for (i, (name, b)) in [("uniform", uniform), ("metropolis", mh)]
        .into_iter()
        .enumerate()
    {
        let stats = one.install(|| b.density()).stats;
        per_sample[i] = stats.contributing_fraction();
        counts[i] = stats.contributing;
        g.throughput(Throughput::Elements(stats.contributing));
        g.bench_function(BenchmarkId::new(name, "1t"), |bench| {
            bench.iter_with_large_drop(|| one.install(|| b.density()));
        });
    }
    g.finish();
    println!(
        "contributing orbits per sample: uniform {:.2e}, metropolis {:.3}: {:.0}x",
        per_sample[0],
        per_sample[1],
        per_sample[1] / per_sample[0]
    );
    if let (Some(tu), Some(tm)) = (
        median_seconds(group, "uniform/1t"),
        median_seconds(group, "metropolis/1t"),
    ) {
        let (ru, rm) = (counts[0] as f64 / tu, counts[1] as f64 / tm);
        println!(
            "contributing orbits per second (medians): uniform {ru:.0}, metropolis {rm:.0}: \
             metropolis finds {:.0}x more",
            rm / ru
        );
    }
}

fn threads(c: &mut Criterion) {
    let pools = [pool(1), pool(2)];
    // 2^20 samples: 64 chunks, so that two threads share them evenly.
    let b = full_view(1 << 20);
    let mut g = c.benchmark_group("buddhabrot_accumulation_threads");
    g.sample_size(10);
    g.throughput(Throughput::Elements(b.samples()));
    for (i, p) in pools.iter().enumerate() {
        g.bench_function(
            BenchmarkId::new("uniform_full_view_1000", format!("{}t", i + 1)),
            |bench| {
                bench.iter_with_large_drop(|| p.install(|| b.density()));
            },
        );
    }
    g.finish();
    let dir = "buddhabrot_accumulation_threads/uniform_full_view_1000";
    if let (Some(t1), Some(t2)) = (median_seconds(dir, "1t"), median_seconds(dir, "2t")) {
        println!("two threads vs one (medians): {:.2}x", t1 / t2);
    }
}

criterion_group!(benches, iterations, metropolis_vs_uniform, threads);
criterion_main!(benches);
