//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong on the way to or back from the GPU.
///
/// The variants carry the wgpu message as text, so the type is `Clone` and can be kept (the
/// shared context caches a failed start and reports it to every caller).
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// No adapter of the requested backends exists, or the request failed.
    #[error(
        "no GPU adapter on backends {backends}: {reason} (for a software adapter install \
         Mesa's lavapipe, e.g. `apt-get install mesa-vulkan-drivers libvulkan1`)"
    )]
    NoAdapter {
        /// The backends searched, as wgpu names them.
        backends: String,
        /// wgpu's message.
        reason: String,
    },
    /// The adapter refused to open a device (features or limits it does not have).
    #[error("the adapter {adapter} refused a device: {reason}")]
    RequestDevice {
        /// The adapter's name.
        adapter: String,
        /// wgpu's message.
        reason: String,
    },
    /// The device was lost (driver reset, GPU removed, out of memory in the driver).
    #[error("the GPU device was lost: {0}")]
    DeviceLost(String),
    /// A request exceeds a limit of the device or of this crate; nothing was allocated.
    #[error("{what}: {requested} exceeds the limit {limit}")]
    LimitExceeded {
        /// What was too large.
        what: &'static str,
        /// The size asked for.
        requested: u64,
        /// The largest accepted.
        limit: u64,
    },
    /// wgpu reported a validation or out-of-memory error for an operation of this crate.
    #[error("the GPU refused the {during}: {reason}")]
    Gpu {
        /// The operation (pipeline creation, dispatch, read-back).
        during: &'static str,
        /// wgpu's message.
        reason: String,
    },
    /// Reading results back from the GPU failed.
    #[error("reading back from the GPU failed: {0}")]
    ReadBack(String),
    /// A parameter the GPU kernels cannot represent (for instance a gradient with more
    /// stops than the uniform holds).
    #[error("unsupported on the GPU: {0}")]
    Unsupported(String),
    /// An error of the CPU crate whose parameters were given.
    #[error(transparent)]
    Core(#[from] fractal_core::Error),
    /// An error of fractal-sdf for the parameters given (render settings, image sizes).
    #[error(transparent)]
    Sdf(#[from] fractal_sdf::Error),
}
