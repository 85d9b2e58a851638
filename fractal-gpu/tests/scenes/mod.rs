//! Fixed scenes of fractal-sdf's runtime graph, together covering every node kind the
//! compiler supports (each blend of each smooth operator, each 2D shape under extrusion and
//! revolution, repetition on one and on all axes, each 3D fractal of fractal-core, noise
//! displacement), shared by tests/wgsl.rs (naga validation) and tests/sdf.rs (GPU parity per
//! kind). The scenes whose names start with `mandelbulb` hold a Mandelbulb, whose parity
//! bound is its own (tests/sdf.rs).
#![allow(dead_code, reason = "each test file uses a part")]

use core::f32::consts::{FRAC_PI_3, FRAC_PI_4};

use fractal_core::{JuliaPower, Kifs, Mandelbox, Mandelbulb, Quaternion64, QuaternionJulia};
use fractal_noise::Octaves;
use fractal_sdf::{
    Blend, FbmDisplacement, Fractal, IntoNode, Node, Scene, Sdf2Ext, SdfExt, SmoothUnionN,
    box_frame, capped_cone, capped_cylinder, capped_torus, capsule, circle, cone, cuboid, cylinder,
    ellipsoid, hex_prism, link, octahedron, plane, polygon, quad, rectangle, round_cone,
    rounded_box, rounded_cylinder, segment2, sphere, torus, tri_prism, triangle,
};
use glam::{BVec3, Quat, Vec2, Vec3};

/// One scene per primitive (3D, and each 2D shape extruded and revolved).
pub(crate) fn primitives() -> Vec<(&'static str, Node)> {
    let star = polygon(vec![
        Vec2::new(0.9, 0.0),
        Vec2::new(0.25, 0.3),
        Vec2::new(0.1, 0.85),
        Vec2::new(-0.35, 0.2),
        Vec2::new(-0.8, -0.3),
        Vec2::new(0.05, -0.25),
        Vec2::new(0.3, -0.9),
    ]);
    vec![
        ("sphere", sphere(0.9).into_node()),
        ("cuboid", cuboid(Vec3::new(0.8, 0.5, 0.3)).into_node()),
        (
            "rounded box",
            rounded_box(Vec3::new(0.8, 0.6, 0.5), 0.2).into_node(),
        ),
        (
            "box frame",
            box_frame(Vec3::new(0.9, 0.7, 0.6), 0.1).into_node(),
        ),
        ("torus", torus(0.8, 0.25).into_node()),
        ("capped torus", capped_torus(2.2, 0.8, 0.2).into_node()),
        ("link", link(0.4, 0.5, 0.15).into_node()),
        ("cylinder", cylinder(0.6).into_node()),
        ("capped cylinder", capped_cylinder(0.7, 0.5).into_node()),
        (
            "rounded cylinder",
            rounded_cylinder(0.6, 0.15, 0.7).into_node(),
        ),
        ("cone", cone(FRAC_PI_3 * 0.5, 1.2).into_node()),
        ("capped cone", capped_cone(0.7, 0.8, 0.3).into_node()),
        ("round cone", round_cone(0.5, 0.2, 1.0).into_node()),
        (
            "capsule",
            capsule(Vec3::new(-0.5, -0.3, 0.1), Vec3::new(0.6, 0.4, -0.2), 0.3).into_node(),
        ),
        ("plane", plane(Vec3::new(0.3, 1.0, -0.2), 0.25).into_node()),
        ("hex prism", hex_prism(0.6, 0.5).into_node()),
        ("tri prism", tri_prism(0.8, 0.5).into_node()),
        ("octahedron", octahedron(0.9).into_node()),
        (
            "ellipsoid",
            ellipsoid(Vec3::new(0.9, 0.5, 0.35)).into_node(),
        ),
        (
            "triangle",
            triangle(
                Vec3::new(-0.8, -0.5, 0.1),
                Vec3::new(0.7, -0.3, -0.2),
                Vec3::new(0.1, 0.8, 0.3),
            )
            .into_node(),
        ),
        (
            "quad",
            quad(
                Vec3::new(-0.7, -0.6, 0.0),
                Vec3::new(0.8, -0.5, 0.1),
                Vec3::new(0.6, 0.7, 0.2),
                Vec3::new(-0.5, 0.6, 0.1),
            )
            .into_node(),
        ),
        ("extruded circle", circle(0.7).extrude(0.4).into_node()),
        (
            "extruded rectangle",
            rectangle(Vec2::new(0.7, 0.4)).extrude(0.3).into_node(),
        ),
        (
            "extruded segment",
            segment2(Vec2::new(-0.6, -0.2), Vec2::new(0.5, 0.4), 0.2)
                .extrude(0.5)
                .into_node(),
        ),
        ("extruded polygon", star.clone().extrude(0.4).into_node()),
        ("revolved circle", circle(0.3).revolve(0.7).into_node()),
        (
            "revolved rectangle",
            rectangle(Vec2::new(0.2, 0.5)).revolve(0.6).into_node(),
        ),
        (
            "revolved segment",
            segment2(Vec2::new(0.1, -0.5), Vec2::new(0.4, 0.5), 0.15)
                .revolve(0.3)
                .into_node(),
        ),
        (
            "revolved polygon",
            star.scale_2d(0.5).revolve(0.6).into_node(),
        ),
    ]
}

/// Scales a polygon's vertices (the 2D shapes have no scale operator).
trait Scale2d {
    fn scale_2d(self, s: f32) -> fractal_sdf::Polygon;
}

impl Scale2d for fractal_sdf::Polygon {
    fn scale_2d(self, s: f32) -> fractal_sdf::Polygon {
        polygon(self.vertices().iter().map(|v| *v * s).collect())
    }
}

fn a() -> Node {
    sphere(0.7).translate(Vec3::new(0.35, 0.1, 0.0)).into_node()
}

fn b() -> Node {
    cuboid(Vec3::new(0.5, 0.4, 0.6))
        .rotate(Quat::from_axis_angle(
            Vec3::new(1.0, 2.0, 0.5).normalize(),
            0.6,
        ))
        .into_node()
}

/// One scene per operator, over small children (each smooth operator with each blend).
pub(crate) fn operators() -> Vec<(String, Node)> {
    let mut out: Vec<(String, Node)> = vec![
        ("union".into(), a().union(b()).into_node()),
        ("intersection".into(), a().intersect(b()).into_node()),
        ("subtraction".into(), a().subtract(b()).into_node()),
        (
            "chamfer union".into(),
            a().chamfer_union(b(), 0.15).into_node(),
        ),
        (
            "chamfer intersection".into(),
            a().chamfer_intersect(b(), 0.15).into_node(),
        ),
        (
            "chamfer subtraction".into(),
            a().chamfer_subtract(b(), 0.15).into_node(),
        ),
        (
            "translate".into(),
            torus(0.6, 0.2)
                .translate(Vec3::new(0.2, -0.3, 0.4))
                .into_node(),
        ),
        (
            "rotate".into(),
            torus(0.6, 0.2)
                .rotate(Quat::from_axis_angle(
                    Vec3::new(0.3, 0.4, 0.8).normalize(),
                    1.1,
                ))
                .into_node(),
        ),
        ("scale".into(), octahedron(0.5).scale(1.7).into_node()),
        (
            "mirror".into(),
            sphere(0.4)
                .translate(Vec3::new(0.5, 0.3, -0.2))
                .mirror(BVec3::new(true, false, true))
                .into_node(),
        ),
        (
            "symmetry".into(),
            cuboid(Vec3::splat(0.3))
                .translate(Vec3::new(0.6, 0.2, 0.1))
                .symmetry(Vec3::new(1.0, 0.5, 0.2), 0.1)
                .into_node(),
        ),
        (
            "repeat (one axis)".into(),
            sphere(0.3)
                .translate(Vec3::new(0.2, 0.0, 0.0))
                .repeat(Vec3::new(1.0, 0.0, 0.0))
                .into_node(),
        ),
        (
            "repeat (three axes)".into(),
            cuboid(Vec3::splat(0.2))
                .repeat(Vec3::new(0.9, 0.7, 1.1))
                .into_node(),
        ),
        (
            "repeat limited".into(),
            sphere(0.25)
                .repeat_limited(Vec3::new(0.7, 0.6, 0.0), [3, 2, 4])
                .into_node(),
        ),
        (
            "elongate".into(),
            torus(0.5, 0.15)
                .elongate(Vec3::new(0.3, 0.2, 0.1))
                .into_node(),
        ),
        (
            "round".into(),
            cuboid(Vec3::splat(0.4)).round(0.15).into_node(),
        ),
        ("onion".into(), sphere(0.7).onion(0.08).into_node()),
        (
            "twist".into(),
            cuboid(Vec3::new(0.5, 0.8, 0.3)).twist(1.3).into_node(),
        ),
        (
            "bend".into(),
            cuboid(Vec3::new(0.8, 0.2, 0.3)).bend(0.9).into_node(),
        ),
        (
            "colour".into(),
            sphere(0.6).colour(Vec3::new(0.9, 0.2, 0.1)).into_node(),
        ),
    ];
    for blend in Blend::ALL {
        out.push((
            format!("smooth union ({blend:?})"),
            a().smooth_union_with(b(), 0.12, blend).into_node(),
        ));
        out.push((
            format!("smooth intersection ({blend:?})"),
            a().smooth_intersect_with(b(), 0.12, blend).into_node(),
        ));
        out.push((
            format!("smooth subtraction ({blend:?})"),
            a().smooth_subtract_with(b(), 0.12, blend).into_node(),
        ));
        let children = vec![
            sphere(0.4).translate(Vec3::new(-0.4, 0.0, 0.0)).into_node(),
            sphere(0.35).translate(Vec3::new(0.3, 0.2, 0.0)).into_node(),
            torus(0.5, 0.1).into_node(),
            cuboid(Vec3::splat(0.25))
                .translate(Vec3::new(0.0, -0.4, 0.3))
                .into_node(),
        ];
        out.push((
            format!("smooth union n ({blend:?})"),
            SmoothUnionN::new(children, 0.1, blend)
                .expect("a valid n-ary union")
                .into_node(),
        ));
    }
    out
}

/// One scene per 3D fractal of fractal-core (each KIFS with and without a rotation, each
/// Julia power), alone and inside CSG; the Mandelbulbs last.
pub(crate) fn fractals() -> Vec<(String, Node)> {
    let julia = QuaternionJulia::new(Quaternion64::new(-0.2, 0.6, 0.2, 0.0))
        .expect("a valid Julia set")
        .with_iterations(10)
        .expect("valid iterations");
    let cube_julia = QuaternionJulia::new(Quaternion64::new(-0.5, 0.3, 0.1, 0.2))
        .expect("a valid Julia set")
        .with_power(JuliaPower::Cube)
        .with_slice(0.1)
        .expect("a valid slice");
    let mandelbox = Mandelbox::new(-2.0, 1.0, 0.5, 1.0)
        .expect("a valid Mandelbox")
        .with_iterations(10)
        .expect("valid iterations");
    let rotated = Kifs::menger_sponge()
        .with_rotation(glam::DQuat::from_axis_angle(
            glam::DVec3::new(0.3, 0.5, 0.8).normalize(),
            0.4,
        ))
        .expect("a valid rotation");
    let node = |f: fractal_sdf::Fractal3d| Fractal::new(f).into_node();
    vec![
        ("quaternion Julia (square)".into(), node(julia.into())),
        ("quaternion Julia (cube)".into(), node(cube_julia.into())),
        (
            "Mandelbox (scale 2)".into(),
            node(
                Mandelbox::new(2.0, 1.0, 0.5, 1.0)
                    .expect("a valid Mandelbox")
                    .into(),
            ),
        ),
        ("Mandelbox (scale −2)".into(), node(mandelbox.into())),
        ("Menger sponge".into(), node(Kifs::menger_sponge().into())),
        ("Menger sponge (rotated)".into(), node(rotated.into())),
        (
            "Sierpinski tetrahedron".into(),
            node(Kifs::sierpinski_tetrahedron().into()),
        ),
        (
            "fractals in a tree".into(),
            node(Kifs::menger_sponge().into())
                .scale(0.9)
                .intersect(sphere(1.2))
                .smooth_union(node(julia.into()).translate(Vec3::new(0.6, 0.3, 0.0)), 0.1)
                .into_node(),
        ),
        ("mandelbulb".into(), node(Mandelbulb::default().into())),
        (
            "mandelbulb (power 3, strict) in a tree".into(),
            node(
                Mandelbulb::new(3.0)
                    .expect("a valid power")
                    .with_strict_derivative(true)
                    .into(),
            )
            .translate(Vec3::new(0.2, -0.1, 0.0))
            .union(sphere(0.3).translate(Vec3::new(1.2, 0.0, 0.0)))
            .into_node(),
        ),
    ]
}

/// Noise displacement: FBM of one and of several octaves, a custom spectrum, a negative
/// amplitude, and displacement inside a tree.
pub(crate) fn displacements() -> Vec<(String, Node)> {
    let custom = FbmDisplacement::new(
        7,
        Octaves::with_all(5, 1.7, 2.3, 0.45).expect("valid octaves"),
        0.12,
    )
    .expect("a valid displacement");
    vec![
        (
            "displace (one octave)".into(),
            sphere(0.9).displace_fbm(3, 1, 2.0, 0.1).into_node(),
        ),
        (
            "displace (six octaves)".into(),
            cuboid(Vec3::new(0.7, 0.5, 0.6))
                .displace_fbm(11, 6, 1.5, 0.2)
                .into_node(),
        ),
        (
            "displace (custom spectrum)".into(),
            torus(0.8, 0.3).displace(custom).into_node(),
        ),
        (
            "displace (negative amplitude)".into(),
            sphere(0.8).displace_fbm(5, 3, 3.0, -0.15).into_node(),
        ),
        (
            "displace in a tree".into(),
            a().displace_fbm(1, 4, 2.5, 0.05)
                .smooth_subtract(b().displace_fbm(2, 2, 1.0, 0.1), 0.1)
                .twist(0.5)
                .into_node(),
        ),
    ]
}

/// Every fixed scene: the primitives, the operators, the fractals, the displacements, and
/// one deep mixed tree.
pub(crate) fn every_kind() -> Vec<(String, Scene)> {
    let deep = cone(FRAC_PI_4, 1.0)
        .union(capped_torus(1.0, 0.6, 0.1).twist(0.7))
        .smooth_subtract_with(sphere(0.3).repeat(Vec3::splat(0.8)), 0.05, Blend::Cubic)
        .bend(0.4)
        .rotate(Quat::from_rotation_y(0.3))
        .into_node();
    primitives()
        .into_iter()
        .map(|(n, node)| (n.to_owned(), node))
        .chain(operators())
        .chain(fractals())
        .chain(displacements())
        .chain([("deep mixed tree".to_owned(), deep)])
        .map(|(name, node)| {
            let scene = Scene::new(node).unwrap_or_else(|e| panic!("{name}: {e}"));
            (name, scene)
        })
        .collect()
}
