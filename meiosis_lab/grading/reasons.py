"""Short, plain reasons from nbval's messages: what a student and an instructor should read."""

from __future__ import annotations

import re

__all__ = ["cell_reason", "earlier_reason", "run_reason"]

_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
_EXCEPTION = re.compile(r"^([A-Za-z_][\w.]*(?:Error|Exception|Interrupt|Exit)\b.*)$", re.M)


def _clean(text: str) -> str:
    return _ANSI.sub("", text or "")


def cell_reason(message: str) -> str:
    """One line that says why nbval failed a check cell."""
    text = _clean(message)
    timeout = re.search(r"Timeout of ([\d.]+) seconds exceeded", text)
    if timeout and "Failed to interrupt" in text:
        return f"the cell ran longer than {float(timeout.group(1)):g} s or crashed the kernel"
    if timeout:
        return f"the cell ran longer than {float(timeout.group(1)):g} s (an endless loop?)"
    if re.search(r"[Kk]ernel (is )?(dead|died)|DeadKernel|Kernel dead|kernel.*not alive", text):
        return "the kernel died (the notebook crashed or ran out of memory)"
    if "Timed out waiting for idle kernel" in text:
        return "the kernel stopped answering"
    if "outputs differ" in text:
        printed = [
            line.strip()[1:].strip()
            for line in text.splitlines()
            if line.strip().startswith("-") and not line.strip().startswith("---")
        ]
        return f"printed: {printed[0][:300]}" if printed else "the check printed something else than PASS"
    errors = _EXCEPTION.findall(text)
    if errors:
        return f"the check cell raised {errors[-1].strip()[:300]}"
    first = next((line.strip() for line in text.splitlines() if line.strip()), "")
    return f"the check cell failed: {first[:300]}" if first else "the check cell failed"


def earlier_reason(cells: dict, number: int, labels: dict) -> str:
    """Why check cell ``number`` failed after nbval saw an earlier cell time out."""
    for k in sorted(cells):
        if k < number and cells[k] and "Timeout of" in _clean(cells[k]):
            return f"did not pass after {labels.get(k, f'cell {k}')}: {cell_reason(cells[k])}"
    return "did not pass after an earlier cell timed out"


def run_reason(outcome) -> str:
    """Why a check cell has no result at all (the notebook did not get that far)."""
    from .sandbox import TIMED_OUT

    if outcome.status == TIMED_OUT:
        return "the notebook ran out of time before this check (an endless loop?)"
    tail = _clean(outcome.log)
    if "MemoryError" in tail:
        return "the notebook ran out of memory before this check"
    return f"the notebook stopped before this check (nbval exit status {outcome.status})"
