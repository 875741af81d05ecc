"""How a long run is cut into shards (the unit of resuming and of a Ray task): ``spans``; and what a
run says when it cannot write them (a full disk): ``write_failed``."""

from __future__ import annotations

import errno

from .. import _core

__all__ = ["spans", "write_failed"]


def spans(start: int, n: int, size: int) -> list[tuple[int, int]]:
    """``[start, n)`` cut at the multiples of ``size``, so that a resumed run's shards are the ones
    the first run would have written."""
    out = []
    while start < n:
        stop = min(n, (start // size + 1) * size)
        out.append((start, stop))
        start = stop
    return out


def write_failed(out: str, partial: str, e: OSError) -> Exception:
    """The one-line error of a run whose output could not be written (``e``; a full disk above all):
    what went wrong, that the complete records are safe in ``partial``, and how to go on. Raise it
    ``from None``: the run's data is safe, a chain of tracebacks would only hide that."""
    full = e.errno in (errno.ENOSPC, errno.EDQUOT) or "No space left on device" in str(e)
    what = "the disk is full" if full else f"could not write ({e.strerror or e})"
    return _core.io_error(out, f"{what}; the complete records are kept in {partial}: "
                               f"{'free space' if full else 'fix that'}, then run the same command with --resume")
