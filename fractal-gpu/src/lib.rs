#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod context;
mod error;
mod escape;
pub mod layout;
mod tile;
pub mod wgsl;

pub use context::{ContextOptions, GpuContext};
pub use error::Error;
pub use escape::{
    DEFAULT_TILE_BYTES, EscapeKernel, GpuEscapeTime, GpuEscapes, GpuFamily, sample_coordinates,
    to_escape,
};
pub use layout::{ColourParams, EscapeParams, EscapeRecord};

/// wgpu, re-exported so users name the same version.
pub use wgpu;
