//! Strange attractors as densities: Clifford, Peter de Jong, Hénon and Lorenz.
//!
//! ```sh
//! cargo run --release --example attractor -- --kind clifford
//! cargo run --release --example attractor -- --kind dejong --params 1.4,-2.3,2.4,-2.1
//! cargo run --release --example attractor -- --kind henon --params 1.4,0.3
//! cargo run --release --example attractor -- --kind lorenz --palette ocean
//! cargo run --release --example attractor -- --kind clifford --gpu   # through fractal-gpu
//! ```
//!
//! With `--gpu` the orbits run on the GPU in f32 (without an adapter the example says so and
//! renders on the CPU). The maps' orbits are cut into chains of 16 384 points, each with its
//! own start and transient, for parallel work: the maps forget their starts within the
//! transient. The Lorenz flow does not (its chains would follow the same path for a while),
//! so it runs one GPU chain per orbit.
//!
//! Without `--re/--im/--zoom` each kind gets a view that frames its attractor. It also prints
//! the largest Lyapunov exponent of the chosen parameters.

use std::time::Instant;

use clap::Parser;
use clap::builder::PossibleValuesParser;
use examples::{DelayedProgress, DensityArgs, Report, ViewArgs, parse_with_defaults, save_png};
use fractal_core::{
    AttractorSampling, Clifford, Complex64, DeJong, Henon, Lorenz, ToneMap, Viewport,
    lyapunov_exponent, render_attractor_with_progress,
};
use fractal_gpu::{DensityKernel, GpuAttractor};

/// Strange attractors as densities.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// Which attractor.
    #[arg(long, default_value = "clifford", value_parser = PossibleValuesParser::new(["clifford", "dejong", "henon", "lorenz"]))]
    kind: String,
    /// Parameters, comma-separated: a,b,c,d (Clifford, de Jong), a,b (Hénon),
    /// σ,ρ,β,dt (Lorenz) [default: the published ones].
    #[arg(long, allow_hyphen_values = true, value_delimiter = ',')]
    params: Vec<f64>,
    /// Orbits iterated side by side (rounded up to a multiple of 16).
    #[arg(long, default_value_t = 64)]
    orbits: u32,
    /// Points plotted per orbit.
    #[arg(long, default_value_t = 500_000)]
    points_per_orbit: u64,
    /// Seed of the starting points.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    view: ViewArgs,
    #[command(flatten)]
    density: DensityArgs,
}

/// The kind's default window (centre, height in its own units) when none is given.
fn default_window(kind: &str) -> (Complex64, f64) {
    match kind {
        "henon" => (Complex64::new(0.0, 0.0), 2.8),
        "lorenz" => (Complex64::new(0.0, 25.0), 55.0),
        "dejong" => (Complex64::new(0.0, 0.0), 4.4),
        _ => (Complex64::new(-0.2, 0.0), 4.2),
    }
}

fn params<const N: usize>(given: &[f64], default: [f64; N]) -> Result<[f64; N], Report> {
    if given.is_empty() {
        return Ok(default);
    }
    given.try_into().map_err(|_| {
        Report::from(format!(
            "--params takes {N} numbers for this kind, got {}",
            given.len()
        ))
    })
}

fn draw<A: GpuAttractor + Sync>(cli: &Cli, attractor: &A, start: Instant) -> Result<(), Report> {
    let view = if cli.view.zoom == 1.0 && cli.view.re == 0.0 && cli.view.im == 0.0 {
        let (centre, height) = default_window(&cli.kind);
        Viewport::new(centre, height, cli.view.width, cli.view.height)?
    } else {
        cli.view.viewport()?
    };
    let sampling = AttractorSampling::default()
        .with_orbits(cli.orbits)?
        .with_points_per_orbit(cli.points_per_orbit)?
        .with_seed(cli.seed);
    let lyapunov = lyapunov_exponent(attractor, attractor.start(), 10_000, 200_000)?;
    let bar = DelayedProgress::new(&cli.kind, "chunks", 1);
    let progress = |done: u64, total: u64| bar.set(done, total);
    let tone: ToneMap = cli.density.tone_map();
    let palette = cli.density.palette()?;
    let gpu = examples::gpu::requested(cli.view.gpu, DensityKernel::new);
    let on = if gpu.is_some() { "GPU" } else { "CPU" };
    let image = match gpu {
        Some(kernel) => {
            let kernel = if cli.kind == "lorenz" {
                kernel
            } else {
                kernel.with_chain_length(1 << 14)
            };
            kernel
                .attractor(attractor, &view, &sampling)?
                .to_rgba(tone, &palette)
        }
        None => {
            render_attractor_with_progress(attractor, &view, &sampling, tone, &palette, &progress)?
        }
    };
    bar.finish();
    let what = format!(
        "{}, {} points on the {on}, largest Lyapunov exponent {lyapunov:.3}, {}",
        cli.kind,
        sampling.points(),
        cli.density.describe()
    );
    save_png(&image, &cli.view.output, &what, start)?;
    Ok(())
}

fn main() -> Result<(), Report> {
    let cli: Cli = parse_with_defaults(&[
        ("width", "1000"),
        ("height", "1000"),
        ("supersample", "1"),
        ("palette", "fire"),
        ("output", "attractor.png"),
    ]);
    let start = Instant::now();
    match cli.kind.as_str() {
        "dejong" => {
            let [a, b, c, d] = params(&cli.params, [1.4, -2.3, 2.4, -2.1])?;
            draw(&cli, &DeJong::new(a, b, c, d)?, start)
        }
        "henon" => {
            let [a, b] = params(&cli.params, [1.4, 0.3])?;
            draw(&cli, &Henon::new(a, b)?, start)
        }
        "lorenz" => {
            let [s, r, b, dt] = params(&cli.params, [10.0, 28.0, 8.0 / 3.0, 0.005])?;
            draw(&cli, &Lorenz::new(s, r, b, dt)?, start)
        }
        _ => {
            let [a, b, c, d] = params(&cli.params, [-1.4, 1.6, 1.0, 0.7])?;
            draw(&cli, &Clifford::new(a, b, c, d)?, start)
        }
    }
}
