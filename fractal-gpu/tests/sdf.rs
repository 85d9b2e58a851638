//! Compiled scenes against fractal-sdf's f32 path: every node kind on a fixed grid, random
//! scene trees of depth up to 4 over every primitive, fractal and operator (noise
//! displacement included) on random grids (proptest), naga validation of random trees,
//! point lists, tiling, and bad input.
//!
//! Distances must agree within [`TOLERANCE`] (absolute), except in scenes holding a
//! Mandelbulb, which are held to [`MANDELBULB_TOLERANCE`] the way tests/fractal3d.rs holds
//! the kernel (relative beyond 1, away from the estimate's level boundaries); the random
//! trees leave the Mandelbulb out for that reason. The tests print the largest difference
//! they measured, per node kind and per run (`cargo test -- --nocapture`).
//!
//! Without an adapter the GPU tests say they were skipped and pass, unless
//! `FRACTAL_GPU_REQUIRE=1` is set (CI sets it, with lavapipe installed).

mod common;
mod scenes;

use core::f32::consts::PI;
use std::sync::Mutex;

use fractal_core::{JuliaPower, Kifs, Mandelbox, Mandelbulb, QuaternionJulia};
use fractal_gpu::{Error, Grid3, MAX_SCENE_SAMPLES, SceneKernel, compile_scene};
use fractal_sdf::{
    Blend, Fractal, Fractal3d, IntoNode, Node, Scene, Sdf, Sdf2Ext, SdfExt, Shape2, SmoothUnionN,
    box_frame, capped_cone, capped_cylinder, capped_torus, capsule, circle, cone, cuboid, cylinder,
    ellipsoid, hex_prism, link, octahedron, plane, polygon, quad, rectangle, round_cone,
    rounded_box, rounded_cylinder, segment2, sphere, torus, tri_prism, triangle,
};
use glam::{BVec3, Quat, Vec2, Vec3};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, TestCaseError, TestRunner};

/// The largest absolute difference allowed between a GPU distance and the CPU's.
const TOLERANCE: f64 = 1e-5;

/// tests/fractal3d.rs's bound for the Mandelbulb (its `MANDELBULB_TOLERANCE`): the issue's
/// 10⁻⁵, but relative to the distance beyond 1 and away from the estimate's level boundaries
/// (where the estimate jumps and any last-ulp difference decides the side). The kernel's own
/// f32 `acos`, `atan2`, `pow`, `sin`, `cos` and `ln` keep it there (measured on lavapipe:
/// 3.0·10⁻⁷; 5.7·10⁻⁴ with WGSL's built-ins, specified only to 4096 ulp or 2⁻¹¹ absolute).
const MANDELBULB_TOLERANCE: f64 = 1e-5;

/// The largest difference seen by any test of this binary, and where.
static OVERALL: Mutex<(f64, String)> = Mutex::new((0.0, String::new()));

fn record(diff: f64, what: &str) {
    let mut o = OVERALL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if diff > o.0 {
        *o = (diff, what.to_owned());
    }
    eprintln!("overall maximum |GPU − CPU| so far: {:.3e} ({})", o.0, o.1);
}

/// The CPU's distances at every point of `grid`, x fastest.
fn cpu_grid(scene: &Scene, grid: &Grid3) -> Vec<f32> {
    grid.points()
        .into_iter()
        .map(|p| scene.distance(Vec3::from(p)))
        .collect()
}

/// The largest |GPU − CPU| (infinite where one is NaN and the other not, or infinities
/// differ) and the index where it occurs.
fn max_difference(gpu: &[f32], cpu: &[f32]) -> (f64, usize) {
    assert_eq!(gpu.len(), cpu.len());
    let mut worst = (0.0, 0);
    for (i, (&g, &c)) in gpu.iter().zip(cpu).enumerate() {
        let d = if g.is_nan() || c.is_nan() {
            if g.is_nan() == c.is_nan() {
                0.0
            } else {
                f64::INFINITY
            }
        } else if g.is_infinite() || c.is_infinite() {
            if g == c { 0.0 } else { f64::INFINITY }
        } else {
            (f64::from(g) - f64::from(c)).abs()
        };
        if d > worst.0 {
            worst = (d, i);
        }
    }
    worst
}

/// The scene's GPU and CPU distances over `grid`: (max |Δ|, its index, gpu, cpu).
fn parity(scene: &Scene, grid: &Grid3) -> Option<(f64, usize, Vec<f32>, Vec<f32>)> {
    let gpu = common::gpu()?;
    let kernel = SceneKernel::new(&gpu, scene).expect("the scene compiles for the GPU");
    let g = kernel.grid(grid).expect("the grid evaluates");
    let c = cpu_grid(scene, grid);
    let (d, i) = max_difference(&g, &c);
    Some((d, i, g, c))
}

#[test]
fn every_node_kind_matches_the_cpu() {
    if common::gpu().is_none() {
        return;
    }
    let grid = Grid3::cube(-1.55, 1.65, 21);
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for (name, scene) in scenes::every_kind() {
        if name.starts_with("mandelbulb") {
            // Held to its own bound by mandelbulb_scenes_match_the_cpu_within_its_bound.
            continue;
        }
        let Some((d, i, g, c)) = parity(&scene, &grid) else {
            return;
        };
        if d > TOLERANCE {
            let [x, y, z] = point_of(&grid, i);
            failures.push(format!(
                "{name}: |Δ| = {d:e} at ({x}, {y}, {z}): GPU {} CPU {}",
                g[i], c[i]
            ));
        }
        rows.push((d, name));
    }
    rows.sort_by(|a, b| b.0.total_cmp(&a.0));
    eprintln!("max |GPU − CPU| per node kind over a 21³ grid of [−1.55, 1.65]³:");
    for (d, name) in &rows {
        eprintln!("  {d:.3e}  {name}");
    }
    if let Some((d, name)) = rows.first() {
        record(*d, &format!("fixed scene `{name}`"));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn point_of(grid: &Grid3, index: usize) -> [f32; 3] {
    let [nx, ny, _] = grid.dims.map(|d| d as usize);
    let (i, j, k) = (index % nx, (index / nx) % ny, index / (nx * ny));
    grid.point(i as u32, j as u32, k as u32)
}

// ---- random scenes ----------------------------------------------------------------------

fn length(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    lo..hi
}

fn vec3(lo: f32, hi: f32) -> impl Strategy<Value = Vec3> {
    (lo..hi, lo..hi, lo..hi).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn vec2(lo: f32, hi: f32) -> impl Strategy<Value = Vec2> {
    (lo..hi, lo..hi).prop_map(|(x, y)| Vec2::new(x, y))
}

fn rotation() -> impl Strategy<Value = Quat> {
    (vec3(-1.0, 1.0), -PI..PI).prop_map(|(axis, angle)| {
        Quat::from_axis_angle(axis.try_normalize().unwrap_or(Vec3::Y), angle)
    })
}

fn blend() -> impl Strategy<Value = Blend> {
    prop::sample::select(Blend::ALL.to_vec())
}

/// A star-shaped (so simple) polygon of 3 to 8 vertices about the origin.
fn star() -> impl Strategy<Value = fractal_sdf::Polygon> {
    prop::collection::vec((0.2f32..0.9, -0.3f32..0.3), 3..9).prop_map(|v| {
        let n = v.len() as f32;
        polygon(
            v.iter()
                .enumerate()
                .map(|(i, &(r, jitter))| {
                    let a = (i as f32 + jitter) * 2.0 * PI / n;
                    Vec2::new(r * a.cos(), r * a.sin())
                })
                .collect(),
        )
    })
}

fn shape2() -> impl Strategy<Value = Shape2> {
    prop_oneof![
        length(0.1, 0.8).prop_map(|r| Shape2::Circle(circle(r))),
        vec2(0.05, 0.8).prop_map(|h| Shape2::Rectangle(rectangle(h))),
        (vec2(-0.8, 0.8), vec2(-0.8, 0.8), length(0.0, 0.3))
            .prop_map(|(a, b, r)| Shape2::Segment(segment2(a, b, r))),
        star().prop_map(Shape2::Polygon),
    ]
}

/// Every primitive, with random valid parameters (the builders clamp what the ranges leave
/// out, e.g. a torus's minor radius to its major one).
fn primitive() -> impl Strategy<Value = Node> {
    prop_oneof![
        length(0.1, 1.0).prop_map(|r| sphere(r).into_node()),
        vec3(0.1, 0.8).prop_map(|h| cuboid(h).into_node()),
        (vec3(0.1, 0.8), length(0.0, 0.3)).prop_map(|(h, r)| rounded_box(h, r).into_node()),
        (vec3(0.2, 0.9), length(0.02, 0.2)).prop_map(|(h, t)| box_frame(h, t).into_node()),
        (length(0.3, 1.0), length(0.05, 0.3)).prop_map(|(a, b)| torus(a, b).into_node()),
        (length(0.1, 3.1), length(0.3, 1.0), length(0.05, 0.3))
            .prop_map(|(t, a, b)| capped_torus(t, a, b).into_node()),
        (length(0.0, 0.5), length(0.2, 0.8), length(0.05, 0.2))
            .prop_map(|(h, a, b)| link(h, a, b).into_node()),
        length(0.1, 0.9).prop_map(|r| cylinder(r).into_node()),
        (length(0.1, 0.9), length(0.1, 0.9)).prop_map(|(h, r)| capped_cylinder(h, r).into_node()),
        (length(0.1, 0.9), length(0.0, 0.3), length(0.1, 0.9))
            .prop_map(|(r, b, h)| rounded_cylinder(r, b, h).into_node()),
        (length(0.1, 1.4), length(0.2, 1.5)).prop_map(|(a, h)| cone(a, h).into_node()),
        (length(0.1, 0.9), length(0.0, 0.8), length(0.0, 0.8))
            .prop_map(|(h, a, b)| capped_cone(h, a, b).into_node()),
        (length(0.05, 0.6), length(0.05, 0.6), length(0.3, 1.2))
            .prop_map(|(a, b, h)| round_cone(a, b, h).into_node()),
        (vec3(-0.8, 0.8), vec3(-0.8, 0.8), length(0.05, 0.5))
            .prop_map(|(a, b, r)| capsule(a, b, r).into_node()),
        (vec3(-1.0, 1.0), length(-1.0, 1.0)).prop_map(|(n, h)| plane(n, h).into_node()),
        (length(0.1, 0.9), length(0.1, 0.9)).prop_map(|(r, h)| hex_prism(r, h).into_node()),
        (length(0.1, 0.9), length(0.1, 0.9)).prop_map(|(r, h)| tri_prism(r, h).into_node()),
        length(0.1, 1.0).prop_map(|s| octahedron(s).into_node()),
        vec3(0.1, 1.0).prop_map(|r| ellipsoid(r).into_node()),
        (vec3(-0.9, 0.9), vec3(-0.9, 0.9), vec3(-0.9, 0.9))
            .prop_map(|(a, b, c)| triangle(a, b, c).into_node()),
        (
            vec3(-0.5, 0.5),
            rotation(),
            length(0.1, 0.7),
            length(0.1, 0.7)
        )
            .prop_map(|(c, q, su, sv)| {
                let (u, v) = (q * Vec3::X * su, q * Vec3::Y * sv);
                quad(c - u - v, c + u - v, c + u + v, c - u + v).into_node()
            }),
        (shape2(), length(0.05, 0.8)).prop_map(|(s, h)| s.extrude(h).into_node()),
        (shape2(), length(-0.5, 1.0)).prop_map(|(s, o)| s.revolve(o).into_node()),
    ]
}

/// fractal-core's 3D fractals as leaves (all but the Mandelbulb, see the crate docs above),
/// with random parameters and iteration counts kept small.
fn fractal() -> impl Strategy<Value = Node> {
    prop_oneof![
        (
            prop::array::uniform4(-0.8..0.8f64),
            any::<bool>(),
            -0.3..0.3f64,
            2u32..10
        )
            .prop_map(|(c, cube, slice, iterations)| {
                let power = if cube {
                    JuliaPower::Cube
                } else {
                    JuliaPower::Square
                };
                let j =
                    QuaternionJulia::new(fractal_core::Quaternion64::new(c[0], c[1], c[2], c[3]))
                        .expect("a finite c")
                        .with_power(power)
                        .with_slice(slice)
                        .expect("a finite slice")
                        .with_iterations(iterations)
                        .expect("iterations ≥ 1");
                Fractal::new(j).into_node()
            }),
        (prop_oneof![-3.0..-1.5f64, 1.5..3.0f64], 2u32..10).prop_map(|(scale, iterations)| {
            let m = Mandelbox::new(scale, 1.0, 0.5, 1.0)
                .expect("a valid scale")
                .with_iterations(iterations)
                .expect("iterations ≥ 1");
            Fractal::new(m).into_node()
        }),
        (any::<bool>(), 1u32..6, rotation()).prop_map(|(menger, iterations, q)| {
            let base = if menger {
                Kifs::menger_sponge()
            } else {
                Kifs::sierpinski_tetrahedron()
            };
            let k = base
                .with_rotation(q.as_dquat())
                .expect("a unit rotation")
                .with_iterations(iterations)
                .expect("iterations ≥ 1");
            Fractal::new(k).into_node()
        }),
    ]
}

/// Every operator over `inner` trees.
fn operator(inner: BoxedStrategy<Node>) -> impl Strategy<Value = Node> {
    let pair = (inner.clone(), inner.clone());
    prop_oneof![
        (
            inner.clone(),
            any::<u64>(),
            1u32..6,
            0.3f32..4.0,
            -0.2f32..0.2
        )
            .prop_map(|(s, seed, octaves, frequency, amplitude)| s
                .displace_fbm(seed, octaves, frequency, amplitude)
                .into_node()),
        pair.clone().prop_map(|(a, b)| a.union(b).into_node()),
        pair.clone().prop_map(|(a, b)| a.intersect(b).into_node()),
        pair.clone().prop_map(|(a, b)| a.subtract(b).into_node()),
        (pair.clone(), length(0.01, 0.4), blend())
            .prop_map(|((a, b), k, m)| a.smooth_union_with(b, k, m).into_node()),
        (pair.clone(), length(0.01, 0.4), blend())
            .prop_map(|((a, b), k, m)| a.smooth_intersect_with(b, k, m).into_node()),
        (pair.clone(), length(0.01, 0.4), blend())
            .prop_map(|((a, b), k, m)| a.smooth_subtract_with(b, k, m).into_node()),
        (pair.clone(), length(0.01, 0.3)).prop_map(|((a, b), r)| a.chamfer_union(b, r).into_node()),
        (pair.clone(), length(0.01, 0.3))
            .prop_map(|((a, b), r)| a.chamfer_intersect(b, r).into_node()),
        (pair, length(0.01, 0.3)).prop_map(|((a, b), r)| a.chamfer_subtract(b, r).into_node()),
        (
            prop::collection::vec(inner.clone(), 1..5),
            length(0.01, 0.4),
            blend()
        )
            .prop_map(|(c, k, m)| SmoothUnionN::new(c, k, m)
                .expect("k > 0 and 1 to 4 children")
                .into_node()),
        (inner.clone(), vec3(-0.8, 0.8)).prop_map(|(s, o)| s.translate(o).into_node()),
        (inner.clone(), rotation()).prop_map(|(s, q)| s.rotate(q).into_node()),
        (inner.clone(), length(0.5, 2.0)).prop_map(|(s, f)| s.scale(f).into_node()),
        (inner.clone(), any::<[bool; 3]>()).prop_map(|(s, a)| s.mirror(BVec3::from(a)).into_node()),
        (inner.clone(), vec3(-1.0, 1.0), length(-0.5, 0.5))
            .prop_map(|(s, n, o)| s.symmetry(n, o).into_node()),
        (inner.clone(), vec3(0.8, 2.5), any::<[bool; 3]>()).prop_map(|(s, c, on)| {
            let c = Vec3::select(BVec3::from(on), c, Vec3::ZERO);
            s.repeat(c).into_node()
        }),
        (
            inner.clone(),
            vec3(0.8, 2.5),
            any::<[bool; 3]>(),
            [1u32..5, 1u32..5, 1u32..5]
        )
            .prop_map(|(s, c, on, n)| {
                let c = Vec3::select(BVec3::from(on), c, Vec3::ZERO);
                s.repeat_limited(c, n).into_node()
            }),
        (inner.clone(), vec3(0.0, 0.5)).prop_map(|(s, h)| s.elongate(h).into_node()),
        (inner.clone(), length(0.0, 0.3)).prop_map(|(s, r)| s.round(r).into_node()),
        (inner.clone(), length(0.01, 0.2)).prop_map(|(s, t)| s.onion(t).into_node()),
        (inner.clone(), length(-2.0, 2.0)).prop_map(|(s, k)| s.twist(k).into_node()),
        (inner.clone(), length(-1.2, 1.2)).prop_map(|(s, k)| s.bend(k).into_node()),
        (inner, vec3(0.0, 1.0)).prop_map(|(s, c)| s.colour(c).into_node()),
    ]
}

/// Random trees of depth at most 4 (a leaf has depth 1): a primitive or (one time in
/// eight) a fractal at the leaves.
fn tree() -> impl Strategy<Value = Node> {
    prop_oneof![7 => primitive(), 1 => fractal()]
        .prop_recursive(3, 48, 3, |inner| operator(inner.boxed()))
}

/// A small random grid over roughly [−2, 2.5]³.
fn grid() -> impl Strategy<Value = Grid3> {
    (
        [-2.0f64..-0.5, -2.0f64..-0.5, -2.0f64..-0.5],
        [0.1f64..0.7, 0.1f64..0.7, 0.1f64..0.7],
        [2u32..8, 2u32..8, 2u32..8],
    )
        .prop_map(|(origin, spacing, dims)| Grid3 {
            origin,
            spacing,
            dims,
        })
}

fn cases(default: u32) -> u32 {
    if std::env::var_os("PROPTEST_CASES").is_some() {
        Config::default().cases
    } else {
        default
    }
}

#[test]
fn random_scene_trees_match_the_cpu() {
    let Some(gpu) = common::gpu() else {
        return;
    };
    let config = Config {
        cases: cases(128),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "tests/sdf.proptest-regressions",
        ))),
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let worst = Mutex::new((0.0f64, String::new()));
    let samples = Mutex::new(0usize);
    // Depth histogram and node kinds seen, to show what the run covered.
    let depths = Mutex::new([0usize; 5]);
    let kinds = Mutex::new(std::collections::BTreeMap::<String, usize>::new());
    let result = runner.run(&(tree(), grid()), |(node, grid)| {
        prop_assert!(node.depth() <= 4);
        depths.lock().expect("not poisoned")[node.depth()] += 1;
        count_kinds(&node, &mut kinds.lock().expect("not poisoned"));
        let scene = Scene::new(node).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let kernel =
            SceneKernel::new(&gpu, &scene).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let g = kernel
            .grid(&grid)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let c = cpu_grid(&scene, &grid);
        let (d, i) = max_difference(&g, &c);
        *samples.lock().expect("not poisoned") += g.len();
        {
            let mut w = worst.lock().expect("not poisoned");
            if d > w.0 {
                *w = (
                    d,
                    format!(
                        "{} nodes, root {}",
                        scene.root().node_count(),
                        kind(scene.root())
                    ),
                );
            }
        }
        prop_assert!(
            d <= TOLERANCE,
            "|Δ| = {d:e} at {:?}: GPU {} CPU {}",
            point_of(&grid, i),
            g[i],
            c[i]
        );
        Ok(())
    });
    let (d, what) = worst.into_inner().expect("not poisoned");
    eprintln!(
        "random scene trees (depth ≤ 4): {} cases, {} samples, max |GPU − CPU| = {d:.3e} ({what})",
        runner.config().cases,
        samples.into_inner().expect("not poisoned"),
    );
    let kinds = kinds.into_inner().expect("not poisoned");
    eprintln!(
        "  trees by depth 1..4: {:?}; {} node kinds seen: {kinds:?}",
        &depths.into_inner().expect("not poisoned")[1..],
        kinds.len()
    );
    record(d, "random scene trees");
    if let Err(e) = result {
        panic!("{e}");
    }
}

fn count_kinds(node: &Node, kinds: &mut std::collections::BTreeMap<String, usize>) {
    let mut k = kind(node);
    if let Node::Extrude(e) = node {
        k = format!("{k}({})", shape_kind(e.shape()));
    }
    if let Node::Revolve(r) = node {
        k = format!("{k}({})", shape_kind(r.shape()));
    }
    *kinds.entry(k).or_default() += 1;
    for c in node.children() {
        count_kinds(c, kinds);
    }
}

fn shape_kind(s: &Shape2) -> &'static str {
    match s {
        Shape2::Circle(_) => "Circle",
        Shape2::Rectangle(_) => "Rectangle",
        Shape2::Segment(_) => "Segment",
        Shape2::Polygon(_) => "Polygon",
    }
}

fn kind(node: &Node) -> String {
    let s = format!("{node:?}");
    s.split(|c: char| !c.is_alphanumeric())
        .next()
        .unwrap_or("")
        .to_owned()
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(96),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "tests/sdf.proptest-regressions",
        ))),
        ..ProptestConfig::default()
    })]

    /// Random trees compile to modules naga parses and validates (no adapter needed).
    #[test]
    fn random_scene_trees_compile_to_valid_wgsl(node in tree()) {
        let scene = Scene::new(node).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let shader = compile_scene(&scene).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let source = shader.source();
        common::checked_module(source).map_err(TestCaseError::fail)?;
        prop_assert_eq!(shader.node_count(), scene.root().node_count());
    }
}

// ---- the Mandelbulb ----------------------------------------------------------------------

#[test]
fn mandelbulb_scenes_match_the_cpu_within_its_bound() {
    let Some(gpu) = common::gpu() else {
        return;
    };
    let grid = Grid3::cube(-1.4, 1.5, 15);
    let shift = Vec3::new(0.2, -0.1, 0.0);
    let (mut worst, mut absolute, mut boundary, mut points) = (0.0f64, 0.0f64, 0usize, 0usize);
    for (power, strict) in [(8.0, true), (3.0, true), (5.5, false)] {
        let m = Mandelbulb::new(power)
            .expect("a valid power")
            .with_strict_derivative(strict);
        let alone = Fractal::new(m).into_node();
        let in_a_tree = Fractal::new(m)
            .translate(shift)
            .union(sphere(0.3).translate(Vec3::new(1.2, 0.0, 0.0)))
            .into_node();
        for (offset, node) in [(Vec3::ZERO, alone), (shift, in_a_tree)] {
            let scene = Scene::new(node).expect("a valid scene");
            let kernel = SceneKernel::new(&gpu, &scene).expect("compiles");
            let g = kernel.grid(&grid).expect("evaluates");
            for (p, g) in grid.points().into_iter().zip(g) {
                points += 1;
                let c = scene.distance(Vec3::from(p));
                let diff = (f64::from(c) - f64::from(g)).abs();
                let d = diff / f64::from(c.abs()).max(1.0);
                if d <= MANDELBULB_TOLERANCE {
                    worst = worst.max(d);
                    absolute = absolute.max(diff);
                    continue;
                }
                let local = (Vec3::from(p) - offset).to_array();
                assert!(
                    common::on_a_level_boundary(&m, local),
                    "power {power} at {p:?}: CPU {c}, GPU {g}"
                );
                boundary += 1;
            }
        }
    }
    eprintln!(
        "Mandelbulb scenes: {points} points, max |Δ| / max(1, |d|) = {worst:.3e} (absolute \
         {absolute:.3e}) away from level boundaries; {boundary} points on one beyond the bound"
    );
}

// ---- point lists, tiling ----------------------------------------------------------------

fn mixed_scene() -> Scene {
    let (_, scene) = scenes::every_kind()
        .into_iter()
        .find(|(name, _)| name == "deep mixed tree")
        .expect("the deep mixed tree is a fixed scene");
    scene
}

#[test]
fn point_lists_match_the_cpu_and_the_grid() {
    let Some(gpu) = common::gpu() else {
        return;
    };
    // The mixed tree, and the fixed trees with fractals and with noise (the point kernel
    // sets the noise guard's zero from its own uniform).
    let fixed = scenes::every_kind();
    let named = |name: &str| {
        fixed
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, s)| s.clone())
            .expect("a fixed scene")
    };
    for scene in [
        mixed_scene(),
        named("fractals in a tree"),
        named("displace in a tree"),
    ] {
        let kernel = SceneKernel::new(&gpu, &scene).expect("compiles");
        let grid = Grid3::cube(-1.3, 1.4, 9);
        let points: Vec<Vec3> = grid.points().into_iter().map(Vec3::from).collect();
        let from_points = kernel.points(&points).expect("points evaluate");
        let from_grid = kernel.grid(&grid).expect("grid evaluates");
        let cpu: Vec<f32> = points.iter().map(|&p| scene.distance(p)).collect();
        let (d, _) = max_difference(&from_points, &cpu);
        eprintln!(
            "point list of {} points: max |GPU − CPU| = {d:.3e}",
            points.len()
        );
        record(d, "point list");
        assert!(d <= TOLERANCE, "{d:e}");
        let (dg, _) = max_difference(&from_points, &from_grid);
        assert!(dg <= TOLERANCE, "points and grid differ by {dg:e}");
        assert!(kernel.points(&[]).expect("empty").is_empty());
    }
}

#[test]
fn tiles_give_the_same_bits() {
    let Some(gpu) = common::gpu() else {
        return;
    };
    let scene = mixed_scene();
    let whole = SceneKernel::new(&gpu, &scene).expect("compiles");
    let tiny = SceneKernel::new(&gpu, &scene)
        .expect("compiles")
        .with_tile_bytes(1);
    let grid = Grid3 {
        origin: [-1.2, -1.1, -1.0],
        spacing: [0.23, 0.19, 0.21],
        dims: [11, 7, 13],
    };
    let bits = |v: Vec<f32>| v.into_iter().map(f32::to_bits).collect::<Vec<_>>();
    assert_eq!(
        bits(whole.grid(&grid).expect("one tile")),
        bits(tiny.grid(&grid).expect("one slice per tile"))
    );
    let points: Vec<Vec3> = (0..200)
        .map(|i| Vec3::new(i as f32 * 0.013 - 1.3, (i as f32 * 0.7).sin(), 0.4))
        .collect();
    assert_eq!(
        bits(whole.points(&points).expect("one tile")),
        bits(tiny.points(&points).expect("one point per tile"))
    );
}

// ---- bad input --------------------------------------------------------------------------

#[test]
fn fractal_and_noise_sources_are_included_only_when_needed() {
    let has = |scene: &Scene| {
        let shader = compile_scene(scene).expect("compiles");
        let f = shader.functions();
        (f.contains("fn fractal_distance("), f.contains("fn perlin("))
    };
    let plain = Scene::new(sphere(1.0).into_node()).expect("valid");
    assert_eq!(has(&plain), (false, false));
    let bulb: Fractal3d = Mandelbulb::default().into();
    let fractal = Scene::new(
        sphere(1.0)
            .union(Fractal::new(bulb).translate(Vec3::X))
            .into_node(),
    )
    .expect("valid");
    assert_eq!(has(&fractal), (true, false));
    let noisy = Scene::new(sphere(1.0).displace_fbm(1, 3, 2.0, 0.1).into_node()).expect("valid");
    assert_eq!(has(&noisy), (false, true));
    let both = Scene::new(
        Fractal::new(Kifs::menger_sponge())
            .displace_fbm(1, 2, 2.0, 0.05)
            .into_node(),
    )
    .expect("valid");
    assert_eq!(has(&both), (true, true));
    // Several fractal nodes share the one copy of the estimators.
    let two = compile_scene(
        &Scene::new(
            Fractal::new(Kifs::menger_sponge())
                .union(Fractal::new(Kifs::sierpinski_tetrahedron()))
                .into_node(),
        )
        .expect("valid"),
    )
    .expect("compiles");
    assert_eq!(two.functions().matches("fn fractal_distance(").count(), 1);
    assert_eq!(two.node_count(), 3);
}

#[test]
fn empty_oversized_and_non_finite_grids() {
    let Some(gpu) = common::gpu() else {
        return;
    };
    let kernel = SceneKernel::new(&gpu, &Scene::new(sphere(1.0).into_node()).expect("valid"))
        .expect("compiles");
    let empty = Grid3 {
        origin: [0.0; 3],
        spacing: [1.0; 3],
        dims: [0, 5, 5],
    };
    assert_eq!(kernel.grid(&empty), Ok(Vec::new()));
    // 2³⁰ points: refused from the sizes alone, before anything is allocated.
    let huge = Grid3::cube(-1.0, 1.0, 1024);
    assert_eq!(
        kernel.grid(&huge),
        Err(Error::LimitExceeded {
            what: "scene grid points",
            requested: 1 << 30,
            limit: MAX_SCENE_SAMPLES,
        })
    );
    let wide = Grid3 {
        origin: [0.0; 3],
        spacing: [1.0; 3],
        dims: [u32::MAX, 1, 1],
    };
    assert!(matches!(
        kernel.grid(&wide),
        Err(Error::LimitExceeded { .. })
    ));
    let overflowing = Grid3 {
        origin: [0.0; 3],
        spacing: [1.0; 3],
        dims: [u32::MAX; 3],
    };
    assert!(matches!(
        kernel.grid(&overflowing),
        Err(Error::LimitExceeded {
            requested: u64::MAX,
            ..
        })
    ));
    let nan = Grid3 {
        origin: [f64::NAN, 0.0, 0.0],
        spacing: [1.0; 3],
        dims: [2, 2, 2],
    };
    assert!(matches!(kernel.grid(&nan), Err(Error::Unsupported(_))));
    let overflow = Grid3 {
        origin: [0.0; 3],
        spacing: [1e300, 1.0, 1.0],
        dims: [2, 2, 2],
    };
    assert!(matches!(kernel.grid(&overflow), Err(Error::Unsupported(_))));
}
