"""What real clients hit: the id form that imports the package (Ray/RLlib workers), and render_mode="human"
without pygame. (The oldest supported numpy, gymnasium and stable-baselines3: scripts/test_oldest.sh.)"""

import importlib.util
import subprocess
import sys

import gymnasium as gym
import pytest


def _fresh(code):
    """Runs code in a fresh interpreter that has not imported colregs_gym (as a Ray worker)."""
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)


def test_the_module_prefixed_id_imports_the_package_in_a_fresh_process():
    bare = _fresh("import gymnasium as gym; gym.make('colregs_gym/Encounter-v2')")
    assert bare.returncode != 0 and "NamespaceNotFound" in bare.stderr
    ok = _fresh(
        "import gymnasium as gym\n"
        "env = gym.make('colregs_gym:colregs_gym/Encounter-v2')\n"
        "obs, _ = env.reset(seed=0)\n"
        "v = gym.make_vec('colregs_gym:colregs_gym/Imazu-v2', 2, vectorization_mode='vector_entry_point')\n"
        "print(type(v).__name__, obs.shape)\n"
    )
    assert ok.returncode == 0, ok.stderr
    assert ok.stdout.startswith("ColregsVectorEnv")


@pytest.mark.skipif(importlib.util.find_spec("pygame") is not None, reason="pygame is installed")
def test_human_rendering_without_pygame_names_our_extra():
    import colregs_gym  # noqa: F401

    with pytest.raises(ValueError, match="pygame") as e:
        env = gym.make("colregs_gym/Encounter-v2", render_mode="human")
        env.reset(seed=0)
    assert "pip install 'colregs-gym[human]'" in str(e.value) and "classic-control" not in str(e.value)


def test_an_old_gymnasium_is_named_with_the_version_needed_and_the_fix():
    from colregs_gym._versions import check_versions

    # d3rlpy 2.8 pins gymnasium 1.0.0, which lacks gymnasium.vector.AutoresetMode (added in 1.1).
    with pytest.raises(ImportError) as e:
        check_versions({"numpy": "2.2.0", "gymnasium": "1.0.0"})
    msg = str(e.value)
    assert "gymnasium >= 1.1" in msg and "gymnasium 1.0.0 is installed" in msg and "pip install 'gymnasium>=1.1'" in msg
    with pytest.raises(ImportError, match="numpy >= 1.24"):
        check_versions({"numpy": "1.23.5", "gymnasium": "1.1.1"})
    check_versions({"numpy": "1.24.0", "gymnasium": "1.1.0"})  # the floors themselves pass
    check_versions({"numpy": "2.0.0rc1", "gymnasium": "1.2.0"})


def test_the_import_check_floors_are_pyprojects():
    import pathlib
    import re

    from colregs_gym._versions import REQUIRED

    text = (pathlib.Path(__file__).resolve().parents[2] / "pyproject.toml").read_text()
    deps = re.search(r"^dependencies = \[(.*)\]$", text, re.M).group(1)
    floors = dict(re.findall(r'"([a-z]+)>=([0-9.]+)"', deps))
    assert floors == REQUIRED
