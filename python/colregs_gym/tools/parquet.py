"""Parquet encounter datasets: the records of :mod:`colregs_gym.tools.datasets` as Arrow tables.

One row per episode. The labels, the COLREGs report and the outcome are typed (nested struct and
list columns); the trajectories are structs of named list columns, one per state component with its
unit in its name (``own.x_m``, ``own.psi_rad``, ...), at full float64 precision; the scenario document is
kept as its exact JSON text (its tagged target behaviours and open ``params`` have no single Arrow
type), with its name beside it. :data:`SCHEMA` is the schema, ``docs/datasets.md`` documents it.

Needs pyarrow (``pip install "colregs-gym[parquet]"``); pandas for ``as_="pandas"``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _core

if TYPE_CHECKING:
    import pyarrow as pa

__all__ = ["arrow_schema", "to_table", "to_records", "read_table", "write_table", "shard_name", "SHARD_GLOB",
           "STATE_FIELDS"]

#: The columns of a trajectory struct (``own``, each of ``targets``): the state ``[x, y, ψ, u, v, r]``
#: (NED: x north, y east, ψ clockwise from north), each component named with its unit.
STATE_FIELDS = ("x_m", "y_m", "psi_rad", "u_mps", "v_mps", "r_radps")

#: A shard's file name in a dataset directory (``part-00000.parquet``, ...).
SHARD_GLOB = "part-*.parquet"


def shard_name(k: int) -> str:
    return f"part-{k:05d}.parquet"


def _pa() -> Any:
    try:
        import pyarrow as pa
        import pyarrow.parquet  # noqa: F401  (pa.parquet)
    except ImportError:
        raise _core.invalid_value(
            "format", "'parquet'", "an installed pyarrow: pip install 'colregs-gym[parquet]'"
        ) from None
    return pa


# The report's optional fields (absent from the JSON when they do not apply) are nullable columns;
# reading back drops the nulls, so a record compares equal to its JSON Lines twin.
_PENALTIES = ("P_delay", "P_app", "P_dpsi_app", "P_du_app", "P14_nst", "P17_dpsi", "P17_du", "P17_delta", "P17_port")
_RULES = ("S8", "S13", "S14", "S15", "S16", "S17")
_PAIR_FLOATS = ("t_detect_s", "r_detect_m", "t_maneuver_s", "r_maneuver_m", "r_cpa_m", "t_cpa_s", "alpha_cpa_deg",
                "beta_cpa_deg", "t_clear_s", "dpsi_deg", "dpsi_starboard_deg", "dpsi_port_deg", "u0_mps", "du_rel",
                "du_abs_mps")


def arrow_schema() -> pa.Schema:
    """The Arrow schema of a Parquet dataset (``colregs-gym/encounters-v2``)."""
    pa = _pa()
    f64, i64, s = pa.float64(), pa.int64(), pa.string()
    track = pa.struct([(k, pa.list_(f64)) for k in STATE_FIELDS])  # one list per state component
    label = pa.struct([("target", i64), ("generated_as", s), ("situation", s), ("own_role", s)])
    min_mean = pa.struct([("min", f64), ("mean", f64), ("n", i64)])
    pair = pa.struct(
        [("target", i64), ("situation", s), ("role", s)]
        + [(k, f64) for k in _PAIR_FLOATS]
        + [("penalties", pa.struct([(k, f64) for k in _PENALTIES])),
           ("scores", pa.struct([("safety", f64)] + [(k, f64) for k in _RULES]))]
    )
    report = pa.struct([
        ("collision", pa.bool_()), ("collision_target", i64), ("min_range_m", f64), ("overall", f64),
        ("wiggles", i64), ("rules", pa.struct([(k, min_mean) for k in _RULES])), ("pairs", pa.list_(pair)),
    ])
    contact = pa.struct([("step", i64), ("t", f64), ("target", i64)])
    outcome = pa.struct([("result", s), ("collision", pa.bool_()), ("contact", contact),
                         ("target_min_range_m", pa.list_(f64)), ("duration_s", f64)])
    return pa.schema([
        ("schema", s), ("index", i64), ("suite", s), ("seed", i64), ("policy", s), ("policy_resolved", s),
        ("scenario_name", s), ("scenario", s), ("labels", pa.list_(label)), ("sample_dt_s", f64),
        ("t", pa.list_(f64)), ("own", track), ("targets", pa.list_(track)),
        ("colregs", report), ("outcome", outcome),
    ])


def _unknown_keys(value: Any, typ: Any, where: str) -> None:
    """Refuses a report key the schema has no column for (the core's report grew): never dropped silently."""
    pa = _pa()
    if value is None:
        return
    if pa.types.is_struct(typ):
        names = {typ.field(i).name for i in range(typ.num_fields)}
        extra = set(value) - names
        if extra:
            raise _core.invalid_value(f"{where}", ", ".join(sorted(extra)), "a key of the Parquet schema "
                                      "(colregs_gym.tools.parquet.arrow_schema); the report has new fields")
        for i in range(typ.num_fields):
            f = typ.field(i)
            _unknown_keys(value.get(f.name), f.type, f"{where}.{f.name}")
    elif pa.types.is_list(typ) and isinstance(value, list):
        for i, v in enumerate(value):
            _unknown_keys(v, typ.value_type, f"{where}[{i}]")


def _tracks(blocks: Sequence[np.ndarray], pa: Any) -> Any:
    """A struct<x_m: list<float64>, ...> array (:data:`STATE_FIELDS`) from (n_i, 6) blocks."""
    offsets = np.zeros(len(blocks) + 1, np.int32)
    offsets[1:] = np.cumsum([len(b) for b in blocks])
    stacked = np.concatenate(blocks) if blocks else np.zeros((0, 6))
    off = pa.array(offsets, pa.int32())
    lists = [pa.ListArray.from_arrays(off, pa.array(np.ascontiguousarray(stacked[:, j]), pa.float64()))
             for j in range(len(STATE_FIELDS))]
    return pa.StructArray.from_arrays(lists, names=list(STATE_FIELDS))


def _blocks(tracks: Any) -> list[np.ndarray]:
    """The (n_i, 6) blocks of a struct array of tracks (the inverse of :func:`_tracks`)."""
    cols = []
    for lists in tracks.flatten():  # the struct's columns, its offset applied; each list's offsets index its values
        cols.append((lists.offsets.to_numpy(), lists.values.to_numpy(zero_copy_only=False)))
    return [np.stack([v[o[i]:o[i + 1]] for o, v in cols], axis=1).astype(np.float64, copy=False)
            for i in range(len(tracks))]


def to_table(records: Sequence[dict[str, Any]]) -> pa.Table:
    """Records as :func:`colregs_gym.tools.datasets` builds them (trajectories as numpy arrays) -> a table."""
    pa = _pa()
    schema = arrow_schema()
    for r in records:
        _unknown_keys(r["colregs"], schema.field("colregs").type, f"record {r['index']}.colregs")
    col: dict[str, Any] = {}
    for name in ("schema", "index", "suite", "seed", "policy", "policy_resolved", "sample_dt_s", "labels", "colregs",
                 "outcome"):
        col[name] = pa.array([r[name] for r in records], schema.field(name).type)
    col["scenario_name"] = pa.array([r["scenario"]["name"] for r in records], pa.string())
    col["scenario"] = pa.array([json.dumps(r["scenario"], allow_nan=False) for r in records], pa.string())
    t_off = np.zeros(len(records) + 1, np.int32)
    t_off[1:] = np.cumsum([len(r["t"]) for r in records])
    col["t"] = pa.ListArray.from_arrays(
        pa.array(t_off, pa.int32()),
        pa.array(np.concatenate([r["t"] for r in records]) if records else np.zeros(0), pa.float64()),
    )
    col["own"] = _tracks([r["own"] for r in records], pa)
    k_off = np.zeros(len(records) + 1, np.int32)
    k_off[1:] = np.cumsum([len(r["targets"]) for r in records])
    per_target = _tracks([tr for r in records for tr in r["targets"]], pa)
    col["targets"] = pa.ListArray.from_arrays(pa.array(k_off, pa.int32()), per_target)
    return pa.table([col[f.name] for f in schema], schema=schema)


def _drop_nulls(d: Any) -> Any:
    if isinstance(d, dict):
        return {k: _drop_nulls(v) for k, v in d.items() if v is not None}
    if isinstance(d, list):
        return [_drop_nulls(v) for v in d]
    return d


def to_records(table: pa.Table) -> Iterator[dict[str, Any]]:
    """The rows of a table as records in the JSON Lines shape: the report without the absent
    (null) fields, the scenario document parsed; trajectories as float64 arrays ``t`` (n,),
    ``own`` (n, 6), ``targets`` (k, n, 6)."""
    for batch in table.to_batches():
        t_col = batch.column("t")
        own = _blocks(batch.column("own"))
        tg_col = batch.column("targets")
        tg_off = tg_col.offsets.to_numpy()
        per_target = _blocks(tg_col.values)
        rest = batch.drop_columns(["t", "own", "targets", "scenario_name"]).to_pylist()
        for i, rec in enumerate(rest):
            rec["scenario"] = json.loads(rec["scenario"])
            rec["colregs"] = _drop_nulls(rec["colregs"])
            rec["t"] = t_col[i].values.to_numpy(zero_copy_only=False).astype(np.float64)
            n = len(rec["t"])
            rec["own"] = own[i]
            rec["targets"] = np.stack(per_target[tg_off[i]:tg_off[i + 1]]) if tg_off[i + 1] > tg_off[i] else np.zeros((0, n, 6))
            yield rec


def shard_paths(path: str) -> list[str]:
    """A dataset directory's shards, in order (``part-00000.parquet``, ...)."""
    import glob

    return sorted(glob.glob(os.path.join(glob.escape(path), SHARD_GLOB)))


def read_table(path: str | os.PathLike, columns: Sequence[str] | None = None) -> pa.Table:
    """A Parquet dataset (one file, or a directory of shards) as one table, rows in index order."""
    pa = _pa()
    path = os.fspath(path)
    files = shard_paths(path) if os.path.isdir(path) else [path]
    if not files:
        raise _core.io_error(path, f"no {SHARD_GLOB} files in this directory")
    try:
        tables = [pa.parquet.read_table(f, columns=list(columns) if columns else None) for f in files]
    except OSError as e:
        raise _core.io_error(path, str(e)) from None
    except pa.ArrowInvalid as e:
        raise _core.ParseError(f"could not parse {path}: {e}") from None
    return pa.concat_tables(tables)


def write_table(table: pa.Table, path: str) -> None:
    """Writes one table as a Parquet file under ``path`` atomically (``path.tmp``, then renamed)."""
    pa = _pa()
    tmp = path + ".tmp"
    pa.parquet.write_table(table, tmp, compression="zstd")
    os.replace(tmp, path)
