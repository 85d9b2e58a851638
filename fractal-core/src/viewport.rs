//! The window of the plane an image shows.

use num_complex::Complex64;

use crate::{Error, error::finite};

/// Largest image side accepted, in pixels.
pub const MAX_DIMENSION: u32 = 1 << 16;
/// Largest image accepted, in pixels (`width × height`): 2²⁸, a 1 GiB RGBA8 image.
pub const MAX_PIXELS: u64 = 1 << 28;
/// Largest supersampling factor per axis.
pub const MAX_SUPERSAMPLE: u32 = 16;
/// The view height, in plane units, that counts as zoom 1 (the whole Mandelbrot set fits).
pub const UNIT_SCALE: f64 = 3.0;

/// A rectangular window of the plane: centre, scale, rotation, image size and supersampling.
///
/// `scale` is the height of the window in plane units (the width follows from the aspect
/// ratio), so a pixel is `scale / height` units wide. The image's y axis points down and the
/// plane's up. `rotation` turns the window counter-clockwise, in radians.
///
/// The pixel-to-plane map computes each sample's offset from the centre from its integer
/// index (never by accumulating steps), and adds the centre last, so at f64 every sample is
/// within half an ulp of the centre's magnitude of its exact position: deep zooms keep
/// distinct, evenly spaced samples down to spacings of about `1e-16·|centre|`.
///
/// ```
/// use fractal_core::{Complex64, Viewport};
/// let v = Viewport::new(Complex64::new(-0.5, 0.0), 3.0, 300, 200)?;
/// let top_left = v.sample_point(0, 0);
/// assert!((top_left.re - (-0.5 - 2.25 + 0.0075)).abs() < 1e-12);
/// assert!((top_left.im - (1.5 - 0.0075)).abs() < 1e-12);
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewport {
    center: Complex64,
    scale: f64,
    rotation: f64,
    width: u32,
    height: u32,
    supersample: u32,
    cos: f64,
    sin: f64,
}

fn check_size(width: u32, height: u32) -> Result<(), Error> {
    let invalid = |reason| Error::InvalidSize {
        width: u64::from(width),
        height: u64::from(height),
        reason,
    };
    if width == 0 || height == 0 {
        return Err(invalid("width and height must be at least 1"));
    }
    if width > MAX_DIMENSION || height > MAX_DIMENSION {
        return Err(invalid("a side is longer than MAX_DIMENSION (65536)"));
    }
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(invalid("more than MAX_PIXELS (2^28) pixels"));
    }
    Ok(())
}

impl Viewport {
    /// A window centred on `center`, `scale` plane units tall, of `width × height` pixels,
    /// unrotated and without supersampling.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite centre or scale, [`Error::OutOfRange`] for
    /// `scale ≤ 0`, [`Error::InvalidSize`] for a zero side, a side over [`MAX_DIMENSION`] or
    /// more than [`MAX_PIXELS`] pixels.
    pub fn new(center: Complex64, scale: f64, width: u32, height: u32) -> Result<Self, Error> {
        finite("center.re", center.re)?;
        finite("center.im", center.im)?;
        let scale = finite("scale", scale)?;
        if scale <= 0.0 {
            return Err(Error::OutOfRange {
                name: "scale",
                value: scale,
                expected: "greater than 0",
            });
        }
        check_size(width, height)?;
        Ok(Self {
            center,
            scale,
            rotation: 0.0,
            width,
            height,
            supersample: 1,
            cos: 1.0,
            sin: 0.0,
        })
    }

    /// A window centred on `center` at `zoom` (a window [`UNIT_SCALE`]` / zoom` units tall).
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::OutOfRange`] unless `zoom` is finite and positive (and
    /// small enough that the window height stays positive); otherwise as [`Viewport::new`].
    pub fn from_zoom(center: Complex64, zoom: f64, width: u32, height: u32) -> Result<Self, Error> {
        let zoom = finite("zoom", zoom)?;
        let scale = UNIT_SCALE / zoom;
        if zoom <= 0.0 || scale <= 0.0 {
            return Err(Error::OutOfRange {
                name: "zoom",
                value: zoom,
                expected: "greater than 0 (and below about 1e308)",
            });
        }
        Self::new(center, scale, width, height)
    }

    /// The same window rotated counter-clockwise by `radians`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite angle.
    pub fn with_rotation(mut self, radians: f64) -> Result<Self, Error> {
        self.rotation = finite("rotation", radians)?;
        (self.sin, self.cos) = radians.sin_cos();
        Ok(self)
    }

    /// The same window sampled `n × n` times per pixel (`n = 1` for none).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] unless `1 ≤ n ≤` [`MAX_SUPERSAMPLE`].
    pub fn with_supersample(mut self, n: u32) -> Result<Self, Error> {
        if !(1..=MAX_SUPERSAMPLE).contains(&n) {
            return Err(Error::OutOfRange {
                name: "supersample",
                value: f64::from(n),
                expected: "1 to MAX_SUPERSAMPLE (16)",
            });
        }
        self.supersample = n;
        Ok(self)
    }

    /// The centre of the window.
    pub fn center(&self) -> Complex64 {
        self.center
    }
    /// The height of the window in plane units.
    pub fn scale(&self) -> f64 {
        self.scale
    }
    /// The rotation in radians, counter-clockwise.
    pub fn rotation(&self) -> f64 {
        self.rotation
    }
    /// Image width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Image height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// Samples per pixel along each axis.
    pub fn supersample(&self) -> u32 {
        self.supersample
    }
    /// Width and height in samples (`width·n`, `height·n`).
    pub fn sample_dims(&self) -> (u32, u32) {
        (
            self.width * self.supersample,
            self.height * self.supersample,
        )
    }
    /// The size of a pixel in plane units.
    pub fn pixel_size(&self) -> f64 {
        self.scale / f64::from(self.height)
    }
    /// The spacing of samples in plane units (`pixel_size / n`).
    pub fn sample_size(&self) -> f64 {
        self.pixel_size() / f64::from(self.supersample)
    }
    /// The zoom factor relative to a window [`UNIT_SCALE`] units tall.
    pub fn zoom(&self) -> f64 {
        UNIT_SCALE / self.scale
    }

    /// The plane point at the centre of sample `(sx, sy)`, counted in samples from the
    /// top-left corner (`0 ≤ sx < width·n`, `0 ≤ sy < height·n`; other indices extrapolate).
    pub fn sample_point(&self, sx: u32, sy: u32) -> Complex64 {
        let n = f64::from(self.supersample);
        let ps = self.pixel_size();
        let u = ((f64::from(sx) + 0.5) / n - 0.5 * f64::from(self.width)) * ps;
        let v = (0.5 * f64::from(self.height) - (f64::from(sy) + 0.5) / n) * ps;
        Complex64::new(
            self.center.re + (u * self.cos - v * self.sin),
            self.center.im + (u * self.sin + v * self.cos),
        )
    }

    /// The inverse map, plane point → pixel, for accumulating densities (orbits, attractors).
    pub fn pixel_map(&self) -> PixelMap {
        let inv = 1.0 / self.pixel_size();
        PixelMap {
            cx: self.center.re,
            cy: self.center.im,
            cos: self.cos * inv,
            sin: self.sin * inv,
            half_w: 0.5 * f64::from(self.width),
            half_h: 0.5 * f64::from(self.height),
            width: self.width,
            height: self.height,
        }
    }

    /// An iteration limit for this zoom, used when a fractal has none set:
    /// `N = round(256·(1 + log₁₀ max(zoom, 1))^1.5)`, clamped to `[256, 2²⁰]`.
    ///
    /// Boundary detail at zoom `Z` needs orbits of roughly `log Z` times more steps to
    /// separate; the power 1.5 follows the rule of thumb of many explorers (256 at the full
    /// view, about 2 050 at zoom 10³, 5 800 at 10⁶, 12 400 at 10¹²).
    pub fn auto_max_iterations(&self) -> u32 {
        let z = self.zoom().max(1.0);
        let n = 256.0 * (1.0 + z.log10()).powf(1.5);
        n.round().clamp(256.0, f64::from(1u32 << 20)) as u32
    }
}

/// The map from plane points to the pixels of a [`Viewport`] (the inverse of
/// [`Viewport::sample_point`] at one sample per pixel), precomputed for hot loops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelMap {
    cx: f64,
    cy: f64,
    cos: f64,
    sin: f64,
    half_w: f64,
    half_h: f64,
    width: u32,
    height: u32,
}

impl PixelMap {
    /// The pixel `(x, y)` containing the plane point `(re, im)`, or `None` outside the image
    /// (NaN maps to `None`).
    #[inline]
    pub fn pixel(&self, re: f64, im: f64) -> Option<(u32, u32)> {
        let (dx, dy) = (re - self.cx, im - self.cy);
        // Rotate by −θ and scale to pixels in one step.
        let u = dx * self.cos + dy * self.sin + self.half_w;
        let v = self.half_h - (dy * self.cos - dx * self.sin);
        if u >= 0.0 && v >= 0.0 && u < f64::from(self.width) && v < f64::from(self.height) {
            Some((u as u32, v as u32))
        } else {
            None
        }
    }

    /// The row-major index `y·width + x` of the pixel containing `(re, im)`, if any.
    #[inline]
    pub fn index(&self, re: f64, im: f64) -> Option<usize> {
        self.pixel(re, im)
            .map(|(x, y)| y as usize * self.width as usize + x as usize)
    }

    /// Image width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_viewports_are_errors() {
        let c = Complex64::new(0.0, 0.0);
        assert!(matches!(
            Viewport::new(c, 0.0, 10, 10),
            Err(Error::OutOfRange { .. })
        ));
        assert!(matches!(
            Viewport::new(c, -1.0, 10, 10),
            Err(Error::OutOfRange { .. })
        ));
        assert!(matches!(
            Viewport::new(c, f64::NAN, 10, 10),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            Viewport::new(c, f64::INFINITY, 10, 10),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            Viewport::new(Complex64::new(f64::NAN, 0.0), 1.0, 10, 10),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            Viewport::new(c, 1.0, 0, 10),
            Err(Error::InvalidSize { .. })
        ));
        assert!(matches!(
            Viewport::new(c, 1.0, 10, 0),
            Err(Error::InvalidSize { .. })
        ));
        assert!(matches!(
            Viewport::new(c, 1.0, 70_000, 10),
            Err(Error::InvalidSize { .. })
        ));
        assert!(matches!(
            Viewport::new(c, 1.0, 65_536, 65_536),
            Err(Error::InvalidSize { .. })
        ));
        let v = Viewport::new(c, 1.0, 10, 10).unwrap();
        assert!(v.with_supersample(0).is_err());
        assert!(v.with_supersample(17).is_err());
        assert!(v.with_rotation(f64::NAN).is_err());
        assert!(matches!(
            Viewport::from_zoom(c, 0.0, 10, 10),
            Err(Error::OutOfRange { .. })
        ));
        assert!(matches!(
            Viewport::from_zoom(c, -2.0, 10, 10),
            Err(Error::OutOfRange { .. })
        ));
        assert!(matches!(
            Viewport::from_zoom(c, f64::NAN, 10, 10),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            Viewport::from_zoom(c, 1e-320, 10, 10),
            Err(Error::NonFinite { .. })
        ));
        assert_eq!(
            Viewport::from_zoom(c, 2.0, 10, 10).unwrap().scale(),
            UNIT_SCALE / 2.0
        );
    }

    #[test]
    fn deep_zoom_keeps_samples_distinct_and_evenly_spaced() {
        // A window 1e-13 tall around a point of magnitude ~0.75: pixel spacing ~1e-16,
        // a few ulps of the centre (ulp(0.75) = 1.1e-16).
        let v = Viewport::new(
            Complex64::new(-0.743_643_887_037, 0.131_825_904_205),
            1e-13,
            64,
            64,
        )
        .unwrap();
        let ps = v.pixel_size();
        let pts: Vec<f64> = (0..64).map(|x| v.sample_point(x, 32).re).collect();
        for w in pts.windows(2) {
            let step = w[1] - w[0];
            assert!(step > 0.0, "samples collapsed");
            // Each point is rounded to the nearest double once: the error is at most one ulp.
            assert!(
                (step - ps).abs() <= 2.0 * f64::EPSILON,
                "step {step} vs {ps}"
            );
        }
    }

    #[test]
    fn rotation_turns_the_window_counter_clockwise() {
        let v = Viewport::new(Complex64::new(1.0, 1.0), 2.0, 2, 2)
            .unwrap()
            .with_rotation(std::f64::consts::FRAC_PI_2)
            .unwrap();
        // The top-right sample (+0.5, +0.5) from the centre turns to (−0.5, +0.5).
        let p = v.sample_point(1, 0);
        assert!(
            (p.re - 0.5).abs() < 1e-12 && (p.im - 1.5).abs() < 1e-12,
            "{p}"
        );
    }

    #[test]
    fn pixel_map_inverts_the_sample_map() {
        let v = Viewport::new(Complex64::new(0.3, -0.2), 2.0, 40, 30)
            .unwrap()
            .with_rotation(0.7)
            .unwrap();
        let map = v.pixel_map();
        for y in 0..30 {
            for x in 0..40 {
                let p = v.sample_point(x, y);
                assert_eq!(map.pixel(p.re, p.im), Some((x, y)));
            }
        }
        assert_eq!(map.pixel(100.0, 0.0), None);
        assert_eq!(map.pixel(f64::NAN, 0.0), None);
    }

    #[test]
    fn auto_iterations_grow_with_zoom() {
        let c = Complex64::new(-0.5, 0.0);
        let full = Viewport::new(c, 3.0, 10, 10).unwrap().auto_max_iterations();
        let deep = Viewport::new(c, 3e-6, 10, 10)
            .unwrap()
            .auto_max_iterations();
        assert_eq!(full, 256);
        assert_eq!(deep, (256.0f64 * 7.0f64.powf(1.5)).round() as u32);
    }
}
