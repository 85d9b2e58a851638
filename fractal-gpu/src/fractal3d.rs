//! Distance-estimated 3D fractals on the GPU: fractal-core's quaternion Julia sets,
//! Mandelbulb, Mandelbox and kaleidoscopic IFS (the Menger sponge, the Sierpinski
//! tetrahedron) through [`wgsl::FRACTAL3D`](crate::wgsl::FRACTAL3D).

use bytemuck::{Pod, Zeroable};
use fractal_core::{
    DistanceEstimator, JuliaPower, Kifs, KifsShape, MAX_FOLD_PLANES, Mandelbox, Mandelbulb,
    QuaternionJulia,
};

use crate::tile::Tiles;
use crate::{Error, GpuContext, dispatch};

/// Most points one grid may have (2²⁷, half a gigabyte of distances); checked before
/// anything is allocated.
pub const MAX_GRID_POINTS: u64 = 1 << 27;

/// The kernel's estimator numbers (`Fractal3dParams::kind`).
pub mod kind {
    /// [`QuaternionJulia`](fractal_core::QuaternionJulia).
    pub const QUATERNION_JULIA: u32 = 0;
    /// [`Mandelbulb`](fractal_core::Mandelbulb).
    pub const MANDELBULB: u32 = 1;
    /// [`Mandelbox`](fractal_core::Mandelbox).
    pub const MANDELBOX: u32 = 2;
    /// [`Kifs`](fractal_core::Kifs).
    pub const KIFS: u32 = 3;
}

/// The 3D fractal kernel's parameters (WGSL `Fractal3dParams`, binding 0). The fields a kind
/// does not use are zero; the WGSL source says which kind reads which.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct Fractal3dParams {
    /// The estimator (a [`fractal3d_kind`](crate::fractal3d_kind) constant).
    pub kind: u32,
    /// The iteration limit.
    pub iterations: u32,
    /// Flag bits: `1` the cubic quaternion Julia set, `2` the strict Mandelbulb, `4` a
    /// rotated KIFS.
    pub flags: u32,
    /// KIFS: the number of fold planes.
    pub plane_count: u32,
    /// Quaternion Julia: `c = (r, i, j, k)`.
    pub c: [f32; 4],
    /// KIFS: the shift `(s − 1)·c` subtracted after scaling, in `xyz`.
    pub shift: [f32; 4],
    /// The escape-time estimators: the escape radius squared, `R²`.
    pub r2: f32,
    /// The early-out radius squared.
    pub early2: f32,
    /// The bounding radius `ρ`.
    pub rho: f32,
    /// The level term's factor: `ln R²` (Julia), `ln R` (Mandelbulb), `R` (Mandelbox).
    pub level: f32,
    /// `ln d` (Julia), `ln n` (Mandelbulb), `ln |s|` (Mandelbox).
    pub ln_degree: f32,
    /// `n` (Mandelbulb) or `s` (Mandelbox).
    pub power: f32,
    /// `n − 1` (Mandelbulb) or `|s|` (Mandelbox).
    pub power_minus_one: f32,
    /// Quaternion Julia: the 4D slice `w`.
    pub slice: f32,
    /// Mandelbox: the box-fold limit.
    pub limit: f32,
    /// Mandelbox: `r_min²`.
    pub min2: f32,
    /// Mandelbox: `r_fix²`.
    pub fix2: f32,
    /// Mandelbox: `r_fix² / r_min²`.
    pub k_min: f32,
    /// Mandelbox: the negative-scale safety factor.
    pub safety: f32,
    /// KIFS: the scale `s`.
    pub scale: f32,
    /// KIFS: the attractor radius.
    pub attractor: f32,
    /// KIFS: the bail radius squared.
    pub bail2: f32,
    /// KIFS: the base shape.
    pub shape: u32,
    /// KIFS: the base shape's size.
    pub shape_size: f32,
    /// Padding to the WGSL layout; zero.
    pub _pad0: u32,
    /// Padding to the WGSL layout; zero.
    pub _pad1: u32,
    /// KIFS: the rotation's rows, in `xyz`.
    pub rows: [[f32; 4]; 3],
    /// KIFS: per fold plane, the normal in `xyz` and `2 / |n|²` in `w`.
    pub planes: [[f32; 4]; MAX_FOLD_PLANES],
    /// KIFS: per fold plane `d·|n|`, four to a vector.
    pub offsets: [[f32; 4]; MAX_FOLD_PLANES / 4],
    /// The grid: points along x.
    pub nx: u32,
    /// The grid: points along y.
    pub ny: u32,
    /// The grid: points along z.
    pub nz: u32,
    /// The first z-slice of this dispatch.
    pub z_start: u32,
    /// The z-slices of this dispatch.
    pub z_count: u32,
    /// Padding to the WGSL layout; zero.
    pub _pad2: u32,
    /// Padding to the WGSL layout; zero.
    pub _pad3: u32,
    /// Padding to the WGSL layout; zero.
    pub _pad4: u32,
}

const FLAG_CUBE: u32 = 1;
const FLAG_STRICT: u32 = 2;
const FLAG_ROTATE: u32 = 4;

mod sealed {
    pub trait Sealed {}
}

/// A distance estimator of fractal-core that the GPU kernel mirrors: [`QuaternionJulia`],
/// [`Mandelbulb`], [`Mandelbox`] and [`Kifs`].
pub trait GpuDistanceEstimator: DistanceEstimator<f32> + sealed::Sealed {
    /// The kernel parameters of this estimator; the grid fields are zero.
    ///
    /// # Errors
    /// None for fractal-core's estimators at present (they are validated when built).
    fn fractal3d_params(&self) -> Result<Fractal3dParams, Error>;
}

/// The constants every escape-time estimator rounds the same way as its `prepared()`: the
/// escape radius `R` and the early-out radius `E` rounded to f32, then `R·R` and `E·E` in f32;
/// the bounding radius `ρ` rounded.
fn escape_radii<F: DistanceEstimator<f32>>(
    p: &mut Fractal3dParams,
    f: &F,
    escape: f64,
    early_out: f64,
) {
    let r = escape as f32;
    let e = early_out as f32;
    p.r2 = r * r;
    p.early2 = e * e;
    p.rho = f.bounding_radius().unwrap_or(0.0);
}

impl sealed::Sealed for QuaternionJulia {}
impl GpuDistanceEstimator for QuaternionJulia {
    fn fractal3d_params(&self) -> Result<Fractal3dParams, Error> {
        let mut p = Fractal3dParams::zeroed();
        p.kind = kind::QUATERNION_JULIA;
        p.iterations = self.iterations();
        let c = self.c();
        p.c = [c.r as f32, c.i as f32, c.j as f32, c.k as f32];
        p.slice = self.slice() as f32;
        escape_radii(&mut p, self, self.escape_radius(), self.early_out_radius());
        p.level = (self.escape_radius() * self.escape_radius()).ln() as f32;
        p.ln_degree = f64::from(self.power().degree()).ln() as f32;
        if self.power() == JuliaPower::Cube {
            p.flags |= FLAG_CUBE;
        }
        Ok(p)
    }
}

impl sealed::Sealed for Mandelbulb {}
impl GpuDistanceEstimator for Mandelbulb {
    fn fractal3d_params(&self) -> Result<Fractal3dParams, Error> {
        let mut p = Fractal3dParams::zeroed();
        p.kind = kind::MANDELBULB;
        p.iterations = self.iterations();
        escape_radii(&mut p, self, self.bailout(), self.early_out_radius());
        p.power = self.power() as f32;
        p.power_minus_one = (self.power() - 1.0) as f32;
        p.level = self.bailout().ln() as f32;
        p.ln_degree = self.power().ln() as f32;
        if self.strict_derivative() {
            p.flags |= FLAG_STRICT;
        }
        Ok(p)
    }
}

impl sealed::Sealed for Mandelbox {}
impl GpuDistanceEstimator for Mandelbox {
    fn fractal3d_params(&self) -> Result<Fractal3dParams, Error> {
        let mut p = Fractal3dParams::zeroed();
        p.kind = kind::MANDELBOX;
        p.iterations = self.iterations();
        escape_radii(&mut p, self, self.bailout(), self.early_out_radius());
        let s = self.scale();
        let min2 = self.min_radius() * self.min_radius();
        let fix2 = self.fixed_radius() * self.fixed_radius();
        p.power = s as f32;
        p.power_minus_one = s.abs() as f32;
        p.limit = self.fold_limit() as f32;
        p.min2 = min2 as f32;
        p.fix2 = fix2 as f32;
        p.k_min = (fix2 / min2) as f32;
        p.level = self.bailout() as f32;
        p.ln_degree = s.abs().ln() as f32;
        p.safety = if s < 0.0 {
            fractal_core::NEGATIVE_SCALE_SAFETY as f32
        } else {
            1.0
        };
        Ok(p)
    }
}

impl sealed::Sealed for Kifs {}
impl GpuDistanceEstimator for Kifs {
    fn fractal3d_params(&self) -> Result<Fractal3dParams, Error> {
        let mut p = Fractal3dParams::zeroed();
        p.kind = kind::KIFS;
        p.iterations = self.iterations();
        let folds = self.fold_constants();
        p.plane_count = folds.len() as u32;
        for (i, f) in folds.iter().enumerate() {
            p.planes[i] = [f[0] as f32, f[1] as f32, f[2] as f32, f[3] as f32];
            p.offsets[i / 4][i % 4] = f[4] as f32;
        }
        if self.rotation() != glam::DQuat::IDENTITY {
            p.flags |= FLAG_ROTATE;
        }
        for (row, r) in p.rows.iter_mut().zip(self.rotation_rows()) {
            *row = [r[0] as f32, r[1] as f32, r[2] as f32, 0.0];
        }
        let shift = self.shift();
        p.shift = [shift[0] as f32, shift[1] as f32, shift[2] as f32, 0.0];
        p.scale = self.scale() as f32;
        p.attractor = DistanceEstimator::<f32>::bounding_radius(self).unwrap_or(0.0);
        let bail = self.bail_radius() as f32;
        p.bail2 = bail * bail;
        (p.shape, p.shape_size) = match self.shape() {
            KifsShape::Sphere { radius } => (0, radius as f32),
            KifsShape::Cube { half_size } => (1, half_size as f32),
            KifsShape::Tetrahedron { half_size } => (2, half_size as f32),
        };
        Ok(p)
    }
}

/// A regular grid of points: `origin + (i, j, k) · spacing` for `i < dims[0]`, `j < dims[1]`,
/// `k < dims[2]`, computed in f64 and rounded to f32 (x fastest in outputs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid3 {
    /// The first point.
    pub origin: [f64; 3],
    /// The step along each axis.
    pub spacing: [f64; 3],
    /// Points along each axis.
    pub dims: [u32; 3],
}

impl Grid3 {
    /// The grid of `n × n × n` points spanning the cube `[lo, hi]³` (corners included).
    pub fn cube(lo: f64, hi: f64, n: u32) -> Self {
        let step = if n > 1 {
            (hi - lo) / f64::from(n - 1)
        } else {
            0.0
        };
        Self {
            origin: [lo; 3],
            spacing: [step; 3],
            dims: [n; 3],
        }
    }

    /// The number of points (saturating at `u64::MAX`).
    pub fn len(&self) -> u64 {
        self.dims
            .iter()
            .fold(1u64, |n, &d| n.saturating_mul(u64::from(d)))
    }

    /// Whether the grid has no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Coordinate `i` along `axis`, rounded to f32.
    pub fn coordinate(&self, axis: usize, i: u32) -> f32 {
        (self.origin[axis] + f64::from(i) * self.spacing[axis]) as f32
    }

    /// The point `(i, j, k)`, rounded to f32.
    pub fn point(&self, i: u32, j: u32, k: u32) -> [f32; 3] {
        [
            self.coordinate(0, i),
            self.coordinate(1, j),
            self.coordinate(2, k),
        ]
    }

    /// Every point in output order (x fastest), for evaluating the grid on the CPU.
    pub fn points(&self) -> Vec<[f32; 3]> {
        let [nx, ny, nz] = self.dims;
        let mut out = Vec::with_capacity(usize::try_from(self.len()).unwrap_or(0));
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    out.push(self.point(i, j, k));
                }
            }
        }
        out
    }

    /// The checks every grid kernel makes before allocating: a finite origin and spacing,
    /// at most `limit` points (`what` names them in the error), and coordinates that stay
    /// finite once rounded to f32.
    fn check(&self, what: &'static str, limit: u64) -> Result<(), Error> {
        if !self
            .origin
            .iter()
            .chain(&self.spacing)
            .all(|v| v.is_finite())
        {
            return Err(Error::Unsupported(format!(
                "a grid with a non-finite origin or spacing ({self:?})"
            )));
        }
        let n = self.len();
        if n > limit {
            return Err(Error::LimitExceeded {
                what,
                requested: n,
                limit,
            });
        }
        if n > 0 {
            for axis in 0..3 {
                let ends = [
                    self.coordinate(axis, 0),
                    self.coordinate(axis, self.dims[axis] - 1),
                ];
                if !ends.iter().all(|c| c.is_finite()) {
                    return Err(Error::Unsupported(format!(
                        "a grid whose coordinates are not finite in f32 ({self:?})"
                    )));
                }
            }
        }
        Ok(())
    }

    /// The kernel's coordinate table: the x, then y, then z coordinates.
    fn coordinates(&self) -> Vec<f32> {
        let mut out = Vec::new();
        for axis in 0..3 {
            out.extend((0..self.dims[axis]).map(|i| self.coordinate(axis, i)));
        }
        out
    }

    /// One `f32` per point of the grid (x fastest) from a grid kernel: `pipeline` reads
    /// `params` (with the grid's sizes and each tile's slices set) at binding 0 and the
    /// coordinate table at binding 2, and writes binding 1, one invocation per point, in
    /// 8 × 8 workgroups over x and y and one per z-slice. The checks of both grid kernels
    /// (the 3D fractals' and the compiled scenes'): [`check`](Self::check) with `what` and
    /// `limit`, then the slices planned into tiles of at most `tile_bytes` (at least one
    /// slice), within the dispatch and storage limits, all before anything is allocated.
    ///
    /// # Errors
    /// Those of the check; [`Error::LimitExceeded`] for a slice wider than a dispatch or
    /// larger than a storage buffer, or a coordinate table larger than one; [`Error::Gpu`],
    /// [`Error::DeviceLost`] and [`Error::ReadBack`] from the device.
    pub(crate) fn evaluate<P: GridParams>(
        &self,
        gpu: &GpuContext,
        pipeline: &wgpu::ComputePipeline,
        mut params: P,
        (what, limit): (&'static str, u64),
        tile_bytes: u64,
    ) -> Result<Vec<f32>, Error> {
        self.check(what, limit)?;
        if self.is_empty() {
            return Ok(Vec::new());
        }
        let limits = gpu.limits();
        let [nx, ny, nz] = self.dims;
        let max_groups = limits.max_compute_workgroups_per_dimension;
        if ny.div_ceil(crate::tile::WORKGROUP) > max_groups {
            return Err(Error::LimitExceeded {
                what: "workgroups along a slice's y",
                requested: u64::from(ny.div_ceil(crate::tile::WORKGROUP)),
                limit: u64::from(max_groups),
            });
        }
        let slice_bytes = u64::from(nx) * u64::from(ny) * 4;
        let planned = Tiles::plan(nz, nx, slice_bytes, tile_bytes.max(slice_bytes), limits)?;
        // The z dimension of a dispatch counts slices, one workgroup each.
        let tiles = Tiles {
            rows: nz,
            per_tile: planned.per_tile.min(max_groups).max(1),
        };
        let binding = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        let table_bytes = (u64::from(nx) + u64::from(ny) + u64::from(nz)) * 4;
        if table_bytes > binding {
            return Err(Error::LimitExceeded {
                what: "bytes of grid coordinates",
                requested: table_bytes,
                limit: binding,
            });
        }
        let coords = dispatch::input(
            gpu,
            "grid coordinates",
            bytemuck::cast_slice(&self.coordinates()),
            wgpu::BufferUsages::STORAGE,
        )?;
        params.set_grid(self.dims);
        let bytes = dispatch::Tiled {
            pipeline,
            params,
            inputs: &[(2, &coords)],
            output_binding: 1,
            tiles,
            row_bytes: slice_bytes,
        }
        .run(
            gpu,
            P::set_slices,
            |_, _, _| {},
            |count| {
                let (x, y) = Tiles::groups(nx, ny);
                (x, y, count)
            },
        )?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }
}

/// The uniform of a grid kernel ([`Grid3::evaluate`]): the grid's sizes and the slices of
/// one dispatch.
pub(crate) trait GridParams: Pod {
    /// Sets the points along x, y and z.
    fn set_grid(&mut self, dims: [u32; 3]);
    /// Sets the first z-slice of a dispatch and the slices in it.
    fn set_slices(&mut self, start: u32, count: u32);
}

/// [`GridParams`] for uniforms with the fields `nx`, `ny`, `nz`, `z_start` and `z_count`.
macro_rules! grid_params {
    ($($ty:ty),*) => {$(
        impl GridParams for $ty {
            fn set_grid(&mut self, [nx, ny, nz]: [u32; 3]) {
                (self.nx, self.ny, self.nz) = (nx, ny, nz);
            }
            fn set_slices(&mut self, start: u32, count: u32) {
                (self.z_start, self.z_count) = (start, count);
            }
        }
    )*};
}
grid_params!(Fractal3dParams, crate::layout::SdfGridParams);

/// The 3D fractal kernel, compiled once for a context.
///
/// ```no_run
/// use fractal_core::Mandelbulb;
/// use fractal_gpu::{Fractal3dKernel, GpuContext, Grid3};
/// let kernel = Fractal3dKernel::new(&GpuContext::shared()?)?;
/// let d = kernel.distances(&Mandelbulb::default(), &Grid3::cube(-1.5, 1.5, 64))?;
/// assert_eq!(d.len(), 64 * 64 * 64);
/// # Ok::<(), fractal_gpu::Error>(())
/// ```
#[derive(Debug)]
pub struct Fractal3dKernel {
    gpu: GpuContext,
    pipeline: wgpu::ComputePipeline,
    tile_bytes: u64,
}

impl Fractal3dKernel {
    /// Compiles [`wgsl::FRACTAL3D`](crate::wgsl::FRACTAL3D) for `gpu`.
    ///
    /// # Errors
    /// [`Error::Gpu`] when the driver rejects the shader, [`Error::DeviceLost`].
    pub fn new(gpu: &GpuContext) -> Result<Self, Error> {
        let [pipeline] = dispatch::compile(
            gpu,
            "fractal-gpu fractal3d",
            crate::wgsl::FRACTAL3D,
            ["fractal3d_grid"],
        )?;
        Ok(Self {
            gpu: gpu.clone(),
            pipeline,
            tile_bytes: crate::DEFAULT_TILE_BYTES,
        })
    }

    /// The same kernel with at most `bytes` of output per dispatch (at least one z-slice);
    /// the results do not depend on it.
    pub fn with_tile_bytes(mut self, bytes: u64) -> Self {
        self.tile_bytes = bytes.max(1);
        self
    }

    /// The estimator's distances at every point of `grid` (x fastest), as fractal-core's
    /// `DistanceEstimator::<f32>::distance_batch` computes them at [`Grid3::points`].
    ///
    /// # Errors
    /// [`Error::LimitExceeded`] for more than [`MAX_GRID_POINTS`] points, slices wider than a
    /// dispatch or larger than a storage buffer (all before allocating);
    /// [`Error::Unsupported`] for a grid whose origin, spacing or coordinates in f32 are not
    /// finite; [`Error::Gpu`], [`Error::DeviceLost`], [`Error::ReadBack`] from the device.
    pub fn distances<F>(&self, fractal: &F, grid: &Grid3) -> Result<Vec<f32>, Error>
    where
        F: GpuDistanceEstimator + ?Sized,
    {
        grid.evaluate(
            &self.gpu,
            &self.pipeline,
            fractal.fractal3d_params()?,
            ("grid points", MAX_GRID_POINTS),
            self.tile_bytes,
        )
    }
}
