//! Density histograms and their tone mapping: the output of the orbit-density fractals
//! (Buddhabrot family), strange attractors and, in fractal-lsys, the chaos game.
//!
//! Counts are integers, so adding histograms is associative and commutative: per-thread
//! histograms merged in any order give the same image, bit for bit.

use crate::color::{Palette, Rgb, to_rgba8};
use crate::render::RgbaImage;
use crate::viewport::{MAX_DIMENSION, MAX_PIXELS};
use crate::{Error, Viewport};

/// A progress callback of the density renders: called with (work done, work in all), in
/// samples or points, possibly from several threads and so not always in order.
pub type DensityProgress<'a> = &'a (dyn Fn(u64, u64) + Sync);

/// A width × height grid of visit counts (saturating at `u32::MAX`).
///
/// ```
/// use fractal_core::{Histogram, Palette, ToneMap};
/// let mut h = Histogram::new(4, 2)?;
/// h.increment(1, 0);
/// h.increment(1, 0);
/// h.increment(3, 1);
/// assert_eq!((h.get(1, 0), h.max(), h.total()), (Some(2), 2, 3));
/// let image = h.to_rgba(ToneMap::Log, &Palette::named("grey")?);
/// assert_eq!(image.pixel(1, 0), Some([255, 255, 255, 255])); // the densest bin is white
/// assert_eq!(image.pixel(0, 0), Some([0, 0, 0, 255]));       // empty bins are black
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Histogram {
    width: u32,
    height: u32,
    counts: Vec<u32>,
}

impl Histogram {
    /// An empty histogram.
    ///
    /// # Errors
    /// [`Error::InvalidSize`] for a zero side, a side over
    /// [`MAX_DIMENSION`](crate::MAX_DIMENSION) or more than
    /// [`MAX_PIXELS`](crate::MAX_PIXELS) bins (checked before allocating).
    pub fn new(width: u32, height: u32) -> Result<Self, Error> {
        let invalid = |reason| Error::InvalidSize {
            width: u64::from(width),
            height: u64::from(height),
            reason,
        };
        if width == 0 || height == 0 {
            return Err(invalid("a histogram needs at least one bin per side"));
        }
        if width > MAX_DIMENSION || height > MAX_DIMENSION {
            return Err(invalid("a side is longer than MAX_DIMENSION (65536)"));
        }
        if u64::from(width) * u64::from(height) > MAX_PIXELS {
            return Err(invalid("more than MAX_PIXELS (2^28) bins"));
        }
        Ok(Self {
            width,
            height,
            counts: vec![0; width as usize * height as usize],
        })
    }

    /// An empty histogram with one bin per pixel of `view` (supersampling ignored: densities
    /// are already averages).
    pub fn for_view(view: &Viewport) -> Self {
        // A Viewport's size is already within the limits `new` checks.
        Self {
            width: view.width(),
            height: view.height(),
            counts: vec![0; view.width() as usize * view.height() as usize],
        }
    }

    /// Width in bins.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Height in bins.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// The counts, row-major from the top-left bin.
    pub fn counts(&self) -> &[u32] {
        &self.counts
    }
    /// The counts, to fill directly (row-major from the top-left bin).
    pub fn counts_mut(&mut self) -> &mut [u32] {
        &mut self.counts
    }

    /// The count of bin `(x, y)`, `None` outside.
    pub fn get(&self, x: u32, y: u32) -> Option<u32> {
        (x < self.width && y < self.height)
            .then(|| self.counts[y as usize * self.width as usize + x as usize])
    }

    /// Adds one visit to bin `(x, y)`; outside bins are ignored.
    #[inline]
    pub fn increment(&mut self, x: u32, y: u32) {
        if x < self.width && y < self.height {
            self.increment_index(y as usize * self.width as usize + x as usize);
        }
    }

    /// Adds one visit to the bin at row-major `index`; out-of-range indices are ignored.
    #[inline]
    pub fn increment_index(&mut self, index: usize) {
        if let Some(c) = self.counts.get_mut(index) {
            *c = c.saturating_add(1);
        }
    }

    /// Adds `other`'s counts to these (saturating).
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] when the sizes differ.
    pub fn merge(&mut self, other: &Self) -> Result<(), Error> {
        if (self.width, self.height) != (other.width, other.height) {
            return Err(Error::SizeMismatch("histograms of different sizes"));
        }
        for (a, b) in self.counts.iter_mut().zip(&other.counts) {
            *a = a.saturating_add(*b);
        }
        Ok(())
    }

    /// The largest count.
    pub fn max(&self) -> u32 {
        self.counts.iter().copied().max().unwrap_or(0)
    }

    /// The sum of all counts.
    pub fn total(&self) -> u64 {
        self.counts.iter().map(|&c| u64::from(c)).sum()
    }

    /// Every bin tone-mapped to `[0, 1]` relative to the largest count.
    pub fn normalized(&self, tone: ToneMap) -> Vec<f32> {
        let max = self.max();
        self.counts.iter().map(|&c| tone.apply(c, max)).collect()
    }

    /// The histogram as an image: each bin's tone-mapped density sampled from `palette`.
    pub fn to_rgba(&self, tone: ToneMap, palette: &Palette) -> RgbaImage {
        let max = self.max();
        let data = self
            .counts
            .iter()
            .flat_map(|&c| to_rgba8(palette.sample(tone.apply(c, max))))
            .collect();
        RgbaImage::from_parts(self.width, self.height, data)
    }
}

/// Three histograms as the red, green and blue channels of one image (the Nebulabrot), each
/// tone-mapped against its own maximum.
///
/// # Errors
/// [`Error::SizeMismatch`] when the three sizes differ.
pub fn rgb_density(
    red: &Histogram,
    green: &Histogram,
    blue: &Histogram,
    tone: ToneMap,
) -> Result<RgbaImage, Error> {
    let size = (red.width, red.height);
    if (green.width, green.height) != size || (blue.width, blue.height) != size {
        return Err(Error::SizeMismatch("the three channels differ in size"));
    }
    let (mr, mg, mb) = (red.max(), green.max(), blue.max());
    let data = red
        .counts
        .iter()
        .zip(&green.counts)
        .zip(&blue.counts)
        .flat_map(|((&r, &g), &b)| {
            let c: Rgb = [tone.apply(r, mr), tone.apply(g, mg), tone.apply(b, mb)];
            to_rgba8(c)
        })
        .collect();
    Ok(RgbaImage::from_parts(size.0, size.1, data))
}

/// How a count becomes a brightness in `[0, 1]`, relative to the largest count `m`.
///
/// Densities of orbits and attractors span many orders of magnitude, so a linear map shows
/// only the densest bins; these curves compress the range. Every curve maps 0 to 0 and `m` to
/// 1 and is increasing; parameters outside their documented range are clamped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ToneMap {
    /// `c / m`.
    Linear,
    /// `ln(1 + c) / ln(1 + m)`.
    Log,
    /// `(c / m)^(1/γ)`, γ clamped to `[0.05, 20]` (γ = 2.2 is a common choice).
    Gamma(f32),
    /// `asinh(c / k) / asinh(m / k)`: linear below the knee `k`, logarithmic above
    /// (`k` clamped to at least 1e-6).
    Asinh(f32),
}

impl ToneMap {
    /// The brightness of count `c` when the largest count is `max` (0 when `max` is 0).
    pub fn apply(self, c: u32, max: u32) -> f32 {
        if max == 0 {
            return 0.0;
        }
        let (c, m) = (f64::from(c), f64::from(max));
        let v = match self {
            Self::Linear => c / m,
            Self::Log => (1.0 + c).ln() / (1.0 + m).ln(),
            Self::Gamma(g) => {
                let g = f64::from(if g.is_nan() { 1.0 } else { g.clamp(0.05, 20.0) });
                (c / m).powf(1.0 / g)
            }
            Self::Asinh(k) => {
                let k = f64::from(if k.is_nan() { 1.0 } else { k.max(1e-6) });
                (c / k).asinh() / (m / k).asinh()
            }
        };
        v.clamp(0.0, 1.0) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tone_maps_fix_zero_and_the_maximum_and_increase() {
        for tone in [
            ToneMap::Linear,
            ToneMap::Log,
            ToneMap::Gamma(2.2),
            ToneMap::Asinh(10.0),
            ToneMap::Gamma(f32::NAN),
            ToneMap::Asinh(-1.0),
        ] {
            assert_eq!(tone.apply(0, 1000), 0.0, "{tone:?}");
            assert_eq!(tone.apply(1000, 1000), 1.0, "{tone:?}");
            assert_eq!(tone.apply(5, 0), 0.0, "{tone:?}");
            let mut last = 0.0;
            for c in 1..=1000 {
                let v = tone.apply(c, 1000);
                assert!(v >= last, "{tone:?} decreases at {c}");
                last = v;
            }
        }
        // The log curve lifts faint bins far above the linear one.
        assert!(ToneMap::Log.apply(10, 1_000_000) > 100.0 * ToneMap::Linear.apply(10, 1_000_000));
    }

    #[test]
    fn bad_sizes_and_mismatches_are_errors() {
        assert!(matches!(
            Histogram::new(0, 5),
            Err(Error::InvalidSize { .. })
        ));
        assert!(matches!(
            Histogram::new(5, 0),
            Err(Error::InvalidSize { .. })
        ));
        assert!(matches!(
            Histogram::new(70_000, 1),
            Err(Error::InvalidSize { .. })
        ));
        assert!(matches!(
            Histogram::new(65_536, 65_536),
            Err(Error::InvalidSize { .. })
        ));
        let mut a = Histogram::new(2, 2).unwrap();
        let b = Histogram::new(3, 2).unwrap();
        assert!(matches!(a.merge(&b), Err(Error::SizeMismatch(_))));
        assert!(rgb_density(&a, &a, &b, ToneMap::Log).is_err());
        a.increment(9, 9); // ignored, not a panic
        a.increment_index(99);
        assert_eq!(a.total(), 0);
    }

    #[test]
    fn merging_adds_and_saturates() {
        let mut a = Histogram::new(2, 1).unwrap();
        let mut b = Histogram::new(2, 1).unwrap();
        a.counts_mut()[0] = u32::MAX - 1;
        b.counts_mut()[0] = 5;
        b.counts_mut()[1] = 7;
        a.merge(&b).unwrap();
        assert_eq!(a.counts(), &[u32::MAX, 7]);
    }
}
