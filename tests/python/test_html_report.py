"""``colregs-gym benchmark --html``: one self-contained page, and its playback in a real headless
browser (Chromium and its driver from Debian's packages, driven by Selenium; scripts/test.sh installs
them where apt-get is available)."""

import io
import json
import re
import shutil

import numpy as np
import pytest
from PIL import Image

import colregs_gym as cg
from colregs_gym.tools import report_html
from colregs_gym.tools.cli import main


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    argv = ["benchmark", "--suites", "thesis", "--methods", "los,vo:improved", "--out", str(out), "--no-progress", "--html"]
    assert main(argv) == 0
    return out / "report.html"


def _data(path):
    text = path.read_text(encoding="utf-8")
    m = re.search(r'<script id="data" type="application/json">(.*?)</script>', text, re.S)
    return text, json.loads(m.group(1))


def test_report_is_self_contained(report):
    text, data = _data(report)
    # No server, no network: nothing is fetched (no external src or href).
    assert not re.search(r'(src|href)\s*=\s*["\']?(https?:)?//', text)
    assert "<link" not in text
    # Every figure inline, and the tables of summary.md.
    assert text.count('src="data:image/png;base64,') == len(list(report.parent.glob("*.png")))
    assert "<table>" in text and "vo:improved" in text
    # One playback per episode: 5 thesis situations x 2 methods.
    eps = data["episodes"]
    assert len(eps) == 10
    assert {(e["suite"], e["method"]) for e in eps} == {("thesis", "los"), ("thesis", "vo:improved")}
    assert report.stat().st_size < 3_000_000


def test_playback_data_is_the_record_and_the_report():
    ep = cg.evaluate("imazu:12", "vo:improved")
    d = report_html.episode_data(ep, "imazu", coarse=5.0)
    # Integer steps of 0.01 s and 0.1 m.
    t = np.cumsum(d["t"]) * 0.01
    north = np.cumsum(d["own"]["n"]) * 0.1
    assert t[0] == 0 and t[-1] == pytest.approx(ep.t[-1])
    # Coarse away from the CPAs, every 0.5 s near them.
    gaps = np.diff(t)
    assert gaps.max() == pytest.approx(5.0, abs=0.11)
    t_cpa = ep.colregs["pairs"][0]["t_cpa_s"]
    near = (t[:-1] > t_cpa - 15) & (t[:-1] < t_cpa + 15)
    assert gaps[near].max() == pytest.approx(report_html.FINE_S, abs=0.11)
    # The kept samples are the record's.
    i = np.searchsorted(ep.t, t[10] - 1e-6)
    assert north[10] == pytest.approx(ep.own[i, 0], abs=0.051)
    assert len(d["targets"]) == ep.targets.shape[0] == 2
    assert [p["situation"] for p in d["pairs"]] == [p["situation"] for p in ep.colregs["pairs"]]
    assert [p["t_maneuver"] for p in d["pairs"]] == [round(p["t_maneuver_s"], 2) for p in ep.colregs["pairs"]]


def test_bad_html_output_fails_before_the_benchmark_runs(tmp_path, capsys, monkeypatch):
    from colregs_gym.tools import benchmark

    def boom(*a, **k):
        raise AssertionError("the benchmark ran before its output folder was checked")

    monkeypatch.setattr(benchmark, "run_benchmark", boom)
    blocker = tmp_path / "file"
    blocker.write_text("")
    argv = ["benchmark", "--suites", "thesis", "--methods", "los", "--out", str(blocker / "sub"), "--no-progress", "--html"]
    assert main(argv) == 2
    assert "is not a directory" in capsys.readouterr().err


def _browser():
    chromium = next((shutil.which(b) for b in ("chromium", "chromium-browser", "google-chrome") if shutil.which(b)), None)
    driver = shutil.which("chromedriver")
    webdriver = pytest.importorskip("selenium.webdriver")
    if chromium is None or driver is None:
        pytest.skip("no headless browser: install Debian's chromium and chromium-driver (scripts/test.sh does with apt-get)")
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = chromium
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1400"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(driver), options=opts)


def test_playback_in_a_headless_browser(report):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    _, data = _data(report)
    k = next(i for i, e in enumerate(data["episodes"]) if e["scenario"] == "thesis/crossing_right" and e["method"] == "vo:improved")
    d = _browser()
    try:
        d.get(report.as_uri() + f"#ep={k}&t=0&view=route")
        WebDriverWait(d, 10).until(lambda _: d.execute_script("return document.body.dataset.ready") == "1")
        canvas = d.find_element(By.ID, "canvas")
        d.execute_script("arguments[0].scrollIntoView()", canvas)
        before = canvas.screenshot_as_png
        own0 = d.execute_script("return window.colregsPlayer.screenPos(0)")
        # Scrub: the slider, as a person drags it.
        slider = d.find_element(By.ID, "time")
        d.execute_script("arguments[0].value = 60; arguments[0].dispatchEvent(new Event('input'))", slider)
        assert d.execute_script("return window.colregsPlayer.state()") == {"ep": k, "t": 60}
        assert d.find_element(By.ID, "tlabel").text == "t = 60.0 s"
        after = canvas.screenshot_as_png
        own1 = d.execute_script("return window.colregsPlayer.screenPos(0)")
        assert after != before
        # The own ship moved about 60 s x 5 m/s on the screen (whole-route view).
        assert np.hypot(own1[0] - own0[0], own1[1] - own0[1]) > 20
        a = np.asarray(Image.open(io.BytesIO(before)).convert("RGB"), dtype=int)
        b = np.asarray(Image.open(io.BytesIO(after)).convert("RGB"), dtype=int)
        assert a.shape == b.shape and (np.abs(a - b).sum(axis=2) > 0).sum() > 200
        # Hover the own ship: its state and role.
        r = canvas.rect
        ActionChains(d).move_to_element_with_offset(
            canvas, int(own1[0] - r["width"] / 2), int(own1[1] - r["height"] / 2)
        ).perform()
        # Waits for what it needs (at most 5 s), not for a fixed time: the page answers when it answers.
        tip = d.find_element(By.ID, "tip")
        WebDriverWait(d, 5).until(lambda _: tip.is_displayed())
        assert "own ship (vo:improved)" in tip.text and "heading" in tip.text
        # The other method's own ship on the same scenario (the canvas's own pixels, not the tooltip).
        pixels = "return arguments[0].toDataURL()"
        alone = d.execute_script(pixels, canvas)
        d.find_element(By.ID, "others").click()
        assert d.execute_script(pixels, canvas) != alone
        # The URL's hash selects an episode and a time.
        d.execute_script(f"location.hash = 'ep={k}&t=30'")
        WebDriverWait(d, 5).until(lambda _: d.execute_script("return window.colregsPlayer.state()") == {"ep": k, "t": 30})
        errors = [e for e in d.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
        assert errors == []
    finally:
        d.quit()
