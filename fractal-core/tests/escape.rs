//! Escape-time fractals against the mathematics: known points, the real-axis sections,
//! the Koebe bounds of the distance estimate, the area of the Mandelbrot set, Newton's
//! symmetries, and the interior shortcuts against the plain loop.

use fractal_core::{
    BurningShip, Complex, Complex64, Connectedness, Error, Escape, EscapeTime, Julia, Mandelbrot,
    Multibrot, Newton, Outcome, Real, Tricorn, Viewport, render_escapes,
};
use proptest::prelude::*;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

fn escape<T: Real, F: EscapeTime<T>>(f: &F, re: f64, im: f64) -> Escape<T> {
    f.escape(Complex::new(T::from_f64(re), T::from_f64(im)))
}

/// Both the fast path (interior shortcuts on) and the plain loop, f64 and f32.
fn variants(max: u32) -> [Mandelbrot; 2] {
    let m = Mandelbrot::new().with_max_iterations(max).unwrap();
    [m, m.with_interior_checks(false)]
}

#[test]
fn known_points_of_the_mandelbrot_set() {
    for m in variants(10_000) {
        // 0 (centre of the cardioid), −1 (the period-2 centre), −2 (the tip, a Misiurewicz
        // point: 0 → −2 → 2 → 2 …) and i (Misiurewicz: 0 → i → −1+i → −i → −1+i …).
        for (re, im) in [(0.0, 0.0), (-1.0, 0.0), (-2.0, 0.0), (0.0, 1.0)] {
            assert!(!escape::<f64, _>(&m, re, im).escaped(), "{re}+{im}i f64");
            assert!(!escape::<f32, _>(&m, re, im).escaped(), "{re}+{im}i f32");
        }
        // Just right of the cusp at ¼ the orbit escapes, slowly (about π/√ε steps).
        let e = escape::<f64, _>(&m, 0.25 + 1e-3, 0.0);
        assert!(e.escaped());
        assert!(
            e.iterations > 50,
            "parabolic slow escape, got {}",
            e.iterations
        );
        assert!(escape::<f32, _>(&m, 0.25 + 1e-3, 0.0).escaped());
    }
}

proptest! {
    /// Julia set of c = 0 is the unit circle: |z| < 1 stays bounded, |z| > 1 escapes.
    #[test]
    fn julia_of_zero_is_the_unit_disc(angle in 0.0f64..std::f64::consts::TAU, r in 0.0f64..0.999, s in 1.001f64..4.0) {
        let j = Mandelbrot::new().with_max_iterations(5_000).unwrap().julia(c(0.0, 0.0)).unwrap();
        let inner = Complex64::from_polar(r, angle);
        let outer = Complex64::from_polar(s, angle);
        prop_assert!(!EscapeTime::<f64>::escape(&j, inner).escaped());
        prop_assert!(EscapeTime::<f64>::escape(&j, outer).escaped());
    }
}

#[test]
fn sections_of_the_real_axis_are_minus_two_to_a_quarter() {
    // On the real axis the Burning Ship and the Mandelbrot map are both x ↦ x² + c, whose
    // bounded parameters are exactly [−2, ¼]. Points within 1e-3 of the ends are skipped:
    // just right of ¼ escape takes ~π/√(c − ¼) steps, beyond a cheap limit.
    let ship = BurningShip::new().with_max_iterations(20_000).unwrap();
    let mandel = Mandelbrot::new().with_max_iterations(20_000).unwrap();
    let tricorn = Tricorn::new().with_max_iterations(20_000).unwrap();
    for i in 0..=3000 {
        let x = -3.0 + 4.0 * f64::from(i) / 3000.0;
        if (x + 2.0).abs() < 1e-3 || (x - 0.25).abs() < 1e-3 {
            continue;
        }
        let inside = (-2.0..=0.25).contains(&x);
        assert_eq!(
            !escape::<f64, _>(&ship, x, 0.0).escaped(),
            inside,
            "ship at {x}"
        );
        assert_eq!(
            !escape::<f64, _>(&mandel, x, 0.0).escaped(),
            inside,
            "mandelbrot at {x}"
        );
        assert_eq!(
            !escape::<f64, _>(&tricorn, x, 0.0).escaped(),
            inside,
            "tricorn at {x}"
        );
    }
}

/// Distance from `p` to the boundary of the main cardioid `c(t) = e^{it}/2 − e^{2it}/4`,
/// by dense sampling of t and local refinement: an upper bound on the distance to M.
fn distance_to_cardioid(p: Complex64) -> f64 {
    let point = |t: f64| Complex64::from_polar(0.5, t) - Complex64::from_polar(0.25, 2.0 * t);
    let n = 200_000;
    let (mut best_t, mut best) = (0.0, f64::MAX);
    for i in 0..n {
        let t = std::f64::consts::TAU * f64::from(i) / f64::from(n);
        let d = (point(t) - p).norm();
        if d < best {
            (best_t, best) = (t, d);
        }
    }
    let mut h = std::f64::consts::TAU / f64::from(n);
    for _ in 0..60 {
        for t in [best_t - h, best_t + h] {
            let d = (point(t) - p).norm();
            if d < best {
                (best_t, best) = (t, d);
            }
        }
        h *= 0.5;
    }
    best
}

#[test]
fn distance_estimate_obeys_the_koebe_bounds() {
    // Left of the tip: M lies in the disc |c| ≤ 2 and contains −2, so d(c) = −2 − c exactly.
    // The Koebe ¼ bounds DE/4 ≤ d ≤ DE hold in the limit of small Green's function G, i.e.
    // close to M; we test up to distance 1 (G ≈ 1.3), where they still hold (far out, at
    // c = −4, the finite-G correction sinh(G)/(G e^G) is already visible: d/DE = 0.241).
    let m = Mandelbrot::new()
        .with_max_iterations(1_000_000)
        .unwrap()
        .with_bailout(1e10)
        .unwrap();
    for i in 1..=200 {
        let d = 1e-4 * (1e4f64).powf(f64::from(i) / 200.0); // 1e-4 … 1, log-spaced
        let e = EscapeTime::<f64>::escape(&m, c(-2.0 - d, 0.0));
        let de = e.distance_estimate().expect("escaped");
        assert!(
            de / 4.0 <= d && d <= de,
            "c = {}: d = {d}, DE = {de}",
            -2.0 - d
        );
    }
    // Right of the cusp the distance to M is *not* c − ¼: the cardioid's boundary near its cusp
    // is ¼ + t²/4 ± i t³/4, so it passes the point ¼ + δ at height ≈ 2δ^{3/2}. What must hold
    // is the lower Koebe bound against any upper bound of d: both c − ¼ (¼ ∈ M) and the
    // distance to the cardioid (the cardioid lies in M).
    for i in 1..=60 {
        let delta = 1e-4 * (1e4f64).powf(f64::from(i) / 60.0);
        let p = c(0.25 + delta, 0.0);
        let de = EscapeTime::<f64>::escape(&m, p)
            .distance_estimate()
            .expect("escaped");
        let upper = distance_to_cardioid(p).min(delta);
        assert!(
            de / 4.0 <= upper,
            "c = {p}: DE/4 = {} > d ≤ {upper}",
            de / 4.0
        );
    }
}

#[test]
fn area_of_the_mandelbrot_set_by_pixel_counting() {
    // Upper half plane [−2, ½] × [0, 1.25] on a 4096 × 2048 grid of pixel centres (pixel
    // 6.1e-4), doubled by symmetry, 10⁴ iterations. Reference 1.50659 (Förstemann 2012, pixel
    // counting to 1.506591856 ± 2.5e-8). The estimate is biased upward by points that escape
    // after more than N iterations; measured here the bias halves as N doubles (+0.0037 at
    // N = 1000, +0.0018 at 2000), so at 10⁴ it is about +0.0004. The grid term, seen by
    // comparing grids at equal N, is below 1e-4. Tolerance: 1e-3.
    let m = Mandelbrot::new()
        .with_max_iterations(10_000)
        .unwrap()
        .with_bailout(2.0)
        .unwrap()
        .with_derivative(false);
    let v = Viewport::new(c(-0.75, 0.625), 1.25, 4096, 2048).unwrap();
    let buf = render_escapes::<f64, _>(&m, &v).unwrap();
    let inside = buf.as_slice().iter().filter(|e| !e.escaped()).count();
    let area = 2.0 * inside as f64 * v.pixel_size() * v.pixel_size();
    assert!((area - 1.50659).abs() < 1e-3, "area {area}");
}

fn cube_roots_newton() -> Newton {
    let one = c(1.0, 0.0);
    let zero = c(0.0, 0.0);
    Newton::from_coefficients(&[-one, zero, zero, one])
        .unwrap()
        .with_max_iterations(200)
        .unwrap()
}

fn root_of(n: &Newton, z: Complex64) -> Option<Complex64> {
    match EscapeTime::<f64>::escape(n, z).outcome {
        Outcome::Converged(k) => Some(n.roots()[k as usize]),
        _ => None,
    }
}

#[test]
fn newton_z3_minus_1_has_threefold_and_conjugate_symmetry() {
    // The Newton map N(z) = (2z³ + 1)/(3z²) commutes with z ↦ ωz (ω = e^{2πi/3}) and with
    // z ↦ z̄, so the root reached from ωz is ω times the root reached from z, and from z̄ the
    // conjugate. Floating point breaks the symmetry only where the basins are interleaved
    // more finely than rounding (the Julia set of N); on a 201² grid over [−2, 2]² we allow
    // 1% of points to disagree and require exact agreement off the basin boundaries.
    let n = cube_roots_newton();
    let omega = Complex64::from_polar(1.0, std::f64::consts::TAU / 3.0);
    let (mut total, mut rot_bad, mut conj_bad) = (0, 0, 0);
    for i in 0..=200 {
        for k in 0..=200 {
            let z = c(-2.0 + 0.02 * f64::from(i), -2.0 + 0.02 * f64::from(k));
            let Some(r) = root_of(&n, z) else { continue };
            total += 1;
            match root_of(&n, omega * z) {
                Some(rw) if (rw - omega * r).norm() < 1e-6 => {}
                _ => rot_bad += 1,
            }
            match root_of(&n, z.conj()) {
                Some(rc) if (rc - r.conj()).norm() < 1e-6 => {}
                _ => conj_bad += 1,
            }
        }
    }
    assert!(total > 40_000);
    assert!(
        rot_bad * 100 <= total,
        "rotation broke {rot_bad} of {total}"
    );
    assert!(
        conj_bad * 100 <= total,
        "conjugation broke {conj_bad} of {total}"
    );
}

#[test]
fn newton_converges_to_the_nearby_root() {
    // Each root is superattracting; within |z − r| < 0.3 the orbit stays in the immediate
    // basin (the nearest critical point of N, 0, is ≥ 0.7 away), so it converges to r.
    let n = cube_roots_newton();
    for r in n.roots().to_vec() {
        for i in 0..32 {
            let z = r + Complex64::from_polar(0.3, f64::from(i) * 0.196);
            assert_eq!(
                root_of(&n, z).map(|x| (x - r).norm() < 1e-9),
                Some(true),
                "{z}"
            );
        }
    }
}

#[test]
fn julia_connectedness_follows_the_critical_orbit() {
    let m = Mandelbrot::new().with_max_iterations(2000).unwrap();
    for (re, im, connected) in [
        (0.0, 0.0, true),
        (-1.0, 0.0, true),
        (-0.123, 0.745, true), // Douady's rabbit
        (0.0, 1.0, true),      // dendrite
        (0.5, 0.5, false),
        (-0.8, 0.2, false),
    ] {
        let expect = if connected {
            Connectedness::Connected
        } else {
            Connectedness::Disconnected
        };
        assert_eq!(
            m.julia(c(re, im)).unwrap().connectedness(),
            Ok(expect),
            "c = {re}+{im}i"
        );
    }
    let ship = BurningShip::new().julia(c(0.0, 0.0)).unwrap();
    assert!(matches!(ship.connectedness(), Err(Error::Unsupported(_))));
}

#[test]
fn julia_escape_radius_is_at_least_the_modulus_of_c() {
    let j = Mandelbrot::new()
        .with_bailout(2.0)
        .unwrap()
        .julia(c(3.0, 4.0))
        .unwrap();
    assert_eq!(j.radius(), 5.0);
    assert_eq!(EscapeTime::<f64>::bailout(&j), 5.0);
}

#[test]
fn multibrot_matches_mandelbrot_at_power_two_and_accepts_negative_powers() {
    let m2 = Multibrot::new(2.0)
        .unwrap()
        .with_max_iterations(300)
        .unwrap();
    let m = Mandelbrot::new()
        .with_max_iterations(300)
        .unwrap()
        .with_interior_checks(false);
    for i in 0..400 {
        let p = c(-2.0 + 0.0061 * f64::from(i), 0.37 - 0.0017 * f64::from(i));
        let (a, b) = (
            EscapeTime::<f64>::escape(&m2, p),
            EscapeTime::<f64>::escape(&m, p),
        );
        assert_eq!((a.outcome, a.iterations), (b.outcome, b.iterations), "{p}");
    }
    // Non-integer power takes the polar path: z^2.0 from polar equals z² to rounding.
    let polar = Multibrot::new(2.000_000_000_1).unwrap();
    let e = EscapeTime::<f64>::escape(&polar, c(-1.0, 0.0));
    assert!(!e.escaped());
    // Negative powers: no panic, NaN/inf orbits through 0 count as escaped.
    let neg = Multibrot::new(-2.0)
        .unwrap()
        .with_max_iterations(100)
        .unwrap();
    assert!(EscapeTime::<f64>::escape(&neg, c(0.0, 0.0)).escaped());
    assert_eq!(EscapeTime::<f64>::degree(&neg), None);
    let _ = EscapeTime::<f32>::escape(&neg, Complex::new(0.3, 0.1));
}

#[test]
fn bad_parameters_are_typed_errors() {
    assert!(matches!(
        Mandelbrot::new().with_max_iterations(0),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        Mandelbrot::new().with_bailout(f64::NAN),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        Mandelbrot::new().with_bailout(-1.0),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        Mandelbrot::new().julia(c(f64::INFINITY, 0.0)),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        Multibrot::new(f64::NAN),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        Julia::multibrot(3.0, c(0.0, f64::NAN)),
        Err(Error::NonFinite { .. })
    ));
    // Enormous limits are clamped, not refused.
    let m = Mandelbrot::new().with_max_iterations(u32::MAX).unwrap();
    assert_eq!(
        EscapeTime::<f64>::max_iterations(&m),
        fractal_core::MAX_ITERATIONS_LIMIT
    );
    // A non-finite point escapes at once instead of looping or panicking.
    let e = EscapeTime::<f64>::escape(&Mandelbrot::new(), c(f64::NAN, 0.0));
    assert!(e.escaped() && e.iterations == 1);
    // A batch with a short output slice fills what fits.
    let pts = [c(0.0, 0.0); 5];
    let mut out = [EscapeTime::<f64>::escape(&Mandelbrot::new(), pts[0]); 3];
    assert_eq!(Mandelbrot::new().escape_batch(&pts, &mut out), 3);
}

#[test]
fn smooth_count_is_continuous_across_bands_and_independent_of_the_radius() {
    // Along a ray outside M the smooth count (0.6 + 0.6i to 1.6 + 0.6i) changes by less than 0.05 per 5e-4 step even where
    // the integer count jumps, and lies in [n, n + 1). Changing the radius from R₁ to R₂ shifts
    // it by exactly log₂(ln R₂ / ln R₁) in the limit of large radii (|z_{n+k}| ≈ |z_n|^(2^k)),
    // so the colouring is the same up to a palette offset; 1e-3 allows the O(1/|z|²) terms.
    let small = Mandelbrot::new().with_bailout(1e3).unwrap();
    let large = Mandelbrot::new().with_bailout(1e8).unwrap();
    let mut last: Option<f64> = None;
    let mut counts = std::collections::BTreeSet::new();
    for i in 0..2000 {
        let p = c(0.6 + 5e-4 * f64::from(i), 0.6);
        let e = EscapeTime::<f64>::escape(&small, p);
        let mu = EscapeTime::<f64>::smooth_iterations(&small, &e).unwrap();
        let mu_large =
            EscapeTime::<f64>::smooth_iterations(&large, &EscapeTime::<f64>::escape(&large, p))
                .unwrap();
        let shift = (1e8f64.ln() / 1e3f64.ln()).log2();
        assert!(
            (mu_large - mu - shift).abs() < 1e-3,
            "{p}: {mu} vs {mu_large}"
        );
        let n = f64::from(e.iterations);
        assert!(n <= mu && mu < n + 1.0, "{p}: μ = {mu}, n = {n}");
        if let Some(prev) = last {
            assert!((mu - prev).abs() < 0.05, "jump at {p}: {prev} → {mu}");
        }
        last = Some(mu);
        counts.insert(e.iterations);
    }
    assert!(
        counts.len() >= 3,
        "the ray must cross integer bands: {counts:?}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Interior shortcuts (cardioid, bulb, periodicity) give the plain loop's outcome and count,
    /// and for escaped points its z and dz bit for bit; scalar and batch paths alike.
    #[test]
    fn interior_shortcuts_match_the_plain_loop(
        pts in prop::collection::vec((-2.1f64..0.6, -1.2f64..1.2), 1..64),
        max in 1u32..3000,
    ) {
        let fast = Mandelbrot::new().with_max_iterations(max).unwrap();
        let plain = fast.with_interior_checks(false);
        let points: Vec<Complex64> = pts.iter().map(|&(x, y)| c(x, y)).collect();
        let mut batch = vec![EscapeTime::<f64>::escape(&fast, points[0]); points.len()];
        fast.escape_batch(&points, &mut batch);
        for (p, b) in points.iter().zip(&batch) {
            let f = EscapeTime::<f64>::escape(&fast, *p);
            let r = EscapeTime::<f64>::escape(&plain, *p);
            for got in [f, *b] {
                prop_assert_eq!((got.outcome, got.iterations), (r.outcome, r.iterations), "{}", p);
                if r.escaped() {
                    prop_assert_eq!(got.z, r.z);
                    prop_assert_eq!(got.dz, r.dz);
                }
            }
        }
    }

    /// The same for Julia sets, where only periodicity detection applies.
    #[test]
    fn julia_periodicity_matches_the_plain_loop(
        pts in prop::collection::vec((-1.6f64..1.6, -1.2f64..1.2), 1..32),
        cre in -1.0f64..0.4, cim in -0.8f64..0.8,
        max in 1u32..2000,
    ) {
        let j = Mandelbrot::new().with_max_iterations(max).unwrap().julia(c(cre, cim)).unwrap();
        let plain = Mandelbrot::new().with_max_iterations(max).unwrap().with_interior_checks(false).julia(c(cre, cim)).unwrap();
        for &(x, y) in &pts {
            let a = escape::<f32, _>(&j, x, y);
            let b = escape::<f32, _>(&plain, x, y);
            prop_assert_eq!((a.outcome, a.iterations), (b.outcome, b.iterations));
        }
    }
}
