import pytest


@pytest.fixture
def head_on():
    import colregs_gym as cg

    return cg.scenarios.thesis("head_on")


@pytest.fixture(autouse=True)
def _sb3_logs_in_tmp_path(tmp_path, monkeypatch):
    """stable-baselines3 makes a log folder `SB3-<time>` in the system temp dir on every `learn()`
    unless SB3_LOGDIR names one: keep them in the test's own tmp_path (subprocesses inherit it)."""
    monkeypatch.setenv("SB3_LOGDIR", str(tmp_path / "sb3-logs"))
