// Orbit-density kernels: the Buddhabrot family, strange attractors and the chaos game, each
// counting visits into a histogram of `atomic<u32>` with `atomicAdd`.
//
// Mirrors fractal-core's `buddhabrot.rs` (escape counts with Brent's cycle check, the main
// cardioid and period-2 disc skipped, orbits z₁ … z_n recorded), `attractor/maps.rs` (the
// Clifford, de Jong and Hénon maps, the Lorenz flow's RK4 step) and fractal-lsys's chaos game
// (affine maps picked by their probabilities), all in f32. The view mapping is
// `Viewport::pixel_map`'s: u = dx·cos′ + dy·sin′ + w/2, v = h/2 − (dy·cos′ − dx·sin′) with
// cos′ = cos θ / pixel, sin′ = sin θ / pixel, the bin ⌊v⌋·w + ⌊u⌋ when 0 ≤ u < w, 0 ≤ v < h.
//
// Random numbers are counter-based: PCG hashes (Jarzynski and Olano, "Hash Functions for GPU
// Rendering", JCGT 9(3), 2020) of (seed, item index, draw index). They are not the CPU's
// Pcg64Mcg streams: a GPU density is another sample of the same distribution.
//
// atomicAdd wraps at 2³²; the host never lets a bin wrap: it runs a histogram in batches
// that record at most 2³² − 1 points in all, reads each batch back and adds it to the
// result with saturation (as fractal-core's `Histogram::merge`).
//
// Workgroups of 64; `global_invocation_id.x` counts items (samples or chains) from
// `first_lo/first_hi`, `count` of them in a dispatch.

// Twin of `fractal_gpu::layout::DensityParams` (src/density.rs).
struct DensityParams {
    // The view's centre (f32).
    center: vec2<f32>,
    // (cos θ, sin θ) / pixel size.
    axis: vec2<f32>,
    // (width / 2, height / 2).
    half_size: vec2<f32>,
    // Histogram width and height in bins.
    width: u32,
    height: u32,
    // Attractor kind (0 Clifford, 1 de Jong, 2 Hénon, 3 Lorenz); unused by the others.
    kind: u32,
    // Bits: 1 bounded orbits (anti-Buddhabrot), 2 chaos game counted per map.
    flags: u32,
    // The dispatch's first item, as the low and high words of a u64.
    first_lo: u32,
    first_hi: u32,
    // Items in this dispatch.
    count: u32,
    // Chains: points per chain. Buddhabrot: unused (the channel limits are `limits`).
    steps: u32,
    // Chains: the index of the last chain and its number of points.
    last_item: u32,
    last_steps: u32,
    // Chains: steps discarded before counting.
    transient: u32,
    // The user's seed, low and high words.
    seed_lo: u32,
    seed_hi: u32,
    // Buddhabrot: the smallest escape count recorded.
    min_iterations: u32,
    // Chaos game: the number of maps.
    map_count: u32,
    // Bins of one channel (width · height).
    bins: u32,
    // Buddhabrot: the squared escape radius.
    r2: f32,
    // Attractors: the escape radius (a coordinate past it, or NaN, is a divergence).
    radius: f32,
    // Buddhabrot: the sampled rectangle (re₀, im₀, re₁ − re₀, im₁ − im₀).
    region: vec4<f32>,
    // Attractors: (a, b, c, d), or Lorenz (σ, ρ, β, dt).
    coefficients: vec4<f32>,
    // Attractors: the start before the offsets (x, y, z, 0); chaos game: the first map's
    // fixed point (x, y).
    start: vec4<f32>,
    // Buddhabrot: the channels' iteration limits (x, y, z) and the number of channels (w).
    // Chaos game: x is the last map with a positive probability.
    limits: vec4<u32>,
    // Attractors: the half-width of the starting offsets.
    spread: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

// One affine map of the chaos game: x′ = m.x·x + m.z·y + t.x, y′ = m.y·x + m.w·y + t.y
// (m holds glam's x_axis then y_axis), picked when the draw r < threshold and no earlier map
// was (thresholds are the cumulative probabilities in 2⁻³² units).
struct IfsMap {
    m: vec4<f32>,
    t: vec2<f32>,
    threshold: u32,
    _pad: u32,
}

const FLAG_BOUNDED: u32 = 1u;
const FLAG_BY_MAP: u32 = 2u;

// Stats words: contributing items, points counted, iterations, first divergence step.
const STAT_CONTRIBUTING: u32 = 0u;
const STAT_POINTS: u32 = 1u;
const STAT_ITERATIONS: u32 = 2u;
const STAT_DIVERGED: u32 = 3u;

@group(0) @binding(0) var<uniform> params: DensityParams;
@group(0) @binding(1) var<storage, read_write> histogram: array<atomic<u32>>;
@group(0) @binding(2) var<storage, read_write> stats: array<atomic<u32>, 4>;
@group(0) @binding(3) var<storage, read> samples: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read_write> lengths: array<u32>;
@group(0) @binding(5) var<storage, read> maps: array<IfsMap>;

// The PCG hash (PCG-RXS-M-XS 32 applied to one LCG step), a bijection of u32.
fn pcg(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// The key of item (lo, hi) under the user's seed.
fn item_key(lo: u32, hi: u32) -> u32 {
    return pcg(pcg(pcg(pcg(params.seed_lo) ^ params.seed_hi) ^ lo) ^ hi);
}

// Draw `i` of the item with key `key`: distinct for distinct i (a chain of bijections).
fn draw(key: u32, i: u32) -> u32 {
    return pcg(pcg(i) ^ key);
}

// A uniform f32 in [0, 1) from the top 24 bits.
fn unit(r: u32) -> f32 {
    return f32(r >> 8u) * (1.0 / 16777216.0);
}

// The item index of invocation `gid`: (first + gid) as (lo, hi) words.
fn item_index(gid: u32) -> vec2<u32> {
    let lo = params.first_lo + gid;
    let carry = select(0u, 1u, lo < params.first_lo);
    return vec2<u32>(lo, params.first_hi + carry);
}

// The row-major bin of plane point p, or -1 outside the view (NaN is outside).
fn bin_of(p: vec2<f32>) -> i32 {
    let d = p - params.center;
    let u = d.x * params.axis.x + d.y * params.axis.y + params.half_size.x;
    let v = params.half_size.y - (d.y * params.axis.x - d.x * params.axis.y);
    if u >= 0.0 && v >= 0.0 && u < f32(params.width) && v < f32(params.height) {
        let x = min(u32(u), params.width - 1u);
        let y = min(u32(v), params.height - 1u);
        return i32(y * params.width + x);
    }
    return -1;
}

// ---- Buddhabrot -------------------------------------------------------------------------

// fractal-core's `in_main_cardioid_or_bulb`.
fn in_cardioid_or_bulb(c: vec2<f32>) -> bool {
    let xq = c.x - 0.25;
    let y2 = c.y * c.y;
    let q = xq * xq + y2;
    if q * (q + xq) <= 0.25 * y2 {
        return true;
    }
    let xb = c.x + 1.0;
    return xb * xb + y2 <= 0.0625;
}

// `!(|z|² ≤ R²)`: NaN counts as outside.
fn outside(z: vec2<f32>) -> bool {
    return !(z.x * z.x + z.y * z.y <= params.r2);
}

// The escape count of c within `lmax` steps (0: none, or an exact cycle found by Brent's
// scheme), and the steps taken.
fn escape_count(c: vec2<f32>, lmax: u32) -> vec2<u32> {
    var z = vec2<f32>(0.0, 0.0);
    var saved = vec2<f32>(0.0, 0.0);
    var save = 1u;
    for (var i = 1u; i <= lmax; i++) {
        z = vec2<f32>(z.x * z.x - z.y * z.y + c.x, (z.x + z.x) * z.y + c.y);
        if outside(z) {
            return vec2<u32>(i, i);
        }
        if z.x == saved.x && z.y == saved.y {
            return vec2<u32>(0u, i);
        }
        if i == save {
            saved = z;
            save = save * 2u;
        }
    }
    return vec2<u32>(0u, lmax);
}

// Iterates c, records its orbit in every channel that takes it, adds the counters and
// returns the number of points recorded (the longest channel's length, 0 for none).
fn buddhabrot_sample(c: vec2<f32>) -> u32 {
    let channels = params.limits.w;
    let lmax = max(max(params.limits.x, params.limits.y), params.limits.z);
    var lens = vec3<u32>(0u, 0u, 0u);
    var iterations = 0u;
    let bounded = (params.flags & FLAG_BOUNDED) != 0u;
    if bounded {
        let e = escape_count(c, lmax);
        iterations = e.y;
        for (var k = 0u; k < channels; k++) {
            let l = params.limits[k];
            if e.x == 0u || e.x > l {
                lens[k] = l;
            }
        }
    } else if !in_cardioid_or_bulb(c) {
        let e = escape_count(c, lmax);
        iterations = e.y;
        for (var k = 0u; k < channels; k++) {
            if e.x != 0u && params.min_iterations <= e.x && e.x <= params.limits[k] {
                lens[k] = e.x;
            }
        }
    }
    let longest = max(max(lens.x, lens.y), lens.z);
    var points = 0u;
    var z = vec2<f32>(0.0, 0.0);
    for (var i = 1u; i <= longest; i++) {
        z = vec2<f32>(z.x * z.x - z.y * z.y + c.x, (z.x + z.x) * z.y + c.y);
        let b = bin_of(z);
        if b >= 0 {
            points += 1u;
            for (var k = 0u; k < channels; k++) {
                if i <= lens[k] {
                    atomicAdd(&histogram[k * params.bins + u32(b)], 1u);
                }
            }
        }
    }
    iterations += longest;
    if points > 0u {
        atomicAdd(&stats[STAT_CONTRIBUTING], 1u);
        atomicAdd(&stats[STAT_POINTS], points);
    }
    atomicAdd(&stats[STAT_ITERATIONS], iterations);
    return longest;
}

// Samples c uniformly over the region from the hash of (seed, sample index).
@compute @workgroup_size(64)
fn buddhabrot_random(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.count {
        return;
    }
    let index = item_index(id.x);
    let key = item_key(index.x, index.y);
    let u = unit(draw(key, 0u));
    let v = unit(draw(key, 1u));
    let c = params.region.xy + params.region.zw * vec2<f32>(u, v);
    buddhabrot_sample(c);
}

// The given sample points (binding 3); writes each one's recorded length to binding 4.
@compute @workgroup_size(64)
fn buddhabrot_given(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.count {
        return;
    }
    let index = item_index(id.x).x;
    lengths[index] = buddhabrot_sample(samples[index]);
}

// ---- Attractors -------------------------------------------------------------------------

fn lorenz_field(s: vec3<f32>) -> vec3<f32> {
    let k = params.coefficients;
    return vec3<f32>(k.x * (s.y - s.x), s.x * (k.y - s.z) - s.y, s.x * s.y - k.z * s.z);
}

// One step of the attractor's map (or the Lorenz flow's RK4 step).
fn attractor_step(s: vec3<f32>) -> vec3<f32> {
    let k = params.coefficients;
    switch params.kind {
        case 0u: {
            return vec3<f32>(sin(k.x * s.y) + k.z * cos(k.x * s.x),
                             sin(k.y * s.x) + k.w * cos(k.y * s.y), 0.0);
        }
        case 1u: {
            return vec3<f32>(sin(k.x * s.y) - cos(k.y * s.x),
                             sin(k.z * s.x) - cos(k.w * s.y), 0.0);
        }
        case 2u: {
            return vec3<f32>(1.0 - k.x * s.x * s.x + s.y, k.y * s.x, 0.0);
        }
        default: {
            let h = k.w;
            let h2 = 0.5 * h;
            let h6 = h / 6.0;
            let k1 = lorenz_field(s);
            let k2 = lorenz_field(s + h2 * k1);
            let k3 = lorenz_field(s + h2 * k2);
            let k4 = lorenz_field(s + h * k3);
            return s + h6 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
    }
}

// The plane point of a state: (x, z) for Lorenz, (x, y) for the maps.
fn project(s: vec3<f32>) -> vec2<f32> {
    if params.kind == 3u {
        return s.xz;
    }
    return s.xy;
}

fn diverged(s: vec3<f32>) -> bool {
    let a = abs(s);
    return !(a.x <= params.radius && a.y <= params.radius && a.z <= params.radius);
}

// The points of chain `chain`: `steps`, or `last_steps` for the last chain.
fn chain_steps(chain: u32) -> u32 {
    return select(params.steps, params.last_steps, chain == params.last_item);
}

// One orbit per invocation: start + uniform offsets in [−spread, spread] per coordinate
// (draws 0, 1, 2), the transient, then its points.
@compute @workgroup_size(64)
fn attractor_chains(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.count {
        return;
    }
    let chain = item_index(id.x).x;
    let key = item_key(chain, 0x41545452u);
    let sp = params.spread;
    var s = params.start.xyz + sp * (2.0 * vec3<f32>(unit(draw(key, 0u)), unit(draw(key, 1u)),
                                                     unit(draw(key, 2u))) - 1.0);
    if params.kind != 3u {
        s.z = 0.0;
    }
    for (var i = 0u; i < params.transient; i++) {
        s = attractor_step(s);
        if diverged(s) {
            atomicMin(&stats[STAT_DIVERGED], i + 1u);
            return;
        }
    }
    let n = chain_steps(chain);
    var points = 0u;
    for (var i = 0u; i < n; i++) {
        s = attractor_step(s);
        if diverged(s) {
            atomicMin(&stats[STAT_DIVERGED], params.transient + i + 1u);
            break;
        }
        let b = bin_of(project(s));
        if b >= 0 {
            atomicAdd(&histogram[u32(b)], 1u);
            points += 1u;
        }
    }
    atomicAdd(&stats[STAT_POINTS], points);
}

// ---- The chaos game ---------------------------------------------------------------------

// The map of draw r: the first whose threshold exceeds r (binary search), or the last map
// with a positive probability when none does.
fn pick_map(r: u32) -> u32 {
    var lo = 0u;
    var hi = params.map_count - 1u;
    while lo < hi {
        let mid = (lo + hi) / 2u;
        if r < maps[mid].threshold {
            hi = mid;
        } else {
            lo = mid + 1u;
        }
    }
    return select(params.limits.x, lo, r < maps[lo].threshold);
}

// One chain per invocation from the first map's fixed point: the transient, then its points
// (draw i picks the map of step i).
@compute @workgroup_size(64)
fn chaos_chains(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.count {
        return;
    }
    let chain = item_index(id.x).x;
    let key = item_key(chain, 0x49465332u);
    var p = params.start.xy;
    for (var i = 0u; i < params.transient; i++) {
        let f = maps[pick_map(draw(key, i))];
        p = vec2<f32>(f.m.x * p.x + f.m.z * p.y + f.t.x, f.m.y * p.x + f.m.w * p.y + f.t.y);
    }
    let n = chain_steps(chain);
    let by_map = (params.flags & FLAG_BY_MAP) != 0u;
    var points = 0u;
    for (var i = 0u; i < n; i++) {
        let m = pick_map(draw(key, params.transient + i));
        let f = maps[m];
        p = vec2<f32>(f.m.x * p.x + f.m.z * p.y + f.t.x, f.m.y * p.x + f.m.w * p.y + f.t.y);
        let b = bin_of(p);
        if b >= 0 {
            let cell = select(u32(b), m * params.bins + u32(b), by_map);
            atomicAdd(&histogram[cell], 1u);
            points += 1u;
        }
    }
    atomicAdd(&stats[STAT_POINTS], points);
}
