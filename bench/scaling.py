#!/usr/bin/env python3
"""How chiaro's frame time and peak memory grow with triangles and pixels.

Renders a sphere primitive on a floor with two point lights (Phong), once
over triangle counts at a fixed image and once over image sizes at a fixed
mesh, at 1 and 4 samples, with `chiaro bench --json` (the median of a few
frames, per stage) and the peak resident memory of each run. Prints the
table, fits the constants (ns per triangle, ns per pixel) and draws
docs/images/scaling-triangles.png and docs/images/scaling-pixels.png.

    python3 bench/scaling.py [--quick] [--out docs/images] [--json results.json]

Needs numpy and matplotlib (any virtualenv that has them). chiaro is built
in release mode first. The machine's speed drifts: compare the shapes of
the curves, and runs made together.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STAGES = ["vertex", "setup", "tiles", "shadows", "edges"]

SCENE = """\
[image]
width = {w}
height = {h}
samples = {samples}

[camera]
eye = [0.0, 1.6, 3.6]
target = [0.0, 0.0, 0.0]
fov = 40.0

[render]
shading = "phong"

[[lights]]
type = "ambient"
intensity = [0.2, 0.2, 0.2]

[[lights]]
type = "point"
position = [4.0, 7.0, 3.0]
intensity = [0.75, 0.75, 0.72]

[[lights]]
type = "point"
position = [-6.0, 4.0, 1.0]
intensity = [0.35, 0.38, 0.45]

[[objects]]
shape = "sphere"
radius = 1.0
segments = {segments}

[[objects]]
shape = "plane"
size = [8.0, 8.0]
position = [0.0, -1.0, 0.0]
"""


def run(chiaro, w, h, samples, segments, frames):
    """One `chiaro bench` run: its JSON record and the run's peak RSS in bytes."""
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(SCENE.format(w=w, h=h, samples=samples, segments=segments))
    try:
        proc = subprocess.Popen([chiaro, "bench", f.name, "--frames", str(frames), "--json"],
                                stdout=subprocess.PIPE, text=True)
        out = proc.stdout.read()
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = os.waitstatus_to_exitcode(status)
        if proc.returncode != 0:
            sys.exit(f"scaling.py: chiaro bench failed for {w}x{h}, {samples} samples, {segments} segments")
    finally:
        os.unlink(f.name)
    rec = json.loads(out)
    rec["peak_rss"] = usage.ru_maxrss * 1024
    return rec


def fit(xs, ys):
    """Least-squares y = a + b·x over the larger half of the points (the constant b)."""
    import numpy as np
    xs, ys = np.array(xs, float), np.array(ys, float)
    keep = xs >= np.median(xs)
    b, a = np.polyfit(xs[keep], ys[keep], 1)
    return a, b


def plot(rows, key, label, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(11, 4.2))
    for samples, style in ((1, "-"), (4, "--")):
        sel = sorted((r for r in rows if r["samples"] == samples), key=lambda r: r[key])
        xs = [r[key] for r in sel]
        ax_t.loglog(xs, [r["median_ms"] for r in sel], "k" + style, marker="o", label=f"frame, {samples} spp")
        for stage, colour in zip(STAGES[:3], ("tab:blue", "tab:orange", "tab:green")):
            ys = [max(r["stages_median_ms"][stage], 1e-3) for r in sel]
            ax_t.loglog(xs, ys, style, color=colour, marker=".", label=f"{stage}, {samples} spp")
        ax_m.loglog(xs, [r["peak_rss"] / 2**20 for r in sel], "k" + style, marker="o", label=f"peak RSS, {samples} spp")
        ax_m.loglog(xs, [r["memory_bytes"] / 2**20 for r in sel], style, color="tab:red", marker=".",
                    label=f"counted, {samples} spp")
    lo, hi = min(r[key] for r in rows), max(r[key] for r in rows)
    ref = [r["median_ms"] for r in rows if r[key] == hi and r["samples"] == 1][0]
    ax_t.loglog([lo, hi], [ref * lo / hi, ref], ":", color="grey", label="linear")
    ax_t.set(xlabel=label, ylabel="ms (median)", title="time")
    ax_m.set(xlabel=label, ylabel="MiB", title="memory")
    for ax in (ax_t, ax_m):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    print(f"wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "images"))
    ap.add_argument("--json", help="also write every record to this file")
    ap.add_argument("--quick", action="store_true", help="up to 1M triangles and 4K, for a check of the script")
    ap.add_argument("--frames", type=int, default=5)
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "chiaro-cli"], cwd=ROOT, check=True)
    chiaro = os.path.join(ROOT, "target", "release", "chiaro")
    # A UV sphere of s segments has about s² triangles.
    segments = [32, 100, 316, 1000, 1732, 3162]
    sizes = [(256, 256), (512, 512), (1024, 1024), (1920, 1080), (3840, 2160), (7680, 4320)]
    if args.quick:
        segments, sizes = segments[:4], sizes[:5]
    tri_rows, px_rows = [], []
    print("| sweep | triangles | image | samples | frame ms | vertex | setup | tiles | peak RSS MiB | counted MiB |")
    print("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|")
    for samples in (1, 4):
        for name, rows, cases in (("triangles", tri_rows, [(1024, 1024, s) for s in segments]),
                                  ("pixels", px_rows, [(w, h, 32) for w, h in sizes])):
            for w, h, s in cases:
                r = run(chiaro, w, h, samples, s, args.frames)
                r["pixels"] = w * h
                rows.append(r)
                st = r["stages_median_ms"]
                print(f"| {name} | {r['triangles']} | {w}x{h} | {samples} | {r['median_ms']:.1f} | {st['vertex']:.1f} | "
                      f"{st['setup']:.1f} | {st['tiles']:.1f} | {r['peak_rss'] / 2**20:.0f} | {r['memory_bytes'] / 2**20:.0f} |",
                      flush=True)
    for samples in (1, 4):
        _, per_tri = fit([r["triangles"] for r in tri_rows if r["samples"] == samples],
                         [r["median_ms"] for r in tri_rows if r["samples"] == samples])
        _, per_px = fit([r["pixels"] for r in px_rows if r["samples"] == samples],
                        [r["median_ms"] for r in px_rows if r["samples"] == samples])
        _, rss_tri = fit([r["triangles"] for r in tri_rows if r["samples"] == samples],
                         [r["peak_rss"] for r in tri_rows if r["samples"] == samples])
        print(f"{samples} spp: {per_tri * 1e6:.1f} ns per triangle, {per_px * 1e6:.2f} ns per pixel, "
              f"{rss_tri:.0f} bytes per triangle (peak RSS); triangle cost overtakes pixel cost at "
              f"{per_px / per_tri:.2f} triangles per pixel")
    plot(tri_rows, "triangles", "triangles (1024×1024)", os.path.join(args.out, "scaling-triangles.png"))
    plot(px_rows, "pixels", "pixels (1k-triangle sphere)", os.path.join(args.out, "scaling-pixels.png"))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"triangles": tri_rows, "pixels": px_rows}, f, indent=1)


if __name__ == "__main__":
    main()
