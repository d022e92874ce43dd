//! The `chiaro` command: render a scene (or the built-in demo) to PNG, print
//! what a model holds, benchmark a scene, render sweeps and turntables, and
//! compare images. Every failure is one line on stderr and a non-zero exit
//! status; Ctrl-C stops between frames with status 130.
//!
//! The command line is this library's `run_command_line`, so that a program
//! embedding chiaro runs the very same one: the `chiaro` binary, and `python
//! -m chiaro`, which adds STEP and IGES parts (`chiaro::import::register_reader`).

#![forbid(unsafe_code)]

mod animation;
mod diff;
mod label;
mod model;
mod output;
mod progress;
mod quantise;
mod sheet;
mod stop;
mod sweep;
mod turntable;
mod view;

use chiaro::output::{write_passes, write_png, write_svg};
use chiaro::scene::{demo_scene, load_scene, parse_scene, Scene, SceneFormat};
use chiaro::{FrameStats, PassSet, Renderer};
use clap::{Args, Parser, Subcommand};
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use stop::Stop;

#[derive(Parser)]
#[command(name = "chiaro", version, about = "A fast CPU renderer for CAD and geometric models")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene (without SCENE, the built-in demo) to a PNG file.
    Render {
        #[command(flatten)]
        scene: SceneArgs,
        /// The file to write: a PNG image, or an SVG drawing of a line view.
        #[arg(short, long, default_value = "out.png")]
        output: PathBuf,
        /// Extra outputs beside the PNG: rgba, depth, id, normal (comma-separated;
        /// out.png → out.rgba.exr, out.depth.tiff, out.id.png + out.triangle.tiff, out.normal.exr).
        #[arg(long = "pass", value_name = "PASSES")]
        passes: Option<String>,
    },
    /// Print what a model file holds: counts, bounds, attributes, defects.
    Info {
        /// A mesh file (.obj, .stl, .ply, .gltf, .glb).
        model: PathBuf,
    },
    /// Load a scene once, render it repeatedly, print milliseconds per frame.
    Bench {
        #[command(flatten)]
        scene: SceneArgs,
        /// Frames to time (after two warm-up frames).
        #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=10_000))]
        frames: u32,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Render every combination of scene values and lay them out as a labelled sheet.
    Sweep {
        #[command(flatten)]
        scene: SceneArgs,
        /// A scene path and its values, e.g. materials.m.shininess=5,20,100. One --vary
        /// gives a row; two give rows (the first) by columns (the second).
        #[arg(long = "vary", value_name = "PATH=V1,V2,...", required = true)]
        varies: Vec<String>,
        /// The PNG file to write.
        #[arg(short, long, default_value = "sheet.png")]
        output: PathBuf,
    },
    /// Render the camera (or the lights) orbiting the target: GIF, APNG or PNG frames.
    Turntable {
        #[command(flatten)]
        scene: SceneArgs,
        /// Frames of the turn.
        #[arg(long, default_value_t = 72, value_parser = clap::value_parser!(u32).range(1..=3600))]
        frames: u32,
        /// The axis of the turn through the target: x, y, z or a vector X,Y,Z.
        #[arg(long, default_value = "y", value_parser = turntable::parse_axis)]
        axis: glam::Vec3,
        /// Degrees turned over all frames; frame k is at k·degrees/frames.
        #[arg(long, default_value_t = 360.0, allow_negative_numbers = true, value_parser = finite_degrees)]
        degrees: f32,
        /// What orbits: the camera, or every light.
        #[arg(long = "move", value_enum, default_value_t = turntable::Moving::Camera)]
        moving: turntable::Moving,
        /// Frames per second.
        #[arg(long, default_value_t = 25, value_parser = clap::value_parser!(u32).range(1..=100))]
        fps: u32,
        /// spin.gif (animated GIF), spin.apng (animated PNG) or frames/spin_%03d.png (PNG frames).
        #[arg(short, long, default_value = "turntable.gif")]
        output: PathBuf,
    },
    /// Open an interactive viewer in the browser: prints a URL, serves until Ctrl-C.
    View {
        #[command(flatten)]
        scene: SceneArgs,
        #[command(flatten)]
        view: view::ViewArgs,
    },
    /// Compare two images: print their differences and write a difference image.
    Diff {
        /// The first image (PNG or JPEG).
        a: PathBuf,
        /// The second image, of the same size.
        b: PathBuf,
        /// A PNG to write the difference image to.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Exit with status 1 when a channel differs by more than this many 8-bit levels.
        #[arg(long, value_name = "LEVELS")]
        fail_above: Option<u8>,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
}

impl Command {
    /// The scene arguments of the commands that render one.
    fn scene_args(&mut self) -> Option<&mut SceneArgs> {
        match self {
            Command::Render { scene, .. }
            | Command::Bench { scene, .. }
            | Command::Sweep { scene, .. }
            | Command::Turntable { scene, .. }
            | Command::View { scene, .. } => Some(scene),
            Command::Info { .. } | Command::Diff { .. } => None,
        }
    }
}

fn finite_degrees(text: &str) -> Result<f32, String> {
    match text.parse::<f32>() {
        Ok(d) if d.is_finite() => Ok(d),
        _ => Err(format!("`{text}` is not a finite number of degrees")),
    }
}

#[derive(Args, Clone, Default)]
struct SceneArgs {
    /// A scene file (.toml or .json), or a model file (.obj, .stl, .ply, .gltf, .glb) to see in a studio.
    scene: Option<PathBuf>,
    /// Image width in pixels (same as --set image.width=W).
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels (same as --set image.height=H).
    #[arg(long)]
    height: Option<u32>,
    /// Override a scene value: a dotted path and a value, e.g. camera.fov=30.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    overrides: Vec<String>,
    /// Worker threads, 1 to 1024 (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=chiaro::MAX_THREADS as i64))]
    threads: Option<u16>,
    /// The most memory one frame may take, meshes and shadow maps included, e.g. 512M or 8G
    /// (default: three quarters of the machine's memory); a frame that needs more is refused.
    #[arg(long, value_name = "SIZE", value_parser = chiaro::memory::parse_bytes)]
    memory_limit: Option<u64>,
    #[command(flatten)]
    studio: model::StudioArgs,
    #[arg(skip)]
    source: model::Source,
}

impl SceneArgs {
    /// Reads what SCENE names (a model: its studio scene) once; with
    /// --print-scene prints the studio scene and returns false.
    fn prepare(&mut self) -> Result<bool, Stop> {
        self.source = self.read_source()?;
        if !self.studio.print_scene() {
            return Ok(true);
        }
        if !self.overrides.is_empty() {
            return Err(chiaro::Error::invalid("--print-scene prints the studio scene without --set overrides: leave them out").into());
        }
        if let model::Source::Model { toml, .. } = &self.source {
            stop::say(format_args!("{toml}"))?;
        }
        Ok(false)
    }

    fn read_source(&self) -> chiaro::Result<model::Source> {
        model::Source::of(self.scene.as_deref(), &self.studio, self.width, self.height)
    }

    fn load(&self) -> chiaro::Result<Scene> {
        self.load_with(&[])
    }

    /// The scene with the studio flags, then `--set`, then `extra`, then
    /// --width/--height applied.
    fn load_with(&self, extra: &[String]) -> chiaro::Result<Scene> {
        let mut overrides = self.overrides.clone();
        overrides.extend_from_slice(extra);
        overrides.extend(self.width.map(|w| format!("image.width={w}")));
        overrides.extend(self.height.map(|h| format!("image.height={h}")));
        let flags_then = |flags: Vec<String>| [flags, overrides.clone()].concat();
        match &self.source {
            model::Source::Unread => SceneArgs { source: self.read_source()?, ..self.clone() }.load_with(extra),
            model::Source::Demo => {
                let flags = model::flag_overrides(&self.studio, || demo_scene(&[]).map(|s| s.camera))?;
                demo_scene(&flags_then(flags))
            }
            model::Source::Scene(path) => {
                let flags = model::flag_overrides(&self.studio, || load_scene(path, &[]).map(|s| s.camera))?;
                load_scene(path, &flags_then(flags))
            }
            model::Source::Model { path, toml } => {
                let origin = format!("{} (studio scene)", path.display());
                parse_scene(toml, SceneFormat::Toml, Path::new(""), &origin, &overrides)
            }
        }
    }
}

/// Runs the command line `args` (the program's name first, as
/// `std::env::args_os` gives it) and returns the exit status: 0 done, 1
/// refused input (one line on stderr), 2 bad arguments, 130 interrupted.
pub fn run_command_line<I, T>(args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            let _ = e.print();
            return 0;
        }
        Err(e) => {
            // clap's message opens with "error: …" (a line ending in ':' is
            // continued on the next); the usage lines after it are left out.
            let text = e.render().to_string();
            let mut lines = text.lines().map(str::trim);
            let mut first = lines.next().unwrap_or("bad arguments").trim_start_matches("error: ").to_string();
            if first.ends_with(':') {
                first = format!("{first} {}", lines.next().unwrap_or(""));
            }
            eprintln!("chiaro: error: {first} (see chiaro --help)");
            return 2;
        }
    };
    let command = cli.command.unwrap_or(Command::Render { scene: SceneArgs::default(), output: PathBuf::from("out.png"), passes: None });
    match run(command) {
        Ok(()) => 0,
        Err(Stop::Failed(e)) => {
            eprintln!("chiaro: error: {e}");
            1
        }
        Err(Stop::OutputClosed) => 0,
        Err(Stop::Interrupted) => {
            eprintln!("chiaro: interrupted");
            130
        }
    }
}

fn run(mut command: Command) -> Result<(), Stop> {
    if let Some(scene) = command.scene_args() {
        chiaro::memory::set_default_limit(scene.memory_limit);
        if !scene.prepare()? {
            return Ok(());
        }
    }
    match command {
        Command::Render { scene, output, passes } => {
            stop::catch_ctrl_c();
            let passes = passes.as_deref().map_or(Ok(PassSet::NONE), PassSet::parse)?;
            with_threads(scene.threads, || render(&scene, &output, passes))
        }
        Command::Info { model } => {
            let (mesh, warnings) = chiaro::import::load_mesh_with_warnings(&model)?;
            for w in warnings {
                eprintln!("chiaro: warning: {w}");
            }
            stop::say(format_args!("{}", chiaro::import::mesh_info(&mesh)))
        }
        Command::Bench { scene, frames, json } => with_threads(scene.threads, || bench(&scene, frames, json)),
        Command::Sweep { scene, varies, output } => {
            stop::catch_ctrl_c();
            with_threads(scene.threads, || sweep::sweep(&scene, &varies, &output))
        }
        Command::Turntable { scene, frames, axis, degrees, moving, fps, output } => {
            stop::catch_ctrl_c();
            let turn = turntable::Turn { axis, degrees, frames, moving, fps };
            with_threads(scene.threads, || turntable::turntable(&scene, &turn, &output))
        }
        Command::View { scene, view } => {
            stop::catch_ctrl_c();
            view::view(scene, &view)
        }
        Command::Diff { a, b, output, fail_above, json } => {
            diff::diff(&a, &b, &diff::DiffOptions { output: output.as_deref(), fail_above, json })
        }
    }
}

/// Runs `f` on a pool of `threads` workers (or rayon's default pool).
fn with_threads(threads: Option<u16>, f: impl FnOnce() -> Result<(), Stop> + Send) -> Result<(), Stop> {
    match threads {
        None => f(),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .build()
            .map_err(|e| chiaro::Error::invalid(format!("cannot start {n} threads: {e}")))?
            .install(f),
    }
}

fn render(args: &SceneArgs, output: &Path, passes: PassSet) -> Result<(), Stop> {
    let is_svg = output.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if is_svg && passes.any() {
        return Err(chiaro::Error::invalid("--pass: render passes are written beside a PNG image, not an SVG drawing").into());
    }
    let scene = args.load()?;
    let mut renderer = Renderer::new(&scene)?;
    renderer.set_cancel_token(stop::token().clone());
    for w in renderer.warnings() {
        eprintln!("chiaro: warning: {w}");
    }
    let stats = if is_svg {
        let (drawing, stats) = renderer.render_drawing()?;
        stop::check()?;
        write_svg(&drawing, output)?;
        stats
    } else if passes.any() {
        let (image, extra, stats) = renderer.render_with_passes(passes)?;
        stop::check()?;
        let png = output::pending_png(output)?;
        output::write_png_into(&png, &image)?;
        write_passes(&extra, output)?;
        png.commit()?;
        stats
    } else {
        let (image, stats) = renderer.render()?;
        stop::check()?;
        write_png(&image, output)?;
        stats
    };
    stop::say(format_args!(
        "{}: {}x{} px, {} samples, {} triangles, {:.1} ms\n",
        output.display(),
        scene.image.width,
        scene.image.height,
        scene.image.samples,
        stats.triangles,
        stats.total_ms
    ))
}

fn bench(args: &SceneArgs, frames: u32, json: bool) -> Result<(), Stop> {
    const WARMUP_FRAMES: usize = 2;
    let scene = args.load()?;
    let mut renderer = Renderer::new(&scene)?;
    renderer.set_cancel_token(stop::token().clone());
    for w in renderer.warnings() {
        eprintln!("chiaro: warning: {w}");
    }
    for _ in 0..WARMUP_FRAMES {
        renderer.render()?;
    }
    let stats: Vec<FrameStats> = (0..frames).map(|_| renderer.render().map(|(_, s)| s)).collect::<chiaro::Result<_>>()?;
    let pick = |f: fn(&FrameStats) -> f64| median(stats.iter().map(f).collect());
    let totals: Vec<f64> = stats.iter().map(|s| s.total_ms).collect();
    let (min, max) = totals.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &t| (lo.min(t), hi.max(t)));
    let report = serde_json::json!({
        "median_ms": pick(|s| s.total_ms),
        "min_ms": min,
        "max_ms": max,
        "frames": stats.len(),
        "triangles": renderer.triangle_count(),
        "width": scene.image.width,
        "height": scene.image.height,
        "samples": scene.image.samples,
        "threads": rayon::current_num_threads(),
        "simd": chiaro::simd::active().name(),
        "memory_bytes": stats.iter().map(|s| s.memory_bytes).max().unwrap_or(0),
        "stages_median_ms": {
            "shadows": pick(|s| s.shadow_ms),
            "vertex": pick(|s| s.vertex_ms),
            "setup": pick(|s| s.setup_ms),
            "tiles": pick(|s| s.tiles_ms),
            "edges": pick(|s| s.edges_ms),
            "raster_cpu": pick(|s| s.raster_cpu_ms),
            "shade_cpu": pick(|s| s.shade_cpu_ms),
        },
    });
    if json {
        stop::say(format_args!("{report}\n"))
    } else {
        let st = &report["stages_median_ms"];
        stop::say(format_args!(
            "{} frames of {}x{} ({} samples, {} triangles, {} threads, {}, memory {}): median {:.2} ms, min {:.2}, max {:.2}\n  \
             stages (median ms): shadows {:.2}, vertex {:.2}, setup+bin {:.2}, tiles {:.2} (CPU: raster {:.2}, shade {:.2}), edges {:.2}\n",
            stats.len(),
            scene.image.width,
            scene.image.height,
            scene.image.samples,
            renderer.triangle_count(),
            rayon::current_num_threads(),
            chiaro::simd::active().name(),
            chiaro::memory::show_bytes(report["memory_bytes"].as_u64().unwrap_or(0)),
            report["median_ms"].as_f64().unwrap_or(0.0),
            min,
            max,
            st["shadows"].as_f64().unwrap_or(0.0),
            st["vertex"].as_f64().unwrap_or(0.0),
            st["setup"].as_f64().unwrap_or(0.0),
            st["tiles"].as_f64().unwrap_or(0.0),
            st["raster_cpu"].as_f64().unwrap_or(0.0),
            st["shade_cpu"].as_f64().unwrap_or(0.0),
            st["edges"].as_f64().unwrap_or(0.0)
        ))
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
