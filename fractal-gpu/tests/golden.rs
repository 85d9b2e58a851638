//! Golden images: small pictures of the escape-time, noise and 3D fractal kernels at fixed
//! parameters, committed under `tests/golden/` (`escape_*.png`, `noise_*.png`,
//! `fractal3d_*.png`), against which both the GPU and the CPU are checked.
//!
//! Each golden is the CPU crate's f32 output (fractal-core's `render_rgba::<f32>` for the
//! escape-time pictures, fractal-noise's `fill_grid` and fractal-core's `distance_batch`
//! mapped to grey for the others), written once and pinned: the test does not regenerate it,
//! so a change in either the GPU kernels or the CPU crates shows up as a failure here. Each
//! test checks
//!
//! - that the CPU still reproduces its golden (drift of the CPU crates, which are the GPU's
//!   oracle, is caught even on a machine without an adapter), and
//! - that the GPU reproduces it, with the tolerances for images: in every channel
//!   the mean absolute difference at most 1/255, and at least 99% of the pixels within 2/255
//!   in every channel.
//!
//! Both checks use those tolerances (the CPU check is not exact equality, because
//! fractal-noise picks its SIMD level at run time and fractal-core's f32 colourings go through
//! `powf`, whose last bit is not specified across platforms); the measured numbers are
//! printed (`--nocapture`).
//!
//! To regenerate the goldens after an intended change of the CPU crates, run
//! `FRACTAL_GPU_BLESS=1 cargo test -p fractal-gpu --test golden`: it writes the CPU's images
//! (and then still checks the GPU against them). Without an adapter the GPU half says it was
//! skipped and passes, unless `FRACTAL_GPU_REQUIRE=1` is set.

mod common;

use std::sync::OnceLock;

use common::images::{bless, read_golden, verdict, write_golden};
use fractal_core::{
    Colouring, Complex64, DistanceEstimator, Kifs, Mandelbrot, Mandelbulb, Palette, RgbaImage,
    Viewport, render_rgba,
};
use fractal_gpu::{Fractal3dKernel, GpuDistanceEstimator, GpuNoise, Grid3};
use fractal_noise::{Fbm, Grid, Noise, NoiseExt, Octaves, Perlin, Ridged, Simplex, Worley};

/// Width and height of every golden.
const W: u32 = 96;
const H: u32 = 64;

/// `values` (row-major, `W × H`) mapped linearly from `[lo, hi]` to grey, clamped; NaN is
/// drawn red so it cannot pass as a value.
fn grey(values: &[f32], lo: f32, hi: f32) -> RgbaImage {
    let mut rgba = Vec::with_capacity(values.len() * 4);
    for &v in values {
        if v.is_nan() {
            rgba.extend_from_slice(&[255, 0, 0, 255]);
        } else {
            let u = ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
            let g = (u * 255.0).round() as u8;
            rgba.extend_from_slice(&[g, g, g, 255]);
        }
    }
    RgbaImage::from_rgba8(W, H, rgba).expect("W × H pixels")
}

/// [`verdict`], failing the test on a failure.
fn check(name: &str, who: &str, picture: &RgbaImage, golden: &RgbaImage) {
    if let Err(e) = verdict(name, who, picture, golden) {
        panic!("{e}");
    }
}

/// The whole protocol for one golden: the CPU picture is blessed or checked against the
/// golden; then, if there is an adapter, the GPU picture (from `gpu`) is checked against it.
fn golden(name: &str, cpu: &RgbaImage, gpu: impl FnOnce() -> Option<RgbaImage>) {
    if bless() {
        write_golden(name, cpu);
    }
    let reference = read_golden(name);
    check(name, "CPU", cpu, &reference);
    if let Some(picture) = gpu() {
        check(name, "GPU", &picture, &reference);
    }
}

// ---------------------------------------------------------------------------------------
// Escape time.

fn escape_golden<F>(name: &str, fractal: &F, view: &Viewport, colouring: &Colouring)
where
    F: fractal_gpu::GpuEscapeTime + fractal_core::EscapeTime<f32> + Sync,
{
    let cpu = render_rgba::<f32, _>(fractal, view, colouring).expect("the CPU renders");
    golden(name, &cpu, || {
        let kernel = common::escape_kernel()?;
        Some(
            kernel
                .rgba(fractal, view, colouring)
                .expect("the GPU renders"),
        )
    });
}

/// The Mandelbrot set, whole, 256 iterations, smooth colouring with the default palette.
#[test]
fn escape_mandelbrot_smooth() {
    let m = Mandelbrot::new().with_max_iterations(256).expect("valid");
    let view = Viewport::new(Complex64::new(-0.75, 0.0), 2.6, W, H).expect("valid");
    escape_golden("escape_mandelbrot_smooth", &m, &view, &Colouring::default());
}

/// The Julia set of `c = −0.8 + 0.156i`, 300 iterations, distance shading on the `ocean`
/// palette.
#[test]
fn escape_julia_distance() {
    let j = Mandelbrot::new()
        .julia(Complex64::new(-0.8, 0.156))
        .expect("valid")
        .with_max_iterations(300)
        .expect("valid");
    let view = Viewport::new(Complex64::new(0.0, 0.0), 2.4, W, H).expect("valid");
    let colouring = Colouring::distance(Palette::named("ocean").expect("a palette"), 1.0);
    escape_golden("escape_julia_distance", &j, &view, &colouring);
}

// ---------------------------------------------------------------------------------------
// Noise.

fn noise_golden<N, const D: usize>(name: &str, noise: &N, grid: &Grid<D>, range: [f32; 2])
where
    N: GpuNoise<D> + Noise<D>,
{
    let cpu = grey(&noise.fill_grid(grid), range[0], range[1]);
    golden(name, &cpu, || {
        let kernel = common::noise_kernel()?;
        let values = kernel.fill_grid(noise, grid).expect("the GPU fills");
        Some(grey(&values, range[0], range[1]))
    });
}

/// Six octaves of simplex FBM (seed 3) over 6 × 4 base cells, from [−0.75, 0.75] to grey.
#[test]
fn noise_fbm_simplex() {
    let fbm = Fbm::new(Simplex::new(3), Octaves::new(6).expect("valid"));
    let step = 6.0 / f64::from(W);
    let grid = Grid::new(
        [0.5 * step, 0.5 * step],
        [step, step],
        [W as usize, H as usize],
    )
    .expect("valid");
    noise_golden("noise_fbm_simplex", &fbm, &grid, [-0.75, 0.75]);
}

/// A plane `z = 2.25` of four octaves of ridged Perlin (seed 5) in 3D, over 4 × 2.7 base
/// cells, from [0, bound] to grey.
#[test]
fn noise_ridged_perlin_3d() {
    let ridged = Ridged::new(Perlin::new(5), Octaves::new(4).expect("valid"));
    let step = 4.0 / f64::from(W);
    let grid = Grid::new(
        [0.25, -1.0, 2.25],
        [step, step, 1.0],
        [W as usize, H as usize, 1],
    )
    .expect("valid");
    let bound = Noise::<3>::bound(&ridged);
    noise_golden("noise_ridged_perlin_3d", &ridged, &grid, [0.0, bound]);
}

/// Worley F1 (seed 9, Euclidean, default jitter) over 8 × 5.3 cells, from [0, bound] to grey.
#[test]
fn noise_worley() {
    let worley = Worley::new(9);
    let step = 8.0 / f64::from(W);
    let grid = Grid::new([0.0, 0.0], [step, step], [W as usize, H as usize]).expect("valid");
    let bound = Noise::<2>::bound(&worley);
    noise_golden("noise_worley", &worley, &grid, [0.0, bound]);
}

// ---------------------------------------------------------------------------------------
// 3D fractals.

fn fractal3d_kernel() -> Option<&'static Fractal3dKernel> {
    static KERNEL: OnceLock<Option<Fractal3dKernel>> = OnceLock::new();
    KERNEL
        .get_or_init(|| {
            let gpu = common::gpu()?;
            eprintln!("GPU tests on {}", gpu.describe());
            Some(Fractal3dKernel::new(&gpu).expect("the 3D fractal kernel compiles"))
        })
        .as_ref()
}

/// The distance estimate of `fractal` over the plane `z = z` of `[−half·1.5, half·1.5] ×
/// [−half, half]` (sample centres), from [0, `far`] to grey (so the set is black).
fn fractal3d_golden<F>(name: &str, fractal: &F, half: f64, z: f64, far: f32)
where
    F: GpuDistanceEstimator,
{
    let step = 2.0 * half / f64::from(H);
    let grid = Grid3 {
        origin: [
            -step * f64::from(W) / 2.0 + 0.5 * step,
            -half + 0.5 * step,
            z,
        ],
        spacing: [step, step, 1.0],
        dims: [W, H, 1],
    };
    let points = grid.points();
    let mut cpu = vec![0.0f32; points.len()];
    DistanceEstimator::<f32>::distance_batch(fractal, &points, &mut cpu);
    golden(name, &grey(&cpu, 0.0, far), || {
        let kernel = fractal3d_kernel()?;
        let d = kernel.distances(fractal, &grid).expect("the GPU evaluates");
        Some(grey(&d, 0.0, far))
    });
}

/// The power-8 Mandelbulb (12 iterations) sliced at `z = 0.1`, distances up to 0.5.
#[test]
fn fractal3d_mandelbulb_slice() {
    let bulb = Mandelbulb::new(8.0)
        .expect("valid")
        .with_iterations(12)
        .expect("valid");
    fractal3d_golden("fractal3d_mandelbulb_slice", &bulb, 1.3, 0.1, 0.5);
}

/// The Menger sponge (6 iterations) sliced at `z = 0.3`, distances up to 0.3.
#[test]
fn fractal3d_menger_slice() {
    let menger = Kifs::menger_sponge().with_iterations(6).expect("valid");
    fractal3d_golden("fractal3d_menger_slice", &menger, 1.2, 0.3, 0.3);
}

// ---------------------------------------------------------------------------------------
// The comparison itself.

/// The checks fail where they should: a picture with 2% of its pixels 3 levels off in one
/// channel (98% close), and one 2 levels off everywhere in one channel (all close, but a
/// mean of 2/255), are both rejected; one 1 level off everywhere passes.
#[test]
fn the_tolerances_reject_changed_pictures() {
    let golden = read_golden("escape_mandelbrot_smooth");
    let changed = |every: usize, by: u8| {
        let mut bytes = golden.as_bytes().to_vec();
        for (k, px) in bytes.chunks_exact_mut(4).enumerate() {
            if k % every == 0 {
                px[1] = if px[1] >= 128 { px[1] - by } else { px[1] + by };
            }
        }
        RgbaImage::from_rgba8(golden.width(), golden.height(), bytes).expect("the same size")
    };
    let sparse = verdict("sparse", "test", &changed(50, 3), &golden);
    assert!(sparse.is_err(), "2% of pixels 3 levels off must fail");
    let dense = verdict("dense", "test", &changed(1, 2), &golden);
    assert!(dense.is_err(), "a mean of 2/255 must fail");
    let slight = verdict("slight", "test", &changed(1, 1), &golden);
    assert_eq!(slight, Ok(([0.0, 1.0, 0.0, 0.0], 1.0)));
}
