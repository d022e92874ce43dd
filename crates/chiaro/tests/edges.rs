//! Edges and line views: which edges are drawn, that they are seen exactly
//! where their edge is (never lost in the surface they lie on, never
//! through a surface in front), hidden-line and wireframe styles, dashes,
//! and the SVG drawing.

mod common;

use chiaro::geometry::edges::NO_FACE;
use chiaro::output::svg_text;
use chiaro::Renderer;
use chiaro::RgbImage;
use common::image::{count_pixels, pixel_at};
use common::snippets::{ortho_from_z, AMBIENT};
use common::{load, pixel, pool};
use glam::{Vec2, Vec3};

/// The pixel position of world point `p` in the renderer's image.
fn project(r: &Renderer, p: Vec3) -> Vec2 {
    r.to_pixel(p).expect("in front of the camera")
}

/// Points one pixel apart along a → b, leaving out `margin` pixels at each end.
fn points_along(a: Vec2, b: Vec2, margin: f32) -> Vec<Vec2> {
    let len = (b - a).length();
    let n = (len - 2.0 * margin).max(0.0) as usize;
    (0..n).map(|i| a + (b - a) * ((margin + i as f32 + 0.5) / len)).collect()
}

/// Fraction of the points whose pixel satisfies `is_line`.
fn fraction_on(img: &RgbImage, points: &[Vec2], is_line: impl Fn(Vec3) -> bool) -> f32 {
    let hits = points.iter().filter(|p| is_line(pixel_at(img, **p))).count();
    if points.is_empty() {
        return 1.0;
    }
    hits as f32 / points.len() as f32
}

const UNIT_CUBE_ISO: &str = r#"
[image]
width = 320
height = 320
samples = 4
[camera]
eye = [3.0, 3.0, 3.0]
target = [0.0, 0.0, 0.0]
projection = "orthographic"
view_height = 2.4
[render]
style = "hidden-line"
edges = "feature"
[[objects]]
shape = "box"
"#;

/// The 12 edges of the unit box at the origin, and whether each is seen
/// from (1, 1, 1): it is hidden when both its faces look away, i.e. when it
/// touches the corner (−½, −½, −½).
fn cube_edges() -> Vec<(Vec3, Vec3, bool)> {
    let corner = |i: u32| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32) - 0.5;
    let mut edges = Vec::new();
    for i in 0..8u32 {
        for bit in [1, 2, 4] {
            if i & bit == 0 {
                let j = i | bit;
                edges.push((corner(i), corner(j), i != 0));
            }
        }
    }
    edges
}

/// A black line of width 1 covers the pixel holding a point of it by at
/// least 1 − √½ (its centre is at most √½ px from the line).
fn dark(c: Vec3) -> bool {
    c.max_element() < 0.75
}

#[test]
fn hidden_line_cube_draws_its_nine_visible_edges_and_none_of_the_three_hidden() {
    let r = load(UNIT_CUBE_ISO, &[]);
    let img = r.render().expect("renders").0;
    let edges = cube_edges();
    assert_eq!(edges.iter().filter(|e| e.2).count(), 9);
    for (a, b, seen) in edges {
        let points = points_along(project(&r, a), project(&r, b), 4.0);
        let on = fraction_on(&img, &points, dark);
        if seen {
            assert_eq!(on, 1.0, "visible edge {a} → {b}: only {on} of its pixels drawn");
        } else {
            assert_eq!(on, 0.0, "hidden edge {a} → {b}: {on} of its pixels drawn");
        }
    }
    // A drawing: white where there is no line.
    assert_eq!(pixel(&img, 5, 5), Vec3::ONE);
    assert_eq!(pixel(&img, 190, 130), Vec3::ONE, "inside a face");
}

#[test]
fn dashed_hidden_edges_are_drawn_in_dashes_and_faint_ones_lighter() {
    let r = load(UNIT_CUBE_ISO, &["render.hidden_edges=\"dashed\""]);
    let img = r.render().expect("renders").0;
    for (a, b, seen) in cube_edges().into_iter().filter(|e| !e.2) {
        let points = points_along(project(&r, a), project(&r, b), 4.0);
        let on = fraction_on(&img, &points, dark);
        // Dashes of 6 on 4 off: 60 % of the length, give or take the ends.
        assert!((0.5..0.7).contains(&on), "hidden edge {a} → {b} dashed over {on} of its length");
        let _ = seen;
    }
    let r = load(UNIT_CUBE_ISO, &["render.hidden_edges=\"faint\""]);
    let img = r.render().expect("renders").0;
    for (a, b, _) in cube_edges().into_iter().filter(|e| !e.2) {
        let points = points_along(project(&r, a), project(&r, b), 4.0);
        let faint = |c: Vec3| c.max_element() < 0.97 && c.min_element() > 0.5;
        assert_eq!(fraction_on(&img, &points, faint), 1.0, "hidden edge {a} → {b} drawn faint all along");
    }
}

#[test]
fn svg_of_the_cube_holds_exactly_its_visible_and_hidden_segments() {
    let r = load(UNIT_CUBE_ISO, &["render.hidden_edges=\"dashed\""]);
    let (drawing, _) = r.render_drawing().expect("a line view");
    let svg = svg_text(&drawing);
    assert!(svg.starts_with("<?xml") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("stroke-dasharray=\"6 4\""));
    let edges = cube_edges();
    for visible in [true, false] {
        let paths: Vec<_> = drawing.paths.iter().filter(|p| p.visible == visible).collect();
        let expected: Vec<_> = edges.iter().filter(|e| e.2 == visible).collect();
        assert_eq!(paths.len(), expected.len(), "visible = {visible}");
        for (a, b, _) in expected {
            let (pa, pb) = (project(&r, *a), project(&r, *b));
            let found = paths.iter().any(|p| {
                let (s, e) = (p.points[0], *p.points.last().unwrap());
                p.points.len() == 2
                    && ((s.distance(pa) < 0.01 && e.distance(pb) < 0.01) || (s.distance(pb) < 0.01 && e.distance(pa) < 0.01))
            });
            assert!(found, "no path for edge {a} → {b} (visible = {visible})");
        }
    }
    let group = |id: &str| {
        let start = svg.find(&format!("<g id=\"{id}\"")).expect("group");
        svg[start..].split("</g>").next().unwrap().matches("<path").count()
    };
    assert_eq!((group("visible"), group("hidden")), (9, 3));
}

#[test]
fn a_shaded_view_has_no_vector_drawing() {
    let r = load(UNIT_CUBE_ISO, &["render.style=\"shaded\""]);
    let e = r.render_drawing().expect_err("refused").to_string();
    assert!(e.contains("render.style"), "{e}");
}

/// The end of a `[render]` table: edges drawn in red, over the blue-green
/// material m.
const RED_ON_TEAL: &str = "edge_color = [1.0, 0.0, 0.0]\n[materials.m]\ncolor = [0.0, 0.5, 0.5]\n";

/// A box whose every edge, the face diagonals included, is drawn in red
/// over a blue-green surface.
fn all_edges_box(size: Vec3, eye: Vec3, view_height: f32) -> String {
    format!(
        r#"
[image]
width = 256
height = 256
[camera]
eye = [{ex}, {ey}, {ez}]
target = [0.0, 0.0, 0.0]
projection = "orthographic"
view_height = {view_height}
[render]
edges = "all"
edge_color = [1.0, 0.0, 0.0]
[materials.m]
color = [0.0, 0.6, 0.6]
{AMBIENT}[[objects]]
shape = "box"
size = [{sx}, {sy}, {sz}]
material = "m"
"#,
        ex = eye.x,
        ey = eye.y,
        ez = eye.z,
        sx = size.x,
        sy = size.y,
        sz = size.z
    )
}

/// The edges of the renderer's (convex) first mesh that are seen from
/// direction `eye` (orthographic): those with a face towards the eye,
/// the diagonals of the box's faces included.
fn seen_edges(r: &Renderer, eye: Vec3) -> Vec<(Vec3, Vec3)> {
    let draw = r.drawn(0).expect("object 0 is drawn");
    let mesh = draw.mesh;
    let faces_eye = |f: u32| {
        f != NO_FACE && {
            let [a, b, c] = mesh.triangles[f as usize].map(|i| mesh.positions[i as usize]);
            (b - a).cross(c - a).dot(eye) > 1e-3 * (b - a).cross(c - a).length() * eye.length()
        }
    };
    let graph = draw.edges.expect("edges are drawn");
    graph
        .edges
        .iter()
        .filter(|e| faces_eye(e.faces[0]) || faces_eye(e.faces[1]))
        .map(|e| (mesh.positions[e.ends[0] as usize], mesh.positions[e.ends[1] as usize]))
        .collect()
}

#[test]
fn edges_on_coplanar_and_crease_faces_are_drawn_at_every_pixel_at_any_zoom_and_angle() {
    // The surface has no red: any red is the edge's coverage (at least 1 − √½).
    let red = |c: Vec3| c.x > 0.25;
    // A 1 mm cube and a 355.6 × 3.175 mm plate, near and far, from several sides.
    let cases =
        [(Vec3::splat(1.0), 2.0), (Vec3::splat(1.0), 8.0), (Vec3::new(355.6, 3.175, 355.6), 600.0), (Vec3::new(355.6, 3.175, 355.6), 60.0)];
    let eyes = [Vec3::new(3.0, 2.0, 1.0), Vec3::new(-1.0, 4.0, 2.5), Vec3::new(0.3, 1.0, -3.0), Vec3::new(2.0, 0.2, 2.0)];
    for (size, view_height) in cases {
        for eye in eyes {
            let eye = eye * size.max_element();
            let r = load(&all_edges_box(size, eye, view_height), &[]);
            let img = r.render().expect("renders").0;
            let mut checked = 0;
            for (a, b) in seen_edges(&r, eye) {
                let points: Vec<Vec2> = points_along(project(&r, a), project(&r, b), 2.0)
                    .into_iter()
                    .filter(|p| p.x >= 1.0 && p.y >= 1.0 && p.x < 255.0 && p.y < 255.0)
                    .collect();
                checked += points.len();
                let on = fraction_on(&img, &points, red);
                assert_eq!(on, 1.0, "size {size}, zoom {view_height}, eye {eye}: edge {a} → {b} drawn at {on} of its pixels");
            }
            assert!(checked > 100, "size {size}, zoom {view_height}, eye {eye}: only {checked} edge pixels in view");
        }
    }
}

#[test]
fn an_edge_behind_another_object_is_absent() {
    let scene = &format!(
        r#"
[image]
width = 200
height = 200
{camera}[render]
edges = "feature"
{RED_ON_TEAL}{AMBIENT}[[objects]]
shape = "box"
size = [2.0, 2.0, 0.2]
material = "m"
position = [0.0, 0.0, 1.0]
[[objects]]
shape = "box"
size = [1.0, 1.0, 1.0]
material = "m"
position = [0.3, 0.2, -1.0]
rotation = [20.0, 30.0, 0.0]
"#,
        camera = ortho_from_z(4.0)
    );
    let img = common::render(scene, &[]);
    // The front plate covers pixels 50..150; inside its outline no red at all.
    for y in 53..147 {
        for x in 53..147 {
            let c = pixel(&img, x, y);
            assert!(c.x < 0.05, "an edge of the box behind shows through at ({x}, {y}): {c}");
        }
    }
    // Without the plate the box's edges are there.
    let img = common::render(scene, &["objects.0.scale=0.001"]);
    let reds = (53..147).flat_map(|y| (53..147).map(move |x| (x, y))).filter(|&(x, y)| pixel(&img, x, y).x > 0.5).count();
    assert!(reds > 200, "the box's edges are drawn when nothing is in front: {reds} px");
}

#[test]
fn silhouette_of_a_sphere_is_its_outline_circle() {
    let scene = &format!(
        r#"
[image]
width = 200
height = 200
samples = 4
{camera}[render]
edges = "silhouette"
{RED_ON_TEAL}{AMBIENT}[[objects]]
shape = "sphere"
radius = 1.0
segments = 128
material = "m"
"#,
        camera = ortho_from_z(3.0)
    );
    let img = common::render(scene, &[]);
    let radius_px = 200.0 / 3.0;
    let centre = Vec2::splat(100.0);
    let mut around = 0;
    for y in 0..200 {
        for x in 0..200 {
            let c = pixel(&img, x, y);
            let d = (Vec2::new(x as f32 + 0.5, y as f32 + 0.5) - centre).length();
            if c.x > 0.3 {
                assert!((d - radius_px).abs() < 2.0, "silhouette pixel ({x}, {y}) at {d} px from the centre, radius {radius_px}");
            }
        }
    }
    for i in 0..360 {
        let a = (i as f32).to_radians();
        let p = centre + Vec2::new(a.cos(), a.sin()) * radius_px;
        let near = (0..9).map(|k| pixel(&img, (p.x as i32 + k % 3 - 1) as u32, (p.y as i32 + k / 3 - 1) as u32).x);
        around += usize::from(near.fold(0.0, f32::max) > 0.5);
    }
    assert_eq!(around, 360, "the outline is closed");
}

#[test]
fn feature_edges_of_a_cylinder_are_its_rims_not_its_facets() {
    let scene = &format!(
        r#"
[image]
width = 200
height = 200
{camera}[render]
style = "wireframe"
edges = "feature"
[[objects]]
shape = "cylinder"
radius = 1.0
height = 2.0
segments = 48
"#,
        camera = ortho_from_z(3.0)
    );
    // Seen from the side, the rims are two horizontal lines at y = ±1.
    let img = common::render(scene, &[]);
    let bg = pixel(&img, 0, 0);
    let row_hits = |y: u32| (40..160).filter(|&x| pixel(&img, x, y) != bg).count();
    let (top, bottom) = ((100.0 - 200.0 / 3.0) as u32, (100.0 + 200.0 / 3.0) as u32);
    assert!(row_hits(top) > 110 || row_hits(top - 1) > 110, "top rim");
    assert!(row_hits(bottom) > 110 || row_hits(bottom - 1) > 110, "bottom rim");
    // No facet lines between them (48 segments meet at 7.5°, under edge_angle).
    for y in top + 3..bottom - 3 {
        assert_eq!(row_hits(y), 0, "row {y} has lines");
    }
    // With edges = "all", facet lines appear, and a wireframe shows the back ones too.
    let all = common::render(scene, &["render.edges=\"all\""]);
    let lines = (40..160).filter(|&x| pixel(&all, x, 100) != bg).count();
    assert!(lines >= 20, "{lines} facet lines crossing the middle row");
}

#[test]
fn edges_are_the_same_on_one_thread_and_many() {
    let scene =
        format!("{}\n[[lights]]\ntype = \"point\"\nposition = [3.0, 4.0, 5.0]\n", all_edges_box(Vec3::ONE, Vec3::new(2.0, 1.5, 1.0), 2.5));
    let many = common::render(&scene, &["render.edges=[\"feature\", \"silhouette\"]", "image.width=301", "image.height=203"]);
    let pool = pool(1);
    let one =
        pool.install(|| common::render(&scene, &["render.edges=[\"feature\", \"silhouette\"]", "image.width=301", "image.height=203"]));
    assert_eq!(one, many);
    let lines = pool.install(|| load(UNIT_CUBE_ISO, &["render.hidden_edges=\"dashed\""]).render_drawing().unwrap().0);
    assert_eq!(lines, load(UNIT_CUBE_ISO, &["render.hidden_edges=\"dashed\""]).render_drawing().unwrap().0);
}

#[test]
fn an_object_can_leave_its_edges_out() {
    let scene = all_edges_box(Vec3::ONE, Vec3::new(2.0, 1.5, 1.0), 2.5);
    let img = common::render(&scene, &["objects.0.edges=\"none\""]);
    let reds = count_pixels(&img, |p| p[0] > 120 && p[1] < 60);
    assert_eq!(reds, 0);
}

#[test]
fn bad_edge_settings_are_one_line_errors() {
    for (set, expect) in [
        ("render.edges=\"creases\"", "unknown value `creases`"),
        ("render.edges=[\"feature\", 3]", "render.edges"),
        ("render.style=\"sketch\"", "render.style"),
        ("render.edge_width=0", "render.edge_width"),
        ("render.edge_width=1000", "render.edge_width"),
        ("render.hidden_edges=true", "render.hidden_edges"),
        ("render.edge_angle=-5", "render.edge_angle"),
        ("objects.0.edges=\"wobbly\"", "objects.0.edges"),
    ] {
        let e = common::parse(UNIT_CUBE_ISO, &[set]).expect_err(set).to_string();
        assert!(e.contains(expect) && !e.contains('\n'), "{set}: {e}");
    }
}

/// Two unit squares side by side along x, each of two triangles, meeting at
/// x = 0: the right one flat (`folded` false) or turned down by 90°; with
/// `face_ids` when given. Seen from above and in front, as a hidden-line drawing.
fn two_squares(folded: bool, face_ids: Option<&str>) -> String {
    let right = if folded { "[0, -1, -0.5], [0, -1, 0.5]" } else { "[1, 0, -0.5], [1, 0, 0.5]" };
    let ids = face_ids.map_or(String::new(), |ids| format!("face_ids = {ids}\n"));
    format!(
        r#"
[image]
width = 240
height = 240
samples = 4
[camera]
eye = [2.0, 2.5, 3.0]
target = [0.0, -0.2, 0.0]
projection = "orthographic"
view_height = 3.0
[render]
style = "hidden-line"
edges = "feature"
[[objects]]
shape = "mesh"
positions = [[-1, 0, -0.5], [-1, 0, 0.5], [0, 0, 0.5], [0, 0, -0.5], {right}]
triangles = [[0, 1, 2], [0, 2, 3], [3, 2, 5], [3, 5, 4]]
{ids}"#
    )
}

/// The fraction of the shared edge x = 0, y = 0 drawn.
fn shared_edge_drawn(scene: &str) -> f32 {
    let r = load(scene, &[]);
    let img = r.render().expect("renders").0;
    let (a, b) = (project(&r, Vec3::new(0.0, 0.0, -0.5)), project(&r, Vec3::new(0.0, 0.0, 0.5)));
    fraction_on(&img, &points_along(a, b, 4.0), dark)
}

#[test]
fn where_a_mesh_names_its_model_faces_the_feature_edges_are_exactly_the_edges_between_them() {
    // Without face ids the crease angle decides: a 90° fold is a feature, a flat join is not.
    assert!(shared_edge_drawn(&two_squares(true, None)) > 0.9);
    assert!(shared_edge_drawn(&two_squares(false, None)) < 0.1);
    // With them, two faces meeting flat (a B-rep edge between tangent faces) have their edge ...
    assert!(shared_edge_drawn(&two_squares(false, Some("[0, 0, 1, 1]"))) > 0.9);
    // ... and a fold inside one face (a coarse tessellation of a curved face) has none.
    assert!(shared_edge_drawn(&two_squares(true, Some("[4, 4, 4, 4]"))) < 0.1);
    // The diagonals, inside a face, are never drawn; the outline always is.
    let r = load(&two_squares(false, Some("[0, 0, 1, 1]")), &[]);
    let img = r.render().expect("renders").0;
    let diagonal = points_along(project(&r, Vec3::new(-1.0, 0.0, -0.5)), project(&r, Vec3::new(0.0, 0.0, 0.5)), 6.0);
    assert!(fraction_on(&img, &diagonal, dark) < 0.1);
    let outline = points_along(project(&r, Vec3::new(-1.0, 0.0, 0.5)), project(&r, Vec3::new(1.0, 0.0, 0.5)), 4.0);
    assert!(fraction_on(&img, &outline, dark) > 0.9);
}

#[test]
fn face_ids_are_checked_and_written_back() {
    let e = common::parse(&two_squares(false, Some("[0, 1]")), &[]).expect_err("refused").to_string();
    assert!(e.contains("face_ids") && e.contains("2 items for 4 triangles"), "{e}");
    let e = common::parse(&two_squares(false, Some("[0, -1, 0, 0]")), &[]).expect_err("refused").to_string();
    assert!(e.contains("face_ids.1"), "{e}");
    let text = common::scene(&two_squares(false, Some("[0, 0, 1, 1]")), &[]).to_toml();
    assert!(text.contains("face_ids = [0, 0, 1, 1]"), "{text}");
    let again = common::scene(&text, &[]);
    assert_eq!(again.to_toml(), text);
    // A section cut and a spherical projection's seam split make triangles; each keeps its face.
    let cut = [
        "sections=[{ normal = [1, 0, 0], point = [0.5, 0, 0] }]",
        "objects.0.material=\"m\"",
        "materials.m.texture={ pattern = \"checker\" }",
        "materials.m.uv=\"spherical\"",
    ];
    let r = load(&two_squares(false, Some("[0, 0, 1, 1]")), &cut);
    let mesh = r.drawn(0).expect("drawn").mesh;
    assert!(mesh.triangles.len() > 4, "{} triangles", mesh.triangles.len());
    assert_eq!(mesh.face_ids.len(), mesh.triangles.len());
    for (t, &f) in mesh.face_ids.iter().enumerate() {
        let x = mesh.triangles[t].iter().map(|&i| mesh.positions[i as usize].x).sum::<f32>() / 3.0;
        assert_eq!(f, u32::from(x > 0.0), "triangle {t} at x = {x}");
    }
}
