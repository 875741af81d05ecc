"""Ray as the distributed engine of ``colregs-gym generate`` and ``benchmark`` (``--backend ray``).

The work is cut into deterministic shards (a fixed number of episodes each, whatever the number of
workers); each shard is one Ray task, and the results are taken back in shard order, so the output
is the same as the local backend's. A task whose worker dies is run again (Ray's ``max_retries``).

Workers import ``colregs_gym`` themselves: the task functions live in this package, so a cluster's
nodes need the package installed (``pip install "colregs-gym[ray]"`` on every node, or
``runtime_env={"pip": ["colregs-gym"]}``). In code of your own that creates envs on Ray workers,
create them through a function that imports the package (the creator pattern), or use the id form
``"colregs_gym:colregs_gym/Encounter-v2"``, which makes ``gymnasium.make`` import ``colregs_gym``
first; a bare ``"colregs_gym/Encounter-v2"`` in a fresh worker raises ``NamespaceNotFound``.

Needs Ray: ``pip install "colregs-gym[ray]"``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any

from .. import _core

__all__ = ["require_ray", "init", "ordered_map", "workers", "benchmark_method", "MAX_RETRIES"]

#: How often a shard whose worker died is run again.
MAX_RETRIES = 3


def require_ray() -> Any:
    """The ``ray`` module, or an error that says how to install it."""
    try:
        import ray
    except ImportError:
        raise _core.invalid_value("backend", "'ray'", "an installed Ray: pip install 'colregs-gym[ray]'") from None
    return ray


def init(address: str | None = None) -> Any:
    """Connects to the Ray cluster at ``address`` (``"auto"``, ``"HOST:PORT"`` or
    ``"ray://HOST:10001"``), or, without one, starts a local Ray instance on this machine's cores
    (unless ``RAY_ADDRESS`` names a cluster, as Ray reads it). Does nothing when Ray is already
    initialised in this process. Returns the ``ray`` module."""
    ray = require_ray()
    if not ray.is_initialized():
        try:
            ray.init(address=address, include_dashboard=False, configure_logging=True, logging_level="WARNING",
                     log_to_driver=True)
        except ConnectionError as e:
            raise _core.invalid_value("address", repr(address), f"a running Ray cluster ({e})") from None
    return ray


def workers() -> int:
    """The CPUs of the connected cluster (how many one-CPU tasks run side by side)."""
    ray = require_ray()
    return int(ray.cluster_resources().get("CPU", 0))


def ordered_map(fn: Callable[..., Any], tasks: Sequence[tuple], *, address: str | None = None,
                max_in_flight: int | None = None) -> Iterator[Any]:
    """Yields ``fn(*args)`` for each ``args`` of ``tasks``, in order, each run as a one-CPU Ray task.

    At most ``max_in_flight`` tasks are submitted or held at a time (default: twice the cluster's
    CPUs), so that a large run's results do not pile up in memory. A task whose worker process dies
    is retried up to :data:`MAX_RETRIES` times; an exception raised by ``fn`` itself is raised here
    (with Ray's traceback), not retried: episodes are deterministic, so it would fail again.
    """
    ray = init(address)
    remote = ray.remote(num_cpus=1, max_retries=MAX_RETRIES)(fn)
    limit = max_in_flight or max(2, 2 * workers())
    pending: dict[Any, int] = {}
    done: dict[int, Any] = {}
    submitted = yielded = 0
    try:
        while yielded < len(tasks):
            while submitted < len(tasks) and len(pending) + len(done) < limit:
                pending[remote.remote(*tasks[submitted])] = submitted
                submitted += 1
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                done[pending.pop(ref)] = _get(ray, ref)
            while yielded in done:
                yield done.pop(yielded)
                yielded += 1
    finally:
        for ref in pending:  # stopped early (an error, Ctrl-C): the rest is not needed
            ray.cancel(ref, force=True)


def _get(ray: Any, ref: Any) -> Any:
    try:
        return ray.get(ref)
    except ray.exceptions.RayTaskError as e:
        cause = e.as_instanceof_cause()
        # The task's own error (a ColregsError, say) as its type, Ray's traceback as its message.
        raise cause from None


def _benchmark_chunk(method: Any, scs: list, runner: Callable | None) -> list:
    """One benchmark task: ``method`` on a few scenarios (one core), as Episodes."""
    if runner is not None:
        return [runner(s) for s in scs]
    from ..evaluation import evaluate_many

    return evaluate_many(scs, method, threads=1)


def benchmark_method(method: Any, scs: Sequence[Any], model_runner: Callable | None,
                     on_progress: Callable[[int], None], address: str | None = None) -> list:
    """``colregs-gym benchmark --backend ray``: the episodes of one method (a policy name, or a
    :class:`colregs_gym.Policy` with parameters) on one suite's scenarios, in order, from tasks of a
    few scenarios each (a model method: ``model_runner``, shipped to the workers once)."""
    ray = init(address)
    runner = None
    if isinstance(method, str) and method.startswith("model:"):
        if model_runner is None:
            raise ValueError("a model method needs a model runner")
        runner = ray.put(model_runner)  # a task argument that is an object ref arrives as its value
    # A few tasks per worker, at most 16 episodes each (the result is the same for any cut).
    size = max(1, min(16, -(-len(scs) // (2 * max(1, workers())))))
    tasks = [(method, list(scs[i : i + size]), runner) for i in range(0, len(scs), size)]
    eps: list = []
    for part in ordered_map(_benchmark_chunk, tasks, address=address):
        eps.extend(part)
        on_progress(len(part))
    return eps
