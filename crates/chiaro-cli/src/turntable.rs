//! `chiaro turntable`: consumes a scene and a turn (axis, degrees, frames,
//! what moves); produces an animation (`animation`). The scene is built
//! once; each frame only moves the camera (orbiting its target about the
//! axis through the target) or every light (point lights about the camera
//! target, directional lights turned), then renders. Frame k is turned by
//! k·degrees/frames, so a full turn loops without a repeated frame.

use crate::animation::Frames;
use crate::progress::Progress;
use crate::stop::{self, check, Stop};
use crate::SceneArgs;
use chiaro::scene::{CameraSettings, Light, Projection};
use chiaro::Error;
use chiaro::Renderer;
use clap::ValueEnum;
use glam::{Quat, Vec3};
use std::path::Path;

/// What orbits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Moving {
    /// The camera orbits its target; lights stay where they are.
    Camera,
    /// Every light orbits the camera target; the camera stays.
    Light,
}

/// The turn: about `axis` (unit), by `degrees` over `frames` frames.
pub struct Turn {
    pub axis: Vec3,
    pub degrees: f32,
    pub frames: u32,
    pub moving: Moving,
    pub fps: u32,
}

impl Turn {
    /// The rotation of frame `k`: k·degrees/frames about the axis (whole turns dropped).
    fn rotation(&self, k: u32) -> Quat {
        let degrees = (k as f64 * self.degrees as f64 / self.frames as f64).rem_euclid(360.0);
        Quat::from_axis_angle(self.axis, (degrees as f32).to_radians())
    }
}

/// `x`, `y`, `z` or a vector `X,Y,Z`, made unit length.
pub fn parse_axis(text: &str) -> Result<Vec3, String> {
    let axis = match text.trim() {
        "x" | "X" => Vec3::X,
        "y" | "Y" => Vec3::Y,
        "z" | "Z" => Vec3::Z,
        other => {
            let parts: Vec<f32> = other
                .split(',')
                .map(|p| p.trim().parse::<f32>())
                .collect::<Result<_, _>>()
                .map_err(|_| format!("`{other}` is not x, y, z or a vector X,Y,Z"))?;
            match parts[..] {
                [x, y, z] => Vec3::new(x, y, z),
                _ => return Err(format!("`{other}` is not x, y, z or a vector X,Y,Z")),
            }
        }
    };
    axis.try_normalize().filter(|a| a.is_finite()).ok_or_else(|| format!("`{text}` has no direction: give a non-zero axis"))
}

/// Renders the turn and writes it to `output`.
pub fn turntable(args: &SceneArgs, turn: &Turn, output: &Path) -> Result<(), Stop> {
    let scene = args.load()?;
    if turn.moving == Moving::Light && scene.lights.iter().all(|l| matches!(l, Light::Ambient { .. })) {
        return Err(Error::invalid("--move light: the scene has no point or directional light to move").into());
    }
    let mut frames = Frames::create(output, scene.image.width, scene.image.height, turn.frames, turn.fps)?;
    let mut renderer = Renderer::new(&scene)?;
    renderer.set_cancel_token(stop::token().clone());
    for w in renderer.warnings() {
        eprintln!("chiaro: warning: {w}");
    }
    let cameras = match turn.moving {
        Moving::Camera => orbit_camera(&renderer, &scene.camera, turn),
        Moving::Light => Vec::new(),
    };
    let centre = renderer.fitted_camera(&scene.camera).target;
    let progress = Progress::new(turn.frames as u64, "frames");
    for k in 0..turn.frames {
        check()?;
        match turn.moving {
            Moving::Camera => renderer.set_camera(&cameras[k as usize])?,
            Moving::Light => renderer.set_lights(&orbit_lights(&scene.lights, centre, turn.rotation(k)))?,
        }
        frames.add(&renderer.render()?.0)?;
        progress.advance();
    }
    check()?;
    frames.finish()?;
    drop(progress);
    let (w, h) = (scene.image.width, scene.image.height);
    stop::say(format_args!("{}: {} frames of {w}×{h} px at {} fps\n", output.display(), turn.frames, turn.fps))?;
    Ok(())
}

/// The camera of every frame: eye (and up) turned about the axis through
/// the target. With `camera.fit`, every frame keeps one distance (and view
/// height), the largest any frame needs, so nothing zooms during the turn.
fn orbit_camera(renderer: &Renderer, settings: &CameraSettings, turn: &Turn) -> Vec<CameraSettings> {
    let turned: Vec<CameraSettings> = (0..turn.frames)
        .map(|k| {
            let q = turn.rotation(k);
            CameraSettings { eye: settings.target + q * (settings.eye - settings.target), up: q * settings.up, ..settings.clone() }
        })
        .collect();
    if !settings.fit {
        return turned;
    }
    let fitted: Vec<CameraSettings> = turned.iter().map(|s| renderer.fitted_camera(s)).collect();
    let distance = fitted.iter().map(|s| s.eye.distance(s.target)).fold(0.0, f32::max);
    let view_height = fitted.iter().map(|s| s.view_height).fold(0.0, f32::max);
    fitted
        .into_iter()
        .map(|s| {
            let eye = s.target + (s.eye - s.target).normalize_or_zero() * distance;
            let view_height = if s.projection == Projection::Orthographic { view_height } else { s.view_height };
            CameraSettings { eye, view_height, ..s }
        })
        .collect()
}

/// The lights turned by `q`: point lights about `centre`, directional
/// lights' directions; ambient light has no place to move.
fn orbit_lights(lights: &[Light], centre: Vec3, q: Quat) -> Vec<Light> {
    lights
        .iter()
        .map(|light| {
            let mut light = light.clone();
            match &mut light {
                Light::Point { position, .. } => *position = centre + q * (*position - centre),
                Light::Directional { direction, .. } => *direction = q * *direction,
                Light::Ambient { .. } => {}
            }
            light
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_are_words_or_vectors() {
        assert_eq!(parse_axis("y"), Ok(Vec3::Y));
        assert_eq!(parse_axis("0,0,2"), Ok(Vec3::Z));
        assert!(parse_axis("0,0,0").unwrap_err().contains("non-zero"));
        assert!(parse_axis("up").unwrap_err().contains("not x, y, z"));
        assert!(parse_axis("1,2").unwrap_err().contains("not x, y, z"));
    }

    #[test]
    fn a_full_turn_comes_back_exactly() {
        let turn = Turn { axis: Vec3::Y, degrees: 360.0, frames: 8, moving: Moving::Camera, fps: 25 };
        assert_eq!(turn.rotation(8), turn.rotation(0));
        let p = turn.rotation(2) * Vec3::X;
        assert!((p - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6, "a quarter turn about y takes x to −z: {p}");
    }
}
