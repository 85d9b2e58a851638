//! Terrain from fractal noise: a hill-shaded heightmap coloured by height, and an OBJ of
//! the chunks around the origin at the levels of detail a chunk manager picks.
//!
//! The height is Algorithm 2 of the founding document (six octaves of simplex noise,
//! amplitude × 0.5 and frequency × 2 per octave), redistributed by a power curve.
//!
//! ```sh
//! cargo run --release --example terrain
//! cargo run --release --example terrain -- --seed 3 --scale 300 --exponent 2.2 --obj hills.obj
//! cargo run --release --example terrain -- --gpu   # the heightmap's noise on the GPU
//! ```
//!
//! With `--gpu` the map's noise (its heights and the central differences its shading uses)
//! is filled by fractal-gpu; the OBJ's chunks are still meshed on the CPU. Without an
//! adapter it says so and fills on the CPU.

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use examples::gpu::NoiseBackend;
use examples::noise::{terrain_field, terrain_image_on, terrain_obj};
use examples::{Report, save_png};

/// A heightmap PNG and an OBJ of terrain chunks.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Feature size in world units (Algorithm 2's `scale`).
    #[arg(long, default_value_t = 400.0)]
    scale: f64,
    /// Octaves (1..=32).
    #[arg(long, default_value_t = 6)]
    octaves: u32,
    /// Power-curve exponent of the redistribution (> 0; 1 leaves the heights alone).
    #[arg(long, default_value_t = 1.8)]
    exponent: f32,
    /// Side of the map in pixels.
    #[arg(long, default_value_t = 768, value_parser = clap::value_parser!(u32).range(1..=8192))]
    size: u32,
    /// World units the map spans.
    #[arg(long, default_value_t = 1536.0)]
    extent: f64,
    /// Where to write the heightmap.
    #[arg(long, short, default_value = "terrain.png")]
    output: PathBuf,
    /// Where to write the OBJ of the chunks (none when empty).
    #[arg(long, default_value = "terrain.obj", value_parser = clap::value_parser!(std::ffi::OsString))]
    obj: std::ffi::OsString,
    /// View distance of the chunk manager, in world units.
    #[arg(long, default_value_t = 600.0)]
    view: f64,
    /// Fill the heightmap's noise on the GPU through fractal-gpu (the OBJ is meshed on the
    /// CPU either way); Mesa's lavapipe works as a software GPU.
    #[arg(long)]
    gpu: bool,
}

fn main() -> Result<(), Report> {
    let cli = Cli::parse();
    let backend = NoiseBackend::requested(cli.gpu);
    let start = Instant::now();
    let field = terrain_field(cli.seed, cli.scale, cli.octaves, cli.exponent)?;
    let image = terrain_image_on(&field, cli.size as usize, cli.extent, 0.3 * 120.0, backend)?;
    let what = format!(
        "seed {}, scale {}, {} octaves, exponent {}, noise on {}",
        cli.seed,
        cli.scale,
        cli.octaves,
        cli.exponent,
        backend.describe()
    );
    save_png(&image, &cli.output, &what, start)?;
    if !cli.obj.is_empty() {
        let obj = PathBuf::from(&cli.obj);
        let (chunks, triangles) = terrain_obj(&field, &obj, cli.view)?;
        println!(
            "wrote {} ({chunks} chunks, {triangles} triangles)",
            obj.display()
        );
    }
    Ok(())
}
