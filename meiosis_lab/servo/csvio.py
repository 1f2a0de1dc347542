"""The kit's servo record as plain CSV: ``time,goal,position,load``, one row a sample.

Units: time [s], goal and position [rad] at the joint, load [N m] at the joint (the hardware
layer converts the AX-12A's present load, 0.1 % of the stall torque a unit, and the simulator
writes its actuator force). Lines starting with ``#`` are comments (what was recorded, where).
The simulator (``SimArm.record``) and the hardware layer write the same files, so one
analysis reads both.
"""

from __future__ import annotations

import pathlib

import numpy as np

from ..checks import as_path, as_text
from .samples import DataError, StepData, _column, check_samples

__all__ = ["COLUMNS", "write_csv", "read_csv"]

COLUMNS = ("time", "goal", "position", "load")


def write_csv(path, time, goal, position, load=None, comment: str = "") -> pathlib.Path:
    """Write one servo's samples to ``path``.

    Args:
        path: file to write.
        time: [s], shape (n,), strictly increasing. goal, position: [rad], shape (n,).
        load: [N m], shape (n,) (None: NaN, unknown).
        comment: text written as ``#`` lines above the header.

    Raises:
        DataError: the columns fail ``check_samples`` (load may be NaN).
    """
    path = as_path("path", path)
    comment = as_text("comment", comment)
    time, goal, position = check_samples(time, goal, position, names=("goal", "position"))
    if load is None:
        load = np.full(time.shape, np.nan)
    load = _column("load", load)  # NaN (unknown) allowed; text, complex, 1e300 are not
    if load.shape != time.shape or np.isinf(load).any():
        raise DataError(
            f"load must be one finite torque [N m] (or NaN, unknown) a sample, "
            f"shape {time.shape}; got shape {load.shape}"
            f"{' with infinite values' if load.shape == time.shape else ''}."
        )
    data = StepData(time, goal, position, load)
    lines = [f"# {line}" for line in comment.splitlines()]
    lines.append("# units: s, rad, rad, N m")
    lines.append(",".join(COLUMNS))
    table = np.column_stack([data.time, data.goal, data.position, data.load])
    lines += [",".join(repr(float(v)) for v in row) for row in table]
    try:
        path.write_text("\n".join(lines) + "\n")
    except OSError as exc:
        raise DataError(
            f"{path} cannot be written ({exc}); give a path in a folder you can write to."
        ) from None
    return path


def read_csv(path) -> StepData:
    """Read a servo record written by ``write_csv`` (or by hand with the same header).

    Raises:
        DataError: a missing or different header, a row of the wrong length, text where a
            number belongs, or samples that fail ``check_samples``.
    """
    path = as_path("path", path)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(
            f"{path} cannot be read as a servo record ({exc}); give the path of a "
            f"CSV file written by write_csv."
        ) from None
    rows = [ln.strip() for ln in text.splitlines()]
    rows = [ln for ln in rows if ln and not ln.startswith("#")]
    if not rows or tuple(c.strip() for c in rows[0].split(",")) != COLUMNS:
        raise DataError(
            f"{path}: the first row must be the header {','.join(COLUMNS)}, got "
            f"{rows[0] if rows else 'an empty file'!r}."
        )
    values = []
    for number, line in enumerate(rows[1:], start=2):
        cells = line.split(",")
        if len(cells) != len(COLUMNS):
            raise DataError(f"{path}: data row {number} has {len(cells)} values, not 4: {line!r}.")
        try:
            values.append([float(c) for c in cells])
        except ValueError as exc:
            raise DataError(f"{path}: data row {number} is not numbers: {line!r}.") from exc
    table = np.array(values, dtype=float).reshape(-1, 4)
    return StepData(*table.T)
