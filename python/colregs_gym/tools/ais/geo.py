"""Latitude and longitude to the scenario's local frame and back, defined once for the AIS tools.

The local frame is the NED plane tangent at a reference point ``(lat0, lon0)``: ``north = R (φ − φ0)``,
``east = R cos φ0 (λ − λ0)`` (the equirectangular projection; Snyder, *Map Projections: A Working
Manual*, USGS 1987, p. 90), with ``R = 6 371 008.8 m``, the IUGG mean Earth radius (Moritz, *Geodetic
Reference System 1980*). Within 10 km of the reference its error is below 0.1 % of the distance,
far below AIS position noise, and encounters are a few kilometres across.
"""

from __future__ import annotations

import numpy as np

__all__ = ["EARTH_RADIUS_M", "KNOT_MPS", "to_local", "to_geo"]

#: The IUGG mean Earth radius [m].
EARTH_RADIUS_M = 6_371_008.8
#: One knot [m/s] (1852 m per hour).
KNOT_MPS = 1852.0 / 3600.0


def to_local(lat, lon, lat0: float, lon0: float) -> tuple[np.ndarray, np.ndarray]:
    """``(north, east)`` [m] of ``(lat, lon)`` [deg] in the plane tangent at ``(lat0, lon0)``."""
    lat = np.asarray(lat, dtype=np.float64)
    lon = np.asarray(lon, dtype=np.float64)
    north = EARTH_RADIUS_M * np.radians(lat - lat0)
    dlon = (lon - lon0 + 180.0) % 360.0 - 180.0
    east = EARTH_RADIUS_M * np.cos(np.radians(lat0)) * np.radians(dlon)
    return north, east


def to_geo(north, east, lat0: float, lon0: float) -> tuple[np.ndarray, np.ndarray]:
    """``(lat, lon)`` [deg] of local ``(north, east)`` [m]: the inverse of :func:`to_local`."""
    lat = lat0 + np.degrees(np.asarray(north, dtype=np.float64) / EARTH_RADIUS_M)
    lon = lon0 + np.degrees(np.asarray(east, dtype=np.float64) / (EARTH_RADIUS_M * np.cos(np.radians(lat0))))
    return lat, (lon + 180.0) % 360.0 - 180.0
