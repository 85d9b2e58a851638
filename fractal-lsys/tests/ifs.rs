//! Iterated function systems: presets against their published coefficients and known
//! dimensions, the chaos game, renders, the deterministic algorithm, the collage theorem,
//! determinism across thread counts, and every kind of bad input.

use std::ops::RangeInclusive;

use fractal_core::{Complex64, ToneMap, Viewport, box_counting_dimension};
use fractal_lsys::{
    CHAOS_CHUNK, ChaosSettings, Error, Ifs2, Ifs3, MAX_BITMAP_ITERATIONS, MAX_CHAOS_POINTS,
    MAX_COLLAGE_POINTS, MAX_MAPS, MAX_RENDER_POINTS, MAX_TRANSIENT, Preset2, Preset3,
    collage_distance, collage_distance_3d, hausdorff_distance, hausdorff_distance_3d, map_colours,
};
use glam::{Affine2, Affine3A, DAffine2, DAffine3, DMat2, DQuat, DVec2, DVec3, Vec2, Vec3};

fn p2(v: &[DVec2]) -> Vec<[f64; 2]> {
    v.iter().map(|p| [p.x, p.y]).collect()
}

fn p3(v: &[DVec3]) -> Vec<[f64; 3]> {
    v.iter().map(|p| [p.x, p.y, p.z]).collect()
}

/// σ₁ of a 2 × 2 matrix from the eigenvalues of `AᵀA`: `λ = (T + √(T² − 4D²)) / 2` with
/// `T = ‖A‖²_F` and `D = det A` (a formula independent of the crate's).
fn sigma_max(m: DMat2) -> f64 {
    let t = m.x_axis.length_squared() + m.y_axis.length_squared();
    let d = m.determinant();
    ((t + (t * t - 4.0 * d * d).max(0.0).sqrt()) / 2.0).sqrt()
}

fn view(cx: f64, cy: f64, scale: f64, w: u32, h: u32) -> Viewport {
    Viewport::new(Complex64::new(cx, cy), scale, w, h).expect("valid view")
}

/// Asserts that the box-counting dimension of `points` fitted over `levels` is within
/// `tolerance` of `want`.
fn assert_dimension<const N: usize>(
    points: &[[f64; N]],
    levels: RangeInclusive<u32>,
    want: f64,
    tolerance: f64,
) {
    let d = box_counting_dimension(points, levels).expect("count");
    assert!(
        (d.dimension - want).abs() < tolerance,
        "{} vs {want}",
        d.dimension
    );
}

/// Asserts that every point lies in the ball `(centre, radius)` (up to rounding), for the
/// system called `name`.
fn assert_in_ball<P: Copy>(
    name: &str,
    (centre, radius): (P, f64),
    points: &[P],
    distance: impl Fn(P, P) -> f64,
) {
    assert!(
        points
            .iter()
            .all(|&q| distance(q, centre) <= radius * (1.0 + 1e-12)),
        "{name}"
    );
}

// ---------------------------------------------------------------------------------------
// Presets and contraction factors

#[test]
fn presets_are_valid_systems() {
    for p in Preset2::ALL {
        let ifs = p.ifs();
        let again = Ifs2::new(ifs.maps().to_vec())
            .and_then(|s| s.with_probabilities(ifs.probabilities().to_vec()));
        assert_eq!(again.as_ref(), Ok(&ifs), "{}", p.name());
    }
    for p in Preset3::ALL {
        let ifs = p.ifs();
        let again = Ifs3::new(ifs.maps().to_vec())
            .and_then(|s| s.with_probabilities(ifs.probabilities().to_vec()));
        assert_eq!(again.as_ref(), Ok(&ifs), "{}", p.name());
    }
    assert_eq!(Preset2::from_name("no such preset"), None);
    assert_eq!(Preset3::from_name("fern"), None);
}

#[test]
fn the_fern_has_barnsleys_coefficients() {
    // (x, y) ↦ (a x + b y + e, c x + d y + f), Wikipedia's table of Barnsley's fern.
    let table = [
        [0.0, 0.0, 0.0, 0.16, 0.0, 0.0],
        [0.85, 0.04, -0.04, 0.85, 0.0, 1.60],
        [0.20, -0.26, 0.23, 0.22, 0.0, 1.60],
        [-0.15, 0.28, 0.26, 0.24, 0.0, 0.44],
    ];
    let fern = Preset2::Fern.ifs();
    assert_eq!(fern.probabilities(), &[0.01, 0.85, 0.07, 0.07]);
    for (m, [a, b, c, d, e, f]) in fern.maps().iter().zip(table) {
        // Apply to the basis and the origin, compare with the formula.
        let at = |x: f64, y: f64| m.transform_point2(DVec2::new(x, y));
        assert_eq!(at(0.0, 0.0), DVec2::new(e, f));
        assert_eq!(at(1.0, 0.0), DVec2::new(a + e, c + f));
        assert_eq!(at(0.0, 1.0), DVec2::new(b + e, d + f));
    }
    assert_eq!(
        Ifs2::from_coefficients(&table).map(|s| s.maps().to_vec()),
        Ok(fern.maps().to_vec())
    );
}

#[test]
fn contraction_factors_are_the_known_scales() {
    let close = |got: Vec<f64>, want: f64, n: usize, name: &str| {
        assert_eq!(got.len(), n, "{name}");
        for g in got {
            assert!((g - want).abs() < 1e-14, "{name}: {g} vs {want}");
        }
    };
    let r2 = std::f64::consts::FRAC_1_SQRT_2;
    let third = 1.0 / 3.0;
    for (p, want, n) in [
        (Preset2::SierpinskiTriangle, 0.5, 3),
        (Preset2::SierpinskiCarpet, third, 8),
        (Preset2::KochCurve, third, 4),
        (Preset2::HeighwayDragon, r2, 2),
        (Preset2::LevyC, r2, 2),
    ] {
        close(p.ifs().contraction_factors(), want, n, p.name());
    }
    for (p, want, n) in [
        (Preset3::SierpinskiTetrahedron, 0.5, 4),
        (Preset3::MengerSponge, third, 20),
    ] {
        close(p.ifs().contraction_factors(), want, n, p.name());
    }
    // The fern: the stem map is diag(0, 0.16); the leaflet map 0.85 I + 0.04 J is a
    // rotation-dilation by √(0.85² + 0.04²); the other two from the eigenvalues of AᵀA.
    for ifs in [Preset2::Fern.ifs(), Preset2::MapleLeaf.ifs()] {
        for (m, f) in ifs.maps().iter().zip(ifs.contraction_factors()) {
            assert!((f - sigma_max(m.matrix2)).abs() < 1e-14, "{f}");
        }
    }
    let fern = Preset2::Fern.ifs().contraction_factors();
    assert!((fern[0] - 0.16).abs() < 1e-15);
    assert!((fern[1] - (0.85f64 * 0.85 + 0.04 * 0.04).sqrt()).abs() < 1e-15);
    assert!((Preset2::Fern.ifs().contraction() - fern[1]).abs() < 1e-15);
}

#[test]
fn three_d_factors_match_rotated_scalings() {
    // σ₁ of r·R is r for a rotation R; of a diagonal map its largest entry.
    let q = DQuat::from_euler(glam::EulerRot::ZYX, 0.4, -0.9, 1.3);
    let rotated = DAffine3::from_scale_rotation_translation(DVec3::splat(0.7), q, DVec3::ONE);
    let diagonal = DAffine3::from_scale(DVec3::new(0.2, -0.6, 0.45));
    let ifs = Ifs3::new(vec![rotated, diagonal]).expect("contractive");
    let f = ifs.contraction_factors();
    assert!(
        (f[0] - 0.7).abs() < 1e-14 && (f[1] - 0.6).abs() < 1e-14,
        "{f:?}"
    );
}

#[test]
fn default_probabilities_follow_the_determinants_with_a_floor() {
    let fern = Preset2::Fern.ifs();
    let ifs = Ifs2::new(fern.maps().to_vec()).expect("valid");
    // |det| = 0, 0.85² + 0.04², 0.20·0.22 + 0.26·0.23, 0.15·0.24 + 0.28·0.26.
    let dets = [0.0, 0.7241, 0.1038, 0.1088];
    let sum: f64 = dets.iter().sum();
    let floored: Vec<f64> = dets.iter().map(|d| (d / sum).max(0.01)).collect();
    let total: f64 = floored.iter().sum();
    for (p, f) in ifs.probabilities().iter().zip(&floored) {
        assert!((p - f / total).abs() < 1e-12, "{p} vs {}", f / total);
    }
    // All singular: uniform.
    let line = |t: f64| {
        DAffine2::from_mat2_translation(
            DMat2::from_diagonal(DVec2::new(0.5, 0.0)),
            DVec2::new(t, 0.0),
        )
    };
    let singular = Ifs2::new(vec![line(0.0), line(0.5)]).expect("valid");
    assert_eq!(singular.probabilities(), &[0.5, 0.5]);
}

#[test]
fn single_precision_maps_convert_exactly() {
    let f32_maps = [
        Affine2::from_scale_angle_translation(Vec2::splat(0.5), 0.25, Vec2::new(0.5, 0.0)),
        Affine2::from_scale(Vec2::splat(0.25)),
    ];
    let from_f32 = Ifs2::try_from(&f32_maps[..]).expect("valid");
    let from_f64 = Ifs2::new(f32_maps.iter().map(Affine2::as_daffine2).collect()).expect("valid");
    assert_eq!(from_f32, from_f64);
    let a3 = [
        Affine3A::from_scale(Vec3::splat(0.5)),
        Affine3A::from_translation(Vec3::X) * Affine3A::from_scale(Vec3::splat(0.5)),
    ];
    let s3 = Ifs3::from_f32(&a3).expect("valid");
    assert_eq!(s3.maps()[1].translation, DVec3::X);
}

// ---------------------------------------------------------------------------------------
// The chaos game

#[test]
fn fern_points_stay_in_the_published_box_and_reach_its_edges() {
    let fern = Preset2::Fern.ifs();
    // −2.1820 < x < 2.6558, 0 ≤ y < 9.9983 (Barnsley fern, Wikipedia).
    let pts = fern
        .chaos_game(&ChaosSettings::new(1_000_000))
        .expect("points");
    assert!(
        pts.iter()
            .all(|p| p.x > -2.1820 && p.x < 2.6558 && p.y >= 0.0 && p.y < 9.9983)
    );
    // Ten million points, not stored: their bounding box.
    let (lo, hi) = fern
        .bounds(&ChaosSettings::new(10_000_000).with_seed(5))
        .expect("bounds");
    assert!(
        lo.x > -2.1820 && hi.x < 2.6558 && lo.y >= 0.0 && hi.y < 9.9983,
        "{lo} {hi}"
    );
    assert!(lo.x < -2.1820 + 0.05, "min x {}", lo.x);
    assert!(hi.x > 2.6558 - 0.05, "max x {}", hi.x);
    assert!(lo.y < 0.05, "min y {}", lo.y);
    assert!(hi.y > 9.9983 - 0.05, "max y {}", hi.y);
}

#[test]
fn points_lie_in_the_bounding_ball() {
    let s = ChaosSettings::new(100_000);
    for p in Preset2::ALL {
        let ifs = p.ifs();
        let pts = ifs.chaos_game(&s).expect("points");
        assert_in_ball(p.name(), ifs.bounding_ball(), &pts, DVec2::distance);
    }
    for p in Preset3::ALL {
        let ifs = p.ifs();
        let pts = ifs.chaos_game(&s).expect("points");
        assert_in_ball(p.name(), ifs.bounding_ball(), &pts, DVec3::distance);
    }
}

#[test]
fn map_indices_say_which_image_a_point_is_in() {
    // Two maps of the unit segment onto its halves: map 0 makes x ≤ 1/2, map 1 x ≥ 1/2.
    let half =
        |t: f64| DAffine2::from_scale_angle_translation(DVec2::splat(0.5), 0.0, DVec2::new(t, 0.0));
    let ifs = Ifs2::new(vec![half(0.0), half(0.5)]).expect("valid");
    let (pts, maps) = ifs
        .chaos_game_with_maps(&ChaosSettings::new(10_000))
        .expect("points");
    assert_eq!(pts.len(), maps.len());
    for (p, &m) in pts.iter().zip(&maps) {
        assert!(
            if m == 0 {
                p.x <= 0.5
            } else {
                m == 1 && p.x >= 0.5
            },
            "{p} from {m}"
        );
    }
    // The probabilities are honoured: about 1/2 each (binomial σ = 50 for 10⁴ draws).
    let ones = maps.iter().filter(|&&m| m == 1).count();
    assert!((ones as f64 - 5000.0).abs() < 300.0, "{ones}");
    let skewed = ifs.with_probabilities(vec![0.9, 0.1]).expect("valid");
    let (_, maps) = skewed
        .chaos_game_with_maps(&ChaosSettings::new(100_000))
        .expect("points");
    let ones = maps.iter().filter(|&&m| m == 1).count();
    // 10⁴ expected, σ ≈ 95.
    assert!((ones as f64 - 10_000.0).abs() < 600.0, "{ones}");
    // 3D as well.
    let tet = Preset3::SierpinskiTetrahedron.ifs();
    let (pts, maps) = tet
        .chaos_game_with_maps(&ChaosSettings::new(1000))
        .expect("points");
    for (p, &m) in pts.iter().zip(&maps) {
        // w_m(A) lies in the half-size tetrahedron at vertex v_m (the fixed point of map m):
        // within half an edge, √8 / 2, of v_m.
        let v = tet.fixed_points()[m as usize];
        assert!(p.distance(v) <= 8f64.sqrt() / 2.0 + 1e-12, "{p} from {m}");
    }
}

#[test]
fn zero_transient_starts_on_the_first_maps_fixed_point() {
    let triangle = Preset2::SierpinskiTriangle.ifs();
    let (pts, maps) = triangle
        .chaos_game_with_maps(&ChaosSettings::new(5).with_transient(0))
        .expect("points");
    // The start is the fixed point of map 0, the vertex (0, 0): the first point is its image
    // under the first map chosen, the midpoint of (0, 0) and that map's vertex.
    let vertex = [DVec2::ZERO, DVec2::X, DVec2::new(0.5, 3f64.sqrt() / 2.0)];
    assert_eq!(pts[0], vertex[maps[0] as usize] * 0.5);
    for k in 1..5 {
        assert_eq!(pts[k], (pts[k - 1] + vertex[maps[k] as usize]) * 0.5);
    }
}

#[test]
fn same_seed_same_points_and_other_seeds_differ() {
    let fern = Preset2::Fern.ifs();
    let s = ChaosSettings::new(3 * CHAOS_CHUNK + 17).with_seed(42);
    let a = fern.chaos_game(&s).expect("points");
    let b = fern.chaos_game(&s).expect("points");
    assert_eq!(a, b);
    let c = fern.chaos_game(&s.with_seed(43)).expect("points");
    assert_ne!(a, c);
    // A prefix of the chunks gives a prefix of the points.
    let short = fern
        .chaos_game(&ChaosSettings::new(CHAOS_CHUNK + 5).with_seed(42))
        .expect("points");
    assert_eq!(&a[..short.len()], &short[..]);
}

#[cfg(feature = "rayon")]
#[test]
fn results_are_bit_identical_on_any_number_of_threads() {
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .expect("pool")
    };
    let (one, three) = (pool(1), pool(3));
    let fern = Preset2::Fern.ifs();
    let s = ChaosSettings::new(10 * CHAOS_CHUNK + 1234).with_seed(9);
    let v = view(0.25, 5.0, 10.5, 200, 300);
    let run = |p: &rayon::ThreadPool| {
        p.install(|| {
            (
                fern.chaos_game_with_maps(&s).expect("points"),
                fern.histogram(&s, &v).expect("histogram"),
                fern.map_density(&s, &v).expect("density"),
                fern.bounds(&s).expect("bounds"),
            )
        })
    };
    let (a, b) = (run(&one), run(&three));
    assert!(a.0 == b.0 && a.1 == b.1 && a.2 == b.2 && a.3 == b.3);
    let sponge = Preset3::MengerSponge.ifs();
    let rot = DQuat::from_rotation_y(0.5);
    let v3 = view(0.5, 0.5, 2.0, 128, 128);
    let run3 = |p: &rayon::ThreadPool| {
        p.install(|| {
            (
                sponge.chaos_game(&s).expect("points"),
                sponge.histogram(&s, &v3, rot).expect("histogram"),
            )
        })
    };
    assert!(run3(&one) == run3(&three));
}

#[test]
fn histograms_count_every_point_in_view() {
    let fern = Preset2::Fern.ifs();
    let s = ChaosSettings::new(200_000);
    let whole = view(0.25, 5.0, 10.5, 64, 128);
    assert_eq!(
        fern.histogram(&s, &whole).expect("histogram").total(),
        200_000
    );
    // The upper half of the plane above y = 5 only: the points there, counted one by one.
    let top = view(0.25, 7.5, 5.0, 128, 128);
    let h = fern.histogram(&s, &top).expect("histogram");
    let pts = fern.chaos_game(&s).expect("points");
    let inside = pts
        .iter()
        .filter(|p| p.y > 5.0 && p.y < 10.0 && (p.x - 0.25).abs() < 2.5)
        .count() as i64;
    // Points within rounding of the window's edges may fall either way.
    assert!(
        (h.total() as i64 - inside).abs() <= 2,
        "{} vs {inside}",
        h.total()
    );
    // The per-map density sums to the histogram.
    let d = fern.map_density(&s, &whole).expect("density");
    assert_eq!(
        d.histogram().expect("histogram"),
        fern.histogram(&s, &whole).expect("histogram")
    );
}

#[test]
fn one_pixel_counts_the_points_of_each_map_exactly() {
    // A single pixel that holds the whole fern (its published box −2.182 < x < 2.6558,
    // 0 ≤ y < 9.9983, with room to spare) sees every point, and the per-map counts are the
    // map choices of the chaos game with the same settings. Map 2 makes 85 % of 300 000
    // points, far past the 65 535 of a 16-bit count, and an odd number of chunks of
    // unequal lengths is run.
    let fern = Preset2::Fern.ifs();
    let pixel = view(0.25, 5.0, 12.0, 1, 1);
    let s = ChaosSettings::new(4 * CHAOS_CHUNK + 37_000).with_seed(3);
    let n = s.points;
    let (_, maps) = fern.chaos_game_with_maps(&s).expect("points");
    let d = fern.map_density(&s, &pixel).expect("density");
    for m in 0..4u8 {
        let made = maps.iter().filter(|&&i| i == m).count() as u32;
        assert_eq!(d.count(0, 0, u32::from(m)), made, "map {m}");
    }
    assert!(d.count(0, 0, 1) > 200_000);
    assert_eq!(d.total(0, 0), n);
    let h = fern.histogram(&s, &pixel).expect("histogram");
    assert_eq!(h.total(), n);
    assert_eq!(h.get(0, 0), Some(n as u32));
}

#[test]
fn colours_are_the_hit_weighted_average_of_the_map_colours() {
    // Map 0 fills the left half of the segment, map 1 the right half: a 2 × 1 image has a
    // pure colour per pixel; one pixel straddling both gets the average.
    let half =
        |t: f64| DAffine2::from_scale_angle_translation(DVec2::splat(0.5), 0.0, DVec2::new(t, 0.0));
    let ifs = Ifs2::new(vec![half(0.0), half(0.5)]).expect("valid");
    let s = ChaosSettings::new(100_000);
    let red_blue = [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
    let two = ifs
        .render(&s, &view(0.5, 0.0, 0.5, 2, 1), &red_blue, ToneMap::Log)
        .expect("image");
    assert_eq!(two.pixel(0, 0), Some([255, 0, 0, 255]));
    assert_eq!(two.pixel(1, 0), Some([0, 0, 255, 255]));
    let one = ifs
        .map_density(&s, &view(0.5, 0.0, 1.1, 1, 1))
        .expect("density");
    let (n0, n1) = (one.count(0, 0, 0), one.count(0, 0, 1));
    assert_eq!(u64::from(n0 + n1), one.total(0, 0));
    let image = one.to_rgba(&red_blue, ToneMap::Linear).expect("image");
    // Averaged in linear light: red = srgb(n0 / n), blue = srgb(n1 / n).
    let srgb = |c: f64| {
        if c <= 0.003_130_8 {
            12.92 * c
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        }
    };
    let n = f64::from(n0 + n1);
    let px = image.pixel(0, 0).expect("pixel");
    assert!(
        (f64::from(px[0]) - 255.0 * srgb(f64::from(n0) / n)).abs() <= 1.0,
        "{px:?}"
    );
    assert!(
        (f64::from(px[2]) - 255.0 * srgb(f64::from(n1) / n)).abs() <= 1.0,
        "{px:?}"
    );
    assert_eq!(map_colours(4).len(), 4);
}

#[test]
fn three_d_projection_puts_points_where_the_rotation_says() {
    let tet = Preset3::SierpinskiTetrahedron.ifs();
    // Seen down the z axis the tetrahedron's shadow is the square [−1, 1]²; seen after a
    // quarter turn about x, the square again (y and z swap).
    let s = ChaosSettings::new(50_000);
    let v = view(0.0, 0.0, 2.0, 64, 64);
    for rot in [
        DQuat::IDENTITY,
        DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2),
    ] {
        let h = tet.histogram(&s, &v, rot).expect("histogram");
        assert!(h.total() >= 49_990, "{}", h.total()); // all but edge cases inside
    }
    let small = view(3.0, 0.0, 1.0, 16, 16);
    assert_eq!(
        tet.histogram(&s, &small, DQuat::IDENTITY)
            .expect("histogram")
            .total(),
        0
    );
    let fit = tet
        .fit_viewport(64, 64, 0.05, DQuat::IDENTITY)
        .expect("view");
    assert!((fit.scale() - 2.0 * 1.1).abs() < 0.05, "{}", fit.scale());
    let img = tet
        .render(&s, &fit, DQuat::IDENTITY, &map_colours(4), ToneMap::Log)
        .expect("image");
    assert_eq!((img.width(), img.height()), (64, 64));
}

// ---------------------------------------------------------------------------------------
// The deterministic algorithm and box-counting dimensions

#[test]
fn deterministic_levels_have_n_to_the_k_points_on_the_attractor() {
    let triangle = Preset2::SierpinskiTriangle.ifs();
    let h = 3f64.sqrt() / 2.0;
    for k in 0..=6 {
        let pts = triangle.deterministic(k).expect("points");
        assert_eq!(pts.len(), 3usize.pow(k));
        // In the triangle, and on the lattice of level k: x a multiple of 2⁻ᵏ⁻¹ (the apex
        // has x = 1/2), y a multiple of 2⁻ᵏ·√3/2.
        for p in &pts {
            assert!(p.y >= 0.0 && p.y <= h * (1.0 - (2.0 * p.x - 1.0).abs()) + 1e-12);
            let sx = p.x * f64::from(2u32 << k);
            let sy = p.y / h * f64::from(1u32 << k);
            assert!(
                (sx - sx.round()).abs() < 1e-9 && (sy - sy.round()).abs() < 1e-9,
                "{p}"
            );
        }
    }
    let pts = triangle.deterministic(2).expect("points");
    let w = triangle
        .hutchinson(&triangle.deterministic(1).expect("points"))
        .expect("image");
    assert_eq!(pts, w);
}

#[test]
fn sierpinski_triangle_dimension_is_log3_over_log2() {
    let pts = Preset2::SierpinskiTriangle
        .ifs()
        .deterministic(12)
        .expect("points");
    assert_dimension(&p2(&pts), 2..=10, 3f64.ln() / 2f64.ln(), 0.03);
}

#[test]
fn sierpinski_carpet_dimension_is_log8_over_log3() {
    let pts = Preset2::SierpinskiCarpet
        .ifs()
        .deterministic(7)
        .expect("points");
    assert_dimension(&p2(&pts), 3..=9, 8f64.ln() / 3f64.ln(), 0.03);
}

#[test]
fn koch_curve_dimension_is_log4_over_log3() {
    // Dyadic boxes on a triadic curve: the local slopes wobble (1.15 to 1.49) with period
    // log₂ 3 in the level, so the fit runs over levels 5 to 13 (about five periods).
    let pts = Preset2::KochCurve.ifs().deterministic(11).expect("points");
    assert_dimension(&p2(&pts), 5..=13, 4f64.ln() / 3f64.ln(), 0.03);
}

#[test]
fn the_filled_dragon_is_two_dimensional() {
    // The dragon has positive area (dimension 2); its boundary has dimension ≈ 1.5236, so
    // N(ε) ≈ area/ε² + c·ε^−1.52 and the estimate approaches 2 slowly from below. Stated
    // tolerance: within 0.15 of 2 over levels 6 to 10 (4²² deterministic points), and clearly
    // above the boundary's 1.52.
    let pts = Preset2::HeighwayDragon
        .ifs()
        .deterministic(22)
        .expect("points");
    let d = box_counting_dimension(&p2(&pts), 6..=10).expect("count");
    assert!(
        d.dimension > 1.85 && d.dimension <= 2.0 + 1e-9,
        "{}",
        d.dimension
    );
}

#[test]
fn sierpinski_tetrahedron_dimension_is_two() {
    let pts = Preset3::SierpinskiTetrahedron
        .ifs()
        .deterministic(10)
        .expect("points");
    // The vertices (±1, ±1, ±1) sit on the dyadic grid: N(2⁻ᵏ·2) = 4ᵏ exactly.
    assert_dimension(&p3(&pts), 2..=8, 2.0, 0.01);
}

#[test]
fn menger_sponge_dimension_is_log20_over_log3() {
    let pts = Preset3::MengerSponge
        .ifs()
        .deterministic(5)
        .expect("points");
    assert_dimension(&p3(&pts), 2..=7, 20f64.ln() / 3f64.ln(), 0.03);
}

#[test]
fn the_deterministic_image_of_the_carpet_has_its_holes() {
    let carpet = Preset2::SierpinskiCarpet.ifs();
    let v = view(0.5, 0.5, 1.0, 81, 81);
    let img = carpet.deterministic_image(&v, 8).expect("image");
    // Pixel (i, j) covers [i/81, (i+1)/81]: the middle ninth (27..54)² is empty, and so are
    // the centres of the eight squares of side 1/3 ((9..18) + 27 a)².
    for y in 0..81 {
        for x in 0..81 {
            let hole = (27..54).contains(&x) && (27..54).contains(&y)
                || ((x % 27) / 9 == 1 && (y % 27) / 9 == 1);
            if hole {
                assert_eq!(img.get(x, y), Some(0), "({x}, {y})");
            }
        }
    }
    // The carpet has 8⁴ = 4096 squares of side 1/81, one pixel each.
    assert_eq!(img.total(), 4096);
}

// ---------------------------------------------------------------------------------------
// The collage theorem

fn brute_hausdorff(a: &[DVec2], b: &[DVec2]) -> f64 {
    let directed = |a: &[DVec2], b: &[DVec2]| {
        a.iter()
            .map(|p| {
                b.iter()
                    .map(|q| p.distance(*q))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    directed(a, b).max(directed(b, a))
}

#[test]
fn hausdorff_distance_is_exact() {
    let tri = Preset2::SierpinskiTriangle.ifs();
    let a = tri.chaos_game(&ChaosSettings::new(700)).expect("points");
    let b = Preset2::SierpinskiCarpet
        .ifs()
        .chaos_game(&ChaosSettings::new(900))
        .expect("points");
    assert_eq!(hausdorff_distance(&a, &b), Ok(brute_hausdorff(&a, &b)));
    assert_eq!(hausdorff_distance(&a, &a), Ok(0.0));
    let a3 = [DVec3::ZERO, DVec3::X];
    let b3 = [DVec3::ZERO, DVec3::new(0.0, 0.0, 3.0)];
    // max(d(X, B) = 1, d(3z, A) = 3) = 3.
    assert_eq!(hausdorff_distance_3d(&a3, &b3), Ok(3.0));
}

#[test]
fn collage_of_the_own_attractor_is_small_and_of_a_wrong_target_large() {
    let triangle = Preset2::SierpinskiTriangle.ifs();
    // Level 7 of the deterministic algorithm lies on A, and W of it is level 8: every new
    // point is within 2⁻⁸ of an old one.
    let own = triangle.deterministic(7).expect("points");
    let c = collage_distance(&triangle, &own).expect("collage");
    assert!(c.distance <= 1.0 / 256.0 + 1e-12, "{}", c.distance);
    assert_eq!(c.contraction, 0.5);
    assert_eq!(c.bound, 2.0 * c.distance);
    // A wrong target: the unit square's corners under the triangle maps (its collage is
    // far from it) and the fern's points.
    let square = [DVec2::ZERO, DVec2::X, DVec2::Y, DVec2::ONE];
    let c = collage_distance(&triangle, &square).expect("collage");
    // W(square) holds (1/4, √3/2)… at least the corner (1, 1) is ≥ 0.3 from every image point.
    assert!(c.distance > 0.3, "{}", c.distance);
    let fern_points = Preset2::Fern
        .ifs()
        .chaos_game(&ChaosSettings::new(2000))
        .expect("points");
    assert!(
        collage_distance(&triangle, &fern_points)
            .expect("collage")
            .distance
            > 1.0
    );
    // 3D: the tetrahedron's own level is small.
    let tet = Preset3::SierpinskiTetrahedron.ifs();
    let c3 = collage_distance_3d(&tet, &tet.deterministic(5).expect("points")).expect("collage");
    assert!(c3.distance <= 8f64.sqrt() / 32.0 + 1e-12, "{}", c3.distance);
}

#[test]
fn the_collage_bound_holds_against_a_brute_force_distance() {
    // Targets near but not on the attractor; the attractor sampled densely by level k of the
    // deterministic algorithm, which lies on A and within ε = sᵏ·diam(A) of every point of
    // A. Then h(T, A) ≥ h(T, A_k) − ε, so the theorem h(T, A) ≤ bound implies
    // h(T, A_k) ≤ bound + ε, which the brute-force distance must satisfy.
    for (preset, k, diam) in [
        (Preset2::SierpinskiTriangle, 8, 1.0),
        (Preset2::HeighwayDragon, 14, 1.7),
    ] {
        let ifs = preset.ifs();
        let dense = ifs.deterministic(k).expect("points");
        let eps = ifs.contraction().powi(k as i32) * diam;
        for (seed, jitter) in [(1u64, 0.01), (2, 0.05), (3, 0.2)] {
            let base = ifs
                .chaos_game(&ChaosSettings::new(300).with_seed(seed))
                .expect("points");
            let target: Vec<DVec2> = base
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let a = i as f64 * 2.399_963;
                    *p + jitter * DVec2::new(a.cos(), a.sin())
                })
                .collect();
            let c = collage_distance(&ifs, &target).expect("collage");
            let h = brute_hausdorff(&target, &dense);
            assert!(
                h <= c.bound + eps,
                "{}: h = {h}, bound = {}",
                preset.name(),
                c.bound
            );
            assert!(c.bound.is_finite() && c.bound > 0.0);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Bad input

#[test]
fn empty_and_oversized_systems_are_errors() {
    assert!(matches!(
        Ifs2::new(vec![]),
        Err(Error::OutOfRange { name: "maps", .. })
    ));
    assert!(matches!(
        Ifs3::new(vec![]),
        Err(Error::OutOfRange { name: "maps", .. })
    ));
    let small = DAffine2::from_scale(DVec2::splat(0.5));
    assert!(Ifs2::new(vec![small; MAX_MAPS]).is_ok());
    assert!(matches!(
        Ifs2::new(vec![small; MAX_MAPS + 1]),
        Err(Error::LimitExceeded { requested: 257, .. })
    ));
}

#[test]
fn non_finite_coefficients_are_errors() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let rows = [
            [0.5, 0.0, 0.0, 0.5, 0.0, 0.0],
            [0.5, 0.0, 0.0, 0.5, bad, 0.0],
        ];
        assert!(matches!(
            Ifs2::from_coefficients(&rows),
            Err(Error::NonFinite {
                name: "map coefficient",
                ..
            })
        ));
        let huge = [[0.5, 0.0, 0.0, 0.5, 1e308, 0.0]]; // fixed point 2e308 overflows
        assert!(matches!(
            Ifs2::from_coefficients(&huge),
            Err(Error::OutOfRange {
                name: "attractor radius",
                ..
            })
        ));
        let mut m = DAffine3::from_scale(DVec3::splat(0.5));
        m.matrix3.y_axis.z = bad;
        assert!(matches!(Ifs3::new(vec![m]), Err(Error::NonFinite { .. })));
    }
}

#[test]
fn non_contractive_maps_are_errors_with_their_factor() {
    let rows = [
        [0.5, 0.0, 0.0, 0.5, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.5, 0.0, 0.0], // factor exactly 1
    ];
    assert_eq!(
        Ifs2::from_coefficients(&rows),
        Err(Error::NotContractive {
            index: 1,
            factor: 1.0
        })
    );
    // A shear [[0.5, 1], [0, 0.5]] has entries below 1 but σ₁ = (1 + √2)/2 > 1.
    let shear = [[0.5, 1.0, 0.0, 0.5, 0.0, 0.0]];
    match Ifs2::from_coefficients(&shear) {
        Err(Error::NotContractive { index: 0, factor }) => {
            assert!(
                (factor - (1.0 + 2f64.sqrt()) / 2.0).abs() < 1e-12,
                "{factor}"
            );
        }
        other => panic!("{other:?}"),
    }
    let big = DAffine3::from_scale(DVec3::new(0.5, 0.5, 2.0));
    assert!(matches!(
        Ifs3::new(vec![DAffine3::from_scale(DVec3::splat(0.1)), big]),
        Err(Error::NotContractive { index: 1, .. })
    ));
}

#[test]
fn bad_probabilities_are_errors() {
    let tri = Preset2::SierpinskiTriangle.ifs();
    let err = |p: Vec<f64>| tri.clone().with_probabilities(p);
    assert!(matches!(
        err(vec![0.5, 0.5]),
        Err(Error::OutOfRange {
            name: "probabilities",
            ..
        })
    ));
    assert!(matches!(
        err(vec![-0.1, 0.6, 0.5]),
        Err(Error::OutOfRange {
            name: "probability",
            ..
        })
    ));
    assert!(matches!(
        err(vec![0.3, 0.3, 0.3]),
        Err(Error::OutOfRange {
            name: "sum of the probabilities",
            ..
        })
    ));
    assert!(matches!(
        err(vec![0.5, 0.5, 1e-8]),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        err(vec![f64::NAN, 0.5, 0.5]),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        err(vec![f64::INFINITY, 0.0, 0.0]),
        Err(Error::NonFinite { .. })
    ));
    // Within the tolerance of 1e-9, and zero probabilities, are fine.
    assert!(err(vec![0.5, 0.5 + 5e-10, 0.0]).is_ok());
    let tet = Preset3::SierpinskiTetrahedron.ifs();
    assert!(tet.with_probabilities(vec![1.0]).is_err());
}

#[test]
fn bad_point_counts_and_transients_are_errors() {
    let fern = Preset2::Fern.ifs();
    let sponge = Preset3::MengerSponge.ifs();
    let v = view(0.0, 5.0, 10.0, 8, 8);
    let zero = ChaosSettings::new(0);
    assert!(matches!(
        fern.chaos_game(&zero),
        Err(Error::OutOfRange { name: "points", .. })
    ));
    assert!(matches!(
        fern.histogram(&zero, &v),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        sponge.chaos_game(&zero),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(fern.bounds(&zero), Err(Error::OutOfRange { .. })));
    // Over the limits: refused before anything is allocated or run.
    let many = ChaosSettings::new(MAX_CHAOS_POINTS + 1);
    assert!(matches!(
        fern.chaos_game(&many),
        Err(Error::LimitExceeded { .. })
    ));
    assert!(matches!(
        sponge.chaos_game_with_maps(&many),
        Err(Error::LimitExceeded { .. })
    ));
    let too_many = ChaosSettings::new(MAX_RENDER_POINTS + 1);
    assert!(matches!(
        fern.histogram(&too_many, &v),
        Err(Error::LimitExceeded { .. })
    ));
    assert!(matches!(
        fern.map_density(&too_many, &v),
        Err(Error::LimitExceeded { .. })
    ));
    assert!(matches!(
        sponge.histogram(&too_many, &v, DQuat::IDENTITY),
        Err(Error::LimitExceeded { .. })
    ));
    let bad = DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0);
    let one = ChaosSettings::new(1);
    assert!(matches!(
        sponge.histogram(&one, &v, bad),
        Err(Error::OutOfRange {
            name: "rotation",
            ..
        })
    ));
    let nan = DQuat::from_xyzw(f64::NAN, 0.0, 0.0, 1.0);
    assert!(matches!(
        sponge.map_density(&one, &v, nan),
        Err(Error::NonFinite { .. })
    ));
    assert!(sponge.fit_viewport(8, 8, 0.1, bad).is_err());
    let long = ChaosSettings::new(10).with_transient(MAX_TRANSIENT + 1);
    assert!(matches!(
        fern.chaos_game(&long),
        Err(Error::LimitExceeded { .. })
    ));
    assert!(
        fern.chaos_game(&ChaosSettings::new(10).with_transient(MAX_TRANSIENT))
            .is_ok()
    );
}

#[test]
fn oversized_deterministic_and_density_requests_are_errors() {
    let fern = Preset2::Fern.ifs();
    // 4¹³ = 2²⁶ > 2²⁵; 4¹⁰⁰ overflows u64.
    assert!(fern.deterministic(12).is_ok_and(|p| p.len() == 1 << 24));
    assert!(matches!(
        fern.deterministic(13),
        Err(Error::LimitExceeded { .. })
    ));
    assert!(matches!(
        fern.deterministic(100),
        Err(Error::LimitExceeded {
            requested: u64::MAX,
            ..
        })
    ));
    assert!(matches!(
        Preset3::MengerSponge.ifs().deterministic(6),
        Err(Error::LimitExceeded { .. })
    ));
    assert_eq!(fern.deterministic(0), Ok(vec![DVec2::ZERO]));
    // 65 536 × 4096 pixels × 4 maps = 2³⁰ bins > MAX_MAP_DENSITY_BINS.
    let huge = view(0.0, 0.0, 1.0, 65_536, 4096);
    assert!(matches!(
        fern.map_density(&ChaosSettings::new(1), &huge),
        Err(Error::LimitExceeded { .. })
    ));
    let v = view(0.0, 5.0, 10.0, 8, 8);
    assert!(matches!(
        fern.deterministic_image(&v, MAX_BITMAP_ITERATIONS + 1),
        Err(Error::LimitExceeded { .. })
    ));
}

#[test]
fn bad_colours_and_margins_are_errors() {
    let fern = Preset2::Fern.ifs();
    let s = ChaosSettings::new(100);
    let v = view(0.0, 5.0, 10.0, 8, 8);
    let tone = ToneMap::Log;
    assert!(matches!(
        fern.render(&s, &v, &map_colours(3), tone),
        Err(Error::OutOfRange {
            name: "colours",
            ..
        })
    ));
    let mut c = map_colours(4);
    c[2][1] = f32::NAN;
    assert!(matches!(
        fern.render(&s, &v, &c, tone),
        Err(Error::NonFinite { .. })
    ));
    c[2][1] = 1.5;
    assert!(matches!(
        fern.render(&s, &v, &c, tone),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        fern.fit_viewport(10, 10, -0.1),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        fern.fit_viewport(10, 10, f64::NAN),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(fern.fit_viewport(0, 10, 0.1), Err(Error::Core(_))));
    let v = fern.fit_viewport(100, 200, 0.0).expect("view");
    // The fern is 9.9983 tall and 4.8378 wide: the height decides at this aspect.
    assert!((v.scale() - 9.9983).abs() < 0.05, "{}", v.scale());
}

#[test]
fn bad_collage_and_hausdorff_inputs_are_errors() {
    let tri = Preset2::SierpinskiTriangle.ifs();
    assert!(matches!(
        collage_distance(&tri, &[]),
        Err(Error::OutOfRange { name: "target", .. })
    ));
    assert!(matches!(
        collage_distance(&tri, &[DVec2::new(f64::NAN, 0.0)]),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        hausdorff_distance(&[], &[DVec2::ZERO]),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        hausdorff_distance(&[DVec2::ZERO], &[DVec2::new(0.0, f64::INFINITY)]),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        hausdorff_distance_3d(&[DVec3::ZERO], &[DVec3::new(0.0, 0.0, f64::NAN)]),
        Err(Error::NonFinite { .. })
    ));
    // (n + 1)·len over the limit, refused before the image is built.
    let big = vec![DVec2::ZERO; (MAX_COLLAGE_POINTS / 4) as usize + 1];
    assert!(matches!(
        collage_distance(&tri, &big),
        Err(Error::LimitExceeded { .. })
    ));
    let tet = Preset3::SierpinskiTetrahedron.ifs();
    assert!(matches!(
        collage_distance_3d(&tet, &[]),
        Err(Error::OutOfRange { .. })
    ));
}

/// Per-map histograms gathered into a `MapDensity` give the same counts and the same image as
/// the density the chaos game counts by map itself; bad sets of histograms are errors.
#[test]
fn map_densities_from_histograms() {
    use fractal_core::Histogram;
    use fractal_lsys::MapDensity;
    let fern = Preset2::Fern.ifs();
    let v = view(0.25, 5.0, 10.5, 24, 48);
    let direct = fern
        .map_density(&ChaosSettings::new(20_000).with_seed(4), &v)
        .unwrap();
    let maps: Vec<Histogram> = (0..direct.maps())
        .map(|m| {
            let mut h = Histogram::new(v.width(), v.height()).unwrap();
            for y in 0..v.height() {
                for x in 0..v.width() {
                    for _ in 0..direct.count(x, y, m) {
                        h.increment(x, y);
                    }
                }
            }
            h
        })
        .collect();
    let gathered = MapDensity::from_histograms(&maps).unwrap();
    assert_eq!(gathered, direct);
    let colours = map_colours(maps.len());
    assert_eq!(
        gathered.to_rgba(&colours, ToneMap::Log).unwrap(),
        direct.to_rgba(&colours, ToneMap::Log).unwrap()
    );

    let message = |r: Result<MapDensity, Error>| r.unwrap_err().to_string();
    assert!(message(MapDensity::from_histograms(&[] as &[Histogram])).contains("at least one"));
    let odd = [Histogram::new(4, 4).unwrap(), Histogram::new(4, 5).unwrap()];
    assert!(message(MapDensity::from_histograms(&odd)).contains("size of the first"));
    // Five maps of 2²⁶ bins are over the 2²⁸ limit: refused before the density is allocated.
    let big = Histogram::new(8192, 8192).unwrap();
    assert!(matches!(
        MapDensity::from_histograms([&big; 5]),
        Err(Error::LimitExceeded { .. })
    ));
}
