"""The box one submission runs in: the command line of each backend, and which one to use.

- ``bwrap`` (bubblewrap, what Flatpak uses): new user, PID, network, IPC, UTS and mount
  namespaces; the system, Python and the kit read-only; a private ``/tmp``, ``/dev/shm`` and
  working folder (size-capped tmpfs); only ``/dev/null``, ``/dev/zero``, ``/dev/urandom``; no
  further user namespaces; its own session; killed with the grader (``--die-with-parent``).
- ``docker`` / ``podman`` (what otter-grader uses): the same run in a container of an image that
  has the kit installed (``--image``): no network, read-only root, all capabilities dropped, an
  unprivileged user, ``--pids-limit``, ``--memory`` and ``--cpus``.
- ``unsafe``: no box at all (only when the instructor asks for it with ``--unsafe``).

Every backend runs ``python /box/inbox.py`` (``inbox.py``, copied) in the box, whose folder
``/box`` holds the merged notebook and the channel's socket.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess
import sys

from ..errors import MeiosisError

__all__ = [
    "Spec",
    "BOX",
    "SOCKET",
    "detect",
    "bwrap_command",
    "bwrap_sources",
    "container_command",
    "inbox_command",
    "kit_folders",
    "BackendError",
]

BOX = "/box"  # the working folder inside every box
SOCKET = f"{BOX}/grader.sock"
BOX_FILES = ("merged.ipynb", "pytest.ini", "startup.py", "cache-ro", "site", "inbox.py")  # what the box reads
BOX_UID = 65534  # "nobody": the uid the grader drops to for its boxes when it runs as root


class BackendError(MeiosisError):
    """No usable box, or a backend that cannot run here."""


@dataclasses.dataclass(frozen=True)
class Spec:
    """What one box gets.

    Attributes:
        host: the submission's folder on the host (merged.ipynb, pytest.ini, the socket).
        env: the whole environment inside the box.
        memory_mb: memory of the whole box, tmpfs included [MiB].
        pids: most processes and threads at once.
        cpus: CPU cores' worth of time.
        tmp_mb: size of each private tmpfs (/tmp, /dev/shm, /box) [MiB].
        image: the container image (docker/podman only).
    """

    host: str
    env: dict
    memory_mb: int = 2048
    pids: int = 256
    cpus: float = 1.0
    tmp_mb: int = 256
    image: str = "meiosis-lab"


def inbox_command(python: str = sys.executable, folder: str = BOX) -> list:
    """The command every box runs (``inbox.py``, copied into its working folder)."""
    return [python, f"{folder}/inbox.py"]


def kit_folders() -> list:
    """Folders the box reads: Python's prefixes with their packages, the kit's package and model.

    The checkout around the kit (``instructor/``, ``tests/``, ``assignments/``) is not among them.
    """
    import meiosis_lab

    from ..model import model_path

    kit = os.path.dirname(os.path.realpath(meiosis_lab.__file__))
    models = os.path.dirname(os.path.realpath(model_path()))
    python = [sys.prefix, sys.base_prefix, sys.exec_prefix]
    packages = [
        p
        for p in sys.path
        if os.path.isabs(p) and os.path.isdir(p) and ("site-packages" in p or "dist-packages" in p)
    ]
    folders = [os.path.realpath(p) for p in python + packages] + [kit, models]
    system = ("/usr", "/lib", "/lib64", "/bin", "/sbin")
    return [f for f in dict.fromkeys(folders) if not f.startswith(system) or f in ("/usr",)]


def _etc_files() -> list:
    wanted = ("ld.so.cache", "ld.so.conf", "localtime", "nsswitch.conf", "hosts", "mime.types")
    return [f"/etc/{name}" for name in wanted if os.path.exists(f"/etc/{name}")]


def bwrap_command(spec: Spec, bwrap: str = "bwrap", staged=None) -> list:
    """The bubblewrap command line of one box (see the module's docstring).

    ``staged`` maps host paths the box's user cannot reach (a Python under ``/root``, say) to the
    places the grader bound them to, in a mount namespace of its own, before dropping to that
    user; the box sees them at their usual paths.
    """
    staged = staged or {}

    def bind(source, target, writable=False):
        return ["--bind" if writable else "--ro-bind", staged.get(source, source), target]

    size = str(spec.tmp_mb * 2**20)
    cmd = [
        bwrap,
        "--unshare-all",
        "--unshare-user",
        "--disable-userns",
        "--die-with-parent",
        "--new-session",
        "--clearenv",
        "--hostname",
        "box",
    ]
    # the private /tmp first: a kit or Python that lives under /tmp is bound on top of it below
    cmd += ["--size", size, "--tmpfs", "/tmp"] + bind("/usr", "/usr")
    for link in ("lib", "lib64", "bin", "sbin"):
        path = f"/{link}"
        if os.path.islink(path):
            cmd += ["--symlink", os.readlink(path), path]
        elif os.path.isdir(path):
            cmd += bind(path, path)
    for path in _etc_files():
        cmd += bind(path, path)
    for folder in kit_folders():
        if folder != "/usr":
            cmd += bind(folder, folder)
    cmd += bind(os.path.join(spec.host, "passwd"), "/etc/passwd")
    cmd += bind(os.path.join(spec.host, "group"), "/etc/group")
    cmd += ["--proc", "/proc", "--tmpfs", "/dev"]
    for device in ("null", "zero", "urandom"):
        cmd += ["--dev-bind", f"/dev/{device}", f"/dev/{device}"]
    cmd += [
        "--symlink",
        "/proc/self/fd",
        "/dev/fd",
        "--size",
        size,
        "--tmpfs",
        "/dev/shm",
        "--size",
        size,
        "--tmpfs",
        BOX,
    ]
    for name in BOX_FILES:
        cmd += bind(os.path.join(spec.host, name), f"{BOX}/{name}")
    cmd += bind(os.path.join(spec.host, "grader.sock"), SOCKET, writable=True) + ["--chdir", BOX]
    for key, value in sorted(spec.env.items()):
        cmd += ["--setenv", key, value]
    return cmd + ["--"] + inbox_command()


def bwrap_sources(spec: Spec) -> list:
    """The host paths ``bwrap_command`` binds (for the grader to open as descriptors)."""
    paths = ["/usr"] + [
        f"/{d}"
        for d in ("lib", "lib64", "bin", "sbin")
        if os.path.isdir(f"/{d}") and not os.path.islink(f"/{d}")
    ]
    paths += _etc_files() + [f for f in kit_folders() if f != "/usr"]
    paths += [os.path.join(spec.host, name) for name in ("passwd", "group", *BOX_FILES, "grader.sock")]
    return paths


def container_command(spec: Spec, engine: str = "docker") -> list:
    """The ``docker run`` / ``podman run`` command line of one box."""
    size = f"{spec.tmp_mb}m"
    cmd = [
        engine,
        "run",
        "--rm",
        "--init",
        "--network",
        "none",
        "--read-only",
        "--cap-drop",
        "ALL",
        "--security-opt",
        "no-new-privileges",
        "--user",
        f"{BOX_UID}:{BOX_UID}",
        "--pids-limit",
        str(spec.pids),
        "--memory",
        f"{spec.memory_mb}m",
        "--memory-swap",
        f"{spec.memory_mb}m",
        "--cpus",
        f"{spec.cpus:g}",
        "--ipc",
        "private",
        "--tmpfs",
        f"/tmp:rw,size={size}",
        "--tmpfs",
        f"/dev/shm:rw,size={size}",
        "--tmpfs",
        f"{BOX}:rw,size={size},uid={BOX_UID}",
        "--workdir",
        BOX,
    ]
    for name in BOX_FILES:
        cmd += ["--mount", f"type=bind,source={os.path.join(spec.host, name)},target={BOX}/{name},readonly"]
    cmd += ["--mount", f"type=bind,source={os.path.join(spec.host, 'grader.sock')},target={SOCKET}"]
    for key, value in sorted(spec.env.items()):
        cmd += ["--env", f"{key}={value}"]
    return cmd + [spec.image] + inbox_command("python")


def _works(command: list) -> bool:
    try:
        return (
            subprocess.run(
                command,
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                timeout=20,
            ).returncode
            == 0
        )
    except (OSError, subprocess.TimeoutExpired):
        return False


def detect(wanted: str = "auto") -> str:
    """The backend to use: ``wanted`` if it works here, or for ``auto`` the first that does of
    bwrap, podman, docker; raises ``BackendError`` saying what is missing."""
    probes = {
        "bwrap": ["bwrap", "--unshare-all", "--ro-bind", "/", "/", "true"],
        "podman": ["podman", "info"],
        "docker": ["docker", "info"],
    }
    if wanted == "unsafe":
        return "unsafe"
    order = list(probes) if wanted == "auto" else [wanted]
    for name in order:
        if name not in probes:
            raise BackendError(f"unknown backend {name!r}: use auto, bwrap, podman, docker or unsafe.")
        if shutil.which(name) and _works(probes[name]):
            return name
    raise BackendError(
        f"no box to grade in ({', '.join(order)} not usable here). Install bubblewrap "
        f"(Debian/Ubuntu: apt-get install bubblewrap) or run a Docker/Podman engine. Grading with "
        f"--unsafe runs every notebook as you, with your files, network and terminal: a submission "
        f"could then read or change your files, the other submissions and the grades."
    )
