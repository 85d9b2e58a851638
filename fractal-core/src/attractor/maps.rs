//! The built-in attractors: the Clifford, Peter de Jong and Hénon maps and the Lorenz flow.

use super::{ATTRACTOR_LANES as LANES, Attractor, finite, trig};
use crate::Error;

/// Largest `|parameter|` of the trigonometric maps: it keeps every sine argument after the
/// first step under `1e3 · (1 + 1e3) ≈ 1e6`, inside the range where the crate's sine is
/// accurate to a few ulps. The published attractors use parameters of size 1 to 3.
pub const TRIG_PARAMETER_LIMIT: f64 = 1e3;

/// Escape radius of the trigonometric maps: their orbits never leave `|x|, |y| ≤ 1 + 1e3`,
/// so this only bounds starting points (and with them the first sine arguments).
const TRIG_RADIUS: f64 = 1e6;

fn trig_parameters(names: [&'static str; 4], values: [f64; 4]) -> Result<[f64; 4], Error> {
    for (name, v) in names.into_iter().zip(values) {
        finite(name, v)?;
        if v.abs() > TRIG_PARAMETER_LIMIT {
            return Err(Error::OutOfRange {
                name,
                value: v,
                expected: "|parameter| ≤ TRIG_PARAMETER_LIMIT (1000)",
            });
        }
    }
    Ok(values)
}

/// The lane kernel of the planar maps: `LANES` orbits in two arrays (x and y), the map
/// applied lane by lane (the same inlined function as the scalar `step`, so the same bits),
/// the escape test accumulated without branches.
#[inline(always)]
fn advance_planar<F, V>(
    states: &mut [[f64; 2]; LANES],
    steps: u32,
    radius: Option<f64>,
    map: F,
    mut visit: V,
) -> bool
where
    F: Fn(f64, f64) -> [f64; 2],
    V: FnMut(&[f64; LANES], &[f64; LANES]),
{
    let mut x: [f64; LANES] = core::array::from_fn(|i| states[i][0]);
    let mut y: [f64; LANES] = core::array::from_fn(|i| states[i][1]);
    let mut ok = [true; LANES];
    for _ in 0..steps {
        for i in 0..LANES {
            [x[i], y[i]] = map(x[i], y[i]);
        }
        if let Some(r) = radius {
            for i in 0..LANES {
                ok[i] &= (x[i].abs() <= r) & (y[i].abs() <= r);
            }
        }
        visit(&x, &y);
    }
    for (i, s) in states.iter_mut().enumerate() {
        *s = [x[i], y[i]];
    }
    ok.iter().all(|&o| o)
}

/// The Clifford attractor (Clifford A. Pickover, *Chaos in Wonderland: Visual Adventures in a
/// Fractal World*, St. Martin's Press, 1994; also on Paul Bourke's pages,
/// <https://paulbourke.net/fractals/clifford/>):
///
/// `x' = sin(a y) + c cos(a x)`, `y' = sin(b x) + d cos(b y)`.
///
/// The default is `a = −1.4, b = 1.6, c = 1.0, d = 0.7`. Orbits stay in
/// `|x| ≤ 1 + |c|, |y| ≤ 1 + |d|`. The sines and cosines are the crate's own deterministic
/// polynomial (a few ulps from `f64::sin`), the same on every path, so orbits are
/// bit-identical in the scalar and lane kernels and on every platform.
///
/// ```
/// use fractal_core::{Attractor, Clifford};
/// let c = Clifford::default();
/// let [x, y] = c.step([0.0, 0.0]);
/// assert_eq!([x, y], [c.c(), c.d()]); // sin 0 + c cos 0 = c
/// assert!(Clifford::new(f64::NAN, 1.0, 1.0, 1.0).is_err());
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clifford {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
}

impl Default for Clifford {
    fn default() -> Self {
        Self {
            a: -1.4,
            b: 1.6,
            c: 1.0,
            d: 0.7,
        }
    }
}

impl Clifford {
    /// The map with parameters `a, b, c, d`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite parameter, [`Error::OutOfRange`] for one with
    /// `|p| >` [`TRIG_PARAMETER_LIMIT`].
    pub fn new(a: f64, b: f64, c: f64, d: f64) -> Result<Self, Error> {
        let [a, b, c, d] = trig_parameters(["a", "b", "c", "d"], [a, b, c, d])?;
        Ok(Self { a, b, c, d })
    }
    /// Parameter `a`.
    pub fn a(&self) -> f64 {
        self.a
    }
    /// Parameter `b`.
    pub fn b(&self) -> f64 {
        self.b
    }
    /// Parameter `c`.
    pub fn c(&self) -> f64 {
        self.c
    }
    /// Parameter `d`.
    pub fn d(&self) -> f64 {
        self.d
    }

    #[inline(always)]
    fn map(&self, x: f64, y: f64) -> [f64; 2] {
        [
            trig::sin(self.a * y) + self.c * trig::cos(self.a * x),
            trig::sin(self.b * x) + self.d * trig::cos(self.b * y),
        ]
    }
}

impl Attractor for Clifford {
    type State = [f64; 2];
    #[inline]
    fn step(&self, [x, y]: [f64; 2]) -> [f64; 2] {
        self.map(x, y)
    }
    #[inline]
    fn project(&self, s: [f64; 2]) -> [f64; 2] {
        s
    }
    fn start(&self) -> [f64; 2] {
        [0.1, 0.1]
    }
    fn tangent(&self, [x, y]: [f64; 2], [u, v]: [f64; 2]) -> [f64; 2] {
        let (a, b, c, d) = (self.a, self.b, self.c, self.d);
        let (j11, j12) = (-a * c * trig::sin(a * x), a * trig::cos(a * y));
        let (j21, j22) = (b * trig::cos(b * x), -b * d * trig::sin(b * y));
        [j11 * u + j12 * v, j21 * u + j22 * v]
    }
    fn escape_radius(&self) -> f64 {
        TRIG_RADIUS
    }
    fn advance<V>(&self, states: &mut [[f64; 2]; LANES], steps: u32, visit: V) -> bool
    where
        V: FnMut(&[f64; LANES], &[f64; LANES]),
    {
        // Bounded map: no escape test needed (finite starts give finite orbits).
        advance_planar(states, steps, None, |x, y| self.map(x, y), visit)
    }
}

/// The Peter de Jong attractor (Peter de Jong, as published on Paul Bourke's pages,
/// <https://paulbourke.net/fractals/peterdejong/>):
///
/// `x' = sin(a y) − cos(b x)`, `y' = sin(c x) − cos(d y)`.
///
/// The default is `a = 1.4, b = −2.3, c = 2.4, d = −2.1`. Orbits stay in `[−2, 2]²`. Uses the
/// same deterministic sine as [`Clifford`].
///
/// ```
/// use fractal_core::{Attractor, DeJong};
/// let m = DeJong::default();
/// assert_eq!(m.step([0.0, 0.0]), [-1.0, -1.0]); // sin 0 − cos 0
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeJong {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
}

impl Default for DeJong {
    fn default() -> Self {
        Self {
            a: 1.4,
            b: -2.3,
            c: 2.4,
            d: -2.1,
        }
    }
}

impl DeJong {
    /// The map with parameters `a, b, c, d`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite parameter, [`Error::OutOfRange`] for one with
    /// `|p| >` [`TRIG_PARAMETER_LIMIT`].
    pub fn new(a: f64, b: f64, c: f64, d: f64) -> Result<Self, Error> {
        let [a, b, c, d] = trig_parameters(["a", "b", "c", "d"], [a, b, c, d])?;
        Ok(Self { a, b, c, d })
    }
    /// Parameter `a`.
    pub fn a(&self) -> f64 {
        self.a
    }
    /// Parameter `b`.
    pub fn b(&self) -> f64 {
        self.b
    }
    /// Parameter `c`.
    pub fn c(&self) -> f64 {
        self.c
    }
    /// Parameter `d`.
    pub fn d(&self) -> f64 {
        self.d
    }

    #[inline(always)]
    fn map(&self, x: f64, y: f64) -> [f64; 2] {
        [
            trig::sin(self.a * y) - trig::cos(self.b * x),
            trig::sin(self.c * x) - trig::cos(self.d * y),
        ]
    }
}

impl Attractor for DeJong {
    type State = [f64; 2];
    #[inline]
    fn step(&self, [x, y]: [f64; 2]) -> [f64; 2] {
        self.map(x, y)
    }
    #[inline]
    fn project(&self, s: [f64; 2]) -> [f64; 2] {
        s
    }
    fn start(&self) -> [f64; 2] {
        [0.1, 0.1]
    }
    fn tangent(&self, [x, y]: [f64; 2], [u, v]: [f64; 2]) -> [f64; 2] {
        let (a, b, c, d) = (self.a, self.b, self.c, self.d);
        let (j11, j12) = (b * trig::sin(b * x), a * trig::cos(a * y));
        let (j21, j22) = (c * trig::cos(c * x), d * trig::sin(d * y));
        [j11 * u + j12 * v, j21 * u + j22 * v]
    }
    fn escape_radius(&self) -> f64 {
        TRIG_RADIUS
    }
    fn advance<V>(&self, states: &mut [[f64; 2]; LANES], steps: u32, visit: V) -> bool
    where
        V: FnMut(&[f64; LANES], &[f64; LANES]),
    {
        advance_planar(states, steps, None, |x, y| self.map(x, y), visit)
    }
}

/// The Hénon map (M. Hénon, "A two-dimensional mapping with a strange attractor",
/// Commun. Math. Phys. 50, 69–77, 1976):
///
/// `x' = 1 − a x² + y`, `y' = b x`.
///
/// The default is Hénon's `a = 1.4, b = 0.3`. The Jacobian has determinant `−b` everywhere,
/// so the Lyapunov exponents sum to `ln |b|`. For `a` much beyond 1.4 (e.g. `a = 2`) orbits
/// escape to infinity, which the analysis and rendering functions report as
/// [`Error::Diverged`].
///
/// ```
/// use fractal_core::{Attractor, Henon};
/// let h = Henon::default();
/// assert_eq!(h.step([0.0, 0.0]), [1.0, 0.0]);
/// assert_eq!(h.step([1.0, 0.0]), [1.0 - 1.4, 0.3]);
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Henon {
    a: f64,
    b: f64,
}

impl Default for Henon {
    fn default() -> Self {
        Self { a: 1.4, b: 0.3 }
    }
}

impl Henon {
    /// The map with parameters `a, b`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite parameter.
    pub fn new(a: f64, b: f64) -> Result<Self, Error> {
        Ok(Self {
            a: finite("a", a)?,
            b: finite("b", b)?,
        })
    }
    /// Parameter `a`.
    pub fn a(&self) -> f64 {
        self.a
    }
    /// Parameter `b`.
    pub fn b(&self) -> f64 {
        self.b
    }

    #[inline(always)]
    fn map(&self, x: f64, y: f64) -> [f64; 2] {
        [1.0 - self.a * x * x + y, self.b * x]
    }
}

impl Attractor for Henon {
    type State = [f64; 2];
    #[inline]
    fn step(&self, [x, y]: [f64; 2]) -> [f64; 2] {
        self.map(x, y)
    }
    #[inline]
    fn project(&self, s: [f64; 2]) -> [f64; 2] {
        s
    }
    fn start(&self) -> [f64; 2] {
        [0.0, 0.0]
    }
    fn tangent(&self, [x, _]: [f64; 2], [u, v]: [f64; 2]) -> [f64; 2] {
        [-2.0 * self.a * x * u + v, self.b * u]
    }
    fn advance<V>(&self, states: &mut [[f64; 2]; LANES], steps: u32, visit: V) -> bool
    where
        V: FnMut(&[f64; LANES], &[f64; LANES]),
    {
        let r = self.escape_radius();
        advance_planar(states, steps, Some(r), |x, y| self.map(x, y), visit)
    }
}

/// The Lorenz system (E. N. Lorenz, "Deterministic nonperiodic flow", J. Atmos. Sci. 20,
/// 130–141, 1963), integrated with the classical fourth-order Runge–Kutta method:
///
/// `ẋ = σ(y − x)`, `ẏ = x(ρ − z) − y`, `ż = xy − βz`.
///
/// The default is Lorenz's `σ = 10, ρ = 28, β = 8/3` with step `dt = 0.01`. States are
/// `[x, y, z]`, drawn at `(x, z)` (the butterfly). Lyapunov exponents are per unit time.
/// A step too large for RK4's stability (`dt = 0.2` from the default start) makes the orbit
/// blow up, which is reported as [`Error::Diverged`].
///
/// ```
/// use fractal_core::{Attractor, Lorenz};
/// let l = Lorenz::default();
/// // The origin is a fixed point of the flow, hence of every RK4 step.
/// assert_eq!(l.step([0.0, 0.0, 0.0]), [0.0, 0.0, 0.0]);
/// assert!(Lorenz::new(10.0, 28.0, 8.0 / 3.0, 0.0).is_err());
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lorenz {
    sigma: f64,
    rho: f64,
    beta: f64,
    dt: f64,
}

impl Default for Lorenz {
    fn default() -> Self {
        Self {
            sigma: 10.0,
            rho: 28.0,
            beta: 8.0 / 3.0,
            dt: 0.01,
        }
    }
}

impl Lorenz {
    /// The system with parameters `σ, ρ, β` integrated with step `dt`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite parameter or step, [`Error::OutOfRange`] for
    /// `dt ≤ 0`.
    pub fn new(sigma: f64, rho: f64, beta: f64, dt: f64) -> Result<Self, Error> {
        let dt = finite("dt", dt)?;
        if dt <= 0.0 {
            return Err(Error::OutOfRange {
                name: "dt",
                value: dt,
                expected: "greater than 0",
            });
        }
        Ok(Self {
            sigma: finite("sigma", sigma)?,
            rho: finite("rho", rho)?,
            beta: finite("beta", beta)?,
            dt,
        })
    }
    /// The same system with integration step `dt`.
    ///
    /// # Errors
    /// As [`Lorenz::new`].
    pub fn with_dt(self, dt: f64) -> Result<Self, Error> {
        Self::new(self.sigma, self.rho, self.beta, dt)
    }
    /// σ, the Prandtl number.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
    /// ρ, the Rayleigh number (relative to its critical value).
    pub fn rho(&self) -> f64 {
        self.rho
    }
    /// β, the aspect-ratio factor.
    pub fn beta(&self) -> f64 {
        self.beta
    }
    /// The integration step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The vector field at `s`.
    #[inline(always)]
    fn field(&self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        [
            self.sigma * (y - x),
            x * (self.rho - z) - y,
            x * y - self.beta * z,
        ]
    }

    /// The Jacobian of the vector field at `s` applied to `v`.
    #[inline(always)]
    fn field_tangent(&self, [x, y, z]: [f64; 3], [u, v, w]: [f64; 3]) -> [f64; 3] {
        [
            self.sigma * (v - u),
            u * (self.rho - z) - x * w - v,
            u * y + x * v - self.beta * w,
        ]
    }
}

#[inline(always)]
fn axpy(s: [f64; 3], h: f64, k: [f64; 3]) -> [f64; 3] {
    [s[0] + h * k[0], s[1] + h * k[1], s[2] + h * k[2]]
}

#[inline(always)]
fn rk4_combine(s: [f64; 3], h6: f64, k: [[f64; 3]; 4]) -> [f64; 3] {
    core::array::from_fn(|i| s[i] + h6 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]))
}

impl Attractor for Lorenz {
    type State = [f64; 3];
    /// One classical RK4 step of length `dt`.
    #[inline]
    fn step(&self, s: [f64; 3]) -> [f64; 3] {
        let (h, h2, h6) = (self.dt, 0.5 * self.dt, self.dt / 6.0);
        let k1 = self.field(s);
        let k2 = self.field(axpy(s, h2, k1));
        let k3 = self.field(axpy(s, h2, k2));
        let k4 = self.field(axpy(s, h, k3));
        rk4_combine(s, h6, [k1, k2, k3, k4])
    }
    #[inline]
    fn project(&self, [x, _, z]: [f64; 3]) -> [f64; 2] {
        [x, z]
    }
    fn start(&self) -> [f64; 3] {
        [1.0, 1.0, 1.0]
    }
    /// The exact derivative of the RK4 step: each stage differentiated by the chain rule
    /// (the variational equation integrated with the same RK4 stages).
    fn tangent(&self, s: [f64; 3], v: [f64; 3]) -> [f64; 3] {
        let (h, h2, h6) = (self.dt, 0.5 * self.dt, self.dt / 6.0);
        let k1 = self.field(s);
        let w1 = self.field_tangent(s, v);
        let s2 = axpy(s, h2, k1);
        let k2 = self.field(s2);
        let w2 = self.field_tangent(s2, axpy(v, h2, w1));
        let s3 = axpy(s, h2, k2);
        let k3 = self.field(s3);
        let w3 = self.field_tangent(s3, axpy(v, h2, w2));
        let s4 = axpy(s, h, k3);
        let w4 = self.field_tangent(s4, axpy(v, h, w3));
        rk4_combine(v, h6, [w1, w2, w3, w4])
    }
    fn time_step(&self) -> Option<f64> {
        Some(self.dt)
    }
}
