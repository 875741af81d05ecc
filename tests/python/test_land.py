"""Land: obstacles in scenarios, the GeoJSON loader, grounding in simulate and in the env."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym.tools.geojson import EARTH_RADIUS_M, load_obstacles


def _northbound(obstacles: list) -> cg.Scenario:
    return cg.Scenario({
        "name": "land", "duration_s": 120,
        "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 5,
                     "waypoints_m": [[0, 0], [2000, 0]], "cruise_speed_mps": 5},
        "obstacles": obstacles,
    })


WALL = [{"type": "polygon", "vertices_m": [[100.2, -50], [100.2, 50], [200, 50], [200, -50]]}]


def test_simulate_ends_in_grounding_when_the_bow_reaches_the_wall():
    ep = cg.simulate(_northbound(WALL), policy="los")
    assert ep.outcome == "grounding"
    assert ep.grounding is True and ep.collision is False
    g = ep.grounding_contact
    assert g is not None and g["obstacle"] == 0
    # Hull geometry: the bow (half the hull length ahead of the centre) reaches x = 100.2 m at the
    # final sample, not at the one before.
    half = cg.Scenario(_northbound(WALL)).data["vessel"]["length"] / 2
    assert ep.own[-1, 0] + half >= 100.2 > ep.own[-2, 0] + half
    assert g["step"] == len(ep) - 1
    assert json.loads(ep.to_json())["grounding"] is True


def test_open_sea_scenarios_carry_no_obstacles_key_and_never_ground():
    sc = cg.scenarios.thesis("head_on")
    assert "obstacles" not in sc.data
    ep = cg.simulate(sc, policy="los")
    assert ep.grounding is False and ep.grounding_contact is None


def test_the_env_terminates_on_grounding_and_reports_it():
    env = cg.ColregsEnv(source={"type": "fixed", "scenario": _northbound(WALL).data})
    env.reset(seed=0)
    while True:
        obs, reward, terminated, truncated, info = env.step(np.zeros(2, np.float32))
        assert np.all(np.isfinite(obs))
        if terminated or truncated:
            break
        assert info["grounding"] is False
    assert terminated and not truncated
    assert info["grounding"] is True and info["collision"] is False
    assert info["rewards"]["grounding"] == -10.0  # the documented default weight, times -1


def test_obstacle_errors_name_the_polygon():
    with pytest.raises(cg.ColregsError, match=r"obstacles\[0\]\.vertices_m"):
        _northbound([{"type": "polygon", "vertices_m": [[0, 0], [1, 1]]}])
    with pytest.raises(cg.ColregsError, match="cross"):
        _northbound([{"type": "polygon", "vertices_m": [[0, 0], [9, 9], [9, 0], [0, 9]]}])
    with pytest.raises(cg.ColregsError, match="height"):
        _northbound([{"type": "polygon", "vertices_m": [[0, 0], [0, 9], [9, 9]], "height": 1}])


def test_geojson_local_frame_swaps_east_north_and_drops_the_closing_vertex():
    doc = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {}, "geometry": {
            "type": "Polygon", "coordinates": [[[10, 100], [20, 100], [20, 130], [10, 100]]]}},
        {"type": "Feature", "properties": {}, "geometry": {
            "type": "MultiPolygon", "coordinates": [[[[0, 0], [1, 0], [0, 1], [0, 0]]],
                                                    [[[5, 5], [6, 5], [5, 6], [5, 5]]]]}},
    ]}
    obs = load_obstacles(doc)
    assert obs[0] == {"type": "polygon", "vertices_m": [[100.0, 10.0], [100.0, 20.0], [130.0, 20.0]]}
    assert len(obs) == 3 and obs[2]["vertices_m"][1] == [5.0, 6.0]
    # Valid land for a scenario.
    sc = _northbound(obs)
    assert len(sc.data["obstacles"]) == 3


def test_geojson_lonlat_projection_around_an_origin():
    # One degree of latitude is R π / 180 north; one degree of longitude at 60° N half of that east.
    deg = EARTH_RADIUS_M * math.pi / 180.0
    poly = {"type": "Polygon", "coordinates": [[[10.0, 60.0], [11.0, 60.0], [10.0, 61.0], [10.0, 60.0]]]}
    (o,) = load_obstacles(json.dumps(poly), origin_lonlat=(10.0, 60.0))
    v = o["vertices_m"]
    assert v[0] == [0.0, 0.0]
    assert v[1][0] == 0.0 and v[1][1] == pytest.approx(deg * 0.5, rel=1e-12)
    assert v[2][0] == pytest.approx(deg, rel=1e-12) and v[2][1] == 0.0
    assert deg == pytest.approx(111_195.08, abs=0.01)


def test_geojson_refusals_name_the_feature(tmp_path):
    hole = {"type": "Polygon", "coordinates": [[[0, 0], [9, 0], [0, 9], [0, 0]], [[1, 1], [2, 1], [1, 2], [1, 1]]]}
    with pytest.raises(cg.ColregsError, match="interior ring"):
        load_obstacles(hole)
    fc = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [9, 0], [0, 9]]]}},
        {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}}]}
    with pytest.raises(cg.ColregsError, match=r"features\[1\]\.geometry\.type"):
        load_obstacles(fc)
    with pytest.raises(cg.ColregsError, match=r"coordinates\[0\]\[1\]"):
        load_obstacles({"type": "Polygon", "coordinates": [[[0, 0], [9, "x"], [0, 9]]]})
    with pytest.raises(cg.ColregsError, match="origin_lonlat"):
        load_obstacles(hole, origin_lonlat=(0.0, 95.0))
    path = tmp_path / "land.geojson"
    path.write_text(json.dumps(fc["features"][0]))
    assert load_obstacles(path)[0]["vertices_m"] == [[0.0, 0.0], [0.0, 9.0], [9.0, 0.0]]


def test_coastal_presets_from_name_and_spec():
    assert cg.scenarios.coastal_names() == ["strait", "harbour", "channel"]
    for name in cg.scenarios.coastal_names():
        sc = cg.scenarios.from_spec(f"coastal:{name}")
        assert sc.name == f"coastal/{name}" and sc.data["obstacles"]
    with pytest.raises(cg.ColregsError, match="strait"):
        cg.scenarios.coastal("fjord")


def test_random_islands_keep_the_targets_and_are_seeded():
    assert cg.scenarios.random_defaults()["islands"] == 0
    a, b = cg.scenarios.random(7), cg.scenarios.random(7, islands=2)
    assert "obstacles" not in a.data and 1 <= len(b.data["obstacles"]) <= 2
    assert a.data["targets"] == b.data["targets"]
    assert b == cg.scenarios.random(7, islands=2)
    with pytest.raises(cg.ColregsError, match="islands"):
        cg.scenarios.random(7, islands=9)


def test_the_coastal_benchmark_suite_reports_groundings():
    from colregs_gym.tools import benchmark

    scs = benchmark.suite_scenarios("coastal")
    assert len(scs) == 3 + benchmark.COASTAL_RANDOM
    assert all(s.data.get("obstacles") for s in scs[:3])
    res = benchmark.run_benchmark(["coastal"], ["los"], progress=False)
    (row,) = benchmark.summarise(res["rows"])
    assert row["suite"] == "coastal" and row["episodes"] == len(scs)
    # Path following collides in each coastal preset (the encounters are built so) and never leaves
    # its path, which the land leaves clear.
    presets = [r for r in res["rows"] if r["scenario"].startswith("coastal/")]
    assert [r["collision"] for r in presets] == [True] * 3
    assert row["grounding_rate"] == 0.0
    assert "ground" in benchmark.format_table([row], "coastal")


def test_plots_draw_the_land_and_mark_the_grounding():
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    from colregs_gym.tools import plots

    fig = plots.coastal_figure(None, ["los"])
    assert len(fig.axes) == 3
    # The channel's two banks, drawn with their vertices in (east, north).
    banks = [p for p in fig.axes[2].patches if isinstance(p, Polygon)]
    assert len(banks) == 2
    xy = banks[0].get_xy()  # closed by matplotlib: first vertex repeated
    assert xy[:4, ::-1].tolist() == cg.scenarios.coastal("channel").data["obstacles"][0]["vertices_m"]
    plt.close(fig)
    ep = cg.simulate(_northbound(WALL), policy="los")
    fig = plots.episode_figure(ep)
    labels = [h.get_label() for ax in fig.axes for h in ax.get_lines()]
    assert "grounding" in labels
    plt.close(fig)
