// The sphere-tracing renderer of fractal-sdf (render.rs, march.rs, normal.rs, shade.rs,
// tone.rs), one invocation per pixel. fractal-gpu's raymarch.rs appends this after a compiled
// scene, which defines `scene_distance(p)` (sdf.rs), `scene_surface(p)` (raymarch.rs: the
// colour in .xyz and the distance in .w, as `Sdf::surface` gives them) and
// `scene_gradient(p)` (raymarch.rs: the analytic gradient in .xyz, .w = 1 where the
// node's `Sdf::gradient` is `Some`).
//
//   raymarch_pixels   pixel (id.x, row_start + id.y): the ray `Camera::ray(x + ½, y + ½)`,
//                     marched (`march`), its normal (`normal`: the analytic gradient
//                     from `scene_gradient` where the node knows it, else
//                     `normal_tetrahedral`), the hit moved
//                     onto the surface (`refine`), ambient occlusion, soft shadows, the
//                     Blinn–Phong lights, fog and the tone mapping, written as one packed
//                     RGBA8 `u32` (red in the low byte) to binding 1, x fastest.
//
// Every step follows the Rust point form operation for operation; the remaining
// differences are the driver's (fused multiply-adds, `pow`, `exp`, `cos`, which WGSL
// specifies to a few ulp or 2⁻¹¹ absolute).

// Twin of fractal-gpu's `RaymarchLight` (layout.rs).
struct RaymarchLight {
    // Directional: the unit direction towards the light (`normalize_or_zero`, on the host).
    // Point: the position.
    vector: vec4<f32>,
    // Directional: the irradiance `colour·intensity` (host). Point: the colour.
    colour: vec4<f32>,
    // 0: directional, 1: point.
    kind: u32,
    // Point: the intensity.
    intensity: f32,
    _pad0: u32,
    _pad1: u32,
}

// Twin of fractal-gpu's `RaymarchParams` (layout.rs).
struct RaymarchParams {
    // The camera: eye and the unit forward, right and up vectors (.xyz).
    eye: vec4<f32>,
    forward: vec4<f32>,
    right: vec4<f32>,
    up: vec4<f32>,
    // The scene's bounds; a side flagged infinite in `bound_flags` holds 0.
    bounds_min: vec4<f32>,
    bounds_max: vec4<f32>,
    // Linear RGB (.xyz).
    background: vec4<f32>,
    fog_colour: vec4<f32>,
    // The cosine palette of the step colouring (.xyz each).
    palette_a: vec4<f32>,
    palette_b: vec4<f32>,
    palette_c: vec4<f32>,
    palette_d: vec4<f32>,
    // The image and this dispatch's rows.
    width: u32,
    height: u32,
    row_start: u32,
    row_count: u32,
    // The clamped march settings.
    max_steps: u32,
    // 0: surface, 1: steps, 2: normals.
    colour_mode: u32,
    // RAYMARCH_* bits.
    flags: u32,
    light_count: u32,
    // tan(fov_y / 2), as `Camera::look_at` computes it.
    tan_half: f32,
    max_distance: f32,
    epsilon: f32,
    // pixel_footprint · pixel_angle.
    footprint: f32,
    omega: f32,
    // The scene's Lipschitz constant, sanitised.
    lipschitz: f32,
    normal_step: f32,
    ambient: f32,
    specular: f32,
    shininess: f32,
    shadow_softness: f32,
    shadow_min_t: f32,
    shadow_max_t: f32,
    shadow_max_steps: u32,
    shadow_epsilon: f32,
    ao_taps: u32,
    ao_start: f32,
    ao_step: f32,
    ao_strength: f32,
    ao_falloff: f32,
    fog_density: f32,
    steps_scale: f32,
    // 0: clamp, 1: Reinhard.
    tone: u32,
    exposure: f32,
    // 1 / gamma (1 for a gamma that is not positive and finite).
    inv_gamma: f32,
    // Bits 0–2: min x, y, z infinite; bits 3–5: max x, y, z infinite.
    bound_flags: u32,
    _pad0: u32,
    _pad1: u32,
    lights: array<RaymarchLight, 16>,
}

const RAYMARCH_SHADOWS: u32 = 1u;
const RAYMARCH_AO: u32 = 2u;
const RAYMARCH_FOG: u32 = 4u;
// The bounds are empty: every ray misses.
const RAYMARCH_EMPTY: u32 = 8u;

const RAYMARCH_DEFAULT_NORMAL_STEP: f32 = 1e-3f;

@group(0) @binding(0) var<uniform> rm: RaymarchParams;
@group(0) @binding(1) var<storage, read_write> rm_pixels: array<u32>;

// glam's `normalize_or_zero`: v · (1/|v|) where that reciprocal is finite and positive.
fn rm_normalize_or_zero(v: vec3<f32>) -> vec3<f32> {
    let rcp = 1.0 / sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    // `rcp <= 3.4028235e38` is false for +∞ and NaN.
    if rcp > 0.0 && rcp <= 3.4028235e38f {
        return v * rcp;
    }
    return vec3<f32>(0.0);
}

fn rm_dot(a: vec3<f32>, b: vec3<f32>) -> f32 {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

// `Aabb::ray` on the scene's bounds: (t0, t1, hit) with t1 = -1 standing for +∞.
fn rm_bounds_ray(o: vec3<f32>, d: vec3<f32>) -> vec3<f32> {
    var t0 = 0.0;
    var t1 = 0.0;
    var t1_inf = true;
    for (var i = 0u; i < 3u; i += 1u) {
        let lo = rm.bounds_min[i];
        let hi = rm.bounds_max[i];
        let lo_fin = (rm.bound_flags & (1u << i)) == 0u;
        let hi_fin = (rm.bound_flags & (8u << i)) == 0u;
        let oi = o[i];
        let di = d[i];
        if di == 0.0 {
            if (lo_fin && oi < lo) || (hi_fin && oi > hi) {
                return vec3<f32>(0.0, 0.0, 0.0);
            }
            continue;
        }
        let inv = 1.0 / di;
        // An infinite side gives ±∞, which never tightens the interval: only the finite
        // sides take part, each as a lower or an upper end by the sign of `inv`.
        var a = 0.0;
        var a_on = false;
        var b = 0.0;
        var b_on = false;
        if lo_fin && hi_fin {
            var x = (lo - oi) * inv;
            var y = (hi - oi) * inv;
            if !(x <= y) {
                let s = x;
                x = y;
                y = s;
            }
            a = x;
            a_on = true;
            b = y;
            b_on = true;
        } else if lo_fin {
            let x = (lo - oi) * inv;
            if inv > 0.0 {
                a = x;
                a_on = true;
            } else {
                b = x;
                b_on = true;
            }
        } else if hi_fin {
            let y = (hi - oi) * inv;
            if inv > 0.0 {
                b = y;
                b_on = true;
            } else {
                a = y;
                a_on = true;
            }
        }
        if a_on && a > t0 {
            t0 = a;
        }
        if b_on && (t1_inf || b < t1) {
            t1 = b;
            t1_inf = false;
        }
        if !t1_inf && t0 > t1 {
            return vec3<f32>(0.0, 0.0, 0.0);
        }
    }
    if t1_inf {
        return vec3<f32>(t0, -1.0, 1.0);
    }
    return vec3<f32>(t0, t1, 1.0);
}

// The result of a march (`March`): hit, the hit's t, distance, steps and threshold.
struct RmMarch {
    hit: bool,
    t: f32,
    distance: f32,
    steps: u32,
    threshold: f32,
}

// `march`: `Tracer::start` and `Tracer::advance`, sphere tracing with over-relaxation.
fn rm_march(origin: vec3<f32>, direction: vec3<f32>) -> RmMarch {
    var out = RmMarch(false, 0.0, 0.0, 0u, 0.0);
    if (rm.flags & RAYMARCH_EMPTY) != 0u {
        return out;
    }
    let span = rm_bounds_ray(origin, direction);
    if span.z == 0.0 {
        return out;
    }
    let t0 = span.x;
    var t_max = rm.max_distance;
    if span.y >= 0.0 {
        t_max = min(span.y, rm.max_distance);
    }
    if !(t0 <= t_max) || rm.max_steps == 0u {
        return out;
    }
    let lipschitz = rm.lipschitz;
    var t = t0;
    var omega = rm.omega;
    var steps = 0u;
    var side = 0.0;
    var prev_t = t0;
    var prev_r = 0.0;
    var step = 0.0;
    loop {
        let d = scene_distance(origin + direction * t);
        steps += 1u;
        if steps == 1u {
            side = select(1.0, -1.0, d < 0.0);
        }
        let signed = side * d / lipschitz;
        let r = abs(signed);
        let relaxed = omega > 1.0 && steps > 1u;
        let fail = relaxed && (signed < 0.0 || r + prev_r < step);
        if fail {
            omega = 1.0;
            step = prev_r;
            t = prev_t + prev_r;
        } else {
            let threshold = max(rm.epsilon, t * rm.footprint);
            if r < threshold || d == 0.0 {
                return RmMarch(true, t, d, steps, threshold);
            }
            prev_t = t;
            prev_r = r;
            step = signed * omega;
            t += step;
            if !(t <= t_max) && omega > 1.0 {
                omega = 1.0;
                step = prev_r;
                t = prev_t + prev_r;
            }
        }
        if !(t <= t_max) || steps >= rm.max_steps {
            return out;
        }
    }
    return out;
}

// `normal`: the analytic gradient (`scene_gradient`) normalised where it is known, finite
// and non-zero, else `rm_normal_tetrahedral`.
fn rm_normal(p: vec3<f32>) -> vec3<f32> {
    let g = scene_gradient(p);
    if g.w != 0.0 {
        let n = rm_normalize_or_zero(g.xyz);
        let finite = all(abs(g.xyz) <= vec3<f32>(3.4028235e38f));
        if finite && any(n != vec3<f32>(0.0)) {
            return n;
        }
    }
    return rm_normal_tetrahedral(p);
}

// `normal_tetrahedral`: Σ k·d(p + h·k) over the tetrahedron's vertices, in the CPU's
// order, normalised. A loop, so that the distance has one call site here: drivers inline
// it at every call, and a noise-displaced scene's shader took four copies of its FBM.
fn rm_normal_tetrahedral(p: vec3<f32>) -> vec3<f32> {
    let h = rm.normal_step;
    var k = array<vec3<f32>, 4>(
        vec3<f32>(1.0, -1.0, -1.0),
        vec3<f32>(-1.0, -1.0, 1.0),
        vec3<f32>(-1.0, 1.0, -1.0),
        vec3<f32>(1.0, 1.0, 1.0),
    );
    var n = vec3<f32>(0.0);
    for (var i = 0u; i < 4u; i += 1u) {
        n += k[i] * scene_distance(p + k[i] * h);
    }
    return rm_normalize_or_zero(n);
}

// `soft_shadow` (Quilez's improved technique), clipped to the scene's bounds.
fn rm_soft_shadow(origin: vec3<f32>, direction: vec3<f32>, max_t_in: f32, to_infinity: bool) -> f32 {
    var max_t = rm.shadow_max_t;
    if !to_infinity {
        max_t = min(max_t_in, rm.shadow_max_t);
    }
    if (rm.flags & RAYMARCH_EMPTY) != 0u {
        return 1.0;
    }
    let span = rm_bounds_ray(origin, direction);
    if span.z == 0.0 {
        return 1.0;
    }
    if span.y >= 0.0 {
        max_t = min(max_t, span.y);
    }
    if !(rm.shadow_min_t < max_t) || rm.shadow_max_steps == 0u {
        return 1.0;
    }
    var t = rm.shadow_min_t;
    var ph = 1e20f;
    var res = 1.0;
    var steps = 0u;
    loop {
        steps += 1u;
        let h = scene_distance(origin + direction * t) / rm.lipschitz;
        if !(h >= rm.shadow_epsilon) {
            return 0.0;
        }
        let y = min(h * h / (2.0 * ph), h);
        let dd = sqrt(max(h * h - y * y, 0.0));
        let along = t - y;
        if along > 0.0 {
            res = min(res, rm.shadow_softness * dd / along);
        }
        ph = h;
        t += h;
        if t >= max_t || steps >= rm.shadow_max_steps {
            let c = clamp(res, 0.0, 1.0);
            return c * c * (3.0 - 2.0 * c);
        }
    }
    return 1.0;
}

// `ambient_occlusion`: the taps along the normal.
fn rm_ambient_occlusion(p: vec3<f32>, n: vec3<f32>) -> f32 {
    var occ = 0.0;
    var sca = 1.0;
    for (var i = 0u; i < rm.ao_taps; i += 1u) {
        let h = rm.ao_start + rm.ao_step * f32(i);
        occ += (h - scene_distance(p + n * h)) * sca;
        sca *= rm.ao_falloff;
    }
    return clamp(1.0 - rm.ao_strength * occ, 0.0, 1.0);
}

// `Light::incidence` at p: the unit direction to the light in .xyz (and the distance in .w,
// −1 for a directional light at infinity); the irradiance in `irr`.
fn rm_incidence(j: u32, p: vec3<f32>, irr: ptr<function, vec3<f32>>) -> vec4<f32> {
    let light = rm.lights[j];
    if light.kind == 0u {
        *irr = light.colour.xyz;
        return vec4<f32>(light.vector.xyz, -1.0);
    }
    let v = light.vector.xyz - p;
    let r2 = v.x * v.x + v.y * v.y + v.z * v.z;
    let r = sqrt(r2);
    var l = vec3<f32>(0.0);
    if r > 0.0 {
        l = v / r;
    }
    if r2 > 0.0 {
        *irr = light.colour.xyz * (light.intensity / r2);
    } else {
        *irr = vec3<f32>(0.0);
    }
    return vec4<f32>(l, r);
}

// `x.max(0).powf(e)` for e > 0, 0 at x ≤ 0 (WGSL's `pow` is undefined there).
fn rm_pow(x: f32, e: f32) -> f32 {
    if x <= 0.0 {
        return 0.0;
    }
    return pow(x, e);
}

// `Shading::reflect` for n·l > 0.
fn rm_reflect(irr: vec3<f32>, l: vec3<f32>, n: vec3<f32>, rd: vec3<f32>, albedo: vec3<f32>, shadow: f32) -> vec3<f32> {
    let ndl = rm_dot(n, l);
    if ndl <= 0.0 {
        return vec3<f32>(0.0);
    }
    let h = rm_normalize_or_zero(l - rd);
    let spec = rm.specular * rm_pow(rm_dot(n, h), rm.shininess);
    return (albedo * ndl + vec3<f32>(spec)) * irr * shadow;
}

// `ToneMapping::apply` on one channel after the operator.
fn rm_channel(x: f32) -> f32 {
    if x > 0.0 {
        return pow(min(x, 1.0), rm.inv_gamma);
    }
    return 0.0;
}

// `ToneMapping::to_rgba8`, packed with red in the low byte.
fn rm_to_rgba8(c_in: vec3<f32>) -> u32 {
    var c = c_in;
    if rm.tone == 1u {
        c = c * rm.exposure;
        c = c / (vec3<f32>(1.0) + max(c, vec3<f32>(0.0)));
    }
    let d = vec3<f32>(rm_channel(c.x), rm_channel(c.y), rm_channel(c.z)) * 255.0 + vec3<f32>(0.5);
    let r = u32(clamp(d.x, 0.0, 255.0));
    let g = u32(clamp(d.y, 0.0, 255.0));
    let b = u32(clamp(d.z, 0.0, 255.0));
    return r | (g << 8u) | (b << 16u) | (255u << 24u);
}

// The linear radiance of the ray through pixel (x, y): `shade_packet` and `shade_pixel` for
// one lane.
fn rm_radiance(x: u32, y: u32) -> vec3<f32> {
    // Camera::ray(x + ½, y + ½, width, height).
    let w = f32(rm.width);
    let h = f32(rm.height);
    let px = f32(x) + 0.5;
    let py = f32(y) + 0.5;
    let u = (2.0 * px / w - 1.0) * rm.tan_half * (w / h);
    let v = (1.0 - 2.0 * py / h) * rm.tan_half;
    let dv = rm.forward.xyz + rm.right.xyz * u + rm.up.xyz * v;
    let rd = dv * (1.0 / sqrt(dv.x * dv.x + dv.y * dv.y + dv.z * dv.z));
    let ro = rm.eye.xyz;
    let m = rm_march(ro, rd);
    if !m.hit {
        return rm.background.xyz;
    }
    let position = ro + rd * m.t;
    var c = vec3<f32>(0.0);
    if rm.colour_mode == 1u {
        // Hit::smooth_steps, then the palette.
        var f = 0.0;
        if m.threshold > 0.0 {
            f = clamp(abs(m.distance) / rm.lipschitz / m.threshold, 0.0, 1.0);
        }
        let s = rm.steps_scale * (f32(m.steps) - f);
        c = clamp(
            rm.palette_a.xyz + rm.palette_b.xyz * cos(6.2831855 * (rm.palette_c.xyz * s + rm.palette_d.xyz)),
            vec3<f32>(0.0),
            vec3<f32>(1.0),
        );
    } else {
        let n = rm_normal(position);
        // refine: onto the surface along the normal.
        let p = position - n * (m.distance / rm.lipschitz);
        if rm.colour_mode == 2u {
            c = vec3<f32>(0.5) + n * 0.5;
        } else {
            var ao = 1.0;
            if (rm.flags & RAYMARCH_AO) != 0u {
                ao = rm_ambient_occlusion(p, n);
            }
            let albedo = scene_surface(p).xyz;
            c = albedo * (rm.ambient * ao);
            for (var j = 0u; j < rm.light_count; j += 1u) {
                var irr = vec3<f32>(0.0);
                let inc = rm_incidence(j, p, &irr);
                let l = inc.xyz;
                if rm_dot(n, l) > 0.0 {
                    var sh = 1.0;
                    let lit = irr.x != 0.0 || irr.y != 0.0 || irr.z != 0.0;
                    if (rm.flags & RAYMARCH_SHADOWS) != 0u && lit {
                        sh = rm_soft_shadow(p, l, inc.w, inc.w < 0.0);
                    }
                    c += rm_reflect(irr, l, n, rd, albedo, sh);
                }
            }
        }
    }
    if (rm.flags & RAYMARCH_FOG) != 0u {
        let keep = exp(-rm.fog_density * m.t);
        c = rm.fog_colour.xyz + (c - rm.fog_colour.xyz) * keep;
    }
    return c;
}

@compute @workgroup_size(8, 8, 1)
fn raymarch_pixels(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= rm.width || id.y >= rm.row_count {
        return;
    }
    let y = rm.row_start + id.y;
    rm_pixels[id.x + rm.width * id.y] = rm_to_rgba8(rm_radiance(id.x, y));
}

// ---------------------------------------------------------------------------------------
// What the generated surface functions call (smooth.rs `smooth_min_weighted`, `mix`,
// `SmoothUnionN::surface`'s order).

// The weight of b in `smooth_min_weighted(a, b, k, Quadratic)` for k > 0.
fn rm_weight_quadratic(a: f32, b: f32, inv: f32, kw: f32, by_inverse: bool) -> f32 {
    let h = sdf_overlap(abs(a - b), inv, kw, by_inverse);
    let big = h * 0.5;
    return select(1.0 - big, big, a <= b);
}

// The weight of b for the cubic blend.
fn rm_weight_cubic(a: f32, b: f32, inv: f32, kw: f32, by_inverse: bool) -> f32 {
    let h = sdf_overlap(abs(a - b), inv, kw, by_inverse);
    let h2 = h * h;
    let big = h2 * 0.5;
    return select(1.0 - big, big, a <= b);
}

// The weight of b for the circular blend.
fn rm_weight_circular(a: f32, b: f32, inv: f32, kw: f32, by_inverse: bool) -> f32 {
    let h = sdf_overlap(abs(a - b), inv, kw, by_inverse);
    let root = sqrt(1.0 + h * (2.0 - h));
    let big = 0.5 * (1.0 - (1.0 - h) / root);
    return select(1.0 - big, big, a <= b);
}

// The weight of b for the exponential blend.
fn rm_weight_exponential(a: f32, b: f32, k: f32) -> f32 {
    let e = exp2(-(abs(a - b) / k));
    let sum = 1.0 + e;
    let big = e / sum;
    return select(1.0 - big, big, a <= b);
}

// fractal-core's CosinePalette::sample: clamp(a + b·cos(2π(c·t + d)), 0, 1) per channel
// (2π rounded to f32, as Rust's TAU).
fn rm_cosine_palette(t: f32, a: vec3<f32>, b: vec3<f32>, c: vec3<f32>, d: vec3<f32>) -> vec3<f32> {
    return clamp(a + b * cos(6.2831855 * (c * t + d)), vec3<f32>(0.0), vec3<f32>(1.0));
}

// smooth.rs `mix`: (1 − w)·a + w·b.
fn rm_mix(a: vec3<f32>, b: vec3<f32>, w: f32) -> vec3<f32> {
    return a * (1.0 - w) + b * w;
}

// Whether surface x sorts after y: distance (.w), then colour x, y, z, each in IEEE total
// order (`total_cmp`), as `SmoothUnionN::surface` sorts.
fn rm_surface_after(x: vec4<f32>, y: vec4<f32>) -> bool {
    if bitcast<u32>(x.w) != bitcast<u32>(y.w) {
        return sdf_after(x.w, y.w);
    }
    if bitcast<u32>(x.x) != bitcast<u32>(y.x) {
        return sdf_after(x.x, y.x);
    }
    if bitcast<u32>(x.y) != bitcast<u32>(y.y) {
        return sdf_after(x.y, y.y);
    }
    if bitcast<u32>(x.z) != bitcast<u32>(y.z) {
        return sdf_after(x.z, y.z);
    }
    return false;
}

// ---------------------------------------------------------------------------------------
// What the generated gradient functions call (each node's `Sdf::gradient`).

// glam's `normalize_or`: v · (1/|v|) where that reciprocal is finite and positive, else
// `fallback`.
fn rm_normalize_or(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let rcp = 1.0 / sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    if rcp > 0.0 && rcp <= 3.4028235e38f {
        return v * rcp;
    }
    return fallback;
}

fn rm_normalize_or2(v: vec2<f32>, fallback: vec2<f32>) -> vec2<f32> {
    let rcp = 1.0 / sqrt(v.x * v.x + v.y * v.y);
    if rcp > 0.0 && rcp <= 3.4028235e38f {
        return v * rcp;
    }
    return fallback;
}

// `f32::signum` (1 for +0, −1 for −0), per component.
fn rm_signum(v: vec3<f32>) -> vec3<f32> {
    let neg = (bitcast<vec3<u32>>(v) >> vec3<u32>(31u)) == vec3<u32>(1u);
    return select(vec3<f32>(1.0), vec3<f32>(-1.0), neg);
}

// boxes.rs `box_gradient`.
fn rm_box_gradient(half: vec3<f32>, p: vec3<f32>) -> vec4<f32> {
    let q = abs(p) - half;
    let s = rm_signum(p);
    var g: vec3<f32>;
    if max(q.x, max(q.y, q.z)) > 0.0 {
        g = rm_normalize_or(max(q, vec3<f32>(0.0)), vec3<f32>(0.0, 1.0, 0.0)) * s;
    } else if q.x >= q.y && q.x >= q.z {
        g = vec3<f32>(1.0, 0.0, 0.0) * s;
    } else if q.y >= q.z {
        g = vec3<f32>(0.0, 1.0, 0.0) * s;
    } else {
        g = vec3<f32>(0.0, 0.0, 1.0) * s;
    }
    return vec4<f32>(g, 1.0);
}

// `CappedCylinder::gradient`.
fn rm_capped_cylinder_gradient(p: vec3<f32>, radius: f32, half_height: f32) -> vec4<f32> {
    let xz = vec2<f32>(p.x, p.z);
    let radial = rm_normalize_or2(xz, vec2<f32>(1.0, 0.0));
    let d = vec2<f32>(sqrt(xz.x * xz.x + xz.y * xz.y) - radius, abs(p.y) - half_height);
    let sy = rm_signum(vec3<f32>(p.y)).x;
    var g: vec2<f32>;
    if max(d.x, d.y) > 0.0 {
        g = rm_normalize_or2(max(d, vec2<f32>(0.0)), vec2<f32>(1.0, 0.0));
    } else if d.x >= d.y {
        g = vec2<f32>(1.0, 0.0);
    } else {
        g = vec2<f32>(0.0, 1.0);
    }
    return vec4<f32>(g.x * radial.x, g.y * sy, g.x * radial.y, 1.0);
}

// `Torus::gradient`.
fn rm_torus_gradient(p: vec3<f32>, major: f32) -> vec4<f32> {
    let xz = vec2<f32>(p.x, p.z);
    let radial = rm_normalize_or2(xz, vec2<f32>(1.0, 0.0));
    let n = rm_normalize_or2(
        vec2<f32>(sqrt(xz.x * xz.x + xz.y * xz.y) - major, p.y),
        vec2<f32>(0.0, 1.0),
    );
    return vec4<f32>(n.x * radial.x, n.y, n.x * radial.y, 1.0);
}

// `Capsule::gradient` at pa = p − a: the offset to the core segment, normalised.
fn rm_capsule_gradient(pa: vec3<f32>, ba: vec3<f32>, inv: f32) -> vec4<f32> {
    let t = clamp((pa.x * ba.x + pa.y * ba.y + pa.z * ba.z) * inv, 0.0, 1.0);
    let v = pa - ba * t;
    return vec4<f32>(rm_normalize_or(v, vec3<f32>(0.0, 1.0, 0.0)), 1.0);
}

// csg.rs `chamfer_gradient`.
fn rm_chamfer_gradient(bevel: bool, first: bool, ga: vec4<f32>, gb: vec4<f32>) -> vec4<f32> {
    if bevel {
        if ga.w == 0.0 || gb.w == 0.0 {
            return vec4<f32>(0.0);
        }
        return vec4<f32>((ga.xyz + gb.xyz) * SDF_FRAC_1_SQRT_2, 1.0);
    }
    if first {
        return ga;
    }
    return gb;
}

// `inverse.transpose() * g` for the inverse rotation of rows r0, r1, r2.
fn rm_mul_transpose(g: vec3<f32>, r0: vec3<f32>, r1: vec3<f32>, r2: vec3<f32>) -> vec3<f32> {
    return r0 * g.x + r1 * g.y + r2 * g.z;
}

// `Elongate::gradient`, with the child's gradient at the shrunk point.
fn rm_elongate_gradient(p: vec3<f32>, h: vec3<f32>, child: vec4<f32>) -> vec4<f32> {
    let w = abs(p) - h;
    let m = max(w.x, max(w.y, w.z));
    if m < 0.0 {
        var i = 2u;
        if w.x >= w.y && w.x >= w.z {
            i = 0u;
        } else if w.y >= w.z {
            i = 1u;
        }
        var g = vec3<f32>(0.0);
        g[i] = select(1.0, -1.0, p[i] < 0.0);
        return vec4<f32>(g, 1.0);
    }
    if child.w == 0.0 {
        return vec4<f32>(0.0);
    }
    return vec4<f32>(select(child.xyz, vec3<f32>(0.0), w < vec3<f32>(0.0)), 1.0);
}
