"""The one way between a box and the grader: a Unix socket, one JSON line per message.

Inside the box (``$MEIOSIS_GRADING_CHANNEL`` names the socket) a check asks the grader for its
inputs, calls the student's function on them and sends back what it returned; the grader judges
those outputs with its own reference and answers with the verdict line the check prints. So the
seed never enters the box, only the inputs of the check being run do, and a result counts only
if it came back for inputs the grader drew and sent at that moment.

Outside, ``Server`` answers one box: it draws each check's inputs from the student's seed,
records the judged outputs, and keeps the box's JUnit report (capped).
"""

from __future__ import annotations

import base64
import json
import os
import pickle
import socket
import threading

from .core import CHECKS, INCOMPLETE, verdict_pass

__all__ = ["CHANNEL_ENV", "MAX_MESSAGE", "MAX_REPORT", "connected", "inputs", "verdict", "Server"]

CHANNEL_ENV = "MEIOSIS_GRADING_CHANNEL"
MAX_MESSAGE = 8_000_000  # bytes of one message from a box
MAX_REPORT = 2_000_000  # bytes of a box's report.xml (inbox.py sends at most this)
MAX_CONNECTIONS = 200


def connected() -> bool:
    """True inside a grading box (the channel's socket is set)."""
    return bool(os.environ.get(CHANNEL_ENV))


def _ask(message: dict) -> dict:
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as sock:
        sock.settimeout(120)
        sock.connect(os.environ[CHANNEL_ENV])
        sock.sendall(json.dumps(message).encode() + b"\n")
        with sock.makefile("rb") as stream:
            answer = json.loads(stream.readline() or b"{}")
    if "error" in answer:
        raise RuntimeError(f"the grader refused: {answer['error']}")
    return answer


def inputs(check: str) -> list:
    """(box) The argument tuples of ``check`` for this student, from the grader."""
    return pickle.loads(base64.b64decode(_ask({"op": "inputs", "check": check})["inputs"]))


def verdict(check: str, outputs: list, line: str | None) -> str:
    """(box) Send the outputs (and the local failure line, if any); the grader's verdict line."""
    try:
        return str(_ask({"op": "outputs", "check": check, "outputs": outputs, "line": line})["verdict"])
    except (ValueError, TypeError, OSError) as error:  # NaN-free JSON, a size the grader takes
        return f"{check}: the results could not be sent to the grader ({type(error).__name__})"


class Server:
    """The grader's end for one box: draws inputs, judges outputs, keeps the report.

    Attributes:
        records: check name -> ``{"outputs", "verdict", "wrong"}`` of the last outputs judged.
        report: the box's report.xml text, or ``None``.
    """

    def __init__(self, path: str, seed: int, names, uid: int | None = None, mode: int = 0o600):
        self.path, self.seed, self.names = path, seed, set(names)
        self.records: dict[str, dict] = {}
        self.report: str | None = None
        self._lock = threading.Lock()
        self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self._sock.bind(path)
        if uid is not None:
            os.chown(path, uid, uid)
        os.chmod(path, mode)  # 0o666 for a container's user; the folder around it stays private
        self._sock.listen(8)
        self._sock.settimeout(0.5)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()

    def _serve(self):
        count = 0
        while not self._stop.is_set() and count < MAX_CONNECTIONS:
            try:
                conn, _ = self._sock.accept()
            except (TimeoutError, OSError):
                continue
            count += 1
            threading.Thread(target=self._answer, args=(conn,), daemon=True).start()

    def _answer(self, conn):
        with conn:
            try:
                conn.settimeout(30)
                with conn.makefile("rb") as stream:
                    line = stream.readline(MAX_MESSAGE + 1)
                if len(line) > MAX_MESSAGE:
                    reply = {"error": f"message larger than {MAX_MESSAGE // 1_000_000} MB"}
                else:
                    reply = self.handle(json.loads(line))
                conn.sendall(json.dumps(reply).encode() + b"\n")
            except (OSError, ValueError, TypeError, AttributeError, RecursionError):
                return

    def handle(self, message: dict) -> dict:
        """The reply to one message (also used directly by tests)."""
        op, name = message.get("op"), message.get("check")
        if op == "report":
            with self._lock:
                self.report = str(message.get("xml", ""))[:MAX_REPORT]
            return {"ok": True}
        if not isinstance(name, str) or name not in self.names:
            return {"error": f"no check {str(name)[:40]!r} in this assignment"}
        check = CHECKS[name]
        if op == "inputs":
            return {"inputs": base64.b64encode(pickle.dumps(check.inputs(self.seed))).decode()}
        if op != "outputs":
            return {"error": "unknown request"}
        outputs = message.get("outputs")
        earned, wrong = check.score(self.seed, outputs)
        local = message.get("line")
        if wrong is None:
            line = verdict_pass(name, check.points)
        elif 0 < earned < check.points:  # partly right (a judge's Partial): the grader's own points
            line = f"{name}: {wrong}: {earned}/{check.points} points"
        elif (
            wrong == INCOMPLETE
            and isinstance(local, str)
            and local.startswith(f"{name}: ")
            and not local.startswith(verdict_pass(name, check.points))
        ):
            line = (
                local.splitlines()[0][:400] if local.strip() else f"{name}: {wrong}: 0/{check.points} points"
            )
        else:
            line = f"{name}: {wrong}: 0/{check.points} points"
        with self._lock:
            self.records[name] = {"outputs": outputs, "verdict": line, "wrong": wrong, "earned": earned}
        return {"verdict": line}

    def close(self):
        self._stop.set()
        self._thread.join(timeout=5)
        self._sock.close()
        try:
            os.unlink(self.path)
        except OSError:
            pass
