//! Section planes: cuts and their caps, measured in the image against
//! closed forms (π r², the polygon of a plane through a cube, eq. 7 with the
//! plane's normal), on a real CAD part (solid caps, open holes), on open
//! meshes (no cap, one warning), with several planes, per object, without
//! caps, with shadows, and for any number of threads.

mod common;

use chiaro::Renderer;
use chiaro::RgbImage;
use common::image::{differing_channels, pixel_at};
use common::snippets::{black_image, eq7, ortho_from_z, AMBIENT, LIT, NEAR_FAR};
use common::{level, load, pixel, pool, render};
use glam::{Vec2, Vec3};

/// Where world point `p` lands in the image, in pixels (pixel centres at +½).
fn to_pixel(r: &Renderer, p: Vec3) -> Vec2 {
    r.to_pixel(p).expect("in front of the camera")
}

/// Caps in these scenes are green, blue or both; objects are red.
fn is_green(c: Vec3) -> bool {
    c.y > c.x + 0.05 && c.y > c.z + 0.05
}

fn is_blue(c: Vec3) -> bool {
    c.z > c.x + 0.05 && c.z > c.y + 0.05
}

fn mask(img: &RgbImage, keep: impl Fn(Vec3) -> bool) -> Vec<bool> {
    (0..img.height).flat_map(|y| (0..img.width).map(move |x| (x, y))).map(|(x, y)| keep(pixel(img, x, y))).collect()
}

/// The material of the objects in these scenes: red under flat ambient light.
const RED: &str = "[materials.m]\ncolor = [1, 0, 0]\nka = 0.5\nkd = 0.5\nks = 0\n";

/// An orthographic camera on +z looking down at the origin, 2.5 units of
/// image height on 400 pixels; flat ambient light; a red object, green caps.
fn top_view() -> String {
    format!("{}{}{NEAR_FAR}{AMBIENT}{RED}", black_image(400, 400), ortho_from_z(2.5))
}

const CUT_SPHERE: &str = r#"
[[objects]]
shape = "sphere"
radius = 1.0
segments = 256
material = "m"
[[sections]]
point = [0, 0, 0]
normal = [0, 0, 1]
cap_color = [0, 1, 0]
"#;

#[test]
fn a_sphere_cut_through_its_centre_shows_a_cap_of_area_pi_r_squared() {
    // Also mirrored (the cap's winding flips with the surface's) and Gouraud (vertices split by material).
    for overrides in [&[][..], &["objects.0.scale=[-1, 1, 1]"], &["render.shading=gouraud"]] {
        let r = load(&format!("{}{CUT_SPHERE}", top_view()), overrides);
        assert!(r.warnings().is_empty(), "{overrides:?}: warnings: {:?}", r.warnings());
        assert!(r.drawn(0).unwrap().closed, "{overrides:?}: a capped closed solid is still a closed solid");
        let img = r.render().expect("renders").0;
        let cap = mask(&img, is_green).iter().filter(|&&m| m).count() as f64;
        let radius_px = 400.0 / 2.5;
        let expected = std::f64::consts::PI * radius_px * radius_px;
        let error = (cap - expected) / expected;
        eprintln!("sphere cap {overrides:?}: {cap} px, π r² = {expected:.0} px, error {:.3}%", error * 100.0);
        assert!(error.abs() < 0.01, "{overrides:?}: cap area {cap} px vs π r² {expected:.0} px: {:.2}%", error * 100.0);
    }
}

#[test]
fn an_object_cut_away_entirely_draws_nothing() {
    let r = load(&format!("{}{CUT_SPHERE}", top_view()), &["sections.0.point=[0, 0, -2]"]);
    assert!(r.drawn(0).unwrap().mesh.triangles.is_empty() && r.warnings().is_empty());
    assert!(r.render().expect("renders").0.pixels.iter().all(|&c| c == 0), "only the background shows");
}

/// The polygon where the plane (point q, normal n) cuts the cube [−½, ½]³,
/// its corners in order around it.
fn plane_through_cube(q: Vec3, n: Vec3) -> Vec<Vec3> {
    let corner = |i: usize| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32) - 0.5;
    let mut points = Vec::new();
    for i in 0..8 {
        for axis in 0..3 {
            let j = i | (1 << axis);
            if j == i {
                continue;
            }
            let (a, b) = (corner(i), corner(j));
            let (da, db) = ((a - q).dot(n), (b - q).dot(n));
            if (da < 0.0) != (db < 0.0) {
                points.push(a + (b - a) * (da / (da - db)));
            }
        }
    }
    let centre = points.iter().sum::<Vec3>() / points.len() as f32;
    let u = (points[0] - centre).normalize();
    let v = n.cross(u);
    let angle = |p: &Vec3| (p - centre).dot(v).atan2((p - centre).dot(u));
    points.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
    points
}

fn inside(polygon: &[Vec2], p: Vec2) -> bool {
    let mut inside = false;
    for (i, &a) in polygon.iter().enumerate() {
        let b = polygon[(i + 1) % polygon.len()];
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    inside
}

fn distance_to_outline(polygon: &[Vec2], p: Vec2) -> f32 {
    (0..polygon.len())
        .map(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
            let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
            (a + (b - a) * t).distance(p)
        })
        .fold(f32::INFINITY, f32::min)
}

/// Mismatched pixels between the cap and the analytic polygon of the cut
/// of the unit box by the plane (q, n), and the farthest of them from its outline.
fn box_cap_mismatch(q: Vec3, n: Vec3) -> (usize, f32, usize) {
    let eye = q + 5.0 * n;
    let toml = format!(
        "{}[[objects]]\nshape = \"box\"\nmaterial = \"m\"\n[[sections]]\npoint = [{}, {}, {}]\nnormal = [{}, {}, {}]\ncap_color = [0, 1, 0]\n",
        top_view(),
        q.x, q.y, q.z, n.x, n.y, n.z
    );
    let camera = [format!("camera.eye=[{}, {}, {}]", eye.x, eye.y, eye.z), format!("camera.target=[{}, {}, {}]", q.x, q.y, q.z)];
    let r = load(&toml, &[camera[0].as_str(), camera[1].as_str(), "camera.view_height=2.0"]);
    assert!(r.warnings().is_empty(), "warnings: {:?}", r.warnings());
    assert!(r.drawn(0).unwrap().closed, "the capped box is still a closed solid");
    let polygon: Vec<Vec2> = plane_through_cube(q, n).iter().map(|&p| to_pixel(&r, p)).collect();
    let img = r.render().expect("renders").0;
    let (mut mismatched, mut worst, mut area) = (0, 0.0f32, 0);
    for y in 0..img.height {
        for x in 0..img.width {
            let centre = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let expected = inside(&polygon, centre);
            area += expected as usize;
            if expected != is_green(pixel(&img, x, y)) {
                mismatched += 1;
                worst = worst.max(distance_to_outline(&polygon, centre));
            }
        }
    }
    (mismatched, worst, area)
}

#[test]
fn a_box_cut_diagonally_shows_the_analytic_polygon() {
    let cuts = [
        ("oblique", Vec3::new(0.1, 0.05, -0.02), Vec3::new(1.0, 0.6, 0.3).normalize()),
        // Through two opposite edges: vertices and face diagonals lie on the plane.
        ("through edges", Vec3::ZERO, Vec3::new(1.0, -1.0, 0.0).normalize()),
    ];
    for (what, q, n) in cuts {
        let (mismatched, worst, area) = box_cap_mismatch(q, n);
        eprintln!(
            "box cap, {what}: {mismatched} of {area} pixels differ from the analytic polygon, the farthest {worst:.3} px from its outline"
        );
        assert!(worst <= 1.0, "{what}: a mismatched pixel lies {worst} px from the outline");
        assert!(area > 20_000, "{what}: the polygon covers {area} px");
    }
}

/// The CAD part (5 × 2.5 × 1.375 in, through-holes along z) cut at half its
/// height, seen from above: background black, part red, cap green.
fn part() -> String {
    format!(
        r#"
{image}[camera]
eye = [0, 0, 10]
target = [0, 0, 0.6875]
projection = "orthographic"
view_height = 3.0
{AMBIENT}{RED}[[objects]]
shape = "mesh"
file = "models/cad/trimesh_parts/featuretype.STL"
material = "m"
[[sections]]
point = [0, 0, 0.6875]
normal = [0, 0, 1]
cap_color = [0, 1, 0]
"#,
        image = black_image(700, 400)
    )
}

/// The connected regions (4-neighbours) of pixels where `open` holds that
/// do not reach the image's border: the holes of the cap.
fn enclosed_regions(img: &RgbImage, open: &[bool]) -> Vec<Vec<usize>> {
    let (w, h) = (img.width as usize, img.height as usize);
    let mut seen = vec![false; w * h];
    let mut regions = Vec::new();
    for start in 0..w * h {
        if seen[start] || !open[start] {
            continue;
        }
        let (mut stack, mut region, mut border) = (vec![start], Vec::new(), false);
        seen[start] = true;
        while let Some(i) = stack.pop() {
            region.push(i);
            let (x, y) = (i % w, i / w);
            border |= x == 0 || y == 0 || x == w - 1 || y == h - 1;
            let neighbours = [(x > 0).then(|| i - 1), (x + 1 < w).then(|| i + 1), (y > 0).then(|| i - w), (y + 1 < h).then(|| i + w)];
            for j in neighbours.into_iter().flatten() {
                if open[j] && !seen[j] {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
        if !border {
            regions.push(region);
        }
    }
    regions
}

#[test]
fn a_cad_part_cut_in_two_shows_solid_caps_with_its_holes_open() {
    let r = load(&part(), &[]);
    assert!(r.warnings().is_empty(), "warnings: {:?}", r.warnings());
    assert!(r.drawn(0).unwrap().closed, "the capped part is still a closed solid");
    let img = r.render().expect("renders").0;
    let cap = mask(&img, is_green);
    let holes = enclosed_regions(&img, &cap.iter().map(|&c| !c).collect::<Vec<_>>());
    let through = holes.iter().filter(|h| h.iter().any(|&i| img.pixels[3 * i..3 * i + 3] == [0, 0, 0])).count();
    let cap_px = cap.iter().filter(|&&c| c).count();
    let hole_px: usize = holes.iter().map(Vec::len).sum();
    let solid = cap_px as f64 / (cap_px + hole_px) as f64;
    eprintln!(
        "part: {cap_px} cap px, {} holes in the cap ({through} through to the background), cap {:.1}% of the cut",
        holes.len(),
        solid * 100.0
    );
    assert!(through >= 8, "the part's 8 round through-holes should show the background, {through} do");
    assert!(solid > 0.8, "only {:.1}% of the cut is cap", solid * 100.0);
}

#[test]
fn an_open_mesh_is_cut_without_a_cap_and_one_warning_names_it() {
    let toml = format!(
        "{top_view}[[objects]]\nshape = \"cylinder\"\ncaps = false\nmaterial = \"m\"\n\
         [[objects]]\nshape = \"sphere\"\nradius = 0.3\nmaterial = \"m\"\n\
         [[sections]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\ncap_color = [0, 1, 0]\n",
        top_view = top_view()
    );
    let r = load(&toml, &[]);
    let warnings = r.warnings();
    assert_eq!(warnings.len(), 1, "warnings: {warnings:?}");
    assert!(warnings[0].contains("objects.0") && warnings[0].contains("sections.0"), "warning: {}", warnings[0]);
    let tube = &r.drawn(0).unwrap();
    assert_eq!(tube.materials, 1, "the open tube gets no cap material");
    assert!(tube.mesh.triangle_materials.iter().all(|&m| m == 0), "the open tube has no cap triangles");
    assert!(!tube.closed, "the cut tube is open, so its inside is drawn");
    assert!(!tube.mesh.triangles.is_empty(), "the kept half of the tube is drawn");
    let sphere = &r.drawn(1).unwrap();
    assert!(sphere.closed && sphere.materials == 2, "the sphere beside it is capped");
    let img = r.render().expect("renders").0;
    assert!(mask(&img, |c| c.x > 0.1).iter().any(|&m| m), "the cut tube is drawn");
}

fn two_planes() -> String {
    format!(
        r#"
{image}[camera]
eye = [5, 4, 6]
target = [0, 0, 0]
fov = 30
{AMBIENT}{RED}[[objects]]
shape = "box"
size = [2, 2, 2]
material = "m"
[[sections]]
point = [0, 0, 0]
normal = [1, 0, 0]
cap_color = [0, 1, 0]
[[sections]]
point = [0, 0, 0]
normal = [0, 0, 1]
cap_color = [0, 0, 1]
"#,
        image = black_image(400, 400)
    )
}

#[test]
fn two_planes_cut_away_a_quadrant_and_show_two_caps() {
    let r = load(&two_planes(), &[]);
    assert!(r.warnings().is_empty(), "warnings: {:?}", r.warnings());
    let img = r.render().expect("renders").0;
    let at = |p: Vec3| pixel_at(&img, to_pixel(&r, p));
    assert!(is_green(at(Vec3::new(0.0, 0.2, -0.5))), "the cap of x = 0 is at x = 0, z < 0: {}", at(Vec3::new(0.0, 0.2, -0.5)));
    assert!(is_blue(at(Vec3::new(-0.5, 0.2, 0.0))), "the cap of z = 0 is at z = 0, x < 0: {}", at(Vec3::new(-0.5, 0.2, 0.0)));
    let top = at(Vec3::new(-0.5, 1.0, -0.5));
    assert!(top.x > 0.1 && !is_green(top) && !is_blue(top), "the kept quadrant's top is the box: {top}");
    // Through where the removed quadrant's top was, the eye sees the cap of x = 0 behind it.
    assert!(is_green(at(Vec3::new(0.5, 1.0, 0.5))), "the quadrant x > 0, z > 0 is cut away: {}", at(Vec3::new(0.5, 1.0, 0.5)));
    let green = mask(&img, is_green).iter().filter(|&&m| m).count();
    let blue = mask(&img, is_blue).iter().filter(|&&m| m).count();
    assert!(green > 2000 && blue > 2000, "both caps show: {green} green, {blue} blue px");
}

#[test]
fn objects_restricts_a_section_to_the_objects_it_names() {
    let toml = format!(
        "{top_view}[[objects]]\nshape = \"sphere\"\nradius = 0.5\nposition = [-0.6, 0, 0]\nmaterial = \"m\"\n\
         [[objects]]\nshape = \"sphere\"\nradius = 0.5\nposition = [0.6, 0, 0]\nmaterial = \"m\"\n\
         [[sections]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nobjects = [0]\ncap_color = [0, 1, 0]\n",
        top_view = top_view()
    );
    let (cut, whole) = (render(&toml, &[]), render(&toml, &["sections=[]"]));
    let half = |img: &RgbImage, right: bool| -> Vec<u8> {
        img.pixels
            .chunks(3 * img.width as usize)
            .flat_map(|row| {
                let (l, r) = row.split_at(row.len() / 2);
                if right {
                    r.to_vec()
                } else {
                    l.to_vec()
                }
            })
            .collect()
    };
    assert_eq!(half(&cut, true), half(&whole, true), "the sphere on the right is not in `objects` and stays whole");
    assert_ne!(half(&cut, false), half(&whole, false), "the sphere on the left is cut");
    assert!(is_green(pixel(&cut, 104, 200)), "the left sphere shows its cap");
}

#[test]
fn without_a_cap_the_inside_shows() {
    let scene = format!("{}{CUT_SPHERE}", top_view());
    let capped = load(&scene, &[]);
    let open = load(&scene, &["sections.0.cap=false"]);
    assert!(capped.drawn(0).unwrap().closed && !open.drawn(0).unwrap().closed, "cap = false leaves the solid open");
    assert!(is_green(pixel(&capped.render().expect("renders").0, 200, 200)), "capped: the cap shows");
    let inside = pixel(&open.render().expect("renders").0, 200, 200);
    assert!(inside.x > 0.3 && inside.y < 0.05, "uncapped: the inside of the sphere shows, got {inside}");
}

/// A cut ellipsoid (rotated, scaled unevenly) seen along the world plane's
/// normal, lit by a directional light: the cap's colour is eq. 7 with the
/// plane's normal, whatever the object's placement and shading algorithm.
fn lit_cap() -> String {
    format!(
        r#"
{image}[camera]
target = [0, 0, 0]
projection = "orthographic"
view_height = 4.0
{LIT}[[objects]]
shape = "sphere"
segments = 64
material = "m"
rotation = [20, 30, 0]
scale = [1.5, 1.0, 0.8]
[[sections]]
point = [0.1, 0, 0]
normal = [0.2, 0.3, 1]
cap_color = [0.3, 0.7, 0.4]
"#,
        image = black_image(200, 200)
    )
}

fn assert_level(got: Vec3, expected: Vec3, what: &str) {
    let (g, e) = (got.to_array().map(|c| (c * 255.0).round() as i32), expected.to_array().map(|c| level(c) as i32));
    assert!(g.iter().zip(&e).all(|(g, e)| (g - e).abs() <= 1), "{what}: got {g:?}, eq. 7 gives {e:?}");
}

#[test]
fn a_cap_is_lit_by_eq7_with_the_plane_normal() {
    let n = Vec3::new(0.2, 0.3, 1.0).normalize();
    let eye = format!("camera.eye=[{}, {}, {}]", 10.0 * n.x, 10.0 * n.y, 10.0 * n.z);
    let expected = eq7(Vec3::new(0.3, 0.7, 0.4), n, n, true);
    for shading in ["flat", "gouraud", "phong"] {
        let set = format!("render.shading={shading}");
        let r = load(&lit_cap(), &[eye.as_str(), set.as_str()]);
        let img = r.render().expect("renders").0;
        assert_level(pixel_at(&img, to_pixel(&r, Vec3::new(0.1, 0.0, 0.0))), expected, &format!("{shading} cap"));
    }
}

#[test]
fn a_cap_receives_a_shadow_and_has_no_acne() {
    // The light travels along (−1, −1, −2); a small box above the cap throws
    // its shadow onto the cap half a unit down-light of it.
    let n = Vec3::new(0.2, 0.3, 1.0).normalize();
    let eye = format!("camera.eye=[{}, {}, {}]", 10.0 * n.x, 10.0 * n.y, 10.0 * n.z);
    let blocker = Vec3::new(0.8, 0.8, 1.6);
    let shadow = blocker + Vec3::new(-1.0, -1.0, -2.0) * ((blocker - Vec3::new(0.1, 0.0, 0.0)).dot(n) / Vec3::new(1.0, 1.0, 2.0).dot(n));
    let toml = format!(
        "{}[[objects]]\nshape = \"box\"\nsize = [0.3, 0.3, 0.3]\nposition = [{}, {}, {}]\nmaterial = \"m\"\n",
        lit_cap(),
        blocker.x,
        blocker.y,
        blocker.z
    );
    let r = load(&toml, &[eye.as_str(), "lights.1.shadows=true", "sections.0.objects=[0]"]);
    let img = r.render().expect("renders").0;
    let c = Vec3::new(0.3, 0.7, 0.4);
    let lit_point = shadow + Vec3::new(-0.4, -0.3, 0.0) - n * n.dot(Vec3::new(-0.4, -0.3, 0.0));
    assert_level(pixel_at(&img, to_pixel(&r, shadow)), eq7(c, n, n, false), "cap in the box's shadow");
    assert_level(pixel_at(&img, to_pixel(&r, lit_point)), eq7(c, n, n, true), "cap in the light, shadows on");
}

#[test]
fn a_cut_scene_renders_the_same_on_one_thread_and_on_many() {
    let toml = format!(
        "{}[[sections]]\npoint = [0.3, 0, 0]\nnormal = [1, 0, 0]\ncap_color = [0, 0, 1]\n\
         [[lights]]\ntype = \"point\"\nposition = [3, 6, 8]\nshadows = true\n",
        part()
    );
    let overrides = [
        "image.samples=4",
        "camera.projection=\"perspective\"",
        "camera.eye=[4, 5, 6]",
        "camera.target=[0, 0, 0.6]",
        "sections.0.normal=[0, 0.3, 1]",
        "sections.0.hatch=true",
        "sections.0.hatch_spacing=0.08",
    ];
    let scene = common::scene(&toml, &overrides);
    let one = pool(1).install(|| Renderer::new(&scene).expect("scene loads"));
    let many = pool(3).install(|| Renderer::new(&scene).expect("scene loads"));
    assert!(one.warnings().is_empty(), "warnings: {:?}", one.warnings());
    assert_eq!(one.drawn(0).unwrap().mesh, many.drawn(0).unwrap().mesh, "the cut mesh does not depend on the threads");
    let (a, b) = (pool(1).install(|| one.render().expect("renders").0), pool(3).install(|| many.render().expect("renders").0));
    let differing = differing_channels(&a.pixels, &b.pixels, 0);
    assert_eq!(differing, 0, "1 thread and 3 threads differ in {differing} bytes");
}
