#![doc = include_str!("../README.md")]
//!
//! ## Feature flags
#![doc = document_features::document_features!()]
#![cfg_attr(docsrs, feature(doc_cfg))]
#![doc(test(attr(deny(warnings))))]

mod error;
mod flame;
mod grammar;
mod ifs;
mod turtle;
mod word;

pub use error::{Error, Position};
pub use word::{Module, SymbolIter, SymbolSlice, Word};

pub use grammar::{
    DEFAULT_ANGLE, DEFAULT_MAX_BYTES, DEFAULT_MAX_MODULES, DEFAULT_MAX_STEPS, Derivation, LSystem,
    LSystemKind, Limits, MAX_EXPR_DEPTH, MAX_FORMAL_PARAMS, MAX_GRAMMAR_BYTES, MAX_MODULE_PARAMS,
    MAX_PRODUCTIONS, ModuleBuf, Symbols,
};

pub use turtle::{
    Bounds2, Bounds3, CylinderSettings, Drawing2, Drawing3, Frame3, Instance, InstanceSpec,
    Interpreter2, Interpreter3, MAX_DEPTH, MAX_INSTANCES, MAX_MESH_TRIANGLES, MAX_MESH_VERTICES,
    MAX_PALETTE_COLOURS, MAX_POLYGON_VERTICES, MAX_SEGMENTS, MAX_SIDES, MAX_SVG_PRECISION, Mesh,
    Polygon2, Polygon3, Polyline2, Polyline3, RasterStyle, Segment2, Segment3, SideRule, SvgStyle,
    Tropism, Turtle2, Turtle3, TurtleLimits, TurtlePalette, TurtleSettings2, TurtleSettings3,
    TurtleState2, TurtleState3,
};

pub use ifs::{
    CHAOS_CHUNK, ChaosSettings, Collage, DEFAULT_TRANSIENT, Ifs2, Ifs3, MAX_BITMAP_ITERATIONS,
    MAX_CHAOS_POINTS, MAX_COLLAGE_POINTS, MAX_DETERMINISTIC_POINTS, MAX_MAP_DENSITY_BINS, MAX_MAPS,
    MAX_RENDER_POINTS, MAX_TRANSIENT, MapDensity, PROBABILITY_TOLERANCE, Preset2, Preset3,
    SINGULAR_PROBABILITY_FLOOR, collage_distance, collage_distance_3d, hausdorff_distance,
    hausdorff_distance_3d, map_colours,
};

pub use flame::{
    FLAME_CHUNK, FLAME_PALETTE_ENTRIES, Flame, FlameFunction, FlameHistogram, FlamePreset,
    FlameSettings, FlameStats, MAX_FLAME_BINS, MAX_VARIATION_TERMS, Variation,
};
