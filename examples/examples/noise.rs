//! A contact sheet of fractal-noise: one tile per kernel (Perlin, simplex, value, cubic
//! value, white, Worley with each output and metric) and per fractal sum and warp, each
//! mapped from its documented range to grey.
//!
//! ```sh
//! cargo run --release --example noise
//! cargo run --release --example noise -- --seed 7 --tile 256 --output sheet.png
//! cargo run --release --example noise -- --gpu      # the tiles filled by fractal-gpu
//! ```
//!
//! With `--gpu` the tiles are filled on the GPU (fractal-gpu's noise kernels, within 10⁻⁵ of
//! the CPU's values), except the periodic and reference Perlin tiles, which fractal-gpu does
//! not mirror; without an adapter it says so and fills them on the CPU.

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use examples::gpu::NoiseBackend;
use examples::noise::{CPU_ONLY_TILES, SHEET_TILES, noise_sheet_on};
use examples::{Report, save_png};

/// A contact sheet of every noise kernel and fractal sum.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// Seed of every kernel on the sheet.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Side of one tile in pixels (1..=2048).
    #[arg(long, default_value_t = 192, value_parser = clap::value_parser!(u32).range(1..=2048))]
    tile: u32,
    /// Where to write the PNG.
    #[arg(long, short, default_value = "noise.png")]
    output: PathBuf,
    /// Fill the tiles on the GPU through fractal-gpu (all but the periodic and reference
    /// Perlin tiles); Mesa's lavapipe works as a software GPU.
    #[arg(long)]
    gpu: bool,
}

fn main() -> Result<(), Report> {
    let cli = Cli::parse();
    let backend = NoiseBackend::requested(cli.gpu);
    let start = Instant::now();
    let image = noise_sheet_on(cli.seed, cli.tile as usize, backend)?;
    let legend: Vec<String> = SHEET_TILES
        .chunks(5)
        .enumerate()
        .map(|(row, names)| format!("row {}: {}", row + 1, names.join(", ")))
        .collect();
    save_png(
        &image,
        &cli.output,
        &format!(
            "seed {}, filled on {}{}\n  {}",
            cli.seed,
            backend.describe(),
            if backend.is_gpu() {
                format!(" (on the CPU: {})", CPU_ONLY_TILES.join(", "))
            } else {
                String::new()
            },
            legend.join("\n  ")
        ),
        start,
    )?;
    Ok(())
}
