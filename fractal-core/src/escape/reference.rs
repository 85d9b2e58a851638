//! The scalar orbit loops: the plain reference loop and the one with exact periodicity
//! detection. The lane kernels in `lanes.rs` and the WGSL mirrors follow the same order of
//! operations.

use num_complex::Complex;

use super::{Escape, Outcome, family::Family};
use crate::Real;

/// The start of an orbit: `z_{n0}` and its derivative, the constant `c`, and `dc`
/// (1 in the parameter plane, 0 for Julia sets).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Orbit<T> {
    pub(crate) n0: u32,
    pub(crate) z: [T; 2],
    pub(crate) dz: [T; 2],
    pub(crate) c: [T; 2],
    pub(crate) dc: T,
}

/// The escape test `|z|² > R²`, written `!(|z|² ≤ R²)` so that a non-finite iterate (from
/// overflow in high powers) counts as escaped rather than bounded forever.
#[inline(always)]
#[expect(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "NaN must compare as outside"
)]
pub(crate) fn outside<T: Real>([x, y]: [T; 2], r2: T) -> bool {
    !(x * x + y * y <= r2)
}

#[inline(always)]
fn escaped<T: Real>(n: u32, z: [T; 2], dz: [T; 2]) -> Escape<T> {
    Escape {
        iterations: n,
        outcome: Outcome::Escaped,
        z: Complex::new(z[0], z[1]),
        dz: Complex::new(dz[0], dz[1]),
    }
}

/// The plain loop, the reference every other path is tested against: for `n = n0, n0+1, …`
/// test `|z_n|² > R²`, stop at `max`, else step.
pub(crate) fn iterate_plain<T: Real, F: Family>(
    f: &F,
    o: Orbit<T>,
    max: u32,
    r2: T,
    derivative: bool,
) -> Escape<T> {
    let (mut z, mut dz) = (o.z, o.dz);
    let mut n = o.n0;
    loop {
        if outside(z, r2) {
            return escaped(n, z, dz);
        }
        if n >= max {
            return Escape {
                iterations: max,
                outcome: Outcome::Bounded,
                z: Complex::new(z[0], z[1]),
                dz: Complex::new(dz[0], dz[1]),
            };
        }
        (z, dz) = f.step(z, dz, o.c, o.dc, derivative);
        n += 1;
    }
}

/// The plain loop plus Brent's cycle detection with exact equality: `z` is saved at steps
/// `n0 + 2^k`; when a later iterate equals the saved one bit for bit, the orbit repeats
/// forever (the map is a deterministic function of `z`), no later iterate can escape, and the
/// point is bounded. Outcomes and counts are therefore identical to [`iterate_plain`].
pub(crate) fn iterate_periodic<T: Real, F: Family>(
    f: &F,
    o: Orbit<T>,
    max: u32,
    r2: T,
    derivative: bool,
) -> Escape<T> {
    let (mut z, mut dz) = (o.z, o.dz);
    let mut n = o.n0;
    let mut saved = z;
    let mut next_save = n.saturating_add(1);
    loop {
        if outside(z, r2) {
            return escaped(n, z, dz);
        }
        if n >= max {
            break;
        }
        (z, dz) = f.step(z, dz, o.c, o.dc, derivative);
        n += 1;
        if z == saved {
            break;
        }
        if n == next_save {
            saved = z;
            next_save = next_save.saturating_mul(2);
        }
    }
    Escape::bounded(max, Complex::new(z[0], z[1]))
}
