"""The dexterous shell (report 4.3.6, figure 5) computed from the model and its joint limits."""

import math

import numpy as np
import pytest

from meiosis_lab import ik_batch
from meiosis_lab import workspace as ws
from meiosis_lab import workspace_grid as grid
from meiosis_lab.errors import InputError
from meiosis_lab.rotations import check_rotation


def test_orientations_are_rotations_spread_over_the_sphere():
    R = ws.orientations(1000)
    check_rotation(R)
    u = R[:, :, 1]
    assert abs(u.mean(0)).max() < 0.01  # the tool y axes balance out
    # every direction of a fine test set has a grid direction within 6 deg
    test = ws.orientations(5000)[:, :, 1]
    assert np.degrees(np.arccos(np.clip(test @ u.T, -1, 1)).min(1)).max() < 6.0


def test_own_limit_check_equals_ik_batch_ok(arm, rng):
    kin = ws.kinematics_for(arm)
    p = rng.uniform([-0.5, -0.5, 0.0], [0.5, 0.5, 0.7], (3000, 3))
    R = ws.orientations(3000)
    _, ok = ik_batch(p, R)
    assert np.array_equal(grid._ok(kin, p, R, arm.limits), ok.any(-1))


def test_straight_wrist_witness_needs_q5_zero(arm):
    """Each witness orientation has a branch with q5 = 0 (q5 free), so 4.3.6.a's q5 <= -1.6 deg
    rejects that branch."""
    pts = np.array([[0, 0.3, 0.25], [0, 0.4, 0.3], [0, 0.2, 0.5]])
    P, W = np.repeat(pts[:, None], 2, 1), ws.straight_wrist(pts)
    free = arm.limits.copy()
    free[4] = -math.pi, math.pi
    kin = ws.kinematics_for(arm)
    assert grid._ok(kin, P, W, free).all()
    q, _ = ik_batch(P, W)
    q5 = np.mod(q[..., 4] + math.pi, 2 * math.pi) - math.pi  # branches, raw
    assert (np.abs(q5).min(-1) < 1e-6).all()


@pytest.fixture(scope="module")
def section():
    return ws.cross_section(0.005, 1000, wrist_tolerance=True, progress=False)


def test_shell_matches_the_report_and_the_elbow_limits(section):
    shell = ws.shell_of(section)
    bound = ws.analytic_shell()
    # computed from the model: the elbow's limits bound it, the wrist sphere inside the reach
    assert abs(shell.inner - bound.inner) <= section.resolution
    assert abs(shell.outer - bound.outer) <= section.resolution
    assert abs(bound.thickness - 0.280) < 0.5e-3  # report 4.3.6: 280 mm
    assert abs(shell.thickness - 0.280) <= 2 * section.resolution
    assert section.dexterous.sum() < section.reachable.sum()


def test_refinement_equals_exhaustive():
    fast = ws.cross_section(0.01, 1000, coarse=0.04, wrist_tolerance=True, progress=False)
    full = ws.cross_section(0.01, 1000, coarse=0.01, wrist_tolerance=True, progress=False)
    n = min(len(fast.z), len(full.z)), min(len(fast.r), len(full.r))
    assert np.array_equal(fast.dexterous[: n[0], : n[1]], full.dexterous[: n[0], : n[1]])
    assert np.array_equal(fast.reachable[: n[0], : n[1]], full.reachable[: n[0], : n[1]])
    assert fast.poses < full.poses / 2


def test_strict_q5_limit_breaks_the_low_shell():
    """q5 <= -1.6 deg (4.3.6.a) excludes the straight wrist: where one arm branch reaches, the
    orientations within 1.6 deg of it are lost; strictly no full-quadrant shell is left."""
    strict = ws.cross_section(0.02, 1000, progress=False)
    tolerant = ws.cross_section(0.02, 1000, wrist_tolerance=True, progress=False)
    assert ws.shell_of(strict).thickness < 0.02 < 0.25 < ws.shell_of(tolerant).thickness
    iz, ir = np.nonzero(strict.dexterous)  # the strict region: high up only,
    assert len(iz) > 100  # where both arm branches reach
    assert np.degrees(np.arctan2(strict.z[iz], strict.r[ir])).min() > 35.0
    assert not (strict.dexterous & ~tolerant.dexterous).any()


def test_the_report_limits_are_the_ones_the_shell_needs():
    study = ws.limit_study(0.02, 500, move=math.radians(5))
    base = study["model"]
    assert base.thickness > 0.26
    # tightening q3 (either end) or q5's lower end loses thickness; relaxing q3 gains it
    for name in ("q3 lower", "q3 upper", "q5 lower"):
        assert study[name, "tightened"].thickness < base.thickness - 1e-3, name
    assert study["q3 lower", "relaxed"].inner < base.inner
    assert study["q3 upper", "relaxed"].outer > base.outer
    found = ws.bounding_limits(study)
    assert "q3 lower" in found["inner"] and "q3 upper" in found["outer"]
    assert study["none"].thickness > base.thickness


def test_plot_and_point_cloud(section):
    import matplotlib

    matplotlib.use("Agg")
    ax = ws.plot_cross_section(section)
    assert "dexterous shell" in ax.get_title()
    xyz = ws.point_cloud(section, spacing=0.04)
    d = np.linalg.norm(xyz - [0, 0, 0.2208], axis=1)
    assert xyz.shape[1] == 3 and len(xyz) > 100 and d.max() < 0.58


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(resolution=0.0),
        dict(resolution=float("nan")),
        dict(resolution=0.01, n_orientations=0),
        dict(resolution=0.01, limits=np.zeros((5, 2))),
        dict(resolution=0.01, z_min=0.5),
    ],
)
def test_bad_input(kwargs):
    with pytest.raises(InputError):
        ws.cross_section(progress=False, **kwargs)


def test_dexterous_shell_contract():
    inner, outer = ws.dexterous_shell(0.02, 200)
    assert 0.15 < inner < 0.23 and 0.44 < outer < 0.48
