"""The kit's callables that would answer an assignment for the student, and how the box hides them.

``FORBIDDEN[stem]`` lists, per assignment, the dotted names of the kit functions (and methods)
that compute what the student is asked to write, including the checks' own references. While a
submission is graded, ``lock(stem)`` (run in the box's kernel before any cell) replaces each of
them, wherever the kit's modules hold it, by a stand-in whose call raises ``ForbiddenCall``
saying so. The grader also scans the answer cells for them (``scan.py``).
"""

from __future__ import annotations

import importlib
import sys

from ..errors import MeiosisError

__all__ = ["FORBIDDEN", "ForbiddenCall", "forbidden_for", "leaf_names", "resolve", "lock"]

_KIN = "meiosis_lab.kinematics"
_DYN = "meiosis_lab.dynamics.Dynamics"
_FK = tuple(f"{_KIN}.{name}" for name in ("fk", "fk_frames", "Kinematics.fk", "Kinematics.frames"))
_IK = tuple(
    f"{_KIN}.{name}"
    for name in (
        "ik",
        "ik_nearest",
        "ik_batch",
        "Kinematics.ik",
        "Kinematics.ik_nearest",
        "Kinematics.ik_batch",
    )
)
_TWO_LINK = ("meiosis_lab.grading.two_link.hand_reference", "meiosis_lab.grading.two_link.wrist_reference")

FORBIDDEN: dict[str, tuple[str, ...]] = {
    "rotations": (
        "meiosis_lab.rotations.rotx",
        "meiosis_lab.rotations.roty",
        "meiosis_lab.rotations.rotz",
        "meiosis_lab.rotations.rpy_to_matrix",
        "meiosis_lab.rotations.matrix_to_rpy",
        "meiosis_lab.rotations.eigen_angle",
        "meiosis_lab.rotations.axis_angle",
        "meiosis_lab.pose.pose_to_vector",
        "meiosis_lab.pose.vector_to_pose",
    ),
    "forward_kinematics": (*_FK, f"{_KIN}.Kinematics.fk_jac", f"{_KIN}.jacobian"),
    "inverse_kinematics": _IK,
    "jacobian": (
        f"{_KIN}.jacobian",
        f"{_KIN}.Kinematics.fk_jac",
        "meiosis_lab.singularity.manipulability",
        "meiosis_lab.singularity.singularities",
    ),
    "equations_of_motion": (
        f"{_DYN}.G",
        f"{_DYN}.potential",
        f"{_DYN}.kinetic",
        f"{_DYN}.energy",
        f"{_DYN}.inverse",
        f"{_DYN}.bias",
        "meiosis_lab.grading.dynamics.holding_reference",
    ),
    "servo_identification": (
        "meiosis_lab.servo.step.step_metrics",
        "meiosis_lab.servo.step.zeta_from_overshoot",
        "meiosis_lab.servo.identify.identify",
        "meiosis_lab.servo.fit.fit_step",
        "meiosis_lab.grading.servo_id.natural_frequency_reference",
    ),
    "writing": (
        "meiosis_lab.marker.writing.marker_orientation",
        "meiosis_lab.marker.writing.plan_writing",
        "meiosis_lab.grading.writing.place_reference",
    ),
    "two_link_fk": (*_FK, *_TWO_LINK),
    "two_link_ik": (*_IK, *_TWO_LINK),
    "pose_vectors": (
        "meiosis_lab.pose.pose_to_vector",
        "meiosis_lab.pose.vector_to_pose",
        "meiosis_lab.orientation.pointing",
        "meiosis_lab.marker.writing.marker_orientation",
    ),
    "draw_a_shape": (
        "meiosis_lab.grading.drawing.square_reference",
        "meiosis_lab.grading.drawing.circle_reference",
    ),
}


class ForbiddenCall(MeiosisError):
    """A kit function that would answer the assignment was called while grading."""


def forbidden_for(stem: str) -> tuple[str, ...]:
    """The dotted names forbidden in assignment ``stem`` (none for an assignment not listed)."""
    return FORBIDDEN.get(stem, ())


def leaf_names(stem: str) -> set:
    """The last parts of the forbidden names of ``stem``: ``{"fk", "fk_frames", ...}``."""
    return {name.rsplit(".", 1)[1] for name in forbidden_for(stem)}


def resolve(dotted: str):
    """``(owner, attribute)`` of a dotted name: the module or class that holds it, and its name."""
    parts = dotted.split(".")
    for split in range(len(parts) - 1, 0, -1):
        try:
            owner = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        for part in parts[split:-1]:
            owner = getattr(owner, part)
        getattr(owner, parts[-1])
        return owner, parts[-1]
    raise ImportError(f"cannot resolve {dotted!r}")


def _stand_in(dotted: str, stem: str):
    short = dotted.replace("meiosis_lab.", "ml.", 1)

    def unavailable(*args, **kwargs):
        raise ForbiddenCall(
            f"{short} is not available while the {stem} assignment is graded: it "
            f"would answer for you. Write the computation yourself (numpy and the "
            f"model's numbers are allowed)."
        )

    unavailable.__name__ = unavailable.__qualname__ = dotted.rsplit(".", 1)[1]
    unavailable.__doc__ = f"Unavailable while grading: {short}."
    return unavailable


def lock(stem: str) -> list:
    """Replace every forbidden callable of ``stem`` in the kit's loaded modules; the names done.

    Module-level functions are also replaced under every other name a kit module holds them by
    (``meiosis_lab.fk`` is ``meiosis_lab.kinematics.fk``).
    """
    done = []
    for dotted in forbidden_for(stem):
        owner, attribute = resolve(dotted)
        original = getattr(owner, attribute)
        stand_in = _stand_in(dotted, stem)
        if isinstance(owner, type):
            setattr(
                owner,
                attribute,
                stand_in if not isinstance(original, staticmethod) else staticmethod(stand_in),
            )
        else:
            for module in [
                m
                for name, m in list(sys.modules.items())
                if name == "meiosis_lab" or name.startswith("meiosis_lab.")
            ]:
                for key, value in list(vars(module).items()):
                    if value is original:
                        setattr(module, key, stand_in)
        done.append(dotted)
    return done
