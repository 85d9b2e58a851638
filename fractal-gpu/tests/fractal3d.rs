//! The 3D fractal kernel against fractal-core's f32 estimators on random parameters and
//! grids (proptest), tiling, and bad input.
//!
//! Without an adapter these tests say they were skipped and pass, unless
//! `FRACTAL_GPU_REQUIRE=1` is set.

mod common;

use std::sync::{Mutex, OnceLock, PoisonError};

use fractal_core::{
    DistanceEstimator, JuliaPower, Kifs, Mandelbox, Mandelbulb, Quaternion64, QuaternionJulia,
};
use fractal_gpu::{Error, Fractal3dKernel, GpuDistanceEstimator, Grid3};
use glam::DQuat;
use proptest::prelude::*;

/// The bound on distances.
const TOLERANCE: f32 = 1e-5;

/// The Mandelbulb's bound away from the estimate's level boundaries, relative to the
/// distance where it exceeds 1: its triplex power goes through `acos`, `atan2`, `pow`, `sin`
/// and `cos`, which WGSL specifies only to 4096 ulp or 2⁻¹¹ absolute (for `sin` and `cos` of
/// the angles `nθ`, up to about 30 radians here), and the strict derivative divides by
/// `sin θ`, so one step can carry the specification's 2⁻¹¹ into the estimate: the bound is
/// twice that. Measured on lavapipe: up to 4.9·10⁻⁴. The other estimators stay within
/// [`TOLERANCE`].
const MANDELBULB_TOLERANCE: f32 = 1.0 / 1024.0;

fn kernel() -> Option<&'static Fractal3dKernel> {
    static KERNEL: OnceLock<Option<Fractal3dKernel>> = OnceLock::new();
    KERNEL
        .get_or_init(|| {
            let gpu = common::gpu()?;
            Some(Fractal3dKernel::new(&gpu).expect("the 3D fractal kernel compiles"))
        })
        .as_ref()
}

/// The worst difference seen per estimator, printed as the tests go.
static WORST: Mutex<[f32; 4]> = Mutex::new([0.0; 4]);

/// The largest |GPU − CPU| over `grid`, and the share of points beyond [`TOLERANCE`].
fn difference<F: GpuDistanceEstimator>(f: &F, grid: &Grid3) -> Option<(f32, f64)> {
    let kernel = kernel()?;
    let gpu = kernel.distances(f, grid).expect("the GPU evaluates");
    let points = grid.points();
    let mut cpu = vec![0.0f32; points.len()];
    DistanceEstimator::<f32>::distance_batch(f, &points, &mut cpu);
    let mut worst = 0.0f32;
    let mut beyond = 0usize;
    for (a, b) in gpu.iter().zip(&cpu) {
        let d = (a - b).abs();
        // Equal infinities and NaNs count as agreeing; one-sided ones as a failure.
        let d = if a == b || (a.is_nan() && b.is_nan()) {
            0.0
        } else if d.is_nan() {
            f32::INFINITY
        } else {
            d
        };
        worst = worst.max(d);
        beyond += usize::from(d > TOLERANCE);
    }
    Some((worst, beyond as f64 / gpu.len() as f64))
}

/// Whether points within 10⁻⁴ of `p` (relative, along each axis) leave the orbit's escape at
/// different steps: there the estimate is discontinuous, and any rounding decides it.
fn on_a_level_boundary<F: DistanceEstimator<f32>>(f: &F, p: [f32; 3]) -> bool {
    let k = f.estimate(p).iterations;
    (0..3).any(|axis| {
        [-1e-4f32, 1e-4].iter().any(|&e| {
            let mut q = p;
            q[axis] += e * q[axis].abs().max(1e-3);
            f.estimate(q).iterations != k
        })
    })
}

fn record(kind: usize, name: &str, worst: f32) {
    let mut all = WORST.lock().unwrap_or_else(PoisonError::into_inner);
    all[kind] = all[kind].max(worst);
    eprintln!(
        "{name}: max |Δ| {worst:.3e} (worst so far {:.3e})",
        all[kind]
    );
}

fn grid() -> impl Strategy<Value = Grid3> {
    (
        prop::array::uniform3(-1.6..1.6f64),
        prop::array::uniform3(0.01..0.2f64),
    )
        .prop_map(|(origin, spacing)| Grid3 {
            origin,
            spacing,
            dims: [7, 6, 5],
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn quaternion_julia_sets_match_the_cpu(c in prop::array::uniform4(-0.8..0.8f64), cube in any::<bool>(),
        slice in -0.3..0.3f64, iterations in 2u32..16, grid in grid()) {
        let power = if cube { JuliaPower::Cube } else { JuliaPower::Square };
        let j = QuaternionJulia::new(Quaternion64::new(c[0], c[1], c[2], c[3]))?
            .with_power(power).with_slice(slice)?.with_iterations(iterations)?;
        if let Some((worst, _)) = difference(&j, &grid) {
            record(0, "quaternion Julia", worst);
            prop_assert!(worst <= TOLERANCE, "{j:?} over {grid:?}: {worst:e}");
        }
    }

    #[test]
    fn kifs_match_the_cpu(menger in any::<bool>(), iterations in 1u32..9,
        axis in prop::array::uniform3(-1.0..1.0f64), angle in prop_oneof![Just(0.0), -1.0..1.0f64],
        grid in grid()) {
        let base = if menger { Kifs::menger_sponge() } else { Kifs::sierpinski_tetrahedron() };
        let axis = glam::DVec3::from_array(axis);
        let rotation = if angle == 0.0 || axis.length() < 1e-3 { DQuat::IDENTITY }
            else { DQuat::from_axis_angle(axis.normalize(), angle) };
        let k = base.with_rotation(rotation)?.with_iterations(iterations)?;
        if let Some((worst, _)) = difference(&k, &grid) {
            record(1, "KIFS", worst);
            prop_assert!(worst <= TOLERANCE, "{k:?} over {grid:?}: {worst:e}");
        }
    }

    #[test]
    fn mandelboxes_match_the_cpu(scale in prop_oneof![-3.0..-1.5f64, 1.5..3.0f64], iterations in 2u32..16,
        grid in grid()) {
        let m = Mandelbox::new(scale, 1.0, 0.5, 1.0)?.with_iterations(iterations)?;
        if let Some((worst, _)) = difference(&m, &grid) {
            record(2, "Mandelbox", worst);
            prop_assert!(worst <= TOLERANCE, "{m:?} over {grid:?}: {worst:e}");
        }
    }

    #[test]
    fn mandelbulbs_match_the_cpu(power in 2.0..10.0f64, iterations in 2u32..12, strict in any::<bool>(),
        grid in grid()) {
        let m = Mandelbulb::new(power)?.with_iterations(iterations)?.with_strict_derivative(strict);
        let Some(kernel) = kernel() else { return Ok(()) };
        let gpu = kernel.distances(&m, &grid).expect("the GPU evaluates");
        let mut worst = 0.0f32;
        for (p, g) in grid.points().into_iter().zip(gpu) {
            let c = DistanceEstimator::<f32>::distance(&m, p);
            // Relative to the distance beyond 1: far from the set the estimate is |p|-sized.
            let d = (c - g).abs() / c.abs().max(1.0);
            if d <= MANDELBULB_TOLERANCE {
                worst = worst.max(d);
                continue;
            }
            // The estimate jumps where an orbit crosses the escape radius at another step;
            // GPU rounding moves points across such a level by about 10⁻⁵ of their size.
            prop_assert!(on_a_level_boundary(&m, p), "{m:?} at {p:?}: CPU {c}, GPU {g}");
        }
        record(3, "Mandelbulb (away from level boundaries)", worst);
    }
}

#[test]
fn tiles_do_not_change_the_distances() {
    let Some(kernel) = kernel() else {
        return;
    };
    let grid = Grid3::cube(-1.2, 1.2, 17);
    let small = Fractal3dKernel::new(kernel_context(kernel))
        .expect("compiles")
        .with_tile_bytes(17 * 17 * 4 * 3);
    let m = Mandelbulb::default();
    let whole = kernel.distances(&m, &grid).expect("evaluates");
    let tiled = small.distances(&m, &grid).expect("evaluates in 6 tiles");
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert!(bits(&whole) == bits(&tiled), "tiled distances differ");
}

fn kernel_context(_: &Fractal3dKernel) -> &'static fractal_gpu::GpuContext {
    static GPU: OnceLock<fractal_gpu::GpuContext> = OnceLock::new();
    GPU.get_or_init(|| fractal_gpu::GpuContext::shared().expect("the adapter the kernel runs on"))
}

#[test]
fn bad_grids_are_errors_before_anything_is_allocated() {
    let Some(kernel) = kernel() else {
        return;
    };
    let m = Mandelbulb::default();
    let huge = Grid3::cube(-1.0, 1.0, 1 << 10);
    assert!(matches!(
        kernel.distances(&m, &huge),
        Err(Error::LimitExceeded {
            what: "grid points",
            ..
        })
    ));
    let nan = Grid3 {
        origin: [f64::NAN, 0.0, 0.0],
        spacing: [0.1; 3],
        dims: [2, 2, 2],
    };
    assert!(matches!(
        kernel.distances(&m, &nan),
        Err(Error::Unsupported(_))
    ));
    let empty = Grid3 {
        dims: [0, 4, 4],
        ..Grid3::cube(-1.0, 1.0, 4)
    };
    assert_eq!(
        kernel.distances(&m, &empty).expect("nothing to do"),
        Vec::<f32>::new()
    );
}
