"""The Python examples of the README and the guides run as written (docs/environment.md's have their
own test in test_env.py). Each file's blocks run in order in one namespace, in a temporary folder
holding the files they name (a trained model where ``runs/ppo/best_model.json`` is named, the
datasets ``encounters.*``, a GeoJSON harbour), so an example that no longer works fails here."""

from __future__ import annotations

import json
import os
import re
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def blocks(name: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", (ROOT / name).read_text(encoding="utf-8"), flags=re.S)


def _shipped_model_as_runs_ppo(tmp: Path) -> None:
    pytest.importorskip("safetensors")
    (tmp / "runs" / "ppo").mkdir(parents=True)
    for ext in ("json", "safetensors"):
        shutil.copy(ROOT / "training" / "models" / "ppo-encounter-v2" / f"best_model.{ext}", tmp / "runs" / "ppo")


def _datasets(tmp: Path) -> None:
    pytest.importorskip("pyarrow")
    pytest.importorskip("pandas")
    pytest.importorskip("minari")
    from colregs_gym.tools import datasets

    for out in ("encounters.jsonl.gz", "encounters.parquet"):
        datasets.generate(3, tmp / out, policy="vo", suite="random", progress=False)
    datasets.generate(2, dataset_id="colregs/encounter-vo-v0", format="minari", policy="vo", suite="random", progress=False)


def _harbour_geojson(tmp: Path) -> None:
    # A breakwater 300-340 m north of the origin (10.39 E, 63.44 N), 200-400 m east: beside the
    # head-on route (which runs north along y = 0), not across it.
    lat = lambda north: 63.44 + north / 6_371_008.8 * 180 / 3.141592653589793  # noqa: E731
    lon = lambda east: 10.39 + east / (6_371_008.8 * 0.4477590) * 180 / 3.141592653589793  # noqa: E731  cos(63.44°)
    ring = [[lon(e), lat(n)] for n, e in ((300, 200), (340, 200), (340, 400), (300, 400), (300, 200))]
    doc = {"type": "FeatureCollection",
           "features": [{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [ring]}}]}
    (tmp / "harbour.geojson").write_text(json.dumps(doc))


def _stress_suites(tmp: Path) -> None:
    pytest.importorskip("cma")
    shutil.copytree(ROOT / "docs" / "stress", tmp / "docs" / "stress")


def _ais_sample(tmp: Path) -> None:
    for m in ("pyarrow", "pyais", "scipy"):
        pytest.importorskip(m)
    shutil.copytree(ROOT / "docs" / "data" / "ais-sample", tmp / "ais-sample")


SETUP = {"docs/real-traffic.md": _ais_sample, "README.md": _shipped_model_as_runs_ppo, "docs/datasets.md": _datasets, "docs/scenarios.md": _harbour_geojson,
         "docs/clients.md": _datasets, "docs/benchmark.md": _stress_suites}
GUIDES = ["README.md", "docs/datasets.md", "docs/multiagent.md", "docs/scenarios.md", "docs/security.md",
          "docs/benchmark.md", "docs/visuals.md", "docs/results.md", "docs/thesis-reproduction.md", "docs/clients.md",
          "docs/real-traffic.md"]


def test_every_guide_with_python_examples_is_listed():
    with_examples = {str(p.relative_to(ROOT)) for p in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
                     if blocks(str(p.relative_to(ROOT)))}
    assert with_examples - {"docs/environment.md"} <= set(GUIDES)


@pytest.mark.parametrize("name", [g for g in GUIDES if blocks(g)])
def test_the_examples_run(name, tmp_path, monkeypatch):
    if "pettingzoo" in "".join(blocks(name)):
        pytest.importorskip("pettingzoo")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))
    if name in SETUP:
        SETUP[name](tmp_path)
    namespace: dict = {"__name__": "__guide__"}
    for i, code in enumerate(blocks(name)):
        exec(compile(code, f"{name}[python block {i}]", "exec"), namespace)
    assert os.getcwd() == str(tmp_path)
