"""STEP and IGES parts through OpenCASCADE's Python wheel (`pip install
chiaro[step]`, which installs `cadquery-ocp-novtk`): every B-rep face
tessellated with its own surface normals, the B-rep edges as polylines, and
the colours and names the file gives its faces, and its parts' names."""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from ._chiaro import ChiaroError

__all__ = ["StepMesh", "load_step"]

_EXTRA = "chiaro.load_step needs OpenCASCADE: install chiaro with the step extra (pip install 'chiaro[step]', the cadquery-ocp-novtk wheel)"


@dataclass
class StepMesh:
    """A tessellated B-rep part. `vertices` (n×3 float64), `faces` (m×3
    int64, counter-clockwise seen from outside), `normals` (n×3, each B-rep
    face's own surface normals: smooth inside a face, sharp across its
    edges, as each face has its own vertices), `face_ids` (per triangle, the
    B-rep face it tessellates), `edges` (the B-rep edges, each a k×3
    polyline), `colors` (n×3 linear RGB from the file's face or solid
    colours, or None), `face_colors` and `face_names` (per B-rep face, None
    where the file gives none; `face_names[face_ids[t]]` names triangle t's
    face), `name` (the names of the file's top-level shapes), `bounds` (OpenCASCADE's
    bounding box of the exact geometry, ((min), (max))). `scene.add_mesh`
    takes it as it is."""

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    face_ids: np.ndarray
    edges: list = field(default_factory=list)
    colors: np.ndarray | None = None
    face_colors: list = field(default_factory=list)
    face_names: list = field(default_factory=list)
    name: str | None = None
    bounds: tuple | None = None

    @property
    def brep_face_count(self) -> int:
        """How many B-rep faces were tessellated."""
        return len(self.face_colors)

    def __repr__(self) -> str:
        return (f"chiaro.StepMesh({self.name or 'part'}: {len(self.vertices)} vertices, "
                f"{len(self.faces)} triangles, {self.brep_face_count} B-rep faces, {len(self.edges)} edges)")


def load_step(path, linear_deflection=None, angular_deflection=0.5, relative=False) -> StepMesh:
    """Reads a STEP (.step, .stp) or IGES (.iges, .igs) file and tessellates
    it. `linear_deflection` is the largest distance between a triangle and
    the surface, in the file's units (default: 1/1000 of the bounding box's
    diagonal; with `relative=True`, a fraction of each edge's length);
    `angular_deflection` the largest angle in radians between neighbouring
    triangles' normals. Raises `ImportError` naming the extra when
    OpenCASCADE is not installed, `ChiaroError` for a file it cannot read."""
    try:
        import OCP  # noqa: F401
    except ImportError:
        raise ImportError(_EXTRA) from None
    path = os.fspath(path)
    if not os.path.exists(path):
        raise ChiaroError(f"{path}: no such file")
    if os.path.isdir(path):
        raise ChiaroError(f"{path}: is a directory, not a file")
    if not os.path.isfile(path):  # a FIFO or a device: never opened (a FIFO would wait for a writer)
        raise ChiaroError(f"{path}: is not a regular file")
    shape, styles, name = _read(path)
    box = _bounds(shape)
    if linear_deflection is None:
        lo, hi = np.array(box[0]), np.array(box[1])
        linear_deflection = max(float(np.linalg.norm(hi - lo)) * 1e-3, 1e-9)
    from OCP.BRepMesh import BRepMesh_IncrementalMesh

    mesher = BRepMesh_IncrementalMesh(shape, float(linear_deflection), bool(relative), float(angular_deflection), True)
    if not mesher.IsDone():
        raise ChiaroError(f"{path}: OpenCASCADE could not tessellate the part")
    mesh = _tessellate(path, shape, styles)
    mesh.name, mesh.bounds = name, box
    return mesh


def _collection(module: str, old: str, new: str):
    """An OpenCASCADE collection class: OCP 7 names it `TopTools_...`, OCP 8
    keeps the template instances in `OCP.OCP.collections`."""
    import importlib

    try:
        return getattr(importlib.import_module(f"OCP.{module}"), old)
    except AttributeError:
        from OCP.OCP import collections

        return getattr(collections, new)


def _downcast(kind: str):
    """TopoDS.Face / TopoDS.Edge (OCP 7 spells them Face_s, Edge_s)."""
    from OCP.TopoDS import TopoDS

    return getattr(TopoDS, f"{kind}_s", None) or getattr(TopoDS, kind)


def _read(path: str):
    """The file's shape, its per-shape (name, colour) styles and the part's name."""
    ext = os.path.splitext(path)[1].lower()
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDocStd import TDocStd_Document
    from OCP.XCAFDoc import XCAFDoc_DocumentTool

    if ext in (".step", ".stp"):
        from OCP.STEPCAFControl import STEPCAFControl_Reader as Reader
    elif ext in (".iges", ".igs"):
        from OCP.IGESCAFControl import IGESCAFControl_Reader as Reader
    else:
        raise ChiaroError(f"{path}: not a STEP or IGES file: the name must end in .step, .stp, .iges or .igs")
    reader = Reader()
    reader.SetColorMode(True)
    reader.SetNameMode(True)
    if reader.ReadFile(path) != IFSelect_RetDone:
        raise ChiaroError(f"{path}: OpenCASCADE could not read it as {'STEP' if ext in ('.step', '.stp') else 'IGES'}")
    doc = TDocStd_Document(TCollection_ExtendedString("chiaro"))
    if not reader.Transfer(doc):
        raise ChiaroError(f"{path}: OpenCASCADE could not transfer its shapes")
    shapes = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    colours = XCAFDoc_DocumentTool.ColorTool_s(doc.Main())
    from OCP.BRep import BRep_Builder
    from OCP.TopoDS import TopoDS_Compound

    labels = _collection("TDF", "TDF_LabelSequence", "Sequence_TDF_Label")()
    shapes.GetFreeShapes(labels)
    compound, builder = TopoDS_Compound(), BRep_Builder()
    builder.MakeCompound(compound)
    names = []
    for i in range(1, labels.Length() + 1):
        label = labels.Value(i)
        builder.Add(compound, shapes.GetShape_s(label))
        names.append(_label_name(label))
    if labels.Length() == 0:
        raise ChiaroError(f"{path}: the file holds no shapes")
    return compound, _Styles(doc, shapes, colours, reader), (", ".join(n for n in names if n) or None)


def _label_name(label):
    from OCP.TDataStd import TDataStd_Name

    attr = TDataStd_Name()
    if not label.IsNull() and label.FindAttribute(TDataStd_Name.GetID_s(), attr):
        return attr.Get().ToExtString()
    return None


class _Styles:
    """Colours of sub-shapes (faces, solids), and the names of faces, where
    the file gives them."""

    def __init__(self, doc, shapes, colours, reader):
        # The document owns the labels the tools look up, the reader the
        # map from shapes back to the file's entities: keep both alive.
        self.doc, self.shapes, self.colours, self.reader = doc, shapes, colours, reader
        self.entities = reader.ChangeReader().WS().TransferReader()

    def name(self, face):
        """The name of the file's entity that made `face` (STEP's
        ADVANCED_FACE name, IGES's entity label); None for none, '' or
        STEP's 'NONE'."""
        entity = self.entities.EntityFromShapeResult(face, 1)
        text = None
        if entity is not None and hasattr(entity, "Name"):
            name = entity.Name()
            text = None if name is None else name.ToCString()
        elif entity is not None and hasattr(entity, "HasName") and entity.HasName():
            text = entity.NameValue().ToCString()
        return text if text and text != "NONE" else None

    def colour(self, shape):
        from OCP.Quantity import Quantity_Color
        from OCP.XCAFDoc import XCAFDoc_ColorType

        c = Quantity_Color()
        for kind in (XCAFDoc_ColorType.XCAFDoc_ColorSurf, XCAFDoc_ColorType.XCAFDoc_ColorGen):
            if self.colours.GetColor(shape, kind, c):
                return (c.Red(), c.Green(), c.Blue())
        return None


def _bounds(shape):
    """OpenCASCADE's bounding box of the exact geometry (not of a tessellation)."""
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    box = Bnd_Box()
    BRepBndLib.AddOptimal_s(shape, box, False, False)
    lo, hi = box.CornerMin(), box.CornerMax()
    return (lo.X(), lo.Y(), lo.Z()), (hi.X(), hi.Y(), hi.Z())


def _tessellate(path, shape, styles) -> StepMesh:
    from OCP.BRep import BRep_Tool
    from OCP.BRepLib import BRepLib_ToolTriangulatedShape
    from OCP.TopAbs import TopAbs_FACE, TopAbs_REVERSED, TopAbs_SOLID
    from OCP.TopExp import TopExp, TopExp_Explorer
    from OCP.TopLoc import TopLoc_Location

    face_map = _collection("TopTools", "TopTools_IndexedMapOfShape", "IndexedMap_TopoDS_Shape_TopTools_ShapeMapHasher")()
    TopExp.MapShapes_s(shape, TopAbs_FACE, face_map)
    solid_colour = {}
    explorer = TopExp_Explorer(shape, TopAbs_SOLID)
    while explorer.More():
        solid = explorer.Current()
        colour = styles.colour(solid)
        faces = TopExp_Explorer(solid, TopAbs_FACE)
        while faces.More():
            solid_colour.setdefault(face_map.FindIndex(faces.Current()), colour)
            faces.Next()
        explorer.Next()
    vertices, normals, triangles, face_ids = [], [], [], []
    face_colors, face_names, offset, start = [], [], 0, {}
    for f in range(1, face_map.Extent() + 1):
        face = _downcast("Face")(face_map.FindKey(f))
        loc = TopLoc_Location()
        tri = BRep_Tool.Triangulation_s(face, loc)
        face_colors.append(styles.colour(face) or solid_colour.get(f))
        face_names.append(styles.name(face))
        if tri is None:
            continue
        if not tri.HasNormals():
            BRepLib_ToolTriangulatedShape.ComputeNormals_s(face, tri)
        trsf = loc.Transformation()
        flip = face.Orientation() == TopAbs_REVERSED
        n = tri.NbNodes()
        for j in range(1, n + 1):
            p = tri.Node(j).Transformed(trsf)
            d = tri.Normal(j).Transformed(trsf)
            vertices.append((p.X(), p.Y(), p.Z()))
            s = -1.0 if flip else 1.0
            normals.append((s * d.X(), s * d.Y(), s * d.Z()))
        for k in range(1, tri.NbTriangles() + 1):
            a, b, c = tri.Triangle(k).Get()
            triangles.append((offset + a - 1, offset + c - 1, offset + b - 1) if flip else (offset + a - 1, offset + b - 1, offset + c - 1))
            face_ids.append(f - 1)
        start[f] = offset
        offset += n
    if not triangles:
        raise ChiaroError(f"{path}: the part has no faces to tessellate")
    edges = _edges(shape, face_map, start)
    colours = None
    if any(c is not None for c in face_colors):
        grey = (0.7, 0.7, 0.7)
        per_face = np.array([c or grey for c in face_colors], dtype=np.float64)
        colours = np.empty((len(vertices), 3))
        for fi, s in start.items():
            end = min((v for v in start.values() if v > s), default=len(vertices))
            colours[s:end] = per_face[fi - 1]
    vertices = np.array(vertices, dtype=np.float64)
    triangles = np.array(triangles, dtype=np.int64)
    # OpenCASCADE leaves zero-area triangles at poles and apexes (two corners
    # at one point, as the renderer welds them in float32): left out, the
    # solid stays closed.
    corners = vertices.astype(np.float32)[triangles]
    kept = ~((corners[:, 0] == corners[:, 1]).all(1) | (corners[:, 1] == corners[:, 2]).all(1)
             | (corners[:, 0] == corners[:, 2]).all(1))
    return StepMesh(
        vertices=vertices,
        faces=triangles[kept],
        normals=np.array(normals, dtype=np.float64),
        face_ids=np.array(face_ids, dtype=np.int64)[kept],
        edges=edges,
        colors=colours,
        face_colors=face_colors,
        face_names=face_names,
    )


def _edges(shape, face_map, start) -> list:
    """Each B-rep edge (degenerate ones left out) as the polyline its first
    face's triangulation has along it."""
    from OCP.BRep import BRep_Tool
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE
    from OCP.TopExp import TopExp
    from OCP.TopLoc import TopLoc_Location

    faces_of = _collection(
        "TopTools", "TopTools_IndexedDataMapOfShapeListOfShape",
        "IndexedDataMap_TopoDS_Shape_List_TopoDS_Shape_TopTools_ShapeMapHasher")()
    TopExp.MapShapesAndAncestors_s(shape, TopAbs_EDGE, TopAbs_FACE, faces_of)
    out = []
    for e in range(1, faces_of.Extent() + 1):
        edge = _downcast("Edge")(faces_of.FindKey(e))
        if BRep_Tool.Degenerated_s(edge):
            continue
        faces = faces_of.FindFromIndex(e)
        if faces.Size() == 0:
            continue
        face = _downcast("Face")(faces.First())
        loc = TopLoc_Location()
        tri = BRep_Tool.Triangulation_s(face, loc)
        if tri is None:
            continue
        poly = BRep_Tool.PolygonOnTriangulation_s(edge, tri, loc)
        if poly is None:
            continue
        trsf = loc.Transformation()
        nodes = poly.Nodes()
        points = []
        for k in range(nodes.Lower(), nodes.Upper() + 1):
            p = tri.Node(nodes.Value(k)).Transformed(trsf)
            points.append((p.X(), p.Y(), p.Z()))
        out.append(np.array(points, dtype=np.float64))
    return out
