//! Iterated function systems and fractal flames (fractal-lsys): every 2D preset by the chaos
//! game coloured by map, the two 3D presets as projected point clouds, and the flame presets
//! with log-density tone mapping, each written as a PNG.
//!
//! ```sh
//! cargo run --release --example ifs
//! cargo run --release --example ifs -- --preset fern --points 20000000 --size 1200
//! cargo run --release --example ifs -- --preset spiral-heart --out-dir flames
//! cargo run --release --example ifs -- --preset fern --gpu     # the chaos game on the GPU
//! ```
//!
//! With `--gpu` the 2D presets run the chaos game through fractal-gpu (in f32, chains of
//! 4096 points hashed on the GPU: another sample of the same density), counted per map and
//! coloured as on the CPU; the 3D presets and the flames stay on the CPU. Without an adapter
//! the example says so and renders everything on the CPU.

use std::error::Error;
use std::fs;
use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use clap::builder::PossibleValuesParser;
use examples::lsys::{render_flame, render_ifs, render_ifs3};
use examples::{Context, Report, save_png};
use fractal_core::{RgbaImage, ToneMap};
use fractal_gpu::DensityKernel;
use fractal_lsys::{ChaosSettings, FlamePreset, MapDensity, Preset2, Preset3, map_colours};

/// Every name `--preset` accepts.
fn names() -> Vec<&'static str> {
    let mut v: Vec<&str> = Preset2::ALL.iter().map(|p| p.name()).collect();
    v.extend(Preset3::ALL.iter().map(|p| p.name()));
    v.extend(FlamePreset::ALL.iter().map(|p| p.name()));
    v
}

/// Renders IFS presets and flames to PNG files.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// Render only this preset [default: all of them].
    #[arg(long, value_parser = PossibleValuesParser::new(names()))]
    preset: Option<String>,
    /// Chaos-game points (or flame iterations) per image.
    #[arg(long, default_value_t = 4_000_000,
          value_parser = clap::value_parser!(u64).range(1..=1 << 36))]
    points: u64,
    /// Width and height of each (square) image in pixels.
    #[arg(long, default_value_t = 800, value_parser = clap::value_parser!(u32).range(16..=8192))]
    size: u32,
    /// Folder to write `NAME.png` into.
    #[arg(long, default_value = "ifs")]
    out_dir: PathBuf,
    /// Run the chaos game of the 2D presets on the GPU through fractal-gpu.
    #[arg(long)]
    gpu: bool,
}

/// A 2D preset by the chaos game on the GPU, coloured by map (the GPU twin of
/// `examples::lsys::render_ifs`: the same view, colours, points and seed).
fn render_ifs_gpu(
    kernel: &DensityKernel,
    preset: Preset2,
    points: u64,
    size: u32,
) -> Result<RgbaImage, Box<dyn Error>> {
    let ifs = preset.ifs();
    let view = ifs.fit_viewport(size, size, 0.05)?;
    let colours = map_colours(ifs.maps().len());
    let settings = ChaosSettings::new(points).with_seed(1);
    let maps = kernel.chaos_game_by_map(&ifs, &settings, &view)?;
    Ok(MapDensity::from_histograms(&maps)?.to_rgba(&colours, ToneMap::Log)?)
}

fn main() -> Result<(), Report> {
    let cli = Cli::parse();
    fs::create_dir_all(&cli.out_dir)
        .map_err(|e| Context::new(format!("cannot create {}", cli.out_dir.display()), e))?;
    let (n, size) = (cli.points, cli.size);
    type Render = Box<dyn Fn() -> Result<RgbaImage, Box<dyn Error>>>;
    let mut jobs: Vec<(&str, String, Render)> = Vec::new();
    // The jobs outlive this frame's borrows, so the kernel lives as long as the process.
    let gpu: Option<&'static DensityKernel> =
        examples::gpu::requested(cli.gpu, DensityKernel::new).map(|k| &*Box::leak(Box::new(k)));
    for p in Preset2::ALL {
        match gpu {
            Some(kernel) => {
                let what = format!("{}, {n} points on the GPU", p.name());
                let job = move || render_ifs_gpu(kernel, p, n, size);
                jobs.push((p.name(), what, Box::new(job)));
            }
            None => {
                let what = format!("{}, {n} points", p.name());
                jobs.push((
                    p.name(),
                    what,
                    Box::new(move || render_ifs(p, n, size, size)),
                ));
            }
        }
    }
    for p in Preset3::ALL {
        let what = format!("{}, {n} points", p.name());
        jobs.push((
            p.name(),
            what,
            Box::new(move || render_ifs3(p, n, size, size)),
        ));
    }
    for p in FlamePreset::ALL {
        let what = format!("flame {}, {n} iterations", p.name());
        let job = move || render_flame(p, n, "fire", size, size);
        jobs.push((p.name(), what, Box::new(job)));
    }
    for (name, what, render) in jobs {
        if cli.preset.as_deref().is_some_and(|p| p != name) {
            continue;
        }
        let start = Instant::now();
        let image = render()?;
        save_png(
            &image,
            &cli.out_dir.join(format!("{name}.png")),
            &what,
            start,
        )?;
    }
    Ok(())
}
