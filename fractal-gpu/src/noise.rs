//! Noise on the GPU: fractal-noise's kernels, fractal sums and domain warps over its grids,
//! through [`wgsl::NOISE`](crate::wgsl::NOISE).
//!
//! The host turns a noise (fractal-noise's own parameter types) and a [`Grid`] into the
//! kernel's uniform ([`NoiseParams`]) and its coordinate streams ([`NoiseAxis`]): for every
//! octave of every field the affine map from grid index to lattice coordinate, as fixed-point
//! numbers with 64 fraction bits. The kernel evaluates those maps in integer arithmetic, so
//! the lattice cells and fractions it feeds the kernels are the exact ones, which
//! fractal-noise's f64 split gives up to its own rounding of the coordinates (see the
//! shader's header, and the crate docs on how close the two come).

use fractal_noise::{
    Billow, Fbm, Grid, Hybrid, Key, Metric, Noise, Octaves, Perlin, Ridged, Simplex, Turbulence,
    Value, ValueCubic, Warp, White, Worley, WorleyOutput, octave_offset, warp_offset,
};

use crate::layout::{MAX_NOISE_OCTAVES, noise_kernel, noise_sum};
pub use crate::layout::{NoiseAxis, NoiseField, NoiseParams};
use crate::tile::Tiles;
use crate::{DEFAULT_TILE_BYTES, Error, GpuContext, dispatch};

/// The largest magnitude of a lattice coordinate the noise kernel accepts, 2⁵¹: beyond it an
/// f64 has no fraction left (fractal-noise's `split`), so the CPU's noise there is a function
/// of its own rounding and nothing the GPU could mirror.
pub const MAX_NOISE_COORDINATE: f64 = 2_251_799_813_685_248.0;

/// The skew factors `F_D = (√(D+1) − 1)/D` of fractal-noise's simplex noise (its `SKEW`), for
/// D = 2 and 3.
const SKEW: [f64; 2] = [0.366_025_403_784_438_6, 1.0 / 3.0];

mod sealed {
    use crate::layout::{MAX_NOISE_OCTAVES, NoiseField};

    pub trait Sealed {}

    /// A field as the host needs it: the uniform part, and the octaves' frequencies from
    /// which it builds the coordinate streams.
    #[derive(Clone, Copy, Debug)]
    pub struct FieldSpec {
        /// The uniform, with `stream` still 0.
        pub(crate) uniform: NoiseField,
        /// `fₖ` (f64) for the octaves; 1 for a bare kernel.
        pub(crate) frequency: [f64; MAX_NOISE_OCTAVES],
        /// Whether octave `k` adds fractal-noise's `octave_offset(k, axis)` (the sums) or
        /// samples the point itself (a bare kernel).
        pub(crate) summed: bool,
        /// The field's `Noise::bound`: how far it can displace a warped point per unit of
        /// amplitude.
        pub(crate) reach: f64,
    }
}

use sealed::FieldSpec;

/// A fractal-noise kernel the noise kernel mirrors: [`Perlin`], [`Simplex`], [`Value`],
/// [`ValueCubic`], [`Worley`] (every metric, output and jitter) and [`White`], in 2 and 3
/// dimensions. ([`Periodic`](fractal_noise::Periodic) lattices and
/// [`ReferencePerlin`](fractal_noise::ReferencePerlin) are not mirrored.)
pub trait GpuKernel<const D: usize>: Noise<D> + sealed::Sealed {
    /// The kernel's part of a [`NoiseField`]: its number, key, bound and (Worley) search and
    /// placement, as a bare kernel (one octave, weight 1).
    fn kernel_field(&self) -> NoiseField;
}

/// A noise field the kernel evaluates at one point: a [`GpuKernel`], or a fractal sum of one
/// ([`Fbm`], [`Turbulence`], [`Billow`], [`Ridged`], [`Hybrid`]). The fields a [`Warp`] may
/// combine.
pub trait GpuField<const D: usize>: Noise<D> + sealed::Sealed {
    /// What the host needs to lay out the field's coordinates.
    #[doc(hidden)]
    fn field_spec(&self) -> FieldSpec;
}

/// A noise [`NoiseKernel::fill_grid`] fills grids with: a [`GpuField`], or a [`Warp`] of one
/// by another.
///
/// [`noise_setup`](Self::noise_setup) gives the buffers the kernel reads; users who run
/// [`wgsl::NOISE`](crate::wgsl::NOISE) in their own pipelines upload them at bindings 0 and 1.
pub trait GpuNoise<const D: usize>: Noise<D> + sealed::Sealed {
    /// The kernel's uniform and coordinate streams for a fill of `grid` (the row fields cover
    /// every row).
    ///
    /// # Errors
    /// [`Error::LimitExceeded`] when a lattice coordinate of some octave (the grid's points
    /// times the octave's frequency plus its offset, and the warp's reach) can pass
    /// [`MAX_NOISE_COORDINATE`]; [`Error::Unsupported`] for a dimension other than 2 or 3.
    fn noise_setup(&self, grid: &Grid<D>) -> Result<NoiseSetup, Error>;
}

/// The buffers of one fill of a grid: the uniform at binding 0 and the coordinate streams at
/// binding 1 (three [`NoiseAxis`] records per stream, axes 0, 1, 2).
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseSetup {
    /// The kernel's parameters.
    pub params: NoiseParams,
    /// The coordinate streams.
    pub axes: Vec<NoiseAxis>,
}

/// `1 / bound` as fractal-noise's sums compute it (`inverse` in fractal.rs).
fn inverse(bound: f32) -> f32 {
    if bound > 0.0 { 1.0 / bound } else { 0.0 }
}

/// A bare kernel's field: kind, key and bound.
fn bare(kernel: u32, key: Key, bound: f32) -> NoiseField {
    let mut f = NoiseField::zeroed();
    f.kernel = kernel;
    f.sum = noise_sum::NONE;
    f.octaves = 1;
    f.key = key.words();
    f.bound = bound;
    f.inverse_bound = inverse(bound);
    f.norm = 1.0;
    f.weight[0][0] = 1.0;
    f.amplitude[0][0] = 1.0;
    f
}

/// fractal-noise's Worley `search_radius`: the smallest `R ≥ 1` its proof makes exact.
fn search_radius(metric: Metric, d: usize, jitter: f32) -> u32 {
    let j = f64::from(jitter);
    let d = d as f64;
    let mut r = 1u32;
    loop {
        let rf = f64::from(r);
        let exact = match metric {
            Metric::Chebyshev => true,
            Metric::Manhattan => j * d <= rf,
            Metric::Euclidean => j * (d + rf) <= rf * (rf + 1.0),
        };
        if exact {
            return r;
        }
        r += 1;
    }
}

/// fractal-noise's Worley `placement`: `(h′, j·2⁻ᴮ)` in the same f32 operations.
fn placement(jitter: f32, d: usize) -> (f32, f32) {
    let bits = if d == 2 { 16 } else { 10 };
    let unit = 1.0 / (1u32 << bits) as f32;
    let scale = jitter * unit;
    (0.5 - 0.5 * jitter + 0.5 * scale, scale)
}

macro_rules! kernels {
    ($($ty:ident => $kind:expr),*) => {$(
        impl sealed::Sealed for $ty {}
        kernels!(@dims $ty => $kind; 2, 3);
    )*};
    (@dims $ty:ident => $kind:expr; $($d:literal),*) => {$(
        impl GpuKernel<$d> for $ty {
            fn kernel_field(&self) -> NoiseField {
                bare($kind, self.key(), Noise::<$d>::bound(self))
            }
        }
        impl GpuField<$d> for $ty {
            fn field_spec(&self) -> FieldSpec {
                kernel_spec::<_, $d>(self)
            }
        }
        impl GpuNoise<$d> for $ty {
            fn noise_setup(&self, grid: &Grid<$d>) -> Result<NoiseSetup, Error> {
                field_setup(&GpuField::<$d>::field_spec(self), grid)
            }
        }
    )*};
}

kernels!(
    Perlin => noise_kernel::PERLIN,
    Simplex => noise_kernel::SIMPLEX,
    Value => noise_kernel::VALUE,
    ValueCubic => noise_kernel::VALUE_CUBIC,
    White => noise_kernel::WHITE
);

impl sealed::Sealed for Worley {}

macro_rules! worley_dims {
    ($($d:literal),*) => {$(
        impl GpuKernel<$d> for Worley {
            fn kernel_field(&self) -> NoiseField {
                let mut f = bare(noise_kernel::WORLEY, self.key(), Noise::<$d>::bound(self));
                f.metric = match self.metric() {
                    Metric::Euclidean => 0,
                    Metric::Manhattan => 1,
                    Metric::Chebyshev => 2,
                };
                f.output = match self.output() {
                    WorleyOutput::F1 => 0,
                    WorleyOutput::F2 => 1,
                    WorleyOutput::F2MinusF1 => 2,
                };
                f.radius = search_radius(self.metric(), $d, self.jitter());
                (f.near, f.scale) = placement(self.jitter(), $d);
                f
            }
        }
        impl GpuField<$d> for Worley {
            fn field_spec(&self) -> FieldSpec {
                kernel_spec::<_, $d>(self)
            }
        }
        impl GpuNoise<$d> for Worley {
            fn noise_setup(&self, grid: &Grid<$d>) -> Result<NoiseSetup, Error> {
                field_setup(&GpuField::<$d>::field_spec(self), grid)
            }
        }
    )*};
}
worley_dims!(2, 3);

/// The spec of a bare kernel: one octave at the point itself.
fn kernel_spec<K: GpuKernel<D> + ?Sized, const D: usize>(kernel: &K) -> FieldSpec {
    let mut frequency = [0.0; MAX_NOISE_OCTAVES];
    frequency[0] = 1.0;
    FieldSpec {
        uniform: kernel.kernel_field(),
        frequency,
        summed: false,
        reach: f64::from(kernel.bound()),
    }
}

/// The spec of sum `sum` of `kernel` over `octaves`, with fractal-noise's spectrum: `fₖ` and
/// `aₖ` by repeated multiplication in f64, `A = Σ|aₖ|`, weights `aₖ/A` and the norm `1/A`
/// rounded to f32 (fractal.rs `Octaves::spectrum64` and `Spectrum::new`).
fn sum_spec<K: GpuKernel<D>, const D: usize>(
    kernel: &K,
    octaves: &Octaves,
    sum: u32,
    bound: f32,
) -> FieldSpec {
    let mut uniform = kernel.kernel_field();
    uniform.sum = sum;
    let n = (octaves.octaves() as usize).min(MAX_NOISE_OCTAVES);
    uniform.octaves = n as u32;
    let (mut frequency, mut amplitude) = ([0.0; MAX_NOISE_OCTAVES], [0.0; MAX_NOISE_OCTAVES]);
    let (mut f, mut a, mut total) = (octaves.frequency(), 1.0f64, 0.0f64);
    for k in 0..n {
        frequency[k] = f;
        amplitude[k] = a;
        total += a.abs();
        f *= octaves.lacunarity();
        a *= octaves.gain();
    }
    for (k, &a) in amplitude.iter().enumerate().take(n) {
        uniform.weight[k / 4][k % 4] = (a / total) as f32;
        uniform.amplitude[k / 4][k % 4] = a as f32;
    }
    uniform.norm = (1.0 / total) as f32;
    FieldSpec {
        uniform,
        frequency,
        summed: true,
        reach: f64::from(bound),
    }
}

macro_rules! sums {
    ($($ty:ident => $sum:expr),*) => {$(
        impl<K> sealed::Sealed for $ty<K> {}
        sums!(@dims $ty => $sum; 2, 3);
    )*};
    (@dims $ty:ident => $sum:expr; $($d:literal),*) => {$(
        impl<K: GpuKernel<$d>> GpuField<$d> for $ty<K> {
            fn field_spec(&self) -> FieldSpec {
                let bound = Noise::<$d>::bound(self);
                let spec = sum_spec::<K, $d>(self.noise(), &self.octaves(), $sum, bound);
                sums!(@extra $ty, self, spec)
            }
        }
        impl<K: GpuKernel<$d>> GpuNoise<$d> for $ty<K> {
            fn noise_setup(&self, grid: &Grid<$d>) -> Result<NoiseSetup, Error> {
                field_setup(&GpuField::<$d>::field_spec(self), grid)
            }
        }
    )*};
    (@extra Ridged, $s:ident, $spec:ident) => {{
        let mut spec = $spec;
        spec.uniform.offset = $s.offset() as f32;
        spec.uniform.weight_gain = $s.weight_gain() as f32;
        spec
    }};
    (@extra Hybrid, $s:ident, $spec:ident) => {{
        let mut spec = $spec;
        spec.uniform.offset = $s.offset() as f32;
        spec
    }};
    (@extra $other:ident, $s:ident, $spec:ident) => {
        $spec
    };
}

sums!(
    Fbm => noise_sum::FBM,
    Turbulence => noise_sum::TURBULENCE,
    Billow => noise_sum::BILLOW,
    Ridged => noise_sum::RIDGED,
    Hybrid => noise_sum::HYBRID
);

impl<N, W> sealed::Sealed for Warp<N, W> {}

macro_rules! warp_dims {
    ($($d:literal),*) => {$(
        impl<N: GpuField<$d>, W: GpuField<$d>> GpuNoise<$d> for Warp<N, W> {
            fn noise_setup(&self, grid: &Grid<$d>) -> Result<NoiseSetup, Error> {
                let noise = GpuField::<$d>::field_spec(self.noise());
                let warp = GpuField::<$d>::field_spec(self.warp());
                warp_setup(noise, warp, self.amplitude(), self.iterations(), grid)
            }
        }
    )*};
}
warp_dims!(2, 3);

/// `x` as the kernel's fixed-point number: `⌊x·2⁶⁴⌋` modulo 2⁹⁶ in two's complement, as
/// `[bits 0..32, 32..64, 64..96, 0]`. Exact for `|x| < 2⁶²` (every f64 of that size is a
/// multiple of 2⁻¹⁰⁷⁴, so only bits below 2⁻⁶⁴ are dropped, towards −∞).
fn fixed(x: f64) -> [u32; 4] {
    let bits = x.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (m, e) = if exponent == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), exponent - 1075)
    };
    let v = if bits >> 63 == 1 {
        -i128::from(m)
    } else {
        i128::from(m)
    };
    let s = e + 64;
    let scaled = if s >= 0 {
        v << s.min(74)
    } else if s > -127 {
        v >> -s
    } else {
        v >> 127
    };
    let u = scaled as u128;
    [u as u32, (u >> 32) as u32, (u >> 64) as u32, 0]
}

/// The coordinate streams of a fill, built field by field.
struct Streams<'a, const D: usize> {
    grid: &'a Grid<D>,
    axes: Vec<NoiseAxis>,
}

impl<const D: usize> Streams<'_, D> {
    /// Appends the streams of `spec`'s octaves sampled at `p + shift` and displaced by up to
    /// `reach` coordinate units (a warp's `|amplitude|·B`), each octave's displacement
    /// coefficient `amplitude·fₖ` going to `uniform`. Returns the index of the first stream.
    ///
    /// Octave `k`'s coordinate on axis `a` is `(p + shift)·fₖ + oₖ` with `p = origin + i·step`,
    /// so its offset is `(origin + shift)·fₖ + oₖ` and its step `step·fₖ`, both from f64.
    fn push(
        &mut self,
        spec: &FieldSpec,
        uniform: &mut NoiseField,
        shift: [f64; D],
        amplitude: f64,
        reach: f64,
    ) -> Result<u32, Error> {
        let first = u32::try_from(self.axes.len() / 3).unwrap_or(u32::MAX);
        let simplex = spec.uniform.kernel == noise_kernel::SIMPLEX;
        let skew = SKEW[D.clamp(2, 3) - 2];
        let (origin, step, size) = (self.grid.origin(), self.grid.step(), self.grid.size());
        for k in 0..spec.uniform.octaves as usize {
            let f = spec.frequency[k];
            let c = amplitude * f;
            let fc = skew * c;
            let (c_hi, fc_hi) = (c as f32, fc as f32);
            uniform.displacement[k] = [
                c_hi,
                (c - f64::from(c_hi)) as f32,
                fc_hi,
                (fc - f64::from(fc_hi)) as f32,
            ];
            let mut records = [NoiseAxis::zeroed(); 3];
            for (a, record) in records.iter_mut().enumerate().take(D) {
                let o = if spec.summed {
                    octave_offset(k, a)
                } else {
                    0.0
                };
                let offset = (origin[a] + shift[a]) * f + o;
                let per_index = step[a] * f;
                let last = (size[a] - 1) as f64;
                let magnitude = offset.abs() + last * per_index.abs() + reach * f;
                // False for a NaN magnitude too (an overflowing product).
                let within = magnitude <= MAX_NOISE_COORDINATE;
                if !within {
                    return Err(Error::LimitExceeded {
                        what: "magnitude of a noise lattice coordinate",
                        requested: if magnitude.is_finite() {
                            magnitude.ceil() as u64
                        } else {
                            u64::MAX
                        },
                        limit: MAX_NOISE_COORDINATE as u64,
                    });
                }
                record.offset = fixed(offset);
                record.step = fixed(per_index);
                if simplex {
                    record.skew_offset = fixed(skew * offset);
                    record.skew_step = fixed(skew * per_index);
                }
            }
            self.axes.extend_from_slice(&records);
        }
        Ok(first)
    }
}

impl NoiseField {
    /// All fields zero.
    pub fn zeroed() -> Self {
        bytemuck::Zeroable::zeroed()
    }
}

impl NoiseParams {
    /// All fields zero.
    pub fn zeroed() -> Self {
        bytemuck::Zeroable::zeroed()
    }

    /// The grid-size and row fields for `grid`, rows covering the whole grid.
    fn set_grid<const D: usize>(&mut self, grid: &Grid<D>) -> Result<(), Error> {
        let size = grid.size();
        let axis = |a: usize| -> Result<u32, Error> {
            let n = if a < D { size[a] } else { 1 };
            u32::try_from(n).map_err(|_| Error::LimitExceeded {
                what: "samples along a grid axis",
                requested: n as u64,
                limit: u64::from(u32::MAX),
            })
        };
        self.width = axis(0)?;
        self.height = axis(1)?;
        self.depth = axis(2)?;
        self.row_start = 0;
        self.row_count = grid_rows(grid)?;
        Ok(())
    }
}

impl NoiseAxis {
    /// All fields zero.
    pub fn zeroed() -> Self {
        bytemuck::Zeroable::zeroed()
    }
}

/// The rows of a grid: all axes but 0.
fn grid_rows<const D: usize>(grid: &Grid<D>) -> Result<u32, Error> {
    let rows: u64 = grid.size().iter().skip(1).map(|&n| n as u64).product();
    u32::try_from(rows).map_err(|_| Error::LimitExceeded {
        what: "rows of a grid",
        requested: rows,
        limit: u64::from(u32::MAX),
    })
}

fn check_dimension<const D: usize>() -> Result<(), Error> {
    if D == 2 || D == 3 {
        Ok(())
    } else {
        Err(Error::Unsupported(format!(
            "{D}-dimensional noise grids (the kernel fills 2D and 3D grids)"
        )))
    }
}

/// The setup of a field sampled at the grid points.
fn field_setup<const D: usize>(spec: &FieldSpec, grid: &Grid<D>) -> Result<NoiseSetup, Error> {
    check_dimension::<D>()?;
    let mut params = NoiseParams::zeroed();
    params.set_grid(grid)?;
    let mut streams = Streams {
        grid,
        axes: Vec::new(),
    };
    let mut noise = spec.uniform;
    noise.stream = streams.push(spec, &mut noise, [0.0; D], 0.0, 0.0)?;
    params.noise = noise;
    Ok(NoiseSetup {
        params,
        axes: streams.axes,
    })
}

/// The setup of fractal-noise's `Warp`: field `warp` sampled at `p + a·dᵢ + sᵢ,c` for each
/// iteration `i` and component `c` (one stream block each, in that order), then `noise` at
/// `p + a·dₘ`.
fn warp_setup<const D: usize>(
    noise: FieldSpec,
    warp: FieldSpec,
    amplitude: f64,
    iterations: u32,
    grid: &Grid<D>,
) -> Result<NoiseSetup, Error> {
    check_dimension::<D>()?;
    let mut params = NoiseParams::zeroed();
    params.set_grid(grid)?;
    params.iterations = iterations;
    let reach = amplitude.abs() * warp.reach;
    let mut streams = Streams {
        grid,
        axes: Vec::new(),
    };
    let mut w = warp.uniform;
    for i in 0..iterations as usize {
        for c in 0..D {
            let shift = core::array::from_fn(|a| warp_offset(i, c, a));
            let first = streams.push(&warp, &mut w, shift, amplitude, reach)?;
            if i == 0 && c == 0 {
                w.stream = first;
            }
        }
    }
    let mut n = noise.uniform;
    n.stream = streams.push(&noise, &mut n, [0.0; D], amplitude, reach)?;
    params.noise = n;
    params.warp = w;
    Ok(NoiseSetup {
        params,
        axes: streams.axes,
    })
}

/// The noise kernels, compiled once for a context: fractal-noise's noises filled over its
/// [`Grid`]s on the GPU, the values the CPU's
/// [`NoiseExt::fill_grid`](fractal_noise::NoiseExt::fill_grid) gives, bit for bit where the
/// driver rounds as IEEE does and the CPU's f64 coordinates are exact (the crate docs say how
/// close they come elsewhere).
///
/// ```no_run
/// use fractal_noise::{Fbm, Grid, Octaves, Perlin};
/// let gpu = fractal_gpu::GpuContext::shared()?;
/// let kernel = fractal_gpu::NoiseKernel::new(&gpu)?;
/// let fbm = Fbm::new(Perlin::new(7), Octaves::new(5)?.with_frequency(0.02)?);
/// let grid = Grid::new([0.0, 0.0], [1.0, 1.0], [512, 512])?;
/// let values = kernel.fill_grid(&fbm, &grid)?;
/// assert_eq!(values.len(), 512 * 512);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct NoiseKernel {
    gpu: GpuContext,
    fill2: wgpu::ComputePipeline,
    fill3: wgpu::ComputePipeline,
    tile_bytes: u64,
}

impl NoiseKernel {
    /// Compiles [`wgsl::NOISE`](crate::wgsl::NOISE) for `gpu`.
    ///
    /// # Errors
    /// [`Error::Gpu`] when the driver rejects the shader or a pipeline,
    /// [`Error::DeviceLost`] when the device is gone.
    pub fn new(gpu: &GpuContext) -> Result<Self, Error> {
        let [fill2, fill3] = dispatch::compile(
            gpu,
            "fractal-gpu noise",
            crate::wgsl::NOISE,
            ["fill_2d", "fill_3d"],
        )?;
        Ok(Self {
            gpu: gpu.clone(),
            fill2,
            fill3,
            tile_bytes: DEFAULT_TILE_BYTES,
        })
    }

    /// The same kernels with at most `bytes` of output per dispatch (at least one row of the
    /// grid is always dispatched). Smaller tiles bound the GPU memory in use; the values do
    /// not depend on the tiling.
    pub fn with_tile_bytes(mut self, bytes: u64) -> Self {
        self.tile_bytes = bytes.max(1);
        self
    }

    /// The context the kernels run on.
    pub fn context(&self) -> &GpuContext {
        &self.gpu
    }

    /// The values of `noise` at every point of `grid`, axis 0 fastest (index
    /// `i + size₀·(j + size₁·k)`), as fractal-noise's
    /// [`NoiseExt::fill_grid`](fractal_noise::NoiseExt::fill_grid) lays them out.
    ///
    /// # Errors
    /// [`Error::LimitExceeded`] for a row wider than a dispatch or a buffer allows, or a
    /// lattice coordinate beyond [`MAX_NOISE_COORDINATE`] (both checked before anything is
    /// allocated); [`Error::Unsupported`] for a grid of another dimension than 2 or 3;
    /// [`Error::Gpu`], [`Error::DeviceLost`] and [`Error::ReadBack`] from the device.
    pub fn fill_grid<N, const D: usize>(&self, noise: &N, grid: &Grid<D>) -> Result<Vec<f32>, Error>
    where
        N: GpuNoise<D> + ?Sized,
    {
        check_dimension::<D>()?;
        let gpu = &self.gpu;
        let columns = u32::try_from(grid.size()[0]).map_err(|_| Error::LimitExceeded {
            what: "samples along a grid axis",
            requested: grid.size()[0] as u64,
            limit: u64::from(u32::MAX),
        })?;
        let rows = grid_rows(grid)?;
        let row_bytes = u64::from(columns) * 4;
        let tiles = Tiles::plan(rows, columns, row_bytes, self.tile_bytes, gpu.limits())?;
        let setup = noise.noise_setup(grid)?;
        let axes_bytes = (setup.axes.len() * size_of::<NoiseAxis>()) as u64;
        let axes_limit = gpu
            .limits()
            .max_storage_buffer_binding_size
            .min(gpu.limits().max_buffer_size);
        if axes_bytes > axes_limit {
            return Err(Error::LimitExceeded {
                what: "bytes of noise coordinate streams",
                requested: axes_bytes,
                limit: axes_limit,
            });
        }
        let mut out: Vec<f32> = Vec::new();
        out.try_reserve_exact(grid.len())
            .map_err(|_| Error::LimitExceeded {
                what: "bytes of output",
                requested: grid.len() as u64 * 4,
                limit: isize::MAX as u64,
            })?;
        let axes = dispatch::input(
            gpu,
            "noise coordinate streams",
            bytemuck::cast_slice(&setup.axes),
            wgpu::BufferUsages::STORAGE,
        )?;
        let pipeline = if D == 2 { &self.fill2 } else { &self.fill3 };
        let bytes = dispatch::Tiled {
            pipeline,
            params: setup.params,
            inputs: &[(1, &axes)],
            output_binding: 2,
            tiles,
            row_bytes,
        }
        .run(
            gpu,
            |p, start, count| {
                p.row_start = start;
                p.row_count = count;
            },
            |_, _, _| {},
            |count| {
                let (x, y) = Tiles::groups(columns, count);
                (x, y, 1)
            },
        )?;
        out.extend(bytemuck::pod_collect_to_vec::<u8, f32>(&bytes));
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(w: [u32; 4]) -> f64 {
        let u = u128::from(w[0]) | u128::from(w[1]) << 32 | u128::from(w[2]) << 64;
        // Sign-extend the 96-bit word.
        let signed = ((u << 32) as i128) >> 32;
        signed as f64 / 18_446_744_073_709_551_616.0
    }

    #[test]
    fn fixed_point_is_the_floor_in_two_s_complement() {
        for x in [
            0.0,
            1.0,
            -1.0,
            0.25,
            -0.75,
            123.456,
            -98765.4321,
            1e-30,
            -1e-30,
        ] {
            let w = fixed(x);
            assert_eq!(
                value(w),
                (x * 18_446_744_073_709_551_616.0).floor() / 18_446_744_073_709_551_616.0,
                "{x}"
            );
        }
        // The integer word is the cell ⌊x⌋ modulo 2^32.
        assert_eq!(fixed(-0.75)[2] as i32, -1);
        assert_eq!(fixed(-2_147_483_648.5)[2] as i32, i32::MAX);
        assert_eq!(fixed(4_294_967_296.0 * 1000.0 + 3.0)[2], 3);
        assert_eq!(fixed(1e-30), [0; 4]);
        assert_eq!(fixed(-1e-30), [u32::MAX, u32::MAX, u32::MAX, 0]);
    }

    #[test]
    fn worley_mirrors_follow_the_search_table() {
        assert_eq!(search_radius(Metric::Euclidean, 2, 0.66), 1);
        assert_eq!(search_radius(Metric::Euclidean, 2, 0.67), 2);
        assert_eq!(search_radius(Metric::Euclidean, 3, 0.51), 2);
        assert_eq!(search_radius(Metric::Manhattan, 3, 0.7), 3);
        assert_eq!(search_radius(Metric::Chebyshev, 3, 1.0), 1);
        let (near, scale) = placement(0.5, 2);
        assert_eq!(scale, 0.5 / 65536.0);
        assert_eq!(near, 0.25 + 0.25 / 65536.0);
    }
}
