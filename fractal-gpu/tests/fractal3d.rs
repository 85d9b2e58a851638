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
/// distance where it exceeds 1: the issue's [`TOLERANCE`]. Its triplex power goes through
/// `acos`, `atan2`, `pow`, `sin`, `cos` and `ln`, which the kernel computes with its own f32
/// functions (fractal3d.wgsl's "Mandelbulb math" block, within 2 ulp of libm's, see
/// `tests/mandelbulb_math.rs`) rather than WGSL's built-ins, specified only to 4096 ulp or 2⁻¹¹
/// absolute (with the built-ins lavapipe reached 5.8·10⁻⁴ here). Measured on lavapipe with
/// its own functions: up to 2.4·10⁻⁷ here, 5.3·10⁻⁶ over 936 000 points of 60 bulbs.
const MANDELBULB_TOLERANCE: f32 = TOLERANCE;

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
            // The estimate jumps where an orbit crosses the escape radius at another step,
            // and a last-ulp difference anywhere in the orbit can move a point that lies
            // within rounding of such a level across it: only such points are exempt
            // (none of the measured runs needed it since the kernel's own math functions).
            prop_assert!(common::on_a_level_boundary(&m, p), "{m:?} at {p:?}: CPU {c}, GPU {g}");
        }
        record(3, "Mandelbulb (away from level boundaries)", worst);
    }
}

/// Mandelbulbs of five powers, three iteration counts and both derivatives over two fixed
/// grids (one across the whole bulb, one finer near its surface): the deterministic
/// counterpart of `mandelbulbs_match_the_cpu`, 936 000 points. With WGSL's built-in `acos`,
/// `atan2`, `pow`, `sin`, `cos` and `log` lavapipe reached 4.3·10⁻³ here (14% of the points
/// beyond 10⁻⁵); with the kernel's own functions 5.3·10⁻⁶, and no point needed the
/// level-boundary exemption.
#[test]
fn mandelbulbs_match_the_cpu_over_fixed_grids() {
    let Some(kernel) = kernel() else { return };
    let (mut worst, mut boundary, mut points) = (0.0f32, 0usize, 0usize);
    for power in [2.0, 3.5, 5.25, 8.0, 9.7] {
        for iterations in [3u32, 7, 11] {
            for strict in [false, true] {
                let m = Mandelbulb::new(power)
                    .and_then(|m| m.with_iterations(iterations))
                    .expect("valid parameters")
                    .with_strict_derivative(strict);
                for (origin, s) in [([-1.3, -1.2, -1.25], 0.1), ([-0.4, -0.35, -0.3], 0.03)] {
                    let grid = Grid3 {
                        origin,
                        spacing: [s * 1.01, s * 0.99, s],
                        dims: [26, 25, 24],
                    };
                    let gpu = kernel.distances(&m, &grid).expect("the GPU evaluates");
                    for (p, g) in grid.points().into_iter().zip(gpu) {
                        points += 1;
                        let c = DistanceEstimator::<f32>::distance(&m, p);
                        let d = (c - g).abs() / c.abs().max(1.0);
                        if d <= MANDELBULB_TOLERANCE {
                            worst = worst.max(d);
                            continue;
                        }
                        assert!(
                            common::on_a_level_boundary(&m, p),
                            "{m:?} at {p:?}: CPU {c}, GPU {g}"
                        );
                        boundary += 1;
                    }
                }
            }
        }
    }
    eprintln!(
        "Mandelbulb, fixed grids: {points} points, max |Δ| / max(1, |d|) = {worst:.3e}; \
         {boundary} points on a level boundary beyond the bound"
    );
    assert!(
        boundary * 1000 <= points,
        "{boundary} of {points} points exempt"
    );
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
    // A cap below one slice still dispatches one slice per tile.
    let slices = Fractal3dKernel::new(kernel_context(kernel))
        .expect("compiles")
        .with_tile_bytes(1);
    let whole = kernel.distances(&m, &grid).expect("evaluates");
    let tiled = small.distances(&m, &grid).expect("evaluates in 6 tiles");
    let sliced = slices.distances(&m, &grid).expect("evaluates in 17 tiles");
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert!(bits(&whole) == bits(&tiled), "tiled distances differ");
    assert!(
        bits(&whole) == bits(&sliced),
        "distances slice by slice differ"
    );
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
    // A finite spacing whose coordinates overflow f32.
    let overflow = Grid3 {
        origin: [0.0; 3],
        spacing: [1e300, 1.0, 1.0],
        dims: [2, 2, 2],
    };
    assert!(matches!(
        kernel.distances(&m, &overflow),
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
