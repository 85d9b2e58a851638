//! Every shader parses and validates with naga (no adapter needed), and every uniform and
//! record struct has the same layout in Rust and in WGSL.

use fractal_gpu::layout::{ColourParams, EscapeParams, EscapeRecord};
use fractal_gpu::wgsl;

fn module(source: &str) -> naga::Module {
    naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)))
}

#[test]
fn every_shader_parses_and_validates() {
    for (name, source) in wgsl::ALL {
        let m = module(source);
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&m)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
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
            sample_size, roots),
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
