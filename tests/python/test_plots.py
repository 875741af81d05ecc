"""Figures of one episode, of several policies on one scenario, and of the benchmark (plots.py)."""

import numpy as np
import pytest

import colregs_gym as cg

plots = pytest.importorskip("colregs_gym.tools.plots")
from PIL import Image  # noqa: E402  (a matplotlib dependency)


@pytest.fixture(scope="module")
def crossing():
    """Imazu case 12 (two give-way crossings) with SBG: two reported pairs, a manoeuvre, no contact."""
    return cg.evaluate("imazu:12", "sbg:improved")


def test_episode_figure_in_every_format(tmp_path, crossing):
    for ext, magic in ((".png", b"\x89PNG"), (".svg", b"<?xml"), (".pdf", b"%PDF")):
        path = tmp_path / f"ep{ext}"
        plots.episode_figure(crossing, path)
        data = path.read_bytes()
        assert data.startswith(magic), ext
        assert len(data) > 20_000, ext
    with Image.open(tmp_path / "ep.png") as im:
        assert im.size == (1000, 1050)  # 10 x 10.5 in at 100 dpi


def test_episode_figure_draws_the_reports_cpas_and_roles(crossing):
    fig = plots.episode_figure(crossing)
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    pairs = crossing.colregs["pairs"]
    assert len(pairs) == 2
    for p in pairs:
        k = p["target"] + 1
        assert f"T{k}: {p['situation']}, own ship {p['role']}" in texts
        assert any(t.startswith(f"CPA {p['r_cpa_m']:.0f} m") for t in texts)
    # The manoeuvre onsets are the report's, drawn on each time series.
    ax_range = fig.axes[2]
    onsets = sorted(float(line.get_xdata()[0]) for line in ax_range.get_lines() if line.get_linestyle() == "--")
    assert onsets == sorted(p["t_maneuver_s"] for p in pairs)
    # SBG's circles round each target at its CPA: the thesis's inner 20 m ... (thesis §4.2); the
    # improved preset widens the outer one.
    radii = sorted({round(c.get_radius()) for c in fig.axes[0].patches if hasattr(c, "get_radius")})
    assert 20 in radii and len(radii) == 2
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_safety_radii_of_the_thesis_presets():
    # Thesis §4.2: R_s,inner = 20 m, R_s,outer = 70 m.
    assert plots.safety_radii("sbg:thesis") == [("SBG inner circle", 20.0), ("SBG outer circle", 70.0)]
    assert plots.safety_radii("los") == []
    assert plots.safety_radii("no-such-policy") == []
    assert [name for name, _ in plots.safety_radii("vo")] == ["VO collision radius"]


def test_encounter_box_holds_every_cpa(crossing):
    n, e, h = plots.encounter_box([crossing])
    assert h >= 150
    for p in crossing.colregs["pairs"]:
        i = int(np.argmin(np.abs(crossing.t - p["t_cpa_s"])))
        for pos in (crossing.own[i, :2], crossing.targets[p["target"], i, :2]):
            assert abs(pos[0] - n) < h and abs(pos[1] - e) < h
    # Much smaller than the 2.4 km route.
    assert h < 600


def test_collision_is_marked(tmp_path):
    ep = cg.evaluate("thesis:head_on", "los")
    assert ep.collision
    fig = plots.episode_figure(ep)
    assert any(line.get_label() == "collision" for line in fig.axes[0].get_lines())
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_compare_figure_with_a_score_table(tmp_path):
    eps = [cg.evaluate("imazu:5", p) for p in ("los", "vo:improved", "sbg:improved")]
    path = tmp_path / "cmp.png"
    fig = plots.compare_figure(eps)
    table = [a for a in fig.axes if a.tables][0].tables[0]
    cells = table.get_celld()
    assert [cells[(i + 1, 0)].get_text().get_text() for i in range(3)] == ["los", "vo:improved", "sbg:improved"]
    # Every score cell is the episode's own: its COLREGs report's overall and per-rule scores (the
    # report's minimum over pairs), its outcome and its closest range, in the header's order.
    from colregs_gym.rules import RULES

    head = [cells[(0, j)].get_text().get_text() for j in range(4 + len(RULES))]
    assert head == ["policy", "outcome", "d_min [m]", "overall", *RULES]
    for i, ep in enumerate(eps, start=1):
        row = [cells[(i, j)].get_text().get_text() for j in range(len(head))]
        rep = ep.colregs
        assert row[1:3] == [ep.outcome, f"{rep['min_range_m']:.0f}"]
        scores = [rep["overall"]] + [rep["rules"][r]["min"] if r in rep["rules"] else float("nan") for r in RULES]
        assert row[3:] == ["—" if not np.isfinite(v) else f"{v:.2f}" for v in scores], (ep.policy, row)
    import matplotlib.pyplot as plt

    plt.close(fig)
    plots.compare_figure(eps, path)
    assert path.stat().st_size > 20_000
    with pytest.raises(cg.InvalidValueError):
        plots.compare_figure([])


def test_benchmark_plots_show_encounters_rules_and_route_keeping(tmp_path):
    from colregs_gym.tools import benchmark

    result = benchmark.run_benchmark(["thesis"], ["los", "vo:improved"], progress=False)
    written = plots.benchmark_plots(result, str(tmp_path))
    names = sorted(p.rsplit("/", 1)[-1] for p in written)
    expected = ["encounters_thesis.png", "route_keeping.png", "scores.png", "tracks_thesis.png"]
    expected += [f"scores_{r}.png" for r in cg.metrics.RULES]
    assert names == sorted(expected)
    for p in written:
        with Image.open(p) as im:
            assert im.size[0] > 300 and im.size[1] > 200


def test_an_empty_sea_is_drawn_without_warnings(tmp_path):
    d = cg.scenarios.thesis("head_on").data
    d["targets"] = []
    eps = [cg.evaluate(d, p) for p in ("los", "vo:improved")]
    assert eps[0].colregs["pairs"] == []
    plots.episode_figure(eps[0], tmp_path / "e.png")  # pytest turns warnings into errors
    plots.compare_figure(eps, tmp_path / "c.png")
    assert (tmp_path / "e.png").stat().st_size > 10_000


def test_targets_are_drawn_from_the_longest_episode():
    # Path following collides early: the targets' whole tracks come from the episode that ran longest.
    eps = [cg.evaluate("thesis:head_on", p) for p in ("los", "vo:improved")]
    assert len(eps[0]) < len(eps[1])
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    plots.plot_encounter(ax, eps)
    target_lines = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]
    assert len(target_lines[0].get_xdata()) == len(eps[1])
    plt.close(fig)


def test_the_estimates_are_drawn_beside_the_truth(crossing):
    import matplotlib.pyplot as plt

    d = cg.scenarios.imazu(12).data
    d["sensors"] = "ais+radar"
    sensed = cg.evaluate(cg.Scenario(d), "sbg:improved")
    fig = plots.episode_figure(sensed)
    lines = {line.get_label(): line for line in fig.axes[0].get_lines()}
    for k in range(sensed.targets.shape[0]):
        est = lines[f"T{k + 1} estimate"]
        assert np.array_equal(est.get_ydata(), sensed.target_estimates[:, k, 0], equal_nan=True)
    plt.close(fig)
    fig = plots.episode_figure(crossing)
    assert not any(line.get_label().endswith("estimate") for line in fig.axes[0].get_lines())
    plt.close(fig)
