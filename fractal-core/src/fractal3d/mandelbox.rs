//! The Mandelbox: Tom Lowe's box fold and sphere fold (2010).

use super::{
    ROUNDING_MARGIN, bailout, bounded_exit, early_out_radius, escaped_exit, finite,
    iteration_count, level_weight,
};
use crate::{DistanceBound, DistanceEstimator, Error, Estimate, Real};

/// Largest `|scale|` accepted.
const MAX_SCALE: f64 = 64.0;

/// How many steps the proof of the bounding radius looks ahead.
const BOUND_STEPS: u32 = 64;

/// The Mandelbox (Tom Lowe, 2010): the points `p` whose orbit under
/// `z ↦ s · spherefold(boxfold(z)) + p` stays bounded.
///
/// # Iteration
///
/// `z₀ = p`, `dr₀ = 1`; for `k = 0, 1, …` the orbit escapes at `k` when `|zₖ| > R`, is
/// bounded when `k` reaches the iteration count `N`, and otherwise steps
///
/// 1. box fold, per coordinate: `z ← 2 clamp(z, −L, L) − z` (a reflection in the face
///    planes `±L` of coordinates beyond them);
/// 2. sphere fold, with `t = |z|²`: if `t < r_min²`, `z ← z · r_fix²/r_min²` and
///    `dr ← dr · r_fix²/r_min²`; else if `t < r_fix²`, `z ← z · r_fix²/t` and
///    `dr ← dr · r_fix²/t` (inversion in the sphere of radius `r_fix`);
/// 3. `z ← s z + p`, `dr ← dr |s| + 1`.
///
/// # Distance estimate (exterior)
///
/// `(r − |s|^{k−N} R) / |dr|` at the escape step `k`, `r = |zₖ|`: the running-derivative
/// estimate `r / |dr|` used since Lowe's forum thread of 2010 (the orbit grows like `|s|ᵏ`,
/// so no logarithm appears), measured from the surface `|z_N| = R` that
/// [`contains`](DistanceEstimator::contains) describes, as for
/// [`QuaternionJulia`](crate::QuaternionJulia) (extrapolating `|z_N| ≈ |s|^{N−k} r`). At
/// least `|p| − ρ`, and 0 at points that did not escape.
///
/// An *exterior* bound, and an approximate one: `dr` bounds the norm of the Jacobian of
/// `p ↦ zₖ` (the folds are piecewise isometries or conformal, and `|s J + I| ≤ |s| |J| + 1`),
/// but the estimate is first order in the distance. The tests found no overstep for the
/// default scale 2. For negative scales the raw estimate exceeded the distance along a ray by
/// up to about 6 % (scale −1.5, at points near `|p| ≈ 4`, between the set and the early-out
/// sphere), so for `s < 0` it is multiplied by [`NEGATIVE_SCALE_SAFETY`] = 0.9, after which
/// the marching tests find no overstep.
///
/// # Bounding sphere
///
/// While the sphere fold is inactive (`|boxfold(z)| ≥ r_fix`) the step is linear:
/// `zₖ₊₁ = −s zₖ + 2s cₖ + p` with `cₖ = clamp(zₖ, −L, L)`, `|cₖ| ≤ √3 L`. So
/// `zₖ = Aₖ p + Σⱼ βₖⱼ cⱼ` with `A₀ = 1`, `Aₖ₊₁ = 1 − s Aₖ` and `Σⱼ |βₖⱼ| = Sₖ`,
/// `Sₖ₊₁ = |s| Sₖ + 2|s|`, hence `|zₖ| ≥ |Aₖ| |p| − √3 L Sₖ`. If that lower bound is at least
/// `2√3 L + r_fix` for `j < k` (so `|boxfold(zⱼ)| ≥ |zⱼ| − 2√3 L ≥ r_fix` and the fold is
/// inactive) and exceeds `R` at `k ≤ N`, the point escapes. `ρ` is the smallest `|p|` for
/// which some `k ≤ min(N, 64)` works, or `R` if none does. For the defaults it is about
/// 11.4 (the set itself lies in the cube `[−6, 6]³`, Lowe's bound `2L (s + 1)/(s − 1)`).
///
/// # Parameters
///
/// | parameter | default | constraint |
/// |---|---|---|
/// | scale `s` | 2 | finite, `1 < |s| ≤ 64` (otherwise the orbits do not diverge) |
/// | fold limit `L` | 1 | finite, `> 0` |
/// | minimum radius `r_min` | 0.5 | finite, `0 < r_min ≤ r_fix` |
/// | fixed radius `r_fix` | 1 | finite, `> 0` |
/// | iterations `N` | 12 | `≥ 1`; clamped to [`MAX_ITERATIONS_LIMIT`](crate::MAX_ITERATIONS_LIMIT) |
/// | bailout `R` | 32 | finite, in `(0, 65536]` |
///
/// A small bailout makes `ρ` equal `R`; the estimate just outside the early-out sphere is
/// then small and ray marchers slow down there.
///
/// ```
/// use fractal_core::{DistanceEstimator, Mandelbox};
/// let mbox = Mandelbox::default();
/// assert!(mbox.contains([0.0f64, 0.0, 0.0]));
/// assert!(!mbox.contains([7.0f64, 0.0, 0.0])); // beyond Lowe's bound 6 on the axis
/// let far: f64 = mbox.distance([100.0, 0.0, 0.0]);
/// assert!(far > 80.0 && far < 94.0); // the set reaches x = 6
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mandelbox {
    scale: f64,
    fold_limit: f64,
    min_radius: f64,
    fixed_radius: f64,
    iterations: u32,
    bailout: f64,
    /// The proven bounding radius `ρ` (with the rounding margin).
    bounding: f64,
    /// The early-out radius.
    early_out: f64,
}

impl Default for Mandelbox {
    fn default() -> Self {
        Self {
            scale: Self::DEFAULT_SCALE,
            fold_limit: Self::DEFAULT_FOLD_LIMIT,
            min_radius: Self::DEFAULT_MIN_RADIUS,
            fixed_radius: Self::DEFAULT_FIXED_RADIUS,
            iterations: Self::DEFAULT_ITERATIONS,
            bailout: Self::DEFAULT_BAILOUT,
            bounding: 0.0,
            early_out: 0.0,
        }
        .derive()
    }
}

impl Mandelbox {
    /// Default scale (Lowe's original; `−1.5` is the other classic choice).
    pub const DEFAULT_SCALE: f64 = 2.0;
    /// Default fold limit.
    pub const DEFAULT_FOLD_LIMIT: f64 = 1.0;
    /// Default minimum radius.
    pub const DEFAULT_MIN_RADIUS: f64 = 0.5;
    /// Default fixed radius.
    pub const DEFAULT_FIXED_RADIUS: f64 = 1.0;
    /// Default iteration count.
    pub const DEFAULT_ITERATIONS: u32 = 12;
    /// Default bailout.
    pub const DEFAULT_BAILOUT: f64 = 32.0;

    /// The Mandelbox with scale `s`, fold limit `L`, minimum radius `r_min` and fixed radius
    /// `r_fix`, with the default iteration count and bailout.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite parameter; [`Error::OutOfRange`] for
    /// `|s| ≤ 1` (the orbits do not diverge and there is no fractal) or `|s| > 64`,
    /// `L ≤ 0`, `r_fix ≤ 0`, `r_min ≤ 0` or `r_min > r_fix`.
    pub fn new(
        scale: f64,
        fold_limit: f64,
        min_radius: f64,
        fixed_radius: f64,
    ) -> Result<Self, Error> {
        let scale = finite("scale", scale)?;
        let fold_limit = finite("fold_limit", fold_limit)?;
        let min_radius = finite("min_radius", min_radius)?;
        let fixed_radius = finite("fixed_radius", fixed_radius)?;
        if !(scale.abs() > 1.0 && scale.abs() <= MAX_SCALE) {
            return Err(Error::OutOfRange {
                name: "scale",
                value: scale,
                expected: "1 < |scale| <= 64",
            });
        }
        if fold_limit <= 0.0 {
            return Err(Error::OutOfRange {
                name: "fold_limit",
                value: fold_limit,
                expected: "greater than 0",
            });
        }
        if fixed_radius <= 0.0 {
            return Err(Error::OutOfRange {
                name: "fixed_radius",
                value: fixed_radius,
                expected: "greater than 0",
            });
        }
        if min_radius <= 0.0 || min_radius > fixed_radius {
            return Err(Error::OutOfRange {
                name: "min_radius",
                value: min_radius,
                expected: "0 < min_radius <= fixed_radius",
            });
        }
        Ok(Self {
            scale,
            fold_limit,
            min_radius,
            fixed_radius,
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

    /// Sets the bailout `R`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinity, [`Error::OutOfRange`] outside `(0, 65536]`.
    pub fn with_bailout(self, radius: f64) -> Result<Self, Error> {
        let bailout = bailout("bailout", radius)?;
        Ok(Self { bailout, ..self }.derive())
    }

    /// The scale `s`.
    #[must_use]
    pub fn scale(&self) -> f64 {
        self.scale
    }
    /// The fold limit `L`.
    #[must_use]
    pub fn fold_limit(&self) -> f64 {
        self.fold_limit
    }
    /// The minimum radius `r_min`.
    #[must_use]
    pub fn min_radius(&self) -> f64 {
        self.min_radius
    }
    /// The fixed radius `r_fix`.
    #[must_use]
    pub fn fixed_radius(&self) -> f64 {
        self.fixed_radius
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
    /// The bailout `R`.
    #[must_use]
    pub fn bailout(&self) -> f64 {
        self.bailout
    }

    fn derive(mut self) -> Self {
        let s = self.scale;
        let r = self.bailout;
        let box_radius = 3f64.sqrt() * self.fold_limit;
        let inactive = 2.0 * box_radius + self.fixed_radius;
        // `need` is the largest of the requirements |p| ≥ (inactive + √3 L Sⱼ) / |Aⱼ| for
        // j < k; the bound for k is max(need, (R + √3 L Sₖ) / |Aₖ|).
        let (mut a, mut sum) = (1.0f64, 0.0f64);
        let mut need = inactive;
        let mut rho = r;
        for _ in 0..self.iterations.min(BOUND_STEPS) {
            need = need.max((inactive + box_radius * sum) / a.abs());
            a = 1.0 - s * a;
            sum = s.abs() * sum + 2.0 * s.abs();
            let candidate = need.max((r + box_radius * sum) / a.abs());
            if candidate.is_finite() && candidate < rho {
                rho = candidate;
            }
        }
        self.bounding = (rho * ROUNDING_MARGIN).min(r);
        self.early_out = early_out_radius(self.bounding, r);
        self
    }

    fn prepared<T: Real>(&self) -> Prepared<T> {
        let r = T::from_f64(self.bailout);
        let e = T::from_f64(self.early_out);
        let min2 = self.min_radius * self.min_radius;
        let fix2 = self.fixed_radius * self.fixed_radius;
        Prepared {
            s: T::from_f64(self.scale),
            abs_s: T::from_f64(self.scale.abs()),
            limit: T::from_f64(self.fold_limit),
            min2: T::from_f64(min2),
            fix2: T::from_f64(fix2),
            k_min: T::from_f64(fix2 / min2),
            r2: r * r,
            early2: e * e,
            rho: T::from_f64(self.bounding),
            radius: r,
            ln_s: T::from_f64(self.scale.abs().ln()),
            safety: T::from_f64(if self.scale < 0.0 {
                NEGATIVE_SCALE_SAFETY
            } else {
                1.0
            }),
            max: self.iterations,
        }
    }
}

/// Factor applied to the Mandelbox estimate for negative scales (see [`Mandelbox`]): the raw
/// estimate was measured to overstep by up to 6 % there.
pub const NEGATIVE_SCALE_SAFETY: f64 = 0.9;

#[derive(Clone, Copy)]
struct Prepared<T: Real> {
    s: T,
    abs_s: T,
    limit: T,
    min2: T,
    fix2: T,
    k_min: T,
    r2: T,
    early2: T,
    rho: T,
    radius: T,
    ln_s: T,
    /// Factor on the estimate: [`NEGATIVE_SCALE_SAFETY`] for negative scales, else 1.
    safety: T,
    max: u32,
}

impl<T: Real> Prepared<T> {
    #[inline(always)]
    #[expect(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "NaN must compare as outside"
    )]
    fn eval(&self, p: [T; 3]) -> (Estimate<T>, bool) {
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
        let two = T::one() + T::one();
        let (lo, hi) = (-self.limit, self.limit);
        let mut z = p;
        let mut dr = T::one();
        let mut trap = m0;
        let mut k = 0;
        loop {
            let r2 = z[0] * z[0] + z[1] * z[1] + z[2] * z[2];
            if r2 < trap {
                trap = r2;
            }
            if !(r2 <= self.r2) {
                let r = r2.sqrt();
                let level = self.radius * level_weight(k, self.max, self.ln_s);
                let de = (r - level) / dr.abs() * self.safety;
                return escaped_exit(de, m0.sqrt(), self.rho, k, trap);
            }
            if k >= self.max {
                return bounded_exit(k, trap);
            }
            // Box fold.
            for c in &mut z {
                *c = c.max(lo).min(hi) * two - *c;
            }
            // Sphere fold.
            let t = z[0] * z[0] + z[1] * z[1] + z[2] * z[2];
            if t < self.min2 {
                for c in &mut z {
                    *c = *c * self.k_min;
                }
                dr = dr * self.k_min;
            } else if t < self.fix2 {
                let f = self.fix2 / t;
                for c in &mut z {
                    *c = *c * f;
                }
                dr = dr * f;
            }
            z = [z[0] * self.s + px, z[1] * self.s + py, z[2] * self.s + pz];
            dr = dr * self.abs_s + T::one();
            k += 1;
        }
    }
}

super::escape_time_estimator!(Mandelbox, "The escape test: `|zₖ| ≤ R` for `k = 0 … N`.");
