//! Pieces of scene text that many test scenes share, and eq. 7 in closed
//! form for the lights and material of `LIT`.

use glam::Vec3;

/// `[image]` of `width` × `height` pixels on a black background.
pub fn black_image(width: u32, height: u32) -> String {
    format!("[image]\nwidth = {width}\nheight = {height}\nbackground = [0, 0, 0]\n")
}

/// `[camera]` looking straight down −y at the origin from y = 10,
/// orthographic and `view_height` units high: image x is +x, image y is +z.
pub fn ortho_from_y(view_height: f32) -> String {
    format!("[camera]\neye = [0, 10, 0]\ntarget = [0, 0, 0]\nup = [0, 0, -1]\nprojection = \"orthographic\"\nview_height = {view_height}\n")
}

/// `[camera]` looking along −z at the origin from z = 10, orthographic and
/// `view_height` units high: image x is +x, image y is −y.
pub fn ortho_from_z(view_height: f32) -> String {
    format!("[camera]\neye = [0, 0, 10]\ntarget = [0, 0, 0]\nprojection = \"orthographic\"\nview_height = {view_height}\n")
}

/// Clipping planes about the origin for the cameras above (two `[camera]` keys).
pub const NEAR_FAR: &str = "near = 1\nfar = 20\n";

/// One ambient light of intensity 1 (Ia = 1).
pub const AMBIENT: &str = "[[lights]]\ntype = \"ambient\"\nintensity = [1, 1, 1]\n";

/// Material `name` of colour `c` and opacity `k` that shows C under `AMBIENT`
/// alone (Ka = 1, Kd = Ks = 0).
pub fn flat_material(name: &str, c: [f32; 3], k: f32) -> String {
    format!("[materials.{name}]\ncolor = [{}, {}, {}]\nka = 1\nkd = 0\nks = 0\nopacity = {k}\n", c[0], c[1], c[2])
}

/// An ambient light (0.2), a directional one along (−1, −1, −2) of
/// (0.9, 0.8, 0.7), and material m: C = (0.8, 0.5, 0.3), Ka 0.3, Kd 0.6, Ks 0.5, n = 20.
pub const LIT: &str = r#"[[lights]]
type = "ambient"
intensity = [0.2, 0.2, 0.2]
[[lights]]
type = "directional"
direction = [-1, -1, -2]
intensity = [0.9, 0.8, 0.7]
[materials.m]
color = [0.8, 0.5, 0.3]
ka = 0.3
kd = 0.6
ks = 0.5
shininess = 20
"#;

/// Eq. 7 for the lights and material of `LIT` with colour `c`, at unit
/// normal n seen from v, clamped to 1; `lit` false leaves the ambient term
/// alone (in shadow).
pub fn eq7(c: Vec3, n: Vec3, v: Vec3, lit: bool) -> Vec3 {
    let il = Vec3::new(0.9, 0.8, 0.7);
    eq7_split(c, n, v, lit, il, il)
}

/// `eq7` with the directional light's diffuse intensity `il_d` in the
/// diffuse term and its specular intensity `il_s` in the specular one.
pub fn eq7_split(c: Vec3, n: Vec3, v: Vec3, lit: bool, il_d: Vec3, il_s: Vec3) -> Vec3 {
    let (ka, kd, ks, shininess) = (0.3, 0.6, 0.5, 20.0f32);
    let ia = Vec3::splat(0.2);
    let l = -Vec3::new(-1.0, -1.0, -2.0).normalize();
    let mut i = ia * ka * c;
    let n_dot_l = n.dot(l);
    if lit && n_dot_l > 0.0 {
        let r = 2.0 * n_dot_l * n - l;
        i += il_d * kd * c * n_dot_l + il_s * ks * r.dot(v).max(0.0).powf(shininess);
    }
    i.min(Vec3::ONE)
}
