#![doc = include_str!("../README.md")]

use std::error::Error;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use clap::builder::PossibleValuesParser;
use fractal_core::{
    Colouring, Complex64, EscapeTime, Palette, RgbaImage, Scheme, ToneMap, UNIT_SCALE, Viewport,
    render_iterations, render_rgba_with_progress,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

pub mod gallery;
pub mod gpu;
pub mod lsys;
pub mod noise;
pub mod raster;
pub mod sdf;

/// The error type of the examples' `main`: any error, shown to the user as its message
/// followed by its chain of causes (instead of the `Debug` form `main` would print for a
/// plain `Box<dyn Error>`).
///
/// `?` converts every error (and `Box<dyn Error>`) into it.
pub struct Report(Box<dyn Error>);

impl<E: Into<Box<dyn Error>>> From<E> for Report {
    fn from(error: E) -> Self {
        Self(error.into())
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)?;
        let mut source = self.0.source();
        while let Some(cause) = source {
            write!(f, ": {cause}")?;
            source = cause.source();
        }
        Ok(())
    }
}

impl fmt::Debug for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

/// An error with a sentence of context in front of the error that caused it.
#[derive(Debug)]
pub struct Context {
    message: String,
    source: Box<dyn Error>,
}

impl Context {
    /// `source`, explained by `message`.
    pub fn new(message: impl Into<String>, source: impl Into<Box<dyn Error>>) -> Self {
        Self {
            message: message.into(),
            source: source.into(),
        }
    }
}

impl fmt::Display for Context {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl Error for Context {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        Some(&*self.source)
    }
}

/// Where to look in the plane and how large an image to make: the options shared by the
/// escape-time examples.
#[derive(Clone, Debug, PartialEq, clap::Args)]
pub struct ViewArgs {
    /// Real part of the centre of the view.
    #[arg(
        long,
        value_name = "X",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub re: f64,
    /// Imaginary part of the centre of the view (the plane's y axis points up).
    #[arg(
        long,
        value_name = "Y",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub im: f64,
    /// Zoom factor: the view is `3 / ZOOM` plane units tall (1 shows the whole Mandelbrot set).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub zoom: f64,
    /// Counter-clockwise rotation of the view, in degrees.
    #[arg(
        long,
        value_name = "DEGREES",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub rotation: f64,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1200)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 900)]
    pub height: u32,
    /// Samples per pixel along each axis (1 to 16), averaged for anti-aliasing.
    #[arg(long, value_name = "N", default_value_t = 2)]
    pub supersample: u32,
    /// Iteration limit [default: chosen from the zoom, 256 at zoom 1].
    #[arg(long, value_name = "N")]
    pub iterations: Option<u32>,
    /// The PNG file to write.
    #[arg(long, short, value_name = "PATH", default_value = "fractal.png")]
    pub output: PathBuf,
    /// Render on the GPU through fractal-gpu (in f32, so zooms past about 10⁴ lose detail);
    /// Mesa's lavapipe works as a software GPU.
    #[arg(long)]
    pub gpu: bool,
}

impl ViewArgs {
    /// The centre of the view.
    pub fn center(&self) -> Complex64 {
        Complex64::new(self.re, self.im)
    }

    /// The viewport these options describe: [`Viewport::from_zoom`] (a window
    /// `UNIT_SCALE / zoom` units tall), the rotation converted to radians.
    ///
    /// # Errors
    /// fractal-core's [`Error`](fractal_core::Error) for a zoom that is zero, negative or not
    /// finite, a non-finite centre or rotation, a zero or too large size, or a supersampling
    /// factor outside `1..=16`, wrapped in a [`Context`] naming the options.
    pub fn viewport(&self) -> Result<Viewport, Box<dyn Error>> {
        let scale = UNIT_SCALE / self.zoom;
        let context = |e: fractal_core::Error| {
            Context::new(
                format!(
                    "invalid view (centre {}, zoom {} = a window {scale} plane units tall, \
                     rotation {}°, {}x{} pixels, supersampling {})",
                    self.center(),
                    self.zoom,
                    self.rotation,
                    self.width,
                    self.height,
                    self.supersample
                ),
                e,
            )
        };
        let view = Viewport::from_zoom(self.center(), self.zoom, self.width, self.height)
            .and_then(|v| v.with_rotation(self.rotation.to_radians()))
            .and_then(|v| v.with_supersample(self.supersample))
            .map_err(context)?;
        Ok(view)
    }
}

/// How escape results are coloured: the palette options of the escape-time examples.
#[derive(Clone, Debug, PartialEq, clap::Args)]
pub struct ColourArgs {
    /// Colour palette.
    #[arg(
        long,
        default_value = "classic",
        value_parser = PossibleValuesParser::new(Palette::NAMES)
    )]
    pub palette: String,
    /// Palette cycles per iteration of the smooth iteration count.
    #[arg(long, default_value_t = 1.0 / 64.0, allow_negative_numbers = true)]
    pub density: f32,
    /// Palette offset, in cycles.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub offset: f32,
    /// Darken the exterior near the set by the distance estimate, so that the boundary is
    /// drawn as lines about PIXELS wide [default: plain smooth colouring].
    #[arg(long, value_name = "PIXELS", allow_negative_numbers = true)]
    pub distance: Option<f32>,
}

impl ColourArgs {
    /// The colouring these options describe.
    ///
    /// # Errors
    /// fractal-core's [`Error::InvalidPalette`](fractal_core::Error::InvalidPalette) for an
    /// unknown palette; an error for a non-finite density or offset, or a distance line width
    /// that is not a positive number.
    pub fn colouring(&self) -> Result<Colouring, Box<dyn Error>> {
        let palette = Palette::named(&self.palette)
            .map_err(|e| Context::new(format!("--palette {}", self.palette), e))?;
        if !self.density.is_finite() || !self.offset.is_finite() {
            return Err(format!(
                "--density ({}) and --offset ({}) must be finite numbers",
                self.density, self.offset
            )
            .into());
        }
        let mut colouring = match self.distance {
            Some(t) if t.is_finite() && t > 0.0 => Colouring::distance(palette, t),
            Some(t) => {
                return Err(
                    format!("--distance must be a positive number of pixels, got {t}").into(),
                );
            }
            None => Colouring::smooth(palette),
        };
        colouring.density = self.density;
        colouring.offset = self.offset;
        Ok(colouring)
    }
}

/// Parses the command line into `T`, after changing the default values of some of its
/// options: `defaults` pairs an option's id (its field name, e.g. `"re"` or `"output"`) with
/// its new default, as it would be typed on the command line. The help text shows the new
/// defaults. Exits with clap's message on `--help` or a bad command line.
///
/// # Panics
/// When an id in `defaults` names no option of `T` (a mistake in the example, not in the
/// user's input).
pub fn parse_with_defaults<T: clap::Parser>(defaults: &[(&'static str, &'static str)]) -> T {
    let mut command = T::command();
    for &(id, value) in defaults {
        assert!(
            command.get_arguments().any(|a| a.get_id() == id),
            "no option `{id}` to set a default for"
        );
        command = command.mut_arg(id, |a| a.default_value(value));
    }
    let mut matches = command.clone().get_matches();
    T::from_arg_matches_mut(&mut matches).unwrap_or_else(|e| e.format(&mut command).exit())
}

/// Parses a complex number written `RE,IM` (or just `RE`), e.g. `-0.5,0.866`.
///
/// # Errors
/// A message naming the text when either part is not a number.
pub fn parse_complex(text: &str) -> Result<Complex64, String> {
    let number = |s: &str| {
        s.trim().parse::<f64>().map_err(|e| {
            format!(
                "`{text}` is not a complex number RE,IM: `{}`: {e}",
                s.trim()
            )
        })
    };
    match text.split_once(',') {
        Some((re, im)) => Ok(Complex64::new(number(re)?, number(im)?)),
        None => Ok(Complex64::new(number(text)?, 0.0)),
    }
}

/// How densities (orbit histograms, attractors, inverse iteration) become colours: the tone
/// curve and the palette of the density examples.
#[derive(Clone, Debug, PartialEq, clap::Args)]
pub struct DensityArgs {
    /// Tone curve from counts to brightness.
    #[arg(long, default_value = "log", value_parser = PossibleValuesParser::new(["linear", "log", "gamma", "asinh"]))]
    pub tone: String,
    /// γ of the gamma curve (brightness (count/max)^(1/γ)).
    #[arg(long, default_value_t = 2.2)]
    pub gamma: f32,
    /// Knee of the asinh curve, in counts (linear below, logarithmic above).
    #[arg(long, default_value_t = 4.0)]
    pub knee: f32,
    /// Palette (one of fractal-core's named palettes), sampled by brightness.
    #[arg(long, default_value = "fire", value_parser = PossibleValuesParser::new(Palette::NAMES))]
    pub palette: String,
}

impl DensityArgs {
    /// The tone curve these options name.
    pub fn tone_map(&self) -> ToneMap {
        match self.tone.as_str() {
            "linear" => ToneMap::Linear,
            "gamma" => ToneMap::Gamma(self.gamma),
            "asinh" => ToneMap::Asinh(self.knee),
            _ => ToneMap::Log,
        }
    }

    /// The palette these options name.
    ///
    /// # Errors
    /// An unknown palette name (clap already refuses those).
    pub fn palette(&self) -> Result<Palette, fractal_core::Error> {
        Palette::named(&self.palette)
    }

    /// A short description, e.g. `log tone, fire palette`.
    pub fn describe(&self) -> String {
        match self.tone.as_str() {
            "gamma" => format!("gamma {} tone, {} palette", self.gamma, self.palette),
            "asinh" => format!("asinh (knee {}) tone, {} palette", self.knee, self.palette),
            t => format!("{t} tone, {} palette", self.palette),
        }
    }
}

/// How long a render may run before its progress bar appears.
pub const PROGRESS_DELAY: Duration = Duration::from_secs(1);

/// A progress bar on standard error that stays hidden until [`PROGRESS_DELAY`] has passed,
/// so quick renders print nothing but their result. Safe to update from worker threads.
#[derive(Debug)]
pub struct DelayedProgress {
    bar: ProgressBar,
    start: Instant,
    shown: AtomicBool,
}

impl DelayedProgress {
    /// A hidden bar labelled `label`, counting `unit`s up to `total`.
    pub fn new(label: &str, unit: &str, total: u64) -> Self {
        let template = format!(
            "{{prefix:>12}} [{{elapsed_precise}}] {{wide_bar}} {{pos}}/{{len}} {unit}, {{eta}} left"
        );
        let style = ProgressStyle::with_template(&template)
            .unwrap_or_else(|_| ProgressStyle::default_bar());
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden())
            .with_style(style)
            .with_prefix(label.to_owned());
        Self {
            bar,
            start: Instant::now(),
            shown: AtomicBool::new(false),
        }
    }

    fn reveal(&self) {
        if !self.shown.load(Ordering::Relaxed)
            && self.start.elapsed() >= PROGRESS_DELAY
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    /// Advances the bar by `n`.
    pub fn inc(&self, n: u64) {
        self.reveal();
        self.bar.inc(n);
    }

    /// Moves the bar to `done` of `total` (reports from several threads may arrive out of
    /// order; the bar never moves back).
    pub fn set(&self, done: u64, total: u64) {
        self.reveal();
        self.bar.set_length(total);
        if done > self.bar.position() {
            self.bar.set_position(done);
        }
    }

    /// Removes the bar.
    pub fn finish(self) {
        self.bar.finish_and_clear();
    }
}

/// Renders `fractal` in `view` with `colouring`, showing a progress bar labelled `label` on
/// standard error if the render takes longer than [`PROGRESS_DELAY`] (and standard error is a
/// terminal).
///
/// # Errors
/// fractal-core's render errors.
pub fn render_with_progress<F>(
    label: &str,
    fractal: &F,
    view: &Viewport,
    colouring: &Colouring,
) -> Result<RgbaImage, fractal_core::Error>
where
    F: EscapeTime<f64> + Sync + ?Sized,
{
    let bar = DelayedProgress::new(label, "rows", u64::from(view.height()));
    let progress = |_done: u32, _total: u32| bar.inc(1);
    let image = render_rgba_with_progress(fractal, view, colouring, &progress);
    bar.finish();
    image
}

/// Writes `image` to `path` as a PNG and prints what was written and how long `start` ago the
/// render began.
///
/// # Errors
/// The file cannot be written.
pub fn save_png(
    image: &RgbaImage,
    path: &Path,
    what: &str,
    start: Instant,
) -> Result<(), Box<dyn Error>> {
    let elapsed = start.elapsed();
    image
        .save_png(path)
        .map_err(|e| Context::new(format!("cannot write {}", path.display()), e))?;
    println!(
        "wrote {} ({}x{}, {what}, {:.2} s)",
        path.display(),
        image.width(),
        image.height(),
        elapsed.as_secs_f64()
    );
    Ok(())
}

/// What [`render_png`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rendered {
    /// The iteration limit used.
    pub iterations: u32,
    /// Time spent rendering (without writing the file).
    pub elapsed: Duration,
}

/// Renders `fractal` on `backend` (on the CPU see [`render_with_progress`]), writes the image
/// to `path` as a PNG and prints the path, the iteration limit, where it was rendered and the
/// time taken.
///
/// # Errors
/// fractal-core's or fractal-gpu's render errors, or [`Error::Image`](fractal_core::Error::Image)
/// (with the path) when the file cannot be written.
pub fn render_png<F>(
    fractal: &F,
    view: &Viewport,
    colouring: &Colouring,
    path: &Path,
    backend: gpu::Backend,
) -> Result<Rendered, Box<dyn Error>>
where
    F: EscapeTime<f64> + fractal_gpu::GpuEscapeTime + Sync + ?Sized,
{
    let label = path
        .file_stem()
        .map_or_else(|| "render".to_owned(), |s| s.to_string_lossy().into_owned());
    let iterations = render_iterations::<f64, _>(fractal, view);
    let start = Instant::now();
    let image = match backend {
        gpu::Backend::Cpu => render_with_progress(&label, fractal, view, colouring)?,
        gpu::Backend::Gpu(kernel) => {
            if !gpu::f32_is_enough(view) {
                eprintln!(
                    "warning: the view's pixels are finer than f32 resolves at this centre; \
                     the GPU image will be blocky (render without --gpu for f64)"
                );
            }
            kernel.rgba(fractal, view, colouring)?
        }
    };
    let elapsed = start.elapsed();
    image
        .save_png(path)
        .map_err(|e| Context::new(format!("cannot write {}", path.display()), e))?;
    println!(
        "wrote {} ({}x{}, {} iterations, {}, {:.2} s)",
        path.display(),
        image.width(),
        image.height(),
        iterations,
        match backend {
            gpu::Backend::Cpu => "CPU",
            gpu::Backend::Gpu(_) => "GPU",
        },
        elapsed.as_secs_f64()
    );
    Ok(Rendered {
        iterations,
        elapsed,
    })
}

/// A short description of a colouring: the palette name with the scheme, e.g.
/// `classic, distance 1 px`.
pub fn describe_colouring(palette: &str, colouring: &Colouring) -> String {
    match colouring.scheme {
        Scheme::Smooth => format!("{palette}, smooth, {} cycles/iteration", colouring.density),
        Scheme::Distance { thickness } => format!(
            "{palette}, smooth + distance shading ({thickness} px), {} cycles/iteration",
            colouring.density
        ),
        Scheme::NewtonRoots { shading } => {
            format!("hue per root, darkened by {shading} per step")
        }
    }
}
