"""Writing with the marker (report 4.3.8): text to single strokes, on the sheet, through IK.

Letters come from a Hershey single-stroke font (the ``Hershey-Fonts`` package), so every letter
is a few polylines a pen can follow. The plan places them on the scene's sheet, holds the marker
normal to the sheet (its axis, the tool's y axis, pointing down) and turned with the arm's azimuth
so the wrist stays near its home posture, lifts the pen between strokes, and solves IK along the
path. Everything is checked before anything moves: a letter off the sheet or out of reach raises
an error that names the letter and says by how much.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
from numpy.typing import ArrayLike

from ..arm import check_path
from ..checks import as_array, as_instance, as_number, as_text
from ..errors import InputError, JointLimitError, MeiosisError, UnreachableError
from ..keyword_options import keyword_options
from ..kinematics import check_q, ik_nearest, kinematics_for
from ..model import ArmModel, load_model, model_path
from ..rotations import rotx, rotz

__all__ = [
    "Sheet",
    "Stroke",
    "WritingPlan",
    "PenOptions",
    "text_strokes",
    "plan_writing",
    "plan_drawing",
    "marker_orientation",
]


@dataclasses.dataclass(frozen=True)
class Sheet:
    """The paper: centre of its top surface [m] (base frame) and its size along x and y [m]."""

    centre: np.ndarray
    size: np.ndarray

    @classmethod
    def from_model(cls, scene: ArmModel | None = None) -> Sheet:
        """The sheet of the scene model (body and geom ``sheet``, site ``sheet_centre``)."""
        import mujoco

        scene = scene or load_model(model_path("scene.xml"))
        model = scene.mj_model
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        return cls(centre=data.site("sheet_centre").xpos.copy(), size=2 * model.geom("sheet").size[:2].copy())

    def outside(self, xy) -> np.ndarray:
        """How far points ``xy`` (..., 2) [m] lie outside the sheet [m] (0 on it)."""
        half = self.size / 2
        d = np.abs(np.asarray(xy) - self.centre[:2]) - half
        return np.linalg.norm(np.maximum(d, 0.0), axis=-1)


@dataclasses.dataclass
class Stroke:
    """One pen-down polyline: points (n, 3) [m] of the marker tip, and the letter it belongs to."""

    points: np.ndarray
    letter: int
    char: str


def text_strokes(text: str, height: float = 0.025, font: str = "futural") -> list:
    """Strokes of ``text`` in a Hershey single-stroke font, letter height ``height`` [m].

    Returns a list of ``(points (n, 2) [m], letter index, character)``, the text starting at x = 0
    on the baseline y = 0 and running along +x.
    """
    from HersheyFonts import HersheyFonts

    if not isinstance(text, str) or not text.strip():
        raise InputError(f"text must be a non-empty string, got {text!r:.60}.")
    height = as_number("height", height, "a letter height [m]")
    if not 0.003 <= height <= 0.2:
        raise InputError(f"letter height {height * 1e3:.1f} mm is outside 3 to 200 mm.")
    font = as_text("font", font, "the name of a Hershey font ('futural')")
    hershey = HersheyFonts()
    if font not in hershey.default_font_names:
        raise InputError(f"font must be one of {sorted(hershey.default_font_names)}, got {font!r}.")
    hershey.load_default_font(font)
    hershey.normalize_rendering(1.0)
    strokes, cursor = [], 0.0
    for index, char in enumerate(text):
        lines = [np.array(s, dtype=float) for s in hershey.strokes_for_text(char)]
        width = hershey.get_text_width(char) if hasattr(hershey, "get_text_width") else None
        xs = np.concatenate([s[:, 0] for s in lines]) if lines else np.array([0.0, 0.5])
        if width is None:
            width = xs.max() - min(xs.min(), 0.0) + 0.2
        for s in lines:
            strokes.append(((s + [cursor, 0.0]) * height, index, char))
        cursor += max(width, 0.4)
    if not strokes:
        raise InputError(
            f"text {text!r:.40} has no letter the font {font!r} can draw; write "
            f"letters, digits or punctuation."
        )
    return strokes


def marker_orientation(p) -> np.ndarray:
    """Tool rotation (3, 3) that holds the marker normal to the table, pointing down.

    The marker runs along the tool's y axis; ``Rx(-90 deg)`` turns y to -z (as at the home pose),
    and ``Rz`` turns it with the arm's azimuth ``atan2(-x, y)`` of the point ``p`` [m].
    """
    p = as_array("p", p, (..., 3), "a marker-tip point [m]")
    return rotz(np.arctan2(-p[..., 0], p[..., 1])) @ rotx(-np.pi / 2)


@dataclasses.dataclass
class WritingPlan:
    """A timed joint path that writes the text, and the target strokes it draws.

    Attributes:
        t: sample times [s], shape (n,).
        q: joint angles [rad], shape (n, 6).
        tip: planned marker-tip points [m], shape (n, 3).
        pen_down: True where the tip is on the paper, shape (n,).
        strokes: the target strokes (tip points on the sheet).
    """

    t: np.ndarray
    q: np.ndarray
    tip: np.ndarray
    pen_down: np.ndarray
    strokes: list


@dataclasses.dataclass(frozen=True)
class PenOptions:
    """How the pen moves over the sheet (``plan_writing``, ``plan_drawing``).

    Attributes:
        speed: tip speed along a stroke [m/s].
        lift: how high the pen lifts between strokes [m].
        dt: sample time [s].
        sheet: the paper (default ``Sheet.from_model()``).
        model: the arm (default the kit's).
        q_start: joint angles to start from [rad] (default the model's home keyframe).
        margin: distance to keep from the sheet's edges [m].
        press: how far below the paper the pen-down tip is aimed [m], so the servos' compliance
            presses the nib on the sheet (0: the tip aimed at the surface).
    """

    speed: float = 0.03
    lift: float = 0.01
    dt: float = 0.01
    sheet: Sheet | None = None
    model: ArmModel | None = None
    q_start: ArrayLike | None = None
    margin: float = 0.005
    press: float = 0.0

    def checked_sheet(self) -> Sheet:
        """The sheet, checked (default the model's)."""
        sheet = as_instance("sheet", self.sheet, Sheet, "a Sheet (Sheet.from_model())", allow_none=True)
        return sheet or Sheet.from_model()


def _path(strokes, lift, press, start):
    """Tip waypoints (k, 3), pen flags and owning strokes: down along each stroke (``press``
    [m] below the paper), up ``lift`` [m] between them."""
    points, down, owners = [start], [False], [None]
    for s in strokes:
        up, into = np.array([0.0, 0.0, lift]), np.array([0.0, 0.0, press])
        points += [s.points[0] + up, *(s.points - into), s.points[-1] + up]
        down += [False] + [True] * len(s.points) + [False]
        owners += [s] * (len(s.points) + 2)
    return np.array(points), np.array(down), owners


@keyword_options(PenOptions, "pen")
def plan_writing(text: str, origin=None, height: float = 0.025, *, pen: PenOptions) -> WritingPlan:
    """Plan writing ``text`` on the sheet with the marker tip.

    Args:
        text: the words to write.
        origin: start of the baseline on the sheet (2,) [m], base frame; default centred.
        height: letter height [m].

    Raises:
        MeiosisError: a letter leaves the sheet or the reach of the arm; says which and how far.
    """
    sheet = pen.checked_sheet()
    flat = text_strokes(text, height)
    extent = np.concatenate([p for p, _, _ in flat])
    if origin is None:
        origin = sheet.centre[:2] - (extent.min(0) + extent.max(0)) / 2
    origin = as_array("origin", origin, (2,), "the start of the baseline on the sheet [m]")
    strokes = [
        Stroke(np.column_stack([p + origin, np.full(len(p), sheet.centre[2])]), i, c) for p, i, c in flat
    ]
    return _plan_strokes(strokes, text, sheet, pen)


@keyword_options(PenOptions, "pen")
def plan_drawing(lines, *, pen: PenOptions) -> WritingPlan:
    """Plan drawing polylines on the sheet with the marker tip, as ``plan_writing`` writes letters.

    Args:
        lines: pen-down polylines, each (n, 2) tip points [m] on the sheet (base frame x, y).

    Raises:
        MeiosisError: a line leaves the sheet or the reach of the arm; says which and how far.
    """
    sheet = pen.checked_sheet()
    if isinstance(lines, (str, bytes)) or not hasattr(lines, "__len__") or getattr(lines, "ndim", 1) == 0:
        raise InputError(
            f"lines must be a list of polylines, each (n, 2) tip points [m]; got "
            f"{type(lines).__name__}. Give them as [[[x, y], ...], ...]."
        )
    strokes = []
    for k, line in enumerate(lines):
        xy = as_array(f"line {k + 1}", line, None, "tip points [m] of shape (n, 2), n >= 2")
        if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < 2:
            raise InputError(
                f"line {k + 1} must be finite tip points of shape (n, 2), n >= 2, in "
                f"metres; got shape {xy.shape}. Give each line as [[x, y], ...]."
            )
        strokes.append(Stroke(np.column_stack([xy, np.full(len(xy), sheet.centre[2])]), k, ""))
    if not strokes:
        raise InputError("nothing to draw: give at least one line of (n, 2) points [m].")
    return _plan_strokes(strokes, "the drawing", sheet, pen)


def _plan_strokes(strokes, text, sheet: Sheet, pen: PenOptions) -> WritingPlan:
    """The timed joint path along ``strokes`` (checked on the sheet, in reach, within the servos)."""
    kin, q_start = kinematics_for(pen.model), pen.q_start
    speed = as_number("speed", pen.speed, "a tip speed [m/s]", 0.0, 1.0, above=True)
    lift = as_number("lift", pen.lift, "a pen lift [m]", 0.0, 0.1)
    dt = as_number("dt", pen.dt, "a sample time [s]", 1e-4, 1.0)
    margin = as_number("margin", pen.margin, "a margin to the sheet's edges [m]", 0.0, 0.1)
    press = as_number("press", pen.press, "a press depth below the paper [m]", 0.0, 0.02)
    for s in strokes:
        over = float(
            np.max(
                sheet.outside(s.points[:, :2])
                + np.any(np.abs(s.points[:, :2] - sheet.centre[:2]) > sheet.size / 2 - margin, axis=-1)
                * margin
            )
        )
        if over > 0:
            raise MeiosisError(
                f"{_label(s, text)} leaves the sheet: "
                f"it comes {over * 1e3:.1f} mm too close to or beyond the edge (margin "
                f"{margin * 1e3:.0f} mm). Write smaller or move the origin."
            )
    q0 = kin.model.home if q_start is None else check_q(q_start, "q_start", limits=kin.limits)
    if q0.shape != (6,):
        raise InputError(f"q_start must be one configuration, shape (6,); got {q0.shape}.")
    start_tip = _tip(kin, q0)
    waypoints, flags, owners = _path(strokes, lift, press, start_tip)
    tips, down, owner = _resample(waypoints, flags, owners, speed * dt)
    q, previous = np.empty((len(tips), 6)), q0
    for k, tip in enumerate(tips):
        R = marker_orientation(tip)
        p = tip - R @ kin.model.marker_tip
        try:
            previous = q[k] = ik_nearest(p, R, previous, model=kin.model)
        except (UnreachableError, JointLimitError) as exc:
            s = owner[k]
            if s is None:
                name = f"the move to the first stroke of {text!r} cannot be made"
            elif s.char:
                name = f"letter {s.char!r} (number {s.letter + 1}) of {text!r} cannot be written"
            else:
                name = f"{_label(s, text)} cannot be drawn"
            raise type(exc)(f"{name} at ({tip[0] * 1e3:.0f}, {tip[1] * 1e3:.0f}) mm: {exc}") from None
    t = np.arange(len(tips)) * dt
    check_path(t, q, kin.limits, kin.model.joint_speed_limit)
    return WritingPlan(t=t, q=q, tip=tips, pen_down=down, strokes=strokes)


def _label(stroke, text) -> str:
    """How an error names a stroke: ``letter 'M' (number 3 of 'MEIOSIS')`` or ``line 2 of the drawing``."""
    if not stroke.char:
        return f"line {stroke.letter + 1} of the drawing"
    return f"letter {stroke.char!r} (number {stroke.letter + 1} of {text!r})"


def _tip(kin, q):
    p, R = kin.fk(q)
    return p + R @ kin.model.marker_tip


def _resample(points, down, owners, step):
    """Points every ``step`` [m] along the polyline; a sample is pen-down if its segment is, and
    belongs to the stroke of the segment's end (None before the first stroke)."""
    out, flags, whose = [points[0]], [down[0]], [owners[0]]
    for k, (a, b) in enumerate(itertools.pairwise(points)):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        for s in np.arange(1, n + 1) / n:
            out.append(a + (b - a) * s)
            flags.append(bool(down[k] and down[k + 1]))
            whose.append(owners[k + 1])
    return np.array(out), np.array(flags), whose
