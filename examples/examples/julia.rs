//! Renders the Julia set of `z ↦ f(z) + c` for a fixed `c`, for any escape-time family.
//!
//! ```text
//! cargo run --release --example julia
//! cargo run --release --example julia -- --c-re -0.123 --c-im 0.745          # Douady's rabbit
//! cargo run --release --example julia -- --family multibrot --power 4 --c-re 0.6 --c-im 0.55
//! cargo run --release --example julia -- --family burning-ship --c-re -1.3 --c-im -0.05
//! ```
//!
//! `--help` lists the options.

use clap::{Parser, ValueEnum};
use examples::gpu::Backend;
use examples::{ColourArgs, Report, ViewArgs, parse_with_defaults, render_png};
use fractal_core::{BurningShip, Complex64, Connectedness, Julia, Mandelbrot, Multibrot, Tricorn};

/// The families whose Julia sets this example draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum FamilyName {
    /// z² + c.
    Mandelbrot,
    /// (|Re z| + i|Im z|)² + c.
    BurningShip,
    /// conj(z)² + c.
    Tricorn,
    /// z^POWER + c.
    Multibrot,
}

/// Renders the Julia set of z ↦ f(z) + c.
#[derive(Debug, Parser)]
#[command(name = "julia")]
struct Cli {
    /// Real part of the parameter c.
    #[arg(long, value_name = "X", default_value_t = -0.8, allow_negative_numbers = true)]
    c_re: f64,
    /// Imaginary part of the parameter c.
    #[arg(
        long,
        value_name = "Y",
        default_value_t = 0.156,
        allow_negative_numbers = true
    )]
    c_im: f64,
    /// The map f.
    #[arg(long, value_enum, default_value_t = FamilyName::Mandelbrot)]
    family: FamilyName,
    /// The power d of the multibrot family z^d + c (any real number).
    #[arg(
        long,
        value_name = "D",
        default_value_t = 3.0,
        allow_negative_numbers = true
    )]
    power: f64,
    #[command(flatten)]
    view: ViewArgs,
    #[command(flatten)]
    colour: ColourArgs,
}

fn main() -> Result<(), Report> {
    let cli: Cli = parse_with_defaults(&[
        ("zoom", "1.1"),
        ("density", "0.04"),
        ("output", "julia.png"),
    ]);
    match cli.family {
        FamilyName::Mandelbrot => draw(&cli, Mandelbrot::new()),
        FamilyName::BurningShip => draw(&cli, BurningShip::new()),
        FamilyName::Tricorn => draw(&cli, Tricorn::new()),
        FamilyName::Multibrot => draw(&cli, Multibrot::new(cli.power)?),
    }
}

fn draw<F: fractal_gpu::GpuFamily>(cli: &Cli, family: F) -> Result<(), Report> {
    let c = Complex64::new(cli.c_re, cli.c_im);
    let mut julia = Julia::new(family, c)?;
    if let Some(n) = cli.view.iterations {
        julia = julia.with_max_iterations(n)?;
    }
    let view = cli.view.viewport()?;
    let colouring = cli.colour.colouring()?;
    // Not every family decides connectedness by its critical orbit (the Burning Ship does
    // not): say nothing then.
    match julia.connectedness() {
        Ok(Connectedness::Connected) => {
            println!("c = {c} is in the connectedness locus: the Julia set is connected");
        }
        Ok(Connectedness::Disconnected) => {
            println!("c = {c} is outside the connectedness locus: the Julia set is a Cantor dust");
        }
        Err(_) => {}
    }
    render_png(
        &julia,
        &view,
        &colouring,
        &cli.view.output,
        Backend::requested(cli.view.gpu),
    )?;
    Ok(())
}
