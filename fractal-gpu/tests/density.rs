//! The density kernels against the CPU crates: exact totals where atomics must lose nothing,
//! exact counts for deterministic chains, the Buddhabrot's orbit lengths sample by sample
//! against `Buddhabrot::orbit_length`, and the densities of attractors, the fern and the
//! Buddhabrot against the CPU's by total variation on a 16 × 16 grid: at most twice the
//! distance between two CPU renders of different seeds (the noise floor of the estimator,
//! correlations along orbits included) plus the expected distance of two samples of
//! independent points of the same sizes. The GPU's samples are its own (hashed), so an
//! unbiased kernel sits at about the floor; the bound caught the bias of short chains split
//! from the Lorenz flow's orbits (0.061 against a bound of 0.045).

mod common;

use std::sync::OnceLock;

use fractal_core::{
    AttractorSampling, Buddhabrot, Clifford, Complex64, DeJong, Henon, Histogram, Lorenz,
    Metropolis, Nebulabrot, Orbits, Sampling, Viewport, attractor_histogram,
};
use fractal_gpu::{DensityKernel, Error, GpuAttractor};
use fractal_lsys::{ChaosSettings, Ifs2, MAX_RENDER_POINTS, MAX_TRANSIENT, Preset2};

fn kernel() -> Option<&'static DensityKernel> {
    static KERNEL: OnceLock<Option<DensityKernel>> = OnceLock::new();
    KERNEL
        .get_or_init(|| {
            let gpu = common::gpu()?;
            eprintln!("GPU tests on {}", gpu.describe());
            Some(DensityKernel::new(&gpu).expect("the density kernels compile"))
        })
        .as_ref()
}

/// `SplitMix64`, the tests' seeded generator.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The density of `h` summed into a `n × n` grid of cells and normalised.
fn coarse(h: &Histogram, n: u32) -> Vec<f64> {
    let mut cells = vec![0.0; (n * n) as usize];
    for y in 0..h.height() {
        for x in 0..h.width() {
            let c = h.get(x, y).unwrap_or(0);
            let (cx, cy) = (x * n / h.width(), y * n / h.height());
            cells[(cy * n + cx) as usize] += f64::from(c);
        }
    }
    let total: f64 = cells.iter().sum();
    cells.iter().map(|c| c / total.max(1.0)).collect()
}

/// Total variation distance `½ Σ |p − q|` of two normalised densities.
fn tv(p: &[f64], q: &[f64]) -> f64 {
    0.5 * p.iter().zip(q).map(|(a, b)| (a - b).abs()).sum::<f64>()
}

/// The expected total variation of two independent samples of `n1` and `n2` points over
/// `k` cells is at most `½ √(k (1/n1 + 1/n2))` (Cauchy–Schwarz on the multinomial standard
/// deviations).
fn iid_bound(k: usize, n1: u64, n2: u64) -> f64 {
    0.5 * (k as f64 * (1.0 / n1 as f64 + 1.0 / n2 as f64)).sqrt()
}

/// Whether every non-empty bin of `h` (over `view`, unrotated) meets the box
/// `[x0, x1] × [y0, y1]`.
fn inside_box(h: &Histogram, view: &Viewport, (x0, x1, y0, y1): (f64, f64, f64, f64)) -> bool {
    let ps = view.pixel_size();
    let left = view.center().re - 0.5 * f64::from(view.width()) * ps;
    let top = view.center().im + 0.5 * f64::from(view.height()) * ps;
    (0..h.height()).all(|y| {
        (0..h.width()).all(|x| {
            if h.get(x, y) == Some(0) {
                return true;
            }
            let (bx0, bx1) = (left + f64::from(x) * ps, left + f64::from(x + 1) * ps);
            let (by1, by0) = (top - f64::from(y) * ps, top - f64::from(y + 1) * ps);
            bx1 >= x0 && bx0 <= x1 && by1 >= y0 && by0 <= y1
        })
    })
}

// ---- Attractors ---------------------------------------------------------------------------

#[test]
fn attractor_totals_are_exact_and_the_henon_orbits_stay_on_the_attractor() {
    let Some(kernel) = kernel() else { return };
    // The window [−1.5, 1.5] × [−0.5, 0.5] holds the whole Hénon attractor (fractal-core's
    // doc test: the CPU's total is every point).
    let view = Viewport::new(Complex64::new(0.0, 0.0), 1.0, 300, 100).unwrap();
    let sampling = AttractorSampling::default()
        .with_orbits(64)
        .unwrap()
        .with_points_per_orbit(10_000)
        .unwrap();
    let cpu = attractor_histogram(&Henon::default(), &view, &sampling).unwrap();
    assert_eq!(cpu.total(), 640_000);
    for length in [None, Some(4096), Some(3000), Some(333)] {
        let mut k = DensityKernel::new(kernel.context()).unwrap();
        if let Some(n) = length {
            k = k.with_chain_length(n);
        }
        let gpu = k.attractor(&Henon::default(), &view, &sampling).unwrap();
        // Atomics lose nothing; the last chain is shorter when the length does not divide.
        assert_eq!(gpu.total(), 640_000, "chain length {length:?}");
        // Hénon (1976): |x| < 1.3, |y| < 0.4 on the attractor.
        assert!(
            inside_box(&gpu, &view, (-1.3, 1.3, -0.4, 0.4)),
            "{length:?}"
        );
    }
}

fn attractor_case<A: GpuAttractor + Sync>(
    name: &str,
    a: &A,
    view: &Viewport,
    points_per_orbit: u64,
) {
    let Some(kernel) = kernel() else { return };
    let sampling = AttractorSampling::default()
        .with_orbits(64)
        .unwrap()
        .with_points_per_orbit(points_per_orbit)
        .unwrap();
    let cpu1 = attractor_histogram(a, view, &sampling.with_seed(1)).unwrap();
    let cpu2 = attractor_histogram(a, view, &sampling.with_seed(2)).unwrap();
    let gpu = kernel.attractor(a, view, &sampling.with_seed(1)).unwrap();
    let (n_cpu, n_gpu) = (cpu1.total(), gpu.total());
    // The GPU counts exactly the points that fall in the view; the CPU's share in view
    // and the GPU's agree to sampling noise.
    let n = 16;
    let (p1, p2, q) = (coarse(&cpu1, n), coarse(&cpu2, n), coarse(&gpu, n));
    let floor = tv(&p1, &p2);
    let bound = 2.0 * floor + iid_bound(p1.len(), n_cpu, n_gpu);
    let d = tv(&p1, &q);
    eprintln!(
        "{name}: TV(GPU, CPU) = {d:.4}, TV(CPU seed 1, seed 2) = {floor:.4}, bound {bound:.4}, \
         {n_gpu} GPU and {n_cpu} CPU points in view"
    );
    assert!(d <= bound, "{name}: TV {d} over {bound}");
    let share = |h: &Histogram| h.total() as f64 / sampling.points() as f64;
    assert!(
        (share(&gpu) - share(&cpu1)).abs() < 0.01,
        "{name}: in-view shares {} and {}",
        share(&gpu),
        share(&cpu1)
    );
}

#[test]
fn attractor_densities_match_the_cpu() {
    let square = |c: Complex64, h: f64| Viewport::new(c, h, 128, 128).unwrap();
    attractor_case(
        "Clifford",
        &Clifford::default(),
        &square(Complex64::new(-0.2, 0.0), 4.2),
        16_384,
    );
    attractor_case(
        "de Jong",
        &DeJong::default(),
        &square(Complex64::new(0.0, 0.0), 4.4),
        16_384,
    );
    attractor_case(
        "Hénon",
        &Henon::default(),
        &square(Complex64::new(0.0, 0.0), 2.8),
        16_384,
    );
    attractor_case(
        "Lorenz",
        &Lorenz::default(),
        &square(Complex64::new(0.0, 25.0), 55.0),
        16_384,
    );
}

#[test]
fn attractor_errors_are_typed() {
    let Some(kernel) = kernel() else { return };
    let view = Viewport::new(Complex64::new(0.0, 0.0), 4.0, 32, 32).unwrap();
    let sampling = AttractorSampling::default()
        .with_orbits(16)
        .unwrap()
        .with_points_per_orbit(100)
        .unwrap();
    // a = 3 sends Hénon orbits to infinity.
    let wild = Henon::new(3.0, 0.3).unwrap();
    assert!(matches!(
        kernel.attractor(&wild, &view, &sampling),
        Err(Error::Core(fractal_core::Error::Diverged { .. }))
    ));
    // Starts that may leave the escape radius (10⁶ for Clifford).
    let far = sampling.with_spread(2e6).unwrap();
    assert!(matches!(
        kernel.attractor(&Clifford::default(), &view, &far),
        Err(Error::Core(fractal_core::Error::OutOfRange { .. }))
    ));
    let long = sampling.with_transient(1 << 32);
    assert!(matches!(
        kernel.attractor(&Clifford::default(), &view, &long),
        Err(Error::LimitExceeded { .. })
    ));
    // 2³³ points in chains of one point: more chains than a u32 counts, refused before
    // anything runs.
    let many = AttractorSampling::default()
        .with_orbits(1 << 31)
        .unwrap()
        .with_points_per_orbit(4)
        .unwrap();
    let short = DensityKernel::new(kernel.context())
        .unwrap()
        .with_chain_length(1);
    assert!(matches!(
        short.attractor(&Clifford::default(), &view, &many),
        Err(Error::LimitExceeded { .. })
    ));
    let small = DensityKernel::new(kernel.context())
        .unwrap()
        .with_max_histogram_bytes(1000);
    assert!(matches!(
        small.attractor(&Clifford::default(), &view, &sampling),
        Err(Error::LimitExceeded { .. })
    ));
}

// ---- The chaos game -----------------------------------------------------------------------

#[test]
fn deterministic_chains_give_exact_counts() {
    let Some(kernel) = kernel() else { return };
    // Two halvings towards (0.25, 0.25) and (0.75, 0.75): with all the probability on one
    // map every chain sits at (or, after the transient, within 2⁻²⁰ of) its fixed point.
    let ifs = Ifs2::from_coefficients(&[
        [0.5, 0.0, 0.0, 0.5, 0.125, 0.125],
        [0.5, 0.0, 0.0, 0.5, 0.375, 0.375],
    ])
    .unwrap();
    // 10 × 10 bins of 0.1 over [0, 1]²: the fixed points lie inside bins (2, 7) and (7, 2).
    let view = Viewport::new(Complex64::new(0.5, 0.5), 1.0, 10, 10).unwrap();
    let settings = ChaosSettings::new(100_000).with_seed(3);
    for (probabilities, bin) in [(vec![1.0, 0.0], (2, 7)), (vec![0.0, 1.0], (7, 2))] {
        let ifs = ifs
            .clone()
            .with_probabilities(probabilities.clone())
            .unwrap();
        let h = kernel.chaos_game(&ifs, &settings, &view).unwrap();
        assert_eq!(h.get(bin.0, bin.1), Some(100_000), "{probabilities:?}");
        assert_eq!(h.total(), 100_000, "{probabilities:?}");
        let by_map = kernel.chaos_game_by_map(&ifs, &settings, &view).unwrap();
        let picked = usize::from(probabilities[1] > 0.0);
        assert_eq!(by_map[picked].total(), 100_000);
        assert_eq!(
            by_map[1 - picked].total(),
            0,
            "a map of probability 0 was picked"
        );
    }
}

#[test]
fn the_fern_matches_the_cpu() {
    let Some(kernel) = kernel() else { return };
    let fern = Preset2::Fern.ifs();
    // [−2.375, 2.875] × [−0.25, 10.25] holds the fern (Preset2::Fern's published box).
    let view = Viewport::new(Complex64::new(0.25, 5.0), 10.5, 64, 128).unwrap();
    let n = 1_000_000;
    let settings = ChaosSettings::new(n).with_seed(5);
    let gpu = kernel.chaos_game(&fern, &settings, &view).unwrap();
    assert_eq!(gpu.total(), n, "every point of the fern is in view");
    assert!(inside_box(&gpu, &view, (-2.182, 2.6558, 0.0, 9.9983)));
    let cpu1 = fern.histogram(&settings, &view).unwrap();
    let cpu2 = fern.histogram(&settings.with_seed(6), &view).unwrap();
    let (p1, p2, q) = (coarse(&cpu1, 16), coarse(&cpu2, 16), coarse(&gpu, 16));
    let floor = tv(&p1, &p2);
    let bound = 2.0 * floor + iid_bound(p1.len(), n, n);
    let d = tv(&p1, &q);
    eprintln!("fern: TV(GPU, CPU) = {d:.4}, TV(CPU seed 5, seed 6) = {floor:.4}, bound {bound:.4}");
    assert!(d <= bound, "fern: TV {d} over {bound}");
    // Per map: the same chains, so the maps' histograms add up to the plain one bit for bit;
    // and each map's share is its probability within four binomial deviations.
    let by_map = kernel.chaos_game_by_map(&fern, &settings, &view).unwrap();
    let mut sum = Histogram::for_view(&view);
    for h in &by_map {
        sum.merge(h).unwrap();
    }
    assert_eq!(sum, gpu);
    for (h, &p) in by_map.iter().zip(fern.probabilities()) {
        let share = h.total() as f64 / n as f64;
        let sigma = (p * (1.0 - p) / n as f64).sqrt();
        eprintln!("fern map share {share:.5}, probability {p}");
        assert!(
            (share - p).abs() <= 4.0 * sigma + 1e-9,
            "{share} against {p}"
        );
    }
}

#[test]
fn chaos_game_errors_are_typed() {
    let Some(kernel) = kernel() else { return };
    let fern = Preset2::Fern.ifs();
    let view = Viewport::new(Complex64::new(0.25, 5.0), 10.5, 64, 128).unwrap();
    assert!(matches!(
        kernel.chaos_game(&fern, &ChaosSettings::new(0), &view),
        Err(Error::Core(fractal_core::Error::OutOfRange { .. }))
    ));
    assert!(matches!(
        kernel.chaos_game(&fern, &ChaosSettings::new(MAX_RENDER_POINTS + 1), &view),
        Err(Error::LimitExceeded { .. })
    ));
    let long = ChaosSettings::new(10).with_transient(MAX_TRANSIENT + 1);
    assert!(matches!(
        kernel.chaos_game(&fern, &long, &view),
        Err(Error::LimitExceeded { .. })
    ));
    // 8192² pixels × 8 maps of the carpet: over MAX_MAP_DENSITY_BINS, refused before
    // allocating.
    let carpet = Preset2::SierpinskiCarpet.ifs();
    let huge = Viewport::new(Complex64::new(0.5, 0.5), 1.0, 8192, 8192).unwrap();
    assert!(matches!(
        kernel.chaos_game_by_map(&carpet, &ChaosSettings::new(10), &huge),
        Err(Error::LimitExceeded { .. })
    ));
    let small = DensityKernel::new(kernel.context())
        .unwrap()
        .with_max_histogram_bytes(64 * 128 * 4 - 4);
    assert!(matches!(
        small.chaos_game(&fern, &ChaosSettings::new(10), &view),
        Err(Error::LimitExceeded { .. })
    ));
}

// ---- The Buddhabrot -------------------------------------------------------------------------

/// `n` sample points uniform over `[−2, 2]²`, rounded to f32 so that the CPU and the GPU
/// iterate the same `c`.
fn samples(n: usize, seed: u64) -> Vec<Complex64> {
    let mut s = seed;
    let mut unit = || (splitmix(&mut s) >> 11) as f64 / (1u64 << 53) as f64;
    (0..n)
        .map(|_| {
            let re = (4.0 * unit() - 2.0) as f32;
            let im = (4.0 * unit() - 2.0) as f32;
            Complex64::new(f64::from(re), f64::from(im))
        })
        .collect()
}

#[test]
fn buddhabrot_orbit_lengths_match_the_cpu() {
    let Some(kernel) = kernel() else { return };
    // [−2.1, 2.1]² holds the escape disc, so z₁ … z_{n−1} of every recorded orbit is in
    // view and only z_n may fall outside.
    let view = Viewport::new(Complex64::new(0.0, 0.0), 4.2, 96, 96).unwrap();
    for orbits in [Orbits::Escaping, Orbits::Bounded] {
        let b = Buddhabrot::new(view)
            .with_orbits(orbits)
            .with_iterations(1, 200)
            .unwrap();
        let cs = samples(40_000, 11);
        let d = kernel.buddhabrot_at(&b, &cs).unwrap();
        let mut differ = 0u32;
        let mut cpu = Histogram::for_view(&view);
        let map = view.pixel_map();
        let (mut lo, mut hi) = (0u64, 0u64);
        for (c, &len) in cs.iter().zip(&d.lengths) {
            let want = b.orbit_length(*c).unwrap_or(0);
            if want != len {
                differ += 1;
            }
            hi += u64::from(len);
            lo += u64::from(len.saturating_sub(1));
            // The CPU's f64 orbit binned with the CPU's pixel map.
            let mut z = Complex64::new(0.0, 0.0);
            for _ in 0..want {
                z = z * z + c;
                if let Some(i) = map.index(z.re, z.im) {
                    cpu.increment_index(i);
                }
            }
        }
        let rate = f64::from(differ) / cs.len() as f64;
        // Atomics lose nothing: the bins hold every point the invocations counted.
        assert_eq!(d.histogram.total(), d.stats.points, "{orbits:?}");
        assert!(
            (lo..=hi).contains(&d.stats.points),
            "{orbits:?}: {} points, lengths give {lo}..={hi}",
            d.stats.points
        );
        let contributing = d.lengths.iter().filter(|&&l| l > 0).count() as u64;
        assert_eq!(d.stats.contributing, contributing, "{orbits:?}");
        let (p, q) = (coarse(&cpu, 96), coarse(&d.histogram, 96));
        let dist = tv(&p, &q);
        eprintln!(
            "{orbits:?}: orbit lengths differ for {differ} of {} samples ({:.3} %), full-resolution \
             TV(GPU, CPU f64) = {dist:.5}, totals {} (GPU) and {} (CPU)",
            cs.len(),
            100.0 * rate,
            d.histogram.total(),
            cpu.total()
        );
        // As for escape counts (issue 7): at most 1 % of the samples may differ.
        assert!(rate <= 0.01, "{orbits:?}: {rate}");
        assert!(dist <= 0.02, "{orbits:?}: TV {dist}");
    }
}

#[test]
fn buddhabrot_densities_match_the_cpu() {
    let Some(kernel) = kernel() else { return };
    let view = Viewport::new(Complex64::new(-0.4, 0.0), 3.6, 64, 64).unwrap();
    for orbits in [Orbits::Escaping, Orbits::Bounded] {
        let b = Buddhabrot::new(view)
            .with_orbits(orbits)
            .with_samples(200_000)
            .unwrap()
            .with_iterations(5, 100)
            .unwrap()
            .with_seed(1);
        let cpu1 = b.density();
        let cpu2 = b.with_seed(2).density();
        let gpu = kernel.buddhabrot(&b).unwrap();
        assert_eq!(gpu.histogram.total(), gpu.stats.points);
        assert_eq!(gpu.stats.samples, 200_000);
        let (p1, p2, q) = (
            coarse(&cpu1.histogram, 16),
            coarse(&cpu2.histogram, 16),
            coarse(&gpu.histogram, 16),
        );
        let floor = tv(&p1, &p2);
        let bound = 2.0 * floor + iid_bound(p1.len(), cpu1.stats.points, gpu.stats.points);
        let d = tv(&p1, &q);
        let share = |s: &fractal_core::DensityStats| s.contributing_fraction();
        eprintln!(
            "Buddhabrot {orbits:?}: TV(GPU, CPU) = {d:.4}, TV(CPU seeds) = {floor:.4}, bound \
             {bound:.4}; contributing {:.4} (GPU) and {:.4} (CPU)",
            share(&gpu.stats),
            share(&cpu1.stats)
        );
        assert!(d <= bound, "{orbits:?}: TV {d} over {bound}");
        let sigma = (share(&cpu1.stats) / 200_000.0).sqrt();
        assert!((share(&gpu.stats) - share(&cpu1.stats)).abs() <= 6.0 * sigma);
    }
}

#[test]
fn nebulabrot_channels_are_buddhabrots_of_the_same_samples() {
    let Some(kernel) = kernel() else { return };
    let view = Viewport::new(Complex64::new(-0.4, 0.0), 3.6, 48, 48).unwrap();
    let base = Buddhabrot::new(view)
        .with_samples(100_000)
        .unwrap()
        .with_min_iterations(3)
        .unwrap()
        .with_seed(9);
    let limits = [300, 60, 12];
    let n = Nebulabrot::new_with_limits(base, limits).unwrap();
    let d = kernel.nebulabrot(&n).unwrap();
    for (channel, limit) in d.channels.iter().zip(limits) {
        let one = kernel
            .buddhabrot(&base.with_max_iterations(limit).unwrap())
            .unwrap();
        // The same hashed samples: each channel is that Buddhabrot bit for bit.
        assert_eq!(channel, &one.histogram, "limit {limit}");
    }
    let [r, g, b] = d.channels.each_ref().map(Histogram::total);
    assert!(r >= g && g >= b && b > 0, "{r} {g} {b}");
    // Points are counted once per sample, over its longest channel.
    assert_eq!(d.stats.points, r);
}

#[test]
fn buddhabrot_errors_are_typed() {
    let Some(kernel) = kernel() else { return };
    let view = Viewport::new(Complex64::new(0.0, 0.0), 4.0, 32, 32).unwrap();
    let b = Buddhabrot::new(view);
    let m = b.with_sampling(Sampling::Metropolis(Metropolis::new()));
    match kernel.buddhabrot(&m) {
        Err(Error::Unsupported(what)) => assert!(what.contains("Metropolis"), "{what}"),
        other => panic!("{other:?}"),
    }
    match kernel.buddhabrot(&b.with_bailout(1e20).unwrap()) {
        Err(Error::Unsupported(what)) => assert!(what.contains("escape radius"), "{what}"),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        kernel.buddhabrot_at(&b, &[]),
        Err(Error::Core(fractal_core::Error::OutOfRange { .. }))
    ));
    assert!(matches!(
        kernel.buddhabrot_at(&b, &[Complex64::new(f64::NAN, 0.0)]),
        Err(Error::Core(fractal_core::Error::NonFinite { .. }))
    ));
    let small = DensityKernel::new(kernel.context())
        .unwrap()
        .with_max_histogram_bytes(32 * 32 * 4 * 3 - 4);
    let n = Nebulabrot::new_with_limits(b, [30, 20, 10]).unwrap();
    // One channel fits, three do not.
    assert!(small.buddhabrot(&b.with_samples(100).unwrap()).is_ok());
    assert!(matches!(
        small.nebulabrot(&n),
        Err(Error::LimitExceeded { .. })
    ));
}

#[test]
fn counts_do_not_depend_on_batches_and_dispatches() {
    let Some(kernel) = kernel() else { return };
    // Read back after every few thousand points: many batches (and dispatches), each added
    // to the result on the host; the hashed samples are the same, so the counts must be too.
    let small = DensityKernel::new(kernel.context())
        .unwrap()
        .with_batch_points(5_000);
    let view = Viewport::new(Complex64::new(-0.4, 0.0), 3.6, 48, 48).unwrap();
    let b = Buddhabrot::new(view)
        .with_samples(30_000)
        .unwrap()
        .with_iterations(1, 100)
        .unwrap();
    let (one, many) = (
        kernel.buddhabrot(&b).unwrap(),
        small.buddhabrot(&b).unwrap(),
    );
    assert_eq!(one, many);
    let view = Viewport::new(Complex64::new(0.0, 0.0), 1.0, 90, 30).unwrap();
    let sampling = AttractorSampling::default()
        .with_orbits(32)
        .unwrap()
        .with_points_per_orbit(2_000)
        .unwrap();
    let chains = || {
        DensityKernel::new(kernel.context())
            .unwrap()
            .with_chain_length(500)
    };
    let (k1, k2) = (chains(), chains().with_batch_points(5_000));
    assert_eq!(
        k1.attractor(&Henon::default(), &view, &sampling).unwrap(),
        k2.attractor(&Henon::default(), &view, &sampling).unwrap()
    );
    let fern = Preset2::Fern.ifs();
    let view = Viewport::new(Complex64::new(0.25, 5.0), 10.5, 32, 64).unwrap();
    let settings = ChaosSettings::new(100_000).with_seed(2);
    assert_eq!(
        kernel.chaos_game(&fern, &settings, &view).unwrap(),
        small.chaos_game(&fern, &settings, &view).unwrap()
    );
}

/// Row 4 of `buddhabrot_samples_are_uniform_over_the_region`, seed 17, from the first run
/// (lavapipe, Mesa 22.3.6).
const GOLDEN_ROW: [u32; 8] = [4028, 4196, 4041, 4192, 4059, 4048, 4145, 4038];

#[test]
fn buddhabrot_samples_are_uniform_over_the_region() {
    let Some(kernel) = kernel() else { return };
    // Bounded orbits of one step record z₁ = c for every |c| ≤ 2: the histogram is the
    // distribution of the hashed samples. The region [−1, 1]² covers bins 4 to 11 of the
    // 16 × 16 view of [−2, 2]² exactly (c = −1 + 2u is exact in f32).
    let view = Viewport::new(Complex64::new(0.0, 0.0), 4.0, 16, 16).unwrap();
    let n = 1 << 18;
    let b = Buddhabrot::new(view)
        .with_orbits(Orbits::Bounded)
        .with_iterations(1, 1)
        .unwrap()
        .with_samples(n)
        .unwrap()
        .with_sample_region(Complex64::new(-1.0, -1.0), Complex64::new(1.0, 1.0))
        .unwrap()
        .with_seed(17);
    let d = kernel.buddhabrot(&b).unwrap();
    assert_eq!(d.histogram.total(), n);
    let expected = n as f64 / 64.0;
    let mut chi2 = 0.0;
    for y in 0..16 {
        for x in 0..16 {
            let c = d.histogram.get(x, y).unwrap();
            if (4..12).contains(&x) && (4..12).contains(&y) {
                chi2 += (f64::from(c) - expected).powi(2) / expected;
            } else {
                assert_eq!(c, 0, "bin ({x}, {y}) is outside the region");
            }
        }
    }
    // Value stability: the counts depend only on the integer hashes and on exact f32
    // arithmetic (c = −1 + 2u with u = k/2²⁴), so they are the same on every driver; a change
    // of the hash or of the seeding shows here and must be announced.
    let row: Vec<u32> = (4..12).map(|x| d.histogram.get(x, 4).unwrap()).collect();
    eprintln!("hashed sample counts of row 4: {row:?}");
    assert_eq!(row, GOLDEN_ROW, "the GPU's sample stream changed");
    // 63 degrees of freedom: mean 63, standard deviation √126 ≈ 11.2; six deviations.
    eprintln!("chi-square of the hashed samples over 64 bins: {chi2:.1} (63 degrees of freedom)");
    assert!(chi2 < 63.0 + 6.0 * 126f64.sqrt(), "chi-square {chi2}");
}

#[test]
fn rotated_views_bin_as_on_the_cpu() {
    let Some(kernel) = kernel() else { return };
    let fern = Preset2::Fern.ifs();
    let view = Viewport::new(Complex64::new(0.25, 5.0), 8.0, 96, 96)
        .unwrap()
        .with_rotation(0.7)
        .unwrap();
    let n = 1_000_000;
    let settings = ChaosSettings::new(n).with_seed(8);
    let gpu = kernel.chaos_game(&fern, &settings, &view).unwrap();
    let cpu1 = fern.histogram(&settings, &view).unwrap();
    let cpu2 = fern.histogram(&settings.with_seed(9), &view).unwrap();
    let (p1, p2, q) = (coarse(&cpu1, 16), coarse(&cpu2, 16), coarse(&gpu, 16));
    let floor = tv(&p1, &p2);
    let bound = 2.0 * floor + iid_bound(p1.len(), cpu1.total(), gpu.total());
    let d = tv(&p1, &q);
    eprintln!("rotated fern: TV(GPU, CPU) = {d:.4}, TV(CPU seeds) = {floor:.4}, bound {bound:.4}");
    assert!(d <= bound, "TV {d} over {bound}");
    let share = |h: &Histogram| h.total() as f64 / n as f64;
    assert!((share(&gpu) - share(&cpu1)).abs() < 0.005);
}
