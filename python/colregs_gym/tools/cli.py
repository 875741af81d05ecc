"""The ``colregs-gym`` command line."""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
import threading
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import _core, scenarios
from ..policies import check_policy_name, resolve_policy
from ..sim import Policy

__all__ = ["main"]


def _cmd_simulate(args: argparse.Namespace) -> int:
    # Every argument is checked before the episode runs.
    sc = scenarios.resolve(args.scenario, args.seed)
    check_policy_name(args.policy)
    if args.plot:
        _check_output(args.plot, _PLOT_FORMATS, "--plot")
        _need_matplotlib()
    if args.video:
        from . import video

        _check_output(args.video, video.FORMATS, "--video")
        video.check_video_path(args.video)
        if not args.speed > 0:
            raise _core.invalid_value("--speed", str(args.speed), "a number > 0 (1: real time)")
    from ..evaluation import evaluate

    policy = resolve_policy(args.policy, trusted=args.trust_model)  # a saved model loaded once, for the video too
    ep = evaluate(sc, policy)
    print(ep.summary())
    if ep.colregs is not None:
        print(json.dumps(ep.colregs, indent=1) if args.verbose else f"COLREGs overall score: {ep.colregs['overall']:.3f}")
    if args.out:
        ep.save(args.out)
        print(f"wrote {args.out}")
    if args.plot:
        from . import plots

        plots.episode_figure(ep, args.plot, circles=not args.no_circles)
        print(f"wrote {args.plot}")
    if args.video:
        v = video.record_video(sc, policy, args.video, speed=args.speed)
        print(f"wrote {args.video} ({v['frames']} frames, {v['seconds']:.1f} s at {v['fps']:g} fps)")
    return 0


#: Figure formats of ``--plot`` (by extension).
_PLOT_FORMATS = (".png", ".svg", ".pdf")


def _check_output(path: str, formats: Sequence[str], flag: str) -> None:
    """An output file with one of ``formats``' extensions, in a folder that exists and is writable."""
    ext = os.path.splitext(path)[1].lower()
    if ext not in formats:
        raise _core.invalid_value(flag, repr(path), "a file name ending in " + ", ".join(formats))
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise _core.io_error(path, "is a directory")
    if not os.path.isdir(folder):
        raise _core.io_error(path, f"no such directory {folder}")
    if not os.access(folder, os.W_OK):
        raise _core.io_error(path, f"directory {folder} is not writable")


def _check_out_dir(path: str) -> None:
    """An output folder that exists, or can be made: its nearest existing ancestor is a writable folder."""
    probe = os.path.abspath(path)
    while not os.path.exists(probe):
        probe = os.path.dirname(probe)
    if not os.path.isdir(probe):
        raise _core.io_error(path, f"{probe} is not a directory")
    if not os.access(probe, os.W_OK):
        raise _core.io_error(path, f"directory {probe} is not writable")


def _need_matplotlib() -> None:
    import importlib.util

    if importlib.util.find_spec("matplotlib") is None:
        raise _core.invalid_value("--plot", "without matplotlib", "pip install 'colregs-gym[plot]' to draw figures")


def _cmd_compare(args: argparse.Namespace) -> int:
    sc = scenarios.resolve(args.scenario, args.seed)
    policies = [p.strip() for p in args.policies.split(",") if p.strip()]
    if not policies:
        raise _core.invalid_value("--policies", repr(args.policies), "one or more comma-separated policies")
    for p in policies:
        check_policy_name(p)
    if args.plot:
        _check_output(args.plot, _PLOT_FORMATS, "--plot")
        _need_matplotlib()
    from ..evaluation import evaluate
    from ..metrics import RULES, episode_metrics

    eps = [evaluate(sc, p, trusted=args.trust_model) for p in policies]
    head = ["policy", "outcome", "d_min [m]", "overall", *RULES]
    rows = []
    for ep in eps:
        m = episode_metrics(ep)
        rows.append([ep.policy, ep.outcome] + [f"{m[k]:.3g}" if math.isfinite(m[k]) else "—"
                                               for k in ("min_range_m", "overall", *RULES)])
    widths = [max(len(r[i]) for r in [head, *rows]) for i in range(len(head))]
    for r in [head, *rows]:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip())
    if args.plot:
        from . import plots

        plots.compare_figure(eps, args.plot)
        print(f"wrote {args.plot}")
    return 0


def _cmd_scenario(args: argparse.Namespace) -> int:
    sc = scenarios.resolve(args.spec, args.seed)
    text = sc.to_json(indent=1)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as f:
            f.write(text)
        print(f"wrote {args.out}")
    else:
        print(text)
    return 0


def _random_config(text: str | None) -> dict | None:
    """``--random-config``: a JSON object of random generator settings, or None."""
    return _json_object("--random-config", text)


def _json_object(flag: str, text: str | None) -> dict | None:
    """A flag's JSON object, or None."""
    if text is None:
        return None
    try:
        cfg = json.loads(text)
    except json.JSONDecodeError as e:
        raise _core.invalid_value(flag, repr(text), f"a JSON object; {e}") from None
    if not isinstance(cfg, dict):
        raise _core.invalid_value(flag, repr(text), "a JSON object")
    return cfg


RANDOM_CONFIG_HELP = (
    "random suite: JSON object over the generator's defaults, e.g. "
    '\'{"min_targets": 3, "max_targets": 3, "duration_s": 120}\' (keys: min_targets, max_targets, situations, '
    "own_speed_mps, tcpa_s, dcpa_m, waypoint_share, min_start_range_m, duration_s, current_speed_mps, current_variation, wind_speed_mps, los, controller)"
)


def _model_label(path: str) -> str:
    """A short name for a model file: its stem, with its folder when the stem is generic
    (``training/models/ppo-encounter-v2/best_model.json`` -> ``ppo-encounter-v2/best_model``)."""
    stem = os.path.splitext(os.path.basename(path))[0]
    folder = os.path.basename(os.path.dirname(os.path.abspath(path)))
    return f"{folder}/{stem}" if stem in ("best_model", "final_model", "model", "ensemble") and folder else stem


def _cmd_benchmark(args: argparse.Namespace) -> int:
    from . import benchmark

    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    suites = [s.strip() for s in args.suites.split(",") if s.strip()]
    for s in suites:  # a built-in suite, or the user's own scenario files (all validated now)
        if s not in benchmark.SUITES:
            benchmark.suite_scenarios(s)
    known = set(_core.policy_names())
    for m in methods:
        if m not in known:
            raise _core.unknown_name("policy", m, ", ".join(sorted(known)))
    variants = {}
    for label, policy, params in args.variant:
        if policy not in known:
            raise _core.unknown_name("--variant policy", policy, ", ".join(sorted(known)))
        try:
            kw = json.loads(params)
        except json.JSONDecodeError as e:
            raise _core.invalid_value(f"--variant {label} PARAMS", repr(params), f"a JSON object ({e.msg})") from None
        if not isinstance(kw, dict):
            raise _core.invalid_value(f"--variant {label} PARAMS", repr(params), "a JSON object")
        if label in variants:
            raise _core.invalid_value("--variant LABEL", repr(label), "a label given once")
        variants[label] = Policy(policy)
        variants[label].params = kw  # any key, "name" too, is checked by the core with the others
    # The output folder is checked before any episode runs (a path below a file, an unwritable folder).
    _check_out_dir(args.out)
    runner, model_name = None, "model"
    if args.model:
        from ..evaluation import model_runner

        shield = None
        if args.shield:
            shield = {"fallback": args.shield, "dcpa_m": args.shield_dcpa, "tcpa_s": args.shield_tcpa}
        runner = model_runner(args.model, deterministic=True, shield=shield, trusted=args.trust_model)
        model_name = args.model_name or _model_label(args.model)
        if args.shield:
            model_name += f"+shield:{args.shield}"
    elif args.shield:
        raise _core.invalid_value("--shield", args.shield, "a shield for a model: give --model MODEL.zip too")
    result = benchmark.run_benchmark(
        suites, methods, n_random=args.n_random, seed=args.seed, threads=args.threads,
        model_runner=runner, model_name=model_name, progress=not args.no_progress,
        random_config=_random_config(args.random_config), backend=args.backend, address=args.address,
        variants=variants,
    )
    summary = benchmark.summarise(result["rows"])
    for suite in suites:
        print(f"\n== {suite} ==")
        print(benchmark.format_table(summary, suite))
    written = benchmark.write_outputs(result, args.out, plots=not args.no_plots)
    if args.html:
        from . import report_html

        written.append(report_html.write_report(result, os.path.join(args.out, "report.html"), figures=written))
    shares = getattr(getattr(runner, "policy", None), "shares", None)
    if shares:  # the local backend's shielded model: how often the fallback took over
        print(f"\nshield: {args.shield} took {100 * float(np.mean(shares)):.1f} % of the decision steps "
              f"(mean over {len(shares)} episodes; the largest share in one episode {100 * max(shares):.1f} %)")
    print(f"\nwrote {', '.join(written)}")
    on = " on Ray" if args.backend == "ray" else ""
    print(f"ran {sum(len(e) for e in result['episodes'].values())} episodes in {result['seconds']:.2f} s{on} "
          f"({result['episodes_per_s']:.1f} episodes/s)")
    return 0


def _cmd_generate(args: argparse.Namespace) -> int:
    from . import datasets

    fmt = datasets.output_format(args.out, args.format)
    if fmt == "minari" and not args.dataset_id:
        raise _core.invalid_value("--dataset-id", "missing", "a Minari dataset id such as colregs/encounter-vo-v0")
    if fmt != "minari" and args.dataset_id:
        raise _core.invalid_value("--dataset-id", repr(args.dataset_id), "only with --format minari")
    if fmt == "minari":
        from . import minari as minari_export

        partial = minari_export.partial_path(args.dataset_id)
    else:
        partial = datasets.partial_path(args.out, fmt)
    try:
        r = datasets.generate(
            args.n, args.out, policy=args.policy, suite=args.suite, seed=args.seed,
            sample_dt=args.sample_dt, threads=args.threads, progress=not args.no_progress,
            random_config=_random_config(args.random_config), resume=args.resume, format=fmt,
            backend=args.backend, address=args.address, shard_size=args.shard_size, dataset_id=args.dataset_id,
            actions=args.actions,
            trusted=args.trust_model,
        )
    except (KeyboardInterrupt, _Terminated) as e:
        code = 143 if isinstance(e, _Terminated) else 130
        print(f"colregs-gym: interrupted: the complete records are in {partial} "
              "(run the same command with --resume to continue)", file=sys.stderr)
        return code
    kept = f", {r['resumed']} of them kept from {partial}" if r["resumed"] else ""
    on = f" on Ray ({r['workers']} workers)" if r.get("workers") else ""
    print(f"wrote {r['episodes']} episodes to {r['path']}{kept} in {r['seconds']:.2f} s{on} "
          f"({r['episodes_per_s']:.1f} episodes/s)")
    return 0


def _cmd_stress(args: argparse.Namespace) -> int:
    from . import stress

    # Every argument is checked before any episode runs.
    if (args.policy is None) == (args.model is None):
        raise _core.invalid_value("--policy/--model", f"{args.policy!r}/{args.model!r}",
                                  "one of them: a baseline name (--policy vo:thesis) or a saved model (--model M.zip)")
    policy = args.policy if args.model is None else args.model
    check_policy_name(policy)
    params = _json_object("--suite-params", args.suite_params)
    _check_out_dir(args.out)
    result = stress.stress(policy, args.budget, args.seed, args.objective, suite_params=params,
                           threshold=args.threshold, compare=not args.no_compare, backend=args.backend,
                           address=args.address, threads=args.threads, progress=not args.no_progress,
                           strategy=args.strategy)
    print(stress.format_summary(result))
    written = stress.write_outputs(result, args.out)
    print(f"\nwrote {', '.join(written)}")
    print(f"ran {sum(r['episodes'] for r in result['runs'].values())} episodes in {result['seconds']:.2f} s")
    return 0


def _cmd_convert_model(args: argparse.Namespace) -> int:
    from ..agents.models import convert_model

    out = convert_model(args.model, args.out, trusted=args.trust_model)
    print(f"wrote {out} and its .safetensors (loads without --trust-model: it cannot run code)")
    return 0


def _trust_flag(p: argparse.ArgumentParser, required: bool = False) -> None:
    help = ("load an SB3 model zip and its pickled statistics: unpickling runs any code in them, so give this only "
            "for files you trust (docs/security.md)")
    p.add_argument("--trust-model", action="store_true", help=help + (" (required: the zip is loaded)" if required else ""))


class _Terminated(Exception):
    """SIGTERM, raised in the main thread so that a run ends as on Ctrl-C (exit code 143)."""


def _on_sigterm(signum: int, frame: Any) -> None:
    raise _Terminated()


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="colregs-gym", description="Ships meeting at sea under the COLREGs.")
    p.add_argument("--version", action="version", version=f"colregs-gym {_core.__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("simulate", help="run one scenario with a policy on the own ship")
    s.add_argument("scenario", help="a scenario JSON file, or a preset: thesis:NAME, imazu:N, random:SEED")
    s.add_argument("--policy", default="los", help="los, vo, sbg, vo:improved, sbg:improved, sbmpc, ... (default: los)")
    s.add_argument("--seed", type=int, default=0, help="seed for a bare `random` scenario")
    s.add_argument("--out", help="write the episode as JSON to this file")
    s.add_argument("-v", "--verbose", action="store_true", help="print the full COLREGs report")
    s.add_argument("--plot", metavar="FILE", help="draw the episode (tracks, CPAs, roles, range/heading/speed) "
                                                  "to FILE.png, .svg or .pdf")
    s.add_argument("--no-circles", action="store_true", help="--plot: leave out the pilot's safety circles")
    s.add_argument("--video", metavar="FILE", help="write the renderer's frames, following the own ship, to "
                                                   "FILE.gif or FILE.mp4 (mp4: pip install 'colregs-gym[video]')")
    s.add_argument("--speed", type=float, default=1.0, help="--video: times real time (default 1)")
    _trust_flag(s)
    s.set_defaults(func=_cmd_simulate)

    m = sub.add_parser("compare", help="run several policies on one scenario, with a figure and their scores")
    m.add_argument("scenario", help="a scenario JSON file, or a preset: thesis:NAME, imazu:N, random:SEED")
    m.add_argument("--policies", required=True,
                   help="comma-separated: baseline names (los, vo, sbg:improved, ...) and saved models NAME.json")
    m.add_argument("--seed", type=int, default=0, help="seed for a bare `random` scenario")
    m.add_argument("--plot", metavar="FILE", help="draw them in one figure, FILE.png, .svg or .pdf")
    _trust_flag(m)
    m.set_defaults(func=_cmd_compare)

    b = sub.add_parser("benchmark", help="evaluate the baselines (and a model) on the built-in suites")
    b.add_argument("--suites", default="thesis,imazu,random",
                   help="comma-separated: thesis, imazu, random, coastal (land: the coastal presets and "
                        "random encounters with islands), or your own scenarios: a directory of "
                        "scenario .json files, a glob pattern (quoted) or one file")
    b.add_argument("--methods", default="los,vo:thesis,vo:improved,sbg:thesis,sbg:improved,sbmpc",
                   help="comma-separated policies (default: los, both presets of vo and sbg, and sbmpc)")
    b.add_argument("--variant", nargs=3, action="append", default=[], metavar=("LABEL", "POLICY", "PARAMS"),
                   help="a baseline with parameter overrides, beside --methods under its own label (repeatable), "
                        "e.g. --variant sbmpc:share sbmpc:improved '{\"stand_on_speed_share\": 0.1667}'")
    b.add_argument("--random-config", help=RANDOM_CONFIG_HELP)
    b.add_argument("--model", help="a saved model (NAME.json; an SB3 MODEL.zip with --trust-model), or an ensemble "
                                   "(ENSEMBLE.json, colregs_gym.agents.models.EnsemblePolicy), to evaluate beside the baselines")
    b.add_argument("--model-name", help="the model's label in the tables (default: from its file name)")
    b.add_argument("--shield", metavar="BASELINE",
                   help="evaluate the model behind a safety shield: this baseline (e.g. sbmpc) takes over while "
                        "a collision is imminent (colregs_gym.agents.shield)")
    b.add_argument("--shield-dcpa", type=float, default=45.0,
                   help="the shield fires when a predicted CPA is closer than this [m] (default 45)")
    b.add_argument("--shield-tcpa", type=float, default=60.0,
                   help="... and at most this far ahead [s] (default 60)")
    b.add_argument("--n-random", type=int, default=100, help="number of random encounters (default 100)")
    b.add_argument("--seed", type=int, default=0, help="first seed of the random suite (default 0)")
    b.add_argument("--threads", type=int, default=0, help="worker threads (default: every core)")
    b.add_argument("--out", default="benchmark-results", help="output directory (default benchmark-results)")
    b.add_argument("--no-plots", action="store_true")
    b.add_argument("--html", action="store_true",
                   help="also write OUT/report.html: one self-contained page with the tables, the figures "
                        "and an interactive playback of every episode")
    b.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="local (default) or ray: the episodes as Ray tasks, the same results "
                        "(pip install 'colregs-gym[ray]')")
    b.add_argument("--address", help="--backend ray: an existing cluster, auto or HOST:PORT (default: start a "
                                     "local Ray instance)")
    b.add_argument("--no-progress", action="store_true")
    _trust_flag(b)
    b.set_defaults(func=_cmd_benchmark)

    g = sub.add_parser("generate", help="write a labelled encounter dataset (JSON Lines, Parquet or Minari)")
    g.add_argument("--n", type=int, required=True, help="number of episodes (> 0)")
    g.add_argument("--policy", default="vo:thesis", help="los, vo, sbg (with :thesis/:improved), sbmpc, or a saved model NAME.json")
    g.add_argument("--suite", default="random",
                   help="random, imazu or thesis (default random), or your own scenarios: a directory of "
                        "scenario .json files, a glob pattern (quoted) or one file (episode i uses file "
                        "i mod their number)")
    g.add_argument("--seed", type=int, default=0, help="random suite: episode i uses seed SEED+i")
    g.add_argument("--sample-dt", type=float, default=1.0, help="trajectory sample period [s] (default 1.0)")
    g.add_argument("--random-config", help=RANDOM_CONFIG_HELP)
    g.add_argument("--threads", type=int, default=0, help="worker threads (default: every core)")
    g.add_argument("--out", help="output: FILE.jsonl, FILE.jsonl.gz, FILE.parquet, or DIR/ (Parquet shards); "
                                 "none with --format minari")
    g.add_argument("--format", choices=("jsonl", "parquet", "minari"),
                   help="default: from --out's name; minari records (observation, action, reward, ...) "
                        "through the Gym env into MINARI_DATASETS_PATH")
    g.add_argument("--dataset-id", help="--format minari: the dataset id, e.g. colregs/encounter-vo-v0")
    g.add_argument("--actions", choices=("env", "setpoint"),
                   help="--format minari: how a baseline acts, env (default: in the env's own action space, "
                        "Box(-1, 1) every 0.5 s, what a learned policy acts in) or setpoint (its course and speed "
                        "set-point every 0.1 s)")
    g.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="local (default) or ray: shards of --shard-size episodes as Ray tasks, the same output "
                        "(pip install 'colregs-gym[ray]')")
    g.add_argument("--address", help="--backend ray: an existing cluster, auto or HOST:PORT (default: start a "
                                     "local Ray instance)")
    g.add_argument("--shard-size", type=int, default=256,
                   help="episodes per shard: a Parquet shard file, a Ray task (default 256)")
    g.add_argument("--resume", action="store_true",
                   help="continue an interrupted run from OUT.partial (same arguments; the result is "
                        "identical to an uninterrupted run)")
    g.add_argument("--no-progress", action="store_true")
    _trust_flag(g)
    g.set_defaults(func=_cmd_generate)

    t = sub.add_parser("stress", help="search the encounter space for where a policy fails (CMA-ES), and keep "
                                      "the failures as a suite (pip install 'colregs-gym[stress]')")
    t.add_argument("--policy", help="a baseline: los, vo, sbg (with :thesis/:improved), sbmpc, ...")
    t.add_argument("--model", help="or a saved model: MODEL.zip, or an ensemble ENSEMBLE.json")
    t.add_argument("--budget", type=int, required=True, help="episodes the search may run (> 0)")
    t.add_argument("--seed", type=int, default=0, help="the search's seed (default 0)")
    t.add_argument("--objective", default="collision",
                   help="collision (default; failure: hull contact), closest-approach (a pass inside R_col) "
                        "or colregs (an overall COLREGs score below --threshold)")
    t.add_argument("--threshold", type=float, default=0.5, help="--objective colregs: a failure scores below it (default 0.5)")
    t.add_argument("--strategy", default="cma-es",
                   help="cma-es (default: the most distinct failures) or near-miss (--objective collision: uniform "
                        "draws first, then a descent from each near miss; more clusters and situation kinds) or "
                        "shrink (cma-es that skips points near failures found and reruns each failure with fewer "
                        "targets; not with closest-approach) or co-move (shrink, and a multi-target failure's "
                        "neighbours also move every target at once; not with closest-approach) or descend "
                        "(--objective collision: co-move, and until the first failure a descent from each "
                        "generation's near miss; the fewest short runs)")
    t.add_argument("--suite-params", help="JSON object: the search space's settings, the random generator's "
                                          '(e.g. \'{"min_targets": 2, "situations": ["HO", "CR-GW"]}\') and '
                                          "speed_ratio (default [0.3, 1.6])")
    t.add_argument("--out", required=True, help="output directory: failures/, distinct/, index.csv, summary.md, ...")
    t.add_argument("--no-compare", action="store_true",
                   help="leave out the comparison with random sampling (the generator and uniform draws) at the same budget")
    t.add_argument("--threads", type=int, default=0, help="worker threads (default: every core)")
    t.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="local (default) or ray: each generation's episodes as Ray tasks, the same result")
    t.add_argument("--address", help="--backend ray: an existing cluster, auto or HOST:PORT")
    t.add_argument("--no-progress", action="store_true")
    t.set_defaults(func=_cmd_stress)
    v = sub.add_parser("convert-model", help="convert an SB3 model you trust (MODEL.zip, its statistics and "
                                             "config.json) to the safe format, which cannot run code")
    v.add_argument("model", help="the SB3 model: MODEL.zip, with MODEL_vecnormalize.pkl and config.json beside it")
    v.add_argument("--out", required=True, help="NAME.json, or a folder (then the zip's stem: DIR/MODEL.json); "
                                                "NAME.safetensors is written beside it")
    _trust_flag(v, required=True)
    v.set_defaults(func=_cmd_convert_model)

    a = sub.add_parser("ais", help="AIS logs to encounter scenarios: extract, or make a sample "
                                   "(pip install 'colregs-gym[ais]'; docs/real-traffic.md)")
    asub = a.add_subparsers(dest="ais_command", required=True)
    ae = asub.add_parser("extract", help="find the encounters in AIS logs (DMA, NOAA MarineCadastre or NMEA) and "
                                         "write each as a scenario, with OUT/index.csv and OUT/index.parquet")
    ae.add_argument("files", nargs="+", help="AIS files; their layout is detected from the first line")
    ae.add_argument("--out", required=True, help="output directory (a suite: benchmark --suites OUT)")
    ae.add_argument("--format", choices=("dma", "noaa", "nmea"), help="the files' layout (default: detected)")
    ae.add_argument("--range", type=float, default=5556.0, help="pairs within this range [m] (default 5556, 3 NM)")
    ae.add_argument("--cpa", type=float, default=926.0, help="... whose predicted CPA is nearer [m] (default 926)")
    ae.add_argument("--tcpa", type=float, default=900.0, help="... within this time [s] (default 900)")
    ae.add_argument("--min-speed", type=float, default=2.0, help="both ships faster than this [kn] (default 2)")
    ae.add_argument("--resample", type=float, default=10.0,
                    help="keep at most one report per vessel per this many seconds (default 10)")
    ae.add_argument("--pilot", help="hand the replayed ships to this pilot (vo, sbg, sbmpc, ...) after "
                                    "--pilot-after seconds, so that they react (default: replay to the end)")
    ae.add_argument("--pilot-after", type=float, default=60.0, help="(default 60 s)")
    ae.add_argument("--progress", action="store_true", help="print the rows read as they stream")
    ae.set_defaults(func=_cmd_ais_extract)
    am = asub.add_parser("sample", help="write AIS logs of the project's own ships in the real layouts: the "
                                        "small sample (dma.csv, noaa.csv, nmea.txt) or, with --day, a day of DMA rows")
    am.add_argument("--out", required=True, help="a directory (the sample), or a file with --day")
    am.add_argument("--day", action="store_true", help="a day's DMA file for throughput measurements")
    am.add_argument("--rows", type=int, default=11_000_000, help="--day: about this many rows (default 11 M)")
    am.add_argument("--seed", type=int, default=0)
    am.set_defaults(func=_cmd_ais_sample)

    cv = sub.add_parser("convert", help="convert a scenario between the native JSON, CommonOcean XML and DNV "
                                        "maritime-schema traffic situations (the input's format is detected)")
    cv.add_argument("input", help="a scenario file: native JSON, CommonOcean .xml or a maritime-schema .json")
    cv.add_argument("output", help="the file to write")
    cv.add_argument("--format", choices=("native", "commonocean", "maritime-schema"),
                    help="the output's format (default: commonocean for .xml, else native)")
    cv.add_argument("--origin", default="0,0", metavar="LAT,LON",
                    help="maritime-schema: where the native frame's origin lies [deg] (default 0,0)")
    cv.set_defaults(func=_cmd_convert)

    c = sub.add_parser("scenario", help="print or write a preset scenario as JSON")
    c.add_argument("spec", help="thesis:NAME, imazu:N, random:SEED, or a JSON file to validate")
    c.add_argument("--seed", type=int, default=0)
    c.add_argument("--out", help="write to this file instead of printing")
    c.set_defaults(func=_cmd_scenario)
    return p


def _need_ais() -> None:
    import importlib.util

    missing = [m for m in ("pyarrow", "pyais", "scipy") if importlib.util.find_spec(m) is None]
    if missing:
        raise _core.invalid_value("ais", f"{', '.join(missing)} not installed",
                                  "the AIS tools need the [ais] extra: pip install 'colregs-gym[ais]'")


def _cmd_ais_extract(args: argparse.Namespace) -> int:
    _need_ais()
    from .ais.clean import CleanConfig
    from .ais.encounters import EncounterConfig
    from .ais.extract import ExtractConfig, extract

    for f in args.files:
        if not os.path.isfile(f):
            raise _core.io_error(f, "no such file")
    if args.pilot:
        check_policy_name(args.pilot)
    for name, v in (("--resample", args.resample), ("--pilot-after", args.pilot_after)):
        if not (math.isfinite(v) and v >= 0):
            raise _core.invalid_value(name, str(v), "a finite number >= 0")
    cfg = ExtractConfig(
        clean=CleanConfig(resample_s=args.resample),
        encounters=EncounterConfig(range_m=args.range, cpa_m=args.cpa, tcpa_s=args.tcpa,
                                   min_speed_kn=args.min_speed),
        pilot=args.pilot, pilot_after_s=args.pilot_after,
    )
    report = extract(args.files, args.out, args.format, cfg, progress=args.progress)
    print(report.summary())
    return 0


def _cmd_ais_sample(args: argparse.Namespace) -> int:
    _need_ais()
    from .ais import sample

    if args.day:
        if args.rows <= 0:
            raise _core.invalid_value("--rows", str(args.rows), "an integer > 0")
        n = sample.write_day(args.out, rows=args.rows, seed=args.seed)
        print(f"wrote {args.out} ({n:,} rows)")
    else:
        for path in sample.write_sample(args.out, seed=args.seed).values():
            print(f"wrote {path}")
    return 0


def _cmd_convert(args: argparse.Namespace) -> int:
    from . import convert

    try:
        lat, lon = (float(v) for v in args.origin.split(","))
    except ValueError:
        raise _core.invalid_value("--origin", repr(args.origin), "LAT,LON in degrees, e.g. 63.44,10.39") from None
    if not (abs(lat) < 90 and abs(lon) <= 180):
        raise _core.invalid_value("--origin", repr(args.origin), "a latitude in (-90, 90) and a longitude in [-180, 180]")
    if not os.path.isfile(args.input):
        raise _core.io_error(args.input, "no such file")
    r = convert.convert(args.input, args.output, args.format, (lat, lon))
    print(f"{r['name']}: {r['from']} -> {r['to']}, wrote {args.output}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        return args.func(args)
    except (_core.ColregsError, _core.ColregsIOError) as e:
        print(f"colregs-gym: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
