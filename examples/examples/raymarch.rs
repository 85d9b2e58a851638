//! A constructive-solid-geometry scene sphere-traced by fractal-sdf, with Blinn–Phong
//! lighting from two lights, soft shadows, ambient occlusion and fog.
//!
//! The scene is the textbook CSG figure (a cube intersected with a sphere, minus three
//! crossed cylinders) with a smooth union, a twist and a limited repetition around it. It can
//! be written to JSON, edited, and read back: the runtime scene graph (`fractal_sdf::Node`)
//! is plain data.
//!
//! ```sh
//! cargo run --release --example raymarch
//! cargo run --release --example raymarch -- --save-scene scene.json
//! cargo run --release --example raymarch -- --scene scene.json --width 1280 --height 720
//! cargo run --release --example raymarch -- --gpu
//! ```
//!
//! With `--gpu` the image is ray-marched by fractal-gpu's `SceneRenderer` (the same march,
//! shading and tone mapping in WGSL); without a usable adapter the example says why on
//! standard error and renders on the CPU instead.

use std::fs;
use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use examples::sdf::{csg_camera, csg_scene, csg_settings};
use examples::{Context, Report, save_png};
use fractal_gpu::SceneRenderer;
use fractal_sdf::{Camera, RenderSettings, Scene, render};

/// Ray-marches a CSG scene to a PNG.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// Image width in pixels.
    #[arg(long, default_value_t = 960)]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 540)]
    height: u32,
    /// Read the scene from this JSON file (the format `--save-scene` writes) instead of
    /// using the built-in one.
    #[arg(long, value_name = "FILE")]
    scene: Option<PathBuf>,
    /// Write the built-in scene as JSON to this file and exit.
    #[arg(long, value_name = "FILE")]
    save_scene: Option<PathBuf>,
    /// Where to write the image.
    #[arg(long, short, default_value = "raymarch.png")]
    output: PathBuf,
    /// Ray-march on the GPU through fractal-gpu (falls back to the CPU, with a warning, when
    /// no adapter can be used).
    #[arg(long)]
    gpu: bool,
}

/// The image on the GPU when `gpu` is set and one can be used, else on the CPU.
fn render_on(
    gpu: bool,
    scene: &Scene,
    camera: &Camera,
    settings: &RenderSettings,
    width: u32,
    height: u32,
) -> Result<(fractal_core::RgbaImage, &'static str), Report> {
    if let Some(renderer) =
        examples::gpu::requested(gpu, |context| SceneRenderer::new(context, scene))
    {
        return Ok((renderer.render(camera, settings, width, height)?, "GPU"));
    }
    Ok((render(scene, camera, settings, width, height)?, "CPU"))
}

fn main() -> Result<(), Report> {
    let cli = Cli::parse();
    if let Some(path) = &cli.save_scene {
        let json = serde_json::to_string_pretty(&csg_scene())?;
        fs::write(path, json)
            .map_err(|e| Context::new(format!("cannot write {}", path.display()), e))?;
        println!("wrote {}", path.display());
        return Ok(());
    }
    let scene = match &cli.scene {
        Some(path) => {
            let text = fs::read_to_string(path)
                .map_err(|e| Context::new(format!("cannot read {}", path.display()), e))?;
            // Deserialising a `Scene` validates every node's parameters.
            serde_json::from_str::<Scene>(&text)
                .map_err(|e| Context::new(format!("invalid scene in {}", path.display()), e))?
        }
        None => Scene::new(csg_scene())?,
    };
    let start = Instant::now();
    let (image, side) = render_on(
        cli.gpu,
        &scene,
        &csg_camera()?,
        &csg_settings(),
        cli.width,
        cli.height,
    )?;
    let what = format!(
        "{} nodes, shadows and AO, on the {side}",
        scene.root().node_count()
    );
    save_png(&image, &cli.output, &what, start)?;
    Ok(())
}
