//! Renders the Burning Ship `z ↦ (|Re z| + i|Im z|)² + c` (Michelitsch & Rössler, 1992).
//!
//! ```text
//! cargo run --release --example burning_ship
//! cargo run --release --example burning_ship -- --re -0.45 --im -0.5 --zoom 1.1   # the whole ship
//! ```
//!
//! The default view is the small "ship" on the real axis near `−1.76`, turned 180° so that it
//! sails upright (in the y-up plane the Burning Ship hangs upside down). `--help` lists the
//! options.

use clap::Parser;
use examples::gpu::Backend;
use examples::{ColourArgs, Report, ViewArgs, parse_with_defaults, render_png};
use fractal_core::BurningShip;

/// Renders the Burning Ship z ↦ (|Re z| + i|Im z|)² + c.
#[derive(Debug, Parser)]
#[command(name = "burning_ship")]
struct Cli {
    #[command(flatten)]
    view: ViewArgs,
    #[command(flatten)]
    colour: ColourArgs,
}

fn main() -> Result<(), Report> {
    let cli: Cli = parse_with_defaults(&[
        ("re", "-1.765"),
        ("im", "-0.038"),
        ("zoom", "28"),
        ("rotation", "180"),
        ("palette", "fire"),
        ("density", "0.01"),
        ("output", "burning_ship.png"),
    ]);
    let view = cli.view.viewport()?;
    let colouring = cli.colour.colouring()?;
    let mut fractal = BurningShip::new();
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
