// Distance-estimated 3D fractals: the WGSL twin of fractal-core's fractal3d module (f32).
//
// Each estimator follows its Rust `Prepared::eval`/`orbit` operation for operation:
// QuaternionJulia (fractal3d/julia.rs), Mandelbulb (mandelbulb.rs), Mandelbox
// (mandelbox.rs) and Kifs (kifs.rs), with the helpers level_weight, escaped_exit and
// sphere_fallback of fractal3d.rs. The constants are the Rust ones rounded to f32 on the host.
//
// Entry point: fractal3d_grid, one invocation per grid point of the z-slices
// [z_start, z_start + z_count), writing f32 distances (binding 1) in x-fastest order, at the
// coordinates of binding 2.

// ---- Mandelbulb math (begin) ------------------------------------------------------------
// f32 functions for the Mandelbulb, in place of WGSL's pow, atan2, acos, sin, cos and log,
// which the WGSL specification allows to be off by up to 4096 ulp or 2⁻¹¹ absolute. These
// follow libm's f32 results (what fractal-core's f32 path calls) to within 2 ulp (pow, acos
// and ln within 1; measured on lavapipe by tests/mandelbulb_math.rs). They use only +, −, ×,
// ÷, sqrt, round, bit casts and ldexp.
// Methods: Cephes's single-precision asinf/acosf and atanf (S. L. Moshier) for acos and atan2;
// Cody–Waite reduction by π/2 and Cephes's sinf/cosf polynomials for sin/cos (as
// sdf.wgsl's sdf_sin_cos); ln by s = (m − 1)/(m + 1), ln m = 2 atanh s, carried in two f32
// (Dekker's exact product, with the split made by clearing low bits so that no compiler
// rewrite can undo it); pow as 2^(y log₂ x) with y log₂ x kept in two f32 parts and its
// integer part taken out exactly before a degree-8 Taylor polynomial of 2^f on |f| ≤ ½.

const F3M_PIO2_HI: f32 = 1.5707964f; // π/2 rounded; F3M_PIO2_LO is π/2 − F3M_PIO2_HI.
const F3M_PIO2_LO: f32 = -4.371139e-8f;
const F3M_PIO4_HI: f32 = 0.7853982f;
const F3M_PIO4_LO: f32 = -2.1855694e-8f;
const F3M_PI_HI: f32 = 3.1415927f;
const F3M_PI_LO: f32 = -8.742278e-8f;
// Cody–Waite: π/2 = A + B + C, n·A and n·B exact for |n| < 2¹³.
const F3M_FRAC_2_PI: f32 = 0.63661975f;
const F3M_PIO2_A: f32 = 1.5703125f;
const F3M_PIO2_B: f32 = 0.0004837513f;
const F3M_PIO2_C: f32 = 7.54979e-8f;
// ln 2 = LN2_HI + LN2_LO with LN2_HI short (e·LN2_HI exact for |e| < 2⁹); 1/ln 2 in two parts.
const F3M_LN2_HI: f32 = 0.693145751953125f;
const F3M_LN2_LO: f32 = 1.4286067653e-6f;
const F3M_INV_LN2_HI: f32 = 1.4426950f;
const F3M_INV_LN2_LO: f32 = 1.925963e-8f;

// v, as a value the shader compiler cannot see through (it never equals the one NaN
// pattern tested): without it, compilers that treat WGSL's arithmetic as reassociable (Mesa's
// NIR does, for SPIR-V without NoContraction) rewrite (a + b) − a to b and fold constants
// split in two parts back into one, undoing the error-free transformations below.
fn f3m_opaque(v: f32, x: f32) -> f32 {
    return select(v, 0.0, bitcast<u32>(x) == 0x7fffffffu);
}

// a = hi + lo with hi the leading 12 significant bits (a finite).
fn f3m_split(a: f32) -> vec2<f32> {
    let hi = bitcast<f32>(bitcast<u32>(a) & 0xfffff000u);
    return vec2<f32>(hi, a - hi);
}

// Dekker's exact product: a·b = p + e with p = fl(a·b).
fn f3m_two_prod(a: f32, b: f32) -> vec2<f32> {
    let p = a * b;
    let x = f3m_split(a);
    let y = f3m_split(b);
    let e = ((x.x * y.x - p) + x.x * y.y + x.y * y.x) + x.y * y.y;
    return vec2<f32>(p, e);
}

// For finite x > 0: (e, m) with x = 2^e m, m in [√½, √2).
fn f3m_frexp(x: f32) -> vec2<f32> {
    var v = x;
    var e = 0;
    if v < 1.1754944e-38f {
        v = v * 16777216.0; // 2²⁴: subnormals
        e = -24;
    }
    let bits = bitcast<u32>(v);
    e += i32((bits >> 23u) & 0xffu) - 127;
    var m = bitcast<f32>((bits & 0x007fffffu) | 0x3f800000u);
    if m > 1.4142135f {
        m = m * 0.5;
        e += 1;
    }
    return vec2<f32>(f32(e), m);
}

// ln m for m in [√½, √2) as hi + lo (about 2⁻³⁰ relative).
fn f3m_ln_mantissa(m: f32) -> vec2<f32> {
    let f = m - 1.0; // exact
    let d = 2.0 + f;
    let s = f / d;
    // s_lo = (f − s·(2 + f)) / (2 + f), with f − 2s exact (Sterbenz) and s·f exact.
    let sf = f3m_two_prod(s, f);
    let s_lo = (((f - 2.0 * s) - sf.x) - sf.y) / d;
    let z = s * s;
    // 2 atanh s − 2s = s³ (2/3 + 2/5 s² + … + 2/13 s¹⁰), |s| ≤ 0.1716.
    let t = z * s * (0.6666667f + z * (0.4f + z * (0.2857143f + z * (0.22222222f
        + z * (0.18181819f + z * 0.15384616f)))));
    return vec2<f32>(2.0 * s, 2.0 * s_lo + t);
}

// ln x (f32 ln).
fn f3m_ln(x: f32) -> f32 {
    if !(x > 0.0) || x > 3.4028235e38f {
        return log(x); // 0, negative, infinite, NaN: exactly specified cases
    }
    let em = f3m_frexp(x);
    let l = f3m_ln_mantissa(em.y);
    // e ln 2 + 2s with its rounding error kept (Dekker's fast two-sum, |e ln 2| ≥ |2s|
    // when e ≠ 0).
    let a = em.x * F3M_LN2_HI;
    let sum = a + l.x;
    let err = select(l.x - (sum - f3m_opaque(a, x)), 0.0, em.x == 0.0);
    return sum + (err + (em.x * f3m_opaque(F3M_LN2_LO, x) + l.y));
}

// 2^f for |f| ≤ ½ + 2⁻²⁰: Taylor to degree 8 (truncation under 2⁻³⁰).
fn f3m_exp2_reduced(f: f32) -> f32 {
    let p = 0.6931472f + f * (0.2402265f + f * (0.05550411f + f * (0.009618129f
        + f * (0.0013333558f + f * (1.5403530e-4f + f * (1.5252734e-5f + f * 1.3215487e-6f))))));
    return 1.0 + f * p;
}

// x^y for x ≥ 0 and finite y > 0 (what the Mandelbulb needs: r^(n−1)).
fn f3m_pow(x: f32, y: f32) -> f32 {
    if !(x > 0.0) || x > 3.4028235e38f {
        return select(x + y, 0.0, x == 0.0);
    }
    let em = f3m_frexp(x);
    let l = f3m_ln_mantissa(em.y);
    // log₂ m = H + L.
    let hl = f3m_two_prod(l.x, F3M_INV_LN2_HI);
    let big_h = hl.x;
    let big_l = hl.y + l.x * f3m_opaque(F3M_INV_LN2_LO, x) + l.y * F3M_INV_LN2_HI;
    // y log₂ x = y e + y (H + L), with y e = A + B exact (y split in 12-bit halves).
    let ys = f3m_split(y);
    let a = ys.x * em.x;
    let b = ys.y * em.x;
    let ph = f3m_two_prod(y, big_h);
    let ka = round(a);
    let kp = round(ph.x);
    // Exact fractions, then the small terms.
    let s = ((a - ka) + (ph.x - kp)) + (b + (ph.y + y * big_l));
    let ks = round(s);
    let frac = s - ks;
    let k = ka + kp + ks;
    if k > 128.0 {
        return x * 3.4028235e38f * 3.4028235e38f; // +∞ (x > 1 here), made at run time
    }
    if k < -151.0 {
        return 0.0;
    }
    let r = f3m_exp2_reduced(frac);
    let k1 = i32(k) / 2;
    return ldexp(ldexp(r, k1), i32(k) - k1);
}

// (sin x, cos x): Cody–Waite reduction by π/2 to [−π/4, π/4], Cephes's sinf/cosf
// polynomials (for |x| < 2¹³·π/2).
fn f3m_sin_cos(x: f32) -> vec2<f32> {
    let n = round(x * F3M_FRAC_2_PI);
    let r = ((x - n * F3M_PIO2_A) - n * f3m_opaque(F3M_PIO2_B, x)) - n * f3m_opaque(F3M_PIO2_C, x);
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

// Cephes asinf's correction: asin(a) − a for |a| ≤ ½.
fn f3m_asin_tail(a: f32) -> f32 {
    let z = a * a;
    return ((((4.2163199048e-2f * z + 2.4181311049e-2f) * z + 4.5470025998e-2f) * z
        + 7.4953002686e-2f) * z + 1.6666752422e-1f) * z * a;
}

// acos x for x in [−1, 1] (Cephes acosf; π/2 and π in two parts).
fn f3m_acos(x: f32) -> f32 {
    if x > 0.5 {
        let s = sqrt(0.5 * (1.0 - x));
        return 2.0 * (s + f3m_asin_tail(s));
    }
    if x < -0.5 {
        let s = sqrt(0.5 * (1.0 + x));
        return 2.0 * (F3M_PIO2_HI - ((s + f3m_asin_tail(s)) - f3m_opaque(F3M_PIO2_LO, x)));
    }
    return F3M_PIO2_HI - (x - (f3m_opaque(F3M_PIO2_LO, x) - f3m_asin_tail(x)));
}

// atan a for a in [0, 1] (Cephes atanf, reduced around tan(π/8)).
fn f3m_atan_unit(a: f32) -> f32 {
    var t = a;
    var base = 0.0;
    var base_lo = 0.0;
    if a > 0.41421357f {
        t = (a - 1.0) / (a + 1.0);
        base = F3M_PIO4_HI;
        base_lo = f3m_opaque(F3M_PIO4_LO, a);
    }
    let z = t * t;
    let tail = (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z
        - 3.33329491539e-1f) * z * t;
    return base + (t + (tail + base_lo));
}

// atan2(y, x) with libm's quadrants and signed zeros (finite arguments).
fn f3m_atan2(y: f32, x: f32) -> f32 {
    let ax = abs(x);
    let ay = abs(y);
    let hi = max(ax, ay);
    let lo = min(ax, ay);
    var t = 0.0;
    if hi > 0.0 {
        t = f3m_atan_unit(lo / hi);
    }
    if ay > ax {
        t = F3M_PIO2_HI - (t - f3m_opaque(F3M_PIO2_LO, x));
    }
    if (bitcast<u32>(x) >> 31u) != 0u {
        t = F3M_PI_HI - (t - f3m_opaque(F3M_PI_LO, x));
    }
    return select(t, -t, (bitcast<u32>(y) >> 31u) != 0u);
}
// ---- Mandelbulb math (end) --------------------------------------------------------------

const KIND_QUATERNION_JULIA: u32 = 0u;
const KIND_MANDELBULB: u32 = 1u;
const KIND_MANDELBOX: u32 = 2u;
const KIND_KIFS: u32 = 3u;

const FLAG_CUBE: u32 = 1u;
const FLAG_STRICT: u32 = 2u;
const FLAG_ROTATE: u32 = 4u;

const SHAPE_SPHERE: u32 = 0u;
const SHAPE_CUBE: u32 = 1u;
const SHAPE_TETRAHEDRON: u32 = 2u;

struct Fractal3dParams {
    kind: u32,
    iterations: u32,
    flags: u32,
    plane_count: u32,
    // Quaternion Julia: c = (r, i, j, k).
    c: vec4<f32>,
    // Kifs: the shift (s − 1) c subtracted after scaling, in .xyz.
    shift: vec4<f32>,
    // The escape-time estimators: R², the early-out radius squared, the bounding radius ρ.
    r2: f32,
    early2: f32,
    rho: f32,
    // The level term's factor: ln R² (Julia), ln R (Mandelbulb), R (Mandelbox).
    level: f32,
    // ln d (Julia), ln n (Mandelbulb), ln |s| (Mandelbox).
    ln_degree: f32,
    // n (Mandelbulb) or s (Mandelbox).
    power: f32,
    // n − 1 (Mandelbulb) or |s| (Mandelbox).
    power_minus_one: f32,
    // The Julia set's 4D slice w.
    slice: f32,
    // Mandelbox: fold limit, r_min², r_fix², r_fix² / r_min², the negative-scale safety.
    limit: f32,
    min2: f32,
    fix2: f32,
    k_min: f32,
    safety: f32,
    // Kifs: scale, attractor radius, bail radius squared, base shape and its size.
    scale: f32,
    attractor: f32,
    bail2: f32,
    shape: u32,
    shape_size: f32,
    _pad0: u32,
    _pad1: u32,
    // Kifs: the rotation's rows in .xyz.
    rows: array<vec4<f32>, 3>,
    // Kifs: per plane the normal in .xyz and 2 / |n|² in .w.
    planes: array<vec4<f32>, 16>,
    // Kifs: per plane d |n|, four to a vector.
    offsets: array<vec4<f32>, 4>,
    // The grid: points per axis, the slices of this dispatch.
    nx: u32,
    ny: u32,
    nz: u32,
    z_start: u32,
    z_count: u32,
    _pad2: u32,
    _pad3: u32,
    _pad4: u32,
}

@group(0) @binding(0) var<uniform> fractal: Fractal3dParams;
@group(0) @binding(1) var<storage, read_write> distances: array<f32>;
// The grid's coordinates: nx x values, then ny y values, then nz z values (computed on the
// host in f64 and rounded, so the kernel and the CPU evaluate the same points).
@group(0) @binding(2) var<storage, read> coords: array<f32>;

fn is_finite3(x: f32) -> bool {
    return abs(x) <= 3.4028235e38;
}

// fractal3d.rs level_weight: exp((n − N) ln d).
fn level_weight(n: u32, max: u32, ln_degree: f32) -> f32 {
    let k = f32(n) - f32(max);
    return exp(k * ln_degree);
}

// fractal-core's Estimate: the distance, the iteration count and the orbit trap (the
// smallest |z| over the iterates tested). fractal_distance keeps the distance only.
struct FractalEstimate {
    distance: f32,
    iterations: u32,
    trap: f32,
}

// The early out of the escape-time estimators: |p| − ρ, no iteration, the trap |p|.
fn early_exit(m0: f32) -> FractalEstimate {
    let r = sqrt(m0);
    return FractalEstimate(r - fractal.rho, 0u, r);
}

// fractal3d.rs escaped_exit; trap2 is the squared orbit trap.
fn escaped_exit(de: f32, r0: f32, rho: f32, iterations: u32, trap2: f32) -> FractalEstimate {
    let far = r0 - rho;
    var distance = max(r0 - rho, 0.0);
    if de >= 0.0 && is_finite3(de) {
        distance = select(far, de, de > far);
    }
    return FractalEstimate(distance, iterations, sqrt(trap2));
}

// fractal3d.rs bounded_exit: inside, distance 0.
fn bounded_exit(iterations: u32, trap2: f32) -> FractalEstimate {
    return FractalEstimate(0.0, iterations, sqrt(trap2));
}

// Quaternion helpers in fractal-core's operation order (quaternion.rs).
fn q_norm_sqr(q: vec4<f32>) -> f32 {
    return q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
}

fn q_square(q: vec4<f32>) -> vec4<f32> {
    let two_r = q.x + q.x;
    return vec4<f32>(q.x * q.x - q.y * q.y - q.z * q.z - q.w * q.w, two_r * q.y, two_r * q.z, two_r * q.w);
}

// The Hamilton product p q.
fn q_mul(p: vec4<f32>, q: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(
        p.x * q.x - p.y * q.y - p.z * q.z - p.w * q.w,
        p.x * q.y + p.y * q.x + p.z * q.w - p.w * q.z,
        p.x * q.z + p.z * q.x - p.y * q.w + p.w * q.y,
        p.x * q.w + p.w * q.x + p.y * q.z - p.z * q.y,
    );
}

fn q_add(p: vec4<f32>, q: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(p.x + q.x, p.y + q.y, p.z + q.z, p.w + q.w);
}

// fractal3d/julia.rs Prepared::orbit.
fn quaternion_julia(p: vec3<f32>) -> FractalEstimate {
    var q = vec4<f32>(p.x, p.y, p.z, fractal.slice);
    let m0 = q_norm_sqr(q);
    if !(m0 <= fractal.early2) {
        return early_exit(m0);
    }
    let cube = (fractal.flags & FLAG_CUBE) != 0u;
    var dr2 = 1.0;
    var trap = m0;
    var n = 0u;
    loop {
        let m2 = q_norm_sqr(q);
        trap = select(trap, m2, m2 < trap);
        if !(m2 <= fractal.r2) {
            let level = fractal.level * level_weight(n, fractal.iterations, fractal.ln_degree);
            let de = 0.25 * (log(m2) - level) * sqrt(m2 / dr2);
            return escaped_exit(de, sqrt(m0), fractal.rho, n, trap);
        }
        if n >= fractal.iterations {
            return bounded_exit(n, trap);
        }
        if cube {
            dr2 = dr2 * (9.0 * m2 * m2);
            q = q_add(q_mul(q_square(q), q), fractal.c);
        } else {
            dr2 = dr2 * (4.0 * m2);
            q = q_add(q_square(q), fractal.c);
        }
        n += 1u;
    }
    return bounded_exit(n, trap);
}

// fractal3d/mandelbulb.rs Prepared::orbit.
fn mandelbulb(p: vec3<f32>) -> FractalEstimate {
    let m0 = p.x * p.x + p.y * p.y + p.z * p.z;
    if !(m0 <= fractal.early2) {
        return early_exit(m0);
    }
    let strict = (fractal.flags & FLAG_STRICT) != 0u;
    let n_pow = fractal.power;
    var z = p;
    var dr = 1.0;
    var trap = m0;
    var k = 0u;
    loop {
        let r2 = z.x * z.x + z.y * z.y + z.z * z.z;
        trap = select(trap, r2, r2 < trap);
        if !(r2 <= fractal.r2) {
            let r = sqrt(r2);
            let level = fractal.level * level_weight(k, fractal.iterations, fractal.ln_degree);
            let de = 0.5 * (f3m_ln(r) - level) * r / dr;
            return escaped_exit(de, sqrt(m0), fractal.rho, k, trap);
        }
        if k >= fractal.iterations {
            return bounded_exit(k, trap);
        }
        let r = sqrt(r2);
        var cos_theta = 1.0;
        if r > 0.0 {
            cos_theta = min(max(z.z / r, -1.0), 1.0);
        }
        let theta = f3m_acos(cos_theta) * n_pow;
        let phi = f3m_atan2(z.y, z.x) * n_pow;
        let rn1 = f3m_pow(r, fractal.power_minus_one);
        let zr = rn1 * r;
        let sct = f3m_sin_cos(theta);
        let st = sct.x;
        let ct = sct.y;
        if strict {
            let axis = sqrt(z.x * z.x + z.y * z.y);
            var stretch = n_pow;
            if axis > 0.0 {
                let f = abs(st) * r / axis;
                stretch = select(1.0, f, f > 1.0);
            }
            dr = rn1 * n_pow * stretch * dr + 1.0;
        } else {
            dr = rn1 * n_pow * dr + 1.0;
        }
        let scp = f3m_sin_cos(phi);
        let sp = scp.x;
        let cp = scp.y;
        z = vec3<f32>(zr * st * cp + p.x, zr * st * sp + p.y, zr * ct + p.z);
        k += 1u;
    }
    return bounded_exit(k, trap);
}

// Rust's f32::max and min ignore a NaN operand; the fold's inputs are finite here.
fn clamp_fold(c: f32, lo: f32, hi: f32) -> f32 {
    return min(max(c, lo), hi) * 2.0 - c;
}

// fractal3d/mandelbox.rs Prepared::eval.
fn mandelbox(p: vec3<f32>) -> FractalEstimate {
    let m0 = p.x * p.x + p.y * p.y + p.z * p.z;
    if !(m0 <= fractal.early2) {
        return early_exit(m0);
    }
    let lo = -fractal.limit;
    let hi = fractal.limit;
    var z = p;
    var dr = 1.0;
    var trap = m0;
    var k = 0u;
    loop {
        let r2 = z.x * z.x + z.y * z.y + z.z * z.z;
        trap = select(trap, r2, r2 < trap);
        if !(r2 <= fractal.r2) {
            let r = sqrt(r2);
            let level = fractal.level * level_weight(k, fractal.iterations, fractal.ln_degree);
            let de = (r - level) / abs(dr) * fractal.safety;
            return escaped_exit(de, sqrt(m0), fractal.rho, k, trap);
        }
        if k >= fractal.iterations {
            return bounded_exit(k, trap);
        }
        z = vec3<f32>(clamp_fold(z.x, lo, hi), clamp_fold(z.y, lo, hi), clamp_fold(z.z, lo, hi));
        let t = z.x * z.x + z.y * z.y + z.z * z.z;
        if t < fractal.min2 {
            z = vec3<f32>(z.x * fractal.k_min, z.y * fractal.k_min, z.z * fractal.k_min);
            dr = dr * fractal.k_min;
        } else if t < fractal.fix2 {
            let f = fractal.fix2 / t;
            z = vec3<f32>(z.x * f, z.y * f, z.z * f);
            dr = dr * f;
        }
        z = vec3<f32>(z.x * fractal.power + p.x, z.y * fractal.power + p.y, z.z * fractal.power + p.z);
        dr = dr * fractal.power_minus_one + 1.0;
        k += 1u;
    }
    return bounded_exit(k, trap);
}

fn dot3(a: vec3<f32>, b: vec3<f32>) -> f32 {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

// fractal3d/kifs.rs Shape::distance.
fn kifs_shape(z: vec3<f32>) -> f32 {
    let h = fractal.shape_size;
    switch fractal.shape {
        case SHAPE_SPHERE: {
            return sqrt(z.x * z.x + z.y * z.y + z.z * z.z) - h;
        }
        case SHAPE_CUBE: {
            let q = vec3<f32>(abs(z.x) - h, abs(z.y) - h, abs(z.z) - h);
            let o = vec3<f32>(max(q.x, 0.0), max(q.y, 0.0), max(q.z, 0.0));
            let outside = sqrt(o.x * o.x + o.y * o.y + o.z * o.z);
            let inside = min(max(max(q.x, q.y), q.z), 0.0);
            return outside + inside;
        }
        default: {
            let a = z.x + z.y - z.z;
            let b = z.x - z.y + z.z;
            let c = -z.x + z.y + z.z;
            let d = -z.x - z.y - z.z;
            // 1/√3 rounded to f32, as the CPU's T::from_f64(1.0 / 3f64.sqrt()).
            return (max(max(max(a, b), c), d) - h) * 0.57735026;
        }
    }
}

// fractal3d/kifs.rs Prepared::eval.
fn kifs(p: vec3<f32>) -> FractalEstimate {
    var z = p;
    var stretch = 1.0;
    var trap = dot3(p, p);
    let count = min(fractal.plane_count, 16u);
    let rotate = (fractal.flags & FLAG_ROTATE) != 0u;
    for (var k = 0u; k < fractal.iterations; k++) {
        let r2 = dot3(z, z);
        trap = select(trap, r2, r2 < trap);
        if !(r2 <= fractal.bail2) {
            return FractalEstimate((sqrt(r2) - fractal.attractor) / stretch, k, sqrt(trap));
        }
        for (var i = 0u; i < count; i++) {
            let plane = fractal.planes[i];
            let n = plane.xyz;
            let t = dot3(n, z) - fractal.offsets[i / 4u][i % 4u];
            if t < 0.0 {
                let f = plane.w * t;
                z = vec3<f32>(z.x - f * n.x, z.y - f * n.y, z.z - f * n.z);
            }
        }
        if rotate {
            z = vec3<f32>(dot3(fractal.rows[0].xyz, z), dot3(fractal.rows[1].xyz, z), dot3(fractal.rows[2].xyz, z));
        }
        z = vec3<f32>(
            z.x * fractal.scale - fractal.shift.x,
            z.y * fractal.scale - fractal.shift.y,
            z.z * fractal.scale - fractal.shift.z,
        );
        stretch = stretch * fractal.scale;
    }
    let r2 = dot3(z, z);
    trap = select(trap, r2, r2 < trap);
    return FractalEstimate(kifs_shape(z) / stretch, fractal.iterations, sqrt(trap));
}

// DistanceEstimator::estimate of the fractal `fractal` describes: the distance, the
// iteration count and the orbit trap of the one loop per estimator above.
fn fractal_estimate(p: vec3<f32>) -> FractalEstimate {
    switch fractal.kind {
        case KIND_QUATERNION_JULIA: { return quaternion_julia(p); }
        case KIND_MANDELBULB: { return mandelbulb(p); }
        case KIND_MANDELBOX: { return mandelbox(p); }
        default: { return kifs(p); }
    }
}

// DistanceEstimator::distance: fractal_estimate's distance.
fn fractal_distance(p: vec3<f32>) -> f32 {
    return fractal_estimate(p).distance;
}

@compute @workgroup_size(8, 8, 1)
fn fractal3d_grid(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= fractal.nx || id.y >= fractal.ny || id.z >= fractal.z_count {
        return;
    }
    let iz = fractal.z_start + id.z;
    let p = vec3<f32>(coords[id.x], coords[fractal.nx + id.y], coords[fractal.nx + fractal.ny + iz]);
    distances[(id.z * fractal.ny + id.y) * fractal.nx + id.x] = fractal_distance(p);
}
