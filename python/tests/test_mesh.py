"""Meshes from Python: numpy arrays of any dtype and order, trimesh and
PyVista objects, each rendering exactly as the same mesh written inline in a
scene file; bad arrays are clear ValueErrors."""

import numpy as np
import pytest

import chiaro
from conftest import lit_scene

# A unit cube: 8 corners, 12 triangles counter-clockwise seen from outside.
CORNERS = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
CUBE = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                 [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])


def inline_reference():
    """The cube as inline arrays of the scene format, rendered by the engine."""
    s = lit_scene()
    s.camera.eye = [2, 1.5, 3]
    s.objects.append({"shape": "mesh", "positions": CORNERS.tolist(), "triangles": CUBE.tolist()})
    return s.render().array


@pytest.mark.parametrize("dtype", [np.float32, np.float64, np.int64, np.float16])
@pytest.mark.parametrize("order", ["C", "F"])
def test_any_dtype_and_order_renders_as_the_inline_mesh(dtype, order):
    if dtype is np.int64:
        vertices = np.asarray(CORNERS * 2, dtype=dtype, order=order)
        scale = 0.5
    else:
        vertices, scale = np.asarray(CORNERS, dtype=dtype, order=order), 1.0
    faces = np.asarray(CUBE, dtype=np.int32 if order == "C" else np.uint16, order=order)
    s = lit_scene()
    s.camera.eye = [2, 1.5, 3]
    s.add_mesh(vertices, faces, scale=scale)
    assert np.array_equal(s.render().array, inline_reference())


def test_bad_arrays_are_clear_value_errors():
    s = chiaro.Scene()
    cases = [
        ((CORNERS[:, :2], CUBE), "vertices must have shape \\(n, 3\\)"),
        ((CORNERS, CUBE[:, :2]), "faces must have shape \\(m, 3\\)"),
        ((CORNERS, CUBE + 8), "vertex index 15 is out of range \\(there are 8 vertices\\)"),
        ((CORNERS, CUBE - 1), "vertex index -1 is negative"),
        ((CORNERS, CUBE + 0.5), "whole numbers"),
        ((np.array([["a", "b", "c"]]), [[0, 0, 0]]), "array of numbers"),
        ((CORNERS * np.nan, CUBE), "`positions.0.0` is NaN: numbers must be finite"),
        ((CORNERS, [[0, 0, 1]]), "repeats a vertex"),
    ]
    for (v, f), message in cases:
        with pytest.raises(ValueError, match=message):
            s.add_mesh(v, f)
    with pytest.raises(ValueError, match="normals must have shape"):
        s.add_mesh(CORNERS, CUBE, normals=np.ones((8, 2)))
    with pytest.raises(ValueError, match="shading must be one of"):
        s.add_mesh(CORNERS, CUBE, shading="smooth")
    assert len(s.objects) == 0


def test_given_normals_are_used_as_given():
    s = lit_scene()
    up = np.tile([0.0, 1.0, 0.0], (8, 1))
    obj = s.add_mesh(CORNERS, CUBE, normals=up, shading="gouraud")
    assert obj.normals == "file"
    image = s.render(passes=["normal", "id"])
    seen = image.normal[image.ids >= 0]
    assert len(seen) > 100 and np.allclose(seen, [0, 1, 0], atol=1e-5)


def test_vertex_colours_replace_the_material_colour():
    s = lit_scene()
    red = np.tile([255, 0, 0], (8, 1)).astype(np.uint8)
    s.image.background = [0, 0, 0]
    s.add_mesh(CORNERS, CUBE, colors=red, material={"ks": 0.0})
    a = s.render().array
    covered = a[a.sum(axis=2) > 40]
    assert len(covered) > 100
    assert np.all(covered[:, 1] == 0) and np.all(covered[:, 2] == 0)


def test_trimesh_mesh_renders_as_its_arrays():
    trimesh = pytest.importorskip("trimesh")
    box = trimesh.creation.box(extents=(1, 1, 1))
    s = lit_scene()
    s.add_mesh(box)
    t = lit_scene()
    t.add_mesh(np.asarray(box.vertices), np.asarray(box.faces))
    assert np.array_equal(s.render().array, t.render().array)


class FakePolyData:
    """What chiaro reads of a pyvista.PolyData: points, the flat faces array."""

    is_all_triangles = True

    def __init__(self, points, triangles):
        self.points = points
        self.faces = np.hstack([np.full((len(triangles), 1), 3), triangles]).ravel()
        self.point_data = {}


def test_pyvista_polydata_is_duck_typed():
    s = lit_scene()
    s.add_mesh(FakePolyData(CORNERS, CUBE))
    t = lit_scene()
    t.add_mesh(CORNERS, CUBE)
    assert np.array_equal(s.render().array, t.render().array)


def test_add_shape_as_in_toml_and_names():
    s = lit_scene()
    s.add_shape("sphere", radius=0.5, name="ball", material={"color": [0, 0, 1]})
    assert s.object("ball").radius == 0.5
    assert s.materials["ball"].color == (0, 0, 1)
    with pytest.raises(chiaro.ChiaroError, match="radius"):
        s.add_shape("sphere", radius=-1)
    assert len(s.objects) == 1


def test_a_mesh_scene_round_trips_through_toml_and_pickle():
    import pickle

    s = lit_scene()
    s.add_mesh(CORNERS, CUBE, name="cube")
    again = chiaro.Scene.from_toml(s.to_toml())
    assert np.array_equal(again.render().array, s.render().array)
    unpickled = pickle.loads(pickle.dumps(s))
    assert np.array_equal(unpickled.render().array, s.render().array)


def test_face_ids_choose_the_feature_edges_and_are_checked():
    import pickle

    # The cube's 6 sides as its faces: every side's diagonal lies inside one.
    sides = np.repeat(np.arange(6), 2)
    def drawing(face_ids):
        s = lit_scene(160, 160)
        s.image.background = [1, 1, 1]
        s.camera.eye = [2, 1.5, 3]
        s.render.style = "wireframe"
        s.render.edges = "feature"
        s.add_mesh(CORNERS, CUBE, face_ids=face_ids)
        return s, (s.render().array.min(axis=2) < 128).sum()
    _, by_angle = drawing(None)
    s, by_sides = drawing(sides)
    assert by_sides == by_angle  # the crease angle finds the same 12 edges
    _, one_face = drawing(np.zeros(12))  # one face: no edge between two
    assert one_face < by_angle / 10
    _, per_triangle = drawing(np.arange(12))  # every triangle its own face: the diagonals too
    assert per_triangle > by_angle * 1.2
    again = pickle.loads(pickle.dumps(s))
    assert np.array_equal(again.render().array, s.render().array)
    assert "face_ids = [0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5]" in s.to_toml()
    with pytest.raises(ValueError, match=r"face_ids must have shape \(12,\)"):
        chiaro.Mesh(CORNERS, CUBE, face_ids=[0, 1])
    with pytest.raises(ValueError, match="face_ids: -1 is not a face id"):
        chiaro.Mesh(CORNERS, CUBE, face_ids=[-1] * 12)
    with pytest.raises(ValueError, match="face_ids: face ids must be whole numbers"):
        chiaro.Mesh(CORNERS, CUBE, face_ids=[0.5] * 12)
