"""Scenarios: load them from JSON, build the presets, and validate them in the Rust core.

A scenario is a JSON document (see ``docs/scenarios.md``)::

    {"name": "head_on", "dt_s": 0.1, "duration_s": 300,
     "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 9.5,
                  "waypoints_m": [[0, 0], [800, 0]], "cruise_speed_mps": 10},
     "targets": [{"position_m": [600, 0], "heading_deg": 180, "speed_mps": 5,
                  "behaviour": {"type": "constant"}}]}

Frame: NED, ``x`` north, ``y`` east, headings in compass degrees (clockwise from north).
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from typing import Any, Union

from . import _core
from .rules import IMAZU_CASES

__all__ = [
    "Scenario",
    "list_source",
    "ScenarioLike",
    "load",
    "thesis",
    "thesis_names",
    "imazu",
    "coastal",
    "coastal_names",
    "random",
    "random_defaults",
    "check_target_counts",
    "from_spec",
    "load_folder",
    "IMAZU_CASES",
    "SUITES",
    "COASTAL_RANDOM",
    "COASTAL_RANDOM_CONFIG",
    "MIXED_RANDOM",
    "MIXED_RANDOM_CONFIG",
    "suite",
    "suite_member",
    "vessel_names",
    "vessel_model",
    "nav_statuses",
    "vessel_from_ais",
]

#: The built-in suites: ``thesis`` (the five Chapter 6 situations), ``imazu`` (every Imazu case),
#: ``random`` (seeded random encounters) and ``coastal`` (the coastal presets and random encounters
#: among islands).
SUITES = ("thesis", "imazu", "random", "coastal", "mixed")
#: The mixed suite: how many random encounters, and the generator's settings for them (the traffic
#: mix's defaults: docs/scenarios.md, "Traffic mix").
MIXED_RANDOM = 50
MIXED_RANDOM_CONFIG: dict[str, Any] = {"traffic": {}}
#: The coastal suite's random encounters: how many, and the generator's settings for them.
COASTAL_RANDOM = 20
COASTAL_RANDOM_CONFIG: dict[str, Any] = {"islands": 3}



class Scenario:
    """A validated scenario. ``Scenario(x)`` accepts a dict, a JSON string, a path, or a Scenario.

    The scenario is checked by the Rust core on construction (unknown keys, missing fields, wrong
    types and out-of-range values raise a :class:`colregs_gym.ColregsError` naming the field), and
    every default is filled in: ``scenario.data`` is the complete document.
    """

    __slots__ = ("_data",)
    #: The validated, defaults-filled document from the Rust core. Passed to the core as it is (the
    #: core never writes to it); :attr:`data` hands out copies.
    _data: dict[str, Any]

    def __init__(self, source: ScenarioLike):
        if isinstance(source, Scenario):
            self._data = source._data
            return
        doc: Any
        where = ""
        if isinstance(source, os.PathLike) or (
            isinstance(source, str) and not source.lstrip().startswith(("{", "["))
        ):
            path = os.fspath(source)
            where = f" in {path}"
            try:
                with open(path, encoding="utf-8") as f:
                    doc = _parse(f.read(), path)
            except OSError as e:
                raise _core.io_error(path, str(e.strerror or e)) from None
        elif isinstance(source, str):
            doc = _parse(source, "scenario")
        elif isinstance(source, Mapping):
            doc = source
        else:
            raise _core.invalid_value(
                "scenario", f"a {type(source).__name__}", "a dict, a JSON string, a path, or a Scenario"
            )
        if not isinstance(doc, Mapping):
            raise _core.invalid_value(
                "scenario", f"a JSON {_JSON_KINDS.get(type(doc), type(doc).__name__)}{where}",
                "a scenario is a JSON object {...} (docs/scenarios.md); several scenarios: one file each, in a "
                "folder (--suite FOLDER)")
        self._data = _core.validate_scenario(doc)

    @classmethod
    def _from_core(cls, data: dict[str, Any]) -> Scenario:
        """A Scenario of a document the core has just produced (validated, defaults filled in)."""
        s = cls.__new__(cls)
        s._data = data
        return s

    @property
    def data(self) -> dict:
        """The complete scenario document (a copy)."""
        return _copy_doc(self._data)

    @property
    def name(self) -> str:
        return self._data["name"]

    @property
    def n_targets(self) -> int:
        return len(self._data["targets"])

    def to_json(self, indent: int | None = None) -> str:
        return json.dumps(self._data, indent=indent)

    def save(self, path: str | os.PathLike) -> None:
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.to_json(indent=1))

    def replace(self, **changes: Any) -> Scenario:
        """A copy with top-level fields replaced, e.g. ``scenario.replace(duration_s=60)``."""
        d = self.data
        d.update(changes)
        return Scenario(d)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self._data == other._data

    def __hash__(self) -> int:
        return hash(json.dumps(self._data, sort_keys=True))

    def __repr__(self) -> str:
        return f"Scenario(name={self.name!r}, targets={self.n_targets}, duration_s={self._data['duration_s']})"

    def __reduce__(self):
        return (Scenario, (self._data,))


def _copy_doc(doc: Any) -> Any:
    """A deep copy of a JSON-like document (dicts, lists and scalars; 3x faster than deepcopy)."""
    if isinstance(doc, dict):
        return {k: _copy_doc(v) for k, v in doc.items()}
    if isinstance(doc, list):
        return [_copy_doc(v) for v in doc]
    return doc


#: What a parsed JSON value is called in a message.
_JSON_KINDS = {list: "array", str: "string", int: "number", float: "number", bool: "boolean", type(None): "null"}


def _parse(text: str, what: str) -> Any:
    """A JSON document (strict: no NaN or Infinity); malformed text raises ParseError."""

    def refuse(constant: str) -> Any:
        raise ValueError(f"{constant} is not JSON")

    try:
        return json.loads(text, parse_constant=refuse)
    except ValueError as e:  # json.JSONDecodeError is a ValueError
        raise _core.ParseError(f"could not parse {what}: {e}") from None


ScenarioLike = Union[Scenario, Mapping[str, Any], str, "os.PathLike[str]"]


def load(path: str | os.PathLike) -> Scenario:
    """Reads and validates a scenario file."""
    return Scenario(os.fspath(path) if not isinstance(path, str) else path)


def load_folder(spec: str | os.PathLike) -> list[Scenario] | None:
    """The user's own suite: every ``*.json`` in a directory (sorted by name), the files a glob
    pattern matches (sorted), or one scenario file; None when ``spec`` is none of these (a built-in
    suite's name, say). Every file is read and validated here, before any work starts; an error names
    the file and the field."""
    import glob

    spec = os.fspath(spec)
    if os.path.isdir(spec):
        paths = sorted(glob.glob(os.path.join(glob.escape(spec), "*.json")))
    elif glob.has_magic(spec):
        paths = sorted(glob.glob(spec))
    elif spec.endswith(".json") and os.path.isfile(spec):
        paths = [spec]
    else:
        return None
    if not paths:
        raise _core.invalid_value(
            "suite", repr(spec), "a directory with scenario .json files, or a glob pattern that matches some"
        )
    out = []
    for path in paths:
        try:
            out.append(Scenario(path))
        except (_core.ColregsError, _core.ColregsIOError) as e:
            raise type(e)(f"{path}: {e}") from None
    return out


def list_source(scenarios: str | os.PathLike | Sequence[Scenario], random_share: float = 0.0,
                random: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The env config's ``list`` source (``ColregsEnv(source=...)``, ``training/train.py``'s
    ``[scenarios]``): every reset draws one of ``scenarios`` (a folder, glob or file as
    :func:`load_folder` reads them, e.g. a stress run's ``distinct/`` or a folder of extracted
    encounters; or Scenario objects) uniformly, or ``reset(options={"case": k})`` the k-th; with
    probability ``random_share`` an encounter of the random generator with the ``random`` settings
    instead (a curriculum's knob). Every file is validated here; the core checks the rest by name."""
    if isinstance(scenarios, str | os.PathLike):
        found = load_folder(scenarios)
        if found is None:
            raise _core.invalid_value("scenarios", repr(os.fspath(scenarios)),
                                      "a directory of scenario .json files, a glob pattern or a .json file")
        scenarios = found
    items = list(scenarios)
    for i, sc in enumerate(items):
        if not isinstance(sc, Scenario):
            raise _core.invalid_value(f"scenarios[{i}]", type(sc).__name__, "a Scenario (or give a folder)")
    out: dict[str, Any] = {"type": "list", "scenarios": [sc.data for sc in items], "random_share": random_share}
    if random is not None:
        out["random"] = dict(random)
    return out
def vessel_names() -> list[str]:
    """The built-in vessel models a scenario's ``vessel`` may name: ``viknes830`` (the default),
    ``otter``, ``kvlcc2`` (docs/scenarios.md, "Vessels")."""
    return list(_core.vessel_names())


def vessel_model(name: str) -> dict[str, Any]:
    """``{"params", "controller"}`` of the built-in model ``name``: its hull parameters (the custom
    ``vessel`` object's fields) and its tuned controller gains."""
    return dict(_core.vessel_model(name))


def nav_statuses() -> list[str]:
    """The navigational statuses a target's ``status`` may have, ``power_driven`` (the default) first."""
    return list(_core.nav_statuses())


def vessel_from_ais(
    ship_type: int, nav_status: int, length_m: float | None = None, beam_m: float | None = None
) -> dict[str, Any]:
    """The scenario fields ``{"vessel", "status"}`` of an AIS target: ITU-R M.1371 message 5 type of
    ship and cargo ``ship_type`` (0-99), message 1-3 navigational status ``nav_status`` (0-15, 15 =
    undefined: the ship type decides) and the reported length and beam [m] (None or 0: not
    available). The mapping is in docs/scenarios.md ("AIS codes")."""
    return dict(_core.vessel_from_ais(ship_type, nav_status, length_m, beam_m))


def thesis_names() -> list[str]:
    """The thesis presets: head_on, overtaking, crossing_left, crossing_right, combined."""
    return list(_core.thesis_names())


def thesis(name: str) -> Scenario:
    """A thesis situation (Chapter 6); see :func:`thesis_names`."""
    return Scenario._from_core(_core.thesis_scenario(name))


def imazu(case: int, own_speed: float = 8.0, meeting_time: float = 150.0) -> Scenario:
    """Imazu case 1-22, rescaled so the own ship meets every target at the origin after
    ``meeting_time`` seconds at ``own_speed`` m/s if nobody manoeuvres."""
    if isinstance(case, bool) or not isinstance(case, int):
        raise _core.invalid_value("case", repr(case), f"an integer in 1..={IMAZU_CASES}")
    return Scenario._from_core(_core.imazu_scenario(case, float(own_speed), float(meeting_time)))


def coastal_names() -> list[str]:
    """The coastal presets (land from ``obstacles``): strait, harbour, channel."""
    return list(_core.coastal_names())


def coastal(name: str) -> Scenario:
    """A coastal preset (``docs/scenarios.md``): an encounter among land; see :func:`coastal_names`."""
    return Scenario._from_core(_core.coastal_scenario(name))


def random_defaults() -> dict:
    """The random generator's default settings."""
    return _core.random_config_defaults()


def check_target_counts(config: Mapping[str, Any], prefix: str = "") -> None:
    """Names the key the user set when ``min_targets`` alone exceeds the default ``max_targets``
    (the core checks ``max_targets`` against ``min_targets`` and would blame ``max_targets: 3``, a key
    the user never set): the value set, and to set ``max_targets`` too. ``prefix`` goes before the
    key in the message (``source.`` for an env config's random source)."""
    v, high = config.get("min_targets"), random_defaults()["max_targets"]
    if "max_targets" not in config and isinstance(v, int) and not isinstance(v, bool) and v > high:
        raise _core.invalid_value(
            f"{prefix}min_targets", str(v), f"at most max_targets, whose default is {high}: set max_targets too, "
            f'e.g. {{"min_targets": {v}, "max_targets": {v}}}')


def random(seed: int, **config: Any) -> Scenario:
    """A seeded random encounter with 1..K targets; ``config`` overrides :func:`random_defaults`
    (e.g. ``max_targets=2, situations=["HO", "CR-GW"]``). Same seed, same scenario."""
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0 or seed >= 2**64:
        raise _core.invalid_value("seed", repr(seed), "an integer in [0, 2**64)")
    check_target_counts(config)
    return Scenario._from_core(_core.random_scenario(seed, config or None))


def from_spec(spec: str, seed: int = 0) -> Scenario:
    """A preset from a short spec: ``thesis:NAME``, ``imazu:N``, ``coastal:NAME``, ``random:SEED`` or
    ``random`` (uses ``seed``)."""
    kind, _, arg = spec.partition(":")
    if kind == "thesis" and arg:
        return thesis(arg)
    if kind == "coastal" and arg:
        return coastal(arg)
    if kind == "imazu" and arg:
        try:
            case = int(arg)
        except ValueError:
            raise _core.invalid_value("case", repr(arg), f"an integer in 1..={IMAZU_CASES}") from None
        return imazu(case)
    if kind == "random":
        if not arg:
            return random(seed)
        try:
            return random(int(arg))
        except ValueError:
            raise _core.invalid_value("seed", repr(arg), "a non-negative integer") from None
    raise _core.unknown_name(
        "scenario spec", spec, f"thesis:NAME, imazu:1..{IMAZU_CASES}, coastal:NAME, random, random:SEED, or a .json path"
    )


def _is_spec(s: str) -> bool:
    return s.split(":", 1)[0] in ("thesis", "imazu", "coastal", "random") and not os.path.exists(s)


def resolve(source: ScenarioLike, seed: int = 0) -> Scenario:
    """A Scenario from anything a user may pass: a Scenario, dict, JSON text, path, or preset spec."""
    if isinstance(source, str) and _is_spec(source):
        return from_spec(source, seed)
    return Scenario(source)


def suite(name: str, n_random: int = 100, seed: int = 0, random_config: dict | None = None) -> list[Scenario]:
    """The scenarios of a built-in suite (:data:`SUITES`), or of the user's own (a directory of scenario
    ``.json`` files, a glob pattern or one file: :func:`load_folder`, every file validated first).
    The random suite is ``n_random`` encounters from ``seed`` with ``random_config`` over the
    generator's defaults (:func:`random_defaults`); the coastal suite is the coastal presets
    (:func:`coastal_names`) and ``COASTAL_RANDOM`` random encounters from ``seed`` with
    ``COASTAL_RANDOM_CONFIG`` (three islands each), named ``islands/SEED``; the mixed suite is
    ``MIXED_RANDOM`` random encounters from ``seed`` with a traffic mix (``MIXED_RANDOM_CONFIG``:
    models, sizes and navigational statuses), named ``mixed/SEED``."""
    if name == "thesis":
        return [thesis(n) for n in thesis_names()]
    if name == "imazu":
        return [imazu(c) for c in range(1, IMAZU_CASES + 1)]
    if name == "random":
        if n_random <= 0:
            raise _core.invalid_value("n_random", str(n_random), "an integer > 0")
        return [random(seed + i, **(random_config or {})) for i in range(n_random)]
    if name == "coastal":
        presets = [coastal(n) for n in coastal_names()]
        return presets + [
            random(seed + i, **COASTAL_RANDOM_CONFIG).replace(name=f"islands/{seed + i}") for i in range(COASTAL_RANDOM)
        ]
    if name == "mixed":
        return [
            random(seed + i, **MIXED_RANDOM_CONFIG).replace(name=f"mixed/{seed + i}") for i in range(MIXED_RANDOM)
        ]
    own = load_folder(name)
    if own is not None:
        return own
    raise _core.unknown_name("suite", name, ", ".join(SUITES) + ", or a directory, glob or file of scenario .json files")


def suite_member(name: str, index: int, seed: int = 0, random_config: dict | None = None) -> Scenario:
    """Episode ``index`` of an endless run over a suite (a dataset's): random encounters use seed
    ``seed + index`` (and ``random_config``); the thesis and Imazu suites cycle through their cases."""
    if name == "random":
        return random(seed + index, **(random_config or {}))
    if name == "imazu":
        return imazu(index % IMAZU_CASES + 1)
    if name == "thesis":
        names = thesis_names()
        return thesis(names[index % len(names)])
    raise _core.unknown_name("suite", name, "random, imazu, thesis")
