//! The Mandelbulb: White and Nylander's triplex power `z ↦ zⁿ + p` (2009).

use super::{
    EARLY_OUT_MARGIN, ROUNDING_MARGIN, bailout, bounded_exit, early_out_radius, escaped_exit,
    finite, iteration_count, level_weight,
};
use crate::{DistanceBound, DistanceEstimator, Error, Estimate, Real};

/// Largest Mandelbulb power accepted.
const MAX_POWER: f64 = 64.0;

/// The Mandelbulb of power `n` (Daniel White and Paul Nylander, 2009): the points `p` whose
/// orbit under `z ↦ zⁿ + p` stays bounded, with the triplex power of spherical coordinates
///
/// `zⁿ = rⁿ (sin nθ cos nφ, sin nθ sin nφ, cos nθ)`, `r = |z|`, `θ = acos(z_z / r)`,
/// `φ = atan2(z_y, z_x)`.
///
/// # Iteration
///
/// `z₀ = p`, `dr₀ = 1`; for `k = 0, 1, …` the orbit escapes at `k` when `|zₖ| > R`, is
/// bounded when `k` reaches the iteration count `N`, and otherwise steps
/// `drₖ₊₁ = n rₖⁿ⁻¹ drₖ + 1`, `zₖ₊₁ = zₖⁿ + p` (at `r = 0` the direction is taken as `θ = 0`,
/// and `zⁿ = 0`). In floating point: `rⁿ⁻¹` by `powf`, `rⁿ = rⁿ⁻¹ · r`, and
/// `zⁿ = (rⁿ sin nθ cos nφ, rⁿ sin nθ sin nφ, rⁿ cos nθ)` multiplied left to right.
///
/// # Distance estimate (exterior)
///
/// `½ r (ln r − n^{k−N} ln R) / dr` at the escape step `k` (the running-derivative form of
/// the potential estimate of White and Nylander 2009, `½ ln r · r / dr`, measured from the
/// `N`-th level set; see [`QuaternionJulia`](crate::QuaternionJulia) for why), at least
/// `|p| − ρ`, and 0 at points that did not escape. An *exterior* bound, and an approximate
/// one: the triplex power is not holomorphic, so no Koebe bound holds. The default running
/// derivative bounds the stretching of the map in every direction, so rays marched by the
/// estimate do not overstep; White and Nylander's cheaper one underestimates it near the `z`
/// axis (see [`with_strict_derivative`](Self::with_strict_derivative)).
///
/// # Bounding sphere
///
/// `|zⁿ| = |z|ⁿ`, so with `a = |p|`, `|zₖ| ≥ mₖ` where `m₀ = a`, `mₖ₊₁ = mₖⁿ − a`; for
/// `a > 2^{1/(n−1)}` the sequence `mₖ` increases with `k` and with `a`. `ρ` is the smallest
/// `a` (found by bisection, to within rounding) with `mₖ > R` for some `k ≤ N`; it
/// approaches `2^{1/(n−1)}` as `N` grows (for `n = 8`, `2^{1/7} ≈ 1.104`, which the set
/// reaches on the negative `z` axis).
///
/// # Parameters
///
/// | parameter | default | constraint |
/// |---|---|---|
/// | power `n` | 8 | finite, in `(1, 64]` |
/// | iterations `N` | 12 | `≥ 1`; clamped to [`MAX_ITERATIONS_LIMIT`](crate::MAX_ITERATIONS_LIMIT) |
/// | bailout `R` | 2 | finite, in `(0, 65536]`; raised to `2^{1/(n−1)} + ¼` |
///
/// ```
/// use fractal_core::{DistanceEstimator, Mandelbulb};
/// let bulb = Mandelbulb::default();
/// assert!(bulb.contains([0.0f64, 0.0, 0.5]));
/// assert!(!bulb.contains([0.0f64, 0.0, 0.7]));
/// let d: f64 = bulb.distance([0.0, 0.0, 0.7]);
/// assert!(d > 0.0 && d < 0.7 - 0.6498); // the set meets the +z axis at about 0.6498
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mandelbulb {
    power: f64,
    iterations: u32,
    requested_bailout: f64,
    /// The bailout used, after the raise.
    bailout: f64,
    /// Whether the running derivative bounds the Jacobian's norm.
    strict: bool,
    /// The proven bounding radius `ρ` (with the rounding margin).
    bounding: f64,
    /// The early-out radius.
    early_out: f64,
}

impl Default for Mandelbulb {
    fn default() -> Self {
        Self {
            power: Self::DEFAULT_POWER,
            iterations: Self::DEFAULT_ITERATIONS,
            requested_bailout: Self::DEFAULT_BAILOUT,
            bailout: 0.0,
            strict: true,
            bounding: 0.0,
            early_out: 0.0,
        }
        .derive()
    }
}

impl Mandelbulb {
    /// Default power.
    pub const DEFAULT_POWER: f64 = 8.0;
    /// Default iteration count.
    pub const DEFAULT_ITERATIONS: u32 = 12;
    /// Default bailout.
    pub const DEFAULT_BAILOUT: f64 = 2.0;

    /// The Mandelbulb of power `n` with the default iteration count and bailout.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinity, [`Error::OutOfRange`] for `n ≤ 1` (no
    /// bounded fractal: the orbit of infinity is not attracting) or `n > 64`.
    pub fn new(power: f64) -> Result<Self, Error> {
        let power = finite("power", power)?;
        if power <= 1.0 || power > MAX_POWER {
            return Err(Error::OutOfRange {
                name: "power",
                value: power,
                expected: "greater than 1 and at most 64",
            });
        }
        Ok(Self {
            power,
            ..Self::default()
        }
        .derive())
    }

    /// Sets the iteration count `N`.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] when `n` is 0.
    pub fn with_iterations(self, n: u32) -> Result<Self, Error> {
        let iterations = iteration_count(n)?;
        Ok(Self { iterations, ..self }.derive())
    }

    /// Sets the bailout `R` (raised to `2^{1/(n−1)} + ¼`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinity, [`Error::OutOfRange`] outside `(0, 65536]`.
    pub fn with_bailout(self, radius: f64) -> Result<Self, Error> {
        let requested_bailout = bailout("bailout", radius)?;
        Ok(Self {
            requested_bailout,
            ..self
        }
        .derive())
    }

    /// Chooses the running derivative: `true` (default) for
    /// `dr ← n rⁿ⁻¹ max(1, |sin nθ| / sin θ) dr + 1`, `false` for White and Nylander's
    /// `dr ← n rⁿ⁻¹ dr + 1`.
    ///
    /// The triplex power stretches by `n rⁿ⁻¹` along `r` and `θ` but by
    /// `n rⁿ⁻¹ |sin nθ| / sin θ` along `φ` (up to `n` times more near the `z` axis), so only
    /// the second form bounds the norm of the Jacobian of `p ↦ zₖ`. With it the estimate is
    /// smaller near the poles and rays take more steps (sphere tracing to a hit threshold of
    /// 10⁻⁴ took 1.25 times as long in the benchmark; converging to 10⁻¹⁰ took 7 times as many
    /// steps), but no ray of the tests overstepped. With White and Nylander's form, rare rays
    /// overstep the membership surface, by up to about 2·10⁻³ in the tests: choose it for
    /// speed when a rare overshoot is acceptable.
    #[must_use]
    pub fn with_strict_derivative(self, strict: bool) -> Self {
        Self { strict, ..self }
    }

    /// The power `n`.
    #[must_use]
    pub fn power(&self) -> f64 {
        self.power
    }
    /// The iteration count `N`.
    #[must_use]
    pub fn iterations(&self) -> u32 {
        self.iterations
    }

    /// The early-out radius `min(max(2, ρ + ¼), R)`: beyond it the estimate is `|p| − ρ`
    /// without iterating (`ρ` the bounding radius, `R` the escape radius; see the module
    /// docs).
    #[must_use]
    pub fn early_out_radius(&self) -> f64 {
        self.early_out
    }
    /// The bailout used (after the raise).
    #[must_use]
    pub fn bailout(&self) -> f64 {
        self.bailout
    }
    /// Whether the strict running derivative is used (see
    /// [`with_strict_derivative`](Self::with_strict_derivative)).
    #[must_use]
    pub fn strict_derivative(&self) -> bool {
        self.strict
    }

    fn derive(mut self) -> Self {
        let n = self.power;
        let inf = 2f64.powf(1.0 / (n - 1.0));
        self.bailout = self.requested_bailout.max(inf + EARLY_OUT_MARGIN);
        let r = self.bailout;
        let max = self.iterations;
        // Whether every point with |p| = a provably escapes within N steps.
        let escapes = |a: f64| {
            let mut m = a;
            for _ in 0..max {
                let next = m.powf(n) - a;
                if next > r {
                    return true;
                }
                if next <= m || next.is_nan() {
                    return false; // not growing (rounding at the fixed point)
                }
                m = next;
            }
            false
        };
        // escapes(inf) is false (m stays at the fixed point) and escapes(r) is true.
        let (mut lo, mut hi) = (inf, r);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if escapes(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        self.bounding = (hi * ROUNDING_MARGIN).min(r);
        self.early_out = early_out_radius(self.bounding, r);
        self
    }

    fn prepared<T: Real>(&self) -> Prepared<T> {
        let r = T::from_f64(self.bailout);
        let e = T::from_f64(self.early_out);
        Prepared {
            n: T::from_f64(self.power),
            n1: T::from_f64(self.power - 1.0),
            r2: r * r,
            early2: e * e,
            rho: T::from_f64(self.bounding),
            ln_r: T::from_f64(self.bailout.ln()),
            ln_n: T::from_f64(self.power.ln()),
            max: self.iterations,
            strict: self.strict,
        }
    }
}

#[derive(Clone, Copy)]
struct Prepared<T: Real> {
    n: T,
    n1: T,
    r2: T,
    early2: T,
    rho: T,
    ln_r: T,
    ln_n: T,
    max: u32,
    strict: bool,
}

impl<T: Real> Prepared<T> {
    #[inline(always)]
    fn eval(&self, p: [T; 3]) -> (Estimate<T>, bool) {
        if self.strict {
            self.orbit::<true>(p)
        } else {
            self.orbit::<false>(p)
        }
    }

    #[inline(always)]
    #[expect(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "NaN must compare as outside"
    )]
    fn orbit<const STRICT: bool>(&self, p: [T; 3]) -> (Estimate<T>, bool) {
        let [px, py, pz] = p;
        let m0 = px * px + py * py + pz * pz;
        if !(m0 <= self.early2) {
            let r = m0.sqrt();
            let estimate = Estimate {
                distance: r - self.rho,
                iterations: 0,
                trap: r,
            };
            return (estimate, true);
        }
        let one = T::one();
        let mut z = p;
        let mut dr = one;
        let mut trap = m0;
        let mut k = 0;
        loop {
            let r2 = z[0] * z[0] + z[1] * z[1] + z[2] * z[2];
            if r2 < trap {
                trap = r2;
            }
            if !(r2 <= self.r2) {
                let r = r2.sqrt();
                let level = self.ln_r * level_weight(k, self.max, self.ln_n);
                let de = T::from_f64(0.5) * (r.ln() - level) * r / dr;
                return escaped_exit(de, m0.sqrt(), self.rho, k, trap);
            }
            if k >= self.max {
                return bounded_exit(k, trap);
            }
            let r = r2.sqrt();
            let cos_theta = if r > T::zero() {
                (z[2] / r).max(-one).min(one)
            } else {
                one
            };
            let theta = cos_theta.acos() * self.n;
            let phi = z[1].atan2(z[0]) * self.n;
            let rn1 = r.powf(self.n1);
            let zr = rn1 * r;
            let (st, ct) = theta.sin_cos();
            dr = if STRICT {
                // |sin nθ| / sin θ with sin θ = √(x² + y²) / r; its limit on the z axis is n.
                let axis = (z[0] * z[0] + z[1] * z[1]).sqrt();
                let stretch = if axis > T::zero() {
                    let f = st.abs() * r / axis;
                    if f > one { f } else { one }
                } else {
                    self.n
                };
                rn1 * self.n * stretch * dr + one
            } else {
                rn1 * self.n * dr + one
            };
            let (sp, cp) = phi.sin_cos();
            z = [zr * st * cp + px, zr * st * sp + py, zr * ct + pz];
            k += 1;
        }
    }
}

super::escape_time_estimator!(Mandelbulb, "The escape test: `|zₖ| ≤ R` for `k = 0 … N`.");
