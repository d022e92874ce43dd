#!/usr/bin/env bash
# Renders the gallery: every examples/*.toml to docs/images/NAME.png, the
# built-in demo to docs/images/demo.png, and the CAD part without its crease
# angle (cad-part-rounded.png), all with the release binary.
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
