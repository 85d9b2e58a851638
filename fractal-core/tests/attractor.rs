//! Strange attractors against the mathematics and the literature: Lyapunov exponents of the
//! Hénon map and the Lorenz system (Sprott 2003), the exact sum ln|b| of the Hénon spectrum,
//! box-counting dimensions (Hénon: Russell, Hanson & Ott 1980; exact dyadic sets), the lane
//! kernels against the scalar step, thread-count determinism of the density, and a typed
//! error for every kind of bad input.

use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

use fractal_core::{
    ATTRACTOR_LANES, Attractor, AttractorSampling, Clifford, Complex64, DeJong, Error, Henon,
    Histogram, Lorenz, Orbit, Palette, ToneMap, Viewport, accumulate_attractor,
    attractor_histogram, box_counting_dimension, lyapunov_exponent, lyapunov_spectrum,
    render_attractor, render_attractor_with_progress,
};
use proptest::prelude::*;

fn view(center: (f64, f64), scale: f64, w: u32, h: u32) -> Viewport {
    Viewport::new(Complex64::new(center.0, center.1), scale, w, h).unwrap()
}

fn small_sampling(orbits: u32, points: u64) -> AttractorSampling {
    AttractorSampling::default()
        .with_orbits(orbits)
        .unwrap()
        .with_points_per_orbit(points)
        .unwrap()
}

/// Hides a map's exact tangent and lane kernel: the trait's defaults (finite differences, the
/// plain loop) run instead.
struct Plain<A>(A);

impl<A: Attractor> Attractor for Plain<A> {
    type State = A::State;
    fn step(&self, s: A::State) -> A::State {
        self.0.step(s)
    }
    fn project(&self, s: A::State) -> [f64; 2] {
        self.0.project(s)
    }
    fn start(&self) -> A::State {
        self.0.start()
    }
    fn time_step(&self) -> Option<f64> {
        self.0.time_step()
    }
    fn escape_radius(&self) -> f64 {
        self.0.escape_radius()
    }
}

// ---------------------------------------------------------------------------------------------
// Oracles from the literature

/// Sprott, *Chaos and Time-Series Analysis* (2003), table of exponents: the Hénon map
/// (a = 1.4, b = 0.3) has λ₁ = 0.41922 and λ₂ = −1.62319 (natural logs, per iteration).
/// Tolerance 0.003: over 10⁶ steps the finite-time estimates from different starting points
/// scatter by about 3e-4 (0.4189–0.4195 measured), so 0.003 is ten times that, and still
/// rules out the usual mistakes (log₂ instead of ln gives 0.605, the growth of an
/// unnormalised vector overflows, dividing by the transient-inclusive count shifts the
/// value only if the transient is long).
#[test]
fn henon_largest_exponent_matches_sprott() {
    let h = Henon::default();
    let lambda = lyapunov_exponent(&h, [0.0, 0.0], 1000, 1_000_000).unwrap();
    assert!((lambda - 0.41922).abs() < 0.003, "λ₁ = {lambda}");
    // Another start on the attractor's basin gives the same exponent (ergodicity).
    let other = lyapunov_exponent(&h, [0.3, -0.1], 1000, 1_000_000).unwrap();
    assert!((other - 0.41922).abs() < 0.003, "λ₁ = {other}");
}

/// The full Hénon spectrum by Gram–Schmidt. det J = −b at every point, so per step
/// `ln r₁₁ + ln r₂₂ = ln |det J| = ln 0.3` up to the rounding of the orthogonalisation (a few
/// ulps); the compensated average keeps that, so the sum must equal ln 0.3 to ~1e-15.
/// Tolerance 1e-13 leaves room for a hundred ulps of rounding and nothing else. Each exponent
/// against Sprott (2003) within 0.003 as above.
#[test]
fn henon_spectrum_matches_sprott_and_sums_to_ln_b() {
    let h = Henon::default();
    let l = lyapunov_spectrum(&h, [0.0, 0.0], 1000, 1_000_000).unwrap();
    assert_eq!(l.len(), 2);
    assert!((l[0] - 0.41922).abs() < 0.003, "λ₁ = {}", l[0]);
    assert!((l[1] + 1.62319).abs() < 0.003, "λ₂ = {}", l[1]);
    assert!((l[0] + l[1] - 0.3f64.ln()).abs() < 1e-13, "{l:?}");
    // Other values of b: the sum follows ln |b| exactly, also for negative b.
    for b in [0.2, -0.3] {
        let hb = Henon::new(1.2, b).unwrap();
        let l = lyapunov_spectrum(&hb, [0.0, 0.0], 1000, 100_000).unwrap();
        assert!((l[0] + l[1] - b.abs().ln()).abs() < 1e-13, "b = {b}: {l:?}");
    }
}

/// Sprott (2003): the Lorenz system (10, 28, 8/3) has λ₁ = 0.9056 per unit time. With RK4 at
/// dt = 0.01 over t = 5000 the estimates from different starts scatter by ±0.003 (measured
/// 0.9026–0.9062), and the RK4 truncation error at this step is far smaller; tolerance 0.01.
/// The exponents sum to the divergence of the flow, −(σ + 1 + β) = −41/3 exactly for the
/// flow; the RK4 map's Jacobian determinant differs from exp(−41/3·dt) by O(dt⁵) per step,
/// measured 1e-4 in the average, so tolerance 1e-3. The middle exponent (along the flow) is 0
/// up to a 1/t finite-time bias: measured 3e-4 at t = 5000, tolerance 0.005.
#[test]
fn lorenz_exponents_match_sprott_and_the_divergence() {
    let l = Lorenz::default();
    let start = [1.0, 1.0, 1.0];
    let lambda = lyapunov_exponent(&l, start, 5000, 500_000).unwrap();
    assert!((lambda - 0.9056).abs() < 0.01, "λ₁ = {lambda}");
    let s = lyapunov_spectrum(&l, start, 5000, 200_000).unwrap();
    assert!((s[0] - 0.9056).abs() < 0.01, "{s:?}");
    assert!(s[1].abs() < 0.005, "{s:?}");
    assert!((s.iter().sum::<f64>() + 41.0 / 3.0).abs() < 1e-3, "{s:?}");
}

/// The box-counting dimension of the Hénon attractor is 1.261 ± 0.003 (Russell, Hanson & Ott,
/// Phys. Rev. Lett. 45, 1175, 1980; Grassberger, Phys. Lett. A 97, 227, 1983, gives
/// 1.28 ± 0.01 for the capacity). 10⁶ points, boxes from 1/8 to 1/1024 of the attractor
/// (≥ 128 points per occupied box; see the documentation of the range). Tolerance 0.015: the
/// local slopes wiggle by ±0.05 between neighbouring levels (lacunarity) and moving either
/// end of the fitted range by one level moves the estimate by ±0.01; a wrong count (say, of
/// points instead of boxes, or ε and 1/ε swapped) misses by far more.
#[test]
fn henon_box_counting_dimension_matches_the_literature() {
    let pts: Vec<[f64; 2]> = Henon::default()
        .orbit(1000)
        .unwrap()
        .take(1_000_000)
        .collect();
    let d = box_counting_dimension(&pts, 3..=10).unwrap();
    assert!((d.dimension - 1.261).abs() < 0.015, "D = {}", d.dimension);
    assert_eq!(d.counts.len(), 8);
    // Counts grow as the boxes shrink, never more than 2^D per halving, never more than the
    // points.
    for w in d.counts.windows(2) {
        assert!(w[1].boxes >= w[0].boxes && w[1].boxes <= 4 * w[0].boxes);
        assert_eq!(w[1].size * 2.0, w[0].size);
    }
    assert!(d.counts.last().unwrap().boxes < 1_000_000 / 100);
}

/// Sets whose box counts are known exactly on dyadic grids: the Sierpiński triangle as the
/// points (x, y) of a 2¹⁰ grid with x AND y = 0 (Pascal's triangle mod 2: 3ᵏ boxes at level
/// k), dimension log₂ 3; a segment, dimension 1; a single point, dimension 0. The fit is then
/// exact up to rounding, tolerance 1e-9.
#[test]
fn box_counting_is_exact_on_self_similar_dyadic_sets() {
    let n = 1u32 << 10;
    let sierpinski: Vec<[f64; 2]> = (0..n)
        .flat_map(|x| {
            (0..n)
                .filter(move |y| x & y == 0)
                .map(move |y| [f64::from(x), f64::from(y)])
        })
        .collect();
    // The extent is n − 1, so points at the far edge share the last box; level k < 10 boxes
    // each hold a whole sub-triangle except at that edge, which does not change the count.
    let d = box_counting_dimension(&sierpinski, 1..=8).unwrap();
    for c in &d.counts {
        assert_eq!(c.boxes, 3u64.pow(c.level), "level {}", c.level);
    }
    assert!((d.dimension - 3f64.log2()).abs() < 1e-9, "{}", d.dimension);

    let segment: Vec<[f64; 3]> = (0..4096).map(|i| [f64::from(i), 0.5, -2.0]).collect();
    let d = box_counting_dimension(&segment, 2..=12).unwrap();
    assert!((d.dimension - 1.0).abs() < 1e-9, "{}", d.dimension);

    let point = [[0.25, 0.75]; 10];
    let d = box_counting_dimension(&point, 1..=20).unwrap();
    assert_eq!(d.dimension, 0.0);
}

// ---------------------------------------------------------------------------------------------
// The maps themselves

/// The maps computed with the platform's `sin`/`cos` (the oracle) and with the crate's own
/// polynomial agree along the first 20 steps: both start equal, and the difference (a few
/// ulps per evaluation) grows at most like e^{λn} with λ < 1 for these parameters, so after 20
/// steps it stays below 1e-16·e^{20}·10 ≈ 1e-6; tolerance 1e-6.
#[test]
fn trigonometric_maps_follow_their_formulas() {
    let c = Clifford::default();
    let (a, b, cc, d) = (-1.4f64, 1.6f64, 1.0f64, 0.7f64);
    let (mut s, mut r) = ([0.1, 0.1], [0.1f64, 0.1f64]);
    for n in 0..20 {
        s = c.step(s);
        r = [
            (a * r[1]).sin() + cc * (a * r[0]).cos(),
            (b * r[0]).sin() + d * (b * r[1]).cos(),
        ];
        assert!(
            (s[0] - r[0]).abs() < 1e-6 && (s[1] - r[1]).abs() < 1e-6,
            "step {n}"
        );
    }
    // The first step from a point is libm-accurate to a few ulps.
    let s = c.step([0.3, -0.2]);
    assert!((s[0] - ((a * -0.2).sin() + (a * 0.3).cos())).abs() < 1e-15);

    let j = DeJong::default();
    let (a, b, cc, d) = (1.4f64, -2.3f64, 2.4f64, -2.1f64);
    let (mut s, mut r) = ([0.1, 0.1], [0.1f64, 0.1f64]);
    for n in 0..20 {
        s = j.step(s);
        r = [
            (a * r[1]).sin() - (b * r[0]).cos(),
            (cc * r[0]).sin() - (d * r[1]).cos(),
        ];
        assert!(
            (s[0] - r[0]).abs() < 1e-6 && (s[1] - r[1]).abs() < 1e-6,
            "step {n}"
        );
    }
}

/// Published defaults and validated constructors.
#[test]
fn defaults_are_the_published_parameters() {
    let c = Clifford::default();
    assert_eq!([c.a(), c.b(), c.c(), c.d()], [-1.4, 1.6, 1.0, 0.7]);
    let j = DeJong::default();
    assert_eq!([j.a(), j.b(), j.c(), j.d()], [1.4, -2.3, 2.4, -2.1]);
    let h = Henon::default();
    assert_eq!([h.a(), h.b()], [1.4, 0.3]);
    let l = Lorenz::default();
    assert_eq!([l.sigma(), l.rho(), l.beta()], [10.0, 28.0, 8.0 / 3.0]);
    assert_eq!(l.time_step(), Some(l.dt()));
    assert_eq!(h.time_step(), None);
    assert_eq!(Clifford::new(-1.4, 1.6, 1.0, 0.7).unwrap(), c);
    assert_eq!(Henon::new(1.4, 0.3).unwrap(), h);
}

/// RK4 against the exact solution of a linear part: with ρ = 0 and the start on the z axis,
/// the Lorenz system reduces to ż = −βz, x = y = 0, so z(t) = z₀e^{−βt}. One RK4 step
/// multiplies z by the degree-4 Taylor polynomial of e^{−β dt}, exactly (up to rounding).
#[test]
fn lorenz_step_is_classical_rk4() {
    let l = Lorenz::new(10.0, 0.0, 8.0 / 3.0, 0.01).unwrap();
    let q = -8.0 / 3.0 * 0.01;
    let taylor = 1.0 + q + q * q / 2.0 + q * q * q / 6.0 + q * q * q * q / 24.0;
    let s = l.step([0.0, 0.0, 2.0]);
    assert_eq!([s[0], s[1]], [0.0, 0.0]);
    assert!((s[2] - 2.0 * taylor).abs() < 1e-15, "{s:?}");
    // And it is fourth order: 100 steps of 0.01 land within 1e-10 of the exact e^{−β}.
    let mut s = [0.0, 0.0, 1.0];
    for _ in 0..100 {
        s = l.step(s);
    }
    assert!((s[2] - (-8.0f64 / 3.0).exp()).abs() < 1e-9, "{s:?}");
}

/// The exact tangent maps of the built-ins equal central finite differences of their steps
/// (the trait's default, used through `Plain`): agreement to 1e-7 relative, the accuracy of a
/// central difference with h ≈ 6e-6 on maps whose third derivatives are O(1)–O(100).
#[test]
fn exact_tangents_match_finite_differences() {
    fn check<A: Attractor>(a: A, states: &[A::State], vs: &[A::State]) {
        for (s, v) in states.iter().zip(vs) {
            let exact = a.tangent(*s, *v);
            let fd = Plain(&a).tangent(*s, *v);
            let scale = exact.as_ref().iter().fold(1.0f64, |m, c| m.max(c.abs()));
            for (e, f) in exact.as_ref().iter().zip(fd.as_ref()) {
                assert!(
                    (e - f).abs() < 1e-7 * scale,
                    "{s:?} {v:?}: {exact:?} vs {fd:?}"
                );
            }
        }
    }
    let planar = [[0.1, 0.2], [-1.0, 0.5], [1.3, -0.3]];
    let dirs = [[1.0, 0.0], [0.6, -0.8], [0.0, 1.0]];
    check(Clifford::default(), &planar, &dirs);
    check(DeJong::default(), &planar, &dirs);
    check(Henon::default(), &planar, &dirs);
    check(
        Lorenz::default(),
        &[[1.0, 1.0, 1.0], [-8.0, -9.0, 25.0], [15.0, 20.0, 35.0]],
        &[[1.0, 0.0, 0.0], [0.0, 0.6, 0.8], [0.5, 0.5, 0.7]],
    );
    // The zero vector maps to zero in the finite-difference default too.
    assert_eq!(
        Plain(Henon::default()).tangent([0.5, 0.1], [0.0, 0.0]),
        [0.0, 0.0]
    );
}

/// The default finite-difference tangent gives the same exponents as the exact one to a few
/// digits (Hénon, 10⁵ steps from the same start: the same orbit, tangents within ~1e-10).
#[test]
fn finite_difference_exponents_agree_with_exact_ones() {
    let h = Henon::default();
    let exact = lyapunov_spectrum(&h, [0.0, 0.0], 100, 100_000).unwrap();
    let fd = lyapunov_spectrum(&Plain(h), [0.0, 0.0], 100, 100_000).unwrap();
    for (e, f) in exact.iter().zip(&fd) {
        assert!((e - f).abs() < 1e-6, "{exact:?} vs {fd:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// Orbits and lane kernels

#[test]
fn orbits_discard_the_transient_and_count_steps() {
    let h = Henon::default();
    let mut s = [0.0, 0.0];
    let mut manual = Vec::new();
    for _ in 0..10 {
        s = h.step(s);
        manual.push(s);
    }
    let orbit = Orbit::new(h, [0.0, 0.0], 4).unwrap();
    assert_eq!(orbit.steps(), 4);
    assert_eq!(orbit.state(), manual[3]);
    let rest: Vec<_> = orbit.take(6).collect();
    assert_eq!(rest, manual[4..]);
    // `orbit()` starts at `start()`.
    let from_start: Vec<_> = h.orbit(0).unwrap().take(10).collect();
    assert_eq!(from_start, manual);
}

/// Every lane kernel (and the trait's default loop) gives the states and points of repeated
/// `step` calls, bit for bit.
#[test]
fn lane_kernels_are_bit_identical_to_step() {
    fn check<A: Attractor>(a: &A, spread: f64) {
        let mut states = [a.start(); ATTRACTOR_LANES];
        for (i, s) in states.iter_mut().enumerate() {
            for c in s.as_mut() {
                *c += spread * (i as f64 / 16.0 - 0.5);
            }
        }
        let mut reference = states;
        let mut seen = Vec::new();
        assert!(a.advance(&mut states, 500, |xs, ys| seen.push((*xs, *ys))));
        assert_eq!(seen.len(), 500);
        for (n, (xs, ys)) in seen.iter().enumerate() {
            for i in 0..ATTRACTOR_LANES {
                reference[i] = a.step(reference[i]);
                assert_eq!(
                    [xs[i], ys[i]],
                    a.project(reference[i]),
                    "lane {i}, step {n}"
                );
            }
        }
        assert_eq!(states, reference);
    }
    check(&Clifford::default(), 0.1);
    check(&DeJong::default(), 0.1);
    check(&Henon::default(), 0.1);
    check(&Lorenz::default(), 1.0);
    check(&Plain(Clifford::default()), 0.1);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    /// For any parameters in the published range, the Clifford and de Jong lane kernels
    /// follow `step` exactly.
    #[test]
    fn trig_lanes_match_step_for_any_parameters(
        p in proptest::array::uniform4(-3.0f64..3.0),
        x0 in -1.0f64..1.0,
    ) {
        let c = Clifford::new(p[0], p[1], p[2], p[3]).unwrap();
        let j = DeJong::new(p[0], p[1], p[2], p[3]).unwrap();
        let mut a = [[x0, 0.1]; ATTRACTOR_LANES];
        let mut b = a;
        let ignore = |_: &[f64; ATTRACTOR_LANES], _: &[f64; ATTRACTOR_LANES]| ();
        prop_assert!(c.advance(&mut a, 50, ignore));
        prop_assert!(j.advance(&mut b, 50, ignore));
        let (mut sa, mut sb) = ([x0, 0.1], [x0, 0.1]);
        for _ in 0..50 {
            sa = c.step(sa);
            sb = j.step(sb);
        }
        prop_assert_eq!(a[0], sa);
        prop_assert_eq!(b[ATTRACTOR_LANES - 1], sb);
        // Bounded maps: |x| ≤ 1 + |c|, |y| ≤ 1 + |d| for Clifford, [−2, 2]² for de Jong
        // (plus rounding of the polynomial sine, a few ulps).
        prop_assert!(sa[0].abs() <= 1.0 + p[2].abs() + 1e-12);
        prop_assert!(sa[1].abs() <= 1.0 + p[3].abs() + 1e-12);
        prop_assert!(sb[0].abs() <= 2.0 + 1e-12 && sb[1].abs() <= 2.0 + 1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// Density rendering

/// The same histogram on 1, 2 and 3 threads and without a pool, and a different one with
/// another seed.
#[test]
fn density_does_not_depend_on_the_thread_count() {
    let v = view((0.0, 0.0), 4.0, 200, 150);
    let s = small_sampling(80, 5_000);
    let c = Clifford::default();
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| attractor_histogram(&c, &v, &s).unwrap())
    };
    let one = run(1);
    assert_eq!(run(2), one);
    assert_eq!(run(3), one);
    assert_eq!(attractor_histogram(&c, &v, &s).unwrap(), one);
    // The Clifford attractor lies in |x| ≤ 2, |y| ≤ 1.7: inside this view, every point counts.
    assert_eq!(one.total(), s.points());
    let other = attractor_histogram(&c, &v, &s.with_seed(1)).unwrap();
    assert_ne!(other, one);
    assert_eq!(other.total(), s.points());
}

/// Lane kernels and the plain loop bin the same points: the histograms of a built-in map and
/// of the same map with its kernel hidden are identical (one bin per pixel, same pixel map).
#[test]
fn lane_and_plain_densities_are_identical() {
    let v = view((0.0, 0.0), 2.8, 128, 128);
    let s = small_sampling(32, 3_000);
    let h = Henon::default();
    assert_eq!(
        attractor_histogram(&h, &v, &s).unwrap(),
        attractor_histogram(&Plain(h), &v, &s).unwrap()
    );
    // And both match binning the orbits one point at a time with `PixelMap::index`: with no
    // spread every orbit is the orbit of `start()`.
    let s = s.with_spread(0.0).unwrap().with_transient(10);
    let map = v.pixel_map();
    let mut expected = Histogram::for_view(&v);
    for p in h.orbit(10).unwrap().take(3_000) {
        if let Some(i) = map.index(p[0], p[1]) {
            for _ in 0..32 {
                expected.increment_index(i);
            }
        }
    }
    assert_eq!(attractor_histogram(&h, &v, &s).unwrap(), expected);
}

#[test]
fn rendering_maps_density_to_the_palette() {
    let v = view((0.0, 0.0), 4.0, 96, 64);
    let s = small_sampling(16, 20_000);
    let grey = Palette::named("grey").unwrap();
    let image = render_attractor(&Clifford::default(), &v, &s, ToneMap::Log, &grey).unwrap();
    assert_eq!((image.width(), image.height()), (96, 64));
    let h = attractor_histogram(&Clifford::default(), &v, &s).unwrap();
    assert_eq!(image, h.to_rgba(ToneMap::Log, &grey));
    // Empty bins are black, the densest white.
    let (mut black, mut white) = (0, 0);
    for y in 0..64 {
        for x in 0..96 {
            match image.pixel(x, y).unwrap() {
                [0, 0, 0, 255] => black += 1,
                [255, 255, 255, 255] => white += 1,
                _ => {}
            }
        }
    }
    assert!(black > 0 && white > 0);
}

#[test]
fn progress_reports_every_chunk() {
    let v = view((0.0, 0.0), 3.0, 32, 32);
    let s = small_sampling(40, 100); // rounded up to 48 orbits: 3 chunks of 16
    assert_eq!(s.orbits(), 48);
    let calls = AtomicU32::new(0);
    let last = AtomicU64::new(0);
    let progress = |done: u64, total: u64| {
        assert_eq!(total, 3);
        calls.fetch_add(1, Ordering::Relaxed);
        last.fetch_max(done, Ordering::Relaxed);
    };
    let grey = Palette::named("grey").unwrap();
    render_attractor_with_progress(
        &DeJong::default(),
        &v,
        &s,
        ToneMap::Linear,
        &grey,
        &progress,
    )
    .unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 3);
    assert_eq!(last.load(Ordering::Relaxed), 3);
}

#[test]
fn accumulating_adds_to_an_existing_histogram() {
    let v = view((0.0, 0.0), 2.8, 64, 64);
    let s = small_sampling(16, 1_000);
    let once = attractor_histogram(&Henon::default(), &v, &s).unwrap();
    let mut twice = once.clone();
    accumulate_attractor(&Henon::default(), &v, &s, &mut twice, &|_, _| {}).unwrap();
    let doubled: Vec<u32> = once.counts().iter().map(|c| 2 * c).collect();
    assert_eq!(twice.counts(), doubled);
}

// ---------------------------------------------------------------------------------------------
// Bad input: typed errors, never a panic or an empty image

#[test]
fn zero_points_are_refused() {
    assert!(matches!(
        AttractorSampling::default().with_points_per_orbit(0),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        AttractorSampling::default().with_orbits(0),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        AttractorSampling::default().with_orbits(u32::MAX),
        Err(Error::OutOfRange { .. })
    ));
    let h = Henon::default();
    assert!(matches!(
        lyapunov_exponent(&h, [0.0, 0.0], 10, 0),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        lyapunov_spectrum(&h, [0.0, 0.0], 10, 0),
        Err(Error::OutOfRange { .. })
    ));
    let none: [[f64; 2]; 0] = [];
    assert!(matches!(
        box_counting_dimension(&none, 1..=4),
        Err(Error::OutOfRange { .. })
    ));
}

#[test]
fn zero_size_and_mismatched_histograms_are_refused() {
    assert!(matches!(
        Histogram::new(0, 16),
        Err(Error::InvalidSize { .. })
    ));
    assert!(matches!(
        Histogram::new(16, 0),
        Err(Error::InvalidSize { .. })
    ));
    assert!(matches!(
        Viewport::new(Complex64::new(0.0, 0.0), 1.0, 0, 0),
        Err(Error::InvalidSize { .. })
    ));
    let v = view((0.0, 0.0), 3.0, 32, 32);
    let mut wrong = Histogram::new(32, 31).unwrap();
    let r = accumulate_attractor(
        &Henon::default(),
        &v,
        &small_sampling(16, 10),
        &mut wrong,
        &|_, _| {},
    );
    assert!(matches!(r, Err(Error::SizeMismatch(_))));
    assert_eq!(wrong.total(), 0);
}

#[test]
fn non_finite_and_out_of_range_parameters_are_refused() {
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    assert!(matches!(
        Clifford::new(nan, 1.6, 1.0, 0.7),
        Err(Error::NonFinite { name: "a", .. })
    ));
    assert!(matches!(
        Clifford::new(-1.4, 1.6, 1.0, inf),
        Err(Error::NonFinite { name: "d", .. })
    ));
    assert!(matches!(
        DeJong::new(1.4, -inf, 2.4, -2.1),
        Err(Error::NonFinite { name: "b", .. })
    ));
    assert!(matches!(
        Henon::new(1.4, nan),
        Err(Error::NonFinite { name: "b", .. })
    ));
    assert!(matches!(
        Lorenz::new(nan, 28.0, 8.0 / 3.0, 0.01),
        Err(Error::NonFinite { name: "sigma", .. })
    ));
    assert!(matches!(
        Lorenz::new(10.0, inf, 8.0 / 3.0, 0.01),
        Err(Error::NonFinite { name: "rho", .. })
    ));
    // The trigonometric maps bound their parameters (see TRIG_PARAMETER_LIMIT).
    assert!(matches!(
        Clifford::new(1e4, 1.0, 1.0, 1.0),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        DeJong::new(1.0, 1.0, 1.0, -1001.0),
        Err(Error::OutOfRange { .. })
    ));
    assert!(DeJong::new(1.0, 1.0, 1.0, -1000.0).is_ok());
    // Sampling spread.
    let s = AttractorSampling::default();
    assert!(matches!(s.with_spread(nan), Err(Error::NonFinite { .. })));
    assert!(matches!(s.with_spread(-1.0), Err(Error::OutOfRange { .. })));
    // Starting points: non-finite, or outside the escape radius.
    let h = Henon::default();
    assert!(matches!(
        Orbit::new(h, [nan, 0.0], 0),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        Orbit::new(h, [0.0, 1e11], 0),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        lyapunov_exponent(&h, [inf, 0.0], 0, 10),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        Orbit::new(Clifford::default(), [2e6, 0.0], 0),
        Err(Error::OutOfRange { .. })
    ));
    // A huge spread pushes the starts out of the escape radius.
    let v = view((0.0, 0.0), 3.0, 16, 16);
    let far = small_sampling(16, 10).with_spread(1e12).unwrap();
    assert!(matches!(
        attractor_histogram(&h, &v, &far),
        Err(Error::OutOfRange { .. })
    ));
}

#[test]
fn rk4_steps_must_be_positive_and_finite() {
    let (s, r, b) = (10.0, 28.0, 8.0 / 3.0);
    assert!(matches!(
        Lorenz::new(s, r, b, 0.0),
        Err(Error::OutOfRange { name: "dt", .. })
    ));
    assert!(matches!(
        Lorenz::new(s, r, b, -0.01),
        Err(Error::OutOfRange { name: "dt", .. })
    ));
    assert!(matches!(
        Lorenz::new(s, r, b, f64::NAN),
        Err(Error::NonFinite { name: "dt", .. })
    ));
    assert!(matches!(
        Lorenz::new(s, r, b, f64::INFINITY),
        Err(Error::NonFinite { name: "dt", .. })
    ));
    assert!(matches!(
        Lorenz::default().with_dt(-0.0),
        Err(Error::OutOfRange { name: "dt", .. })
    ));
}

/// Hénon with a = 2 has no attractor: the orbit of the origin leaves the escape radius (1e10)
/// at step 13 (|x| grows like 2^{2ⁿ} once past 2). Every consumer reports it with the same
/// step; none returns an empty image.
#[test]
fn diverging_orbits_are_errors() {
    let h = Henon::new(2.0, 0.3).unwrap();
    let mut orbit = Orbit::new(h, [0.0, 0.0], 0).unwrap();
    assert_eq!(orbit.by_ref().count(), 12);
    assert_eq!(orbit.diverged_at(), Some(13));
    assert_eq!(orbit.next(), None);
    assert!(orbit.state().iter().all(|c| c.is_finite()));
    assert!(matches!(
        Orbit::new(h, [0.0, 0.0], 100),
        Err(Error::Diverged { step: 13 })
    ));
    assert!(matches!(
        lyapunov_exponent(&h, [0.0, 0.0], 0, 100),
        Err(Error::Diverged { step: 13 })
    ));
    assert!(matches!(
        lyapunov_spectrum(&h, [0.0, 0.0], 5, 100),
        Err(Error::Diverged { step: 13 })
    ));
    let v = view((0.0, 0.0), 3.0, 64, 64);
    // With no spread every orbit is the orbit of the origin: step 13, in the transient.
    let exact = small_sampling(16, 100).with_spread(0.0).unwrap();
    assert!(matches!(
        attractor_histogram(&h, &v, &exact),
        Err(Error::Diverged { step: 13 })
    ));
    // After the transient too (steps count from the start, the transient included).
    let short = exact.with_transient(5);
    assert!(matches!(
        attractor_histogram(&h, &v, &short),
        Err(Error::Diverged { step: 13 })
    ));
    let grey = Palette::named("grey").unwrap();
    assert!(matches!(
        render_attractor(&h, &v, &AttractorSampling::default(), ToneMap::Log, &grey),
        Err(Error::Diverged { .. })
    ));
    // The same error on any number of threads.
    let on = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| attractor_histogram(&h, &v, &small_sampling(64, 100)))
    };
    assert_eq!(on(1), on(3));
    // An RK4 step too large for the Lorenz system blows up the same way.
    let l = Lorenz::default().with_dt(0.2).unwrap();
    assert!(matches!(
        attractor_histogram(&l, &v, &small_sampling(16, 100)),
        Err(Error::Diverged { .. })
    ));
    assert!(matches!(
        lyapunov_exponent(&l, l.start(), 0, 100),
        Err(Error::Diverged { .. })
    ));
}

#[test]
fn bad_box_counting_input_is_refused() {
    let pts = [[0.0, 0.0], [1.0, 1.0]];
    assert!(matches!(
        box_counting_dimension(&pts, 5..=5),
        Err(Error::OutOfRange { .. })
    ));
    #[allow(clippy::reversed_empty_ranges)]
    let reversed = 6..=2;
    assert!(matches!(
        box_counting_dimension(&pts, reversed),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        box_counting_dimension(&pts, 1..=33),
        Err(Error::OutOfRange { .. })
    ));
    let cube = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]];
    assert!(matches!(
        box_counting_dimension(&cube, 1..=22),
        Err(Error::OutOfRange { .. })
    ));
    assert!(box_counting_dimension(&cube, 1..=21).is_ok());
    let nan = [[0.0, f64::NAN]];
    assert!(matches!(
        box_counting_dimension(&nan, 1..=4),
        Err(Error::NonFinite { .. })
    ));
    let empty_dim: [[f64; 0]; 3] = [[], [], []];
    assert!(matches!(
        box_counting_dimension(&empty_dim, 1..=4),
        Err(Error::Unsupported(_))
    ));
}
