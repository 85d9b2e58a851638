//! Renders the basins of attraction of Newton's method for a polynomial given by its roots.
//!
//! ```text
//! cargo run --release --example newton                      # z³ − 1
//! cargo run --release --example newton -- --roots "1,0;-1,0;0,1;0,-1;0.5,0.5"
//! cargo run --release --example newton -- --relaxation 1.5,0.3 --zoom 2
//! ```
//!
//! Each root gets its own hue; points darken with the number of steps they took to
//! converge, and points that converged to no root are black. `--help` lists the options.

use clap::Parser;
use examples::gpu::Backend;
use examples::{Report, ViewArgs, parse_complex, parse_with_defaults, render_png};
use fractal_core::{Colouring, Complex64, Newton, Scheme};

/// Renders the basins of Newton's method z ↦ z − a·p(z)/p'(z).
#[derive(Debug, Parser)]
#[command(name = "newton")]
struct Cli {
    /// The roots of the polynomial p, as `RE,IM` pairs separated by `;`
    /// (e.g. "1,0;-0.5,0.866;-0.5,-0.866") [default: the cube roots of unity, p = z³ − 1].
    #[arg(long, value_name = "ROOTS", allow_hyphen_values = true)]
    roots: Option<String>,
    /// Relaxation factor a, as `RE` or `RE,IM` (1 is the plain method).
    #[arg(
        long,
        value_name = "A",
        default_value = "1",
        value_parser = parse_complex,
        allow_hyphen_values = true
    )]
    relaxation: Complex64,
    /// Darkening per step of the iteration.
    #[arg(long, default_value_t = 0.08, allow_negative_numbers = true)]
    shading: f32,
    #[command(flatten)]
    view: ViewArgs,
}

fn main() -> Result<(), Report> {
    let cli: Cli = parse_with_defaults(&[("output", "newton.png")]);
    let mut newton = match &cli.roots {
        Some(text) => {
            let roots = text
                .split(';')
                .filter(|s| !s.trim().is_empty())
                .map(parse_complex)
                .collect::<Result<Vec<_>, _>>()?;
            Newton::from_roots(&roots)?
        }
        None => {
            let (zero, one) = (Complex64::new(0.0, 0.0), Complex64::new(1.0, 0.0));
            Newton::from_coefficients(&[-one, zero, zero, one])?
        }
    }
    .with_relaxation(cli.relaxation)?;
    if let Some(n) = cli.view.iterations {
        newton = newton.with_max_iterations(n)?;
    }
    if !(cli.shading.is_finite() && cli.shading >= 0.0) {
        return Err(format!("--shading must be a number ≥ 0, got {}", cli.shading).into());
    }
    let mut colouring = Colouring::newton();
    colouring.scheme = Scheme::NewtonRoots {
        shading: cli.shading,
    };
    let roots: Vec<String> = newton.roots().iter().map(|r| format!("{r:.4}")).collect();
    println!("roots: {}", roots.join(", "));
    let view = cli.view.viewport()?;
    render_png(
        &newton,
        &view,
        &colouring,
        &cli.view.output,
        Backend::requested(cli.view.gpu),
    )?;
    Ok(())
}
