"""A fingerprint of every scripted method's episodes and COLREGs reports, to check that a change
(a redesign, a refactor) alters no result.

For every baseline preset (``los``, VO, SBG and SB-MPC with each of their presets) on the 22 Imazu
cases and random encounters 0-49, it hashes (SHA-256) every array of the episode record and the
COLREGs report as canonical JSON, once run natively and once through the Gymnasium env (the
``setpoint`` action kind, one decision per simulation step). One line per method, suite and engine:

    python scripts/behaviour_fingerprint.py > before.txt     # then, after the change:
    python scripts/behaviour_fingerprint.py > after.txt && diff before.txt after.txt

It uses only the package's public API, so it runs on the code before a change and after it alike.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os

import numpy as np

import colregs_gym as cg
from colregs_gym.episode import ARRAYS

METHODS = ("los", "vo:thesis", "vo:improved", "sbg:thesis", "sbg:improved", "sbmpc:johansen2016", "sbmpc:improved")


def episode_digest(h: hashlib._Hash, ep: cg.Episode) -> None:
    for name in ARRAYS:
        a = np.ascontiguousarray(getattr(ep, name), dtype=np.float64)
        h.update(name.encode())
        h.update(repr(a.shape).encode())
        h.update(a.tobytes())
    rest = {"outcome": ep.outcome, "collision": ep.collision, "contact": ep.contact, "grounding": ep.grounding,
            "grounding_contact": ep.grounding_contact, "effort_s": ep.effort_s, "goal_distance_m": ep.goal_distance_m,
            "colregs": ep.colregs}
    h.update(json.dumps(rest, sort_keys=True).encode())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-random", type=int, default=50)
    ap.add_argument("--no-env", action="store_true", help="skip the runs through the Gymnasium env")
    ap.add_argument("--only-models", action="store_true", help="with --models: skip the scripted methods")
    ap.add_argument("--models", action="store_true",
                    help="also the shipped PPO model, bare and behind the SB-MPC shield, and the shipped ensemble "
                         "(needs the train extra)")
    args = ap.parse_args()
    suites = {
        "imazu": [cg.scenarios.imazu(c) for c in range(1, 23)],
        "random": [cg.scenarios.random(s) for s in range(args.n_random)],
    }
    for method in () if args.only_models else METHODS:
        for suite, scs in suites.items():
            engines = ("native",) if args.no_env else ("native", "env")
            for engine in engines:
                h = hashlib.sha256()
                for sc in scs:
                    episode_digest(h, cg.evaluate(sc, method, engine=engine))
                print(f"{method:20s} {suite:7s} {engine:7s} {h.hexdigest()}", flush=True)
    if args.models:
        import warnings

        with warnings.catch_warnings():  # the old path works before and after the package's redesign
            warnings.simplefilter("ignore", DeprecationWarning)
            from colregs_gym.shield import Shielded
        # The shipped models in the safe format (best_model.json); before issue 28 they were SB3 zips
        # (best_model.zip), whose lines these reproduce.
        models_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "training", "models")
        ppo = os.path.join(models_dir, "ppo-encounter-v2", "best_model.json")
        models = {"ppo": lambda: ppo, "ppo+shield": lambda: Shielded(ppo, fallback="sbmpc"),
                  "bc-ensemble": lambda: os.path.join(models_dir, "bc-ensemble", "ensemble.json")}
        for label, make in models.items():
            for suite, scs in suites.items():
                h = hashlib.sha256()
                for ep in cg.evaluate_many(scs[:22], make()):
                    episode_digest(h, ep)
                print(f"{label:20s} {suite:7s} {'env':7s} {h.hexdigest()}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
