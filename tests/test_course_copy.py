"""The working copy of the course (``meiosis-lab lab``): copied once, never over a student's edits,
and saved notebooks forget their live views so a reopened one says to run its cells again."""

import json
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.parse
import urllib.request

import nbformat
import pytest

from meiosis_lab import course
from meiosis_lab.cli import main

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _course_files():
    return sorted(
        p.relative_to(ROOT).as_posix()
        for part in course.PARTS
        for p in (ROOT / part).rglob("*")
        if p.is_file() and not course._SKIP_PARTS.intersection(p.parts)
    )


def test_first_copy_holds_every_lab_and_assignment(tmp_path):
    report = course.copy_course(tmp_path / "work", ROOT)
    assert sorted(report.added) == _course_files()
    assert (tmp_path / "work" / course.FIRST_LAB).read_bytes() == (ROOT / course.FIRST_LAB).read_bytes()
    assert any(name.startswith("assignments/") for name in report.added)


def test_pictures_in_subfolders_come_along_and_checkpoints_do_not(tmp_path):
    source = tmp_path / "course"
    shutil.copytree(ROOT / "notebooks", source / "notebooks")
    (source / "notebooks" / "img").mkdir(exist_ok=True)
    (source / "notebooks" / "img" / "arm_labelled.png").write_bytes(b"\x89PNG picture")
    (source / "notebooks" / ".ipynb_checkpoints").mkdir()
    (source / "notebooks" / ".ipynb_checkpoints" / "00_welcome-checkpoint.ipynb").write_text("{}")
    report = course.copy_course(tmp_path / "work", source)
    assert "notebooks/img/arm_labelled.png" in report.added
    assert (tmp_path / "work" / "notebooks" / "img" / "arm_labelled.png").read_bytes() == b"\x89PNG picture"
    assert not any(".ipynb_checkpoints" in name for name in report.added)


def test_a_students_edit_survives_and_untouched_files_follow_the_course(tmp_path):
    source, work = tmp_path / "course", tmp_path / "work"
    for part in course.PARTS:
        shutil.copytree(ROOT / part, source / part)
    course.copy_course(work, source)
    edited, untouched = work / course.FIRST_LAB, work / "notebooks" / "02_forward_kinematics.ipynb"
    edited.write_text(edited.read_text().replace("MEIOSIS", "MY ARM", 1))
    student_text = edited.read_text()
    # the course changes both files; a new lab appears
    for name in (course.FIRST_LAB, "notebooks/02_forward_kinematics.ipynb"):
        path = source / name
        path.write_text(path.read_text() + "\n")
    (source / "notebooks" / "99_new.ipynb").write_text("{}")

    report = course.copy_course(work, source)
    assert report.kept == [course.FIRST_LAB]
    assert report.updated == ["notebooks/02_forward_kinematics.ipynb"]
    assert report.added == ["notebooks/99_new.ipynb"]
    assert edited.read_text() == student_text
    assert untouched.read_text() == (source / "notebooks" / "02_forward_kinematics.ipynb").read_text()
    again = course.copy_course(work, source)
    assert (again.added, again.updated, again.kept) == ([], [], [course.FIRST_LAB])


def test_a_deleted_file_comes_back(tmp_path):
    course.copy_course(tmp_path, ROOT)
    (tmp_path / course.FIRST_LAB).unlink()
    assert course.copy_course(tmp_path, ROOT).added == [course.FIRST_LAB]


def test_bad_folders_are_clear_errors(tmp_path, capsys):
    with pytest.raises(course.CourseError, match="no course at"):
        course.copy_course(tmp_path / "work", tmp_path / "nowhere")
    (tmp_path / "afile").write_text("x")
    assert main(["lab", "--copy-only", "--folder", str(tmp_path / "afile")]) == 2
    assert "is a file" in capsys.readouterr().err


def test_the_working_copy_is_outside_gits_view():
    ignored = subprocess.run(["git", "check-ignore", "-q", "work/notebooks/00_welcome.ipynb"], cwd=ROOT)
    assert ignored.returncode == 0 or not (ROOT / ".git").exists()


def _live_notebook():
    nb = nbformat.v4.new_notebook()
    nb.metadata["widgets"] = {"application/vnd.jupyter.widget-state+json": {"state": {}}}
    widget = nbformat.v4.new_output(
        "display_data",
        data={
            course.WIDGET_VIEW: {"model_id": "abc", "version_major": 2, "version_minor": 0},
            "text/plain": "VBox(children=(FloatSlider(...),))",
        },
    )
    viewer = nbformat.v4.new_output(
        "display_data",
        data={
            "text/html": '<div><iframe src="http://127.0.0.1:7000/viewer" style=""></iframe></div>',
            "text/plain": "<IPython.core.display.HTML object>",
        },
    )
    static = nbformat.v4.new_output(
        "display_data", data={"text/html": '<div><iframe srcdoc="&lt;html&gt;" style=""></iframe></div>'}
    )
    text = nbformat.v4.new_output("stream", name="stdout", text="q1 = 30.0 deg\n")
    nb.cells = [
        nbformat.v4.new_code_cell("teach()", outputs=[text, widget]),
        nbformat.v4.new_code_cell("viewer.show()", outputs=[viewer]),
        nbformat.v4.new_code_cell("viewer.show(static=True)", outputs=[static]),
        nbformat.v4.new_markdown_cell("## Text"),
    ]
    return json.loads(nbformat.writes(nb))


def test_save_hook_replaces_live_views_by_a_rerun_note():
    model = {"type": "notebook", "content": _live_notebook()}
    course.forget_live_views(model=model, path="00_welcome.ipynb", contents_manager=None)
    cells = model["content"]["cells"]
    assert "widgets" not in model["content"]["metadata"]
    assert "".join(cells[0]["outputs"][0]["text"]) == "q1 = 30.0 deg\n"  # text stays
    for cell in cells[:2]:
        assert course.RERUN_NOTE in cell["outputs"][-1]["data"]["text/markdown"]
        assert not any(course.WIDGET_VIEW in o.get("data", {}) for o in cell["outputs"])
    assert "srcdoc" in "".join(cells[2]["outputs"][0]["data"]["text/html"])  # an embedded scene still works
    nbformat.validate(nbformat.reads(json.dumps(model["content"]), as_version=4))


def test_save_hook_leaves_other_files_alone():
    model = {"type": "file", "content": "print(1)\n"}
    course.forget_live_views(model=model)
    assert model == {"type": "file", "content": "print(1)\n"}


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for(url, token, seconds=60):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        try:
            request = urllib.request.Request(url, headers={"Authorization": f"token {token}"})
            with urllib.request.urlopen(request, timeout=5) as reply:
                return reply.status, json.loads(reply.read())
        except OSError:
            time.sleep(0.5)
    raise AssertionError(f"no answer from {url} in {seconds} s")


def start_lab(python, folder, port, token, cwd):
    """Start ``meiosis-lab lab --no-browser`` with ``python``; the caller stops it."""
    env = {
        "PATH": "/usr/bin:/bin",
        "HOME": str(folder.parent),
        "MUJOCO_GL": "egl",
        "JUPYTER_TOKEN": token,
        "JUPYTER_CONFIG_DIR": str(folder.parent / ".jupyter"),
    }
    return subprocess.Popen(
        [python, "-m", "meiosis_lab", "lab", "--no-browser", "--port", str(port), "--folder", str(folder)],
        cwd=cwd,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )


def save_through_server(base, token, path):
    """Save the live notebook at ``path`` through the server's contents API; read the file back."""
    body = json.dumps({"type": "notebook", "format": "json", "content": _live_notebook()}).encode()
    request = urllib.request.Request(
        f"{base}/api/contents/{path}",
        data=body,
        method="PUT",
        headers={"Authorization": f"token {token}", "Content-Type": "application/json"},
    )
    with urllib.request.urlopen(request, timeout=30) as reply:
        assert reply.status in (200, 201)


@pytest.mark.timeout(180)
def test_meiosis_lab_lab_serves_lab_00_on_loopback_and_saves_without_live_views(tmp_path):
    port, token, folder = _free_port(), "t0ken", tmp_path / "home" / "meiosis-lab"
    folder.parent.mkdir()
    server = start_lab(sys.executable, folder, port, token, cwd=tmp_path)
    try:
        base = f"http://127.0.0.1:{port}"
        status, model = _wait_for(f"{base}/api/contents/{course.FIRST_LAB}?content=0", token)
        assert status == 200 and model["name"] == "00_welcome.ipynb"
        with urllib.request.urlopen(
            f"{base}/?token={token}", timeout=30
        ) as reply:  # JupyterLab opens on lab 00
            assert urllib.parse.urlparse(reply.url).path == f"/lab/tree/{course.FIRST_LAB}"
        save_through_server(base, token, "notebooks/saved.ipynb")
        saved = json.loads((folder / "notebooks" / "saved.ipynb").read_text())
        assert course.RERUN_NOTE in json.dumps(saved) and course.WIDGET_VIEW not in json.dumps(saved)
        listening = subprocess.run(["ss", "-ltnH", f"sport = :{port}"], capture_output=True, text=True)
        if listening.returncode == 0:
            assert all("127.0.0.1:" in line for line in listening.stdout.splitlines() if line.strip())
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=30)
