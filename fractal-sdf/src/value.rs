//! One body of arithmetic for a point and for a batch of lanes.
//!
//! Every node of this crate writes its distance once, generic over [`Value`], and the
//! point form ([`Sdf::distance`](crate::Sdf::distance), `F = f32`) and the lane form
//! ([`Sdf::distance_lanes`](crate::Sdf::distance_lanes), `F = `[`Lanes`]) are that one
//! body instantiated twice. [`Lanes`] applies each operation lane by lane with the same
//! `f32` operation, in the same order, with no fused multiply-add, so the two forms give the
//! same bits by construction (the tests check it for every node), NaNs aside: a NaN is a
//! NaN in both forms, but Rust leaves its sign and payload unspecified, and they were seen
//! to differ between builds. Functions without a
//! vector form (`sin`, `atan2`, a fractal's orbit) go through [`Value::map`], which calls the
//! same scalar function on each lane.

// Lane loops index several arrays with one counter; iterator chains would hide that.
#![allow(clippy::needless_range_loop)]

use core::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use glam::{Vec2, Vec3};

use crate::Sdf;
use crate::shape2d::Sdf2;

/// The number of points in one batch of [`Lanes`].
pub const LANES: usize = 16;

/// [`LANES`] `f32` values processed together; every operation is lane by lane.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub struct Lanes(pub [f32; LANES]);

/// A comparison result per lane of [`Lanes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(transparent)]
pub struct Mask(pub [bool; LANES]);

/// The truth values of comparisons: `bool` for a point, [`Mask`] for lanes.
pub trait Truth: Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {}
impl Truth for bool {}
impl Truth for Mask {}

/// The arithmetic a distance is written in: `f32` for one point, [`Lanes`] for a batch.
///
/// The lane implementation performs the `f32` operation of the same name on each lane, so
/// code written once over `F: Value` gives the same bits in both forms.
pub trait Value:
    Copy
    + core::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The comparison result type.
    type Mask: Truth;

    /// `v` in every lane.
    fn splat(v: f32) -> Self;
    /// `√x` (correctly rounded, as `f32::sqrt`).
    fn sqrt(self) -> Self;
    /// `|x|`.
    fn abs(self) -> Self;
    /// `f32::min` per lane (a NaN operand yields the other operand).
    fn min(self, other: Self) -> Self;
    /// `f32::max` per lane.
    fn max(self, other: Self) -> Self;
    /// `⌊x⌋`.
    fn floor(self) -> Self;
    /// Rounds half away from zero (`f32::round`).
    fn round(self) -> Self;
    /// `-1`, `0` or `1` by the sign of `x` (GLSL's `sign`; `0` for `±0`, NaN for NaN).
    fn sign(self) -> Self;
    /// `self < other`.
    fn lt(self, other: Self) -> Self::Mask;
    /// `self <= other`.
    fn le(self, other: Self) -> Self::Mask;
    /// `if mask { a } else { b }`, lane by lane.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
    /// `f(x)` lane by lane, for functions without a vector form.
    fn map(self, f: impl Fn(f32) -> f32) -> Self;
    /// `f(x, y)` lane by lane.
    fn map2(self, other: Self, f: impl Fn(f32, f32) -> f32) -> Self;
    /// `f(p)` for the point of each lane; the building block of nodes whose distance has no
    /// lane form (a fractal's orbit, a user shape).
    fn map_point(p: V3<Self>, f: impl Fn(Vec3) -> f32) -> Self;
    /// The distance of `shape` at `p`: [`Sdf::distance`] for a point,
    /// [`Sdf::distance_lanes`] for lanes. This is how a combinator evaluates its children.
    fn eval<S: Sdf + ?Sized>(shape: &S, p: V3<Self>) -> Self;
    /// The distance of the 2D shape `shape` at `p`: [`Sdf2::distance`] for a point,
    /// [`Sdf2::distance_lanes`] for lanes (how extrusion and revolution evaluate theirs).
    fn eval2<S: Sdf2 + ?Sized>(shape: &S, p: V2<Self>) -> Self;

    /// `min(max(x, lo), hi)`.
    #[inline(always)]
    fn clamp(self, lo: f32, hi: f32) -> Self {
        self.max(Self::splat(lo)).min(Self::splat(hi))
    }
    /// `x²`.
    #[inline(always)]
    fn square(self) -> Self {
        self * self
    }
    /// `f32::sin` per lane.
    #[inline(always)]
    fn sin(self) -> Self {
        self.map(f32::sin)
    }
    /// `f32::cos` per lane.
    #[inline(always)]
    fn cos(self) -> Self {
        self.map(f32::cos)
    }
    /// `f32::atan2(self, x)` per lane.
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        self.map2(x, f32::atan2)
    }
    /// `f32::exp` per lane.
    #[inline(always)]
    fn exp(self) -> Self {
        self.map(f32::exp)
    }
    /// `f32::ln` per lane.
    #[inline(always)]
    fn ln(self) -> Self {
        self.map(f32::ln)
    }
    /// `f32::powf` per lane.
    #[inline(always)]
    fn powf(self, e: f32) -> Self {
        self.map(|x| x.powf(e))
    }
}

impl Value for f32 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f32) -> Self {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Self::abs(self)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        Self::min(self, other)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        Self::max(self, other)
    }
    #[inline(always)]
    fn floor(self) -> Self {
        Self::floor(self)
    }
    #[inline(always)]
    fn round(self) -> Self {
        Self::round(self)
    }
    #[inline(always)]
    fn sign(self) -> Self {
        sign(self)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn select(mask: bool, a: Self, b: Self) -> Self {
        if mask { a } else { b }
    }
    #[inline(always)]
    fn map(self, f: impl Fn(Self) -> Self) -> Self {
        f(self)
    }
    #[inline(always)]
    fn map2(self, other: Self, f: impl Fn(Self, Self) -> Self) -> Self {
        f(self, other)
    }
    #[inline(always)]
    fn map_point(p: V3<Self>, f: impl Fn(Vec3) -> Self) -> Self {
        f(Vec3::new(p.x, p.y, p.z))
    }
    #[inline(always)]
    fn eval<S: Sdf + ?Sized>(shape: &S, p: V3<Self>) -> Self {
        shape.distance(Vec3::new(p.x, p.y, p.z))
    }
    #[inline(always)]
    fn eval2<S: Sdf2 + ?Sized>(shape: &S, p: V2<Self>) -> Self {
        shape.distance(Vec2::new(p.x, p.y))
    }
}

#[inline(always)]
fn sign(x: f32) -> f32 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x * 0.0 // ±0 stays 0, NaN stays NaN
    }
}

impl Lanes {
    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f32; LANES] {
        self.0
    }

    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        let mut out = [0.0; LANES];
        for i in 0..LANES {
            out[i] = f(self.0[i], o.0[i]);
        }
        Self(out)
    }
}

macro_rules! lane_binary {
    ($($tr:ident $f:ident $op:tt),*) => {$(
        impl $tr for Lanes {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                self.zip(o, |a, b| a $op b)
            }
        }
    )*};
}
lane_binary!(Add add +, Sub sub -, Mul mul *, Div div /);

impl Neg for Lanes {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

impl BitAnd for Mask {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        let mut out = [false; LANES];
        for i in 0..LANES {
            out[i] = self.0[i] & o.0[i];
        }
        Self(out)
    }
}

impl BitOr for Mask {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        let mut out = [false; LANES];
        for i in 0..LANES {
            out[i] = self.0[i] | o.0[i];
        }
        Self(out)
    }
}

impl Not for Mask {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        let mut out = [false; LANES];
        for i in 0..LANES {
            out[i] = !self.0[i];
        }
        Self(out)
    }
}

impl Value for Lanes {
    type Mask = Mask;
    #[inline(always)]
    fn splat(v: f32) -> Self {
        Self([v; LANES])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(f32::sqrt)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(f32::abs)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        self.zip(other, f32::min)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        self.zip(other, f32::max)
    }
    #[inline(always)]
    fn floor(self) -> Self {
        self.map(f32::floor)
    }
    #[inline(always)]
    fn round(self) -> Self {
        self.map(f32::round)
    }
    #[inline(always)]
    fn sign(self) -> Self {
        self.map(sign)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> Mask {
        let mut out = [false; LANES];
        for i in 0..LANES {
            out[i] = self.0[i] < other.0[i];
        }
        Mask(out)
    }
    #[inline(always)]
    fn le(self, other: Self) -> Mask {
        let mut out = [false; LANES];
        for i in 0..LANES {
            out[i] = self.0[i] <= other.0[i];
        }
        Mask(out)
    }
    #[inline(always)]
    fn select(mask: Mask, a: Self, b: Self) -> Self {
        let mut out = [0.0; LANES];
        for i in 0..LANES {
            out[i] = if mask.0[i] { a.0[i] } else { b.0[i] };
        }
        Self(out)
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f32) -> f32) -> Self {
        let mut out = [0.0; LANES];
        for i in 0..LANES {
            out[i] = f(self.0[i]);
        }
        Self(out)
    }
    #[inline(always)]
    fn map2(self, other: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        self.zip(other, f)
    }
    #[inline(always)]
    fn map_point(p: V3<Self>, f: impl Fn(Vec3) -> f32) -> Self {
        let mut out = [0.0; LANES];
        for i in 0..LANES {
            out[i] = f(p.lane(i));
        }
        Self(out)
    }
    #[inline(always)]
    fn eval<S: Sdf + ?Sized>(shape: &S, p: V3<Self>) -> Self {
        shape.distance_lanes(&p)
    }
    #[inline(always)]
    fn eval2<S: Sdf2 + ?Sized>(shape: &S, p: V2<Self>) -> Self {
        shape.distance_lanes(&p)
    }
}

/// A 3-vector of [`Value`]s: a point (`V3<f32>`) or [`LANES`] points, one per lane, stored
/// axis by axis (`V3<Lanes>`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V3<F> {
    /// The x coordinates.
    pub x: F,
    /// The y coordinates.
    pub y: F,
    /// The z coordinates.
    pub z: F,
}

impl<F: Value> V3<F> {
    /// The vector `(x, y, z)`.
    #[inline(always)]
    pub fn new(x: F, y: F, z: F) -> Self {
        Self { x, y, z }
    }
    /// The constant vector `v` (in every lane).
    #[inline(always)]
    pub fn splat(v: Vec3) -> Self {
        Self::new(F::splat(v.x), F::splat(v.y), F::splat(v.z))
    }
    /// The dot product, `x·x' + y·y' + z·z'` summed left to right.
    #[inline(always)]
    pub fn dot(self, o: Self) -> F {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// The squared length.
    #[inline(always)]
    pub fn length_squared(self) -> F {
        self.dot(self)
    }
    /// The Euclidean length.
    #[inline(always)]
    pub fn length(self) -> F {
        self.length_squared().sqrt()
    }
    /// The component-wise absolute value.
    #[inline(always)]
    pub fn abs(self) -> Self {
        Self::new(self.x.abs(), self.y.abs(), self.z.abs())
    }
    /// The component-wise maximum with `v`.
    #[inline(always)]
    pub fn max(self, v: F) -> Self {
        Self::new(self.x.max(v), self.y.max(v), self.z.max(v))
    }
    /// The component-wise minimum with `v`.
    #[inline(always)]
    pub fn min(self, v: F) -> Self {
        Self::new(self.x.min(v), self.y.min(v), self.z.min(v))
    }
    /// The largest component.
    #[inline(always)]
    pub fn max_element(self) -> F {
        self.x.max(self.y).max(self.z)
    }
    /// The smallest component.
    #[inline(always)]
    pub fn min_element(self) -> F {
        self.x.min(self.y).min(self.z)
    }
    /// Every component times `s`.
    #[inline(always)]
    pub fn scale(self, s: F) -> Self {
        Self::new(self.x * s, self.y * s, self.z * s)
    }
    /// `f` applied to each component.
    #[inline(always)]
    pub fn map(self, f: impl Fn(F) -> F) -> Self {
        Self::new(f(self.x), f(self.y), f(self.z))
    }
}

impl<F: Value> Add for V3<F> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<F: Value> Sub for V3<F> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<F: Value> Mul for V3<F> {
    type Output = Self;
    /// The component-wise product.
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self::new(self.x * o.x, self.y * o.y, self.z * o.z)
    }
}

impl<F: Value> Neg for V3<F> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y, -self.z)
    }
}

impl From<Vec3> for V3<f32> {
    #[inline(always)]
    fn from(v: Vec3) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

impl From<V3<f32>> for Vec3 {
    #[inline(always)]
    fn from(v: V3<f32>) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

impl V3<Lanes> {
    /// The point of lane `i` (`i < LANES`; larger indices wrap modulo [`LANES`]).
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Vec3 {
        let i = i % LANES;
        Vec3::new(self.x.0[i], self.y.0[i], self.z.0[i])
    }

    /// Gathers up to [`LANES`] points; missing lanes repeat the last point (or the origin
    /// when `points` is empty), so every lane holds a valid point.
    #[inline]
    pub fn gather(points: &[Vec3]) -> Self {
        let mut x = [0.0; LANES];
        let mut y = [0.0; LANES];
        let mut z = [0.0; LANES];
        let last = points.last().copied().unwrap_or(Vec3::ZERO);
        for i in 0..LANES {
            let p = points.get(i).copied().unwrap_or(last);
            x[i] = p.x;
            y[i] = p.y;
            z[i] = p.z;
        }
        Self::new(Lanes(x), Lanes(y), Lanes(z))
    }
}

/// A 2-vector of [`Value`]s: a point of the plane (`V2<f32>`) or [`LANES`] of them
/// (`V2<Lanes>`), the argument of the 2D shapes ([`Sdf2`]) that extrusion and revolution
/// lift to 3D.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V2<F> {
    /// The x coordinates.
    pub x: F,
    /// The y coordinates.
    pub y: F,
}

impl<F: Value> V2<F> {
    /// The vector `(x, y)`.
    #[inline(always)]
    pub fn new(x: F, y: F) -> Self {
        Self { x, y }
    }
    /// The constant vector `v` (in every lane).
    #[inline(always)]
    pub fn splat(v: Vec2) -> Self {
        Self::new(F::splat(v.x), F::splat(v.y))
    }
    /// The dot product, `x·x' + y·y'`.
    #[inline(always)]
    pub fn dot(self, o: Self) -> F {
        self.x * o.x + self.y * o.y
    }
    /// The squared length.
    #[inline(always)]
    pub fn length_squared(self) -> F {
        self.dot(self)
    }
    /// The Euclidean length.
    #[inline(always)]
    pub fn length(self) -> F {
        self.length_squared().sqrt()
    }
    /// The component-wise absolute value.
    #[inline(always)]
    pub fn abs(self) -> Self {
        Self::new(self.x.abs(), self.y.abs())
    }
    /// The component-wise maximum with `v`.
    #[inline(always)]
    pub fn max(self, v: F) -> Self {
        Self::new(self.x.max(v), self.y.max(v))
    }
    /// The larger component.
    #[inline(always)]
    pub fn max_element(self) -> F {
        self.x.max(self.y)
    }
    /// Every component times `s`.
    #[inline(always)]
    pub fn scale(self, s: F) -> Self {
        Self::new(self.x * s, self.y * s)
    }
}

impl<F: Value> Add for V2<F> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y)
    }
}

impl<F: Value> Sub for V2<F> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y)
    }
}

impl From<Vec2> for V2<f32> {
    #[inline(always)]
    fn from(v: Vec2) -> Self {
        Self::new(v.x, v.y)
    }
}

impl V2<Lanes> {
    /// The point of lane `i` (`i < LANES`; larger indices wrap modulo [`LANES`]).
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Vec2 {
        let i = i % LANES;
        Vec2::new(self.x.0[i], self.y.0[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_matches_glsl() {
        assert_eq!(sign(2.0), 1.0);
        assert_eq!(sign(-0.5), -1.0);
        assert_eq!(sign(0.0), 0.0);
        assert!(sign(f32::NAN).is_nan());
    }

    #[test]
    fn lanes_repeat_scalar_operations() {
        let mut a = Lanes::splat(0.5);
        a.0[..8].copy_from_slice(&[1.0, -2.0, 3.5, 0.0, -0.0, 7.0, f32::NAN, 1e-30]);
        let b = Lanes::splat(0.75);
        type Op = fn(f32, f32) -> f32;
        let ops: [(Lanes, Op); 4] = [
            (a + b, |x, y| x + y),
            (a - b, |x, y| x - y),
            (a * b, |x, y| x * y),
            (a.min(b), f32::min),
        ];
        for (lanes, f) in ops {
            for i in 0..LANES {
                assert_eq!(lanes.0[i].to_bits(), f(a.0[i], b.0[i]).to_bits());
            }
        }
        let s = Lanes::select(a.lt(b), a, b);
        assert_eq!(s.0[0], 0.75);
        assert_eq!(s.0[1], -2.0);
    }

    #[test]
    fn gather_pads_with_the_last_point() {
        let p = V3::gather(&[Vec3::X, Vec3::Y]);
        assert_eq!(p.lane(0), Vec3::X);
        assert_eq!(p.lane(LANES - 1), Vec3::Y);
        assert_eq!(V3::gather(&[]).lane(3), Vec3::ZERO);
    }
}
