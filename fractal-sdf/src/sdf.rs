//! The signed-distance trait, the surface sample, and axis-aligned bounding boxes.

use glam::{Mat3, Vec3};

use crate::value::{LANES, Lanes, V3, Value};

/// The colour of a surface with no colour node above it: a light grey, linear RGB.
pub const DEFAULT_COLOUR: Vec3 = Vec3::splat(0.75);

/// A signed distance field (or a bound on one): negative inside, positive outside, zero on
/// the surface.
///
/// `distance(p) / lipschitz()` is a lower bound on the Euclidean distance from `p` to the
/// surface, on either side, so a sphere tracer (Hart, "Sphere tracing", *The Visual
/// Computer* 12, 1996) may step a ray by it without crossing the surface. An *exact* SDF
/// (a sphere, a box) has Lipschitz constant 1 and `|distance(p)|` equal to the distance; a
/// *bound* (an ellipsoid, a smooth union, a twist) only underestimates it. Each node documents
/// which it is.
///
/// One method is required, [`distance`](Self::distance). The others have default bodies:
/// lanes evaluate point by point, the Lipschitz constant is `1`, the bounds are all of space,
/// the colour is [`DEFAULT_COLOUR`] and there is no analytic gradient. Implementors that
/// override them keep them consistent: `distance_lanes` and `surface(p).distance` give exactly
/// `distance(p)`.
///
/// The nodes of this crate write their distance once, generic over [`Value`], so their point
/// and lane forms agree bit for bit. The trait is object safe, and is implemented for `&S` and
/// `Box<S>` (also `S = dyn Sdf`).
///
/// ```
/// use fractal_sdf::{Sdf, sphere};
/// use glam::Vec3;
///
/// let ball = sphere(1.0);
/// assert_eq!(ball.distance(Vec3::new(3.0, 0.0, 0.0)), 2.0);
/// assert_eq!(ball.distance(Vec3::ZERO), -1.0);
/// assert_eq!(ball.lipschitz(), 1.0);
/// ```
pub trait Sdf {
    /// The signed distance (or bound) at `p`, in the units of `p`.
    fn distance(&self, p: Vec3) -> f32;

    /// [`distance`](Self::distance) at [`LANES`] points at once; lane `i` gives exactly
    /// `distance(p.lane(i))`.
    #[inline]
    fn distance_lanes(&self, p: &V3<Lanes>) -> Lanes {
        Lanes::map_point(*p, |q| self.distance(q))
    }

    /// A Lipschitz constant `L ≥ 1` of [`distance`](Self::distance): `|d(p) − d(q)| ≤ L·|p − q|`.
    /// Ray marchers step by `d / L`.
    #[inline]
    fn lipschitz(&self) -> f32 {
        1.0
    }

    /// A box that holds every point where `distance ≤ 0` (the solid), so a ray that misses
    /// it misses the surface. [`Aabb::EVERYWHERE`] when unknown or unbounded.
    #[inline]
    fn bounds(&self) -> Aabb {
        Aabb::EVERYWHERE
    }

    /// The distance at `p` with the colour of the surface nearest `p`.
    #[inline]
    fn surface(&self, p: Vec3) -> Surface {
        Surface {
            distance: self.distance(p),
            colour: DEFAULT_COLOUR,
        }
    }

    /// The exact gradient of [`distance`](Self::distance) at `p`, where it is cheap to
    /// compute (spheres, planes, boxes and the transforms of them); `None` otherwise, and the
    /// renderers fall back to finite differences.
    #[inline]
    fn gradient(&self, p: Vec3) -> Option<Vec3> {
        let _ = p;
        None
    }
}

/// A distance with the colour of the nearest surface, for shading a hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// The same value as [`Sdf::distance`], bit for bit.
    pub distance: f32,
    /// The diffuse colour, linear RGB in `[0, 1]`.
    pub colour: Vec3,
}

macro_rules! forward_sdf {
    ($($ptr:ty),*) => {$(
        impl<S: Sdf + ?Sized> Sdf for $ptr {
            #[inline]
            fn distance(&self, p: Vec3) -> f32 {
                (**self).distance(p)
            }
            #[inline(always)]
            fn distance_lanes(&self, p: &V3<Lanes>) -> Lanes {
                (**self).distance_lanes(p)
            }
            #[inline]
            fn lipschitz(&self) -> f32 {
                (**self).lipschitz()
            }
            #[inline]
            fn bounds(&self) -> Aabb {
                (**self).bounds()
            }
            #[inline]
            fn surface(&self, p: Vec3) -> Surface {
                (**self).surface(p)
            }
            #[inline]
            fn gradient(&self, p: Vec3) -> Option<Vec3> {
                (**self).gradient(p)
            }
        }
    )*};
}
forward_sdf!(&S, Box<S>);

/// Implements [`Sdf`] for a node with an inherent `fn eval<F: Value>(&self, p: V3<F>) -> F`:
/// `distance` and `distance_lanes` are that one function at `f32` and at [`Lanes`]; the
/// other trait methods follow in the braces.
///
/// ```ignore
/// impl_sdf!(impl[A: Sdf, B: Sdf] Union<A, B> {
///     fn lipschitz(&self) -> f32 { self.a.lipschitz().max(self.b.lipschitz()) }
/// });
/// ```
macro_rules! impl_sdf {
    (impl[$($g:tt)*] $ty:ty { $($rest:tt)* }) => {
        impl<$($g)*> $crate::Sdf for $ty {
            #[inline]
            fn distance(&self, p: ::glam::Vec3) -> f32 {
                self.eval($crate::V3::from(p))
            }
            // Always: a tree of nodes must inline into one function so that it is compiled
            // inside the SIMD dispatch wrapper (measured: 2.3× on a 10-node scene).
            #[inline(always)]
            fn distance_lanes(&self, p: &$crate::V3<$crate::Lanes>) -> $crate::Lanes {
                self.eval(*p)
            }
            $($rest)*
        }
    };
    ($ty:ty { $($rest:tt)* }) => {
        impl_sdf!(impl[] $ty { $($rest)* });
    };
}
pub(crate) use impl_sdf;

/// An axis-aligned box `[min, max]`, the bounding volume of the ray marcher's early out and
/// the region of the meshers.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Aabb {
    /// The lower corner.
    pub min: Vec3,
    /// The upper corner.
    pub max: Vec3,
}

impl Aabb {
    /// All of space.
    pub const EVERYWHERE: Self = Self {
        min: Vec3::NEG_INFINITY,
        max: Vec3::INFINITY,
    };
    /// The empty box (`min > max`): the identity of [`union`](Self::union).
    pub const EMPTY: Self = Self {
        min: Vec3::INFINITY,
        max: Vec3::NEG_INFINITY,
    };

    /// The box with corners `a` and `b` (in any order).
    pub fn new(a: Vec3, b: Vec3) -> Self {
        Self {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// The cube `[−h, h]³`.
    pub fn cube(h: f32) -> Self {
        Self::centred(Vec3::ZERO, Vec3::splat(h))
    }

    /// The box of centre `c` and half-extents `h` (negative half-extents give an empty box).
    pub fn centred(c: Vec3, h: Vec3) -> Self {
        Self {
            min: c - h,
            max: c + h,
        }
    }

    /// Whether the box holds no point.
    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y && self.min.z <= self.max.z)
    }

    /// Whether every coordinate of both corners is finite.
    pub fn is_finite(&self) -> bool {
        self.min.is_finite() && self.max.is_finite()
    }

    /// The centre (meaningful for finite, non-empty boxes).
    pub fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// The edge lengths `max − min`.
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }

    /// The smallest box holding both.
    pub fn union(&self, o: &Self) -> Self {
        Self {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// The overlap of both (possibly empty).
    pub fn intersection(&self, o: &Self) -> Self {
        Self {
            min: self.min.max(o.min),
            max: self.max.min(o.max),
        }
    }

    /// The box grown by `r ≥ 0` on every side (shrunk for negative `r`).
    pub fn expand(&self, r: f32) -> Self {
        if self.is_empty() {
            return *self;
        }
        Self {
            min: self.min - Vec3::splat(r),
            max: self.max + Vec3::splat(r),
        }
    }

    /// Whether `p` lies in the closed box.
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// The Euclidean distance from `p` to the box, `0` inside.
    pub fn distance(&self, p: Vec3) -> f32 {
        let d = (self.min - p).max(p - self.max).max(Vec3::ZERO);
        d.length()
    }

    /// The parameter interval `[t0, t1]` (with `t0 ≥ 0`) over which the ray `o + t·d` lies in
    /// the box, by the slab method; `None` when the ray misses it. `d` need not be normalised.
    pub fn ray(&self, o: Vec3, d: Vec3) -> Option<(f32, f32)> {
        if self.is_empty() {
            return None;
        }
        let mut t0 = 0.0f32;
        let mut t1 = f32::INFINITY;
        for i in 0..3 {
            let (lo, hi, oi, di) = (self.min[i], self.max[i], o[i], d[i]);
            if di == 0.0 {
                if oi < lo || oi > hi {
                    return None;
                }
                continue;
            }
            let inv = 1.0 / di;
            let (a, b) = ((lo - oi) * inv, (hi - oi) * inv);
            let (a, b) = if a <= b { (a, b) } else { (b, a) };
            // NaN (from ∞·0 on an infinite box) leaves the interval as it was.
            if a > t0 {
                t0 = a;
            }
            if b < t1 {
                t1 = b;
            }
            if t0 > t1 {
                return None;
            }
        }
        Some((t0, t1))
    }

    /// The box holding the image of this one under `p ↦ m·p + t` (exact for the corners, so
    /// conservative for rotations). Unbounded boxes stay unbounded.
    pub fn transformed(&self, m: Mat3, t: Vec3) -> Self {
        if self.is_empty() {
            return *self;
        }
        if !self.is_finite() {
            return Self::EVERYWHERE;
        }
        let mut out = Self::EMPTY;
        for i in 0..8 {
            let c = Vec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            );
            let q = m * c + t;
            out = out.union(&Self { min: q, max: q });
        }
        out
    }
}

/// Evaluates `shape` at many points: `out[i]` receives `shape.distance(points[i])`, bit for
/// bit, computed [`LANES`] points at a time with the widest SIMD level this CPU has.
///
/// Works on the first `min(points.len(), out.len())` pairs and returns that count.
///
/// ```
/// use fractal_sdf::{Sdf, distance_batch, sphere};
/// use glam::Vec3;
/// let ball = sphere(1.0);
/// let points: Vec<Vec3> = (0..20).map(|i| Vec3::new(i as f32 * 0.1, 0.0, 0.0)).collect();
/// let mut out = vec![0.0; 20];
/// assert_eq!(distance_batch(&ball, &points, &mut out), 20);
/// for (p, d) in points.iter().zip(&out) {
///     assert_eq!(d.to_bits(), ball.distance(*p).to_bits());
/// }
/// ```
pub fn distance_batch<S: Sdf + ?Sized>(shape: &S, points: &[Vec3], out: &mut [f32]) -> usize {
    distance_batch_at(fractal_core::simd_level(), shape, points, out)
}

/// [`distance_batch`] at a chosen SIMD level (falling back to portable code where the CPU
/// lacks it): every level gives the same bits, which the tests check.
pub fn distance_batch_at<S: Sdf + ?Sized>(
    level: fractal_core::SimdLevel,
    shape: &S,
    points: &[Vec3],
    out: &mut [f32],
) -> usize {
    let n = points.len().min(out.len());
    fractal_core::run_at(
        level,
        BatchTask {
            shape,
            points: &points[..n],
            out: &mut out[..n],
        },
    );
    n
}

struct BatchTask<'a, S: ?Sized> {
    shape: &'a S,
    points: &'a [Vec3],
    out: &'a mut [f32],
}

impl<S: Sdf + ?Sized> fractal_core::LaneTask for BatchTask<'_, S> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        // The points go through small structure-of-arrays buffers a block at a time, and so
        // do the distances:
        // - the copy in is a plain loop that the compiler turns into wide loads and permutes,
        //   and the distance then reads whole lanes (read straight from the `Vec3`s inside a
        //   large tree, the 16 strided reads of each axis were compiled into slow gathers);
        // - the lane loop has one counter and stores only to a local buffer, which cannot
        //   alias the shape, so the compiler may load the shape's parameters (and compute
        //   what depends only on them) once per block rather than once per batch of lanes.
        const BLOCK: usize = 16 * LANES;
        let mut xs = [[0.0f32; LANES]; BLOCK / LANES];
        let mut ys = xs;
        let mut zs = xs;
        let mut ds = xs;
        for (points, out) in self.points.chunks(BLOCK).zip(self.out.chunks_mut(BLOCK)) {
            let (xf, yf, zf) = (
                xs.as_flattened_mut(),
                ys.as_flattened_mut(),
                zs.as_flattened_mut(),
            );
            let axes = xf.iter_mut().zip(yf.iter_mut()).zip(zf.iter_mut());
            for (((x, y), z), p) in axes.zip(points) {
                (*x, *y, *z) = (p.x, p.y, p.z);
            }
            // The lanes past the end repeat the last point, as `V3::gather` pads.
            let n = points.len();
            let used = n.div_ceil(LANES).min(BLOCK / LANES);
            let last = points.last().copied().unwrap_or(Vec3::ZERO);
            xf[n..used * LANES].fill(last.x);
            yf[n..used * LANES].fill(last.y);
            zf[n..used * LANES].fill(last.z);
            let lanes = xs[..used].iter().zip(&ys[..used]).zip(&zs[..used]);
            for (((x, y), z), d) in lanes.zip(&mut ds[..used]) {
                *d = self
                    .shape
                    .distance_lanes(&V3::new(Lanes(*x), Lanes(*y), Lanes(*z)))
                    .0;
            }
            out.copy_from_slice(&ds.as_flattened()[..n]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batches_of_every_length_give_the_point_bits() {
        use crate::{SdfExt, cuboid, sphere, torus};
        let shape = sphere(0.4)
            .translate(Vec3::new(0.2, -0.1, 0.3))
            .smooth_union(cuboid(Vec3::new(0.3, 0.2, 0.5)), 0.05)
            .smooth_union(torus(0.5, 0.1).translate(Vec3::Y * 0.2), 0.025);
        // Around the lane width (16 points) and the batch loop's block (256 points), with NaN
        // and infinite coordinates among the points.
        let points: Vec<Vec3> = (0..600)
            .map(|i| match i {
                100 => Vec3::splat(f32::NAN),
                300 => Vec3::new(f32::INFINITY, 0.0, -0.0),
                _ => {
                    let t = i as f32 * 0.618_034;
                    Vec3::new(t.sin(), (1.7 * t).cos(), (0.3 * t).fract() * 2.0 - 1.0)
                }
            })
            .collect();
        let want: Vec<u32> = points
            .iter()
            .map(|&p| shape.distance(p).to_bits())
            .collect();
        for n in [0, 1, 15, 16, 17, 255, 256, 257, 271, 272, 513, 600] {
            for level in fractal_core::available_levels() {
                // A longer output keeps what it held past the points.
                let mut out = vec![7.0f32; n + 5];
                assert_eq!(distance_batch_at(level, &shape, &points[..n], &mut out), n);
                let got: Vec<u32> = out[..n].iter().map(|d| d.to_bits()).collect();
                assert_eq!(got, want[..n], "{n} points at {level:?}");
                assert!(out[n..].iter().all(|&d| d == 7.0), "{n} at {level:?}");
                // A shorter output bounds the count.
                let mut short = vec![0.0f32; n / 2];
                assert_eq!(
                    distance_batch_at(level, &shape, &points[..n], &mut short),
                    n / 2
                );
                let got: Vec<u32> = short.iter().map(|d| d.to_bits()).collect();
                assert_eq!(got, want[..n / 2], "{n} points, half the output");
            }
        }
    }

    #[test]
    fn ray_box_intervals() {
        let b = Aabb::cube(1.0);
        let (t0, t1) = b.ray(Vec3::new(-3.0, 0.0, 0.0), Vec3::X).unwrap();
        assert_eq!((t0, t1), (2.0, 4.0));
        assert!(b.ray(Vec3::new(-3.0, 2.0, 0.0), Vec3::X).is_none());
        assert!(b.ray(Vec3::new(3.0, 0.0, 0.0), Vec3::X).is_none());
        // From inside: starts at 0.
        assert_eq!(b.ray(Vec3::ZERO, Vec3::Y), Some((0.0, 1.0)));
        // All of space holds every ray.
        assert_eq!(
            Aabb::EVERYWHERE.ray(Vec3::ZERO, Vec3::Z),
            Some((0.0, f32::INFINITY))
        );
        assert!(Aabb::EMPTY.ray(Vec3::ZERO, Vec3::Z).is_none());
    }

    #[test]
    fn box_algebra() {
        let a = Aabb::cube(1.0);
        let b = Aabb::centred(Vec3::X * 2.0, Vec3::splat(0.5));
        assert_eq!(a.union(&b).max, Vec3::new(2.5, 1.0, 1.0));
        assert!(a.intersection(&b).is_empty());
        assert_eq!(Aabb::EMPTY.union(&a), a);
        assert_eq!(a.distance(Vec3::new(4.0, 5.0, 0.0)), 5.0);
        assert_eq!(a.distance(Vec3::ZERO), 0.0);
        let r = a.transformed(Mat3::from_rotation_z(core::f32::consts::FRAC_PI_4), Vec3::Z);
        assert!((r.max.x - 2f32.sqrt()).abs() < 1e-6);
        assert_eq!(r.max.z, 2.0);
        assert!(
            Aabb::EVERYWHERE
                .transformed(Mat3::IDENTITY, Vec3::ONE)
                .min
                .x
                .is_infinite()
        );
    }
}
