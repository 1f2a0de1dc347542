"""``meiosis-lab demo`` (``make demo``): write a word in simulation, headless.

Plans the text on the scene's sheet, writes it in MuJoCo with the marker in the gripper, and saves
a PNG of the ink against the target letters and a self-contained HTML animation of the arm.
"""

from __future__ import annotations

import pathlib

import numpy as np

__all__ = ["add_arguments", "run", "write_demo"]


def add_arguments(parser) -> None:
    parser.add_argument("--text", default="MEIOSIS", help="the word to write (default MEIOSIS)")
    parser.add_argument("--height", type=float, default=25.0, help="letter height [mm] (default 25)")
    parser.add_argument("--out", default="out/demo", help="folder for ink.png and writing.html")
    parser.add_argument("--no-html", action="store_true", help="skip the meshcat animation")


def run(args) -> int:
    result, paths = write_demo(args.text, args.height * 1e-3, pathlib.Path(args.out), html=not args.no_html)
    print(result.summary())
    for path in paths:
        print(f"wrote {path}")
    return 0


def write_demo(text: str, height: float, out: pathlib.Path, html: bool = True):
    """Write ``text`` in simulation; returns the ``WritingResult`` and the files written."""
    import matplotlib

    matplotlib.use("Agg")
    from .marker.write_sim import plot_ink, simulate_writing
    from .marker.writing import plan_writing
    from .sim import SimArm

    out.mkdir(parents=True, exist_ok=True)
    plan = plan_writing(text, height=height, press=0.002)
    sim = SimArm(compensation="feedforward", settle=0.2)
    result = simulate_writing(plan, sim)
    ax = plot_ink(result)
    ax.legend(loc="upper right", fontsize=7, markerscale=6)
    png = out / "ink.png"
    ax.figure.savefig(png, dpi=150, bbox_inches="tight")
    paths = [png]
    if html:
        paths.append(_animation(sim, result, out / "writing.html"))
    return result, paths


def _animation(sim, result, path):
    from .viz import Viewer

    viewer = Viewer(sim.arm)
    try:
        step = 25  # every 50 ms of the 2 ms simulation
        viewer.animate(result.q[::step], result.t[::step] - result.t[0], fps=20)
        gaps = np.flatnonzero(np.diff(result.ink_times) > 0.01)  # pen lifts split the strokes
        for stroke in np.split(result.ink, gaps + 1):
            if len(stroke) > 1:
                viewer.ink(stroke + [0, 0, 3e-4])
        return viewer.export_html(path)
    finally:
        viewer.close()
