//! One mesh drawn many times: an object's `placements` and objects that name
//! the same model file store the mesh once, and draw exactly what as many
//! separate objects draw, shadows, edges, transparency and ids included.

mod common;

use chiaro::scene::Placement;
use chiaro::{PassSet, Renderer};
use common::{load, model, scene, scene_path};
use glam::Vec3;

/// A floor, a shadow-casting light and `objects` (TOML), seen at 160 × 120.
fn stage(objects: &str) -> String {
    format!(
        "[image]\nwidth = 160\nheight = 120\nsamples = 4\n\
         [camera]\neye = [3, 4, 6]\ntarget = [0, 0.3, 0]\n\
         [render]\nedges = \"feature\"\n\
         [[lights]]\ntype = \"ambient\"\n\
         [[lights]]\ntype = \"point\"\nposition = [2, 6, 3]\nshadows = true\n\
         [materials.glass]\ncolor = [0.2, 0.4, 0.9]\nopacity = 0.5\n\
         [[objects]]\nshape = \"plane\"\nsize = [6, 6]\nedges = \"none\"\n\
         {objects}"
    )
}

/// Three copies of the featuretype part: (position, rotation, scale).
const COPIES: [([f32; 3], [f32; 3], [f32; 3]); 3] = [
    ([-1.2, 0.3, 0.0], [0.0, 30.0, 0.0], [0.25, 0.25, 0.25]),
    ([0.6, 0.3, 0.9], [90.0, 0.0, 15.0], [0.2, 0.2, 0.2]),
    ([1.0, 0.4, -1.0], [0.0, -60.0, 0.0], [0.2, 0.3, -0.2]),
];

fn part() -> String {
    scene_path(&model("cad/trimesh_parts/featuretype.STL"))
}

fn vec(v: [f32; 3]) -> String {
    format!("[{}, {}, {}]", v[0], v[1], v[2])
}

/// The part as three objects, or as one with three placements; `material` on each.
fn copies(placed: bool, material: &str) -> String {
    if placed {
        let list: Vec<String> =
            COPIES.iter().map(|(p, r, s)| format!("{{ position = {}, rotation = {}, scale = {} }}", vec(*p), vec(*r), vec(*s))).collect();
        format!("[[objects]]\nshape = \"mesh\"\nfile = \"{}\"\n{material}placements = [{}]\n", part(), list.join(", "))
    } else {
        COPIES
            .iter()
            .map(|(p, r, s)| {
                format!(
                    "[[objects]]\nshape = \"mesh\"\nfile = \"{}\"\n{material}position = {}\nrotation = {}\nscale = {}\n",
                    part(),
                    vec(*p),
                    vec(*r),
                    vec(*s)
                )
            })
            .collect()
    }
}

/// N placements render bit for bit what N separate objects render, with
/// shadows, feature edges and silhouettes, opaque and transparent; the id
/// pass names the object and the placement where the separate objects are
/// objects 1, 2, 3.
#[test]
fn placements_render_as_separate_objects() {
    for material in ["", "material = \"glass\"\n"] {
        let apart = load(&stage(&copies(false, material)), &[]);
        let placed = load(&stage(&copies(true, material)), &[]);
        let (image_apart, passes_apart, _) = apart.render_with_passes(PassSet::ALL).expect("renders");
        let (image_placed, passes_placed, _) = placed.render_with_passes(PassSet::ALL).expect("renders");
        assert!(image_apart.pixels == image_placed.pixels, "{material:?}: the images differ");
        assert_eq!(passes_apart.depth, passes_placed.depth, "{material:?}");
        assert_eq!(passes_apart.normal, passes_placed.normal, "{material:?}");
        let ids_apart = passes_apart.ids.expect("ids");
        let ids_placed = passes_placed.ids.expect("ids");
        let mut seen = [0usize; 3];
        for (a, p) in ids_apart.iter().zip(&ids_placed) {
            assert_eq!(a.triangle, p.triangle);
            if a.object >= 1 && a.object != u32::MAX {
                assert_eq!((p.object, p.instance), (1, a.object - 1), "{material:?}: a copy is picked as its placement");
                seen[p.instance as usize] += 1;
            } else {
                assert_eq!((a.object, a.instance), (p.object, p.instance));
            }
        }
        assert!(seen.iter().all(|&n| n > 50), "{material:?}: every copy is seen: {seen:?}");
    }
}

/// The placed copies share one mesh: the renderer counts one part's bytes,
/// and each copy is drawn from the very same mesh; three objects naming
/// the file share it too, unless their import options differ.
#[test]
fn copies_store_one_mesh() {
    let one = load(&stage(&copies(true, "").replace("placements = [", "placements = [{}, ]#")), &[]);
    let one_part = one.mesh_bytes() - load(&stage(""), &[]).mesh_bytes();
    let placed = load(&stage(&copies(true, "")), &[]);
    let apart = load(&stage(&copies(false, "")), &[]);
    for r in [&placed, &apart] {
        assert_eq!(r.mesh_bytes(), one.mesh_bytes(), "the part is counted once");
        let first = r.drawn(1).expect("drawn").mesh as *const _;
        assert!(apart.scene().objects.len() == 4);
        if r.scene().objects.len() == 4 {
            assert!((2..4).all(|i| std::ptr::eq(r.drawn(i).expect("drawn").mesh, first)), "objects of one file share its mesh");
        }
    }
    let creased = load(&stage(&copies(false, "")).replacen("file = ", "crease_angle = 30\nfile = ", 1), &[]);
    let mesh = |i: usize| creased.drawn(i).expect("drawn").mesh as *const _;
    assert!(mesh(1) != mesh(2) && mesh(2) == mesh(3), "other import options: another mesh");
    assert!(creased.mesh_bytes() > apart.mesh_bytes() + one_part / 2, "and it is counted");
}

/// 10,000 copies of a part render, their mesh counted once, not 10,000
/// times (a smaller part and image than the README's 1080p figure).
#[test]
fn ten_thousand_copies_render_from_one_mesh() {
    let mut scene =
        scene(&stage("[[objects]]\nshape = \"sphere\"\nradius = 0.02\nsegments = 16\n"), &["image.width=64", "image.height=48"]);
    let one = Renderer::new(&scene).expect("loads");
    let sphere_triangles = one.triangle_count() - 2;
    let sphere = &mut scene.objects[1];
    sphere.placements = (0..10_000)
        .map(|k| Placement {
            position: Vec3::new((k % 100) as f32 * 0.05 - 2.5, 0.02, (k / 100) as f32 * 0.05 - 2.5),
            ..Placement::IDENTITY
        })
        .collect();
    let renderer = Renderer::new(&scene).expect("loads");
    assert_eq!(renderer.mesh_bytes(), one.mesh_bytes(), "10,000 copies count one sphere's mesh");
    let (image, stats) = renderer.render().expect("renders");
    assert_eq!(stats.triangles, 2 + 10_000 * sphere_triangles, "every copy is drawn");
    let (alone, _) = one.render().expect("renders");
    let differing = alone.pixels.chunks(3).zip(image.pixels.chunks(3)).filter(|(a, b)| a != b).count();
    assert!(differing > 64 * 48 / 4, "the copies cover the floor: {differing} pixels differ from one sphere's");
}

/// `placements` as the scene format has it: read from TOML and JSON, each
/// key with the object's defaults, written back by `to_toml` and read again
/// equal, changed by `--set`, and checked like the object's own keys.
#[test]
fn placements_read_write_and_check() {
    let toml = "[[objects]]\nshape = \"box\"\nplacements = [{}, { position = [1, 2, 3], rotation = [0, 90, 0], scale = 2 }]\n";
    let read = scene(toml, &[]);
    let expected = [
        Placement::IDENTITY,
        Placement { position: Vec3::new(1.0, 2.0, 3.0), rotation_deg: Vec3::new(0.0, 90.0, 0.0), scale: Vec3::splat(2.0) },
    ];
    assert_eq!(read.objects[0].placements, expected);
    let again = common::parse(&read.to_toml(), &[]).expect("written placements read back");
    assert_eq!(again.objects[0].placements, expected);
    let json = r#"{"objects": [{"shape": "box", "placements": [{}, {"position": [1, 2, 3], "rotation": [0, 90, 0], "scale": 2}]}]}"#;
    let from_json = chiaro::scene::parse_scene(json, chiaro::scene::SceneFormat::Json, &common::data(), "test scene", &[]).expect("JSON");
    assert_eq!(from_json.objects[0].placements, expected);
    let set = scene(toml, &["objects.0.placements.1.position=[4, 5, 6]"]);
    assert_eq!(set.objects[0].placements[1].position, Vec3::new(4.0, 5.0, 6.0));
    common::one_line_error(common::parse(toml, &["objects.0.placements.1.scale=0"]), &["objects.0.placements.1.scale"]);
    common::one_line_error(
        common::parse(toml, &["objects.0.placements.0={ size = 1 }"]),
        &["unknown key `size`", "objects.0.placements.0"],
    );
    common::one_line_error(common::parse(toml, &["objects.0.placements=3"]), &["objects.0.placements"]);
    let mut built = read.clone();
    built.objects[0].placements[1].scale = Vec3::new(1.0, 0.0, 1.0);
    common::one_line_error(built.validate(), &["objects.0.placements.1.scale"]);
}
