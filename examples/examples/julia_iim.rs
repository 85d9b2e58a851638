//! Julia sets by inverse iteration: the plain method (random branches of `±√(z − c)`), the
//! modified method that caps visits per pixel, or the quaternion form projected on a plane.
//!
//! ```sh
//! cargo run --release --example julia_iim -- --method miim --c-re 0 --c-im 1
//! cargo run --release --example julia_iim -- --method quaternion --c-re -0.2 --c-im 0.6 --c-j 0.2
//! ```
//!
//! There is no GPU path: inverse iteration is a random walk (iim, quaternion) or a depth-first
//! search with per-pixel caps (miim), and fractal-gpu has no kernel for either, so `--gpu`
//! (shared with the escape-time examples) is refused with an error saying so.

use std::time::Instant;

use clap::Parser;
use clap::builder::PossibleValuesParser;
use examples::gpu::NoGpuPath;
use examples::{DelayedProgress, DensityArgs, Report, ViewArgs, parse_with_defaults, save_png};
use fractal_core::{
    Complex64, InverseIteration, ModifiedInverseIteration, Quaternion64, QuaternionInverseIteration,
};

/// Julia sets by inverse iteration.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// Real part of the parameter c.
    #[arg(long, default_value_t = -0.123, allow_negative_numbers = true)]
    c_re: f64,
    /// Imaginary part of c.
    #[arg(long, default_value_t = 0.745, allow_negative_numbers = true)]
    c_im: f64,
    /// j component of c (quaternion method only).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    c_j: f64,
    /// k component of c (quaternion method only).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    c_k: f64,
    /// iim (random branches), miim (capped visits per pixel) or quaternion.
    #[arg(long, default_value = "miim", value_parser = PossibleValuesParser::new(["iim", "miim", "quaternion"]))]
    method: String,
    /// Points to plot (iim, quaternion) or tree nodes to visit at most (miim).
    #[arg(long, default_value_t = 20_000_000)]
    points: u64,
    /// Largest number of points per pixel (miim).
    #[arg(long, default_value_t = 24)]
    max_visits: u32,
    /// Seed of the branch choices (iim, quaternion).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    view: ViewArgs,
    #[command(flatten)]
    density: DensityArgs,
}

fn main() -> Result<(), Report> {
    let cli: Cli = parse_with_defaults(&[
        ("zoom", "1.0"),
        ("supersample", "1"),
        ("output", "julia_iim.png"),
    ]);
    NoGpuPath::check(
        cli.view.gpu,
        "julia_iim",
        "fractal-gpu has no inverse-iteration kernel",
    )?;
    let view = cli.view.viewport()?;
    let c = Complex64::new(cli.c_re, cli.c_im);
    let start = Instant::now();
    let bar = DelayedProgress::new("inverse", "points", cli.points);
    let progress = |done: u64, total: u64| bar.set(done, total);
    let histogram = match cli.method.as_str() {
        "iim" => InverseIteration::new(c)?
            .with_points(cli.points)?
            .with_seed(cli.seed)
            .density_with_progress(&view, &progress),
        "quaternion" => QuaternionInverseIteration::new(Quaternion64::new(
            cli.c_re, cli.c_im, cli.c_j, cli.c_k,
        ))?
        .with_points(cli.points)?
        .with_seed(cli.seed)
        .density_with_progress(&view, [0, 1], &progress)?,
        _ => ModifiedInverseIteration::new(c, cli.max_visits)?.density(&view, cli.points)?,
    };
    bar.finish();
    let image = histogram.to_rgba(cli.density.tone_map(), &cli.density.palette()?);
    let what = format!(
        "{}, {} points plotted, {}",
        cli.method,
        histogram.total(),
        cli.density.describe()
    );
    save_png(&image, &cli.view.output, &what, start)?;
    Ok(())
}
