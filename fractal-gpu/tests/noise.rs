//! The noise kernel against fractal-noise's grid fills: random seeds, frequencies, octaves,
//! grid origins and spacings for every kernel, sum and warp in 2D and 3D (proptest), bit
//! equality where the arithmetic is exact, tiling, and bad input.
//!
//! Without an adapter these tests say they were skipped and pass, unless
//! `FRACTAL_GPU_REQUIRE=1` is set (CI sets it, with lavapipe installed). Run with
//! `--nocapture` to see the measured maxima.

mod common;

use std::collections::BTreeMap;
use std::sync::Mutex;

use fractal_gpu::{Error, GpuNoise, NoiseKernel};
use fractal_noise::{
    Billow, Fbm, Grid, Hybrid, Metric, Noise, NoiseExt, NoiseGradient, Octaves, Perlin, Ridged,
    Simplex, Turbulence, Value, ValueCubic, Warp, White, Worley, WorleyOutput, warp_offset,
};
use proptest::prelude::*;

/// The largest absolute difference allowed between a GPU value and the CPU's.
const BOUND: f64 = 1e-5;

/// Cases per parity test.
const CASES: u32 = 32;

/// The largest difference seen per kind, and the cases each test has passed.
static WORST: Mutex<BTreeMap<String, f64>> = Mutex::new(BTreeMap::new());
static PASSED: Mutex<BTreeMap<&'static str, u32>> = Mutex::new(BTreeMap::new());

fn record(what: &str, difference: f64) {
    let mut worst = WORST
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let entry = worst.entry(what.to_string()).or_insert(0.0);
    // A NaN difference replaces any recorded one.
    if difference.is_nan() || difference > *entry {
        *entry = difference;
    }
}

/// Counts a passed case of `test`; after the last one, prints the largest differences its
/// kinds (recorded as `"{test}: …"`) reached.
fn passed(test: &'static str) {
    let mut passed = PASSED
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let n = passed.entry(test).or_insert(0);
    *n += 1;
    if *n == CASES && common::noise_kernel().is_some() {
        let worst = WORST
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let prefix = format!("{test}: ");
        for (what, d) in worst.iter().filter(|(w, _)| w.starts_with(&prefix)) {
            eprintln!("{what}: max |GPU − CPU| = {d:.3e}");
        }
    }
}

/// The GPU's fill of `grid` against fractal-noise's, within [`BOUND`]; the largest
/// difference is recorded under `what`.
fn compare<N, const D: usize>(what: &str, noise: &N, grid: &Grid<D>) -> Result<(), TestCaseError>
where
    N: GpuNoise<D> + Noise<D>,
{
    let Some(kernel) = common::noise_kernel() else {
        return Ok(());
    };
    let gpu = kernel
        .fill_grid(noise, grid)
        .map_err(|e| TestCaseError::fail(format!("{what}: {e}")))?;
    let cpu = noise.fill_grid(grid);
    prop_assert_eq!(gpu.len(), cpu.len());
    let (mut worst, mut at) = (0.0f64, 0);
    for (i, (c, g)) in cpu.iter().zip(&gpu).enumerate() {
        let d = (f64::from(*c) - f64::from(*g)).abs();
        // A NaN difference counts as the worst.
        if d.is_nan() || d > worst {
            (worst, at) = (d, i);
        }
    }
    record(what, worst);
    prop_assert!(
        worst <= BOUND,
        "{}: |GPU − CPU| = {:e} at sample {} (CPU {}, GPU {}), grid {:?}",
        what,
        worst,
        at,
        cpu[at],
        gpu[at],
        grid
    );
    Ok(())
}

/// How far one value of a sum may move between the GPU and the CPU before a warp feeds it
/// back: a few ulps of a value near 1 (the sums measure within 6·10⁻⁸; the coordinates the
/// CPU rounds in f64 and the GPU forms exactly can put a point across an f32 rounding
/// boundary).
const SUM_SLACK: f64 = 1.0 / (1u32 << 22) as f64;

/// A first-order estimate of how far `Warp::iterated(noise, warp, a, iterations)` at `p` moves
/// when each value of its sums moves by [`SUM_SLACK`]: the warp adds its values, times `a`,
/// to the coordinates it samples next, so a difference grows by `|a|·|∇W|` per iteration and
/// by `|a|·|∇N|` at the end (the local gradients at the CPU's points, from fractal-noise's
/// analytic gradients).
fn warp_sensitivity<N, W, const D: usize>(
    noise: &N,
    warp: &W,
    a: f64,
    iterations: u32,
    p: [f64; D],
) -> f64
where
    N: NoiseGradient<D>,
    W: NoiseGradient<D>,
{
    let norm = |g: [f32; D]| g.iter().map(|x| f64::from(*x).powi(2)).sum::<f64>().sqrt();
    let mut d = [0.0f64; D];
    let mut e = 0.0f64;
    for i in 0..iterations as usize {
        let mut next = [0.0f64; D];
        let mut e2 = 0.0f64;
        for (c, v) in next.iter_mut().enumerate() {
            let q: [f64; D] = core::array::from_fn(|k| (p[k] + a * d[k]) + warp_offset(i, c, k));
            let g = warp.sample_gradient(q);
            *v = f64::from(g.value);
            let ec = norm(g.gradient) * a.abs() * e + SUM_SLACK;
            e2 += ec * ec;
        }
        d = next;
        e = e2.sqrt();
    }
    let q: [f64; D] = core::array::from_fn(|k| p[k] + a * d[k]);
    norm(noise.sample_gradient(q).gradient) * a.abs() * e + SUM_SLACK
}

/// [`compare`] for a warp of sums, whose bound at each sample is [`BOUND`] plus four times
/// its [`warp_sensitivity`]: where the warp's own gradients amplify an ulp of its inner values
/// past 10⁻⁵, no f32 evaluation (the CPU's included) is determined that closely.
fn compare_warp<N, W, const D: usize>(
    what: &str,
    (noise, warp, a, iterations): (&N, &W, f64, u32),
    grid: &Grid<D>,
) -> Result<(), TestCaseError>
where
    N: NoiseGradient<D> + GpuNoise<D> + Clone,
    W: NoiseGradient<D> + GpuNoise<D> + Clone,
    Warp<N, W>: GpuNoise<D> + Noise<D>,
{
    let Some(kernel) = common::noise_kernel() else {
        return Ok(());
    };
    let warped = Warp::iterated(noise.clone(), warp.clone(), a, iterations).expect("valid");
    let gpu = kernel
        .fill_grid(&warped, grid)
        .map_err(|e| TestCaseError::fail(format!("{what}: {e}")))?;
    let cpu = warped.fill_grid(grid);
    prop_assert_eq!(gpu.len(), cpu.len());
    let size = grid.size();
    let mut worst = 0.0f64;
    for (l, (c, g)) in cpu.iter().zip(&gpu).enumerate() {
        let mut rest = l;
        let index: [usize; D] = core::array::from_fn(|k| {
            let i = rest % size[k];
            rest /= size[k];
            i
        });
        let p = grid.point(index);
        let d = (f64::from(*c) - f64::from(*g)).abs();
        let bound = BOUND + 4.0 * warp_sensitivity(noise, warp, a, iterations, p);
        prop_assert!(
            d <= bound,
            "{}: |GPU − CPU| = {:e} over {:e} at sample {} (CPU {}, GPU {}), grid {:?}",
            what,
            d,
            bound,
            l,
            c,
            g,
            grid
        );
        worst = worst.max(d);
    }
    record(what, worst);
    Ok(())
}

/// Origins near 0, at 10³ and out to `far`, steps of either sign.
fn origin(far: f64) -> impl Strategy<Value = f64> {
    prop_oneof![-10.0..10.0f64, -1e3..1e3f64, -far..far]
}

/// Random 2D grids of up to 24 × 24 points with origins out to `far` (10⁶ for the bare
/// kernels; 10⁴ for the sums and warps, whose octaves take the lattice coordinates up to
/// 10⁸, where the CPU's own f64 rounding of them is still below 10⁻⁸ of a cell; see the
/// README on larger coordinates).
fn grid2(far: f64) -> impl Strategy<Value = Grid<2>> {
    (
        origin(far),
        -1e3..1e3f64,
        0.003..2.0f64,
        -2.0..2.0f64,
        1usize..=24,
        1usize..=24,
    )
        .prop_map(|(x, y, sx, sy, w, h)| Grid::new([x, y], [sx, sy], [w, h]).expect("a valid grid"))
}

/// Random 3D grids of up to 10 × 10 × 8 points, origins as [`grid2`].
fn grid3(far: f64) -> impl Strategy<Value = Grid<3>> {
    (
        origin(far),
        -1e3..1e3f64,
        -1e2..1e2f64,
        0.003..2.0f64,
        -2.0..2.0f64,
        0.01..1.5f64,
        (1usize..=10, 1usize..=10, 1usize..=8),
    )
        .prop_map(|(x, y, z, sx, sy, sz, (w, h, d))| {
            Grid::new([x, y, z], [sx, sy, sz], [w, h, d]).expect("a valid grid")
        })
}

/// How far the origins of the kernels' grids go.
const FAR: f64 = 1e6;
/// How far the origins of the sums' and warps' grids go.
const NEAR: f64 = 1e4;

fn octaves() -> impl Strategy<Value = Octaves> {
    (1u32..=8, 0.01..4.0f64, 1.5..3.0f64, 0.3..0.8f64)
        .prop_map(|(n, f, l, g)| Octaves::with_all(n, f, l, g).expect("valid octaves"))
}

fn worley() -> impl Strategy<Value = Worley> {
    (any::<u64>(), 0..3u8, 0..3u8, 0.0..=1.0f64).prop_map(|(seed, m, o, j)| {
        let metric = [Metric::Euclidean, Metric::Manhattan, Metric::Chebyshev][m as usize];
        let output = [WorleyOutput::F1, WorleyOutput::F2, WorleyOutput::F2MinusF1][o as usize];
        Worley::new(seed)
            .with_metric(metric)
            .with_output(output)
            .with_jitter(j)
            .expect("a jitter in [0, 1]")
    })
}

/// Binds `$k` to kernel number `$kind` among those with analytic gradients (Perlin, simplex,
/// value) of seed `$seed` and evaluates `$body` with it, under the label `$name`.
macro_rules! with_gradient_kernel {
    ($kind:expr, $seed:expr, |$k:ident, $name:ident| $body:expr) => {
        match $kind {
            0 => {
                let ($k, $name) = (Perlin::new($seed), "perlin");
                $body
            }
            1 => {
                let ($k, $name) = (Simplex::new($seed), "simplex");
                $body
            }
            _ => {
                let ($k, $name) = (Value::new($seed), "value");
                $body
            }
        }
    };
}

/// Binds `$k` to kernel number `$kind` (Perlin, simplex, value, cubic value, Worley, white)
/// of seed `$seed` and evaluates `$body` with it, under the label `$name`.
macro_rules! with_kernel {
    ($kind:expr, $seed:expr, $worley:expr, |$k:ident, $name:ident| $body:expr) => {
        match $kind {
            0..=2 => with_gradient_kernel!($kind, $seed, |$k, $name| $body),
            3 => {
                let ($k, $name) = (ValueCubic::new($seed), "value cubic");
                $body
            }
            4 => {
                let ($k, $name) = ($worley, "worley");
                $body
            }
            _ => {
                let ($k, $name) = (White::new($seed), "white");
                $body
            }
        }
    };
}

/// The same for the kernels a warp combines: those of [`with_gradient_kernel`] and Worley.
macro_rules! with_warp_kernel {
    ($kind:expr, $seed:expr, $worley:expr, |$k:ident, $name:ident| $body:expr) => {
        match $kind {
            0..=2 => with_gradient_kernel!($kind, $seed, |$k, $name| $body),
            _ => {
                let ($k, $name) = ($worley, "worley");
                $body
            }
        }
    };
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    #[test]
    fn kernels_match_the_cpu_in_2d(kind in 0..6u8, seed in any::<u64>(), w in worley(),
                                   grid in grid2(FAR)) {
        with_kernel!(kind, seed, w, |k, name| compare(&format!("kernels 2D: {name}"), &k, &grid))?;
        passed("kernels 2D");
    }

    #[test]
    fn kernels_match_the_cpu_in_3d(kind in 0..6u8, seed in any::<u64>(), w in worley(),
                                   grid in grid3(FAR)) {
        with_kernel!(kind, seed, w, |k, name| compare(&format!("kernels 3D: {name}"), &k, &grid))?;
        passed("kernels 3D");
    }

    #[test]
    fn fbm_matches_the_cpu(kind in 0..6u8, seed in any::<u64>(), w in worley(),
                           o in octaves(), g2 in grid2(NEAR), g3 in grid3(NEAR)) {
        with_kernel!(kind, seed, w, |k, name| {
            compare(&format!("fbm: {name} 2D"), &Fbm::new(k, o), &g2)?;
            compare(&format!("fbm: {name} 3D"), &Fbm::new(k, o), &g3)
        })?;
        passed("fbm");
    }

    #[test]
    fn turbulence_and_billow_match_the_cpu(kind in 0..6u8, seed in any::<u64>(), w in worley(),
                                           o in octaves(), g2 in grid2(NEAR), g3 in grid3(NEAR)) {
        with_kernel!(kind, seed, w, |k, name| {
            compare(&format!("turbulence, billow: turbulence {name} 2D"), &Turbulence::new(k, o), &g2)?;
            compare(&format!("turbulence, billow: billow {name} 3D"), &Billow::new(k, o), &g3)
        })?;
        passed("turbulence, billow");
    }

    #[test]
    fn ridged_matches_the_cpu(kind in 0..6u8, seed in any::<u64>(), w in worley(),
                              o in octaves(), offset in 0.5..1.5f64, gain in 0.5..3.0f64,
                              g2 in grid2(NEAR), g3 in grid3(NEAR)) {
        with_kernel!(kind, seed, w, |k, name| {
            let r = Ridged::with_params(k, o, offset, gain).expect("valid parameters");
            compare(&format!("ridged: {name} 2D"), &r, &g2)?;
            compare(&format!("ridged: {name} 3D"), &r, &g3)
        })?;
        passed("ridged");
    }

    #[test]
    fn hybrid_matches_the_cpu(kind in 0..6u8, seed in any::<u64>(), w in worley(),
                              o in octaves(), offset in 0.3..1.0f64,
                              g2 in grid2(NEAR), g3 in grid3(NEAR)) {
        with_kernel!(kind, seed, w, |k, name| {
            let h = Hybrid::with_offset(k, o, offset).expect("valid parameters");
            compare(&format!("hybrid: {name} 2D"), &h, &g2)?;
            compare(&format!("hybrid: {name} 3D"), &h, &g3)
        })?;
        passed("hybrid");
    }

    #[test]
    fn warps_of_kernels_match_the_cpu(noise in 0..4u8, warp in 0..4u8, seeds in any::<(u64, u64)>(),
                                      w in worley(), amplitude in -2.0..2.0f64,
                                      iterations in 1u32..=3, g2 in grid2(NEAR), g3 in grid3(NEAR)) {
        with_warp_kernel!(noise, seeds.0, w, |n, nname| {
            with_warp_kernel!(warp, seeds.1, w, |v, vname| {
                let warped = Warp::iterated(n, v, amplitude, iterations).expect("valid");
                compare(&format!("warp: {nname} by {vname} 2D"), &warped, &g2)?;
                compare(&format!("warp: {nname} by {vname} 3D"), &warped, &g3)
            })
        })?;
        passed("warp");
    }

    #[test]
    fn warps_of_sums_match_the_cpu(kinds in (0..3u8, 0..3u8), seeds in any::<(u64, u64)>(),
                                   on in octaves(), ow in octaves(), amplitude in -1.0..1.0f64,
                                   iterations in 1u32..=2, g2 in grid2(NEAR), g3 in grid3(NEAR)) {
        with_gradient_kernel!(kinds.0, seeds.0, |n, nname| {
            with_gradient_kernel!(kinds.1, seeds.1, |v, vname| {
                let (fn_, fv) = (Fbm::new(n, on), Fbm::new(v, ow));
                let warp = (&fn_, &fv, amplitude, iterations);
                compare_warp(&format!("warp of sums: fbm {nname} by fbm {vname} 2D"), warp, &g2)?;
                compare_warp(&format!("warp of sums: fbm {nname} by fbm {vname} 3D"), warp, &g3)
            })
        })?;
        passed("warp of sums");
    }
}

/// Exact arithmetic gives exact results: the lattice hash and cell split (white noise, value
/// noise at lattice points) and Perlin noise's zeros on the lattice, bit for bit.
#[test]
fn hash_and_cell_split_are_bit_exact() {
    let Some(kernel) = common::noise_kernel() else {
        return;
    };
    for seed in [0u64, 1, 0xDEAD_BEEF, u64::MAX] {
        // Dyadic grids: every coordinate is exact on both sides, far from the origin too.
        for (origin, step) in [
            ([-7.25, 3.5], [0.125, 0.375]),
            ([1.0e6 + 0.5, -2.0e6], [0.75, 0.5]),
            ([-2_147_483_650.0, 4_294_967_000.0], [1.0, 3.0]),
        ] {
            let grid = Grid::new(origin, step, [37, 29]).expect("valid");
            let white = White::new(seed);
            assert_eq!(
                kernel.fill_grid(&white, &grid).expect("fills"),
                white.fill_grid(&grid),
                "white noise, seed {seed}, grid {grid:?}"
            );
        }
        let lattice = Grid::new([-20.0, 5.0, 1.0e5], [1.0, 2.0, 1.0], [9, 8, 7]).expect("valid");
        let value = Value::new(seed);
        assert_eq!(
            kernel.fill_grid(&value, &lattice).expect("fills"),
            value.fill_grid(&lattice),
            "value noise on the lattice, seed {seed}"
        );
        let perlin = Perlin::new(seed);
        let zeros = kernel.fill_grid(&perlin, &lattice).expect("fills");
        assert!(
            zeros.iter().all(|&v| v == 0.0),
            "Perlin noise on the lattice"
        );
    }
}

/// Fills of `noise` over `grid` on the GPU and the CPU have the same bits.
fn same_bits<N, const D: usize>(kernel: &NoiseKernel, what: &str, noise: &N, grid: &Grid<D>)
where
    N: GpuNoise<D> + Noise<D>,
{
    let gpu = kernel.fill_grid(noise, grid).expect("fills");
    let cpu = noise.fill_grid(grid);
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let differing = bits(&gpu)
        .iter()
        .zip(bits(&cpu))
        .filter(|(g, c)| **g != *c)
        .count();
    assert_eq!(
        differing,
        0,
        "{what}: {differing} of {} samples differ",
        cpu.len()
    );
}

/// On lavapipe, which neither reassociates f32 sums nor rounds sqrt and division otherwise
/// than IEEE, every noise is the CPU's bit for bit on grids whose coordinates the CPU's f64
/// rounding cannot move across an f32 rounding boundary (the GPU forms them exactly). A
/// product fused into a sum, or a constant folded into another, would show here long
/// before it reached the 10⁻⁵ bound.
#[test]
fn every_noise_is_bit_exact_on_lavapipe() {
    let Some(kernel) = common::noise_kernel() else {
        return;
    };
    if !kernel.context().adapter_info().name.contains("llvmpipe") {
        eprintln!("skipped: not lavapipe ({})", kernel.context().describe());
        return;
    }
    let g2 = Grid::new([0.31234, -1.7123], [0.3717, 0.2113], [23, 19]).expect("valid");
    let g3 = Grid::new(
        [0.31234, -1.7123, 5.0312],
        [0.3717, 0.2113, 0.1091],
        [9, 8, 7],
    )
    .expect("valid");
    let o = Octaves::with_all(5, 0.7, 2.1, 0.55).expect("valid");
    let w = Worley::new(9)
        .with_metric(Metric::Manhattan)
        .with_output(WorleyOutput::F2MinusF1)
        .with_jitter(0.8)
        .expect("valid");
    for kind in 0..6u8 {
        with_kernel!(kind, 7, w, |k, name| {
            same_bits(kernel, name, &k, &g2);
            same_bits(kernel, name, &k, &g3);
            same_bits(kernel, &format!("fbm {name}"), &Fbm::new(k, o), &g2);
            same_bits(
                kernel,
                &format!("turbulence {name}"),
                &Turbulence::new(k, o),
                &g3,
            );
            same_bits(kernel, &format!("billow {name}"), &Billow::new(k, o), &g2);
            let r = Ridged::with_params(k, o, 0.9, 2.5).expect("valid");
            same_bits(kernel, &format!("ridged {name}"), &r, &g3);
            let h = Hybrid::with_offset(k, o, 0.6).expect("valid");
            same_bits(kernel, &format!("hybrid {name}"), &h, &g2);
        });
    }
    for (n, v) in [(0u8, 1u8), (1, 0), (1, 1), (2, 3), (3, 2)] {
        with_warp_kernel!(n, 3, w, |a, aname| {
            with_warp_kernel!(v, 4, w, |b, bname| {
                let warp = Warp::iterated(a, b, 1.3, 2).expect("valid");
                same_bits(kernel, &format!("warp {aname} by {bname}"), &warp, &g2);
                same_bits(kernel, &format!("warp {aname} by {bname}"), &warp, &g3);
                let sums =
                    Warp::iterated(Fbm::new(a, o), Ridged::new(b, o), 0.7, 2).expect("valid");
                same_bits(
                    kernel,
                    &format!("warp of sums {aname} by {bname}"),
                    &sums,
                    &g3,
                );
            });
        });
    }
}

#[test]
fn tiles_do_not_change_the_result() {
    let Some(kernel) = common::noise_kernel() else {
        return;
    };
    let gpu = kernel.context().clone();
    // One row of 41 samples per dispatch.
    let small = NoiseKernel::new(&gpu)
        .expect("compiles")
        .with_tile_bytes(41 * 4);
    let bytes = |v: &[f32]| bytemuck::cast_slice::<_, u8>(v).to_vec();
    let fbm = Fbm::new(Simplex::new(3), Octaves::new(5).expect("valid"));
    let grid2 = Grid::new([-3.3, 1.7], [0.37, 0.21], [41, 37]).expect("valid");
    let whole = kernel.fill_grid(&fbm, &grid2).expect("fills");
    let tiled = small.fill_grid(&fbm, &grid2).expect("fills in 37 tiles");
    assert!(bytes(&whole) == bytes(&tiled), "tiled 2D values differ");
    let warp = Warp::new(
        Worley::new(5),
        Fbm::new(Perlin::new(6), Octaves::new(3).expect("valid")),
        0.8,
    )
    .expect("valid");
    let grid3 = Grid::new([0.5, -1.5, 2.25], [0.3, 0.4, 0.7], [41, 9, 7]).expect("valid");
    let whole = kernel.fill_grid(&warp, &grid3).expect("fills");
    let tiled = small.fill_grid(&warp, &grid3).expect("fills in 63 tiles");
    assert!(bytes(&whole) == bytes(&tiled), "tiled 3D values differ");
    // Tiles of 5 rows, crossing the 3D grid's slices.
    let five = small.with_tile_bytes(5 * 41 * 4);
    let tiled = five.fill_grid(&warp, &grid3).expect("fills in 13 tiles");
    assert!(bytes(&whole) == bytes(&tiled), "5-row tiles differ");
}

#[test]
fn bad_grids_are_refused_before_anything_is_allocated() {
    // A grid of zero samples cannot be made: fractal-noise refuses it, as it refuses
    // non-finite origins and steps and more than MAX_GRID_SAMPLES points.
    assert!(Grid::new([0.0, 0.0], [1.0, 1.0], [0, 4]).is_err());
    assert!(Grid::new([0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [4, 4, 0]).is_err());
    assert!(Grid::new([f64::NAN, 0.0], [1.0, 1.0], [4, 4]).is_err());
    assert!(Grid::new([0.0, 0.0], [f64::INFINITY, 1.0], [4, 4]).is_err());
    assert!(Grid::new([0.0, 0.0], [1.0, 1.0], [1 << 15, 1 << 14]).is_err());
    let Some(kernel) = common::noise_kernel() else {
        return;
    };
    // Rows wider than a dispatch: more workgroups along x than the device allows.
    let limit = kernel
        .context()
        .limits()
        .max_compute_workgroups_per_dimension as usize;
    let wide = Grid::new([0.0, 0.0], [1.0, 1.0], [limit * 8 + 1, 2]).expect("valid");
    assert!(matches!(
        kernel.fill_grid(&Perlin::new(1), &wide),
        Err(Error::LimitExceeded {
            what: "workgroups along a row",
            ..
        })
    ));
    // Coordinates where an f64 has no fraction left.
    let far = Grid::new([1e300, 0.0], [1.0, 1.0], [4, 4]).expect("valid");
    let err = kernel.fill_grid(&Perlin::new(1), &far);
    assert!(
        matches!(err, Err(Error::LimitExceeded { limit, .. }) if limit == 1 << 51),
        "{err:?}"
    );
    // The octaves can take the coordinates there too: 3³¹ · 10 > 2⁵¹.
    let octaves = Octaves::with_all(32, 1.0, 3.0, 0.5).expect("valid");
    let grid = Grid::new([0.0, 0.0], [1.0, 1.0], [11, 2]).expect("valid");
    assert!(matches!(
        kernel.fill_grid(&Fbm::new(Perlin::new(1), octaves), &grid),
        Err(Error::LimitExceeded { .. })
    ));
    // As can a warp's reach: 2^24 coordinate units of displacement at frequency 2^31.
    let fine = Octaves::with_all(32, 1.0, 2.0, 0.5).expect("valid");
    let fbm = Fbm::new(Perlin::new(1), fine);
    assert!(kernel.fill_grid(&fbm, &grid).is_ok());
    let mild = Warp::new(fbm, Perlin::new(2), 1.0).expect("valid");
    assert!(kernel.fill_grid(&mild, &grid).is_ok());
    let wild = Warp::new(fbm, Perlin::new(2), 1.6e7).expect("valid");
    assert!(matches!(
        kernel.fill_grid(&wild, &grid),
        Err(Error::LimitExceeded { .. })
    ));
}

#[test]
fn non_finite_parameters_are_refused_by_fractal_noise() {
    // The GPU takes fractal-noise's own types, which cannot hold these.
    assert!(
        Octaves::new(1)
            .expect("valid")
            .with_frequency(f64::NAN)
            .is_err()
    );
    assert!(
        Octaves::new(1)
            .expect("valid")
            .with_lacunarity(f64::INFINITY)
            .is_err()
    );
    assert!(Octaves::new(1).expect("valid").with_gain(f64::NAN).is_err());
    assert!(Octaves::new(0).is_err());
    assert!(Worley::new(1).with_jitter(f64::NAN).is_err());
    assert!(Ridged::with_params(Perlin::new(1), Octaves::default(), f64::NAN, 2.0).is_err());
    assert!(Hybrid::with_offset(Perlin::new(1), Octaves::default(), f64::INFINITY).is_err());
    assert!(Warp::new(Perlin::new(1), Perlin::new(2), f64::NAN).is_err());
    assert!(Warp::iterated(Perlin::new(1), Perlin::new(2), 1.0, 0).is_err());
}

/// The setup a user would upload for their own pipeline: one stream per octave, three axis
/// records each, the warp's blocks before the noise's.
#[test]
fn setups_lay_out_one_stream_per_octave() {
    let grid = Grid::new([0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [4, 3, 2]).expect("valid");
    let fbm = Fbm::new(Perlin::new(1), Octaves::new(5).expect("valid"));
    let s = GpuNoise::<3>::noise_setup(&fbm, &grid).expect("fits");
    assert_eq!(s.axes.len(), 5 * 3);
    assert_eq!((s.params.width, s.params.height, s.params.depth), (4, 3, 2));
    assert_eq!((s.params.row_start, s.params.row_count), (0, 6));
    assert_eq!(
        (
            s.params.noise.octaves,
            s.params.noise.stream,
            s.params.iterations
        ),
        (5, 0, 0)
    );
    let warp = Warp::iterated(Simplex::new(2), fbm, 2.0, 3).expect("valid");
    let s = GpuNoise::<3>::noise_setup(&warp, &grid).expect("fits");
    // 3 iterations × 3 components × 5 octaves, then one stream for the simplex noise.
    assert_eq!(s.axes.len(), (3 * 3 * 5 + 1) * 3);
    assert_eq!((s.params.warp.stream, s.params.noise.stream), (0, 45));
    assert_eq!(s.params.noise.displacement[0][..2], [2.0, 0.0]);
    // Simplex streams carry the skew; Perlin's do not.
    assert_ne!(s.axes[45 * 3].skew_step, [0; 4]);
    assert_eq!(s.axes[0].skew_step, [0; 4]);
}
