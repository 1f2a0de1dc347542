"""Writing plans: on the sheet, marker normal to it, through IK, checked before anything moves."""

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.marker.writing import Sheet, marker_orientation, plan_writing, text_strokes


@pytest.fixture(scope="module")
def plan():
    return plan_writing("MEIOSIS")


def test_strokes_are_single_polylines_of_the_right_height():
    strokes = text_strokes("MEI", height=0.02)
    assert {i for _, i, _ in strokes} == {0, 1, 2}
    ys = np.concatenate([p[:, 1] for p, _, _ in strokes])
    assert ys.max() - ys.min() == pytest.approx(0.02, rel=0.35)


def test_plan_follows_the_strokes_with_the_marker_tip_normal_to_the_sheet(plan, arm):
    tip, R = ml.fk(plan.q, tool="marker_tip")
    np.testing.assert_allclose(tip, plan.tip, atol=1e-9)
    down = R[:, :, 1] @ [0, 0, -1]  # the marker (tool y) points straight down
    assert np.all(down > 1 - 1e-9)
    sheet = Sheet.from_model()
    on_paper = plan.tip[plan.pen_down]
    np.testing.assert_allclose(on_paper[:, 2], sheet.centre[2], atol=1e-12)
    assert sheet.outside(on_paper[:, :2]).max() == 0.0
    assert np.all(plan.tip[~plan.pen_down][1:, 2] >= sheet.centre[2])  # pen up never goes below


def test_plan_stays_inside_limits_and_servo_speeds(plan, arm):
    ml.check_joint_limits(plan.q)
    speed = np.abs(np.diff(plan.q, axis=0)) / np.diff(plan.t)[:, None]
    assert np.all(speed <= arm.ax12a["no_load_speed"] / arm.reductions)


def test_text_off_the_sheet_names_the_letter():
    with pytest.raises(ml.MeiosisError, match=r"letter 'M' \(number 1 of 'MEIOSIS'\) leaves the sheet"):
        plan_writing("MEIOSIS", height=0.06)
    with pytest.raises(ml.MeiosisError, match=r"letter 'B' \(number 2 of 'AB'\).* mm"):
        sheet = Sheet.from_model()
        plan_writing("AB", origin=sheet.centre[:2] + [sheet.size[0] / 2 - 0.03, 0])


def test_bad_text():
    with pytest.raises(ml.InputError):
        plan_writing("")
    with pytest.raises(ml.InputError, match="height"):
        plan_writing("A", height=1.0)


def test_marker_orientation_points_down_and_follows_azimuth():
    p = np.array([0.1, 0.3, 0.0])
    R = marker_orientation(p)
    np.testing.assert_allclose(R[:, 1], [0, 0, -1], atol=1e-15)
    radial = p[:2] / np.linalg.norm(p[:2])
    np.testing.assert_allclose(R[:2, 2], radial, atol=1e-15)  # the tool's z points away from the base
    np.testing.assert_allclose(marker_orientation(np.array([0.0, 0.3, 0.0])), ml.rotx(-np.pi / 2), atol=1e-15)


def test_a_letter_out_of_reach_is_named():
    far = Sheet(centre=np.array([0.0, 0.62, 0.0]), size=np.array([0.3, 0.2]))
    with pytest.raises(
        (ml.UnreachableError, ml.JointLimitError), match=r"letter .M. \(number 1\) of .MO. cannot be written"
    ):
        plan_writing("MO", sheet=far)


def test_pressing_ramps_in_with_the_pen_descent():
    plan = plan_writing("I", press=0.002)
    dz = np.abs(np.diff(plan.tip[:, 2]))
    assert dz.max() <= 0.03 * 0.01 + 1e-12  # no step larger than one sample of travel
    assert plan.tip[plan.pen_down, 2].max() == pytest.approx(Sheet.from_model().centre[2] - 0.002)


def test_plan_drawing_follows_a_polyline_and_refuses_bad_lines():
    from meiosis_lab.marker.writing import Sheet, plan_drawing

    sheet = Sheet.from_model()
    square = sheet.centre[:2] + np.array([[-1, -1], [1, -1], [1, 1], [-1, 1], [-1, -1]]) * 0.02
    plan = plan_drawing([square])
    assert np.allclose(plan.tip[plan.pen_down][:, 2], sheet.centre[2])
    from meiosis_lab.marker.ink import distance_to_strokes

    assert distance_to_strokes(plan.tip[plan.pen_down], [square]).max() < 1e-9
    p, _R = ml.fk(plan.q[plan.pen_down], tool="marker_tip")
    assert np.allclose(p, plan.tip[plan.pen_down], atol=1e-9)
    with pytest.raises(ml.InputError, match=r"line 1 must be .*shape \(n, 2\)"):
        plan_drawing([np.zeros(3)])
    with pytest.raises(ml.InputError, match="nothing to draw"):
        plan_drawing([])
    with pytest.raises(ml.MeiosisError, match="line 2 of the drawing leaves the sheet"):
        plan_drawing([square, square + [0.3, 0.0]])


def test_bad_arguments_name_what_is_wrong():
    for call, message in [
        (lambda: marker_orientation("0, 0.3"), "p must be a marker-tip point"),
        (lambda: marker_orientation([0.0, 0.3]), r"shape \(\.\.\., 3\)"),
        (lambda: text_strokes("ME", height="25 mm"), "height must be a letter height"),
        (lambda: text_strokes("ME", font="comic"), "font must be one of"),
        (lambda: plan_writing("ME", speed=0.0), r"speed must be a tip speed \[m/s\] in \(0"),
        (lambda: plan_writing("ME", origin=[0.0]), r"origin must be .* shape \(2,\)"),
        (lambda: plan_writing("ME", sheet="A4"), "sheet must be a Sheet"),
    ]:
        with pytest.raises(ml.InputError, match=message):
            call()


def test_a_text_with_nothing_to_draw_is_named():
    with pytest.raises(ml.InputError, match="has no letter the font 'futural' can draw"):
        plan_writing("\x1b")
