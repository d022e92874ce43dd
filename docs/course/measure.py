"""The numbers of the course guide that are read from pixels, measured by
rendering the course scenes with the Python package (linear output, so a
pixel is eq. 7's I, in 8-bit levels):

- chapter 4: the peak highlight of Gouraud and Phong shading on the same
  sphere meshes; over a light circling the view axis, how much each peak
  varies; a luminance profile across the facets of flat shading (Mach
  bands), printed as numbers and, when matplotlib is there, plotted to
  docs/course/images/04-mach-profile.png.

    python docs/course/measure.py
"""

import math
import pathlib

import numpy as np

import chiaro

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHADING = ROOT / "examples/course/04-shading.toml"


def luminance(rgb):
    """Rec. 709 luminance of 8-bit linear RGB, in levels 0..255."""
    return rgb[..., :3].astype(np.float64) @ np.array([0.2126, 0.7152, 0.0722])


def peak(shading, segments, direction=None):
    """The brightest pixel's luminance on the sphere of 04-shading.toml."""
    scene = chiaro.Scene.load(SHADING)
    scene.render.shading = shading
    scene.objects[0].segments = segments
    if direction is not None:
        scene.lights[1].direction = direction
    return luminance(scene.render().array).max()


def circling(shading, segments=10, frames=36):
    """(min, max) of the peak over a light turned about the view axis (z)."""
    d = np.array([0.55, -0.5, -1.0])
    peaks = []
    for k in range(frames):
        a = 2 * math.pi * k / frames
        turned = [d[0] * math.cos(a) - d[1] * math.sin(a), d[0] * math.sin(a) + d[1] * math.cos(a), d[2]]
        peaks.append(peak(shading, segments, turned))
    return min(peaks), max(peaks)


def mach_profile():
    """Luminance along the image row through the sphere's centre, flat shading, 16 segments."""
    scene = chiaro.Scene.load(SHADING)
    scene.render.shading = "flat"
    scene.objects[0].segments = 16
    image = scene.render(width=480, height=400).array
    return luminance(image[200])


def main():
    print("peak highlight (luminance, levels of 255) on the sphere of 04-shading.toml")
    print("| segments | Gouraud | Phong |")
    print("|---:|---:|---:|")
    for segments in (8, 12, 16, 32, 64):
        print(f"| {segments} | {peak('gouraud', segments):.1f} | {peak('phong', segments):.1f} |")
    print("\nlight circling the view axis, 10 segments, 36 positions: peak min..max")
    for shading in ("gouraud", "phong"):
        lo, hi = circling(shading)
        print(f"{shading}: {lo:.1f} .. {hi:.1f} (varies by {hi - lo:.1f})")
    row = mach_profile()
    seen = np.nonzero(row > 0)[0]
    row = row[seen[0]:seen[-1] + 1]
    steps = np.nonzero(np.abs(np.diff(row)) > 0.5)[0]
    print(f"\nflat shading, row 200, x = {seen[0]}..{seen[-1]}: {len(steps)} steps; each facet's level (x from .. to: level)")
    start = 0
    for s in list(steps) + [len(row) - 1]:
        print(f"  {seen[0] + start:3d}..{seen[0] + s:3d}: {row[start:s + 1].mean():6.1f}  (spread {np.ptp(row[start:s + 1]):.1f})")
        start = s + 1
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib is not installed: no plot)")
        return
    fig, ax = plt.subplots(figsize=(6.4, 2.6), dpi=100)
    ax.step(np.arange(seen[0], seen[-1] + 1), row, where="mid")
    ax.set_xlabel("image x (pixels), row through the centre")
    ax.set_ylabel("luminance (levels)")
    fig.tight_layout()
    fig.savefig(ROOT / "docs/course/images/04-mach-profile.png")


if __name__ == "__main__":
    main()
