//! Renders a curated view of every fractal family into `gallery/NAME.png` and writes
//! `gallery/index.html`, which shows each picture with its parameters.
//!
//! ```text
//! cargo run --release --example gallery
//! cargo run --release --example gallery -- --out-dir /tmp/gallery --only seahorse-valley
//! cargo run --release --example gallery -- --cpu    # every picture on the CPU
//! ```
//!
//! Where a GPU adapter exists (a software one counts) the escape-time pictures whose view is
//! coarse enough for f32 and the ray-marched CSG scene go through fractal-gpu; the page says
//! where each was drawn. The other pictures stay on the CPU: their GPU kernels either give
//! another random sample (the densities) or are slower than the CPU on a software adapter.
//!
//! The entries are listed in [`entries`]; add a family by pushing one more.

use std::error::Error;
use std::path::PathBuf;

use clap::Parser;
use examples::Report;
use examples::gallery::{Entry, format_complex, render_all};
use examples::gpu::Backend;
use fractal_core::{
    AttractorSampling, Buddhabrot, BurningShip, Clifford, Colouring, Complex64, Lorenz, Mandelbrot,
    ModifiedInverseIteration, Multibrot, Nebulabrot, Newton, Palette, Quaternion64,
    QuaternionInverseIteration, ToneMap, Tricorn, Viewport, render_attractor,
};

/// Renders the gallery: a picture of every fractal family and an HTML page showing them.
#[derive(Debug, Parser)]
#[command(name = "gallery")]
struct Cli {
    /// Folder to write the images and index.html into.
    #[arg(long, value_name = "DIR", default_value = "gallery")]
    out_dir: PathBuf,
    /// Render only the entries with these names (repeatable) [default: all].
    #[arg(long, value_name = "NAME")]
    only: Vec<String>,
    /// List the entries and exit.
    #[arg(long)]
    list: bool,
    /// Render every picture on the CPU even where a GPU adapter exists.
    #[arg(long)]
    cpu: bool,
}

/// Image size of every entry.
const WIDTH: u32 = 800;
/// Image height of every entry.
const HEIGHT: u32 = 600;

/// An 800×600 view centred on `re + i·im` at `zoom`, sampled `n × n` times per pixel.
fn view(re: f64, im: f64, zoom: f64, n: u32) -> Result<Viewport, fractal_core::Error> {
    Viewport::from_zoom(Complex64::new(re, im), zoom, WIDTH, HEIGHT)?.with_supersample(n)
}

/// A smooth colouring of `palette` with `density` palette cycles per iteration, starting
/// `offset` cycles into the palette.
fn smooth(palette: &str, density: f32, offset: f32) -> Result<Colouring, fractal_core::Error> {
    Ok(Colouring::smooth(Palette::named(palette)?)
        .with_density(density)
        .with_offset(offset))
}

/// `x` rounded to 3 decimals (the roots found numerically print as `-0.5`, not
/// `-0.5000000000000001`).
fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// The pictures of the gallery, in the order the page shows them.
fn entries() -> Result<Vec<Entry>, Box<dyn Error>> {
    let mut entries = Vec::new();

    entries.push(
        Entry::escape_time(
            "mandelbrot",
            "The Mandelbrot set",
            "Mandelbrot, z ↦ z² + c",
            Mandelbrot::new(),
            view(-0.75, 0.0, 1.15, 2)?,
            "classic",
            smooth("classic", 0.04, 0.0)?,
        )
        .describe("The whole set, coloured by the smooth (continuous) iteration count."),
    );

    let mut seahorse = Colouring::distance(Palette::named("ocean")?, 1.0);
    seahorse.density = 0.02;
    entries.push(
        Entry::escape_time(
            "seahorse-valley",
            "Seahorse valley",
            "Mandelbrot, z ↦ z² + c",
            Mandelbrot::new(),
            view(-0.743_643_887, 0.131_825_904, 600.0, 2)?,
            "ocean",
            seahorse,
        )
        .describe(
            "A zoom into the valley between the main cardioid and the period-2 bulb. The \
             distance estimate darkens the exterior near the set, so the filaments stay \
             visible where the iteration bands crowd together.",
        ),
    );

    let rabbit = Complex64::new(-0.123, 0.745);
    entries.push(
        Entry::escape_time(
            "julia-rabbit",
            "Douady's rabbit",
            "Julia set of z ↦ z² + c",
            Mandelbrot::new().julia(rabbit)?,
            view(0.0, 0.0, 1.15, 2)?,
            "classic",
            smooth("classic", 0.04, 0.0)?,
        )
        .param("c", format_complex(rabbit))
        .describe(
            "c lies near the centre of the period-3 bulb of the Mandelbrot set: the interior \
             is the basin of an attracting 3-cycle, and three lobes meet at every junction.",
        ),
    );

    let spiral = Complex64::new(-0.8, 0.156);
    entries.push(
        Entry::escape_time(
            "julia-spirals",
            "Julia set c = −0.8 + 0.156i",
            "Julia set of z ↦ z² + c",
            Mandelbrot::new().julia(spiral)?,
            view(0.0, 0.0, 1.2, 2)?,
            "classic",
            smooth("classic", 0.04, 0.0)?,
        )
        .param("c", format_complex(spiral))
        .describe(
            "c is just outside the Mandelbrot set (the orbit of 0 escapes), so the Julia set \
             is a Cantor dust, whose points still cluster along spirals.",
        ),
    );

    entries.push(
        Entry::escape_time(
            "burning-ship",
            "The Burning Ship",
            "Burning Ship, z ↦ (|Re z| + i|Im z|)² + c",
            BurningShip::new(),
            view(-1.765, -0.038, 28.0, 3)?.with_rotation(std::f64::consts::PI)?,
            "fire",
            smooth("fire", 0.01, 0.0)?,
        )
        .describe(
            "The small ship on the negative real axis that gave the set its name. The view \
             is turned 180°: in the y-up plane the Burning Ship hangs upside down.",
        ),
    );

    entries.push(
        Entry::escape_time(
            "tricorn",
            "The Tricorn",
            "Tricorn (Mandelbar), z ↦ z̄² + c",
            Tricorn::new(),
            view(-0.25, 0.0, 0.95, 2)?,
            "ocean",
            smooth("ocean", 0.05, 0.0)?,
        )
        .describe("The antiholomorphic relative of the Mandelbrot set, with threefold symmetry."),
    );

    let power = 4.0;
    entries.push(
        Entry::escape_time(
            "multibrot-4",
            "Multibrot, power 4",
            "Multibrot, z ↦ z⁴ + c",
            Multibrot::new(power)?,
            view(-0.05, 0.0, 1.25, 2)?,
            "rainbow",
            smooth("rainbow", 0.05, 0.3)?,
        )
        .param("power", format!("{power}"))
        .describe("The degree-4 Multibrot set, with threefold symmetry (d − 1 = 3 lobes)."),
    );

    let (zero, one) = (Complex64::new(0.0, 0.0), Complex64::new(1.0, 0.0));
    let newton = Newton::from_coefficients(&[-one, zero, zero, one])?;
    let roots: Vec<String> = newton
        .roots()
        .iter()
        .map(|r| format_complex(Complex64::new(round3(r.re), round3(r.im))))
        .collect();
    entries.push(
        Entry::escape_time(
            "newton-cubic",
            "Newton's method for z³ − 1",
            "Newton, z ↦ z − p(z)/p'(z)",
            newton,
            view(0.0, 0.0, 1.0, 2)?,
            "hue per root",
            Colouring::newton(),
        )
        .param("roots", roots.join(", "))
        .param("relaxation", format_complex(newton.relaxation()))
        .describe(
            "The basins of the three cube roots of unity, one hue each, darker with the \
             number of steps taken. Every boundary point touches all three basins.",
        ),
    );

    entries.extend(inverse_iteration());
    entries.extend(attractors());
    entries.extend(noise());
    entries.extend(sdf());
    entries.extend(lsys());
    entries.extend(orbit_densities());
    Ok(entries)
}

/// Julia sets drawn by inverse iteration (issue 3).
fn inverse_iteration() -> Vec<Entry> {
    let mut entries = Vec::new();
    let dendrite = Complex64::new(0.0, 1.0);
    let cap = 24;
    entries.push(
        Entry::new(
            "julia-miim",
            "The dendrite c = i, modified inverse iteration",
            move || {
                let view = view(0.0, 0.0, 1.0, 1)?;
                let h = ModifiedInverseIteration::new(dendrite, cap)?.density(&view, 50_000_000)?;
                Ok(h.to_rgba(ToneMap::Gamma(1.5), &Palette::named("ocean")?))
            },
        )
        .param(
            "method",
            "MIIM: depth-first walk of the preimages of ±√(z − c)",
        )
        .param("c", format_complex(dendrite))
        .param("visits per pixel", cap.to_string())
        .param("tone", "gamma 1.5, ocean")
        .describe(
            "For c = i the Julia set is a dendrite, a tree without interior. The walk of the \
             preimage tree stops at pixels already visited 24 times, so the thin branches get \
             as many points as the dense tips.",
        ),
    );
    let c = Quaternion64::new(-0.2, 0.6, 0.2, 0.0);
    let points = 10_000_000;
    entries.push(
        Entry::new(
            "quaternion-iim",
            "A quaternion Julia set by inverse iteration",
            move || {
                let view = view(0.0, 0.0, 1.2, 1)?;
                let h = QuaternionInverseIteration::new(c)?
                    .with_points(points)?
                    .density(&view, [0, 1])?;
                Ok(h.to_rgba(ToneMap::Log, &Palette::named("fire")?))
            },
        )
        .param("method", "IIM: q ↦ ±√(q − c), random branch")
        .param("c", format!("{c}"))
        .param("points", points.to_string())
        .param("projection", "(r, i) plane")
        .param("tone", "log, fire")
        .describe(
            "The points of the 4D Julia set of q² + c projected on the (r, i) plane: with a \
             j component in c the set is no longer the complex one, and its shadow fills in.",
        ),
    );
    entries
}

/// The Buddhabrot family (issue 3): densities of Mandelbrot orbits, rotated a quarter turn.
fn orbit_densities() -> Vec<Entry> {
    let samples = 20_000_000;
    let view = || -> Result<Viewport, fractal_core::Error> {
        Viewport::new(Complex64::new(-0.4, 0.0), 2.8, HEIGHT, HEIGHT)?
            .with_rotation(std::f64::consts::FRAC_PI_2)
    };
    let base = move || -> Result<Buddhabrot, fractal_core::Error> {
        Buddhabrot::new(view()?)
            .with_samples(samples)?
            .with_seed(1)
            .with_iterations(20, 1000)
    };
    vec![
        Entry::new("buddhabrot", "The Buddhabrot", move || {
            Ok(base()?.render(ToneMap::Gamma(2.2), &Palette::named("grey")?))
        })
        .param("orbits", "escaping, 20 ≤ n ≤ 1000")
        .param("samples", "20 000 000 uniform in [−2, 2]²")
        .param("tone", "gamma 2.2, grey")
        .describe(
            "Every escaping orbit of z ↦ z² + c adds its points to a histogram: the density \
             of the orbits, not of the parameters, traces the figure of a seated Buddha.",
        ),
        Entry::new("nebulabrot", "The Nebulabrot", move || {
            Ok(Nebulabrot::new_with_limits(base()?, [5000, 500, 50])?
                .render(ToneMap::Gamma(2.2))?)
        })
        .param(
            "orbits",
            "escaping, limits 5000 / 500 / 50 into red / green / blue",
        )
        .param("samples", "20 000 000 uniform in [−2, 2]²")
        .param("tone", "gamma 2.2 per channel")
        .describe("Three Buddhabrots of the same samples with three iteration limits, as RGB."),
    ]
}

/// Strange attractors as densities (issue 3).
fn attractors() -> Vec<Entry> {
    let sampling = || {
        AttractorSampling::default()
            .with_orbits(64)
            .and_then(|s| s.with_points_per_orbit(400_000))
    };
    let clifford = Clifford::default();
    let lorenz = Lorenz::default();
    vec![
        Entry::new("clifford", "A Clifford attractor", move || {
            let view = Viewport::new(Complex64::new(-0.2, 0.0), 4.2, WIDTH, HEIGHT)?;
            let palette = Palette::named("fire")?;
            Ok(render_attractor(
                &clifford,
                &view,
                &sampling()?,
                ToneMap::Log,
                &palette,
            )?)
        })
        .param(
            "map",
            "x' = sin(a y) + c cos(a x), y' = sin(b x) + d cos(b y)",
        )
        .param(
            "a, b, c, d",
            format!(
                "{}, {}, {}, {}",
                clifford.a(),
                clifford.b(),
                clifford.c(),
                clifford.d()
            ),
        )
        .param("points", "64 orbits × 400 000")
        .param("tone", "log, fire")
        .describe("Clifford Pickover's map with the classic parameters, as a log density."),
        Entry::new("lorenz", "The Lorenz attractor", move || {
            let view = Viewport::new(Complex64::new(0.0, 25.0), 55.0, WIDTH, HEIGHT)?;
            let palette = Palette::named("ocean")?;
            Ok(render_attractor(
                &lorenz,
                &view,
                &sampling()?,
                ToneMap::Gamma(2.2),
                &palette,
            )?)
        })
        .param("system", "σ = 10, ρ = 28, β = 8/3, RK4")
        .param("projection", "(x, z)")
        .param("points", "64 orbits × 400 000")
        .param("tone", "gamma 2.2, ocean")
        .describe("The butterfly of Lorenz (1963), integrated with classical Runge–Kutta."),
    ]
}

/// Signed distance fields (issue 5): a CSG scene, the 3D fractals, clouds and a mesh.
fn sdf() -> Vec<Entry> {
    use examples::sdf::{
        FractalKind, csg_camera, csg_region, csg_solids, rasterise_mesh, render_cloud_layer,
        render_fractal,
    };
    let mut entries =
        vec![
        Entry::with_gpu(
            "sdf-csg",
            "Constructive solid geometry, ray marched",
            || {
                let scene = fractal_sdf::Scene::new(examples::sdf::csg_scene())?;
                let settings = examples::sdf::csg_settings();
                Ok(fractal_sdf::render(&scene, &csg_camera()?, &settings, WIDTH, HEIGHT)?)
            },
            |gpu| {
                let scene = fractal_sdf::Scene::new(examples::sdf::csg_scene())?;
                let settings = examples::sdf::csg_settings();
                let renderer = fractal_gpu::SceneRenderer::new(gpu, &scene)?;
                Ok(renderer.render(&csg_camera()?, &settings, WIDTH, HEIGHT)?)
            },
        )
        .param("figure", "(rounded cube ∩ sphere) − three crossed cylinders")
        .param(
            "around it",
            "sphere ∪ₖ torus (k = 0.06), a twisted box, 7 repeated octahedra, a capsule, a plane",
        )
        .param(
            "marcher",
            "sphere tracing, over-relaxation ω = 1.5 with fallback, pixel-footprint stop",
        )
        .param(
            "shading",
            "Blinn–Phong, 2 lights, soft shadows (k = 16), 5-tap AO, fog, Reinhard",
        )
        .describe("fractal-sdf's runtime scene graph rendered in 4×4 ray packets."),
    ];
    for kind in FractalKind::ALL {
        let title = match kind {
            FractalKind::Mandelbulb => "The Mandelbulb, ray marched",
            FractalKind::Mandelbox => "The Mandelbox, ray marched",
            FractalKind::Menger => "The Menger sponge, ray marched",
            FractalKind::Sierpinski => "The Sierpinski tetrahedron, ray marched",
            FractalKind::Julia => "A quaternion Julia set, ray marched",
        };
        entries.push(
            Entry::new(format!("{}-3d", kind.name()), title, move || {
                render_fractal(kind, WIDTH, HEIGHT)
            })
            .param("fractal", format!("{kind:?}"))
            .param("estimator", "fractal-core's distance estimate, f32")
            .param("colouring", "orbit trap through a cosine palette")
            .param("shading", "Blinn–Phong, 2 lights, soft shadows, AO")
            .describe("fractal-core's distance estimator as a fractal-sdf node."),
        );
    }
    entries.push(
        Entry::new("clouds", "Volumetric clouds", || {
            render_cloud_layer(7, 0.65, WIDTH, HEIGHT)
        })
        .param(
            "density",
            "5-octave FBM of Perlin noise, coverage 0.65, height profile",
        )
        .param(
            "light",
            "Beer–Lambert, single scattering, Henyey–Greenstein g = 0.7, 6-step light march",
        )
        .param("view march", "80 steps through the layer")
        .describe("An FBM cloud layer between heights 8 and 13, lit by a low sun."),
    );
    entries.push(
        Entry::new("sdf-mesh", "The CSG solids, marching cubes", || {
            let solids = csg_solids();
            let region = csg_region();
            let mesh = fractal_sdf::Mesher::new(fractal_sdf::MeshAlgorithm::MarchingCubes)
                .with_chunks(64)
                .mesh_parallel(&solids, region, [240, 92, 160])?;
            rasterise_mesh(
                &mesh,
                &csg_camera()?,
                glam::Vec3::new(0.85, 0.45, 0.2),
                WIDTH,
                HEIGHT,
            )
        })
        .param(
            "mesher",
            "marching cubes, 240 × 92 × 160 cells, empty space skipped",
        )
        .param("chunks", "64³ cells, welded")
        .param(
            "picture",
            "z-buffer rasteriser, flat shading with triangle edges",
        )
        .describe("The solids of the CSG scene as a triangle mesh, as `mesh` writes to OBJ."),
    );
    entries
}

/// L-systems, IFS and flames (issue 6): a 2D plant, a 3D tree, the fern, the dragon and a
/// flame.
fn lsys() -> Vec<Entry> {
    use examples::lsys::{render_2d, render_flame, render_ifs, render_tree, shipped_grammar};
    use fractal_lsys::{FlamePreset, Preset2};
    vec![
        Entry::new("plant-2d", "A bracketed plant (ABOP figure 1.24f)", || {
            render_2d(&shipped_grammar("plant-1.24f")?, None, WIDTH, HEIGHT)
        })
        .param("grammar", "ω: X; X → F−[[X]+X]+F[+X]−X, F → FF")
        .param("derivation", "n = 5, δ = 22.5°")
        .param("turtle", "2D, anti-aliased strokes")
        .describe("examples/grammars/plant-1.24f.lsys, derived and drawn by the 2D turtle."),
        Entry::new("tree-3d", "A bush in 3D (ABOP figure 1.25)", || {
            render_tree(&shipped_grammar("bush-1.25")?, None, 1.0, WIDTH, HEIGHT)
        })
        .param("grammar", "examples/grammars/bush-1.25.lsys")
        .param(
            "turtle",
            "3D frame H, L, U; ! thins, ' changes colour, { } leaves",
        )
        .param(
            "mesh",
            "generalised cylinders, fewer sides on thin branches",
        )
        .param("picture", "z-buffer rasteriser, flat shading")
        .describe("The 3D turtle's branches meshed as tubes and its leaves as polygons."),
        Entry::new("fern", "Barnsley's fern, chaos game", || {
            render_ifs(Preset2::Fern, 8_000_000, WIDTH, HEIGHT)
        })
        .param("maps", "Barnsley's four, p = 0.01, 0.85, 0.07, 0.07")
        .param("points", "8 000 000, seed 1, 20 discarded")
        .param("colour", "by the last map applied, log density")
        .describe("The published coefficients of Fractals Everywhere."),
        Entry::new("dragon", "The Heighway dragon, chaos game", || {
            render_ifs(Preset2::HeighwayDragon, 8_000_000, WIDTH, HEIGHT)
        })
        .param("maps", "z ↦ (1 + i)z/2, z ↦ 1 − (1 − i)z/2")
        .param("points", "8 000 000, seed 1")
        .param("colour", "by map, log density")
        .describe("Two similarities of ratio 1/√2: the two halves of the dragon in two colours."),
        Entry::new("flame", "A fractal flame", || {
            render_flame(
                FlamePreset::SierpinskiSpherical,
                20_000_000,
                "fire",
                WIDTH,
                HEIGHT,
            )
        })
        .param(
            "functions",
            "three linear Sierpinski maps and a spherical rotation",
        )
        .param("iterations", "20 000 000, seed 1")
        .param("tone", "log density, gamma 2.2, fire palette")
        .describe("Draves and Reckase's algorithm, with colour blending c ← (c + cᵢ)/2."),
    ]
}

/// Procedural noise and terrain (issue 4).
fn noise() -> Vec<Entry> {
    vec![
        Entry::new("noise", "Every noise kernel and fractal sum", || {
            examples::noise::noise_sheet(1, 160)
        })
        .param(
            "rows",
            "kernels; Worley outputs and metrics; sums of simplex noise; warps, tiling, reference",
        )
        .param("tiles", examples::noise::SHEET_TILES.join(", "))
        .param("mapping", "each tile's documented range to black…white")
        .param("seed", "1")
        .describe("A contact sheet of fractal-noise, five tiles to a row in the order listed."),
        Entry::new("terrain", "Terrain from Algorithm 2", || {
            let field = examples::noise::terrain_field(1, 400.0, 6, 1.8)?;
            examples::noise::terrain_image(&field, 640, 1536.0, 36.0)
        })
        .param(
            "height",
            "120 · r(n): n = Σₖ simplex(p·2ᵏ/400)·0.5ᵏ / Σₖ 0.5ᵏ, six octaves (Algorithm 2)",
        )
        .param("redistribution", "power curve, exponent 1.8")
        .param(
            "shading",
            "Lambert from the analytic gradient, light from the north-west",
        )
        .param("extent", "1536 × 1536 world units")
        .describe("A heightmap coloured by height, hill-shaded with the analytic normals."),
        Entry::new("caves", "Caves in a voxel world", || {
            examples::noise::cave_slices(1, 640, 200, 3, 16.0)
        })
        .param("density", "60 · FBM₄(p/128) + (0 − y), solid where ≥ 0")
        .param(
            "caves",
            "tubes: max(|c(q)|, |c(q + Δ)|) < 0.12, c a 2-octave FBM",
        )
        .param("slices", "3 vertical (x, y) planes, 16 units apart in z")
        .describe("Vertical slices of a 3D density carved by a second noise; caves in black."),
    ]
}

fn main() -> Result<(), Report> {
    let cli = Cli::parse();
    let mut entries = entries()?;
    if cli.list {
        for e in &entries {
            println!("{:<16} {}", e.name, e.title);
        }
        return Ok(());
    }
    if !cli.only.is_empty() {
        if let Some(unknown) = cli
            .only
            .iter()
            .find(|n| !entries.iter().any(|e| &e.name == *n))
        {
            let names: Vec<&str> = entries.iter().map(|e| e.name.as_str()).collect();
            return Err(format!(
                "no gallery entry named `{unknown}` (entries: {})",
                names.join(", ")
            )
            .into());
        }
        entries.retain(|e| cli.only.contains(&e.name));
    }
    let backend = if cli.cpu {
        Backend::Cpu
    } else {
        Backend::preferred()
    };
    let start = std::time::Instant::now();
    let index = render_all(&entries, &cli.out_dir, backend)?;
    println!(
        "gallery of {} pictures written in {:.1} s: {}",
        entries.len(),
        start.elapsed().as_secs_f64(),
        index.display()
    );
    Ok(())
}
