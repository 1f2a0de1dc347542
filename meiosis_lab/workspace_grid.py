"""The orientation grid and the point classification behind ``workspace`` (report 4.3.5, 4.3.6).

* ``orientations(n)``: a Hopf grid of rotations: tool y axes ``u_k`` on a Fibonacci sphere
  (``z_k = 1 - (2k + 1)/n``, azimuth ``k`` golden angles), roll ``2 pi frac(k sqrt 2)`` about
  ``u_k``; uniform ``u`` and roll is the Haar measure on SO(3).
* ``straight_wrist(points)``: the two orientations (q5 = 0) a finite grid misses.
* ``classify``: a point is dexterous when every rotation has an IK branch inside the limits,
  reachable when some has; rotations go in chunks and a point stops at its first failure
  (dexterous) or success (reachable).
* ``refine``: a coarse pass, then halving the spacing and testing only points of cells whose
  corners disagree (the rest take the corners' value).
"""

from __future__ import annotations

import math

import numpy as np

from .checks import as_array
from .errors import InputError
from .kinematics import kinematics_for

__all__ = ["orientations", "straight_wrist"]

_TOL = 1e-9  # [rad] the same tolerance as ik_batch's limit test
_BATCH = 32768  # poses per ik_batch call: fast in cache
_MAX_ORIENTATIONS = 10**6  # rotations per grid at most (72 MB)


def _frame(u):
    """A rotation (..., 3, 3) whose y column is the unit vector ``u`` (..., 3)."""
    ref = np.where((np.abs(u[..., 2]) < 0.9)[..., None], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    x = np.cross(u, ref)
    x /= np.linalg.norm(x, axis=-1, keepdims=True)
    return np.stack([x, u, np.cross(x, u)], axis=-1)


def orientations(n: int = 1000) -> np.ndarray:
    """``n`` quasi-uniform rotations (n, 3, 3) (the module's Hopf grid) in a fixed shuffled
    order, so that any first chunk covers the sphere."""
    whole = isinstance(n, (int, np.integer)) and not isinstance(n, bool)
    if not whole or not 1 <= n <= _MAX_ORIENTATIONS:
        raise InputError(
            f"the number of orientations must be a whole number from 1 to {_MAX_ORIENTATIONS}, got {n!r}."
        )
    k = np.arange(n)
    z, phi = 1.0 - (2 * k + 1) / n, k * math.pi * (3.0 - math.sqrt(5.0))
    u = np.stack([np.sqrt(1 - z**2) * np.cos(phi), np.sqrt(1 - z**2) * np.sin(phi), z], -1)
    R0, psi = _frame(u), 2 * math.pi * np.mod(k * math.sqrt(2.0), 1.0)
    c, s, x, zz = np.cos(psi)[:, None], np.sin(psi)[:, None], R0[..., 0], R0[..., 2]
    R = np.stack([c * x - s * zz, u, s * x + c * zz], axis=-1)  # R0 Ry(psi)
    return R[np.random.default_rng(0).permutation(n)]


def _ok(kin, p, R, limits):
    """Any branch ok per pose: ik_batch's ``ok`` (model limits), or for other ``limits`` (6, 2)
    [rad] its branches rewrapped, ``w = q - 2 pi floor((q - lo) / 2 pi) <= hi``, with the wrist
    centre in reach (|D| <= 1, the law of cosines of report 5.4)."""
    q, ok = kin.ik_batch(p, R)
    found = ok.any(-1)
    if limits is None:
        return found
    wider = (limits[:, 0] <= kin.limits[:, 0]).all() and (limits[:, 1] >= kin.limits[:, 1]).all()
    rest = ~found if wider else np.ones(found.shape, bool)  # wider limits keep every ok
    q, p, R = q[rest], p[rest], R[rest]
    L, l2, ln = kin.lengths, kin.lengths["l2"], kin.lengths["l3"] + kin.lengths["l4"]
    c = p - L["l5"] * R[..., :, 1] - [0.0, 0.0, L["lb"] + L["l1"]]
    D = (np.sum(c * c, -1) - l2**2 - ln**2) / (2 * l2 * ln)
    lo, hi = limits[:, 0] - _TOL, limits[:, 1] + _TOL
    w = q - 2 * math.pi * np.floor((q - lo) / (2 * math.pi))
    found[rest] = ((w <= hi).all(-1).any(-1)) & (np.abs(D) <= 1 + _TOL)
    return found


def straight_wrist(points, model=None) -> np.ndarray:
    """Rotations (P, 2, 3, 3) putting the tool at ``points`` (P, 3) [m] (plane x = 0) with a
    straight wrist (q5 = 0), one per elbow: ``e`` at angle ``atan2(z, r) +- acos((l2^2 + d^2 -
    L'^2) / (2 l2 d))``, L' = l3 + l4 + l5, and ``R[:, 1] = (p - e) / L'``; else the identity."""
    points = as_array("points", points, (None, 3), "tool points [m] in the plane x = 0")
    L = kinematics_for(model).lengths
    l2, ln = L["l2"], L["l3"] + L["l4"] + L["l5"]
    r, h = points[:, 1], points[:, 2] - L["lb"] - L["l1"]
    d = np.maximum(np.hypot(r, h), 1e-12)
    cb = (l2**2 + d**2 - ln**2) / (2 * l2 * d)
    beta, fine = np.arccos(np.clip(cb, -1, 1)), np.abs(cb) <= 1
    out = np.broadcast_to(np.eye(3), (len(points), 2, 3, 3)).copy()
    for k, sign in enumerate((1.0, -1.0)):
        a = np.arctan2(h, r) + sign * beta
        u = np.stack([np.zeros_like(r), r - l2 * np.cos(a), h - l2 * np.sin(a)], -1) / ln
        out[fine, k] = _frame(u[fine])
    return out


def classify(kin, points, Rs, dexterous, limits, tick, witnesses=False):
    """Points (P, 3) [m] with all (``dexterous``) or any rotation of Rs (n, 3, 3) ok, the
    ``straight_wrist`` ones first with ``witnesses``; chunks grow 8, 32, 128, ..."""
    alive, result = np.ones(len(points), bool), np.full(len(points), dexterous)
    if witnesses and len(points):
        ok = _ok(kin, np.repeat(points[:, None], 2, 1), straight_wrist(points, kin.model), limits)
        alive = ok.all(-1)
        result[~alive] = False
        tick(ok.size)
    start, size = 0, 8
    while start < len(Rs) and alive.any():
        chunk, idx = Rs[start : start + size], np.flatnonzero(alive)
        per = max(1, _BATCH // len(chunk))
        for b in range(0, len(idx), per):
            sel = idx[b : b + per]
            P = np.repeat(points[sel, None, :], len(chunk), axis=1)
            ok = _ok(kin, P, np.ascontiguousarray(np.broadcast_to(chunk, P.shape + (3,))), limits)
            decided = ~ok.all(-1) if dexterous else ok.any(-1)
            result[sel[decided]], alive[sel[decided]] = not dexterous, False
            tick(ok.size)
        start, size = start + size, size * 4
    return result


def refine(classify, shape, stride):
    """Classify a (nz, nr) grid whose sides are multiples of ``stride`` plus one."""
    val = np.zeros(shape, bool)
    iz, ir = np.mgrid[0 : shape[0] : stride, 0 : shape[1] : stride]
    val[::stride, ::stride] = classify(iz.ravel(), ir.ravel()).reshape(iz.shape)
    while stride > 1:
        G, half = val[::stride, ::stride], stride // 2
        corners = np.stack([G[:-1, :-1], G[1:, :-1], G[:-1, 1:], G[1:, 1:]])
        mixed, value = corners.any(0) & ~corners.all(0), corners[0]
        sub = val[::half, ::half]  # a view: writes go into val
        need, fill, new = (np.full(sub.shape, v) for v in (False, False, True))
        for a in range(3):
            for b in range(3):
                window = (slice(a, a + 2 * mixed.shape[0], 2), slice(b, b + 2 * mixed.shape[1], 2))
                need[window] |= mixed
                fill[window] |= value & ~mixed
        new[::2, ::2] = False
        sub[new & ~need] = fill[new & ~need]
        tz, tr = np.nonzero(need & new)
        if len(tz):
            sub[tz, tr] = classify(tz * half, tr * half)
        stride = half
    return val
