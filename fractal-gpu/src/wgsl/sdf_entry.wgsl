// The entry points of a compiled scene (fractal-gpu's sdf.rs appends this after the
// library and the scene's generated functions, which define `scene_distance`).
//
//   scene_grid    one invocation per point of a tile of z-slices of a grid: the point
//                 from the coordinate table (binding 2: the x, then y, then z coordinates,
//                 as `Grid3::coordinate` rounds them) and its distance, written x fastest
//                 (binding 1);
//   scene_points  one invocation per point of a tile of a point list (binding 4, three f32
//                 per point), its distance written to binding 1.

// Twin of fractal-gpu's `SdfGridParams` (layout.rs).
struct SdfGridParams {
    // Points along x, y and z of the whole grid.
    nx: u32,
    ny: u32,
    nz: u32,
    // The first z-slice of this dispatch and the slices in it.
    z_start: u32,
    z_count: u32,
    // Always 0: read into `sdf_noise_zero` (sdf.wgsl).
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

// Twin of fractal-gpu's `SdfPointParams` (layout.rs).
struct SdfPointParams {
    // The points in this dispatch.
    count: u32,
    // Always 0: read into `sdf_noise_zero` (sdf.wgsl).
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> sdf_grid: SdfGridParams;
@group(0) @binding(1) var<storage, read_write> sdf_distances: array<f32>;
@group(0) @binding(2) var<storage, read> sdf_coordinates: array<f32>;
@group(0) @binding(3) var<uniform> sdf_point_params: SdfPointParams;
@group(0) @binding(4) var<storage, read> sdf_points: array<f32>;

@compute @workgroup_size(8, 8, 1)
fn scene_grid(@builtin(global_invocation_id) id: vec3<u32>) {
    sdf_noise_zero = sdf_grid._pad0;
    let nx = sdf_grid.nx;
    let ny = sdf_grid.ny;
    if id.x >= nx || id.y >= ny || id.z >= sdf_grid.z_count {
        return;
    }
    let k = sdf_grid.z_start + id.z;
    let p = vec3<f32>(
        sdf_coordinates[id.x],
        sdf_coordinates[nx + id.y],
        sdf_coordinates[nx + ny + k],
    );
    sdf_distances[id.x + nx * (id.y + ny * id.z)] = scene_distance(p);
}

@compute @workgroup_size(64, 1, 1)
fn scene_points(@builtin(global_invocation_id) id: vec3<u32>) {
    sdf_noise_zero = sdf_point_params._pad0;
    if id.x >= sdf_point_params.count {
        return;
    }
    let i = 3u * id.x;
    let p = vec3<f32>(sdf_points[i], sdf_points[i + 1u], sdf_points[i + 2u]);
    sdf_distances[id.x] = scene_distance(p);
}
