#!/usr/bin/env python3
"""Make one policy of several trained models: the mean of their actions
(:class:`colregs_gym.agents.models.EnsemblePolicy`), saved as a manifest that the benchmark, the dataset
generator and ``training/evaluate_seeds.py`` load like a model.

    python training/make_ensemble.py runs/bc-s0 runs/bc-s1 runs/bc-s2 --out runs/bc-ens0
    colregs-gym benchmark --model runs/bc-ens0/ensemble.json
    python training/evaluate_seeds.py runs/bc-ens0 runs/bc-ens1 ... --model-file ensemble.json --out ...

Each member is a training output folder (its ``best_model.json`` by default) or a model file, in the
safe format (an SB3 zip is refused: ``colregs-gym convert-model`` converts one you trust). With
``--copy`` the members' files (``NAME.json``, ``NAME.safetensors``, ``config.json``) are copied under
``OUT/member-K/`` so the folder stands alone (how ``training/models/`` ships one).
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("members", nargs="+", help="training output folders or model files NAME.json")
    ap.add_argument("--out", required=True, help="the ensemble's folder (its manifest: OUT/ensemble.json)")
    ap.add_argument("--model-file", default="best_model.json", help="the model in each member folder")
    ap.add_argument("--copy", action="store_true", help="copy the members' files into OUT/member-K/")
    args = ap.parse_args(argv)

    from colregs_gym.agents.models import write_ensemble

    paths = [os.path.join(m, args.model_file) if os.path.isdir(m) else m for m in args.members]
    if args.copy:
        copied = []
        for k, p in enumerate(paths):
            dst = os.path.join(args.out, f"member-{k}")
            os.makedirs(dst, exist_ok=True)
            stem = os.path.splitext(os.path.basename(p))[0]
            src = os.path.dirname(os.path.abspath(p))
            for name in (f"{stem}.json", f"{stem}.safetensors", "config.json"):
                if os.path.exists(os.path.join(src, name)):
                    shutil.copy2(os.path.join(src, name), os.path.join(dst, name))
            copied.append(os.path.join(dst, os.path.basename(p)))
        paths = copied
    out = write_ensemble(os.path.join(args.out, "ensemble.json"), paths)
    print(f"wrote {out}: the mean action of {len(paths)} models")
    return 0


if __name__ == "__main__":
    sys.exit(main())
