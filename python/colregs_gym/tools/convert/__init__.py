"""Scenario formats of the field to and from the native JSON (``colregs-gym convert IN OUT --format F``):
DNV's maritime-schema traffic situations (:mod:`.maritime_schema`) and CommonOcean scenario XML
(:mod:`.commonocean`). The input's format is detected from its content; the output's is named (or
taken from OUT's extension: ``.xml`` CommonOcean, else native JSON)."""

from __future__ import annotations

import json
import os
from typing import Any

from ... import _core
from ...scenarios import Scenario

__all__ = ["FORMATS", "detect", "read", "write", "convert"]

#: The formats ``convert`` writes and reads.
FORMATS = ("native", "commonocean", "maritime-schema")


def detect(text: str) -> str:
    """The format of a document's text: ``commonocean`` (XML with a ``<commonOcean>`` root),
    ``maritime-schema`` (a JSON object with ``ownShip``) or ``native`` (a JSON object with
    ``own_ship``)."""
    head = text.lstrip()[:4096]
    if head.startswith("<"):
        if "<commonOcean" in head:
            return "commonocean"
        raise _core.invalid_value("input", repr(head[:60]), "a CommonOcean scenario (<commonOcean ...> XML) or JSON")
    from .maritime_schema import is_traffic_situation

    try:
        doc = json.loads(text)
    except ValueError as e:
        raise _core.ParseError(f"could not parse input: {e}") from None
    if is_traffic_situation(doc):
        return "maritime-schema"
    if isinstance(doc, dict) and "own_ship" in doc:
        return "native"
    raise _core.invalid_value("input", "a JSON document without own_ship or ownShip",
                              "a native scenario, a maritime-schema traffic situation or CommonOcean XML")


def read(path: str | os.PathLike) -> Scenario:
    """A scenario from a file in any of :data:`FORMATS` (detected)."""
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise _core.io_error(path, str(e.strerror or e)) from None
    fmt = detect(text)
    if fmt == "native":
        return Scenario(text)
    if fmt == "maritime-schema":
        from .maritime_schema import from_traffic_situation

        return Scenario(from_traffic_situation(json.loads(text)))
    from .commonocean import from_xml

    return Scenario(from_xml(text))


def write(scenario: Scenario, path: str | os.PathLike, fmt: str, origin: tuple[float, float] = (0.0, 0.0)) -> None:
    """Writes ``scenario`` to ``path`` in format ``fmt`` (``origin``: where the native frame's origin is
    on Earth [deg], for maritime-schema)."""
    if fmt not in FORMATS:
        raise _core.unknown_name("format", fmt, ", ".join(FORMATS))
    text: str
    if fmt == "native":
        text = scenario.to_json(indent=1)
    elif fmt == "maritime-schema":
        from .maritime_schema import to_traffic_situation

        text = json.dumps(to_traffic_situation(scenario.data, origin), indent=1)
    else:
        from .commonocean import to_xml

        text = to_xml(scenario)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def output_format(path: str, fmt: str | None) -> str:
    if fmt is not None:
        return fmt
    return "commonocean" if path.endswith(".xml") else "native"


def convert(src: str | os.PathLike, dst: str | os.PathLike, fmt: str | None = None,
            origin: tuple[float, float] = (0.0, 0.0)) -> dict[str, Any]:
    """Reads ``src`` (any format) and writes ``dst`` in ``fmt``; returns ``{"from", "to", "name"}``."""
    with open(src, encoding="utf-8") as f:
        source_fmt = detect(f.read())
    sc = read(src)
    out_fmt = output_format(os.fspath(dst), fmt)
    write(sc, dst, out_fmt, origin)
    return {"from": source_fmt, "to": out_fmt, "name": sc.name}
