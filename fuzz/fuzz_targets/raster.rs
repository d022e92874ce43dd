//! Triangles straight from the bytes, rendered at 32 x 32.
//!
//! Byte 0 holds flags, byte 1 choices; then little-endian f32s: the eye,
//! optionally a section plane and a placement, then the triangle corners
//! (three f32 a position, three positions a triangle). Any bit pattern is
//! allowed: NaN, infinities, huge, degenerate, behind the eye. Arrays that
//! `MeshArrays::new` refuses, and scenes `Renderer` refuses, are just an Err.
#![no_main]

use chiaro::scene::*;
use chiaro::{PassSet, Renderer};
use chiaro_fuzz::one_thread;
use glam::Vec3;
use libfuzzer_sys::fuzz_target;

struct Floats<'a>(std::slice::ChunksExact<'a, u8>);

impl Floats<'_> {
    fn f32(&mut self) -> f32 {
        self.0.next().map_or(0.0, |c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
    }
    fn vec3(&mut self) -> Vec3 {
        Vec3::new(self.f32(), self.f32(), self.f32())
    }
}

fuzz_target!(|data: &[u8]| {
    one_thread();
    let (flags, choices) = (data.first().copied().unwrap_or(0), data.get(1).copied().unwrap_or(0));
    let bit = |b: u8| flags & (1 << b) != 0;
    let mut floats = Floats(data.get(2..).unwrap_or(&[]).chunks_exact(4));

    let mut scene = Scene::new();
    scene.image = ImageSettings { width: 32, height: 32, samples: [1, 4][(choices & 1) as usize], ..ImageSettings::DEFAULT };
    scene.camera.eye = floats.vec3();
    scene.camera.target = Vec3::ZERO;
    if bit(0) {
        scene.camera.projection = Projection::Orthographic;
    }
    scene.camera.fit = bit(1);
    scene.render.cull_backfaces = bit(2);
    scene.render.shading = [Shading::Flat, Shading::Gouraud, Shading::Phong][(choices >> 1) as usize % 3];
    if choices & 8 != 0 {
        scene.render.transparency = Transparency::ScreenDoor;
    }
    scene.render.xray = choices & 16 != 0;
    scene.lights.push(Light::ambient(Vec3::splat(0.1)));
    let light = Light::point(Vec3::new(2.0, 3.0, 4.0), Vec3::splat(0.9));
    scene.lights.push(if bit(3) { light.with_shadows() } else { light });
    scene.shadows.resolution = 32;
    scene.shadows.samples = 2;
    if bit(4) {
        scene.shadows.method = ShadowMethod::Ray;
    }
    if bit(5) {
        scene.render.lines.edges = EdgeModes::ALL.union(EdgeModes::FEATURE).union(EdgeModes::SILHOUETTE);
        scene.render.lines.style = [LineStyle::Shaded, LineStyle::Wireframe, LineStyle::HiddenLine][(choices >> 5) as usize % 3];
    }
    if bit(6) {
        let mut plane = SectionPlane::new(floats.vec3(), floats.vec3());
        plane.hatch = choices & 0x80 != 0;
        scene.sections.push(plane);
    }
    let (position, rotation_deg, scale) =
        if bit(7) { (floats.vec3(), floats.vec3(), floats.vec3()) } else { (Vec3::ZERO, Vec3::ZERO, Vec3::ONE) };

    let mut positions = Vec::new();
    while floats.0.len() >= 3 {
        positions.push(floats.vec3());
    }
    positions.truncate(positions.len() / 3 * 3);
    let triangles = (0..positions.len() as u32 / 3).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    let Ok(mesh) = MeshArrays::from_triangles(positions, triangles) else { return };
    scene.objects.push(Object { position, rotation_deg, scale, ..Object::new(Shape::arrays(mesh)) });

    let Ok(renderer) = Renderer::with_threads(&scene, 1) else { return };
    if choices & 4 != 0 {
        let _ = renderer.render_with_passes(PassSet::ALL);
    } else {
        let _ = renderer.render();
    }
});
