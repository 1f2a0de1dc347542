"""Ink that appears as the nib lays it: the pieces per frame, and on screen during an animation."""

import itertools
import os

import numpy as np
import pytest

pytest.importorskip("meshcat")

import meiosis_lab as ml
from meiosis_lab.errors import InputError
from meiosis_lab.viz.ink_view import pieces


@pytest.mark.parametrize("seed", range(4))
def test_pieces_rebuild_each_stroke_in_frame_order(seed):
    rng = np.random.default_rng(seed)
    n, fps = int(rng.integers(50, 300)), float(rng.uniform(5, 40))
    dt = rng.uniform(0.001, 0.02, n)
    lifts = rng.choice(n, 3, replace=False)
    dt[lifts] += 1.0  # three pen lifts
    t = np.cumsum(dt)
    xyz = rng.normal(size=(n, 3))
    out = pieces(xyz, t, fps, gap=0.5)
    frames = [f for f, _ in out]
    assert frames == sorted(frames)
    # joined, the pieces give back every point of each stroke, each piece continuing the last
    rebuilt = np.concatenate(
        [out[0][1]]
        + [p[1:] if np.array_equal(p[0], q[-1]) else p for (_, q), (_, p) in itertools.pairwise(out)]
    )
    strokes = [s for s in np.split(np.arange(n), np.flatnonzero(np.diff(t) > 0.5) + 1) if len(s) >= 2]
    assert np.array_equal(rebuilt, xyz[np.concatenate(strokes)])
    for frame, piece in out:  # each piece is laid by its frame
        last = np.flatnonzero((xyz == piece[-1]).all(axis=1))[0]
        assert frame == round(t[last] * fps)


def test_pieces_refuse_bad_input():
    with pytest.raises(InputError, match=r"\(n, 3\)"):
        pieces(np.zeros((4, 2)), np.arange(4.0), 10)
    with pytest.raises(InputError, match="not decreasing"):
        pieces(np.zeros((3, 3)), [0.0, 2.0, 1.0], 10)


@pytest.mark.skipif(not os.path.exists("/usr/bin/chromium"), reason="chromium is not installed")
def test_the_ink_appears_as_the_animation_lays_it(tmp_path):
    from meiosis_lab.model import load_model, model_path
    from meiosis_lab.viz import Viewer
    from tests.test_viz_camera import Browser
    from tests.test_viz_viewer import marker_trajectory

    with Viewer(load_model(model_path("scene.xml"))) as viewer:
        z0 = viewer.surface()
        q = marker_trajectory(viewer.model, np.r_[np.full(30, z0), np.full(10, z0 + 0.03), np.full(30, z0)])
        t = np.arange(len(q)) / 10.0  # [s]
        tips = ml.fk(q, tool="marker_tip")[0]
        down = tips[:, 2] <= z0 + 1e-3
        viewer.delete("ink")
        for b in viewer._moving:  # the ink alone on the white sheet: the arm and marker hidden
            viewer.vis[viewer._paths[b]].set_property("visible", False)
        viewer.vis["meiosis/tool_frame"].set_property("visible", False)
        b = Browser(viewer.url, tmp_path)
        try:
            empty = b.shot("no_ink")
            viewer.animate(q, t, fps=10, ink=tips[down], ink_times=t[down])
            b.shot("sent")  # every message drawn, the animation loaded, before seeking in it
            b.page.wait_for_function("() => viewer.animator.actions.length > 0")
            inked = {}
            for s in (0.0, 1.55, 3.55, t[-1] - 0.05):  # between frames
                b.page.evaluate(f"() => {{ viewer.animator.pause(); viewer.animator.seek({s}); }}")
                img = b.shot(f"ink_{s:.2f}")
                inked[s] = int((np.abs(img - empty).sum(axis=-1) > 40).sum())
        finally:
            b.close()
    counts = list(inked.values())
    print("ink pixels over time:", inked)
    assert counts[0] < 0.25 * counts[-1]  # hardly any ink before the arm writes (a few pixels of noise)
    assert counts[0] <= counts[1] <= counts[2] <= counts[-1]  # it grows as the nib lays it
    assert counts[1] < 0.7 * counts[-1] and counts[-1] > 40
