//! Inverse iteration against the mathematics of Julia sets.

use fractal_core::{
    Complex64, InverseIteration, ModifiedInverseIteration, Quaternion64,
    QuaternionInverseIteration, Viewport,
};

#[test]
fn c_zero_gives_the_unit_circle() {
    // J(z²) is the unit circle, and √ maps |z| = 1 to |z| = 1 exactly up to rounding:
    // each step adds at most a few ulps, and the map halves the error, so it stays ~1e-16.
    let iim = InverseIteration::new(Complex64::new(0.0, 0.0))
        .unwrap()
        .with_points(100_000)
        .unwrap()
        .with_seed(7);
    let worst = iim
        .points()
        .map(|z| (z.norm() - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "max ||z| − 1| = {worst}");
    let q = QuaternionInverseIteration::new(Quaternion64::new(0.0, 0.0, 0.0, 0.0))
        .unwrap()
        .with_points(20_000)
        .unwrap();
    assert!(q.points().all(|q| (q.norm() - 1.0).abs() < 1e-9));
}

/// The arcsine law: the balanced measure of J(z² − 2) = [−2, 2] has density
/// 1/(π√(4 − x²)), i.e. CDF F(x) = ½ + arcsin(x/2)/π.
#[test]
fn c_minus_two_follows_the_arcsine_density() {
    // With x = 2 cos(πt), the inverse branches are t ↦ t/2 and t ↦ 1 − t/2: each step
    // prepends a random binary digit to t, so t is uniform and successive points decorrelate
    // by a factor 2 per step. Keeping every 8th point makes the sample independent to 2^-8,
    // far below the KS resolution. n = 40 000; the Kolmogorov–Smirnov critical value at
    // α = 0.001 is 1.95/√n = 0.0098.
    let iim = InverseIteration::new(Complex64::new(-2.0, 0.0))
        .unwrap()
        .with_points(320_000)
        .unwrap()
        .with_seed(11);
    let mut xs: Vec<f64> = iim.points().step_by(8).map(|z| z.re).collect();
    assert!(
        iim.points()
            .all(|z| z.im.abs() < 1e-6 && z.re.abs() <= 2.0 + 1e-9)
    );
    xs.sort_by(f64::total_cmp);
    let n = xs.len() as f64;
    let cdf = |x: f64| 0.5 + (x / 2.0).clamp(-1.0, 1.0).asin() / std::f64::consts::PI;
    let d = xs
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let f = cdf(x);
            (f - i as f64 / n).abs().max(((i + 1) as f64 / n - f).abs())
        })
        .fold(0.0, f64::max);
    assert!(d < 1.95 / n.sqrt(), "KS statistic {d} for n = {n}");
}

#[test]
fn quaternion_iim_in_the_complex_plane_is_the_complex_iim() {
    // With c in span{1, i} the quaternions stay in that copy of ℂ. The inverse branches
    // contract (|d√w/dw| = 1/(2|√w|) < 1 near the set), so two sequences with the same
    // branch choices converge to each other whatever their start: after the transient the
    // complex and quaternion sequences agree to rounding.
    let c = Complex64::new(-0.123, 0.745);
    let z = InverseIteration::new(c)
        .unwrap()
        .with_points(5000)
        .unwrap()
        .with_transient(64);
    let q = QuaternionInverseIteration::new(Quaternion64::new(c.re, c.im, 0.0, 0.0))
        .unwrap()
        .with_points(5000)
        .unwrap()
        .with_transient(64);
    for (a, b) in z.points().zip(q.points()) {
        assert!(b.j == 0.0 && b.k == 0.0, "left the plane: {b}");
        assert!(
            (a.re - b.r).abs() < 1e-9 && (a.im - b.i).abs() < 1e-9,
            "{a} vs {b}"
        );
    }
}

#[test]
fn the_modified_method_caps_pixels_and_reaches_thin_parts() {
    // The dendrite c = i: the plain method crowds the balanced measure near the tips and
    // leaves the arms sparse; MIIM with the same number of plotted points lights more pixels.
    let c = Complex64::new(0.0, 1.0);
    let view = Viewport::new(Complex64::new(0.0, 0.0), 3.2, 200, 200).unwrap();
    let cap = 3;
    let miim = ModifiedInverseIteration::new(c, cap)
        .unwrap()
        .density(&view, 2_000_000)
        .unwrap();
    assert!(miim.max() <= cap);
    let plotted = miim.total();
    let plain = InverseIteration::new(c)
        .unwrap()
        .with_points(plotted)
        .unwrap()
        .density(&view);
    let lit = |h: &fractal_core::Histogram| h.counts().iter().filter(|&&n| n > 0).count();
    assert!(
        lit(&miim) > lit(&plain) * 5 / 4,
        "MIIM lit {} pixels, IIM {} with {plotted} points",
        lit(&miim),
        lit(&plain)
    );
}
