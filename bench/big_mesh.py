#!/usr/bin/env python3
"""Writes a closed torus of N triangles as a binary STL and a binary PLY, for
the loader throughput and the 10M-triangle render figures of the README's
"Memory" section. The files are large (N = 10M: 500 MB STL, 190 MB PLY);
write them to a temporary folder, never into the repository.

    python3 bench/big_mesh.py OUT_DIR [--triangles 10000000]
    cargo run --release -p chiaro --example load_time -- OUT_DIR/torus.stl OUT_DIR/torus.ply
"""
import argparse
import math
import os

import numpy as np


def torus(triangles):
    """Vertices (V×3 float32) and faces (F×3 uint32) of a u × v torus grid, 2uv ≈ triangles."""
    u = max(3, int(math.sqrt(triangles / 2 * 1.25)))
    v = max(3, triangles // (2 * u))
    a = np.linspace(0, 2 * np.pi, u, endpoint=False)
    b = np.linspace(0, 2 * np.pi, v, endpoint=False)
    aa, bb = np.meshgrid(a, b, indexing="ij")
    r = 1.0 + 0.3 * np.cos(bb)
    vertices = np.stack([r * np.cos(aa), 0.3 * np.sin(bb), r * np.sin(aa)], axis=-1).reshape(-1, 3).astype(np.float32)
    i, j = np.meshgrid(np.arange(u), np.arange(v), indexing="ij")
    i1, j1 = (i + 1) % u, (j + 1) % v
    p00, p01, p10, p11 = i * v + j, i * v + j1, i1 * v + j, i1 * v + j1
    faces = np.concatenate([np.stack([p00, p01, p11], -1).reshape(-1, 3), np.stack([p00, p11, p10], -1).reshape(-1, 3)])
    return vertices, faces.astype(np.uint32)


def write_stl(path, vertices, faces):
    facet = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
    assert facet.itemsize == 50
    records = np.zeros(len(faces), dtype=facet)
    records["corners"] = vertices[faces]
    with open(path, "wb") as f:
        f.write(b"chiaro bench/big_mesh.py".ljust(80, b" "))
        f.write(np.uint32(len(faces)).tobytes())
        records.tofile(f)


def write_ply(path, vertices, faces):
    face = np.dtype([("count", "u1"), ("indices", "<u4", 3)])
    records = np.empty(len(faces), dtype=face)
    records["count"] = 3
    records["indices"] = faces
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {len(faces)}\nproperty list uchar uint vertex_indices\nend_header\n"
    )
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        vertices.astype("<f4").tofile(f)
        records.tofile(f)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out_dir")
    parser.add_argument("--triangles", type=int, default=10_000_000)
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    vertices, faces = torus(args.triangles)
    for name, write in [("torus.stl", write_stl), ("torus.ply", write_ply)]:
        path = os.path.join(args.out_dir, name)
        write(path, vertices, faces)
        print(f"{path}: {len(faces)} triangles, {len(vertices)} vertices, {os.path.getsize(path) / 1e6:.1f} MB")


if __name__ == "__main__":
    main()
