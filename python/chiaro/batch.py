"""Many frames at once: `render_many(jobs, executor)` on any
`concurrent.futures.Executor` (threads, processes, or a Dask cluster's
`client.get_executor()`).

The jobs of one scene are cut into as many chunks as the executor has
workers; each chunk carries the scene, and so its meshes, once, and renders
its frames with one `Renderer` (geometry built once, only the changes of
each frame redone). A failed job does not stop the others."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

from ._chiaro import ChiaroError
from ._image import Image
from ._scene import Renderer, Scene

__all__ = ["BatchError", "Job", "render_many", "turntable"]


@dataclass
class Job:
    """One frame: `scene` with `changes` made to it (dotted keys of the scene
    format, as `chiaro render --set`: {"camera.eye": [1, 2, 3],
    "lights.0.intensity": [1, 0, 0], "render.shading": "flat"}), written to
    `output` by the worker when given (then the result is the path), else
    returned as an `Image`. `name` names it in errors (default: the scene's)."""

    scene: Scene
    changes: dict = field(default_factory=dict)
    output: str | None = None
    name: str | None = None


class BatchError(ChiaroError):
    """Some jobs failed. `.errors` maps a job's index to its one-line message,
    `.results` holds every result in job order (None where it failed)."""

    def __init__(self, errors: dict, results: list):
        first = min(errors)
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        super().__init__(f"{len(errors)} of {len(results)} jobs failed; job {first}: {errors[first]}{more}")
        self.errors = errors
        self.results = results


def turntable(scene: Scene, frames: int = 72, axis: str = "y", degrees: float = 360.0, output=None) -> list:
    """The jobs of a camera orbit: the eye turned about the target, round
    `axis` ("x", "y" or "z"), `degrees` in all over `frames` frames (the last
    one short of a full turn). `output` is a pattern like "spin_%03d.png"."""
    if frames < 1:
        raise ValueError("a turntable needs at least one frame")
    k = "xyz".index(axis)
    eye, target = scene.camera.eye, scene.camera.target
    offset = [e - t for e, t in zip(eye, target)]
    jobs = []
    for i in range(frames):
        a = math.radians(degrees * i / frames)
        c, s = math.cos(a), math.sin(a)
        # Rotation about the axis k: the two other components turn by a.
        p, q = [(1, 2), (2, 0), (0, 1)][k]
        moved = list(offset)
        moved[p] = c * offset[p] - s * offset[q]
        moved[q] = s * offset[p] + c * offset[q]
        new_eye = [t + m for t, m in zip(target, moved)]
        jobs.append(Job(scene, {"camera.eye": new_eye}, output % i if output else None, f"{scene._origin} frame {i}"))
    return jobs


def render_many(jobs, executor=None, chunks=None, return_exceptions=False, threads=None) -> list:
    """Renders `jobs` (`Job`s or `Scene`s) and returns their results in
    order: `Image`s, or the paths the workers wrote. `executor` is any
    `concurrent.futures.Executor` (None: here, one job after another).
    `chunks` per scene defaults to the executor's worker count; `threads`
    bounds each worker's engine threads (default: every core of its
    machine, so one worker per machine uses them all). A failed job
    raises `BatchError` once all are done, naming its scene; with
    `return_exceptions=True` its place holds the `ChiaroError` instead."""
    jobs = [j if isinstance(j, Job) else Job(j) for j in jobs]
    groups: dict[int, list[int]] = {}
    for i, job in enumerate(jobs):
        groups.setdefault(id(job.scene), []).append(i)
    n = chunks or _workers(executor)
    tasks = []
    for indices in groups.values():
        scene = jobs[indices[0]].scene
        size = math.ceil(len(indices) / min(n, len(indices)))
        for start in range(0, len(indices), size):
            part = [(i, jobs[i].changes, jobs[i].output, jobs[i].name) for i in indices[start:start + size]]
            tasks.append((scene, part, threads))
    if executor is None:
        outcomes = [_render_chunk(*task) for task in tasks]
    else:
        futures = [executor.submit(_render_chunk, *task) for task in tasks]
        outcomes = [f.result() for f in futures]
    results: list = [None] * len(jobs)
    errors = {}
    for outcome in outcomes:
        for i, ok, value in outcome:
            if ok:
                results[i] = value
            else:
                errors[i] = value
                results[i] = ChiaroError(value) if return_exceptions else None
    if errors and not return_exceptions:
        raise BatchError(errors, results)
    return results


def _workers(executor) -> int:
    """How many jobs the executor runs at once."""
    if executor is None:
        return 1
    client = getattr(executor, "_client", None)  # distributed's ClientExecutor
    if client is not None:
        return max(1, sum(client.nthreads().values()))
    return getattr(executor, "_max_workers", None) or os.cpu_count() or 1


def _render_chunk(scene: Scene, part: list, threads=None) -> list:
    """Renders the jobs of one chunk with one renderer: (index, ok, Image,
    path or message) for each; runs on a worker."""
    out = []
    try:
        renderer = Renderer(scene, threads=threads)
    except Exception as e:
        return [(i, False, f"{name or scene._origin}: {e}") for i, _, _, name in part]
    base = scene.copy()
    for i, changes, output, name in part:
        try:
            renderer.scene._doc.clear()
            renderer.scene._doc.update(base.to_dict())
            for key, value in changes.items():
                _set(renderer.scene, key, value)
            renderer.scene._version += 1
            image = renderer.render_image()
            if output is not None:
                image.save(output)
                out.append((i, True, output))
            else:
                out.append((i, True, image))
        except Exception as e:
            out.append((i, False, f"{name or scene._origin}: {e}"))
    return out


def _set(scene: Scene, key: str, value) -> None:
    """Sets a dotted key of the scene format: "camera.eye", "lights.0.intensity", "materials.red.ks"."""
    parts = key.split(".")
    container = scene._doc
    for p in parts[:-1]:
        container = container[int(p)] if isinstance(container, list) else container[p]
    last = parts[-1]
    if isinstance(container, list):
        scene._edit(container, int(last), value)
    elif isinstance(container, dict):
        scene._edit(container, last, value)
    else:
        raise ChiaroError(f"`{key}`: {'.'.join(parts[:-1])} is not a table")
