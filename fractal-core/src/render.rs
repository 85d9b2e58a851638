//! Rendering: a fractal and a viewport become a buffer of escape results or an RGBA8 image.
//!
//! Work is split into rows of pixels, rendered in parallel on the rayon pool when the `rayon`
//! feature is on. Each row is a pure function of its index, so the output is bit-identical on
//! one thread or many.

use std::sync::atomic::{AtomicU32, Ordering};

use num_complex::Complex;

use crate::color::{Colouring, Sample, linear_to_srgb, srgb_to_linear, to_rgba8};
use crate::{Error, Escape, EscapeTime, Real, Viewport};

/// Largest escape-result buffer [`render_escapes`] allocates, in samples (2²⁶: 3 GiB of
/// `Escape<f64>`). RGBA renders never hold more than a row of results and are bounded by
/// [`MAX_PIXELS`](crate::MAX_PIXELS) instead.
pub const MAX_ESCAPE_SAMPLES: u64 = 1 << 26;

/// An 8-bit RGBA image, rows top to bottom, 4 bytes per pixel (alpha always 255).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbaImage {
    width: u32,
    height: u32,
    data: Vec<u8>,
}

impl RgbaImage {
    /// An image from its bytes (`width × height × 4`, row-major RGBA).
    ///
    /// # Errors
    /// [`Error::InvalidSize`] for a zero side or more than
    /// [`MAX_PIXELS`](crate::MAX_PIXELS) pixels, [`Error::SizeMismatch`] when `data` has the
    /// wrong length.
    pub fn from_rgba8(width: u32, height: u32, data: Vec<u8>) -> Result<Self, Error> {
        if width == 0 || height == 0 || u64::from(width) * u64::from(height) > crate::MAX_PIXELS {
            return Err(Error::InvalidSize {
                width: u64::from(width),
                height: u64::from(height),
                reason: "an image needs 1 to MAX_PIXELS pixels",
            });
        }
        if data.len() as u64 != u64::from(width) * u64::from(height) * 4 {
            return Err(Error::SizeMismatch(
                "RGBA data must be width × height × 4 bytes",
            ));
        }
        Ok(Self::from_parts(width, height, data))
    }

    pub(crate) fn from_parts(width: u32, height: u32, data: Vec<u8>) -> Self {
        debug_assert_eq!(data.len(), width as usize * height as usize * 4);
        Self {
            width,
            height,
            data,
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
    /// The pixel bytes, `width × height × 4`, row-major from the top-left.
    pub fn as_bytes(&self) -> &[u8] {
        &self.data
    }
    /// The pixel bytes, consuming the image.
    pub fn into_bytes(self) -> Vec<u8> {
        self.data
    }
    /// The RGBA of pixel `(x, y)`, or `None` outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 4;
        self.data[i..i + 4].try_into().ok()
    }

    /// Writes the image as a PNG file.
    ///
    /// # Errors
    /// [`Error::Image`] when the file cannot be written.
    #[cfg(feature = "image")]
    #[cfg_attr(docsrs, doc(cfg(feature = "image")))]
    pub fn save_png(&self, path: impl AsRef<std::path::Path>) -> Result<(), Error> {
        image::save_buffer_with_format(
            path,
            &self.data,
            self.width,
            self.height,
            image::ExtendedColorType::Rgba8,
            image::ImageFormat::Png,
        )
        .map_err(|e| Error::Image(e.to_string()))
    }
}

/// The escape result of every sample of a viewport, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct EscapeBuffer<T> {
    width: u32,
    height: u32,
    data: Vec<Escape<T>>,
}

impl<T> EscapeBuffer<T> {
    /// Width in samples (pixels × supersampling).
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Height in samples.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// The results, row-major from the top-left sample.
    pub fn as_slice(&self) -> &[Escape<T>] {
        &self.data
    }
    /// The result at sample `(x, y)`, or `None` outside the buffer.
    pub fn get(&self, x: u32, y: u32) -> Option<&Escape<T>> {
        if x >= self.width || y >= self.height {
            return None;
        }
        self.data.get(y as usize * self.width as usize + x as usize)
    }
}

/// Progress of a render: called with (rows finished, rows in all) from the worker threads,
/// in no particular order of rows.
pub type Progress<'a> = &'a (dyn Fn(u32, u32) + Sync);

fn no_progress(_: u32, _: u32) {}

/// The iteration limit a render uses: the fractal's own, or one chosen from the zoom.
pub fn render_iterations<T: Real, F: EscapeTime<T> + ?Sized>(fractal: &F, view: &Viewport) -> u32 {
    fractal
        .iteration_limit()
        .unwrap_or_else(|| view.auto_max_iterations())
}

/// Fills `points` with the plane points of sample row `sy`.
fn sample_row<T: Real>(view: &Viewport, sy: u32, points: &mut [Complex<T>]) {
    for (sx, p) in points.iter_mut().enumerate() {
        let c = view.sample_point(sx as u32, sy);
        *p = Complex::new(T::from_f64(c.re), T::from_f64(c.im));
    }
}

/// Runs `row(index, chunk)` over `data` in chunks of `len`, in parallel when the `rayon`
/// feature is on, reporting progress after each.
fn for_each_row<E: Send, S>(
    data: &mut [E],
    len: usize,
    progress: Progress<'_>,
    init: impl Fn() -> S + Sync + Send,
    row: impl Fn(&mut S, usize, &mut [E]) + Sync + Send,
) {
    let total = (data.len() / len.max(1)) as u32;
    let done = AtomicU32::new(0);
    let body = |state: &mut S, (i, chunk): (usize, &mut [E])| {
        row(state, i, chunk);
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
    };
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        data.par_chunks_mut(len)
            .enumerate()
            .for_each_init(&init, |s, item| body(s, item));
    }
    #[cfg(not(feature = "rayon"))]
    {
        let mut state = init();
        for item in data.chunks_mut(len).enumerate() {
            body(&mut state, item);
        }
    }
}

/// A vector of `len` copies of `value`, written in parallel with the `rayon` feature (a large
/// buffer's page faults and stores would otherwise be a serial part of every render).
fn filled<E: Copy + Send + Sync>(len: usize, value: E) -> Vec<E> {
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        let mut v = Vec::with_capacity(len);
        v.par_extend(rayon::iter::repeat_n(value, len));
        v
    }
    #[cfg(not(feature = "rayon"))]
    {
        vec![value; len]
    }
}

/// Iterates every sample of `view` (all `width·n × height·n` of them).
///
/// # Errors
/// [`Error::InvalidSize`] when the buffer would hold more than [`MAX_ESCAPE_SAMPLES`].
pub fn render_escapes<T, F>(fractal: &F, view: &Viewport) -> Result<EscapeBuffer<T>, Error>
where
    T: Real,
    F: EscapeTime<T> + Sync + ?Sized,
{
    render_escapes_with_progress(fractal, view, &no_progress)
}

/// [`render_escapes`] with a progress callback (rows of samples).
///
/// # Errors
/// As [`render_escapes`].
pub fn render_escapes_with_progress<T, F>(
    fractal: &F,
    view: &Viewport,
    progress: Progress<'_>,
) -> Result<EscapeBuffer<T>, Error>
where
    T: Real,
    F: EscapeTime<T> + Sync + ?Sized,
{
    let (w, h) = view.sample_dims();
    let samples = u64::from(w) * u64::from(h);
    if samples > MAX_ESCAPE_SAMPLES {
        return Err(Error::InvalidSize {
            width: u64::from(w),
            height: u64::from(h),
            reason: "more samples than MAX_ESCAPE_SAMPLES (2^26)",
        });
    }
    let max = render_iterations(fractal, view);
    let zero = Complex::new(T::zero(), T::zero());
    let mut data = filled(samples as usize, Escape::bounded(0, zero));
    for_each_row(
        &mut data,
        w as usize,
        progress,
        || vec![zero; w as usize],
        |points, sy, out| {
            sample_row(view, sy as u32, points);
            fractal.escape_batch_with(points, out, max);
        },
    );
    Ok(EscapeBuffer {
        width: w,
        height: h,
        data,
    })
}

/// Renders `view` to an RGBA8 image with `colouring`. Supersampled pixels average their
/// samples in linear light.
///
/// ```
/// use fractal_core::{render_rgba, Colouring, Complex64, Mandelbrot, Viewport};
/// let view = Viewport::new(Complex64::new(-0.5, 0.0), 3.0, 48, 32)?;
/// let m = Mandelbrot::new().with_max_iterations(200)?;
/// let image = render_rgba::<f64, _>(&m, &view, &Colouring::default())?;
/// assert_eq!(image.as_bytes().len(), 48 * 32 * 4);
/// // The centre of the view, −0.5 + 0i, is in the set: the interior colour (black).
/// assert_eq!(image.pixel(24, 16), Some([0, 0, 0, 255]));
/// # Ok::<(), fractal_core::Error>(())
/// ```
///
/// # Errors
/// None at present for a valid [`Viewport`] (whose size is already checked); the `Result`
/// leaves room for limits of future colourings.
pub fn render_rgba<T, F>(
    fractal: &F,
    view: &Viewport,
    colouring: &Colouring,
) -> Result<RgbaImage, Error>
where
    T: Real,
    F: EscapeTime<T> + Sync + ?Sized,
{
    render_rgba_with_progress(fractal, view, colouring, &no_progress)
}

/// [`render_rgba`] with a progress callback (rows of pixels).
///
/// # Errors
/// As [`render_rgba`].
pub fn render_rgba_with_progress<T, F>(
    fractal: &F,
    view: &Viewport,
    colouring: &Colouring,
    progress: Progress<'_>,
) -> Result<RgbaImage, Error>
where
    T: Real,
    F: EscapeTime<T> + Sync + ?Sized,
{
    let (w, h) = (view.width(), view.height());
    let n = view.supersample();
    let (sw, _) = view.sample_dims();
    let max = render_iterations(fractal, view);
    let bailout = fractal.bailout();
    let degree = fractal.degree();
    let sample_size = view.sample_size();
    let mut data = vec![0u8; w as usize * h as usize * 4];
    let zero = Complex::new(T::zero(), T::zero());
    for_each_row(
        &mut data,
        w as usize * 4,
        progress,
        || {
            (
                vec![zero; sw as usize],
                vec![Escape::bounded(0, zero); sw as usize],
                vec![[0.0f32; 3]; w as usize],
            )
        },
        |(points, escapes, acc), y, row| {
            acc.fill([0.0; 3]);
            for sub in 0..n {
                sample_row(view, y as u32 * n + sub, points);
                fractal.escape_batch_with(points, escapes, max);
                for (sx, e) in escapes.iter().enumerate() {
                    let s = Sample::from_escape(e, bailout, degree, sample_size);
                    let c = colouring.colour(&s);
                    let a = &mut acc[sx / n as usize];
                    if n == 1 {
                        *a = c;
                    } else {
                        for k in 0..3 {
                            a[k] += srgb_to_linear(c[k]);
                        }
                    }
                }
            }
            let inv = 1.0 / (n * n) as f32;
            for (px, a) in row.chunks_exact_mut(4).zip(acc.iter()) {
                let c = if n == 1 {
                    *a
                } else {
                    a.map(|v| linear_to_srgb(v * inv))
                };
                px.copy_from_slice(&to_rgba8(c));
            }
        },
    );
    Ok(RgbaImage {
        width: w,
        height: h,
        data,
    })
}
