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
/// `EscapeParams::row_start`. `EscapeParams::zero` must be 0: the orbit's products and sums
/// pass through an xor with it, which keeps the driver from fusing or regrouping them.
pub const ESCAPE: &str = include_str!("wgsl/escape.wgsl");

/// Noise: fractal-noise's Perlin, simplex, value, cubic value, Worley and white kernels,
/// the fractal sums (FBM, turbulence, billow, ridged, hybrid) and domain warping.
/// [`NoiseParams`](crate::NoiseParams) at `@group(0) @binding(0)`, the coordinate
/// streams ([`NoiseAxis`](crate::NoiseAxis) records, three per stream, from
/// [`GpuNoise::noise_setup`](crate::GpuNoise::noise_setup)) at binding 1, and one `f32` per
/// sample written to binding 2. Two entry points, workgroups of 8 × 8: `fill_2d` and
/// `fill_3d`; `global_invocation_id.x` is the grid's axis-0 index and `.y` counts rows
/// from `NoiseParams::row_start` (3D rows are numbered `j + height·k`).
pub const NOISE: &str = include_str!("wgsl/noise.wgsl");

/// Distance-estimated 3D fractals (fractal-core's quaternion Julia sets, Mandelbulb,
/// Mandelbox and kaleidoscopic IFS): [`Fractal3dParams`](crate::layout::Fractal3dParams) at
/// `@group(0) @binding(0)`, the grid's coordinates at binding 2, and the entry point
/// `fractal3d_grid` writing one `f32` distance per grid point to binding 1 (workgroups 8 × 8
/// × 1, `global_invocation_id.z` counting slices from `z_start`). `fractal_distance(p)` is the
/// function to call from a pipeline of your own; `fractal_estimate(p)` gives fractal-core's
/// `Estimate` (a `FractalEstimate`: distance, iteration count, orbit trap) from the same loop.
pub const FRACTAL3D: &str = include_str!("wgsl/fractal3d.wgsl");

/// Signed distance functions: fractal-sdf's primitives (3D, and the 2D shapes extrusion and
/// revolution lift), CSG, chamfered and smooth blends, domain operators and deformations,
/// each mirroring the Rust `eval` it names. No bindings and no entry points: a library to
/// compose. [`compile_scene`](crate::compile_scene) appends a scene's functions and entry
/// points to it ([`SceneShader::source`](crate::SceneShader::source)).
pub const SDF: &str = include_str!("wgsl/sdf.wgsl");

/// The sphere-tracing renderer of fractal-sdf (march, normals, ambient occlusion, soft
/// shadows, Blinn–Phong lights, fog, tone mapping): [`RaymarchParams`](crate::RaymarchParams)
/// at `@group(0) @binding(0)` and the entry point `raymarch_pixels`, which writes one packed
/// RGBA8 `u32` per pixel (red in the low byte) to binding 1, in workgroups of 8 × 8 with
/// `global_invocation_id.y` counting rows from `RaymarchParams::row_start`. Not a module on
/// its own: it calls `scene_distance` and `scene_surface`, which
/// [`compile_raymarch`](crate::compile_raymarch) generates for a scene and puts before it
/// (with the library [`SDF`]).
pub const RAYMARCH: &str = include_str!("wgsl/raymarch.wgsl");

/// Orbit densities (fractal-core's Buddhabrot family and attractors, fractal-lsys's chaos
/// game) counted with `atomicAdd`: [`DensityParams`](crate::layout::DensityParams) at
/// `@group(0) @binding(0)`, the histogram (`array<atomic<u32>>`, channels or maps one after
/// the other) at binding 1, four `atomic<u32>` counters at binding 2 (contributing samples,
/// points counted, iterations, the first divergence step, which starts at `u32::MAX`). Four
/// entry points, workgroups of 64 over `global_invocation_id.x`: `buddhabrot_random`
/// (samples from PCG hashes), `buddhabrot_given` (samples from binding 3 as `vec2<f32>`, each
/// one's recorded length written to binding 4), `attractor_chains` and `chaos_chains` (the
/// [`IfsMap`](crate::layout::IfsMap)s at binding 5). `atomicAdd` wraps: keep each dispatch
/// series under 2³² recorded points between read-backs, as
/// [`DensityKernel`](crate::DensityKernel) does.
pub const DENSITY: &str = include_str!("wgsl/density.wgsl");

/// Every source with its file name, for validation and for tools.
pub const ALL: &[(&str, &str)] = &[
    ("escape.wgsl", ESCAPE),
    ("noise.wgsl", NOISE),
    ("fractal3d.wgsl", FRACTAL3D),
    ("sdf.wgsl", SDF),
    ("density.wgsl", DENSITY),
];
