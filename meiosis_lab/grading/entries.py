"""What is in a folder of submissions: one entry per name, regular files only, each with a reason.

A regular file ``alice.ipynb`` is Alice's; so is a folder ``alice/`` holding one notebook (or one
named like the assignment). Nothing is followed or opened that is not a regular file: symbolic
links (to a classmate, to a solved notebook, dangling), FIFOs, sockets and devices get a row with
the reason, as do hidden entries, other files and two entries for one student.
"""

from __future__ import annotations

import os
import stat

from .names import display_name

__all__ = ["find_submissions", "open_regular"]

_KIND = {
    stat.S_IFIFO: "a FIFO (named pipe)",
    stat.S_IFSOCK: "a socket",
    stat.S_IFCHR: "a device",
    stat.S_IFBLK: "a device",
    stat.S_IFLNK: "a symbolic link",
}


def _kind(mode: int) -> str:
    return _KIND.get(stat.S_IFMT(mode), "not a regular file")


def open_regular(path) -> int:
    """A read-only descriptor of ``path`` if it is a regular file (never following a link, never
    blocking on a FIFO); ``OSError`` otherwise."""
    fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise OSError(f"{display_name(os.fsdecode(path))} is not a regular file")
    return fd


def _in_folder(folder: str, assignment: str) -> tuple[str | None, str | None]:
    """(notebook path or None, problem) of a student's folder."""
    try:
        names = sorted(os.listdir(folder))
    except OSError as error:
        return None, f"the folder cannot be read ({error.strerror})"
    books: list[tuple[str, int]] = []
    odd: list[tuple[str, int]] = []
    for name in names:
        if not name.endswith(".ipynb") or name.startswith("."):
            continue
        mode = os.lstat(os.path.join(folder, name)).st_mode
        (books if stat.S_ISREG(mode) else odd).append((name, mode))
    named = [n for n, _ in books if n == f"{assignment}.ipynb"]
    if named or len(books) == 1:
        return os.path.join(folder, (named or [books[0][0]])[0]), None
    if not books and odd:
        name, mode = odd[0]
        return (
            None,
            f"{display_name(name)} in the folder is {_kind(mode)}: not followed; hand in the notebook itself",
        )
    if not books:
        return None, "no notebook in the folder"
    return None, f"{len(books)} notebooks in the folder and none named {assignment}.ipynb"


def find_submissions(folder, assignment: str) -> list:
    """``(student, notebook path or None, problem)`` for every entry of ``folder``, sorted.

    ``student`` is printable text (undecodable bytes and control characters escaped).
    """
    folder = os.fspath(folder)
    found: list[tuple[str, str, str | None, str | None]] = []
    for raw in sorted(os.listdir(folder), key=os.fsencode):
        path = os.path.join(folder, raw)
        name = display_name(raw)
        mode = os.lstat(path).st_mode
        key, notebook, problem = name, None, None  # student, notebook path, what is wrong
        if raw.startswith("."):
            problem = (
                "a hidden entry (its name starts with a dot): not graded; rename it if it is a submission"
            )
        elif stat.S_ISDIR(mode):
            notebook, problem = _in_folder(path, assignment)
        elif not stat.S_ISREG(mode):
            problem = f"{_kind(mode)}: not followed or read; hand in the notebook itself"
        elif raw.endswith(".ipynb"):
            key, notebook = display_name(raw[: -len(".ipynb")]), path
        else:
            problem = "not a notebook (.ipynb): not graded"
        found.append((key, name + ("/" if stat.S_ISDIR(mode) else ""), notebook, problem))
    keys = [key for key, *_ in found]
    rows: list[tuple[str, str | None, str | None]] = []
    for key, shown, notebook, problem in found:
        if keys.count(key) > 1:
            others = ", ".join(s for k, s, *_ in found if k == key)
            rows.append(
                (shown, None, f"two entries for {key} ({others}): graded neither; keep one and grade again")
            )
        else:
            rows.append((key, notebook, problem))
    return rows
