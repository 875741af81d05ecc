"""How a long run is cut into shards (the unit of resuming and of a Ray task): ``spans``."""

from __future__ import annotations

__all__ = ["spans"]


def spans(start: int, n: int, size: int) -> list[tuple[int, int]]:
    """``[start, n)`` cut at the multiples of ``size``, so that a resumed run's shards are the ones
    the first run would have written."""
    out = []
    while start < n:
        stop = min(n, (start // size + 1) * size)
        out.append((start, stop))
        start = stop
    return out
