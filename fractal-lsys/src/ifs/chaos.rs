//! The chaos game (Barnsley, Fractals Everywhere, ch. III.8 and IX): a random orbit
//! `xₖ₊₁ = w_σₖ(xₖ)`, the map index `σₖ` drawn with the system's probabilities, whose points
//! fill the attractor with the density of the invariant measure.

use glam::{DVec2, DVec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use super::alias::AliasTable;
use super::map::AffineMap;
use super::parallel::{chunk_seed, fill_chunks, fill_chunks_pair};
use super::settings::{CHAOS_CHUNK, ChaosSettings, MAX_CHAOS_POINTS, MAX_MAPS};
use super::system::{Ifs2, Ifs3};
use crate::Error;

/// The inner loop of the chaos game: maps in a table of [`MAX_MAPS`] entries (so a byte
/// index needs no bounds check), an alias table, and a start.
///
/// Each 64-bit draw of the `Pcg64Mcg` generator chooses two maps, one from each half.
#[derive(Clone, Debug)]
pub(crate) struct Chain<A: AffineMap> {
    maps: Box<[A; MAX_MAPS]>,
    table: AliasTable,
    start: A::Point,
}

impl<A: AffineMap + Default> Chain<A> {
    /// The chain of `maps` (1 to [`MAX_MAPS`]) with `weights` (non-negative, positive sum),
    /// starting at `start`.
    pub(crate) fn new(maps: &[A], weights: &[f64], start: A::Point) -> Self {
        let first = maps.first().copied().unwrap_or_default();
        Self {
            maps: Box::new(core::array::from_fn(|i| {
                maps.get(i).copied().unwrap_or(first)
            })),
            table: AliasTable::new(weights),
            start,
        }
    }

    /// Runs one chain: a generator seeded with `seed`, `transient` points discarded, then
    /// `count` points, each passed to `visit` with the index of the map that produced it.
    #[inline(always)]
    pub(crate) fn run(
        &self,
        seed: u64,
        transient: u64,
        count: u64,
        mut visit: impl FnMut(A::Point, u8),
    ) {
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let mut p = self.start;
        // The maps borrowed once and the alias table copied (1.3 KiB a chain of thousands
        // of points), so the loop holds their addresses and the column count in registers
        // instead of reading them again after every store the visits make.
        let maps: &[A; MAX_MAPS] = &self.maps;
        let table = &self.table.clone();
        let step = |p: A::Point, r: u32| {
            let i = table.pick(r);
            (maps[usize::from(i)].apply(p), i)
        };
        for _ in 0..transient / 2 {
            let r = rng.next_u64();
            p = step(p, r as u32).0;
            p = step(p, (r >> 32) as u32).0;
        }
        if transient % 2 == 1 {
            p = step(p, rng.next_u64() as u32).0;
        }
        for _ in 0..count / 2 {
            let r = rng.next_u64();
            let (q, i) = step(p, r as u32);
            visit(q, i);
            let (q, j) = step(q, (r >> 32) as u32);
            visit(q, j);
            p = q;
        }
        if count % 2 == 1 {
            let (q, i) = step(p, rng.next_u64() as u32);
            visit(q, i);
        }
    }
}

/// The points of the chaos game, and with `with_maps` the index of the map that made each.
fn points<A: AffineMap + Default>(
    maps: &[A],
    probabilities: &[f64],
    settings: &ChaosSettings,
    with_maps: bool,
) -> Result<(Vec<A::Point>, Vec<u8>), Error> {
    settings.check(MAX_CHAOS_POINTS, "chaos-game points")?;
    let start = maps.first().map(AffineMap::fixed_point).unwrap_or_default();
    let chain = Chain::new(maps, probabilities, start);
    let n = settings.points as usize;
    let mut out = vec![A::Point::default(); n];
    let chunk = CHAOS_CHUNK as usize;
    let run = |k: u64, pts: &mut [A::Point], idx: Option<&mut [u8]>| {
        let seed = chunk_seed(settings.seed, k);
        let mut j = 0;
        match idx {
            Some(idx) => chain.run(seed, settings.transient, pts.len() as u64, |p, i| {
                pts[j] = p;
                idx[j] = i;
                j += 1;
            }),
            None => chain.run(seed, settings.transient, pts.len() as u64, |p, _| {
                pts[j] = p;
                j += 1;
            }),
        }
    };
    if with_maps {
        let mut idx = vec![0u8; n];
        fill_chunks_pair(&mut out, &mut idx, chunk, |k, p, i| run(k, p, Some(i)));
        Ok((out, idx))
    } else {
        fill_chunks(&mut out, chunk, |k, p| run(k, p, None));
        Ok((out, Vec::new()))
    }
}

/// The bounding box of the points of a chaos game (not stored), per coordinate.
fn extent<A: AffineMap + Default>(
    maps: &[A],
    probabilities: &[f64],
    settings: &ChaosSettings,
) -> Result<([f64; 3], [f64; 3]), Error> {
    settings.check(super::settings::MAX_RENDER_POINTS, "chaos-game points")?;
    let start = maps.first().map(AffineMap::fixed_point).unwrap_or_default();
    let chain = Chain::new(maps, probabilities, start);
    let init = || ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    let (lo, hi) = super::parallel::fold_chunks(
        settings.chunks(),
        init,
        |(lo, hi), k| {
            let seed = chunk_seed(settings.seed, k);
            chain.run(seed, settings.transient, settings.chunk_len(k), |p, _| {
                let c = A::coords(p);
                for d in 0..3 {
                    lo[d] = lo[d].min(c[d]);
                    hi[d] = hi[d].max(c[d]);
                }
            });
        },
        |(lo, hi), (l, h)| {
            for d in 0..3 {
                lo[d] = lo[d].min(l[d]);
                hi[d] = hi[d].max(h[d]);
            }
        },
    );
    Ok((lo, hi))
}

impl Ifs2 {
    /// `settings.points` points of the chaos game.
    ///
    /// The points come in chunks of [`CHAOS_CHUNK`]: chunk `k` is a chain of its own that
    /// starts at the fixed point of the first map (a point of the attractor), discards
    /// `settings.transient` points and keeps the next ones; its map choices come from a
    /// `Pcg64Mcg` seeded with the seed and `k`, two choices per 64-bit draw through an alias
    /// table (probabilities quantised to about `n·2⁻³²`). Chunks run in parallel with the
    /// `rayon` feature; the result is bit-identical on any number of threads.
    ///
    /// ```
    /// use fractal_lsys::{ChaosSettings, Preset2};
    /// let triangle = Preset2::SierpinskiTriangle.ifs();
    /// let points = triangle.chaos_game(&ChaosSettings::new(10_000).with_seed(1))?;
    /// assert_eq!(points.len(), 10_000);
    /// // Every point lies in the triangle (0, 0), (1, 0), (1/2, √3/2).
    /// let h = 3f64.sqrt() / 2.0;
    /// assert!(points.iter().all(|p| p.y >= -1e-12 && p.y <= h * (1.0 - (2.0 * p.x - 1.0).abs()) + 1e-12));
    /// # Ok::<(), fractal_lsys::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for zero points; [`Error::LimitExceeded`] for more than
    /// [`MAX_CHAOS_POINTS`] points or a transient over
    /// [`MAX_TRANSIENT`](crate::MAX_TRANSIENT) (checked before allocating).
    pub fn chaos_game(&self, settings: &ChaosSettings) -> Result<Vec<DVec2>, Error> {
        Ok(points(self.maps(), self.probabilities(), settings, false)?.0)
    }

    /// [`Ifs2::chaos_game`] with the index of the map last applied to each point (the map
    /// whose image `wᵢ(A)` the point lies in).
    ///
    /// # Errors
    /// As [`Ifs2::chaos_game`].
    pub fn chaos_game_with_maps(
        &self,
        settings: &ChaosSettings,
    ) -> Result<(Vec<DVec2>, Vec<u8>), Error> {
        points(self.maps(), self.probabilities(), settings, true)
    }

    /// The bounding box `(min, max)` of the points of a chaos game with `settings` (the
    /// points are not stored): an estimate of the attractor's bounding box from inside, which
    /// converges as the points grow (compare [`Ifs2::bounding_ball`], a bound from outside).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for zero points; [`Error::LimitExceeded`] for more than
    /// [`MAX_RENDER_POINTS`](crate::MAX_RENDER_POINTS) points or a transient over
    /// [`MAX_TRANSIENT`](crate::MAX_TRANSIENT).
    pub fn bounds(&self, settings: &ChaosSettings) -> Result<(DVec2, DVec2), Error> {
        let (lo, hi) = extent(self.maps(), self.probabilities(), settings)?;
        Ok((DVec2::new(lo[0], lo[1]), DVec2::new(hi[0], hi[1])))
    }
}

impl Ifs3 {
    /// `settings.points` points of the chaos game in space, made as by
    /// [`Ifs2::chaos_game`] (chunks of [`CHAOS_CHUNK`], each a seeded chain from the fixed
    /// point of the first map; bit-identical on any number of threads).
    ///
    /// ```
    /// use fractal_lsys::{ChaosSettings, Preset3};
    /// let tetrahedron = Preset3::SierpinskiTetrahedron.ifs();
    /// let points = tetrahedron.chaos_game(&ChaosSettings::new(1_000))?;
    /// // The vertices are (±1, ±1, ±1) with an even number of minus signs: the solid
    /// // tetrahedron is x + y + z ≥ −1, x − y − z ≥ −1, −x + y − z ≥ −1, −x − y + z ≥ −1.
    /// assert!(points.iter().all(|p| {
    ///     p.x + p.y + p.z >= -1.0 - 1e-12 && p.x - p.y - p.z >= -1.0 - 1e-12
    ///         && -p.x + p.y - p.z >= -1.0 - 1e-12 && -p.x - p.y + p.z >= -1.0 - 1e-12
    /// }));
    /// # Ok::<(), fractal_lsys::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`Ifs2::chaos_game`].
    pub fn chaos_game(&self, settings: &ChaosSettings) -> Result<Vec<DVec3>, Error> {
        Ok(points(self.maps(), self.probabilities(), settings, false)?.0)
    }

    /// [`Ifs3::chaos_game`] with the index of the map last applied to each point.
    ///
    /// # Errors
    /// As [`Ifs2::chaos_game`].
    pub fn chaos_game_with_maps(
        &self,
        settings: &ChaosSettings,
    ) -> Result<(Vec<DVec3>, Vec<u8>), Error> {
        points(self.maps(), self.probabilities(), settings, true)
    }

    /// The bounding box `(min, max)` of the points of a chaos game with `settings`, as
    /// [`Ifs2::bounds`].
    ///
    /// # Errors
    /// As [`Ifs2::bounds`].
    pub fn bounds(&self, settings: &ChaosSettings) -> Result<(DVec3, DVec3), Error> {
        let (lo, hi) = extent(self.maps(), self.probabilities(), settings)?;
        Ok((DVec3::from_array(lo), DVec3::from_array(hi)))
    }
}
