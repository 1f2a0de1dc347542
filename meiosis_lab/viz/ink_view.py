"""The marker's ink in the viewer: strokes drawn at once, or laid down as an animation plays.

A mixin of ``viewer.Viewer``. A stroke is a meshcat line just above the paper. During an
animation the ink appears where and when the nib lays it down: the ink points are cut at the
animation's frames, each frame's piece is its own line (sharing its first point with the piece
before, so the stroke stays whole), hidden until that frame by a ``visible`` track of the
animation (three.js holds a boolean track's last key, and meshcat clamps the animation at its
end, so the ink stays once it is laid).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..kinematics import check_q, fk
from . import inputs

if TYPE_CHECKING:
    import mujoco

    from ..model import ArmModel

__all__ = ["INK", "INK_LIFT", "InkDrawing", "pieces"]

INK = 0x1A2A80  # dry-erase blue
INK_LIFT = 3e-4  # [m] ink drawn this far above the paper, so it is not hidden in it
LIFT_GAPS = 3.0  # a pause of more than this many of the ink's usual time steps lifts the pen


_points = inputs.points  # finite points (n, 3) [m], or InputError naming them


def pieces(
    points: ArrayLike, times: ArrayLike | None, fps: float, gap: float | None = None
) -> list[tuple[int, np.ndarray]]:
    """Cut timed ink into the pieces each animation frame lays down.

    Args:
        points: ink points [m], shape (n, 3), in the order they were laid.
        times: when each was laid [s], shape (n,), not decreasing, on the animation's clock
            (None is refused: timed ink needs its times).
        fps: the animation's frame rate [1/s].
        gap: a pause longer than this [s] lifts the pen: a new stroke starts (default
            ``LIFT_GAPS`` times the median time step of the ink).

    Returns:
        ``[(frame, piece), ...]``: ``piece`` (k >= 2, 3) [m] is the ink laid up to ``frame``
        since the previous piece of its stroke (which it continues from its last point).
    """
    xyz = _points(points, "the ink")
    t = np.asarray(times, dtype=float)
    if t.shape != (len(xyz),) or not np.isfinite(t).all() or np.any(np.diff(t) < 0):
        raise InputError(
            f"ink times must be finite, not decreasing, shape ({len(xyz)},) in seconds; got shape {t.shape}."
        )
    frames = np.round(t * fps).astype(int)
    if gap is None:
        gap = LIFT_GAPS * np.median(np.diff(t)) if len(t) > 1 else 0.0
    out = []
    for stroke in np.split(np.arange(len(xyz)), np.flatnonzero(np.diff(t) > gap) + 1):
        if len(stroke) < 2:
            continue
        ends = np.flatnonzero(np.diff(frames[stroke])) + 1  # first sample of each new frame
        start = 0
        for stop in [*ends, len(stroke)]:
            piece = stroke[max(start - 1, 0) : stop]
            if len(piece) >= 2:
                out.append((int(frames[stroke[stop - 1]]), xyz[piece]))
            start = stop
    return out


class InkDrawing:
    """The ink half of the viewer (see the module docstring); ``Viewer`` supplies the state it
    uses, declared here."""

    model: ArmModel  # the drawn arm
    vis: Any  # the meshcat ``Visualizer``
    _data: mujoco.MjData  # the MuJoCo state the drawing poses
    _ink: int  # strokes drawn so far (each stroke's path is numbered)

    if TYPE_CHECKING:

        def _node(self, path: str) -> Any:
            """The meshcat node at ``path`` (``Viewer._node``)."""

    def ink(self, points: ArrayLike, color: int = INK) -> str:
        """Add one stroke of the marker's ink through ``points`` (n, 3) [m]; returns its path."""
        import meshcat.geometry as mg

        color, xyz = inputs.color("color", color), _points(points, "an ink stroke")
        path = f"ink/stroke{self._ink}"
        self._ink += 1
        self._node(path).set_object(
            mg.Line(mg.PointsGeometry(xyz.T.astype(np.float32)), mg.LineBasicMaterial(color=color))
        )
        return path

    def ink_from(
        self, q: ArrayLike, surface: float | None = None, touch: float = 0.001, color: int = INK
    ) -> list[str]:
        """Draw the ink a held marker leaves along a trajectory.

        The marker's tip follows ``fk(q, tool="marker_tip")``; wherever it is within ``touch``
        [m] of the writing surface ``z = surface`` [m] it inks, and each run of touching samples
        is one stroke.

        Args:
            q: joint angles [rad], shape (n, 6).
            surface: height of the paper [m] (default: the top of the model's ``sheet`` geom,
                else the table, z = 0).
            touch: how close above the surface the tip inks [m].

        Returns:
            the meshcat paths of the strokes drawn.
        """
        surface, touch, color = inputs.ink_args(surface, touch, color)
        q = check_q(q)
        if q.ndim != 2:
            raise InputError(f"a trajectory has shape (n, 6) in radians, got {q.shape}.")
        z0 = self.surface() if surface is None else float(surface)
        tips = fk(q, tool="marker_tip", model=self.model)[0]
        down = tips[:, 2] <= z0 + touch
        edges = np.flatnonzero(np.diff(np.r_[0, down.astype(int), 0]))
        strokes = []
        for start, stop in zip(edges[::2], edges[1::2]):
            if stop - start >= 2:
                ink = np.c_[tips[start:stop, :2], np.full(stop - start, z0 + INK_LIFT)]
                strokes.append(self.ink(ink, color))
        return strokes

    def surface(self) -> float:
        """Height [m] of the writing surface: the top of the ``sheet`` geom, or z = 0."""
        import mujoco

        mj = self.model.mj_model
        g = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_GEOM, "sheet")
        if g < 0:
            return 0.0
        mujoco.mj_kinematics(mj, self._data)
        return float(self._data.geom_xpos[g][2] + mj.geom_size[g][2])

    def _animate_ink(
        self, anim: Any, points: ArrayLike, times: ArrayLike | None, fps: float, end: int, color: int = INK
    ) -> int:
        """Draw timed ink hidden, each piece shown from the frame it is laid to the animation's
        last frame ``end`` (module docstring); returns the number of pieces."""
        laid = pieces(points, times, fps)
        for frame, piece in laid:
            path = self.ink(piece + [0.0, 0.0, INK_LIFT], color)
            if frame > 0:
                self._node(path).set_property("visible", False)
                with anim.at_frame(self.vis, 0) as start:
                    start[path].set_property("visible", "boolean", False)
            for k in {frame, max(frame, end)}:  # every track lasts as long as the arm's
                with anim.at_frame(self.vis, k) as laid_now:
                    laid_now[path].set_property("visible", "boolean", True)
        return len(laid)
