import numpy as np

import meiosis_lab as ml
from tests.conftest import random_q


def test_det_j_factors_into_the_three_singular_sets(arm, rng):
    """det J = k * rho * sin(q3) * sin(q5) for a spherical wrist: zero on each set, only there."""
    q = random_q(arm, rng, 300)
    s = ml.singularities(q)
    L = arm.lengths
    k = s.manipulability / (s.shoulder * s.elbow * s.wrist)
    np.testing.assert_allclose(k, L["l2"] * (L["l3"] + L["l4"]), rtol=1e-9)


def test_manipulability_vanishes_at_each_singularity(arm):
    straight = np.array([0.3, 0.5, 0.0, 0.2, -0.7, 0.1])  # elbow straight
    aligned = np.array([0.3, 0.5, -1.0, 0.2, 0.0, 0.1])  # q5 = 0
    l2, L = arm.lengths["l2"], arm.lengths["l3"] + arm.lengths["l4"]
    q2 = np.radians(60)  # wrist centre on the base axis: l2 cos q2 + L cos(q2 + q3) = 0
    overhead = np.array([0.3, q2, np.arccos(-l2 * np.cos(q2) / L) - q2, 0.2, -0.7, 0.1])
    for q, name in ((straight, "elbow"), (aligned, "wrist")):
        assert ml.manipulability(q) < 1e-12
        assert name in ml.singularities(q).near()
    s = ml.singularities(overhead)
    assert s.shoulder < 1e-12 and ml.manipulability(overhead) < 1e-12 and "shoulder" in s.near()
    assert ml.singularities(arm.home).near() == []
