//! The lane kernel: N orbits iterated side by side in fixed-size arrays that LLVM turns into
//! vector instructions (8 × f64 or 16 × f32 per block), compiled for the instruction set
//! `crate::simd` selects at run time.
//!
//! Each lane follows exactly the scalar loop of `reference.rs`: test `|z|² > R²`, stop at
//! the limit, step with the family's own step function. A lane that stops is frozen (its `z`
//! and `dz` are no longer updated) while the others go on, so an escaped lane reports the
//! same `z`, `dz` and count as the scalar loop, bit for bit.

use num_complex::{Complex, Complex64};

use super::{
    Escape, Outcome,
    family::{burning_ship_step, quadratic_step, tricorn_step},
    reference::outside,
};
use crate::{
    Real,
    simd::{self, LaneTask, SimdLevel},
};

/// The maps that have a lane kernel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// `z² + c`.
    Quadratic,
    /// `(|x| + i|y|)² + c`.
    BurningShip,
    /// `z̄² + c`.
    Tricorn,
}

/// What to iterate: the map, the limits, and whether this is a Julia set.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Job {
    pub(crate) kernel: Kernel,
    pub(crate) max: u32,
    /// Escape radius squared, in f64 (converted to `T` once).
    pub(crate) r2: f64,
    /// `Some(c)` for a Julia set, `None` for the parameter plane.
    pub(crate) julia_c: Option<[f64; 2]>,
    pub(crate) derivative: bool,
    pub(crate) periodicity: bool,
    /// A test proving parameter-plane points bounded (the Mandelbrot cardioid and disc).
    pub(crate) interior: Option<fn(Complex64) -> bool>,
}

/// Steps between checks whether any lane is still running.
const CHUNK: u32 = 8;

/// Iterates every point of `points` into `out` (same length) on the detected SIMD level.
pub(crate) fn run<T: Real>(job: &Job, points: &[Complex<T>], out: &mut [Escape<T>]) {
    run_at(simd::simd_level(), job, points, out);
}

/// Iterates on the given SIMD level (the portable build where the CPU lacks it).
pub(crate) fn run_at<T: Real>(
    level: SimdLevel,
    job: &Job,
    points: &[Complex<T>],
    out: &mut [Escape<T>],
) {
    simd::run_at(level, Task { job, points, out });
}

struct Task<'a, T> {
    job: &'a Job,
    points: &'a [Complex<T>],
    out: &'a mut [Escape<T>],
}

impl<T: Real> LaneTask for Task<'_, T> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        // 16 lanes: two 512-bit (or four 256-bit) vectors of f64, one (or two) of f32, enough
        // independent chains to hide the multiply and add latencies. (With 8 lanes of f64,
        // LLVM 20 left the f64 kernel scalar; 32 lanes of f32 were faster without interior
        // shortcuts and slower with them, the default.)
        dispatch::<T, 16>(self.job, self.points, self.out);
    }
}

#[inline(always)]
fn dispatch<T: Real, const N: usize>(job: &Job, points: &[Complex<T>], out: &mut [Escape<T>]) {
    match (job.kernel, job.derivative) {
        (Kernel::Quadratic, true) => blocks::<T, N, _>(job, points, out, |z, dz, c, dc| {
            quadratic_step(z, dz, c, dc, true)
        }),
        (Kernel::Quadratic, false) => blocks::<T, N, _>(job, points, out, |z, dz, c, dc| {
            quadratic_step(z, dz, c, dc, false)
        }),
        (Kernel::BurningShip, true) => blocks::<T, N, _>(job, points, out, |z, dz, c, dc| {
            burning_ship_step(z, dz, c, dc, true)
        }),
        (Kernel::BurningShip, false) => blocks::<T, N, _>(job, points, out, |z, dz, c, dc| {
            burning_ship_step(z, dz, c, dc, false)
        }),
        (Kernel::Tricorn, true) => blocks::<T, N, _>(job, points, out, |z, dz, c, dc| {
            tricorn_step(z, dz, c, dc, true)
        }),
        (Kernel::Tricorn, false) => blocks::<T, N, _>(job, points, out, |z, dz, c, dc| {
            tricorn_step(z, dz, c, dc, false)
        }),
    }
}

type Pair<T> = [T; 2];

/// Packs the points that need iterating into blocks of N lanes and scatters the results.
/// Points an interior test proves bounded never take a lane, so blocks stay full of real work.
#[inline(always)]
fn blocks<T: Real, const N: usize, S>(
    job: &Job,
    points: &[Complex<T>],
    out: &mut [Escape<T>],
    step: S,
) where
    S: Fn(Pair<T>, Pair<T>, Pair<T>, T) -> (Pair<T>, Pair<T>) + Copy,
{
    let zero = Complex::new(T::zero(), T::zero());
    let mut lane_pts = [zero; N];
    let mut index = [0usize; N];
    let mut k = 0;
    for (i, p) in points.iter().enumerate() {
        if job
            .interior
            .is_some_and(|inside| inside(Complex64::new(p.re.to_f64(), p.im.to_f64())))
        {
            out[i] = Escape::bounded(job.max, zero);
            continue;
        }
        lane_pts[k] = *p;
        index[k] = i;
        k += 1;
        if k == N {
            let results = block::<T, N, S>(job, &lane_pts, step);
            for (&i, r) in index.iter().zip(&results) {
                out[i] = *r;
            }
            k = 0;
        }
    }
    if k > 0 {
        // Pad the last block with copies of its first point; their results are dropped.
        for l in k..N {
            lane_pts[l] = lane_pts[0];
        }
        let results = block::<T, N, S>(job, &lane_pts, step);
        for (&i, r) in index[..k].iter().zip(&results) {
            out[i] = *r;
        }
    }
}

/// The state of one block of N orbits. Lanes that stop keep their result in `rz`/`rdz`; in
/// the unchecked phase their working state goes on evolving unused.
struct Block<T, const N: usize> {
    x: [T; N],
    y: [T; N],
    dx: [T; N],
    dy: [T; N],
    cx: [T; N],
    cy: [T; N],
    dc: T,
    r2: T,
    /// Lanes still iterating.
    active: [bool; N],
    /// Lanes that escaped, with their count and their `z`, `dz` at that step.
    escaped: [bool; N],
    count: [u32; N],
    rz: [[T; 2]; N],
    rdz: [[T; 2]; N],
    /// The step count of every active lane (they all start together).
    n: u32,
    /// Brent's saved iterate and when to save the next one.
    sx: [T; N],
    sy: [T; N],
    next_save: u32,
}

impl<T: Real, const N: usize> Block<T, N> {
    /// Tests `z_n` of the active lanes; escaped ones stop with count `n` and their state.
    #[inline(always)]
    fn test(&mut self) {
        for l in 0..N {
            let e = self.active[l] & outside([self.x[l], self.y[l]], self.r2);
            self.escaped[l] |= e;
            self.count[l] = if e { self.n } else { self.count[l] };
            self.rz[l] = if e {
                [self.x[l], self.y[l]]
            } else {
                self.rz[l]
            };
            self.rdz[l] = if e {
                [self.dx[l], self.dy[l]]
            } else {
                self.rdz[l]
            };
            self.active[l] &= !e;
        }
    }

    /// One step of every lane, active or not (stopped lanes' results are kept elsewhere).
    #[inline(always)]
    fn step<S>(&mut self, step: S)
    where
        S: Fn(Pair<T>, Pair<T>, Pair<T>, T) -> (Pair<T>, Pair<T>),
    {
        for l in 0..N {
            let ([x, y], [dx, dy]) = step(
                [self.x[l], self.y[l]],
                [self.dx[l], self.dy[l]],
                [self.cx[l], self.cy[l]],
                self.dc,
            );
            (self.x[l], self.y[l], self.dx[l], self.dy[l]) = (x, y, dx, dy);
        }
        self.n += 1;
    }

    /// Exact cycle detection (Brent): an active lane whose iterate equals its saved one bit
    /// for bit is periodic and stops as bounded. Saves the iterate once `n` reaches
    /// `next_save`. Checking at any subset of steps is still exact; it only finds the cycle
    /// later. See `reference::iterate_periodic`.
    #[inline(always)]
    fn periodicity(&mut self) {
        for l in 0..N {
            self.active[l] &= !((self.x[l] == self.sx[l]) & (self.y[l] == self.sy[l]));
        }
        if self.n >= self.next_save {
            self.sx = self.x;
            self.sy = self.y;
            self.next_save = self.n.saturating_mul(2);
        }
    }

    #[inline(always)]
    fn any_active(&self) -> bool {
        self.active.iter().any(|&a| a)
    }
}

/// Iterates one block of N points.
///
/// Steps run in chunks of [`CHUNK`] without escape tests (no masks, no blends); after a chunk
/// one test tells whether any active lane left the escape disc. Escape is monotone — once
/// `|z| > R ≥ max(2, |c|)`, `|f(z) + c| > |z|` for these maps, and NaN stays NaN — so a
/// lane inside at the end of a chunk was inside at every step of it. If some lane did
/// escape, the block goes back to the chunk's start and replays it step by step with a test
/// after each step, which finds the exact escape step and iterate. The results are therefore
/// those of the plain loop.
#[inline(always)]
fn block<T: Real, const N: usize, S>(job: &Job, pts: &[Complex<T>; N], step: S) -> [Escape<T>; N]
where
    S: Fn(Pair<T>, Pair<T>, Pair<T>, T) -> (Pair<T>, Pair<T>) + Copy,
{
    let zero = T::zero();
    let x: [T; N] = core::array::from_fn(|l| pts[l].re);
    let y: [T; N] = core::array::from_fn(|l| pts[l].im);
    let (cx, cy, n0, dc) = match job.julia_c {
        Some([jx, jy]) => ([T::from_f64(jx); N], [T::from_f64(jy); N], 0, zero),
        None => (x, y, 1, T::one()),
    };
    let mut b = Block {
        x,
        y,
        dx: [T::one(); N],
        dy: [zero; N],
        cx,
        cy,
        dc,
        r2: T::from_f64(job.r2),
        active: [true; N],
        escaped: [false; N],
        count: [job.max; N],
        rz: [[zero; 2]; N],
        rdz: [[zero; 2]; N],
        n: n0,
        sx: x,
        sy: y,
        next_save: n0.saturating_add(1),
    };
    b.test();
    while b.any_active() && b.n < job.max {
        if job.max - b.n >= CHUNK {
            let saved = (b.x, b.y, b.dx, b.dy);
            for _ in 0..CHUNK {
                b.step(step);
            }
            let left = (0..N).any(|l| b.active[l] & outside([b.x[l], b.y[l]], b.r2));
            if !left {
                if job.periodicity {
                    b.periodicity();
                }
                continue;
            }
            (b.x, b.y, b.dx, b.dy) = saved;
            b.n -= CHUNK;
        }
        // Checked steps: the replay of a chunk in which a lane escaped, or the tail before
        // the iteration limit.
        let steps = CHUNK.min(job.max - b.n);
        for _ in 0..steps {
            b.step(step);
            b.test();
            if job.periodicity {
                b.periodicity();
            }
        }
    }

    core::array::from_fn(|l| {
        if b.escaped[l] {
            Escape {
                iterations: b.count[l],
                outcome: Outcome::Escaped,
                z: Complex::new(b.rz[l][0], b.rz[l][1]),
                dz: Complex::new(b.rdz[l][0], b.rdz[l][1]),
            }
        } else {
            Escape::bounded(job.max, Complex::new(b.x[l], b.y[l]))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::escape::reference::{Orbit, iterate_plain};
    use crate::{BurningShip, EscapeTime, Julia, Mandelbrot, Tricorn, escape::family::Family};
    use proptest::prelude::*;

    /// The plain scalar loop for one point, the reference for every lane result.
    fn plain<T: Real, F: Family>(
        f: &F,
        julia: Option<[f64; 2]>,
        p: Complex<T>,
        max: u32,
        r: f64,
    ) -> Escape<T> {
        let orbit = match julia {
            Some([jx, jy]) => Orbit {
                n0: 0,
                z: [p.re, p.im],
                dz: [T::one(), T::zero()],
                c: [T::from_f64(jx), T::from_f64(jy)],
                dc: T::zero(),
            },
            None => Orbit {
                n0: 1,
                z: [p.re, p.im],
                dz: [T::one(), T::zero()],
                c: [p.re, p.im],
                dc: T::one(),
            },
        };
        iterate_plain(f, orbit, max, T::from_f64(r * r), true)
    }

    /// Bitwise equality (widening f32 to f64 is exact and injective on non-NaN values).
    fn bits<T: Real>(v: T) -> u64 {
        v.to_f64().to_bits()
    }

    fn same<T: Real>(a: &Escape<T>, b: &Escape<T>) -> bool {
        a.outcome == b.outcome
            && a.iterations == b.iterations
            && (!a.escaped()
                || [a.z.re, a.z.im, a.dz.re, a.dz.im].map(bits)
                    == [b.z.re, b.z.im, b.dz.re, b.dz.im].map(bits))
    }

    fn check_all_levels<T: Real, F: Family + EscapeTime<T>>(
        f: &F,
        julia: Option<[f64; 2]>,
        job: Job,
        points: &[Complex<T>],
    ) -> Result<(), TestCaseError> {
        let radius = job.r2.sqrt();
        for level in simd::available_levels() {
            let mut out =
                vec![Escape::bounded(0, Complex::new(T::zero(), T::zero())); points.len()];
            run_at(level, &job, points, &mut out);
            for (p, o) in points.iter().zip(&out) {
                let r = plain(f, julia, *p, job.max, radius);
                prop_assert!(
                    same(o, &r),
                    "level {level:?} point {p:?}: lanes {o:?} vs plain {r:?}"
                );
            }
        }
        Ok(())
    }

    fn points<T: Real>(raw: &[(f64, f64)]) -> Vec<Complex<T>> {
        raw.iter()
            .map(|&(x, y)| Complex::new(T::from_f64(x), T::from_f64(y)))
            .collect()
    }

    fn job(kernel: Kernel, max: u32, julia_c: Option<[f64; 2]>, checks: bool) -> Job {
        Job {
            kernel,
            max,
            r2: 256.0 * 256.0,
            julia_c,
            derivative: true,
            periodicity: checks,
            interior: if checks && julia_c.is_none() && kernel == Kernel::Quadratic {
                Some(crate::escape::family::in_main_cardioid_or_bulb)
            } else {
                None
            },
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Every SIMD level, with and without interior shortcuts, matches the plain loop on
        /// points around the Mandelbrot set (counts, outcomes, and z, dz of escaped points).
        #[test]
        fn lanes_match_plain_loop_mandelbrot(
            raw in prop::collection::vec((-2.2f64..0.8, -1.3f64..1.3), 1..40),
            max in 1u32..600,
            checks in any::<bool>(),
        ) {
            let m = Mandelbrot::new();
            check_all_levels(&m, None, job(Kernel::Quadratic, max, None, checks), &points::<f64>(&raw))?;
            check_all_levels(&m, None, job(Kernel::Quadratic, max, None, checks), &points::<f32>(&raw))?;
        }

        #[test]
        fn lanes_match_plain_loop_other_families(
            raw in prop::collection::vec((-2.2f64..1.5, -2.0f64..1.3), 1..40),
            max in 1u32..400,
            checks in any::<bool>(),
            c in (-1.0f64..1.0, -1.0f64..1.0),
        ) {
            let b = BurningShip::new();
            let t = Tricorn::new();
            check_all_levels(&b, None, job(Kernel::BurningShip, max, None, checks), &points::<f64>(&raw))?;
            check_all_levels(&t, None, job(Kernel::Tricorn, max, None, checks), &points::<f32>(&raw))?;
            let jc = Some([c.0, c.1]);
            let j = Julia::new(Mandelbrot::new(), Complex64::new(c.0, c.1)).unwrap();
            let mut jjob = job(Kernel::Quadratic, max, jc, checks);
            jjob.r2 = j.radius() * j.radius();
            check_all_levels(j.family(), jc, jjob, &points::<f64>(&raw))?;
        }
    }
}
