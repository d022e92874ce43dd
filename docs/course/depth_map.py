"""The shadow as the hidden-surface problem solved from the light: renders
SCENE from point light number LIGHT (looking at the camera's target, a 90°
field of view like a face of its cube map) with chiaro's depth pass, and
writes that depth as a grey PNG (near white, far black, background black).

    python docs/course/depth_map.py examples/course/05-shadows.toml 1 depth.png
"""

import struct
import sys
import zlib

import numpy as np

import chiaro


def write_grey_png(path, grey):
    """An 8-bit greyscale PNG of the H×W uint8 array `grey`."""
    height, width = grey.shape
    rows = b"".join(b"\x00" + grey[y].tobytes() for y in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))


def light_depth(scene, light, size=320):
    """View-space depth from the light, H×W float32, inf where nothing is seen."""
    position = tuple(scene.lights[light].position)
    target = tuple(scene.camera.target)
    scene.camera = [position, target, (0.0, 1.0, 0.0)]
    scene.camera.fov = 90.0
    return scene.render(width=size, height=size, passes=["depth"]).depth


def main():
    scene_path, light, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    depth = light_depth(chiaro.Scene.load(scene_path), light)
    seen = np.isfinite(depth)
    near, far = depth[seen].min(), depth[seen].max()
    grey = np.zeros(depth.shape, np.uint8)
    grey[seen] = np.round(40 + 215 * ((far - depth[seen]) / (far - near)) ** 2).astype(np.uint8)
    write_grey_png(out, grey)
    print(f"{out}: depth from light {light}, {near:.2f} (white) to {far:.2f} (dark grey) scene units")


if __name__ == "__main__":
    main()
