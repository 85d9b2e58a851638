//! Kaleidoscopic iterated function systems (Knighty, 2010), with the Menger sponge and the
//! Sierpinski tetrahedron as instances.

use glam::{DMat3, DQuat};

use super::{cast3, dot, finite, iteration_count};
use crate::{DistanceBound, DistanceEstimator, Error, Estimate, Real};

/// Largest number of fold planes of a [`Kifs`] (they are stored inline, so the value stays
/// `Copy` and maps onto a fixed-size GPU uniform).
pub const MAX_FOLD_PLANES: usize = 16;

/// Largest scale accepted by [`Kifs::new`].
const MAX_SCALE: f64 = 64.0;

/// Beyond this multiple of the attractor radius the iteration stops early. Large, so that the
/// early value `(|z| − ρ_A) / sᵏ` differs from the full one by a relative `≈ ρ_A / |z| < 10⁻³`
/// (it only saves the remaining iterations of far points and keeps `|z|` from overflowing).
const BAIL_FACTOR: f64 = 1024.0;

/// A fold plane `{p : n̂ · p = d}` of a [`Kifs`], `n̂ = n / |n|`: points with `n̂ · p < d` are
/// reflected in the plane, points with `n̂ · p ≥ d` are kept.
///
/// The fold is `p ← p − (2 (n · p − d |n|) / |n|²) n`, evaluated with the normal as given, so
/// axis and diagonal normals (`[1, 0, 0]`, `[1, −1, 0]`) reflect exactly: `[1, 0, 0]` with
/// `d = 0` is `x ← |x|`, `[1, −1, 0]` swaps `x` and `y` when `x < y`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoldPlane {
    normal: [f64; 3],
    offset: f64,
}

impl FoldPlane {
    /// The plane with normal `normal` (any length but 0) at signed distance `offset` from
    /// the origin along it.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite component, [`Error::OutOfRange`] for the
    /// zero normal.
    pub fn new(normal: [f64; 3], offset: f64) -> Result<Self, Error> {
        finite("normal.x", normal[0])?;
        finite("normal.y", normal[1])?;
        finite("normal.z", normal[2])?;
        let offset = finite("offset", offset)?;
        let n2 = dot(normal, normal);
        if !(n2 > 0.0 && n2.is_finite()) {
            return Err(Error::OutOfRange {
                name: "normal",
                value: n2,
                expected: "a non-zero normal with finite squared length",
            });
        }
        Ok(Self { normal, offset })
    }

    /// The plane through the origin with normal `normal`, for the constant tables below.
    const fn through_origin(normal: [f64; 3]) -> Self {
        Self {
            normal,
            offset: 0.0,
        }
    }

    /// The normal, as given.
    #[must_use]
    pub fn normal(&self) -> [f64; 3] {
        self.normal
    }

    /// The signed distance of the plane from the origin.
    #[must_use]
    pub fn offset(&self) -> f64 {
        self.offset
    }
}

/// The base shape a [`Kifs`] measures the distance to after the last iteration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KifsShape {
    /// The ball of this radius about the origin (`0`: the point itself, Knighty's original
    /// choice). Exact signed distance `|z| − r`.
    Sphere {
        /// The radius, `≥ 0`.
        radius: f64,
    },
    /// The cube `[−h, h]³`. Exact signed distance.
    Cube {
        /// The half side `h`, `> 0`.
        half_size: f64,
    },
    /// The regular tetrahedron with vertices `h (1, 1, 1)`, `h (1, −1, −1)`,
    /// `h (−1, 1, −1)`, `h (−1, −1, 1)`. Signed bound: the largest signed distance to its
    /// four face planes (exact where the nearest point is inside a face).
    Tetrahedron {
        /// The half side `h` of the cube whose alternate corners are the vertices, `> 0`.
        half_size: f64,
    },
}

impl KifsShape {
    /// The radius of the smallest ball about the origin that contains the shape.
    fn circumradius(self) -> f64 {
        match self {
            Self::Sphere { radius } => radius,
            Self::Cube { half_size } | Self::Tetrahedron { half_size } => 3f64.sqrt() * half_size,
        }
    }

    fn validate(self) -> Result<Self, Error> {
        let (name, value, ok) = match self {
            Self::Sphere { radius } => ("radius", radius, radius >= 0.0),
            Self::Cube { half_size } | Self::Tetrahedron { half_size } => {
                ("half_size", half_size, half_size > 0.0)
            }
        };
        finite(name, value)?;
        if !ok {
            return Err(Error::OutOfRange {
                name,
                value,
                expected: "radius >= 0, half_size > 0",
            });
        }
        Ok(self)
    }
}

/// A kaleidoscopic IFS (Knighty, "Kaleidoscopic (escape time) IFS", Fractal Forums, 2010):
/// per iteration, fold by a list of planes, rotate, and scale about a centre.
///
/// # Iteration
///
/// `z₀ = p`; for `k = 0 … N − 1`:
///
/// 1. for each [`FoldPlane`] in order, reflect `z` in it if it lies on the negative side;
/// 2. `z ← R z` for the rotation `R` (skipped when it is the identity);
/// 3. `z ← s z − (s − 1) c` for the scale `s > 1` and centre `c`.
///
/// The estimate is `base(z_N) / s^N` with the signed distance `base` of the [`KifsShape`].
/// If some `|zₖ|` exceeds `1024 ρ_A` the iteration stops with `(|zₖ| − ρ_A) / sᵏ` instead, where
/// `ρ_A = max(r_base, |c| + 2 Σ|dᵢ| · s/(s − 1))` is the radius of a ball that contains every
/// stage of the construction (each fold moves a point's norm by at most `2|dᵢ|`, the scale
/// maps the ball of radius `ρ_A` into itself).
///
/// # Distance estimate (signed, rigorous)
///
/// The folds are continuous piecewise isometries, the rotation is an isometry and the scale
/// stretches by exactly `s`, so `base(z_N) / s^N` is 1-Lipschitz in `p`. A 1-Lipschitz
/// function is, on each side, a lower bound on the distance to its zero level: the value is
/// negative exactly where [`contains`](DistanceEstimator::contains) is true and its absolute
/// value never exceeds the distance to the boundary of that set (up to rounding). The early
/// stop keeps both properties.
///
/// [`Estimate::iterations`] is the number of iterations run; the trap is the smallest `|zₖ|`.
///
/// # Parameters
///
/// | parameter | constraint |
/// |---|---|
/// | fold planes | at most [`MAX_FOLD_PLANES`], see [`FoldPlane::new`] |
/// | scale `s` | finite, `1 < s ≤ 64` (otherwise the maps do not contract) |
/// | centre `c` | finite |
/// | rotation | a finite non-zero `DQuat`, normalised (default identity) |
/// | base shape | see [`KifsShape`] |
/// | iterations `N` | `≥ 1`; clamped to [`MAX_ITERATIONS_LIMIT`](crate::MAX_ITERATIONS_LIMIT) |
///
/// ```
/// use fractal_core::{DistanceBound, DistanceEstimator, Kifs};
/// let s = Kifs::sierpinski_tetrahedron();
/// assert_eq!(DistanceEstimator::<f64>::bound(&s), DistanceBound::Signed);
/// assert!(s.contains([1.0f64, 1.0, 1.0]) && s.distance([1.0f64, 1.0, 1.0]) <= 0.0); // a vertex
/// assert!(!s.contains([0.0f64, 0.0, 0.0])); // the centre is a hole
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kifs {
    planes: [FoldPlane; MAX_FOLD_PLANES],
    count: usize,
    scale: f64,
    centre: [f64; 3],
    rotation: DQuat,
    shape: KifsShape,
    iterations: u32,
    /// `ρ_A`, the radius of a ball that contains every stage.
    attractor_radius: f64,
    /// Per plane: the normal `n`, `2 / |n|²` and `d |n|`.
    folds: [[f64; 5]; MAX_FOLD_PLANES],
    /// The rows of the rotation matrix.
    rows: [[f64; 3]; 3],
    /// `(s − 1) c`.
    shift: [f64; 3],
}

impl Default for Kifs {
    /// The Menger sponge.
    fn default() -> Self {
        Self::menger_sponge()
    }
}

/// The folds of the Menger sponge: `|x|, |y|, |z|`, sort so that `x ≥ y ≥ z`, then reflect
/// in `z = 1/3` (which maps the sub-cube at `(2/3, 2/3, 0)` onto the one at
/// `(2/3, 2/3, 2/3)`).
const MENGER_PLANES: [FoldPlane; 7] = [
    FoldPlane::through_origin([1.0, 0.0, 0.0]),
    FoldPlane::through_origin([0.0, 1.0, 0.0]),
    FoldPlane::through_origin([0.0, 0.0, 1.0]),
    FoldPlane::through_origin([1.0, -1.0, 0.0]),
    FoldPlane::through_origin([1.0, 0.0, -1.0]),
    FoldPlane::through_origin([0.0, 1.0, -1.0]),
    FoldPlane {
        normal: [0.0, 0.0, 1.0],
        offset: 1.0 / 3.0,
    },
];

/// The folds of the Sierpinski tetrahedron: the planes `x + y = 0`, `x + z = 0`,
/// `y + z = 0`, symmetry planes of the tetrahedron that map the other three corner
/// tetrahedra onto the one at `(1, 1, 1)`.
const SIERPINSKI_PLANES: [FoldPlane; 3] = [
    FoldPlane::through_origin([1.0, 1.0, 0.0]),
    FoldPlane::through_origin([1.0, 0.0, 1.0]),
    FoldPlane::through_origin([0.0, 1.0, 1.0]),
];

impl Kifs {
    /// Default iteration count of [`Kifs::menger_sponge`].
    pub const MENGER_ITERATIONS: u32 = 5;
    /// Default iteration count of [`Kifs::sierpinski_tetrahedron`].
    pub const SIERPINSKI_ITERATIONS: u32 = 8;

    /// A KIFS with the given fold planes (applied in order), scale `s`, centre `c` and base
    /// shape, no rotation and 8 iterations.
    ///
    /// # Errors
    /// [`Error::InvalidSize`] for more than [`MAX_FOLD_PLANES`] planes; [`Error::NonFinite`]
    /// for a NaN or infinite parameter; [`Error::OutOfRange`] for `s ≤ 1` (no contraction,
    /// the construction does not converge), `s > 64` or an invalid shape size.
    pub fn new(
        planes: &[FoldPlane],
        scale: f64,
        centre: [f64; 3],
        shape: KifsShape,
    ) -> Result<Self, Error> {
        if planes.len() > MAX_FOLD_PLANES {
            return Err(Error::InvalidSize {
                width: planes.len() as u64,
                height: 1,
                reason: "a KIFS has at most MAX_FOLD_PLANES (16) fold planes",
            });
        }
        let scale = finite("scale", scale)?;
        if !(scale > 1.0 && scale <= MAX_SCALE) {
            return Err(Error::OutOfRange {
                name: "scale",
                value: scale,
                expected: "1 < scale <= 64",
            });
        }
        finite("centre.x", centre[0])?;
        finite("centre.y", centre[1])?;
        finite("centre.z", centre[2])?;
        let shape = shape.validate()?;
        let mut stored = [FoldPlane::through_origin([1.0, 0.0, 0.0]); MAX_FOLD_PLANES];
        stored[..planes.len()].copy_from_slice(planes);
        Ok(Self {
            planes: stored,
            count: planes.len(),
            scale,
            centre,
            rotation: DQuat::IDENTITY,
            shape,
            iterations: 8,
            attractor_radius: 0.0,
            folds: [[0.0; 5]; MAX_FOLD_PLANES],
            rows: [[0.0; 3]; 3],
            shift: [0.0; 3],
        }
        .derive())
    }

    /// The Menger sponge of the cube `[−1, 1]³`: the KIFS with seven fold planes (normals
    /// `x`, `y`, `z` through the origin for `|x|, |y|, |z|`; `x − y`, `x − z`, `y − z` to sort
    /// the coordinates in descending order; `z` at offset `1/3`), scale 3, centre `(1, 1, 1)`,
    /// base [`KifsShape::Cube`] of half side 1, and [`Kifs::MENGER_ITERATIONS`] iterations.
    /// After `N` iterations its zero set is the union of the `20^N` cubes of the `N`-th stage.
    #[must_use]
    pub fn menger_sponge() -> Self {
        Self {
            planes: pad(&MENGER_PLANES),
            count: MENGER_PLANES.len(),
            scale: 3.0,
            centre: [1.0, 1.0, 1.0],
            rotation: DQuat::IDENTITY,
            shape: KifsShape::Cube { half_size: 1.0 },
            iterations: Self::MENGER_ITERATIONS,
            attractor_radius: 0.0,
            folds: [[0.0; 5]; MAX_FOLD_PLANES],
            rows: [[0.0; 3]; 3],
            shift: [0.0; 3],
        }
        .derive()
    }

    /// The Sierpinski tetrahedron with vertices `(1, 1, 1)`, `(1, −1, −1)`, `(−1, 1, −1)`,
    /// `(−1, −1, 1)`: the KIFS with the planes `x + y = 0`, `x + z = 0`, `y + z = 0`, scale
    /// 2, centre `(1, 1, 1)`, base [`KifsShape::Tetrahedron`] of half side 1, and
    /// [`Kifs::SIERPINSKI_ITERATIONS`] iterations. After `N` iterations its zero set is the
    /// union of the `4^N` tetrahedra of the `N`-th stage.
    #[must_use]
    pub fn sierpinski_tetrahedron() -> Self {
        Self {
            planes: pad(&SIERPINSKI_PLANES),
            count: SIERPINSKI_PLANES.len(),
            scale: 2.0,
            centre: [1.0, 1.0, 1.0],
            rotation: DQuat::IDENTITY,
            shape: KifsShape::Tetrahedron { half_size: 1.0 },
            iterations: Self::SIERPINSKI_ITERATIONS,
            attractor_radius: 0.0,
            folds: [[0.0; 5]; MAX_FOLD_PLANES],
            rows: [[0.0; 3]; 3],
            shift: [0.0; 3],
        }
        .derive()
    }

    /// Sets the rotation applied after the folds of each iteration (normalised).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite component, [`Error::OutOfRange`] for the
    /// zero quaternion.
    pub fn with_rotation(self, rotation: DQuat) -> Result<Self, Error> {
        for (name, v) in [
            ("rotation.x", rotation.x),
            ("rotation.y", rotation.y),
            ("rotation.z", rotation.z),
            ("rotation.w", rotation.w),
        ] {
            finite(name, v)?;
        }
        let n = rotation.length();
        if !(n > 0.0 && n.is_finite()) {
            return Err(Error::OutOfRange {
                name: "rotation",
                value: n,
                expected: "a non-zero quaternion",
            });
        }
        Ok(Self {
            rotation: rotation / n,
            ..self
        }
        .derive())
    }

    /// Sets the iteration count `N`.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] when `n` is 0.
    pub fn with_iterations(self, n: u32) -> Result<Self, Error> {
        let iterations = iteration_count(n)?;
        Ok(Self { iterations, ..self })
    }

    /// The fold planes, in the order they are applied.
    #[must_use]
    pub fn planes(&self) -> &[FoldPlane] {
        &self.planes[..self.count]
    }
    /// The scale `s`.
    #[must_use]
    pub fn scale(&self) -> f64 {
        self.scale
    }
    /// The centre `c`.
    #[must_use]
    pub fn centre(&self) -> [f64; 3] {
        self.centre
    }
    /// The rotation (a unit quaternion).
    #[must_use]
    pub fn rotation(&self) -> DQuat {
        self.rotation
    }
    /// The base shape.
    #[must_use]
    pub fn shape(&self) -> KifsShape {
        self.shape
    }
    /// The iteration count `N`.
    #[must_use]
    pub fn iterations(&self) -> u32 {
        self.iterations
    }

    /// The escape radius of the iteration, `1024 ρ` (`ρ` the attractor's bounding radius):
    /// a point folded and scaled beyond it is answered by `(|z| − ρ) / sᵏ` at once.
    #[must_use]
    pub fn bail_radius(&self) -> f64 {
        BAIL_FACTOR * self.attractor_radius
    }

    /// The folds as evaluated: per plane the normal `n`, `2 / |n|²` and `d |n|`.
    #[must_use]
    pub fn fold_constants(&self) -> &[[f64; 5]] {
        &self.folds[..self.count]
    }

    /// The rows of the rotation's matrix.
    #[must_use]
    pub fn rotation_rows(&self) -> [[f64; 3]; 3] {
        self.rows
    }

    /// The shift `(s − 1) c` subtracted after scaling.
    #[must_use]
    pub fn shift(&self) -> [f64; 3] {
        self.shift
    }

    fn derive(mut self) -> Self {
        let s = self.scale;
        let shifts: f64 = self.planes().iter().map(|p| 2.0 * p.offset.abs()).sum();
        let c = dot(self.centre, self.centre).sqrt();
        self.attractor_radius = self.shape.circumradius().max(c + shifts * s / (s - 1.0));
        for (f, p) in self.folds.iter_mut().zip(&self.planes[..self.count]) {
            let n2 = dot(p.normal, p.normal);
            *f = [
                p.normal[0],
                p.normal[1],
                p.normal[2],
                2.0 / n2,
                p.offset * n2.sqrt(),
            ];
        }
        let m = DMat3::from_quat(self.rotation);
        self.rows = [
            m.row(0).to_array(),
            m.row(1).to_array(),
            m.row(2).to_array(),
        ];
        self.shift = self.centre.map(|c| (s - 1.0) * c);
        self
    }

    fn prepared<T: Real>(&self) -> Prepared<T> {
        let mut planes = [[T::zero(); 5]; MAX_FOLD_PLANES];
        for (out, f) in planes.iter_mut().zip(&self.folds[..self.count]) {
            *out = f.map(T::from_f64);
        }
        let bail = T::from_f64(BAIL_FACTOR * self.attractor_radius);
        Prepared {
            planes,
            count: self.count,
            rotate: self.rotation != DQuat::IDENTITY,
            rows: self.rows.map(cast3),
            scale: T::from_f64(self.scale),
            shift: cast3(self.shift),
            shape: match self.shape {
                KifsShape::Sphere { radius } => Shape::Sphere(T::from_f64(radius)),
                KifsShape::Cube { half_size } => Shape::Cube(T::from_f64(half_size)),
                KifsShape::Tetrahedron { half_size } => Shape::Tetrahedron(T::from_f64(half_size)),
            },
            attractor: T::from_f64(self.attractor_radius),
            bail2: bail * bail,
            max: self.iterations,
        }
    }
}

/// Copies a constant plane table into the inline array.
const fn pad<const N: usize>(planes: &[FoldPlane; N]) -> [FoldPlane; MAX_FOLD_PLANES] {
    let mut out = [FoldPlane::through_origin([1.0, 0.0, 0.0]); MAX_FOLD_PLANES];
    let mut i = 0;
    while i < N {
        out[i] = planes[i];
        i += 1;
    }
    out
}

#[derive(Clone, Copy)]
enum Shape<T> {
    Sphere(T),
    Cube(T),
    Tetrahedron(T),
}

impl<T: Real> Shape<T> {
    /// The signed distance (a 1-Lipschitz bound for the tetrahedron).
    #[inline(always)]
    fn distance(self, [x, y, z]: [T; 3]) -> T {
        match self {
            Self::Sphere(r) => (x * x + y * y + z * z).sqrt() - r,
            Self::Cube(h) => {
                let q = [x.abs() - h, y.abs() - h, z.abs() - h];
                let o = [
                    q[0].max(T::zero()),
                    q[1].max(T::zero()),
                    q[2].max(T::zero()),
                ];
                let outside = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]).sqrt();
                let inside = q[0].max(q[1]).max(q[2]).min(T::zero());
                outside + inside
            }
            Self::Tetrahedron(h) => {
                let a = x + y - z;
                let b = x - y + z;
                let c = -x + y + z;
                let d = -x - y - z;
                (a.max(b).max(c).max(d) - h) * T::from_f64(1.0 / 3f64.sqrt())
            }
        }
    }
}

#[derive(Clone, Copy)]
struct Prepared<T: Real> {
    /// Per plane: the normal `n`, `2 / |n|²` and `d |n|`.
    planes: [[T; 5]; MAX_FOLD_PLANES],
    count: usize,
    rotate: bool,
    rows: [[T; 3]; 3],
    scale: T,
    /// `(s − 1) c`.
    shift: [T; 3],
    shape: Shape<T>,
    attractor: T,
    bail2: T,
    max: u32,
}

impl<T: Real> Prepared<T> {
    #[inline(always)]
    #[expect(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "a NaN point must take the early exit and give NaN"
    )]
    fn eval(&self, p: [T; 3]) -> Estimate<T> {
        let mut z = p;
        let mut stretch = T::one();
        let mut trap = dot(p, p);
        for k in 0..self.max {
            let r2 = dot(z, z);
            if r2 < trap {
                trap = r2;
            }
            if !(r2 <= self.bail2) {
                return Estimate {
                    distance: (r2.sqrt() - self.attractor) / stretch,
                    iterations: k,
                    trap: trap.sqrt(),
                };
            }
            for plane in &self.planes[..self.count] {
                let n = [plane[0], plane[1], plane[2]];
                let t = dot(n, z) - plane[4];
                if t < T::zero() {
                    let f = plane[3] * t;
                    z = [z[0] - f * n[0], z[1] - f * n[1], z[2] - f * n[2]];
                }
            }
            if self.rotate {
                z = [
                    dot(self.rows[0], z),
                    dot(self.rows[1], z),
                    dot(self.rows[2], z),
                ];
            }
            z = [
                z[0] * self.scale - self.shift[0],
                z[1] * self.scale - self.shift[1],
                z[2] * self.scale - self.shift[2],
            ];
            stretch = stretch * self.scale;
        }
        let r2 = dot(z, z);
        if r2 < trap {
            trap = r2;
        }
        Estimate {
            distance: self.shape.distance(z) / stretch,
            iterations: self.max,
            trap: trap.sqrt(),
        }
    }
}

impl<T: Real> DistanceEstimator<T> for Kifs {
    #[inline]
    fn distance(&self, p: [T; 3]) -> T {
        self.prepared().eval(p).distance
    }

    #[inline]
    fn estimate(&self, p: [T; 3]) -> Estimate<T> {
        self.prepared().eval(p)
    }

    fn distance_batch(&self, points: &[[T; 3]], out: &mut [T]) -> usize {
        let pp = self.prepared::<T>();
        let n = points.len().min(out.len());
        for (p, o) in points.iter().zip(out.iter_mut()) {
            *o = pp.eval(*p).distance;
        }
        n
    }

    /// Whether the folded, scaled point lies in the base shape: `distance ≤ 0`.
    #[inline]
    fn contains(&self, p: [T; 3]) -> bool {
        self.distance(p) <= T::zero()
    }

    fn bound(&self) -> DistanceBound {
        DistanceBound::Signed
    }

    /// `ρ_A` (see the type docs); for the Menger sponge `√3 + 1`, for the Sierpinski
    /// tetrahedron `√3`.
    fn bounding_radius(&self) -> Option<T> {
        Some(T::from_f64(self.attractor_radius))
    }
}
