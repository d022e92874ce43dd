//! `python -m chiaro`: the `chiaro` command line itself (`chiaro_cli`), with
//! STEP and IGES parts read through a Python function (OpenCASCADE, by the
//! package's `load_step`).

use crate::Mesh;
use chiaro::geometry::TriMesh;
use chiaro::import::register_reader;
use pyo3::prelude::*;
use std::path::Path;
use std::sync::Arc;

/// The extensions `read_part` reads.
const PART_EXTENSIONS: [&str; 4] = ["step", "stp", "iges", "igs"];

/// Runs the command line `args` (the program's name first) and returns its
/// exit status. `read_part(path)` returns a part as a `Mesh` (its B-rep
/// normals and face ids) or raises; the GIL is released while the command runs.
#[pyfunction]
pub fn run_command_line(py: Python<'_>, args: Vec<String>, read_part: PyObject) -> PyResult<u8> {
    let reader = Arc::new(move |path: &Path| Python::with_gil(|py| part_mesh(py, &read_part, path)));
    register_reader(&PART_EXTENSIONS, reader).map_err(crate::error)?;
    Ok(py.allow_threads(|| chiaro_cli::run_command_line(args)))
}

/// The mesh `read_part` makes of the part at `path`; its exception's text
/// (which may name the path already) as a one-line error.
fn part_mesh(py: Python<'_>, read_part: &PyObject, path: &Path) -> chiaro::Result<TriMesh> {
    let failed = |e: PyErr| {
        let text = e.value(py).to_string();
        let named = format!("{}: ", path.display());
        chiaro::Error::file(path, text.strip_prefix(&named).unwrap_or(&text))
    };
    let part = read_part.call1(py, (path.to_string_lossy().into_owned(),)).map_err(failed)?;
    let mesh: PyRef<Mesh> = part.extract(py).map_err(failed)?;
    Ok(TriMesh::from_arrays(&mesh.arrays))
}
