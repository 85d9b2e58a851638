//! The one error type of fractal-core.

/// Everything that can go wrong in fractal-core.
///
/// Every public function that takes data it cannot trust (sizes, scales, polynomials, palettes)
/// returns `Result<_, Error>` instead of panicking; sizes are checked against the documented
/// limits before anything is allocated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter that must be a finite number was NaN or infinite.
    #[error("parameter `{name}` must be finite, got {value}")]
    NonFinite {
        /// The parameter's name.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A parameter was finite but outside the range it must lie in.
    #[error("parameter `{name}` = {value} is out of range: {expected}")]
    OutOfRange {
        /// The parameter's name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the parameter must satisfy, in words.
        expected: &'static str,
    },
    /// An image or buffer size was zero or larger than the documented limit.
    #[error("size {width} x {height} is invalid: {reason}")]
    InvalidSize {
        /// Width in pixels (or samples).
        width: u64,
        /// Height in pixels (or samples).
        height: u64,
        /// Why the size was refused.
        reason: &'static str,
    },
    /// A polynomial for Newton's method had no roots, or two of its roots coincide.
    #[error("invalid polynomial: {0}")]
    InvalidPolynomial(&'static str),
    /// A palette had no stops, stops out of order, or non-finite colours.
    #[error("invalid palette: {0}")]
    InvalidPalette(&'static str),
    /// An operation is not defined for this family of fractals.
    #[error("unsupported: {0}")]
    Unsupported(&'static str),
    /// An orbit left every bounded region: an attractor whose parameters have no attractor,
    /// or an ODE step so large that the integration blew up.
    #[error("the orbit diverged at step {step}")]
    Diverged {
        /// The step at which the orbit became non-finite or left the documented bound.
        step: u64,
    },
    /// Two buffers that must have the same size did not.
    #[error("size mismatch: {0}")]
    SizeMismatch(&'static str),
    /// Writing an image file failed.
    #[error("image output failed: {0}")]
    Image(String),
}

/// Checks that `value` is finite, naming it in the error otherwise.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}
