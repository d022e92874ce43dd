"""Benchmark (not a test): 200 turntable frames of the demo scene rendered
with chiaro.render_many on a Dask LocalCluster of 1 and of 2 workers (one
thread each, on loopback; each worker's engine on one thread too, so
workers are the only parallelism), and the speed-up.

    python python/bench/dask_turntable.py [--frames 200] [--width 480 --height 270]
"""

import argparse
import time

import distributed

import chiaro


def run(workers: int, jobs) -> float:
    with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, host="127.0.0.1",
                                  dashboard_address=None, silence_logs=40) as cluster:
        with distributed.Client(cluster) as client:
            executor = client.get_executor()
            chiaro.render_many(jobs[:workers], executor, threads=1)  # workers started and warm
            start = time.perf_counter()
            images = chiaro.render_many(jobs, executor, threads=1)
            seconds = time.perf_counter() - start
    assert len(images) == len(jobs)
    return seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=200)
    parser.add_argument("--width", type=int, default=480)
    parser.add_argument("--height", type=int, default=270)
    args = parser.parse_args()
    scene = chiaro.Scene.demo()
    scene.image.width, scene.image.height = args.width, args.height
    jobs = chiaro.turntable(scene, frames=args.frames)
    one = run(1, jobs)
    two = run(2, jobs)
    print(f"{args.frames} frames {args.width}x{args.height}: 1 worker {one:.2f} s "
          f"({1000 * one / args.frames:.1f} ms/frame), 2 workers {two:.2f} s "
          f"({1000 * two / args.frames:.1f} ms/frame), speed-up {one / two:.2f}x")


if __name__ == "__main__":
    main()
