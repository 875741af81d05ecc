"""training/examples/ppo_cleanrl.py, the CleanRL-style single-file PPO, with a tiny step budget."""


import pytest

pytest.importorskip("torch")

def _example():
    from training.examples import ppo_cleanrl

    return ppo_cleanrl


def test_cleanrl_ppo_runs_and_counts_every_episode(capsys):
    # 20 s episodes at 0.5 s a decision: 40 steps each, so 2 envs x 256 steps finish 12 episodes.
    out = _example().main(["--total-timesteps", "512", "--num-envs", "2", "--num-steps", "64", "--num-minibatches", "4",
                           "--update-epochs", "1", "--env-config", '{"source": {"type": "random", "duration_s": 20}}'])
    assert out["global_step"] == 512
    printed = capsys.readouterr().out
    lengths = [int(line.rsplit("=", 1)[1]) for line in printed.splitlines() if "episodic_length=" in line]
    # RecordEpisodeStatistics in the SAME_STEP mode: no phantom reset step counted into an episode.
    assert len(lengths) == out["episodes"] >= 10 and all(n <= 40 for n in lengths)
    assert lengths.count(40) >= 8  # time-limit endings (truncations) are exactly the scenario's length
    assert "SPS=" in printed
