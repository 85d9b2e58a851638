//! The Buddhabrot family: densities of Mandelbrot orbits instead of escape times.
//!
//! For each sampled parameter `c`, iterate `z ↦ z² + c` from `z₀ = 0` in `f64` and add the
//! orbit points `z₁ … z_n` to a [`crate::Histogram`] with one bin per pixel of a
//! [`crate::Viewport`]:
//!
//! - the **Buddhabrot** (Melinda Green, 1993) records escaping orbits, `n` being the escape
//!   count (the smallest `n ≥ 1` with `|z_n| > R`), filtered by `min ≤ n ≤ max`;
//! - the **anti-Buddhabrot** records the orbits that stay in the disc `|z| ≤ R` for `max`
//!   steps (`z₁ … z_max`);
//! - the **Nebulabrot** renders three Buddhabrots of the same samples with three iteration
//!   limits (classically 5000, 500, 50) as the red, green and blue channels.
//!
//! Sampling is uniform over a rectangle of the `c`-plane (default `[−2, 2] × [−2, 2]`, which
//! holds the whole set) or, for zoomed views where almost no uniform orbit passes the window,
//! a Metropolis–Hastings chain over `c` (Alexander Boswell, "The Buddhabrot technique:
//! Metropolis-Hastings", 2007) whose visits are importance-weighted (by `f(c₀) / f(c)`, see
//! [`Metropolis`]) so that both estimate the same density.
//!
//! Every render is a pure function of its parameters: samples are split into fixed chunks
//! ([`BUDDHABROT_CHUNK`] samples, or one Metropolis chain), each with its own `Pcg64Mcg`
//! seeded from `(seed, chunk index)` through `SplitMix64`, and the integer per-thread
//! histograms are merged by addition, so one seed gives the same bytes on any number of
//! threads.

use std::sync::atomic::{AtomicU64, Ordering};

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::{
    Complex64, DensityProgress, Error, Histogram, MAX_ITERATIONS_LIMIT, Palette, PixelMap,
    RgbaImage, ToneMap, Viewport, in_main_cardioid_or_bulb, rgb_density,
};

/// Samples per work chunk of a uniform render. Each chunk has its own generator seeded from
/// `(seed, chunk index)`, so this constant is part of what a seed means: changing it changes
/// the images.
pub const BUDDHABROT_CHUNK: u64 = 1 << 14;

/// The number of samples a [`Buddhabrot`] draws unless told otherwise (2²⁰).
pub const DEFAULT_BUDDHABROT_SAMPLES: u64 = 1 << 20;

/// The iteration limit a [`Buddhabrot`] uses unless told otherwise.
pub const DEFAULT_BUDDHABROT_ITERATIONS: u32 = 1000;

/// Melinda Green's Nebulabrot limits for the red, green and blue channels: 5000, 500, 50.
pub const NEBULABROT_CLASSIC_LIMITS: [u32; 3] = [5000, 500, 50];

/// Longest Metropolis chain accepted (2²⁴ states): it bounds the multiplicity of one state,
/// so that its fixed-point weight (at most 2⁶² per visit, see [`Buddhabrot::density`]) times
/// the multiplicity stays below 2⁸⁶, far from the `u128` the weights are summed in.
pub const MAX_CHAIN_LENGTH: u32 = 1 << 24;

fn no_progress(_: u64, _: u64) {}

fn finite(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}

/// Which orbits a density records.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Orbits {
    /// Orbits that escape within the iteration limit, with escape count `n` between the
    /// minimum and maximum: the Buddhabrot. Points of the main cardioid and the period-2
    /// disc are skipped without iterating (they never escape).
    #[default]
    Escaping,
    /// Orbits that stay in the escape disc for the whole iteration limit: the
    /// anti-Buddhabrot. The minimum iteration filter does not apply.
    Bounded,
}

/// How the parameters `c` are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Sampling {
    /// Independent uniform samples over the sampling rectangle.
    #[default]
    Uniform,
    /// A Metropolis–Hastings chain over `c` that favours orbits crossing the view.
    Metropolis(Metropolis),
}

/// Settings of Metropolis–Hastings sampling (Boswell 2007).
///
/// The chain's target density over `c` is proportional to `f(c)`, the number of orbit points
/// this render would put in the view (0 for an orbit that is not recorded, and outside the
/// sampling rectangle). A proposal is, with probability `fresh_probability`, a fresh uniform
/// sample of the rectangle, otherwise a mutation `c + s·(g₁, g₂)` with `g` approximately
/// standard normal (the Irwin–Hall sum of four uniforms, rescaled) and `s` one of
/// `mutation · view height · {1, 1/4, 1/16, 1/64}` chosen uniformly, so that the chain
/// explores at several scales. Both kernels are symmetric, so a proposal `c'` is accepted
/// with probability `min(1, f(c') / f(c))`.
///
/// Each visited state's orbit is added with weight `1 / f(c)`: for states distributed as
/// the target, the density then estimates the uniform-sampling one, `∫ orbit(c) dc`, up to
/// a constant (the normaliser `∫ f` is unknown and cancels in the tone map).
///
/// Each chain starts from the first contributing `c₀` among at most `start_tries` uniform
/// samples (a chain that finds none adds nothing). That start is uniform over the
/// contributing set, not distributed as the target, and chains in a small window rarely
/// leave the island of `c` they start in, so every state of a chain is also weighted by
/// `f(c₀)`: this is the importance weight of the start distribution against the target, and
/// since each step preserves the target, `E[f(c₀)·g(c_k)]` is proportional to the target
/// mean of `g` at every step `k`. The estimate is then unbiased without burn-in however
/// poorly the chains mix (poor mixing shows as noise, not as bias).
///
/// ```
/// use fractal_core::Metropolis;
/// let m = Metropolis::new().with_chain_length(10_000)?.with_fresh_probability(0.1)?;
/// assert_eq!(m.chain_length(), 10_000);
/// assert!(Metropolis::new().with_mutation(0.0).is_err());
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metropolis {
    chain_length: u32,
    mutation: f64,
    fresh_probability: f64,
    start_tries: u32,
}

impl Default for Metropolis {
    fn default() -> Self {
        Self::new()
    }
}

impl Metropolis {
    /// The defaults: chains of 4096 states, mutations of 0.1 view heights at the largest,
    /// a fresh uniform proposal with probability 0.1, at most 2²⁰ uniform tries to start.
    pub fn new() -> Self {
        Self {
            chain_length: 4096,
            mutation: 0.1,
            fresh_probability: 0.1,
            start_tries: 1 << 20,
        }
    }

    /// The number of states of each chain (its proposals, the start excluded).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] unless `1 ≤ n ≤` [`MAX_CHAIN_LENGTH`].
    pub fn with_chain_length(mut self, n: u32) -> Result<Self, Error> {
        if !(1..=MAX_CHAIN_LENGTH).contains(&n) {
            return Err(Error::OutOfRange {
                name: "chain_length",
                value: f64::from(n),
                expected: "1 to MAX_CHAIN_LENGTH (2^24)",
            });
        }
        self.chain_length = n;
        Ok(self)
    }

    /// The largest mutation step, in view heights.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinity, [`Error::OutOfRange`] unless `0 < s ≤ 1e6`.
    pub fn with_mutation(mut self, s: f64) -> Result<Self, Error> {
        let s = finite("mutation", s)?;
        if !(s > 0.0 && s <= 1e6) {
            return Err(Error::OutOfRange {
                name: "mutation",
                value: s,
                expected: "greater than 0 and at most 1e6 view heights",
            });
        }
        self.mutation = s;
        Ok(self)
    }

    /// The probability that a proposal is a fresh uniform sample instead of a mutation.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinity, [`Error::OutOfRange`] outside `[0, 1]`.
    pub fn with_fresh_probability(mut self, p: f64) -> Result<Self, Error> {
        let p = finite("fresh_probability", p)?;
        if !(0.0..=1.0).contains(&p) {
            return Err(Error::OutOfRange {
                name: "fresh_probability",
                value: p,
                expected: "between 0 and 1",
            });
        }
        self.fresh_probability = p;
        Ok(self)
    }

    /// The most uniform samples a chain draws to find a contributing start.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for 0.
    pub fn with_start_tries(mut self, n: u32) -> Result<Self, Error> {
        if n == 0 {
            return Err(Error::OutOfRange {
                name: "start_tries",
                value: 0.0,
                expected: "at least 1",
            });
        }
        self.start_tries = n;
        Ok(self)
    }

    /// States per chain.
    pub fn chain_length(&self) -> u32 {
        self.chain_length
    }
    /// The largest mutation step, in view heights.
    pub fn mutation(&self) -> f64 {
        self.mutation
    }
    /// The probability of a fresh uniform proposal.
    pub fn fresh_probability(&self) -> f64 {
        self.fresh_probability
    }
    /// The most uniform samples drawn to start a chain.
    pub fn start_tries(&self) -> u32 {
        self.start_tries
    }
}

/// Counters of a density render. All are exact integer sums, the same on any number of
/// threads.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct DensityStats {
    /// Parameters `c` evaluated: the uniform samples, or every Metropolis proposal plus the
    /// uniform tries that looked for each chain's start.
    pub samples: u64,
    /// Evaluated parameters whose orbit is recorded and puts at least one point in the view.
    pub contributing: u64,
    /// Steps `z ↦ z² + c` computed, over all passes.
    pub iterations: u64,
    /// Orbit points that landed in the view, unweighted (with Metropolis: over the evaluated
    /// proposals, each counted once).
    pub points: u64,
}

impl DensityStats {
    /// `contributing / samples` (0 without samples).
    pub fn contributing_fraction(&self) -> f64 {
        if self.samples == 0 {
            0.0
        } else {
            self.contributing as f64 / self.samples as f64
        }
    }

    fn add(&mut self, o: &Self) {
        self.samples += o.samples;
        self.contributing += o.contributing;
        self.iterations += o.iterations;
        self.points += o.points;
    }
}

/// A Buddhabrot or anti-Buddhabrot density and its counters.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BuddhabrotDensity {
    /// Visit counts, one bin per pixel of the view. With Metropolis sampling these are the
    /// importance-weighted densities, rescaled as [`Buddhabrot::density`] describes.
    pub histogram: Histogram,
    /// What the render did.
    pub stats: DensityStats,
}

impl BuddhabrotDensity {
    /// The density tone-mapped through `palette` ([`crate::Histogram::to_rgba`]).
    pub fn to_rgba(&self, tone: ToneMap, palette: &Palette) -> RgbaImage {
        self.histogram.to_rgba(tone, palette)
    }
}

/// The three channels of a Nebulabrot and its counters.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NebulabrotDensity {
    /// Red, green and blue densities, one bin per pixel of the view.
    pub channels: [Histogram; 3],
    /// What the render did (shared by the channels: one pass feeds all three).
    pub stats: DensityStats,
}

impl NebulabrotDensity {
    /// The channels as one image, each tone-mapped against its own maximum
    /// ([`crate::rgb_density`]).
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] if the channels were replaced by histograms of different
    /// sizes (never for a density as rendered).
    pub fn to_rgba(&self, tone: ToneMap) -> Result<RgbaImage, Error> {
        let [r, g, b] = &self.channels;
        rgb_density(r, g, b, tone)
    }
}

/// The rectangle of the `c`-plane that is sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Region {
    re0: f64,
    re1: f64,
    im0: f64,
    im1: f64,
}

impl Region {
    #[inline]
    fn sample(&self, rng: &mut Pcg64Mcg) -> Complex64 {
        let u = unit(rng.next_u64());
        let v = unit(rng.next_u64());
        Complex64::new(
            self.re0 + (self.re1 - self.re0) * u,
            self.im0 + (self.im1 - self.im0) * v,
        )
    }

    #[inline]
    fn contains(&self, c: Complex64) -> bool {
        c.re >= self.re0 && c.re <= self.re1 && c.im >= self.im0 && c.im <= self.im1
    }
}

/// A uniform double in `[0, 1)` from the top 53 bits.
#[inline]
fn unit(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// `SplitMix64`'s output function (Steele, Lea and Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014).
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

const UNIFORM_STREAM: u64 = 0x5542_4448_4131;
const METROPOLIS_STREAM: u64 = 0x4D48_4348_4149;

/// The generator of chunk `index` of stream `stream` for `seed`.
fn chunk_rng(seed: u64, stream: u64, index: u64) -> Pcg64Mcg {
    let key = splitmix64(seed ^ splitmix64(stream));
    Pcg64Mcg::seed_from_u64(splitmix64(key ^ splitmix64(index)))
}

/// The parameters of a Buddhabrot or anti-Buddhabrot render: plain data, validated by the
/// builder methods, so that rendering cannot fail.
///
/// Defaults: escaping orbits, [`DEFAULT_BUDDHABROT_SAMPLES`] uniform samples over
/// `[−2, 2] × [−2, 2]`, seed 0, iterations `1 ≤ n ≤` [`DEFAULT_BUDDHABROT_ITERATIONS`],
/// escape radius 2.
///
/// ```
/// use fractal_core::{Buddhabrot, Complex64, Palette, ToneMap, Viewport};
/// let view = Viewport::new(Complex64::new(-0.5, 0.0), 4.0, 40, 40)?;
/// let b = Buddhabrot::new(view).with_samples(50_000)?.with_iterations(1, 200)?;
/// let d = b.density();
/// // Every recorded orbit point in the view is one count.
/// assert_eq!(d.histogram.total(), d.stats.points);
/// assert!(d.stats.contributing > 0);
/// let image = d.to_rgba(ToneMap::Log, &Palette::named("grey")?);
/// assert_eq!((image.width(), image.height()), (40, 40));
/// // Buddhabrot orbits escape: none is recorded for c = −1 (period-2 disc), c = 1 escapes
/// // after 3 steps (z = 1, 2, 5 with radius 2).
/// assert_eq!(b.orbit_length(Complex64::new(-1.0, 0.0)), None);
/// assert_eq!(b.orbit_length(Complex64::new(1.0, 0.0)), Some(3));
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Buddhabrot {
    view: Viewport,
    orbits: Orbits,
    sampling: Sampling,
    samples: u64,
    seed: u64,
    min_iterations: u32,
    max_iterations: u32,
    bailout: f64,
    region: Region,
}

impl Buddhabrot {
    /// A Buddhabrot of `view` with the defaults (see the type docs).
    pub fn new(view: Viewport) -> Self {
        Self {
            view,
            orbits: Orbits::Escaping,
            sampling: Sampling::Uniform,
            samples: DEFAULT_BUDDHABROT_SAMPLES,
            seed: 0,
            min_iterations: 1,
            max_iterations: DEFAULT_BUDDHABROT_ITERATIONS,
            bailout: 2.0,
            region: Region {
                re0: -2.0,
                re1: 2.0,
                im0: -2.0,
                im1: 2.0,
            },
        }
    }

    /// A Buddhabrot of the window `Viewport::new(center, scale, width, height)`.
    ///
    /// # Errors
    /// As [`crate::Viewport::new`]: [`Error::InvalidSize`] for a zero side (a histogram
    /// needs at least one bin) or an oversized image, [`Error::NonFinite`] or
    /// [`Error::OutOfRange`] for a bad centre or scale.
    pub fn for_window(
        center: Complex64,
        scale: f64,
        width: u32,
        height: u32,
    ) -> Result<Self, Error> {
        Viewport::new(center, scale, width, height).map(Self::new)
    }

    /// The same render of another view (one histogram bin per pixel; supersampling ignored).
    pub fn with_view(mut self, view: Viewport) -> Self {
        self.view = view;
        self
    }

    /// Which orbits to record.
    pub fn with_orbits(mut self, orbits: Orbits) -> Self {
        self.orbits = orbits;
        self
    }

    /// How to draw `c`.
    pub fn with_sampling(mut self, sampling: Sampling) -> Self {
        self.sampling = sampling;
        self
    }

    /// The number of samples: uniform samples, or Metropolis states (the chains' start
    /// searches come on top).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for 0.
    pub fn with_samples(mut self, samples: u64) -> Result<Self, Error> {
        if samples == 0 {
            return Err(Error::OutOfRange {
                name: "samples",
                value: 0.0,
                expected: "at least 1",
            });
        }
        self.samples = samples;
        Ok(self)
    }

    /// The seed of the random samples (any value).
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The iteration filter and limit: escaping orbits are recorded when their escape count
    /// `n` satisfies `min ≤ n ≤ max`; bounded orbits are iterated `max` steps. `min = 0`
    /// means the same as 1.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for `max = 0`, `max >` [`crate::MAX_ITERATIONS_LIMIT`] or
    /// `min > max`.
    pub fn with_iterations(mut self, min: u32, max: u32) -> Result<Self, Error> {
        check_limit("max_iterations", max)?;
        if min > max {
            return Err(Error::OutOfRange {
                name: "min_iterations",
                value: f64::from(min),
                expected: "at most max_iterations",
            });
        }
        self.min_iterations = min;
        self.max_iterations = max;
        Ok(self)
    }

    /// The iteration limit, keeping the minimum.
    ///
    /// # Errors
    /// As [`Buddhabrot::with_iterations`].
    pub fn with_max_iterations(self, max: u32) -> Result<Self, Error> {
        self.with_iterations(self.min_iterations, max)
    }

    /// The minimum escape count, keeping the limit.
    ///
    /// # Errors
    /// As [`Buddhabrot::with_iterations`].
    pub fn with_min_iterations(self, min: u32) -> Result<Self, Error> {
        self.with_iterations(min, self.max_iterations)
    }

    /// The escape radius `R` (an orbit escapes at the first `|z_n| > R`).
    ///
    /// Any `R ≥ 2` decides the same set; larger radii lengthen escaping orbits by a step or
    /// two and record those far points too.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinity, [`Error::OutOfRange`] unless
    /// `2 ≤ R ≤ 1e150` (so that `R²` is finite).
    pub fn with_bailout(mut self, radius: f64) -> Result<Self, Error> {
        let r = finite("bailout", radius)?;
        if !(2.0..=1e150).contains(&r) {
            return Err(Error::OutOfRange {
                name: "bailout",
                value: r,
                expected: "between 2 and 1e150",
            });
        }
        self.bailout = r;
        Ok(self)
    }

    /// The rectangle of the `c`-plane sampled uniformly (and the support of the Metropolis
    /// target), from the corner `min` to the corner `max`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite corner, [`Error::OutOfRange`] unless
    /// `min.re < max.re` and `min.im < max.im` and the sides are finite.
    pub fn with_sample_region(mut self, min: Complex64, max: Complex64) -> Result<Self, Error> {
        finite("region.min.re", min.re)?;
        finite("region.min.im", min.im)?;
        finite("region.max.re", max.re)?;
        finite("region.max.im", max.im)?;
        for (name, lo, hi) in [
            ("region.max.re", min.re, max.re),
            ("region.max.im", min.im, max.im),
        ] {
            if !(hi > lo && (hi - lo).is_finite()) {
                return Err(Error::OutOfRange {
                    name,
                    value: hi,
                    expected: "greater than the minimum corner, with a finite side",
                });
            }
        }
        self.region = Region {
            re0: min.re,
            re1: max.re,
            im0: min.im,
            im1: max.im,
        };
        Ok(self)
    }

    /// The view.
    pub fn view(&self) -> Viewport {
        self.view
    }
    /// Which orbits are recorded.
    pub fn orbits(&self) -> Orbits {
        self.orbits
    }
    /// How `c` is drawn.
    pub fn sampling(&self) -> Sampling {
        self.sampling
    }
    /// Samples (uniform) or chain states (Metropolis).
    pub fn samples(&self) -> u64 {
        self.samples
    }
    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// The minimum escape count recorded.
    pub fn min_iterations(&self) -> u32 {
        self.min_iterations
    }
    /// The iteration limit.
    pub fn max_iterations(&self) -> u32 {
        self.max_iterations
    }
    /// The escape radius.
    pub fn bailout(&self) -> f64 {
        self.bailout
    }
    /// The sampled rectangle as its (minimum, maximum) corners.
    pub fn sample_region(&self) -> (Complex64, Complex64) {
        let r = self.region;
        (Complex64::new(r.re0, r.im0), Complex64::new(r.re1, r.im1))
    }

    /// The number of orbit points `z₁ … z_n` this render records for `c`, or `None` when it
    /// records none: for escaping orbits the escape count `n` if `min ≤ n ≤ max` (`None`
    /// for points in the main cardioid or period-2 disc, bounded orbits and filtered ones);
    /// for bounded orbits the limit `max` if the orbit stays in the escape disc that long.
    /// Whether `c` lies in the sampling rectangle does not matter here.
    pub fn orbit_length(&self, c: Complex64) -> Option<u32> {
        let kernel = Kernel::new(self, [self.max_iterations]);
        let mut iters = 0;
        let lens = match self.orbits {
            Orbits::Escaping => kernel.escaping_lens(c, &mut iters)?,
            Orbits::Bounded => {
                let n = kernel.walk_until_escape(c, &mut iters, |_, _| ());
                kernel.bounded_lens(n)?
            }
        };
        Some(lens[0])
    }

    /// Renders the density.
    ///
    /// With uniform sampling each bin counts the orbit points that fell in it.
    ///
    /// With Metropolis sampling (see [`Metropolis`]) each visited state adds the fixed-point
    /// weight `round(2³² · f(c₀) / f(c))` to the bin of each of its `f(c)` orbit points in
    /// the view (`c₀` being its chain's start), as `u128` sums merged by addition; the sums
    /// `W` are then rescaled to counts `round(W · V / ΣW)` (saturating at `u32::MAX`), where
    /// `V` is the number of orbit points the visited states put in the view. So the
    /// histogram has the total of an unweighted chain, distributed as the unbiased estimate
    /// of the uniform-sampling density.
    pub fn density(&self) -> BuddhabrotDensity {
        self.density_with_progress(&no_progress)
    }

    /// [`Buddhabrot::density`] with a progress callback, called after each chunk of
    /// [`BUDDHABROT_CHUNK`] samples or each Metropolis chain.
    pub fn density_with_progress(&self, progress: DensityProgress<'_>) -> BuddhabrotDensity {
        let ([histogram], stats) = run(self, [self.max_iterations], progress);
        BuddhabrotDensity { histogram, stats }
    }

    /// Adds this render's density to `histogram` (for accumulating a long render in
    /// parts, with different seeds) and returns the counters.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] when `histogram` is not the size of the view.
    pub fn accumulate_into(&self, histogram: &mut Histogram) -> Result<DensityStats, Error> {
        if (histogram.width(), histogram.height()) != (self.view.width(), self.view.height()) {
            return Err(Error::SizeMismatch(
                "the histogram must have one bin per pixel of the view",
            ));
        }
        let d = self.density();
        histogram.merge(&d.histogram)?;
        Ok(d.stats)
    }

    /// Renders and tone-maps the density through `palette`.
    pub fn render(&self, tone: ToneMap, palette: &Palette) -> RgbaImage {
        self.density().to_rgba(tone, palette)
    }

    /// [`Buddhabrot::render`] with a progress callback (see
    /// [`Buddhabrot::density_with_progress`]).
    pub fn render_with_progress(
        &self,
        tone: ToneMap,
        palette: &Palette,
        progress: DensityProgress<'_>,
    ) -> RgbaImage {
        self.density_with_progress(progress).to_rgba(tone, palette)
    }
}

fn check_limit(name: &'static str, max: u32) -> Result<(), Error> {
    if max == 0 || max > MAX_ITERATIONS_LIMIT {
        return Err(Error::OutOfRange {
            name,
            value: f64::from(max),
            expected: "1 to MAX_ITERATIONS_LIMIT (2^30)",
        });
    }
    Ok(())
}

/// A Nebulabrot: three densities of the same samples with three iteration limits, shown as
/// red, green and blue (Melinda Green's colouring of the Buddhabrot).
///
/// All other parameters — view, orbits, sampling, samples, seed, minimum iterations, escape
/// radius, region — come from a [`Buddhabrot`], whose own iteration limit is not used. One
/// pass iterates each sample up to the largest limit and adds its orbit to every channel
/// whose filter it passes, so the channels are exactly three Buddhabrots of the same `c`s.
///
/// ```
/// use fractal_core::{Buddhabrot, Complex64, Nebulabrot, ToneMap, Viewport};
/// let view = Viewport::new(Complex64::new(-0.5, 0.0), 4.0, 32, 32)?;
/// let base = Buddhabrot::new(view).with_samples(20_000)?;
/// let n = Nebulabrot::new(base)?.with_limits([500, 50, 5])?;
/// let d = n.density();
/// // A smaller limit records a subset of the orbits: fewer counts.
/// let [r, g, b] = d.channels.each_ref().map(|h| h.total());
/// assert!(r >= g && g >= b && b > 0);
/// assert_eq!(n.render(ToneMap::Gamma(2.2))?.width(), 32);
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nebulabrot {
    base: Buddhabrot,
    limits: [u32; 3],
}

impl Nebulabrot {
    /// A Nebulabrot with the classic limits [`NEBULABROT_CLASSIC_LIMITS`] and everything else
    /// from `base`.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] when `base`'s minimum iteration count exceeds a limit.
    pub fn new(base: Buddhabrot) -> Result<Self, Error> {
        Self::new_with_limits(base, NEBULABROT_CLASSIC_LIMITS)
    }

    /// A Nebulabrot with the red, green and blue iteration limits `limits` and everything
    /// else from `base` (for a minimum iteration count above a classic limit, where
    /// [`Nebulabrot::new`] would refuse).
    ///
    /// # Errors
    /// As [`Nebulabrot::with_limits`].
    pub fn new_with_limits(base: Buddhabrot, limits: [u32; 3]) -> Result<Self, Error> {
        Self {
            base,
            limits: [1; 3],
        }
        .with_limits(limits)
    }

    /// The iteration limits of the red, green and blue channels.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for a limit of 0 or over [`crate::MAX_ITERATIONS_LIMIT`], or
    /// one below the minimum iteration count.
    pub fn with_limits(mut self, limits: [u32; 3]) -> Result<Self, Error> {
        for l in limits {
            check_limit("limits", l)?;
            if l < self.base.min_iterations {
                return Err(Error::OutOfRange {
                    name: "limits",
                    value: f64::from(l),
                    expected: "at least min_iterations",
                });
            }
        }
        self.limits = limits;
        Ok(self)
    }

    /// The same channels with another base (view, samples, seed, …).
    ///
    /// # Errors
    /// As [`Nebulabrot::with_limits`].
    pub fn with_base(self, base: Buddhabrot) -> Result<Self, Error> {
        Self::new_with_limits(base, self.limits)
    }

    /// The parameters shared by the channels.
    pub fn base(&self) -> Buddhabrot {
        self.base
    }
    /// The red, green and blue iteration limits.
    pub fn limits(&self) -> [u32; 3] {
        self.limits
    }

    /// Renders the three channels (with Metropolis sampling, weighted and rescaled per
    /// channel as [`Buddhabrot::density`] describes; the chain's target counts the points
    /// of the channel with the largest limit, which holds the others').
    pub fn density(&self) -> NebulabrotDensity {
        self.density_with_progress(&no_progress)
    }

    /// [`Nebulabrot::density`] with a progress callback (see
    /// [`Buddhabrot::density_with_progress`]).
    pub fn density_with_progress(&self, progress: DensityProgress<'_>) -> NebulabrotDensity {
        let (channels, stats) = run(&self.base, self.limits, progress);
        NebulabrotDensity { channels, stats }
    }

    /// Renders the channels as one image ([`crate::rgb_density`]).
    ///
    /// # Errors
    /// None in practice: the channels share the view's size.
    pub fn render(&self, tone: ToneMap) -> Result<RgbaImage, Error> {
        self.density().to_rgba(tone)
    }

    /// [`Nebulabrot::render`] with a progress callback.
    ///
    /// # Errors
    /// As [`Nebulabrot::render`].
    pub fn render_with_progress(
        &self,
        tone: ToneMap,
        progress: DensityProgress<'_>,
    ) -> Result<RgbaImage, Error> {
        self.density_with_progress(progress).to_rgba(tone)
    }
}

/// The escape test `|z|² > R²`, written `!(|z|² ≤ R²)` as in the crate's other loops, so
/// that a non-finite iterate would count as escaped.
#[inline(always)]
#[expect(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "NaN must compare as outside"
)]
fn outside(x: f64, y: f64, r2: f64) -> bool {
    !(x * x + y * y <= r2)
}

/// The orbit loops, for `K` channels with their own limits.
struct Kernel<const K: usize> {
    map: PixelMap,
    r2: f64,
    min: u32,
    limits: [u32; K],
    lmax: u32,
    orbits: Orbits,
    region: Region,
}

/// Most in-view points buffered per orbit (512 KiB); longer orbits are walked again instead.
const POINTS_CAP: usize = 1 << 16;

/// The in-view points of one orbit: `(step, pixel index)`, in step order, at most
/// [`POINTS_CAP`]; `complete` tells whether all of them are here.
struct Points {
    buf: Vec<(u32, u32)>,
    count: u64,
    complete: bool,
}

impl Points {
    fn new() -> Self {
        Self {
            buf: Vec::new(),
            count: 0,
            complete: true,
        }
    }
    fn clear(&mut self) {
        self.buf.clear();
        self.count = 0;
        self.complete = true;
    }
    #[inline]
    fn push(&mut self, step: u32, index: usize) {
        self.count += 1;
        if self.buf.len() < POINTS_CAP {
            self.buf.push((step, index as u32));
        } else {
            self.complete = false;
        }
    }
}

impl<const K: usize> Kernel<K> {
    fn new(p: &Buddhabrot, limits: [u32; K]) -> Self {
        Self {
            map: p.view.pixel_map(),
            r2: p.bailout * p.bailout,
            min: p.min_iterations,
            limits,
            lmax: limits.iter().copied().max().unwrap_or(1),
            orbits: p.orbits,
            region: p.region,
        }
    }

    /// The escape count of `c` within `lmax` steps, `None` for bounded (or exactly periodic,
    /// found by Brent's scheme: an iterate equal to the one saved at the last power of two).
    #[inline]
    fn escape_count(&self, c: Complex64, iters: &mut u64) -> Option<u32> {
        let (cr, ci) = (c.re, c.im);
        let (mut x, mut y) = (0.0f64, 0.0f64);
        let (mut sx, mut sy) = (0.0f64, 0.0f64);
        let mut save = 1u32;
        for i in 1..=self.lmax {
            let nx = x * x - y * y + cr;
            y = (x + x) * y + ci;
            x = nx;
            if outside(x, y, self.r2) {
                *iters += u64::from(i);
                return Some(i);
            }
            if x == sx && y == sy {
                *iters += u64::from(i);
                return None;
            }
            if i == save {
                (sx, sy) = (x, y);
                save = save.saturating_mul(2);
            }
        }
        *iters += u64::from(self.lmax);
        None
    }

    /// Per channel, the points recorded for an escaping orbit (`n` if the filter passes,
    /// else 0); `None` when no channel records it.
    #[inline]
    fn escaping_lens(&self, c: Complex64, iters: &mut u64) -> Option<[u32; K]> {
        if in_main_cardioid_or_bulb(c) {
            return None;
        }
        let n = self.escape_count(c, iters)?;
        let min = self.min;
        let lens = self.limits.map(|l| if min <= n && n <= l { n } else { 0 });
        lens.iter().any(|&l| l > 0).then_some(lens)
    }

    /// Per channel, the points recorded for a bounded-variant orbit with escape count `n`
    /// (`None`: none within `lmax`): the channel's limit if the orbit outlived it.
    #[inline]
    fn bounded_lens(&self, n: Option<u32>) -> Option<[u32; K]> {
        let lens = self
            .limits
            .map(|l| if n.is_none_or(|n| n > l) { l } else { 0 });
        lens.iter().any(|&l| l > 0).then_some(lens)
    }

    /// Computes `z₁ … z_len` and calls `sink(step, pixel index)` for those in the view.
    #[inline]
    fn walk(&self, c: Complex64, len: u32, iters: &mut u64, mut sink: impl FnMut(u32, usize)) {
        let (cr, ci) = (c.re, c.im);
        let (mut x, mut y) = (0.0f64, 0.0f64);
        for i in 1..=len {
            let nx = x * x - y * y + cr;
            y = (x + x) * y + ci;
            x = nx;
            if let Some(idx) = self.map.index(x, y) {
                sink(i, idx);
            }
        }
        *iters += u64::from(len);
    }

    /// Computes the orbit up to `lmax` steps or its escape, calling `sink` for the in-view
    /// points before the escape; returns the escape count.
    #[inline]
    fn walk_until_escape(
        &self,
        c: Complex64,
        iters: &mut u64,
        mut sink: impl FnMut(u32, usize),
    ) -> Option<u32> {
        let (cr, ci) = (c.re, c.im);
        let (mut x, mut y) = (0.0f64, 0.0f64);
        for i in 1..=self.lmax {
            let nx = x * x - y * y + cr;
            y = (x + x) * y + ci;
            x = nx;
            if outside(x, y, self.r2) {
                *iters += u64::from(i);
                return Some(i);
            }
            if let Some(idx) = self.map.index(x, y) {
                sink(i, idx);
            }
        }
        *iters += u64::from(self.lmax);
        None
    }

    /// The recorded in-view points of `c` into `pts`, with the per-channel lengths; `None`
    /// when the orbit is not recorded. `pts.count` is then `f(c)`.
    fn evaluate(&self, c: Complex64, pts: &mut Points, iters: &mut u64) -> Option<[u32; K]> {
        pts.clear();
        match self.orbits {
            Orbits::Escaping => {
                let lens = self.escaping_lens(c, iters)?;
                let n = lens.iter().copied().max().unwrap_or(0);
                self.walk(c, n, iters, |s, i| pts.push(s, i));
                Some(lens)
            }
            Orbits::Bounded => {
                let n = self.walk_until_escape(c, iters, |s, i| pts.push(s, i));
                let lens = self.bounded_lens(n);
                let longest = lens.map_or(0, |l| l.iter().copied().max().unwrap_or(0));
                if pts.complete {
                    let keep = pts.buf.partition_point(|&(s, _)| s <= longest);
                    pts.buf.truncate(keep);
                    pts.count = keep as u64;
                } else if lens.is_some() && longest < self.lmax {
                    let mut count = 0;
                    self.walk(c, longest, iters, |_, _| count += 1);
                    pts.count = count;
                    pts.complete = pts.buf.last().is_some_and(|&(s, _)| s >= longest);
                    let keep = pts.buf.partition_point(|&(s, _)| s <= longest);
                    pts.buf.truncate(keep);
                }
                if lens.is_none() {
                    pts.count = 0;
                }
                lens
            }
        }
    }

    /// Calls `sink(step, index)` for every recorded in-view point of an evaluated orbit,
    /// from the buffer or, when it overflowed, by walking the orbit again.
    fn for_each_point(
        &self,
        c: Complex64,
        lens: &[u32; K],
        pts: &Points,
        iters: &mut u64,
        mut sink: impl FnMut(u32, usize),
    ) {
        if pts.complete {
            for &(s, i) in &pts.buf {
                sink(s, i as usize);
            }
        } else {
            let longest = lens.iter().copied().max().unwrap_or(0);
            self.walk(c, longest, iters, sink);
        }
    }
}

/// Runs `work(accumulator, i)` for every `i` in `0..n`, in parallel with the `rayon`
/// feature, then `done(i)` outside any lock; returns the merged accumulators.
///
/// Each worker thread of the current pool folds its items into one accumulator of its own
/// (a `Mutex` slot indexed by the thread, never contended), so a render allocates and
/// merges one accumulator per thread however finely rayon splits the range. Which thread
/// runs which item varies from run to run; the result does not, because `merge` is the
/// integer addition of histograms and counters.
fn fold_chunks<A: Send>(
    n: u64,
    init: impl Fn() -> A + Sync + Send,
    work: impl Fn(&mut A, u64) + Sync + Send,
    done: impl Fn(u64) + Sync + Send,
    merge: impl Fn(A, A) -> A + Sync + Send,
) -> A {
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        use std::sync::{Mutex, PoisonError};
        let slots: Vec<Mutex<Option<A>>> = (0..rayon::current_num_threads().max(1))
            .map(|_| Mutex::new(None))
            .collect();
        (0..n).into_par_iter().for_each(|i| {
            let slot = rayon::current_thread_index().unwrap_or(0) % slots.len();
            {
                let mut guard = slots[slot].lock().unwrap_or_else(PoisonError::into_inner);
                work(guard.get_or_insert_with(&init), i);
            }
            // After the lock is released: `done` runs the caller's progress callback, which
            // may itself use rayon and so run another item on this thread.
            done(i);
        });
        slots
            .into_iter()
            .filter_map(|m| m.into_inner().unwrap_or_else(PoisonError::into_inner))
            .reduce(merge)
            .unwrap_or_else(init)
    }
    #[cfg(not(feature = "rayon"))]
    {
        let _ = &merge;
        let mut a = init();
        for i in 0..n {
            work(&mut a, i);
            done(i);
        }
        a
    }
}

/// Renders `K` channels with iteration limits `limits`.
fn run<const K: usize>(
    p: &Buddhabrot,
    limits: [u32; K],
    progress: DensityProgress<'_>,
) -> ([Histogram; K], DensityStats) {
    let kernel = Kernel::new(p, limits);
    match p.sampling {
        Sampling::Uniform => run_uniform(p, &kernel, progress),
        Sampling::Metropolis(m) => run_metropolis(p, &kernel, &m, progress),
    }
}

struct UniformAcc<const K: usize> {
    hists: [Histogram; K],
    stats: DensityStats,
    pts: Points,
}

fn run_uniform<const K: usize>(
    p: &Buddhabrot,
    kernel: &Kernel<K>,
    progress: DensityProgress<'_>,
) -> ([Histogram; K], DensityStats) {
    let chunks = p.samples.div_ceil(BUDDHABROT_CHUNK);
    let done = AtomicU64::new(0);
    let init = || UniformAcc {
        hists: core::array::from_fn(|_| Histogram::for_view(&p.view)),
        stats: DensityStats::default(),
        pts: Points::new(),
    };
    let count = |chunk: u64| BUDDHABROT_CHUNK.min(p.samples - chunk * BUDDHABROT_CHUNK);
    let work = |acc: &mut UniformAcc<K>, chunk: u64| {
        uniform_chunk(p, kernel, chunk, count(chunk), acc);
    };
    let finished = |chunk: u64| {
        let n = count(chunk);
        progress(done.fetch_add(n, Ordering::Relaxed) + n, p.samples);
    };
    let merge = |mut a: UniformAcc<K>, b: UniformAcc<K>| {
        for (x, y) in a.hists.iter_mut().zip(&b.hists) {
            // Same view, same size: merging cannot fail.
            let _ = x.merge(y);
        }
        a.stats.add(&b.stats);
        a
    };
    let acc = fold_chunks(chunks, init, work, finished, merge);
    (acc.hists, acc.stats)
}

fn uniform_chunk<const K: usize>(
    p: &Buddhabrot,
    kernel: &Kernel<K>,
    chunk: u64,
    count: u64,
    acc: &mut UniformAcc<K>,
) {
    let mut rng = chunk_rng(p.seed, UNIFORM_STREAM, chunk);
    let mut stats = acc.stats;
    let mut bins = acc.hists.each_mut().map(Histogram::counts_mut);
    let mut add = |lens: &[u32; K], step: u32, idx: usize| {
        for (bin, &len) in bins.iter_mut().zip(lens) {
            if step <= len {
                bin[idx] = bin[idx].saturating_add(1);
            }
        }
    };
    match kernel.orbits {
        Orbits::Escaping => {
            for _ in 0..count {
                let c = kernel.region.sample(&mut rng);
                let Some(lens) = kernel.escaping_lens(c, &mut stats.iterations) else {
                    continue;
                };
                let n = lens.iter().copied().max().unwrap_or(0);
                let mut points = 0;
                kernel.walk(c, n, &mut stats.iterations, |s, i| {
                    add(&lens, s, i);
                    points += 1;
                });
                if points > 0 {
                    stats.contributing += 1;
                    stats.points += points;
                }
            }
        }
        Orbits::Bounded => {
            for _ in 0..count {
                let c = kernel.region.sample(&mut rng);
                let pts = &mut acc.pts;
                let Some(lens) = kernel.evaluate(c, pts, &mut stats.iterations) else {
                    continue;
                };
                if pts.count > 0 {
                    stats.contributing += 1;
                    stats.points += pts.count;
                }
                kernel.for_each_point(c, &lens, pts, &mut stats.iterations, |s, i| {
                    add(&lens, s, i);
                });
            }
        }
    }
    stats.samples += count;
    acc.stats = stats;
}

struct ChainAcc<const K: usize> {
    weights: [Vec<u128>; K],
    visits: [u64; K],
    stats: DensityStats,
    cur: Points,
    prop: Points,
}

fn run_metropolis<const K: usize>(
    p: &Buddhabrot,
    kernel: &Kernel<K>,
    m: &Metropolis,
    progress: DensityProgress<'_>,
) -> ([Histogram; K], DensityStats) {
    let len = u64::from(m.chain_length);
    let chains = p.samples.div_ceil(len);
    let done = AtomicU64::new(0);
    let bins = p.view.width() as usize * p.view.height() as usize;
    let init = || ChainAcc {
        weights: core::array::from_fn(|_| vec![0u128; bins]),
        visits: [0; K],
        stats: DensityStats::default(),
        cur: Points::new(),
        prop: Points::new(),
    };
    let states = |chain: u64| len.min(p.samples - chain * len);
    let work = |acc: &mut ChainAcc<K>, chain: u64| {
        run_chain(p, kernel, m, chain, states(chain), acc);
    };
    let finished = |chain: u64| {
        let n = states(chain);
        progress(done.fetch_add(n, Ordering::Relaxed) + n, p.samples);
    };
    let merge = |mut a: ChainAcc<K>, b: ChainAcc<K>| {
        for (x, y) in a.weights.iter_mut().zip(&b.weights) {
            for (u, v) in x.iter_mut().zip(y) {
                *u = u.saturating_add(*v);
            }
        }
        for (x, y) in a.visits.iter_mut().zip(b.visits) {
            *x += y;
        }
        a.stats.add(&b.stats);
        a
    };
    let acc = fold_chunks(chains, init, work, finished, merge);
    let mut hists: [Histogram; K] = core::array::from_fn(|_| Histogram::for_view(&p.view));
    for ((h, w), &visits) in hists.iter_mut().zip(&acc.weights).zip(&acc.visits) {
        let total = w.iter().fold(0u128, |a, &x| a.saturating_add(x));
        if total == 0 {
            continue;
        }
        let v = u128::from(visits);
        for (out, &x) in h.counts_mut().iter_mut().zip(w) {
            // x ≤ total, and x·v overflows only past 2^128 / v: scale down first if so.
            let scaled = match x.checked_mul(v) {
                Some(xv) => (xv + total / 2) / total,
                None => x / (total / v).max(1),
            };
            *out = u32::try_from(scaled).unwrap_or(u32::MAX);
        }
    }
    (hists, acc.stats)
}

/// The fixed-point weight `round(2³² · f₀ / f)` of a state with `f ≥ 1` points in the view,
/// in a chain that started from a state with `f₀` points.
fn weight(f0: u64, f: u64) -> u128 {
    let (f0, f) = (u128::from(f0), u128::from(f));
    ((f0 << 32) + f / 2) / f
}

/// One Metropolis–Hastings chain of `states` states into `acc`.
fn run_chain<const K: usize>(
    p: &Buddhabrot,
    kernel: &Kernel<K>,
    m: &Metropolis,
    chain: u64,
    states: u64,
    acc: &mut ChainAcc<K>,
) {
    let mut rng = chunk_rng(p.seed, METROPOLIS_STREAM, chain);
    let mut stats = acc.stats;
    let ChainAcc {
        weights,
        visits,
        cur,
        prop,
        ..
    } = acc;

    // The start: the first contributing uniform sample.
    let mut c = Complex64::new(0.0, 0.0);
    let mut lens = [0u32; K];
    let mut found = false;
    for _ in 0..m.start_tries {
        c = kernel.region.sample(&mut rng);
        stats.samples += 1;
        if let Some(l) = kernel.evaluate(c, cur, &mut stats.iterations)
            && cur.count > 0
        {
            stats.contributing += 1;
            stats.points += cur.count;
            lens = l;
            found = true;
            break;
        }
    }
    if !found {
        acc.stats = stats;
        return;
    }

    let scale = m.mutation * p.view.scale() * 3f64.sqrt();
    let f0 = cur.count;
    let mut flush = |c: Complex64, lens: &[u32; K], pts: &Points, mult: u64, iters: &mut u64| {
        let w = weight(f0, pts.count).saturating_mul(u128::from(mult));
        let mut counted = [0u64; K];
        kernel.for_each_point(c, lens, pts, iters, |s, i| {
            for k in 0..K {
                if s <= lens[k] {
                    weights[k][i] = weights[k][i].saturating_add(w);
                    counted[k] += 1;
                }
            }
        });
        for k in 0..K {
            visits[k] += counted[k] * mult;
        }
    };

    let mut mult = 1u64;
    for _ in 1..states {
        let r = rng.next_u64();
        let proposal = if unit(r) < m.fresh_probability {
            kernel.region.sample(&mut rng)
        } else {
            // Scale 4^-j, j in 0..4, from two more bits of the same draw.
            let s = scale / f64::from(1u32 << (2 * (r & 3) as u32));
            // Four 16-bit uniforms at the centres of their cells, (k + ½)/2¹⁶: their sum
            // minus 2 is exactly symmetric about 0, with variance 1/3.
            let g = |x: u64| {
                let sum: u64 = (0..4).map(|k| (x >> (16 * k)) & 0xffff).sum();
                ((sum as f64 + 2.0) / 65536.0 - 2.0) * s
            };
            let (dx, dy) = (g(rng.next_u64()), g(rng.next_u64()));
            Complex64::new(c.re + dx, c.im + dy)
        };
        stats.samples += 1;
        let f_prop = if kernel.region.contains(proposal) {
            kernel
                .evaluate(proposal, prop, &mut stats.iterations)
                .filter(|_| prop.count > 0)
        } else {
            None
        };
        let accepted = match f_prop {
            Some(l) => {
                stats.contributing += 1;
                stats.points += prop.count;
                metropolis_accept(&mut rng, prop.count, cur.count).then_some(l)
            }
            None => None,
        };
        if let Some(l) = accepted {
            flush(c, &lens, cur, mult, &mut stats.iterations);
            core::mem::swap(cur, prop);
            c = proposal;
            lens = l;
            mult = 1;
        } else {
            mult += 1;
        }
    }
    flush(c, &lens, cur, mult, &mut stats.iterations);
    acc.stats = stats;
}

/// The Metropolis test: accept with probability `min(1, f_new / f_old)`.
fn metropolis_accept(rng: &mut Pcg64Mcg, f_new: u64, f_old: u64) -> bool {
    f_new >= f_old || unit(rng.next_u64()) * (f_old as f64) < f_new as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_rounded_reciprocals() {
        assert_eq!(weight(1, 1), 1 << 32);
        assert_eq!(weight(1, 2), 1 << 31);
        assert_eq!(weight(1, 3), 1_431_655_765); // 2^32/3 = 1431655765.33
        assert_eq!(weight(2, 3), 2_863_311_531); // 2^33/3 = 2863311530.67
        assert_eq!(weight(1 << 30, 1), 1 << 62);
    }

    #[test]
    fn chunk_seeds_differ_by_index_and_seed() {
        let a = chunk_rng(1, UNIFORM_STREAM, 0).next_u64();
        let b = chunk_rng(1, UNIFORM_STREAM, 1).next_u64();
        let c = chunk_rng(2, UNIFORM_STREAM, 0).next_u64();
        let d = chunk_rng(1, METROPOLIS_STREAM, 0).next_u64();
        assert!(a != b && a != c && a != d && b != c);
    }
}
