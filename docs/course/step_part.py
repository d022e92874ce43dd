"""The CAD part of chapter 1 from its STEP file: OpenCASCADE tessellates the
B-rep (chiaro.load_step, `pip install .[step]`) with its own face normals,
and the mesh takes the place of the STL in examples/course/01-cad-part.toml
(the STEP file is in millimetres, the STL in inches: scale 1/25.4).

    python docs/course/step_part.py STEP_FILE OUT.png
"""

import sys

import chiaro


def main():
    step, out = sys.argv[1], sys.argv[2]
    scene = chiaro.Scene.load("examples/course/01-cad-part.toml")
    del scene.objects[0]
    part = chiaro.load_step(step)
    scene.add_mesh(part, material="cad", rotation=[-90, 0, 0], scale=1 / 25.4)
    scene.render.edges = ["feature", "silhouette"]
    scene.render().save(out)
    print(f"{out}: {part}")


if __name__ == "__main__":
    main()
