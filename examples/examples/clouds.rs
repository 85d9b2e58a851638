//! Volumetric clouds: an FBM density ray-marched with Beer–Lambert transmittance, single
//! scattering toward the sun with the Henyey–Greenstein phase function, and a light march
//! for self-shadowing (fractal-sdf's [`Clouds`](fractal_sdf::Clouds)).
//!
//! ```sh
//! cargo run --release --example clouds
//! cargo run --release --example clouds -- --seed 4 --coverage 0.8 --width 1280 --height 720
//! ```
//!
//! There is no GPU path yet: fractal-gpu's ray marcher renders SDF scenes, not participating
//! media (no transmittance, phase function or light march), so `--gpu` is refused with an
//! error saying so.

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use examples::gpu::NoGpuPath;
use examples::sdf::render_cloud_layer;
use examples::{Report, save_png};

/// Renders a cloud layer to a PNG.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// Seed of the noise.
    #[arg(long, default_value_t = 7)]
    seed: u64,
    /// How much of the sky the clouds cover, in [0, 1].
    #[arg(long, default_value_t = 0.65)]
    coverage: f32,
    /// Image width in pixels.
    #[arg(long, default_value_t = 800)]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 450)]
    height: u32,
    /// Where to write the image.
    #[arg(long, short, default_value = "clouds.png")]
    output: PathBuf,
    /// Not available yet for this example: fractal-gpu has no volumetric marcher, so this
    /// fails with an error saying so.
    #[arg(long)]
    gpu: bool,
}

fn main() -> Result<(), Report> {
    let cli = Cli::parse();
    NoGpuPath::check(
        cli.gpu,
        "clouds",
        "fractal-gpu's ray marcher renders SDF scenes; it has no volumetric marcher for \
         participating media",
    )?;
    let start = Instant::now();
    let image = render_cloud_layer(cli.seed, cli.coverage, cli.width, cli.height)?;
    let what = format!("seed {}, coverage {}", cli.seed, cli.coverage);
    save_png(&image, &cli.output, &what, start)?;
    Ok(())
}
