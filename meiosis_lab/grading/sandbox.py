"""Run one merged notebook in its own box and bring back what nbval and the checks said.

``run`` prepares the submission's host folder, opens the channel (``channel.Server``), makes the
box's control group (``cgroups``), starts the backend's command (``box``) in a new session with
no terminal (stdin ``/dev/null``, output into a pipe of which only the tail is kept), as an
unprivileged user when the grader is root, waits at most the wall-clock budget, then kills the
whole box at once and removes its group. Nothing of a submission survives its run.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
import signal
import subprocess
import sys
import threading
import xml.etree.ElementTree as ET

from ..errors import MeiosisError
from . import box, cgroups
from .channel import Server

__all__ = ["Outcome", "TIMED_OUT", "run", "box_environment"]

TIMED_OUT = 124  # the status of a run whose wall-clock budget ran out
_PR_SET_PDEATHSIG, _PR_SET_DUMPABLE = 1, 4
_CLONE_NEWNS, _MS_BIND, _MS_REC, _MS_PRIVATE = 0x00020000, 4096, 16384, 1 << 18
_TAIL = 4000


@dataclasses.dataclass
class Outcome:
    """What nbval and the grader's channel said about one notebook.

    Attributes:
        cells: code-cell number -> ``None`` if it passed, else nbval's message.
        status: the box's exit status, or ``TIMED_OUT``.
        log: the tail of the box's output (for the instructor).
        records: check name -> the outputs the grader judged and its verdict.
        limited: how the box was limited (``"cgroup v1"``, ``"cgroup v2"``, ``"rlimits"``, ...).
    """

    cells: dict
    status: int
    log: str
    records: dict = dataclasses.field(default_factory=dict)
    limited: str = ""


def box_environment(base: str, cell_timeout: float, stem: str) -> dict:
    """The whole environment inside a box whose working folder is ``base``, grading ``stem``."""
    env = {
        "PATH": "/usr/bin:/bin",
        "LANG": "C.UTF-8",
        "HOME": base,
        "TMPDIR": "/tmp" if base == box.BOX else f"{base}/tmp",
        "IPYTHONDIR": f"{base}/ipython",
        "JUPYTER_RUNTIME_DIR": f"{base}/runtime",
        "JUPYTER_CONFIG_DIR": f"{base}/jupyter",
        "JUPYTER_DATA_DIR": f"{base}/jupyter",
        "MPLCONFIGDIR": f"{base}/mpl",
        "MPLBACKEND": "Agg",
        "MEIOSIS_CACHE_DIR": f"{base}/cache",
        "PYTHONDONTWRITEBYTECODE": "1",
        "OMP_NUM_THREADS": "1",
        "OPENBLAS_NUM_THREADS": "1",
        "MKL_NUM_THREADS": "1",
        "PYDEVD_DISABLE_FILE_VALIDATION": "1",
        "MUJOCO_GL": "egl",
        "MEIOSIS_GRADING_CHANNEL": f"{base}/grader.sock",
        "MEIOSIS_GRADING_CELL_TIMEOUT": f"{cell_timeout:g}",
        "PYTHONPATH": f"{base}/site",
        "MEIOSIS_GRADING_ASSIGNMENT": stem,
    }
    return env


def _prepare(host: str, merged: str, stem: str, uid) -> None:
    """Write what the box reads into ``host``; hand the folder to ``uid`` (when root)."""
    from ..codegen import cache_dir

    with open(os.path.join(host, "merged.ipynb"), "w", encoding="utf-8") as stream:
        stream.write(merged)
    with open(os.path.join(host, "pytest.ini"), "w") as stream:
        stream.write("[pytest]\n")
    with open(os.path.join(host, "startup.py"), "w") as stream:
        stream.write(f"from meiosis_lab.grading import forbidden as _f\n_f.lock({stem!r})\ndel _f\n")
    here = os.path.dirname(__file__)
    shutil.copy(os.path.join(here, "inbox.py"), os.path.join(host, "inbox.py"))
    os.mkdir(os.path.join(host, "site"))
    shutil.copy(os.path.join(here, "sitelock.py"), os.path.join(host, "site", "sitecustomize.py"))
    with open(os.path.join(host, "site", "rfc3987_syntax.py"), "w") as stream:  # jsonschema's optional IRI
        stream.write('raise ImportError("not needed to grade")\n')  # grammar: ~5 s of nbval's start-up
    with open(os.path.join(host, "passwd"), "w") as stream:
        stream.write(f"student:x:{box.BOX_UID}:{box.BOX_UID}:student:{box.BOX}:/bin/false\n")
    with open(os.path.join(host, "group"), "w") as stream:
        stream.write(f"student:x:{box.BOX_UID}:\n")
    os.mkdir(os.path.join(host, "cache-ro"))
    os.mkdir(os.path.join(host, "tmp"))  # TMPDIR of an unboxed run (a box has its own /tmp)
    for source in cache_dir().glob("meiosis_*.py"):
        shutil.copy2(source, os.path.join(host, "cache-ro", source.name))
    if uid is not None:
        for folder, _dirs, files in os.walk(host):
            os.chown(folder, uid, uid)
            for name in files:
                os.chown(os.path.join(folder, name), uid, uid)


def _reachable(path: str, uid: int) -> bool:
    """Whether ``uid`` (not the owner, in no group) can reach ``path`` through its folders."""
    parts = os.path.abspath(path).split(os.sep)
    for depth in range(1, len(parts)):
        folder = os.sep.join(parts[:depth]) or os.sep
        info = os.stat(folder)
        if info.st_uid != uid and not info.st_mode & 0o001:
            return False
    return True


def _staging(host: str, sources, uid) -> dict:
    """Places in ``host`` for the sources ``uid`` cannot reach (bound there by ``_child_setup``)."""
    if uid is None:
        return {}
    staged = {}
    for number, source in enumerate(p for p in sources if not _reachable(p, uid)):
        target = os.path.join(host, "mnt", str(number))
        os.makedirs(os.path.dirname(target), exist_ok=True)
        if os.path.isdir(source):
            os.mkdir(target)
        else:
            open(target, "w").close()
        staged[source] = target
    return staged


def _bind_staged(staged: dict) -> None:
    """(in the child, as root) A private mount namespace with each staged source bound in place."""
    import ctypes

    libc = ctypes.CDLL(None, use_errno=True)
    if libc.unshare(_CLONE_NEWNS) != 0 or libc.mount(None, b"/", None, _MS_REC | _MS_PRIVATE, None) != 0:
        raise OSError(ctypes.get_errno(), "cannot make a private mount namespace")
    for source, target in staged.items():
        if libc.mount(os.fsencode(source), os.fsencode(target), None, _MS_BIND | _MS_REC, None) != 0:
            raise OSError(ctypes.get_errno(), f"cannot bind {source}")


def _child_setup(group, uid, memory_mb: int, pids: int, cpu: float, staged=None):
    """The ``preexec_fn`` of the box (as root, before exec): join the group, bind what the box's
    user cannot reach, drop to ``uid``. ``resource`` is Unix-only: imported here, in the child,
    so the module imports on every platform."""

    def apply():
        import ctypes
        import resource

        if group is not None:
            group.join()
        if staged:
            _bind_staged(staged)
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        resource.setrlimit(resource.RLIMIT_CPU, (int(cpu), int(cpu) + 5))
        if group is None:  # no control group: per-process limits are all there is
            memory = int(memory_mb) * 2**20
            resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
            resource.setrlimit(resource.RLIMIT_FSIZE, (200 * 2**20, 200 * 2**20))
            resource.setrlimit(resource.RLIMIT_NPROC, (pids, pids))
        if uid is not None:
            os.setgroups([])
            os.setgid(uid)
            os.setuid(uid)
            libc = ctypes.CDLL(None)
            libc.prctl(_PR_SET_DUMPABLE, 1, 0, 0, 0)  # so bwrap may read its own /proc/self/fd
        ctypes.CDLL(None).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)

    return apply


def _keep_tail(stream, tail: list):
    while True:
        chunk = stream.read(65536)
        if not chunk:
            return
        tail[0] = (tail[0] + chunk)[-_TAIL:]


def run(
    host: str,
    merged: str,
    stem: str,
    seed: int,
    names,
    backend: str,
    limits,
    name: str,
    image: str = "meiosis-lab",
) -> Outcome:
    """Grade one merged notebook (its JSON text) in a box; the outcome.

    Args:
        host: an empty folder of the grader's for this submission (removed by the caller).
        merged: the merged notebook, as JSON text.
        stem: the assignment (its forbidden callables are hidden in the box).
        seed: the student's seed (stays in the grader).
        names: the checks of the assignment.
        backend: ``bwrap``, ``docker``, ``podman`` or ``unsafe``.
        limits: ``grader.Limits``.
        name: a unique, safe name of this run (its control group is named after it).
        image: the container image (docker/podman).
    """
    if os.name != "posix":
        raise MeiosisError(
            f"grading in a box needs Linux or macOS (process limits, a private mount "
            f"namespace, a Unix socket); this is {sys.platform}. Grade on a Linux machine, "
            f"or in the course's container."
        )
    root = os.geteuid() == 0
    uid = box.BOX_UID if root and backend == "bwrap" else None  # --unsafe runs as you, as it says
    _prepare(host, merged, stem, uid)
    container = backend in ("docker", "podman")
    server = Server(os.path.join(host, "grader.sock"), seed, names, uid, 0o666 if container else 0o600)
    group, limited = None, "rlimits"
    if backend in ("bwrap", "unsafe"):
        try:
            group = cgroups.Group.create(name, limits.pids, limits.memory_mb * 2**20, limits.cpus)
            limited = f"cgroup {group.version}" if group else "rlimits"
        except OSError:
            group = None
    spec = box.Spec(
        host=host,
        env=box_environment(box.BOX, limits.cell_timeout, stem),
        memory_mb=limits.memory_mb,
        pids=limits.pids,
        cpus=limits.cpus,
        tmp_mb=limits.tmp_mb,
        image=image,
    )
    staged = {}
    if backend == "bwrap":
        staged = _staging(host, box.bwrap_sources(spec), uid)
        command, cwd = box.bwrap_command(spec, staged=staged), host
    elif backend in ("docker", "podman"):
        command, cwd, limited = box.container_command(spec, backend), host, backend
    else:
        command, cwd = box.inbox_command(folder=host), host
        spec = dataclasses.replace(spec, env=box_environment(host, limits.cell_timeout, stem))
    tail, status, process, reader = [b""], None, None, None
    try:
        process = subprocess.Popen(
            command,
            cwd=cwd,
            env=spec.env if backend == "unsafe" else {"PATH": os.environ.get("PATH", "/usr/bin:/bin")},
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            start_new_session=True,
            close_fds=True,
            preexec_fn=_child_setup(group, uid, limits.memory_mb, limits.pids, limits.wall, staged),
        )
        reader = threading.Thread(target=_keep_tail, args=(process.stdout, tail), daemon=True)
        reader.start()
        status = process.wait(timeout=limits.wall)
    except subprocess.TimeoutExpired:
        status = TIMED_OUT
    finally:
        _kill(process, group)
        if reader is not None:
            reader.join(timeout=5)
        server.close()
    return Outcome(
        parse_report(server.report), status, tail[0].decode("utf-8", "replace"), dict(server.records), limited
    )


def _kill(process, group) -> None:
    """Kill the whole box: its control group at once, its session, then reap it."""
    if group is not None:
        group.kill()
    if process is not None:
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except OSError:
            pass
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            pass
    if group is not None:
        group.kill()
        group.remove()


def parse_report(text) -> dict:
    """``{cell number: None | message}`` from a JUnit XML text (empty if there is none or it is
    not plain XML: a document type, with its entities, is refused)."""
    if not text or "<!DOCTYPE" in text or "<!ENTITY" in text:
        return {}
    try:
        root = ET.fromstring(text)
    except ET.ParseError:
        return {}
    cells = {}
    for case in root.iter("testcase"):
        label = case.get("name", "")
        if not label.startswith("Cell "):
            continue
        problem = next((c for c in case if c.tag in ("failure", "error", "skipped")), None)
        message = None
        if problem is not None:
            message = ((problem.get("message") or "") + "\n" + (problem.text or "")).strip()[:5000]
        try:
            cells[int(label.split()[1])] = message
        except (IndexError, ValueError):
            continue
    return cells


if __name__ == "__main__":
    sys.exit("run the grader with: meiosis-lab grade")
