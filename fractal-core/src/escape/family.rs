//! The quadratic families (Mandelbrot, Burning Ship, Tricorn), their shared settings, and the
//! Julia form of every family.

use num_complex::{Complex, Complex64};

use super::{DEFAULT_BAILOUT, Escape, EscapeTime, MAX_ITERATIONS_LIMIT, lanes, reference};
use crate::{Error, Real, error::finite};

/// Iteration limit used by [`EscapeTime::escape`] when none was set and no viewport chose one.
pub const DEFAULT_MAX_ITERATIONS: u32 = 1000;

pub(crate) mod sealed {
    pub trait Sealed {}
}

/// The map `z → f(z) + c` of a family of escape-time fractals, with its derivative.
///
/// Implemented by [`Mandelbrot`], [`BurningShip`], [`Tricorn`] and
/// [`Multibrot`](crate::Multibrot); [`Julia`] iterates the same map with `c` fixed. The trait
/// is sealed: the lane kernels and their GPU mirrors are written for these maps.
pub trait Family: Copy + Send + Sync + core::fmt::Debug + sealed::Sealed {
    /// One step of the map: `z ↦ f(z) + c` and `dz ↦ f'(z)·dz + dc`, on `[re, im]` pairs.
    ///
    /// `dc` is 1 for the parameter plane (the derivative with respect to `c`) and 0 for Julia
    /// sets (the derivative with respect to `z₀`). When `derivative` is false `dz` is returned
    /// unchanged.
    fn step<T: Real>(
        &self,
        z: [T; 2],
        dz: [T; 2],
        c: [T; 2],
        dc: T,
        derivative: bool,
    ) -> ([T; 2], [T; 2]);

    /// The shared settings (iteration limit, bailout, switches).
    fn settings(&self) -> &Settings;

    /// The shared settings, to change (used by the `with_*` builders of [`Julia`]).
    #[doc(hidden)]
    fn settings_mut(&mut self) -> &mut Settings;

    /// The degree of the map at infinity, for the smooth iteration count; `None` where the
    /// orbit of infinity is not superattracting (powers ≤ 1).
    fn degree(&self) -> Option<f64>;

    /// Whether the connectedness locus of the Julia sets is decided by the orbit of the
    /// critical point 0 (true for the holomorphic and antiholomorphic polynomial families).
    fn critical_orbit_decides_connectedness(&self) -> bool;

    /// A test that proves a parameter-plane point bounded without iterating (the cardioid and
    /// disc of the Mandelbrot set), if the family has one.
    fn interior_test(&self) -> Option<fn(Complex64) -> bool> {
        None
    }

    /// Which lane kernel, if any, iterates this map.
    #[doc(hidden)]
    fn lane_kernel(&self) -> Option<lanes::Kernel>;
}

/// Settings shared by the escape-time families: iteration limit, escape radius and switches.
///
/// Build it through the families' `with_*` methods, which validate their input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    pub(crate) max_iterations: Option<u32>,
    pub(crate) bailout: f64,
    pub(crate) derivative: bool,
    pub(crate) interior_checks: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            max_iterations: None,
            bailout: DEFAULT_BAILOUT,
            derivative: true,
            interior_checks: true,
        }
    }
}

impl Settings {
    pub(crate) fn set_max_iterations(&mut self, n: u32) -> Result<(), Error> {
        if n == 0 {
            return Err(Error::OutOfRange {
                name: "max_iterations",
                value: 0.0,
                expected: "at least 1",
            });
        }
        self.max_iterations = Some(n.min(MAX_ITERATIONS_LIMIT));
        Ok(())
    }

    pub(crate) fn set_bailout(&mut self, radius: f64) -> Result<(), Error> {
        let radius = finite("bailout", radius)?;
        if radius <= 0.0 {
            return Err(Error::OutOfRange {
                name: "bailout",
                value: radius,
                expected: "greater than 0",
            });
        }
        self.bailout = radius;
        Ok(())
    }

    /// The iteration limit set by the user, `None` when it is to be chosen from the zoom.
    pub fn iteration_limit(&self) -> Option<u32> {
        self.max_iterations
    }
    /// The escape radius as given (before the clamp to at least 2).
    pub fn bailout(&self) -> f64 {
        self.bailout
    }
    /// Whether the derivative `dz` is tracked (needed for distance estimates).
    pub fn derivative(&self) -> bool {
        self.derivative
    }
    /// Whether interior shortcuts (cardioid and bulb tests, periodicity detection) are on.
    pub fn interior_checks(&self) -> bool {
        self.interior_checks
    }
}

/// Clamps an iteration limit to `1..=MAX_ITERATIONS_LIMIT`: 0 becomes 1, larger values the limit.
pub(crate) fn clamp_iterations(n: u32) -> u32 {
    n.clamp(1, MAX_ITERATIONS_LIMIT)
}

macro_rules! settings_builders {
    ($ty:ident) => {
        impl $ty {
            /// Sets the iteration limit. `0` is an error; limits above
            /// [`MAX_ITERATIONS_LIMIT`](crate::MAX_ITERATIONS_LIMIT) are clamped to it.
            ///
            /// Without a limit, renders choose one from the zoom
            /// ([`Viewport::auto_max_iterations`](crate::Viewport::auto_max_iterations)) and
            /// single-point calls use [`DEFAULT_MAX_ITERATIONS`](crate::DEFAULT_MAX_ITERATIONS).
            ///
            /// # Errors
            /// [`Error::OutOfRange`] when `n` is 0.
            pub fn with_max_iterations(mut self, n: u32) -> Result<Self, Error> {
                self.settings.set_max_iterations(n)?;
                Ok(self)
            }

            /// Sets the escape radius `R` (default [`DEFAULT_BAILOUT`](crate::DEFAULT_BAILOUT)).
            /// Radii below 2 are raised to 2 (Julia sets: to `max(|c|, 2)`), the smallest radius
            /// beyond which every orbit of a quadratic map is known to escape.
            ///
            /// # Errors
            /// [`Error::NonFinite`] for NaN or infinity, [`Error::OutOfRange`] for `R ≤ 0`.
            pub fn with_bailout(mut self, radius: f64) -> Result<Self, Error> {
                self.settings.set_bailout(radius)?;
                Ok(self)
            }

            /// Turns tracking of the derivative `dz` on (default) or off. Off is faster;
            /// distance estimates then return `None`.
            pub fn with_derivative(mut self, on: bool) -> Self {
                self.settings.derivative = on;
                self
            }

            /// Turns the interior shortcuts on (default) or off: exact periodicity detection,
            /// and for the Mandelbrot set the main-cardioid and period-2-disc tests. Results are
            /// the same either way (outcome and iteration count; `z` and `dz` of bounded points
            /// are unspecified).
            pub fn with_interior_checks(mut self, on: bool) -> Self {
                self.settings.interior_checks = on;
                self
            }

            /// The Julia set of this family for the parameter `c`.
            ///
            /// # Errors
            /// [`Error::NonFinite`] when a component of `c` is not finite.
            pub fn julia(self, c: Complex64) -> Result<Julia<Self>, Error> {
                Julia::new(self, c)
            }
        }

        impl $crate::escape::family::sealed::Sealed for $ty {}
    };
}
pub(crate) use settings_builders;

/// Implements [`EscapeTime`] for a parameter-plane family.
macro_rules! parameter_plane {
    ($ty:ident) => {
        impl<T: $crate::Real> $crate::EscapeTime<T> for $ty {
            fn escape_with(
                &self,
                point: $crate::Complex<T>,
                max_iterations: u32,
            ) -> $crate::Escape<T> {
                $crate::escape::family::escape_parameter(self, point, max_iterations)
            }
            fn escape_batch_with(
                &self,
                points: &[$crate::Complex<T>],
                out: &mut [$crate::Escape<T>],
                max_iterations: u32,
            ) -> usize {
                $crate::escape::family::batch_parameter(self, points, out, max_iterations)
            }
            fn iteration_limit(&self) -> Option<u32> {
                self.settings.max_iterations
            }
            fn bailout(&self) -> T {
                T::from_f64(self.settings.bailout.max(2.0))
            }
            fn degree(&self) -> Option<T> {
                $crate::Family::degree(self).map(T::from_f64)
            }
        }
    };
}
pub(crate) use parameter_plane;

pub(crate) fn escape_parameter<T: Real, F: Family>(
    f: &F,
    point: Complex<T>,
    max_iterations: u32,
) -> Escape<T> {
    let s = f.settings();
    let max = clamp_iterations(max_iterations);
    let inside =
        |test: fn(Complex64) -> bool| test(Complex64::new(point.re.to_f64(), point.im.to_f64()));
    if s.interior_checks && f.interior_test().is_some_and(inside) {
        return Escape::bounded(max, Complex::new(T::zero(), T::zero()));
    }
    let r = T::from_f64(s.bailout.max(2.0));
    let orbit = reference::Orbit {
        n0: 1,
        z: [point.re, point.im],
        dz: [T::one(), T::zero()],
        c: [point.re, point.im],
        dc: T::one(),
    };
    if s.interior_checks {
        reference::iterate_periodic(f, orbit, max, r * r, s.derivative)
    } else {
        reference::iterate_plain(f, orbit, max, r * r, s.derivative)
    }
}

pub(crate) fn batch_parameter<T: Real, F: Family>(
    f: &F,
    points: &[Complex<T>],
    out: &mut [Escape<T>],
    max_iterations: u32,
) -> usize {
    let n = points.len().min(out.len());
    match f.lane_kernel() {
        Some(kernel) => {
            let s = f.settings();
            let job = lanes::Job {
                kernel,
                max: clamp_iterations(max_iterations),
                r2: {
                    let r = s.bailout.max(2.0);
                    r * r
                },
                julia_c: None,
                derivative: s.derivative,
                periodicity: s.interior_checks,
                interior: f.interior_test().filter(|_| s.interior_checks),
            };
            lanes::run(&job, &points[..n], &mut out[..n]);
        }
        None => {
            for (p, o) in points.iter().zip(out.iter_mut()) {
                *o = escape_parameter(f, *p, max_iterations);
            }
        }
    }
    n
}

/// `true` when `c` lies in the main cardioid or the period-2 disc of the Mandelbrot set.
///
/// Cardioid: with `q = (x − ¼)² + y²`, `q (q + (x − ¼)) ≤ y²/4`; disc: `(x + 1)² + y² ≤ 1/16`.
/// Points inside either never escape (their orbits are attracted to a fixed point or a
/// 2-cycle). A point outside the set but within rounding of the cardioid's boundary could in
/// principle be misclassified; its orbit would need far more than 2³⁰ iterations to escape,
/// so results within [`MAX_ITERATIONS_LIMIT`] are unaffected.
pub fn in_main_cardioid_or_bulb(c: Complex64) -> bool {
    let (x, y) = (c.re, c.im);
    let xq = x - 0.25;
    let y2 = y * y;
    let q = xq * xq + y2;
    if q * (q + xq) <= 0.25 * y2 {
        return true;
    }
    let xb = x + 1.0;
    xb * xb + y2 <= 0.0625
}

/// Defines a quadratic parameter-plane family: the struct with its [`Settings`], `new`,
/// `Default`, the `with_*` builders, [`EscapeTime`] and [`Family`] with the given step.
macro_rules! quadratic_family {
    (
        $(#[$doc:meta])*
        $ty:ident {
            new: $new_doc:literal,
            step: $step:path,
            connectedness_by_critical_orbit: $connected:expr,
            interior_test: $interior:expr,
            kernel: $kernel:expr $(,)?
        }
    ) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $ty {
            settings: Settings,
        }

        impl $ty {
            #[doc = $new_doc]
            pub fn new() -> Self {
                Self {
                    settings: Settings::default(),
                }
            }
        }

        settings_builders!($ty);
        parameter_plane!($ty);

        impl Default for $ty {
            fn default() -> Self {
                Self::new()
            }
        }

        impl Family for $ty {
            #[inline(always)]
            fn step<T: Real>(
                &self,
                z: [T; 2],
                dz: [T; 2],
                c: [T; 2],
                dc: T,
                derivative: bool,
            ) -> ([T; 2], [T; 2]) {
                $step(z, dz, c, dc, derivative)
            }
            fn settings(&self) -> &Settings {
                &self.settings
            }
            fn settings_mut(&mut self) -> &mut Settings {
                &mut self.settings
            }
            fn degree(&self) -> Option<f64> {
                Some(2.0)
            }
            fn critical_orbit_decides_connectedness(&self) -> bool {
                $connected
            }
            fn interior_test(&self) -> Option<fn(Complex64) -> bool> {
                $interior
            }
            fn lane_kernel(&self) -> Option<lanes::Kernel> {
                Some($kernel)
            }
        }
    };
}

quadratic_family! {
    /// The Mandelbrot set: `z ↦ z² + c` from `z₀ = 0`, over the parameter plane of `c`.
    ///
    /// ```
    /// use fractal_core::{Complex64, EscapeTime, Mandelbrot};
    /// let m = Mandelbrot::new().with_max_iterations(500)?;
    /// assert!(!EscapeTime::<f64>::escape(&m, Complex64::new(-1.0, 0.0)).escaped());
    /// assert!(EscapeTime::<f64>::escape(&m, Complex64::new(0.5, 0.5)).escaped());
    /// # Ok::<(), fractal_core::Error>(())
    /// ```
    Mandelbrot {
        new: "The Mandelbrot set with default settings (automatic iteration limit, radius \
              [`DEFAULT_BAILOUT`], derivative and interior shortcuts on).",
        step: quadratic_step,
        connectedness_by_critical_orbit: true,
        interior_test: Some(in_main_cardioid_or_bulb),
        kernel: lanes::Kernel::Quadratic,
    }
}

/// `z² + c` and `2 z dz + dc`, in the operation order every path (scalar, lanes, WGSL) uses.
#[inline(always)]
pub(crate) fn quadratic_step<T: Real>(
    [x, y]: [T; 2],
    [dx, dy]: [T; 2],
    [cx, cy]: [T; 2],
    dc: T,
    derivative: bool,
) -> ([T; 2], [T; 2]) {
    let d = if derivative {
        let two = T::one() + T::one();
        [(x * dx - y * dy) * two + dc, (x * dy + y * dx) * two]
    } else {
        [dx, dy]
    };
    ([x * x - y * y + cx, (x + x) * y + cy], d)
}

quadratic_family! {
    /// The Burning Ship: `z ↦ (|Re z| + i|Im z|)² + c` (Michelitsch & Rössler, 1992).
    ///
    /// The image is not flipped: the "ship" appears upside down in a y-up plane, as in the
    /// original paper. On the real axis the map is `x ↦ x² + c`, so the set meets the real axis
    /// in `[−2, ¼]` as the Mandelbrot set does. `dz` is the Jacobian of the map applied to the
    /// real direction; the distance estimate built from it is a heuristic for this
    /// non-holomorphic map.
    BurningShip {
        new: "The Burning Ship with default settings.",
        step: burning_ship_step,
        connectedness_by_critical_orbit: false,
        interior_test: None,
        kernel: lanes::Kernel::BurningShip,
    }
}

#[inline(always)]
pub(crate) fn burning_ship_step<T: Real>(
    [x, y]: [T; 2],
    [dx, dy]: [T; 2],
    c: [T; 2],
    dc: T,
    derivative: bool,
) -> ([T; 2], [T; 2]) {
    let w = [x.abs(), y.abs()];
    // d|x| = sign(x) dx: the fold is a reflection of the tangent vector.
    let dw = [dx * T::one().copysign(x), dy * T::one().copysign(y)];
    quadratic_step(w, dw, c, dc, derivative)
}

quadratic_family! {
    /// The Tricorn (Mandelbar): `z ↦ z̄² + c` (Crowe et al., "On the structure of the Mandelbar
    /// set", 1989). Antiholomorphic: `dz` is the Jacobian applied to the real direction.
    Tricorn {
        new: "The Tricorn with default settings.",
        step: tricorn_step,
        connectedness_by_critical_orbit: true,
        interior_test: None,
        kernel: lanes::Kernel::Tricorn,
    }
}

#[inline(always)]
pub(crate) fn tricorn_step<T: Real>(
    [x, y]: [T; 2],
    [dx, dy]: [T; 2],
    c: [T; 2],
    dc: T,
    derivative: bool,
) -> ([T; 2], [T; 2]) {
    quadratic_step([x, -y], [dx, -dy], c, dc, derivative)
}
/// Whether a Julia set is connected or a Cantor dust.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Connectedness {
    /// The critical orbit stayed bounded for the whole iteration limit: `c` is (taken to be)
    /// in the connectedness locus, and the Julia set is connected.
    Connected,
    /// The critical orbit escaped: the Julia set is a Cantor set ("dust").
    Disconnected,
}

/// The Julia set of a family for a fixed parameter `c`: `z ↦ f(z) + c` from `z₀` = the point.
///
/// The escape test uses the radius `max(R, |c|, 2)`: once `|z|` passes `max(|c|, 2)` the
/// orbit of a quadratic map is known to escape, so no radius below it is used.
///
/// ```
/// use fractal_core::{Complex64, EscapeTime, Mandelbrot, Connectedness};
/// let j = Mandelbrot::new().julia(Complex64::new(0.0, 0.0))?;
/// assert!(!EscapeTime::<f64>::escape(&j, Complex64::new(0.5, 0.5)).escaped());
/// assert!(EscapeTime::<f64>::escape(&j, Complex64::new(0.8, 0.8)).escaped());
/// assert_eq!(j.connectedness()?, Connectedness::Connected);
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Julia<F> {
    family: F,
    c: Complex64,
}

impl<F: Family> Julia<F> {
    /// The Julia set of `family` for the parameter `c`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when a component of `c` is not finite.
    pub fn new(family: F, c: Complex64) -> Result<Self, Error> {
        finite("c.re", c.re)?;
        finite("c.im", c.im)?;
        Ok(Self { family, c })
    }

    /// The parameter `c`.
    pub fn c(&self) -> Complex64 {
        self.c
    }

    /// The family this Julia set belongs to (with its settings).
    pub fn family(&self) -> &F {
        &self.family
    }

    /// Sets the iteration limit of the underlying family (see
    /// [`Mandelbrot::with_max_iterations`]).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] when `n` is 0.
    pub fn with_max_iterations(mut self, n: u32) -> Result<Self, Error> {
        self.family.settings_mut().set_max_iterations(n)?;
        Ok(self)
    }

    /// Sets the escape radius (raised to `max(|c|, 2)` when smaller).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinity, [`Error::OutOfRange`] for `R ≤ 0`.
    pub fn with_bailout(mut self, radius: f64) -> Result<Self, Error> {
        self.family.settings_mut().set_bailout(radius)?;
        Ok(self)
    }

    /// Turns tracking of the derivative on or off (see [`Mandelbrot::with_derivative`]).
    pub fn with_derivative(mut self, on: bool) -> Self {
        self.family.settings_mut().derivative = on;
        self
    }

    /// Turns periodicity detection on or off (see [`Mandelbrot::with_interior_checks`]).
    pub fn with_interior_checks(mut self, on: bool) -> Self {
        self.family.settings_mut().interior_checks = on;
        self
    }

    /// The escape radius used: `max(R, |c|, 2)`.
    pub fn radius(&self) -> f64 {
        self.family.settings().bailout.max(self.c.norm()).max(2.0)
    }

    /// Whether this Julia set is connected, by the Fatou–Julia theorem: it is connected
    /// exactly when the orbit of the critical point 0 stays bounded, i.e. when `c` lies in
    /// the family's connectedness locus (the Mandelbrot set for `z² + c`). Decided with the
    /// family's iteration limit (or [`DEFAULT_MAX_ITERATIONS`]); parameters within that many
    /// iterations of the locus' boundary are reported connected.
    ///
    /// # Errors
    /// [`Error::Unsupported`] for families where the critical orbit does not decide
    /// connectedness: the Burning Ship (not analytic) and Multibrot powers that are not
    /// integers ≥ 2.
    pub fn connectedness(&self) -> Result<Connectedness, Error> {
        if !self.family.critical_orbit_decides_connectedness() {
            return Err(Error::Unsupported(
                "connectedness is decided by the critical orbit only for analytic or \
                 antianalytic polynomial families",
            ));
        }
        let max = self
            .family
            .settings()
            .max_iterations
            .unwrap_or(DEFAULT_MAX_ITERATIONS);
        let r = self.radius();
        let orbit = reference::Orbit {
            n0: 0,
            z: [0.0, 0.0],
            dz: [0.0, 0.0],
            c: [self.c.re, self.c.im],
            dc: 0.0,
        };
        let e = reference::iterate_periodic(&self.family, orbit, max, r * r, false);
        Ok(if e.escaped() {
            Connectedness::Disconnected
        } else {
            Connectedness::Connected
        })
    }
}

impl<T: Real, F: Family> EscapeTime<T> for Julia<F> {
    fn escape_with(&self, point: Complex<T>, max_iterations: u32) -> Escape<T> {
        let s = self.family.settings();
        let r = T::from_f64(self.radius());
        let orbit = reference::Orbit {
            n0: 0,
            z: [point.re, point.im],
            dz: [T::one(), T::zero()],
            c: [T::from_f64(self.c.re), T::from_f64(self.c.im)],
            dc: T::zero(),
        };
        let max = clamp_iterations(max_iterations);
        if s.interior_checks {
            reference::iterate_periodic(&self.family, orbit, max, r * r, s.derivative)
        } else {
            reference::iterate_plain(&self.family, orbit, max, r * r, s.derivative)
        }
    }

    fn escape_batch_with(
        &self,
        points: &[Complex<T>],
        out: &mut [Escape<T>],
        max_iterations: u32,
    ) -> usize {
        let n = points.len().min(out.len());
        match self.family.lane_kernel() {
            Some(kernel) => {
                let s = self.family.settings();
                let r = self.radius();
                let job = lanes::Job {
                    kernel,
                    max: clamp_iterations(max_iterations),
                    r2: r * r,
                    julia_c: Some([self.c.re, self.c.im]),
                    derivative: s.derivative,
                    periodicity: s.interior_checks,
                    interior: None,
                };
                lanes::run(&job, &points[..n], &mut out[..n]);
            }
            None => {
                for (p, o) in points.iter().zip(out.iter_mut()) {
                    *o = self.escape_with(*p, max_iterations);
                }
            }
        }
        n
    }

    fn iteration_limit(&self) -> Option<u32> {
        self.family.settings().max_iterations
    }

    fn bailout(&self) -> T {
        T::from_f64(self.radius())
    }

    fn degree(&self) -> Option<T> {
        self.family.degree().map(T::from_f64)
    }
}
