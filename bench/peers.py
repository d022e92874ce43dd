#!/usr/bin/env python3
"""Side-by-side frame times: chiaro vs Mesa's llvmpipe on the peer scenes.

Renders the scenes of the peer harness (shared/peers: sphere and torus of
100k and 1M triangles on a floor, 2 point lights, Phong) with llvmpipe
(moderngl, bench_llvmpipe.py) and with `chiaro bench` on the same scene
converted by peer2chiaro.py, one configuration after the other in the same
run, and prints a Markdown table of the medians and their ratio.

    python3 bench/peers.py --peers ../shared/peers [--work DIR] [--quick]

The peer harness is copied to --work (it writes next to itself), installed
there (install.sh) and its meshes generated once. chiaro is built in release
mode first. Only ratios from one run mean anything: the machine drifts.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def sh(cmd, **kw):
    return subprocess.run(cmd, check=True, text=True, capture_output=True, **kw).stdout


def prepare_peers(peers, work):
    if not os.path.exists(os.path.join(work, "bench_llvmpipe.py")):
        shutil.copytree(peers, work, dirs_exist_ok=True)
        for base, dirs, files in os.walk(work):
            for name in dirs + files:
                os.chmod(os.path.join(base, name), 0o755)
    if not os.path.exists(os.path.join(work, ".venv", "bin", "python")):
        subprocess.run(["bash", "install.sh"], cwd=work, check=True)
    py = os.path.join(work, ".venv", "bin", "python")
    if not os.path.exists(os.path.join(work, "meshes", "torus_1m.obj")):
        subprocess.run([py, "gen_meshes.py"], cwd=work, check=True)
    return py


def llvmpipe_ms(py, work, scene, res, msaa, frames, shadows):
    """llvmpipe's median ms per frame (with shadows: both maps re-rendered every frame)."""
    out = sh([py, "bench_llvmpipe.py", scene, "--shading", "phong", "--shadows", str(int(shadows)), "--msaa", str(msaa),
              "--res", res, "--frames", str(frames), "--no-png"], cwd=work)
    rec = json.loads(out.strip().splitlines()[-1])
    return rec["ms_per_frame"]


def chiaro_ms(chiaro, work, scene, res, msaa, frames, shadows):
    """chiaro's median ms per frame (with shadows: its maps are rendered every frame too)."""
    sys.path.insert(0, work)
    import peer2chiaro
    w, h = (int(v) for v in res.split("x"))
    toml = peer2chiaro.convert(os.path.join(work, scene), shading="phong", shadows=shadows, msaa=msaa, res=(w, h))
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(toml)
    try:
        out = sh([chiaro, "bench", f.name, "--frames", str(frames), "--json"])
    finally:
        os.unlink(f.name)
    return json.loads(out)["median_ms"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--peers", default=os.path.join(ROOT, "..", "shared", "peers"))
    ap.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "chiaro-peers"))
    ap.add_argument("--frames", type=int, default=20)
    ap.add_argument("--quick", action="store_true", help="100k scenes at 1024x1024 only")
    ap.add_argument("--shadows", action="store_true",
                    help="the peers' shadow configuration: 2 point lights with 2048^2 maps, PCF")
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "chiaro-cli"], cwd=ROOT, check=True)
    chiaro = os.path.join(ROOT, "target", "release", "chiaro")
    py = prepare_peers(os.path.abspath(args.peers), os.path.abspath(args.work))
    scenes = ["sphere_100k", "torus_100k"] + ([] if args.quick else ["sphere_1m", "torus_1m"])
    resolutions = ["1024x1024"] + ([] if args.quick else ["1920x1080"])
    print("| scene | resolution | samples | shadows | llvmpipe ms | chiaro ms | llvmpipe / chiaro |")
    print("|---|---|---:|---|---:|---:|---:|")
    for scene in scenes:
        for res in resolutions:
            for msaa in (1, 4):
                path = os.path.join("scenes", scene + ".json")
                lp = llvmpipe_ms(py, args.work, path, res, msaa, args.frames, args.shadows)
                ch = chiaro_ms(chiaro, args.work, path, res, msaa, args.frames, args.shadows)
                sh_label = "maps" if args.shadows else "off"
                print(f"| {scene} | {res} | {msaa} | {sh_label} | {lp:.1f} | {ch:.1f} | {lp / ch:.2f} |", flush=True)


if __name__ == "__main__":
    main()
