//! Density images of attractors: many orbits accumulated into a [`Histogram`].

use std::sync::atomic::{AtomicU32, Ordering};

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

use super::{ATTRACTOR_LANES, Attractor, check_start, escaped, finite};
use crate::{DensityProgress, Error, Histogram, Palette, RgbaImage, ToneMap, Viewport};

/// Orbits per chunk of work: a chunk is one call of the lane kernel, and the unit of
/// parallelism, of seeding and of progress.
const CHUNK: usize = ATTRACTOR_LANES;
/// Steps between escape checks (and the replay that finds the exact step of an escape).
const BLOCK_STEPS: u64 = 4096;

/// How the density of an attractor is sampled: how many orbits, how long, from where.
///
/// Orbits run in chunks of [`ATTRACTOR_LANES`](crate::ATTRACTOR_LANES) = 16 (the orbit count is
/// rounded up to a multiple of 16). Each chunk starts its orbits at the attractor's
/// [`start`](Attractor::start) plus independent uniform offsets in `[−spread, spread]` per
/// coordinate, drawn from a PCG generator seeded with `seed` and the chunk's index only, so
/// the image does not depend on the number of threads. Each orbit discards `transient`
/// steps, then adds `points_per_orbit` points to the histogram.
///
/// The default is 64 orbits × 65 536 points (4.2 million), a transient of 1000 steps,
/// `spread = 1e-3` and seed 0.
///
/// ```
/// use fractal_core::AttractorSampling;
/// let s = AttractorSampling::default().with_orbits(128)?.with_points_per_orbit(10_000)?;
/// assert_eq!(s.points(), 1_280_000);
/// assert_eq!(AttractorSampling::default().with_orbits(20)?.orbits(), 32); // 2 chunks of 16
/// assert!(AttractorSampling::default().with_points_per_orbit(0).is_err());
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttractorSampling {
    orbits: u32,
    points_per_orbit: u64,
    transient: u64,
    spread: f64,
    seed: u64,
}

impl Default for AttractorSampling {
    fn default() -> Self {
        Self {
            orbits: 64,
            points_per_orbit: 1 << 16,
            transient: 1000,
            spread: 1e-3,
            seed: 0,
        }
    }
}

impl AttractorSampling {
    /// The same sampling with `n` orbits, rounded up to a multiple of 16.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for `n = 0` or `n > 2³¹`.
    pub fn with_orbits(mut self, n: u32) -> Result<Self, Error> {
        if n > 1 << 31 {
            return Err(Error::OutOfRange {
                name: "orbits",
                value: f64::from(n),
                expected: "at most 2^31",
            });
        }
        if n == 0 {
            return Err(Error::OutOfRange {
                name: "orbits",
                value: 0.0,
                expected: "at least 1",
            });
        }
        self.orbits = n.div_ceil(CHUNK as u32) * CHUNK as u32;
        Ok(self)
    }

    /// The same sampling with `n` points drawn per orbit (after the transient).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for `n = 0` (an image of no points).
    pub fn with_points_per_orbit(mut self, n: u64) -> Result<Self, Error> {
        if n == 0 {
            return Err(Error::OutOfRange {
                name: "points_per_orbit",
                value: 0.0,
                expected: "at least 1",
            });
        }
        self.points_per_orbit = n;
        Ok(self)
    }

    /// The same sampling discarding `steps` steps of each orbit before drawing.
    pub fn with_transient(mut self, steps: u64) -> Self {
        self.transient = steps;
        self
    }

    /// The same sampling with starting offsets in `[−spread, spread]` (plane units).
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::OutOfRange`] unless `spread` is finite and `≥ 0`.
    pub fn with_spread(mut self, spread: f64) -> Result<Self, Error> {
        let spread = finite("spread", spread)?;
        if spread < 0.0 {
            return Err(Error::OutOfRange {
                name: "spread",
                value: spread,
                expected: "at least 0",
            });
        }
        self.spread = spread;
        Ok(self)
    }

    /// The same sampling with another seed for the starting offsets.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Number of orbits (a multiple of 16).
    pub fn orbits(&self) -> u32 {
        self.orbits
    }
    /// Points drawn per orbit.
    pub fn points_per_orbit(&self) -> u64 {
        self.points_per_orbit
    }
    /// Steps discarded per orbit.
    pub fn transient(&self) -> u64 {
        self.transient
    }
    /// Half-width of the starting offsets.
    pub fn spread(&self) -> f64 {
        self.spread
    }
    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// Points drawn in all (`orbits × points_per_orbit`, saturating).
    pub fn points(&self) -> u64 {
        u64::from(self.orbits).saturating_mul(self.points_per_orbit)
    }

    fn chunks(&self) -> u32 {
        self.orbits / CHUNK as u32
    }
}

/// The seed of chunk `chunk`: the user's seed mixed with the index (the finaliser of
/// `SplitMix64`), so neighbouring chunks get unrelated streams.
fn chunk_seed(seed: u64, chunk: u32) -> u64 {
    let mut z = seed ^ u64::from(chunk).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The first step (1-based, within `steps`) after which one of `states` has escaped.
fn first_escape<A: Attractor>(a: &A, states: &[A::State], steps: u64) -> u64 {
    let radius = a.escape_radius();
    states
        .iter()
        .filter_map(|&s| {
            let mut s = s;
            (1..=steps).find(|_| {
                s = a.step(s);
                escaped(s.as_ref(), radius)
            })
        })
        .min()
        .unwrap_or(steps)
}

/// Runs `steps` steps of a chunk in blocks, visiting every step's points; on an escape, the
/// step (counted from `offset`) at which the first orbit left.
fn run_steps<A, V>(
    a: &A,
    states: &mut [A::State; CHUNK],
    steps: u64,
    offset: u64,
    mut visit: V,
) -> Result<(), u64>
where
    A: Attractor,
    V: FnMut(&[f64; CHUNK], &[f64; CHUNK]),
{
    let mut done = 0;
    while done < steps {
        let n = (steps - done).min(BLOCK_STEPS);
        let saved = *states;
        if !a.advance(states, n as u32, &mut visit) {
            return Err(offset + done + first_escape(a, &saved, n));
        }
        done += n;
    }
    Ok(())
}

/// The pixel map of a viewport, for blocks of points at a time.
///
/// The arithmetic is that of [`crate::PixelMap::pixel`], operation for operation, with the
/// coefficients computed as [`Viewport::pixel_map`] computes them (a test checks that both
/// give the same pixel for every point). It exists because the lane kernels need the whole
/// block of 16 points mapped in straight-line code that LLVM vectorises; mapping them one by
/// one through `PixelMap::index` costs twice as many instructions as the Hénon step itself.
#[derive(Clone, Copy, Debug)]
struct Bins {
    cx: f64,
    cy: f64,
    cos: f64,
    sin: f64,
    half_w: f64,
    half_h: f64,
    w: f64,
    h: f64,
}

impl Bins {
    fn new(view: &Viewport) -> Self {
        let inv = 1.0 / view.pixel_size();
        let (sin, cos) = view.rotation().sin_cos();
        Self {
            cx: view.center().re,
            cy: view.center().im,
            cos: cos * inv,
            sin: sin * inv,
            half_w: 0.5 * f64::from(view.width()),
            half_h: 0.5 * f64::from(view.height()),
            w: f64::from(view.width()),
            h: f64::from(view.height()),
        }
    }

    /// The row-major bin of each point, [`OUTSIDE`] for points outside the view.
    ///
    /// Indices are computed in f64 and read from the bits, because the float-to-integer
    /// conversions of `as` do not vectorise on the x86-64 baseline: `⌊u⌋` is
    /// `round(u) − [round(u) > u]` with `round(u) = (u + 2⁵²) − 2⁵²`, exact for
    /// `0 ≤ u < 2⁵¹`; the index `⌊v⌋·w + ⌊u⌋ < 2²⁸` (or [`OUTSIDE`]) is an exact integer
    /// below 2⁵², and adding 2⁵² puts it in the mantissa bits.
    #[inline(always)]
    fn indices(&self, xs: &[f64; CHUNK], ys: &[f64; CHUNK]) -> [u64; CHUNK] {
        const TWO_52: f64 = 4_503_599_627_370_496.0;
        const MANTISSA: u64 = (1 << 52) - 1;
        #[inline(always)]
        fn floor(u: f64) -> f64 {
            let r = (u + TWO_52) - TWO_52;
            r - if r > u { 1.0 } else { 0.0 }
        }
        let mut out = [0u64; CHUNK];
        for i in 0..CHUNK {
            let (dx, dy) = (xs[i] - self.cx, ys[i] - self.cy);
            let u = dx * self.cos + dy * self.sin + self.half_w;
            let v = self.half_h - (dy * self.cos - dx * self.sin);
            let inside = (u >= 0.0) & (v >= 0.0) & (u < self.w) & (v < self.h);
            let index = if inside {
                floor(v) * self.w + floor(u)
            } else {
                OUTSIDE as f64
            };
            out[i] = (index + TWO_52).to_bits() & MANTISSA;
        }
        out
    }

    /// Adds one visit per point in view (saturating, as [`Histogram::increment_index`]).
    #[inline(always)]
    fn add(&self, xs: &[f64; CHUNK], ys: &[f64; CHUNK], counts: &mut [u32]) {
        for i in self.indices(xs, ys) {
            if let Ok(i) = usize::try_from(i)
                && let Some(c) = counts.get_mut(i)
            {
                *c = c.saturating_add(1);
            }
        }
    }
}

/// The index of points outside the view: past the end of any histogram (at most 2²⁸ bins).
const OUTSIDE: u64 = 1 << 40;

/// One chunk of orbits into `counts`.
fn run_chunk<A: Attractor>(
    a: &A,
    bins: &Bins,
    sampling: &AttractorSampling,
    chunk: u32,
    counts: &mut [u32],
) -> Result<(), Error> {
    let mut rng = Pcg64Mcg::seed_from_u64(chunk_seed(sampling.seed, chunk));
    let base = a.start();
    let mut states = [base; CHUNK];
    for s in &mut states {
        for c in s.as_mut() {
            let u: f64 = rng.random();
            *c += sampling.spread * (2.0 * u - 1.0);
        }
        check_start(a, s)?;
    }
    let diverged = |step| Error::Diverged { step };
    run_steps(a, &mut states, sampling.transient, 0, |_, _| {}).map_err(diverged)?;
    // The visitor owns a copy of the bins so that they stay in registers instead of being
    // reloaded after every store to `counts` (which might alias borrowed data).
    let bins = *bins;
    run_steps(
        a,
        &mut states,
        sampling.points_per_orbit,
        sampling.transient,
        move |xs, ys| bins.add(xs, ys, counts),
    )
    .map_err(diverged)
}

/// The earlier (lower chunk index) of two failures: the error reported does not depend on
/// which thread found which.
fn earlier(a: Option<(u32, Error)>, b: Option<(u32, Error)>) -> Option<(u32, Error)> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if y.0 < x.0 { y } else { x }),
        (x, y) => x.or(y),
    }
}

/// The density of `attractor` in `view`: the projected points of the orbits of `sampling`,
/// counted per pixel.
///
/// ```
/// use fractal_core::{AttractorSampling, Complex64, Henon, Viewport, attractor_histogram};
/// // The window [−1.5, 1.5] × [−0.5, 0.5].
/// let view = Viewport::new(Complex64::new(0.0, 0.0), 1.0, 300, 100)?;
/// let sampling = AttractorSampling::default().with_orbits(16)?.with_points_per_orbit(1000)?;
/// let h = attractor_histogram(&Henon::default(), &view, &sampling)?;
/// assert_eq!(h.total(), 16_000); // the whole attractor is in view
/// # Ok::<(), fractal_core::Error>(())
/// ```
///
/// # Errors
/// [`Error::Diverged`] when an orbit leaves the attractor's escape radius (the step counts
/// the transient; of several, the one of the lowest-numbered chunk of 16 orbits is
/// reported); [`Error::NonFinite`] or [`Error::OutOfRange`] when a starting point is not
/// finite or not inside the escape radius.
pub fn attractor_histogram<A>(
    attractor: &A,
    view: &Viewport,
    sampling: &AttractorSampling,
) -> Result<Histogram, Error>
where
    A: Attractor + Sync,
{
    density(attractor, view, sampling, &|_, _| {})
}

/// Adds the density of `attractor` in `view` to `histogram`, reporting progress in chunks of
/// 16 orbits (chunks finished, chunks in all, from the worker threads in any order).
///
/// With the `rayon` feature the chunks run in parallel, in runs of consecutive chunks that
/// each fill their own histogram (at most about two per worker thread, so memory stays
/// bounded for large views), merged by integer addition: the counts are the same on any
/// number of threads.
///
/// # Errors
/// [`Error::SizeMismatch`] when `histogram` is not the size of `view`; otherwise as
/// [`attractor_histogram`]. On error `histogram` is left unchanged.
pub fn accumulate_attractor<A>(
    attractor: &A,
    view: &Viewport,
    sampling: &AttractorSampling,
    histogram: &mut Histogram,
    progress: DensityProgress<'_>,
) -> Result<(), Error>
where
    A: Attractor + Sync,
{
    if (histogram.width(), histogram.height()) != (view.width(), view.height()) {
        return Err(Error::SizeMismatch(
            "the histogram must have one bin per pixel of the view",
        ));
    }
    let sum = density(attractor, view, sampling, progress)?;
    histogram.merge(&sum)
}

fn density<A>(
    attractor: &A,
    view: &Viewport,
    sampling: &AttractorSampling,
    progress: DensityProgress<'_>,
) -> Result<Histogram, Error>
where
    A: Attractor + Sync,
{
    check_start(attractor, &attractor.start())?;
    let bins = Bins::new(view);
    let total = sampling.chunks();
    let done = AtomicU32::new(0);
    // The lowest chunk that failed so far: later chunks are skipped, earlier ones still run,
    // so the failure reported is always that of the lowest failing chunk.
    let failed = AtomicU32::new(u32::MAX);
    let chunk = |h: &mut Histogram, c: u32| -> Option<(u32, Error)> {
        if c > failed.load(Ordering::Relaxed) {
            return None;
        }
        let result = run_chunk(attractor, &bins, sampling, c, h.counts_mut());
        progress(
            u64::from(done.fetch_add(1, Ordering::Relaxed) + 1),
            u64::from(total),
        );
        result.err().map(|e| {
            failed.fetch_min(c, Ordering::Relaxed);
            (c, e)
        })
    };
    #[cfg(feature = "rayon")]
    let (sum, failure) = {
        use rayon::prelude::*;
        // Runs of at least `total / 2T` chunks: at most 2T histograms for T threads.
        let runs = 2 * rayon::current_num_threads().max(1);
        (0..total)
            .into_par_iter()
            .with_min_len((total as usize).div_ceil(runs))
            .fold(
                || (Histogram::for_view(view), None),
                |(mut h, err), c| {
                    let e = chunk(&mut h, c);
                    (h, earlier(err, e))
                },
            )
            .reduce_with(|(mut a, ea), (b, eb)| {
                // Same sizes by construction: merging cannot fail.
                let _ = a.merge(&b);
                (a, earlier(ea, eb))
            })
            .unwrap_or_else(|| (Histogram::for_view(view), None))
    };
    #[cfg(not(feature = "rayon"))]
    let (sum, failure) = {
        let mut h = Histogram::for_view(view);
        let mut failure = None;
        for c in 0..total {
            let e = chunk(&mut h, c);
            failure = earlier(failure, e);
        }
        (h, failure)
    };
    match failure {
        Some((_, e)) => Err(e),
        None => Ok(sum),
    }
}

/// The density of `attractor` in `view` as an image: [`attractor_histogram`] tone-mapped
/// with `tone` and coloured with `palette` ([`Histogram::to_rgba`]).
///
/// ```
/// use fractal_core::{
///     AttractorSampling, Clifford, Complex64, Palette, ToneMap, Viewport, render_attractor,
/// };
/// let view = Viewport::new(Complex64::new(0.0, 0.0), 4.0, 64, 64)?;
/// let sampling = AttractorSampling::default().with_orbits(16)?.with_points_per_orbit(4096)?;
/// let grey = Palette::named("grey")?;
/// let image = render_attractor(&Clifford::default(), &view, &sampling, ToneMap::Log, &grey)?;
/// assert_eq!((image.width(), image.height()), (64, 64));
/// // The corner (−2, 2) is outside the attractor (|y| ≤ 1.7): black.
/// assert_eq!(image.pixel(0, 0), Some([0, 0, 0, 255]));
/// # Ok::<(), fractal_core::Error>(())
/// ```
///
/// # Errors
/// As [`attractor_histogram`].
pub fn render_attractor<A>(
    attractor: &A,
    view: &Viewport,
    sampling: &AttractorSampling,
    tone: ToneMap,
    palette: &Palette,
) -> Result<RgbaImage, Error>
where
    A: Attractor + Sync,
{
    render_attractor_with_progress(attractor, view, sampling, tone, palette, &|_, _| {})
}

/// [`render_attractor`] with a progress callback (chunks of 16 orbits finished, in all).
///
/// # Errors
/// As [`attractor_histogram`].
pub fn render_attractor_with_progress<A>(
    attractor: &A,
    view: &Viewport,
    sampling: &AttractorSampling,
    tone: ToneMap,
    palette: &Palette,
    progress: DensityProgress<'_>,
) -> Result<RgbaImage, Error>
where
    A: Attractor + Sync,
{
    Ok(density(attractor, view, sampling, progress)?.to_rgba(tone, palette))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Complex64;
    use rand::RngExt;

    /// The block mapping gives `PixelMap::index` for every point: random points around and
    /// inside rotated and unrotated views, the exact sample centres and the pixel corners
    /// (where rounding decides), and non-finite values.
    #[test]
    fn bins_match_the_pixel_map() {
        let views = [
            Viewport::new(Complex64::new(0.0, 0.0), 2.8, 1024, 1024).unwrap(),
            Viewport::new(Complex64::new(-0.3, 0.7), 0.013, 301, 97).unwrap(),
            Viewport::new(Complex64::new(1.5, -2.0), 5.0, 64, 200)
                .unwrap()
                .with_rotation(0.7)
                .unwrap(),
            Viewport::new(Complex64::new(0.0, 0.0), 1.0, 1, 1).unwrap(),
        ];
        let mut rng = Pcg64Mcg::seed_from_u64(7);
        for view in &views {
            let (map, bins) = (view.pixel_map(), Bins::new(view));
            let reach = view.scale() * 2.0;
            let mut points: Vec<[f64; 2]> = (0..20_000)
                .map(|_| {
                    let (u, v): (f64, f64) = (rng.random(), rng.random());
                    let c = view.center();
                    [
                        c.re + reach * (2.0 * u - 1.0),
                        c.im + reach * (2.0 * v - 1.0),
                    ]
                })
                .collect();
            for y in 0..view.height().min(64) {
                for x in 0..view.width().min(64) {
                    let p = view.sample_point(x, y);
                    let q = p - Complex64::new(0.5, 0.5) * view.pixel_size();
                    points.push([p.re, p.im]);
                    points.push([q.re, q.im]);
                }
            }
            points.extend([[f64::NAN, 0.0], [0.0, f64::INFINITY], [-1e300, 1e300]]);
            let pad = points.len().next_multiple_of(CHUNK) - points.len();
            points.extend(std::iter::repeat_n([0.0, 0.0], pad));
            for block in points.chunks_exact(CHUNK) {
                let xs: [f64; CHUNK] = core::array::from_fn(|i| block[i][0]);
                let ys: [f64; CHUNK] = core::array::from_fn(|i| block[i][1]);
                for (i, got) in bins.indices(&xs, &ys).into_iter().enumerate() {
                    let want = map.index(xs[i], ys[i]).map_or(OUTSIDE, |i| i as u64);
                    assert_eq!(got, want, "{:?} in {view:?}", block[i]);
                }
            }
        }
    }
}
