//! Density renders of the chaos game: a histogram of visits per pixel, and per pixel and map
//! for images coloured by the map that produced each point.

use fractal_core::{
    Complex64, Histogram, Rgb, RgbaImage, ToneMap, Viewport, hsv, linear_to_srgb, srgb_to_linear,
    to_rgba8,
};
use glam::{DQuat, DVec2};

use super::chaos::Chain;
use super::map::AffineMap;
use super::parallel::{chunk_seed, fold_chunks};
use super::raster::{Projection, bin, plane_to_bins};
use super::settings::{ChaosSettings, MAX_RENDER_POINTS};
use super::system::{Ifs2, Ifs3};
use crate::Error;

/// Largest per-map density, in bins (`pixels × maps`; 2²⁸: 1 GiB of counts per worker
/// thread), checked before allocating.
pub const MAX_MAP_DENSITY_BINS: u64 = 1 << 28;

/// Visit counts per pixel and per map: `count(x, y, i)` is the number of chaos-game points
/// in pixel `(x, y)` made by map `i`. The colour of a pixel is the average of the map
/// colours weighted by these counts ([`MapDensity::to_rgba`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MapDensity {
    width: u32,
    height: u32,
    maps: u32,
    counts: Vec<u32>,
}

impl MapDensity {
    /// An empty density for `view` and `maps` maps.
    ///
    /// # Errors
    /// [`Error::LimitExceeded`] for more than [`MAX_MAP_DENSITY_BINS`] bins.
    fn new(view: &Viewport, maps: usize) -> Result<Self, Error> {
        let bins = u64::from(view.width()) * u64::from(view.height()) * maps as u64;
        if bins > MAX_MAP_DENSITY_BINS {
            return Err(Error::LimitExceeded {
                what: "per-map density bins",
                limit: MAX_MAP_DENSITY_BINS,
                requested: bins,
            });
        }
        Ok(Self::empty(view.width(), view.height(), maps as u32))
    }

    /// The density whose map `i` counts are the `i`-th histogram of `maps`: per-map
    /// histograms counted elsewhere (by fractal-gpu's chaos game, say) gathered so that
    /// [`MapDensity::to_rgba`] colours them.
    ///
    /// ```
    /// use fractal_core::{Histogram, ToneMap};
    /// use fractal_lsys::MapDensity;
    /// let mut red = Histogram::new(2, 1)?;
    /// red.increment(0, 0);
    /// let mut blue = Histogram::new(2, 1)?;
    /// blue.increment(1, 0);
    /// let density = MapDensity::from_histograms(&[red, blue])?;
    /// assert_eq!((density.count(0, 0, 0), density.count(1, 0, 1), density.total(1, 0)), (1, 1, 1));
    /// let image = density.to_rgba(&[[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], ToneMap::Linear)?;
    /// assert_eq!(image.pixel(0, 0), Some([255, 0, 0, 255]));
    /// # Ok::<(), fractal_lsys::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for no histograms or histograms of different sizes;
    /// [`Error::LimitExceeded`] for more than [`MAX_MAP_DENSITY_BINS`] bins in all (checked
    /// before allocating).
    pub fn from_histograms<'a>(
        maps: impl IntoIterator<Item = &'a Histogram>,
    ) -> Result<Self, Error> {
        let maps: Vec<&Histogram> = maps.into_iter().collect();
        let Some(first) = maps.first() else {
            return Err(Error::OutOfRange {
                name: "histograms",
                value: 0.0,
                expected: "at least one, one per map",
            });
        };
        let (width, height) = (first.width(), first.height());
        if let Some(other) = maps
            .iter()
            .find(|h| (h.width(), h.height()) != (width, height))
        {
            return Err(Error::OutOfRange {
                name: "histogram width × height",
                value: f64::from(other.width()) * f64::from(other.height()),
                expected: "the size of the first histogram",
            });
        }
        let bins = u64::from(width) * u64::from(height) * maps.len() as u64;
        if bins > MAX_MAP_DENSITY_BINS {
            return Err(Error::LimitExceeded {
                what: "per-map density bins",
                limit: MAX_MAP_DENSITY_BINS,
                requested: bins,
            });
        }
        let mut density = Self::empty(width, height, maps.len() as u32);
        for (m, h) in maps.iter().enumerate() {
            for (pixel, &c) in h.counts().iter().enumerate() {
                density.counts[pixel * maps.len() + m] = c;
            }
        }
        Ok(density)
    }

    fn empty(width: u32, height: u32, maps: u32) -> Self {
        Self {
            width,
            height,
            maps,
            counts: vec![0; width as usize * height as usize * maps as usize],
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// The number of maps.
    pub fn maps(&self) -> u32 {
        self.maps
    }

    /// The points of map `map` in pixel `(x, y)`; 0 outside.
    pub fn count(&self, x: u32, y: u32, map: u32) -> u32 {
        if x >= self.width || y >= self.height || map >= self.maps {
            return 0;
        }
        let i = (y as usize * self.width as usize + x as usize) * self.maps as usize;
        self.counts[i + map as usize]
    }

    /// The points of all maps in pixel `(x, y)`.
    pub fn total(&self, x: u32, y: u32) -> u64 {
        (0..self.maps).map(|m| u64::from(self.count(x, y, m))).sum()
    }

    /// The counts of all maps together, as a plain histogram (saturating at `u32::MAX`).
    ///
    /// # Errors
    /// None in practice (the size comes from a valid viewport); [`Error::Core`] otherwise.
    pub fn histogram(&self) -> Result<Histogram, Error> {
        let mut h = Histogram::new(self.width, self.height)?;
        for (c, bins) in h
            .counts_mut()
            .iter_mut()
            .zip(self.counts.chunks_exact(self.maps.max(1) as usize))
        {
            let t: u64 = bins.iter().map(|&b| u64::from(b)).sum();
            *c = t.min(u64::from(u32::MAX)) as u32;
        }
        Ok(h)
    }

    /// The density as an image: each pixel the average of `colours` (one per map, sRGB in
    /// `[0, 1]`) weighted by its counts, averaged in linear light, then scaled by the
    /// brightness `tone.apply(total, max total)` (totals over `u32::MAX` count as
    /// `u32::MAX`). Empty pixels are black. `ToneMap::Log` is the usual choice: the log
    /// density `ln(1 + n) / ln(1 + max)`.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] unless there is one colour per map with components in
    /// `[0, 1]`; [`Error::NonFinite`] for a NaN component.
    pub fn to_rgba(&self, colours: &[Rgb], tone: ToneMap) -> Result<RgbaImage, Error> {
        check_colours(colours, self.maps as usize)?;
        let linear: Vec<[f64; 3]> = colours
            .iter()
            .map(|c| c.map(|v| f64::from(srgb_to_linear(v))))
            .collect();
        let n = self.maps.max(1) as usize;
        let totals: Vec<u64> = self
            .counts
            .chunks_exact(n)
            .map(|b| b.iter().map(|&c| u64::from(c)).sum())
            .collect();
        let clamp = |t: u64| t.min(u64::from(u32::MAX)) as u32;
        let max = clamp(totals.iter().copied().max().unwrap_or(0));
        let mut data = Vec::with_capacity(totals.len() * 4);
        for (bins, &total) in self.counts.chunks_exact(n).zip(&totals) {
            if total == 0 {
                data.extend_from_slice(&[0, 0, 0, 255]);
                continue;
            }
            let mut sum = [0.0f64; 3];
            for (&c, lin) in bins.iter().zip(&linear) {
                for k in 0..3 {
                    sum[k] += f64::from(c) * lin[k];
                }
            }
            let t = tone.apply(clamp(total), max);
            let rgb: Rgb = sum.map(|s| linear_to_srgb((s / total as f64) as f32) * t);
            data.extend_from_slice(&to_rgba8(rgb));
        }
        Ok(RgbaImage::from_rgba8(self.width, self.height, data)?)
    }

    fn merge(&mut self, other: &Self) {
        for (a, b) in self.counts.iter_mut().zip(&other.counts) {
            *a = a.saturating_add(*b);
        }
    }
}

/// The unit quaternion of `rotation`: finite, of length at least 1e-12.
fn check_rotation(rotation: DQuat) -> Result<DQuat, Error> {
    if let Some(value) = rotation.to_array().into_iter().find(|v| !v.is_finite()) {
        return Err(Error::NonFinite {
            name: "rotation",
            value,
        });
    }
    let len = rotation.length();
    if len < 1e-12 {
        return Err(Error::OutOfRange {
            name: "rotation",
            value: len,
            expected: "a quaternion of non-zero length",
        });
    }
    Ok(rotation / len)
}

/// Checks one colour per map, components finite and in `[0, 1]`.
fn check_colours(colours: &[Rgb], maps: usize) -> Result<(), Error> {
    if colours.len() != maps {
        return Err(Error::OutOfRange {
            name: "colours",
            value: colours.len() as f64,
            expected: "exactly one colour per map",
        });
    }
    for &v in colours.iter().flatten() {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                name: "colour component",
                value: f64::from(v),
            });
        }
        if !(0.0..=1.0).contains(&v) {
            return Err(Error::OutOfRange {
                name: "colour component",
                value: f64::from(v),
                expected: "in [0, 1]",
            });
        }
    }
    Ok(())
}

/// `n` distinct colours for the maps of a system: hues `k·φ⁻¹` (the golden-ratio sequence,
/// so any number of maps get well-separated hues), saturation 0.75, value 1.
///
/// ```
/// let c = fractal_lsys::map_colours(3);
/// assert_eq!(c.len(), 3);
/// assert_ne!(c[0], c[1]);
/// ```
pub fn map_colours(n: usize) -> Vec<Rgb> {
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    (0..n)
        .map(|k| hsv((k as f64 * INV_PHI).fract() as f32, 0.75, 1.0))
        .collect()
}

/// A density the chaos game counts its points into: one `u32` count per cell.
trait Density: Send {
    /// Whether there is a cell per bin and map (bin after bin) rather than one per bin.
    const BY_MAP: bool;
    /// The counts.
    fn cells(&mut self) -> &mut [u32];
    /// Adds the counts of `other`, a density of the same size (saturating at `u32::MAX`).
    fn merge_from(&mut self, other: Self);
}

impl Density for Histogram {
    const BY_MAP: bool = false;

    fn cells(&mut self) -> &mut [u32] {
        self.counts_mut()
    }

    fn merge_from(&mut self, other: Self) {
        let _ = self.merge(&other);
    }
}

impl Density for MapDensity {
    const BY_MAP: bool = true;

    fn cells(&mut self) -> &mut [u32] {
        &mut self.counts
    }

    fn merge_from(&mut self, other: Self) {
        self.merge(&other);
    }
}

/// A density being counted and the number of points counted into it so far.
struct Tally<T> {
    density: T,
    points: u64,
}

/// Accumulates a chaos game whose points are already in bin coordinates (`Chain` of
/// conjugated maps) or are projected into them by `to_bin` (`None`: dropped), into
/// densities made by `init`; `maps` is the number of maps of the chain.
///
/// Each worker thread counts into a density of its own. While it has counted at most
/// `u32::MAX` points no cell can overflow, so a point costs one plain increment; past that
/// (more than 4 · 10⁹ points on one thread) the increments saturate at `u32::MAX`, as the
/// merge does.
fn accumulate<A, F, T>(
    chain: &Chain<A>,
    settings: &ChaosSettings,
    maps: usize,
    init: impl Fn() -> T + Sync,
    to_bin: F,
) -> T
where
    A: AffineMap + Default,
    F: Fn(A::Point) -> Option<usize> + Sync + Copy,
    T: Density,
{
    accumulate_exactly(chain, settings, maps, init, to_bin, u64::from(u32::MAX))
}

/// [`accumulate`], with plain increments while a density has counted at most `exact`
/// points (at most `u32::MAX`, so that no count can overflow; smaller in tests).
fn accumulate_exactly<A, F, T>(
    chain: &Chain<A>,
    settings: &ChaosSettings,
    maps: usize,
    init: impl Fn() -> T + Sync,
    to_bin: F,
    exact: u64,
) -> T
where
    A: AffineMap + Default,
    F: Fn(A::Point) -> Option<usize> + Sync + Copy,
    T: Density,
{
    let exact = exact.min(u64::from(u32::MAX));
    let to_cell = move |p: A::Point, i: u8| {
        let b = to_bin(p)?;
        Some(if T::BY_MAP {
            b * maps + usize::from(i)
        } else {
            b
        })
    };
    fold_chunks(
        settings.chunks(),
        || Tally {
            density: init(),
            points: 0,
        },
        |tally, k| {
            let seed = chunk_seed(settings.seed, k);
            let len = settings.chunk_len(k);
            tally.points = tally.points.saturating_add(len);
            // The slice is taken once per chunk, so the loop keeps it in registers.
            let cells = tally.density.cells();
            if tally.points <= exact {
                // No cell holds more than the points counted: it cannot wrap.
                chain.run(seed, settings.transient, len, move |p, i| {
                    if let Some(c) = to_cell(p, i).and_then(|c| cells.get_mut(c)) {
                        *c = c.wrapping_add(1);
                    }
                });
            } else {
                chain.run(seed, settings.transient, len, move |p, i| {
                    if let Some(c) = to_cell(p, i).and_then(|c| cells.get_mut(c)) {
                        *c = c.saturating_add(1);
                    }
                });
            }
        },
        |acc, other| acc.density.merge_from(other.density),
    )
    .density
}

/// The chain of `ifs` conjugated by the map to the bins of `view`: it runs in bin
/// coordinates, so each point is binned by a truncation and a compare.
fn binned_chain(ifs: &Ifs2, view: &Viewport) -> Chain<glam::DAffine2> {
    let p = plane_to_bins(view, false);
    let inv = p.inverse();
    let maps: Vec<glam::DAffine2> = ifs.maps().iter().map(|m| p * *m * inv).collect();
    let start = p.transform_point2(
        ifs.maps()
            .first()
            .map(AffineMap::fixed_point)
            .unwrap_or_default(),
    );
    Chain::new(&maps, ifs.probabilities(), start)
}

impl Ifs2 {
    /// The density of `settings.points` chaos-game points in the pixels of `view` (its
    /// supersampling is ignored: a density is already an average). Points outside the view
    /// are dropped.
    ///
    /// This is the fast path: the maps are conjugated by the plane-to-pixel map, so the
    /// chain runs in pixel coordinates and a point is binned by two truncations and two
    /// compares. The points are those of [`Ifs2::chaos_game`] up to rounding (the same
    /// chunks, seeds and map choices); counts are integers, so the histogram is
    /// bit-identical on any number of threads. Each worker thread fills a histogram of its
    /// own (4 bytes a pixel) with plain increments (saturating ones only past `u32::MAX`
    /// points on one thread, where a count could overflow); they are added at the end.
    ///
    /// ```
    /// use fractal_lsys::{ChaosSettings, Preset2};
    /// use fractal_core::{Complex64, Viewport};
    /// let fern = Preset2::Fern.ifs();
    /// let view = Viewport::new(Complex64::new(0.25, 5.0), 10.5, 64, 128)?;
    /// let h = fern.histogram(&ChaosSettings::new(100_000), &view)?;
    /// assert_eq!(h.total(), 100_000); // the view holds the whole fern
    /// # Ok::<(), fractal_lsys::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for zero points; [`Error::LimitExceeded`] for more than
    /// [`MAX_RENDER_POINTS`] points or a transient over
    /// [`MAX_TRANSIENT`](crate::MAX_TRANSIENT).
    pub fn histogram(&self, settings: &ChaosSettings, view: &Viewport) -> Result<Histogram, Error> {
        settings.check(MAX_RENDER_POINTS, "rendered points")?;
        Ok(self.density(view, settings, || Histogram::for_view(view)))
    }

    /// The density of `settings.points` chaos-game points in the pixels of `view`, per map
    /// (for colouring by map; see [`MapDensity::to_rgba`]).
    ///
    /// # Errors
    /// As [`Ifs2::histogram`], and [`Error::LimitExceeded`] for more than
    /// [`MAX_MAP_DENSITY_BINS`] pixels × maps.
    pub fn map_density(
        &self,
        settings: &ChaosSettings,
        view: &Viewport,
    ) -> Result<MapDensity, Error> {
        settings.check(MAX_RENDER_POINTS, "rendered points")?;
        let empty = MapDensity::new(view, self.maps().len())?;
        Ok(self.density(view, settings, || empty.clone()))
    }

    /// An image of the attractor coloured by map: [`Ifs2::map_density`] then
    /// [`MapDensity::to_rgba`] with `colours` (one per map; [`map_colours`] gives a set)
    /// and `tone` (`ToneMap::Log` for the log density).
    ///
    /// # Errors
    /// As [`Ifs2::map_density`] and [`MapDensity::to_rgba`].
    pub fn render(
        &self,
        settings: &ChaosSettings,
        view: &Viewport,
        colours: &[Rgb],
        tone: ToneMap,
    ) -> Result<RgbaImage, Error> {
        check_colours(colours, self.maps().len())?;
        self.map_density(settings, view)?.to_rgba(colours, tone)
    }

    /// A viewport of `width × height` pixels that frames the attractor with a `margin` (a
    /// fraction of its size on every side, e.g. 0.05), from the bounds of 2¹⁶ chaos-game
    /// points ([`Ifs2::bounds`], seed 0).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for a margin that is negative or over 10;
    /// [`Error::NonFinite`] for a NaN margin; [`Error::Core`] for an invalid image size.
    pub fn fit_viewport(&self, width: u32, height: u32, margin: f64) -> Result<Viewport, Error> {
        let (lo, hi) = self.bounds(&ChaosSettings::new(1 << 16))?;
        fit(lo, hi, width, height, margin)
    }

    /// The chaos game of `settings` counted into the pixels of `view` by the fast path of
    /// [`Ifs2::histogram`], into densities made by `init` (the settings are checked already).
    fn density<T: Density>(
        &self,
        view: &Viewport,
        settings: &ChaosSettings,
        init: impl Fn() -> T + Sync,
    ) -> T {
        let chain = binned_chain(self, view);
        let w = view.width();
        let maps = self.maps().len();
        accumulate(&chain, settings, maps, init, move |q| bin(q, w))
    }
}

/// A viewport framing the box `[lo, hi]`.
fn fit(lo: DVec2, hi: DVec2, width: u32, height: u32, margin: f64) -> Result<Viewport, Error> {
    if margin.is_nan() {
        return Err(Error::NonFinite {
            name: "margin",
            value: margin,
        });
    }
    if !(0.0..=10.0).contains(&margin) {
        return Err(Error::OutOfRange {
            name: "margin",
            value: margin,
            expected: "in [0, 10]",
        });
    }
    let c = (lo + hi) * 0.5;
    let size = hi - lo;
    let aspect = f64::from(width.max(1)) / f64::from(height.max(1));
    let mut scale = size.y.max(size.x / aspect) * (1.0 + 2.0 * margin);
    if !(scale > 0.0 && scale.is_finite()) {
        scale = 1.0;
    }
    Ok(Viewport::new(
        Complex64::new(c.x, c.y),
        scale,
        width,
        height,
    )?)
}

impl Ifs3 {
    /// The density of `settings.points` chaos-game points projected orthographically onto
    /// the pixels of `view`: each point is turned by `rotation` (normalised), its `z`
    /// dropped, and `(x, y)` binned as a plane point. Points outside the view are dropped.
    ///
    /// # Errors
    /// As [`Ifs2::histogram`].
    pub fn histogram(
        &self,
        settings: &ChaosSettings,
        view: &Viewport,
        rotation: DQuat,
    ) -> Result<Histogram, Error> {
        settings.check(MAX_RENDER_POINTS, "rendered points")?;
        self.density(view, rotation, settings, || Histogram::for_view(view))
    }

    /// [`Ifs3::histogram`] per map (for colouring by map).
    ///
    /// # Errors
    /// As [`Ifs2::map_density`], and as [`Ifs3::histogram`] for the rotation.
    pub fn map_density(
        &self,
        settings: &ChaosSettings,
        view: &Viewport,
        rotation: DQuat,
    ) -> Result<MapDensity, Error> {
        settings.check(MAX_RENDER_POINTS, "rendered points")?;
        let empty = MapDensity::new(view, self.maps().len())?;
        self.density(view, rotation, settings, || empty.clone())
    }

    /// An image of the projected attractor coloured by map, as [`Ifs2::render`].
    ///
    /// # Errors
    /// As [`Ifs2::render`], and as [`Ifs3::histogram`] for the rotation.
    pub fn render(
        &self,
        settings: &ChaosSettings,
        view: &Viewport,
        rotation: DQuat,
        colours: &[Rgb],
        tone: ToneMap,
    ) -> Result<RgbaImage, Error> {
        check_colours(colours, self.maps().len())?;
        self.map_density(settings, view, rotation)?
            .to_rgba(colours, tone)
    }

    /// A viewport that frames the attractor as seen after `rotation`, as
    /// [`Ifs2::fit_viewport`] (from the bounds of 2¹⁶ rotated chaos-game points).
    ///
    /// # Errors
    /// As [`Ifs2::fit_viewport`], and as [`Ifs3::histogram`] for the rotation.
    pub fn fit_viewport(
        &self,
        width: u32,
        height: u32,
        margin: f64,
        rotation: DQuat,
    ) -> Result<Viewport, Error> {
        let r = check_rotation(rotation)?;
        let pts = self.chaos_game(&ChaosSettings::new(1 << 16))?;
        let (mut lo, mut hi) = (DVec2::INFINITY, DVec2::NEG_INFINITY);
        for p in pts {
            let q = (r * p).truncate();
            lo = lo.min(q);
            hi = hi.max(q);
        }
        fit(lo, hi, width, height, margin)
    }

    /// The chaos game of `settings` projected by `rotation` onto the pixels of `view`, as
    /// [`Ifs3::histogram`], into densities made by `init` (the settings are checked already).
    fn density<T: Density>(
        &self,
        view: &Viewport,
        rotation: DQuat,
        settings: &ChaosSettings,
        init: impl Fn() -> T + Sync,
    ) -> Result<T, Error> {
        let chain = self.chain();
        let proj = Projection::new(view, check_rotation(rotation)?, false);
        let w = view.width();
        let maps = self.maps().len();
        Ok(accumulate(&chain, settings, maps, init, move |p| {
            bin(proj.apply(p), w)
        }))
    }

    fn chain(&self) -> Chain<glam::DAffine3> {
        let start = self
            .maps()
            .first()
            .map(AffineMap::fixed_point)
            .unwrap_or_default();
        Chain::new(self.maps(), self.probabilities(), start)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CHAOS_CHUNK, Preset2};

    #[test]
    fn saturating_counts_past_the_exact_points_agree_with_plain_ones() {
        // Plain increments for the first 1 000 points of each worker, saturating ones after
        // (what happens past u32::MAX points): no count is near u32::MAX, so both are the
        // same counts.
        let fern = Preset2::Fern.ifs();
        let view = Viewport::new(Complex64::new(0.25, 5.0), 10.5, 40, 60).expect("view");
        let s = ChaosSettings::new(3 * CHAOS_CHUNK + 5).with_seed(2);
        let chain = binned_chain(&fern, &view);
        let w = view.width();
        let maps = fern.maps().len();
        let plain = fern.histogram(&s, &view).expect("histogram");
        let init = || Histogram::for_view(&view);
        let saturating = accumulate_exactly(&chain, &s, maps, init, move |q| bin(q, w), 1000);
        assert_eq!(saturating, plain);
        assert_eq!(plain.total(), s.points);
        let init = || MapDensity::empty(w, view.height(), maps as u32);
        let by_map = accumulate_exactly(&chain, &s, maps, init, move |q| bin(q, w), 0);
        assert_eq!(by_map, fern.map_density(&s, &view).expect("density"));
    }
}
