"""Labelled encounter datasets: ``colregs-gym generate`` writes them, :func:`load` reads them back.

Format: JSON Lines (optionally gzip-compressed, by the ``.gz`` suffix), one record per episode::

    {"schema": "colregs-gym/encounters-v1", "index": 0, "suite": "random", "seed": 0, "policy": "vo:thesis",
     "scenario": {... the scenario document, replayable with colregs_gym.simulate ...},
     "labels": [{"target": 0, "generated_as": "CR-GW", "situation": "CR-GW", "own_role": "give-way"}, ...],
     "sample_dt_s": 1.0,
     "t": [n], "own": [n][6], "targets": [k][n][6],          # states [x, y, psi, u, v, r], NED
     "colregs": {... the episode's COLREGs report ...},
     "outcome": {"result": "goal" | "collision" | "time_limit", "collision": bool, "contact": {...} | null,
                 "min_range_m": [k], "duration_s": float}}

``generated_as`` is the situation the random generator placed the target for (null for the Imazu and
thesis suites where none was requested); ``situation`` and ``own_role`` come from the COLREGs scorer at
the moment the target was detected. Records are written in index order whatever the number of worker
threads, so the same arguments give identical bytes. The full schema, the options and a throughput
figure are in ``docs/datasets.md``.
"""

from __future__ import annotations

import gzip
import io
import json
import math
import os
import sys
import time
import zlib
from collections.abc import Iterator
from typing import Any

import numpy as np

from . import _core, scenarios
from .episode import Episode
from .evaluation import evaluate_many
from .scenarios import Scenario

__all__ = ["SCHEMA", "generate", "load", "iter_records", "suite_scenario"]

SCHEMA = "colregs-gym/encounters-v1"
SUITES = ("random", "imazu", "thesis")

_ROLES = {
    "HO": "give-way (both)",
    "OT-GW": "give-way",
    "CR-GW": "give-way",
    "OT-SO": "stand-on",
    "CR-SO": "stand-on",
    "none": "none",
}


def suite_scenario(suite: str, index: int, seed: int, random_config: dict | None = None,
                   own: list[Scenario] | None = None) -> Scenario:
    """Episode ``index`` of a suite: random encounters use seed ``seed + index`` (and ``random_config``
    over the generator's defaults); the Imazu and thesis suites cycle through their cases, and the
    user's own scenarios ``own`` (:func:`colregs_gym.scenarios.load_folder`) through their files."""
    if own is not None:
        return own[index % len(own)]
    if suite == "random":
        return scenarios.random(seed + index, **(random_config or {}))
    if suite == "imazu":
        return scenarios.imazu(index % scenarios.IMAZU_CASES + 1)
    if suite == "thesis":
        names = scenarios.thesis_names()
        return scenarios.thesis(names[index % len(names)])
    raise _core.unknown_name("suite", suite, ", ".join(SUITES))


def _round(a: np.ndarray, digits: int = 4) -> Any:
    return np.round(a, digits).tolist()


def _record(ep: Episode, index: int, suite: str, seed: int, sample_dt: float) -> dict[str, Any]:
    stride = max(1, int(round(sample_dt / ep.dt)))
    idx = np.arange(0, len(ep), stride)
    if idx[-1] != len(ep) - 1:
        idx = np.append(idx, len(ep) - 1)
    pairs = {p["target"]: p for p in (ep.colregs or {}).get("pairs", [])}
    labels = []
    for i, tgt in enumerate(ep.scenario.data["targets"]):
        sit = pairs.get(i, {}).get("situation", "none")
        labels.append(
            {"target": i, "generated_as": tgt.get("label"), "situation": sit, "own_role": _ROLES.get(sit, "none")}
        )
    return {
        "schema": SCHEMA,
        "index": index,
        "suite": suite,
        "seed": seed + index if suite == "random" else None,
        "policy": ep.policy,
        "scenario": ep.scenario.data,
        "labels": labels,
        "sample_dt_s": float(stride * ep.dt),
        "t": _round(ep.t[idx], 3),
        "own": _round(ep.own[idx]),
        "targets": _round(ep.targets[:, idx]) if ep.targets.shape[0] else [],
        "colregs": ep.colregs,
        "outcome": {
            "result": ep.outcome,
            "collision": ep.collision,
            "contact": ep.contact,
            "min_range_m": [round(float(x), 3) for x in ep.min_range],
            "duration_s": float(ep.t[-1]),
        },
    }


class _GzipText(io.TextIOWrapper):
    """Text over gzip over a file, closing all three; mtime 0 so equal records give equal bytes."""

    def __init__(self, path: str, mode: str = "wb"):
        self._raw = open(path, mode)
        super().__init__(gzip.GzipFile(fileobj=self._raw, mode="wb", mtime=0, filename=""), encoding="utf-8")

    def close(self) -> None:
        try:
            super().close()
        finally:
            self._raw.close()


def _open_write(path: str, compress: bool) -> io.TextIOBase:
    return _GzipText(path) if compress else open(path, "w", encoding="utf-8")


def _complete_lines(path: str, compress: bool) -> Iterator[str]:
    """The complete lines (ending in a newline) of a file an interrupted run left, in order: for gzip,
    as far as the stream decompresses (a run stopped mid-write leaves a stream without its end)."""
    opener = gzip.open if compress else open
    with opener(path, "rt", encoding="utf-8") as f:
        try:
            for line in f:
                if not line.endswith("\n"):
                    return  # the last record was cut off
                yield line
        except (EOFError, gzip.BadGzipFile, zlib.error):
            return


def _resume(partial: str, compress: bool, n: int, suite: str, seed: int) -> tuple[io.TextIOBase, int]:
    """Continues an interrupted run of the same arguments: its complete records (checked: index, suite,
    seed) are copied into a fresh stream, which then takes the ``.partial`` name and stays open for the
    rest (a single gzip stream, so the result is byte-identical to an uninterrupted run). Returns the
    open file and the number of records kept."""
    fresh = partial + ".resume"
    f = _open_write(fresh, compress)
    done = 0
    try:
        for line in _complete_lines(partial, compress):
            if done >= n:
                break
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                break
            want = {"index": done, "suite": suite, "seed": seed + done if suite == "random" else None}
            for field, value in want.items():
                if rec.get(field) != value:
                    raise _core.invalid_value(
                        f"{partial}: record {done}.{field}", repr(rec.get(field)), f"{value!r}, as in the run being resumed"
                    )
            f.write(line)
            done += 1
    except BaseException:
        f.close()
        os.remove(fresh)
        raise
    # POSIX: the open file keeps its data when renamed; the old .partial is replaced only now.
    os.replace(fresh, partial)
    return f, done


def generate(
    n: int,
    out: str | os.PathLike,
    policy: str = "vo:thesis",
    suite: str = "random",
    seed: int = 0,
    sample_dt: float = 1.0,
    threads: int = 0,
    progress: bool = True,
    runner: Any | None = None,
    random_config: dict | None = None,
    resume: bool = False,
) -> dict[str, Any]:
    """Runs ``n`` episodes and writes one record each to ``out`` (``.jsonl`` or ``.jsonl.gz``).

    The records are written to ``out + ".partial"``, which takes the final name only once every record
    is written and the file closed: a run that stops early (an error, Ctrl-C, SIGTERM) leaves no file
    under the final name, and its complete records in the ``.partial`` file. ``resume=True`` continues
    such a run from its ``.partial`` (same arguments; the records there are checked): episodes are
    deterministic per index, so the result is byte-identical to an uninterrupted run. Returns
    ``{"episodes", "seconds", "episodes_per_s", "path", "resumed"}`` (``resumed``: records kept from
    the ``.partial``).
    ``runner`` (a callable ``Scenario -> Episode``) replaces the built-in policies, e.g. for an SB3
    model. ``random_config`` overrides the random generator's settings
    (:func:`colregs_gym.scenarios.random_defaults`, e.g. ``{"min_targets": 3, "max_targets": 3,
    "duration_s": 120}``); it is checked before anything is written.
    """
    out = os.fspath(out)
    if isinstance(n, bool) or not isinstance(n, int) or n <= 0:
        raise _core.invalid_value("n", repr(n), "an integer > 0")
    own = None
    if suite not in SUITES:
        own = scenarios.load_folder(suite)  # every file validated before anything is written
        if own is None:
            raise _core.unknown_name(
                "suite", suite, ", ".join(SUITES) + ", or a directory, glob or file of scenario .json files"
            )
    if not (isinstance(sample_dt, (int, float)) and math.isfinite(sample_dt) and sample_dt > 0):
        raise _core.invalid_value("sample_dt", repr(sample_dt), "a number > 0")
    if runner is None and policy not in _core.policy_names():
        raise _core.unknown_name("policy", str(policy), ", ".join(_core.policy_names()))
    if random_config is not None:
        if not isinstance(random_config, dict):
            raise _core.invalid_value("random_config", repr(random_config), "a dict of random generator settings")
        if suite != "random":
            raise _core.invalid_value("random_config", f"given with suite `{suite}`", "only with suite `random`")
        suite_scenario(suite, 0, seed, random_config)  # refuses a bad key or value now
    partial = out + ".partial"
    compress = out.endswith(".gz")
    resumed = 0
    try:
        if resume and os.path.exists(partial):
            f, resumed = _resume(partial, compress, n, suite, seed)
        else:
            f = _open_write(partial, compress)
    except OSError as e:
        raise _core.io_error(out, str(e.strerror or e)) from None
    t0 = time.monotonic()
    done = resumed
    chunk = max(8, 8 * (threads or os.cpu_count() or 1))
    bar = None
    if progress:
        try:
            from tqdm import tqdm

            bar = tqdm(total=n, unit="ep", file=sys.stderr, leave=False)
        except ImportError:
            pass
    if bar is not None:
        bar.update(done)
    try:
        for start in range(done, n, chunk):
            idx = range(start, min(n, start + chunk))
            scs = [suite_scenario(suite, i, seed, random_config, own) for i in idx]
            eps = [runner(s) for s in scs] if runner is not None else evaluate_many(scs, policy, threads)
            for i, ep in zip(idx, eps, strict=True):
                f.write(json.dumps(_record(ep, i, suite, seed, sample_dt), allow_nan=False) + "\n")
            done += len(eps)
            if bar is not None:
                bar.update(len(eps))
            elif progress:
                print(f"\r{done}/{n} episodes", end="", file=sys.stderr, flush=True)
    finally:
        # Complete records stay in the .partial file whatever happened; only success renames it.
        f.close()
        if bar is not None:
            bar.close()
        elif progress:
            print(file=sys.stderr)
    os.replace(partial, out)
    secs = time.monotonic() - t0
    ran = done - resumed
    return {"episodes": done, "seconds": secs, "episodes_per_s": ran / secs if secs > 0 else math.inf, "path": out,
            "resumed": resumed}


def iter_records(path: str | os.PathLike) -> Iterator[dict[str, Any]]:
    """Yields the records of a dataset file, as dicts (arrays still lists)."""
    path = os.fspath(path)
    opener = gzip.open if path.endswith(".gz") else open
    try:
        with opener(path, "rt", encoding="utf-8") as f:
            for line in f:
                if line.strip():
                    rec = json.loads(line)
                    if rec.get("schema") != SCHEMA:
                        raise _core.ParseError(f"could not parse {path}: record schema {rec.get('schema')!r}, expected {SCHEMA!r}")
                    yield rec
    except OSError as e:
        raise _core.io_error(path, str(e.strerror or e)) from None


def load(path: str | os.PathLike) -> list[dict[str, Any]]:
    """Reads a dataset into a list of records whose trajectories are numpy arrays: ``t`` (n,),
    ``own`` (n, 6), ``targets`` (k, n, 6); ``scenario`` becomes a :class:`Scenario`."""
    out = []
    for rec in iter_records(path):
        rec["t"] = np.asarray(rec["t"], dtype=np.float64)
        rec["own"] = np.asarray(rec["own"], dtype=np.float64).reshape(-1, 6)
        n = rec["own"].shape[0]
        rec["targets"] = np.asarray(rec["targets"], dtype=np.float64).reshape(-1, n, 6)
        rec["scenario"] = Scenario(rec["scenario"])
        out.append(rec)
    return out
