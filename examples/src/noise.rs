//! The pictures of fractal-noise, shared by the `noise`, `terrain` and `caves` examples and
//! the gallery: a contact sheet of every kernel and fractal sum, a hill-shaded terrain map
//! with its chunked mesh, and slices of a voxel world with caves.
//!
//! Each picture is made on a [`NoiseBackend`]: its noise fields are filled by fractal-noise on
//! the CPU or by fractal-gpu's noise kernels, and the rest (colouring, shading, combining
//! fields, meshing) is the same code on the CPU either way. The functions without `_on`
//! are the CPU pictures.

use std::error::Error;
use std::path::Path;

use fractal_core::{Gradient, Palette, RgbaImage, to_rgba8};
use fractal_gpu::GpuNoise;
use fractal_noise::{
    Billow, CaveParams, CaveShape, Caves, ChunkLayout, ChunkManager, Fbm, Grid, HeightField,
    Hybrid, Metric, Noise, NoiseExt, NoiseGradient, Octaves, Periodic, Perlin, Redistribution,
    ReferencePerlin, Ridged, Simplex, TerrainDensity, TerrainMesh, TerrainParams, Turbulence,
    Value, ValueCubic, Warp, White, Worley, WorleyOutput, mesh_chunks, write_obj,
};

use crate::gpu::NoiseBackend;

type Res<T> = Result<T, Box<dyn Error>>;

/// One tile of the contact sheet: a name and the noise's values over the tile.
struct Tile {
    name: &'static str,
    values: Vec<f32>,
    /// The documented range the values are mapped from.
    range: [f32; 2],
}

/// The grid of a `size`² tile spanning `cells` lattice cells (sample centres).
fn tile_grid(size: usize, cells: f64) -> Res<Grid<2>> {
    let step = cells / size as f64;
    Ok(Grid::new(
        [0.5 * step, 0.5 * step],
        [step, step],
        [size, size],
    )?)
}

/// Fills a `size`² tile spanning `cells` lattice cells of `noise` on `backend`, whose values
/// lie in `range`.
fn tile<N: GpuNoise<2> + Noise<2> + Sync>(
    backend: NoiseBackend,
    name: &'static str,
    noise: &N,
    size: usize,
    cells: f64,
    range: [f32; 2],
) -> Res<Tile> {
    Ok(Tile {
        name,
        values: backend.fill(noise, &tile_grid(size, cells)?)?,
        range,
    })
}

/// [`tile`] on the CPU, for the noises fractal-gpu does not mirror (periodic lattices and
/// reference Perlin).
fn cpu_tile<N: Noise<2> + Sync>(
    name: &'static str,
    noise: &N,
    size: usize,
    cells: f64,
    range: [f32; 2],
) -> Res<Tile> {
    Ok(Tile {
        name,
        values: noise.fill_grid_par(&tile_grid(size, cells)?),
        range,
    })
}

fn signed<N: Noise<2>>(noise: &N) -> [f32; 2] {
    let b = noise.bound();
    [-b, b]
}

fn positive<N: Noise<2>>(noise: &N) -> [f32; 2] {
    [0.0, noise.bound()]
}

/// The names of the sheet's tiles, row by row (five to a row).
pub const SHEET_TILES: [&str; 20] = [
    "Perlin",
    "simplex",
    "value",
    "cubic value",
    "white",
    "Worley F1",
    "Worley F2",
    "Worley F2 − F1",
    "Worley F1, Manhattan",
    "Worley F1, Chebyshev",
    "FBM (simplex)",
    "ridged multifractal",
    "billow",
    "turbulence",
    "hybrid multifractal",
    "domain warp",
    "fractal warp (FBM field)",
    "iterated warp",
    "periodic Perlin, 2 × 2 tiles",
    "reference Perlin (z = 0)",
];

/// The tiles of [`SHEET_TILES`] that are filled on the CPU even on the GPU backend:
/// fractal-gpu does not mirror periodic lattices or reference Perlin.
pub const CPU_ONLY_TILES: [&str; 2] = ["periodic Perlin, 2 × 2 tiles", "reference Perlin (z = 0)"];

/// A contact sheet: one `tile`² square per kernel and fractal sum, five to a row, in the
/// order of [`SHEET_TILES`], each mapped from its documented range to grey.
///
/// # Errors
/// A tile size of 0 or one too large for an image.
pub fn noise_sheet(seed: u64, tile_size: usize) -> Res<RgbaImage> {
    noise_sheet_on(seed, tile_size, NoiseBackend::Cpu)
}

/// [`noise_sheet`] with its tiles filled on `backend` (but [`CPU_ONLY_TILES`] on the CPU).
///
/// # Errors
/// A tile size of 0 or one too large for an image; on the GPU, fractal-gpu's errors.
pub fn noise_sheet_on(seed: u64, tile_size: usize, backend: NoiseBackend) -> Res<RgbaImage> {
    let b = backend;
    let s = tile_size;
    let cells = 6.0;
    let octaves = Octaves::new(6)?;
    let fbm = Fbm::new(Simplex::new(seed), octaves);
    let ridged = Ridged::new(Simplex::new(seed), octaves);
    let billow = Billow::new(Simplex::new(seed), octaves);
    let turbulence = Turbulence::new(Simplex::new(seed), octaves);
    let hybrid = Hybrid::new(Simplex::new(seed), octaves)?;
    let worley = Worley::new(seed);
    let warp = Warp::new(Simplex::new(seed), Simplex::new(seed + 1), 0.6)?;
    let fractal_warp = Warp::new(fbm, Fbm::new(Simplex::new(seed + 2), Octaves::new(4)?), 1.2)?;
    let iterated = Warp::iterated(
        fbm,
        Fbm::new(Simplex::new(seed + 3), Octaves::new(4)?),
        1.0,
        2,
    )?;
    let periodic = Periodic::new(Perlin::new(seed), [3, 3])?;
    let [hlo, hhi] = hybrid.range();
    let tiles = vec![
        tile(b, "Perlin", &Perlin::new(seed), s, cells, [-1.0, 1.0])?,
        tile(b, "simplex", &Simplex::new(seed), s, cells, [-1.0, 1.0])?,
        tile(b, "value", &Value::new(seed), s, cells, [-1.0, 1.0])?,
        tile(
            b,
            "cubic value",
            &ValueCubic::new(seed),
            s,
            cells,
            signed(&ValueCubic::new(seed)),
        )?,
        tile(b, "white", &White::new(seed), s, 32.0, [-1.0, 1.0])?,
        tile(b, "Worley F1", &worley, s, cells, positive(&worley))?,
        {
            let w = worley.with_output(WorleyOutput::F2);
            tile(b, "Worley F2", &w, s, cells, positive(&w))?
        },
        {
            let w = worley.with_output(WorleyOutput::F2MinusF1);
            tile(b, "Worley F2 − F1", &w, s, cells, positive(&w))?
        },
        {
            let w = worley.with_metric(Metric::Manhattan);
            tile(b, "Worley F1, Manhattan", &w, s, cells, positive(&w))?
        },
        {
            let w = worley.with_metric(Metric::Chebyshev);
            tile(b, "Worley F1, Chebyshev", &w, s, cells, positive(&w))?
        },
        tile(b, "FBM (simplex)", &fbm, s, cells / 2.0, [-0.75, 0.75])?,
        tile(
            b,
            "ridged multifractal",
            &ridged,
            s,
            cells / 2.0,
            positive(&ridged),
        )?,
        tile(b, "billow", &billow, s, cells / 2.0, signed(&billow))?,
        tile(b, "turbulence", &turbulence, s, cells / 2.0, [0.0, 0.75])?,
        tile(
            b,
            "hybrid multifractal",
            &hybrid,
            s,
            cells / 2.0,
            [hlo.max(-1.5), hhi.min(1.5)],
        )?,
        tile(b, "domain warp", &warp, s, cells, [-1.0, 1.0])?,
        tile(
            b,
            "fractal warp (FBM field)",
            &fractal_warp,
            s,
            cells / 2.0,
            [-0.75, 0.75],
        )?,
        tile(b, "iterated warp", &iterated, s, cells / 2.0, [-0.75, 0.75])?,
        cpu_tile(
            "periodic Perlin, 2 × 2 tiles",
            &periodic,
            s,
            6.0,
            [-1.0, 1.0],
        )?,
        cpu_tile(
            "reference Perlin (z = 0)",
            &ReferencePerlin::new(),
            s,
            cells,
            signed(&ReferencePerlin::new()),
        )?,
    ];
    debug_assert_eq!(
        tiles.iter().map(|t| t.name).collect::<Vec<_>>(),
        SHEET_TILES
    );
    let columns = 5;
    let gap = 4;
    let rows = tiles.len().div_ceil(columns);
    let width = columns * s + (columns + 1) * gap;
    let height = rows * s + (rows + 1) * gap;
    let mut rgba = vec![24u8; width * height * 4];
    for px in rgba.chunks_exact_mut(4) {
        px[3] = 255;
    }
    let grey = Palette::named("grey")?;
    for (n, t) in tiles.iter().enumerate() {
        let (x0, y0) = (
            gap + (n % columns) * (s + gap),
            gap + (n / columns) * (s + gap),
        );
        let [lo, hi] = t.range;
        for j in 0..s {
            for i in 0..s {
                let v = t.values[i + s * j];
                let u = ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
                let o = ((y0 + j) * width + x0 + i) * 4;
                rgba[o..o + 4].copy_from_slice(&to_rgba8(grey.sample(u)));
            }
        }
    }
    Ok(RgbaImage::from_rgba8(width as u32, height as u32, rgba)?)
}

/// The terrain of the `terrain` example and the gallery: Algorithm 2's fractal sum of
/// simplex noise (six octaves, amplitude × 0.5 and frequency × 2 per octave) with a power
/// redistribution that flattens the lowlands.
///
/// # Errors
/// Bad parameters (a non-finite or non-positive scale, octaves outside 1..=32).
pub fn terrain_field(
    seed: u64,
    scale: f64,
    octaves: u32,
    exponent: f32,
) -> Res<HeightField<Fbm<Simplex>>> {
    let field = HeightField::algorithm2(Simplex::new(seed), scale, octaves)?
        .with_amplitude(120.0)?
        .with_redistribution(Redistribution::power(exponent)?);
    Ok(field)
}

/// The height ramp: sea, beach, grass, forest, rock, snow (from low to high).
fn height_ramp() -> Res<Gradient> {
    Ok(Gradient::from_hex(&[
        0x0B2A4A, 0x1D5C8C, 0x3E8EB8, 0xD9C58F, 0x6EA24A, 0x3F7A35, 0x2C5A2A, 0x7A6E62, 0x9E958C,
        0xF4F4F6,
    ])?)
}

/// A `size`² map of `field` over `extent` world units centred on the origin, coloured by
/// height and hill-shaded from the analytic gradient (light from the north-west, 45° up).
/// Heights below `sea` (world units) are drawn as water, unshaded; the colour ramp spans the
/// field's documented range.
///
/// # Errors
/// A size of 0 or too large.
pub fn terrain_image<N: NoiseGradient<2> + Sync>(
    field: &HeightField<N>,
    size: usize,
    extent: f64,
    sea: f32,
) -> Res<RgbaImage> {
    let grid = terrain_grid(size, extent)?;
    let heights = field.fill_grid_par(&grid);
    shade_terrain(field, size, sea, &heights, |i, j| {
        field.sample_gradient(grid.point([i, j])).gradient
    })
}

/// The step, in lattice units of the field's base octave, of the central differences
/// [`terrain_image_on`] takes on the GPU: small enough that the truncation error of the
/// finest of six octaves (frequency 32) is about 0.7 % of its term, large enough that the
/// f32 rounding of the noise (≈ 6·10⁻⁸) makes ≈ 3·10⁻⁵ of the derivative.
pub const TERRAIN_GRADIENT_STEP: f64 = 1e-3;

/// [`terrain_image`] with the noise filled on `backend`. On the GPU, the heights are the
/// field's own (the noise filled on the GPU, then the field's redistribution, amplitude and
/// base on the CPU); the shading gradient is the field's chain rule (amplitude × the
/// redistribution's slope × frequency) applied to central differences of the noise,
/// [`TERRAIN_GRADIENT_STEP`] lattice units either side, filled on the GPU (fractal-gpu has no
/// gradient kernel), so the shading differs from the CPU's analytic one by a fraction of a
/// colour level.
///
/// # Errors
/// A size of 0 or too large; on the GPU, fractal-gpu's errors.
pub fn terrain_image_on<N: NoiseGradient<2> + GpuNoise<2> + Sync>(
    field: &HeightField<N>,
    size: usize,
    extent: f64,
    sea: f32,
    backend: NoiseBackend,
) -> Res<RgbaImage> {
    if !backend.is_gpu() {
        return terrain_image(field, size, extent, sea);
    }
    let grid = terrain_grid(size, extent)?;
    // The lattice coordinates the field samples its noise at: the world point times the
    // frequency.
    let f = field.frequency();
    let lattice = |dx: f64, dz: f64| -> Res<Grid<2>> {
        let (o, s) = (grid.origin(), grid.step());
        Ok(Grid::new(
            [o[0] * f + dx, o[1] * f + dz],
            [s[0] * f, s[1] * f],
            grid.size(),
        )?)
    };
    let h = TERRAIN_GRADIENT_STEP;
    let noise = backend.fill(field.noise(), &lattice(0.0, 0.0)?)?;
    let xp = backend.fill(field.noise(), &lattice(h, 0.0)?)?;
    let xm = backend.fill(field.noise(), &lattice(-h, 0.0)?)?;
    let zp = backend.fill(field.noise(), &lattice(0.0, h)?)?;
    let zm = backend.fill(field.noise(), &lattice(0.0, -h)?)?;
    let bound = field.noise().bound();
    let redistribution = field.redistribution();
    let (base, amplitude, f32_frequency) = (field.base(), field.amplitude(), f as f32);
    let heights: Vec<f32> = noise
        .iter()
        .map(|&n| base + amplitude * redistribution.apply(n, bound).0)
        .collect();
    shade_terrain(field, size, sea, &heights, |i, j| {
        let k = i + size * j;
        let slope = redistribution.apply(noise[k], bound).1;
        let scale = amplitude * slope;
        let d = |p: f32, m: f32| ((f64::from(p) - f64::from(m)) / (2.0 * h)) as f32;
        [
            scale * (d(xp[k], xm[k]) * f32_frequency),
            scale * (d(zp[k], zm[k]) * f32_frequency),
        ]
    })
}

/// The sample grid of a `size`² terrain map over `extent` world units centred on the origin.
fn terrain_grid(size: usize, extent: f64) -> Res<Grid<2>> {
    let step = extent / size as f64;
    let origin = -0.5 * extent + 0.5 * step;
    Ok(Grid::new([origin, origin], [step, step], [size, size])?)
}

/// Colours `heights` (a `size`² map) by height and hill-shades the land above `sea` with
/// the height gradient `gradient(i, j)`.
fn shade_terrain<N>(
    field: &HeightField<N>,
    size: usize,
    sea: f32,
    heights: &[f32],
    gradient: impl Fn(usize, usize) -> [f32; 2],
) -> Res<RgbaImage> {
    let [lo, hi] = field.range();
    let ramp = height_ramp()?;
    let light = {
        let l = [-1.0f32, core::f32::consts::SQRT_2, -1.0];
        let n = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
        l.map(|c| c / n)
    };
    let mut rgba = Vec::with_capacity(size * size * 4);
    for j in 0..size {
        for i in 0..size {
            let h = heights[i + size * j];
            let u = ((h - lo) / (hi - lo)).clamp(0.0, 1.0);
            let mut c = ramp.sample(u);
            if h > sea {
                let g = gradient(i, j);
                // normal = normalize(−∂h/∂x, 1, −∂h/∂z); y is up, z runs down the image.
                let n = [-g[0], 1.0, -g[1]];
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                let lambert =
                    ((n[0] * light[0] + n[1] * light[1] + n[2] * light[2]) / len).max(0.0);
                let shade = 0.35 + 0.8 * lambert;
                c = c.map(|x| x * shade);
            }
            rgba.extend_from_slice(&to_rgba8(c));
        }
    }
    Ok(RgbaImage::from_rgba8(size as u32, size as u32, rgba)?)
}

/// Meshes the chunks around the origin at the levels of detail the chunk manager picks for
/// an observer there, and writes them as one OBJ file. Returns the number of chunks and
/// triangles.
///
/// # Errors
/// Bad layout parameters or a file that cannot be written.
pub fn terrain_obj<H: NoiseGradient<2> + Sync>(
    field: &H,
    path: &Path,
    view: f64,
) -> Res<(usize, usize)> {
    let layout = ChunkLayout::new(65, 4.0, 3)?;
    let width = layout.width();
    let mut manager = ChunkManager::new(layout, view, &[width, 2.0 * width, 3.0 * width])?;
    let chunks = manager.update([0.0, 0.0])?.load().to_vec();
    let meshes: Vec<TerrainMesh> = mesh_chunks(field, manager.layout(), &chunks, [0.0, 0.0])?;
    let triangles = meshes.iter().map(|m| m.indices().len() / 3).sum();
    let file = std::fs::File::create(path)?;
    write_obj(std::io::BufWriter::new(file), &meshes)?;
    Ok((meshes.len(), triangles))
}

/// The terrain density and the caves carved out of it.
pub type CaveWorld = (TerrainDensity<Fbm<Perlin>>, Caves<Fbm<Perlin>>);

/// The voxel world of the `caves` example: a 4-octave Perlin FBM density over a height
/// gradient, carved by worm-like tube caves.
///
/// # Errors
/// Never with these constants (the constructors check their parameters).
pub fn cave_world(seed: u64) -> Res<CaveWorld> {
    let terrain = TerrainDensity::new(
        Fbm::new(Perlin::new(seed), Octaves::new(4)?),
        TerrainParams {
            amplitude: 60.0,
            frequency: 1.0 / 128.0,
            base_height: 0.0,
            height_gradient: 1.0,
        },
    )?;
    let caves = Caves::new(
        Fbm::new(Perlin::new(seed + 1), Octaves::new(2)?),
        CaveParams {
            frequency: 1.0 / 48.0,
            shape: CaveShape::Tubes { width: 0.12 },
            strength: 40.0,
        },
    )?;
    Ok((terrain, caves))
}

/// `slices` vertical cross-sections (x–y planes, y up) of the cave world, `z_step` apart,
/// each `width` × `height` pixels at one world unit per pixel, stacked top to bottom: sky,
/// rock shaded by depth, and the caves carved out of it.
///
/// # Errors
/// Sizes of 0 or too large.
pub fn cave_slices(
    seed: u64,
    width: usize,
    height: usize,
    slices: usize,
    z_step: f64,
) -> Res<RgbaImage> {
    cave_slices_on(seed, width, height, slices, z_step, NoiseBackend::Cpu)
}

/// The solid density and the carved density of `world` at the points of `grid`: on the
/// CPU fractal-noise's fills of the terrain and of the carved world; on the GPU the noise
/// fields of both (the terrain's FBM at its frequency, the caves' at theirs and, for tubes,
/// at [`Caves::TUBE_OFFSET`]) filled there and combined on the CPU with fractal-noise's
/// formulas.
fn cave_densities(
    world: &CaveWorld,
    grid: &Grid<3>,
    backend: NoiseBackend,
) -> Res<(Vec<f32>, Vec<f32>)> {
    let (terrain, caves) = world;
    if !backend.is_gpu() {
        let carved = (*terrain).carve(*caves);
        return Ok((terrain.fill_grid_par(grid), carved.fill_grid_par(grid)));
    }
    let (o, s) = (grid.origin(), grid.step());
    let lattice = |f: f64, shift: [f64; 3]| -> Res<Grid<3>> {
        Ok(Grid::new(
            core::array::from_fn(|a| o[a] * f + shift[a]),
            s.map(|x| x * f),
            grid.size(),
        )?)
    };
    let TerrainParams {
        amplitude,
        frequency,
        base_height,
        height_gradient,
    } = terrain.params();
    let n = backend.fill(terrain.noise(), &lattice(frequency, [0.0; 3])?)?;
    let [width, height, _] = grid.size();
    // fractal-noise's `TerrainDensity`: amplitude·n + (base − y)·gradient.
    let solid: Vec<f32> = n
        .iter()
        .enumerate()
        .map(|(k, &n)| {
            let y = grid.point([k % width, (k / width) % height, k / (width * height)])[1];
            amplitude * n + ((base_height - y) * height_gradient) as f32
        })
        .collect();
    let CaveParams {
        frequency,
        shape,
        strength,
    } = caves.params();
    let c = backend.fill(caves.noise(), &lattice(frequency, [0.0; 3])?)?;
    // fractal-noise's `Caves`, then `Carved`'s minimum (comparisons as written there, so
    // NaNs go the same way).
    let carve: Vec<f32> = match shape {
        CaveShape::Spaghetti { width } => c.iter().map(|c| strength * (c.abs() - width)).collect(),
        CaveShape::Tubes { width } => {
            let c2 = backend.fill(
                caves.noise(),
                &lattice(frequency, Caves::<()>::TUBE_OFFSET)?,
            )?;
            c.iter()
                .zip(&c2)
                .map(|(c, c2)| {
                    let (a, b) = (c.abs(), c2.abs());
                    strength * (if b > a { b } else { a } - width)
                })
                .collect()
        }
        CaveShape::Cheese { threshold } => c.iter().map(|c| strength * (threshold - c)).collect(),
    };
    let carved = solid
        .iter()
        .zip(&carve)
        .map(|(&d, &c)| if c < d { c } else { d })
        .collect();
    Ok((solid, carved))
}

/// [`cave_slices`] with the densities' noise filled on `backend`.
///
/// # Errors
/// Sizes of 0 or too large; on the GPU, fractal-gpu's errors.
pub fn cave_slices_on(
    seed: u64,
    width: usize,
    height: usize,
    slices: usize,
    z_step: f64,
    backend: NoiseBackend,
) -> Res<RgbaImage> {
    let world = cave_world(seed)?;
    let gap = 4;
    let total_h = slices * height + (slices - 1) * gap;
    let mut rgba = vec![255u8; width * total_h * 4];
    let rock = Gradient::from_hex(&[0x8C6A4A, 0x6B5240, 0x4A3C34, 0x2E2A2A])?;
    for s in 0..slices {
        let z = s as f64 * z_step;
        // Rows from the top of the image down: y from +0.4·height to −0.6·height.
        let top = (0.4 * height as f64).round();
        let grid = Grid::new(
            [-(width as f64) / 2.0, top, z],
            [1.0, -1.0, 1.0],
            [width, height, 1],
        )?;
        let (solid, with_caves) = cave_densities(&world, &grid, backend)?;
        let y0 = s * (height + gap);
        for j in 0..height {
            let y = top as f32 - j as f32;
            for i in 0..width {
                let k = i + width * j;
                let c = if solid[k] < 0.0 {
                    // Sky, lighter towards the horizon.
                    let t = (y / height as f32 + 0.5).clamp(0.0, 1.0);
                    [0.55 + 0.25 * (1.0 - t), 0.72 + 0.15 * (1.0 - t), 0.95]
                } else if with_caves[k] < 0.0 {
                    [0.05, 0.04, 0.05]
                } else {
                    let depth = (solid[k] / 80.0).clamp(0.0, 1.0);
                    rock.sample(depth)
                };
                let o = ((y0 + j) * width + i) * 4;
                rgba[o..o + 4].copy_from_slice(&to_rgba8(c));
            }
        }
        if s + 1 < slices {
            let o = (y0 + height) * width * 4;
            for px in rgba[o..o + gap * width * 4].chunks_exact_mut(4) {
                px.copy_from_slice(&[24, 24, 24, 255]);
            }
        }
    }
    Ok(RgbaImage::from_rgba8(width as u32, total_h as u32, rgba)?)
}
