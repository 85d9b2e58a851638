//! The WGSL sources of the kernels, one per family, for composing into your own wgpu or Bevy
//! pipelines.
//!
//! Each source declares its bindings and its uniform structs; the Rust twins of the structs
//! are in [`crate::layout`] (same names, same offsets, tested against naga's layout of the
//! source).

/// Escape-time fractals: [`EscapeParams`](crate::EscapeParams) at `@group(0) @binding(0)`,
/// the sample coordinates ([`sample_coordinates`](crate::sample_coordinates)) at binding 1,
/// and two entry points: `escape_samples` writes one
/// [`EscapeRecord`](crate::EscapeRecord) per sample to binding 2; `colour_pixels` reads
/// [`ColourParams`](crate::ColourParams) at binding 3 and writes one packed RGBA8 `u32` per
/// pixel to binding 4. Workgroups are 8 × 8; `global_invocation_id.y` counts rows from
/// `EscapeParams::row_start`.
pub const ESCAPE: &str = include_str!("wgsl/escape.wgsl");

/// Every source with its file name, for validation and for tools.
pub const ALL: &[(&str, &str)] = &[("escape.wgsl", ESCAPE)];
