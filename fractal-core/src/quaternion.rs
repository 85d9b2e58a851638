//! Hamilton's quaternions `q = r + i·i + j·j + k·k` over [`Real`] scalars.
//!
//! The arithmetic follows §V.B of *Exploring 3D Fractal Rendering* (the quaternion Julia
//! chapter), which in turn follows Hamilton (1843):
//!
//! * `i² = j² = k² = ijk = −1`, `ij = −ji = k`, `jk = −kj = i`, `ki = −ik = j`;
//! * the Hamilton product `pq = (p_r q_r − p⃗·q⃗, p_r q⃗ + q_r p⃗ + p⃗ × q⃗)`, which is
//!   associative and distributive but **not commutative**;
//! * the conjugate `q* = (q_r, −q⃗)`, the modulus `|q| = √(q q*)` and the inverse
//!   `q⁻¹ = q* / |q|²`;
//! * the trigonometric (polar) form `q = |q| (cos θ + μ sin θ) = |q| e^{μθ}` with
//!   `θ ∈ [0, π]` and `μ = q⃗ / |q⃗|` a unit pure quaternion (`μ² = −1`).
//!
//! The transcendental functions ([`Quaternion::exp`], [`Quaternion::ln`],
//! [`Quaternion::powf`], [`Quaternion::sqrt`]) are the complex ones applied in the complex
//! plane `span{1, μ}` that contains `q` (Shoemake 1985, *Animating rotation with quaternion
//! curves*, uses the same `exp`/`ln`). When `q` is real that plane is not unique; this module
//! then always takes `μ = i`, so that real quaternions behave like complex numbers on the
//! `1, i` plane and the square-root pair of a negative real lies on the `i` axis, as §V.D.c
//! prescribes for inverse iteration.
//!
//! Nothing here panics: degenerate inputs (zero, infinities, NaN) give the documented values
//! or propagate non-finite components.

use core::fmt;
use core::iter::{Product, Sum};
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use crate::Real;

/// A quaternion `r + i·i + j·j + k·k` with scalar (real) part `r` and vector part
/// `(i, j, k)` (§V.B.1 of *Exploring 3D Fractal Rendering*; Hamilton 1843).
///
/// # Layout
///
/// `#[repr(C)]` with the fields in the order `r, i, j, k`: **scalar first**, four
/// consecutive `T`s with no padding, so a `Quaternion<f32>` is laid out like `[f32; 4]` =
/// `[r, i, j, k]`. This is the order of [`Quaternion::to_array`] and of the conversions from
/// and to [`glam::Vec4`] / [`glam::DVec4`] (`x, y, z, w = r, i, j, k`). It is *not* the
/// layout of [`glam::Quat`], which stores the scalar last; the `Quat` conversions reorder.
///
/// # Examples
///
/// ```
/// use fractal_core::Quaternion64;
///
/// let i = Quaternion64::I;
/// let j = Quaternion64::J;
/// assert_eq!(i * j, Quaternion64::K);
/// assert_eq!(j * i, -Quaternion64::K); // not commutative
/// assert_eq!(i * i, -Quaternion64::ONE);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(C)]
pub struct Quaternion<T: Real> {
    /// Scalar (real) part `q_r`.
    pub r: T,
    /// Coefficient of `i`.
    pub i: T,
    /// Coefficient of `j`.
    pub j: T,
    /// Coefficient of `k`.
    pub k: T,
}

/// Single-precision quaternion.
pub type Quaternion32 = Quaternion<f32>;
/// Double-precision quaternion.
pub type Quaternion64 = Quaternion<f64>;

macro_rules! concrete_consts {
    ($t:ty) => {
        impl Quaternion<$t> {
            /// The zero quaternion `0`.
            pub const ZERO: Self = Self::new(0.0, 0.0, 0.0, 0.0);
            /// The multiplicative identity `1`.
            pub const ONE: Self = Self::new(1.0, 0.0, 0.0, 0.0);
            /// The unit `i`.
            pub const I: Self = Self::new(0.0, 1.0, 0.0, 0.0);
            /// The unit `j`.
            pub const J: Self = Self::new(0.0, 0.0, 1.0, 0.0);
            /// The unit `k`.
            pub const K: Self = Self::new(0.0, 0.0, 0.0, 1.0);
        }
    };
}
concrete_consts!(f32);
concrete_consts!(f64);

impl<T: Real> Quaternion<T> {
    /// The quaternion `r + i·i + j·j + k·k`.
    #[inline]
    #[must_use]
    pub const fn new(r: T, i: T, j: T, k: T) -> Self {
        Self { r, i, j, k }
    }

    /// The real quaternion `r + 0i + 0j + 0k`.
    #[inline]
    #[must_use]
    pub fn from_real(r: T) -> Self {
        Self::new(r, T::zero(), T::zero(), T::zero())
    }

    /// The pure quaternion `0 + i·i + j·j + k·k`.
    #[inline]
    #[must_use]
    pub fn pure(i: T, j: T, k: T) -> Self {
        Self::new(T::zero(), i, j, k)
    }

    /// The quaternion with scalar part `r` and vector part `v = [i, j, k]`.
    #[inline]
    #[must_use]
    pub fn from_parts(r: T, v: [T; 3]) -> Self {
        Self::new(r, v[0], v[1], v[2])
    }

    /// The quaternion `[r, i, j, k]` (scalar first, as in the struct's layout).
    #[inline]
    #[must_use]
    pub fn from_array(a: [T; 4]) -> Self {
        Self::new(a[0], a[1], a[2], a[3])
    }

    /// The components as `[r, i, j, k]` (scalar first, as in the struct's layout).
    #[inline]
    #[must_use]
    pub fn to_array(self) -> [T; 4] {
        [self.r, self.i, self.j, self.k]
    }

    /// The zero quaternion (generic counterpart of [`Quaternion64::ZERO`]).
    #[inline]
    #[must_use]
    pub fn zero() -> Self {
        Self::from_real(T::zero())
    }

    /// The identity `1` (generic counterpart of [`Quaternion64::ONE`]).
    #[inline]
    #[must_use]
    pub fn one() -> Self {
        Self::from_real(T::one())
    }

    /// The unit `i` (generic counterpart of [`Quaternion64::I`]).
    #[inline]
    #[must_use]
    pub fn i() -> Self {
        Self::pure(T::one(), T::zero(), T::zero())
    }

    /// The unit `j` (generic counterpart of [`Quaternion64::J`]).
    #[inline]
    #[must_use]
    pub fn j() -> Self {
        Self::pure(T::zero(), T::one(), T::zero())
    }

    /// The unit `k` (generic counterpart of [`Quaternion64::K`]).
    #[inline]
    #[must_use]
    pub fn k() -> Self {
        Self::pure(T::zero(), T::zero(), T::one())
    }

    /// The scalar (real) part `q_r`.
    #[inline]
    #[must_use]
    pub fn scalar(&self) -> T {
        self.r
    }

    /// The vector part `q⃗ = [q_i, q_j, q_k]`.
    #[inline]
    #[must_use]
    pub fn vector(&self) -> [T; 3] {
        [self.i, self.j, self.k]
    }

    /// `true` when the scalar part is zero (a *pure* quaternion, §V.B.1).
    #[inline]
    #[must_use]
    pub fn is_pure(&self) -> bool {
        self.r.is_zero()
    }

    /// `true` when the vector part is zero (`q` lies on the real axis).
    #[inline]
    #[must_use]
    pub fn is_real(&self) -> bool {
        self.i.is_zero() && self.j.is_zero() && self.k.is_zero()
    }

    /// `true` when `| |q|² − 1 | ≤ tolerance` (a *unit* quaternion, §V.B.1, up to rounding).
    ///
    /// ```
    /// use fractal_core::Quaternion64;
    /// assert!(Quaternion64::new(0.6, 0.0, 0.8, 0.0).is_unit(1e-12));
    /// assert!(!Quaternion64::new(1.0, 1.0, 0.0, 0.0).is_unit(1e-12));
    /// ```
    #[inline]
    #[must_use]
    pub fn is_unit(&self, tolerance: T) -> bool {
        (self.norm_sqr() - T::one()).abs() <= tolerance
    }

    /// `true` when all four components are finite (neither infinite nor NaN).
    #[inline]
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.r.is_finite() && self.i.is_finite() && self.j.is_finite() && self.k.is_finite()
    }

    /// `true` when any component is NaN.
    #[inline]
    #[must_use]
    pub fn is_nan(&self) -> bool {
        self.r.is_nan() || self.i.is_nan() || self.j.is_nan() || self.k.is_nan()
    }

    /// The conjugate `q* = q_r − q_i i − q_j j − q_k k` (§V.B.1). `(pq)* = q* p*`.
    #[inline]
    #[must_use]
    pub fn conj(&self) -> Self {
        Self::new(self.r, -self.i, -self.j, -self.k)
    }

    /// The Euclidean dot product `p_r q_r + p_i q_i + p_j q_j + p_k q_k` of the two
    /// quaternions seen as 4-vectors (the scalar part of `p q*`).
    #[inline]
    #[must_use]
    pub fn dot(&self, other: &Self) -> T {
        self.r * other.r + self.i * other.i + self.j * other.j + self.k * other.k
    }

    /// The squared modulus `|q|² = q q* = q_r² + q_i² + q_j² + q_k²`, evaluated as written
    /// (cheap; overflows to `+∞` once `|q|` exceeds about `√T::MAX`).
    #[inline]
    #[must_use]
    pub fn norm_sqr(&self) -> T {
        self.dot(self)
    }

    /// The modulus `|q| = √(q_r² + q_i² + q_j² + q_k²)` (§V.B.1), computed with `hypot` so
    /// that it neither overflows nor underflows for representable results. `+∞` if any
    /// component is infinite, otherwise NaN if any is NaN.
    #[inline]
    #[must_use]
    pub fn norm(&self) -> T {
        self.r.hypot(self.vector_norm())
    }

    /// The length `|q⃗| = √(q_i² + q_j² + q_k²)` of the vector part, computed with `hypot`.
    #[inline]
    #[must_use]
    pub fn vector_norm(&self) -> T {
        self.i.hypot(self.j).hypot(self.k)
    }

    /// `q / |q|`, the unit quaternion in the direction of `q`. Zero gives NaN components.
    #[inline]
    #[must_use]
    pub fn normalize(&self) -> Self {
        *self / self.norm()
    }

    /// The inverse `q⁻¹ = q* / |q|²` (§V.B.1), so that `q q⁻¹ = q⁻¹ q = 1`.
    ///
    /// The inverse of zero does not exist: `Quaternion::zero().inv()` returns NaN in every
    /// component (`0 / 0`), it does not panic. For `|q|` beyond about `√T::MAX` the squared
    /// modulus overflows and the result flushes towards zero.
    ///
    /// ```
    /// use fractal_core::Quaternion64;
    /// let q = Quaternion64::new(1.0, 1.0, 1.0, 1.0);
    /// assert_eq!(q.inv(), Quaternion64::new(0.25, -0.25, -0.25, -0.25));
    /// assert!(!Quaternion64::ZERO.inv().is_finite());
    /// ```
    #[inline]
    #[must_use]
    pub fn inv(&self) -> Self {
        let n2 = self.norm_sqr();
        Self::new(self.r / n2, -self.i / n2, -self.j / n2, -self.k / n2)
    }

    /// `q² = q·q = (q_r² − |q⃗|², 2 q_r q⃗)`: the step of the quaternion Julia iteration
    /// `q ↦ q² + c` (§V.C). Agrees with `q * q` (the cross product term vanishes).
    #[inline]
    #[must_use]
    pub fn square(&self) -> Self {
        let two_r = self.r + self.r;
        Self::new(
            self.r * self.r - self.i * self.i - self.j * self.j - self.k * self.k,
            two_r * self.i,
            two_r * self.j,
            two_r * self.k,
        )
    }

    /// `(|q⃗|, μ)`: the length of the vector part and its direction `μ = q⃗ / |q⃗|`, with
    /// `μ = i` when the vector part is zero.
    #[inline]
    fn axis(&self) -> (T, [T; 3]) {
        let v = self.vector_norm();
        if v.is_zero() {
            (v, [T::one(), T::zero(), T::zero()])
        } else {
            (v, [self.i / v, self.j / v, self.k / v])
        }
    }

    /// The trigonometric (polar) form `q = |q| (cos θ + μ sin θ) = |q| e^{μθ}` of §V.B.1c,
    /// returned as `(|q|, θ, μ)`.
    ///
    /// * `|q| ≥ 0` is [`Quaternion::norm`];
    /// * `θ = atan2(|q⃗|, q_r) ∈ [0, π]` (so `cos θ = q_r / |q|`, `sin θ = |q⃗| / |q| ≥ 0`);
    /// * `μ = q⃗ / |q⃗|` is a unit pure quaternion, given by its vector part `[μ_i, μ_j, μ_k]`.
    ///
    /// When `q` is real (vector part zero) every unit pure `μ` satisfies the formula; this
    /// function then returns `μ = i`, i.e. `[1, 0, 0]`. So a positive real gives
    /// `(q_r, 0, [1, 0, 0])`, a negative real `(|q_r|, π, [1, 0, 0])` and zero
    /// `(0, 0, [1, 0, 0])`. Infinite vector components give a NaN `μ`.
    ///
    /// ```
    /// use fractal_core::Quaternion64;
    /// let (m, theta, mu) = Quaternion64::new(-2.0, 0.0, 0.0, 0.0).to_polar();
    /// assert_eq!((m, theta, mu), (2.0, std::f64::consts::PI, [1.0, 0.0, 0.0]));
    /// let (m, theta, mu) = Quaternion64::new(1.0, 0.0, 1.0, 0.0).to_polar();
    /// assert!((m - 2f64.sqrt()).abs() < 1e-15 && (theta - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    /// assert_eq!(mu, [0.0, 1.0, 0.0]);
    /// ```
    #[must_use]
    pub fn to_polar(&self) -> (T, T, [T; 3]) {
        let (v, mu) = self.axis();
        (self.r.hypot(v), v.atan2(self.r), mu)
    }

    /// The quaternion `modulus · (cos θ + μ sin θ) = modulus · e^{μθ}` (§V.B.1c), the
    /// inverse of [`Quaternion::to_polar`].
    ///
    /// `mu` is the vector part of the axis and should be a unit vector; it is used as given
    /// (not normalised). Any real `θ` is accepted, not only `[0, π]`.
    ///
    /// ```
    /// use fractal_core::Quaternion64;
    /// let q = Quaternion64::new(0.5, -1.0, 2.0, 0.25);
    /// let (m, theta, mu) = q.to_polar();
    /// assert!((Quaternion64::from_polar(m, theta, mu) - q).norm() < 1e-14);
    /// ```
    #[must_use]
    pub fn from_polar(modulus: T, theta: T, mu: [T; 3]) -> Self {
        let (sin, cos) = theta.sin_cos();
        let s = modulus * sin;
        Self::new(modulus * cos, s * mu[0], s * mu[1], s * mu[2])
    }

    /// The exponential `e^q = e^{q_r} (cos |q⃗| + μ sin |q⃗|)` with `μ = q⃗ / |q⃗|`, the sum of
    /// the series `Σ qⁿ / n!` (§V.B.1c; Shoemake 1985).
    ///
    /// `e^{p+q} = e^p e^q` only when `p` and `q` commute. Overflow of `e^{q_r}` gives infinite
    /// (or NaN, where multiplied by zero) components.
    ///
    /// ```
    /// use fractal_core::Quaternion64;
    /// use std::f64::consts::PI;
    /// let e = Quaternion64::pure(0.0, PI, 0.0).exp(); // e^{jπ} = −1
    /// assert!((e + Quaternion64::ONE).norm() < 1e-15);
    /// ```
    #[must_use]
    pub fn exp(&self) -> Self {
        let v = self.vector_norm();
        let (sin, cos) = v.sin_cos();
        // sin(v)/v → 1 as v → 0; for v = 0 the vector part is zero anyway.
        let sinc = if v.is_zero() { T::one() } else { sin / v };
        let e = self.r.exp();
        let s = e * sinc;
        Self::new(e * cos, s * self.i, s * self.j, s * self.k)
    }

    /// The principal natural logarithm `ln q = ln |q| + μ θ`, with `θ ∈ [0, π]` and `μ` from
    /// [`Quaternion::to_polar`]. It inverts [`Quaternion::exp`]: `e^{ln q} = q` for all
    /// non-zero `q`, and `ln e^q = q` when `|q⃗| < π`.
    ///
    /// Branch: the vector part of the result has length `θ ≤ π`. For a negative real `−a`
    /// (`a > 0`) the result is `ln a + π i` (the `μ = i` convention); `ln 0 = −∞` (real).
    ///
    /// ```
    /// use fractal_core::Quaternion64;
    /// use std::f64::consts::PI;
    /// let l = Quaternion64::from_real(-1.0).ln();
    /// assert_eq!(l, Quaternion64::new(0.0, PI, 0.0, 0.0));
    /// ```
    #[must_use]
    pub fn ln(&self) -> Self {
        let (modulus, theta, mu) = self.to_polar();
        Self::new(modulus.ln(), theta * mu[0], theta * mu[1], theta * mu[2])
    }

    /// The principal power `q^t = e^{t ln q} = |q|^t (cos tθ + μ sin tθ)` for a real exponent,
    /// evaluated in polar form (with the branch of [`Quaternion::ln`]).
    ///
    /// For `q = 0`: `0^t = 0` for `t > 0`, `0^0 = 1`, `0^t = +∞` (real, other components
    /// zero) for `t < 0` and NaN components for NaN `t`.
    ///
    /// ```
    /// use fractal_core::Quaternion64;
    /// let q = Quaternion64::new(1.0, 2.0, -1.0, 0.5);
    /// assert!((q.powf(3.0) - q * q * q).norm() < 1e-12);
    /// assert_eq!(Quaternion64::ZERO.powf(2.5), Quaternion64::ZERO);
    /// ```
    #[must_use]
    pub fn powf(&self, t: T) -> Self {
        if self.r.is_zero() && self.is_real() {
            return if t > T::zero() {
                Self::zero()
            } else if t.is_zero() {
                Self::one()
            } else if t < T::zero() {
                Self::from_real(T::infinity())
            } else {
                Self::new(T::nan(), T::nan(), T::nan(), T::nan())
            };
        }
        let (modulus, theta, mu) = self.to_polar();
        Self::from_polar(modulus.powf(t), t * theta, mu)
    }

    /// The integer power `qⁿ` by binary exponentiation (repeated squaring: about `2 log₂ n`
    /// Hamilton products, exact whenever the products are). `q⁰ = 1` for every `q` (NaN
    /// included, as for `f64::powi`); a negative `n` computes `(q⁻¹)^|n|`, so `0⁻¹` gives NaN
    /// components. `i32::MIN` is handled.
    ///
    /// ```
    /// use fractal_core::Quaternion64;
    /// let q = Quaternion64::new(1.0, 1.0, 0.0, 0.0);
    /// assert_eq!(q.powi(2), Quaternion64::new(0.0, 2.0, 0.0, 0.0));
    /// assert_eq!(Quaternion64::I.powi(-1), -Quaternion64::I);
    /// ```
    #[must_use]
    pub fn powi(&self, n: i32) -> Self {
        let mut base = if n < 0 { self.inv() } else { *self };
        let mut e = n.unsigned_abs();
        let mut acc = Self::one();
        while e > 0 {
            if e & 1 == 1 {
                acc *= base;
            }
            e >>= 1;
            if e > 0 {
                base = base.square();
            }
        }
        acc
    }

    /// The principal square root: the root `s` with `s_r ≥ 0` (and, for a negative real, the
    /// one on the positive `i` axis).
    ///
    /// Closed form: `s = √((|q| + q_r) / 2) + q⃗ / (2 √((|q| + q_r) / 2))`. For `q_r < 0` the
    /// equivalent form `s⃗ = μ √((|q| − q_r) / 2)`, `s_r = |q⃗| / (2 |s⃗|)` is used to avoid
    /// cancellation. A negative real `−a` has a whole 2-sphere of square roots `√a·μ`
    /// (every unit pure `μ`); this function returns `√a·i` (the `μ = i` convention, §V.D.c).
    /// `√0 = 0`.
    ///
    /// ```
    /// use fractal_core::Quaternion64;
    /// assert_eq!(Quaternion64::from_real(-4.0).sqrt(), Quaternion64::new(0.0, 2.0, 0.0, 0.0));
    /// let q = Quaternion64::new(-3.0, 1.0, 2.0, -0.5);
    /// let s = q.sqrt();
    /// assert!(s.r >= 0.0 && (s * s - q).norm() < 1e-14);
    /// ```
    #[must_use]
    pub fn sqrt(&self) -> Self {
        let half = T::from_f64(0.5);
        let (v, mu) = self.axis();
        let modulus = self.r.hypot(v);
        if modulus.is_zero() {
            return Self::zero();
        }
        if self.r >= T::zero() {
            // No cancellation: |q| + q_r ≥ |q|.
            let s = (half * modulus + half * self.r).sqrt();
            let d = s + s;
            Self::new(s, self.i / d, self.j / d, self.k / d)
        } else {
            // q_r < 0 (or NaN): |q| − q_r ≥ |q|, then s_r = |q⃗| / (2 |s⃗|).
            let t = (half * modulus - half * self.r).sqrt();
            if v.is_zero() {
                Self::new(T::zero(), t, T::zero(), T::zero())
            } else {
                Self::new(v / (t + t), t * mu[0], t * mu[1], t * mu[2])
            }
        }
    }

    /// Both square roots `[s, −s]` of `q`, with `s` = [`Quaternion::sqrt`]: the two branches
    /// an inverse-iteration step `q ↦ ±√(q − c)` chooses between (§V.D.c).
    ///
    /// For a non-real `q` these are its only two square roots. For a negative real the
    /// square roots form a whole 2-sphere; following §V.D.c the pair returned is the one on
    /// the `i` axis, `[√a·i, −√a·i]`. For `q = 0` both entries are zero.
    ///
    /// ```
    /// use fractal_core::Quaternion64;
    /// let [a, b] = Quaternion64::from_real(-9.0).sqrt_pair();
    /// assert_eq!(a, Quaternion64::new(0.0, 3.0, 0.0, 0.0));
    /// assert_eq!(b, -a);
    /// ```
    #[must_use]
    pub fn sqrt_pair(&self) -> [Self; 2] {
        let s = self.sqrt();
        [s, -s]
    }
}

// ---------------------------------------------------------------------------------------
// Arithmetic operators.
// ---------------------------------------------------------------------------------------

/// The Hamilton product, exactly the formula of §V.B.1b, evaluated left to right without
/// fused multiply-add (so `f32` results match a plain shader implementation).
#[inline]
fn hamilton<T: Real>(p: Quaternion<T>, q: Quaternion<T>) -> Quaternion<T> {
    Quaternion::new(
        p.r * q.r - p.i * q.i - p.j * q.j - p.k * q.k,
        p.r * q.i + p.i * q.r + p.j * q.k - p.k * q.j,
        p.r * q.j + p.j * q.r - p.i * q.k + p.k * q.i,
        p.r * q.k + p.k * q.r + p.i * q.j - p.j * q.i,
    )
}

/// Implements `Q op Q` for all four value/reference combinations, and `Q op= Q`, `Q op= &Q`,
/// from a function of two values.
macro_rules! quaternion_binop {
    ($Op:ident, $op:ident, $OpAssign:ident, $op_assign:ident, $f:expr, $doc:literal) => {
        impl<T: Real> $Op for Quaternion<T> {
            type Output = Self;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: Self) -> Self {
                $f(self, rhs)
            }
        }
        impl<T: Real> $Op<&Quaternion<T>> for Quaternion<T> {
            type Output = Self;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: &Self) -> Self {
                $f(self, *rhs)
            }
        }
        impl<T: Real> $Op<Quaternion<T>> for &Quaternion<T> {
            type Output = Quaternion<T>;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: Quaternion<T>) -> Quaternion<T> {
                $f(*self, rhs)
            }
        }
        impl<T: Real> $Op<&Quaternion<T>> for &Quaternion<T> {
            type Output = Quaternion<T>;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: &Quaternion<T>) -> Quaternion<T> {
                $f(*self, *rhs)
            }
        }
        impl<T: Real> $OpAssign for Quaternion<T> {
            #[doc = $doc]
            #[inline]
            fn $op_assign(&mut self, rhs: Self) {
                *self = $f(*self, rhs);
            }
        }
        impl<T: Real> $OpAssign<&Quaternion<T>> for Quaternion<T> {
            #[doc = $doc]
            #[inline]
            fn $op_assign(&mut self, rhs: &Self) {
                *self = $f(*self, *rhs);
            }
        }
    };
}

quaternion_binop!(
    Add,
    add,
    AddAssign,
    add_assign,
    |p: Quaternion<T>, q: Quaternion<T>| Quaternion::new(
        p.r + q.r,
        p.i + q.i,
        p.j + q.j,
        p.k + q.k
    ),
    "Componentwise sum `p + q` (§V.B.1b)."
);
quaternion_binop!(
    Sub,
    sub,
    SubAssign,
    sub_assign,
    |p: Quaternion<T>, q: Quaternion<T>| Quaternion::new(
        p.r - q.r,
        p.i - q.i,
        p.j - q.j,
        p.k - q.k
    ),
    "Componentwise difference `p − q`."
);
quaternion_binop!(
    Mul,
    mul,
    MulAssign,
    mul_assign,
    hamilton,
    "The Hamilton product `pq` (§V.B.1b; not commutative: `self * rhs` is `self · rhs`, \
     and `p *= q` sets `p ← p q`)."
);
quaternion_binop!(
    Div,
    div,
    DivAssign,
    div_assign,
    |p: Quaternion<T>, q: Quaternion<T>| hamilton(p, q.inv()),
    "Right division `p / q = p q⁻¹` (so `(p / q) q = p`; the left quotient `q⁻¹ p` differs \
     in general). Dividing by zero gives NaN components, never a panic."
);

/// Implements `Q op T`, `Q op &T`, `&Q op T`, `&Q op &T`, and `Q op= T`, `Q op= &T`.
macro_rules! scalar_binop {
    ($Op:ident, $op:ident, $OpAssign:ident, $op_assign:ident, $f:expr, $doc:literal) => {
        impl<T: Real> $Op<T> for Quaternion<T> {
            type Output = Self;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: T) -> Self {
                $f(self, rhs)
            }
        }
        impl<T: Real> $Op<&T> for Quaternion<T> {
            type Output = Self;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: &T) -> Self {
                $f(self, *rhs)
            }
        }
        impl<T: Real> $Op<T> for &Quaternion<T> {
            type Output = Quaternion<T>;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: T) -> Quaternion<T> {
                $f(*self, rhs)
            }
        }
        impl<T: Real> $Op<&T> for &Quaternion<T> {
            type Output = Quaternion<T>;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: &T) -> Quaternion<T> {
                $f(*self, *rhs)
            }
        }
        impl<T: Real> $OpAssign<T> for Quaternion<T> {
            #[doc = $doc]
            #[inline]
            fn $op_assign(&mut self, rhs: T) {
                *self = $f(*self, rhs);
            }
        }
        impl<T: Real> $OpAssign<&T> for Quaternion<T> {
            #[doc = $doc]
            #[inline]
            fn $op_assign(&mut self, rhs: &T) {
                *self = $f(*self, *rhs);
            }
        }
    };
}

scalar_binop!(
    Mul,
    mul,
    MulAssign,
    mul_assign,
    |q: Quaternion<T>, s: T| Quaternion::new(q.r * s, q.i * s, q.j * s, q.k * s),
    "Scalar multiplication `λq` (§V.B.1b; real scalars commute with quaternions)."
);
scalar_binop!(
    Div,
    div,
    DivAssign,
    div_assign,
    |q: Quaternion<T>, s: T| Quaternion::new(q.r / s, q.i / s, q.j / s, q.k / s),
    "Division of every component by a real scalar. Dividing by zero gives infinite or NaN \
     components."
);
scalar_binop!(
    Add,
    add,
    AddAssign,
    add_assign,
    |q: Quaternion<T>, s: T| Quaternion::new(q.r + s, q.i, q.j, q.k),
    "Adds a real number to the scalar part."
);
scalar_binop!(
    Sub,
    sub,
    SubAssign,
    sub_assign,
    |q: Quaternion<T>, s: T| Quaternion::new(q.r - s, q.i, q.j, q.k),
    "Subtracts a real number from the scalar part."
);

/// Implements `t op Q` for the concrete scalar types (the orphan rule rules out a generic
/// impl), for all value/reference combinations.
macro_rules! scalar_lhs_ops {
    ($t:ty) => {
        scalar_lhs_ops!(@op $t, Mul, mul, |s: $t, q: Quaternion<$t>| q * s,
            "Scalar multiplication `λq` (equal to `qλ`).");
        scalar_lhs_ops!(@op $t, Add, add, |s: $t, q: Quaternion<$t>| q + s,
            "Adds the quaternion to a real number.");
        scalar_lhs_ops!(@op $t, Sub, sub, |s: $t, q: Quaternion<$t>| -q + s,
            "Subtracts the quaternion from a real number.");
        scalar_lhs_ops!(@op $t, Div, div, |s: $t, q: Quaternion<$t>| q.inv() * s,
            "The quotient `λ / q = λ q⁻¹` of a real number by a quaternion (left and right \
             quotients agree because `λ` is real). Zero `q` gives NaN components.");
    };
    (@op $t:ty, $Op:ident, $op:ident, $f:expr, $doc:literal) => {
        impl $Op<Quaternion<$t>> for $t {
            type Output = Quaternion<$t>;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: Quaternion<$t>) -> Quaternion<$t> {
                $f(self, rhs)
            }
        }
        impl $Op<&Quaternion<$t>> for $t {
            type Output = Quaternion<$t>;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: &Quaternion<$t>) -> Quaternion<$t> {
                $f(self, *rhs)
            }
        }
        impl $Op<Quaternion<$t>> for &$t {
            type Output = Quaternion<$t>;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: Quaternion<$t>) -> Quaternion<$t> {
                $f(*self, rhs)
            }
        }
        impl $Op<&Quaternion<$t>> for &$t {
            type Output = Quaternion<$t>;
            #[doc = $doc]
            #[inline]
            fn $op(self, rhs: &Quaternion<$t>) -> Quaternion<$t> {
                $f(*self, *rhs)
            }
        }
    };
}
scalar_lhs_ops!(f32);
scalar_lhs_ops!(f64);

impl<T: Real> Neg for Quaternion<T> {
    type Output = Self;
    /// Componentwise negation `−q`.
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.r, -self.i, -self.j, -self.k)
    }
}

impl<T: Real> Neg for &Quaternion<T> {
    type Output = Quaternion<T>;
    /// Componentwise negation `−q`.
    #[inline]
    fn neg(self) -> Quaternion<T> {
        -*self
    }
}

impl<T: Real> Sum for Quaternion<T> {
    /// The sum of the quaternions (`0` for an empty iterator).
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::zero(), |a, b| a + b)
    }
}

impl<'a, T: Real> Sum<&'a Self> for Quaternion<T> {
    /// The sum of the quaternions (`0` for an empty iterator).
    fn sum<I: Iterator<Item = &'a Self>>(iter: I) -> Self {
        iter.fold(Self::zero(), |a, b| a + b)
    }
}

impl<T: Real> Product for Quaternion<T> {
    /// The Hamilton product `q₁ q₂ … qₙ` in iteration order (`1` for an empty iterator).
    fn product<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::one(), |a, b| a * b)
    }
}

impl<'a, T: Real> Product<&'a Self> for Quaternion<T> {
    /// The Hamilton product `q₁ q₂ … qₙ` in iteration order (`1` for an empty iterator).
    fn product<I: Iterator<Item = &'a Self>>(iter: I) -> Self {
        iter.fold(Self::one(), |a, b| a * b)
    }
}

// ---------------------------------------------------------------------------------------
// Conversions.
// ---------------------------------------------------------------------------------------

impl<T: Real> From<T> for Quaternion<T> {
    /// The real quaternion `r + 0i + 0j + 0k`.
    #[inline]
    fn from(r: T) -> Self {
        Self::from_real(r)
    }
}

impl<T: Real> From<[T; 4]> for Quaternion<T> {
    /// From `[r, i, j, k]` (scalar first).
    #[inline]
    fn from(a: [T; 4]) -> Self {
        Self::from_array(a)
    }
}

impl<T: Real> From<Quaternion<T>> for [T; 4] {
    /// To `[r, i, j, k]` (scalar first).
    #[inline]
    fn from(q: Quaternion<T>) -> Self {
        q.to_array()
    }
}

macro_rules! glam_conversions {
    ($t:ty, $Vec4:ident, $Quat:ident) => {
        impl From<glam::$Vec4> for Quaternion<$t> {
            #[doc = concat!("From a plain 4-vector: `(x, y, z, w)` ↦ `(r, i, j, k)` = `x + y i + z j + w k` (scalar first, the struct's layout; *not* the [`glam::", stringify!($Quat), "`] order).")]
            #[inline]
            fn from(v: glam::$Vec4) -> Self {
                Self::new(v.x, v.y, v.z, v.w)
            }
        }
        impl From<Quaternion<$t>> for glam::$Vec4 {
            #[doc = concat!("To a plain 4-vector: `(r, i, j, k)` ↦ `(x, y, z, w)` (scalar in `x`; *not* the [`glam::", stringify!($Quat), "`] order).")]
            #[inline]
            fn from(q: Quaternion<$t>) -> Self {
                Self::new(q.r, q.i, q.j, q.k)
            }
        }
        impl From<glam::$Quat> for Quaternion<$t> {
            #[doc = concat!("From glam's quaternion, which stores `(x, y, z, w)` with the scalar in `w`: `r = w`, `i = x`, `j = y`, `k = z`. Exact; [`glam::", stringify!($Quat), "`]'s product agrees with the Hamilton product.")]
            #[inline]
            fn from(q: glam::$Quat) -> Self {
                Self::new(q.w, q.x, q.y, q.z)
            }
        }
        impl From<Quaternion<$t>> for glam::$Quat {
            #[doc = concat!("To glam's quaternion: `x = i`, `y = j`, `z = k`, `w = r`. Exact and not normalised (glam's rotation methods expect unit quaternions; use [`Quaternion::normalize`] first).")]
            #[inline]
            fn from(q: Quaternion<$t>) -> Self {
                Self::from_xyzw(q.i, q.j, q.k, q.r)
            }
        }
    };
}
glam_conversions!(f32, Vec4, Quat);
glam_conversions!(f64, DVec4, DQuat);

// ---------------------------------------------------------------------------------------
// Formatting.
// ---------------------------------------------------------------------------------------

impl<T: Real> fmt::Display for Quaternion<T> {
    /// Writes `r ± |i|i ± |j|j ± |k|k`, e.g. `1 + 2i - 3j + 0.5k`, with ASCII `-` for
    /// negative (sign-bit set) vector components. A precision (`{:.3}`) applies to every
    /// component; width, fill and the other flags are ignored.
    ///
    /// ```
    /// use fractal_core::Quaternion64;
    /// let q = Quaternion64::new(1.0, 2.0, -3.0, 0.5);
    /// assert_eq!(q.to_string(), "1 + 2i - 3j + 0.5k");
    /// assert_eq!(format!("{q:.2}"), "1.00 + 2.00i - 3.00j + 0.50k");
    /// ```
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let precision = f.precision();
        let write_num = |f: &mut fmt::Formatter<'_>, x: T| match precision {
            Some(p) => write!(f, "{x:.p$}"),
            None => write!(f, "{x}"),
        };
        write_num(f, self.r)?;
        for (c, unit) in [(self.i, 'i'), (self.j, 'j'), (self.k, 'k')] {
            if c.is_sign_negative() && !c.is_nan() {
                f.write_str(" - ")?;
                write_num(f, -c)?;
            } else {
                f.write_str(" + ")?;
                write_num(f, c)?;
            }
            write!(f, "{unit}")?;
        }
        Ok(())
    }
}
