//! Multibrot sets `z ↦ z^d + c` for real (also negative) powers `d`.

use num_complex::Complex64;

use super::family::{Family, Julia, Settings, parameter_plane, settings_builders};
use super::lanes;
use crate::{Error, Real, error::finite};

/// Largest power handled by repeated multiplication; larger integer powers and non-integer
/// powers use the polar form.
const MAX_EXACT_POWER: f64 = 64.0;

/// The Multibrot set `z ↦ z^d + c` for a real power `d`, over the parameter plane.
///
/// Integer powers `2 ≤ d ≤ 64` are computed by repeated multiplication; other powers (also
/// negative and fractional ones) by the principal branch of the polar form
/// `z^d = |z|^d (cos dθ + i sin dθ)`, `θ = atan2(Im z, Re z)`, which has a cut along the
/// negative real axis. The orbit starts at `z₁ = c` (for negative powers `z₀ = 0` has no image).
/// The derivative is `d z^(d−1) dz + 1`.
///
/// For `d > 1` the smooth count uses degree `d`; for `d ≤ 1` there is no superattracting
/// point at infinity and [`EscapeTime::degree`](crate::EscapeTime::degree) is `None`. For negative powers, orbits
/// through 0 jump to infinity and count as escaped.
///
/// ```
/// use fractal_core::{Complex64, EscapeTime, Multibrot};
/// let m3 = Multibrot::new(3.0)?;
/// assert!(!EscapeTime::<f64>::escape(&m3, Complex64::new(0.0, 0.5)).escaped());
/// assert!(EscapeTime::<f64>::escape(&m3, Complex64::new(1.0, 1.0)).escaped());
/// # Ok::<(), fractal_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Multibrot {
    power: f64,
    exact: Option<u32>,
    settings: Settings,
}

impl Multibrot {
    /// The Multibrot set of power `d`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when `d` is NaN or infinite.
    pub fn new(power: f64) -> Result<Self, Error> {
        let power = finite("power", power)?;
        let exact = (power.fract() == 0.0 && (2.0..=MAX_EXACT_POWER).contains(&power))
            .then_some(power as u32);
        Ok(Self {
            power,
            exact,
            settings: Settings::default(),
        })
    }

    /// The power `d`.
    pub fn power(&self) -> f64 {
        self.power
    }

    /// The integer power computed by repeated multiplication (`2 ≤ d ≤ 64`, `d` whole), or
    /// `None` when the polar form is used.
    pub fn exact_power(&self) -> Option<u32> {
        self.exact
    }
}

impl Default for Multibrot {
    fn default() -> Self {
        Self {
            power: 3.0,
            exact: Some(3),
            settings: Settings::default(),
        }
    }
}

settings_builders!(Multibrot);

parameter_plane!(Multibrot);

#[inline(always)]
fn mul<T: Real>([a, b]: [T; 2], [c, d]: [T; 2]) -> [T; 2] {
    [a * c - b * d, a * d + b * c]
}

impl Family for Multibrot {
    fn step<T: Real>(
        &self,
        z: [T; 2],
        dz: [T; 2],
        [cx, cy]: [T; 2],
        dc: T,
        derivative: bool,
    ) -> ([T; 2], [T; 2]) {
        // w = z^(d-1), then z^d = w z and the derivative is d w dz + dc.
        let w = match self.exact {
            Some(p) => {
                let mut w = z;
                for _ in 2..p {
                    w = mul(w, z);
                }
                w
            }
            None => {
                let d1 = T::from_f64(self.power - 1.0);
                let r = z[0].hypot(z[1]);
                let theta = z[1].atan2(z[0]);
                let m = r.powf(d1);
                let (s, c) = (theta * d1).sin_cos();
                [m * c, m * s]
            }
        };
        let zd = mul(w, z);
        let new_z = [zd[0] + cx, zd[1] + cy];
        let new_dz = if derivative {
            let d = T::from_f64(self.power);
            let g = mul(w, dz);
            [g[0] * d + dc, g[1] * d]
        } else {
            dz
        };
        (new_z, new_dz)
    }
    fn settings(&self) -> &Settings {
        &self.settings
    }
    fn settings_mut(&mut self) -> &mut Settings {
        &mut self.settings
    }
    fn degree(&self) -> Option<f64> {
        (self.power > 1.0).then_some(self.power)
    }
    fn critical_orbit_decides_connectedness(&self) -> bool {
        // z^d + c with integer d ≥ 2 has the single finite critical point 0.
        self.exact.is_some()
    }
    fn lane_kernel(&self) -> Option<lanes::Kernel> {
        None
    }
}

impl Julia<Multibrot> {
    /// The Multibrot Julia set `z ↦ z^d + c`: shorthand for `Multibrot::new(d)?.julia(c)`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite power or parameter.
    pub fn multibrot(power: f64, c: Complex64) -> Result<Self, Error> {
        Multibrot::new(power)?.julia(c)
    }
}
