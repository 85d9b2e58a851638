//! The scalar-field trait the meshers take, and its blanket implementation for every [`Sdf`].

use glam::Vec3;

use crate::sdf::Sdf;
use crate::value::{LANES, Lanes, V3, Value};

/// The step `h` (scene units) of the central differences of [`ScalarField::gradient`]'s
/// default body: `∂f/∂x ≈ (f(p + h·x̂) − f(p − h·x̂)) / 2h`, with truncation error
/// `O(h²)` (`h²/6 · ∂³f/∂x³`) and rounding error about `ε·|f| / h` (`ε = 2⁻²³`), balanced
/// for fields of unit scale. Fields of another scale, or with an analytic gradient, override
/// the method.
pub const GRADIENT_STEP: f32 = 1e-3;

/// A 3D scalar field whose zero level set the meshers extract: negative inside the solid,
/// positive outside, in any units.
///
/// One method is required, [`value`](Self::value). The others have default bodies: lanes
/// evaluate point by point, there is no Lipschitz bound (the meshers then sample every grid
/// point), and the gradient is central differences of step [`GRADIENT_STEP`].
///
/// Every [`Sdf`] is a field through a blanket implementation (the value is the distance, the
/// Lipschitz bound is [`Sdf::lipschitz`], the gradient is [`Sdf::gradient`] where it is
/// analytic and central differences otherwise), and so are fractal distance estimators
/// wrapped in [`Fractal`](crate::Fractal). Noise densities are fields through
/// `NoiseDensity` (feature `noise`).
///
/// An implementor keeps `value_lanes` lane `i` equal to `value(p.lane(i))` bit for bit: the
/// meshers evaluate by lanes, and chunked, skipping and dense meshes agree because of it.
///
/// ```
/// use fractal_sdf::{ScalarField, sphere};
/// use glam::Vec3;
/// /// The solid `x² + y² + z² < 1` as a (non-distance) polynomial field.
/// struct Quadric;
/// impl ScalarField for Quadric {
///     fn value(&self, p: Vec3) -> f32 {
///         p.length_squared() - 1.0
///     }
/// }
/// assert_eq!(Quadric.value(Vec3::new(2.0, 0.0, 0.0)), 3.0);
/// assert!(Quadric.lipschitz().is_none());
/// // Central differences of x² + y² + z² − 1 give about 2p.
/// assert!((Quadric.gradient(Vec3::X) - Vec3::new(2.0, 0.0, 0.0)).length() < 1e-2);
/// // A sphere is a field with Lipschitz constant 1 and its exact gradient.
/// let ball = sphere(1.0);
/// assert_eq!(ScalarField::value(&ball, Vec3::new(0.0, 3.0, 0.0)), 2.0);
/// assert_eq!(ScalarField::lipschitz(&ball), Some(1.0));
/// assert_eq!(ScalarField::gradient(&ball, Vec3::new(0.0, 3.0, 0.0)), Vec3::Y);
/// ```
pub trait ScalarField {
    /// The field at `p`: negative inside, positive outside, zero on the surface.
    fn value(&self, p: Vec3) -> f32;

    /// [`value`](Self::value) at [`LANES`] points at once; lane `i` gives exactly
    /// `value(p.lane(i))`.
    #[inline]
    fn value_lanes(&self, p: &V3<Lanes>) -> Lanes {
        let mut out = [0.0; LANES];
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.value(p.lane(i));
        }
        Lanes(out)
    }

    /// A bound `L` on `|∇f|` (a Lipschitz constant: `|f(p) − f(q)| ≤ L·|p − q|`), which
    /// lets the meshers skip blocks of space that hold no zero of the field; `None` (the
    /// default) when unknown, and the meshers sample every grid point.
    #[inline]
    fn lipschitz(&self) -> Option<f32> {
        None
    }

    /// The gradient `∇f` at `p` (its direction is the outward surface normal). The default
    /// is central differences with step [`GRADIENT_STEP`] (six evaluations).
    #[inline]
    fn gradient(&self, p: Vec3) -> Vec3 {
        central_difference(|q| self.value(q), p)
    }

    /// The gradients at [`LANES`] points, lane by lane: what the meshers call for the
    /// vertex normals. The default is [`gradient`](Self::gradient) at each lane; an
    /// implementor may compute it another way (central differences by lanes, say) that
    /// agrees with `gradient` to within that method's error.
    #[inline]
    fn gradient_lanes(&self, p: &V3<Lanes>) -> V3<Lanes> {
        let mut g = V3::new(
            Lanes([0.0; LANES]),
            Lanes([0.0; LANES]),
            Lanes([0.0; LANES]),
        );
        for i in 0..LANES {
            let v = self.gradient(p.lane(i));
            g.x.0[i] = v.x;
            g.y.0[i] = v.y;
            g.z.0[i] = v.z;
        }
        g
    }
}

/// Central differences of `f` at `p` with step [`GRADIENT_STEP`].
#[inline]
pub(crate) fn central_difference(f: impl Fn(Vec3) -> f32, p: Vec3) -> Vec3 {
    let h = GRADIENT_STEP;
    let d = |e: Vec3| (f(p + e * h) - f(p - e * h)) / (2.0 * h);
    Vec3::new(d(Vec3::X), d(Vec3::Y), d(Vec3::Z))
}

/// Central differences of step [`GRADIENT_STEP`] by lanes: six lane evaluations of
/// `f.value_lanes`, lane `i` the same bits as [`central_difference`] of `f.value` at
/// `p.lane(i)`.
#[inline(always)]
pub(crate) fn central_difference_lanes<F: ScalarField + ?Sized>(f: &F, p: &V3<Lanes>) -> V3<Lanes> {
    let h = <Lanes as Value>::splat(GRADIENT_STEP);
    let two_h = <Lanes as Value>::splat(2.0 * GRADIENT_STEP);
    let dx =
        f.value_lanes(&V3::new(p.x + h, p.y, p.z)) - f.value_lanes(&V3::new(p.x - h, p.y, p.z));
    let dy =
        f.value_lanes(&V3::new(p.x, p.y + h, p.z)) - f.value_lanes(&V3::new(p.x, p.y - h, p.z));
    let dz =
        f.value_lanes(&V3::new(p.x, p.y, p.z + h)) - f.value_lanes(&V3::new(p.x, p.y, p.z - h));
    V3::new(dx / two_h, dy / two_h, dz / two_h)
}

impl<S: Sdf + ?Sized> ScalarField for S {
    #[inline]
    fn value(&self, p: Vec3) -> f32 {
        self.distance(p)
    }

    #[inline(always)]
    fn value_lanes(&self, p: &V3<Lanes>) -> Lanes {
        self.distance_lanes(p)
    }

    /// [`Sdf::lipschitz`], or `None` where it is not a finite positive number.
    #[inline]
    fn lipschitz(&self) -> Option<f32> {
        let l = Sdf::lipschitz(self);
        (l.is_finite() && l > 0.0).then_some(l)
    }

    /// [`Sdf::gradient`] where the shape has an analytic one, central differences of the
    /// distance otherwise.
    #[inline]
    fn gradient(&self, p: Vec3) -> Vec3 {
        Sdf::gradient(self, p).unwrap_or_else(|| central_difference(|q| self.distance(q), p))
    }

    /// Central differences of step [`GRADIENT_STEP`] of [`Sdf::distance_lanes`]: six lane
    /// evaluations for sixteen points. Not [`Sdf::gradient`]: a combinator's analytic
    /// gradient evaluates its operands' distances again at every level (quadratic in the
    /// depth of a chain of smooth unions, ~40× slower on the 10-primitive benchmark scene),
    /// while the two agree to within the differences' error (`O(h²)` truncation, about
    /// `10⁻⁴` relative rounding for distances of order 1).
    #[inline(always)]
    fn gradient_lanes(&self, p: &V3<Lanes>) -> V3<Lanes> {
        central_difference_lanes(self, p)
    }
}
