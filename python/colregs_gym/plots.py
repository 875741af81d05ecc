"""Matplotlib figures for the benchmark and the thesis reproduction (``pip install colregs-gym[plot]``).

Plots use east as the horizontal axis and north as the vertical one, so the pictures read like a chart.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .episode import Episode  # noqa: E402

__all__ = ["plot_tracks", "benchmark_plots", "METHOD_COLOURS"]

METHOD_COLOURS = {
    "los": "0.45",
    "vo:thesis": "tab:orange",
    "vo:improved": "tab:red",
    "sbg:thesis": "tab:blue",
    "sbg:improved": "tab:purple",
}
#: Other methods (a trained model, a custom policy), in the order they appear.
EXTRA_COLOURS = ("black", "tab:cyan", "tab:pink", "tab:olive")
TARGET_COLOURS = ("tab:green", "tab:brown", "tab:olive", "tab:cyan", "tab:pink")


def plot_tracks(ax: Any, eps: Sequence[Episode], title: str = "", legend: bool = False) -> None:
    """Own-ship tracks of several methods on one scenario, with the targets' tracks (from the first)."""
    ref = eps[0]
    wps = np.array(ref.scenario.data["own_ship"]["waypoints_m"])
    ax.plot(wps[:, 1], wps[:, 0], ":", color="0.6", lw=1)
    ax.plot(wps[:, 1], wps[:, 0], "o", mfc="none", color="0.6", ms=4)
    for i, tr in enumerate(ref.targets):
        c = TARGET_COLOURS[i % len(TARGET_COLOURS)]
        ax.plot(tr[:, 1], tr[:, 0], "--", color=c, lw=1)
        ax.plot(tr[0, 1], tr[0, 0], ">", color=c, ms=4)
    extra = 0
    for ep in eps:
        colour = METHOD_COLOURS.get(ep.policy)
        if colour is None:
            colour = EXTRA_COLOURS[extra % len(EXTRA_COLOURS)]
            extra += 1
        ax.plot(ep.own[:, 1], ep.own[:, 0], color=colour, lw=1.2, label=ep.policy)
        if ep.collision:
            ax.plot(ep.own[-1, 1], ep.own[-1, 0], "x", color=colour, ms=7, mew=2)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(title, fontsize=8)
    ax.tick_params(labelsize=6)
    if legend:
        ax.legend(fontsize=6, loc="best")


def benchmark_plots(result: dict[str, Any], out_dir: str) -> list[str]:
    """A grid of trajectories per suite and the score distributions per method."""
    written = []
    methods = result["methods"]
    for suite in result["suites"]:
        per_method = [result["episodes"][(suite, m)] for m in methods]
        n = len(per_method[0])
        shown = min(n, 25)
        cols = min(5, shown)
        rows = math.ceil(shown / cols)
        fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows), squeeze=False)
        for k in range(rows * cols):
            ax = axes[k // cols][k % cols]
            if k >= shown:
                ax.axis("off")
                continue
            plot_tracks(ax, [eps[k] for eps in per_method], per_method[0][k].scenario.name, legend=(k == 0))
        fig.suptitle(f"{suite}: own-ship tracks (x = collision)", fontsize=10)
        fig.tight_layout()
        path = os.path.join(out_dir, f"tracks_{suite}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    rows = result["rows"]
    fig, axes = plt.subplots(1, len(result["suites"]), figsize=(4.5 * len(result["suites"]), 3.6), squeeze=False)
    for ax, suite in zip(axes[0], result["suites"], strict=True):
        data = []
        for m in methods:
            vals = [r["overall"] for r in rows if r["suite"] == suite and r["method"] == m and not math.isnan(r["overall"])]
            data.append(vals or [math.nan])
        ax.boxplot(data, showmeans=True)
        ax.set_xticks(range(1, len(methods) + 1), methods, rotation=30, fontsize=7)
        ax.set_ylim(-0.05, 1.05)
        ax.set_title(f"{suite}: overall COLREGs score", fontsize=9)
    fig.tight_layout()
    path = os.path.join(out_dir, "scores.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)
    return written
