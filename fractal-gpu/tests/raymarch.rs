//! The GPU ray marcher against fractal-sdf's [`render`]: generated shaders validated by naga
//! for every node kind (no adapter needed), image parity on fixed scenes (primitives, CSG,
//! smooth blends, domain repetition and deformations, every colour mode, fog, point
//! lights), a proptest over cameras and scenes, a golden image, and bad input.
//!
//! Images must agree with the tolerances: in every channel the mean absolute
//! difference at most 1/255, and at least 99% of the pixels within 2/255 in every channel.
//! The measured numbers are printed (`cargo test -- --nocapture`).
//!
//! The golden `tests/golden/raymarch_scene.png` is the CPU renderer's output at fixed
//! settings, pinned for stability: the test checks that the CPU still makes it (within the
//! same tolerances) and that the GPU does. `FRACTAL_GPU_BLESS=1` rewrites it from the CPU.
//!
//! Without an adapter the GPU tests say they were skipped and pass, unless
//! `FRACTAL_GPU_REQUIRE=1` is set.

mod common;
mod scenes;

use common::images;
use fractal_core::{CosinePalette, RgbaImage};
use fractal_gpu::{Error, GpuContext, SceneRenderer, compile_raymarch};
use fractal_sdf::{
    AoSettings, Blend, Camera, ColourMode, Fog, IntoNode, Light, MAX_LIGHTS, MarchSettings, Node,
    RenderSettings, Scene, SdfExt, ShadowSettings, ToneMapping, capsule, cuboid, plane, render,
    rounded_box, sphere, torus,
};
use glam::{BVec3, Quat, Vec3};
use proptest::test_runner::{Config, TestCaseError, TestRunner};

/// The size of the parity images.
const W: u32 = 96;
const H: u32 = 64;

use common::validate;

/// Every fixed scene of tests/scenes (every node kind the compiler supports), and the
/// coloured scenes of the parity tests, compile to ray marchers that naga validates.
#[test]
fn generated_raymarch_shaders_validate() {
    let mut all = scenes::every_kind();
    for (name, node) in coloured_scenes() {
        all.push((name.to_owned(), Scene::new(node).expect("valid")));
    }
    for (name, estimator, iterations) in estimators() {
        for colouring in [
            fractal_sdf::FractalColouring::Iterations {
                palette: PALETTE,
                iterations,
            },
            fractal_sdf::FractalColouring::Trap {
                palette: PALETTE,
                scale: 1.5,
            },
        ] {
            let node = fractal_sdf::Fractal::new(estimator).with_colouring(colouring);
            let scene = Scene::new(node.into_node()).expect("valid");
            all.push((format!("{name}, {colouring:?}"), scene));
        }
    }
    for (name, scene) in &all {
        let shader = compile_raymarch(scene).unwrap_or_else(|e| panic!("{name}: {e}"));
        let m = validate(name, shader.source());
        let entries: Vec<&str> = m.entry_points.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(entries, ["raymarch_pixels"], "{name}");
    }
    eprintln!("{} ray-marching shaders validated", all.len());
}

/// The parity scenes: colours under every operator kind that picks or blends them.
fn coloured_scenes() -> Vec<(&'static str, Node)> {
    let red = Vec3::new(0.9, 0.15, 0.1);
    let green = Vec3::new(0.2, 0.8, 0.25);
    let blue = Vec3::new(0.15, 0.3, 0.9);
    let gold = Vec3::new(0.95, 0.75, 0.2);
    let ground = plane(Vec3::Y, 1.0).colour(Vec3::new(0.6, 0.6, 0.55));
    vec![
        (
            "primitives",
            sphere(0.7)
                .colour(red)
                .translate(Vec3::new(-1.1, 0.0, 0.0))
                .union(
                    cuboid(Vec3::new(0.45, 0.6, 0.4))
                        .colour(green)
                        .rotate(Quat::from_rotation_y(0.6)),
                )
                .union(
                    torus(0.5, 0.18)
                        .colour(blue)
                        .rotate(Quat::from_rotation_x(1.1))
                        .translate(Vec3::new(1.2, 0.1, 0.0)),
                )
                .union(ground)
                .into_node(),
        ),
        (
            "csg",
            rounded_box(Vec3::splat(0.8), 0.1)
                .colour(gold)
                .subtract(sphere(0.95).colour(blue))
                .intersect(sphere(1.25).colour(green))
                .chamfer_union(
                    capsule(Vec3::new(-1.5, -0.6, 0.0), Vec3::new(1.5, 0.6, 0.0), 0.15).colour(red),
                    0.1,
                )
                .into_node(),
        ),
        (
            "smooth",
            sphere(0.6)
                .colour(red)
                .translate(Vec3::new(-0.5, 0.0, 0.0))
                .smooth_union_with(
                    sphere(0.55)
                        .colour(blue)
                        .translate(Vec3::new(0.45, 0.2, 0.0)),
                    0.4,
                    Blend::Quadratic,
                )
                .smooth_union_with(
                    torus(0.7, 0.12)
                        .colour(green)
                        .translate(Vec3::new(0.0, -0.5, 0.0)),
                    0.3,
                    Blend::Cubic,
                )
                .smooth_subtract_with(
                    sphere(0.35)
                        .colour(gold)
                        .translate(Vec3::new(0.0, 0.4, 0.5)),
                    0.15,
                    Blend::Circular,
                )
                .smooth_intersect_with(sphere(1.3).colour(gold), 0.2, Blend::Exponential)
                .into_node(),
        ),
        (
            "repetition",
            sphere(0.3)
                .colour(gold)
                .repeat_limited(Vec3::new(0.9, 0.0, 0.9), [3, 1, 3])
                .union(
                    cuboid(Vec3::new(0.15, 0.8, 0.15))
                        .colour(red)
                        .twist(1.2)
                        .translate(Vec3::new(0.0, 0.9, 0.0)),
                )
                .union(
                    sphere(0.2)
                        .colour(blue)
                        .translate(Vec3::new(1.6, 0.0, 0.4))
                        .mirror(BVec3::new(true, false, false))
                        .repeat(Vec3::new(0.0, 0.0, 1.2))
                        .intersect(cuboid(Vec3::new(3.0, 3.0, 1.8))),
                )
                .into_node(),
        ),
    ]
}

/// A camera that sees the scenes, 40° vertical field of view.
fn camera(eye: Vec3) -> Camera {
    Camera::look_at(eye, Vec3::new(0.0, 0.1, 0.0), Vec3::Y, 40.0).expect("a valid camera")
}

/// Whether the GPU's image agrees with the CPU's within the tolerances of
/// [`common::images`]; prints the measurements.
fn agree(name: &str, gpu: &RgbaImage, cpu: &RgbaImage) -> Result<(), String> {
    images::verdict(name, "GPU against CPU", gpu, cpu).map(|_| ())
}

/// How many pixels of `image` differ from the background (so that a test sees the scene).
fn covered(image: &RgbaImage, settings: &RenderSettings) -> usize {
    let bg = settings.tone.to_rgba8(settings.background);
    image
        .as_bytes()
        .chunks_exact(4)
        .filter(|p| *p != bg.as_slice())
        .count()
}

/// Renders `node` on both sides at `W` × `H` and checks them.
fn parity(name: &str, node: Node, camera: &Camera, settings: &RenderSettings) {
    let Some(gpu) = common::gpu() else { return };
    let scene = Scene::new(node).expect("a valid scene");
    parity_at(&gpu, name, &scene, camera, settings, (W, H), W * H / 10);
}

/// Renders `scene` on both sides at `size`, checks that more than `min_seen` pixels show
/// it, and that the two images agree.
fn parity_at(
    gpu: &GpuContext,
    name: &str,
    scene: &Scene,
    camera: &Camera,
    settings: &RenderSettings,
    (w, h): (u32, u32),
    min_seen: u32,
) {
    let renderer = SceneRenderer::new(gpu, scene).expect("the scene compiles");
    let got = renderer
        .render(camera, settings, w, h)
        .expect("the GPU renders");
    let want = render(scene, camera, settings, w, h).expect("the CPU renders");
    let seen = covered(&want, settings);
    assert!(
        seen > min_seen as usize,
        "{name}: the scene covers only {seen} pixels"
    );
    agree(name, &got, &want).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn coloured_scenes_match_the_cpu() {
    let settings = RenderSettings::default();
    for (name, node) in coloured_scenes() {
        parity(name, node, &camera(Vec3::new(1.5, 2.0, 4.5)), &settings);
    }
}

/// Each node kind alone (grey, default lights, shadows and occlusion); the scenes of
/// tests/scenes are about 2 units across. The noise displacements are the slowest to
/// compile, since the driver inlines the noise at every call of the distance: 80 to 90 s
/// for all five on lavapipe without Mesa's shader cache, since the tetrahedral normal
/// became a loop (142 s before).
#[test]
fn every_kind_of_node_matches_the_cpu() {
    let Some(gpu) = common::gpu() else { return };
    let settings = RenderSettings::default();
    let cam = camera(Vec3::new(2.0, 2.2, 4.0));
    for (name, scene) in scenes::every_kind() {
        parity_at(&gpu, &name, &scene, &cam, &settings, (48, 32), 48);
    }
}

#[test]
fn colour_modes_fog_and_point_lights_match_the_cpu() {
    let node = coloured_scenes().swap_remove(2).1;
    let cam = camera(Vec3::new(-1.0, 1.5, 4.0));
    let base = RenderSettings::default();
    let cases = [
        (
            "normals",
            RenderSettings {
                colour_mode: ColourMode::Normals,
                ..base.clone()
            },
        ),
        (
            "steps",
            RenderSettings {
                colour_mode: ColourMode::Steps {
                    palette: CosinePalette {
                        a: [0.5; 3],
                        b: [0.5; 3],
                        c: [1.0; 3],
                        d: [0.0, 0.33, 0.67],
                    },
                    scale: 1.0 / 64.0,
                },
                ..base.clone()
            },
        ),
        (
            "fog, point light, clamp tone, plain sphere tracing",
            RenderSettings {
                march: MarchSettings {
                    over_relaxation: 1.0,
                    ..MarchSettings::default()
                },
                lights: vec![
                    Light::Point {
                        position: Vec3::new(2.0, 3.0, 2.0),
                        colour: Vec3::new(1.0, 0.9, 0.8),
                        intensity: 12.0,
                    },
                    Light::Directional {
                        direction: Vec3::new(-0.3, 1.0, 0.2),
                        colour: Vec3::ONE,
                        intensity: 0.5,
                    },
                ],
                fog: Some(Fog {
                    density: 0.15,
                    colour: Vec3::new(0.5, 0.55, 0.6),
                }),
                tone: ToneMapping::Clamp { gamma: 2.2 },
                shadows: Some(ShadowSettings {
                    softness: 8.0,
                    ..ShadowSettings::default()
                }),
                ao: Some(AoSettings {
                    taps: 8,
                    ..AoSettings::default()
                }),
                ..base.clone()
            },
        ),
        (
            "no shadows, no occlusion",
            RenderSettings {
                shadows: None,
                ao: None,
                ..base.clone()
            },
        ),
    ];
    for (name, settings) in cases {
        parity(name, node.clone(), &cam, &settings);
    }
}

#[test]
fn tiles_do_not_change_the_image() {
    let Some(gpu) = common::gpu() else { return };
    let scene = Scene::new(coloured_scenes().swap_remove(0).1).expect("valid");
    let cam = camera(Vec3::new(1.5, 2.0, 4.5));
    let settings = RenderSettings::default();
    let whole = SceneRenderer::new(&gpu, &scene)
        .expect("compiles")
        .render(&cam, &settings, W, H)
        .expect("renders");
    let tiled = SceneRenderer::new(&gpu, &scene)
        .expect("compiles")
        .with_tile_pixels(u64::from(W) * 5)
        .render(&cam, &settings, W, H)
        .expect("renders");
    assert_eq!(whole.as_bytes(), tiled.as_bytes());
}

#[test]
fn cameras_and_scenes_match_the_cpu() {
    let Some(gpu) = common::gpu() else { return };
    let scenes = coloured_scenes();
    let renderers: Vec<(&str, Scene, SceneRenderer)> = scenes
        .into_iter()
        .map(|(name, node)| {
            let scene = Scene::new(node).expect("valid");
            let r = SceneRenderer::new(&gpu, &scene).expect("compiles");
            (name, scene, r)
        })
        .collect();
    let settings = RenderSettings::default();
    let mut runner = TestRunner::new(Config {
        failure_persistence: None,
        ..Config::with_cases(6)
    });
    let strategy = (
        0..renderers.len(),
        0.0f32..core::f32::consts::TAU,
        0.3f32..2.5,
        3.5f32..6.0,
    );
    runner
        .run(&strategy, |(i, azimuth, height, radius)| {
            let (name, scene, renderer) = &renderers[i];
            let eye = Vec3::new(radius * azimuth.cos(), height, radius * azimuth.sin());
            let cam = camera(eye);
            let got = renderer
                .render(&cam, &settings, 48, 32)
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            let want = render(scene, &cam, &settings, 48, 32)
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            agree(&format!("{name} from {eye}"), &got, &want).map_err(TestCaseError::fail)
        })
        .unwrap_or_else(|e| panic!("{e}"));
}

// ---------------------------------------------------------------------------------------
// The golden image.

/// The golden scene: the "primitives" scene (coloured sphere, box, torus on a ground plane)
/// at the default render settings, 96 × 64.
#[test]
fn the_golden_image_is_made_by_the_cpu_and_the_gpu() {
    let name = "raymarch_scene";
    let scene = Scene::new(coloured_scenes().swap_remove(0).1).expect("valid");
    let cam = camera(Vec3::new(1.5, 2.0, 4.5));
    let settings = RenderSettings::default();
    let cpu = render(&scene, &cam, &settings, W, H).expect("the CPU renders");
    if images::bless() {
        images::write_golden(name, &cpu);
    }
    let golden = images::read_golden(name);
    images::verdict(name, "CPU against the golden", &cpu, &golden)
        .unwrap_or_else(|e| panic!("{e}"));
    let Some(gpu) = common::gpu() else { return };
    let got = SceneRenderer::new(&gpu, &scene)
        .expect("compiles")
        .render(&cam, &settings, W, H)
        .expect("the GPU renders");
    images::verdict(name, "GPU against the golden", &got, &golden)
        .unwrap_or_else(|e| panic!("{e}"));
}

// ---------------------------------------------------------------------------------------
// Bad input.

#[test]
fn bad_sizes_and_settings_are_errors() {
    let Some(gpu) = common::gpu() else { return };
    let scene = Scene::new(sphere(1.0).into_node()).expect("valid");
    let r = SceneRenderer::new(&gpu, &scene).expect("compiles");
    let cam = Camera::default();
    let ok = RenderSettings::default();
    for (w, h) in [(0, 10), (10, 0), (4097, 4096), (u32::MAX, u32::MAX)] {
        match r.render(&cam, &ok, w, h) {
            Err(Error::Sdf(fractal_sdf::Error::InvalidSize { .. })) => {}
            other => panic!("{w} × {h}: expected InvalidSize, got {other:?}"),
        }
    }
    let bad = [
        RenderSettings {
            march: MarchSettings {
                epsilon: -1.0,
                ..MarchSettings::default()
            },
            ..ok.clone()
        },
        RenderSettings {
            march: MarchSettings {
                max_steps: 0,
                ..MarchSettings::default()
            },
            ..ok.clone()
        },
        RenderSettings {
            lights: vec![ok.lights[0]; MAX_LIGHTS + 1],
            ..ok.clone()
        },
        RenderSettings {
            normal_step: f32::NAN,
            ..ok.clone()
        },
        RenderSettings {
            background: Vec3::new(-1.0, 0.0, 0.0),
            ..ok.clone()
        },
        RenderSettings {
            tone: ToneMapping::Reinhard {
                exposure: 1.0,
                gamma: 0.0,
            },
            ..ok.clone()
        },
    ];
    for s in &bad {
        let want = s.validate().expect_err("invalid settings");
        match r.render(&cam, s, 16, 16) {
            // Debug forms: NaN parameters do not compare equal.
            Err(Error::Sdf(e)) => assert_eq!(format!("{e:?}"), format!("{want:?}")),
            other => panic!("expected {want:?}, got {other:?}"),
        }
    }
}

/// The palette of the fractal colourings below (Quilez's rainbow-ish cosine palette).
const PALETTE: CosinePalette = CosinePalette {
    a: [0.5; 3],
    b: [0.5; 3],
    c: [1.0; 3],
    d: [0.0, 0.33, 0.67],
};

/// Each estimator of fractal-core as a node, with its iteration count: the scenes of
/// tests/scenes' `fractals` without the CSG, the Mandelbulb last.
fn estimators() -> Vec<(&'static str, fractal_sdf::Fractal3d, u32)> {
    use fractal_core::{JuliaPower, Kifs, Mandelbox, Mandelbulb, Quaternion64, QuaternionJulia};
    let julia = QuaternionJulia::new(Quaternion64::new(-0.2, 0.6, 0.2, 0.0))
        .expect("a valid Julia set")
        .with_iterations(10)
        .expect("valid iterations");
    let cube_julia = QuaternionJulia::new(Quaternion64::new(-0.5, 0.3, 0.1, 0.2))
        .expect("a valid Julia set")
        .with_power(JuliaPower::Cube)
        .with_slice(0.1)
        .expect("a valid slice");
    let mandelbox = Mandelbox::new(2.0, 1.0, 0.5, 1.0).expect("a valid Mandelbox");
    let negative_box = Mandelbox::new(-2.0, 1.0, 0.5, 1.0)
        .expect("a valid Mandelbox")
        .with_iterations(10)
        .expect("valid iterations");
    let rotated = Kifs::menger_sponge()
        .with_rotation(glam::DQuat::from_axis_angle(
            glam::DVec3::new(0.3, 0.5, 0.8).normalize(),
            0.4,
        ))
        .expect("a valid rotation");
    let bulb = Mandelbulb::default();
    vec![
        (
            "quaternion Julia (square)",
            julia.into(),
            julia.iterations(),
        ),
        (
            "quaternion Julia (cube)",
            cube_julia.into(),
            cube_julia.iterations(),
        ),
        (
            "Mandelbox (scale 2)",
            mandelbox.into(),
            mandelbox.iterations(),
        ),
        (
            "Mandelbox (scale −2)",
            negative_box.into(),
            negative_box.iterations(),
        ),
        (
            "Menger sponge (rotated)",
            rotated.into(),
            rotated.iterations(),
        ),
        (
            "Sierpinski tetrahedron",
            Kifs::sierpinski_tetrahedron().into(),
            Kifs::sierpinski_tetrahedron().iterations(),
        ),
        ("mandelbulb", bulb.into(), bulb.iterations()),
    ]
}

/// Fractal nodes coloured by iteration count and by orbit trap (`Fractal::surface` from
/// `DistanceEstimator::estimate`), each estimator alone and one inside CSG, against the CPU.
#[test]
fn fractal_colourings_match_the_cpu() {
    use fractal_sdf::{Fractal, FractalColouring};
    let Some(gpu) = common::gpu() else { return };
    let settings = RenderSettings::default();
    let cam = camera(Vec3::new(2.0, 2.2, 4.0));
    for (name, estimator, iterations) in estimators() {
        let colourings = [
            (
                "iterations",
                FractalColouring::Iterations {
                    palette: PALETTE,
                    iterations,
                },
            ),
            (
                "trap",
                FractalColouring::Trap {
                    palette: PALETTE,
                    scale: 1.5,
                },
            ),
        ];
        for (how, colouring) in colourings {
            let node = Fractal::new(estimator)
                .with_colouring(colouring)
                .into_node();
            let name = format!("{name}, by {how}");
            let scene = Scene::new(node).expect("a valid scene");
            parity_at(&gpu, &name, &scene, &cam, &settings, (48, 32), 48);
        }
    }
    // Inside CSG: the colour passes through the operators that pick it.
    let sponge = Fractal::new(fractal_sdf::Fractal3d::from(
        fractal_core::Kifs::menger_sponge(),
    ))
    .with_colouring(FractalColouring::Trap {
        palette: PALETTE,
        scale: 2.0,
    });
    let node = sponge
        .scale(0.9)
        .intersect(sphere(1.2))
        .union(sphere(0.3).translate(Vec3::new(1.2, 0.0, 0.0)))
        .into_node();
    parity(
        "Menger sponge by trap in CSG",
        node,
        &camera(Vec3::new(2.0, 2.2, 4.0)),
        &settings,
    );
}

/// The colourings by iteration count and orbit trap, which the ray marcher once refused,
/// compile to a surface that runs the estimator's `estimate` and samples the palette (its
/// constants the palette's f32 bits). A non-finite trap scale never reaches the compiler:
/// fractal-sdf's `Scene::new` refuses it.
#[test]
fn fractal_colourings_compile_without_an_adapter() {
    let node = fractal_sdf::Fractal::new(fractal_core::Mandelbulb::default())
        .with_colouring(fractal_sdf::FractalColouring::Iterations {
            palette: PALETTE,
            iterations: 8,
        })
        .into_node();
    let scene = Scene::new(node).expect("valid");
    let shader = compile_raymarch(&scene).expect("the colouring compiles");
    let source = shader.source();
    assert!(source.contains("let e = fractal_estimate(p);"));
    assert!(source.contains(
        "rm_cosine_palette(f32(e.iterations) / 8.0f, vec3<f32>(0.5f, 0.5f, 0.5f), \
         vec3<f32>(0.5f, 0.5f, 0.5f), vec3<f32>(1.0f, 1.0f, 1.0f), vec3<f32>(0.0f, 0.33f, 0.67f))"
    ));
    let bad = fractal_sdf::Fractal::new(fractal_core::Mandelbulb::default())
        .with_colouring(fractal_sdf::FractalColouring::Trap {
            palette: PALETTE,
            scale: f32::INFINITY,
        })
        .into_node();
    assert!(Scene::new(bad).is_err());
}
