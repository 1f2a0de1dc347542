"""What a set of measurements cannot determine, named (report 4.3.3.a).

A singular value of the scaled calibration Jacobian below ``rcond`` times the largest marks a
parameter combination that does not change the measurements. ``sparse_basis`` turns the
singular vectors of such values into a sparse basis (one null direction at a time, e.g.
``lb`` vs ``l1`` and ``l3`` vs ``l4``) and ``describe_null`` says each in words.
"""

from __future__ import annotations

import numpy as np

__all__ = ["describe_null", "sparse_basis"]


def sparse_basis(N, tol=1e-8):
    """A sparse basis of the row space of ``N`` (k, P) by reduced row echelon form, so that
    independent null directions (e.g. lb vs l1 and l3 vs l4) come out one by one."""
    N = N.copy()
    row = 0
    for col in range(N.shape[1]):
        if row == len(N):
            break
        pivot = row + int(np.argmax(np.abs(N[row:, col])))
        if abs(N[pivot, col]) < tol:
            continue
        N[[row, pivot]] = N[[pivot, row]]
        N[row] /= N[row, col]
        others = np.arange(len(N)) != row
        N[others] -= np.outer(N[others, col], N[row])
        row += 1
    N[np.abs(N) < tol] = 0.0
    return N[:row]


def describe_null(v, names):
    """Name the null direction ``v`` of the scaled Jacobian, e.g. ``only dlb + dl1 is
    determined (dlb - dl1 is not)``."""
    big = [(n, c) for n, c in zip(names, v) if abs(c) > 0.2 * np.abs(v).max()]
    if len(big) == 1:
        return f"{big[0][0]} does not change the measurements: it cannot be determined"
    sign = 1.0 if big[0][1] > 0 else -1.0
    combo = " ".join(f"{'+' if c * sign > 0 else '-'} {n}" for n, c in big).lstrip("+ ")
    if len(big) == 2 and big[0][1] * big[1][1] < 0:
        return f"only {big[0][0]} + {big[1][0]} is determined ({combo} is not)"
    return f"the combination {combo} does not change the measurements: it cannot be determined"
