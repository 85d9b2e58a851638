// Escape-time fractals: the WGSL twin of fractal-core's f32 path.
//
// Every orbit follows fractal-core's scalar reference loop (escape/reference.rs) and the
// families' step functions (escape/family.rs, multibrot.rs, newton.rs) in the same order of
// operations, so an orbit computed here differs from the CPU's only where the driver
// reassociates or contracts f32 arithmetic. The colourings follow fractal-core's color.rs.
//
// Two entry points share the parameters:
//   escape_samples  one invocation per sample: the raw escape record (binding 2);
//   colour_pixels   one invocation per pixel: its supersamples coloured and averaged as
//                   fractal-core's render_rgba does, packed RGBA8 (binding 4).

const FAMILY_MANDELBROT: u32 = 0u;
const FAMILY_BURNING_SHIP: u32 = 1u;
const FAMILY_TRICORN: u32 = 2u;
const FAMILY_MULTIBROT: u32 = 3u;
const FAMILY_NEWTON: u32 = 4u;

const FLAG_JULIA: u32 = 1u;
const FLAG_DERIVATIVE: u32 = 2u;
const FLAG_INTERIOR: u32 = 4u;
const FLAG_ROTATED: u32 = 8u;

const OUTCOME_ESCAPED: u32 = 0u;
const OUTCOME_BOUNDED: u32 = 1u;
// Newton's method: OUTCOME_CONVERGED + root index.
const OUTCOME_CONVERGED: u32 = 2u;

const VALID_SMOOTH: u32 = 1u;
const VALID_DISTANCE: u32 = 2u;

const MAX_ROOTS: u32 = 16u;
const MAX_STOPS: u32 = 32u;

struct EscapeParams {
    // The view: plane point of the centre as a sum of two f32, the rotation (cos, sin).
    center_hi: vec2<f32>,
    center_lo: vec2<f32>,
    rotation: vec2<f32>,
    // The Julia parameter c, and Newton's relaxation factor a.
    julia_c: vec2<f32>,
    relaxation: vec2<f32>,
    // Plane units per pixel.
    pixel_size: f32,
    // The squared escape radius (Newton: unused).
    r2: f32,
    // Multibrot: the power d, and d − 1 for the polar form.
    power: f32,
    power_minus_one: f32,
    // Image size in pixels, samples per pixel along each axis, iteration limit.
    width: u32,
    height: u32,
    supersample: u32,
    max_iterations: u32,
    family: u32,
    flags: u32,
    // Multibrot: the integer power computed by repeated multiplication, 0 for the polar form.
    exact_power: u32,
    root_count: u32,
    // The first row of this dispatch (sample rows for escape_samples, pixel rows for
    // colour_pixels) and the number of rows.
    row_start: u32,
    row_count: u32,
    // The radius and degree of the smooth count (degree 0: none), Newton's squared tolerance.
    bailout: f32,
    degree: f32,
    tolerance2: f32,
    // Plane units per sample: the distance scheme measures its lines in samples.
    sample_size: f32,
    // Always 0; `keep` reads it so the driver cannot fuse or reassociate the orbit's
    // arithmetic.
    zero: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    // Newton's roots in .xy.
    roots: array<vec4<f32>, 16>,
}

struct ColourParams {
    // 0 smooth, 1 distance, 2 Newton roots.
    scheme: u32,
    // 0 gradient, 1 cosine.
    palette: u32,
    stop_count: u32,
    _pad: u32,
    density: f32,
    offset: f32,
    // The distance scheme's line thickness, the Newton scheme's shading.
    thickness: f32,
    shading: f32,
    interior: vec4<f32>,
    // The cosine palette's a, b, c, d in .xyz.
    cosine: array<vec4<f32>, 4>,
    // Gradient stops: the colour in .xyz, the position in .w.
    stops: array<vec4<f32>, 32>,
}

// One sample's escape: fractal-core's Escape<f32> with its smooth count and distance
// estimate in plane units (valid when the VALID_* bits are set).
struct EscapeRecord {
    iterations: u32,
    outcome: u32,
    valid: u32,
    smooth_count: f32,
    distance: f32,
    _pad: u32,
    z: vec2<f32>,
    dz: vec2<f32>,
}

@group(0) @binding(0) var<uniform> params: EscapeParams;
// Plane coordinates of the sample columns (real parts), then of the sample rows (imaginary
// parts), computed on the CPU in f64 exactly as fractal-core does; unused for rotated views.
@group(0) @binding(1) var<storage, read> coords: array<f32>;
@group(0) @binding(2) var<storage, read_write> records: array<EscapeRecord>;
@group(0) @binding(3) var<uniform> colour: ColourParams;
@group(0) @binding(4) var<storage, read_write> pixels: array<u32>;

// `x`, through an xor with a uniform zero the compiler cannot see: a product passed through
// it is rounded on its own and cannot be fused into the sum it feeds (an FMA rounds once),
// and a sum passed through it cannot be regrouped with the next one. The CPU rounds every
// product and every sum in its order; WGSL cannot say NoContraction, so this does.
fn keep(x: f32) -> f32 {
    return bitcast<f32>(bitcast<u32>(x) ^ params.zero);
}

// |z|², as fractal-core's escape test rounds it.
fn norm_sqr(z: vec2<f32>) -> f32 {
    return keep(z.x * z.x) + keep(z.y * z.y);
}

// Complex multiplication as num-complex writes it.
fn cmul(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(
        keep(a.x * b.x) - keep(a.y * b.y),
        keep(a.x * b.y) + keep(a.y * b.x),
    );
}

// Complex division as num-complex writes it.
fn cdiv(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    let n = norm_sqr(b);
    return vec2<f32>(
        (keep(a.x * b.x) + keep(a.y * b.y)) / n,
        (keep(a.y * b.x) - keep(a.x * b.y)) / n,
    );
}

// `1 / b`: num-complex's division with a = 1, whose zero products drop out exactly.
fn cinv(b: vec2<f32>) -> vec2<f32> {
    let n = norm_sqr(b);
    return vec2<f32>(b.x / n, -b.y / n);
}

// f32::copysign(1.0, x), including the sign of −0.
fn sign_of(x: f32) -> f32 {
    return select(1.0, -1.0, (bitcast<u32>(x) >> 31u) == 1u);
}

fn is_finite(x: f32) -> bool {
    // False for NaN (every comparison with NaN is false) and for ±∞.
    return abs(x) <= 3.4028235e38;
}

struct Step {
    z: vec2<f32>,
    dz: vec2<f32>,
}

// `z² + c` and `2 z dz + dc` (fractal-core's quadratic_step).
fn quadratic_step(z: vec2<f32>, dz: vec2<f32>, c: vec2<f32>, dc: f32, derivative: bool) -> Step {
    var d = dz;
    if derivative {
        d = vec2<f32>(
            keep((keep(z.x * dz.x) - keep(z.y * dz.y)) * 2.0) + dc,
            (keep(z.x * dz.y) + keep(z.y * dz.x)) * 2.0,
        );
    }
    return Step(
        vec2<f32>(keep(keep(z.x * z.x) - keep(z.y * z.y)) + c.x, keep((z.x + z.x) * z.y) + c.y),
        d,
    );
}

// `z^d + c` and `d z^(d−1) dz + dc` (fractal-core's Multibrot step).
fn multibrot_step(z: vec2<f32>, dz: vec2<f32>, c: vec2<f32>, dc: f32, derivative: bool) -> Step {
    var w = z;
    if params.exact_power != 0u {
        for (var k = 2u; k < params.exact_power; k++) {
            w = cmul(w, z);
        }
    } else {
        let d1 = params.power_minus_one;
        let r = length(z);
        let theta = atan2(z.y, z.x);
        let m = pow(r, d1);
        let a = theta * d1;
        w = vec2<f32>(m * cos(a), m * sin(a));
    }
    let zd = cmul(w, z);
    var d = dz;
    if derivative {
        let g = cmul(w, dz);
        d = vec2<f32>(keep(g.x * params.power) + dc, g.y * params.power);
    }
    return Step(vec2<f32>(zd.x + c.x, zd.y + c.y), d);
}

fn family_step(z: vec2<f32>, dz: vec2<f32>, c: vec2<f32>, dc: f32, derivative: bool) -> Step {
    switch params.family {
        case FAMILY_BURNING_SHIP: {
            let w = abs(z);
            let dw = vec2<f32>(dz.x * sign_of(z.x), dz.y * sign_of(z.y));
            return quadratic_step(w, dw, c, dc, derivative);
        }
        case FAMILY_TRICORN: {
            return quadratic_step(vec2<f32>(z.x, -z.y), vec2<f32>(dz.x, -dz.y), c, dc, derivative);
        }
        case FAMILY_MULTIBROT: {
            return multibrot_step(z, dz, c, dc, derivative);
        }
        default: {
            return quadratic_step(z, dz, c, dc, derivative);
        }
    }
}

// fractal-core's in_main_cardioid_or_bulb (there in f64, here in f32).
fn in_main_cardioid_or_bulb(c: vec2<f32>) -> bool {
    let x = c.x - 0.25;
    let y2 = c.y * c.y;
    let q = x * x + y2;
    let cardioid = q * (q + x) <= 0.25 * y2;
    let bulb = (c.x + 1.0) * (c.x + 1.0) + y2 <= 0.0625;
    return cardioid || bulb;
}

struct Escape {
    iterations: u32,
    outcome: u32,
    z: vec2<f32>,
    dz: vec2<f32>,
}

// The plain reference loop: test |z_n|² > R², stop at the limit, else step. Cycle detection
// on the CPU changes no outcome or count, so it is not mirrored.
fn iterate_orbit(point: vec2<f32>) -> Escape {
    let julia = (params.flags & FLAG_JULIA) != 0u;
    let derivative = (params.flags & FLAG_DERIVATIVE) != 0u;
    let max = params.max_iterations;
    if !julia && (params.flags & FLAG_INTERIOR) != 0u && in_main_cardioid_or_bulb(point) {
        return Escape(max, OUTCOME_BOUNDED, vec2<f32>(0.0), vec2<f32>(0.0));
    }
    var z = point;
    var dz = vec2<f32>(1.0, 0.0);
    var c = point;
    var dc = 1.0;
    var n = 1u;
    if julia {
        c = params.julia_c;
        dc = 0.0;
        n = 0u;
    }
    loop {
        if !(norm_sqr(z) <= params.r2) {
            return Escape(n, OUTCOME_ESCAPED, z, dz);
        }
        if n >= max {
            return Escape(max, OUTCOME_BOUNDED, z, dz);
        }
        let s = family_step(z, dz, c, dc, derivative);
        z = s.z;
        dz = s.dz;
        n += 1u;
    }
    // Unreachable: the loop returns.
    return Escape(max, OUTCOME_BOUNDED, z, dz);
}

// Newton's method z ↦ z − a / Σ 1/(z − r_k), dz ↦ dz (1 − a S₂ / S₁²) (fractal-core's
// newton.rs).
fn iterate_newton(point: vec2<f32>) -> Escape {
    let max = params.max_iterations;
    let count = min(params.root_count, MAX_ROOTS);
    let a = params.relaxation;
    var z = point;
    var dz = vec2<f32>(1.0, 0.0);
    for (var n = 0u; n <= max; n++) {
        for (var k = 0u; k < count; k++) {
            let d = z - params.roots[k].xy;
            if norm_sqr(d) < params.tolerance2 {
                return Escape(n, OUTCOME_CONVERGED + k, z, dz);
            }
        }
        if n == max || !(is_finite(z.x) && is_finite(z.y)) {
            break;
        }
        var s1 = vec2<f32>(0.0);
        var s2 = vec2<f32>(0.0);
        for (var k = 0u; k < count; k++) {
            let inv = cinv(z - params.roots[k].xy);
            s1 = s1 + inv;
            s2 = s2 + cmul(inv, inv);
        }
        z = z - cdiv(a, s1);
        let t = cdiv(cmul(a, s2), cmul(s1, s1));
        dz = cmul(dz, vec2<f32>(1.0 - t.x, 0.0 - t.y));
    }
    return Escape(max, OUTCOME_BOUNDED, z, dz);
}

fn iterate(point: vec2<f32>) -> Escape {
    if params.family == FAMILY_NEWTON {
        return iterate_newton(point);
    }
    return iterate_orbit(point);
}

// The plane point at the centre of sample (sx, sy) (fractal-core's Viewport::sample_point).
fn sample_point(sx: u32, sy: u32) -> vec2<f32> {
    if (params.flags & FLAG_ROTATED) == 0u {
        let columns = params.width * params.supersample;
        return vec2<f32>(coords[sx], coords[columns + sy]);
    }
    let n = f32(params.supersample);
    let u = ((f32(sx) + 0.5) / n - 0.5 * f32(params.width)) * params.pixel_size;
    let v = (0.5 * f32(params.height) - (f32(sy) + 0.5) / n) * params.pixel_size;
    let cs = params.rotation;
    let offset = vec2<f32>(u * cs.x - v * cs.y, u * cs.y + v * cs.x);
    return params.center_hi + (params.center_lo + offset);
}

fn escape_record(e: Escape) -> EscapeRecord {
    var r = EscapeRecord(e.iterations, e.outcome, 0u, 0.0, 0.0, 0u, e.z, e.dz);
    if e.outcome != OUTCOME_ESCAPED {
        return r;
    }
    // Escape::smooth_iterations: n + 1 − log_d(ln|z| / ln R).
    if params.degree > 1.0 && params.bailout > 1.0 {
        let ratio = log(length(e.z)) / log(params.bailout);
        let value = f32(e.iterations) + 1.0 - log(ratio) / log(params.degree);
        if is_finite(value) {
            r.valid |= VALID_SMOOTH;
            r.smooth_count = value;
        }
    }
    // Escape::distance_estimate: 2 |z| ln|z| / |z'|, in plane units.
    let m = length(e.z);
    let de = 2.0 * m * log(m) / length(e.dz);
    if is_finite(de) && de >= 0.0 {
        r.valid |= VALID_DISTANCE;
        r.distance = de;
    }
    return r;
}

@compute @workgroup_size(8, 8, 1)
fn escape_samples(@builtin(global_invocation_id) id: vec3<u32>) {
    let columns = params.width * params.supersample;
    if id.x >= columns || id.y >= params.row_count {
        return;
    }
    let sy = params.row_start + id.y;
    let e = iterate(sample_point(id.x, sy));
    records[id.y * columns + id.x] = escape_record(e);
}

// x.rem_euclid(1.0) for f32: x − trunc(x) is exact, as Rust's `%` is.
fn rem1(x: f32) -> f32 {
    let r = x - trunc(x);
    return select(r, r + 1.0, r < 0.0);
}

fn gradient(t_in: f32) -> vec3<f32> {
    let t = clamp(t_in, 0.0, 1.0);
    let count = clamp(colour.stop_count, 1u, MAX_STOPS);
    let first = colour.stops[0];
    if t <= first.w {
        return first.xyz;
    }
    for (var k = 1u; k < count; k++) {
        let a = colour.stops[k - 1u];
        let b = colour.stops[k];
        if t <= b.w {
            let span = b.w - a.w;
            var f = 1.0;
            if span > 0.0 {
                f = (t - a.w) / span;
            }
            return a.xyz + (b.xyz - a.xyz) * f;
        }
    }
    return colour.stops[count - 1u].xyz;
}

fn cosine(t: f32) -> vec3<f32> {
    let a = colour.cosine[0].xyz;
    let b = colour.cosine[1].xyz;
    let c = colour.cosine[2].xyz;
    let d = colour.cosine[3].xyz;
    return clamp(a + b * cos(6.2831855 * (c * t + d)), vec3<f32>(0.0), vec3<f32>(1.0));
}

fn palette(t: f32) -> vec3<f32> {
    if colour.palette == 1u {
        return cosine(t);
    }
    return gradient(t);
}

// fractal-core's hsv: hue in turns, saturation and value in [0, 1].
fn hsv(hue: f32, saturation: f32, value: f32) -> vec3<f32> {
    let h = rem1(hue) * 6.0;
    let c = value * saturation;
    // h % 2 is exact for 0 ≤ h < 6, as Rust's is.
    let x = c * (1.0 - abs((h - 2.0 * trunc(h * 0.5)) - 1.0));
    var rgb: vec3<f32>;
    switch u32(h) {
        case 0u: { rgb = vec3<f32>(c, x, 0.0); }
        case 1u: { rgb = vec3<f32>(x, c, 0.0); }
        case 2u: { rgb = vec3<f32>(0.0, c, x); }
        case 3u: { rgb = vec3<f32>(0.0, x, c); }
        case 4u: { rgb = vec3<f32>(x, 0.0, c); }
        default: { rgb = vec3<f32>(c, 0.0, x); }
    }
    let m = value - c;
    return rgb + vec3<f32>(m);
}

fn band(r: EscapeRecord) -> vec3<f32> {
    var mu = f32(r.iterations);
    if (r.valid & VALID_SMOOTH) != 0u {
        mu = r.smooth_count;
    }
    return palette(rem1(colour.offset + colour.density * mu));
}

// fractal-core's Colouring::colour.
fn colour_of(r: EscapeRecord) -> vec3<f32> {
    if r.outcome == OUTCOME_BOUNDED {
        return colour.interior.xyz;
    }
    if r.outcome >= OUTCOME_CONVERGED {
        if colour.scheme != 2u {
            return colour.interior.xyz;
        }
        let k = f32(r.outcome - OUTCOME_CONVERGED);
        let hue = rem1(colour.offset + k * 0.618034);
        let value = exp(-max(colour.shading, 0.0) * f32(r.iterations));
        return hsv(hue, 0.75, 0.25 + 0.75 * value);
    }
    let base = band(r);
    if colour.scheme != 1u {
        return base;
    }
    var shade = 1.0;
    if (r.valid & VALID_DISTANCE) != 0u {
        let pixels = r.distance / params.sample_size;
        shade = pow(clamp(pixels / max(colour.thickness, 1e-6), 0.0, 1.0), 0.25);
    }
    return base * shade;
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        return c / 12.92;
    }
    return pow((c + 0.055) / 1.055, 2.4);
}

fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.0031308 {
        return c * 12.92;
    }
    return 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

fn quantise(v: f32) -> u32 {
    return u32(clamp(v, 0.0, 1.0) * 255.0 + 0.5);
}

@compute @workgroup_size(8, 8, 1)
fn colour_pixels(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.row_count {
        return;
    }
    let y = params.row_start + id.y;
    let n = params.supersample;
    var c = vec3<f32>(0.0);
    if n == 1u {
        c = colour_of(escape_record(iterate(sample_point(id.x, y))));
    } else {
        var acc = vec3<f32>(0.0);
        for (var sub = 0u; sub < n; sub++) {
            for (var sx = 0u; sx < n; sx++) {
                let s = colour_of(escape_record(iterate(sample_point(id.x * n + sx, y * n + sub))));
                acc += vec3<f32>(srgb_to_linear(s.x), srgb_to_linear(s.y), srgb_to_linear(s.z));
            }
        }
        let inv = 1.0 / f32(n * n);
        c = vec3<f32>(linear_to_srgb(acc.x * inv), linear_to_srgb(acc.y * inv), linear_to_srgb(acc.z * inv));
    }
    let rgba = quantise(c.x) | (quantise(c.y) << 8u) | (quantise(c.z) << 16u) | (255u << 24u);
    pixels[id.y * params.width + id.x] = rgba;
}
