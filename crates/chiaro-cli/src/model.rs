//! A model alone where a scene is expected: the studio flags (`StudioArgs`),
//! which source SCENE names (`Source`: the demo, a scene file, a model with
//! its studio scene as TOML, see `chiaro::studio`), and the flags
//! turned into `--set` overrides for a scene file or the demo.

use chiaro::scene::limits::SAMPLE_COUNTS;
use chiaro::scene::{CameraSettings, EdgeModes, LineStyle, Shading};
use chiaro::studio::{
    is_model_file, knob_overrides, studio_scene_toml, value_of, view_overrides, Knobs, ModelFacts, StudioOptions, UpAxis, View, EDGE_NAMES,
    SHADING_NAMES, STYLE_NAMES, UP_NAMES, VIEW_NAMES,
};
use chiaro::Error;
use clap::Args;
use std::path::{Path, PathBuf};

/// The flags of a model's studio; the knobs work with a scene file too.
#[derive(Args, Clone, Debug, Default)]
pub struct StudioArgs {
    /// Shading algorithm: flat, gouraud or phong (same as --set render.shading=...).
    #[arg(long, value_parser = choice(&SHADING_NAMES))]
    shading: Option<Shading>,
    /// Edges drawn: none, all, feature, silhouette, boundary, or several joined by commas.
    #[arg(long, value_parser = choice(&EDGE_NAMES), value_delimiter = ',')]
    edges: Vec<EdgeModes>,
    /// What the picture shows: shaded, wireframe or hidden-line.
    #[arg(long, value_parser = choice(&STYLE_NAMES))]
    style: Option<LineStyle>,
    /// Anti-aliasing samples per pixel: 1, 4, 8 or 16 (same as --set image.samples=N).
    #[arg(long, value_parser = samples)]
    samples: Option<u32>,
    /// Look from the front, back, top, bottom, left, right or iso (the default).
    #[arg(long, value_parser = choice(&VIEW_NAMES))]
    view: Option<View>,
    /// A model only: the axis of the file that points up, y (default) or z.
    #[arg(long, value_parser = choice(&UP_NAMES))]
    up: Option<UpAxis>,
    /// A model only: a floor under it, with shadows from the key light.
    #[arg(long)]
    ground: bool,
    /// A model only: print the studio scene as TOML and render nothing.
    #[arg(long)]
    print_scene: bool,
}

/// A clap value parser for the names of `table`; a bad value lists them.
fn choice<T: Copy + Send + Sync + 'static>(table: &'static [(&'static str, T)]) -> impl Fn(&str) -> Result<T, String> + Clone {
    move |text| {
        value_of(table, text).ok_or_else(|| {
            let names: Vec<&str> = table.iter().map(|(n, _)| *n).collect();
            format!("expected one of: {}", names.join(", "))
        })
    }
}

fn samples(text: &str) -> Result<u32, String> {
    let names: Vec<String> = SAMPLE_COUNTS.iter().map(u32::to_string).collect();
    text.parse().ok().filter(|n| SAMPLE_COUNTS.contains(n)).ok_or_else(|| format!("expected one of: {}", names.join(", ")))
}

impl StudioArgs {
    fn knobs(&self) -> Knobs {
        let edges = (!self.edges.is_empty()).then(|| self.edges.iter().fold(EdgeModes::NONE, |all, &e| all.union(e)));
        Knobs { shading: self.shading, style: self.style, edges, samples: self.samples }
    }
}

/// What SCENE names, read once before anything is rendered.
#[derive(Clone, Debug, Default)]
pub enum Source {
    /// Not read yet.
    #[default]
    Unread,
    /// No SCENE: the built-in demo.
    Demo,
    /// A scene file (.toml, .json).
    Scene(PathBuf),
    /// A model file and the text of its studio scene.
    Model { path: PathBuf, toml: String },
}

impl Source {
    /// The source `scene` names. A model is read here (for its bounds and
    /// materials); the size is the studio scene's unless given.
    pub fn of(scene: Option<&Path>, args: &StudioArgs, width: Option<u32>, height: Option<u32>) -> chiaro::Result<Source> {
        let Some(path) = scene else {
            refuse_model_flags(args, "the built-in demo")?;
            return Ok(Source::Demo);
        };
        if !is_model_file(path) {
            let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
            if ext != "toml" && ext != "json" {
                let why = "unknown file type: expected a scene (.toml, .json) or a model (.obj, .stl, .ply, .gltf, .glb)";
                return Err(Error::file(path, why));
            }
            refuse_model_flags(args, "a scene file")?;
            return Ok(Source::Scene(path.to_path_buf()));
        }
        let d = StudioOptions::DEFAULT;
        let options = StudioOptions {
            view: args.view.unwrap_or(d.view),
            up: args.up.unwrap_or(d.up),
            ground: args.ground,
            width: width.unwrap_or(d.width),
            height: height.unwrap_or(d.height),
            knobs: args.knobs(),
        };
        let toml = studio_scene_toml(path, &options, &ModelFacts::read(path)?)?;
        Ok(Source::Model { path: path.to_path_buf(), toml })
    }
}

/// The overrides the flags make on a scene file or the demo, to go before
/// its `--set`s: the knobs, then the view (`view_overrides` of the camera
/// that `camera_of` reads from the scene as it is).
pub fn flag_overrides(args: &StudioArgs, camera_of: impl FnOnce() -> chiaro::Result<CameraSettings>) -> chiaro::Result<Vec<String>> {
    let mut overrides = knob_overrides(&args.knobs());
    if let Some(view) = args.view {
        overrides.extend(view_overrides(&camera_of()?, view));
    }
    Ok(overrides)
}

/// --up, --ground and --print-scene make a model's studio; `what` has none.
fn refuse_model_flags(args: &StudioArgs, what: &str) -> chiaro::Result<()> {
    let given = [("--up", args.up.is_some()), ("--ground", args.ground), ("--print-scene", args.print_scene)];
    match given.iter().find(|(_, on)| *on) {
        Some((flag, _)) => {
            Err(Error::invalid(format!("{flag} applies to a model file (.obj, .stl, .ply, .gltf, .glb) only, not to {what}")))
        }
        None => Ok(()),
    }
}

impl StudioArgs {
    /// Whether --print-scene was given.
    pub fn print_scene(&self) -> bool {
        self.print_scene
    }
}
