"""The native vector env against Gymnasium's own reference vectoriser.

Gymnasium has no checker for vector envs; what it offers is its reference implementation,
``gymnasium.vector.SyncVectorEnv`` (N single envs stepped in a loop, with NEXT_STEP or SAME_STEP
autoreset and its infos layout), ``gymnasium.utils.env_checker.data_equivalence`` to compare what two
envs return, and vector wrappers that read ``metadata["autoreset_mode"]``
(``gymnasium.wrappers.vector.RecordEpisodeStatistics``). The native env must return exactly what
``SyncVectorEnv`` over ``gymnasium.make`` returns, in both modes.
"""

from __future__ import annotations

import os
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import data_equivalence
from gymnasium.vector import AutoresetMode, SyncVectorEnv, VectorEnv
from gymnasium.vector.utils import batch_space

import colregs_gym as cg
from colregs_gym import _core

MODES = [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP]
#: Short decisions so that episodes end (and autoreset) within a few dozen steps.
FAST = {"decision_steps": 40}


def native(env_id, n, mode=AutoresetMode.NEXT_STEP, **kw):
    return gym.make_vec(env_id, n, vectorization_mode="vector_entry_point", autoreset_mode=mode, **kw)


def reference(env_id, n, mode=AutoresetMode.NEXT_STEP, **kw):
    return SyncVectorEnv([lambda: gym.make(env_id, **kw) for _ in range(n)], autoreset_mode=mode)


def batch_actions(n, steps, seed=0, scale=1.0):
    rng = np.random.default_rng(seed)
    return rng.uniform(-scale, scale, (steps, n, 2)).astype(np.float32)


def split_colregs(infos):
    """The infos without their COLREGs reports, and the reports (native: an object array of dicts)."""
    infos = dict(infos)
    reports = infos.pop("colregs", None), infos.pop("_colregs", None)
    if "final_info" in infos:
        fi = dict(infos["final_info"])
        reports = fi.pop("colregs", None), fi.pop("_colregs", None)
        infos["final_info"] = fi
    return infos, reports


def as_sync_layout(reports, mask, helper: VectorEnv):
    """Native per-env report dicts laid out as SyncVectorEnv lays them out (with Gymnasium's own
    ``VectorEnv._add_info``)."""
    out: dict = {}
    for i in np.flatnonzero(mask):
        out = helper._add_info(out, {"colregs": reports[i]}, int(i))
    return out


def assert_infos_have_masks(infos, n):
    """Gymnasium's vector infos: every key ``k`` has a boolean mask ``_k`` of shape (n,)."""
    for k, v in infos.items():
        if k.startswith("_"):
            assert k[1:] in infos
            continue
        mask = infos[f"_{k}"]
        assert mask.dtype == bool and mask.shape == (n,)
        if isinstance(v, dict):
            assert_infos_have_masks(v, n)
        else:
            assert isinstance(v, np.ndarray) and v.shape[0] == n


# -- construction ----------------------------------------------------------------------------------


@pytest.mark.parametrize("env_id", list(cg.ENV_IDS))
def test_make_vec_returns_a_native_vector_env(env_id):
    for venv in (gym.make_vec(env_id, 3, vectorization_mode="vector_entry_point"), cg.make_vec(env_id, 3)):
        assert isinstance(venv, VectorEnv) and isinstance(venv.unwrapped, cg.ColregsVectorEnv)
        assert venv.num_envs == 3
        assert isinstance(venv.metadata["autoreset_mode"], AutoresetMode)
        assert venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
        single = gym.make(env_id, record_tracks=False)  # the vector env keeps no record by default
        assert venv.single_observation_space == single.observation_space
        assert venv.single_action_space == single.action_space
        assert venv.observation_space == batch_space(single.observation_space, 3)
        assert venv.action_space == batch_space(single.action_space, 3)
        assert venv.unwrapped.config == single.unwrapped.config


def test_the_autoreset_mode_is_an_option():
    for mode in (AutoresetMode.SAME_STEP, "SameStep"):
        venv = cg.make_vec("colregs_gym/HeadOn-v2", 2, autoreset_mode=mode)
        assert venv.metadata["autoreset_mode"] is AutoresetMode.SAME_STEP
    for bad in (AutoresetMode.DISABLED, "sometimes"):
        with pytest.raises(cg.InvalidValueError, match="autoreset_mode"):
            cg.make_vec("colregs_gym/HeadOn-v2", 2, autoreset_mode=bad)


@pytest.mark.parametrize("kwargs, named", [
    ({"num_envs": 0}, "num_envs"),
    ({"num_envs": True}, "num_envs"),
    ({"num_envs": 2, "render_mode": "human"}, "render_mode"),
    ({"num_envs": 2, "observation": {"max_targets": 99}}, "max_targets"),
    ({"num_envs": 2, "typo": 1}, "typo"),
    ({"num_envs": 2, "render_config": {"width": 1}}, "width"),
])
def test_bad_construction_arguments_raise_value_errors(kwargs, named):
    with pytest.raises(cg.ColregsError, match=named):
        cg.ColregsVectorEnv(**kwargs)


# -- against SyncVectorEnv --------------------------------------------------------------------------


@pytest.mark.parametrize("mode", MODES, ids=["next_step", "same_step"])
@pytest.mark.parametrize("env_id", ["colregs_gym/HeadOn-v2", "colregs_gym/Imazu-v2", "colregs_gym/Encounter-v2"])
def test_the_native_vector_env_returns_what_sync_vector_env_returns(env_id, mode):
    n, steps = 4, 120
    nat, ref = native(env_id, n, mode, **FAST), reference(env_id, n, mode, **FAST)
    o1, i1 = nat.reset(seed=21)
    o2, i2 = ref.reset(seed=21)
    assert o1.tobytes() == o2.tobytes()
    assert data_equivalence(i1, i2, exact=True)
    ends = 0
    for a in batch_actions(n, steps, seed=3, scale=1.5):
        s1, s2 = nat.step(a), ref.step(a)
        for x, y in zip(s1[:4], s2[:4], strict=True):
            assert x.dtype == y.dtype and x.tobytes() == y.tobytes()
        (inf1, (rep1, mask1)), (inf2, (rep2, mask2)) = split_colregs(s1[4]), split_colregs(s2[4])
        assert data_equivalence(inf1, inf2, exact=True), (inf1.keys(), inf2.keys())
        assert_infos_have_masks(s1[4], n)
        ended = s1[2] | s1[3]
        if ended.any():
            ends += int(ended.sum())
            assert np.array_equal(mask1, ended) and np.array_equal(mask2, ended)
            assert data_equivalence(as_sync_layout(rep1, mask1, ref), {"colregs": rep2, "_colregs": mask2}, exact=True)
        else:
            assert rep1 is None and rep2 is None
    assert ends >= 3
    nat.close()
    ref.close()


@pytest.mark.parametrize("mode", MODES, ids=["next_step", "same_step"])
def test_gymnasiums_episode_statistics_agree(mode):
    # RecordEpisodeStatistics reads metadata["autoreset_mode"] to know where episodes end.
    from gymnasium.wrappers.vector import RecordEpisodeStatistics

    n = 3
    nat = RecordEpisodeStatistics(native("colregs_gym/CrossingRight-v2", n, mode, **FAST), buffer_length=100)
    ref = RecordEpisodeStatistics(reference("colregs_gym/CrossingRight-v2", n, mode, **FAST), buffer_length=100)
    nat.reset(seed=0)
    ref.reset(seed=0)
    for a in batch_actions(n, 150, seed=9):
        i1, i2 = nat.step(a)[4], ref.step(a)[4]
        if "episode" in i2:
            assert np.array_equal(i1["_episode"], i2["_episode"])
            assert np.array_equal(i1["episode"]["r"], i2["episode"]["r"])
            assert np.array_equal(i1["episode"]["l"], i2["episode"]["l"])
        else:
            assert "episode" not in i1
    assert len(nat.return_queue) >= 3
    assert list(nat.return_queue) == list(ref.return_queue)
    assert list(nat.length_queue) == list(ref.length_queue)


# -- the autoreset contracts, spelled out ------------------------------------------------------------


def twin_episode(env_id, seed, actions, **kw):
    """A single env's episode under ``actions`` (rows), then its next (unseeded) reset."""
    env = gym.make(env_id, **kw)
    env.reset(seed=seed)
    for t, a in enumerate(actions):
        obs, r, te, tr, info = env.step(a)
        if te or tr:
            nxt, _ = env.reset()
            return t, obs, info, nxt
    raise AssertionError("the episode did not end")


def test_next_step_resets_on_the_step_after_the_end():
    env_id, n = "colregs_gym/HeadOn-v2", 2
    acts = np.zeros((200, n, 2), np.float32)  # path following: head-on collision (terminated)
    venv = native(env_id, n, **FAST)
    venv.reset(seed=4)
    t_end, last_obs, last_info, next_obs = twin_episode(env_id, 4, acts[:, 0], **FAST)
    for t in range(t_end):
        venv.step(acts[t])
    obs, rew, term, trunc, infos = venv.step(acts[t_end])
    assert term.all() and not trunc.any()
    assert obs[0].tobytes() == last_obs.tobytes()
    assert infos["colregs"][0] == last_info["colregs"] and infos["_colregs"].all()
    # The next step resets, ignores the action (even a NaN one), returns reward 0 and false flags.
    bad = np.full((n, 2), np.nan, np.float32)
    obs, rew, term, trunc, infos = venv.step(bad)
    assert obs[0].tobytes() == next_obs.tobytes()
    assert rew.tolist() == [0.0] * n and not term.any() and not trunc.any()
    assert all(v.tolist() == [0.0] * n for k, v in infos["rewards"].items() if not k.startswith("_"))
    assert "colregs" not in infos and not infos["collision"].any()
    # And then steps normally.
    venv.step(acts[0])


def test_same_step_resets_within_the_ending_step():
    env_id, n = "colregs_gym/HeadOn-v2", 2
    acts = np.zeros((200, n, 2), np.float32)
    venv = native(env_id, n, AutoresetMode.SAME_STEP, **FAST)
    venv.reset(seed=4)
    t_end, last_obs, last_info, next_obs = twin_episode(env_id, 4, acts[:, 0], **FAST)
    for t in range(t_end):
        infos = venv.step(acts[t])[4]
        assert "final_obs" not in infos and "final_info" not in infos
    obs, rew, term, trunc, infos = venv.step(acts[t_end])
    assert term.all()
    assert obs[0].tobytes() == next_obs.tobytes()
    assert infos["_final_obs"].all() and infos["final_obs"][0].tobytes() == last_obs.tobytes()
    fi = infos["final_info"]
    assert infos["_final_info"].all() and fi["_colregs"].all()
    assert fi["colregs"][0] == last_info["colregs"]
    assert fi["collision"][0] == last_info["collision"] is True
    assert {k: fi["rewards"][k][0] for k in last_info["rewards"]} == last_info["rewards"]
    assert rew[0] == pytest.approx(sum(last_info["rewards"].values()), abs=1e-5)
    # The top-level entries are the reset's, as SyncVectorEnv gives them.
    assert not infos["collision"].any()
    venv.step(acts[0])


# -- seeds and threads ------------------------------------------------------------------------------


def test_env_i_is_seeded_seed_plus_i():
    venv = cg.make_vec("colregs_gym/Encounter-v2", 4)
    obs, _ = venv.reset(seed=100)
    for i in range(4):
        assert obs[i].tobytes() == cg.ColregsEnv().reset(seed=100 + i)[0].tobytes()
    obs, _ = venv.reset(seed=[5, None, 7, np.int64(9)])
    for i, s in [(0, 5), (2, 7), (3, 9)]:
        assert obs[i].tobytes() == cg.ColregsEnv().reset(seed=s)[0].tobytes()
    assert venv.unwrapped.np_random_seed == 5
    for bad in (-1, [1, 2], [1, 2, 3, -4], 1.5):
        with pytest.raises(cg.InvalidValueError, match="seed"):
            venv.reset(seed=bad)


def test_options_case_resets_every_env_into_the_case():
    venv = cg.make_vec("colregs_gym/Imazu-v2", 3)
    venv.reset(seed=0, options={"case": 5})
    want = cg.scenarios.imazu(5).data["targets"]
    for i in range(3):
        assert venv.unwrapped.env_copy(i).scenario()["targets"] == want
    for bad in (0, -1, 23, 2**70, "5"):
        with pytest.raises(cg.ColregsError, match="case"):
            venv.reset(options={"case": bad})
    with pytest.raises(cg.ColregsError, match="options"):
        venv.reset(options={"seed": 0})


_DIGEST = r"""
import hashlib, numpy as np, colregs_gym as cg
from gymnasium.vector import AutoresetMode
def digest():
    h = hashlib.sha256()
    for mode in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
        venv = cg.make_vec("colregs_gym/Encounter-v2", 48, autoreset_mode=mode, decision_steps=10)
        obs, _ = venv.reset(seed=17)
        h.update(obs.tobytes())
        rng = np.random.default_rng(0)
        for _ in range(60):
            o, r, te, tr, info = venv.step(rng.uniform(-1, 1, (48, 2)).astype(np.float32))
            for x in (o, r, te, tr):
                h.update(x.tobytes())
    return h.hexdigest()
"""


def test_results_do_not_depend_on_the_thread_count():
    scope: dict = {}
    exec(_DIGEST, scope)
    here = scope["digest"]()
    for threads in ("1", "2"):
        env = dict(os.environ, RAYON_NUM_THREADS=threads)
        out = subprocess.run([sys.executable, "-c", _DIGEST + "\nprint(digest())"], env=env,
                             capture_output=True, text=True, timeout=120, check=True)
        assert out.stdout.strip() == here, (threads, out.stderr)


# -- actions and buffers ---------------------------------------------------------------------------


@pytest.mark.parametrize("bad, named", [
    (np.zeros((3, 3), np.float32), "actions"),
    (np.zeros((2, 2), np.float32), "actions"),
    (np.zeros(2, np.float32), "actions"),
    ([["a", "b"]] * 3, "actions"),
    (np.array([["0", "0"]] * 3), "actions"),
    (np.array([[0, 0], [0, 0], [np.nan, 0]], np.float32), r"actions\[2\]"),
    (np.array([[0, 0], [np.inf, 0], [0, 0]]), r"actions\[1\]"),
    (None, "actions"),
])
def test_bad_actions_raise_and_leave_the_state_untouched(bad, named):
    acts = batch_actions(3, 40, seed=1)
    venv, twin = native("colregs_gym/Combined-v2", 3), native("colregs_gym/Combined-v2", 3)
    venv.reset(seed=0)
    twin.reset(seed=0)
    for a in acts[:10]:
        venv.step(a)
        twin.step(a)
    with pytest.raises(cg.ColregsError, match=named):
        venv.step(bad)
    for a in acts[10:]:
        s1, s2 = venv.step(a), twin.step(a)
        assert all(x.tobytes() == y.tobytes() for x, y in zip(s1[:4], s2[:4], strict=True))
        assert data_equivalence(split_colregs(s1[4])[0], split_colregs(s2[4])[0], exact=True)


def test_bad_discrete_actions_raise():
    venv = cg.make_vec("colregs_gym/HeadOn-v2", 2, action={"kind": "discrete"})
    venv.reset(seed=0)
    for bad in ([0, 65], [0, -1], [0.0, 1.0], [[1], [2]], ["1", "2"], [1]):
        with pytest.raises(cg.ColregsError, match="actions"):
            venv.step(np.asarray(bad))
    venv.step(np.array([32, 0]))


def test_out_of_box_actions_are_clipped():
    acts = batch_actions(3, 60, seed=2, scale=5.0)
    a, b = native("colregs_gym/Encounter-v2", 3, **FAST), native("colregs_gym/Encounter-v2", 3, **FAST)
    a.reset(seed=1)
    b.reset(seed=1)
    for x in acts:
        s1, s2 = a.step(x.astype(np.float64)), b.step(np.clip(x, -1, 1))
        assert all(p.tobytes() == q.tobytes() for p, q in zip(s1[:4], s2[:4], strict=True))


def test_copy_false_reuses_the_buffers_and_copy_true_does_not():
    fast = cg.make_vec("colregs_gym/HeadOn-v2", 2, copy=False)
    o0, _ = fast.reset(seed=0)
    o1, r1, te1, tr1, i1 = fast.step(np.zeros((2, 2), np.float32))
    o2, r2, te2, tr2, i2 = fast.step(np.zeros((2, 2), np.float32))
    assert o0 is o1 is o2 and r1 is r2 and te1 is te2 and tr1 is tr2
    assert i1["collision"] is i2["collision"] and i1["rewards"]["colregs"] is i2["rewards"]["colregs"]
    assert i1["rewards"] is not i2["rewards"] and i1 is not i2  # the dicts are new every step
    safe = cg.make_vec("colregs_gym/HeadOn-v2", 2)
    p0, _ = safe.reset(seed=0)
    p1, q1, u1, v1, j1 = safe.step(np.zeros((2, 2), np.float32))
    p2, q2, u2, v2, j2 = safe.step(np.zeros((2, 2), np.float32))
    assert not np.shares_memory(p1, p2) and not np.shares_memory(q1, q2)
    assert not np.shares_memory(u1, u2) and not np.shares_memory(v1, v2)
    assert not np.shares_memory(j1["collision"], j2["collision"])
    assert not np.shares_memory(j1["rewards"]["colregs"], j2["rewards"]["colregs"])
    assert p1.tobytes() != p2.tobytes()


def test_the_batch_core_refuses_unbound_and_misshapen_buffers():
    core = cg.make_vec("colregs_gym/HeadOn-v2", 2).core
    fresh = cg._core.BatchCore(cg.make_vec("colregs_gym/HeadOn-v2", 2).config, 2)
    with pytest.raises(cg.ColregsError, match="buffers"):
        fresh.step(np.zeros((2, 2), np.float32))
    d, t = core.obs_dim, cg._core.N_REWARD_TERMS
    good = [np.zeros((2, d), np.float32), np.zeros(2), np.zeros(2, bool), np.zeros(2, bool), np.zeros((2, t))]
    for i, name in enumerate(["obs", "rewards", "terminated", "truncated", "terms"]):
        bad = list(good)
        bad[i] = np.zeros((3, *good[i].shape[1:]), good[i].dtype)
        with pytest.raises(cg.ColregsError, match=name):
            fresh.bind(*bad)
    with pytest.raises(cg.ColregsError, match="obs"):
        fresh.bind(np.zeros((d, 2), np.float32).T, *good[1:])  # the right shape, not contiguous
    with pytest.raises(cg.ColregsError, match="flags"):
        fresh.bind(*good, np.zeros((3, 3), bool), np.zeros((t, 2)))
    with pytest.raises(cg.ColregsError, match="both or neither"):
        fresh.bind(*good, np.zeros((3, 2), bool))
    fresh.bind(*good)
    fresh.reset(0)
    assert fresh.step(np.zeros((2, 2), np.float32)) == 0 and good[0].any()


def test_step_before_reset_is_refused():
    with pytest.raises(gym.error.ResetNeeded):
        cg.make_vec("colregs_gym/HeadOn-v2", 2).step(np.zeros((2, 2), np.float32))


def test_render_gives_one_frame_per_env_as_the_single_env_draws_it():
    cfg = {"width": 96, "height": 64}
    venv = cg.make_vec("colregs_gym/Encounter-v2", 2, render_mode="rgb_array", render_config=cfg, record_tracks=True)
    venv.reset(seed=3)
    for _ in range(5):
        venv.step(np.zeros((2, 2), np.float32))
    frames = venv.render()
    assert isinstance(frames, tuple) and len(frames) == 2
    for i, f in enumerate(frames):
        single = gym.make("colregs_gym/Encounter-v2", render_mode="rgb_array", render_config=cfg)
        single.reset(seed=3 + i)
        for _ in range(5):
            single.step(np.zeros(2, np.float32))
        assert f.shape == (64, 96, 3) and f.dtype == np.uint8
        assert np.array_equal(f, single.render())


def test_term_names_match_the_core():
    venv = cg.make_vec("colregs_gym/HeadOn-v2", 2)
    venv.reset(seed=0)
    infos = venv.step(np.zeros((2, 2), np.float32))[4]
    assert [k for k in infos["rewards"] if not k.startswith("_")] == list(_core.reward_term_names())


def test_colregs_info_can_be_switched_off_without_changing_the_episodes():
    a = cg.ColregsVectorEnv(num_envs=4, source={"type": "thesis", "name": "head_on"})
    b = cg.ColregsVectorEnv(num_envs=4, source={"type": "thesis", "name": "head_on"}, colregs_info=False)
    oa, _ = a.reset(seed=1)
    ob, _ = b.reset(seed=1)
    zero = np.zeros((4, 2), np.float32)
    seen = False
    for _ in range(200):
        ra = a.step(zero)
        rb = b.step(zero)
        for x, y in zip(ra[:4], rb[:4], strict=True):
            np.testing.assert_array_equal(x, y)
        if ra[2].any() or ra[3].any():
            assert "colregs" in ra[4] and "colregs" not in rb[4]
            seen = True
    assert seen


@pytest.mark.parametrize("mode", MODES)
def test_without_tracks_episodes_and_reports_are_the_same(mode):
    # record_tracks=False keeps no record, but the COLREGs report comes from the online encounter
    # tracker, which has seen every simulation step: the same episodes, the same reports.
    src = {"type": "thesis", "name": "head_on"}
    a = cg.ColregsVectorEnv(num_envs=3, autoreset_mode=mode, source=src)
    b = cg.ColregsVectorEnv(num_envs=3, autoreset_mode=mode, source=src, record_tracks=False)
    assert a.colregs_info and b.colregs_info
    a.reset(seed=4)
    b.reset(seed=4)
    zero = np.zeros((3, 2), np.float32)
    reports = 0
    for _ in range(200):
        ra, rb = a.step(zero), b.step(zero)
        for x, y in zip(ra[:4], rb[:4], strict=True):
            np.testing.assert_array_equal(x, y)
        for ia, ib in ((ra[4], rb[4]), (ra[4].get("final_info", {}), rb[4].get("final_info", {}))):
            if "colregs" in ia:
                # Gymnasium's vector infos: an object array of reports (None where none ended).
                assert list(ia["colregs"]) == list(ib["colregs"])
                reports += sum(r is not None for r in ia["colregs"])
    assert reports > 0
    # With the thesis classifier the report is scored from the record: none without it.
    with pytest.raises(cg.InvalidValueError, match="colregs_info"):
        cg.ColregsVectorEnv(num_envs=2, source=src, record_tracks=False, classifier="thesis", colregs_info=True)


def test_single_env_without_tracks_reports_from_the_tracker():
    def final_info(**kw):
        env = cg.ColregsEnv(source={"type": "thesis", "name": "head_on"}, **kw)
        env.reset(seed=0)
        while True:
            _, _, terminated, truncated, info = env.step(np.zeros(2, np.float32))
            if terminated or truncated:
                return env, info

    env, with_tracks = final_info()
    env, without = final_info(record_tracks=False)
    assert without["collision"] and without["colregs"] == with_tracks["colregs"]
    assert env.colregs_report() == with_tracks["colregs"]
    env, thesis = final_info(record_tracks=False, classifier="thesis")
    assert "colregs" not in thesis
    with pytest.raises(cg.InvalidValueError, match="record_tracks"):
        env.colregs_report()


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_the_vector_envs_are_rebuilt_from_their_arguments_when_copied(how):
    import copy
    import pickle

    from colregs_gym.adapters.sb3 import ColregsVecEnv

    dup = (lambda x: pickle.loads(pickle.dumps(x))) if how == "pickle" else copy.deepcopy
    made = gym.make_vec("colregs_gym/Imazu-v2", 2, vectorization_mode="vector_entry_point")
    made.reset(seed=4)
    clone = dup(made)
    assert clone.spec == made.spec and clone.num_envs == 2
    with pytest.raises(gym.error.ResetNeeded, match="rebuilt from its config"):
        clone.step(np.zeros((2, 2), np.float32))  # the batch's state stays with the original
    a, b = made.reset(seed=7)[0], clone.reset(seed=7)[0]
    assert np.array_equal(a, b)
    for _ in range(10):
        assert np.array_equal(made.step(np.full((2, 2), 0.5, np.float32))[0], clone.step(np.full((2, 2), 0.5, np.float32))[0])
    sb3_env = ColregsVecEnv("colregs_gym/Encounter-v2", num_envs=2, seed=3)
    assert np.array_equal(dup(sb3_env).reset(), sb3_env.reset())  # seeded as it was made


def test_a_list_source_draws_its_scenarios_alike_in_vector_and_single_envs():
    """The core's ``list`` source (colregs_gym.scenarios.list_source): env i of a vector env seeded s
    draws what a single env seeded s + i draws, reset after reset, and only listed scenarios (or, with
    random_share, the generator's)."""
    listed = [cg.scenarios.random(900 + i).replace(name=f"listed-{i}") for i in range(3)]
    src = cg.scenarios.list_source(listed, random_share=0.3)
    venv = cg.make_vec("colregs_gym/Encounter-v2", 4, source=src, decision_steps=600)
    singles = [cg.ColregsEnv(source=src, decision_steps=600) for _ in range(4)]
    venv.reset(seed=40)
    for i, env in enumerate(singles):
        env.reset(seed=40 + i)
    seen = set()
    for _ in range(6):
        for i, env in enumerate(singles):
            name = venv.unwrapped.env_copy(i).scenario()["name"]
            assert name == env.scenario.name
            seen.add(name)
            env.reset()
        venv.reset()  # the next draw of every env's stream
    assert {"listed-0", "listed-1", "listed-2"} <= seen
    assert seen - {"listed-0", "listed-1", "listed-2"}, "random_share 0.3 drew no random encounter in 24"
