"""The one progress bar of the tools (benchmark, generate, Minari export): tqdm on stderr when it is
installed, else a counter line; nothing when disabled."""

from __future__ import annotations

import sys
import time
from typing import Any

__all__ = ["Progress"]


class Progress:
    """Episodes done out of ``total`` (``done`` of them before this run: a resumed run)."""

    def __init__(self, total: int, enabled: bool, done: int = 0):
        self.total, self.done, self.enabled, self.t0 = total, done, enabled, time.monotonic()
        self._bar: Any = None
        if enabled:
            try:
                from tqdm import tqdm

                self._bar = tqdm(total=total, initial=done, unit="ep", file=sys.stderr, leave=False)
            except ImportError:
                pass

    def update(self, n: int, label: str = "") -> None:
        self.done += n
        if not self.enabled:
            return
        if self._bar is not None:
            if label:
                self._bar.set_description(label)
            self._bar.update(n)
        else:
            prefix = f"{label:32s} " if label else ""
            print(f"\r{prefix}{self.done}/{self.total} episodes", end="", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
        elif self.enabled:
            print(file=sys.stderr)
