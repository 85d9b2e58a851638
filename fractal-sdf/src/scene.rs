//! The runtime scene graph: one enum, [`Node`], whose tree can be built from data (and, with
//! the `serde` feature, read from JSON or any serde format), validated, rendered, meshed and
//! compiled to WGSL by fractal-gpu.
//!
//! A node holds the same structs as the static combinator API ([`Sphere`],
//! [`SmoothUnion`], [`Translate`], …) with [`Node`] children, and evaluates them with the
//! same generic bodies, so a static tree and its [`IntoNode::into_node`] give the same
//! distances bit for bit (the tests check it on every node kind).

use glam::Vec3;

use crate::colour::Coloured;
use crate::csg::{
    ChamferIntersection, ChamferSubtraction, ChamferUnion, Intersection, Subtraction, Union,
};
use crate::deform::{Bend, Twist};
use crate::domain::{
    Elongate, Mirror, Onion, Repeat, RepeatLimited, Rotate, Round, Scale, Symmetry, Translate,
};
use crate::error::Error;
use crate::fractal::{Fractal, Fractal3d, FractalColouring};
use crate::primitive::{
    BoxFrame, CappedCone, CappedCylinder, CappedTorus, Capsule, Cone, Cuboid, Cylinder, Ellipsoid,
    HexPrism, Link, Octahedron, Plane, Quad, RoundCone, RoundedBox, RoundedCylinder, Sphere, Torus,
    TriPrism, Triangle,
};
use crate::sdf::{Aabb, Surface, impl_sdf};
use crate::shape2d::{Circle, Extrude, Polygon, Rectangle, Revolve, Segment2, impl_sdf2};
use crate::smooth::{SmoothIntersection, SmoothSubtraction, SmoothUnion, SmoothUnionN};
use crate::value::{V2, V3, Value};
#[cfg(feature = "noise")]
use crate::{deform::Displace, features::noise::FbmDisplacement};

/// The deepest tree [`Node::validate`] accepts: the root is at depth 1. Evaluation recurses
/// once per level, so the limit keeps the stack small on every thread.
pub const MAX_DEPTH: usize = 64;

/// The most nodes [`Node::validate`] accepts in one tree.
pub const MAX_NODES: usize = 1 << 16;

/// A 2D shape of the runtime scene graph, extruded or revolved by [`Node::Extrude`] and
/// [`Node::Revolve`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Shape2 {
    /// A [`Circle`].
    Circle(Circle),
    /// A [`Rectangle`].
    Rectangle(Rectangle),
    /// A [`Segment2`] (a rounded segment).
    Segment(Segment2),
    /// A [`Polygon`].
    Polygon(Polygon),
}

macro_rules! dispatch2 {
    ($shape:expr, $s:ident => $body:expr) => {
        match $shape {
            Shape2::Circle($s) => $body,
            Shape2::Rectangle($s) => $body,
            Shape2::Segment($s) => $body,
            Shape2::Polygon($s) => $body,
        }
    };
}

impl Shape2 {
    /// The distance at `p`, for a point or for lanes.
    #[inline(always)]
    pub fn eval<F: Value>(&self, p: V2<F>) -> F {
        dispatch2!(self, s => s.eval(p))
    }
}

impl_sdf2!(Shape2 {
    fn check(&self) -> Result<(), Error> {
        dispatch2!(self, s => s.check())
    }
    fn lipschitz(&self) -> f32 {
        dispatch2!(self, s => s.lipschitz())
    }
    fn bounds(&self) -> [glam::Vec2; 2] {
        dispatch2!(self, s => s.bounds())
    }
});

/// A node of the runtime scene graph: a primitive, a 3D fractal, or an operator over child
/// nodes.
///
/// Build one from data, or from a static tree with [`IntoNode::into_node`]; check it with
/// [`Node::validate`] (or wrap it in a [`Scene`], which does) before trusting parameters that
/// came from outside. Every variant holds the struct of the same name documented elsewhere
/// in this crate, whose docs give its formula, whether it is exact or a bound, and its
/// Lipschitz constant.
///
/// ```
/// use fractal_sdf::{IntoNode, Node, Sdf, SdfExt, sphere, torus};
/// use glam::Vec3;
///
/// let static_tree = sphere(1.0)
///     .translate(Vec3::new(0.0, 0.5, 0.0))
///     .smooth_union(torus(1.0, 0.25), 0.05);
/// let node: Node = static_tree.into_node();
/// node.validate()?;
/// let p = Vec3::new(0.3, 1.2, -0.4);
/// assert_eq!(node.distance(p).to_bits(), static_tree.distance(p).to_bits());
/// # Ok::<(), fractal_sdf::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[allow(
    missing_docs,
    reason = "each variant holds the documented struct of its name"
)]
pub enum Node {
    Sphere(Sphere),
    Cuboid(Cuboid),
    RoundedBox(RoundedBox),
    BoxFrame(BoxFrame),
    Torus(Torus),
    CappedTorus(CappedTorus),
    Link(Link),
    Cylinder(Cylinder),
    CappedCylinder(CappedCylinder),
    RoundedCylinder(RoundedCylinder),
    Cone(Cone),
    CappedCone(CappedCone),
    RoundCone(RoundCone),
    Capsule(Capsule),
    Plane(Plane),
    HexPrism(HexPrism),
    TriPrism(TriPrism),
    Octahedron(Octahedron),
    Ellipsoid(Ellipsoid),
    Triangle(Triangle),
    Quad(Quad),
    Extrude(Box<Extrude<Shape2>>),
    Revolve(Box<Revolve<Shape2>>),
    /// Any of the five 3D fractals of fractal-core.
    Fractal(Box<Fractal<Fractal3d>>),
    Union(Box<Union<Self, Self>>),
    Intersection(Box<Intersection<Self, Self>>),
    Subtraction(Box<Subtraction<Self, Self>>),
    SmoothUnion(Box<SmoothUnion<Self, Self>>),
    SmoothIntersection(Box<SmoothIntersection<Self, Self>>),
    SmoothSubtraction(Box<SmoothSubtraction<Self, Self>>),
    ChamferUnion(Box<ChamferUnion<Self, Self>>),
    ChamferIntersection(Box<ChamferIntersection<Self, Self>>),
    ChamferSubtraction(Box<ChamferSubtraction<Self, Self>>),
    SmoothUnionN(SmoothUnionN<Self>),
    Translate(Box<Translate<Self>>),
    Rotate(Box<Rotate<Self>>),
    Scale(Box<Scale<Self>>),
    Mirror(Box<Mirror<Self>>),
    Symmetry(Box<Symmetry<Self>>),
    Repeat(Box<Repeat<Self>>),
    RepeatLimited(Box<RepeatLimited<Self>>),
    Elongate(Box<Elongate<Self>>),
    Round(Box<Round<Self>>),
    Onion(Box<Onion<Self>>),
    Twist(Box<Twist<Self>>),
    Bend(Box<Bend<Self>>),
    /// Displacement by FBM noise (the `noise` feature).
    #[cfg(feature = "noise")]
    Displace(Box<Displace<Self, FbmDisplacement>>),
    Coloured(Box<Coloured<Self>>),
}

/// `match` over every variant of [`Node`], binding the struct it holds to `$n`.
macro_rules! dispatch {
    ($node:expr, $n:ident => $body:expr) => {
        match $node {
            Node::Sphere($n) => $body,
            Node::Cuboid($n) => $body,
            Node::RoundedBox($n) => $body,
            Node::BoxFrame($n) => $body,
            Node::Torus($n) => $body,
            Node::CappedTorus($n) => $body,
            Node::Link($n) => $body,
            Node::Cylinder($n) => $body,
            Node::CappedCylinder($n) => $body,
            Node::RoundedCylinder($n) => $body,
            Node::Cone($n) => $body,
            Node::CappedCone($n) => $body,
            Node::RoundCone($n) => $body,
            Node::Capsule($n) => $body,
            Node::Plane($n) => $body,
            Node::HexPrism($n) => $body,
            Node::TriPrism($n) => $body,
            Node::Octahedron($n) => $body,
            Node::Ellipsoid($n) => $body,
            Node::Triangle($n) => $body,
            Node::Quad($n) => $body,
            Node::Extrude($n) => $body,
            Node::Revolve($n) => $body,
            Node::Fractal($n) => $body,
            Node::Union($n) => $body,
            Node::Intersection($n) => $body,
            Node::Subtraction($n) => $body,
            Node::SmoothUnion($n) => $body,
            Node::SmoothIntersection($n) => $body,
            Node::SmoothSubtraction($n) => $body,
            Node::ChamferUnion($n) => $body,
            Node::ChamferIntersection($n) => $body,
            Node::ChamferSubtraction($n) => $body,
            Node::SmoothUnionN($n) => $body,
            Node::Translate($n) => $body,
            Node::Rotate($n) => $body,
            Node::Scale($n) => $body,
            Node::Mirror($n) => $body,
            Node::Symmetry($n) => $body,
            Node::Repeat($n) => $body,
            Node::RepeatLimited($n) => $body,
            Node::Elongate($n) => $body,
            Node::Round($n) => $body,
            Node::Onion($n) => $body,
            Node::Twist($n) => $body,
            Node::Bend($n) => $body,
            #[cfg(feature = "noise")]
            Node::Displace($n) => $body,
            Node::Coloured($n) => $body,
        }
    };
}

/// One arm of [`Node::eval`] in builds with debug assertions: the held struct's distance,
/// which is its own `eval`, behind an ordinary `#[inline]` call.
///
/// Those bodies are `#[inline(always)]`, so that a static tree compiles to one function
/// inside the SIMD dispatch. Unoptimised, that put the temporaries of every arm in
/// `Node::eval`'s one frame (about 650 KB at [`Lanes`](crate::Lanes)), once per level of
/// the tree, and a debug build of the `raymarch` example overflowed a rayon worker's 2 MiB
/// stack. An unoptimised build keeps this call out of line, so each arm has a frame of its
/// own. Builds without debug assertions (release, bench) call `eval` directly, as before.
#[cfg(debug_assertions)]
#[inline]
fn eval_arm<S: crate::Sdf, F: Value>(n: &S, p: V3<F>) -> F {
    F::eval(n, p)
}

impl Node {
    /// The distance at `p`, for a point or for lanes: the held struct's own `eval`.
    #[inline]
    pub fn eval<F: Value>(&self, p: V3<F>) -> F {
        #[cfg(debug_assertions)]
        return dispatch!(self, n => eval_arm(n, p));
        #[cfg(not(debug_assertions))]
        dispatch!(self, n => n.eval(p))
    }

    /// The child nodes, in order (none for primitives and fractals).
    pub fn children(&self) -> Vec<&Self> {
        match self {
            Self::Union(n) => vec![&n.a, &n.b],
            Self::Intersection(n) => vec![&n.a, &n.b],
            Self::Subtraction(n) => vec![&n.a, &n.b],
            Self::SmoothUnion(n) => vec![&n.a, &n.b],
            Self::SmoothIntersection(n) => vec![&n.a, &n.b],
            Self::SmoothSubtraction(n) => vec![&n.a, &n.b],
            Self::ChamferUnion(n) => vec![&n.a, &n.b],
            Self::ChamferIntersection(n) => vec![&n.a, &n.b],
            Self::ChamferSubtraction(n) => vec![&n.a, &n.b],
            Self::SmoothUnionN(n) => n.children.iter().collect(),
            Self::Translate(n) => vec![&n.shape],
            Self::Rotate(n) => vec![&n.shape],
            Self::Scale(n) => vec![&n.shape],
            Self::Mirror(n) => vec![&n.shape],
            Self::Symmetry(n) => vec![&n.shape],
            Self::Repeat(n) => vec![&n.shape],
            Self::RepeatLimited(n) => vec![&n.shape],
            Self::Elongate(n) => vec![&n.shape],
            Self::Round(n) => vec![&n.shape],
            Self::Onion(n) => vec![&n.shape],
            Self::Twist(n) => vec![&n.shape],
            Self::Bend(n) => vec![&n.shape],
            #[cfg(feature = "noise")]
            Self::Displace(n) => vec![&n.shape],
            Self::Coloured(n) => vec![&n.shape],
            _ => Vec::new(),
        }
    }

    /// The number of nodes in the tree, this one included.
    pub fn node_count(&self) -> usize {
        1 + self
            .children()
            .iter()
            .map(|c| c.node_count())
            .sum::<usize>()
    }

    /// The depth of the tree: `1` for a leaf.
    pub fn depth(&self) -> usize {
        1 + self.children().iter().map(|c| c.depth()).max().unwrap_or(0)
    }

    /// The parameters of this node alone (not its children), as its checked constructor
    /// would check them.
    fn check_own(&self) -> Result<(), Error> {
        match self {
            Self::Sphere(n) => n.check(),
            Self::Cuboid(n) => n.check(),
            Self::RoundedBox(n) => n.check(),
            Self::BoxFrame(n) => n.check(),
            Self::Torus(n) => n.check(),
            Self::CappedTorus(n) => n.check(),
            Self::Link(n) => n.check(),
            Self::Cylinder(n) => n.check(),
            Self::CappedCylinder(n) => n.check(),
            Self::RoundedCylinder(n) => n.check(),
            Self::Cone(n) => n.check(),
            Self::CappedCone(n) => n.check(),
            Self::RoundCone(n) => n.check(),
            Self::Capsule(n) => n.check(),
            Self::Plane(n) => n.check(),
            Self::HexPrism(n) => n.check(),
            Self::TriPrism(n) => n.check(),
            Self::Octahedron(n) => n.check(),
            Self::Ellipsoid(n) => n.check(),
            Self::Triangle(n) => n.check(),
            Self::Quad(n) => n.check(),
            Self::Extrude(n) => n.check(),
            Self::Revolve(n) => n.check(),
            Self::Fractal(n) => check_colouring(n.colouring()),
            Self::Union(_) | Self::Intersection(_) | Self::Subtraction(_) | Self::Mirror(_) => {
                Ok(())
            }
            Self::SmoothUnion(n) => n.check(),
            Self::SmoothIntersection(n) => n.check(),
            Self::SmoothSubtraction(n) => n.check(),
            Self::ChamferUnion(n) => n.check(),
            Self::ChamferIntersection(n) => n.check(),
            Self::ChamferSubtraction(n) => n.check(),
            Self::SmoothUnionN(n) => n.check(),
            Self::Translate(n) => n.check(),
            Self::Rotate(n) => n.check(),
            Self::Scale(n) => n.check(),
            Self::Symmetry(n) => n.check(),
            Self::Repeat(n) => n.check(),
            Self::RepeatLimited(n) => n.check(),
            Self::Elongate(n) => n.check(),
            Self::Round(n) => n.check(),
            Self::Onion(n) => n.check(),
            Self::Twist(n) => n.check(),
            Self::Bend(n) => n.check(),
            #[cfg(feature = "noise")]
            Self::Displace(n) => n.check(),
            Self::Coloured(n) => n.check(),
        }
    }

    /// Checks the whole tree: every node's parameters as its checked constructor would
    /// (finite, non-negative sizes, `k > 0` …, an orthonormal rotation, a non-empty n-ary
    /// union), a depth of at most [`MAX_DEPTH`] and at most [`MAX_NODES`] nodes.
    ///
    /// A tree built from data (deserialised, or assembled by hand from `pub` fields) may
    /// hold anything; evaluating an unchecked tree never panics, but its distances may be
    /// meaningless.
    ///
    /// # Errors
    /// [`Error::AtNode`] with the path of the first offending node (child indices from the
    /// root, `"root.1.0"`) and the parameter error; [`Error::InvalidScene`] for a tree too deep
    /// or too large.
    ///
    /// ```
    /// use fractal_sdf::{Error, IntoNode, MAX_DEPTH, SdfExt, sphere};
    /// use glam::Vec3;
    /// let mut node = sphere(1.0).into_node();
    /// for _ in 1..MAX_DEPTH {
    ///     node = node.translate(Vec3::X).into_node();
    /// }
    /// assert!(node.validate().is_ok());
    /// let too_deep = node.translate(Vec3::X).into_node();
    /// assert!(matches!(too_deep.validate(), Err(Error::InvalidScene { .. })));
    /// ```
    pub fn validate(&self) -> Result<(), Error> {
        let mut count = 0;
        self.validate_at(&mut String::from("root"), 1, &mut count)
    }

    fn validate_at(&self, path: &mut String, depth: usize, count: &mut usize) -> Result<(), Error> {
        *count += 1;
        if depth > MAX_DEPTH {
            return Err(Error::InvalidScene {
                path: path.clone(),
                reason: format!("the tree is deeper than MAX_DEPTH = {MAX_DEPTH}"),
            });
        }
        if *count > MAX_NODES {
            return Err(Error::InvalidScene {
                path: path.clone(),
                reason: format!("the tree has more than MAX_NODES = {MAX_NODES} nodes"),
            });
        }
        self.check_own().map_err(|source| match source {
            // The n-ary check reports its own path as `root`: put it where it is.
            Error::InvalidScene { reason, .. } => Error::InvalidScene {
                path: path.clone(),
                reason,
            },
            source => Error::AtNode {
                path: path.clone(),
                source: Box::new(source),
            },
        })?;
        for (i, child) in self.children().into_iter().enumerate() {
            let len = path.len();
            path.push_str(&format!(".{i}"));
            child.validate_at(path, depth + 1, count)?;
            path.truncate(len);
        }
        Ok(())
    }
}

fn check_colouring(c: FractalColouring) -> Result<(), Error> {
    use crate::error::finite;
    match c {
        FractalColouring::Solid(rgb) => crate::error::finite_vec("colour", rgb).map(|_| ()),
        FractalColouring::Iterations { palette, .. } => check_palette(&palette),
        FractalColouring::Trap { palette, scale } => {
            finite("scale", scale)?;
            check_palette(&palette)
        }
    }
}

fn check_palette(p: &fractal_core::CosinePalette) -> Result<(), Error> {
    for v in [p.a, p.b, p.c, p.d].into_iter().flatten() {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                name: "palette",
                value: v,
            });
        }
    }
    Ok(())
}

impl_sdf!(Node {
    fn lipschitz(&self) -> f32 {
        dispatch!(self, n => n.lipschitz())
    }
    fn bounds(&self) -> Aabb {
        dispatch!(self, n => n.bounds())
    }
    fn surface(&self, p: Vec3) -> Surface {
        dispatch!(self, n => n.surface(p))
    }
    fn gradient(&self, p: Vec3) -> Option<Vec3> {
        dispatch!(self, n => n.gradient(p))
    }
});

/// A [`Node`] tree that has passed [`Node::validate`]: what renderers, meshers and
/// fractal-gpu take from untrusted data. With the `serde` feature it deserialises from the
/// node's own format and validates on the way in.
///
/// ```
/// use fractal_sdf::{IntoNode, Scene, Sdf, sphere};
/// use glam::Vec3;
/// let scene = Scene::new(sphere(1.0).into_node())?;
/// assert_eq!(scene.distance(Vec3::new(2.0, 0.0, 0.0)), 1.0);
/// # Ok::<(), fractal_sdf::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "Node", into = "Node")
)]
pub struct Scene {
    root: Node,
}

impl Scene {
    /// The scene of `root`, once it validates.
    ///
    /// # Errors
    /// Those of [`Node::validate`].
    pub fn new(root: Node) -> Result<Self, Error> {
        root.validate()?;
        Ok(Self { root })
    }

    /// The root node.
    pub fn root(&self) -> &Node {
        &self.root
    }

    /// The root node, giving up the validation guarantee.
    pub fn into_root(self) -> Node {
        self.root
    }
}

impl TryFrom<Node> for Scene {
    type Error = Error;
    fn try_from(root: Node) -> Result<Self, Error> {
        Self::new(root)
    }
}

impl From<Scene> for Node {
    fn from(s: Scene) -> Self {
        s.root
    }
}

impl Scene {
    /// The distance at `p`, for a point or for lanes.
    #[inline]
    pub fn eval<F: Value>(&self, p: V3<F>) -> F {
        self.root.eval(p)
    }
}

impl_sdf!(Scene {
    fn lipschitz(&self) -> f32 {
        self.root.lipschitz()
    }
    fn bounds(&self) -> Aabb {
        self.root.bounds()
    }
    fn surface(&self, p: Vec3) -> Surface {
        self.root.surface(p)
    }
    fn gradient(&self, p: Vec3) -> Option<Vec3> {
        self.root.gradient(p)
    }
});

/// Conversion of a static tree (the types [`SdfExt`](crate::SdfExt) and the builders
/// produce) into the runtime [`Node`] with the same numbers.
pub trait IntoNode {
    /// The same shape as a [`Node`] tree.
    fn into_node(self) -> Node;
}

/// Conversion of a 2D shape into the runtime [`Shape2`].
pub trait IntoShape2 {
    /// The same shape as a [`Shape2`].
    fn into_shape2(self) -> Shape2;
}

impl IntoNode for Node {
    fn into_node(self) -> Node {
        self
    }
}

impl IntoNode for Scene {
    fn into_node(self) -> Node {
        self.root
    }
}

impl IntoShape2 for Shape2 {
    fn into_shape2(self) -> Shape2 {
        self
    }
}

macro_rules! leaves {
    ($($ty:ident),* $(,)?) => {$(
        impl IntoNode for $ty {
            fn into_node(self) -> Node {
                Node::$ty(self)
            }
        }
        impl From<$ty> for Node {
            fn from(s: $ty) -> Self {
                Node::$ty(s)
            }
        }
    )*};
}
leaves!(
    Sphere,
    Cuboid,
    RoundedBox,
    BoxFrame,
    Torus,
    CappedTorus,
    Link,
    Cylinder,
    CappedCylinder,
    RoundedCylinder,
    Cone,
    CappedCone,
    RoundCone,
    Capsule,
    Plane,
    HexPrism,
    TriPrism,
    Octahedron,
    Ellipsoid,
    Triangle,
    Quad,
);

macro_rules! leaves2 {
    ($($ty:ident => $v:ident),* $(,)?) => {$(
        impl IntoShape2 for $ty {
            fn into_shape2(self) -> Shape2 {
                Shape2::$v(self)
            }
        }
    )*};
}
leaves2!(Circle => Circle, Rectangle => Rectangle, Segment2 => Segment, Polygon => Polygon);

impl<S: IntoShape2> IntoNode for Extrude<S> {
    fn into_node(self) -> Node {
        Node::Extrude(Box::new(Extrude {
            shape: self.shape.into_shape2(),
            half_height: self.half_height,
        }))
    }
}

impl<S: IntoShape2> IntoNode for Revolve<S> {
    fn into_node(self) -> Node {
        Node::Revolve(Box::new(Revolve {
            shape: self.shape.into_shape2(),
            offset: self.offset,
        }))
    }
}

impl<D: Into<Fractal3d>> IntoNode for Fractal<D>
where
    D: fractal_core::DistanceEstimator<f32>,
{
    fn into_node(self) -> Node {
        let colouring = self.colouring();
        let estimator: Fractal3d = self.into_estimator().into();
        Node::Fractal(Box::new(Fractal::new(estimator).with_colouring(colouring)))
    }
}

macro_rules! binaries {
    ($($ty:ident { $($f:ident),* }),* $(,)?) => {$(
        impl<A: IntoNode, B: IntoNode> IntoNode for $ty<A, B> {
            fn into_node(self) -> Node {
                Node::$ty(Box::new($ty {
                    a: self.a.into_node(),
                    b: self.b.into_node(),
                    $($f: self.$f,)*
                }))
            }
        }
    )*};
}
binaries!(
    Union {},
    Intersection {},
    Subtraction {},
    SmoothUnion { k, blend },
    SmoothIntersection { k, blend },
    SmoothSubtraction { k, blend },
    ChamferUnion { r },
    ChamferIntersection { r },
    ChamferSubtraction { r },
);

macro_rules! unaries {
    ($($ty:ident { $($f:ident),* }),* $(,)?) => {$(
        impl<S: IntoNode> IntoNode for $ty<S> {
            fn into_node(self) -> Node {
                Node::$ty(Box::new($ty {
                    shape: self.shape.into_node(),
                    $($f: self.$f,)*
                }))
            }
        }
    )*};
}
unaries!(
    Translate { offset },
    Rotate { inverse },
    Scale { factor },
    Mirror { axes },
    Symmetry { normal, offset },
    Repeat { period },
    RepeatLimited { period, counts },
    Elongate { half },
    Round { radius },
    Onion { thickness },
    Twist { rate, radius },
    Bend { rate, radius },
    Coloured { colour },
);

#[cfg(feature = "noise")]
impl<S: IntoNode> IntoNode for Displace<S, FbmDisplacement> {
    fn into_node(self) -> Node {
        Node::Displace(Box::new(Displace {
            shape: self.shape.into_node(),
            field: self.field,
        }))
    }
}

impl<S: IntoNode> IntoNode for SmoothUnionN<S> {
    fn into_node(self) -> Node {
        Node::SmoothUnionN(SmoothUnionN {
            children: self.children.into_iter().map(IntoNode::into_node).collect(),
            k: self.k,
            blend: self.blend,
        })
    }
}
