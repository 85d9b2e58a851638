//! SDF scenes on the GPU: fractal-sdf's runtime scene graph compiled to WGSL, one generated
//! function per node over the library [`wgsl::SDF`](crate::wgsl::SDF), evaluated on grids
//! and point lists.
//!
//! The compiler walks a validated [`Scene`] and writes one WGSL function per node
//! (`scene_n0`, `scene_n1`, … in depth-first order) that calls the library function
//! mirroring the node's Rust `eval` with the node's parameters inlined as `f32` literals,
//! then `fn scene_distance(p: vec3<f32>) -> f32`. Parameters fractal-sdf derives from a
//! node's fields before evaluating (a cone's rim, a capsule's `1/|b − a|²`, a capped torus's
//! sine and cosine, a rotation's matrix, a blend's `1/(k·width)`) are computed here with
//! fractal-sdf's own expressions and inlined too, so they are the CPU's bits. Literals are
//! Rust's shortest round-trip form of the `f32`, which WGSL front ends (naga's included)
//! parse back to the same bits.
//!
//! Two node kinds call other sources of this crate, included in the generated functions
//! only when the scene has such a node: fractal-core's 3D fractals
//! ([`Node::Fractal`]) call the distance estimators of
//! [`wgsl::FRACTAL3D`](crate::wgsl::FRACTAL3D), whose uniform `fractal` becomes a private
//! variable that each fractal node sets to its parameters (a constant
//! `Fractal3dParams`, the bits [`GpuDistanceEstimator::fractal3d_params`] gives the
//! uniform) before calling `fractal_distance`; noise displacement (`Node::Displace`)
//! calls the Perlin kernel of [`wgsl::NOISE`](crate::wgsl::NOISE) at each octave's lattice
//! coordinate `p·fₖ + oₖ`, formed in that source's fixed point from the f64 frequency (two
//! f32 halves) and the octave offset (exact), and sums the octaves as fractal-noise's FBM
//! does. Both sources go in without their bindings and entry points.

use std::fmt::Write as _;
use std::ops::Range;

use fractal_noise::octave_offset;
use fractal_sdf::{Blend, Fractal3d, MAX_MESH_SAMPLES, MAX_REPEAT_COUNT, Node, Scene, Shape2};
use glam::{Vec2, Vec3};

use crate::layout::{Fractal3dParams, SdfGridParams, SdfPointParams};
use crate::tile::Tiles;
use crate::{
    DEFAULT_TILE_BYTES, Error, GpuContext, GpuDistanceEstimator, GpuField, Grid3, dispatch,
};

/// The most points one [`SceneKernel::grid`] or [`SceneKernel::points`] call evaluates:
/// fractal-sdf's [`MAX_MESH_SAMPLES`] (`2²⁶`, 256 MiB of distances), the most samples its
/// mesher takes in one grid.
pub const MAX_SCENE_SAMPLES: u64 = MAX_MESH_SAMPLES;

/// The entry points appended to every compiled scene.
const ENTRY: &str = include_str!("wgsl/sdf_entry.wgsl");

/// Invocations per workgroup of the `scene_points` entry point.
const POINT_WORKGROUP: u32 = 64;

/// A compiled scene: the WGSL of its distance function and of the kernels that evaluate it.
///
/// [`source`](Self::source) is a complete module: the library [`wgsl::SDF`](crate::wgsl::SDF),
/// the scene's functions ([`functions`](Self::functions)) ending in
/// `fn scene_distance(p: vec3<f32>) -> f32`, and two entry points, `scene_grid` and
/// `scene_points` (bindings documented on [`SdfGridParams`] and [`SdfPointParams`]). To use
/// the distance in a pipeline of your own, concatenate [`wgsl::SDF`](crate::wgsl::SDF),
/// [`functions`](Self::functions) and your entry points. The functions declare no bindings
/// (a scene with fractals or noise adds the private variables `fractal` and, in the
/// library, `sdf_noise_zero`; see [`compile_scene`]), so every binding is yours.
///
/// ```
/// use fractal_gpu::compile_scene;
/// use fractal_sdf::{IntoNode, Scene, SdfExt, sphere, torus};
/// use glam::Vec3;
///
/// let scene = Scene::new(
///     sphere(1.0)
///         .translate(Vec3::new(0.0, 0.5, 0.0))
///         .smooth_union(torus(1.0, 0.25), 0.05)
///         .into_node(),
/// )?;
/// let shader = compile_scene(&scene)?;
/// assert!(shader.functions().contains("fn scene_distance(p: vec3<f32>) -> f32"));
/// assert_eq!(shader.node_count(), 4);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, PartialEq, Eq)]
pub struct SceneShader {
    source: String,
    functions: Range<usize>,
    nodes: usize,
}

impl core::fmt::Debug for SceneShader {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("SceneShader")
            .field("nodes", &self.nodes)
            .field("source_bytes", &self.source.len())
            .finish_non_exhaustive()
    }
}

impl SceneShader {
    /// The complete WGSL module: library, scene functions, entry points.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The scene's generated functions, ending in `scene_distance`, preceded by the parts of
    /// [`wgsl::NOISE`](crate::wgsl::NOISE) and [`wgsl::FRACTAL3D`](crate::wgsl::FRACTAL3D)
    /// they call when the scene has noise displacement or fractal nodes (their functions
    /// without bindings or entry points). They call the library
    /// [`wgsl::SDF`](crate::wgsl::SDF), which must precede them.
    pub fn functions(&self) -> &str {
        &self.source[self.functions.clone()]
    }

    /// The number of scene nodes compiled (one WGSL function each; the 2D shape of an
    /// extrusion or revolution adds a function but is not counted).
    pub fn node_count(&self) -> usize {
        self.nodes
    }
}

/// Compiles `scene` to WGSL: one function per node, `scene_distance`, and the grid and
/// point kernels (see [`SceneShader`]).
///
/// Every node kind of fractal-sdf's [`Node`] compiles, [`Node::Fractal`] (every estimator
/// of [`Fractal3d`]) and noise displacement (`Node::Displace`) included; an error names the
/// node and its path (`root.1.0`, as [`Node::validate`] names paths).
///
/// A fractal node sets the private variable `fractal` (fractal3d.wgsl's parameters) to its
/// constant and calls `fractal_distance`: the distance of
/// [`Fractal3dKernel`](crate::Fractal3dKernel), with its accuracy (the Mandelbulb's WGSL
/// transcendentals are looser than the others' arithmetic). A displacement node evaluates
/// the FBM of 3D Perlin noise at the point's lattice coordinates in noise.wgsl's fixed point,
/// which match fractal-noise's f64 coordinates while `|p·fₖ| + |oₖ|` stays well inside the
/// f64 range where a coordinate keeps a fraction; at a non-finite point the CPU's noise is
/// NaN and this one is not. Its `keep` guard against fused multiply-adds reads
/// `sdf_noise_zero`, which the entry points of [`SceneShader::source`] set from a uniform.
///
/// A [`Scene`] has passed [`Node::validate`], so the tree is at most
/// [`MAX_DEPTH`](fractal_sdf::MAX_DEPTH) deep (the depth of the generated call chain) and
/// has at most [`MAX_NODES`](fractal_sdf::MAX_NODES) nodes; compilation is linear in the
/// node count and never panics.
///
/// # Errors
/// [`Error::Unsupported`] for a node whose parameters make a derived constant non-finite
/// (WGSL has no literal for it), e.g. the reciprocal of a subnormal squared length, or a
/// fractal whose squared escape radius overflows `f32`.
pub fn compile_scene(scene: &Scene) -> Result<SceneShader, Error> {
    let mut compiler = Compiler::default();
    let root = compiler.node(scene.root(), "root")?;
    let noise = if compiler.noise {
        noise_library()?
    } else {
        String::new()
    };
    let fractal = if compiler.fractal {
        fractal_library()?
    } else {
        String::new()
    };
    let mut source = String::with_capacity(
        crate::wgsl::SDF.len() + noise.len() + fractal.len() + compiler.out.len() + 4096,
    );
    source.push_str(crate::wgsl::SDF);
    source.push_str("\n// ---- the scene, generated by fractal-gpu's compile_scene ----\n\n");
    let start = source.len();
    source.push_str(&noise);
    source.push_str(&fractal);
    source.push_str(&compiler.out);
    let _ = writeln!(
        source,
        "fn scene_distance(p: vec3<f32>) -> f32 {{\n    return {root}(p);\n}}"
    );
    let end = source.len();
    source.push('\n');
    source.push_str(ENTRY);
    Ok(SceneShader {
        source,
        functions: start..end,
        nodes: compiler.nodes,
    })
}

/// The variant name of a node, for messages.
fn kind(node: &Node) -> &'static str {
    match node {
        Node::Sphere(_) => "Sphere",
        Node::Cuboid(_) => "Cuboid",
        Node::RoundedBox(_) => "RoundedBox",
        Node::BoxFrame(_) => "BoxFrame",
        Node::Torus(_) => "Torus",
        Node::CappedTorus(_) => "CappedTorus",
        Node::Link(_) => "Link",
        Node::Cylinder(_) => "Cylinder",
        Node::CappedCylinder(_) => "CappedCylinder",
        Node::RoundedCylinder(_) => "RoundedCylinder",
        Node::Cone(_) => "Cone",
        Node::CappedCone(_) => "CappedCone",
        Node::RoundCone(_) => "RoundCone",
        Node::Capsule(_) => "Capsule",
        Node::Plane(_) => "Plane",
        Node::HexPrism(_) => "HexPrism",
        Node::TriPrism(_) => "TriPrism",
        Node::Octahedron(_) => "Octahedron",
        Node::Ellipsoid(_) => "Ellipsoid",
        Node::Triangle(_) => "Triangle",
        Node::Quad(_) => "Quad",
        Node::Extrude(_) => "Extrude",
        Node::Revolve(_) => "Revolve",
        Node::Fractal(_) => "Fractal",
        Node::Union(_) => "Union",
        Node::Intersection(_) => "Intersection",
        Node::Subtraction(_) => "Subtraction",
        Node::SmoothUnion(_) => "SmoothUnion",
        Node::SmoothIntersection(_) => "SmoothIntersection",
        Node::SmoothSubtraction(_) => "SmoothSubtraction",
        Node::ChamferUnion(_) => "ChamferUnion",
        Node::ChamferIntersection(_) => "ChamferIntersection",
        Node::ChamferSubtraction(_) => "ChamferSubtraction",
        Node::SmoothUnionN(_) => "SmoothUnionN",
        Node::Translate(_) => "Translate",
        Node::Rotate(_) => "Rotate",
        Node::Scale(_) => "Scale",
        Node::Mirror(_) => "Mirror",
        Node::Symmetry(_) => "Symmetry",
        Node::Repeat(_) => "Repeat",
        Node::RepeatLimited(_) => "RepeatLimited",
        Node::Elongate(_) => "Elongate",
        Node::Round(_) => "Round",
        Node::Onion(_) => "Onion",
        Node::Twist(_) => "Twist",
        Node::Bend(_) => "Bend",
        Node::Coloured(_) => "Coloured",
        Node::Displace(_) => "Displace",
    }
}

/// fractal-sdf's `recip_or_zero`: `1/x`, or 0 for `x ≤ 0`.
fn recip_or_zero(x: f32) -> f32 {
    if x > 0.0 { 1.0 / x } else { 0.0 }
}

/// Formats the literals of one node, refusing non-finite values.
struct Lit<'a> {
    node: &'a Node,
    path: &'a str,
}

impl Lit<'_> {
    fn f(&self, x: f32) -> Result<String, Error> {
        if !x.is_finite() {
            return Err(Error::Unsupported(format!(
                "the {} node at {}: a parameter derived from it is {x}, which has no WGSL \
                 literal",
                kind(self.node),
                self.path
            )));
        }
        Ok(if x.is_sign_negative() {
            format!("(-{:?}f)", -x)
        } else {
            format!("{x:?}f")
        })
    }

    fn v2(&self, v: Vec2) -> Result<String, Error> {
        Ok(format!("vec2<f32>({}, {})", self.f(v.x)?, self.f(v.y)?))
    }

    fn v3(&self, v: Vec3) -> Result<String, Error> {
        Ok(format!(
            "vec3<f32>({}, {}, {})",
            self.f(v.x)?,
            self.f(v.y)?,
            self.f(v.z)?
        ))
    }

    fn bool(b: bool) -> &'static str {
        if b { "true" } else { "false" }
    }

    /// `smooth_min(a, b, k, blend)` as a WGSL expression.
    fn smooth_min(&self, a: &str, b: &str, k: f32, blend: Blend) -> Result<String, Error> {
        if k.is_nan() || k <= 0.0 {
            return Ok(format!("min({a}, {b})"));
        }
        let name = match blend {
            Blend::Exponential => {
                return Ok(format!(
                    "sdf_smooth_min_exponential({a}, {b}, {})",
                    self.f(k)?
                ));
            }
            Blend::Quadratic => "quadratic",
            Blend::Cubic => "cubic",
            Blend::Circular => "circular",
        };
        // smooth.rs `overlap`: one reciprocal per node, or the division when it overflows.
        let kw = k * blend.width();
        let inv = 1.0 / kw;
        let by_inverse = inv.is_finite();
        let (inv, kw) = if by_inverse { (inv, 0.0) } else { (0.0, kw) };
        Ok(format!(
            "sdf_smooth_min_{name}({a}, {b}, {}, {}, {}, {})",
            self.f(k)?,
            self.f(inv)?,
            self.f(kw)?,
            Self::bool(by_inverse)
        ))
    }

    /// `smooth_max(a, b, k, blend)` as a WGSL expression.
    fn smooth_max(&self, a: &str, b: &str, k: f32, blend: Blend) -> Result<String, Error> {
        if k.is_nan() || k <= 0.0 {
            return Ok(format!("max({a}, {b})"));
        }
        Ok(format!(
            "-({})",
            self.smooth_min(&format!("-({a})"), &format!("-({b})"), k, blend)?
        ))
    }
}

/// The state of one compilation: the functions written so far, and whether they need the
/// fractal and noise sources.
#[derive(Default)]
struct Compiler {
    out: String,
    next: usize,
    nodes: usize,
    fractal: bool,
    noise: bool,
}

impl Compiler {
    /// A fresh function name.
    fn name(&mut self) -> String {
        let n = format!("scene_n{}", self.next);
        self.next += 1;
        n
    }

    /// Writes the functions of `node` and its subtree; returns the name of the node's.
    fn node(&mut self, node: &Node, path: &str) -> Result<String, Error> {
        let name = self.name();
        self.nodes += 1;
        let l = Lit { node, path };
        let children = node.children();
        let child_paths: Vec<String> = (0..children.len()).map(|i| format!("{path}.{i}")).collect();
        let child = |i: usize, this: &mut Self| this.node(children[i], &child_paths[i]);
        let body = match node {
            Node::Sphere(s) => ret(&format!("sdf_sphere(p, {})", l.f(s.radius())?)),
            Node::Cuboid(s) => ret(&format!("sdf_cuboid(p, {})", l.v3(s.half())?)),
            Node::RoundedBox(s) => ret(&format!(
                "sdf_rounded_box(p, {}, {})",
                l.v3(s.half() - Vec3::splat(s.radius()))?,
                l.f(s.radius())?
            )),
            Node::BoxFrame(s) => ret(&format!(
                "sdf_box_frame(p, {}, {})",
                l.v3(s.half())?,
                l.f(s.thickness())?
            )),
            Node::Torus(s) => ret(&format!(
                "sdf_torus(p, {}, {})",
                l.f(s.major())?,
                l.f(s.minor())?
            )),
            Node::CappedTorus(s) => {
                let a = s.angle();
                ret(&format!(
                    "sdf_capped_torus(p, {}, {}, {})",
                    l.v2(Vec2::new(a.sin(), a.cos()))?,
                    l.f(s.major())?,
                    l.f(s.minor())?
                ))
            }
            Node::Link(s) => ret(&format!(
                "sdf_link(p, {}, {}, {})",
                l.f(s.half_length())?,
                l.f(s.major())?,
                l.f(s.minor())?
            )),
            Node::Cylinder(s) => ret(&format!("sdf_cylinder(p, {})", l.f(s.radius())?)),
            Node::CappedCylinder(s) => ret(&format!(
                "sdf_capped_cylinder(p, {}, {})",
                l.f(s.half_height())?,
                l.f(s.radius())?
            )),
            Node::RoundedCylinder(s) => ret(&format!(
                "sdf_rounded_cylinder(p, {}, {}, {})",
                l.f(s.radius())?,
                l.f(s.rounding())?,
                l.f(s.half_height())?
            )),
            Node::Cone(s) => {
                // Cone::eval's host part.
                let h = s.height();
                let q = Vec2::new(h * s.angle().tan(), -h);
                let (inv_qq, inv_qx) = (recip_or_zero(q.dot(q)), recip_or_zero(q.x));
                ret(&format!(
                    "sdf_cone(p, {}, {}, {})",
                    l.v2(q)?,
                    l.f(inv_qq)?,
                    l.f(inv_qx)?
                ))
            }
            Node::CappedCone(s) => {
                let (h, r1, r2) = (s.half_height(), s.r_bottom(), s.r_top());
                let k1 = Vec2::new(r2, h);
                let k2 = Vec2::new(r2 - r1, 2.0 * h);
                let inv_k2 = recip_or_zero(k2.dot(k2));
                ret(&format!(
                    "sdf_capped_cone(p, {}, {}, {}, {}, {}, {})",
                    l.f(h)?,
                    l.f(r1)?,
                    l.f(r2)?,
                    l.v2(k1)?,
                    l.v2(k2)?,
                    l.f(inv_k2)?
                ))
            }
            Node::RoundCone(s) => {
                let (r1, r2, h) = (s.r_bottom(), s.r_top(), s.height());
                let b = (r1 - r2) / h;
                let a = (1.0 - b * b).sqrt();
                ret(&format!(
                    "sdf_round_cone(p, {}, {}, {}, {}, {}, {})",
                    l.f(r1)?,
                    l.f(r2)?,
                    l.f(h)?,
                    l.f(b)?,
                    l.f(a)?,
                    l.f(a * h)?
                ))
            }
            Node::Capsule(s) => {
                let ba = s.b() - s.a();
                ret(&format!(
                    "sdf_capsule(p, {}, {}, {}, {})",
                    l.v3(s.a())?,
                    l.v3(ba)?,
                    l.f(recip_or_zero(ba.dot(ba)))?,
                    l.f(s.radius())?
                ))
            }
            Node::Plane(s) => ret(&format!(
                "sdf_plane(p, {}, {})",
                l.v3(s.normal())?,
                l.f(s.offset())?
            )),
            Node::HexPrism(s) => {
                const FRAC_1_SQRT_3: f32 = 0.577_350_26;
                ret(&format!(
                    "sdf_hex_prism(p, {}, {}, {})",
                    l.f(s.radius())?,
                    l.f(s.half_length())?,
                    l.f(FRAC_1_SQRT_3 * s.radius())?
                ))
            }
            Node::TriPrism(s) => ret(&format!(
                "sdf_tri_prism(p, {}, {})",
                l.f(s.half_length())?,
                l.f(s.radius() * 0.5)?
            )),
            Node::Octahedron(s) => ret(&format!("sdf_octahedron(p, {})", l.f(s.size())?)),
            Node::Ellipsoid(s) => {
                let r = s.radii();
                ret(&format!(
                    "sdf_ellipsoid(p, {}, {}, {})",
                    l.v3(r.recip())?,
                    l.v3((r * r).recip())?,
                    l.f(r.min_element())?
                ))
            }
            Node::Triangle(s) => {
                let [a, b, c] = s.vertices();
                let (ba, cb, ac) = (b - a, c - b, a - c);
                let nor = ba.cross(ac);
                let inv = Vec3::new(
                    recip_or_zero(ba.length_squared()),
                    recip_or_zero(cb.length_squared()),
                    recip_or_zero(ac.length_squared()),
                );
                ret(&format!(
                    "sdf_triangle(p, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {})",
                    l.v3(a)?,
                    l.v3(b)?,
                    l.v3(c)?,
                    l.v3(ba)?,
                    l.v3(cb)?,
                    l.v3(ac)?,
                    l.v3(ba.cross(nor))?,
                    l.v3(cb.cross(nor))?,
                    l.v3(ac.cross(nor))?,
                    l.v3(inv)?,
                    l.v3(nor)?,
                    l.f(recip_or_zero(nor.length_squared()))?
                ))
            }
            Node::Quad(s) => {
                let [a, b, c, d] = s.vertices();
                let (ba, cb, dc, ad) = (b - a, c - b, d - c, a - d);
                let nor = (d - b).cross(c - a);
                let inv = [ba, cb, dc, ad].map(|e| recip_or_zero(e.length_squared()));
                ret(&format!(
                    "sdf_quad(p, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, \
                     vec4<f32>({}, {}, {}, {}), {}, {})",
                    l.v3(a)?,
                    l.v3(b)?,
                    l.v3(c)?,
                    l.v3(d)?,
                    l.v3(ba)?,
                    l.v3(cb)?,
                    l.v3(dc)?,
                    l.v3(ad)?,
                    l.v3(ba.cross(nor))?,
                    l.v3(cb.cross(nor))?,
                    l.v3(dc.cross(nor))?,
                    l.v3(ad.cross(nor))?,
                    l.f(inv[0])?,
                    l.f(inv[1])?,
                    l.f(inv[2])?,
                    l.f(inv[3])?,
                    l.v3(nor)?,
                    l.f(recip_or_zero(nor.length_squared()))?
                ))
            }
            Node::Extrude(s) => {
                let shape = self.shape2(s.shape(), &name, &l)?;
                ret(&format!(
                    "sdf_extrude({shape}(vec2<f32>(p.x, p.y)), p.z, {})",
                    l.f(s.half_height())?
                ))
            }
            Node::Revolve(s) => {
                let shape = self.shape2(s.shape(), &name, &l)?;
                ret(&format!(
                    "{shape}(sdf_revolve_point(p, {}))",
                    l.f(s.offset())?
                ))
            }
            Node::Fractal(n) => {
                self.fractal = true;
                let params = match n.estimator() {
                    Fractal3d::Mandelbulb(f) => f.fractal3d_params(),
                    Fractal3d::Mandelbox(f) => f.fractal3d_params(),
                    Fractal3d::QuaternionJulia(f) => f.fractal3d_params(),
                    Fractal3d::Kifs(f) => f.fractal3d_params(),
                }?;
                let _ = writeln!(
                    self.out,
                    "const {name}_fractal = {};\n",
                    fractal_constructor(&params, &l)?
                );
                format!("    fractal = {name}_fractal;\n    return fractal_distance(p);\n")
            }
            Node::Union(_) => binary(&child(0, self)?, &child(1, self)?, "min(a, b)"),
            Node::Intersection(_) => binary(&child(0, self)?, &child(1, self)?, "max(a, b)"),
            Node::Subtraction(_) => binary(&child(0, self)?, &child(1, self)?, "max(a, -b)"),
            Node::SmoothUnion(n) => binary(
                &child(0, self)?,
                &child(1, self)?,
                &l.smooth_min("a", "b", n.k(), n.blend())?,
            ),
            Node::SmoothIntersection(n) => binary(
                &child(0, self)?,
                &child(1, self)?,
                &l.smooth_max("a", "b", n.k(), n.blend())?,
            ),
            Node::SmoothSubtraction(n) => binary(
                &child(0, self)?,
                &child(1, self)?,
                &l.smooth_max("a", "-b", n.k(), n.blend())?,
            ),
            Node::ChamferUnion(n) => {
                let e = chamfer("sdf_chamfer_min", "min", "a", "b", n.r(), &l)?;
                binary(&child(0, self)?, &child(1, self)?, &e)
            }
            Node::ChamferIntersection(n) => {
                let e = chamfer("sdf_chamfer_max", "max", "a", "b", n.r(), &l)?;
                binary(&child(0, self)?, &child(1, self)?, &e)
            }
            Node::ChamferSubtraction(n) => {
                let e = chamfer("sdf_chamfer_max", "max", "a", "-b", n.r(), &l)?;
                binary(&child(0, self)?, &child(1, self)?, &e)
            }
            Node::SmoothUnionN(n) => {
                let count = children.len();
                let mut body = format!("    var v: array<f32, {count}>;\n");
                for i in 0..count {
                    let c = child(i, self)?;
                    let _ = writeln!(body, "    v[{i}] = {c}(p);");
                }
                // SmoothUnionN::eval: the insertion-sort network on total_cmp, then the fold.
                let _ = write!(
                    body,
                    "    for (var i = 1u; i < {count}u; i += 1u) {{\n\
                     \x20       for (var j = i; j >= 1u; j -= 1u) {{\n\
                     \x20           let swap = sdf_after(v[j - 1u], v[j]);\n\
                     \x20           let lo = select(v[j - 1u], v[j], swap);\n\
                     \x20           let hi = select(v[j], v[j - 1u], swap);\n\
                     \x20           v[j - 1u] = lo;\n\
                     \x20           v[j] = hi;\n\
                     \x20       }}\n\
                     \x20   }}\n\
                     \x20   var d = v[0];\n\
                     \x20   for (var i = 1u; i < {count}u; i += 1u) {{\n\
                     \x20       let x = v[i];\n\
                     \x20       d = {};\n\
                     \x20   }}\n\
                     \x20   return d;\n",
                    l.smooth_min("d", "x", n.k(), n.blend())?
                );
                body
            }
            Node::Translate(n) => {
                let c = child(0, self)?;
                ret(&format!("{c}(p - {})", l.v3(n.offset())?))
            }
            Node::Rotate(n) => {
                let c = child(0, self)?;
                let m = n.inverse_matrix();
                ret(&format!(
                    "{c}(sdf_rotate(p, {}, {}, {}))",
                    l.v3(m.row(0))?,
                    l.v3(m.row(1))?,
                    l.v3(m.row(2))?
                ))
            }
            Node::Scale(n) => {
                let c = child(0, self)?;
                let s = l.f(n.factor())?;
                ret(&format!("{s} * {c}(sdf_scale_point(p, {s}))"))
            }
            Node::Mirror(n) => {
                let c = child(0, self)?;
                ret(&format!("{c}({})", mirrored_point(n.axes())))
            }
            Node::Symmetry(n) => {
                let c = child(0, self)?;
                ret(&format!(
                    "{c}(sdf_symmetry(p, {}, {}))",
                    l.v3(n.normal())?,
                    l.f(n.offset())?
                ))
            }
            Node::Repeat(n) => {
                let c = child(0, self)?;
                let period = n.period();
                let mut axes = Vec::new();
                for a in 0..3 {
                    let cs = period[a];
                    axes.push((cs > 0.0).then(|| {
                        l.f(cs)
                            .map(|cs| format!("sdf_repeat_axis(p.{}, {cs})", AXES[a]))
                    }));
                }
                cells(&c, axes)?
            }
            Node::RepeatLimited(n) => {
                let c = child(0, self)?;
                let (period, counts) = (n.period(), n.counts());
                let mut axes = Vec::new();
                for a in 0..3 {
                    // RepeatLimited::half_span.
                    let count = counts[a].clamp(1, MAX_REPEAT_COUNT);
                    let half = (period[a] > 0.0 && count > 1).then(|| (count - 1) as f32 * 0.5);
                    axes.push(half.map(|half| {
                        Ok(format!(
                            "sdf_repeat_limited_axis(p.{}, {}, {}, {})",
                            AXES[a],
                            l.f(period[a])?,
                            l.f(half)?,
                            l.f(half + half)?
                        ))
                    }));
                }
                cells(&c, axes)?
            }
            Node::Elongate(n) => {
                let c = child(0, self)?;
                let h = l.v3(n.half())?;
                ret(&format!(
                    "{c}(sdf_elongate_point(p, {h})) + sdf_elongate_extra(p, {h})"
                ))
            }
            Node::Round(n) => {
                let c = child(0, self)?;
                ret(&format!("{c}(p) - {}", l.f(n.radius())?))
            }
            Node::Onion(n) => {
                let c = child(0, self)?;
                ret(&format!("abs({c}(p)) - {}", l.f(n.thickness())?))
            }
            Node::Twist(n) => {
                let c = child(0, self)?;
                deform(&c, "sdf_twist", n.rate(), n.radius(), n.stretch(), &l)?
            }
            Node::Bend(n) => {
                let c = child(0, self)?;
                deform(&c, "sdf_bend", n.rate(), n.radius(), n.stretch(), &l)?
            }
            Node::Coloured(_) => {
                let c = child(0, self)?;
                ret(&format!("{c}(p)"))
            }
            Node::Displace(n) => {
                self.noise = true;
                let c = child(0, self)?;
                displace(&c, &n.field, &l)?
            }
        };
        let _ = write!(
            self.out,
            "// {path}: {}\nfn {name}(p: vec3<f32>) -> f32 {{\n{body}}}\n\n",
            kind(node)
        );
        Ok(name)
    }

    /// Writes the 2D shape of an extrusion or revolution (`{node}_shape`); returns its name.
    fn shape2(&mut self, shape: &Shape2, node: &str, l: &Lit<'_>) -> Result<String, Error> {
        let name = format!("{node}_shape");
        let body = match shape {
            Shape2::Circle(s) => ret(&format!("sdf2_circle(p, {})", l.f(s.radius())?)),
            Shape2::Rectangle(s) => ret(&format!("sdf2_rectangle(p, {})", l.v2(s.half())?)),
            Shape2::Segment(s) => {
                let ba = s.b() - s.a();
                ret(&format!(
                    "sdf2_segment(p, {}, {}, {}, {})",
                    l.v2(s.a())?,
                    l.v2(ba)?,
                    l.f(recip_or_zero(ba.dot(ba)))?,
                    l.f(s.radius())?
                ))
            }
            Shape2::Polygon(s) => {
                let v = s.vertices();
                let Some(&first) = v.first() else {
                    // Unreachable in a validated scene (3 or more vertices); the CPU's value.
                    return Err(Error::Unsupported(format!(
                        "the polygon of {node} has no vertices"
                    )));
                };
                let n = v.len();
                let mut edges = Vec::with_capacity(n);
                let mut inv = Vec::with_capacity(n);
                let mut j = n - 1;
                for (i, &vi) in v.iter().enumerate() {
                    let vj = v[j];
                    let e = vj - vi;
                    edges.push(format!(
                        "vec4<f32>({}, {}, {}, {})",
                        l.f(vi.x)?,
                        l.f(vi.y)?,
                        l.f(vj.x)?,
                        l.f(vj.y)?
                    ));
                    inv.push(l.f(recip_or_zero(e.dot(e)))?);
                    j = i;
                }
                let _ = write!(
                    self.out,
                    "const {name}_edges = array<vec4<f32>, {n}>({});\n\
                     const {name}_inv = array<f32, {n}>({});\n\n",
                    edges.join(", "),
                    inv.join(", ")
                );
                format!(
                    "    var edges = {name}_edges;\n\
                     \x20   var inv = {name}_inv;\n\
                     \x20   let w0 = p - {};\n\
                     \x20   var d = sdf_dot2(w0, w0);\n\
                     \x20   var s: f32 = 1.0;\n\
                     \x20   for (var i = 0u; i < {n}u; i += 1u) {{\n\
                     \x20       let e = edges[i];\n\
                     \x20       sdf2_polygon_edge(p, e.xy, e.zw, inv[i], &d, &s);\n\
                     \x20   }}\n\
                     \x20   return s * sqrt(d);\n",
                    l.v2(first)?
                )
            }
        };
        let _ = write!(self.out, "fn {name}(p: vec2<f32>) -> f32 {{\n{body}}}\n\n");
        Ok(name)
    }
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// `Fractal3dParams(…)`: a WGSL constructor of `p`, field by field in declaration order
/// (the order tests/wgsl.rs checks against the WGSL struct).
fn fractal_constructor(p: &Fractal3dParams, l: &Lit<'_>) -> Result<String, Error> {
    let u = |x: u32| format!("{x}u");
    let v4 = |v: [f32; 4]| -> Result<String, Error> {
        Ok(format!(
            "vec4<f32>({}, {}, {}, {})",
            l.f(v[0])?,
            l.f(v[1])?,
            l.f(v[2])?,
            l.f(v[3])?
        ))
    };
    let array = |vs: &[[f32; 4]]| -> Result<String, Error> {
        let items = vs.iter().map(|&v| v4(v)).collect::<Result<Vec<_>, _>>()?;
        Ok(format!(
            "array<vec4<f32>, {}>({})",
            vs.len(),
            items.join(", ")
        ))
    };
    let fields = [
        u(p.kind),
        u(p.iterations),
        u(p.flags),
        u(p.plane_count),
        v4(p.c)?,
        v4(p.shift)?,
        l.f(p.r2)?,
        l.f(p.early2)?,
        l.f(p.rho)?,
        l.f(p.level)?,
        l.f(p.ln_degree)?,
        l.f(p.power)?,
        l.f(p.power_minus_one)?,
        l.f(p.slice)?,
        l.f(p.limit)?,
        l.f(p.min2)?,
        l.f(p.fix2)?,
        l.f(p.k_min)?,
        l.f(p.safety)?,
        l.f(p.scale)?,
        l.f(p.attractor)?,
        l.f(p.bail2)?,
        u(p.shape),
        l.f(p.shape_size)?,
        u(p._pad0),
        u(p._pad1),
        array(&p.rows)?,
        array(&p.planes)?,
        array(&p.offsets)?,
        u(p.nx),
        u(p.ny),
        u(p.nz),
        u(p.z_start),
        u(p.z_count),
        u(p._pad2),
        u(p._pad3),
        u(p._pad4),
    ];
    Ok(format!("Fractal3dParams({})", fields.join(", ")))
}

/// `x` as noise.wgsl's fixed-point `vec3<u32>` literal (fraction bits 33..64, fraction bits
/// 1..32, integer part modulo 2³², two's complement), exactly, for `x` a multiple of 2⁻²⁴
/// below 2⁵³ in magnitude (fractal-noise's octave offsets are multiples of 2⁻²⁴ below 256);
/// `None` otherwise.
fn fixed_literal(x: f64) -> Option<String> {
    let n = x * 16_777_216.0;
    if n.fract() != 0.0 || n.abs() >= 9_007_199_254_740_992.0 {
        return None;
    }
    let v = (n as i128) << 40;
    Some(format!(
        "vec3<u32>({}u, {}u, {}u)",
        v as u32,
        (v >> 32) as u32,
        (v >> 64) as u32
    ))
}

/// The body of `Displace::eval` over the child `c`: the child's distance plus
/// `FbmDisplacement::value`, `amplitude · fbm(p)` of fractal-noise's FBM of 3D Perlin noise
/// (fractal.rs `linear_raw`: the accumulator starts at −0, each octave adds `wₖ·nₖ` with the
/// spectrum's f32 weights, the noise at `p·fₖ + oₖ`).
fn displace(c: &str, field: &fractal_sdf::FbmDisplacement, l: &Lit<'_>) -> Result<String, Error> {
    let spec = GpuField::<3>::field_spec(field.fbm());
    let [k0, k1] = spec.uniform.key;
    let mut body = format!(
        "    let d = {c}(p);\n    let key = vec2<u32>({k0}u, {k1}u);\n\
         \x20   var total = bitcast<f32>(0x80000000u);\n"
    );
    for k in 0..spec.uniform.octaves as usize {
        let f = spec.frequency[k];
        let hi = f as f32;
        let lo = (f - f64::from(hi)) as f32;
        let mut offsets = Vec::with_capacity(3);
        for a in 0..3 {
            let o = octave_offset(k, a);
            offsets.push(fixed_literal(o).ok_or_else(|| {
                Error::Unsupported(format!(
                    "the {} node at {}: octave offset {o} has no exact fixed-point form",
                    kind(l.node),
                    l.path
                ))
            })?);
        }
        let _ = writeln!(
            body,
            "    total += keep({} * sdf_noise_perlin3(key, p, vec2<f32>({}, {}), {}, {}, {}));",
            l.f(spec.uniform.weight[k / 4][k % 4])?,
            l.f(hi)?,
            l.f(lo)?,
            offsets[0],
            offsets[1],
            offsets[2]
        );
    }
    let _ = writeln!(
        body,
        "    return d + keep({} * total);",
        l.f(field.amplitude())?
    );
    Ok(body)
}

/// The glue between a scene and noise.wgsl's kernels: fractal-noise's `octave_point` for one
/// point, its lattice coordinates `p·f + o` in the noise source's fixed point (`f = f.x +
/// f.y`, the host's split of the f64 frequency, times the f32 coordinate is exact there;
/// `o` is the octave offset), and the 3D Perlin kernel at them.
const NOISE_GLUE: &str = "\
// compile_scene: the 3D Perlin kernel at p·f + o, as fractal-noise's octave_point forms it.
fn sdf_noise_perlin3(key: vec2<u32>, p: vec3<f32>, f: vec2<f32>, ox: vec3<u32>, oy: vec3<u32>,
                     oz: vec3<u32>) -> f32 {
    var q: array<vec3<u32>, 3>;
    q[0] = fx_add(fx_product(f, p.x), ox);
    q[1] = fx_add(fx_product(f, p.y), oy);
    q[2] = fx_add(fx_product(f, p.z), oz);
    return perlin(key, 3u, lattice(q));
}

";

/// A part of another source this compiler needs that is not where it was expected.
fn missing(what: &str) -> Error {
    Error::Unsupported(format!(
        "compile_scene could not find {what}; the crate's WGSL sources disagree"
    ))
}

/// noise.wgsl up to its fields (the fixed point, the hash and the kernels), without its
/// bindings, its `keep` reading `sdf_noise_zero` (sdf.wgsl), then [`NOISE_GLUE`].
fn noise_library() -> Result<String, Error> {
    let src = crate::wgsl::NOISE;
    let end = src
        .find("// Fields: a kernel")
        .ok_or_else(|| missing("the fields section of noise.wgsl"))?;
    let mut out = String::with_capacity(end + NOISE_GLUE.len() + 64);
    out.push_str("// ---- noise.wgsl, its kernels (included by compile_scene) ----\n");
    for line in src[..end].lines() {
        if !line.starts_with("@group(") {
            out.push_str(&line.replace("params.zero", "sdf_noise_zero"));
            out.push('\n');
        }
    }
    if out.contains("params.") || !out.contains("sdf_noise_zero") || !out.contains("fn perlin(") {
        return Err(missing("noise.wgsl's kernels without its bindings"));
    }
    out.push_str(NOISE_GLUE);
    Ok(out)
}

/// fractal3d.wgsl before its entry point, its uniform `fractal` made a private variable
/// (each fractal node sets it) and its storage bindings left out.
fn fractal_library() -> Result<String, Error> {
    let src = crate::wgsl::FRACTAL3D;
    let end = src
        .find("@compute")
        .ok_or_else(|| missing("the entry point of fractal3d.wgsl"))?;
    let uniform = "@group(0) @binding(0) var<uniform> fractal: Fractal3dParams;";
    if !src[..end].contains(uniform) {
        return Err(missing("the uniform of fractal3d.wgsl"));
    }
    let mut out = String::with_capacity(end + 64);
    out.push_str("// ---- fractal3d.wgsl, its estimators (included by compile_scene) ----\n");
    for line in src[..end].lines() {
        if line == uniform {
            out.push_str("var<private> fractal: Fractal3dParams;\n");
        } else if !line.starts_with("@group(") {
            out.push_str(line);
            out.push('\n');
        }
    }
    if out.contains("coords[") || out.contains("distances[") {
        return Err(missing(
            "fractal3d.wgsl's estimators apart from its bindings",
        ));
    }
    out.push('\n');
    Ok(out)
}

/// A body that returns `expr`.
fn ret(expr: &str) -> String {
    format!("    return {expr};\n")
}

/// A binary operator's body: the children's distances as `a` and `b`, then `expr`.
fn binary(a: &str, b: &str, expr: &str) -> String {
    format!("    let a = {a}(p);\n    let b = {b}(p);\n    return {expr};\n")
}

/// csg.rs `chamfer_min`/`chamfer_max`: the bevel for `r > 0`, else the hard operator.
fn chamfer(
    bevel: &str,
    hard: &str,
    a: &str,
    b: &str,
    r: f32,
    l: &Lit<'_>,
) -> Result<String, Error> {
    if r.is_nan() || r <= 0.0 {
        Ok(format!("{hard}({a}, {b})"))
    } else {
        Ok(format!("{bevel}({a}, {b}, {})", l.f(r)?))
    }
}

/// `Twist::eval` or `Bend::eval` over the child `c`.
fn deform(
    c: &str,
    apply: &str,
    rate: f32,
    radius: f32,
    stretch: f32,
    l: &Lit<'_>,
) -> Result<String, Error> {
    let r = l.f(radius)?;
    Ok(format!(
        "    let q = {apply}(p, {}, {r});\n    return sdf_deform_clip({c}(q.xyz), q.w, {}, {r});\n",
        l.f(rate)?,
        l.f(stretch)?
    ))
}

/// `Cells::min` of a repetition over the child `c`: per axis `Some(expression of the
/// (local, neighbour) pair)` for a repeated axis, `None` for one left alone; the candidates
/// in the order of `Cells::for_each` (index bit `a` picks the neighbour on axis `a`), folded
/// with `min` as `Cells::min` folds them.
fn cells(c: &str, axes: Vec<Option<Result<String, Error>>>) -> Result<String, Error> {
    let mut body = String::new();
    let mut repeated = [false; 3];
    for (a, axis) in axes.into_iter().enumerate() {
        let v = AXES[a];
        match axis {
            Some(expr) => {
                repeated[a] = true;
                let _ = writeln!(body, "    let c{v} = {};", expr?);
            }
            None => {
                let _ = writeln!(body, "    let c{v} = vec2<f32>(p.{v}, p.{v});");
            }
        }
    }
    let mut first = true;
    for i in 0..8usize {
        if (0..3).any(|a| (i >> a) & 1 == 1 && !repeated[a]) {
            continue;
        }
        let pick = |a: usize| {
            let side = if (i >> a) & 1 == 1 { "y" } else { "x" };
            format!("c{}.{side}", AXES[a])
        };
        let q = format!("vec3<f32>({}, {}, {})", pick(0), pick(1), pick(2));
        if first {
            let _ = writeln!(body, "    var d = {c}({q});");
            first = false;
        } else {
            let _ = writeln!(body, "    d = min(d, {c}({q}));");
        }
    }
    body.push_str("    return d;\n");
    Ok(body)
}

/// A compiled scene on a context: its distances over grids and point lists.
///
/// ```no_run
/// use fractal_gpu::{GpuContext, Grid3, SceneKernel};
/// use fractal_sdf::{IntoNode, Scene, SdfExt, cuboid, sphere};
/// use glam::Vec3;
///
/// let scene = Scene::new(sphere(1.0).subtract(cuboid(Vec3::splat(0.6))).into_node())?;
/// let kernel = SceneKernel::new(&GpuContext::shared()?, &scene)?;
/// let d = kernel.grid(&Grid3::cube(-1.5, 1.5, 64))?;
/// assert_eq!(d.len(), 64 * 64 * 64);
/// let near = kernel.points(&[Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0)])?;
/// assert_eq!(near[1], 1.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct SceneKernel {
    gpu: GpuContext,
    shader: SceneShader,
    grid: wgpu::ComputePipeline,
    points: wgpu::ComputePipeline,
    tile_bytes: u64,
}

impl SceneKernel {
    /// Compiles `scene` ([`compile_scene`]) and its kernels for `gpu`.
    ///
    /// # Errors
    /// Those of [`compile_scene`]; [`Error::Gpu`] when the driver rejects the shader or a
    /// pipeline, [`Error::DeviceLost`] when the device is gone.
    pub fn new(gpu: &GpuContext, scene: &Scene) -> Result<Self, Error> {
        Self::from_shader(gpu, compile_scene(scene)?)
    }

    /// The kernels of an already compiled scene.
    ///
    /// # Errors
    /// As [`SceneKernel::new`], less the compiler's.
    pub fn from_shader(gpu: &GpuContext, shader: SceneShader) -> Result<Self, Error> {
        let [grid, points] = dispatch::compile(
            gpu,
            "fractal-gpu scene",
            shader.source(),
            ["scene_grid", "scene_points"],
        )?;
        Ok(Self {
            gpu: gpu.clone(),
            shader,
            grid,
            points,
            tile_bytes: DEFAULT_TILE_BYTES,
        })
    }

    /// The same kernels with at most `bytes` of buffers per dispatch: 4 bytes of output per
    /// grid point, 16 per listed point (12 in, 4 out). At least one z-slice (or one point)
    /// is always dispatched. The distances do not depend on the tiling.
    pub fn with_tile_bytes(mut self, bytes: u64) -> Self {
        self.tile_bytes = bytes.max(1);
        self
    }

    /// The context the kernels run on.
    pub fn context(&self) -> &GpuContext {
        &self.gpu
    }

    /// The compiled scene.
    pub fn shader(&self) -> &SceneShader {
        &self.shader
    }

    /// The scene's distance at every point of `grid`, x fastest (index
    /// `i + nx·(j + ny·k)`), at the points [`Grid3::point`] gives: the CPU's
    /// `scene.distance(Vec3::from(grid.point(i, j, k)))` up to the driver's rounding. An
    /// empty grid gives an empty vector.
    ///
    /// # Errors
    /// [`Error::LimitExceeded`] for more than [`MAX_SCENE_SAMPLES`] points, a slice wider
    /// than a dispatch or larger than a storage buffer, or a coordinate table larger than
    /// one (all checked before anything is allocated); [`Error::Unsupported`] for a grid
    /// whose origin, spacing or coordinates in `f32` are not finite; [`Error::Gpu`],
    /// [`Error::DeviceLost`] and [`Error::ReadBack`] from the device.
    pub fn grid(&self, grid: &Grid3) -> Result<Vec<f32>, Error> {
        grid.evaluate(
            &self.gpu,
            &self.grid,
            SdfGridParams::zeroed(),
            ("scene grid points", MAX_SCENE_SAMPLES),
            self.tile_bytes,
        )
    }

    /// The scene's distance at each of `points`, in order: the CPU's `scene.distance(p)` up
    /// to the driver's rounding.
    ///
    /// # Errors
    /// [`Error::LimitExceeded`] for more than [`MAX_SCENE_SAMPLES`] points (checked before
    /// anything is allocated); [`Error::Gpu`], [`Error::DeviceLost`] and [`Error::ReadBack`]
    /// from the device.
    pub fn points(&self, points: &[Vec3]) -> Result<Vec<f32>, Error> {
        let total = points.len() as u64;
        if total > MAX_SCENE_SAMPLES {
            return Err(Error::LimitExceeded {
                what: "scene points",
                requested: total,
                limit: MAX_SCENE_SAMPLES,
            });
        }
        if points.is_empty() {
            return Ok(Vec::new());
        }
        let gpu = &self.gpu;
        let limits = gpu.limits();
        let binding = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        // 12 bytes in and 4 out per point; the input is the larger binding.
        let per_tile = total
            .min(self.tile_bytes / 16)
            .min(binding / 12)
            .min(
                u64::from(limits.max_compute_workgroups_per_dimension) * u64::from(POINT_WORKGROUP),
            )
            .max(1);
        // At most MAX_SCENE_SAMPLES (2²⁶) points, so the counts fit a u32.
        let tiles = Tiles {
            rows: total as u32,
            per_tile: per_tile as u32,
        };
        let flat = |start: u32, count: u32| -> Vec<f32> {
            let (start, count) = (start as usize, count as usize);
            points[start..start + count]
                .iter()
                .flat_map(Vec3::to_array)
                .collect()
        };
        // The input holds one tile; each tile's points are written before its dispatch.
        let input = dispatch::input(
            gpu,
            "scene points",
            bytemuck::cast_slice(&flat(0, tiles.per_tile)),
            wgpu::BufferUsages::STORAGE,
        )?;
        let bytes = dispatch::Tiled {
            pipeline: &self.points,
            params: SdfPointParams::zeroed(),
            inputs: &[(4, &input)],
            output_binding: 1,
            tiles,
            row_bytes: 4,
        }
        .run_with_params_at(
            3,
            gpu,
            |p, _, count| p.count = count,
            |queue, start, count| {
                if start > 0 {
                    queue.write_buffer(&input, 0, bytemuck::cast_slice(&flat(start, count)));
                }
            },
            |count| (count.div_ceil(POINT_WORKGROUP), 1, 1),
        )?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }
}

impl SdfGridParams {
    /// All fields zero.
    pub fn zeroed() -> Self {
        bytemuck::Zeroable::zeroed()
    }
}

impl SdfPointParams {
    /// All fields zero.
    pub fn zeroed() -> Self {
        bytemuck::Zeroable::zeroed()
    }
}

/// The point `p` with the coordinates of the `axes` set replaced by their absolute values:
/// fractal-sdf's `Mirror`, as a WGSL expression.
pub(crate) fn mirrored_point(axes: glam::BVec3) -> String {
    let fold = |on: bool, v: &str| {
        if on {
            format!("abs(p.{v})")
        } else {
            format!("p.{v}")
        }
    };
    format!(
        "vec3<f32>({}, {}, {})",
        fold(axes.x, "x"),
        fold(axes.y, "y"),
        fold(axes.z, "z")
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use fractal_sdf::{IntoNode, capsule, sphere};

    /// The library's `const SDF_…: f32` literals, by name.
    fn library_constants() -> Vec<(String, f32)> {
        crate::wgsl::SDF
            .lines()
            .filter_map(|l| {
                let rest = l.strip_prefix("const SDF_")?;
                let (name, value) = rest.split_once(": f32 = ")?;
                let value = value.strip_suffix("f;")?;
                Some((name.to_owned(), value.parse().expect("a decimal literal")))
            })
            .collect()
    }

    #[test]
    fn library_constants_are_the_rust_bits() {
        use core::f32::consts::{FRAC_1_SQRT_2, FRAC_2_PI, SQRT_2};
        let expected = [
            ("HALF_SQRT_3", 0.866_025_4_f32),
            ("FRAC_1_SQRT_3", 0.577_350_26),
            ("FRAC_1_SQRT_2", FRAC_1_SQRT_2),
            ("TWO_MINUS_SQRT_2", 2.0 - SQRT_2),
            ("FRAC_2_PI", FRAC_2_PI),
        ];
        let found = library_constants();
        for (name, value) in expected {
            let (_, v) = found
                .iter()
                .find(|(n, _)| n == name)
                .unwrap_or_else(|| panic!("SDF_{name} is missing"));
            assert_eq!(v.to_bits(), value.to_bits(), "SDF_{name}");
        }
        // π/2 = A + B + C, with A and B short enough (≤ 11 significant bits) that n·A and
        // n·B are exact for |n| < 2¹³.
        let get = |n: &str| found.iter().find(|(k, _)| k == n).expect("present").1;
        let (a, b, c) = (get("PIO2_A"), get("PIO2_B"), get("PIO2_C"));
        let sum = f64::from(a) + f64::from(b) + f64::from(c);
        assert!((sum - core::f64::consts::FRAC_PI_2).abs() < 1e-14);
        for x in [a, b] {
            assert!((x.to_bits() & 0x7f_ffff).trailing_zeros() >= 12, "{x}");
        }
    }

    /// `sdf_sin_cos` of the library, operation for operation (no fused multiply-add), with
    /// its constants `[2/π, A, B, C]`.
    fn sin_cos(x: f32, [two_pi, a, b, c]: [f32; 4]) -> (f32, f32) {
        let n = (x * two_pi).round_ties_even();
        let r = ((x - n * a) - n * b) - n * c;
        let z = r * r;
        let s = ((-1.951_529_6e-4_f32 * z + 8.332_161e-3) * z - 1.666_665_5e-1) * z * r + r;
        let cs = ((2.443_315_7e-5_f32 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2) * z * z - 0.5 * z
            + 1.0;
        match (n as i32) & 3 {
            0 => (s, cs),
            1 => (cs, -s),
            2 => (-s, -cs),
            _ => (-cs, s),
        }
    }

    #[test]
    fn the_library_sine_and_cosine_stay_close_to_libm() {
        let found = library_constants();
        let get = |name: &str| found.iter().find(|(n, _)| n == name).expect("present").1;
        let k = ["FRAC_2_PI", "PIO2_A", "PIO2_B", "PIO2_C"].map(get);
        let mut worst = 0.0f32;
        let n = 200_000;
        for i in 0..=n {
            let x = -1e4 + 2e4 * (i as f32 / n as f32);
            let (s, c) = sin_cos(x, k);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        assert!(worst <= 1e-7, "{worst:e}");
    }

    #[test]
    fn literals_round_trip_to_the_same_bits() {
        let node = sphere(1.0).into_node();
        let l = Lit {
            node: &node,
            path: "root",
        };
        for x in [
            0.1f32,
            -0.0,
            1e-7,
            -3.75,
            f32::MAX,
            f32::MIN_POSITIVE,
            1e-45,
            123_456_790.0,
            0.866_025_4,
        ] {
            let s = l.f(x).expect("finite");
            let body = s
                .trim_start_matches("(-")
                .trim_end_matches(')')
                .trim_end_matches('f');
            let mut back: f32 = body.parse().expect("a decimal literal");
            if s.starts_with("(-") {
                back = -back;
            }
            assert_eq!(back.to_bits(), x.to_bits(), "{x} as {s}");
        }
        assert!(matches!(l.f(f32::INFINITY), Err(Error::Unsupported(_))));
    }

    #[test]
    fn a_derived_constant_that_overflows_is_refused_with_the_node() {
        // |b − a|² = 10⁻⁴⁰ is subnormal, so its reciprocal overflows f32.
        let node = capsule(Vec3::ZERO, Vec3::new(1e-20, 0.0, 0.0), 0.5).into_node();
        let scene = Scene::new(node).expect("a valid capsule");
        match compile_scene(&scene) {
            Err(Error::Unsupported(m)) => assert!(m.contains("Capsule node at root"), "{m}"),
            other => panic!("expected Unsupported, got {other:?}"),
        }
    }

    #[test]
    fn fixed_literals_are_exact_or_refused() {
        let lit = |x| fixed_literal(x).expect("representable");
        assert_eq!(lit(0.0), "vec3<u32>(0u, 0u, 0u)");
        assert_eq!(lit(-0.0), "vec3<u32>(0u, 0u, 0u)");
        assert_eq!(lit(1.5), "vec3<u32>(0u, 2147483648u, 1u)");
        // −0.5 in two's complement: the integer word all ones, the fraction ½.
        assert_eq!(lit(-0.5), "vec3<u32>(0u, 2147483648u, 4294967295u)");
        // 2⁻²⁴ is bit 40 of the 96-bit word.
        assert_eq!(lit(1.0 / 16_777_216.0), "vec3<u32>(0u, 256u, 0u)");
        assert!(fixed_literal(0.1).is_none());
        assert!(fixed_literal(f64::NAN).is_none());
        assert!(fixed_literal(f64::INFINITY).is_none());
        for k in 0..fractal_noise::MAX_OCTAVES as usize {
            for a in 0..3 {
                assert!(fixed_literal(octave_offset(k, a)).is_some(), "{k} {a}");
            }
        }
    }

    #[test]
    fn the_included_sources_lose_only_their_bindings_and_entry_points() {
        let noise = noise_library().expect("noise.wgsl as expected");
        assert!(!noise.contains("@group(") && !noise.contains("@compute"));
        assert!(noise.contains("fn keep(") && noise.contains("sdf_noise_zero"));
        assert!(noise.contains("fn sdf_noise_perlin3("));
        let fractal = fractal_library().expect("fractal3d.wgsl as expected");
        assert!(!fractal.contains("@group(") && !fractal.contains("@compute"));
        assert!(fractal.contains("var<private> fractal: Fractal3dParams;"));
        assert!(fractal.contains("fn fractal_distance("));
    }

    #[test]
    fn node_kinds_are_variant_names() {
        assert_eq!(kind(&sphere(1.0).into_node()), "Sphere");
    }
}
