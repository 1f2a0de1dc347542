"""How the servos are mounted: each servo's ID, zero offset [ticks] and direction, kept in a TOML
file (the servo calibration ``meiosis-lab hw calibrate`` measures; the kinematic calibration of the
arm's lengths and joint offsets is ``meiosis_lab.calibration``).

The file is written atomically (a temporary file in the same folder, flushed and fsync'ed, then
``os.replace``d over the old one, and the folder fsync'ed), so a crash or a power cut in the
middle of saving leaves either the old file or the new one, whole.

``ServoMounting.default(model)`` is what an arm assembled by the build guide has: every servo
turning with its joint (direction +1) and the middle of each joint's range at the servo's centre
tick, so every joint's range fits the servo's 0..1023 ticks.
"""

from __future__ import annotations

import dataclasses
import pathlib
import sys

import tomli_w

from ...atomic import write_atomic
from ...checks import as_choice, as_instance, as_integer, as_number, as_path
from ...errors import InputError
from .control_table import ControlTable
from .units import ServoJoint

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib

__all__ = [
    "ServoCalibration",
    "ServoMounting",
    "save_calibration",
    "load_calibration",
    "SERVOS",
    "CENTRE_TICK",
]

SERVOS = ("joint1", "joint2", "joint3", "joint4", "joint5", "joint6", "gripper")
CENTRE_TICK = (ControlTable.GOAL_POSITION.high + 1) / 2 - 0.5  # 511.5, the middle of 0..1023
_VERSION = 1


@dataclasses.dataclass(frozen=True)
class ServoCalibration:
    """One servo: its bus ID, the tick reading at joint angle 0, and its direction (+1/-1)."""

    id: int
    offset: float
    direction: int = 1

    def __post_init__(self):
        ControlTable.ID.check(self.id)
        as_number("offset", self.offset, "the tick reading at joint angle 0 [ticks]")
        if as_integer("direction", self.direction, "the direction (+1 or -1)", -1, 1) == 0:
            raise InputError(f"direction {self.direction!r} must be +1 or -1.")


@dataclasses.dataclass(frozen=True)
class ServoMounting:
    """How the seven servos are mounted, by name (``SERVOS``): their calibration."""

    servos: dict

    def __post_init__(self):
        as_instance("servos", self.servos, dict, "a dict {servo name: ServoCalibration}")
        for name, servo in self.servos.items():
            as_instance(f"servos[{name!r}]", servo, ServoCalibration, "a ServoCalibration")
        missing = [n for n in SERVOS if n not in self.servos]
        if missing:
            raise InputError(f"the calibration lacks {', '.join(missing)}; it needs {SERVOS}.")
        ids = [self.servos[n].id for n in SERVOS]
        if len(set(ids)) != len(ids):
            raise InputError(f"servo IDs {ids} repeat; give each servo its own ID (`meiosis-lab hw set-id`).")

    def __getitem__(self, name: str) -> ServoCalibration:
        return self.servos[as_choice("name", name, SERVOS)]

    @property
    def ids(self) -> tuple[int, ...]:
        """Bus IDs in ``SERVOS`` order."""
        return tuple(self.servos[n].id for n in SERVOS)

    def replace(self, name: str, **changes) -> ServoMounting:
        """A copy with one servo's fields changed."""
        name = as_choice("name", name, SERVOS)
        servos = dict(self.servos)
        servos[name] = dataclasses.replace(servos[name], **changes)
        return ServoMounting(servos)

    @staticmethod
    def default(model, ids=(1, 2, 3, 4, 5, 6, 7)) -> ServoMounting:
        """Direction +1 and each range's middle at the centre tick; IDs 1..7 by default."""
        from .servo_map import servo_spans

        servos = {}
        for name, servo_id, (reduction, resolution, lower, upper) in zip(SERVOS, ids, servo_spans(model)):
            offset = CENTRE_TICK - reduction * (lower + upper) / 2 / resolution
            servos[name] = ServoCalibration(servo_id, round(offset, 3), 1)
        return ServoMounting(servos)

    def joints(self, model) -> tuple[ServoJoint, ...]:
        """The seven ``ServoJoint`` conversions (six joints [rad], gripper finger [m])."""
        from .servo_map import servo_spans

        return tuple(
            ServoJoint(n, r, res, self.servos[n].offset, self.servos[n].direction, lo, hi)
            for n, (r, res, lo, hi) in zip(SERVOS, servo_spans(model))
        )

    def to_toml(self) -> str:
        head = {"version": _VERSION}
        body = {n: dataclasses.asdict(self.servos[n]) for n in SERVOS}
        return (
            "# MEIOSIS servo calibration: bus ID, tick reading at joint angle 0 (gripper: "
            "finger at 0 m),\n# and direction (+1: ticks grow with the angle). Written by "
            "meiosis_lab.hardware.\n" + tomli_w.dumps({**head, **body})
        )

    @staticmethod
    def from_toml(text: str, source: str = "<string>") -> ServoMounting:
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"{source} is not valid TOML ({exc}); recalibrate or restore it.") from exc
        if data.get("version") != _VERSION:
            raise InputError(
                f"{source}: calibration version {data.get('version')!r}, this kit reads version {_VERSION}."
            )
        try:
            servos = {
                n: ServoCalibration(int(data[n]["id"]), float(data[n]["offset"]), int(data[n]["direction"]))
                for n in SERVOS
            }
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(
                f"{source}: every one of {SERVOS} needs id, offset and direction ({exc!r})."
            ) from exc
        return ServoMounting(servos)


def save_calibration(calibration: ServoMounting, path) -> pathlib.Path:
    """Write ``calibration`` to ``path`` atomically; returns the path.

    Raises:
        InputError: ``calibration`` is not a ``ServoMounting``, ``path`` is not a path, or the
            file cannot be written there (a missing folder, no permission).
    """
    as_instance(
        "calibration",
        calibration,
        ServoMounting,
        "a ServoMounting (ServoMounting.default(model), load_calibration, a Calibrator's)",
    )
    path = as_path("path", path)
    try:
        return write_atomic(path, calibration.to_toml())
    except OSError as exc:
        raise InputError(
            f"cannot write the calibration to {str(path)!r}: {exc.strerror or exc}; "
            f"give a path in a folder that exists and that you may write."
        ) from exc


def load_calibration(path) -> ServoMounting:
    """Read a calibration file written by ``save_calibration``.

    Raises:
        InputError: the file is missing, unreadable, missing fields or not a calibration.
    """
    path = as_path("path", path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise InputError(
            f"cannot read the calibration {str(path)!r}: {why}; give the path of "
            f"a file written by save_calibration (`meiosis-lab hw calibrate`)."
        ) from exc
    return ServoMounting.from_toml(text, str(path))


def __getattr__(name: str):
    # Calibration, this class's name before the relayout
    from meiosis_lab.deprecated import old_attribute  # absolute: importlib may alias this module

    return old_attribute(__name__, name)
