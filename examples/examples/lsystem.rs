//! Renders an L-system grammar file (in the notation of *The Algorithmic Beauty of Plants*;
//! see fractal-lsys's grammar docs) to PNG, SVG, OBJ or PLY, chosen by the output's
//! extension. The ABOP examples ship under `examples/grammars/`.
//!
//! ```sh
//! cargo run --release --example lsystem -- --list
//! cargo run --release --example lsystem -- examples/grammars/plant-1.24a.lsys -o plant.png
//! cargo run --release --example lsystem -- examples/grammars/koch-1.9a.lsys -n 3 -o koch.svg
//! cargo run --release --example lsystem -- examples/grammars/bush-1.25.lsys -o bush.obj
//! cargo run --release --example lsystem -- examples/grammars/bush-1.25.lsys --3d -o bush.png
//! cargo run --release --example lsystem -- examples/grammars/monopodial-tree-2.6a.lsys \
//!     --3d --radius-scale 0.02 -o tree.png
//! ```
//!
//! A bad file gives the parser's message with its line and column.
//!
//! There is no GPU path (fractal-gpu has no L-system, turtle or rasteriser kernel); `--gpu`
//! is accepted, like every example's, and refused with an error saying so.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use examples::gpu::NoGpuPath;
use examples::lsys::{
    drawing_3d, grammar_dir, load_grammar, render_2d, render_tree, tree_mesh, turtle_2d,
};
use examples::{Context, Report, save_png};
use fractal_lsys::SvgStyle;

/// Renders an L-system grammar file.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// The grammar file (`.lsys`).
    #[arg(required_unless_present = "list")]
    grammar: Option<PathBuf>,
    /// Derivation steps [default: the file's `n:`, else 1].
    #[arg(short, long, value_parser = clap::value_parser!(u32).range(0..=64))]
    n: Option<u32>,
    /// Output file: `.png` (raster), `.svg` (2D), `.obj` or `.ply` (the 3D turtle's mesh).
    #[arg(short, long, default_value = "lsystem.png")]
    output: PathBuf,
    /// Interpret with the 3D turtle (branches as cylinders) for a PNG.
    #[arg(long = "3d")]
    three_d: bool,
    /// Tube radius = turtle width / 2 × this, for the 3D mesh (ABOP's parametric trees give
    /// widths in other units than lengths: try 0.02 for monopodial-tree-2.6a).
    #[arg(long, default_value_t = 1.0)]
    radius_scale: f64,
    /// Image width and height for a PNG, in pixels.
    #[arg(long, default_value_t = 800, value_parser = clap::value_parser!(u32).range(16..=8192))]
    size: u32,
    /// List the shipped grammar files and exit.
    #[arg(long)]
    list: bool,
    /// Not available for this example: fractal-gpu has no L-system kernel, so this fails
    /// with an error saying so.
    #[arg(long)]
    gpu: bool,
}

fn create(path: &PathBuf) -> Result<BufWriter<File>, Report> {
    let file = File::create(path)
        .map_err(|e| Context::new(format!("cannot create {}", path.display()), e))?;
    Ok(BufWriter::new(file))
}

fn main() -> Result<(), Report> {
    let cli = Cli::parse();
    NoGpuPath::check(
        cli.gpu,
        "lsystem",
        "fractal-gpu has no L-system, turtle or rasteriser kernel",
    )?;
    if cli.list {
        let mut names: Vec<String> = std::fs::read_dir(grammar_dir())?
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "lsys"))
            .map(|p| p.display().to_string())
            .collect();
        names.sort();
        for n in names {
            println!("{n}");
        }
        return Ok(());
    }
    let path = cli.grammar.ok_or("a grammar file is required")?;
    let start = Instant::now();
    let system = load_grammar(&path)?;
    let what = format!(
        "{} at n = {}",
        system.name().unwrap_or("the grammar"),
        cli.n.or(system.iterations()).unwrap_or(1)
    );
    let ext = cli
        .output
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "png" => {
            let (s, n) = (cli.size, cli.n);
            let image = if cli.three_d {
                render_tree(&system, n, cli.radius_scale, s, s)?
            } else {
                render_2d(&system, n, s, s)?
            };
            save_png(&image, &cli.output, &what, start)?;
        }
        "svg" => {
            let n = cli.n.or(system.iterations()).unwrap_or(1);
            let drawing = turtle_2d(&system)?.interpret(&system.derive(n)?)?;
            let mut out = create(&cli.output)?;
            drawing.write_svg(&mut out, &SvgStyle::default())?;
            out.flush()?;
            println!(
                "{}: {what}, {} segments, {:.2} s",
                cli.output.display(),
                drawing.segments().len(),
                start.elapsed().as_secs_f64()
            );
        }
        "obj" | "ply" => {
            let mesh = tree_mesh(&drawing_3d(&system, cli.n, 0.1)?, cli.radius_scale)?;
            let mut out = create(&cli.output)?;
            if ext == "obj" {
                mesh.write_obj(&mut out)?;
            } else {
                mesh.write_ply(&mut out)?;
            }
            out.flush()?;
            println!(
                "{}: {what}, {} triangles, {:.2} s",
                cli.output.display(),
                mesh.triangle_count(),
                start.elapsed().as_secs_f64()
            );
        }
        other => {
            return Err(
                format!("unknown output type `.{other}`: use .png, .svg, .obj or .ply").into(),
            );
        }
    }
    Ok(())
}
