"""CommonOcean scenario XML (Krasowski & Althoff, "CommonOcean: Composable Benchmarks for Motion
Planning on Oceans", ITSC 2022; read and written by ``commonocean-io``) to and from the native scenario.

CommonOcean's plane is Cartesian with ``x`` east and ``y`` north and orientations counter-clockwise from
``x`` [rad] (its CommonRoad heritage); the native frame is NED with compass headings, so
``x = east``, ``y = north``, ``orientation = π/2 − ψ``.

* Written: the own ship is the planning problem (its initial state; its intermediate waypoints as
  ``waypoint`` regions and its last as the goal, circles of the LOS acceptance radius, within the
  scenario's duration); every target is a dynamic obstacle (a ``motorvessel`` rectangle of the vessel
  model's length and beam) with its trajectory at every time step: the states it sails in the native
  simulator (exact for constant, waypoint and track targets, which do not react; a reactive ``policy``
  target is written as it sails with the own ship out of its way, since CommonOcean obstacles do not
  react). What CommonOcean has no element for (the own ship's cruise speed and exact route, the
  duration, the vessel model) is kept as JSON in an XML comment, which readers ignore.
* Read: the own ship from the planning problem (route: initial position, waypoints, goal centre; cruise
  speed: its initial speed, unless the comment says); every dynamic obstacle as a ``"track"`` target
  replaying its trajectory (linear between the time steps, so exactly at them). Static obstacles, waters
  and shallows are not read (no land yet from CommonOcean); the error names what is missing.

XML is parsed with the standard library's expat (no external entities, no DTD fetching).
"""

from __future__ import annotations

import json
import math
import re
import xml.etree.ElementTree as ET
from typing import Any

import numpy as np

from ... import _core
from ...scenarios import Scenario

__all__ = ["to_xml", "from_xml", "COMMENT_TAG", "VERSION"]

#: The CommonOcean format version written (commonocean-io 2025.1 writes "2022a").
VERSION = "2022a"
#: The comment prefix of the native fields kept in a written file.
COMMENT_TAG = "colregs-gym:"
#: Where the own ship is put when the targets' trajectories are recorded alone [m].
_AWAY_M = 1.0e7


def _orientation(psi: float) -> float:
    return math.atan2(math.cos(psi), math.sin(psi))  # π/2 − ψ, wrapped to (−π, π]


def _psi_deg(orientation: float) -> float:
    return math.degrees(math.pi / 2 - orientation) % 360.0


def _sub(parent: ET.Element, tag: str, text: Any = None) -> ET.Element:
    e = ET.SubElement(parent, tag)
    if text is not None:
        e.text = repr(float(text)) if isinstance(text, float) else str(text)
    return e


def _exact(parent: ET.Element, tag: str, value: Any) -> None:
    _sub(_sub(parent, tag), "exact", value)


def _point(parent: ET.Element, north: float, east: float) -> None:
    p = _sub(_sub(parent, "position"), "point")
    _sub(p, "x", float(east))
    _sub(p, "y", float(north))


def _initial(parent: ET.Element, north: float, east: float, psi: float, u: float, r: float = 0.0) -> None:
    s = _sub(parent, "initialState")
    _exact(s, "time", 0)
    _point(s, north, east)
    _exact(s, "velocity", float(u))
    _exact(s, "velocityY", 0.0)
    _exact(s, "orientation", _orientation(psi))
    _exact(s, "yawRate", float(r))


def _region(parent: ET.Element, tag: str, north: float, east: float, radius: float, n_steps: int) -> None:
    g = _sub(parent, tag)
    c = _sub(_sub(g, "position"), "circle")
    _sub(c, "radius", float(radius))
    center = _sub(c, "center")
    _sub(center, "x", float(east))
    _sub(center, "y", float(north))
    t = _sub(g, "time")
    _sub(t, "intervalStart", 0)
    _sub(t, "intervalEnd", n_steps)


def _target_tracks(sc: Scenario) -> np.ndarray:
    """``(k, n + 1, 6)``: each target's states at every step, sailed with the own ship out of the way."""
    from ...sim import simulate

    d = sc.data
    if not d["targets"]:
        return np.zeros((0, 0, 6))
    o = d["own_ship"]
    o["position_m"] = [o["position_m"][0] + _AWAY_M, o["position_m"][1]]
    o["waypoints_m"] = [[p[0] + _AWAY_M, p[1]] for p in o["waypoints_m"]]
    d["stop_at_goal"] = False
    d["sensors"] = "perfect"
    ep = simulate(Scenario(d), "los")
    return np.asarray(ep.targets)


def _benchmark_id(name: str) -> str:
    return "ZAM_" + (re.sub(r"[^A-Za-z0-9]+", "", name.title()) or "Scenario") + "-1_1_T-1"


def to_xml(scenario: Scenario) -> str:
    """A native scenario as CommonOcean XML text."""
    d = scenario.data
    if d.get("obstacles"):
        raise _core.invalid_value("obstacles", f"{len(d['obstacles'])} polygon(s)",
                                  "none: land is not converted to CommonOcean yet (its waters and shallows)")
    n = scenario.data["duration_s"] / d["dt_s"]
    n_steps = int(round(n))
    root = ET.Element("commonOcean", {
        "timeStepSize": repr(float(d["dt_s"])), "commonOceanVersion": VERSION, "author": "colregs-gym",
        "affiliation": "colregs-gym", "source": f"colregs-gym {d['name']}", "benchmarkID": _benchmark_id(d["name"]),
        "date": "2026-01-01"})
    keep = {"name": d["name"], "duration_s": d["duration_s"], "stop_at_goal": d["stop_at_goal"],
            "own_waypoints_m": d["own_ship"]["waypoints_m"], "cruise_speed_mps": d["own_ship"]["cruise_speed_mps"]}
    for key in ("description", "vessel", "controller", "los", "integrator", "environment", "sensors", "sensors_seed"):
        if key in d:
            keep[key] = d[key]
    root.append(ET.Comment(" " + COMMENT_TAG + json.dumps(keep).replace("--", "- -") + " "))
    loc = _sub(root, "location")
    _sub(loc, "geoNameId", -999)
    _sub(loc, "gpsLatitude", 999)
    _sub(loc, "gpsLongitude", 999)
    ET.SubElement(_sub(root, "scenarioTags"), "open_sea")
    area = _sub(_sub(root, "navigationableArea"), "rectangle")
    for tag, v in (("length", 0), ("width", 0), ("orientation", 0.0)):
        _sub(area, tag, v)
    c = _sub(area, "center")
    _sub(c, "x", 0.0)
    _sub(c, "y", 0.0)
    tracks = _target_tracks(scenario)
    vessel = d["vessel"]
    for i, states in enumerate(tracks):
        ob = _sub(root, "dynamicObstacle")
        ob.set("id", str(i + 1))
        _sub(ob, "type", "motorvessel")
        _sub(ob, "depth", 5.0)
        rect = _sub(_sub(ob, "shape"), "rectangle")
        _sub(rect, "length", float(vessel["length"]))
        _sub(rect, "width", float(vessel["beam"]))
        s0 = states[0]
        _initial(ob, s0[0], s0[1], s0[2], float(np.hypot(s0[3], s0[4])))
        traj = _sub(ob, "trajectory")
        for k in range(1, min(len(states), n_steps + 1)):
            s = _sub(traj, "state")
            _exact(s, "time", k)
            _point(s, states[k, 0], states[k, 1])
            _exact(s, "orientation", _orientation(float(states[k, 2])))
            _exact(s, "velocity", float(np.hypot(states[k, 3], states[k, 4])))
    o = d["own_ship"]
    pp = _sub(root, "planningProblem")
    pp.set("id", str(len(tracks) + 1000))
    _initial(pp, o["position_m"][0], o["position_m"][1], math.radians(o["heading_deg"]), o["speed_mps"])
    radius = float(d["los"]["acceptance_radius_m"])
    goal = o["waypoints_m"][-1]
    _region(pp, "goalState", goal[0], goal[1], radius, n_steps)
    for w in o["waypoints_m"][1:-1]:
        _region(pp, "waypoint", w[0], w[1], radius, n_steps)
    ET.indent(root)
    return "<?xml version='1.0' encoding='UTF-8'?>\n" + ET.tostring(root, encoding="unicode") + "\n"


def _float(node: ET.Element | None, where: str) -> float:
    if node is None:
        raise _core.invalid_value(where, "missing", "a number")
    exact = node.find("exact")
    text = (exact if exact is not None else node).text
    try:
        return float(text or "")
    except ValueError:
        raise _core.invalid_value(where, repr(text), "a number") from None


def _position(state: ET.Element, where: str) -> tuple[float, float]:
    p = state.find("position/point")
    if p is None:
        p = state.find("position/circle/center")
    if p is None:
        p = state.find("position/rectangle/center")
    if p is None:
        raise _core.invalid_value(f"{where}.position", "missing", "a point (or a circle or rectangle's centre)")
    return _float(p.find("y"), f"{where}.position.y"), _float(p.find("x"), f"{where}.position.x")


def _time(state: ET.Element, where: str) -> float:
    t = state.find("time")
    if t is None:
        raise _core.invalid_value(f"{where}.time", "missing", "a time step")
    if t.find("intervalEnd") is not None:
        return _float(t.find("intervalEnd"), f"{where}.time")
    return _float(t, f"{where}.time")


def from_xml(text: str) -> dict[str, Any]:
    """A CommonOcean scenario's XML text as a native scenario document (validate it with ``Scenario``)."""
    try:
        root = ET.fromstring(text, parser=ET.XMLParser(target=ET.TreeBuilder(insert_comments=True)))
    except ET.ParseError as e:
        raise _core.ParseError(f"could not parse CommonOcean XML: {e}") from None
    if root.tag != "commonOcean":
        raise _core.invalid_value("root element", f"<{root.tag}>", "<commonOcean>")
    dt = _float_attr(root, "timeStepSize")
    keep: dict[str, Any] = {}
    for node in root.iter():
        body = (node.text or "").strip()
        if callable(node.tag) and body.startswith(COMMENT_TAG):  # a comment
            try:
                keep = json.loads(body[len(COMMENT_TAG):].replace("- -", "--"))
            except ValueError:
                keep = {}
    pp = root.find("planningProblem")
    if pp is None:
        raise _core.invalid_value("planningProblem", "missing", "one planning problem: the own ship")
    init = pp.find("initialState")
    if init is None:
        raise _core.invalid_value("planningProblem.initialState", "missing", "the own ship's initial state")
    start = _position(init, "planningProblem.initialState")
    psi_deg = _psi_deg(_float(init.find("orientation"), "planningProblem.initialState.orientation"))
    speed = _float(init.find("velocity"), "planningProblem.initialState.velocity")
    goal = pp.find("goalState")
    if "own_waypoints_m" in keep:
        route = keep["own_waypoints_m"]
    else:
        if goal is None or goal.find("position") is None:
            raise _core.invalid_value("planningProblem.goalState.position", "missing", "a goal region: the own route's end")
        route = [list(start), *(list(_position(w, "planningProblem.waypoint")) for w in pp.findall("waypoint")),
                 list(_position(goal, "planningProblem.goalState"))]
    duration = keep.get("duration_s")
    if duration is None:
        ends = [_time(goal, "planningProblem.goalState")] if goal is not None and goal.find("time") is not None else []
        duration = (max(ends) if ends else 3000) * dt
    doc: dict[str, Any] = {
        "name": keep.get("name") or root.get("benchmarkID") or "commonocean",
        "dt_s": dt, "duration_s": duration,
        "own_ship": {"position_m": list(start), "heading_deg": psi_deg, "speed_mps": speed, "waypoints_m": route,
                     "cruise_speed_mps": keep.get("cruise_speed_mps", speed)},
        "targets": [],
    }
    for key in ("stop_at_goal", "description", "vessel", "controller", "los", "integrator", "environment", "sensors",
                "sensors_seed"):
        if key in keep:
            doc[key] = keep[key]
    for ob in root.findall("dynamicObstacle"):
        where = f"dynamicObstacle[id={ob.get('id')}]"
        s0 = ob.find("initialState")
        if s0 is None:
            raise _core.invalid_value(f"{where}.initialState", "missing", "the obstacle's initial state")
        times = [0.0]
        points = [_position(s0, f"{where}.initialState")]
        for k, s in enumerate(ob.findall("trajectory/state")):
            times.append(_time(s, f"{where}.trajectory.state[{k}]") * dt)
            points.append(_position(s, f"{where}.trajectory.state[{k}]"))
        psi0 = _psi_deg(_float(s0.find("orientation"), f"{where}.initialState.orientation"))
        if len(points) < 2:  # a still obstacle: its initial state held
            v = _float(s0.find("velocity"), f"{where}.initialState.velocity")
            doc["targets"].append({"position_m": list(points[0]), "heading_deg": psi0, "speed_mps": v,
                                   "behaviour": {"type": "constant"}})
            continue
        dn, de = points[1][0] - points[0][0], points[1][1] - points[0][1]
        seg = math.hypot(dn, de) / (times[1] - times[0])
        heading = math.degrees(math.atan2(de, dn)) % 360.0 if seg > 1e-6 else psi0
        doc["targets"].append({
            "position_m": list(points[0]), "heading_deg": heading, "speed_mps": seg,
            "behaviour": {"type": "track", "times_s": times, "positions_m": [list(p) for p in points]},
        })
    return doc


def _float_attr(root: ET.Element, name: str) -> float:
    v = root.get(name)
    try:
        return float(v or "")
    except ValueError:
        raise _core.invalid_value(f"commonOcean.{name}", repr(v), "a number") from None
