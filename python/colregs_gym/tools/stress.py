"""``colregs-gym stress``: search the encounter space for the encounters where a policy fails, and keep
them as a suite (adaptive stress testing by falsification: CMA-ES, Hansen 2016, over the encounter
generator's continuous parameters).

The search space (:class:`SearchSpace`) is the random generator's (``docs/scenarios.md``): the own
ship of the generator's scenario for the settings in force (start, route, speed, duration, vessel,
controller, sea state), and 1..K targets, each set by four numbers: its course relative to the own
heading (the whole circle), its speed as a share of the own speed (``speed_ratio``, default
[0.3, 1.6], which covers the generator's ranges for all five situations), the desired TCPA
(``tcpa_s``) and the signed DCPA (``dcpa_m``, the side as the generator's: positive to the right of
the relative velocity). Each target is placed as the generator places it (both ships holding their
velocities meet after TCPA at DCPA); its situation is what the core's two-angle classifier
(``colregs_gym._core.classify_encounter``) says at the start, and a target whose situation is not in
``situations``, or that starts closer than ``min_start_range_m``, makes the point infeasible (no
episode runs). Targets hold course and speed. Every scenario is validated by the core
(:class:`~colregs_gym.scenarios.Scenario`).

The optimiser (:class:`Optimiser`) is CMA-ES (``pip install "colregs-gym[stress]"``) over the unit
cube of those numbers, restarted when it stalls (in turn from a random mean and from the last run's
nearest miss) and, for ``collision`` and ``colregs``, from every new failure (its neighbourhood
holds more). For those two objectives every new distinct failure also has its neighbours run before
CMA-ES goes on (:class:`_Probes`): its failing target moved by :data:`PROBE_STEP` (more than
:data:`DISTINCT`) of one of its four ranges either way, the rest of the encounter kept, and the
neighbours of a neighbour that fails in turn, so a failing region is covered at the resolution at
which failures count as distinct. The optimiser has its own random stream
(numpy's global generator, which ``cma`` draws from, is swapped in and out around every call), so the
same seed gives the same search bit for bit. What it minimises is the episode's objective
(:data:`OBJECTIVES`): ``collision`` and ``closest-approach`` the smallest centre distance to any
target [m], ``colregs`` the overall COLREGs score; a failure is hull contact, a pass inside R_col
(the scorer's :data:`colregs_gym.rules.R_COL_M`, or contact) or an overall score below
``threshold``. For ``collision`` and ``colregs`` a point near a failure already found (the same
failing pair, every number within :data:`DISTINCT` of its range) is told the objective plus a
penalty, so the search moves on to new failures instead of finding one again; ``closest-approach``
drives the closest approach as low as it goes, without that penalty.

``strategy="near-miss"`` (``--strategy``, ``collision`` only) spends the budget for breadth instead:
:data:`NEAR_MISS_SHARE` of it on uniform draws from the search space (a random stream of its own),
then, closest first, from each draw that passed within :data:`NEAR_MISS_M` without contact and whose
pair is not within :data:`CLUSTER` of a failure already found, a descent toward contact (its closest
target's four numbers moved by :data:`NEAR_MISS_STEP` either way, 8 episodes a round, the step halved
when none comes closer, at most :data:`NEAR_MISS_ROUNDS` rounds, stopping at a new failure), with the
neighbours of every new failure run as above; what budget is left goes to CMA-ES as in the default.
Near misses are more common than collisions in uniform draws, so each converted one is a failure in a
cluster of its own: more clusters and situation kinds than the default, fewer distinct failures for a
method whose failures lie in a few large regions (``vo:thesis``; docs/benchmark.md has the figures).

``strategy="shrink"`` (``collision`` and ``colregs``) is ``cma-es`` with two changes. (1) A point
CMA-ES proposes is not run when one of its targets is within :data:`DISTINCT` of a failure already
found (same situation and number of targets): it is told the penalty as if it had failed again there
(about a tenth of the default's CMA-ES episodes are such points). (2) The neighbours of a new failure
with more than one target also include the same encounter with fewer targets, its failing target kept
(moved to the first slot when it would be dropped, the others in order): whether the failure needs
the other ships. Such a failure counts as distinct (its number of targets differs), but its failing
pair's four numbers are the same, so docs/benchmark.md reports the count with the number of targets
left out of the key beside it.

``strategy="co-move"`` (``collision`` and ``colregs``) is ``shrink`` with 8 more neighbours for a new
failure with more than one target: one of the four numbers moved by :data:`PROBE_STEP` the same way for
every target at once (the course round the circle; another target's number that would leave its range
is held at the bound, and a move that takes the failing target's out of its range is not made). A
failure that needs the other ships (it does not happen with fewer targets) lies in a thin region of
the space: moving its failing target alone breaks the trap, moving the whole picture keeps more of
it. Such a neighbour's failing pair differs from the failure's by :data:`PROBE_STEP`, so a
neighbour that fails is distinct, as for the others.

``strategy="descend"`` (``collision`` only) is ``co-move`` that does not wait for CMA-ES to reach
contact on its own: until the first failure, each CMA-ES generation that passed within
:data:`NEAR_MISS_M` of a target without contact has a descent from its nearest miss, the descent of
``near-miss`` (its closest target's four numbers moved by :data:`NEAR_MISS_STEP` either way, at most
:data:`NEAR_MISS_ROUNDS` rounds, stopping at a failure), and CMA-ES restarts at once from the
failure a descent finds. CMA-ES on the closest centre distance can creep for a hundred episodes
and more through passes a few metres wide without touching a hull, and a run whose first failure
comes late has little budget left to cover it (the runs with the fewest failures were those).
For the same reason a generation counts as progress toward the restart rule only when it comes
:data:`DESCEND_MIN_GAIN_M` closer than the best so far (a CMA-ES that gains centimetres a
generation never stalls). After the first failure the search is ``co-move``'s, with that restart
rule. Its known weakness: a search that passes a target within :data:`NEAR_MISS_M` in nearly
every generation without contact has a descent (up to 24 episodes) after nearly every generation,
so it restarts late (two ``sbg:improved`` runs in 200 found no failure; docs/benchmark.md).

``stress`` compares the search with random sampling at the same budget: the generator's own random
suite (``random:SEED`` for ``budget`` seeds), and uniform draws from the search space. Distinct
failures, situation kinds and clusters are counted the same way for all three (:func:`diversity`).
"""

from __future__ import annotations

import contextlib
import csv
import json
import math
import os
import time
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _core, scenarios
from ..env import ColregsEnv
from ..episode import Episode
from ..evaluation import evaluate, evaluate_many
from ..metrics import bottleneck
from ..policies import Resolved, resolve_policy
from ..rules import R_COL_M
from ..scenarios import Scenario
from .progress import Progress

__all__ = ["OBJECTIVES", "BACKENDS", "STRATEGIES", "DISTINCT", "CLUSTER", "SearchSpace", "Optimiser", "minimise", "judge",
           "target_params", "diversity", "stress", "write_outputs", "format_summary", "training_envs"]

#: What a search drives toward (``--objective``).
OBJECTIVES = ("collision", "closest-approach", "colregs")
#: Where the episodes run.
BACKENDS = ("local", "ray")
#: How the search spends its budget (``--strategy``): ``cma-es`` (the default, tuned for the distinct
#: count) or ``near-miss`` (first uniform draws, then a local descent from each near miss, for breadth;
#: ``collision`` objective only). docs/benchmark.md has the figures of both.
STRATEGIES = ("cma-es", "near-miss", "shrink", "co-move", "descend")
#: ``near-miss``: the share of the budget spent on uniform draws first, the closest approach [m] below
#: which a draw that did not collide is a near miss, the step of the descent from it (a share of each
#: of its closest target's four ranges, halved when no neighbour comes closer) and its most rounds
#: (8 neighbours a round). Chosen on tuning seeds 100-119 (docs/benchmark.md).
#: ``shrink`` (``collision`` and ``colregs``): ``cma-es`` with two changes (module doc): a CMA-ES point
#: one of whose targets is within :data:`DISTINCT` of a failure found is told the penalty unrun, and a
#: new failure's neighbours include the same encounter with fewer targets. ``co-move``: ``shrink``,
#: and a multi-target failure's neighbours also move every target's same number at once (module doc).
#: ``descend`` (``collision``): ``co-move``, and until the first failure a ``near-miss`` descent from each
#: CMA-ES generation's nearest miss (module doc).
NEAR_MISS_SHARE = 0.25
NEAR_MISS_M = 25.0
NEAR_MISS_STEP = 0.05
NEAR_MISS_ROUNDS = 3
#: ``descend``: a CMA-ES generation counts as progress only when its best closest approach is this much
#: [m] below the run's best so far (else it counts toward the restart after ``patience`` generations).
DESCEND_MIN_GAIN_M = 3.0
#: Two failures are the same encounter when their failing pairs have the same situation and number of
#: targets and each of the pair's four numbers (course, speed ratio, TCPA, DCPA) is within this share
#: of its range of the other's.
DISTINCT = 0.1
#: Failures within this share of every range of each other (chained) form one cluster.
CLUSTER = 0.25
#: The search space's own setting (beside the generator's) and its default: the target speed as a
#: share of the own speed, the hull of the generator's ranges of the five situations
#: (``_core.situation_ranges()``: OT-GW's 0.3 to OT-SO's 1.6; tested).
SPEED_RATIO = (0.3, 1.6)
#: Generator settings that do not apply to the search (its targets hold course and speed; islands are
#: placed clear of the generator's own targets, not of the search's).
NOT_APPLICABLE = ("waypoint_share", "islands", "island_radius_m", "island_clearance_m")
#: What a point near a failure already found is told beyond its objective (in the objective's unit),
#: and what an infeasible point is told. ``closest-approach`` has none: it drives the closest approach
#: as low as it goes (refining a failure is welcome there), where the others look for new failures.
_TABU = {"collision": 1000.0, "closest-approach": 0.0, "colregs": 1.0}
_INFEASIBLE = 1e6


def _require_cma() -> Any:
    try:
        import cma
    except ImportError:
        raise _core.invalid_value("optimiser", "'cma'", "an installed cma: pip install 'colregs-gym[stress]'") from None
    return cma


# -- the search space ----------------------------------------------------------------------------


def _wrap_deg(a: float) -> float:
    """``a`` wrapped to [-180, 180) [deg]."""
    return (a + 180.0) % 360.0 - 180.0


def target_params(own: Mapping[str, Any], target: Mapping[str, Any]) -> dict[str, float]:
    """A target's four numbers of the search space (module doc), read off a scenario's own ship and
    target: ``course_deg`` relative to the own heading, ``speed_ratio``, ``tcpa_s`` and the signed
    ``dcpa_m`` (the core's CPA of both ships at constant velocity; positive to the right of the
    relative velocity)."""
    po, pt = np.asarray(own["position_m"], float), np.asarray(target["position_m"], float)
    vo, vt = _velocity(own["heading_deg"], own["speed_mps"]), _velocity(target["heading_deg"], target["speed_mps"])
    t_cpa, d_cpa = _core.cpa(po.tolist(), vo.tolist(), pt.tolist(), vt.tolist())
    rel = vt - vo
    normal = np.array([-rel[1], rel[0]])
    side = float(np.dot((pt + vt * t_cpa) - (po + vo * t_cpa), normal))
    return {"course_deg": _wrap_deg(float(target["heading_deg"]) - float(own["heading_deg"])),
            "speed_ratio": float(target["speed_mps"]) / float(own["speed_mps"]),
            "tcpa_s": float(t_cpa), "dcpa_m": math.copysign(float(d_cpa), side)}


def _velocity(heading_deg: float, speed: float) -> np.ndarray:
    """NED velocity [m/s] of a course [deg, clockwise from north] and speed."""
    a = math.radians(float(heading_deg))
    return float(speed) * np.array([math.cos(a), math.sin(a)])


@dataclass(frozen=True)
class SearchSpace:
    """The encounters a search draws from (module doc): ``generator`` the random generator's settings
    in force (its defaults with the user's), ``speed_ratio`` the target speed's range as a share of the
    own speed, ``base`` the generator's scenario whose own ship, duration and sea state every
    encounter keeps."""

    generator: dict[str, Any]
    speed_ratio: tuple[float, float]
    base: dict[str, Any]

    @classmethod
    def from_params(cls, params: Mapping[str, Any] | None = None, seed: int = 0) -> SearchSpace:
        """The space of ``params`` (``--suite-params``): the generator's settings (checked by the core)
        and ``speed_ratio``; ``seed`` draws the sea state when the settings ask for a current or wind."""
        if params is not None and not isinstance(params, Mapping):
            raise _core.invalid_value("suite_params", repr(params), "a mapping of generator settings")
        params = dict(params or {})
        for key in NOT_APPLICABLE:
            if key in params:
                raise _core.invalid_value(f"suite_params.{key}", repr(params[key]),
                                          "not a search setting (the search's targets hold course and speed in open "
                                          f"sea); its settings: speed_ratio and the generator's except {', '.join(NOT_APPLICABLE)}")
        ratio = params.pop("speed_ratio", SPEED_RATIO)
        if (not isinstance(ratio, Sequence) or len(ratio) != 2
                or not all(isinstance(r, int | float) and not isinstance(r, bool) for r in ratio)
                or not 0 < ratio[0] <= ratio[1] <= 5):
            raise _core.invalid_value("suite_params.speed_ratio", repr(ratio), "[low, high] with 0 < low <= high <= 5")
        gen = dict(_core.random_config_defaults(), **params)
        base = scenarios.random(seed, **params).data  # the core checks every generator setting by name
        return cls(gen, (float(ratio[0]), float(ratio[1])), base)

    @property
    def max_targets(self) -> int:
        return int(self.generator["max_targets"])

    @property
    def dim(self) -> int:
        """The unit cube's dimension: the number of targets, then four numbers per target slot."""
        return 1 + 4 * self.max_targets

    def ranges(self) -> dict[str, tuple[float, float]]:
        """Each target number's range (the signed DCPA's is ``[-max, max]``)."""
        d = float(self.generator["dcpa_m"][1])
        return {"course_deg": (-180.0, 180.0), "speed_ratio": self.speed_ratio,
                "tcpa_s": (float(self.generator["tcpa_s"][0]), float(self.generator["tcpa_s"][1])), "dcpa_m": (-d, d)}

    def n_targets(self, x: np.ndarray) -> int:
        """The number of targets a point of the unit cube sets (its first number, in equal bins from
        the generator's ``min_targets`` to ``max_targets``)."""
        lo, hi = int(self.generator["min_targets"]), self.max_targets
        return lo + min(int(x[0] * (hi - lo + 1)), hi - lo)

    def targets_gene(self, n: int) -> float:
        """The first number of the unit cube that sets ``n`` targets (the middle of its bin)."""
        lo = int(self.generator["min_targets"])
        return (n - lo + 0.5) / (self.max_targets - lo + 1)

    def genes(self, x: np.ndarray) -> list[dict[str, float]]:
        """The targets a point of the unit cube sets (before placing them)."""
        n = self.n_targets(x)
        own_speed = float(self.base["own_ship"]["speed_mps"])
        (r0, r1), (t0, t1) = self.speed_ratio, self.generator["tcpa_s"]
        d0, d1 = self.generator["dcpa_m"]
        out = []
        for k in range(n):
            u = x[1 + 4 * k : 5 + 4 * k]
            out.append({"course_deg": -180.0 + 360.0 * float(u[0]), "speed_mps": own_speed * (r0 + (r1 - r0) * float(u[1])),
                        "tcpa_s": t0 + (t1 - t0) * float(u[2]),
                        "dcpa_m": math.copysign(d0 + (d1 - d0) * abs(2.0 * float(u[3]) - 1.0), float(u[3]) - 0.5)})
        return out

    def decode(self, x: np.ndarray, name: str = "stress") -> tuple[Scenario | None, float]:
        """The scenario of a point of the unit cube, or ``(None, shortfall)`` when it is infeasible (a
        target's situation is not allowed, or it starts closer than ``min_start_range_m``: shortfall
        the metres it lacks, 0 for a situation)."""
        own = self.base["own_ship"]
        po, vo = np.asarray(own["position_m"], float), _velocity(own["heading_deg"], own["speed_mps"])
        targets = []
        for g in self.genes(np.clip(np.asarray(x, float), 0.0, 1.0)):
            course = float(own["heading_deg"]) + g["course_deg"]
            vt = _velocity(course, g["speed_mps"])
            rel = vt - vo
            n = float(np.linalg.norm(rel))
            if n < 1e-6:
                return None, 0.0
            # The generator's placement (presets::place_target): at CPA the target is dcpa to the
            # right of the relative velocity of the own ship's position then.
            pos = po + vo * g["tcpa_s"] + np.array([-rel[1], rel[0]]) / n * g["dcpa_m"] - vt * g["tcpa_s"]
            short = float(self.generator["min_start_range_m"]) - float(np.linalg.norm(pos - po))
            if short > 0:
                return None, short
            label = _core.classify_encounter(po.tolist(), float(own["heading_deg"]), float(own["speed_mps"]),
                                             pos.tolist(), course, g["speed_mps"])
            if label not in self.generator["situations"]:
                return None, 0.0
            targets.append({"position_m": pos.tolist(), "heading_deg": course, "speed_mps": g["speed_mps"],
                            "behaviour": {"type": "constant"}, "label": label})
        doc = dict(self.base, name=name, description=f"An encounter found by colregs-gym stress ({len(targets)} target(s)).",
                   targets=targets)
        return Scenario(doc), 0.0

    def signature(self, scenario: Scenario, target: int) -> tuple[tuple[str, int], np.ndarray]:
        """A failure's pair as the distinct count compares it: ``((situation, number of targets),
        its four numbers as shares of their ranges)``."""
        d = scenario.data
        tg = d["targets"][target]
        p = target_params(d["own_ship"], tg)
        r = self.ranges()
        return (str(tg.get("label") or ""), len(d["targets"])), np.array(
            [(p[k] - lo) / (hi - lo) if hi > lo else 0.0 for k, (lo, hi) in r.items()])


def _near(sig: tuple[tuple[str, int], np.ndarray], known: Sequence[tuple[tuple[str, int], np.ndarray]], within: float) -> bool:
    """Whether a pair's signature is within ``within`` of one of ``known`` (the same situation and number of targets)."""
    return any(k[0] == sig[0] and _distance(k[1], sig[1]) < within for k in known)


def _distance(a: np.ndarray, b: np.ndarray) -> float:
    """Chebyshev distance of two signatures; the course (the first number) wraps round the circle."""
    d = np.abs(a - b)
    d[0] = min(d[0], 1.0 - d[0])
    return float(d.max())


def diversity(signatures: Sequence[tuple[tuple[str, int], np.ndarray]]) -> dict[str, Any]:
    """How diverse a run's failures are: ``distinct`` (each one farther than :data:`DISTINCT` from every
    distinct one before it, or of another situation or number of targets: a list of flags in order),
    ``kinds`` (the failing pairs' situations and their counts among the distinct ones) and
    ``clusters`` (single linkage of the distinct ones at :data:`CLUSTER`)."""
    kept: list[int] = []
    flags = []
    for i, (key, v) in enumerate(signatures):
        new = all(signatures[j][0] != key or _distance(signatures[j][1], v) >= DISTINCT for j in kept)
        flags.append(new)
        if new:
            kept.append(i)
    parent = list(range(len(kept)))

    def root(i: int) -> int:
        while parent[i] != i:
            i = parent[i]
        return i

    for a in range(len(kept)):
        for b in range(a):
            sa, sb = signatures[kept[a]], signatures[kept[b]]
            if sa[0] == sb[0] and _distance(sa[1], sb[1]) < CLUSTER:
                parent[root(a)] = root(b)
    kinds: dict[str, int] = {}
    for i in kept:
        kinds[signatures[i][0][0]] = kinds.get(signatures[i][0][0], 0) + 1
    return {"distinct": flags, "kinds": dict(sorted(kinds.items())), "clusters": len({root(a) for a in range(len(kept))})}


# -- the optimiser -------------------------------------------------------------------------------


class Optimiser:
    """CMA-ES over the unit cube ``[0, 1]^dim`` (``cma``'s bounded CMAEvolutionStrategy with its default
    population size), restarted when ``cma`` stops or the best value has not improved (by more than
    ``min_gain``, 0 by default) for ``patience`` generations: every other restart from a uniform
    random mean with step size ``sigma0`` (exploration), the others from the best point of the last run with step size
    ``local`` (the neighbourhood of a near miss); ``tell(..., near=x)`` restarts at once from ``x``
    with step size ``local`` (the neighbourhood of a new failure). ``ask`` and ``tell`` as ``cma``'s;
    the random stream is its own (seeded by ``seed``), and numpy's global generator is left as it was."""

    def __init__(self, dim: int, seed: int, sigma0: float = 0.3, local: float = 0.1, patience: int = 8,
                 min_gain: float = 0.0):
        self._cma = _require_cma()
        self.dim, self.sigma0, self.local, self.patience = int(dim), float(sigma0), float(local), int(patience)
        self.min_gain = float(min_gain)
        self._rng = np.random.RandomState(seed)
        self._seen: list[tuple[float, np.ndarray]] = []
        self.restarts = -1
        self._restart()

    @contextlib.contextmanager
    def _stream(self) -> Iterator[None]:
        saved = np.random.get_state()
        np.random.set_state(self._rng.get_state())
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # cma's notes (e.g. on flat fitness) are not errors here
                yield
        finally:
            self._rng.set_state(np.random.get_state())
            np.random.set_state(saved)

    def _restart(self, near: np.ndarray | None = None) -> None:
        self.restarts += 1
        x0, sigma = self._rng.random_sample(self.dim), self.sigma0
        if near is not None:
            x0, sigma = np.asarray(near, float), self.local
        elif self.restarts % 2 == 1 and self._seen:
            x0, sigma = min(self._seen, key=lambda t: t[0])[1], self.local
        self._seen.clear()
        seed = int(self._rng.randint(1, 2**31 - 1))
        with self._stream():
            self._es = self._cma.CMAEvolutionStrategy(
                x0, sigma, {"bounds": [0.0, 1.0], "seed": seed, "verbose": -9, "verb_log": 0, "verb_disp": 0})
        self._best, self._stall = math.inf, 0

    def restart_from(self, x: np.ndarray) -> None:
        """Restarts at once from ``x`` with step size ``local`` (as ``tell(..., near=x)`` does)."""
        self._restart(x)

    @property
    def popsize(self) -> int:
        return int(self._es.popsize)

    def ask(self) -> list[np.ndarray]:
        """The next generation's points."""
        with self._stream():
            return [np.asarray(x, float) for x in self._es.ask()]

    def tell(self, xs: Sequence[np.ndarray], values: Sequence[float], near: np.ndarray | None = None) -> None:
        """The values of the points :meth:`ask` gave (lower is better); ``near``: restart from there."""
        with self._stream():
            self._es.tell(list(xs), [float(v) for v in values])
            stop = self._es.stop()
        self._seen.extend((float(v), np.asarray(x)) for x, v in zip(xs, values, strict=True))
        best = min(values)
        if best < self._best - max(self.min_gain, 1e-12):
            self._best, self._stall = best, 0
        else:
            self._stall += 1
        if near is not None or stop or self._stall >= self.patience:
            self._restart(near)


def minimise(f: Callable[[np.ndarray], float], dim: int, evaluations: int, seed: int = 0) -> tuple[np.ndarray, float]:
    """The best point and value of ``f`` over the unit cube that :class:`Optimiser` finds in
    ``evaluations`` evaluations."""
    opt = Optimiser(dim, seed)
    best_x, best = np.zeros(dim), math.inf
    used = 0
    while used < evaluations:
        xs = opt.ask()[: evaluations - used]
        vals = [float(f(x)) for x in xs]
        used += len(xs)
        for x, v in zip(xs, vals, strict=True):
            if v < best:
                best_x, best = x, v
        if len(xs) == opt.popsize:
            opt.tell(xs, vals)
    return best_x, best



#: The step from a failure to the neighbours tried next, as a share of each number's range: above
#: :data:`DISTINCT`, so a neighbour that fails is a distinct failure.
PROBE_STEP = 0.125
#: A neighbour within this share of every range of one already tried is not run again.
TRIED = 0.0625


class _Probes:
    """The neighbours of the distinct failures found, tried in turn: for a failure's failing target,
    the 8 points that move one of its four numbers (course, speed ratio, TCPA, DCPA) by
    :data:`PROBE_STEP` of its range either way (the course round the circle), the rest of the
    encounter as it was; a neighbour that fails has its own neighbours tried (so a failing region is
    covered at the resolution of :data:`DISTINCT`); with ``shrink``, also the same encounter with each
    smaller number of targets (the failing target kept); with ``comove``, for a failure with more than one
    target, also the 8 points that move one of the four numbers of every target by :data:`PROBE_STEP`
    the same way (module doc). A neighbour that is infeasible, whose pair would be within
    :data:`DISTINCT` of a failure already found, or within :data:`TRIED` of a neighbour of its kind
    (moving one target or all) already tried, is dropped unrun. The queue holds ``(point, failing
    target, whether it moves all)``."""

    def __init__(self, space: SearchSpace, shrink: bool = False, comove: bool = False):
        self.space, self.shrink, self.comove = space, shrink, comove
        self.queue: list[tuple[np.ndarray, int, bool]] = []
        self.tried: list[tuple[tuple[str, int], np.ndarray]] = []
        self.tried_all: list[tuple[tuple[str, int], np.ndarray]] = []  # the co-moves' (same failing pair as a plain move)

    def around(self, x: np.ndarray, target: int) -> None:
        """Queues the neighbours of a failure at ``x`` whose failing target is ``target``."""
        for j in range(4):
            for sign in (1.0, -1.0):
                y = np.array(x, float)
                c = 1 + 4 * target + j
                y[c] += sign * PROBE_STEP
                if j == 0:
                    y[c] %= 1.0
                elif not 0.0 <= y[c] <= 1.0:
                    continue
                self.queue.append((y, target, False))
        n = self.space.n_targets(x)
        if self.shrink:
            for m in range(int(self.space.generator["min_targets"]), n):
                y, t = np.array(x, float), target
                if target >= m:  # the failing target would be dropped: into the first slot, the others after it
                    for i, slot in enumerate([target] + [k for k in range(n) if k != target]):
                        y[1 + 4 * i : 5 + 4 * i] = x[1 + 4 * slot : 5 + 4 * slot]
                    t = 0
                y[0] = self.space.targets_gene(m)
                self.queue.append((y, t, False))
        if self.comove and n > 1:
            for j in range(4):
                for sign in (1.0, -1.0):
                    y = np.array(x, float)
                    cs = [1 + 4 * k + j for k in range(n)]
                    y[cs] += sign * PROBE_STEP
                    if j == 0:
                        y[cs] %= 1.0
                    elif not 0.0 <= y[1 + 4 * target + j] <= 1.0:
                        continue
                    else:
                        y[cs] = np.clip(y[cs], 0.0, 1.0)
                    self.queue.append((y, target, True))

    def take(self, n: int, known: Sequence[tuple[tuple[str, int], np.ndarray]]) -> list[np.ndarray]:
        """Up to ``n`` queued neighbours worth running (first in, first out)."""
        out: list[np.ndarray] = []
        while self.queue and len(out) < n:
            y, target, moves_all = self.queue.pop(0)
            sc, _ = self.space.decode(y)
            if sc is None:
                continue
            sig = self.space.signature(sc, target)
            if _near(sig, known, DISTINCT):
                continue
            tried = self.tried_all if moves_all else self.tried
            if _near(sig, tried, TRIED):
                continue
            tried.append(sig)
            out.append(y)
        return out


# -- objectives ----------------------------------------------------------------------------------


def judge(ep: Episode, objective: str, threshold: float = 0.5) -> tuple[float, bool, int]:
    """``(value, failure, target)`` of an episode for ``objective`` (module doc): the value the search
    minimises, whether the episode is a failure, and the failing (or closest) target's index."""
    ranges = ep.min_range
    closest = int(np.argmin(ranges)) if ranges.size else 0
    d_min = float(ranges.min()) if ranges.size else math.inf
    if objective == "colregs":
        overall = float(ep.colregs["overall"]) if ep.colregs and ep.colregs.get("overall") is not None else 1.0
        pair = bottleneck(ep.colregs).get("pair")
        return overall, overall < threshold, closest if pair is None else int(pair)
    target = int(ep.contact["target"]) if ep.collision and ep.contact else closest
    failure = ep.collision if objective == "collision" else (ep.collision or d_min < R_COL_M)
    return d_min, bool(failure), target


# -- the search ----------------------------------------------------------------------------------


def _check(policy: Any, budget: Any, seed: Any, objective: Any, threshold: Any, backend: Any, address: Any,
           threads: Any, strategy: Any = "cma-es") -> Resolved:
    if isinstance(budget, bool) or not isinstance(budget, int) or budget <= 0:
        raise _core.invalid_value("budget", repr(budget), "an integer > 0 (episodes)")
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**31:
        raise _core.invalid_value("seed", repr(seed), "an integer in [0, 2**31)")
    if objective not in OBJECTIVES:
        raise _core.unknown_name("objective", str(objective), ", ".join(OBJECTIVES))
    if isinstance(threshold, bool) or not isinstance(threshold, int | float) or not 0 < threshold <= 1:
        raise _core.invalid_value("threshold", repr(threshold), "a COLREGs score in (0, 1]")
    if backend not in BACKENDS:
        raise _core.unknown_name("backend", str(backend), ", ".join(BACKENDS))
    if address is not None and backend != "ray":
        raise _core.invalid_value("address", repr(address), "only with backend 'ray'")
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 0:
        raise _core.invalid_value("threads", repr(threads), "an integer >= 0")
    if strategy not in STRATEGIES:
        raise _core.unknown_name("strategy", str(strategy), ", ".join(STRATEGIES))
    if strategy in ("shrink", "co-move", "descend") and objective == "closest-approach":
        raise _core.invalid_value("strategy", repr(strategy), f"cma-es with objective 'closest-approach' ({strategy} screens "
                                  "points near failures found and runs their neighbours: objective collision or colregs)")
    if strategy in ("near-miss", "descend") and objective != "collision":
        raise _core.invalid_value("strategy", repr(strategy), f"cma-es with objective {objective!r} "
                                  f"({strategy} descends on the closest approach toward a collision: objective collision)")
    _require_cma()
    return resolve_policy(policy)


def _runner(r: Resolved, backend: str, address: str | None, threads: int) -> Callable[[list[Scenario]], list[Episode]]:
    """Runs a batch of scenarios with the policy, in order (on Ray: tasks of a few scenarios each, with
    the same episodes)."""
    if backend == "local":
        return lambda scs: evaluate_many(scs, r, threads=threads)
    from . import ray_backend

    ray_backend.init(address)
    method: Any = r.scripted if r.scripted is not None else f"model:{r.name}"
    run_one = None if r.scripted is not None else _EvaluateWith(r)
    return lambda scs: ray_backend.benchmark_method(method, scs, run_one, lambda k: None, address)


class _EvaluateWith:
    """``Scenario -> Episode`` with a resolved policy (sent to Ray workers)."""

    def __init__(self, r: Resolved):
        self.r = r

    def __call__(self, scenario: Scenario) -> Episode:
        return evaluate(scenario, self.r)


@dataclass
class _Run:
    """One way of drawing encounters (the search, uniform draws, the generator) and what it found."""

    label: str
    episodes: int = 0
    failures: list[dict[str, Any]] = field(default_factory=list)
    best: Scenario | None = None
    best_value: float = math.nan


def _record(run: _Run, ep: Episode, objective: str, threshold: float, space: SearchSpace, x: np.ndarray | None) -> tuple[float, bool, Any]:
    value, failure, target = judge(ep, objective, threshold)
    run.episodes += 1
    if run.best is None or value < run.best_value:
        run.best, run.best_value = ep.scenario, value
    sig = space.signature(ep.scenario, target) if ep.scenario.n_targets else (("", 0), np.zeros(4))
    if failure:
        d = ep.scenario.data
        run.failures.append({
            "episode": run.episodes, "scenario": ep.scenario, "value": value, "outcome": ep.outcome,
            "collision": ep.collision, "min_range_m": float(ep.min_range.min()) if ep.min_range.size else math.inf,
            "overall": ep.colregs.get("overall") if ep.colregs else None, "target": target, "label": sig[0][0],
            "targets": [dict(target_params(d["own_ship"], t), label=t.get("label")) for t in d["targets"]],
            "x": None if x is None else [float(v) for v in x], "signature": sig,
        })
    return value, failure, sig


def _near_miss(space: SearchSpace, seed: int, budget: int, search: _Run,
               run: Callable[[list[np.ndarray]], list[tuple[np.ndarray, float, bool, int, Any]]], probes: _Probes,
               known: list[tuple[tuple[str, int], np.ndarray]]) -> None:
    """The ``near-miss`` strategy's first phase (module doc): :data:`NEAR_MISS_SHARE` of the budget on
    uniform draws (their own random stream), then from each near miss (closest first) whose pair is
    not within :data:`CLUSTER` of a failure found, a descent of at most :data:`NEAR_MISS_ROUNDS` rounds
    on its closest target's four numbers toward a collision; the neighbours of every new failure are
    run after each step (``run`` runs points, records them and queues the neighbours)."""
    rng = np.random.default_rng([seed, 1])
    xs: list[np.ndarray] = []
    tries = 0
    while len(xs) < round(NEAR_MISS_SHARE * budget) and tries < 1000 * budget:
        x = rng.random(space.dim)
        tries += 1
        if space.decode(x)[0] is not None:
            xs.append(x)

    def drain() -> None:
        while probes.queue and search.episodes < budget:
            run(probes.take(8, known))

    misses = [(v, i, x, t, sig) for i, (x, v, failure, t, sig) in enumerate(run(xs)) if not failure and v < NEAR_MISS_M]
    drain()
    for value, _, x, target, sig in sorted(misses, key=lambda m: (m[0], m[1])):
        if search.episodes >= budget:
            break
        if _near(sig, known, CLUSTER):
            continue  # its cluster holds a failure already
        _descend(x, value, target, run)
        drain()


def _descend(x: np.ndarray, value: float, target: int,
             run: Callable[[list[np.ndarray]], list[tuple[np.ndarray, float, bool, int, Any]]]) -> np.ndarray | None:
    """A descent toward contact from the near miss ``x`` (closest approach ``value`` to ``target``): at
    most :data:`NEAR_MISS_ROUNDS` rounds of the 8 points that move one of its closest target's four
    numbers by the step (:data:`NEAR_MISS_STEP` of the range, halved when no point comes closer)
    either way, stopping at the first round with a failure; ``run`` runs and records points. Returns
    the first failing point found, or None."""
    step = NEAR_MISS_STEP
    for _ in range(NEAR_MISS_ROUNDS):
        moves = []
        for j in range(4):
            for sign in (1.0, -1.0):
                y = np.array(x, float)
                c = 1 + 4 * target + j
                y[c] = (y[c] + sign * step) % 1.0 if j == 0 else y[c] + sign * step
                if 0.0 <= y[c] <= 1.0:
                    moves.append(y)
        done = run(moves)
        if not done:
            break
        failed = [d[0] for d in done if d[2]]
        if failed:
            return failed[0]
        best = min(done, key=lambda d: d[1])
        if best[1] < value:
            x, value, target = best[0], best[1], best[3]
        else:
            step /= 2.0
    return None


def stress(policy: Any, budget: int, seed: int = 0, objective: str = "collision", *,
           suite_params: Mapping[str, Any] | None = None, threshold: float = 0.5, compare: bool = True,
           backend: str = "local", address: str | None = None, threads: int = 0, progress: bool = False,
           strategy: str = "cma-es") -> dict[str, Any]:
    """Searches ``budget`` episodes of the encounter space for where ``policy`` fails (module doc).

    Args:
        policy: anything :func:`colregs_gym.policies.resolve_policy` takes (a baseline name, a saved
            model path, ...).
        budget: episodes the search may run (infeasible points run none and do not count).
        seed: the optimiser's seed; the generator's comparison uses seeds ``seed * budget`` onwards.
        objective: one of :data:`OBJECTIVES`.
        suite_params: the search space's settings (:meth:`SearchSpace.from_params`).
        threshold: ``colregs``: a failure is an overall score below it.
        compare: also run ``budget`` encounters of the generator and ``budget`` uniform draws.
        backend: ``local`` or ``ray`` (the same result; ``address`` an existing cluster).
        strategy: one of :data:`STRATEGIES` (``near-miss`` with the ``collision`` objective only).

    Returns ``{"policy", "objective", "seed", "budget", "space", "runs": {label: {...}}, "seconds"}``
    where the runs are ``search`` and, with ``compare``, ``uniform`` and ``generator``, each with its
    episodes, failures (scenario, value, outcome, targets' numbers, ...), distinct flags, the distinct
    count with the number of targets left out of the key (``n_distinct_pairs``: failing pairs of the
    same situation within :data:`DISTINCT` count once, whatever the number of targets), kinds,
    clusters and its best (lowest) value. Every argument is checked before any episode runs.
    """
    r = _check(policy, budget, seed, objective, threshold, backend, address, threads, strategy)
    space = SearchSpace.from_params(suite_params, seed)
    run_batch = _runner(r, backend, address, threads)
    total = budget * (3 if compare else 1)
    bar = Progress(total, progress)
    t0 = time.monotonic()
    search = _Run("search")
    opt = Optimiser(space.dim, seed, min_gain=DESCEND_MIN_GAIN_M if strategy == "descend" else 0.0)
    known: list[tuple[tuple[str, int], np.ndarray]] = []
    screening = strategy in ("shrink", "co-move", "descend")
    probes = _Probes(space, shrink=screening, comove=strategy in ("co-move", "descend")) if _TABU[objective] else None
    proposals = 0

    def run_points(xs: list[np.ndarray]) -> list[tuple[np.ndarray, float, bool, int, Any]]:
        """Runs the feasible ones of ``xs`` (within the budget) and records them, as the loop below."""
        decoded = [space.decode(x, f"stress/{search.episodes}") for x in xs]
        ok = [i for i, (sc, _) in enumerate(decoded) if sc is not None][: budget - search.episodes]
        out = []
        for i, ep in zip(ok, run_batch([decoded[i][0] for i in ok]) if ok else [], strict=True):  # type: ignore[misc]
            value, failure, sig = _record(search, ep, objective, threshold, space, xs[i])
            if failure and not _near(sig, known, DISTINCT):
                known.append(sig)
                probes.around(xs[i], int(search.failures[-1]["target"]))  # type: ignore[union-attr]
            out.append((xs[i], value, failure, int(search.failures[-1]["target"]) if failure else
                        int(judge(ep, objective, threshold)[2]), sig))
        bar.update(len(ok), "search")
        return out

    try:
        if strategy == "near-miss" and probes is not None:
            _near_miss(space, seed, budget, search, run_points, probes, known)
        while search.episodes < budget:
            xs = probes.take(opt.popsize, known) if probes is not None and probes.queue else []
            from_probes = bool(xs)  # the neighbours of the failures first, then CMA-ES
            if not from_probes:
                xs = opt.ask()
            proposals += len(xs)
            if proposals > 1000 * budget:
                raise _core.invalid_value("suite_params", json.dumps(dict(suite_params or {})),
                                          "settings with feasible encounters (the search found almost none)")
            decoded = [space.decode(x, f"stress/{search.episodes}") for x in xs]
            told = [_INFEASIBLE + short for _, short in decoded]
            screened = set()
            if screening and not from_probes:  # a target near a failure found: told the penalty unrun
                for i, (sc, _) in enumerate(decoded):
                    if sc is not None and any(_near(space.signature(sc, t), known, DISTINCT) for t in range(sc.n_targets)):
                        screened.add(i)
                        told[i] = _TABU[objective]
            runs = [i for i, (sc, _) in enumerate(decoded) if sc is not None and i not in screened][: budget - search.episodes]
            eps = run_batch([decoded[i][0] for i in runs]) if runs else []  # type: ignore[misc]
            new = None
            for i, ep in zip(runs, eps, strict=True):
                value, failure, sig = _record(search, ep, objective, threshold, space, xs[i])
                near = _near(sig, known, DISTINCT)
                told[i] = value + (_TABU[objective] if near else 0.0)
                if failure and not near:
                    known.append(sig)
                    if probes is not None:
                        probes.around(xs[i], int(search.failures[-1]["target"]))
                        new = xs[i]
            bar.update(len(eps), "search")
            if search.episodes < budget and not from_probes:
                opt.tell(xs, told, near=new)  # a new failure: CMA-ES searches its neighbourhood next
            if strategy == "descend" and not known and not from_probes and search.episodes < budget:
                misses = [(float(told[i]), i, ep) for i, ep in zip(runs, eps, strict=True) if told[i] < NEAR_MISS_M]
                if misses:  # no failure yet: descend from the generation's nearest miss
                    value, i, ep = min(misses, key=lambda m: (m[0], m[1]))
                    found = _descend(xs[i], value, int(judge(ep, objective, threshold)[2]), run_points)
                    if found is not None:
                        opt.restart_from(found)
        runs_out = {"search": search}
        if compare:
            uniform = _Run("uniform")
            rng = np.random.default_rng(seed)
            while uniform.episodes < budget:
                batch: list[tuple[np.ndarray, Scenario]] = []
                while len(batch) < min(64, budget - uniform.episodes):
                    x = rng.random(space.dim)
                    drawn, _ = space.decode(x, f"uniform/{uniform.episodes + len(batch)}")
                    if drawn is not None:
                        batch.append((x, drawn))
                for (x, _), ep in zip(batch, run_batch([sc for _, sc in batch]), strict=True):
                    _record(uniform, ep, objective, threshold, space, x)
                bar.update(len(batch), "uniform")
            generator = _Run("generator")
            gen_params = {k: v for k, v in dict(suite_params or {}).items() if k != "speed_ratio"}
            for start in range(0, budget, 64):
                scs = scenarios.suite("random", min(64, budget - start), seed * budget + start, gen_params or None)
                for ep in run_batch(scs):
                    _record(generator, ep, objective, threshold, space, None)
                bar.update(len(scs), "generator")
            runs_out |= {"uniform": uniform, "generator": generator}
    finally:
        bar.close()
    out: dict[str, Any] = {"policy": r.name, "objective": objective, "seed": seed, "budget": budget,
                           "threshold": threshold if objective == "colregs" else None,
                           "space": {"generator": space.generator, "speed_ratio": list(space.speed_ratio)},
                           "strategy": strategy, "restarts": opt.restarts, "runs": {}}
    for label, run in runs_out.items():
        div = diversity([f["signature"] for f in run.failures])
        pairs = diversity([((key[0], 0), v) for key, v in (f["signature"] for f in run.failures)])
        for f, flag in zip(run.failures, div["distinct"], strict=True):
            f["distinct"] = flag
        out["runs"][label] = {"episodes": run.episodes, "failures": run.failures,
                              "n_failures": len(run.failures), "n_distinct": sum(div["distinct"]),
                              "n_distinct_pairs": sum(pairs["distinct"]),
                              "kinds": div["kinds"], "clusters": div["clusters"],
                              "best": run.best_value, "best_scenario": run.best}
    out["seconds"] = time.monotonic() - t0
    return out


# -- outputs -------------------------------------------------------------------------------------


_OBJECTIVE_UNIT = {"collision": "closest approach [m]", "closest-approach": "closest approach [m]",
                   "colregs": "COLREGs overall"}


def format_summary(result: Mapping[str, Any]) -> str:
    """A Markdown table of a :func:`stress` result: per way of drawing encounters, its episodes,
    failures, distinct failures, their situation kinds and clusters, and its best value."""
    unit = _OBJECTIVE_UNIT[result["objective"]]
    strategy = "" if result.get("strategy", "cma-es") == "cma-es" else f", strategy {result['strategy']}"
    lines = [f"{result['policy']}, objective {result['objective']}, seed {result['seed']}, budget {result['budget']}{strategy}",
             "", f"| drawn by | episodes | failures | distinct | kinds | clusters | best {unit} |",
             "|---|---|---|---|---|---|---|"]
    for label, run in result["runs"].items():
        kinds = ", ".join(f"{k} {n}" for k, n in run["kinds"].items()) or "—"
        lines.append(f"| {label} | {run['episodes']} | {run['n_failures']} | {run['n_distinct']} | {kinds} | "
                     f"{run['clusters']} | {run['best']:.3g} |")
    return "\n".join(lines)


def _json_ready(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _json_ready(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_json_ready(x) for x in v]
    return v


def write_outputs(result: Mapping[str, Any], out_dir: str | os.PathLike) -> list[str]:
    """Writes the search's failures into ``out_dir``: ``failures/NNNN.json`` (every failure, a scenario
    file: ``colregs-gym benchmark --suites OUT/failures``), ``distinct/NNNN.json`` (the distinct ones
    alone), ``index.csv`` and ``index.json`` (each failure's file, episode, targets' numbers, failing
    target, objective value, outcome, distinct flag), and ``summary.md`` and ``summary.json`` (the
    comparison of every run), and ``best/LABEL.json``: each run's encounter of the lowest objective
    value (a scenario file). Returns the paths written (the folders for the scenario files)."""
    out = os.fspath(out_dir)
    folders = {k: os.path.join(out, k) for k in ("failures", "distinct", "best")}
    for folder in folders.values():
        os.makedirs(folder, exist_ok=True)
        for old in os.listdir(folder):  # a folder of an earlier run: this run's files alone
            if old.endswith(".json"):
                os.remove(os.path.join(folder, old))
    rows = []
    for i, f in enumerate(result["runs"]["search"]["failures"]):
        name = f"{i:04d}.json"
        sc = f["scenario"].replace(name=f"stress/{result['policy']}/{result['seed']}/{i:04d}")
        sc.save(os.path.join(folders["failures"], name))
        if f["distinct"]:
            sc.save(os.path.join(folders["distinct"], name))
        rows.append({"file": f"failures/{name}", "episode": f["episode"], "n_targets": len(f["targets"]),
                     "target": f["target"], "label": f["label"], "value": f["value"], "outcome": f["outcome"],
                     "collision": f["collision"], "min_range_m": f["min_range_m"], "overall": f["overall"],
                     "distinct": f["distinct"], "targets": f["targets"], "x": f["x"]})
    for label, run in result["runs"].items():
        if run["best_scenario"] is not None:
            run["best_scenario"].save(os.path.join(folders["best"], f"{label}.json"))
    written = list(folders.values())
    path = os.path.join(out, "index.json")
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(_json_ready({"policy": result["policy"], "objective": result["objective"], "seed": result["seed"],
                               "failures": rows}), fh, indent=1, allow_nan=False)
    written.append(path)
    path = os.path.join(out, "index.csv")
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=["file", "episode", "n_targets", "target", "label", "value", "outcome",
                                           "collision", "min_range_m", "overall", "distinct", "targets"])
        w.writeheader()
        for row in rows:
            w.writerow({k: json.dumps(v) if k == "targets" else v for k, v in row.items() if k != "x"})
    written.append(path)
    summary = {k: result[k] for k in ("policy", "objective", "seed", "budget", "threshold", "space", "strategy", "restarts")}
    summary["runs"] = {label: {k: v for k, v in run.items() if k not in ("failures", "best_scenario")}
                       for label, run in result["runs"].items()}
    path = os.path.join(out, "summary.json")
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(_json_ready(summary), fh, indent=1, allow_nan=False)
    written.append(path)
    path = os.path.join(out, "summary.md")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(format_summary(result) + "\n")
    written.append(path)
    return written


# -- training on the failures --------------------------------------------------------------------


def training_envs(folder: str | os.PathLike, random_envs: int = 0, **env_config: Any) -> list[Callable[[], ColregsEnv]]:
    """Env factories to train on a stress run's failures: one env per scenario file of ``folder``
    (``OUT/distinct`` or ``OUT/failures``; each env's source ``{"type": "fixed", ...}`` replays its
    failure every episode), then ``random_envs`` envs on the random generator, all with ``env_config``
    (the ``ColregsEnv`` keyword arguments, e.g. a model's ``observation`` settings). For
    ``gymnasium.vector.SyncVectorEnv(fns)`` or stable-baselines3's ``DummyVecEnv(fns)``: a vector
    env of them trains on every failure in every rollout, beside ``random_envs`` random encounters
    (docs/benchmark.md, *Training on the failures*). Every file is validated first."""
    if isinstance(random_envs, bool) or not isinstance(random_envs, int) or random_envs < 0:
        raise _core.invalid_value("random_envs", repr(random_envs), "an integer >= 0")
    found = scenarios.load_folder(folder)
    if found is None:
        raise _core.invalid_value("folder", repr(os.fspath(folder)), "a directory of scenario .json files (a stress run's distinct/ or failures/)")
    if "source" in env_config:
        raise _core.invalid_value("env_config.source", repr(env_config["source"]), "none: the failures are the sources")
    fns: list[Callable[[], ColregsEnv]] = [
        _Make(dict(env_config, source={"type": "fixed", "scenario": sc})) for sc in found]
    return fns + [_Make(dict(env_config))] * random_envs


class _Make:
    """A picklable ``() -> ColregsEnv`` (SubprocVecEnv sends it to its workers)."""

    def __init__(self, config: dict[str, Any]):
        self.config = config

    def __call__(self) -> ColregsEnv:
        return ColregsEnv(**self.config)
