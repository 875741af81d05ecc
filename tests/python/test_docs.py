"""The Python examples of the README and the guides run as written (docs/environment.md's have their
own test in test_env.py). Each file's blocks run in order in one namespace, in a temporary folder
holding the files they name (a trained model where ``runs/ppo/best_model.json`` is named, the
datasets ``encounters.*``, a GeoJSON harbour), so an example that no longer works fails here. The
shell examples (``bash`` blocks) are checked below: every ``colregs-gym`` command parses and names files
that exist, the cheap ones run, and every other command says why it is not run."""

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


# -- the shell examples -----------------------------------------------------------------------------
#
# Every command of the README's and the docs' ```bash blocks is accounted for: a `colregs-gym` command
# is parsed by the CLI's own parser and every model, ensemble or suite it names under training/ or docs/
# exists; the cheap ones (simulate, scenario, compare, generate with --n 2) run in a temporary folder in
# the order of their page; every other command (training, installing, a cluster, a search or benchmark
# of many episodes) matches a NOT_RUN rule that says why it is not run here, and each rule is used.

SHELL_PAGES = ["README.md", *sorted(str(p.relative_to(ROOT)) for p in (ROOT / "docs").glob("*.md")), "fuzz/README.md"]

#: Commands not run here, by what they do (a pattern of the command, the reason).
NOT_RUN: list[tuple[str, str]] = [
    (r"^pip install|^rustup toolchain install|cargo install|&& pip install", "installs packages"),
    (r"^bash scripts/(run|test|fuzz)\.sh", "a whole gate script (minutes; CI runs it)"),
    (r"^(timeout \d+ )?(nice -n \d+ )?python training/train\.py|train_seeds\.sh|^for k in", "trains models (minutes to hours)"),
    (r"^python training/(evaluate_seeds|make_ensemble)\.py", "needs the trained runs of the commands above"),
    (r"^python training/diagnose_planner\.py", "runs a baseline over the benchmark's suites (a minute; test_residual "
     "tests the scale residual its --keep uses)"),
    (r"^python training/preference_oracle\.py", "runs SB-MPC in 36 settings over 2,000 encounters (40 core-minutes; "
     "test_preference_oracle tests its oracle, chooser rule and arguments)"),
    (r"^python training/preference_chooser\.py", "branches 12 settings over 1,600 encounters (12.5 core-minutes) or "
     "runs 5 choosers over the test suites; test_preference_chooser tests its detections, branches, policy and arguments"),
    (r"^python training/examples/", "trains with an RL library (minutes; its smoke test is in test_cleanrl, test_rllib, test_d3rlpy)"),
    (r"^P=|^S=|^#|^python -c", "a shell variable, comment or one-liner the page's Python examples cover"),
    (r"--backend ray", "needs a Ray cluster (test_ray runs the backend)"),
    (r"^for [ps] in|^colregs-gym stress", "a search of hundreds of episodes (test_stress runs small searches)"),
    (r"^colregs-gym benchmark", "a benchmark of hundreds of episodes (test_benchmark runs small ones)"),
    (r"^python scripts/stress_table\.py", "reads the stress runs of the command above (test_stress runs it on a small one)"),
    (r"^colregs-gym convert-model", "converts an SB3 zip of the reader's own (test_model_format converts one)"),
    (r"--format minari", "writes a Minari dataset (test_minari)"),
]


def shell_commands(name: str) -> list[str]:
    """The commands of page ``name``'s bash blocks: continuation lines joined, comments dropped."""
    out = []
    for block in re.findall(r"```(?:bash|sh)\n(.*?)```", (ROOT / name).read_text(encoding="utf-8"), flags=re.S):
        for line in block.replace("\\\n", " ").splitlines():
            line = re.split(r"\s+#\s", line, maxsplit=1)[0].strip()
            if line:
                out.append(line)
    return out


def _not_run_reason(cmd: str) -> str | None:
    return next((why for pat, why in NOT_RUN if re.search(pat, cmd)), None)


def _cheap(cmd: str) -> list[str] | None:
    """The arguments of a cheap `colregs-gym` command, budgets made small, or None."""
    import shlex

    if not cmd.startswith("colregs-gym ") or _not_run_reason(cmd):
        return None
    args = shlex.split(cmd)[1:]
    if args[0] == "generate":
        args[args.index("--n") + 1] = "2"
        args.append("--no-progress")
    if "--video" in args and "--speed" not in args:
        args += ["--speed", "30"]  # a real-time video renders a frame per step
    return args


def _runs_here(name: str) -> list[list[str]]:
    """The cheap commands of page ``name`` that no page before it in SHELL_PAGES has."""
    before = {c for p in SHELL_PAGES[: SHELL_PAGES.index(name)] for c in shell_commands(p)}
    return [a for c in shell_commands(name) if c not in before and (a := _cheap(c)) is not None]


def test_every_shell_command_is_run_or_says_why_not():
    import shlex

    from colregs_gym.tools.cli import build_parser

    used = set()
    for name in SHELL_PAGES:
        for cmd in shell_commands(name):
            why = _not_run_reason(cmd)
            if why is not None:
                used.add(why)
            if cmd.startswith("colregs-gym "):
                # Parsed as the CLI parses it ("[--x y]" is the pages' notation for an option; a loop's
                # variable stands for a number, and its "; done" ends it).
                plain = re.sub(r"\[(--[^\]]*)\]", r"\1", cmd)
                plain = re.sub(r"\$\{[^}]*\}|\$\w+", "0", plain.split(";")[0])
                args = shlex.split(plain)[1:]
                try:
                    build_parser().parse_args(args)
                except SystemExit:
                    pytest.fail(f"{name}: the CLI refuses `{cmd}`")
                for a in args:
                    if re.match(r"(training/models|docs/stress)/", a):
                        for part in a.split(","):
                            assert (ROOT / part).exists(), f"{name}: `{cmd}` names {part}, which does not exist"
            else:
                assert why is not None, f"{name}: `{cmd}` is neither run nor marked in NOT_RUN with a reason"
    assert used == {why for _, why in NOT_RUN}, "a NOT_RUN rule no command needs"


@pytest.mark.parametrize("name", [p for p in SHELL_PAGES if _runs_here(p)])
def test_the_cheap_shell_commands_run(name, tmp_path, monkeypatch, capsys):
    from colregs_gym.tools.cli import main

    monkeypatch.chdir(tmp_path)
    for d in ("training", "docs"):
        (tmp_path / d).symlink_to(ROOT / d)
    _shipped_model_as_runs_ppo(tmp_path)
    for args in _runs_here(name):
        if any(a.endswith(".mp4") for a in args):
            pytest.importorskip("imageio_ffmpeg")
        assert main(args) == 0, f"{name}: `colregs-gym {' '.join(args)}` failed: {capsys.readouterr().err[-2000:]}"


# -- tables tied to the code ----------------------------------------------------------------------------


def _table_rows(name: str, header: str) -> list[list[str]]:
    """The cells of the Markdown table of page ``name`` that starts with the row ``header``."""
    text = (ROOT / name).read_text(encoding="utf-8")
    start = text.index(header + "\n")
    rows = []
    for line in text[start:].splitlines()[2:]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]])
    return rows


def test_environment_md_tables_are_the_codes():
    from colregs_gym import _core
    from colregs_gym.env import DEFAULTS

    # The observation table: every own-ship and slot-0 index, its name and its bounds (the one-hot
    # block as one row), as the Rust constants give them.
    feats = {i: f for i, f in enumerate(_core.obs_features(None))}
    rows = _table_rows("docs/environment.md", "| index | name | description | low | high |")
    shown = [r for r in rows if r[0].isdigit()]
    assert [int(r[0]) for r in shown] == list(range(len(shown)))
    for idx, name, _desc, lo, hi in shown:
        fname, _, flo, fhi = feats[int(idx)]
        assert (name.strip("`"), float(lo), float(hi)) == (fname, flo, fhi), idx
    one_hot = next(r for r in rows if r[1] == "`target0.sit_*`")
    a, b = (int(x) for x in one_hot[0].split("-"))
    assert [feats[i][0] for i in range(a, b + 1)] == [f"target0.sit_{s}" for s in re.findall(r"`(\w+)`", one_hot[2])]
    # The reward table: every term, in the core's order, with its default weight.
    rows = _table_rows("docs/environment.md", "| term | default weight | raw value per step |")
    weights = DEFAULTS["reward"]["weights"]
    assert [r[0].strip("`") for r in rows] == list(_core.reward_term_names())
    assert all(float(r[1]) == weights[r[0].strip("`")] for r in rows)
