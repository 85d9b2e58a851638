//! Algebraic laws and branch conventions of `fractal_core::Quaternion` (§V.B of
//! *Exploring 3D Fractal Rendering*; Hamilton 1843).
//!
//! Tolerances are relative to the magnitudes involved, in units of machine epsilon, each
//! with a one-line reason where it is used.

// Exact float comparisons here are deliberate: they check results that are exact by
// construction (basis products, perfect squares, round trips that only move bits).
#![allow(clippy::float_cmp)]

use std::f64::consts::{E, FRAC_PI_2, PI};

use fractal_core::{Quaternion, Quaternion32, Quaternion64, Real};
use proptest::prelude::*;

const EPS: f64 = f64::EPSILON;
const EPS32: f32 = f32::EPSILON;

/// A quaternion with every component in `[-m, m]`.
fn quat(m: f64) -> impl Strategy<Value = Quaternion64> {
    prop::array::uniform4(-m..m).prop_map(Quaternion64::from)
}

/// A single-precision quaternion with every component in `[-m, m]`.
fn quat32(m: f32) -> impl Strategy<Value = Quaternion32> {
    prop::array::uniform4(-m..m).prop_map(Quaternion32::from)
}

/// `|a − b|`.
fn dist<T: Real>(a: Quaternion<T>, b: Quaternion<T>) -> T {
    (a - b).norm()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn len3(a: [f64; 3]) -> f64 {
    a[0].hypot(a[1]).hypot(a[2])
}

// ---------------------------------------------------------------------------------------
// Fixed cases: the defining relations of §V.B.1a.
// ---------------------------------------------------------------------------------------

#[test]
fn basis_products_follow_hamilton() {
    let (one, i, j, k) = (
        Quaternion64::ONE,
        Quaternion64::I,
        Quaternion64::J,
        Quaternion64::K,
    );
    // ij = −ji = k, jk = −kj = i, ki = −ik = j (exact: every product is ±1 or 0).
    assert_eq!(i * j, k);
    assert_eq!(j * i, -k);
    assert_eq!(j * k, i);
    assert_eq!(k * j, -i);
    assert_eq!(k * i, j);
    assert_eq!(i * k, -j);
    // i² = j² = k² = ijk = −1.
    assert_eq!(i * i, -one);
    assert_eq!(j * j, -one);
    assert_eq!(k * k, -one);
    assert_eq!(i * j * k, -one);
    assert_eq!(i.square(), -one);
    // 1 is the identity on both sides.
    for q in [one, i, j, k] {
        assert_eq!(one * q, q);
        assert_eq!(q * one, q);
    }
}

#[test]
fn basis_generic_constructors_match_consts() {
    assert_eq!(Quaternion64::zero(), Quaternion64::ZERO);
    assert_eq!(Quaternion64::one(), Quaternion64::ONE);
    assert_eq!(Quaternion64::i(), Quaternion64::I);
    assert_eq!(Quaternion64::j(), Quaternion64::J);
    assert_eq!(Quaternion64::k(), Quaternion64::K);
    assert_eq!(Quaternion32::i() * Quaternion32::j(), Quaternion32::K);
    assert_eq!(Quaternion64::default(), Quaternion64::ZERO);
    assert_eq!(Quaternion64::from(2.0), Quaternion64::from_real(2.0));
    assert_eq!(
        Quaternion64::pure(1.0, 2.0, 3.0),
        Quaternion64::new(0.0, 1.0, 2.0, 3.0)
    );
    let q = Quaternion64::from_parts(4.0, [1.0, 2.0, 3.0]);
    assert_eq!(q, Quaternion64::new(4.0, 1.0, 2.0, 3.0));
    assert_eq!((q.scalar(), q.vector()), (4.0, [1.0, 2.0, 3.0]));
    assert_eq!(q.to_array(), [4.0, 1.0, 2.0, 3.0]);
    assert_eq!(<[f64; 4]>::from(q), [4.0, 1.0, 2.0, 3.0]);
    assert!(Quaternion64::pure(1.0, 0.0, 0.0).is_pure());
    assert!(Quaternion64::from_real(-3.0).is_real());
    assert!(!q.is_pure() && !q.is_real());
}

#[test]
fn layout_is_scalar_first_repr_c() {
    use core::mem::{offset_of, size_of};
    assert_eq!(size_of::<Quaternion32>(), 16);
    assert_eq!(size_of::<Quaternion64>(), 32);
    assert_eq!(
        [
            offset_of!(Quaternion64, r),
            offset_of!(Quaternion64, i),
            offset_of!(Quaternion64, j),
            offset_of!(Quaternion64, k),
        ],
        [0, 8, 16, 24]
    );
}

#[test]
fn fixed_product_is_not_commutative() {
    // The textbook pair: (1 + 2i + 3j + 4k)(5 + 6i + 7j + 8k) = −60 + 12i + 30j + 24k.
    let p = Quaternion64::new(1.0, 2.0, 3.0, 4.0);
    let q = Quaternion64::new(5.0, 6.0, 7.0, 8.0);
    assert_eq!(p * q, Quaternion64::new(-60.0, 12.0, 30.0, 24.0));
    assert_eq!(q * p, Quaternion64::new(-60.0, 20.0, 14.0, 32.0));
    assert_ne!(p * q, q * p);
}

// ---------------------------------------------------------------------------------------
// Negative reals, zero and non-finite values.
// ---------------------------------------------------------------------------------------

#[test]
fn sqrt_of_negative_reals_lies_on_i_axis() {
    // Exact: √((|q| − q_r)/2) of a perfect square is exact.
    assert_eq!(
        Quaternion64::from_real(-4.0).sqrt(),
        Quaternion64::new(0.0, 2.0, 0.0, 0.0)
    );
    assert_eq!(Quaternion64::from_real(-1.0).sqrt(), Quaternion64::I);
    assert_eq!(Quaternion32::from_real(-1.0).sqrt(), Quaternion32::I);
    assert_eq!(
        Quaternion64::from_real(-2.0).sqrt(),
        Quaternion64::new(0.0, 2f64.sqrt(), 0.0, 0.0)
    );
    // Signed zeros in the vector part do not move the root off the i axis.
    assert_eq!(
        Quaternion64::new(-9.0, -0.0, 0.0, -0.0).sqrt_pair(),
        [
            Quaternion64::new(0.0, 3.0, 0.0, 0.0),
            Quaternion64::new(0.0, -3.0, 0.0, 0.0)
        ]
    );
    // Every unit pure μ gives a root of −1; ours is i and squares back exactly.
    for s in Quaternion64::from_real(-1.0).sqrt_pair() {
        assert_eq!(s * s, -Quaternion64::ONE);
    }
    // Positive reals and zero.
    assert_eq!(
        Quaternion64::from_real(9.0).sqrt(),
        Quaternion64::from_real(3.0)
    );
    assert_eq!(Quaternion64::ZERO.sqrt(), Quaternion64::ZERO);
    assert_eq!(Quaternion64::ZERO.sqrt_pair(), [Quaternion64::ZERO; 2]);
}

#[test]
fn ln_of_negative_reals_is_pi_i() {
    assert_eq!(
        Quaternion64::from_real(-1.0).ln(),
        Quaternion64::new(0.0, PI, 0.0, 0.0)
    );
    let l = Quaternion64::from_real(-E * E).ln();
    // ln of e² is within an ulp or two of 2.
    assert!(dist(l, Quaternion64::new(2.0, PI, 0.0, 0.0)) <= 4.0 * EPS);
    // exp(ln(−5)) = −5 up to the rounding of π (sin π ≈ 1.2e-16, times 5).
    let back = Quaternion64::from_real(-5.0).ln().exp();
    assert!(dist(back, Quaternion64::from_real(-5.0)) <= 16.0 * 5.0 * EPS);
    let (m, theta, mu) = Quaternion64::from_real(-3.0).to_polar();
    assert_eq!((m, theta, mu), (3.0, PI, [1.0, 0.0, 0.0]));
    let (m, theta, mu) = Quaternion64::from_real(3.0).to_polar();
    assert_eq!((m, theta, mu), (3.0, 0.0, [1.0, 0.0, 0.0]));
    assert_eq!(Quaternion64::ZERO.to_polar(), (0.0, 0.0, [1.0, 0.0, 0.0]));
    // ln 0 = −∞ (real part), no panic.
    let l0 = Quaternion64::ZERO.ln();
    assert!(l0.r.is_infinite() && l0.r < 0.0 && l0.is_real());
}

#[test]
fn inverse_of_zero_is_non_finite_not_a_panic() {
    let z = Quaternion64::ZERO;
    let inv = z.inv();
    assert!(!inv.is_finite());
    assert!(inv.is_nan());
    assert!(!(Quaternion64::ONE / z).is_finite());
    assert!(!(Quaternion64::ONE / 0.0).is_finite());
    assert!(!(1.0 / z).is_finite());
    assert!(!Quaternion32::ZERO.inv().is_finite());
    assert!(!z.powi(-1).is_finite());
    assert!(!z.normalize().is_finite());
}

#[test]
fn powers_of_zero_and_edge_exponents() {
    let z = Quaternion64::ZERO;
    assert_eq!(z.powf(2.0), z);
    assert_eq!(z.powf(0.5), z);
    assert_eq!(z.powf(0.0), Quaternion64::ONE);
    assert_eq!(z.powf(-1.0), Quaternion64::from_real(f64::INFINITY));
    assert!(z.powf(f64::NAN).is_nan());
    assert_eq!(z.powi(3), z);
    assert_eq!(z.powi(0), Quaternion64::ONE);
    // q⁰ = 1 even for NaN (as f64::powi).
    assert_eq!(Quaternion64::from_real(f64::NAN).powi(0), Quaternion64::ONE);
    // i has period 4 and its powers are exact, so i^(i32::MIN) = 1 with no overflow.
    assert_eq!(Quaternion64::I.powi(i32::MIN), Quaternion64::ONE);
    assert_eq!(Quaternion64::I.powi(i32::MAX), -Quaternion64::I);
    assert_eq!(Quaternion64::J.powi(-3), Quaternion64::J);
}

#[test]
fn nan_propagates() {
    let q = Quaternion64::new(f64::NAN, 1.0, 0.0, 0.0);
    for f in [
        Quaternion64::exp,
        Quaternion64::ln,
        Quaternion64::sqrt,
        Quaternion64::inv,
    ] {
        assert!(f(&q).is_nan());
    }
    assert!((q * Quaternion64::ONE).is_nan());
    assert!(q.powf(2.0).is_nan());
    assert!(!q.is_finite());
}

#[test]
fn exp_of_pure_quaternions_is_polar_form() {
    // e^{μθ} = cos θ + μ sin θ (§V.B.1c): e^{kπ/2} = k up to cos(π/2) ≈ 6e-17.
    let e = Quaternion64::pure(0.0, 0.0, FRAC_PI_2).exp();
    assert!(dist(e, Quaternion64::K) <= 4.0 * EPS);
    assert_eq!(Quaternion64::ZERO.exp(), Quaternion64::ONE);
    // e¹ within an ulp of e (libm's exp is not guaranteed correctly rounded).
    assert!(
        dist(
            Quaternion64::from_real(1.0).exp(),
            Quaternion64::from_real(E)
        ) <= 2.0 * EPS * E
    );
}

// ---------------------------------------------------------------------------------------
// Display.
// ---------------------------------------------------------------------------------------

#[test]
fn display_strings() {
    let q = Quaternion64::new(1.0, 2.0, -3.0, 0.5);
    assert_eq!(q.to_string(), "1 + 2i - 3j + 0.5k");
    assert_eq!(format!("{q:.3}"), "1.000 + 2.000i - 3.000j + 0.500k");
    assert_eq!(
        Quaternion64::new(-1.5, -1.0, 0.0, -0.0).to_string(),
        "-1.5 - 1i + 0j - 0k"
    );
    assert_eq!(
        Quaternion32::new(0.25, 0.0, -2.0, 1.0).to_string(),
        "0.25 + 0i - 2j + 1k"
    );
    assert_eq!(Quaternion64::ZERO.to_string(), "0 + 0i + 0j + 0k");
    assert_eq!(
        Quaternion64::new(f64::INFINITY, f64::NAN, f64::NEG_INFINITY, 1.0).to_string(),
        "inf + NaNi - infj + 1k"
    );
}

// ---------------------------------------------------------------------------------------
// Operator plumbing: every value/reference combination computes the same thing.
// ---------------------------------------------------------------------------------------

#[test]
#[allow(clippy::op_ref)] // The reference forms are what is under test.
fn operator_forms_agree() {
    let p = Quaternion64::new(1.0, -2.0, 0.5, 3.0);
    let q = Quaternion64::new(-0.25, 4.0, 1.0, -1.5);
    let s = 2.5_f64;
    macro_rules! all_forms {
        ($op:tt, $assign:tt) => {{
            let v = p $op q;
            assert_eq!(&p $op q, v);
            assert_eq!(p $op &q, v);
            assert_eq!(&p $op &q, v);
            let mut a = p;
            a $assign q;
            assert_eq!(a, v);
            let mut b = p;
            b $assign &q;
            assert_eq!(b, v);
        }};
    }
    all_forms!(+, +=);
    all_forms!(-, -=);
    all_forms!(*, *=);
    all_forms!(/, /=);
    macro_rules! scalar_forms {
        ($op:tt, $assign:tt) => {{
            let v = p $op s;
            assert_eq!(&p $op s, v);
            assert_eq!(p $op &s, v);
            assert_eq!(&p $op &s, v);
            let mut a = p;
            a $assign s;
            assert_eq!(a, v);
            let mut b = p;
            b $assign &s;
            assert_eq!(b, v);
        }};
    }
    scalar_forms!(*, *=);
    scalar_forms!(/, /=);
    scalar_forms!(+, +=);
    scalar_forms!(-, -=);
    // Scalar on the left.
    assert_eq!(s * p, p * s);
    assert_eq!(&s * p, p * s);
    assert_eq!(s * &p, p * s);
    assert_eq!(&s * &p, p * s);
    assert_eq!(s + p, p + s);
    assert_eq!(s - p, -(p - s));
    assert_eq!(s / p, p.inv() * s);
    assert_eq!(2.0_f32 * Quaternion32::ONE, Quaternion32::from_real(2.0));
    assert_eq!(-&p, -p);
    assert_eq!(p / 2.0, p * 0.5);
    assert_eq!(p + 1.0, Quaternion64::new(2.0, -2.0, 0.5, 3.0));
    assert_eq!(p * p, p.square());
}

#[test]
fn sum_and_product_fold_in_order() {
    let qs = [
        Quaternion64::new(1.0, 2.0, 3.0, 4.0),
        Quaternion64::new(5.0, 6.0, 7.0, 8.0),
        Quaternion64::new(-1.0, 0.5, 0.0, 2.0),
    ];
    assert_eq!(qs.iter().sum::<Quaternion64>(), qs[0] + qs[1] + qs[2]);
    assert_eq!(qs.into_iter().sum::<Quaternion64>(), qs[0] + qs[1] + qs[2]);
    assert_eq!(qs.iter().product::<Quaternion64>(), qs[0] * qs[1] * qs[2]);
    assert_eq!(
        qs.into_iter().product::<Quaternion64>(),
        qs[0] * qs[1] * qs[2]
    );
    assert_eq!(
        core::iter::empty::<Quaternion64>().product::<Quaternion64>(),
        Quaternion64::ONE
    );
    assert_eq!(
        core::iter::empty::<Quaternion64>().sum::<Quaternion64>(),
        Quaternion64::ZERO
    );
}

// ---------------------------------------------------------------------------------------
// glam.
// ---------------------------------------------------------------------------------------

#[test]
fn glam_component_mapping() {
    let q = Quaternion32::from(glam::Quat::from_xyzw(1.0, 2.0, 3.0, 4.0));
    assert_eq!(q, Quaternion32::new(4.0, 1.0, 2.0, 3.0));
    assert_eq!(glam::Quat::from(Quaternion32::ONE), glam::Quat::IDENTITY);
    assert_eq!(glam::DQuat::from(Quaternion64::ONE), glam::DQuat::IDENTITY);
    let v = Quaternion32::from(glam::Vec4::new(1.0, 2.0, 3.0, 4.0));
    assert_eq!(v, Quaternion32::new(1.0, 2.0, 3.0, 4.0));
    let dv = Quaternion64::from(glam::DVec4::new(1.0, 2.0, 3.0, 4.0));
    assert_eq!(dv, Quaternion64::new(1.0, 2.0, 3.0, 4.0));
    assert_eq!(glam::DVec4::from(dv), glam::DVec4::new(1.0, 2.0, 3.0, 4.0));
}

proptest! {
    #[test]
    fn glam_round_trips_are_exact(c in prop::array::uniform4(-100.0f32..100.0), d in prop::array::uniform4(-100.0f64..100.0)) {
        let q = Quaternion32::from(c);
        prop_assert_eq!(Quaternion32::from(glam::Quat::from(q)), q);
        prop_assert_eq!(Quaternion32::from(glam::Vec4::from(q)), q);
        let g = glam::Quat::from_array(c);
        prop_assert_eq!(glam::Quat::from(Quaternion32::from(g)), g);
        let q = Quaternion64::from(d);
        prop_assert_eq!(Quaternion64::from(glam::DQuat::from(q)), q);
        prop_assert_eq!(Quaternion64::from(glam::DVec4::from(q)), q);
        let g = glam::DQuat::from_array(d);
        prop_assert_eq!(glam::DQuat::from(Quaternion64::from(g)), g);
    }

    #[test]
    fn hamilton_product_matches_glam_on_unit_quaternions(
        a in quat32(1.0), b in quat32(1.0), c in quat(1.0), d in quat(1.0),
    ) {
        prop_assume!(a.norm() > 0.1 && b.norm() > 0.1 && c.norm() > 0.1 && d.norm() > 0.1);
        let (a, b) = (a.normalize(), b.normalize());
        let ours = a * b;
        let theirs = Quaternion32::from(glam::Quat::from(a) * glam::Quat::from(b));
        // Unit inputs: each component is a 4-term sum of terms ≤ 1, and glam may order or
        // fuse the SIMD operations differently, so a few ulps of 1 per component.
        prop_assert!(dist(ours, theirs) <= 16.0 * EPS32, "{ours} vs {theirs}");
        let (c, d) = (c.normalize(), d.normalize());
        let ours = c * d;
        let theirs = Quaternion64::from(glam::DQuat::from(c) * glam::DQuat::from(d));
        // Same bound in f64.
        prop_assert!(dist(ours, theirs) <= 16.0 * EPS, "{ours} vs {theirs}");
    }
}

// ---------------------------------------------------------------------------------------
// Algebraic laws (§V.B.1b).
// ---------------------------------------------------------------------------------------

proptest! {
    #[test]
    fn product_is_associative(p in quat(10.0), q in quat(10.0), r in quat(10.0)) {
        let scale = p.norm() * q.norm() * r.norm();
        // Two chained products, each component a 4-term dot product (≈4ε relative to
        // |p||q| per step), ×2 for the 4-component norm: ≈ 24ε; 64ε leaves headroom.
        prop_assert!(dist((p * q) * r, p * (q * r)) <= 64.0 * EPS * scale);
    }

    #[test]
    fn product_is_associative_f32(p in quat32(10.0), q in quat32(10.0), r in quat32(10.0)) {
        let scale = p.norm() * q.norm() * r.norm();
        // Same error budget as the f64 case, in f32 epsilons.
        prop_assert!(dist((p * q) * r, p * (q * r)) <= 64.0 * EPS32 * scale);
    }

    #[test]
    fn product_distributes_over_sum(p in quat(10.0), q in quat(10.0), r in quat(10.0)) {
        // One product and one sum per side: ≈8ε of |p|(|q| + |r|) each; 64ε is headroom.
        let tol = 64.0 * EPS * p.norm() * (q.norm() + r.norm());
        prop_assert!(dist(p * (q + r), p * q + p * r) <= tol);
        let tol = 64.0 * EPS * r.norm() * (p.norm() + q.norm());
        prop_assert!(dist((p + q) * r, p * r + q * r) <= tol);
    }

    #[test]
    fn scalars_commute_and_factor_out(p in quat(10.0), q in quat(10.0), s in -10.0f64..10.0) {
        prop_assert_eq!(s * p, p * s);
        // One extra rounding per component on top of a product: 16ε of |s||p||q|.
        let tol = 16.0 * EPS * s.abs() * p.norm() * q.norm();
        prop_assert!(dist((s * p) * q, s * (p * q)) <= tol);
        prop_assert!(dist(p * (q * s), (p * q) * s) <= tol);
    }

    #[test]
    fn modulus_is_multiplicative(p in quat(10.0), q in quat(10.0)) {
        let scale = p.norm() * q.norm();
        // A product (≈4ε) and three hypot-based norms (≈1ε each): 16ε of |p||q|.
        prop_assert!(((p * q).norm() - scale).abs() <= 16.0 * EPS * scale);
        // norm_sqr is the square of norm up to a few roundings.
        prop_assert!((p.norm_sqr() - p.norm() * p.norm()).abs() <= 8.0 * EPS * p.norm_sqr());
        prop_assert_eq!(p.dot(&p), p.norm_sqr());
    }

    #[test]
    fn inverse_is_two_sided(q in quat(10.0)) {
        prop_assume!(q.norm() > 1e-3);
        let one = Quaternion64::ONE;
        // q⁻¹ has ≈3ε relative error and the product ≈4ε relative to |q||q⁻¹| = 1,
        // so ≈8ε·2 (norm of 4 components); 32ε leaves headroom.
        prop_assert!(dist(q * q.inv(), one) <= 32.0 * EPS);
        prop_assert!(dist(q.inv() * q, one) <= 32.0 * EPS);
        prop_assert!(dist(q * q.conj(), Quaternion64::from_real(q.norm_sqr())) <= 8.0 * EPS * q.norm_sqr());
    }

    #[test]
    fn conjugate_reverses_products(p in quat(10.0), q in quat(10.0)) {
        // Same terms summed in a different order on the two sides: 32ε of |p||q|.
        prop_assert!(dist((p * q).conj(), q.conj() * p.conj()) <= 32.0 * EPS * p.norm() * q.norm());
        prop_assert_eq!(p.conj().conj(), p);
    }

    #[test]
    fn commutator_is_twice_the_cross_product(p in quat(10.0), q in quat(10.0)) {
        let (pv, qv) = (p.vector(), q.vector());
        let c = cross(pv, qv);
        // Non-parallel vector parts (sin of the angle between them above 1e-3).
        prop_assume!(len3(c) > 1e-3 * len3(pv) * len3(qv));
        let commutator = p * q - q * p;
        prop_assert!(commutator.norm() > 0.0, "pq = qp for {p}, {q}");
        prop_assert!(p * q != q * p);
        let expected = Quaternion64::pure(2.0 * c[0], 2.0 * c[1], 2.0 * c[2]);
        // Two products (≈4ε of |p||q| each) and one subtraction: 32ε of |p||q|.
        prop_assert!(dist(commutator, expected) <= 32.0 * EPS * p.norm() * q.norm());
    }

    #[test]
    fn right_division_undoes_multiplication(p in quat(10.0), q in quat(10.0)) {
        prop_assume!(q.norm() > 1e-3);
        prop_assert_eq!(p / q, p * q.inv());
        // p q⁻¹ q: an inverse (≈3ε) and two products (≈4ε each) relative to |p|, ×2 for
        // the norm: ≈22ε; 64ε leaves headroom.
        prop_assert!(dist(p / q * q, p) <= 64.0 * EPS * p.norm());
        prop_assert!(dist(p * q / q, p) <= 64.0 * EPS * p.norm());
    }
}

// ---------------------------------------------------------------------------------------
// Polar form, exp, ln (§V.B.1c).
// ---------------------------------------------------------------------------------------

proptest! {
    #[test]
    fn polar_round_trip_and_ranges(q in quat(10.0)) {
        let (m, theta, mu) = q.to_polar();
        prop_assert!((0.0..=PI).contains(&theta), "θ = {theta}");
        // μ is a unit vector: three divisions and a hypot, a few ulps.
        prop_assert!((len3(mu) - 1.0).abs() <= 4.0 * EPS);
        prop_assert!(m >= 0.0);
        // The same hypot chain as norm(): identical.
        prop_assert_eq!(m, q.norm());
        // cos/sin (≈1ulp each, of |q|), the θ rounding (≈ε·π·|q|) and the products: 16ε|q|.
        prop_assert!(dist(Quaternion64::from_polar(m, theta, mu), q) <= 16.0 * EPS * m);
    }

    #[test]
    fn polar_round_trip_f32(q in quat32(10.0)) {
        let (m, theta, mu) = q.to_polar();
        prop_assert!((0.0..=core::f32::consts::PI).contains(&theta));
        // Same budget as the f64 case, in f32 epsilons.
        prop_assert!(dist(Quaternion32::from_polar(m, theta, mu), q) <= 16.0 * EPS32 * m);
    }

    #[test]
    fn exp_inverts_ln(q in quat(10.0)) {
        prop_assume!(q.norm() > 1e-3);
        let l = q.ln();
        // The vector part of ln q has length θ ∈ [0, π] (principal branch).
        prop_assert!(l.vector_norm() <= PI * (1.0 + 2.0 * EPS));
        // ln q carries an absolute error ≈ ε(|ln|q|| + π); exp turns it into a relative error
        // of e^{ln q} = q, plus ≈4ε of its own: 16ε(4 + |ln|q||)|q|.
        let tol = 16.0 * EPS * (4.0 + l.r.abs()) * q.norm();
        prop_assert!(dist(l.exp(), q) <= tol, "{} vs {q}", l.exp());
    }

    #[test]
    fn exp_inverts_ln_f32(q in quat32(10.0)) {
        prop_assume!(q.norm() > 1e-2);
        let l = q.ln();
        // Same budget as the f64 case, in f32 epsilons.
        let tol = 16.0 * EPS32 * (4.0 + l.r.abs()) * q.norm();
        prop_assert!(dist(l.exp(), q) <= tol);
    }

    #[test]
    fn ln_inverts_exp_below_pi(r in -5.0f64..5.0, v in prop::array::uniform3(-1.8f64..1.8)) {
        // |q⃗| ≤ 1.8·√3 ≈ 3.118 < π, the principal branch.
        let q = Quaternion64::from_parts(r, v);
        prop_assume!(q.vector_norm() > 1e-6);
        // exp is ≈4ε relative, ln then adds ≈ε(|r| + π) absolute; near |q⃗| = π the
        // angle is read off a small sin, which costs at most a few more ulps: 32ε(1 + |q|).
        let tol = 32.0 * EPS * (1.0 + q.norm());
        prop_assert!(dist(q.exp().ln(), q) <= tol, "{} vs {q}", q.exp().ln());
    }

    #[test]
    fn exp_of_sum_of_commuting_quaternions(q in quat(2.0), a in -1.0f64..1.0, b in -1.0f64..1.0) {
        // aq and bq commute, so e^{aq} e^{bq} = e^{(a+b)q}. Each exp is ≈4ε relative plus
        // ε|x| from the rounding of its argument x; the product adds ≈4ε.
        let lhs = (q * a).exp() * (q * b).exp();
        let rhs = (q * (a + b)).exp();
        let tol = 16.0 * EPS * (4.0 + (a.abs() + b.abs()) * q.norm()) * rhs.norm();
        prop_assert!(dist(lhs, rhs) <= tol);
    }
}

// ---------------------------------------------------------------------------------------
// Square roots (§V.D.c) and powers.
// ---------------------------------------------------------------------------------------

proptest! {
    #[test]
    fn sqrt_squares_back_and_is_principal(q in quat(10.0)) {
        let s = q.sqrt();
        prop_assert!(s.r >= 0.0, "√{q} = {s}");
        // |s| = √|q| with ≈2ε relative error; squaring doubles it and adds ≈4ε: 16ε|q|.
        prop_assert!(dist(s * s, q) <= 16.0 * EPS * q.norm(), "√{q} = {s}");
        prop_assert!(dist(s.square(), q) <= 16.0 * EPS * q.norm());
    }

    #[test]
    fn sqrt_near_negative_real_axis(a in 0.01f64..10.0, v in prop::array::uniform3(-1e-9f64..1e-9)) {
        // The cancellation-prone region q_r ≈ −|q|.
        let q = Quaternion64::from_parts(-a, v);
        let s = q.sqrt();
        prop_assert!(s.r >= 0.0);
        // Same budget as the generic case.
        prop_assert!(dist(s * s, q) <= 16.0 * EPS * q.norm());
    }

    #[test]
    fn sqrt_squares_back_f32(q in quat32(10.0)) {
        let s = q.sqrt();
        prop_assert!(s.r >= 0.0);
        // Same budget as the f64 case, in f32 epsilons.
        prop_assert!(dist(s * s, q) <= 16.0 * EPS32 * q.norm());
    }

    #[test]
    fn sqrt_pair_members_both_square_to_q(q in quat(10.0), c in quat(1.0)) {
        // One inverse-iteration step q ↦ ±√(q − c).
        let d = q - c;
        let [s, t] = d.sqrt_pair();
        prop_assert_eq!(t, -s);
        // As for sqrt: 16ε|q − c|.
        prop_assert!(dist(s * s, d) <= 16.0 * EPS * d.norm());
        prop_assert!(dist(t * t, d) <= 16.0 * EPS * d.norm());
    }

    #[test]
    fn sqrt_pair_of_negative_reals_is_on_i_axis(a in 0.0f64..100.0) {
        let [s, t] = Quaternion64::from_real(-a).sqrt_pair();
        prop_assert_eq!(s, Quaternion64::new(0.0, a.sqrt(), 0.0, 0.0));
        prop_assert_eq!(t, Quaternion64::new(0.0, -a.sqrt(), 0.0, 0.0));
    }

    #[test]
    fn powi_matches_repeated_multiplication(q in quat(2.0), n in 0i32..=12) {
        let mut expected = Quaternion64::ONE;
        for _ in 0..n {
            expected *= q;
        }
        // Each of the ≤ n products in either evaluation adds ≈8ε relative error.
        let tol = 16.0 * EPS * f64::from(n + 1) * q.norm().powi(n);
        prop_assert!(dist(q.powi(n), expected) <= tol);
    }

    #[test]
    fn negative_powi_is_inverse_power(q in quat(2.0), n in 1i32..=8) {
        prop_assume!(q.norm() > 0.1);
        // q⁻ⁿ qⁿ = 1: two n-fold products and an inverse, ≈8ε relative per product.
        let tol = 32.0 * EPS * f64::from(n + 1);
        prop_assert!(dist(q.powi(-n) * q.powi(n), Quaternion64::ONE) <= tol);
    }

    #[test]
    fn powf_at_integers_matches_powi(q in quat(2.0), n in -6i32..=6) {
        prop_assume!(q.norm() > 0.1);
        let nf = f64::from(n);
        // Polar evaluation: |q|ⁿ is ≈ε(1 + |n ln|q||) relative, the angle nθ ≈ |n|πε
        // absolute; powi adds ≈8|n|ε. 16ε(4 + |n|)(1 + |ln|q||) of |q|ⁿ covers both.
        let tol = 16.0 * EPS * (4.0 + nf.abs()) * (1.0 + q.norm().ln().abs()) * q.norm().powi(n);
        prop_assert!(dist(q.powf(nf), q.powi(n)) <= tol, "{} vs {}", q.powf(nf), q.powi(n));
    }

    #[test]
    fn powf_half_is_a_square_root(q in quat(10.0)) {
        prop_assume!(q.norm() > 1e-3);
        let h = q.powf(0.5);
        // θ/2 ∈ [0, π/2] so the real part is ≥ 0 (up to cos rounding at π/2).
        prop_assert!(h.r >= -4.0 * EPS * h.norm());
        // Polar evaluation ≈4ε, squaring ≈4ε, of |q|: 16ε|q|.
        prop_assert!(dist(h * h, q) <= 16.0 * EPS * q.norm());
        // And it is the principal root.
        prop_assert!(dist(h, q.sqrt()) <= 16.0 * EPS * h.norm());
    }
}
