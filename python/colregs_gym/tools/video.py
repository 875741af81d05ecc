"""Videos of an episode from the Rust renderer's frames (``colregs-gym simulate ... --video FILE``).

The episode runs through the Gymnasium env (the core's one runner; a baseline acts with its exact
set-point every simulation step, as :func:`colregs_gym.evaluate` with ``engine="env"`` runs it, so the
episode is the one :func:`colregs_gym.simulate` records), and the env's ``rgb_array`` frame is taken at
a fixed period of simulated time: the view follows the own ship, and the renderer draws the time, the
scale bar, the tracks so far and each target's label with its situation or role. A GIF is written with
Pillow (a matplotlib dependency) frame by frame, an MP4 with imageio-ffmpeg (``pip install
'colregs-gym[video]'``), streamed to the encoder: neither holds the video in memory.
"""

from __future__ import annotations

import importlib
import math
import os
from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

from .. import _core
from ..env import ColregsEnv
from ..policies import Actor, resolve_policy
from ..scenarios import Scenario

__all__ = ["FORMATS", "check_video_path", "frames", "write_video", "record_video"]

#: Video formats by file extension.
FORMATS = (".gif", ".mp4")
#: Default frames per second of the video (a GIF's frame time is a multiple of 10 ms).
DEFAULT_FPS = 10.0


def _ffmpeg() -> Any:
    """The imageio-ffmpeg module (it bundles an ffmpeg binary), or a clear error."""
    try:
        return importlib.import_module("imageio_ffmpeg")
    except ImportError:
        raise _core.invalid_value(
            "--video", "an .mp4 file", "an .mp4 needs imageio-ffmpeg: pip install 'colregs-gym[video]' (or write a .gif)"
        ) from None


def check_video_path(path: str) -> str:
    """The video's format (``.gif`` or ``.mp4``) after checking the extension and, for MP4, that the
    encoder is installed; raises a :class:`colregs_gym.ColregsError` otherwise."""
    ext = os.path.splitext(path)[1].lower()
    if ext not in FORMATS:
        raise _core.invalid_value("--video", repr(path), "a file name ending in " + " or ".join(FORMATS))
    if ext == ".mp4":
        _ffmpeg()
    return ext


def _env_and_policy(scenario: Scenario, policy: Any, render_config: Mapping[str, Any]) -> tuple[ColregsEnv, Actor]:
    """The env on ``scenario`` and ``act(obs, env)`` for any policy :func:`colregs_gym.evaluate` takes."""
    r = resolve_policy(policy)
    cfg = dict(r.env_config)
    cfg["source"] = {"type": "fixed", "scenario": scenario.data}
    for key in ("record_tracks", "record_every"):
        cfg.pop(key, None)
    env = ColregsEnv(render_mode="rgb_array", render_config=dict(render_config), **cfg)
    return env, r.start_episode()


def frames(scenario: Scenario, policy: Any, *, speed: float = 1.0, fps: float = DEFAULT_FPS, size: int = 480,
           half_width_m: float = 250.0) -> tuple[Iterator[np.ndarray], float]:
    """``(frames, fps)``: the renderer's ``(size, size, 3)`` frames of the episode, one every
    ``speed / fps`` seconds of simulated time (or every env step when that is longer), and the frame
    rate that plays them back at ``speed`` times real time."""
    if not (isinstance(speed, (int, float)) and math.isfinite(speed) and speed > 0):
        raise _core.invalid_value("speed", repr(speed), "a number > 0 (1: real time)")
    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and 1 <= fps <= 60):
        raise _core.invalid_value("fps", repr(fps), "1 to 60 frames per second")
    render_config = {"width": size, "height": size, "view": {"type": "follow", "half_width_m": half_width_m}}
    env, act = _env_and_policy(scenario, policy, render_config)
    step_s = float(env.config["decision_steps"]) * float(scenario.data["dt_s"])
    period = max(speed / fps, step_s)
    out_fps = speed / period

    def gen() -> Iterator[np.ndarray]:
        obs, _ = env.reset(seed=0)
        frame = env.render()
        assert frame is not None  # render_mode="rgb_array"
        yield frame
        t, next_t = 0.0, period
        done = False
        while not done:
            obs, _, terminated, truncated, _ = env.step(act(obs, env))
            t += step_s
            done = terminated or truncated
            if t >= next_t - 1e-9 or done:
                while next_t <= t + 1e-9:
                    next_t += period
                frame = env.render()
                assert frame is not None
                yield frame
        env.close()

    return gen(), out_fps


def write_video(path: str, frames: Iterator[np.ndarray], fps: float) -> int:
    """Writes ``frames`` to ``path`` (GIF or MP4 by its extension) at ``fps``; returns the frame count."""
    ext = check_video_path(path)
    if ext == ".mp4":
        return _write_mp4(path, frames, fps)
    return _write_gif(path, frames, fps)


def _write_mp4(path: str, frames: Iterator[np.ndarray], fps: float) -> int:
    ffmpeg = _ffmpeg()
    writer = None
    n = 0
    try:
        for f in frames:
            if writer is None:
                h, w = f.shape[:2]
                writer = ffmpeg.write_frames(path, (w, h), fps=fps, codec="libx264", pix_fmt_out="yuv420p",
                                             macro_block_size=1, quality=7, ffmpeg_log_level="error")
                writer.send(None)  # start the encoder
            writer.send(np.ascontiguousarray(f).tobytes())
            n += 1
    finally:
        if writer is not None:
            writer.close()
    return n


def _gif_palette(first: Any) -> Any:
    """A 256-colour palette image for every frame: the renderer's colours (its default palette, with
    a frame's anti-aliased blends of each over the sea), then the first frame's own most common ones
    (so that a target that enters the view later keeps its colour)."""
    from PIL import Image

    pal = _core.validate_render_config({})["palette"]
    sea = np.array(pal["sea"], dtype=float)
    inks = [pal["own"], pal["path"], pal["extra_waypoint"], pal["text"], *pal["targets"]]
    colours = [tuple(int(v) for v in sea)]
    for ink in inks:
        for a in (0.25, 0.5, 0.75, 1.0):
            colours.append(tuple(int(round(v)) for v in sea + a * (np.array(ink, dtype=float) - sea)))
    colours = list(dict.fromkeys(colours))
    rest = first.quantize(colors=256 - len(colours), method=Image.Quantize.MEDIANCUT).getpalette() or []
    flat = [v for c in colours for v in c] + rest[: 3 * (256 - len(colours))]
    flat += [0] * (768 - len(flat))
    out = Image.new("P", (1, 1))
    out.putpalette(flat)
    return out


def _write_gif(path: str, frames: Iterator[np.ndarray], fps: float) -> int:
    """Writes the frames as a looping GIF one by one (never all in memory), every frame in the first
    frame's palette (so that the colours do not flicker)."""
    from PIL import GifImagePlugin, Image

    duration_ms = max(20, round(1000 / fps / 10) * 10)  # a GIF's frame time is in 10 ms steps
    pal: Image.Image | None = None
    n = 0
    with open(path, "wb") as fp:
        for f in frames:
            im = Image.fromarray(np.ascontiguousarray(f, dtype=np.uint8))
            if pal is None:
                pal = _gif_palette(im)
            q = im.quantize(palette=pal, dither=Image.Dither.NONE)
            if n == 0:
                header, _ = GifImagePlugin.getheader(q, info={"loop": 0, "duration": duration_ms})
                fp.writelines(header)
            fp.writelines(GifImagePlugin.getdata(q, duration=duration_ms))
            n += 1
        if n == 0:
            raise _core.invalid_value("frames", "none", "at least one frame")
        fp.write(b";")  # trailer
    return n


def record_video(scenario: Scenario, policy: Any, path: str, *, speed: float = 1.0, fps: float = DEFAULT_FPS,
                 size: int = 480, half_width_m: float = 250.0) -> dict[str, Any]:
    """Runs ``policy`` on ``scenario`` and writes its video to ``path``; returns ``{"path", "frames",
    "fps", "seconds"}`` (the video's length)."""
    check_video_path(path)
    it, out_fps = frames(scenario, policy, speed=speed, fps=fps, size=size, half_width_m=half_width_m)
    try:
        n = write_video(path, it, out_fps)
    except OSError as e:
        raise _core.io_error(path, str(e)) from None
    return {"path": path, "frames": n, "fps": out_fps, "seconds": n / out_fps}
