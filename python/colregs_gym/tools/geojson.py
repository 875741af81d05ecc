"""Land from GeoJSON (RFC 7946): Polygon and MultiPolygon geometries as scenario obstacles.

``load_obstacles(source)`` returns the scenario's ``"obstacles"`` list
(``[{"type": "polygon", "vertices_m": [[north, east], ...]}, ...]``), to put into a scenario
document (``scenario.replace(obstacles=...)``); the Rust core then validates every polygon (at
least 3 vertices, finite, simple) and names the offending one.

Coordinates:

* without ``origin_lonlat``, positions are in a **local metric frame**: GeoJSON's ``[x, y]`` is
  ``[east, north]`` in metres (the GeoJSON axis order), so ``[x, y]`` becomes NED ``[y, x]``;
* with ``origin_lonlat=(lon0, lat0)`` (degrees), positions are longitude/latitude (WGS 84, the
  RFC's only CRS), projected on the **local tangent plane** around the origin by the
  equirectangular approximation ``north = R (lat − lat0)``, ``east = R cos(lat0) (lon − lon0)``
  (angles in radians, ``R`` = 6 371 008.8 m, the IUGG mean Earth radius). It takes the mean
  radius for the local radii of curvature (a scale error of at most about 0.7 %, from the Earth's
  flattening) and holds ``cos(lat0)`` over the area (an east-west error of about
  ``tan(lat0) Δlat``: 0.3 % at 60° N for 10 km north-south); fine for a harbour or a strait of
  some kilometres, use a proper projection beyond that.

A ring's closing vertex (equal to its first, as GeoJSON requires) is dropped. Interior rings
(holes) are refused: a hole would be water inside land, which a scenario polygon cannot express;
split such land into simple polygons. Features whose geometry is not a Polygon or MultiPolygon
(points, lines) are refused too, naming the feature.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

from .. import _core

__all__ = ["load_obstacles", "EARTH_RADIUS_M"]

#: The IUGG mean Earth radius R₁ [m] used by the local projection.
EARTH_RADIUS_M = 6_371_008.8


def load_obstacles(
    source: Mapping[str, Any] | str | os.PathLike[str],
    *,
    origin_lonlat: Sequence[float] | None = None,
) -> list[dict[str, Any]]:
    """The obstacles of a GeoJSON document (a dict, JSON text or a file path): a FeatureCollection,
    a Feature, or a bare Polygon / MultiPolygon geometry. See the module doc for the frames."""
    doc = _read(source)
    if origin_lonlat is not None:
        if len(origin_lonlat) != 2 or not all(math.isfinite(float(v)) for v in origin_lonlat):
            raise _core.invalid_value("origin_lonlat", repr(origin_lonlat), "a finite (longitude, latitude) pair")
        lon0, lat0 = (float(v) for v in origin_lonlat)
        if not -90.0 < lat0 < 90.0:
            raise _core.invalid_value("origin_lonlat", repr(origin_lonlat), "a latitude in (-90, 90) degrees")
    out: list[dict[str, Any]] = []
    for where, geometry in _geometries(doc):
        kind = geometry.get("type") if isinstance(geometry, Mapping) else None
        coords = geometry.get("coordinates") if isinstance(geometry, Mapping) else None
        if kind == "Polygon":
            polygons = [coords]
        elif kind == "MultiPolygon":
            polygons = coords if isinstance(coords, list) else [None]
        else:
            raise _core.invalid_value(f"{where}.type", repr(kind), "Polygon or MultiPolygon")
        for j, rings in enumerate(polygons):
            field = f"{where}.coordinates" + (f"[{j}]" if kind == "MultiPolygon" else "")
            if not isinstance(rings, list) or not rings:
                raise _core.invalid_value(field, repr(rings)[:60], "a list of linear rings")
            if len(rings) > 1:
                raise _core.invalid_value(
                    field, f"{len(rings) - 1} interior ring(s)", "an exterior ring only (holes are not supported)"
                )
            ring = [_position(f"{field}[0][{k}]", p) for k, p in enumerate(rings[0])]
            if len(ring) > 1 and ring[0] == ring[-1]:
                ring = ring[:-1]
            if origin_lonlat is None:
                vertices = [[y, x] for x, y in ring]
            else:
                k_lat = math.radians(1.0) * EARTH_RADIUS_M
                k_lon = k_lat * math.cos(math.radians(lat0))
                vertices = [[(lat - lat0) * k_lat, (lon - lon0) * k_lon] for lon, lat in ring]
            out.append({"type": "polygon", "vertices_m": vertices})
    return out


def _read(source: Mapping[str, Any] | str | os.PathLike[str]) -> Mapping[str, Any]:
    if isinstance(source, Mapping):
        return source
    if isinstance(source, os.PathLike) or (isinstance(source, str) and not source.lstrip().startswith("{")):
        path = os.fspath(source)
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise _core.io_error(path, str(e.strerror or e)) from None
    elif isinstance(source, str):
        text, path = source, "geojson"
    else:
        raise _core.invalid_value("geojson", f"a {type(source).__name__}", "a dict, JSON text or a path")
    try:
        doc = json.loads(text)
    except ValueError as e:
        raise _core.ParseError(f"could not parse {path}: {e}") from None
    if not isinstance(doc, Mapping):
        raise _core.invalid_value("geojson", f"a {type(doc).__name__}", "a GeoJSON object")
    return doc


def _geometries(doc: Mapping[str, Any]) -> list[tuple[str, Any]]:
    kind = doc.get("type")
    if kind == "FeatureCollection":
        features = doc.get("features")
        if not isinstance(features, list):
            raise _core.invalid_value("features", repr(features)[:60], "a list of features")
        return [(f"features[{i}].geometry", _feature_geometry(f"features[{i}]", f)) for i, f in enumerate(features)]
    if kind == "Feature":
        return [("geometry", _feature_geometry("feature", doc))]
    if kind in ("Polygon", "MultiPolygon"):
        return [("geometry", doc)]
    raise _core.invalid_value("type", repr(kind), "FeatureCollection, Feature, Polygon or MultiPolygon")


def _feature_geometry(where: str, feature: Any) -> Any:
    if not isinstance(feature, Mapping):
        raise _core.invalid_value(where, f"a {type(feature).__name__}", "a Feature object")
    if feature.get("type") != "Feature":
        raise _core.invalid_value(f"{where}.type", repr(feature.get("type")), "Feature")
    return feature.get("geometry")


def _position(field: str, p: Any) -> tuple[float, float]:
    ok = isinstance(p, (list, tuple)) and len(p) in (2, 3) and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in p
    )
    if not ok:
        raise _core.invalid_value(field, repr(p)[:60], "a position [x, y] (or [x, y, z]) of finite numbers")
    return float(p[0]), float(p[1])
