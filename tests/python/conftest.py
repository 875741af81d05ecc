import pytest


@pytest.fixture
def head_on():
    import colregs_gym as cg

    return cg.scenarios.thesis("head_on")
