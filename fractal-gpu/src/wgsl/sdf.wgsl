// Signed distance functions: the WGSL twin of fractal-sdf's f32 path.
//
// Every function here mirrors one fractal-sdf function (named in its comment) operation for
// operation: the same formula, the same order of additions (`V3::dot` sums x, y, z left to
// right), `Value::clamp` as `min(max(x, lo), hi)`, Rust's `f32::round` (half away from
// zero, not WGSL's half to even) and fractal-sdf's `sign` (0 at ±0). Lengths and dot
// products are written out instead of calling WGSL's `length` and `dot`, whose evaluation
// order is the driver's. Quilez's branches are `select`s over both sides, as in Rust.
//
// Parameters that fractal-sdf derives from a node's fields before evaluating (a cone's rim,
// the reciprocal of a capsule's squared length, a capped torus's sine and cosine, a
// rotation's matrix rows, a smooth blend's 1 / (k·width)) are arguments here: fractal-gpu's
// scene compiler computes them in Rust with fractal-sdf's own expressions and passes them
// as literals, so they are the CPU's bits.
//
// The one transcendental pair evaluated per point (the twist and bend angles) uses
// `sdf_sin_cos` below: WGSL specifies the built-in `sin` and `cos` only to 2⁻¹¹ absolute,
// this one stays within 6·10⁻⁸ of libm for |x| < 10⁴. The exponential smooth blend uses
// the built-in `exp2` and `log2` (specified to 3 + 2|x| ulp and 2⁻²¹ absolute on [0.5, 2]).
//
// The library declares no bindings and no entry points: compose it into any shader. A scene
// compiled by fractal-gpu (`compile_scene`) appends one function per node and
// `fn scene_distance(p: vec3<f32>) -> f32`.

// The zero that noise.wgsl's `keep` reads in a compiled scene that displaces by noise
// (compile_scene includes noise.wgsl's kernels with `params.zero` read from here). Entry
// points set it from a uniform that always holds 0 (sdf_entry.wgsl does), so that drivers
// cannot fuse the noise's products into its sums; left unset it is 0 all the same, and only
// that guard is lost.
var<private> sdf_noise_zero: u32;

// fractal-sdf's f32 constants, as literals (a unit test of fractal-gpu checks their bits).
// `HALF_SQRT_3` (primitive/polyhedra.rs).
const SDF_HALF_SQRT_3: f32 = 0.8660254f;
// `FRAC_1_SQRT_3` (primitive/polyhedra.rs).
const SDF_FRAC_1_SQRT_3: f32 = 0.57735026f;
// `core::f32::consts::FRAC_1_SQRT_2` (csg.rs, the chamfers).
const SDF_FRAC_1_SQRT_2: f32 = 0.70710677f;
// `2.0 - core::f32::consts::SQRT_2` (smooth.rs, the circular blend).
const SDF_TWO_MINUS_SQRT_2: f32 = 0.58578646f;
// sdf_sin_cos: 2/π, and π/2 as A + B + C with A and B short enough that n·A and n·B are
// exact for |n| < 2¹³ (Cody and Waite; Cephes's DP1..DP3 doubled).
const SDF_FRAC_2_PI: f32 = 0.63661975f;
const SDF_PIO2_A: f32 = 1.5703125f;
const SDF_PIO2_B: f32 = 0.0004837513f;
const SDF_PIO2_C: f32 = 7.54979e-8f;

// ---------------------------------------------------------------------------------------
// Arithmetic (value.rs)

// `V2::length`: √(x·x + y·y).
fn sdf_length2(v: vec2<f32>) -> f32 {
    return sqrt(v.x * v.x + v.y * v.y);
}

// `V3::length`: √(x·x + y·y + z·z), summed left to right.
fn sdf_length3(v: vec3<f32>) -> f32 {
    return sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

// `V2::dot`.
fn sdf_dot2(a: vec2<f32>, b: vec2<f32>) -> f32 {
    return a.x * b.x + a.y * b.y;
}

// `V3::dot`, summed left to right.
fn sdf_dot3(a: vec3<f32>, b: vec3<f32>) -> f32 {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

// `V3::max_element`: max(max(x, y), z).
fn sdf_max3(v: vec3<f32>) -> f32 {
    return max(max(v.x, v.y), v.z);
}

// `Value::clamp`: min(max(x, lo), hi).
fn sdf_clamp(x: f32, lo: f32, hi: f32) -> f32 {
    return min(max(x, lo), hi);
}

// value.rs `sign`: 1, −1, or x·0 (±0, NaN for NaN): GLSL's sign.
fn sdf_sign(x: f32) -> f32 {
    return select(select(x * 0.0, -1.0, x < 0.0), 1.0, x > 0.0);
}

// `f32::round`: to the nearest integer, halves away from zero (x − trunc(x) is exact).
fn sdf_round(x: f32) -> f32 {
    let t = trunc(x);
    return select(t, t + select(-1.0, 1.0, x > 0.0), abs(x - t) >= 0.5);
}

// `(x.sin(), x.cos())` of `Value::sin`/`Value::cos` (libm's), for the twist and bend angles:
// Cody–Waite reduction by π/2 to [−π/4, π/4] and Cephes's sinf/cosf polynomials. Within
// 6·10⁻⁸ of libm's f32 results for |x| < 10⁴ (within 10⁻⁶ to 10⁵), measured in Rust on the
// same operations.
fn sdf_sin_cos(x: f32) -> vec2<f32> {
    let n = round(x * SDF_FRAC_2_PI);
    let r = ((x - n * SDF_PIO2_A) - n * SDF_PIO2_B) - n * SDF_PIO2_C;
    let z = r * r;
    let s = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * r + r;
    let c = ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f)
        * z * z - 0.5 * z + 1.0;
    let q = i32(n) & 3;
    if q == 0 {
        return vec2<f32>(s, c);
    }
    if q == 1 {
        return vec2<f32>(c, -s);
    }
    if q == 2 {
        return vec2<f32>(-s, -c);
    }
    return vec2<f32>(-c, s);
}

// ---------------------------------------------------------------------------------------
// 3D primitives (primitive.rs, primitive/*.rs)

// primitive/boxes.rs `box_tail`: |max(q, 0)| + min(max_element(q), 0).
fn sdf_box_tail(q: vec3<f32>) -> f32 {
    return sdf_length3(max(q, vec3<f32>(0.0))) + min(sdf_max3(q), 0.0);
}

// primitive/revolved.rs `slab_tail`: min(max(dₓ, d_y), 0) + |max(d, 0)|.
fn sdf_slab_tail(d: vec2<f32>) -> f32 {
    return min(max(d.x, d.y), 0.0) + sdf_length2(max(d, vec2<f32>(0.0)));
}

// `Sphere::eval`.
fn sdf_sphere(p: vec3<f32>, radius: f32) -> f32 {
    return sdf_length3(p) - radius;
}

// `Cuboid::eval`.
fn sdf_cuboid(p: vec3<f32>, half: vec3<f32>) -> f32 {
    return sdf_box_tail(abs(p) - half);
}

// `RoundedBox::eval`; `inner` is `half − Vec3::splat(radius)`.
fn sdf_rounded_box(p: vec3<f32>, inner: vec3<f32>, radius: f32) -> f32 {
    return sdf_box_tail(abs(p) - inner) - radius;
}

// `BoxFrame::eval`.
fn sdf_box_frame(p: vec3<f32>, half: vec3<f32>, e: f32) -> f32 {
    let q0 = abs(p) - half;
    let ee = vec3<f32>(e, e, e);
    let q = abs(q0 + ee) - ee;
    let a = sdf_box_tail(vec3<f32>(q0.x, q.y, q.z));
    let b = sdf_box_tail(vec3<f32>(q.x, q0.y, q.z));
    let c = sdf_box_tail(vec3<f32>(q.x, q.y, q0.z));
    return min(min(a, b), c);
}

// `Torus::eval`.
fn sdf_torus(p: vec3<f32>, major: f32, minor: f32) -> f32 {
    let rho = sdf_length2(vec2<f32>(p.x, p.z));
    return sdf_length2(vec2<f32>(rho - major, p.y)) - minor;
}

// `CappedTorus::eval`; `sc` is `(angle.sin(), angle.cos())`.
fn sdf_capped_torus(p: vec3<f32>, sc: vec2<f32>, major: f32, minor: f32) -> f32 {
    let px = abs(p.x);
    let beyond = sc.x * p.y < sc.y * px;
    let radial = sdf_length2(vec2<f32>(sdf_length2(vec2<f32>(px, p.y)) - major, p.z));
    let end = sdf_length3(vec3<f32>(px - major * sc.x, p.y - major * sc.y, p.z));
    return select(radial, end, beyond) - minor;
}

// `Link::eval`.
fn sdf_link(p: vec3<f32>, half_length: f32, major: f32, minor: f32) -> f32 {
    let qy = max(abs(p.y) - half_length, 0.0);
    let r = sdf_length2(vec2<f32>(p.x, qy)) - major;
    return sdf_length2(vec2<f32>(r, p.z)) - minor;
}

// `Cylinder::eval`.
fn sdf_cylinder(p: vec3<f32>, radius: f32) -> f32 {
    return sdf_length2(vec2<f32>(p.x, p.z)) - radius;
}

// `CappedCylinder::eval`.
fn sdf_capped_cylinder(p: vec3<f32>, half_height: f32, radius: f32) -> f32 {
    let d = vec2<f32>(sdf_length2(vec2<f32>(p.x, p.z)) - radius, abs(p.y) - half_height);
    return sdf_slab_tail(d);
}

// `RoundedCylinder::eval`.
fn sdf_rounded_cylinder(p: vec3<f32>, radius: f32, rounding: f32, half_height: f32) -> f32 {
    let d = vec2<f32>(
        sdf_length2(vec2<f32>(p.x, p.z)) - radius + rounding,
        abs(p.y) - half_height + rounding,
    );
    return sdf_slab_tail(d) - rounding;
}

// `Cone::eval`; `q` is the base rim `(h·tan(angle), −h)`, `inv_qq` and `inv_qx` are
// `recip_or_zero(q·q)` and `recip_or_zero(q.x)`.
fn sdf_cone(p: vec3<f32>, q: vec2<f32>, inv_qq: f32, inv_qx: f32) -> f32 {
    let w = vec2<f32>(sdf_length2(vec2<f32>(p.x, p.z)), p.y);
    let t = sdf_clamp(sdf_dot2(w, q) * inv_qq, 0.0, 1.0);
    let a = w - q * t;
    let b = vec2<f32>(w.x - q.x * sdf_clamp(w.x * inv_qx, 0.0, 1.0), w.y - q.y);
    let d = min(sdf_dot2(a, a), sdf_dot2(b, b));
    let s = max(-(w.x * q.y - w.y * q.x), -(w.y - q.y));
    return sqrt(d) * sdf_sign(s);
}

// `CappedCone::eval`; `k1 = (r_top, h)`, `k2 = (r_top − r_bottom, 2h)`,
// `inv_k2 = recip_or_zero(k2·k2)`.
fn sdf_capped_cone(
    p: vec3<f32>,
    h: f32,
    r_bottom: f32,
    r_top: f32,
    k1: vec2<f32>,
    k2: vec2<f32>,
    inv_k2: f32,
) -> f32 {
    let q = vec2<f32>(sdf_length2(vec2<f32>(p.x, p.z)), p.y);
    let r_end = select(r_top, r_bottom, q.y < 0.0);
    let ca = vec2<f32>(q.x - min(q.x, r_end), abs(q.y) - h);
    let t = sdf_clamp(sdf_dot2(k1 - q, k2) * inv_k2, 0.0, 1.0);
    let cb = q - k1 + k2 * t;
    let inside = cb.x < 0.0 && ca.y < 0.0;
    let s = select(1.0, -1.0, inside);
    return s * sqrt(min(sdf_dot2(ca, ca), sdf_dot2(cb, cb)));
}

// `RoundCone::eval`; `b = (r_bottom − r_top)/h`, `a = √(1 − b²)`, `ah = a·h`.
fn sdf_round_cone(
    p: vec3<f32>,
    r_bottom: f32,
    r_top: f32,
    h: f32,
    b: f32,
    a: f32,
    ah: f32,
) -> f32 {
    let q = vec2<f32>(sdf_length2(vec2<f32>(p.x, p.z)), p.y);
    let k = sdf_dot2(q, vec2<f32>(-b, a));
    let bottom = sdf_length2(q) - r_bottom;
    let top = sdf_length2(vec2<f32>(q.x, q.y - h)) - r_top;
    let side = sdf_dot2(q, vec2<f32>(a, b)) - r_bottom;
    let upper = select(side, top, ah < k);
    return select(upper, bottom, k < 0.0);
}

// `Capsule::eval` (with `Capsule::offset`); `ba = b − a`, `inv = recip_or_zero(ba·ba)`.
fn sdf_capsule(p: vec3<f32>, a: vec3<f32>, ba: vec3<f32>, inv: f32, radius: f32) -> f32 {
    let pa = p - a;
    let t = sdf_clamp(sdf_dot3(pa, ba) * inv, 0.0, 1.0);
    return sdf_length3(pa - ba * t) - radius;
}

// `Plane::eval`.
fn sdf_plane(p: vec3<f32>, normal: vec3<f32>, offset: f32) -> f32 {
    return sdf_dot3(p, normal) + offset;
}

// `HexPrism::eval`; `edge = FRAC_1_SQRT_3 · radius`.
fn sdf_hex_prism(p: vec3<f32>, radius: f32, half_length: f32, edge: f32) -> f32 {
    let kx = -SDF_HALF_SQRT_3;
    let ky = 0.5;
    let q = abs(p);
    let t = min(kx * q.x + ky * q.y, 0.0);
    let t2 = 2.0 * t;
    let x = q.x - t2 * kx;
    let y = q.y - t2 * ky;
    let dy = y - radius;
    let dx = sdf_length2(vec2<f32>(x - sdf_clamp(x, -edge, edge), dy)) * sdf_sign(dy);
    let d = vec2<f32>(dx, q.z - half_length);
    return min(max(d.x, d.y), 0.0) + sdf_length2(max(d, vec2<f32>(0.0)));
}

// `TriPrism::eval`; `half_radius = radius · 0.5`.
fn sdf_tri_prism(p: vec3<f32>, half_length: f32, half_radius: f32) -> f32 {
    let q = abs(p);
    let sides = max(q.x * SDF_HALF_SQRT_3 + p.y * 0.5, -p.y);
    return max(q.z - half_length, sides - half_radius);
}

// `Octahedron::eval`: Quilez's cascade as selects.
fn sdf_octahedron(p: vec3<f32>, s: f32) -> f32 {
    let a = abs(p);
    let m = a.x + a.y + a.z - s;
    let cx = 3.0 * a.x < m;
    let cy = 3.0 * a.y < m;
    let cz = 3.0 * a.z < m;
    let q = vec3<f32>(
        select(select(a.z, a.y, cy), a.x, cx),
        select(select(a.x, a.z, cy), a.y, cx),
        select(select(a.y, a.x, cy), a.z, cx),
    );
    let k = min(max((q.z - q.y + s) * 0.5, 0.0), s);
    let edge = sdf_length3(vec3<f32>(q.x, q.y - s + k, q.z - k));
    let face = m * SDF_FRAC_1_SQRT_3;
    return select(face, edge, cx || cy || cz);
}

// `Ellipsoid::eval`; `inv_r = radii.recip()`, `inv_r2 = (radii·radii).recip()`,
// `r_min = radii.min_element()`.
fn sdf_ellipsoid(p: vec3<f32>, inv_r: vec3<f32>, inv_r2: vec3<f32>, r_min: f32) -> f32 {
    let k0 = sdf_length3(p * inv_r);
    let k1 = sdf_length3(p * inv_r2);
    let outside = k0 * (k0 - 1.0) / k1;
    let inside = (k0 - 1.0) * r_min;
    return select(inside, outside, 1.0 < k0);
}

// primitive/planar.rs `segment_sq`: the squared distance from `pa` to the segment 0–e.
fn sdf_segment_sq(pa: vec3<f32>, e: vec3<f32>, inv: f32) -> f32 {
    let t = sdf_clamp(sdf_dot3(pa, e) * inv, 0.0, 1.0);
    let v = e * t - pa;
    return sdf_dot3(v, v);
}

// primitive/planar.rs `side`; `en` is `e.cross(n)`.
fn sdf_side(pa: vec3<f32>, en: vec3<f32>) -> f32 {
    return sdf_sign(sdf_dot3(pa, en));
}

// `Triangle::eval`: edges `ba, cb, ac`, their `e.cross(nor)` (`nba, ncb, nac`) and
// `recip_or_zero(|e|²)` (`iba, icb, iac`), the normal `nor = ba × ac` and
// `inor = recip_or_zero(|nor|²)`.
fn sdf_triangle(
    p: vec3<f32>,
    a: vec3<f32>,
    b: vec3<f32>,
    c: vec3<f32>,
    ba: vec3<f32>,
    cb: vec3<f32>,
    ac: vec3<f32>,
    nba: vec3<f32>,
    ncb: vec3<f32>,
    nac: vec3<f32>,
    inv: vec3<f32>,
    nor: vec3<f32>,
    inor: f32,
) -> f32 {
    let pa = p - a;
    let pb = p - b;
    let pc = p - c;
    let inside = sdf_side(pa, nba) + sdf_side(pb, ncb) + sdf_side(pc, nac);
    let edges = min(
        min(sdf_segment_sq(pa, ba, inv.x), sdf_segment_sq(pb, cb, inv.y)),
        sdf_segment_sq(pc, ac, inv.z),
    );
    let h = sdf_dot3(pa, nor);
    let face = h * h * inor;
    return sqrt(select(face, edges, inside < 2.0));
}

// `Quad::eval`: as `sdf_triangle` with four edges `ba, cb, dc, ad` and
// `nor = (d − b) × (c − a)`.
fn sdf_quad(
    p: vec3<f32>,
    a: vec3<f32>,
    b: vec3<f32>,
    c: vec3<f32>,
    d: vec3<f32>,
    ba: vec3<f32>,
    cb: vec3<f32>,
    dc: vec3<f32>,
    ad: vec3<f32>,
    nba: vec3<f32>,
    ncb: vec3<f32>,
    ndc: vec3<f32>,
    nad: vec3<f32>,
    inv: vec4<f32>,
    nor: vec3<f32>,
    inor: f32,
) -> f32 {
    let pa = p - a;
    let pb = p - b;
    let pc = p - c;
    let pd = p - d;
    let inside = sdf_side(pa, nba) + sdf_side(pb, ncb) + sdf_side(pc, ndc) + sdf_side(pd, nad);
    let edges = min(
        min(
            min(sdf_segment_sq(pa, ba, inv.x), sdf_segment_sq(pb, cb, inv.y)),
            sdf_segment_sq(pc, dc, inv.z),
        ),
        sdf_segment_sq(pd, ad, inv.w),
    );
    let h = sdf_dot3(pa, nor);
    let face = h * h * inor;
    return sqrt(select(face, edges, inside < 3.0));
}

// ---------------------------------------------------------------------------------------
// 2D shapes and their lifts to 3D (shape2d.rs)

// `Circle::eval`.
fn sdf2_circle(p: vec2<f32>, radius: f32) -> f32 {
    return sdf_length2(p) - radius;
}

// `Rectangle::eval`.
fn sdf2_rectangle(p: vec2<f32>, half: vec2<f32>) -> f32 {
    let d = abs(p) - half;
    return sdf_length2(max(d, vec2<f32>(0.0))) + min(max(d.x, d.y), 0.0);
}

// `Segment2::eval`; `ba = b − a`, `inv = recip_or_zero(ba·ba)`.
fn sdf2_segment(p: vec2<f32>, a: vec2<f32>, ba: vec2<f32>, inv: f32, radius: f32) -> f32 {
    let pa = p - a;
    let t = sdf_clamp(sdf_dot2(pa, ba) * inv, 0.0, 1.0);
    return sdf_length2(pa - ba * t) - radius;
}

// One edge of `Polygon::eval`'s loop, from vertex `vi` to the previous vertex `vj`, with
// `inv = recip_or_zero(e·e)` for `e = vj − vi`: updates the squared distance `d` and the
// winding sign `s`. The polygon starts with `d = |p − v₀|²`, `s = 1` and ends with `s·√d`.
fn sdf2_polygon_edge(
    p: vec2<f32>,
    vi: vec2<f32>,
    vj: vec2<f32>,
    inv: f32,
    d: ptr<function, f32>,
    s: ptr<function, f32>,
) {
    let e = vj - vi;
    let w = p - vi;
    let t = sdf_clamp(sdf_dot2(w, e) * inv, 0.0, 1.0);
    let b = w - e * t;
    *d = min(*d, sdf_dot2(b, b));
    let c1 = vi.y <= p.y;
    let c2 = p.y < vj.y;
    let c3 = e.y * w.x < e.x * w.y;
    let flip = (c1 && c2 && c3) || (!c1 && !c2 && !c3);
    *s = select(*s, -*s, flip);
}

// `Extrude::eval`, given the 2D distance `d` at `p.xy`.
fn sdf_extrude(d: f32, pz: f32, half_height: f32) -> f32 {
    let w = vec2<f32>(d, abs(pz) - half_height);
    return min(max(w.x, w.y), 0.0) + sdf_length2(max(w, vec2<f32>(0.0)));
}

// `Revolve::eval`: the 2D point whose distance is the revolved shape's.
fn sdf_revolve_point(p: vec3<f32>, offset: f32) -> vec2<f32> {
    return vec2<f32>(sdf_length2(vec2<f32>(p.x, p.z)) - offset, p.y);
}

// ---------------------------------------------------------------------------------------
// CSG (csg.rs) and smooth blends (smooth.rs)

// csg.rs `chamfer_min` for r > 0 (r ≤ 0 is plain `min`).
fn sdf_chamfer_min(a: f32, b: f32, r: f32) -> f32 {
    return min(min(a, b), (a + b - r) * SDF_FRAC_1_SQRT_2);
}

// csg.rs `chamfer_max` for r > 0 (r ≤ 0 is plain `max`).
fn sdf_chamfer_max(a: f32, b: f32, r: f32) -> f32 {
    return max(max(a, b), (a + b + r) * SDF_FRAC_1_SQRT_2);
}

// smooth.rs `overlap`: max(1 − diff/(k·W), 0), as `diff · inv` with `inv = 1/(k·W)` when
// that reciprocal is finite (`by_inverse`), else as `diff / kw` with `kw = k·W`.
fn sdf_overlap(diff: f32, inv: f32, kw: f32, by_inverse: bool) -> f32 {
    var scaled: f32;
    if by_inverse {
        scaled = diff * inv;
    } else {
        scaled = diff / kw;
    }
    return max(1.0 - scaled, 0.0);
}

// `smooth_min(a, b, k, Blend::Quadratic)` for k > 0 (smooth_min_weighted's distance).
fn sdf_smooth_min_quadratic(a: f32, b: f32, k: f32, inv: f32, kw: f32, by_inverse: bool) -> f32 {
    let h = sdf_overlap(abs(a - b), inv, kw, by_inverse);
    return min(a, b) - k * (h * h);
}

// `smooth_min(a, b, k, Blend::Cubic)` for k > 0.
fn sdf_smooth_min_cubic(a: f32, b: f32, k: f32, inv: f32, kw: f32, by_inverse: bool) -> f32 {
    let h = sdf_overlap(abs(a - b), inv, kw, by_inverse);
    let h2 = h * h;
    return min(a, b) - k * (h2 * h);
}

// `smooth_min(a, b, k, Blend::Circular)` for k > 0.
fn sdf_smooth_min_circular(a: f32, b: f32, k: f32, inv: f32, kw: f32, by_inverse: bool) -> f32 {
    let h = sdf_overlap(abs(a - b), inv, kw, by_inverse);
    let root = sqrt(1.0 + h * (2.0 - h));
    let phi = (1.0 + h - root) / SDF_TWO_MINUS_SQRT_2;
    return min(a, b) - k * min(max(phi, 0.0), 1.0);
}

// `smooth_min(a, b, k, Blend::Exponential)` for k > 0, with WGSL's `exp2` and `log2`.
fn sdf_smooth_min_exponential(a: f32, b: f32, k: f32) -> f32 {
    let e = exp2(-(abs(a - b) / k));
    let phi = log2(1.0 + e);
    return min(a, b) - k * min(max(phi, 0.0), 1.0);
}

// smooth.rs `after`: `x.total_cmp(&y).is_gt()`, on the bits as Rust's `total_cmp` orders
// them (the n-ary union's sort).
fn sdf_after(x: f32, y: f32) -> bool {
    let xi = bitcast<i32>(x);
    let yi = bitcast<i32>(y);
    let xk = xi ^ bitcast<i32>(bitcast<u32>(xi >> 31u) >> 1u);
    let yk = yi ^ bitcast<i32>(bitcast<u32>(yi >> 31u) >> 1u);
    return xk > yk;
}

// ---------------------------------------------------------------------------------------
// Domain operators (domain.rs, domain/*.rs) and deformations (deform.rs)

// `Rotate::apply`: the rows of the inverse rotation matrix times p, each summed x, y, z.
fn sdf_rotate(p: vec3<f32>, r0: vec3<f32>, r1: vec3<f32>, r2: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(
        r0.x * p.x + r0.y * p.y + r0.z * p.z,
        r1.x * p.x + r1.y * p.y + r1.z * p.z,
        r2.x * p.x + r2.y * p.y + r2.z * p.z,
    );
}

// `Scale::apply`: p / s per component (a division, as in Rust; the distance is then
// `s · child`).
fn sdf_scale_point(p: vec3<f32>, s: f32) -> vec3<f32> {
    return vec3<f32>(p.x / s, p.y / s, p.z / s);
}

// `Symmetry::apply`: the fold across the plane n·p = offset.
fn sdf_symmetry(p: vec3<f32>, n: vec3<f32>, offset: f32) -> vec3<f32> {
    let t = min(sdf_dot3(p, n) - offset, 0.0);
    let t2 = t + t;
    return p - n * t2;
}

// `Repeat::cells` on one axis of period c > 0: the local coordinate in the point's cell and
// in the neighbour cell on the side the point leans to.
fn sdf_repeat_axis(v: f32, c: f32) -> vec2<f32> {
    let id = sdf_round(v / c);
    let local = v - c * id;
    return vec2<f32>(local, v - c * (id + sdf_sign(local)));
}

// `RepeatLimited::cells` on one axis of period c > 0 with `half = (n − 1)/2` (n > 1 copies)
// and `top = half + half`.
fn sdf_repeat_limited_axis(v: f32, c: f32, half: f32, top: f32) -> vec2<f32> {
    let id = sdf_clamp(sdf_round(v / c + half), 0.0, top);
    let local = v - c * (id - half);
    let next = sdf_clamp(id + sdf_sign(local), 0.0, top);
    return vec2<f32>(local, v - c * (next - half));
}

// `Elongate::split`, the point the child sees: p − clamp(p, −h, h).
fn sdf_elongate_point(p: vec3<f32>, h: vec3<f32>) -> vec3<f32> {
    return p - min(max(p, -h), h);
}

// `Elongate::eval`'s correction: min(max_element(|p| − h), 0).
fn sdf_elongate_extra(p: vec3<f32>, h: vec3<f32>) -> f32 {
    return min(sdf_max3(abs(p) - h), 0.0);
}

// deform.rs `project`: (s, ρ) with ρ = √(u² + v²) and s = 1 inside radius r, r/ρ beyond.
fn sdf_project(u: f32, v: f32, r: f32) -> vec2<f32> {
    let rho = sqrt(u * u + v * v);
    var s = 1.0;
    if !(rho <= r) {
        s = r / rho;
    }
    return vec2<f32>(s, rho);
}

// `Twist::apply`: the twisted point in .xyz and ρ in .w.
fn sdf_twist(p: vec3<f32>, rate: f32, radius: f32) -> vec4<f32> {
    let sr = sdf_project(p.x, p.z, radius);
    let x = p.x * sr.x;
    let z = p.z * sr.x;
    let cs = sdf_sin_cos(rate * p.y);
    let c = cs.y;
    let sn = cs.x;
    return vec4<f32>(c * x + sn * z, p.y, c * z - sn * x, sr.y);
}

// `Bend::apply`: the bent point in .xyz and ρ in .w.
fn sdf_bend(p: vec3<f32>, rate: f32, radius: f32) -> vec4<f32> {
    let sr = sdf_project(p.x, p.y, radius);
    let x = p.x * sr.x;
    let y = p.y * sr.x;
    let cs = sdf_sin_cos(rate * x);
    let c = cs.y;
    let sn = cs.x;
    return vec4<f32>(c * x + sn * y, c * y - sn * x, p.z, sr.y);
}

// `Twist::eval` and `Bend::eval`'s tail: max(child, stretch·(ρ − radius)).
fn sdf_deform_clip(child: f32, rho: f32, stretch: f32, radius: f32) -> f32 {
    return max(child, stretch * (rho - radius));
}
