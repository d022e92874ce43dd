#!/usr/bin/env bash
# Fills fuzz/corpus/TARGET with seeds made from the repository's own files
# (tests/data, tests/scenes, examples). Run from anywhere; it only writes
# under fuzz/corpus, which git ignores. More seeds, read-only, come from the
# shared model folder passed on the command line (see README.md).
set -euo pipefail
fuzz="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$fuzz")"
corpus="$fuzz/corpus"
data="$repo/tests/data"
mkdir -p "$corpus"/{obj,stl,ply,gltf,glb,bezier,texture,scene_toml,scene_json,raster}

# obj: the OBJ text, a NUL, the MTL it names (when there is one beside it).
find "$data" -iname '*.obj' | while read -r obj; do
  name="$(basename "$obj" .obj)"
  mtl="$(grep -m1 '^mtllib ' "$obj" | sed 's/^mtllib *//; s/\r$//' || true)"
  out="$corpus/obj/$name"
  if [ -n "$mtl" ] && [ -f "$(dirname "$obj")/$mtl" ]; then
    { cat "$obj"; printf '\0'; cat "$(dirname "$obj")/$mtl"; } > "$out"
  else
    cp "$obj" "$out"
  fi
done
find "$data" -iname '*.stl' -exec cp {} "$corpus/stl/" \;
find "$data" -iname '*.ply' -exec cp {} "$corpus/ply/" \;
find "$data" -iname '*.gltf' -exec cp {} "$corpus/gltf/" \;
find "$data" -iname '*.glb' -exec cp {} "$corpus/glb/" \;
cp "$data/teapot/teapot" "$data/teapot/teapot.bpt" "$corpus/bezier/"
find "$data" \( -iname '*.png' -o -iname '*.jpg' \) -size -1100k -exec cp {} "$corpus/texture/" \;
find "$repo/tests/scenes" "$repo/examples" -name '*.toml' -exec cp {} "$corpus/scene_toml/" \;
# One override after a NUL, as `--set` gives it.
printf '[[objects]]\nshape = "box"\n\0objects.0.size=[1,2,3]\0camera.fov=30' \
  > "$corpus/scene_toml/with_overrides"
cp "$repo/tests/scenes/parse/full.json" "$corpus/scene_json/"
# The TOML scenes as JSON too.
python3 - "$corpus/scene_toml" "$corpus/scene_json" <<'PY'
import json, pathlib, sys, tomllib
src, dst = map(pathlib.Path, sys.argv[1:])
for f in src.glob('*.toml'):
    try:
        doc = tomllib.loads(f.read_text())
    except Exception:
        continue
    (dst / (f.stem + '.json')).write_text(json.dumps(doc, indent=1))
PY
# raster: flags, choices, the eye, then two triangles in front of it.
python3 - "$corpus/raster" <<'PY'
import struct, sys, pathlib
out = pathlib.Path(sys.argv[1])
tris = [0, 0, 0, 1, 0, 0, 0, 1, 0,  0, 0, -1, 1, 1, -1, -1, 1, 0.5]
for flags, choices in [(0, 0), (0xff, 0x0f), (0x2a, 0x35), (0x48, 0x86)]:
    floats = [0.5, 1.0, 4.0]
    if flags & 0x40:
        floats += [0, 0.2, 0, 0, 1, 0]
    if flags & 0x80:
        floats += [0.1, 0, 0, 10, 20, 30, 1, 2, 1]
    blob = bytes([flags, choices]) + struct.pack('<%df' % len(floats + tris), *(floats + tris))
    (out / f'seed_{flags:02x}_{choices:02x}').write_bytes(blob)
PY
echo "seeds in $corpus:"; for d in "$corpus"/*; do echo "  $(basename "$d"): $(ls "$d" | wc -l)"; done
