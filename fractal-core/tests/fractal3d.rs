//! The distance-estimator trait and the distance-estimated 3D fractals.
//!
//! Oracles: the membership test of each fractal stepped densely along rays (a distance
//! estimate must not carry a ray past the first inside sample), the 2D filled Julia sets of
//! fractal-core (the quaternion iteration restricted to `span{1, i}` is the complex one),
//! the exact distance to the Menger sponge where geometry gives it, brute-force distances to
//! the cubes and tetrahedra of the construction stages, the base-3 digit and corner-copy
//! definitions of the Menger sponge and the Sierpinski tetrahedron, and the real-axis
//! dynamics of the Mandelbulb. Every random input is drawn from a fixed seed.

// Exact comparisons are deliberate where the result is exact by construction (batch versus
// point evaluation, the early-out formula, mirror symmetry).

use fractal_core::{
    Complex32, Complex64, DistanceBound, DistanceEstimator, Error, EscapeTime, Estimate, FoldPlane,
    Julia, JuliaPower, Kifs, KifsShape, MAX_FOLD_PLANES, Mandelbox, Mandelbrot, Mandelbulb,
    Quaternion64, QuaternionJulia,
};
use glam::DQuat;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// A proptest configuration with a fixed seed, so that every run draws the same rays.
fn config(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// The point of the unit sphere with height `u ∈ [−1, 1]` and azimuth `phi` (uniform for
/// uniform `u` and `phi`).
fn on_sphere(u: f64, phi: f64) -> [f64; 3] {
    let s = (1.0 - u * u).max(0.0).sqrt();
    [s * phi.cos(), s * phi.sin(), u]
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// A ray: origin on the sphere of radius `r0`, aimed at a point of the ball of radius
/// `target` (so that most rays meet the fractal).
fn ray_strategy(r0: f64, target: f64) -> impl Strategy<Value = ([f64; 3], [f64; 3])> {
    (
        -1.0..1.0f64,
        0.0..std::f64::consts::TAU,
        -1.0..1.0f64,
        0.0..std::f64::consts::TAU,
        0.0..1.0f64,
    )
        .prop_map(move |(u0, p0, u1, p1, f)| {
            let o = scale(on_sphere(u0, p0), r0);
            let t = scale(on_sphere(u1, p1), target * f);
            let d = [t[0] - o[0], t[1] - o[1], t[2] - o[2]];
            (o, scale(d, 1.0 / norm(d)))
        })
}

/// Steps the ray `o + t·dir`, `t ∈ [0, len]`, densely (step `h`) with the membership test,
/// then marches it by the distance estimate from `t = 0`. Every march step taken before the
/// first inside sample `t_d` must satisfy `de ≤ kappa · (t_d − t)`: with `kappa = 1`, it
/// never lands past `t_d`. Returns `t_d` (None when the ray misses).
fn march_ray<D: DistanceEstimator<f64>>(
    d: &D,
    (o, dir): ([f64; 3], [f64; 3]),
    len: f64,
    h: f64,
    kappa: f64,
) -> Result<Option<f64>, TestCaseError> {
    let at = |t: f64| [o[0] + t * dir[0], o[1] + t * dir[1], o[2] + t * dir[2]];
    let steps = (len / h).ceil() as u32;
    let Some(td) = (0..=steps)
        .map(|i| f64::from(i) * h)
        .find(|&t| d.contains(at(t)))
    else {
        return Ok(None);
    };
    let mut t = 0.0;
    for _ in 0..20_000 {
        if t >= td {
            break;
        }
        let de = d.distance(at(t));
        // 1e-12: rounding of the estimate itself (|de| ≤ 10, f64).
        prop_assert!(
            de <= kappa * (td - t) + 1e-12,
            "a step of {de} from t = {t} passes the first inside sample at {td} (p = {:?})",
            at(t)
        );
        if de.is_nan() || de <= 1e-10 {
            break;
        }
        t += de;
    }
    Ok(Some(td))
}

// ---------------------------------------------------------------------------------------
// The trait: defaults and forwarding.
// ---------------------------------------------------------------------------------------

/// The unit ball, an exact signed distance with no orbit.
struct Ball;

impl DistanceEstimator<f64> for Ball {
    fn distance(&self, p: [f64; 3]) -> f64 {
        norm(p) - 1.0
    }
}

#[test]
fn default_methods_pair_up_to_the_shorter_slice() {
    let points = [[2.0, 0.0, 0.0], [0.0, 0.0, 0.5], [0.0, 3.0, 0.0]];
    let mut out = [f64::NAN; 5];
    assert_eq!(Ball.distance_batch(&points, &mut out), 3);
    assert_eq!(&out[..3], &[1.0, -0.5, 2.0]);
    assert!(
        out[3].is_nan() && out[4].is_nan(),
        "the rest is left untouched"
    );
    let mut short = [0.0; 2];
    assert_eq!(Ball.distance_batch(&points, &mut short), 2);
    assert_eq!(short, [1.0, -0.5]);
    // No orbit: iteration count 0, trap = distance; membership is `distance ≤ 0`.
    assert_eq!(
        Ball.estimate([2.0, 0.0, 0.0]),
        Estimate {
            distance: 1.0,
            iterations: 0,
            trap: 1.0
        }
    );
    assert!(Ball.contains([0.0, 0.5, 0.0]) && !Ball.contains([0.0, 1.5, 0.0]));
    assert_eq!(
        Ball.bound(),
        DistanceBound::Exterior,
        "the conservative default"
    );
    assert_eq!(Ball.bounding_radius(), None);
}

#[test]
fn references_and_boxes_forward_every_method() {
    let bulb = Mandelbulb::default();
    let boxed: Box<dyn DistanceEstimator<f64>> = Box::new(bulb);
    let by_ref = &bulb;
    let p = [0.3, -0.9, 0.4];
    assert_eq!(boxed.distance(p), bulb.distance(p));
    assert_eq!(
        by_ref.estimate(p),
        DistanceEstimator::<f64>::estimate(&bulb, p)
    );
    assert_eq!(
        boxed.contains(p),
        DistanceEstimator::<f64>::contains(&bulb, p)
    );
    assert_eq!(boxed.bound(), DistanceBound::Exterior);
    assert_eq!(
        boxed.bounding_radius(),
        DistanceEstimator::<f64>::bounding_radius(&bulb)
    );
    let objects: [Box<dyn DistanceEstimator<f64>>; 4] = [
        Box::new(QuaternionJulia::default()),
        Box::new(Mandelbox::default()),
        Box::new(Kifs::menger_sponge()),
        Box::new(Ball),
    ];
    let points = [[0.1, 0.2, 0.3], [5.0, 0.0, 0.0]];
    for o in &objects {
        let mut out = [0.0; 2];
        assert_eq!(o.distance_batch(&points, &mut out), 2);
        assert_eq!(out, [o.distance(points[0]), o.distance(points[1])]);
    }
    assert_eq!(
        DistanceEstimator::<f64>::bound(&Kifs::sierpinski_tetrahedron()),
        DistanceBound::Signed
    );
}

// ---------------------------------------------------------------------------------------
// (1) Marching by the estimate never passes the first inside sample.
// ---------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(160, 0x6b1f5))]

    /// Rigorous (1-Lipschitz) bound: no slack. Dense step 10⁻⁴ against features of
    /// 2/3⁵ ≈ 0.008 (Menger) and 2/2⁸ ≈ 0.008 (Sierpinski).
    #[test]
    fn kifs_marching_never_passes_the_surface(ray in ray_strategy(2.5, 1.2)) {
        march_ray(&Kifs::menger_sponge(), ray, 5.0, 1e-4, 1.0)?;
        march_ray(&Kifs::sierpinski_tetrahedron(), ray, 5.0, 1e-4, 1.0)?;
        // A general KIFS: tetrahedral folds, a rotation and a ball as the base shape.
        let twisted = Kifs::new(
            &[
                FoldPlane::new([1.0, 1.0, 0.0], 0.0).unwrap(),
                FoldPlane::new([1.0, 0.0, 1.0], 0.0).unwrap(),
                FoldPlane::new([0.0, 1.0, 1.0], 0.1).unwrap(),
            ],
            2.0,
            [1.0, 1.0, 1.0],
            KifsShape::Sphere { radius: 0.5 },
        )
        .unwrap()
        .with_rotation(DQuat::from_rotation_z(0.3))
        .unwrap();
        march_ray(&twisted, ray, 5.0, 1e-4, 1.0)?;
    }

    /// The level-set estimate (see `QuaternionJulia`): no overstep in 2000 calibration rays
    /// (worst ratio of the step to the distance to the first inside sample 0.72 for squares,
    /// 0.86 for cubes), so no slack here. Dense step 2·10⁻⁴.
    #[test]
    fn quaternion_julia_marching_never_passes_the_surface(ray in ray_strategy(2.1, 1.2)) {
        let j = QuaternionJulia::default();
        march_ray(&j, ray, 4.2, 2e-4, 1.0)?;
        march_ray(&j.with_power(JuliaPower::Cube), ray, 4.2, 2e-4, 1.0)?;
        march_ray(&j.with_slice(0.3).unwrap(), ray, 4.2, 2e-4, 1.0)?;
    }

    /// Scale 2: no overstep in 2000 calibration rays (worst ratio 0.66), no slack.
    /// Scale −1.5: the raw estimate overstepped by up to 1.03 in 2000 calibration rays (see
    /// `Mandelbox`); with the 0.9 safety factor for negative scales no slack is allowed.
    #[test]
    fn mandelbox_marching_never_passes_the_surface(
        ray in ray_strategy(11.0, 5.0),
        ray2 in ray_strategy(4.0, 2.5),
    ) {
        march_ray(&Mandelbox::default(), ray, 22.0, 1e-3, 1.0)?;
        let negative = Mandelbox::new(-1.5, 1.0, 0.5, 1.0).unwrap();
        march_ray(&negative, ray2, 8.0, 2e-4, 1.0)?;
    }
}

proptest! {
    #![proptest_config(config(80, 0xb01b))]

    /// With the strict derivative (the default): no overstep in 2000 calibration rays (worst ratio 0.98),
    /// no slack. With White and Nylander's derivative the estimate is known to overshoot
    /// near the z axis (see `Mandelbulb::with_strict_derivative`): in 2000 calibration rays
    /// 8 of 262 591 steps passed the first inside sample, by up to 8·10⁻⁴, the worst ratio
    /// being 6.05; 8 is allowed. Dense step 5·10⁻⁴ against the bulb's radius 1.1.
    #[test]
    fn mandelbulb_marching_never_passes_the_surface(ray in ray_strategy(1.5, 1.0)) {
        let bulb = Mandelbulb::default();
        march_ray(&bulb, ray, 3.0, 5e-4, 1.0)?;
        march_ray(&bulb.with_strict_derivative(false), ray, 3.0, 5e-4, 8.0)?;
    }
}

// ---------------------------------------------------------------------------------------
// (2) The complex slice of a quaternion Julia set is the 2D filled Julia set.
// ---------------------------------------------------------------------------------------

/// For `c ∈ span{1, i}` and `w = 0`, points `x + y i` of the slice `z = 0` stay in the
/// subalgebra `span{1, i} ≅ ℂ`, where `q² + c` and `q² q + c` are `z² + c` and `z³ + c` with
/// the same floating-point operations: membership must agree at every grid point, boundary
/// included, for both precisions.
#[test]
fn quaternion_julia_on_the_complex_plane_is_the_2d_julia_set() {
    let cs = [
        Complex64::new(-0.123, 0.745), // Douady's rabbit
        Complex64::new(-0.8, 0.156),
        Complex64::new(0.285, 0.01),
        Complex64::new(-1.0, 0.0), // the basilica
        Complex64::new(-0.45, 0.571),
    ];
    let n = 24;
    let mut inside = 0;
    for c in cs {
        let q = QuaternionJulia::new(Quaternion64::new(c.re, c.im, 0.0, 0.0))
            .unwrap()
            .with_iterations(n)
            .unwrap();
        let square = Mandelbrot::new()
            .julia(c)
            .unwrap()
            .with_max_iterations(n)
            .unwrap()
            .with_bailout(q.escape_radius())
            .unwrap();
        let cube = Julia::multibrot(3.0, c)
            .unwrap()
            .with_max_iterations(n)
            .unwrap()
            .with_bailout(q.escape_radius())
            .unwrap();
        let q3 = q.with_power(JuliaPower::Cube);
        assert_eq!(square.radius(), q.escape_radius());
        assert_eq!(cube.radius(), q3.escape_radius());
        for i in 0..=120 {
            for k in 0..=120 {
                let (x, y) = (-1.8 + 0.03 * f64::from(i), -1.8 + 0.03 * f64::from(k));
                let z = Complex64::new(x, y);
                let in2 = !EscapeTime::<f64>::escape(&square, z).escaped();
                assert_eq!(q.contains([x, y, 0.0]), in2, "c = {c}, z = {z}");
                inside += usize::from(in2);
                let in3 = !EscapeTime::<f64>::escape(&cube, z).escaped();
                assert_eq!(q3.contains([x, y, 0.0]), in3, "cube, c = {c}, z = {z}");
                let (x32, y32) = (x as f32, y as f32);
                let z32 = Complex32::new(x32, y32);
                let in32 = !EscapeTime::<f32>::escape(&square, z32).escaped();
                assert_eq!(q.contains([x32, y32, 0.0]), in32, "f32, c = {c}, z = {z}");
            }
        }
    }
    assert!(
        inside > 2000,
        "the grid must sample the sets, got {inside} inside points"
    );
}

// ---------------------------------------------------------------------------------------
// (3) The Menger sponge outside its cube: the exact distance.
// ---------------------------------------------------------------------------------------

/// The box distance from `p` to `[−1, 1]³`.
fn box_distance(p: [f64; 3]) -> f64 {
    norm(p.map(|x| (x.abs() - 1.0).max(0.0)))
}

/// Outside the cube, where the nearest point of the cube lies on an edge or a corner (at
/// least two coordinates beyond ±1), that point belongs to the sponge (edges are never
/// removed), so the distance is the box distance. Beyond a face inside the central hole
/// (`|u|, |v| < 1/3` on the face), the nearest point of the sponge is on the hole's rim (the
/// sponge's projection on the face is the Sierpinski carpet, and every other point is
/// deeper): the distance is `√(h² + (1/3 − max(|u|, |v|))²)` at height `h` above the face.
/// The KIFS estimate must equal these (1e-12: about 40 ulps at |p| ≤ 3).
#[test]
fn menger_sponge_outside_the_cube_is_the_exact_distance() {
    let sponge = Kifs::menger_sponge();
    let mut rng = Pcg64Mcg::seed_from_u64(3);
    let (mut edges, mut holes) = (0, 0);
    while edges < 400 || holes < 400 {
        let p: [f64; 3] = [
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
        ];
        let beyond = p.iter().filter(|x| x.abs() > 1.0).count();
        if beyond >= 2 {
            let d = sponge.distance(p);
            assert!(
                (d - box_distance(p)).abs() < 1e-12,
                "{p:?}: {d} vs {}",
                box_distance(p)
            );
            edges += 1;
        }
        // Put the point above the central hole of a face: one coordinate beyond 1, the
        // other two within 1/3.
        let axis = rng.random_range(0..3usize);
        let mut q = p.map(|x| x / 9.0);
        q[axis] = p[axis].signum() * (1.0 + p[axis].abs() / 1.5);
        let h = q[axis].abs() - 1.0;
        let lateral = (0..3)
            .filter(|&i| i != axis)
            .map(|i| q[i].abs())
            .fold(0.0, f64::max);
        let exact = h.hypot(1.0 / 3.0 - lateral);
        let d = sponge.distance(q);
        assert!((d - exact).abs() < 1e-12, "{q:?}: {d} vs {exact}");
        holes += 1;
    }
    // Far outside: the estimate is still close to the exact box distance.
    let far = [20.0, 20.0, 0.0];
    assert!((sponge.distance(far) - box_distance(far)).abs() < 1e-3 * box_distance(far));
}

// ---------------------------------------------------------------------------------------
// (4) Against brute force and the definitions.
// ---------------------------------------------------------------------------------------

/// The centres of the `20^n` cubes (half side `3^-n`) of the `n`-th Menger stage.
fn menger_cubes(n: u32) -> Vec<[f64; 3]> {
    let mut cubes = vec![[0.0; 3]];
    let mut h = 1.0;
    for _ in 0..n {
        h /= 3.0;
        let mut next = Vec::new();
        for c in &cubes {
            for a in -1..=1i32 {
                for b in -1..=1i32 {
                    for e in -1..=1i32 {
                        if [a, b, e].iter().filter(|&&x| x == 0).count() <= 1 {
                            let o = [f64::from(a), f64::from(b), f64::from(e)];
                            next.push([
                                c[0] + 2.0 * h * o[0],
                                c[1] + 2.0 * h * o[1],
                                c[2] + 2.0 * h * o[2],
                            ]);
                        }
                    }
                }
            }
        }
        cubes = next;
    }
    cubes
}

/// Base-3 digits: `p` is in the `n`-th Menger stage when it lies in `[−1, 1]³` and at no
/// level two of its coordinates fall in the middle third.
fn in_menger_stage(p: [f64; 3], n: u32) -> bool {
    let mut u = p.map(|x| (x + 1.0) / 2.0);
    if u.iter().any(|x| !(0.0..=1.0).contains(x)) {
        return false;
    }
    for _ in 0..n {
        let mut middles = 0;
        for x in &mut u {
            let d = (*x * 3.0).floor().min(2.0);
            middles += usize::from(d == 1.0);
            *x = *x * 3.0 - d;
        }
        if middles >= 2 {
            return false;
        }
    }
    true
}

const TETRA: [[f64; 3]; 4] = [
    [1.0, 1.0, 1.0],
    [1.0, -1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
];

/// The `n`-th Sierpinski stage by its definition: `p` is in the tetrahedron and, for
/// `n > 0`, `2p − v` is in stage `n − 1` for one of the corners `v` (the corner copy at `v` is
/// `(T + v)/2`).
fn in_sierpinski_stage(p: [f64; 3], n: u32) -> bool {
    let [x, y, z] = p;
    let in_t = [x + y - z, x - y + z, -x + y + z, -x - y - z]
        .iter()
        .all(|&f| f <= 1.0);
    if !in_t {
        return false;
    }
    n == 0
        || TETRA
            .iter()
            .any(|v| in_sierpinski_stage([2.0 * x - v[0], 2.0 * y - v[1], 2.0 * z - v[2]], n - 1))
}

/// The vertices of the `4^n` tetrahedra of the `n`-th Sierpinski stage: points of the set.
fn sierpinski_vertices(n: u32) -> Vec<[f64; 3]> {
    let mut copies: Vec<([f64; 3], f64)> = vec![([0.0; 3], 1.0)];
    for _ in 0..n {
        copies = copies
            .iter()
            .flat_map(|&(c, s)| {
                TETRA.map(|v| {
                    (
                        [
                            c[0] + s * v[0] / 2.0,
                            c[1] + s * v[1] / 2.0,
                            c[2] + s * v[2] / 2.0,
                        ],
                        s / 2.0,
                    )
                })
            })
            .collect();
    }
    copies
        .iter()
        .flat_map(|&(c, s)| TETRA.map(|v| [c[0] + s * v[0], c[1] + s * v[1], c[2] + s * v[2]]))
        .collect()
}

#[test]
fn kifs_membership_is_the_definition_of_the_stages() {
    let mut rng = Pcg64Mcg::seed_from_u64(4);
    let menger = Kifs::menger_sponge();
    let sierpinski = Kifs::sierpinski_tetrahedron();
    let sierpinski3 = sierpinski.with_iterations(3).unwrap();
    let (mut in_m, mut in_s, mut in_s3) = (0, 0, 0);
    for _ in 0..20_000 {
        let p: [f64; 3] = [
            rng.random_range(-1.1..1.1),
            rng.random_range(-1.1..1.1),
            rng.random_range(-1.1..1.1),
        ];
        let m = in_menger_stage(p, Kifs::MENGER_ITERATIONS);
        assert_eq!(menger.contains(p), m, "Menger at {p:?}");
        let s = in_sierpinski_stage(p, Kifs::SIERPINSKI_ITERATIONS);
        assert_eq!(sierpinski.contains(p), s, "Sierpinski at {p:?}");
        let s3 = in_sierpinski_stage(p, 3);
        assert_eq!(sierpinski3.contains(p), s3, "Sierpinski stage 3 at {p:?}");
        in_m += usize::from(m);
        in_s += usize::from(s);
        in_s3 += usize::from(s3);
    }
    // (20/27)^5 ≈ 22 % of the cube, and (1/2)^8 and (1/2)^3 of the tetrahedron (1/3 of the
    // cube, 1/4 of the sampled box): points of both kinds (measured 3320, 29 and 594).
    assert!(
        in_m > 2000 && in_s > 5 && in_s3 > 500,
        "{in_m} Menger, {in_s} and {in_s3} Sierpinski points inside"
    );
}

#[test]
fn kifs_estimates_are_lower_bounds_of_brute_force_distances() {
    let mut rng = Pcg64Mcg::seed_from_u64(5);
    // Menger stage 2: the exact distance to the union of its 400 cubes.
    let menger = Kifs::menger_sponge().with_iterations(2).unwrap();
    let cubes = menger_cubes(2);
    assert_eq!(cubes.len(), 400);
    let h = 1.0 / 9.0;
    let (mut equal, mut outside) = (0, 0);
    for _ in 0..2000 {
        let p: [f64; 3] = [
            rng.random_range(-1.5..1.5),
            rng.random_range(-1.5..1.5),
            rng.random_range(-1.5..1.5),
        ];
        let exact = cubes
            .iter()
            .map(|c| norm([0, 1, 2].map(|i| ((p[i] - c[i]).abs() - h).max(0.0))))
            .fold(f64::INFINITY, f64::min);
        let d = menger.distance(p);
        assert_eq!(d <= 0.0, exact == 0.0, "sign at {p:?}: {d} vs {exact}");
        if exact > 0.0 {
            // 1e-12: rounding of both (|p| ≤ 3).
            assert!(d <= exact + 1e-12, "{p:?}: estimate {d} > distance {exact}");
            outside += 1;
            equal += usize::from(d > exact - 1e-12);
        }
    }
    // A lower bound need not be exact; this one was exact at every sampled point outside
    // (observed, not a theorem: a change that loses it is worth noticing).
    assert!(outside > 1000);
    assert_eq!(equal, outside, "{equal} of {outside} estimates exact");
    // Sierpinski stage 3: the vertices of its 64 tetrahedra are points of the set, so the
    // distance, and the estimate, are at most the distance to the nearest vertex.
    let sierpinski = Kifs::sierpinski_tetrahedron().with_iterations(3).unwrap();
    let vertices = sierpinski_vertices(3);
    for _ in 0..2000 {
        let p: [f64; 3] = [
            rng.random_range(-1.5..1.5),
            rng.random_range(-1.5..1.5),
            rng.random_range(-1.5..1.5),
        ];
        let nearest = vertices
            .iter()
            .map(|v| norm([p[0] - v[0], p[1] - v[1], p[2] - v[2]]))
            .fold(f64::INFINITY, f64::min);
        assert!(sierpinski.distance(p) <= nearest + 1e-12, "{p:?}");
    }
}

/// On the `z` axis the triplex power of an even `n` is the real map `t ↦ |t|ⁿ` (θ = 0 or π,
/// cos nθ = 1), so the Mandelbulb meets the axis where `t ↦ tⁿ + c` stays bounded: from
/// `−2^{1/(n−1)}` (where `c, cⁿ + c = −c` lands on the repelling fixed point) to
/// `(n−1)/n · n^{−1/(n−1)}` (where `tⁿ + c = t` has a double root). For `n = 8`: −1.1041 and
/// 0.6498. Points of the axis inside are inside for any iteration count; beyond the ends
/// they escape, and the estimate is at most the distance to the end (a point of the set).
#[test]
fn mandelbulb_meets_the_z_axis_where_the_real_map_stays_bounded() {
    let n: f64 = 8.0;
    let top = (n - 1.0) / n * n.powf(-1.0 / (n - 1.0));
    let bottom = -(2f64.powf(1.0 / (n - 1.0)));
    let bulb = Mandelbulb::default().with_iterations(200).unwrap();
    for i in 1..100 {
        let t = bottom + (top - bottom) * f64::from(i) / 100.0;
        assert!(bulb.contains([0.0, 0.0, t]), "t = {t}");
    }
    for i in 1..=50 {
        let gap = 0.005 * f64::from(i);
        for (t, end) in [(top + gap, top), (bottom - gap, bottom)] {
            let p = [0.0, 0.0, t];
            assert!(!bulb.contains(p), "t = {t}");
            let d = bulb.distance(p);
            assert!(d > 0.0 && d <= (t - end).abs(), "t = {t}: {d}");
        }
    }
    // The proven bounding radius approaches 2^{1/7} = −bottom from above.
    let rho: f64 = bulb.bounding_radius().unwrap();
    assert!(rho >= -bottom && rho < -bottom * (1.0 + 1e-4), "{rho}");
}

/// For `q² + c` the bounding radius tends to the root `(1 + √(1 + 4|c|))/2` of
/// `x² − x = |c|`; for `q³ + c` to the root of `x³ − x = |c|` (`|q| > ρ∞` escapes).
#[test]
fn quaternion_julia_bounding_radius_tends_to_the_escape_root() {
    let j = QuaternionJulia::default().with_iterations(200).unwrap();
    let c = QuaternionJulia::DEFAULT_C.norm();
    let root2 = (1.0 + (1.0 + 4.0 * c).sqrt()) / 2.0;
    let rho: f64 = j.bounding_radius().unwrap();
    // The rounding margin is 2^-16 relative.
    assert!(
        rho >= root2 && rho < root2 * (1.0 + 2e-5),
        "{rho} vs {root2}"
    );
    let rho3: f64 = j.with_power(JuliaPower::Cube).bounding_radius().unwrap();
    let excess = rho3.powi(3) - rho3 - c;
    assert!(
        (0.0..1e-4).contains(&excess),
        "{rho3}: x³ − x − |c| = {excess}"
    );
}

proptest! {
    #![proptest_config(config(64, 0x5eed))]

    /// Every point beyond the proven bounding radius escapes, also for small iteration
    /// counts (where the radius is far from the limit) and for the early-out estimate.
    #[test]
    fn points_beyond_the_bounding_radius_are_outside(
        u in -1.0..1.0f64,
        phi in 0.0..std::f64::consts::TAU,
        excess in 0.0..2.0f64,
        n in 1u32..6,
    ) {
        let fractals: [Box<dyn DistanceEstimator<f64>>; 6] = [
            Box::new(QuaternionJulia::default().with_iterations(n).unwrap()),
            Box::new(QuaternionJulia::default().with_power(JuliaPower::Cube)
                .with_iterations(n).unwrap()),
            Box::new(Mandelbulb::default().with_iterations(n).unwrap()),
            Box::new(Mandelbulb::new(3.0).unwrap().with_iterations(n).unwrap()),
            Box::new(Mandelbox::default().with_iterations(n).unwrap()),
            Box::new(Mandelbox::new(-1.5, 1.0, 0.5, 1.0).unwrap().with_iterations(n).unwrap()),
        ];
        for f in &fractals {
            let rho = f.bounding_radius().unwrap();
            let p = scale(on_sphere(u, phi), rho * (1.0 + 1e-9) + excess);
            prop_assert!(!f.contains(p), "{p:?} beyond {rho}");
            prop_assert!(f.distance(p) >= norm(p) - rho - 1e-12);
        }
    }
}

// ---------------------------------------------------------------------------------------
// (5) Bad input.
// ---------------------------------------------------------------------------------------

fn is_non_finite<T>(r: &Result<T, Error>) -> bool {
    matches!(r, Err(Error::NonFinite { .. }))
}

fn is_out_of_range<T>(r: &Result<T, Error>) -> bool {
    matches!(r, Err(Error::OutOfRange { .. }))
}

#[test]
fn quaternion_julia_rejects_bad_parameters() {
    let j = QuaternionJulia::default();
    assert!(is_non_finite(&QuaternionJulia::new(Quaternion64::new(
        0.0,
        f64::NAN,
        0.0,
        0.0
    ))));
    assert!(is_non_finite(&QuaternionJulia::new(Quaternion64::new(
        f64::INFINITY,
        0.0,
        0.0,
        0.0
    ))));
    assert!(is_non_finite(&j.with_slice(f64::NEG_INFINITY)));
    assert!(is_non_finite(&j.with_escape_radius(f64::NAN)));
    assert!(is_out_of_range(&j.with_escape_radius(0.0)));
    assert!(is_out_of_range(&j.with_escape_radius(-4.0)));
    assert!(is_out_of_range(&j.with_escape_radius(1e6)));
    assert!(is_out_of_range(&j.with_iterations(0)));
    // Documented clamps: small radii are raised, huge iteration counts limited.
    assert_eq!(j.with_escape_radius(0.5).unwrap().escape_radius(), 2.0);
    assert_eq!(
        j.with_iterations(u32::MAX).unwrap().iterations(),
        fractal_core::MAX_ITERATIONS_LIMIT
    );
}

#[test]
fn mandelbulb_rejects_bad_parameters() {
    assert!(is_non_finite(&Mandelbulb::new(f64::NAN)));
    assert!(
        is_out_of_range(&Mandelbulb::new(1.0)),
        "power 1: no fractal"
    );
    assert!(is_out_of_range(&Mandelbulb::new(0.5)));
    assert!(is_out_of_range(&Mandelbulb::new(-8.0)));
    assert!(is_out_of_range(&Mandelbulb::new(65.0)));
    let b = Mandelbulb::default();
    assert!(is_out_of_range(&b.with_iterations(0)));
    assert!(is_non_finite(&b.with_bailout(f64::INFINITY)));
    assert!(is_out_of_range(&b.with_bailout(0.0)));
    // Raised to 2^{1/(n−1)} + ¼ (for n = 2: 2.25).
    assert_eq!(
        Mandelbulb::new(2.0)
            .unwrap()
            .with_bailout(1.0)
            .unwrap()
            .bailout(),
        2.25
    );
}

#[test]
fn mandelbox_rejects_bad_parameters() {
    assert!(
        is_out_of_range(&Mandelbox::new(1.0, 1.0, 0.5, 1.0)),
        "|s| = 1"
    );
    assert!(
        is_out_of_range(&Mandelbox::new(-1.0, 1.0, 0.5, 1.0)),
        "|s| = 1"
    );
    assert!(
        is_out_of_range(&Mandelbox::new(0.5, 1.0, 0.5, 1.0)),
        "contracting"
    );
    assert!(is_out_of_range(&Mandelbox::new(100.0, 1.0, 0.5, 1.0)));
    assert!(is_non_finite(&Mandelbox::new(f64::NAN, 1.0, 0.5, 1.0)));
    assert!(is_non_finite(&Mandelbox::new(2.0, f64::INFINITY, 0.5, 1.0)));
    assert!(is_non_finite(&Mandelbox::new(2.0, 1.0, f64::NAN, 1.0)));
    assert!(is_non_finite(&Mandelbox::new(2.0, 1.0, 0.5, f64::NAN)));
    assert!(is_out_of_range(&Mandelbox::new(2.0, 0.0, 0.5, 1.0)));
    assert!(is_out_of_range(&Mandelbox::new(2.0, 1.0, 0.0, 1.0)));
    assert!(
        is_out_of_range(&Mandelbox::new(2.0, 1.0, 1.5, 1.0)),
        "r_min > r_fix"
    );
    assert!(is_out_of_range(&Mandelbox::new(2.0, 1.0, 0.5, -1.0)));
    let m = Mandelbox::default();
    assert!(is_out_of_range(&m.with_iterations(0)));
    assert!(is_non_finite(&m.with_bailout(f64::NAN)));
    assert!(is_out_of_range(&m.with_bailout(-1.0)));
}

#[test]
fn kifs_rejects_bad_parameters() {
    let plane = FoldPlane::new([1.0, 0.0, 0.0], 0.0).unwrap();
    let cube = KifsShape::Cube { half_size: 1.0 };
    let ok = |s: f64| Kifs::new(&[plane], s, [1.0, 1.0, 1.0], cube);
    assert!(ok(2.0).is_ok());
    assert!(is_out_of_range(&ok(1.0)), "scale 1 does not contract");
    assert!(is_out_of_range(&ok(0.5)));
    assert!(is_out_of_range(&ok(-3.0)));
    assert!(is_out_of_range(&ok(1000.0)));
    assert!(is_non_finite(&ok(f64::NAN)));
    assert!(matches!(
        Kifs::new(&[plane; MAX_FOLD_PLANES + 1], 2.0, [0.0; 3], cube),
        Err(Error::InvalidSize { .. })
    ));
    assert!(Kifs::new(&[plane; MAX_FOLD_PLANES], 2.0, [0.0; 3], cube).is_ok());
    assert!(Kifs::new(&[], 2.0, [0.0; 3], cube).is_ok());
    assert!(is_non_finite(&Kifs::new(
        &[plane],
        2.0,
        [f64::NAN, 0.0, 0.0],
        cube
    )));
    assert!(is_out_of_range(&FoldPlane::new([0.0, 0.0, 0.0], 0.0)));
    assert!(is_out_of_range(&FoldPlane::new([1e200, 1e200, 0.0], 0.0)));
    assert!(is_non_finite(&FoldPlane::new([f64::NAN, 1.0, 0.0], 0.0)));
    assert!(is_non_finite(&FoldPlane::new(
        [1.0, 1.0, 0.0],
        f64::INFINITY
    )));
    for shape in [
        KifsShape::Cube { half_size: 0.0 },
        KifsShape::Tetrahedron { half_size: -1.0 },
        KifsShape::Sphere { radius: -0.1 },
    ] {
        assert!(is_out_of_range(&Kifs::new(&[plane], 2.0, [0.0; 3], shape)));
    }
    assert!(is_non_finite(&Kifs::new(
        &[plane],
        2.0,
        [0.0; 3],
        KifsShape::Sphere { radius: f64::NAN }
    )));
    let m = Kifs::menger_sponge();
    assert!(is_out_of_range(&m.with_iterations(0)));
    assert!(is_out_of_range(
        &m.with_rotation(DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0))
    ));
    assert!(is_non_finite(&m.with_rotation(DQuat::from_xyzw(
        f64::NAN,
        0.0,
        0.0,
        1.0
    ))));
    // A rotation is normalised.
    let r = m
        .with_rotation(DQuat::from_xyzw(0.0, 0.0, 2.0, 2.0))
        .unwrap()
        .rotation();
    assert!((r.length() - 1.0).abs() < 1e-15);
}

/// Non-finite points give NaN (or +∞ for an infinite point) and are never inside; nothing
/// panics.
#[test]
fn non_finite_points_give_non_finite_estimates() {
    let fractals: [Box<dyn DistanceEstimator<f64>>; 5] = [
        Box::new(QuaternionJulia::default()),
        Box::new(Mandelbulb::default()),
        Box::new(Mandelbox::default()),
        Box::new(Kifs::menger_sponge()),
        Box::new(Kifs::sierpinski_tetrahedron()),
    ];
    for f in &fractals {
        for p in [
            [f64::NAN, 0.0, 0.0],
            [0.0, f64::INFINITY, 0.0],
            [0.0, 0.0, f64::NEG_INFINITY],
        ] {
            let d = f.distance(p);
            assert!(!d.is_finite() && d != f64::NEG_INFINITY, "{p:?}: {d}");
            assert!(!f.contains(p));
        }
    }
}

// ---------------------------------------------------------------------------------------
// (6) f32 against f64; batch against point.
// ---------------------------------------------------------------------------------------

fn all_fractals() -> Vec<(&'static str, Both)> {
    vec![
        ("julia", Both::new(QuaternionJulia::default())),
        (
            "julia cube",
            Both::new(QuaternionJulia::default().with_power(JuliaPower::Cube)),
        ),
        ("mandelbulb", Both::new(Mandelbulb::default())),
        (
            "mandelbulb strict",
            Both::new(Mandelbulb::default().with_strict_derivative(true)),
        ),
        ("mandelbox", Both::new(Mandelbox::default())),
        (
            "mandelbox -1.5",
            Both::new(Mandelbox::new(-1.5, 1.0, 0.5, 1.0).unwrap()),
        ),
        ("menger", Both::new(Kifs::menger_sponge())),
        ("sierpinski", Both::new(Kifs::sierpinski_tetrahedron())),
    ]
}

/// A fractal in both precisions.
struct Both {
    f64: Box<dyn DistanceEstimator<f64>>,
    f32: Box<dyn DistanceEstimator<f32>>,
    extent: f64,
}

impl Both {
    fn new<D: DistanceEstimator<f64> + DistanceEstimator<f32> + Copy + 'static>(d: D) -> Self {
        let extent = DistanceEstimator::<f64>::bounding_radius(&d).unwrap();
        Self {
            f64: Box::new(d),
            f32: Box::new(d),
            extent,
        }
    }
}

/// Away from the surface (estimate ≥ 0.02 in f64) the f32 estimate matches to f32
/// precision: the tolerance 2⁻¹⁴ ≈ 6·10⁻⁵ relative allows the unit roundoff 6·10⁻⁸ to grow by
/// a factor 1000 through the iterations (escaping orbits there take few steps, and each
/// step's condition number is at most about the degree). Measured worst: 1.2·10⁻⁶ (Julia)
/// to 8·10⁻⁶ (Mandelbulb). Points are drawn in the cube of half side `ρ` (the bounding
/// radius), most of them inside the early-out sphere.
#[test]
fn f32_agrees_with_f64_away_from_the_surface() {
    let mut rng = Pcg64Mcg::seed_from_u64(6);
    for (name, both) in all_fractals() {
        let e = both.extent;
        let mut compared = 0;
        let mut worst = 0.0f64;
        for _ in 0..4000 {
            let p: [f64; 3] = [
                rng.random_range(-e..e),
                rng.random_range(-e..e),
                rng.random_range(-e..e),
            ];
            let p32 = p.map(|x| x as f32);
            let p = p32.map(f64::from); // the same point in both precisions
            let d64 = both.f64.distance(p);
            if d64 < 0.02 {
                continue;
            }
            let d32 = f64::from(both.f32.distance(p32));
            let rel = (d32 - d64).abs() / d64;
            worst = worst.max(rel);
            compared += 1;
        }
        assert!(
            compared > 500,
            "{name}: only {compared} points away from the surface"
        );
        assert!(
            worst < 1.0 / 16384.0,
            "{name}: worst relative difference {worst:e}"
        );
    }
}

#[test]
fn batch_is_point_evaluation_bit_for_bit() {
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    for (name, both) in all_fractals() {
        let e = both.extent;
        let points: Vec<[f64; 3]> = (0..300)
            .map(|_| {
                [
                    rng.random_range(-e..e),
                    rng.random_range(-e..e),
                    rng.random_range(-e..e),
                ]
            })
            .collect();
        let mut out = vec![0.0; points.len() + 3];
        assert_eq!(both.f64.distance_batch(&points, &mut out), points.len());
        for (p, d) in points.iter().zip(&out) {
            assert_eq!(both.f64.distance(*p).to_bits(), d.to_bits(), "{name} {p:?}");
            assert_eq!(both.f64.estimate(*p).distance.to_bits(), d.to_bits());
        }
        assert_eq!(&out[points.len()..], &[0.0; 3]);
        let points32: Vec<[f32; 3]> = points.iter().map(|p| p.map(|x| x as f32)).collect();
        let mut out32 = vec![0.0f32; points.len() - 1];
        assert_eq!(
            both.f32.distance_batch(&points32, &mut out32),
            points.len() - 1
        );
        for (p, d) in points32.iter().zip(&out32) {
            assert_eq!(
                both.f32.distance(*p).to_bits(),
                d.to_bits(),
                "{name} f32 {p:?}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// Colouring data and symmetries.
// ---------------------------------------------------------------------------------------

#[test]
fn estimates_report_iterations_and_traps() {
    let j = QuaternionJulia::default();
    // Far away: the early out, no iteration, trap |p|.
    let far: Estimate<f64> = j.estimate([3.0, 4.0, 0.0]);
    assert_eq!(far.iterations, 0);
    assert_eq!(far.trap, 5.0);
    assert_eq!(
        far.distance,
        5.0 - DistanceEstimator::<f64>::bounding_radius(&j).unwrap()
    );
    // Inside: the full count, distance 0, trap at most |p| (p is the first iterate).
    let inside: Estimate<f64> = j.estimate([0.0, 0.0, 0.0]);
    assert_eq!((inside.iterations, inside.distance), (j.iterations(), 0.0));
    assert!(inside.trap <= 0.0 + 1e-300);
    let bulb = Mandelbulb::default();
    let e: Estimate<f64> = bulb.estimate([0.0, 0.0, 0.7]);
    // On the axis t ↦ t⁸ + 0.7 from 0.7: 0.758, 0.809, 0.883, 1.07, 2.42 > 2 at step 5; the
    // trap is the start 0.7 (the orbit increases).
    assert_eq!(e.iterations, 5);
    assert!((e.trap - 0.7).abs() < 1e-15);
    let menger: Estimate<f64> = Kifs::menger_sponge().estimate([0.5, 0.5, 0.5]);
    assert_eq!(menger.iterations, Kifs::MENGER_ITERATIONS);
    assert!(menger.trap <= 0.5f64.hypot(0.5).hypot(0.5));
}

/// The box fold, the sphere fold and `s z + p` commute with a change of sign of one
/// coordinate, exactly in floating point: the Mandelbox estimate is mirror symmetric bit
/// for bit. The Menger sponge's folds start with `|x|, |y|, |z|`, so it is too.
#[test]
fn mirror_symmetries_hold_exactly() {
    let mut rng = Pcg64Mcg::seed_from_u64(8);
    let mbox = Mandelbox::default();
    let sponge = Kifs::menger_sponge();
    for _ in 0..2000 {
        let p: [f64; 3] = [
            rng.random_range(-7.0..7.0),
            rng.random_range(-7.0..7.0),
            rng.random_range(-7.0..7.0),
        ];
        let axis = rng.random_range(0..3usize);
        let mut m = p;
        m[axis] = -m[axis];
        assert_eq!(
            mbox.distance(p).to_bits(),
            mbox.distance(m).to_bits(),
            "{p:?}"
        );
        let (ps, ms) = (p.map(|x| x / 5.0), m.map(|x| x / 5.0));
        assert_eq!(sponge.distance(ps).to_bits(), sponge.distance(ms).to_bits());
    }
}

/// A slice `w` beyond the bounding radius cuts nothing: no point is inside and every
/// estimate is at least `|w| − ρ`.
#[test]
fn quaternion_julia_slices_beyond_the_set_are_empty() {
    let j = QuaternionJulia::default();
    let rho: f64 = j.bounding_radius().unwrap();
    let far = j.with_slice(rho + 0.1).unwrap();
    let mut rng = Pcg64Mcg::seed_from_u64(9);
    for _ in 0..500 {
        let p: [f64; 3] = [
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
        ];
        assert!(!far.contains(p));
        assert!(far.distance(p) >= 0.1 - 1e-12);
    }
}
