//! Meshes of signed distance fields: the solids of the `raymarch` scene and a 3D fractal,
//! extracted by marching cubes or surface nets and written as OBJ (and optionally PLY and
//! binary STL), with a flat-shaded picture of each.
//!
//! ```sh
//! cargo run --release --example mesh
//! cargo run --release --example mesh -- --cells 192 --algorithm surface-nets --fractal menger
//! cargo run --release --example mesh -- --ply --stl --out-dir meshes
//! cargo run --release --example mesh -- --gpu
//! ```
//!
//! With `--gpu` the grids of distances the meshers read are evaluated by fractal-gpu's
//! `SceneKernel` (the scene compiled to WGSL); the meshers then read those samples through a
//! trilinear lookup, and the vertex normals still come from the CPU scene's gradient. Without an
//! adapter the example says so and samples on the CPU.

use std::fs::{self, File};
use std::io::BufWriter;
use std::path::PathBuf;
use std::time::Instant;

use clap::{Parser, ValueEnum};
use examples::sdf::{FractalKind, csg_camera, csg_region, csg_solids, rasterise_mesh};
use examples::{Context, Report, save_png};
use fractal_gpu::{Grid3, SceneKernel};
use fractal_sdf::{Aabb, IntoNode, Mesh, MeshAlgorithm, Mesher, Node, ScalarField, Scene, Sdf};
use glam::Vec3;

/// Which mesher.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Algorithm {
    /// Marching cubes (Lorensen and Cline).
    MarchingCubes,
    /// Naive surface nets (Gibson).
    SurfaceNets,
}

/// Meshes the CSG scene and a fractal.
#[derive(Parser)]
#[command(about)]
struct Cli {
    /// Cells along the longest side of each region.
    #[arg(long, default_value_t = 160, value_parser = clap::value_parser!(u32).range(1..=1024))]
    cells: u32,
    /// The mesher.
    #[arg(long, value_enum, default_value_t = Algorithm::MarchingCubes)]
    algorithm: Algorithm,
    /// The fractal to mesh.
    #[arg(long, value_enum, default_value_t = FractalKind::Menger)]
    fractal: FractalKind,
    /// Also write PLY files.
    #[arg(long)]
    ply: bool,
    /// Also write binary STL files.
    #[arg(long)]
    stl: bool,
    /// Folder for the files.
    #[arg(long, default_value = ".")]
    out_dir: PathBuf,
    /// Evaluate the sample grids on the GPU through fractal-gpu (falls back to the CPU, with a
    /// warning, when no adapter can be used).
    #[arg(long)]
    gpu: bool,
}

/// A field sampled on the grid the meshers walk: distances evaluated on the GPU at the grid's
/// points, read back by trilinear interpolation (exact at the points themselves, which are all
/// the meshers' corner samples), with the CPU scene's own gradient for the vertex normals.
struct SampledField<'a> {
    values: Vec<f32>,
    min: Vec3,
    step: Vec3,
    dims: [u32; 3],
    scene: &'a Node,
}

impl<'a> SampledField<'a> {
    /// `scene` at the `(cells + 1)` points per axis of `region`, `min + step·i` with
    /// `step = size / cells`, the meshers' own sample positions, evaluated by `kernel`.
    fn new(
        kernel: &SceneKernel,
        scene: &'a Node,
        region: Aabb,
        cells: [u32; 3],
    ) -> Result<Self, fractal_gpu::Error> {
        let step = region.size() / Vec3::new(cells[0] as f32, cells[1] as f32, cells[2] as f32);
        let dims = cells.map(|c| c + 1);
        let grid = Grid3 {
            origin: region.min.to_array().map(f64::from),
            spacing: step.to_array().map(f64::from),
            dims,
        };
        Ok(Self {
            values: kernel.grid(&grid)?,
            min: region.min,
            step,
            dims,
            scene,
        })
    }

    /// The sample at grid index `(x, y, z)`.
    fn at(&self, x: usize, y: usize, z: usize) -> f32 {
        let [nx, ny, _] = self.dims.map(|d| d as usize);
        self.values[(z * ny + y) * nx + x]
    }
}

impl ScalarField for SampledField<'_> {
    fn value(&self, p: Vec3) -> f32 {
        let t = (p - self.min) / self.step;
        let mut base = [0usize; 3];
        let mut frac = [0f32; 3];
        for a in 0..3 {
            let last = (self.dims[a] - 1) as f32;
            let ta = t[a].clamp(0.0, last);
            let i = ta.floor().min((last - 1.0).max(0.0));
            base[a] = i as usize;
            frac[a] = ta - i;
        }
        let next = |a: usize| (base[a] + 1).min(self.dims[a] as usize - 1);
        let (x0, y0, z0) = (base[0], base[1], base[2]);
        let (x1, y1, z1) = (next(0), next(1), next(2));
        let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
        let [fx, fy, fz] = frac;
        let plane = |z| {
            lerp(
                lerp(self.at(x0, y0, z), self.at(x1, y0, z), fx),
                lerp(self.at(x0, y1, z), self.at(x1, y1, z), fx),
                fy,
            )
        };
        lerp(plane(z0), plane(z1), fz)
    }

    /// Trilinear interpolation of an `L`-Lipschitz field's samples changes by at most `L` per
    /// unit along each axis, so by at most `√3·L` along any direction.
    fn lipschitz(&self) -> Option<f32> {
        ScalarField::lipschitz(self.scene).map(|l| l * 3f32.sqrt())
    }

    fn gradient(&self, p: Vec3) -> Vec3 {
        ScalarField::gradient(self.scene, p)
    }
}

/// Cells per axis for `region` with `n` along its longest side.
fn cells_for(region: &Aabb, n: u32) -> [u32; 3] {
    let size = region.size();
    let step = size.max_element() / n as f32;
    size.to_array().map(|s| ((s / step).ceil() as u32).max(1))
}

fn write(mesh: &Mesh, cli: &Cli, stem: &str) -> Result<(), Report> {
    let open = |ext: &str| -> Result<BufWriter<File>, Report> {
        let path = cli.out_dir.join(format!("{stem}.{ext}"));
        let file = File::create(&path)
            .map_err(|e| Context::new(format!("cannot create {}", path.display()), e))?;
        println!("writing {}", path.display());
        Ok(BufWriter::new(file))
    };
    mesh.write_obj(open("obj")?)?;
    if cli.ply {
        mesh.write_ply(open("ply")?)?;
    }
    if cli.stl {
        mesh.write_stl(open("stl")?)?;
    }
    Ok(())
}

fn mesh_one(
    field: &Node,
    region: Aabb,
    cli: &Cli,
    stem: &str,
    camera: &fractal_sdf::Camera,
    colour: Vec3,
) -> Result<(), Report> {
    let algorithm = match cli.algorithm {
        Algorithm::MarchingCubes => MeshAlgorithm::MarchingCubes,
        Algorithm::SurfaceNets => MeshAlgorithm::SurfaceNets,
    };
    let start = Instant::now();
    let cells = cells_for(&region, cli.cells);
    let mesher = Mesher::new(algorithm).with_chunks(64);
    let kernel = examples::gpu::requested(cli.gpu, |gpu| {
        let scene = Scene::new(field.clone()).map_err(fractal_gpu::Error::from)?;
        SceneKernel::new(gpu, &scene)
    });
    let mesh = match kernel {
        Some(kernel) => {
            let sampled = SampledField::new(&kernel, field, region, cells)?;
            mesher.mesh_parallel(&sampled, region, cells)?
        }
        None => mesher.mesh_parallel(field, region, cells)?,
    };
    println!(
        "{stem}: {} vertices, {} triangles, area {:.3}, volume {:.3}, {:.2} s",
        mesh.positions.len(),
        mesh.triangle_count(),
        mesh.area(),
        mesh.volume(),
        start.elapsed().as_secs_f64()
    );
    write(&mesh, cli, stem)?;
    let image = rasterise_mesh(&mesh, camera, colour, 800, 600)?;
    save_png(
        &image,
        &cli.out_dir.join(format!("{stem}.png")),
        "rasterised",
        start,
    )?;
    Ok(())
}

fn main() -> Result<(), Report> {
    let cli = Cli::parse();
    fs::create_dir_all(&cli.out_dir)
        .map_err(|e| Context::new(format!("cannot create {}", cli.out_dir.display()), e))?;
    let scene = csg_solids();
    mesh_one(
        &scene,
        csg_region(),
        &cli,
        "scene",
        &csg_camera()?,
        Vec3::new(0.85, 0.45, 0.2),
    )?;
    let fractal = cli.fractal.node()?;
    let region = fractal.bounds().intersection(&Aabb::cube(4.0)).expand(0.05);
    let camera = cli.fractal.camera(&fractal)?;
    mesh_one(
        &fractal.into_node(),
        region,
        &cli,
        cli.fractal.name(),
        &camera,
        Vec3::new(0.75, 0.7, 0.6),
    )?;
    Ok(())
}
