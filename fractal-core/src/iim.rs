//! Julia sets by inverse iteration: the plain inverse iteration method (IIM), the modified
//! method that caps visits per pixel (MIIM), and the quaternion form.
//!
//! Forward iteration of `z ↦ z² + c` is repelled from the Julia set; its inverse
//! `z ↦ ±√(z − c)` is attracted to it. Following one random branch at each step gives a
//! sequence that fills the Julia set with the distribution of its balanced (harmonic) measure
//! (Peitgen & Saupe (eds.), *The Science of Fractal Images*, 1988, ch. 4; Brolin 1965), which is why
//! thin parts, rarely visited by that measure, stay faint. The modified method instead walks
//! the whole tree of preimages and stops at a branch once its pixel has been visited enough.

use num_complex::Complex64;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::{DensityProgress, Error, Histogram, Quaternion64, Viewport};

/// Largest number of points one inverse-iteration run produces (2⁴⁰).
pub const MAX_IIM_POINTS: u64 = 1 << 40;

fn finite(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}

fn check_points(points: u64) -> Result<u64, Error> {
    if points == 0 || points > MAX_IIM_POINTS {
        return Err(Error::OutOfRange {
            name: "points",
            value: points as f64,
            expected: "1 to MAX_IIM_POINTS (2^40)",
        });
    }
    Ok(points)
}

/// A point on the Julia set of `z² + c` to start from: the repelling fixed point
/// `½ + √(¼ − c)` (the fixed point with `|2z| ≥ 1`; for `c = 0` it is 1).
pub fn repelling_fixed_point(c: Complex64) -> Complex64 {
    let s = (Complex64::new(0.25, 0.0) - c).sqrt();
    let a = Complex64::new(0.5, 0.0) + s;
    let b = Complex64::new(0.5, 0.0) - s;
    if a.norm_sqr() >= b.norm_sqr() { a } else { b }
}

/// The inverse iteration method for the Julia set of `z² + c`: `z ↦ ±√(z − c)`, the sign
/// chosen at random at each step by a generator seeded with `seed`.
///
/// ```
/// use fractal_core::{Complex64, InverseIteration};
/// // c = 0: the Julia set is the unit circle, and every point lies on it.
/// let iim = InverseIteration::new(Complex64::new(0.0, 0.0))?.with_points(1000)?;
/// assert!(iim.points().all(|z| (z.norm() - 1.0).abs() < 1e-12));
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseIteration {
    c: Complex64,
    points: u64,
    transient: u32,
    seed: u64,
}

impl InverseIteration {
    /// The method for parameter `c`, with 10⁶ points, a transient of 32 steps and seed 0.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when a component of `c` is not finite.
    pub fn new(c: Complex64) -> Result<Self, Error> {
        finite("c.re", c.re)?;
        finite("c.im", c.im)?;
        Ok(Self {
            c,
            points: 1_000_000,
            transient: 32,
            seed: 0,
        })
    }

    /// Sets how many points [`points`](Self::points) yields (after the transient).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for 0 or more than [`MAX_IIM_POINTS`].
    pub fn with_points(mut self, points: u64) -> Result<Self, Error> {
        self.points = check_points(points)?;
        Ok(self)
    }

    /// Sets how many initial steps are discarded. The start, the repelling fixed point, is
    /// already on the Julia set, so the transient only decorrelates the sequence from it; each
    /// step contracts distances to the set by about a factor 2 where `|z − c|` is of order 1.
    pub fn with_transient(mut self, steps: u32) -> Self {
        self.transient = steps;
        self
    }

    /// Sets the seed of the branch choices.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The parameter `c`.
    pub fn c(&self) -> Complex64 {
        self.c
    }

    /// The points, starting from the repelling fixed point and discarding the transient.
    pub fn points(&self) -> impl Iterator<Item = Complex64> + use<> {
        let c = self.c;
        let mut rng = Pcg64Mcg::seed_from_u64(self.seed);
        let mut z = repelling_fixed_point(c);
        for _ in 0..self.transient {
            z = inverse_step(z, c, rng.random::<bool>());
        }
        (0..self.points).map(move |_| {
            z = inverse_step(z, c, rng.random::<bool>());
            z
        })
    }

    /// The density of the points over `view`, one bin per pixel.
    pub fn density(&self, view: &Viewport) -> Histogram {
        self.density_with_progress(view, &|_, _| {})
    }

    /// [`density`](Self::density), calling `progress(points done, points in all)` every
    /// [`PROGRESS_CHUNK`] points.
    pub fn density_with_progress(
        &self,
        view: &Viewport,
        progress: DensityProgress<'_>,
    ) -> Histogram {
        let map = view.pixel_map();
        accumulate(self.points(), self.points, view, progress, |z| {
            map.index(z.re, z.im)
        })
    }
}

/// How many points pass between two progress reports.
pub const PROGRESS_CHUNK: u64 = 1 << 16;

/// Adds every point's bin (if any) to a histogram over `view`, reporting progress.
fn accumulate<P>(
    points: impl Iterator<Item = P>,
    total: u64,
    view: &Viewport,
    progress: DensityProgress<'_>,
    bin: impl Fn(&P) -> Option<usize>,
) -> Histogram {
    let mut h = Histogram::for_view(view);
    for (n, p) in points.enumerate() {
        if let Some(i) = bin(&p) {
            h.increment_index(i);
        }
        let done = n as u64 + 1;
        if done.is_multiple_of(PROGRESS_CHUNK) || done == total {
            progress(done, total);
        }
    }
    h
}

/// One inverse step `±√(z − c)`: the principal root, negated when `negate`.
#[inline]
fn inverse_step(z: Complex64, c: Complex64, negate: bool) -> Complex64 {
    let r = (z - c).sqrt();
    if negate { -r } else { r }
}

/// The modified inverse iteration method (MIIM): a depth-first walk of the tree of preimages
/// that stops expanding a branch when its pixel already holds `max_visits` points
/// (MIIM; Peitgen & Saupe (eds.), *The Science of Fractal Images*, 1988, ch. 4).
///
/// The plain method samples the balanced measure, which leaves the thin arms of a Julia set
/// almost empty; capping the visits per pixel spends the work evenly over the set, so every
/// part of it appears. No randomness: the walk is deterministic.
///
/// ```
/// use fractal_core::{Complex64, ModifiedInverseIteration, Viewport};
/// let view = Viewport::new(Complex64::new(0.0, 0.0), 3.0, 120, 120)?;
/// let miim = ModifiedInverseIteration::new(Complex64::new(-0.123, 0.745), 4)?;
/// let h = miim.density(&view, 1_000_000)?;
/// assert!(h.max() <= 4); // the cap holds in every pixel
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModifiedInverseIteration {
    c: Complex64,
    max_visits: u32,
}

/// Depth of the preimage tree the walk explores at most.
const MIIM_MAX_DEPTH: usize = 64;

impl ModifiedInverseIteration {
    /// The method for parameter `c` with at most `max_visits` points per pixel.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite `c`, [`Error::OutOfRange`] for `max_visits = 0`.
    pub fn new(c: Complex64, max_visits: u32) -> Result<Self, Error> {
        finite("c.re", c.re)?;
        finite("c.im", c.im)?;
        if max_visits == 0 {
            return Err(Error::OutOfRange {
                name: "max_visits",
                value: 0.0,
                expected: "at least 1",
            });
        }
        Ok(Self { c, max_visits })
    }

    /// Walks the preimage tree from the repelling fixed point, depth first (the `+` branch
    /// before the `−` one), plotting at most `max_visits` points per pixel of `view`. A branch
    /// stops at a pixel that is full and at depth 64; at most `budget` tree nodes are computed
    /// in all, so the walk ends even when much of the set lies outside a zoomed view (such
    /// nodes are not plotted but still expanded, because their preimages may come back into
    /// the view).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for a zero `budget` or one over [`MAX_IIM_POINTS`].
    pub fn density(&self, view: &Viewport, budget: u64) -> Result<Histogram, Error> {
        check_points(budget)?;
        let mut h = Histogram::for_view(view);
        let map = view.pixel_map();
        let mut stack: Vec<(Complex64, usize)> = Vec::with_capacity(2 * MIIM_MAX_DEPTH + 2);
        stack.push((repelling_fixed_point(self.c), 0));
        let mut visited = 0u64;
        while let Some((z, depth)) = stack.pop() {
            if visited >= budget {
                break;
            }
            visited += 1;
            let expand = match map.index(z.re, z.im) {
                Some(i) => {
                    let count = &mut h.counts_mut()[i];
                    if *count >= self.max_visits {
                        false
                    } else {
                        *count += 1;
                        true
                    }
                }
                None => true,
            };
            if expand && depth < MIIM_MAX_DEPTH {
                let r = (z - self.c).sqrt();
                stack.push((-r, depth + 1));
                stack.push((r, depth + 1));
            }
        }
        Ok(h)
    }
}

/// Inverse iteration for quaternion Julia sets `q ↦ q² + c`: `q ↦ ±√(q − c)`, with the pair
/// of roots of [`Quaternion64::sqrt_pair`]. Where `q − c` is a negative real its square roots
/// form a whole 2-sphere; as section V.D of the founding text prescribes, the pair on the `i`
/// axis is taken. With `c` in the plane span{1, i} the points stay in it and the method is the
/// complex [`InverseIteration`].
///
/// ```
/// use fractal_core::{Quaternion64, QuaternionInverseIteration};
/// let qiim = QuaternionInverseIteration::new(Quaternion64::new(-0.2, 0.6, 0.2, 0.0))?
///     .with_points(2000)?;
/// // The filled quaternion Julia set lies in the ball of radius max(2, |c|).
/// assert!(qiim.points().all(|q| q.norm() <= 2.0));
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuaternionInverseIteration {
    c: Quaternion64,
    points: u64,
    transient: u32,
    seed: u64,
}

impl QuaternionInverseIteration {
    /// The method for parameter `c`, with 10⁶ points, a transient of 32 steps and seed 0.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when a component of `c` is not finite.
    pub fn new(c: Quaternion64) -> Result<Self, Error> {
        for (name, v) in [("c.r", c.r), ("c.i", c.i), ("c.j", c.j), ("c.k", c.k)] {
            finite(name, v)?;
        }
        Ok(Self {
            c,
            points: 1_000_000,
            transient: 32,
            seed: 0,
        })
    }

    /// Sets how many points are yielded.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for 0 or more than [`MAX_IIM_POINTS`].
    pub fn with_points(mut self, points: u64) -> Result<Self, Error> {
        self.points = check_points(points)?;
        Ok(self)
    }

    /// Sets how many initial steps are discarded.
    pub fn with_transient(mut self, steps: u32) -> Self {
        self.transient = steps;
        self
    }

    /// Sets the seed of the branch choices.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The points, starting from the fixed point `½ + √(¼ − c)` (computed as a quaternion)
    /// and discarding the transient.
    pub fn points(&self) -> impl Iterator<Item = Quaternion64> + use<> {
        let c = self.c;
        let mut rng = Pcg64Mcg::seed_from_u64(self.seed);
        let half = Quaternion64::from_real(0.5);
        let mut q = half + (Quaternion64::from_real(0.25) - c).sqrt();
        let step = move |q: Quaternion64, rng: &mut Pcg64Mcg| {
            let [a, b] = (q - c).sqrt_pair();
            if rng.random::<bool>() { b } else { a }
        };
        for _ in 0..self.transient {
            q = step(q, &mut rng);
        }
        (0..self.points).map(move |_| {
            q = step(q, &mut rng);
            q
        })
    }

    /// The density of the points projected on two of their components over `view`:
    /// `axes` picks them, 0 = r, 1 = i, 2 = j, 3 = k (e.g. `[0, 1]` for the complex plane).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for an axis index above 3.
    pub fn density(&self, view: &Viewport, axes: [usize; 2]) -> Result<Histogram, Error> {
        self.density_with_progress(view, axes, &|_, _| {})
    }

    /// [`density`](Self::density), calling `progress(points done, points in all)` every
    /// [`PROGRESS_CHUNK`] points.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for an axis index above 3.
    pub fn density_with_progress(
        &self,
        view: &Viewport,
        axes: [usize; 2],
        progress: DensityProgress<'_>,
    ) -> Result<Histogram, Error> {
        if let Some(&bad) = axes.iter().find(|&&a| a > 3) {
            return Err(Error::OutOfRange {
                name: "axis",
                value: bad as f64,
                expected: "0 (r), 1 (i), 2 (j) or 3 (k)",
            });
        }
        let map = view.pixel_map();
        Ok(accumulate(
            self.points(),
            self.points,
            view,
            progress,
            |q| {
                let v = q.to_array();
                map.index(v[axes[0]], v[axes[1]])
            },
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_input_is_refused() {
        let nan = Complex64::new(f64::NAN, 0.0);
        assert!(matches!(
            InverseIteration::new(nan),
            Err(Error::NonFinite { .. })
        ));
        let ok = InverseIteration::new(Complex64::new(0.0, 0.0)).unwrap();
        assert!(matches!(ok.with_points(0), Err(Error::OutOfRange { .. })));
        assert!(matches!(
            ModifiedInverseIteration::new(Complex64::new(0.0, 0.0), 0),
            Err(Error::OutOfRange { .. })
        ));
        let m = ModifiedInverseIteration::new(Complex64::new(0.0, 0.0), 1).unwrap();
        let view = Viewport::new(Complex64::new(0.0, 0.0), 3.0, 8, 8).unwrap();
        assert!(m.density(&view, 0).is_err());
        let q = QuaternionInverseIteration::new(Quaternion64::new(0.0, f64::INFINITY, 0.0, 0.0));
        assert!(matches!(q, Err(Error::NonFinite { .. })));
        let q = QuaternionInverseIteration::new(Quaternion64::new(0.0, 0.0, 0.0, 0.0)).unwrap();
        assert!(q.density(&view, [0, 4]).is_err());
    }

    #[test]
    fn the_fixed_point_is_repelling_and_fixed() {
        for c in [
            Complex64::new(0.0, 0.0),
            Complex64::new(-1.0, 0.0),
            Complex64::new(-0.123, 0.745),
        ] {
            let z = repelling_fixed_point(c);
            assert!((z * z + c - z).norm() < 1e-12, "{c}: not fixed");
            assert!((2.0 * z).norm() >= 1.0, "{c}: not repelling");
        }
    }
}
