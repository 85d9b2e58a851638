//! Every shader parses and validates with naga (no adapter needed), and every uniform and
//! record struct has the same layout in Rust and in WGSL.

mod common;

use fractal_gpu::layout::{ColourParams, EscapeParams, EscapeRecord};
use fractal_gpu::layout::{NoiseAxis, NoiseField, NoiseParams};
use fractal_gpu::wgsl;

fn module(source: &str) -> naga::Module {
    naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)))
}

#[test]
fn every_shader_parses_and_validates() {
    for (name, source) in wgsl::ALL {
        common::validate(name, source);
    }
}

/// `(name, offset)` of each named field of a `#[repr(C)]` struct, in declaration order.
macro_rules! fields {
    ($ty:ty; $($f:ident),* $(,)?) => {
        (
            size_of::<$ty>(),
            vec![$((stringify!($f), core::mem::offset_of!($ty, $f))),*],
        )
    };
}

/// Checks that the WGSL struct `name` in `source` has exactly these fields at these offsets
/// and this size.
fn same_layout(source: &str, name: &str, (size, fields): (usize, Vec<(&str, usize)>)) {
    let m = module(source);
    let (members, span) = m
        .types
        .iter()
        .find_map(|(_, t)| match &t.inner {
            naga::TypeInner::Struct { members, span } if t.name.as_deref() == Some(name) => {
                Some((members.clone(), *span))
            }
            _ => None,
        })
        .unwrap_or_else(|| panic!("no struct {name} in the shader"));
    let wgsl: Vec<(String, usize)> = members
        .iter()
        .map(|m| (m.name.clone().unwrap_or_default(), m.offset as usize))
        .collect();
    let rust: Vec<(String, usize)> = fields.iter().map(|(n, o)| (n.to_string(), *o)).collect();
    assert_eq!(rust, wgsl, "{name}: fields and offsets");
    assert_eq!(size, span as usize, "{name}: size");
}

#[test]
fn escape_params_match_their_wgsl_layout() {
    same_layout(
        wgsl::ESCAPE,
        "EscapeParams",
        fields!(EscapeParams; center_hi, center_lo, rotation, julia_c, relaxation, pixel_size,
            r2, power, power_minus_one, width, height, supersample, max_iterations, family,
            flags, exact_power, root_count, row_start, row_count, bailout, degree, tolerance2,
            sample_size, zero, _pad0, _pad1, _pad2, roots),
    );
}

#[test]
fn colour_params_match_their_wgsl_layout() {
    same_layout(
        wgsl::ESCAPE,
        "ColourParams",
        fields!(ColourParams; scheme, palette, stop_count, _pad, density, offset, thickness,
            shading, interior, cosine, stops),
    );
}

#[test]
fn escape_records_match_their_wgsl_layout() {
    same_layout(
        wgsl::ESCAPE,
        "EscapeRecord",
        fields!(EscapeRecord; iterations, outcome, valid, smooth_count, distance, _pad, z, dz),
    );
}

#[test]
fn noise_params_match_their_wgsl_layout() {
    same_layout(
        wgsl::NOISE,
        "NoiseParams",
        fields!(NoiseParams; width, height, depth, row_start, row_count, iterations, zero, _pad,
            noise, warp),
    );
}

#[test]
fn noise_fields_match_their_wgsl_layout() {
    same_layout(
        wgsl::NOISE,
        "NoiseField",
        fields!(NoiseField; kernel, sum, octaves, stream, key, metric, output, radius, near,
            scale, bound, inverse_bound, offset, weight_gain, norm, weight, amplitude,
            displacement),
    );
}

#[test]
fn noise_axes_match_their_wgsl_layout() {
    same_layout(
        wgsl::NOISE,
        "NoiseAxis",
        fields!(NoiseAxis; offset, step, skew_offset, skew_step),
    );
}

#[test]
fn fractal3d_params_match_their_wgsl_layout() {
    use fractal_gpu::layout::Fractal3dParams;
    same_layout(
        wgsl::FRACTAL3D,
        "Fractal3dParams",
        fields!(Fractal3dParams; kind, iterations, flags, plane_count, c, shift, r2, early2, rho,
            level, ln_degree, power, power_minus_one, slice, limit, min2, fix2, k_min, safety,
            scale, attractor, bail2, shape, shape_size, _pad0, _pad1, rows, planes, offsets, nx,
            ny, nz, z_start, z_count, _pad2, _pad3, _pad4),
    );
}

#[test]
fn density_params_match_their_wgsl_layout() {
    use fractal_gpu::layout::DensityParams;
    same_layout(
        wgsl::DENSITY,
        "DensityParams",
        fields!(DensityParams; center, axis, half_size, width, height, kind, flags, first_lo,
            first_hi, count, steps, last_item, last_steps, transient, seed_lo, seed_hi,
            min_iterations, map_count, bins, r2, radius, region, coefficients, start, limits,
            spread, _pad0, _pad1, _pad2),
    );
}

#[test]
fn ifs_maps_match_their_wgsl_layout() {
    use fractal_gpu::layout::IfsMap;
    same_layout(
        wgsl::DENSITY,
        "IfsMap",
        fields!(IfsMap; m, t, threshold, _pad),
    );
}

mod scenes;

/// A compiled scene's full source, for the layouts of the structs of its entry points.
fn scene_source() -> String {
    use fractal_sdf::{IntoNode, Scene, sphere};
    let scene = Scene::new(sphere(1.0).into_node()).expect("a valid scene");
    fractal_gpu::compile_scene(&scene)
        .expect("a sphere compiles")
        .source()
        .to_owned()
}

#[test]
fn sdf_grid_params_match_their_wgsl_layout() {
    use fractal_gpu::layout::SdfGridParams;
    same_layout(
        &scene_source(),
        "SdfGridParams",
        fields!(SdfGridParams; nx, ny, nz, z_start, z_count, _pad0, _pad1, _pad2),
    );
}

#[test]
fn sdf_point_params_match_their_wgsl_layout() {
    use fractal_gpu::layout::SdfPointParams;
    same_layout(
        &scene_source(),
        "SdfPointParams",
        fields!(SdfPointParams; count, _pad0, _pad1, _pad2),
    );
}

/// Every fixed scene (together every node kind the compiler supports) compiles to a module
/// that naga parses and validates, with its two entry points and `scene_distance`.
#[test]
fn generated_scene_shaders_parse_and_validate() {
    let all = scenes::every_kind();
    for (name, scene) in &all {
        let shader = fractal_gpu::compile_scene(scene).unwrap_or_else(|e| panic!("{name}: {e}"));
        let source = shader.source();
        let m = common::validate(name, source);
        let entries: Vec<&str> = m.entry_points.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(entries, ["scene_grid", "scene_points"], "{name}");
        assert!(
            m.functions
                .iter()
                .any(|(_, f)| f.name.as_deref() == Some("scene_distance")),
            "{name}"
        );
        assert!(source.starts_with(wgsl::SDF), "{name}");
        assert!(shader.functions().ends_with("}\n"), "{name}");
    }
    eprintln!("{} generated scene shaders validated", all.len());
}

/// A ray marcher's full source, for the layouts of its uniform.
fn raymarch_source() -> String {
    use fractal_sdf::{IntoNode, Scene, sphere};
    let scene = Scene::new(sphere(1.0).into_node()).expect("a valid scene");
    fractal_gpu::compile_raymarch(&scene)
        .expect("a sphere compiles")
        .source()
        .to_owned()
}

#[test]
fn raymarch_params_match_their_wgsl_layout() {
    use fractal_gpu::layout::RaymarchParams;
    same_layout(
        &raymarch_source(),
        "RaymarchParams",
        fields!(RaymarchParams; eye, forward, right, up, bounds_min, bounds_max, background,
            fog_colour, palette_a, palette_b, palette_c, palette_d, width, height, row_start,
            row_count, max_steps, colour_mode, flags, light_count, tan_half, max_distance,
            epsilon, footprint, omega, lipschitz, normal_step, ambient, specular, shininess,
            shadow_softness, shadow_min_t, shadow_max_t, shadow_max_steps, shadow_epsilon,
            ao_taps, ao_start, ao_step, ao_strength, ao_falloff, fog_density, steps_scale, tone,
            exposure, inv_gamma, bound_flags, _pad0, _pad1, lights),
    );
}

#[test]
fn raymarch_lights_match_their_wgsl_layout() {
    use fractal_gpu::layout::RaymarchLight;
    same_layout(
        &raymarch_source(),
        "RaymarchLight",
        fields!(RaymarchLight; vector, colour, kind, intensity, _pad0, _pad1),
    );
}
