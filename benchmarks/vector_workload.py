"""A fixed workload for ``valgrind --tool=callgrind``: the single-agent vector env (256 envs, random
encounters with 3 targets, ``copy=False``) stepped N times with fixed random actions, through
``ColregsVectorEnv.step`` (``vec``) or the native ``BatchCore.step`` alone (``native``).

    PYTHONHASHSEED=0 RAYON_NUM_THREADS=1 valgrind --tool=callgrind python benchmarks/vector_workload.py vec 220
    PYTHONHASHSEED=0 RAYON_NUM_THREADS=1 valgrind --tool=callgrind python benchmarks/vector_workload.py vec 20

The difference of two runs' instruction counts over the 256 × (220 − 20) env-steps between them is
the instructions per env-step, start-up cancelled; ``vec`` minus ``native`` is the Python layer's
share. Print-only: nothing here is asserted anywhere.
"""

from __future__ import annotations

import sys

import numpy as np

import colregs_gym as cg


def main() -> int:
    mode, n = sys.argv[1], int(sys.argv[2])
    venv = cg.make_vec("colregs_gym/Encounter-v2", 256, copy=False,
                       source={"type": "random", "min_targets": 3, "max_targets": 3})
    venv.reset(seed=0)
    acts = np.random.default_rng(0).uniform(-1, 1, (16, 256, 2)).astype(np.float32)
    core = venv.core
    if mode == "vec":
        for i in range(n):
            venv.step(acts[i & 15])
    elif hasattr(core, "bind"):  # buffers bound once (since 2026-12-23)
        for i in range(n):
            core.step(acts[i & 15])
    else:  # older builds: the buffers passed to every step
        bufs = (venv._obs, venv._rewards, venv._terminated, venv._truncated, venv._terms)
        for i in range(n):
            core.step(acts[i & 15], *bufs)  # type: ignore[call-arg]
    return 0


if __name__ == "__main__":
    sys.exit(main())
