//! Strange attractors: iterated maps and flows behind one trait, their orbits, density
//! images, Lyapunov exponents and box-counting dimensions.
//!
//! - [`Attractor`]: one step of a map (or of an ODE integrator), a 2D projection for
//!   rendering, the tangent map for the Lyapunov estimators, and a lane kernel that iterates
//!   many orbits at once. Implemented by [`Clifford`], [`DeJong`], [`Henon`] and [`Lorenz`];
//!   users add their own maps by implementing `step`, `project` and `start`.
//! - [`Orbit`]: an iterator over the states of one orbit, after a transient.
//! - [`attractor_histogram`], [`render_attractor`]: the density of many orbits in a
//!   [`Viewport`](crate::Viewport), tone-mapped through a [`Palette`](crate::Palette),
//!   bit-identical on any number of threads.
//! - [`lyapunov_exponent`], [`lyapunov_spectrum`], [`box_counting_dimension`]: the analysis.
//!
//! Every orbit is checked against the attractor's [`escape_radius`](Attractor::escape_radius):
//! an orbit that leaves it (or becomes non-finite) is reported as
//! [`Error::Diverged`](crate::Error::Diverged), never drawn as an empty image.

mod analysis;
mod maps;
mod sampling;
mod trig;

pub use analysis::{
    BoxCount, BoxCounting, box_counting_dimension, lyapunov_exponent, lyapunov_spectrum,
};
pub use maps::{Clifford, DeJong, Henon, Lorenz, TRIG_PARAMETER_LIMIT};
pub use sampling::{
    AttractorSampling, accumulate_attractor, attractor_histogram, render_attractor,
    render_attractor_with_progress,
};

use crate::Error;

/// The state vector of an [`Attractor`]: a fixed-size array of coordinates, `[f64; N]`.
///
/// Implemented for every `T` with these bounds, which `[f64; N]` has for `N ≤ 32`.
pub trait AttractorState:
    Copy + Default + PartialEq + core::fmt::Debug + Send + Sync + AsRef<[f64]> + AsMut<[f64]>
{
}

impl<T> AttractorState for T where
    T: Copy + Default + PartialEq + core::fmt::Debug + Send + Sync + AsRef<[f64]> + AsMut<[f64]>
{
}

/// Relative step of the central finite differences in the default
/// [`Attractor::tangent`]: about the cube root of the f64 epsilon, which balances the
/// truncation error (∝ h²) against rounding (∝ ε/h), for about 10 correct digits.
pub const ATTRACTOR_TANGENT_STEP: f64 = 6e-6;

/// Orbits advanced together by [`Attractor::advance`]: the lane width of the kernels and the
/// size of a chunk of work in the density functions.
pub const ATTRACTOR_LANES: usize = 16;

/// The escape radius [`Attractor::escape_radius`] defaults to.
pub const ATTRACTOR_ESCAPE_RADIUS: f64 = 1e10;

/// A discrete dynamical system whose orbits settle on an attractor: an iterated map, or an ODE
/// integrated with a fixed step (then [`time_step`](Attractor::time_step) is `Some(dt)`).
///
/// Only [`step`](Attractor::step), [`project`](Attractor::project) and
/// [`start`](Attractor::start) are required. The tangent map has a finite-difference default;
/// override it with the exact Jacobian when you have one. The lane kernel
/// [`advance`](Attractor::advance) defaults to the plain loop; the built-in maps override it
/// with kernels that LLVM vectorises, and they give the same bits as `step`.
///
/// ```
/// use fractal_core::{Attractor, Orbit};
///
/// /// The Lozi map (R. Lozi, J. Phys. Colloques 39, C5-9, 1978), a = 1.7, b = 0.5:
/// /// x' = 1 − a|x| + y, y' = b x.
/// struct Lozi;
/// impl Attractor for Lozi {
///     type State = [f64; 2];
///     fn step(&self, [x, y]: [f64; 2]) -> [f64; 2] {
///         [1.0 - 1.7 * x.abs() + y, 0.5 * x]
///     }
///     fn project(&self, s: [f64; 2]) -> [f64; 2] {
///         s
///     }
///     fn start(&self) -> [f64; 2] {
///         [0.0, 0.0]
///     }
/// }
/// // The Lozi attractor lies in |x| ≤ 1.5.
/// let orbit = Orbit::new(Lozi, [0.0, 0.0], 100)?;
/// assert!(orbit.take(10_000).all(|[x, _]| x.abs() < 1.5));
/// // Its largest Lyapunov exponent (Sprott 2003: 0.4703), from the finite-difference
/// // default tangent map.
/// let lambda = fractal_core::lyapunov_exponent(&Lozi, [0.0, 0.0], 100, 100_000)?;
/// assert!((lambda - 0.47).abs() < 0.02);
/// # Ok::<(), fractal_core::Error>(())
/// ```
pub trait Attractor {
    /// The state: a point of `Rᴺ` as `[f64; N]`.
    type State: AttractorState;

    /// One step of the map (for a flow: one step of the integrator).
    fn step(&self, state: Self::State) -> Self::State;

    /// The plane point a state is drawn at (`[x, y]` in plane units).
    fn project(&self, state: Self::State) -> [f64; 2];

    /// A starting point in the basin of the attractor.
    fn start(&self) -> Self::State;

    /// The tangent map: the Jacobian of [`step`](Attractor::step) at `state` applied to `v`.
    ///
    /// The default is the central difference `(f(s + h v) − f(s − h v)) / 2h` with
    /// `h = ATTRACTOR_TANGENT_STEP · (1 + |s|∞) / |v|∞` (see [`ATTRACTOR_TANGENT_STEP`]),
    /// accurate to about ten digits for smooth maps; `v = 0` gives 0.
    fn tangent(&self, state: Self::State, v: Self::State) -> Self::State {
        finite_difference_tangent(self, state, v)
    }

    /// The time one step covers: `Some(dt)` for an integrated flow (Lyapunov exponents are then
    /// per unit time), `None` (the default) for a map (per iteration).
    fn time_step(&self) -> Option<f64> {
        None
    }

    /// An orbit with a coordinate outside `[−R, R]` (or non-finite) counts as diverged.
    /// Defaults to [`ATTRACTOR_ESCAPE_RADIUS`]; starting points must lie inside.
    fn escape_radius(&self) -> f64 {
        ATTRACTOR_ESCAPE_RADIUS
    }

    /// Advances [`ATTRACTOR_LANES`] orbits side by side by `steps` steps; after each step,
    /// calls `visit(xs, ys)` with their projected points (`[xs[i], ys[i]]` is
    /// [`project`](Attractor::project) of state `i`).
    ///
    /// Returns `false` if some state had a coordinate outside `[−R, R]` (or non-finite) after
    /// some step, `R` the [`escape_radius`](Attractor::escape_radius); the states are then
    /// still advanced and visited, and callers discard the results.
    ///
    /// The default steps the orbits one after the other through [`step`](Attractor::step).
    /// The built-in maps override it with kernels that hold the orbits in arrays, one per
    /// coordinate, which LLVM turns into vector instructions; an override must give the same
    /// states, bit for bit, as repeated `step` calls, and the same answer.
    fn advance<V>(
        &self,
        states: &mut [Self::State; ATTRACTOR_LANES],
        steps: u32,
        mut visit: V,
    ) -> bool
    where
        V: FnMut(&[f64; ATTRACTOR_LANES], &[f64; ATTRACTOR_LANES]),
        Self: Sized,
    {
        let radius = self.escape_radius();
        let mut inside = true;
        let (mut xs, mut ys) = ([0.0; ATTRACTOR_LANES], [0.0; ATTRACTOR_LANES]);
        for _ in 0..steps {
            for (i, s) in states.iter_mut().enumerate() {
                *s = self.step(*s);
                inside &= !escaped(s.as_ref(), radius);
                [xs[i], ys[i]] = self.project(*s);
            }
            visit(&xs, &ys);
        }
        inside
    }

    /// The orbit from [`start`](Attractor::start), after `transient` steps.
    ///
    /// # Errors
    /// As [`Orbit::new`].
    fn orbit(self, transient: u64) -> Result<Orbit<Self>, Error>
    where
        Self: Sized,
    {
        let start = self.start();
        Orbit::new(self, start, transient)
    }
}

impl<A: Attractor> Attractor for &A {
    type State = A::State;
    #[inline]
    fn step(&self, state: Self::State) -> Self::State {
        (**self).step(state)
    }
    #[inline]
    fn project(&self, state: Self::State) -> [f64; 2] {
        (**self).project(state)
    }
    fn start(&self) -> Self::State {
        (**self).start()
    }
    fn tangent(&self, state: Self::State, v: Self::State) -> Self::State {
        (**self).tangent(state, v)
    }
    fn time_step(&self) -> Option<f64> {
        (**self).time_step()
    }
    fn escape_radius(&self) -> f64 {
        (**self).escape_radius()
    }
    #[inline]
    fn advance<V>(&self, states: &mut [Self::State; ATTRACTOR_LANES], steps: u32, visit: V) -> bool
    where
        V: FnMut(&[f64; ATTRACTOR_LANES], &[f64; ATTRACTOR_LANES]),
    {
        (**self).advance(states, steps, visit)
    }
}

/// Whether a state has a coordinate outside `[−radius, radius]` or a NaN.
#[inline(always)]
pub(crate) fn escaped(state: &[f64], radius: f64) -> bool {
    !state.iter().all(|c| c.abs() <= radius)
}

/// Checks a starting point: finite and inside the escape radius.
pub(crate) fn check_start<A: Attractor + ?Sized>(a: &A, start: &A::State) -> Result<(), Error> {
    let radius = a.escape_radius();
    if radius.is_nan() || radius <= 0.0 {
        return Err(Error::OutOfRange {
            name: "escape_radius",
            value: radius,
            expected: "greater than 0",
        });
    }
    if start.as_ref().is_empty() {
        return Err(Error::Unsupported(
            "an attractor state needs at least one coordinate",
        ));
    }
    for &c in start.as_ref() {
        finite("start", c)?;
        if c.abs() > radius {
            return Err(Error::OutOfRange {
                name: "start",
                value: c,
                expected: "inside the attractor's escape radius",
            });
        }
    }
    Ok(())
}

/// Checks that `value` is finite, naming it in the error otherwise.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}

fn finite_difference_tangent<A: Attractor + ?Sized>(a: &A, s: A::State, v: A::State) -> A::State {
    let norm = |x: &[f64]| x.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    let (sn, vn) = (norm(s.as_ref()), norm(v.as_ref()));
    let mut out = A::State::default();
    if vn == 0.0 {
        return out;
    }
    let h = ATTRACTOR_TANGENT_STEP * (1.0 + sn) / vn;
    let (mut plus, mut minus) = (s, s);
    for ((p, m), (&si, &vi)) in plus
        .as_mut()
        .iter_mut()
        .zip(minus.as_mut().iter_mut())
        .zip(s.as_ref().iter().zip(v.as_ref()))
    {
        *p = si + h * vi;
        *m = si - h * vi;
    }
    let (fp, fm) = (a.step(plus), a.step(minus));
    for ((o, &p), &m) in out.as_mut().iter_mut().zip(fp.as_ref()).zip(fm.as_ref()) {
        *o = (p - m) / (2.0 * h);
    }
    out
}

/// The orbit of one state: an iterator over the states after each step, once a transient
/// has been discarded.
///
/// The iterator is infinite while the orbit stays inside the
/// [`escape_radius`](Attractor::escape_radius); a state outside it ends the iteration (that
/// state is not yielded) and [`diverged_at`](Orbit::diverged_at) tells at which step.
///
/// ```
/// use fractal_core::{Attractor, Henon};
/// // After a transient every point of the Hénon orbit lies on the attractor, within
/// // |x| < 1.3, |y| < 0.4 (Hénon 1976).
/// let orbit = Henon::default().orbit(1000)?;
/// for [x, y] in orbit.take(10_000) {
///     assert!(x.abs() < 1.3 && y.abs() < 0.4);
/// }
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Orbit<A: Attractor> {
    attractor: A,
    state: A::State,
    steps: u64,
    radius: f64,
    diverged: Option<u64>,
}

impl<A: Attractor> Orbit<A> {
    /// The orbit of `start`, after `transient` steps have been taken and discarded.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::OutOfRange`] for a start point that is not finite or
    /// lies outside the escape radius; [`Error::Diverged`] if the orbit leaves it during the
    /// transient.
    pub fn new(attractor: A, start: A::State, transient: u64) -> Result<Self, Error> {
        check_start(&attractor, &start)?;
        let radius = attractor.escape_radius();
        let mut orbit = Self {
            attractor,
            state: start,
            steps: 0,
            radius,
            diverged: None,
        };
        for _ in 0..transient {
            if orbit.next().is_none() {
                return Err(Error::Diverged { step: orbit.steps });
            }
        }
        Ok(orbit)
    }

    /// The current state (the last one yielded, or the state after the transient).
    pub fn state(&self) -> A::State {
        self.state
    }

    /// Steps taken so far, the transient included.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The step at which the orbit left the escape radius, if it has.
    pub fn diverged_at(&self) -> Option<u64> {
        self.diverged
    }

    /// The attractor.
    pub fn attractor(&self) -> &A {
        &self.attractor
    }
}

impl<A: Attractor> Iterator for Orbit<A> {
    type Item = A::State;

    #[inline]
    fn next(&mut self) -> Option<A::State> {
        if self.diverged.is_some() {
            return None;
        }
        let next = self.attractor.step(self.state);
        self.steps += 1;
        if escaped(next.as_ref(), self.radius) {
            self.diverged = Some(self.steps);
            return None;
        }
        self.state = next;
        Some(next)
    }
}
