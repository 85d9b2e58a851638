//! The Buddhabrot family: thread determinism, the conjugation symmetry, the bounded orbits'
//! disc, the iteration filter, Metropolis against uniform sampling, golden checksums and the
//! errors for bad input.

use std::sync::atomic::{AtomicU64, Ordering};

use fractal_core::{
    BUDDHABROT_CHUNK, Buddhabrot, Complex64, Error, Histogram, Metropolis, Nebulabrot, Orbits,
    Palette, Sampling, ToneMap, Viewport,
};

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// FNV-1a, 64 bit, over the little-endian bytes of the counts.
fn fnv1a(counts: &[u32]) -> u64 {
    counts
        .iter()
        .flat_map(|c| c.to_le_bytes())
        .fold(0xcbf2_9ce4_8422_2325, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        })
}

fn metropolis(chain: u32) -> Sampling {
    Sampling::Metropolis(Metropolis::new().with_chain_length(chain).unwrap())
}

/// The escape count of `c` by the textbook loop: the smallest `n ≥ 1` with `|z_n| > 2`, or
/// `None` within `max` steps.
fn reference_escape(c: Complex64, max: u32) -> Option<u32> {
    let mut z = Complex64::new(0.0, 0.0);
    for n in 1..=max {
        z = z * z + c;
        if z.norm_sqr() > 4.0 {
            return Some(n);
        }
    }
    None
}

#[test]
fn same_densities_on_one_two_and_three_threads() {
    let view = Viewport::new(c(-0.5, 0.1), 3.0, 40, 30).unwrap();
    let base = Buddhabrot::new(view)
        .with_samples(5 * BUDDHABROT_CHUNK + 123)
        .unwrap()
        .with_iterations(2, 300)
        .unwrap()
        .with_seed(42);
    let zoomed = base
        .with_view(Viewport::new(c(-1.4, 0.0), 0.1, 16, 16).unwrap())
        .with_samples(20_000)
        .unwrap()
        .with_sampling(metropolis(1000));
    let anti = base
        .with_orbits(Orbits::Bounded)
        .with_samples(30_000)
        .unwrap();
    let nebula = Nebulabrot::new(base.with_samples(30_000).unwrap())
        .unwrap()
        .with_limits([300, 60, 10])
        .unwrap();
    let nebula_mh = nebula.with_base(zoomed).unwrap();
    let render = |threads| {
        pool(threads).install(|| {
            (
                base.density(),
                zoomed.density(),
                anti.density(),
                nebula.density(),
                nebula_mh.density(),
            )
        })
    };
    let one = render(1);
    assert!(one.0.stats.contributing > 0 && one.1.stats.contributing > 0);
    assert!(one.2.stats.contributing > 0 && one.4.stats.contributing > 0);
    assert_eq!(one, render(2));
    assert_eq!(one, render(3));
}

/// The Buddhabrot is symmetric under complex conjugation: the orbit of `c̄` is the conjugate
/// of the orbit of `c`, and the sampling square `[−2, 2]²` is symmetric about the real axis.
/// So in a view centred on the real axis (an even number of rows, whose mirror image maps
/// row `y` onto row `h − 1 − y` exactly), the expected counts of mirrored bins are equal.
///
/// Tolerance: for independent Poisson counts `a`, `b` with equal means, `(a − b)² / (a + b)`
/// has mean about 1. An orbit can visit one bin more than once, which makes the counts
/// compound Poisson and raises that mean to `E[k²]/E[k]` for `k` visits per orbit and bin;
/// with bins 0.1 wide and 200 iterations, repeated visits are rare. The test takes the mean
/// over all mirrored pairs and asserts it below 2; as a control, the same statistic in a view
/// shifted off the axis by half a bin (so the pairs are no longer mirror images) is far above.
#[test]
fn buddhabrot_is_symmetric_under_conjugation() {
    let mean_chi2 = |view: Viewport| {
        let d = Buddhabrot::new(view)
            .with_samples(1_000_000)
            .unwrap()
            .with_iterations(1, 200)
            .unwrap()
            .with_seed(7)
            .density();
        let h = &d.histogram;
        let (w, ht) = (h.width(), h.height());
        let (mut sum, mut pairs) = (0.0, 0u32);
        for y in 0..ht / 2 {
            for x in 0..w {
                let a = f64::from(h.get(x, y).unwrap());
                let b = f64::from(h.get(x, ht - 1 - y).unwrap());
                if a + b > 0.0 {
                    sum += (a - b) * (a - b) / (a + b);
                    pairs += 1;
                }
            }
        }
        (sum / f64::from(pairs), d.histogram.total())
    };
    let (on_axis, total) = mean_chi2(Viewport::new(c(-0.4, 0.0), 3.2, 32, 32).unwrap());
    assert!(total > 1_000_000, "only {total} counts");
    println!("symmetry: mean (a-b)^2/(a+b) = {on_axis:.3} over {total} counts");
    assert!(on_axis < 2.0, "mean (a-b)^2/(a+b) = {on_axis}");
    // Control: off the axis by 0.05 (half a bin) the mirror pairs differ far beyond noise.
    let (off_axis, _) = mean_chi2(Viewport::new(c(-0.4, 0.05), 3.2, 32, 32).unwrap());
    println!("symmetry control: off the axis {off_axis:.3}");
    assert!(off_axis > 10.0 * on_axis, "{off_axis} vs {on_axis}");
}

/// Bounded orbits satisfy `|z_k| ≤ 2` for every recorded `k ≤ max` (that is what the
/// escape test checks), so with radius 2 no count lies in a bin wholly outside the disc.
/// The view `[−3, 3]²` holds the disc, so every recorded orbit puts all its `max` points in
/// the view: the total is exactly `max ×` the orbits recorded.
#[test]
fn anti_buddhabrot_orbits_stay_in_the_disc() {
    let view = Viewport::new(c(0.0, 0.0), 6.0, 60, 60).unwrap();
    let max = 100;
    let anti = Buddhabrot::new(view)
        .with_orbits(Orbits::Bounded)
        .with_samples(100_000)
        .unwrap()
        .with_max_iterations(max)
        .unwrap();
    let outside_disc = |h: &Histogram| {
        let mut n = 0;
        for y in 0..60 {
            for x in 0..60 {
                // The bin's square in the plane (0.1 wide) and its point nearest 0.
                let (x0, x1) = (-3.0 + 0.1 * f64::from(x), -3.0 + 0.1 * f64::from(x + 1));
                let (y0, y1) = (3.0 - 0.1 * f64::from(y + 1), 3.0 - 0.1 * f64::from(y));
                let nx = 0f64.clamp(x0, x1);
                let ny = 0f64.clamp(y0, y1);
                // 1e-9: the bin edges computed here may differ from the map's by rounding.
                if nx.hypot(ny) > 2.0 + 1e-9 {
                    n += u64::from(h.get(x, y).unwrap());
                }
            }
        }
        n
    };
    let d = anti.density();
    assert!(d.stats.contributing > 0);
    assert_eq!(outside_disc(&d.histogram), 0);
    assert_eq!(d.histogram.total(), u64::from(max) * d.stats.contributing);
    // About 9.4 % of the square [−2, 2]² (area 16) is the Mandelbrot set (area ≈ 1.506,
    // Förstemann's pixel counting; Ewing & Schober's bounds 1.3744 < A < 1.7274). Bounded
    // orbits within 100 steps also include slow escapers: between 8 % and 12 %.
    let frac = d.stats.contributing_fraction();
    println!("anti-Buddhabrot: bounded fraction {frac:.4}");
    assert!((0.08..0.12).contains(&frac), "{frac}");
    // Control: the escaping variant records z_n with |z_n| > 2, which the test does see.
    let escaping = anti.with_orbits(Orbits::Escaping).density();
    assert!(outside_disc(&escaping.histogram) > 0);
}

/// The orbit lengths the helper reports are the textbook escape counts, filtered.
#[test]
fn orbit_length_is_the_filtered_escape_count() {
    let b = Buddhabrot::new(Viewport::new(c(0.0, 0.0), 4.0, 8, 8).unwrap())
        .with_iterations(3, 40)
        .unwrap();
    let mut seen = [0u32; 3];
    for i in 0..200 {
        for j in 0..200 {
            let p = c(-2.0 + 0.02 * f64::from(i), -2.0 + 0.02 * f64::from(j));
            let n = reference_escape(p, 40);
            let expected = n.filter(|&n| (3..=40).contains(&n));
            assert_eq!(b.orbit_length(p), expected, "{p}");
            seen[match n {
                Some(n) if n < 3 => 0,
                Some(_) => 1,
                None => 2,
            }] += 1;
        }
    }
    // The grid covers all three cases: filtered out, recorded, bounded.
    assert!(seen.iter().all(|&s| s > 1000), "{seen:?}");
    // Exact small cases: c = 1 escapes at 3 (0, 1, 2, 5), c = 2 at 2 (2, 6), c = −2 never.
    let all = b.with_min_iterations(1).unwrap();
    assert_eq!(all.orbit_length(c(1.0, 0.0)), Some(3));
    assert_eq!(all.orbit_length(c(2.0, 0.0)), Some(2));
    assert_eq!(all.orbit_length(c(-2.0, 0.0)), None);
    let anti = all.with_orbits(Orbits::Bounded);
    assert_eq!(anti.orbit_length(c(-2.0, 0.0)), Some(40));
    assert_eq!(anti.orbit_length(c(1.0, 0.0)), None);
}

/// Every orbit point `z₁ … z_n` of an escaping orbit from `c ∈ [−2, 2]²` lies in `[−7, 7]²`:
/// `z₁ = c`, `|z_k| ≤ 2` before the escape, and `|z_n| ≤ 2² + 2√2 < 6.9`. In that view a
/// filter `min = max = k` therefore gives exactly `k` counts per recorded orbit, and a filter
/// `[lo, hi]` between `lo` and `hi` per orbit.
#[test]
fn escaping_orbits_that_pass_the_filter_have_min_le_n_le_max() {
    let view = Viewport::new(c(0.0, 0.0), 14.0, 70, 70).unwrap();
    let base = Buddhabrot::new(view).with_samples(200_000).unwrap();
    for k in [1, 2, 3, 7] {
        let d = base.with_iterations(k, k).unwrap().density();
        assert!(d.stats.contributing > 100, "k = {k}");
        assert_eq!(
            d.histogram.total(),
            u64::from(k) * d.stats.contributing,
            "k = {k}"
        );
        if k == 1 {
            // n = 1 exactly when |c| > 2: the corners of the square, area 16 − 4π, a
            // fraction 1 − π/4 = 0.2146 of it. Binomial sd sqrt(p(1−p)/N) = 0.00092; 5 sd.
            let p = 1.0 - std::f64::consts::FRAC_PI_4;
            let frac = d.stats.contributing_fraction();
            println!("n = 1 fraction {frac:.5} vs 1 - pi/4 = {p:.5}");
            assert!((frac - p).abs() < 5.0 * 0.000_92, "{frac} vs {p}");
        }
    }
    let d = base.with_iterations(3, 10).unwrap().density();
    let (total, orbits) = (d.histogram.total(), d.stats.contributing);
    assert!(orbits > 0 && total >= 3 * orbits && total <= 10 * orbits);
}

/// Metropolis–Hastings against uniform sampling in a window 0.05 wide at c = −1.4 (next to
/// the Feigenbaum point −1.4012, on the boundary of the set), 4 × 4 bins, 200 iterations.
///
/// Uniform sampling: 20 M samples put ≈ 21 500 points (from ≈ 14 700 orbits, so
/// d ≈ 1.46 points per orbit) in the window. The expected L1 distance of its normalised
/// histogram from the true density is about `sqrt(2/π)·Σ sqrt(d·p_i/N) ≈
/// 0.8·sqrt(16·1.46/21 500) ≈ 0.026`. The Metropolis estimate (1 M states in 244 chains)
/// has noise of the same order (its states are correlated within a chain; two seeds differ
/// by ≈ 0.03–0.05 in L1). The bound 0.1 is three times their combined size ≈ 0.035, and well
/// below the L1 distance of the true density from a flat one (≈ 0.18), which the control
/// checks, so a wrong weighting (e.g. none, which gives the f(c)-biased density) fails.
#[test]
fn metropolis_agrees_with_uniform_sampling_in_a_zoomed_window() {
    let view = Viewport::new(c(-1.4, 0.0), 0.05, 4, 4).unwrap();
    let base = Buddhabrot::new(view).with_iterations(1, 200).unwrap();
    let uniform = base.with_samples(20_000_000).unwrap().density();
    let mh = base
        .with_samples(1_000_000)
        .unwrap()
        .with_seed(3)
        .with_sampling(metropolis(4096))
        .density();
    let normalise = |h: &Histogram| {
        let t = h.total() as f64;
        h.counts()
            .iter()
            .map(|&c| f64::from(c) / t)
            .collect::<Vec<_>>()
    };
    let (p, q) = (normalise(&uniform.histogram), normalise(&mh.histogram));
    let l1: f64 = p.iter().zip(&q).map(|(a, b)| (a - b).abs()).sum();
    let flat: f64 = p.iter().map(|a| (a - 1.0 / 16.0).abs()).sum();
    let corr = {
        let (mp, mq) = (1.0 / 16.0, 1.0 / 16.0);
        let cov: f64 = p.iter().zip(&q).map(|(a, b)| (a - mp) * (b - mq)).sum();
        let vp: f64 = p.iter().map(|a| (a - mp) * (a - mp)).sum();
        let vq: f64 = q.iter().map(|b| (b - mq) * (b - mq)).sum();
        cov / (vp * vq).sqrt()
    };
    let ratio = mh.stats.contributing_fraction() / uniform.stats.contributing_fraction();
    println!(
        "MH vs uniform: L1 {l1:.4}, flat L1 {flat:.4}, correlation {corr:.4}, ratio {ratio:.0} \
         (uniform {:?}, MH {:?})",
        uniform.stats, mh.stats
    );
    assert!(uniform.histogram.total() > 15_000);
    assert!(l1 < 0.1, "L1 {l1}");
    assert!(
        flat > 0.15,
        "the density is too flat for the test to mean much: {flat}"
    );
    assert!(corr > 0.9, "correlation {corr}");
    // Uniform sampling finds a contributing orbit once in ≈ 1 400 samples, the chain in
    // about one of two proposals (start searches included): far more than 50 times as often.
    assert!(ratio > 50.0, "ratio {ratio}");
}

/// The channels of a uniform Nebulabrot are the Buddhabrots of the same seed with the
/// channels' limits, bin for bin.
#[test]
fn nebulabrot_channels_are_buddhabrots_of_the_same_samples() {
    let view = Viewport::new(c(-0.5, 0.0), 3.5, 24, 24).unwrap();
    let base = Buddhabrot::new(view)
        .with_samples(40_000)
        .unwrap()
        .with_min_iterations(2)
        .unwrap()
        .with_seed(9);
    let limits = [400, 40, 4];
    let nebula = Nebulabrot::new(base).unwrap().with_limits(limits).unwrap();
    let d = nebula.density();
    for (channel, limit) in d.channels.iter().zip(limits) {
        let single = base.with_max_iterations(limit).unwrap().density();
        assert_eq!(channel, &single.histogram, "limit {limit}");
    }
    let anti = nebula.with_base(base.with_orbits(Orbits::Bounded)).unwrap();
    let d = anti.density();
    for (channel, limit) in d.channels.iter().zip(limits) {
        let single = base
            .with_orbits(Orbits::Bounded)
            .with_max_iterations(limit)
            .unwrap()
            .density();
        assert_eq!(channel, &single.histogram, "bounded, limit {limit}");
    }
    let image = nebula.render(ToneMap::Asinh(4.0)).unwrap();
    assert_eq!((image.width(), image.height()), (24, 24));
}

/// Golden tests: the checksums below were produced by this code (not by an outside oracle)
/// and pin its output — sampling, seeding, iteration, weighting — so that any change is seen
/// in review. Update them only with a note saying why the densities changed.
#[test]
fn golden_checksums() {
    let view = Viewport::new(c(-0.5, 0.0), 3.0, 32, 24).unwrap();
    let base = Buddhabrot::new(view)
        .with_samples(20_000)
        .unwrap()
        .with_iterations(1, 500)
        .unwrap()
        .with_seed(2024);
    let zoom = base
        .with_view(Viewport::new(c(-1.4, 0.0), 0.05, 16, 16).unwrap())
        .with_sampling(metropolis(2000));
    let nebula = Nebulabrot::new(base).unwrap();
    let sums = [
        fnv1a(base.density().histogram.counts()),
        fnv1a(
            base.with_orbits(Orbits::Bounded)
                .density()
                .histogram
                .counts(),
        ),
        fnv1a(zoom.density().histogram.counts()),
        fnv1a(
            &nebula
                .density()
                .channels
                .map(|h| h.counts().to_vec())
                .concat(),
        ),
    ];
    assert_eq!(
        sums,
        [
            10_870_938_607_009_516_500,
            15_520_139_298_557_349_177,
            3_084_296_677_769_855_081,
            10_256_658_300_243_160_742,
        ]
    );
}

#[test]
fn rendering_tone_maps_the_density() {
    let view = Viewport::new(c(-0.5, 0.0), 3.0, 30, 20).unwrap();
    let b = Buddhabrot::new(view).with_samples(20_000).unwrap();
    let grey = Palette::named("grey").unwrap();
    let d = b.density();
    let image = b.render(ToneMap::Log, &grey);
    assert_eq!(image, d.to_rgba(ToneMap::Log, &grey));
    assert_eq!(image, d.histogram.to_rgba(ToneMap::Log, &grey));
    // The densest bin is white, an empty one black.
    let max = d.histogram.max();
    let i = d.histogram.counts().iter().position(|&c| c == max).unwrap() as u32;
    assert_eq!(image.pixel(i % 30, i / 30), Some([255; 4]));
    for tone in [ToneMap::Gamma(2.2), ToneMap::Asinh(10.0)] {
        assert_eq!(b.render(tone, &grey), d.to_rgba(tone, &grey));
    }
}

#[test]
fn progress_reaches_the_total_once_per_chunk() {
    let view = Viewport::new(c(-0.5, 0.0), 3.0, 16, 16).unwrap();
    let samples = 3 * BUDDHABROT_CHUNK + 5;
    let b = Buddhabrot::new(view).with_samples(samples).unwrap();
    let (calls, last) = (AtomicU64::new(0), AtomicU64::new(0));
    let progress = |done: u64, total: u64| {
        assert_eq!(total, samples);
        calls.fetch_add(1, Ordering::Relaxed);
        last.fetch_max(done, Ordering::Relaxed);
    };
    let with = b.density_with_progress(&progress);
    assert_eq!(with, b.density());
    assert_eq!(calls.load(Ordering::Relaxed), 4);
    assert_eq!(last.load(Ordering::Relaxed), samples);
    // Metropolis: once per chain.
    calls.store(0, Ordering::Relaxed);
    last.store(0, Ordering::Relaxed);
    let mh = b.with_sampling(metropolis(10_000));
    let _ = mh.density_with_progress(&progress);
    assert_eq!(calls.load(Ordering::Relaxed), samples.div_ceil(10_000));
    assert_eq!(last.load(Ordering::Relaxed), samples);
}

#[test]
fn accumulating_adds_renders() {
    let view = Viewport::new(c(-0.5, 0.0), 3.0, 16, 12).unwrap();
    let b = Buddhabrot::new(view).with_samples(10_000).unwrap();
    let mut h = Histogram::for_view(&view);
    let s1 = b.with_seed(1).accumulate_into(&mut h).unwrap();
    let s2 = b.with_seed(2).accumulate_into(&mut h).unwrap();
    let (a, d) = (b.with_seed(1).density(), b.with_seed(2).density());
    assert_eq!((s1, s2), (a.stats, d.stats));
    let mut sum = a.histogram.clone();
    sum.merge(&d.histogram).unwrap();
    assert_eq!(h, sum);
    assert_ne!(a.histogram, d.histogram);
}

#[test]
fn bad_input_is_an_error() {
    let view = Viewport::new(c(0.0, 0.0), 4.0, 8, 8).unwrap();
    let b = Buddhabrot::new(view);
    let range = |r: Result<Buddhabrot, Error>| matches!(r, Err(Error::OutOfRange { .. }));
    let nonfinite = |r: Result<Buddhabrot, Error>| matches!(r, Err(Error::NonFinite { .. }));
    // Zero samples.
    assert!(range(b.with_samples(0)));
    // Zero-size (and oversized) histograms: refused with the view.
    for (w, h) in [(0, 8), (8, 0), (70_000, 1)] {
        assert!(matches!(
            Buddhabrot::for_window(c(0.0, 0.0), 4.0, w, h),
            Err(Error::InvalidSize { .. })
        ));
    }
    assert!(matches!(
        Histogram::new(0, 8),
        Err(Error::InvalidSize { .. })
    ));
    let mut wrong = Histogram::new(8, 9).unwrap();
    assert!(matches!(
        b.with_samples(10).unwrap().accumulate_into(&mut wrong),
        Err(Error::SizeMismatch(_))
    ));
    assert_eq!(wrong.total(), 0);
    // Non-finite parameters.
    assert!(matches!(
        Buddhabrot::for_window(c(f64::NAN, 0.0), 4.0, 8, 8),
        Err(Error::NonFinite { .. })
    ));
    assert!(nonfinite(b.with_bailout(f64::NAN)));
    assert!(nonfinite(b.with_bailout(f64::INFINITY)));
    assert!(nonfinite(
        b.with_sample_region(c(f64::NAN, 0.0), c(1.0, 1.0))
    ));
    assert!(nonfinite(
        b.with_sample_region(c(0.0, 0.0), c(1.0, f64::INFINITY))
    ));
    let m = Metropolis::new();
    assert!(matches!(
        m.with_mutation(f64::NAN),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        m.with_fresh_probability(f64::INFINITY),
        Err(Error::NonFinite { .. })
    ));
    // min > max, max = 0, max over the limit.
    assert!(range(b.with_iterations(10, 5)));
    assert!(range(b.with_iterations(0, 0)));
    assert!(range(b.with_max_iterations(0)));
    assert!(range(b.with_max_iterations(u32::MAX)));
    assert!(range(b.with_min_iterations(1001)));
    assert!(range(
        b.with_max_iterations(10).unwrap().with_min_iterations(11)
    ));
    // Other ranges.
    assert!(range(b.with_bailout(1.9)));
    assert!(range(b.with_bailout(1e200)));
    assert!(range(b.with_sample_region(c(1.0, 0.0), c(1.0, 1.0))));
    assert!(range(b.with_sample_region(c(0.0, 1.0), c(1.0, -1.0))));
    assert!(range(b.with_sample_region(c(-1e308, 0.0), c(1e308, 1.0))));
    assert!(matches!(
        m.with_mutation(0.0),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        m.with_mutation(-1.0),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        m.with_fresh_probability(1.5),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        m.with_chain_length(0),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        m.with_start_tries(0),
        Err(Error::OutOfRange { .. })
    ));
    let n = Nebulabrot::new(b).unwrap();
    assert!(matches!(
        n.with_limits([10, 0, 5]),
        Err(Error::OutOfRange { .. })
    ));
    let picky = b.with_min_iterations(100).unwrap();
    assert!(matches!(
        Nebulabrot::new(picky),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(n.with_base(picky), Err(Error::OutOfRange { .. })));
    assert!(Nebulabrot::new_with_limits(picky, [500, 200, 100]).is_ok());
    assert!(matches!(
        Nebulabrot::new_with_limits(picky, [500, 200, 99]),
        Err(Error::OutOfRange { .. })
    ));
    // A valid but empty render is not an error: the counters say nothing contributed.
    let far = Buddhabrot::for_window(c(50.0, 50.0), 1.0, 4, 4)
        .unwrap()
        .with_samples(1000)
        .unwrap();
    let d = far.density();
    assert_eq!((d.histogram.total(), d.stats.contributing), (0, 0));
    assert_eq!(d.stats.samples, 1000);
}
