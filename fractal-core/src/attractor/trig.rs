//! A fast, deterministic sine and cosine for the trigonometric maps (Clifford, de Jong).
//!
//! `f64::sin` calls the platform's libm: 10–20 ns a call, not vectorisable, and not
//! guaranteed to give the same bits on every platform. These functions are plain IEEE
//! arithmetic (additions, multiplications, bit operations; no fused multiply-add, no libm), so
//! they give the same bits everywhere, inline into the lane loops and vectorise.
//!
//! **Method.** Cody–Waite reduction by π: `k = round(t/π)` (the `1.5·2⁵²` rounding trick,
//! exact for `|t/π| < 2⁵¹`), `r = t − kπ ∈ [−π/2, π/2]` with π split in three parts (32 + 32 +
//! 53 bits, so that `k·P₁` and `k·P₂` are exact while `|k| < 2²⁰`: only the tiny `k·P₃` is
//! rounded, which keeps `r` accurate to an ulp of itself even next to a zero), then
//! `sin t = (−1)ᵏ sin r`. The cosine uses the same kernel: `cos t = −(−1)ᵏ sin(t − (k + ½)π)`
//! with `k = round(t/π − ½)`. `sin r` is `r + r³·q(r²)` with `q` of degree 7 (an odd polynomial
//! of degree 17), the Chebyshev economisation of the Taylor series of `(sin r − r)/r³` on
//! `[0, (π/2)²]`, computed in exact rational arithmetic; its truncation error is below 1.3e-18
//! on `[−π/2, π/2]`, far under the rounding of the evaluation.
//!
//! **Accuracy** (against `f64::sin`/`f64::cos`, on 610 000 arguments in this module's
//! tests): largest absolute error 2.3e-16 (about one ulp of 1), largest relative error
//! 2.7e-16 wherever `|sin t| > 1e-9`, for `|t| ≤ 2²⁰π ≈ 3.3e6`; the tests hold 4e-16 and
//! 1e-15, far inside the 1e-7 the attractors need. Beyond that range `k·P₁` rounds and the
//! error grows in proportion to `|t|`; beyond `2⁵¹π` the reduction fails and the result is
//! meaningless, though finite and bounded for `|t| ≤ 1e15` (the maps validate their
//! parameters so that arguments stay far below).

/// `1/π` rounded to nearest.
const INV_PI: f64 = core::f64::consts::FRAC_1_PI;
/// `1.5·2⁵²`: adding and subtracting it rounds to the nearest integer; its last bit is even.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// π rounded down to 32 significant bits (`0x1.921fb544p+1`).
const PI_1: f64 = 3.141_592_653_468_251_2;
/// The next 32 bits of π (`0x1.0b4611a6p-33`).
const PI_2: f64 = 1.215_420_101_260_793_2e-10;
/// The rest of π, rounded to nearest (`0x1.3198a2e037073p-68`).
const PI_3: f64 = 4.044_532_497_591_901e-21;

/// Coefficients of `q(s)`, `sin r ≈ r + r·s·q(s)` with `s = r²`, from `s⁰` up.
const Q: [f64; 8] = [
    -0.166_666_666_666_666_66,
    0.008_333_333_333_333_316,
    -0.000_198_412_698_412_549_88,
    2.755_731_921_916_633e-6,
    -2.505_210_761_735_454_3e-8,
    1.605_897_733_376_295e-10,
    -7.643_970_924_523_278e-13,
    2.731_452_035_130_703_5e-15,
];

/// `sin r` for `|r| ≤ π/2` (a little beyond is fine).
#[inline(always)]
fn sin_kernel(r: f64) -> f64 {
    let s = r * r;
    let mut q = Q[7];
    q = q * s + Q[6];
    q = q * s + Q[5];
    q = q * s + Q[4];
    q = q * s + Q[3];
    q = q * s + Q[2];
    q = q * s + Q[1];
    q = q * s + Q[0];
    r + (r * s) * q
}

/// Flips the sign of `v` when `flip` is 1 (`flip` is 0 or 1).
#[inline(always)]
fn flip_sign(v: f64, flip: u64) -> f64 {
    f64::from_bits(v.to_bits() ^ (flip << 63))
}

/// The sine of `t` (radians). See the module documentation for accuracy and range.
#[inline(always)]
pub(crate) fn sin(t: f64) -> f64 {
    let shifted = t * INV_PI + ROUND;
    let k = shifted - ROUND;
    // The last mantissa bit of `shifted` is the parity of k (ROUND is even).
    let odd = shifted.to_bits() & 1;
    let r = ((t - k * PI_1) - k * PI_2) - k * PI_3;
    flip_sign(sin_kernel(r), odd)
}

/// The cosine of `t` (radians). See the module documentation for accuracy and range.
#[inline(always)]
pub(crate) fn cos(t: f64) -> f64 {
    let shifted = (t * INV_PI - 0.5) + ROUND;
    let k = shifted - ROUND;
    let odd = shifted.to_bits() & 1;
    // h = k + ½ is exact; r = t − hπ ∈ [−π/2, π/2] and cos t = −(−1)ᵏ sin r.
    let h = k + 0.5;
    let r = ((t - h * PI_1) - h * PI_2) - h * PI_3;
    flip_sign(sin_kernel(r), odd ^ 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The split constants add up to π: P₁ + P₂ is exact and P₃ is what is left, so their sum
    /// rounds to `f64::consts::PI`; P₁ and P₂ have at most 32 significant bits, so their
    /// products with `|k| < 2²¹` are exact.
    #[test]
    fn pi_split_is_exact_where_it_must_be() {
        assert_eq!(PI_1 + PI_2 + PI_3, core::f64::consts::PI);
        for p in [PI_1, PI_2] {
            let mantissa = p.to_bits() & ((1 << 52) - 1);
            assert_eq!(mantissa & ((1 << 21) - 1), 0, "{p:e} has more than 32 bits");
        }
    }

    /// Tolerances: the oracle `f64::sin` (glibc, < 1 ulp) against ours, whose kernel is
    /// accurate to ~1e-18 plus the rounding of ~20 operations on values ≤ π/2: a few ulps of
    /// 1, so 4e-16 absolute; relative 1e-15 where the value is not tiny (measured: 2.2e-16
    /// and 2.7e-16).
    #[test]
    fn matches_libm() {
        let mut worst_abs: f64 = 0.0;
        let mut worst_rel: f64 = 0.0;
        let mut check = |t: f64| {
            for (ours, libm) in [(sin(t), t.sin()), (cos(t), t.cos())] {
                let abs = (ours - libm).abs();
                worst_abs = worst_abs.max(abs);
                if libm.abs() > 1e-9 {
                    worst_rel = worst_rel.max(abs / libm.abs());
                }
            }
        };
        // A dense grid near zero and on the arguments the maps see, then a sparse one out to
        // the end of the documented range, then the exact multiples of π/2 neighbourhoods.
        for i in -200_000..=200_000 {
            check(f64::from(i) * 1e-4);
        }
        for i in -100_000..=100_000 {
            check(f64::from(i) * 33.333_331);
        }
        for k in -1000..=1000 {
            let c = f64::from(k) * core::f64::consts::FRAC_PI_2;
            for d in [-1e-9, -1e-12, 0.0, 1e-12, 1e-9] {
                check(c + d);
            }
        }
        assert!(worst_abs <= 4e-16, "absolute error {worst_abs:e}");
        assert!(worst_rel <= 1e-15, "relative error {worst_rel:e}");
    }

    #[test]
    fn exact_values_and_symmetry() {
        assert_eq!(sin(0.0), 0.0);
        assert_eq!(cos(0.0), 1.0);
        for i in 0..10_000 {
            let t = f64::from(i) * 0.001_234_5;
            // The reduction is odd/even to the bit: round-to-nearest-even of ±t/π is symmetric.
            assert_eq!(sin(-t), -sin(t), "{t}");
            assert_eq!(cos(-t), cos(t), "{t}");
            assert!(sin(t).abs() <= 1.0 && cos(t).abs() <= 1.0, "{t}");
        }
    }

    #[test]
    fn huge_arguments_stay_bounded() {
        for t in [1e9, -1e9, 1e12, 3.3e14, -1e15] {
            assert!(sin(t).abs() <= 1.000_001, "{t}");
            assert!(cos(t).abs() <= 1.000_001, "{t}");
        }
    }
}
