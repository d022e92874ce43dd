//! `chiaro._chiaro`: the Python extension module. It is deliberately thin:
//! scenes cross as JSON text in the scene format (read by chiaro's own
//! parser, so errors are its one-line messages), meshes as numpy arrays
//! wrapped once in a `Mesh`, and frames come back as numpy arrays that own
//! the renderer's buffers. The Python package (`python/chiaro`) builds the
//! user-facing API on top.

mod command_line;

use chiaro::output::{encode_png, svg_text};
use chiaro::scene::{MeshArrays, Shape};
use chiaro::{PassSet, Renderer, RgbImage, Scene, SceneFormat};
use glam::{Vec2, Vec3};
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::Path;
use std::sync::Arc;

create_exception!(
    _chiaro,
    ChiaroError,
    PyValueError,
    "A scene, model, mesh or frame chiaro refuses; the message is the engine's one line (what, where, why)."
);

/// The engine's error as a `ChiaroError` with the same one-line message.
fn error(e: chiaro::Error) -> PyErr {
    ChiaroError::new_err(e.to_string())
}

/// The error of a scene sent as JSON by the Python layer: the same line,
/// less the line number, which names a line of generated text.
fn json_error(e: chiaro::Error, origin: &str) -> PyErr {
    let message = e.to_string();
    let prefix = format!("scene {origin} line ");
    if let Some((line, why)) = message.strip_prefix(&prefix).and_then(|rest| rest.split_once(": ")) {
        if line.bytes().all(|b| b.is_ascii_digit()) {
            return ChiaroError::new_err(format!("scene {origin}: {why}"));
        }
    }
    ChiaroError::new_err(message)
}

/// Indexed triangles with optional per-vertex normals, UVs and linear RGB
/// colours, checked once when made and shared by every scene that uses it.
#[pyclass(frozen, module = "chiaro._chiaro")]
struct Mesh {
    arrays: Arc<MeshArrays>,
}

/// The rows of an N×K array, K = `N`, as fixed-size items.
fn rows<T: numpy::Element + Copy, const N: usize>(name: &str, a: &PyReadonlyArray2<T>) -> PyResult<Vec<[T; N]>> {
    let shape = a.shape();
    if shape[1] != N {
        let why = format!("{name} must have shape (n, {N}), not ({}, {})", shape[0], shape[1]);
        return Err(PyValueError::new_err(why));
    }
    Ok(a.as_array().rows().into_iter().map(|r| std::array::from_fn(|k| r[k])).collect())
}

/// An optional per-vertex array of 3-vectors.
fn vec3s(name: &str, a: Option<PyReadonlyArray2<f32>>) -> PyResult<Vec<Vec3>> {
    let items = a.map(|a| rows::<f32, 3>(name, &a)).transpose()?.unwrap_or_default();
    Ok(items.into_iter().map(Vec3::from_array).collect())
}

#[pymethods]
impl Mesh {
    #[new]
    #[pyo3(signature = (positions, triangles, normals=None, uvs=None, colors=None, face_ids=None))]
    fn new(
        positions: PyReadonlyArray2<f32>,
        triangles: PyReadonlyArray2<u32>,
        normals: Option<PyReadonlyArray2<f32>>,
        uvs: Option<PyReadonlyArray2<f32>>,
        colors: Option<PyReadonlyArray2<f32>>,
        face_ids: Option<PyReadonlyArray1<u32>>,
    ) -> PyResult<Mesh> {
        let positions = vec3s("vertices", Some(positions))?;
        let triangles = rows::<u32, 3>("faces", &triangles)?;
        let normals = vec3s("normals", normals)?;
        let uvs = uvs.map(|a| rows::<f32, 2>("uvs", &a)).transpose()?.unwrap_or_default();
        let uvs = uvs.into_iter().map(Vec2::from_array).collect();
        let colors = vec3s("colors", colors)?;
        let mut arrays = MeshArrays::new(positions, triangles, normals, uvs, colors).map_err(error)?;
        if let Some(ids) = face_ids {
            arrays = arrays.with_face_ids(ids.as_array().to_vec()).map_err(error)?;
        }
        Ok(Mesh { arrays: Arc::new(arrays) })
    }

    #[getter]
    fn vertex_count(&self) -> usize {
        self.arrays.positions().len()
    }

    #[getter]
    fn triangle_count(&self) -> usize {
        self.arrays.triangles().len()
    }
}

/// The scene described by `json` (scene format, relative paths from
/// `base_dir`, `origin` naming it in errors), with the objects listed in
/// `meshes` showing those meshes instead of their placeholder shapes.
fn build_scene(json: &str, base_dir: &str, origin: &str, meshes: Vec<(usize, PyRef<Mesh>)>) -> PyResult<Scene> {
    let mut scene = chiaro::parse_scene(json, SceneFormat::Json, Path::new(base_dir), origin, &[]).map_err(|e| json_error(e, origin))?;
    for (i, mesh) in meshes {
        let count = scene.objects.len();
        let object = scene.objects.get_mut(i).ok_or_else(|| PyValueError::new_err(format!("mesh for object {i} of {count}")))?;
        object.shape = Shape::Arrays(Arc::clone(&mesh.arrays));
    }
    Ok(scene)
}

/// A scene text (`format` "toml" or "json") read, checked and written back
/// with every key and default, as JSON text: what the Python `Scene` holds.
#[pyfunction]
fn normalize(py: Python<'_>, text: &str, format: &str, base_dir: &str, origin: &str) -> PyResult<String> {
    let format = match format {
        "toml" => SceneFormat::Toml,
        "json" => SceneFormat::Json,
        _ => return Err(PyValueError::new_err(format!("unknown scene format `{format}`: toml or json"))),
    };
    let toml_text = py.allow_threads(|| {
        let scene = chiaro::parse_scene(text, format, Path::new(base_dir), origin, &[])?;
        Ok::<_, chiaro::Error>(scene.to_toml_relative_to(Path::new(base_dir)))
    });
    let toml_text = toml_text.map_err(|e| if format == SceneFormat::Json { json_error(e, origin) } else { error(e) })?;
    toml_json(&toml_text)
}

/// A scene file read as `chiaro render` reads it (same checks, same
/// messages), written back as `normalize` writes it, relative to its folder.
#[pyfunction]
fn load(py: Python<'_>, path: &str) -> PyResult<String> {
    let path = Path::new(path);
    let base = path.parent().unwrap_or(Path::new(""));
    let toml_text = py.allow_threads(|| chiaro::load_scene(path, &[]).map(|scene| scene.to_toml_relative_to(base)));
    toml_json(&toml_text.map_err(error)?)
}

/// TOML text as JSON text.
fn toml_json(text: &str) -> PyResult<String> {
    let value: toml::Value = toml::from_str(text).map_err(|e| PyValueError::new_err(e.to_string()))?;
    serde_json::to_string(&value).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The scene (as `build_scene` takes it) as a TOML scene file, meshes inline.
#[pyfunction]
fn to_toml(json: &str, base_dir: &str, origin: &str, meshes: Vec<(usize, PyRef<Mesh>)>) -> PyResult<String> {
    Ok(build_scene(json, base_dir, origin, meshes)?.to_toml_relative_to(Path::new(base_dir)))
}

/// Checks the scene (as `build_scene` takes it) by the engine's rules; the error is its one line.
#[pyfunction]
fn check(json: &str, base_dir: &str, origin: &str, meshes: Vec<(usize, PyRef<Mesh>)>) -> PyResult<()> {
    build_scene(json, base_dir, origin, meshes)?.validate().map_err(error)
}

/// PNG bytes of an RGB8 image (`pixels` rows top to bottom).
#[pyfunction]
fn png_bytes<'py>(py: Python<'py>, pixels: Vec<u8>, width: u32, height: u32) -> PyResult<Bound<'py, PyBytes>> {
    let image = RgbImage { width, height, pixels };
    let mut out = Vec::new();
    encode_png(&image, &mut out, Path::new("image")).map_err(error)?;
    Ok(PyBytes::new(py, &out))
}

/// A renderer of one scene: its geometry built once, changed between frames
/// by `update`, which redoes only what differs.
#[pyclass(module = "chiaro._chiaro")]
struct Engine {
    renderer: Renderer,
}

#[pymethods]
impl Engine {
    #[new]
    #[pyo3(signature = (json, base_dir, origin, meshes, threads=None))]
    fn new(
        py: Python<'_>,
        json: &str,
        base_dir: &str,
        origin: &str,
        meshes: Vec<(usize, PyRef<Mesh>)>,
        threads: Option<usize>,
    ) -> PyResult<Engine> {
        let scene = build_scene(json, base_dir, origin, meshes)?;
        let renderer = py.allow_threads(|| match threads {
            Some(n) => Renderer::with_threads(&scene, n),
            None => Renderer::new(&scene),
        });
        Ok(Engine { renderer: renderer.map_err(error)? })
    }

    /// Shows the scene given instead, rebuilding only what changed.
    fn update(&mut self, py: Python<'_>, json: &str, base_dir: &str, origin: &str, meshes: Vec<(usize, PyRef<Mesh>)>) -> PyResult<()> {
        let scene = build_scene(json, base_dir, origin, meshes)?;
        let renderer = &mut self.renderer;
        py.allow_threads(|| renderer.update(&scene)).map_err(error)
    }

    /// Renders on a pool of `threads` threads of the renderer's own.
    fn set_threads(&mut self, py: Python<'_>, threads: usize) -> PyResult<()> {
        let renderer = &mut self.renderer;
        py.allow_threads(|| renderer.set_threads(threads)).map_err(error)
    }

    /// One frame: (width, height, RGB8 pixels as a flat uint8 array, passes),
    /// `passes` a dict of the flat arrays asked for in `names` ("rgba",
    /// "depth", "id", "normal"); "id" gives "object", "instance" (the
    /// object's placement) and "triangle", -1 where no surface is seen. The GIL is released while it renders.
    fn render<'py>(&self, py: Python<'py>, names: Vec<String>) -> PyResult<(u32, u32, PyObject, Bound<'py, PyDict>)> {
        let set = if names.is_empty() { PassSet::NONE } else { PassSet::parse(&names.join(",")).map_err(error)? };
        let renderer = &self.renderer;
        let (image, passes) = py
            .allow_threads(|| {
                if set.any() {
                    renderer.render_with_passes(set).map(|(i, p, _)| (i, Some(p)))
                } else {
                    renderer.render().map(|(i, _)| (i, None))
                }
            })
            .map_err(error)?;
        let out = PyDict::new(py);
        if let Some(p) = passes {
            if let Some(rgba) = p.rgba {
                out.set_item("rgba", rgba.into_flattened().into_pyarray(py))?;
            }
            if let Some(depth) = p.depth {
                out.set_item("depth", depth.into_pyarray(py))?;
            }
            if let Some(ids) = p.ids {
                let index = |v: u32| if v == u32::MAX { -1 } else { i64::from(v) };
                let objects: Vec<i64> = ids.iter().map(|id| index(id.object)).collect();
                let instances: Vec<i64> = ids.iter().map(|id| index(id.instance)).collect();
                let triangles: Vec<i64> = ids.iter().map(|id| index(id.triangle)).collect();
                out.set_item("object", objects.into_pyarray(py))?;
                out.set_item("instance", instances.into_pyarray(py))?;
                out.set_item("triangle", triangles.into_pyarray(py))?;
            }
            if let Some(normal) = p.normal {
                out.set_item("normal", normal.into_flattened().into_pyarray(py))?;
            }
        }
        let pixels = image.pixels.into_pyarray(py).into_any().unbind();
        Ok((image.width, image.height, pixels, out))
    }

    /// A line view (wireframe or hidden-line) as SVG text.
    fn render_svg(&self, py: Python<'_>) -> PyResult<String> {
        let renderer = &self.renderer;
        let (drawing, _) = py.allow_threads(|| renderer.render_drawing()).map_err(error)?;
        Ok(svg_text(&drawing))
    }

    #[getter]
    fn triangle_count(&self) -> usize {
        self.renderer.triangle_count()
    }

    /// What the engine tolerated but wants known (open meshes cut without caps, ...).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.renderer.warnings().to_vec()
    }

    /// The scene's bounds ((min), (max)) as built, or None without objects.
    #[getter]
    fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        self.renderer.bounds().map(|b| (b.min.to_array(), b.max.to_array()))
    }

    /// The camera as the frame sees it (with `fit`, moved to frame every
    /// object): (eye, target, up, view_height).
    #[getter]
    fn fitted_camera(&self) -> ([f32; 3], [f32; 3], [f32; 3], f32) {
        let c = self.renderer.fitted_camera(&self.renderer.scene().camera);
        (c.eye.to_array(), c.target.to_array(), c.up.to_array(), c.view_height)
    }
}

#[pymodule]
fn _chiaro(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ChiaroError", m.py().get_type::<ChiaroError>())?;
    m.add_class::<Mesh>()?;
    m.add_class::<Engine>()?;
    m.add_function(wrap_pyfunction!(normalize, m)?)?;
    m.add_function(wrap_pyfunction!(to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(png_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(command_line::run_command_line, m)?)?;
    m.add("DEMO_SCENE_TOML", chiaro::scene::DEMO_SCENE_TOML)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
