"""The ``colregs-gym`` command line."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Optional, Sequence

from . import _core, scenarios
from .sim import simulate

__all__ = ["main"]


def _cmd_simulate(args: argparse.Namespace) -> int:
    ep = simulate(args.scenario, policy=args.policy, seed=args.seed)
    print(ep.summary())
    if ep.colregs is not None:
        print(json.dumps(ep.colregs, indent=1) if args.verbose else f"COLREGs overall score: {ep.colregs['overall']:.3f}")
    if args.out:
        ep.save(args.out)
        print(f"wrote {args.out}")
    return 0


def _cmd_scenario(args: argparse.Namespace) -> int:
    sc = scenarios.resolve(args.spec, args.seed)
    text = sc.to_json(indent=1)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as f:
            f.write(text)
        print(f"wrote {args.out}")
    else:
        print(text)
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="colregs-gym", description="Ships meeting at sea under the COLREGs.")
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("simulate", help="run one scenario with a policy on the own ship")
    s.add_argument("scenario", help="a scenario JSON file, or a preset: thesis:NAME, imazu:N, random:SEED")
    s.add_argument("--policy", default="los", help="los, vo, sbg, vo:improved, sbg:improved, ... (default: los)")
    s.add_argument("--seed", type=int, default=0, help="seed for a bare `random` scenario")
    s.add_argument("--out", help="write the episode as JSON to this file")
    s.add_argument("-v", "--verbose", action="store_true", help="print the full COLREGs report")
    s.set_defaults(func=_cmd_simulate)

    c = sub.add_parser("scenario", help="print or write a preset scenario as JSON")
    c.add_argument("spec", help="thesis:NAME, imazu:N, random:SEED, or a JSON file to validate")
    c.add_argument("--seed", type=int, default=0)
    c.add_argument("--out", help="write to this file instead of printing")
    c.set_defaults(func=_cmd_scenario)
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (_core.ColregsError, _core.ColregsIOError) as e:
        print(f"colregs-gym: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
