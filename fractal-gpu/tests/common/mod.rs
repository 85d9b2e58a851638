//! Shared helpers of the GPU tests.
#![allow(dead_code, reason = "each test file uses a part")]

pub(crate) mod images;

use std::sync::OnceLock;

use fractal_gpu::{EscapeKernel, GpuContext, NoiseKernel};

/// `source` parsed and validated by naga (no adapter needed), or naga's message with the
/// source lines it points at.
pub(crate) fn checked_module(source: &str) -> Result<naga::Module, String> {
    let m = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&m)
    .map_err(|e| e.emit_to_string(source))?;
    Ok(m)
}

/// [`checked_module`], failing the test with `name` and naga's message on an error.
pub(crate) fn validate(name: &str, source: &str) -> naga::Module {
    checked_module(source).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The shared context, or `None` (after saying so) when there is no adapter and
/// `FRACTAL_GPU_REQUIRE=1` is not set. With it set, a missing adapter fails the test.
pub(crate) fn gpu() -> Option<GpuContext> {
    match GpuContext::shared() {
        Ok(gpu) => Some(gpu),
        Err(e) => {
            assert!(
                std::env::var("FRACTAL_GPU_REQUIRE").as_deref() != Ok("1"),
                "FRACTAL_GPU_REQUIRE=1 but there is no GPU adapter: {e}"
            );
            eprintln!("skipped: no GPU adapter ({e})");
            None
        }
    }
}

/// The escape kernels, compiled once per test binary.
pub(crate) fn escape_kernel() -> Option<&'static EscapeKernel> {
    static KERNEL: OnceLock<Option<EscapeKernel>> = OnceLock::new();
    KERNEL
        .get_or_init(|| {
            let gpu = gpu()?;
            eprintln!("GPU tests on {}", gpu.describe());
            Some(EscapeKernel::new(&gpu).expect("the escape kernels compile"))
        })
        .as_ref()
}

/// The noise kernels, compiled once per test binary.
pub(crate) fn noise_kernel() -> Option<&'static NoiseKernel> {
    static KERNEL: OnceLock<Option<NoiseKernel>> = OnceLock::new();
    KERNEL
        .get_or_init(|| {
            let gpu = gpu()?;
            eprintln!("GPU tests on {}", gpu.describe());
            Some(NoiseKernel::new(&gpu).expect("the noise kernels compile"))
        })
        .as_ref()
}

/// Whether points within 10⁻⁴ of `p` (relative, along each axis) leave the orbit's escape at
/// different steps: there a 3D fractal's estimate is discontinuous, and any rounding
/// decides it (tests/fractal3d.rs and tests/sdf.rs exempt such points from the Mandelbulb's
/// bound).
pub(crate) fn on_a_level_boundary<F: fractal_core::DistanceEstimator<f32>>(
    f: &F,
    p: [f32; 3],
) -> bool {
    let k = f.estimate(p).iterations;
    (0..3).any(|axis| {
        [-1e-4f32, 1e-4].iter().any(|&e| {
            let mut q = p;
            q[axis] += e * q[axis].abs().max(1e-3);
            f.estimate(q).iterations != k
        })
    })
}
