//! The Buddhabrot, the anti-Buddhabrot and the Nebulabrot: densities of Mandelbrot orbits.
//!
//! ```sh
//! cargo run --release --example buddhabrot                       # Buddhabrot, 20 M samples
//! cargo run --release --example buddhabrot -- --nebulabrot       # 5000 / 500 / 50 into R, G, B
//! cargo run --release --example buddhabrot -- --orbits bounded --iterations 500
//! cargo run --release --example buddhabrot -- --metropolis --re -0.1 --im 0.95 --zoom 30
//! cargo run --release --example buddhabrot -- --gpu              # through fractal-gpu, f32
//! ```
//!
//! With `--gpu` the orbits run on the GPU in f32, from samples hashed on the GPU (another
//! sample of the same density, not the CPU's image bit for bit). Without an adapter, or
//! with `--metropolis` (its chains are sequential), the example says so and renders on the
//! CPU.
//!
//! The picture is rotated a quarter turn by default (`--rotation 90`), the way the
//! Buddhabrot is usually shown, with the "head" up.

use std::time::Instant;

use clap::Parser;
use clap::builder::PossibleValuesParser;
use examples::{DelayedProgress, DensityArgs, Report, ViewArgs, parse_with_defaults, save_png};
use fractal_core::{Buddhabrot, Metropolis, Nebulabrot, Orbits, Sampling};
use fractal_gpu::DensityKernel;

/// Densities of Mandelbrot orbits.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// escaping (the Buddhabrot) or bounded (the anti-Buddhabrot).
    #[arg(long, default_value = "escaping", value_parser = PossibleValuesParser::new(["escaping", "bounded"]))]
    orbits: String,
    /// Render the Nebulabrot: three iteration limits into red, green and blue.
    #[arg(long)]
    nebulabrot: bool,
    /// The Nebulabrot's limits for red, green and blue.
    #[arg(long, num_args = 3, value_names = ["R", "G", "B"], default_values_t = [5000, 500, 50])]
    limits: Vec<u32>,
    /// Samples of c (orbits iterated).
    #[arg(long, default_value_t = 20_000_000)]
    samples: u64,
    /// Smallest escape count an orbit needs to be recorded (short orbits only add haze).
    #[arg(long, default_value_t = 20)]
    min_iterations: u32,
    /// Sample c by a Metropolis–Hastings chain that favours orbits crossing the view (for
    /// zoomed views).
    #[arg(long)]
    metropolis: bool,
    /// Seed of the samples.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    view: ViewArgs,
    #[command(flatten)]
    density: DensityArgs,
}

fn main() -> Result<(), Report> {
    let cli: Cli = parse_with_defaults(&[
        ("re", "-0.4"),
        ("zoom", "1.1"),
        ("rotation", "90"),
        ("width", "900"),
        ("height", "900"),
        ("supersample", "1"),
        ("iterations", "1000"),
        ("palette", "grey"),
        ("tone", "gamma"),
        ("output", "buddhabrot.png"),
    ]);
    let view = cli.view.viewport()?;
    let max = cli.view.iterations.unwrap_or(1000);
    let orbits = if cli.orbits == "bounded" {
        Orbits::Bounded
    } else {
        Orbits::Escaping
    };
    let sampling = if cli.metropolis {
        Sampling::Metropolis(Metropolis::new())
    } else {
        Sampling::Uniform
    };
    let base = Buddhabrot::new(view)
        .with_orbits(orbits)
        .with_sampling(sampling)
        .with_samples(cli.samples)?
        .with_seed(cli.seed)
        .with_iterations(cli.min_iterations, max)?;
    let mut gpu = examples::gpu::requested(cli.view.gpu, DensityKernel::new);
    if gpu.is_some() && cli.metropolis {
        println!("--gpu: Metropolis sampling runs on the CPU only; rendering on the CPU");
        gpu = None;
    }
    let start = Instant::now();
    let bar = DelayedProgress::new("orbits", "samples", cli.samples);
    let progress = |done: u64, total: u64| bar.set(done, total);
    let tone = cli.density.tone_map();
    let on = if gpu.is_some() { "GPU" } else { "CPU" };
    let (image, what) = if cli.nebulabrot {
        let limits = [cli.limits[0], cli.limits[1], cli.limits[2]];
        let nebula = Nebulabrot::new_with_limits(base, limits)?;
        let image = match &gpu {
            Some(kernel) => kernel.nebulabrot(&nebula)?.to_rgba(tone)?,
            None => nebula.render_with_progress(tone, &progress)?,
        };
        let what = format!("Nebulabrot {limits:?}, {} samples on the {on}", cli.samples);
        (image, what)
    } else {
        let density = match &gpu {
            Some(kernel) => kernel.buddhabrot(&base)?,
            None => base.density_with_progress(&progress),
        };
        let image = density.to_rgba(tone, &cli.density.palette()?);
        let what = format!(
            "{} orbits, {} samples on the {on}, {:.1}% contributing, {}",
            cli.orbits,
            cli.samples,
            100.0 * density.stats.contributing_fraction(),
            cli.density.describe()
        );
        (image, what)
    };
    bar.finish();
    save_png(&image, &cli.view.output, &what, start)?;
    Ok(())
}
