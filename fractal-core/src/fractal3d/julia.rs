//! Quaternion Julia sets `q ↦ q² + c` and `q ↦ q³ + c` (§V.C–D of *Exploring 3D Fractal
//! Rendering*; Norton 1982; Hart, Sandin and Kauffman 1989), seen through a 3D slice.

use super::{
    EARLY_OUT_MARGIN, ROUNDING_MARGIN, bailout, bounded_exit, early_out_radius, escaped_exit,
    finite, iteration_count, level_weight,
};
use crate::{DistanceBound, DistanceEstimator, Error, Estimate, Quaternion, Quaternion64, Real};

/// The power of a quaternion Julia map.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum JuliaPower {
    /// `q ↦ q² + c`, derivative `q' ↦ 2 q q'`.
    #[default]
    Square,
    /// `q ↦ q³ + c`, derivative `q' ↦ 3 q² q'`.
    Cube,
}

impl JuliaPower {
    /// The degree: 2 or 3.
    #[must_use]
    pub fn degree(self) -> u32 {
        match self {
            Self::Square => 2,
            Self::Cube => 3,
        }
    }
}

/// A quaternion Julia set `q ↦ q² + c` or `q ↦ q³ + c`, as the 3D slice
/// `{x + y i + z j + w k}` of 4D space with the fourth component `w` fixed (§V.D.b).
///
/// # Iteration
///
/// A point `p = [x, y, z]` starts the orbit at `q₀ = x + y i + z j + w k` with `q₀' = 1`;
/// for `n = 0, 1, …` the orbit escapes at `n` when `|qₙ|² > R²`, is bounded when `n`
/// reaches the iteration count `N`, and otherwise steps
/// `qₙ₊₁ = qₙ² + c` (with [`Quaternion::square`]) or `qₙ₊₁ = qₙ² qₙ + c` (Hamilton products,
/// so that on the complex plane `span{1, i}` the orbit is bit for bit that of
/// [`Julia`](crate::Julia) for [`Mandelbrot`](crate::Mandelbrot) and
/// [`Multibrot`](crate::Multibrot) power 3).
///
/// # Distance estimate (exterior)
///
/// `½ |qₙ| (ln|qₙ| − d^{n−N} ln R) / |qₙ'|` at the escape step `n`, `d` the degree.
///
/// For `n ≪ N` this is the classic `½ |q| ln|q| / |q'|` (Hart, Sandin and Kauffman,
/// "Ray tracing deterministic 3-D fractals", SIGGRAPH 1989, after the Koebe bound for complex
/// Julia sets; §V.D.d of the seed text), changed by the relative amount
/// `d^{n−N} ln R / ln|qₙ|`. The correction makes it the same estimate `½ G / |∇G|` for the
/// potential `G = (ln|q_N| − ln R) / d^N` of the surface `|q_N| = R` that
/// [`contains`](DistanceEstimator::contains) describes (exact for `n = N`; for orbits that
/// escaped earlier it extrapolates `ln|q_N| ≈ d^{N−n} ln|qₙ|`). The classic form estimates
/// the distance to the limit set instead and does not vanish on that surface (it is
/// `½ R ln R / |q_N'|` there): rays marched by it overstepped the surface by up to 7·10⁻³
/// for the defaults, against none with the correction (see the tests).
///
/// Only `|q'|` enters, and the quaternion norm is
/// multiplicative, so `|2 q q'| = 2 |q| |q'|` and `|3 q² q'| = 3 |q|² |q'|`: the derivative is
/// carried as the real number `|q'|²`, updated by `4 |q|²` or `9 |q|⁴` per step, which is
/// the same quantity as the quaternion recurrence without its 16 products (`|q'|²` may
/// overflow to `+∞` deep in the iteration; the estimate is then 0, a valid bound). The value
/// is at least `|q₀| − ρ` (below) and is 0 at points that did not escape. It is an
/// *exterior* bound, and an approximate one: for quaternions the Koebe theorem does not
/// apply.
///
/// # Bounding sphere
///
/// With `a = |q₀|`, `|qₙ| ≥ mₙ` where `m₀ = a`, `mₙ₊₁ = mₙᵈ − |c|`. So every point with
/// `a > ρ = g^N(R)`, `g(x) = (x + |c|)^{1/d}`, escapes within `N` steps; `ρ` decreases with
/// `N` towards the radius `ρ∞`, the root of `xᵈ − x = |c|` beyond which orbits escape.
/// Outside the radius `min(max(2, ρ + ¼), R)` the estimate is `|q₀| − ρ` without iterating.
///
/// # Parameters
///
/// | parameter | default | constraint |
/// |---|---|---|
/// | `c` | `−0.45 + 0.447i + 0.181j + 0.306k` (FIG. 15 of the seed text) | finite |
/// | power | [`JuliaPower::Square`] | |
/// | slice `w` | 0 | finite |
/// | escape radius `R` | 4 | finite, in `(0, 65536]`; raised to `max(2, |c|, ρ∞ + ¼)` |
/// | iterations `N` | 12 | `≥ 1`; clamped to [`MAX_ITERATIONS_LIMIT`](crate::MAX_ITERATIONS_LIMIT) |
///
/// ```
/// use fractal_core::{DistanceEstimator, QuaternionJulia};
/// let j = QuaternionJulia::default();
/// assert!(j.contains([0.0, 0.0, 0.0]));
/// assert!(!DistanceEstimator::<f64>::contains(&j, [1.5, 0.0, 0.0]));
/// // Far away the estimate is the distance to the proven bounding sphere.
/// let rho: f64 = j.bounding_radius().unwrap();
/// assert_eq!(j.distance([10.0, 0.0, 0.0]), 10.0 - rho);
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuaternionJulia {
    c: Quaternion64,
    power: JuliaPower,
    slice: f64,
    requested_radius: f64,
    iterations: u32,
    /// The escape radius used, after the raise.
    escape_radius: f64,
    /// The proven bounding radius `ρ` (with the rounding margin).
    bounding: f64,
    /// The early-out radius.
    early_out: f64,
}

impl Default for QuaternionJulia {
    fn default() -> Self {
        Self {
            c: Self::DEFAULT_C,
            power: JuliaPower::Square,
            slice: 0.0,
            requested_radius: Self::DEFAULT_ESCAPE_RADIUS,
            iterations: Self::DEFAULT_ITERATIONS,
            escape_radius: 0.0,
            bounding: 0.0,
            early_out: 0.0,
        }
        .derive()
    }
}

impl QuaternionJulia {
    /// The parameter of FIG. 15 of the seed text, `c = −0.45 + 0.447i + 0.181j + 0.306k`.
    pub const DEFAULT_C: Quaternion64 = Quaternion64::new(-0.45, 0.447, 0.181, 0.306);
    /// Default escape radius.
    pub const DEFAULT_ESCAPE_RADIUS: f64 = 4.0;
    /// Default iteration count (FIG. 15 shows 10 to 15).
    pub const DEFAULT_ITERATIONS: u32 = 12;

    /// The Julia set of `q ↦ q² + c` with the default slice, radius and iteration count.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when a component of `c` is NaN or infinite.
    pub fn new(c: Quaternion64) -> Result<Self, Error> {
        finite("c.r", c.r)?;
        finite("c.i", c.i)?;
        finite("c.j", c.j)?;
        finite("c.k", c.k)?;
        Ok(Self {
            c,
            ..Self::default()
        }
        .derive())
    }

    /// Sets the power (square or cube).
    #[must_use]
    pub fn with_power(self, power: JuliaPower) -> Self {
        Self { power, ..self }.derive()
    }

    /// Sets the fourth component `w` (the coefficient of `k`) of the 3D slice.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when `w` is NaN or infinite.
    pub fn with_slice(self, w: f64) -> Result<Self, Error> {
        let slice = finite("slice", w)?;
        Ok(Self { slice, ..self })
    }

    /// Sets the escape radius `R` (raised to `max(2, |c|, ρ∞ + ¼)`, see the type docs).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinity, [`Error::OutOfRange`] outside
    /// `(0, 65536]`.
    pub fn with_escape_radius(self, radius: f64) -> Result<Self, Error> {
        let requested_radius = bailout("escape_radius", radius)?;
        Ok(Self {
            requested_radius,
            ..self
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

    /// The parameter `c`.
    #[must_use]
    pub fn c(&self) -> Quaternion64 {
        self.c
    }
    /// The power.
    #[must_use]
    pub fn power(&self) -> JuliaPower {
        self.power
    }
    /// The fourth component `w` of the slice.
    #[must_use]
    pub fn slice(&self) -> f64 {
        self.slice
    }
    /// The escape radius used (after the raise).
    #[must_use]
    pub fn escape_radius(&self) -> f64 {
        self.escape_radius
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

    /// Recomputes the derived radii.
    fn derive(mut self) -> Self {
        let d = f64::from(self.power.degree());
        let cn = self.c.norm();
        let root = |x: f64| if d == 2.0 { x.sqrt() } else { x.cbrt() };
        // ρ∞: the fixed point of g(x) = (x + |c|)^{1/d} approached from above (g is a
        // contraction there, g' ≤ 1/d), so this stops within a few dozen steps.
        let mut inf = cn.max(2.0);
        for _ in 0..4096 {
            let next = root(inf + cn);
            if next >= inf {
                break;
            }
            inf = next;
        }
        self.escape_radius = self
            .requested_radius
            .max(2.0)
            .max(cn)
            .max(inf + EARLY_OUT_MARGIN);
        let mut rho = self.escape_radius;
        for _ in 0..self.iterations {
            let next = root(rho + cn);
            if next >= rho {
                break;
            }
            rho = next;
        }
        self.bounding = rho * ROUNDING_MARGIN;
        self.early_out = early_out_radius(self.bounding, self.escape_radius);
        self
    }

    fn prepared<T: Real>(&self) -> Prepared<T> {
        let r = T::from_f64(self.escape_radius);
        let e = T::from_f64(self.early_out);
        Prepared {
            c: Quaternion::new(
                T::from_f64(self.c.r),
                T::from_f64(self.c.i),
                T::from_f64(self.c.j),
                T::from_f64(self.c.k),
            ),
            w: T::from_f64(self.slice),
            r2: r * r,
            early2: e * e,
            rho: T::from_f64(self.bounding),
            ln_r2: T::from_f64((self.escape_radius * self.escape_radius).ln()),
            ln_d: T::from_f64(f64::from(self.power.degree()).ln()),
            n: self.iterations,
            cube: self.power == JuliaPower::Cube,
        }
    }
}

/// The parameters converted to `T`, hoisted out of batch loops.
#[derive(Clone, Copy)]
struct Prepared<T: Real> {
    c: Quaternion<T>,
    w: T,
    r2: T,
    early2: T,
    rho: T,
    ln_r2: T,
    ln_d: T,
    n: u32,
    cube: bool,
}

impl<T: Real> Prepared<T> {
    #[inline(always)]
    fn eval(&self, p: [T; 3]) -> (Estimate<T>, bool) {
        if self.cube {
            self.orbit::<true>(p)
        } else {
            self.orbit::<false>(p)
        }
    }

    /// The orbit of `p`: the estimate and whether it escaped.
    #[inline(always)]
    #[expect(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "NaN must compare as outside"
    )]
    fn orbit<const CUBE: bool>(&self, [x, y, z]: [T; 3]) -> (Estimate<T>, bool) {
        let mut q = Quaternion::new(x, y, z, self.w);
        let m0 = q.norm_sqr();
        if !(m0 <= self.early2) {
            let r = m0.sqrt();
            let estimate = Estimate {
                distance: r - self.rho,
                iterations: 0,
                trap: r,
            };
            return (estimate, true);
        }
        let four = T::from_f64(4.0);
        let nine = T::from_f64(9.0);
        let mut dr2 = T::one();
        let mut trap = m0;
        let mut n = 0;
        loop {
            let m2 = q.norm_sqr();
            if m2 < trap {
                trap = m2;
            }
            if !(m2 <= self.r2) {
                // ½ |q| (ln|q| − d^(n−N) ln R) / |q'|
                //   = ¼ (ln|q|² − d^(n−N) ln R²) · √(|q|² / |q'|²).
                let level = self.ln_r2 * level_weight(n, self.n, self.ln_d);
                let de = T::from_f64(0.25) * (m2.ln() - level) * (m2 / dr2).sqrt();
                return escaped_exit(de, m0.sqrt(), self.rho, n, trap);
            }
            if n >= self.n {
                return bounded_exit(n, trap);
            }
            if CUBE {
                dr2 = dr2 * (nine * m2 * m2);
                q = q.square() * q + self.c;
            } else {
                dr2 = dr2 * (four * m2);
                q = q.square() + self.c;
            }
            n += 1;
        }
    }
}

super::escape_time_estimator!(
    QuaternionJulia,
    "The escape test: `|qₙ| ≤ R` for `n = 0 … N`."
);
