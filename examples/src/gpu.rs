//! Where the examples compute: on the CPU or through fractal-gpu. The shared `--gpu` glue.
//!
//! - Escape-time pictures: [`Backend`] (fractal-core in f64, or fractal-gpu's escape kernels in
//!   f32), used by the `mandelbrot`, `julia`, `burning_ship`, `newton` examples and the gallery.
//! - Noise fields: [`NoiseBackend`] (fractal-noise's parallel grid fills, or fractal-gpu's
//!   noise kernels, which give the same values within 10⁻⁵), used by the `noise`, `terrain`
//!   and `caves` examples.
//! - 3D fractal distance grids: [`fractal3d_kernel`].
//! - Anything else on the shared context: [`requested`] (a kernel or renderer built on it) and
//!   [`context_requested`], which fall back to the CPU (with a warning) when no adapter can be
//!   opened.
//! - Examples without a GPU path: [`NoGpuPath`], the error their `--gpu` returns.
//!
//! The kernels are compiled once per process, on first use, on fractal-gpu's shared context.

use std::error::Error;
use std::fmt;
use std::sync::OnceLock;

use fractal_core::Viewport;
use fractal_gpu::{EscapeKernel, Fractal3dKernel, GpuContext, GpuNoise, NoiseKernel};
use fractal_noise::{Grid, Noise, NoiseExt};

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

/// The noise kernels on the shared GPU context, compiled on first use.
///
/// # Errors
/// As [`kernel`].
pub fn noise_kernel() -> Result<&'static NoiseKernel, fractal_gpu::Error> {
    static KERNEL: OnceLock<Result<NoiseKernel, fractal_gpu::Error>> = OnceLock::new();
    KERNEL
        .get_or_init(|| NoiseKernel::new(&GpuContext::shared()?))
        .as_ref()
        .map_err(Clone::clone)
}

/// The 3D fractal distance kernel on the shared GPU context, compiled on first use.
///
/// # Errors
/// As [`kernel`].
pub fn fractal3d_kernel() -> Result<&'static Fractal3dKernel, fractal_gpu::Error> {
    static KERNEL: OnceLock<Result<Fractal3dKernel, fractal_gpu::Error>> = OnceLock::new();
    KERNEL
        .get_or_init(|| Fractal3dKernel::new(&GpuContext::shared()?))
        .as_ref()
        .map_err(Clone::clone)
}

/// The shared GPU context when `gpu` is set and an adapter can be opened (saying which on
/// standard output); `None` when `gpu` is not set, or, after a warning on standard error that
/// says why and that the example goes on on the CPU, when no adapter can be opened.
pub fn context_requested(gpu: bool) -> Option<GpuContext> {
    requested(gpu, |context| Ok(context.clone()))
}

/// What `make` builds on the shared GPU context (a kernel, a renderer) when `gpu` is set and
/// both the adapter and `make` succeed, saying which adapter on standard output; `None` when
/// `gpu` is not set, or, after a warning on standard error that says why and that the
/// example goes on on the CPU, when either fails.
pub fn requested<K>(
    gpu: bool,
    make: impl FnOnce(&GpuContext) -> Result<K, fractal_gpu::Error>,
) -> Option<K> {
    if !gpu {
        return None;
    }
    match GpuContext::shared().and_then(|context| make(&context).map(|k| (context, k))) {
        Ok((context, made)) => {
            println!("rendering on {}", context.describe());
            Some(made)
        }
        Err(e) => {
            eprintln!("warning: --gpu: no GPU can be used ({e}); rendering on the CPU instead");
            None
        }
    }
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
    /// The GPU when `gpu` is set and one can be used, else the CPU, saying which as
    /// [`requested`] does (so `--gpu` on a machine without an adapter still makes the
    /// picture, and says it did so on the CPU).
    pub fn requested(gpu: bool) -> Self {
        requested(gpu, |_| kernel()).map_or(Self::Cpu, Self::Gpu)
    }

    /// The GPU if an adapter can be opened, else the CPU; says which on standard output.
    pub fn preferred() -> Self {
        match kernel() {
            Ok(kernel) => {
                println!("GPU pictures on {}", kernel.context().describe());
                Self::Gpu(kernel)
            }
            Err(e) => {
                println!("every picture on the CPU ({e})");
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

/// Where noise fields are filled.
#[derive(Clone, Copy, Debug)]
pub enum NoiseBackend {
    /// fractal-noise's grid fills on every CPU core (rayon).
    Cpu,
    /// fractal-gpu's noise kernels: the values of fractal-noise's fills within 10⁻⁵ (bit for
    /// bit where the driver rounds as IEEE does; fractal-gpu's README says how close).
    Gpu(&'static NoiseKernel),
}

impl NoiseBackend {
    /// The GPU when `gpu` is set and an adapter can be opened, else the CPU. With `gpu` set,
    /// says on standard output which adapter fills the fields, or on standard error why it
    /// falls back to the CPU (so an example asked for `--gpu` on a machine without one still
    /// makes its picture, and says it did so on the CPU).
    pub fn requested(gpu: bool) -> Self {
        requested(gpu, |_| noise_kernel()).map_or(Self::Cpu, Self::Gpu)
    }

    /// The GPU if an adapter can be opened, else the CPU; says which on standard output.
    pub fn preferred() -> Self {
        match noise_kernel() {
            Ok(kernel) => {
                println!("noise fields on {}", kernel.context().describe());
                Self::Gpu(kernel)
            }
            Err(e) => {
                println!("noise fields on the CPU ({e})");
                Self::Cpu
            }
        }
    }

    /// Whether this is the GPU.
    pub fn is_gpu(&self) -> bool {
        matches!(self, Self::Gpu(_))
    }

    /// `CPU` or `GPU: <adapter>`.
    pub fn describe(&self) -> String {
        match self {
            Self::Cpu => "CPU".to_owned(),
            Self::Gpu(kernel) => format!("GPU: {}", kernel.context().describe()),
        }
    }

    /// The values of `noise` at every point of `grid`, axis 0 fastest, as fractal-noise's
    /// [`NoiseExt::fill_grid_par`] lays them out.
    ///
    /// # Errors
    /// On the GPU, [`NoiseKernel::fill_grid`]'s errors (a grid too large for the device, a
    /// lattice coordinate beyond its range, a lost device). The CPU fill cannot fail.
    pub fn fill<N, const D: usize>(
        &self,
        noise: &N,
        grid: &Grid<D>,
    ) -> Result<Vec<f32>, fractal_gpu::Error>
    where
        N: GpuNoise<D> + Noise<D> + Sync,
    {
        match self {
            Self::Cpu => Ok(noise.fill_grid_par(grid)),
            Self::Gpu(kernel) => kernel.fill_grid(noise, grid),
        }
    }
}

/// The error of `--gpu` on an example that has no GPU path: which example, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NoGpuPath {
    /// The example's name.
    pub example: &'static str,
    /// Why there is none (what fractal-gpu lacks for it).
    pub reason: &'static str,
}

impl NoGpuPath {
    /// `Err(NoGpuPath { example, reason })` when `gpu` is set, else `Ok(())`: the whole of the
    /// `--gpu` flag of an example without a GPU path.
    ///
    /// # Errors
    /// [`NoGpuPath`] when `gpu` is set.
    pub fn check(gpu: bool, example: &'static str, reason: &'static str) -> Result<(), Self> {
        if gpu {
            Err(Self { example, reason })
        } else {
            Ok(())
        }
    }
}

impl fmt::Display for NoGpuPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the {} example has no GPU path ({}); run it without --gpu",
            self.example, self.reason
        )
    }
}

impl Error for NoGpuPath {}
