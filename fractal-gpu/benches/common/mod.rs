//! What the GPU-against-CPU benches share: the kernel under test on the shared context (or,
//! said on standard error, why the GPU cases are left out), the adapter's name, and a
//! one-thread pool for the CPU side.
#![allow(dead_code, reason = "each bench uses a part")]

use fractal_gpu::{Error, GpuContext};

/// The shared context and the kernel `make` builds on it, after printing the adapter; `None`,
/// after saying why, when there is no adapter or the kernel cannot be built.
pub(crate) fn gpu_kernel<K>(
    make: impl FnOnce(&GpuContext) -> Result<K, Error>,
) -> Option<(GpuContext, K)> {
    match GpuContext::shared().and_then(|gpu| make(&gpu).map(|kernel| (gpu, kernel))) {
        Ok((gpu, kernel)) => {
            eprintln!("GPU cases on {}", gpu.describe());
            Some((gpu, kernel))
        }
        Err(e) => {
            eprintln!("GPU cases left out: {e}");
            None
        }
    }
}

/// A rayon pool of one thread: the CPU side runs on one core.
pub(crate) fn one_core() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool")
}
