"""colregs-gym stress: the optimiser finds a known optimum, the search space places targets where
their CPA says, the failures it exports reproduce, the same seed gives the same result, and bad
arguments are refused before any episode runs."""

import json
import math

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym.rules import R_COL_M
from colregs_gym.tools import benchmark, cli
from colregs_gym.tools import stress as st

pytest.importorskip("cma")


def test_the_optimiser_finds_a_known_optimum_and_leaves_numpy_alone():
    target = np.array([0.2, 0.7, 0.5, 0.9, 0.1])
    np.random.seed(123)
    before = np.random.get_state()[1].copy()
    x, value = st.minimise(lambda x: float(np.sum((x - target) ** 2)), 5, 1500, seed=1)
    assert value < 1e-6 and np.abs(x - target).max() < 1e-3
    # A bound optimum: the corner (1, 0, 1) of the unit cube.
    x, _ = st.minimise(lambda x: float(-x[0] + x[1] - x[2]), 3, 300, seed=2)
    assert np.abs(x - [1, 0, 1]).max() < 1e-3
    assert (np.random.get_state()[1] == before).all()  # the global generator as it was
    assert (st.minimise(lambda x: float(x.sum()), 4, 50, seed=3)[0] == st.minimise(lambda x: float(x.sum()), 4, 50, seed=3)[0]).all()


def test_the_optimiser_counts_a_gain_below_min_gain_as_a_stall():
    # Each generation's best is 0.1 below the last: progress for min_gain 0, a stall for min_gain 3.
    # With patience 8 a stalled run restarts at its 9th generation (the 1st sets the best, 8 stall),
    # so 27 generations give 3 restarts, and none without the tolerance.
    def restarts(min_gain):
        opt = st.Optimiser(13, seed=5, min_gain=min_gain)
        for k in range(27):
            xs = opt.ask()
            opt.tell(xs, [100.0 - 0.1 * k + 0.01 * i for i in range(len(xs))])
        return opt.restarts

    assert restarts(0.0) == 0 and restarts(3.0) == 3


def test_targets_are_placed_where_their_cpa_says_and_labelled_by_the_core():
    space = st.SearchSpace.from_params()
    rng = np.random.default_rng(0)
    placed = 0
    for _ in range(200):
        x = rng.random(space.dim)
        sc, short = space.decode(x)
        if sc is None:
            continue
        placed += 1
        own = sc.data["own_ship"]
        for g, t in zip(space.genes(x), sc.data["targets"], strict=True):
            p = st.target_params(own, t)
            assert p["tcpa_s"] == pytest.approx(g["tcpa_s"], abs=1e-6)
            assert p["dcpa_m"] == pytest.approx(g["dcpa_m"], abs=1e-6)
            assert p["speed_ratio"] == pytest.approx(g["speed_mps"] / own["speed_mps"])
            assert math.dist(t["position_m"], own["position_m"]) >= 300  # the generator's min_start_range_m
            assert t["label"] == cg._core.classify_encounter(own["position_m"], own["heading_deg"], own["speed_mps"],
                                                             t["position_m"], t["heading_deg"], t["speed_mps"])
    assert placed > 50


def test_the_generators_own_encounters_lie_in_the_search_space():
    # docs/scenarios.md: a TCPA in [60, 150] s and a |DCPA| in [0, 50] m, target speeds 0.3-1.6 x own.
    for seed in range(30):
        sc = cg.scenarios.random(seed)
        for t in sc.data["targets"]:
            p = st.target_params(sc.data["own_ship"], t)
            assert 60 - 1e-6 <= p["tcpa_s"] <= 150 + 1e-6 and abs(p["dcpa_m"]) <= 50 + 1e-6
            assert 0.3 - 1e-9 <= p["speed_ratio"] <= 1.6 + 1e-9


def test_the_default_speed_ratio_covers_the_generators_situations():
    # The search space holds every speed the generator draws (module doc of tools/stress.py).
    ranges = cg._core.situation_ranges()
    five = [ranges[k]["speed_ratio"] for k in ("HO", "OT-GW", "OT-SO", "CR-GW", "CR-SO")]
    assert st.SPEED_RATIO == (min(r[0] for r in five), max(r[1] for r in five))


def test_the_neighbours_of_a_failure_are_distinct_from_it_and_keep_the_rest():
    # A neighbour that fails counts as a distinct failure (the DISTINCT rule of diversity()), and only
    # the failing target's four numbers move.
    space = st.SearchSpace.from_params()
    rng = np.random.default_rng(4)
    while True:
        x = rng.random(space.dim)
        x[0] = 0.5  # two targets
        sc, _ = space.decode(x)
        if sc is not None and sc.n_targets == 2:
            break
    probes = st._Probes(space)
    probes.around(x, 1)
    queued = [y for y, _, _ in probes.queue]
    assert 1 <= len(queued) <= 8
    ys = probes.take(8, [])
    assert ys and len(ys) <= len(queued)
    sig = space.signature(sc, 1)
    for y in ys:
        assert (y[:5] == x[:5]).all() and (y[9:] == x[9:]).all()
        assert np.count_nonzero(y != x) == 1
        other = space.signature(space.decode(y)[0], 1)
        assert st.diversity([sig, other])["distinct"] == [True, True]
    # A neighbour whose pair is within DISTINCT of a failure already found is dropped unrun, and a
    # neighbour already tried is not run again.
    again = st._Probes(space)
    again.around(x, 1)
    first = ys[0]
    known = [space.signature(space.decode(first)[0], 1)]
    rest = again.take(8, known)
    assert all((y != first).any() for y in rest) and len(rest) == len(ys) - 1
    again.around(x, 1)
    assert again.take(8, known) == []


@pytest.fixture(scope="module")
def found(tmp_path_factory):
    out = tmp_path_factory.mktemp("stress")
    r = st.stress("vo:thesis", 150, seed=25, compare=True)
    st.write_outputs(r, out)
    return r, out


def test_every_exported_failure_reproduces_with_simulate(found):
    r, out = found
    index = json.loads((out / "index.json").read_text())["failures"]
    assert index and len(index) == r["runs"]["search"]["n_failures"]
    for row in index:
        ep = cg.simulate(cg.scenarios.load(out / row["file"]), "vo:thesis")
        assert ep.collision and ep.outcome == row["outcome"] == "collision"
        assert float(ep.min_range.min()) == row["min_range_m"]
    distinct = sorted(p.name for p in (out / "distinct").iterdir())
    assert distinct == sorted(row["file"].split("/")[1] for row in index if row["distinct"])
    assert len(distinct) == r["runs"]["search"]["n_distinct"]
    # A benchmark suite as it is.
    bench = benchmark.run_benchmark([str(out / "distinct")], ["vo:thesis"], progress=False)
    assert all(row["collision"] for row in bench["rows"]) and len(bench["rows"]) == len(distinct)
    assert {"search", "uniform", "generator"} == set(r["runs"]) and all(v["episodes"] == 150 for v in r["runs"].values())
    for label, run in r["runs"].items():  # each run's closest encounter, as a scenario file
        ep = cg.simulate(cg.scenarios.load(out / "best" / f"{label}.json"), "vo:thesis")
        assert float(ep.min_range.min()) == run["best"]


def test_the_same_seed_gives_the_same_search(found, tmp_path):
    r, out = found
    again = st.stress("vo:thesis", 150, seed=25, compare=True)
    st.write_outputs(again, tmp_path)
    for name in ("index.json", "summary.md"):
        assert (tmp_path / name).read_bytes() == (out / name).read_bytes()
    other = st.stress("vo:thesis", 40, seed=8, compare=False)
    assert [f["x"] for f in other["runs"]["search"]["failures"]] != [f["x"] for f in r["runs"]["search"]["failures"][:3]]


def test_the_objectives_set_what_a_failure_is():
    close = st.stress("los", 30, seed=1, objective="closest-approach", compare=False)["runs"]["search"]
    assert close["n_failures"] > 0
    for f in close["failures"]:
        assert f["min_range_m"] < R_COL_M and f["value"] == f["min_range_m"]
    rules = st.stress("los", 30, seed=1, objective="colregs", threshold=0.8, compare=False)["runs"]["search"]
    assert rules["n_failures"] > 0 and all(f["overall"] < 0.8 and f["value"] == f["overall"] for f in rules["failures"])
    hit = st.stress("los", 30, seed=1, objective="collision", compare=False)["runs"]["search"]
    assert hit["n_failures"] > 0 and all(f["collision"] and f["outcome"] == "collision" for f in hit["failures"])


def test_diversity_counts_distinct_failures_and_clusters(found):
    a = (("HO", 1), np.array([0.5, 0.5, 0.5, 0.5]))
    near = (("HO", 1), np.array([0.55, 0.5, 0.5, 0.5]))  # within DISTINCT of a
    apart = (("HO", 1), np.array([0.5, 0.5, 0.5, 0.7]))  # DISTINCT away, same cluster
    wrapped = (("HO", 1), np.array([0.98, 0.1, 0.1, 0.1]))
    wrapped2 = (("HO", 1), np.array([0.02, 0.1, 0.1, 0.1]))  # 0.04 of the circle from the last
    other = (("CR-GW", 1), np.array([0.5, 0.5, 0.5, 0.5]))
    d = st.diversity([a, near, apart, wrapped, wrapped2, other])
    assert d["distinct"] == [True, False, True, True, False, True]
    assert d["kinds"] == {"CR-GW": 1, "HO": 3} and d["clusters"] == 3
    # The same failing pair with another number of targets: distinct, but one pair once the number of
    # targets is left out of the key (the search's n_distinct_pairs, what --strategy shrink is read by).
    v = np.array([0.5, 0.2, 0.3, 0.4])
    assert st.diversity([(("CR-SO", 3), v), (("CR-SO", 1), v)])["distinct"] == [True, True]
    assert st.diversity([(("CR-SO", 0), v), (("CR-SO", 0), v)])["distinct"] == [True, False]
    assert 0 < found[0]["runs"]["search"]["n_distinct_pairs"] <= found[0]["runs"]["search"]["n_distinct"]


def test_the_near_miss_strategy_draws_uniformly_then_descends_from_near_misses():
    budget = 60
    r = st.stress("vo:thesis", budget, seed=4, compare=False, strategy="near-miss")
    again = st.stress("vo:thesis", budget, seed=4, compare=False, strategy="near-miss")
    run = r["runs"]["search"]
    assert run["episodes"] == budget and r["strategy"] == "near-miss"
    assert [f["x"] for f in again["runs"]["search"]["failures"]] == [f["x"] for f in run["failures"]]
    # The first quarter of the budget: the feasible uniform draws of the strategy's own stream, in order.
    space = st.SearchSpace.from_params(None, 4)
    rng = np.random.default_rng([4, 1])
    draws: list[list[float]] = []
    while len(draws) < budget // 4:
        x = rng.random(space.dim)
        if space.decode(x)[0] is not None:
            draws.append(x.tolist())
    first = [f for f in run["failures"] if f["episode"] <= budget // 4]
    assert first and all(f["x"] == draws[f["episode"] - 1] for f in first)
    # After them, the descents from the near misses and the neighbours of the failures find more.
    assert any(f["episode"] > budget // 4 for f in run["failures"])
    for f in run["failures"]:
        assert f["collision"] and f["outcome"] == "collision"
    # The default strategy is unchanged by the option.
    assert st.stress("vo:thesis", 30, seed=4, compare=False)["strategy"] == "cma-es"


def _feasible(space, rng, n_targets):
    while True:
        x = rng.random(space.dim)
        x[0] = (n_targets - 0.5) / space.max_targets
        sc, _ = space.decode(x)
        if sc is not None and sc.n_targets == n_targets:
            return x, sc


def test_the_shrink_neighbours_keep_the_failing_pair_with_fewer_targets():
    # The same failing target placed in an encounter with each smaller number of targets: its course,
    # speed, TCPA and DCPA relative to the own ship (target_params, from the placed positions) and its
    # situation are unchanged, since a target's placement depends on its own four numbers alone.
    space = st.SearchSpace.from_params()
    x, sc = _feasible(space, np.random.default_rng(7), 3)
    for target in (0, 2):
        probes = st._Probes(space, shrink=True)
        probes.around(x, target)
        plain = st._Probes(space)
        plain.around(x, target)
        extra = probes.queue[len(plain.queue):]
        assert [(y.tolist(), t) for y, t, _ in probes.queue[: len(plain.queue)]] == [(y.tolist(), t) for y, t, _ in plain.queue]
        assert len(extra) == 2  # one and two targets
        want = st.target_params(sc.data["own_ship"], sc.data["targets"][target])
        for (y, t, _), n in zip(extra, (1, 2), strict=True):
            small, _ = space.decode(y)
            assert small is not None and small.n_targets == n
            got = st.target_params(small.data["own_ship"], small.data["targets"][t])
            assert all(math.isclose(got[k], want[k], rel_tol=1e-9, abs_tol=1e-6) for k in want)
            assert small.data["targets"][t]["label"] == sc.data["targets"][target]["label"]
    # The default's neighbours are unchanged: no fewer-target encounter.
    assert len(plain.queue) <= 8


def test_the_shrink_strategy_does_not_run_points_near_a_failure_found(monkeypatch):
    # A stand-in optimiser proposes a failure of the default search, then (every later generation) a
    # point that moves that failing target's DCPA by a twentieth of DISTINCT, beside a far point: the
    # near point is told the penalty and never run; the far point is run.
    r = st.stress("vo:thesis", 150, seed=25, compare=False)
    fail = next(f for f in r["runs"]["search"]["failures"] if f["distinct"])
    x_fail = np.array(fail["x"])
    x_near = x_fail.copy()
    x_near[4 + 4 * fail["target"]] += 0.05 * st.DISTINCT * (1 if x_near[4 + 4 * fail["target"]] < 0.5 else -1)
    space = st.SearchSpace.from_params(None, 25)
    x_far, _ = _feasible(space, np.random.default_rng(3), 1)
    told: list[tuple[list[float], float]] = []

    class Stand:
        popsize, restarts = 2, 0

        def __init__(self, *a, **k):
            self.n = 0

        def ask(self):
            self.n += 1
            return [x_fail] if self.n == 1 else [x_near, x_far]

        def tell(self, xs, values, near=None):
            told.extend((x.tolist(), v) for x, v in zip(xs, values, strict=True))

    ran: list[list[list[float]]] = []
    real = st.evaluate_many

    def record(scs, r, **k):
        ran.extend([t["position_m"] for t in sc.data["targets"]] for sc in scs)
        return real(scs, r, **k)

    monkeypatch.setattr(st, "Optimiser", Stand)
    monkeypatch.setattr(st, "evaluate_many", record)
    out = st.stress("vo:thesis", 40, seed=25, compare=False, strategy="shrink")
    assert out["runs"]["search"]["episodes"] == 40 and out["runs"]["search"]["failures"][0]["x"] == fail["x"]
    near_sc, _ = space.decode(x_near)
    assert near_sc is not None and [t["position_m"] for t in near_sc.data["targets"]] not in ran
    far_sc, _ = space.decode(x_far)
    assert [t["position_m"] for t in far_sc.data["targets"]] in ran
    assert told and all(v == st._TABU["collision"] for x, v in told if x == x_near.tolist())
    assert any(x == x_far.tolist() and v < st._TABU["collision"] for x, v in told)


def _moved(x, y, n):
    """``(number, sign)`` when ``y`` moves one of the four numbers of each of the first ``n`` targets of
    ``x`` the same way by PROBE_STEP (the course round the circle, another number held at its bound),
    the rest as it was; else None."""
    for j in range(4):
        for sign in (1.0, -1.0):
            want = np.array(x, float)
            for k in range(n):
                c = 1 + 4 * k + j
                want[c] = (want[c] + sign * st.PROBE_STEP) % 1.0 if j == 0 else min(max(want[c] + sign * st.PROBE_STEP, 0.0), 1.0)
            if np.allclose(want, y, rtol=0, atol=1e-12):
                return j, sign
    return None


def test_the_co_move_neighbours_move_every_target_the_same_way():
    # co-move: a failure with n > 1 targets also has the 8 neighbours that move one number of all its
    # targets at once. A target's placement depends on its own four numbers alone, so on the placed
    # scenario (target_params) every target's course is 45 deg round from where it was (PROBE_STEP of
    # the circle) or its TCPA 11.25 s later or earlier (PROBE_STEP of the generator's 60-150 s,
    # docs/scenarios.md), held at the range's bound.
    space = st.SearchSpace.from_params()
    x, sc = _feasible(space, np.random.default_rng(7), 3)
    shrink = st._Probes(space, shrink=True)
    shrink.around(x, 1)
    co = st._Probes(space, shrink=True, comove=True)
    co.around(x, 1)
    assert [(y.tolist(), t, a) for y, t, a in co.queue[: len(shrink.queue)]] == [(y.tolist(), t, a) for y, t, a in shrink.queue]
    extra = co.queue[len(shrink.queue):]
    assert 6 <= len(extra) <= 8 and all(a and t == 1 for _, t, a in extra)  # at most the TCPA / speed moves out of range
    before = [st.target_params(sc.data["own_ship"], t) for t in sc.data["targets"]]
    checked = 0
    for y, _, _ in extra:
        j, sign = _moved(x, y, 3)
        moved, _ = space.decode(y)
        if moved is None:
            continue
        assert moved.n_targets == 3
        for old, t in zip(before, moved.data["targets"], strict=True):
            new = st.target_params(moved.data["own_ship"], t)
            if j == 0:
                assert st._wrap_deg(new["course_deg"] - old["course_deg"]) == pytest.approx(sign * 45.0, abs=1e-6)
                checked += 1
            elif j == 2:
                assert new["tcpa_s"] == pytest.approx(min(max(old["tcpa_s"] + sign * 11.25, 60.0), 150.0), abs=1e-6)
                checked += 1
    assert checked >= 3
    # They are run though their failing pair is a plain neighbour's (whose own tried list would drop
    # them), and a failure with one target has none.
    taken = co.take(100, [])
    assert sum(1 for y in taken if _moved(x, y, 3)) >= 2
    one, _ = _feasible(space, np.random.default_rng(3), 1)
    lone = st._Probes(space, shrink=True, comove=True)
    lone.around(one, 0)
    assert lone.queue and not any(a for _, _, a in lone.queue)


def test_the_co_move_strategy_runs_them_and_finds_failures_there():
    # A co-move search on a seed whose first failures have several targets: some of its distinct
    # failures are co-moves of an earlier failure (none is in the shrink search, which has no such
    # neighbours), and the same seed gives the same search.
    runs = {s: st.stress("vo:thesis", 100, seed=25, compare=False, strategy=s)["runs"]["search"] for s in ("shrink", "co-move")}

    def co_moved(run):
        fs = run["failures"]
        return [f for i, f in enumerate(fs) if f["distinct"] and any(
            len(g["targets"]) == len(f["targets"]) > 1 and _moved(g["x"], f["x"], len(g["targets"])) for g in fs[:i])]

    assert len(co_moved(runs["co-move"])) >= 3 and co_moved(runs["shrink"]) == []
    again = st.stress("vo:thesis", 100, seed=25, compare=False, strategy="co-move")["runs"]["search"]
    assert [f["x"] for f in again["failures"]] == [f["x"] for f in runs["co-move"]["failures"]]


def test_the_descend_strategy_descends_from_near_misses_until_the_first_failure(monkeypatch):
    # descend: until the first failure, a CMA-ES generation that passed within NEAR_MISS_M (25 m) of a
    # target without contact is followed by a descent from its nearest miss, whose first round moves
    # the closest target's course by 5 % of the circle (18 deg) or its TCPA by 5 % of the generator's
    # 60-150 s (4.5 s) either way (NEAR_MISS_STEP, docs/scenarios.md), the rest of the encounter kept.
    # On seed 111 co-move's CMA-ES creeps through passes of a few metres for over 100 episodes;
    # the descents reach contact within the budget of 60.
    ran: list = []  # (scenario, closest approach, collision) of every episode run, in order
    descents: list = []  # (episodes run before the descent, its start point, its target)
    real_many, real_descend = st.evaluate_many, st._descend

    def logged(scs, *a, **k):
        eps = real_many(scs, *a, **k)
        ran.extend((ep.scenario, float(ep.min_range.min()), ep.collision) for ep in eps)
        return eps

    def descend(x, value, target, run):
        descents.append((len(ran), np.array(x), target))
        return real_descend(x, value, target, run)

    monkeypatch.setattr(st, "evaluate_many", logged)
    monkeypatch.setattr(st, "_descend", descend)
    run = st.stress("vo:thesis", 60, seed=111, compare=False, strategy="descend")["runs"]["search"]
    assert descents and run["failures"]
    first = run["failures"][0]["episode"]
    assert all(k < first for k, _, _ in descents)  # none after the first failure
    space = st.SearchSpace.from_params(None, 111)
    checked = 0
    for k, x, target in descents:
        assert not any(c for _, _, c in ran[:k])
        start, _ = space.decode(x)
        assert min(d for sc, d, _ in ran[:k] if sc.data["targets"] == start.data["targets"]) < st.NEAR_MISS_M
        old = [st.target_params(start.data["own_ship"], t) for t in start.data["targets"]]
        for sc, _, _ in ran[k : k + 8]:
            new = [st.target_params(sc.data["own_ship"], t) for t in sc.data["targets"]]
            for i, (o, n) in enumerate(zip(old, new, strict=True)):
                if i != target:
                    assert n == pytest.approx(o, abs=1e-6)
            dc, dt = st._wrap_deg(new[target]["course_deg"] - old[target]["course_deg"]), new[target]["tcpa_s"] - old[target]["tcpa_s"]
            if abs(dc) > 1e-6:
                assert abs(dc) == pytest.approx(18.0, abs=1e-6) and dt == pytest.approx(0.0, abs=1e-6)
                checked += 1
            elif abs(dt) > 1e-6:
                assert abs(dt) == pytest.approx(4.5, abs=1e-6)
                checked += 1
    assert checked >= 4
    # co-move, the same search without the descents, has not reached contact in that budget.
    assert st.stress("vo:thesis", 60, seed=111, compare=False, strategy="co-move")["runs"]["search"]["failures"] == []


@pytest.mark.parametrize("kwargs, field, allowed", [
    (dict(budget=0), "budget", "an integer > 0"),
    (dict(budget=10, objective="nearest"), "objective", "collision, closest-approach, colregs"),
    (dict(budget=10, seed=-1), "seed", "an integer in [0, 2**31)"),
    (dict(budget=10, threshold=1.5), "threshold", "(0, 1]"),
    (dict(budget=10, backend="dask"), "backend", "local, ray"),
    (dict(budget=10, strategy="sobol"), "strategy", "cma-es, near-miss, shrink, co-move, descend"),
    (dict(budget=10, strategy="shrink", objective="closest-approach"), "strategy", "objective collision or colregs"),
    (dict(budget=10, strategy="co-move", objective="closest-approach"), "strategy", "objective collision or colregs"),
    (dict(budget=10, strategy="near-miss", objective="colregs"), "strategy", "objective collision"),
    (dict(budget=10, strategy="descend", objective="colregs"), "strategy", "objective collision"),
    (dict(budget=10, strategy="descend", objective="closest-approach"), "strategy", "objective collision"),
    (dict(budget=10, suite_params={"speed_ratio": [1.2, 0.4]}), "suite_params.speed_ratio", "low <= high"),
    (dict(budget=10, suite_params={"islands": 2}), "suite_params.islands", "speed_ratio"),
    (dict(budget=10, suite_params={"tcpa": [60, 90]}), "tcpa", "tcpa_s"),
    (dict(budget=10, suite_params={"max_targets": 40}), "max_targets", "..=32"),
])
def test_bad_arguments_are_refused_before_any_episode(monkeypatch, kwargs, field, allowed):
    monkeypatch.setattr(st, "evaluate_many", lambda *a, **k: pytest.fail("an episode ran"))
    with pytest.raises(cg.ColregsError) as e:
        st.stress("vo:thesis", **kwargs)
    assert field in str(e.value) and allowed in str(e.value)


def test_the_cli_writes_a_suite_and_refuses_bad_arguments(tmp_path, capsys):
    out = tmp_path / "run"
    assert cli.main(["stress", "--policy", "los", "--budget", "20", "--seed", "2", "--out", str(out), "--no-compare",
                     "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "| search | 20 |" in text and (out / "summary.md").exists() and (out / "index.csv").exists()
    for argv, words in [
        (["--budget", "5", "--out", str(out)], ["--policy/--model", "one of them"]),
        (["--policy", "vo:nope", "--budget", "5", "--out", str(out)], ["policy", "vo:nope", "vo:thesis"]),
        (["--model", str(tmp_path / "none.zip"), "--budget", "5", "--out", str(out)], ["none.zip", "no such model file"]),
        (["--policy", "los", "--budget", "5", "--suite-params", "[1]", "--out", str(out)], ["--suite-params", "a JSON object"]),
        (["--policy", "los", "--budget", "5", "--strategy", "sobol", "--out", str(out)], ["strategy", "sobol", "cma-es, near-miss, shrink, co-move, descend"]),
        (["--policy", "los", "--budget", "5", "--out", str(out / "summary.md" / "x")], ["summary.md", "not a directory"]),
    ]:
        assert cli.main(["stress", *argv, "--no-progress"]) == 2
        err = capsys.readouterr().err
        assert all(w in err for w in words), err


def test_training_envs_replay_every_failure_beside_random_encounters(found):
    import gymnasium as gym

    _, out = found
    files = sorted((out / "distinct").iterdir())
    fns = st.training_envs(out / "distinct", random_envs=2)
    assert len(fns) == len(files) + 2
    for fn, path in zip(fns, files, strict=False):
        env = fn()
        env.reset(seed=0)
        assert env.scenario == cg.scenarios.load(path)
    vec = gym.vector.SyncVectorEnv(fns)
    obs, _ = vec.reset(seed=0)
    assert obs.shape[0] == len(files) + 2
    vec.step(vec.action_space.sample())
    vec.close()
    with pytest.raises(cg.ColregsError, match="random_envs"):
        st.training_envs(out / "distinct", random_envs=-1)
    with pytest.raises(cg.ColregsError, match="source"):
        st.training_envs(out / "distinct", source={"type": "random"})


@pytest.mark.filterwarnings("ignore:.*no observation statistics:UserWarning")  # an untrained bare model
def test_a_saved_models_failures_reproduce_with_evaluate(tmp_path):
    sb3 = pytest.importorskip("stable_baselines3")
    from colregs_gym.agents.models import save_model

    path = tmp_path / "tiny.json"  # the safe format: a saved model loads without trusting its author
    save_model(path, sb3.PPO("MlpPolicy", cg.ColregsEnv(), n_steps=16, batch_size=16, device="cpu", seed=0), None, {})
    short = {"duration_s": 45, "tcpa_s": [25, 35], "min_start_range_m": 100}  # short episodes
    r = st.stress(str(path), 6, seed=0, objective="closest-approach", compare=False, suite_params=short)
    assert r["policy"] == "model:tiny" and r["runs"]["search"]["episodes"] == 6
    st.write_outputs(r, tmp_path / "out")
    failures = r["runs"]["search"]["failures"]
    assert failures  # an untrained policy passes close
    for i, f in enumerate(failures):
        ep = cg.evaluate(cg.scenarios.load(tmp_path / "out" / "failures" / f"{i:04d}.json"), str(path))
        assert ep.outcome == f["outcome"] and float(ep.min_range.min()) == f["min_range_m"]


def test_the_docs_table_script_reads_the_summaries(found, capsys):
    import importlib.util
    import pathlib

    r, out = found
    path = pathlib.Path(__file__).parents[2] / "scripts" / "stress_table.py"
    spec = importlib.util.spec_from_file_location("stress_table", path)
    table = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(table)
    table.main([str(out)])
    text = capsys.readouterr().out
    runs = r["runs"]
    assert f"| search | {runs['search']['n_distinct']} ({runs['search']['clusters']}) |" in text
    assert f"| generator | {runs['generator']['n_distinct']} ({runs['generator']['clusters']}) |" in text
    if runs["generator"]["n_distinct"]:
        assert f"ratio of totals {runs['search']['n_distinct'] / runs['generator']['n_distinct']:.2f}" in text
    # The breadth rows: one run, so each mean is the run's own count and each interval a point.
    c = {lb: runs[lb]["clusters"] for lb in ("search", "generator", "uniform")}
    k = {lb: len(runs[lb]["kinds"]) for lb in ("search", "generator", "uniform")}
    assert (f"| clusters | {c['search']:.1f} ({c['search']:.1f}-{c['search']:.1f}) | "
            f"{c['generator']:.1f} ({c['generator']:.1f}-{c['generator']:.1f}) |") in text
    diff = c["search"] - c["uniform"]
    assert f"{diff:+.1f} ({diff:+.1f} to {diff:+.1f}) |\n" in text
    assert f"| situation kinds | {k['search']:.1f} ({k['search']:.1f}-{k['search']:.1f}) |" in text
    # The pair count (number of targets left out of the key) and the count against the mean generator.
    p = runs["search"]["n_distinct_pairs"]
    assert f"search {p:.1f} ({p:.1f}-{p:.1f})" in text
    g = runs["generator"]["n_distinct"]
    assert f"against the mean generator count {g:.2f}" in text
