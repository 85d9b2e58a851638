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

// fractal3d.rs escaped_exit (the distance only).
fn escaped_exit(de: f32, r0: f32, rho: f32) -> f32 {
    let far = r0 - rho;
    if de >= 0.0 && is_finite3(de) {
        return select(far, de, de > far);
    }
    return max(r0 - rho, 0.0);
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
fn quaternion_julia(p: vec3<f32>) -> f32 {
    var q = vec4<f32>(p.x, p.y, p.z, fractal.slice);
    let m0 = q_norm_sqr(q);
    if !(m0 <= fractal.early2) {
        return sqrt(m0) - fractal.rho;
    }
    let cube = (fractal.flags & FLAG_CUBE) != 0u;
    var dr2 = 1.0;
    var n = 0u;
    loop {
        let m2 = q_norm_sqr(q);
        if !(m2 <= fractal.r2) {
            let level = fractal.level * level_weight(n, fractal.iterations, fractal.ln_degree);
            let de = 0.25 * (log(m2) - level) * sqrt(m2 / dr2);
            return escaped_exit(de, sqrt(m0), fractal.rho);
        }
        if n >= fractal.iterations {
            return 0.0;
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
    return 0.0;
}

// fractal3d/mandelbulb.rs Prepared::orbit.
fn mandelbulb(p: vec3<f32>) -> f32 {
    let m0 = p.x * p.x + p.y * p.y + p.z * p.z;
    if !(m0 <= fractal.early2) {
        return sqrt(m0) - fractal.rho;
    }
    let strict = (fractal.flags & FLAG_STRICT) != 0u;
    let n_pow = fractal.power;
    var z = p;
    var dr = 1.0;
    var k = 0u;
    loop {
        let r2 = z.x * z.x + z.y * z.y + z.z * z.z;
        if !(r2 <= fractal.r2) {
            let r = sqrt(r2);
            let level = fractal.level * level_weight(k, fractal.iterations, fractal.ln_degree);
            let de = 0.5 * (log(r) - level) * r / dr;
            return escaped_exit(de, sqrt(m0), fractal.rho);
        }
        if k >= fractal.iterations {
            return 0.0;
        }
        let r = sqrt(r2);
        var cos_theta = 1.0;
        if r > 0.0 {
            cos_theta = min(max(z.z / r, -1.0), 1.0);
        }
        let theta = acos(cos_theta) * n_pow;
        let phi = atan2(z.y, z.x) * n_pow;
        let rn1 = pow(r, fractal.power_minus_one);
        let zr = rn1 * r;
        let st = sin(theta);
        let ct = cos(theta);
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
        let sp = sin(phi);
        let cp = cos(phi);
        z = vec3<f32>(zr * st * cp + p.x, zr * st * sp + p.y, zr * ct + p.z);
        k += 1u;
    }
    return 0.0;
}

// Rust's f32::max and min ignore a NaN operand; the fold's inputs are finite here.
fn clamp_fold(c: f32, lo: f32, hi: f32) -> f32 {
    return min(max(c, lo), hi) * 2.0 - c;
}

// fractal3d/mandelbox.rs Prepared::eval.
fn mandelbox(p: vec3<f32>) -> f32 {
    let m0 = p.x * p.x + p.y * p.y + p.z * p.z;
    if !(m0 <= fractal.early2) {
        return sqrt(m0) - fractal.rho;
    }
    let lo = -fractal.limit;
    let hi = fractal.limit;
    var z = p;
    var dr = 1.0;
    var k = 0u;
    loop {
        let r2 = z.x * z.x + z.y * z.y + z.z * z.z;
        if !(r2 <= fractal.r2) {
            let r = sqrt(r2);
            let level = fractal.level * level_weight(k, fractal.iterations, fractal.ln_degree);
            let de = (r - level) / abs(dr) * fractal.safety;
            return escaped_exit(de, sqrt(m0), fractal.rho);
        }
        if k >= fractal.iterations {
            return 0.0;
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
    return 0.0;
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
fn kifs(p: vec3<f32>) -> f32 {
    var z = p;
    var stretch = 1.0;
    let count = min(fractal.plane_count, 16u);
    let rotate = (fractal.flags & FLAG_ROTATE) != 0u;
    for (var k = 0u; k < fractal.iterations; k++) {
        let r2 = dot3(z, z);
        if !(r2 <= fractal.bail2) {
            return (sqrt(r2) - fractal.attractor) / stretch;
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
    return kifs_shape(z) / stretch;
}

fn fractal_distance(p: vec3<f32>) -> f32 {
    switch fractal.kind {
        case KIND_QUATERNION_JULIA: { return quaternion_julia(p); }
        case KIND_MANDELBULB: { return mandelbulb(p); }
        case KIND_MANDELBOX: { return mandelbox(p); }
        default: { return kifs(p); }
    }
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
