"""The binding's error helpers (``python/src/errors.rs``): the Python side words its refusals through
the core, so a refusal reads the same whichever side made it."""

from __future__ import annotations

import pytest

import colregs_gym as cg
from colregs_gym import _core


def core_error(fn, *args, **kwargs) -> Exception:
    with pytest.raises(cg.ColregsError) as e:
        fn(*args, **kwargs)
    return e.value


def test_each_helper_returns_its_class_with_the_core_wording(tmp_path):
    # The core's own refusals, remade field by field by the helpers.
    core = core_error(cg.ColregsEnv, decision_steps=0)
    assert type(core) is cg.InvalidValueError
    made = _core.invalid_value("decision_steps", "0", "an integer in 1..=10000")
    assert type(made) is cg.InvalidValueError
    assert str(made) == str(core) == "invalid value for `decision_steps`: 0 (allowed: an integer in 1..=10000)"

    core = core_error(cg.scenarios.thesis, "nope")
    assert type(core) is cg.UnknownNameError
    made = _core.unknown_name("thesis scenario", "nope", ", ".join(cg.scenarios.thesis_names()))
    assert type(made) is cg.UnknownNameError
    assert str(made) == str(core)

    made = _core.io_error("/no/such/file.json", "No such file or directory")
    assert type(made) is cg.ColregsIOError and isinstance(made, OSError)
    assert str(made) == "i/o error on `/no/such/file.json`: No such file or directory"
    missing = tmp_path / "missing.json"
    with pytest.raises(cg.ColregsIOError) as e:
        cg.Scenario(missing)
    assert str(e.value) == f"i/o error on `{missing}`: No such file or directory"

    # Returned, not raised: the caller raises it (and chains it as it likes).
    with pytest.raises(cg.InvalidValueError, match="^invalid value for `x`: 'v' ") as e:
        raise _core.invalid_value("x", repr("v"), "anything") from None
    assert e.value.__suppress_context__


def test_a_python_side_refusal_names_the_field_and_the_value():
    env = cg.ColregsEnv()
    with pytest.raises(cg.InvalidValueError) as e:
        env.reset(seed=-1)
    assert str(e.value) == "invalid value for `seed`: -1 (allowed: an integer >= 0)"
    with pytest.raises(cg.UnknownNameError) as e:
        cg.scenarios.from_spec("nope:1")
    assert str(e.value).startswith("unknown scenario spec `nope:1` (known: thesis:NAME")
    with pytest.raises(cg.InvalidValueError, match="^invalid value for `scenario`: a float "):
        cg.Scenario(1.5)
