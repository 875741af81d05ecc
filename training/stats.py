"""Statistics over training seeds: the interquartile mean with rliable's 95 % stratified-bootstrap
interval (:func:`iqm_ci`, reproducible: :func:`rliable_seeded`) and a mean with its normal 95 %
interval (:func:`interval`). Importable by name (``from training.stats import iqm_ci``); rliable
comes with ``pip install ".[stats]"``."""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from contextlib import contextmanager

import numpy as np

__all__ = ["iqm_ci", "interval", "rliable_seeded"]


@contextmanager
def rliable_seeded(seed: int = 0):
    """Around a call of rliable's bootstrap: numpy's global generator seeded with ``seed`` (and
    restored after), since rliable 1.2's ``StratifiedBootstrap`` draws its resamples from it and
    ignores the ``random_state`` it passes on; and quiet about that ``random_state``, which arch 7
    deprecates (a FutureWarning per call)."""
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", category=FutureWarning, module=r"arch\..*")
            yield
    finally:
        np.random.set_state(state)


def iqm_ci(values: Sequence[float], reps: int, seed: int = 0) -> tuple[float, float, float]:
    """IQM over runs of one value per run, with rliable's 95 % stratified-bootstrap interval."""
    from rliable import library as rly
    from rliable import metrics as rm

    v = np.asarray([x for x in values if not math.isnan(x)], dtype=float)
    if v.size == 0:
        return math.nan, math.nan, math.nan
    if v.size == 1 or np.all(v == v[0]):
        return float(v[0]), float(v[0]), float(v[0])
    with rliable_seeded(seed):
        est, ci = rly.get_interval_estimates(
            {"m": v[:, None]}, lambda s: np.array([rm.aggregate_iqm(s)]), reps=reps,
            random_state=np.random.RandomState(seed),
        )
    return float(est["m"][0]), float(ci["m"][0, 0]), float(ci["m"][1, 0])


def interval(xs: Sequence[float]) -> str:
    """``mean ± half-width`` of the normal 95 % interval of the mean (1.96 standard errors)."""
    a = np.asarray(xs, float)
    half = 1.96 * a.std(ddof=1) / math.sqrt(len(a)) if len(a) > 1 else float("nan")
    return f"{a.mean():.2f} ± {half:.2f}"
