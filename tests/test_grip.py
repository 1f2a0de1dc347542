import pytest

from meiosis_lab.marker.grip import REQUIRED_MOMENT, grip_budget


def test_writing_moment_is_about_the_reports_and_the_grip_holds_it():
    b = grip_budget()
    assert b.writing_moment == pytest.approx(REQUIRED_MOMENT, rel=0.2)  # mu 0.25, 15 g, 118 mm
    assert b.lever == pytest.approx(0.118, abs=1e-9)
    assert b.grip_moment > 10 * REQUIRED_MOMENT and b.margin > 10


def test_grip_scales_with_clamp_and_friction():
    a, b = grip_budget(load_fraction=0.1), grip_budget(load_fraction=0.2)
    assert b.grip_moment == pytest.approx(2 * a.grip_moment)
    assert grip_budget(mu_paper=0.5).writing_moment == pytest.approx(
        2 * grip_budget(mu_paper=0.25).writing_moment
    )


def test_bad_arguments_name_what_is_wrong():
    from meiosis_lab.errors import InputError

    with pytest.raises(InputError, match=r"load_fraction must be a share .* in \(0, 1\]"):
        grip_budget(load_fraction=0.0)
    with pytest.raises(InputError, match="mu_pad must be a friction coefficient"):
        grip_budget(mu_pad="0.8")
    with pytest.raises(InputError, match="marker_mass must be a marker's mass"):
        grip_budget(marker_mass=float("nan"))
    with pytest.raises(InputError, match="model must be an ArmModel"):
        grip_budget(model="arm")
