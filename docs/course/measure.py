"""The numbers of the course guide that are read from pixels, measured by
rendering the course scenes with the Python package (linear output, so a
pixel is eq. 7's I, in 8-bit levels):

- chapter 4: the peak highlight of Gouraud and Phong shading on the same
  sphere meshes; over a light circling the view axis, how much each peak
  varies; a luminance profile across the facets of flat shading (Mach
  bands), printed as numbers and, given a file name, plotted there with
  Gouraud's profile along the same row (matplotlib);
- chapter 6: how well a wrapped image meets itself at the seam, with
  `wrap` "repeat" and "mirror"; how much of the studs' pattern stays put
  when the light moves to the other side, painted into the texture and
  made by a bump map.

    python docs/course/measure.py [docs/course/images/04-mach-profile.png]
"""

import math
import pathlib
import sys

import numpy as np

import chiaro

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHADING = ROOT / "examples/course/04-shading.toml"
SEAM = ROOT / "examples/course/06-seam.toml"
PAINTED = ROOT / "examples/course/06-painted.toml"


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


def mach_profile(shading="flat"):
    """Luminance along the image row through the sphere's centre, 16 segments."""
    scene = chiaro.Scene.load(SHADING)
    scene.render.shading = shading
    scene.objects[0].segments = 16
    image = scene.render(width=480, height=400).array
    return luminance(image[200])


def seam(wrap):
    """(the colour jump between the two columns either side of the seam, in
    the middle of the image, and the median jump between neighbouring
    columns), mean |ΔRGB| in levels."""
    scene = chiaro.Scene.load(SEAM)
    scene.materials["bark"].wrap = wrap
    image = scene.render().array[..., :3].astype(np.float64)
    jumps = np.abs(np.diff(image, axis=1)).mean(axis=(0, 2))
    middle = image.shape[1] // 2
    return jumps[middle - 1], np.median(jumps[middle - 60:middle + 60])


def detail(lum):
    """What is left of an image after a 9 × 9 box blur is taken off it: its small-scale pattern."""
    box = np.ones(9) / 9
    blurred = np.apply_along_axis(lambda r: np.convolve(r, box, mode="same"), 1, lum)
    blurred = np.apply_along_axis(lambda c: np.convolve(c, box, mode="same"), 0, blurred)
    return (lum - blurred)[8:-8, 8:-8]


def painted_vs_bump():
    """The correlation of each square's stud pattern (detail()) lit from
    behind on the right and from in front on the left: 1 if it ignores the
    light, negative if the lit sides swap."""
    scene = chiaro.Scene.load(PAINTED)
    squares = {"bump map": np.s_[90:230, 80:260], "painted": np.s_[90:230, 380:560]}
    lit = []
    for position in ([1.6, 1.5, -1.4], [-1.6, 1.5, 1.4]):
        scene.lights[1].position = position
        lit.append(luminance(scene.render().array))
    return {name: np.corrcoef(detail(lit[0][s]).ravel(), detail(lit[1][s]).ravel())[0, 1] for name, s in squares.items()}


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
    print("\nthe seam of 06-seam.toml: mean |ΔRGB| across it, and between neighbouring columns (median)")
    for wrap in ("repeat", "mirror"):
        across, median = seam(wrap)
        print(f"{wrap}: {across:.1f} across the seam, {median:.1f} between neighbours")
    print("\n06-painted.toml, the light moved to the other side: correlation of each square's stud pattern")
    for name, r in painted_vs_bump().items():
        print(f"{name}: {r:+.2f}")
    if len(sys.argv) > 1:
        plot(seen, row, mach_profile("gouraud")[seen[0]:seen[-1] + 1], sys.argv[1])


def plot(x, flat, gouraud, path):
    """The two profiles along one row: flat's steps, Gouraud's kinks."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    x = np.arange(x[0], x[-1] + 1)
    fig, ax = plt.subplots(figsize=(6.4, 2.8), dpi=100)
    ax.step(x, flat, where="mid", label="flat")
    ax.plot(x, gouraud, label="Gouraud", linewidth=1)
    ax.set_xlabel("image x (pixels), row through the centre")
    ax.set_ylabel("luminance (levels)")
    ax.legend(frameon=False)
    fig.tight_layout()
    fig.savefig(path)
    print(f"plotted to {path}")


if __name__ == "__main__":
    main()
