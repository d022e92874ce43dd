//! The built-in demo scene, rendered by `chiaro render` when no scene is
//! given: its TOML text (`DEMO_SCENE_TOML`) and the parsed `Scene`.

use super::model::Scene;
use super::parse::{parse_scene, SceneFormat};
use crate::Result;
use std::path::Path;

/// Curved objects on a floor, one per shading algorithm, under an ambient
/// light and two point lights. It uses no files, so it renders anywhere.
pub const DEMO_SCENE_TOML: &str = r#"# chiaro demo scene: the three shading algorithms side by side.
#
#   sphere  flat     few segments, so every facet shows as one constant colour
#   cone    gouraud  intensities computed at the vertices and interpolated
#   teapot  phong    normals interpolated, the model evaluated at every pixel
#   torus   gouraud  the highlight smears and breaks along the coarse rings
#   glass   phong    a transparent sphere (opacity 0.35) over the floor
#
# The key light casts shadows; the floor is a checker texture.
#
# y is up; the floor is the plane y = 0; every object stands on it.

[image]
width = 960
height = 540
samples = 4                      # anti-aliased edges

[camera]
eye = [0.6, 3.2, 8.4]            # in front, a little above and to the right
target = [0.0, 0.7, 0.0]         # about half way up the teapot
fov = 34.0                       # vertical, degrees

[render]
shading = "phong"                # objects without their own `shading`

[shadows]
method = "map"                   # depth maps from the light, filtered
softness = 1.5                   # filter radius in texels

# Lights: a dim ambient term, a warm white key light above left, a cool fill
# light low on the right so the shadowed sides are not flat.
[[lights]]
type = "ambient"
intensity = [0.15, 0.15, 0.15]

[[lights]]
type = "point"
position = [-4.0, 7.0, 6.0]
intensity = [0.85, 0.83, 0.8]
shadows = true

[[lights]]
type = "point"
position = [6.0, 3.5, 3.0]
intensity = [0.3, 0.33, 0.4]

# Materials: plastics with white highlights, and a metal whose highlights
# take its own colour.
[materials.red_plastic]
color = [0.75, 0.08, 0.06]
ks = 0.6
shininess = 60.0

[materials.gold]
color = [0.85, 0.62, 0.2]
ka = 0.2
kd = 0.6
ks = 0.8
shininess = 40.0
specular_color = [1.0, 0.85, 0.5]

[materials.blue]
color = [0.15, 0.3, 0.8]
ks = 0.5
shininess = 30.0

[materials.green]
color = [0.2, 0.6, 0.25]
ks = 0.4
shininess = 20.0

[materials.glass]
color = [0.75, 0.85, 0.95]
ks = 0.9
shininess = 120.0
opacity = 0.35

[materials.floor]
kd = 0.7
ks = 0.05                        # nearly matte
shininess = 4.0
texture = { pattern = "checker", scale = 6.0, colors = [[0.82, 0.82, 0.8], [0.6, 0.6, 0.6]] }
uv_scale = [1.5, 1.0]            # square checks on the 12 × 8 floor

# The floor: 12 × 8 units, centred under the objects.
[[objects]]
shape = "plane"
size = [12.0, 8.0]
material = "floor"

# The Utah teapot, base at y = 0, about 6 × 3 units before scaling.
[[objects]]
shape = "teapot"
segments = 12
material = "red_plastic"
shading = "phong"
position = [0.35, 0.0, -0.3]
rotation = [0.0, -25.0, 0.0]     # spout towards the viewer's right
scale = 0.5

# A sphere with few segments: flat shading shows every facet.
[[objects]]
shape = "sphere"
radius = 0.75
segments = 16
material = "blue"
shading = "flat"
position = [-2.5, 0.75, 0.8]     # centre at y = radius: it rests on the floor

# A cone, back left: Gouraud shading on a smooth surface.
[[objects]]
shape = "cone"
radius = 0.55
height = 1.7
segments = 32
material = "green"
shading = "gouraud"
position = [-1.9, 0.85, -1.6]    # centred on its origin: lift by height / 2

# A gold torus standing on its rim, front right, turned towards the camera.
[[objects]]
shape = "torus"
radius = 0.6
tube = 0.22
segments = 32
material = "gold"
shading = "gouraud"
position = [2.35, 0.82, 0.9]     # y = radius + tube
rotation = [90.0, -35.0, 0.0]    # ring stood up (about x), then turned (about y)

# A glass sphere in front, between the flat sphere and the teapot.
[[objects]]
shape = "sphere"
radius = 0.45
segments = 64
material = "glass"
position = [-0.9, 0.45, 1.9]
"#;

/// The built-in demo scene, with `overrides` (`PATH=VALUE`) applied.
pub fn demo_scene(overrides: &[String]) -> Result<Scene> {
    parse_scene(DEMO_SCENE_TOML, SceneFormat::Toml, Path::new("."), "demo scene", overrides)
}
