//! The escape-time trait and the result of iterating one point.
//!
//! The families themselves live in the submodules; [`crate::render`] turns any
//! [`EscapeTime`] implementor into pixels.

use num_complex::Complex;

use crate::Real;

pub(crate) mod family;
pub(crate) mod lanes;
pub(crate) mod multibrot;
pub(crate) mod newton;
pub(crate) mod reference;

/// Escape radius used when none is given: large, so that the smooth iteration count has no
/// visible bands and the distance estimate is close to its asymptotic form.
///
/// With radius 2 the integer counts are the textbook ones; any radius ≥ 2 decides the same set.
pub const DEFAULT_BAILOUT: f64 = 256.0;

/// Largest iteration limit accepted anywhere (2³⁰). Larger limits are clamped to it.
pub const MAX_ITERATIONS_LIMIT: u32 = 1 << 30;

/// How the orbit of a point ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// `|z|` passed the escape radius: the point is outside the set.
    Escaped,
    /// The orbit neither escaped nor converged within the iteration limit (or was proved
    /// bounded by an interior test): the point is taken to be in the set.
    Bounded,
    /// Newton's method converged to the root with this index (in the order the
    /// polynomial's roots are stored).
    Converged(u32),
}

/// The result of iterating one point.
///
/// `iterations` counts the steps taken: for an escaping point the smallest `n` with
/// `|z_n| > R` (so `1 ≤ n ≤ max_iterations`), for a bounded point `max_iterations`,
/// for Newton the step at which the orbit came within the tolerance of a root.
///
/// `z` is the last iterate (`z_n`) and `dz` its derivative `dz_n/dc` for parameter-plane
/// fractals, or `dz_n/dz_0` for Julia sets and Newton's method. For the non-holomorphic
/// families (Burning Ship, Tricorn) `dz` is the Jacobian applied to the real direction. For
/// bounded points `z` is `z_{max_iterations}` and `dz` is unspecified (interior shortcuts skip
/// the iteration that would compute it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Escape<T> {
    /// Steps taken; see the type docs.
    pub iterations: u32,
    /// How the orbit ended.
    pub outcome: Outcome,
    /// The last iterate.
    pub z: Complex<T>,
    /// The derivative of the last iterate (see the type docs).
    pub dz: Complex<T>,
}

impl<T: Real> Escape<T> {
    /// A bounded result after `iterations` steps at `z`.
    pub fn bounded(iterations: u32, z: Complex<T>) -> Self {
        Self {
            iterations,
            outcome: Outcome::Bounded,
            z,
            dz: Complex::new(T::zero(), T::zero()),
        }
    }

    /// Whether the point escaped.
    pub fn escaped(&self) -> bool {
        self.outcome == Outcome::Escaped
    }

    /// The continuous (smooth) iteration count `n + 1 − log_d(ln|z_n| / ln R)` for an escaped
    /// point, `None` otherwise.
    ///
    /// This is the classic `n + 1 − log₂(log|z|)` (Linas Vepstas, "Renormalizing the
    /// Mandelbrot Escape", 1997) with the bailout correction: dividing `ln|z_n|` by `ln R`
    /// puts the value in `[n, n + 1)` whenever `|z_n|` lies in `(R, R^d]`, so it is continuous
    /// across the integer bands and its integer part is the escape count. Changing the radius
    /// from `R₁` to `R₂` shifts every value by `log_d(ln R₂ / ln R₁)` (asymptotically), i.e.
    /// a palette offset. `degree` is the degree `d` of the map at infinity (2 for
    /// Mandelbrot); it must be greater than 1.
    #[expect(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "NaN parameters must be refused"
    )]
    pub fn smooth_iterations(&self, bailout: T, degree: T) -> Option<T> {
        if !self.escaped() || !(degree > T::one()) || !(bailout > T::one()) {
            return None;
        }
        let ln_z = self.z.norm().ln();
        let ratio = ln_z / bailout.ln();
        let value = T::from_f64(f64::from(self.iterations)) + T::one() - ratio.ln() / degree.ln();
        value.is_finite().then_some(value)
    }

    /// The exterior distance estimate `2·|z| ln|z| / |z'|` for an escaped point, in plane
    /// units, `None` otherwise (or when `z'` vanished or overflowed).
    ///
    /// By the Koebe ¼ theorem applied to the Böttcher map of the complement of the set
    /// (Milnor, "Self-similarity and hairiness in the Mandelbrot set", 1989; Peitgen & Saupe,
    /// *The Science of Fractal Images*, 1988, ch. 4), the true distance `d` from a point close
    /// to the set satisfies `DE/4 ≤ d ≤ DE` for this `DE`, in the limit of a large escape radius.
    /// Half of it, `|z| ln|z| / |z'|`, is the other form found in the literature: it is the
    /// geometric mean of the two bounds.
    pub fn distance_estimate(&self) -> Option<T> {
        if !self.escaped() {
            return None;
        }
        let r = self.z.norm();
        let dr = self.dz.norm();
        let two = T::one() + T::one();
        let de = two * r * r.ln() / dr;
        (de.is_finite() && de >= T::zero()).then_some(de)
    }
}

/// An escape-time fractal: a point of the plane in, an [`Escape`] out.
///
/// Implemented for `f32` and `f64` by [`Mandelbrot`](crate::Mandelbrot),
/// [`BurningShip`](crate::BurningShip), [`Tricorn`](crate::Tricorn),
/// [`Multibrot`](crate::Multibrot), their [`Julia`](crate::Julia) forms and
/// [`Newton`](crate::Newton). The `f32` path is the one fractal-gpu mirrors.
///
/// Two methods are required: [`escape_with`](Self::escape_with) (one point, an explicit
/// iteration limit) and [`iteration_limit`](Self::iteration_limit). The batch method has a
/// default body that calls `escape_with` point by point; the families with a lane kernel
/// override it with a vectorised path that gives the same results.
///
/// ```
/// use fractal_core::{Complex64, EscapeTime, Mandelbrot};
/// let m = Mandelbrot::new();
/// let points = [Complex64::new(0.0, 0.0), Complex64::new(2.0, 2.0)];
/// let mut out = [EscapeTime::<f64>::escape(&m, points[0]); 2];
/// assert_eq!(m.escape_batch(&points, &mut out), 2);
/// assert!(!out[0].escaped() && out[1].escaped());
/// ```
pub trait EscapeTime<T: Real> {
    /// Iterates one point of the plane with at most `max_iterations` steps (clamped to
    /// `1..=`[`MAX_ITERATIONS_LIMIT`]).
    fn escape_with(&self, point: Complex<T>, max_iterations: u32) -> Escape<T>;

    /// Iterates many points: `out[i]` receives the result for `points[i]`.
    ///
    /// Works on the first `min(points.len(), out.len())` pairs and returns that count; the
    /// rest of `out` is left untouched. Outcomes and iteration counts are identical to
    /// [`escape_with`](Self::escape_with) on each point, and so are `z` and `dz` of escaped
    /// points, bit for bit.
    fn escape_batch_with(
        &self,
        points: &[Complex<T>],
        out: &mut [Escape<T>],
        max_iterations: u32,
    ) -> usize {
        let n = points.len().min(out.len());
        for (p, o) in points.iter().zip(out.iter_mut()) {
            *o = self.escape_with(*p, max_iterations);
        }
        n
    }

    /// The iteration limit the user set, or `None` when it is to be chosen from the zoom
    /// ([`Viewport::auto_max_iterations`](crate::Viewport::auto_max_iterations)).
    fn iteration_limit(&self) -> Option<u32>;

    /// The escape radius `R` actually used (after the clamps the family documents).
    /// For Newton's method, the convergence tolerance.
    fn bailout(&self) -> T;

    /// The degree of the map at infinity, used by the smooth iteration count (2 for
    /// Mandelbrot). `None` where no such degree exists (Newton, powers ≤ 1).
    fn degree(&self) -> Option<T>;

    /// The iteration limit used by [`escape`](Self::escape): the one set, or
    /// [`DEFAULT_MAX_ITERATIONS`](crate::DEFAULT_MAX_ITERATIONS).
    fn max_iterations(&self) -> u32 {
        self.iteration_limit()
            .unwrap_or(crate::DEFAULT_MAX_ITERATIONS)
    }

    /// Iterates one point with [`max_iterations`](Self::max_iterations).
    fn escape(&self, point: Complex<T>) -> Escape<T> {
        self.escape_with(point, self.max_iterations())
    }

    /// Iterates many points with [`max_iterations`](Self::max_iterations); see
    /// [`escape_batch_with`](Self::escape_batch_with).
    fn escape_batch(&self, points: &[Complex<T>], out: &mut [Escape<T>]) -> usize {
        self.escape_batch_with(points, out, self.max_iterations())
    }

    /// The smooth iteration count of `e` with this fractal's radius and degree.
    fn smooth_iterations(&self, e: &Escape<T>) -> Option<T> {
        e.smooth_iterations(self.bailout(), self.degree()?)
    }
}

macro_rules! forward_escape_time {
    ($($ptr:ty),*) => {$(
        impl<T: Real, F: EscapeTime<T> + ?Sized> EscapeTime<T> for $ptr {
            fn escape_with(&self, point: Complex<T>, max_iterations: u32) -> Escape<T> {
                (**self).escape_with(point, max_iterations)
            }
            fn escape_batch_with(
                &self,
                points: &[Complex<T>],
                out: &mut [Escape<T>],
                max_iterations: u32,
            ) -> usize {
                (**self).escape_batch_with(points, out, max_iterations)
            }
            fn iteration_limit(&self) -> Option<u32> {
                (**self).iteration_limit()
            }
            fn bailout(&self) -> T {
                (**self).bailout()
            }
            fn degree(&self) -> Option<T> {
                (**self).degree()
            }
        }
    )*};
}
forward_escape_time!(&F, Box<F>);
