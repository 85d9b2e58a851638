//! Escape-time fractals on the GPU: fractal-core's families, views and colourings through
//! [`wgsl::ESCAPE`](crate::wgsl::ESCAPE).

use fractal_core::{
    BurningShip, Colouring, Complex, Escape, EscapeTime, Family, Julia, MAX_ESCAPE_SAMPLES,
    MAX_ITERATIONS_LIMIT, Mandelbrot, Multibrot, Newton, Outcome, Palette, RgbaImage, Scheme,
    Tricorn, Viewport, render_iterations,
};

use crate::layout::{
    ColourParams, EscapeParams, EscapeRecord, MAX_ROOTS, MAX_STOPS, VALID_DISTANCE, VALID_SMOOTH,
    family, flags,
};
use crate::tile::Tiles;
use crate::{Error, GpuContext, dispatch};

mod sealed {
    pub trait Sealed {}
}

/// A fractal-core escape-time fractal the GPU kernel mirrors: [`Mandelbrot`],
/// [`BurningShip`], [`Tricorn`], [`Multibrot`], their [`Julia`] sets, and [`Newton`].
///
/// [`escape_params`](Self::escape_params) gives the kernel's view of the fractal; users who
/// run [`wgsl::ESCAPE`](crate::wgsl::ESCAPE) in their own pipelines upload it (with
/// [`EscapeParams::set_view`]) as the uniform at binding 0.
pub trait GpuEscapeTime: EscapeTime<f32> + sealed::Sealed {
    /// The kernel parameters of this fractal; the view and row fields are zero.
    ///
    /// # Errors
    /// None for the fractals of fractal-core at present (their parameters are checked when
    /// they are built); the `Result` leaves room for parameters a kernel cannot hold.
    fn escape_params(&self) -> Result<EscapeParams, Error>;
}

/// A parameter-plane family of fractal-core with a WGSL step.
pub trait GpuFamily: Family + Copy + sealed::Sealed {
    /// Fills the family number and the family's own fields of `p`.
    fn fill(&self, p: &mut EscapeParams);
}

macro_rules! quadratic {
    ($($ty:ident => $id:expr),*) => {$(
        impl sealed::Sealed for $ty {}
        impl GpuFamily for $ty {
            fn fill(&self, p: &mut EscapeParams) {
                p.family = $id;
            }
        }
    )*};
}
quadratic!(
    Mandelbrot => family::MANDELBROT,
    BurningShip => family::BURNING_SHIP,
    Tricorn => family::TRICORN
);

impl sealed::Sealed for Multibrot {}
impl GpuFamily for Multibrot {
    fn fill(&self, p: &mut EscapeParams) {
        p.family = family::MULTIBROT;
        // fractal-core converts with T::from_f64: round to nearest.
        p.power = self.power() as f32;
        p.power_minus_one = (self.power() - 1.0) as f32;
        p.exact_power = self.exact_power().unwrap_or(0);
    }
}

/// The fields every escape-time fractal shares.
fn common(f: &impl EscapeTime<f32>, s: &fractal_core::Settings) -> EscapeParams {
    let mut p = EscapeParams::zeroed();
    if s.derivative() {
        p.flags |= flags::DERIVATIVE;
    }
    p.bailout = f.bailout();
    p.degree = f.degree().unwrap_or(0.0);
    p
}

impl<F: GpuFamily> GpuEscapeTime for F
where
    F: EscapeTime<f32>,
{
    fn escape_params(&self) -> Result<EscapeParams, Error> {
        let s = self.settings();
        let mut p = common(self, s);
        self.fill(&mut p);
        // As fractal-core's escape_parameter: R = max(bailout, 2) rounded, then R·R in f32.
        let r = s.bailout().max(2.0) as f32;
        p.r2 = r * r;
        if s.interior_checks() && self.interior_test().is_some() {
            p.flags |= flags::INTERIOR;
        }
        Ok(p)
    }
}

impl<F: GpuFamily> sealed::Sealed for Julia<F> {}
impl<F: GpuFamily> GpuEscapeTime for Julia<F> {
    fn escape_params(&self) -> Result<EscapeParams, Error> {
        let s = self.family().settings();
        let mut p = common(self, s);
        self.family().fill(&mut p);
        p.flags |= flags::JULIA;
        p.julia_c = [self.c().re as f32, self.c().im as f32];
        let r = self.radius() as f32;
        p.r2 = r * r;
        Ok(p)
    }
}

impl sealed::Sealed for Newton {}
impl GpuEscapeTime for Newton {
    fn escape_params(&self) -> Result<EscapeParams, Error> {
        let mut p = EscapeParams::zeroed();
        p.family = family::NEWTON;
        let roots = self.roots();
        if roots.len() > MAX_ROOTS {
            return Err(Error::Unsupported(format!(
                "{} roots (the kernel holds {MAX_ROOTS})",
                roots.len()
            )));
        }
        for (slot, r) in p.roots.iter_mut().zip(roots) {
            *slot = [r.re as f32, r.im as f32, 0.0, 0.0];
        }
        p.root_count = roots.len() as u32;
        let a = self.relaxation();
        p.relaxation = [a.re as f32, a.im as f32];
        p.tolerance2 = (self.tolerance() * self.tolerance()) as f32;
        p.bailout = EscapeTime::<f32>::bailout(self);
        Ok(p)
    }
}

impl EscapeParams {
    /// All fields zero.
    pub fn zeroed() -> Self {
        bytemuck::Zeroable::zeroed()
    }

    /// Sets the view fields for `view`, the iteration limit fractal-core would use for it
    /// (`iteration_limit`, or the view's automatic one), and rows covering every sample row.
    pub fn set_view(&mut self, view: &Viewport, iteration_limit: Option<u32>) {
        let c = view.center();
        let hi = [c.re as f32, c.im as f32];
        self.center_hi = hi;
        self.center_lo = [
            (c.re - f64::from(hi[0])) as f32,
            (c.im - f64::from(hi[1])) as f32,
        ];
        let (sin, cos) = view.rotation().sin_cos();
        self.rotation = [cos as f32, sin as f32];
        self.pixel_size = view.pixel_size() as f32;
        self.sample_size = view.sample_size() as f32;
        self.width = view.width();
        self.height = view.height();
        self.supersample = view.supersample();
        self.max_iterations = iteration_limit
            .unwrap_or_else(|| view.auto_max_iterations())
            .clamp(1, MAX_ITERATIONS_LIMIT);
        if view.rotation() == 0.0 {
            self.flags &= !flags::ROTATED;
        } else {
            self.flags |= flags::ROTATED;
        }
        self.row_start = 0;
        self.row_count = view.sample_dims().1;
    }
}

/// The plane coordinates of the sample columns (real parts) then rows (imaginary parts) of an
/// unrotated view, as fractal-core computes them in f64 and rounds them to f32.
///
/// Without rotation a sample's real part depends on its column only and its imaginary part on
/// its row only, so these `width·n + height·n` numbers give the kernel exactly the points of
/// the CPU's f32 path.
pub fn sample_coordinates(view: &Viewport) -> Vec<f32> {
    let (w, h) = view.sample_dims();
    let mut out = Vec::with_capacity(w as usize + h as usize);
    out.extend((0..w).map(|sx| view.sample_point(sx, 0).re as f32));
    out.extend((0..h).map(|sy| view.sample_point(0, sy).im as f32));
    out
}

/// Escape results of every sample of a view, read back from the GPU.
#[derive(Clone, Debug, PartialEq)]
pub struct GpuEscapes {
    width: u32,
    height: u32,
    records: Vec<EscapeRecord>,
}

impl GpuEscapes {
    /// Samples per row.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Sample rows.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The records, row by row.
    pub fn records(&self) -> &[EscapeRecord] {
        &self.records
    }

    /// The record of sample `(x, y)`.
    pub fn record(&self, x: u32, y: u32) -> Option<&EscapeRecord> {
        if x >= self.width || y >= self.height {
            return None;
        }
        self.records
            .get(y as usize * self.width as usize + x as usize)
    }

    /// Sample `(x, y)` as fractal-core's [`Escape`].
    pub fn escape(&self, x: u32, y: u32) -> Option<Escape<f32>> {
        self.record(x, y).map(to_escape)
    }

    /// Every sample as fractal-core's [`Escape`], row by row.
    pub fn escapes(&self) -> Vec<Escape<f32>> {
        self.records.iter().map(to_escape).collect()
    }

    /// The smooth iteration count of sample `(x, y)`, where defined (fractal-core's
    /// [`EscapeTime::smooth_iterations`], computed on the GPU).
    pub fn smooth(&self, x: u32, y: u32) -> Option<f32> {
        self.record(x, y)
            .filter(|r| r.valid & VALID_SMOOTH != 0)
            .map(|r| r.smooth_count)
    }

    /// The distance estimate of sample `(x, y)` in plane units, where defined
    /// ([`Escape::distance_estimate`], computed on the GPU).
    pub fn distance(&self, x: u32, y: u32) -> Option<f32> {
        self.record(x, y)
            .filter(|r| r.valid & VALID_DISTANCE != 0)
            .map(|r| r.distance)
    }
}

/// A record as fractal-core's [`Escape`].
pub fn to_escape(r: &EscapeRecord) -> Escape<f32> {
    let outcome = match r.outcome {
        0 => Outcome::Escaped,
        1 => Outcome::Bounded,
        k => Outcome::Converged(k - 2),
    };
    Escape {
        iterations: r.iterations,
        outcome,
        z: Complex::new(r.z[0], r.z[1]),
        dz: Complex::new(r.dz[0], r.dz[1]),
    }
}

impl ColourParams {
    /// The kernel's form of a colouring.
    ///
    /// # Errors
    /// [`Error::Unsupported`] for a gradient of more than [`MAX_STOPS`] stops.
    pub fn new(colouring: &Colouring) -> Result<Self, Error> {
        let mut p: Self = bytemuck::Zeroable::zeroed();
        match colouring.scheme {
            Scheme::Smooth => p.scheme = 0,
            Scheme::Distance { thickness } => {
                p.scheme = 1;
                p.thickness = thickness;
            }
            Scheme::NewtonRoots { shading } => {
                p.scheme = 2;
                p.shading = shading;
            }
        }
        match &colouring.palette {
            Palette::Gradient(g) => {
                let stops = g.stops();
                if stops.len() > MAX_STOPS {
                    return Err(Error::Unsupported(format!(
                        "a gradient of {} stops (the kernel holds {MAX_STOPS})",
                        stops.len()
                    )));
                }
                p.palette = 0;
                p.stop_count = stops.len() as u32;
                for (slot, s) in p.stops.iter_mut().zip(stops) {
                    *slot = [s.color[0], s.color[1], s.color[2], s.position];
                }
            }
            Palette::Cosine(c) => {
                p.palette = 1;
                for (slot, v) in p.cosine.iter_mut().zip([c.a, c.b, c.c, c.d]) {
                    *slot = [v[0], v[1], v[2], 0.0];
                }
            }
        }
        p.density = colouring.density;
        p.offset = colouring.offset;
        let i = colouring.interior;
        p.interior = [i[0], i[1], i[2], 1.0];
        Ok(p)
    }
}

/// Default cap on the bytes one dispatch writes (64 MiB), below every device's storage
/// binding limit; larger outputs are split into tiles of whole rows.
pub const DEFAULT_TILE_BYTES: u64 = 64 << 20;

/// The escape-time kernels, compiled once for a context.
///
/// ```no_run
/// use fractal_core::{Colouring, Complex64, Mandelbrot, Viewport};
/// let gpu = fractal_gpu::GpuContext::shared()?;
/// let kernel = fractal_gpu::EscapeKernel::new(&gpu)?;
/// let view = Viewport::new(Complex64::new(-0.5, 0.0), 3.0, 640, 480)?;
/// let image = kernel.rgba(&Mandelbrot::new(), &view, &Colouring::default())?;
/// assert_eq!(image.width(), 640);
/// # Ok::<(), fractal_gpu::Error>(())
/// ```
#[derive(Debug)]
pub struct EscapeKernel {
    gpu: GpuContext,
    samples: wgpu::ComputePipeline,
    pixels: wgpu::ComputePipeline,
    tile_bytes: u64,
}

impl EscapeKernel {
    /// Compiles [`wgsl::ESCAPE`](crate::wgsl::ESCAPE) for `gpu`.
    ///
    /// # Errors
    /// [`Error::Gpu`] when the driver rejects the shader or a pipeline,
    /// [`Error::DeviceLost`] when the device is gone.
    pub fn new(gpu: &GpuContext) -> Result<Self, Error> {
        let [samples, pixels] = dispatch::compile(
            gpu,
            "fractal-gpu escape",
            crate::wgsl::ESCAPE,
            ["escape_samples", "colour_pixels"],
        )?;
        Ok(Self {
            gpu: gpu.clone(),
            samples,
            pixels,
            tile_bytes: DEFAULT_TILE_BYTES,
        })
    }

    /// The same kernels with at most `bytes` of output per dispatch (at least one row is
    /// always dispatched). Smaller tiles bound the GPU memory in use; the results do not
    /// depend on the tiling.
    pub fn with_tile_bytes(mut self, bytes: u64) -> Self {
        self.tile_bytes = bytes.max(1);
        self
    }

    /// The context the kernels run on.
    pub fn context(&self) -> &GpuContext {
        &self.gpu
    }

    /// The escape of every sample of `view` (`width·n × height·n` of them), as
    /// fractal-core's [`render_escapes`](fractal_core::render_escapes) computes them in
    /// `f32`, with smooth counts and distance estimates.
    ///
    /// # Errors
    /// [`Error::LimitExceeded`] for more than [`MAX_ESCAPE_SAMPLES`] samples (checked before
    /// allocating) or rows wider than a dispatch; [`Error::Gpu`], [`Error::DeviceLost`] and
    /// [`Error::ReadBack`] from the device.
    pub fn escapes<F>(&self, fractal: &F, view: &Viewport) -> Result<GpuEscapes, Error>
    where
        F: GpuEscapeTime + ?Sized,
    {
        let (w, h) = view.sample_dims();
        let samples = u64::from(w) * u64::from(h);
        if samples > MAX_ESCAPE_SAMPLES {
            return Err(Error::LimitExceeded {
                what: "escape samples",
                requested: samples,
                limit: MAX_ESCAPE_SAMPLES,
            });
        }
        let mut params = fractal.escape_params()?;
        params.set_view(view, Some(render_iterations(fractal, view)));
        let record = size_of::<EscapeRecord>() as u64;
        let bytes = self.run(&self.samples, params, view, w, h, record, None)?;
        let records = bytemuck::pod_collect_to_vec(&bytes);
        Ok(GpuEscapes {
            width: w,
            height: h,
            records,
        })
    }

    /// The image of `fractal` over `view` coloured by `colouring`, as fractal-core's
    /// [`render_rgba`](fractal_core::render_rgba) makes it (supersamples averaged in linear
    /// light).
    ///
    /// # Errors
    /// As [`EscapeKernel::escapes`], and [`Error::Unsupported`] for a colouring the kernel
    /// cannot hold.
    pub fn rgba<F>(
        &self,
        fractal: &F,
        view: &Viewport,
        colouring: &Colouring,
    ) -> Result<RgbaImage, Error>
    where
        F: GpuEscapeTime + ?Sized,
    {
        let mut params = fractal.escape_params()?;
        params.set_view(view, Some(render_iterations(fractal, view)));
        let colour = ColourParams::new(colouring)?;
        let (w, h) = (view.width(), view.height());
        let bytes = self.run(&self.pixels, params, view, w, h, 4, Some(colour))?;
        Ok(RgbaImage::from_rgba8(w, h, bytes)?)
    }

    /// Dispatches `pipeline` over `columns × rows` invocations in row tiles, each writing
    /// `item` bytes per invocation, and returns the output of all of them in row order.
    #[expect(
        clippy::too_many_arguments,
        reason = "one private helper of two entry points"
    )]
    fn run(
        &self,
        pipeline: &wgpu::ComputePipeline,
        params: EscapeParams,
        view: &Viewport,
        columns: u32,
        rows: u32,
        item: u64,
        colour: Option<ColourParams>,
    ) -> Result<Vec<u8>, Error> {
        let gpu = &self.gpu;
        let row_bytes = u64::from(columns) * item;
        let tiles = Tiles::plan(rows, columns, row_bytes, self.tile_bytes, gpu.limits())?;
        let coords = if params.flags & flags::ROTATED == 0 {
            sample_coordinates(view)
        } else {
            vec![0.0]
        };
        let coords = dispatch::input(
            gpu,
            "sample coordinates",
            bytemuck::cast_slice(&coords),
            wgpu::BufferUsages::STORAGE,
        )?;
        let colour = colour
            .map(|c| {
                dispatch::input(
                    gpu,
                    "colour params",
                    bytemuck::bytes_of(&c),
                    wgpu::BufferUsages::UNIFORM,
                )
            })
            .transpose()?;
        let mut inputs = vec![(1, &coords)];
        if let Some(c) = &colour {
            inputs.push((3, c));
        }
        dispatch::Tiled {
            pipeline,
            params,
            inputs: &inputs,
            output_binding: if colour.is_some() { 4 } else { 2 },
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
        )
    }
}
