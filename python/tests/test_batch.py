"""Batches: render_many on thread pools and a Dask cluster gives the frames
a local renderer gives, byte for byte; each chunk carries its scene (and
meshes) once; a failed job names its scene and the others complete."""

import concurrent.futures as cf
import os

import numpy as np
import pytest

import chiaro
from conftest import lit_scene


def demo(width=96, height=72):
    s = chiaro.Scene.demo()
    s.image.width, s.image.height = width, height
    return s


def local_frames(jobs):
    """Each job rendered alone by a fresh renderer of its changed scene."""
    out = []
    for job in jobs:
        s = job.scene.copy()
        for key, value in job.changes.items():
            chiaro.batch._set(s, key, value)
        out.append(s.render().array)
    return out


def mesh_scene():
    s = lit_scene()
    g = np.linspace(-1, 1, 20)
    x, z = np.meshgrid(g, g)
    v = np.stack([x.ravel(), 0.2 * np.sin(3 * x).ravel(), z.ravel()], axis=1)
    i = np.arange(19)[:, None] * 20 + np.arange(19)[None, :]
    f = np.concatenate([np.stack([i, i + 20, i + 1], -1).reshape(-1, 3), np.stack([i + 1, i + 20, i + 21], -1).reshape(-1, 3)])
    s.add_mesh(v, f, name="wave")
    return s


class Counting(cf.ThreadPoolExecutor):
    """A thread pool that counts the tasks submitted to it."""

    submitted = 0

    def submit(self, *args, **kwargs):
        self.submitted += 1
        return super().submit(*args, **kwargs)


def test_turntable_on_threads_equals_local_renders():
    jobs = chiaro.turntable(demo(), frames=6)
    with Counting(max_workers=2) as pool:
        images = chiaro.render_many(jobs, pool)
    assert pool.submitted == 2  # one chunk per worker, the scene sent with each
    expected = local_frames(jobs)
    assert all(np.array_equal(a.array, b) for a, b in zip(images, expected))
    assert not np.array_equal(expected[0], expected[3])
    # A full turn of 6 frames: frame 3 looks from the opposite side.
    target = np.array(demo().camera.target)
    start, half = np.array(demo().camera.eye) - target, np.array(jobs[3].changes["camera.eye"]) - target
    assert np.allclose(half[[0, 2]], -start[[0, 2]]) and np.isclose(half[1], start[1])


def test_many_scenes_and_meshes_without_executor():
    scenes = [mesh_scene(), demo()]
    images = chiaro.render_many(scenes)
    assert np.array_equal(images[0].array, scenes[0].render().array)
    assert np.array_equal(images[1].array, scenes[1].render().array)


def test_a_failed_job_names_its_scene_and_the_others_complete():
    s = demo()
    jobs = [chiaro.Job(s, {"camera.fov": 30}), chiaro.Job(s, {"camera.fov": -1}), chiaro.Job(s, {"render.shading": "flat"})]
    with cf.ThreadPoolExecutor(2) as pool:
        with pytest.raises(chiaro.BatchError) as e:
            chiaro.render_many(jobs, pool)
    assert str(e.value).startswith("1 of 3 jobs failed; job 1: demo scene: scene demo scene: `camera.fov` must be strictly")
    assert e.value.results[1] is None
    assert np.array_equal(e.value.results[2].array, local_frames(jobs[2:])[0])
    results = chiaro.render_many(jobs, return_exceptions=True)
    assert isinstance(results[1], chiaro.ChiaroError) and isinstance(results[0], chiaro.Image)


def test_workers_write_files(tmp_path):
    jobs = chiaro.turntable(demo(), frames=3, output=str(tmp_path / "spin_%03d.png"))
    with cf.ThreadPoolExecutor(2) as pool:
        paths = chiaro.render_many(jobs, pool, threads=1)
    assert paths == [str(tmp_path / f"spin_{i:03d}.png") for i in range(3)]
    for path, expected in zip(paths, local_frames(jobs)):
        img = chiaro.Image(expected.shape[1], expected.shape[0], expected.reshape(-1))
        assert open(path, "rb").read() == img.png()


def test_process_pool_ships_numpy_meshes():
    s = mesh_scene()
    jobs = chiaro.turntable(s, frames=4)
    import multiprocessing

    # Spawned, not forked: a fork keeps no thread of the parent's thread pool.
    with cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        images = chiaro.render_many(jobs, pool)
    assert all(np.array_equal(a.array, b) for a, b in zip(images, local_frames(jobs)))


def test_dask_local_cluster_is_byte_identical():
    distributed = pytest.importorskip("distributed", reason="dask[distributed] is not installed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None,
                                  processes=True, silence_logs=40) as cluster, distributed.Client(cluster) as client:
        executor = client.get_executor()
        jobs = chiaro.turntable(demo(), frames=8) + chiaro.turntable(mesh_scene(), frames=4)
        images = chiaro.render_many(jobs, executor)
        assert chiaro.batch._workers(executor) == 2
    for a, b in zip(images, local_frames(jobs)):
        assert a.array.tobytes() == b.tobytes()
