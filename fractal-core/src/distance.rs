//! The distance-estimator trait: a point of space in, a lower bound on its distance to a
//! surface out.
//!
//! [`DistanceEstimator`] is the one interface between the shapes of fractal-core (the
//! distance-estimated 3D fractals of [`crate::Mandelbulb`], [`crate::Mandelbox`],
//! [`crate::QuaternionJulia`] and [`crate::Kifs`]) and the code that renders or combines
//! them: a sphere tracer (Hart, "Sphere tracing: a geometric method for the antialiased ray
//! tracing of implicit surfaces", *The Visual Computer* 12, 1996) may step a ray forward by
//! the returned value without crossing the surface, a mesher may use its sign, and a CSG
//! layer may take minima and maxima of several of them.
//!
//! # Points are `[T; 3]`
//!
//! Points are plain arrays `[x, y, z]` rather than glam vectors: the trait is generic over
//! [`Real`] (`f32` and `f64`), and glam has no generic vector type (`Vec3` and `DVec3` are
//! unrelated types), so an array is the only type that is the same for both precisions. It is
//! also `Copy`, has no alignment padding (`glam::Vec3A` has), and is the layout a GPU storage
//! buffer of `vec3` reads. Converting is free: `v.to_array()` and `Vec3::from_array(a)` /
//! `DVec3::from(a)`.
//!
//! ```
//! use fractal_core::{DistanceEstimator, Kifs};
//! use glam::DVec3;
//! let sponge = Kifs::menger_sponge();
//! let p = DVec3::new(3.0, 3.0, 0.0);
//! // Outside the cube [-1, 1]³, beside one of its edges: the distance to that edge.
//! let d = sponge.distance(p.to_array());
//! assert!((d - 8f64.sqrt()).abs() < 1e-12);
//! ```

use crate::Real;

/// What the value of a [`DistanceEstimator`] means on each side of the surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DistanceBound {
    /// Negative exactly where [`DistanceEstimator::contains`] is true, positive outside, and
    /// the absolute value is a lower bound on the distance to the boundary from either side:
    /// safe for sphere tracing from inside and for CSG intersection and difference.
    Signed,
    /// A lower bound on the distance outside; `0` at points the membership test counts as
    /// inside. Nothing is known about the distance to the boundary from inside.
    Exterior,
}

/// A distance estimate with the orbit data that colouring needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate<T> {
    /// The same value as [`DistanceEstimator::distance`], bit for bit.
    pub distance: T,
    /// How many iterations the fractal ran before its orbit escaped (or the full count), for
    /// colouring by escape time. `0` for shapes without an orbit.
    pub iterations: u32,
    /// The orbit trap: the smallest `|z|` over the orbit, the start point included, unless the
    /// implementor documents another trap. Shapes without an orbit report the distance.
    pub trap: T,
}

/// A shape given by a distance estimate: for every point `p`, [`distance`](Self::distance)
/// returns a value `d` with `d ≤` the Euclidean distance from `p` to the surface (for
/// [`DistanceBound::Exterior`] shapes: only where `p` is outside), so that a ray may advance
/// by `d` without passing through the surface.
///
/// One method is required, [`distance`](Self::distance). The others have default bodies:
/// [`estimate`](Self::estimate) adds colouring data (no orbit: iteration count 0, trap = the
/// distance), [`distance_batch`](Self::distance_batch) evaluates point by point,
/// [`contains`](Self::contains) is `distance ≤ 0`, [`bound`](Self::bound) is the conservative
/// [`DistanceBound::Exterior`] and [`bounding_radius`](Self::bounding_radius) is unknown.
/// Implementors that override them must keep them consistent: `estimate(p).distance` and
/// `distance_batch` give exactly `distance(p)`.
///
/// The trait is implemented for `&D` and `Box<D>` (also `D = dyn DistanceEstimator<T>`), so
/// trait objects are opt-in; the fractals of this crate are plain `Copy` values whose
/// evaluation allocates nothing.
///
/// ```
/// use fractal_core::{DistanceBound, DistanceEstimator};
///
/// /// The unit sphere, an exact signed distance.
/// struct Ball;
/// impl DistanceEstimator<f64> for Ball {
///     fn distance(&self, [x, y, z]: [f64; 3]) -> f64 {
///         (x * x + y * y + z * z).sqrt() - 1.0
///     }
///     fn bound(&self) -> DistanceBound {
///         DistanceBound::Signed
///     }
/// }
///
/// let points = [[2.0, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, -3.0]];
/// let mut out = [f64::NAN; 2];
/// assert_eq!(Ball.distance_batch(&points, &mut out), 2); // pairs up to the shorter slice
/// assert_eq!(out, [1.0, -0.5]);
/// assert!(Ball.contains([0.0, 0.5, 0.0]));
/// let boxed: Box<dyn DistanceEstimator<f64>> = Box::new(Ball);
/// assert_eq!(boxed.estimate([0.0, 0.0, -3.0]).distance, 2.0);
/// ```
pub trait DistanceEstimator<T: Real> {
    /// A lower bound on the distance from `p` to the surface (see the trait docs and
    /// [`bound`](Self::bound) for the sign convention), in the units of `p`.
    fn distance(&self, p: [T; 3]) -> T;

    /// The distance of [`distance`](Self::distance) with the iteration count and orbit trap
    /// at `p`, for colouring a surface point.
    fn estimate(&self, p: [T; 3]) -> Estimate<T> {
        let distance = self.distance(p);
        Estimate {
            distance,
            iterations: 0,
            trap: distance,
        }
    }

    /// Evaluates many points: `out[i]` receives `distance(points[i])`, bit for bit.
    ///
    /// Works on the first `min(points.len(), out.len())` pairs and returns that count; the
    /// rest of `out` is left untouched (as [`EscapeTime::escape_batch`](crate::EscapeTime::escape_batch)
    /// does).
    fn distance_batch(&self, points: &[[T; 3]], out: &mut [T]) -> usize {
        let n = points.len().min(out.len());
        for (p, o) in points.iter().zip(out.iter_mut()) {
            *o = self.distance(*p);
        }
        n
    }

    /// Whether `p` belongs to the shape: the membership test the estimate is a bound for
    /// (for escape-time fractals, "did not escape within the iteration count").
    fn contains(&self, p: [T; 3]) -> bool {
        self.distance(p) <= T::zero()
    }

    /// Whether the value is a signed bound or only an exterior one.
    fn bound(&self) -> DistanceBound {
        DistanceBound::Exterior
    }

    /// The radius of a sphere about the origin outside which [`contains`](Self::contains) is
    /// false everywhere, if one is known: a ray tracer may clip rays to it first.
    fn bounding_radius(&self) -> Option<T> {
        None
    }
}

macro_rules! forward_distance_estimator {
    ($($ptr:ty),*) => {$(
        impl<T: Real, D: DistanceEstimator<T> + ?Sized> DistanceEstimator<T> for $ptr {
            #[inline]
            fn distance(&self, p: [T; 3]) -> T {
                (**self).distance(p)
            }
            #[inline]
            fn estimate(&self, p: [T; 3]) -> Estimate<T> {
                (**self).estimate(p)
            }
            fn distance_batch(&self, points: &[[T; 3]], out: &mut [T]) -> usize {
                (**self).distance_batch(points, out)
            }
            #[inline]
            fn contains(&self, p: [T; 3]) -> bool {
                (**self).contains(p)
            }
            fn bound(&self) -> DistanceBound {
                (**self).bound()
            }
            fn bounding_radius(&self) -> Option<T> {
                (**self).bounding_radius()
            }
        }
    )*};
}
forward_distance_estimator!(&D, Box<D>);
