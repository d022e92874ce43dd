#!/usr/bin/env bash
# Renders the gallery: every examples/*.toml to docs/images/NAME.png, the
# built-in demo to docs/images/demo.png, the CAD part without its crease
# angle (cad-part-rounded.png), the sweep sheets and the turntable GIFs, all
# with the release binary.
#
#   docs/images/render-gallery.sh        (from anywhere in the repository)
#
# Look at every image before committing it.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
cargo build --release -p chiaro-cli
chiaro="${CARGO_TARGET_DIR:-$root/target}/release/chiaro"
out=docs/images

"$chiaro" render -o "$out/demo.png"
for scene in examples/*.toml; do
  name="$(basename "$scene" .toml)"
  "$chiaro" render "$scene" -o "$out/$name.png"
done
"$chiaro" render examples/cad-part.toml -o "$out/cad-part-rounded.png" --set objects.0.crease_angle=180
"$chiaro" render examples/line-views.toml -o "$out/line-views-hidden.png" \
  --set 'render.style="hidden-line"' --set 'image.background=[1,1,1]' --set 'render.hidden_edges="dashed"'
"$chiaro" render examples/line-views.toml -o "$out/line-views.svg" --set 'render.style="hidden-line"' --set 'image.background=[1,1,1]'
"$chiaro" render examples/line-views.toml -o "$out/line-views-wireframe.png" --set 'render.style="wireframe"' --set 'image.background=[1,1,1]' \
  --set 'render.edges="all"' --set 'render.edge_color=[0.1,0.2,0.5]' --set 'render.edge_width=0.75'
"$chiaro" sweep examples/sweep.toml -o "$out/sweep-shading-shininess.png" \
  --vary render.shading=flat,gouraud,phong --vary materials.m.shininess=5,20,100
"$chiaro" sweep examples/sweep.toml -o "$out/sweep-terms.png" \
  --vary 'render.terms=["ambient"],["diffuse"],["specular"],["ambient","diffuse","specular"]'
"$chiaro" turntable examples/highlight-turntable.toml --move light --axis z --frames 48 -o "$out/highlight-turntable.gif"
"$chiaro" turntable examples/cad-part.toml --width 320 --height 240 --frames 48 -o "$out/cad-part-turntable.gif"
