//! Caves in a voxel world: vertical slices through a 3D density (fractal noise plus a
//! height gradient, solid where ≥ 0) carved by tube caves from a second noise.
//!
//! ```sh
//! cargo run --release --example caves
//! cargo run --release --example caves -- --seed 4 --slices 4 --z-step 24
//! cargo run --release --example caves -- --gpu     # the 3D noise fields on the GPU
//! ```
//!
//! With `--gpu` the densities' 3D noise fields are filled by fractal-gpu and combined on the
//! CPU with fractal-noise's formulas; without an adapter it says so and fills on the CPU.

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use examples::gpu::NoiseBackend;
use examples::noise::cave_slices_on;
use examples::{Report, save_png};

/// Slices of a voxel world with caves.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// Seed of the terrain (the caves use the next seed).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Width of each slice in world units (one pixel each).
    #[arg(long, default_value_t = 768, value_parser = clap::value_parser!(u32).range(1..=8192))]
    width: u32,
    /// Height of each slice in world units.
    #[arg(long, default_value_t = 192, value_parser = clap::value_parser!(u32).range(1..=8192))]
    height: u32,
    /// Number of slices.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=64))]
    slices: u32,
    /// Distance between slices along z, in world units.
    #[arg(long, default_value_t = 16.0)]
    z_step: f64,
    /// Where to write the PNG.
    #[arg(long, short, default_value = "caves.png")]
    output: PathBuf,
    /// Fill the 3D noise fields on the GPU through fractal-gpu; Mesa's lavapipe works as a
    /// software GPU.
    #[arg(long)]
    gpu: bool,
}

fn main() -> Result<(), Report> {
    let cli = Cli::parse();
    let backend = NoiseBackend::requested(cli.gpu);
    let start = Instant::now();
    let image = cave_slices_on(
        cli.seed,
        cli.width as usize,
        cli.height as usize,
        cli.slices as usize,
        cli.z_step,
        backend,
    )?;
    let what = format!(
        "seed {}, {} slices {} apart, noise on {}",
        cli.seed,
        cli.slices,
        cli.z_step,
        backend.describe()
    );
    save_png(&image, &cli.output, &what, start)?;
    Ok(())
}
