//! The `#[repr(C)]` uniform and record layouts shared with the WGSL kernels.
//!
//! Each struct here has a WGSL twin of the same name in [`crate::wgsl`]; a test reads the
//! WGSL with naga and checks that every field has the same offset and every struct the same
//! size. Vectors are `[f32; 2]` or `[f32; 4]` fields placed at offsets that satisfy WGSL's
//! alignment (8 for `vec2<f32>`, 16 for `vec4<f32>`).

use bytemuck::{Pod, Zeroable};

/// Most roots of a Newton polynomial the escape kernel holds
/// ([`fractal_core::NEWTON_MAX_DEGREE`]).
pub const MAX_ROOTS: usize = fractal_core::NEWTON_MAX_DEGREE;

/// Most stops of a gradient palette the colouring kernel holds.
pub const MAX_STOPS: usize = 32;

/// The escape kernel's family numbers (`EscapeParams::family`).
pub mod family {
    /// `z² + c`.
    pub const MANDELBROT: u32 = 0;
    /// `(|x| + i|y|)² + c`.
    pub const BURNING_SHIP: u32 = 1;
    /// `z̄² + c`.
    pub const TRICORN: u32 = 2;
    /// `z^d + c`.
    pub const MULTIBROT: u32 = 3;
    /// Newton's method.
    pub const NEWTON: u32 = 4;
}

/// Bits of `EscapeParams::flags`.
pub mod flags {
    /// A Julia set: `z₀` is the point, `c` is `julia_c`.
    pub const JULIA: u32 = 1;
    /// Iterate the derivative (for distance estimates).
    pub const DERIVATIVE: u32 = 2;
    /// Skip points in the Mandelbrot set's main cardioid and period-2 disc.
    pub const INTERIOR: u32 = 4;
    /// A rotated view: sample points from the centre and rotation instead of the coordinate
    /// table.
    pub const ROTATED: u32 = 8;
}

/// The escape kernel's parameters: a fractal, a view and a dispatch's rows (WGSL
/// `EscapeParams`, binding 0).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct EscapeParams {
    /// The view's centre, rounded to f32.
    pub center_hi: [f32; 2],
    /// The rounding error of `center_hi` (centre − `center_hi`), rounded to f32.
    pub center_lo: [f32; 2],
    /// `(cos θ, sin θ)` of the view's rotation.
    pub rotation: [f32; 2],
    /// The Julia parameter `c`.
    pub julia_c: [f32; 2],
    /// Newton's relaxation factor `a`.
    pub relaxation: [f32; 2],
    /// Plane units per pixel.
    pub pixel_size: f32,
    /// The squared escape radius, `R·R` in f32 as fractal-core computes it.
    pub r2: f32,
    /// The Multibrot power `d`.
    pub power: f32,
    /// `d − 1` (computed in f64, then rounded), for the polar form.
    pub power_minus_one: f32,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel along each axis.
    pub supersample: u32,
    /// The iteration limit, `1..=MAX_ITERATIONS_LIMIT`.
    pub max_iterations: u32,
    /// One of the [`family`] numbers.
    pub family: u32,
    /// A combination of the [`flags`] bits.
    pub flags: u32,
    /// The Multibrot power computed by repeated multiplication, or 0 for the polar form.
    pub exact_power: u32,
    /// The number of Newton roots used (at most [`MAX_ROOTS`]).
    pub root_count: u32,
    /// The first row of the dispatch (sample rows for `escape_samples`, pixel rows for
    /// `colour_pixels`).
    pub row_start: u32,
    /// The rows in the dispatch.
    pub row_count: u32,
    /// The escape radius of the smooth count (fractal-core's `EscapeTime::bailout`).
    pub bailout: f32,
    /// The degree of the smooth count, 0 where there is none.
    pub degree: f32,
    /// Newton's squared tolerance (`tolerance²` in f64, then rounded).
    pub tolerance2: f32,
    /// Plane units per sample.
    pub sample_size: f32,
    /// Newton's roots in the first two components.
    pub roots: [[f32; 4]; MAX_ROOTS],
}

/// The colouring kernel's parameters: fractal-core's [`Colouring`](fractal_core::Colouring)
/// (WGSL `ColourParams`, binding 3).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ColourParams {
    /// 0 smooth, 1 distance, 2 Newton roots.
    pub scheme: u32,
    /// 0 gradient, 1 cosine.
    pub palette: u32,
    /// The gradient's stops, `1..=MAX_STOPS`.
    pub stop_count: u32,
    /// Padding.
    pub _pad: u32,
    /// Palette cycles per iteration.
    pub density: f32,
    /// Palette offset in cycles.
    pub offset: f32,
    /// The distance scheme's line thickness in pixels.
    pub thickness: f32,
    /// The Newton scheme's darkening per step.
    pub shading: f32,
    /// The colour of bounded points in the first three components.
    pub interior: [f32; 4],
    /// The cosine palette's `a`, `b`, `c`, `d` in the first three components.
    pub cosine: [[f32; 4]; 4],
    /// Gradient stops: colour in the first three components, position in the fourth.
    pub stops: [[f32; 4]; MAX_STOPS],
}

/// One sample's escape as the kernel writes it (WGSL `EscapeRecord`, binding 2).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct EscapeRecord {
    /// Steps taken.
    pub iterations: u32,
    /// 0 escaped, 1 bounded, `2 + k` converged to root `k`.
    pub outcome: u32,
    /// Bit 0: `smooth_count` is set; bit 1: `distance` is set.
    pub valid: u32,
    /// The smooth iteration count.
    pub smooth_count: f32,
    /// The distance estimate in plane units.
    pub distance: f32,
    /// Padding.
    pub _pad: u32,
    /// The last iterate.
    pub z: [f32; 2],
    /// Its derivative.
    pub dz: [f32; 2],
}

/// `EscapeRecord::valid`: the smooth count is set.
pub const VALID_SMOOTH: u32 = 1;
/// `EscapeRecord::valid`: the distance estimate is set.
pub const VALID_DISTANCE: u32 = 2;
