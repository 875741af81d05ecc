"""Labelled encounter datasets: ``colregs-gym generate`` writes them, :func:`load` reads them back.

Format: JSON Lines (optionally gzip-compressed, by the ``.gz`` suffix), one record per episode::

    {"schema": "colregs-gym/encounters-v2", "index": 0, "suite": "random", "seed": 0,
     "policy": "vo", "policy_resolved": "vo:thesis",
     "scenario": {... the scenario document, replayable with colregs_gym.simulate ...},
     "labels": [{"target": 0, "generated_as": "CR-GW", "situation": "CR-GW", "own_role": "give-way"}, ...],
     "sample_dt_s": 1.0,
     "t": [n], "own": [n][6], "targets": [k][n][6],          # states [x, y, psi, u, v, r], NED
     "colregs": {... the episode's COLREGs report ...},
     "outcome": {"result": "goal" | "collision" | "grounding" | "time_limit", "collision": bool, "contact": {...} | null,
                 "target_min_range_m": [k], "duration_s": float}}

``policy`` is the policy as it was given (``sbmpc``, ``runs/ppo/best_model.zip``), ``policy_resolved``
the name its episodes carry (``sbmpc:johansen2016``, ``model:best_model``); ``outcome.target_min_range_m``
is the closest centre distance to each target, ``colregs.min_range_m`` the report's one number.
Version 2 of the schema (v1: one ``policy``, the resolved name; ``outcome.min_range_m`` for the list).

``generated_as`` is the situation the random generator placed the target for (null for the Imazu and
thesis suites where none was requested); ``situation`` and ``own_role`` come from the COLREGs scorer at
the moment the target was detected. Records are written in index order whatever the number of worker
threads or Ray workers, so the same arguments give identical bytes.

The same records as Parquet (``.parquet``, or a directory of shards: :mod:`colregs_gym.tools.parquet`, with
the trajectories at full precision), and episodes recorded through the Gym env as a Minari dataset
(:mod:`colregs_gym.tools.minari`). ``backend="ray"`` runs the shards on Ray
(:mod:`colregs_gym.tools.ray_backend`). The full schemas, the options and throughput figures are in
``docs/datasets.md``.
"""

from __future__ import annotations

import fnmatch
import functools
import gzip
import importlib
import io
import json
import math
import os
import shutil
import time
import zlib
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .. import _core, scenarios
from ..episode import Episode
from ..evaluation import evaluate_many
from ..policies import Resolved, check_policy_name, resolve_policy
from ..rules import SITUATIONS
from ..scenarios import Scenario
from .progress import Progress
from .shards import spans, write_failed

__all__ = ["SCHEMA", "FORMATS", "BACKENDS", "SHARD_SIZE", "generate", "load", "iter_records", "suite_scenario", "output_format",
           "partial_path"]

SCHEMA = "colregs-gym/encounters-v2"
#: The suites a dataset runs through (:func:`colregs_gym.scenarios.suite_member`), besides the user's own.
SUITES = ("random", "imazu", "thesis")

def suite_scenario(suite: str, index: int, seed: int, random_config: dict | None = None,
                   own: list[Scenario] | None = None) -> Scenario:
    """Episode ``index`` of a suite (:func:`colregs_gym.scenarios.suite_member`), or of the user's own
    scenarios ``own`` (:func:`colregs_gym.scenarios.load_folder`), cycling through their files."""
    if own is not None:
        return own[index % len(own)]
    return scenarios.suite_member(suite, index, seed, random_config)


def _round(a: np.ndarray, digits: int) -> Any:
    return np.round(a, digits).tolist()


def _record(ep: Episode, index: int, suite: str, seed: int, sample_dt: float, policy: str) -> dict[str, Any]:
    """The record of one episode, trajectories at full precision as numpy arrays (Parquet keeps them
    so; JSON Lines rounds them: :func:`_json_line`)."""
    stride = max(1, int(round(sample_dt / ep.dt)))
    idx = np.arange(0, len(ep), stride)
    if idx[-1] != len(ep) - 1:
        idx = np.append(idx, len(ep) - 1)
    pairs = {p["target"]: p for p in (ep.colregs or {}).get("pairs", [])}
    labels = []
    for i, tgt in enumerate(ep.scenario.data["targets"]):
        sit = pairs.get(i, {}).get("situation", "none")
        labels.append(
            {"target": i, "generated_as": tgt.get("label"), "situation": sit, "own_role": SITUATIONS.get(sit, "none")}
        )
    return {
        "schema": SCHEMA,
        "index": index,
        "suite": suite,
        "seed": seed + index if suite == "random" else None,
        "policy": policy,
        "policy_resolved": ep.policy,
        "scenario": ep.scenario.data,
        "labels": labels,
        "sample_dt_s": float(stride * ep.dt),
        "t": np.asarray(ep.t[idx], np.float64),
        "own": np.asarray(ep.own[idx], np.float64),
        "targets": np.asarray(ep.targets[:, idx], np.float64).reshape(-1, len(idx), 6),
        "colregs": ep.colregs,
        "outcome": {
            "result": ep.outcome,
            "collision": ep.collision,
            "contact": ep.contact,
            "target_min_range_m": [float(x) for x in ep.min_range],
            "duration_s": float(ep.t[-1]),
        },
    }


def _json_line(rec: dict[str, Any]) -> str:
    """A record as one JSON line: times rounded to 1 ms, states to 1e-4, ranges to 1 mm."""
    out = dict(rec)
    out["t"] = _round(rec["t"], 3)
    out["own"] = _round(rec["own"], 4)
    out["targets"] = _round(rec["targets"], 4) if len(rec["targets"]) else []
    out["outcome"] = dict(rec["outcome"], target_min_range_m=[round(x, 3) for x in rec["outcome"]["target_min_range_m"]])
    return json.dumps(out, allow_nan=False) + "\n"


class _GzipText(io.TextIOWrapper):
    """Text over gzip over a file, closing all three; mtime 0 so equal records give equal bytes."""

    def __init__(self, path: str, mode: str = "wb"):
        self._raw = open(path, mode)
        # Level 6 (zlib's default): 1.5 % larger than 9 on these records and four times faster to write.
        gz = gzip.GzipFile(fileobj=self._raw, mode="wb", mtime=0, filename="", compresslevel=6)
        super().__init__(gz, encoding="utf-8")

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
            want = {"schema": SCHEMA, "index": done, "suite": suite, "seed": seed + done if suite == "random" else None}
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


#: The output formats: JSON Lines (``.jsonl``, ``.jsonl.gz``), Parquet (``.parquet`` or a directory of
#: shards) and Minari (a dataset id under ``MINARI_DATASETS_PATH``).
FORMATS = ("jsonl", "parquet", "minari")
#: Where the episodes run: in this process (``local``) or as Ray tasks (``ray``, ``colregs_gym.tools.ray_backend``).
BACKENDS = ("local", "ray")
#: Episodes per shard: one Parquet shard file (and row group), one Ray task. The shards are the same
#: whatever the number of threads or workers, so the output is too.
SHARD_SIZE = 256


def output_format(out: str | os.PathLike | None, fmt: str | None = None) -> str:
    """The format of a run: ``fmt`` when given (checked against ``out``), else from ``out``'s name:
    ``.jsonl``/``.jsonl.gz`` JSON Lines, ``.parquet`` or a name ending in ``/`` (or an existing
    directory) Parquet."""
    if fmt is not None and fmt not in FORMATS:
        raise _core.unknown_name("format", str(fmt), ", ".join(FORMATS))
    if fmt == "minari":
        return fmt
    if out is None:
        raise _core.invalid_value("out", "missing", "an output path (only --format minari writes a dataset id instead)")
    s = os.fspath(out)
    by_name = None
    if s.endswith((".jsonl", ".jsonl.gz")):
        by_name = "jsonl"
    elif s.endswith((".parquet", "/")) or os.path.isdir(s):
        by_name = "parquet"
    if fmt is None:
        if by_name is None:
            raise _core.invalid_value(
                "out", repr(s), "a name ending in .jsonl, .jsonl.gz or .parquet, or a directory (ending in /) of Parquet shards"
            )
        return by_name
    if fmt == "jsonl" and by_name != "jsonl":
        raise _core.invalid_value("out", repr(s), "a name ending in .jsonl or .jsonl.gz for --format jsonl")
    if fmt == "parquet" and by_name == "jsonl":
        raise _core.invalid_value("out", repr(s), "a .parquet file or a directory for --format parquet")
    return fmt


def partial_path(out: str | os.PathLike, fmt: str) -> str:
    """Where an unfinished run keeps its complete records: ``OUT.partial`` (a file for JSON Lines, a
    directory of shards for Parquet)."""
    s = os.fspath(out)
    return (s.rstrip("/") if fmt == "parquet" else s) + ".partial"


@functools.lru_cache(maxsize=4)
def _resolved(policy: str, trusted: bool) -> Resolved:
    """The policy of a run, resolved (a saved model loaded) once per process."""
    return resolve_policy(policy, trusted=trusted)


@dataclass(frozen=True)
class _Job:
    """What every episode of a run needs; sent to Ray workers as it is (hence no open files)."""

    suite: str
    seed: int
    policy: str
    sample_dt: float
    threads: int
    random_config: dict | None
    own: list[Scenario] | None
    runner: Any | None
    trusted: bool = False

    def records(self, start: int, stop: int) -> list[dict[str, Any]]:
        scs = [suite_scenario(self.suite, i, self.seed, self.random_config, self.own) for i in range(start, stop)]
        if self.runner is not None:
            eps = [self.runner(s) for s in scs]
        else:
            eps = evaluate_many(scs, _resolved(self.policy, self.trusted), self.threads)
        # A runner replaces the policy: its episodes' own name is then the policy as given too.
        return [_record(ep, i, self.suite, self.seed, self.sample_dt, ep.policy if self.runner is not None else self.policy)
                for i, ep in zip(range(start, stop), eps, strict=True)]


def _jsonl_shard(job: _Job, start: int, stop: int) -> str:
    """Episodes ``start..stop`` as JSON Lines text (a Ray task's result)."""
    return "".join(_json_line(r) for r in job.records(start, stop))


def _parquet_shard(job: _Job, start: int, stop: int) -> Any:
    """Episodes ``start..stop`` as an Arrow table (a Ray task's result)."""
    from . import parquet

    return parquet.to_table(job.records(start, stop))


def _shards(fn: Callable[[_Job, int, int], Any], job: _Job, spans: list[tuple[int, int]], backend: str,
            address: str | None, bar: Any) -> Iterator[tuple[int, int, Any]]:
    """``fn(job, start, stop)`` over the spans, yielded in order, here or as Ray tasks."""
    if backend == "local":
        for start, stop in spans:
            yield start, stop, fn(job, start, stop)
        return
    from . import ray_backend

    # One core per task: Ray runs as many tasks side by side as the cluster has cores.
    job = replace(job, threads=1)
    results = ray_backend.ordered_map(fn, [(job, a, b) for a, b in spans], address=address)
    for (start, stop), payload in zip(spans, results, strict=True):
        yield start, stop, payload


def generate(
    n: int,
    out: str | os.PathLike | None = None,
    policy: str = "vo:thesis",
    suite: str = "random",
    seed: int = 0,
    sample_dt: float = 1.0,
    threads: int = 0,
    progress: bool = True,
    runner: Any | None = None,
    random_config: dict | None = None,
    resume: bool = False,
    *,
    format: str | None = None,
    backend: str = "local",
    address: str | None = None,
    shard_size: int = SHARD_SIZE,
    dataset_id: str | None = None,
    actions: str | None = None,
    trusted: bool = False,
) -> dict[str, Any]:
    """Runs ``n`` episodes and writes one record each to ``out``: JSON Lines (``.jsonl``,
    ``.jsonl.gz``), Parquet (``.parquet``: one file; a directory: shard files), or, with
    ``format="minari"``, a Minari dataset ``dataset_id`` recorded through the Gym env
    (:func:`colregs_gym.tools.minari.generate`).

    The records are written to ``out + ".partial"`` (for Parquet a directory of complete shards),
    which takes the final name only once every record is written and the file closed: a run that
    stops early (an error, Ctrl-C, SIGTERM) leaves no file under the final name, and its complete
    records in the ``.partial``. ``resume=True`` continues such a run from its ``.partial`` (same
    arguments; the records there are checked): episodes are deterministic per index, so the result
    is byte-identical (JSON Lines) or row-identical (Parquet) to an uninterrupted run. Returns
    ``{"episodes", "seconds", "episodes_per_s", "path", "resumed"}`` (``resumed``: records kept from
    the ``.partial``).

    ``policy`` is a baseline name or a saved model (``NAME.json``; an SB3 ``MODEL.zip`` only with
    ``trusted=True``, its pickles run code when loaded: docs/security.md); ``runner`` (a callable
    ``Scenario -> Episode``) replaces it. ``random_config`` overrides the random generator's settings
    (:func:`colregs_gym.scenarios.random_defaults`, e.g. ``{"min_targets": 3, "max_targets": 3,
    "duration_s": 120}``); it is checked before anything is written. ``backend="ray"`` runs shards of
    ``shard_size`` episodes as Ray tasks (:mod:`colregs_gym.tools.ray_backend`; ``address`` an existing
    cluster, ``"auto"`` or ``HOST:PORT``; none starts a local Ray), with the same output.
    ``actions`` (Minari only): how a baseline acts through the env, ``"env"`` (default: the env's own
    action space at its decision rate, what a learned policy acts in) or ``"setpoint"`` (its
    set-point at every simulation step); JSON Lines and Parquet record the native episode.
    """
    fmt = output_format(out, format)
    if isinstance(n, bool) or not isinstance(n, int) or n <= 0:
        raise _core.invalid_value("n", repr(n), "an integer > 0")
    if backend not in BACKENDS:
        raise _core.unknown_name("backend", str(backend), ", ".join(BACKENDS))
    if isinstance(shard_size, bool) or not isinstance(shard_size, int) or shard_size <= 0:
        raise _core.invalid_value("shard_size", repr(shard_size), "an integer > 0")
    own = None
    if suite not in SUITES:
        own = scenarios.load_folder(suite)  # every file validated before anything is written
        if own is None:
            raise _core.unknown_name(
                "suite", suite, ", ".join(SUITES) + ", or a directory, glob or file of scenario .json files"
            )
    if not (isinstance(sample_dt, (int, float)) and math.isfinite(sample_dt) and sample_dt > 0):
        raise _core.invalid_value("sample_dt", repr(sample_dt), "a number > 0")
    if runner is None:
        check_policy_name(policy)
    if random_config is not None:
        if not isinstance(random_config, dict):
            raise _core.invalid_value("random_config", repr(random_config), "a dict of random generator settings")
        if suite != "random":
            raise _core.invalid_value("random_config", f"given with suite `{suite}`", "only with suite `random`")
        suite_scenario(suite, 0, seed, random_config)  # refuses a bad key or value now
    if address is not None and backend != "ray":
        raise _core.invalid_value("address", repr(address), "only with backend 'ray'")
    if actions is not None and fmt != "minari":
        raise _core.invalid_value("actions", repr(actions), "none with --format jsonl or parquet (their records are "
                                  "the native episodes: states, not actions); --format minari records actions")
    if backend == "ray":
        from . import ray_backend

        ray_backend.init(address)  # before the clock starts: episodes/s counts the episodes, not Ray's start
    if fmt == "minari":
        from . import minari as minari_export

        if out is not None:
            raise _core.invalid_value("out", repr(os.fspath(out)), "none with --format minari (the dataset goes to "
                                      "MINARI_DATASETS_PATH under --dataset-id)")
        if runner is not None:
            raise _core.invalid_value("runner", "given with format 'minari'", "none: Minari records through the env; "
                                      "pass a callable obs -> action to colregs_gym.tools.minari.generate")
        return minari_export.generate(
            n, dataset_id, policy=policy, suite=suite, seed=seed, random_config=random_config, own=own,
            progress=progress, resume=resume, backend=backend, address=address, shard_size=shard_size,
            actions="env" if actions is None else actions,
        )
    assert out is not None
    job = _Job(suite, seed, policy, float(sample_dt), threads, random_config, own, runner, trusted)
    write = _generate_parquet if fmt == "parquet" else _generate_jsonl
    r = write(n, os.fspath(out), job, progress, resume, backend, address, shard_size)
    if backend == "ray":
        r["workers"] = ray_backend.workers()
    return r


def _result(done: int, resumed: int, t0: float, path: str) -> dict[str, Any]:
    secs = time.monotonic() - t0
    ran = done - resumed
    return {"episodes": done, "seconds": secs, "episodes_per_s": ran / secs if secs > 0 else math.inf, "path": path,
            "resumed": resumed}


def _generate_jsonl(n: int, out: str, job: _Job, progress: bool, resume: bool, backend: str, address: str | None,
                    shard_size: int) -> dict[str, Any]:
    partial = partial_path(out, "jsonl")
    compress = out.endswith(".gz")
    resumed = 0
    try:
        if resume and os.path.exists(partial):
            f, resumed = _resume(partial, compress, n, job.suite, job.seed)
        else:
            f = _open_write(partial, compress)
    except OSError as e:
        raise _core.io_error(out, str(e.strerror or e)) from None
    t0 = time.monotonic()
    # Locally, chunks of a few episodes per thread (a Ctrl-C loses little); on Ray, one task per shard.
    size = max(8, 8 * (job.threads or os.cpu_count() or 1)) if backend == "local" else shard_size
    bar = Progress(n, progress, resumed)
    done = resumed
    failed: OSError | None = None
    try:
        for start, stop, text in _shards(_jsonl_shard, job, spans(resumed, n, size), backend, address, bar):
            try:
                f.write(text)
            except OSError as e:
                failed = e
                break
            done = stop
            bar.update(stop - start)
    finally:
        # Complete records stay in the .partial file whatever happened; only success renames it.
        try:
            f.close()
        except OSError as e:  # the buffer's last flush (a full disk): the complete records are kept
            failed = failed or e
        bar.close()
    if failed is not None:
        raise write_failed(out, partial, failed) from None
    os.replace(partial, out)
    return _result(done, resumed, t0, out)


def _parquet_resume(partial: str, n: int, job: _Job, size: int) -> int:
    """The episodes kept from an interrupted Parquet run: its complete shards (each checked: the
    index, suite and seed of every row, as the run being resumed would write them)."""
    from . import parquet

    for name in os.listdir(partial):
        if not fnmatch.fnmatch(name, parquet.SHARD_GLOB):
            os.remove(os.path.join(partial, name))  # a shard being written when the run stopped
    done = 0
    for path in parquet.shard_paths(partial):
        if os.path.basename(path) != parquet.shard_name(done // size) or done >= n:
            raise _core.invalid_value(f"{path}", "an unexpected shard", f"{parquet.shard_name(done // size)}, "
                                      "as in the run being resumed")
        t = parquet.read_table(path, columns=["schema", "index", "suite", "seed"]).to_pydict()
        stop = min(n, done + size)
        want = {"schema": [SCHEMA] * (stop - done), "index": list(range(done, stop)), "suite": [job.suite] * (stop - done),
                "seed": [job.seed + i if job.suite == "random" else None for i in range(done, stop)]}
        for field, value in want.items():
            if t[field] != value:
                raise _core.invalid_value(f"{path}: {field}", "other values", "those of the run being resumed "
                                          f"(episodes {done}..{stop - 1}, shards of {size})")
        done = stop
    return done


def _generate_parquet(n: int, out: str, job: _Job, progress: bool, resume: bool, backend: str, address: str | None,
                      size: int) -> dict[str, Any]:
    from . import parquet

    pa = parquet._pa()
    single = out.endswith(".parquet") and not os.path.isdir(out)
    final = out.rstrip("/") or out
    partial = partial_path(out, "parquet")
    if not single and os.path.isdir(final):
        others = [x for x in os.listdir(final) if not fnmatch.fnmatch(x, parquet.SHARD_GLOB)]
        if others:
            raise _core.io_error(final, f"exists and holds other files than Parquet shards ({others[0]}, ...)")
    try:
        if resume and os.path.isdir(partial):
            resumed = _parquet_resume(partial, n, job, size)
        else:
            if os.path.isdir(partial):
                shutil.rmtree(partial)
            elif os.path.exists(partial):
                os.remove(partial)
            os.makedirs(partial)
            resumed = 0
    except OSError as e:
        raise _core.io_error(out, str(e.strerror or e)) from None
    t0 = time.monotonic()
    bar = Progress(n, progress, resumed)
    done = resumed
    try:
        for start, stop, table in _shards(_parquet_shard, job, spans(resumed, n, size), backend, address, bar):
            try:
                parquet.write_table(table, os.path.join(partial, parquet.shard_name(start // size)))
            except OSError as e:  # a shard written whole or not at all (.tmp, then renamed)
                raise write_failed(out, partial, e) from None
            done = stop
            bar.update(stop - start)
    finally:
        bar.close()
    if single:
        # The shards become the row groups of one file, written beside them and then renamed.
        tmp = os.path.join(partial, "all.parquet.tmp")
        try:
            with pa.parquet.ParquetWriter(tmp, parquet.arrow_schema(), compression="zstd") as w:
                for path in parquet.shard_paths(partial):
                    w.write_table(pa.parquet.read_table(path))
        except OSError as e:
            raise write_failed(out, partial, e) from None
        os.replace(tmp, final)
        shutil.rmtree(partial)
    else:
        if os.path.isdir(final):
            shutil.rmtree(final)
        os.replace(partial, final)
    return _result(done, resumed, t0, final)


def _is_parquet(path: str) -> bool:
    return path.endswith(".parquet") or os.path.isdir(path)


def _schema_error(path: str, found: Any) -> Exception:
    return _core.ParseError(f"could not parse {path}: record schema {found!r}, expected {SCHEMA!r} (a dataset of "
                            "another version of colregs-gym: regenerate it with this version's colregs-gym generate; "
                            "docs/datasets.md says what changed)")


def iter_records(path: str | os.PathLike) -> Iterator[dict[str, Any]]:
    """Yields the records of a dataset one at a time: from JSON Lines as parsed (arrays still lists),
    from Parquet (a file or a directory of shards, read a row group at a time) with the trajectories
    as numpy arrays."""
    path = os.fspath(path)
    if _is_parquet(path):
        from . import parquet

        pa = parquet._pa()
        files = parquet.shard_paths(path) if os.path.isdir(path) else [path]
        if not files:
            raise _core.io_error(path, f"no {parquet.SHARD_GLOB} files in this directory")
        for file in files:
            try:
                pf = pa.parquet.ParquetFile(file)
            except OSError as e:
                raise _core.io_error(file, str(e)) from None
            except pa.ArrowInvalid as e:
                raise _core.ParseError(f"could not parse {file}: {e}") from None
            for g in range(pf.num_row_groups):
                for rec in parquet.to_records(pf.read_row_group(g)):
                    if rec.get("schema") != SCHEMA:
                        raise _schema_error(file, rec.get("schema"))
                    yield rec
        return
    opener = gzip.open if path.endswith(".gz") else open
    try:
        with opener(path, "rt", encoding="utf-8") as f:
            for line in f:
                if line.strip():
                    rec = json.loads(line)
                    if rec.get("schema") != SCHEMA:
                        raise _schema_error(path, rec.get("schema"))
                    yield rec
    except OSError as e:
        raise _core.io_error(path, str(e.strerror or e)) from None


def _as_arrays(rec: dict[str, Any]) -> dict[str, Any]:
    rec["t"] = np.asarray(rec["t"], dtype=np.float64)
    rec["own"] = np.asarray(rec["own"], dtype=np.float64).reshape(-1, 6)
    n = rec["own"].shape[0]
    rec["targets"] = np.asarray(rec["targets"], dtype=np.float64).reshape(-1, n, 6)
    return rec


#: What :func:`load` returns.
LOAD_AS = ("records", "arrow", "pandas")


def load(path: str | os.PathLike, as_: str = "records") -> Any:
    """Reads a dataset, JSON Lines or Parquet alike (by the name: ``.parquet`` or a directory of
    shards is Parquet).

    ``as_="records"`` (default): a list of records whose trajectories are numpy arrays: ``t`` (n,),
    ``own`` (n, 6), ``targets`` (k, n, 6); ``scenario`` becomes a :class:`Scenario`.
    ``as_="arrow"``: a ``pyarrow.Table`` with the Parquet schema (:func:`colregs_gym.tools.parquet.arrow_schema`;
    from JSON Lines at its stored precision). ``as_="pandas"``: that table as a pandas DataFrame
    (one row per episode; list and struct columns as Python objects)."""
    if as_ not in LOAD_AS:
        raise _core.invalid_value("as_", repr(as_), ", ".join(repr(a) for a in LOAD_AS))
    path = os.fspath(path)
    if as_ == "pandas":
        try:
            importlib.import_module("pandas")  # pyarrow's to_pandas needs it
        except ImportError:
            raise _core.invalid_value("as_", "'pandas'", "an installed pandas: pip install 'colregs-gym[parquet]' "
                                      "(or as_='arrow')") from None
    if as_ != "records":
        from . import parquet

        if _is_parquet(path):
            table = parquet.read_table(path)
        else:
            table = parquet.to_table([_as_arrays(r) for r in iter_records(path)])
        return table if as_ == "arrow" else table.to_pandas()
    out = []
    for rec in iter_records(path):
        rec = _as_arrays(rec)
        rec["scenario"] = Scenario(rec["scenario"])
        out.append(rec)
    return out
