//! What one open view shows: the scene with every change the page made, the
//! objects it hid, the canvas size, and the scene it renders for a moving
//! frame or a still. Pure data: `protocol` changes it, `session` hands the
//! scenes it gives to the view's `Renderer` as live updates.

use chiaro::scene::{Scene, TextureSpec};
use std::collections::BTreeMap;

/// Anti-aliasing samples of the still frame unless the scene asks for more.
pub const DEFAULT_STILL_SAMPLES: u32 = 4;
/// Moving frames are rendered at most at this fraction of the canvas size.
pub const DEFAULT_PREVIEW_SCALE: f32 = 0.5;

/// The state of one view.
#[derive(Clone, Debug)]
pub struct ViewState {
    /// The scene at the canvas size and the still's samples: what is saved.
    pub scene: Scene,
    /// By object: shown or hidden.
    pub visible: Vec<bool>,
    /// Moving frames: at most this fraction of the canvas size, 1 sample.
    pub preview_scale: f32,
    /// The textures the scene's materials came with, for turning them back on.
    pub textures: BTreeMap<String, TextureSpec>,
}

impl ViewState {
    /// The view of `scene` as loaded: everything visible, the still at
    /// least `DEFAULT_STILL_SAMPLES` samples.
    pub fn new(mut scene: Scene) -> ViewState {
        scene.image.samples = scene.image.samples.max(DEFAULT_STILL_SAMPLES);
        let textures = scene.materials.iter().filter_map(|(n, m)| m.texture.clone().map(|t| (n.clone(), t))).collect();
        ViewState { visible: vec![true; scene.objects.len()], scene, preview_scale: DEFAULT_PREVIEW_SCALE, textures }
    }

    /// The scene of a frame: the still's (`moving` None), or for a moving
    /// frame the canvas scaled by `moving` (at most `preview_scale`) with one sample.
    pub fn frame_scene(&self, moving: Option<f32>) -> Scene {
        let mut scene = self.scene.clone();
        if let Some(fraction) = moving {
            let fraction = fraction.min(self.preview_scale);
            let scale = |side: u32| ((side as f32 * fraction).round() as u32).max(1);
            scene.image.width = scale(scene.image.width);
            scene.image.height = scale(scene.image.height);
            scene.image.samples = 1;
        }
        scene
    }

    /// The scene as a file would hold it: hidden objects left out (and the
    /// sections' object lists renumbered to match).
    pub fn saved_scene(&self) -> Scene {
        let mut scene = self.scene.clone();
        let kept: Vec<usize> = (0..scene.objects.len()).filter(|&i| self.visible[i]).collect();
        scene.objects = kept.iter().map(|&i| scene.objects[i].clone()).collect();
        for plane in &mut scene.sections {
            if let Some(list) = &mut plane.objects {
                *list = list.iter().filter_map(|i| kept.iter().position(|k| k == i)).collect();
            }
        }
        scene
    }
}
