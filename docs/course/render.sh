#!/usr/bin/env bash
# Renders every picture of the course guide (docs/course/*.md) from the
# scenes in examples/course/, one command per picture, with the release
# binary; images/README.md lists the same commands. The depth map of
# chapter 5, the STEP part of chapter 1 and the profile plot of chapter 4
# are drawn by depth_map.py, step_part.py and measure.py (with matplotlib)
# through the Python package (PYTHON,
# default .venv/bin/python, with chiaro and its [step] extra installed:
# python/tests/run.sh); the STEP file is read from ../shared/data/models.
#
#   docs/course/render.sh        (from anywhere in the repository)
#
# Look at every image before committing it.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
cargo build --release -p chiaro-cli
chiaro="${CARGO_TARGET_DIR:-$root/target}/release/chiaro"
python="${PYTHON:-$root/.venv/bin/python}"
ex=examples/course
out=docs/course/images

# 1. Curved surfaces and the viewing aids
"$chiaro" render $ex/01-curved-surfaces.toml -o $out/01-curved.png
"$chiaro" render $ex/01-curved-surfaces.toml -o $out/01-curved-edges.png --set 'render.edges=["feature","silhouette"]'
"$chiaro" render $ex/01-curved-surfaces.toml -o $out/01-curved-wire.png --set 'render.edges="all"' --set render.edge_width=1
"$chiaro" sweep $ex/01-curved-surfaces.toml -o $out/01-curved-transparency.png --width 320 --height 180 --set materials.glaze.opacity=0.45 --set materials.porcelain.opacity=0.45 --set materials.brass.opacity=0.45 --vary render.transparency=sorted,screen-door
"$chiaro" render $ex/01-curved-surfaces.toml -o $out/01-curved-xray.png --set render.xray=true
"$chiaro" render $ex/01-curved-surfaces.toml -o $out/01-curved-section.png --set 'sections=[{ normal = [0, 0, 1], point = [-0.2, 0, 0], objects = [0] }, { normal = [0, 0, 1], point = [-2.4, 0, -0.4], objects = [1] }, { normal = [0, 0, 1], point = [2.4, 0.55, 0.2], objects = [2], hatch = true, hatch_spacing = 0.04 }]'
"$chiaro" render $ex/01-cad-part.toml -o $out/01-part.png --set 'render.edges=["feature","silhouette"]'
"$python" docs/course/step_part.py ../shared/data/models/cad/trimesh_parts/featuretype.STEP $out/01-part-step.png
"$chiaro" sweep $ex/01-cad-part.toml -o $out/01-part-transparency.png --width 320 --height 180 --set materials.cad.opacity=0.4 --vary render.transparency=sorted,screen-door
"$chiaro" render $ex/01-cad-part.toml -o $out/01-part-xray.png --set render.xray=true
"$chiaro" render $ex/01-cad-part.toml -o $out/01-part-section.png --set 'sections=[{ normal = [0, 0, 1], hatch = true, hatch_spacing = 0.05 }]'
"$chiaro" render $ex/01-cad-part.toml -o $out/01-part-hidden-line.png --set 'render.style="hidden-line"' --set 'render.hidden_edges="dashed"' --set 'image.background=[1,1,1]'

# 2. The light sources
"$chiaro" sweep $ex/02-lights.toml -o $out/02-ambient.png --vary 'lights.0.intensity=[0,0,0],[0.25,0.25,0.25],[0.5,0.5,0.5]'
"$chiaro" sweep $ex/02-lights.toml -o $out/02-intensity.png --vary 'lights.1.intensity=[0.3,0.3,0.3],[0.6,0.6,0.6],[0.9,0.9,0.9]'
"$chiaro" sweep $ex/02-lights.toml -o $out/02-position.png --vary 'lights.1.position=[-3,3.5,4],[0,0,5],[4,0,1],[0,4,-3]'
"$chiaro" sweep $ex/02-lights.toml -o $out/02-colour.png --vary 'lights.1.intensity=[0.9,0.9,0.9],[0.9,0.3,0.3],[0.3,0.9,0.3],[0.3,0.3,0.9]'
"$chiaro" sweep $ex/02-lights.toml -o $out/02-number.png --vary 'lights.2.intensity=[0,0,0],[0.3,0.5,0.9]' --vary 'lights.3.intensity=[0,0,0],[0.6,0.25,0.1]'
"$chiaro" sweep $ex/02-lights.toml -o $out/02-split.png --vary 'lights.1.diffuse=[0,0,0],[0.9,0.9,0.9]' --vary 'lights.1.specular=[0,0,0],[0.9,0.9,0.9],[0.9,0.5,0.1]'
"$chiaro" sweep $ex/02-lights.toml -o $out/02-terms.png --vary 'render.terms=["ambient"],["diffuse"],["specular"],["ambient","diffuse","specular"]'

# 3. The material
"$chiaro" sweep $ex/03-materials.toml -o $out/03-ka-kd.png --vary materials.m.ka=0,0.4,0.8 --vary materials.m.kd=0.2,0.5,0.8
"$chiaro" sweep $ex/03-materials.toml -o $out/03-ks-n.png --vary materials.m.ks=0.2,0.5,0.9 --vary materials.m.shininess=1,10,100,1000
"$chiaro" sweep $ex/03-materials.toml -o $out/03-weight.png --set 'lights.2.direction=[0.2,-0.3,1]' --set 'lights.2.intensity=[0.8,0.8,0.8]' --vary materials.m.specular_weight=constant,fresnel --vary materials.m.ks=0.1,0.5
"$chiaro" sweep $ex/03-materials.toml -o $out/03-colour.png --vary 'materials.m.color=[0.8,0.1,0.1],[0.1,0.6,0.2],[0.2,0.4,0.8],[0.9,0.8,0.2]'
"$chiaro" sweep $ex/03-materials.toml -o $out/03-atlas.png --vary objects.0.material=chalk,paper,plastic,metal,mirror

# 4. The shading algorithms
"$chiaro" sweep $ex/04-shading.toml -o $out/04-sheet.png --vary objects.0.segments=8,16,64 --vary render.shading=flat,gouraud,phong
"$chiaro" sweep $ex/04-shading.toml -o $out/04-closeup.png --set camera.view_height=0.9 --set 'camera.eye=[-0.4,0.38,6]' --set 'camera.target=[-0.4,0.38,0]' --vary render.shading=gouraud,phong
"$chiaro" render $ex/04-shading.toml -o $out/04-mach.png --set render.shading=flat --set objects.0.segments=16 --width 480 --height 400
"$python" docs/course/measure.py $out/04-mach-profile.png
"$chiaro" turntable $ex/04-shading.toml -o $out/04-circling-gouraud.gif --move light --axis z --frames 36 --set render.shading=gouraud --set objects.0.segments=10
"$chiaro" turntable $ex/04-shading.toml -o $out/04-circling-phong.gif --move light --axis z --frames 36 --set render.shading=phong --set objects.0.segments=10

# 5. Shadows from several lights
"$chiaro" render $ex/05-shadows.toml -o $out/05-lights-1.png --width 320 --height 200 --set 'lights.2.intensity=[0,0,0]' --set 'lights.3.intensity=[0,0,0]'
"$chiaro" render $ex/05-shadows.toml -o $out/05-lights-2.png --width 320 --height 200 --set 'lights.3.intensity=[0,0,0]'
"$chiaro" render $ex/05-shadows.toml -o $out/05-lights-3.png --width 320 --height 200
"$chiaro" render $ex/05-shadows.toml -o $out/05-shadows.png
"$chiaro" render $ex/05-shadows.toml -o $out/05-ray-hard.png --set shadows.method=ray
"$chiaro" render $ex/05-shadows.toml -o $out/05-ray-soft.png --set shadows.method=ray --set lights.1.radius=0.6 --set lights.2.radius=0.6 --set lights.3.radius=0.6
"$python" docs/course/depth_map.py $ex/05-shadows.toml 1 $out/05-depth.png

# 6. Texture mapping
"$chiaro" sweep $ex/06-floor.toml -o $out/06-filters.png --vary materials.floor.filter=nearest,bilinear,trilinear --vary materials.floor.anisotropy=1,16
"$chiaro" sweep $ex/06-wallpaper.toml -o $out/06-wallpaper.png --vary materials.globe.uv=spherical,cylindrical,planar,box
"$chiaro" sweep $ex/06-globe.toml -o $out/06-projections.png --vary materials.globe.uv=spherical,cylindrical,box
"$chiaro" sweep $ex/06-seam.toml -o $out/06-seam.png --vary materials.bark.wrap=repeat,mirror
"$chiaro" render $ex/06-relief.toml -o $out/06-relief.png
"$chiaro" turntable $ex/06-relief.toml -o $out/06-relief-light.gif --move light --frames 24 --width 320 --height 160
"$chiaro" render $ex/06-paint-studs.toml -o $out/06-painted-studs.png
"$chiaro" render $ex/06-painted.toml -o $out/06-painted.png
"$chiaro" turntable $ex/06-painted.toml -o $out/06-painted-light.gif --move light --frames 24 --width 400 --height 188
