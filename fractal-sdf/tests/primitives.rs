//! Primitive shapes: every 3D primitive and every 2D shape (through extrusion and
//! revolution) against brute force over its true surface.
//!
//! Oracles are geometry, in f64: each surface is parametrised piece by piece (faces, tubes,
//! caps, patches of revolution), sampled on a grid, and the nearest samples are refined by
//! a local pattern search until the parameter step is below 1e-10, so the oracle distance is
//! accurate to far below the 1e-4 tolerance. Inside/outside comes from the implicit
//! inequality of each solid (or, for unions and offsets, from point-to-segment and
//! point-to-arc distances), never from the code under test.
//!
//! Tolerance: exact shapes agree within `1e-4 · max(|true|, 0.1)` (shapes are of size 0.3 to
//! 2, so the floor 0.1 is a tenth of their scale); bounds satisfy `|d| ≤ true + that`.

use core::f64::consts::{FRAC_PI_2, PI, TAU};
use std::rc::Rc;

use fractal_sdf::{
    Aabb, Error, MAX_POLYGON_VERTICES, Sdf, Sdf2, Sdf2Ext, distance_batch, distance_batch_at,
};
use fractal_sdf::{
    BoxFrame, CappedCone, CappedCylinder, CappedTorus, Capsule, Circle, Cone, Cuboid, Cylinder,
    Ellipsoid, Extrude, HexPrism, Link, Octahedron, Plane, Polygon, Quad, Rectangle, Revolve,
    RoundCone, RoundedBox, RoundedCylinder, Segment2, Sphere, Torus, TriPrism, Triangle,
};
use glam::{DVec2, DVec3, Vec2, Vec3};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

// ---------------------------------------------------------------------------------------
// The brute-force oracle.

type Patch = Rc<dyn Fn(f64, f64) -> DVec3>;
type Pred = Rc<dyn Fn(DVec3) -> bool>;

/// How a shape's distance relates to the true one.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Exact,
    /// Exact outside, a bound inside.
    ExactOutside,
    /// Exact inside, a bound outside.
    ExactInside,
    Bound,
}

#[derive(Clone)]
struct Oracle {
    patches: Vec<Patch>,
    inside: Pred,
    /// Surface samples must satisfy this (unions: not strictly inside another part).
    valid: Option<Pred>,
}

/// A distinct candidate position: its distance, the parameter pairs that give it, the point.
type Chosen = (f64, Vec<(f64, f64)>, DVec3);

const GRID: usize = 24;
/// Refined candidates per patch.
const TOP: usize = 4;

impl Oracle {
    fn new(patches: Vec<Patch>, inside: impl Fn(DVec3) -> bool + 'static) -> Self {
        Self {
            patches,
            inside: Rc::new(inside),
            valid: None,
        }
    }

    fn ok(&self, q: DVec3) -> bool {
        self.valid.as_ref().is_none_or(|v| v(q))
    }

    /// The unsigned distance from `p` to the surface.
    fn distance(&self, p: DVec3) -> f64 {
        let mut best = f64::INFINITY;
        for patch in &self.patches {
            // Every grid sample, with its distance (infinite where not a valid surface point).
            let n = GRID + 1;
            let mut grid = vec![(f64::INFINITY, DVec3::ZERO); n * n];
            for i in 0..n {
                for j in 0..n {
                    let q = patch(i as f64 / GRID as f64, j as f64 / GRID as f64);
                    if self.ok(q) {
                        grid[i * n + j] = ((q - p).length(), q);
                    }
                }
            }
            let at = |i: usize, j: usize| (i as f64 / GRID as f64, j as f64 / GRID as f64);
            let mut starts: Vec<(f64, f64, f64)> = Vec::new();
            // Every local minimum of the grid (no neighbour nearer): one start per basin, so
            // a basin whose samples are all farther than another's is still refined (seen on
            // an arc overlapping itself, where one end's samples crowded out the true basin).
            for i in 0..n {
                for j in 0..n {
                    let d0 = grid[i * n + j].0;
                    if !d0.is_finite() {
                        continue;
                    }
                    let lowest = (i.saturating_sub(1)..=(i + 1).min(GRID)).all(|a| {
                        (j.saturating_sub(1)..=(j + 1).min(GRID)).all(|b| grid[a * n + b].0 >= d0)
                    });
                    if lowest {
                        let (u, v) = at(i, j);
                        starts.push((d0, u, v));
                    }
                }
            }
            // And the best samples at distinct positions, each with every parameter pair
            // that gives it: at a pole of a revolved patch all the pairs of one row meet, and
            // the refinement must start from the one whose direction leads to the nearest
            // point (a search from an arbitrary one stalls at the pole: seen on a round cone,
            // 0.027 too far).
            let mut cands: Vec<(f64, usize)> = grid
                .iter()
                .enumerate()
                .filter(|(_, g)| g.0.is_finite())
                .map(|(k, g)| (g.0, k))
                .collect();
            cands.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut chosen: Vec<Chosen> = Vec::new();
            for &(d0, k) in &cands {
                let (uv, q) = (at(k / n, k % n), grid[k].1);
                if let Some(c) = chosen.iter_mut().find(|c| (c.2 - q).length() < 1e-9) {
                    c.1.push(uv);
                    continue;
                }
                if chosen.len() == TOP {
                    if d0 > chosen[TOP - 1].0 + 1e-9 {
                        break;
                    }
                    continue;
                }
                chosen.push((d0, vec![uv], q));
            }
            for (d0, pairs, _) in &chosen {
                starts.extend(pairs.iter().map(|&(u, v)| (*d0, u, v)));
            }
            for (d0, u0, v0) in starts {
                best = best.min(self.refine(patch, p, u0, v0, d0));
            }
        }
        best
    }

    fn refine(&self, patch: &Patch, p: DVec3, mut u: f64, mut v: f64, mut d: f64) -> f64 {
        let mut step = 1.0 / GRID as f64;
        let mut iters = 0;
        while step > 1e-10 && iters < 2000 {
            iters += 1;
            let mut moved = false;
            for (du, dv) in [
                (1.0, 0.0),
                (-1.0, 0.0),
                (0.0, 1.0),
                (0.0, -1.0),
                (1.0, 1.0),
                (1.0, -1.0),
                (-1.0, 1.0),
                (-1.0, -1.0),
            ] {
                let (nu, nv) = (
                    (u + du * step).clamp(0.0, 1.0),
                    (v + dv * step).clamp(0.0, 1.0),
                );
                let q = patch(nu, nv);
                if !self.ok(q) {
                    continue;
                }
                let nd = (q - p).length();
                if nd < d {
                    (u, v, d) = (nu, nv, nd);
                    moved = true;
                    break;
                }
            }
            if !moved {
                step *= 0.5;
            }
        }
        d
    }

    /// Grid samples of the surface (for the bounds tests).
    fn samples(&self, n: usize) -> Vec<DVec3> {
        let mut out = Vec::new();
        for patch in &self.patches {
            for i in 0..=n {
                for j in 0..=n {
                    let q = patch(i as f64 / n as f64, j as f64 / n as f64);
                    if self.ok(q) {
                        out.push(q);
                    }
                }
            }
        }
        out
    }
}

/// A full turn for a periodic parameter, overlapping itself by a tenth at each end so the
/// local refinement never has to cross the seam.
fn wrap(v: f64) -> f64 {
    TAU * (1.2 * v - 0.1)
}

/// Two unit vectors completing `a` (unit) to an orthonormal basis.
fn basis(a: DVec3) -> (DVec3, DVec3) {
    let t = if a.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let n1 = a.cross(t).normalize();
    (n1, a.cross(n1))
}

fn rect(o: DVec3, e1: DVec3, e2: DVec3) -> Patch {
    Rc::new(move |u, v| o + e1 * u + e2 * v)
}

/// The triangle `a b c`, covered by `a + u·((b − a) + v·(c − b))`.
fn tri(a: DVec3, b: DVec3, c: DVec3) -> Patch {
    Rc::new(move |u, v| a + ((b - a) + (c - b) * v) * u)
}

/// The full tube of radius `r` about the segment `a`–`b`.
fn tube(a: DVec3, b: DVec3, r: f64) -> Patch {
    let (n1, n2) = basis((b - a).normalize());
    Rc::new(move |u, v| {
        let t = wrap(v);
        a + (b - a) * u + (n1 * t.cos() + n2 * t.sin()) * r
    })
}

/// The cap of the sphere `(c, r)` within angle `alpha` of the unit direction `axis`.
fn cap(c: DVec3, axis: DVec3, r: f64, alpha: f64) -> Patch {
    let (n1, n2) = basis(axis);
    Rc::new(move |u, v| {
        let (a, b) = (alpha * v, wrap(u));
        c + (axis * a.cos() + (n1 * b.cos() + n2 * b.sin()) * a.sin()) * r
    })
}

/// The surface swept by the meridian curve `(ρ, y)(u)` about the `y` axis.
fn revolved(curve: impl Fn(f64) -> DVec2 + 'static) -> Patch {
    Rc::new(move |u, v| {
        let m = curve(u);
        let t = wrap(v);
        DVec3::new(m.x * t.cos(), m.y, m.x * t.sin())
    })
}

fn lerp2(a: DVec2, b: DVec2) -> impl Fn(f64) -> DVec2 {
    move |t| a + (b - a) * t
}

fn seg_dist(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ba = b - a;
    let l2 = ba.length_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(ba) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - a - ba * t).length()
}

/// The distance from `p` to the arc `c + R(cos θ·e1 + sin θ·e2)`, `θ ∈ [t0, t1]`.
fn arc_dist(p: DVec3, c: DVec3, radius: f64, e1: DVec3, e2: DVec3, t0: f64, t1: f64) -> f64 {
    let d = p - c;
    let (x, y) = (d.dot(e1), d.dot(e2));
    let h = d - e1 * x - e2 * y;
    let mut best = f64::INFINITY;
    for k in -1..=1 {
        let th = y.atan2(x) + TAU * f64::from(k);
        if th >= t0 && th <= t1 {
            let rho = x.hypot(y);
            best = best.min(((rho - radius).powi(2) + h.length_squared()).sqrt());
        }
    }
    for t in [t0, t1] {
        let q = c + (e1 * t.cos() + e2 * t.sin()) * radius;
        best = best.min((p - q).length());
    }
    best
}

/// The distance from `p` to the solid box of half-extents `b` (≥ 0) about the origin.
fn box_dist(p: DVec3, b: DVec3) -> f64 {
    (p.abs() - b).max(DVec3::ZERO).length()
}

/// The 26 pieces of the surface of the box of half-extents `b` grown by `r` (six faces,
/// twelve quarter cylinders, eight eighth spheres).
fn rounded_box_patches(b: DVec3, r: f64) -> Vec<Patch> {
    let mut out: Vec<Patch> = Vec::new();
    for sx in -1i32..=1 {
        for sy in -1i32..=1 {
            for sz in -1i32..=1 {
                let s = [sx, sy, sz];
                let nz: Vec<usize> = (0..3).filter(|&k| s[k] != 0).collect();
                if nz.is_empty() || (r == 0.0 && nz.len() > 1) {
                    continue;
                }
                out.push(Rc::new(move |u, v| {
                    let params = [u, v];
                    let mut idx = 0;
                    let mut q = DVec3::ZERO;
                    for k in 0..3 {
                        if s[k] == 0 {
                            q[k] = -b[k] + 2.0 * b[k] * params[idx];
                            idx += 1;
                        } else {
                            q[k] = f64::from(s[k]) * b[k];
                        }
                    }
                    let mut n = DVec3::ZERO;
                    match nz.len() {
                        1 => n[nz[0]] = f64::from(s[nz[0]]),
                        2 => {
                            let t = params[idx] * FRAC_PI_2;
                            n[nz[0]] = f64::from(s[nz[0]]) * t.cos();
                            n[nz[1]] = f64::from(s[nz[1]]) * t.sin();
                        }
                        _ => {
                            let (ph, th) = (u * FRAC_PI_2, v * FRAC_PI_2);
                            n = DVec3::new(
                                f64::from(sx) * ph.sin() * th.cos(),
                                f64::from(sy) * ph.sin() * th.sin(),
                                f64::from(sz) * ph.cos(),
                            );
                        }
                    }
                    q + n * r
                }));
            }
        }
    }
    out
}

fn translated(patches: Vec<Patch>, t: DVec3) -> Vec<Patch> {
    patches
        .into_iter()
        .map(|p| Rc::new(move |u, v| p(u, v) + t) as Patch)
        .collect()
}

// ---------------------------------------------------------------------------------------
// 2D shapes: boundary curves, region patches and the inside test.

type Curve = Rc<dyn Fn(f64) -> DVec2>;
type Region = Rc<dyn Fn(f64, f64) -> DVec2>;

#[derive(Clone)]
struct Oracle2 {
    boundary: Vec<Curve>,
    region: Vec<Region>,
    inside: Rc<dyn Fn(DVec2) -> bool>,
    min_x: f64,
}

fn seg2(a: DVec2, b: DVec2) -> Curve {
    Rc::new(move |t| a + (b - a) * t)
}

fn arc2(c: DVec2, r: f64, t0: f64, t1: f64) -> Curve {
    Rc::new(move |t| {
        let a = t0 + (t1 - t0) * t;
        c + DVec2::new(a.cos(), a.sin()) * r
    })
}

fn disc2(c: DVec2, r: f64) -> Region {
    Rc::new(move |u, v| {
        let a = wrap(v);
        c + DVec2::new(a.cos(), a.sin()) * (r * u)
    })
}

fn extruded(o: &Oracle2, h: f64) -> Oracle {
    let mut patches: Vec<Patch> = Vec::new();
    for c in &o.boundary {
        let c = c.clone();
        patches.push(Rc::new(move |u, v| {
            let q = c(u);
            DVec3::new(q.x, q.y, -h + 2.0 * h * v)
        }));
    }
    for r in &o.region {
        for z in [-h, h] {
            let r = r.clone();
            patches.push(Rc::new(move |u, v| {
                let q = r(u, v);
                DVec3::new(q.x, q.y, z)
            }));
        }
    }
    let inside = o.inside.clone();
    Oracle::new(patches, move |p| {
        p.z.abs() < h && inside(DVec2::new(p.x, p.y))
    })
}

fn revolved2(o: &Oracle2, offset: f64) -> Oracle {
    let patches: Vec<Patch> = o
        .boundary
        .iter()
        .map(|c| {
            let c = c.clone();
            revolved(move |t| {
                let q = c(t);
                DVec2::new(q.x + offset, q.y)
            })
        })
        .collect();
    let inside = o.inside.clone();
    Oracle::new(patches, move |p| {
        inside(DVec2::new(DVec2::new(p.x, p.z).length() - offset, p.y))
    })
}

// ---------------------------------------------------------------------------------------
// Random shapes with their oracles.

fn rng(seed: u64) -> Pcg64Mcg {
    Pcg64Mcg::seed_from_u64(seed)
}

fn rf(r: &mut Pcg64Mcg, lo: f32, hi: f32) -> f32 {
    r.random_range(lo..hi)
}

fn rv(r: &mut Pcg64Mcg, lo: f32, hi: f32) -> Vec3 {
    Vec3::new(rf(r, lo, hi), rf(r, lo, hi), rf(r, lo, hi))
}

fn d3(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

struct Case {
    name: &'static str,
    shape: Box<dyn Sdf>,
    oracle: Oracle,
    kind: Kind,
    /// Whether the distance is unsigned (triangles, quads).
    unsigned: bool,
}

fn case(name: &'static str, shape: impl Sdf + 'static, oracle: Oracle, kind: Kind) -> Case {
    Case {
        name,
        shape: Box::new(shape),
        oracle,
        kind,
        unsigned: false,
    }
}

/// A random star-shaped polygon about the origin: angles sorted, radii random.
fn star_polygon(r: &mut Pcg64Mcg) -> Vec<Vec2> {
    // At least five corners with jittered angles: every angular gap is below π, so the
    // origin is inside and the polygon is star-shaped about it.
    let n = r.random_range(5..10usize);
    let mut angles: Vec<f32> = (0..n)
        .map(|i| (i as f32 + rf(r, 0.1, 0.9)) / n as f32 * core::f32::consts::TAU)
        .collect();
    angles.sort_by(f32::total_cmp);
    let v: Vec<Vec2> = angles
        .iter()
        .map(|&a| Vec2::new(a.cos(), a.sin()) * rf(r, 0.4, 1.5))
        .collect();
    // Every edge must keep the origin strictly inside (a star-shaped polygon).
    v
}

fn oracle_polygon(v: &[Vec2]) -> Oracle2 {
    let pts: Vec<DVec2> = v.iter().map(|p| p.as_dvec2()).collect();
    let n = pts.len();
    let boundary = (0..n).map(|i| seg2(pts[i], pts[(i + 1) % n])).collect();
    let region = (0..n)
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            Rc::new(move |u: f64, w: f64| (a + (b - a) * w) * u) as Region
        })
        .collect();
    let p2 = pts.clone();
    let min_x = pts.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
    Oracle2 {
        boundary,
        region,
        // Star-shaped about the origin: p is inside when it is on the origin's side of the
        // edge its ray from the origin crosses.
        inside: Rc::new(move |p: DVec2| {
            let n = p2.len();
            for i in 0..n {
                let (a, b) = (p2[i], p2[(i + 1) % n]);
                // Does the ray from 0 through p cross edge a–b?
                let (ca, cb) = (a.perp_dot(p), p.perp_dot(b));
                if ca >= 0.0 && cb >= 0.0 && a.perp_dot(b) > 0.0 {
                    // Same side as the origin: (b − a) × (p − a) > 0 for a CCW edge.
                    return (b - a).perp_dot(p - a) > 0.0;
                }
            }
            false
        }),
        min_x,
    }
}

fn shape2d_case(r: &mut Pcg64Mcg, which: usize) -> (Lift, Oracle2) {
    match which {
        0 => {
            let rad = rf(r, 0.3, 1.5);
            let o = Oracle2 {
                boundary: vec![arc2(DVec2::ZERO, f64::from(rad), -0.6, TAU + 0.6)],
                region: vec![disc2(DVec2::ZERO, f64::from(rad))],
                inside: Rc::new(move |p: DVec2| p.length() < f64::from(rad)),
                min_x: f64::from(-rad),
            };
            (
                Box::new(move |ext, k| lift(fractal_sdf::circle(rad), ext, k)),
                o,
            )
        }
        1 => {
            let h = Vec2::new(rf(r, 0.2, 1.5), rf(r, 0.2, 1.5));
            let hd = h.as_dvec2();
            let c = [
                DVec2::new(-hd.x, -hd.y),
                DVec2::new(hd.x, -hd.y),
                DVec2::new(hd.x, hd.y),
                DVec2::new(-hd.x, hd.y),
            ];
            let o = Oracle2 {
                boundary: (0..4).map(|i| seg2(c[i], c[(i + 1) % 4])).collect(),
                region: vec![Rc::new(move |u, v| {
                    DVec2::new(-hd.x + 2.0 * hd.x * u, -hd.y + 2.0 * hd.y * v)
                })],
                inside: Rc::new(move |p: DVec2| p.x.abs() < hd.x && p.y.abs() < hd.y),
                min_x: -hd.x,
            };
            (
                Box::new(move |ext, k| lift(fractal_sdf::rectangle(h), ext, k)),
                o,
            )
        }
        2 => {
            let a = Vec2::new(rf(r, -1.0, 1.0), rf(r, -1.0, 1.0));
            let mut b = Vec2::new(rf(r, -1.0, 1.0), rf(r, -1.0, 1.0));
            if (b - a).length() < 0.2 {
                b = a + Vec2::new(0.5, 0.2);
            }
            let rad = rf(r, 0.1, 0.6);
            let (ad, bd, rd) = (a.as_dvec2(), b.as_dvec2(), f64::from(rad));
            let dir = (bd - ad).normalize();
            let n = dir.perp();
            let ang = n.y.atan2(n.x);
            let o = Oracle2 {
                boundary: vec![
                    seg2(ad + n * rd, bd + n * rd),
                    seg2(ad - n * rd, bd - n * rd),
                    arc2(bd, rd, ang - PI, ang),
                    arc2(ad, rd, ang, ang + PI),
                ],
                region: vec![
                    Rc::new(move |u, v| ad + (bd - ad) * u + n * (rd * (2.0 * v - 1.0))),
                    disc2(ad, rd),
                    disc2(bd, rd),
                ],
                inside: Rc::new(move |p: DVec2| {
                    seg_dist(p.extend(0.0), ad.extend(0.0), bd.extend(0.0)) < rd
                }),
                min_x: ad.x.min(bd.x) - rd,
            };
            (
                Box::new(move |ext, k| lift(fractal_sdf::segment2(a, b, rad), ext, k)),
                o,
            )
        }
        _ => {
            let v = star_polygon(r);
            let o = oracle_polygon(&v);
            (
                Box::new(move |ext, k| lift(fractal_sdf::polygon(v.clone()), ext, k)),
                o,
            )
        }
    }
}

/// Builds the 3D shape from a 2D one: extruded (`true`, with the half-height) or revolved
/// (`false`, with the offset).
type Lift = Box<dyn Fn(bool, f32) -> Box<dyn Sdf>>;

fn lift<S: Sdf2 + 'static>(s: S, ext: bool, k: f32) -> Box<dyn Sdf> {
    if ext {
        Box::new(s.extrude(k))
    } else {
        Box::new(s.revolve(k))
    }
}

const NAMES: [&str; 29] = [
    "sphere",
    "cuboid",
    "rounded_box",
    "box_frame",
    "torus",
    "capped_torus",
    "link",
    "cylinder",
    "capped_cylinder",
    "rounded_cylinder",
    "cone",
    "capped_cone",
    "round_cone",
    "capsule",
    "plane",
    "hex_prism",
    "tri_prism",
    "octahedron",
    "ellipsoid",
    "triangle",
    "quad",
    "extrude circle",
    "extrude rectangle",
    "extrude segment2",
    "extrude polygon",
    "revolve circle",
    "revolve rectangle",
    "revolve segment2",
    "revolve polygon",
];

fn random_case(which: usize, r: &mut Pcg64Mcg) -> Case {
    use fractal_sdf as f;
    let name = NAMES[which];
    match which {
        0 => {
            let rad = rf(r, 0.3, 2.0);
            let rd = f64::from(rad);
            let o = Oracle::new(vec![cap(DVec3::ZERO, DVec3::Y, rd, PI)], move |p| {
                p.length() < rd
            });
            case(name, f::sphere(rad), o, Kind::Exact)
        }
        1 | 2 => {
            let half = rv(r, 0.3, 2.0);
            let rad = if which == 2 {
                rf(r, 0.0, half.min_element())
            } else {
                0.0
            };
            let b = d3(half) - f64::from(rad);
            let rd = f64::from(rad);
            let o = Oracle::new(rounded_box_patches(b, rd), move |p| {
                box_dist(p, b) < rd || (rd == 0.0 && (p.abs() - b).max_element() < 0.0)
            });
            if which == 1 {
                case(name, f::cuboid(half), o, Kind::Exact)
            } else {
                case(name, f::rounded_box(half, rad), o, Kind::Exact)
            }
        }
        3 => {
            let half = rv(r, 0.5, 2.0);
            let e = rf(r, 0.05, 0.4) * half.min_element();
            let (b, ed) = (d3(half), f64::from(e));
            // Twelve bars: along axis k at the corners (±, ±) of the other two.
            let mut bars: Vec<(DVec3, DVec3)> = Vec::new();
            for k in 0..3 {
                for s1 in [-1.0, 1.0] {
                    for s2 in [-1.0, 1.0] {
                        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
                        let mut c = DVec3::ZERO;
                        c[i] = s1 * (b[i] - ed);
                        c[j] = s2 * (b[j] - ed);
                        let mut h = DVec3::splat(ed);
                        h[k] = b[k];
                        bars.push((c, h));
                    }
                }
            }
            let mut patches = Vec::new();
            for &(c, h) in &bars {
                patches.extend(translated(rounded_box_patches(h, 0.0), c));
            }
            let bars2 = bars.clone();
            let mut o = Oracle::new(patches, move |p| {
                bars.iter()
                    .any(|&(c, h)| ((p - c).abs() - h).max_element() < 0.0)
            });
            o.valid = Some(Rc::new(move |p| {
                !bars2
                    .iter()
                    .any(|&(c, h)| ((p - c).abs() - h).max_element() < -1e-12)
            }));
            case(name, f::box_frame(half, e), o, Kind::ExactOutside)
        }
        4 => {
            let major = rf(r, 0.5, 2.0);
            let minor = rf(r, 0.05, 1.0) * major;
            let (ra, rb) = (f64::from(major), f64::from(minor));
            let o = Oracle::new(
                vec![revolved(move |u| {
                    let t = wrap(u);
                    DVec2::new(ra + rb * t.cos(), rb * t.sin())
                })],
                move |p| (DVec2::new(p.x, p.z).length() - ra).hypot(p.y) < rb,
            );
            case(name, f::torus(major, minor), o, Kind::Exact)
        }
        5 => {
            let an = rf(r, 0.1, 3.0);
            let major = rf(r, 0.5, 2.0);
            let mut minor = rf(r, 0.05, 0.5) * major;
            if an > core::f32::consts::FRAC_PI_2 {
                minor = minor.min(0.95 * major * an.sin()).max(0.01);
            }
            let (a, ra, rb) = (f64::from(an), f64::from(major), f64::from(minor));
            let mut patches: Vec<Patch> = vec![Rc::new(move |u, v| {
                let th = -a + 2.0 * a * u;
                let radial = DVec3::new(th.sin(), th.cos(), 0.0);
                let ph = wrap(v);
                radial * ra + (radial * ph.cos() + DVec3::Z * ph.sin()) * rb
            })];
            for s in [-1.0, 1.0] {
                let e = DVec3::new(s * a.sin(), a.cos(), 0.0) * ra;
                let t = DVec3::new(s * a.cos(), -a.sin(), 0.0);
                patches.push(cap(e, t, rb, FRAC_PI_2));
            }
            // The arc from +y by ±a: θ measured from +y towards +x is the arc's own angle.
            let o = Oracle::new(patches, move |p| {
                arc_dist(p, DVec3::ZERO, ra, DVec3::Y, DVec3::X, -a, a) < rb
            });
            case(name, f::capped_torus(an, major, minor), o, Kind::Exact)
        }
        6 => {
            let le = rf(r, 0.0, 1.5);
            let major = rf(r, 0.3, 1.5);
            let minor = rf(r, 0.05, 0.9) * major;
            let (l, r1, r2) = (f64::from(le), f64::from(major), f64::from(minor));
            let mut patches = Vec::new();
            for s in [-1.0, 1.0] {
                if l > 0.0 {
                    patches.push(tube(
                        DVec3::new(s * r1, -l, 0.0),
                        DVec3::new(s * r1, l, 0.0),
                        r2,
                    ));
                }
                patches.push(Rc::new(move |u: f64, v: f64| {
                    let th = PI * u;
                    let radial = DVec3::new(th.cos(), s * th.sin(), 0.0);
                    let ph = wrap(v);
                    DVec3::new(0.0, s * l, 0.0)
                        + radial * r1
                        + (radial * ph.cos() + DVec3::Z * ph.sin()) * r2
                }) as Patch);
            }
            let o = Oracle::new(patches, move |p| {
                let mut d = f64::INFINITY;
                for s in [-1.0, 1.0] {
                    d = d.min(seg_dist(
                        p,
                        DVec3::new(s * r1, -l, 0.0),
                        DVec3::new(s * r1, l, 0.0),
                    ));
                    d = d.min(arc_dist(
                        p,
                        DVec3::new(0.0, s * l, 0.0),
                        r1,
                        DVec3::X,
                        DVec3::Y * s,
                        0.0,
                        PI,
                    ));
                }
                d < r2
            });
            case(name, f::link(le, major, minor), o, Kind::Exact)
        }
        7 => {
            let rad = rf(r, 0.3, 2.0);
            let rd = f64::from(rad);
            let o = Oracle::new(
                vec![Rc::new(move |u, v| {
                    let t = wrap(u);
                    DVec3::new(rd * t.cos(), -20.0 + 40.0 * v, rd * t.sin())
                })],
                move |p| p.x.hypot(p.z) < rd,
            );
            case(name, f::cylinder(rad), o, Kind::Exact)
        }
        8 => {
            let (h, rad) = (rf(r, 0.2, 2.0), rf(r, 0.2, 2.0));
            let (hd, rd) = (f64::from(h), f64::from(rad));
            let o = Oracle::new(
                vec![
                    revolved(lerp2(DVec2::new(rd, -hd), DVec2::new(rd, hd))),
                    revolved(lerp2(DVec2::new(0.0, hd), DVec2::new(rd, hd))),
                    revolved(lerp2(DVec2::new(0.0, -hd), DVec2::new(rd, -hd))),
                ],
                move |p| p.x.hypot(p.z) < rd && p.y.abs() < hd,
            );
            case(name, f::capped_cylinder(h, rad), o, Kind::Exact)
        }
        9 => {
            let (rad, h) = (rf(r, 0.3, 2.0), rf(r, 0.3, 2.0));
            let rr = rf(r, 0.0, 1.0) * rad.min(h);
            let (ra, hd, rb) = (f64::from(rad), f64::from(h), f64::from(rr));
            let (ci, hi) = (ra - rb, hd - rb);
            let mut patches = vec![
                revolved(lerp2(DVec2::new(ra, -hi), DVec2::new(ra, hi))),
                revolved(lerp2(DVec2::new(0.0, hd), DVec2::new(ci, hd))),
                revolved(lerp2(DVec2::new(0.0, -hd), DVec2::new(ci, -hd))),
            ];
            for s in [-1.0, 1.0] {
                patches.push(revolved(move |u| {
                    let t = FRAC_PI_2 * u;
                    DVec2::new(ci + rb * t.cos(), s * (hi + rb * t.sin()))
                }));
            }
            let o = Oracle::new(patches, move |p| {
                let q = DVec2::new(p.x.hypot(p.z) - ci, p.y.abs() - hi);
                q.max(DVec2::ZERO).length() < rb || (rb == 0.0 && q.max_element() < 0.0)
            });
            case(name, f::rounded_cylinder(rad, rr, h), o, Kind::Exact)
        }
        10 => {
            let an = rf(r, 0.15, 1.3);
            let h = rf(r, 0.3, 2.0);
            let (a, hd) = (f64::from(an), f64::from(h));
            let rb = hd * a.tan();
            let o = Oracle::new(
                vec![
                    revolved(lerp2(DVec2::ZERO, DVec2::new(rb, -hd))),
                    revolved(lerp2(DVec2::new(0.0, -hd), DVec2::new(rb, -hd))),
                ],
                move |p| p.y < 0.0 && p.y > -hd && p.x.hypot(p.z) < -p.y * a.tan(),
            );
            case(name, f::cone(an, h), o, Kind::Exact)
        }
        11 => {
            let (h, r1, r2) = (rf(r, 0.2, 2.0), rf(r, 0.0, 2.0), rf(r, 0.0, 2.0));
            let (hd, a, b) = (f64::from(h), f64::from(r1), f64::from(r2));
            let o = Oracle::new(
                vec![
                    revolved(lerp2(DVec2::new(a, -hd), DVec2::new(b, hd))),
                    revolved(lerp2(DVec2::new(0.0, -hd), DVec2::new(a, -hd))),
                    revolved(lerp2(DVec2::new(0.0, hd), DVec2::new(b, hd))),
                ],
                move |p| p.y.abs() < hd && p.x.hypot(p.z) < a + (b - a) * (p.y + hd) / (2.0 * hd),
            );
            case(name, f::capped_cone(h, r1, r2), o, Kind::Exact)
        }
        12 => {
            let (r1, r2) = (rf(r, 0.1, 1.5), rf(r, 0.1, 1.5));
            let h = (r1 - r2).abs() + rf(r, 0.2, 2.0);
            let (a1, a2, hd) = (f64::from(r1), f64::from(r2), f64::from(h));
            let b = (a1 - a2) / hd;
            let a = (1.0 - b * b).sqrt();
            let psi0 = b.atan2(a);
            let top = DVec2::new(0.0, hd);
            let n = DVec2::new(a, b);
            let o = Oracle::new(
                vec![
                    revolved(move |u| {
                        let t = -FRAC_PI_2 + (psi0 + FRAC_PI_2) * u;
                        DVec2::new(t.cos(), t.sin()) * a1
                    }),
                    revolved(lerp2(n * a1, top + n * a2)),
                    revolved(move |u| {
                        let t = psi0 + (FRAC_PI_2 - psi0) * u;
                        top + DVec2::new(t.cos(), t.sin()) * a2
                    }),
                ],
                move |p| {
                    // The hull of the two balls is the union of the interpolated balls:
                    // minimise the convex |p − c(t)| − r(t) by ternary search.
                    let f =
                        |t: f64| (p - DVec3::new(0.0, hd * t, 0.0)).length() - (a1 + (a2 - a1) * t);
                    let (mut lo, mut hi) = (0.0, 1.0);
                    for _ in 0..100 {
                        let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
                        if f(m1) < f(m2) {
                            hi = m2;
                        } else {
                            lo = m1;
                        }
                    }
                    f(lo).min(f(0.0)).min(f(1.0)) < 0.0
                },
            );
            case(name, f::round_cone(r1, r2, h), o, Kind::Exact)
        }
        13 => {
            let a = rv(r, -1.0, 1.0);
            let mut b = rv(r, -1.0, 1.0);
            if (b - a).length() < 0.2 {
                b = a + Vec3::new(0.3, 0.4, 0.1);
            }
            let rad = rf(r, 0.1, 1.0);
            let (ad, bd, rd) = (d3(a), d3(b), f64::from(rad));
            let ax = (bd - ad).normalize();
            let o = Oracle::new(
                vec![
                    tube(ad, bd, rd),
                    cap(bd, ax, rd, FRAC_PI_2),
                    cap(ad, -ax, rd, FRAC_PI_2),
                ],
                move |p| seg_dist(p, ad, bd) < rd,
            );
            case(name, f::capsule(a, b, rad), o, Kind::Exact)
        }
        14 => {
            let n = rv(r, -1.0, 1.0);
            let off = rf(r, -1.0, 1.0);
            let shape = f::plane(n, off);
            let nd = d3(shape.normal()).normalize();
            let (t1, t2) = basis(nd);
            let o0 = -nd * f64::from(off);
            let o = Oracle::new(
                vec![rect(o0 - (t1 + t2) * 20.0, t1 * 40.0, t2 * 40.0)],
                move |p| nd.dot(p) + f64::from(off) < 0.0,
            );
            case(name, shape, o, Kind::Exact)
        }
        15 | 16 => {
            let (h, l) = (rf(r, 0.3, 2.0), rf(r, 0.2, 2.0));
            let (hd, ld) = (f64::from(h), f64::from(l));
            let s3 = 3f64.sqrt();
            let v: Vec<DVec2> = if which == 15 {
                (0..6)
                    .map(|i| {
                        let t = f64::from(i) * PI / 3.0;
                        DVec2::new(t.cos(), t.sin()) * (2.0 * hd / s3)
                    })
                    .collect()
            } else {
                vec![
                    DVec2::new(0.0, hd),
                    DVec2::new(-s3 * hd / 2.0, -hd / 2.0),
                    DVec2::new(s3 * hd / 2.0, -hd / 2.0),
                ]
            };
            let poly: Vec<Vec2> = v.iter().map(|p| p.as_vec2()).collect();
            let o = extruded(&oracle_polygon(&poly), ld);
            // The polygon's f32 copy is only used for the oracle's pieces; the inside test
            // uses the f64 half-planes.
            let vv = v.clone();
            let o = Oracle::new(o.patches, move |p| {
                p.z.abs() < ld
                    && (0..vv.len()).all(|i| {
                        let (a, b) = (vv[i], vv[(i + 1) % vv.len()]);
                        (b - a).perp_dot(DVec2::new(p.x, p.y) - a) > 0.0
                    })
            });
            let o = Oracle {
                patches: o.patches.clone().into_iter().collect::<Vec<_>>(),
                ..o
            };
            // Rebuild the pieces from the f64 vertices (exact, not rounded through f32).
            let n = v.len();
            let mut patches: Vec<Patch> = Vec::new();
            for i in 0..n {
                let (a, b) = (v[i].extend(0.0), v[(i + 1) % n].extend(0.0));
                patches.push(rect(a - DVec3::Z * ld, b - a, DVec3::Z * (2.0 * ld)));
                for z in [-ld, ld] {
                    patches.push(tri(
                        DVec3::new(0.0, 0.0, z),
                        a + DVec3::Z * z,
                        b + DVec3::Z * z,
                    ));
                }
            }
            let o = Oracle { patches, ..o };
            if which == 15 {
                case(name, f::hex_prism(h, l), o, Kind::Exact)
            } else {
                case(name, f::tri_prism(h, l), o, Kind::ExactInside)
            }
        }
        17 => {
            let s = rf(r, 0.3, 2.0);
            let sd = f64::from(s);
            let mut patches = Vec::new();
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        patches.push(tri(
                            DVec3::new(sx * sd, 0.0, 0.0),
                            DVec3::new(0.0, sy * sd, 0.0),
                            DVec3::new(0.0, 0.0, sz * sd),
                        ));
                    }
                }
            }
            // The twelve edges as patches of their own: near a vertex the faces'
            // parametrisation collapses and the pattern search can stall short of the edge
            // (seen at a point 0.03 from the +x vertex: 2.3e-5 too far).
            let axes = [DVec3::X, DVec3::Y, DVec3::Z];
            for i in 0..3 {
                for j in i + 1..3 {
                    for (si, sj) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                        let (a, b) = (axes[i] * (si * sd), axes[j] * (sj * sd));
                        patches.push(Rc::new(move |u: f64, _: f64| a + (b - a) * u));
                    }
                }
            }
            let o = Oracle::new(patches, move |p| p.x.abs() + p.y.abs() + p.z.abs() < sd);
            case(name, f::octahedron(s), o, Kind::Exact)
        }
        18 => {
            let radii = rv(r, 0.3, 2.0);
            let rd = d3(radii);
            let o = Oracle::new(
                vec![Rc::new(move |u, v| {
                    let (ph, th) = (PI * u, wrap(v));
                    DVec3::new(ph.sin() * th.cos(), ph.sin() * th.sin(), ph.cos()) * rd
                })],
                move |p| (p / rd).length_squared() < 1.0,
            );
            case(name, f::ellipsoid(radii), o, Kind::Bound)
        }
        19 => {
            let (a, b) = (rv(r, -1.5, 1.5), rv(r, -1.5, 1.5));
            // Sometimes degenerate: collinear or repeated vertices.
            let c = match r.random_range(0..4) {
                0 => a + (b - a) * 0.5,
                1 => a,
                _ => rv(r, -1.5, 1.5),
            };
            let o = Oracle::new(vec![tri(d3(a), d3(b), d3(c))], |_| false);
            let mut k = case(name, f::triangle(a, b, c), o, Kind::Exact);
            k.unsigned = true;
            k
        }
        20 => {
            // A convex quad in a random plane: corners on an ellipse at sorted angles.
            let mut t: Vec<f32> = (0..4)
                .map(|i| (i as f32 + rf(r, 0.1, 0.9)) * core::f32::consts::FRAC_PI_2)
                .collect();
            t.sort_by(f32::total_cmp);
            let (rx, ry) = (rf(r, 0.4, 1.5), rf(r, 0.4, 1.5));
            let rot = glam::Quat::from_euler(
                glam::EulerRot::XYZ,
                rf(r, 0.0, 6.0),
                rf(r, 0.0, 6.0),
                rf(r, 0.0, 6.0),
            );
            let c = rv(r, -0.5, 0.5);
            let v: Vec<Vec3> = t
                .iter()
                .map(|a| rot * Vec3::new(rx * a.cos(), ry * a.sin(), 0.0) + c)
                .collect();
            let shape = Quad::new(v[0], v[1], v[2], v[3]).expect("a convex planar quad");
            let w: Vec<DVec3> = v.iter().map(|p| d3(*p)).collect();
            let o = Oracle::new(vec![tri(w[0], w[1], w[2]), tri(w[0], w[2], w[3])], |_| {
                false
            });
            let mut k = case(name, shape, o, Kind::Exact);
            k.unsigned = true;
            k
        }
        _ => {
            let k2 = (which - 21) % 4;
            let ext = which < 25;
            let (make, o2) = shape2d_case(r, k2);
            if ext {
                let h = rf(r, 0.1, 1.5);
                let o = extruded(&o2, f64::from(h));
                case_boxed(name, make(true, h), o)
            } else {
                // Keep the shape clear of the axis: x + offset > 0.2 everywhere.
                let off = (-o2.min_x) as f32 + rf(r, 0.2, 1.0);
                let o = revolved2(&o2, f64::from(off));
                case_boxed(name, make(false, off), o)
            }
        }
    }
}

fn case_boxed(name: &'static str, shape: Box<dyn Sdf>, oracle: Oracle) -> Case {
    Case {
        name,
        shape,
        oracle,
        kind: Kind::Exact,
        unsigned: false,
    }
}

/// A box to sample points in: the shape's bounds grown by half their size (at least 1),
/// with unbounded sides cut at ±3.
fn sample_box(b: Aabb) -> Aabb {
    let lo = b.min.max(Vec3::splat(-3.0));
    let hi = b.max.min(Vec3::splat(3.0));
    let g = ((hi - lo).max_element() * 0.5).max(1.0);
    Aabb::new(lo - Vec3::splat(g), hi + Vec3::splat(g))
}

fn random_in(r: &mut Pcg64Mcg, b: Aabb) -> Vec3 {
    Vec3::new(
        rf(r, b.min.x, b.max.x),
        rf(r, b.min.y, b.max.y),
        rf(r, b.min.z, b.max.z),
    )
}

fn random_unit(r: &mut Pcg64Mcg) -> Vec3 {
    loop {
        let v = rv(r, -1.0, 1.0);
        let l = v.length();
        if l > 0.1 && l <= 1.0 {
            return v / l;
        }
    }
}

/// Points far from and near the surface (surface samples moved by up to 0.3).
fn test_points(r: &mut Pcg64Mcg, c: &Case, n: usize) -> Vec<Vec3> {
    let b = sample_box(c.shape.bounds());
    let surf: Vec<DVec3> = c
        .oracle
        .samples(8)
        .into_iter()
        .filter(|s| b.contains(s.as_vec3()))
        .collect();
    (0..n)
        .map(|i| {
            if i % 2 == 0 || surf.is_empty() {
                random_in(r, b)
            } else {
                let s = surf[r.random_range(0..surf.len())].as_vec3();
                s + random_unit(r) * rf(r, 0.0, 0.3)
            }
        })
        .collect()
}

const FLOOR: f64 = 0.1;
const REL: f64 = 1e-4;

fn check_distance(c: &Case, p: Vec3) -> Result<(), String> {
    let d = f64::from(c.shape.distance(p));
    let p64 = d3(p);
    let t = c.oracle.distance(p64);
    let inside = (c.oracle.inside)(p64);
    let tol = REL * t.max(FLOOR);
    let ctx = || {
        format!(
            "{}: p = {p:?}, d = {d}, true = {t}, inside = {inside}",
            c.name
        )
    };
    if c.unsigned {
        if (d - t).abs() > tol {
            return Err(format!("unsigned distance off: {}", ctx()));
        }
        return Ok(());
    }
    if t > 1e-3 && (d < 0.0) != inside {
        return Err(format!("wrong sign: {}", ctx()));
    }
    let exact = match c.kind {
        Kind::Exact => true,
        Kind::ExactOutside => !inside,
        Kind::ExactInside => inside,
        Kind::Bound => false,
    };
    let signed = if inside { -t } else { t };
    if exact {
        if (d - signed).abs() > tol {
            return Err(format!("not exact: {}", ctx()));
        }
    } else if d.abs() > t + tol {
        return Err(format!("not a bound: {}", ctx()));
    }
    Ok(())
}

fn run_distance_case(which: usize, seed: u64) -> Result<(), TestCaseError> {
    let mut r = rng(seed);
    let c = random_case(which, &mut r);
    for p in test_points(&mut r, &c, 4) {
        check_distance(&c, p).map_err(TestCaseError::fail)?;
    }
    Ok(())
}

macro_rules! distance_tests {
    ($($name:ident = $which:expr),* $(,)?) => {$(
        proptest! {
            #![proptest_config(ProptestConfig::with_cases(64))]
            #[test]
            fn $name(seed in any::<u64>()) {
                run_distance_case($which, seed)?;
            }
        }
    )*};
}

distance_tests!(
    sphere_matches_brute_force = 0,
    cuboid_matches_brute_force = 1,
    rounded_box_matches_brute_force = 2,
    box_frame_is_exact_outside_and_a_bound_inside = 3,
    torus_matches_brute_force = 4,
    capped_torus_matches_brute_force = 5,
    link_matches_brute_force = 6,
    cylinder_matches_brute_force = 7,
    capped_cylinder_matches_brute_force = 8,
    rounded_cylinder_matches_brute_force = 9,
    cone_matches_brute_force = 10,
    capped_cone_matches_brute_force = 11,
    round_cone_matches_brute_force = 12,
    capsule_matches_brute_force = 13,
    plane_matches_brute_force = 14,
    hex_prism_matches_brute_force = 15,
    tri_prism_is_exact_inside_and_a_bound_outside = 16,
    octahedron_matches_brute_force = 17,
    ellipsoid_is_a_bound = 18,
    triangle_matches_brute_force = 19,
    quad_matches_brute_force = 20,
    extruded_circle_matches_brute_force = 21,
    extruded_rectangle_matches_brute_force = 22,
    extruded_segment2_matches_brute_force = 23,
    extruded_polygon_matches_brute_force = 24,
    revolved_circle_matches_brute_force = 25,
    revolved_rectangle_matches_brute_force = 26,
    revolved_segment2_matches_brute_force = 27,
    revolved_polygon_matches_brute_force = 28,
);

/// The bound shapes really are strict bounds somewhere (so their kinds are not mislabelled
/// exact ones): the ellipsoid underestimates off its axes, the triangular prism beyond its
/// edges.
#[test]
fn bounds_are_strict_somewhere() {
    let e = fractal_sdf::ellipsoid(Vec3::new(2.0, 1.0, 1.0));
    let o = Oracle::new(
        vec![Rc::new(|u, v| {
            let (ph, th) = (PI * u, wrap(v));
            DVec3::new(2.0 * ph.sin() * th.cos(), ph.sin() * th.sin(), ph.cos())
        })],
        |_| false,
    );
    let p = Vec3::new(2.0, 1.0, 0.0);
    assert!(f64::from(e.distance(p)) < o.distance(d3(p)) - 1e-3);
    let t = fractal_sdf::tri_prism(1.0, 1.0);
    // Beyond the bottom-right edge of the triangle: true distance to the vertex.
    let v = Vec3::new(3f32.sqrt() / 2.0, -0.5, 0.0);
    let p = v + Vec3::new(1.0, -1.0, 0.0);
    assert!(t.distance(p) < (p - v).length() - 1e-2);
}

// ---------------------------------------------------------------------------------------
// Lipschitz constants and bounds, for every shape.

#[test]
fn lipschitz_constants_hold() {
    let mut r = rng(7);
    for which in 0..NAMES.len() {
        for _ in 0..16 {
            let c = random_case(which, &mut r);
            let l = c.shape.lipschitz();
            assert!(l >= 1.0, "{}", c.name);
            for p in test_points(&mut r, &c, 64) {
                let q = p + random_unit(&mut r) * rf(&mut r, 1e-3, 1.0);
                let (dp, dq) = (c.shape.distance(p), c.shape.distance(q));
                assert!(
                    (dp - dq).abs() <= l * (p - q).length() + 1e-5,
                    "{}: |{dp} − {dq}| > {l}·{}",
                    c.name,
                    (p - q).length()
                );
            }
        }
    }
}

#[test]
fn bounds_hold_the_solid_and_are_tight() {
    let mut r = rng(11);
    for which in 0..NAMES.len() {
        for _ in 0..8 {
            let c = random_case(which, &mut r);
            let b = c.shape.bounds();
            let mut solid = 0;
            for p in test_points(&mut r, &c, 400) {
                if c.shape.distance(p) <= 0.0 {
                    solid += 1;
                    assert!(b.contains(p), "{}: {p:?} not in {b:?}", c.name);
                }
            }
            if !c.unsigned {
                assert!(solid > 0, "{}: no solid point sampled", c.name);
            }
            // Every surface point lies in the box, and the box reaches the surface.
            let surf = c.oracle.samples(24);
            let mut lo = DVec3::splat(f64::INFINITY);
            let mut hi = DVec3::splat(f64::NEG_INFINITY);
            for s in &surf {
                let e = 1e-5 * (1.0 + s.abs().max_element());
                assert!(
                    (s.cmpge(d3(b.min) - e)).all() && (s.cmple(d3(b.max) + e)).all(),
                    "{}: surface point {s:?} outside {b:?}",
                    c.name
                );
                lo = lo.min(*s);
                hi = hi.max(*s);
            }
            for k in 0..3 {
                for (edge, ext) in [(f64::from(b.min[k]), lo[k]), (f64::from(b.max[k]), hi[k])] {
                    if edge.is_finite() {
                        assert!(
                            (edge - ext).abs() < 0.02 * (hi - lo).max_element().max(0.1),
                            "{}: box side {edge} vs surface {ext} (axis {k})",
                            c.name
                        );
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Lanes: bit-identical to points at every SIMD level, on axes and edges too.

fn special_points(b: Aabb) -> Vec<Vec3> {
    let b = Aabb::new(b.min.max(Vec3::splat(-5.0)), b.max.min(Vec3::splat(5.0)));
    let mut out = Vec::new();
    let vals = |k: usize| {
        [
            0.0,
            b.min[k],
            b.max[k],
            0.5 * b.min[k],
            0.5 * b.max[k],
            -0.0,
        ]
    };
    for x in vals(0) {
        for y in vals(1) {
            for z in vals(2) {
                out.push(Vec3::new(x, y, z));
            }
        }
    }
    out
}

/// The bits of `d`, with every NaN as `f32::NAN`'s: Rust does not fix the sign or payload of
/// a NaN that an operation returns (RFC 3514), and the same source compiled into a different
/// codegen unit was seen to return `-NaN` where the point form returned `NaN`.
fn bits(d: f32) -> u32 {
    if d.is_nan() {
        f32::NAN.to_bits()
    } else {
        d.to_bits()
    }
}

fn check_lanes<S: Sdf>(name: &str, s: &S, r: &mut Pcg64Mcg) {
    let mut pts = special_points(s.bounds());
    let sb = sample_box(s.bounds());
    pts.extend((0..200).map(|_| random_in(r, sb)));
    pts.push(Vec3::splat(f32::NAN));
    let want: Vec<u32> = pts.iter().map(|p| bits(s.distance(*p))).collect();
    let mut out = vec![0.0; pts.len()];
    assert_eq!(distance_batch(s, &pts, &mut out), pts.len());
    assert_eq!(
        out.iter().map(|&d| bits(d)).collect::<Vec<_>>(),
        want,
        "{name}"
    );
    for level in fractal_core::available_levels() {
        let mut out = vec![0.0; pts.len()];
        distance_batch_at(level, s, &pts, &mut out);
        assert_eq!(
            out.iter().map(|&d| bits(d)).collect::<Vec<_>>(),
            want,
            "{name} at {level:?}"
        );
    }
}

#[test]
fn lanes_are_bit_identical_to_points() {
    use fractal_sdf as f;
    let mut r = rng(3);
    for _ in 0..4 {
        let h = rv(&mut r, 0.3, 2.0);
        let s = rf(&mut r, 0.3, 2.0);
        let t = rf(&mut r, 0.0, 1.0);
        let (a, b, c, d) = (
            rv(&mut r, -1.0, 1.0),
            rv(&mut r, -1.0, 1.0),
            rv(&mut r, -1.0, 1.0),
            rv(&mut r, -1.0, 1.0),
        );
        check_lanes("sphere", &f::sphere(s), &mut r);
        check_lanes("cuboid", &f::cuboid(h), &mut r);
        check_lanes(
            "rounded_box",
            &f::rounded_box(h, t * h.min_element()),
            &mut r,
        );
        check_lanes(
            "box_frame",
            &f::box_frame(h, 0.2 * t * h.min_element()),
            &mut r,
        );
        check_lanes("torus", &f::torus(s, t * s), &mut r);
        check_lanes(
            "capped_torus",
            &f::capped_torus(3.0 * t, s, 0.3 * s),
            &mut r,
        );
        check_lanes("link", &f::link(t, s, 0.4 * s), &mut r);
        check_lanes("cylinder", &f::cylinder(s), &mut r);
        check_lanes("capped_cylinder", &f::capped_cylinder(s, h.x), &mut r);
        check_lanes(
            "rounded_cylinder",
            &f::rounded_cylinder(h.x, t * h.x.min(s), s),
            &mut r,
        );
        check_lanes("cone", &f::cone(0.2 + t, s), &mut r);
        check_lanes("capped_cone", &f::capped_cone(s, h.x, h.y * t), &mut r);
        check_lanes(
            "round_cone",
            &f::round_cone(h.x, h.y, h.z + (h.x - h.y).abs()),
            &mut r,
        );
        check_lanes("capsule", &f::capsule(a, b, t), &mut r);
        check_lanes("capsule a = b", &f::capsule(a, a, t), &mut r);
        check_lanes("plane", &f::plane(c, t), &mut r);
        check_lanes("plane y", &f::plane(Vec3::Y, t), &mut r);
        check_lanes("hex_prism", &f::hex_prism(s, h.z), &mut r);
        check_lanes("tri_prism", &f::tri_prism(s, h.z), &mut r);
        check_lanes("octahedron", &f::octahedron(s), &mut r);
        check_lanes("ellipsoid", &f::ellipsoid(h), &mut r);
        check_lanes("triangle", &f::triangle(a, b, c), &mut r);
        check_lanes("triangle degenerate", &f::triangle(a, b, a), &mut r);
        check_lanes("quad", &f::quad(a, b, c, d), &mut r);
        let poly = f::polygon(star_polygon(&mut r));
        check_lanes("extrude circle", &f::circle(s).extrude(t), &mut r);
        check_lanes(
            "extrude rectangle",
            &f::rectangle(h.truncate()).extrude(t),
            &mut r,
        );
        check_lanes(
            "extrude segment2",
            &f::segment2(a.truncate(), b.truncate(), t).extrude(s),
            &mut r,
        );
        check_lanes("extrude polygon", &poly.clone().extrude(s), &mut r);
        check_lanes("revolve circle", &f::circle(t).revolve(s), &mut r);
        check_lanes(
            "revolve rectangle",
            &f::rectangle(h.truncate()).revolve(s),
            &mut r,
        );
        check_lanes(
            "revolve segment2",
            &f::segment2(a.truncate(), b.truncate(), t).revolve(s),
            &mut r,
        );
        check_lanes("revolve polygon", &poly.clone().revolve(s), &mut r);
        // Boxed and by reference (dyn dispatch) agree too.
        let boxed: Box<dyn Sdf2> = Box::new(poly);
        check_lanes("extrude dyn polygon", &f::extrude(&boxed, s), &mut r);
    }
}

// ---------------------------------------------------------------------------------------
// Gradients against central differences.

fn check_gradient<S: Sdf>(name: &str, s: &S, r: &mut Pcg64Mcg) {
    let b = sample_box(s.bounds());
    let h = 1e-3f32;
    let mut tested = 0;
    for _ in 0..400 {
        let p = random_in(r, b);
        let g = s.gradient(p).expect(name);
        let cd = Vec3::new(
            s.distance(p + Vec3::X * h) - s.distance(p - Vec3::X * h),
            s.distance(p + Vec3::Y * h) - s.distance(p - Vec3::Y * h),
            s.distance(p + Vec3::Z * h) - s.distance(p - Vec3::Z * h),
        ) / (2.0 * h);
        // Away from creases the exact SDF has a unit gradient; at a crease the central
        // difference averages two sides and is shorter.
        if (cd.length() - 1.0).abs() > 1e-2 {
            continue;
        }
        tested += 1;
        assert!(
            (g - cd).length() < 5e-3,
            "{name}: p = {p:?}, {g:?} vs {cd:?}"
        );
        assert!((g.length() - 1.0).abs() < 1e-5, "{name}: |{g:?}| ≠ 1");
    }
    assert!(
        tested > 200,
        "{name}: only {tested} points away from creases"
    );
}

#[test]
fn gradients_match_central_differences() {
    use fractal_sdf as f;
    let mut r = rng(5);
    for _ in 0..4 {
        let h = rv(&mut r, 0.3, 2.0);
        let s = rf(&mut r, 0.3, 2.0);
        let t = rf(&mut r, 0.0, 1.0);
        check_gradient("sphere", &f::sphere(s), &mut r);
        check_gradient("cuboid", &f::cuboid(h), &mut r);
        check_gradient(
            "rounded_box",
            &f::rounded_box(h, t * h.min_element()),
            &mut r,
        );
        check_gradient("torus", &f::torus(s, t * s), &mut r);
        check_gradient("cylinder", &f::cylinder(s), &mut r);
        check_gradient("capped_cylinder", &f::capped_cylinder(s, h.x), &mut r);
        check_gradient(
            "capsule",
            &f::capsule(rv(&mut r, -1.0, 1.0), rv(&mut r, -1.0, 1.0), t),
            &mut r,
        );
        check_gradient("plane", &f::plane(rv(&mut r, -1.0, 1.0), t), &mut r);
    }
}

// ---------------------------------------------------------------------------------------
// Bad input: typed errors from `new`, documented clamps from the builders.

fn out_of_range<T: core::fmt::Debug>(r: Result<T, Error>, what: &str) {
    match r {
        Err(Error::OutOfRange { .. }) => {}
        other => panic!("{what}: expected OutOfRange, got {other:?}"),
    }
}

fn non_finite<T: core::fmt::Debug>(r: Result<T, Error>, what: &str) {
    match r {
        Err(Error::NonFinite { .. }) => {}
        other => panic!("{what}: expected NonFinite, got {other:?}"),
    }
}

#[test]
fn negative_sizes_are_out_of_range() {
    let v = Vec3::ONE;
    out_of_range(Sphere::new(-1.0), "sphere");
    out_of_range(Cuboid::new(Vec3::new(1.0, -1.0, 1.0)), "cuboid");
    out_of_range(RoundedBox::new(-v, 0.0), "rounded box half");
    out_of_range(RoundedBox::new(v, -0.1), "rounded box radius");
    out_of_range(BoxFrame::new(v, -0.1), "box frame");
    out_of_range(Torus::new(-1.0, 0.5), "torus major");
    out_of_range(Torus::new(1.0, -0.5), "torus minor");
    out_of_range(CappedTorus::new(1.0, 1.0, -0.1), "capped torus");
    out_of_range(Link::new(-1.0, 1.0, 0.1), "link");
    out_of_range(Cylinder::new(-1.0), "cylinder");
    out_of_range(CappedCylinder::new(1.0, -1.0), "capped cylinder");
    out_of_range(RoundedCylinder::new(1.0, -0.1, 1.0), "rounded cylinder");
    out_of_range(Cone::new(0.5, -1.0), "cone height");
    out_of_range(Cone::new(0.5, 0.0), "cone height zero");
    out_of_range(CappedCone::new(1.0, -1.0, 1.0), "capped cone");
    out_of_range(RoundCone::new(-1.0, 0.5, 2.0), "round cone");
    out_of_range(Capsule::new(Vec3::ZERO, v, -1.0), "capsule");
    out_of_range(HexPrism::new(1.0, -1.0), "hex prism");
    out_of_range(TriPrism::new(-1.0, 1.0), "tri prism");
    out_of_range(Octahedron::new(-1.0), "octahedron");
    out_of_range(Ellipsoid::new(Vec3::new(1.0, -1.0, 1.0)), "ellipsoid");
    out_of_range(Ellipsoid::new(Vec3::new(1.0, 0.0, 1.0)), "ellipsoid zero");
    out_of_range(Circle::new(-1.0), "circle");
    out_of_range(Rectangle::new(Vec2::new(-1.0, 1.0)), "rectangle");
    out_of_range(Segment2::new(Vec2::ZERO, Vec2::X, -1.0), "segment2");
    out_of_range(Extrude::new(fractal_sdf::circle(1.0), -1.0), "extrude");
    // The 2D shape's error comes through.
    out_of_range(Extrude::new(BadCircle, 1.0), "extrude of a bad 2D shape");
    out_of_range(Revolve::new(BadCircle, 1.0), "revolve of a bad 2D shape");
}

/// A 2D shape whose check fails, to see `Extrude` and `Revolve` pass it on.
#[derive(Debug)]
struct BadCircle;

impl Sdf2 for BadCircle {
    fn distance(&self, p: Vec2) -> f32 {
        p.length()
    }
    fn check(&self) -> Result<(), Error> {
        Err(Error::OutOfRange {
            name: "radius",
            value: -1.0,
            expected: "must be ≥ 0",
        })
    }
}

#[test]
fn nan_and_infinity_are_non_finite() {
    let (n, i) = (f32::NAN, f32::INFINITY);
    for bad in [n, i, -i] {
        non_finite(Sphere::new(bad), "sphere");
        non_finite(Cuboid::new(Vec3::new(1.0, bad, 1.0)), "cuboid");
        non_finite(RoundedBox::new(Vec3::ONE, bad), "rounded box");
        non_finite(BoxFrame::new(Vec3::splat(bad), 0.1), "box frame");
        non_finite(Torus::new(bad, 0.1), "torus");
        non_finite(CappedTorus::new(bad, 1.0, 0.1), "capped torus angle");
        non_finite(Link::new(1.0, 1.0, bad), "link");
        non_finite(Cylinder::new(bad), "cylinder");
        non_finite(CappedCylinder::new(bad, 1.0), "capped cylinder");
        non_finite(RoundedCylinder::new(bad, 0.1, 1.0), "rounded cylinder");
        non_finite(Cone::new(bad, 1.0), "cone angle");
        non_finite(Cone::new(0.5, bad), "cone height");
        non_finite(CappedCone::new(1.0, 1.0, bad), "capped cone");
        non_finite(RoundCone::new(1.0, 0.5, bad), "round cone");
        non_finite(Capsule::new(Vec3::splat(bad), Vec3::ONE, 1.0), "capsule");
        non_finite(Plane::new(Vec3::new(bad, 1.0, 0.0), 0.0), "plane normal");
        non_finite(Plane::new(Vec3::Y, bad), "plane offset");
        non_finite(HexPrism::new(bad, 1.0), "hex prism");
        non_finite(TriPrism::new(1.0, bad), "tri prism");
        non_finite(Octahedron::new(bad), "octahedron");
        non_finite(Ellipsoid::new(Vec3::new(1.0, 1.0, bad)), "ellipsoid");
        non_finite(
            Triangle::new(Vec3::ZERO, Vec3::splat(bad), Vec3::X),
            "triangle",
        );
        non_finite(
            Quad::new(Vec3::ZERO, Vec3::X, Vec3::ONE, Vec3::splat(bad)),
            "quad",
        );
        non_finite(Circle::new(bad), "circle");
        non_finite(Rectangle::new(Vec2::new(1.0, bad)), "rectangle");
        non_finite(Segment2::new(Vec2::splat(bad), Vec2::X, 0.1), "segment2");
        non_finite(
            Polygon::new(vec![Vec2::ZERO, Vec2::X, Vec2::new(0.0, bad)]),
            "polygon",
        );
        non_finite(Extrude::new(fractal_sdf::circle(1.0), bad), "extrude");
        non_finite(Revolve::new(fractal_sdf::circle(1.0), bad), "revolve");
    }
}

#[test]
fn shape_constraints_are_out_of_range() {
    use core::f32::consts::{FRAC_PI_2, PI};
    // Rounding or thickness larger than the half-extent.
    out_of_range(
        RoundedBox::new(Vec3::new(1.0, 0.2, 1.0), 0.3),
        "rounding too large",
    );
    out_of_range(
        BoxFrame::new(Vec3::new(1.0, 0.2, 1.0), 0.3),
        "thickness too large",
    );
    out_of_range(
        RoundedCylinder::new(1.0, 0.6, 0.5),
        "rim rounding > half-height",
    );
    out_of_range(RoundedCylinder::new(0.5, 0.6, 1.0), "rim rounding > radius");
    // Tube wider than the core radius.
    out_of_range(Torus::new(1.0, 1.5), "spindle torus");
    out_of_range(Link::new(1.0, 0.5, 0.6), "link tube too wide");
    // Angles out of range.
    out_of_range(CappedTorus::new(-0.1, 1.0, 0.1), "capped torus angle < 0");
    out_of_range(
        CappedTorus::new(PI + 0.01, 1.0, 0.1),
        "capped torus angle > π",
    );
    out_of_range(Cone::new(0.0, 1.0), "cone angle 0");
    out_of_range(Cone::new(FRAC_PI_2, 1.0), "cone angle π/2");
    out_of_range(Cone::new(2.0, 1.0), "cone angle > π/2");
    // One sphere of the round cone holding the other.
    out_of_range(RoundCone::new(2.0, 0.5, 1.5), "round cone |r1 − r2| = h");
    out_of_range(RoundCone::new(0.5, 2.0, 1.0), "round cone |r1 − r2| > h");
    out_of_range(RoundCone::new(0.5, 0.5, 0.0), "round cone h = 0");
    // Zero and non-unit normals.
    out_of_range(Plane::new(Vec3::ZERO, 1.0), "zero normal");
    assert_eq!(
        Plane::new(Vec3::new(0.0, 1e-30, 0.0), 1.0)
            .unwrap()
            .normal(),
        Vec3::Y
    );
    assert_eq!(
        Plane::new(Vec3::new(3.0, 0.0, 4.0), 1.0).unwrap().normal(),
        Vec3::new(0.6, 0.0, 0.8)
    );
    // Quads off one plane, crossing themselves, or with a reflex corner.
    let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0));
    out_of_range(
        Quad::new(a, b, c, Vec3::new(0.0, 1.0, 0.5)),
        "non-planar quad",
    );
    out_of_range(Quad::new(a, b, Vec3::Y, c), "bow-tie quad");
    out_of_range(
        Quad::new(
            a,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
        ),
        "dart",
    );
    assert!(Quad::new(a, b, c, Vec3::Y).is_ok());
    assert!(
        Quad::new(a, b, c, c).is_ok(),
        "a triangle with a repeated vertex"
    );
    assert!(Quad::new(a, a, a, a).is_ok(), "a point");
    // The ellipsoid's semi-axes must keep 1/r² and r² finite.
    out_of_range(Ellipsoid::new(Vec3::new(1.0, 1e-7, 1.0)), "tiny semi-axis");
    out_of_range(Ellipsoid::new(Vec3::new(1.0, 1e19, 1.0)), "huge semi-axis");
}

#[test]
fn polygon_vertex_counts_are_checked() {
    let few = Polygon::new(vec![Vec2::ZERO, Vec2::X]);
    assert!(matches!(few, Err(Error::InvalidSize { .. })), "{few:?}");
    assert!(matches!(
        Polygon::new(Vec::new()),
        Err(Error::InvalidSize { .. })
    ));
    let many: Vec<Vec2> = (0..=MAX_POLYGON_VERTICES)
        .map(|i| {
            let t = i as f32 / (MAX_POLYGON_VERTICES + 1) as f32 * core::f32::consts::TAU;
            Vec2::new(t.cos(), t.sin())
        })
        .collect();
    assert!(matches!(
        Polygon::new(many.clone()),
        Err(Error::InvalidSize { .. })
    ));
    assert!(Polygon::new(many[..MAX_POLYGON_VERTICES].to_vec()).is_ok());
    // The builder truncates and pads.
    assert_eq!(
        fractal_sdf::polygon(many).vertices().len(),
        MAX_POLYGON_VERTICES
    );
    let pad = fractal_sdf::polygon(vec![Vec2::ZERO, Vec2::new(2.0, 0.0)]);
    assert_eq!(pad.vertices().len(), 3);
    // The padded polygon is the unsigned distance to its segment.
    assert_eq!(pad.distance(Vec2::new(1.0, 0.5)), 0.5);
    assert_eq!(pad.distance(Vec2::new(1.0, -0.5)), 0.5);
}

#[test]
fn degenerate_triangles_measure_their_segment_or_point() {
    let (a, b) = (Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
    // Collinear: the distance to the segment a–b.
    let t = Triangle::new(a, b, Vec3::ZERO).unwrap();
    assert_eq!(t.distance(Vec3::new(0.5, 3.0, 4.0)), 5.0);
    assert_eq!(t.distance(Vec3::new(4.0, 0.0, 4.0)), 5.0);
    // All three equal: the distance to the point.
    let p = Triangle::new(a, a, a).unwrap();
    assert_eq!(p.distance(a + Vec3::new(0.0, 3.0, 4.0)), 5.0);
    // Quads collapse the same way.
    let q = Quad::new(a, b, b, a).unwrap();
    assert_eq!(q.distance(Vec3::new(0.5, 3.0, 4.0)), 5.0);
}

#[test]
fn builders_clamp_as_documented() {
    use fractal_sdf as f;
    let (n, i) = (f32::NAN, f32::INFINITY);
    assert_eq!(
        f::cuboid(Vec3::new(n, -1.0, i)).half(),
        Vec3::new(0.0, 0.0, f32::MAX)
    );
    assert_eq!(f::rounded_box(Vec3::ONE, 2.0).radius(), 1.0);
    assert_eq!(f::box_frame(Vec3::ONE, n).thickness(), 0.0);
    assert_eq!(f::torus(1.0, 2.0).minor(), 1.0);
    assert_eq!(f::capped_torus(-1.0, 1.0, 0.1).angle(), 0.0);
    assert_eq!(f::link(1.0, 0.5, 0.6).minor(), 0.5);
    assert_eq!(f::rounded_cylinder(0.5, 1.0, 2.0).rounding(), 0.5);
    let c = f::cone(5.0, 0.0);
    assert!(Cone::new(c.angle(), c.height()).is_ok());
    let rc = f::round_cone(0.5, 2.0, 1.0);
    assert!(RoundCone::new(rc.r_bottom(), rc.r_top(), rc.height()).is_ok());
    let rc = f::round_cone(f32::MAX, 0.0, 0.0);
    assert!(RoundCone::new(rc.r_bottom(), rc.r_top(), rc.height()).is_ok());
    assert_eq!(f::plane(Vec3::ZERO, n).normal(), Vec3::Y);
    assert_eq!(f::plane(Vec3::new(1e30, 0.0, 0.0), 0.0).normal(), Vec3::X);
    assert_eq!(
        f::capsule(Vec3::splat(i), Vec3::ZERO, 1.0).a(),
        Vec3::splat(f32::MAX)
    );
    assert_eq!(
        f::ellipsoid(Vec3::new(0.0, n, i)).radii(),
        Vec3::new(1e-6, 1e-6, 1e18)
    );
    let q = f::quad(Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ONE); // a bow-tie → the triangle abc
    assert!(
        Quad::new(
            q.vertices()[0],
            q.vertices()[1],
            q.vertices()[2],
            q.vertices()[3]
        )
        .is_ok()
    );
    assert_eq!(q.vertices()[3], Vec3::Y);
    // Every builder's output passes its own checked constructor.
    let e = f::extrude(f::circle(-1.0), n);
    assert!(Extrude::new(*e.shape(), e.half_height()).is_ok());
    let r = f::revolve(f::segment2(Vec2::splat(n), Vec2::X, -1.0), i);
    assert_eq!(r.offset(), f32::MAX);
    assert!(Revolve::new(*r.shape(), r.offset()).is_ok());
}

#[test]
fn extreme_builder_values_do_not_give_nan_on_ordinary_points() {
    use fractal_sdf as f;
    let shapes: Vec<Box<dyn Sdf>> = vec![
        Box::new(f::cone(0.0, 0.0)),
        Box::new(f::round_cone(0.0, 0.0, 0.0)),
        Box::new(f::capsule(Vec3::ZERO, Vec3::ZERO, 0.0)),
        Box::new(f::capped_cone(0.0, 0.0, 0.0)),
        Box::new(f::ellipsoid(Vec3::ZERO)),
        Box::new(f::triangle(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO)),
        Box::new(f::quad(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO)),
        Box::new(f::polygon(Vec::new()).extrude(0.0)),
        Box::new(f::capped_torus(0.0, 0.0, 0.0)),
    ];
    for s in &shapes {
        for p in [Vec3::ZERO, Vec3::ONE, Vec3::new(0.0, -1.0, 0.0)] {
            assert!(!s.distance(p).is_nan(), "{s:?}", s = s.bounds());
        }
    }
}
