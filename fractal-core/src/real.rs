//! The floating-point types the kernels are generic over.

use core::fmt::{Debug, Display};
use core::iter::Sum;

use num_traits::{Float, FloatConst};

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// `f32` or `f64`: the scalar type of a kernel.
///
/// The f64 path is for depth on the CPU; the f32 path is the one the WGSL kernels of
/// fractal-gpu mirror operation for operation. The trait is sealed: the kernels'
/// determinism guarantees are stated for IEEE-754 binary32 and binary64 only.
pub trait Real:
    Float + FloatConst + Debug + Display + Default + Sum + Send + Sync + 'static + sealed::Sealed
{
    /// Converts an `f64` parameter to this type (rounding to nearest for `f32`).
    fn from_f64(value: f64) -> Self;
    /// Widens (or copies) this value to `f64`.
    fn to_f64(self) -> f64;
}

impl Real for f32 {
    #[inline(always)]
    fn from_f64(value: f64) -> Self {
        value as Self
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
}

impl Real for f64 {
    #[inline(always)]
    fn from_f64(value: f64) -> Self {
        value
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
}
