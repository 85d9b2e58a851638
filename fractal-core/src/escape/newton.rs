//! Newton's method for a polynomial given by its roots or its coefficients.

use num_complex::{Complex, Complex64};

use super::family::clamp_iterations;
use super::{Escape, EscapeTime, Outcome};
use crate::{Error, Real, error::finite};

/// Largest polynomial degree [`Newton`] accepts (its roots are stored inline, so the value
/// stays `Copy` and maps onto a fixed-size GPU uniform).
pub const NEWTON_MAX_DEGREE: usize = 16;

/// Default convergence tolerance: a point within this distance of a root has converged.
pub const NEWTON_DEFAULT_TOLERANCE: f64 = 1e-6;

/// Newton's method `z ↦ z − a·p(z)/p'(z)` for a polynomial `p`, with relaxation factor `a`.
///
/// Every point of the plane is a starting point; the result reports
/// [`Outcome::Converged(k)`](Outcome::Converged) with the index of the root the orbit came
/// within the tolerance of, and the step at which it did (0 if it started there), or
/// [`Outcome::Bounded`] if it converged to none within the iteration limit.
///
/// The step is computed from the roots `r_k` as `z − a / Σ 1/(z − r_k)`, since
/// `p'/p = Σ 1/(z − r_k)`; `dz` is the derivative of the iterated map with respect to the
/// starting point, `N'(z) = 1 − a·S₂/S₁²` with `S_m = Σ (z − r_k)^(−m)`. The plain method is
/// `a = 1`; `0 < a < 2` keeps the roots attracting (relaxed Newton).
///
/// ```
/// use fractal_core::{Complex64, EscapeTime, Newton, Outcome};
/// // z³ − 1, by its coefficients a₀ + a₁z + a₂z² + a₃z³.
/// let one = Complex64::new(1.0, 0.0);
/// let zero = Complex64::new(0.0, 0.0);
/// let newton = Newton::from_coefficients(&[-one, zero, zero, one])?;
/// let e = EscapeTime::<f64>::escape(&newton, Complex64::new(2.0, 0.1));
/// let Outcome::Converged(k) = e.outcome else { panic!("2 + 0.1i converges") };
/// assert!((newton.roots()[k as usize] - one).norm() < 1e-9);
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Newton {
    roots: [Complex64; NEWTON_MAX_DEGREE],
    degree: usize,
    relaxation: Complex64,
    tolerance: f64,
    max_iterations: Option<u32>,
}

/// Two roots closer than this (relative to their size) are taken to be one repeated root.
const REPEATED_ROOT_TOLERANCE: f64 = 1e-6;

impl Newton {
    /// Newton's method for `p(z) = Π (z − r_k)`.
    ///
    /// # Errors
    /// [`Error::InvalidPolynomial`] for no roots or a repeated root (two roots within
    /// `1e-6·(1 + |r|)`: at a repeated root Newton converges only linearly and the basins are
    /// ill-defined); [`Error::OutOfRange`] for more than [`NEWTON_MAX_DEGREE`] roots;
    /// [`Error::NonFinite`] for a non-finite root.
    pub fn from_roots(roots: &[Complex64]) -> Result<Self, Error> {
        if roots.is_empty() {
            return Err(Error::InvalidPolynomial(
                "no roots: the polynomial is constant",
            ));
        }
        if roots.len() > NEWTON_MAX_DEGREE {
            return Err(Error::OutOfRange {
                name: "degree",
                value: roots.len() as f64,
                expected: "at most NEWTON_MAX_DEGREE (16) roots",
            });
        }
        for r in roots {
            finite("root.re", r.re)?;
            finite("root.im", r.im)?;
        }
        for (i, a) in roots.iter().enumerate() {
            for b in &roots[i + 1..] {
                let scale = 1.0 + a.norm().max(b.norm());
                if (a - b).norm() <= REPEATED_ROOT_TOLERANCE * scale {
                    return Err(Error::InvalidPolynomial("repeated root"));
                }
            }
        }
        let mut stored = [Complex64::new(0.0, 0.0); NEWTON_MAX_DEGREE];
        stored[..roots.len()].copy_from_slice(roots);
        Ok(Self {
            roots: stored,
            degree: roots.len(),
            relaxation: Complex64::new(1.0, 0.0),
            tolerance: NEWTON_DEFAULT_TOLERANCE,
            max_iterations: None,
        })
    }

    /// Newton's method for `p(z) = a₀ + a₁ z + … + a_n zⁿ` (lowest degree first; trailing
    /// zero coefficients are dropped). The roots are found with the Aberth–Ehrlich method
    /// and polished by Newton steps in f64.
    ///
    /// # Errors
    /// As [`from_roots`](Self::from_roots), plus [`Error::InvalidPolynomial`] when every
    /// coefficient but `a₀` is zero, or the root finder does not converge.
    pub fn from_coefficients(coefficients: &[Complex64]) -> Result<Self, Error> {
        for a in coefficients {
            finite("coefficient.re", a.re)?;
            finite("coefficient.im", a.im)?;
        }
        let len = coefficients
            .iter()
            .rposition(|a| a.norm_sqr() > 0.0)
            .map_or(0, |i| i + 1);
        let coefficients = &coefficients[..len];
        if coefficients.len() < 2 {
            return Err(Error::InvalidPolynomial(
                "no roots: the polynomial is constant",
            ));
        }
        if coefficients.len() - 1 > NEWTON_MAX_DEGREE {
            return Err(Error::OutOfRange {
                name: "degree",
                value: (coefficients.len() - 1) as f64,
                expected: "at most NEWTON_MAX_DEGREE (16)",
            });
        }
        let roots = aberth(coefficients)?;
        Self::from_roots(&roots)
    }

    /// Sets the relaxation factor `a` (default 1).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite factor, [`Error::OutOfRange`] for `a = 0`.
    pub fn with_relaxation(mut self, a: Complex64) -> Result<Self, Error> {
        finite("relaxation.re", a.re)?;
        finite("relaxation.im", a.im)?;
        if a.norm_sqr() == 0.0 {
            return Err(Error::OutOfRange {
                name: "relaxation",
                value: 0.0,
                expected: "non-zero",
            });
        }
        self.relaxation = a;
        Ok(self)
    }

    /// Sets the convergence tolerance (distance to a root, default
    /// [`NEWTON_DEFAULT_TOLERANCE`]).
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::OutOfRange`] unless `0 < tolerance < ∞`.
    pub fn with_tolerance(mut self, tolerance: f64) -> Result<Self, Error> {
        let tolerance = finite("tolerance", tolerance)?;
        if tolerance <= 0.0 {
            return Err(Error::OutOfRange {
                name: "tolerance",
                value: tolerance,
                expected: "greater than 0",
            });
        }
        self.tolerance = tolerance;
        Ok(self)
    }

    /// Sets the iteration limit.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for 0; larger limits than
    /// [`MAX_ITERATIONS_LIMIT`](crate::MAX_ITERATIONS_LIMIT) are clamped to it.
    pub fn with_max_iterations(mut self, n: u32) -> Result<Self, Error> {
        if n == 0 {
            return Err(Error::OutOfRange {
                name: "max_iterations",
                value: 0.0,
                expected: "at least 1",
            });
        }
        self.max_iterations = Some(clamp_iterations(n));
        Ok(self)
    }

    /// The roots, in the order root indices refer to.
    pub fn roots(&self) -> &[Complex64] {
        &self.roots[..self.degree]
    }

    /// The relaxation factor `a`.
    pub fn relaxation(&self) -> Complex64 {
        self.relaxation
    }

    /// The convergence tolerance: the distance to a root within which a point has converged.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }
}

impl<T: Real> EscapeTime<T> for Newton {
    fn escape_with(&self, point: Complex<T>, max_iterations: u32) -> Escape<T> {
        let max = clamp_iterations(max_iterations);
        let cvt = |c: Complex64| Complex::new(T::from_f64(c.re), T::from_f64(c.im));
        let mut roots = [Complex::new(T::zero(), T::zero()); NEWTON_MAX_DEGREE];
        for (r, s) in roots.iter_mut().zip(self.roots()) {
            *r = cvt(*s);
        }
        let roots = &roots[..self.degree];
        let a = cvt(self.relaxation);
        let tol2 = T::from_f64(self.tolerance * self.tolerance);
        let one = Complex::new(T::one(), T::zero());
        let mut z = point;
        let mut dz = one;
        for n in 0..=max {
            for (k, r) in roots.iter().enumerate() {
                if (z - r).norm_sqr() < tol2 {
                    return Escape {
                        iterations: n,
                        outcome: Outcome::Converged(k as u32),
                        z,
                        dz,
                    };
                }
            }
            if n == max || !(z.re.is_finite() && z.im.is_finite()) {
                break;
            }
            let mut s1 = Complex::new(T::zero(), T::zero());
            let mut s2 = s1;
            for r in roots {
                let inv = one / (z - r);
                s1 = s1 + inv;
                s2 = s2 + inv * inv;
            }
            z = z - a / s1;
            dz = dz * (one - a * s2 / (s1 * s1));
        }
        Escape {
            iterations: max,
            outcome: Outcome::Bounded,
            z,
            dz,
        }
    }

    fn iteration_limit(&self) -> Option<u32> {
        self.max_iterations
    }

    fn bailout(&self) -> T {
        T::from_f64(self.tolerance)
    }

    fn degree(&self) -> Option<T> {
        None
    }
}

/// Roots of `a₀ + a₁z + … + a_n zⁿ` (`a_n ≠ 0`, `n ≥ 1`) by the Aberth–Ehrlich method
/// (Aberth 1973), started on a circle of the Fujiwara bound radius, then two Newton polishing
/// steps per root.
fn aberth(a: &[Complex64]) -> Result<Vec<Complex64>, Error> {
    let n = a.len() - 1;
    let lead = a[n];
    let monic: Vec<Complex64> = a.iter().map(|c| c / lead).collect();
    let eval = |z: Complex64| {
        // Horner for p and p'.
        let mut p = monic[n];
        let mut dp = Complex64::new(0.0, 0.0);
        for c in monic[..n].iter().rev() {
            dp = dp * z + p;
            p = p * z + c;
        }
        (p, dp)
    };
    // Fujiwara's bound: every root has |z| ≤ 2 max |a_{n−k}|^{1/k}.
    let bound = (1..=n)
        .map(|k| monic[n - k].norm().powf(1.0 / k as f64))
        .fold(0.0, f64::max)
        * 2.0;
    let radius = bound.max(1e-3);
    let mut z: Vec<Complex64> = (0..n)
        .map(|k| {
            // An irrational offset keeps the start off any symmetry axis of the polynomial.
            Complex64::from_polar(radius, std::f64::consts::TAU * (k as f64 + 0.4) / n as f64)
        })
        .collect();
    for _ in 0..500 {
        let mut moved = 0.0f64;
        for i in 0..n {
            let (p, dp) = eval(z[i]);
            if p.norm_sqr() == 0.0 {
                continue;
            }
            let ratio = p / dp;
            let repulsion: Complex64 = (0..n)
                .filter(|&j| j != i)
                .map(|j| 1.0 / (z[i] - z[j]))
                .sum();
            let w = ratio / (1.0 - ratio * repulsion);
            if w.re.is_finite() && w.im.is_finite() {
                z[i] -= w;
                moved = moved.max(w.norm() / (1.0 + z[i].norm()));
            }
        }
        if moved < 1e-15 {
            for r in &mut z {
                for _ in 0..2 {
                    let (p, dp) = eval(*r);
                    let step = p / dp;
                    if step.re.is_finite() && step.im.is_finite() {
                        *r -= step;
                    }
                }
            }
            return Ok(z);
        }
    }
    Err(Error::InvalidPolynomial(
        "the root finder did not converge (repeated or clustered roots?)",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    #[test]
    fn coefficients_of_z3_minus_1_give_the_cube_roots_of_unity() {
        let n = Newton::from_coefficients(&[c(-1.0, 0.0), c(0.0, 0.0), c(0.0, 0.0), c(1.0, 0.0)])
            .unwrap();
        assert_eq!(n.roots().len(), 3);
        for k in 0..3 {
            let w = Complex64::from_polar(1.0, std::f64::consts::TAU * f64::from(k) / 3.0);
            let nearest = n
                .roots()
                .iter()
                .map(|r| (r - w).norm())
                .fold(f64::MAX, f64::min);
            assert!(nearest < 1e-12, "root {w} found to {nearest}");
        }
    }

    #[test]
    fn coefficients_with_known_roots() {
        // (z − 1)(z + 2)(z − 3i) = z³ + (1 − 3i)z² + (−2 − 3i)z + 6i.
        let n = Newton::from_coefficients(&[c(0.0, 6.0), c(-2.0, -3.0), c(1.0, -3.0), c(1.0, 0.0)])
            .unwrap();
        for w in [c(1.0, 0.0), c(-2.0, 0.0), c(0.0, 3.0)] {
            assert!(
                n.roots().iter().any(|r| (r - w).norm() < 1e-10),
                "{w} missing"
            );
        }
    }

    #[test]
    fn bad_polynomials_are_errors() {
        assert!(matches!(
            Newton::from_roots(&[]),
            Err(Error::InvalidPolynomial(_))
        ));
        assert!(matches!(
            Newton::from_roots(&[c(1.0, 0.0), c(1.0, 0.0)]),
            Err(Error::InvalidPolynomial(_))
        ));
        // (z − 1)² = z² − 2z + 1: a repeated root found from coefficients.
        assert!(matches!(
            Newton::from_coefficients(&[c(1.0, 0.0), c(-2.0, 0.0), c(1.0, 0.0)]),
            Err(Error::InvalidPolynomial(_))
        ));
        assert!(matches!(
            Newton::from_coefficients(&[c(5.0, 0.0), c(0.0, 0.0)]),
            Err(Error::InvalidPolynomial(_))
        ));
        assert!(matches!(
            Newton::from_coefficients(&[]),
            Err(Error::InvalidPolynomial(_))
        ));
        assert!(matches!(
            Newton::from_roots(&[c(f64::NAN, 0.0)]),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            Newton::from_roots(&[c(0.0, 0.0); 17]),
            Err(Error::OutOfRange { .. })
        ));
        let n = Newton::from_roots(&[c(1.0, 0.0)]).unwrap();
        assert!(n.with_relaxation(c(0.0, 0.0)).is_err());
        assert!(n.with_tolerance(0.0).is_err());
        assert!(n.with_tolerance(f64::INFINITY).is_err());
        assert!(n.with_max_iterations(0).is_err());
    }

    #[test]
    fn starting_on_a_root_converges_at_step_zero_and_infinity_does_not_panic() {
        let n = Newton::from_roots(&[c(1.0, 0.0), c(-1.0, 0.0)]).unwrap();
        let e = EscapeTime::<f64>::escape(&n, c(-1.0, 0.0));
        assert_eq!((e.outcome, e.iterations), (Outcome::Converged(1), 0));
        // On the symmetry line Re z = 0 the orbit never picks a root.
        let e = EscapeTime::<f64>::escape(&n, c(0.0, 0.0));
        assert_eq!(e.outcome, Outcome::Bounded);
        let e = EscapeTime::<f32>::escape(&n, Complex::new(f32::INFINITY, 0.0));
        assert_eq!(e.outcome, Outcome::Bounded);
    }
}
