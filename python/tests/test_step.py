"""STEP parts through OpenCASCADE (the `step` extra): the NIST CTC-01 and
the trimesh featuretype part. Face and edge counts as the files define
them, bounds equal to OpenCASCADE's box of the exact geometry, closed and
outward-facing solids, each B-rep face with its own normals, and a
hidden-line drawing that shows the B-rep edges."""

import json
import os

import numpy as np
import pytest

import chiaro
from conftest import lit_scene, shared_model

pytest.importorskip("OCP", reason="OpenCASCADE is not installed (pip install .[step])")

NIST = ("cad", "nist", "nist_ctc_01_asme1_ap242-e1.stp")
FEATURETYPE = ("cad", "trimesh_parts", "featuretype.STEP")
# (B-rep faces, edges) as the files define them (ADVANCED_FACE, EDGE_CURVE).
COUNTS = {NIST: (117, 318), FEATURETYPE: (96, 243)}
_cache = {}


def part(name, **options):
    key = (name, tuple(sorted(options.items())))
    if key not in _cache:
        _cache[key] = chiaro.load_step(shared_model(*name), **options)
    return _cache[key]


@pytest.mark.parametrize("name", COUNTS, ids=lambda n: n[-1])
def test_faces_and_edges_are_the_file_s(name):
    mesh = part(name)
    faces, edges = COUNTS[name]
    assert mesh.brep_face_count == faces
    assert len(np.unique(mesh.face_ids)) == faces  # every B-rep face tessellated
    assert len(mesh.edges) == edges
    assert len(mesh.faces) == len(mesh.face_ids) > 2 * faces
    assert all(len(e) >= 2 for e in mesh.edges)


def test_faces_carry_the_names_the_file_gives_them():
    # NIST CTC-01 names every ADVANCED_FACE ('1705|2875743383', ...);
    # featuretype calls every one 'NONE', STEP's word for no name.
    nist = part(NIST)
    assert len(nist.face_names) == nist.brep_face_count == 117
    assert all(n and "|" in n for n in nist.face_names)
    assert len(set(nist.face_names)) > 50
    assert part(FEATURETYPE).face_names == [None] * 96


def test_finer_deflection_gives_more_triangles():
    coarse = part(FEATURETYPE, linear_deflection=0.5, angular_deflection=0.8)
    fine = part(FEATURETYPE, linear_deflection=0.01, angular_deflection=0.2)
    assert len(fine.faces) > 2 * len(coarse.faces)


@pytest.mark.parametrize("name", COUNTS, ids=lambda n: n[-1])
def test_bounds_equal_opencascade_s_box(name):
    mesh = part(name)
    lo, hi = np.array(mesh.bounds[0]), np.array(mesh.bounds[1])
    # The tessellation's vertices lie on the surfaces: its box is the exact one.
    assert np.allclose(mesh.vertices.min(axis=0), lo, atol=1e-5)
    assert np.allclose(mesh.vertices.max(axis=0), hi, atol=1e-5)


def directed_edges(mesh):
    """The triangles' directed edges between welded (float32-equal) positions."""
    _, welded = np.unique(mesh.vertices.astype(np.float32), axis=0, return_inverse=True)
    t = welded.reshape(-1)[mesh.faces]
    return np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])


@pytest.mark.parametrize("name", COUNTS, ids=lambda n: n[-1])
def test_solids_are_closed_and_face_outwards(name):
    mesh = part(name)
    e = directed_edges(mesh)
    # Closed and consistently wound: each directed edge once, its reverse once.
    assert len(np.unique(e, axis=0)) == len(e)
    forward = {tuple(x) for x in e}
    assert all((b, a) in forward for a, b in forward)
    v = mesh.vertices[mesh.faces]
    volume = np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6
    assert volume > 0
    # Each vertex normal agrees with its triangles' facing.
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    given = mesh.normals[mesh.faces].sum(axis=1)
    assert np.mean(np.einsum("ij,ij->i", n, given) > 0) > 0.999
    assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1, atol=1e-6)


def test_normals_are_sharp_across_brep_edges():
    mesh = part(FEATURETYPE)
    key = [tuple(p) for p in mesh.vertices.astype(np.float32)]
    seen = {}
    for i, k in enumerate(key):
        seen.setdefault(k, []).append(i)
    shared = [ix for ix in seen.values() if len(ix) > 1]
    assert shared  # B-rep edges: one vertex per face meeting there
    spread = [np.min(mesh.normals[ix] @ mesh.normals[ix[0]]) for ix in shared]
    assert min(spread) < 0.1  # faces at right angles keep their own normals


def top_view(mesh, width=400, height=220, style="hidden-line"):
    """The part from above, orthographic, with its pixel mapping."""
    s = lit_scene(width, height)
    s.image.background = [1, 1, 1]
    lo, hi = np.array(mesh.bounds[0]), np.array(mesh.bounds[1])
    centre, view_height = (lo + hi) / 2, (hi[1] - lo[1]) * 1.2
    s.camera = {"eye": [centre[0], centre[1], hi[2] + 100], "target": list(centre), "up": [0, 1, 0],
                "projection": "orthographic", "view_height": float(view_height), "fit": False}
    s.render.style = style
    s.render.hidden_edges = "faint"
    s.add_mesh(mesh)

    def pixel(p):
        scale = height / view_height
        return (width / 2 + (p[:, 0] - centre[0]) * scale, height / 2 - (p[:, 1] - centre[1]) * scale)

    return s, pixel


def brep_edges_drawn(mesh, scene, pixel):
    """(the fraction of points along the projected B-rep edges that have a
    line within a pixel, the fraction of line pixels more than 2 px from
    any B-rep edge)."""
    drawn = scene.render().array.min(axis=2) < 200
    near = np.zeros_like(drawn)
    hits = total = 0
    for polyline in mesh.edges:
        for a, b in zip(polyline[:-1], polyline[1:]):
            ends = np.array(pixel(np.array([a, b])))
            steps = int(np.linalg.norm(ends[:, 1] - ends[:, 0])) + 2  # at least one a pixel
            t = np.linspace(0, 1, steps)[:, None]
            x, y = pixel(a + t * (b - a))
            cols, rows = np.clip(x.astype(int), 0, drawn.shape[1] - 1), np.clip(y.astype(int), 0, drawn.shape[0] - 1)
            for r, c in zip(rows, cols):
                window = drawn[max(r - 1, 0):r + 2, max(c - 1, 0):c + 2]
                hits += bool(window.any())
                total += 1
                near[max(r - 2, 0):r + 3, max(c - 2, 0):c + 3] = True
    assert total > 1000 and drawn.sum() > 1000
    return hits / total, (drawn & ~near).sum() / drawn.sum()


def test_the_feature_edges_of_a_step_part_are_its_brep_edges():
    # Every feature edge, hidden or not (a wireframe of the feature edges).
    mesh = part(FEATURETYPE, angular_deflection=0.3)
    scene, pixel = top_view(mesh, style="wireframe")
    scene.render.edges = "feature"
    on, off = brep_edges_drawn(mesh, scene, pixel)
    # The mesh brings its B-rep face ids: every B-rep edge is drawn, and
    # hardly a line that is not one.
    assert on > 0.995, f"{on:.3f} of the B-rep edge points drawn"
    assert off < 0.02, f"{off:.3f} of the line pixels off the B-rep edges"
    # Without them render.edge_angle (30°) chooses, and the edges between
    # tangent faces (the halves of the bore, the fillets) are missing.
    scene._doc["objects"].pop()
    scene.add_mesh(chiaro.Mesh(mesh.vertices, mesh.faces, mesh.normals), normals="file")
    guessed, _ = brep_edges_drawn(mesh, scene, pixel)
    assert guessed < on - 0.02, f"{guessed:.3f} drawn by the crease angle, {on:.3f} by the faces"


def test_hidden_line_drawing_shows_the_brep_edges():
    mesh = part(FEATURETYPE, angular_deflection=0.3)
    scene, pixel = top_view(mesh)
    on, off = brep_edges_drawn(mesh, scene, pixel)
    # Hidden edges are drawn faint (lighter than the threshold), so the
    # hidden B-rep edges inside the part (a bore's, about 4 % of the edge
    # length) do not count as drawn here.
    assert on > 0.95, f"{on:.3f} of the B-rep edge points drawn"
    assert off < 0.02, f"{off:.3f} of the line pixels off the B-rep edges"


def test_shaded_step_part_renders():
    mesh = part(NIST)
    s = lit_scene(200, 120)
    obj = s.add_mesh(mesh, name="ctc01")
    assert obj.normals == "file"
    image = s.render(passes=["id"])
    assert (image.ids == 0).sum() > 2000
    # The id pass names the B-rep face under each pixel, and so its name.
    shown = image.triangle_ids[image.ids == 0]
    faces = set(mesh.face_ids[shown].tolist())
    assert len(faces) > 10
    assert all(mesh.face_names[f] for f in faces)


def test_a_missing_file_and_a_wrong_extension(tmp_path):
    with pytest.raises(chiaro.ChiaroError, match="no such file"):
        chiaro.load_step(str(tmp_path / "none.step"))
    (tmp_path / "folder.step").mkdir()
    with pytest.raises(chiaro.ChiaroError, match="is a directory, not a file"):
        chiaro.load_step(str(tmp_path / "folder.step"))
    os.mkfifo(tmp_path / "pipe.step")
    with pytest.raises(chiaro.ChiaroError, match="is not a regular file"):
        chiaro.load_step(str(tmp_path / "pipe.step"))
    bad = tmp_path / "part.obj"
    bad.write_text("v 0 0 0\n")
    with pytest.raises(chiaro.ChiaroError, match="not a STEP or IGES file"):
        chiaro.load_step(str(bad))
    broken = tmp_path / "broken.step"
    broken.write_text("ISO-10303-21;\nnonsense\n")
    with pytest.raises(chiaro.ChiaroError, match="could not read it as STEP"):
        chiaro.load_step(str(broken))


def test_a_scene_file_may_name_a_step_part(tmp_path):
    path = shared_model(*FEATURETYPE)
    scene_file = tmp_path / "part.toml"
    scene_file.write_text(
        '[image]\nwidth = 160\nheight = 100\n[camera]\nfit = true\n'
        '[[lights]]\ntype = "ambient"\nintensity = [0.2, 0.2, 0.2]\n[[lights]]\ntype = "point"\nposition = [3, 4, 5]\n'
        f'[[objects]]\nshape = "mesh"\nfile = {json.dumps(path)}\nrotation = [-90, 0, 0]\n')
    from_file = chiaro.Scene.load(scene_file)
    image = from_file.render().array
    # The same as the part added from Python: tessellated alike, its B-rep normals.
    s = lit_scene(160, 100)
    s.add_mesh(chiaro.load_step(path), rotation=[-90, 0, 0])
    assert np.array_equal(image, s.render().array)
    assert image.mean() > 10
    # The scene still names the file: written back, it reads and renders the same.
    text = from_file.to_toml()
    assert "featuretype.STEP" in text and "positions" not in text
    assert np.array_equal(chiaro.Scene.from_toml(text).render().array, image)
