//! Orbit-density histograms on the GPU through [`wgsl::DENSITY`](crate::wgsl::DENSITY):
//! fractal-core's Buddhabrot family and strange attractors, and fractal-lsys's chaos game,
//! counted with `atomicAdd` into fractal-core's own [`Histogram`] (so its tone maps and
//! renders apply unchanged).
//!
//! [`DensityKernel`] says how the GPU samples, splits the work and keeps bins from
//! wrapping.

use bytemuck::{Pod, Zeroable};
use fractal_core::{
    Attractor, AttractorSampling, Buddhabrot, BuddhabrotDensity, Clifford, Complex64, DeJong,
    DensityStats, Henon, Histogram, Lorenz, Nebulabrot, NebulabrotDensity, Orbits, Sampling,
    Viewport,
};
use fractal_lsys::{ChaosSettings, Ifs2, MAX_MAP_DENSITY_BINS, MAX_RENDER_POINTS, MAX_TRANSIENT};

use crate::{Error, GpuContext, dispatch};

/// Most sample points [`DensityKernel::buddhabrot_at`] takes in one call (2²⁴).
pub const MAX_GIVEN_SAMPLES: u64 = 1 << 24;

/// Points per GPU chain of the chaos game unless told otherwise
/// ([`DensityKernel::with_chain_length`]).
pub const DEFAULT_CHAIN_LENGTH: u32 = 4096;

/// Invocations per workgroup (1D).
const WORKGROUP: u32 = 64;

/// Worst-case steps per dispatch of the Buddhabrot kernel (samples × iteration limit).
const BUDDHABROT_DISPATCH_STEPS: u64 = 1 << 28;

/// Points (transients included) per dispatch of the chain kernels.
const CHAIN_DISPATCH_STEPS: u64 = 1 << 26;

/// The attractor numbers of the kernel (`DensityParams::kind`).
pub mod attractor_kind {
    /// [`Clifford`](fractal_core::Clifford).
    pub const CLIFFORD: u32 = 0;
    /// [`DeJong`](fractal_core::DeJong).
    pub const DE_JONG: u32 = 1;
    /// [`Henon`](fractal_core::Henon).
    pub const HENON: u32 = 2;
    /// [`Lorenz`](fractal_core::Lorenz).
    pub const LORENZ: u32 = 3;
}

const FLAG_BOUNDED: u32 = 1;
const FLAG_BY_MAP: u32 = 2;

/// The density kernels' parameters (WGSL `DensityParams`, binding 0): a view, a dispatch's
/// items and the parameters of one family. The fields a family does not use are zero; the
/// WGSL source says which family reads which.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct DensityParams {
    /// The view's centre in the plane.
    pub center: [f32; 2],
    /// `(cos θ, sin θ)` divided by the pixel size: plane offsets to pixels.
    pub axis: [f32; 2],
    /// Half the histogram's width and height, in bins.
    pub half_size: [f32; 2],
    /// Histogram width in bins.
    pub width: u32,
    /// Histogram height in bins.
    pub height: u32,
    /// The attractor (an [`attractor_kind`] constant); unused by the other families.
    pub kind: u32,
    /// Flag bits: `1` bounded orbits (the anti-Buddhabrot), `2` the chaos game counted per
    /// map.
    pub flags: u32,
    /// Low word of the dispatch's first item (sample or chain).
    pub first_lo: u32,
    /// High word of the dispatch's first item.
    pub first_hi: u32,
    /// Items in this dispatch.
    pub count: u32,
    /// Chains: points per chain; unused by the Buddhabrot.
    pub steps: u32,
    /// Chains: the index of the last chain, which may be shorter.
    pub last_item: u32,
    /// Chains: the points of the last chain.
    pub last_steps: u32,
    /// Chains: steps discarded before counting.
    pub transient: u32,
    /// Low word of the seed.
    pub seed_lo: u32,
    /// High word of the seed.
    pub seed_hi: u32,
    /// Buddhabrot: the smallest escape count recorded.
    pub min_iterations: u32,
    /// Chaos game: the number of maps.
    pub map_count: u32,
    /// Bins of one channel (`width · height`).
    pub bins: u32,
    /// Buddhabrot: the squared escape radius.
    pub r2: f32,
    /// Attractors: the escape radius (a coordinate past it, or NaN, is a divergence).
    pub radius: f32,
    /// Buddhabrot: the sampled rectangle `(re₀, im₀, re₁ − re₀, im₁ − im₀)`.
    pub region: [f32; 4],
    /// Attractors: `(a, b, c, d)`, or Lorenz's `(σ, ρ, β, dt)`.
    pub coefficients: [f32; 4],
    /// Attractors: the start before the offsets `(x, y, z, 0)`; chaos game: the first map's
    /// fixed point `(x, y)`.
    pub start: [f32; 4],
    /// Buddhabrot: the channels' iteration limits `(x, y, z)` and the channel count (`w`);
    /// chaos game: `x` is the last map of positive probability.
    pub limits: [u32; 4],
    /// Attractors: the half-width of the starting offsets.
    pub spread: f32,
    /// Padding to the WGSL layout; zero.
    pub _pad0: u32,
    /// Padding to the WGSL layout; zero.
    pub _pad1: u32,
    /// Padding to the WGSL layout; zero.
    pub _pad2: u32,
}

/// One affine map of the chaos-game kernel (WGSL `IfsMap`, binding 5): `m` holds the
/// matrix's columns (glam's `x_axis`, then `y_axis`), `t` the translation, `threshold` the
/// cumulative probability up to and including this map in units of 2⁻³².
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct IfsMap {
    /// The matrix's columns, glam's `x_axis` then `y_axis`: `x′ = m[0]·x + m[2]·y + t[0]`.
    pub m: [f32; 4],
    /// The translation.
    pub t: [f32; 2],
    /// The cumulative probability up to and including this map, in units of 2⁻³².
    pub threshold: u32,
    /// Padding to the WGSL layout; zero.
    pub _pad: u32,
}

impl IfsMap {
    fn new(m: [f32; 4], t: [f32; 2], threshold: u32) -> Self {
        Self {
            m,
            t,
            threshold,
            _pad: 0,
        }
    }
}

mod sealed {
    pub trait Sealed {}
}

/// A strange attractor of fractal-core that the GPU kernel mirrors: [`Clifford`],
/// [`DeJong`], [`Henon`] and [`Lorenz`] (in f32; the trigonometric maps use WGSL's `sin`
/// and `cos`, which Vulkan specifies to 2⁻¹¹ absolute, where the CPU uses its own f64 ones).
pub trait GpuAttractor: Attractor + sealed::Sealed {
    /// The kernel parameters of this attractor: its kind, coefficients, start and escape
    /// radius; the view and sampling fields are zero.
    fn density_params(&self) -> DensityParams;
}

fn attractor_params<A: Attractor>(a: &A, kind: u32, coefficients: [f64; 4]) -> DensityParams {
    let mut p = DensityParams::zeroed();
    p.kind = kind;
    p.coefficients = coefficients.map(|c| c as f32);
    for (s, &c) in p.start.iter_mut().zip(a.start().as_ref()) {
        *s = c as f32;
    }
    p.radius = a.escape_radius() as f32;
    p
}

impl sealed::Sealed for Clifford {}
impl GpuAttractor for Clifford {
    fn density_params(&self) -> DensityParams {
        let k = [self.a(), self.b(), self.c(), self.d()];
        attractor_params(self, attractor_kind::CLIFFORD, k)
    }
}

impl sealed::Sealed for DeJong {}
impl GpuAttractor for DeJong {
    fn density_params(&self) -> DensityParams {
        let k = [self.a(), self.b(), self.c(), self.d()];
        attractor_params(self, attractor_kind::DE_JONG, k)
    }
}

impl sealed::Sealed for Henon {}
impl GpuAttractor for Henon {
    fn density_params(&self) -> DensityParams {
        let k = [self.a(), self.b(), 0.0, 0.0];
        attractor_params(self, attractor_kind::HENON, k)
    }
}

impl sealed::Sealed for Lorenz {}
impl GpuAttractor for Lorenz {
    fn density_params(&self) -> DensityParams {
        let k = [self.sigma(), self.rho(), self.beta(), self.dt()];
        attractor_params(self, attractor_kind::LORENZ, k)
    }
}

/// A Buddhabrot density of given sample points ([`DensityKernel::buddhabrot_at`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SampledDensity {
    /// Visit counts, one bin per pixel of the view.
    pub histogram: Histogram,
    /// The counters, as fractal-core's renders count them (iterations include the GPU's
    /// Brent cycle exits, which the CPU takes at other steps).
    pub stats: DensityStats,
    /// Per sample, the number of orbit points recorded: the GPU's f32 twin of
    /// [`Buddhabrot::orbit_length`], with 0 for `None`.
    pub lengths: Vec<u32>,
}

/// The orbit-density kernels, compiled once for a context.
///
/// **Samples.** The GPU does not replay the CPU's `Pcg64Mcg` streams (they are sequential
/// per chunk): its random numbers are PCG hashes of (seed, item, draw), so a GPU density is
/// another sample of the same distribution, not the CPU's image bit for bit. Where exact
/// parity matters, [`DensityKernel::buddhabrot_at`] takes the sample points from the caller.
///
/// **Chains.** One invocation runs one chain of points after its own transient. For
/// attractors the chains are the sampling's orbits (as many, as long, from the same kind of
/// start); give the sampling many orbits to keep a GPU busy. A chaos-game chunk of the CPU
/// (2¹⁶ points) is cut into chains of [`DEFAULT_CHAIN_LENGTH`] points, each from the first
/// map's fixed point, which lies on the attractor. [`DensityKernel::with_chain_length`] sets
/// the length of both (the last chain is shorter, so that the total is exactly the CPU's
/// number of points). Splitting attractor orbits is only sound when the transient forgets
/// the start: for the Lorenz flow (64 orbits from (1, 1, 1) ± 10⁻³, 1000 RK4 steps of 0.01
/// discarded) chains of 4096 points put the total variation from the CPU's density at 0.061
/// on a 16 × 16 grid, against 0.017 between two CPU seeds (0.013 unsplit), because the
/// chains' first time units follow the same path.
///
/// **Overflow.** `atomicAdd` wraps at 2³², and a saturating add would need a
/// compare-exchange loop per visit (several times slower under contention). Instead no bin
/// can wrap: a render runs in batches that record at most `u32::MAX` points in all (the
/// bound is known before dispatching: samples × iteration limit, or chain points), each batch
/// is read back and added to the result with saturation, as
/// [`Histogram::merge`](fractal_core::Histogram::merge) does. The counters (points,
/// contributing samples, iterations) are bounded the same way and summed in `u64` on the
/// host.
///
/// **Precision.** Orbits, sample points and the view mapping are f32, so views whose pixels
/// are finer than about 2⁻¹⁶ of their centre's magnitude (zooms past about 10⁴ at the
/// Buddhabrot's scale) lose detail, as the escape-time kernels do.
///
/// **Running time.** One invocation runs one sample's orbit or one chain; desktop drivers
/// stop dispatches that run for seconds, so keep chains (attractor orbits of millions of
/// points, say) short with [`DensityKernel::with_chain_length`] where the start is forgotten
/// quickly.
///
/// ```no_run
/// use fractal_core::{Buddhabrot, Complex64, Palette, ToneMap, Viewport};
/// use fractal_gpu::{DensityKernel, GpuContext};
/// let kernel = DensityKernel::new(&GpuContext::shared()?)?;
/// let view = Viewport::new(Complex64::new(-0.5, 0.0), 4.0, 200, 200)?;
/// let b = Buddhabrot::new(view).with_samples(1 << 20)?;
/// let d = kernel.buddhabrot(&b)?;
/// assert_eq!(d.histogram.total(), d.stats.points);
/// let image = d.to_rgba(ToneMap::Log, &Palette::named("grey")?);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct DensityKernel {
    gpu: GpuContext,
    random: wgpu::ComputePipeline,
    given: wgpu::ComputePipeline,
    attractor: wgpu::ComputePipeline,
    chaos: wgpu::ComputePipeline,
    chain_length: Option<u32>,
    max_histogram_bytes: u64,
    batch_points: u64,
}

/// One render: a pipeline over `items` items in dispatches and read-back batches.
struct Job<'a> {
    pipeline: &'a wgpu::ComputePipeline,
    params: DensityParams,
    /// `u32` words of the histogram (all channels or maps).
    words: u64,
    items: u64,
    per_dispatch: u64,
    per_batch: u64,
    inputs: &'a [(u32, &'a wgpu::Buffer)],
}

/// What a render counted.
struct Outcome {
    counts: Vec<u32>,
    contributing: u64,
    points: u64,
    iterations: u64,
    diverged: Option<u64>,
}

impl DensityKernel {
    /// Compiles [`wgsl::DENSITY`](crate::wgsl::DENSITY)'s four entry points for `gpu`.
    ///
    /// # Errors
    /// [`Error::Gpu`] when the driver rejects the shader, [`Error::DeviceLost`].
    pub fn new(gpu: &GpuContext) -> Result<Self, Error> {
        let [random, given, attractor, chaos] = dispatch::compile(
            gpu,
            "fractal-gpu density",
            crate::wgsl::DENSITY,
            [
                "buddhabrot_random",
                "buddhabrot_given",
                "attractor_chains",
                "chaos_chains",
            ],
        )?;
        Ok(Self {
            gpu: gpu.clone(),
            random,
            given,
            attractor,
            chaos,
            chain_length: None,
            max_histogram_bytes: u64::MAX,
            batch_points: u64::from(u32::MAX),
        })
    }

    /// The context the kernels run on.
    pub fn context(&self) -> &GpuContext {
        &self.gpu
    }

    /// The same kernels with GPU chains of `points` points (at least 1) for the chaos game
    /// (instead of [`DEFAULT_CHAIN_LENGTH`]) and for attractors (whose orbits are then
    /// split into chains of this length, each with its own start and transient, instead of
    /// one chain per orbit). Shorter chains mean more parallel work and more transients;
    /// they estimate the same density only when the transient forgets the start (see [`DensityKernel`]:
    /// not so for the Lorenz flow's default sampling).
    pub fn with_chain_length(mut self, points: u32) -> Self {
        self.chain_length = Some(points.max(1));
        self
    }

    /// The same kernels refusing histograms (all channels or maps together) over `bytes`
    /// bytes, below the device's own storage-binding limit.
    pub fn with_max_histogram_bytes(mut self, bytes: u64) -> Self {
        self.max_histogram_bytes = bytes;
        self
    }

    /// The same kernels reading the histogram back (and adding it to the result with
    /// saturation) after at most `points` recorded points, clamped to `1..=u32::MAX` (the
    /// default, which no bin can exceed between read-backs; see [`DensityKernel`]). A batch
    /// holds at least one sample or chain, so a smaller bound costs read-backs, never
    /// correctness; the counts do not depend on it.
    pub fn with_batch_points(mut self, points: u64) -> Self {
        self.batch_points = points.clamp(1, u64::from(u32::MAX));
        self
    }

    /// The density of `b` with its samples drawn on the GPU (uniform over its sample
    /// region from PCG hashes of its seed and the sample index: another sample of the same
    /// density as [`Buddhabrot::density`], see [`DensityKernel`]), orbits in f32.
    ///
    /// # Errors
    /// [`Error::Unsupported`] for Metropolis sampling or an escape radius over 1.8·10¹⁹
    /// (whose square f32 cannot hold); [`Error::LimitExceeded`] for a
    /// histogram over the device's storage-binding size (or
    /// [`DensityKernel::with_max_histogram_bytes`]); [`Error::Gpu`],
    /// [`Error::DeviceLost`], [`Error::ReadBack`] from the device.
    pub fn buddhabrot(&self, b: &Buddhabrot) -> Result<BuddhabrotDensity, Error> {
        let ([histogram], stats) = self.channels(b, [b.max_iterations()])?;
        Ok(BuddhabrotDensity { histogram, stats })
    }

    /// The three channels of `n`, from one pass over the samples as on the CPU (see
    /// [`DensityKernel::buddhabrot`]).
    ///
    /// # Errors
    /// As [`DensityKernel::buddhabrot`].
    pub fn nebulabrot(&self, n: &Nebulabrot) -> Result<NebulabrotDensity, Error> {
        let (channels, stats) = self.channels(&n.base(), n.limits())?;
        Ok(NebulabrotDensity { channels, stats })
    }

    /// The density of `b` over the given sample points `samples` (rounded to f32) instead
    /// of random ones, with each sample's recorded orbit length: for checking the GPU
    /// against [`Buddhabrot::orbit_length`], or for sample sets of your own. `b`'s sample
    /// count, seed and sampling are not used.
    ///
    /// # Errors
    /// [`Error::Core`] (`OutOfRange`) for no samples, (`NonFinite`) for a non-finite one;
    /// [`Error::LimitExceeded`] for more than [`MAX_GIVEN_SAMPLES`]; otherwise as
    /// [`DensityKernel::buddhabrot`].
    pub fn buddhabrot_at(
        &self,
        b: &Buddhabrot,
        samples: &[Complex64],
    ) -> Result<SampledDensity, Error> {
        let n = samples.len() as u64;
        if n == 0 {
            return Err(fractal_core::Error::OutOfRange {
                name: "samples",
                value: 0.0,
                expected: "at least one sample point",
            }
            .into());
        }
        if n > MAX_GIVEN_SAMPLES {
            return Err(Error::LimitExceeded {
                what: "given Buddhabrot samples",
                requested: n,
                limit: MAX_GIVEN_SAMPLES,
            });
        }
        let mut points = Vec::with_capacity(samples.len());
        for c in samples {
            for v in [c.re, c.im] {
                if !v.is_finite() {
                    return Err(fractal_core::Error::NonFinite {
                        name: "sample",
                        value: v,
                    }
                    .into());
                }
            }
            points.push([c.re as f32, c.im as f32]);
        }
        let limits = [b.max_iterations()];
        let params = buddhabrot_params(b, &limits)?;
        let gpu = &self.gpu;
        let input = dispatch::input(
            gpu,
            "Buddhabrot samples",
            bytemuck::cast_slice(&points),
            wgpu::BufferUsages::STORAGE,
        )?;
        let lengths = gpu.scoped("buffer creation", || {
            gpu.device().create_buffer(&wgpu::BufferDescriptor {
                label: Some("orbit lengths"),
                size: n * 4,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            })
        })?;
        let (per_dispatch, per_batch) = buddhabrot_batches(gpu, &limits, self.batch_points);
        let out = self.run(&Job {
            pipeline: &self.given,
            params,
            words: bins(&b.view()),
            items: n,
            per_dispatch,
            per_batch,
            inputs: &[(3, &input), (4, &lengths)],
        })?;
        let staging = gpu.scoped("buffer creation", || {
            gpu.device().create_buffer(&wgpu::BufferDescriptor {
                label: Some("orbit lengths read-back"),
                size: n * 4,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        })?;
        gpu.scoped("read-back", || {
            let mut encoder = gpu.device().create_command_encoder(&Default::default());
            encoder.copy_buffer_to_buffer(&lengths, 0, &staging, 0, n * 4);
            gpu.queue().submit([encoder.finish()]);
        })?;
        let lengths: Vec<u32> = bytemuck::pod_collect_to_vec(&gpu.read(&staging, n * 4)?);
        let stats = DensityStats {
            samples: n,
            contributing: out.contributing,
            iterations: out.iterations,
            points: out.points,
        };
        let [histogram] = split(&out.counts, &b.view())?;
        Ok(SampledDensity {
            histogram,
            stats,
            lengths,
        })
    }

    fn channels<const K: usize>(
        &self,
        b: &Buddhabrot,
        limits: [u32; K],
    ) -> Result<([Histogram; K], DensityStats), Error> {
        let params = buddhabrot_params(b, &limits)?;
        let (per_dispatch, per_batch) = buddhabrot_batches(&self.gpu, &limits, self.batch_points);
        let out = self.run(&Job {
            pipeline: &self.random,
            params,
            words: bins(&b.view()) * K as u64,
            items: b.samples(),
            per_dispatch,
            per_batch,
            inputs: &[],
        })?;
        let stats = DensityStats {
            samples: b.samples(),
            contributing: out.contributing,
            iterations: out.iterations,
            points: out.points,
        };
        Ok((split(&out.counts, &b.view())?, stats))
    }

    /// The density of `attractor` in `view`: `sampling.points()` points in all, from one
    /// GPU chain per orbit of `sampling` (or chains of
    /// [`DensityKernel::with_chain_length`] points), each starting at the attractor's
    /// start plus uniform offsets in `[−spread, spread]` per coordinate (PCG hashes of the
    /// seed and the chain), discarding `sampling.transient()` steps first;
    /// counted per pixel with the CPU's view mapping, in f32. Another sample of the density
    /// of [`attractor_histogram`](fractal_core::attractor_histogram), with the same number
    /// of points.
    ///
    /// # Errors
    /// [`Error::Core`] (`Diverged`, the step counted within its GPU chain, transient
    /// included) when an orbit leaves the escape radius or becomes NaN; (`OutOfRange`) when
    /// the start plus the spread can leave the escape radius; [`Error::LimitExceeded`] for a
    /// transient over 2³¹ steps, more than `u32::MAX` chains or an oversized histogram;
    /// [`Error::Gpu`], [`Error::DeviceLost`], [`Error::ReadBack`] from the device.
    pub fn attractor<A: GpuAttractor>(
        &self,
        attractor: &A,
        view: &Viewport,
        sampling: &AttractorSampling,
    ) -> Result<Histogram, Error> {
        let mut params = attractor.density_params();
        let radius = attractor.escape_radius();
        let spread = sampling.spread();
        for &c in attractor.start().as_ref() {
            if c.abs() + spread > radius || c.is_nan() {
                return Err(fractal_core::Error::OutOfRange {
                    name: "spread",
                    value: spread,
                    expected: "starting points inside the attractor's escape radius",
                }
                .into());
            }
        }
        params.spread = spread as f32;
        let transient = sampling.transient();
        if transient > 1 << 31 {
            return Err(Error::LimitExceeded {
                what: "attractor transient steps",
                requested: transient,
                limit: 1 << 31,
            });
        }
        params.transient = transient as u32;
        let seed = sampling.seed();
        (params.seed_lo, params.seed_hi) = (seed as u32, (seed >> 32) as u32);
        // One chain per orbit unless told otherwise (orbits of more than 2³¹ points are
        // cut into chains of 2³¹).
        let length = self
            .chain_length
            .map_or(sampling.points_per_orbit().min(1 << 31), u64::from);
        let out = self.chains(
            &self.attractor,
            params,
            view,
            (1, length),
            sampling.points(),
            &[],
        )?;
        if let Some(step) = out.diverged {
            return Err(fractal_core::Error::Diverged { step }.into());
        }
        let [h] = split(&out.counts, view)?;
        Ok(h)
    }

    /// The density of `settings.points` chaos-game points of `ifs` in the pixels of
    /// `view` (supersampling ignored, points outside dropped), as
    /// [`Ifs2::histogram`](fractal_lsys::Ifs2::histogram) counts them: GPU chains of
    /// [`DensityKernel::with_chain_length`] points, each from the first map's fixed point
    /// with `settings.transient` points discarded, maps picked by their probabilities from
    /// PCG hashes of the seed, the chain and the step, in f32.
    ///
    /// # Errors
    /// [`Error::Core`] (`OutOfRange`) for zero points; [`Error::LimitExceeded`] for more
    /// than [`MAX_RENDER_POINTS`](fractal_lsys::MAX_RENDER_POINTS) points, a transient over
    /// [`MAX_TRANSIENT`](fractal_lsys::MAX_TRANSIENT) or an oversized histogram;
    /// [`Error::Gpu`], [`Error::DeviceLost`], [`Error::ReadBack`] from the device.
    pub fn chaos_game(
        &self,
        ifs: &Ifs2,
        settings: &ChaosSettings,
        view: &Viewport,
    ) -> Result<Histogram, Error> {
        let [h] = split(&self.chaos(ifs, settings, view, false)?, view)?;
        Ok(h)
    }

    /// [`DensityKernel::chaos_game`] counted per map: one histogram per map of `ifs`, in
    /// order, whose sum is the plain density. For colouring by map,
    /// [`MapDensity::from_histograms`](fractal_lsys::MapDensity::from_histograms) gathers them
    /// into fractal-lsys's per-map density and its `to_rgba`.
    ///
    /// # Errors
    /// As [`DensityKernel::chaos_game`], and [`Error::LimitExceeded`] for more than
    /// [`MAX_MAP_DENSITY_BINS`](fractal_lsys::MAX_MAP_DENSITY_BINS) pixels × maps.
    pub fn chaos_game_by_map(
        &self,
        ifs: &Ifs2,
        settings: &ChaosSettings,
        view: &Viewport,
    ) -> Result<Vec<Histogram>, Error> {
        let cells = bins(view).saturating_mul(ifs.maps().len() as u64);
        if cells > MAX_MAP_DENSITY_BINS {
            return Err(Error::LimitExceeded {
                what: "per-map density bins",
                requested: cells,
                limit: MAX_MAP_DENSITY_BINS,
            });
        }
        split_vec(&self.chaos(ifs, settings, view, true)?, view)
    }

    fn chaos(
        &self,
        ifs: &Ifs2,
        settings: &ChaosSettings,
        view: &Viewport,
        by_map: bool,
    ) -> Result<Vec<u32>, Error> {
        if settings.points == 0 {
            return Err(fractal_core::Error::OutOfRange {
                name: "points",
                value: 0.0,
                expected: "at least 1",
            }
            .into());
        }
        if settings.points > MAX_RENDER_POINTS {
            return Err(Error::LimitExceeded {
                what: "chaos-game points",
                requested: settings.points,
                limit: MAX_RENDER_POINTS,
            });
        }
        if settings.transient > MAX_TRANSIENT {
            return Err(Error::LimitExceeded {
                what: "chaos-game transient",
                requested: settings.transient,
                limit: MAX_TRANSIENT,
            });
        }
        let (maps, fallback) = ifs_maps(ifs)?;
        let mut params = DensityParams::zeroed();
        params.map_count = maps.len() as u32;
        params.limits[0] = fallback;
        params.transient = settings.transient as u32;
        (params.seed_lo, params.seed_hi) = (settings.seed as u32, (settings.seed >> 32) as u32);
        let start = fixed_point(&ifs.maps()[0]);
        params.start = [start[0] as f32, start[1] as f32, 0.0, 0.0];
        if by_map {
            params.flags |= FLAG_BY_MAP;
        }
        let input = dispatch::input(
            &self.gpu,
            "IFS maps",
            bytemuck::cast_slice(&maps),
            wgpu::BufferUsages::STORAGE,
        )?;
        let layers = if by_map { maps.len() as u64 } else { 1 };
        let length = u64::from(self.chain_length.unwrap_or(DEFAULT_CHAIN_LENGTH));
        let out = self.chains(
            &self.chaos,
            params,
            view,
            (layers, length),
            settings.points,
            &[(5, &input)],
        )?;
        Ok(out.counts)
    }

    /// Runs `points` points in chains of `length` points into `layers` histograms.
    fn chains(
        &self,
        pipeline: &wgpu::ComputePipeline,
        mut params: DensityParams,
        view: &Viewport,
        (layers, length): (u64, u64),
        points: u64,
        inputs: &[(u32, &wgpu::Buffer)],
    ) -> Result<Outcome, Error> {
        let length = length.clamp(1, points.max(1));
        let chains = points.div_ceil(length);
        if chains > u64::from(u32::MAX) {
            return Err(Error::LimitExceeded {
                what: "GPU chains (points / chain length)",
                requested: chains,
                limit: u64::from(u32::MAX),
            });
        }
        params.steps = length as u32;
        params.last_item = (chains - 1) as u32;
        params.last_steps = (points - (chains - 1) * length) as u32;
        view_params(&mut params, view);
        let work = length + u64::from(params.transient);
        let per_batch = (self.batch_points / length).max(1);
        let per_dispatch = (CHAIN_DISPATCH_STEPS / work)
            .max(u64::from(WORKGROUP))
            .min(max_items(&self.gpu))
            .min(per_batch);
        self.run(&Job {
            pipeline,
            params,
            words: bins(view) * layers,
            items: chains,
            per_dispatch,
            per_batch,
            inputs,
        })
    }

    /// Runs a job: clears the histogram, dispatches batch after batch, reads each back and
    /// adds it to the result with saturation.
    fn run(&self, job: &Job<'_>) -> Result<Outcome, Error> {
        let gpu = &self.gpu;
        let limits = gpu.limits();
        let bytes = job.words.saturating_mul(4);
        let limit = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size)
            .min(self.max_histogram_bytes);
        if bytes > limit {
            return Err(Error::LimitExceeded {
                what: "bytes of density histogram",
                requested: bytes,
                limit,
            });
        }
        let words = usize::try_from(job.words).map_err(|_| Error::LimitExceeded {
            what: "bytes of density histogram",
            requested: bytes,
            limit: usize::MAX as u64,
        })?;
        let mut counts: Vec<u32> = Vec::new();
        counts
            .try_reserve_exact(words)
            .map_err(|_| Error::LimitExceeded {
                what: "bytes of density histogram on the host",
                requested: bytes,
                limit: isize::MAX as u64,
            })?;
        counts.resize(words, 0);
        let device = gpu.device();
        let (uniform, histogram, stats, staging, stats_staging) =
            gpu.scoped("buffer creation", || {
                let buffer = |label, size, usage| {
                    device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some(label),
                        size,
                        usage,
                        mapped_at_creation: false,
                    })
                };
                use wgpu::BufferUsages as U;
                (
                    buffer(
                        "density params",
                        size_of::<DensityParams>() as u64,
                        U::UNIFORM | U::COPY_DST,
                    ),
                    buffer("histogram", bytes, U::STORAGE | U::COPY_SRC | U::COPY_DST),
                    buffer("density stats", 16, U::STORAGE | U::COPY_SRC | U::COPY_DST),
                    buffer("histogram read-back", bytes, U::MAP_READ | U::COPY_DST),
                    buffer("stats read-back", 16, U::MAP_READ | U::COPY_DST),
                )
            })?;
        let bind_group = gpu.scoped("bind group creation", || {
            let mut entries = vec![
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: histogram.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: stats.as_entire_binding(),
                },
            ];
            entries.extend(
                job.inputs
                    .iter()
                    .map(|(binding, buffer)| wgpu::BindGroupEntry {
                        binding: *binding,
                        resource: buffer.as_entire_binding(),
                    }),
            );
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("density bindings"),
                layout: &job.pipeline.get_bind_group_layout(0),
                entries: &entries,
            })
        })?;
        let mut out = Outcome {
            counts: Vec::new(),
            contributing: 0,
            points: 0,
            iterations: 0,
            diverged: None,
        };
        let mut params = job.params;
        let mut done = 0u64;
        while done < job.items {
            let batch = job.per_batch.min(job.items - done);
            gpu.scoped("dispatch", || {
                gpu.queue()
                    .write_buffer(&stats, 0, bytemuck::cast_slice(&[0u32, 0, 0, u32::MAX]));
                let mut encoder = device.create_command_encoder(&Default::default());
                encoder.clear_buffer(&histogram, 0, None);
                gpu.queue().submit([encoder.finish()]);
            })?;
            let mut offset = 0;
            while offset < batch {
                let n = job.per_dispatch.min(batch - offset);
                let first = done + offset;
                params.first_lo = first as u32;
                params.first_hi = (first >> 32) as u32;
                params.count = n as u32;
                gpu.scoped("dispatch", || {
                    gpu.queue()
                        .write_buffer(&uniform, 0, bytemuck::bytes_of(&params));
                    let mut encoder = device.create_command_encoder(&Default::default());
                    {
                        let mut pass = encoder.begin_compute_pass(&Default::default());
                        pass.set_pipeline(job.pipeline);
                        pass.set_bind_group(0, &bind_group, &[]);
                        pass.dispatch_workgroups((n as u32).div_ceil(WORKGROUP), 1, 1);
                    }
                    gpu.queue().submit([encoder.finish()]);
                })?;
                offset += n;
            }
            gpu.scoped("read-back", || {
                let mut encoder = device.create_command_encoder(&Default::default());
                encoder.copy_buffer_to_buffer(&histogram, 0, &staging, 0, bytes);
                encoder.copy_buffer_to_buffer(&stats, 0, &stats_staging, 0, 16);
                gpu.queue().submit([encoder.finish()]);
            })?;
            let data = gpu.read(&staging, bytes)?;
            let batch_counts: &[u32] = bytemuck::cast_slice(&data);
            for (total, &c) in counts.iter_mut().zip(batch_counts) {
                *total = total.saturating_add(c);
            }
            let s: Vec<u32> = bytemuck::pod_collect_to_vec(&gpu.read(&stats_staging, 16)?);
            out.contributing += u64::from(s[0]);
            out.points += u64::from(s[1]);
            out.iterations += u64::from(s[2]);
            if s[3] != u32::MAX && out.diverged.is_none() {
                out.diverged = Some(u64::from(s[3]));
            }
            done += batch;
            if out.diverged.is_some() {
                break;
            }
        }
        out.counts = counts;
        Ok(out)
    }
}

/// The largest number of invocations of one 1D dispatch.
fn max_items(gpu: &GpuContext) -> u64 {
    u64::from(gpu.limits().max_compute_workgroups_per_dimension) * u64::from(WORKGROUP)
}

/// Samples per dispatch and per read-back batch: a sample records at most `lmax` points
/// per channel and takes at most `2·lmax` steps, so a batch of `u32::MAX / 2·lmax` samples
/// cannot wrap a bin or a counter.
fn buddhabrot_batches(gpu: &GpuContext, limits: &[u32], batch_points: u64) -> (u64, u64) {
    let lmax = u64::from(limits.iter().copied().max().unwrap_or(1).max(1));
    let per_batch = (batch_points / (2 * lmax)).max(1);
    let per_dispatch = (BUDDHABROT_DISPATCH_STEPS / lmax)
        .max(u64::from(WORKGROUP))
        .min(max_items(gpu))
        .min(per_batch);
    (per_dispatch, per_batch)
}

/// The view's bins.
fn bins(view: &Viewport) -> u64 {
    u64::from(view.width()) * u64::from(view.height())
}

/// The view fields: `Viewport::pixel_map`'s coefficients, rounded to f32.
fn view_params(p: &mut DensityParams, view: &Viewport) {
    let inv = 1.0 / view.pixel_size();
    let (sin, cos) = view.rotation().sin_cos();
    p.center = [view.center().re as f32, view.center().im as f32];
    p.axis = [(cos * inv) as f32, (sin * inv) as f32];
    p.half_size = [
        (0.5 * f64::from(view.width())) as f32,
        (0.5 * f64::from(view.height())) as f32,
    ];
    p.width = view.width();
    p.height = view.height();
    // At most MAX_PIXELS (2²⁸) bins.
    p.bins = view.width() * view.height();
}

fn buddhabrot_params(b: &Buddhabrot, limits: &[u32]) -> Result<DensityParams, Error> {
    if let Sampling::Metropolis(_) = b.sampling() {
        return Err(Error::Unsupported(
            "Metropolis–Hastings sampling of the Buddhabrot (its chains are sequential); \
             use Sampling::Uniform on the GPU"
                .into(),
        ));
    }
    let mut p = DensityParams::zeroed();
    view_params(&mut p, &b.view());
    if b.orbits() == Orbits::Bounded {
        p.flags |= FLAG_BOUNDED;
    }
    p.min_iterations = b.min_iterations().max(1);
    let r2 = b.bailout() * b.bailout();
    if r2 > f64::from(f32::MAX) {
        return Err(Error::Unsupported(format!(
            "a Buddhabrot escape radius of {} (its square overflows f32; at most 1.8e19)",
            b.bailout()
        )));
    }
    p.r2 = r2 as f32;
    let (lo, hi) = b.sample_region();
    p.region = [
        lo.re as f32,
        lo.im as f32,
        (hi.re - lo.re) as f32,
        (hi.im - lo.im) as f32,
    ];
    let seed = b.seed();
    (p.seed_lo, p.seed_hi) = (seed as u32, (seed >> 32) as u32);
    for (l, &limit) in p.limits.iter_mut().zip(limits) {
        *l = limit;
    }
    p.limits[3] = limits.len() as u32;
    Ok(p)
}

/// The maps with their cumulative thresholds, and the last map with a positive
/// probability.
fn ifs_maps(ifs: &Ifs2) -> Result<(Vec<IfsMap>, u32), Error> {
    let maps = ifs.maps();
    if maps.is_empty() {
        return Err(Error::Unsupported("an IFS without maps".into()));
    }
    let probabilities = ifs.probabilities();
    let total: f64 = probabilities.iter().sum();
    let mut cumulative = 0.0;
    let mut fallback = 0;
    let mut out = Vec::with_capacity(maps.len());
    for (i, m) in maps.iter().enumerate() {
        let p = probabilities.get(i).copied().unwrap_or(0.0);
        if p > 0.0 {
            fallback = i as u32;
        }
        cumulative += p;
        let threshold = if i + 1 == maps.len() {
            u32::MAX
        } else {
            (cumulative / total * 4_294_967_296.0)
                .round()
                .clamp(0.0, 4_294_967_295.0) as u32
        };
        let a = m.matrix2;
        out.push(IfsMap::new(
            [
                a.x_axis.x as f32,
                a.x_axis.y as f32,
                a.y_axis.x as f32,
                a.y_axis.y as f32,
            ],
            [m.translation.x as f32, m.translation.y as f32],
            threshold,
        ));
    }
    Ok((out, fallback))
}

/// The fixed point of `m` in f64, as fractal-lsys computes the chain's start: `(I − A)⁻¹ t`,
/// or `t` when `I − A` is singular.
fn fixed_point(m: &glam::DAffine2) -> [f64; 2] {
    let a = glam::DMat2::IDENTITY - m.matrix2;
    if a.determinant() == 0.0 {
        return [m.translation.x, m.translation.y];
    }
    let p = a.inverse() * m.translation;
    [p.x, p.y]
}

/// The first `K` histograms of `view`'s size from consecutive runs of `counts`.
fn split<const K: usize>(counts: &[u32], view: &Viewport) -> Result<[Histogram; K], Error> {
    let v = split_vec(counts, view)?;
    v.try_into()
        .map_err(|_| Error::ReadBack("the histogram has the wrong number of channels".into()))
}

fn split_vec(counts: &[u32], view: &Viewport) -> Result<Vec<Histogram>, Error> {
    let n = bins(view) as usize;
    counts
        .chunks_exact(n.max(1))
        .map(|c| {
            let mut h = Histogram::new(view.width(), view.height())?;
            h.counts_mut().copy_from_slice(c);
            Ok(h)
        })
        .collect()
}
