"""Reachable and dexterous workspace on the quarter-hemisphere cross-section (report 4.3.5, 4.3.6).

Joint 1 has a full ±180° range, so ``ok(Rz(phi) p, Rz(phi) R) = ok(p, R)``: the workspace is a
solid of revolution and its cross-section says everything. Section points are ``(r, z)`` [m]:
distance from the base axis and height above the shoulder (joint 2's axis, ``lb + l1`` up).

* **Reachable**: some rotation of the set has an IK branch inside the limits (``ik_batch``'s
  ``ok``); **dexterous**: every rotation has. The set is a Hopf grid: tool y axes ``u_k`` on a
  Fibonacci sphere (``z_k = 1 - (2k + 1)/n``, azimuth ``k`` golden angles), roll
  ``2 pi frac(k sqrt 2)`` about ``u_k``; uniform ``u`` and roll is the Haar measure on SO(3).
* **Dexterous shell**: the widest band ``inner <= |x - shoulder| <= outer`` of dexterous grid
  points (the largest gap between the distances of non-dexterous ones).

Speed: a coarse pass, then halving the spacing and testing only points of cells whose corners
disagree (the rest take the corners' value); rotations go in chunks and a point stops at its
first failure (dexterous) or success (reachable). ``coarse=resolution`` tests every point.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from .checks import as_array, as_number
from .errors import InputError
from .kinematics import kinematics_for
from .workspace_grid import classify, orientations, refine, straight_wrist

__all__ = [
    "orientations",
    "straight_wrist",
    "CrossSection",
    "cross_section",
    "Shell",
    "shell_of",
    "analytic_shell",
    "dexterous_shell",
    "limit_study",
    "bounding_limits",
    "plot_cross_section",
    "point_cloud",
]


@dataclasses.dataclass
class CrossSection:
    """The classified quarter cross-section, arrays indexed ``[iz, ir]``: ``r`` (nr,) [m] from
    the base axis, ``z`` (nz,) [m] above the shoulder, ``reachable`` and ``dexterous`` bool
    (nz, nr), grid ``resolution`` [m], ``n_orientations``, ``limits`` (6, 2) [rad] used,
    wall time ``seconds`` and IK ``poses`` solved."""

    r: np.ndarray
    z: np.ndarray
    reachable: np.ndarray
    dexterous: np.ndarray
    resolution: float
    n_orientations: int
    limits: np.ndarray
    seconds: float
    poses: int

    @property
    def distance(self) -> np.ndarray:
        """Distance of each grid point from the shoulder [m], (nz, nr)."""
        return np.hypot(self.r[None, :], self.z[:, None])


def _check_limits(limits, model_limits, wrist_tolerance):
    """``limits`` as (6, 2) [rad] or None (the model's), q5's range widened to 0 if asked."""
    if limits is not None:
        limits = as_array("limits", limits, (6, 2), "joint limits (lower, upper) [rad]")
        if (limits[:, 0] > limits[:, 1]).any():
            raise InputError(
                f"limits must be finite (lower, upper) rows in radians, shape "
                f"(6, 2); got {limits.tolist()!r}."
            )
    if wrist_tolerance:
        limits = (model_limits if limits is None else limits).copy()
        limits[4] = min(limits[4, 0], 0.0), max(limits[4, 1], 0.0)
    return limits


def cross_section(
    resolution: float = 0.005,
    n_orientations: int = 1000,
    limits=None,
    model=None,
    z_min: float = 0.0,
    coarse: float = 0.016,
    witnesses: bool = True,
    wrist_tolerance: bool = False,
    progress: bool = True,
) -> CrossSection:
    """Reachable and dexterous workspace over the quarter cross-section (report figure 5).

    Args:
        resolution: grid spacing [m], in [0.0005, 0.1].
        n_orientations: rotations tested at each point (``orientations``), >= 1.
        limits: joint limits (6, 2) [rad] to test against (default: the model's, 4.3.6.a).
        model: the arm (default: the kit's model).
        z_min: lowest height above the shoulder [m] (0: quarter hemisphere; -(lb + l1): base).
        coarse: spacing [m] of the first, exhaustive pass (``coarse <= resolution``: no refinement).
        witnesses: also test each point's two ``straight_wrist`` orientations (q5 = 0), which
            a finite grid misses but a q5 limit short of 0 excludes.
        wrist_tolerance: an orientation counts as reached when it is as close to a reached one
            as q5's limit is to the straight wrist (4.3.6.a: 1.6 deg, inside 4.3.3's 5 deg):
            q5's range is widened to 0.
        progress: show a tqdm bar of the IK poses solved.
    """
    from tqdm.auto import tqdm

    if not (isinstance(resolution, (int, float)) and 0.0005 <= resolution <= 0.1):
        raise InputError(
            f"resolution must be a grid spacing in metres in [0.0005, 0.1], got "
            f"{resolution!r} (0.002 is 2 mm)."
        )
    kin = kinematics_for(model)
    L, shoulder = kin.lengths, kin.lengths["lb"] + kin.lengths["l1"]
    limits = _check_limits(limits, kin.limits, wrist_tolerance)
    z_min = as_number("z_min", z_min, "a height above the shoulder [m]")
    coarse = as_number("coarse", coarse, "a grid spacing [m]", 0.0, 1.0)
    reach = L["l2"] + L["l3"] + L["l4"] + L["l5"]  # [m] tool reach from the shoulder
    if not -shoulder - 1e-12 <= z_min <= 0.0:
        raise InputError(f"z_min must be in [-(lb + l1), 0] = [{-shoulder:.4f}, 0] m, got {z_min!r}.")
    stride = 2 ** max(0, round(math.log2(max(coarse / resolution, 1.0))))
    nr = int(math.ceil(reach / resolution / stride)) * stride + 1
    nz = int(math.ceil((reach - z_min) / resolution / stride)) * stride + 1
    r, z, Rs = np.arange(nr) * resolution, z_min + np.arange(nz) * resolution, orientations(n_orientations)
    bar, solved = tqdm(unit="pose", unit_scale=True, desc="workspace", disable=not progress), [0]

    def tick(k):
        solved[0] += k
        bar.update(k)

    def points(iz, ir):
        return np.stack([np.zeros(len(iz)), r[ir], z[iz] + shoulder], -1)

    def reachable(iz, ir):
        out = dex[iz, ir].copy()
        out[~out] = classify(kin, points(iz[~out], ir[~out]), Rs, False, limits, tick)
        return out

    t0 = time.perf_counter()
    dex = refine(
        lambda iz, ir: classify(kin, points(iz, ir), Rs, True, limits, tick, witnesses), (nz, nr), stride
    )
    rch = refine(reachable, (nz, nr), stride) | dex
    bar.close()
    return CrossSection(
        r=r,
        z=z,
        reachable=rch,
        dexterous=dex,
        resolution=float(resolution),
        n_orientations=len(Rs),
        seconds=time.perf_counter() - t0,
        poses=solved[0],
        limits=kin.limits.copy() if limits is None else limits,
    )


@dataclasses.dataclass(frozen=True)
class Shell:
    """The widest band of distances from the shoulder where every grid point is dexterous:
    ``inner`` and ``outer`` radii [m] of its extreme grid points, ``thickness = outer - inner``
    [m] (report 4.3.6: 0.280 m), and the grid ``resolution`` [m] the radii are good to."""

    inner: float
    outer: float
    thickness: float
    resolution: float


def _check_section(section) -> None:
    if not isinstance(section, CrossSection):
        raise InputError(
            f"section must be a CrossSection (from cross_section), got {type(section).__name__}."
        )


def shell_of(section: CrossSection) -> Shell:
    """The shell of a section: the largest gap between the distances of non-dexterous points."""
    _check_section(section)
    d = section.distance
    bad, good = np.sort(d[~section.dexterous]), np.sort(d[section.dexterous])
    good = good[~np.isin(good, bad)]  # a tie with a non-dexterous point is out
    if len(good) == 0:
        return Shell(0.0, 0.0, 0.0, section.resolution)
    gap = np.searchsorted(bad, good)  # which gap between bad distances
    first = np.flatnonzero(np.r_[True, gap[1:] != gap[:-1]])
    last = np.r_[first[1:] - 1, len(good) - 1]
    k = int(np.argmax(good[last] - good[first]))
    inner, outer = float(good[first[k]]), float(good[last[k]])
    return Shell(inner, outer, outer - inner, section.resolution)


def analytic_shell(model=None) -> Shell:
    """The shell q3's limits allow (a range inside (-pi, 0)): wrist-centre reach ``d(q3) =
    sqrt(l2^2 + L^2 + 2 l2 L cos q3)``, L = l3 + l4, with the wrist sphere (radius l5) inside:
    ``[d(q3_min) + l5, d(q3_max) - l5]``. An upper bound: other limits can only cut it."""
    kin = kinematics_for(model)
    L, l2, ln = kin.lengths, kin.lengths["l2"], kin.lengths["l3"] + kin.lengths["l4"]
    d = [math.sqrt(l2**2 + ln**2 + 2 * l2 * ln * math.cos(a)) for a in kin.limits[2]]
    inner, outer = min(d) + L["l5"], max(d) - L["l5"]
    return Shell(inner, outer, outer - inner, 0.0)


def dexterous_shell(
    resolution: float = 0.005,
    n_orientations: int = 1000,
    model=None,
    limits=None,
    wrist_tolerance: bool = True,
    progress: bool = False,
):
    """Radii ``(inner, outer)`` [m] from the shoulder between which every orientation is
    reachable inside the joint limits (report 4.3.6; the public contract).

    4.3.6.a's q5 <= -1.6 deg excludes the straight wrist (q5 = 0); where one arm branch alone
    reaches, orientations within 1.6 deg of it are lost. ``wrist_tolerance=True`` (default)
    counts them reached to within that 1.6 deg (``cross_section``); ``False`` is the strict
    answer. Thickness: ``outer - inner``.
    """
    shell = shell_of(
        cross_section(
            resolution, n_orientations, limits, model, wrist_tolerance=wrist_tolerance, progress=progress
        )
    )
    return shell.inner, shell.outer


_BOUNDS = (
    ("q2 lower", 1, 0),
    ("q2 upper", 1, 1),
    ("q3 lower", 2, 0),
    ("q3 upper", 2, 1),
    ("q5 lower", 4, 0),
    ("q5 upper", 4, 1),
)


def limit_study(
    resolution: float = 0.01,
    n_orientations: int = 1000,
    move: float = 0.0349,
    model=None,
    wrist_tolerance: bool = True,
    progress: bool = False,
) -> dict:
    """The shell with each limit of joints 2, 3, 5 (4.3.6.a) relaxed and tightened in turn by
    ``move`` [rad] (default 2 deg): ``{"model": Shell, (name, "relaxed" | "tightened"): Shell,
    "none": Shell}`` ("none": no joint limits, reach alone). A limit bounds the inner (outer)
    radius when moving it moves that radius (``bounding_limits``)."""
    base = kinematics_for(model).limits
    move = as_number("move", move, "a limit move [rad]", 0.0, math.pi)

    def shell(lim):
        return shell_of(
            cross_section(
                resolution, n_orientations, lim, model, wrist_tolerance=wrist_tolerance, progress=progress
            )
        )

    out: dict = {"model": shell(None)}
    for (name, j, side), (how, sign) in (
        (b, m) for b in _BOUNDS for m in (("relaxed", 1.0), ("tightened", -1.0))
    ):
        lim = base.copy()
        lim[j, side] += sign * move * (1 if side else -1)
        if lim[j, 0] <= lim[j, 1] and lim[j, 1] - lim[j, 0] <= 2 * math.pi:
            out[name, how] = shell(lim)
    out["none"] = shell(np.array([[-math.pi, math.pi]] * 6))
    return out


def bounding_limits(study: dict, tol: float = 1e-4) -> dict:
    """From ``limit_study``: ``{"inner": [...], "outer": [...]}``, the limits whose move
    shifted that radius by more than ``tol`` [m]."""
    if not isinstance(study, dict) or not isinstance(study.get("model"), Shell):
        raise InputError(f"bounding_limits takes the dict limit_study returns, got {type(study).__name__}.")
    tol = as_number("tol", tol, "a radius change [m]", 0.0, 1.0)
    ref, keys = study["model"], [k for k in study if isinstance(k, tuple)]
    return {
        side: sorted({k[0] for k in keys if abs(getattr(study[k], side) - getattr(ref, side)) > tol})
        for side in ("inner", "outer")
    }


def plot_cross_section(section: CrossSection, shell: Shell | None = None, ax=None):
    """Report figure 5 redone: reachable and dexterous regions, shell arcs; returns the axes."""
    import matplotlib.pyplot as plt

    ax = ax or plt.subplots(figsize=(6, 6))[1]
    h, mm = section.resolution / 2, 1e3
    extent = (
        (section.r[0] - h) * mm,
        (section.r[-1] + h) * mm,
        (section.z[0] - h) * mm,
        (section.z[-1] + h) * mm,
    )
    ax.imshow(
        section.reachable.astype(float) + section.dexterous,
        origin="lower",
        extent=extent,
        cmap="Blues",
        vmin=0,
        vmax=2.2,
    )
    shell = shell or shell_of(section)
    t = np.linspace(0 if section.z[0] >= 0 else -np.pi / 2, np.pi / 2, 200)
    for radius, style in ((shell.inner, "k--"), (shell.outer, "k-")):
        ax.plot(radius * mm * np.cos(t), radius * mm * np.sin(t), style, lw=1)
    ax.set(
        xlabel="distance from the base axis r [mm]",
        ylabel="height above the shoulder z [mm]",
        aspect="equal",
        title=f"dexterous shell {shell.inner * mm:.0f}-"
        f"{shell.outer * mm:.0f} mm ({shell.thickness * mm:.0f} mm thick)",
    )
    return ax


def point_cloud(
    section: CrossSection, which: str = "dexterous", spacing: float = 0.02, model=None
) -> np.ndarray:
    """The region swept about the base axis as points (n, 3) [m], about ``spacing`` [m] apart,
    for ``viz.Viewer().points("workspace", point_cloud(section))``."""
    _check_section(section)
    if not isinstance(which, str) or which not in ("dexterous", "reachable"):
        raise InputError(f"which must be 'dexterous' or 'reachable', got {which!r}.")
    spacing = as_number("spacing", spacing, "a point spacing [m]", 1e-3, 1.0)
    L, step = kinematics_for(model).lengths, max(1, int(round(spacing / section.resolution)))
    iz, ir = np.nonzero(getattr(section, which)[::step, ::step])
    r, z = section.r[::step][ir], section.z[::step][iz] + L["lb"] + L["l1"]
    n = np.maximum(1, (2 * math.pi * r / spacing).astype(int))
    k = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)
    phi, rr = 2 * math.pi * k / np.repeat(n, n), np.repeat(r, n)
    return np.stack([-rr * np.sin(phi), rr * np.cos(phi), np.repeat(z, n)], -1)
