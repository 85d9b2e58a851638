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
    /// Always 0: the kernel xors products with it so that the driver cannot fuse or
    /// reassociate the orbit's arithmetic (WGSL has no way to forbid that).
    pub zero: u32,
    /// Padding to the WGSL layout; zero.
    pub _pad0: u32,
    /// Padding to the WGSL layout; zero.
    pub _pad1: u32,
    /// Padding to the WGSL layout; zero.
    pub _pad2: u32,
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

/// Most octaves of a noise field the noise kernel holds ([`fractal_noise::MAX_OCTAVES`]).
pub const MAX_NOISE_OCTAVES: usize = fractal_noise::MAX_OCTAVES as usize;

/// The noise kernel's kernel numbers (`NoiseField::kernel`).
pub mod noise_kernel {
    /// [`Perlin`](fractal_noise::Perlin).
    pub const PERLIN: u32 = 0;
    /// [`Simplex`](fractal_noise::Simplex).
    pub const SIMPLEX: u32 = 1;
    /// [`Value`](fractal_noise::Value).
    pub const VALUE: u32 = 2;
    /// [`ValueCubic`](fractal_noise::ValueCubic).
    pub const VALUE_CUBIC: u32 = 3;
    /// [`Worley`](fractal_noise::Worley).
    pub const WORLEY: u32 = 4;
    /// [`White`](fractal_noise::White).
    pub const WHITE: u32 = 5;
}

/// The noise kernel's fractal sums (`NoiseField::sum`).
pub mod noise_sum {
    /// A bare kernel (one octave, at the point itself).
    pub const NONE: u32 = 0;
    /// [`Fbm`](fractal_noise::Fbm).
    pub const FBM: u32 = 1;
    /// [`Turbulence`](fractal_noise::Turbulence).
    pub const TURBULENCE: u32 = 2;
    /// [`Billow`](fractal_noise::Billow).
    pub const BILLOW: u32 = 3;
    /// [`Ridged`](fractal_noise::Ridged).
    pub const RIDGED: u32 = 4;
    /// [`Hybrid`](fractal_noise::Hybrid).
    pub const HYBRID: u32 = 5;
}

/// One noise field of the noise kernel: a kernel, bare or in a fractal sum (WGSL
/// `NoiseField`, inside [`NoiseParams`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct NoiseField {
    /// One of the [`noise_kernel`] numbers.
    pub kernel: u32,
    /// One of the [`noise_sum`] numbers.
    pub sum: u32,
    /// The octaves, `1..=MAX_NOISE_OCTAVES` (1 for a bare kernel).
    pub octaves: u32,
    /// The first of the field's coordinate streams in the [`NoiseAxis`] buffer (each stream
    /// is three consecutive records, one per axis).
    pub stream: u32,
    /// [`Key::words`](fractal_noise::Key::words) of the kernel's seed.
    pub key: [u32; 2],
    /// Worley: 0 Euclidean, 1 Manhattan, 2 Chebyshev.
    pub metric: u32,
    /// Worley: 0 F1, 1 F2, 2 F2 − F1.
    pub output: u32,
    /// Worley: the half-width `R` of the cube of cells searched, `1..=3`.
    pub radius: u32,
    /// Worley: `h′`, the feature points' nearest position in a cell.
    pub near: f32,
    /// Worley: `jitter·2⁻ᴮ`, the feature points' step.
    pub scale: f32,
    /// The kernel's [`Noise::bound`](fractal_noise::Noise::bound).
    pub bound: f32,
    /// `1 / bound` in f32, or 0 for a bound `≤ 0`.
    pub inverse_bound: f32,
    /// Ridged and hybrid: the offset, rounded to f32.
    pub offset: f32,
    /// Ridged: the weight gain, rounded to f32.
    pub weight_gain: f32,
    /// `1 / Σ|aₖ|`, rounded to f32.
    pub norm: f32,
    /// `aₖ / Σ|aₖ|` per octave (computed in f64, rounded), four to an entry.
    pub weight: [[f32; 4]; MAX_NOISE_OCTAVES / 4],
    /// `aₖ` per octave, rounded to f32.
    pub amplitude: [[f32; 4]; MAX_NOISE_OCTAVES / 4],
    /// Per octave: the warp amplitude times `fₖ` (how far the octave's coordinates move per
    /// unit of warp displacement), an f64 as the sum of two f32 in the first two
    /// components, and that times the simplex skew `F_D` in the last two (unused outside a
    /// warp).
    pub displacement: [[f32; 4]; MAX_NOISE_OCTAVES],
}

/// The noise kernel's parameters: the grid's size, a dispatch's rows, the noise and its
/// warp (WGSL `NoiseParams`, binding 0).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct NoiseParams {
    /// Samples along axis 0.
    pub width: u32,
    /// Samples along axis 1.
    pub height: u32,
    /// Samples along axis 2 (1 for a 2D grid).
    pub depth: u32,
    /// The first row of the dispatch (rows are numbered `j + height·k`).
    pub row_start: u32,
    /// The rows in the dispatch.
    pub row_count: u32,
    /// Warp iterations, `0..=MAX_WARP_ITERATIONS` (0: no warp).
    pub iterations: u32,
    /// Always 0. The kernel xors it into products before they are summed, so that a driver
    /// cannot fuse the two into a multiply-add the CPU does not do (WGSL has no way to ask
    /// for SPIR-V's `NoContraction`).
    pub zero: u32,
    /// Padding.
    pub _pad: u32,
    /// The noise sampled at the (warped) grid points.
    pub noise: NoiseField,
    /// The warp's displacement field (unused when `iterations` is 0).
    pub warp: NoiseField,
}

/// One axis of one coordinate stream (WGSL `NoiseAxis`, binding 1): the fixed-point
/// coordinate of grid index `i` on the axis is `offset + i·step`, and its simplex skew term
/// `F·(offset + i·step)` is `skew_offset + i·skew_step`.
///
/// Fixed-point numbers are `[fraction bits 33..64, fraction bits 1..32, integer part, 0]`:
/// the value times 2⁶⁴ modulo 2⁹⁶ in two's complement, so the integer word is `⌊x⌋` modulo
/// 2³², fractal-noise's lattice cell.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct NoiseAxis {
    /// The coordinate at index 0.
    pub offset: [u32; 4],
    /// The coordinate's increase per index.
    pub step: [u32; 4],
    /// The skew term at index 0.
    pub skew_offset: [u32; 4],
    /// The skew term's increase per index.
    pub skew_step: [u32; 4],
}

pub use crate::fractal3d::Fractal3dParams;

pub use crate::density::{DensityParams, IfsMap};

/// A compiled scene's grid kernel parameters (WGSL `SdfGridParams` of
/// [`SceneShader::source`](crate::SceneShader::source), binding 0 of its `scene_grid` entry
/// point): the grid's size and a dispatch's z-slices. The entry point reads the grid's
/// coordinates from binding 2 (the x, then y, then z coordinates as `f32`), writes the
/// distances of the dispatch's slices, x fastest, to binding 1, and runs in workgroups of
/// 8 × 8 × 1 with `global_invocation_id.z` counting slices from `z_start`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct SdfGridParams {
    /// Points along x.
    pub nx: u32,
    /// Points along y.
    pub ny: u32,
    /// Points along z.
    pub nz: u32,
    /// The first z-slice of the dispatch.
    pub z_start: u32,
    /// The z-slices in the dispatch.
    pub z_count: u32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
}

/// A compiled scene's point kernel parameters (WGSL `SdfPointParams` of
/// [`SceneShader::source`](crate::SceneShader::source), binding 3 of its `scene_points`
/// entry point): the points of a dispatch, read from binding 4 as three `f32` each, their
/// distances written to binding 1, in workgroups of 64.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct SdfPointParams {
    /// The points in the dispatch.
    pub count: u32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
}

/// One light of the ray marcher (WGSL `RaymarchLight`, in
/// [`RaymarchParams::lights`]): fractal-sdf's [`Light`](fractal_sdf::Light) with what
/// [`Light::incidence`](fractal_sdf::Light::incidence) computes once per light done on the
/// host.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct RaymarchLight {
    /// Directional: the unit direction towards the light (glam's `normalize_or_zero` of the
    /// light's direction). Point: the position. `.w` unused.
    pub vector: [f32; 4],
    /// Directional: the irradiance `colour·intensity`. Point: the colour. Linear RGB, `.w`
    /// unused.
    pub colour: [f32; 4],
    /// 0: directional, 1: point.
    pub kind: u32,
    /// Point: the intensity (the irradiance at distance 1).
    pub intensity: f32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
}

/// The ray marcher's parameters (WGSL `RaymarchParams` of [`wgsl::RAYMARCH`](crate::wgsl::RAYMARCH),
/// binding 0 of its `raymarch_pixels` entry point): fractal-sdf's
/// [`Camera`](fractal_sdf::Camera), [`RenderSettings`](fractal_sdf::RenderSettings) and the
/// scene's bounds and Lipschitz constant, with the image size and a dispatch's rows. The
/// entry point writes one packed RGBA8 `u32` per pixel (red in the low byte) to binding 1,
/// x fastest, in workgroups of 8 × 8 with `global_invocation_id.y` counting rows from
/// `row_start`. Vectors are `[f32; 4]` with `.w` unused.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct RaymarchParams {
    /// The camera's eye.
    pub eye: [f32; 4],
    /// The camera's unit view direction.
    pub forward: [f32; 4],
    /// The camera's unit right vector.
    pub right: [f32; 4],
    /// The camera's unit up vector.
    pub up: [f32; 4],
    /// The lower corner of the scene's bounds (0 on a side flagged infinite).
    pub bounds_min: [f32; 4],
    /// The upper corner of the scene's bounds (0 on a side flagged infinite).
    pub bounds_max: [f32; 4],
    /// The radiance of rays that miss, linear RGB.
    pub background: [f32; 4],
    /// The fog colour, linear RGB.
    pub fog_colour: [f32; 4],
    /// The step colouring's cosine palette `a`.
    pub palette_a: [f32; 4],
    /// The palette's `b`.
    pub palette_b: [f32; 4],
    /// The palette's `c`.
    pub palette_c: [f32; 4],
    /// The palette's `d`.
    pub palette_d: [f32; 4],
    /// The image width, pixels.
    pub width: u32,
    /// The image height, pixels.
    pub height: u32,
    /// The first row of the dispatch.
    pub row_start: u32,
    /// The rows in the dispatch.
    pub row_count: u32,
    /// The most distance evaluations per primary ray (clamped settings).
    pub max_steps: u32,
    /// 0: surface colours lit, 1: step count through the palette, 2: normals.
    pub colour_mode: u32,
    /// Bits: 1 soft shadows, 2 ambient occlusion, 4 fog, 8 empty bounds (every ray misses).
    pub flags: u32,
    /// The lights in use, `0..=16`.
    pub light_count: u32,
    /// `tan(fov_y / 2)` as [`Camera::look_at`](fractal_sdf::Camera::look_at) computes it.
    pub tan_half: f32,
    /// The farthest `t` marched.
    pub max_distance: f32,
    /// The surface threshold at `t = 0`.
    pub epsilon: f32,
    /// `pixel_footprint · pixel_angle`, the footprint test's factor on `t`.
    pub footprint: f32,
    /// The over-relaxation factor ω.
    pub omega: f32,
    /// The scene's Lipschitz constant (sanitised: `≥ 1`, finite).
    pub lipschitz: f32,
    /// The step of the tetrahedral normals, scene units.
    pub normal_step: f32,
    /// The ambient term.
    pub ambient: f32,
    /// The specular strength.
    pub specular: f32,
    /// The Blinn–Phong exponent.
    pub shininess: f32,
    /// Quilez's shadow sharpness `k`.
    pub shadow_softness: f32,
    /// Where shadow rays start.
    pub shadow_min_t: f32,
    /// The farthest occluder considered.
    pub shadow_max_t: f32,
    /// The most steps of a shadow ray.
    pub shadow_max_steps: u32,
    /// The distance that fully shadows a shadow ray.
    pub shadow_epsilon: f32,
    /// Ambient-occlusion taps.
    pub ao_taps: u32,
    /// The first tap's offset.
    pub ao_start: f32,
    /// The taps' spacing.
    pub ao_step: f32,
    /// The factor on the summed occlusion.
    pub ao_strength: f32,
    /// The weight ratio of successive taps.
    pub ao_falloff: f32,
    /// The fog's extinction per scene unit.
    pub fog_density: f32,
    /// The step colouring's factor from steps to palette parameter.
    pub steps_scale: f32,
    /// 0: clamp, 1: Reinhard.
    pub tone: u32,
    /// Reinhard's exposure.
    pub exposure: f32,
    /// `1 / gamma` (1 for a gamma that is not positive and finite).
    pub inv_gamma: f32,
    /// Bits 0–2: the lower bound on x, y, z is −∞; bits 3–5: the upper bound is +∞.
    pub bound_flags: u32,
    /// Padding.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// The lights, the first `light_count` in use.
    pub lights: [RaymarchLight; fractal_sdf::MAX_LIGHTS],
}
