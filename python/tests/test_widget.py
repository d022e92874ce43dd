"""chiaro.Viewer, the notebook widget, without a browser: the messages its
page sends (drags, the wheel, sliders, rest) change the renderer and the
frame as they should; bad messages change nothing. (That the page sends
them is checked in a browser, crates/chiaro-view/browser-tests.)"""

import math

import numpy as np
import pytest

import chiaro

pytest.importorskip("anywidget")
from chiaro.widget import ORBIT_PER_PIXEL, Viewer  # noqa: E402


def png_size(data: bytes):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def viewer():
    scene = chiaro.Scene.demo()
    return Viewer(scene, width=160, height=90)


def send(v, **message):
    v._message(v, message, [])


def azimuth(c):
    return math.atan2(c.eye[0] - c.target[0], c.eye[2] - c.target[2])


def test_it_shows_the_still_and_drafts_while_moving():
    v = viewer()
    assert v.still and png_size(v.frame) == (160, 90)
    still = v.frame
    assert still == v.renderer.render(width=160, height=90).png()
    send(v, type="orbit", dx=25, dy=0)
    assert not v.still and png_size(v.frame) == (80, 45)
    send(v, type="rest")
    assert v.still and png_size(v.frame) == (160, 90) and v.frame != still


def test_a_drag_orbits_about_the_target_and_keeps_the_distance():
    v = viewer()
    c0 = v.renderer.scene.camera.to_dict()
    assert c0["fit"] is False  # the fitted camera made explicit
    before = v.renderer.scene.camera
    a0, d0 = azimuth(before), np.linalg.norm(np.subtract(before.eye, before.target))
    send(v, type="orbit", dx=100, dy=0)
    after = v.renderer.scene.camera
    assert math.isclose(azimuth(after) - a0, -100 * ORBIT_PER_PIXEL, abs_tol=1e-4)
    assert math.isclose(np.linalg.norm(np.subtract(after.eye, after.target)), d0, rel_tol=1e-5)
    assert after.target == before.target


def test_the_wheel_and_shift_drag_zoom_and_pan():
    v = viewer()
    c = v.renderer.scene.camera
    d0 = np.linalg.norm(np.subtract(c.eye, c.target))
    send(v, type="zoom", steps=2)
    c = v.renderer.scene.camera
    assert math.isclose(np.linalg.norm(np.subtract(c.eye, c.target)), d0 * 0.81, rel_tol=1e-5)
    t0 = np.array(c.target)
    send(v, type="pan", dx=10, dy=0)
    c = v.renderer.scene.camera
    moved = np.array(c.target) - t0
    assert np.linalg.norm(moved) > 0 and math.isclose(np.linalg.norm(np.subtract(c.eye, c.target)), d0 * 0.81, rel_tol=1e-5)


def test_the_sliders_change_eq7_s_coefficients_lights_and_shading():
    v = viewer()
    name = next(iter(v.controls["materials"]))
    send(v, type="material", name=name, key="ks", value=0.9)
    assert v.renderer.scene.materials[name].ks == pytest.approx(0.9)
    send(v, type="light", index=1, value=0.25)
    assert max(v.renderer.scene.lights[1].intensity) == pytest.approx(0.25)
    send(v, type="shading", value="flat")
    assert v.renderer.scene.render.shading == "flat"
    send(v, type="rest")
    flat = v.renderer.render(width=160, height=90)
    assert v.frame == flat.png()


def test_malformed_and_refused_messages_change_nothing():
    v = viewer()
    frame, camera = v.frame, v.renderer.scene.camera.to_dict()
    for message in ({}, {"type": "orbit"}, {"type": "orbit", "dx": "x", "dy": 1}, {"type": "material", "name": "nope", "key": "ks", "value": 1},
                    {"type": "material", "name": next(iter(v.controls["materials"])), "key": "ks", "value": -5},
                    {"type": "light", "index": 99, "value": 1}, {"type": "shading", "value": "wobbly"}, {"type": "launch"}):
        send(v, **message)
    assert v.frame == frame and v.renderer.scene.camera.to_dict() == camera
    v._message(v, "not a dict", [])
    assert v.frame == frame
