//! The words of the scene format for each choice (`shading = "phong"`),
//! one table per kind: the parser reads them, the writer and the command
//! line spell values with them, so every name is written once.

use super::model::*;

pub const OUTPUTS: [(&str, OutputEncoding); 2] = [("linear", OutputEncoding::Linear), ("srgb", OutputEncoding::Srgb)];

pub const PROJECTIONS: [(&str, Projection); 2] = [("perspective", Projection::Perspective), ("orthographic", Projection::Orthographic)];

pub const TRANSPARENCIES: [(&str, Transparency); 2] = [("sorted", Transparency::Sorted), ("screen-door", Transparency::ScreenDoor)];

pub const SHADINGS: [(&str, Shading); 3] = [("flat", Shading::Flat), ("gouraud", Shading::Gouraud), ("phong", Shading::Phong)];

pub const STYLES: [(&str, LineStyle); 3] =
    [("shaded", LineStyle::Shaded), ("wireframe", LineStyle::Wireframe), ("hidden-line", LineStyle::HiddenLine)];

pub const HIDDEN_EDGES: [(&str, HiddenEdges); 3] =
    [("none", HiddenEdges::None), ("dashed", HiddenEdges::Dashed), ("faint", HiddenEdges::Faint)];

pub const EDGE_MODES: [(&str, EdgeModes); 5] = [
    ("none", EdgeModes::NONE),
    ("all", EdgeModes::ALL),
    ("feature", EdgeModes::FEATURE),
    ("silhouette", EdgeModes::SILHOUETTE),
    ("boundary", EdgeModes::BOUNDARY),
];

pub const SHADOW_METHODS: [(&str, ShadowMethod); 2] = [("map", ShadowMethod::Map), ("ray", ShadowMethod::Ray)];

pub const SPECULAR_MODELS: [(&str, SpecularModel); 2] = [("phong", SpecularModel::Phong), ("blinn", SpecularModel::Blinn)];

pub const SPECULAR_WEIGHTS: [(&str, SpecularWeight); 2] = [("constant", SpecularWeight::Constant), ("fresnel", SpecularWeight::Fresnel)];

pub const UV_PROJECTIONS: [(&str, UvProjection); 5] = [
    ("mesh", UvProjection::Mesh),
    ("planar", UvProjection::Planar),
    ("box", UvProjection::Box),
    ("cylindrical", UvProjection::Cylindrical),
    ("spherical", UvProjection::Spherical),
];

pub const WRAPS: [(&str, TextureWrap); 3] =
    [("repeat", TextureWrap::Repeat), ("clamp", TextureWrap::Clamp), ("mirror", TextureWrap::Mirror)];

pub const FILTERS: [(&str, TextureFilter); 3] =
    [("nearest", TextureFilter::Nearest), ("bilinear", TextureFilter::Bilinear), ("trilinear", TextureFilter::Trilinear)];

pub const PATTERNS: [(&str, PatternKind); 3] =
    [("checker", PatternKind::Checker), ("grid", PatternKind::Grid), ("stripes", PatternKind::Stripes)];

pub const NORMAL_MODES: [(&str, NormalMode); 6] = [
    ("average", NormalMode::Average),
    ("area", NormalMode::Area),
    ("angle", NormalMode::Angle),
    ("file", NormalMode::File),
    ("exact", NormalMode::Exact),
    ("flat", NormalMode::Flat),
];
