//! Renders the Mandelbrot set through a fragment shader of our own, drawn on one full-screen
//! triangle into an offscreen texture: the way to compose fractal-gpu's public WGSL into a
//! render pipeline (a Bevy material or a Three.js-style full-screen pass works the same).
//!
//! ```text
//! cargo run --release --example mandelbrot_fragment
//! cargo run --release --example mandelbrot_fragment -- --re -0.743643887 --im 0.131825904 --zoom 600
//! ```
//!
//! The fragment shader calls `sample_point`, `iterate`, `escape_record` and `colour_of` from
//! [`fractal_gpu::wgsl::ESCAPE`], with the uniforms fractal-gpu builds from fractal-core's
//! types; the program then compares the picture with fractal-core's CPU render.

use clap::Parser;
use examples::{ColourArgs, Context, Report, ViewArgs, parse_with_defaults};
use fractal_core::{Mandelbrot, RgbaImage, render_rgba};
use fractal_gpu::wgpu::{self, util::DeviceExt};
use fractal_gpu::{ColourParams, GpuContext, GpuEscapeTime, sample_coordinates};

/// Our vertex and fragment stages, appended to the escape-time source.
const FULL_SCREEN_PASS: &str = r"
struct VertexOut {
    @builtin(position) position: vec4<f32>,
}

// One triangle that covers the whole viewport: (-1, -1), (3, -1), (-1, 3).
@vertex
fn full_screen(@builtin(vertex_index) i: u32) -> VertexOut {
    let x = f32(i32(i & 1u) * 4 - 1);
    let y = f32(i32(i >> 1u) * 4 - 1);
    return VertexOut(vec4<f32>(x, y, 0.0, 1.0));
}

// Fragment centres lie at pixel + 0.5, counted from the top-left: the pixel's column and row.
@fragment
fn shade(v: VertexOut) -> @location(0) vec4<f32> {
    let c = colour_of(escape_record(iterate(sample_point(u32(v.position.x), u32(v.position.y)))));
    return vec4<f32>(c, 1.0);
}
";

/// Renders the Mandelbrot set with a fragment shader on a full-screen triangle.
#[derive(Debug, Parser)]
#[command(name = "mandelbrot_fragment")]
struct Cli {
    #[command(flatten)]
    view: ViewArgs,
    #[command(flatten)]
    colour: ColourArgs,
}

fn main() -> Result<(), Report> {
    let cli: Cli = parse_with_defaults(&[
        ("re", "-0.75"),
        ("zoom", "1.15"),
        ("supersample", "1"),
        ("output", "mandelbrot-fragment.png"),
    ]);
    // One fragment per pixel: the pass does not supersample.
    let view = cli.view.viewport()?.with_supersample(1)?;
    let colouring = cli.colour.colouring()?;
    let mut fractal = Mandelbrot::new();
    if let Some(n) = cli.view.iterations {
        fractal = fractal.with_max_iterations(n)?;
    }
    let gpu = GpuContext::shared()?;
    println!("rendering on {}", gpu.describe());
    let device = gpu.device();

    let mut params = fractal.escape_params()?;
    params.set_view(
        &view,
        Some(fractal_core::render_iterations::<f32, _>(&fractal, &view)),
    );
    let colour = ColourParams::new(&colouring)?;
    let uniform = |label, bytes: &[u8]| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytes,
            usage: wgpu::BufferUsages::UNIFORM,
        })
    };
    let params_buffer = uniform("escape params", bytemuck::bytes_of(&params));
    let colour_buffer = uniform("colour params", bytemuck::bytes_of(&colour));
    let coords = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("sample coordinates"),
        contents: bytemuck::cast_slice(&sample_coordinates(&view)),
        usage: wgpu::BufferUsages::STORAGE,
    });

    let source = format!("{}\n{FULL_SCREEN_PASS}", fractal_gpu::wgsl::ESCAPE);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("escape + full-screen pass"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("mandelbrot fragment"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("full_screen"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("shade"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("escape bindings"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: params_buffer.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: coords.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: colour_buffer.as_entire_binding(),
            },
        ],
    });

    let (w, h) = (view.width(), view.height());
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("offscreen target"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    // Rows of a texture copy are padded to 256 bytes.
    let row = w * 4;
    let padded =
        row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("read-back"),
        size: u64::from(padded) * u64::from(h),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });

    let start = std::time::Instant::now();
    let target = texture.create_view(&Default::default());
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("full-screen triangle"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            ..Default::default()
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(h),
            },
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    gpu.queue().submit([encoder.finish()]);
    let bytes = gpu.read_buffer(&readback, u64::from(padded) * u64::from(h))?;
    let elapsed = start.elapsed();
    let mut data = Vec::with_capacity(row as usize * h as usize);
    for r in bytes.chunks_exact(padded as usize) {
        data.extend_from_slice(&r[..row as usize]);
    }
    let image = RgbaImage::from_rgba8(w, h, data)?;
    let path = &cli.view.output;
    image
        .save_png(path)
        .map_err(|e| Context::new(format!("cannot write {}", path.display()), e))?;
    println!(
        "wrote {} ({w}x{h}, {:.2} s on the GPU)",
        path.display(),
        elapsed.as_secs_f64()
    );

    // The same picture from fractal-core in f32, for comparison.
    let cpu = render_rgba::<f32, _>(&fractal, &view, &colouring)?;
    let differences: Vec<u8> = image
        .as_bytes()
        .iter()
        .zip(cpu.as_bytes())
        .map(|(a, b)| a.abs_diff(*b))
        .collect();
    let mean = differences.iter().map(|&d| f64::from(d)).sum::<f64>() / differences.len() as f64;
    let close = differences.iter().filter(|&&d| d <= 2).count() as f64 / differences.len() as f64;
    println!(
        "against fractal-core's f32 render: mean difference {mean:.3}/255 per channel, {:.2}% within 2/255",
        close * 100.0
    );
    Ok(())
}
