"""Latitude and longitude to the scenario's local frame and back, defined once for the AIS tools and
the scenario converters.

The local frame is the NED plane tangent at a reference point ``(φ0, λ0)`` on the WGS-84 ellipsoid
(flat-Earth navigation: Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed.
2021, §2.5.2): ``north = R_M (φ − φ0)``, ``east = R_N cos φ0 (λ − λ0)``, with the meridian and prime
vertical radii of curvature at ``φ0``, ``R_N = a / √(1 − e² sin² φ0)`` and
``R_M = R_N (1 − e²) / (1 − e² sin² φ0)`` (``a = 6 378 137 m``, ``f = 1/298.257223563``, NIMA TR8350.2).
Within 10 km of the reference its error is a few decimetres at most, below AIS position noise, and
encounters are a few kilometres across; :func:`to_geo` is its exact inverse.
"""

from __future__ import annotations

import numpy as np

__all__ = ["WGS84_A", "WGS84_F", "KNOT_MPS", "radii", "to_local", "to_geo"]

#: WGS-84 semi-major axis [m] and flattening (NIMA TR8350.2).
WGS84_A = 6_378_137.0
WGS84_F = 1.0 / 298.257223563
_E2 = WGS84_F * (2.0 - WGS84_F)
#: One knot [m/s] (1852 m per hour).
KNOT_MPS = 1852.0 / 3600.0


def radii(lat0: float) -> tuple[float, float]:
    """``(R_M, R_N)`` [m]: the meridian and prime-vertical radii of curvature at latitude ``lat0`` [deg]."""
    s2 = np.sin(np.radians(lat0)) ** 2
    rn = WGS84_A / np.sqrt(1.0 - _E2 * s2)
    return float(rn * (1.0 - _E2) / (1.0 - _E2 * s2)), float(rn)


def to_local(lat, lon, lat0: float, lon0: float) -> tuple[np.ndarray, np.ndarray]:
    """``(north, east)`` [m] of ``(lat, lon)`` [deg] in the plane tangent at ``(lat0, lon0)``."""
    rm, rn = radii(lat0)
    lat = np.asarray(lat, dtype=np.float64)
    lon = np.asarray(lon, dtype=np.float64)
    dlon = (lon - lon0 + 180.0) % 360.0 - 180.0
    return rm * np.radians(lat - lat0), rn * np.cos(np.radians(lat0)) * np.radians(dlon)


def to_geo(north, east, lat0: float, lon0: float) -> tuple[np.ndarray, np.ndarray]:
    """``(lat, lon)`` [deg] of local ``(north, east)`` [m]: the inverse of :func:`to_local`."""
    rm, rn = radii(lat0)
    lat = lat0 + np.degrees(np.asarray(north, dtype=np.float64) / rm)
    lon = lon0 + np.degrees(np.asarray(east, dtype=np.float64) / (rn * np.cos(np.radians(lat0))))
    return lat, (lon + 180.0) % 360.0 - 180.0
