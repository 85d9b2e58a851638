//! Renders the Mandelbrot set `z ↦ z² + c` to a PNG.
//!
//! ```text
//! cargo run --release --example mandelbrot
//! cargo run --release --example mandelbrot -- \
//!     --re -0.743643887 --im 0.131825904 --zoom 600 --palette ocean --density 0.02 --distance 1
//! ```
//!
//! Without options it shows the whole set; `--help` lists the options.

use clap::Parser;
use examples::gpu::Backend;
use examples::{ColourArgs, Report, ViewArgs, parse_with_defaults, render_png};
use fractal_core::Mandelbrot;

/// Renders the Mandelbrot set z ↦ z² + c.
#[derive(Debug, Parser)]
#[command(name = "mandelbrot")]
struct Cli {
    #[command(flatten)]
    view: ViewArgs,
    #[command(flatten)]
    colour: ColourArgs,
}

fn main() -> Result<(), Report> {
    let cli: Cli = parse_with_defaults(&[
        ("re", "-0.75"),
        ("zoom", "1.15"),
        ("density", "0.04"),
        ("output", "mandelbrot.png"),
    ]);
    let view = cli.view.viewport()?;
    let colouring = cli.colour.colouring()?;
    let mut fractal = Mandelbrot::new();
    if let Some(n) = cli.view.iterations {
        fractal = fractal.with_max_iterations(n)?;
    }
    render_png(
        &fractal,
        &view,
        &colouring,
        &cli.view.output,
        Backend::requested(cli.view.gpu),
    )?;
    Ok(())
}
