//! Distance-estimated 3D fractals: quaternion Julia sets, the Mandelbulb, the Mandelbox and
//! kaleidoscopic IFS (of which the Menger sponge and the Sierpinski tetrahedron are
//! instances). Each implements [`crate::DistanceEstimator`] for `f32` and `f64`.
//!
//! Every type here is plain `Copy` data built by validating constructors; evaluation is a
//! pure function of the parameters and the point, allocates nothing and calls no trait
//! object. The `f32` and `f64` paths are the same generic code, so they perform the same
//! operations in the same order (the order a WGSL mirror follows), without fused
//! multiply-add.
//!
//! # What the values mean
//!
//! | type | membership ([`contains`](crate::DistanceEstimator::contains)) | estimate | sign |
//! |---|---|---|---|
//! | [`QuaternionJulia`] | orbit of `q ↦ q² + c` (or `q³ + c`) stays within the escape radius `R` for `N` steps | `½ |q| (ln|q| − d^{n−N} ln R) / |q'|` | exterior |
//! | [`Mandelbulb`] | orbit of `z ↦ zⁿ + p` (triplex power) stays within the bailout `R` | `½ r (ln r − n^{k−N} ln R) / dr` | exterior |
//! | [`Mandelbox`] | orbit of box fold, sphere fold, `s z + p` stays within the bailout `R` | `(r − |s|^{k−N} R) / |dr|` | exterior |
//! | [`Kifs`] | the folded, scaled point lies in the base shape after the iteration count | `base(zₙ) / sⁿ` | signed |
//!
//! The three escape-time estimates are the standard potential-based ones: for complex
//! Julia sets the Koebe ¼ theorem makes `½ |z| ln|z| / |z'|` a lower bound on the distance
//! near the set (Milnor 1989; Hart, Sandin and Kauffman, "Ray tracing deterministic 3-D
//! fractals", SIGGRAPH 1989, use it for quaternions), but for quaternions, the triplex
//! algebra and the Mandelbox no such theorem is known: the estimates are approximate, and a
//! ray marched by them may overstep the membership surface by a small amount (the tests
//! measure how much, per type). Each is measured from the surface the membership test
//! describes, the `N`-th level set of the orbit, rather than from the limit set: the
//! classic forms `½ |q| ln|q| / |q'|`, `½ ln r · r / dr` and `r / |dr|` carry a correction
//! (the terms with `R` above) that vanishes for orbits escaping long before step `N` and
//! makes the estimate vanish on that surface (see [`QuaternionJulia`]). Far from the set
//! they are replaced by a proven bound, see below.
//! The [`Kifs`] estimate is a rigorous signed bound: each fold is a continuous piecewise
//! isometry and the scaling multiplies distances by exactly `s`, so `base(zₙ) / sⁿ` is
//! 1-Lipschitz, and a 1-Lipschitz function is a lower bound on the distance to its own zero
//! set from either side.
//!
//! # Bounding spheres
//!
//! Each escape-time fractal computes, when it is built, a radius `ρ` such that every point
//! with `|p| > ρ` provably escapes within the iteration count (the proofs are in the types'
//! docs), and reports it as [`bounding_radius`](crate::DistanceEstimator::bounding_radius)
//! (with a relative margin of 2⁻¹⁶ for the rounding of `f32` evaluation). Outside the
//! early-out sphere of radius `min(max(2, ρ + ¼), R)` (`R` the escape radius) the estimate
//! is `|p| − ρ` without iterating: the distance to the early-out sphere plus a margin of at
//! least `¼` when `ρ + ¼ ≤ R`, so a ray approaching from outside always advances by a finite
//! step, and it stays a true lower bound. Inside, the estimate is at least `|p| − ρ` too.
//!
//! # Iteration counts and traps
//!
//! [`Estimate::iterations`](crate::Estimate::iterations) is the index `n` of the first
//! iterate with `|zₙ| > R` (0 when the early out answered), or the iteration count for
//! bounded orbits; [`Estimate::trap`](crate::Estimate::trap) is the smallest `|zₖ|` over the
//! iterates tested (for [`Kifs`], over the folded and scaled points).

use crate::{Error, Estimate, MAX_ITERATIONS_LIMIT, Real};

/// The [`DistanceEstimator`] impl shared by the escape-time fractals, whose `prepared::<T>()`
/// value evaluates a point to `(Estimate, escaped)` and whose `bounding` field is the proven
/// bounding radius.
macro_rules! escape_time_estimator {
    ($ty:ty, $contains:literal) => {
        impl<T: Real> DistanceEstimator<T> for $ty {
            #[inline]
            fn distance(&self, p: [T; 3]) -> T {
                self.prepared().eval(p).0.distance
            }

            #[inline]
            fn estimate(&self, p: [T; 3]) -> Estimate<T> {
                self.prepared().eval(p).0
            }

            fn distance_batch(&self, points: &[[T; 3]], out: &mut [T]) -> usize {
                let pp = self.prepared::<T>();
                let n = points.len().min(out.len());
                for (p, o) in points.iter().zip(out.iter_mut()) {
                    *o = pp.eval(*p).0.distance;
                }
                n
            }

            #[doc = $contains]
            #[inline]
            fn contains(&self, p: [T; 3]) -> bool {
                !self.prepared().eval(p).1
            }

            fn bound(&self) -> DistanceBound {
                DistanceBound::Exterior
            }

            fn bounding_radius(&self) -> Option<T> {
                Some(T::from_f64(self.bounding))
            }
        }
    };
}
use escape_time_estimator;

mod julia;
mod kifs;
mod mandelbox;
mod mandelbulb;

pub use julia::{JuliaPower, QuaternionJulia};
pub use kifs::{FoldPlane, Kifs, KifsShape, MAX_FOLD_PLANES};
pub use mandelbox::{Mandelbox, NEGATIVE_SCALE_SAFETY};
pub use mandelbulb::Mandelbulb;

/// Largest escape radius (bailout) accepted by the escape-time fractals of this module:
/// beyond it nothing changes in the picture, and iterates could overflow `f32`.
pub const MAX_BAILOUT_3D: f64 = 65536.0;

/// The margin added outside the proven bounding radius before the early out applies.
const EARLY_OUT_MARGIN: f64 = 0.25;

/// The relative margin on proven bounding radii that covers the rounding of `f32` orbits.
const ROUNDING_MARGIN: f64 = 1.0 + 1.0 / 65536.0;

/// Checks that `value` is finite, naming it in the error otherwise.
fn finite(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}

/// Checks an iteration count: 0 is an error, counts above [`MAX_ITERATIONS_LIMIT`] are
/// clamped to it.
fn iteration_count(n: u32) -> Result<u32, Error> {
    if n == 0 {
        return Err(Error::OutOfRange {
            name: "iterations",
            value: 0.0,
            expected: "at least 1",
        });
    }
    Ok(n.min(MAX_ITERATIONS_LIMIT))
}

/// Checks an escape radius: finite, `> 0` and at most [`MAX_BAILOUT_3D`].
fn bailout(name: &'static str, radius: f64) -> Result<f64, Error> {
    let radius = finite(name, radius)?;
    if radius <= 0.0 || radius > MAX_BAILOUT_3D {
        return Err(Error::OutOfRange {
            name,
            value: radius,
            expected: "in (0, 65536]",
        });
    }
    Ok(radius)
}

/// The early-out radius `min(max(2, ρ + ¼), R)` for a proven bounding radius `ρ` and an
/// escape radius `R`.
fn early_out_radius(rho: f64, escape: f64) -> f64 {
    (rho + EARLY_OUT_MARGIN).max(2.0).min(escape)
}

/// `a · b` for 3-vectors, summed left to right.
#[inline(always)]
fn dot<T: Real>(a: [T; 3], b: [T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Converts an `f64` 3-vector to `T`.
#[inline(always)]
fn cast3<T: Real>(v: [f64; 3]) -> [T; 3] {
    [T::from_f64(v[0]), T::from_f64(v[1]), T::from_f64(v[2])]
}

/// `d^(n − N)`, the weight of the escape radius in the potential of the `N`-th level set
/// when the orbit escaped at step `n ≤ N` (see the module docs), as `exp((n − N) ln d)`.
#[inline(always)]
fn level_weight<T: Real>(n: u32, max: u32, ln_degree: T) -> T {
    let k = T::from_f64(f64::from(n)) - T::from_f64(f64::from(max));
    (k * ln_degree).exp()
}

/// The result for an orbit that escaped at step `iterations`: the raw estimate `de`, never
/// below the sphere bound `|p| − ρ` (`r0 = |p|`), and the sphere bound alone where `de` is not
/// usable (negative or not finite). `trap2` is the squared orbit trap.
#[inline(always)]
fn escaped_exit<T: Real>(de: T, r0: T, rho: T, iterations: u32, trap2: T) -> (Estimate<T>, bool) {
    let far = r0 - rho;
    let distance = if de >= T::zero() && de.is_finite() {
        if de > far { de } else { far }
    } else {
        sphere_fallback(r0, rho)
    };
    let estimate = Estimate {
        distance,
        iterations,
        trap: trap2.sqrt(),
    };
    (estimate, true)
}

/// The result for an orbit that stayed bounded for `iterations` steps: inside, distance 0.
#[inline(always)]
fn bounded_exit<T: Real>(iterations: u32, trap2: T) -> (Estimate<T>, bool) {
    let estimate = Estimate {
        distance: T::zero(),
        iterations,
        trap: trap2.sqrt(),
    };
    (estimate, false)
}

/// The distance bound outside a proven bounding sphere, and the estimate used when an
/// iteration's value is not usable (not finite, or negative): `max(|p| − ρ, 0)`.
#[inline(always)]
fn sphere_fallback<T: Real>(r: T, rho: T) -> T {
    let d = r - rho;
    if d > T::zero() { d } else { T::zero() }
}
