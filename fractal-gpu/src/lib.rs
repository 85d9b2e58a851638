#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod context;
mod density;
mod dispatch;
mod error;
mod escape;
mod fractal3d;
pub mod layout;
mod noise;
mod raymarch;
mod sdf;
mod tile;
pub mod wgsl;

pub use context::{ContextOptions, GpuContext};
pub use density::{
    DEFAULT_CHAIN_LENGTH, DensityKernel, GpuAttractor, MAX_GIVEN_SAMPLES, SampledDensity,
    attractor_kind,
};
pub use error::Error;
pub use escape::{
    DEFAULT_TILE_BYTES, EscapeKernel, GpuEscapeTime, GpuEscapes, GpuFamily, sample_coordinates,
    to_escape,
};
pub use fractal3d::{
    Fractal3dKernel, GpuDistanceEstimator, Grid3, MAX_GRID_POINTS, kind as fractal3d_kind,
};
pub use layout::{ColourParams, EscapeParams, EscapeRecord};
pub use layout::{RaymarchLight, RaymarchParams};
pub use layout::{SdfGridParams, SdfPointParams};
pub use noise::{
    GpuField, GpuKernel, GpuNoise, MAX_NOISE_COORDINATE, NoiseAxis, NoiseField, NoiseKernel,
    NoiseParams, NoiseSetup,
};
pub use raymarch::{DEFAULT_RAYMARCH_TILE_PIXELS, RaymarchShader, SceneRenderer, compile_raymarch};
pub use sdf::{MAX_SCENE_SAMPLES, SceneKernel, SceneShader, compile_scene};

/// wgpu, re-exported so users name the same version.
pub use wgpu;
