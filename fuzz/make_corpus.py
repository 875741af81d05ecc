"""Writes the fuzz targets' seed corpus (fuzz/corpus/TARGET/NAME) from the package's own documents:
the built-in scenarios (thesis, Imazu, random, coastal) as JSON, the registered env ids' complete
configs, the multi-agent sources, the scoring and render defaults with a few overrides, and for
gym_step each env config with a seed and a sequence of actions (finite and not). libFuzzer grows
its own corpus from these; the files are kept small and few.

    PYTHONPATH=python python3 fuzz/make_corpus.py
"""

from __future__ import annotations

import json
import os
import struct

import colregs_gym as cg
from colregs_gym import _core
from colregs_gym.registration import ENV_IDS

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def write(target: str, name: str, data: bytes | str) -> None:
    os.makedirs(os.path.join(ROOT, target), exist_ok=True)
    with open(os.path.join(ROOT, target, name), "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


def main() -> int:
    specs = ["thesis:head_on", "thesis:crossing_right", "imazu:1", "imazu:12", "imazu:22", "random:0", "random:7",
             "coastal:strait", "coastal:harbour", "coastal:channel"]
    for spec in specs:
        write("scenario_json", spec.replace(":", "-"), cg.scenarios.resolve(spec).to_json())
    configs = {"default": _core.env_config_defaults()}
    for env_id, kwargs in ENV_IDS.items():
        configs[env_id.split("/")[-1]] = cg.ColregsEnv(**kwargs).config
    configs["discrete"] = dict(configs["default"], action={"kind": "discrete"})
    configs["setpoint"] = dict(configs["default"], action={"kind": "setpoint"}, decision_steps=1)
    for name, cfg in configs.items():
        write("env_config", name, json.dumps(cfg))
        actions = [0.0, 0.0, 1.0, -1.0, 0.5, 0.25, -0.75, 1.0, float("nan"), 0.0, float("inf"), 1.0] * 4
        write("gym_step", name, json.dumps(cfg).encode() + b"\0" + struct.pack("<Q", 3)
              + b"".join(struct.pack("<f", a) for a in actions))
    multi = _core.multi_config_defaults()
    write("multi_config", "default", json.dumps(multi))
    for src in ({"type": "ring", "ships": 6}, {"type": "random"}, {"type": "imazu"}):
        write("multi_config", f"source-{src['type']}", json.dumps({"source": src, "drivers": ["agent", "vo"]}))
    write("multi_config", "empty", "{}")
    scoring = _core.validate_scoring({})
    write("scoring_config", "default", json.dumps(scoring))
    write("scoring_config", "empty", "{}")
    write("scoring_config", "override", json.dumps({k: v * 2 if isinstance(v, float) else v for k, v in scoring.items()}))
    render = _core.validate_render_config({})
    write("render_config", "default", json.dumps(render))
    write("render_config", "small", json.dumps(dict(render, width=64, height=48, font_scale=1)))
    write("render_config", "empty", "{}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
