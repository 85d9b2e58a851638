//! The 3D fractals of fractal-core sphere-traced by fractal-sdf: the Mandelbulb, the
//! Mandelbox, the Menger sponge, the Sierpinski tetrahedron and a quaternion Julia set,
//! coloured by orbit trap, with soft shadows and ambient occlusion.
//!
//! ```sh
//! cargo run --release --example fractal3d                       # the Mandelbulb
//! cargo run --release --example fractal3d -- --kind menger
//! cargo run --release --example fractal3d -- --kind julia --width 1024 --height 1024
//! cargo run --release --example fractal3d -- --kind menger --gpu
//! ```
//!
//! With `--gpu` the scene (the fractal node with its colouring) goes to fractal-gpu's ray
//! marcher ([`SceneRenderer`]), which mirrors fractal-sdf's renderer; a scene it cannot
//! compile (its error names the node and what is missing) is an error, not a silent CPU
//! render. Without an adapter it says so and renders on the CPU. `--solid` colours the fractal
//! one colour instead of by its orbit trap, on either side.

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use examples::gpu::context_requested;
use examples::sdf::FractalKind;
use examples::{Context, Report, save_png};
use fractal_gpu::SceneRenderer;
use fractal_sdf::{DEFAULT_COLOUR, FractalColouring, IntoNode, Scene, render};

/// Ray-marches a 3D fractal to a PNG.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// Which fractal.
    #[arg(long, value_enum, default_value_t = FractalKind::Mandelbulb)]
    kind: FractalKind,
    /// Image width in pixels.
    #[arg(long, default_value_t = 800)]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 800)]
    height: u32,
    /// Where to write the image [default: KIND.png].
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// Colour the fractal one solid colour instead of by its orbit trap.
    #[arg(long)]
    solid: bool,
    /// Ray-march on the GPU through fractal-gpu's scene renderer; Mesa's lavapipe works as a
    /// software GPU.
    #[arg(long)]
    gpu: bool,
}

fn main() -> Result<(), Report> {
    let cli = Cli::parse();
    let output = cli
        .output
        .unwrap_or_else(|| PathBuf::from(format!("{}.png", cli.kind.name())));
    let gpu = context_requested(cli.gpu);
    let start = Instant::now();
    let mut node = cli.kind.node()?;
    if cli.solid {
        node = node.with_colouring(FractalColouring::Solid(DEFAULT_COLOUR));
    }
    let camera = cli.kind.camera(&node)?;
    let settings = cli.kind.settings();
    let image = match &gpu {
        None => render(&node, &camera, &settings, cli.width, cli.height)?,
        Some(gpu) => {
            let scene = Scene::new(node.into_node())?;
            let renderer = SceneRenderer::new(gpu, &scene).map_err(|e| {
                Context::new(
                    format!(
                        "fractal-gpu's ray marcher cannot render the {} as the CPU does \
                         (run without --gpu for the CPU render)",
                        cli.kind.name()
                    ),
                    e,
                )
            })?;
            renderer.render(&camera, &settings, cli.width, cli.height)?
        }
    };
    let what = format!(
        "{}{}, {}",
        cli.kind.name(),
        if cli.solid { ", solid colour" } else { "" },
        gpu.as_ref()
            .map_or_else(|| "CPU".to_owned(), |g| format!("GPU: {}", g.describe()))
    );
    save_png(&image, &output, &what, start)?;
    Ok(())
}
