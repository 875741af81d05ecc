"""docs/clients.md, the page that says which client path to take for which job: every test and script it
names exists, every example it points to is there, and the README leads to it (and to the CleanRL port
and the CPU build of torch, which a new user otherwise finds only by accident)."""

import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_every_test_and_example_named_on_the_clients_page_exists():
    page = (ROOT / "docs" / "clients.md").read_text(encoding="utf-8")
    tests = set(re.findall(r"`(test_[a-z0-9_]+\.py)`", page))
    scripts = set(re.findall(r"`(scripts/[a-z0-9_]+\.sh)`", page))
    examples = set(re.findall(r"(training/(?:examples/)?[a-z0-9_]+\.py)", page))
    assert {"test_torchrl.py", "test_supersuit.py", "test_cleanrl.py", "test_minari.py"} <= tests
    assert {"scripts/test_d3rlpy.sh", "scripts/test_rllib.sh"} <= scripts
    assert {"training/examples/ppo_cleanrl.py", "training/examples/d3rlpy_bc.py"} <= examples
    missing = [t for t in tests if not (ROOT / "tests" / "python" / t).exists()]
    missing += [p for p in scripts | examples if not (ROOT / p).exists()]
    assert not missing, missing
    test_sh = (ROOT / "scripts" / "test.sh").read_text(encoding="utf-8")
    assert all(f"bash {s}" in test_sh for s in scripts), "every venv smoke test runs in scripts/test.sh"


def test_the_readme_leads_to_the_clients_page_the_cleanrl_port_and_cpu_torch():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "docs/clients.md" in readme and "training/examples/ppo_cleanrl.py" in readme
    assert "--index-url https://download.pytorch.org/whl/cpu" in readme
