//! The Mandelbulb's own f32 functions of src/wgsl/fractal3d.wgsl (the block between its
//! "Mandelbulb math" markers: `f3m_pow`, `f3m_acos`, `f3m_atan2`, `f3m_sin_cos`, `f3m_ln`)
//! against Rust's f32 functions (libm's, what fractal-core's f32 Mandelbulb calls), run
//! through a small compute shader over dense sweeps of the arguments the Mandelbulb meets.
//!
//! Without an adapter the test says it was skipped and passes, unless
//! `FRACTAL_GPU_REQUIRE=1` is set.

mod common;

use fractal_gpu::{GpuContext, wgpu};

const BEGIN: &str = "// ---- Mandelbulb math (begin)";
const END: &str = "// ---- Mandelbulb math (end)";

/// The operations of the test kernel, in `.z` of each argument.
const POW: f32 = 0.0;
const ACOS: f32 = 1.0;
const ATAN2: f32 = 2.0;
const SIN: f32 = 3.0;
const COS: f32 = 4.0;
const LN: f32 = 5.0;

const ENTRY: &str = "
@group(0) @binding(0) var<storage, read> math_args: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> math_out: array<f32>;

@compute @workgroup_size(64, 1, 1)
fn math_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.y * 65536u + id.x;
    if i >= arrayLength(&math_args) {
        return;
    }
    let a = math_args[i];
    var r = 0.0;
    switch u32(a.z) {
        case 0u: { r = f3m_pow(a.x, a.y); }
        case 1u: { r = f3m_acos(a.x); }
        case 2u: { r = f3m_atan2(a.x, a.y); }
        case 3u: { r = f3m_sin_cos(a.x).x; }
        case 4u: { r = f3m_sin_cos(a.x).y; }
        default: { r = f3m_ln(a.x); }
    }
    math_out[i] = r;
}
";

/// The math block of fractal3d.wgsl, with the test's entry point.
fn source() -> String {
    let text = fractal_gpu::wgsl::FRACTAL3D;
    let begin = text
        .find(BEGIN)
        .expect("fractal3d.wgsl has the math block's begin marker");
    let end = text
        .find(END)
        .expect("fractal3d.wgsl has the math block's end marker");
    format!("{}\n{ENTRY}", &text[begin..end])
}

/// Evaluates `args` (x, y, operation, 0) on the GPU.
fn run(gpu: &GpuContext, args: &[[f32; 4]]) -> Vec<f32> {
    use wgpu::util::DeviceExt;
    let device = gpu.device();
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("mandelbulb math"),
        source: wgpu::ShaderSource::Wgsl(source().into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("math_main"),
        layout: None,
        module: &module,
        entry_point: Some("math_main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let bytes: Vec<u8> = args
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("math args"),
        contents: &bytes,
        usage: wgpu::BufferUsages::STORAGE,
    });
    let size = (args.len() * 4) as u64;
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("math out"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("math staging"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: input.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: output.as_entire_binding(),
            },
        ],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        let groups = args.len().div_ceil(64) as u32;
        pass.dispatch_workgroups(groups.min(1024), groups.div_ceil(1024), 1);
    }
    encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, size);
    gpu.queue().submit([encoder.finish()]);
    let data = gpu
        .read_buffer(&staging, size)
        .expect("the results read back");
    data.chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// The spacing of f32 at `b` (the smallest normal's for subnormals and zero).
fn ulp(b: f32) -> f64 {
    let a = b.abs().max(f32::MIN_POSITIVE);
    f64::from(f32::from_bits(a.to_bits() + 1)) - f64::from(a)
}

/// `n` values from `lo` to `hi`, evenly spaced (`log`: in the logarithm).
fn sweep(lo: f64, hi: f64, n: usize, log: bool) -> impl Iterator<Item = f32> {
    (0..n).map(move |i| {
        let t = i as f64 / (n - 1) as f64;
        (if log {
            (lo.ln() + t * (hi.ln() - lo.ln())).exp()
        } else {
            lo + t * (hi - lo)
        }) as f32
    })
}

#[derive(Default)]
struct Worst {
    ulps: f64,
    at: [f32; 2],
    count: usize,
    /// Results equal to libm's.
    equal: usize,
}

#[test]
fn the_mandelbulb_math_follows_libm() {
    let Some(gpu) = common::gpu() else { return };
    eprintln!("GPU tests on {}", gpu.describe());
    let mut args: Vec<[f32; 4]> = Vec::new();
    // pow: r^(n−1) over the radii of an orbit before escape and the powers of the tests
    // (n in (1, 10]), then the whole range of the parameters (r up to 65536, n up to 64).
    for x in sweep(1e-4, 4.0, 1024, true) {
        for y in sweep(1.0, 9.0, 256, false) {
            args.push([x, y, POW, 0.0]);
        }
    }
    for x in sweep(1e-30, 65536.0, 256, true) {
        for y in sweep(0.0078125, 63.0, 256, false) {
            args.push([x, y, POW, 0.0]);
        }
    }
    // acos: [−1, 1], and the f32 values next to ±1 and ±½.
    args.extend(sweep(-1.0, 1.0, 1 << 18, false).map(|x| [x, 0.0, ACOS, 0.0]));
    for base in [1.0f32, 0.5] {
        for k in 0..4096u32 {
            let x = f32::from_bits(base.to_bits() - k);
            args.extend([[x, 0.0, ACOS, 0.0], [-x, 0.0, ACOS, 0.0]]);
        }
    }
    // atan2: a grid over [−2, 2]², with its axes and signed zeros.
    let axis: Vec<f32> = sweep(-2.0, 2.0, 511, false).chain([0.0, -0.0]).collect();
    for &y in &axis {
        for &x in &axis {
            args.push([y, x, ATAN2, 0.0]);
        }
    }
    // sin, cos: nθ and nφ reach ±10π for the tests' powers, ±64π for the largest power.
    for x in sweep(-32.0, 32.0, 1 << 18, false).chain(sweep(-202.0, 202.0, 1 << 16, false)) {
        args.extend([[x, 0.0, SIN, 0.0], [x, 0.0, COS, 0.0]]);
    }
    // ln: the escape radius r of the estimate (R in (1, 65536]).
    args.extend(sweep(0.5, 70000.0, 1 << 17, true).map(|x| [x, 0.0, LN, 0.0]));
    args.extend(sweep(0.5, 2.0, 1 << 17, false).map(|x| [x, 0.0, LN, 0.0]));

    let out = run(&gpu, &args);
    let names = ["pow", "acos", "atan2", "sin", "cos", "ln"];
    let mut worst: [Worst; 6] = Default::default();
    // sin and cos near their zeros: the absolute error, in ulps of 1.
    let mut near_zero = 0.0f64;
    for (a, &g) in args.iter().zip(&out) {
        let op = a[2] as usize;
        let c = match op {
            0 => a[0].powf(a[1]),
            1 => a[0].acos(),
            2 => a[0].atan2(a[1]),
            3 => a[0].sin(),
            4 => a[0].cos(),
            _ => a[0].ln(),
        };
        // Results beyond the normal range: the GPU may flush subnormals; both must agree on
        // overflow.
        if !c.is_finite() || c.abs() < f32::MIN_POSITIVE {
            let ok = (c == g) || (c.abs() < f32::MIN_POSITIVE && g.abs() < f32::MIN_POSITIVE);
            assert!(ok, "{} {:?}: libm {c:e}, GPU {g:e}", names[op], &a[..2]);
            continue;
        }
        assert!(
            g.is_finite(),
            "{} {:?}: libm {c:e}, GPU {g:e}",
            names[op],
            &a[..2]
        );
        let d = (f64::from(g) - f64::from(c)).abs();
        if (op == 3 || op == 4) && c.abs() < 0.25 {
            // Cody–Waite's reduction is exact to about 2⁻⁴⁸ absolute, not relative to a
            // result near a zero of sin or cos.
            near_zero = near_zero.max(d / f64::from(f32::EPSILON));
            if c.abs() < 1e-3 {
                continue;
            }
        }
        let u = d / ulp(c);
        let w = &mut worst[op];
        w.count += 1;
        w.equal += usize::from(g == c);
        if u > w.ulps {
            w.ulps = u;
            w.at = [a[0], a[1]];
        }
    }
    for (name, w) in names.iter().zip(&worst) {
        eprintln!(
            "{name}: {} arguments, {:.2}% equal to libm's, max error {:.2} ulp (at {:?})",
            w.count,
            100.0 * w.equal as f64 / w.count.max(1) as f64,
            w.ulps,
            w.at
        );
    }
    eprintln!("sin/cos with |result| < 1/4: max |error| {near_zero:.3} ulp of 1");
    for (name, w) in names.iter().zip(&worst) {
        assert!(w.count > 0, "{name} was tested");
        assert!(w.ulps <= 2.0, "{name}: {:.2} ulp at {:?}", w.ulps, w.at);
    }
    assert!(near_zero <= 0.5, "sin/cos near zero: {near_zero}");
}
