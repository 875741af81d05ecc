"""The command line's pictures: simulate --plot/--video, compare --plot; bad arguments fail before
any simulation runs."""

import json

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym.tools.cli import main

pytest.importorskip("matplotlib")
from PIL import Image  # noqa: E402  (a matplotlib dependency)


@pytest.fixture
def no_simulation(monkeypatch):
    """Fails the test if an episode is run."""
    import colregs_gym.evaluation as evaluation
    import colregs_gym.tools.video as video

    def boom(*a, **k):
        raise AssertionError("an episode ran before the arguments were checked")

    monkeypatch.setattr(evaluation, "evaluate", boom)
    monkeypatch.setattr(video, "frames", boom)


@pytest.mark.parametrize("ext", [".png", ".svg", ".pdf"])
def test_simulate_plot(tmp_path, capsys, ext):
    out = tmp_path / f"head_on{ext}"
    assert main(["simulate", "thesis:head_on", "--policy", "sbg:thesis", "--plot", str(out)]) == 0
    assert out.stat().st_size > 20_000
    assert f"wrote {out}" in capsys.readouterr().out


def test_simulate_plot_and_json_are_the_same_episode(tmp_path):
    js, png = tmp_path / "ep.json", tmp_path / "ep.png"
    assert main(["simulate", "imazu:2", "--policy", "vo:improved", "--out", str(js), "--plot", str(png)]) == 0
    d = json.loads(js.read_text())
    assert d["colregs"] == cg.evaluate("imazu:2", "vo:improved").colregs
    with Image.open(png) as im:
        assert im.format == "PNG" and im.size == (1000, 1050)


def test_simulate_gif_has_one_frame_per_tenth_of_played_second(tmp_path, capsys):
    out = tmp_path / "head_on.gif"
    assert main(["simulate", "thesis:head_on", "--policy", "vo:improved", "--video", str(out), "--speed", "8"]) == 0
    t_end = float(cg.evaluate("thesis:head_on", "vo:improved").t[-1])
    with Image.open(out) as im:
        assert im.size == (480, 480)
        # 10 frames per second of video, 8 simulated seconds per video second, and the first frame at t = 0.
        assert abs(im.n_frames - (t_end / 8 * 10 + 1)) <= 1
        assert im.info["duration"] == 100
        im.seek(0)
        first = im.convert("RGB").tobytes()
        im.seek(im.n_frames - 1)
        assert im.convert("RGB").tobytes() != first
    assert "frames" in capsys.readouterr().out


def test_simulate_video_real_time_by_default(tmp_path):
    from colregs_gym.tools import video

    it, fps = video.frames(cg.scenarios.resolve("thesis:head_on"), "los", size=64)
    n = sum(1 for _ in it)
    t_end = float(cg.evaluate("thesis:head_on", "los").t[-1])
    assert fps == 10
    assert abs(n / fps - t_end) <= 0.2  # the video lasts as long as the episode


def test_simulate_mp4(tmp_path):
    ffmpeg = pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "head_on.mp4"
    assert main(["simulate", "thesis:head_on", "--policy", "los", "--video", str(out), "--speed", "4"]) == 0
    frames, secs = ffmpeg.count_frames_and_secs(str(out))
    t_end = float(cg.evaluate("thesis:head_on", "los").t[-1])
    assert abs(frames - (t_end / 4 * 10 + 1)) <= 1
    assert abs(secs - t_end / 4) <= 0.3


def test_compare_plot_and_table(tmp_path, capsys):
    out = tmp_path / "cmp.png"
    assert main(["compare", "imazu:5", "--policies", "los,vo:improved,sbg:improved", "--plot", str(out)]) == 0
    text = capsys.readouterr().out
    for p in ("los", "vo:improved", "sbg:improved"):
        assert p in text
    assert "overall" in text and "S8" in text
    with Image.open(out) as im:
        assert im.size == (1100, 950)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["simulate", "imazu:1", "--policy", "nope", "--plot", "x.png"], ["unknown policy", "nope"]),
        (["simulate", "imazu:1", "--policy", "missing.zip"], ["missing.zip", "no such model file"]),
        (["simulate", "imazu:1", "--plot", "fig.jpg"], ["--plot", ".png"]),
        (["simulate", "imazu:1", "--plot", "/no/such/dir/fig.png"], ["/no/such/dir"]),
        (["simulate", "imazu:1", "--video", "clip.avi"], ["--video", ".gif"]),
        (["simulate", "imazu:1", "--video", "/no/such/dir/clip.gif"], ["/no/such/dir"]),
        (["simulate", "imazu:1", "--video", "clip.gif", "--speed", "0"], ["--speed"]),
        (["simulate", "imazu:99", "--plot", "x.png"], ["case", "99"]),
        (["compare", "imazu:1", "--policies", "los,nope", "--plot", "x.png"], ["unknown policy", "nope"]),
        (["compare", "imazu:1", "--policies", ",", "--plot", "x.png"], ["--policies"]),
        (["compare", "imazu:1", "--policies", "los", "--plot", "x.bmp"], ["--plot"]),
    ],
)
def test_bad_arguments_fail_before_any_simulation(tmp_path, monkeypatch, capsys, no_simulation, argv, words):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("colregs-gym: error:")
    for w in words:
        assert w in err, (w, err)
    assert list(tmp_path.iterdir()) == []


def test_a_directory_is_not_a_plot_file(tmp_path, capsys, no_simulation):
    d = tmp_path / "fig.png"
    d.mkdir()
    assert main(["simulate", "imazu:1", "--plot", str(d)]) == 2
    assert "is a directory" in capsys.readouterr().err


@pytest.mark.filterwarnings("ignore:.*no observation statistics:UserWarning")  # an untrained bare model
def test_a_saved_model_in_compare_plot_and_video(tmp_path, capsys):
    sb3 = pytest.importorskip("stable_baselines3")
    from colregs_gym.agents.models import save_model

    # An untrained model in the safe format (raw observations, the env's defaults).
    model = sb3.PPO("MlpPolicy", cg.ColregsEnv(), n_steps=16, batch_size=16, device="cpu", seed=0)
    path = tmp_path / "tiny.json"
    save_model(path, model, None, {})
    png, gif = tmp_path / "cmp.png", tmp_path / "model.gif"
    assert main(["compare", "thesis:head_on", "--policies", f"los,{path}", "--plot", str(png)]) == 0
    assert "model:tiny" in capsys.readouterr().out
    assert png.stat().st_size > 20_000
    assert main(["simulate", "thesis:head_on", "--policy", str(path), "--plot", str(png), "--video", str(gif), "--speed", "20"]) == 0
    t_end = float(cg.evaluate("thesis:head_on", str(path)).t[-1])
    with Image.open(gif) as im:
        # A frame every 20 / 10 = 2 s of simulated time (the model acts every 0.5 s).
        assert abs(im.n_frames - (t_end / 2 + 1)) <= 1


def test_gif_frames_keep_the_renderers_colours(tmp_path):
    """The GIF's one palette holds the renderer's colours, also of a target that enters the view late."""
    from colregs_gym.tools import video

    it, fps = video.frames(cg.scenarios.resolve("imazu:12"), "los", speed=30, size=160)
    frames = list(it)
    path = str(tmp_path / "c.gif")
    assert video.write_video(path, iter(frames), fps) == len(frames)
    with Image.open(path) as im:
        assert im.n_frames == len(frames)
        for k in (len(frames) // 2, len(frames) - 1):
            im.seek(k)
            got = np.asarray(im.convert("RGB"), dtype=int)
            assert np.abs(got - frames[k].astype(int)).mean() < 2.0, k


def test_missing_optional_packages_are_named_before_anything_runs(monkeypatch, tmp_path, capsys, no_simulation):
    import importlib.util
    import sys

    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # import fails
    assert main(["simulate", "imazu:1", "--video", str(tmp_path / "a.mp4")]) == 2
    assert "pip install 'colregs-gym[video]'" in capsys.readouterr().err
    find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "matplotlib" else find_spec(name, *a))
    assert main(["simulate", "imazu:1", "--plot", str(tmp_path / "a.png")]) == 2
    assert "pip install 'colregs-gym[plot]'" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
