"""The labelled drawing of the arm: it is drawn from the model, so an edited length is drawn too."""

import pathlib
import shutil

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import meiosis_lab as ml
from meiosis_lab import figures
from meiosis_lab.model import model_path

COMMITTED = pathlib.Path(__file__).resolve().parents[1] / "notebooks" / "img" / "arm_labelled.png"


def _texts(fig) -> list:
    return [t.get_text() for t in fig.findobj(matplotlib.text.Text)]


def test_the_drawing_regenerates_with_the_model_lengths(tmp_path):
    out = tmp_path / "img" / "arm.png"
    assert figures.main(["--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and 20_000 < out.stat().st_size < 200_000
    fig = figures.arm_labelled()
    texts = " ".join(_texts(fig))
    plt.close(fig)
    for name, value in ml.load_model().lengths.items():
        assert f"{name} = {value * 1e3:.1f} mm" in texts
    for joint in range(1, 7):
        assert f"joint {joint}:" in texts
    assert "approach axis" in texts and "jaws' axis" in texts and "[x, y, z, roll, pitch, yaw]" in texts
    assert "q[0] .. q[5]" in texts


def test_an_edited_length_changes_the_label(tmp_path):
    folder = tmp_path / "meiosis"
    shutil.copytree(pathlib.Path(model_path()).parent, folder)
    xml = folder / pathlib.Path(model_path()).name
    text = xml.read_text()
    assert '<body name="link3" pos="0 0.25 0">' in text
    xml.write_text(text.replace('<body name="link3" pos="0 0.25 0">', '<body name="link3" pos="0 0.27 0">'))
    edited = ml.load_model(str(xml))
    assert figures.link_labels(edited)["l2"] == "l2 = 270.0 mm"
    fig = figures.arm_labelled(tmp_path / "edited.png", model=edited)
    texts = _texts(fig)
    plt.close(fig)
    assert "l2 = 270.0 mm" in texts and "l2 = 250.0 mm" not in texts
    assert figures.main(["--out", str(tmp_path / "cli.png"), "--model", str(xml)]) == 0


def test_the_committed_drawing_is_small_enough():
    assert COMMITTED.exists(), "run python -m meiosis_lab.figures"
    assert COMMITTED.stat().st_size < 200_000
