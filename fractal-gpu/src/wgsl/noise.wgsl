// Noise: the WGSL twin of fractal-noise's kernels, fractal sums and domain warp.
//
// Every kernel follows its fractal-noise function (named above each one) in the same order
// of operations, with the same lattice hash, gradient sets and constants, and every product
// that feeds a sum is kept from being fused with it (`keep`), so a value computed here
// differs from the CPU's only where a driver reassociates f32 sums or where WGSL's sqrt and
// division are less exact than IEEE's (Worley's Euclidean distances, the cubic value
// noise's final division).
//
// Coordinates. fractal-noise takes f64 coordinates and splits the lattice cell off in f64
// before it rounds anything to f32 (hash.rs `split`). GPUs have no dependable f64, so the
// coordinates here are fixed-point numbers in integer arithmetic: a vec3<u32> holds
// (fraction bits 33..64, fraction bits 1..32, integer part), the value modulo 2^32 in two's
// complement, so the integer word is the cell ⌊x⌋ modulo 2^32 exactly as the CPU's split
// gives it. The host turns each octave's affine map of the grid index, `p·fₖ + oₖ` with
// `p = origin + i·step`, into a fixed-point offset and step (NoiseAxis, binding 1); the
// kernel forms `offset + i·step` exactly (integer adds and multiplies cannot be
// reassociated), so cells and fractions are the CPU's to within 2⁻⁶⁴ of a lattice unit
// (the CPU's own f64 rounding of the coordinates is larger).
//
// Two entry points, workgroups of 8 × 8, one invocation per sample:
//   fill_2d  sample (x, row_start + y) of a 2D grid;
//   fill_3d  sample (x, j, k) of a 3D grid, rows numbered j + height·k.
// Both write one f32 per sample to binding 2, row by row from row_start.
//
// The twins of the structs below are in fractal-gpu's layout.rs (same names, same
// offsets, tested with naga).

const KERNEL_PERLIN: u32 = 0u;
const KERNEL_SIMPLEX: u32 = 1u;
const KERNEL_VALUE: u32 = 2u;
const KERNEL_VALUE_CUBIC: u32 = 3u;
const KERNEL_WORLEY: u32 = 4u;
const KERNEL_WHITE: u32 = 5u;

const SUM_NONE: u32 = 0u;
const SUM_FBM: u32 = 1u;
const SUM_TURBULENCE: u32 = 2u;
const SUM_BILLOW: u32 = 3u;
const SUM_RIDGED: u32 = 4u;
const SUM_HYBRID: u32 = 5u;

const METRIC_EUCLIDEAN: u32 = 0u;
const METRIC_MANHATTAN: u32 = 1u;

const OUTPUT_F1: u32 = 0u;
const OUTPUT_F2: u32 = 1u;

// One fractal sum (or a bare kernel, `sum` = SUM_NONE, one octave) of one kernel.
struct NoiseField {
    // KERNEL_*, SUM_*, the octave count (1 for a bare kernel), the first of its streams of
    // NoiseAxis records.
    kernel: u32,
    sum: u32,
    octaves: u32,
    stream: u32,
    // Key::words of the kernel's seed.
    key: vec2<u32>,
    // Worley: metric, output, search radius R, and the feature-point placement (h′, j·2⁻ᴮ).
    metric: u32,
    output: u32,
    radius: u32,
    near: f32,
    scale: f32,
    // The kernel's Noise::bound, and 1 / bound (0 for a bound ≤ 0).
    bound: f32,
    inverse_bound: f32,
    // Ridged and hybrid: the offset; ridged: the weight gain. The sum's 1 / Σ|aₖ|.
    offset: f32,
    weight_gain: f32,
    norm: f32,
    // Per octave, four to a vec4: aₖ / Σ|aₖ| and aₖ.
    weight: array<vec4<f32>, 8>,
    amplitude: array<vec4<f32>, 8>,
    // Per octave: the warp amplitude times fₖ (.xy, an f64 as the sum of two f32) and that
    // times the simplex skew F (.zw).
    displacement: array<vec4<f32>, 32>,
}

struct NoiseParams {
    // Grid size, first row of the dispatch, rows in it.
    width: u32,
    height: u32,
    depth: u32,
    row_start: u32,
    row_count: u32,
    // Warp iterations (0: no warp, sample `noise` at the grid points).
    iterations: u32,
    // Always 0: see `keep`.
    zero: u32,
    _pad: u32,
    noise: NoiseField,
    warp: NoiseField,
}

// One axis of one stream: the fixed-point coordinate of grid index i on this axis is
// offset + i·step, and its simplex skew term F·(offset + i·step) is skew_offset +
// i·skew_step (.xyz as described above; .w unused).
struct NoiseAxis {
    offset: vec4<u32>,
    step: vec4<u32>,
    skew_offset: vec4<u32>,
    skew_step: vec4<u32>,
}

@group(0) @binding(0) var<uniform> params: NoiseParams;
@group(0) @binding(1) var<storage, read> axes: array<NoiseAxis>;
@group(0) @binding(2) var<storage, read_write> values: array<f32>;

// ---------------------------------------------------------------------------------------
// Fixed-point coordinates

// The 64-bit product a·b as (low word, high word), from 16-bit halves.
fn mul_wide(a: u32, b: u32) -> vec2<u32> {
    let a0 = a & 0xffffu;
    let a1 = a >> 16u;
    let b0 = b & 0xffffu;
    let b1 = b >> 16u;
    let p00 = a0 * b0;
    let p01 = a0 * b1;
    let p10 = a1 * b0;
    let mid = (p00 >> 16u) + (p01 & 0xffffu) + (p10 & 0xffffu);
    let lo = (p00 & 0xffffu) | (mid << 16u);
    let hi = a1 * b1 + (p01 >> 16u) + (p10 >> 16u) + (mid >> 16u);
    return vec2<u32>(lo, hi);
}

// a + b modulo 2^32 of the integer part.
fn fx_add(a: vec3<u32>, b: vec3<u32>) -> vec3<u32> {
    let x = a.x + b.x;
    let c0 = select(0u, 1u, x < a.x);
    let y0 = a.y + b.y;
    let c1 = select(0u, 1u, y0 < a.y);
    let y = y0 + c0;
    let c2 = select(0u, 1u, y < y0);
    return vec3<u32>(x, y, a.z + b.z + c1 + c2);
}

// a·n for a grid index n.
fn fx_times(a: vec3<u32>, n: u32) -> vec3<u32> {
    let p0 = mul_wide(a.x, n);
    let p1 = mul_wide(a.y, n);
    let y = p0.y + p1.x;
    let c = select(0u, 1u, y < p0.y);
    return vec3<u32>(p0.x, y, a.z * n + p1.y + c);
}

// m·2^t restricted to one 32-bit word (t in any range; bits shifted out are dropped).
fn shifted(m: u32, t: i32) -> u32 {
    if t >= 32 || t <= -32 {
        return 0u;
    }
    if t >= 0 {
        return m << u32(t);
    }
    return m >> u32(-t);
}

// An f32 as a fixed-point number: exact, but for bits below 2⁻⁶⁴ (dropped) and the integer
// part, which is kept modulo 2^32 as the cells are.
fn fx_from_f32(x: f32) -> vec3<u32> {
    let bits = bitcast<u32>(x);
    let e = (bits >> 23u) & 0xffu;
    if e == 0u {
        // Zero, or a subnormal far below the resolution.
        return vec3<u32>(0u);
    }
    // x = ±m·2^(e − 150): bit 0 of m sits at bit e − 150 + 64 of the 96-bit word.
    let m = (bits & 0x7fffffu) | 0x800000u;
    let s = i32(e) - 86;
    let w = vec3<u32>(shifted(m, s), shifted(m, s - 32), shifted(m, s - 64));
    if (bits >> 31u) == 0u {
        return w;
    }
    return fx_add(~w, vec3<u32>(1u, 0u, 0u));
}

// The nearest f32 to the 64-bit fraction hi·2⁻³² + lo·2⁻⁶⁴: normalised so that its top
// bit is set, its top 32 bits (the rest as a sticky bit) rounded once by the f32 addition
// of two exact terms, then scaled by a power of two (exact).
fn unit_f32(hi: u32, lo: u32) -> f32 {
    var h = hi;
    var l = lo;
    var e = 0i;
    if h == 0u {
        h = l;
        l = 0u;
        e = 32i;
    }
    let z = countLeadingZeros(h);
    if z == 32u {
        return 0.0;
    }
    if z > 0u {
        h = (h << z) | (l >> (32u - z));
        l = l << z;
    }
    h |= select(0u, 1u, l != 0u);
    let m = f32(h >> 16u) * TWO_M16 + f32(h & 0xffffu) * TWO_M32;
    return ldexp(m, -(e + i32(z)));
}

// The fraction of a fixed-point coordinate as fractal-noise's split rounds it to f32.
fn fx_frac(a: vec3<u32>) -> f32 {
    return unit_f32(a.y, a.x);
}

// The two halves of an f32's significand: x = hi + lo exactly, each with at most 12
// significant bits (masking the low 12 bits is exact, and so is the subtraction).
fn halves(x: f32) -> vec2<f32> {
    let hi = bitcast<f32>(bitcast<u32>(x) & 0xfffff000u);
    return vec2<f32>(hi, x - hi);
}

// c·d in fixed point, for c = c.x + c.y (the host's split of an f64 into two f32) and an
// f32 d: the eight products of their 12-bit halves are exact in f32 and their sum is exact
// in fixed point, so this is c·d to 2⁻⁴⁸ relative (the split of c) and 2⁻⁶⁴ absolute, as
// the CPU's f64 `amplitude · d` is to 2⁻⁵³. No rounding is left for a driver to fuse.
fn fx_product(c: vec2<f32>, d: f32) -> vec3<u32> {
    let dh = halves(d);
    let c0 = halves(c.x);
    let c1 = halves(c.y);
    var s = fx_from_f32(c0.x * dh.x);
    s = fx_add(s, fx_from_f32(c0.x * dh.y));
    s = fx_add(s, fx_from_f32(c0.y * dh.x));
    s = fx_add(s, fx_from_f32(c0.y * dh.y));
    s = fx_add(s, fx_from_f32(c1.x * dh.x));
    s = fx_add(s, fx_from_f32(c1.x * dh.y));
    s = fx_add(s, fx_from_f32(c1.y * dh.x));
    return fx_add(s, fx_from_f32(c1.y * dh.y));
}

const TWO_M16: f32 = 0.0000152587890625;
const TWO_M32: f32 = 0.00000000023283064365386962890625;

// ---------------------------------------------------------------------------------------
// Products kept apart from the sums they feed

// x unchanged: its bits xored with NoiseParams::zero, which is always 0 but unknown to the
// compiler, so a driver cannot contract the product x comes from and the addition it feeds
// into a fused multiply-add, nor fold a constant x into another constant of the sum
// ((a + b) + c as a + (b + c)); SPIR-V's NoContraction would say so, but WGSL cannot
// express it. The CPU rounds every product and every sum in its order; so does this.
// Products that are exact (by powers of two, or of 12-bit halves) need no guard.
fn keep(x: f32) -> f32 {
    return bitcast<f32>(bitcast<u32>(x) ^ params.zero);
}

// ---------------------------------------------------------------------------------------
// Hash (fractal-noise hash.rs)

// Key::hash's axis multipliers and finalising multiplier (hash.rs AXIS, MIX).
const AXIS = array<u32, 3>(0x6A09E667u, 0xBB67AE85u, 0x3C6EF373u);
const MIX: u32 = 0x50C6645Bu;

// hash.rs `axis_term`: cell c of axis `axis` multiplied into the hash.
fn axis_term(axis: u32, c: u32) -> u32 {
    return c * AXIS[axis];
}

// hash.rs `Key::mix`: the finalising rounds, after the key's first word and the axis terms.
fn mix(key: vec2<u32>, h: u32) -> u32 {
    let m = h * MIX ^ key.y;
    return m ^ (m >> 16u);
}

// hash.rs `unit_signed`: the top 24 bits mapped to [-1, 1).
fn unit_signed(h: u32) -> f32 {
    return f32(h >> 8u) * 0.00000011920928955078125 - 1.0;
}

// gradients.rs `flip`: x with its sign flipped when bit is 1.
fn flip(x: f32, bit: u32) -> f32 {
    return bitcast<f32>(bitcast<u32>(x) ^ (bit << 31u));
}

// kernel.rs `fade`: 6t⁵ − 15t⁴ + 10t³.
fn fade(t: f32) -> f32 {
    return t * t * t * (keep(t * (keep(t * 6.0) - 15.0)) + 10.0);
}

// value.rs `clamp_keep_nan`.
fn clamp_keep_nan(x: f32, bound: f32) -> f32 {
    let y = select(x, bound, x > bound);
    return select(y, -bound, y < -bound);
}

// gradients.rs `edge3_dot`: Perlin's ±u ± v.
fn edge3_dot(h: u32, o0: f32, o1: f32, o2: f32) -> f32 {
    let i = h >> 28u;
    let u = select(o1, o0, i < 8u);
    let v = select(select(o2, o0, i == 12u || i == 14u), o1, i < 4u);
    return flip(u, i & 1u) + flip(v, (i >> 1u) & 1u);
}

// The cells and fractions of a point on every axis (hash.rs `split`).
struct Lattice {
    cell: array<u32, 3>,
    frac: array<f32, 3>,
}

fn lattice(q: array<vec3<u32>, 3>) -> Lattice {
    var l: Lattice;
    for (var a = 0u; a < 3u; a++) {
        l.cell[a] = q[a].z;
        l.frac[a] = fx_frac(q[a]);
    }
    return l;
}

// ---------------------------------------------------------------------------------------
// Perlin (perlin.rs `perlin_raw`, value only)

// 1 / PERLIN_SUPREMUM in f32, for 2D and 3D.
const PERLIN_SCALE_2: f32 = 1.0;
const PERLIN_SCALE_3: f32 = 0.96492028236389160156; // 0x3F770504

// perlin.rs `gradient_dot` for D = 2: the dot product with `gradient2`, eight directions
// of length √2.
fn perlin_dot2(h: u32, o0: f32, o1: f32) -> f32 {
    let i = h >> 29u;
    let s0 = select(-1.0, 1.0, (i & 1u) == 0u);
    let s1 = select(-1.0, 1.0, (i & 2u) == 0u);
    let r2 = 1.41421353816986083984; // f32 SQRT_2, 0x3FB504F3
    var g0 = s0;
    var g1 = s1;
    if i >= 4u {
        if (i & 2u) == 0u {
            g0 = s0 * r2;
            g1 = 0.0;
        } else {
            g0 = 0.0;
            g1 = s0 * r2;
        }
    }
    var dot = keep(g0 * o0);
    dot += keep(g1 * o1);
    return dot;
}

fn perlin(key: vec2<u32>, dims: u32, l: Lattice) -> f32 {
    var term: array<array<u32, 2>, 3>;
    for (var a = 0u; a < dims; a++) {
        let t = axis_term(a, l.cell[a]);
        term[a][0] = t;
        // Infinite::next_term: (c + 1)·A = c·A + A modulo 2^32.
        term[a][1] = t + AXIS[a];
    }
    var corner: array<f32, 8>;
    let corners = 1u << dims;
    for (var c = 0u; c < corners; c++) {
        var h = key.x;
        var o: array<f32, 3>;
        for (var a = 0u; a < dims; a++) {
            let bit = (c >> a) & 1u;
            h ^= term[a][bit];
            o[a] = l.frac[a] - f32(bit);
        }
        let hm = mix(key, h);
        if dims == 2u {
            corner[c] = perlin_dot2(hm, o[0], o[1]);
        } else {
            corner[c] = edge3_dot(hm, o[0], o[1], o[2]);
        }
    }
    var n = corners;
    for (var a = 0u; a < dims; a++) {
        n >>= 1u;
        let t = fade(l.frac[a]);
        for (var c = 0u; c < n; c++) {
            let lo = corner[2u * c];
            let hi = corner[2u * c + 1u];
            corner[c] = lo + keep(t * (hi - lo));
        }
    }
    return corner[0] * select(PERLIN_SCALE_3, PERLIN_SCALE_2, dims == 2u);
}

// ---------------------------------------------------------------------------------------
// Value (value.rs `value_raw`, value only, and `value_cubic_raw`)

fn value(key: vec2<u32>, dims: u32, l: Lattice) -> f32 {
    var term: array<array<u32, 2>, 3>;
    for (var a = 0u; a < dims; a++) {
        term[a][0] = axis_term(a, l.cell[a]);
        term[a][1] = axis_term(a, l.cell[a] + 1u);
    }
    var corner: array<f32, 8>;
    let corners = 1u << dims;
    for (var c = 0u; c < corners; c++) {
        var h = key.x;
        for (var a = 0u; a < dims; a++) {
            h ^= term[a][(c >> a) & 1u];
        }
        corner[c] = unit_signed(mix(key, h));
    }
    var n = corners;
    for (var a = 0u; a < dims; a++) {
        n >>= 1u;
        let t = fade(l.frac[a]);
        for (var c = 0u; c < n; c++) {
            let lo = corner[2u * c];
            let hi = corner[2u * c + 1u];
            corner[c] = lo + keep(t * (hi - lo));
        }
    }
    return clamp_keep_nan(corner[0], 1.0);
}

// value.rs `catmull_rom_weights`.
fn catmull_rom(t: f32) -> vec4<f32> {
    let t2 = t * t;
    let three_t = keep(3.0 * t);
    let w0 = 0.5 * (t * (keep(t * (2.0 - t)) - 1.0));
    let w1 = 0.5 * (keep(t2 * (three_t - 5.0)) + 2.0);
    let w2 = 0.5 * (t * (keep(t * (4.0 - three_t)) + 1.0));
    let w3 = 0.5 * (t2 * (t - 1.0));
    return vec4<f32>(w0, w1, w2, w3);
}

fn value_cubic(key: vec2<u32>, dims: u32, l: Lattice) -> f32 {
    var term: array<array<u32, 4>, 3>;
    var weight: array<vec4<f32>, 3>;
    for (var a = 0u; a < dims; a++) {
        weight[a] = catmull_rom(l.frac[a]);
        for (var o = 0u; o < 4u; o++) {
            term[a][o] = axis_term(a, l.cell[a] + o - 1u);
        }
    }
    // Rows along axis 0: row r has offset (r >> 2(a − 1)) & 3 on axis a ≥ 1.
    let rows = 1u << (2u * (dims - 1u));
    var acc: array<f32, 16>;
    for (var r = 0u; r < rows; r++) {
        var rest = key.x;
        for (var a = 1u; a < dims; a++) {
            rest ^= term[a][(r >> (2u * (a - 1u))) & 3u];
        }
        var sum = 0.0;
        for (var o = 0u; o < 4u; o++) {
            let v = unit_signed(mix(key, rest ^ term[0][o]));
            let wv = keep(weight[0][o] * v);
            sum = select(sum + wv, wv, o == 0u);
        }
        acc[r] = sum;
    }
    var n = rows;
    for (var a = 1u; a < dims; a++) {
        n >>= 2u;
        let w = weight[a];
        for (var c = 0u; c < n; c++) {
            var sum = keep(w[0] * acc[4u * c]);
            for (var o = 1u; o < 4u; o++) {
                sum += keep(w[o] * acc[4u * c + o]);
            }
            acc[c] = sum;
        }
    }
    // CUBIC_SUPREMUM: 1.25^D.
    let sup = select(1.953125, 1.5625, dims == 2u);
    return clamp_keep_nan(acc[0] / sup, 1.0);
}

// ---------------------------------------------------------------------------------------
// White (white.rs `white_raw`; the NaN term is +0 for the finite coordinates used here)

fn white(key: vec2<u32>, dims: u32, l: Lattice) -> f32 {
    var h = key.x;
    for (var a = 0u; a < dims; a++) {
        h ^= axis_term(a, l.cell[a]);
    }
    return unit_signed(mix(key, h));
}

// ---------------------------------------------------------------------------------------
// Worley (worley.rs `worley_raw` and `worley_lanes`)

// The widest search, R ≤ 3 (Manhattan 3D above jitter 2/3).
const MAX_SPAN: u32 = 7u;

// worley.rs `field`: field `a` of hash `h`, 16 bits per axis in 2D, 10 in 3D, from the top.
fn feature_field(h: u32, a: u32, dims: u32) -> i32 {
    let bits = select(10u, 16u, dims == 2u);
    let shift = 32u - bits * (a + 1u);
    return i32((h >> shift) & ((1u << bits) - 1u));
}

// worley.rs `min` and `max`: the first argument unless the comparison says otherwise.
fn min_first(a: f32, b: f32) -> f32 {
    return select(b, a, a < b);
}

fn max_first(a: f32, b: f32) -> f32 {
    return select(b, a, a > b);
}

fn worley(f: NoiseField, dims: u32, l: Lattice) -> f32 {
    let r = i32(f.radius);
    let span = u32(2 * r + 1);
    let second = f.output != OUTPUT_F1;
    var term: array<array<u32, MAX_SPAN>, 3>;
    var base: array<array<f32, MAX_SPAN>, 3>;
    for (var a = 0u; a < dims; a++) {
        for (var o = 0u; o < span; o++) {
            let k = i32(o) - r;
            term[a][o] = axis_term(a, l.cell[a] + bitcast<u32>(k));
            base[a][o] = (f32(k) + f.near) - l.frac[a];
        }
    }
    var f1 = bitcast<f32>(0x7f800000u);
    var f2 = f1;
    let outer = select(1u, span, dims == 3u);
    for (var o2 = 0u; o2 < outer; o2++) {
        for (var o1 = 0u; o1 < span; o1++) {
            var row = f.key.x ^ term[1][o1];
            if dims == 3u {
                row ^= term[2][o2];
            }
            for (var o0 = 0u; o0 < span; o0++) {
                let h = mix(f.key, row ^ term[0][o0]);
                let o = array<u32, 3>(o0, o1, o2);
                var d = 0.0;
                for (var a = 0u; a < dims; a++) {
                    let delta = base[a][o[a]] + keep(f32(feature_field(h, a, dims)) * f.scale);
                    if f.metric == METRIC_EUCLIDEAN {
                        let square = keep(delta * delta);
                        d = select(d + square, square, a == 0u);
                    } else if f.metric == METRIC_MANHATTAN {
                        d = select(d + abs(delta), abs(delta), a == 0u);
                    } else {
                        d = select(max_first(d, abs(delta)), abs(delta), a == 0u);
                    }
                }
                if second {
                    f2 = min_first(f2, max_first(f1, d));
                }
                f1 = min_first(f1, d);
            }
        }
    }
    if f.metric == METRIC_EUCLIDEAN {
        f1 = sqrt(f1);
        if second {
            f2 = sqrt(f2);
        }
    }
    var x = f1;
    if f.output == OUTPUT_F2 {
        x = f2;
    } else if f.output != OUTPUT_F1 {
        x = f2 - f1;
    }
    return select(x, f.bound, x > f.bound);
}

// ---------------------------------------------------------------------------------------
// Simplex (simplex.rs `simplex_raw` and `Corners::add`, value only)

// 1 / SIMPLEX_SUPREMUM in f32, for 2D and 3D.
const SIMPLEX_SCALE_2: f32 = 99.415443420410156250; // 0x42C6D4B5
const SIMPLEX_SCALE_3: f32 = 76.880493164062500000; // 0x4299C2D0

// The unskew factors G_D (simplex.rs UNSKEW, f64) as 64-bit fractions (hi, lo); both are
// exact in 64 bits.
const UNSKEW_2 = vec2<u32>(0x361962E9u, 0xBF339000u);
const UNSKEW_3 = vec2<u32>(0x2AAAAAAAu, 0xAAAAAA00u);

// The sixteen 2D gradients' two pairs (simplex.rs DIR2).
const DIR2_A0: f32 = 0.98078525066375732422; // 0x3F7B14BE
const DIR2_B0: f32 = 0.19509032368659973145; // 0x3E47C5C2
const DIR2_A1: f32 = 0.83146959543228149414; // 0x3F54DB31
const DIR2_B1: f32 = 0.55557024478912353516; // 0x3F0E39DA

// (k·G_D) as f32 for corner k (simplex.rs `Corners::add`'s shift): 2D k = 1, 2; 3D k = 1..3.
const SHIFT_2 = array<f32, 3>(0.0, 0.21132487058639526367, 0.42264974117279052734);
const SHIFT_3 = array<f32, 4>(0.0, 0.16666667163372039795, 0.33333334326744079590, 0.5);

// simplex.rs `gradient_dot`.
fn simplex_dot(h: u32, dims: u32, d: array<f32, 3>) -> f32 {
    if dims == 3u {
        return edge3_dot(h, d[0], d[1], d[2]);
    }
    let i = h >> 28u;
    let a = select(DIR2_A1, DIR2_A0, (i & 8u) == 0u);
    let b = select(DIR2_B1, DIR2_B0, (i & 8u) == 0u);
    let swap = (i & 4u) != 0u;
    let u = select(d[0], d[1], swap);
    let v = select(d[1], d[0], swap);
    return keep(flip(u, i & 1u) * a) + keep(flip(v, (i >> 1u) & 1u) * b);
}

// The 64-bit product of a 64-bit fraction (hi, lo) and G (hi, lo), as (hi, lo); the
// dropped partial products are below 2⁻⁶³.
fn mul_fraction(hi: u32, lo: u32, g: vec2<u32>) -> vec2<u32> {
    let hh = mul_wide(hi, g.x);
    let hl = mul_wide(hi, g.y).y;
    let lh = mul_wide(lo, g.x).y;
    let low = hh.x + hl;
    let c0 = select(0u, 1u, low < hh.x);
    let low2 = low + lh;
    let c1 = select(0u, 1u, low2 < low);
    return vec2<u32>(hh.y + c0 + c1, low2);
}

// `u` is the skewed point x + F·Σx in fixed point: its integer words are the cells, its
// fractions the f64 fractions of the CPU's `split_f64`.
fn simplex(key: vec2<u32>, dims: u32, u: array<vec3<u32>, 3>) -> f32 {
    let g = select(UNSKEW_3, UNSKEW_2, dims == 2u);
    // t = G·Σ frac, as a 64-bit fraction (below D·G < 1).
    var t_hi = 0u;
    var t_lo = 0u;
    for (var a = 0u; a < dims; a++) {
        let p = mul_fraction(u[a].y, u[a].x, g);
        let lo = t_lo + p.y;
        t_hi += p.x + select(0u, 1u, lo < t_lo);
        t_lo = lo;
    }
    // d0 = frac − t, rounded once to f32.
    var d0: array<f32, 3>;
    for (var a = 0u; a < dims; a++) {
        let lo = u[a].x - t_lo;
        let b0 = select(0u, 1u, u[a].x < t_lo);
        let hi0 = u[a].y - t_hi;
        let b1 = u[a].y < t_hi;
        let hi = hi0 - b0;
        let negative = b1 || (hi0 < b0);
        if negative {
            let nlo = ~lo + 1u;
            let nhi = ~hi + select(0u, 1u, nlo == 0u);
            d0[a] = -unit_f32(nhi, nlo);
        } else {
            d0[a] = unit_f32(hi, lo);
        }
    }
    // Ranks among the fractions (ties go to the later axis).
    var rank = array<u32, 3>(0u, 0u, 0u);
    for (var a = 0u; a < dims; a++) {
        for (var b = a + 1u; b < dims; b++) {
            let greater = d0[a] > d0[b];
            rank[a] += select(0u, 1u, greater);
            rank[b] += select(1u, 0u, greater);
        }
    }
    var term: array<u32, 3>;
    for (var a = 0u; a < dims; a++) {
        term[a] = axis_term(a, u[a].z);
    }
    var sum = 0.0;
    for (var k = 0u; k <= dims; k++) {
        let shift = select(SHIFT_3[k], SHIFT_2[min(k, 2u)], dims == 2u);
        var h = key.x;
        var d: array<f32, 3>;
        for (var a = 0u; a < dims; a++) {
            var step = rank[a] >= dims - k;
            if k == 0u {
                step = false;
            }
            if k == dims {
                step = true;
            }
            let tt = term[a];
            h ^= select(tt, tt + AXIS[a], step);
            if k == 0u {
                d[a] = d0[a];
            } else {
                // `keep` also stops the constant shift from being folded into the constant
                // 1 of the last corner (x − 1 + c as x + (c − 1), another rounding).
                d[a] = (d0[a] - select(0.0, 1.0, step)) + keep(shift);
            }
        }
        let hm = mix(key, h);
        var r2 = keep(d[0] * d[0]);
        for (var a = 1u; a < dims; a++) {
            r2 += keep(d[a] * d[a]);
        }
        var w = 0.5 - r2;
        w = select(w, 0.0, w < 0.0);
        let w2 = w * w;
        let w4 = w2 * w2;
        sum += keep(w4 * simplex_dot(hm, dims, d));
    }
    return sum * select(SIMPLEX_SCALE_3, SIMPLEX_SCALE_2, dims == 2u);
}

// ---------------------------------------------------------------------------------------
// Fields: a kernel at one octave's coordinates, and the fractal sums (fractal.rs)

// The kernel of `f` at octave `k` of its stream block `block`: the coordinates of grid
// index `idx` on that octave, displaced by `disp` (a warp's displacement, times the
// octave's amplitude·frequency) when `displaced`.
fn octave(f: NoiseField, dims: u32, idx: vec3<u32>, block: u32, k: u32, disp: vec3<f32>,
          displaced: bool) -> f32 {
    let stream = block + k;
    let simplex_kernel = f.kernel == KERNEL_SIMPLEX;
    var q: array<vec3<u32>, 3>;
    var skew = vec3<u32>(0u);
    let c = f.displacement[k];
    for (var a = 0u; a < dims; a++) {
        let ax = axes[stream * 3u + a];
        q[a] = fx_add(ax.offset.xyz, fx_times(ax.step.xyz, idx[a]));
        if simplex_kernel {
            skew = fx_add(skew, fx_add(ax.skew_offset.xyz, fx_times(ax.skew_step.xyz, idx[a])));
        }
        if displaced {
            // warp.rs: (p + a·d) + s in f64; here (p·fₖ + s·fₖ + oₖ) + (a·fₖ)·d.
            q[a] = fx_add(q[a], fx_product(c.xy, disp[a]));
            if simplex_kernel {
                skew = fx_add(skew, fx_product(c.zw, disp[a]));
            }
        }
    }
    if simplex_kernel {
        var u: array<vec3<u32>, 3>;
        for (var a = 0u; a < dims; a++) {
            u[a] = fx_add(q[a], skew);
        }
        return simplex(f.key, dims, u);
    }
    let l = lattice(q);
    switch f.kernel {
        case KERNEL_PERLIN: {
            return perlin(f.key, dims, l);
        }
        case KERNEL_VALUE: {
            return value(f.key, dims, l);
        }
        case KERNEL_VALUE_CUBIC: {
            return value_cubic(f.key, dims, l);
        }
        case KERNEL_WORLEY: {
            return worley(f, dims, l);
        }
        default: {
            return white(f.key, dims, l);
        }
    }
}

// fractal.rs `sign`.
fn sign_of(x: f32) -> f32 {
    return select(select(0.0, -1.0, x < 0.0), 1.0, x > 0.0);
}

// The field `f` at grid index `idx`: fractal.rs `linear_raw` (Fbm, Turbulence, Billow),
// `ridged_raw` or `hybrid_raw`, values only; a bare kernel is one octave of weight 1 of the
// plain sum (−0 + 1·n is n, bit for bit). Drivers inline every call, so each kernel is
// called from one place only: one loop over the octaves serves every sum.
fn field(f: NoiseField, dims: u32, idx: vec3<u32>, block: u32, disp: vec3<f32>,
         displaced: bool) -> f32 {
    // The accumulators start at −0.0 so that the first term is kept bit for bit.
    var total = bitcast<f32>(0x80000000u);
    // Ridged: the previous octave's signal. Hybrid: the running weight.
    var prev = 0.0;
    var weight = 1.0;
    for (var k = 0u; k < f.octaves; k++) {
        let n = octave(f, dims, idx, block, k, disp, displaced);
        let w = f.weight[k / 4u][k % 4u];
        if f.sum == SUM_RIDGED {
            let raw_weight = prev * f.weight_gain;
            // f32::clamp(0, 1), NaN kept.
            let clamped = select(select(raw_weight, 1.0, raw_weight > 1.0), 0.0, raw_weight < 0.0);
            let ridge_weight = select(clamped, 1.0, k == 0u);
            let r = f.offset - keep(abs(n) * f.inverse_bound);
            let ridge = r * r;
            let signal = ridge * ridge_weight;
            total += keep(w * signal);
            prev = signal;
        } else if f.sum == SUM_HYBRID {
            let a = f.amplitude[k / 4u][k % 4u];
            let clamped = select(weight, 1.0, weight > 1.0);
            let signal = (keep(n * f.inverse_bound) + f.offset) * a;
            let term = keep(clamped * signal);
            total += term;
            weight = term;
        } else {
            var shaped = n;
            if f.sum == SUM_TURBULENCE {
                shaped = abs(n);
            } else if f.sum == SUM_BILLOW {
                shaped = keep(abs(n) * 2.0) - f.bound;
            }
            total += keep(w * shaped);
        }
    }
    if f.sum == SUM_HYBRID {
        return total * f.norm;
    }
    return total;
}

// ---------------------------------------------------------------------------------------
// Warp (warp.rs `warp_raw`) and the entry points

// The noise at grid index `idx`. With a warp, evaluation e < iterations·dims is component
// e % dims of iteration e / dims (its own block of warp.octaves streams), sampled at
// p + a·d (d = 0 in iteration 0); the last evaluation is the noise at p + a·d.
fn sample(idx: vec3<u32>, dims: u32) -> f32 {
    let iterations = params.iterations;
    let evaluations = iterations * dims + 1u;
    var d = vec3<f32>(0.0);
    var next = vec3<f32>(0.0);
    var result = 0.0;
    for (var e = 0u; e < evaluations; e++) {
        let last = e + 1u == evaluations;
        let c = e % dims;
        var f = params.warp;
        var block = f.stream + e * f.octaves;
        var displaced = e >= dims;
        if last {
            f = params.noise;
            block = f.stream;
            displaced = iterations > 0u;
        }
        let v = field(f, dims, idx, block, d, displaced);
        if last {
            result = v;
        } else {
            next[c] = v;
            if c + 1u == dims {
                d = next;
            }
        }
    }
    return result;
}

@compute @workgroup_size(8, 8, 1)
fn fill_2d(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.row_count {
        return;
    }
    let row = params.row_start + id.y;
    values[id.y * params.width + id.x] = sample(vec3<u32>(id.x, row, 0u), 2u);
}

@compute @workgroup_size(8, 8, 1)
fn fill_3d(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.row_count {
        return;
    }
    let row = params.row_start + id.y;
    let j = row % params.height;
    let k = row / params.height;
    values[id.y * params.width + id.x] = sample(vec3<u32>(id.x, j, k), 3u);
}
