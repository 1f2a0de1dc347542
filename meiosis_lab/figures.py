"""The labelled drawing of the arm, generated from its model: ``python -m meiosis_lab.figures``.

The drawing shows the arm from the side at its home pose (the marker pointing down at the
table): joints 1-6 with their axes, every link with its length, the tool frame (approach axis y,
jaws axis x) and what the pose vector's six numbers mean. Every number and position comes from
the compiled model (``ArmModel.lengths``, ``fk_frames`` at ``ArmModel.home``), so an edited MJCF
gives an edited drawing. It writes ``notebooks/img/arm_labelled.png`` (labs embed it as
``![...](img/arm_labelled.png)``; the guide shows it too).
"""

from __future__ import annotations

import argparse
import pathlib

import numpy as np

from .kinematics import fk_frames
from .model import ArmModel, load_model

__all__ = ["arm_labelled", "link_labels", "main"]

_BLUE, _RED, _GREEN, _GREY = "#1f5fa8", "#c0392b", "#1e8449", "#555555"


def link_labels(model: ArmModel | None = None) -> dict:
    """The text of each link's label, ``{"l2": "l2 = 250.0 mm", ...}``, from the model's lengths [m]."""
    model = model or load_model()
    return {name: f"{name} = {value * 1e3:.1f} mm" for name, value in model.lengths.items()}


def _side(points) -> np.ndarray:
    """Base-frame points (..., 3) [m] to the side view: reach along y and height z [mm]."""
    points = np.asarray(points) * 1e3
    return np.stack([points[..., 1], points[..., 2]], axis=-1)


def _joint(ax, xy, number, text, where, about_x):
    """Joint ``number`` at ``xy`` [mm]: a dot in a ring if its axis is x (out of the page), else its
    number in a ring; ``text`` written at ``where`` [mm] with a leader line."""
    from matplotlib.patches import Circle

    ax.add_patch(Circle(xy, 9, facecolor="white", edgecolor=_RED, lw=2.5, zorder=5))
    if about_x:
        ax.plot(*xy, "o", color=_RED, ms=4, zorder=6)
    else:
        ax.text(
            *xy, f"{number}", color=_RED, fontsize=8, ha="center", va="center", zorder=7, fontweight="bold"
        )
    ax.annotate(
        f"joint {number}: {text}",
        xy,
        xytext=where,
        fontsize=10,
        color=_RED,
        va="center",
        arrowprops=dict(arrowstyle="-", color=_RED, lw=0.8, shrinkA=2, shrinkB=12),
        zorder=8,
    )


def _length(ax, a, b, label, side):
    """A link's length label beside the segment a -> b [mm], ``side`` mm to its left (negative: right)."""
    a, b = np.asarray(a), np.asarray(b)
    direction = (b - a) / max(np.linalg.norm(b - a), 1e-9)
    normal = np.array([-direction[1], direction[0]])
    middle = (a + b) / 2 + normal * side
    ax.text(
        *middle,
        label,
        color=_BLUE,
        fontsize=10,
        ha="center",
        va="center",
        bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85),
        zorder=9,
    )


def arm_labelled(path=None, model: ArmModel | None = None, dpi: int = 100):
    """Draw the labelled arm; save it to ``path`` (PNG) if given. Returns the figure.

    Args:
        path: where to write the PNG (folders are made), or None.
        model: the arm (default: the kit's model); its lengths and home pose are drawn.
        dpi: resolution of the PNG [dots per inch].
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    model = model or load_model()
    labels = link_labels(model)
    r, T = fk_frames(model.home, model=model)
    points = _side(np.vstack([np.zeros(3), r]))  # base, r1 .. r6 [mm]
    fig, (ax, info) = plt.subplots(1, 2, figsize=(14, 6.6), gridspec_kw=dict(width_ratios=[1.9, 1]))
    top = points[:, 1].max()
    ax.add_patch(plt.Rectangle((-330, -30), 1080, 30, color="#d9c7a3", zorder=0))
    ax.text(600, -16, "table", fontsize=10, color="#6b5a3a", va="center")
    ax.plot(points[:, 0], points[:, 1], "-", color=_GREY, lw=10, solid_capstyle="round", zorder=2)
    ax.plot(points[:, 0], points[:, 1], "-", color="#bfc9d6", lw=7, solid_capstyle="round", zorder=3)
    ax.plot([0, 0], [-25, top + 80], ":", color=_RED, lw=1.5, zorder=1)  # joint 1's axis, z
    for k, (name, side) in enumerate(zip(["lb", "l1", "l2", "l3", "l4", "l5"], [70, 70, -55, 50, 70, -62])):
        _length(ax, points[k], points[k + 1], labels[name], side)
    _joint(ax, (0.0, 14.0), 1, "turns the whole arm\nabout the vertical z axis (dotted)", (-320, 75), False)
    _joint(ax, points[2], 2, "the shoulder;\nits axis x points out of the page", (-320, 250), True)
    _joint(ax, points[3], 3, "the elbow; axis x", (-60, top + 85), True)
    _joint(ax, points[4], 4, "twists the forearm\nabout its own length", (330, top + 40), False)
    _joint(ax, points[5], 5, "bends the wrist; axis x", (440, points[5][1] + 55), True)
    _joint(
        ax,
        (points[5] + points[6]) / 2,
        6,
        "twists the gripper\nabout its y axis",
        (440, points[6][1] - 10),
        False,
    )
    tool, R = points[6], T[5]
    approach = np.array([R[1, 1], R[2, 1]])  # the tool's y axis in the side view
    tip = tool + approach * 75
    ax.annotate("", xy=tip, xytext=tool, arrowprops=dict(arrowstyle="-|>", color=_GREEN, lw=3), zorder=10)
    ax.text(
        tip[0] - 12,
        tip[1] + 4,
        "y: the approach axis\n(the gripper points along it)",
        color=_GREEN,
        fontsize=10,
        va="center",
        ha="right",
    )
    ax.plot(*tool, "o", color=_GREEN, ms=15, mfc="white", mew=2.5, zorder=11)
    ax.plot(*tool, "o", color=_GREEN, ms=5, zorder=12)
    ax.annotate(
        "tool point (between the jaws)\nx: the jaws' axis, out of the page",
        tool,
        xytext=(440, points[6][1] - 80),
        color=_GREEN,
        fontsize=10,
        va="center",
        arrowprops=dict(arrowstyle="-", color=_GREEN, lw=0.8, shrinkB=10),
    )
    origin = np.array([-310.0, 470.0])
    for vector, name in [((80, 0), "y"), ((0, 80), "z")]:
        ax.annotate(
            "", xy=origin + vector, xytext=origin, arrowprops=dict(arrowstyle="-|>", color="black", lw=1.5)
        )
        ax.text(*(origin + vector + 6), name, fontsize=11)
    ax.plot(*origin, "o", color="black", ms=10, mfc="white")
    ax.plot(*origin, "o", color="black", ms=3)
    ax.text(
        origin[0],
        origin[1] - 22,
        "base frame (x out of the page);\nthe base is on the table under joint 1",
        fontsize=9,
        va="top",
    )
    ax.set_xlim(-340, 760)
    ax.set_ylim(-40, top + 150)
    ax.set_aspect("equal")
    ax.set_xlabel("reach along y [mm]")
    ax.set_ylabel("height z above the table [mm]")
    ax.set_title("MEIOSIS seen from the side, at its home pose (the marker pointing down)", fontsize=13)
    ax.grid(alpha=0.25)
    _pose_panel(info, model, r[5], T[5])
    fig.subplots_adjust(left=0.06, right=0.99, top=0.93, bottom=0.08, wspace=0.05)
    if path is not None:
        path = pathlib.Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=dpi)
    return fig


def _pose_panel(ax, model, p, R):
    """Text: the pose vector's six numbers, the home pose's values, and the numbering."""
    from .pose import pose_to_vector

    ax.axis("off")
    v = pose_to_vector(p, R)
    limits = np.degrees(model.limits)
    rows = [
        ("The pose vector  [x, y, z, roll, pitch, yaw]", 13, "black"),
        ("x, y, z: where the tool point is, in mm,", 10.5, _BLUE),
        ("    measured from the base", 10.5, _BLUE),
        ("roll, pitch, yaw: which way the tool points,", 10.5, _GREEN),
        ("    in degrees: R = Rz(yaw) Ry(pitch) Rx(roll)", 10.5, _GREEN),
        ("At home, as drawn:", 11, "black"),
        ("    [" + ", ".join(f"{value:.1f}" for value in v) + "]", 11, "black"),
        ("roll = -90: the approach axis y points down", 10.5, _GREEN),
        ("Numbering used in the course", 13, "black"),
        ("joints 1 to 6 in words;  q[0] .. q[5] in Python", 10.5, _RED),
        ("T[row, col] counts from 0 (numpy)", 10.5, _RED),
        ("Joint limits (degrees)", 13, "black"),
    ]
    rows += [
        (f"    joint {k + 1}:  {lo:7.1f}  to  {hi:6.1f}", 10.5, _RED) for k, (lo, hi) in enumerate(limits)
    ]
    y = 1.0
    for text, size, colour in rows:
        heading = size >= 13
        y -= 0.03 if heading and y < 1.0 else 0.0
        ax.text(
            0.0,
            y,
            text,
            fontsize=size,
            color=colour,
            va="top",
            transform=ax.transAxes,
            family="monospace" if text.startswith(("    joint", "    [")) else None,
        )
        y -= 0.047


def main(argv=None) -> int:
    """Write the labelled drawing (default ``notebooks/img/arm_labelled.png`` of the repository)."""
    parser = argparse.ArgumentParser(
        prog="python -m meiosis_lab.figures", description=__doc__.splitlines()[0]
    )
    default = pathlib.Path(__file__).resolve().parents[1] / "notebooks" / "img" / "arm_labelled.png"
    parser.add_argument("--out", default=str(default), help="the PNG to write")
    parser.add_argument("--model", default=None, help="an MJCF file of the arm (default: the kit's)")
    args = parser.parse_args(argv)
    model = load_model(args.model) if args.model else None
    arm_labelled(args.out, model=model)
    print("wrote", args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
