"""Scenario loading and validation: every refusal names the field, the value and what is allowed."""

import json
import math
import pickle

import pytest

import colregs_gym as cg
from colregs_gym import scenarios


def test_defaults_are_filled_in():
    s = cg.Scenario(
        {"name": "d", "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 0,
                                    "waypoints_m": [[0, 0], [10, 0]], "cruise_speed_mps": 1}}
    )
    assert s.data["dt_s"] == 0.1 and s.data["duration_s"] == 300
    assert s.data["vessel"]["m"] == 3980.0
    assert s.data["targets"] == []


@pytest.mark.parametrize(
    "edit, field",
    [
        (lambda d: d.update(dt_s=0), "dt_s"),
        (lambda d: d.update(dt_s=-1.0), "dt_s"),
        (lambda d: d.update(typo=1), "typo"),
        (lambda d: d["own_ship"].update(waypoints_m=[[0, 0]]), "own_ship.waypoints_m"),
        (lambda d: d["vessel"].update(m=-1.0), "vessel.m"),
        (lambda d: d["own_ship"].update(position_m=[math.nan, 0.0]), "own_ship.position_m[0]"),
        (lambda d: d["targets"][0].update(speed_mps=math.inf), "targets[0].speed_mps"),
        (lambda d: d["targets"][0].update(speed_mps=-2), "targets[0].speed_mps"),
        (lambda d: d.pop("own_ship"), "own_ship"),
    ],
)
def test_bad_scenarios_name_the_field(edit, field):
    d = scenarios.thesis("head_on").data
    edit(d)
    with pytest.raises(cg.ColregsError) as e:
        cg.Scenario(d)
    assert field in str(e.value)
    assert isinstance(e.value, ValueError)


def test_errors_are_value_errors_with_a_hierarchy():
    assert issubclass(cg.InvalidValueError, cg.ColregsError)
    assert issubclass(cg.ParseError, cg.ColregsError)
    assert issubclass(cg.ColregsError, ValueError)
    with pytest.raises(cg.ParseError):
        cg.Scenario("{not json")
    with pytest.raises(cg.ColregsIOError):
        cg.Scenario("/nonexistent/file.json")


def test_presets_and_their_errors():
    assert scenarios.thesis_names() == ["head_on", "overtaking", "crossing_left", "crossing_right", "combined"]
    with pytest.raises(cg.UnknownNameError, match="head_on"):
        scenarios.thesis("nope")
    with pytest.raises(cg.InvalidValueError, match="case"):
        scenarios.imazu(23)
    with pytest.raises(cg.InvalidValueError, match="case"):
        scenarios.imazu(0)
    with pytest.raises(cg.InvalidValueError, match="own_speed"):
        scenarios.imazu(1, own_speed=-3)
    with pytest.raises(cg.ColregsError, match="max_targtes"):
        scenarios.random(0, max_targtes=2)
    with pytest.raises(cg.InvalidValueError, match="seed"):
        scenarios.random(-1)


def test_random_config_overrides_and_seeding():
    a = scenarios.random(5, max_targets=2, situations=["HO"])
    assert 1 <= a.n_targets <= 2
    assert all(t["label"] == "HO" for t in a.data["targets"])
    assert a == scenarios.random(5, max_targets=2, situations=["HO"])
    assert a != scenarios.random(6, max_targets=2, situations=["HO"])


def test_imazu_rescaling_keeps_the_meeting_geometry():
    # Own speed V and meeting time T: the own ship starts V*T from the origin, heading north.
    s = scenarios.imazu(1, own_speed=6.0, meeting_time=200.0).data
    assert s["own_ship"]["position_m"] == pytest.approx([-1200.0, 0.0])
    assert s["targets"][0]["position_m"] == pytest.approx([1200.0, 0.0])
    assert s["targets"][0]["speed_mps"] == pytest.approx(6.0)


def test_scenario_pickles_and_replaces():
    s = scenarios.thesis("combined")
    assert pickle.loads(pickle.dumps(s)) == s
    assert s.replace(duration_s=60).data["duration_s"] == 60


def test_wrong_types_name_the_field_path():
    d = scenarios.thesis("head_on").data
    d["targets"][0]["speed_mps"] = "fast"
    with pytest.raises(cg.ParseError, match=r"targets\[0\]\.speed_mps"):
        cg.Scenario(d)


@pytest.mark.parametrize(
    "field, value",
    [
        ("speed_mps", float("nan")),
        ("speed_mps", math.inf),
        ("speed_mps", True),  # JSON's data model: a bool is not a number
        ("speed_mps", object()),
        ("position_m", {1.0, 2.0, 3.0}),
    ],
)
def test_values_outside_json_name_the_field_path(field, value):
    # Dicts cross into the core as objects, read in JSON's data model: a value a JSON document cannot
    # hold is refused as the same document's text would be, naming its path.
    d = scenarios.thesis("head_on").data
    d["targets"][0][field] = value
    with pytest.raises(cg.ParseError, match=rf"could not parse scenario: at `targets\[0\]\.{field}`: "):
        cg.Scenario(d)


def test_documents_come_back_as_json_would_give_them():
    # Lists, not tuples (positions are fixed-size arrays in the core), in the core's field order.
    d = scenarios.thesis("head_on").data
    assert type(d["own_ship"]["position_m"]) is list
    assert all(type(w) is list for w in d["own_ship"]["waypoints_m"])
    assert list(d)[:4] == ["name", "description", "dt_s", "duration_s"]
    assert json.loads(scenarios.thesis("head_on").to_json()) == d


def test_a_json_array_is_not_a_scenario(tmp_path):
    # A list of scenarios in one file: say what a scenario is, not where the parser tripped.
    path = tmp_path / "two.json"
    path.write_text(json.dumps([cg.scenarios.imazu(1).data, cg.scenarios.imazu(2).data]))
    for source, where in ((str(path), f" in {path}"), (path, f" in {path}"), ("[1, 2]", "")):
        with pytest.raises(cg.InvalidValueError) as e:
            cg.Scenario(source)
        assert str(e.value).startswith(f"invalid value for `scenario`: a JSON array{where} (allowed: a scenario is a JSON object")
    (tmp_path / "s.json").write_text('"head_on"')
    with pytest.raises(cg.InvalidValueError, match="a JSON string"):
        cg.Scenario(tmp_path / "s.json")


def test_vessel_models_statuses_and_ais_codes():
    import colregs_gym as cg

    assert cg.vessel_names()[0] == "viknes830" and {"otter", "kvlcc2"} <= set(cg.vessel_names())
    assert cg.nav_statuses()[0] == "power_driven" and "constrained_by_draught" in cg.nav_statuses()
    # MSS otter.m: 2.0 m x 1.08 m; SIMMAN 2008 KVLCC2: 320 m x 58 m.
    assert (cg.vessel_model("otter")["params"]["length"], cg.vessel_model("otter")["params"]["beam"]) == (2.0, 1.08)
    assert cg.vessel_model("kvlcc2")["params"]["length"] == 320.0
    # ITU-R M.1371-5: status 8 = under way sailing; type 30 = fishing (status 15 undefined).
    assert cg.vessel_from_ais(37, 8)["status"] == "sailing"
    assert cg.vessel_from_ais(30, 15, 20.0, 6.0) == {
        "vessel": {"model": "viknes830", "length": 20.0, "beam": 6.0}, "status": "fishing"}
    with pytest.raises(cg.InvalidValueError, match="nav_status"):
        cg.vessel_from_ais(30, 16)
    with pytest.raises(cg.UnknownNameError, match="kvlcc2"):
        cg.vessel_model("titanic")


def test_traffic_mix_is_off_by_default_and_on_its_own_stream():
    from colregs_gym import scenarios

    plain = scenarios.random(5)
    assert all("vessel" not in t and "status" not in t for t in plain.data["targets"])
    mixed = scenarios.random(5, traffic={})
    assert len(mixed.data["targets"]) == len(plain.data["targets"])
    assert all("vessel" in t for t in mixed.data["targets"])
    assert mixed.data == scenarios.random(5, traffic={}).data
    suite = scenarios.suite("mixed")
    assert len(suite) == scenarios.MIXED_RANDOM and suite[0].name == "mixed/0"
