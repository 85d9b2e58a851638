//! Analysis of attractors: Lyapunov exponents (Benettin et al. 1980) and the box-counting
//! dimension of a point set.

use core::ops::RangeInclusive;

use super::{Attractor, check_start, escaped};
use crate::Error;

/// Neumaier's compensated sum: the running sum of many logarithms stays accurate to a few
/// ulps of the total instead of drifting by `√n` ulps.
#[derive(Clone, Copy, Default)]
struct Sum {
    sum: f64,
    carry: f64,
}

impl Sum {
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if self.sum.abs() >= x.abs() {
            self.carry += (self.sum - t) + x;
        } else {
            self.carry += (x - t) + self.sum;
        }
        self.sum = t;
    }
    fn value(self) -> f64 {
        self.sum + self.carry
    }
}

fn check_steps(steps: u64) -> Result<(), Error> {
    if steps == 0 {
        return Err(Error::OutOfRange {
            name: "steps",
            value: 0.0,
            expected: "at least 1",
        });
    }
    Ok(())
}

/// Runs the transient; the state after it.
fn settle<A: Attractor>(a: &A, start: A::State, transient: u64) -> Result<A::State, Error> {
    check_start(a, &start)?;
    let radius = a.escape_radius();
    let mut s = start;
    for step in 1..=transient {
        s = a.step(s);
        if escaped(s.as_ref(), radius) {
            return Err(Error::Diverged { step });
        }
    }
    Ok(s)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The per-step (or per-time) divisor of the summed logarithms.
fn duration<A: Attractor>(a: &A, steps: u64) -> f64 {
    steps as f64 * a.time_step().unwrap_or(1.0)
}

/// The largest Lyapunov exponent of the orbit of `start`, by the method of Benettin, Galgani,
/// Giorgilli and Strelcyn (Meccanica 15, 9–20 and 21–30, 1980).
///
/// After `transient` steps, a tangent vector (initially `(1, …, 1)/√n`) is carried along the
/// orbit by [`Attractor::tangent`] for `steps` steps and renormalised after every step; the
/// exponent is the average of the logarithms of its growth, per iteration for a map and per
/// unit time for a flow (divided by `steps · dt`, see [`Attractor::time_step`]). Natural
/// logarithms: a positive exponent means nearby orbits separate like `e^{λt}`.
///
/// The statistical error falls like `1/√steps`; for the Hénon map `10⁶` steps give about
/// three correct digits.
///
/// ```
/// use fractal_core::{Attractor, Henon, lyapunov_exponent};
/// let h = Henon::default();
/// let lambda = lyapunov_exponent(&h, h.start(), 1000, 200_000)?;
/// assert!((lambda - 0.419).abs() < 0.01); // Sprott (2003): 0.41922
/// # Ok::<(), fractal_core::Error>(())
/// ```
///
/// # Errors
/// [`Error::OutOfRange`] for `steps = 0` or a start outside the escape radius;
/// [`Error::NonFinite`] for a non-finite start; [`Error::Diverged`] when the orbit leaves the
/// escape radius or the tangent vector overflows. A tangent vector mapped exactly to zero (a
/// singular tangent map) gives `−∞`.
pub fn lyapunov_exponent<A: Attractor>(
    attractor: &A,
    start: A::State,
    transient: u64,
    steps: u64,
) -> Result<f64, Error> {
    check_steps(steps)?;
    let mut s = settle(attractor, start, transient)?;
    let radius = attractor.escape_radius();
    let mut v = A::State::default();
    let n = v.as_ref().len() as f64;
    v.as_mut().fill(1.0 / n.sqrt());
    let mut sum = Sum::default();
    for i in 1..=steps {
        let step = transient + i;
        v = attractor.tangent(s, v);
        s = attractor.step(s);
        if escaped(s.as_ref(), radius) {
            return Err(Error::Diverged { step });
        }
        let norm = dot(v.as_ref(), v.as_ref()).sqrt();
        if norm == 0.0 {
            return Ok(f64::NEG_INFINITY);
        }
        if !norm.is_finite() {
            return Err(Error::Diverged { step });
        }
        sum.add(norm.ln());
        v.as_mut().iter_mut().for_each(|c| *c /= norm);
    }
    Ok(sum.value() / duration(attractor, steps))
}

/// All `n` Lyapunov exponents of the orbit of `start` (`n` the dimension of the state), by
/// Benettin et al. (1980) with the QR decomposition done by modified Gram–Schmidt after every
/// step.
///
/// `n` tangent vectors (initially the coordinate axes) are carried along the orbit by
/// [`Attractor::tangent`] and re-orthonormalised after every step; exponent `i` is the
/// average logarithm of the `i`-th diagonal element of `R`. They come out in decreasing order
/// (up to statistical error) and, per iteration (or unit time for flows), sum to the average
/// of `ln |det J|`: for the Hénon map exactly `ln |b|`.
///
/// ```
/// use fractal_core::{Attractor, Henon, lyapunov_spectrum};
/// let h = Henon::default();
/// let l = lyapunov_spectrum(&h, h.start(), 1000, 100_000)?;
/// assert!((l[0] + l[1] - 0.3f64.ln()).abs() < 1e-12); // det J = −b at every point
/// # Ok::<(), fractal_core::Error>(())
/// ```
///
/// # Errors
/// As [`lyapunov_exponent`]. A direction mapped exactly to zero gets `−∞` (and is replaced
/// by another orthogonal direction so that the later exponents stay defined).
pub fn lyapunov_spectrum<A: Attractor>(
    attractor: &A,
    start: A::State,
    transient: u64,
    steps: u64,
) -> Result<Vec<f64>, Error> {
    check_steps(steps)?;
    let mut s = settle(attractor, start, transient)?;
    let radius = attractor.escape_radius();
    let n = s.as_ref().len();
    let mut q: Vec<A::State> = (0..n)
        .map(|j| {
            let mut e = A::State::default();
            e.as_mut()[j] = 1.0;
            e
        })
        .collect();
    let mut sums = vec![Sum::default(); n];
    for i in 1..=steps {
        let step = transient + i;
        for v in &mut q {
            *v = attractor.tangent(s, *v);
        }
        s = attractor.step(s);
        if escaped(s.as_ref(), radius) {
            return Err(Error::Diverged { step });
        }
        for (j, sum) in sums.iter_mut().enumerate() {
            let (done, rest) = q.split_at_mut(j);
            let w = rest[0].as_mut();
            for u in done.iter() {
                let p = dot(u.as_ref(), w);
                w.iter_mut().zip(u.as_ref()).for_each(|(x, &y)| *x -= p * y);
            }
            let norm = dot(w, w).sqrt();
            if !norm.is_finite() {
                return Err(Error::Diverged { step });
            }
            sum.add(norm.ln());
            if norm > 0.0 {
                w.iter_mut().for_each(|x| *x /= norm);
            } else {
                replace_with_orthogonal(done, w);
            }
        }
    }
    let t = duration(attractor, steps);
    Ok(sums.into_iter().map(|x| x.value() / t).collect())
}

/// Fills `w` with a unit vector orthogonal to the orthonormal vectors `done`: the first
/// coordinate axis with a non-zero remainder after Gram–Schmidt.
fn replace_with_orthogonal<S: AsRef<[f64]>>(done: &[S], w: &mut [f64]) {
    for axis in 0..w.len() {
        w.fill(0.0);
        w[axis] = 1.0;
        for u in done {
            let p = dot(u.as_ref(), w);
            w.iter_mut().zip(u.as_ref()).for_each(|(x, &y)| *x -= p * y);
        }
        let norm = dot(w, w).sqrt();
        if norm > 1e-6 {
            w.iter_mut().for_each(|x| *x /= norm);
            return;
        }
    }
}

/// The number of boxes of one grid in a box count.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxCount {
    /// The grid level `k`: boxes of side `ε = L / 2ᵏ`.
    pub level: u32,
    /// The box side `ε` in the points' units.
    pub size: f64,
    /// `N(ε)`, the number of boxes holding at least one point.
    pub boxes: u64,
}

/// The result of [`box_counting_dimension`].
#[derive(Clone, Debug, PartialEq)]
pub struct BoxCounting {
    /// The least-squares slope of `log N(ε)` against `log 1/ε` over the levels asked for.
    pub dimension: f64,
    /// The counts, coarsest grid first.
    pub counts: Vec<BoxCount>,
}

/// The box-counting dimension of a point set: grids of boxes of side `ε = L/2ᵏ` for every
/// level `k` in `levels`, where `L` is the largest side of the points' bounding box (the grid
/// is anchored at its lower corner), the number `N(ε)` of boxes holding a point, and the
/// least-squares slope of `log N(ε)` against `log 1/ε`.
///
/// **Choice of range.** The slope is only meaningful between two limits. Coarse grids
/// (`k ≲ 2`, a handful of boxes) see the overall shape, not its fine structure. Fine grids
/// undercount: a finite sample of `m` points cannot fill more than `m` boxes, and boxes in
/// sparsely visited parts of the attractor stay empty well before that, so `N(ε)` bends
/// towards the constant `m` and the slope falls. A safe fine end keeps `N(ε)` well below the
/// number of points, about `N(ε) ≤ m/50` (at least 50 points per occupied box on average);
/// [`BoxCounting::counts`] holds every count, so a caller can check that the log-log plot is
/// straight over the levels fitted. For 10⁶ to 10⁷ points of the Hénon attractor, levels 3
/// to 10 (boxes from 1/8 down to 1/1024 of the attractor's width, at least 128 points per
/// occupied box) give 1.261–1.262; shifting either end by one level moves the estimate by
/// about ±0.01, the size of the log-periodic wiggle of the local slopes.
///
/// Counting sorts the points' Morton (Z-order) keys once: a box of a coarser grid is a run
/// of keys with the same leading bits, so every level is counted in one pass.
///
/// ```
/// use fractal_core::box_counting_dimension;
/// // A filled square of 256 × 256 points: dimension 2 at every scale down to the spacing.
/// let square: Vec<[f64; 2]> = (0..256 * 256)
///     .map(|i| [f64::from(i % 256), f64::from(i / 256)])
///     .collect();
/// let d = box_counting_dimension(&square, 1..=6)?;
/// assert!((d.dimension - 2.0).abs() < 1e-9);
/// assert_eq!(d.counts[0].boxes, 4);
/// # Ok::<(), fractal_core::Error>(())
/// ```
///
/// # Errors
/// [`Error::OutOfRange`] for an empty point set, fewer than two levels, or a finest level over
/// 32 or over `64 / N` (the keys are 64 bits); [`Error::NonFinite`] for a non-finite
/// coordinate; [`Error::Unsupported`] for `N = 0`.
pub fn box_counting_dimension<const N: usize>(
    points: &[[f64; N]],
    levels: RangeInclusive<u32>,
) -> Result<BoxCounting, Error> {
    if N == 0 {
        return Err(Error::Unsupported(
            "box counting needs at least one coordinate",
        ));
    }
    if points.is_empty() {
        return Err(Error::OutOfRange {
            name: "points",
            value: 0.0,
            expected: "at least one point",
        });
    }
    let (coarsest, finest) = (*levels.start(), *levels.end());
    if coarsest >= finest {
        return Err(Error::OutOfRange {
            name: "levels",
            value: f64::from(finest),
            expected: "a range of at least two levels",
        });
    }
    if finest > 32 || finest as usize * N > 64 {
        return Err(Error::OutOfRange {
            name: "levels",
            value: f64::from(finest),
            expected: "a finest level of at most 32 and at most 64 / N",
        });
    }
    let mut lo = [f64::INFINITY; N];
    let mut hi = [f64::NEG_INFINITY; N];
    for p in points {
        for d in 0..N {
            let c = p[d];
            if !c.is_finite() {
                return Err(Error::NonFinite {
                    name: "points",
                    value: c,
                });
            }
            lo[d] = lo[d].min(c);
            hi[d] = hi[d].max(c);
        }
    }
    let extent = (0..N).map(|d| hi[d] - lo[d]).fold(0.0, f64::max);
    // A single point (or all equal): any side works, every grid has one box.
    let side = if extent > 0.0 && extent.is_finite() {
        extent
    } else {
        1.0
    };
    let cells = (1u64 << finest) as f64;
    let top = (1u64 << finest) - 1;
    let mut keys: Vec<u64> = points
        .iter()
        .map(|p| {
            let mut key = 0u64;
            let idx: [u64; N] = core::array::from_fn(|d| {
                let t = ((p[d] - lo[d]) / side * cells).floor();
                // `as` saturates; the clamp puts the far edge into the last box.
                (t as u64).min(top)
            });
            for bit in (0..finest).rev() {
                for i in idx {
                    key = (key << 1) | ((i >> bit) & 1);
                }
            }
            key
        })
        .collect();
    keys.sort_unstable();
    keys.dedup();
    let counts: Vec<BoxCount> = (coarsest..=finest)
        .map(|level| {
            let shift = (finest - level) as usize * N;
            let mut boxes = 0u64;
            let mut last = None;
            for &k in &keys {
                let b = if shift >= 64 { 0 } else { k >> shift };
                if last != Some(b) {
                    boxes += 1;
                    last = Some(b);
                }
            }
            BoxCount {
                level,
                size: side / f64::from(level).exp2(),
                boxes,
            }
        })
        .collect();
    // Slope of log2 N against k = log2(L/ε): the same as ln N against ln(1/ε).
    let m = counts.len() as f64;
    let xm = counts.iter().map(|c| f64::from(c.level)).sum::<f64>() / m;
    let ym = counts.iter().map(|c| (c.boxes as f64).log2()).sum::<f64>() / m;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for c in &counts {
        let (x, y) = (f64::from(c.level) - xm, (c.boxes as f64).log2() - ym);
        sxy += x * y;
        sxx += x * x;
    }
    Ok(BoxCounting {
        dimension: sxy / sxx,
        counts,
    })
}
