//! Where the escape-time pictures are rendered: on the CPU (f64) or through fractal-gpu (f32).

use std::sync::OnceLock;

use fractal_core::Viewport;
use fractal_gpu::{EscapeKernel, GpuContext};

/// The escape kernels on the shared GPU context, compiled on first use.
///
/// # Errors
/// fractal-gpu's errors: no adapter (its message says how to install a software one), a
/// device that cannot be opened, a shader the driver refuses.
pub fn kernel() -> Result<&'static EscapeKernel, fractal_gpu::Error> {
    static KERNEL: OnceLock<Result<EscapeKernel, fractal_gpu::Error>> = OnceLock::new();
    KERNEL
        .get_or_init(|| EscapeKernel::new(&GpuContext::shared()?))
        .as_ref()
        .map_err(Clone::clone)
}

/// Whether `view` is coarse enough for the GPU's f32: its pixels span at least 2⁻¹⁶ of the
/// centre's magnitude (at least 8 bits below the pixel), so zooms up to about 10⁴ at the
/// Mandelbrot set's scale.
pub fn f32_is_enough(view: &Viewport) -> bool {
    view.sample_size() >= view.center().norm().max(1.0) * 2f64.powi(-16)
}

/// Where to render.
#[derive(Clone, Copy, Debug)]
pub enum Backend {
    /// fractal-core on the CPU, in f64.
    Cpu,
    /// fractal-gpu's kernels, in f32.
    Gpu(&'static EscapeKernel),
}

impl Backend {
    /// The GPU when `gpu` is set.
    ///
    /// # Errors
    /// As [`kernel`], when `gpu` is set and no GPU can be used.
    pub fn requested(gpu: bool) -> Result<Self, fractal_gpu::Error> {
        if gpu {
            let kernel = kernel()?;
            println!("rendering on {}", kernel.context().describe());
            Ok(Self::Gpu(kernel))
        } else {
            Ok(Self::Cpu)
        }
    }

    /// The GPU if an adapter can be opened, else the CPU; says which on standard output.
    pub fn preferred() -> Self {
        match kernel() {
            Ok(kernel) => {
                println!("escape-time pictures on {}", kernel.context().describe());
                Self::Gpu(kernel)
            }
            Err(e) => {
                println!("escape-time pictures on the CPU ({e})");
                Self::Cpu
            }
        }
    }

    /// `CPU` or `GPU: <adapter>`.
    pub fn describe(&self) -> String {
        match self {
            Self::Cpu => "CPU (f64)".to_owned(),
            Self::Gpu(kernel) => format!("GPU (f32): {}", kernel.context().describe()),
        }
    }
}
